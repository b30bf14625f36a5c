"""Tests of the delay-stability scenario, the run record and the figures.

The benchmark ẋ = A x + Ad x(t − h), A = [[−2, 0], [0, −0.9]], Ad = [[−1, 0],
[−1, −1]] is triangular, so its characteristic function factors into
(s + 2 + e^{−sh})(s + 0.9 + e^{−sh}); the rightmost root of s + a + e^{−sh} = 0
is W₀(−h e^{ah})/h − a (Lambert W, principal branch).  That gives an
independent reference for the simulated decay rate: about −6.9e-4 at h = 6.0
and +8.0e-4 at h = 6.4 (exact margin 6.1725).
"""

from __future__ import annotations

import json
import math
from types import SimpleNamespace

import numpy as np
import pytest
from scipy.special import lambertw

from sims.delay_stability import MARGIN_CHECK, ScenarioResult, default_dt, simulate_certificate
from sims.engine import Trajectory
from sims.plots import plot_norm
from sims.record import atomic_write, write_run
from stability.errors import DimensionError, SpecError

A = [[-2.0, 0.0], [0.0, -0.9]]
AD = [[-1.0, 0.0], [-1.0, -1.0]]


def certificate(h: float | list, *, problem_extra: dict | None = None, system: dict | None = None,
                stand_in: bool = False, checks: list | None = None, **bounds):
    """A real Certificate if the module imports, else (or on request) a stand-in with the attributes read."""
    problem = {"system": system or {"A": A, "Ad": [AD], "h": h if isinstance(h, list) else [h]},
               **(problem_extra or {})}
    try:
        from lmi_design.certificate import Certificate
    except ImportError:  # pragma: no cover - lmi_design being edited
        stand_in = True
    if stand_in:  # also for content a real certificate refuses (NaN)
        return SimpleNamespace(design="delay-stability", problem=problem, bounds=bounds, checks=checks or [],
                               digest="sha256:" + "0" * 64)
    return Certificate.create(design="delay-stability", problem=problem, decision={}, gains={}, bounds=bounds,
                              assumptions=[], checks=checks or [],
                              solver={"name": "none", "version": "0", "status": "test stand-in, not verified"})


def rightmost_root(h: float) -> float:
    return max(float((lambertw(-h * math.exp(a * h)) / h - a).real) for a in (0.9, 2.0))


# --- the benchmark around its exact margin ----------------------------------------------------------

@pytest.fixture(scope="module")
def below_and_above() -> dict[float, ScenarioResult]:
    return {h: simulate_certificate(certificate(h), t_end=1200.0) for h in (6.0, 6.4)}


@pytest.mark.slow
def test_below_the_margin_decays(below_and_above):
    metrics = below_and_above[6.0].metrics
    assert metrics["decay_rate_estimate"] < 0
    assert metrics["decay_rate_estimate"] == pytest.approx(rightmost_root(6.0), rel=0.05)
    # the slow mode is first excited (peak ≈ 3.5 early on) and then decays
    assert metrics["final_segment_norm"] < 0.5 * metrics["max_norm"]
    assert not metrics["diverged"]
    # so slow (e^{-0.0007 t}) that 1e-3 of the initial norm is not reached in 1200 s: honest "not yet"
    assert metrics["stable_in_simulation"] is False


@pytest.mark.slow
def test_above_the_margin_grows(below_and_above):
    metrics = below_and_above[6.4].metrics
    assert metrics["decay_rate_estimate"] > 0
    assert metrics["decay_rate_estimate"] == pytest.approx(rightmost_root(6.4), rel=0.05)
    assert metrics["final_segment_norm"] > 2 * metrics["initial_norm"]
    assert metrics["final_segment_norm"] == metrics["max_norm"]  # still growing at the end
    assert metrics["stable_in_simulation"] is False and metrics["settling_time"] is None


