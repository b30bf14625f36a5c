"""The kang2025 §4 cases: the switching example converges within T_f,max, the faction switch, 3-D.

Independent references: the structural-balance check and gauge of stability.switching_topologies
(not used to build the cases), the exact hull distances of sims.hull, the certificate's own T_f,max.
"""

import tomllib

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from lmi_design.designs import bipartite_switching as bs
from lmi_design.registry import example_text
from sims.bipartite_certificate import target_hull_distance
from sims.bipartite_switching import simulate_bipartite
from sims.kang2025_cases import (
    KANG2025_P0,
    kang2025_3d_scenario,
    kang2025_faction_switch_scenario,
    kang2025_scenario,
    switch_faction,
)
from stability.errors import SpecError
from stability.network import Network
from stability.switching_topologies import KANG2025_TOPOLOGIES, faction_gauge, load_topologies


def _entry(run, scenario, threshold=0.01):
    worst = target_hull_distance(run, scenario).max(axis=1)
    outside = np.nonzero(worst > threshold)[0]
    if outside.size == 0:
        return float(run.t[0])
    return None if outside[-1] == run.t.size - 1 else float(run.t[outside[-1] + 1])


def test_both_factions_enter_their_hulls_within_the_certified_bound() -> None:
    # The embedded example's certificate states Tf_max(6 s) ≈ 999 s; the followers are measured inside
    # conv(leaders) (C1) and −conv(leaders) (C2) within the first dwell interval and stay there.
    certificate = bs.design(bs.BipartiteSwitchingSpec.from_dict(tomllib.loads(example_text("bipartite-switching"))))
    scenario = kang2025_scenario()
    run = simulate_bipartite(scenario, dt=1e-3, t_end=8.0)
    entry = _entry(run, scenario)
    assert entry is not None and entry < 6.0 < certificate.bounds["Tf_max"]
    signs = scenario.blocks(0)[2]
    assert (signs[:4] == 1).all() and (signs[4:] == -1).all()


@pytest.mark.slow
def test_faction_switch_moves_follower_5_to_the_leaders_hull() -> None:
    scenario = kang2025_faction_switch_scenario()
    before, after = scenario.blocks(0)[2], scenario.blocks(scenario.topology_index(6.0))[2]
    assert before[4] == -1 and after[4] == 1
    assert np.array_equal(np.delete(before, 4), np.delete(after, 4))
    run = simulate_bipartite(scenario, dt=1e-3, t_end=12.0)
    distance = target_hull_distance(run, scenario)[:, 4]
    k = int(round(6.0 / 0.01))
    assert distance[k - 1] < 0.01 < distance[k]  # inside the mirrored hull, then far from its new target
    assert distance[-2] < 0.01  # inside the leaders' hull before the next switch


@settings(max_examples=25, deadline=None)
@given(st.integers(min_value=1, max_value=8), st.integers(min_value=0, max_value=1))
def test_switch_faction_is_a_balanced_gauge_change(follower: int, which: int) -> None:
    net = load_topologies(KANG2025_TOPOLOGIES).networks[which]
    flipped = switch_faction(net, follower)
    gauge, new_gauge = faction_gauge(net), faction_gauge(flipped)
    expected = gauge.copy()
    expected[follower - 1] *= -1
    assert np.array_equal(new_gauge, expected)
    assert np.array_equal(switch_faction(flipped, follower).adjacency, net.adjacency)
    assert np.array_equal(np.abs(flipped.adjacency), np.abs(net.adjacency))


def test_switch_faction_names_a_bad_follower() -> None:
    net = Network.from_edges([[1, 2, 1.0]], n_followers=1, n_leaders=1)
    with pytest.raises(SpecError, match="^follower"):
        switch_faction(net, 2)


def test_three_dimensional_case() -> None:
    scenario = kang2025_3d_scenario()
    assert scenario.p0.shape == (16, 3) and scenario.n == 3
    corners = {tuple(row) for row in scenario.p0[8:]}
    assert corners == {(x, y, z) for x in (0.0, 6.0) for y in (0.0, 6.0) for z in (0.0, 6.0)}
    assert np.abs(scenario.p0[:8]).max() <= 5.0
    for k in range(2):
        assert list(faction_gauge(scenario.topologies[k])[:8]) == [1.0] * 4 + [-1.0] * 4
    run = simulate_bipartite(scenario, dt=1e-3, t_end=6.0)
    entry = _entry(run, scenario)
    assert entry is not None and entry < 6.0


def test_paper_initial_states_and_fixed_topology() -> None:
    scenario = kang2025_scenario(fixed=True, controller="conventional")
    assert scenario.p0.tolist() == [list(row) for row in KANG2025_P0]
    assert scenario.schedule == (0,)
    with pytest.raises(SpecError, match="^controller"):
        kang2025_scenario(controller="lqr")
    with pytest.raises(SpecError, match="^intervals"):
        kang2025_faction_switch_scenario(intervals=1)
