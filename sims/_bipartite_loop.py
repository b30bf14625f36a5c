"""The kang2025 law, the engine's right-hand side and ROS2's stiff block (for :mod:`sims.bipartite_switching`).

:class:`Law` writes the protocol (16)–(22) once, per follower: :class:`_Loop` evaluates it on the ``N``
followers of one state at every stage of every step (two per step, 36 000 steps for 18 s at
``dt = 5e-4``), :func:`derived_signals` on the ``T·N`` followers of all recorded samples at once. The
arrays are tiny (8 followers, 2 coordinates, 13 units), so a call costs numpy's per-call overhead, not
arithmetic, and the work is arranged in few calls: whatever is linear in the agents' states is one
product with a precomputed matrix (the gains folded in), the squared norms of (20)–(22) one product with
a 0/1 matrix, and ROS2's matrix is inverted once per step for its two solves.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Callable

import numpy as np
from scipy.linalg import lapack

from sims.bipartite_laws import ConventionalGains

if TYPE_CHECKING:  # the scenario module imports this one
    from sims.bipartite_switching import BipartiteScenario

__all__: list[str] = []

# Blocks of Law.linear, each (F, n) for F followers: w (16), s (17), φ (18) and νφ (19).
W, S, PHI, NU_PHI = range(4)


class Law:
    """The protocol of a scenario, follower by follower (``F`` followers: ``N``, or ``T·N`` for ``T`` samples).

    ``rows`` ``(F, 4, n)`` are each follower's blocks ``W … NU_PHI`` (:meth:`linear`), ``theta``
    ``(F, m, n)`` its weights, ``inputs`` ``(…, N, 2n)`` the network's ``x_i = (p_i, v_i)`` (:meth:`inputs`).
    """

    def __init__(self, scenario: BipartiteScenario) -> None:
        g = self.gains = scenario.gains
        self.scenario = scenario
        N, agents, n, m = scenario.n_followers, scenario.p0.shape[0], scenario.n, scenario.rbf.neurons
        self.n = n
        self.conventional = isinstance(g, ConventionalGains)
        nu = 0.0 if self.conventional else g.nu  # the comparison law adapts nothing
        maps = []
        for k in range(len(scenario.topologies)):
            rows, zero = np.hstack(scenario.blocks(k)[:2]), np.zeros((N, agents))  # [L  L_l]
            phi = np.hstack([g.alpha * rows, g.beta * rows])
            blocks = np.stack([np.hstack([rows, zero]), np.hstack([zero, rows]), phi, nu * phi])  # (4, N, 2(N+M))
            maps.append(blocks.transpose(1, 0, 2).reshape(4 * N, 2 * agents))  # follower-major: row 4i + block
        self.maps = np.stack(maps)  # (K, 4N, 2(N+M)): the blocks of topology k from the stacked (p, v)
        # x_i = (p_i, v_i) in the state vector: (N, 2n) indices
        follower = np.arange(N)[:, None] * n + np.arange(n)
        self.input_entries = np.hstack([follower, agents * n + follower])
        if not self.conventional:
            # ‖w_i‖², ‖s_i‖², tr θ̂_iᵀθ̂_i, ‖φ_i‖² as one product of a follower's squared [blocks, θ̂_i] entries
            self._norms = np.zeros((4 * n + m * n, 4))
            for column, entries in enumerate((slice(W * n, S * n), slice(S * n, PHI * n), slice(4 * n, None),
                                              slice(PHI * n, NU_PHI * n))):
                self._norms[entries, column] = 1.0
            k1, k2, k3, k4, k5, k6 = g.kappa
            # Λ_i + Θ_i (20)–(21) = Σ coefficient · (‖w_i‖², ‖s_i‖², tr θ̂_iᵀθ̂_i)^power, powers a then b
            self.powers = np.array([g.a, g.b])[:, None]
            self.coefficients = np.array([k1, k2, k5 * 2 ** g.a, k3, k4, k6 * 2 ** (2 * g.b - 1)])

    def linear(self, maps: np.ndarray, y: np.ndarray) -> np.ndarray:
        """The blocks ``(N, 4, n)`` from ``maps`` (of the active topology) and the stacked positions and
        velocities ``y`` ``(2(N+M), n)``."""
        return np.dot(maps, y).reshape(-1, 4, self.n)

    def inputs(self, z: np.ndarray) -> np.ndarray:
        """The network's inputs ``x_i = (p_i, v_i)`` ``(…, N, 2n)`` of states ``z`` ``(…, dim)``."""
        return z[..., self.input_entries]

    def gain(self, rows: np.ndarray, theta: np.ndarray) -> np.ndarray:
        """Proposed law (22): ``1 + (Λ_i + Θ_i)/(‖φ_i‖² + e)`` (Remark 7's regularisation), ``(F,)``."""
        F = len(rows)
        entries = np.concatenate([rows.reshape(F, -1), theta.reshape(F, -1)], axis=1)
        norms = np.dot(entries * entries, self._norms)  # (F, 4): ‖w_i‖², ‖s_i‖², tr θ̂_iᵀθ̂_i, ‖φ_i‖²
        terms = (norms[:, None, :3] ** self.powers).reshape(F, 6)
        return 1.0 + np.dot(terms, self.coefficients) / (norms[:, 3] + self.gains.regularisation)

    def feedback_gain(self, rows: np.ndarray, gain: np.ndarray | None) -> np.ndarray:
        """``∂u_ic/∂φ_ic``, ``(F, n)``: :meth:`gain` for (22) (the gains frozen), ``1 + k1 a |φ|^{a−1} +
        k2 b |φ|^{b−1}`` for the comparison law, capped where ``|φ| → 0``."""
        g = self.gains
        if self.conventional:
            magnitude = np.abs(rows[:, PHI]) + 1e-3
            return 1.0 + g.k1 * g.a * magnitude ** (g.a - 1.0) + g.k2 * g.b * magnitude ** (g.b - 1.0)
        return np.repeat(gain[:, None], self.n, axis=1)

    def control(self, rows: np.ndarray, gain: np.ndarray | None, delta: np.ndarray | None, theta: np.ndarray
                ) -> tuple[np.ndarray, np.ndarray | None]:
        """``(u, θ̂ᵀδ)`` ``(F, n)``: the law (22) and its network estimate (``None`` for the comparison law);
        ``delta`` ``(F, m)``."""
        g, phi = self.gains, rows[:, PHI]
        if self.conventional:
            magnitude, direction = np.abs(phi), np.sign(phi)
            return -phi - direction * (g.k1 * magnitude ** g.a + g.k2 * magnitude ** g.b + g.sign_gain), None
        estimate = (delta[:, None, :] @ theta)[:, 0, :]
        return -(gain[:, None] * phi + g.sign_gain * np.sign(phi) + estimate), estimate

    def theta_dot(self, rows: np.ndarray, delta: np.ndarray, theta: np.ndarray, out: np.ndarray | None = None
                  ) -> np.ndarray:
        """The adaptation law (19) ``θ̂̇_i = ν δ_i φ_iᵀ − ρ θ̂_i``, ``(F, m, n)`` (into ``out`` if given)."""
        out = np.multiply(delta[:, :, None], rows[:, NU_PHI, None, :], out=out)
        out -= self.gains.rho * theta
        return out

    def uncertainty(self, inputs: np.ndarray) -> np.ndarray:
        """``g_ic = A_ic v_ic sin(f_ic p_iy)`` of the followers, ``(…, N, n)``."""
        s = self.scenario
        return s.amplitude * inputs[..., self.n:] * np.sin(s.frequency * inputs[..., 1:2])