def test_default_horizon_is_extended_until_settled():
    """h = 4 (the design example): 20·h = 80 s is too short; the rerun settles."""
    margin = {"name": MARGIN_CHECK, "verdict": "PASS", "value": {"certified": 4.0, "exact": 6.1725}}
    result = simulate_certificate(certificate(4.0, certified_delay=[4.0], checks=[margin]))
    metrics = result.metrics
    assert metrics["dt"] == 0.02 and metrics["t_end_extended"] is True and metrics["t_end"] > 80.0
    assert metrics["stable_in_simulation"] is True
    assert metrics["final_segment_norm"] < 1e-3 * metrics["initial_norm"]
    assert 0 < metrics["settling_time"] < metrics["t_end"]
    assert metrics["decay_rate_estimate"] == pytest.approx(rightmost_root(4.0), rel=0.02)
    assert metrics["certified_delay"] == [4.0] and metrics["exact_delay_margin"] == 6.1725
    assert metrics["nominal_only"] is False and "nominal_note" not in metrics
    assert result.paths == ()


def test_default_dt_puts_delays_on_the_grid():
    assert default_dt([6.0]) == 0.03
    for delays in ([6.0], [1.0, 1.5], [0.3, 0.7], [100.0], [0.01]):
        dt = default_dt(delays)
        assert 5e-5 <= dt <= 0.05
        assert all(abs(h / dt - round(h / dt)) < 1e-9 * h / dt for h in delays)
    assert default_dt([1.0, math.pi]) == 1.0 / 200  # no common grid: only min(h) on it


def test_split_delay_terms_give_the_same_solution():
    whole = simulate_certificate(certificate(1.0), t_end=5.0)
    half = (np.asarray(AD) / 2).tolist()
    split = simulate_certificate(certificate([1.0, 1.0], system={"A": A, "Ad": [half, half], "h": [1.0, 1.0]}),
                                 t_end=5.0)
    np.testing.assert_allclose(split.trajectory.x, whole.trajectory.x, rtol=1e-13, atol=1e-15)


def test_uncertain_problem_simulates_the_nominal_system():
    extra = {"uncertainty": {"E": [[0.1], [0.0]], "F0": [[1.0, 0.0]], "F_delayed": []}}
    result = simulate_certificate(certificate(1.0, problem_extra=extra), t_end=2.0, x0=[1.0, -1.0])
    nominal = simulate_certificate(certificate(1.0), t_end=2.0, x0=[1.0, -1.0])
    assert result.metrics["nominal_only"] is True and "nominal" in result.metrics["nominal_note"]
    np.testing.assert_array_equal(result.trajectory.x, nominal.trajectory.x)


# --- the run record -----------------------------------------------------------------------------------

