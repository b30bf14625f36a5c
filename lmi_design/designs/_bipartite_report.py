"""What the ``bipartite-switching`` design reports: the certificate's sections and the CLI's outcome.

The JSON records of a Theorem 1 condition and of the comparison inequality, the certificate's
``assumptions``, ``checks`` and guarantee sentence, all of it as :func:`certificate_sections` (what the
design writes and :func:`lmi_design.designs._bipartite_verify.rebuild` recomputes), the CLI's
:class:`Outcome` (``--json`` payload and text report) and the table of ours against the numbers
kang2025 §4 prints (:func:`paper_comparison`).
Nothing here computes a constant or a bound (:mod:`lmi_design.designs._bipartite_conditions`) or decides
whether a certificate is issued (:mod:`lmi_design.designs.bipartite_switching`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, Mapping, Sequence

from lmi_design.certificate import Certificate
from lmi_design.conditions import MatrixCondition
from lmi_design.designs._bipartite_conditions import BOUND_KEYS, STATED
from lmi_design.designs._closed_form import Sections
from lmi_design.verify import condition_check
from stability.kang2025_theorem import ComparisonInequality, ConditionCheck, Theorem1Result
from stability.settling import kang2025_coefficients, switched_fixed_time_curve

if TYPE_CHECKING:
    from lmi_design.designs._bipartite_spec import BipartiteSwitchingSpec
    from lmi_design.designs.bipartite_switching import Analysis

__all__ = [
    "PAPER_VALUES",
    "Outcome",
    "format_value",
    "condition_record",
    "comparison_record",
    "certificate_assumptions",
    "certificate_checks",
    "certificate_sections",
    "paper_comparison",
]

#: What kang2025 §4 prints for its own (unpublished) topologies of Figure 2.
PAPER_VALUES: Mapping[str, float] = {"Xi0": 6.16, "Xi1": 0.48, "Xi2": 1.824, "Xi3": 5.8, "Tc_min": 3.76}


# ---------------------------------------------------------------------------
# Records: a condition, the comparison inequality, the certificate's text
# ---------------------------------------------------------------------------

def format_value(value: float) -> str:
    """A condition's value as the reports print it (floats to six significant digits)."""
    return f"{value:.6g}" if isinstance(value, float) else str(value)


def _json_number(value: Any) -> Any:
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def condition_record(check: ConditionCheck) -> dict:
    """JSON form of a Theorem 1 condition (non-finite values as ``null``)."""
    return {"name": check.name, "expression": check.expression, "verdict": check.verdict,
            "values": {k: _json_number(float(v)) for k, v in check.values.items()}, "source": check.source,
            "stated": check.stated, "required": check.required}


def comparison_record(c: ComparisonInequality | None) -> dict | None:
    """JSON form of the comparison inequality (62): ``d1 … d4``, ``ι``, ``j``, ``μ`` (``None`` if undefined)."""
    if c is None:
        return None
    return {"d1": c.d1, "d2": c.d2, "d3": c.d3, "d4": c.d4, "iota": c.iota, "j": c.j, "mu": c.mu}


