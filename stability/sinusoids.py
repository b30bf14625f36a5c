"""Sums of sinusoids: moving bounds, disturbances and reference trajectories with exact derivatives.

``f(t) = constant + Σ_k a_k · {sin, cos}(ω_k t)``, with guaranteed extremes ``constant ± Σ|a_k|``
(so a validation that uses them cannot miss a crossing). wu2025's bounds, disturbances and leader
and li2025's disturbances are of this form.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from stability._checks import finite_number
from stability.errors import SpecError

__all__ = ["SinusoidSum", "SinusoidBank"]

_KINDS = ("sin", "cos")


@dataclass(frozen=True)
class SinusoidSum:
    """``f(t) = constant + Σ_k a_k · {sin, cos}(ω_k t)``, with exact derivatives.

    Parameters
    ----------
    constant : float
    terms : tuple of (amplitude, kind, frequency)
        ``kind`` is ``"sin"`` or ``"cos"``; ``frequency`` ``ω`` in rad/s.

    Examples
    --------
    wu2025 §4's lower bound of ``φ``, ``ℓ = −(1.7 − 0.3 cos(πt/3))``:

    >>> lower = SinusoidSum(-1.7, ((0.3, "cos", math.pi / 3),))
    >>> round(float(lower(0.0)), 6), round(float(lower.derivative(1.5)), 6), lower.maximum()
    (-1.4, -0.314159, -1.4)
    >>> SinusoidSum.from_dict({"constant": 0.0, "terms": [[0.4, "tan", 2.0]]})
    Traceback (most recent call last):
    ...
    stability.errors.SpecError: terms[0].kind: expected 'sin' or 'cos', got 'tan'
    """

    constant: float
    terms: tuple[tuple[float, str, float], ...] = ()

    def __post_init__(self) -> None:
        object.__setattr__(self, "constant", finite_number(self.constant, "constant"))
        if isinstance(self.terms, (str, bytes)) or not isinstance(self.terms, (tuple, list)):
            raise SpecError("terms", f"expected a list of [amplitude, kind, frequency], got {self.terms!r}")
        terms = []
        for k, term in enumerate(self.terms):
            if isinstance(term, (str, bytes)) or not isinstance(term, (tuple, list)) or len(term) != 3:
                raise SpecError(f"terms[{k}]", f"expected [amplitude, kind, frequency], got {term!r}")
            amplitude, kind, frequency = term
            if kind not in _KINDS:
                raise SpecError(f"terms[{k}].kind", f"expected 'sin' or 'cos', got {kind!r}")
            terms.append((finite_number(amplitude, f"terms[{k}].amplitude"), kind,
                          finite_number(frequency, f"terms[{k}].frequency")))
        object.__setattr__(self, "terms", tuple(terms))

    def __call__(self, t: ArrayLike) -> np.ndarray:
        """``f(t)``, elementwise."""
        return self.derivative(t, 0)

    def derivative(self, t: ArrayLike, k: int = 1) -> np.ndarray:
        """``f^{(k)}(t)``, elementwise (``k ≥ 0``)."""
        t = np.asarray(t, dtype=float)
        value = np.full(t.shape, self.constant if k == 0 else 0.0)
        for amplitude, kind, frequency in self.terms:
            # d^k sin(ωt) = ω^k sin(ωt + kπ/2); cos likewise
            phase = frequency * t + k * math.pi / 2
            value = value + amplitude * frequency ** k * (np.sin(phase) if kind == "sin" else np.cos(phase))
        return value

    def at_zero(self) -> float:
        """``f(0) = constant + Σ_cos a_k`` (the sine terms vanish), without evaluating a trigonometric function.

        IEEE additions in the order of the terms, so the same float on every platform and equal to
        ``f(0.0)`` (whose ``cos 0 = 1``, ``sin 0 = 0``, ``ω⁰ = 1`` are exact in a correct libm, but go
        through numpy's and libm's trigonometric code): a number a certificate states exactly may
        use it (wu2025's ``ı``, from the bounds at ``t = 0``).

        Examples
        --------
        >>> f = SinusoidSum(-1.7, ((0.3, "cos", math.pi / 3), (0.2, "sin", 2.0), (-0.1, "cos", 5.0)))
        >>> f.at_zero(), f.at_zero() == float(f(0.0))
        (-1.5, True)
        """
        value = self.constant
        for amplitude, kind, _ in self.terms:
            if kind == "cos":
                value = value + amplitude
        return value

    def minimum(self) -> float:
        """A guaranteed lower bound of ``f`` over all ``t``: ``constant − Σ|a_k|`` (exact for one term)."""
        return self.constant - self._swing()

    def maximum(self) -> float:
        """A guaranteed upper bound of ``f`` over all ``t``: ``constant + Σ|a_k|``."""
        return self.constant + self._swing()

    def _swing(self) -> float:
        return float(sum(abs(a) for a, _, _ in self.terms))

    @classmethod
    def from_dict(cls, data: Any) -> SinusoidSum:
        """From ``{"constant": c, "terms": [[a, "sin"|"cos", ω], ...]}`` or a plain number."""
        if isinstance(data, (int, float)) and not isinstance(data, bool):
            return cls(float(data))
        if not isinstance(data, dict):
            raise SpecError("constant", f"expected a number or {{constant, terms}}, got {data!r}")
        unknown = set(data) - {"constant", "terms"}
        if unknown:
            raise SpecError(sorted(unknown)[0], "unknown key (expected 'constant' and 'terms')")
        terms = data.get("terms", ())
        if isinstance(terms, (str, bytes)) or not isinstance(terms, (list, tuple)):
            raise SpecError("terms", f"expected a list of [amplitude, kind, frequency], got {terms!r}")
        return cls(data.get("constant", 0.0), tuple(tuple(t) if isinstance(t, list) else t for t in terms))

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form (inverse of :meth:`from_dict`)."""
        return {"constant": self.constant, "terms": [list(t) for t in self.terms]}


class SinusoidBank:
    """Many :class:`SinusoidSum` evaluated in one vectorised call (a simulation's disturbances, per step).

    Parameters
    ----------
    sums : nested sequence of SinusoidSum
        Any shape (e.g. N × 2); :meth:`__call__` returns an array of that shape.

    Examples
    --------
    >>> bank = SinusoidBank([[SinusoidSum(1.0), SinusoidSum(0.0, ((2.0, "sin", 1.0),))]])
    >>> bank(math.pi / 2).tolist(), bank.shape
    ([[1.0, 2.0]], (1, 2))
    """

    def __init__(self, sums: Any) -> None:
        flat = np.asarray(sums, dtype=object)
        self.shape = flat.shape
        items = list(flat.ravel())
        if not all(isinstance(f, SinusoidSum) for f in items):
            raise SpecError("sums", "expected SinusoidSum entries")
        self._constant = np.array([f.constant for f in items])
        self._owner = np.array([k for k, f in enumerate(items) for _ in f.terms], dtype=int)
        self._amplitude = np.array([a for f in items for a, _, _ in f.terms])
        self._frequency = np.array([w for f in items for _, _, w in f.terms])
        self._phase = np.array([0.0 if kind == "sin" else math.pi / 2 for f in items for _, kind, _ in f.terms])

    def __call__(self, t: float) -> np.ndarray:
        """Every ``f(t)``, in the shape of ``sums``."""
        value = self._constant.copy()
        if self._owner.size:
            np.add.at(value, self._owner, self._amplitude * np.sin(self._frequency * t + self._phase))
        return value.reshape(self.shape)
