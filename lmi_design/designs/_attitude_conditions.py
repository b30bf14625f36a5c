r"""The conditions and numbers of an ``attitude-selftriggered`` certificate (wu2025), closed form.

One computation for the design and the verifier, from the spec alone:

* :func:`attitude_conditions`: the hypotheses of wu2025's theorem, each with its values and verdict
  (Assumption 1: every follower reached and ``σmin(L + B) > 0``; structural balance; Assumption 2:
  the leader inside its angle bounds on a grid of ``[0, t_end]``; the exponents; ``T* ≤ T``;
  ``ı`` below (11); the self-triggering gains of (36), (39); the saturation level);
* :func:`lemma1_record`: ``Q1``, ``Q2`` of (48) and Lemma 1's ``t_max`` — **not a proved bound**
  for this controller (:data:`UNPROVED_REASONS`);
* :func:`stated_bounds`: the certificate's ``bounds``, the one number that is proved:
  ``trigger_interval_max``.  The rule (36) sets each execution interval to
  ``(g tanh(ϵ) + ḡ)/max{Ϝ, |ϵ̇|} < (g + ḡ)/Ϝ`` (``|tanh| < 1``), a fact of the rule that no
  Lyapunov step enters.  It is the exact rational value of the stored float64 gains rounded up to
  6 significant digits (:func:`~lmi_design.designs._common.round_up`: the same float on every
  platform, so verify compares it exactly);
* :func:`stated_estimates`: the certificate's ``estimates``, numbers that are *not* guarantees,
  each with its reason: Lemma 1's ``t_max`` (its proof fails for this controller), the interval's
  lower bound ``trigger_interval_min`` (``(ḡ − g)/max{Ϝ, sup|ϵ̇*|}`` needs ``sup|ϵ̇*|``, not known
  before a run: no number) and ``constraints_from`` (the theorem's ``T*``, resting on the same
  steps as ``t_max``);
* :func:`analyse`: all of it for one spec (:class:`AttitudeAnalysis`), what the design writes and
  what ``rebuild`` recomputes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import numpy as np

from lmi_design.designs._attitude_spec import AttitudeSelftriggeredSpec
from lmi_design.designs._closed_form import Condition, Verdicts
from lmi_design.designs._common import round_up
from stability.deferred_constraints import iota_limit
from stability.errors import SpecError
from stability.wu2025_example import wu2025_sigma_min
from stability.wu2025_parameters import odd_fraction, wu2025_settling_bound
from stability.wu2025_problem import AttitudeProblem

__all__ = ["Condition", "LEADER_GRID_STEP", "UNPROVED_REASONS", "AttitudeAnalysis", "analyse",
           "attitude_conditions", "leader_margin", "lemma1_record", "trigger_record", "stated_bounds",
           "stated_estimates"]

#: Largest step of the grid on which Assumption 2 is checked [s].
LEADER_GRID_STEP = 1e-3
_CHUNK = 1_000_000  # grid points evaluated at once (memory stays bounded for long horizons)
_TIE = 1e-9  # relative: margins this close to the smallest count as attaining it (leader_margin's t, axis)
_AXES = ("phi", "theta", "psi")
#: Why Lemma 1's ``t_max`` is not a proved bound for wu2025's controller (docs/certificate.md).
UNPROVED_REASONS = (
    "(a) wu2025's Step 1 drops the term k_i·˘_iα from the derivative of β_iα1 (β_iα2 = S_iα2 − ℵ_iα1 − ˘_iα, "
    "so Ṡ_iα1 contains k_i(β_iα2 + ℵ_iα1 + ˘_iα)); (25) therefore omits k_i β_iα1 ˘_iα, which no term dominates",
    "(b) the self-triggered rule (36) gives |ϵ*(t) − ϵ(t)| ≤ g + ḡ (37) only if |ϵ̇*| does not grow inside an "
    "execution interval, which nothing guarantees; (38)-(41) rest on it",
    "(c) Q1 and Q2 need Λ, the adaptation gain of (22) and (33), which §4 does not print "
    "(ours: Λ = adaptation_gain · I)",
    "(d) the residual set's P contains unknown constants (the approximation-error bounds and the ideal fuzzy "
    "weights), so t_max bounds the time to reach a set of unknown size",
)


def _odd_ratio(x: float) -> str | None:
    """``"p/r"`` (:func:`stability.wu2025_parameters.odd_fraction`) or ``None``."""
    ratio = odd_fraction(x)
    return None if ratio is None else f"{ratio.numerator}/{ratio.denominator}"


def leader_margin(problem: AttitudeProblem, t_end: float) -> dict:
    """Assumption 2's margin ``min_t min_α min(u_α − y_0α, y_0α − ℓ_α)`` on a grid of ``[0, t_end]``.

    The grid has ``ceil(t_end/1e-3)`` equal steps (step ≤ :data:`LEADER_GRID_STEP`); ``t`` and ``axis``
    are the first grid time, then the first axis, whose margin is within 1e-9 (relative) of the smallest
    (so a tie is not broken by the platform's last bits of ``sin``); ``guaranteed`` is
    ``min_α min(min u_α − max y_0α, min y_0α − max ℓ_α)`` from the sinusoid sums' guaranteed
    extremes, a lower bound of the margin at every ``t ≥ 0`` (it may be ``≤ 0`` while the leader
    is inside).

    Examples
    --------
    >>> from stability.wu2025_problem import WU2025_PROBLEM
    >>> m = leader_margin(WU2025_PROBLEM, 20.0)
    >>> round(m["margin"], 6), m["axis"], m["guaranteed"] > 0, m["grid_step"]
    (1.000562, 'phi', True, 0.001)
    """
    steps = max(1, math.ceil(t_end / LEADER_GRID_STEP - 1e-9))
    axes = list(zip(problem.leader, problem.bounds.angle_lower, problem.bounds.angle_upper))

    def margins(start: int) -> tuple[np.ndarray, list[np.ndarray]]:
        grid = np.arange(start, min(start + _CHUNK, steps + 1)) * (t_end / steps)
        return grid, [np.minimum(up(grid) - y0(grid), y0(grid) - low(grid)) for y0, low, up in axes]

    chunks = range(0, steps + 1, _CHUNK)
    lowest = {start: min(float(m.min()) for m in margins(start)[1]) for start in chunks}
    worst = min(lowest.values())
    # where: the first grid time within 1e-9 (relative) of the smallest margin, then the first axis — not
    # the argmin, which a tie (periodic bounds repeat a minimum on the grid) would leave to sin's last bits
    near = worst + _TIE * abs(worst)
    at, axis = 0.0, 0
    for start in (c for c in chunks if lowest[c] <= near):
        grid, ms = margins(start)
        first = [int(np.argmax(m <= near)) if m.min() <= near else len(grid) for m in ms]
        index = min(first)
        if index < len(grid):
            at, axis = float(grid[index]), first.index(index)
            break
    guaranteed = min(min(up.minimum() - y0.maximum(), y0.minimum() - low.maximum())
                     for y0, low, up in zip(problem.leader, problem.bounds.angle_lower, problem.bounds.angle_upper))
    return {"margin": worst, "t": at, "axis": _AXES[axis], "grid_step": t_end / steps, "t_end": t_end,
            "guaranteed": float(guaranteed)}


def _iota_ratio(problem: AttitudeProblem) -> float:
    """``max ı/limit`` over every follower and state, the limit (11) recomputed from the bounds at 0."""
    start = np.stack([np.array(problem.initial_angles), np.array(problem.initial_rates)], axis=1)
    limit = iota_limit(-problem.bounds.lower_at_zero()[None], problem.bounds.upper_at_zero()[None], start)
    return float(np.max(problem.iota() / limit))


def attitude_conditions(problem: AttitudeProblem, t_end: float) -> tuple[Condition, ...]:
    """Every hypothesis of wu2025's theorem for ``problem`` (the leader checked on ``[0, t_end]``).

    Examples
    --------
    >>> from stability.wu2025_problem import WU2025_PROBLEM
    >>> conditions = attitude_conditions(WU2025_PROBLEM, 20.0)
    >>> [c.name for c in conditions if c.holds] == [c.name for c in conditions], len(conditions)
    (True, 9)
    >>> round(conditions[0].values["sigma_min"], 6), conditions[1].values["tau"]
    (0.564041, [1.0, -1.0, 1.0, -1.0])
    """
    g, network = problem.gains, problem.network
    sigma = wu2025_sigma_min(network)
    reached = len(network.reachable_followers())
    n = problem.n_followers
    leader = leader_margin(problem, t_end)
    low, high = _odd_ratio(g.exponent_low), _odd_ratio(g.exponent_high)
    iota = problem.iota()
    ratio = _iota_ratio(problem)
    return (
        Condition("assumption1_graph", "every follower reached from the leader and σmin(L + B) > 0",
                  {"sigma_min": sigma, "followers_reached": reached, "followers": n},
                  reached == n and sigma > 0.0, "wu2025 Assumption 1"),
        Condition("structural_balance", "the signed graph is structurally balanced, factions τ (leader +1)",
                  {"tau": problem.factions.tolist()}, True, "wu2025 §2.1"),
        Condition("assumption2_leader", "min_t min_α min(u_α(t) − y_0α(t), y_0α(t) − ℓ_α(t)) > 0 on [0, t_end]",
                  leader, leader["margin"] > 0.0, "wu2025 Assumption 2"),
        Condition("exponents", "0 < c < 1 < c̄; 2c − 1 and 2c̄ − 1 ratios of odd integers",
                  {"c": g.c, "c_bar": g.c_bar, "2c-1": g.exponent_low, "2c_bar-1": g.exponent_high,
                   "2c-1 as p/r": low, "2c_bar-1 as p/r": high},
                  0.0 < g.c < 1.0 < g.c_bar and low is not None and high is not None, "wu2025 Lemma 1, (23), (40)"),
        Condition("deferral_time", "0 < T* ≤ T", {"T_star": g.T_star, "T": g.T}, 0.0 < g.T_star <= g.T,
                  "wu2025 (10)"),
        Condition("iota_limit", "ı < min{1, C̲(0)/|L(0)|, C̄(0)/|L(0)|} for every state: max ı/limit < 1",
                  {"max_ratio": ratio, "iota_min": float(iota.min()), "iota_fraction": g.iota_fraction},
                  ratio < 1.0 and float(iota.min()) > 0.0, "wu2025 (11)"),
        Condition("trigger_G", "G ≥ g + ḡ", {"G": g.G, "g + g_bar": g.g + g.g_bar}, g.G >= g.g + g.g_bar,
                  "wu2025 (39)"),
        Condition("trigger_interval", "0 < g < 1, ḡ > g, Ϝ > 0 (a positive interval in (36))",
                  {"g": g.g, "g_bar": g.g_bar, "Fv": g.Fv}, 0.0 < g.g < 1.0 and g.g_bar > g.g and g.Fv > 0.0,
                  "wu2025 (36)"),
        Condition("saturation", "ϵ̄ > 0", {"saturation": g.saturation}, g.saturation > 0.0, "wu2025 (3)-(4)"),
    )


def lemma1_record(problem: AttitudeProblem) -> dict:
    """Lemma 1's ``t_max = 1/(Q1 q (1 − c)) + 1/(Q2 q (c̄ − 1))`` with ``Q1``, ``Q2`` of (48) and every
    candidate term (:func:`~stability.wu2025_parameters.wu2025_settling_bound`): NOT a proved bound.

    Examples
    --------
    >>> from stability.wu2025_problem import WU2025_PROBLEM
    >>> r = lemma1_record(WU2025_PROBLEM)
    >>> round(r["t_max_lemma1_unproved"], 1), r["Q1"], r["proved"], len(r["reasons"])
    (27078.3, 0.02, False, 4)
    """
    g = problem.gains
    s = wu2025_settling_bound(g, problem.n_followers)
    return {"t_max_lemma1_unproved": s.t_max, "proved": False, "Q1": s.Q1, "Q2": s.Q2,
            "Q1_terms": dict(s.Q1_terms), "Q2_terms": dict(s.Q2_terms), "q": g.q, "c": g.c, "c_bar": g.c_bar,
            "V_terms": 15 * problem.n_followers, "adaptation_gain": g.adaptation_gain,
            "formula": "1/(Q1 q (1 - c)) + 1/(Q2 q (c_bar - 1))", "reasons": list(UNPROVED_REASONS)}


def _interval_max(problem: AttitudeProblem) -> Fraction:
    g = problem.gains
    return (Fraction(g.g) + Fraction(g.g_bar)) / Fraction(g.Fv)  # exact: the stored doubles, no rounding


def trigger_record(problem: AttitudeProblem) -> dict:
    """The execution interval of (36): its stated upper bound and its lower bound as a formula.

    Examples
    --------
    >>> from stability.wu2025_problem import WU2025_PROBLEM
    >>> r = trigger_record(WU2025_PROBLEM)
    >>> r["upper"], r["upper_stated"], r["lower_if_rate_at_most_Fv"]
    (0.06, 0.0600001, 0.04)
    """
    g = problem.gains
    return {"rule": "t_(m+1) - t_m = (g tanh(eps) + g_bar)/max{Fv, |d eps*/dt|}",
            "upper": float(_interval_max(problem)), "upper_stated": round_up(_interval_max(problem)),
            "upper_formula": "(g + g_bar)/Fv", "lower_formula": "(g_bar - g)/max{Fv, sup|d eps*/dt|}",
            "g_bar_minus_g": g.g_bar - g.g, "Fv": g.Fv, "lower_if_rate_at_most_Fv": (g.g_bar - g.g) / g.Fv,
            "sup_rate_known": False}


def stated_bounds(problem: AttitudeProblem) -> dict[str, Any]:
    """The certificate's ``bounds`` (module docstring): ``trigger_interval_max`` only.

    Examples
    --------
    >>> from stability.wu2025_problem import WU2025_PROBLEM
    >>> stated_bounds(WU2025_PROBLEM)
    {'trigger_interval_max': 0.0600001}
    """
    return {"trigger_interval_max": round_up(_interval_max(problem))}


def stated_estimates(problem: AttitudeProblem, lemma1: dict, trigger: dict) -> dict[str, dict]:
    """The certificate's ``estimates`` (module docstring): ``t_max``, ``trigger_interval_min``,
    ``constraints_from``, each ``{"value", "reason"}``; ``lemma1`` and ``trigger`` are
    :func:`lemma1_record` and :func:`trigger_record` of ``problem``.

    Examples
    --------
    >>> from stability.wu2025_problem import WU2025_PROBLEM
    >>> e = stated_estimates(WU2025_PROBLEM, lemma1_record(WU2025_PROBLEM), trigger_record(WU2025_PROBLEM))
    >>> round(e["t_max"]["value"], 1), e["trigger_interval_min"]["value"], e["constraints_from"]["value"]
    (27078.3, None, 3.0)
    """
    return {
        "t_max": {"value": lemma1["t_max_lemma1_unproved"],
                  "reason": "Lemma 1's t_max = " + lemma1["formula"] + " with Q1, Q2 of (48) (check "
                            "lemma1.t_max_unproved), not a proved bound for this controller: "
                            + "; ".join(UNPROVED_REASONS)},
        "trigger_interval_min": {
            "value": None,
            "reason": f"every execution interval of (36) is above {trigger['lower_formula']} = "
                      f"{trigger['g_bar_minus_g']:.6g}/max{{{trigger['Fv']:.6g}, sup|d eps*/dt|}} s, and sup|d eps*/dt| "
                      "is not known before a run: no number is stated (Zeno-freeness is not certified; check "
                      "self_trigger.interval)"},
        "constraints_from": {
            "value": problem.gains.T_star,
            "reason": "wu2025's theorem: every angle and rate inside its bounds from T* on. That follows from a "
                      "bounded V, i.e. from the same steps (25)-(48) as t_max (reasons (a)-(d)), so it is not "
                      "proved; the deferral itself (s = ħL starts inside, ħ = 1 from T*) is checked by "
                      "wu2025.iota_limit and wu2025.deferral_time"},
    }


@dataclass(frozen=True, eq=False)
class AttitudeAnalysis(Verdicts):
    """Everything the design computes from a spec, before and whether or not it writes a certificate.

    Attributes
    ----------
    spec : AttitudeSelftriggeredSpec
    conditions : tuple of Condition
        :func:`attitude_conditions` (every one required).
    lemma1 : dict
        Lemma 1's unproved ``t_max`` with ``Q1``, ``Q2``, their terms, ``q`` and the reasons.
    trigger : dict
        The execution interval of (36): stated upper bound, lower bound as a formula.
    bounds : dict
        The certificate's ``bounds`` (:func:`stated_bounds`).
    estimates : dict
        The certificate's ``estimates`` (:func:`stated_estimates`).

    Examples
    --------
    >>> a = analyse(AttitudeSelftriggeredSpec())
    >>> a.status, a.bounds["trigger_interval_max"], round(a.estimates["t_max"]["value"])
    ('certified', 0.0600001, 27078)
    """

    spec: AttitudeSelftriggeredSpec
    conditions: tuple[Condition, ...]
    lemma1: dict
    trigger: dict
    bounds: dict
    estimates: dict

    ALL_HOLD = "every condition of wu2025's theorem holds"


def analyse(spec: AttitudeSelftriggeredSpec) -> AttitudeAnalysis:
    """Evaluate every condition and the stated numbers (no certificate yet)."""
    if not isinstance(spec, AttitudeSelftriggeredSpec):
        raise SpecError("spec", f"expected AttitudeSelftriggeredSpec, got {type(spec).__name__}")
    problem = spec.problem
    lemma1, trigger = lemma1_record(problem), trigger_record(problem)
    return AttitudeAnalysis(spec, attitude_conditions(problem, spec.simulation.t_end), lemma1, trigger,
                            stated_bounds(problem), stated_estimates(problem, lemma1, trigger))
