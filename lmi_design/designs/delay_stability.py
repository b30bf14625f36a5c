"""Design ``delay-stability``: LKF certificate of stability for constant delays.

The four pieces of the pattern: :class:`DelayStabilitySpec`,
:func:`design`, :func:`rebuild` and the scenario ``sims`` runs
(:mod:`sims.delay_stability`).  :func:`max_delay` bisects the largest
certifiable delay and :func:`compare` does so for each inequality.

What a certificate of this design guarantees: the system
``ẋ = A x + Σ A_i x(t − h_i)`` (with the stored uncertainty and input bound,
if any) is asymptotically stable for the constant delays ``h_i`` stored in
``problem.system.h``, because the functional of docs/derivations/lkf.md is
positive and decreasing.  Nothing is claimed for other delays.

The certificate is closed (issue 19): ``bounds`` holds only ``certified_delay``, the delays the
verified conditions are built with; ``checks`` one entry per condition and, for one acting delay,
the reference check :data:`MARGIN_CHECK` (the certified delay against the exact delay margin, a
PASS/FAIL comparison that verify recomputes, not a guarantee); with several acting delays the
exact margin needs a numerical scan too slow for verify, so ``estimates.exact_delay_margin`` says
so with no number. :func:`rebuild` re-derives every key; the solver's float residuals are in
``solver.residuals``.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import Any, Callable, Mapping

import numpy as np

from lmi_design.certificate import Certificate
from lmi_design.designs._closed_form import field_claims
from lmi_design.designs._common import check_keys, largest_accepted, matches, same_json, section_claims
from lmi_design.lkf import DelaySystem, InputBound, LKFChoice, NormBoundedUncertainty, build_lkf_conditions
from lmi_design.registry import Claim, DesignEntry, Rebuilt
from lmi_design.solve import DEFAULT_SOLVER, SOLVERS, solve_conditions
from stability._checks import real_array
from stability.errors import InfeasibleError, SpecError

__all__ = [
    "DelayStabilitySpec",
    "MaxDelayResult",
    "design",
    "draft_certificate",
    "rebuild",
    "max_delay",
    "compare",
    "COMPARE_CHOICES",
    "DESIGN",
]

COMPARE_CHOICES = (
    LKFChoice("jensen"),
    LKFChoice("wirtinger"),
    LKFChoice("bessel-legendre", order=2),
    LKFChoice("bessel-legendre", order=3),
)

_SECTIONS = {
    "system": {"A", "Ad", "h"},
    "lkf": {"inequality", "order"},
    "uncertainty": {"E", "F0", "F_delayed"},
    "input": {"Bw", "G0", "G_delayed"},
    "solver": {"name"},
}


def _matrix_list(value: Any, field: str, rows: int | None, cols: int | None, *, empty: bool = False) -> list:
    """One matrix or a list of matrices of ``rows × cols`` (strict, :func:`~stability._checks.real_array`).

    The count of matrices (one per delay) is bounded by ``max_states``: each delay adds at least a
    block of ``n`` states to the functional's ``ζ``.
    """
    if isinstance(value, (list, tuple)) and not value and empty:
        return []  # a certificate writes F_delayed = [] for "zeros"
    nested = isinstance(value, (list, tuple)) and bool(value) and isinstance(value[0], (list, tuple)) and \
        bool(value[0]) and isinstance(value[0][0], (list, tuple))
    if nested:
        return list(real_array(value, field, (None, rows, cols), limit=("max_states", "delays")))
    return [real_array(value, field, (rows, cols))]


@dataclass(frozen=True)
class DelayStabilitySpec:
    """Spec of the ``delay-stability`` design.

    Parameters
    ----------
    system : DelaySystem
    lkf : LKFChoice
    solver : str
        Name of the solver (see :data:`lmi_design.solve.SOLVERS`).

    Examples
    --------
    >>> spec = DelayStabilitySpec.from_dict(
    ...     {"system": {"A": [[-2, 0], [0, -0.9]], "Ad": [[-1, 0], [-1, -1]], "h": 4.0},
    ...      "lkf": {"inequality": "wirtinger"}})
    >>> spec.system.delays, spec.lkf.label
    ((4.0,), 'Wirtinger')
    """

    system: DelaySystem
    lkf: LKFChoice
    solver: str = DEFAULT_SOLVER

    @classmethod
    def from_dict(cls, config: Mapping[str, Any]) -> "DelayStabilitySpec":
        """Build from a config mapping (the TOML file's tables); errors name the field."""
        check_keys(config, set(_SECTIONS), "")
        for section, keys in _SECTIONS.items():
            if section in config:
                check_keys(config[section], keys, section)
        if "system" not in config:
            raise SpecError("system", "missing table; expected [system] with A, Ad, h")
        system_cfg = config["system"]
        for key in ("A", "Ad", "h"):
            if key not in system_cfg:
                raise SpecError(f"system.{key}", "missing")
        # Sizes first (max_states), before anything that grows with them: the LKF's matrices grow
        # like (n·delays·order)², a 300×300 A asked numpy for 8.5 TiB.
        A = real_array(system_cfg["A"], "system.A", (None, None), square=True, limit=("max_states", "states"))
        n = A.shape[0]
        A_delayed = _matrix_list(system_cfg["Ad"], "system.Ad", n, n)
        h = system_cfg["h"]
        delays = [h] if not isinstance(h, (list, tuple)) else list(h)
        for i, value in enumerate(delays):
            field = "system.h" if not isinstance(h, (list, tuple)) else f"system.h[{i}]"
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not value > 0 or value == float("inf"):
                raise SpecError(field, f"expected a finite number > 0, got {value!r}")
        uncertainty = None
        if "uncertainty" in config:
            u = config["uncertainty"]
            for key in ("E", "F0"):
                if key not in u:
                    raise SpecError(f"uncertainty.{key}", "missing")
            E = real_array(u["E"], "uncertainty.E", (n, None), limit=("max_states", "uncertainty channels"))
            F0 = real_array(u["F0"], "uncertainty.F0", (E.shape[1], n))
            uncertainty = NormBoundedUncertainty(E, F0, tuple(_matrix_list(u.get("F_delayed", []), "uncertainty.F_delayed",
                                                                           E.shape[1], n, empty=True)))
        input_bound = None
        if "input" in config:
            w = config["input"]
            for key in ("Bw", "G0"):
                if key not in w:
                    raise SpecError(f"input.{key}", "missing")
            Bw = real_array(w["Bw"], "input.Bw", (n, None), limit=("max_states", "inputs"))
            G0 = real_array(w["G0"], "input.G0", (None, n), limit=("max_states", "bound rows"))
            input_bound = InputBound(Bw, G0, tuple(_matrix_list(w.get("G_delayed", []), "input.G_delayed",
                                                                G0.shape[0], n, empty=True)))
        try:
            system = DelaySystem(A, tuple(A_delayed), tuple(delays), uncertainty, input_bound)
        except SpecError as exc:  # DelaySystem names delays h[i]; a scalar h is the config's system.h
            if exc.field == "system.h[0]" and not isinstance(h, (list, tuple)):
                raise exc.renamed("system.h") from None
            raise
        lkf_cfg = config.get("lkf", {"inequality": "bessel-legendre", "order": 2})
        if "inequality" not in lkf_cfg:
            raise SpecError("lkf.inequality", "missing")
        lkf = LKFChoice(lkf_cfg["inequality"], lkf_cfg.get("order"))
        solver = config.get("solver", {}).get("name", DEFAULT_SOLVER)
        if solver not in SOLVERS:
            raise SpecError("solver.name", f"expected one of {', '.join(SOLVERS)}, got {solver!r}")
        return cls(system, lkf, solver)

    def to_dict(self) -> dict:
        """The certificate's ``problem`` field (exact floats; the solver is not part of the problem)."""
        system = self.system
        out: dict[str, Any] = {
            "system": {
                "A": system.A0.tolist(),
                "Ad": [a.tolist() for a in system.A_delayed],
                "h": list(system.delays),
            },
            "lkf": {"inequality": self.lkf.inequality, "order": self.lkf.order},
        }
        if system.uncertainty is not None:
            u = system.uncertainty
            out["uncertainty"] = {"E": u.E.tolist(), "F0": u.F0.tolist(), "F_delayed": [f.tolist() for f in u.F_delayed]}
        if system.input_bound is not None:
            w = system.input_bound
            out["input"] = {"Bw": w.Bw.tolist(), "G0": w.G0.tolist(), "G_delayed": [g.tolist() for g in w.G_delayed]}
        return out

    def with_delays(self, delays: tuple[float, ...]) -> "DelayStabilitySpec":
        """The same spec with other delays."""
        return DelayStabilitySpec(self.system.with_delays(delays), self.lkf, self.solver)

    def with_lkf(self, lkf: LKFChoice) -> "DelayStabilitySpec":
        """The same spec with another functional."""
        return DelayStabilitySpec(self.system, lkf, self.solver)


def _exact_margin(system: DelaySystem) -> float | None:
    if system.uncertainty is not None or system.input_bound is not None:
        return None  # the exact margin is defined for the nominal linear system only
    ratios = tuple(h / max(system.delays) for h in system.delays)
    return _exact_margin_on_ray(
        tuple(map(tuple, system.A0.tolist())),
        tuple(tuple(map(tuple, a.tolist())) for a in system.A_delayed),
        ratios,
    )


@functools.lru_cache(maxsize=64)
def _exact_margin_on_ray(A0: tuple, A_delayed: tuple, ratios: tuple[float, ...]) -> float | None:
    # Cached: a bisection designs (and verifies) along one ray many times, and for several
    # delays the margin comes from a numerical scan that costs seconds.
    from stability.delay_margin import exact_delay_margin

    result = exact_delay_margin(
        np.array(A0), [np.array(a) for a in A_delayed], ratios=None if len(ratios) == 1 else list(ratios)
    )
    if result.status == "inconclusive":
        return None  # the numerical scan found no crossing: no reference value to compare with
    return float(result.margin)


#: The check comparing the certified delay with the exact delay margin (a reference, not a guarantee).
MARGIN_CHECK = "certified delay below exact margin"
#: Why a certificate with several acting delays states no exact margin.
SCAN_REASON = ("several distinct delays act: their exact margin along the ray h_i = r_i·s comes from a numerical "
               "spectral-abscissa scan (stability.delay_margin.exact_delay_margin, 6–12 s), too slow for verify to "
               "recompute, so no number is stated (design-gains delay-stability --max-delay reports it)")


def _references(spec: DelayStabilitySpec) -> tuple[list, dict]:
    """``(checks, estimates)`` of the exact-margin reference of ``spec`` (none of it is a guarantee).

    * one acting delay (the delayed matrices that are not zero share one delay) and no uncertainty
      or input: the check :data:`MARGIN_CHECK` (the crossing method, milliseconds, so verify
      recomputes it);
    * several: no check, and ``estimates.exact_delay_margin`` with value ``null`` (:data:`SCAN_REASON`);
    * uncertainty or an input bound: nothing (no exact margin is defined for them).

    Examples
    --------
    >>> spec = DelayStabilitySpec.from_dict({"system": {"A": [[-2.0, 0.0], [0.0, -0.9]],
    ...                                                 "Ad": [[-1.0, 0.0], [-1.0, -1.0]], "h": 4.0}})
    >>> (record,), estimates = _references(spec)
    >>> record["verdict"], record["value"], estimates
    ('PASS', {'certified': 4.0, 'exact': 6.1725813712212885}, {})
    """
    system = spec.system
    if system.uncertainty is not None or system.input_bound is not None:
        return [], {}
    acting = {h for h, a in zip(system.delays, system.A_delayed) if np.any(a != 0)}
    if len(acting) > 1:
        return [], {"exact_delay_margin": {"value": None, "reason": SCAN_REASON}}
    exact = _exact_margin(system)
    certified = max(system.delays)
    finite = exact is not None and exact < float("inf")
    below = exact is None or certified < exact  # None here: no crossing at all, stable for every delay
    return [{"name": MARGIN_CHECK, "verdict": "PASS" if below else "FAIL",
             "value": {"certified": certified, "exact": exact if finite else None},
             "meaning": "reference, not a guarantee: the largest certified delay against the exact delay margin of "
                        "the nominal system (crossing method; exact null: no crossing, stable for every delay); an "
                        "LKF certificate can never exceed it, so FAIL would be a bug in one of the two tools"}], {}


def _reference_claim(stored_checks: list, record: dict) -> Claim:
    """The claim on the stored entry of ``record``: equal as JSON, except ``value.exact`` to 1e-9 relative.

    The exact margin comes from eigenvalue solvers (QZ, Newton) whose last bits may differ between
    platforms; the verdict is the recomputed one, so a stored entry within that tolerance says the same.
    """
    entry = next((c for c in stored_checks if isinstance(c, Mapping) and c.get("name") == record["name"]), None)
    exact = record["value"]["exact"]
    value = entry.get("value") if isinstance(entry, Mapping) else None
    stored_exact = value.get("exact") if isinstance(value, Mapping) else None
    expected = record
    if type(stored_exact) is type(exact) and matches(stored_exact, exact):
        expected = dict(record, value=dict(record["value"], exact=stored_exact))
    return Claim(f"checks.{record['name']}", value, record["value"], same_json(entry, expected), record["meaning"])


def _bounds(spec: DelayStabilitySpec) -> dict:
    return {"certified_delay": list(spec.system.delays)}


def _assumptions(spec: DelayStabilitySpec) -> list:
    out = [
        {"name": "constant delays", "statement": "every delay h_i is constant and equal to problem.system.h[i]",
         "value": list(spec.system.delays)},
        {"name": "exact coefficients", "statement": "the system matrices are the stored float64 numbers, exactly"},
        {"name": "Lyapunov–Krasovskii theorem",
         "statement": "cited, not re-derived: V ≥ λmin(P)‖x(t)‖², V bounded on bounded initial functions (with their "
                      "derivatives) and V̇ ≤ ζᵀΦζ < 0 along solutions imply asymptotic stability (Krasovskii 1963; "
                      "Fridman 2014 for functionals with ẋ terms); docs/derivations/lkf.md (9)"},
    ]
    if spec.system.uncertainty is not None:
        out.append({"name": "norm-bounded uncertainty",
                    "statement": "ΔA_0 = E H(t) F0, ΔA_i = E H(t) F_i with ‖H(t)‖₂ ≤ 1 for all t", "value": 1.0})
    if spec.system.input_bound is not None:
        out.append({"name": "input bound",
                    "statement": "‖w(t)‖ ≤ ‖G0 x(t) + Σ G_i x(t−h_i)‖ for all t (Lipschitz or sector bound)"})
    return out


def draft_certificate(spec: DelayStabilitySpec, decision: Mapping[str, Any], solver: Mapping[str, Any]) -> Certificate:
    """The certificate of ``spec`` at ``decision``, not verified: every other section derived from the two.

    Exactly what :func:`rebuild` recomputes: one ``checks`` entry per condition
    (:func:`~lmi_design.verify.condition_check`), the exact-margin reference of :func:`_references`,
    ``bounds.certified_delay`` and the assumptions. ``solver`` is the issuing run's report (its
    float residuals included). :func:`design` uses it on the solver's point; a campaign that keeps
    one design's decision for other problems (``design_once``) can use it on each, then verify.

    Examples
    --------
    >>> spec = DelayStabilitySpec.from_dict({"system": {"A": [[-2.0]], "Ad": [[-1.0]], "h": 1.0},
    ...                                      "lkf": {"inequality": "jensen"}})
    >>> draft = draft_certificate(spec, {"P": [[1.0]], "S1": [[1.0]], "R1": [[1.0]]}, {"name": "hand", "version": "0",
    ...                                                                                   "status": "given"})
    >>> [c["name"] for c in draft.checks], draft.bounds
    (['P>0', 'S1>0', 'R1>0', 'Phi<0', 'certified delay below exact margin'], {'certified_delay': [1.0]})
    """
    from lmi_design.verify import condition_check

    references, estimates = _references(spec)
    conditions = build_lkf_conditions(spec.system, spec.lkf)
    return Certificate.create(
        design="delay-stability", problem=spec.to_dict(), decision=dict(decision), gains={}, bounds=_bounds(spec),
        estimates=estimates, assumptions=_assumptions(spec),
        checks=[condition_check(c.name, c.meaning) for c in conditions.conditions] + references,
        solver=dict(solver),
    )


def design(spec: DelayStabilitySpec, *, solver: str | None = None) -> Certificate:
    """Solve the LKF conditions of ``spec`` and return a verified certificate (:func:`draft_certificate`).

    Raises
    ------
    InfeasibleError
        When the solver finds no strictly feasible point, or the point it
        returns cannot be verified; the message says which.
    """
    from lmi_design.verify import verify

    solver = solver or spec.solver
    result = solve_conditions(build_lkf_conditions(spec.system, spec.lkf), solver=solver)
    if not result.values:
        raise InfeasibleError(f"{solver} returned no point (status {result.raw_status})")
    draft = draft_certificate(spec, {name: value.tolist() for name, value in result.values.items()},
                              result.to_dict())
    report = verify(draft)
    if not report.verified:
        open_ = [f"{c.name} {c.verdict.value}" for c in report.conditions if c.verdict.value != "VERIFIED"]
        raise InfeasibleError(
            f"{spec.lkf.label}, h = {list(spec.system.delays)}: not certified "
            f"(solver {solver}: {result.status.value}, margin {result.margin:.3g}; verification: "
            f"{', '.join(open_) or report.message})"
        )
    if any(c["verdict"] == "FAIL" for c in draft.checks):  # pragma: no cover - a bug in one of the two tools
        raise RuntimeError(f"verified certificate contradicts the exact delay margin: {draft.checks[-1]}")
    return draft.replace(verification=report.to_dict())


def rebuild(certificate: Certificate) -> Rebuilt:
    """Rebuild the conditions of a ``delay-stability`` certificate and re-derive every key it holds.

    From ``problem`` (read as a spec) and ``decision`` alone:

    * ``decision``: exactly the variables of the LKF conditions (shape, finiteness, symmetry);
    * ``checks``: one entry per condition (verify proves it), and the exact-margin reference
      recomputed whole (:func:`_reference_claim`: exact JSON, the margin itself to 1e-9 relative);
    * ``problem`` and ``assumptions``: exactly as the design writes them for this spec
      (:func:`~lmi_design.designs._common.section_claims`);
    * ``bounds.certified_delay``: exactly the delays the conditions are built with, as JSON (one
      ulp more is refuted); ``gains`` is empty;
    * ``estimates``: exactly what :func:`_references` states for this spec.
    """
    spec = DelayStabilitySpec.from_dict(certificate.problem)
    conditions = build_lkf_conditions(spec.system, spec.lkf)
    values = conditions.check_values(certificate.decision)
    references, estimates = _references(spec)
    claims = section_claims(certificate, spec.to_dict(), _assumptions(spec))
    claims += field_claims("bounds", certificate.bounds, _bounds(spec),
                           "the certified delays are exactly the delays the conditions were built with")
    claims += field_claims("estimates", certificate.estimates, estimates,
                           "not a guarantee: why no exact margin is stated", whole=True)
    claims += [_reference_claim(certificate.checks, record) for record in references]
    return Rebuilt(conditions, values, tuple(claims))


@dataclass(frozen=True)
class MaxDelayResult:
    """Outcome of :func:`max_delay`.

    Attributes
    ----------
    lkf : LKFChoice
    max_delay : float or None
        Largest verified delay scale found (``None`` if none).
    certificate : Certificate or None
        The verified certificate at ``max_delay``.
    lowest_refused : float or None
        Smallest scale at which certification failed (the bisection's upper end).
    evaluations : int
    exact_delay_margin : float or None
    """

    lkf: LKFChoice
    max_delay: float | None
    certificate: Certificate | None
    lowest_refused: float | None
    evaluations: int
    exact_delay_margin: float | None


def _try(spec: DelayStabilitySpec, scale: float, ratios: tuple[float, ...], solver: str | None):
    try:
        return design(spec.with_delays(tuple(r * scale for r in ratios)), solver=solver)
    except InfeasibleError:
        return None


def max_delay(
    spec: DelayStabilitySpec,
    *,
    solver: str | None = None,
    rel_tol: float = 2e-5,
    upper_limit: float = 1e3,
    progress: Callable[[str], None] | None = None,
) -> MaxDelayResult:
    """Bisect the largest delay at which the conditions are *verified*.

    The delays move along the ray ``h_i = r_i · s`` through the spec's
    delays (``r_i = h_i / max h``); the answer is the largest scale ``s``
    whose certificate passed :func:`lmi_design.verify.verify` (not merely
    the solver).  The bracket starts at the spec's delay and doubles or
    halves; it stops at ``rel_tol``.  Feasibility of LKF conditions is not
    proved monotone in ``h``; the result is the largest verified value the
    bisection met, and its certificate is returned.
    """
    ratios = tuple(h / max(spec.system.delays) for h in spec.system.delays)
    report = progress or (lambda message: None)
    evaluations = 0

    def attempt(scale: float):
        nonlocal evaluations
        evaluations += 1
        certificate = _try(spec, scale, ratios, solver)
        report(f"{spec.lkf.label}: h = {scale:.6g} {'certified' if certificate else 'refused'}")
        return certificate

    best_scale, best, high = largest_accepted(attempt, max(spec.system.delays), rel_tol=rel_tol,
                                              upper_limit=upper_limit, lower_limit=1e-6)
    return MaxDelayResult(spec.lkf, best_scale, best, high, evaluations, _exact_margin(spec.system))


def compare(
    spec: DelayStabilitySpec,
    *,
    choices: tuple[LKFChoice, ...] = COMPARE_CHOICES,
    solver: str | None = None,
    rel_tol: float = 2e-5,
    progress: Callable[[str], None] | None = None,
) -> tuple[MaxDelayResult, ...]:
    """:func:`max_delay` for each functional in ``choices`` (default: Jensen,
    Wirtinger, Bessel–Legendre N = 2 and 3)."""
    return tuple(
        max_delay(spec.with_lkf(choice), solver=solver, rel_tol=rel_tol, progress=progress) for choice in choices
    )


DESIGN = DesignEntry(
    name="delay-stability",
    summary="LKF stability certificate of a linear system with constant delays (Jensen / Wirtinger / Bessel-Legendre)",
    spec_type=DelayStabilitySpec,
    design=design,
    rebuild=rebuild,
    example="delay_stability.toml",
    scenario="sims.delay_stability",
    restate=lambda certificate, spec: draft_certificate(spec, certificate.decision, certificate.solver),
)

