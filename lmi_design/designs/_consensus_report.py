"""What the ``consensus-asde`` design reports: the certificate's sections and the CLI's outcome.

The JSON record of a condition of xiong2025 Theorems 1–3, the certificate's ``checks`` and
``assumptions``, all of it as :func:`certificate_sections` (what the design writes and
:func:`lmi_design.designs._consensus_verify.rebuild` recomputes), the CLI's :class:`Outcome`
(``--json`` payload and text report) and the paper's claims for comparison (:data:`PAPER_CLAIMS`).  Nothing here computes a bound or decides whether a
certificate is issued (:mod:`lmi_design.designs.consensus_asde`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, Mapping, Sequence

from lmi_design.certificate import Certificate
from lmi_design.designs._closed_form import Sections
from lmi_design.designs._consensus_spec import gains_from_parameters
from stability.kang2025_theorem import ConditionCheck
from stability.xiong2025_example import LeaderBounds, Xiong2025Parameters

if TYPE_CHECKING:
    from lmi_design.designs.consensus_asde import ConsensusAnalysis

__all__ = ["PAPER_CLAIMS", "Outcome", "theorem_of", "condition_record", "changed_gains", "verifiable_checks",
           "certificate_checks", "certificate_assumptions", "certificate_sections", "format_value"]

#: What xiong2025 §4 reports from its simulations (not bounds), next to our numbers they compare with:
#: the bound ``T_o`` and the estimate ``T_ic_minus_T_ob``.
PAPER_CLAIMS: Mapping[str, tuple[str, float]] = {
    "T_o": ("the DFTO converges within 1.2 s", 1.2),
    "T_ic_minus_T_ob": ("tracking within 2.3 s", 2.3),
}
_THEOREMS = {"observer_": "theorem1", "ftdo_": "theorem2", "tracking_": "theorem3"}


def theorem_of(name: str) -> str:
    """``theorem1`` (DFTO), ``theorem2`` (FTDO) or ``theorem3`` (ASDE) for a condition name.

    Examples
    --------
    >>> theorem_of("observer_c_n"), theorem_of("ftdo_hurwitz_A1"), theorem_of("tracking_sigma")
    ('theorem1', 'theorem2', 'theorem3')
    """
    for prefix, theorem in _THEOREMS.items():
        if name.startswith(prefix):
            return theorem
    raise KeyError(name)


def format_value(value: Any) -> str:
    """A number as the reports print it (six significant digits)."""
    return f"{value:.6g}" if isinstance(value, float) else str(value)


def _json_number(value: Any) -> Any:
    value = float(value)
    return value if math.isfinite(value) else None


def condition_record(check: ConditionCheck) -> dict:
    """JSON form of a condition: expression, values (non-finite as ``null``), verdict, required, stated, source."""
    return {"expression": check.expression, "values": {k: _json_number(v) for k, v in check.values.items()},
            "verdict": check.verdict, "required": check.required, "stated": check.stated, "source": check.source}


def changed_gains(given: Xiong2025Parameters, designed: Xiong2025Parameters) -> dict:
    """The observer gains the design changed: ``{"c_3": {"given": 10.0, "designed": …}, "gamma_2": …}``.

    Examples
    --------
    >>> import dataclasses
    >>> from stability.xiong2025_example import XIONG2025_PARAMETERS as p
    >>> changed_gains(p, dataclasses.replace(p, c_n=20.0))
    {'c_3': {'given': 10.0, 'designed': 20.0}}
    """
    out = {}
    if designed.c_n != given.c_n:
        out[f"c_{given.n}"] = {"given": given.c_n, "designed": designed.c_n}
    for k, (a, b) in enumerate(zip(given.gamma, designed.gamma)):
        if a != b:
            out[f"gamma_{k + 1}"] = {"given": a, "designed": b}
    return out


def _condition_check(prefix: str, c: ConditionCheck) -> dict:
    kind = "required" if c.required else "not required (reported)"
    return {"name": f"{prefix}.{c.name}", "verdict": "PASS" if c.holds else "FAIL", "value": condition_record(c),
            "meaning": f"{c.source}: {c.expression} ({kind}{'' if c.stated else '; not stated by the paper'})"}


def verifiable_checks(conditions: Sequence[ConditionCheck], given_conditions: Sequence[ConditionCheck],
                      given: Xiong2025Parameters, designed: Xiong2025Parameters, formula: Mapping | None) -> list:
    """The ``checks`` that verification recomputes: every condition at the designed gains
    (``theorem1.observer_c_n`` …), the conditions the given gains fail and the designed ones pass
    (``given.observer_c_n`` …, verdict INFO), the changed gains and Theorem 2's unproved formula."""
    out = [_condition_check(theorem_of(c.name), c) for c in conditions]
    fixed = {c.name for c in conditions if c.holds}
    for c in given_conditions:
        if not c.holds and c.name in fixed:
            out.append({"name": f"given.{c.name}", "verdict": "INFO", "value": condition_record(c),
                        "meaning": "the given (paper's) parameters fail this condition; the designed gains pass it"})
    out.append({"name": "design.changed_gains", "verdict": "INFO", "value": changed_gains(given, designed),
                "meaning": "given → designed: Theorem 1's c_n and γ_k raised to margin × their minimum "
                           "where needed"})
    if formula is not None:
        out.append({"name": "theorem2.T_ob_formula", "verdict": "INFO", "value": dict(formula),
                    "meaning": "Theorem 2's printed T_ob with Q1 = Q2 = I, Υ = λmin(P2), and T_ic = T_ob + "
                               "T_ic_minus_T_ob, T = T_o + max T_ic: NOT bounds (T_ob changes under Q_i → cQ_i, "
                               "which leaves the theorem's hypotheses unchanged; docs/reconstruction/xiong2025.md)"})
    return out


