"""The attitude-selftriggered scenario: from a certificate to metrics.json, figures and the CLI report."""

from __future__ import annotations

import dataclasses
import json

import pytest

from lmi_design.certificate import write_certificate
from lmi_design.cli import main
from lmi_design.designs import attitude_selftriggered as at
from sims.wu2025_certificate import simulate_certificate, summary
from stability.errors import SpecError

SCHEMES = {"stm", "etm", "ttm", "faetc"}


@pytest.fixture(scope="module")
def short_certificate():
    spec = at.AttitudeSelftriggeredSpec.from_dict({"simulation": {"t_end": 0.3, "dt": 0.001}})
    return at.design(spec)


@pytest.mark.slow
def test_metrics_json_has_every_scheme_and_the_issue_keys(short_certificate, tmp_path) -> None:
    result = simulate_certificate(short_certificate, out_dir=tmp_path)
    written = json.loads((tmp_path / "metrics.json").read_text())
    assert set(written["schemes"]) == SCHEMES
    for name in SCHEMES:
        row = written["schemes"][name]
        for key in ("iae", "itae", "rmse", "executions", "updates_total", "dtr", "min_inter_execution_time",
                    "max_constraint_violation_after_T"):
            assert key in row, (name, key)
        assert len(row["iae"]) == 4 and len(row["executions"]) == 4
        assert row["max_constraint_violation_after_T"] is None  # a 0.3 s run never reaches T = 3 s
    assert written["schemes"]["ttm"]["updates_total"] == 12 * 301
    assert written["certificate_digest"] == short_certificate.digest
    assert written["settling"]["t_max_lemma1_unproved"] == pytest.approx(27078.3, abs=0.1)
    assert written["settling"]["certificate_t_max_lemma1_unproved"] == written["settling"]["t_max_lemma1_unproved"]
    assert sum(p.suffix == ".png" for p in result.paths) == 13
    assert "Table 2 stm" in summary(result.metrics)


def test_other_designs_are_refused(short_certificate) -> None:
    other = dataclasses.replace(short_certificate, design="consensus-asde", digest="")
    with pytest.raises(SpecError, match="certificate.design"):
        simulate_certificate(other)


@pytest.mark.slow
def test_cli_simulate_prints_the_scheme_table(short_certificate, tmp_path, capsys) -> None:
    path = write_certificate(short_certificate, tmp_path / "a.cert.json")
    assert main(["simulate", str(path), "--out", str(tmp_path / "run"), "--t-end", "0.2"]) == 0
    out = capsys.readouterr().out
    assert "VERIFIED" in out and "faetc" in out and "updates" in out
    assert (tmp_path / "run" / "metrics.json").exists()


@pytest.mark.slow
def test_without_the_baseline_the_proposed_schemes_are_unchanged(short_certificate, tmp_path) -> None:
    """What the Monte Carlo campaign runs: the proposed law alone, with the full run's numbers."""
    full = simulate_certificate(short_certificate).metrics["schemes"]
    result = simulate_certificate(short_certificate, baseline=False, out_dir=tmp_path)
    alone = result.metrics["schemes"]
    assert set(alone) == SCHEMES - {"faetc"}
    for name in alone:
        assert json.dumps(alone[name], sort_keys=True) == json.dumps(full[name], sort_keys=True)
    assert any(p.suffix == ".png" for p in result.paths)
    with pytest.raises(SpecError, match="baseline"):
        simulate_certificate(short_certificate, baseline="no")
