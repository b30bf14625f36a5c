"""li2025's UGV side (sims.li2025_ugv, sims.li2025_ugv_law): the RPF (35), h (41), the errors (37), the
manifold (38), the controller (49) and its sign, the adaptive laws (50)–(51), closed loops, bad input.

Independent checks: finite differences for every derivative, term-by-term loops for the matrix forms,
and the closed-loop sliding dynamics the law is designed for, measured along a simulated run. The
closed loops from Table 1's start are expected failures (module doc of sims.li2025_ugv: the manifold
is out of reach there), marked ``xfail(strict=True)`` so that a change of the readings shows up.
"""

import math

import numpy as np
import pytest

from sims.li2025_ugv import UgvLaw, UgvSignals, adaptive_rates, controller_rhs, ugv_acceleration
from sims.li2025_ugv_law import (formation_errors, h, h_slope, manifold_gain, repulsive_potential,
                                 repulsive_potential_rate, sliding_lyapunov, sliding_manifold)
from stability.errors import DimensionError, SpecError
from stability.li2025_problem import LI2025_PROBLEM, LI2025_STRAIGHT_LINE, LI2025_TABLE1_ORDER, LiProblem, UgvGains

GAINS = LI2025_PROBLEM.ugv
R_IN, R_OUT, RHO = GAINS.R_in, GAINS.R_out, GAINS.rho
UGV = slice(6, 9)


def pair(d):
    """Two UGVs at distance ``d`` along a skew direction."""
    direction = np.array([0.6, 0.8])
    return np.array([[1.0, -2.0], [1.0, -2.0] + d * direction])


def J12(d):
    return float(repulsive_potential(pair(d), R_IN, R_OUT, RHO)[0, 1])


# ------------------------------------------------------------------------------------------------ RPF (35)
def test_rpf_values_zero_beyond_r_out_and_infinite_at_r_in():
    for d in (R_OUT + 1e-9, 7.0, 50.0):
        assert J12(d) == 0.0
    d = 4.5
    assert J12(d) == pytest.approx(RHO * (R_OUT**2 - d**2) ** 2 / (d**2 - R_IN**2) ** 2, rel=1e-14)
    assert J12(R_IN) == math.inf and J12(R_IN - 0.5) == math.inf
    near = [J12(R_IN + eps) for eps in (1e-1, 1e-2, 1e-3, 1e-4)]
    assert all(b > 50 * a for a, b in zip(near, near[1:]))     # ~ (2 R_in ε)^{-2}: a factor 100 per decade
    x = np.random.default_rng(1).uniform(-5, 5, (4, 5, 2))
    J = repulsive_potential(x, R_IN, R_OUT, RHO)
    assert J.shape == (4, 5, 5) and np.all(np.diagonal(J, axis1=-2, axis2=-1) == 0)
    assert np.array_equal(J, np.swapaxes(J, -1, -2))


def test_rpf_is_c1_at_r_out():
    # J = 0 beyond R_out, so C¹ means the inner one-sided quotient −J(R_out − ε)/ε → 0, like
    # ρ(2R_out)²ε/(R_out² − R_in²)² (J is quadratic in the depth ε)
    assert J12(R_OUT) == 0.0
    scale = RHO * 4 * R_OUT**2 / (R_OUT**2 - R_IN**2) ** 2
    for eps in (1e-2, 1e-3, 1e-4, 1e-5):
        quotient = (J12(R_OUT) - J12(R_OUT - eps)) / eps
        assert quotient == pytest.approx(-scale * eps, rel=5 * eps)
        outer = (J12(R_OUT + eps) - J12(R_OUT)) / eps
        assert outer == 0.0
    rate = repulsive_potential_rate(pair(R_OUT - 1e-9), [[0, 0], [1, 0]], R_IN, R_OUT, RHO)[0, 1]
    assert abs(rate) < 1e-9


