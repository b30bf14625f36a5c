"""Tier ``exact-ldl``: Sylvester's criterion in exact integers (private).

For ``n <= exact_max_size`` :mod:`lmi_design.definiteness` decides ``A ≻ 0``
exactly.  ``A`` is written as ``s·K`` with ``K`` an integer matrix and
``s > 0`` (:meth:`lmi_design._target.Target.integer_form`).  Fraction-free
(Bareiss) elimination without pivoting makes the ``k``-th pivot equal to the
``k``-th leading principal minor of ``K`` (Sylvester's determinant identity),
with every division exact, so Sylvester's criterion decides every case:

* all leading minors ``> 0`` ⇒ ``A ≻ 0``;
* the first minor ``<= 0``, at order ``k + 1`` ⇒ not ``A ≻ 0``, and
  fraction-free back substitution on the frozen pivot rows gives an integer
  vector ``x`` with ``xᵀ A x = s · minor_k · minor_{k+1} <= 0``.  It is
  re-checked exactly; the witness reported is ``x`` as float64, or a float64
  rounding of it that still passes the exact check, or else the order
  ``k + 1`` of the failing minor.

Big integers are Python ``int``; when :mod:`gmpy2` is importable its ``mpz``
type is used inside the fraction-free elimination only, once the numbers
pass 1024 bits, because GMP multiplies and divides the multi-thousand-bit
minors several times faster (measured: 4.7x at n = 150, see
``docs/verification.md``) while Python ints are faster on small ones.
Results are converted back to ``int`` so callers never see the difference.

The cost of the elimination is not bounded by ``n`` alone: the minors of
order ``k`` have about ``k`` times the bits of the entries, so a matrix whose
entries span ``S`` binary orders of magnitude costs about ``n³ · (n·S)^1.6``
word operations (measured: the probe's forged 128 × 128 ``P`` with entries
from 1e-300 to 1e300 took 12 s, minors of 82 000 bits; the same matrix
without the spread 0.1 s, minors of 58 bits).  The
elimination therefore carries a *work budget*, checked before every step:
updating one entry whose operands have ``b`` bits is charged
``1 + (b/64)^1.585`` units (one unit ≈ one 64-bit word product, Karatsuba's
exponent), and a step that would take the total past the budget is not
taken.  The answer is then undecided (``exhausted``), never a guess; the
default budget (:data:`WORK_BUDGET`) admits every ``n <= 150`` matrix of
full 53-bit mantissas without a spread (the documented range of the tier)
and stops any input within about 10 s (the forged ``P`` above: after 1.6 s).
The charge is a model, deterministic and independent of the machine; it
overestimates rows of unequal sizes (each entry is charged at the largest),
which only makes the tier stop sooner.

Examples
--------
>>> import numpy as np
>>> K = np.array([[2, 1], [1, 12]], dtype=object)
>>> leading_minors_positive(K).failed_order is None
True
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import numpy as np

from . import _rational as rat
from ._target import DetailValue, Target, TierOutcome

try:  # optional acceleration of the exact tier only; see the module docstring
    import gmpy2 as _gmpy2

    _MPZ: Any = _gmpy2.mpz
except ImportError:  # exercised by test_works_without_gmpy2
    _gmpy2 = None
    _MPZ = int

__all__ = ["HAVE_GMPY2", "WORK_BUDGET", "LeadingMinorResult", "leading_minors_positive", "exact_tier", "entry_cost"]

#: Whether the exact tier runs on GMP integers.
HAVE_GMPY2 = _gmpy2 is not None

#: Default work budget of one elimination (units of :func:`entry_cost`).  Calibrated on this
#: project's 2-core machine (Python 3.11, gmpy2 2.3): a dense 150 × 150 matrix of 53-bit entries,
#: the docs' timing case, is charged 2.1e8 units and takes 5.5 s; 3e8 leaves it 40 % room.  The
#: slowest unit measured with gmpy2 (big operands) is 3.3e-8 s, so 3e8 units stop within about
#: 10 s; without gmpy2, ``_charge`` raises the charge of big numbers to keep about that time.
WORK_BUDGET = 3.0e8

#: Karatsuba's exponent log2(3): the cost of a product of two b-bit numbers grows like b^1.585
#: in CPython; GMP is faster on large numbers, so the model is conservative for it.
_KARATSUBA = math.log2(3)


def entry_cost(bits: int) -> float:
    """Work units charged for updating one entry whose operands have ``bits`` bits.

    ``1`` for the interpreter's overhead of one update (small numbers) plus
    ``(bits/64)^1.585`` for the two products and the exact division on
    multi-word numbers.

    Examples
    --------
    >>> entry_cost(0), entry_cost(64), round(entry_cost(1024))
    (1.0, 2.0, 82)
    """
    return 1.0 + (bits / 64.0) ** _KARATSUBA


def exact_tier(target: Target, *, work_budget: float = WORK_BUDGET) -> TierOutcome:
    """Decide ``A ≻ 0`` by Sylvester's criterion, within ``work_budget``.

    Decides every case whose elimination fits the budget (see the module
    docstring); otherwise neither ``verified`` nor a ``witness`` is set and
    ``note`` says where the elimination stopped and why.

    ``details``: ``min_ldl_pivot`` (smallest LDLᵀ pivot of ``A`` met, rounded
    to nearest), ``max_minor_bits``, ``integer_backend``, ``exact_work``
    (units spent) and, on refutation, ``failed_minor_order``; when the budget
    ran out, ``exact_stopped_at_order`` and ``exact_work_budget``.
    """
    K, s = target.integer_form()
    res = leading_minors_positive(K, work_budget=work_budget)
    # The pivots of A are s·minor_k/minor_{k-1}, rounded from the exact quotient (CPython divides big
    # ints correctly rounded): the float ratio of K's minors overflows long before A's pivot does
    # (the probe's forged P: -inf for -9.33e+164).
    ratios = [_ratio(s.numerator * m, s.denominator * q) for m, q in zip(res.minors, (1,) + res.minors[:-1])]
    extra: dict[str, DetailValue] = {
        "min_ldl_pivot": min(ratios),
        "max_minor_bits": res.max_bits,
        "integer_backend": res.backend,
        "exact_work": float(res.work),
    }
    if res.exhausted:
        k = len(res.pivot_ratios)
        extra["exact_stopped_at_order"] = k
        extra["exact_work_budget"] = float(work_budget)
        return TierOutcome(
            note=f"the exact LDLᵀ stopped after {k} of {target.n} leading principal minors (all positive): "
            f"its next step, on integers of {res.next_bits} bits, would take the work past the budget of "
            f"{work_budget:.3g} units (spent {res.work:.3g})",
            details=extra,
        )
    if res.failed_order is None:
        return TierOutcome(
            verified=True,
            why=f"all {target.n} leading principal minors of A are positive in exact "
            "rational arithmetic",
            details=extra,
        )
    k = res.failed_order
    extra["failed_minor_order"] = k
    # Sylvester's identity guarantees x^T A x = s·minor_{k-1}·minor_k <= 0;
    # re-check it anyway, and never return an unchecked witness.
    if res.witness is None or target.form_int(np.array(res.witness, dtype=object)) > 0:
        raise ArithmeticError("exact witness failed its own check (internal error)")
    fw = _float_witness_from_int(target, res.witness)
    # Printed from the exact rational: its float rounding may still overflow (-inf) or underflow (-0).
    pivot = s * Fraction(res.minors[k - 1], res.minors[k - 2] if k > 1 else 1)
    return TierOutcome(
        witness=fw if fw is not None else k,
        why=f"the leading principal minor of A of order {k} is <= 0 in exact "
        f"arithmetic (pivot {'= 0' if pivot == 0 else '≈ ' + rat.describe(pivot)})",
        details=extra,
    )


def _float_witness_from_int(target: Target, x: tuple[int, ...]) -> tuple[float, ...] | None:
    """A float64 vector ``v`` with ``vᵀAv <= 0`` exactly, from an exact
    integer witness ``x`` — ``x`` itself if it is representable, else a
    rounded copy that still passes the exact check, else ``None``."""
    try:
        v = np.array([float(t) for t in x], dtype=np.float64)
        if all(int(f) == t for f, t in zip(v, x)):
            if target.form_float(v) <= 0:
                return tuple(float(t) for t in v)
    except OverflowError:
        pass
    top = max(abs(t) for t in x).bit_length()
    v = np.array([rat.nearest(Fraction(t, 2**top)) for t in x], dtype=np.float64)
    if np.any(v != 0) and target.form_float(v) <= 0:
        return tuple(float(t) for t in v)
    return None


@dataclass(frozen=True)
class LeadingMinorResult:
    """Outcome of the fraction-free leading-minor test.

    Attributes
    ----------
    failed_order : int or None
        ``None`` if every leading principal minor is positive; otherwise the
        order ``k + 1`` (1-based) of the first leading minor that is <= 0.
    pivot_ratios : tuple of float
        The LDL^T pivots ``minor_k / minor_{k-1}`` of the integer matrix,
        rounded to nearest (information only; the decision is exact).
    witness : tuple of int or None
        For a failure at order ``k + 1``: an integer vector ``x`` with
        ``x^T K x = minor_k * minor_{k+1} <= 0`` (zero beyond index ``k``).
    max_bits : int
        Bit length of the largest pivot met (cost indicator).
    backend : str
        ``"gmpy2"`` or ``"python-int"``: the integer type used.
    exhausted : bool
        ``True`` if the work budget stopped the elimination: then
        ``failed_order`` is ``None`` but nothing is decided; the minors of
        orders ``1 … len(pivot_ratios)`` are positive.
    work : float
        Work units spent (:func:`entry_cost` per entry update).
    next_bits : int
        When ``exhausted``: bit length of the largest integer the step not
        taken would have multiplied; else 0.
    minors : tuple of int
        The leading principal minors of ``K`` met, exactly (``pivot_ratios``
        are their quotients, rounded).
    """

    failed_order: int | None
    pivot_ratios: tuple[float, ...]
    witness: tuple[int, ...] | None
    max_bits: int
    backend: str
    exhausted: bool = False
    work: float = 0.0
    next_bits: int = 0
    minors: tuple[int, ...] = ()


def _ratio(p: int, q: int) -> float:
    try:
        return int(p) / int(q)
    except OverflowError:
        return math.inf if (p > 0) == (q > 0) else -math.inf


#: Python ints beat gmpy2's mpz on small numbers (the per-object overhead dominates: a 150 x 150
#: path Laplacian, minors of 8 bits, takes 0.18 s with int and 0.51 s with mpz) and lose on large
#: ones (at 1000 bits mpz multiplies 4x faster, at 10 000 bits 16x).  By default the elimination
#: starts on ints and moves the active rows to mpz once an integer in them passes this size.
_MPZ_SWITCH_BITS = 1024


def _bits(x: Any) -> int:
    return x.bit_length()  # int and mpz alike, of |x|


def _charge(bits: int, python_int: bool) -> float:
    """:func:`entry_cost`, or, for big numbers left on Python ints (gmpy2 absent or refused), a
    charge that keeps the budget's wall time: CPython multiplies about 4x slower than GMP at these
    sizes and divides in quadratic time (measured: 3.7 s to divide 2 Mbit by 1 Mbit, GMP 0.03 s)."""
    if python_int and bits > _MPZ_SWITCH_BITS:
        return 1.0 + 4.0 * (bits / 64.0) ** _KARATSUBA + (bits / 64.0) ** 2 / 2.0
    return entry_cost(bits)


def leading_minors_positive(
    K: np.ndarray, *, use_gmpy2: bool | None = None, work_budget: float = WORK_BUDGET
) -> LeadingMinorResult:
    """Sylvester's test on an exactly symmetric integer matrix, by Bareiss.

    Fraction-free (Bareiss) elimination without pivoting: after step ``k``
    the pivot ``S[k, k]`` *is* the leading principal minor of order ``k + 1``
    (Sylvester's determinant identity), and every division is exact.  By
    symmetry only the upper triangle is updated.  The elimination stops at
    the first minor that is <= 0 and builds an exact integer witness from
    the frozen pivot rows by fraction-free back substitution (Cramer's rule
    guarantees the divisions are exact).

    Before each step its work is charged: the entries it updates times
    :func:`entry_cost` of the largest bit length in the active triangle
    (tracked row by row, so a row of huge numbers is seen before it is
    multiplied, not when it becomes the pivot row).  A step that would take
    the total past ``work_budget`` is not taken and the result is
    ``exhausted``: undecided, with every minor met so far positive.

    Parameters
    ----------
    K : numpy.ndarray
        Square, exactly symmetric object array of ints.
    use_gmpy2 : bool or None, keyword-only
        Force the integer type (``True``: GMP integers throughout, when
        gmpy2 is installed; ``False``: Python ints throughout).  By default
        Python ints are used until an integer of the active rows passes
        1024 bits, then GMP integers (when gmpy2 is installed).
    work_budget : float, keyword-only
        Most work units to spend (``math.inf``: no limit).  Without GMP
        integers, big numbers are charged more (see ``_charge``), so that
        the budget stands for about the same time.

    Returns
    -------
    LeadingMinorResult

    Examples
    --------
    >>> import numpy as np
    >>> r = leading_minors_positive(np.array([[1, 2], [2, 4]], dtype=object))
    >>> r.failed_order, r.witness
    (2, (-2, 1))
    >>> r = leading_minors_positive(np.array([[2, 1], [1, 2]], dtype=object), work_budget=0.5)
    >>> r.exhausted, r.failed_order, r.pivot_ratios
    (True, None, (2.0,))
    """
    n = K.shape[0]
    big = _MPZ if (HAVE_GMPY2 and use_gmpy2 is not False) else None
    switch_bits = -1 if use_gmpy2 else _MPZ_SWITCH_BITS  # -1: move to mpz before the first step
    on_mpz = False
    S = np.empty((n, n), dtype=object)
    for i in range(n):
        S[i, i:] = [int(x) for x in K[i, i:]]
    # row_bits[i]: largest bit length in the active part S[i, i:] of row i
    row_bits = [max(map(_bits, S[i, i:])) for i in range(n)]
    prev: Any = 1
    ratios: list[float] = []
    minors: list[int] = []
    max_bits = 0
    work = 0.0

    def result(failed: int | None, **more: Any) -> LeadingMinorResult:
        backend = "gmpy2" if on_mpz else "python-int"
        return LeadingMinorResult(failed, tuple(ratios), more.pop("witness", None), max_bits, backend,
                                  work=work, minors=tuple(minors), **more)

    for k in range(n):
        bits = max(row_bits[k:])
        if big is not None and not on_mpz and bits > switch_bits:
            for i in range(k, n):
                S[i, i:] = [big(x) for x in S[i, i:]]
            prev, on_mpz = big(prev), True
        p = S[k, k]
        max_bits = max(max_bits, int(p).bit_length())
        ratios.append(_ratio(p, prev))
        minors.append(int(p))
        if p <= 0:
            return result(k + 1, witness=_witness(S, k))
        updates = (n - k - 1) * (n - k) // 2
        if updates:
            cost = updates * _charge(bits, python_int=not on_mpz)
            if work + cost > work_budget:
                return result(None, exhausted=True, next_bits=bits)
            work += cost
        pivot_row = S[k]
        for i in range(k + 1, n):
            # a_ij <- (a_kk a_ij - a_ik a_kj) / a_{k-1,k-1}, exact division
            S[i, i:] = (p * S[i, i:] - pivot_row[i] * pivot_row[i:]) // prev
            row_bits[i] = max(map(_bits, S[i, i:]))
        prev = p
    return result(None)


def _witness(S: np.ndarray, k: int) -> tuple[int, ...]:
    """Integer ``x = (-z, minor_k, 0, ...)`` with ``z = minor_k * A_k^{-1} a``.

    Rows ``r < k`` of ``S`` hold the Bareiss rows frozen at their own step:
    an upper-triangular system row-equivalent to ``A_k y = a`` where ``a`` is
    column ``k`` above the diagonal.  Then
    ``x^T A x = minor_k^2 (a_kk - a^T A_k^{-1} a) = minor_k minor_{k+1}``.
    """
    n = S.shape[0]
    if k == 0:
        return tuple([1] + [0] * (n - 1))
    det_k = S[k - 1, k - 1]
    z: list[Any] = [0] * k
    for r in range(k - 1, -1, -1):
        acc = det_k * S[r, k]
        for c in range(r + 1, k):
            acc -= S[r, c] * z[c]
        q, rem = divmod(acc, S[r, r])
        if rem != 0:  # impossible by Cramer's rule; never hide it
            raise ArithmeticError("inexact division in fraction-free back substitution")
        z[r] = q
    x = [-int(v) for v in z] + [int(det_k)] + [0] * (n - k - 1)
    g = math.gcd(*x)
    return tuple(v // g for v in x)
