"""Tests of lmi_design.campaign: the campaign file, the points, the pure task, the table, Dask runs.

Independent references: the grid's product and the draws enumerated by hand with numpy's seeded
generator; the statuses against the design run directly; the table against the points' digests
(none lost, none twice) after a SIGKILL; a real ``dask.distributed`` scheduler with two workers
started on loopback by the test.
"""

from __future__ import annotations

import csv
import itertools
import json
import os
import signal
import subprocess
import sys
import time
import tomllib
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from lmi_design.campaign import CampaignSpec, expand_points, load_campaign, run_campaign, run_point
from lmi_design.campaign.points import draw_seed
from lmi_design.campaign.report import plot_campaign, summarise
from lmi_design.campaign.spec import BoundCheck
from lmi_design.campaign.store import ResultStore, columns_for
from lmi_design.cli import main
from lmi_design.pipeline import design_config
from lmi_design.registry import example_text
from stability.errors import SpecError

# delay-stability designs in about 0.1 s: h = 8 is refused, the others are certified
DELAY_GRID = {"campaign": {"name": "delay-grid", "design": "delay-stability", "run": "design",
                           "outputs": ["bounds.certified_delay[0]"]},
              "grid": [{"key": "system.h", "values": [1.0, 2.0, 4.0, 8.0]}]}


def write_campaign(tmp_path: Path, table: dict, name: str = "c.toml") -> Path:
    lines: list[str] = []

    def block(header: str, body: dict) -> None:
        lines.append(header)
        lines.extend(f"{k} = {json.dumps(v)}" for k, v in body.items() if k != "vary")

    block("[campaign]", table["campaign"])
    for axis in table.get("grid", []):
        block("[[grid]]", axis)
    if "random" in table:
        block("[random]", table["random"])
        for vary in table["random"].get("vary", []):
            block("[[random.vary]]", vary)
    for check in table.get("check", []):
        block("[[check]]", check)
    if "simulate" in table:
        block("[simulate]", table["simulate"])
    path = tmp_path / name
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    assert tomllib.loads(path.read_text()) == table  # the writer is faithful
    return path


def read_rows(folder: Path) -> list[dict]:
    with open(folder / "results.csv", newline="") as handle:
        return list(csv.DictReader(handle))


# --- the campaign file --------------------------------------------------------------------------

