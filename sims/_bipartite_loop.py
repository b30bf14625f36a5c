"""The kang2025 law, the engine's right-hand side and ROS2's stiff block (for :mod:`sims.bipartite_switching`).

:class:`Law` writes the protocol (16)–(22) once, over arrays with leading sample axes: :class:`_Loop`
evaluates it on one state at every stage of every step (36 000 steps for 18 s at ``dt = 5e-4``), and
:func:`derived_signals` on all recorded samples of a run at once. The arrays are tiny (8 followers,
2 coordinates, 13 units), so a call costs numpy's per-call overhead rather than arithmetic: constants
are precomputed, the three squared norms of (20)–(21) go through each power in one call, and ROS2's
matrix is inverted once per step for its two stages.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Callable

import numpy as np

from sims.bipartite_laws import ConventionalGains

if TYPE_CHECKING:  # the scenario module imports this one
    from sims.bipartite_switching import BipartiteScenario

__all__: list[str] = []


class Law:
    """The protocol of a scenario over arrays ``(…, N, n)`` of followers (``…`` any sample axes).

    ``ws`` stacks ``w`` (16) and ``s`` (17) as ``(…, 2, N, n)``; ``theta`` is ``(…, N, m, n)``.
    """

    def __init__(self, scenario: BipartiteScenario) -> None:
        g = self.gains = scenario.gains
        self.scenario = scenario
        self.N = scenario.n_followers
        self.conventional = isinstance(g, ConventionalGains)
        # [L  L_l] per topology, (K, N, N+M): w and s in one product.
        self.rows = np.stack([np.hstack(scenario.blocks(k)[:2]) for k in range(len(scenario.topologies))])
        if not self.conventional:
            k1, k2, k3, k4, k5, k6 = g.kappa
            # Λ_i + Θ_i (20)–(21) = Σ coefficient · (‖w‖², ‖s‖², tr θ̂ᵀθ̂)^power, powers a (row 0) and b (row 1)
            self.powers = np.array([g.a, g.b])[:, None, None]
            self.coefficients = np.array([[k1, k2, k5 * 2 ** g.a], [k3, k4, k6 * 2 ** (2 * g.b - 1)]])[:, :, None]

    def composite(self, rows: np.ndarray, pv: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(ws, φ)`` of (16)–(18) from ``rows`` ``[L L_l]`` and ``pv`` (positions, velocities) ``(…, 2, N+M, n)``."""
        ws = rows @ pv
        return ws, self.gains.alpha * ws[..., 0, :, :] + self.gains.beta * ws[..., 1, :, :]

    def scale(self, ws: np.ndarray, theta: np.ndarray, phi: np.ndarray) -> np.ndarray:
        """``(Λ_i + Θ_i)/(‖φ_i‖² + e)`` of (20)–(22) with Remark 7's regularisation, ``(…, N)``."""
        squares = np.concatenate([np.sum(ws * ws, axis=-1), np.sum(theta * theta, axis=(-2, -1))[..., None, :]],
                                 axis=-2)  # (…, 3, N): ‖w_i‖², ‖s_i‖², tr θ̂_iᵀθ̂_i
        numerator = np.sum(self.coefficients * squares[..., None, :, :] ** self.powers, axis=(-3, -2))
        return numerator / (np.sum(phi * phi, axis=-1) + self.gains.regularisation)

    def feedback_gain(self, phi: np.ndarray, scale: np.ndarray | None) -> np.ndarray:
        """``∂u_ic/∂φ_ic``, ``(…, N, n)``: ``1 + scale`` for (22) (the gains frozen), ``1 + k1 a |φ|^{a−1} +
        k2 b |φ|^{b−1}`` for the comparison law, capped where ``|φ| → 0``."""
        g = self.gains
        if self.conventional:
            magnitude = np.abs(phi) + 1e-3
            return 1.0 + g.k1 * g.a * magnitude ** (g.a - 1.0) + g.k2 * g.b * magnitude ** (g.b - 1.0)
        return np.broadcast_to((1.0 + scale)[..., None], phi.shape)

    def control(self, delta: np.ndarray | None, theta: np.ndarray, phi: np.ndarray, scale: np.ndarray | None
                ) -> tuple[np.ndarray, np.ndarray | None]:
        """``(u, θ̂ᵀδ)``: the law (22) and its network estimate (``None`` for the comparison law)."""
        g = self.gains
        if self.conventional:
            magnitude, direction = np.abs(phi), np.sign(phi)
            return -phi - direction * (g.k1 * magnitude ** g.a + g.k2 * magnitude ** g.b + g.sign_gain), None
        estimate = (delta[..., None, :] @ theta)[..., 0, :]
        return -phi - scale[..., None] * phi - g.sign_gain * np.sign(phi) - estimate, estimate

    def uncertainty(self, p: np.ndarray, v: np.ndarray) -> np.ndarray:
        """``g_ic = A_ic v_ic sin(f_ic p_iy)`` of the followers' positions and velocities ``(…, N, n)``."""
        s = self.scenario
        return s.amplitude * v * np.sin(s.frequency * p[..., 1:2])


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
        size = agents * n
        # the followers' (p_c, v_c) entries of the state, per coordinate c: (n, 2N), as ROS2's stiff block
        follower = np.arange(self.N)[None, :] * n + np.arange(n)[:, None]
        self._stiff_entries = np.concatenate([follower, size + follower], axis=1)
        self._eye: tuple[float, np.ndarray] | None = None
        self._node: tuple | None = None

    def unpack(self, z: np.ndarray):
        """``(p, v, θ̂)`` views of the state ``z``."""
        agents, n = self.shape
        size = agents * n
        return z[:size].reshape(agents, n), z[size:2 * size].reshape(agents, n), z[2 * size:].reshape(self.N, self.m, n)

    def _evaluate(self, z: np.ndarray):
        # The law's pieces at z on the active topology. The engine evaluates f at a node, then asks
        # for J at the same node (the same array, never modified in place): the memo serves both.
        node = self._node
        if node is not None and node[0] is z and node[1] == self.index:
            return node[2]
        agents, n = self.shape
        theta = z[2 * agents * n:].reshape(self.N, self.m, n)
        pv = z[:2 * agents * n].reshape(2, agents, n)
        ws, phi = self.law.composite(self.law.rows[self.index], pv)
        scale = None if self.law.conventional else self.law.scale(ws, theta, phi)
        pieces = (pv, theta, phi, scale)
        self._node = (z, self.index, pieces)
        return pieces

    def parts(self, t: float, z: np.ndarray):
        """``(p, v, u, θ̂̇, θ̂ᵀδ)`` at ``(t, z)`` on the active topology (zeros for θ̂ with the comparison law)."""
        pv, theta, phi, scale = self._evaluate(z)
        law, N, g = self.law, self.N, self.law.gains
        if law.conventional:
            u, _ = law.control(None, theta, phi, None)
            return pv[0], pv[1], u, np.zeros_like(theta), np.zeros_like(phi)
        delta = self.scenario.rbf.activations(t, np.concatenate([pv[0, :N], pv[1, :N]], axis=1))
        u, estimate = law.control(delta, theta, phi, scale)
        theta_dot = g.nu * delta[:, :, None] * phi[:, None, :] - g.rho * theta
        return pv[0], pv[1], u, theta_dot, estimate

    def feedback_gain(self, z: np.ndarray) -> np.ndarray:
        """``(N, n)``: ``∂u_ic/∂φ_ic`` of the law, the stiff part of ROS2's ``J`` (see :meth:`stiff`).

        Proposed law (22): ``1 + (Λ_i + Θ_i)/(‖φ_i‖² + e)`` (the gains frozen, as ``J`` may be any
        matrix); comparison law: ``1 + k1 a |φ|^{a−1} + k2 b |φ|^{b−1}``, capped where ``|φ| → 0``.
        """
        _, _, phi, scale = self._evaluate(z)
        return self.law.feedback_gain(phi, scale)

    def stiff(self, t: float, z: np.ndarray, h: float) -> Callable[[np.ndarray], np.ndarray]:
        """ROS2's ``solve(b) = (I − hJ)⁻¹ b`` with ``J`` the followers' stiff block: per coordinate ``c``,
        ``[[0, I], [−α C_c L, −β C_c L]]`` on ``(p_c, v_c)`` with ``C_c = diag(feedback_gain[:, c])``
        (``u ≈ −C φ``, ``φ = αw + βs``), zero elsewhere — the high-gain feedback of the law.

        ``I − hJ`` is inverted once: ROS2 solves with it twice per step.
        """
        N, g = self.N, self.law.gains
        n = self.shape[1]
        if self._eye is None or self._eye[0] != h:  # [[I, −hI], [0, I]] per coordinate; h is fixed in a run
            eye = np.tile(np.eye(2 * N), (n, 1, 1))
            eye[:, :N, N:] -= h * np.eye(N)
            self._eye = (h, eye)
        W = self._eye[1].copy()
        scaled = self.feedback_gain(z).T[:, :, None] * self.scenario.blocks(self.index)[0][None, :, :]  # C_c L
        W[:, N:, :N] += h * g.alpha * scaled
        W[:, N:, N:] += h * g.beta * scaled
        inverse = np.linalg.inv(W)
        entries = self._stiff_entries

        def solve(b: np.ndarray) -> np.ndarray:
            out = np.array(b, dtype=float)
            out[entries] = (inverse @ out[entries][:, :, None])[:, :, 0]
            return out

        return solve

    def __call__(self, t: float, z: np.ndarray, lookup) -> np.ndarray:
        pv, theta, phi, scale = self._evaluate(z)
        law, N, size = self.law, self.N, pv[0].size
        out = np.empty_like(z)
        out[:size] = z[size:2 * size]
        acceleration = out[size:2 * size].reshape(self.shape)
        follower_p, follower_v = pv[0, :N], pv[1, :N]
        uncertainty = law.uncertainty(follower_p, follower_v)
        if law.conventional:
            acceleration[:N] = uncertainty + law.control(None, theta, phi, None)[0]
            out[2 * size:] = 0.0
        else:
            g = law.gains
            delta = self.scenario.rbf.activations(t, np.concatenate([follower_p, follower_v], axis=1))
            acceleration[:N] = uncertainty + law.control(delta, theta, phi, scale)[0]
            # θ̂̇ (19) written in place into the output
            theta_dot = out[2 * size:].reshape(theta.shape)
            np.multiply(g.nu * delta[:, :, None], phi[:, None, :], out=theta_dot)
            theta_dot -= g.rho * theta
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
    pv = states[:, :2 * size].reshape(T, 2, agents, n)
    theta = states[:, 2 * size:].reshape(T, N, m, n)
    topology = np.array([scenario.topology_index(float(t)) for t in times], dtype=int)
    with np.errstate(over="ignore", invalid="ignore"):  # a diverged run's last states overflow the powers
        ws, phi = law.composite(law.rows[topology][:, None], pv)
        follower_p, follower_v = pv[:, 0, :N], pv[:, 1, :N]
        uncertainty = law.uncertainty(follower_p, follower_v)
        if law.conventional:
            control, estimate = law.control(None, theta, phi, None)[0], np.zeros_like(phi)
        else:
            delta = scenario.rbf.activations_over(times, np.concatenate([follower_p, follower_v], axis=-1))
            control, estimate = law.control(delta, theta, phi, law.scale(ws, theta, phi))
        # (23)–(24): p̃ = Y(p + L⁻¹L_l p_0), per sample with its topology's Y and hull weights
        Y = np.stack([scenario.blocks(k)[2] for k in range(len(scenario.topologies))])[topology][:, :, None]
        weights = np.stack([scenario.blocks(k)[3] for k in range(len(scenario.topologies))])[topology][:, None]
        errors = Y[:, None] * (pv[:, :, :N] + weights @ pv[:, :, N:])
    # copies, so that a run's arrays do not hold the engine's whole state array
    p, v, theta = (np.ascontiguousarray(x) for x in (pv[:, 0], pv[:, 1], theta))
    return dict(p=p, v=v, theta=theta, p_error=errors[:, 0], v_error=errors[:, 1], topology=topology,
                uncertainty=uncertainty, estimate=estimate, nn_error=uncertainty - estimate, control=control)
