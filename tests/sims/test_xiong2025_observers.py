"""Tests of sims.xiong2025_observers (the DFTO (4) and the FTDO (7)–(8) of xiong2025).

Independent references: the equations written agent by agent with Python loops; Theorem 2's error
equations (χ) written out separately; the Lyapunov function V_k = ½x̃_kᵀ(L + B)x̃_k and Theorem 1's
per-channel bound (stability.settling); a known disturbance the FTDO must recover.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from sims import xiong2025_plant as plant
from sims.engine import SimulationOptions, simulate
from stability.xiong2025_conditions import ftdo_matrices
from sims.xiong2025_observers import (
    DFTO, LAMBDA_MIN, PAPER_FTDO_GAINS, DFTOGains, FTDO, dfto_rhs, ftdo_initial, ftdo_rhs,
)
from stability.errors import DimensionError, SpecError
from stability.settling import xiong2025_observer_rate, xiong2025_observer_time

ARM = plant.ArmParameters()
ADJACENCY, PINNING = plant.graph()
F0, G0 = plant.leader_functions(ARM)
ZERO = lambda k, xbar: 0.0  # noqa: E731 — a leader whose channels do not interact (f0 = g0 = 0)
LAMBDA = float(np.linalg.eigvalsh(np.diag(ADJACENCY.sum(1) + PINNING) - ADJACENCY)[0])


def _sig(x, p):
    return math.copysign(abs(x) ** p, x) if x != 0 else 0.0


# --- DFTO: the right-hand side, agent by agent ------------------------------------------------------

def _dfto_loops(xhat, x0, a, b, gains, gamma_sum):
    n_agents, n = xhat.shape
    xi = np.zeros((n_agents, n))
    for i in range(n_agents):
        for k in range(n):
            xi[i, k] = sum(a[i, j] * (xhat[i, k] - xhat[j, k]) for j in range(n_agents)) + b[i] * (xhat[i, k] - x0[k])
    out = np.zeros((n_agents, n))
    for i in range(n_agents):
        for k in range(n):
            if gamma_sum == "network":
                s = sum(abs(xi[l, m]) for m in range(k + 1) for l in range(n_agents))
            else:
                s = sum(abs(xi[i, m]) for m in range(k + 1))
            value = (-gains.alpha[k] * _sig(xi[i, k], 1 - 1 / gains.mu)
                     - gains.beta[k] * _sig(xi[i, k], 1 + 1 / gains.mu)
                     - gains.gamma[k] * np.sign(xi[i, k]) * s)
            own = xhat[i, :k + 1]
            value += plant.f(k + 1, own, ARM)
            if k < n - 1:
                value += plant.g(k + 1, ARM) * xhat[i, k + 1]
            else:
                value -= gains.c * np.sign(xi[i, k])
            out[i, k] = value
    return out


@pytest.mark.parametrize("gamma_sum", ["network", "local"])
def test_dfto_rhs_matches_the_equations_written_agent_by_agent(gamma_sum):
    rng = np.random.default_rng(7)
    gains = DFTOGains.paper(1)
    for _ in range(5):
        xhat, x0 = rng.normal(scale=3.0, size=(5, 3)), rng.normal(size=3)
        got = dfto_rhs(xhat, x0, ADJACENCY, PINNING, gains, F0, G0, gamma_sum=gamma_sum)
        assert got.shape == (5, 3)
        np.testing.assert_allclose(got, _dfto_loops(xhat, x0, ADJACENCY, PINNING, gains, gamma_sum), rtol=1e-12,
                                   atol=1e-12)


def test_dfto_leading_axes_are_independent_copies():
    rng = np.random.default_rng(3)
    obs = DFTO(ADJACENCY, PINNING, DFTOGains.paper(2))
    xhat, x0 = rng.normal(size=(2, 4, 5, 3)), rng.normal(size=(2, 4, 3))
    batch = obs.rhs(xhat, x0, F0, G0)
    assert batch.shape == (2, 4, 5, 3)
    np.testing.assert_allclose(batch[1, 2], obs.rhs(xhat[1, 2], x0[1, 2], F0, G0), rtol=1e-14)
    assert obs.local_errors(xhat, x0).shape == (2, 4, 5, 3) and obs.lyapunov(xhat, x0).shape == (2, 4, 3)


def test_dfto_errors_and_lyapunov_are_the_graph_quantities():
    rng = np.random.default_rng(5)
    obs = DFTO(ADJACENCY, PINNING, DFTOGains.paper())
    xhat, x0 = rng.normal(size=(5, 3)), rng.normal(size=3)
    coupling = np.array(plant.LAPLACIAN, dtype=float) + np.diag(PINNING)
    np.testing.assert_allclose(obs.local_errors(xhat, x0), coupling @ (xhat - x0), rtol=1e-13)
    error = xhat - x0
    np.testing.assert_allclose(obs.lyapunov(xhat, x0), [0.5 * error[:, k] @ coupling @ error[:, k] for k in range(3)],
                               rtol=1e-13)
    assert LAMBDA == pytest.approx(0.133802, abs=1e-6) and round(LAMBDA_MIN, 4) == 0.1338


def test_dfto_paper_gains_and_the_gamma_reading():
    one, two = DFTOGains.paper(1), DFTOGains.paper(2)
    assert (one.alpha, one.beta, one.mu, one.c, two.c) == ((2.7,) * 3, (7.8,) * 3, 2.0, 10.0, 50.0)
    np.testing.assert_allclose(np.array(one.gamma) * LAMBDA_MIN, [0.1, 0.1, 0.4])
    np.testing.assert_allclose(np.array(two.gamma) * LAMBDA_MIN, [20.0] * 3)
    np.testing.assert_allclose(DFTOGains.paper(1, gamma_reading="multiply").gamma,
                               np.array([0.1, 0.1, 0.4]) * LAMBDA_MIN)
    # Theorem 1 with these α, β on this graph: ε ≈ 1 (docs/reconstruction/settling_lemmas.md).
    assert xiong2025_observer_rate(2.7, 7.8, LAMBDA, 5, 2.0) == pytest.approx(1.004, abs=1e-3)


# --- DFTO: convergence ----------------------------------------------------------------------------

def _settle(t, err, threshold):
    above = np.nonzero(err > threshold)[0]
    return 0.0 if above.size == 0 else (math.inf if above[-1] + 1 == t.size else float(t[above[-1] + 1]))


@pytest.mark.slow
def test_dfto_converges_from_errors_over_four_decades_and_each_channel_v_decreases():
    # Channels that do not interact (f0 = g0 = 0): Theorem 1's per-channel inequality
    # V̇_k ≤ −εV_k^{3/4} − εV_k^{5/4} holds, so each V_k must decrease and settle within πμ/ε.
    obs = DFTO(ADJACENCY, PINNING, DFTOGains.paper(1))
    scales = np.array([1e-1, 1e1, 1e3])
    xhat0 = scales[:, None, None] * np.random.default_rng(1).uniform(-1.0, 1.0, size=(3, 5, 3))
    tr = simulate(lambda t, s, lookup: obs.rhs(s.reshape(3, 5, 3), np.zeros(3), ZERO, ZERO).ravel(), xhat0.ravel(),
                  options=SimulationOptions(dt=2.5e-4, t_end=4.0, record_every=8))
    assert not tr.diverged
    xhat = tr.x.reshape(-1, 3, 5, 3)
    bound = xiong2025_observer_time(1, 2.0, xiong2025_observer_rate(2.7, 7.8, LAMBDA, 5, 2.0)).bound
    assert bound == pytest.approx(6.26, abs=0.01)
    times = [_settle(tr.t, np.abs(xhat[:, r]).max(axis=(1, 2)), 1e-2) for r in range(3)]
    assert max(times) < bound, times  # measured 0.14, 1.74, 3.56 s
    v = obs.lyapunov(xhat, np.zeros(3))  # (T, 3 runs, 3 channels)
    floor = 1e-5  # below it the sign terms chatter at a level ∝ dt
    steps = np.diff(v, axis=0)
    assert np.all((steps <= 1e-12 * v[:-1]) | (v[:-1] < floor))
    assert np.all(v[-1] < floor)


@pytest.mark.slow
@pytest.mark.parametrize("case, limit", [("a", 1.2), ("b", 2.0)])
def test_dfto_paper_gains_on_the_arm_with_a_static_leader(case, limit):
    # The arm at rest at the origin (u0 = 0): Remark 9's "within 1.2 s" holds for (a); (b) takes 1.85 s.
    obs = DFTO(ADJACENCY, PINNING, DFTOGains.paper(1))
    xhat0 = plant.initial_conditions(case).xhat
    tr = simulate(lambda t, s, lookup: obs.rhs(s.reshape(5, 3), np.zeros(3), F0, G0).ravel(), xhat0.ravel(),
                  options=SimulationOptions(dt=5e-4, t_end=2.5, record_every=2))
    time = _settle(tr.t, np.abs(tr.x).max(axis=1), 1e-2)
    assert time < limit, time  # measured 1.03 s (a), 1.85 s (b)
    assert np.abs(tr.x[-1]).max() < 2e-3


@pytest.mark.slow
def test_dfto_paper_c3_cannot_dominate_the_input_of_this_arm():
    # Finding: Theorem 1 needs c_3 ≥ max|g_03 u_0|; for the arm tracking 2 sin(2.25t) that is ≈ 1.2e3
    # (leader_input_bound / M), not the paper's 10, and the estimates stay off by more than 1 rad.
    assert plant.leader_input_bound([2 * 2.25**k for k in range(4)], ARM) / ARM.M > 1e3
    obs = DFTO(ADJACENCY, PINNING, DFTOGains.paper(1))
    ic = plant.initial_conditions("a")

    def rhs(t, s, lookup):
        x0 = s[:3]
        u0 = plant.leader_input(x0, plant.sine_reference(t), ARM)
        return np.concatenate([plant.leader_rhs(x0, u0, ARM), obs.rhs(s[3:].reshape(5, 3), x0, F0, G0).ravel()])

    tr = simulate(rhs, np.concatenate([ic.x0, ic.xhat.ravel()]), options=SimulationOptions(dt=1e-3, t_end=3.0))
    late = tr.t > 2.0
    error = np.abs(tr.x[late, 3::3] - tr.x[late, :1])  # x̂^i_01 − x_01
    assert error.max() > 1.0  # measured 1.5 rad (and 17.6 A in channel 3); with c_3 = 1300, 1.8e-3 at dt = 5e-5


def test_dfto_validation_names_the_field():
    gains = DFTOGains.paper()
    with pytest.raises(DimensionError, match="^adjacency:"):
        DFTO(np.ones((5, 4)), PINNING, gains)
    with pytest.raises(SpecError, match="^adjacency:"):
        DFTO(np.ones((5, 5)), PINNING, gains)  # nonzero diagonal
    with pytest.raises(SpecError, match="^pinning:"):
        DFTO(ADJACENCY, np.zeros(5), gains)
    with pytest.raises(DimensionError, match="^pinning:"):
        DFTO(ADJACENCY, np.ones(4), gains)
    with pytest.raises(SpecError, match="^gamma_sum:"):
        DFTO(ADJACENCY, PINNING, gains, "global")
    with pytest.raises(SpecError, match="^gains:"):
        DFTO(ADJACENCY, PINNING, {"alpha": 1})
    with pytest.raises(SpecError, match=r"^mu: expected a finite number >= 1, got 0.5"):
        dataclasses.replace(gains, mu=0.5)
    with pytest.raises(SpecError, match=r"^alpha\[1\]:"):
        dataclasses.replace(gains, alpha=(1.0, 0.0, 1.0))
    with pytest.raises(SpecError, match="^gamma_reading:"):
        DFTOGains.paper(1, gamma_reading="times")
    with pytest.raises(SpecError, match="^scenario:"):
        DFTOGains.paper(3)
    obs = DFTO(ADJACENCY, PINNING, gains)
    with pytest.raises(DimensionError, match=r"^xhat: expected shape \(\.\.\., 5, 3\)"):
        obs.rhs(np.zeros((5, 2)), np.zeros(3), F0, G0)
    with pytest.raises(DimensionError, match="^x0:"):
        obs.rhs(np.zeros((5, 3)), np.zeros(2), F0, G0)
    with pytest.raises(DimensionError, match="^f0:"):
        obs.rhs(np.zeros((5, 3)), np.zeros(3), lambda k, xbar: np.zeros(4), G0)
    with pytest.raises(SpecError, match="^adjacency: expected a symmetric"):
        DFTO(np.triu(ADJACENCY), PINNING, gains).lyapunov(np.zeros((5, 3)), np.zeros(3))


# --- FTDO: the right-hand side and Theorem 2's error equations ---------------------------------------

def _ftdo_loops(z, x, model, gains, rho, varrho):
    n_agents, n, order = z.shape
    out = np.zeros_like(z)
    for i in range(n_agents):
        for j in range(n):
            k = gains[i, j] if gains.ndim == 3 else gains
            e = z[i, j, 0] - x[i, j]
            for m in range(1, order + 1):
                rho_m, varrho_m = m * rho - (m - 1), m * varrho - (m - 1)
                value = -k[2 * m - 2] * _sig(e, rho_m) - k[2 * m - 1] * _sig(e, varrho_m)
                if m < order:
                    value += z[i, j, m]
                if m == 1:
                    value += model[i, j]
                out[i, j, m - 1] = value
    return out


def test_ftdo_rhs_matches_the_equations_written_agent_by_agent():
    rng = np.random.default_rng(11)
    shared = np.array(PAPER_FTDO_GAINS)
    own = rng.uniform(1.0, 50.0, size=(5, 3, 8))  # k_ijg per follower and channel
    for gains in (shared, own):
        z, x, model = rng.normal(scale=2.0, size=(5, 3, 4)), rng.normal(size=(5, 3)), rng.normal(size=(5, 3))
        got = ftdo_rhs(z, x, model, gains, 0.8, 1.2)
        assert got.shape == (5, 3, 4)
        np.testing.assert_allclose(got, _ftdo_loops(z, x, model, gains, 0.8, 1.2), rtol=1e-12, atol=1e-12)


def test_ftdo_error_dynamics_are_theorem_2_chi_equations():
    # χ_1 = x − z_1, χ_m = d^{(m−2)} − z_m; the plant ẋ = model + d.  Observer minus plant must give
    # χ̇_m = χ_{m+1} − k_{2m−1}⌈χ_1⌋^{ρ_m} − k_{2m}⌈χ_1⌋^{ϱ_m}, χ̇_l = … + d^{(l−1)}.
    rng = np.random.default_rng(13)
    obs, k = FTDO.paper(), PAPER_FTDO_GAINS
    z, x, model = rng.normal(size=(5, 3, 4)), rng.normal(size=(5, 3)), rng.normal(size=(5, 3))
    d = rng.normal(size=(5, 3, 5))  # d, ḋ, d̈, d⃛, d⁗ at this instant
    zdot = obs.rhs(z, x, model)
    xdot = model + d[..., 0]
    chi = np.concatenate([(x - z[..., 0])[..., None], d[..., :3] - z[..., 1:]], axis=-1)
    observed = np.concatenate([(xdot - zdot[..., 0])[..., None], d[..., 1:4] - zdot[..., 1:]], axis=-1)
    for i in range(5):
        for j in range(3):
            c = chi[i, j]
            for m in range(1, 5):
                rho_m, varrho_m = 0.8 * m - (m - 1), 1.2 * m - (m - 1)
                expected = -k[2 * m - 2] * _sig(c[0], rho_m) - k[2 * m - 1] * _sig(c[0], varrho_m)
                expected += c[m] if m < 4 else d[i, j, 3]
                assert observed[i, j, m - 1] == pytest.approx(expected, rel=1e-12, abs=1e-12)


def _followers_with_ftdo(method, dt, t_end=4.0):
    """Five open-loop followers (u = 0) from (b) under (10, 2, 1)·sin(πt), each with its FTDO."""
    obs, s = FTDO.paper(), np.array(plant.FOLLOWER_SCALES)
    x0 = plant.initial_conditions("b").x

    def rhs(t, y, lookup):
        x, z = y[:15].reshape(5, 3), y[15:].reshape(5, 3, 4)
        model = plant.follower_model(x, np.zeros(5), s, ARM)
        return np.concatenate([(model + plant.disturbance(t)).ravel(), obs.rhs(z, x, model).ravel()])

    every = max(1, round(5e-3 / dt))
    return simulate(rhs, np.concatenate([x0.ravel(), ftdo_initial(x0, 4).ravel()]),
                    options=SimulationOptions(dt=dt, t_end=t_end, method=method, record_every=every),
                    stiff=(lambda t, y, h: (lambda b: b)) if method == "ros2" else None)


@pytest.fixture(scope="module")
def ftdo_run():
    return _followers_with_ftdo("rk4", 1e-3)


def test_ftdo_estimates_the_disturbance_after_its_transient(ftdo_run):
    tr = ftdo_run
    z = tr.x[:, 15:].reshape(-1, 5, 3, 4)
    amplitude = np.array(plant.DISTURBANCE_AMPLITUDES)
    d = amplitude * np.sin(np.pi * tr.t)[:, None, None]
    late = tr.t > 2.0
    error = np.abs(z[..., 1] - d)[late].max(axis=(0, 1))
    assert np.all(error < [0.06, 2e-4, 2e-5]), error  # measured 5.50e-2, 1.22e-4, 7.8e-6
    relative = (np.abs(z[..., 1] - d) / amplitude).max(axis=(1, 2))
    assert _settle(tr.t, relative, 0.01) < 0.7  # within 1 % of the amplitude after 0.60 s
    rate = amplitude * np.pi * np.cos(np.pi * tr.t)[:, None, None]  # z_3 estimates ḋ
    assert (np.abs(z[..., 2] - rate)[late].max(axis=(0, 1)) / (amplitude * np.pi) < [0.08, 0.01, 0.01]).all()
    np.testing.assert_allclose(z[late, ..., 0], tr.x[late, :15].reshape(-1, 5, 3), atol=1e-3)  # z_1 tracks x


def test_ftdo_needs_no_small_step_and_ros2_without_its_jacobian_agrees(ftdo_run):
    coarse = _followers_with_ftdo("rk4", 5e-3)
    heun = _followers_with_ftdo("ros2", 1e-3)  # J = 0: what a ROS2 loop should use for the FTDO block
    late = ftdo_run.t > 2.0
    z = ftdo_run.x[late, 15:].reshape(-1, 5, 3, 4)
    for other in (coarse, heun):  # measured: d̂ within 2.5e-4 (RK4 at 5e-3), 2.5e-5 (Heun), ḋ̂ within 0.03
        np.testing.assert_array_equal(other.t, ftdo_run.t)
        w = other.x[late, 15:].reshape(-1, 5, 3, 4)
        np.testing.assert_allclose(w[..., 1], z[..., 1], rtol=0, atol=1e-3)
        np.testing.assert_allclose(w[..., 2], z[..., 2], rtol=0, atol=0.05)


def test_ftdo_matrices_initial_state_and_validation():
    a1, a2 = ftdo_matrices(PAPER_FTDO_GAINS)
    assert np.all(np.linalg.eigvals(a1).real < 0) and np.allclose(np.linalg.eigvals(a2), -6.0, atol=1e-2)
    assert ftdo_initial(np.ones((5, 3)), 4).shape == (5, 3, 4)
    with pytest.raises(SpecError, match="^order:"):
        ftdo_initial(np.ones((5, 3)), 1)
    with pytest.raises(DimensionError, match="^gains:"):
        FTDO(PAPER_FTDO_GAINS[:7], 0.8, 1.2)
    with pytest.raises(SpecError, match="^gains:"):
        FTDO((1.0, -1.0, 1.0, 1.0), 0.6, 1.2)
    with pytest.raises(SpecError, match="^varrho:"):
        FTDO(PAPER_FTDO_GAINS, 0.8, 1.0)
    with pytest.raises(SpecError, match="^rho:"):
        FTDO(PAPER_FTDO_GAINS, 1.0, 1.2)
    obs = FTDO.paper()
    with pytest.raises(DimensionError, match=r"^z: expected shape \(\.\.\., 4\)"):
        obs.rhs(np.zeros((5, 3, 3)), np.zeros((5, 3)), np.zeros((5, 3)))
    with pytest.raises(DimensionError, match="^model:"):
        obs.rhs(np.zeros((5, 3, 4)), np.zeros((5, 3)), np.zeros((5, 2)))
    with pytest.raises(SpecError, match=r"^k\["):
        ftdo_matrices(np.ones((2, 4)))
