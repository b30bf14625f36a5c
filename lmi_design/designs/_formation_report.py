"""What the ``formation-uav-ugv`` design reports: the certificate's records and the CLI's outcome.

The certificate's sections (:func:`certificate_sections`: what the design writes and
:func:`lmi_design.designs._formation_verify.rebuild` recomputes, ``checks`` and ``assumptions``
among them), and the CLI's :class:`Outcome` (``--json`` payload and text report).  Nothing here
computes a number or decides whether a certificate is
issued (:mod:`lmi_design.designs._formation_conditions`, :mod:`lmi_design.designs.formation_uav_ugv`).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, Mapping, Sequence

from lmi_design.certificate import Certificate
from lmi_design.designs._closed_form import Sections
from lmi_design.designs._common import lambda_min_floor
from lmi_design.designs._formation_conditions import UNPROVED_REASONS, Condition
from lmi_design.designs._formation_spec import gains_from_problem

if TYPE_CHECKING:
    from lmi_design.designs._formation_conditions import FormationAnalysis

__all__ = ["Outcome", "verifiable_checks", "certificate_checks", "certificate_assumptions", "certificate_sections",
           "guarantee"]


def _shown(value: Any) -> str:
    return f"{value:.6g}" if isinstance(value, float) else str(value)


def guarantee(bounds: Mapping[str, Any], theorem3: Mapping[str, Any]) -> str:
    """The guarantee in words: what the stated numbers say and what is not stated."""
    return ("Every hypothesis li2025 states that is listed in checks holds for this problem. The fixed-time "
            "estimator makes every follower's estimate of the leader's x, y and heading exact by "
            f"estimator_time_x, _y, _theta = {bounds['estimator_time_x']:.6g}, {bounds['estimator_time_y']:.6g}, "
            f"{bounds['estimator_time_theta']:.6g} s, so by T_s = estimator_time = {bounds['estimator_time']:.6g} s "
            "(pi m/(2 sqrt(C D)), rounded up), whatever the initial estimates. Nothing else is proved: the UAVs' "
            "tracking is asymptotic (Theorem 2, LaSalle), Theorem 3's time for the UGVs' formation "
            f"({theorem3['t_max_unproved']:.6g} s with our alpha, beta, varpi; the printed formula gives "
            f"{theorem3['t_printed_formula']:.6g} s) is not a proved bound (reasons (a)-(e) in assumptions), and "
            "no distance between UGVs is guaranteed (the RPF needs the same unproved boundedness), so "
            "uav_tracking_time, ugv_formation_time and min_distance_guarantee are estimates, not bounds.")


def verifiable_checks(conditions: Sequence[Condition], estimator: Mapping[str, Any], uav: Mapping[str, Any],
                      theorem3: Mapping[str, Any], collision: Mapping[str, Any], bounds: Mapping[str, Any]) -> list:
    """The ``checks`` verification recomputes: every condition (``li2025.assumption2_graph`` …), the
    estimator's times (``estimator.settling_times``), the UAVs' (``uav.tracking_time``), Theorem 3's
    unproved time (``theorem3.t_max_unproved``), the distance (``collision.min_distance``) and the
    guarantee in words (``formation.guarantee``)."""
    out = [c.check("li2025") for c in conditions]
    out += [
        {"name": "estimator.settling_times", "verdict": "INFO", "value": dict(estimator),
         "meaning": "li2025 (20), (22), (23): T = pi m/(2 sqrt(C D)) per coordinate, proved (Lemma 1 on the exact "
                    "error dynamics); stated rounded up as bounds.estimator_time_x, _y, _theta and T_s as "
                    "bounds.estimator_time"},
        {"name": "uav.tracking_time", "verdict": "INFO", "value": dict(uav),
         "meaning": "Theorem 2 gives no time (asymptotic, LaSalle): estimates.uav_tracking_time has no value"},
        {"name": "theorem3.t_max_unproved", "verdict": "INFO", "value": dict(theorem3),
         "meaning": "Theorem 3's alpha, beta of (63) and Lemma 3's time with the exponents (p2+1)/2, (q2+1)/2, "
                    "next to the printed formula's: NOT a bound (proved: false; reasons (a)-(e)); "
                    "stated as estimates.ugv_formation_time"},
        {"name": "collision.min_distance", "verdict": "INFO", "value": dict(collision),
         "meaning": "R_in and the distances the simulation's min_ugv_distance is compared with; no distance is "
                    "guaranteed: li2025's R_in is stated as estimates.min_distance_guarantee"},
        {"name": "formation.guarantee", "verdict": "INFO", "value": guarantee(bounds, theorem3),
         "meaning": "what the conditions and the stated bounds give, under the assumptions"},
    ]
    return out


def certificate_checks(analysis: FormationAnalysis) -> list:
    """The certificate's ``checks``: :func:`verifiable_checks` of the analysis."""
    a = analysis
    return verifiable_checks(a.conditions, a.estimator, a.uav, a.theorem3, a.collision, a.bounds)