def test_grid_and_draws_expand_in_order_with_reproducible_seeds():
    spec = CampaignSpec.from_dict({
        "campaign": {"design": "formation-uav-ugv", "seed": 7},
        "grid": [{"key": "uav.mu4", "values": [1.0, 2.0]}, {"key": "ugv.saturation", "range": [4.0, 6.0, 3]}],
        "random": {"draws": 2, "vary": [{"key": "initial.ugv_velocities", "distribution": "normal", "std": 0.1}]}})
    points = list(expand_points(spec))
    assert spec.n_points == len(points) == 2 * 3 * 2
    combos = list(itertools.product([1.0, 2.0], [4.0, 5.0, 6.0]))
    for n, point in enumerate(points):
        mu4, sat = combos[n // 2]
        config = point.config
        assert point.index == n and point.inputs == (("uav.mu4", mu4), ("ugv.saturation", sat))
        assert config["uav"]["mu4"] == mu4 and config["ugv"]["saturation"] == sat
        # the draw by hand: numpy's generator from the stored seed alone
        assert point.seed == draw_seed(7, n % 2)
        expected = np.random.default_rng(point.seed).normal(0.0, 0.1, size=(3, 2))
        np.testing.assert_array_equal(config["initial"]["ugv_velocities"], expected)
    # common random numbers: draw d is the same at every grid point
    assert points[0].draws == points[2].draws != points[1].draws
    assert len({p.digest for p in points}) == len(points)
    again = list(expand_points(spec))
    assert [p.digest for p in again] == [p.digest for p in points]


@settings(max_examples=25, deadline=None)
@given(st.integers(min_value=0, max_value=12), st.integers(min_value=1, max_value=3))
def test_expand_from_start_is_the_tail(start, draws):
    spec = CampaignSpec.from_dict({
        "campaign": {"design": "delay-stability"},
        "grid": [{"key": "system.h", "values": [1.0, 2.0]}, {"key": "lkf.order", "values": [1, 2]}],
        "random": {"draws": draws, "vary": [{"key": "system.A", "distribution": "uniform", "low": -0.1,
                                             "high": 0.1, "mode": "add"}]}})
    full = [p.digest for p in expand_points(spec)]
    assert [p.digest for p in expand_points(spec, start=start)] == full[start:]


def test_modes_and_link_drops():
    base = tomllib.loads(example_text("containment-delay", "zhou2025"))
    spec = CampaignSpec.from_dict({
        "campaign": {"design": "containment-delay", "example": "zhou2025", "seed": 3},
        "grid": [{"key": "uncertainty.E", "values": [0.5], "mode": "scale"},
                 {"key": "delays.tau2", "values": [0.05], "mode": "add"}],
        "random": {"draws": 30, "vary": [{"key": "network.edges", "distribution": "drop_rows", "p": 0.2}]}})
    points = list(expand_points(spec))
    config = points[0].config
    np.testing.assert_allclose(config["uncertainty"]["E"], 0.5 * np.array(base["uncertainty"]["E"]))
    assert config["delays"]["tau2"] == pytest.approx(base["delays"]["tau2"] + 0.05)
    kept = [len(p.config["network"]["edges"]) for p in points]
    assert all(set(map(tuple, p.config["network"]["edges"])) <= set(map(tuple, base["network"]["edges"]))
               for p in points)
    assert 0.6 < np.mean(kept) / len(base["network"]["edges"]) < 0.95  # p = 0.2 of 18 edges, 30 draws

    undirected = CampaignSpec.from_dict({
        "campaign": {"design": "formation-uav-ugv"},
        "random": {"draws": 20, "vary": [{"key": "graph.adjacency", "distribution": "drop_entries", "p": 0.3,
                                          "symmetric": True}]}})
    for point in expand_points(undirected):
        a = np.array(point.config["graph"]["adjacency"])
        assert np.array_equal(a, a.T) and np.all(np.diag(a) == 0)


@pytest.mark.parametrize("table, field, words", [
    ({"campaign": {"design": "nope"}}, "campaign.design", "expected one of"),
    ({"campaign": {"design": "delay-stability", "run": "fast"}}, "campaign.run", "'fast'"),
    ({"campaign": {"design": "delay-stability"}, "grid": [{"key": "system.hh", "values": [1]}]},
     "key 'system.hh'", "not in the base config"),
    ({"campaign": {"design": "delay-stability"}, "grid": [{"key": "nosuch.h", "values": [1]}]},
     "key 'nosuch.h'", "no table 'nosuch'"),
    ({"campaign": {"design": "delay-stability"}, "grid": [{"key": "system.h", "range": [1, 2]}]},
     "grid[0].range", "[start, stop, num]"),
    ({"campaign": {"design": "delay-stability"}, "grid": [{"key": "system.h", "values": [1], "range": [1, 2, 2]}]},
     "grid[0]", "exactly one of"),
    ({"campaign": {"design": "delay-stability"}, "random": {"draws": 2, "vary": [
        {"key": "system.h", "distribution": "uniform", "low": 2.0, "high": 1.0}]}},
     "random.vary[system.h].high", "low < high"),
    ({"campaign": {"design": "delay-stability"}, "random": {"draws": 2, "vary": [
        {"key": "system.h", "distribution": "poisson"}]}}, "random.vary[0].distribution", "'poisson'"),
    ({"campaign": {"design": "delay-stability"}, "check": [{"name": "t", "measured": "metrics.x", "bound": 1.0}]},
     "campaign.run", "'simulate' or 'both'"),
    ({"campaign": {"design": "delay-stability", "outputs": ["h"]}}, "campaign.outputs[0]",
     "starting bounds., estimates., gains. or metrics., got 'h'"),
    ({"campaign": {"design": "delay-stability", "run": "simulate"}, "check": [
        {"name": "t", "measured": "metrics.x", "bound": 1.0, "relation": ">=", "horizon": "metrics.t_end"}]},
     "check[t].horizon", "'<=' or '<'"),
    ({"campaign": {"design": "delay-stability", "run": "simulate"}, "check": [
        {"name": "t", "measured": "metrics.x", "bound": 1.0, "horizon": "t_end"}]},
     "check[t].horizon", "starting bounds., estimates., gains. or metrics., got 't_end'"),
    ({"campaign": {"design": "delay-stability", "colour": 1}}, "campaign.colour", "unknown key"),
    ({"campaign": {"design": "delay-stability"}, "grid": [{"key": "system.h", "values": [1]},
                                                          {"key": "system.h", "values": [2]}]},
     "grid/random key 'system.h'", "varied twice"),
])
def test_bad_campaigns_name_the_field(table, field, words):
    with pytest.raises(SpecError) as caught:
        CampaignSpec.from_dict(table)
    assert str(caught.value).startswith(field) and words in str(caught.value)


def test_cli_bad_input_exits_2_and_writes_nothing(tmp_path, capsys):
    path = write_campaign(tmp_path, {"campaign": {"design": "delay-stability"},
                                     "grid": [{"key": "system.hh", "values": [1.0]}]})
    out = tmp_path / "out"
    assert main(["sweep", str(path), "--out", str(out), "--quiet"]) == 2
    assert "key 'system.hh'" in capsys.readouterr().err and not out.exists()
    assert main(["sweep", str(tmp_path / "missing.toml")]) == 2
    assert "cannot be read" in capsys.readouterr().err  # stability.limits.read_text
    good = write_campaign(tmp_path, DELAY_GRID, "good.toml")
    assert main(["sweep", str(good), "--out", str(out), "--scheduler", "tcp://127.0.0.1:9", "--quiet"]) == 2
    assert "--scheduler" in capsys.readouterr().err and not out.exists()
    assert main(["sweep", str(good), "--out", str(out), "--limit", "0", "--quiet"]) == 2
    assert "--limit" in capsys.readouterr().err and not out.exists()
    bad_sim = write_campaign(tmp_path, {"campaign": {"design": "formation-uav-ugv", "run": "simulate"},
                                        "simulate": {"horizon": 3.0}}, "sim.toml")
    assert main(["sweep", str(bad_sim), "--out", str(out), "--quiet"]) == 2
    assert "simulate.horizon" in capsys.readouterr().err and not out.exists()


# --- the pure task ----------------------------------------------------------------------------

def test_run_point_maps_every_outcome_to_a_status_and_never_raises():
    spec = CampaignSpec.from_dict({"campaign": {"design": "formation-uav-ugv"},
                                   "grid": [{"key": "ugv.R_in", "values": [3.0, 7.0]},
                                            {"key": "ugv.rho", "values": [0.001, -1.0]}]})
    results = {p.inputs: run_point(p) for p in expand_points(spec)}
    ok = results[(("ugv.R_in", 3.0), ("ugv.rho", 0.001))]
    assert ok.status == "ok" and ok.values["bounds.estimator_time"] == 3.1416
    assert ok.certificate.digest == ok.certificate_digest and ok.timings["total_s"] >= ok.timings["design_s"]
    bad = results[(("ugv.R_in", 7.0), ("ugv.rho", 0.001))]
    assert bad.status == "invalid" and "ugv.R_in" in bad.reason and bad.certificate is None
    # the same config run directly: the same verdict and numbers
    direct = design_config("formation-uav-ugv", next(expand_points(spec)).config)
    assert direct.certificate.bounds["estimator_time"] == ok.values["bounds.estimator_time"]
    infeasible = CampaignSpec.from_dict(DELAY_GRID)
    statuses = [run_point(p).status for p in expand_points(infeasible)]
    assert statuses == ["ok", "ok", "ok", "infeasible"]


def test_same_seeds_give_the_same_rows():
    spec = CampaignSpec.from_dict({
        "campaign": {"design": "delay-stability", "seed": 11},
        "random": {"draws": 3, "vary": [{"key": "system.Ad", "distribution": "normal", "std": 0.05,
                                         "mode": "add"}]}})
    first = [run_point(p) for p in expand_points(spec)]
    second = [run_point(p) for p in expand_points(spec)]
    for a, b in zip(first, second):
        assert (a.digest, a.status, a.reason, a.values) == (b.digest, b.status, b.reason, b.values)


# --- whole campaigns through Dask ------------------------------------------------------------------

@pytest.mark.slow
def test_small_campaign_end_to_end_through_the_local_default(tmp_path, capsys):
    path = write_campaign(tmp_path, DELAY_GRID)
    out = tmp_path / "results"
    assert main(["sweep", str(path), "--out", str(out), "--limit", "2", "--quiet", "--no-plots"]) == 0
    assert [r["point"] for r in read_rows(out)] in (["0", "1"], ["1", "0"])  # the first two only
    capsys.readouterr()
    code = main(["sweep", str(path), "--out", str(out), "--resume"])
    captured = capsys.readouterr()
    assert code == 0
    rows = read_rows(out)
    assert [r["status"] for r in sorted(rows, key=lambda r: int(r["point"]))] == ["ok", "ok", "ok", "infeasible"]
    assert {r["system.h"] for r in rows} == {"1.0", "2.0", "4.0", "8.0"}
    ok = [r for r in rows if r["status"] == "ok"]
    assert all(float(r["bounds.certified_delay[0]"]) == float(r["system.h"]) for r in ok)
    for row in ok:  # every certificate written is whole and verifies
        assert main(["verify", str(out / row["certificate"])]) == 0
    # the progress bar: 2 resumed, 2 run now, h = 8 refused by the conditions (an answer, not a failure)
    assert "4/4  ok 1  infeasible 1  failed 0  remaining 0" in captured.err
    assert "status: ok 3, infeasible 1" in captured.out
    assert (out / "plots" / "curve_bounds_certified_delay_0.png").stat().st_size > 1000
    # a second run into the same folder is refused; --resume finds nothing to do
    assert main(["sweep", str(path), "--out", str(out), "--quiet"]) == 2
    assert "--resume" in capsys.readouterr().err
    assert main(["sweep", str(path), "--out", str(out), "--quiet", "--resume", "--json"]) == 0
    payload = json.loads(capsys.readouterr().out)
    assert (payload["ran"], payload["skipped"], payload["counts"]) == (0, 4, {"ok": 3, "infeasible": 1})


def test_a_failing_point_is_recorded_and_the_rest_completes(tmp_path):
    spec = CampaignSpec.from_dict({"campaign": {"design": "formation-uav-ugv", "outputs": ["bounds.estimator_time"]},
                                   "grid": [{"key": "ugv.R_in", "values": [2.0, 7.0, 3.0, 6.0, 2.5]}]})
    run = run_campaign(spec, tmp_path / "out", workers=1)
    rows = {float(r["ugv.R_in"]): r for r in read_rows(tmp_path / "out")}
    assert run.counts == {"ok": 3, "invalid": 2} and len(rows) == 5
    assert "expected R_in < R_out = 6, got 7" in rows[7.0]["reason"] and rows[7.0]["certificate"] == ""
    assert rows[3.0]["bounds.estimator_time"] == "3.1416"


@pytest.mark.slow
def test_resume_after_a_kill_loses_nothing_and_repeats_nothing(tmp_path):
    table = {"campaign": {"name": "kill", "design": "delay-stability", "run": "design"},
             "grid": [{"key": "system.h", "range": [0.5, 6.0, 40]}]}
    path = write_campaign(tmp_path, table)
    out = tmp_path / "out"
    command = [sys.executable, "-m", "lmi_design.cli", "sweep", str(path), "--out", str(out),
               "--quiet", "--no-plots", "--workers", "2"]
    process = subprocess.Popen(command, start_new_session=True, stdout=subprocess.DEVNULL,
                               stderr=subprocess.DEVNULL)
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and process.poll() is None and (
            not (out / "results.csv").exists() or len(read_rows(out)) < 10):
        time.sleep(0.05)
    os.killpg(process.pid, signal.SIGKILL)
    process.wait()
    killed_at = len(read_rows(out))
    assert 10 <= killed_at < 40, "the campaign should have been killed part-way"
    with open(out / "results.csv", "a") as handle:  # a row cut by the kill
        handle.write("99,sha256:half")
    assert main(["sweep", str(path), "--out", str(out), "--resume", "--quiet", "--no-plots"]) == 0
    rows = read_rows(out)
    spec = load_campaign(path)
    expected = {p.digest for p in expand_points(spec)}
    digests = [r["digest"] for r in rows]
    assert len(digests) == len(set(digests)) == 40 and set(digests) == expected
    assert sorted(int(r["point"]) for r in rows) == list(range(40))


@pytest.fixture
def loopback_cluster(tmp_path):
    """A dask scheduler and two single-thread workers, separate processes on 127.0.0.1."""
    scheduler_file = tmp_path / "scheduler.json"
    started = [subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_scheduler", "--host", "127.0.0.1",
                                 "--port", "0", "--no-dashboard", "--scheduler-file", str(scheduler_file)],
                                start_new_session=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)]
    deadline = time.monotonic() + 60
    while not scheduler_file.exists() and time.monotonic() < deadline:
        time.sleep(0.1)
    address = json.loads(scheduler_file.read_text())["address"]
    for _ in range(2):
        started.append(subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_worker", address,
                                         "--nthreads", "1", "--no-dashboard", "--no-nanny"],
                                        start_new_session=True, stdout=subprocess.DEVNULL,
                                        stderr=subprocess.DEVNULL))
    from distributed import Client

    with Client(address, timeout="30s") as client:
        client.wait_for_workers(2, timeout=60)
    try:
        yield address, started
    finally:
        for process in started:
            if process.poll() is None:
                os.killpg(process.pid, signal.SIGKILL)
            process.wait()


