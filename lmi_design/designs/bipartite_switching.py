"""Design ``bipartite-switching``: dwell time and fixed-time bound of kang2025 Theorem 1, proved exactly.

kang2025 (Kang et al., Drones 2025, 9, 725) steers second-order followers into the leaders' convex
hull (faction C(1)) or its mirror image (faction C(2)) while a signed, structurally balanced graph
switches among topologies with a dwell time ``T_c``.  This design takes the topologies and the
controller parameters and returns a certificate of the constants ``Ξ0 … Ξ3``, the minimum dwell
time ``T_c,min``, the settling bound ``T_f,max`` of Lemma 6 and the residual set, with every
condition of Theorem 1 (as reconstructed in docs/reconstruction/kang2025.md) and its verdict.

The four pieces of the pattern: :class:`BipartiteSwitchingSpec` (with the optional ``[simulation]``
table, :class:`SimulationSetup`; module :mod:`lmi_design.designs._bipartite_spec`), :func:`design`,
:func:`rebuild` (:mod:`lmi_design.designs._bipartite_verify`) and the scenario
:mod:`sims.bipartite_certificate` (``design-gains simulate``).  The exact conditions and the stated constants are in
:mod:`lmi_design.designs._bipartite_conditions`, the certificate's records and the CLI's report in
:mod:`lmi_design.designs._bipartite_report`; the public names of both are importable from here.

**What is proved, and how.**  No solver is involved.  The constants are computed in float64 by
:mod:`stability.kang2025_xi`, then *stated* rounded to six significant digits in the safe
direction — ``Ξ0``, ``Ξ3`` up, ``Ξ1``, ``Ξ2`` and ``Ξ_λ = min_σ λmin(Ξσ)`` down — after a relative
pad of 1e-9, so that each stated value is strictly on the safe side of the exact one.  Each is then
proved by exact constant matrix conditions (no decision variables; every Laplacian weight and
parameter read as the decimal it prints as, ``1.8 = 9/5``, the matrices built in
:class:`~fractions.Fraction` arithmetic):

* ``Ξ0·Ξi − Ξj ≻ 0`` for all ordered pairs ``i ≠ j``  (``λmax(Ξi⁻¹Ξj) < Ξ0``);
* per σ: ``Ξσ ≻ 0``, ``Ξσ − Ξ_λ·I ≻ 0``, ``Ξ̆σ − Ξ1·Ξσ ≻ 0``, ``Ξ̄σ − Ξ2·Ξσ ≻ 0``,
  ``Ξ3·Ξσ − Ξ̂σ ≻ 0``.

The verifier proves strict definiteness only, which is why the pad is needed; a strict bound is
also a non-strict one.  From the stated constants and ``problem`` alone follow ``Tc_min = ln Ξ0 / d1``
(``d1 = min(Ξ1, ρ)``, ``= ln Ξ0/Ξ1`` when ``ρ ≥ Ξ1``), ``Tf_max``
(:func:`stability.settling.switched_fixed_time_bound` with ``d1 … d4`` of the comparison inequality
(62) as corrected in docs/derivations/bipartite_switching.md (S6)), the residual sets and every
Theorem 1 verdict; each derived bound is evaluated in 50-digit decimal arithmetic from the stored
doubles (:func:`~lmi_design.designs._bipartite_conditions.derived_values`: no float64 ``log`` or
``pow``, so the same digits on every platform), padded by 1e-9 and rounded up to 12 significant
digits (:func:`~lmi_design.designs._bipartite_conditions.upper_decimal`), and ``T_c`` must exceed
that ``Tc_min``.  Any safe-side constants give a valid comparison inequality, so these
numbers are proved consequences of the stated constants.  Every number stated is proved: the
certificate has no ``estimates``.  ``rebuild`` (:mod:`lmi_design.designs._bipartite_verify`)
returns the exact conditions and re-derives every key of the certificate (its module docstring
gives each comparison rule); any other key is refuted.

**What is not proved** (stated in the certificate's ``assumptions``): the jump bound
``V(t_s) ≤ Ξ0 V(t_s⁻)`` (63) assumes that the error η is continuous at a switch, which holds only
if the hull weights ``W̄σ`` are the same in every topology (condition ``eta_continuity``); when
they differ (as in the kang2025 example) the certificate is *conditional*: its ``Tf_max`` bounds
every ``V`` that obeys (62)–(63), but (63) itself is not proved for the closed loop.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Mapping

from lmi_design.certificate import Certificate, toolbox_version
from lmi_design.designs._bipartite_conditions import (
    BOUND_KEYS,
    DIGITS,
    MAX_STEPS,
    STATED,
    comparison_from_constants,
    derived_bounds,
    exact_conditions,
    float_constants,
    stated_conditions,
    stated_from,
)
from lmi_design.designs._bipartite_report import (
    PAPER_VALUES,
    Outcome,
    certificate_sections,
    condition_record,
    format_value,
    paper_comparison,
)
from lmi_design.designs._bipartite_spec import BipartiteSwitchingSpec, SimulationSetup, spec_from_config
from lmi_design.designs._bipartite_verify import CONDITIONAL, rebuild
from lmi_design.registry import DesignEntry
from stability.errors import InfeasibleError, SpecError
from stability.kang2025_theorem import ComparisonInequality, ConditionCheck, Theorem1Result, check_theorem1
from stability.settling import SwitchedSettlingTime

__all__ = [
    "BipartiteSwitchingSpec",
    "SimulationSetup",
    "Analysis",
    "Outcome",
    "NotCertifiedError",
    "PAPER_VALUES",
    "DIGITS",
    "analyse",
    "design",
    "run",
    "rebuild",
    "spec_from_config",
    "exact_conditions",
    "comparison_from_constants",
    "stated_conditions",
    "derived_bounds",
    "condition_record",
    "paper_comparison",
    "DESIGN",
]

_CONDITIONAL = CONDITIONAL  # required conditions that make the certificate conditional (module doc)


# ---------------------------------------------------------------------------
# Analysis (no certificate yet)
# ---------------------------------------------------------------------------

@dataclass(frozen=True, eq=False)
class Analysis:
    """Everything the design computes before it writes a certificate.

    Attributes
    ----------
    spec : BipartiteSwitchingSpec
    theorem : Theorem1Result
        :func:`stability.kang2025_theorem.check_theorem1` (float constants).
    exact_constants : dict or None
        The float constants (``None`` when some ``Ξσ`` is not positive definite).
    stated : dict or None
        The stated, safe-side rounded constants.
    conditions : tuple of ConditionCheck
        Theorem 1's conditions, constant-dependent ones at the stated constants.
    bounds : dict
        The certificate's ``bounds`` (``None`` where undefined).
    comparison : ComparisonInequality or None
    settling : SwitchedSettlingTime or None
    """

    spec: BipartiteSwitchingSpec
    theorem: Theorem1Result
    exact_constants: dict | None
    stated: dict | None
    conditions: tuple[ConditionCheck, ...]
    bounds: dict
    comparison: ComparisonInequality | None
    settling: SwitchedSettlingTime | None
    steps: dict = field(default_factory=dict)

    @property
    def gating_failures(self) -> tuple[ConditionCheck, ...]:
        """Required conditions that fail and refuse the certificate (all but ``eta_continuity``)."""
        return tuple(c for c in self.conditions if c.required and not c.holds and c.name not in _CONDITIONAL)

    @property
    def caveats(self) -> tuple[ConditionCheck, ...]:
        """Required conditions that fail but only make the certificate conditional."""
        return tuple(c for c in self.conditions if c.required and not c.holds and c.name in _CONDITIONAL)

    @property
    def certified(self) -> bool:
        """Whether a certificate can be issued (no gating failure, constants defined)."""
        return not self.gating_failures and self.settling is not None

    @property
    def status(self) -> str:
        """``certified``, ``certified-conditional`` (only ``eta_continuity`` fails) or ``not-certified``."""
        if not self.certified:
            return "not-certified"
        return "certified-conditional" if self.caveats else "certified"

    def message(self) -> str:
        """One sentence: why not certified, or what the certificate is conditional on."""
        failures = self.gating_failures
        if failures:
            parts = []
            for c in failures:
                if c.name == "dwell_time":
                    tmin = c.values["ln(Xi0)/d1"]
                    hint = "; use --dwell-time above it" if math.isfinite(tmin) else ""
                    shown = f"{tmin:.6g} s" if math.isfinite(tmin) else "inf (d1 ≤ 0: no decay)"
                    parts.append(f"dwell time T_c = {c.values['T_c']:g} s is not above T_c,min = ln Ξ0/d1 = {shown} "
                                 f"(Ξ0 = {c.values['Xi0']:g}, d1 = {c.values['d1']:g}){hint}")
                else:
                    values = ", ".join(f"{k} = {format_value(v)}" for k, v in c.values.items())
                    parts.append(f"condition {c.name} fails: {c.expression} ({values})")
            return "; ".join(parts)
        if self.caveats:
            jump = self.caveats[0].values.get("max|W̄i - W̄1|", float("nan"))
            return (f"conditional: eta_continuity fails (max|W̄i − W̄1| = {jump:.3g}): the hull weights differ "
                    "between topologies, so η jumps at a switch and the jump bound (63) is not proved for the closed "
                    "loop; Tf_max bounds every V that obeys (62)-(63)")
        return "every condition of Theorem 1 holds"


def analyse(spec: BipartiteSwitchingSpec, *, steps: Mapping[str, int] | None = None,
            stated: Mapping[str, float] | None = None) -> Analysis:
    """Evaluate Theorem 1, state the constants and derive the bounds (no proof yet).

    ``steps`` moves stated constants by extra units of their last digit (safe direction); the
    design uses it if a first rounding cannot be proved.  ``stated`` takes the constants as given
    instead (verify: a certificate's, so that every other number is derived from what it states).
    """
    steps = dict(steps or {})
    result = check_theorem1(spec.topologies, spec.parameters)
    if result.constants is None:
        bounds = {key: None for key in BOUND_KEYS}
        return Analysis(spec, result, None, None, result.conditions, bounds, None, None, steps)
    constants = float_constants(result, spec.topologies)
    if stated is None:
        stated = stated_from(constants, steps, switches=len(spec.topologies.names) > 1)
    stated = dict(stated)
    bounds, comparison, settling = derived_bounds(spec, stated)
    return Analysis(spec, result, constants, stated, stated_conditions(result, stated), bounds, comparison,
                    settling, steps)


# ---------------------------------------------------------------------------
# Certificate
# ---------------------------------------------------------------------------

class NotCertifiedError(InfeasibleError):
    """A Theorem 1 condition fails (e.g. ``T_c ≤ T_c,min``); ``analysis`` holds every verdict."""

    def __init__(self, analysis: Analysis) -> None:
        self.analysis = analysis
        super().__init__(analysis.message())


def _draft(analysis: Analysis) -> Certificate:
    s = certificate_sections(analysis, exact_conditions(analysis.spec, analysis.stated))
    return Certificate.create(
        design="bipartite-switching", problem=s.problem, decision={}, gains=s.gains, bounds=s.bounds,
        estimates=s.estimates, assumptions=s.assumptions, checks=s.checks,
        solver={"name": "none", "version": toolbox_version(), "status": "closed-form",
                "note": "no decision variables: constant exact conditions"},
    )


def _certify(analysis: Analysis) -> Certificate:
    from lmi_design.verify import verify

    for _ in range(MAX_STEPS + 1):
        draft = _draft(analysis)
        report = verify(draft)
        if report.verified:
            return draft.replace(verification=report.to_dict())
        open_ = [r.name.split()[0] for r in report.conditions if not r.verdict.value == "VERIFIED"]
        if not open_ or any(name not in STATED for name in open_):
            break
        # a rounding the float eigensolver got wrong: one more unit of the last digit, safe side
        steps = dict(analysis.steps)
        for name in set(open_):
            steps[name] = steps.get(name, 0) + 1
        analysis = analyse(analysis.spec, steps=steps)
        if not analysis.certified:
            raise NotCertifiedError(analysis)
    raise InfeasibleError(f"the stated constants could not be proved ({report.message})")


def design(spec: BipartiteSwitchingSpec, *, solver: str | None = None) -> Certificate:
    """Evaluate Theorem 1, state and prove the constants, return a verified certificate.

    ``solver`` is accepted for the registry's signature and must be ``None`` (nothing is solved).

    Raises
    ------
    NotCertifiedError
        A required condition other than ``eta_continuity`` fails (``T_c ≤ T_c,min``: the message
        has both numbers); ``.analysis`` holds every verdict.
    """
    if solver is not None:
        raise SpecError("--solver", "bipartite-switching solves nothing (closed-form, exact conditions)")
    analysis = analyse(spec)
    if not analysis.certified:
        raise NotCertifiedError(analysis)
    return _certify(analysis)


# ---------------------------------------------------------------------------
# The CLI's run
# ---------------------------------------------------------------------------

def run(spec: BipartiteSwitchingSpec, *, plot_dir: str | Path | None = None) -> Outcome:
    """Design (a certificate only if certified) and, with ``plot_dir``, the T_f-vs-T_c figure.

    The figure is drawn whenever the constants are defined (``Ξ1 > 0``), also when ``T_c`` is too
    short: it shows how large ``T_c`` must be.
    """
    analysis = analyse(spec)
    certificate = None
    if analysis.certified:
        certificate = _certify(analysis)
    plot = None
    if plot_dir is not None and analysis.comparison is None:
        plot = {"path": None, "reason": "T_f is undefined: some Ξσ is indefinite or Ξ1 ≤ 0"}
    elif plot_dir is not None:
        from lmi_design.designs._bipartite_plots import plot_dwell_curves

        c = analysis.comparison
        plot = plot_dwell_curves(Path(plot_dir) / "dwell_time.png", d1=c.d1, d2=c.d2, d3=c.d3, iota=c.iota, j=c.j,
                                 mu=c.mu, chi=spec.parameters.chi, dwell_time=spec.parameters.dwell_time)
    return Outcome(analysis, certificate, plot)


DESIGN = DesignEntry(
    name="bipartite-switching",
    summary="dwell time and fixed-time bound of bipartite containment under switching signed topologies (kang2025)",
    spec_type=BipartiteSwitchingSpec,
    design=design,
    rebuild=rebuild,
    example="bipartite_switching_kang2025.toml",
    scenario="sims.bipartite_certificate",
)
