"""The FAETC baseline (sims.wu2025_faetc): shapes, the error and barrier against hand computations,
the adaptation law, the event-triggered inequality behind the command's signs, a short closed loop
through sims.wu2025_loop, and the gains' validation."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sims.wu2025_faetc import FaetcGains, FaetcLaw, relative_threshold_command
from sims.wu2025_loop import simulate_attitude
from sims.wu2025_triggering import RelativeThreshold
from stability.errors import SpecError
from stability.wu2025_problem import WU2025_PROBLEM

LAW = FaetcLaw(WU2025_PROBLEM)
ANGLES = np.array(WU2025_PROBLEM.initial_angles)
A = np.array(WU2025_PROBLEM.adjacency)
PIN = np.array(WU2025_PROBLEM.pinning)


def leader(t):
    return np.array([[float(f.derivative(t, k)) for f in WU2025_PROBLEM.leader] for k in range(3)])


def batch(seed=0):
    """Two rows of perturbed initial states and random controller states: (2, 4, 3[, 12])."""
    rng = np.random.default_rng(seed)
    L1 = ANGLES + 0.1 * rng.normal(size=(2, 4, 3))
    L2 = rng.normal(size=(2, 4, 3))
    ctrl = rng.normal(size=(2, 4, 3, LAW.controller_size))
    return L1, L2, ctrl


def test_shapes_and_finiteness_with_a_batch_axis():
    L1, L2, ctrl = batch()
    signals = LAW.signals(0.7, L1, L2, ctrl)
    assert signals.beta1.shape == signals.beta2.shape == (2, 4, 3)
    assert signals.mu.shape == (2, 4, 3, LAW.basis_size)
    command = LAW.command(0.7, signals, ctrl)
    rate = LAW.adaptation(signals, ctrl, command)
    assert command.shape == (2, 4, 3) and rate.shape == ctrl.shape
    assert all(np.isfinite(a).all() for a in (signals.beta1, signals.beta2, command, rate))
    # the rows are independent: row 1 alone gives row 1
    alone = LAW.signals(0.7, L1[1], L2[1], ctrl[1])
    np.testing.assert_allclose(LAW.command(0.7, alone, ctrl[1]), command[1], rtol=1e-13)


def test_lean_signals_are_the_composed_public_functions_bit_for_bit():
    """signals() evaluates the leader through a time table and the memberships in one exp; the bits
    must be those of leader_signals, _error and IT2FuzzySystem.basis."""
    L1, L2, ctrl = batch(2)
    for t in (0.0, 0.7, 5.0):
        signals = LAW.signals(t, L1, L2, ctrl)
        y0, y0_rate, y0_accel = leader(t)
        k = LAW.degree[:, None]
        z1 = LAW._error(L1, y0)
        virtual = (-LAW.gains.c1 * z1 + np.einsum("ij,...jk->...ik", A, L2) + PIN[:, None] * y0_rate) / k
        virtual_rate = (-LAW.gains.c1 * LAW._error(L2, y0_rate) + PIN[:, None] * y0_accel) / k
        mu = np.broadcast_to(LAW.fuzzy.basis(L2)[..., None, :], signals.mu.shape)
        for got, expected in ((signals.beta1, z1), (signals.virtual, virtual), (signals.beta2, L2 - virtual),
                              (signals.virtual_rate, virtual_rate), (signals.barrier_gap, LAW.kb ** 2 - z1 * z1),
                              (signals.mu, mu)):
            assert np.array_equal(got, expected)


def test_consensus_error_is_the_signed_neighbourhood_sum_on_raw_angles():
    t, L1 = 1.3, ANGLES + 0.3
    y0 = leader(t)[0]
    expected = np.zeros((4, 3))
    for i in range(4):  # Σ|a_is|(L_i − sign(a_is) L_s) + |ı_i|(L_i − sign(ı_i) y_0)
        for s in range(4):
            expected[i] += abs(A[i, s]) * (L1[i] - np.sign(A[i, s]) * L1[s])
        expected[i] += abs(PIN[i]) * (L1[i] - np.sign(PIN[i]) * y0)
    lb = np.diag(np.abs(A).sum(axis=1) + np.abs(PIN)) - A
    np.testing.assert_allclose(expected, lb @ L1 - PIN[:, None] * y0, atol=1e-14)
    signals = LAW.signals(t, L1, np.zeros((4, 3)), np.zeros((4, 3, LAW.controller_size)))
    np.testing.assert_allclose(signals.beta1, expected, atol=1e-14)


def test_barrier_admits_the_initial_errors_and_fails_loudly_outside():
    z0 = LAW.signals(0.0, ANGLES, np.zeros((4, 3)), np.zeros((4, 3, LAW.controller_size))).beta1
    np.testing.assert_allclose(LAW.initial_error, z0)
    assert np.all(np.abs(z0) < LAW.kb)
    np.testing.assert_allclose(LAW.kb, np.maximum(0.5, 1.5 * np.abs(z0)))
    assert np.all(np.isfinite(LAW.barrier(z0)))
    # Follower 1 pinned with k_1 = 1: shifting its φ by k_b puts z_1 beyond the barrier.
    shifted = ANGLES.copy()
    shifted[0, 0] += LAW.kb[0, 0]
    ctrl = np.zeros((4, 3, LAW.controller_size))
    command = LAW.command(0.0, LAW.signals(0.0, shifted, np.zeros((4, 3)), ctrl), ctrl)
    assert np.isnan(command[0, 0]) and np.isfinite(np.delete(command.ravel(), 0)).all()
    assert np.isnan(LAW.barrier(LAW.kb)).all()


def test_adaptation_against_a_hand_computation_for_one_channel():
    t, i, a = 0.4, 2, 1   # follower 3 (hears F1 and F4), axis θ
    L1, L2, ctrl = batch(1)
    L1, L2, ctrl = L1[0], L2[0], ctrl[0]
    g, pg = LAW.gains, WU2025_PROBLEM.gains
    y0, y0_rate, _ = leader(t)
    k = np.abs(A[i]).sum() + abs(PIN[i])
    z1 = k * L1[i, a] - A[i] @ L1[:, a] - PIN[i] * y0[a]
    alpha1 = (-g.c1 * z1 + A[i] @ L2[:, a] + PIN[i] * y0_rate[a]) / k
    z2 = L2[i, a] - alpha1
    # μ by hand: five rules, inputs the three rates of follower 3
    lower = [np.prod(0.5 * np.exp(-0.5 * ((L2[i] - c) / 2.0) ** 2)) for c in pg.membership_centres]
    upper = [np.prod(0.8 * np.exp(-0.5 * ((L2[i] - c) / 4.0) ** 2)) for c in pg.membership_centres]
    mu = 0.5 * np.array(lower + upper)
    signals = LAW.signals(t, L1, L2, ctrl)
    rate = LAW.adaptation(signals, ctrl, np.zeros((4, 3)))
    assert signals.beta2[i, a] == pytest.approx(z2, rel=1e-12)
    expected = pg.adaptation_gain * (z2 * mu - pg.d * ctrl[i, a, :10])
    np.testing.assert_allclose(rate[i, a, :10], expected, rtol=1e-12, atol=1e-15)
    assert rate[i, a, -2] == pytest.approx(abs(z1)) and rate[i, a, -1] == pytest.approx(z1 * z1)


@settings(max_examples=200, deadline=None)
@given(st.floats(-50, 50), st.floats(-200, 200), st.floats(-1, 1), st.floats(-1, 1))
def test_any_held_command_the_trigger_allows_satisfies_the_step_2_inequality(z2, omega, l1, l2):
    # Between executions ϵ* = (1 + l1 δ) ϵ + l2 m1 with |l1|, |l2| ≤ 1; the proof needs z2 ϵ ≤ z2 ω + 0.557 h.
    g = FaetcGains()
    command = float(relative_threshold_command(omega, z2, g))
    held = (command - l2 * g.m1) / (1.0 + l1 * g.delta)
    assert z2 * held <= z2 * omega + 0.557 * g.h + 1e-9 * (1.0 + abs(z2 * omega))


@pytest.fixture(scope="module")
def run():
    rule = RelativeThreshold(delta=0.1, m1=0.6)
    return simulate_attitude(WU2025_PROBLEM, rules={"faetc": rule}, law=FaetcLaw(WU2025_PROBLEM),
                             t_end=1.0, dt=1e-3)


def test_short_closed_loop_keeps_the_barrier_and_reduces_the_error(run):
    scheme = run.schemes["faetc"]
    assert not run.diverged and len(run.t) == scheme.beta1.shape[0] == 101
    z = np.abs(scheme.beta1)
    assert np.all(z < LAW.kb)
    assert z[-1].max() < 0.1 * z[0].max()
    norm = np.linalg.norm(z, axis=(1, 2))
    assert norm[-1] < 0.05 * norm[0]
    # event-triggered: fewer executions than the 1001 grid nodes on every channel
    assert scheme.counts.min() >= 1 and scheme.counts.max() < 1001
    # the bookkeeping state is the running IAE (trapezoid of the 10-step records, loosely)
    iae = np.trapezoid(z, run.t, axis=0) if hasattr(np, "trapezoid") else np.trapz(z, run.t, axis=0)
    np.testing.assert_allclose(scheme.upsilon[-1], iae, rtol=0.02, atol=1e-3)


@pytest.mark.parametrize("field, value", [("c1", 0.0), ("c2", 0.5), ("h", -1.0), ("delta", 1.0), ("delta", 0.0),
                                          ("m1", 0.0), ("m_bar", 0.6), ("kb_margin", 1.0), ("kb_min", 0.0),
                                          ("c1", float("nan")), ("h", "3")])
def test_bad_gains_name_the_field(field, value):
    with pytest.raises(SpecError, match=f"^{field}: "):
        FaetcGains(**{field: value})


def test_law_rejects_other_gains():
    with pytest.raises(SpecError, match="^gains: "):
        FaetcLaw(WU2025_PROBLEM, gains=WU2025_PROBLEM.gains)
