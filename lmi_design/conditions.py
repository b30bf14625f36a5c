"""Matrix conditions as exact, solver-independent data.

A condition is a symmetric matrix that is affine in the decision variables,

.. math:: M(X) = \\sum_t \\operatorname{He}_t(L_t X_t R_t^T), \\qquad
   \\operatorname{He}(Z) = Z + Z^T,

required to be negative (``M ≺ 0``) or positive (``M ≻ 0``) definite.  The
numeric factors ``L_t``, ``R_t`` are exact rationals computed from the
problem data, so the same description feeds the solver (in float64) and the
verifier (in exact arithmetic).  Symmetry is structural: a term without
``He`` must have ``L_t = R_t`` and a symmetric or scalar variable, and that is
checked exactly when the term is created.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from fractions import Fraction
from typing import Literal, Mapping

import numpy as np

from lmi_design._exact import ScaledIntegers, as_rational, to_float
from stability._checks import real_array

__all__ = [
    "Variable", "Term", "MatrixCondition", "ConditionSet", "evaluate_exact", "evaluate_float", "evaluate_enclosure",
]

VariableKind = Literal["symmetric", "full", "scalar"]


@dataclass(frozen=True)
class Variable:
    """A decision variable.

    Parameters
    ----------
    name : str
        Name used in the certificate's ``decision`` field (e.g. ``"P"``).
    rows, cols : int
        Shape; a ``"scalar"`` variable is 1×1 and multiplies ``L Rᵀ``.
    kind : {"symmetric", "full", "scalar"}
        Structure of the variable.

    Examples
    --------
    >>> Variable("P", 2, 2, "symmetric").n_scalars
    3
    """

    name: str
    rows: int
    cols: int
    kind: VariableKind

    def __post_init__(self) -> None:
        if self.kind not in ("symmetric", "full", "scalar"):
            raise ValueError(f"variable {self.name}: kind must be symmetric, full or scalar, got {self.kind!r}")
        if self.kind == "scalar" and (self.rows, self.cols) != (1, 1):
            raise ValueError(f"variable {self.name}: a scalar is 1×1, got {self.rows}×{self.cols}")
        if self.kind == "symmetric" and self.rows != self.cols:
            raise ValueError(f"variable {self.name}: symmetric must be square, got {self.rows}×{self.cols}")
        if self.rows < 1 or self.cols < 1:
            raise ValueError(f"variable {self.name}: shape must be positive, got {self.rows}×{self.cols}")

    @property
    def n_scalars(self) -> int:
        """Number of free scalar entries."""
        if self.kind == "symmetric":
            return self.rows * (self.rows + 1) // 2
        return self.rows * self.cols

    def check_value(self, value: np.ndarray) -> np.ndarray:
        """Return ``value`` as a float64 array after checking shape, finiteness and symmetry.

        Raises
        ------
        ValueError
            With expected vs actual shape, the first non-finite entry, or the
            first asymmetric pair.
        """
        array = np.asarray(value, dtype=np.float64)
        if array.ndim == 0 and self.kind == "scalar":
            array = array.reshape(1, 1)
        if array.shape != (self.rows, self.cols):
            raise ValueError(
                f"variable {self.name}: expected shape ({self.rows}, {self.cols}), got {array.shape}"
            )
        if not np.all(np.isfinite(array)):
            index = tuple(int(i) for i in np.argwhere(~np.isfinite(array))[0])
            raise ValueError(f"variable {self.name}: expected finite entries, {self.name}{list(index)} = {array[index]}")
        if self.kind == "symmetric" and not np.array_equal(array, array.T):
            i, j = (int(k) for k in np.argwhere(array != array.T)[0])
            raise ValueError(
                f"variable {self.name}: expected exact symmetry, {self.name}[{i},{j}]={array[i, j]!r} "
                f"but {self.name}[{j},{i}]={array[j, i]!r}"
            )
        return array


def _factor(value: object) -> np.ndarray:
    """A read-only float64 or exact (Fraction object) 2-D array, whichever ``value`` is."""
    array = np.asarray(value)
    if array.dtype == object:
        # The LKF builder hands over Fraction arrays already: checking is much cheaper than rebuilding.
        if not all(type(entry) is Fraction for entry in array.ravel()):
            array = as_rational(array)
        elif array.flags.writeable:
            array = array.copy()
    else:
        array = np.array(value, dtype=np.float64)
        if not np.all(np.isfinite(array)):
            raise ValueError("expected finite factor entries, found NaN or inf")
    if array.ndim == 0:
        array = array.reshape(1, 1)
    array.setflags(write=False)
    return array


def _factors_equal(left: np.ndarray, right: np.ndarray) -> bool:
    if left.shape != right.shape:
        return False
    if left is right:
        return True
    if left.dtype != object and right.dtype != object:
        return bool(np.array_equal(left, right))  # equal floats are equal rationals
    # Fraction == float compares exact values, so mixed arrays compare exactly too
    return bool(np.all(left == right))


class Term:
    """One term ``He(L X Rᵀ)`` (or ``L X Lᵀ``) of a condition.

    Parameters
    ----------
    variable : str or None
        Variable name; ``None`` for a constant term ``L Rᵀ``.
    left, right : array_like
        Exact factors: a float64 array stands for the exact binary value of each entry, an object
        array of :class:`fractions.Fraction` (or ints) for itself.  ``left`` is ``size × r`` and
        ``right`` is ``size × c`` for an ``r × c`` variable.  For a scalar variable they may have any
        common width.
    hermitian : bool
        Add the transpose (``He``).  Without it ``left`` must equal ``right``.
    scale : Fraction or int
        Exact scalar factor ``c`` of the term, ``c·L X Rᵀ``; it carries the
        sign of terms such as ``−x(t−h)ᵀ S x(t−h)``.

    Notes
    -----
    The attributes ``left`` and ``right`` are the exact :class:`~fractions.Fraction` matrices. They
    are converted on first use and cached: a solver only needs :meth:`float_factors`, and the
    conversion of float factors to rationals was most of the time of building a large LMI that is
    solved several times (alternating synthesis) but verified once.

    Examples
    --------
    >>> term = Term("P", [[1.0, 0.0]], [[0.5, 0.0]], hermitian=True)
    >>> term.left
    array([[Fraction(1, 1), Fraction(0, 1)]], dtype=object)
    >>> term.float_factors()[1]
    array([[0.5, 0. ]])
    """

    __slots__ = ("variable", "hermitian", "scale", "_left", "_right", "_exact", "_left_float", "_right_float",
                 "__weakref__")

    def __init__(self, variable: str | None, left: object, right: object, hermitian: bool = False,
                 scale: Fraction | int = Fraction(1)) -> None:
        left_array, right_array = _factor(left), _factor(right)
        set_attribute = object.__setattr__
        set_attribute(self, "variable", variable)
        set_attribute(self, "hermitian", bool(hermitian))
        set_attribute(self, "scale", Fraction(scale))
        set_attribute(self, "_left", left_array)
        set_attribute(self, "_right", right_array)
        set_attribute(self, "_exact", None)
        if left_array.ndim != 2 or right_array.ndim != 2 or left_array.shape[0] != right_array.shape[0]:
            raise ValueError(
                f"term on {variable}: factor shapes {left_array.shape} and {right_array.shape} do not match")
        if not self.hermitian and not _factors_equal(left_array, right_array):
            raise ValueError(
                f"term on {variable}: without He the term L X Rᵀ is symmetric only for L = R; "
                "pass hermitian=True or equal factors"
            )
        # float64 copies for the solver side, computed once (rounded, never used in proofs)
        left_float = left_array if left_array.dtype != object else to_float(left_array)
        set_attribute(self, "_left_float", left_float * float(self.scale) if self.scale != 1 else left_float)
        set_attribute(self, "_right_float", right_array if right_array.dtype != object else to_float(right_array))

    def __setattr__(self, name: str, value: object) -> None:
        raise AttributeError(f"Term is immutable: cannot set {name!r}")

    def __repr__(self) -> str:
        return (f"Term({self.variable!r}, left {self._left.shape}, right {self._right.shape}, "
                f"hermitian={self.hermitian}, scale={self.scale})")

    def _exact_factors(self) -> tuple[np.ndarray, np.ndarray]:
        if self._exact is None:
            object.__setattr__(self, "_exact", (as_rational(self._left), as_rational(self._right)))
        return self._exact

    @property
    def left(self) -> np.ndarray:
        """``L`` as an exact Fraction matrix."""
        return self._exact_factors()[0]

    @property
    def right(self) -> np.ndarray:
        """``R`` as an exact Fraction matrix."""
        return self._exact_factors()[1]

    @property
    def shape(self) -> tuple[tuple[int, int], tuple[int, int]]:
        """Shapes of ``(L, R)`` (without converting them)."""
        return self._left.shape, self._right.shape

    def stored_factors(self) -> tuple[np.ndarray, np.ndarray]:
        """``(L, R)`` as given: float64 arrays (exact binary values) or Fraction arrays, unconverted."""
        return self._left, self._right

    def float_factors(self) -> tuple[np.ndarray, np.ndarray]:
        """``(c·L, R)`` rounded to float64, for solvers and diagnostics (never for proofs)."""
        return self._left_float, self._right_float


@dataclass(frozen=True)
class MatrixCondition:
    """A named definiteness condition ``M ≺ 0`` (negative) or ``M ≻ 0`` (positive).

    Parameters
    ----------
    name : str
        Short identifier, e.g. ``"Phi"`` or ``"P>0"``.
    size : int
        Dimension of ``M``.
    terms : tuple of Term
        The affine description of ``M``.
    sense : {"negative", "positive"}
        Which definiteness is required.
    meaning : str
        What the condition proves and where it comes from (equation, lemma).
    """

    name: str
    size: int
    terms: tuple[Term, ...]
    sense: Literal["negative", "positive"]
    meaning: str = ""

    def __post_init__(self) -> None:
        if self.sense not in ("negative", "positive"):
            raise ValueError(f"condition {self.name}: sense must be negative or positive, got {self.sense!r}")
        for term in self.terms:
            if term.shape[0][0] != self.size:
                raise ValueError(
                    f"condition {self.name}: expected terms with {self.size} rows, got {term.shape[0][0]}"
                )


@dataclass(frozen=True)
class ConditionSet:
    """The complete set of conditions of one design, with its variables."""

    variables: tuple[Variable, ...]
    conditions: tuple[MatrixCondition, ...]
    notes: tuple[str, ...] = field(default=())

    def __post_init__(self) -> None:
        names = [v.name for v in self.variables]
        if len(set(names)) != len(names):
            raise ValueError(f"duplicate variable names in {names}")
        known = dict(zip(names, self.variables))
        for condition in self.conditions:
            for term in condition.terms:
                if term.variable is None:
                    continue
                if term.variable not in known:
                    raise ValueError(f"condition {condition.name}: unknown variable {term.variable!r}")
                variable = known[term.variable]
                if variable.kind != "scalar" and (
                    term.shape[0][1] != variable.rows or term.shape[1][1] != variable.cols
                ):
                    raise ValueError(
                        f"condition {condition.name}: {term.variable} is {variable.rows}×{variable.cols}, "
                        f"factors have widths {term.shape[0][1]} and {term.shape[1][1]}"
                    )
                if not term.hermitian and variable.kind == "full":
                    raise ValueError(f"condition {condition.name}: a full variable needs a He term")

    def variable(self, name: str) -> Variable:
        """Return the variable called ``name``."""
        for candidate in self.variables:
            if candidate.name == name:
                return candidate
        raise KeyError(name)

    def check_values(self, values: Mapping[str, object]) -> dict[str, np.ndarray]:
        """Validate a complete assignment of the variables (shape, finiteness, symmetry).

        Stored values (numbers, lists of rows) are read strictly: a boolean or a string is refused,
        not coerced by numpy, naming ``decision.<name>[i][j]``.
        """
        missing = [v.name for v in self.variables if v.name not in values]
        if missing:
            raise ValueError(f"decision variables missing: {missing}")
        extra = sorted(set(values) - {v.name for v in self.variables})
        if extra:
            raise ValueError(f"unknown decision variables: {extra}")
        return {v.name: v.check_value(_strict_value(values[v.name], v.name)) for v in self.variables}


def _strict_value(value: object, name: str) -> np.ndarray:
    """A decision value as float64, refusing what numpy would coerce (``true``, ``"0.5"``, ``null``)."""
    if isinstance(value, np.ndarray) and value.dtype.kind in "fiu":
        return np.asarray(value, dtype=np.float64)
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        return np.asarray(float(value))
    return real_array(value, f"decision.{name}", (None, None))


def _term_value(term: Term, value: np.ndarray | None) -> np.ndarray:
    """The float64 evaluation of one term (solvers and diagnostics only)."""
    # A 1×1 value multiplies L Rᵀ: that is a scalar variable times any pair
    # of factors, and equals L X Rᵀ when the factors have width one.
    left, right = term.float_factors()
    if value is None:
        core = left @ right.T
    elif value.shape == (1, 1):
        core = float(value[0, 0]) * (left @ right.T)
    else:
        core = left @ value @ right.T
    return core + core.T if term.hermitian else core


def _term_exact(term: Term, value: np.ndarray | None) -> ScaledIntegers:
    """One term exactly, as an integer matrix times a rational scale (no Fraction per product entry)."""
    stored_left, stored_right = term.stored_factors()
    left, right = ScaledIntegers.of(stored_left), ScaledIntegers.of(stored_right)
    if value is None or value.shape == (1, 1):
        core = left @ right.T
        if value is not None:
            core = core.scaled(Fraction(float(value[0, 0])))
    else:
        core = (left @ ScaledIntegers.of(value)) @ right.T
    if term.scale != 1:
        core = core.scaled(term.scale)
    return ScaledIntegers(core.K + core.K.T, core.scale) if term.hermitian else core


def _values_of(condition: MatrixCondition, values: Mapping[str, np.ndarray]) -> list[np.ndarray | None]:
    out: list[np.ndarray | None] = []
    for term in condition.terms:
        value = None if term.variable is None else np.asarray(values[term.variable], dtype=np.float64)
        if value is not None and value.ndim == 0:
            value = value.reshape(1, 1)
        out.append(value)
    return out


def _evaluate(condition: MatrixCondition, values: Mapping[str, np.ndarray], *, exact: bool) -> np.ndarray:
    pairs = zip(condition.terms, _values_of(condition, values))
    if exact:
        parts = [_term_exact(term, value) for term, value in pairs]
        return ScaledIntegers.sum(parts, (condition.size, condition.size)).to_fractions()
    total = np.zeros((condition.size, condition.size))
    for term, value in pairs:
        total = total + _term_value(term, value)
    return total


def evaluate_exact(condition: MatrixCondition, values: Mapping[str, np.ndarray]) -> np.ndarray:
    """The condition matrix at ``values``, exactly (object array of Fraction).

    The float64 values are taken at their exact binary value; the result is
    exactly symmetric by construction.
    """
    return _evaluate(condition, values, exact=True)


def evaluate_float(condition: MatrixCondition, values: Mapping[str, np.ndarray]) -> np.ndarray:
    """The condition matrix at ``values`` in float64, symmetrised (for diagnostics only)."""
    matrix = _evaluate(condition, values, exact=False)
    return (matrix + matrix.T) / 2


def evaluate_enclosure(condition: MatrixCondition, values: Mapping[str, np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """The condition matrix at ``values`` in float64, with a rigorous entrywise error bound.

    Parameters
    ----------
    condition : MatrixCondition
    values : mapping of str to numpy.ndarray
        Float64 values of the variables (read as exact binary rationals).

    Returns
    -------
    M_float : numpy.ndarray
        Float64 evaluation (not necessarily exactly symmetric).
    Delta : numpy.ndarray
        Nonnegative float64 matrix with ``|M_exact − M_float| <= Delta``
        entrywise, ``M_exact = evaluate_exact(condition, values)``; ``+inf``
        where nothing can be bounded (overflow, or a float environment that is
        not round-to-nearest).  The a-priori error analysis is in
        :mod:`lmi_design._enclosure` and ``docs/verification.md``.

    Examples
    --------
    >>> from fractions import Fraction
    >>> c = MatrixCondition("x", 2, (Term("P", [[Fraction(1, 3), 0], [0, 1]],
    ...                                    [[Fraction(1, 3), 0], [0, 1]]),), "positive")
    >>> P = np.array([[1.0, 0.5], [0.5, 2.0]])
    >>> M, Delta = evaluate_enclosure(c, {"P": P})
    >>> exact = evaluate_exact(c, {"P": P})
    >>> bool(all(abs(exact[i, j] - Fraction(M[i, j])) <= Fraction(Delta[i, j])
    ...          for i in range(2) for j in range(2)))
    True
    """
    from lmi_design._enclosure import enclose

    return enclose(condition.terms, condition.size, values)
