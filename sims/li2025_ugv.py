r"""li2025's UGVs (§3.2, §4.2): the plant (11), the controller (49), the adaptive laws (50)–(51), ref. [11]'s baseline.

* plant (11): ``ẍ_i = sat(u_i) + q_i ϕ(x_i, ẋ_i) + ϖ_i(t)`` with the attack ``ϕ = A sin(x_i + ẋ_i)``
  per axis (:func:`ugv_acceleration`);
* controller (49): :func:`controller_rhs` and :class:`UgvLaw`; adaptive laws (50)–(51):
  :func:`adaptive_rates`.

The manifold (38) and its pieces (RPF (35), errors (37), ``h`` (41)) are in :mod:`sims.li2025_ugv_law`;
the readings in docs/reconstruction/li2025.md §"The UGVs". Arrays are ``(..., N, 2)`` (batch, UGVs,
axes).

**Sign convention.** With ``C_i = diag(cosh e2_i)`` and ``ϕ = A sin(x + ẋ)`` the attack, (37)
gives ``ė1 = e2`` and ``ė2 = H_g(sat(u) + qϕ + ϖ) − b ẍ_0`` (``H_g 1 = b``), so (38) differentiates to

.. math:: \dot s_i = K_1 C_i^{-2}\bigl[(H_g u)_i + \Theta_i\bigr] + g_i\nu_1 e_{2i} + g_2\nu_2 e_{2i}
          + \dot g_i \operatorname{sig}^{\mu_1}(e_{1i}),
   \qquad \Theta = H_g(\operatorname{sat}(u) - u + q\phi + \varpi) - b\,\ddot x_0 .

(49) sets ``H_g u = RHS``, ``RHS_i = −C_i²/K1 [α2 sig^{p2}(s_i) + β2 sig^{q2}(s_i) + ġ_i sig^{μ1}(e1_i)
+ g_i ν1 e2_i + g2 ν2 e2_i + ς̂_i s_i/‖s_i‖] − ϕ̂_i`` (:func:`controller_rhs`), which leaves

.. math:: \dot s_i = -\alpha_2\operatorname{sig}^{p_2}(s_i) - \beta_2\operatorname{sig}^{q_2}(s_i)
          - \hat\varsigma_i \frac{s_i}{\lVert s_i\rVert} + K_1 C_i^{-2}(\Theta_i - \hat\phi_i),

the sliding dynamics of (58). So ``ϕ̂_i`` estimates the acceleration-level lumped term ``Θ_i``
(it enters outside ``K1 C^{-2}``, as printed), and (51) ``ϕ̂̇ = τ C^{-2} s − μ_g ϕ̂`` is an
integral action of the right sign: a persistent ``Θ_i > 0`` drives ``s_i`` up, hence ``ϕ̂_i`` up.
Its gain is ``τ``, not ``τK1``: ``V3`` weights ``ϕ̂ᵀϕ̂`` by ``K1/τ``, and
``(K1/τ)ϕ̂ᵀ(τC^{-2}s) = K1 ϕ̂ᵀC^{-2}s`` is exactly the cross term ``−K1 sᵀC^{-2}ϕ̂`` of ``sᵀṡ``.

**The leader's acceleration.** ``ẍ_0`` is known to the pinned UGVs, but (43)–(47) lump ``b_i u_0``
into the unknown ``Θ_i``, and (49) has no ``ẍ_0`` term: we follow the paper, so ``b_i ẍ_0`` is
left to ``ϕ̂`` (proposed) or ``ς̂`` (baseline). For the default leader ``‖ẍ_0‖ = v0 w0 = 0.01``.

**The implicit solve.** (49) is printed as ``u_i = (Σ_j a_ij u_j + RHS_i)/(d_i + b_i)``: each input
needs the neighbours' inputs at the same instant, i.e. the linear system ``H_g u = RHS``. It is
solved exactly with ``H_g⁻¹`` (``H_g`` is nonsingular: connected UGV block, one UGV pinned). As a
distributed exchange, that fixed point is what repeated rounds of the printed formula (Jacobi
iteration) converge to, since ``H_g`` is irreducibly diagonally dominant.

**Variants** of :class:`UgvLaw`:

* ``"proposed"``: (49)–(51) as above;
* ``"baseline"``: ref. [11] as §5.2 describes it ("only external disturbances considered"): the
  same manifold with the RPF and the same adaptive robust term ``ς̂`` (which adapts to the
  disturbance bound), but no attack compensation: ``ϕ̂ ≡ 0`` and (51) off. Neither variant models
  the saturation: its deficiency ``sat(u) − u`` is part of ``Θ``.

Controller state per UGV (``state_size = 3``): ``[ς̂_i, ϕ̂_i,x, ϕ̂_i,y]``.

**What the readings give in closed loop** (tests/sims/test_li2025_ugv.py, the expected failures):

* ``|K1 tanh(e2)| < K1``, so ``s = 0`` is reachable only where ``|g_i sig^{μ1}(e1) + g2 h(e1)| < K1``
  per axis, i.e. ``|e1| ≲ (K1/g2)^{1/μ2} ≈ 2.07`` with ``g2 = 6`` (Table 3's ``K2``). Table 1's start
  has ``|e1|`` up to 24: (49) then forces ``e2`` to grow without bound (``cosh²(e2)`` in ``u``; a
  finite escape on the exact plant), the saturated UGVs speed up and two of them reach ``R_in`` at
  ``t ≈ 1.4 s``, in both variants.
* The RPF enters (38) only as the scalar gain ``g_i`` on ``sig^{μ1}(e1)``: it has no repulsive
  direction, so it does not keep the UGVs apart by itself.
* Near the formation, with the exact plant, the proposed law settles the formation under the attack;
  with ``ū = 5`` and the gain ``τK1 = 40`` we first read for (51), the integral action ``ϕ̂`` wound up while the input saturates and the
  error grows. The baseline stays bounded there (``|e1| ~ 0.5``).

Non-finite states and commands pass through :meth:`UgvLaw.command` and :func:`ugv_acceleration`
without an error or a warning, so that an integrator sees (and reports) the blow-up.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from sims.li2025_ugv_law import _errors, _gain, _gains, _h_slope, _manifold, _matching, planar
from sims.saturation import saturate
from stability._checks import finite_number
from stability.errors import DimensionError, SpecError
from stability.li2025_problem import N_UAV, N_UGV, LiProblem, UgvGains

__all__ = ["ugv_acceleration", "UgvLaw", "UgvSignals", "controller_rhs", "adaptive_rates", "VARIANTS"]

#: ``"proposed"``: li2025 (49)–(51); ``"baseline"``: ref. [11], no attack compensation (module doc).
VARIANTS = ("proposed", "baseline")


# ------------------------------------------------------------------------------------------------ plant (11)
def ugv_acceleration(t: float, positions: ArrayLike, velocities: ArrayLike, command: ArrayLike, *,
                     saturation: float | None, attack_amplitude: float, attacked: ArrayLike = 1.0,
                     disturbance: Sequence[Sequence[Any]] | None = None) -> np.ndarray:
    """``ẍ_i = sat(u_i) + q_i A sin(x_i + ẋ_i) + ϖ_i(t)``, li2025 (11), (..., N, 2).

    Parameters
    ----------
    t : float
    positions, velocities, command : (..., N, 2)
    saturation : float or None
        ``ū`` of ``sat`` (``None``: no saturation, the exact plant).
    attack_amplitude : float
        ``A`` of the attack ``ϕ = A sin(x_i,1 + x_i,2)`` (§5: 0.5), applied per axis.
    attacked : float or (N,)
        ``q_i(t)`` (ours: 1, the worst case).
    disturbance : N×2 callables of ``t``, optional
        ``ϖ_i`` per axis, e.g. ``LiProblem.ugv_disturbance``; ``None`` for none.

    Examples
    --------
    >>> x, v = np.zeros((1, 2)), np.array([[np.pi / 2, 0.0]])
    >>> ugv_acceleration(0.0, x, v, [[9.0, -1.0]], saturation=5.0, attack_amplitude=0.5).tolist()
    [[5.5, -1.0]]
    """
    t = finite_number(t, "t")
    # non-finite states pass through (so does the law's command): an integrator must see a blow-up
    x, v, u = (planar(name, value, finite=False) for name, value in
               (("positions", positions), ("velocities", velocities), ("command", command)))
    _matching(("positions", "velocities", "command"), (x, v, u))
    n = x.shape[-2]
    amplitude = finite_number(attack_amplitude, "attack_amplitude", low=0.0, low_open=False)
    q = np.asarray(attacked, dtype=float)
    if q.ndim > 1 or q.size not in (1, n) or not np.all(np.isfinite(q)):
        raise DimensionError("attacked", f"expected a finite number or {n} numbers q_i, got {attacked!r}")
    applied = u if saturation is None else saturate(u, saturation)
    with np.errstate(invalid="ignore"):                # sin(inf) is NaN, which is the point
        acceleration = _plant(x, v, applied, q.reshape(-1, 1) * amplitude)
    if disturbance is not None:
        acceleration = acceleration + _disturbance(t, disturbance, n)
    return acceleration


def _plant(x: np.ndarray, v: np.ndarray, applied: np.ndarray, attack: Any) -> np.ndarray:
    """(11) without the disturbance, unchecked: ``sat(u) + q_i A sin(x + ẋ)`` (``applied = sat(u)``, ``attack = q_i A``)."""
    return applied + attack * np.sin(x + v)


def _disturbance(t: float, disturbance: Sequence[Sequence[Any]], n: int) -> np.ndarray:
    rows = list(disturbance) if isinstance(disturbance, (tuple, list)) else None
    if rows is None or len(rows) != n or any(not isinstance(r, (tuple, list)) or len(r) != 2 for r in rows):
        raise DimensionError("disturbance", f"expected {n} rows of 2 functions of t, got {disturbance!r}")
    if not all(callable(f) for row in rows for f in row):
        raise SpecError("disturbance", "expected functions of t (e.g. SinusoidSum)")
    return np.array([[float(f(t)) for f in row] for row in rows])


# ------------------------------------------------------------------------------------------------ controller (49)
@dataclass(frozen=True)
class UgvSignals:
    """The law's signals at one time, each (..., N, 2) unless noted."""

    e1: np.ndarray        #: formation position error (37)
    e2: np.ndarray        #: formation velocity error (37)
    s: np.ndarray         #: sliding variable (38)
    g: np.ndarray         #: ``g_i = g0 + Σ_j J_ij``, (..., N)
    g_rate: np.ndarray    #: ``ġ_i``, (..., N)
    rhs: np.ndarray       #: the right-hand side of ``H_g u = RHS`` (49)