def certificate_assumptions(spec: BipartiteSwitchingSpec, theorem: Theorem1Result) -> list:
    """The certificate's ``assumptions`` for ``spec`` (``theorem``: its Theorem 1 check): what the proof
    takes for granted (module docstring of :mod:`lmi_design.designs.bipartite_switching`, "What is not
    proved").  Every value is read from ``spec`` or is a verdict, so verify compares them exactly; the
    float64 size of the hull-weight jump is in the check ``theorem1.eta_continuity``."""
    p = spec.parameters
    eta = theorem.condition("eta_continuity")
    c1, c2 = spec.topologies.factions
    sign = ({"name": "leader inputs bounded by the sign gain",
             "statement": "‖u_0i(t)‖ ≤ ū0 ≤ ϰ for every leader and all t (kang2025 Assumption 3, (52)): the sign "
                          "term dominates the leaders' accelerations",
             "value": {"sign_gain": p.sign_gain, "leader_input_bound": p.leader_input_bound,
                       "checked": p.sign_gain is not None and p.leader_input_bound is not None}})
    return [
        {"name": "dwell time",
         "statement": "every topology stays active at least T_c (> bounds.Tc_min) and the initial time is a "
                      "switching instant; Tf_max counts from it (kang2025 (30), Lemma 6)",
         "value": p.dwell_time},
        {"name": "bounded unknown dynamics",
         "statement": "‖θ_i‖_F ≤ theta_max (Assumption 5) and the RBF approximation error ‖ϵ_i‖ ≤ epsilon_max "
                      "(Assumption 6) along the motion; the paper gives no values, these are the user's",
         "value": {"theta_max": p.theta_max, "epsilon_max": p.epsilon_max}},
        sign,
        {"name": "graph",
         "statement": "in every topology: follower links undirected (a_ij = a_ji), the signed graph "
                      "structurally balanced, every follower reached by a leader, every leader in the camp of C(1) "
                      "(checked)"},
        {"name": "factions fixed",
         "statement": "one bipartition in every topology (Assumption 1; checked); a follower changing faction "
                      "(kang2025 §4.4) is not covered",
         "value": {"C1": list(c1), "C2": list(c2)}},
        {"name": "eta continuity at switches",
         "statement": "the jump bound V(t_s) ≤ Ξ0·V(t_s⁻) (63) assumes the error η does not jump, i.e. equal "
                      "hull weights W̄σ in every topology (or (W̄i − W̄j)p0 = (W̄i − W̄j)v0 = 0 at every switching "
                      "instant, e.g. all leaders at rest at the origin). "
                      + ("It holds for these topologies." if eta.holds else
                         "It FAILS for these topologies: η jumps by ((W̄i − W̄j)p0, (W̄i − W̄j)v0) at a switch "
                         "and Lemma 6 does not cover the additive part, so Tf_max and the residual set are proved "
                         "for every V obeying (62)-(63), not for this closed loop"),
         "value": {"holds": eta.holds}},
        {"name": "controller as analysed",
         "statement": "protocol (18)-(22) with the adaptive law (19) as read in docs/reconstruction/kang2025.md, "
                      "φ/‖φ‖² without the regularisation of Remark 7 (with it φᵀΔ < Λ near φ = 0 and (62) is "
                      "not proved there); the comparison inequality is re-derived in docs/derivations/"
                      "bipartite_switching.md (S6) with (39)'s ½ dropped and (64)'s prefactor corrected to Ξ0"},
        {"name": "exact coefficients",
         "statement": "Laplacian weights and parameters are the decimals they print as (1.8 = 9/5); Ξ0…Ξ3 and "
                      "Xi_lambda_min are proved by exact rational conditions"},
    ]


def _guarantee(analysis: Analysis) -> str:
    b = analysis.bounds
    text = (f"For every V = V1 + V2 obeying kang2025 (62)-(63) with the stated constants and a dwell time "
            f"T_c = {analysis.spec.parameters.dwell_time:g} s > Tc_min = {b['Tc_min']:.6g} s: V(t) ≤ V_residual = "
            f"{b['V_residual']:.6g} for all t ≥ Tf_max = {b['Tf_max']:.6g} s, and V ≤ "
            f"{b['V_residual_before_switch']:.6g} just before every later switch")
    if b["eta_residual"] is not None:
        text += f"; hence ‖η(t)‖ ≤ eta_residual = {b['eta_residual']:.6g}"
    if analysis.caveats:
        text += (". Conditional: eta_continuity fails for these topologies, so (63) — and with it this bound — is "
                 "not proved for the closed loop (assumption 'eta continuity at switches')")
    return text + "."


