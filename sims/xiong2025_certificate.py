"""Scenario of the ``consensus-asde`` design: simulate a certificate's setting with the four controllers.

The certificate's ``problem`` gives xiong2025 §4's scenario (1: ``x_01d = 2 sin 2.25t``; 2: the
filtered step), the initial condition, the arm and the graph; its ``gains`` the certified DFTO,
FTDO and controller gains.  The closed loop (:mod:`sims.xiong2025_loop`) runs the four
compensations of §4 (ASDE, ACDN, CDN, NBCDC) on copies of the same followers, driven by one leader
and one DFTO.  ``metrics.json`` (:func:`sims.xiong2025_metrics.consensus_metrics`) holds, per
controller, the ITAE of every follower, the final tracking error and the tracking convergence time;
the DFTO's convergence time and the FTDO's error; the paper's claims next to ours; and the measured
DFTO time against the certified ``T_o``.  Figures after Figs. 2–10 (:mod:`sims.xiong2025_plots`).

**Integration** (module doc of :mod:`sims.xiong2025_loop`): RK4, the leader and the DFTO at
``dt_observer = 5e-5`` s (the DFTO's sign terms chatter at a level proportional to the step, and
with Theorem 1's ``γ_3 ≈ 1.6e3`` RK4 is unstable above about ``7e-5``), the followers at
``dt = 2e-4``.  The certificate's ``[simulation]`` table overrides both and the horizon (default
10 s).

**The DFTO alone** (``controllers=()``): the DFTO does not depend on the followers, so a campaign
that checks only its convergence time (``examples/campaigns/xiong2025_monte_carlo.toml``) runs
stage 1 alone, and :func:`simulate_certificates` runs the stage 1 of many draws in one batched RK4
integration (:mod:`sims._xiong2025_batch`).
"""

from __future__ import annotations

import json
import os
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from sims._xiong2025_batch import simulate_observers
from sims.engine import Trajectory
from sims.record import stderr_progress, write_run
from sims.xiong2025_controller import Compensation
from sims.xiong2025_loop import (COMPENSATIONS, ConsensusRun, ConsensusSetting, ObserverRun, _steps,
                                 simulate_consensus, simulate_observer)
from sims.xiong2025_metrics import (TRACKING_THRESHOLD, ConsensusMetrics, consensus_metrics, observer_metrics,
                                    paper_comparison)
from stability._checks import finite_number, in_sequence, item_sequence
from stability.errors import SpecError
from stability.xiong2025_example import Xiong2025Parameters

__all__ = ["CONTROLLERS", "ConsensusResult", "DEFAULT_DT", "DEFAULT_DT_OBSERVER", "DEFAULT_T_END", "setting_from_certificate", "summary",
           "setting_from_spec",
           "simulate_certificate", "simulate_certificates"]

DESIGN_NAME = "consensus-asde"
#: Followers' RK4 step [s].
DEFAULT_DT = 2e-4
#: The leader's and the DFTO's RK4 step [s] (module doc).
DEFAULT_DT_OBSERVER = 5e-5
#: Horizon [s] (the paper's figures show 10 s).
DEFAULT_T_END = 10.0
_RECORD_STEP = 0.01
#: The four compensations of §4, by name (``simulate_certificate``'s default).
CONTROLLERS = tuple(c.value for c in COMPENSATIONS)


@dataclass(frozen=True)
class ConsensusResult:
    """What :func:`simulate_certificate` returns: the run, the metrics (``metrics.json``) and the files.

    ``run`` is the stage 1 alone (an :class:`sims.xiong2025_loop.ObserverRun`) when no controller ran.
    """

    run: ConsensusRun | ObserverRun
    metrics: dict
    paths: tuple[Path, ...]


def setting_from_spec(spec: Any, params: Xiong2025Parameters) -> ConsensusSetting:
    """The closed loop of a :class:`lmi_design.designs.consensus_asde.ConsensusAsdeSpec` with ``params``.

    The spec's ``[simulation]`` table supplies ``scales`` and the initial states when given.
    """
    sim = spec.simulation
    options: dict[str, Any] = {}
    if sim.scales is not None:
        options["scales"] = sim.scales
    for key in ("x_initial", "xhat_initial"):
        if getattr(sim, key) is not None:
            options[key] = np.array(getattr(sim, key))
    return ConsensusSetting(params=params, scenario=spec.scenario, initial=spec.initial, arm=spec.arm,
                            adjacency=np.array(spec.adjacency), pinning=np.array(spec.pinning), **options)


