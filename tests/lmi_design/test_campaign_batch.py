"""Tests of batched campaign tasks: ``[campaign] batch``, ``--batch`` and :func:`run_points`.

Independent references: the same points run one by one (:func:`run_point`, ``batch = 1``); a stand-in
scenario module that records how it was called, so that the batched call, its fallback and the
isolation of one point's trouble are observed directly.
"""

from __future__ import annotations

import csv
import json
import os
import types
from pathlib import Path

import pytest

from lmi_design.campaign import CampaignSpec, expand_points, run_campaign, run_point, run_points
from lmi_design.campaign import task as task_module
from lmi_design.campaign.runner import campaign_digest
from lmi_design.cli import main
from lmi_design.registry import example_text
from stability.errors import SpecError

# delay-stability designs in about 0.1 s: h = 8 is refused, the others are certified
DELAY_GRID = {"campaign": {"name": "delay-grid", "design": "delay-stability", "run": "design",
                           "outputs": ["bounds.certified_delay[0]"]},
              "grid": [{"key": "system.h", "values": [1.0, 2.0, 3.0, 4.0, 5.0, 8.0, 0.5]}]}
# a certificate records when and how long its solver ran, so its digest differs from run to run
_NOT_COMPARED = {"worker", "design_s", "verify_s", "simulate_s", "total_s", "certificate_digest", "certificate"}


def _rows(folder: Path) -> list[dict]:
    with open(folder / "results.csv", newline="") as handle:
        rows = [{k: v for k, v in row.items() if k not in _NOT_COMPARED} for row in csv.DictReader(handle)]
    for row in rows:  # the values' timings are not compared either
        row["values"] = json.loads(row["values"])
    return sorted(rows, key=lambda r: int(r["point"]))


@pytest.mark.parametrize("batch", [0, -1, True, 2.5, "4"])
def test_batch_must_be_a_positive_integer(batch):
    with pytest.raises(SpecError, match=r"^campaign\.batch.*points per task"):
        CampaignSpec.from_dict({"campaign": {"design": "delay-stability", "batch": batch}})


def test_cli_bad_batch_exits_2_and_writes_nothing(tmp_path, capsys):
    path = tmp_path / "c.toml"
    path.write_text('[campaign]\ndesign = "delay-stability"\n', encoding="utf-8")
    out = tmp_path / "out"
    assert main(["sweep", str(path), "--out", str(out), "--batch", "0", "--quiet"]) == 2
    assert "--batch" in capsys.readouterr().err and not out.exists()


def test_batch_is_in_neither_digest():
    one = CampaignSpec.from_dict(DELAY_GRID)
    many = CampaignSpec.from_dict({**DELAY_GRID, "campaign": {**DELAY_GRID["campaign"], "batch": 3}})
    assert many.batch == 3 and campaign_digest(one) == campaign_digest(many)
    assert [p.digest for p in expand_points(one)] == [p.digest for p in expand_points(many)]


def test_run_points_gives_what_run_point_gives_one_by_one():
    points = list(expand_points(CampaignSpec.from_dict(DELAY_GRID)))
    together, alone = run_points(points), [run_point(p) for p in points]
    assert [(r.index, r.digest, r.status, r.reason, r.values) for r in together] == \
           [(r.index, r.digest, r.status, r.reason, r.values) for r in alone]
    assert [r.status for r in together] == ["ok"] * 5 + ["infeasible", "ok"]
    for result in together:  # a point's timings are its own stages, not the batch's
        assert result.timings["total_s"] == pytest.approx(
            result.timings["design_s"] + result.timings["verify_s"] + result.timings["simulate_s"])


class _Scenario:
    """A stand-in scenario module: metrics from the certificate's ``Ad`` scale; records its calls."""

    def __init__(self, *, batched: bool = True, batch_fails: bool = False, bad_scale: float | None = None,
                 short: bool = False) -> None:
        self.calls: list[tuple[str, int]] = []
        self.bad_scale, self.batch_fails, self.short = bad_scale, batch_fails, short
        if batched:
            self.simulate_certificates = self._simulate_certificates

    def _metrics(self, certificate) -> dict:
        scale = round(-certificate.problem["system"]["Ad"][0][0][0], 6)  # the base has Ad_1[0, 0] = −1
        if scale == self.bad_scale:
            raise FloatingPointError(f"overflow at scale {scale}")
        return {"peak": 10.0 * scale, "diverged": scale < 0.975}

    def simulate_certificate(self, certificate, *, out_dir=None, t_end=None):
        self.calls.append(("alone", 1))
        return types.SimpleNamespace(metrics=self._metrics(certificate))

    def _simulate_certificates(self, certificates, *, t_end=None):
        self.calls.append(("together", len(certificates)))
        if self.batch_fails:
            raise RuntimeError("one draw broke the batch")
        metrics = [self._metrics(c) for c in certificates]
        return metrics[:-1] if self.short else metrics


