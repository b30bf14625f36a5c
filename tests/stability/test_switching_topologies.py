"""Tests of stability.switching_topologies (kang2025 §2.2, §4, Assumptions 1–2, Lemma 2).

The example of §4 is checked against its description (factions, one leader per
follower, undirected follower links, Lemma 1 signs, row-stochastic hull
weights); the loader and every graph check are checked to refuse bad input
with a message naming the field, the follower pair, the cycle or the leaders.
"""

from __future__ import annotations

import numpy as np
import pytest

from stability.errors import DimensionError, GraphError, SpecError
from stability.network import Network
from stability.switching_topologies import (
    KANG2025_TOPOLOGIES,
    SwitchingTopologies,
    load_topologies,
)


# ---------------------------------------------------------------------------
# topologies: the example, the loader, the graph checks
# ---------------------------------------------------------------------------

def test_example_fits_the_description_of_section_4():
    top = load_topologies(KANG2025_TOPOLOGIES)
    assert (top.n_followers, top.n_leaders) == (8, 4)
    assert top.factions == ((1, 2, 3, 4), (5, 6, 7, 8))
    for net, L in zip(top.networks, top.laplacians):
        a = net.adjacency
        np.testing.assert_array_equal(a[:8, :8], a[:8, :8].T)            # undirected follower links
        assert net.reachable_followers() == tuple(range(1, 9))
        assert (a[:8, 8:] != 0).sum(axis=1).tolist() == [1] * 8           # each hears one leader
        y = np.concatenate([top.gauge, np.ones(4)])
        assert (y[:, None] * a * y[None, :] >= 0).all()                   # Lemma 1 signs
        np.testing.assert_array_equal(L, net.L11)
        assert np.linalg.eigvalsh(L)[0] > 0
    for w in top.containment_weights():
        assert (w >= 0).all()
        np.testing.assert_allclose(w.sum(axis=1), 1.0)


def test_signed_follower_laplacian_degrees_count_leaders():
    # follower 1: hears leader 3 (+2) and follower 2 (-1): L11 = 3, L12 = +1
    net = Network.from_edges([[1, 3, 2.0], [1, 2, -1.0], [2, 1, -1.0]], n_followers=2, n_leaders=1)
    np.testing.assert_array_equal(SwitchingTopologies([net]).laplacians[0], [[3.0, 1.0], [1.0, 1.0]])


def test_roundtrip_and_names():
    top = load_topologies(KANG2025_TOPOLOGIES)
    again = load_topologies(top.to_dict())
    assert again.names == top.names
    for x, y in zip(again.networks, top.networks):
        assert x == y
    unnamed = load_topologies({"followers": 1, "leaders": 1, "topology": [{"edges": [[1, 2, 1.0]]}]})
    assert unnamed.names == ("sigma1",)


@pytest.mark.parametrize(("data", "error", "pattern"), [
    ("followers = [", SpecError, r"^toml: invalid TOML"),  # the bounded reader stability.limits.parse_toml
    ({"followers": 1, "leaders": 1, "topology": [], "extra": 1}, SpecError, r"^extra: unknown key"),
    ({"followers": 1, "topology": [{"edges": []}]}, SpecError, r"^leaders: missing"),
    ({"followers": 0, "leaders": 1, "topology": [{"edges": []}]}, SpecError,
     r"^followers: expected an integer >= 1, got 0"),
    ({"followers": 1, "leaders": 1, "topology": []}, SpecError, r"^topology: expected a non-empty"),
    ({"followers": 1, "leaders": 1, "topology": [{"edge": []}]}, SpecError,
     r"^topology\[0\]\.edge: unknown key"),
    ({"followers": 1, "leaders": 1, "topology": [{"name": "x"}]}, SpecError,
     r"^topology\[0\]\.edges: missing"),
    ({"followers": 1, "leaders": 1, "topology": [{"edges": [[1, 2, 1.0]]}, {"edges": [[1, 3, 1.0]]}]},
     SpecError, r"^topology\[1\]\.edges\[0\]: sender: expected an agent id in 1\.\.2, got 3"),
    ({"followers": 1, "leaders": 1, "topology": [{"edges": [[2, 1, 1.0]]}]}, GraphError,
     r"^topology\[0\]\.edges\[0\].*leaders receive from nobody"),
    ({"followers": 1, "leaders": 1, "topology": [{"edges": [[1, 2, 1.0]], "name": 3}]}, SpecError,
     r"^topology\[0\]\.name: expected a non-empty string"),
])
def test_loader_errors_name_the_field(data, error, pattern):
    with pytest.raises(error, match=pattern):
        load_topologies(data)


