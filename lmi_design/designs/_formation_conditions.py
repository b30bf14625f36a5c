r"""The conditions and numbers of a ``formation-uav-ugv`` certificate (li2025), closed form.

One computation for the design and the verifier, from the spec alone:

* :func:`formation_conditions`: the hypotheses li2025 states, each with its values and verdict
  (Assumption 2 / Lemma 2: ``λmin(H) > 0``; the UGV block: ``λmin(H_g) > 0``; Assumption 4: the
  offsets farther apart than ``R_in``; the RPF's radii and the start; the exponents; the gains;
  Assumptions 1 and 3: the leader's bounds);
* :func:`estimator_record`: the estimator's settling times ``T_ix, T_iy, T_iθ = π m/(2√(C D))``
  and ``T_s``, **proved** (:mod:`stability.li2025_bounds`);
* :func:`theorem3_record`: ``α``, ``β`` of (63) and Lemma 3's time — **not a proved bound**
  (:data:`UNPROVED_REASONS`), next to the printed formula's;
* :func:`uav_record`, :func:`collision_record`: why the UAVs' tracking time and the UGVs' smallest
  distance are not proved;
* :func:`stated_bounds`: the certificate's ``bounds``, the estimator's times only.  Each is
  ``π m/(2√(C D))`` rounded up to 6 significant digits from exact rationals (:func:`stated_time`),
  so each stated number is above the real bound and the same on every platform; ``T_s`` is the
  largest stated one.  They rest on li2025's
  Lemma 1, a fixed-time stability result it cites and the toolbox does not re-derive (said in
  ``assumptions``);
* :func:`stated_estimates`: the certificate's ``estimates``, numbers that are *not* guarantees,
  each with its reason: ``uav_tracking_time`` (no value: Theorem 2 is asymptotic),
  ``ugv_formation_time`` (Theorem 3's time, its proof fails) and ``min_distance_guarantee`` (the
  ``R_in`` li2025 claims, resting on the same unproved boundedness);
* :func:`analyse`: all of it for one spec (:class:`FormationAnalysis`), what the design writes and
  what ``rebuild`` recomputes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import numpy as np

from lmi_design.designs._closed_form import Condition, Verdicts
from lmi_design.designs._common import round_up
from lmi_design.designs._formation_spec import FormationUavUgvSpec
from stability.errors import SpecError
from stability.li2025_bounds import COORDINATES, estimator_lemma1_constants, estimator_settling, theorem3_numbers
from stability.li2025_problem import N_UAV, N_UGV, LiProblem

__all__ = ["Condition", "UNPROVED_REASONS", "UAV_REASON", "COLLISION_REASON", "FormationAnalysis",
           "analyse", "formation_conditions", "estimator_record", "theorem3_record", "uav_record", "collision_record",
           "stated_bounds", "stated_estimates", "stated_time"]

#: π rounded up at 60 significant digits (π = 3.14159…0974944592…): an exact rational above π.
_PI_UP = Fraction("3.14159265358979323846264338327950288419716939937510582097495")
#: Why Theorem 3's time is not a proved bound for li2025's UGVs (docs/certificate.md).
UNPROVED_REASONS = (
    "(a) ζ of (63) contains K1 μ_g τ_i ϕ̂_i², a state (the attack estimate), not a constant: (63) is not Lemma 3's "
    "inequality with a constant η, so neither the time nor the residual set follows",
    "(b) the printed T3 = 1/(αϖ(p2 − 1)) + 1/(βϖ(1 − q2)) applies Lemma 3 with the exponents p2, q2, but (58)-(62) "
    "give V^((p2+1)/2) and V^((q2+1)/2): Lemma 3 then gives 2/(αϖ(p2 − 1)) + 2/(βϖ(1 − q2)), so the printed bound "
    "is a factor 2 too small",
    "(c) the adaptive-error terms of (60)-(62) are handled with an assumed bound |ς̃_i| ≤ η_i on the adaptation "
    "error, which nothing proves before V3 is known to be bounded",
    "(d) the controller (49) is implicit in the neighbours' inputs: (57)'s cancellation needs every input solved "
    "jointly (H_g u = …, a network-wide solve), and the saturation error Δu = u − sat(u) sits in the 'unknown "
    "constant' ς̄ of (48), which is bounded only if u is",
    "(e) α and β multiply only the sliding variables' part ½Σ sᵀs of V3: (62) gives no V^((p2+1)/2), V^((q2+1)/2) "
    "term for the part K1 ϕ̂ᵀϕ̂/(2τ) and one for ς̃²/(2k1) whose coefficient depends on the proof's free o_i > 1/2",
)
#: Why no UAV tracking time is stated.
UAV_REASON = ("Theorem 2 is proved with LaSalle's invariance principle on V2 (53)-(54): V̇2 ≤ 0, zero only where "
              "x_e = y_e = θ_e = 0, which gives convergence as t → ∞, not a time; (30)-(32) also hold only once the "
              "estimates equal the leader's (t ≥ T_s) and with the pitch φ = 0")
#: Why no distance is guaranteed.
COLLISION_REASON = ("the RPF (35) enters the manifold (38) through g_i = g0 + Σ_j J_ij, infinite at "
                    "‖x_gi − x_gj‖ = R_in: the UGVs stay farther apart than R_in only if g_i stays finite along "
                    "solutions (s_i and the inputs bounded), which needs Theorem 3's bounded V3, not proved")


def stated_time(C: float, D: float, m: float) -> float:
    """``π m/(2√(C D))`` rounded up to 6 significant digits from exact rationals: ``√(π₊² m²/(4 C D))``.

    ``π₊`` is π rounded up at 60 digits and ``C``, ``D``, ``m`` the stored doubles, exactly; the
    root and the rounding are :func:`~lmi_design.designs._common.round_up`'s.  So the stated
    number is above the real bound and the same float on every platform (no float operation
    decides it), and verify compares it exactly.

    Examples
    --------
    >>> stated_time(2.0, 0.5, 2.0), stated_time(3.0, 0.5, 2.0)  # π, π/√1.5
    (3.1416, 2.5651)
    """
    return round_up(_PI_UP ** 2 * Fraction(m) ** 2 / (4 * Fraction(C) * Fraction(D)), root=True)


def _closest_pair(points: np.ndarray) -> tuple[float, list[int]]:
    """The smallest pairwise distance and its pair (1-based UGV numbers, as in li2025's Δ_i).

    The pair is the first (in the order 1-2, 1-3, …) within 1e-9 (relative) of the smallest distance,
    not the argmin: equal distances (an equilateral triangle) would be told apart by the last bits of
    the platform's ``norm``, and the checks record the pair exactly.

    Examples
    --------
    >>> _closest_pair(np.array([[0.0, 0.0], [1.0, 0.0], [0.5, 3 ** 0.5 / 2]]))  # the argmin would be [1, 3]
    (0.9999999999999999, [1, 2])
    """
    pairs = [(i, j) for i in range(len(points)) for j in range(i + 1, len(points))]
    if not pairs:
        return math.inf, [0, 0]
    distances = [float(np.linalg.norm(points[i] - points[j])) for i, j in pairs]
    best = min(distances)
    i, j = next(pair for pair, d in zip(pairs, distances) if d <= best + 1e-9 * best)
    return best, [i + 1, j + 1]


def _odd_ratio(m: float, n: float) -> dict:
    """Whether ``m/n`` is the text's "two odd integers with m > n > 0" (reported, not required)."""
    odd = lambda x: float(x).is_integer() and int(x) % 2 == 1  # noqa: E731
    return {"m": m, "n": n, "odd_integers": odd(m) and odd(n), "m_greater_than_n": m > n}


def _sup_abs(f: Any) -> float:
    return max(abs(f.minimum()), abs(f.maximum()))


def formation_conditions(problem: LiProblem) -> tuple[Condition, ...]:
    """Every hypothesis li2025 states for ``problem`` (module docstring).

    ``LiProblem`` already refuses most violations as bad input (naming the field); the conditions
    state the values the theorems use, each with its verdict.  Pinned agents are numbered 1–9
    (UAVs 1–6, UGVs 7–9); a ``pair`` names UGVs 1–3, as li2025's ``Δ_i`` do.

    Examples
    --------
    >>> from stability.li2025_problem import LI2025_PROBLEM
    >>> conditions = formation_conditions(LI2025_PROBLEM)
    >>> all(c.holds for c in conditions), len(conditions)
    (True, 8)
    >>> round(conditions[0].values["lambda_min_H"], 6), round(conditions[1].values["lambda_min_H_ugv"], 6)
    (0.130568, 0.267949)
    """
    uav, ugv, leader = problem.uav, problem.ugv, problem.leader
    b = np.array(problem.pinning)
    lam = np.linalg.eigvalsh(problem.H)
    lam_ugv = np.linalg.eigvalsh(problem.H_ugv)
    pinned = [k + 1 for k in np.flatnonzero(b > 0).tolist()]
    offsets, offset_pair = _closest_pair(np.array(problem.ugv_offsets))
    start, start_pair = _closest_pair(np.array(problem.ugv_positions))
    c_lemma1 = 1.0 + 1.0 / (2.0 * uav.m)
    gains = {**{f"uav.{k}": list(getattr(uav, k)) for k in ("C", "D")},
             **{f"uav.{k}": getattr(uav, k) for k in ("mu1", "mu2", "mu3", "mu4")},
             **{f"ugv.{k}": getattr(ugv, k) for k in ("K1", "g0", "g2", "alpha2", "beta2", "k1", "k2", "tau", "mu_g",
                                                      "rho", "delta", "saturation")}}
    flat = [x for v in gains.values() for x in (v if isinstance(v, list) else [v])]
    sigma = max(math.hypot(*(_sup_abs(f) for f in row)) for row in problem.ugv_disturbance)
    u_b = leader.acceleration_bound
    bounded = leader.turn_rate != 0.0 or leader.speed == 0.0
    return (
        Condition("assumption2_graph", "the follower graph undirected and connected, at least one follower pinned: "
                  "λmin(H) > 0, H = L + B",
                  {"lambda_min_H": float(lam[0]), "lambda_max_H": float(lam[-1]), "pinned_followers": pinned,
                   "followers": N_UAV + N_UGV},
                  bool(lam[0] > 0.0) and bool(pinned), "li2025 Assumption 2, Lemma 2"),
        Condition("ugv_graph", "the UGV block connected with a pinned UGV: λmin(H_g) > 0, H_g = L_g + B_g",
                  {"lambda_min_H_ugv": float(lam_ugv[0]), "pinned_ugvs": [k for k in pinned if k > N_UAV]},
                  bool(lam_ugv[0] > 0.0), "li2025 (37), (49)"),
        Condition("assumption4_offsets", "min_ij ‖Δ_i − Δ_j‖ > R_in",
                  {"min_offset_distance": offsets, "pair": offset_pair, "R_in": ugv.R_in},
                  offsets > ugv.R_in, "li2025 Assumption 4"),
        Condition("rpf_radii", "0 < R_in < R_out and min_ij ‖x_gi(0) − x_gj(0)‖ > R_in (the RPF (35) is finite)",
                  {"R_in": ugv.R_in, "R_out": ugv.R_out, "min_initial_distance": start, "pair": start_pair},
                  0.0 < ugv.R_in < ugv.R_out and start > ugv.R_in, "li2025 (35)"),
        Condition("exponents", "m ≥ 1 (Lemma 1's c = 1 + 1/(2m) in (1, 3/2]); μ1 = m1/n1 > 1; 0 < μ2 = m2/n2 < 1; "
                  "1 < r0 ≤ 2; p2 > 1; 0 < q2 < 1 (the text's 'odd integers with m > n' reported, not required)",
                  {"m": uav.m, "lemma1_c": c_lemma1, "mu1": ugv.mu1, "mu2": ugv.mu2, "r0": ugv.r0, "p2": ugv.p2,
                   "q2": ugv.q2, "mu1 as m1/n1": _odd_ratio(ugv.m1, ugv.n1),
                   "mu2 as m2/n2": _odd_ratio(ugv.m2, ugv.n2)},
                  uav.m >= 1.0 and ugv.mu1 > 1.0 and 0.0 < ugv.mu2 < 1.0 and 1.0 < ugv.r0 <= 2.0 and ugv.p2 > 1.0
                  and 0.0 < ugv.q2 < 1.0, "li2025 (14)-(16), (38), (41), (49); m: docs/reconstruction/li2025.md"),
        Condition("gains_positive", "every gain > 0", gains, all(x > 0.0 for x in flat),
                  "li2025 (14)-(16), (33)-(35), (38), (49)-(51)"),
        Condition("assumption1_bounds", "‖ϖ_i(t)‖ ≤ σ and ‖u_0(t)‖ ≤ u_b: the unicycle leader's input is ẍ_0, "
                  "‖ẍ_0‖ = v0|w0| (any u_b, σ > 0 above these serve)",
                  {"u_b": u_b, "sigma": sigma, "attack_amplitude": ugv.attack_amplitude},
                  math.isfinite(u_b) and math.isfinite(sigma), "li2025 Assumption 1"),
        Condition("assumption3_leader", "Ẋ_0, Ẍ_0 bounded: ‖ẋ_0‖ = v0, ‖ẍ_0‖ = v0|w0| (X_0 itself is bounded only "
                  "for a circle, radius v0/|w0|; the errors use it only through differences)",
                  {"speed": leader.speed, "acceleration": u_b, "turn_rate": leader.turn_rate,
                   "position_bounded": bounded,
                   "radius": leader.speed / abs(leader.turn_rate) if leader.turn_rate != 0.0 else None},
                  math.isfinite(u_b), "li2025 Assumption 3"),
    )


def estimator_record(problem: LiProblem) -> dict:
    """The estimator's settling times per coordinate and ``T_s`` (their maximum): **proved**.

    Examples
    --------
    >>> from stability.li2025_problem import LI2025_PROBLEM
    >>> r = estimator_record(LI2025_PROBLEM)
    >>> r["proved"], round(r["T_s"], 6), r["T_s_stated"], r["coordinates"]["x"]["T_stated"]
    (True, 3.141593, 3.1416, 2.5651)
    """
    uav = problem.uav
    settling = estimator_settling(uav)
    coordinates = {}
    for name, C, D in zip(COORDINATES, uav.C, uav.D):
        r = settling[name]
        a, b, c = estimator_lemma1_constants(C, D, uav.m)
        coordinates[name] = {"C": C, "D": D, "a": a, "b": b, "c": c, "T": r.bound, "T_stated": stated_time(C, D, uav.m),
                             "inequality": r.inequality}
    return {"proved": True, "m": uav.m, "coordinates": coordinates,
            "T_s": max(c["T"] for c in coordinates.values()),
            "T_s_stated": max(c["T_stated"] for c in coordinates.values()),
            "formula": "T = pi m/(2 sqrt(C D)) per coordinate; T_s = max{T_x, T_y, T_theta}",
            "dynamics": "H x_hat' = b x0' - C sig^(1-1/m)(e) - D sig^(1+1/m)(e) solved jointly makes "
                        "e' = -C sig^(1-1/m)(e) - D sig^(1+1/m)(e) hold exactly; V = e^2/2 gives Lemma 1 with "
                        "a = D 2^(1+1/(2m)), b = C 2^(1-1/(2m)), c = 1 + 1/(2m)",
            "correction": "the text's T_s < max{T_ix, T_iy, T_itheta} reads T_s <= max (the bound is the exact "
                          "time from e(0) = infinity)",
            "source": "li2025 (17)-(23), Lemma 1 (Parsegov et al. 2012); docs/reconstruction/li2025.md"}


def theorem3_record(problem: LiProblem, varpi: float) -> dict:
    """Theorem 3's ``α``, ``β`` and Lemma 3's time (ours and the printed formula's): NOT a proved bound.

    Examples
    --------
    >>> from stability.li2025_problem import LI2025_PROBLEM
    >>> r = theorem3_record(LI2025_PROBLEM, 0.5)
    >>> round(r["t_max_unproved"], 3), round(r["t_printed_formula"], 3), r["proved"], len(r["reasons"])
    (14.344, 7.172, False, 5)
    """
    ugv = problem.ugv
    n = theorem3_numbers(ugv, N_UGV, varpi)
    return {"t_max_unproved": n.t_max, "proved": False, "t_printed_formula": n.t_printed,
            "alpha": n.alpha, "beta": n.beta, "alpha2": ugv.alpha2, "beta2": ugv.beta2, "p2": ugv.p2, "q2": ugv.q2,
            "lemma3_p": n.p, "lemma3_q": n.q, "varpi": n.varpi, "n_ugv": n.n_ugv, "n_components": n.n_components,
            "alpha_formula": "alpha2 (2n)^((1 - p2)/2) 2^((p2 + 1)/2)", "beta_formula": "beta2 2^((q2 + 1)/2)",
            "formula": "2/(alpha varpi (p2 - 1)) + 2/(beta varpi (1 - q2))",
            "printed_formula": "1/(alpha varpi (p2 - 1)) + 1/(beta varpi (1 - q2))",
            "residual": None, "reasons": list(UNPROVED_REASONS)}


def uav_record(problem: LiProblem) -> dict:
    """Why ``uav_tracking_time`` is ``null``, and the input bounds (55)–(56) as formulas.

    Examples
    --------
    >>> from stability.li2025_problem import LI2025_PROBLEM
    >>> r = uav_record(LI2025_PROBLEM)
    >>> r["tracking_time"], r["proved"], r["reason"][:23]
    (None, False, 'Theorem 2 is proved wit')
    """
    uav = problem.uav
    return {"tracking_time": None, "proved": False, "reason": UAV_REASON,
            "input_bounds": "|v| <= |v_hat| + mu1, |w| <= |w_hat| + mu2 |v_hat| + mu3 while |theta_e| <= 1 "
                            "((55)-(56); |sig^mu4(theta_e)| <= pi^mu4 in general)",
            "mu1": uav.mu1, "mu2": uav.mu2, "mu3": uav.mu3, "mu4": uav.mu4}


def collision_record(problem: LiProblem) -> dict:
    """Why ``min_distance_guarantee`` is ``null``; ``R_in`` and the distances the simulation is compared with.

    Examples
    --------
    >>> from stability.li2025_problem import LI2025_PROBLEM
    >>> r = collision_record(LI2025_PROBLEM)
    >>> r["min_distance_guarantee"], r["R_in"], r["min_offset_distance"], r["min_initial_distance"]
    (None, 3.0, 8.0, 4.0)
    """
    ugv = problem.ugv
    return {"min_distance_guarantee": None, "proved": False, "R_in": ugv.R_in, "R_out": ugv.R_out,
            "min_offset_distance": _closest_pair(np.array(problem.ugv_offsets))[0],
            "min_initial_distance": _closest_pair(np.array(problem.ugv_positions))[0],
            "reason": COLLISION_REASON, "measured_by": "design-gains simulate (metrics: min_ugv_distance)"}


def stated_bounds(problem: LiProblem) -> dict[str, Any]:
    """The certificate's ``bounds`` (module docstring): the estimator's times and ``T_s``.

    Examples
    --------
    >>> from stability.li2025_problem import LI2025_PROBLEM
    >>> stated_bounds(LI2025_PROBLEM)
    {'estimator_time_x': 2.5651, 'estimator_time_y': 3.1416, 'estimator_time_theta': 1.93352, 'estimator_time': 3.1416}
    """
    record = estimator_record(problem)
    times = {f"estimator_time_{name}": c["T_stated"] for name, c in record["coordinates"].items()}
    return {**times, "estimator_time": record["T_s_stated"]}


def stated_estimates(problem: LiProblem, theorem3: dict) -> dict[str, dict]:
    """The certificate's ``estimates`` (module docstring), each ``{"value", "reason"}``; ``theorem3`` is
    :func:`theorem3_record` of ``problem``.

    Examples
    --------
    >>> from stability.li2025_problem import LI2025_PROBLEM
    >>> e = stated_estimates(LI2025_PROBLEM, theorem3_record(LI2025_PROBLEM, 0.5))
    >>> e["uav_tracking_time"]["value"], round(e["ugv_formation_time"]["value"], 3), e["min_distance_guarantee"]["value"]
    (None, 14.344, 3.0)
    """
    return {
        "uav_tracking_time": {"value": None, "reason": "no number: " + UAV_REASON},
        "ugv_formation_time": {
            "value": theorem3["t_max_unproved"],
            "reason": "Theorem 3's time, Lemma 3 with the exponents (p2+1)/2, (q2+1)/2: " + theorem3["formula"]
                      + f" with alpha, beta of (63) and our varpi = {theorem3['varpi']:.6g} (the printed formula "
                      f"{theorem3['printed_formula']} gives {theorem3['t_printed_formula']:.6g} s; check "
                      "theorem3.t_max_unproved), not a proved bound: " + "; ".join(UNPROVED_REASONS)},
        "min_distance_guarantee": {
            "value": problem.ugv.R_in,
            "reason": "li2025 claims ||x_gi - x_gj|| > R_in at all times, not proved: " + COLLISION_REASON
                      + "; the simulation measures the smallest distance (check collision.min_distance)"},
    }


@dataclass(frozen=True, eq=False)
class FormationAnalysis(Verdicts):
    """Everything the design computes from a spec, before and whether or not it writes a certificate.

    Attributes
    ----------
    spec : FormationUavUgvSpec
    conditions : tuple of Condition
        :func:`formation_conditions` (every one required).
    estimator : dict
        The estimator's settling times per coordinate and ``T_s`` (proved).
    uav : dict
        Why the UAVs' tracking time is not proved.
    theorem3 : dict
        Theorem 3's ``α``, ``β``, unproved time, the printed formula's and the reasons.
    collision : dict
        ``R_in`` and why no distance is proved.
    bounds : dict
        The certificate's ``bounds`` (:func:`stated_bounds`).
    estimates : dict
        The certificate's ``estimates`` (:func:`stated_estimates`).

    Examples
    --------
    >>> a = analyse(FormationUavUgvSpec())
    >>> a.status, a.bounds["estimator_time"], round(a.estimates["ugv_formation_time"]["value"], 3)
    ('certified', 3.1416, 14.344)
    """

    spec: FormationUavUgvSpec
    conditions: tuple[Condition, ...]
    estimator: dict
    uav: dict
    theorem3: dict
    collision: dict
    bounds: dict
    estimates: dict

    ALL_HOLD = "every condition li2025 states holds"


def analyse(spec: FormationUavUgvSpec) -> FormationAnalysis:
    """Evaluate every condition and the stated numbers (no certificate yet)."""
    if not isinstance(spec, FormationUavUgvSpec):
        raise SpecError("spec", f"expected FormationUavUgvSpec, got {type(spec).__name__}")
    problem = spec.problem
    theorem3 = theorem3_record(problem, spec.simulation.varpi)
    return FormationAnalysis(spec, formation_conditions(problem), estimator_record(problem), uav_record(problem),
                             theorem3, collision_record(problem), stated_bounds(problem),
                             stated_estimates(problem, theorem3))