def _lambda_min_floor(analysis: FormationAnalysis) -> float:
    """``λmin(H)`` as the assumptions state it: a lower bound, the same float on every platform
    (:func:`~lmi_design.designs._common.lambda_min_floor`; the check's float64 value may differ in its
    last bits with the platform's LAPACK, and verify compares the assumptions exactly)."""
    values = next(c for c in analysis.conditions if c.name == "assumption2_graph").values
    return lambda_min_floor([values["lambda_min_H"], values["lambda_max_H"]])


def certificate_assumptions(analysis: FormationAnalysis) -> list:
    """The certificate's ``assumptions``: what the statement takes for granted, and what it does not claim."""
    spec = analysis.spec
    problem, uav, ugv = spec.problem, spec.problem.uav, spec.problem.ugv
    exponents = next(c for c in analysis.conditions if c.name == "exponents").values
    return [
        {"name": "estimator solved jointly",
         "statement": "the estimator (14)-(16) is implicit in the neighbours' rates: T_s holds for the update "
                      "H x_hat' = b x0' - C sig^(1-1/m)(e) - D sig^(1+1/m)(e) solved as one linear system with "
                      "H = L + B nonsingular (check li2025.assumption2_graph): λmin(H) >= lambda_min_H, the "
                      "float64 eigenvalue less 1e-9·λmax(H), rounded down to 6 significant digits; the pinned "
                      "followers use x0'",
         "value": {"lambda_min_H": _lambda_min_floor(analysis)}},
        {"name": "estimator bound from a cited lemma",
         "statement": "bounds.estimator_time_x, _y, _theta and estimator_time rest on li2025 Lemma 1, the fixed-time "
                      "stability result it cites (Parsegov et al. 2012: V' <= -a V^c - b V^(2-c) with c in (1, 2) "
                      "gives V = 0 by pi/(2 (c - 1) sqrt(a b)) from any start), which the toolbox does not "
                      "re-derive. It computes Lemma 1's a, b, c for V = e^2/2 of the exact error dynamics and the "
                      "bound pi m/(2 sqrt(C D)) (check estimator.settling_times); for this scalar dynamics the "
                      "bound is also the exact time from e(0) = infinity, m * integral of du/(C + D u^2) over "
                      "(0, infinity) (docs/reconstruction/li2025.md)",
         "value": {"m": uav.m, "C": list(uav.C), "D": list(uav.D)}},
        {"name": "uav tracking not proved", "statement": analysis.uav["reason"]},
        {"name": "ugv formation time not proved",
         "statement": "Theorem 3's time is computed (check theorem3.t_max_unproved) and stated as an estimate "
                      "(estimates.ugv_formation_time), not as a bound: " + "; ".join(UNPROVED_REASONS),
         "value": list(UNPROVED_REASONS)},
        {"name": "collision avoidance not proved",
         "statement": analysis.collision["reason"] + "; the simulation measures the smallest distance",
         "value": {"R_in": ugv.R_in}},
        {"name": "odd-integer exponents",
         "statement": "the text asks for mu1 = m1/n1 and mu2 = m2/n2 with odd integers m > n; Table 3's n1 = 14 is "
                      "even and m2 = 1.5 < n2 = 3.8: the ratios are used with sig (|e|^mu sign e), which needs no "
                      "odd integers",
         "value": {"mu1": exponents["mu1 as m1/n1"], "mu2": exponents["mu2 as m2/n2"]}},
        {"name": "our constants",
         "statement": "not printed in li2025, ours: the estimator's m, mu4, delta of h (41), mu_g, the saturation "
                      "level, the attack's q_i = 1, the UAVs' offsets (a hexagon of radius 4) and pitch profile, "
                      "Lemma 3's varpi; Table 3's K2 is read as g2 and k3 as tau",
         "value": {"m": uav.m, "mu4": uav.mu4, "delta": ugv.delta, "mu_g": ugv.mu_g, "saturation": ugv.saturation,
                   "varpi": spec.simulation.varpi}},
        {"name": "graph and leader",
         "statement": ("Figure 3 is not in the text: the graph is ours (a UAV ring, a UGV triangle, UAV 1 - UGV 7, "
                       "b_1 = b_7 = 1); " if spec.is_paper_problem or spec.is_straight_line else
                       "the graph of problem.graph; ")
                      + "the leader is a unicycle with constant speed v0 and turn rate w0 (ours; a circle, or a line "
                        "for w0 = 0 as in comparative experiment 2)",
         "value": {"speed": problem.leader.speed, "turn_rate": problem.leader.turn_rate}},
        {"name": "readings",
         "statement": "the garbled text read as in docs/reconstruction/li2025.md: the estimator's powers 1 -/+ 1/m "
                      "and its bound pi m/(2 sqrt(C D)), the UAV law's signs from V2, the UGV offsets' and Table "
                      "1's lost minus signs, h (41), the adaptive laws' signs"},
        {"name": "float64 closed forms",
         "statement": "no matrix conditions and no solver: the conditions, alpha, beta and the unproved times "
                      "are float64 evaluations; the stated estimator times are pi m/(2 sqrt(C D)) of the stored "
                      "doubles in exact rational arithmetic (pi rounded up), rounded up to 6 significant digits; "
                      "gains.ugv.h_a, h_b are (41) in 40-digit decimal arithmetic, rounded to the nearest double"},
    ]


