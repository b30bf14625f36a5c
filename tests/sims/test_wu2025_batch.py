"""The batched draws of wu2025 (sims._wu2025_batch, sims.wu2025_certificate.simulate_certificates):
draw by draw the single run's metrics, a diverging draw on its own, groups by everything but the start."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from lmi_design.designs import attitude_selftriggered as at
from sims.wu2025_certificate import simulate_certificate, simulate_certificates
from stability.errors import SpecError


@pytest.fixture(scope="module")
def base():
    return at.design(at.AttitudeSelftriggeredSpec.from_dict({"simulation": {"t_end": 0.3, "dt": 0.001}}))


def draw(base, seed, scale=0.3, **simulation):
    """The base certificate with random initial rates (a Monte Carlo draw, campaign mode ``set``)."""
    rates = np.random.default_rng(seed).uniform(-scale, scale, (4, 3)).tolist()
    problem = {**base.problem, "initial": {**base.problem["initial"], "rates": rates}}
    if simulation:
        problem["simulation"] = {**problem["simulation"], **simulation}
    return base.replace(problem=problem)


def assert_same(batched, single, where="metrics"):
    """Same keys and values (floats equal to 1e-12 relative; equal in practice), ``wall_time_s`` aside."""
    if isinstance(single, dict):
        assert isinstance(batched, dict) and set(batched) == set(single), where
        for key in single:
            if key != "wall_time_s":
                assert_same(batched[key], single[key], f"{where}.{key}")
    elif isinstance(single, list):
        assert isinstance(batched, list) and len(batched) == len(single), where
        for k, (a, b) in enumerate(zip(batched, single)):
            assert_same(a, b, f"{where}[{k}]")
    elif isinstance(single, float):
        assert isinstance(batched, float), where
        assert math.isclose(batched, single, rel_tol=1e-12, abs_tol=0.0) or (
            math.isnan(batched) and math.isnan(single)), (where, batched, single)
    else:
        assert batched == single, (where, batched, single)


@pytest.fixture(scope="module")
def draws(base):
    # three of one group; a diverging one (rates of 100 rad/s) in it; one of another group (horizon)
    return [draw(base, 1), draw(base, 2), draw(base, 3), draw(base, 9, scale=100.0), draw(base, 4, t_end=0.2)]


@pytest.fixture(scope="module")
def singles(draws):
    return [simulate_certificate(c, baseline=False).metrics for c in draws]


def test_a_batch_gives_each_draw_its_single_metrics(draws, singles):
    batched = simulate_certificates(draws, baseline=False)
    assert len(batched) == len(draws)
    for a, b in zip(batched, singles):
        assert_same(a, b)
    # what the Monte Carlo campaign reads, and the executions, exactly
    for a, b in zip(batched, singles):
        for name in ("stm", "etm", "ttm"):
            assert a["schemes"][name]["executions"] == b["schemes"][name]["executions"]
    assert singles[3]["diverged"] and not singles[0]["diverged"] and singles[4]["t_end"] == pytest.approx(0.2)


def test_a_diverging_draw_does_not_touch_the_others(base, draws, singles):
    batched = simulate_certificates([draws[3], draws[0]], baseline=False)
    assert batched[0]["diverged_at"] == singles[3]["diverged_at"]
    assert_same(batched[1], singles[0])


def test_with_the_baseline_each_draw_gets_its_own_faetc_run(base):
    short = [draw(base, 5, t_end=0.05), draw(base, 6, t_end=0.05)]
    batched = simulate_certificates(short)
    for a, c in zip(batched, short):
        single = simulate_certificate(c).metrics
        assert "faetc" in a["schemes"]
        assert_same(a, single)


def test_the_horizon_argument_overrides_every_certificate(draws):
    batched = simulate_certificates(draws[:2], t_end=0.05, baseline=False)
    assert_same(batched[1], simulate_certificate(draws[1], t_end=0.05, baseline=False).metrics)
    assert batched[0]["t_end"] == pytest.approx(0.05)


def test_bad_input_is_named(base, draws):
    assert simulate_certificates([], baseline=False) == []
    with pytest.raises(SpecError, match="certificates: expected a sequence"):
        simulate_certificates(draws[0])
    with pytest.raises(SpecError, match=r"certificates\[1\]\.design: expected 'attitude-selftriggered'"):
        simulate_certificates([draws[0], draws[0].replace(design="consensus-asde")])
    with pytest.raises(SpecError, match="baseline"):
        simulate_certificates(draws, baseline="no")


@settings(max_examples=6, deadline=None)
@given(st.lists(st.integers(0, 10_000), min_size=1, max_size=3), st.floats(0.0, 0.5))
def test_any_draws_get_the_executions_of_their_single_runs(base, seeds, scale):
    # the trigger rules are discontinuous: one bit off would move an execution; counts must agree exactly
    certificates = [draw(base, seed, scale=scale, t_end=0.04) for seed in seeds]
    batched = simulate_certificates(certificates, baseline=False)
    for a, c in zip(batched, certificates):
        single = simulate_certificate(c, baseline=False).metrics
        for name in ("stm", "etm", "ttm"):
            assert a["schemes"][name]["executions"] == single["schemes"][name]["executions"]
            assert a["schemes"][name]["final_bipartite_error"] == single["schemes"][name]["final_bipartite_error"]
