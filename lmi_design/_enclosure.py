"""Float64 evaluation of a condition with a rigorous error bound, and the
``rump-cholesky-enclosure`` tier (private).

**Evaluation** (:func:`enclose`).  A condition is
``M = Σ_t c_t·He?(L_t X_t R_tᵀ)`` with exact rational ``L_t``, ``R_t``,
``c_t`` and float64 ``X_t`` (taken at their exact binary values).  It is
evaluated in float64 as

* ``Lf = fl(L)``, ``Rf = fl(R)``, ``cf = fl(c)`` (nearest), with the exact
  rounding errors ``eL ≥ |L − Lf|``, ``eR ≥ |R − Rf|``, ``ec ≥ |c − cf|``
  (zero for entries that are floats already, else computed in ``Fraction``
  and rounded up);
* ``P = fl(fl(Lf X) Rfᵀ)`` (matrix variable, inner sizes r, c),
  ``P = fl(x·fl(Lf Rfᵀ))`` (scalar, width w), ``P = fl(Lf Rfᵀ)`` (constant);
  ``S = fl(cf·P)`` (skipped, exactly, for ``cf = ±1``);
* ``M̂ = fl(Σ summands)`` where the summands are ``S`` and, for ``He``, ``Sᵀ``.

With ``γ_k = ku/(1 − ku)``, ``u = 2⁻⁵³``, ``η = 2⁻¹⁰⁷⁵`` (Higham, *Accuracy
and Stability*, §3.1 and §3.5; the bound holds for any order of summation and
with or without FMA, so it covers BLAS ``dgemm``, which computes each entry
as a classical sum of products) and ``|·|`` entrywise:

1. ``|S − cf·Lf X Rfᵀ| <= γ_k |cf| |Lf||X||Rf|ᵀ + a_t`` with ``k = r + c (+1
   if cf ≠ ±1)`` (scalar: ``w + 1 (+1)``; constant ``w (+1)``) and the
   underflow term ``a_t = η(1 + 2|cf|·k·(4ρ + 1))``, ``ρ`` the largest row sum
   of ``|Rf|`` (scalar: ``|x|``; constant: 0); every product ``fl(ab)`` may
   add ``η`` absolutely, and that error is propagated by the later factor.
2. ``|c L X Rᵀ − cf Lf X Rfᵀ| <= ec·bL|X|bRᵀ + |cf|(eL|X|bRᵀ + |Lf||X|eRᵀ)``
   with ``bL = |Lf| + eL >= |L|``, ``bR = |Rf| + eR`` (exact identity
   ``cLXRᵀ − cf Lf X Rfᵀ = (c − cf)LXRᵀ + cf((L − Lf)XRᵀ + Lf X (R − Rf)ᵀ)``).
3. The transpose of ``He`` is exact; the summation of the N summands adds at
   most ``γ_{N−1} Σ|summands|`` (additions have no underflow error).
4. ``Δ`` is the sum of these (transposed for ``He``), evaluated in float64
   on nonnegative data whose every factor is floored at ``φ = 2⁻¹⁵⁰`` (at most
   five factors per product, so no intermediate is subnormal and every
   operation has relative error <= u); with at most K operations on any path,
   the float value ``Δ̂ >= (1 − u)^K·Δ_exact``, so ``Δ = fl(Δ̂·f)`` with
   ``f >= 1/(1 − (K+1)u)`` (rounded up) cannot under-estimate.

Then ``|M_exact − M̂| <= Δ`` entrywise.  If the float environment is not
round-to-nearest with gradual underflow, or anything overflows, ``Δ`` is
``+inf`` (nothing can be proved from it).

**Tier** (:func:`enclosure_tier`).  For every symmetric ``M`` with
``|M − M̂| <= Δ`` (only the upper triangles of ``M̂`` and ``Δ`` are read, so
``M̂`` need not be exactly symmetric): ``A = T − εI`` with ``T = −M`` (negative
claim) or ``T = M`` (positive).  With ``D = diag(2^{e_i})`` bringing the
diagonal of ``T̂`` to about 1, ``D A D = D(T̂ − εI)D + D E D`` with
``|E| <= Δ``, so ``‖DED‖₂ <= ‖DΔD‖₂ <= δ := min(‖DΔD‖_F, ‖DΔD‖_∞)``
(Perron–Frobenius; rounded up).  ``B`` = ``D T̂ D`` off the diagonal (exact
power-of-two scaling) and ``B_ii = ⌊d_i²(T̂_ii − ε) − δ⌋`` satisfies
``B ⪯ D A D``, and Rump's criterion (:mod:`lmi_design._verified_cholesky`)
applied to ``B`` proves ``B ≻ 0``, hence ``A ≻ 0``.  The tier never refutes.

Examples
--------
>>> import numpy as np
>>> enclosure_tier(np.eye(3), np.full((3, 3), 1e-3), Fraction(0)).verified
True
>>> enclosure_tier(np.eye(3), np.full((3, 3), 0.5), Fraction(0)).verified
False
"""

