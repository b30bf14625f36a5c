"""The spec of the ``bipartite-switching`` design: topologies, Theorem 1's parameters, the simulation setup.

:class:`BipartiteSwitchingSpec` is what a config (TOML) or a certificate's ``problem`` becomes;
:func:`spec_from_config` applies the CLI's overrides (``--topologies FILE``, ``--dwell-time``).
The optional ``[simulation]`` table (:class:`SimulationSetup`) says how ``design-gains simulate``
runs the closed loop; it is not part of the guarantee.
"""

from __future__ import annotations

import tomllib  # noqa: F401  (the examples read the embedded config with it)
from dataclasses import dataclass, field
from typing import Any, Mapping

from lmi_design.designs._common import prefixed
from stability._checks import finite_number, grid_steps, nested_floats, real_array
from stability.errors import DimensionError, GraphError, SpecError
from stability.limits import parse_toml
from stability.kang2025_theorem import BipartiteControlParameters
from stability.switching_topologies import KANG2025_TOPOLOGIES, SwitchingTopologies, load_topologies

__all__ = ["BipartiteSwitchingSpec", "SimulationSetup", "spec_from_config"]

_SIMULATION_KEYS = ("t_end", "dt", "p0", "v0", "amplitude", "frequency", "regularisation")


@dataclass(frozen=True, eq=False)
class SimulationSetup:
    """How ``design-gains simulate`` runs a ``bipartite-switching`` certificate (not part of the guarantee).

    Every field is optional; what is left out takes the scenario's default
    (:mod:`sims.bipartite_certificate`: kang2025 §4's Tables 2–4 for the embedded topologies, drawn
    reproducibly otherwise).

    Parameters
    ----------
    t_end : float, optional
        Horizon in seconds (default three dwell intervals).
    dt : float, optional
        ROS2 step; ``T_c/dt`` must be an integer (default ``5e-4``).
    p0, v0 : array_like, shape (N + M, n), optional
        Initial positions and velocities, followers first.
    amplitude, frequency : array_like, shape (N, n), optional
        The followers' unknown dynamics ``g_ic = A_ic v_ic sin(f_ic p_iy)`` (kang2025 Table 4).
    regularisation : float, optional
        ``e`` of Remark 7 in ``φ/(‖φ‖² + e)`` (default ``1e-3``).

    Examples
    --------
    >>> SimulationSetup.from_dict({"t_end": 12.0}, n_followers=8, n_leaders=4).to_dict()
    {'t_end': 12.0}
    >>> SimulationSetup.from_dict({"p0": [[0.0, 1.0]]}, n_followers=8, n_leaders=4)
    Traceback (most recent call last):
    ...
    stability.errors.DimensionError: simulation.p0: expected 12 rows (one row per agent, followers first), got 1
    """

    t_end: float | None = None
    dt: float | None = None
    p0: tuple | None = None
    v0: tuple | None = None
    amplitude: tuple | None = None
    frequency: tuple | None = None
    regularisation: float | None = None

    @classmethod
    def from_dict(cls, table: Any, *, n_followers: int, n_leaders: int) -> "SimulationSetup":
        """Validate a ``[simulation]`` table against the topologies' agent counts (errors name the field)."""
        if not isinstance(table, Mapping):
            raise SpecError("simulation", f"expected a table, got {type(table).__name__}")
        unknown = sorted(set(table) - set(_SIMULATION_KEYS))
        if unknown:
            raise SpecError(f"simulation.{unknown[0]}", f"unknown key; expected one of {', '.join(_SIMULATION_KEYS)}")
        values: dict[str, Any] = {}
        for key in ("t_end", "dt", "regularisation"):
            if key in table:
                values[key] = finite_number(table[key], f"simulation.{key}", low=0.0)
        n = None
        for key, rows, what in (("p0", n_followers + n_leaders, "one row per agent, followers first"),
                                ("v0", n_followers + n_leaders, "one row per agent, followers first"),
                                ("amplitude", n_followers, "one row per follower"),
                                ("frequency", n_followers, "one row per follower")):
            if key not in table:
                continue
            # strict (no bool or string coerced), the coordinates bounded like a state dimension
            array = real_array(table[key], f"simulation.{key}", (rows, n), limit=("max_states", "coordinates"),
                               why=f" ({what})")
            if array.shape[1] < 2:
                raise DimensionError(f"simulation.{key}", f"expected at least 2 coordinates (g uses p_iy), got {array.shape[1]}")
            n = array.shape[1]
            values[key] = nested_floats(array)
        return cls(**values)

    def to_dict(self) -> dict:
        """The ``[simulation]`` table (only the fields that were given)."""
        out: dict[str, Any] = {}
        for key in _SIMULATION_KEYS:
            value = getattr(self, key)
            if value is not None:
                out[key] = [list(row) for row in value] if isinstance(value, tuple) else value
        return out