def test_rpf_rate_matches_finite_differences_along_a_moving_pair():
    rng = np.random.default_rng(2)
    x = np.array([[0.0, 0.0], [4.0, 1.0], [2.0, 4.5], [9.0, 9.0]])
    v = rng.normal(size=(4, 2))
    rate = repulsive_potential_rate(x, v, R_IN, R_OUT, RHO)
    dt = 1e-6
    fd = (repulsive_potential(x + dt * v, R_IN, R_OUT, RHO) - repulsive_potential(x - dt * v, R_IN, R_OUT, RHO)) / (2 * dt)
    assert np.abs(rate).max() > 1e-3                              # some pairs are inside R_out
    np.testing.assert_allclose(rate, fd, rtol=1e-6, atol=1e-10)
    g, g_rate = manifold_gain(x, v, g0=0.01, R_in=R_IN, R_out=R_OUT, rho=RHO)
    np.testing.assert_allclose(g, 0.01 + repulsive_potential(x, R_IN, R_OUT, RHO).sum(axis=1))
    np.testing.assert_allclose(g_rate, fd.sum(axis=1), rtol=1e-6, atol=1e-10)
    assert np.isnan(repulsive_potential_rate(pair(R_IN), [[0, 0], [1, 0]], R_IN, R_OUT, RHO)[0, 1])


# ------------------------------------------------------------------------------------------------ h (41), ν2 (45)
@pytest.mark.parametrize("mu2, r0, delta", [(GAINS.mu2, GAINS.r0, GAINS.delta), (0.7, 1.5, 0.3), (0.2, 1.9, 0.05)])
def test_h_continuous_c1_odd_and_sig_beyond_delta(mu2, r0, delta):
    eps = 1e-9
    below, above = h(delta - eps, mu2, r0, delta), h(delta + eps, mu2, r0, delta)
    assert float(below) == pytest.approx(delta**mu2, rel=1e-7) and float(above) == pytest.approx(delta**mu2, rel=1e-7)
    slope_in, slope_out = h_slope(delta - eps, mu2, r0, delta), h_slope(delta + eps, mu2, r0, delta)
    assert float(slope_in) == pytest.approx(mu2 * delta ** (mu2 - 1), rel=1e-6)
    assert float(slope_out) == pytest.approx(mu2 * delta ** (mu2 - 1), rel=1e-6)
    # one-sided difference quotients at δ agree (C¹)
    q = 1e-6
    left = (h(delta, mu2, r0, delta) - h(delta - q, mu2, r0, delta)) / q
    right = (h(delta + q, mu2, r0, delta) - h(delta, mu2, r0, delta)) / q
    assert float(left) == pytest.approx(float(right), rel=1e-4)
    e = np.linspace(-3, 3, 601)
    np.testing.assert_array_equal(h(-e, mu2, r0, delta), -h(e, mu2, r0, delta))
    np.testing.assert_array_equal(h_slope(-e, mu2, r0, delta), h_slope(e, mu2, r0, delta))
    far = np.abs(e) > delta
    np.testing.assert_allclose(h(e, mu2, r0, delta)[far], np.sign(e[far]) * np.abs(e[far]) ** mu2, rtol=1e-14)
    assert float(h(0.0, mu2, r0, delta)) == 0.0 and np.isfinite(h_slope(0.0, mu2, r0, delta))


@pytest.mark.parametrize("mu2, r0, delta", [(GAINS.mu2, GAINS.r0, GAINS.delta), (0.7, 1.5, 0.3)])
def test_h_slope_matches_finite_differences(mu2, r0, delta):
    e = np.concatenate([np.linspace(-2, -1e-3, 97), np.linspace(1e-3, 2, 97)])
    e = e[np.abs(np.abs(e) - delta) > 1e-4]                       # away from the branch point
    step = 1e-7
    fd = (h(e + step, mu2, r0, delta) - h(e - step, mu2, r0, delta)) / (2 * step)
    np.testing.assert_allclose(h_slope(e, mu2, r0, delta), fd, rtol=1e-5)


