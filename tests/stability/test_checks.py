"""The strict readers of stability._checks and the network's size and weight limits (issue 19: F5, F13, F17).

A spec reads every matrix and vector through :func:`stability._checks.real_array`: what numpy would
coerce (``false`` → 0, ``"0"`` → 0) or reshape is refused, naming the exact entry, and a size past a
limit is refused before any entry is read or anything that grows with it is allocated.
"""

from __future__ import annotations

import time
import tracemalloc
from fractions import Fraction

import numpy as np
import pytest

from stability._checks import grid_steps, real_array, real_table, shown
from stability.errors import DimensionError, LimitError, SpecError
from stability.limits import using
from stability.network import WEIGHT_LIMIT, Network
from stability.switching_topologies import load_topologies


# ---------------------------------------------------------------------------
# real_array: every kind of bad entry, named
# ---------------------------------------------------------------------------

@pytest.mark.parametrize(("entry", "got"), [
    (False, "false"), (True, "true"), ("0", '"0"'), ("1.5", '"1.5"'), (None, "null"), ({"a": 1}, "a table"),
    (np.True_, "true"), (1 + 0j, "(1+0j)"),
])
def test_a_non_number_entry_is_named_with_what_the_input_spelled(entry, got) -> None:
    with pytest.raises(SpecError) as info:
        real_array([[-2.0, entry], [0.0, -0.9]], "system.A", (None, None), square=True)
    assert str(info.value) == f"system.A[0][1]: expected a number, got {got}"


@pytest.mark.parametrize("entry", [float("nan"), float("inf"), -float("inf")])
def test_a_non_finite_entry_is_named(entry) -> None:
    with pytest.raises(SpecError, match=r"^system\.A\[1\]\[0\]: expected a finite number, got -?(nan|inf)$"):
        real_array([[1.0, 0.0], [entry, 1.0]], "system.A", (2, 2))


def test_an_exact_number_beyond_float64_is_named() -> None:
    with pytest.raises(SpecError, match=r"^v\[0\]: expected a finite number, got .*beyond float64"):
        real_array([10**400], "v", (1,))


@pytest.mark.parametrize(("value", "shape", "message", "error"), [
    ([[6.0, 3.0, 1.0], [4.0, 8.0]], (2, 2), "simulation.x0[0]: expected 2 numbers, got 3", DimensionError),
    ([[6.0, 3.0], [4.0]], (2, None), "simulation.x0[1]: expected 2 numbers, got 1", DimensionError),
    ([[6.0, 3.0]], (2, 2), "simulation.x0: expected 2 rows, got 1", DimensionError),
    ([1.0, 2.0], (None, None), "simulation.x0: expected a matrix (a list of rows of numbers), got a flat list of 2 "
                               "values", SpecError),
    (3.0, (None, None), "simulation.x0: expected a matrix (a list of rows of numbers), got 3.0", SpecError),
    ("[[1, 2]]", (None, None), 'simulation.x0: expected a matrix (a list of rows of numbers), got "[[1, 2]]"',
     SpecError),
    ([[1.0, [2.0]]], (1, 2), "simulation.x0[0][1]: expected a number, not a list (one level of nesting too many), "
                             "got a list of 1 item", SpecError),
    ([[[1.0]]], (1,), "simulation.x0[0]: expected a number, not a list (one level of nesting too many), got a list "
                      "of 1 item", SpecError),
])
def test_wrong_shapes_say_expected_and_actual(value, shape, message, error) -> None:
    with pytest.raises(error) as info:
        real_array(value, "simulation.x0", shape)
    assert str(info.value) == message


def test_square_matrices() -> None:
    assert real_array([[1, 2], [3, 4]], "A", (None, None), square=True).shape == (2, 2)
    with pytest.raises(DimensionError, match=r"^A\[0\]: expected 1 number \(a square matrix: one per row\), got 2$"):
        real_array([[1.0, 0.0]], "A", (None, None), square=True)


def test_accepted_values_are_fresh_float64() -> None:
    out = real_array([[1, Fraction(1, 2)], [np.float32(0.25), -0.0]], "A", (2, 2))
    assert out.dtype == np.float64 and out.tolist() == [[1.0, 0.5], [0.25, 0.0]]
    assert str(out[1, 1]) == "0.0"  # -0.0 normalised
    source = np.eye(2)
    copy = real_array(source, "A", (2, 2))
    copy[0, 0] = 5.0
    assert source[0, 0] == 1.0


def test_numpy_arrays_are_checked_whole() -> None:
    with pytest.raises(SpecError, match=r"^A\[0\]\[1\]: expected a finite number, got nan$"):
        real_array(np.array([[1.0, np.nan]]), "A", (1, 2))
    with pytest.raises(SpecError, match=r"^A\[0\]\[0\]: expected a number, got true$"):
        real_array(np.array([[True]]), "A", (1, 1))
    with pytest.raises(DimensionError, match=r"^A: expected shape \(3, ·\), got \(2, 2\)$"):
        real_array(np.eye(2), "A", (3, None))


def test_a_size_past_its_limit_is_refused_before_any_entry_is_read() -> None:
    # 10**6 rows of the same bad row: the limit answers first, without looking at an entry
    rows = [[None]] * 10**6
    started = time.perf_counter()
    with pytest.raises(LimitError) as info:
        real_array(rows, "system.A", (None, None), square=True, limit=("max_states", "states"))
    assert time.perf_counter() - started < 0.5
    assert str(info.value) == "system.A: states 1000000 exceeds the limit of 64 (--max-states to raise it)"
    with using(max_states=2):
        with pytest.raises(LimitError, match=r"system\.A: states 3 exceeds the limit of 2"):
            real_array(np.eye(3), "system.A", (None, None), square=True, limit=("max_states", "states"))


