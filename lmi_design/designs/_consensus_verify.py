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

``ε`` and ``T_o`` are evaluated at ``λ = `` the stated ``lambda_min``, not at the float64
``eigvalsh`` value (:func:`stated_bounds`).  Why: ``eigvalsh``'s error is about ``n·eps·λmax``, so
relative to ``λmin`` it is ``n·eps·λmax/λmin`` — above the 1e-9 pad of ``ε`` once
``n·λmax/λmin`` exceeds about 4.5e6 (a follower pinned with weight 3e-8 on a chain), and then the
float ``λ``, and so ``ε``, may exceed the exact value by more than the pad: a stated ``epsilon``
above the true ``ε``, a ``T_o`` below the true ``nμπ/ε``.  The stated ``lambda_min`` is a lower
bound of ``λmin(L + B)`` on every platform, and ``ε`` is increasing in ``λ``: with ``μ ≥ 1`` (the
theorem's reading, enforced) both exponents ``1 − 1/(2μ) ∈ [1/2, 1)`` and ``1 + 1/(2μ) ∈ (1, 3/2]``
are positive and the coefficients ``α_k``, ``β_k N^(−1/(2μ))`` are positive, so each term, and the
minimum over them, increases with ``λ``.  Hence ``ε(lambda_min) ≤ ε(λmin(L + B))`` — the safe side,
exactly, for every graph — and ``T_o = nμπ/ε`` at it is above the true one; the pad (relative to
``ε`` and ``T_o``, for the float64 evaluation of these few operations at a given ``λ``) and the
directed rounding come on top.  It also makes ``ε`` and ``T_o`` functions of stated numbers only:
no last bit of the platform's eigensolver reaches them.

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

from lmi_design.certificate import Certificate
from lmi_design.conditions import ConditionSet
from lmi_design.designs._closed_form import sections_claims
from lmi_design.designs._common import round_directed
from lmi_design.designs._consensus_spec import ConsensusAsdeSpec, stated_lambda_min
from lmi_design.registry import Claim, Rebuilt
from stability.network import Network
from stability.settling import xiong2025_observer_rate, xiong2025_observer_time, xiong2025_tracking_time
from stability.xiong2025_conditions import xiong2025_bounds
from stability.xiong2025_example import Xiong2025Parameters

__all__ = ["BOUND_KEYS", "STATED", "ESTIMATE_KEYS", "ESTIMATE_REASONS", "DIGITS", "stated_bounds", "stated_numbers",
           "rebuild"]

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
    >>> _directed(18.775319139848506, True), _directed(1.0039539557829775, False)
    (18.7754, 1.00395)
    """
    return round_directed(value, up, digits=DIGITS, pad=_PAD)


def stated_bounds(network: Network, params: Xiong2025Parameters) -> dict:
    """The certificate's ``bounds`` (module docstring): ``lambda_min`` by
    :func:`~lmi_design.designs._consensus_spec.stated_lambda_min`; ``epsilon`` and ``T_o`` from Theorem
    1's closed form evaluated at that stated ``lambda_min`` (never at the float64 ``eigvalsh`` value),
    then padded and rounded, ``epsilon`` down and ``T_o`` up.

    ``ε`` is increasing in ``λ`` for ``μ ≥ 1`` (both exponents ``1 ∓ 1/(2μ)`` are positive, the
    coefficients ``α_k``, ``β_k N^(−1/(2μ))`` too), so at a lower bound of ``λmin(L + B)`` it is a
    lower bound of the theorem's ``ε``, and ``T_o = nμπ/ε`` an upper bound of its ``T_o``, however
    badly conditioned ``L + B`` is.

    Examples
    --------
    >>> from stability.xiong2025_example import XIONG2025_NETWORK, XIONG2025_PARAMETERS
    >>> stated_bounds(XIONG2025_NETWORK, XIONG2025_PARAMETERS)
    {'T_o': 18.7754, 'epsilon': 1.00395, 'lambda_min': 0.133801}
    """
    p = params
    lam = stated_lambda_min(network)
    eps = min(xiong2025_observer_rate(a, b, lam, network.n_followers, p.mu) for a, b in zip(p.alpha, p.beta))
    values = {"T_o": xiong2025_observer_time(p.n, p.mu, eps).bound, "epsilon": eps}
    return {key: lam if key == "lambda_min" else _directed(values[key], STATED[key] == "up") for key in STATED}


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
    {'T_o': 18.7754, 'epsilon': 1.00395, 'lambda_min': 0.133801}
    >>> round(estimates["T_ic_minus_T_ob"]["value"], 3), round(estimates["T_ob"]["value"], 1), formula["proved"]
    (109.049, 9928.5, False)
    """
    b = xiong2025_bounds(network, params)
    bounds = stated_bounds(network, params)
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
        bounds="the float64 closed form of Theorem 1 at the gains and the stated bounds.lambda_min (ε increases "
               "with λ, so a lower λ is the safe side), padded by 1e-9 and rounded to 6 significant digits on the "
               "safe side (module docstring)")
    return Rebuilt(ConditionSet((), ()), {}, tuple(claims))
