r"""The two observers of xiong2025: the distributed fixed-time observer (DFTO, eq. (4)) and the
fixed-time disturbance observer (FTDO, eqs. (7)–(8)), as right-hand sides on arrays.

``⌈x⌋^p = |x|^p sign x``.  The text lost minus signs, absolute values and sig-powers; the readings
below are rebuilt from the proofs (collected in docs/reconstruction/xiong2025.md).

**DFTO** (§3.1, from ref. [38], Tan & Hu).  Follower ``i`` estimates the leader's state ``x_0``
(``n`` channels) with ``x̂^i_0``; its local error in channel ``k`` is
``ξ^i_k = Σ_j a_ij (x̂^i_0k − x̂^j_0k) + b_i (x̂^i_0k − x_0k)``, i.e. ``ξ_k = (L + B) x̃_k``, and

.. math::
   \dot{\hat x}^i_{0k} = -α_k ⌈ξ^i_k⌋^{1-1/μ} - β_k ⌈ξ^i_k⌋^{1+1/μ}
       + f_{0k}(\bar{\hat x}^i_{0k}) + g_{0k}(\bar{\hat x}^i_{0k})\,\hat x^i_{0,k+1}
       - γ_k \operatorname{sign}(ξ^i_k) S_k ,\qquad
   S_k = \sum_{m=1}^{k}\sum_{l=1}^{N} |ξ^l_m| ,

and in the last channel ``g_{0n}x̂_{0,n+1}`` is replaced by ``−c_n sign(ξ^i_n)``, which dominates the
unknown ``g_{0n}u_0``.  Readings: every correction term stabilising (minus); the γ term's printed
``Σ_{m=1}^{k} Σ_{i=1}^{N} Σ_{j} a_ij(x̂^i_0m − x̂^j_0m) + b_i(x̂^i_0m − x_0m)`` is the ℓ1 norm
``S_k = Σ_{m≤k} ‖ξ_m‖_1`` over **all** followers and the channels up to ``k`` (absolute values
lost): only then does Theorem 1's condition ``γ_k λ_min(L+B) ≥ ν_f0k + ν_g0k x^max_{0,k+1}``
follow, from ``S_k ≥ λ_min(L+B) ‖x̃̄^i_k‖`` for every ``i``, the Lipschitz bound of the model
mismatch.  The last channel's printed ``sign(Σ_j a_ij(x̂^i_0k − x̂^j_0k) + b_i x̃^i_0k)`` is
``sign(ξ^i_n)``.  ``S_k`` needs every follower's error, so the observer is not distributed as
printed; ``gamma_sum="local"`` uses ``Σ_{m≤k} |ξ^i_m|`` instead (implementable, not covered by
Theorem 1).

**FTDO** (§3.2, eqs. (7)–(8)), per follower ``i`` and channel ``j``, order ``l``, with
``e = z_1 − x_ij``:

.. math::
   \dot z_m = z_{m+1} - k_{2m-1}⌈e⌋^{ρ_m} - k_{2m}⌈e⌋^{ϱ_m}
       \ (+\,f_{ij} + g_{ij}x_{i,j+1} \text{ for } m = 1), \qquad
   \dot z_l = -k_{2l-1}⌈e⌋^{ρ_l} - k_{2l}⌈e⌋^{ϱ_l},

``ρ_m = mρ − (m − 1)``, ``ϱ_m = mϱ − (m − 1)`` (printed "ρ_i = iρ − (i − 1)"); ``g_in u_i`` in the
last channel; ``z_2`` estimates ``d_ij`` and ``z_{m}`` its derivative ``d_ij^{(m−2)}``.  The
estimation errors ``χ_1 = x − z_1``, ``χ_m = d^{(m−2)} − z_m`` then obey Theorem 2's
``χ̇_m = χ_{m+1} − k_{2m−1}⌈χ_1⌋^{ρ_m} − k_{2m}⌈χ_1⌋^{ϱ_m}``, ``χ̇_l = … + d^{(l−1)}``.
``A1`` (``k_1, k_3, …``) and ``A2`` (``k_2, k_4, …``) are companion matrices (:func:`ftdo_matrices`).

Shapes: DFTO ``xhat (N, n)``, FTDO ``z (N, n, l)``; leading axes beyond these are independent
copies (a batch of runs).  Non-finite values pass through (the engine reports divergence).

Integration (measured, tests/sims/test_xiong2025_observers.py): the FTDO with the paper's gains is
not stiff for explicit RK4 — by homogeneity its local eigenvalues grow only like ``|e|^{−0.2}`` as
``e → 0`` (and like ``|e|^{0.2}`` for large ``e``), and RK4 at ``dt = 5e-3`` and ``1e-3`` give the same estimates to 3 digits.  In a ROS2 loop leave the
FTDO out of ``J`` (``J = 0`` there is Heun's method, as accurate as RK4 here); its Jacobian is
unbounded as ``e → 0``, and putting it (clipped) in ``J`` over-damps the estimates (at ``dt = 1e-3``
the error of ``d̂_i1`` doubles, that of ``d̂_i3`` grows from 8e-6 to 0.25).  The DFTO is stiff for
large errors (``β⌈ξ⌋^{1.5}``): RK4 at ``dt = 1e-3`` diverges from errors of ``1e4``; its sign terms
chatter at a level ``∝ dt`` (``max |x̃| ≈ 4e-4`` at ``dt = 2.5e-4`` with Remark 8's gains).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np
from numpy.typing import ArrayLike

from sims._arrays import sig
from stability._checks import finite_number
from stability.errors import DimensionError, SpecError
from stability.xiong2025_example import XIONG2025_NETWORK, XIONG2025_PARAMETERS, leader_gain_lambda_min, \
    xiong2025_parameters

__all__ = ["DFTOGains", "DFTO", "dfto_rhs", "LAMBDA_MIN", "FTDO", "ftdo_rhs", "ftdo_initial", "PAPER_FTDO_GAINS"]

#: ``f0(k, x̄) -> (..., N)`` with ``x̄`` of shape ``(..., N, k)``; ``g0`` alike (may return a scalar).
ModelFunction = Callable[[int, np.ndarray], ArrayLike]

#: λ_min(L + B) of the §4 graph, computed (0.133802; the paper prints 0.1338).
LAMBDA_MIN = leader_gain_lambda_min(XIONG2025_NETWORK)
#: FTDO gains of Remark 8, ``k_1 … k_8`` (l = 4): ``s⁴ + 24s³ + 216s² + 864s + 1296 = (s + 6)⁴``.
PAPER_FTDO_GAINS = XIONG2025_PARAMETERS.k


def _array(name: str, value: ArrayLike, shape: tuple[int, ...], what: str) -> np.ndarray:
    array = np.asarray(value, dtype=float)
    if array.ndim < len(shape) or array.shape[array.ndim - len(shape):] != shape:
        raise DimensionError(name, f"expected shape (..., {', '.join(map(str, shape))}) ({what}), got {array.shape}")
    return array


@dataclass(frozen=True, kw_only=True)
class DFTOGains:
    """Gains of the DFTO (4), one per channel ``k = 1 … n``.

    Parameters
    ----------
    alpha, beta : tuple of n floats
        ``α_k, β_k > 0`` of ``⌈ξ⌋^{1−1/μ}``, ``⌈ξ⌋^{1+1/μ}``.
    gamma : tuple of n floats
        ``γ_k ≥ 0`` of the domination term.
    c : float
        ``c_n ≥ 0`` of the last channel (Theorem 1 needs ``c_n ≥ max |g_0n u_0|``).
    mu : float
        ``μ ≥ 1`` (the text prints ``μ ∈ (0, 1]``, but for ``μ < 1`` the power ``1 − 1/μ`` is
        negative; its own example uses ``μ = 2``).

    Examples
    --------
    >>> [round(g, 4) for g in DFTOGains.paper().gamma]  # 0.1/λmin, 0.1/λmin, 0.4/λmin
    [0.7474, 0.7474, 2.9895]
    >>> DFTOGains(alpha=(1.0,), beta=(1.0, 2.0), gamma=(0.0,), c=0.0, mu=2.0)
    Traceback (most recent call last):
    ...
    stability.errors.DimensionError: beta: expected 1 gains (one per channel, as alpha), got 2
    """

    alpha: tuple[float, ...]
    beta: tuple[float, ...]
    gamma: tuple[float, ...]
    c: float
    mu: float

    def __post_init__(self) -> None:
        n = len(tuple(self.alpha))
        if n < 1:
            raise DimensionError("alpha", "expected at least one channel, got 0 gains")
        for name, strict in (("alpha", True), ("beta", True), ("gamma", False)):
            values = tuple(getattr(self, name))
            if len(values) != n:
                raise DimensionError(name, f"expected {n} gains (one per channel, as alpha), got {len(values)}")
            object.__setattr__(self, name, tuple(finite_number(v, f"{name}[{k}]", low=0.0, low_open=strict)
                                                 for k, v in enumerate(values)))
        object.__setattr__(self, "c", finite_number(self.c, "c", low=0.0, low_open=False))
        object.__setattr__(self, "mu", finite_number(self.mu, "mu", low=1.0, low_open=False))

    @property
    def n(self) -> int:
        """Number of channels ``n``."""
        return len(self.alpha)

    @classmethod
    def paper(cls, scenario: int = 1, *, lambda_min: float = LAMBDA_MIN, gamma_reading: str = "divide") -> "DFTOGains":
        """Remark 8 (scenario 1) or §4 (scenario 2): α = 2.7, β = 7.8, μ = 2, n = 3.

        Scenario 1 prints "γ_1 = γ_2 = 0.1 λ_min(L + B), γ_3 = 0.4 λ_min(L + B), c_3 = 10", scenario 2
        "γ_1 = γ_2 = γ_3 = 20 λ_min(L + B), c_3 = 50".  ``gamma_reading="divide"`` (default) reads a lost
        fraction bar, ``γ = 0.1/λ_min``: Theorem 1 asks for ``γ_k λ_min ≥ ν_k``, which a designer meets
        by choosing ``γ_k λ_min`` (0.1, 0.4, 20), and ``0.1·λ_min = 0.013`` would be a strange gain.
        ``"multiply"`` takes the text literally.
        """
        if scenario not in (1, 2):
            raise SpecError("scenario", f"expected 1 or 2, got {scenario!r}")
        if gamma_reading not in ("divide", "multiply"):
            raise SpecError("gamma_reading", f"expected 'divide' or 'multiply', got {gamma_reading!r}")
        lam = finite_number(lambda_min, "lambda_min", low=0.0, low_open=True)
        # stability.xiong2025_example holds Remark 8 with γ_k = c_k/λmin; the factors c_k are γ_k·λmin.
        params = xiong2025_parameters(scenario)
        factors = tuple(g * LAMBDA_MIN for g in params.gamma)
        gamma = tuple(v / lam if gamma_reading == "divide" else v * lam for v in factors)
        return cls(alpha=params.alpha, beta=params.beta, gamma=gamma, c=params.c_n, mu=params.mu)


@dataclass(frozen=True, eq=False)
class DFTO:
    """The DFTO (4) on a fixed graph, validated once (use :meth:`rhs` inside a simulation).

    Parameters
    ----------
    adjacency : array_like, shape (N, N)
        ``a_ij ≥ 0`` (follower ``i`` hears ``j``), zero diagonal.
    pinning : array_like, shape (N,)
        ``b_i ≥ 0``, at least one positive (someone hears the leader).
    gains : DFTOGains
    gamma_sum : {"network", "local"}
        ``S_k`` over all followers as printed, or follower ``i``'s own errors only (module doc).

    Examples
    --------
    One follower pinned to a static scalar leader (``f0 = g0 = 0``): the estimate moves towards it.

    >>> obs = DFTO([[0.0]], [1.0], DFTOGains(alpha=(1.0,), beta=(1.0,), gamma=(0.0,), c=0.0, mu=2.0))
    >>> zero = lambda k, xbar: 0.0
    >>> obs.rhs([[4.0]], [0.0], zero, zero).tolist()
    [[-10.0]]
    """

    adjacency: np.ndarray
    pinning: np.ndarray
    gains: DFTOGains
    gamma_sum: str = "network"

    def __post_init__(self) -> None:
        a = np.array(self.adjacency, dtype=float)
        if a.ndim != 2 or a.shape[0] != a.shape[1] or a.shape[0] < 1:
            raise DimensionError("adjacency", f"expected a square (N, N) array, got shape {a.shape}")
        if not np.all(np.isfinite(a) & (a >= 0)) or np.any(np.diag(a) != 0):
            raise SpecError("adjacency", "expected finite weights a_ij ≥ 0 and a zero diagonal")
        b = np.array(self.pinning, dtype=float)
        if b.shape != (a.shape[0],):
            raise DimensionError("pinning", f"expected shape ({a.shape[0]},) (one b_i per follower), got {b.shape}")
        if not np.all(np.isfinite(b) & (b >= 0)) or not np.any(b > 0):
            raise SpecError("pinning", f"expected b_i ≥ 0 with at least one b_i > 0, got {b.tolist()}")
        if not isinstance(self.gains, DFTOGains):
            raise SpecError("gains", f"expected DFTOGains, got {type(self.gains).__name__}")
        if self.gamma_sum not in ("network", "local"):
            raise SpecError("gamma_sum", f"expected 'network' or 'local', got {self.gamma_sum!r}")
        coupling = np.diag(a.sum(axis=1) + b) - a  # L + B
        for name, value in (("adjacency", a), ("pinning", b), ("coupling", coupling)):
            value.setflags(write=False)
            object.__setattr__(self, name, value)
        # rhs runs once per integration stage: the gain vectors and exponents are fixed here.
        g = self.gains
        object.__setattr__(self, "_terms", (np.array(g.alpha), np.array(g.beta), np.array(g.gamma),
                                            1.0 - 1.0 / g.mu, 1.0 + 1.0 / g.mu))

    @property
    def shape(self) -> tuple[int, int]:
        """``(N, n)``, the shape of ``xhat``."""
        return self.adjacency.shape[0], self.gains.n

    def local_errors(self, xhat: ArrayLike, x0: ArrayLike) -> np.ndarray:
        """``ξ^i_k`` of every follower and channel, shape (..., N, n): ``ξ_k = (L + B)(x̂_k − x_0k 1)``."""
        xhat = _array("xhat", xhat, self.shape, "followers × channels")
        x0 = _array("x0", x0, (self.gains.n,), "the leader's state")
        return self.coupling @ (xhat - x0[..., None, :])

    def lyapunov(self, xhat: ArrayLike, x0: ArrayLike) -> np.ndarray:
        """``V_k = ½ x̃_kᵀ (L + B) x̃_k`` per channel, shape (..., n).

        For a symmetric graph ``V̇_k = ξ_kᵀ dx̃_k/dt``: the function of Theorem 1's proof.
        """
        if not np.array_equal(self.adjacency, self.adjacency.T):
            raise SpecError("adjacency", "expected a symmetric (undirected) graph for V = x̃ᵀ(L + B)x̃/2")
        x0 = _array("x0", x0, (self.gains.n,), "the leader's state")
        error = _array("xhat", xhat, self.shape, "followers × channels") - x0[..., None, :]
        return 0.5 * np.einsum("...ik,ij,...jk->...k", error, self.coupling, error)

    def rhs(self, xhat: ArrayLike, x0: ArrayLike, f0: ModelFunction, g0: ModelFunction) -> np.ndarray:
        """``dx̂/dt`` of (4), shape (..., N, n).

        Parameters
        ----------
        xhat : array_like, shape (..., N, n)
            Row ``i``: follower ``i``'s estimate of ``x_01 … x_0n``.
        x0 : array_like, shape (..., n)
            The leader's state; only the pinned followers (``b_i > 0``) use it.
        f0, g0 : callable
            ``f0(k, x̄)``, ``g0(k, x̄)`` for ``k = 1 … n`` (``g0`` for ``k < n``), ``x̄ = x̂[..., :k]``
            of shape (..., N, k); results broadcast to (..., N).  The leader's input is unknown to the
            followers: the last channel has no ``g0`` term.
        """
        xhat = _array("xhat", xhat, self.shape, "followers × channels")
        n = self.gains.n
        model = np.zeros(xhat.shape)
        for k in range(1, n + 1):
            term = _model_term("f0", f0(k, xhat[..., :k]), xhat.shape[:-1])
            if k < n:
                term = term + _model_term("g0", g0(k, xhat[..., :k]), xhat.shape[:-1]) * xhat[..., k]
            model[..., k - 1] = term
        return self.rhs_model(xhat, x0, model)

    def rhs_model(self, xhat: ArrayLike, x0: ArrayLike, model: ArrayLike) -> np.ndarray:
        """:meth:`rhs` with the model term given as an array (one vectorised evaluation for all channels).

        ``model[..., i, k-1] = f_0k(x̄̂^i_0k) + g_0k(x̄̂^i_0k)·x̂^i_0,k+1`` for ``k < n`` and ``f_0n`` for
        ``k = n``, shape (..., N, n): e.g. :func:`sims.xiong2025_plant.model` at ``u = 0``.
        """
        xhat = _array("xhat", xhat, self.shape, "followers × channels")
        model = np.asarray(model, dtype=float)
        if model.shape != xhat.shape:
            raise DimensionError("model", f"expected shape {xhat.shape} (as xhat), got {model.shape}")
        xi = self.local_errors(xhat, x0)
        gains, n = self.gains, self.gains.n
        sign = np.sign(xi)
        # S_k: the ℓ1 norms of ξ_1 … ξ_k, summed over all followers (printed) or over i alone.
        magnitude = np.abs(xi) if self.gamma_sum == "local" else np.abs(xi).sum(axis=-2, keepdims=True)
        s = np.cumsum(magnitude, axis=-1)
        alpha, beta, gamma, low, high = self._terms
        size = np.abs(xi)
        out = model - sign * (alpha * size**low + beta * size**high + gamma * s)
        out[..., n - 1] -= gains.c * sign[..., n - 1]
        return out


def _model_term(name: str, value: ArrayLike, shape: tuple[int, ...]) -> np.ndarray:
    try:
        return np.broadcast_to(np.asarray(value, dtype=float), shape)
    except ValueError as exc:
        raise DimensionError(name, f"expected a result broadcastable to {shape}, "
                                   f"got shape {np.shape(value)}") from exc


def dfto_rhs(xhat: ArrayLike, x0: ArrayLike, adjacency: ArrayLike, b: ArrayLike, gains: DFTOGains,
             f0: ModelFunction, g0: ModelFunction, *, gamma_sum: str = "network") -> np.ndarray:
    """``dx̂/dt`` of the DFTO (4), shape (N, n): :class:`DFTO` built and evaluated at once.

    Parameters
    ----------
    xhat : array_like, shape (N, n)
    x0 : array_like, shape (n,)
    adjacency : array_like, shape (N, N)
    b : array_like, shape (N,)
    gains : DFTOGains
    f0, g0 : callable
        See :meth:`DFTO.rhs`.
    gamma_sum : {"network", "local"}

    Examples
    --------
    The paper's graph and gains, arm leader at rest at the origin, every estimate at 1 rad:
    follower 1, the only one pinned, is pulled back; the others already agree with it.

    >>> from sims.xiong2025_plant import ArmParameters, graph, leader_functions
    >>> a, b = graph()
    >>> xhat = np.zeros((5, 3)); xhat[:, 0] = 1.0
    >>> rhs = dfto_rhs(xhat, np.zeros(3), a, b, DFTOGains.paper(), *leader_functions(ArmParameters()))
    >>> rhs[:, 0].round(3).tolist(), rhs[1:, 1].round(3).tolist()
    ([-11.247, 0.0, 0.0, 0.0, 0.0], [-8.415, -8.415, -8.415, -8.415])
    """
    return DFTO(adjacency, b, gains, gamma_sum).rhs(xhat, x0, f0, g0)


@dataclass(frozen=True, eq=False)
class FTDO:
    """The FTDO (7)–(8) of order ``l``, validated once (use :meth:`rhs` inside a simulation).

    Parameters
    ----------
    gains : array_like, shape (..., 2l)
        ``k_1 … k_2l > 0``; shape (2l,) for all followers and channels, or e.g. (N, n, 2l).  The
        paper asks for Hurwitz ``A1``, ``A2`` (:func:`ftdo_matrices`); not checked here.
    rho : float
        ``ρ`` with ``0 < ρ_l = lρ − (l − 1)`` and ``ρ < 1``.
    varrho : float
        ``ϱ > 1``.

    Examples
    --------
    >>> obs = FTDO(PAPER_FTDO_GAINS, 0.8, 1.2)
    >>> obs.order, obs.exponents[0].round(2).tolist(), obs.exponents[1].round(2).tolist()
    (4, [0.8, 0.6, 0.4, 0.2], [1.2, 1.4, 1.6, 1.8])
    >>> FTDO(PAPER_FTDO_GAINS, 0.7, 1.2)
    Traceback (most recent call last):
    ...
    stability.errors.SpecError: rho: expected (l - 1)/l = 0.75 < rho < 1 (so that rho_l = l rho - (l - 1) > 0), got 0.7
    """

    gains: np.ndarray
    rho: float
    varrho: float

    def __post_init__(self) -> None:
        k = np.array(self.gains, dtype=float)
        if k.ndim < 1 or k.shape[-1] < 4 or k.shape[-1] % 2:
            raise DimensionError("gains", f"expected shape (..., 2l) with l ≥ 2, got {k.shape}")
        if not np.all(np.isfinite(k) & (k > 0)):
            raise SpecError("gains", "expected finite gains k_g > 0")
        order = k.shape[-1] // 2
        rho = self.rho
        low = (order - 1) / order
        if isinstance(rho, bool) or not isinstance(rho, (int, float)) or not low < rho < 1:
            raise SpecError("rho", f"expected (l - 1)/l = {low:g} < rho < 1 (so that rho_l = l rho - (l - 1) > 0), "
                                   f"got {rho!r}")
        object.__setattr__(self, "varrho", finite_number(self.varrho, "varrho", low=1.0, low_open=True))
        k.setflags(write=False)
        object.__setattr__(self, "gains", k)
        object.__setattr__(self, "rho", float(rho))

    @classmethod
    def paper(cls) -> "FTDO":
        """Remark 8: l = 4, ``k = 24, 24, 216, 216, 864, 864, 1296, 1296``, ρ = 0.8, ϱ = 1.2."""
        params = XIONG2025_PARAMETERS
        return cls(params.k, params.rho, params.varrho)

    @property
    def order(self) -> int:
        """The order ``l`` (``z_1 … z_l``)."""
        return self.gains.shape[-1] // 2

    @property
    def exponents(self) -> tuple[np.ndarray, np.ndarray]:
        """``(ρ_1 … ρ_l, ϱ_1 … ϱ_l)`` with ``ρ_m = mρ − (m − 1)``, ``ϱ_m = mϱ − (m − 1)``."""
        m = np.arange(1, self.order + 1)
        return m * self.rho - (m - 1), m * self.varrho - (m - 1)

    def rhs(self, z: ArrayLike, x: ArrayLike, model: ArrayLike) -> np.ndarray:
        """``dz/dt``, shape (..., l), for ``z`` (..., l), ``x`` and ``model`` (...) — typically (N, n, l), (N, n).

        ``model`` is ``f_ij + g_ij x_{i,j+1}`` (``g_in u_i`` in the last channel), known to follower
        ``i`` (:func:`sims.xiong2025_plant.follower_model`).
        """
        z = _array("z", z, (self.order,), "z_1 … z_l last")
        x, model = np.asarray(x, dtype=float), np.asarray(model, dtype=float)
        for name, value in (("x", x), ("model", model)):
            if value.shape != z.shape[:-1]:
                raise DimensionError(name, f"expected shape {z.shape[:-1]} (as z without its last axis), "
                                           f"got {value.shape}")
        e = (z[..., 0] - x)[..., None]
        rho, varrho = self.exponents
        chain = np.zeros(z.shape)
        chain[..., :-1] = z[..., 1:]
        chain[..., 0] += model
        return chain - (self.gains[..., 0::2] * sig(e, rho) + self.gains[..., 1::2] * sig(e, varrho))


def ftdo_rhs(z: ArrayLike, x: ArrayLike, model: ArrayLike, gains: ArrayLike, rho: float, varrho: float) -> np.ndarray:
    """``dz/dt`` of the FTDO (7)–(8), shape (N, n, l): :class:`FTDO` built and evaluated at once.

    Parameters
    ----------
    z : array_like, shape (N, n, l)
        ``z[i, j-1]`` = ``(z_ij1 … z_ijl)``: estimates of ``x_ij, d_ij, ḋ_ij, …``.
    x : array_like, shape (N, n)
        Measured follower states.
    model : array_like, shape (N, n)
        ``f_ij + g_ij x_{i,j+1}`` (``g_in u_i`` for ``j = n``).
    gains : array_like, shape (2l,) or (N, n, 2l)
    rho, varrho : float

    Examples
    --------
    At ``z_1 = x`` only the model and the chain ``z_{m+1}`` drive ``z``.

    >>> ftdo_rhs([[[1.0, 2.0, 3.0, 4.0]]], [[1.0]], [[0.5]], PAPER_FTDO_GAINS, 0.8, 1.2).tolist()
    [[[2.5, 3.0, 4.0, 0.0]]]
    """
    return FTDO(gains, rho, varrho).rhs(z, x, model)


def ftdo_initial(x: ArrayLike, order: int) -> np.ndarray:
    """FTDO start, shape (N, n, l): ``z_1 = x`` (the measured state), ``z_2 … z_l = 0`` (nothing known).

    The paper gives no initial FTDO state; starting ``z_1`` on the measurement avoids a
    needless transient of ``x̃``.

    Examples
    --------
    >>> ftdo_initial([[3.0, 1.0]], 3).tolist()
    [[[3.0, 0.0, 0.0], [1.0, 0.0, 0.0]]]
    """
    if isinstance(order, bool) or not isinstance(order, (int, np.integer)) or order < 2:
        raise SpecError("order", f"expected an integer l ≥ 2, got {order!r}")
    x = np.asarray(x, dtype=float)
    z = np.zeros(x.shape + (int(order),))
    z[..., 0] = x
    return z
