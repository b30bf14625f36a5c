"""One point, run: a pure function from :class:`CampaignPoint` to :class:`PointResult`.

:func:`run_point` never raises for a point's own trouble: bad input at that point, an infeasible
design, a refused verification, a solver error, a diverging simulation or any other exception
becomes a status and a reason, so that one point never stops a campaign. It writes no file (the
certificate comes back as text) and reads nothing but its argument, so Dask may run it anywhere,
retry it, or run it twice.
"""

from __future__ import annotations

import importlib
import math
import os
import socket
import time
import traceback
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from lmi_design.campaign.points import CampaignPoint
from stability.errors import GraphError, MatrixValidationError, SolverError, SpecError
from stability.limits import Limits, using

__all__ = ["PointResult", "run_point", "run_points", "flatten", "flatten_certificate", "STATUSES"]

#: Every status a row may have (``lost``: the worker died more often than Dask retries).
STATUSES = ("ok", "infeasible", "invalid", "not_verified", "diverged", "failed", "lost")


def _leaves(value: Any) -> int:
    if isinstance(value, (list, tuple)):
        return sum(_leaves(v) for v in value)
    return 1


def flatten(table: Any, prefix: str, *, max_list: int = 64) -> dict[str, Any]:
    """Dotted names of the scalar leaves (numbers, booleans, None, strings) of a nested table.

    Lists become ``name[i]`` (``name[i][j]`` for matrices) when they hold at most ``max_list``
    leaves; longer ones (trajectories, large matrices) are left out.

    Examples
    --------
    >>> flatten({"ugv": {"proposed": {"t": 51.4}}, "note": "x", "h": [1.0], "v": list(range(100))}, "m")
    {'m.ugv.proposed.t': 51.4, 'm.note': 'x', 'm.h[0]': 1.0}
    """
    out: dict[str, Any] = {}
    if isinstance(table, Mapping):
        for key, value in table.items():
            out.update(flatten(value, f"{prefix}.{key}", max_list=max_list))
    elif isinstance(table, (list, tuple)):
        if _leaves(table) <= max_list:
            for k, value in enumerate(table):
                out.update(flatten(value, f"{prefix}[{k}]", max_list=max_list))
    elif table is None or isinstance(table, (bool, int, float, str)):
        if isinstance(table, float) and not math.isfinite(table):
            table = str(table)  # CSV and JSON both keep inf/nan as text
        out[prefix] = table
    return out


def flatten_certificate(certificate: Any) -> dict[str, Any]:
    """A certificate's values a campaign can name: ``bounds.*``, ``gains.*`` and ``estimates.*``.

    An estimate (format 2.0: a number that is not a guarantee, ``{"value": ..., "reason": ...}``) is
    named by its name alone and gives its value; its reason is the design's, the same at every point.

    Examples
    --------
    >>> from types import SimpleNamespace
    >>> flatten_certificate(SimpleNamespace(bounds={"T": 2.0}, gains={"K": [[1.0]]},
    ...                                     estimates={"T_ob": {"value": 3.0, "reason": "not invariant"}}))
    {'bounds.T': 2.0, 'gains.K[0][0]': 1.0, 'estimates.T_ob': 3.0}
    """
    estimates = {name: entry.get("value") if isinstance(entry, Mapping) else entry
                 for name, entry in (getattr(certificate, "estimates", None) or {}).items()}
    return {**flatten(certificate.bounds, "bounds"), **flatten(certificate.gains, "gains"),
            **flatten(estimates, "estimates")}


@dataclass(frozen=True)
class PointResult:
    """What one point gave.

    Attributes
    ----------
    index, digest : int, str
        The point's position and spec digest.
    status : str
        One of :data:`STATUSES`.
    reason : str
        Empty for ``ok``; otherwise why (the design's message, the exception's text).
    values : dict
        Flattened ``bounds.*``, ``gains.*``, ``estimates.*`` and ``metrics.*`` (scalar leaves only).
    certificate : Certificate or None
        The certificate (the driver writes it to the certificates folder).
    timings : dict
        Seconds: ``design_s``, ``verify_s``, ``simulate_s``, ``total_s``.
    worker : str
        ``host:pid`` that ran it.
    """

    index: int
    digest: str
    status: str
    reason: str = ""
    values: dict = field(default_factory=dict)
    certificate: Any = field(default=None, repr=False)
    timings: dict = field(default_factory=dict)
    worker: str = ""

    def __post_init__(self) -> None:
        if self.status not in STATUSES:
            raise SpecError("status", f"expected one of {STATUSES}, got {self.status!r}")

    @property
    def certificate_digest(self) -> str | None:
        """The certificate's digest (None without one)."""
        return None if self.certificate is None else self.certificate.digest