def setting_from_certificate(certificate: Any) -> ConsensusSetting:
    """The :class:`sims.xiong2025_loop.ConsensusSetting` of a ``consensus-asde`` certificate: its
    ``problem`` and its certified ``gains``.

    Raises
    ------
    SpecError
        A certificate of another design.
    """
    from lmi_design.designs.consensus_asde import ConsensusAsdeSpec, parameters_from_gains

    if certificate.design != DESIGN_NAME:
        raise SpecError("certificate.design", f"expected {DESIGN_NAME!r}, got {certificate.design!r}")
    return setting_from_spec(ConsensusAsdeSpec.from_dict(certificate.problem), parameters_from_gains(certificate.gains))


def simulate_certificate(certificate: Any, *, out_dir: str | os.PathLike | None = None, t_end: float | None = None,
                         progress: bool = False, controllers: Sequence[str] = CONTROLLERS) -> ConsensusResult:
    """Simulate a ``consensus-asde`` certificate with the four controllers; write metrics and figures.

    Parameters
    ----------
    certificate : lmi_design.certificate.Certificate
    out_dir : path, optional
        Run record folder (:func:`sims.record.write_run`): ``metrics.json``, ``trajectory.npz``
        (the followers' stage; the leader's and the DFTO's without controllers) and the figures
        (none without controllers: they show the followers).
    t_end : float, optional
        Horizon; default the certificate's ``[simulation] t_end``, else :data:`DEFAULT_T_END`.
    progress : bool
        Progress on stderr.
    controllers : sequence of str
        The compensations run side by side (default all four, :data:`CONTROLLERS`); a campaign
        that checks only the DFTO, which does not depend on the followers, may run one, or none:
        with ``controllers=()`` only the leader and the DFTO are simulated, and the metrics are the
        DFTO's (``dfto_convergence_time``, ``dfto_final_error``, ``bounds`` with
        ``dfto_time_over_T_o``, ``diverged_at``, the settings), equal to those of a run with
        followers (the same record grid, every ``0.01`` s on the followers' step); what needs the
        followers (the controllers' entries, ``ftdo_error``, ``lowest_itae``, the paper's tracking
        claims) is left out. A DFTO that diverges is then reported (``diverged_at``), not refused.
        The paper's comparisons between controllers are reported only when more than one ran.

    Returns
    -------
    ConsensusResult

    Raises
    ------
    SpecError
        A certificate of another design, an unknown or repeated controller, or a grid the
        followers' stage would refuse (also without controllers, so that both give the same grid).
    """
    from sims.xiong2025_plots import plot_all

    names = _controller_names(controllers)
    setting, horizon, dt, dt_observer = _run_grid(certificate, t_end)
    if not names:
        observer = simulate_observer(setting, dt=dt_observer, t_end=horizon, record_dt=_RECORD_STEP,
                                     progress=stderr_progress(progress))
        metrics = _observer_metrics(certificate, setting, observer, horizon, dt)
        paths: tuple[Path, ...] = ()
        if out_dir is not None:
            records = Trajectory(observer.t, np.column_stack([observer.x0, observer.r, observer.xhat.reshape(
                len(observer.t), -1)]), diverged=observer.diverged_at is not None, diverged_at=observer.diverged_at,
                metadata={"method": "rk4", "dt": dt_observer, "state": "x_0 (3), r, xhat (N x 3)"})
            paths = write_run(out_dir, trajectory=records, metrics=metrics, certificate_digest=certificate.digest)
        return ConsensusResult(observer, metrics, paths)
    run = simulate_consensus(setting, tuple(Compensation(name) for name in names), dt=dt, dt_observer=dt_observer,
                             t_end=horizon, record_dt=_RECORD_STEP, progress=stderr_progress(progress))
    measured = consensus_metrics(run, threshold=TRACKING_THRESHOLD)
    metrics = _metrics(certificate, setting, measured, horizon, dt, dt_observer, run.diverged_at,
                       "rk4 (cascade: leader and DFTO, then followers)")
    paths = ()
    if out_dir is not None:
        paths = write_run(out_dir, trajectory=run.trajectory, metrics=metrics,
                          certificate_digest=certificate.digest)
        paths += tuple(plot_all(run, Path(out_dir), metrics=measured, bound=certificate.bounds.get("T_o"),
                                compensation="asde" if "asde" in names else names[0]))
    return ConsensusResult(run, metrics, paths)