from __future__ import annotations

import math
import weakref
from fractions import Fraction
from typing import Any, Mapping

import numpy as np

from . import _rational as rat
from ._target import DetailValue, Target, TierOutcome
from ._verified_cholesky import _float_environment_ok, rump_tier

__all__ = ["enclose", "enclosure_tier"]

_U = rat.UNIT_ROUNDOFF
_ETA = rat.ETA
_FLOOR = 2.0**-150


def _gamma(k: int) -> Fraction:
    return k * _U / (1 - k * _U)


def _round_entries(exact: np.ndarray) -> tuple[np.ndarray, np.ndarray | None]:
    """``(fl(F), e)`` with ``e >= |F − fl(F)|`` entrywise (``None`` if exact)."""
    if exact.dtype != object:  # float64 factors are their own exact values
        return np.array(exact, dtype=np.float64), None
    flat = exact.ravel()
    out = np.empty(flat.size)
    err = None
    for i, x in enumerate(flat):
        num, den = x.numerator, x.denominator
        if num == 0:
            out[i] = 0.0
            continue
        f = rat.nearest(x)  # correctly rounded (CPython int true division)
        out[i] = f
        if math.isfinite(f) and f.as_integer_ratio() == (num, den):  # Fraction is reduced
            continue
        if err is None:
            err = np.zeros(flat.size)
        err[i] = rat.float_up(abs(x - Fraction(f))) if math.isfinite(f) else math.inf
    return out.reshape(exact.shape), (None if err is None else err.reshape(exact.shape))


class _TermData:
    __slots__ = ("Lf", "Rf", "eL", "eR", "cf", "ec", "aL", "aR", "bL", "bR", "rowR")

    def __init__(self, term: Any) -> None:
        stored_left, stored_right = term.stored_factors()
        self.Lf, self.eL = _round_entries(stored_left)
        self.Rf, self.eR = _round_entries(stored_right)
        c = Fraction(term.scale)
        self.cf = rat.nearest(c)
        self.ec = abs(c - Fraction(self.cf)) if math.isfinite(self.cf) else None
        self.aL = np.maximum(np.abs(self.Lf), _FLOOR)
        self.aR = np.maximum(np.abs(self.Rf), _FLOOR)
        self.bL = self.aL if self.eL is None else np.maximum(np.abs(self.Lf) + self.eL, _FLOOR)
        self.bR = self.aR if self.eR is None else np.maximum(np.abs(self.Rf) + self.eR, _FLOOR)
        rows = [math.fsum(r) for r in np.abs(self.Rf)]
        self.rowR = max(rows) if rows else 0.0


_CACHE: "weakref.WeakKeyDictionary[Any, _TermData]" = weakref.WeakKeyDictionary()


def _term_data(term: Any) -> _TermData:
    data = _CACHE.get(term)
    if data is None:
        data = _TermData(term)
        _CACHE[term] = data
    return data


