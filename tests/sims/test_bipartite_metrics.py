"""sims.bipartite_metrics against hand-computed signals, independent formulas and inequalities.

* Table 5 metrics on piecewise-constant errors (a jump at a switch, a partly covered interval, a grid
  that misses the switching instant), RMSE ≥ MAE and t_c monotone in the threshold (hypothesis);
* the NN error summary by hand;
* the gathered dict on a tiny real switching run, the bounds logic and the paper's Table 5.
"""

from __future__ import annotations

import dataclasses
import json
import math
from types import SimpleNamespace

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sims.bipartite_lyapunov import fit_ideal_weights, lyapunov_v, lyapunov_v1
from sims.bipartite_metrics import (
    PAPER_TABLE5,
    IntervalMetrics,
    bipartite_metrics,
    interval_metrics,
    nn_error_summary,
    table5_comparison,
)
from sims.bipartite_laws import ConventionalGains
from stability.errors import DimensionError, SpecError

from bipartite_toys import GAINS, errors_run  # tests/sims (see conftest.py)


# --- Table 5 metrics ---------------------------------------------------------------------------------

def test_piecewise_constant_errors_by_hand():
    """Constant errors c_k on [k, k+1), jumping at the switching samples: MAE = mean|c_k|, RMSE = rms c_k."""
    t = np.arange(13) * 0.25  # 0 … 3: intervals 0, 1, 2 and the last sample alone
    c = [np.array([[3.0, -4.0], [0.0, 1.0]]), np.array([[0.5, 0.5], [-0.5, 0.5]]), np.array([[0.0, 0.0], [0.0, 2.0]])]
    k = np.minimum(np.floor(t).astype(int), 2)
    p = np.stack([c[j] for j in k])
    p[-1] = 100.0  # the last sample weighs nothing
    m = interval_metrics(errors_run(t, p, v=-2 * p), 1.0)
    assert [x.index for x in m] == [0, 1, 2] and all(x.complete and x.covered == 1.0 for x in m)
    for x, ck in zip(m, c):
        assert x.mae == pytest.approx((np.mean(np.abs(ck)), 2 * np.mean(np.abs(ck))), rel=1e-14)
        assert x.rmse == pytest.approx((math.sqrt(np.mean(ck ** 2)), 2 * math.sqrt(np.mean(ck ** 2))), rel=1e-14)
    assert (m[0].start, m[0].end, m[2].start, m[2].end) == (0.0, 1.0, 2.0, 3.0)
    assert [x.t_c for x in m] == [math.inf, math.inf, math.inf]


def test_partly_covered_last_interval_is_normalised_by_its_length():
    t = np.arange(6) * 0.5  # 0 … 2.5; T_c = 1: interval 2 covered by [2, 2.5) only
    p = np.array([1.0, 1.0, 2.0, 2.0, 4.0, 8.0]).reshape(6, 1, 1)
    last = interval_metrics(errors_run(t, p), 1.0)[-1]
    assert (last.index, last.covered, last.complete) == (2, 0.5, False)
    assert last.mae == (4.0, 0.0) and last.to_dict()["complete"] is False


def test_grid_missing_the_switch_clips_at_the_interval_end():
    """dt = 0.3, T_c = 1: the sample at 0.9 weighs 0.1; [1, 1.2) is covered by nobody."""
    t = np.arange(8) * 0.3
    p = np.array([1.0, 1.0, 1.0, 5.0, 2.0, 2.0, 4.0, 0.0]).reshape(8, 1, 1)
    first, second = interval_metrics(errors_run(t, p), 1.0)
    assert first.covered == pytest.approx(1.0) and first.mae[0] == pytest.approx((0.9 + 0.5) / 1.0)
    assert second.covered == pytest.approx(0.8) and second.mae[0] == pytest.approx((0.6 + 0.6 + 0.8) / 0.8)
    assert not second.complete


def test_convergence_time_from_the_interval_start():
    t = np.arange(9) * 0.25  # T_c = 1: [0, 1), [1, 2) and the sample at 2
    norm = np.array([1.0, 0.5, 0.001, 0.001, 0.5, 0.001, 0.001, 0.001, 9.0])
    p = np.stack([norm, np.zeros(9)], axis=1)[:, None, :]
    first, second = interval_metrics(errors_run(t, p), 1.0, threshold=0.01)
    assert (first.t_c, second.t_c) == (0.5, 0.25)
    # ṽ must be below as well, and strictly: ṽ = threshold at 1.25 keeps the interval unsettled until 1.5
    v = np.zeros_like(p)
    v[5, 0, 0] = 0.01
    assert interval_metrics(errors_run(t, p, v), 1.0)[1].t_c == 0.5
    # the interval's last sample above: not settled
    p[7, 0, 0] = 1.0
    assert interval_metrics(errors_run(t, p), 1.0)[1].t_c == math.inf
    assert interval_metrics(errors_run(t, p), 1.0)[1].to_dict()["t_c"] is None
    assert interval_metrics(errors_run(t, np.zeros_like(p)), 1.0)[0].t_c == 0.0