def _guarantee(bounds: Mapping[str, Any]) -> str:
    return (f"Every follower's DFTO estimate equals the leader's state for t ≥ T_o = {bounds['T_o']:.6g} s "
            f"(Theorem 1 as cited, see assumptions; ε ≥ {bounds['epsilon']:.6g}, λmin(L+B) ≥ "
            f"{bounds['lambda_min']:.6g}), while the leader stays within the leader bounds of the assumptions. "
            "Nothing is bounded after that: Theorem 2's T_ob is not a bound (it changes under Q → cQ), and "
            "Theorem 3's T_ic − T_ob is the time to reach a residual set that grows with B_j = sup|ẋ_jd|, which "
            "is not shown finite; both, and T_ic, T, are estimates, not guarantees.")


def certificate_checks(analysis: ConsensusAnalysis) -> list:
    """The certificate's ``checks``: :func:`verifiable_checks` and the guarantee in words."""
    a = analysis
    out = verifiable_checks(a.conditions, a.given_conditions, a.given, a.designed, a.formula)
    out.append({"name": "guarantee", "verdict": "INFO", "value": _guarantee(a.bounds),
                "meaning": "what the conditions and the stated bounds give, under the assumptions"})
    return out


def certificate_sections(analysis: ConsensusAnalysis) -> Sections:
    """Everything a certificate of ``analysis`` (a certified one) holds: the design writes it,
    ``rebuild`` recomputes it."""
    a = analysis
    return Sections(problem=a.spec.to_dict(), gains=gains_from_parameters(a.designed), bounds=a.bounds,
                    estimates=a.estimates, assumptions=certificate_assumptions(a), checks=certificate_checks(a))


def _leader_record(leader: LeaderBounds) -> dict:
    return {"f_lipschitz": list(leader.f_lipschitz), "g_lipschitz": list(leader.g_lipschitz),
            "next_state_bound": list(leader.next_state_bound), "g_n_bound": leader.g_n_bound,
            "u0_bound": leader.u0_bound}


