"""The containment benchmark script stays runnable: its graphs meet Assumption 1, its reference agrees
with the engine, and one isolated certification case returns a verified row (small sizes only)."""

import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))
import containment_benchmark as bench  # noqa: E402
from stability.network import Network  # noqa: E402


@pytest.mark.parametrize("followers", [8, 16, 100])
def test_random_graphs_meet_assumption_1(followers) -> None:
    edges = bench.random_edges(followers, 3, seed=followers)
    net = Network.from_edges(edges, n_followers=followers, n_leaders=3)
    assert len(net.reachable_followers()) == followers
    net.check_L11_invertible()


def test_simulation_row_against_the_reference() -> None:
    row = bench.run_simulation(8, 3, t_end=1.0)
    assert row["agents"] == 11 and row["max_error"] < 1e-6


@pytest.mark.slow
def test_isolated_certification_row() -> None:
    row = bench.run_certification("fixed gains", 8, "cvxopt-direct", cap_gb=8.0, timeout=300.0)
    assert row.get("status", "").startswith("VERIFIED"), row
    assert row["peak_rss_mb"] > 0 and np.isfinite(row["total"])


@pytest.mark.slow
def test_scaled_design_row_is_verified() -> None:
    row = bench.run_isolated(bench._design_verify, (16, "scaled"), cap_gb=4.0, timeout=300.0)
    assert row.get("status") == "VERIFIED", row
    assert row["peak_rss_mb"] > 0 and np.isfinite(row["design"]) and np.isfinite(row["verify"])