# ------------------------------------------------------------------------------------------------ errors (37), manifold (38)
def random_graph(rng, n):
    a = np.triu(rng.integers(0, 2, (n, n)) * rng.uniform(0.5, 2, (n, n)), 1)
    return a + a.T, rng.integers(0, 2, n) * rng.uniform(0.5, 2, n)


def test_errors_term_by_term():
    rng = np.random.default_rng(3)
    n = 4
    a, b = random_graph(rng, n)
    x, v, offsets = rng.normal(size=(n, 2)), rng.normal(size=(n, 2)), rng.normal(size=(n, 2))
    x0, v0 = rng.normal(size=2), rng.normal(size=2)
    e1, e2 = formation_errors(x, v, x0, v0, offsets, a, b)
    for i in range(n):
        want1 = sum(a[i, j] * (x[i] - x[j] - (offsets[i] - offsets[j])) for j in range(n)) + b[i] * (x[i] - x0 - offsets[i])
        want2 = sum(a[i, j] * (v[i] - v[j]) for j in range(n)) + b[i] * (v[i] - v0)
        np.testing.assert_allclose(e1[i], want1, atol=1e-13)
        np.testing.assert_allclose(e2[i], want2, atol=1e-13)
    H = LI2025_PROBLEM.H_ugv
    adjacency, pinning = np.array(LI2025_PROBLEM.adjacency)[UGV, UGV], np.array(LI2025_PROBLEM.pinning)[UGV]
    x3 = rng.normal(size=(5, 3, 2))                                # batched
    e1, _ = formation_errors(x3, x3, x0, v0, np.array(LI2025_PROBLEM.ugv_offsets), adjacency, pinning)
    np.testing.assert_allclose(e1, np.einsum("ij,bjk->bik", H, x3 - x0 - np.array(LI2025_PROBLEM.ugv_offsets)))


def test_manifold_per_ugv_and_lyapunov():
    rng = np.random.default_rng(4)
    e1, e2, g = rng.normal(size=(3, 2)) * 2, rng.normal(size=(3, 2)), rng.uniform(0.01, 1, 3)
    s = sliding_manifold(e1, e2, g, GAINS)
    for i in range(3):
        for k in range(2):
            e = e1[i, k]
            if abs(e) > GAINS.delta:
                hv = math.copysign(abs(e) ** GAINS.mu2, e)
            else:
                a = (GAINS.r0 - GAINS.mu2) / (GAINS.r0 - 1) * GAINS.delta ** (GAINS.mu2 - 1)
                b = (GAINS.mu2 - 1) / (GAINS.r0 - 1) * GAINS.delta ** (GAINS.mu2 - GAINS.r0)
                hv = math.copysign(a * abs(e) + b * abs(e) ** GAINS.r0, e)
            want = GAINS.K1 * math.tanh(e2[i, k]) + g[i] * math.copysign(abs(e) ** GAINS.mu1, e) + GAINS.g2 * hv
            assert s[i, k] == pytest.approx(want, rel=1e-13)
    assert float(sliding_lyapunov(s)) == pytest.approx(0.5 * float(np.sum(s * s)))


# ------------------------------------------------------------------------------------------------ plant (11)
def test_plant_composes_saturation_attack_and_disturbance():
    rng = np.random.default_rng(5)
    x, v, u = rng.normal(size=(3, 2)), rng.normal(size=(3, 2)), rng.normal(size=(3, 2)) * 8
    t = 2.7
    got = ugv_acceleration(t, x, v, u, saturation=5.0, attack_amplitude=0.5, attacked=[1.0, 0.0, 1.0],
                           disturbance=LI2025_PROBLEM.ugv_disturbance)
    for i in range(3):
        for k in range(2):
            want = min(max(u[i, k], -5.0), 5.0) + (i != 1) * 0.5 * math.sin(x[i, k] + v[i, k]) \
                + float(LI2025_PROBLEM.ugv_disturbance[i][k](t))
            assert got[i, k] == pytest.approx(want, rel=1e-14)
    assert ugv_acceleration(t, x, v, u, saturation=None, attack_amplitude=0.0).tolist() == u.tolist()