@pytest.mark.slow
def test_a_separate_scheduler_with_two_workers_and_a_lost_worker(tmp_path, loopback_cluster, capsys):
    address, processes = loopback_cluster
    table = {"campaign": {"name": "remote", "design": "delay-stability", "run": "design"},
             "grid": [{"key": "system.h", "range": [0.5, 6.0, 30]}]}
    path = write_campaign(tmp_path, table)
    out = tmp_path / "out"
    worker = processes[1]
    killed = {"done": False}

    def kill_one_worker(state):
        # only once it has finished a point (rows stream to disk), so that both workers ran points:
        # under load the other worker alone may finish the first five (seen in a loaded run)
        if not killed["done"] and state.done >= 5 and any(
                r["worker"].endswith(f":{worker.pid}") for r in read_rows(out)):
            os.killpg(worker.pid, signal.SIGKILL)  # its running task must be retried on the other worker
            killed["done"] = True

    run = run_campaign(load_campaign(path), out, scheduler=address, progress=kill_one_worker)
    assert killed["done"] and run.scheduler == address and run.workers == 2
    rows = read_rows(out)
    assert len(rows) == 30 and len({r["digest"] for r in rows}) == 30
    assert {r["status"] for r in rows} == {"ok"}
    assert len({r["worker"] for r in rows}) == 2  # both workers ran points
    # the CLI on the same scheduler (one worker left)
    assert main(["sweep", str(path), "--out", str(tmp_path / "cli"), "--scheduler", address, "--limit", "2",
                 "--quiet"]) == 0
    assert "tcp://127.0.0.1" in capsys.readouterr().out


