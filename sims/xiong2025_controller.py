r"""The xiong2025 backstepping controller with command filters, and its four disturbance compensations.

xiong2025 §3.3, eqs. (13)–(27), for ``N`` strict-feedback followers of order ``n``
(``ẋ_j = f_j + g_j x_{j+1} + d_j``, ``x_{n+1} = u``), vectorised over the followers.  With the errors
``e_1 = x_1 − x_1d``, ``e_j = x_j − x_jc`` and ``ξ_j = x_jc − x_jd`` (``j = 2..n``), step ``j`` sets

.. math:: v_j = g_j^{-1}\bigl[-K_{j1} e_j - K_{j2}\lceil e_j\rfloor^{\mu_1} - K_{j3}\lceil e_j\rfloor^{\mu_2}
          - f_j - g_{j-1} e_{j-1} + \dot r_j - c(e_j, \hat d_j)\bigr],

``v_j = x_{j+1,d}`` for ``j < n`` and ``v_n = u``; ``ṙ_1 = ẋ_1d``, ``ṙ_j = ẋ_jc``, and the
``g_{j−1} e_{j−1}`` term is absent in step 1.  Each ``x_jd`` passes a command filter

.. math:: \tau_j \dot x_{jc} = -\kappa_{j1}\lceil\xi_j\rfloor^{\mu_1} - \kappa_{j2}\xi_j
          - \kappa_{j3}\lceil\xi_j\rfloor^{\mu_2},

which gives ``ẋ_jc`` without differentiating ``x_jd`` (Remark 3).  The closed loop is then (29):
``ė_j = −K_j1 e_j − K_j2⌈e_j⌋^μ1 − K_j3⌈e_j⌋^μ2 + g_j(e_{j+1} + ξ_{j+1}) − g_{j−1}e_{j−1} + d_j − c_j``.
``⌈x⌋^p = |x|^p sign x`` (:func:`sig`).  The four controllers of §4 differ only in ``c``
(:class:`Compensation`).  :func:`lyapunov` is Theorem 3's ``W``.

Readings (the source lost its minus signs and sig-powers): docs/reconstruction/xiong2025.md.
This module holds no plant, observer or closed loop; ``f``, ``g``, ``d̂`` and ``x_1d`` are arrays
supplied by the caller.

Integrating: ``⌈ξ⌋^μ1`` (``μ1 < 1``) has infinite slope at ``ξ = 0`` and ``x_{j+1,d}`` contains
``ẋ_jc``, so the filters see non-Lipschitz inputs. With the Remark 8 gains and fixed-step RK4, ``ξ_n``
bursts near the origin, and the bursts shrink with ``dt`` (tests/sims/test_xiong2025_controller.py).
"""

from __future__ import annotations

import enum
import functools
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from sims._arrays import sig
from stability.errors import DimensionError, SpecError
from stability.xiong2025_example import XIONG2025_PARAMETERS

__all__ = ["sig", "Compensation", "NBCDC", "CDN", "ACDN", "ASDE", "REMARK8_LAMBDA", "ControllerGains",
           "REMARK8_GAINS", "ControlOutput", "control", "initial_filter_state", "lyapunov"]

#: λ of the adaptive factor ``1 − e^{−λ|e|}`` (xiong2025 Remark 8).
REMARK8_LAMBDA = XIONG2025_PARAMETERS.lambda_


def _lambda(value: object) -> float:
    # λ = 0 is allowed: Remark 4 reads it as plain feedforward compensation (ASDE → NBCDC).
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)) \
            or not math.isfinite(value) or value < 0:
        raise SpecError("lambda_", f"expected a finite number ≥ 0, got {value!r}")
    return float(value)