# ------------------------------------------------------------------------------------------------ controller (49)
def random_state(rng, start_spread=0.4):
    x0 = np.array(LI2025_PROBLEM.leader.position)
    x = x0 + np.array(LI2025_PROBLEM.ugv_offsets) + rng.uniform(-start_spread, start_spread, (3, 2))
    v = rng.uniform(-0.5, 0.5, (3, 2))
    adaptive = np.column_stack([rng.uniform(0, 1, 3), rng.uniform(-1, 1, (3, 2))])
    return x, v, adaptive


@pytest.mark.parametrize("variant", ["proposed", "baseline"])
def test_implicit_solve_and_rhs_from_the_formula(variant):
    rng = np.random.default_rng(6)
    law = UgvLaw(LI2025_PROBLEM, variant=variant)
    x, v, adaptive = random_state(rng)
    x[2] = x[0] + [3.5, 0.5]                                       # one pair inside R_out: ġ ≠ 0
    u, sg = law.command(1.3, x, v, adaptive)
    np.testing.assert_allclose(law.H @ u, sg.rhs, atol=1e-12)
    # the printed form u_i = (Σ_j a_ij u_j + RHS_i)/(d_i + b_i), iterated (Jacobi), reaches the same u
    a, b = np.array(LI2025_PROBLEM.adjacency)[UGV, UGV], np.array(LI2025_PROBLEM.pinning)[UGV]
    w = np.zeros((3, 2))
    for _ in range(400):
        w = (a @ w + sg.rhs) / (a.sum(axis=1) + b)[:, None]
    np.testing.assert_allclose(w, u, atol=1e-9)
    assert abs(sg.g_rate).max() > 0
    # the RHS per UGV and axis, from (49) as printed
    G = GAINS
    for i in range(3):
        s = sg.s[i]
        unit = s / np.linalg.norm(s)
        phi = adaptive[i, 1:] if variant == "proposed" else np.zeros(2)
        for k in range(2):
            e1, e2 = sg.e1[i, k], sg.e2[i, k]
            sig = lambda z, p: math.copysign(abs(z) ** p, z)  # noqa: E731
            nu2 = G.mu2 * abs(e1) ** (G.mu2 - 1) if abs(e1) > G.delta else None
            if nu2 is None:
                a_ = (G.r0 - G.mu2) / (G.r0 - 1) * G.delta ** (G.mu2 - 1)
                b_ = (G.mu2 - 1) / (G.r0 - 1) * G.delta ** (G.mu2 - G.r0)
                nu2 = a_ + b_ * G.r0 * abs(e1) ** (G.r0 - 1)
            bracket = (G.alpha2 * sig(s[k], G.p2) + G.beta2 * sig(s[k], G.q2) + sg.g_rate[i] * sig(e1, G.mu1)
                       + sg.g[i] * G.mu1 * abs(e1) ** (G.mu1 - 1) * e2 + G.g2 * nu2 * e2 + adaptive[i, 0] * unit[k])
            assert sg.rhs[i, k] == pytest.approx(-math.cosh(e2) ** 2 / G.K1 * bracket - phi[k], rel=1e-12, abs=1e-12)
    assert np.array_equal(controller_rhs(sg.e1, sg.e2, sg.s, sg.g, sg.g_rate, adaptive[:, 0],
                                         adaptive[:, 1:] if variant == "proposed" else np.zeros((3, 2)), GAINS),
                          sg.rhs)