@pytest.mark.slow
def test_monte_carlo_checks_and_the_loud_violation(tmp_path, capsys):
    # formation-uav-ugv's estimator bound T_s against the simulation's measured time, over random
    # UGV starts; a second, deliberately false "bound" of 1 s must be reported as violated.
    spec = CampaignSpec.from_dict({
        "campaign": {"name": "mc", "design": "formation-uav-ugv", "run": "simulate", "seed": 5,
                     "outputs": ["metrics.uav.estimator_convergence_time.y"]},
        "random": {"draws": 2, "vary": [{"key": "initial.ugv_velocities", "distribution": "uniform",
                                         "low": -0.2, "high": 0.2}]},
        "check": [{"name": "estimator", "measured": "metrics.uav.estimator_convergence_time.y",
                   "bound": "bounds.estimator_time"},
                  {"name": "too_tight", "measured": "metrics.uav.estimator_convergence_time.y", "bound": 1.0}],
        "simulate": {"t_end": 2.5}})
    run = run_campaign(spec, tmp_path / "mc", workers=1)
    assert run.counts == {"ok": 2}
    assert run.checks["estimator"] == {"held": 2, "violated": 0, "missing": 0}
    assert run.checks["too_tight"] == {"held": 0, "violated": 2, "missing": 0}
    rows = ResultStore.read_rows(tmp_path / "mc")
    text = summarise(spec, rows)
    assert "held in 2 of 2" in text and "!!! FINDING: too_tight VIOLATED in 2 points" in text
    paths = plot_campaign(spec, rows, tmp_path / "mc" / "plots")
    assert {p.name for p in paths} == {"hist_estimator.png", "hist_too_tight.png"}
    assert columns_for(spec)[-10:-8] == ("check.estimator", "check.too_tight")


