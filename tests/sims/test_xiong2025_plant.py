"""Tests of sims.xiong2025_plant (the arm of xiong2025 §4, our leader law, the scenarios).

Independent references: the equations written out per follower with Python loops, the
characteristic polynomial of the arm's linearisation by hand, the leader's error dynamics
``(s + p)³e = 0`` checked by differentiating along the flow numerically, the filtered step in
closed form.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from sims import xiong2025_plant as plant
from sims.engine import SimulationOptions, simulate
from stability.errors import DimensionError, SpecError

ARM = plant.ArmParameters()
SCALES = np.array(plant.FOLLOWER_SCALES)


# --- parameters and nominal functions ------------------------------------------------------------

def test_arm_parameters_default_and_validation():
    assert dataclasses.astuple(ARM) == (10.0, 1.0, 1.0, 0.05, 0.5, 10.0)  # N, B, D, M, H, Km
    assert plant.ArmParameters(B=0, N=0, H=0, Km=0).B == 0.0  # a frictionless, weightless arm is allowed
    for name, bad in (("D", 0.0), ("M", -1.0), ("N", -0.1), ("Km", math.nan), ("H", True), ("B", "1")):
        with pytest.raises(SpecError, match=f"^{name}:"):
            plant.ArmParameters(**{name: bad})


def test_nominal_functions_by_hand():
    x = np.array([0.3, -1.2, 2.5])
    n, b, d, m, h, km = 10.0, 1.0, 1.0, 0.05, 0.5, 10.0
    assert float(plant.f(1, x, ARM)) == 0.0
    assert float(plant.f(2, x, ARM)) == pytest.approx(-(n / d) * math.sin(0.3) - (b / d) * (-1.2))
    assert float(plant.f(3, x, ARM, 0.4)) == pytest.approx(0.4 * (-(km / m) * (-1.2) - (h / m) * 2.5))
    assert float(plant.f(2, x[:2], ARM)) == float(plant.f(2, x, ARM))  # x̄_2 suffices
    assert plant.input_gains(ARM).tolist() == [1.0, 1.0 / d, 1.0 / m]
    assert plant.drift(np.tile(x, (5, 1)), ARM, SCALES).shape == (5, 3)
    with pytest.raises(SpecError, match="^j:"):
        plant.f(4, x, ARM)
    with pytest.raises(SpecError, match="^j:"):
        plant.g(0, ARM)
    with pytest.raises(DimensionError, match="^xbar:"):
        plant.f(3, x[:2], ARM)


def test_follower_rhs_agent_by_agent():
    rng = np.random.default_rng(2)
    x, u, d = rng.normal(size=(5, 3)), rng.normal(size=5), rng.normal(size=(5, 3))
    got = plant.follower_rhs(x, u, d, SCALES, ARM)
    for i in range(5):
        x1, x2, x3 = x[i]
        s = SCALES[i]
        expected = [x2 + d[i, 0],
                    s * (-(ARM.N / ARM.D) * math.sin(x1) - (ARM.B / ARM.D) * x2) + x3 / ARM.D + d[i, 1],
                    s * (-(ARM.Km / ARM.M) * x2 - (ARM.H / ARM.M) * x3) + u[i] / ARM.M + d[i, 2]]
        np.testing.assert_allclose(got[i], expected, rtol=1e-13)
    np.testing.assert_allclose(plant.follower_model(x, u, SCALES, ARM), got - d, rtol=1e-13)
    # The leader is a follower with s = 1 and no disturbance.
    np.testing.assert_allclose(plant.leader_rhs(x[0], u[0], ARM),
                               plant.follower_rhs(x[:1], u[:1], np.zeros((1, 3)), [1.0], ARM)[0], rtol=1e-14)


def test_shapes_are_checked_with_the_field_named():
    with pytest.raises(DimensionError, match=r"^u: expected shape \(5,\)"):
        plant.follower_rhs(np.zeros((5, 3)), np.zeros(4), np.zeros((5, 3)), SCALES, ARM)
    with pytest.raises(DimensionError, match="^d:"):
        plant.follower_rhs(np.zeros((5, 3)), np.zeros(5), np.zeros((5, 2)), SCALES, ARM)
    with pytest.raises(DimensionError, match="^s:"):
        plant.follower_model(np.zeros((5, 3)), np.zeros(5), SCALES[:3], ARM)
    with pytest.raises(DimensionError, match="^x:"):
        plant.follower_model(np.zeros((5, 3, 1)), np.zeros(5), SCALES, ARM)
    with pytest.raises(DimensionError, match="^x0:"):
        plant.leader_rhs(np.zeros(2), 0.0, ARM)
    with pytest.raises(DimensionError, match="^reference:"):
        plant.leader_input(np.zeros(3), np.zeros(3), ARM)
    with pytest.raises(SpecError, match="^pole:"):
        plant.leader_input(np.zeros(3), np.zeros(4), ARM, pole=0.0)
    with pytest.raises(SpecError, match="^reference_bounds:"):
        plant.leader_input_bound([1.0, -1.0, 0.0, 0.0], ARM)


def test_open_loop_arm_hangs_stably():
    # Jacobian at the origin by central differences; by hand the characteristic polynomial is
    # s³ + (B/D + H/M)s² + (BH/(DM) + N/D + Km/(DM))s + NH/(DM).
    jac = np.zeros((3, 3))
    for k in range(3):
        step = np.zeros(3)
        step[k] = 1e-6
        jac[:, k] = (plant.leader_rhs(step, 0.0, ARM) - plant.leader_rhs(-step, 0.0, ARM)) / 2e-6
    np.testing.assert_allclose(np.poly(jac), [1.0, 11.0, 220.0, 100.0], rtol=1e-6)
    poles = np.linalg.eigvals(jac)
    assert np.all(poles.real < 0) and min(abs(poles.real)) == pytest.approx(0.4649, abs=1e-4)


# --- the leader law --------------------------------------------------------------------------------

def test_leader_law_gives_the_cubic_error_dynamics():
    # Along the flow, z = (y, ẏ, ÿ) with z_3 = f_2 + x_3/D; ż_3 by a central difference along ẋ.
    rng = np.random.default_rng(4)
    p = plant.LEADER_POLE
    for _ in range(5):
        x, r = rng.normal(size=3), rng.normal(size=4)
        u0 = float(plant.leader_input(x, r, ARM))
        xdot = plant.leader_rhs(x, u0, ARM)
        z3 = lambda y: float(plant.f(2, y, ARM)) + y[2] / ARM.D  # noqa: E731
        z = [x[0], x[1], z3(x)]
        z3dot = (z3(x + 1e-6 * xdot) - z3(x - 1e-6 * xdot)) / 2e-6
        assert xdot[0] == pytest.approx(z[1]) and xdot[1] == pytest.approx(z[2])
        residual = (z3dot - r[3]) + 3 * p * (z[2] - r[2]) + 3 * p**2 * (z[1] - r[1]) + p**3 * (z[0] - r[0])
        assert residual == pytest.approx(0.0, abs=1e-6 * (1 + abs(z3dot)))
    # Vectorised over leading axes.
    assert plant.leader_input(np.zeros((2, 3)), np.zeros((2, 4)), ARM).shape == (2,)


def test_leader_tracks_scenario_1_within_the_input_bound():
    def rhs(t, x, lookup):
        return plant.leader_rhs(x, plant.leader_input(x, plant.sine_reference(t), ARM), ARM)

    tr = simulate(rhs, np.zeros(3), options=SimulationOptions(dt=1e-3, t_end=6.0, record_every=5))
    reference = plant.sine_reference(tr.t)
    error = np.abs(tr.x[:, 0] - reference[:, 0])
    assert error[tr.t > 3.0].max() < 1e-4  # measured 7.8e-7 at 4 s (p = 5)
    u0 = plant.leader_input(tr.x, reference, ARM)
    bound = plant.leader_input_bound([2 * 2.25**k for k in range(4)], ARM)
    assert np.abs(u0).max() <= bound and np.abs(u0).max() == pytest.approx(48.5, abs=0.5)
    assert np.abs(u0[tr.t < 1.0]).max() < np.abs(u0[tr.t > 3.0]).max()  # no start-up peak above the steady one


def test_leader_follows_the_filtered_step_of_scenario_2():
    def rhs(t, y, lookup):
        x, r = y[:3], y[3]
        u0 = plant.leader_input(x, plant.filtered_reference(r, t), ARM)
        return np.concatenate([plant.leader_rhs(x, u0, ARM), [plant.command_filter_rhs(r, t)]])

    tr = simulate(rhs, np.zeros(4), options=SimulationOptions(dt=1e-3, t_end=7.0, record_every=10))
    assert np.abs(tr.x[tr.t <= 3.5]).max() < 1e-12  # nothing moves before the step
    final = tr.x[-1]
    np.testing.assert_allclose(final, [1.3, 0.0, ARM.N * math.sin(1.3), 1.3], atol=1e-4)  # holding current N sin 1.3
    u0 = float(plant.leader_input(final[:3], plant.filtered_reference(final[3], 7.0), ARM))
    assert u0 == pytest.approx(ARM.H * ARM.N * math.sin(1.3), abs=1e-3)


# --- scenarios -----------------------------------------------------------------------------------

def test_filtered_reference_is_the_closed_form_of_the_filtered_step():
    t = 3.7
    r = 1.3 * (1 - math.exp(-(t - 3.5) / 0.1))
    expected = [r, 13.0 * math.exp(-2.0), -130.0 * math.exp(-2.0), 1300.0 * math.exp(-2.0)]
    np.testing.assert_allclose(plant.filtered_reference(r, t), expected, rtol=1e-12)
    assert plant.step_command(3.5) == 0.0 and plant.step_command(3.5 + 1e-12) == 1.3
    assert plant.sine_reference([0.0, 1.0]).shape == (2, 4)
    h = 1e-6  # derivatives of the sine by central differences
    rows = plant.sine_reference(np.array([0.7 - h, 0.7 + h]))
    np.testing.assert_allclose((rows[1, :3] - rows[0, :3]) / (2 * h), plant.sine_reference(0.7)[1:], rtol=1e-6)


def test_disturbance_graph_and_scales():
    np.testing.assert_allclose(plant.disturbance(0.25), np.tile([10.0, 2.0, 1.0], (5, 1)) * math.sin(math.pi / 4))
    assert SCALES.tolist() == [0.1, 0.2, 0.3, 0.4, 0.5]
    adjacency, pinning = plant.graph()
    laplacian = np.diag(adjacency.sum(axis=1)) - adjacency
    np.testing.assert_array_equal(laplacian, np.array(plant.LAPLACIAN))
    assert np.array_equal(adjacency, adjacency.T) and pinning.tolist() == [1.0, 0.0, 0.0, 0.0, 0.0]
    assert np.linalg.eigvalsh(laplacian + np.diag(pinning))[0] == pytest.approx(0.1338, abs=5e-5)


@pytest.mark.parametrize("case, scale", [("a", 1.0), ("b", 10.0)])
def test_initial_conditions_both_readings(case, scale):
    ic = plant.initial_conditions(case)
    assert ic.x0.tolist() == [0.0] * 3 and ic.x.shape == ic.xhat.shape == (5, 3)
    assert ic.x[:, 0].tolist() == [-3 * scale, -2 * scale, 0.0, 2 * scale, 3 * scale]
    assert ic.xhat[:, 0].tolist() == [-2 * scale, -scale, 0.0, scale, 2 * scale]
    assert not ic.x[:, 1:].any() and not ic.xhat[:, 1:].any() and not ic.x.flags.writeable
    printed = plant.initial_conditions(case, signs="as_printed")
    assert printed.x[:, 0].tolist() == [3 * scale, 2 * scale, 0.0, 2 * scale, 3 * scale]
    with pytest.raises(SpecError, match="^case:"):
        plant.initial_conditions("c")
    with pytest.raises(SpecError, match="^signs:"):
        plant.initial_conditions(case, signs="negative")


@pytest.mark.parametrize("scenario", [1, 2])
def test_leader_bounds_cover_the_simulated_leader_and_the_gradients(scenario):
    from sims.xiong2025_loop import ConsensusSetting, simulate_observer

    bounds = plant.leader_bounds(ARM, scenario)
    run = simulate_observer(ConsensusSetting(scenario=scenario), dt=1e-3, t_end=8.0)
    # the simulated leader, start-up transient included, stays inside the on-reference bounds of x_03
    # and u_0; its speed overshoots ρ_1 = 4.5 by 7e-4 rad/s in scenario 1 (the transient is not
    # covered, an assumption of the certificate) — harmless, because ∇g_0k = 0 makes max|x_0,k+1|
    # enter no condition of Theorem 1
    assert np.abs(run.x0[:, 1]).max() <= bounds.next_state_bound[0] * (1 + 2e-4)
    assert bounds.g_lipschitz == (0.0, 0.0)
    assert np.abs(run.x0[:, 2]).max() <= bounds.next_state_bound[1]
    assert np.abs(run.u0).max() <= bounds.u0_bound
    # gradients by finite differences at random states: never above the stated Lipschitz bounds
    rng = np.random.default_rng(scenario)
    x = rng.uniform(-10, 10, (2000, 3))
    h = 1e-6
    for j, bound in zip((2, 3), bounds.f_lipschitz[1:]):
        grad = np.stack([(plant.f(j, x + h * np.eye(3)[k], ARM) - plant.f(j, x - h * np.eye(3)[k], ARM)) / (2 * h)
                         for k in range(3)], axis=-1)
        assert np.linalg.norm(grad, axis=-1).max() <= bound * (1 + 1e-6)
