"""xiong2025 §4 metrics (sims.xiong2025_metrics) against hand computations on a synthetic run."""

import json
import math

import numpy as np
import pytest

from sims.xiong2025_loop import ConsensusRun, ConsensusSetting, ObserverRun
from sims.xiong2025_controller import ACDN, ASDE
from sims.xiong2025_metrics import (PAPER_CLAIMS, TRACKING_THRESHOLDS, consensus_metrics, convergence_time,
                                    paper_comparison)
from stability.errors import SpecError


def synthetic_run():
    """Leader at 0; follower i of controller c has error (c + 1)(i + 1)e^{−t}; exact d̂ = d after t = 1."""
    t = np.linspace(0.0, 4.0, 4001)
    K, C, N = len(t), 2, 5
    decay = np.exp(-t)
    x = np.zeros((K, C, N, 3))
    for c in range(C):
        for i in range(N):
            x[:, c, i, 0] = (c + 1) * (i + 1) * decay
    d = np.tile(np.sin(np.pi * t)[:, None, None] * np.array([10.0, 2.0, 1.0]), (1, N, 1))
    dhat = np.broadcast_to(d[:, None], (K, C, N, 3)).copy()
    dhat[t < 1.0] += 3.0
    z = np.zeros((K, C, N, 3, 4))
    z[..., 1] = dhat
    xhat = np.zeros((K, N, 3))
    xhat[:, :, 0] = 0.5 * decay[:, None]
    observer = ObserverRun(t, np.zeros((K, 3)), np.zeros(K), xhat, np.zeros(K), 1e-3)
    u = np.ones((K, C, N))
    return ConsensusRun(ConsensusSetting(), (ASDE, ACDN), observer, t, x, z, np.zeros((K, C, N, 2)), u,
                        np.zeros((K, C, N, 3)), np.zeros((K, C, N, 2)), dhat, d, 1e-3)


def test_metrics_of_a_synthetic_run_match_the_closed_forms():
    metrics = consensus_metrics(synthetic_run(), threshold=0.2)
    for c, name in enumerate(("asde", "acdn")):
        m = metrics.controllers[name]
        for i, value in enumerate(m.itae):
            # ∫_0^4 t·a e^{−t} dt = a(1 − 5e^{−4})
            assert value == pytest.approx((c + 1) * (i + 1) * (1 - 5 * math.exp(-4)), rel=1e-6)
        largest = 5 * (c + 1)
        assert m.final_tracking_error == pytest.approx(largest * math.exp(-4))
        assert m.tracking_convergence_time == pytest.approx(math.log(largest / 0.2), abs=1e-5)
        for h in TRACKING_THRESHOLDS:
            expected = math.log(largest / h)
            assert m.tracking_convergence_times[h] == (pytest.approx(expected, abs=1e-5) if expected < 4 else None)
        assert m.ftdo_error == (0.0, 0.0, 0.0)
        assert all(v == pytest.approx(1.0, abs=1e-3) for v in m.ftdo_convergence_time)
    assert metrics.dfto_convergence_time == pytest.approx(math.log(0.5 / 0.2), abs=1e-5)
    assert metrics.lowest_itae == "asde"
    data = metrics.to_dict()
    json.dumps(data, allow_nan=False)
    assert set(data) >= {"asde", "acdn", "dfto_convergence_time", "ftdo_error", "lowest_itae"}
    assert isinstance(data["asde"]["itae"], list) and len(data["asde"]["itae"]) == 5


def test_convergence_time_none_when_never_settled_and_zero_when_always_below():
    t = np.linspace(0, 1, 11)
    assert convergence_time(t, np.full(11, 2.0), 1.0) is None
    assert convergence_time(t, np.zeros(11), 1.0) == 0.0


def test_paper_comparison_rows_and_bad_input():
    metrics = consensus_metrics(synthetic_run())
    rows = {r["quantity"]: r for r in paper_comparison(metrics, bound_T_o=18.775)}
    dfto = rows["DFTO convergence time [s]"]
    assert dfto["paper"] == PAPER_CLAIMS["dfto_convergence_time"] and dfto["holds"] is False  # 3.22 s > 1.2 s
    assert rows["DFTO time / T_o (Theorem 1 bound)"]["ours"] == pytest.approx(math.log(25) / 18.775, abs=1e-5)
    assert rows["lowest total ITAE"]["holds"] is True
    with pytest.raises(SpecError, match="run: expected a ConsensusRun"):
        consensus_metrics(object())
