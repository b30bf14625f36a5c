r"""Interval type-2 fuzzy logic systems (IT2FLS) with the unnormalised type reduction of wu2025 (6).

wu2025 §2.3 approximates each unknown function by ``M`` rules. Rule ``m`` has Gaussian lower and
upper memberships in every input ``c_n`` (5):

.. math:: \underline\pounds^m_n(c_n) = \underline V^m_n \exp\Bigl(-\tfrac12\bigl(\tfrac{c_n - K^m_n}{\underline U^m_n}\bigr)^2\Bigr),
          \qquad
          \overline\pounds^m_n(c_n) = \overline V^m_n \exp\Bigl(-\tfrac12\bigl(\tfrac{c_n - K^m_n}{\overline U^m_n}\bigr)^2\Bigr),

with ``0 < V̲ ≤ V̄ < 1`` and ``U̲ < Ū`` (so the lower membership never exceeds the upper one). The
firing interval is ``[h̲^m, h̄^m] = [Π_n £̲^m_n, Π_n £̄^m_n]`` and the unnormalised type reduction (6) is

.. math:: y = \tfrac12\sum_{m}\bigl(\underline h^m Y^m_l + \overline h^m Y^m_r\bigr) = \lambda^\top\mu,
          \qquad \lambda = [Y_l; Y_r],\quad \mu = [\underline h; \overline h]/2,

linear in the consequents ``λ``, which the adaptation laws (22), (33) tune:
``λ̂̇ = Λ(β μ(c) − d λ̂)`` (:meth:`IT2FuzzySystem.adaptation_rate`).

Readings (the text lost the minus signs, fraction bars and the ½ of the exponent's square):
docs/reconstruction/wu2025.md.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from stability._checks import finite_number
from stability.errors import DimensionError, SpecError

__all__ = ["IT2FuzzySystem"]


def _grid(name: str, value: ArrayLike, shape: tuple[int, int]) -> np.ndarray:
    array = np.array(np.broadcast_to(np.asarray(value, dtype=float), shape)) if np.ndim(value) < 2 \
        else np.array(value, dtype=float)
    if array.shape != shape:
        raise DimensionError(name, f"expected shape {shape} (rules × inputs) or a scalar, got {array.shape}")
    if not np.isfinite(array).all():
        raise SpecError(name, "expected finite values")
    array.setflags(write=False)
    return array


@dataclass(frozen=True, eq=False)
class IT2FuzzySystem:
    """An IT2FLS with ``M`` rules over ``p`` inputs (wu2025 (5)–(6)); consequents are supplied per call.

    Parameters
    ----------
    centres : array_like, shape (M, p) or (M,)
        ``K^m_n`` (one centre per rule, shared by the inputs, when 1-D).
    lower_height, upper_height : float or array_like (M, p)
        ``V̲ ≤ V̄``, both in ``(0, 1)``.
    lower_width, upper_width : float or array_like (M, p)
        ``0 < U̲ < Ū``.
    n_inputs : int
        ``p`` (needed when ``centres`` is 1-D).

    Examples
    --------
    wu2025 §4: five rules, lower ``0.5 exp(−½((c − K)/2)²)``, upper ``0.8 exp(−½((c − K)/4)²)``:

    >>> fls = IT2FuzzySystem(centres=[20.0, 10.0, 0.0, -10.0, -20.0], lower_height=0.5, upper_height=0.8,
    ...                      lower_width=2.0, upper_width=4.0, n_inputs=3)
    >>> mu = fls.basis([0.0, 0.0, 0.0])
    >>> mu.shape, round(float(mu[2]), 4), round(float(mu[7]), 4)  # rule 3 (centre 0): 0.5³/2, 0.8³/2
    ((10,), 0.0625, 0.256)
    """

    centres: np.ndarray
    lower_height: float | np.ndarray
    upper_height: float | np.ndarray
    lower_width: float | np.ndarray
    upper_width: float | np.ndarray
    n_inputs: int | None = None

    def __post_init__(self) -> None:
        centres = np.asarray(self.centres, dtype=float)
        if centres.ndim == 1:
            if isinstance(self.n_inputs, bool) or not isinstance(self.n_inputs, int) or self.n_inputs < 1:
                raise SpecError("n_inputs", f"expected an integer p >= 1 with 1-D centres, got {self.n_inputs!r}")
            centres = np.repeat(centres[:, None], self.n_inputs, axis=1)
        if centres.ndim != 2 or centres.shape[0] < 1:
            raise DimensionError("centres", f"expected shape (M, p) or (M,), got {np.shape(self.centres)}")
        shape = centres.shape
        put = lambda name, value: object.__setattr__(self, name, value)  # noqa: E731
        put("centres", _grid("centres", centres, shape))
        put("n_inputs", shape[1])
        for name in ("lower_height", "upper_height", "lower_width", "upper_width"):
            put(name, _grid(name, getattr(self, name), shape))
        if not (np.all(0 < self.lower_height) and np.all(self.lower_height <= self.upper_height)
                and np.all(self.upper_height < 1)):
            raise SpecError("lower_height", "expected 0 < V_lower <= V_upper < 1 (wu2025 (5))")
        if not (np.all(0 < self.lower_width) and np.all(self.lower_width < self.upper_width)):
            raise SpecError("lower_width", "expected 0 < U_lower < U_upper (wu2025 (5))")

    @property
    def n_rules(self) -> int:
        """``M``."""
        return self.centres.shape[0]

    @property
    def size(self) -> int:
        """Length ``2M`` of ``μ`` and ``λ``."""
        return 2 * self.n_rules

    def memberships(self, c: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """``(£̲, £̄)``, each of shape (..., M, p), for inputs ``c`` of shape (..., p)."""
        c = np.asarray(c, dtype=float)
        if c.shape[-1:] != (self.n_inputs,):
            raise DimensionError("c", f"expected shape (..., {self.n_inputs}) (the inputs last), got {c.shape}")
        offset = c[..., None, :] - self.centres
        lower = self.lower_height * np.exp(-0.5 * (offset / self.lower_width) ** 2)
        upper = self.upper_height * np.exp(-0.5 * (offset / self.upper_width) ** 2)
        return lower, upper

    def basis(self, c: ArrayLike) -> np.ndarray:
        """``μ(c) = [h̲; h̄]/2``, shape (..., 2M): the regressor of (6)."""
        lower, upper = self.memberships(c)
        return 0.5 * np.concatenate([lower.prod(axis=-1), upper.prod(axis=-1)], axis=-1)

    def output(self, weights: ArrayLike, c: ArrayLike) -> np.ndarray:
        """``y = λᵀμ(c)`` (6) for consequents ``λ = [Y_l; Y_r]`` of shape (..., 2M)."""
        weights = np.asarray(weights, dtype=float)
        if weights.shape[-1:] != (self.size,):
            raise DimensionError("weights", f"expected shape (..., {self.size}) ([Y_l; Y_r]), got {weights.shape}")
        return np.sum(weights * self.basis(c), axis=-1)

    def adaptation_rate(self, weights: ArrayLike, c: ArrayLike, error: ArrayLike, *, gain: ArrayLike,
                        leakage: float) -> np.ndarray:
        """``λ̂̇ = Λ(β μ(c) − d λ̂)`` (wu2025 (22), (33)), ``Λ`` diagonal (``gain``: its diagonal or a scalar).

        Examples
        --------
        >>> fls = IT2FuzzySystem(centres=[0.0], lower_height=0.5, upper_height=0.8, lower_width=1.0,
        ...                      upper_width=2.0, n_inputs=1)
        >>> fls.adaptation_rate([0.0, 0.0], [0.0], 2.0, gain=1.0, leakage=0.2).tolist()  # β μ(0) = 2·[0.25, 0.4]
        [0.5, 0.8]
        """
        leakage = finite_number(leakage, "leakage", low=0.0)
        gain = np.asarray(gain, dtype=float)
        if np.any(gain <= 0) or not np.isfinite(gain).all():
            raise SpecError("gain", "expected Λ > 0 (a positive diagonal)")
        weights = np.asarray(weights, dtype=float)
        error = np.asarray(error, dtype=float)
        return gain * (error[..., None] * self.basis(c) - leakage * weights)