def test_out_dir_writes_the_record(tmp_path):
    cert = certificate(1.0)
    result = simulate_certificate(cert, t_end=10.0, out_dir=tmp_path / "run")
    names = sorted(p.name for p in (tmp_path / "run").iterdir())
    assert names == ["metrics.json", "norm.png", "trajectories.npz"]  # and no temporary files left
    assert [p.name for p in result.paths] == ["trajectories.npz", "metrics.json", "norm.png"]
    text = (tmp_path / "run" / "metrics.json").read_text("utf-8")
    stored = json.loads(text, parse_constant=lambda token: pytest.fail(f"non-finite {token} in metrics.json"))
    assert text == json.dumps(stored, sort_keys=True, indent=2, ensure_ascii=False) + "\n"
    assert stored["certificate_digest"] == cert.digest == result.metrics["certificate_digest"]
    assert stored == json.loads(json.dumps(dict(result.metrics)))
    with np.load(tmp_path / "run" / "trajectories.npz") as arrays:
        np.testing.assert_array_equal(arrays["t"], result.trajectory.t)
        np.testing.assert_array_equal(arrays["x"], result.trajectory.x)
        assert str(arrays["certificate_digest"]) == cert.digest and not bool(arrays["diverged"])
        assert json.loads(str(arrays["metadata"]))["method"] == "rk4"
    assert (tmp_path / "run" / "norm.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_write_run_rejects_bad_metrics(tmp_path):
    tr = Trajectory([0.0, 1.0], [[1.0], [0.5]])
    with pytest.raises(SpecError) as info:
        write_run(tmp_path, trajectory=tr, metrics={"rate": math.nan}, certificate_digest="sha256:0")
    assert info.value.field == "metrics.rate"
    with pytest.raises(SpecError) as info:
        write_run(tmp_path, trajectory=tr, metrics={"certificate_digest": "other"}, certificate_digest="sha256:0")
    assert info.value.field == "metrics.certificate_digest"
    with pytest.raises(SpecError) as info:
        write_run(tmp_path, trajectory=tr, metrics={}, certificate_digest="")
    assert info.value.field == "certificate_digest"
    with pytest.raises(SpecError) as info:
        write_run(tmp_path, trajectory=tr, metrics={}, certificate_digest="d", figures={"../x.png": print})
    assert info.value.field == "figures"
    assert list(tmp_path.iterdir()) == []  # validation happens before anything is written


def test_atomic_write_leaves_no_partial_file(tmp_path):
    target = tmp_path / "old.txt"
    target.write_text("old")

    def half_then_fail(path):
        path.write_text("partial")
        raise OSError("disk full")

    with pytest.raises(OSError):
        atomic_write(target, half_then_fail)
    assert target.read_text() == "old" and [p.name for p in tmp_path.iterdir()] == ["old.txt"]


def test_plot_of_a_diverged_run_with_zeros(tmp_path):
    tr = Trajectory([0.0, 1.0, 2.0], [[0.0, 0.0], [1.0, 2.0], [1e6, 0.0]], diverged=True, diverged_at=2.0)
    path = plot_norm(tr, tmp_path / "d.png", title="blow-up")
    assert path.read_bytes()[:4] == b"\x89PNG"
    many = Trajectory([0.0, 1.0], np.ones((2, 12)))  # no legend for many states
    assert plot_norm(many, tmp_path / "m.png", title="many").exists()


# --- errors -------------------------------------------------------------------------------------------

@pytest.mark.parametrize(
    ("system", "error", "field"),
    [
        ({"A": [[-1.0, 0.0]], "Ad": [AD], "h": [1.0]}, DimensionError, "problem.system.A"),
        ({"A": A, "Ad": [[[1.0]]], "h": [1.0]}, DimensionError, "problem.system.Ad"),
        ({"A": A, "Ad": [AD], "h": [1.0, 2.0]}, DimensionError, "problem.system.h"),
        ({"A": A, "Ad": [AD], "h": [0.0]}, SpecError, "problem.system.h[0]"),
        ({"A": A, "Ad": [AD], "h": [True]}, SpecError, "problem.system.h[0]"),
        ({"A": A, "Ad": [AD]}, SpecError, "problem.system.h"),
        ({"A": [[math.nan, 0.0], [0.0, 1.0]], "Ad": [AD], "h": [1.0]}, SpecError, "problem.system"),
    ],
)
def test_malformed_problem_names_the_field(system, error, field):
    with pytest.raises(error) as info:
        simulate_certificate(certificate(1.0, system=system, stand_in=True), t_end=1.0)
    assert info.value.field == field


def test_bad_arguments():
    cert = certificate(1.0)
    for x0, error in (([1.0], DimensionError), ([0.0, 0.0], SpecError), ([math.inf, 0.0], SpecError)):
        with pytest.raises(error) as info:
            simulate_certificate(cert, t_end=1.0, x0=x0)
        assert info.value.field == "x0"
    with pytest.raises(SpecError) as info:
        simulate_certificate(cert, t_end=1.0001)  # not a multiple of the default dt 0.005
    assert info.value.field == "t_end"
    with pytest.raises(SpecError) as info:
        simulate_certificate(cert, dt=-0.1)
    assert info.value.field == "dt"
    with pytest.raises(SpecError) as info:
        simulate_certificate(SimpleNamespace(design="other", problem={}, digest="d"))
    assert info.value.field == "design"
