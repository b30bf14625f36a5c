"""Monte Carlo draws alone against batched (``simulate_certificates``), side by side in one run.

For each scenario that batches its draws (docs/simulation.md, "Many draws at once"), the shipped
Monte Carlo's setting on a short horizon: one draw through ``simulate_certificate`` (what a campaign
task did before batching), then ``B`` draws through one ``simulate_certificates`` call. CPU seconds
per draw, scaled to the shipped campaign's horizon (the cost is linear in the steps), and the
process's peak resident memory so far (batches run in increasing size, so it is the largest
one's at this horizon; the records grow with the horizon, docs/simulation.md). The last column
says whether every batched draw's metrics equal its own run's (``wall_time_s`` aside; compared
for the first three draws).

Usage::

    python benchmarks/batched_draws.py                 # horizon 0.5 s, batches 10 and 100 (about 2 min)
    python benchmarks/batched_draws.py --horizon 1 --batches 25 50 100
"""

from __future__ import annotations

import argparse
import copy
import time
import tomllib
import resource
from collections.abc import Callable
from typing import Any

import numpy as np

from lmi_design.campaign.task import rebase
from lmi_design.designs import attitude_selftriggered, bipartite_switching, consensus_asde
from lmi_design.registry import example_text
from sims import bipartite_certificate, wu2025_certificate, xiong2025_certificate
from sims.kang2025_cases import KANG2025_P0


def _xiong() -> tuple[Callable[[int], Any], Any, dict, float]:
    table = tomllib.loads(example_text("consensus-asde", "1a"))
    table["simulation"] = {"dt": 2e-4, "dt_observer": 5e-5}
    base = consensus_asde.design(consensus_asde.ConsensusAsdeSpec.from_dict(table))

    def draw(seed: int) -> Any:
        moved = copy.deepcopy(table)
        moved["simulation"]["xhat_initial"] = np.random.default_rng(seed).uniform(-2, 2, (5, 3)).tolist()
        return rebase(base, "consensus-asde", moved)

    return draw, xiong2025_certificate, {"controllers": ()}, 20.0


def _wu() -> tuple[Callable[[int], Any], Any, dict, float]:
    base = attitude_selftriggered.design(attitude_selftriggered.AttitudeSelftriggeredSpec.from_dict({}))

    def draw(seed: int) -> Any:
        rates = np.random.default_rng(seed).uniform(-0.3, 0.3, (4, 3)).tolist()
        return base.replace(problem={**base.problem, "initial": {**base.problem["initial"], "rates": rates}})

    return draw, wu2025_certificate, {"baseline": False}, 20.0


def _kang() -> tuple[Callable[[int], Any], Any, dict, float]:
    spec = bipartite_switching.BipartiteSwitchingSpec.from_dict(tomllib.loads(example_text("bipartite-switching")))
    base = bipartite_switching.design(spec)

    def draw(seed: int) -> Any:
        offset = np.random.default_rng(seed).uniform(-1, 1, np.shape(KANG2025_P0))
        return base.replace(problem={**base.problem, "simulation": {"p0": (np.array(KANG2025_P0) + offset).tolist()}})

    return draw, bipartite_certificate, {"comparisons": False}, 18.0


SCENARIOS = {"xiong2025 (DFTO alone)": _xiong, "wu2025 (no FAETC)": _wu, "kang2025 (no comparisons)": _kang}


def _without_wall(metrics: dict) -> dict:
    return {key: value for key, value in metrics.items() if key != "wall_time_s"}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--horizon", type=float, default=0.5, help="simulated seconds per draw")
    parser.add_argument("--batches", type=int, nargs="+", default=[10, 100])
    args = parser.parse_args()
    print(f"horizon {args.horizon:g} s per draw; CPU s per draw scaled to the campaign's horizon")
    print(f"{'scenario':<28}{'draws':>6}{'per draw [s]':>14}{'speed-up':>10}{'peak RSS MB':>12}{'same metrics':>14}")
    for name, make in SCENARIOS.items():
        draw, module, options, campaign_horizon = make()
        scale = campaign_horizon / args.horizon
        start = time.process_time()
        alone = [module.simulate_certificate(draw(seed), t_end=args.horizon, **options).metrics for seed in range(3)]
        single = (time.process_time() - start) / 3 * scale
        print(f"{name:<28}{'1':>6}{single:>14.2f}{'1.0':>10}{'—':>12}{'—':>14}")
        for size in args.batches:
            certificates = [draw(seed) for seed in range(size)]
            start = time.process_time()
            batched = module.simulate_certificates(certificates, t_end=args.horizon, **options)
            cpu = (time.process_time() - start) / size * scale
            peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024  # the process's, so far
            same = all(_without_wall(a) == _without_wall(b) for a, b in zip(batched, alone))
            print(f"{'':<28}{size:>6}{cpu:>14.2f}{single / cpu:>10.1f}{peak:>12.0f}{str(same):>14}")


if __name__ == "__main__":
    main()