def test_a_missing_time_in_a_run_past_the_bound_is_a_violation_not_missing():
    # A convergence or entry time is None when the event never happened in the run: with horizon,
    # a run at least as long as the bound refutes it; a shorter run decides nothing.
    timed = BoundCheck(name="T", measured="metrics.t", bound="bounds.T", horizon="metrics.t_end")
    assert [timed.verdict(m, 10.0, h) for m, h in ((3.0, 20.0), (12.0, 20.0), (None, 20.0), (None, 10.0),
                                                    (None, 5.0), (None, None), (3.0, None))] == [
        "held", "violated", "violated", "violated", "missing", "missing", "held"]
    plain = BoundCheck(name="T", measured="metrics.t", bound="bounds.T")
    assert plain.verdict(None, 10.0, 20.0) == "missing" and plain.verdict(float("inf"), 10.0) == "violated"
    assert timed.verdict(True, 10.0, 20.0) == "missing" and timed.verdict(3.0, None, 20.0) == "missing"
    spec = CampaignSpec.from_dict({"campaign": {"design": "delay-stability", "run": "simulate"},
                                   "check": [{"name": "T", "measured": "metrics.t",
                                              "bound": "bounds.certified_delay[0]", "horizon": "metrics.t_end"}]})
    from lmi_design.campaign.runner import _check_values

    assert _check_values(spec, {"metrics.t": None, "bounds.certified_delay[0]": 10.0, "metrics.t_end": 20.0}) == {
        "check.T": "violated"}