class Compensation(enum.Enum):
    r"""The disturbance compensation ``c(e, d̂)``, entering every step with a minus sign.

    * ``NBCDC``: ``c = d̂`` (plain feedforward);
    * ``CDN``: ``c = sign(d̂e)·d̂`` — compensate a harmful ``d̂`` (same sign as ``e``), double a
      helpful one (conditional disturbance negation);
    * ``ACDN``: ``c = (1 − e^{−λ|e|})·sign(d̂e)·d̂`` (Sun et al., xiong2025 ref. [43]);
    * ``ASDE``: ``c = (1 − e^{−λ|e|})·sign(d̂e)·d̂ + e^{−λ|e|}·d̂`` (xiong2025's proposal).

    ASDE is NBCDC at ``λ = 0`` and tends to CDN as ``λ → ∞`` (Remark 4).  Theorem 3's step (34)–(35),
    ``e·c(e, d̂) ≥ e·d̂``, holds for NBCDC, CDN and ASDE, not for ACDN, which falls short by
    ``e^{−λ|e|}·e·d̂ ≤ |d̂|/(eλ)`` when ``d̂e > 0`` (Theorem 3 does not cover ACDN).

    Examples
    --------
    A helpful estimate (``d̂e < 0``) far from the origin: CDN and ASDE use it, NBCDC cancels it.

    >>> [round(float(c.term(2.0, -1.0)), 6) for c in Compensation]
    [-1.0, 1.0, 0.999955, 0.999909]
    >>> float(ASDE.term(0.0, 3.0)), float(ACDN.term(0.0, 3.0))  # at e = 0 only ASDE compensates
    (3.0, 0.0)
    """

    NBCDC = "nbcdc"
    CDN = "cdn"
    ACDN = "acdn"
    ASDE = "asde"

    def term(self, e: ArrayLike, dhat: ArrayLike, lambda_: float = REMARK8_LAMBDA) -> np.ndarray:
        """``c(e, d̂)`` elementwise (broadcast); ``lambda_ ≥ 0`` is used by ACDN and ASDE only."""
        e, dhat = np.asarray(e, dtype=float), np.asarray(dhat, dtype=float)
        if self is Compensation.NBCDC:
            return np.broadcast_to(dhat, np.broadcast_shapes(e.shape, dhat.shape)).copy()
        # sign(d̂)·sign(e), not sign(d̂·e): the product of two tiny numbers underflows to 0.
        switched = np.sign(dhat) * np.sign(e) * dhat
        if self is Compensation.CDN:
            return switched
        decay = np.exp(-_lambda(lambda_) * np.abs(e))
        if self is Compensation.ACDN:
            return (1.0 - decay) * switched
        return (1.0 - decay) * switched + decay * dhat


NBCDC, CDN, ACDN, ASDE = Compensation.NBCDC, Compensation.CDN, Compensation.ACDN, Compensation.ASDE


def _gain_array(name: str, value: ArrayLike, shape: tuple[int, ...] | None, rows: str) -> np.ndarray:
    # shape None: K, whose row count n (≥ 1) fixes the other shapes.
    try:
        array = np.array(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise SpecError(name, f"expected a real array, got {value!r}") from exc
    if shape is None and (array.ndim != 2 or array.shape[0] < 1 or array.shape[1] != 3):
        raise DimensionError(name, f"expected shape (n, 3) with n ≥ 1 ({rows}), got {array.shape}")
    if shape is not None and array.shape != shape:
        raise DimensionError(name, f"expected shape {shape} ({rows}), got {array.shape}")
    if not np.all(np.isfinite(array) & (array > 0)):
        raise SpecError(name, f"expected finite entries > 0, got {array.tolist()}")
    array.setflags(write=False)
    return array


@dataclass(frozen=True, kw_only=True, eq=False)
class ControllerGains:
    """Gains of the law (13)/(20)/(27) and of the command filters (14)/(21), shared by all followers.

    Parameters
    ----------
    K : array_like, shape (n, 3)
        Row ``j−1`` is ``(K_j1, K_j2, K_j3) > 0`` of step ``j`` (linear, ``⌈·⌋^μ1``, ``⌈·⌋^μ2``);
        the last row belongs to ``u``.  ``n ≥ 1`` is the order.
    kappa : array_like, shape (n − 1, 3)
        Row ``j−2`` is ``(κ_j1, κ_j2, κ_j3) > 0`` of the filter of ``x_jc`` (``⌈·⌋^μ1``, linear, ``⌈·⌋^μ2``).
    tau : array_like, shape (n − 1,)
        Time constants ``τ_j > 0`` of the filters.
    mu1, mu2 : float
        Exponents ``0 < μ1 < 1 < μ2``.
    lambda_ : float
        ``λ ≥ 0`` of ACDN and ASDE (Remark 8: 5).

    Arrays are stored read-only; equality is identity (``eq=False``: arrays have no truth value).

    Examples
    --------
    >>> REMARK8_GAINS.n, REMARK8_GAINS.K[1].tolist(), REMARK8_GAINS.kappa[:, 1].tolist()
    (3, [8.3, 0.8, 0.1], [0.2, 0.83])
    >>> ControllerGains(K=[[1, 1, 1]] * 2, kappa=[[1, 1, 1]], tau=[0.1], mu1=0.5, mu2=0.9)
    Traceback (most recent call last):
    ...
    stability.errors.SpecError: mu2: expected a number > 1, got 0.9
    """

    K: np.ndarray
    kappa: np.ndarray
    tau: np.ndarray
    mu1: float
    mu2: float
    lambda_: float = REMARK8_LAMBDA

    def __post_init__(self) -> None:
        K = _gain_array("K", self.K, None, "one row per step j = 1..n")
        n = K.shape[0]
        object.__setattr__(self, "K", K)
        object.__setattr__(self, "kappa", _gain_array("kappa", self.kappa, (n - 1, 3),
                                                      "one row per filter x_2c..x_nc"))
        object.__setattr__(self, "tau", _gain_array("tau", self.tau, (n - 1,), "one per filter x_2c..x_nc"))
        for name, ok, expected in (("mu1", lambda v: 0 < v < 1, "in (0, 1)"), ("mu2", lambda v: v > 1, "> 1")):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)) \
                    or not math.isfinite(value) or not ok(value):
                raise SpecError(name, f"expected a number {expected}, got {value!r}")
            object.__setattr__(self, name, float(value))
        object.__setattr__(self, "lambda_", _lambda(self.lambda_))

    @property
    def n(self) -> int:
        """Order ``n`` of the followers."""
        return int(self.K.shape[0])