def _infinite(n: int, M: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    return (np.zeros((n, n)) if M is None else M), np.full((n, n), math.inf)


def enclose(terms: tuple, size: int, values: Mapping[str, np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """``(M̂, Δ)`` with ``|M_exact − M̂| <= Δ`` entrywise (see the module docstring).

    ``terms`` are :class:`lmi_design.conditions.Term` objects, ``values``
    maps variable names to float64 arrays (already checked).
    """
    n = size
    if not _float_environment_ok():
        return _infinite(n)
    M = np.zeros((n, n))
    absum = np.zeros((n, n))  # Σ |summands|
    bound = np.zeros((n, n))  # Σ_t (rounding of the term, factor rounding, underflow)
    n_summands = 0
    k_max = 0
    with np.errstate(all="ignore"):  # overflow is detected by the finiteness checks
        for term in terms:
            d = _term_data(term)
            if d.ec is None or not np.all(np.isfinite(d.Lf)) or not np.all(np.isfinite(d.Rf)):
                return _infinite(n)
            value = None if term.variable is None else np.asarray(values[term.variable], dtype=np.float64)
            if value is not None and value.ndim == 0:
                value = value.reshape(1, 1)
            w = d.Lf.shape[1]
            if value is None:
                P = d.Lf @ d.Rf.T
                k, rho = w, 0.0
                aX = None
            elif value.shape == (1, 1):
                x = float(value[0, 0])
                P = x * (d.Lf @ d.Rf.T)
                k, rho = w + 1, abs(x)
                aX = max(abs(x), _FLOOR)
            else:
                P = (d.Lf @ value) @ d.Rf.T
                k, rho = value.shape[0] + value.shape[1], d.rowR
                aX = np.maximum(np.abs(value), _FLOOR)
            cf = d.cf
            if cf == 1.0:
                S = P
            elif cf == -1.0:
                S = -P  # exact
            else:
                S = cf * P
                k += 1
            k_max = max(k_max, k)

            def chain(Lb: np.ndarray, Rb: np.ndarray) -> np.ndarray:
                if aX is None:
                    return Lb @ Rb.T
                if isinstance(aX, float):
                    return aX * (Lb @ Rb.T)
                return (Lb @ aX) @ Rb.T

            acf = Fraction(abs(cf))
            alpha = max(rat.float_up(d.ec + _gamma(k) * acf), _FLOOR)  # >= ec + γ_k|cf|
            fcf = max(abs(cf), _FLOOR)
            a_t = rat.float_up(_ETA * (1 + 2 * acf * k * (4 * Fraction(rho) + 1)))
            tb = alpha * chain(d.bL, d.bR) + max(a_t, _FLOOR)
            if d.eL is not None:
                tb = tb + fcf * chain(np.maximum(d.eL, _FLOOR), d.bR)
            if d.eR is not None:
                tb = tb + fcf * chain(d.aL, np.maximum(d.eR, _FLOOR))
            aS = np.maximum(np.abs(S), _FLOOR)
            M = M + S
            absum = absum + aS
            bound = bound + tb
            n_summands += 1
            if term.hermitian:
                M = M + S.T
                absum = absum + aS.T
                bound = bound + tb.T
                n_summands += 1
        g_sum = rat.float_up(_gamma(max(n_summands - 1, 0)))
        delta_hat = bound + max(g_sum, _FLOOR) * absum
        # Operations on any path of the float evaluation of Δ (generously): the
        # sums |Lf| + eL, |Rf| + eR (2), the chain (<= k_max), the product by
        # α or |cf| (1), up to 3 additions inside a term, the accumulation
        # (<= 2 per summand), the γ_sum product and the final sum (2).
        K = k_max + 2 * n_summands + 10
        f = rat.float_up(1 / (1 - (K + 1) * _U))
        Delta = delta_hat * f
    if not (np.all(np.isfinite(M)) and np.all(np.isfinite(Delta))):
        return _infinite(n, M)
    return M, Delta


def _sqrt_up(q: Fraction) -> float:
    """A float ``f >= sqrt(q)`` for ``q >= 0``."""
    f = math.sqrt(rat.float_up(q))
    while Fraction(f) ** 2 < q:
        f = math.nextafter(f, math.inf)
    return f


def _norm2_bound(S: np.ndarray) -> Fraction | None:
    """An upper bound on ‖S‖₂ for a symmetric nonnegative float matrix with no
    subnormal products: min(‖S‖_F, ‖S‖_∞), each rounded up (None on overflow)."""
    n = S.shape[0]
    g = 1 / (1 - (n * n + 2) * _U)
    with np.errstate(all="ignore"):
        sq = float(np.sum(S * S))  # every square is normal: relative error <= u per operation
        row = float(np.max(np.sum(S, axis=1)))
    bounds = [Fraction(_sqrt_up(Fraction(sq) * g))] if math.isfinite(sq) else []
    if math.isfinite(row):
        bounds.append(Fraction(row) * g)
    return min(bounds) if bounds else None


def enclosure_tier(T_hat: np.ndarray, Delta: np.ndarray, m: Fraction) -> TierOutcome:
    """Try to prove ``T − m·I ≻ 0`` for every symmetric ``T`` with
    ``|T − T_hat| <= Delta``; never refutes.

    ``details``: ``enclosure_radius`` (δ, in the scaled coordinates),
    ``scaling``, and those of :func:`lmi_design._verified_cholesky.rump_tier`.
    """
    n = T_hat.shape[0]
    det: dict[str, DetailValue] = {}
    iu = np.triu_indices(n, 1)
    T = np.array(T_hat, dtype=np.float64, copy=True)
    T[iu[1], iu[0]] = T[iu]
    Dl = np.array(Delta, dtype=np.float64, copy=True)
    Dl[iu[1], iu[0]] = Dl[iu]
    if not (np.all(np.isfinite(T)) and np.all(np.isfinite(Dl))):
        return TierOutcome(note="skipped: the enclosure is not finite", details=det)
    diag = [Fraction(float(T[i, i])) - m for i in range(n)]
    if not all(x > 0 for x in diag):
        return TierOutcome(note="skipped: a diagonal entry of A is not positive", details=det)
    dv = np.array([rat.nearest(x) for x in diag])
    _, ex = np.frexp(dv)
    e = -(ex.astype(np.int64) // 2)
    E2 = (e[:, None] + e[None, :]).astype(np.int32)
    with np.errstate(all="ignore"):
        B = np.ldexp(T, E2)
        exact = bool(np.all(np.isfinite(B)) and np.array_equal(np.ldexp(B, -E2), T))
        if not exact:
            e = np.zeros(n, dtype=np.int64)
            E2 = np.zeros((n, n), dtype=np.int32)
            B = T.copy()
        # D Δ D, rounded up (ldexp is exact unless the result is subnormal),
        # floored so that no square below underflows.
        S = np.maximum(np.nextafter(np.ldexp(Dl, E2), math.inf), 2.0**-400)
    if not np.all(np.isfinite(S)):
        return TierOutcome(note="skipped: the scaled enclosure overflows", details=det)
    delta = _norm2_bound(S)
    if delta is None:
        return TierOutcome(note="skipped: the enclosure radius overflows", details=det)
    det["enclosure_radius"] = rat.float_up(delta)
    det["enclosure_scaling"] = "power-of-two diagonal" if exact else "none"
    bd = [rat.float_down(diag[i] * Fraction(2) ** (2 * int(e[i])) - delta) for i in range(n)]
    if not all(x > 0.0 for x in bd):
        return TierOutcome(
            note=f"the enclosure radius {det['enclosure_radius']:.3g} exceeds a scaled diagonal entry",
            details=det,
        )
    np.fill_diagonal(B, bd)
    rump = rump_tier(Target(B, Fraction(0)))
    det.update(rump.details)
    if rump.verified:
        return TierOutcome(
            verified=True,
            why="every symmetric matrix within the rigorous error bound Δ of the float64 "
            f"evaluation satisfies it: A − δ·I (δ = {det['enclosure_radius']:.3g} ≥ ‖DΔD‖₂, "
            "A scaled by powers of two) is positive definite by Rump's criterion",
            details=det,
        )
    return TierOutcome(note="enclosure: " + rump.note, details=det)
