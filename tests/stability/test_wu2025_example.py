"""wu2025 §4's graph (stability.wu2025_example): our choice for Figure 1 has what §2.1 and §4 require."""

import numpy as np
import pytest

from stability.errors import GraphError
from stability.network import Network
from stability.wu2025_example import WU2025_FACTIONS, WU2025_NETWORK, check_wu2025_graph, wu2025_sigma_min


def test_factions_balance_and_spanning_tree():
    tau = check_wu2025_graph(WU2025_NETWORK)
    assert tau.tolist() == list(WU2025_FACTIONS)  # N1 = {F1, F3}, N2 = {F2, F4}
    a = WU2025_NETWORK.adjacency
    # cooperative inside a faction, antagonistic across (§2.1), the leader in N1
    for i in range(5):
        for s in range(5):
            if a[i, s] != 0:
                gauge = np.append(tau, 1.0)
                assert a[i, s] * gauge[i] * gauge[s] > 0
    assert WU2025_NETWORK.reachable_followers() == (1, 2, 3, 4)


def test_l_plus_b_is_nonsingular_and_gauge_equivalent_to_an_m_matrix():
    M = WU2025_NETWORK.L11  # L + B with degrees Σ|a_is| + |ı_i|
    T = np.diag(WU2025_FACTIONS)
    unsigned = T @ M @ T
    # τ(L + B)τ has a nonnegative diagonal, nonpositive off-diagonal and is nonsingular: an M-matrix
    assert np.all(np.diag(unsigned) > 0) and np.all(unsigned - np.diag(np.diag(unsigned)) <= 0)
    assert np.all(np.linalg.eigvals(unsigned).real > 0)
    assert wu2025_sigma_min(WU2025_NETWORK) == pytest.approx(np.linalg.svd(M, compute_uv=False).min())
    assert wu2025_sigma_min(WU2025_NETWORK) > 0.5


def test_bad_graphs_are_named():
    unreached = Network.from_edges([[1, 3, 1.0], [2, 1, -1.0]], n_followers=3, n_leaders=1)
    with pytest.raises(GraphError, match="follower 3"):
        check_wu2025_graph(unreached)
    unbalanced = Network.from_edges([[1, 3, 1.0], [2, 1, -1.0], [1, 2, 1.0]], n_followers=2, n_leaders=1)
    with pytest.raises(GraphError):
        check_wu2025_graph(unbalanced)