#: xiong2025 Remark 8 (n = 3): K_1 = (1.1, 0.8, 0.1), K_2 = (8.3, 0.8, 0.1), K_3 = (0.6, 0.8, 0.1);
#: κ_2 = (5, 0.2, 0.1), κ_3 = (5, 0.83, 0.1); τ_2 = τ_3 = 0.1; μ1 = 0.5, μ2 = 1.1; λ = 5.
REMARK8_GAINS = ControllerGains(K=XIONG2025_PARAMETERS.K, kappa=XIONG2025_PARAMETERS.kappa,
                                tau=XIONG2025_PARAMETERS.tau, mu1=XIONG2025_PARAMETERS.mu1,
                                mu2=XIONG2025_PARAMETERS.mu2, lambda_=XIONG2025_PARAMETERS.lambda_)


@dataclass(frozen=True, eq=False)
class ControlOutput:
    """What :func:`control` computes for ``N`` followers of order ``n``.

    Attributes
    ----------
    u : numpy.ndarray, shape (N,)
        The inputs ``u_i`` (27).
    x_d : numpy.ndarray, shape (N, n − 1)
        Virtual controls ``x_2d … x_nd`` (13)/(20), the filters' inputs.
    xc_dot : numpy.ndarray, shape (N, n − 1)
        Filter derivatives ``ẋ_2c … ẋ_nc`` (14)/(21), to integrate.
    e : numpy.ndarray, shape (N, n)
        Tracking errors ``e_1 = x_1 − x_1d``, ``e_j = x_j − x_jc``.
    xi : numpy.ndarray, shape (N, n − 1)
        Filter errors ``ξ_j = x_jc − x_jd``, ``j = 2..n``.
    comp : numpy.ndarray, shape (N, n)
        The compensation terms ``c(e_j, d̂_j)`` that were subtracted.
    """

    u: np.ndarray
    x_d: np.ndarray
    xc_dot: np.ndarray
    e: np.ndarray
    xi: np.ndarray
    comp: np.ndarray


def _input(name: str, value: ArrayLike, shape: tuple[int, ...], rows: str) -> np.ndarray:
    # Non-finite entries are passed on, not rejected: a diverging closed loop must reach the engine,
    # which stops the run and reports it (sims.engine), instead of raising inside a stage.
    array = np.asarray(value, dtype=float)
    if array.shape != shape:
        raise DimensionError(name, f"expected shape {shape} ({rows}), got {array.shape}")
    return array


def _compensate(compensation: Compensation | Sequence[Compensation], e: np.ndarray, dhat: np.ndarray,
                lambda_: float) -> np.ndarray:
    if isinstance(compensation, Compensation):
        return compensation.term(e, dhat, lambda_)
    rows = tuple(compensation)
    if len(rows) != e.shape[0] or not all(isinstance(c, Compensation) for c in rows):
        raise SpecError("compensation", f"expected a Compensation or one per follower row ({e.shape[0]}), "
                                        f"got {compensation!r}")
    # Every compensation is a combination of d̂, s = sign(d̂)sign(e)d̂, E·s and E·d̂ (E = e^{−λ|e|}):
    # one evaluation of the basis serves all rows.
    weights = _basis_weights(rows)
    switched = np.sign(dhat) * np.sign(e) * dhat
    decay = np.exp(-_lambda(lambda_) * np.abs(e))
    return (weights[:, 0:1] * dhat + weights[:, 1:2] * switched
            + decay * (weights[:, 2:3] * switched + weights[:, 3:4] * dhat))