# --- the shipped campaigns -------------------------------------------------------------------------

SHIPPED = sorted(p for p in (Path(__file__).parents[2] / "examples" / "campaigns").glob("*.toml")
                 if not p.name.endswith("_base.toml"))


def test_every_paper_has_a_shipped_monte_carlo_and_the_two_maps_exist():
    names = {p.stem for p in SHIPPED}
    assert {f"{paper}_monte_carlo" for paper in ("zhou2025", "kang2025", "xiong2025", "wu2025", "li2025")} <= names
    assert {"zhou2025_delay_uncertainty", "kang2025_dwell_tradeoff"} <= names


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.stem)
def test_shipped_campaigns_load_expand_and_give_valid_configs(path):
    from lmi_design.campaign.runner import _check_simulate_options
    from lmi_design.pipeline import spec_from_config

    spec = load_campaign(path)
    _check_simulate_options(spec)
    points = list(itertools.islice(expand_points(spec), 3))
    for point in points:
        spec_from_config(spec.design, point.config)  # the design accepts every point's config
    if path.stem.endswith("monte_carlo"):
        assert spec.draws == 1000 and spec.checks and spec.design_once == (spec.design != "formation-uav-ugv")
        assert len({p.digest for p in points}) == len(points)


@pytest.mark.slow
def test_design_once_refuses_an_uncertified_base_and_reverifies_each_point(tmp_path, capsys):
    config = example_text("delay-stability")
    assert "h = 4.0" in config
    (tmp_path / "h8.toml").write_text(config.replace("h = 4.0", "h = 8.0"), encoding="utf-8")
    (tmp_path / "h4.toml").write_text(config, encoding="utf-8")
    path = write_campaign(tmp_path, {"campaign": {"design": "delay-stability", "base": "h8.toml", "run": "simulate",
                                                  "design_once": True}}, "once8.toml")
    out = tmp_path / "out8"
    assert main(["sweep", str(path), "--out", str(out), "--quiet"]) == 1
    assert "design_once: the base config of delay-stability is not certified" in capsys.readouterr().err
    assert not out.exists()
    # gains certified for h = 4 kept on a grid of delays: the larger ones are refused by verification
    path = write_campaign(tmp_path, {"campaign": {"design": "delay-stability", "base": "h4.toml", "run": "simulate",
                                                  "design_once": True},
                                     "grid": [{"key": "system.h", "values": [2.0, 4.0, 8.0]}],
                                     "simulate": {"t_end": 2.0}}, "once4.toml")
    assert main(["sweep", str(path), "--out", str(tmp_path / "out4"), "--quiet", "--no-plots"]) == 0
    rows = {float(r["system.h"]): r for r in read_rows(tmp_path / "out4")}
    assert rows[4.0]["status"] == "ok" and rows[8.0]["status"] == "not_verified"
    assert (tmp_path / "out4" / "base_certificate.json").exists()