@settings(max_examples=60, deadline=None)
@given(steps=st.lists(st.floats(0.01, 1.0), min_size=2, max_size=40),
       values=st.data(), dwell=st.floats(0.2, 3.0), thresholds=st.tuples(st.floats(1e-3, 5.0), st.floats(1e-3, 5.0)))
def test_rmse_at_least_mae_and_tc_monotone(steps, values, dwell, thresholds):
    t = np.concatenate([[0.0], np.cumsum(steps)])
    shape = (t.size, 2, 2)
    entries = values.draw(st.lists(st.floats(-10.0, 10.0), min_size=2 * t.size * 4, max_size=2 * t.size * 4))
    p, v = np.reshape(entries, (2,) + shape)
    low, high = sorted(thresholds)
    strict, loose = interval_metrics(errors_run(t, p, v), dwell, threshold=low), \
        interval_metrics(errors_run(t, p, v), dwell, threshold=high)
    for a, b in zip(strict, loose):
        for c in (0, 1):
            assert a.rmse[c] >= a.mae[c] * (1 - 1e-12)  # Cauchy–Schwarz, up to rounding
        assert b.t_c <= a.t_c
        assert 0.0 <= a.covered <= dwell * (1 + 1e-9)
    # holding each value over a midpoint in its own interval changes no integral (a midpoint past a switch
    # would cover a stretch the coarse grid leaves uncovered)
    mid = (t[:-1] + t[1:]) / 2
    same = np.floor(mid / dwell + 1e-9) == np.floor(t[:-1] / dwell + 1e-9)
    times = np.concatenate([t, mid[same]])
    order = np.argsort(times, kind="stable")
    refined = interval_metrics(errors_run(times[order], np.concatenate([p, p[:-1][same]])[order],
                                          np.concatenate([v, v[:-1][same]])[order]), dwell, threshold=low)
    kept = {m.index: m for m in strict}
    for m in refined:
        if m.index in kept:
            assert m.mae == pytest.approx(kept[m.index].mae, rel=1e-9, abs=1e-12)
            assert m.rmse == pytest.approx(kept[m.index].rmse, rel=1e-9, abs=1e-12)


def test_real_run_metrics(toy):
    s, run = toy
    m = interval_metrics(run, s.dwell_time)
    assert [x.index for x in m] == [0, 1, 2] and all(x.complete for x in m)
    assert all(x.rmse[c] >= x.mae[c] for x in m for c in (0, 1))
    assert isinstance(m[0], IntervalMetrics) and json.dumps([x.to_dict() for x in m])


def test_interval_metrics_validation():
    t = np.arange(3.0)
    with pytest.raises(SpecError, match="dwell_time"):
        interval_metrics(errors_run(t, np.zeros((3, 1, 1))), -1.0)
    with pytest.raises(SpecError, match="threshold"):
        interval_metrics(errors_run(t, np.zeros((3, 1, 1))), 1.0, threshold=0.0)
    with pytest.raises(DimensionError, match=r"run\.p_error.*\(T=3, N, n\)"):
        interval_metrics(errors_run(t, np.zeros((2, 1, 1))), 1.0)
    with pytest.raises(DimensionError, match=r"run\.v_error"):
        interval_metrics(errors_run(t, np.zeros((3, 1, 1)), np.zeros((3, 2, 1))), 1.0)


# --- NN error, the gathered dict ---------------------------------------------------------------------

def test_nn_error_summary_by_hand():
    t = np.arange(5) * 0.5  # T_c = 1: [0, 1), [1, 2), and t = 2 alone
    norms = np.array([[3.0, 4.0], [1.0, 1.0], [0.0, 2.0], [2.0, 2.0], [7.0, 7.0]])
    e = np.stack([norms, np.zeros_like(norms)], axis=2)  # ‖e_i‖ = norms[:, i]
    out = nn_error_summary(SimpleNamespace(t=t, nn_error=e), 1.0)
    first, second = out["intervals"]
    assert (first["max"], second["max"], out["max"]) == (4.0, 2.0, 7.0)
    assert first["rms"] == pytest.approx(math.sqrt((12.5 + 1.0) / 2))
    assert second["rms"] == pytest.approx(math.sqrt((2.0 + 4.0) / 2))
    assert out["rms"] == pytest.approx(math.sqrt((12.5 + 1.0 + 2.0 + 4.0) / 4))


BOUNDS = {"Tf_max": 1.0, "V_residual": 1e9, "V_residual_before_switch": 1e9}


def test_bipartite_metrics_dict(toy):
    s, run = toy
    m = bipartite_metrics(run, s, bounds={**BOUNDS, "theta_max": 1e9, "epsilon_max": 0.0})
    json.dumps(m, allow_nan=False)
    assert [x["index"] for x in m["intervals"]] == [0, 1, 2] and len(m["nn_error"]["intervals"]) == 3
    ly = m["lyapunov"]
    assert ly["V_initial"] == pytest.approx(ly["V1_initial"] + ly["V2_initial"])
    assert ly["V_max"] >= ly["V_initial"] and ly["V1_initial"] == pytest.approx(lyapunov_v1(run, s)[0])
    st_ = m["settling_time"]
    assert st_["V"] == {"entry": 0.0, "holds": True} and st_["V1"] == {"entry": 0.0, "holds": True}
    assert len(st_["V_before_switches"]["values"]) == 2 and st_["V_before_switches"]["holds"] is True  # 1.0, 1.5 s
    a = st_["assumptions"]
    assert (a["theta_exceeds"], a["epsilon_exceeds"]) == (False, True)
    assert a["epsilon_fitted"] == m["ideal_weights"]["epsilon_max"] and "fitted" in st_["meaning"]
    assert "settling_time" not in bipartite_metrics(run, s)


