"""xiong2025 closed loop (sims.xiong2025_loop): the cascade against a monolithic integration, the
row-wise compensations, the DFTO with the paper's and with Theorem 1's gains, bad input."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sims import xiong2025_plant as plant
from sims.engine import SimulationOptions, simulate
from sims.xiong2025_controller import ASDE, NBCDC, Compensation, _compensate, control, initial_filter_state
from sims.xiong2025_loop import (COMPENSATIONS, ConsensusSetting, simulate_consensus,
                                 simulate_followers, simulate_observer)
from sims.xiong2025_observers import DFTO, FTDO, ftdo_initial
from stability.errors import DimensionError, SpecError
from stability.xiong2025_conditions import theorem1_observer_gains
from stability.xiong2025_example import XIONG2025_NETWORK, xiong2025_parameters


def designed_setting(scenario=1, initial="a"):
    params = theorem1_observer_gains(XIONG2025_NETWORK, xiong2025_parameters(scenario),
                                     leader=plant.leader_bounds(plant.ArmParameters(), scenario))
    return ConsensusSetting(params=params, scenario=scenario, initial=initial)


def monolithic(setting, compensation, *, dt, t_end):
    """The whole loop as one state vector, one controller, assembled independently of the module."""
    arm, p = setting.arm, setting.params
    observer = DFTO(setting.adjacency, setting.pinning, setting.dfto_gains)
    ftdo = FTDO(p.k, p.rho, p.varrho)
    f0, g0 = plant.leader_functions(arm)
    scales = np.array(setting.scales)
    g = np.tile(plant.input_gains(arm), (5, 1))
    gains = setting.controller_gains
    x0, x, xhat = setting.initial_state()
    z = ftdo_initial(x, p.l)
    xc = initial_filter_state(x, xhat[:, 0], xhat[:, 1], z[..., 1], plant.drift(x, arm, scales), g, gains,
                              compensation)

    def rhs(t, y, lookup):
        leader, r = y[:3], y[3]
        xh, xs = y[4:19].reshape(5, 3), y[19:34].reshape(5, 3)
        zs, xcs = y[34:94].reshape(5, 3, 4), y[94:].reshape(5, 2)
        reference = plant.sine_reference(t) if setting.scenario == 1 else plant.filtered_reference(r, t)
        u0 = plant.leader_input(leader, reference, arm)
        out = control(xs, xcs, xh[:, 0], xh[:, 1], zs[..., 1], plant.drift(xs, arm, scales), g, gains,
                      compensation)
        model = plant.follower_model(xs, out.u, scales, arm)
        return np.concatenate([plant.leader_rhs(leader, u0, arm),
                               [plant.command_filter_rhs(r, t) if setting.scenario == 2 else 0.0],
                               observer.rhs(xh, leader, f0, g0).ravel(),
                               plant.follower_rhs(xs, out.u, plant.disturbance(t), scales, arm).ravel(),
                               ftdo.rhs(zs, xs, model).ravel(), out.xc_dot.ravel()])

    y0 = np.concatenate([x0, [0.0], xhat.ravel(), x.ravel(), z.ravel(), xc.ravel()])
    return simulate(rhs, y0, options=SimulationOptions(dt=dt, t_end=t_end, record_every=int(round(0.05 / dt))))


@pytest.mark.parametrize("scenario", [1, 2])
@pytest.mark.parametrize("gamma_sum", ["network", "local"])
def test_lean_stage1_rhs_is_the_composed_one(scenario, gamma_sum):
    """sims._xiong2025_stage1 against the public functions it inlines, at random states and times."""
    from sims._xiong2025_stage1 import stage1_rhs

    setting = ConsensusSetting(scenario=scenario, initial="b", gamma_sum=gamma_sum)
    arm = setting.arm
    observer = DFTO(setting.adjacency, setting.pinning, setting.dfto_gains, gamma_sum)
    f0, g0 = plant.leader_functions(arm)
    rhs = stage1_rhs(setting)
    rng = np.random.default_rng(scenario)
    for t in rng.uniform(0.0, 10.0, 20):
        y = rng.normal(scale=3.0, size=19)
        leader, r = y[:3], y[3]
        u0 = plant.leader_input(leader, setting.reference(t, r), arm)
        expected = np.concatenate([plant.leader_rhs(leader, u0, arm),
                                   [plant.command_filter_rhs(r, t) if scenario == 2 else 0.0],
                                   observer.rhs(y[4:].reshape(5, 3), leader, f0, g0).ravel()])
        scale = np.abs(expected).max()
        np.testing.assert_allclose(rhs(t, y, None), expected, rtol=1e-13, atol=1e-13 * scale)


@pytest.mark.slow
@pytest.mark.parametrize("scenario", [1, 2])
def test_cascade_agrees_with_a_monolithic_integration(scenario):
    # Same RK4 step for the leader and the DFTO in both: the DFTO does not depend on the followers,
    # so the cascade's stage 1 is the monolithic run's; the followers differ by their step only.
    setting = ConsensusSetting(scenario=scenario, initial="a")
    reference = monolithic(setting, ASDE, dt=5e-5, t_end=0.1)
    run = simulate_consensus(setting, (ASDE, NBCDC), dt=1e-4, dt_observer=5e-5, t_end=0.1, record_dt=0.05)
    assert run.diverged_at is None and not reference.diverged
    np.testing.assert_allclose(run.observer.xhat, reference.x[:, 4:19].reshape(-1, 5, 3), rtol=1e-12, atol=1e-12)
    followers = reference.x[:, 19:34].reshape(-1, 5, 3)
    scale = np.abs(followers).max(axis=(0, 1))
    np.testing.assert_allclose(run.x[:, 0] / scale, followers / scale, atol=1e-4)


def test_rows_of_different_compensations_equal_one_call_per_compensation():
    rng = np.random.default_rng(3)
    setting = ConsensusSetting()
    x, xc, z = rng.normal(size=(20, 3)), rng.normal(size=(20, 2)), rng.normal(size=(20, 3))
    x1d, x1d_dot = rng.normal(size=20), rng.normal(size=20)
    f, g = rng.normal(size=(20, 3)), np.tile([1.0, 1.0, 20.0], (20, 1))
    rows = tuple(c for c in COMPENSATIONS for _ in range(5))
    together = control(x, xc, x1d, x1d_dot, z, f, g, setting.controller_gains, rows)
    for k, c in enumerate(COMPENSATIONS):
        part = slice(5 * k, 5 * k + 5)
        alone = control(x[part], xc[part], x1d[part], x1d_dot[part], z[part], f[part], g[part],
                        setting.controller_gains, c)
        np.testing.assert_allclose(together.u[part], alone.u, rtol=1e-13, atol=1e-12)
        np.testing.assert_allclose(together.comp[part], alone.comp, rtol=1e-13, atol=1e-13)


@pytest.mark.slow
def test_paper_c3_cannot_make_the_dfto_follow_the_moving_leader():
    # c_3 = 10 against |g_03 u_0| up to ~1e3 (docs/reconstruction/xiong2025.md): the estimate stays off.
    run = simulate_observer(ConsensusSetting(), dt=2.5e-4, t_end=3.0, record_dt=0.01)
    error = np.abs(run.estimation_error[..., 0]).max(axis=1)
    assert error[run.t >= 2.0].max() > 0.5


@pytest.mark.slow
def test_theorem1_gains_make_the_dfto_converge_within_the_papers_time():
    run = simulate_observer(designed_setting(), dt=5e-5, t_end=1.5, record_dt=0.01)
    error = np.abs(run.estimation_error[..., 0]).max(axis=1)
    assert error[0] > 1.0 and error[run.t >= 1.2].max() < 0.02


def test_bad_input_is_named():
    setting = ConsensusSetting()
    observer = simulate_observer(setting, dt=1e-3, t_end=0.01)
    with pytest.raises(SpecError, match="observer: expected an observer recorded every dt/2"):
        simulate_followers(setting, observer, dt=1e-3)
    with pytest.raises(SpecError, match="t_end = 1"):
        simulate_followers(setting, observer, dt=2e-3, t_end=1.0)
    with pytest.raises(SpecError, match="compensations"):
        simulate_followers(setting, observer, (ASDE, ASDE), dt=2e-3)
    with pytest.raises(SpecError, match="scenario: expected 1 or 2, got 3"):
        ConsensusSetting(scenario=3)
    with pytest.raises(SpecError, match="initial"):
        ConsensusSetting(initial="c")
    with pytest.raises(DimensionError, match="x_initial"):
        ConsensusSetting(x_initial=np.zeros((4, 3)))
    with pytest.raises(SpecError, match="x_initial: §4's initial conditions are for 5 followers"):
        ConsensusSetting(adjacency=np.zeros((2, 2)), pinning=[1.0, 1.0], scales=(0.1, 0.2))
    with pytest.raises(SpecError, match="dt"):
        simulate_observer(ConsensusSetting(scenario=2), dt=3e-4, t_end=0.6)
    with pytest.raises(SpecError, match="dt_observer"):
        simulate_consensus(setting, dt=2e-4, dt_observer=3e-5, t_end=0.01)


def test_divergence_is_reported_not_raised():
    # A huge FTDO error start with a coarse step: the engine stops and the run says when.
    setting = designed_setting()
    run = simulate_observer(setting, dt=5e-4, t_end=0.5)
    assert run.diverged_at is not None and run.diverged_at < 0.5
    with pytest.raises(SpecError, match="diverged"):
        simulate_followers(setting, run, dt=1e-3, t_end=0.001)


_values = st.floats(-50, 50, allow_nan=False, allow_infinity=False)


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(st.sampled_from(list(Compensation)), _values, _values), min_size=1, max_size=12),
       st.floats(0, 20))
def test_row_wise_compensation_is_each_rows_own_term(rows, lambda_):
    # control() evaluates all rows through one basis (d̂, s, E·s, E·d̂); each row must equal its
    # compensation's own formula (Compensation.term), whatever the mix of rows.
    kinds = tuple(r[0] for r in rows)
    e = np.array([[r[1]] * 3 for r in rows])
    dhat = np.array([[r[2]] * 3 for r in rows])
    together = _compensate(kinds, e, dhat, lambda_)
    for k, kind in enumerate(kinds):
        np.testing.assert_allclose(together[k], kind.term(e[k], dhat[k], lambda_), rtol=1e-12, atol=1e-12)
