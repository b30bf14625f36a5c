"""The consensus-asde scenario (sims.xiong2025_certificate): a certificate simulated end to end."""

import json
import tomllib

import numpy as np
import pytest

from lmi_design.certificate import read_certificate
from lmi_design.cli import main
from lmi_design.designs import consensus_asde
from lmi_design.registry import example_text
from sims.xiong2025_certificate import setting_from_certificate, simulate_certificate
from sims.xiong2025_plots import FIGURE_FILES
from stability.errors import SpecError

SHORT = {"t_end": 0.5, "dt": 5e-4, "dt_observer": 5e-5}


@pytest.fixture(scope="module")
def certificate():
    config = tomllib.loads(example_text("consensus-asde", "1a"))
    return consensus_asde.design(consensus_asde.ConsensusAsdeSpec.from_dict({**config, "simulation": SHORT}))


@pytest.mark.slow
def test_metrics_have_the_issues_keys_and_the_files_are_written(certificate, tmp_path):
    result = simulate_certificate(certificate, out_dir=tmp_path)
    metrics = json.loads((tmp_path / "metrics.json").read_text())
    assert metrics["certificate_digest"] == certificate.digest
    for name in ("asde", "acdn", "cdn", "nbcdc"):
        entry = metrics[name]
        assert len(entry["itae"]) == 5 and all(v >= 0 for v in entry["itae"])
        assert entry["final_tracking_error"] == pytest.approx(
            float(np.abs(result.run.tracking_error[-1, result.run.controller(name)]).max()))
        assert "tracking_convergence_time" in entry
    assert "dfto_convergence_time" in metrics and len(metrics["ftdo_error"]) == 3
    assert metrics["bounds"]["T_o"] == certificate.bounds["T_o"]
    assert metrics["t_end"] == 0.5 and metrics["dt"] == 5e-4
    names = {p.name for p in result.paths}
    assert set(FIGURE_FILES) <= names and "metrics.json" in names


def test_the_setting_is_the_certificates(certificate):
    setting = setting_from_certificate(certificate)
    assert setting.params.c_n == certificate.gains["c_n"] and setting.params.c_n > 1000
    assert (setting.scenario, setting.initial) == (1, "a")
    other = certificate.replace(design="bipartite-switching")
    with pytest.raises(SpecError, match="certificate.design"):
        setting_from_certificate(other)


@pytest.mark.slow
def test_cli_simulate_writes_the_run_and_reports_progress(certificate, tmp_path, capsys):
    from lmi_design.certificate import write_certificate

    path = write_certificate(certificate, tmp_path / "c.json")
    assert read_certificate(path).digest == certificate.digest
    code = main(["simulate", str(path), "--out", str(tmp_path / "run"), "--t-end", "0.2", "--json"])
    captured = capsys.readouterr()
    assert code == 0
    payload = json.loads(captured.out)
    assert payload["metrics"]["t_end"] == 0.2 and set(payload["metrics"]) >= {"asde", "acdn", "cdn", "nbcdc"}
    assert "leader and DFTO" in captured.err and "followers" in captured.err


@pytest.mark.slow
def test_one_controller_gives_the_same_dfto_and_that_controllers_numbers(certificate):
    """The DFTO does not depend on the followers: a run of ASDE alone (what the Monte Carlo campaign
    runs) has the full run's DFTO time and ASDE's own numbers, and no between-controller claims."""
    full = simulate_certificate(certificate, t_end=0.2).metrics
    alone = simulate_certificate(certificate, t_end=0.2, controllers=["asde"]).metrics
    assert "acdn" not in alone and alone["asde"]["itae"] == pytest.approx(full["asde"]["itae"], rel=1e-12)
    assert alone["dfto_convergence_time"] == full["dfto_convergence_time"]
    assert alone["dfto_final_error"] == full["dfto_final_error"]
    quantities = [row["quantity"] for row in alone["paper_comparison"]]
    assert "lowest total ITAE" not in quantities and "lowest total ITAE" in [
        row["quantity"] for row in full["paper_comparison"]]


# no controller at all is valid since the DFTO-alone run (tests/sims/test_xiong2025_batch.py)
@pytest.mark.parametrize("controllers", [["asde", "asde"], ["pid"], 3])
def test_bad_controllers_are_named(certificate, controllers):
    with pytest.raises(SpecError, match="controllers"):
        simulate_certificate(certificate, t_end=0.1, controllers=controllers)