def _worker() -> str:
    return f"{socket.gethostname()}:{os.getpid()}"


def rebase(certificate: Any, design: str, config: Mapping[str, Any]) -> Any:
    """The base design's certificate restated for the problem of ``config``, or ``None`` if infeasible there.

    A certificate is closed (every section is re-derived from its problem and decision), so the
    problem cannot simply be swapped: a design with decision variables restates its sections for
    the new problem around the same decision (``DesignEntry.restate``); a closed-form design, whose
    certificate is a function of its problem, is designed again, and its gains must be the base's.
    Nothing here says the kept decision suits the new problem: the caller must verify the result.

    Raises
    ------
    SpecError
        The point's gains differ from the base's (the campaign varies what the gains depend on), or
        the design's problem is not its spec's ``to_dict()`` (design once does not apply).
    """
    from lmi_design.designs._common import same_json
    from lmi_design.pipeline import design_config, spec_from_config
    from lmi_design.registry import get_design

    entry = get_design(design)
    if entry.restate is None:
        outcome = design_config(design, config)
        if outcome.certificate is None:
            return None
        if not same_json(outcome.certificate.gains, certificate.gains):
            raise SpecError("campaign.design_once", f"{design}: this point's gains differ from the base design's, so "
                                                    "the campaign varies what the gains depend on (design_once = false)")
        return outcome.certificate
    spec = spec_from_config(design, config)
    if set(spec.to_dict()) != set(certificate.problem):
        raise SpecError("campaign.design_once", f"{design}'s certificate problem is not its config's spec "
                                                f"(keys {sorted(certificate.problem)} vs {sorted(spec.to_dict())})")
    return entry.restate(certificate, spec)


def _simulator(point: CampaignPoint) -> Any:
    from lmi_design.registry import get_design

    return importlib.import_module(get_design(point.design).scenario)


class _Point:
    """One point on its way through :func:`run_points`: designed (or rebased), verified, then simulated.

    Each stage either leaves the point pending (``self.done`` None) or settles it with a
    :class:`PointResult`; a point's own trouble never escapes as an exception.
    """

    def __init__(self, point: CampaignPoint) -> None:
        self.point = point
        self.timings = {"design_s": 0.0, "verify_s": 0.0, "simulate_s": 0.0}
        self.kept: dict[str, Any] = {}  # what the result keeps: the values and the certificate
        self.done: PointResult | None = None

    @property
    def certificate(self) -> Any:
        return self.kept.get("certificate")

    @property
    def simulates(self) -> bool:
        return self.done is None and self.point.run in ("simulate", "both")

    def settle(self, status: str, reason: str = "", **extra: Any) -> None:
        # the point's own stages: in a batch, the time spent on the other points is not its own
        self.timings["total_s"] = sum(self.timings.values())
        self.done = PointResult(index=self.point.index, digest=self.point.digest, status=status, reason=reason,
                                timings=dict(self.timings), worker=_worker(), **extra)

    def guarded(self, stage: Any, *args: Any) -> None:
        try:
            stage(*args)
        except (SpecError, GraphError, MatrixValidationError) as exc:
            self.settle("invalid", f"{type(exc).__name__}: {exc}")
        except SolverError as exc:
            self.settle("failed", f"SolverError: {exc}")
        except Exception as exc:  # noqa: BLE001 — any other trouble of this point is recorded, not raised
            where = traceback.extract_tb(exc.__traceback__)[-1]
            self.settle("failed", f"{type(exc).__name__}: {exc} (at {os.path.basename(where.filename)}:{where.lineno})")

    def design(self, base_certificate: Any, verified: dict[str, Any]) -> None:
        from lmi_design.pipeline import design_config
        from lmi_design.verify import verify

        point, started = self.point, time.perf_counter()
        if base_certificate is not None:
            certificate = rebase(base_certificate, point.design, point.config)
            if certificate is None:
                self.timings["design_s"] = time.perf_counter() - started
                self.settle("infeasible", "the point's conditions fail (designed again: a closed-form design)")
                return
        else:
            outcome = design_config(point.design, point.config, solver=point.solver)
            if outcome.certificate is None:
                self.timings["design_s"] = time.perf_counter() - started
                self.settle("infeasible", outcome.message)
                return
            certificate = outcome.certificate
        self.timings["design_s"] = time.perf_counter() - started
        self.kept = {"values": flatten_certificate(certificate), "certificate": certificate}
        if point.run in ("design", "both") or base_certificate is not None:
            mark = time.perf_counter()
            # Verification is a function of the certificate alone: points of one task whose
            # certificates are identical (same digest) share one report.
            report = verified.get(certificate.digest)
            if report is None:
                report = verified[certificate.digest] = verify(certificate)
            self.timings["verify_s"] = time.perf_counter() - mark
            if not report.verified:
                self.settle("not_verified", f"{report.verdict.value}: {report.message}", **self.kept)
                return
        if not self.simulates:
            self.settle("ok", **self.kept)

    def simulate_alone(self) -> None:
        mark = time.perf_counter()
        simulated = _simulator(self.point).simulate_certificate(self.certificate, out_dir=None,
                                                                **self.point.simulate_options)
        self.finish(dict(simulated.metrics), time.perf_counter() - mark)

    def finish(self, metrics: dict, seconds: float) -> None:
        self.timings["simulate_s"] = seconds
        self.kept["values"].update(flatten(metrics, "metrics"))
        if metrics.get("diverged") is True:
            self.settle("diverged", f"the simulation diverged at t = {metrics.get('diverged_at')}", **self.kept)
        else:
            self.settle("ok", **self.kept)


