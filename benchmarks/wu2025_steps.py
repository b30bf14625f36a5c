"""wu2025 closed loop: the RK4 step (the grid the executions live on), measured side by side in one run.

The proposed law on wu2025 §4 (our graph), under the self-triggered rule (36) and the time-triggered
one, at the paper's fixed step 1 ms and at 0.5 ms and 0.25 ms. Columns: the largest bipartite error
``|L − τ y0|`` and ``|β_1|`` over the last quarter of the horizon, ΣIAE (on ``β_1``, §4's
definition), the self-triggered executions (all 12 channels) and their DTR range, the largest
constraint violation after T, the deviation of the angles from the finest step (sampled at 10 ms),
and CPU seconds. The time-triggered scheme updates at every step, so its count is the step count
and it is a different sampled controller at each step; the self-triggered scheme's executions come
from the rule, the grid only rounds them up.

Usage::

    python benchmarks/wu2025_steps.py              # horizon 6 s (about 2 minutes)
    python benchmarks/wu2025_steps.py --horizon 20
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from sims.wu2025_loop import default_rules, simulate_attitude
from sims.wu2025_metrics import scheme_metrics
from sims.wu2025_plant import leader_signals
from stability.wu2025_problem import WU2025_PROBLEM

#: RK4 steps [s]; the last one is the reference.
STEPS = (1e-3, 5e-4, 2.5e-4)
_SAMPLE = 0.01  # [s] common sampling of the angle comparison


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--horizon", type=float, default=6.0)
    args = parser.parse_args()
    rules = default_rules(WU2025_PROBLEM)
    rules = {"stm": rules["stm"], "ttm": rules["ttm"]}
    runs = {}
    for dt in STEPS:
        started = time.process_time()
        run = simulate_attitude(WU2025_PROBLEM, rules=rules, t_end=args.horizon, dt=dt,
                                record_every=int(round(_SAMPLE / dt)))
        runs[dt] = (run, time.process_time() - started)
    reference = runs[STEPS[-1]][0]
    header = (f"{'dt [s]':>8} {'scheme':>6} {'max|e| tail':>12} {'max|β1| tail':>13} {'ΣIAE':>8} {'executions':>11}"
              f" {'DTR range':>15} {'viol. after T':>14} {'Δangles vs finest':>18} {'CPU s':>7}")
    print(header)
    print("-" * len(header))
    for dt, (run, cpu) in runs.items():
        tail = run.t >= 0.75 * run.t[-1]
        y0 = np.moveaxis(leader_signals(WU2025_PROBLEM.leader, run.t)[0], -1, 0)
        for name in rules:
            record = run.schemes[name]
            error = record.angles - WU2025_PROBLEM.factions[None, :, None] * y0[:, None, :]
            metrics = scheme_metrics(run, name)
            dtr = np.array(metrics["dtr"])
            deviation = float(np.abs(record.angles - reference.schemes[name].angles).max())
            violation = metrics["max_constraint_violation_after_T"]
            print(f"{dt:>8.2e} {name:>6} {np.abs(error[tail]).max():>12.4f} {np.abs(record.beta1[tail]).max():>13.4f}"
                  f" {sum(metrics['iae']):>8.3f} {metrics['updates_total']:>11d}"
                  f" {dtr.min():>7.2%}–{dtr.max():<7.2%} {violation if violation is not None else float('nan'):>14.3f}"
                  f" {deviation:>18.2e} {cpu:>7.1f}")


if __name__ == "__main__":
    main()
