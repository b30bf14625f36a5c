"""li2025's closed loop, its metrics and its scenario: the batching, the stop of a colliding controller, the record."""

from __future__ import annotations

import dataclasses
import json
import math

import numpy as np
import pytest

from lmi_design.designs import formation_uav_ugv as fu
from sims.li2025_certificate import simulate_certificate, summary
from sims.li2025_loop import _RightHandSide, simulate_formation
from sims.li2025_metrics import formation_metrics, ugv_metrics
from sims.li2025_uav import Estimator, derived_leader, formation_law, local_errors, uav_kinematics
from sims.li2025_ugv import UgvLaw, ugv_acceleration
from stability.errors import SpecError
from stability.li2025_problem import LI2025_PROBLEM, LI2025_TABLE1_ORDER
from stability.sinusoids import SinusoidBank


def test_the_batched_baseline_is_the_baseline_law() -> None:
    """The loop runs the proposed law for both rows, with ϕ̂ ≡ 0 on the baseline's: that is UgvLaw("baseline")."""
    rng = np.random.default_rng(4)
    positions = np.array(LI2025_PROBLEM.ugv_positions) + rng.normal(scale=0.3, size=(3, 2))
    velocities = rng.normal(scale=0.2, size=(3, 2))
    adaptive = np.column_stack([rng.uniform(0, 1, 3), np.zeros((3, 2))])
    proposed = UgvLaw(LI2025_PROBLEM, variant="proposed").command(1.3, positions, velocities, adaptive)[0]
    baseline = UgvLaw(LI2025_PROBLEM, variant="baseline").command(1.3, positions, velocities,
                                                                  adaptive + [0.0, 0.7, -0.4])[0]
    np.testing.assert_allclose(proposed, baseline, rtol=1e-14)


def _composed_rhs(problem, controllers, t, x):
    """The loop's derivative composed from the public, validating functions (what the loop inlines)."""
    gains = problem.uav
    estimates, uav, ugv = x[:27].reshape(9, 3), x[27:51].reshape(6, 4), x[51:].reshape(len(controllers), 3, 7)
    leader = problem.leader.state(t)
    rates, _ = Estimator.from_problem(problem).rate(estimates, leader[:3], leader[3:6])
    v_hat, w_hat = derived_leader(rates[:6], estimates[:6])
    errors = local_errors(uav[:, :2], uav[:, 3], estimates[:6], problem.uav_offsets)
    v, w = formation_law(errors, v_hat, w_hat, mu1=gains.mu1, mu2=gains.mu2, mu3=gains.mu3, mu4=gains.mu4)
    pitch = gains.pitch_amplitude * math.exp(-t / gains.pitch_time)
    p_dot, theta_dot = uav_kinematics(uav[:, :3], uav[:, 3], v + SinusoidBank(list(problem.uav_disturbance))(t), w,
                                      pitch)
    out = [rates.ravel(), np.column_stack([p_dot, theta_dot]).ravel()]
    commands = []
    for c, name in enumerate(controllers):
        law = UgvLaw(problem, variant=name)
        with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
            u, signals = law.command(t, ugv[c, :, :2], ugv[c, :, 2:4], ugv[c, :, 4:])
            acceleration = ugv_acceleration(t, ugv[c, :, :2], ugv[c, :, 2:4], u, saturation=problem.ugv.saturation,
                                            attack_amplitude=problem.ugv.attack_amplitude)
            block = np.column_stack([ugv[c, :, 2:4], acceleration + SinusoidBank(problem.ugv_disturbance)(t),
                                     law.adaptation(signals, ugv[c, :, 4:])])
        out.append(block.ravel() if np.isfinite(block).all() else np.zeros(block.size))   # a stopped controller
        commands.append(u)
    return np.concatenate(out), np.array(commands)


