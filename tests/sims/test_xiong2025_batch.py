"""The batched DFTO stage of xiong2025 (sims._xiong2025_batch, sims.xiong2025_certificate.simulate_certificates):
draw by draw the single path's metrics, a diverging draw on its own, the DFTO alone as with followers."""

import copy
import json
import math
import tomllib

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from lmi_design.campaign.task import rebase
from lmi_design.designs import consensus_asde
from lmi_design.registry import example_text
from sims._xiong2025_batch import simulate_observers
from sims.xiong2025_certificate import simulate_certificate, simulate_certificates, summary
from sims.xiong2025_loop import ConsensusSetting, simulate_observer
from stability.errors import DimensionError, SpecError

T_END = 0.1  # 2 000 DFTO steps: long enough for the small offsets to converge, short for a test


@pytest.fixture(scope="module")
def config():
    table = tomllib.loads(example_text("consensus-asde", "1a"))
    table["simulation"] = {"dt": 5e-4, "dt_observer": 5e-5}
    return table


@pytest.fixture(scope="module")
def base(config):
    return consensus_asde.design(consensus_asde.ConsensusAsdeSpec.from_dict(config))


def draw(base, config, scale, seed, **simulation):
    """The base certificate rebased (as a campaign draw) onto random initial estimates of size ``scale``."""
    table = copy.deepcopy(config)
    xhat = scale * np.random.default_rng(seed).uniform(-1.0, 1.0, (5, 3))
    table["simulation"] = {**table["simulation"], **simulation, "xhat_initial": xhat.tolist()}
    return rebase(base, "consensus-asde", table)


@pytest.fixture(scope="module")
def draws(base, config):
    # three of one batch (the first converges within T_END), one of another group (followers' step)
    return [draw(base, config, 0.05, 1), draw(base, config, 0.3, 2), draw(base, config, 2.0, 3),
            draw(base, config, 0.05, 4, dt=1e-3)]


@pytest.fixture(scope="module")
def singles(draws):
    return [simulate_certificate(c, t_end=T_END, controllers=()).metrics for c in draws]


def assert_same(batched, single, where="metrics"):
    """Walk the nested metrics: same keys, same types, floats to rtol 1e-9 (equal in practice)."""
    if isinstance(single, dict):
        assert isinstance(batched, dict) and set(batched) == set(single), where
        for key in single:
            assert_same(batched[key], single[key], f"{where}.{key}")
    elif isinstance(single, (list, tuple)):
        assert type(batched) is type(single) and len(batched) == len(single), where
        for k, (a, b) in enumerate(zip(batched, single)):
            assert_same(a, b, f"{where}[{k}]")
    elif isinstance(single, float) and not isinstance(batched, bool):
        assert isinstance(batched, float) and math.isclose(batched, single, rel_tol=1e-9, abs_tol=0.0), where
    else:
        assert batched == single and type(batched) is type(single), where


def test_a_batch_gives_each_draw_its_single_metrics(draws, singles):
    batched = simulate_certificates(draws, t_end=T_END, controllers=())
    assert len(batched) == len(draws)
    for a, b in zip(batched, singles):
        assert_same(a, b)
    assert singles[0]["dfto_convergence_time"] is not None and singles[0]["diverged_at"] is None
    assert singles[3]["dt"] == 1e-3 and batched == singles  # here equal to the bit


def test_a_diverging_draw_stops_alone(base, config, draws, singles):
    # 1e6 in the estimates: RK4's stability bound is passed at once, the run stops after 3 steps
    wild = draw(base, config, 1e6, 5)
    alone = simulate_certificate(wild, t_end=T_END, controllers=()).metrics
    assert alone["diverged_at"] is not None and alone["diverged_at"] < T_END
    batched = simulate_certificates([draws[0], wild, draws[1]], t_end=T_END, controllers=())
    assert_same(batched[1], alone)
    assert_same(batched[0], singles[0])
    assert_same(batched[2], singles[1])


def test_the_dfto_alone_gives_the_numbers_of_a_run_with_followers(draws, tmp_path):
    alone = simulate_certificate(draws[0], t_end=T_END, controllers=(), out_dir=tmp_path)
    full = simulate_certificate(draws[0], t_end=T_END, controllers=["asde"]).metrics
    metrics = alone.metrics
    for key in ("dfto_convergence_time", "dfto_final_error", "bounds", "t_end", "threshold", "diverged_at",
                "scenario", "initial", "dt", "dt_observer"):
        assert metrics[key] == full[key], key
    assert not {"asde", "ftdo_error", "lowest_itae"} & set(metrics)
    assert [row["quantity"] for row in metrics["paper_comparison"]] == [
        "DFTO convergence time [s]", "DFTO time / T_o (Theorem 1 bound)"]
    assert "DFTO convergence" in summary(metrics) and "no controller ran" in summary(metrics)
    assert json.loads((tmp_path / "metrics.json").read_text())["dfto_final_error"] == metrics["dfto_final_error"]
    assert {p.name for p in alone.paths} == {"metrics.json", "trajectories.npz"}


def test_with_controllers_it_is_a_loop_over_simulate_certificate(draws):
    batched = simulate_certificates(draws[:1], t_end=0.02, controllers=["nbcdc"])
    assert_same(batched[0], simulate_certificate(draws[0], t_end=0.02, controllers=["nbcdc"]).metrics)


def test_bad_input_is_named(draws):
    with pytest.raises(SpecError, match="certificates: expected a sequence"):
        simulate_certificates(draws[0], controllers=())
    with pytest.raises(SpecError, match=r"certificates\[1\]\.design: expected"):
        simulate_certificates([draws[0], draws[0].replace(design="bipartite-switching")], controllers=())
    with pytest.raises(SpecError, match="controllers"):
        simulate_certificates(draws, controllers=["asde", "asde"])
    with pytest.raises(SpecError, match="t_end"):
        simulate_certificates(draws, t_end=-1.0, controllers=())
    with pytest.raises(DimensionError, match=r"xhat_initial: expected finite values of shape \(B, 5, 3\)"):
        simulate_observers(ConsensusSetting(), np.full((2, 5, 3), np.nan), dt=1e-3, t_end=0.01)
    with pytest.raises(SpecError, match="record_dt"):
        simulate_observers(ConsensusSetting(), np.zeros((1, 5, 3)), dt=1e-3, t_end=0.01, record_dt=1.5e-3)


_estimates = st.lists(st.lists(st.floats(-3.0, 3.0), min_size=15, max_size=15), min_size=1, max_size=4)


@settings(max_examples=12, deadline=None)
@given(_estimates, st.sampled_from([1, 2]), st.sampled_from(["network", "local"]))
def test_each_draw_of_the_stepper_is_the_engines_run(estimates, scenario, gamma_sum):
    # The paper's gains and a coarse step (cheap); every record, the leader's included, to the bit.
    setting = ConsensusSetting(scenario=scenario, gamma_sum=gamma_sum)
    start = np.array(estimates).reshape(-1, 5, 3)
    batch = simulate_observers(setting, start, dt=5e-4, t_end=0.05, record_dt=5e-3)
    for b, xhat in enumerate(start):
        single = simulate_observer(ConsensusSetting(scenario=scenario, gamma_sum=gamma_sum, xhat_initial=xhat),
                                   dt=5e-4, t_end=0.05, record_dt=5e-3)
        run = batch.run(b)
        assert run.diverged_at == single.diverged_at
        for name in ("t", "x0", "r", "xhat", "u0"):
            np.testing.assert_array_equal(getattr(run, name), getattr(single, name), err_msg=name)