def run_points(points: Sequence[CampaignPoint], base_certificate: Any = None, *,
               limits: Limits | None = None) -> list[PointResult]:
    """Run several points in one task: each designed (or rebased) and verified on its own, then the
    ones to simulate simulated together.

    When the design's scenario module offers ``simulate_certificates(certificates, **options)``
    (one vectorised integration of many draws, equal to its ``simulate_certificate`` run by run up
    to rounding), the verified points that share their ``[simulate]`` options go through it in one
    call; each gets ``simulate_s`` = the call's time shared equally. If that call raises, each
    point is simulated alone, so that one point's trouble is its own row. Without it, each point is
    simulated alone (:func:`run_point` then does the same as here).

    Examples
    --------
    >>> from lmi_design.campaign.spec import CampaignSpec
    >>> from lmi_design.campaign.points import expand_points
    >>> spec = CampaignSpec.from_dict({"campaign": {"design": "formation-uav-ugv"},
    ...                                "grid": [{"key": "ugv.R_in", "values": [3.0, 7.0]}]})
    >>> [r.status for r in run_points(list(expand_points(spec)))]
    ['ok', 'invalid']

    ``limits`` (the caller's :func:`stability.limits.current`) applies to the points here, in
    whichever process runs them.
    """
    if limits is not None:
        # the driver's limits (flags such as --max-agents) live in its context; a worker starts with
        # the defaults, so the task carries them
        with using(limits):
            return run_points(points, base_certificate)
    stages = [_Point(point) for point in points]
    verified: dict[str, Any] = {}
    for stage in stages:
        stage.guarded(stage.design, base_certificate, verified)
    groups: dict[tuple[str, str], list[_Point]] = {}
    for stage in stages:
        if stage.simulates:
            groups.setdefault((stage.point.design, stage.point.simulate_json), []).append(stage)
    for group in groups.values():
        batched = getattr(_simulator(group[0].point), "simulate_certificates", None) if len(group) > 1 else None
        if batched is not None:
            mark = time.perf_counter()
            try:
                metrics = batched([s.certificate for s in group], **group[0].point.simulate_options)
                if len(metrics) != len(group):
                    raise RuntimeError(f"simulate_certificates returned {len(metrics)} results for {len(group)} "
                                       "certificates")
            except Exception:  # noqa: BLE001 — then each point alone, so that the trouble is its own row
                batched = None
            else:
                share = (time.perf_counter() - mark) / len(group)
                for stage, values in zip(group, metrics):
                    stage.guarded(stage.finish, dict(values), share)
        if batched is None:
            for stage in group:
                stage.guarded(stage.simulate_alone)
    return [stage.done for stage in stages]


def run_point(point: CampaignPoint, base_certificate: Any = None) -> PointResult:
    """Design (and verify, and simulate, as ``point.run`` says) one point.

    With ``base_certificate`` (campaigns with ``design_once``) nothing is designed: the base
    certificate is :func:`rebase`-d onto the point's config and verified from scratch; only a
    VERIFIED one is simulated.

    Examples
    --------
    >>> from lmi_design.campaign.spec import CampaignSpec
    >>> from lmi_design.campaign.points import expand_points
    >>> (point,) = expand_points(CampaignSpec.from_dict({"campaign": {"design": "formation-uav-ugv"}}))
    >>> result = run_point(point)
    >>> result.status, result.values.get("bounds.estimator_time")
    ('ok', 3.1416)
    """
    return run_points([point], base_certificate)[0]
