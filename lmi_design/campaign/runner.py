"""Run a campaign on Dask: a local cluster by default, or an existing scheduler unchanged.

Each task is :func:`~lmi_design.campaign.task.run_points` on ``batch`` points (one by default;
more pays for tiny tasks, and lets a scenario integrate many draws in one vectorised run). At most
a few tasks per worker thread are in flight at once (a million-point campaign needs no million
futures), and each task's rows are written to the table as soon as it returns. Dask re-runs a lost
worker's tasks (``distributed.scheduler.allowed-failures``); a task that loses its worker more
often than that has its points recorded as ``lost`` and the campaign goes on.

The local default is a ``LocalCluster`` of worker *processes*, one thread each, as many as the
machine has cores: the tasks are Python-heavy (cvxpy's canonicalisation, RK4 loops), so threads in
one process would queue on the interpreter lock.
"""

from __future__ import annotations

import dataclasses
import hashlib
import importlib
import importlib.util
import inspect
import itertools
import os
import socket
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from lmi_design.campaign.points import CampaignPoint, canonical_json, expand_points
from lmi_design.campaign.progress import Progress
from lmi_design.campaign.spec import CampaignSpec, GridRange, integer_at_least, load_campaign
from lmi_design.campaign.store import ResultStore, columns_for
from lmi_design.campaign.task import PointResult, run_points
from stability import limits
from lmi_design.certificate import write_certificate
from lmi_design.registry import get_design
from stability.errors import SpecError

__all__ = ["CampaignRun", "run_campaign", "campaign_digest", "FORMATS"]

FORMATS = ("csv", "parquet")


@dataclass(frozen=True)
class CampaignRun:
    """What :func:`run_campaign` did.

    Attributes
    ----------
    folder, table : Path
        The output folder and ``results.csv`` (or ``.parquet``).
    total : int
        Points in the campaign (after ``limit``).
    skipped : int
        Points a resume found already done.
    counts : dict
        Rows per status in the whole table.
    checks : dict
        Per check: ``{"held": n, "violated": n, "missing": n}`` over the whole table.
    wall_s : float
        This run's wall time.
    ran : int
        Points run now.
    scheduler : str
        The scheduler's address (``inproc``/``tcp``) or the local cluster's.
    workers : int
        Worker threads the scheduler reported at the start.
    """

    folder: Path
    table: Path
    total: int
    skipped: int
    counts: dict
    checks: dict
    wall_s: float
    ran: int
    scheduler: str
    workers: int

    @property
    def violations(self) -> int:
        """Rows where a check was violated."""
        return sum(c["violated"] for c in self.checks.values())


#: A ``range`` axis of at most this many values (the longest ``values`` list the default limits
#: admit) is digested as the list of its values, as when ranges were expanded: the digest of every
#: such campaign is unchanged, and its folders resume. A longer one is digested by
#: ``{"range": [start, stop, num]}``, the same campaign in three numbers: listing 10⁹ values to hash
#: them would take minutes.
LISTED_RANGE = 100_000


def _digested_values(values: Any) -> Any:
    if isinstance(values, GridRange) and len(values) > LISTED_RANGE:
        return {"range": [values.start, values.stop, values.num]}
    return list(values)


def campaign_digest(spec: CampaignSpec) -> str:
    """``sha256:`` of the whole campaign (its folder is refused to another campaign on resume).

    ``batch`` is left out: how the points are cut into tasks does not change what they are. A long
    ``range`` axis is digested by its three numbers (:data:`LISTED_RANGE`).

    Examples
    --------
    >>> table = {"campaign": {"design": "delay-stability"}, "grid": [{"key": "system.h", "range": [1.0, 2.0, 3]}]}
    >>> listed = {"campaign": {"design": "delay-stability"}, "grid": [{"key": "system.h", "values": [1.0, 1.5, 2.0]}]}
    >>> campaign_digest(CampaignSpec.from_dict(table)) == campaign_digest(CampaignSpec.from_dict(listed))
    True
    """
    table = dataclasses.asdict(spec)
    del table["batch"]
    for entry, axis in zip(table["grid"], spec.grid):
        entry["values"] = _digested_values(axis.values)
    return "sha256:" + hashlib.sha256(canonical_json(table).encode()).hexdigest()