def _unit(s: np.ndarray, norm: np.ndarray | None = None) -> np.ndarray:
    """``s_i/‖s_i‖`` per UGV, 0 where ``s_i = 0`` (the sign function's value chosen at its jump)."""
    norm = (_norm(s) if norm is None else norm)[..., None]
    # np.zeros, not zeros_like: a third of the cost, on the loop's (2, 3, 2) arrays
    return np.divide(s, norm, out=np.zeros(s.shape), where=norm > 0)


def _norm(s: np.ndarray) -> np.ndarray:
    return np.sqrt(s[..., 0] ** 2 + s[..., 1] ** 2)


# The kernels take the pieces that (38), (49) and (50)–(51) share, when the caller has them already:
# magnitude = |e1|, sig_e1 = sig^{μ1}(e1), cosh2 = cosh²(e2), norm = ‖s_i‖.
def _rhs(e1: np.ndarray, e2: np.ndarray, s: np.ndarray, g: np.ndarray, g_rate: np.ndarray, varsigma: np.ndarray,
         phi: np.ndarray, gains: UgvGains, *, magnitude: np.ndarray | None = None, sig_e1: np.ndarray | None = None,
         cosh2: np.ndarray | None = None, norm: np.ndarray | None = None) -> np.ndarray:
    magnitude = np.abs(e1) if magnitude is None else magnitude
    sig_e1 = np.copysign(magnitude ** gains.mu1, e1) if sig_e1 is None else sig_e1     # sig(e1, μ1)
    cosh2 = np.cosh(e2) ** 2 if cosh2 is None else cosh2
    nu1 = gains.mu1 * magnitude ** (gains.mu1 - 1.0)
    nu2 = _h_slope(e1, gains.mu2, gains.r0, gains.delta, magnitude)
    size = np.abs(s)
    bracket = (gains.alpha2 * np.copysign(size ** gains.p2, s) + gains.beta2 * np.copysign(size ** gains.q2, s)
               + g_rate[..., None] * sig_e1 + g[..., None] * nu1 * e2 + gains.g2 * nu2 * e2
               + varsigma[..., None] * _unit(s, norm))
    return -cosh2 / gains.K1 * bracket - phi