def test_two_axis_summary_frontier_and_plots_from_synthetic_rows(tmp_path):
    delay = "bounds.certified_delay[0]"
    spec = CampaignSpec.from_dict({"campaign": {"design": "delay-stability", "outputs": [delay]},
                                   "grid": [{"key": "system.h", "values": [1.0, 2.0]},
                                            {"key": "lkf.order", "values": [1, 2, 3]}]})
    rows = []
    for n, (h, order) in enumerate(itertools.product([1.0, 2.0], [1, 2, 3])):
        ok = order <= (3 if h == 1.0 else 1)  # h = 1: all certified; h = 2: only order 1
        rows.append({"point": str(n), "status": "ok" if ok else "infeasible", "reason": "" if ok else "refused",
                     "system.h": repr(h), "lkf.order": str(order), delay: repr(h * order) if ok else "",
                     "values": "{}"})
    text = summarise(spec, rows)
    assert "system.h = 1.0: 3 (3 of 3 points ok)" in text and "system.h = 2.0: 1 (1 of 3 points ok)" in text
    assert "bounds.certified_delay[0]: min 1, median 2, max 3 over 4 ok points" in text
    names = {p.name for p in plot_campaign(spec, rows, tmp_path)}
    assert names == {"heatmap_bounds_certified_delay_0.png", "curves_bounds_certified_delay_0.png"}


def test_parquet_needs_pyarrow_or_writes_the_table(tmp_path):
    import importlib.util

    spec = CampaignSpec.from_dict({"campaign": {"design": "formation-uav-ugv"},
                                   "grid": [{"key": "ugv.R_in", "values": [3.0]}]})
    if importlib.util.find_spec("pyarrow") is None:
        with pytest.raises(SpecError, match="^--format: parquet needs pyarrow"):
            run_campaign(spec, tmp_path / "out", workers=1, fmt="parquet")
        assert not (tmp_path / "out").exists()
    else:  # pragma: no cover - pyarrow is an optional extra
        run = run_campaign(spec, tmp_path / "out", workers=1, fmt="parquet")
        assert run.table.name == "results.parquet" and run.table.stat().st_size > 0
