"""Design ``containment-delay``: observer-based robust containment under delays (zhou2025).

The four pieces of the pattern: :class:`ContainmentDelaySpec`, :func:`design`, :func:`rebuild`
and the scenario :mod:`sims.containment_delay`. :func:`max_delay` bisects the largest τ2 the
designed gains tolerate.

What a certificate of this design guarantees (docs/derivations/containment_delay.md (C7)): for
the agents (1) with the protocol (2) and the stored G1, G2, every ``H(t)`` with ``‖H(t)‖ ≤ 1`` common
to all agents, every nonlinearity with the stored Lipschitz constant and the stored constant delays,
the followers' hull deviations ``e = x_F − (W ⊗ I) x_L`` and observer errors satisfy

    ‖β(t)‖ ≤ c e^{−αt} ‖β(0)‖ + κ sup_s ‖d(s)‖,   ‖d‖ ≤ √M · ℓ · sup spread(leaders)

(constant initial history), where ``d`` is the Jensen gap of the nonlinearity on the leaders. Every
follower's distance to the leaders' convex hull is at most ``‖e_k‖ ≤ ‖β‖``. Containment is
asymptotic when the leaders' spread tends to zero (then ``d → 0``), and otherwise holds up to the
radius ``κ √M ℓ Δ`` for a leader spread bounded by ``Δ``.

The certificate is closed (issue 19): every number in ``bounds`` is proved. ``lyapunov_floor`` ρ and
``transient_constant`` c are stated constants proved by the conditions ``P>rho`` and ``transient``;
``transient_gain`` c = √(c_T/ρ), ``ultimate_gain`` κ, ``radius_per_leader_spread`` and
``containment_radius`` are recomputed from them, γ and the problem in exact rationals and stated
rounded up; ``tau1``, ``tau2`` and ``decay_rate`` restate the problem. There are no estimates.
``checks`` holds one entry per condition and the ``guarantee`` in words; the synthesis' history and
the residuals are the solver's report (``solver.synthesis``, ``solver.residuals``).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field, replace
from fractions import Fraction
from typing import Any, Callable, Mapping

import numpy as np

from lmi_design.certificate import Certificate
from lmi_design.designs._closed_form import field_claims
from lmi_design.designs._common import check_keys, largest_accepted, round_up, same_json, section_claims
from lmi_design.conditions import ConditionSet, MatrixCondition, Term
from lmi_design.containment import ContainmentPlant, closed_loop
from lmi_design.containment_synthesis import nominal_gains
from lmi_design.designs._containment_formulations import (
    FORMULATIONS,
    Formulation,
    formulation_for,
    graph_weights,
    resolve_formulation,
    structure_for,
)
from lmi_design.registry import Claim, DesignEntry, Rebuilt
from lmi_design.solve import DEFAULT_SOLVER, SOLVERS, solve_conditions
from stability._checks import grid_steps, nested_floats, prefixed, real_array
from stability.errors import InfeasibleError, SpecError
from stability.limits import check_size
from stability.network import Network
from stability.teams import TEAM_SHAPES, team_edges

__all__ = [
    "ContainmentDelaySpec",
    "DesignOptions",
    "Nonlinearity",
    "SimulationSetup",
    "MaxDelayOutcome",
    "design",
    "draft_certificate",
    "rebuild",
    "certify_gains",
    "max_delay",
    "synthesise",
    "graph_weights",
    "structure_for",
    "formulation_for",
    "FORMULATIONS",
    "LYAPUNOV_FORMS",
    "DESIGN",
]

#: ``paper``: one P1 for both error blocks with P1 B = B P (zhou2025 Theorem 1); ``blocks``: separate
#: identical agent blocks for the hull deviation and the observer error; ``full``: one unstructured P.
LYAPUNOV_FORMS = ("paper", "blocks", "full")
MULTIPLIERS = ("diagonal", "full", "scalar")

_SECTIONS = {
    "system": {"A", "B", "C", "D"},
    "uncertainty": {"E", "F1", "F2"},
    "nonlinearity": {"kind", "gain", "lipschitz"},
    "delays": {"tau1", "tau2"},
    "network": {"followers", "leaders", "edges", "team"},
    "design": {"solver", "formulation", "lyapunov", "multiplier", "decay", "iterations", "margin", "nominal_scale",
               "G1", "G2", "leader_spread"},
    "simulation": {"t_end", "dt", "x0", "phi0", "uncertainty", "observer"},
}
_REQUIRED = {"system": ("A", "B", "C", "D"), "uncertainty": ("E", "F1", "F2"), "delays": ("tau1", "tau2"),
             "network": ("followers", "leaders")}
#: The options of ``[network] team`` (stability.teams.team_edges), generating the edges instead of listing them.
_TEAM_KEYS = {"shape", "seed", "weight", "bidirectional", "columns", "extra_edges", "leader_links"}


def _number(value: Any, field: str, *, low: float = -math.inf, strict: bool = False) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) \
            or value < low or (strict and value == low):
        bound = f"> {low}" if strict else f"≥ {low}"
        raise SpecError(field, f"expected a finite number {bound}, got {value!r}")
    return float(value)


@dataclass(frozen=True)
class Nonlinearity:
    """``g(x) = gain · sin(x)`` componentwise (``kind = "sin"``) or ``g = 0`` (``kind = "none"``).

    ``lipschitz`` is the constant the certificate relies on; it must be at least ``|gain|`` (the
    Lipschitz constant of ``gain · sin``), larger values are allowed (more conservative).
    """

    kind: str = "sin"
    gain: float = 0.5
    lipschitz: float = 0.5

    def __post_init__(self) -> None:
        if self.kind not in ("sin", "none"):
            raise SpecError("nonlinearity.kind", f"expected 'sin' or 'none', got {self.kind!r}")
        gain = _number(self.gain, "nonlinearity.gain")
        lipschitz = _number(self.lipschitz, "nonlinearity.lipschitz", low=0.0)
        needed = abs(gain) if self.kind == "sin" else 0.0
        if lipschitz < needed:
            raise SpecError("nonlinearity.lipschitz",
                            f"expected ≥ |gain| = {needed} (the Lipschitz constant of gain·sin), got {lipschitz}")
        object.__setattr__(self, "gain", gain)
        object.__setattr__(self, "lipschitz", lipschitz)

    def __call__(self, x: np.ndarray) -> np.ndarray:
        """Evaluate ``g`` elementwise."""
        return self.gain * np.sin(x) if self.kind == "sin" else np.zeros_like(x)


@dataclass(frozen=True, kw_only=True)
class DesignOptions:
    """How the gains are found and certified (the config's ``[design]`` table).

    Parameters
    ----------
    solver : str
        One of :data:`lmi_design.solve.SOLVERS`.
    formulation : {"full", "scaled", "auto"}
        The condition: ``full``, the team's LMI of 10·M·n rows (docs/derivations/containment_delay.md
        (C6)); ``scaled``, one agent's LMI and two graph facts, the same size for any team
        (docs/derivations/containment_scaled.md); ``auto`` (default) picks ``full`` up to 2·M·n = 32
        closed-loop states and ``scaled`` above. A spec holds the resolved choice.
    lyapunov : {"paper", "blocks", "full"}
        Structure of the LKF matrices of the full condition (:data:`LYAPUNOV_FORMS`); the scaled
        condition's agent matrices are unstructured.
    multiplier : {"diagonal", "full", "scalar"}
        How the δ scalars of Lemma 2 are chosen in the full condition: one per agent block, a full
        commuting Θ, or one δ (the scaled condition has one per uncertainty block, derivation (S4)).
    decay : float
        Decay rate α > 0 proved by the functional.
    iterations : int
        Alternating steps (A: LKF matrices, B: gains) after the nominal design.
    margin : float
        Smallest solver margin accepted before verification (≥ 0; verification decides anyway).
    nominal_scale : float
        Gain scale ``c`` of the nominal (delay-free Riccati) design.
    G1, G2 : array_like or None
        Fixed gains to certify instead of synthesising (both or neither).
    leader_spread : float or None
        An assumed bound ``Δ`` on the leaders' spread ``max ‖x_i − x_j‖``; the certificate then
        states the containment radius ``κ √M ℓ Δ``.
    """

    solver: str = DEFAULT_SOLVER
    formulation: str = "auto"
    lyapunov: str = "blocks"
    multiplier: str = "diagonal"
    decay: float = 0.02
    iterations: int = 3
    margin: float = 0.0
    nominal_scale: float = 0.5
    G1: Any = None
    G2: Any = None
    leader_spread: float | None = None

    def __post_init__(self) -> None:
        if self.solver not in SOLVERS:
            raise SpecError("design.solver", f"expected one of {', '.join(SOLVERS)}, got {self.solver!r}")
        if self.formulation not in FORMULATIONS:
            raise SpecError("design.formulation",
                            f"expected one of {', '.join(FORMULATIONS)}, got {self.formulation!r}")
        if self.lyapunov not in LYAPUNOV_FORMS:
            raise SpecError("design.lyapunov", f"expected one of {', '.join(LYAPUNOV_FORMS)}, got {self.lyapunov!r}")
        if self.multiplier not in MULTIPLIERS:
            raise SpecError("design.multiplier", f"expected one of {', '.join(MULTIPLIERS)}, got {self.multiplier!r}")
        _number(self.decay, "design.decay", low=0.0, strict=True)
        if isinstance(self.iterations, bool) or not isinstance(self.iterations, int) or not 0 <= self.iterations <= 50:
            raise SpecError("design.iterations", f"expected an integer 0 … 50, got {self.iterations!r}")
        _number(self.margin, "design.margin", low=0.0)
        _number(self.nominal_scale, "design.nominal_scale", low=0.0, strict=True)
        if (self.G1 is None) != (self.G2 is None):
            raise SpecError("design.G1" if self.G1 is None else "design.G2", "give both G1 and G2, or neither")
        if self.leader_spread is not None:
            _number(self.leader_spread, "design.leader_spread", low=0.0)


@dataclass(frozen=True, kw_only=True)
class SimulationSetup:
    """The closed-loop run ``design-gains simulate`` performs (not part of the guarantee).

    ``x0`` (N×n, followers first) and ``phi0`` (M×n) are constant initial histories;
    ``uncertainty`` is ``"paper"`` (``H(t) = diag(0.1 sin t, 0.1, …)``) or ``"none"``; ``observer``
    is ``"paper"`` (protocol (2) as printed, with the true ``A + ΔA``, ``B + ΔB``) or ``"nominal"``.
    """

    t_end: float = 30.0
    dt: float | None = None
    x0: Any = None
    phi0: Any = None
    uncertainty: str = "paper"
    observer: str = "paper"

    def __post_init__(self) -> None:
        _number(self.t_end, "simulation.t_end", low=0.0, strict=True)
        if self.dt is not None:
            _number(self.dt, "simulation.dt", low=0.0, strict=True)
            if self.dt > self.t_end:
                raise SpecError("simulation.dt", f"expected a step ≤ t_end = {self.t_end:g}, got {self.dt:g}")
            grid_steps(self.t_end, self.dt, "simulation.t_end", "steps (t_end/dt)")
        if self.uncertainty not in ("paper", "none"):
            raise SpecError("simulation.uncertainty", f"expected 'paper' or 'none', got {self.uncertainty!r}")
        if self.observer not in ("paper", "nominal"):
            raise SpecError("simulation.observer", f"expected 'paper' or 'nominal', got {self.observer!r}")


def _edges(config: Mapping[str, Any], followers: int, leaders: int) -> Any:
    # ``edges`` as listed, or generated by ``team = {shape = ..., ...}`` (a campaign can then sweep followers)
    if ("edges" in config) == ("team" in config):
        raise SpecError("network.edges", "expected the edge list or a team = {shape = ...} table generating it "
                                         f"({'got both' if 'edges' in config else 'got neither'})")
    if "edges" in config:
        return config["edges"]
    team = config["team"]
    if not isinstance(team, Mapping) or "shape" not in team:
        raise SpecError("network.team", f"expected a table with shape = one of {', '.join(TEAM_SHAPES)}, got {team!r}")
    check_keys(team, _TEAM_KEYS, "network.team")
    try:
        return team_edges(team["shape"], followers, n_leaders=leaders, **{k: v for k, v in team.items() if k != "shape"})
    except SpecError as exc:
        raise prefixed(exc, "network.team") from None


def _network(config: Mapping[str, Any]) -> tuple[Network, Any]:
    followers, leaders = config["followers"], config["leaders"]
    for field_name, value in (("network.followers", followers), ("network.leaders", leaders)):
        if isinstance(value, bool) or not isinstance(value, int) or value < 1:
            raise SpecError(field_name, f"expected an integer ≥ 1, got {value!r}")
    check_size(followers + leaders, "max_agents", "network.followers", "agents (followers + leaders)")
    edges = _edges(config, followers, leaders)
    try:
        return Network.from_edges(edges, n_followers=followers, n_leaders=leaders), edges
    except SpecError as exc:  # edges[k] is network.edges[k] in the config
        raise prefixed(exc, "network") from None


@dataclass(frozen=True)
class ContainmentDelaySpec:
    """Spec of the ``containment-delay`` design (see the module docstring for the guarantee).

    Examples
    --------
    >>> import tomllib
    >>> from lmi_design.registry import example_text
    >>> spec = ContainmentDelaySpec.from_dict(tomllib.loads(example_text("containment-delay")))
    >>> spec.plant.M, spec.plant.network.n_leaders, spec.plant.tau2
    (8, 3, 0.35)
    """

    plant: ContainmentPlant
    nonlinearity: Nonlinearity
    options: DesignOptions
    simulation: SimulationSetup = field(default_factory=SimulationSetup)
    edges: tuple[tuple[int, int, float], ...] = ()

    @classmethod
    def from_dict(cls, config: Mapping[str, Any]) -> "ContainmentDelaySpec":
        """Build from a config mapping (the TOML file's tables); errors name the field."""
        check_keys(config, set(_SECTIONS), "")
        for section, keys in _SECTIONS.items():
            if section in config:
                check_keys(config[section], keys, section)
        for section, keys in _REQUIRED.items():
            if section not in config:
                raise SpecError(section, f"missing table; expected [{section}] with {', '.join(keys)}")
            for key in keys:
                if key not in config[section]:
                    raise SpecError(f"{section}.{key}", "missing")
        nonlinearity = Nonlinearity(**config.get("nonlinearity", {}))
        system, unc, delays = config["system"], config["uncertainty"], config["delays"]
        # Sizes first, before anything that grows with them: the agent's states, the agents, and the
        # closed loop's 2·M·n states, which every LKF matrix of the design has (squared, exact).
        A = real_array(system["A"], "system.A", (None, None), square=True, limit=("max_states", "states"))
        network, edge_rows = _network(config["network"])
        design = dict(config.get("design", {}))
        formulation = resolve_formulation(DesignOptions(formulation=design.get("formulation", "auto")).formulation,
                                          network.n_followers, A.shape[0])
        if formulation == "full":
            # the full condition's LKF matrices have the closed loop's 2·M·n rows (squared, exact)
            check_size(2 * network.n_followers * A.shape[0], "max_states", "network.followers",
                       "closed-loop states (2 × followers × n) of the full condition (design.formulation = 'scaled' "
                       "does not grow with the team)")
        plant = ContainmentPlant(A=A, B=system["B"], C=system["C"], D=system["D"], E=unc["E"],
                                 F1=unc["F1"], F2=unc["F2"], lipschitz=nonlinearity.lipschitz,
                                 tau1=delays["tau1"], tau2=delays["tau2"], network=network)
        design["formulation"] = formulation
        options = DesignOptions(**design)
        if options.G1 is not None:
            closed_loop(plant, options.G1, options.G2)  # dimension check of the fixed gains, naming gains.G1/G2
        simulation = SimulationSetup(**config.get("simulation", {}))
        # The initial histories' shapes are known only now: check them here, not after the solve.
        shapes = {"x0": ((network.n_agents, plant.n), " (one row per agent, followers first)"),
                  "phi0": ((plant.M, plant.n), " (one observer row per follower)")}
        simulation = replace(simulation, **{
            key: nested_floats(real_array(getattr(simulation, key), f"simulation.{key}", shape, why=why))
            for key, (shape, why) in shapes.items() if getattr(simulation, key) is not None})
        edges = tuple((int(r), int(s), float(w)) for r, s, w in edge_rows)
        return cls(plant, nonlinearity, options, simulation, edges)

    def to_dict(self) -> dict:
        """The certificate's ``problem`` field: every matrix, the edge list, the delays, the options."""
        p = self.plant
        options = {"solver": self.options.solver, "formulation": self.options.formulation,
                   "lyapunov": self.options.lyapunov,
                   "multiplier": self.options.multiplier, "decay": self.options.decay,
                   "iterations": self.options.iterations, "margin": self.options.margin,
                   "nominal_scale": self.options.nominal_scale}
        if self.options.G1 is not None:
            options["G1"] = np.asarray(self.options.G1, dtype=float).tolist()
            options["G2"] = np.asarray(self.options.G2, dtype=float).tolist()
        if self.options.leader_spread is not None:
            options["leader_spread"] = self.options.leader_spread
        simulation = {"t_end": self.simulation.t_end, "uncertainty": self.simulation.uncertainty,
                      "observer": self.simulation.observer}
        for key in ("dt", "x0", "phi0"):
            value = getattr(self.simulation, key)
            if value is not None:
                simulation[key] = np.asarray(value, dtype=float).tolist() if key != "dt" else value
        return {
            "system": {"A": p.A.tolist(), "B": p.B.tolist(), "C": p.C.tolist(), "D": p.D.tolist()},
            "uncertainty": {"E": p.E.tolist(), "F1": p.F1.tolist(), "F2": p.F2.tolist()},
            "nonlinearity": {"kind": self.nonlinearity.kind, "gain": self.nonlinearity.gain,
                             "lipschitz": self.nonlinearity.lipschitz},
            "delays": {"tau1": p.tau1, "tau2": p.tau2},
            "network": {"followers": p.M, "leaders": p.network.n_leaders,
                        "edges": [[r, s, w] for r, s, w in self.edges]},
            "design": options,
            "simulation": simulation,
        }

    def with_tau2(self, tau2: float) -> "ContainmentDelaySpec":
        """The same spec with another transmission delay."""
        return replace(self, plant=replace(self.plant, tau2=tau2))

    def with_gains(self, G1: Any, G2: Any) -> "ContainmentDelaySpec":
        """The same spec certifying fixed gains."""
        return replace(self, options=replace(self.options, G1=np.asarray(G1).tolist(), G2=np.asarray(G2).tolist()))


def _formulation(spec: ContainmentDelaySpec, decision: Mapping[str, Any] | None = None) -> Formulation:
    return formulation_for(spec.plant, spec.options, decision)


def _bound_conditions(spec: ContainmentDelaySpec, form: Formulation, rho: float,
                      c_transient: float) -> tuple[MatrixCondition, ...]:
    # P ⪰ ρI (so V ≥ ρ‖β‖²) and P + Σ h_i S_i ⪯ c I (so V(0) ≤ c‖β(0)‖² for a constant history); for the
    # scaled condition P is one agent's block of the team's I ⊗ P, which has the same eigenvalues.
    size = form.size
    identity = np.eye(size)
    floor = MatrixCondition(
        "P>rho", size, tuple(form.lyapunov_terms("P"))
        + (Term(None, identity, identity, scale=-Fraction(rho)),), "positive",
        "P − ρI ≻ 0: V ≥ ρ‖β‖² (the floor in κ and c, bounds.lyapunov_floor)")
    terms = [Term(None, identity, identity, scale=Fraction(c_transient))]
    terms += form.lyapunov_terms("P", scale=-1)
    for i, h in enumerate((spec.plant.tau2, spec.plant.tau1)):
        terms += form.lyapunov_terms(f"S{i + 1}", scale=-Fraction(h))
    ceiling = MatrixCondition("transient", size, tuple(terms), "positive",
                              "cI − P − Σ h_i S_i ≻ 0: V(0) ≤ c‖β(0)‖² for a constant history "
                              "(c = bounds.transient_constant)")
    return floor, ceiling


#: The bounds that are stated constants, each proved by its matrix condition (:func:`_bound_conditions`).
STATED_CONSTANTS = {"lyapunov_floor": "P>rho", "transient_constant": "transient"}


def _derived_bounds(spec: ContainmentDelaySpec, gamma: float, rho: float, c_transient: float) -> dict:
    """The bounds of derivation (C7) but the two stated constants, each rounded up (:func:`round_up`).

    From the problem (τ1, τ2, α, ℓ, M, Δ), γ (decision) and the stated ρ, c_T, in exact rationals:
    ``transient_gain`` = √(c_T/ρ), ``ultimate_gain`` κ = √(γ/(2αρ)), ``radius_per_leader_spread`` =
    κ·√M·ℓ (of the stated κ) and, with ``design.leader_spread`` Δ, ``containment_radius`` = that · Δ.
    Every number is an upper bound of the real value, so the guarantee holds with the stated floats.
    """
    p = spec.plant
    kappa = round_up(Fraction(gamma) / (2 * Fraction(spec.options.decay) * Fraction(rho)), root=True)
    per_spread = round_up(Fraction(kappa) ** 2 * p.M * Fraction(p.lipschitz) ** 2, root=True)
    bounds = {
        "tau1": p.tau1,
        "tau2": p.tau2,
        "decay_rate": spec.options.decay,
        "transient_gain": round_up(Fraction(c_transient) / Fraction(rho), root=True),
        "ultimate_gain": kappa,
        "radius_per_leader_spread": per_spread,
    }
    if spec.options.leader_spread is not None:
        bounds["containment_radius"] = round_up(Fraction(per_spread) * Fraction(spec.options.leader_spread))
    return bounds


def _stated_constant(bounds: Mapping[str, Any], key: str) -> float:
    """``bounds[key]`` (ρ or c_T) as the number its matrix condition is built with; errors name the bound."""
    value = bounds.get(key) if isinstance(bounds, Mapping) else None
    if not isinstance(value, float) or not 0 < value < math.inf:
        raise SpecError(f"bounds.{key}", f"expected the stated constant, a number > 0, got {value!r}")
    return value


def _assumptions(spec: ContainmentDelaySpec) -> list:
    p = spec.plant
    out = [
        {"name": "constant delays", "statement": "τ1 (state delay in g) and τ2 (transmission delay) are constant",
         "value": {"tau1": p.tau1, "tau2": p.tau2}},
        {"name": "norm-bounded uncertainty",
         "statement": "[ΔA ΔB] = E H(t) [F1 F2] with ‖H(t)‖₂ ≤ 1 for all t, the same H(t) for every agent",
         "value": 1.0},
        {"name": "Lipschitz nonlinearity",
         "statement": "‖g(a) − g(b)‖ ≤ ℓ‖a − b‖ for all a, b (Euclidean, per agent)", "value": p.lipschitz},
        {"name": "graph", "statement": "every follower is reached by a leader; cooperative weights (W ≥ 0)"},
        {"name": "constant initial history",
         "statement": "transient bound c·e^{−αt}‖β(0)‖ assumes x, φ constant on [−max τ, 0]"},
    ]
    if spec.options.formulation == "scaled":
        out.append({"name": "graph interaction bounds",
                    "statement": "‖cI − L‖₂ ≤ ν for (c, ν) = (decision.center_L3, decision.bound_L3) and "
                                 "(decision.center_L11, decision.bound_L11): proved by the conditions graph_L3, "
                                 "graph_L11 (the Schur test with decision.weights_*, exactly: docs/derivations/containment_scaled.md (S2))"})
    if spec.options.leader_spread is not None:
        out.append({"name": "leader spread", "statement": "max_{i,j leaders} ‖x_i(t) − x_j(t)‖ ≤ Δ for all t",
                    "value": spec.options.leader_spread})
    return out


def _guarantee_record(spec: ContainmentDelaySpec) -> dict:
    """The ``checks`` entry saying in words what the verified conditions prove (recomputed whole by verify)."""
    scaled = spec.options.formulation == "scaled"
    coordinates = "β = (e, φ) (φ the observers' states)" if scaled else "β = (e, φ̃)"
    where = "containment_scaled.md (S4)" if scaled else "containment_delay.md (C7)"
    return {"name": "guarantee", "verdict": "INFO",
            "value": (f"‖β(t)‖ ≤ transient_gain·e^{{−αt}}‖β(0)‖ + ultimate_gain·sup‖d‖ with {coordinates}, e_k = x_k − "
                      "Σ W_ki x_i (so dist(x_k, hull) ≤ ‖β‖) and ‖d‖ ≤ √M·ℓ·spread(leaders); containment is "
                      "asymptotic when the leaders' spread tends to 0, and within radius_per_leader_spread·Δ for a "
                      "spread bounded by Δ"),
            "meaning": f"what the verified conditions prove (docs/derivations/{where})"}


@dataclass
class _Iterate:
    G1: np.ndarray
    G2: np.ndarray
    result: Any
    conditions: ConditionSet
    form: Formulation


def _step_a(form: Formulation, G1, G2, solver: str) -> _Iterate:
    conditions = form.lkf_conditions(G1, G2)
    return _Iterate(np.asarray(G1, float), np.asarray(G2, float), solve_conditions(conditions, solver=solver),
                    conditions, form)


def synthesise(spec: ContainmentDelaySpec, *, solver: str | None = None,
               progress: Callable[[str], None] | None = None) -> tuple[_Iterate, list[dict]]:
    """The alternating synthesis (derivation (C8)); returns the best step-A iterate and the history."""
    solver = solver or spec.options.solver
    say = progress or (lambda message: None)
    history: list[dict] = []
    form = _formulation(spec)
    if spec.options.G1 is not None:
        best = _step_a(form, spec.options.G1, spec.options.G2, solver)
        history.append({"step": "A", "margin": best.result.margin, "gains": "fixed"})
        return best, history
    start = time.perf_counter()
    # Starting points in order: the Riccati design, a lower-gain one, and no feedback at all (which is
    # the feasible start when A is Hurwitz and high gains only hurt under the delays).
    scale = spec.options.nominal_scale
    # A ladder of lower gains before none: on a large team the interaction bounds of the scaled condition
    # grow with the degrees, and the coupling it tolerates shrinks with them (measured: the 64-follower
    # example needs c/16). Only the first strictly feasible start is solved to the end.
    candidates = [(f"riccati c={scale / 4 ** k:g}", *nominal_gains(spec.plant, scale=scale / 4 ** k)) for k in range(4)]
    candidates.append(("zero", np.zeros((spec.plant.m, spec.plant.n)), np.zeros((spec.plant.n, spec.plant.q))))
    best = current = None
    for label, G1, G2 in candidates:
        current = _step_a(form, G1, G2, solver)
        history.append({"step": "A", "iteration": 0, "start": label, "margin": current.result.margin})
        say(f"start {label}: margin {current.result.margin:.3g} ({time.perf_counter() - start:.1f} s)")
        if best is None or current.result.margin > best.result.margin:
            best = current
        if current.result.strictly_feasible:
            break
    current = best
    for iteration in range(1, spec.options.iterations + 1):
        if not current.result.strictly_feasible:
            break  # step B needs R_i, Θ ≻ 0 from a feasible step A
        step_b = solve_conditions(form.gain_step(current.result.values), solver="cvxopt-direct")
        if not step_b.values:
            break
        candidate = _step_a(form, step_b.values["G1"], step_b.values["G2"], solver)
        history.append({"step": "B+A", "iteration": iteration, "margin": candidate.result.margin})
        say(f"iteration {iteration}: margin {candidate.result.margin:.3g} ({time.perf_counter() - start:.1f} s)")
        if candidate.result.margin <= best.result.margin * (1 + 1e-3):
            if candidate.result.margin > best.result.margin:
                best = candidate
            break
        best = current = candidate
    return best, history


def draft_certificate(spec: ContainmentDelaySpec, decision: Mapping[str, Any],
                      solver: Mapping[str, Any]) -> Certificate:
    """The certificate of ``spec`` at ``decision`` (LKF variables, ``G1``, ``G2``), not verified.

    Every other section is derived from the two, exactly as :func:`rebuild` recomputes it: ρ and
    c_T from the decision's P and S_i (0.999·λmin(P) and 1.001·λmax(P + Σ h_i S_i) to 6 digits,
    proved by ``P>rho`` and ``transient``), the bounds of :func:`_derived_bounds`, the gains, one
    ``checks`` entry per condition and the guarantee. ``solver`` is the issuing run's report
    (residuals, ``synthesis``). :func:`design` uses it on the solver's point; a campaign that keeps
    one design's decision for other problems (``design_once``) can use it on each, then verify.
    """
    from lmi_design.verify import condition_check

    form = _formulation(spec, decision)
    values = {name: np.asarray(value, dtype=np.float64) for name, value in decision.items()}
    P = form.lyapunov(values, "P")
    S_sum = sum(h * form.lyapunov(values, f"S{i + 1}") for i, h in enumerate((spec.plant.tau2, spec.plant.tau1)))
    # Round ρ down and c up to short decimals: they are stated numbers, proved by the two extra conditions.
    rho = float(f"{0.999 * np.linalg.eigvalsh(P)[0]:.6g}")
    c_transient = float(f"{1.001 * np.linalg.eigvalsh(P + S_sum)[-1]:.6g}")
    gamma = float(values["gamma_disturbance"].ravel()[0])
    bounds = {"lyapunov_floor": rho, "transient_constant": c_transient,
              **_derived_bounds(spec, gamma, rho, c_transient)}
    conditions = (form.lkf_conditions(decision["G1"], decision["G2"]).conditions
                  + _bound_conditions(spec, form, rho, c_transient) + form.extra_conditions())
    return Certificate.create(
        design="containment-delay", problem=spec.to_dict(), decision=dict(decision),
        gains={"G1": decision["G1"], "G2": decision["G2"]}, bounds=bounds, assumptions=_assumptions(spec),
        checks=[condition_check(c.name, c.meaning) for c in conditions] + [_guarantee_record(spec)],
        solver=dict(solver),
    )


def design(spec: ContainmentDelaySpec, *, solver: str | None = None,
           progress: Callable[[str], None] | None = None) -> Certificate:
    """Find gains (or take the fixed ones), certify them and return a verified certificate.

    The certificate holds exactly what :func:`rebuild` recomputes: one ``checks`` entry per
    condition (:func:`~lmi_design.verify.condition_check`), the ``guarantee`` in words, the bounds
    of :func:`_derived_bounds` and the two stated constants. The solver's float residuals
    (``solver.residuals``) and the alternating synthesis' history (``solver.synthesis``: the
    step-A margin of each start and iteration, derivation (C8)) are reports of this run, which
    nothing in ``problem`` + ``decision`` could recompute.

    Raises
    ------
    InfeasibleError
        When no strictly feasible point is found or the point cannot be verified; the message names
        the failing condition and points to ``--max-delay``.
    """
    from lmi_design.verify import verify

    solver = solver or spec.options.solver
    best, history = synthesise(spec, solver=solver, progress=progress)
    result = best.result
    hint = "try a smaller tau2 (design-gains containment-delay --max-delay), design.lyapunov = 'full', or smaller uncertainty"
    if not result.values or not result.strictly_feasible or result.margin < spec.options.margin:
        failing = sorted(result.residuals.items(), key=lambda item: -item[1])[:1]
        which = f"; worst condition {failing[0][0]} (residual {failing[0][1]:.3g})" if failing else ""
        raise InfeasibleError(f"τ2 = {spec.plant.tau2}: no strictly feasible LKF point (solver {result.solver}: "
                              f"{result.status.value}, margin {result.margin:.3g}){which}; {hint}")
    decision = {name: value.tolist() for name, value in result.values.items()}
    decision["G1"], decision["G2"] = best.G1.tolist(), best.G2.tolist()
    decision.update(best.form.decision_extras())  # the graph facts the synthesis' conditions used
    draft = draft_certificate(spec, decision, dict(result.to_dict(), synthesis=history))
    report = verify(draft)
    if not report.verified:
        open_ = [f"{c.name} {c.verdict.value}" for c in report.conditions if c.verdict.value != "VERIFIED"]
        raise InfeasibleError(f"τ2 = {spec.plant.tau2}: the solver's point is not verified "
                              f"({', '.join(open_) or report.message}); {hint}")
    return draft.replace(verification=report.to_dict())


def certify_gains(spec: ContainmentDelaySpec, G1: Any, G2: Any, *, solver: str | None = None) -> Certificate:
    """Certify fixed gains (e.g. the paper's printed ones) with the spec's LKF form."""
    return design(spec.with_gains(G1, G2), solver=solver)


def rebuild(certificate: Certificate) -> Rebuilt:
    """Rebuild the conditions of a ``containment-delay`` certificate and re-derive every key it holds.

    From ``problem`` (read as a spec) and ``decision`` alone:

    * ``decision``: the LKF variables (shape, finiteness, symmetry) and the gains ``G1``, ``G2``,
      from which every coefficient of the conditions is computed exactly (:func:`closed_loop`);
    * ``checks``: one entry per condition (verify proves it, ``P>rho`` and ``transient``
      included), and ``guarantee`` recomputed whole, exactly;
    * ``problem`` and ``assumptions``: exactly as the design writes them for this spec;
    * ``gains``: exactly the decision's ``G1``, ``G2``, as JSON;
    * ``bounds.lyapunov_floor`` ρ and ``bounds.transient_constant`` c_T: stated constants, not
      recomputed but proved by the conditions ``P>rho`` (P − ρI ≻ 0) and ``transient``
      (c_T I − P − Σ h_i S_i ≻ 0) built with them;
    * every other bound recomputed by :func:`_derived_bounds` (exact rationals, rounded up) and
      compared exactly, as JSON: one ulp less is refuted;
    * ``estimates``: none (every number this design states is proved).
    """
    spec = ContainmentDelaySpec.from_dict(certificate.problem)
    decision = dict(certificate.decision)
    try:
        G1, G2 = decision.pop("G1"), decision.pop("G2")
    except KeyError as exc:
        raise SpecError(f"decision.{exc.args[0]}", "missing") from exc
    rho, c_transient = (_stated_constant(certificate.bounds, key) for key in STATED_CONSTANTS)
    form = _formulation(spec, certificate.decision)  # a scaled certificate's graph facts: stated, proved below
    extras = {key: decision.pop(key) for key in form.decision_extras()}
    lkf = form.lkf_conditions(G1, G2)
    conditions = ConditionSet(lkf.variables, lkf.conditions + _bound_conditions(spec, form, rho, c_transient)
                              + form.extra_conditions(), lkf.notes)
    values = conditions.check_values(decision)
    # G1, G2 are no variable of the conditions but their coefficients (closed_loop read them, shape and
    # finiteness checked): listed with the values, so that verify counts them as re-derived.
    values.update(G1=np.asarray(G1, dtype=np.float64), G2=np.asarray(G2, dtype=np.float64))
    # the graph facts are coefficients of the agent condition and proved by graph_L3, graph_L11
    values.update({key: np.asarray(value, dtype=np.float64) for key, value in extras.items()})
    gamma = float(values["gamma_disturbance"][0, 0])
    claims = section_claims(certificate, spec.to_dict(), _assumptions(spec))
    claims += field_claims("gains", certificate.gains, {"G1": G1, "G2": G2},
                           "exactly the decision's gain, the one the conditions were built with")
    claims += [Claim(f"bounds.{key}", certificate.bounds[key], f"proved by the condition {name}", True,
                     f"a stated constant, not recomputed: the matrix condition {name} built with it proves it")
               for key, name in STATED_CONSTANTS.items()]
    derived = {key: value for key, value in certificate.bounds.items() if key not in STATED_CONSTANTS}
    claims += field_claims("bounds", derived, _derived_bounds(spec, gamma, rho, c_transient),
                           "recomputed from γ (decision), α, ρ, c and the problem in exact rationals, rounded up "
                           "(derivation (C7))")
    claims += field_claims("estimates", certificate.estimates, {}, "this design states no estimate", whole=True)
    record = _guarantee_record(spec)
    stored = next((c for c in certificate.checks if isinstance(c, Mapping) and c.get("name") == "guarantee"), None)
    claims.append(Claim("checks.guarantee", stored, record, same_json(stored, record), record["meaning"]))
    return Rebuilt(conditions, values, tuple(claims))


@dataclass(frozen=True)
class MaxDelayOutcome:
    """Outcome of :func:`max_delay`: the largest verified τ2 for the designed gains, and the sweep.

    Attributes
    ----------
    max_delay : float or None
    certificate : Certificate or None
        Verified at ``max_delay`` (the gains of the design at the spec's τ2).
    lowest_refused : float or None
    table : tuple of (tau2, certified, margin)
        Every τ2 tried, in order.
    """

    max_delay: float | None
    certificate: Certificate | None
    lowest_refused: float | None
    table: tuple[tuple[float, bool, float | None], ...]


def max_delay(spec: ContainmentDelaySpec, *, solver: str | None = None, rel_tol: float = 1e-3,
              progress: Callable[[str], None] | None = None) -> MaxDelayOutcome:
    """Bisect the largest τ2 (τ1 fixed) at which the spec's gains are *verified*.

    The gains are designed once at the spec's τ2 (or taken fixed from the spec); each trial then
    certifies those gains at another τ2. The answer is the largest τ2 whose certificate passed
    verification; LKF feasibility is not proved monotone in τ2, so it is the largest verified value
    the bisection met.
    """
    say = progress or (lambda message: None)
    if spec.options.G1 is None:
        base = design(spec, solver=solver, progress=progress)
        spec = spec.with_gains(base.gains["G1"], base.gains["G2"])
    table: list[tuple[float, bool, float | None]] = []

    def attempt(tau2: float) -> Certificate | None:
        try:
            certificate = design(spec.with_tau2(tau2), solver=solver)
        except InfeasibleError:
            table.append((tau2, False, None))
            say(f"τ2 = {tau2:.5g} refused")
            return None
        table.append((tau2, True, float(certificate.solver.get("margin", float("nan")))))
        say(f"τ2 = {tau2:.5g} certified")
        return certificate

    low, best, high = largest_accepted(attempt, spec.plant.tau2, rel_tol=rel_tol, upper_limit=100.0,
                                       lower_limit=1e-4)
    return MaxDelayOutcome(low, best, high, tuple(sorted(table)))


DESIGN = DesignEntry(
    name="containment-delay",
    summary="observer-based robust containment under state and transmission delays (zhou2025)",
    spec_type=ContainmentDelaySpec,
    design=design,
    rebuild=rebuild,
    example="containment_delay_zhou2025.toml",
    scenario="sims.containment_delay",
    examples={"zhou2025": "containment_delay_zhou2025.toml", "oscillator": "containment_delay_oscillator.toml",
              "team64": "containment_delay_team64.toml"},
    restate=lambda certificate, spec: draft_certificate(spec, certificate.decision, certificate.solver),
)