#: Coefficients of (d̂, s, E·s, E·d̂) in each compensation (Compensation's docstring).
_BASIS = {"nbcdc": (1.0, 0.0, 0.0, 0.0), "cdn": (0.0, 1.0, 0.0, 0.0), "acdn": (0.0, 1.0, -1.0, 0.0),
          "asde": (0.0, 1.0, -1.0, 1.0)}


@functools.lru_cache(maxsize=64)
def _basis_weights(rows: tuple[Compensation, ...]) -> np.ndarray:
    # A simulation passes the same rows at every stage: build the weights once.
    weights = np.array([_BASIS[c.value] for c in rows])
    weights.setflags(write=False)
    return weights


def control(x: ArrayLike, xc: ArrayLike, x1d: ArrayLike, x1d_dot: ArrayLike, dhat: ArrayLike, f: ArrayLike,
            g: ArrayLike, gains: ControllerGains,
            compensation: Compensation | Sequence[Compensation]) -> ControlOutput:
    """The law (13), (20), (27) with the command filters (14), (21), for all followers at once.

    Parameters
    ----------
    x : array_like, shape (N, n)
        Follower states ``x_i1 … x_in``.
    xc : array_like, shape (N, n − 1)
        Filter states ``x_2c … x_nc``.
    x1d, x1d_dot : array_like, shape (N,)
        Each follower's estimate of the leader output (its DFTO) and its derivative.
    dhat : array_like, shape (N, n)
        Disturbance estimates ``d̂_ij`` (the FTDO).
    f, g : array_like, shape (N, n)
        ``f_ij(x̄_ij)`` and ``g_ij(x̄_ij)`` evaluated at the current state; ``g`` nonzero.
    gains : ControllerGains
    compensation : Compensation or sequence of Compensation
        One for every row, or one per row (length N): several controllers compared in one call,
        each on its own copy of the followers.

    Returns
    -------
    ControlOutput

    Raises
    ------
    DimensionError
        An array of the wrong shape (the message names it, expected vs actual).
    SpecError
        ``g`` has a zero entry, or ``gains``/``compensation`` has the wrong type.

    Examples
    --------
    Two integrators (``f = 0``, ``g = 1``, ``d̂ = 0``), ``e_1 = 1``: ``x_2d = −1 − 1 − 1 = −3``; the
    filter sits on it (``ξ_2 = 0``, ``ẋ_2c = 0``), ``e_2 = 0 − (−3) = 3`` and
    ``u = −2·3 − √3 − 3^{1.5} − g_1 e_1 = −13.9282``.

    >>> gains = ControllerGains(K=[[1, 1, 1], [2, 1, 1]], kappa=[[5, 1, 1]], tau=[0.1], mu1=0.5, mu2=1.5)
    >>> out = control([[1.0, 0.0]], [[-3.0]], [0.0], [0.0], [[0.0, 0.0]], [[0.0, 0.0]], [[1.0, 1.0]],
    ...               gains, NBCDC)
    >>> out.x_d.tolist(), out.e.tolist(), bool(out.xc_dot[0, 0] == 0), round(float(out.u[0]), 4)
    ([[-3.0]], [[1.0, 3.0]], True, -13.9282)
    """
    if not isinstance(gains, ControllerGains):
        raise SpecError("gains", f"expected a ControllerGains, got {type(gains).__name__}")
    if not isinstance(compensation, Compensation) and (isinstance(compensation, str)
                                                       or not isinstance(compensation, Sequence)):
        raise SpecError("compensation", f"expected a Compensation (NBCDC, CDN, ACDN, ASDE), got {compensation!r}")
    n = gains.n
    x = np.asarray(x, dtype=float)
    if x.ndim != 2 or x.shape[1] != n:
        raise DimensionError("x", f"expected shape (N, {n}) (one row per follower), got {x.shape}")
    N = x.shape[0]
    xc = _input("xc", xc, (N, n - 1), "filter states x_2c..x_nc per follower")
    x1d = _input("x1d", x1d, (N,), "one per follower")
    x1d_dot = _input("x1d_dot", x1d_dot, (N,), "one per follower")
    dhat, f, g = (_input(name, v, (N, n), "one row per follower") for name, v in (("dhat", dhat), ("f", f), ("g", g)))
    if np.any(g == 0):
        raise SpecError("g", "expected nonzero g_ij (the law divides by them), found a zero")
    K, kappa, tau, mu1, mu2 = gains.K, gains.kappa, gains.tau, gains.mu1, gains.mu2

    # Everything but ẋ_jc is known before the recursion: e_j = x_j − x_jc needs only the filter
    # states, so the feedback, f, coupling and compensation terms of all steps are one array each.
    e = x - np.column_stack([x1d, xc])
    comp = _compensate(compensation, e, dhat, gains.lambda_)
    coupling = np.zeros((N, n))
    # −g_{j−1} e_{j−1} cancels the cross term g_{j−1} e_{j−1} e_j of step j − 1 in Ẇ (33).
    coupling[:, 1:] = g[:, :-1] * e[:, :-1]
    known = -K[:, 0] * e - K[:, 1] * sig(e, mu1) - K[:, 2] * sig(e, mu2) - f - coupling - comp

    # The recursion: x_{j+1,d} needs ẋ_jc, which the filter of x_jc gives once x_jd is known.
    x_d, xc_dot = np.empty((N, n - 1)), np.empty((N, n - 1))
    v = (known[:, 0] + x1d_dot) / g[:, 0]
    for j in range(1, n):  # v = x_{j+1,d} (1-based) on entry; the filter of x_{j+1,c} is row j − 1
        x_d[:, j - 1] = v
        s = xc[:, j - 1] - v
        xc_dot[:, j - 1] = -(kappa[j - 1, 0] * sig(s, mu1) + kappa[j - 1, 1] * s
                             + kappa[j - 1, 2] * sig(s, mu2)) / tau[j - 1]
        v = (known[:, j] + xc_dot[:, j - 1]) / g[:, j]
    xi = xc - x_d
    return ControlOutput(u=v, x_d=x_d, xc_dot=xc_dot, e=e, xi=xi, comp=comp)