def certificate_assumptions(analysis: ConsensusAnalysis) -> list:
    """The certificate's ``assumptions``: what the guarantee takes for granted."""
    spec = analysis.spec
    return [
        {"name": "leader bounds",
         "statement": "Theorem 1's conditions use bounds of the leader's dynamics (max‖∇f_0k‖, max|x_0,k+1|, "
                      "ḡ_0n, ū_0) computed for the arm on the reference of scenario "
                      f"{spec.scenario} (stability.xiong2025_leader.leader_bounds): they hold once the leader tracks "
                      "its reference exactly; the leader's start-up transient is not covered",
         "value": _leader_record(analysis.leader)},
        {"name": "arm constants",
         "statement": "N, B, D, M, H, Km are ours, not the paper's (xiong2025 takes them from its ref. [46], not "
                      "in the text); the leader bounds and ḡ = (1, 1/D) of σ depend on them",
         "value": {k: getattr(spec.arm, k) for k in ("N", "B", "D", "M", "H", "Km")}},
        {"name": "T_o rests on Theorem 1",
         "statement": "bounds.T_o = nμπ/ε rests on xiong2025 Theorem 1 as the paper cites it from its ref. [38], "
                      "which the toolbox does not re-derive: that the γ_k and c_n terms dominate the leader's "
                      "dynamics under the gain conditions (checked, theorem1.*), and that the n channels converge "
                      "in cascade, each within the time of its own inequality once the lower ones have. Re-derived "
                      "and tested: the per-channel inequality V̇ ≤ −εV^(1−1/(2μ)) − εV^(1+1/(2μ)) for the "
                      "theorem's gains (docs/derivations/settling.md §3) and its settling time πμ/ε (li2025 "
                      "Lemma 1, exact for the comparison system, §1)"},
        {"name": "T_ob not a bound",
         "statement": "Theorem 2's T_ob is scale-dependent (Q_i → cQ_i leaves its hypotheses unchanged and makes "
                      "it arbitrarily small) and is not a proved bound (docs/reconstruction/xiong2025.md, "
                      "'Bounds'); T_ob, T_ic = T_ob + T_ic_minus_T_ob and T = T_o + max T_ic are therefore "
                      "estimates (their values with Q = I), not bounds"},
        {"name": "ASDE compensation",
         "statement": "Theorem 3's proof needs e(d − c) ≤ −e·d̃ (34)-(35); it holds for ASDE (and NBCDC, CDN) "
                      "but fails for ACDN, so the certificate is for ASDE only",
         "value": "asde"},
        {"name": "bounded command derivatives",
         "statement": "Theorem 3 assumes B_j = sup|ẋ_jd| finite; with μ1 < 1 the sig^μ1 terms of the command "
                      "filters have unbounded slope at ξ = 0, so this is assumed, not shown. The residual set Ω "
                      "that T_ic_minus_T_ob reaches grows with B_j, so T_ic_minus_T_ob and its rates η, ζ are "
                      "estimates, not bounds",
         "value": {"mu1": analysis.designed.mu1}},
        {"name": "DFTO not distributed",
         "statement": "the DFTO's γ term as printed, γ_k sign(ξ^i_k)·S_k with S_k = Σ_(m≤k) Σ_l |ξ^l_m|, uses "
                      "every follower's error (not distributed); Theorem 1 covers that form, not the local one"},
        {"name": "graph",
         "statement": "one leader; the follower graph undirected with nonnegative weights and every follower "
                      "reached by the leader (checked); λmin(L + B) as stated in bounds.lambda_min",
         "value": {"followers": spec.n_followers}},
        {"name": "readings",
         "statement": "the garbled text read as in docs/reconstruction/xiong2025.md: ε > 0 (printed ε < 0), "
                      "μ ≥ 1 (printed μ ∈ (0, 1], reported as observer_mu_stated), γ_k = c/λmin(L+B), "
                      "σ ≥ 0 (printed = 0), the companion matrices A1, A2"},
        {"name": "float64 closed forms",
         "statement": "no matrix conditions and no solver: the conditions are evaluated in float64 and every "
                      "stated bound (T_o, epsilon, lambda_min) is its float64 value padded by 1e-9 (lambda_min: "
                      "by 1e-9·λmax(L + B)) and rounded to 6 significant digits on the safe side (rates down, "
                      "times up), epsilon and T_o evaluated at the stated lambda_min (ε increases with λ, so a "
                      "lower bound of λmin(L + B) gives a lower ε and a higher T_o, whatever the eigensolver's "
                      "error); the raised observer gains divide by the stated lambda_min (γ_k = margin·need_k/"
                      "lambda_min, rounded up by it), so no gain depends on the platform's eigensolver; the "
                      "estimates are float64 values"},
    ]


# ---------------------------------------------------------------------------
# The CLI's outcome
# ---------------------------------------------------------------------------

def _ours(analysis: ConsensusAnalysis, key: str) -> float | None:
    """Our number for a paper's claim: the bound, or the estimate's value."""
    return analysis.bounds[key] if key in analysis.bounds else analysis.estimates[key]["value"]


def _values(check: ConditionCheck) -> str:
    return ", ".join(f"{k} = {format_value(float(v))}" for k, v in check.values.items())


