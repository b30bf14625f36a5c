"""Campaign throughput: points per second on local clusters of 1, 2 and 4 workers and on a Dask
cluster of separate processes on loopback, side by side in one run.

Two campaigns, both small and fast so that the per-task overhead shows:

* ``design``: formation-uav-ugv designs (closed form, about 30 ms each) over a grid of 48 points;
* ``simulate``: the same design once, then 24 seeded draws of the UGVs' start, each verified and
  simulated for 1 s (about 0.3 s each).

Each runs one point a task, and (the last two rows) eight points a task (``batch = 8``).
Columns: points, wall time, points per second, the summed task time, and the overhead per task,
``(wall × workers − Σ task time) / points``: the time a worker spends on anything but the task
(scheduling, serialisation, the result's row and certificate written by the client), plus the
cluster's start-up spread over the points. The start-up column is a separate measurement of a
local cluster of that size starting and stopping (it is inside the local rows' wall time). The
loopback cluster is a ``dask scheduler`` and two ``dask worker`` processes started here, as a user's
cluster would be; its start-up is not counted.

Usage::

    python benchmarks/campaign_throughput.py            # about 2 minutes on 2 cores
"""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from lmi_design.campaign import CampaignSpec, run_campaign
from lmi_design.campaign.runner import _client
from lmi_design.campaign.store import ResultStore

DESIGN = {"campaign": {"name": "bench-design", "design": "formation-uav-ugv", "run": "design"},
          "grid": [{"key": "ugv.saturation", "range": [4.0, 9.0, 12]}, {"key": "uav.mu4", "values": [1.5, 2.0, 2.5, 3.0]}]}
SIMULATE = {"campaign": {"name": "bench-simulate", "design": "formation-uav-ugv", "run": "simulate",
                         "design_once": True, "seed": 1},
            "random": {"draws": 24, "vary": [{"key": "initial.ugv_velocities", "distribution": "uniform",
                                              "low": -0.3, "high": 0.3}]},
            "simulate": {"t_end": 1.0}}


def _loopback(folder: Path) -> tuple[str, list[subprocess.Popen]]:
    scheduler_file = folder / "scheduler.json"
    processes = [subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_scheduler", "--host", "127.0.0.1",
                                   "--port", "0", "--no-dashboard", "--scheduler-file", str(scheduler_file)],
                                  start_new_session=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)]
    while not scheduler_file.exists():
        time.sleep(0.1)
    address = json.loads(scheduler_file.read_text())["address"]
    # the workers as docs/campaigns.md tells a user to start them: glibc's malloc defaults, as the
    # local cluster's (lmi_design.campaign.runner._client)
    environment = {key: value for key, value in os.environ.items() if key != "MALLOC_TRIM_THRESHOLD_"}
    environment["DASK_DISTRIBUTED__NANNY__PRE_SPAWN_ENVIRON"] = "{'MALLOC_TRIM_THRESHOLD_': None}"
    for _ in range(2):
        processes.append(subprocess.Popen([sys.executable, "-m", "distributed.cli.dask_worker", address, "--nthreads",
                                           "1", "--no-dashboard"], start_new_session=True, env=environment,
                                          stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
    from distributed import Client

    with Client(address) as client:
        client.wait_for_workers(2, timeout=120)
    return address, processes


def _startup(workers: int) -> float:
    started = time.perf_counter()
    client, cluster = _client(None, workers)  # the campaign's own local cluster
    client.close()
    cluster.close()
    return time.perf_counter() - started


def _measure(table: dict, folder: Path, **where: object) -> tuple[int, float, float, int]:
    spec = CampaignSpec.from_dict(table)
    started = time.perf_counter()
    run = run_campaign(spec, folder, **where)
    wall = time.perf_counter() - started
    rows = ResultStore.read_rows(folder)
    assert {r["status"] for r in rows} == {"ok"}, {r["status"] for r in rows}
    return len(rows), wall, sum(float(r["total_s"]) for r in rows), run.workers


def main() -> None:
    root = Path(tempfile.mkdtemp(prefix="campaign_bench_"))
    header = (f"{'campaign':<10}{'cluster':<30}{'workers':>8}{'points':>8}{'wall [s]':>10}{'pts/s':>8}"
              f"{'Σ task [s]':>12}{'overhead/task [s]':>19}{'start-up [s]':>14}")
    lines = [header, "-" * len(header)]
    address, processes = _loopback(root)
    try:
        for name, table in (("design", DESIGN), ("simulate", SIMULATE)):
            settings = [(f"local, {n} process{'es' if n > 1 else ''}", {"workers": n}) for n in (1, 2, 4)]
            settings.append(("loopback scheduler", {"scheduler": address}))
            # eight points a task: the per-task overhead paid once for eight (no vectorised draws here,
            # formation-uav-ugv has no simulate_certificates)
            settings += [("local, 2 processes, batch 8", {"workers": 2, "batch": 8}),
                         ("loopback, batch 8", {"scheduler": address, "batch": 8})]
            for label, where in settings:
                folder = root / f"{name}-{label.replace(' ', '_').replace(',', '')}"
                points, wall, busy, workers = _measure(table, folder, **where)
                overhead = (wall * workers - busy) / points
                startup = _startup(where["workers"]) if "workers" in where else float("nan")
                lines.append(f"{name:<10}{label:<30}{workers:>8}{points:>8}{wall:>10.2f}{points / wall:>8.2f}"
                             f"{busy:>12.2f}{overhead:>19.3f}{startup:>14.2f}")
                shutil.rmtree(folder)
    finally:
        for process in processes:
            if process.poll() is None:
                os.killpg(process.pid, signal.SIGTERM)
            process.wait()
        shutil.rmtree(root, ignore_errors=True)
    print(f"machine: {os.cpu_count()} cores")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