def test_adaptive_laws():
    rng = np.random.default_rng(7)
    law, baseline = UgvLaw(LI2025_PROBLEM), UgvLaw(LI2025_PROBLEM, variant="baseline")
    x, v, adaptive = random_state(rng)
    _, sg = law.command(0.4, x, v, adaptive)
    rate = law.adaptation(sg, adaptive)
    G = GAINS
    for i in range(3):
        assert rate[i, 0] == pytest.approx(G.k1 * np.linalg.norm(sg.s[i]) - 2 * G.k1 * G.k2 * adaptive[i, 0])
        want = G.tau * sg.s[i] / np.cosh(sg.e2[i]) ** 2 - G.mu_g * adaptive[i, 1:]
        np.testing.assert_allclose(rate[i, 1:], want, rtol=1e-13)
    _, sg = baseline.command(0.4, x, v, adaptive)
    rate = baseline.adaptation(sg, adaptive)
    assert np.all(rate[:, 1:] == 0) and np.all(rate[:, 0] != 0)
    varsigma_rate, phi_rate = adaptive_rates(sg.s, sg.e2, adaptive[:, 0], adaptive[:, 1:], GAINS)
    np.testing.assert_allclose(varsigma_rate, rate[:, 0])


@pytest.mark.parametrize("variant", ["proposed", "baseline"])
def test_the_one_pass_step_is_command_and_adaptation(variant):
    """UgvLaw.unchecked_step (the closed loop's) shares the pieces of (38), (49), (50)–(51): same numbers, bit for bit."""
    from sims.li2025_ugv_law import _gain

    rng = np.random.default_rng(11)
    law = UgvLaw(LI2025_PROBLEM, variant=variant)
    for batch in [(), (2,), (2, 3)]:
        states = [random_state(rng) for _ in range(int(np.prod(batch)))]
        x, v, adaptive = (np.array([state[k] for state in states]).reshape(batch + states[0][k].shape) for k in range(3))
        x[..., 2, :] = x[..., 0, :] + [3.5, 0.5]                   # one pair inside R_out: ġ ≠ 0
        u, signals = law.command(2.7, x, v, adaptive)
        step_u, step_signals, varsigma_rate, phi_rate = law.unchecked_step(LI2025_PROBLEM.leader.state(2.7), x, v,
                                                                           adaptive)
        rate = law.adaptation(signals, adaptive)
        assert np.array_equal(step_u, u) and np.array_equal(step_signals.rhs, signals.rhs)
        assert np.array_equal(varsigma_rate, rate[..., 0]) and np.array_equal(phi_rate, rate[..., 1:])
        # the RPF over the three pairs is the matrix's row sums, bit for bit
        g, g_rate = manifold_gain(x, v, g0=GAINS.g0, R_in=R_IN, R_out=R_OUT, rho=RHO)
        assert all(np.array_equal(p, q) for p, q in zip(_gain(x, v, GAINS.g0, R_IN, R_OUT, RHO), (g, g_rate)))
        np.testing.assert_array_equal(g, GAINS.g0 + repulsive_potential(x, R_IN, R_OUT, RHO).sum(axis=-1))


