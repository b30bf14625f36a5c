"""The xiong2025 step benchmark stays runnable and prints one row per step of each stage (short horizon)."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))
import xiong2025_steps as bench  # noqa: E402


def test_prints_a_row_per_step(monkeypatch, capsys) -> None:
    monkeypatch.setattr(sys, "argv", ["xiong2025_steps.py", "--horizon", "0.05"])
    bench.main()
    lines = capsys.readouterr().out.splitlines()
    stage1 = [line.split() for line in lines[2:2 + len(bench.OBSERVER_STEPS)]]
    assert [float(r[0]) for r in stage1] == list(bench.OBSERVER_STEPS)
    stage2 = [line.split() for line in lines[-len(bench.FOLLOWER_STEPS):]]
    assert [float(r[0]) for r in stage2] == list(bench.FOLLOWER_STEPS)
    assert float(stage2[-1][-1]) == 0.0  # the reference against itself