def _check_simulate_options(spec: CampaignSpec) -> None:
    if spec.run == "design":
        return
    entry = get_design(spec.design)
    if entry.scenario is None:
        raise SpecError("campaign.run", f"design {spec.design!r} has no simulation scenario")
    accepted = set(inspect.signature(importlib.import_module(entry.scenario).simulate_certificate).parameters)
    accepted -= {"certificate", "out_dir", "progress"}
    unknown = sorted(set(spec.simulate) - accepted)
    if unknown:
        raise SpecError(f"simulate.{unknown[0]}", f"not an option of {spec.design}'s simulation; expected one of "
                                                  f"{', '.join(sorted(accepted))}")


def _check_values(spec: CampaignSpec, values: dict) -> dict[str, str]:
    out = {}
    for check in spec.checks:
        bound = values.get(check.bound) if isinstance(check.bound, str) else check.bound
        horizon = values.get(check.horizon) if check.horizon is not None else None
        out[f"check.{check.name}"] = check.verdict(values.get(check.measured), bound, horizon)
    return out


def _row(spec: CampaignSpec, point: CampaignPoint, result: PointResult, certificate_path: str | None) -> dict:
    row: dict[str, Any] = {"point": point.index, "digest": point.digest, "status": result.status,
                           "reason": result.reason, **dict(point.inputs),
                           "draw": point.index % spec.draws if spec.draws else None, "seed": point.seed,
                           "draws": dict(point.draws) or None}
    row.update({name: result.values.get(name) for name in spec.outputs})
    row.update(_check_values(spec, result.values))
    row.update({"certificate_digest": result.certificate_digest, "certificate": certificate_path,
                "worker": result.worker, "values": result.values})
    row.update({k: round(v, 6) for k, v in result.timings.items()})
    return row


def _base_certificate(spec: CampaignSpec, folder: Path) -> Any:
    """The base design of a ``design_once`` campaign: ``folder/base_certificate.json`` if a resume
    finds it (and it verifies), else designed now (the caller writes it there)."""
    from lmi_design.campaign.task import rebase
    from lmi_design.certificate import read_certificate
    from lmi_design.pipeline import design_config
    from lmi_design.verify import verify
    from stability.errors import InfeasibleError

    path = folder / "base_certificate.json"
    if path.exists():
        certificate = read_certificate(path)
        if certificate.design == spec.design and verify(certificate).verified:
            return certificate
    outcome = design_config(spec.design, spec.base, solver=spec.solver)
    if outcome.certificate is None:
        raise InfeasibleError(f"design_once: the base config of {spec.design} is not certified: {outcome.message}")
    rebase(outcome.certificate, spec.design, spec.base)  # the design must support rebasing (SpecError if not)
    return outcome.certificate


def _reachable(scheduler: str) -> None:
    """A fast, clear error for an address nobody listens on (distributed would retry until its timeout)."""
    if not isinstance(scheduler, str) or "://" not in scheduler:
        raise SpecError("--scheduler", f"expected an address like tcp://host:8786, got {scheduler!r}")
    protocol, rest = scheduler.split("://", 1)
    if protocol not in ("tcp", "tls"):
        return  # other transports (inproc, ucx) are left to distributed
    host, _, port = rest.rpartition(":")
    try:
        socket.create_connection((host.strip("[]"), int(port)), timeout=5.0).close()
    except (OSError, ValueError) as exc:
        raise SpecError("--scheduler", f"cannot reach a Dask scheduler at {scheduler!r} ({exc})") from exc


#: The Dask setting the local cluster unsets for its workers (:func:`_client`); a user's cluster
#: can do the same (docs/campaigns.md).
_MALLOC_KEY = "distributed.nanny.pre-spawn-environ.MALLOC_TRIM_THRESHOLD_"


