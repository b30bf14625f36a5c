"""Scenario of the ``attitude-selftriggered`` design: simulate a certificate's problem with every scheme.

The certificate's ``problem`` is an :class:`stability.wu2025_problem.AttitudeProblem` (plus a
``[simulation]`` table: ``t_end``, default 20 s, and ``dt``, default 1 ms, the paper's). Two runs
on the same grid:

* the proposed law (:mod:`sims.wu2025_law`) with the three update rules of
  :func:`sims.wu2025_loop.default_rules` (``stm``, ``etm``, ``ttm``), one batch;
* the baseline FAETC (:mod:`sims.wu2025_faetc`) with its relative-threshold trigger (``faetc``).

``metrics.json`` (:func:`sims.wu2025_metrics.attitude_metrics`) has, per scheme, the §4
indicators, the executions, the DTR, the shortest inter-execution times, the largest constraint
violation after ``T``, the gaps against (37); next to them the paper's Tables 1 and 2 and the
measured convergence time against Lemma 1's (unproved) ``t_max``. Figures after Figs. 2–13
(:mod:`sims.wu2025_plots`).
"""

from __future__ import annotations

import json
import os
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

from sims.record import stderr_progress, write_run
from sims.wu2025_loop import AttitudeRun, simulate_attitude
from sims.wu2025_metrics import PAPER_TABLE1, PAPER_TABLE2, attitude_metrics
from stability._checks import in_sequence, item_sequence
from stability.errors import SpecError
from stability.wu2025_parameters import wu2025_settling_bound
from stability.wu2025_problem import AttitudeProblem

__all__ = ["AttitudeResult", "DEFAULT_T_END", "DEFAULT_DT", "simulate_certificate", "simulate_certificates",
           "simulate_problem", "summary"]

DESIGN_NAME = "attitude-selftriggered"
#: The paper's horizon [s] (its time-triggered count is 20 001 at 1 ms).
DEFAULT_T_END = 20.0
#: The paper's fixed step [s].
DEFAULT_DT = 1e-3
_RECORD_EVERY = 10


@dataclass(frozen=True)
class AttitudeResult:
    """What :func:`simulate_certificate` returns: the merged run, ``metrics.json`` and the files written."""

    run: AttitudeRun
    metrics: dict
    paths: tuple[Path, ...]


def simulate_problem(problem: AttitudeProblem, *, t_end: float = DEFAULT_T_END, dt: float = DEFAULT_DT,
                     baseline: bool = True, progress: Callable[[str], None] | None = None) -> AttitudeRun:
    """The proposed law under ``stm``/``etm``/``ttm`` and (``baseline``) the FAETC, merged into one run."""
    say = progress or (lambda message: None)
    say("proposed law: stm, etm, ttm")
    run = simulate_attitude(problem, t_end=t_end, dt=dt, record_every=_RECORD_EVERY, progress=progress)
    if not baseline:
        return run
    say("baseline: FAETC")
    return _with_baseline(run, _baseline(problem, t_end=t_end, dt=dt, progress=progress))


def _baseline(problem: AttitudeProblem, *, t_end: float, dt: float,
              progress: Callable[[str], None] | None = None) -> AttitudeRun:
    """The baseline FAETC's run (scheme ``faetc``)."""
    from sims.wu2025_faetc import FaetcLaw

    law = FaetcLaw(problem)
    return simulate_attitude(problem, rules={"faetc": law.rule}, law=law, t_end=t_end, dt=dt,
                             record_every=_RECORD_EVERY, progress=progress)


def _with_baseline(run: AttitudeRun, other: AttitudeRun) -> AttitudeRun:
    """The proposed law's run and the baseline's merged into one."""
    return AttitudeRun(t=run.t, dt=run.dt, schemes={**run.schemes, **other.schemes},
                       diverged=run.diverged or other.diverged, diverged_at=run.diverged_at or other.diverged_at,
                       wall_time=run.wall_time + other.wall_time, problem=run.problem, trajectory=run.trajectory)


def simulate_certificate(certificate: Any, *, out_dir: str | os.PathLike | None = None, t_end: float | None = None,
                         progress: bool = False, baseline: bool = True) -> AttitudeResult:
    """Simulate an ``attitude-selftriggered`` certificate; write ``metrics.json``, the trajectory and the figures.

    Parameters
    ----------
    certificate : lmi_design.certificate.Certificate
    out_dir : path, optional
        Run record folder (:func:`sims.record.write_run`); nothing is written without it.
    t_end : float, optional
        Horizon; default the certificate's ``[simulation] t_end``, else :data:`DEFAULT_T_END`.
    progress : bool
        Progress on stderr.
    baseline : bool
        Also run the baseline FAETC (default); a campaign that checks only the proposed law may
        leave it out (its ``faetc`` rows and figures are then absent).

    Raises
    ------
    SpecError
        A certificate of another design, or a ``baseline`` that is not a bool.
    """
    from sims.wu2025_plots import plot_all

    _check_baseline(baseline)
    problem, horizon, dt = _read(certificate, t_end)
    run = simulate_problem(problem, t_end=horizon, dt=dt, baseline=baseline, progress=stderr_progress(progress))
    metrics = _metrics(run, certificate)
    paths: tuple[Path, ...] = ()
    if out_dir is not None:
        paths = write_run(out_dir, trajectory=run.trajectory, metrics=metrics, certificate_digest=certificate.digest)
        paths += plot_all(run, Path(out_dir), metrics=metrics)
    return AttitudeResult(run, metrics, paths)