def simulate_certificates(certificates: Sequence[Any], *, t_end: float | None = None,
                          controllers: Sequence[str] = CONTROLLERS) -> list[dict]:
    """The metrics of :func:`simulate_certificate` for each certificate, the DFTO alone batched.

    With ``controllers=()`` the certificates are grouped by everything but the initial state
    (their ``problem`` without ``initial`` and the ``[simulation]`` initial states, their gains, the
    horizon and the steps), and the leader and the DFTO of each group are integrated together: the
    leader once, the estimates of all draws as one ``(B, N, 3)`` array, with the single path's
    formulas and RK4 arithmetic (:mod:`sims._xiong2025_batch`), so every draw's metrics are those of
    ``simulate_certificate(c, t_end=t_end, controllers=()).metrics`` (to the bit in the tests). A
    draw that diverges stops alone and says so (``diverged_at``). With controllers the followers
    are not batched: this is a loop over :func:`simulate_certificate`.

    Parameters
    ----------
    certificates : sequence of lmi_design.certificate.Certificate
        ``consensus-asde`` certificates.
    t_end : float, optional
        Horizon of every run (default each certificate's, as :func:`simulate_certificate`).
    controllers : sequence of str
        As :func:`simulate_certificate`.

    Returns
    -------
    list of dict
        One ``metrics`` per certificate, in order.

    Raises
    ------
    SpecError
        Not a sequence, an unknown or repeated controller, or a certificate
        :func:`simulate_certificate` refuses (the field under ``certificates[i]``, e.g.
        ``certificates[1].design``).

    Examples
    --------
    >>> simulate_certificates([], controllers=())
    []
    >>> simulate_certificates([], controllers=["pid"])
    Traceback (most recent call last):
    ...
    stability.errors.SpecError: controllers: expected distinct names among ['asde', 'acdn', 'cdn', 'nbcdc'] (none: the DFTO alone), got ['pid']
    """
    names = _controller_names(controllers)
    item_sequence(certificates, "certificates")
    if names:
        return [simulate_certificate(c, t_end=t_end, controllers=names).metrics for c in certificates]
    runs, groups = [], {}
    for i, certificate in enumerate(certificates):
        try:
            runs.append(_run_grid(certificate, t_end))
        except SpecError as error:
            raise in_sequence(error, "certificates", i) from error
        groups.setdefault(_group_key(certificate, *runs[-1][1:]), []).append(i)
    out: list[dict] = [{} for _ in certificates]
    for members in groups.values():
        setting, horizon, dt, dt_observer = runs[members[0]]
        batch = simulate_observers(setting, [runs[i][0].initial_state()[2] for i in members], dt=dt_observer,
                                   t_end=horizon, record_dt=_RECORD_STEP)
        for row, i in enumerate(members):
            out[i] = _observer_metrics(certificates[i], runs[i][0], batch.run(row), horizon, dt)
    return out


def _controller_names(controllers: Sequence[str]) -> tuple[str, ...]:
    names = (controllers,) if isinstance(controllers, str) else tuple(controllers) \
        if isinstance(controllers, Sequence) else None
    if names is None or len(set(names)) != len(names) or not set(names) <= set(CONTROLLERS):
        raise SpecError("controllers", f"expected distinct names among {list(CONTROLLERS)} (none: the DFTO alone), "
                                       f"got {list(names) if names is not None else controllers!r}")
    return names


def _run_grid(certificate: Any, t_end: float | None) -> tuple[ConsensusSetting, float, float, float]:
    # The setting, the horizon and the two steps; the grid checks of the followers' stage, which
    # also fix the record grid of a run without followers.
    setting = setting_from_certificate(certificate)
    table = certificate.problem.get("simulation", {})
    horizon = finite_number(t_end if t_end is not None else table.get("t_end", DEFAULT_T_END), "t_end", low=0.0)
    dt = float(table.get("dt", DEFAULT_DT))
    dt_observer = float(table.get("dt_observer", DEFAULT_DT_OBSERVER))
    _steps(dt / 2, dt_observer, "dt_observer", "dt/2")
    _steps(_RECORD_STEP, dt, "dt", "record_dt")
    return setting, horizon, dt, dt_observer


def _group_key(certificate: Any, horizon: float, dt: float, dt_observer: float) -> str:
    # Everything a batch shares: the problem but its initial state, the gains, the grid.
    problem = dict(certificate.problem)
    problem.pop("initial", None)
    problem["simulation"] = {k: v for k, v in problem.get("simulation", {}).items()
                             if k not in ("x_initial", "xhat_initial", "t_end")}
    return json.dumps({"problem": problem, "gains": certificate.gains, "grid": [horizon, dt, dt_observer]},
                      sort_keys=True, default=repr)