def certificate_checks(analysis: Analysis, conditions: Sequence[MatrixCondition]) -> list:
    """The certificate's ``checks``: each exact condition (``conditions``, the ones that prove the stated
    constants) as :func:`~lmi_design.verify.condition_check`, every Theorem 1 verdict, the comparison
    inequality, the float64 constants and the guarantee sentence."""
    checks = [condition_check(c.name, c.meaning) for c in conditions]
    checks += [{"name": f"theorem1.{c.name}", "verdict": "PASS" if c.holds else "FAIL", "value": condition_record(c),
               "meaning": f"kang2025 Theorem 1 condition ({'stated by the paper' if c.stated else 'not stated'}, "
                          f"{'required' if c.required else 'decides the form of d_k only'})"}
              for c in analysis.conditions]
    t = analysis.theorem.constants
    checks.append({"name": "comparison", "verdict": "INFO", "value": comparison_record(analysis.comparison),
                   "meaning": "d1..d4, μ = Ξ0, ι = a, j = b of (62) from the stated constants (derivation (S6))"})
    checks.append({"name": "constants (float64)", "verdict": "INFO",
                   "value": {**analysis.exact_constants, "Xi0_pair": list(t.xi0_pair) if t.xi0_pair else None,
                             "Xi1_topology": t.xi1_topology, "Xi2_topology": t.xi2_topology,
                             "Xi3_topology": t.xi3_topology},
                   "meaning": "stability.kang2025_xi in float64; bounds state them rounded to the safe side"})
    checks.append({"name": "guarantee", "verdict": "INFO", "value": _guarantee(analysis),
                   "meaning": "what the verified conditions and the recomputed bounds prove"})
    return checks


def certificate_sections(analysis: Analysis, conditions: Sequence[MatrixCondition]) -> Sections:
    """Everything a certificate of ``analysis`` holds (a certified one: the constants are defined):
    the design writes it, ``rebuild`` recomputes it.  ``conditions`` are the exact conditions of the
    stated constants.  ``bounds`` holds only defined numbers; there are no gains and no estimates
    (every stated number is proved)."""
    a = analysis
    return Sections(problem=a.spec.to_dict(), gains={},
                    bounds={k: v for k, v in a.bounds.items() if v is not None}, estimates={},
                    assumptions=certificate_assumptions(a.spec, a.theorem), checks=certificate_checks(a, conditions))


# ---------------------------------------------------------------------------
# Ours against the paper, and the CLI's outcome
# ---------------------------------------------------------------------------

def paper_comparison(bounds: Mapping[str, Any], *, dwell_time: float = 6.0, chi: float = 0.5,
                     n_followers: int = 8, kappa_a: float = 1.0, kappa_b: float = 2.0, a: float = 0.5,
                     b: float = 1.5) -> list[tuple[str, Any, float]]:
    """Rows ``(key, ours, paper)`` for ``Xi0 … Xi3``, ``Tc_min`` and ``Tf_max``.

    The paper prints no ``T_f`` number; its row is (31) / Lemma 6 evaluated with the paper's
    printed constants (:func:`stability.settling.kang2025_coefficients`) at the same ``T_c``, ``χ``.

    Examples
    --------
    >>> rows = paper_comparison({"Xi0": 10.1673, "Xi1": 0.393883, "Xi2": 0.141, "Xi3": 11.2250,
    ...                          "Tc_min": 5.888, "Tf_max": 999.2})
    >>> [(k, p) for k, _, p in rows][-2:]
    [('Tc_min', 3.76), ('Tf_max', 9.787)]
    """
    k = kang2025_coefficients(Xi0=PAPER_VALUES["Xi0"], Xi1=PAPER_VALUES["Xi1"], Xi2=PAPER_VALUES["Xi2"],
                              kappa_a=kappa_a, kappa_b=kappa_b, N=n_followers, a=a, b=b)
    paper_tf = float(switched_fixed_time_curve(dwell_time, chi=chi, **k)) if dwell_time > math.log(k["mu"]) / k["d1"] \
        else math.inf
    rows = [(key, bounds.get(key), PAPER_VALUES[key]) for key in ("Xi0", "Xi1", "Xi2", "Xi3", "Tc_min")]
    rows.append(("Tf_max", bounds.get("Tf_max"), round(paper_tf, 3)))
    return rows


