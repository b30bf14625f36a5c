r"""li2025's UAV side: the distributed fixed-time estimator of the virtual leader and the formation law.

Every function is pure and vectorised: followers on the second-to-last axis of ``(..., N, k)``
arrays (``k = 3`` for ``(x, y, θ)``), any leading batch axes broadcast. The readings of the garbled
text are decided in docs/reconstruction/li2025.md; the equations, with li2025's numbers:

* errors (13): ``e = H x̂ − b x_0`` per coordinate, ``H = L + B`` of the whole follower graph;
* estimator (14)–(16), implicit in the neighbours' rates:
  ``H x̂̇ = b ẋ_0 − C sig^{1−1/m}(e) − D sig^{1+1/m}(e)`` (:class:`Estimator`), so that
  ``ė = −C sig^{1−1/m}(e) − D sig^{1+1/m}(e)`` (17) holds per follower, and ``e`` reaches 0 before
  ``T = π m/(2√(CD))`` (20), (22), (23) (Lemma 1, :meth:`Estimator.settling_times`);
* derived leader quantities (24)–(25): ``ŵ = θ̂̇``, ``v̂ = sgn(x̂̇ cos θ̂)(x̂̇² + ŷ̇²)^{1/2}``
  (:func:`derived_leader`);
* UAV kinematics (8): ``ẋ = v cos θ cos φ``, ``ẏ = v sin θ cos φ``, ``ż = v sin φ``, ``θ̇ = w``
  (:func:`uav_kinematics`), with our pitch ``φ = φ_a exp(−t/τ_φ)`` (:func:`pitch_profile`);
* local errors (26)–(29): ``z = p − p̂ − σ``, ``[x_e, y_e, θ_e] = R(θ) z`` (:func:`local_errors`),
  whose dynamics for ``φ = 0``, ``σ_θ = 0`` are (30)–(32):
  ``ẋ_e = w y_e + v − v̂ cos θ_e``, ``ẏ_e = −w x_e + v̂ sin θ_e``, ``θ̇_e = w − ŵ``;
* law (33)–(34): ``v = v̂ cos θ_e − μ1 tanh x_e``,
  ``w = ŵ − μ2 y_e v̂ (sin θ_e/θ_e)/(1 + x_e² + y_e²) − μ3 sig^{μ4}(θ_e)`` (:func:`formation_law`),
  which gives, with ``V2 = (μ2/2) log(1 + x_e² + y_e²) + θ_e²/2`` (:func:`lyapunov_v2`),
  ``V̇2 = −μ1μ2 x_e tanh x_e/(1 + x_e² + y_e²) − μ3|θ_e|^{μ4+1} ≤ 0`` (54) (Theorem 2: asymptotic,
  no time bound).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import scipy.linalg
from numpy.typing import ArrayLike
from scipy.linalg import get_lapack_funcs

from sims._arrays import sig
from stability._checks import finite_number
from stability.errors import DimensionError, SpecError
from stability.settling import SettlingTime, symmetric_fixed_time_bound

__all__ = ["Estimator", "estimator_rate", "derived_leader", "uav_kinematics", "local_errors", "formation_law",
           "lyapunov_v2", "pitch_profile"]

# Relative slack of the checks that H is symmetric and that its row sums are the pinning gains.
_GRAPH_TOL = 1e-9


def _real(name: str, value: ArrayLike) -> np.ndarray:
    """A finite float array; SpecError naming ``name`` otherwise."""
    if isinstance(value, float):                       # a number (gains, the leader's speed): no array to scan
        if not math.isfinite(value):
            raise SpecError(name, "expected finite values, found NaN or inf")
        return np.asarray(value)
    try:
        array = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise SpecError(name, f"expected a real array, got {value!r}") from None
    if not np.isfinite(array).all():
        raise SpecError(name, "expected finite values, found NaN or inf")
    return array


def _trailing(name: str, value: ArrayLike, trailing: tuple[int, ...], what: str) -> np.ndarray:
    """``_real`` whose last axes are ``trailing`` (``what`` says what they are, in the message)."""
    array = _real(name, value)
    n = len(trailing)
    if array.ndim < n or array.shape[array.ndim - n:] != trailing:
        shape = ", ".join(["..."] + [str(s) for s in trailing])
        raise DimensionError(name, f"expected shape ({shape}) ({what}), got {array.shape}")
    return array


def _broadcast(**arrays: tuple[np.ndarray, int]) -> tuple[int, ...]:
    """The common leading shape of ``name=(array, core_ndim)``; DimensionError naming the first misfit."""
    leads = [(name, array.shape[:array.ndim - core]) for name, (array, core) in arrays.items()]
    longest = max((lead for _, lead in leads), key=len)
    if all(lead == longest or not lead for _, lead in leads):    # the usual case: one shape and scalars
        return longest
    shape: tuple[int, ...] = ()
    for name, lead in leads:
        # the broadcasting rule on the shape tuples: np.broadcast_shapes costs more than the kernels it guards
        n = max(len(shape), len(lead))
        merged = []
        for a, b in zip((1,) * (n - len(shape)) + shape, (1,) * (n - len(lead)) + lead):
            if a != b and a != 1 and b != 1:
                raise DimensionError(name, f"leading shape {lead} does not broadcast with {shape}")
            merged.append(b if a == 1 else a)
        shape = tuple(merged)
    return shape


def _signed_power(x: np.ndarray, p: float, magnitude: np.ndarray | None = None) -> np.ndarray:
    """``sig^p(x)`` with ``sig^0 = sign`` (``magnitude``: ``|x|`` if already at hand)."""
    value = np.copysign((np.abs(x) if magnitude is None else magnitude) ** p, x)
    # sig(0, 0) would be |0|^0 sign 0 = ±1 in floating point; m = 1 makes p = 0, and sig^0 must be sign.
    return np.where(x == 0.0, 0.0, value) if p == 0.0 else value


def _gains(name: str, value: ArrayLike) -> np.ndarray:
    array = np.atleast_1d(_real(name, value))
    if array.ndim != 1:
        raise DimensionError(name, f"expected one gain per coordinate, got shape {array.shape}")
    if np.any(array <= 0.0):
        raise SpecError(name, f"expected gains > 0, got {array.tolist()}")
    array.setflags(write=False)
    return array


@dataclass(frozen=True, eq=False)
class Estimator:
    """The implicit fixed-time estimator (14)–(16) on a follower graph, ``H`` pre-factorised.

    Parameters
    ----------
    H : (N, N) array_like
        ``L + B`` of the follower graph: symmetric positive definite (Lemma 2), row sums ``b``.
    pinning : (N,) array_like
        ``b_i ≥ 0``.
    C, D : float or (k,) array_like
        Gains ``> 0`` per estimated coordinate (``k = 3`` for ``(x, y, θ)``, ``k = 1`` for one).
    m : float
        Exponent parameter, ``≥ 1`` (powers ``1 ∓ 1/m``; the reading's domain, docs/reconstruction/li2025.md).

    Raises
    ------
    DimensionError
        ``H`` not square, ``pinning`` not of length N, ``C`` and ``D`` of different lengths.
    SpecError
        ``H`` not symmetric or not positive definite, row sums of ``H`` not ``pinning``, a gain ``≤ 0``,
        ``m < 1``.

    Examples
    --------
    >>> from stability.li2025_problem import LI2025_PROBLEM
    >>> est = Estimator.from_problem(LI2025_PROBLEM)
    >>> [round(r.bound, 4) for r in est.settling_times()]  # π m/(2√(CD)) per coordinate
    [2.5651, 3.1416, 1.9335]
    >>> x0 = LI2025_PROBLEM.leader.state(0.0)
    >>> rate, e = est.rate(np.tile(x0[:3], (9, 1)), x0[:3], x0[3:6])  # estimates = leader: e = 0
    >>> bool(np.allclose(rate, x0[3:6])), float(abs(e).max())
    (True, 0.0)
    """

    H: Any
    pinning: Any
    C: Any
    D: Any
    m: float
    _factor: tuple = field(init=False, repr=False)
    _solve: Any = field(init=False, repr=False)         # LAPACK's potrs for the factor
    _b: np.ndarray = field(init=False, repr=False)      # pinning as a column
    _powers: tuple = field(init=False, repr=False)      # 1 − 1/m, 1 + 1/m

    def __post_init__(self) -> None:
        H = _real("H", self.H)
        if H.ndim != 2 or H.shape[0] != H.shape[1] or H.shape[0] == 0:
            raise DimensionError("H", f"expected a square (N, N) matrix, got shape {H.shape}")
        n = H.shape[0]
        scale = max(1.0, float(np.abs(H).max()))
        if np.abs(H - H.T).max() > _GRAPH_TOL * scale:
            raise SpecError("H", "expected a symmetric L + B (li2025's graph is undirected)")
        b = _real("pinning", self.pinning)
        if b.shape != (n,):
            raise DimensionError("pinning", f"expected shape ({n},) (one b_i per follower), got {b.shape}")
        if np.any(b < 0.0):
            raise SpecError("pinning", f"expected b_i >= 0, got {b.tolist()}")
        # H 1 = b is what makes x̂ = x_0 the fixed point of e = H x̂ − b x_0 = 0.
        if np.abs(H.sum(axis=1) - b).max() > _GRAPH_TOL * scale:
            raise SpecError("pinning", "expected the row sums of H = L + B to equal b")
        C, D = _gains("C", self.C), _gains("D", self.D)
        if C.shape != D.shape:
            raise DimensionError("D", f"expected {C.size} gains like C, got {D.size}")
        m = finite_number(self.m, "m", low=1.0, low_open=False)
        try:
            factor = scipy.linalg.cho_factor(H, lower=True)
        except np.linalg.LinAlgError:
            raise SpecError("H", "expected a positive definite L + B (a connected graph with a pinned "
                                 "follower, li2025 Lemma 2)") from None
        for name, value in (("H", H), ("pinning", b)):
            value.setflags(write=False)
            object.__setattr__(self, name, value)
        object.__setattr__(self, "C", C)
        object.__setattr__(self, "D", D)
        object.__setattr__(self, "m", m)
        object.__setattr__(self, "_factor", factor)
        object.__setattr__(self, "_solve", get_lapack_funcs(("potrs",), (factor[0],))[0])
        object.__setattr__(self, "_b", b[:, None])
        exponent = 1.0 / m
        object.__setattr__(self, "_powers", (1.0 - exponent, 1.0 + exponent))

    @classmethod
    def from_problem(cls, problem: Any) -> Estimator:
        """The estimator of a :class:`stability.li2025_problem.LiProblem` (whole follower graph, its ``UavGains``)."""
        gains = problem.uav
        return cls(problem.H, problem.pinning, gains.C, gains.D, gains.m)

    @property
    def n_followers(self) -> int:
        """``N``."""
        return self.H.shape[0]

    def errors(self, estimates: ArrayLike, leader_value: ArrayLike) -> np.ndarray:
        """``e = H x̂ − b x_0`` (13), shape (..., N, k)."""
        x_hat, x0 = self._inputs(estimates, leader_value, "leader_value")
        return np.einsum("ij,...jk->...ik", self.H, x_hat) - self.pinning[:, None] * x0[..., None, :]

    def rate(self, estimates: ArrayLike, leader_value: ArrayLike, leader_rate: ArrayLike
             ) -> tuple[np.ndarray, np.ndarray]:
        """``(x̂̇, e)``, each (..., N, k), for estimates (..., N, k) and the leader's value and rate (..., k)."""
        x_hat, x0 = self._inputs(estimates, leader_value, "leader_value")
        _, x0_rate = self._inputs(estimates, leader_rate, "leader_rate")
        return self.unchecked_rate(x_hat, x0, x0_rate)

    def unchecked_rate(self, x_hat: np.ndarray, x0: np.ndarray, x0_rate: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`rate` without the argument checks, for a closed loop's inner evaluations (float arrays).

        Non-finite values pass through (to the integrator's divergence check) instead of raising.
        """
        e = np.einsum("ij,...jk->...ik", self.H, x_hat) - self._b * x0[..., None, :]
        magnitude = np.abs(e)
        low, high = self._powers
        rhs = (self._b * x0_rate[..., None, :] - self.C * _signed_power(e, low, magnitude)
               - self.D * _signed_power(e, high, magnitude))
        # potrs is what cho_solve calls, without its checks and batching wrapper (ten times the solve's cost)
        if rhs.ndim == 2:
            return self._solve(self._factor[0], rhs, lower=True)[0], e
        # potrs wants the follower axis first: fold the batch and coordinate axes into columns.
        columns = np.moveaxis(rhs, -2, 0)
        solved, _ = self._solve(self._factor[0], columns.reshape(self.n_followers, -1), lower=True)
        return np.moveaxis(solved.reshape(columns.shape), 0, -2), e

    def settling_times(self) -> tuple[SettlingTime, ...]:
        """Lemma 1's bound per coordinate: ``V = e²/2`` obeys ``V̇ = −aV^c − bV^{2−c}`` with
        ``a = D 2^{1+k}``, ``b = C 2^{1−k}``, ``c = 1 + k``, ``k = 1/(2m)``, so ``T = π m/(2√(CD))``."""
        k = 1.0 / (2.0 * self.m)
        return tuple(symmetric_fixed_time_bound(d * 2.0 ** (1.0 + k), c * 2.0 ** (1.0 - k), 1.0 + k)
                     for c, d in zip(self.C.tolist(), self.D.tolist()))

    def _inputs(self, estimates: ArrayLike, leader: ArrayLike, leader_name: str) -> tuple[np.ndarray, np.ndarray]:
        k = self.C.size
        x_hat = _trailing("estimates", estimates, (self.n_followers, k), "followers × coordinates")
        x0 = _trailing(leader_name, leader, (k,), "one entry per coordinate")
        _broadcast(estimates=(x_hat, 2), **{leader_name: (x0, 1)})
        return x_hat, x0


def estimator_rate(H: ArrayLike, pinning: ArrayLike, estimates: ArrayLike, leader_value: ArrayLike,
                   leader_rate: ArrayLike, *, C: ArrayLike, D: ArrayLike, m: float) -> tuple[np.ndarray, np.ndarray]:
    """``(x̂̇, e)`` of the estimator (14)–(16): :meth:`Estimator.rate` of a one-off :class:`Estimator`.

    Factorises ``H`` on every call; a loop should build the :class:`Estimator` once.

    Examples
    --------
    Two followers in a line, follower 1 pinned; one coordinate (``C``, ``D`` scalars):

    >>> H = [[2.0, -1.0], [-1.0, 1.0]]
    >>> rate, e = estimator_rate(H, [1.0, 0.0], [[1.0], [1.0]], [0.0], [0.0], C=1.0, D=1.0, m=2.0)
    >>> e.ravel().tolist(), rate.ravel().round(6).tolist()  # H x̂̇ = −C sig^½(e) − D sig^{3/2}(e)
    ([1.0, 0.0], [-2.0, -2.0])
    """
    return Estimator(H, pinning, C, D, m).rate(estimates, leader_value, leader_rate)


def derived_leader(estimate_rates: ArrayLike, estimates: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """``(v̂, ŵ)`` of (24)–(25), each (..., N), from ``x̂̇`` and ``x̂`` of shape (..., N, 3).

    ``v̂ = sgn(x̂̇ cos θ̂)·√(x̂̇² + ŷ̇²)`` with ``sgn(0) = +1``, so that ``v̂`` is not zeroed when the
    estimated heading is vertical (``cos θ̂ = 0``) or ``x̂̇ = 0``; ``ŵ = θ̂̇``.

    Examples
    --------
    >>> from stability.li2025_problem import LeaderMotion
    >>> s = LeaderMotion(position=(0.0, 0.0), heading=2.0, speed=0.5, turn_rate=0.1).state(3.0)
    >>> v_hat, w_hat = derived_leader(s[3:6], s[:3])
    >>> round(float(v_hat), 12), round(float(w_hat), 12)
    (0.5, 0.1)
    """
    rates = _trailing("estimate_rates", estimate_rates, (3,), "x̂̇, ŷ̇, θ̂̇")
    x_hat = _trailing("estimates", estimates, (3,), "x̂, ŷ, θ̂")
    shape = _broadcast(estimate_rates=(rates, 1), estimates=(x_hat, 1))
    v_hat, w_hat = _derived_leader(rates, x_hat)
    return np.broadcast_to(v_hat, shape).copy(), np.broadcast_to(w_hat, shape).copy()


def _derived_leader(rates: np.ndarray, x_hat: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    sign = np.where(rates[..., 0] * np.cos(x_hat[..., 2]) < 0.0, -1.0, 1.0)
    return sign * np.hypot(rates[..., 0], rates[..., 1]), rates[..., 2]


def uav_kinematics(positions: ArrayLike, headings: ArrayLike, speed: ArrayLike, turn_rate: ArrayLike,
                   pitch: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """``(ṗ, θ̇)`` of (8): ``ṗ = v (cos θ cos φ, sin θ cos φ, sin φ)`` (..., N, 3) and ``θ̇ = w`` (..., N).

    (8) does not depend on the position; ``positions`` (..., N, 3) fixes the output's shape, and
    ``headings``, ``speed``, ``turn_rate``, ``pitch`` broadcast against ``positions[..., 0]``.

    Examples
    --------
    >>> p_dot, theta_dot = uav_kinematics([[0.0, 0.0, 1.0]], [math.pi / 2], 2.0, 0.1, math.pi / 6)
    >>> p_dot.round(6).tolist(), theta_dot.tolist()
    ([[0.0, 1.732051, 1.0]], [0.1])
    """
    p = _trailing("positions", positions, (3,), "x, y, z")
    values = {name: _real(name, value) for name, value in
              (("headings", headings), ("speed", speed), ("turn_rate", turn_rate), ("pitch", pitch))}
    shape = _broadcast(positions=(p, 1), **{name: (value, 0) for name, value in values.items()})
    if shape != p.shape[:-1]:
        raise DimensionError("positions", f"expected leading shape {shape} (broadcast of the inputs), "
                                          f"got {p.shape[:-1]}")
    theta, v, w, phi = (values[n] if values[n].shape == shape else np.broadcast_to(values[n], shape)
                        for n in ("headings", "speed", "turn_rate", "pitch"))
    return _kinematics(theta, v, w, phi)


def _kinematics(theta: np.ndarray, v: np.ndarray, w: np.ndarray, phi: Any) -> tuple[np.ndarray, np.ndarray]:
    planar = v * np.cos(phi)
    p_dot = np.stack([planar * np.cos(theta), planar * np.sin(theta), v * np.sin(phi)], axis=-1)
    return p_dot, np.array(w, dtype=float)


def _wrap(angle: np.ndarray) -> np.ndarray:
    """``angle`` in ``(−π, π]``."""
    return angle - 2.0 * np.pi * np.ceil((angle - np.pi) / (2.0 * np.pi))


def local_errors(positions_xy: ArrayLike, headings: ArrayLike, estimates: ArrayLike, offsets: ArrayLike
                 ) -> np.ndarray:
    """``[x_e, y_e, θ_e]`` of (26)–(29), (..., N, 3), ``θ_e`` wrapped to ``(−π, π]``.

    ``z = (x − x̂ − σx, y − ŷ − σy, θ − θ̂ − σθ)`` and ``[x_e, y_e, θ_e] = R(θ) z``,
    ``R = [[cos θ, sin θ, 0], [−sin θ, cos θ, 0], [0, 0, 1]]`` with ``θ`` the UAV's heading.
    Shapes: ``positions_xy`` (..., N, 2), ``headings`` (..., N), ``estimates`` and ``offsets`` (..., N, 3).

    Examples
    --------
    A UAV heading north, 1 m east of its slot: the error is 1 m to its right (``y_e = −1``).

    >>> local_errors([[1.0, 0.0]], [math.pi / 2], [[0.0, 0.0, math.pi / 2]], [[0.0, 0.0, 0.0]]).round(6).tolist()
    [[0.0, -1.0, 0.0]]
    """
    p = _trailing("positions_xy", positions_xy, (2,), "x, y")
    theta = _real("headings", headings)
    x_hat = _trailing("estimates", estimates, (3,), "x̂, ŷ, θ̂")
    sigma = _trailing("offsets", offsets, (3,), "σx, σy, σθ")
    _broadcast(positions_xy=(p, 1), headings=(theta, 0), estimates=(x_hat, 1), offsets=(sigma, 1))
    return _local_errors(p, theta, x_hat, sigma)


def _local_errors(p: np.ndarray, theta: np.ndarray, x_hat: np.ndarray, sigma: np.ndarray) -> np.ndarray:
    return np.stack(np.broadcast_arrays(*_frame(p, theta, x_hat, sigma)[:3]), axis=-1)


def _frame(p: np.ndarray, theta: np.ndarray, x_hat: np.ndarray, sigma: np.ndarray) -> tuple[np.ndarray, ...]:
    """``x_e, y_e, θ_e`` of (26)–(29), unstacked, then ``cos θ, sin θ``, which the kinematics (8) reuse."""
    zx = p[..., 0] - x_hat[..., 0] - sigma[..., 0]
    zy = p[..., 1] - x_hat[..., 1] - sigma[..., 1]
    c, s = np.cos(theta), np.sin(theta)
    return c * zx + s * zy, -s * zx + c * zy, _wrap(theta - x_hat[..., 2] - sigma[..., 2]), c, s


def _law_gain(name: str, value: float) -> float:
    return finite_number(value, name, low=0.0)


def formation_law(errors: ArrayLike, v_hat: ArrayLike, w_hat: ArrayLike, *, mu1: float, mu2: float, mu3: float,
                  mu4: float) -> tuple[np.ndarray, np.ndarray]:
    """``(v, w)`` of (33)–(34), each (..., N), for errors (..., N, 3) and ``v̂``, ``ŵ`` broadcasting to (..., N).

    ``v = v̂ cos θ_e − μ1 tanh x_e`` and
    ``w = ŵ − μ2 y_e v̂ (sin θ_e/θ_e)/(1 + x_e² + y_e²) − μ3 sig^{μ4}(θ_e)``, ``sin θ_e/θ_e = 1`` at 0.

    Examples
    --------
    >>> v, w = formation_law([[0.0, 0.0, 0.0]], 0.5, 0.02, mu1=18.0, mu2=0.2, mu3=1.5, mu4=0.5)
    >>> v.tolist(), w.tolist()  # on the slot: the leader's own speed and turn rate
    ([0.5], [0.02])
    """
    err = _trailing("errors", errors, (3,), "x_e, y_e, θ_e")
    v_ref, w_ref = _real("v_hat", v_hat), _real("w_hat", w_hat)
    _broadcast(errors=(err, 1), v_hat=(v_ref, 0), w_hat=(w_ref, 0))
    mu1, mu2, mu3, mu4 = (_law_gain(n, g) for n, g in (("mu1", mu1), ("mu2", mu2), ("mu3", mu3), ("mu4", mu4)))
    return _formation_law(err[..., 0], err[..., 1], err[..., 2], v_ref, w_ref, mu1, mu2, mu3, mu4)


def _formation_law(xe: np.ndarray, ye: np.ndarray, te: np.ndarray, v_ref: np.ndarray, w_ref: np.ndarray, mu1: float,
                   mu2: float, mu3: float, mu4: float) -> tuple[np.ndarray, np.ndarray]:
    v = v_ref * np.cos(te) - mu1 * np.tanh(xe)
    # np.sinc(x) = sin(πx)/(πx) is 1 at 0: the removable singularity of sin θ_e/θ_e.
    w = w_ref - mu2 * ye * v_ref * np.sinc(te / np.pi) / (1.0 + xe * xe + ye * ye) - mu3 * sig(te, mu4)
    return v, w


def lyapunov_v2(errors: ArrayLike, mu2: float) -> np.ndarray:
    """Theorem 2's ``V2 = (μ2/2) log(1 + x_e² + y_e²) + θ_e²/2``, (..., N), for errors (..., N, 3).

    Examples
    --------
    >>> float(lyapunov_v2([[math.sqrt(math.e - 1.0), 0.0, 1.0]], 0.2)[0])
    0.6
    """
    err = _trailing("errors", errors, (3,), "x_e, y_e, θ_e")
    mu2 = _law_gain("mu2", mu2)
    return 0.5 * mu2 * np.log1p(err[..., 0] ** 2 + err[..., 1] ** 2) + 0.5 * err[..., 2] ** 2


def pitch_profile(t: ArrayLike, amplitude: float, time_constant: float) -> np.ndarray:
    """Our pitch ``φ(t) = φ_a exp(−t/τ_φ)`` (§5 gives none): a climb that levels off; shape of ``t``.

    Examples
    --------
    >>> pitch_profile([0.0, 20.0], 0.3, 20.0).round(4).tolist()
    [0.3, 0.1104]
    """
    times = _real("t", t)
    amplitude = finite_number(amplitude, "amplitude", low=-math.pi / 2, high=math.pi / 2)
    tau = finite_number(time_constant, "time_constant", low=0.0)
    return amplitude * np.exp(-times / tau)
