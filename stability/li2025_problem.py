r"""One li2025 problem as data: the heterogeneous graph, the virtual leader, the UAVs, the UGVs, the start.

li2025 (Y. Li et al., Entropy 2025, 27, 538) has a virtual leader, six UAVs (kinematic unicycles
in the plane, with a pitch angle for altitude) and three UGVs (double integrators under input
saturation, an actuator attack and disturbances). Followers are numbered UAVs first, then UGVs,
the leader last (the toolbox's convention: followers first).

Layout of :meth:`LiProblem.from_dict` (every section optional, the default being our reading of
§5.1; the values the paper does not print are ours and say so in docs/reconstruction/li2025.md)::

    [graph]    adjacency = 9×9 symmetric, nonnegative (UAVs 1–6, UGVs 7–9); pinning = 9 (b_i ≥ 0)
    [leader]   position = [x, y], heading, speed v0, turn_rate w0   (a unicycle: a circle, or a line if w0 = 0)
    [uav]      the fields of UavGains; offsets = 6×3 (σx, σy, σθ); pitch_amplitude, pitch_time
    [ugv]      the fields of UgvGains; offsets = 3×2 (Δ_i); disturbance = 3×2 sinusoid sums
    [initial]  uav_positions = 6×3, uav_headings = 6, ugv_positions = 3×2, ugv_velocities = 3×2

Graph use: the fixed-time estimator (14)–(16) runs on the whole follower graph (``H = L + B``,
Lemma 2); the UGVs' errors (37) use the UGV–UGV block of the adjacency and the UGVs' pinning.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, fields
from typing import Any

import numpy as np

from stability._checks import nested_floats, finite_number, prefixed, real_table
from stability.errors import DimensionError, GraphError, SpecError
from stability.network import Network
from stability.sinusoids import SinusoidSum

__all__ = ["LeaderMotion", "UavGains", "UgvGains", "LiProblem", "LI2025_PROBLEM", "LI2025_STRAIGHT_LINE",
           "LI2025_TABLE1_ORDER",
           "N_UAV", "N_UGV"]

#: §5.1: six UAVs and three UGVs.
N_UAV, N_UGV = 6, 3


class _Table:
    """``from_dict``/``to_dict`` for a frozen dataclass of numbers (unknown keys raise, naming them)."""

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> Any:
        names = {f.name for f in fields(cls)}  # type: ignore[arg-type]
        unknown = set(data) - names
        if unknown:
            raise SpecError(sorted(unknown)[0], f"unknown key (expected one of {sorted(names)})")
        return cls(**dict(data))

    def to_dict(self) -> dict[str, Any]:
        out = {}
        for f in fields(self):  # type: ignore[arg-type]
            value = getattr(self, f.name)
            out[f.name] = list(value) if isinstance(value, tuple) else value
        return out


@dataclass(frozen=True, kw_only=True)
class LeaderMotion(_Table):
    """The virtual leader: a unicycle with constant speed ``v0`` and turn rate ``w0`` (ours; §5 gives no formula).

    Examples
    --------
    >>> leader = LeaderMotion(position=(0.0, 5.0), heading=0.0, speed=0.5, turn_rate=0.0)
    >>> leader.state(2.0).round(3).tolist()  # x, y, θ, ẋ, ẏ, θ̇ (= w0), ẍ, ÿ
    [1.0, 5.0, 0.0, 0.5, 0.0, 0.0, 0.0, 0.0]
    """

    position: tuple[float, float] = (0.0, 5.0)
    heading: float = 0.0
    speed: float = 0.5
    turn_rate: float = 0.02

    def __post_init__(self) -> None:
        pos = self.position
        if isinstance(pos, (str, bytes)) or not isinstance(pos, (tuple, list)) or len(pos) != 2:
            raise DimensionError("position", f"expected [x, y], got {pos!r}")
        object.__setattr__(self, "position", tuple(finite_number(v, f"position[{k}]") for k, v in enumerate(pos)))
        object.__setattr__(self, "heading", finite_number(self.heading, "heading"))
        object.__setattr__(self, "speed", finite_number(self.speed, "speed", low=0.0, low_open=False))
        object.__setattr__(self, "turn_rate", finite_number(self.turn_rate, "turn_rate"))

    def state(self, t: Any) -> np.ndarray:
        """``(x, y, θ, ẋ, ẏ, θ̇, ẍ, ÿ)`` at ``t`` (shape (8, ...)): exact, for constant ``v0``, ``w0``."""
        t = np.asarray(t, dtype=float)
        v, w, theta0 = self.speed, self.turn_rate, self.heading
        theta = theta0 + w * t
        if w == 0.0:
            x = self.position[0] + v * math.cos(theta0) * t
            y = self.position[1] + v * math.sin(theta0) * t
        else:
            x = self.position[0] + v / w * (np.sin(theta) - math.sin(theta0))
            y = self.position[1] - v / w * (np.cos(theta) - math.cos(theta0))
        c, s = np.cos(theta), np.sin(theta)
        return np.array([x, y, theta, v * c, v * s, np.full_like(t, w), -v * w * s, v * w * c]) + 0.0

    @property
    def acceleration_bound(self) -> float:
        """``sup ‖ẍ_0‖ = v0 |w0|`` (Assumption 1's ``u_b``)."""
        return self.speed * abs(self.turn_rate)


@dataclass(frozen=True, kw_only=True)
class UavGains(_Table):
    """The UAV estimator (14)–(16) and formation law (33)–(34) (Table 2; ``m`` and ``mu4`` are ours).

    ``C``, ``D`` per estimated coordinate ``(x, y, θ)``; ``m`` the estimator's exponent parameter
    (powers ``1 ∓ 1/m``; the text's ``m ∈ (0, 1]`` makes ``1 − 1/m ≤ 0``, singular at ``e = 0``, so
    ``m ≥ 1`` is required and ``m = 2`` is ours); ``mu1``–``mu4`` the law's gains.

    Examples
    --------
    >>> UavGains().C, UavGains().m
    ((3.0, 2.0, 2.2), 2.0)
    """

    C: tuple[float, float, float] = (3.0, 2.0, 2.2)
    D: tuple[float, float, float] = (0.5, 0.5, 1.2)
    m: float = 2.0
    mu1: float = 18.0
    mu2: float = 0.2
    mu3: float = 1.5
    # ours (Table 2 has no μ4): μ4 > 1 is the only range in which the heading loop alone reaches
    # |θ_e| ≤ 1 in a time bounded over all starts, and the cross-track error's reduced dynamics
    # ẏ_e = −v̂ sin θ_e*(y_e), θ_e* ∝ |y_e|^{1/μ4}, converge in finite time (docs/reconstruction/li2025.md)
    mu4: float = 2.0
    pitch_amplitude: float = 0.3
    pitch_time: float = 20.0

    def __post_init__(self) -> None:
        for name in ("C", "D"):
            value = getattr(self, name)
            if isinstance(value, (str, bytes)) or not isinstance(value, (tuple, list)) or len(value) != 3:
                raise DimensionError(name, f"expected 3 entries (x, y, θ), got {value!r}")
            object.__setattr__(self, name, tuple(finite_number(v, f"{name}[{k}]", low=0.0) for k, v in enumerate(value)))
        object.__setattr__(self, "m", finite_number(self.m, "m", low=1.0, low_open=False))
        for name in ("mu1", "mu2", "mu3", "pitch_time"):
            object.__setattr__(self, name, finite_number(getattr(self, name), name, low=0.0))
        object.__setattr__(self, "mu4", finite_number(self.mu4, "mu4", low=0.0))
        object.__setattr__(self, "pitch_amplitude", finite_number(self.pitch_amplitude, "pitch_amplitude",
                                                                  low=-math.pi / 2, high=math.pi / 2))


@dataclass(frozen=True, kw_only=True)
class UgvGains(_Table):
    """The UGVs' manifold (38)–(41), controller (49), adaptive laws (50)–(51), RPF (35) (Table 3).

    ``mu1 = m1/n1 > 1`` and ``mu2 = m2/n2 ∈ (0, 1)`` (the text asks for odd integers with
    ``m > n``; Table 3's ``n1 = 14`` is even and ``m2 = 1.5 < n2 = 3.8``: we use the ratios);
    ``r0``, ``delta`` of ``h`` (41) (``delta`` ours); ``tau`` is ``k3``; ``mu_g``, ``saturation`` and
    ``g2`` are ours (Table 3's ``K2 = 6`` cannot be ``g2``: with it the manifold ``s = 0`` is out of
    reach from Table 1's start, ``|g sig^{μ1}(e1) + g2 h(e1)| = 23 > K1``; ``g2 = 1`` gives 5.6).

    Raises
    ------
    SpecError
        ``R_in ≥ R_out``, ``p2 ≤ 1``, ``q2 ∉ (0, 1)``, ``mu1 ≤ 1``, ``mu2 ∉ (0, 1)``, ``r0 ∉ (1, 2]``, …

    Examples
    --------
    >>> g = UgvGains()
    >>> round(g.mu1, 4), round(g.mu2, 4), g.R_in, g.R_out
    (1.5, 0.3947, 3.0, 6.0)
    >>> UgvGains(R_in=6.0)
    Traceback (most recent call last):
    ...
    stability.errors.SpecError: R_in: expected R_in < R_out = 6, got 6
    """

    K1: float = 8.0
    g0: float = 0.01
    g2: float = 1.0
    m1: float = 21.0
    n1: float = 14.0
    m2: float = 1.5
    n2: float = 3.8
    r0: float = 2.0
    delta: float = 0.1
    R_in: float = 3.0
    R_out: float = 6.0
    rho: float = 0.001
    alpha2: float = 2.0
    beta2: float = 1.0
    p2: float = 1.1
    q2: float = 1.0 / 3.0
    k1: float = 5.0
    k2: float = 5.0
    tau: float = 5.0
    mu_g: float = 0.1
    saturation: float = 5.0
    attack_amplitude: float = 0.5

    def __post_init__(self) -> None:
        for f in fields(self):
            if f.name == "q2":
                continue
            low_open = f.name not in ("attack_amplitude",)
            object.__setattr__(self, f.name, finite_number(getattr(self, f.name), f.name, low=0.0, low_open=low_open))
        object.__setattr__(self, "q2", finite_number(self.q2, "q2", low=0.0, high=1.0))
        if self.R_in >= self.R_out:
            raise SpecError("R_in", f"expected R_in < R_out = {self.R_out:g}, got {self.R_in:g}")
        if self.p2 <= 1.0:
            raise SpecError("p2", f"expected p2 > 1 (li2025 (49)), got {self.p2:g}")
        if self.mu1 <= 1.0:
            raise SpecError("m1", f"expected mu1 = m1/n1 > 1 (li2025 (38)), got {self.m1:g}/{self.n1:g} = {self.mu1:g}")
        if not 0.0 < self.mu2 < 1.0:
            raise SpecError("m2", f"expected 0 < mu2 = m2/n2 < 1 (li2025 (41)), got {self.m2:g}/{self.n2:g} = {self.mu2:g}")
        if not 1.0 < self.r0 <= 2.0:
            raise SpecError("r0", f"expected 1 < r0 <= 2 (li2025 (41)), got {self.r0:g}")

    @property
    def mu1(self) -> float:
        """``μ1 = m1/n1``."""
        return self.m1 / self.n1

    @property
    def mu2(self) -> float:
        """``μ2 = m2/n2``."""
        return self.m2 / self.n2


def _sinusoid_matrix(value: Any, name: str, shape: tuple[int, int]) -> tuple:
    if isinstance(value, (str, bytes)) or not isinstance(value, (tuple, list)) or len(value) != shape[0]:
        raise DimensionError(name, f"expected {shape[0]} rows of {shape[1]} sinusoid sums, got {value!r}")
    rows = []
    for i, row in enumerate(value):
        if isinstance(row, (str, bytes)) or not isinstance(row, (tuple, list)) or len(row) != shape[1]:
            raise DimensionError(f"{name}[{i}]", f"expected {shape[1]} sinusoid sums, got {row!r}")
        items = []
        for k, f in enumerate(row):
            try:
                items.append(f if isinstance(f, SinusoidSum) else SinusoidSum.from_dict(f))
            except SpecError as error:
                raise prefixed(error, f"{name}[{i}][{k}]") from None
        rows.append(tuple(items))
    return tuple(rows)


def _hexagon(radius: float, slots: tuple[int, ...]) -> tuple:
    """UAV ``i`` takes the hexagon's vertex at angle ``slots[i]·60°``."""
    return tuple((radius * math.cos(k * math.pi / 3), radius * math.sin(k * math.pi / 3), 0.0) for k in slots)


def _default_adjacency() -> tuple:
    """Our choice for Figure 3: a UAV ring, a UGV triangle, one UAV–UGV link (UAV 1 – UGV 1)."""
    a = np.zeros((N_UAV + N_UGV,) * 2)
    for i in range(N_UAV):
        j = (i + 1) % N_UAV
        a[i, j] = a[j, i] = 1.0
    for i, j in ((6, 7), (7, 8), (8, 6), (0, 6)):
        a[i, j] = a[j, i] = 1.0
    return nested_floats(a)


_UGV_DISTURBANCE = tuple(
    tuple(SinusoidSum(0.0, ((amp, kind, w),)) for kind, w in pair)
    for amp, pair in ((0.02, (("sin", 0.4), ("cos", 0.4))), (0.01, (("sin", 0.8), ("cos", 0.4))),
                      (0.006, (("sin", 0.2), ("cos", 0.3)))))
_UAV_DISTURBANCE = (SinusoidSum(0.0), SinusoidSum(0.0, ((0.1, "cos", 0.1),)), SinusoidSum(0.0),
                    SinusoidSum(0.0, ((0.5, "sin", 0.1),)), SinusoidSum(0.0), SinusoidSum(0.0))

_SECTIONS = {"graph": {"adjacency", "pinning"}, "leader": {"position", "heading", "speed", "turn_rate"},
             "uav": None, "ugv": None, "initial": {"uav_positions", "uav_headings", "ugv_positions", "ugv_velocities"},
             "simulation": None}


@dataclass(frozen=True)
class LiProblem:
    """li2025's problem (module doc for the layout).

    Attributes
    ----------
    adjacency : 9×9, pinning : 9
        The undirected follower graph and ``b_i`` (UAVs 1–6, UGVs 7–9).
    leader : LeaderMotion
    uav : UavGains
    uav_offsets : 6×3
        ``σ_i = (σx, σy, σθ)`` of (12) (ours: a hexagon of radius 4, each UAV given the vertex nearest its start; §5 prints none).
    uav_disturbance : 6 SinusoidSum
        Added to each UAV's speed (§5: ``d_2 = 0.1 cos(0.1t)``, ``d_4 = 0.5 sin(0.1t)``).
    ugv : UgvGains
    ugv_offsets : 3×2
        ``Δ_i`` (§5: ``(−4, −4)``, ``(4, −4)``, ``(0, 4)``, signs restored).
    ugv_disturbance : 3×2 SinusoidSum
        ``ϖ_i`` of (11) (§5).
    uav_positions : 6×3, uav_headings : 6, ugv_positions : 3×2, ugv_velocities : 3×2
        The start (Table 1, signs restored where two rows would coincide).

    Raises
    ------
    GraphError
        A follower graph that is not connected or reaches no leader, or a UGV block that is not
        connected or has no pinned UGV.
    SpecError
        A bad field, named with its section; offsets closer than ``R_in`` (Assumption 4); UGVs
        starting within ``R_in`` of each other (the RPF (35) is infinite there).

    Examples
    --------
    >>> LI2025_PROBLEM.network.n_followers, LI2025_PROBLEM.ugv.mu2 < 1
    (9, True)
    """

    adjacency: tuple
    pinning: tuple
    leader: LeaderMotion
    uav: UavGains
    uav_offsets: tuple
    uav_disturbance: tuple
    ugv: UgvGains
    ugv_offsets: tuple
    ugv_disturbance: tuple
    uav_positions: tuple
    uav_headings: tuple
    ugv_positions: tuple
    ugv_velocities: tuple

    def __post_init__(self) -> None:
        n = N_UAV + N_UGV
        put = lambda name, value: object.__setattr__(self, name, value)  # noqa: E731
        put("adjacency", real_table(self.adjacency, "graph.adjacency", (n, n)))
        put("pinning", real_table(self.pinning, "graph.pinning", (n,)))
        a, b = np.array(self.adjacency), np.array(self.pinning)
        if np.any(a < 0) or np.any(b < 0):
            raise SpecError("graph.adjacency" if np.any(a < 0) else "graph.pinning",
                            "expected nonnegative weights (li2025's graph is unsigned)")
        if not np.allclose(a, a.T) or np.any(np.diag(a) != 0):
            raise SpecError("graph.adjacency", "expected a symmetric adjacency with a zero diagonal (undirected, §2.1)")
        put("uav_offsets", real_table(self.uav_offsets, "uav.offsets", (N_UAV, 3)))
        put("ugv_offsets", real_table(self.ugv_offsets, "ugv.offsets", (N_UGV, 2)))
        put("uav_positions", real_table(self.uav_positions, "initial.uav_positions", (N_UAV, 3)))
        put("uav_headings", real_table(self.uav_headings, "initial.uav_headings", (N_UAV,)))
        put("ugv_positions", real_table(self.ugv_positions, "initial.ugv_positions", (N_UGV, 2)))
        put("ugv_velocities", real_table(self.ugv_velocities, "initial.ugv_velocities", (N_UGV, 2)))
        if len(self.uav_disturbance) != N_UAV:
            raise DimensionError("uav.disturbance", f"expected {N_UAV} sinusoid sums, got {len(self.uav_disturbance)}")
        put("ugv_disturbance", _sinusoid_matrix(self.ugv_disturbance, "ugv.disturbance", (N_UGV, 2)))
        self._check_graph(a, b)
        self._check_distances()

    def _check_graph(self, a: np.ndarray, b: np.ndarray) -> None:
        if not _connected(a):
            raise GraphError("the follower graph is not connected (li2025 Assumption 2)")
        self.network.check_leader_reachability()
        ugv = slice(N_UAV, N_UAV + N_UGV)
        if not _connected(a[ugv, ugv]):
            raise GraphError("the UGV block of the graph is not connected: the UGVs' errors (37) use it")
        if not np.any(b[ugv] > 0):
            raise GraphError("no UGV is pinned to the leader: H_g = L_g + B_g of the UGVs' errors (37) is singular")

    def _check_distances(self) -> None:
        g = self.ugv
        offsets, start = np.array(self.ugv_offsets), np.array(self.ugv_positions)
        for i in range(N_UGV):
            for j in range(i + 1, N_UGV):
                gap = float(np.linalg.norm(offsets[i] - offsets[j]))
                if gap <= g.R_in:
                    raise SpecError("ugv.offsets", f"expected ‖Δ_{i + 1} − Δ_{j + 1}‖ > R_in = {g.R_in:g} "
                                                   f"(Assumption 4), got {gap:.6g}")
                gap = float(np.linalg.norm(start[i] - start[j]))
                if gap <= g.R_in:
                    raise SpecError("initial.ugv_positions", f"expected UGVs {i + 1} and {j + 1} to start farther "
                                                             f"apart than R_in = {g.R_in:g} (the RPF (35) is infinite "
                                                             f"inside), got {gap:.6g}")

    @property
    def network(self) -> Network:
        """Followers (UAVs, then UGVs) first, the leader last."""
        n = N_UAV + N_UGV
        matrix = np.zeros((n + 1, n + 1))
        matrix[:n, :n] = self.adjacency
        matrix[:n, n] = self.pinning
        return Network.from_adjacency(matrix, n_followers=n)

    @property
    def H(self) -> np.ndarray:
        """``L + B`` of the whole follower graph (the estimator's, Lemma 2)."""
        a = np.array(self.adjacency)
        return np.diag(a.sum(axis=1) + np.array(self.pinning)) - a

    @property
    def H_ugv(self) -> np.ndarray:
        """``L_g + B_g`` of the UGV block (the UGVs' errors (37))."""
        ugv = slice(N_UAV, N_UAV + N_UGV)
        a = np.array(self.adjacency)[ugv, ugv]
        return np.diag(a.sum(axis=1) + np.array(self.pinning)[ugv]) - a

    @classmethod
    def from_dict(cls, config: Mapping[str, Any]) -> LiProblem:
        """Read the layout of the module doc; a missing section or key takes the default's value."""
        if not isinstance(config, Mapping):
            raise SpecError("config", f"expected a table, got {config!r}")
        for section, table in config.items():
            if section not in _SECTIONS:
                raise SpecError(section, f"unknown section (expected one of {sorted(_SECTIONS)})")
            if not isinstance(table, Mapping):
                raise SpecError(section, f"expected a table, got {table!r}")
            keys = _SECTIONS[section]
            if keys is not None and set(table) - keys:
                raise SpecError(f"{section}.{sorted(set(table) - keys)[0]}", f"unknown key (expected {sorted(keys)})")
        base = _DEFAULTS
        get = lambda section: dict(config.get(section, {}))  # noqa: E731
        graph, leader, uav, ugv, initial = (get(s) for s in ("graph", "leader", "uav", "ugv", "initial"))
        objects = {}
        for name, cls_, table, drop in (("leader", LeaderMotion, leader, ()), ("uav", UavGains, uav,
                                                                                 ("offsets", "disturbance")),
                                        ("ugv", UgvGains, ugv, ("offsets", "disturbance"))):
            values = {**getattr(base, name).to_dict(), **{k: v for k, v in table.items() if k not in drop}}
            try:
                objects[name] = cls_.from_dict({k: tuple(v) if isinstance(v, list) else v for k, v in values.items()})
            except SpecError as error:
                raise prefixed(error, name) from None
            except TypeError as error:
                raise SpecError(name, str(error)) from None
        uav_disturbance = uav.get("disturbance", base.uav_disturbance)
        try:
            uav_disturbance = tuple(f if isinstance(f, SinusoidSum) else SinusoidSum.from_dict(f) for f in uav_disturbance)
        except SpecError as error:
            raise prefixed(error, "uav.disturbance") from None
        return cls(adjacency=graph.get("adjacency", base.adjacency), pinning=graph.get("pinning", base.pinning),
                   leader=objects["leader"], uav=objects["uav"], uav_offsets=uav.get("offsets", base.uav_offsets),
                   uav_disturbance=uav_disturbance, ugv=objects["ugv"],
                   ugv_offsets=ugv.get("offsets", base.ugv_offsets),
                   ugv_disturbance=ugv.get("disturbance", base.ugv_disturbance),
                   uav_positions=initial.get("uav_positions", base.uav_positions),
                   uav_headings=initial.get("uav_headings", base.uav_headings),
                   ugv_positions=initial.get("ugv_positions", base.ugv_positions),
                   ugv_velocities=initial.get("ugv_velocities", base.ugv_velocities))

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form (``from_dict(to_dict())`` gives an equal problem)."""
        lists = lambda rows: [list(r) if isinstance(r, tuple) else r for r in rows]  # noqa: E731
        return {
            "graph": {"adjacency": lists(self.adjacency), "pinning": list(self.pinning)},
            "leader": self.leader.to_dict(),
            "uav": {**self.uav.to_dict(), "offsets": lists(self.uav_offsets),
                    "disturbance": [f.to_dict() for f in self.uav_disturbance]},
            "ugv": {**self.ugv.to_dict(), "offsets": lists(self.ugv_offsets),
                    "disturbance": [[f.to_dict() for f in row] for row in self.ugv_disturbance]},
            "initial": {"uav_positions": lists(self.uav_positions), "uav_headings": list(self.uav_headings),
                        "ugv_positions": lists(self.ugv_positions), "ugv_velocities": lists(self.ugv_velocities)},
        }


def _connected(a: np.ndarray) -> bool:
    n = a.shape[0]
    seen, frontier = {0}, [0]
    while frontier:
        i = frontier.pop()
        for j in np.flatnonzero(a[i] > 0):
            if int(j) not in seen:
                seen.add(int(j))
                frontier.append(int(j))
    return len(seen) == n


_DEFAULTS = LiProblem.__new__(LiProblem)
for _name, _value in {
    "adjacency": _default_adjacency(), "pinning": (1.0, 0, 0, 0, 0, 0, 1.0, 0, 0),
    "leader": LeaderMotion(), "uav": UavGains(),
    # each UAV takes the vertex nearest its Table 1 start (the minimum total-distance assignment)
    "uav_offsets": _hexagon(4.0, (1, 2, 0, 5, 4, 3)), "uav_disturbance": _UAV_DISTURBANCE,
    "ugv": UgvGains(), "ugv_offsets": ((-4.0, -4.0), (4.0, -4.0), (0.0, 4.0)), "ugv_disturbance": _UGV_DISTURBANCE,
    # Table 1 with the signs that keep the six UAVs apart (the printed rows repeat [1, 3, 0] and [2, 0, 0])
    "uav_positions": ((1.0, 3.0, 0.0), (-1.0, 3.0, 0.0), (2.0, 0.0, 0.0), (1.0, -3.0, 0.0), (-1.0, -3.0, 0.0),
                      (-2.0, 0.0, 0.0)),
    "uav_headings": (0.0,) * N_UAV,
    # Table 1's UGV rows (0, 1), (0, 9), (4, 1); (0, 9) and (4, 1) are exactly the slots x0 + Δ3 and
    # x0 + Δ2, so the rows are read in slot order (docs/reconstruction/li2025.md; the printed order,
    # a head-on swap, is the example "table1-order")
    "ugv_positions": ((0.0, 1.0), (4.0, 1.0), (0.0, 9.0)), "ugv_velocities": ((0.0, 0.0),) * N_UGV,
}.items():
    object.__setattr__(_DEFAULTS, _name, _value)

#: §5.1 with our readings and choices (docs/reconstruction/li2025.md).
LI2025_PROBLEM = LiProblem(**{f.name: getattr(_DEFAULTS, f.name) for f in fields(LiProblem)})
_DEFAULTS = LI2025_PROBLEM
#: Comparative experiment 2: the leader on a straight line (``w0 = 0``).
LI2025_STRAIGHT_LINE = LiProblem.from_dict({"leader": {"turn_rate": 0.0}})
#: Table 1's UGV rows in their printed order: UGVs 2 and 3 must swap places head-on.
LI2025_TABLE1_ORDER = LiProblem.from_dict({"initial": {"ugv_positions": [[0.0, 1.0], [0.0, 9.0], [4.0, 1.0]]}})
