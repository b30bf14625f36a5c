"""The numbers a ``consensus-asde`` certificate states, and :func:`rebuild`, which re-derives every key.

One computation for the design and the verifier: :func:`stated_numbers` evaluates the closed forms
of xiong2025 Theorems 1–3 (:mod:`stability.xiong2025_conditions`, :mod:`stability.settling`) in
float64.

**bounds** — what is proved (given the assumptions, one of which names the cited result ``T_o``
rests on), each stated to :data:`DIGITS` significant digits on the safe side after a relative pad
of 1e-9 (far above the float64 error of these few operations; for ``lambda_min`` the pad is
relative to ``λmax(L + B)``, the scale of ``eigvalsh``'s error,
:func:`~lmi_design.designs._common.lambda_min_floor`) — rates rounded down, times up:
``lambda_min ≤ λmin(L + B)`` (:func:`~lmi_design.designs._consensus_spec.stated_lambda_min`, which
the design rule also divides by);
``epsilon ≤ ε = min_k min(α_k(2λ)^(1−1/(2μ)), β_k N^(−1/(2μ))(2λ)^(1+1/(2μ)))`` (Theorem 1);
``T_o ≥ nμπ/ε``.

**estimates** — numbers that are *not* bounds (:data:`ESTIMATE_REASONS`), their float64 values:
Theorem 3's ``T_ic_minus_T_ob = 2/(ζ(μ2−1)) + 2/(η·θ(1−μ1))``, ``θ = 2^((1+μ1)/2) − 1`` (31) — the
time to reach a residual set that grows with ``B_j = sup|ẋ_jd|``, which may be infinite — and its
rates ``eta``, ``zeta`` (30); Theorem 2's ``T_ob`` with ``Q = I``, which changes under
``Q_i → cQ_i`` (docs/reconstruction/xiong2025.md, "Bounds"), and ``T_ic``, ``T`` that contain it.

There are no matrix conditions (the ``ConditionSet`` is empty) and no decision variables.
:func:`rebuild` runs the design's analysis of ``problem``
(:func:`lmi_design.designs.consensus_asde.analyse`) and recomputes every section the design writes
(:func:`~lmi_design.designs._consensus_report.certificate_sections`).  Comparison rules
(:mod:`lmi_design.designs._closed_form`): ``problem``, ``assumptions``, ``gains`` and ``bounds``
exactly, as JSON, types included (a bound one ulp off is refuted).  Nothing compared exactly
depends on the platform's last bits: the gains are the design rule applied to ``problem`` with the
*stated* ``lambda_min`` (six digits, rounded down after the pad), i.e. IEEE arithmetic of stated
numbers, and each bound is a float64 value rounded far coarser than any platform's error (a
platform states another float only when the value lies within a few ulps of a multiple of the
sixth digit, a chance of about 1e-9 per bound; verify then refutes, the safe side); ``estimates``
and the ``checks`` records (every condition at the
designed gains, the given parameters' failures, the changed gains, Theorem 2's formula, the
guarantee) whole, floats to 1e-9 relative (float recomputations of the same formulas, Lyapunov
solves and eigenvalues among them), strings and verdicts exactly.
"""

from __future__ import annotations

from typing import Mapping

import numpy as np

from lmi_design.certificate import Certificate
from lmi_design.conditions import ConditionSet
from lmi_design.designs._closed_form import sections_claims
from lmi_design.designs._common import round_directed
from lmi_design.designs._consensus_spec import ConsensusAsdeSpec, stated_lambda_min
from lmi_design.registry import Claim, Rebuilt
from stability.network import Network
from stability.settling import xiong2025_observer_rate, xiong2025_observer_time, xiong2025_tracking_time
from stability.xiong2025_conditions import xiong2025_bounds
from stability.xiong2025_example import Xiong2025Parameters, leader_gain_matrix

__all__ = ["BOUND_KEYS", "STATED", "ESTIMATE_KEYS", "ESTIMATE_REASONS", "DIGITS", "stated_numbers", "rebuild"]

