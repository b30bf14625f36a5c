"""What the ``attitude-selftriggered`` design reports: the certificate's records and the CLI's outcome.

The certificate's sections (:func:`certificate_sections`: what the design writes and
:func:`lmi_design.designs._attitude_verify.rebuild` recomputes, ``checks`` and ``assumptions``
among them), and the CLI's :class:`Outcome` (``--json`` payload and text report).  Nothing here
computes a number or decides whether a certificate is
issued (:mod:`lmi_design.designs._attitude_conditions`, :mod:`lmi_design.designs.attitude_selftriggered`).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, Mapping, Sequence

from lmi_design.certificate import Certificate
from lmi_design.designs._attitude_conditions import UNPROVED_REASONS, Condition
from lmi_design.designs._attitude_spec import gains_from_problem
from lmi_design.designs._closed_form import Sections

if TYPE_CHECKING:
    from lmi_design.designs._attitude_conditions import AttitudeAnalysis

__all__ = ["Outcome", "verifiable_checks", "certificate_checks", "certificate_assumptions", "certificate_sections",
           "guarantee"]


def _shown(value: Any) -> str:
    return f"{value:.6g}" if isinstance(value, float) else str(value)


def guarantee(bounds: Mapping[str, Any], lemma1: Mapping[str, Any]) -> str:
    """The guarantee in words: what the stated numbers say and what is not stated."""
    return ("Every hypothesis of wu2025's theorem listed in checks holds for this problem. The self-triggered "
            "rule (36) makes every execution interval shorter than trigger_interval_max = "
            f"{bounds['trigger_interval_max']:.6g} s ((g + g_bar)/Fv) and longer than (g_bar - g)/max{{Fv, "
            "sup|d eps*/dt|}, a number only once sup|d eps*/dt| is known. Nothing is proved about convergence: "
            f"Lemma 1's t_max ({lemma1['t_max_lemma1_unproved']:.6g} s) is not a proved bound for this controller "
            "(reasons (a)-(d) in assumptions), so t_max and constraints_from (the theorem's T*, from which the "
            "states stay inside their bounds) are estimates, not bounds.")


def verifiable_checks(conditions: Sequence[Condition], lemma1: Mapping[str, Any], trigger: Mapping[str, Any],
                      bounds: Mapping[str, Any]) -> list:
    """The ``checks`` verification recomputes: every condition (``wu2025.assumption1_graph`` …), Lemma 1's
    unproved ``t_max`` (``lemma1.t_max_unproved``), the execution interval (``self_trigger.interval``)
    and the guarantee in words."""
    out = [c.check("wu2025") for c in conditions]
    out.append({"name": "lemma1.t_max_unproved", "verdict": "INFO", "value": dict(lemma1),
                "meaning": "Lemma 1's t_max with Q1, Q2 of (48): NOT a bound (proved: false; reasons (a)-(d)); "
                           "stated as estimates.t_max"})
    out.append({"name": "self_trigger.interval", "verdict": "INFO", "value": dict(trigger),
                "meaning": "the execution interval of (36): below (g + g_bar)/Fv (stated, rounded up, as "
                           "bounds.trigger_interval_max); above (g_bar - g)/max{Fv, sup|d eps*/dt|}, a formula "
                           "(sup|d eps*/dt| is not known a priori, estimates.trigger_interval_min has no value; "
                           "with it at most Fv the interval is at least lower_if_rate_at_most_Fv)"})
    out.append({"name": "self_trigger.guarantee", "verdict": "INFO", "value": guarantee(bounds, lemma1),
                "meaning": "what the conditions and the stated bounds give, under the assumptions"})
    return out


def certificate_checks(analysis: AttitudeAnalysis) -> list:
    """The certificate's ``checks``: :func:`verifiable_checks` of the analysis."""
    a = analysis
    return verifiable_checks(a.conditions, a.lemma1, a.trigger, a.bounds)


def certificate_assumptions(analysis: AttitudeAnalysis) -> list:
    """The certificate's ``assumptions``: what the statement takes for granted, and what it does not claim."""
    spec, g = analysis.spec, analysis.spec.problem.gains
    leader = next(c for c in analysis.conditions if c.name == "assumption2_leader").values
    everywhere = leader["guaranteed"] > 0.0
    return [
        {"name": "t_max not proved",
         "statement": "Lemma 1's t_max = 1/(Q1 q (1 - c)) + 1/(Q2 q (c_bar - 1)) is computed (check "
                      "lemma1.t_max_unproved) and stated as an estimate (estimates.t_max), not as a bound: "
                      + "; ".join(UNPROVED_REASONS),
         "value": list(UNPROVED_REASONS)},
        {"name": "constraints not proved",
         "statement": "the theorem's claim that every angle and rate stays inside its bounds from T* on follows "
                      "from a bounded V, i.e. from the same steps (25)-(48) as t_max: T* is stated as an estimate "
                      "(estimates.constraints_from), not as a bound. The deferral itself (s = ħL starts inside, "
                      "ħ = 1 from T*) is checked by iota_limit"},
        {"name": "our constants",
         "statement": "§4 does not print Λ (ours: Λ = adaptation_gain · I), Lemma 1's q or ı (ours: ı = "
                      "iota_fraction × the limit (11), per state, gains.iota)",
         "value": {"adaptation_gain": g.adaptation_gain, "q": g.q, "iota_fraction": g.iota_fraction}},
        {"name": "graph",
         "statement": ("Figure 1 is not in the text: the graph is ours (stability.wu2025_example.WU2025_NETWORK); "
                       if spec.is_paper_problem else "the graph of problem.graph; ")
                      + "one leader, every follower reached from it, structurally balanced with the factions τ "
                        "of check wu2025.structural_balance",
         "value": {"followers": spec.n_followers}},
        {"name": "leader inside its bounds",
         "statement": ("Assumption 2 holds at every t >= 0 (the sinusoid sums' guaranteed extremes leave a "
                       "positive margin)" if everywhere else
                       "Assumption 2 is checked on a grid of [0, t_end] only (the guaranteed extremes do not "
                       "separate the leader from its bounds); beyond t_end it is assumed"),
         "value": {"t_end": leader["t_end"], "grid_step": leader["grid_step"], "guaranteed": leader["guaranteed"]}},
        {"name": "self-triggered interval",
         "statement": "the interval's upper bound (g + g_bar)/Fv is a property of the rule (36); its lower bound "
                      "(g_bar - g)/max{Fv, sup|d eps*/dt|} is positive only while |d eps*/dt| stays bounded, "
                      "which the certificate does not show (Zeno-freeness is not certified)"},
        {"name": "readings",
         "statement": "the garbled text read as in docs/reconstruction/wu2025.md: the bounds' lost minus signs, "
                      "ϱ = exp(-10t), d21 = d22 = 0.02, membership centres 10(3 - m), the initial angles as "
                      "printed (rates 0)"},
        {"name": "float64 closed forms",
         "statement": "no matrix conditions and no solver: the conditions and Q1, Q2 are float64 evaluations; "
                      "trigger_interval_max is the exact value of the stored gains rounded up to 6 significant "
                      "digits; gains.iota is IEEE arithmetic of the problem's numbers (the bounds at t = 0 "
                      "without a trigonometric call)"},
    ]


