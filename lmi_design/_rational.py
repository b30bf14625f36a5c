"""Exact conversions between floats, rationals and integers (private).

Everything here is exact: floats are read as the binary rationals they are,
rational matrices are scaled to integer matrices, and every conversion back to
float states its rounding direction.  Nothing in this module trusts floating
point arithmetic.  The tiers of :mod:`lmi_design.definiteness` build on it:
the exact tier (:mod:`lmi_design._exact_ldl`) works on the integer forms, and
the verified Cholesky (:mod:`lmi_design._verified_cholesky`), the one place
that does trust floating point, uses the directed roundings and the constants
u and eta of its theorem.

Examples
--------
>>> from fractions import Fraction
>>> float_down(Fraction(1, 3)) <= Fraction(1, 3) <= float_up(Fraction(1, 3))
True
>>> import numpy as np
>>> K, scale = integer_matrix(np.array([[0.5, 0.25], [0.25, 3.0]]))
>>> K.tolist(), scale
([[2, 1], [1, 12]], Fraction(1, 4))
"""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np

__all__ = [
    "UNIT_ROUNDOFF",
    "ETA",
    "nearest",
    "float_down",
    "float_up",
    "integer_matrix",
    "integer_vector",
    "quadratic_form",
    "exponent_spread",
    "describe",
]

#: Unit roundoff of binary64 with rounding to nearest, u = 2^-53.
UNIT_ROUNDOFF = Fraction(1, 2**53)
#: Underflow constant of binary64, eta = 2^-1075 (half the smallest subnormal);
#: |fl(x) - x| <= eta whenever fl(x) is subnormal.
ETA = Fraction(1, 2**1075)

_MAX_FLOAT = Fraction(np.finfo(np.float64).max)


def nearest(q: Fraction | int) -> float:
    """Round ``q`` to the nearest float (CPython's int true division is
    correctly rounded); overflow becomes a signed infinity.

    Examples
    --------
    >>> from fractions import Fraction
    >>> nearest(Fraction(1, 10)), nearest(10**400), nearest(-(10**400))
    (0.1, inf, -inf)
    """
    try:
        return q.numerator / q.denominator
    except OverflowError:
        return math.inf if q > 0 else -math.inf


def float_down(q: Fraction | int) -> float:
    """The largest float ``f`` with ``f <= q`` (``-inf`` below the range).

    Parameters
    ----------
    q : fractions.Fraction or int
        Exact rational.

    Returns
    -------
    float
        ``f <= q`` exactly, and no float lies strictly between ``f`` and ``q``.

    Examples
    --------
    >>> from fractions import Fraction
    >>> float_down(Fraction(1, 10)) < 0.1   # 0.1 itself lies above 1/10
    True
    >>> float_down(Fraction(1, 2))
    0.5
    """
    q = Fraction(q)
    if q > _MAX_FLOAT:
        return float(np.finfo(np.float64).max)
    f = nearest(q)
    if math.isinf(f):
        return f
    if Fraction(f) > q:
        f = math.nextafter(f, -math.inf)
    return f


def float_up(q: Fraction | int) -> float:
    """The smallest float ``f`` with ``f >= q`` (``inf`` above the range).

    Examples
    --------
    >>> from fractions import Fraction
    >>> float_up(Fraction(1, 10))   # 0.1 is the float just above 1/10
    0.1
    >>> float_up(Fraction(-1, 10)) > -0.1
    True
    """
    return -float_down(-Fraction(q))


