r"""wu2025's setting as data: moving bounds, the quadrotors' attitude model, the gains, and Lemma 1's ``t_max``.

wu2025 (C. Wu et al., Drones 2025, 9, 591) keeps every attitude angle and rate inside a moving
region ``ℓ(t) < L < u(t)`` (in the paper's notation ``ℓ = −C̲``, ``u = C̄``, both ``C̲, C̄ > 0``) from
``T*`` on. §4's bounds, disturbances and leader are sums of sinusoids, so one type,
:class:`SinusoidSum`, carries all of them with exact derivatives and guaranteed extremes
(``constant ± Σ|amplitude|``, which the validation uses: no grid can miss a crossing).

* :class:`AttitudeModel`: the inertias ``O_x, O_y, O_z``, the damping ``Q`` and the disturbances
  ``W`` of (1)–(2);
* :class:`StateBounds`: ``ℓ`` and ``u`` for the three angles and the three rates;
* :class:`Wu2025Gains`: every control parameter of §4, plus the three §4 does not print
  (the adaptation gain ``Λ``, Lemma 1's ``q`` and ``ı``), each documented where it is chosen;
* :func:`wu2025_settling_bound`: ``Q1``, ``Q2`` of (48) and Lemma 1's ``t_max``
  (through :func:`stability.settling.practical_fixed_time_bound`).

The §4 values are :data:`WU2025_MODEL`, :data:`WU2025_BOUNDS`, :data:`WU2025_LEADER`,
:data:`WU2025_INITIAL_ANGLES` and :data:`WU2025_GAINS`. Readings: docs/reconstruction/wu2025.md.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from stability._checks import finite_number, prefixed
from stability.errors import DimensionError, SpecError
from stability.settling import SettlingTime, practical_fixed_time_bound
from stability.sinusoids import SinusoidSum

__all__ = ["odd_fraction", "SinusoidSum", "AttitudeModel", "StateBounds", "Wu2025Gains", "Wu2025Settling",
           "wu2025_settling_bound", "WU2025_MODEL", "WU2025_BOUNDS", "WU2025_LEADER",
           "WU2025_INITIAL_ANGLES", "WU2025_GAINS"]

def _triple(value: Any, name: str) -> tuple[SinusoidSum, SinusoidSum, SinusoidSum]:
    if isinstance(value, (str, bytes, dict)) or not isinstance(value, (tuple, list)) or len(value) != 3:
        raise DimensionError(name, f"expected 3 entries (φ, θ, ψ), got {value!r}")
    return tuple(v if isinstance(v, SinusoidSum) else _named(SinusoidSum.from_dict, v, f"{name}[{k}]")
                 for k, v in enumerate(value))  # type: ignore[return-value]


def _named(build: Any, value: Any, name: str) -> Any:
    try:
        return build(value)
    except SpecError as error:
        raise prefixed(error, name) from None


@dataclass(frozen=True)
class AttitudeModel:
    """The attitude dynamics (1)–(2): ``O ẍ = coupling − Q ẋ + H``, ``W`` per unit inertia.

    ``L̈_α = F_α + J_α + W_α`` with ``F_1 = (θ̇ψ̇(O_y − O_z) − Q_φ φ̇)/O_x`` (and cyclically) and
    ``J = H/O`` the saturated input (3).

    Parameters
    ----------
    inertia : tuple of 3 floats
        ``(O_x, O_y, O_z) > 0`` (kg·m²).
    damping : tuple of 3 floats
        ``(Q_φ, Q_θ, Q_ψ) ≥ 0``.
    disturbance : tuple of 3 SinusoidSum
        ``(W_φ, W_θ, W_ψ)``.

    Examples
    --------
    >>> WU2025_MODEL.inertia, WU2025_MODEL.damping
    ((0.082, 0.082, 0.149), (0.6, 0.6, 0.6))
    """

    inertia: tuple[float, float, float]
    damping: tuple[float, float, float]
    disturbance: tuple[SinusoidSum, SinusoidSum, SinusoidSum]

    def __post_init__(self) -> None:
        for name, low in (("inertia", 0.0), ("damping", None)):
            value = getattr(self, name)
            if isinstance(value, (str, bytes)) or not isinstance(value, (tuple, list)) or len(value) != 3:
                raise DimensionError(name, f"expected 3 entries (φ, θ, ψ), got {value!r}")
            object.__setattr__(self, name, tuple(
                finite_number(v, f"{name}[{k}]", low=low if low is not None else 0.0,
                              low_open=low is not None) for k, v in enumerate(value)))
        object.__setattr__(self, "disturbance", _triple(self.disturbance, "disturbance"))

    def disturbance_bound(self) -> np.ndarray:
        """Guaranteed ``sup_t |W_α(t)|`` per axis."""
        return np.array([max(abs(w.minimum()), abs(w.maximum())) for w in self.disturbance])


@dataclass(frozen=True)
class StateBounds:
    """The moving region ``ℓ(t) < L < u(t)`` of every angle and rate (``ℓ = −C̲``, ``u = C̄``).

    Parameters
    ----------
    angle_lower, angle_upper, rate_lower, rate_upper : tuple of 3 SinusoidSum
        Per axis ``φ, θ, ψ``. The transformation (12) needs ``ℓ(t) < 0 < u(t)`` at every ``t``; this
        is checked with the guaranteed extremes (``constant ± Σ|amplitude|``).

    Raises
    ------
    SpecError
        A lower bound that can reach its upper bound (``…lower[k]`` named, with both values), or a
        region that does not contain 0 at every time.

    Examples
    --------
    >>> WU2025_BOUNDS.lower(0.0)[0].round(3).tolist()  # ℓ of φ, θ, ψ at t = 0
    [-1.4, -1.8, -2.0]
    >>> one, wide = (SinusoidSum(1.0),) * 3, (SinusoidSum(-5.0),) * 3
    >>> StateBounds(one, one, wide, tuple(SinusoidSum(5.0) for _ in range(3)))
    Traceback (most recent call last):
    ...
    stability.errors.SpecError: angle_lower[0]: expected a lower bound below its upper bound at every t, got lower 1 >= upper 1 at t = 0
    """

    angle_lower: tuple[SinusoidSum, SinusoidSum, SinusoidSum]
    angle_upper: tuple[SinusoidSum, SinusoidSum, SinusoidSum]
    rate_lower: tuple[SinusoidSum, SinusoidSum, SinusoidSum]
    rate_upper: tuple[SinusoidSum, SinusoidSum, SinusoidSum]

    def __post_init__(self) -> None:
        for name in ("angle_lower", "angle_upper", "rate_lower", "rate_upper"):
            object.__setattr__(self, name, _triple(getattr(self, name), name))
        grid = np.linspace(0.0, 100.0, 100_001)
        for kind in ("angle", "rate"):
            for k, (low, up) in enumerate(zip(getattr(self, f"{kind}_lower"), getattr(self, f"{kind}_upper"))):
                gap = up(grid) - low(grid)
                if gap.min() <= 0.0:
                    worst = float(grid[int(np.argmin(gap))])
                    raise SpecError(f"{kind}_lower[{k}]",
                                    f"expected a lower bound below its upper bound at every t, got lower "
                                    f"{float(low(worst)):.6g} >= upper {float(up(worst)):.6g} at t = {worst:.6g}")
                # guaranteed (not sampled): ℓ < 0 < u at every t, which also gives ℓ < u everywhere
                if low.maximum() >= 0.0:
                    raise SpecError(f"{kind}_lower[{k}]",
                                    f"expected lower(t) < 0 at every t (the region must contain 0, wu2025 (12)), "
                                    f"got a possible maximum of {low.maximum():.6g}")
                if up.minimum() <= 0.0:
                    raise SpecError(f"{kind}_upper[{k}]",
                                    f"expected upper(t) > 0 at every t (the region must contain 0, wu2025 (12)), "
                                    f"got a possible minimum of {up.minimum():.6g}")

    def lower(self, t: ArrayLike) -> np.ndarray:
        """``ℓ(t)``, shape (2, 3, ...): [angles, rates] × axes."""
        return self._stack(t, "lower", 0)

    def upper(self, t: ArrayLike) -> np.ndarray:
        """``u(t)``, shape (2, 3, ...)."""
        return self._stack(t, "upper", 0)

    def lower_at_zero(self) -> np.ndarray:
        """``ℓ(0)``, shape (2, 3), without a trigonometric call (:meth:`SinusoidSum.at_zero`): the same
        float on every platform, equal to ``lower(0.0)``."""
        return self._at_zero("lower")

    def upper_at_zero(self) -> np.ndarray:
        """``u(0)``, shape (2, 3), as :meth:`lower_at_zero`."""
        return self._at_zero("upper")

    def _at_zero(self, side: str) -> np.ndarray:
        return np.array([[f.at_zero() for f in getattr(self, f"{kind}_{side}")] for kind in ("angle", "rate")])

    def lower_rate(self, t: ArrayLike) -> np.ndarray:
        """``ℓ̇(t)``, shape (2, 3, ...)."""
        return self._stack(t, "lower", 1)

    def upper_rate(self, t: ArrayLike) -> np.ndarray:
        """``u̇(t)``, shape (2, 3, ...)."""
        return self._stack(t, "upper", 1)

    def _stack(self, t: ArrayLike, side: str, k: int) -> np.ndarray:
        return np.array([[f.derivative(t, k) for f in getattr(self, f"{kind}_{side}")]
                         for kind in ("angle", "rate")])

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form."""
        return {name: [f.to_dict() for f in getattr(self, name)]
                for name in ("angle_lower", "angle_upper", "rate_lower", "rate_upper")}