def _client(scheduler: str | None, workers: int | None) -> tuple[Any, Any]:
    from distributed import Client, LocalCluster

    if scheduler is not None:
        try:
            return Client(scheduler, timeout="20s"), None
        except (OSError, TimeoutError) as exc:
            raise SpecError("--scheduler", f"cannot reach a Dask scheduler at {scheduler!r} ({exc})") from exc
    import dask

    n = workers if workers is not None else (os.cpu_count() or 1)
    # the scheduler's HTTP server on a free port: two campaigns may run side by side. Dask's nanny
    # starts workers with MALLOC_TRIM_THRESHOLD_ = 65536 (distributed.yaml), which turns off glibc's
    # dynamic mmap threshold: every temporary above 128 KiB is then mapped and page-faulted afresh,
    # and a batched Monte Carlo task (arrays of a hundred draws) took 3.2x the CPU. A task here holds
    # no data between calls, so the workers get glibc's default (docs/campaigns.md, Execution).
    # A nanny also leaves the variable in its own process's environment, which later workers
    # inherit: kept out while this cluster's workers are spawned.
    leaked = os.environ.pop("MALLOC_TRIM_THRESHOLD_", None)
    try:
        with dask.config.set({_MALLOC_KEY: None}):
            cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=":0")
    finally:
        if leaked is not None:
            os.environ["MALLOC_TRIM_THRESHOLD_"] = leaked
    return Client(cluster), cluster


