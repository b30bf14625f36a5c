"""Exact rational matrix arithmetic for rebuilding conditions.

Every float64 is a dyadic rational, so problem data and decision variables
can be taken at their exact values.  Conditions are rebuilt from them with
:class:`fractions.Fraction` entries (numpy object arrays), so the matrix that
verification proves definite is the mathematical condition at the stored
numbers, not a rounded evaluation of it.

Matrix products go through integer arithmetic (common denominators) because
that avoids a gcd per multiply-add, which dominates Fraction matmul.  A whole
condition is summed the same way (:class:`ScaledIntegers`): each term is an
integer matrix times one rational scale, the terms are brought to a common
scale with integer multipliers, and Fractions are made once per entry of the
result, not once per entry of every intermediate product (a 256 × 256
condition of five terms: 7 s before, see ``evaluate_exact``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction
from typing import Iterable, Sequence

import numpy as np

from lmi_design._rational import integer_matrix

__all__ = ["as_rational", "rational_matmul", "rational_identity", "rational_zeros", "to_float", "ScaledIntegers"]


def as_rational(values: object) -> np.ndarray:
    """Return an object array of :class:`Fraction` with the exact values of ``values``.

    Floats are converted exactly (``Fraction(0.1)`` is the binary value of 0.1).
    Non-finite entries raise ``ValueError``.

    Examples
    --------
    >>> as_rational([[0.5, 1]])
    array([[Fraction(1, 2), Fraction(1, 1)]], dtype=object)
    """
    array = np.asarray(values, dtype=object)
    if array.ndim == 0:
        array = array.reshape(1, 1)
    flat = [Fraction(v) for v in array.ravel()]  # exact for floats: Fraction(0.1) is the binary value
    return np.array(flat, dtype=object).reshape(array.shape)


def rational_zeros(rows: int, cols: int) -> np.ndarray:
    """An exact zero matrix of the given shape."""
    return np.full((rows, cols), Fraction(0), dtype=object)


def rational_identity(size: int) -> np.ndarray:
    """An exact identity matrix."""
    out = rational_zeros(size, size)
    for i in range(size):
        out[i, i] = Fraction(1)
    return out


def _common_denominator(matrix: np.ndarray) -> int:
    denominators: Iterable[int] = (entry.denominator for entry in matrix.ravel())
    return math.lcm(1, *denominators)


def rational_matmul(left: np.ndarray, right: np.ndarray) -> np.ndarray:
    """Exact product of two Fraction object matrices.

    Both factors are scaled to integer matrices by their common denominators,
    multiplied with Python integers, and the result divided once per entry.
    """
    if left.shape[1] != right.shape[0]:
        raise ValueError(f"inner dimensions differ: {left.shape} @ {right.shape}")
    d_left = _common_denominator(left)
    d_right = _common_denominator(right)
    int_left = np.array([int(v * d_left) for v in left.ravel()], dtype=object).reshape(left.shape)
    int_right = np.array([int(v * d_right) for v in right.ravel()], dtype=object).reshape(right.shape)
    product = int_left.dot(int_right)
    scale = d_left * d_right
    return np.array([Fraction(int(v), scale) for v in product.ravel()], dtype=object).reshape(product.shape)


def to_float(matrix: np.ndarray) -> np.ndarray:
    """Nearest float64 of each exact entry (for solvers and plots, never for proofs)."""
    return np.array([float(v) for v in np.asarray(matrix, dtype=object).ravel()], dtype=np.float64).reshape(
        np.shape(matrix)
    )


@dataclass(frozen=True)
class ScaledIntegers:
    """An exact rational matrix as ``scale · K``: ``K`` an object array of Python ints, ``scale`` a Fraction.

    Products and sums stay in integers; :meth:`to_fractions` makes the Fraction matrix once.

    Examples
    --------
    >>> a = ScaledIntegers.of(np.array([[0.5, 0.25]]))
    >>> b = ScaledIntegers.of(np.array([[Fraction(1, 3)], [3]], dtype=object))
    >>> (a @ b).to_fractions()
    array([[Fraction(11, 12)]], dtype=object)
    >>> ScaledIntegers.sum([a, a.scaled(Fraction(-1, 3))], (1, 2)).to_fractions()
    array([[Fraction(1, 3), Fraction(1, 6)]], dtype=object)
    """

    K: np.ndarray
    scale: Fraction

    @classmethod
    def of(cls, matrix: np.ndarray) -> "ScaledIntegers":
        """The exact value of a float64 array (its binary rationals) or of an object array of Fraction/int."""
        array = np.asarray(matrix)
        if array.dtype != np.float64:
            array = np.asarray(array, dtype=object)
        K, scale = integer_matrix(array)
        return cls(np.asarray(K, dtype=object).reshape(array.shape), Fraction(scale))

    def __matmul__(self, other: "ScaledIntegers") -> "ScaledIntegers":
        if self.K.shape[1] != other.K.shape[0]:
            raise ValueError(f"inner dimensions differ: {self.K.shape} @ {other.K.shape}")
        return ScaledIntegers(self.K.dot(other.K), self.scale * other.scale)

    @property
    def T(self) -> "ScaledIntegers":
        """The transpose."""
        return ScaledIntegers(self.K.T, self.scale)

    def scaled(self, factor: Fraction | int) -> "ScaledIntegers":
        """``factor · self`` (exact); a negative factor's sign goes into ``K``."""
        factor = Fraction(factor)
        if factor == 0:
            return ScaledIntegers(np.zeros(self.K.shape, dtype=object), Fraction(1))
        sign = -1 if factor < 0 else 1
        return ScaledIntegers(self.K * sign if sign < 0 else self.K, self.scale * abs(factor))

    @staticmethod
    def sum(parts: Sequence["ScaledIntegers"], shape: tuple[int, int]) -> "ScaledIntegers":
        """The exact sum, on the common scale ``gcd(numerators) / lcm(denominators)``."""
        if not parts:
            return ScaledIntegers(np.zeros(shape, dtype=object), Fraction(1))
        numerator = math.gcd(*(p.scale.numerator for p in parts))
        denominator = math.lcm(*(p.scale.denominator for p in parts))
        common = Fraction(numerator, denominator)
        total = np.zeros(shape, dtype=object)
        for part in parts:
            multiplier = part.scale / common  # an integer by the choice of ``common``
            total = total + (part.K * int(multiplier) if multiplier != 1 else part.K)
        return ScaledIntegers(total, common)

    def to_fractions(self) -> np.ndarray:
        """The Fraction object array ``scale · K``."""
        p, q = self.scale.numerator, self.scale.denominator
        flat = [Fraction(int(k) * p, q) for k in self.K.ravel()]
        return np.array(flat, dtype=object).reshape(self.K.shape)
