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
        """The blocks ``(B·N, 4, n)`` from ``maps`` (of the active topology) and the stacked positions and
        velocities ``y`` ``(2(N+M), n)`` or ``(B, 2(N+M), n)`` of ``B`` runs (one product per run)."""
        return np.matmul(maps, y).reshape(-1, 4, self.n)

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
    """The right-hand side, holding the active topology (updated at grid nodes by ``on_step``).

    The kernel (:meth:`evaluate`, :meth:`derivative`, :meth:`inverse`, :meth:`solve`) works on states
    ``(B, dim)`` with a leading axis of ``B`` runs that differ only in their states (the Monte Carlo draws of
    :mod:`sims._bipartite_batch`); the engine's interface (``__call__``, :meth:`stiff`, :meth:`on_step`)
    is the kernel at ``B = 1``, so that one run and a batch compute the same numbers.
    """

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

    def unpack(self, z: np.ndarray):
        """``(p, v, θ̂)`` views of the state ``z``."""
        agents, n = self.shape
        size = self.size
        return z[:size].reshape(agents, n), z[size:2 * size].reshape(agents, n), z[2 * size:].reshape(self.N, self.m, n)

    def evaluate(self, Z: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray | None]:
        """The law's blocks ``(B·N, 4, n)``, weights ``(B·N, m, n)`` and gain ``(B·N,)`` (``None`` for the
        comparison law) at states ``Z`` ``(B, dim)`` on the active topology, the runs' followers run by run."""
        law, (agents, n), B = self.law, self.shape, Z.shape[0]
        theta = Z[:, 2 * self.size:].reshape(B * self.N, self.m, n)
        rows = law.linear(law.maps[self.index], Z[:, :2 * self.size].reshape(B, 2 * agents, n))
        return rows, theta, None if law.conventional else law.gain(rows, theta)

    def _evaluate(self, z: np.ndarray):
        # :meth:`evaluate` of one state. The engine evaluates f at a node, then asks for J at the same node
        # (the same array, never changed in place): the memo serves both.
        node = self._node
        if node is not None and node[0] is z and node[1] == self.index:
            return node[2]
        pieces = self.evaluate(z[None])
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

    def derivative(self, t: float, Z: np.ndarray, pieces: tuple) -> np.ndarray:
        """``Ż`` ``(B, dim)`` at ``(t, Z)``, ``pieces`` :meth:`evaluate`'s at ``Z``."""
        rows, theta, gain = pieces
        law, N, size, B = self.law, self.N, self.size, Z.shape[0]
        inputs = law.inputs(Z)  # (B, N, 2n)
        out = np.empty_like(Z)
        out[:, :size] = Z[:, size:2 * size]
        acceleration = out[:, size:2 * size].reshape((B,) + self.shape)
        followers = acceleration[:, :N]
        if law.conventional:
            control = law.control(rows, None, None, theta)[0]
            out[:, 2 * size:] = 0.0
        else:
            delta = self.scenario.rbf.activations(t, inputs.reshape(B * N, -1))
            control = law.control(rows, gain, delta, theta)[0]
            # one run's θ̂ block is contiguous and written in place; a batch's rows are not
            rates = out[:, 2 * size:].reshape(theta.shape) if B == 1 else None
            rates = law.theta_dot(rows, delta, theta, out=rates)
            if B > 1:
                out[:, 2 * size:] = rates.reshape(B, -1)
        np.add(law.uncertainty(inputs), control.reshape(followers.shape), out=followers)
        acceleration[:, N:] = self.scenario.leader_input(t)
        return out

    def inverse(self, h: float, pieces: tuple) -> np.ndarray:
        """``(I − hJ)⁻¹`` of ROS2 per run, ``(B, 2N, 2N)`` under (22), ``(B, n, 2N, 2N)`` under the comparison
        law, with ``J`` the followers' stiff block (:meth:`stiff`), from :meth:`evaluate`'s ``pieces``.

        ``I − hJ = [[I, −hI], [hα CL, I + hβ CL]]`` is inverted through its Schur complement
        ``M = I + h(β + hα) CL``: ``(I − hJ)⁻¹ = [[I − h²α K, h M⁻¹], [−hα K, M⁻¹]]``, ``K = M⁻¹ CL`` — an
        ``N × N`` inverse instead of a ``2N × 2N`` one, about half the cost for a batch. One
        ``numpy.linalg.inv`` inverts every run's ``M`` alone (LAPACK ``gesv``), so a run's inverse does not
        depend on the others in its batch. ``M`` is never singular for finite gains (``CL`` is
        gauge-similar to a non-singular M-matrix, times a positive diagonal); non-finite gains make
        ``numpy.linalg.inv`` raise ``LinAlgError`` or return NaN.
        """
        N, B, g = self.N, pieces[0].shape[0] // self.N, self.law.gains
        rows, _, gain = pieces
        L = self.scenario.blocks(self.index)[0]
        if gain is not None:  # (22): one matrix for every coordinate
            feedback = gain.reshape(B, N)
        else:  # one matrix per coordinate
            feedback = self.law.feedback_gain(rows, None).reshape(B, N, -1).transpose(0, 2, 1)
        CL = feedback[..., None] * L
        identity = np.eye(N)
        M_inv = np.linalg.inv(identity + (h * (g.beta + h * g.alpha)) * CL)
        K = M_inv @ CL
        out = np.empty(CL.shape[:-2] + (2 * N, 2 * N))
        out[..., :N, :N] = identity - (h * h * g.alpha) * K
        out[..., :N, N:] = h * M_inv
        out[..., N:, :N] = (-h * g.alpha) * K
        out[..., N:, N:] = M_inv
        return out

    def solve(self, inverse: np.ndarray, b: np.ndarray) -> np.ndarray:
        """``(I − hJ)⁻¹ b`` for states ``b`` ``(B, dim)`` with :meth:`inverse`'s matrices (a new array)."""
        out = np.array(b, dtype=float)
        entries = self._stiff_entries  # (n, 2N)
        stacked = out[:, entries]  # (B, n, 2N)
        if inverse.ndim == 3:
            out[:, entries] = stacked @ inverse.transpose(0, 2, 1)
        else:
            out[:, entries] = (inverse @ stacked[..., None])[..., 0]
        return out

    def stiff(self, t: float, z: np.ndarray, h: float) -> Callable[[np.ndarray], np.ndarray]:
        """ROS2's ``solve(b) = (I − hJ)⁻¹ b`` with ``J`` the followers' stiff block: per coordinate ``c``,
        ``[[0, I], [−α C_c L, −β C_c L]]`` on ``(p_c, v_c)`` with ``C_c = diag(feedback_gain[:, c])``
        (``u ≈ −C φ``, ``φ = αw + βs``), zero elsewhere — the high-gain feedback of the law.

        ``I − hJ`` is inverted (:meth:`inverse`) once per step for ROS2's two solves, and once for all
        coordinates under (22), whose gain is the same for every coordinate.
        """
        inverse = self.inverse(h, self._evaluate(z))
        return lambda b: self.solve(inverse, b[None])[0]

    def __call__(self, t: float, z: np.ndarray, lookup) -> np.ndarray:
        return self.derivative(t, z[None], self._evaluate(z))[0]

    def on_step(self, t: float, z: np.ndarray | None) -> None:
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