def _float_parts(a: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Split finite float64 entries as ``a = m * 2**e`` with odd int64 ``m``
    (or ``m = 0``).  Exact: ``frexp`` and the scaling by 2^53 lose nothing."""
    mant, ex = np.frexp(a)
    m = (mant * 2.0**53).astype(np.int64)  # |m| < 2^53, exact
    e = ex.astype(np.int64) - 53
    # Strip trailing zero bits so that simple numbers (1, 0.5, ...) stay small
    # integers; m & -m isolates the lowest set bit, a power of two whose log2
    # is exact in float64.
    nz = m != 0
    low = np.where(nz, m & -m, 1)
    tz = np.round(np.log2(low.astype(np.float64))).astype(np.int64)
    m = np.where(nz, m >> tz, 0)
    e = np.where(nz, e + tz, 0)
    return m, e


def _floats_to_integers(a: np.ndarray) -> tuple[np.ndarray, Fraction]:
    """Exact integer form of a float64 array: ``a == scale * K``."""
    m, e = _float_parts(a)
    nz = m != 0
    if not nz.any():
        return np.zeros(a.shape, dtype=object), Fraction(1)
    emin = int(e[nz].min())
    shift = np.where(nz, e - emin, 0)
    K = m.astype(object) << shift.astype(object)
    return K, (Fraction(2) ** emin)


def _rationals_to_integers(a: np.ndarray) -> tuple[np.ndarray, Fraction]:
    """Exact integer form of an object array of Fraction/int: ``a == scale*K``."""
    flat = a.ravel()
    den = math.lcm(*[int(x.denominator) for x in flat]) if flat.size else 1
    K = np.empty(a.shape, dtype=object)
    K.ravel()[:] = [int(x.numerator) * (den // int(x.denominator)) for x in flat]
    return K, Fraction(1, den)


def integer_matrix(a: np.ndarray) -> tuple[np.ndarray, Fraction]:
    """Exact integer form ``a == scale * K`` of a float64 or rational array.

    Parameters
    ----------
    a : numpy.ndarray
        float64 (finite) or object array of ``Fraction``/``int``.

    Returns
    -------
    K : numpy.ndarray
        Object array of Python ints.
    scale : fractions.Fraction
        Positive scale factor.

    Examples
    --------
    >>> from fractions import Fraction
    >>> import numpy as np
    >>> K, s = integer_matrix(np.array([[Fraction(1, 2), 1], [1, Fraction(2, 3)]], dtype=object))
    >>> K.tolist(), s
    ([[3, 6], [6, 4]], Fraction(1, 6))
    """
    if a.dtype == np.float64:
        return _floats_to_integers(a)
    return _rationals_to_integers(a)


def integer_vector(v: np.ndarray) -> tuple[np.ndarray, Fraction]:
    """Exact integer form of a float64 vector (see :func:`integer_matrix`)."""
    return _floats_to_integers(np.asarray(v, dtype=np.float64))


def quadratic_form(K: np.ndarray, x: np.ndarray) -> int:
    """Exact ``x^T K x`` for an integer matrix and an integer vector.

    Examples
    --------
    >>> import numpy as np
    >>> K = np.array([[2, -1], [-1, 2]], dtype=object)
    >>> quadratic_form(K, np.array([1, 1], dtype=object))
    2
    """
    y = K.dot(x)
    return int(x.dot(y))


def exponent_spread(K: np.ndarray) -> float:
    """The binary exponent spread ``log2(max |x| / min |x|)`` over the nonzero entries of ``K``.

    It is what makes exact elimination expensive: the integer form of a matrix whose entries span
    ``S`` binary orders of magnitude has entries of ``S + 53`` bits (float input), and the minors
    of order ``k`` have about ``k`` times as many.  A scale common to all entries cancels, so the
    spread of ``A`` and of its integer form ``K`` (``A = s·K``) are the same number.

    Parameters
    ----------
    K : numpy.ndarray
        float64 array, or object array of ``int`` (including ``gmpy2.mpz``) / ``Fraction``.

    Returns
    -------
    float
        ``0.0`` when fewer than two distinct nonzero magnitudes exist.  ``math.log2`` of a Python
        int is accurate to a few ulps at any size, which is far finer than any limit compared with.

    Examples
    --------
    >>> import numpy as np
    >>> exponent_spread(np.array([[1.0, 0.0], [0.0, 2.0**-40]]))
    40.0
    >>> from fractions import Fraction
    >>> exponent_spread(np.array([Fraction(1, 8), 4, 0], dtype=object))
    5.0
    """
    flat = np.asarray(K).ravel()
    if flat.dtype == np.float64:
        nonzero = np.abs(flat[flat != 0])
        if nonzero.size == 0:
            return 0.0
        return float(np.log2(nonzero.max()) - np.log2(nonzero.min()))
    logs = [_log2_abs(x) for x in flat if x != 0]
    return max(logs) - min(logs) if logs else 0.0


def _log2_abs(x: object) -> float:
    if isinstance(x, Fraction):
        return math.log2(abs(x.numerator)) - math.log2(x.denominator)
    return math.log2(abs(int(x)))


def _decimal_exponent(a: Fraction) -> int:
    """``floor(log10(a))`` for ``a > 0``, exactly (a float estimate corrected by exact comparisons)."""
    e = math.floor((math.log2(a.numerator) - math.log2(a.denominator)) * math.log10(2))
    while a >= Fraction(10) ** (e + 1):
        e += 1
    while a < Fraction(10) ** e:
        e -= 1
    return e


def describe(q: Fraction | int, digits: int = 3) -> str:
    """``q`` in scientific notation with ``digits`` significant digits, also beyond float64's range.

    Messages print exact numbers through this: a pivot of ``-3·10^400`` overflows a float, and
    ``f"{float:.3g}"`` would print ``-inf`` — a wrong size and, for ``0 < |q| < 5e-324``, ``0`` with
    the sign lost.  Numbers inside the float range print as ``f"{x:.{digits}g}"`` does; the others
    are rounded exactly (half to even on the last digit).

    Examples
    --------
    >>> from fractions import Fraction
    >>> describe(Fraction(-13, 10) * 10**370), describe(Fraction(1, 3) * Fraction(1, 10**400))
    ('-1.3e+370', '3.33e-401')
    >>> describe(Fraction(-1, 2)), describe(0)
    ('-0.5', '0')
    """
    q = Fraction(q)
    if q == 0:
        return "0"
    f = nearest(q)
    if math.isfinite(f) and f != 0 and abs(q) >= Fraction(2.0**-1022):  # a normal float: the usual form
        return f"{f:.{digits}g}"
    a = abs(q)
    e = _decimal_exponent(a)
    mantissa = round(a * Fraction(10) ** (digits - 1 - e))
    if mantissa >= 10**digits:  # rounding carried into a new digit (9.995 -> 10.0)
        mantissa //= 10
        e += 1
    text = str(mantissa).rstrip("0") or "0"
    body = text[0] + ("." + text[1:] if len(text) > 1 else "")
    return f"{'-' if q < 0 else ''}{body}e{e:+03d}"
