"""The batched-draws benchmark stays runnable: a row per scenario and batch, every batch the same metrics."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))
import batched_draws as bench  # noqa: E402


def test_prints_a_row_per_scenario_and_batch(monkeypatch, capsys) -> None:
    monkeypatch.setattr(sys, "argv", ["batched_draws.py", "--horizon", "0.02", "--batches", "2", "4"])
    bench.main()
    lines = capsys.readouterr().out.splitlines()
    rows = [line for line in lines[2:] if line.strip()]
    assert len(rows) == 3 * len(bench.SCENARIOS)  # the draw alone, then each batch
    batched = [row.split() for row in rows if not any(name in row for name in bench.SCENARIOS)]
    assert [int(row[0]) for row in batched] == [2, 4] * len(bench.SCENARIOS)
    assert all(row[-1] == "True" for row in batched)  # each draw's metrics those of its own run