def toml(edges_per_topology: list[list[list[float]]], followers: int = 3, leaders: int = 1) -> dict:
    return {"followers": followers, "leaders": leaders,
            "topology": [{"edges": e} for e in edges_per_topology]}


def test_asymmetric_follower_pair_is_named():
    data = toml([[[1, 4, 1.0], [2, 1, 1.0], [1, 2, 1.0], [3, 2, 1.0], [2, 3, 0.5]]])
    with pytest.raises(GraphError, match=r"topology 1 \(sigma1\): the follower links must be "
                       r"undirected.*follower 2 hears follower 3 with weight 0\.5 but follower 3 "
                       r"hears follower 2 with weight 1\.0"):
        load_topologies(data)
    one_way = toml([[[1, 4, 1.0], [2, 1, 1.0], [3, 2, 1.0], [2, 3, 1.0]]])
    with pytest.raises(GraphError, match=r"follower 1 hears follower 2 with weight 0\.0 but "
                       r"follower 2 hears follower 1 with weight 1\.0"):
        load_topologies(one_way)


def test_unbalanced_graph_names_a_negative_cycle():
    tri = [[1, 4, 1.0], [1, 2, 1.0], [2, 1, 1.0], [2, 3, 1.0], [3, 2, 1.0], [1, 3, -1.0], [3, 1, -1.0]]
    with pytest.raises(GraphError, match=r"not structurally balanced.*cycle follower \d → "
                       r"follower \d → follower \d → follower \d has an odd number"):
        load_topologies(toml([tri]))


def test_unreachable_follower_is_named():
    data = toml([[[1, 4, 1.0], [2, 1, 1.0], [1, 2, 1.0]]])
    with pytest.raises(GraphError, match=r"topology 1 \(sigma1\) \(kang2025 Assumption 2\): "
                       r"follower 3 is not reachable"):
        load_topologies(data)


def test_leaders_in_opposite_camps_are_refused():
    data = toml([[[1, 2, 1.0], [1, 3, -1.0]]], followers=1, leaders=2)
    with pytest.raises(GraphError, match=r"leader 1 \(agent 2\) and leader 2 \(agent 3\) end up in "
                       r"opposite camps"):
        load_topologies(data)


def test_section_2_2_follower_5_contradicts_section_4_factions():
    """kang2025 §2.2: F5 hears L3 with a > 0, cooperates with F4, competes with F6.

    By Lemma 1 that puts F5 with the leaders and F4 (faction C(1)), F6 in C(2) — while
    §4 puts followers 5–8 in C(2).  A topology with the §2.2 links switched with one
    obeying §4 violates Assumption 1, and the error names follower 5.
    """
    text = KANG2025_TOPOLOGIES
    top = load_topologies(text)
    edges = [e for e in top.to_dict()["topology"][0]["edges"] if 5 not in e[:2]]
    section22 = edges + [[5, 11, 1.0], [5, 4, 1.0], [4, 5, 1.0], [5, 6, -1.0], [6, 5, -1.0]]
    alone = load_topologies({"followers": 8, "leaders": 4, "topology": [{"edges": section22}]})
    assert alone.factions == ((1, 2, 3, 4, 5), (6, 7, 8))
    mixed = {"followers": 8, "leaders": 4,
             "topology": [{"edges": section22}, top.to_dict()["topology"][1]]}
    with pytest.raises(GraphError, match=r"^follower 5 is in faction C\(1\) \(cooperative with the "
                       r"leaders, Y = \+1\) in topology 1 \(sigma1\) but in C\(2\) .* in topology 2 "
                       r"\(sigma2\); kang2025 Assumption 1"):
        load_topologies(mixed)


def test_topology_counts_must_agree():
    a = Network.from_edges([[1, 2, 1.0]], n_followers=1, n_leaders=1)
    b = Network.from_edges([[1, 2, 1.0]], n_followers=1, n_leaders=2)
    with pytest.raises(DimensionError, match=r"networks\[1\]: expected 1 followers and 1 leaders"):
        SwitchingTopologies([a, b])
    with pytest.raises(SpecError, match="names: expected distinct names"):
        SwitchingTopologies([a, a], names=("x", "x"))