class _Loop:
    """The right-hand side, holding the active topology (updated at grid nodes by ``on_step``)."""

    def __init__(self, scenario: BipartiteScenario) -> None:
        self.scenario = scenario
        self.law = Law(scenario)
        self.index = scenario.topology_index(0.0)
        agents, n = scenario.p0.shape
        self.shape = (agents, n)
        self.N = scenario.n_followers
        self.m = scenario.rbf.neurons
        self.size = size = agents * n
        # the followers' (p_c, v_c) entries of the state per coordinate c, (n, 2N): ROS2's stiff block
        follower = np.arange(self.N)[None, :] * n + np.arange(n)[:, None]
        self._stiff_entries = np.concatenate([follower, size + follower], axis=1)
        self._node: tuple | None = None
        self._stiff_cache: dict = {}

    def unpack(self, z: np.ndarray):
        """``(p, v, θ̂)`` views of the state ``z``."""
        agents, n = self.shape
        size = self.size
        return z[:size].reshape(agents, n), z[size:2 * size].reshape(agents, n), z[2 * size:].reshape(self.N, self.m, n)

    def _evaluate(self, z: np.ndarray):
        # The law's blocks and gain at z on the active topology. The engine evaluates f at a node,
        # then asks for J at the same node (the same array, never changed in place): the memo serves both.
        node = self._node
        if node is not None and node[0] is z and node[1] == self.index:
            return node[2]
        law, (agents, n) = self.law, self.shape
        theta = z[2 * self.size:].reshape(self.N, self.m, n)
        rows = law.linear(law.maps[self.index], z[:2 * self.size].reshape(2 * agents, n))
        pieces = (rows, theta, None if law.conventional else law.gain(rows, theta))
        self._node = (z, self.index, pieces)
        return pieces

    def parts(self, t: float, z: np.ndarray):
        """``(p, v, u, θ̂̇, θ̂ᵀδ)`` at ``(t, z)`` on the active topology (zeros for θ̂ with the comparison law)."""
        rows, theta, gain = self._evaluate(z)
        p, v, _ = self.unpack(z)
        law = self.law
        if law.conventional:
            return p, v, law.control(rows, None, None, theta)[0], np.zeros_like(theta), np.zeros_like(rows[:, 0])
        delta = self.scenario.rbf.activations(t, law.inputs(z))
        u, estimate = law.control(rows, gain, delta, theta)
        return p, v, u, law.theta_dot(rows, delta, theta), estimate

    def feedback_gain(self, z: np.ndarray) -> np.ndarray:
        """``(N, n)``: ``∂u_ic/∂φ_ic`` of the law, the stiff part of ROS2's ``J`` (see :meth:`stiff`).

        Proposed law (22): ``1 + (Λ_i + Θ_i)/(‖φ_i‖² + e)`` (the gains frozen, as ``J`` may be any
        matrix); comparison law: ``1 + k1 a |φ|^{a−1} + k2 b |φ|^{b−1}``, capped where ``|φ| → 0``.
        """
        rows, _, gain = self._evaluate(z)
        return self.law.feedback_gain(rows, gain)

    def stiff(self, t: float, z: np.ndarray, h: float) -> Callable[[np.ndarray], np.ndarray]:
        """ROS2's ``solve(b) = (I − hJ)⁻¹ b`` with ``J`` the followers' stiff block: per coordinate ``c``,
        ``[[0, I], [−α C_c L, −β C_c L]]`` on ``(p_c, v_c)`` with ``C_c = diag(feedback_gain[:, c])``
        (``u ≈ −C φ``, ``φ = αw + βs``), zero elsewhere — the high-gain feedback of the law.

        ``I − hJ`` is inverted (LAPACK ``getrf``, ``getri``) once per step for ROS2's two solves, and
        once for all coordinates under (22), whose gain is the same for every coordinate.
        """
        N = self.N
        rows, _, gain = self._evaluate(z)
        base, coupling = self._stiff_parts(h)
        if gain is not None:  # (22): one matrix for every coordinate
            W = base.copy()
            W[N:] += gain[:, None] * coupling
        else:
            W = base + np.zeros((self.shape[1], 1, 1))  # one matrix per coordinate
            W[:, N:] += self.law.feedback_gain(rows, None).T[:, :, None] * coupling
        factors = [lapack.dgetrf(matrix) for matrix in W.reshape(-1, 2 * N, 2 * N)]
        if any(info != 0 for _, _, info in factors):  # singular: numpy.linalg.solve reports it, as it always did
            inverse = None
        else:
            # getri, not a several-column getrs: OpenBLAS threads the latter, at a large cost for 2N = 16
            inverse = np.array([lapack.dgetri(lu, pivots)[0] for lu, pivots, _ in factors]).reshape(W.shape)
        entries = self._stiff_entries  # (n, 2N)

        def solve(b: np.ndarray) -> np.ndarray:
            out = np.array(b, dtype=float)
            stacked = out[entries]
            if inverse is None:
                out[entries] = np.linalg.solve(W, stacked[:, :, None])[:, :, 0]
            elif inverse.ndim == 2:
                out[entries] = np.dot(stacked, inverse.T)
            else:
                out[entries] = (inverse @ stacked[:, :, None])[:, :, 0]
            return out

        return solve

    def _stiff_parts(self, h: float) -> tuple[np.ndarray, np.ndarray]:
        # [[I, −hI], [0, I]] and h [αL  βL] of the active topology (the lower rows of I − hJ are
        # [0 I] + h C [αL βL]); h is fixed in a run, so they are built once per topology.
        key = (self.index, h)
        if key not in self._stiff_cache:
            N, g = self.N, self.law.gains
            L = self.scenario.blocks(self.index)[0]
            base = np.eye(2 * N)
            base[:N, N:] = -h * np.eye(N)
            self._stiff_cache[key] = (base, h * np.hstack([g.alpha * L, g.beta * L]))
        return self._stiff_cache[key]

    def __call__(self, t: float, z: np.ndarray, lookup) -> np.ndarray:
        rows, theta, gain = self._evaluate(z)
        law, N, size = self.law, self.N, self.size
        inputs = law.inputs(z)
        out = np.empty_like(z)
        out[:size] = z[size:2 * size]
        acceleration = out[size:2 * size].reshape(self.shape)
        if law.conventional:
            np.add(law.uncertainty(inputs), law.control(rows, None, None, theta)[0], out=acceleration[:N])
            out[2 * size:] = 0.0
        else:
            delta = self.scenario.rbf.activations(t, inputs)
            np.add(law.uncertainty(inputs), law.control(rows, gain, delta, theta)[0], out=acceleration[:N])
            law.theta_dot(rows, delta, theta, out=out[2 * size:].reshape(theta.shape))
        acceleration[N:] = self.scenario.leader_input(t)
        return out

    def on_step(self, t: float, z: np.ndarray) -> None:
        """The engine's hook at a grid node: the topology of the interval starting there."""
        self.index = self.scenario.topology_index(t)


