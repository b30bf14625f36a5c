"""The spec of the ``formation-uav-ugv`` design: li2025's problem and the simulation table.

:class:`FormationUavUgvSpec` is what a config (TOML) or a certificate's ``problem`` becomes
(docs/configs.md, ``formation-uav-ugv``): a :class:`~stability.li2025_problem.LiProblem` (the
sections ``[graph]``, ``[leader]``, ``[uav]``, ``[ugv]``, ``[initial]``, every one optional with
li2025 §5.1 as the default) and a ``[simulation]`` table (:class:`FormationSimulation`).
``to_dict`` writes every section in full, so ``LiProblem.from_dict(spec.to_dict())`` rebuilds the
problem (it reads and ignores ``simulation``).

The problem validates itself (errors name the field: ``ugv.R_in``, ``ugv.offsets``, ``ugv.p2`` …);
this module only adds the graph prefix to a :class:`~stability.errors.GraphError` and checks the
simulation table.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from decimal import Decimal, localcontext
from typing import Any, Mapping

from lmi_design.designs._common import check_keys, fixed_grid
from stability._checks import finite_number, grid_steps
from stability.errors import GraphError, SpecError
from stability.li2025_problem import LI2025_PROBLEM, LI2025_STRAIGHT_LINE, N_UGV, LiProblem

__all__ = ["FormationUavUgvSpec", "FormationSimulation", "gains_from_problem", "h_coefficients", "H_DIGITS"]

_SIMULATION_KEYS = ("t_end", "dt", "varpi")
_PROBLEM_SECTIONS = ("graph", "leader", "uav", "ugv", "initial")


@dataclass(frozen=True)
class FormationSimulation:
    """How ``design-gains simulate`` runs a ``formation-uav-ugv`` certificate, and Lemma 3's ``ϖ``.

    Not part of any guarantee.  ``varpi`` sets only Theorem 3's unproved number (check
    ``theorem3.t_max_unproved``), which the simulation's measured time is compared with; it lives
    here because li2025's problem has no section for a proof's free constant and
    ``LiProblem.from_dict`` must read the certificate's ``problem``.

    Parameters
    ----------
    t_end : float
        Horizon [s], ``> 0`` (default 150 s: the paper's convergence times are 72–120 s).
    dt : float
        Fixed step [s], ``> 0`` with ``t_end/dt`` an integer to 1e-9 (default 5e-3 s: converged to 2e-5 m, benchmarks/li2025_steps.py).
    varpi : float
        Lemma 3's ``ϖ ∈ (0, 1)`` (default 0.5, ours: the paper prints none).

    Examples
    --------
    >>> FormationSimulation.from_dict({}).to_dict(), FormationSimulation().steps
    ({'t_end': 150.0, 'dt': 0.005, 'varpi': 0.5}, 30000)
    >>> FormationSimulation.from_dict({"dt": 0.007})
    Traceback (most recent call last):
    ...
    stability.errors.SpecError: simulation.dt: expected t_end/dt an integer (t_end = 150), got dt = 0.007 (t_end/dt = 21428.6)
    """

    t_end: float = 150.0
    dt: float = 5e-3
    varpi: float = 0.5

    def __post_init__(self) -> None:
        # simulate takes t_end/dt steps: bounded before fixed_grid (t_end/dt may overflow there)
        t_end = finite_number(self.t_end, "simulation.t_end", low=0.0)
        grid_steps(t_end, finite_number(self.dt, "simulation.dt", low=0.0), "simulation.t_end", "steps (t_end/dt)")
        t_end, dt = fixed_grid(t_end, self.dt)
        object.__setattr__(self, "t_end", t_end)
        object.__setattr__(self, "dt", dt)
        object.__setattr__(self, "varpi", finite_number(self.varpi, "simulation.varpi", low=0.0, high=1.0))

    @property
    def steps(self) -> int:
        """``t_end/dt``, the number of fixed steps."""
        return round(self.t_end / self.dt)

    @classmethod
    def from_dict(cls, table: Any) -> "FormationSimulation":
        """Validate a ``[simulation]`` table (missing keys take the defaults; errors name the field)."""
        check_keys(table, set(_SIMULATION_KEYS), "simulation")
        return cls(**dict(table))

    def to_dict(self) -> dict:
        """Every field, always (the certificate states the horizon and the ϖ it used)."""
        return {"t_end": self.t_end, "dt": self.dt, "varpi": self.varpi}


@dataclass(frozen=True)
class FormationUavUgvSpec:
    """Spec of the ``formation-uav-ugv`` design (li2025: fixed-time UAV–UGV formation with an
    estimator, collision avoidance, saturation, actuator attacks and disturbances).

    Attributes
    ----------
    problem : LiProblem
        Graph, leader, UAV and UGV gains and offsets, disturbances, start (default
        :data:`~stability.li2025_problem.LI2025_PROBLEM`, §5.1 with our graph and choices).
    simulation : FormationSimulation

    Examples
    --------
    >>> spec = FormationUavUgvSpec.from_dict({"leader": {"turn_rate": 0.0}, "simulation": {"t_end": 120.0}})
    >>> spec.is_straight_line, spec.simulation.steps, spec.n_ugv
    (True, 24000, 3)
    >>> FormationUavUgvSpec.from_dict(spec.to_dict()) == spec
    True
    >>> FormationUavUgvSpec.from_dict({"ugv": {"R_in": 6.0}})
    Traceback (most recent call last):
    ...
    stability.errors.SpecError: ugv.R_in: expected R_in < R_out = 6, got 6
    """

    problem: LiProblem = LI2025_PROBLEM
    simulation: FormationSimulation = field(default_factory=FormationSimulation)

    def __post_init__(self) -> None:
        if not isinstance(self.problem, LiProblem):
            raise SpecError("problem", f"expected a LiProblem, got {type(self.problem).__name__}")
        if not isinstance(self.simulation, FormationSimulation):
            raise SpecError("simulation", f"expected a FormationSimulation, got {type(self.simulation).__name__}")

    @classmethod
    def from_dict(cls, config: Mapping[str, Any]) -> "FormationUavUgvSpec":
        """Build from a config mapping (a TOML file's tables); errors name the field.

        Raises
        ------
        SpecError
            Unknown section or key, a value out of range (``ugv.R_in``, ``ugv.offsets``, ``ugv.p2``,
            ``ugv.q2``, ``initial.ugv_positions``, ``simulation.dt`` …);
            :class:`~stability.errors.DimensionError` for wrong shapes.
        GraphError
            ``graph: the follower graph is not connected …``, ``graph: follower k is not reachable …``
            (no follower pinned), ``graph: no UGV is pinned …``.
        """
        check_keys(config, set(_PROBLEM_SECTIONS) | {"simulation"}, "")
        simulation = FormationSimulation.from_dict(config.get("simulation", {}))
        try:
            problem = LiProblem.from_dict({k: v for k, v in config.items() if k != "simulation"})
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
    def n_ugv(self) -> int:
        """The UGVs (three in li2025)."""
        return N_UGV

    @property
    def is_paper_problem(self) -> bool:
        """Whether the problem is §5.1 (with our graph for the missing Figure 3 and our leader)."""
        return self.problem == LI2025_PROBLEM

    @property
    def is_straight_line(self) -> bool:
        """Whether the problem is comparative experiment 2 (§5.1 with the leader on a line)."""
        return self.problem == LI2025_STRAIGHT_LINE


#: Decimal digits of :func:`h_coefficients`' arithmetic (the result is then rounded once, to float64).
H_DIGITS = 40


def h_coefficients(ugv: Any) -> tuple[float, float]:
    """``a``, ``b`` of li2025 (41): ``a = (r0 − μ2)/(r0 − 1) δ^{μ2−1}``, ``b = (μ2 − 1)/(r0 − 1) δ^{μ2−r0}``.

    They make ``h`` and its slope ``ν2`` (45) continuous at ``|e| = δ``.  The certificate states them
    in ``gains`` and verify compares them exactly, so they are computed without a float64 ``pow``
    (libm's, whose last bit differs between platforms): in decimal arithmetic at :data:`H_DIGITS`
    digits from the exact values of the stored doubles ``r0``, ``μ2 = m2/n2`` and ``δ`` (Python's
    ``decimal``, the same software arithmetic on every platform), then rounded once to the nearest
    float64 — the correctly rounded value of the formula, as good as any float64 evaluation and the
    same float everywhere.  Nearest, not directed: no condition or bound uses ``a``, ``b`` (the
    controller evaluates (41) itself, ``sims.li2025_ugv_law``), so neither side is safer.

    Examples
    --------
    >>> from stability.li2025_problem import UgvGains
    >>> g = UgvGains()
    >>> a, b = h_coefficients(g)
    >>> abs(a * g.delta + b * g.delta ** g.r0 - g.delta ** g.mu2) < 1e-12  # h continuous at δ
    True
    >>> a, b
    (6.468586592953275, -24.38975272752874)
    """
    with localcontext() as context:
        context.prec = H_DIGITS
        r0, mu2, delta = Decimal(ugv.r0), Decimal(ugv.mu2), Decimal(ugv.delta)
        a = (r0 - mu2) / (r0 - 1) * delta ** (mu2 - 1)
        b = (mu2 - 1) / (r0 - 1) * delta ** (mu2 - r0)
    return float(a), float(b)


def gains_from_problem(problem: LiProblem) -> dict:
    """The certificate's ``gains``: every field of the problem's ``UavGains`` (``uav``) and ``UgvGains``
    (``ugv``), with the UGVs' derived ``mu1 = m1/n1``, ``mu2 = m2/n2`` (IEEE divisions) and ``h_a``,
    ``h_b`` of (41) (:func:`h_coefficients`: decimal arithmetic, no libm) — every number the same float
    on every platform, so verify compares them exactly.

    Examples
    --------
    >>> g = gains_from_problem(LI2025_PROBLEM)
    >>> g["uav"]["C"], g["ugv"]["mu1"], round(g["ugv"]["mu2"], 6), round(g["ugv"]["h_a"], 4)
    ([3.0, 2.0, 2.2], 1.5, 0.394737, 6.4686)
    """
    h_a, h_b = h_coefficients(problem.ugv)
    ugv = problem.ugv
    return {"uav": problem.uav.to_dict(),
            "ugv": {**ugv.to_dict(), "mu1": ugv.mu1, "mu2": ugv.mu2, "h_a": h_a, "h_b": h_b}}
