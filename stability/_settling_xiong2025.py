r"""xiong2025 Theorems 1-3: settling of the observers and of the tracking error.

The xiong2025 calculators of :mod:`stability.settling`, kept in their own
module because they are one paper's cascade (observer, disturbance observer,
tracking) built on the generic lemmas; import the names from
:mod:`stability.settling`, which re-exports them.

* :func:`xiong2025_observer_time` — per channel
  ``V̇ ≤ -εV^{1-1/(2μ)} - εV^{1+1/(2μ)}`` (xiong2025 Theorem 1);
* :func:`xiong2025_disturbance_observer_time` — two phases
  ``V̇_2 ≤ -r2V_2^{1+σ}``, then ``V̇_1 ≤ -r1V_1^{1-r}`` (xiong2025 Theorem 2);
* :func:`xiong2025_tracking_time` — ``Ẇ ≤ -ηW^{(1+μ1)/2} - ζW^{(1+μ2)/2} + Θ``
  after the disturbance observer (xiong2025 Theorem 3);

plus :func:`xiong2025_observer_rate` (DFTO gains → ε).  Theorems 1 and 3
are li2025 Lemma 1 and the ``"sublinear"`` split of
:func:`~stability.settling.practical_fixed_time_bound`; they call those
calculators.

The correction that changes what is claimed (readings in
docs/reconstruction/settling_lemmas.md, derivations in
docs/derivations/settling.md §3):

* xiong2025 Theorem 1 prints ``ε < 0`` and ``μ ∈ (0, 1]``; it needs ``ε > 0``
  and ``μ ≥ 1`` (its own example has μ = 2).

:mod:`stability.settling` imports this module to re-export it, so the
calculators import the result type and the generic lemmas from it when they
are called, not at import time.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from stability._checks import exponents, finite_number
from stability.errors import SpecError

if TYPE_CHECKING:
    from stability.settling import SettlingTime

__all__ = [
    "xiong2025_observer_rate",
    "xiong2025_observer_time",
    "xiong2025_disturbance_observer_time",
    "xiong2025_tracking_time",
]


def _observer_mu(mu: object) -> float:
    m = finite_number(mu, "mu")
    # The DFTO has sig^{1-1/μ}: a negative power of the error for μ < 1.
    if not m >= 1.0:
        raise SpecError("mu", f"expected an exponent parameter >= 1, got {m!r}")
    return m


def xiong2025_observer_rate(alpha: float, beta: float, lambda_min: float, n_followers: int, mu: float) -> float:
    r"""Largest ε the DFTO gains of xiong2025 Theorem 1 (4) guarantee.

    Theorem 1 sets ``α_k = ε/(2λ)^{1-1/(2μ)}`` and
    ``β_k = ε N^{1/(2μ)}/(2λ)^{1+1/(2μ)}``, ``λ = λ_min(L + B)``.  With
    ``V = x̃ᵀ(L+B)x̃/2`` per channel, ``ξ = (L+B)x̃`` and ``ξᵀξ ≥ 2λV`` this
    gives ``V̇ ≤ -ε V^{1-1/(2μ)} - ε V^{1+1/(2μ)}``; larger gains only help, so
    ``ε = min(α(2λ)^{1-1/(2μ)}, β N^{-1/(2μ)} (2λ)^{1+1/(2μ)})``.

    ``ε`` is increasing in ``λ``: for ``μ ≥ 1`` both exponents, ``1 - 1/(2μ) ∈ [1/2, 1)`` and
    ``1 + 1/(2μ) ∈ (1, 3/2]``, are positive, as are ``α`` and ``β N^{-1/(2μ)}``.  So
    ``lambda_min`` may be any lower bound of ``λ_min(L + B)`` (``ξᵀξ ≥ 2λV`` holds for every
    ``λ ≤ λ_min``): the ε it gives is a lower bound of the one at the exact ``λ_min`` — the safe
    side, which the ``consensus-asde`` design uses with its stated, rounded-down ``λ_min``.

    Parameters
    ----------
    alpha, beta : float
        DFTO gains ``α_k``, ``β_k`` (``> 0``; the smallest over ``k``).
    lambda_min : float
        ``λ_min(L + B) > 0``.
    n_followers : int
        ``N ≥ 1``.
    mu : float
        Exponent parameter ``μ ≥ 1``.

    Returns
    -------
    float
        ε for :func:`xiong2025_observer_time`.

    Examples
    --------
    xiong2025 Remark 8 (α = 2.7, β = 7.8, μ = 2, λ_min = 0.1338, N = 5):
    both gains give ε ≈ 1, which is how the reading was confirmed.

    >>> round(xiong2025_observer_rate(2.7, 7.8, 0.1338, 5, 2.0), 4)
    1.0039
    """
    al = finite_number(alpha, "alpha", low=0.0)
    be = finite_number(beta, "beta", low=0.0)
    lam = finite_number(lambda_min, "lambda_min", low=0.0)
    if isinstance(n_followers, bool) or not isinstance(n_followers, int | np.integer) or n_followers < 1:
        raise SpecError("n_followers", f"expected an integer >= 1, got {n_followers!r}")
    m = _observer_mu(mu)
    k = 1.0 / (2.0 * m)
    return min(al * (2.0 * lam) ** (1.0 - k), be * float(n_followers) ** (-k) * (2.0 * lam) ** (1.0 + k))


def xiong2025_observer_time(n: int, mu: float, epsilon: float) -> SettlingTime:
    r"""DFTO settling bound of xiong2025 Theorem 1: ``T_o = n μ π / ε``.

    Assumes, for each of the ``n`` state channels ``k`` once channels
    ``1..k-1`` have converged (the cascade of [38]),
    ``V̇_k ≤ -ε V_k^{1-1/(2μ)} - ε V_k^{1+1/(2μ)}`` — li2025 Lemma 1's form with
    ``a = b = ε``, ``c = 1 + 1/(2μ)``, whose exact time is ``π μ / ε``; the
    channels add up.  xiong2025 prints ``ε < 0`` and ``μ ∈ (0, 1]``; read
    ``ε > 0`` (the gains are positive) and ``μ ≥ 1`` (the observer has
    ``sig^{1-1/μ}``; the paper's own example uses μ = 2).

    Parameters
    ----------
    n : int
        Number of state channels (``≥ 1``).
    mu : float
        Exponent parameter ``μ ≥ 1``.
    epsilon : float
        ``ε > 0`` (e.g. from :func:`xiong2025_observer_rate`).

    Returns
    -------
    SettlingTime
        ``bound = n π μ / ε``, ``residual = 0``.

    Examples
    --------
    >>> r = xiong2025_observer_time(3, 2.0, 1.0)
    >>> print(f"{r.bound:.4f} {r.conservatism:.1f}")
    18.8496 1.0
    """
    if isinstance(n, bool) or not isinstance(n, int | np.integer) or n < 1:
        raise SpecError("n", f"expected an integer >= 1, got {n!r}")
    m = _observer_mu(mu)
    eps = finite_number(epsilon, "epsilon", low=0.0)
    from stability.settling import SettlingTime, symmetric_fixed_time_bound  # no cycle: see module docstring

    channel = symmetric_fixed_time_bound(eps, eps, 1.0 + 1.0 / (2.0 * m))
    return SettlingTime(
        bound=n * channel.bound,
        residual=0.0,
        comparison_time=n * channel.comparison_time,
        time_from_v0=None,
        inequality=f"each of {n} channels in cascade: {channel.inequality}",
        source="xiong2025 Theorem 1 (T_o = n mu pi / eps; eps > 0, mu >= 1 read for the printed eps < 0, mu in (0,1])",
    )


def xiong2025_disturbance_observer_time(
    lambda_max_p1: float,
    lambda_min_p2: float,
    r1: float,
    r2: float,
    rho: float,
    varrho: float,
    *,
    upsilon: float | None = None,
) -> SettlingTime:
    r"""FTDO settling bound of xiong2025 Theorem 2.

    .. math:: T_{ob} \le \frac{\lambda_{\max}^r(P_1)}{r_1 r} + \frac{1}{r_2\,\sigma\,\Upsilon^\sigma},
              \qquad r = 1-\rho,\ \sigma = \varrho - 1,\ 0 < \Upsilon \le \lambda_{\min}(P_2).

    Assumed (the proof is omitted in xiong2025 and refers to [44]): a far
    phase ``V̇_2 ≤ -r2 V_2^{1+σ}`` with ``V_2 = ζᵀP_2ζ`` until ``V_2 ≤ Υ``
    (then ``|ζ| ≤ 1``, so ``V_1 = ζᵀP_1ζ ≤ λ_max(P_1)``), followed by a near
    phase ``V̇_1 ≤ -r1 V_1^{1-r}``.  The two terms are the exact times of the
    two comparison systems (``∞ → Υ`` and ``λ_max(P_1) → 0``), so the bound
    is tight for them.  ``r_i = λ_min(Q_i)/λ_max(P_i)``.

    Parameters
    ----------
    lambda_max_p1, lambda_min_p2, r1, r2 : float
        Positive constants of the two Lyapunov functions.
    rho, varrho : float
        FTDO exponents, ``0 < ρ < 1 < ϱ``.
    upsilon : float, optional
        ``Υ ∈ (0, λ_min(P_2)]``; default ``λ_min(P_2)`` (the smallest bound).

    Returns
    -------
    SettlingTime
        ``residual = 0``; ``comparison_time == bound``.

    Raises
    ------
    SpecError
        A constant is not ``> 0``, ``ρ ∉ (0, 1)``, ``ϱ ≤ 1`` or ``Υ > λ_min(P_2)``.

    Examples
    --------
    >>> r = xiong2025_disturbance_observer_time(2.0, 0.5, 0.25, 0.5, 0.8, 1.2)
    >>> print(f"{r.bound:.4f}")
    34.4610
    """
    lp1 = finite_number(lambda_max_p1, "lambda_max_p1", low=0.0)
    lp2 = finite_number(lambda_min_p2, "lambda_min_p2", low=0.0)
    r1f, r2f = finite_number(r1, "r1", low=0.0), finite_number(r2, "r2", low=0.0)
    rhof, vrf = exponents(rho, varrho, ("rho", "varrho"))
    ups = lp2 if upsilon is None else finite_number(upsilon, "upsilon", low=0.0)
    if ups > lp2:
        raise SpecError("upsilon", f"expected a value in (0, lambda_min_p2 = {lp2!r}], got {ups!r}")
    r, sigma = 1.0 - rhof, vrf - 1.0
    bound = lp1**r / (r1f * r) + 1.0 / (r2f * sigma * ups**sigma)
    from stability.settling import SettlingTime  # no cycle: see module docstring

    return SettlingTime(
        bound=bound,
        residual=0.0,
        comparison_time=bound,
        time_from_v0=None,
        inequality=(
            f"dV2/dt <= -{r2f:g} V2^{1 + sigma:g} until V2 <= {ups:g}, "
            f"then dV1/dt <= -{r1f:g} V1^{1 - r:g} from V1 <= {lp1:g}"
        ),
        source="xiong2025 Theorem 2 (two-phase bound; proof in its ref. [44])",
    )


def xiong2025_tracking_time(
    eta: float,
    zeta: float,
    mu1: float,
    mu2: float,
    disturbance_bound: float,
    observer_time: float,
    *,
    theta: float | None = None,
) -> SettlingTime:
    r"""ASDE tracking settling bound of xiong2025 Theorem 3, eq. (31)/(41).

    Assumes, after the FTDO has converged (``t ≥ T_ob``),

    .. math:: \dot W \le -\eta W^{(1+\mu_1)/2} - \zeta W^{(1+\mu_2)/2} + \Theta,
              \qquad 0 < \mu_1 < 1 < \mu_2,

    with xiong2025's ``η = 2^{(1+μ1)/2} min{K_j2, κ_j1/τ_j}``,
    ``ζ = 2^{(1+μ2)/2} (2n-1)^{(1-μ2)/2} min{K_j3, κ_j3/τ_j}`` and
    ``Θ ≤ ½Σδ_j² + ½ΣB_j²``.  Split ``θ = 2^{(1+μ1)/2} - 1`` (xiong2025's
    choice, default) of the η-term only (:func:`practical_fixed_time_bound`,
    ``split="sublinear"``):

    .. math:: T_{ic} = T_{ob} + \frac{2}{\zeta(\mu_2 - 1)} + \frac{2}{\eta\,\theta\,(1-\mu_1)},
              \qquad W \le \Big(\frac{\Theta}{(1-\theta)\eta}\Big)^{2/(1+\mu_1)}.

    ``comparison_time`` is ``T_ob`` plus the exact time of the comparison
    system from ``W = ∞``.

    Parameters
    ----------
    eta, zeta : float
        ``η, ζ > 0`` of (30).
    mu1, mu2 : float
        Exponents ``0 < μ1 < 1 < μ2``.
    disturbance_bound : float
        ``Θ ≥ 0`` after the FTDO has converged.
    observer_time : float
        ``T_ob ≥ 0`` (:func:`xiong2025_disturbance_observer_time`, max over ``j``).
    theta : float, optional
        Split of the η term, default ``2^{(1+μ1)/2} - 1``.

    Returns
    -------
    SettlingTime
        ``bound = T_ic``, ``residual`` the radius of (39).

    Examples
    --------
    xiong2025 Remark 8 gains (η = 2^{0.75}·0.8, ζ = 2^{1.05}·5^{-0.05}·0.1):

    >>> eta = 2 ** 0.75 * 0.8
    >>> zeta = 2 ** 1.05 * 5 ** -0.05 * 0.1
    >>> r = xiong2025_tracking_time(eta, zeta, 0.5, 1.1, 1.0, observer_time=0.0)
    >>> print(f"{r.bound:.2f} {r.residual:.4f}")
    109.05 3.0991
    """
    eta_f, zeta_f = finite_number(eta, "eta", low=0.0), finite_number(zeta, "zeta", low=0.0)
    m1 = finite_number(mu1, "mu1", low=0.0, high=1.0)
    m2 = finite_number(mu2, "mu2", low=1.0)
    theta_bound = finite_number(disturbance_bound, "disturbance_bound", low=0.0, low_open=False)
    t_ob = finite_number(observer_time, "observer_time", low=0.0, low_open=False)
    p, q = (1.0 + m1) / 2.0, (1.0 + m2) / 2.0
    th = 2.0**p - 1.0 if theta is None else theta
    from stability.settling import SettlingTime, practical_fixed_time_bound  # no cycle: see module docstring

    part = practical_fixed_time_bound(eta_f, zeta_f, p, q, theta_bound, theta=th, split="sublinear")
    return SettlingTime(
        bound=t_ob + part.bound,
        residual=part.residual,
        comparison_time=t_ob + part.comparison_time,
        time_from_v0=None,
        inequality=f"for t >= T_ob = {t_ob:g}: {part.inequality}",
        source="xiong2025 Theorem 3 eq. (31) (theta = 2^((1+mu1)/2) - 1 by default, residual (39))",
    )
