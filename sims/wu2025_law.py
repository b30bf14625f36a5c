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
from types import SimpleNamespace

import numpy as np

from sims.it2_fuzzy import IT2FuzzySystem
from sims.wu2025_times import BatchedTimeTable, spread
from stability.deferred_constraints import (
    constraint_transform,
    constraint_transform_bound_rate,
    constraint_transform_gradient,
)
from stability.wu2025_parameters import Wu2025Gains
from stability.wu2025_problem import AttitudeProblem

__all__ = ["ProposedLaw", "LawSignals", "CONTROLLER_STATES"]

#: Controller states per follower and axis, after ``L_1, L_2``: ``λ̂_1`` (2M), ``λ̂_2`` (2M), ``Υ̂``, ``˘``.
CONTROLLER_STATES = ("lambda1", "lambda2", "upsilon", "breve")


def _constants(gains: Wu2025Gains) -> SimpleNamespace:
    """The gains the step uses: factors as 0-d arrays, exponents as floats.

    numpy multiplies an array by a 0-d array faster than by a Python float, and the product is the
    same float64 product (the same bits); the exponents stay the formulas' floats.
    """
    zero_d = {name: np.array(float(getattr(gains, name))) for name in
              ("b1", "b2", "h1", "h2", "j0", "j1", "j2", "G", "d", "d21", "d22", "saturation")}
    return SimpleNamespace(**zero_d, gain=np.array(float(gains.adaptation_gain)), one=np.array(1.0),
                           half=np.array(0.5), minus_half=np.array(-0.5),
                           low=gains.exponent_low, high=gains.exponent_high, twice_c=2 * gains.c)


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
    mu2: np.ndarray         #: (..., N, 3, 2M) (the same for a follower's three axes)
    rho: float              #: ``ϱ(t)``
    mu: np.ndarray | None = None  #: ``[μ_1, μ_2]``, (..., N, 3, 2, 2M), when ``mu1`` and ``mu2`` are its views