def odd_fraction(x: float) -> Fraction | None:
    """``p/r`` when ``x = p/r`` with ``p``, ``r`` odd (to 1e-9, ``r ≤ 10⁵``), else ``None``.

    Then ``β^x`` is real and sign-preserving for ``β < 0`` (wu2025's powers ``β^{2c−1}``, ``β^{2c̄−1}``).

    Examples
    --------
    >>> odd_fraction(2 * 997 / 1001 - 1), odd_fraction(0.5)
    (Fraction(993, 1001), None)
    """
    ratio = Fraction(x).limit_denominator(100_000)
    odd = abs(float(ratio) - x) < 1e-9 and ratio.numerator % 2 == 1 and ratio.denominator % 2 == 1
    return ratio if odd else None


@dataclass(frozen=True, kw_only=True)
class Wu2025Gains:
    """Every parameter of the controller (23), (26), (33)–(36), (39)–(40) and of Lemma 1.

    The names follow wu2025 §4 (``b0, b1, b2`` are ``b^0_iα1, b^1_iα1, b^2_iα1``; ``j0, j1, j2`` are
    ``j^0_iα2, …``; ``d21, d22`` the two leakages of (34); ``Fv`` is ``Ϝ``; ``saturation`` is ``ϵ̄``).

    Three values are not printed in §4 and are ours (docs/reconstruction/wu2025.md):
    ``adaptation_gain`` (``Λ = adaptation_gain · I`` of (22), (33); ``Q1``, ``Q2`` need it),
    ``q`` (Lemma 1's free ``0 < q < 1``) and ``iota_fraction`` (``ı = iota_fraction ×`` the limit (11)).

    Raises
    ------
    SpecError
        A value outside its range, naming the field: ``c ∉ (0, 1)``, ``c_bar ≤ 1``, ``saturation ≤ 0``,
        ``T_star > T``, ``G < g + g_bar``, ``g ∉ (0, 1)``, …

    Examples
    --------
    >>> WU2025_GAINS.c, WU2025_GAINS.saturation, WU2025_GAINS.T_star
    (0.996003996003996, 50.0, 3.0)
    >>> Wu2025Gains(c=1.2)
    Traceback (most recent call last):
    ...
    stability.errors.SpecError: c: expected a finite number in (0, 1), got 1.2
    """

    T: float = 3.0
    T_star: float = 3.0
    c: float = 997 / 1001
    c_bar: float = 1057 / 1001
    d: float = 0.2
    b0: float = 10.0
    b1: float = 9.0
    b2: float = 9.0
    j0: float = 10.0
    j1: float = 9.0
    j2: float = 9.0
    h1: float = 0.02
    h2: float = 3.0
    varrho_rate: float = 10.0
    d21: float = 0.02
    d22: float = 0.02
    G: float = 3.0
    g: float = 0.1
    g_bar: float = 0.5
    Fv: float = 10.0
    saturation: float = 50.0
    adaptation_gain: float = 1.0
    q: float = 0.5
    iota_fraction: float = 0.5
    membership_centres: tuple[float, ...] = (20.0, 10.0, 0.0, -10.0, -20.0)
    membership_heights: tuple[float, float] = (0.5, 0.8)
    membership_widths: tuple[float, float] = (2.0, 4.0)

    def __post_init__(self) -> None:
        positive = ("T", "T_star", "d", "b0", "b1", "b2", "j0", "j1", "j2", "h1", "h2", "varrho_rate",
                    "d21", "d22", "G", "g_bar", "Fv", "saturation", "adaptation_gain")
        for name in positive:
            object.__setattr__(self, name, finite_number(getattr(self, name), name, low=0.0))
        for name in ("c", "g", "q", "iota_fraction"):
            object.__setattr__(self, name, finite_number(getattr(self, name), name, low=0.0, high=1.0))
        object.__setattr__(self, "c_bar", finite_number(self.c_bar, "c_bar", low=1.0))
        if self.T_star > self.T:
            raise SpecError("T_star", f"expected 0 < T_star <= T = {self.T:g} (wu2025 (10)), got {self.T_star:g}")
        if self.G < self.g + self.g_bar:
            raise SpecError("G", f"expected G >= g + g_bar = {self.g + self.g_bar:g} (wu2025 (39)), got {self.G:g}")
        if self.g_bar <= self.g:
            # the interval (g tanh(ϵ) + ḡ)/max{Ϝ, |ϵ̇|} of (36) must stay positive for ϵ < 0 as well
            raise SpecError("g_bar", f"expected g_bar > g = {self.g:g} (a positive interval in (36)), got {self.g_bar:g}")
        for name, value in (("2c - 1", 2 * self.c - 1), ("2c_bar - 1", 2 * self.c_bar - 1)):
            if value <= 0.0 or odd_fraction(value) is None:
                raise SpecError("c" if name.startswith("2c -") else "c_bar",
                                f"expected {name} a positive ratio of odd integers (β^({name}) real and "
                                f"sign-preserving, wu2025 (23), (40)), got {value!r}")
        centres = tuple(finite_number(v, f"membership_centres[{k}]") for k, v in enumerate(self.membership_centres))
        if not centres:
            raise SpecError("membership_centres", "expected at least one rule centre, got none")
        object.__setattr__(self, "membership_centres", centres)
        for name in ("membership_heights", "membership_widths"):
            value = getattr(self, name)
            if isinstance(value, (str, bytes)) or not isinstance(value, (tuple, list)) or len(value) != 2:
                raise DimensionError(name, f"expected [lower, upper], got {value!r}")
            object.__setattr__(self, name, tuple(finite_number(v, f"{name}[{k}]", low=0.0) for k, v in enumerate(value)))

    @property
    def exponent_low(self) -> float:
        """``2c − 1`` (the power of ``β`` in (23), (40))."""
        return 2.0 * self.c - 1.0

    @property
    def exponent_high(self) -> float:
        """``2c̄ − 1``."""
        return 2.0 * self.c_bar - 1.0

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form."""
        out: dict[str, Any] = {}
        for name in self.__dataclass_fields__:
            value = getattr(self, name)
            out[name] = list(value) if isinstance(value, tuple) else value
        return out

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> Wu2025Gains:
        """From a mapping of the field names (unknown keys raise :class:`SpecError`)."""
        unknown = set(data) - set(cls.__dataclass_fields__)
        if unknown:
            raise SpecError(sorted(unknown)[0], f"unknown gain (expected one of {sorted(cls.__dataclass_fields__)})")
        return cls(**{k: tuple(v) if isinstance(v, list) else v for k, v in data.items()})


@dataclass(frozen=True)
class Wu2025Settling:
    """``Q1``, ``Q2`` of (48), the terms achieving each minimum, and Lemma 1's bound.

    Attributes
    ----------
    Q1, Q2 : float
    Q1_terms, Q2_terms : dict
        Every candidate of the two minima, by name.
    settling : SettlingTime
        From :func:`stability.settling.practical_fixed_time_bound` with ``P = 0`` (``P`` contains
        unknown constants, so only ``bound`` is meaningful; the residual set is not computable).
    """

    Q1: float
    Q2: float
    Q1_terms: dict[str, float] = field(repr=False)
    Q2_terms: dict[str, float] = field(repr=False)
    settling: SettlingTime = field(repr=False)

    @property
    def t_max(self) -> float:
        """``1/(Q1 q (1 − c)) + 1/(Q2 q (c̄ − 1))`` (Lemma 1)."""
        return self.settling.bound


def wu2025_settling_bound(gains: Wu2025Gains, n_followers: int) -> Wu2025Settling:
    r"""``Q1``, ``Q2`` of wu2025 (48) and Lemma 1's ``t_max``.

    .. math:: Q_1 = \min\{2^c b_1,\ 2^c j_1,\ d/(2\lambda_{\max}(\Lambda^{-1})),\ d_{21}\},\quad
              Q_2 = (15Q)^{1-\bar c}\min\{2^{\bar c} b_2,\ 2^{\bar c} j_2,\ d/(2\lambda_{\max}(\Lambda^{-1})),\
                    2^{\bar c} d_{22}(2\bar c - 1)/(2\bar c)\},

    ``15Q`` being the number of terms of ``V`` (five per follower and axis, Lemma 4 with ``B = c̄``).
    Each candidate is re-derived in docs/reconstruction/wu2025.md.

    Examples
    --------
    >>> r = wu2025_settling_bound(WU2025_GAINS, 4)
    >>> round(r.Q1, 6), round(r.Q2, 6), round(r.t_max, 1)
    (0.02, 0.017411, 27078.3)
    """
    if isinstance(n_followers, bool) or not isinstance(n_followers, int) or n_followers < 1:
        raise SpecError("n_followers", f"expected an integer >= 1, got {n_followers!r}")
    c, c_bar = gains.c, gains.c_bar
    leak = gains.d * gains.adaptation_gain / 2.0  # d/(2 λmax(Λ⁻¹)) with Λ = gain · I
    q1_terms = {"2^c b1": 2.0 ** c * gains.b1, "2^c j1": 2.0 ** c * gains.j1, "d/(2 lambda_max(Lambda^-1))": leak,
                "d21": gains.d21}
    q2_terms = {"2^c_bar b2": 2.0 ** c_bar * gains.b2, "2^c_bar j2": 2.0 ** c_bar * gains.j2,
                "d/(2 lambda_max(Lambda^-1))": leak,
                "2^c_bar d22 (2c_bar-1)/(2c_bar)": 2.0 ** c_bar * gains.d22 * (2 * c_bar - 1) / (2 * c_bar)}
    q1 = min(q1_terms.values())
    q2 = (15.0 * n_followers) ** (1.0 - c_bar) * min(q2_terms.values())
    settling = practical_fixed_time_bound(a=q1, b=q2, p=c, q=c_bar, c=0.0, theta=gains.q, split="both")
    return Wu2025Settling(q1, q2, q1_terms, q2_terms, settling)


def _sinusoids(constant: float, *terms: tuple[float, str, float]) -> SinusoidSum:
    return SinusoidSum(constant, tuple(terms))


_PI = math.pi
#: §4: ``O_x = O_y = 0.082``, ``O_z = 0.149`` kg·m², ``Q = 0.6``, ``W_φ = W_ψ = 0.3 cos(πt/9)``,
#: ``W_θ = 0.2 sin(πt/10)``.
WU2025_MODEL = AttitudeModel(
    inertia=(0.082, 0.082, 0.149), damping=(0.6, 0.6, 0.6),
    disturbance=(_sinusoids(0.0, (0.3, "cos", _PI / 9)), _sinusoids(0.0, (0.2, "sin", _PI / 10)),
                 _sinusoids(0.0, (0.3, "cos", _PI / 9))))
#: §4's bounds, the lost operators read as minus signs (docs/reconstruction/wu2025.md).
WU2025_BOUNDS = StateBounds(
    angle_lower=(_sinusoids(-1.7, (0.3, "cos", _PI / 3)), _sinusoids(-2.1, (0.3, "cos", _PI / 3)),
                 _sinusoids(-2.0, (0.2, "sin", _PI / 2))),
    angle_upper=(_sinusoids(2.3, (0.5, "sin", _PI)), _sinusoids(2.1, (0.2, "sin", _PI)),
                 _sinusoids(2.0, (0.2, "sin", _PI))),
    rate_lower=(_sinusoids(-5.0, (1.2, "cos", _PI)), _sinusoids(-6.0, (0.9, "sin", _PI)),
                _sinusoids(-7.0, (1.2, "cos", _PI / 2))),
    rate_upper=(_sinusoids(5.0, (0.8, "sin", _PI / 3)), _sinusoids(6.0, (1.0, "cos", _PI / 3)),
                _sinusoids(7.0, (0.8, "sin", _PI / 2))))
#: The leader ``[0.4 sin 2t, 0.6 cos 2t, 0.4 cos 1.5t]``.
WU2025_LEADER: tuple[SinusoidSum, SinusoidSum, SinusoidSum] = (
    _sinusoids(0.0, (0.4, "sin", 2.0)), _sinusoids(0.0, (0.6, "cos", 2.0)), _sinusoids(0.0, (0.4, "cos", 1.5)))
#: ``[φ_i(0), θ_i(0), ψ_i(0)]`` as printed (all positive; the rates start at 0, which §4 does not give).
WU2025_INITIAL_ANGLES: tuple[tuple[float, float, float], ...] = (
    (1.8, 2.2, 2.1), (3.0, 2.2, 1.6), (1.1, 0.5, 2.4), (1.5, 2.0, 2.2))
#: §4's gains (with ``d_iα21 = d_iα22 = 0.02``, ``ϱ = exp(−10t)``; ``Λ = I``, ``q = 0.5``, ``ı`` half its limit: ours).
WU2025_GAINS = Wu2025Gains()
