"""xiong2025 closed loop: the RK4 steps of the cascade's two stages, measured side by side in one run.

Scenario 1, initial condition (a), Theorem 1's DFTO gains (what ``design-gains consensus-asde``
certifies). Stage 1 (leader and DFTO) runs at each DFTO step; the columns give the largest
estimation error of the leader's output ``x_01`` and velocity ``x_02`` over the last quarter of the
horizon. Stage 2 (followers, FTDOs, filters, the four laws) is then driven by the finest DFTO run at
each follower step; the columns give ASDE's largest tracking error over the last quarter, its
ΣITAE, and the deviation of the followers' outputs from the finest follower step. CPU seconds per
run. The defaults of ``design-gains simulate`` are a DFTO step of 5e-5 and a follower step of 2e-4
(docs/simulation.md).

Usage::

    python benchmarks/xiong2025_steps.py              # horizon 2 s (about 2 minutes)
    python benchmarks/xiong2025_steps.py --horizon 4
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from sims.xiong2025_loop import ConsensusSetting, ObserverRun, simulate_followers, simulate_observer
from sims.xiong2025_metrics import consensus_metrics
from stability.xiong2025_conditions import theorem1_observer_gains
from stability.xiong2025_example import XIONG2025_NETWORK, xiong2025_parameters
from stability.xiong2025_leader import ArmParameters, leader_bounds

#: DFTO steps, the last one the reference (a 2e-4 follower step needs multiples of 1e-4 / k).
OBSERVER_STEPS = (1e-4, 5e-5, 2.5e-5)
#: Follower steps (each an even multiple of the finest DFTO step), the last one the reference.
FOLLOWER_STEPS = (4e-4, 2e-4, 1e-4)


def _subsample(run: ObserverRun, every: int) -> ObserverRun:
    return ObserverRun(run.t[::every], run.x0[::every], run.r[::every], run.xhat[::every], run.u0[::every], run.dt)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--horizon", type=float, default=2.0)
    args = parser.parse_args()
    params = theorem1_observer_gains(XIONG2025_NETWORK, xiong2025_parameters(1),
                                     leader=leader_bounds(ArmParameters(), 1))
    setting = ConsensusSetting(params=params, scenario=1, initial="a")
    finest = OBSERVER_STEPS[-1]
    print(f"stage 1, leader and DFTO (Theorem 1's gains, c_3 = {params.c_n:.1f}, γ_3 = {params.gamma[2]:.1f}); "
          f"horizon {args.horizon:g} s; errors over the last quarter")
    print(f"{'dt_observer':>12}{'diverged at':>13}{'CPU s':>8}{'max|x̂01-x01|':>15}{'max|x̂02-x02|':>15}")
    runs = {}
    for dt in OBSERVER_STEPS:
        start = time.process_time()
        run = simulate_observer(setting, dt=dt, t_end=args.horizon, record_dt=finest if dt == finest else dt)
        cpu = time.process_time() - start
        runs[dt] = run
        if run.diverged_at is not None:
            print(f"{dt:>12g}{run.diverged_at:>13.4f}{cpu:>8.1f}{'—':>15}{'—':>15}")
            continue
        late = run.t >= 0.75 * args.horizon
        error = np.abs(run.estimation_error[late]).max(axis=(0, 1))
        print(f"{dt:>12g}{'—':>13}{cpu:>8.1f}{error[0]:>15.3g}{error[1]:>15.3g}")
    observer = runs[finest]
    print(f"\nstage 2, followers and the four laws, driven by the DFTO at {finest:g}")
    print(f"{'dt':>12}{'CPU s':>8}{'ASDE max|e1|':>14}{'ASDE ΣITAE':>12}{'max dev. x_i1':>15}")
    outputs = {}
    rows = []
    for dt in FOLLOWER_STEPS:
        start = time.process_time()
        run = simulate_followers(setting, _subsample(observer, int(round(dt / 2 / finest))), dt=dt, record_dt=0.01)
        cpu = time.process_time() - start
        metrics = consensus_metrics(run)
        late = run.t >= 0.75 * args.horizon
        outputs[dt] = run.x[..., 0]
        rows.append((dt, cpu, float(np.abs(run.tracking_error[late][:, 0]).max()), sum(metrics.controllers["asde"].itae)))
    for dt, cpu, error, itae in rows:
        deviation = float(np.abs(outputs[dt] - outputs[FOLLOWER_STEPS[-1]]).max())
        print(f"{dt:>12g}{cpu:>8.1f}{error:>14.4g}{itae:>12.4f}{deviation:>15.3g}")


if __name__ == "__main__":
    main()