def test_real_table_is_strict_too() -> None:
    assert real_table([[0, 1], [1, 0]], "graph.adjacency", (2, 2)) == ((0.0, 1.0), (1.0, 0.0))
    with pytest.raises(SpecError, match=r'^graph\.adjacency\[1\]\[0\]: expected a number, got "1"$'):
        real_table([[0, 1], ["1", 0]], "graph.adjacency", (2, 2))


def test_shown() -> None:
    assert [shown(v) for v in (False, "0", None, 1e308, 0.5, [1], "x" * 50)] == [
        "false", '"0"', "null", "1e+308", "0.5", "a list of 1 item", '"' + "x" * 40 + '…"']


def test_grid_steps() -> None:
    assert grid_steps(20.0, 0.001, "simulation.t_end") == 20000
    assert grid_steps(1.0, 0.3, "simulation.t_end") == 4
    with pytest.raises(LimitError, match=r"^simulation\.t_end: steps 1e\+102 exceeds the limit of 10000000 "
                                         r"\(--max-points to raise it\)$"):
        grid_steps(1e99, 0.001, "simulation.t_end", "steps")
    with pytest.raises(LimitError, match="inf exceeds"):
        grid_steps(1e308, 1e-3, "simulation.t_end")


# ---------------------------------------------------------------------------
# Networks: agents limited before allocation, weights and degrees bounded (F5, F17)
# ---------------------------------------------------------------------------

def test_a_billion_followers_is_refused_before_the_adjacency_is_allocated() -> None:
    tracemalloc.start()
    started = time.perf_counter()
    try:
        with pytest.raises(LimitError) as info:
            Network.from_edges([[1, 2, 1.0]], n_followers=10**9, n_leaders=4)
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert time.perf_counter() - started < 0.5 and peak < 1_000_000
    assert info.value.limit == "max_agents" and "1000000004 exceeds the limit of 200 (--max-agents" in str(info.value)


def test_the_agent_limit_can_be_raised() -> None:
    edges = [[1, 202, 1.0]]
    with pytest.raises(LimitError):
        Network.from_edges(edges, n_followers=201, n_leaders=1)
    with using(max_agents=300):
        assert Network.from_edges(edges, n_followers=201, n_leaders=1).n_agents == 202


@pytest.mark.parametrize("weight", [1e308, -1e308, 2 * WEIGHT_LIMIT])
def test_a_huge_weight_names_the_edge(weight) -> None:
    with pytest.raises(SpecError) as info:
        Network.from_edges([[1, 2, weight], [2, 1, weight], [1, 3, 1.0]], n_followers=2, n_leaders=1)
    assert info.value.field == "edges[0]"
    assert f"weight {weight:g} is too large" in str(info.value)


def test_a_degree_past_the_limit_names_the_agent() -> None:
    w = 0.6 * WEIGHT_LIMIT  # each weight allowed, their sum at follower 1 not
    with pytest.raises(SpecError, match=r"^edges: follower 1 has degree Σ\|a_ij\| = 1\.2e\+100, too large"):
        Network.from_edges([[1, 2, w], [1, 3, w], [2, 3, 1.0]], n_followers=2, n_leaders=1)


def test_an_adjacency_with_a_huge_entry_is_named() -> None:
    with pytest.raises(SpecError, match=r"^adjacency: weight a\[1\]\[2\] = 1e\+200 \(follower 1 receiving from "
                                        r"leader 1 \(agent 2\)\) is too large"):
        Network([[0, 1e200], [0, 0]], n_followers=1, n_leaders=1)


def test_an_adjacency_of_booleans_or_strings_is_refused() -> None:
    with pytest.raises(SpecError, match=r"^adjacency\[0\]\[1\]: expected a number, got true$"):
        Network.from_adjacency([[0, True], [0, 0]], n_followers=1)
    with pytest.raises(SpecError, match=r'^adjacency\[0\]\[1\]: expected a number, got "1"$'):
        Network.from_adjacency(np.array([[0, "1"], [0, 0]], dtype=object), n_followers=1)


def test_topologies_bound_agents_and_topologies_before_building_any() -> None:
    one = {"edges": [[1, 2, 1.0]]}
    with pytest.raises(LimitError, match=r"^followers: agents \(followers \+ leaders\) 1000000004 exceeds"):
        load_topologies({"followers": 10**9, "leaders": 4, "topology": [one]})
    with pytest.raises(LimitError, match=r"^topology: topologies 65 exceeds the limit of 64 \(--max-topologies"):
        load_topologies({"followers": 1, "leaders": 1, "topology": [one] * 65})
    with pytest.raises(SpecError, match=r"^topology\[0\]\.edges\[0\]: weight 1e\+308 is too large"):
        load_topologies({"followers": 2, "leaders": 1,
                         "topology": [{"edges": [[1, 2, 1e308], [2, 1, 1e308], [1, 3, 1.0], [2, 3, 1.0]]}]})


def test_topology_text_goes_through_the_bounded_reader() -> None:
    deep = "followers = 1\nleaders = 1\nx = " + "[" * 100 + "]" * 100 + "\n"
    with pytest.raises(SpecError, match=r"^toml: .*nesting depth"):
        load_topologies(deep)