def _once_points(tmp_path: Path) -> list:
    (tmp_path / "h4.toml").write_text(example_text("delay-stability"), encoding="utf-8")
    spec = CampaignSpec.from_dict({"campaign": {"design": "delay-stability", "base": "h4.toml", "run": "simulate",
                                                "design_once": True, "batch": 5},
                                   "grid": [{"key": "system.Ad", "mode": "scale",
                                             "values": [1.0, 0.99, 3.0, 0.98, 0.97]}],
                                   "simulate": {"t_end": 2.0}}, folder=tmp_path)
    return list(expand_points(spec))


@pytest.fixture
def once(tmp_path):
    """The points of a design-once campaign over h and the base certificate (h = 4)."""
    import tomllib

    from lmi_design.pipeline import design_config

    points = _once_points(tmp_path)
    return points, design_config("delay-stability", tomllib.loads((tmp_path / "h4.toml").read_text())).certificate


def test_verified_points_are_simulated_in_one_call(once, monkeypatch):
    points, base = once
    scenario = _Scenario()
    monkeypatch.setattr(task_module, "_simulator", lambda point: scenario)
    results = run_points(points, base)
    # Ad scaled by 3 is refused by verification (the gains are the base's), so it is not simulated
    assert [r.status for r in results] == ["ok", "ok", "not_verified", "ok", "diverged"]
    assert scenario.calls == [("together", 4)]
    assert [r.values.get("metrics.peak") for r in results] == [10.0, 9.9, None, 9.8, 9.7]
    shares = {r.timings["simulate_s"] for r in results if r.status != "not_verified"}
    assert len(shares) == 1  # the call's time shared equally


@pytest.mark.parametrize("trouble", ["batch_fails", "short"])
def test_a_failing_batch_falls_back_to_each_point_alone(once, monkeypatch, trouble):
    points, base = once
    scenario = _Scenario(bad_scale=0.99, **{trouble: True})
    monkeypatch.setattr(task_module, "_simulator", lambda point: scenario)
    results = run_points(points, base)
    if trouble == "short":  # the bad draw raises inside the batch too: the batch is refused as a whole
        assert scenario.calls[0] == ("together", 4)
    assert scenario.calls[1:] == [("alone", 1)] * 4
    assert [r.status for r in results] == ["ok", "failed", "not_verified", "ok", "diverged"]
    assert "FloatingPointError: overflow at scale 0.99" in results[1].reason
    assert (results[0].values["metrics.peak"], results[3].values["metrics.peak"]) == (10.0, 9.8)


def test_without_simulate_certificates_each_point_is_simulated_alone(once, monkeypatch):
    points, base = once
    scenario = _Scenario(batched=False)
    monkeypatch.setattr(task_module, "_simulator", lambda point: scenario)
    assert [r.status for r in run_points(points, base)] == ["ok", "ok", "not_verified", "ok", "diverged"]
    assert scenario.calls == [("alone", 1)] * 4


@pytest.mark.slow
def test_batched_campaign_gives_the_rows_of_the_unbatched_one_and_resumes_with_another_batch(tmp_path):
    spec = CampaignSpec.from_dict(DELAY_GRID)
    run_campaign(spec, tmp_path / "one", workers=2)
    notes: list[str] = []
    run = run_campaign(spec, tmp_path / "three", workers=2, batch=3, limit=4, note=notes.append)
    assert run.ran == 4
    assert any("3 points a task" in line for line in notes)  # why the bar moves in steps of three
    # resume with another batch size: the same campaign (batch is not in its digest), nothing twice
    rest = run_campaign(spec, tmp_path / "three", workers=2, batch=2, resume=True)
    assert (rest.skipped, rest.ran) == (4, 3)
    assert _rows(tmp_path / "three") == _rows(tmp_path / "one")


def test_local_workers_run_with_glibcs_malloc_defaults(monkeypatch):
    # Dask's nanny would set MALLOC_TRIM_THRESHOLD_ (3.2x the CPU of a batched task, docs/campaigns.md);
    # a value another nanny leaked into this process is kept out of the workers and put back after
    from lmi_design.campaign.runner import _client

    monkeypatch.setenv("MALLOC_TRIM_THRESHOLD_", "65536")
    client, cluster = _client(None, 1)
    try:
        seen = client.run(lambda: os.environ.get("MALLOC_TRIM_THRESHOLD_"))
    finally:
        client.close()
        cluster.close()
    assert list(seen.values()) == [None]
    assert os.environ["MALLOC_TRIM_THRESHOLD_"] == "65536"
