r"""wu2025's controller: the UNTF coordinates (16), virtual control (23), intermediate control (39)–(40).

For follower ``i`` and axis ``α`` (leading axes: any batch, then followers, then axes):

* shifted and transformed states (12): ``s = ħ L``, ``S = UNTF(s)``, with ``ħ`` (10) per state
  (its own ``ı``, :meth:`stability.wu2025_problem.AttitudeProblem.iota`);
* the leader in the same coordinates, ``Y*_0 = UNTF(y_0)`` (no shift: the leader is inside its
  bounds by Assumption 2) and ``Ẏ*_0 = γ + γ̄ ẏ_0`` (14);
* (16): ``β_1 = k_i S_i1 − Σ_s a_is S_s1 − ı_i Y*_0`` (``k_i = Σ|a_is| + |ı_i|``), ``β_2 = S_2 − ℵ − ˘``;
* (23): ``ℵ = −[(k_i² + b0)/2 β_1 + b1 ⌈β_1⌋^{2c−1} tanh(b1|β_1|^{2c}/h1) + b2 ⌈β_1⌋^{2c̄−1}
  + λ̂_1ᵀμ_1 − Σ_s a_is S_s2 − ı_i Ẏ*_0]/k_i``;
* (40): ``σ = −j0 β_2 − j1 ⌈β_2⌋^{2c−1} − j2 ⌈β_2⌋^{2c̄−1} − ˘ − Υ̂ β_2/√(β_2² + ϱ²) − λ̂_2ᵀμ_2``,
  ``ϱ = exp(−ρt)``;
* (39): ``ϵ* = −σ tanh(β_2 σ/h2)/(γ̄_2 ħ_2) − G tanh(β_2 γ̄_2 ħ_2 G/h2)``;
* the adaptation (22), (33), (34) and the auxiliary signal (26):
  ``λ̂̇_ȷ = Λ(β_ȷ μ_ȷ − d λ̂_ȷ)``, ``Υ̂̇ = β_2²/√(β_2² + ϱ²) − d21 Υ̂ − d22 ⌈Υ̂⌋^{2c̄−1}``,
  ``˘̇ = −˘ + γ̄_2 ħ_2 (κ(ϵ) − ϵ)`` with ``ϵ`` the applied (held) command.

Readings (docs/reconstruction/wu2025.md): the signs of (23) and (40) follow from the Lyapunov
steps (20)–(25) and (30)–(41); ``j0`` is ``max{j0, γ̄_2²ħ_2²/2 + ½}`` (the text defines ``j0`` both
as ``γ̄²ħ²/2 + ½`` and as 10; the proof needs at least the first); and in (39) the ``G`` term is
outside the ``1/(γ̄ħ)`` and scaled by ``γ̄ħ`` inside its tanh, the only placement for which
``β_2 γ̄ħ(ϵ − ϵ*) ≤ |β_2| γ̄ħ (g + ḡ)`` is dominated. ``σ tanh(β_2σ/h2)`` is even in ``σ``, so the sign
convention of ``σ`` does not matter. Fuzzy inputs: ``c_iα1 = [L_iα1, L_iα2]`` and the same pair of
every follower neighbour ``s`` (§4's "``L_sα1, L_sα2``"); ``c_iα2 = [L_i12, L_i22, L_i32]``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sims._arrays import sig
from sims.it2_fuzzy import IT2FuzzySystem
from sims.saturation import smooth_saturation
from stability.deferred_constraints import (
    constraint_transform,
    constraint_transform_bound_rate,
    constraint_transform_gradient,
)
from stability.wu2025_problem import AttitudeProblem

__all__ = ["ProposedLaw", "LawSignals", "CONTROLLER_STATES"]

#: Controller states per follower and axis, after ``L_1, L_2``: ``λ̂_1`` (2M), ``λ̂_2`` (2M), ``Υ̂``, ``˘``.
CONTROLLER_STATES = ("lambda1", "lambda2", "upsilon", "breve")


@dataclass(frozen=True)
class LawSignals:
    """The law's intermediate signals at one time, each of shape (..., N, 3) unless noted."""

    hbar: np.ndarray        #: ``ħ``, (..., N, 2, 3) broadcastable
    S: np.ndarray           #: ``S``, (..., N, 2, 3): transformed angles and rates
    gradient: np.ndarray    #: ``γ̄``, (..., N, 2, 3)
    beta1: np.ndarray
    beta2: np.ndarray
    virtual: np.ndarray     #: ``ℵ``
    mu1: np.ndarray         #: (..., N, 3, 2M)
    mu2: np.ndarray         #: (..., N, 3, 2M)
    rho: float              #: ``ϱ(t)``


