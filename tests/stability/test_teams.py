"""Test-team generators (stability/teams.py): every shape reaches every follower from a leader."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from stability.errors import SpecError
from stability.teams import TEAM_SHAPES, grid_team, line_team, random_team, ring_team, star_team, team_edges, team_network


def _reached(network) -> bool:
    # independent of Network.check_leader_reachability: a breadth-first search over "hears" edges
    M, a = network.n_followers, network.adjacency
    seen = set(range(M, network.n_agents))
    frontier = list(seen)
    while frontier:
        sender = frontier.pop()
        for receiver in np.nonzero(a[:, sender])[0].tolist():
            if receiver not in seen:
                seen.add(receiver)
                frontier.append(receiver)
    return all(k in seen for k in range(M))


@settings(max_examples=40, deadline=None, database=None)
@given(st.sampled_from(TEAM_SHAPES), st.integers(1, 40), st.integers(1, 5), st.booleans(), st.integers(0, 999))
def test_every_shape_reaches_every_follower(shape: str, M: int, leaders: int, both: bool, seed: int) -> None:
    leaders = min(leaders, M)
    options = {"seed": seed} if shape == "random" else {"bidirectional": both}
    if shape == "grid":
        options["columns"] = next(c for c in (4, 3, 2, 1) if M % c == 0)
    network = team_network(shape, M, n_leaders=leaders, **options)
    assert (network.n_followers, network.n_leaders) == (M, leaders)
    assert _reached(network)
    assert np.all(network.adjacency[M:] == 0)  # leaders hear no one
    assert np.all(network.adjacency >= 0)
    assert np.all(np.linalg.eigvals(network.L11).real > 0)  # L11 is a nonsingular M-matrix


def test_shapes_by_hand() -> None:
    assert team_edges("ring", 3) == [[1, 3, 1.0], [1, 4, 1.0], [2, 1, 1.0], [3, 2, 1.0]]
    assert team_edges("star", 3, n_leaders=2, weight=2.0) == [[1, 4, 2.0], [2, 1, 2.0], [2, 5, 2.0], [3, 1, 2.0]]
    assert team_edges("line", 2, bidirectional=True) == [[1, 2, 1.0], [1, 3, 1.0], [2, 1, 1.0]]
    assert grid_team(2, 2).adjacency[3, :4].tolist() == [0.0, 1.0, 1.0, 0.0]  # the corner hears left and up
    assert ring_team(4, pinned=[2]).adjacency[2, 4] == 1.0
    assert line_team(3).n_agents == star_team(3).n_agents == 4


def test_random_teams_are_reproducible_and_differ_by_seed() -> None:
    assert random_team(20, n_leaders=3, seed=7) == random_team(20, n_leaders=3, seed=7)
    assert random_team(20, n_leaders=3, seed=7) != random_team(20, n_leaders=3, seed=8)
    edges = team_edges("random", 10, n_leaders=2, seed=1, extra_edges=5, leader_links=2)
    assert sum(1 for r, s, _ in edges if s <= 10) == 10 + 5 and sum(1 for r, s, _ in edges if s > 10) == 4


@pytest.mark.parametrize("call, field", [
    (lambda: team_edges("torus", 3), "shape"),
    (lambda: team_edges("ring", 0), "n_followers"),
    (lambda: team_edges("ring", 3, n_leaders=True), "n_leaders"),
    (lambda: team_edges("ring", 3, weight=-1.0), "weight"),
    (lambda: team_edges("grid", 6), "columns"),
    (lambda: team_edges("grid", 6, columns=4), "columns"),
    (lambda: team_edges("ring", 3, n_leaders=2, pinned=[0]), "pinned"),
    (lambda: team_edges("ring", 3, pinned=[3]), "pinned[0]"),
    (lambda: team_edges("random", 3, leader_links=4), "leader_links"),
    (lambda: team_edges("random", 3, bidirectional=True), "shape"),
])
def test_bad_arguments_name_the_argument(call, field: str) -> None:
    with pytest.raises(SpecError) as info:
        call()
    assert info.value.field == field