def test_bounds_logic(toy):
    s, run = toy
    v1 = lyapunov_v1(run, s)
    level = float(v1[-1]) * 1.5  # entered during the run
    entry = run.t[np.flatnonzero(v1 > level)[-1] + 1]
    out = bipartite_metrics(run, s, bounds={**BOUNDS, "V_residual": level, "Tf_max": float(entry)})
    assert out["settling_time"]["V1"] == {"entry": float(entry), "holds": True}
    out = bipartite_metrics(run, s, bounds={**BOUNDS, "V_residual": level, "Tf_max": float(entry) - 0.1})
    assert out["settling_time"]["V1"]["holds"] is False
    # Tf_max between the last sample outside and the entry sample: nothing outside from Tf_max on
    out = bipartite_metrics(run, s, bounds={**BOUNDS, "V_residual": level, "Tf_max": float(entry) - 0.005})
    assert out["settling_time"]["V1"] == {"entry": float(entry), "holds": True}
    low = float(v1.min()) / 2  # never entered: a violation only if the record reaches Tf_max
    assert bipartite_metrics(run, s, bounds={**BOUNDS, "V_residual": low})["settling_time"]["V1"] == \
        {"entry": None, "holds": False}
    assert bipartite_metrics(run, s, bounds={**BOUNDS, "V_residual": low, "Tf_max": 10.0}
                             )["settling_time"]["V1"] == {"entry": None, "holds": None}
    none = bipartite_metrics(run, s, bounds={"Tf_max": None, "V_residual": None, "V_residual_before_switch": None})
    assert none["settling_time"]["V"] == {"entry": None, "holds": None}
    assert none["settling_time"]["assumptions"]["theta_exceeds"] is None
    with pytest.raises(SpecError, match=r"bounds\.V_residual: .*missing"):
        bipartite_metrics(run, s, bounds={"Tf_max": 1.0, "V_residual_before_switch": None})
    with pytest.raises(SpecError, match=r"bounds\.Tf_max"):
        bipartite_metrics(run, s, bounds={**BOUNDS, "Tf_max": -1.0})
    with pytest.raises(SpecError, match="bounds"):
        bipartite_metrics(run, s, bounds=[1.0])


def test_comparison_law_has_no_v2(toy):
    """Without adaptation (no ν) V2 and V are undefined; V1 and the Table 5 numbers are not."""
    s, run = toy
    conventional = dataclasses.replace(s, gains=ConventionalGains.conventional_like(GAINS))
    m = bipartite_metrics(run, conventional, bounds=BOUNDS)
    assert m["lyapunov"]["V_max"] is None and m["lyapunov"]["V2_initial"] is None
    assert m["lyapunov"]["V1_initial"] == pytest.approx(lyapunov_v1(run, s)[0])
    assert m["settling_time"]["V"] == {"entry": None, "holds": None} and m["settling_time"]["V1"]["holds"] is True
    assert m["settling_time"]["V_before_switches"]["holds"] is None
    with pytest.raises(SpecError, match="scenario.gains"):
        lyapunov_v(run, conventional, fit_ideal_weights(run, s))


# --- the paper's Table 5 -----------------------------------------------------------------------------

def test_paper_table5_breaks_cauchy_schwarz_and_ours_does_not(toy):
    proposed = PAPER_TABLE5["proposed"]
    assert [(r.rmse[1] < r.mae[1]) for r in proposed] == [False, True, True]
    assert all(r.rmse[c] >= r.mae[c] for r in PAPER_TABLE5["ref31"] for c in (0, 1))
    assert [r.t_c for r in proposed] == [4.95, 2.45, 2.46] and PAPER_TABLE5["ref31"][1].mae == (0.214, 0.373)
    s, run = toy
    rows = table5_comparison(interval_metrics(run, s.dwell_time))
    assert [r["paper_rmse_below_mae"] for r in rows] == [[], ["V"], ["V"]]
    assert all(r["ours"]["rmse"][c] >= r["ours"]["mae"][c] for r in rows for c in (0, 1))
    assert rows[0]["paper"]["rmse"] == [0.442, 4.466] and rows[0]["ours"]["index"] == 0
    partial = table5_comparison(interval_metrics(run, s.dwell_time)[:1], controller="ref31")
    assert partial[1]["ours"] is None and partial[2]["paper"]["t_c"] == 3.87
    json.dumps(rows, allow_nan=False)
    with pytest.raises(SpecError, match="controller"):
        table5_comparison([], controller="[31]")