def simulate_certificates(certificates: Sequence[Any], *, t_end: float | None = None,
                          baseline: bool = True) -> list[dict]:
    """The metrics of :func:`simulate_certificate` for many certificates, their draws integrated together.

    Certificates that differ only in their initial state (``[initial]``; the problem's other
    tables and the horizon equal) form a group, whose proposed-law runs (``stm``, ``etm``,
    ``ttm``) are one integration with a leading draw axis (:mod:`sims._wu2025_batch`): the same
    arithmetic per draw, so the same executions and the same metrics, bit for bit, as each
    certificate alone. The baseline FAETC (``baseline``) is run draw by draw (its barrier is sized
    from each draw's initial error; the Monte Carlo campaign leaves it out). A draw that diverges
    does not stop the others; it is rerun alone by :func:`simulate_certificate`, whose report it
    gets. Memory: the metrics' records on the single run's grid, about 3 MB a draw at 20 s.

    Parameters
    ----------
    certificates : sequence of lmi_design.certificate.Certificate
    t_end : float, optional
        Horizon for every certificate; default each one's ``[simulation] t_end``, else :data:`DEFAULT_T_END`.
    baseline : bool
        Also run the baseline FAETC (default).

    Returns
    -------
    list of dict
        Per certificate, in order, ``simulate_certificate(c, t_end=t_end, baseline=baseline).metrics``;
        only ``wall_time_s`` differs: the group's wall time over its draws (plus the draw's own FAETC run).

    Raises
    ------
    SpecError
        As :func:`simulate_certificate`, the field under ``certificates[i]`` (``certificates[1].design``).

    Examples
    --------
    >>> from lmi_design.designs import attitude_selftriggered as at
    >>> base = at.design(at.AttitudeSelftriggeredSpec.from_dict({"simulation": {"t_end": 0.02}}))
    >>> other = base.replace(problem={**base.problem, "initial": {**base.problem["initial"],
    ...                                                           "rates": [[0.1, 0.0, -0.1]] * 4}})
    >>> rows = simulate_certificates([base, other], baseline=False)
    >>> [row["schemes"]["ttm"]["updates_total"] for row in rows]
    [252, 252]
    """
    from sims._wu2025_batch import simulate_draws

    _check_baseline(baseline)
    item_sequence(certificates, "certificates")
    read, groups = [], {}
    for i, certificate in enumerate(certificates):
        try:
            problem, horizon, dt = _read(certificate, t_end)
        except SpecError as error:
            raise in_sequence(error, "certificates", i) from error
        read.append((problem, horizon, dt))
        common = {key: value for key, value in certificate.problem.items() if key != "initial"}
        key = (json.dumps(common, sort_keys=True, default=repr), horizon, dt)
        groups.setdefault(key, []).append(i)
    out: list[dict | None] = [None] * len(read)
    for members in groups.values():
        _, horizon, dt = read[members[0]]
        for start in range(0, len(members), _MAX_DRAWS):
            chunk = members[start:start + _MAX_DRAWS]
            for i, draw in zip(chunk, simulate_draws([read[i][0] for i in chunk], t_end=horizon, dt=dt,
                                                     record_every=_RECORD_EVERY)):
                if draw is None:   # diverged: its own run says how and when
                    out[i] = simulate_certificate(certificates[i], t_end=t_end, baseline=baseline).metrics
                    continue
                run, executions = draw
                if baseline:
                    run = _with_baseline(run, _baseline(read[i][0], t_end=horizon, dt=dt))
                out[i] = _metrics(run, certificates[i], executions)
    return out  # type: ignore[return-value]


#: Draws integrated together at most (the records take about 3 MB a draw at 20 s).
_MAX_DRAWS = 200


def _check_baseline(baseline: Any) -> None:
    if not isinstance(baseline, bool):
        raise SpecError("baseline", f"expected true or false, got {baseline!r}")


def _read(certificate: Any, t_end: float | None) -> tuple[AttitudeProblem, float, float]:
    """A certificate's problem, horizon and step."""
    design = getattr(certificate, "design", None)
    if design != DESIGN_NAME:
        raise SpecError("certificate.design", f"expected {DESIGN_NAME!r}, got {design!r}")
    problem = AttitudeProblem.from_dict(certificate.problem)
    table = certificate.problem.get("simulation", {})
    horizon = float(t_end if t_end is not None else table.get("t_end", DEFAULT_T_END))
    return problem, horizon, float(table.get("dt", DEFAULT_DT))


