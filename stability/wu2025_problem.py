"""One wu2025 problem as data: the graph, the quadrotors, the bounds, the leader, the start and the gains.

:class:`AttitudeProblem` is what the ``attitude-selftriggered`` design certifies and what its
simulation runs; ``from_dict`` reads the TOML/JSON layout (every section optional, the default
being wu2025 §4) and ``to_dict`` writes it back::

    [graph]    adjacency = N×N signed (row i hears column s), pinning = N signed (ı_i)
    [model]    inertia = [O_x, O_y, O_z], damping = [Q_φ, Q_θ, Q_ψ], disturbance = 3 sinusoid sums
    [bounds]   angle_lower, angle_upper, rate_lower, rate_upper = 3 sinusoid sums each (signed: ℓ < L < u)
    [leader]   trajectory = 3 sinusoid sums
    [initial]  angles = N×3, rates = N×3 (default 0)
    [gains]    the fields of Wu2025Gains

A sinusoid sum is ``{constant = c, terms = [[a, "sin" | "cos", ω], ...]}`` or a number.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from stability._checks import prefixed, real_table
from stability.deferred_constraints import iota_limit
from stability.errors import DimensionError, SpecError
from stability.network import Network
from stability.wu2025_example import WU2025_NETWORK, check_wu2025_graph
from stability.wu2025_parameters import (
    WU2025_BOUNDS,
    WU2025_INITIAL_ANGLES,
    WU2025_LEADER,
    WU2025_MODEL,
    AttitudeModel,
    SinusoidSum,
    StateBounds,
    Wu2025Gains,
)

__all__ = ["AttitudeProblem", "WU2025_PROBLEM"]

_SECTIONS = {"graph": {"adjacency", "pinning"}, "model": {"inertia", "damping", "disturbance"},
             "bounds": {"angle_lower", "angle_upper", "rate_lower", "rate_upper"},
             "leader": {"trajectory"}, "initial": {"angles", "rates"}, "gains": None}


@dataclass(frozen=True)
class AttitudeProblem:
    """wu2025's closed-loop problem: ``N`` quadrotors, one leader, moving bounds and the gains.

    Attributes
    ----------
    adjacency : tuple of tuples, N×N
        ``a_is`` (follower ``i`` hears follower ``s``; positive cooperative, negative antagonistic).
    pinning : tuple, N
        ``ı_i`` (the leader's link to follower ``i``, signed; 0 if none).
    model, bounds, gains
        :class:`AttitudeModel`, :class:`StateBounds`, :class:`Wu2025Gains`.
    leader : tuple of 3 SinusoidSum
        ``y_0 = [φ_0, θ_0, ψ_0](t)``.
    initial_angles, initial_rates : tuple of tuples, N×3

    Raises
    ------
    GraphError
        A follower the leader does not reach, or a graph that is not structurally balanced.
    SpecError
        A bad field, named with its section (``gains.c``, ``bounds.angle_lower[0]``, …).

    Examples
    --------
    >>> problem = AttitudeProblem.from_dict({})  # wu2025 §4
    >>> problem.n_followers, problem.factions.tolist()
    (4, [1.0, -1.0, 1.0, -1.0])
    >>> AttitudeProblem.from_dict({"gains": {"c_bar": 0.9}})
    Traceback (most recent call last):
    ...
    stability.errors.SpecError: gains.c_bar: expected a finite number > 1, got 0.9
    """

    adjacency: tuple[tuple[float, ...], ...]
    pinning: tuple[float, ...]
    model: AttitudeModel
    bounds: StateBounds
    leader: tuple[SinusoidSum, SinusoidSum, SinusoidSum]
    initial_angles: tuple[tuple[float, ...], ...]
    initial_rates: tuple[tuple[float, ...], ...]
    gains: Wu2025Gains

    def __post_init__(self) -> None:
        n = len(self.pinning)
        if n < 1:
            raise DimensionError("graph.pinning", "expected one entry per follower (N >= 1), got none")
        object.__setattr__(self, "adjacency", real_table(self.adjacency, "graph.adjacency", (n, n)))
        object.__setattr__(self, "pinning", real_table([self.pinning], "graph.pinning", (1, n))[0])
        if any(self.adjacency[i][i] != 0.0 for i in range(n)):
            raise SpecError("graph.adjacency", "expected a zero diagonal (no self-loops)")
        for name in ("initial_angles", "initial_rates"):
            object.__setattr__(self, name, real_table(getattr(self, name), f"initial.{name[8:]}", (n, 3)))
        if len(self.leader) != 3:
            raise DimensionError("leader.trajectory", f"expected 3 entries (φ0, θ0, ψ0), got {len(self.leader)}")
        check_wu2025_graph(self.network)
        self._check_leader_inside()

    def _check_leader_inside(self) -> None:
        """Assumption 2: the leader inside the angle bounds at every ``t`` (guaranteed extremes)."""
        for k, (y0, low, up) in enumerate(zip(self.leader, self.bounds.angle_lower, self.bounds.angle_upper)):
            # Cheap sufficient test first, then a dense grid (sinusoid sums have no common period in general).
            if y0.maximum() < up.minimum() and y0.minimum() > low.maximum():
                continue
            grid = np.linspace(0.0, 100.0, 100_001)
            margin = np.minimum(up(grid) - y0(grid), y0(grid) - low(grid))
            if margin.min() <= 0.0:
                t = float(grid[int(np.argmin(margin))])
                raise SpecError(f"leader.trajectory[{k}]",
                                f"expected the leader inside its angle bounds (wu2025 Assumption 2), got "
                                f"{float(y0(t)):.6g} outside ({float(low(t)):.6g}, {float(up(t)):.6g}) at t = {t:.6g}")

    @property
    def n_followers(self) -> int:
        """``N``."""
        return len(self.pinning)

    @property
    def network(self) -> Network:
        """Followers first, the leader last."""
        n = self.n_followers
        matrix = np.zeros((n + 1, n + 1))
        matrix[:n, :n] = self.adjacency
        matrix[:n, n] = self.pinning
        return Network.from_adjacency(matrix, n_followers=n)

    @property
    def factions(self) -> np.ndarray:
        """``τ_i`` (+1: the leader's faction)."""
        return check_wu2025_graph(self.network)

    def iota(self) -> np.ndarray:
        """``ı`` per follower, order (angle, rate) and axis, shape (N, 2, 3): ``iota_fraction`` × the limit (11).

        IEEE arithmetic of the problem's numbers only (the bounds at ``t = 0`` without a trigonometric
        call, :meth:`~stability.wu2025_parameters.StateBounds.lower_at_zero`): the same float on every
        platform, which a certificate's ``gains.iota`` needs (verify compares it exactly), and what the
        controller uses.
        """
        start = np.stack([np.array(self.initial_angles), np.array(self.initial_rates)], axis=1)
        limit = iota_limit(-self.bounds.lower_at_zero()[None], self.bounds.upper_at_zero()[None], start)
        return self.gains.iota_fraction * limit

    @classmethod
    def from_dict(cls, config: Mapping[str, Any]) -> AttitudeProblem:
        """Read the layout of the module doc; a missing section or key takes wu2025 §4's value."""
        if not isinstance(config, Mapping):
            raise SpecError("config", f"expected a table, got {config!r}")
        for section, table in config.items():
            if section not in _SECTIONS and section != "simulation":
                raise SpecError(section, f"unknown section (expected one of {sorted(_SECTIONS)} or 'simulation')")
            if not isinstance(table, Mapping):
                raise SpecError(section, f"expected a table, got {table!r}")
            keys = _SECTIONS.get(section)
            if keys is not None and set(table) - keys:
                raise SpecError(f"{section}.{sorted(set(table) - keys)[0]}", f"unknown key (expected {sorted(keys)})")
        get = lambda section: config.get(section, {})  # noqa: E731
        graph = get("graph")
        adjacency = graph.get("adjacency", WU2025_NETWORK.adjacency[:4, :4].tolist() if "pinning" not in graph else None)
        pinning = graph.get("pinning", WU2025_NETWORK.adjacency[:4, 4].tolist() if "adjacency" not in graph else None)
        if adjacency is None or pinning is None:
            missing = "graph.adjacency" if adjacency is None else "graph.pinning"
            raise SpecError(missing, "missing: give both adjacency and pinning for a graph other than §4's")
        model = get("model")
        try:
            model_obj = AttitudeModel(inertia=model.get("inertia", WU2025_MODEL.inertia),
                                      damping=model.get("damping", WU2025_MODEL.damping),
                                      disturbance=model.get("disturbance", WU2025_MODEL.disturbance))
        except SpecError as error:
            raise prefixed(error, "model") from None
        bounds = get("bounds")
        try:
            bounds_obj = StateBounds(**{name: bounds.get(name, getattr(WU2025_BOUNDS, name))
                                        for name in _SECTIONS["bounds"]})
        except SpecError as error:
            raise prefixed(error, "bounds") from None
        leader = get("leader").get("trajectory", WU2025_LEADER)
        if isinstance(leader, (str, bytes, Mapping)) or not isinstance(leader, (list, tuple)) or len(leader) != 3:
            raise DimensionError("leader.trajectory", f"expected 3 sinusoid sums (φ0, θ0, ψ0), got {leader!r}")
        try:
            leader_obj = tuple(f if isinstance(f, SinusoidSum) else SinusoidSum.from_dict(f) for f in leader)
        except SpecError as error:
            raise prefixed(error, "leader.trajectory") from None
        try:
            gains_obj = Wu2025Gains.from_dict(dict(get("gains")))
        except SpecError as error:
            raise prefixed(error, "gains") from None
        except TypeError as error:
            raise SpecError("gains", str(error)) from None
        n = len(pinning) if isinstance(pinning, (list, tuple)) else 0
        initial = get("initial")
        angles = initial.get("angles", WU2025_INITIAL_ANGLES if n == 4 else None)
        if angles is None:
            raise SpecError("initial.angles", f"missing: §4's initial angles are for 4 followers, the graph has {n}")
        rates = initial.get("rates", [[0.0, 0.0, 0.0]] * n)
        return cls(adjacency=adjacency, pinning=pinning, model=model_obj, bounds=bounds_obj,
                   leader=leader_obj, initial_angles=angles, initial_rates=rates, gains=gains_obj)  # type: ignore[arg-type]

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form (``from_dict(to_dict())`` gives an equal problem)."""
        return {
            "graph": {"adjacency": [list(r) for r in self.adjacency], "pinning": list(self.pinning)},
            "model": {"inertia": list(self.model.inertia), "damping": list(self.model.damping),
                      "disturbance": [w.to_dict() for w in self.model.disturbance]},
            "bounds": self.bounds.to_dict(),
            "leader": {"trajectory": [f.to_dict() for f in self.leader]},
            "initial": {"angles": [list(r) for r in self.initial_angles],
                        "rates": [list(r) for r in self.initial_rates]},
            "gains": self.gains.to_dict(),
        }


#: wu2025 §4 (with our graph for the missing Figure 1).
WU2025_PROBLEM = AttitudeProblem.from_dict({})
