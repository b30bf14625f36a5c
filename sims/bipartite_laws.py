r"""The control laws of the kang2025 closed loop and its RBF network.

* :class:`BipartiteGains` — the neuroadaptive fixed-time law (18)–(22) of kang2025 with the
  adaptation law (19) (readings in docs/reconstruction/kang2025.md, "Closed loop");
* :class:`ConventionalGains` — the comparison law of §4.3 (a conventional fixed-time reaching law on
  the same signed composite error, no neural network);
* :class:`RBFLayer` — Gaussian units with time-varying centres and widths (15), :func:`kang2025_rbf`
  the network of §4;
* :func:`kang2025_leader_input` — the leaders' input of §4.2.

The closed loop that uses them is :mod:`sims.bipartite_switching`.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from stability._checks import exponents, finite_number
from stability.errors import SpecError

__all__ = ["BipartiteGains", "ConventionalGains", "RBFLayer", "kang2025_rbf", "kang2025_leader_input"]


def _check_common(gains: "BipartiteGains | ConventionalGains") -> None:
    # ϰ ≥ 0 and the fractional powers 0 < a < 1 < b, shared by both laws.
    object.__setattr__(gains, "sign_gain", finite_number(gains.sign_gain, "sign_gain", low=0.0, low_open=False))
    a, b = exponents(gains.a, gains.b, ("a", "b"))
    object.__setattr__(gains, "a", a)
    object.__setattr__(gains, "b", b)


@dataclass(frozen=True, kw_only=True)
class BipartiteGains:
    """Parameters of the protocol (18)–(22) of kang2025.

    Parameters
    ----------
    alpha, beta : float
        Composite-error gains of (18), ``> 0``.
    a, b : float
        Fractional powers, ``0 < a < 1 < b``.
    kappa : tuple of six floats
        ``κ1 … κ6 > 0`` of (20)–(21).
    nu, rho : float
        Adaptation gain and leakage of (19), ``> 0``.
    sign_gain : float
        ``ϰ ≥ 0`` of (22); Assumption 3 needs ``‖u_0(t)‖ ≤ ϰ``.
    regularisation : float
        ``e > 0`` of Remark 7 in ``φ/(‖φ‖² + e)``.

    Examples
    --------
    >>> BipartiteGains(alpha=1.8, beta=1.8, a=0.5, b=1.5, kappa=(1, 1, 2, 2, 0.078, 0.005), nu=29, rho=0.5,
    ...                sign_gain=0.5).kappa[4]
    0.078
    """

    alpha: float
    beta: float
    a: float
    b: float
    kappa: tuple[float, ...]
    nu: float
    rho: float
    sign_gain: float
    regularisation: float = 1e-3

    def __post_init__(self) -> None:
        for name in ("alpha", "beta", "nu", "rho", "regularisation"):
            object.__setattr__(self, name, finite_number(getattr(self, name), name, low=0.0))
        _check_common(self)
        kappa = tuple(self.kappa)
        if len(kappa) != 6:
            raise SpecError("kappa", f"expected six gains κ1…κ6, got {len(kappa)}")
        object.__setattr__(self, "kappa", tuple(finite_number(v, f"kappa{k + 1}", low=0.0) for k, v in enumerate(kappa)))


@dataclass(frozen=True, kw_only=True)
class ConventionalGains:
    r"""A conventional fixed-time containment law, the comparison controller of kang2025 §4.3.

    kang2025 compares against "the traditional fixed-time containment controller" of its ref. [31]
    (a fixed-time observer and a non-singular sliding-mode law for cooperative networks); that
    paper's text is not available here, so this is a *representative* of the class, built on the
    same signed composite error ``φ_i`` (18) so that it can do bipartite containment at all:

    .. math:: u_i = −φ_i − k_1\,\mathrm{sig}^{a}(φ_i) − k_2\,\mathrm{sig}^{b}(φ_i) − ϰ\,\mathrm{sign}(φ_i),
       \qquad \mathrm{sig}^{r}(x) = |x|^{r}\operatorname{sign}(x) \text{ per component},

    a fixed-time reaching law with no estimate of the unknown dynamics (no neural network, no
    adaptation: the weights stay zero). The defaults of :func:`conventional_like` match the
    proposed law's gains (``k_1 = κ1 + κ2``, ``k_2 = κ3 + κ4``, same ``a``, ``b``, ``ϰ``).

    Examples
    --------
    >>> ConventionalGains(alpha=1.8, beta=1.8, a=0.5, b=1.5, k1=2.0, k2=4.0, sign_gain=0.5).k2
    4.0
    """

    alpha: float
    beta: float
    a: float
    b: float
    k1: float
    k2: float
    sign_gain: float

    def __post_init__(self) -> None:
        for name in ("alpha", "beta", "k1", "k2"):
            object.__setattr__(self, name, finite_number(getattr(self, name), name, low=0.0))
        _check_common(self)

    @classmethod
    def conventional_like(cls, gains: BipartiteGains) -> "ConventionalGains":
        """The comparison law with the proposed law's gains (``k1 = κ1 + κ2``, ``k2 = κ3 + κ4``)."""
        k = gains.kappa
        return cls(alpha=gains.alpha, beta=gains.beta, a=gains.a, b=gains.b, k1=k[0] + k[1], k2=k[2] + k[3],
                   sign_gain=gains.sign_gain)


