"""The xiong2025 §4 figures (sims/xiong2025_plots.py).

* every figure is a non-empty PNG; plot_all writes the five documented names and nothing else;
* the defaults follow §4 (follower 4 in scenario 1, 5 in scenario 2), titles name the setting;
* the bound T_o is a vertical line inside the run, a legend entry only beyond it;
* the ITAE bars go logarithmic only when the values span more than two decades;
* bad arguments raise SpecError naming the field, before anything is written.

One short run (0.5 s, all four controllers) shared by the module.
"""

import dataclasses

import numpy as np
import pytest

from sims import xiong2025_plots as xp
from sims.xiong2025_controller import Compensation
from sims.xiong2025_loop import ConsensusSetting, simulate_consensus
from sims.xiong2025_metrics import consensus_metrics
from stability.errors import SpecError

PNG = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def run():
    return simulate_consensus(ConsensusSetting(), dt=1e-3, dt_observer=1e-4, t_end=0.5, record_dt=0.01)


def _png(path):
    data = path.read_bytes()
    return data[:8] == PNG and len(data) > 1000


def test_each_figure_is_a_png(run, tmp_path):
    paths = [
        xp.plot_estimation(run, tmp_path / "estimation.png", bound=0.3),
        xp.plot_estimation(run, tmp_path / "estimation_late.png", bound=4.0, threshold=0.1),
        xp.plot_tracking(run, tmp_path / "tracking.png", compensation=Compensation.ACDN),
        xp.plot_errors_inputs(run, tmp_path / "errors.png", follower=1),
        xp.plot_disturbance(run, tmp_path / "disturbance.png", compensation="nbcdc"),
        xp.plot_itae(run, tmp_path / "itae_run.png"),
        xp.plot_itae(consensus_metrics(run), tmp_path / "sub" / "itae.png"),
    ]
    assert all(_png(p) for p in paths)
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(["sub"] + [p.name for p in paths[:-1]])


def test_plot_all_writes_the_five_figures(run, tmp_path):
    paths = xp.plot_all(run, tmp_path / "figures", metrics=consensus_metrics(run), bound=0.2)
    assert len(paths) == 5 and tuple(p.name for p in paths) == xp.FIGURE_FILES
    assert all(_png(p) for p in paths)
    assert sorted(p.name for p in (tmp_path / "figures").iterdir()) == sorted(xp.FIGURE_FILES)


def test_defaults_titles_and_bound(run, monkeypatch, tmp_path):
    assert xp._check_follower(run, None) == 3  # follower 4 (0-based 3) in scenario 1
    scenario2 = dataclasses.replace(run, setting=ConsensusSetting(scenario=2, initial="b"))
    assert xp._check_follower(scenario2, None) == 4
    assert xp._setting_label(scenario2) == "scenario 2, initial condition (b)"
    figures = []
    monkeypatch.setattr(xp, "save_png", lambda figure, path: figures.append(figure) or path)
    xp.plot_estimation(run, tmp_path / "a.png", bound=0.3)
    xp.plot_estimation(run, tmp_path / "b.png", bound=7.5)
    xp.plot_errors_inputs(scenario2, tmp_path / "c.png")
    inside, beyond, errors = figures
    assert inside.get_suptitle() == "leader output estimation (DFTO), scenario 1, initial condition (a)"
    assert errors.get_suptitle().startswith("follower 5:") and "initial condition (b)" in errors.get_suptitle()
    inside_labels = inside.axes[1].get_legend_handles_labels()[1]
    beyond_labels = beyond.axes[1].get_legend_handles_labels()[1]
    assert "T_o (Theorem 1) = 0.3 s" in inside_labels
    assert "T_o (Theorem 1) = 7.5 s, beyond t_end = 0.5 s" in beyond_labels
    assert beyond.axes[1].get_xlim()[1] < 1.0  # not stretched to the bound
    assert inside.axes[1].get_yscale() == "log" and len(errors.axes[0].lines) == 1 + len(run.compensations)


def test_itae_scale(run, monkeypatch, tmp_path):
    metrics = consensus_metrics(run)
    figures = []
    monkeypatch.setattr(xp, "save_png", lambda figure, path: figures.append(figure) or path)
    xp.plot_itae(metrics, tmp_path / "linear.png")
    spread = dict(metrics.controllers)
    spread["nbcdc"] = dataclasses.replace(spread["nbcdc"], itae=tuple(1e3 * np.array(spread["nbcdc"].itae)))
    xp.plot_itae(dataclasses.replace(metrics, controllers=spread), tmp_path / "log.png")
    linear, log = (figure.axes[0] for figure in figures)
    assert linear.get_yscale() == "linear" and log.get_yscale() == "log"
    assert len(linear.patches) == 4 * 5 and linear.get_legend_handles_labels()[1] == ["ASDE", "ACDN", "CDN", "NBCDC"]


@pytest.mark.parametrize("call, field", [
    (lambda run, p: xp.plot_estimation("run", p), "run"),
    (lambda run, p: xp.plot_estimation(run, p, threshold=0.0), "threshold"),
    (lambda run, p: xp.plot_estimation(run, p, bound=-1.0), "bound"),
    (lambda run, p: xp.plot_estimation(run, p, bound="1"), "bound"),
    (lambda run, p: xp.plot_tracking(run, p, compensation="pid"), "compensation"),
    (lambda run, p: xp.plot_tracking(run, p, compensation=3), "compensation"),
    (lambda run, p: xp.plot_errors_inputs(run, p, follower=0), "follower"),
    (lambda run, p: xp.plot_errors_inputs(run, p, follower=6), "follower"),
    (lambda run, p: xp.plot_disturbance(run, p, follower=2.0), "follower"),
    (lambda run, p: xp.plot_disturbance(run, p, follower=True), "follower"),
    (lambda run, p: xp.plot_disturbance(run, p, compensation="asd"), "compensation"),
    (lambda run, p: xp.plot_itae({"asde": 1.0}, p), "metrics_or_run"),
    (lambda run, p: xp.plot_all(run, p, metrics=run), "metrics"),
    (lambda run, p: xp.plot_all(run, p, follower=9), "follower"),
    (lambda run, p: xp.plot_all(run, p, compensation="none"), "compensation"),
])
def test_bad_arguments(run, tmp_path, call, field):
    with pytest.raises(SpecError) as raised:
        call(run, tmp_path / "bad.png")
    assert raised.value.field == field and "expected" in str(raised.value) and "got" in str(raised.value)
    assert list(tmp_path.iterdir()) == []  # nothing written