def run_campaign(campaign: CampaignSpec | str | os.PathLike, out: str | os.PathLike, *,
                 scheduler: str | None = None, workers: int | None = None, resume: bool = False,
                 limit: int | None = None, fmt: str = "csv", batch: int | None = None,
                 progress: Callable[[Progress], None] | None = None,
                 note: Callable[[str], None] | None = None) -> CampaignRun:
    """Run every point of ``campaign`` (or its first ``limit``) and stream the rows to ``out``.

    Parameters
    ----------
    campaign : CampaignSpec or path
        The campaign, or its TOML file.
    out : path
        The output folder: ``results.csv``, ``campaign.json``, ``certificates/``.
    scheduler : str, optional
        Address of an existing Dask scheduler (``tcp://host:8786``); default a local cluster.
    workers : int, optional
        Worker processes of the local cluster (default: the machine's cores).
    resume : bool
        Continue the table in ``out``, skipping every point already in it.
    limit : int, optional
        Run only the points with index below ``limit``.
    fmt : {"csv", "parquet"}
        ``parquet`` also writes ``results.parquet`` at the end.
    batch : int, optional
        Points per task (default the campaign's ``batch``): :func:`~lmi_design.campaign.task.run_points`
        runs them in one task, and integrates their draws together where the scenario can.
    progress : callable, optional
        Called with a :class:`Progress` after every point.
    note : callable, optional
        Called with a line of text before the slow steps (the base design, the cluster's start).

    Raises
    ------
    SpecError
        Bad campaign, a folder holding other results, an unreachable scheduler, bad options.
    """
    spec = campaign if isinstance(campaign, CampaignSpec) else load_campaign(campaign)
    if fmt not in FORMATS:
        raise SpecError("--format", f"expected one of {', '.join(FORMATS)}, got {fmt!r}")
    for value, option, meaning in ((limit, "--limit", ""), (workers, "--workers", ""),
                                   (batch, "--batch", " (points per task)")):
        if value is not None:
            integer_at_least(value, option, 1, meaning)
    if scheduler is not None and workers is not None:
        raise SpecError("--workers", "sizes the local cluster only; an existing scheduler keeps its workers")
    if fmt == "parquet":
        importlib.util.find_spec("pyarrow") or _no_pyarrow()
    _check_simulate_options(spec)
    total = spec.n_points if limit is None else min(limit, spec.n_points)
    points = itertools.islice(expand_points(spec), total)
    if scheduler is not None:
        _reachable(scheduler)  # before the folder exists: a typo in the address leaves nothing behind
    ResultStore.check_folder(out, resume=resume)
    base = None
    if spec.design_once:
        # before the table exists: a base config that is not certified leaves no folder behind
        if note is not None:
            note(f"designing the base config of {spec.design} once (design_once) …")
        base = _base_certificate(spec, Path(out))
    store = ResultStore(out, columns_for(spec), campaign_digest(spec), resume=resume)
    if base is not None:
        write_certificate(base, store.folder / "base_certificate.json")
    started = time.perf_counter()
    skipped = ran = failed = infeasible = 0

    def next_point() -> CampaignPoint | None:
        nonlocal skipped
        for point in points:
            if point.digest in store.done:
                skipped += 1
                continue
            return point
        return None

    def next_chunk(first: CampaignPoint | None = None) -> list[CampaignPoint]:
        # `size` points not yet done (fewer at the end): one task
        chunk = [first] if first is not None else []
        while len(chunk) < size and (point := next_point()) is not None:
            chunk.append(point)
        return chunk

    size = spec.batch if batch is None else batch
    first = next_point()
    client = cluster = None
    address, threads = "none (nothing to run)", 0
    try:
        if first is not None:
            # the cluster only when there is work: a resume with nothing left starts none
            if note is not None:
                note(f"connecting to {scheduler} …" if scheduler else "starting a local Dask cluster …")
            client, cluster = _client(scheduler, workers)
            from distributed import as_completed

            address = client.scheduler.address if client.scheduler is not None else "?"
            threads = max(sum(client.nthreads().values()), 1)
            pending, in_flight = as_completed(), {}
            # one copy of the base certificate per worker, not one per task
            shared = client.scatter(base, broadcast=True) if base is not None else None

            def submit(chunk: list[CampaignPoint]) -> None:
                head = chunk[0]
                key = f"points-{head.index}-{len(chunk)}-{head.digest[7:23]}"
                future = client.submit(run_points, chunk, shared, limits=limits.current(), key=key, pure=False)
                in_flight[future.key] = chunk
                pending.add(future)

            if note is not None and size > 1:
                note(f"{size} points a task on {threads} worker thread(s): the bar moves a task at a time …")
            submit(next_chunk(first))
            # a few tasks per worker thread in flight (two when each is a batch of many points)
            while len(in_flight) < (4 if size == 1 else 2) * threads and (chunk := next_chunk()):
                submit(chunk)
            for future in pending:
                chunk = in_flight.pop(future.key)
                try:
                    results = future.result()
                except Exception as exc:  # noqa: BLE001 — a lost worker (KilledWorker) or a scheduler error
                    results = [PointResult(index=point.index, digest=point.digest, status="lost",
                                           reason=f"{type(exc).__name__}: {exc}") for point in chunk]
                finally:
                    future.release()
                for point, result in zip(chunk, results):
                    path = None
                    if result.certificate is not None:
                        path = f"certificates/{result.certificate_digest.split(':')[-1][:16]}.json"
                        write_certificate(result.certificate, store.folder / path)
                    store.append(_row(spec, point, result, path))
                    ran += 1
                    # a design the conditions refuse is an answer of the campaign, not a failure of it
                    infeasible += result.status == "infeasible"
                    failed += result.status not in ("ok", "infeasible")
                if progress is not None:
                    progress(Progress(total=total, skipped=skipped, done=ran, failed=failed,
                                      elapsed=time.perf_counter() - started, infeasible=infeasible))
                if chunk := next_chunk():
                    submit(chunk)
    finally:
        store.close()
        if client is not None:
            client.close()
        if cluster is not None:
            cluster.close()
    if progress is not None and ran == 0:
        progress(Progress(total=total, skipped=skipped, done=0, failed=0, elapsed=time.perf_counter() - started))
    rows = store.rows()
    counts: dict[str, int] = {}
    for row in rows:
        counts[row["status"]] = counts.get(row["status"], 0) + 1
    checks = {c.name: {k: sum(row[f"check.{c.name}"] == k for row in rows) for k in ("held", "violated", "missing")}
              for c in spec.checks}
    table = store.write_parquet() if fmt == "parquet" else store.path
    return CampaignRun(folder=store.folder, table=table, total=total, skipped=skipped, counts=counts, checks=checks,
                       wall_s=time.perf_counter() - started, ran=ran, scheduler=address, workers=threads)


def _no_pyarrow() -> None:
    raise SpecError("--format", "parquet needs pyarrow (pip install pyarrow); it is not installed")