def derived_signals(scenario: BipartiteScenario, times: np.ndarray, states: np.ndarray) -> dict[str, np.ndarray]:
    """The signals of :class:`~sims.bipartite_switching.BipartiteRun` at recorded ``(times, states)``, all
    samples at once (the values :meth:`_Loop.parts` gives sample by sample).

    At a switching node the new topology is used (the engine's convention: the node's derivative is
    the right-hand one).
    """
    law = Law(scenario)
    T, (agents, n), N, m = times.size, scenario.p0.shape, scenario.n_followers, scenario.rbf.neurons
    size = agents * n
    y = states[:, :2 * size].reshape(T, 2 * agents, n)
    theta = states[:, 2 * size:].reshape(T * N, m, n)  # the T·N followers of the samples, samples first
    topology = np.array([scenario.topology_index(float(t)) for t in times], dtype=int)
    with np.errstate(over="ignore", invalid="ignore"):  # a diverged run's last states overflow the powers
        rows = np.empty((T, N, 4, n))
        for k in np.unique(topology):  # per topology, not a (T, 4N, 2(N+M)) stack of maps
            rows[topology == k] = (law.maps[k] @ y[topology == k]).reshape(-1, N, 4, n)  # Law.linear, batched
        rows = rows.reshape(T * N, 4, n)
        inputs = law.inputs(states)
        uncertainty = law.uncertainty(inputs)
        if law.conventional:
            control, estimate = law.control(rows, None, None, theta)[0], np.zeros((T * N, n))
        else:
            delta = scenario.rbf.activations_over(times, inputs).reshape(T * N, m)
            control, estimate = law.control(rows, law.gain(rows, theta), delta, theta)
        control, estimate = control.reshape(T, N, n), estimate.reshape(T, N, n)
        # (23)–(24): p̃ = Y(p + L⁻¹L_l p_0), per sample with its topology's Y and hull weights
        Y = np.stack([scenario.blocks(k)[2] for k in range(len(scenario.topologies))])[topology][:, None, :, None]
        weights = np.stack([scenario.blocks(k)[3] for k in range(len(scenario.topologies))])[topology][:, None]
        agents_pv = y.reshape(T, 2, agents, n)
        errors = Y * (agents_pv[:, :, :N] + weights @ agents_pv[:, :, N:])
    # copies, so that a run's arrays do not hold the engine's whole state array
    p, v, theta = (np.ascontiguousarray(x) for x in (agents_pv[:, 0], agents_pv[:, 1], theta.reshape(T, N, m, n)))
    return dict(p=p, v=v, theta=theta, p_error=errors[:, 0], v_error=errors[:, 1], topology=topology,
                uncertainty=uncertainty, estimate=estimate, nn_error=uncertainty - estimate, control=control)
