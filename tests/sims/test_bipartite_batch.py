"""The batched kang2025 runs (sims._bipartite_batch, sims.bipartite_certificate.simulate_certificates):
draw by draw the single run's metrics and records, a diverging draw on its own, groups by the grid."""

import tomllib

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from lmi_design.designs import bipartite_switching as bs
from lmi_design.registry import example_text
from sims._bipartite_batch import integrate
from sims.bipartite_certificate import scenario_from_certificate, simulate_certificate, simulate_certificates
from sims.bipartite_switching import simulate_bipartite
from sims.engine import SimulationOptions
from sims.kang2025_cases import KANG2025_P0
from stability.errors import SpecError

T_END = 0.3


@pytest.fixture(scope="module")
def certificate():
    return bs.design(bs.BipartiteSwitchingSpec.from_dict(tomllib.loads(example_text("bipartite-switching"))))


def moved(certificate, offset, **simulation):
    """The certificate with every initial position moved by ``offset`` (a campaign draw, mode ``add``)."""
    p0 = (np.array(KANG2025_P0, dtype=float) + offset).tolist()
    return certificate.replace(problem={**certificate.problem, "simulation": {"p0": p0, **simulation}})


@pytest.fixture(scope="module")
def draws(certificate):
    rng = np.random.default_rng(7)
    shape = np.shape(KANG2025_P0)
    return [moved(certificate, rng.uniform(-1, 1, shape)) for _ in range(3)] + [
        moved(certificate, 1e13),                                   # past the divergence threshold at once
        moved(certificate, rng.uniform(-1, 1, shape), dt=2.5e-4)]   # another step: another group


@pytest.fixture(scope="module")
def singles(draws):
    return [simulate_certificate(c, t_end=T_END, comparisons=False).metrics for c in draws]


def test_a_batch_gives_each_draw_its_single_metrics(draws, singles):
    batched = simulate_certificates(draws, t_end=T_END, comparisons=False)
    assert batched == singles  # to the bit: each draw's rows and inverses are computed apart
    assert singles[3]["diverged"] and not singles[0]["diverged"] and singles[4]["dt"] == 2.5e-4


def test_a_diverging_draw_does_not_touch_the_others(draws, singles):
    batched = simulate_certificates([draws[3], draws[1]], t_end=T_END, comparisons=False)
    assert batched == [singles[3], singles[1]]


def test_with_comparisons_it_is_a_loop_over_simulate_certificate(draws):
    assert simulate_certificates(draws[:1], t_end=0.05) == [simulate_certificate(draws[0], t_end=0.05).metrics]


def test_bad_input_is_named(draws):
    assert simulate_certificates([], comparisons=False) == []
    with pytest.raises(SpecError, match="certificates: expected a sequence"):
        simulate_certificates(draws[0], comparisons=False)
    with pytest.raises(SpecError, match=r"^certificates\[1\]\.dt: expected dt dividing"):
        simulate_certificates([draws[0], moved(draws[0], 0.0, dt=7e-4)], comparisons=False)
    with pytest.raises(SpecError, match=r"^certificates\[0\]\.design: expected"):
        simulate_certificates([draws[0].replace(design="consensus-asde")], comparisons=False)


@settings(max_examples=8, deadline=None)
@given(st.lists(st.floats(-2.0, 2.0), min_size=1, max_size=3), st.sampled_from([1, 5]))
def test_each_draw_of_the_stepper_is_the_engines_run(certificate, offsets, every):
    # every record, the weights' included, to the bit against the engine's own ROS2 run
    scenario, _ = scenario_from_certificate(certificate)
    singles = [simulate_bipartite(scenario_from_certificate(moved(certificate, o))[0], dt=5e-4, t_end=0.05,
                                  record_every=every) for o in offsets]
    initial = np.stack([run.trajectory.x[0] for run in singles])
    options = SimulationOptions(dt=5e-4, t_end=0.05, record_every=every, method="ros2")
    for single, trajectory in zip(singles, integrate(scenario, initial, options)):
        np.testing.assert_array_equal(trajectory.t, single.trajectory.t)
        np.testing.assert_array_equal(trajectory.x, single.trajectory.x)
        assert trajectory.diverged == single.trajectory.diverged