def _follower_times(observer: ObserverRun, dt: float) -> np.ndarray:
    # The followers' stage times its records k·dt, stage 1 m·dt_observer: the same nodes, but the
    # products can differ in the last bit. Taking the followers' (off their grid: a divergence
    # node, kept as is) makes a run without followers give the same numbers as one with.
    nodes = np.rint(observer.t / observer.dt).astype(np.int64)
    ratio = int(round(dt / observer.dt))
    return np.where(nodes % ratio == 0, (nodes // ratio) * dt, observer.t)


def _observer_metrics(certificate: Any, setting: ConsensusSetting, observer: ObserverRun, horizon: float,
                      dt: float) -> dict:
    measured = observer_metrics(observer, t=_follower_times(observer, dt), threshold=TRACKING_THRESHOLD)
    return _metrics(certificate, setting, measured, horizon, dt, observer.dt, observer.diverged_at,
                    "rk4 (leader and DFTO only: no followers)")


def _metrics(certificate: Any, setting: ConsensusSetting, measured: ConsensusMetrics, horizon: float, dt: float,
             dt_observer: float, diverged_at: float | None, method: str) -> dict:
    bound = certificate.bounds.get("T_o")
    return {
        "design": DESIGN_NAME, "scenario": setting.scenario, "initial": setting.initial, "t_end": horizon,
        "dt": dt, "dt_observer": dt_observer, "method": method,
        "diverged_at": diverged_at, **measured.to_dict(),
        "bounds": {"T_o": bound, "dfto_time_over_T_o": (None if bound is None or measured.dfto_convergence_time
                                                        is None else measured.dfto_convergence_time / bound),
                   "note": "T_o is the certificate's only time bound; T_ob (Theorem 2) and T_ic_minus_T_ob "
                           "(Theorem 3) are estimates, so the tracking time has no certified bound to compare "
                           "with"},
        "estimates": {"T_ic_minus_T_ob": certificate.estimates.get("T_ic_minus_T_ob", {}).get("value")},
        "paper_comparison": paper_comparison(measured, bound_T_o=bound),
    }


def _shown(value: Any, spec: str = ".3g") -> str:
    if value is None:
        return "—"
    if isinstance(value, bool) or isinstance(value, str):
        return str(value)
    return format(value, spec)


def summary(metrics: dict) -> str:
    """The human-readable report of :func:`simulate_certificate`'s ``metrics`` (``design-gains simulate``).

    One row per controller (ΣITAE, final error, convergence times at 0.02 / 0.05 / 0.1 rad, largest
    input), the observers' numbers (the DFTO's alone when no controller ran), and the paper's claims
    next to ours.

    Examples
    --------
    >>> row = {"itae": [1.0, 2.0], "final_tracking_error": 0.01, "max_input": 5.0,
    ...        "tracking_convergence_times": {"0.02": None, "0.05": 2.5, "0.1": 1.25}}
    >>> text = summary({"scenario": 1, "initial": "a", "t_end": 10.0, "asde": row, "dfto_convergence_time": 0.9,
    ...                 "ftdo_error": [0.05, 1e-4, 1e-5], "bounds": {"T_o": 18.8}, "paper_comparison": []})
    >>> print(text.splitlines()[2])
    asde              3        0.01     —     2.5    1.25          5
    """
    lines = [f"scenario {metrics['scenario']}, initial condition ({metrics['initial']}), {metrics['t_end']:g} s; "
             "convergence = last time max_i |x_i1 - x_01| is above the threshold (— : still above at the end)",
             f"{'controller':<10}{'ΣITAE':>9}{'final |e|':>12}{'0.02':>6}{'0.05':>8}{'0.1':>8}{'max |u|':>11}"]
    for name in ("asde", "acdn", "cdn", "nbcdc"):
        if name not in metrics:
            continue
        m = metrics[name]
        times = m["tracking_convergence_times"]
        lines.append(f"{name:<10}{_shown(sum(m['itae'])):>9}{_shown(m['final_tracking_error']):>12}"
                     f"{_shown(times.get('0.02')):>6}{_shown(times.get('0.05')):>8}{_shown(times.get('0.1')):>8}"
                     f"{_shown(m['max_input']):>11}")
    if not any(name in metrics for name in CONTROLLERS):
        lines.append("(no controller ran: the leader and the DFTO alone"
                     + (f", diverged at {metrics['diverged_at']:g} s)" if metrics.get("diverged_at") is not None
                        else ")"))
    observers = (f"DFTO convergence {_shown(metrics['dfto_convergence_time'])} s (certified T_o = "
                 f"{_shown(metrics['bounds'].get('T_o'), '.6g')} s)")
    if "ftdo_error" in metrics:  # absent when no follower ran
        observers += "; FTDO error after half the run " + ", ".join(_shown(v) for v in metrics["ftdo_error"])
    lines.append(observers)
    for row in metrics.get("paper_comparison", []):
        lines.append(f"  {row['quantity']:<36} ours {_shown(row['ours']):<8} paper {_shown(row['paper']):<6} "
                     f"{'holds' if row['holds'] else 'does not hold'}")
    return "\n".join(lines)
