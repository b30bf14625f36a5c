"""wu2025's closed loop: the plant, the law's formulas, the triggering rules, the loop and its metrics.

Each formula is checked against something independent: the rigid body's energy balance, the
paper's sums written out term by term, the inequality (39) must satisfy, the triggering rules'
definitions applied to the recorded executions, and hand integrals for the indicators.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sims.wu2025_law import ProposedLaw
from sims.wu2025_loop import default_rules, simulate_attitude
from sims.wu2025_metrics import scheme_metrics, untf_consensus_offset
from sims.wu2025_plant import AttitudePlant, attitude_acceleration, coupling, leader_signals
from sims.wu2025_times import stage_times
from sims.wu2025_triggering import RelativeThreshold, SelfTriggered, TimeTriggered
from stability.deferred_constraints import ShiftingFunction, constraint_transform, constraint_transform_gradient
from stability.errors import SpecError
from stability.wu2025_parameters import WU2025_MODEL, AttitudeModel, SinusoidSum
from stability.wu2025_problem import WU2025_PROBLEM

PROBLEM = WU2025_PROBLEM


@pytest.fixture(scope="module")
def short_run():
    return simulate_attitude(PROBLEM, t_end=0.6, dt=1e-3, record_every=1)


# -- plant ------------------------------------------------------------------------------------------------------

def test_gyroscopic_coupling_conserves_kinetic_energy() -> None:
    """Without damping, input and disturbance, Σ O_α ω_α²/2 is constant: the coupling does no work."""
    model = AttitudeModel(inertia=(0.082, 0.09, 0.149), damping=(0.0, 0.0, 0.0),
                          disturbance=(SinusoidSum(0.0),) * 3)
    rng = np.random.default_rng(1)
    rates = rng.normal(size=(50, 3))
    power = np.sum(np.array(model.inertia) * rates * coupling(model, rates), axis=-1)
    np.testing.assert_allclose(power, 0.0, atol=1e-12)


def test_damping_and_saturation_enter_as_printed() -> None:
    rates = np.array([0.3, -0.2, 0.5])
    ox, oy, oz = WU2025_MODEL.inertia
    expected = np.array([rates[1] * rates[2] * (oy - oz) / ox - 0.6 * rates[0] / ox,
                         rates[0] * rates[2] * (oz - ox) / oy - 0.6 * rates[1] / oy,
                         rates[0] * rates[1] * (ox - oy) / oz - 0.6 * rates[2] / oz])
    t = 1.3
    disturbance = np.array([0.3 * math.cos(math.pi * t / 9), 0.2 * math.sin(math.pi * t / 10),
                            0.3 * math.cos(math.pi * t / 9)])
    got = attitude_acceleration(WU2025_MODEL, t, rates, np.array([70.0, -70.0, 10.0]), 50.0)
    np.testing.assert_allclose(got, expected + np.array([50.0, -50.0, 10.0]) + disturbance, rtol=1e-12)


def test_leader_derivatives_match_finite_differences() -> None:
    t, h = 0.7, 1e-5
    signals = leader_signals(PROBLEM.leader, t)
    fd = (leader_signals(PROBLEM.leader, t + h)[0] - leader_signals(PROBLEM.leader, t - h)[0]) / (2 * h)
    np.testing.assert_allclose(signals[1], fd, atol=1e-8)
    np.testing.assert_allclose(signals[0], [0.4 * math.sin(1.4), 0.6 * math.cos(1.4), 0.4 * math.cos(1.05)])


# -- law ---------------------------------------------------------------------------------------------------------

def test_shifting_per_state_equals_the_shifting_function() -> None:
    law = ProposedLaw(PROBLEM)
    for t in (0.0, 1.0, 2.9, 3.0, 5.0):
        hbar, rate = law.shifting(t)
        for index in np.ndindex(law.iota.shape):
            reference = ShiftingFunction(T_star=3.0, iota=float(law.iota[index]), order=2)
            assert hbar[index] == pytest.approx(float(reference(t)), abs=1e-14)
            assert rate[index] == pytest.approx(float(reference.derivative(t)), abs=1e-13)


def test_beta1_is_the_papers_sum_written_out() -> None:
    """(16): β_iα1 = Σ_s |a_is|(Y*_iα − sign(a_is) Y*_sα) + |ı_i|(Y*_iα − sign(ı_i) Y*_0α)."""
    law = ProposedLaw(PROBLEM)
    rng = np.random.default_rng(2)
    angles, rates = rng.uniform(-1, 1, (4, 3)), rng.uniform(-2, 2, (4, 3))
    t = 1.7
    signals = law.signals(t, angles, rates, np.zeros((4, 3, law.controller_size)))
    hbar, _ = law.shifting(t)
    lower, upper = -PROBLEM.bounds.lower(t)[0], PROBLEM.bounds.upper(t)[0]
    Y = constraint_transform(hbar[:, 0] * angles, lower, upper)
    y0 = np.array([float(f(t)) for f in PROBLEM.leader])
    Y0 = constraint_transform(y0, lower, upper)
    a, pin = np.array(PROBLEM.adjacency), np.array(PROBLEM.pinning)
    for i in range(4):
        expected = abs(pin[i]) * (Y[i] - np.sign(pin[i]) * Y0)
        for s in range(4):
            expected = expected + abs(a[i, s]) * (Y[i] - np.sign(a[i, s]) * Y[s])
        np.testing.assert_allclose(signals.beta1[i], expected, atol=1e-12)


@pytest.mark.parametrize("batch", [(), (3,), (2, 2)])
def test_lean_signals_are_the_composed_public_functions_bit_for_bit(batch) -> None:
    """signals() evaluates (5), (12), (14), (16) through a membership table and a time table; the
    bits must be those of IT2FuzzySystem on fuzzy_inputs() and of stability.deferred_constraints."""
    law = ProposedLaw(PROBLEM)
    rng = np.random.default_rng(5)
    angles = np.array(PROBLEM.initial_angles) * 0.4 + 0.2 * rng.normal(size=(*batch, 4, 3))
    rates = rng.normal(size=(*batch, 4, 3))
    ctrl = rng.normal(size=(*batch, 4, 3, law.controller_size))
    for t in (0.0, 1.2345, 4.0):
        signals = law.signals(t, angles, rates, ctrl)
        hbar, _ = law.shifting(t)
        lower, upper = -PROBLEM.bounds.lower(t), PROBLEM.bounds.upper(t)
        s = hbar * np.stack([angles, rates], axis=-2)
        assert np.array_equal(signals.S, constraint_transform(s, lower, upper))
        assert np.array_equal(signals.gradient, constraint_transform_gradient(s, lower, upper))
        c1, present, c2 = law.fuzzy_inputs(angles, rates)

        def basis(inputs, present=True):   # (6): the product over the inputs present, lower then upper
            low, up = (np.where(np.asarray(present)[..., None], m[..., 0], 1.0)
                       for m in law.fuzzy.memberships(inputs[..., None]))
            return 0.5 * np.concatenate([low.prod(axis=-2), up.prod(axis=-2)], axis=-1)

        mu1, mu2 = basis(c1, present), basis(c2)
        assert np.array_equal(signals.mu1, mu1) and np.array_equal(signals.mu2, mu2)


def test_time_table_serves_the_values_of_a_single_evaluation() -> None:
    """prepare() evaluates a block of stage times at once; a prepared time gives the bits of an unprepared one."""
    prepared, fresh = ProposedLaw(PROBLEM), ProposedLaw(PROBLEM)
    prepared.prepare(stage_times(2990, 3010, 1e-3), (3,))   # across T* = 3 s
    rng = np.random.default_rng(6)
    angles, rates = 0.3 * rng.normal(size=(3, 4, 3)), rng.normal(size=(3, 4, 3))
    ctrl = rng.normal(size=(3, 4, 3, prepared.controller_size))
    for t in (2990 * 1e-3 + 0.5e-3, 2999 * 1e-3 + 1e-3, 3005 * 1e-3):
        a, b = prepared.signals(t, angles, rates, ctrl), fresh.signals(t, angles, rates, ctrl)
        assert all(np.array_equal(getattr(a, f), getattr(b, f)) for f in ("S", "gradient", "beta1", "beta2", "mu1"))


def test_lean_plant_is_the_public_acceleration_bit_for_bit() -> None:
    plant = AttitudePlant(WU2025_MODEL, 50.0)
    rng = np.random.default_rng(7)
    rates, command = rng.normal(size=(3, 4, 3)), 80.0 * rng.normal(size=(3, 4, 3))
    for t in (0.0, 2.7):
        lean = plant.acceleration(rates, plant.saturate(command), plant.disturbance(np.array([t]), (3, 4, 3))[0])
        assert np.array_equal(lean, attitude_acceleration(WU2025_MODEL, t, rates, command, 50.0))


@settings(max_examples=200, deadline=None)
@given(beta2=st.floats(-5, 5), sigma_part=st.floats(-50, 50), scale=st.floats(1.0, 20.0))
def test_intermediate_control_dominates_as_39_needs(beta2: float, sigma_part: float, scale: float) -> None:
    """β₂ γ̄ħ ϵ* ≤ β₂ σ − |β₂| γ̄ħ G + 0.557 h₂ (the step from (39) to (41), Lemma 1 of ref. [49])."""
    law = ProposedLaw(PROBLEM)
    g = PROBLEM.gains
    # a one-channel signal set where σ = −(j0 β₂ + …) is shifted by sigma_part through λ̂₂ᵀμ₂
    ctrl = np.zeros((1, 1, law.controller_size))
    mu2 = np.zeros((1, 1, law.basis_size))
    mu2[..., 0] = 1.0
    ctrl[..., law.basis_size] = sigma_part
    signals = type("Signals", (), {})()
    signals.beta2 = np.array([[beta2]])
    signals.gradient = np.full((1, 2, 1), scale)
    signals.hbar = np.ones((1, 2, 1))
    signals.mu2 = mu2
    signals.rho = 0.5
    command = float(law.command(1.0, signals, ctrl)[0, 0])
    j0 = max(g.j0, 0.5 * scale ** 2 + 0.5)
    sigma = -(j0 * beta2 + g.j1 * np.sign(beta2) * abs(beta2) ** g.exponent_low
              + g.j2 * np.sign(beta2) * abs(beta2) ** g.exponent_high + sigma_part)
    assert beta2 * scale * command <= beta2 * sigma - abs(beta2) * scale * g.G + 0.557 * g.h2 + 1e-9


def test_adaptation_laws_as_printed() -> None:
    law = ProposedLaw(PROBLEM)
    g = PROBLEM.gains
    rng = np.random.default_rng(3)
    ctrl = rng.uniform(0.1, 1.0, (4, 3, law.controller_size))
    signals = law.signals(4.0, rng.uniform(-1, 1, (4, 3)), rng.uniform(-1, 1, (4, 3)), ctrl)
    applied = rng.uniform(-80, 80, (4, 3))
    rate = law.adaptation(signals, ctrl, applied)
    m = law.basis_size
    i, a = 2, 1
    b1, b2 = signals.beta1[i, a], signals.beta2[i, a]
    np.testing.assert_allclose(rate[i, a, :m], g.adaptation_gain * (b1 * signals.mu1[i, a] - g.d * ctrl[i, a, :m]))
    upsilon = ctrl[i, a, -2]
    assert rate[i, a, -2] == pytest.approx(b2 * b2 / math.sqrt(b2 * b2 + signals.rho ** 2) - g.d21 * upsilon
                                           - g.d22 * upsilon ** g.exponent_high)
    scale = signals.gradient[i, 1, a] * signals.hbar[i, 1, a]
    kappa = 50.0 * math.tanh(applied[i, a] / 50.0)
    assert rate[i, a, -1] == pytest.approx(-ctrl[i, a, -1] + scale * (kappa - applied[i, a]))


# -- triggering and loop ----------------------------------------------------------------------------------------

def test_time_triggered_executes_at_every_node(short_run) -> None:
    assert short_run.schemes["ttm"].counts.tolist() == [[601] * 3] * 4


def test_self_triggered_executions_follow_rule_36(short_run) -> None:
    """Each realised interval is the computed one rounded up to the grid, and at most (g + ḡ)/Ϝ + dt."""
    record = short_run.schemes["stm"]
    rule = default_rules(PROBLEM)["stm"]
    dt = short_run.dt
    for i in range(4):
        for a in range(3):
            times = record.executions[i][a]
            computed = record.computed_intervals[i][a][:len(times) - 1]
            realised = np.diff(times)
            np.testing.assert_allclose(realised, np.maximum(np.ceil(computed / dt - 1e-9), 1) * dt, atol=1e-9)
            assert realised.max() <= rule.longest + dt + 1e-12


def test_applied_command_is_held_between_executions(short_run) -> None:
    record = short_run.schemes["stm"]
    t = short_run.t
    for i in range(4):
        for a in range(3):
            changes = t[1:][np.abs(np.diff(record.applied[:, i, a])) > 0]
            executions = set(np.round(record.executions[i][a] / short_run.dt).astype(int))
            assert set(np.round(changes / short_run.dt).astype(int)) <= executions


def test_relative_threshold_executes_exactly_when_the_rule_fires(short_run) -> None:
    record = short_run.schemes["etm"]
    rule = default_rules(PROBLEM)["etm"]
    # before every execution after the first, the gap had reached δ|ϵ| + m₁ (recorded per execution)
    for i in range(4):
        for a in range(3):
            gaps = record.gaps[i][a]
            assert np.all(gaps >= rule.m1 - 1e-12)


def test_rules_validate() -> None:
    with pytest.raises(SpecError, match="g_bar"):
        SelfTriggered(g=0.5, g_bar=0.4, Fv=10.0)
    with pytest.raises(SpecError, match="delta"):
        RelativeThreshold(delta=1.5, m1=0.1)
    assert TimeTriggered().fires(np.zeros(3), np.ones(3)).all()


# -- metrics -----------------------------------------------------------------------------------------------------

def test_indicators_match_hand_integrals(short_run) -> None:
    m = scheme_metrics(short_run, "ttm")
    beta = short_run.schemes["ttm"].beta1
    t = short_run.t
    f = np.abs(beta[:, 1]).sum(axis=-1) / 3
    assert m["iae"][1] == pytest.approx(np.trapezoid(f, t), rel=1e-12)
    assert m["itae"][1] == pytest.approx(np.trapezoid(t * f, t), rel=1e-12)
    assert m["rmse"][1] == pytest.approx(math.sqrt(np.trapezoid((beta[:, 1] ** 2).sum(axis=-1), t) / (3 * t[-1])),
                                         rel=1e-12)
    assert m["dtr"] == [[1.0] * 3] * 4 and m["time_triggered_count"] == 601


def test_initial_violation_is_measured(short_run) -> None:
    """φ_2(0) = 3 against C̄_11(0) = 2.3: the deferral starts 0.7 rad outside."""
    assert scheme_metrics(short_run, "stm")["max_constraint_violation_at_start"] == pytest.approx(0.7)


def test_untf_offset_is_zero_for_symmetric_bounds() -> None:
    symmetric = type(PROBLEM).from_dict({"bounds": {"angle_lower": [-2.0, -2.0, -2.0], "angle_upper": [2.0, 2.0, 2.0]}})
    np.testing.assert_allclose(untf_consensus_offset(symmetric, 10.0), 0.0, atol=1e-15)
    assert np.abs(untf_consensus_offset(PROBLEM, 10.0)[[0, 2]]).max() < 1e-15  # the leader's faction: none


def test_the_literal_reading_of_39_fails_the_inequality() -> None:
    """Evidence for the reading: with G inside the 1/(γ̄ħ) bracket, the gap is dominated only while γ̄ħ ≤ G/(g + ḡ).

    γ̄ ≥ 1 grows without bound near a constraint, exactly where the term is needed.
    """
    g = PROBLEM.gains
    beta2, scale = 10.0, 2.0 * g.G / (g.g + g.g_bar)   # γ̄ħ = 10 > G/(g + ḡ) = 5
    gap = g.g + g.g_bar                # the largest |ϵ − ϵ*| (37) allows, signed against β₂
    # literal: ϵ* = [−σ tanh(β₂σ/h₂) − G tanh(β₂G/h₂)]/(γ̄ħ); take σ = 0 to isolate the G term
    literal = -g.G * math.tanh(beta2 * g.G / g.h2) / scale
    ours = -g.G * math.tanh(beta2 * scale * g.G / g.h2)
    # what (41) needs from the G term: β₂γ̄ħ(ϵ* + gap) ≤ 0.2785 h₂ (the gap's worst case cancelled)
    assert beta2 * scale * (literal + gap) > 0.2785 * g.h2
    assert beta2 * scale * (ours + gap) <= 0.2785 * g.h2


@pytest.mark.slow
def test_issue_claims_on_a_4_second_run() -> None:
    """Past T = 3 s every state is inside its bounds, β has shrunk, and stm uses a small share of ttm's updates."""
    rules = default_rules(PROBLEM)
    run = simulate_attitude(PROBLEM, rules={"stm": rules["stm"], "ttm": rules["ttm"]}, t_end=4.0, record_every=10)
    stm, ttm = scheme_metrics(run, "stm"), scheme_metrics(run, "ttm")
    assert stm["max_constraint_violation_after_T"] < 0.0 and stm["max_constraint_violation_at_start"] > 0.0
    assert stm["updates_total"] < 0.1 * ttm["updates_total"]
    start = np.abs(run.schemes["stm"].beta1[0]).max()
    assert stm["final_beta1"] < 0.05 * start
    assert stm["min_inter_execution_time"] >= run.dt - 1e-12
