"""Shared fixtures: short kang2025 toy runs for the figure tests (tests/sims/test_bipartite_*plots.py).

Runs are short toys (≤ 1 s of simulated time) or hand-made from them.
"""

import dataclasses
import sys
from pathlib import Path

import numpy as np
import pytest

from sims.bipartite_laws import BipartiteGains, kang2025_leader_input, kang2025_rbf
from sims.bipartite_switching import BipartiteScenario, simulate_bipartite
from stability.network import Network

# bipartite_toys.py (the toy setting of the Lyapunov and metrics tests) sits next to this file.
sys.path.insert(0, str(Path(__file__).resolve().parent))
from bipartite_toys import toy_scenario  # noqa: E402

GAINS = BipartiteGains(alpha=1.0, beta=2.0, a=0.5, b=1.5, kappa=(0.1, 0.1, 0.1, 0.1, 0.01, 0.01), nu=1.0, rho=1.0,
                       sign_gain=0.0)


@pytest.fixture(scope="session")
def planar():
    """simulate_bipartite's doctest loop (one follower, one leader), the same network twice: two switches."""
    net = Network.from_edges([[1, 2, 1.0]], n_followers=1, n_leaders=1)
    s = BipartiteScenario(topologies=(net, net), dwell_time=0.25, gains=GAINS, rbf=kang2025_rbf(),
                          amplitude=np.zeros((1, 2)), frequency=np.zeros((1, 2)), p0=[[1.0, -1.0], [0.0, 0.0]],
                          v0=np.zeros((2, 2)), leader_input=lambda t: np.zeros(2))
    return s, simulate_bipartite(s, dt=0.01, t_end=0.6)


@pytest.fixture(scope="session")
def spatial():
    """Two factions in 3-D: follower 1 cooperative, follower 2 antagonistic, leaders swapped at each switch."""
    nets = tuple(Network.from_edges(edges, n_followers=2, n_leaders=2) for edges in (
        [[1, 3, 1.0], [2, 4, -1.0], [1, 2, -1.0], [2, 1, -1.0]],
        [[1, 4, 1.0], [2, 3, -1.0], [1, 2, -1.0], [2, 1, -1.0]]))
    s = BipartiteScenario(topologies=nets, dwell_time=0.25, gains=GAINS, rbf=kang2025_rbf(),
                          amplitude=np.full((2, 3), 0.5), frequency=np.full((2, 3), 0.5),
                          p0=[[1.0, -1.0, 0.5], [-2.0, 1.0, 0.0], [0.0, 0.0, 0.0], [1.0, 1.0, 1.0]],
                          v0=np.zeros((4, 3)), leader_input=lambda t: kang2025_leader_input(t, 3))
    return s, simulate_bipartite(s, dt=0.005, t_end=0.5, record_every=2)


@pytest.fixture(scope="session")
def many_followers(planar):
    """A hand-made run of twelve followers in two factions of six (one legend entry per faction), with an
    initial control peak; returns ``(run, faction_signs)``."""
    _, run = planar
    T, rng = run.t.size, np.random.default_rng(0)
    followers = lambda: rng.normal(size=(T, 12, 2))  # noqa: E731
    control = followers()
    control[0] *= 1e4
    many = dataclasses.replace(run, p=np.concatenate([followers(), run.p[:, 1:]], axis=1),
                               v=np.concatenate([followers(), run.v[:, 1:]], axis=1), p_error=followers(),
                               v_error=followers(), uncertainty=followers(), estimate=followers(), control=control)
    return many, np.repeat([1.0, -1.0], 6)


@pytest.fixture(scope="session")
def toy():
    """bipartite_toys.toy_scenario() run for 1.5 s (two switches)."""
    s = toy_scenario()
    return s, simulate_bipartite(s, dt=1e-3, t_end=1.5, record_every=10)