#: Significant digits of the stated bounds.
DIGITS = 6
_PAD = 1e-9  # relative, epsilon and T_o: a few float64 operations and pow, errors ~1e-15
#: The stated bounds and the direction in which each is rounded (the safe side).
STATED: Mapping[str, str] = {"T_o": "up", "epsilon": "down", "lambda_min": "down"}
BOUND_KEYS = tuple(STATED)
_B_J = ("B_j = sup|ẋ_jd| (Θ grows with it) is assumed finite, not shown: with μ1 < 1 the command filters' "
        "sig^μ1 terms have unbounded slope at ξ = 0 (assumption 'bounded command derivatives')")
_T_OB = ("Theorem 2's T_ob is not a bound as printed: Q_i → cQ_i leaves every hypothesis of the theorem unchanged "
         "and moves the formula to any value down to 0 (docs/reconstruction/xiong2025.md, 'Bounds')")
#: Why each estimate is not a bound (the certificate's ``estimates.<key>.reason``).
ESTIMATE_REASONS: Mapping[str, str] = {
    "T_ic_minus_T_ob": "Theorem 3 (31): 2/(ζ(μ2−1)) + 2/(ηθ(1−μ1)), θ = 2^((1+μ1)/2) − 1, the time the ASDE "
                       "tracking error W takes, once the FTDO has converged, to reach the residual set Ω of (39); "
                       "Ω grows with Θ and " + _B_J + ", so Ω may be the whole space: not a bound",
    "eta": "Theorem 3's rate η = 2^((1+μ1)/2) min{K_j2, κ_j1/τ_j} of (38), a number of the gains that enters only "
           "the T_ic_minus_T_ob estimate (not a bound on the closed loop)",
    "zeta": "Theorem 3's rate ζ = 2^((1+μ2)/2)(2n−1)^((1−μ2)/2) min{K_j3, κ_j3/τ_j} of (38), a number of the gains "
            "that enters only the T_ic_minus_T_ob estimate (not a bound on the closed loop)",
    "T_ob": "Theorem 2's printed T_ob = λmax^r(P1)/(r1 r) + 1/(r2 σ Υ^σ) with Q1 = Q2 = I, Υ = λmin(P2) (check "
            "theorem2.T_ob_formula); " + _T_OB,
    "T_ic": "T_ob + T_ic_minus_T_ob (Theorem 3 (31), the largest over the followers) with the printed T_ob (Q = I): "
            "contains T_ob and T_ic_minus_T_ob, neither a bound",
    "T": "T_o + max T_ic (end of xiong2025 §3.3): contains T_ob, not a bound",
}
ESTIMATE_KEYS = tuple(ESTIMATE_REASONS)


def _directed(value: float, up: bool) -> float:
    """``value`` padded by 1e-9 (relative) and rounded to :data:`DIGITS` significant digits, up or down
    (:func:`~lmi_design.designs._common.round_directed`).

    Examples
    --------
    >>> _directed(18.77518978, True), _directed(1.00396087, False)
    (18.7752, 1.00396)
    """
    return round_directed(value, up, digits=DIGITS, pad=_PAD)


def _stated(key: str, network: Network, p: Xiong2025Parameters) -> float:
    """Bound ``key`` as stated (module docstring): ``lambda_min`` by
    :func:`~lmi_design.designs._consensus_spec.stated_lambda_min`, the others from their float64 value."""
    if key == "lambda_min":
        return stated_lambda_min(network)
    lam = float(np.linalg.eigvalsh(leader_gain_matrix(network))[0])
    eps = min(xiong2025_observer_rate(a, b, lam, network.n_followers, p.mu) for a, b in zip(p.alpha, p.beta))
    return _directed(eps if key == "epsilon" else xiong2025_observer_time(p.n, p.mu, eps).bound, STATED[key] == "up")


