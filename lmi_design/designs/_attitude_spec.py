"""The spec of the ``attitude-selftriggered`` design: wu2025's problem and the simulation horizon.

:class:`AttitudeSelftriggeredSpec` is what a config (TOML) or a certificate's ``problem`` becomes
(docs/configs.md, ``attitude-selftriggered``): a
:class:`~stability.wu2025_problem.AttitudeProblem` (the sections ``[graph]``, ``[model]``,
``[bounds]``, ``[leader]``, ``[initial]``, ``[gains]``, every one optional with wu2025 §4 as the
default) and a ``[simulation]`` table (:class:`AttitudeSimulation`).  ``to_dict`` writes every
section in full, so ``AttitudeProblem.from_dict(spec.to_dict())`` rebuilds the problem (it ignores
``simulation``).

The problem validates itself (errors name the field: ``gains.c``, ``bounds.angle_lower[0]`` …);
this module only adds the graph prefix to a :class:`~stability.errors.GraphError` and checks the
simulation table.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Mapping

from lmi_design.designs._common import check_keys, fixed_grid
from stability._checks import finite_number, grid_steps, real_array
from stability.errors import GraphError, SpecError
from stability.limits import check_size
from stability.wu2025_problem import WU2025_PROBLEM, AttitudeProblem

__all__ = ["AttitudeSelftriggeredSpec", "AttitudeSimulation", "gains_from_problem"]

_SIMULATION_KEYS = ("t_end", "dt")
_PROBLEM_SECTIONS = ("graph", "model", "bounds", "leader", "initial", "gains")


@dataclass(frozen=True)
class AttitudeSimulation:
    """How ``design-gains simulate`` runs an ``attitude-selftriggered`` certificate.

    Not part of the closed-loop guarantee; ``t_end`` also sets the horizon of the leader's
    Assumption 2 check (its grid covers ``[0, t_end]``).

    Parameters
    ----------
    t_end : float
        Horizon [s], ``> 0`` (default 20 s, wu2025 §4's: its time-triggered count is 20 001 samples).
    dt : float
        Fixed step [s], ``> 0`` with ``t_end/dt`` an integer to 1e-9 (default 0.001 s, §4's).

    Examples
    --------
    >>> AttitudeSimulation.from_dict({}).to_dict(), AttitudeSimulation().steps
    ({'t_end': 20.0, 'dt': 0.001}, 20000)
    >>> AttitudeSimulation.from_dict({"dt": 0.003})
    Traceback (most recent call last):
    ...
    stability.errors.SpecError: simulation.dt: expected t_end/dt an integer (t_end = 20), got dt = 0.003 (t_end/dt = 6666.67)
    """

    t_end: float = 20.0
    dt: float = 0.001

    def __post_init__(self) -> None:
        from lmi_design.designs._attitude_conditions import LEADER_GRID_STEP  # imports this module

        # The work grows with t_end: the design checks the leader on a 1 ms grid of [0, t_end] and
        # simulate takes t_end/dt steps; bound both before fixed_grid (t_end/dt may overflow there).
        t_end = finite_number(self.t_end, "simulation.t_end", low=0.0)
        dt = finite_number(self.dt, "simulation.dt", low=0.0)
        grid_steps(t_end, LEADER_GRID_STEP, "simulation.t_end", "leader-check grid points (t_end / 1 ms)")
        grid_steps(t_end, dt, "simulation.t_end", "steps (t_end/dt)")
        t_end, dt = fixed_grid(t_end, dt)
        object.__setattr__(self, "t_end", t_end)
        object.__setattr__(self, "dt", dt)

    @property
    def steps(self) -> int:
        """``t_end/dt``, the number of fixed steps."""
        return round(self.t_end / self.dt)

    @classmethod
    def from_dict(cls, table: Any) -> "AttitudeSimulation":
        """Validate a ``[simulation]`` table (missing keys take the defaults; errors name the field)."""
        check_keys(table, set(_SIMULATION_KEYS), "simulation")
        return cls(**dict(table))

    def to_dict(self) -> dict:
        """Both fields, always (the certificate states the horizon it checked)."""
        return {"t_end": self.t_end, "dt": self.dt}


@dataclass(frozen=True)
class AttitudeSelftriggeredSpec:
    """Spec of the ``attitude-selftriggered`` design (wu2025: fuzzy adaptive fixed-time bipartite
    consensus of quadrotor attitudes with deferred constraints and self-triggered inputs).

    Attributes
    ----------
    problem : AttitudeProblem
        The graph, model, bounds, leader, initial state and gains (default
        :data:`~stability.wu2025_problem.WU2025_PROBLEM`, wu2025 §4 with our graph).
    simulation : AttitudeSimulation

    Examples
    --------
    >>> spec = AttitudeSelftriggeredSpec.from_dict({"simulation": {"t_end": 10.0}})
    >>> spec.problem == WU2025_PROBLEM, spec.simulation.steps, spec.n_followers
    (True, 10000, 4)
    >>> AttitudeSelftriggeredSpec.from_dict(spec.to_dict()) == spec
    True
    >>> AttitudeSelftriggeredSpec.from_dict({"gains": {"c": 1.2}})
    Traceback (most recent call last):
    ...
    stability.errors.SpecError: gains.c: expected a finite number in (0, 1), got 1.2
    """

    problem: AttitudeProblem = WU2025_PROBLEM
    simulation: AttitudeSimulation = field(default_factory=AttitudeSimulation)

    def __post_init__(self) -> None:
        if not isinstance(self.problem, AttitudeProblem):
            raise SpecError("problem", f"expected an AttitudeProblem, got {type(self.problem).__name__}")
        if not isinstance(self.simulation, AttitudeSimulation):
            raise SpecError("simulation", f"expected an AttitudeSimulation, got {type(self.simulation).__name__}")

    @classmethod
    def from_dict(cls, config: Mapping[str, Any]) -> "AttitudeSelftriggeredSpec":
        """Build from a config mapping (a TOML file's tables); errors name the field.

        Raises
        ------
        SpecError
            Unknown section or key, a value out of range (``gains.c``, ``gains.T_star``,
            ``bounds.angle_lower[0]``, ``simulation.dt`` …); :class:`~stability.errors.DimensionError`
            for wrong shapes.
        GraphError
            ``graph: follower k is not reachable …`` (no spanning tree rooted at the leader), or a
            graph that is not structurally balanced.
        """
        check_keys(config, set(_PROBLEM_SECTIONS) | {"simulation"}, "")
        simulation = AttitudeSimulation.from_dict(config.get("simulation", {}))
        graph = config.get("graph", {})
        for key in ("pinning", "adjacency"):  # N + 1 agents, checked before anything N×N is read or built
            if isinstance(graph, Mapping) and isinstance(graph.get(key), (list, tuple)):
                check_size(len(graph[key]) + 1, "max_agents", f"graph.{key}", "agents (followers + the leader)")
        if isinstance(graph, Mapping) and "pinning" in graph:
            # read here so that an entry is named graph.pinning[k] (the problem reads it as a 1×N table)
            real_array(graph["pinning"], "graph.pinning", (None,))
        try:
            problem = AttitudeProblem.from_dict({k: v for k, v in config.items() if k != "simulation"})
        except GraphError as exc:  # the problem's message names the agents, not the section
            raise GraphError(f"graph: {exc}") from None
        except SpecError as exc:  # the Network's own checks (a weight or degree too large) name "adjacency"
            if exc.field == "adjacency":
                raise exc.renamed("graph.adjacency") from None
            raise
        return cls(problem, simulation)

    def to_dict(self) -> dict:
        """The certificate's ``problem``: every section of the problem in full, and ``simulation``."""
        return {**self.problem.to_dict(), "simulation": self.simulation.to_dict()}

    @property
    def n_followers(self) -> int:
        """``N``."""
        return self.problem.n_followers

    @property
    def is_paper_problem(self) -> bool:
        """Whether the problem is wu2025 §4 (with our graph for the missing Figure 1)."""
        return self.problem == WU2025_PROBLEM


def gains_from_problem(problem: AttitudeProblem) -> dict:
    """The certificate's ``gains``: every field of the problem's
    :class:`~stability.wu2025_parameters.Wu2025Gains` and ``iota``, the derived ``ı`` per follower,
    (angle, rate) and axis (N × 2 × 3, :meth:`AttitudeProblem.iota`: IEEE arithmetic of the problem's
    numbers, no libm, so the same floats on every platform and verify compares them exactly).

    Examples
    --------
    >>> g = gains_from_problem(WU2025_PROBLEM)
    >>> g["c"], g["Fv"], len(g["iota"]), round(g["iota"][1][0][0], 6)
    (0.996003996003996, 10.0, 4, 0.233333)
    """
    return {**problem.gains.to_dict(), "iota": problem.iota().tolist()}