def certificate_sections(analysis: FormationAnalysis) -> Sections:
    """Everything the certificate holds for ``analysis``: the design writes it, ``rebuild`` recomputes it."""
    a = analysis
    return Sections(problem=a.spec.to_dict(), gains=gains_from_problem(a.spec.problem), bounds=a.bounds,
                    estimates=a.estimates, assumptions=certificate_assumptions(a), checks=certificate_checks(a))


# ---------------------------------------------------------------------------
# The CLI's outcome
# ---------------------------------------------------------------------------

def _values(c: Condition) -> str:
    return ", ".join(f"{k} = {_shown(v)}" for k, v in c.values.items() if not isinstance(v, dict))


@dataclass(frozen=True, eq=False)
class Outcome:
    """What the CLI reports: the analysis and the certificate (``None`` when not certified)."""

    analysis: FormationAnalysis
    certificate: Certificate | None

    def payload(self, path: Path | None = None) -> dict:
        """The ``--json`` object: status, bounds, estimates, every condition and every record, also on failure."""
        a = self.analysis
        return {
            "design": "formation-uav-ugv", "status": a.status, "message": a.message(),
            "certificate": str(path) if path is not None else None,
            "digest": self.certificate.digest if self.certificate is not None else None,
            "verified": self.certificate is not None, "paper_problem": a.spec.is_paper_problem,
            "straight_line": a.spec.is_straight_line,
            "simulation": {**a.spec.simulation.to_dict(), "steps": a.spec.simulation.steps},
            "bounds": dict(a.bounds), "proved": {k: a.certified for k in a.bounds}, "estimates": dict(a.estimates),
            "estimator": dict(a.estimator), "theorem3_unproved": dict(a.theorem3), "uav": dict(a.uav),
            "collision": dict(a.collision), "conditions": [{"name": c.name, **c.record()} for c in a.conditions],
        }

    def text(self, path: Path | None = None) -> str:
        """Human-readable report: conditions, the proved bounds, the estimates and why they are not bounds."""
        a, spec = self.analysis, self.analysis.spec
        head = f"certified: {path}" if a.certified else "NOT certified (no certificate written)"
        source = ("li2025 §5.1 (our graph for the missing Figure 3, our circular leader)" if spec.is_paper_problem
                  else "li2025 comparative experiment 2 (leader on a straight line)" if spec.is_straight_line
                  else "li2025, own problem")
        sim = spec.simulation
        lines = [head, f"  {source}; 6 UAVs, 3 UGVs; horizon t_end = {sim.t_end:g} s, dt = {sim.dt:g} s "
                       f"({sim.steps} steps)",
                 "  conditions:", f"    {'condition':<20}{'verdict':<8}values"]
        for c in a.conditions:
            lines.append(f"    {c.name:<20}{c.verdict:<8}{_values(c)}")
        proved = "proved: " if a.certified else ""
        e, t, b = a.estimator, a.theorem3, a.bounds
        lines.append("  bounds:" if a.certified else "  bounds (NOT certified: nothing below is proved):")
        for name, c in e["coordinates"].items():
            lines.append(f"    estimator_time_{name:<6}{b[f'estimator_time_{name}']:>10.6g} s  {proved}π m/(2√(C D)) "
                         f"= {c['T']:.6g} s (C = {c['C']:g}, D = {c['D']:g}, m = {e['m']:g})")
        lines += [f"    estimator_time      {b['estimator_time']:>10.6g} s  {proved}T_s = max (the text's 'T_s < max' "
                  "reads ≤)",
                  "  estimates (NOT guarantees):",
                  f"    uav_tracking_time   {'—':>10}    no number: Theorem 2 is asymptotic (LaSalle)",
                  f"    ugv_formation_time  {a.estimates['ugv_formation_time']['value']:>10.6g} s  Theorem 3's time "
                  f"(α = {t['alpha']:.6g}, β = {t['beta']:.6g}, ϖ = {t['varpi']:g}; the printed formula "
                  f"{t['t_printed_formula']:.6g} s), not proved:"]
        lines += [f"      {reason}" for reason in t["reasons"]]
        lines.append(f"    min_distance        {a.estimates['min_distance_guarantee']['value']:>10.6g} m  li2025's "
                     "R_in: the RPF keeps the UGVs apart only if g_i stays finite (unproved); the simulation "
                     "measures it")
        if not a.certified:
            lines.append(f"  {a.message()}")
        if self.certificate is not None:
            lines.append(f"  digest: {self.certificate.digest}")
        return "\n".join(lines)