@dataclass(frozen=True, eq=False)
class BipartiteSwitchingSpec:
    """Spec of the ``bipartite-switching`` design.

    Config (docs/configs.md): optional ``simulation`` (:class:`SimulationSetup`); ``topologies`` — the
    string ``"kang2025"`` (the embedded example,
    :data:`stability.switching_topologies.KANG2025_TOPOLOGIES`) or a table with ``followers``,
    ``leaders`` and ``[[topologies.topology]]`` tables of ``edges`` (the form
    :func:`~stability.switching_topologies.load_topologies` reads); ``parameters`` — every field
    of :class:`~stability.kang2025_theorem.BipartiteControlParameters` (``dwell_time`` is ``T_c``).

    Examples
    --------
    >>> from lmi_design.registry import example_text
    >>> config = tomllib.loads(example_text("bipartite-switching"))
    >>> spec = BipartiteSwitchingSpec.from_dict(config)
    >>> spec.topologies.names, spec.parameters.dwell_time
    (('sigma1', 'sigma2'), 6.0)
    >>> BipartiteSwitchingSpec.from_dict({**config, "colour": 1})
    Traceback (most recent call last):
    ...
    stability.errors.SpecError: colour: unknown key; expected one of parameters, simulation, topologies
    """

    topologies: SwitchingTopologies
    parameters: BipartiteControlParameters
    simulation: SimulationSetup = field(default_factory=SimulationSetup)

    @classmethod
    def from_dict(cls, config: Mapping[str, Any]) -> "BipartiteSwitchingSpec":
        """Build from a config mapping (a TOML file's tables); errors name the field.

        Raises
        ------
        SpecError
            Unknown or missing key, value out of range (``parameters.a``, ``parameters.chi`` …),
            malformed topology (``topologies.topology[0].edges[3]`` …).
        GraphError
            A topology that is not structurally balanced (the negative cycle is named), has
            directed follower links, a follower no leader reaches, or another bipartition.
        """
        if not isinstance(config, Mapping):
            raise SpecError("config", f"expected a table, got {type(config).__name__}")
        allowed = ("parameters", "simulation", "topologies")
        unknown = sorted(set(config) - set(allowed))
        if unknown:
            raise SpecError(unknown[0], f"unknown key; expected one of {', '.join(allowed)}")
        for key in ("parameters", "topologies"):
            if key not in config:
                raise SpecError(key, "missing" + (" (a table, or \"kang2025\")" if key == "topologies" else " table"))
        source = config["topologies"]
        if isinstance(source, str):
            if source != "kang2025":
                raise SpecError("topologies", f"expected \"kang2025\" or a table, got {source!r}")
            source = KANG2025_TOPOLOGIES
        elif not isinstance(source, Mapping):
            raise SpecError("topologies", f"expected \"kang2025\" or a table, got {type(source).__name__}")
        try:
            topologies = load_topologies(source)
        except SpecError as exc:
            raise prefixed(exc, "topologies") from None
        except GraphError as exc:
            raise GraphError(f"topologies: {exc}") from None
        parameters = config["parameters"]
        try:
            params = BipartiteControlParameters.from_dict(parameters)
        except SpecError as exc:
            if exc.field == "parameters":
                raise
            raise prefixed(exc, "parameters") from None
        simulation = SimulationSetup.from_dict(config.get("simulation", {}), n_followers=topologies.n_followers,
                                               n_leaders=topologies.n_leaders)
        horizon = simulation.t_end if simulation.t_end is not None else 3 * params.dwell_time
        if simulation.dt is not None and simulation.dt > horizon:
            raise SpecError("simulation.dt", f"expected a step ≤ the horizon t_end = {horizon:g}"
                                             f"{'' if simulation.t_end is not None else ' (three dwell intervals)'}, "
                                             f"got {simulation.dt:g}")
        if simulation.dt is not None:
            grid_steps(horizon, simulation.dt, "simulation.t_end", "steps (t_end/dt)")
        return cls(topologies, params, simulation)

    def to_dict(self) -> dict:
        """The certificate's ``problem``: the topologies in full (never a name), all parameters and the
        ``simulation`` table when one was given."""
        out = {"topologies": self.topologies.to_dict(), "parameters": self.parameters.to_dict()}
        simulation = self.simulation.to_dict()
        if simulation:
            out["simulation"] = simulation
        return out

    def with_dwell_time(self, dwell_time: float) -> "BipartiteSwitchingSpec":
        """The same spec with another ``T_c``."""
        try:
            params = BipartiteControlParameters.from_dict({**self.parameters.to_dict(), "dwell_time": dwell_time})
        except SpecError as exc:
            raise prefixed(exc, "parameters") from None
        return BipartiteSwitchingSpec(self.topologies, params, self.simulation)

    @property
    def is_kang2025_example(self) -> bool:
        """Whether the topologies are the embedded kang2025 ones (then the paper's numbers apply)."""
        return self.topologies.to_dict() == load_topologies(KANG2025_TOPOLOGIES).to_dict()


def spec_from_config(config: Mapping[str, Any], *, topologies_text: str | None = None,
                     dwell_time: float | None = None) -> BipartiteSwitchingSpec:
    """The spec of a config with the CLI's overrides (``--topologies FILE`` text, ``--dwell-time``).

    Raises
    ------
    SpecError
        ``--topologies`` for a file that is not valid TOML; as :meth:`BipartiteSwitchingSpec.from_dict`.
    """
    config = dict(config)
    if topologies_text is not None:
        # the bounded reader (depth, digits, magnitude, non-finite), as for the config itself
        config["topologies"] = parse_toml(topologies_text, what="--topologies")
    if dwell_time is not None:
        parameters = config.get("parameters")
        if not isinstance(parameters, Mapping):
            raise SpecError("parameters", "missing table")
        config["parameters"] = {**parameters, "dwell_time": dwell_time}
    return BipartiteSwitchingSpec.from_dict(config)