# ------------------------------------------------------------------------------------------------ closed loops
def closed_loop(problem, variant, t_end, *, start=None, adaptive=None, saturation=True, attack=True,
                disturbance=True, dt=1e-3):
    """RK4 of the three UGVs and the law's states; stops at a blow-up or when two UGVs come within R_in.

    Returns times, states (k, 3, 7) = [x, ẋ, ς̂, ϕ̂], the node signals, commands and whether it stopped early.
    """
    law, g = UgvLaw(problem, variant=variant), problem.ugv
    z = np.zeros((3, 7))
    z[:, :2] = problem.ugv_positions if start is None else start
    z[:, 2:4] = problem.ugv_velocities
    if adaptive is not None:
        z[:, 4:] = adaptive
    plant = dict(saturation=g.saturation if saturation else None, attack_amplitude=g.attack_amplitude if attack else 0.0,
                 disturbance=problem.ugv_disturbance if disturbance else None)

    def f(t, z):
        u, sg = law.command(t, z[:, :2], z[:, 2:4], z[:, 4:])
        a = ugv_acceleration(t, z[:, :2], z[:, 2:4], u, **plant)
        return np.concatenate([z[:, 2:4], a, law.adaptation(sg, z[:, 4:])], axis=1), u, sg

    steps = int(round(t_end / dt))
    times, states, signals, commands = [], [], [], []
    stopped = False
    with np.errstate(all="ignore"):
        for k in range(steps + 1):
            t = k * dt
            k1, u, sg = f(t, z)
            times.append(t), states.append(z), signals.append(sg), commands.append(u)
            gaps = np.linalg.norm(z[[0, 0, 1], :2] - z[[1, 2, 2], :2], axis=1)
            if not (np.all(np.isfinite(k1)) and gaps.min() > g.R_in):
                stopped = True
                break
            if k == steps:
                break
            k2 = f(t + dt / 2, z + dt / 2 * k1)[0]
            k3 = f(t + dt / 2, z + dt / 2 * k2)[0]
            k4 = f(t + dt, z + dt * k3)[0]
            z = z + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return np.array(times), np.array(states), signals, np.array(commands), stopped


def near_formation(problem, offsets=((0.3, -0.2), (-0.25, 0.3), (0.2, 0.25))):
    return np.array(problem.leader.position) + np.array(problem.ugv_offsets) + np.array(offsets)


@pytest.mark.parametrize("variant", ["proposed", "baseline"])
def test_closed_loop_sliding_dynamics(variant):
    """Exact plant, straight-line leader (ẍ_0 = 0): Θ = 0, so ṡ = −α2⌈s⌋^{p2} − β2⌈s⌋^{q2} − ς̂ s/‖s‖ − K1 cosh^{−2}(e2)⊙ϕ̂."""
    problem = LI2025_STRAIGHT_LINE
    adaptive = np.array([[0.3, 0.4, -0.6], [0.2, -0.5, 0.1], [0.5, 0.2, 0.3]])
    dt = 1e-3
    t, z, signals, _, stopped = closed_loop(problem, variant, 0.05, start=near_formation(problem), adaptive=adaptive,
                                            saturation=False, attack=False, disturbance=False, dt=dt)
    assert not stopped
    s = np.array([sg.s for sg in signals])
    assert np.linalg.norm(s, axis=-1).min() > 0.1                  # away from the kinks of ⌈s⌋^{q2} and s/‖s‖
    measured = (s[2:] - s[:-2]) / (2 * dt)
    G = problem.ugv
    mid = slice(1, -1)
    phi = z[mid, :, 5:] if variant == "proposed" else 0.0
    e2 = np.array([sg.e2 for sg in signals])[mid]
    unit = s[mid] / np.linalg.norm(s[mid], axis=-1, keepdims=True)
    sig = lambda a, p: np.sign(a) * np.abs(a) ** p  # noqa: E731
    designed = (-G.alpha2 * sig(s[mid], G.p2) - G.beta2 * sig(s[mid], G.q2) - z[mid, :, 4:5] * unit
                - G.K1 / np.cosh(e2) ** 2 * phi)
    np.testing.assert_allclose(measured, designed, atol=5e-4 * np.abs(designed).max())   # FD error ~ dt² s‴/6
    # the opposite sign of the ϕ̂ term would be visible: it changes ṡ by far more than the tolerance
    if variant == "proposed":
        assert np.abs(2 * G.K1 / np.cosh(e2) ** 2 * phi).max() > 100 * 5e-4 * np.abs(designed).max()


