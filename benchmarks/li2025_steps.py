"""li2025 closed loop: the RK4 step, measured side by side in one run.

§5.1 (our readings; docs/reconstruction/li2025.md) with both UGV controllers, at four steps. Columns
per controller: the time the x-axis formation error stays below 0.1 m, the final formation error,
the smallest UGV distance, the deviation of the UGV positions from the finest step, the UAVs' final
formation error and the deviation of their positions from the finest step, and CPU seconds
per run (both controllers and the UAVs share one run). ``design-gains simulate`` uses 5 ms
(docs/simulation.md).

Usage::

    python benchmarks/li2025_steps.py              # horizon 60 s (about 3 minutes)
    python benchmarks/li2025_steps.py --horizon 150
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from sims.li2025_loop import simulate_formation
from sims.li2025_metrics import formation_metrics
from stability.li2025_problem import LI2025_PROBLEM

#: RK4 steps [s]; the last one is the reference.
STEPS = (1e-2, 5e-3, 2e-3, 1e-3)
_SAMPLE = 0.1  # [s] common record step


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--horizon", type=float, default=60.0)
    args = parser.parse_args()
    runs = {}
    for dt in STEPS:
        started = time.process_time()
        run = simulate_formation(LI2025_PROBLEM, t_end=args.horizon, dt=dt, record_every=int(round(_SAMPLE / dt)))
        runs[dt] = (run, formation_metrics(run), time.process_time() - started)
    reference = runs[STEPS[-1]][0]
    header = (f"{'dt [s]':>8} {'controller':>10} {'t_x(0.1) [s]':>13} {'final |e| [m]':>14} {'min dist [m]':>13}"
              f" {'Δpos vs finest [m]':>19} {'UAV final [m]':>14} {'UAV Δpos [m]':>13} {'CPU s':>7}")
    print(header)
    print("-" * len(header))
    for dt, (run, metrics, cpu) in runs.items():
        uav_deviation = float(np.abs(run.uav_positions - reference.uav_positions).max())
        for name, m in metrics["ugv"].items():
            deviation = float(np.abs(run.ugv[name].positions - reference.ugv[name].positions).max())
            t_x = m["formation_convergence_time"]["0.1"]["x"]
            print(f"{dt:>8.0e} {name:>10} {t_x if t_x is not None else float('nan'):>13.2f}"
                  f" {m['final_formation_error']:>14.4f} {m['min_ugv_distance']:>13.3f} {deviation:>19.2e}"
                  f" {metrics['uav']['uav_final_formation_error']:>14.3f} {uav_deviation:>13.2e} {cpu:>7.1f}")


if __name__ == "__main__":
    main()