@dataclass(frozen=True, eq=False)
class Outcome:
    """What the CLI reports: the analysis and the certificate (``None`` when not certified)."""

    analysis: ConsensusAnalysis
    certificate: Certificate | None

    def payload(self, path: Path | None = None) -> dict:
        """The ``--json`` object: status, gains, bounds and every condition, also on failure."""
        a = self.analysis
        return {
            "design": "consensus-asde", "status": a.status, "message": a.message(),
            "certificate": str(path) if path is not None else None,
            "digest": self.certificate.digest if self.certificate is not None else None,
            "verified": self.certificate is not None,
            "scenario": a.spec.scenario, "initial": a.spec.initial, "observer_gains": a.spec.observer_gains,
            "margin": a.spec.margin,
            "bounds": dict(a.bounds), "proved": {k: a.certified and a.bounds[k] is not None for k in a.bounds},
            "estimates": {k: dict(v) for k, v in a.estimates.items()},
            "T_ob_formula": dict(a.formula) if a.formula is not None else None,
            "changed_gains": changed_gains(a.given, a.designed),
            "conditions": [{"name": c.name, **condition_record(c)} for c in a.conditions],
            "given_failing": [c.name for c in a.given_conditions if not c.holds],
            "paper": ({k: {"paper": text, "paper_value": v, "ours": _ours(a, k)}
                       for k, (text, v) in PAPER_CLAIMS.items()} if a.spec.is_paper_graph else None),
        }

    def text(self, path: Path | None = None) -> str:
        """Human-readable report: conditions, changed gains, bounds (proved or not), the paper's claims."""
        a, spec = self.analysis, self.analysis.spec
        head = f"certified: {path}" if a.status == "certified" else "NOT certified (no certificate written)"
        reference = "x_01d = 2 sin 2.25t" if spec.scenario == 1 else "step 1.3 at 3.5 s through 1/(0.1s + 1)"
        lines = [head,
                 f"  xiong2025 §4, scenario {spec.scenario} ({reference}), initial condition ({spec.initial}); "
                 f"{spec.n_followers} followers, λmin(L+B) = {spec.lambda_min:.6g}",
                 f"  observer gains: {spec.observer_gains}"
                 + (f" (c_n, γ_k raised to {spec.margin:g} × Theorem 1's minimum where needed)"
                    if spec.observer_gains == "theorem1" else " (the parameters unchanged)")]
        lead = a.leader
        lines.append(f"  leader bounds (on the reference): ū_0 = {lead.u0_bound:.6g} V, ḡ_0{a.given.n}·ū_0 = "
                     f"{lead.g_n_bound * lead.u0_bound:.6g}, max‖∇f_0k‖ = "
                     + ", ".join(f"{v:.6g}" for v in lead.f_lipschitz)
                     + ", max|x_0,k+1| = " + ", ".join(f"{v:.6g}" for v in lead.next_state_bound))
        changed = changed_gains(a.given, a.designed)
        if changed:
            lines.append("  gains changed by the design (paper → designed):")
            for name, v in changed.items():
                shown = name.replace("gamma_", "γ_")
                lines.append(f"    {shown:<6}{v['given']:>12.6g} → {v['designed']:.6g}")
        lines.append(f"  conditions ({'designed' if changed else 'given'} gains):")
        lines.append(f"    {'condition':<22}{'verdict':<8}{'required':<10}values")
        for c in a.conditions:
            lines.append(f"    {c.name:<22}{('holds' if c.holds else 'FAILS'):<8}{('yes' if c.required else 'no'):<10}"
                         f"{_values(c)}")
        failing = [c.name for c in a.given_conditions if not c.holds]
        if changed and failing:
            lines.append(f"  the given (paper's) parameters fail: {', '.join(failing)}")
        lines.append("  bounds:" if a.certified else "  bounds (NOT certified: nothing below is proved for these gains):")
        proved = "proved: " if a.certified else ""
        notes = {"T_o": f"{proved}every DFTO estimate is exact for t ≥ T_o (Theorem 1, as cited from its ref. [38])"}
        for key, value in a.bounds.items():
            time = key.startswith("T")
            shown = "—" if value is None else f"{value:.6g}{' s' if time else ''}"
            note = "undefined" if value is None else notes.get(key, f"{proved}rounded down (the safe side)")
            label = key if time else f"{key} ≥"
            lines.append(f"    {label:<17}{shown:>12}  {note}")
        lines.append("  estimates (NOT bounds):")
        notes = {"T_ic_minus_T_ob": "Theorem 3: tracking reaches a residual set that grows with B_j (not shown "
                                    "finite), once the FTDO has converged",
                 "eta": "Theorem 3's rate η (enters only T_ic_minus_T_ob)",
                 "zeta": "Theorem 3's rate ζ (enters only T_ic_minus_T_ob)",
                 "T_ob": "Theorem 2's printed formula with Q = I: changes under Q → cQ",
                 "T_ic": "contains T_ob", "T": "contains T_ob"}
        for key, entry in a.estimates.items():
            value, time = entry["value"], key.startswith("T")
            shown = "—" if value is None else f"{value:.6g}{' s' if time else ''}"
            lines.append(f"    {key:<17}{shown:>12}  {notes[key]}")
        if spec.is_paper_graph:
            lines.append("  the paper's claims (xiong2025 §4, observed in its simulations):")
            for key, (text, _) in PAPER_CLAIMS.items():
                ours = _ours(a, key)
                kind = "bound" if key in a.bounds else "estimate"
                lines.append(f"    {text:<32} ours: {key} = " + ("—" if ours is None else f"{ours:.6g} s ({kind})"))
        if a.status != "certified":
            lines.append(f"  {a.message()}")
        if self.certificate is not None:
            lines.append(f"  digest: {self.certificate.digest}")
        return "\n".join(lines)