def initial_filter_state(x: ArrayLike, x1d: ArrayLike, x1d_dot: ArrayLike, dhat: ArrayLike, f: ArrayLike,
                         g: ArrayLike, gains: ControllerGains,
                         compensation: Compensation | Sequence[Compensation]) -> np.ndarray:
    """Filter states ``x_jc = x_jd`` (all ``ξ_j = 0``), shape (N, n − 1); the paper states no initial value.

    ``x_{j+1,d}`` depends only on the filters before it, so ``n − 1`` passes settle them in order.

    Examples
    --------
    >>> args = ([[1.0, 0.0, 0.0]], [0.0], [0.0], [[0.0] * 3], [[0.0] * 3], [[1.0] * 3], REMARK8_GAINS, ASDE)
    >>> xc = initial_filter_state(*args)
    >>> control(args[0], xc, *args[1:]).xi.tolist()
    [[0.0, 0.0]]
    """
    x = np.asarray(x, dtype=float)
    xc = np.zeros((x.shape[0] if x.ndim == 2 else 0, gains.n - 1))
    for k in range(gains.n - 1):
        xc[:, k] = control(x, xc, x1d, x1d_dot, dhat, f, g, gains, compensation).x_d[:, k]
    return xc


def lyapunov(e: ArrayLike, xi: ArrayLike) -> np.ndarray:
    """Theorem 3's ``W_i = ½Σ_j e_ij² + ½Σ_j ξ_ij²`` (32), over the last axis.

    Parameters
    ----------
    e : array_like, shape (..., n)
    xi : array_like, shape (..., n − 1)

    Returns
    -------
    numpy.ndarray, shape (...)

    Examples
    --------
    >>> lyapunov([[1.0, 2.0, 0.0], [0.0, 0.0, 0.0]], [[2.0, 0.0], [0.0, 1.0]]).tolist()
    [4.5, 0.5]
    """
    e, xi = np.asarray(e, dtype=float), np.asarray(xi, dtype=float)
    if e.ndim < 1 or xi.shape != e.shape[:-1] + (e.shape[-1] - 1,):
        raise DimensionError("xi", f"expected shape {e.shape[:-1] + (e.shape[-1] - 1,) if e.ndim else '(..., n-1)'} "
                                   f"(one filter error fewer than e {e.shape}), got {xi.shape}")
    return 0.5 * (np.sum(e**2, axis=-1) + np.sum(xi**2, axis=-1))