@pytest.mark.parametrize("controllers", [("proposed", "baseline"), ("baseline",)])
def test_the_loop_right_hand_side_is_the_composed_one(controllers) -> None:
    """sims.li2025_loop._RightHandSide against the public functions it inlines, bit for bit, at random states."""
    rng = np.random.default_rng(5)
    rhs = _RightHandSide(LI2025_PROBLEM, controllers)
    for trial in range(6):
        t = float(rng.uniform(0.0, 40.0))
        leader = LI2025_PROBLEM.leader.state(t)
        estimates = leader[:3] + rng.normal(scale=[2.0, 2.0, 0.5], size=(9, 3))
        uav = np.column_stack([leader[:2] + np.array(LI2025_PROBLEM.uav_offsets)[:, :2] + rng.normal(size=(6, 2)),
                               rng.uniform(0.0, 10.0, 6), leader[2] + rng.normal(scale=0.5, size=6)])
        ugv = np.zeros((len(controllers), 3, 7))
        ugv[..., :2] = leader[:2] + np.array(LI2025_PROBLEM.ugv_offsets) + rng.normal(size=(len(controllers), 3, 2))
        ugv[..., 2:] = rng.normal(scale=0.5, size=(len(controllers), 3, 5))
        ugv[[c for c, name in enumerate(controllers) if name == "baseline"], :, 5:] = 0.0   # the baseline's ϕ̂ ≡ 0
        if trial == 5:
            ugv[0, 1, :2] = ugv[0, 0, :2] + [0.0, 2.0]               # a pair inside R_in: that controller stops
        x = np.concatenate([estimates.ravel(), uav.ravel(), ugv.ravel()])
        expected, commands = _composed_rhs(LI2025_PROBLEM, controllers, t, x)
        for _ in range(2):                                            # the second call reads the kept signals of t
            np.testing.assert_array_equal(rhs(t, x), expected)
            np.testing.assert_array_equal(rhs.commands, commands)
    assert not np.isfinite(rhs.commands[0]).all()


def test_a_short_run_records_everything() -> None:
    run = simulate_formation(LI2025_PROBLEM, t_end=1.0, dt=5e-3, record_every=20)
    assert run.estimates.shape == (11, 9, 3) and run.uav_positions.shape == (11, 6, 3)
    assert set(run.ugv) == {"proposed", "baseline"} and not run.diverged
    np.testing.assert_allclose(run.ugv["proposed"].positions[0], LI2025_PROBLEM.ugv_positions)
    assert run.ugv["baseline"].adaptive[..., 1:].max() == 0.0      # ϕ̂ stays 0 for the baseline
    metrics = formation_metrics(run)
    json.dumps(metrics, allow_nan=False)
    assert metrics["ugv"]["proposed"]["min_ugv_distance"] > LI2025_PROBLEM.ugv.R_in


@pytest.mark.slow
def test_a_colliding_controller_is_stopped_and_the_other_goes_on() -> None:
    """Table 1's printed order makes UGVs 2 and 3 swap places head-on: the RPF has no repulsive direction."""
    run = simulate_formation(LI2025_TABLE1_ORDER, t_end=9.0, dt=5e-3, record_every=20)
    assert not run.diverged
    baseline = run.ugv["baseline"]
    assert baseline.stopped_at is not None and 6.0 < baseline.stopped_at < 9.0
    assert run.ugv["proposed"].stopped_at is None                  # still running when the baseline stopped
    metrics = formation_metrics(run)
    assert metrics["ugv"]["baseline"]["stopped_at"] == baseline.stopped_at
    assert metrics["ugv"]["baseline"]["collision_free"] is False


def test_ugv_metrics_stop_at_the_collision() -> None:
    t = np.linspace(0.0, 2.0, 5)
    offsets = np.array([[-4.0, -4.0], [4.0, -4.0], [0.0, 4.0]])
    positions = np.repeat(offsets[None], 5, axis=0)
    commands = np.zeros_like(positions)
    commands[3:] = np.nan                                            # after the stop: not finite
    m = ugv_metrics(t, positions, commands, np.zeros((5, 2)), offsets, R_in=3.0, saturation=5.0, stopped_at=1.5)
    assert m["largest_command"] == 0.0 and m["stopped_at"] == 1.5 and not m["collision_free"]


@pytest.fixture(scope="module")
def short_certificate():
    spec = fu.FormationUavUgvSpec.from_dict({"simulation": {"t_end": 1.0, "dt": 0.005}})
    return fu.design(spec)


@pytest.mark.slow
def test_scenario_writes_the_issue_keys(short_certificate, tmp_path) -> None:
    result = simulate_certificate(short_certificate, out_dir=tmp_path)
    written = json.loads((tmp_path / "metrics.json").read_text())
    for name in ("proposed", "baseline"):
        row = written["ugv"][name]
        for key in ("formation_convergence_time", "residual_error", "min_ugv_distance", "R_in",
                    "final_formation_error", "saturated_share"):
            assert key in row, (name, key)
    assert written["bounds"]["estimator_T_s"] == pytest.approx(3.14159, rel=1e-4)
    assert written["certificate_digest"] == short_certificate.digest
    assert sum(p.suffix == ".png" for p in result.paths) == 6
    assert "proposed" in summary(result.metrics)


def test_scenario_refuses_other_designs(short_certificate) -> None:
    with pytest.raises(SpecError, match="certificate.design"):
        simulate_certificate(dataclasses.replace(short_certificate, design="consensus-asde", digest=""))