@dataclass(frozen=True, kw_only=True)
class RBFLayer:
    """Gaussian RBF units with time-varying centres and widths (kang2025 (15)).

    Parameters
    ----------
    neurons : int
        Number of units ``m``.
    bounds : callable
        ``bounds(t) -> (low, high)``: the centres are ``linspace(low, high, m)`` in every coordinate of
        the input ``x_i = (p_i, v_i)``.
    width : callable
        ``width(t) -> W(t) > 0``, common to all units.
    """

    neurons: int
    bounds: Callable[[float], tuple[float, float]]
    width: Callable[[float], float]
    _grid: np.ndarray = field(init=False, repr=False, compare=False)
    _last: list = field(init=False, repr=False, compare=False)  # [(t, d), kernel] of the last :meth:`_kernel`

    def __post_init__(self) -> None:
        if isinstance(self.neurons, bool) or not isinstance(self.neurons, (int, np.integer)) or self.neurons < 1:
            raise SpecError("rbf.neurons", f"expected an integer ≥ 1, got {self.neurons!r}")
        object.__setattr__(self, "_grid", np.linspace(0.0, 1.0, self.neurons))
        object.__setattr__(self, "_last", [None, None])

    def activations(self, t: float, inputs: np.ndarray) -> np.ndarray:
        """``δ(x, t)`` for every row of ``inputs`` (shape ``(N, d)``, ``d = 2n``); returns ``(N, m)``."""
        weights, offset = self._kernel(t, inputs.shape[-1])
        return self._gaussians(np.dot(self._features(inputs), weights) + offset)

    def activations_over(self, times: np.ndarray, inputs: np.ndarray) -> np.ndarray:
        """:meth:`activations` at every sample at once: ``inputs`` ``(T, N, d)`` at ``times`` ``(T,)``;
        returns ``(T, N, m)``."""
        d, m = inputs.shape[-1], self.neurons
        kernels = [self._kernel(float(t), d) for t in times]
        weights = np.array([w for w, _ in kernels]).reshape(-1, 2 * d, m)
        offsets = np.array([o for _, o in kernels]).reshape(-1, 1, m)
        return self._gaussians(self._features(inputs) @ weights + offsets)

    def _kernel(self, t: float, d: int) -> tuple[np.ndarray, np.ndarray]:
        # −‖x − c_k·1‖²/(2W²) = [x², x] @ weights + offset, since a centre has the same value c_k in all
        # d coordinates: ‖x‖² − 2 c_k Σx + d c_k². One small product instead of an (N, m, d) array (this
        # runs at every stage of every step). The last kernel is kept: ROS2 evaluates the network twice
        # at each time (a step's second stage and the next node).
        key, kernel = self._last
        if key == (t, d):
            return kernel
        low, high = self.bounds(t)
        centres = low + (high - low) * self._grid  # linspace(low, high, m)
        width = float(self.width(t))
        scale = -0.5 / (width * width)
        weights = np.empty((2 * d, self.neurons))
        weights[:d], weights[d:] = scale, (-2.0 * scale) * centres
        kernel = (weights, (scale * d) * (centres * centres))
        self._last[:] = [(t, d), kernel]
        return kernel

    @staticmethod
    def _features(inputs: np.ndarray) -> np.ndarray:
        return np.concatenate([inputs * inputs, inputs], axis=-1)

    @staticmethod
    def _gaussians(exponent: np.ndarray) -> np.ndarray:
        return np.exp(np.minimum(exponent, 0.0))  # ‖x − c‖² ≥ 0, up to rounding


def kang2025_rbf() -> RBFLayer:
    """The network of kang2025 §4 as read (docs/reconstruction/kang2025.md): 13 units, centres on
    ``[−4.5t/(3 + 5t) − 2, 4.5t/(3 + 5t) + 2]`` in each coordinate, width ``(t + 5)/(√t + 1)``."""
    def bounds(t: float) -> tuple[float, float]:
        spread = 4.5 * t / (3.0 + 5.0 * t) + 2.0
        return -spread, spread

    return RBFLayer(neurons=13, bounds=bounds, width=lambda t: (t + 5.0) / (math.sqrt(t) + 1.0))


@functools.lru_cache(maxsize=None)
def _leader_direction(n: int) -> np.ndarray:
    # built once per dimension: the input is evaluated at every stage of every step
    direction = np.array([0.3] + [0.4] * (n - 1))
    direction.setflags(write=False)
    return direction


def kang2025_leader_input(t: float, n: int = 2) -> np.ndarray:
    """``u_0(t) = [0.3 sin(t/2), 0.4 sin(t/2)]`` (kang2025 §4.2), extended by ``0.4 sin(t/2)`` per extra axis."""
    return _leader_direction(n) * math.sin(t / 2.0)