def test_exact_plant_under_attack_reduces_the_error_near_formation():
    """Without saturation the proposed law reduces the formation error under the attack and disturbances."""
    t, z, signals, u, stopped = closed_loop(LI2025_PROBLEM, "proposed", 2.0, start=near_formation(LI2025_PROBLEM),
                                            saturation=False)
    assert not stopped
    e1 = np.abs(np.array([sg.e1 for sg in signals])).max(axis=(1, 2))
    assert e1[-1] < 0.8 * e1[0]
    assert np.abs(z[-1, :, 5:]).max() > 0.5                        # ϕ̂ took over the attack's share


def test_baseline_near_formation_under_all_constraints_stays_bounded():
    """ς̂ alone keeps the error bounded under saturation, attack and disturbances (it does not settle it)."""
    t, z, signals, u, stopped = closed_loop(LI2025_PROBLEM, "baseline", 1.5, start=near_formation(LI2025_PROBLEM))
    assert not stopped
    e1 = np.abs(np.array([sg.e1 for sg in signals])).max(axis=(1, 2))
    assert e1.max() < 2 * e1[0]
    assert np.abs(u).max() < 5 * GAINS.saturation


def test_proposed_near_formation_under_all_constraints():
    t, z, signals, u, stopped = closed_loop(LI2025_PROBLEM, "proposed", 1.5, start=near_formation(LI2025_PROBLEM))
    e1 = np.abs(np.array([sg.e1 for sg in signals])).max(axis=(1, 2))
    assert not stopped and e1[-1] < e1[0]


@pytest.mark.parametrize("start", [LI2025_PROBLEM.ugv_positions, LI2025_TABLE1_ORDER.ugv_positions])
def test_table3_K2_as_g2_puts_the_manifold_out_of_reach(start):
    """|K1 tanh(e2)| < K1, so s = 0 needs |g_i⌈e1⌋^{μ1} + g2 h(e1)| < K1: not so with g2 = K2 = 6, so with our g2 = 1."""
    def position_part(g2: float) -> float:
        problem = LiProblem.from_dict({"ugv": {"g2": g2}, "initial": {"ugv_positions": [list(r) for r in start]}})
        _, sg = UgvLaw(problem).command(0.0, problem.ugv_positions, problem.ugv_velocities, np.zeros((3, 3)))
        return float(np.abs(sg.s - problem.ugv.K1 * np.tanh(sg.e2)).max())

    assert position_part(6.0) > GAINS.K1
    assert position_part(GAINS.g2) < GAINS.K1


@pytest.mark.slow
def test_closed_loop_from_the_default_start():
    """All constraints on: the proposed law reduces the error, no pair comes closer than R_in (6 s)."""
    t, z, signals, u, stopped = closed_loop(LI2025_PROBLEM, "proposed", 6.0, dt=2e-3)
    e1 = np.abs(np.array([sg.e1 for sg in signals])).max(axis=(1, 2))
    assert not stopped
    assert e1[-1] < 0.9 * e1[0]


