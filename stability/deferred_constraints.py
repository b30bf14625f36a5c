r"""Deferred, asymmetric, time-varying state constraints: wu2025's shifting function and transformation.

wu2025 (C. Wu et al., Drones 2025, 9, 591, §3.1) keeps a state ``L`` inside
``−C̲(t) < L < C̄(t)`` (``C̲, C̄ > 0``) from a time ``T*`` on, even when ``L(0)`` is outside. Two pieces:

* the **shifting function** (10), :class:`ShiftingFunction`:

  .. math:: \hbar(t) = 1 - (1 - \imath)\Bigl(\frac{T^* - t}{T^*}\Bigr)^{n+2}\ (t < T^*), \qquad
            \hbar(t) = 1\ (t \ge T^*),

  with ``ħ(0) = ı``, increasing, ``C^{n+1}`` (its first ``n + 1`` derivatives vanish at ``T*`` from
  the left), and ``0 < ı < min{1, C̲(0)/|L(0)|, C̄(0)/|L(0)|}`` (:func:`iota_limit`), so that the
  shifted state ``s = ħ L`` starts inside the bounds;
* the **uniform nonlinear transformation** (12), :func:`constraint_transform`:

  .. math:: S = \frac{\bar C\,\underline C\,s}{(\bar C - s)(\underline C + s)},

  finite exactly while ``−C̲ < s < C̄`` and unbounded as ``s`` approaches either bound. A bounded
  ``S`` therefore keeps ``s`` inside, and ``s = L`` after ``T*``. Its derivative (14) is
  ``Ṡ = γ + γ̄·ṡ`` with ``γ̄ = ∂S/∂s`` (:func:`constraint_transform_gradient`) and ``γ`` the part due to the moving
  bounds (:func:`constraint_transform_bound_rate`).

Special cases without changing the design: constant bounds (``γ = 0``), symmetric bounds
(``C̲ = C̄``), no constraint (``C̲, C̄ → ∞``: ``S → s``), no deferral (``ı = 1``: ``ħ ≡ 1``).

Readings of the garbled text (signs, absolute values and fraction bars lost):
docs/reconstruction/wu2025.md.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from stability._checks import finite_number
from stability.errors import SpecError

__all__ = ["ShiftingFunction", "iota_limit", "constraint_transform", "constraint_transform_gradient",
           "constraint_transform_bound_rate", "inverse_constraint_transform"]


@dataclass(frozen=True)
class ShiftingFunction:
    """wu2025's shifting function (10): ``ħ(t)`` from ``ı`` at ``t = 0`` to 1 at ``t = T*``.

    Parameters
    ----------
    T_star : float
        ``T* > 0``, the time from which the constraint holds (wu2025: ``0 < T* ≤ T``).
    iota : float
        ``ı ∈ (0, 1]`` (``ı = 1``: no deferral, ``ħ ≡ 1``).
    order : int
        ``n ≥ 1``, the system order; ``ħ`` is ``C^{n+1}``.

    Examples
    --------
    >>> h = ShiftingFunction(T_star=3.0, iota=0.1, order=2)
    >>> [round(float(h(t)), 6) for t in (0.0, 1.5, 3.0, 10.0)]
    [0.1, 0.94375, 1.0, 1.0]
    >>> float(h.derivative(0.0)), float(h.derivative(3.0, 3))  # ħ'(0) = (n+2)(1−ı)/T*; ħ''' → 0 at T*
    (1.2, 0.0)
    >>> ShiftingFunction(T_star=3.0, iota=1.5, order=2)
    Traceback (most recent call last):
    ...
    stability.errors.SpecError: iota: expected a finite number in (0, 1], got 1.5
    """

    T_star: float
    iota: float
    order: int = 2

    def __post_init__(self) -> None:
        object.__setattr__(self, "T_star", finite_number(self.T_star, "T_star", low=0.0))
        iota = self.iota
        if isinstance(iota, bool) or not isinstance(iota, (int, float)) or not math.isfinite(iota) \
                or not 0.0 < iota <= 1.0:
            raise SpecError("iota", f"expected a finite number in (0, 1], got {iota!r}")
        object.__setattr__(self, "iota", float(iota))
        if isinstance(self.order, bool) or not isinstance(self.order, int) or self.order < 1:
            raise SpecError("order", f"expected an integer system order n >= 1, got {self.order!r}")

    def __call__(self, t: ArrayLike) -> np.ndarray:
        """``ħ(t)``, elementwise."""
        return self.derivative(t, 0)

    def derivative(self, t: ArrayLike, k: int = 1) -> np.ndarray:
        """``ħ^{(k)}(t)``, elementwise, ``0 ≤ k ≤ n + 2`` (``k = n + 2`` jumps at ``T*``)."""
        if isinstance(k, bool) or not isinstance(k, int) or not 0 <= k <= self.order + 2:
            raise SpecError("k", f"expected an integer 0 <= k <= n + 2 = {self.order + 2}, got {k!r}")
        t = np.asarray(t, dtype=float)
        power = self.order + 2
        before = t < self.T_star
        remaining = np.where(before, (self.T_star - t) / self.T_star, 0.0)
        # d^k/dt^k of (1 − ı)((T* − t)/T*)^p: falling factorial p(p−1)…(p−k+1), a factor −1/T* per step
        falling = math.prod(range(power - k + 1, power + 1))
        term = (1.0 - self.iota) * falling * (-1.0 / self.T_star) ** k * remaining ** (power - k)
        if k == 0:
            return np.where(before, 1.0 - term, 1.0)
        return np.where(before, -term, 0.0)


def iota_limit(lower0: ArrayLike, upper0: ArrayLike, state0: ArrayLike) -> np.ndarray:
    """``min{1, C̲(0)/|L(0)|, C̄(0)/|L(0)|}``: ``ı`` must lie strictly below it (wu2025 (11)).

    Then ``s(0) = ı L(0)`` is strictly inside ``(−C̲(0), C̄(0))``. A zero state gives 1.

    Examples
    --------
    >>> iota_limit([1.7, 2.1], [2.3, 2.1], [3.0, -1.0]).round(4).tolist()
    [0.5667, 1.0]
    """
    lower0, upper0, state0 = (np.asarray(v, dtype=float) for v in (lower0, upper0, state0))
    if np.any(lower0 <= 0) or np.any(upper0 <= 0):
        raise SpecError("bounds", "expected C_lower(0) > 0 and C_upper(0) > 0 (the region is -C_lower < L < C_upper)")
    size = np.abs(state0)
    # a subnormal |L(0)| overflows the ratio to inf, which is the right limit (the min with 1 decides)
    with np.errstate(divide="ignore", over="ignore"):
        ratio = np.minimum(np.where(size > 0, lower0 / size, np.inf), np.where(size > 0, upper0 / size, np.inf))
    return np.minimum(1.0, ratio)


def constraint_transform(s: ArrayLike, lower: ArrayLike, upper: ArrayLike) -> np.ndarray:
    """The UNTF (12), ``S = C̄ C̲ s / ((C̄ − s)(C̲ + s))``; ``inf``/``−inf`` at or beyond a bound.

    ``lower`` and ``upper`` are ``C̲, C̄ > 0`` (``inf`` for an unconstrained side); the region is
    ``−C̲ < s < C̄``.

    Examples
    --------
    >>> constraint_transform([0.0, 1.0, -1.0, 2.0], 2.0, 2.0).round(6).tolist()
    [0.0, 1.333333, -1.333333, inf]
    >>> float(constraint_transform(1.0, math.inf, math.inf))  # no constraint: S = s
    1.0
    """
    s, lower, upper = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (s, lower, upper)))
    inside = (s > -lower) & (s < upper)
    # C̄C̲/((C̄ − s)(C̲ + s)) written as 1/((1 − s/C̄)(1 + s/C̲)), finite for infinite bounds
    factor = (1.0 - s / upper) * (1.0 + s / lower)
    with np.errstate(divide="ignore", invalid="ignore"):
        value = np.where(inside, s / np.where(inside, factor, 1.0), np.where(s > 0, np.inf, -np.inf))
    return value


def constraint_transform_gradient(s: ArrayLike, lower: ArrayLike, upper: ArrayLike) -> np.ndarray:
    """``γ̄ = ∂S/∂s = C̲C̄(C̲C̄ + s²)/((C̲ + s)²(C̄ − s)²)`` (wu2025 (14)), inside the bounds.

    Examples
    --------
    >>> float(constraint_transform_gradient(0.0, 2.0, 3.0))  # 1 at the origin, whatever the bounds
    1.0
    """
    s, lower, upper = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (s, lower, upper)))
    a, b = 1.0 + s / lower, 1.0 - s / upper
    return (1.0 + s * s / (lower * upper)) / (a * a * b * b)


def constraint_transform_bound_rate(s: ArrayLike, lower: ArrayLike, upper: ArrayLike, lower_rate: ArrayLike,
                         upper_rate: ArrayLike) -> np.ndarray:
    """``γ = ∂S/∂C̲·Ċ̲ + ∂S/∂C̄·C̄̇ = C̄s²Ċ̲/((C̲+s)²(C̄−s)) − C̲s²C̄̇/((C̲+s)(C̄−s)²)`` (wu2025 (14)).

    Examples
    --------
    >>> float(constraint_transform_bound_rate(1.0, 2.0, 2.0, 0.0, 0.0))  # constant bounds: γ = 0
    0.0
    """
    s, lower, upper, lower_rate, upper_rate = np.broadcast_arrays(
        *(np.asarray(v, dtype=float) for v in (s, lower, upper, lower_rate, upper_rate)))
    a, b = lower + s, upper - s
    return upper * s * s * lower_rate / (a * a * b) - lower * s * s * upper_rate / (a * b * b)


def inverse_constraint_transform(S: ArrayLike, lower: ArrayLike, upper: ArrayLike) -> np.ndarray:
    """The ``s ∈ (−C̲, C̄)`` with ``constraint_transform(s) = S``, for finite bounds.

    ``S`` increases with ``s``; ``s`` is a root of a quadratic.

    Examples
    --------
    >>> round(float(inverse_constraint_transform(constraint_transform(1.5, 1.7, 2.3), 1.7, 2.3)), 12)
    1.5
    """
    S, lower, upper = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (S, lower, upper)))
    # S(C̄ − s)(C̲ + s) = C̄C̲ s  ⇔  S s² + b s − S C̄C̲ = 0 with b = C̄C̲ − S(C̄ − C̲). The roots have
    # opposite signs; the one inside, of the sign of S, is (−b + √D)/(2S) = 2S C̄C̲/(b + √D) (no 0/0 at S = 0).
    product = lower * upper
    b = product - S * (upper - lower)
    return 2.0 * S * product / (b + np.sqrt(b * b + 4.0 * S * S * product))