def _paper_rows(spec: BipartiteSwitchingSpec, bounds: Mapping[str, Any]) -> list[tuple[str, Any, float]]:
    p = spec.parameters
    return paper_comparison(bounds, dwell_time=p.dwell_time, chi=p.chi, n_followers=spec.topologies.n_followers,
                            kappa_a=p.kappa_a, kappa_b=p.kappa_b, a=p.a, b=p.b)


@dataclass(frozen=True, eq=False)
class Outcome:
    """What the CLI reports: the certificate (``None`` when not certified), the analysis, the plot."""

    analysis: Analysis
    certificate: Certificate | None
    plot: dict | None = None

    def payload(self, path: Path | None = None) -> dict:
        """The ``--json`` object: ``bounds`` and every condition's value and verdict, also on failure."""
        a = self.analysis
        bounds = dict(self.certificate.bounds) if self.certificate is not None else dict(a.bounds)
        out = {
            "design": "bipartite-switching", "status": a.status, "message": a.message(),
            "certificate": str(path) if path is not None else None,
            "digest": self.certificate.digest if self.certificate is not None else None,
            "verified": self.certificate is not None,
            "bounds": {k: _json_number(v) for k, v in bounds.items()},
            "conditions": [condition_record(c) for c in a.conditions],
            "comparison": comparison_record(a.comparison),
            "topologies": list(a.spec.topologies.names),
            "paper": ({k: {"ours": _json_number(o), "paper": _json_number(p)}
                       for k, o, p in _paper_rows(a.spec, bounds)} if a.spec.is_kang2025_example else None),
        }
        if self.plot is not None:
            out["plot"] = self.plot
        return out

    def text(self, path: Path | None = None) -> str:
        """Human-readable report (ours next to the paper's numbers for the kang2025 example)."""
        a, spec = self.analysis, self.analysis.spec
        bounds = dict(self.certificate.bounds) if self.certificate is not None else dict(a.bounds)
        top = spec.topologies
        c1, c2 = top.factions
        head = {"certified": f"certified: {path}", "certified-conditional": f"certified (conditional): {path}",
                "not-certified": "NOT certified (no certificate written)"}[a.status]
        lines = [head,
                 f"  topologies {', '.join(top.names)}: {top.n_followers} followers (C(1) = {list(c1)}, "
                 f"C(2) = {list(c2)}), {top.n_leaders} leaders; T_c = {spec.parameters.dwell_time:g} s, "
                 f"χ = {spec.parameters.chi:g}"]
        paper = {k: p for k, _, p in _paper_rows(spec, bounds)} if spec.is_kang2025_example else {}
        exact = a.exact_constants or {}
        lines.append(f"  {'bound':<26}{'stated':>14}{'float64':>16}{'paper':>10}")
        for key in BOUND_KEYS:
            side = {True: " ≥", False: " ≤"}.get(STATED.get(key), " [s]" if key in ("Tc_min", "Tf_max") else "")
            value = bounds.get(key)
            shown = "—" if value is None else f"{value:.6g}"
            lines.append(f"  {key + side:<26}{shown:>14}{(f'{exact[key]:.8g}' if key in exact else ''):>16}"
                         f"{(f'{paper[key]:g}' if key in paper else ''):>10}")
        if paper:
            lines.append("  (paper: kang2025 §4 with its own, unpublished topologies; its Tf_max is (31) with its "
                         "printed constants at this T_c, χ)")
        lines.append("  Theorem 1 conditions (constant-dependent ones at the stated constants):")
        for c in a.conditions:
            values = ", ".join(f"{k} = {format_value(float(v))}" for k, v in c.values.items())
            tag = "" if c.required else " (not required)"
            lines.append(f"    {c.name:<19}{('holds' if c.holds else 'FAILS'):<7}{c.expression}{tag}: {values}")
        if a.status != "certified":
            lines.append(f"  {a.message()}")
        if self.plot is not None:
            lines.append(f"  dwell-time figure: {self.plot['path'] or 'not drawn (' + self.plot['reason'] + ')'}")
        if self.certificate is not None:
            lines.append(f"  digest: {self.certificate.digest}")
        return "\n".join(lines)