class ProposedLaw:
    """wu2025's UNTF-based fuzzy adaptive fixed-time law for one :class:`AttitudeProblem` (module doc).

    Controller state per follower and axis: ``[λ̂_1 (2M), λ̂_2 (2M), Υ̂, ˘]`` (:data:`CONTROLLER_STATES`),
    ``controller_size = 4M + 2`` entries.

    The closed loop calls :meth:`signals` five times a step on arrays of a few dozen entries, so
    the cost is the number of numpy calls, not their size: what depends on ``t`` only comes from a
    :class:`sims.wu2025_times.TimeTable` (:meth:`prepare` fills it for a block of stage times), the
    memberships of every state in every rule are one ``exp``, and the constants are precomputed.
    The arithmetic is the formulas' own, operation for operation.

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

    def __init__(self, problem: AttitudeProblem, *, iota: np.ndarray | None = None) -> None:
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
        # (N, 2, 3), or (*draws, N, 2, 3) for draws that differ in their initial state (ı is
        # sized from it): the draws are then the first axes of every batch (sims._wu2025_batch)
        self.iota = problem.iota() if iota is None else np.asarray(iota, dtype=float)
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
        self._precompute()
        self._times = BatchedTimeTable(self._time_block)

    def _precompute(self) -> None:
        """Constants of :meth:`signals`, :meth:`command` and :meth:`adaptation`."""
        g, fuzzy = self.gains, self.fuzzy
        # both matrices of (16), (23) in one einsum: L + B on the angles, A on the rates
        self._graph = np.stack([self.lb, self.adjacency])
        # the rules' centres, widths and heights (one input: column 0), lower then upper: (2M,), the
        # layout of μ = [h̲; h̄]/2
        self._centres = np.tile(fuzzy.centres[:, 0], 2)
        self._widths = np.concatenate([fuzzy.lower_width[:, 0], fuzzy.upper_width[:, 0]])
        self._heights = np.concatenate([fuzzy.lower_height[:, 0], fuzzy.upper_height[:, 0]])
        self._ones = np.ones(self.basis_size)
        self._layouts: dict[tuple[int, ...], SimpleNamespace] = {}
        k = self.degree[:, None]
        self._k = k
        self._virtual_gain = (k * k + g.b0) / 2
        self._c = _constants(g)

    # -- pieces -----------------------------------------------------------------------------------------------
    def shifting(self, t: float | np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``ħ(t)`` and ``ħ̇(t)`` per state, the shape of ``ı`` (N, 2, 3); times (K,) give (K, N, 2, 3).

        (wu2025 (10) with ``n = 2``.) A per-draw ``ı`` (*draws, N, 2, 3) gives (*draws, …) after the times.
        """
        T_star, power = self.gains.T_star, 4
        # past T*, remaining = 0 gives ħ = 1 and ħ̇ = 0 exactly
        times = np.asarray(t, dtype=float)
        remaining = np.maximum((T_star - times.reshape(*times.shape, *(1,) * self.iota.ndim)) / T_star, 0.0)
        return 1.0 - (1.0 - self.iota) * remaining ** power, (1.0 - self.iota) * power * remaining ** (power - 1) / T_star

    def _time_block(self, times: np.ndarray, batch: tuple[int, ...]) -> tuple[np.ndarray, ...]:
        """What depends on ``t`` only, for times (K,) and states (*batch, N, 2, 3).

        ``ħ``, ``C̲``, ``C̄``, ``−C̲``, ``C̲C̄`` (K, *batch, N, 2, 3); ``ı Y*_0``, ``ı Ẏ*_0`` (K, *batch, N, 3);
        ``ϱ`` (K,).
        """
        problem, g = self.problem, self.gains
        hbar, _ = self.shifting(times)
        time_first = lambda a: np.moveaxis(a, -1, 0)  # noqa: E731  (2, 3, K) -> (K, 2, 3)
        lower, upper = time_first(-problem.bounds.lower(times)), time_first(problem.bounds.upper(times))
        lower_rate = time_first(-problem.bounds.lower_rate(times))
        upper_rate = time_first(problem.bounds.upper_rate(times))
        y0 = np.stack([f(times) for f in problem.leader], axis=-1)                  # (K, 3)
        y0_rate = np.stack([f.derivative(times) for f in problem.leader], axis=-1)
        low0, up0 = lower[:, 0], upper[:, 0]
        Y0 = constraint_transform(y0, low0, up0)
        Y0_rate = constraint_transform_bound_rate(y0, low0, up0, lower_rate[:, 0], upper_rate[:, 0]) \
            + constraint_transform_gradient(y0, low0, up0) * y0_rate
        # Γ_1, Γ_2 of (15) (the ħ̇ and moving-bound terms) are lumped into the fuzzy approximations
        # (19), (28), so the law itself needs neither ħ̇ nor γ.
        pin = self.pinning[:, None]
        states = (self.n_followers, 2, 3)
        bounds = [spread(np.broadcast_to(v[:, None], (len(times), *states)), batch)
                  for v in (lower, upper, -lower, lower * upper)]
        return (self._spread_draws(hbar, batch), *bounds, spread(pin * Y0[:, None, :], batch),
                spread(pin * Y0_rate[:, None, :], batch), np.exp(-g.varrho_rate * times))

    def _spread_draws(self, hbar: np.ndarray, batch: tuple[int, ...]) -> np.ndarray:
        """``ħ`` (K, *draws, N, 2, 3) to (K, *batch, N, 2, 3): the draws lead ``batch`` (:func:`spread` without them)."""
        draws = self.iota.ndim - 3
        if not draws:
            return spread(hbar, batch)
        if tuple(batch[:draws]) != hbar.shape[1:1 + draws]:
            raise ValueError(f"a per-draw iota {self.iota.shape} needs states of leading shape (draws, ...), "
                             f"got {tuple(batch)}")
        k, tail, rest = hbar.shape[0], hbar.shape[1 + draws:], len(batch) - draws
        shaped = hbar.reshape(k, *batch[:draws], *(1,) * rest, *tail)
        return np.ascontiguousarray(np.broadcast_to(shaped, (k, *batch, *tail)))

    def prepare(self, times: np.ndarray, batch: tuple[int, ...] = ()) -> None:
        """Evaluate the time-only signals at ``times`` at once, for states of leading shape ``batch``.

        The loop passes the stage times of its next block of steps; :meth:`signals` then finds them.
        """
        self._times.fill(times, batch)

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

    def _layout(self, batch: tuple[int, ...]) -> SimpleNamespace:
        """For states of leading shape ``batch``: the fuzzy inputs' positions and the constants, tiled.

        ``index`` (P, *batch, N, 3, 2, 2M): for each axis ``α``, ``c_iα1`` (:meth:`fuzzy_inputs`: own
        angle and rate, then each neighbour's) and ``c_i·2`` (the three rates); an input that is not
        there (a missing neighbour, or ``c_i·2`` past its three) points at a block of ones.
        Positions are into ``[memberships of every state (B·N·2·3 rows of 2M), 1 … 1]``. The rules'
        centres, widths and heights come tiled to those rows, ``k_i`` and ``(k_i² + b0)/2`` to
        (*batch, N, 3): the step's arithmetic then needs no broadcasting.
        """
        layout = self._layouts.get(batch)
        if layout is None:
            n, m2 = self.n_followers, self.basis_size
            # membership row of follower j's state (0: angle, 1: rate) on axis a, in one batch entry
            row_of = lambda j, state, a: (j * 2 + state) * 3 + a  # noqa: E731
            local = np.full((max(2 + 2 * self.neighbour_index.shape[1], 3), n, 3, 2), -1)   # -1: an input of 1s
            for i in range(n):
                pairs = [i] + [int(j) for j, ok in zip(self.neighbour_index[i], self.neighbour_mask[i]) if ok]
                for a in range(3):
                    first = [row_of(j, state, a) for j in pairs for state in (0, 1)]
                    local[:len(first), i, a, 0] = first
                    local[:3, i, a, 1] = [row_of(i, 1, b) for b in range(3)]
            entries, rows = int(np.prod(batch, dtype=int)), n * 2 * 3
            row = np.arange(entries)[:, None, None, None] * rows + local[:, None]       # (P, entries, N, 3, 2)
            index = np.where(local[:, None, ..., None] >= 0, row[..., None] * m2 + np.arange(m2),
                             entries * rows * m2 + np.arange(m2))
            tiled = [np.tile(v, (entries * rows, 1)) for v in (self._centres, self._widths, self._heights)]
            per_channel = lambda v: np.ascontiguousarray(np.broadcast_to(v, (*batch, n, 3)))  # noqa: E731
            layout = self._layouts[batch] = SimpleNamespace(
                index=index.reshape(len(local), *batch, n, 3, 2, m2), centres=tiled[0], widths=tiled[1],
                heights=tiled[2], k=per_channel(self._k), virtual_gain=per_channel(self._virtual_gain))
        return layout

    def _bases(self, L: np.ndarray, layout: SimpleNamespace) -> np.ndarray:
        """``[μ_1, μ_2]``, (..., N, 3, 2, 2M), from the states (..., N, 2, 3).

        Each membership (5) once per state and rule, lower and upper together; one ``take`` puts
        every rule's memberships of every input in place (:meth:`_layout`), one product over the
        inputs in :meth:`fuzzy_inputs`' order (a product is sequential, and a missing input
        multiplies by 1, so the bits are those of :meth:`sims.it2_fuzzy.IT2FuzzySystem.basis`).
        """
        c = self._c
        z = (L.reshape(-1, 1).repeat(self.basis_size, axis=1) - layout.centres) / layout.widths  # (B·N·2·3, 2M)
        E = np.concatenate(((layout.heights * np.exp(c.minus_half * z ** 2)).reshape(-1), self._ones))
        return c.half * np.multiply.reduce(E.take(layout.index), axis=0)

    def signals(self, t: float, L1: np.ndarray, L2: np.ndarray, ctrl: np.ndarray) -> LawSignals:
        """Every intermediate signal of (12)–(16), (23) at ``t`` (states (..., N, 3), ``ctrl`` (..., N, 3, 4M+2))."""
        c = self._c
        layout = self._layout(L1.shape[:-2])
        hbar, lower, upper, neg_lower, lower_upper, pin_Y0, pin_Y0_rate, rho = self._times(t, L1.shape[:-2])
        L = np.concatenate((L1[..., None, :], L2[..., None, :]), axis=-2)           # (..., N, 2, 3)
        s = hbar * L
        # the UNTF (12) and its gradient (14) sharing s/C̄ and s/C̲ (the formulas of
        # stability.deferred_constraints, operation for operation)
        up, low = c.one - s / upper, c.one + s / lower
        factor = up * low
        # a state on or beyond a bound has factor <= 0 (or NaN); when every factor is positive, every
        # state is inside and the UNTF is s/factor throughout
        if np.count_nonzero(factor > 0) == factor.size:
            S = s / factor
        else:
            inside = (s > neg_lower) & (s < upper)
            with np.errstate(divide="ignore", invalid="ignore"):
                S = np.where(inside, s / np.where(inside, factor, 1.0), np.where(s > 0, np.inf, -np.inf))
        gradient = (c.one + s * s / lower_upper) / (low * low * up * up)
        # (L + B) S_1 and A S_2, the matrix index first so that each is contiguous
        coupled = np.einsum("xij,...jxk->x...ik", self._graph, S)
        beta1 = coupled[0] - pin_Y0
        mu = self._bases(L, layout)
        mu1, mu2 = mu[..., 0, :], mu[..., 1, :]
        magnitude = np.abs(beta1)
        b1_term = c.b1 * np.copysign(magnitude ** c.low, beta1) * np.tanh(c.b1 * magnitude ** c.twice_c / c.h1)
        virtual = -(layout.virtual_gain * beta1 + b1_term + c.b2 * np.copysign(magnitude ** c.high, beta1)
                    + (ctrl[..., :self.basis_size] * mu1).sum(axis=-1) - coupled[1] - pin_Y0_rate) / layout.k
        beta2 = S[..., 1, :] - virtual - ctrl[..., -1]
        return LawSignals(hbar, S, gradient, beta1, beta2, virtual, mu1, mu2, float(rho), mu)

    def command(self, t: float, signals: LawSignals, ctrl: np.ndarray) -> np.ndarray:
        """The intermediate control ``ϵ*`` (39)–(40), (..., N, 3)."""
        c = self._c
        beta2 = signals.beta2
        scale = signals.gradient[..., 1, :] * signals.hbar[..., 1, :]                # γ̄_2 ħ_2
        j0 = np.maximum(c.j0, c.half * scale * scale + c.half)
        lambda2 = ctrl[..., self.basis_size:2 * self.basis_size]
        upsilon, breve = ctrl[..., -2], ctrl[..., -1]
        robust = upsilon * beta2 / np.sqrt(beta2 * beta2 + signals.rho ** 2)
        magnitude = np.abs(beta2)
        sigma = -(j0 * beta2 + c.j1 * np.copysign(magnitude ** c.low, beta2)
                  + c.j2 * np.copysign(magnitude ** c.high, beta2)
                  + breve + robust + (lambda2 * signals.mu2).sum(axis=-1))
        return -sigma * np.tanh(beta2 * sigma / c.h2) / scale - c.G * np.tanh(beta2 * scale * c.G / c.h2)

    def adaptation(self, signals: LawSignals, ctrl: np.ndarray, applied: np.ndarray) -> np.ndarray:
        """``d ctrl/dt``: (22), (33), (34) and (26), for the applied (held) command ``ϵ``."""
        c = self._c
        m = self.basis_size
        beta1, beta2 = signals.beta1, signals.beta2
        rate = np.empty_like(ctrl)
        # λ̂_1 and λ̂_2 side by side: (..., N, 3, 2, 2M) views of the rate and of the state
        beta = np.concatenate((beta1[..., None, None], beta2[..., None, None]), axis=-2)
        mu = getattr(signals, "mu", None)
        mu = mu if mu is not None else \
            np.concatenate((signals.mu1[..., None, :], signals.mu2[..., None, :]), axis=-2)
        both = c.gain * (beta * mu - c.d * ctrl[..., :2 * m].reshape(mu.shape))
        rate[..., :2 * m] = both.reshape(ctrl.shape[:-1] + (2 * m,))
        upsilon = np.ascontiguousarray(ctrl[..., -2])   # used three times: one copy beats three strided reads
        square = beta2 * beta2
        rate[..., -2] = square / np.sqrt(square + signals.rho ** 2) - c.d21 * upsilon \
            - c.d22 * np.copysign(np.abs(upsilon) ** c.high, upsilon)
        scale = signals.gradient[..., 1, :] * signals.hbar[..., 1, :]
        # κ(ϵ) − ϵ with κ = ϵ̄ tanh(ϵ/ϵ̄) (sims.saturation.smooth_saturation, the bound validated there once)
        rate[..., -1] = -ctrl[..., -1] + scale * (c.saturation * np.tanh(applied / c.saturation) - applied)
        return rate
