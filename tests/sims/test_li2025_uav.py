"""Tests of sims.li2025_uav (li2025's estimator (14)–(16), (24)–(25) and UAV law (8), (26)–(34)).

Independent references: the errors (13) from the adjacency with Python loops; the scalar error
dynamics ``d|e|/dt = −C|e|^{1−1/m} − D|e|^{1+1/m}`` solved in closed form (with ``u = |e|^{1/m}``,
``u̇ = −(C + D u²)/m``, so ``|e|`` reaches ``ε`` at
``m/√(CD)·[atan(√(D/C)|e_0|^{1/m}) − atan(√(D/C) ε^{1/m})]``); exact unicycle trajectories
(``LeaderMotion.state``) as references; the error dynamics (30)–(32) and ``V̇2`` (54) checked by
central differences along RK4 runs.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from sims import li2025_uav as uav
from stability.errors import DimensionError, SpecError
from stability.li2025_problem import LI2025_PROBLEM, LeaderMotion, UavGains

PROBLEM = LI2025_PROBLEM
GAINS = PROBLEM.uav
C, D, M = np.array(GAINS.C), np.array(GAINS.D), GAINS.m
A, B = np.array(PROBLEM.adjacency), np.array(PROBLEM.pinning)
N = B.size


def rk4(f, t, x, dt):
    k1 = f(t, x)
    k2 = f(t + dt / 2, x + dt / 2 * k1)
    k3 = f(t + dt / 2, x + dt / 2 * k2)
    k4 = f(t + dt, x + dt * k3)
    return x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)


def scalar_sig(x, p):
    return 0.0 if x == 0.0 else math.copysign(abs(x) ** p, x)


# --- the estimator ------------------------------------------------------------------------------------------

def test_estimator_errors_and_implicit_solve_by_loops():
    rng = np.random.default_rng(7)
    est = uav.Estimator.from_problem(PROBLEM)
    x_hat, x0, x0_rate = rng.normal(scale=3.0, size=(N, 3)), rng.normal(size=3), rng.normal(size=3)
    rate, e = est.rate(x_hat, x0, x0_rate)
    assert rate.shape == e.shape == (N, 3)
    for i in range(N):
        for k in range(3):
            # (13), from the adjacency rather than H.
            expected_e = sum(A[i, j] * (x_hat[i, k] - x_hat[j, k]) for j in range(N)) \
                + B[i] * (x_hat[i, k] - x0[k])
            assert e[i, k] == pytest.approx(expected_e, abs=1e-12)
            # (14)–(16) solved for x̂̇: (d_i + b_i) x̂̇_i − Σ a_ij x̂̇_j − b_i ẋ_0 = −C sig^{1−1/m} − D sig^{1+1/m}.
            residual = (A[i].sum() + B[i]) * rate[i, k] - sum(A[i, j] * rate[j, k] for j in range(N)) \
                - B[i] * x0_rate[k]
            drive = -C[k] * scalar_sig(e[i, k], 1 - 1 / M) - D[k] * scalar_sig(e[i, k], 1 + 1 / M)
            assert residual == pytest.approx(drive, abs=1e-10)
    # The free function is the same computation, and a batch axis gives the per-sample results.
    free = uav.estimator_rate(PROBLEM.H, B, x_hat, x0, x0_rate, C=C, D=D, m=M)
    np.testing.assert_allclose(free[0], rate, atol=1e-14)
    batch = rng.normal(size=(4, N, 3))
    leaders = rng.normal(size=(4, 3))
    rates, errors = est.rate(batch, leaders, x0_rate)
    assert rates.shape == errors.shape == (4, N, 3)
    for s in range(4):
        np.testing.assert_allclose(rates[s], est.rate(batch[s], leaders[s], x0_rate)[0], atol=1e-12)


def test_estimator_one_coordinate_and_m_one_at_the_fixed_point():
    est = uav.Estimator(PROBLEM.H, B, C=2.0, D=1.0, m=1.0)  # m = 1: sig^0 = sign, which must be 0 at e = 0
    rate, e = est.rate(np.full((N, 1), 4.0), [4.0], [0.7])
    assert np.all(e == 0.0)
    np.testing.assert_allclose(rate, 0.7, atol=1e-13)  # on the fixed point every follower moves with the leader
    (bound,) = est.settling_times()
    assert bound.bound == pytest.approx(math.pi / (2 * math.sqrt(2.0)))


def test_settling_times_are_pi_m_over_2_sqrt_cd():
    bounds = [r.bound for r in uav.Estimator.from_problem(PROBLEM).settling_times()]
    np.testing.assert_allclose(bounds, math.pi * M / (2 * np.sqrt(C * D)), rtol=1e-12)


def test_closed_loop_estimator_settles_before_the_bound():
    est = uav.Estimator.from_problem(PROBLEM)
    leader = PROBLEM.leader
    bounds = np.array([r.bound for r in est.settling_times()])
    rng = np.random.default_rng(3)
    x_hat = rng.uniform(-10.0, 10.0, size=(N, 3))
    dt, steps = 1e-3, int(round((bounds.max() + 0.5) / 1e-3))

    def f(t, x):
        s = leader.state(t)
        return est.rate(x, s[:3], s[3:6])[0]

    t_grid = dt * np.arange(steps + 1)
    errors = np.empty((steps + 1, N, 3))
    for n in range(steps + 1):
        errors[n] = est.errors(x_hat, leader.state(t_grid[n])[:3])
        if n < steps:
            x_hat = rk4(f, t_grid[n], x_hat, dt)
    eps = 1e-3
    for k in range(3):
        after = t_grid >= bounds[k]
        assert np.abs(errors[after, :, k]).max() <= eps, f"coordinate {k}"
        # Each error follows the scalar closed form: it reaches ε when predicted (to a few steps).
        ratio = math.sqrt(D[k] / C[k])
        for i in range(N):
            e0 = abs(errors[0, i, k])
            predicted = M / math.sqrt(C[k] * D[k]) * (math.atan(ratio * e0 ** (1 / M))
                                                      - math.atan(ratio * eps ** (1 / M)))
            reached = t_grid[np.argmax(np.abs(errors[:, i, k]) <= eps)]
            assert reached == pytest.approx(predicted, abs=3 * dt)
            assert reached < bounds[k]
    # H is nonsingular, so e = 0 forces x̂ = x_0: every follower holds the leader's (x, y, θ).
    np.testing.assert_allclose(x_hat, np.tile(leader.state(t_grid[-1])[:3], (N, 1)), atol=1e-4)


# --- derived leader (24)–(25) -------------------------------------------------------------------------------

def test_derived_leader_recovers_speed_and_turn_rate():
    leader = LeaderMotion(position=(1.0, -2.0), heading=0.4, speed=0.5, turn_rate=0.02)
    s = leader.state(np.linspace(0.0, 400.0, 97))  # θ sweeps past 2π: every sign of cos θ
    estimates, rates = s[:3].T[:, None, :], s[3:6].T[:, None, :]  # (times, 1 follower, 3)
    v_hat, w_hat = uav.derived_leader(rates, estimates)
    assert v_hat.shape == w_hat.shape == (97, 1)
    np.testing.assert_allclose(v_hat, 0.5, rtol=1e-12)
    np.testing.assert_allclose(w_hat, 0.02, rtol=1e-12)
    # A leader moving backwards has v̂ < 0; sgn(0) = +1 keeps a vertical heading's speed.
    v_back, _ = uav.derived_leader([[-0.3, -0.4, 0.0]], [[0.0, 0.0, 0.0]])
    v_vertical, _ = uav.derived_leader([[0.0, 0.6, 0.0], [0.0, 0.6, 0.0]], [[0.0, 0.0, 0.0], [0.0, 0.0, math.pi / 2]])
    assert v_back.tolist() == [-0.5] and v_vertical.tolist() == [0.6, 0.6]


# --- the UAV: kinematics (8), errors (26)–(32), law (33)–(34), V2 (54) --------------------------------------

def test_uav_kinematics_by_hand():
    p_dot, theta_dot = uav.uav_kinematics(np.zeros((2, 3)), [0.3, -2.0], [1.5, 2.0], [0.1, -0.2], [0.2, 0.0])
    for i, (th, v, phi) in enumerate(((0.3, 1.5, 0.2), (-2.0, 2.0, 0.0))):
        expected = [v * math.cos(th) * math.cos(phi), v * math.sin(th) * math.cos(phi), v * math.sin(phi)]
        np.testing.assert_allclose(p_dot[i], expected, atol=1e-15)
    assert theta_dot.tolist() == [0.1, -0.2]
    assert uav.uav_kinematics(np.zeros((5, 6, 3)), 0.0, 1.0, 0.0, 0.1)[0].shape == (5, 6, 3)


def test_local_errors_by_hand_and_wrapping():
    p, th, ref, sigma = np.array([3.0, -1.0]), 0.7, np.array([0.5, 0.5, 0.2]), np.array([1.0, -2.0, 0.1])
    zx, zy = p[0] - ref[0] - sigma[0], p[1] - ref[1] - sigma[1]
    expected = [math.cos(th) * zx + math.sin(th) * zy, -math.sin(th) * zx + math.cos(th) * zy, th - 0.2 - 0.1]
    np.testing.assert_allclose(uav.local_errors([p], [th], [ref], [sigma])[0], expected, atol=1e-15)
    headings = np.array([1.5 * math.pi, math.pi, -math.pi, 7.0])
    wrapped = uav.local_errors(np.zeros((4, 2)), headings, np.zeros((4, 3)), np.zeros(3))[:, 2]
    np.testing.assert_allclose(wrapped, [-0.5 * math.pi, math.pi, math.pi, 7.0 - 2 * math.pi], atol=1e-12)


def test_error_dynamics_30_to_32_by_finite_differences():
    # Three UAVs flown open loop (time-varying v, w) by RK4 through (8) with φ = 0; the reference is
    # an exact unicycle (v̂, ŵ constant); σθ = 0, σx, σy arbitrary.
    ref = LeaderMotion(position=(1.0, -2.0), heading=0.3, speed=0.8, turn_rate=0.15)
    v_hat, w_hat = ref.speed, ref.turn_rate
    offsets = np.array([[1.0, 2.0, 0.0], [-3.0, 0.5, 0.0], [0.0, 0.0, 0.0]])
    phase = np.array([0.0, 1.0, 2.0])
    speed = lambda t: 1.0 + 0.3 * np.sin(t + phase)  # noqa: E731
    turn = lambda t: 0.4 * np.cos(0.7 * t + phase)  # noqa: E731

    def f(t, x):
        p_dot, th_dot = uav.uav_kinematics(x[:, :3], x[:, 3], speed(t), turn(t), 0.0)
        return np.concatenate([p_dot, th_dot[:, None]], axis=1)

    dt, steps = 1e-3, 4000
    x = np.array([[0.0, 0.0, 5.0, 0.5], [4.0, -1.0, 5.0, -0.5], [-2.0, 3.0, 5.0, 1.0]])
    t = dt * np.arange(steps + 1)
    errors = np.empty((steps + 1, 3, 3))
    for n in range(steps + 1):
        s = ref.state(t[n])
        errors[n] = uav.local_errors(x[:, :2], x[:, 3], s[:3], offsets)
        if n < steps:
            x = rk4(f, t[n], x, dt)
    errors[..., 2] = np.unwrap(errors[..., 2], axis=0)
    fd = (errors[2:] - errors[:-2]) / (2 * dt)
    e, tm = errors[1:-1], t[1:-1, None]
    v, w = speed(tm), turn(tm)
    xe, ye, te = e[..., 0], e[..., 1], e[..., 2]
    np.testing.assert_allclose(fd[..., 0], w * ye + v - v_hat * np.cos(te), atol=1e-5)
    np.testing.assert_allclose(fd[..., 1], -w * xe + v_hat * np.sin(te), atol=1e-5)
    np.testing.assert_allclose(fd[..., 2], w - w_hat, atol=1e-5)


def test_formation_law_by_hand():
    g = UavGains()
    xe, ye, te, vh, wh = 0.4, -1.3, 0.9, 0.5, 0.02
    v, w = uav.formation_law([[xe, ye, te]], vh, wh, mu1=g.mu1, mu2=g.mu2, mu3=g.mu3, mu4=g.mu4)
    assert v[0] == pytest.approx(vh * math.cos(te) - g.mu1 * math.tanh(xe))
    expected_w = wh - g.mu2 * ye * vh * (math.sin(te) / te) / (1 + xe ** 2 + ye ** 2) \
        - g.mu3 * abs(te) ** g.mu4 * math.copysign(1, te)
    assert w[0] == pytest.approx(expected_w)
    _, w0 = uav.formation_law([[xe, ye, 0.0]], vh, wh, mu1=1.0, mu2=1.0, mu3=1.0, mu4=0.5)
    assert w0[0] == pytest.approx(wh - ye * vh / (1 + xe ** 2 + ye ** 2))  # sin θ_e/θ_e = 1 at 0


@pytest.mark.slow
def test_v2_decreases_along_the_closed_loop_as_54_says():
    g = UavGains()
    ref = PROBLEM.leader
    sigma = np.array([[4.0, 0.0, 0.0]])

    def errors_at(t, x):
        s = ref.state(t)
        return uav.local_errors(x[:, :2], x[:, 3], s[:3], sigma)

    def f(t, x):
        v, w = uav.formation_law(errors_at(t, x), ref.speed, ref.turn_rate, mu1=g.mu1, mu2=g.mu2, mu3=g.mu3,
                                 mu4=g.mu4)
        p_dot, th_dot = uav.uav_kinematics(x[:, :3], x[:, 3], v, w, 0.0)
        return np.concatenate([p_dot, th_dot[:, None]], axis=1)

    # Three UAVs (one run, vectorised): a large heading error, a negative one, a nearly aligned one.
    dt, steps = 1e-3, 3000
    x = np.array([[-3.0, 9.0, 2.0, 2.5], [9.0, 2.0, 0.0, -1.0], [5.0, 5.5, 0.0, 0.05]])
    sigma = np.tile(sigma, (3, 1))
    t = dt * np.arange(steps + 1)
    errors = np.empty((steps + 1, 3, 3))
    for n in range(steps + 1):
        errors[n] = errors_at(t[n], x)
        if n < steps:
            x = rk4(f, t[n], x, dt)
    v2 = uav.lyapunov_v2(errors, g.mu2)
    assert np.all(np.diff(v2, axis=0) <= 1e-12)
    assert np.all(v2[-1] < 0.5 * v2[0])
    xe, ye, te = np.moveaxis(errors[1:-1], -1, 0)
    predicted = -g.mu1 * g.mu2 * xe * np.tanh(xe) / (1 + xe ** 2 + ye ** 2) - g.mu3 * np.abs(te) ** (g.mu4 + 1)
    np.testing.assert_allclose((v2[2:] - v2[:-2]) / (2 * dt), predicted, atol=1e-4, rtol=1e-3)


def _cross_track_run(mu4, y0, t_end, dt=0.01):
    """The closed error dynamics (30)–(32) under (33)–(34), straight reference (ŵ = 0), from (0, y0, 0)."""
    g = UavGains()

    def f(t, e):
        v, w = uav.formation_law(e[None], 0.5, 0.0, mu1=g.mu1, mu2=g.mu2, mu3=g.mu3, mu4=mu4)
        xe, ye, te = e
        return np.array([w[0] * ye + v[0] - 0.5 * math.cos(te), -w[0] * xe + 0.5 * math.sin(te), w[0]])

    e, out = np.array([0.0, y0, 0.0]), {}
    for n in range(int(round(t_end / dt))):
        e = rk4(f, n * dt, e, dt)
        out[round((n + 1) * dt, 6)] = e.copy()
    return out


@pytest.mark.slow
def test_cross_track_error_follows_the_heading_balance_model():
    # docs/reconstruction/li2025.md, finding 3: once x_e ≈ 0 and θ̇_e ≈ 0 the heading sits at
    # θ_e* = (μ2 v̂|y_e|/(μ3(1 + y_e²)))^{1/μ4} and ẏ_e = −v̂ sin θ_e*. The reference is that 1-D model
    # integrated on its own; at μ4 = 1 it must track the full 3-state error dynamics.
    g = UavGains()

    def reduced(t, y):
        balance = (g.mu2 * 0.5 * abs(y[0]) / (g.mu3 * (1 + y[0] ** 2)))
        return np.array([-0.5 * math.sin(balance) * math.copysign(1.0, y[0])])

    full = _cross_track_run(1.0, 1.0, 100.0)
    y = np.array([1.0])
    for n in range(10000):
        y = rk4(reduced, n * 0.01, y, 0.01)
        if (n + 1) % 2000 == 0:
            assert full[round((n + 1) * 0.01, 6)][1] == pytest.approx(y[0], rel=0.04)
    assert 0.04 < full[100.0][1] < 0.08  # exponential: about e^{-0.033 t}, not finite-time


def test_mu4_above_one_removes_a_cross_track_error_that_mu4_one_keeps():
    # The finding that sets our μ4 = 2: from a pure 5 m cross-track error, Table 2's μ1–μ3 with μ4 = 1
    # leave 4.3 m after 100 s; with μ4 = 2 the error is below 0.1 m by then.
    slow, fast = _cross_track_run(1.0, 5.0, 100.0, dt=0.02), _cross_track_run(2.0, 5.0, 100.0, dt=0.02)
    assert slow[100.0][1] > 4.0
    assert abs(fast[100.0][1]) < 0.1 and abs(fast[100.0][0]) < 1e-3 and abs(fast[100.0][2]) < 0.1


def test_pitch_profile_and_lyapunov_v2_values():
    np.testing.assert_allclose(uav.pitch_profile([0.0, 10.0, 1e3], 0.3, 10.0), [0.3, 0.3 / math.e, 0.0], atol=1e-15)
    assert uav.lyapunov_v2(np.zeros((2, 6, 3)), 0.2).shape == (2, 6)


# --- shapes and bad inputs ----------------------------------------------------------------------------------

@pytest.mark.parametrize("kwargs, error, name", [
    (dict(H=np.ones((9, 8))), DimensionError, "H"),
    (dict(H=PROBLEM.H + np.triu(np.full((9, 9), 0.1), 1)), SpecError, "H"),
    (dict(H=PROBLEM.H - np.diag(B), pinning=np.zeros(9)), SpecError, "H"),  # L alone: singular
    (dict(pinning=B[:8]), DimensionError, "pinning"),
    (dict(pinning=B * 2), SpecError, "pinning"),
    (dict(C=(3.0, -2.0, 2.2)), SpecError, "C"),
    (dict(D=(0.5, 0.5)), DimensionError, "D"),
    (dict(m=0.5), SpecError, "m"),
    (dict(H=np.full((9, 9), math.nan)), SpecError, "H"),
])
def test_estimator_rejects_bad_setups(kwargs, error, name):
    args = dict(H=PROBLEM.H, pinning=B, C=C, D=D, m=M) | kwargs
    with pytest.raises(error, match=f"^{name}:"):
        uav.Estimator(**args)


def test_bad_inputs_name_the_argument():
    est = uav.Estimator.from_problem(PROBLEM)
    x = np.zeros((N, 3))
    cases = [
        (lambda: est.rate(np.zeros((8, 3)), np.zeros(3), np.zeros(3)), DimensionError, "estimates"),
        (lambda: est.rate(x, np.zeros(2), np.zeros(3)), DimensionError, "leader_value"),
        (lambda: est.rate(x, np.zeros(3), np.zeros((2, 3)) + [[math.inf, 0, 0]]), SpecError, "leader_rate"),
        (lambda: est.rate(np.zeros((2, N, 3)), np.zeros((3, 3)), np.zeros(3)), DimensionError, "leader_value"),
        (lambda: uav.derived_leader(np.zeros((6, 2)), np.zeros((6, 3))), DimensionError, "estimate_rates"),
        (lambda: uav.uav_kinematics(np.zeros((6, 2)), 0.0, 1.0, 0.0, 0.0), DimensionError, "positions"),
        (lambda: uav.uav_kinematics(np.zeros((6, 3)), np.zeros(4), 1.0, 0.0, 0.0), DimensionError, "headings"),
        (lambda: uav.uav_kinematics(np.zeros((6, 3)), 0.0, np.zeros((2, 6)), 0.0, 0.0), DimensionError, "positions"),
        (lambda: uav.local_errors(np.zeros((6, 3)), np.zeros(6), x[:6], x[:6]), DimensionError, "positions_xy"),
        (lambda: uav.local_errors(np.zeros((6, 2)), np.zeros(5), x[:6], x[:6]), DimensionError, "headings"),
        (lambda: uav.local_errors(np.zeros((6, 2)), np.zeros(6), x[:6], np.zeros((6, 2))), DimensionError, "offsets"),
        (lambda: uav.local_errors(np.zeros((6, 2)), ["a"] * 6, x[:6], x[:6]), SpecError, "headings"),
        (lambda: uav.formation_law(x, 0.5, 0.0, mu1=1.0, mu2=1.0, mu3=1.0, mu4=0.0), SpecError, "mu4"),
        (lambda: uav.formation_law(x, np.zeros(4), 0.0, mu1=1.0, mu2=1.0, mu3=1.0, mu4=0.5), DimensionError, "v_hat"),
        (lambda: uav.lyapunov_v2(x, -0.2), SpecError, "mu2"),
        (lambda: uav.pitch_profile(0.0, 0.3, 0.0), SpecError, "time_constant"),
        (lambda: uav.pitch_profile(0.0, 2.0, 20.0), SpecError, "amplitude"),
    ]
    for call, error, name in cases:
        with pytest.raises(error, match=f"^{name}:"):
            call()


def test_shapes_with_a_batch_axis():
    rng = np.random.default_rng(0)
    pos, th, est, sig = rng.normal(size=(2, 6, 2)), rng.normal(size=(2, 6)), rng.normal(size=(2, 6, 3)), \
        rng.normal(size=(6, 3))
    err = uav.local_errors(pos, th, est, sig)
    assert err.shape == (2, 6, 3)
    np.testing.assert_allclose(err[1], uav.local_errors(pos[1], th[1], est[1], sig))
    v, w = uav.formation_law(err, rng.normal(size=(2, 6)), 0.02, mu1=18.0, mu2=0.2, mu3=1.5, mu4=0.5)
    assert v.shape == w.shape == (2, 6)