def stated_numbers(network: Network, params: Xiong2025Parameters) -> tuple[dict, dict, dict]:
    """``(bounds, estimates, formula)``: the certificate's ``bounds`` and ``estimates``, and Theorem 2's
    formula with ``Q = I`` (module docstring).

    ``estimates`` maps each of :data:`ESTIMATE_KEYS` to ``{"value": float64 value, "reason": ...}``;
    ``formula`` holds ``T_ob``, ``T_ic = T_ob + T_ic_minus_T_ob`` and ``T = T_o + max T_ic`` as
    :func:`~stability.xiong2025_conditions.xiong2025_bounds` evaluates them (``Q1 = Q2 = I``,
    ``Υ = λmin(P2)``), marked ``"proved": False``.

    Raises
    ------
    SpecError
        As :func:`~stability.xiong2025_conditions.xiong2025_bounds`: ``A1``/``A2`` not Hurwitz (naming
        ``k``), ``μ < 1``, ``μ1 ∉ (0, 1)``, ``μ2 ≤ 1``, ``η`` or ``ζ`` not positive.

    Examples
    --------
    >>> from stability.xiong2025_example import XIONG2025_NETWORK, XIONG2025_PARAMETERS
    >>> bounds, estimates, formula = stated_numbers(XIONG2025_NETWORK, XIONG2025_PARAMETERS)
    >>> bounds
    {'T_o': 18.7752, 'epsilon': 1.00396, 'lambda_min': 0.133801}
    >>> round(estimates["T_ic_minus_T_ob"]["value"], 3), round(estimates["T_ob"]["value"], 1), formula["proved"]
    (109.049, 9928.5, False)
    """
    b = xiong2025_bounds(network, params)
    bounds = {key: _stated(key, network, params) for key in STATED}
    p = params
    tail = xiong2025_tracking_time(p.eta, p.zeta, p.mu1, p.mu2, 0.0, 0.0).bound
    values = {"T_ic_minus_T_ob": tail, "eta": p.eta, "zeta": p.zeta, "T_ob": b.T_ob, "T_ic": max(b.T_ic), "T": b.T}
    estimates = {key: {"value": float(values[key]), "reason": reason} for key, reason in ESTIMATE_REASONS.items()}
    formula = {"T_ob": b.T_ob, "T_ic": max(b.T_ic), "T": b.T, "Q1": "I", "Q2": "I", "upsilon": b.upsilon,
               "proved": False}
    return bounds, estimates, formula


# ---------------------------------------------------------------------------
# Verification
# ---------------------------------------------------------------------------

def rebuild(certificate: Certificate) -> Rebuilt:
    """Recompute every section of ``certificate`` from its problem (module docstring).

    The ``ConditionSet`` is empty: nothing here is a matrix inequality.

    Examples
    --------
    >>> from lmi_design.designs.consensus_asde import design
    >>> claims = rebuild(design(ConsensusAsdeSpec.from_dict({}))).claims
    >>> all(c.holds for c in claims), {"problem", "gains.c_n", "bounds.T_o", "estimates.T_ob", "checks.guarantee",
    ...                                "certified"} <= {c.name for c in claims}
    (True, True)
    """
    from lmi_design.designs.consensus_asde import analyse  # the design imports this module
    from lmi_design.designs._consensus_report import certificate_sections

    analysis = analyse(ConsensusAsdeSpec.from_dict(certificate.problem))
    if not analysis.certified:
        return Rebuilt(ConditionSet((), ()), {}, (
            Claim("certified", "a certificate", analysis.status, False,
                  f"a certificate is issued only when every required condition holds: {analysis.message()}"),))
    claims = sections_claims(
        certificate, certificate_sections(analysis), [c for c in analysis.conditions if c.required],
        hypotheses="every required condition of xiong2025 Theorems 1-3",
        gains="the design rule (problem.observer_gains, margin) applied to problem, Theorem 1's minimum taken with "
              "the stated bounds.lambda_min (rounded down, so the gains up: IEEE arithmetic of stated numbers)",
        bounds="the float64 closed form of Theorem 1 at the gains, padded by 1e-9 and rounded to 6 significant "
               "digits on the safe side (module docstring)")
    return Rebuilt(ConditionSet((), ()), {}, tuple(claims))