def _metrics(run: AttitudeRun, certificate: Any, executions: dict | None = None) -> dict[str, Any]:
    """``metrics.json`` of a run: :func:`sims.wu2025_metrics.attitude_metrics`, the design, the settling."""
    metrics = attitude_metrics(run, executions)
    metrics["design"] = DESIGN_NAME
    metrics["settling"] = _settling_comparison(run.problem, metrics, certificate.estimates)
    return metrics


def _settling_comparison(problem: AttitudeProblem, metrics: dict, estimates: Any) -> dict[str, Any]:
    """Measured convergence of the proposed scheme against Lemma 1's ``t_max`` (not a proved bound).

    ``t_max`` is recomputed from the problem; the certificate's own estimate (``estimates.t_max``,
    not a guarantee) is shown next to it.
    """
    t_max = wu2025_settling_bound(problem.gains, problem.n_followers).t_max
    estimate = estimates.get("t_max") if isinstance(estimates, dict) else None
    stated = estimate.get("value") if isinstance(estimate, dict) else None
    measured = metrics["schemes"]["stm"]["beta1_convergence_time_0.1"]
    return {"t_max_lemma1_unproved": t_max, "certificate_t_max_lemma1_unproved": stated,
            "measured_beta1_time_0.1_stm": measured,
            "t_max_over_measured": None if not measured else t_max / measured,
            "note": "t_max is Lemma 1's number with (48)'s Q1, Q2; it is not a proved bound for this "
                    "controller (the certificate's estimates.t_max gives the reasons), and the residual set it "
                    "refers to has an unknown size"}


def _total(values: list) -> float:
    return float(sum(values))


def summary(metrics: dict) -> str:
    """The readable report of ``metrics`` (``design-gains simulate``): one row per scheme, then Tables 1–2.

    Examples
    --------
    >>> row = {"iae": [1.0, 1.0], "itae": [2.0, 2.0], "rmse": [0.1, 0.3], "updates_total": 10,
    ...        "dtr": [[0.01, 0.02]], "min_inter_execution_time": 0.001, "max_constraint_violation_after_T": -1.0,
    ...        "final_bipartite_error": 0.05, "executions": [[5, 5]], "largest_gap_before_execution": 2.0,
    ...        "gap_bound_37": 0.6, "share_of_executions_beyond_gap_bound_37": 0.5}
    >>> text = summary({"t_end": 1.0, "dt": 0.001, "schemes": {"stm": row}, "settling": {}})
    >>> print(text.splitlines()[2][:40])
    stm           2        4    0.2       10
    """
    lines = [f"{metrics['t_end']:g} s at dt = {metrics['dt']:g} s; violation after T: max(L − u, ℓ − L) over every "
             "state (≤ 0: inside); e = L − τ y0 (original coordinates)",
             f"{'scheme':<8}{'ΣIAE':>7}{'ΣITAE':>9}{'RMSE':>7}{'updates':>9}{'DTR max':>9}{'min Δt':>8}"
             f"{'viol. after T':>15}{'final |e|':>11}{'gap/(g+ḡ)':>11}"]
    for name, m in metrics["schemes"].items():
        dtr = max(max(row) for row in m["dtr"])
        gap = m["largest_gap_before_execution"] / m["gap_bound_37"]
        lines.append(f"{name:<8}{_total(m['iae']):>7.3g}{_total(m['itae']):>9.3g}{sum(m['rmse']) / len(m['rmse']):>7.3g}"
                     f"{m['updates_total']:>9d}{dtr:>9.2%}{m['min_inter_execution_time'] or 0:>8.3g}"
                     f"{m['max_constraint_violation_after_T'] or 0:>15.3g}{m['final_bipartite_error']:>11.3g}"
                     f"{gap:>11.3g}")
    for name in ("stm", "faetc"):
        if name in metrics["schemes"]:
            ours = metrics["schemes"][name]
            paper = PAPER_TABLE1[name]
            lines.append(f"Table 1 {name}: IAE ours " + " ".join(f"{v:.3g}" for v in ours["iae"])
                         + " | paper " + " ".join(f"{v:.4g}" for v in paper["iae"]))
    for name in ("stm", "etm"):
        if name in metrics["schemes"]:
            lines.append(f"Table 2 {name}: executions ours {sum(map(sum, metrics['schemes'][name]['executions']))}"
                         f" | paper {sum(map(sum, PAPER_TABLE2[name]))}")
    settling = metrics.get("settling", {})
    if settling.get("t_max_lemma1_unproved") is not None:
        lines.append(f"measured β convergence (0.1, stm) {settling['measured_beta1_time_0.1_stm']} s; Lemma 1's "
                     f"t_max {settling['t_max_lemma1_unproved']:.6g} s (not a proved bound)")
    return "\n".join(lines)
