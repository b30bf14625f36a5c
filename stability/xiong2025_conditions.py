r"""The conditions and settling-time bounds of xiong2025 Theorems 1–3.

xiong2025 (G. Xiong et al., Electronics 2025, 14, 1503) builds fixed-time
consensus tracking from a distributed fixed-time observer (DFTO, Theorem 1), a
fixed-time disturbance observer (FTDO, Theorem 2) and the adaptive selective
disturbance elimination backstepping controller (ASDE, Theorem 3).  This
module states the paper's example and evaluates every condition of the three
theorems, without an SDP solver:

* the example and its parameters are :mod:`stability.xiong2025_example`;
* :func:`ftdo_matrices` — the companion matrices ``A1``, ``A2`` of Theorem 2;
* :func:`check_xiong2025_conditions` — every condition as a
  :class:`~stability.kang2025_theorem.ConditionCheck`;
* :func:`xiong2025_bounds` → :class:`Xiong2025Bounds` — ``T_o``, ``T_ob``,
  ``T_ic``, ``T = T_o + max T_ic`` through the calculators of
  :mod:`stability.settling`.

Readings of the garbled text (evidence in docs/reconstruction/xiong2025.md and
docs/reconstruction/settling_lemmas.md): Theorem 1 prints ``ε < 0`` and
``μ ∈ (0, 1]`` (read ``ε > 0``; the proof needs ``μ ≥ 1``, both are reported);
its gain conditions read ``c_n ≥ ḡ_0n ū_0`` and ``γ_k λmin(L+B) ≥ max‖∇f_0k‖ +
max‖∇g_0k‖·max|x_0,k+1|`` (``γ_n``: the ``f`` term only); Remark 8's
"``γ_k = 0.1 λmin(L+B)``" is ``γ_k = 0.1/λmin(L+B)`` (a lost fraction bar: then
``γ_k λmin = 0.1``, the quantity the condition bounds); Theorem 3's ``σ ≥ 0``
(printed "= 0") has ``K_j1 − ½ − ḡ_j/2`` and ``κ_j2/τ_j − ½ − ḡ_{j−1}/2``
(Young's ``g e ξ ≤ g(e² + ξ²)/2``).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from types import MappingProxyType
from typing import Any, Literal

import numpy as np
import scipy.linalg

from stability._checks import finite_number, readonly, real_vector
from stability.errors import DimensionError, SpecError
from stability.kang2025_theorem import ConditionCheck
from stability.network import Network
from stability.xiong2025_example import LeaderBounds, Xiong2025Parameters, leader_gain_lambda_min
from stability.settling import (
    xiong2025_disturbance_observer_time,
    xiong2025_observer_rate,
    xiong2025_observer_time,
    xiong2025_tracking_time,
)

__all__ = ["Xiong2025Bounds", "check_xiong2025_conditions", "ftdo_matrices", "theorem1_observer_gains",
           "xiong2025_bounds"]

_T1, _T2, _T3 = "xiong2025 Theorem 1", "xiong2025 Theorem 2", "xiong2025 Theorem 3 (30)"
# Which numbers of Xiong2025Bounds are proved (see its docstring): Theorem 2's T_ob is scale-dependent,
# Theorem 3's T_ic - T_ob reaches a residual set that grows with B_j = sup|x'_jd|, not shown finite.
_PROVED = {"T_o": True, "T_ob": False, "T_ic - T_ob": False, "T_ic": False, "T": False}


def _verdict(ok: bool) -> Literal["holds", "fails"]:
    return "holds" if ok else "fails"


# ---------------------------------------------------------------------------
# FTDO matrices
# ---------------------------------------------------------------------------

def ftdo_matrices(k: Sequence[float]) -> tuple[np.ndarray, np.ndarray]:
    """The companion matrices ``A1``, ``A2`` of xiong2025 Theorem 2.

    ``A1`` has ``−k_1, −k_3, …, −k_{2l−1}`` in its first column and ones on
    the superdiagonal (characteristic polynomial
    ``s^l + k_1 s^{l−1} + k_3 s^{l−2} + … + k_{2l−1}``); ``A2`` the same with
    the even gains ``k_2, …, k_2l``.

    Raises
    ------
    DimensionError
        ``len(k)`` not even or below 4 (``l ≥ 2``).

    Examples
    --------
    Remark 8's gains give ``A1 = A2`` with polynomial ``(s + 6)^4``:

    >>> A1, A2 = ftdo_matrices([24, 24, 216, 216, 864, 864, 1296, 1296])
    >>> A1.tolist()[0], bool((A1 == A2).all()), np.round(np.poly(A1)).tolist()
    ([-24.0, 1.0, 0.0, 0.0], True, [1.0, 24.0, 216.0, 864.0, 1296.0])
    """
    gains = real_vector(k, "k")
    if len(gains) < 4 or len(gains) % 2:
        raise DimensionError("k", f"expected an even number >= 4 of gains (2l, l >= 2), got {len(gains)}")
    l = len(gains) // 2  # noqa: E741
    out = []
    for first in (gains[0::2], gains[1::2]):
        a = np.eye(l, k=1)
        a[:, 0] = -np.array(first)
        out.append(readonly(a))
    return out[0], out[1]


def _routh_hurwitz(coefficients: Sequence[float]) -> bool:
    """Exact Routh test of ``s^l + c_1 s^{l−1} + … + c_l`` (all roots in Re s < 0)."""
    c = [Fraction(1)] + [Fraction(float(x)) for x in coefficients]
    m = (len(c) + 1) // 2
    prev = c[0::2] + [Fraction(0)] * (m - len(c[0::2]))
    cur = c[1::2] + [Fraction(0)] * (m - len(c[1::2]))
    for row in range(1, len(c)):  # the first column of rows s^{l-1} .. s^0
        if cur[0] <= 0:
            return False
        if row == len(c) - 1:
            break
        nxt = [(cur[0] * prev[i + 1] - prev[0] * cur[i + 1]) / cur[0] for i in range(m - 1)]
        prev, cur = cur, nxt + [Fraction(0)]
    return True


# ---------------------------------------------------------------------------
# Conditions
# ---------------------------------------------------------------------------

def _sigma_terms(p: Xiong2025Parameters, g_bar: tuple[float, ...]) -> dict[str, float]:
    n = p.n
    out = {f"K_{j + 1}1-1/2-g_bar_{j + 1}/2": p.K[j][0] - 0.5 - g_bar[j] / 2.0 for j in range(n - 1)}
    out[f"K_{n}1-1/2"] = p.K[n - 1][0] - 0.5
    out.update({f"kappa_{m + 2}2/tau_{m + 2}-1/2-g_bar_{m + 1}/2": p.kappa[m][1] / p.tau[m] - 0.5
                - g_bar[m] / 2.0 for m in range(n - 1)})
    return out


def check_xiong2025_conditions(network: Network, params: Xiong2025Parameters, *, leader: LeaderBounds,
                     g_bar: Sequence[float]) -> tuple[ConditionCheck, ...]:
    r"""Evaluate every condition of xiong2025 Theorems 1–3.

    ``λ = λmin(L + B)`` of ``network``, ``N`` its followers.  In order:

    * Theorem 1: ``observer_epsilon`` ``ε > 0`` (the gains give
      ``ε = min_k min(α_k(2λ)^{1−1/(2μ)}, β_k N^{−1/(2μ)}(2λ)^{1+1/(2μ)})``;
      printed "ε < 0"); ``observer_mu_stated`` ``μ ∈ (0, 1]`` as printed
      (``required=False``); ``observer_mu_required`` ``μ ≥ 1`` (the observer
      has ``sig^{1−1/μ}``; ``stated=False``); ``observer_c_n``
      ``c_n ≥ ḡ_0n ū_0``; ``observer_gamma_k`` ``γ_k λ ≥ max‖∇f_0k‖ +
      max‖∇g_0k‖·max|x_0,k+1|`` (``k = n``: the ``f`` term only);
    * Theorem 2: ``ftdo_hurwitz_A1``, ``ftdo_hurwitz_A2`` (exact Routh test);
      ``ftdo_rho`` ``0 < ρ < 1``; ``ftdo_varrho`` ``ϱ > 1``; ``ftdo_exponents``
      ``ρ_m = mρ − (m−1) ∈ (0, 1)``, ``ϱ_m = mϱ − (m−1) > 1`` for ``m = 1..l``;
      ``ftdo_small_iota`` (information, ``required=False``): "ρ ∈ (1−ι1, 1),
      ϱ ∈ (1, 1+ι2) for sufficiently small ι" — [44]'s threshold is not given,
      only its necessary part ``ι1 = 1−ρ < 1/l`` is checked;
    * Theorem 3: ``tracking_eta`` ``η > 0``; ``tracking_zeta`` ``ζ > 0``;
      ``tracking_sigma`` ``σ = 2 min{K_j1 − ½ − ḡ_j/2 (j < n), K_n1 − ½,
      κ_j2/τ_j − ½ − ḡ_{j−1}/2 (j ≥ 2)} ≥ 0`` (printed "= 0");
      ``tracking_mu`` ``0 < μ1 < 1 < μ2``; ``tracking_lambda`` ``λ ≥ 0``.
      Every follower has the same gains, so each holds for all or none.

    Parameters
    ----------
    network : Network
        One leader, undirected cooperative follower graph (:func:`leader_gain_matrix`).
    params : Xiong2025Parameters
    leader : LeaderBounds
        Of the same order ``n`` as ``params``.
    g_bar : sequence of float, length n − 1
        ``ḡ_j ≥ max|g_ij|``, ``j = 1..n−1`` (§4: ``1, 1/D``).

    Examples
    --------
    Remark 8 with an illustrative leader (``‖∇f_02‖, ‖∇f_03‖ ≤ 1``, ``ū_0 = 5``)
    and ``D = 1``: the printed ``μ ∈ (0, 1]`` fails, and ``γ_2 λ = 0.1``,
    ``γ_3 λ = 0.4`` do not dominate gradients of 1.

    >>> from stability.xiong2025_example import XIONG2025_NETWORK, XIONG2025_PARAMETERS
    >>> lead = LeaderBounds((0.0, 1.0, 1.0), (0.0, 0.0), (5.0, 5.0), 1.0, 5.0)
    >>> res = check_xiong2025_conditions(XIONG2025_NETWORK, XIONG2025_PARAMETERS, leader=lead, g_bar=(1.0, 1.0))
    >>> [c.name for c in res if not c.holds]
    ['observer_mu_stated', 'observer_gamma_2', 'observer_gamma_3']
    >>> [(c.name, round(c.values[v], 4)) for c, v in [(res[0], "epsilon"), (res[-3], "sigma")]]
    [('observer_epsilon', 1.004), ('tracking_sigma', 0.2)]
    """
    if not isinstance(params, Xiong2025Parameters):
        raise SpecError("params", f"expected Xiong2025Parameters, got {type(params).__name__}")
    if not isinstance(leader, LeaderBounds):
        raise SpecError("leader", f"expected LeaderBounds, got {type(leader).__name__}")
    p, n = params, params.n
    if leader.n != n:
        raise DimensionError("leader.f_lipschitz", f"expected n = {n} entries (params.n), got {leader.n}")
    gb = real_vector(g_bar, "g_bar", n - 1, f" (ḡ_1..ḡ_n-1, n = {n}; ḡ_n does not enter σ)",
                 low=0.0, low_open=False)
    lam, nf = leader_gain_lambda_min(network), network.n_followers
    out: list[ConditionCheck] = []
    add = lambda *a: out.append(ConditionCheck(*a))  # noqa: E731

    # Theorem 1 (DFTO)
    if p.mu >= 1.0:
        eps = [xiong2025_observer_rate(a, b, lam, nf, p.mu) for a, b in zip(p.alpha, p.beta)]
        add("observer_epsilon", "ε = min_k min(α_k(2λ)^(1-1/(2μ)), β_k N^(-1/(2μ))(2λ)^(1+1/(2μ))) > 0"
            " (printed 'ε < 0')", {"epsilon": min(eps), "lambda_min": lam, "N": float(nf),
                                   **{f"epsilon_{i + 1}": e for i, e in enumerate(eps)}},
            _verdict(min(eps) > 0), _T1, True, True)
    else:
        add("observer_epsilon", "ε > 0 from the gains: undefined, the observer needs μ >= 1",
            {"mu": p.mu, "lambda_min": lam}, "fails", _T1, True, True)
    add("observer_mu_stated", "μ ∈ (0, 1] (as printed)", {"mu": p.mu},
        _verdict(0.0 < p.mu <= 1.0), _T1, True, False)
    add("observer_mu_required", "μ >= 1 (sig^(1-1/μ) of the DFTO; Remark 8 uses μ = 2)",
        {"mu": p.mu}, _verdict(p.mu >= 1.0), _T1 + ", (4)", False, True)
    need = leader.g_n_bound * leader.u0_bound
    add("observer_c_n", "c_n >= ḡ_0n ū_0", {"c_n": p.c_n, "g_n_bound*u0_bound": need},
        _verdict(p.c_n >= need), _T1, True, True)
    for i in range(n):
        g_term = leader.g_lipschitz[i] * leader.next_state_bound[i] if i < n - 1 else 0.0
        rhs, lhs = leader.f_lipschitz[i] + g_term, p.gamma[i] * lam
        expr = (f"γ_{i + 1} λmin(L+B) >= max‖∇f_0{i + 1}‖"
                + (f" + max‖∇g_0{i + 1}‖·max|x_0,{i + 2}|" if i < n - 1 else ""))
        add(f"observer_gamma_{i + 1}", expr,
            {"gamma": p.gamma[i], "lambda_min": lam, "gamma*lambda_min": lhs,
             "f_lipschitz": leader.f_lipschitz[i], "g_term": g_term, "rhs": rhs},
            _verdict(lhs >= rhs), _T1, True, True)

    # Theorem 2 (FTDO)
    for name, A, gains in zip(("A1", "A2"), ftdo_matrices(p.k), (p.k[0::2], p.k[1::2])):
        add(f"ftdo_hurwitz_{name}", f"{name} Hurwitz (exact Routh test of its characteristic polynomial)",
            {"spectral_abscissa": float(np.linalg.eigvals(A).real.max())},
            _verdict(_routh_hurwitz(gains)), _T2, True, True)
    add("ftdo_rho", "0 < ρ < 1", {"rho": p.rho}, _verdict(0 < p.rho < 1), _T2 + ", (7)", True, True)
    add("ftdo_varrho", "ϱ > 1", {"varrho": p.varrho}, _verdict(p.varrho > 1), _T2 + ", (7)", True, True)
    rho_m = [m * p.rho - (m - 1) for m in range(1, p.l + 1)]
    varrho_m = [m * p.varrho - (m - 1) for m in range(1, p.l + 1)]
    add("ftdo_exponents", "ρ_m = mρ-(m-1) ∈ (0, 1), ϱ_m = mϱ-(m-1) > 1, m = 1..l  (⇔ ρ > 1 - 1/l)",
        {**{f"rho_{m + 1}": r for m, r in enumerate(rho_m)},
         **{f"varrho_{m + 1}": r for m, r in enumerate(varrho_m)}},
        _verdict(all(0 < r < 1 for r in rho_m) and all(r > 1 for r in varrho_m)), _T2 + ", (7)",
        True, True)
    iota1, iota2 = 1.0 - p.rho, p.varrho - 1.0
    add("ftdo_small_iota", "ρ ∈ (1-ι1, 1), ϱ ∈ (1, 1+ι2), ι 'sufficiently small' ([44], not "
        "quantified): only the necessary ι1 < 1/l is checked",
        {"iota1": iota1, "iota2": iota2, "1/l": 1.0 / p.l}, _verdict(iota1 < 1.0 / p.l),
        _T2 + ", (7)", True, False)

    # Theorem 3 (ASDE)
    add("tracking_eta", "η = 2^((1+μ1)/2) min{K_j2, κ_j1/τ_j} > 0", {"eta": p.eta},
        _verdict(p.eta > 0), _T3, True, True)
    add("tracking_zeta", "ζ = 2^((1+μ2)/2)(2n-1)^((1-μ2)/2) min{K_j3, κ_j3/τ_j} > 0",
        {"zeta": p.zeta}, _verdict(p.zeta > 0), _T3, True, True)
    terms = _sigma_terms(p, gb)
    add("tracking_sigma", "σ = 2 min{K_j1 - 1/2 - ḡ_j/2 (j<n), K_n1 - 1/2, "
        "κ_j2/τ_j - 1/2 - ḡ_(j-1)/2 (j>=2)} >= 0 (printed '= 0')",
        {"sigma": 2.0 * min(terms.values()), **terms}, _verdict(min(terms.values()) >= 0), _T3,
        True, True)
    add("tracking_mu", "0 < μ1 < 1 < μ2", {"mu1": p.mu1, "mu2": p.mu2},
        _verdict(0 < p.mu1 < 1 < p.mu2), "xiong2025 (13), Theorem 3", True, True)
    add("tracking_lambda", "λ >= 0 (0 <= 1 - e^(-λ|e|) < 1 in (35))", {"lambda": p.lambda_},
        _verdict(p.lambda_ >= 0), "xiong2025 (13), (35)", True, True)
    return tuple(out)


def theorem1_observer_gains(network: Network, params: Xiong2025Parameters, *, leader: LeaderBounds,
                            margin: float = 1.1, lambda_min: float | None = None) -> Xiong2025Parameters:
    """``params`` with ``c_n`` and ``γ_k`` raised, where needed, to ``margin`` times Theorem 1's minimum.

    ``c_n ← max(c_n, margin·ḡ_0n ū_0)`` and ``γ_k ← max(γ_k, margin·(max‖∇f_0k‖ +
    max‖∇g_0k‖ max|x_0,k+1|)/λ)`` (``k = n``: the ``f`` term only); every other gain is kept.
    ``λ`` is ``lambda_min`` when given — a lower bound of ``λmin(L+B)``, which only raises ``γ_k``
    (a certificate passes the one it states, so that its gains are IEEE arithmetic of stated numbers,
    the same on every platform) — else the float64 ``λmin(L+B)`` of ``eigvalsh``.  With
    ``margin ≥ 1`` the ``observer_c_n`` and ``observer_gamma_k`` conditions of
    :func:`check_xiong2025_conditions` then hold.

    Examples
    --------
    Remark 8 against an illustrative leader (unit gradients, ``ū_0 = 5``): ``γ_1`` stays, ``γ_2``,
    ``γ_3`` rise to ``1.1/λmin``.

    >>> from stability.xiong2025_example import XIONG2025_NETWORK, XIONG2025_PARAMETERS
    >>> lead = LeaderBounds((0.0, 1.0, 1.0), (0.0, 0.0), (5.0, 5.0), 1.0, 5.0)
    >>> p = theorem1_observer_gains(XIONG2025_NETWORK, XIONG2025_PARAMETERS, leader=lead)
    >>> [round(g * 0.133802, 3) for g in p.gamma], p.c_n
    ([0.1, 1.1, 1.1], 10.0)
    """
    if not isinstance(params, Xiong2025Parameters):
        raise SpecError("params", f"expected Xiong2025Parameters, got {type(params).__name__}")
    if not isinstance(leader, LeaderBounds) or leader.n != params.n:
        raise DimensionError("leader", f"expected LeaderBounds of order n = {params.n}")
    margin = finite_number(margin, "margin", low=1.0, low_open=False)
    lam = leader_gain_lambda_min(network) if lambda_min is None else finite_number(lambda_min, "lambda_min", low=0.0)
    n = params.n
    need = [leader.f_lipschitz[k] + (leader.g_lipschitz[k] * leader.next_state_bound[k] if k < n - 1 else 0.0)
            for k in range(n)]
    gamma = tuple(max(g, margin * v / lam) for g, v in zip(params.gamma, need))
    c_n = max(params.c_n, margin * leader.g_n_bound * leader.u0_bound)
    return dataclasses.replace(params, gamma=gamma, c_n=c_n)


# ---------------------------------------------------------------------------
# Bounds
# ---------------------------------------------------------------------------

@dataclass(frozen=True, eq=False)
class Xiong2025Bounds:
    """Settling-time bounds of xiong2025 Theorems 1–3 (:func:`xiong2025_bounds`).

    Attributes
    ----------
    epsilon, T_o : float
        ε of the DFTO gains and ``T_o = nμπ/ε`` (Theorem 1).
    Q1, Q2, P1, P2 : ndarray, shape (l, l)
        ``Q_i + P_i A_i + A_iᵀ P_i = 0`` (read-only).
    upsilon, T_ob : float
        ``Υ ∈ (0, λmin(P2)]`` and the FTDO bound (Theorem 2).
    eta, zeta : float
        (30).
    T_ic : tuple of float
        Per follower (Theorem 3, (31)).
    T : float
        ``T_o + max_i T_ic``.
    proved : mapping of str to bool
        Which of the numbers are proved bounds. ``T_o`` is, given Theorem 1 as cited from its
        ref. [38] (the per-channel inequality and its time are checked in
        docs/derivations/settling.md §1, §3). ``T_ob`` is **not**: Theorem 2's formula changes under
        ``Q_i → c Q_i``, which leaves the theorem's hypotheses unchanged, so it can be made
        arbitrarily small and is not a bound as printed (docs/reconstruction/xiong2025.md). Nor is
        ``T_ic − T_ob``: Theorem 3's time to a residual set that grows with ``B_j = sup|ẋ_jd|``,
        which is assumed finite, not shown. ``T_ic`` and ``T`` contain both.
    """

    epsilon: float
    T_o: float
    Q1: np.ndarray
    Q2: np.ndarray
    P1: np.ndarray
    P2: np.ndarray
    upsilon: float
    T_ob: float
    eta: float
    zeta: float
    T_ic: tuple[float, ...]
    T: float
    proved: Mapping[str, bool] = field(default_factory=lambda: MappingProxyType(dict(_PROVED)))

    def __post_init__(self) -> None:
        for name in ("Q1", "Q2", "P1", "P2"):
            object.__setattr__(self, name, readonly(getattr(self, name)))
        object.__setattr__(self, "T_ic", tuple(float(t) for t in self.T_ic))
        for name in ("epsilon", "T_o", "upsilon", "T_ob", "eta", "zeta", "T"):
            finite_number(getattr(self, name), name, low=0.0)


def _weight(Q: Any, name: str, l: int) -> np.ndarray:  # noqa: E741
    try:
        q = np.eye(l) if Q is None else np.array(Q, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise SpecError(name, f"expected a real {l}×{l} matrix ({exc})") from None
    if q.shape != (l, l):
        raise DimensionError(name, f"expected {l}×{l} (l = {l}), got shape {q.shape}")
    if not (np.isfinite(q).all() and np.array_equal(q, q.T) and np.linalg.eigvalsh(q)[0] > 0):
        raise SpecError(name, "expected a finite, symmetric, positive definite matrix")
    return q


def xiong2025_bounds(network: Network, params: Xiong2025Parameters, *, Q1: Any = None,
                     Q2: Any = None, upsilon: float | None = None) -> Xiong2025Bounds:
    """``T_o``, ``T_ob``, ``T_ic`` and ``T`` of xiong2025 Theorems 1–3.

    ``T_o = nμπ/ε`` (:func:`~stability.settling.xiong2025_observer_time`);
    ``P_i`` solve ``Q_i + P_i A_i + A_iᵀ P_i = 0``
    (``scipy.linalg.solve_continuous_lyapunov``, default ``Q_i = I``),
    ``r_i = λmin(Q_i)/λmax(P_i)`` and ``T_ob``
    (:func:`~stability.settling.xiong2025_disturbance_observer_time`, default
    ``Υ = λmin(P2)``); ``T_ic = T_ob + 2/(ζ(μ2−1)) + 2/(η(2^{(1+μ1)/2}−1)(1−μ1))``
    (:func:`~stability.settling.xiong2025_tracking_time`; the disturbance
    bound Θ only sets the residual, not the time); ``T = T_o + max_i T_ic``.

    Raises
    ------
    SpecError
        ``μ < 1``, ``A1`` or ``A2`` not Hurwitz (naming ``k``), ``μ1 ∉ (0, 1)``,
        ``μ2 ≤ 1``, ``η`` or ``ζ`` not positive, ``Q_i`` not symmetric positive
        definite, ``Υ`` out of range; DimensionError for a ``Q_i`` not ``l × l``.

    Examples
    --------
    >>> from stability.xiong2025_example import XIONG2025_NETWORK, XIONG2025_PARAMETERS
    >>> b = xiong2025_bounds(XIONG2025_NETWORK, XIONG2025_PARAMETERS)
    >>> print(f"{b.T_o:.2f} {b.T_ob:.1f} {b.T_ic[0] - b.T_ob:.2f} {b.T:.1f}")
    18.78 9928.5 109.05 10056.3

    Theorem 2's ``T_ob`` is not a proved bound (:class:`Xiong2025Bounds`): scaling ``Q1`` down and
    ``Q2`` up, which changes nothing the theorem assumes, shrinks it.

    >>> c = xiong2025_bounds(XIONG2025_NETWORK, XIONG2025_PARAMETERS, Q1=1e-4 * np.eye(4), Q2=1e4 * np.eye(4))
    >>> round(c.T_ob), dict(b.proved)["T_ob"], dict(b.proved)["T_o"]
    (1574, False, True)
    """
    if not isinstance(params, Xiong2025Parameters):
        raise SpecError("params", f"expected Xiong2025Parameters, got {type(params).__name__}")
    p = params
    lam = leader_gain_lambda_min(network)
    eps = min(xiong2025_observer_rate(a, b, lam, network.n_followers, p.mu)
              for a, b in zip(p.alpha, p.beta))
    t_o = xiong2025_observer_time(p.n, p.mu, eps).bound
    qs = (_weight(Q1, "Q1", p.l), _weight(Q2, "Q2", p.l))
    ps = []
    for name, A, gains, Q in zip(("A1", "A2"), ftdo_matrices(p.k), (p.k[0::2], p.k[1::2]), qs):
        if not _routh_hurwitz(gains):
            raise SpecError("k", f"{name} is not Hurwitz (spectral abscissa "
                            f"{np.linalg.eigvals(A).real.max():.4g}); Theorem 2 gives no bound")
        P = scipy.linalg.solve_continuous_lyapunov(A.T, -Q)
        ps.append((P + P.T) / 2.0)
    e1, e2 = np.linalg.eigvalsh(ps[0]), np.linalg.eigvalsh(ps[1])
    r1, r2 = np.linalg.eigvalsh(qs[0])[0] / e1[-1], np.linalg.eigvalsh(qs[1])[0] / e2[-1]
    ups = float(e2[0]) if upsilon is None else upsilon
    t_ob = xiong2025_disturbance_observer_time(float(e1[-1]), float(e2[0]), float(r1), float(r2),
                                               p.rho, p.varrho, upsilon=ups).bound
    t_ic = xiong2025_tracking_time(p.eta, p.zeta, p.mu1, p.mu2, 0.0, t_ob).bound
    per_follower = (t_ic,) * network.n_followers  # every follower has the same gains
    return Xiong2025Bounds(eps, t_o, qs[0], qs[1], ps[0], ps[1], ups, t_ob, p.eta, p.zeta,
                           per_follower, t_o + max(per_follower))