# ------------------------------------------------------------------------------------------------ bad input
def test_bad_inputs_name_the_argument():
    x = np.zeros((3, 2))
    cases = [
        (lambda: repulsive_potential(np.zeros((3, 3)), R_IN, R_OUT, RHO), DimensionError, "positions"),
        (lambda: repulsive_potential(x, 6.0, 6.0, RHO), SpecError, "R_in"),
        (lambda: repulsive_potential(x, R_IN, R_OUT, 0.0), SpecError, "rho"),
        (lambda: repulsive_potential([[0, np.nan], [1, 1]], R_IN, R_OUT, RHO), SpecError, "positions"),
        (lambda: repulsive_potential_rate(x, np.zeros((2, 2)), R_IN, R_OUT, RHO), DimensionError, "velocities"),
        (lambda: manifold_gain(x, x, g0=-1.0, R_in=R_IN, R_out=R_OUT, rho=RHO), SpecError, "g0"),
        (lambda: h(0.5, 1.2, 2.0, 0.1), SpecError, "mu2"),
        (lambda: h(0.5, 0.5, 1.0, 0.1), SpecError, "r0"),
        (lambda: h_slope(0.5, 0.5, 2.0, 0.0), SpecError, "delta"),
        (lambda: formation_errors(x, x, [0, 0], [0, 0], np.zeros((2, 2)), np.zeros((3, 3)), np.ones(3)),
         DimensionError, "offsets"),
        (lambda: formation_errors(x, x, [0, 0, 0], [0, 0], x, np.zeros((3, 3)), np.ones(3)), DimensionError,
         "leader_position"),
        (lambda: formation_errors(x, x, [0, 0], [0, 0], x, np.zeros((2, 2)), np.ones(3)), DimensionError,
         "adjacency_ugv"),
        (lambda: formation_errors(x, x, [0, 0], [0, 0], x, -np.ones((3, 3)), np.ones(3)), SpecError, "adjacency_ugv"),
        (lambda: formation_errors(x, x, [0, 0], [0, 0], x, np.zeros((3, 3)), np.ones(2)), DimensionError,
         "pinning_ugv"),
        (lambda: sliding_manifold(x, np.zeros((3, 3)), np.ones(3), GAINS), DimensionError, "e2"),
        (lambda: sliding_manifold(x, x, np.ones(2), GAINS), DimensionError, "g"),
        (lambda: sliding_manifold(x, x, -np.ones(3), GAINS), SpecError, "g"),
        (lambda: sliding_manifold(x, x, np.ones(3), "gains"), SpecError, "gains"),
        (lambda: ugv_acceleration(0.0, x, x, np.zeros((2, 2)), saturation=5.0, attack_amplitude=0.5), DimensionError,
         "command"),
        (lambda: ugv_acceleration(0.0, x, x, x, saturation=0.0, attack_amplitude=0.5), SpecError, "bound"),
        (lambda: ugv_acceleration(0.0, x, x, x, saturation=5.0, attack_amplitude=-1.0), SpecError, "attack_amplitude"),
        (lambda: ugv_acceleration(0.0, x, x, x, saturation=5.0, attack_amplitude=0.5, attacked=[1, 0]),
         DimensionError, "attacked"),
        (lambda: ugv_acceleration(0.0, x, x, x, saturation=5.0, attack_amplitude=0.5, disturbance=[[None] * 2] * 3),
         SpecError, "disturbance"),
        (lambda: ugv_acceleration(math.nan, x, x, x, saturation=5.0, attack_amplitude=0.5), SpecError, "t"),
        (lambda: controller_rhs(x, x, x, np.ones(3), np.ones(2), np.ones(3), x, GAINS), DimensionError, "g_rate"),
        (lambda: controller_rhs(x, x, x, np.ones(3), np.ones(3), np.ones(2), x, GAINS), DimensionError, "varsigma"),
        (lambda: adaptive_rates(x, x, np.ones(3), np.zeros((3, 3)), GAINS), DimensionError, "phi"),
        (lambda: UgvLaw("problem"), SpecError, "problem"),
        (lambda: UgvLaw(LI2025_PROBLEM, variant="ref11"), SpecError, "variant"),
        (lambda: UgvLaw(LI2025_PROBLEM).command(0.0, np.zeros((4, 2)), x, np.zeros((3, 3))), DimensionError,
         "positions"),
        (lambda: UgvLaw(LI2025_PROBLEM).command(0.0, x, x, np.zeros((3, 2))), DimensionError, "adaptive"),
        (lambda: UgvLaw(LI2025_PROBLEM).adaptation("signals", np.zeros((3, 3))), SpecError, "signals"),
    ]
    for call, error, field in cases:
        with pytest.raises(error) as info:
            call()
        assert info.value.field == field, (field, info.value)
    assert isinstance(UgvLaw(LI2025_PROBLEM).command(0.0, x + [[0, 0], [5, 0], [0, 5]], x, np.zeros((3, 3)))[1],
                      UgvSignals)
    assert UgvGains().mu1 == GAINS.mu1