def certificate_sections(analysis: AttitudeAnalysis) -> Sections:
    """Everything the certificate holds for ``analysis``: the design writes it, ``rebuild`` recomputes it."""
    a = analysis
    return Sections(problem=a.spec.to_dict(), gains=gains_from_problem(a.spec.problem), bounds=a.bounds,
                    estimates=a.estimates, assumptions=certificate_assumptions(a), checks=certificate_checks(a))


# ---------------------------------------------------------------------------
# The CLI's outcome
# ---------------------------------------------------------------------------

def _values(c: Condition) -> str:
    return ", ".join(f"{k} = {_shown(v)}" for k, v in c.values.items() if k not in ("t_end", "grid_step"))


@dataclass(frozen=True, eq=False)
class Outcome:
    """What the CLI reports: the analysis and the certificate (``None`` when not certified)."""

    analysis: AttitudeAnalysis
    certificate: Certificate | None

    def payload(self, path: Path | None = None) -> dict:
        """The ``--json`` object: status, bounds, estimates, every condition, Lemma 1's record, also on failure."""
        a = self.analysis
        return {
            "design": "attitude-selftriggered", "status": a.status, "message": a.message(),
            "certificate": str(path) if path is not None else None,
            "digest": self.certificate.digest if self.certificate is not None else None,
            "verified": self.certificate is not None, "paper_problem": a.spec.is_paper_problem,
            "simulation": {**a.spec.simulation.to_dict(), "steps": a.spec.simulation.steps},
            "bounds": dict(a.bounds), "proved": {k: a.certified for k in a.bounds}, "estimates": dict(a.estimates),
            "t_max_lemma1_unproved": dict(a.lemma1), "self_trigger": dict(a.trigger),
            "conditions": [{"name": c.name, **c.record()} for c in a.conditions],
        }

    def text(self, path: Path | None = None) -> str:
        """Human-readable report: conditions, the proved bound, the estimates and why they are not bounds."""
        a, spec = self.analysis, self.analysis.spec
        head = f"certified: {path}" if a.certified else "NOT certified (no certificate written)"
        source = "wu2025 §4 (our graph for the missing Figure 1)" if spec.is_paper_problem else "wu2025, own problem"
        sim = spec.simulation
        lines = [head, f"  {source}; {spec.n_followers} followers; horizon t_end = {sim.t_end:g} s, dt = {sim.dt:g} s "
                       f"({sim.steps} steps)",
                 "  conditions:", f"    {'condition':<20}{'verdict':<8}values"]
        for c in a.conditions:
            lines.append(f"    {c.name:<20}{c.verdict:<8}{_values(c)}")
        proved = "proved: " if a.certified else ""
        t, s = a.lemma1, a.trigger
        lines += ["  bounds:" if a.certified else "  bounds (NOT certified: nothing below is proved):",
                  f"    trigger_interval_max {a.bounds['trigger_interval_max']:>10.6g} s  {proved}every execution "
                  f"interval of (36) is below (g + ḡ)/Ϝ = {s['upper']:.6g} s",
                  "  estimates (NOT guarantees):",
                  f"    t_max                {a.estimates['t_max']['value']:>10.6g} s  Lemma 1's number "
                  f"(Q1 = {t['Q1']:.6g}, Q2 = {t['Q2']:.6g}, q = {t['q']:g}), not proved for this controller:"]
        lines += [f"      {reason}" for reason in t["reasons"]]
        lines += [f"    trigger_interval_min {'—':>10}    no number: ≥ (ḡ − g)/max{{Ϝ, sup|ϵ̇*|}} = "
                  f"{s['g_bar_minus_g']:.6g}/max{{{s['Fv']:g}, sup|ϵ̇*|}} s, sup|ϵ̇*| unknown a priori",
                  f"    constraints_from     {a.estimates['constraints_from']['value']:>10.6g} s  the theorem's T*: "
                  "the constraints from T* on rest on the same steps as t_max"]
        if not a.certified:
            lines.append(f"  {a.message()}")
        if self.certificate is not None:
            lines.append(f"  digest: {self.certificate.digest}")
        return "\n".join(lines)