def _rates(s: np.ndarray, e2: np.ndarray, varsigma: np.ndarray, phi: np.ndarray, gains: UgvGains, *,
           cosh2: np.ndarray | None = None, norm: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    varsigma_rate = gains.k1 * (_norm(s) if norm is None else norm) - 2.0 * gains.k1 * gains.k2 * varsigma
    phi_rate = gains.tau * s / (np.cosh(e2) ** 2 if cosh2 is None else cosh2) - gains.mu_g * phi
    return varsigma_rate, phi_rate


def _adaptive_parts(varsigma: ArrayLike, phi: ArrayLike, n: int) -> tuple[np.ndarray, np.ndarray]:
    phi = planar("phi", phi, n)
    try:
        varsigma = np.asarray(varsigma, dtype=float)
    except (TypeError, ValueError):
        raise SpecError("varsigma", f"expected real numbers, got {varsigma!r}") from None
    if varsigma.shape != phi.shape[:-1]:
        raise DimensionError("varsigma", f"expected shape {phi.shape[:-1]} (one ς̂_i per UGV), got {varsigma.shape}")
    if not np.all(np.isfinite(varsigma)):
        raise SpecError("varsigma", "expected finite values, found NaN or inf")
    return varsigma, phi


def _per_ugv(name: str, value: ArrayLike, shape: tuple[int, ...]) -> np.ndarray:
    try:
        array = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise SpecError(name, f"expected real numbers, got {value!r}") from None
    if array.shape != shape:
        raise DimensionError(name, f"expected shape {shape} (one per UGV), got {array.shape}")
    if np.any(np.isnan(array)):
        raise SpecError(name, "expected numbers, found NaN")
    return array


def _same_shape(reference: np.ndarray, **arrays: ArrayLike) -> list[np.ndarray]:
    out = []
    for name, value in arrays.items():
        array = planar(name, value)
        if array.shape != reference.shape:
            raise DimensionError(name, f"expected the shape of e1 {reference.shape}, got {array.shape}")
        out.append(array)
    return out


def controller_rhs(e1: ArrayLike, e2: ArrayLike, s: ArrayLike, g: ArrayLike, g_rate: ArrayLike,
                   varsigma: ArrayLike, phi: ArrayLike, gains: UgvGains) -> np.ndarray:
    """``RHS`` of li2025 (49) (``H_g u = RHS``), (..., N, 2); module doc for the sign derivation.

    ``g``, ``g_rate``, ``varsigma`` are (..., N); ``ν1 = μ1|e1|^{μ1−1}``, ``ν2 = h'(e1)`` per axis.

    Examples
    --------
    On the manifold at rest with no estimate, nothing to do; ``ϕ̂`` passes straight through:

    >>> z = np.zeros((1, 2))
    >>> controller_rhs(z, z, z, [0.01], [0.0], [0.0], [[0.5, -1.0]], UgvGains()).tolist()
    [[-0.5, 1.0]]
    """
    e1 = planar("e1", e1)
    e2, s = _same_shape(e1, e2=e2, s=s)
    n = e1.shape[-2]
    g, g_rate = (_per_ugv(name, value, e1.shape[:-1]) for name, value in (("g", g), ("g_rate", g_rate)))
    varsigma, phi = _adaptive_parts(varsigma, phi, n)
    return _rhs(e1, e2, s, g, g_rate, varsigma, phi, _gains(gains))


def adaptive_rates(s: ArrayLike, e2: ArrayLike, varsigma: ArrayLike, phi: ArrayLike,
                   gains: UgvGains) -> tuple[np.ndarray, np.ndarray]:
    """``ς̂̇_i = k1‖s_i‖ − 2k1k2 ς̂_i`` (50) and ``ϕ̂̇_i = τ cosh^{−2}(e2_i) ⊙ s_i − μ_g ϕ̂_i`` (51).

    Returns (..., N) and (..., N, 2).

    Examples
    --------
    >>> rate, phi_rate = adaptive_rates([[3.0, 4.0]], [[0.0, 0.0]], [0.1], [[0.0, 1.0]], UgvGains())
    >>> rate.tolist(), phi_rate.tolist()   # 5·5 − 50·0.1;  5·s − 0.1 ϕ̂
    ([20.0], [[15.0, 19.9]])
    """
    s = planar("s", s)
    (e2,) = _same_shape(s, e2=e2)
    varsigma, phi = _adaptive_parts(varsigma, phi, s.shape[-2])
    return _rates(s, e2, varsigma, phi, _gains(gains))


class UgvLaw:
    """li2025's distributed adaptive sliding-mode law for the three UGVs of a :class:`LiProblem` (module doc).

    Parameters
    ----------
    problem : LiProblem
    variant : {"proposed", "baseline"}

    Attributes
    ----------
    H : (3, 3)
        ``H_g = L_g + B_g`` of the UGV block (rows/columns 7–9 of the follower graph).
    state_size : int
        Controller states per UGV, 3: ``[ς̂_i, ϕ̂_i,x, ϕ̂_i,y]``.

    Examples
    --------
    >>> from stability.li2025_problem import LI2025_PROBLEM as P
    >>> law = UgvLaw(P)
    >>> u, signals = law.command(0.0, P.ugv_positions, P.ugv_velocities, np.zeros((3, law.state_size)))
    >>> bool(np.allclose(law.H @ u, signals.rhs)), law.adaptation(signals, np.zeros((3, 3))).shape
    (True, (3, 3))
    >>> UgvLaw(P, variant="ref11")
    Traceback (most recent call last):
    ...
    stability.errors.SpecError: variant: expected one of ('proposed', 'baseline'), got 'ref11'
    """

    state_size = 3

    def __init__(self, problem: LiProblem, *, variant: str = "proposed") -> None:
        if not isinstance(problem, LiProblem):
            raise SpecError("problem", f"expected a LiProblem, got {type(problem).__name__}")
        if variant not in VARIANTS:
            raise SpecError("variant", f"expected one of {VARIANTS}, got {variant!r}")
        self.problem, self.variant, self.gains = problem, variant, problem.ugv
        self.H = problem.H_ugv
        self._H_inverse = np.linalg.inv(self.H)
        self.offsets = np.array(problem.ugv_offsets)
        ugv = slice(N_UAV, N_UAV + N_UGV)
        self.adjacency, self.pinning = np.array(problem.adjacency)[ugv, ugv], np.array(problem.pinning)[ugv]

    def _adaptive(self, adaptive: ArrayLike) -> np.ndarray:
        try:
            array = np.asarray(adaptive, dtype=float)
        except (TypeError, ValueError):
            raise SpecError("adaptive", f"expected a real array, got {adaptive!r}") from None
        if array.ndim < 2 or array.shape[-2:] != (N_UGV, self.state_size):
            raise DimensionError("adaptive", f"expected shape (..., {N_UGV}, {self.state_size}) "
                                             f"(per UGV [ς̂, ϕ̂x, ϕ̂y]), got {array.shape}")
        return array

    def command(self, t: float, positions: ArrayLike, velocities: ArrayLike,
                adaptive: ArrayLike) -> tuple[np.ndarray, UgvSignals]:
        """The commanded ``u`` (..., 3, 2) of (49) (before saturation) and the signals it used.

        ``ϕ̂`` is ignored (taken as 0) by the baseline.
        """
        t = finite_number(t, "t")
        x = planar("positions", positions, N_UGV, finite=False)
        v = planar("velocities", velocities, N_UGV, finite=False)
        with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
            return self.unchecked_step(self.problem.leader.state(t), x, v, self._adaptive(adaptive))[:2]

    def unchecked_step(self, leader: np.ndarray, x: np.ndarray, v: np.ndarray, adaptive: np.ndarray
                       ) -> tuple[np.ndarray, UgvSignals, np.ndarray, np.ndarray]:
        """:meth:`command` and :meth:`adaptation` in one pass: ``(u, signals, ς̂̇ (..., 3), ϕ̂̇ (..., 3, 2))``.

        For a closed loop's inner evaluations: no argument checks (float arrays; ``leader`` is the
        leader's state (8,) at the time, ``LeaderMotion.state``), and the pieces that (38), (49) and
        (50)–(51) share are computed once. A collision (``J = ∞``) or a ``cosh²`` overflow gives inf
        or NaN: the caller silences those warnings (``np.errstate``), the integrator reports the blow-up.
        """
        gains = self.gains
        e1, e2 = _errors(x, v, leader[0:2], leader[3:5], self.offsets, self.H)
        g, g_rate = _gain(x, v, gains.g0, gains.R_in, gains.R_out, gains.rho)
        magnitude = np.abs(e1)
        sig_e1 = np.copysign(magnitude ** gains.mu1, e1)
        s = _manifold(e1, e2, g, gains, magnitude, sig_e1)
        cosh2, norm = np.cosh(e2) ** 2, _norm(s)
        varsigma, phi = adaptive[..., 0], adaptive[..., 1:]
        compensation = phi if self.variant == "proposed" else np.zeros_like(phi)   # the baseline has no ϕ̂
        rhs = _rhs(e1, e2, s, g, g_rate, varsigma, compensation, gains, magnitude=magnitude, sig_e1=sig_e1,
                   cosh2=cosh2, norm=norm)
        varsigma_rate, phi_rate = _rates(s, e2, varsigma, phi, gains, cosh2=cosh2, norm=norm)
        if self.variant == "baseline":
            phi_rate = np.zeros_like(phi_rate)
        return self._H_inverse @ rhs, UgvSignals(e1, e2, s, g, g_rate, rhs), varsigma_rate, phi_rate

    def adaptation(self, signals: UgvSignals, adaptive: ArrayLike) -> np.ndarray:
        """``d adaptive/dt`` (..., 3, 3): (50) for ``ς̂``, (51) for ``ϕ̂`` (0 for the baseline)."""
        if not isinstance(signals, UgvSignals):
            raise SpecError("signals", f"expected the UgvSignals of command(), got {type(signals).__name__}")
        adaptive = self._adaptive(adaptive)
        with np.errstate(over="ignore", invalid="ignore"):
            varsigma_rate, phi_rate = _rates(signals.s, signals.e2, adaptive[..., 0], adaptive[..., 1:], self.gains)
        if self.variant == "baseline":
            phi_rate = np.zeros_like(phi_rate)
        return np.concatenate([varsigma_rate[..., None], phi_rate], axis=-1)