class ProposedLaw:
    """wu2025's UNTF-based fuzzy adaptive fixed-time law for one :class:`AttitudeProblem` (module doc).

    Controller state per follower and axis: ``[λ̂_1 (2M), λ̂_2 (2M), Υ̂, ˘]`` (:data:`CONTROLLER_STATES`),
    ``controller_size = 4M + 2`` entries.

    Examples
    --------
    >>> from stability.wu2025_problem import WU2025_PROBLEM
    >>> law = ProposedLaw(WU2025_PROBLEM)
    >>> L = np.array(WU2025_PROBLEM.initial_angles), np.zeros((4, 3))
    >>> ctrl = np.zeros((4, 3, law.controller_size))
    >>> signals = law.signals(0.0, *L, ctrl)
    >>> signals.beta1.shape, bool(np.all(np.isfinite(law.command(0.0, signals, ctrl))))
    ((4, 3), True)
    """

    def __init__(self, problem: AttitudeProblem) -> None:
        self.problem = problem
        gains = problem.gains
        self.gains = gains
        network = problem.network
        n = problem.n_followers
        self.n_followers = n
        self.lb = network.L11                      # L + B = diag(k_i) − A (degrees with |a_is|)
        self.degree = np.diag(self.lb).copy()      # k_i
        self.adjacency = np.array(problem.adjacency)
        self.pinning = np.array(problem.pinning)
        self.iota = problem.iota()                 # (N, 2, 3)
        low, up = gains.membership_heights
        narrow, wide = gains.membership_widths
        self.fuzzy = IT2FuzzySystem(centres=list(gains.membership_centres), lower_height=low, upper_height=up,
                                    lower_width=narrow, upper_width=wide, n_inputs=1)
        self.basis_size = self.fuzzy.size
        self.controller_size = 2 * self.basis_size + 2
        neighbours = [np.flatnonzero(self.adjacency[i]) for i in range(n)]
        width = max((len(s) for s in neighbours), default=0)
        self.neighbour_index = np.zeros((n, max(width, 1)), dtype=int)
        self.neighbour_mask = np.zeros((n, max(width, 1)), dtype=bool)
        for i, s in enumerate(neighbours):
            self.neighbour_index[i, :len(s)] = s
            self.neighbour_mask[i, :len(s)] = True
        self._cache: dict[float, tuple[np.ndarray, ...]] = {}

    # -- pieces -----------------------------------------------------------------------------------------------
    def shifting(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """``ħ(t)`` and ``ħ̇(t)`` per state, (N, 2, 3) (wu2025 (10) with ``n = 2``)."""
        T_star, power = self.gains.T_star, 4
        if t >= T_star:
            return np.ones_like(self.iota), np.zeros_like(self.iota)
        remaining = (T_star - t) / T_star
        return 1.0 - (1.0 - self.iota) * remaining ** power, (1.0 - self.iota) * power * remaining ** (power - 1) / T_star

    def _time_signals(self, t: float) -> tuple[np.ndarray, ...]:
        """What depends on ``t`` only (``ħ``, ``C̲, C̄`` and rates, ``Y*_0``, ``Ẏ*_0``), cached: RK4 asks 3 times a step."""
        cached = self._cache.get(t)
        if cached is not None:
            return cached
        problem = self.problem
        hbar, _ = self.shifting(t)
        lower, upper = -problem.bounds.lower(t), problem.bounds.upper(t)             # C̲, C̄: (2, 3)
        lower_rate, upper_rate = -problem.bounds.lower_rate(t), problem.bounds.upper_rate(t)
        y0 = np.array([float(f(t)) for f in problem.leader])
        y0_rate = np.array([float(f.derivative(t)) for f in problem.leader])
        Y0 = constraint_transform(y0, lower[0], upper[0])
        Y0_rate = constraint_transform_bound_rate(y0, lower[0], upper[0], lower_rate[0], upper_rate[0]) \
            + constraint_transform_gradient(y0, lower[0], upper[0]) * y0_rate
        # Γ_1, Γ_2 of (15) (the ħ̇ and moving-bound terms) are lumped into the fuzzy approximations
        # (19), (28), so the law itself needs neither ħ̇ nor γ.
        value = (hbar, lower, upper, lower_rate, upper_rate, Y0, Y0_rate)
        if len(self._cache) > 8:
            self._cache.clear()
        self._cache[t] = value
        return value

    def _basis(self, inputs: np.ndarray, present: np.ndarray | None = None) -> np.ndarray:
        """``μ`` for inputs (..., p): product of the memberships over the present inputs, (..., 2M)."""
        lower, upper = self.fuzzy.memberships(inputs[..., None])    # (..., p, M, 1)
        lower, upper = lower[..., 0], upper[..., 0]                # (..., p, M)
        if present is not None:
            lower = np.where(present[..., None], lower, 1.0)
            upper = np.where(present[..., None], upper, 1.0)
        return 0.5 * np.concatenate([lower.prod(axis=-2), upper.prod(axis=-2)], axis=-1)

    def fuzzy_inputs(self, L1: np.ndarray, L2: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``c_iα1`` (..., N, 3, 2 + 2K) with its presence mask, and ``c_iα2`` (..., N, 3, 3)."""
        own = np.stack([L1, L2], axis=-1)                                       # (..., N, 3, 2)
        idx = self.neighbour_index
        near = np.stack([L1[..., idx, :], L2[..., idx, :]], axis=-1)            # (..., N, K, 3, 2)
        near = np.moveaxis(near, -3, -2).reshape(*L1.shape, -1)                 # (..., N, 3, 2K)
        c1 = np.concatenate([own, near], axis=-1)
        mask = np.concatenate([np.ones((self.n_followers, 2), bool), np.repeat(self.neighbour_mask, 2, axis=1)],
                              axis=1)[:, None, :]                               # (N, 1, 2 + 2K)
        c2 = np.broadcast_to(L2[..., :, None, :], (*L2.shape[:-1], 3, 3))
        return c1, np.broadcast_to(mask, c1.shape), c2

    def signals(self, t: float, L1: np.ndarray, L2: np.ndarray, ctrl: np.ndarray) -> LawSignals:
        """Every intermediate signal of (12)–(16), (23) at ``t`` (states (..., N, 3), ``ctrl`` (..., N, 3, 4M+2))."""
        g = self.gains
        hbar, lower, upper, lower_rate, upper_rate, Y0, Y0_rate = self._time_signals(t)
        L = np.stack([L1, L2], axis=-2)                                            # (..., N, 2, 3)
        s = hbar * L
        S = constraint_transform(s, lower, upper)
        gradient = constraint_transform_gradient(s, lower, upper)
        S1, S2 = S[..., 0, :], S[..., 1, :]
        beta1 = np.einsum("ij,...jk->...ik", self.lb, S1) - self.pinning[:, None] * Y0
        neighbour_rates = np.einsum("ij,...jk->...ik", self.adjacency, S2)
        lambda1 = ctrl[..., :self.basis_size]
        c1, present, c2 = self.fuzzy_inputs(L1, L2)
        mu1, mu2 = self._basis(c1, present), self._basis(c2)
        k = self.degree[:, None]
        b1_term = g.b1 * sig(beta1, g.exponent_low) * np.tanh(g.b1 * np.abs(beta1) ** (2 * g.c) / g.h1)
        virtual = -((k * k + g.b0) / 2 * beta1 + b1_term + g.b2 * sig(beta1, g.exponent_high)
                    + np.sum(lambda1 * mu1, axis=-1) - neighbour_rates - self.pinning[:, None] * Y0_rate) / k
        breve = ctrl[..., -1]
        beta2 = S2 - virtual - breve
        return LawSignals(hbar, S, gradient, beta1, beta2, virtual, mu1, mu2, float(np.exp(-g.varrho_rate * t)))

    def command(self, t: float, signals: LawSignals, ctrl: np.ndarray) -> np.ndarray:
        """The intermediate control ``ϵ*`` (39)–(40), (..., N, 3)."""
        g = self.gains
        beta2 = signals.beta2
        scale = signals.gradient[..., 1, :] * signals.hbar[..., 1, :]                # γ̄_2 ħ_2
        j0 = np.maximum(g.j0, 0.5 * scale * scale + 0.5)
        lambda2 = ctrl[..., self.basis_size:2 * self.basis_size]
        upsilon, breve = ctrl[..., -2], ctrl[..., -1]
        robust = upsilon * beta2 / np.sqrt(beta2 * beta2 + signals.rho ** 2)
        sigma = -(j0 * beta2 + g.j1 * sig(beta2, g.exponent_low) + g.j2 * sig(beta2, g.exponent_high)
                  + breve + robust + np.sum(lambda2 * signals.mu2, axis=-1))
        return -sigma * np.tanh(beta2 * sigma / g.h2) / scale - g.G * np.tanh(beta2 * scale * g.G / g.h2)

    def adaptation(self, signals: LawSignals, ctrl: np.ndarray, applied: np.ndarray) -> np.ndarray:
        """``d ctrl/dt``: (22), (33), (34) and (26), for the applied (held) command ``ϵ``."""
        g = self.gains
        m = self.basis_size
        beta1, beta2 = signals.beta1, signals.beta2
        rate = np.empty_like(ctrl)
        rate[..., :m] = g.adaptation_gain * (beta1[..., None] * signals.mu1 - g.d * ctrl[..., :m])
        rate[..., m:2 * m] = g.adaptation_gain * (beta2[..., None] * signals.mu2 - g.d * ctrl[..., m:2 * m])
        upsilon = ctrl[..., -2]
        rate[..., -2] = beta2 * beta2 / np.sqrt(beta2 * beta2 + signals.rho ** 2) - g.d21 * upsilon \
            - g.d22 * sig(upsilon, g.exponent_high)
        scale = signals.gradient[..., 1, :] * signals.hbar[..., 1, :]
        rate[..., -1] = -ctrl[..., -1] + scale * (smooth_saturation(applied, g.saturation) - applied)
        return rate
