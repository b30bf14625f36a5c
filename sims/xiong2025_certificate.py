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
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Sequence

from sims.record import stderr_progress, write_run
import numpy as np

from sims.xiong2025_controller import Compensation
from sims.xiong2025_loop import COMPENSATIONS, ConsensusRun, ConsensusSetting, simulate_consensus
from sims.xiong2025_metrics import TRACKING_THRESHOLD, consensus_metrics, paper_comparison
from stability.errors import SpecError
from stability.xiong2025_example import Xiong2025Parameters

__all__ = ["CONTROLLERS", "ConsensusResult", "DEFAULT_DT", "DEFAULT_DT_OBSERVER", "DEFAULT_T_END", "setting_from_certificate", "summary",
           "setting_from_spec",
           "simulate_certificate"]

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
    """What :func:`simulate_certificate` returns: the run, the metrics (``metrics.json``) and the files."""

    run: ConsensusRun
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
        (the followers' stage) and the figures.
    t_end : float, optional
        Horizon; default the certificate's ``[simulation] t_end``, else :data:`DEFAULT_T_END`.
    progress : bool
        Progress on stderr.
    controllers : sequence of str
        The compensations run side by side (default all four, :data:`CONTROLLERS`); a campaign
        that checks only the DFTO, which does not depend on the followers, may run one. The
        paper's comparisons between controllers are reported only when more than one ran.

    Returns
    -------
    ConsensusResult

    Raises
    ------
    SpecError
        A certificate of another design, or an unknown or repeated controller.
    """
    from sims.xiong2025_plots import plot_all

    names = tuple(controllers) if not isinstance(controllers, str) else (controllers,)
    if not names or len(set(names)) != len(names) or not set(names) <= set(CONTROLLERS):
        raise SpecError("controllers", f"expected distinct names among {list(CONTROLLERS)}, got {list(names)}")
    compensations = tuple(Compensation(name) for name in names)

    setting = setting_from_certificate(certificate)
    table = certificate.problem.get("simulation", {})
    horizon = float(t_end if t_end is not None else table.get("t_end", DEFAULT_T_END))
    dt = float(table.get("dt", DEFAULT_DT))
    dt_observer = float(table.get("dt_observer", DEFAULT_DT_OBSERVER))
    run = simulate_consensus(setting, compensations, dt=dt, dt_observer=dt_observer, t_end=horizon,
                             record_dt=_RECORD_STEP, progress=stderr_progress(progress))
    measured = consensus_metrics(run, threshold=TRACKING_THRESHOLD)
    bound = certificate.bounds.get("T_o")
    metrics: dict[str, Any] = {
        "design": DESIGN_NAME, "scenario": setting.scenario, "initial": setting.initial, "t_end": horizon,
        "dt": dt, "dt_observer": dt_observer, "method": "rk4 (cascade: leader and DFTO, then followers)",
        "diverged_at": run.diverged_at, **measured.to_dict(),
        "bounds": {"T_o": bound, "dfto_time_over_T_o": (None if bound is None or measured.dfto_convergence_time
                                                        is None else measured.dfto_convergence_time / bound),
                   "T_ic_minus_T_ob": certificate.bounds.get("T_ic_minus_T_ob"),
                   "note": "T_ob (Theorem 2) is not a proved bound, so neither is T = T_o + T_ic: "
                           "the tracking time has no certified bound to compare with"},
        "paper_comparison": paper_comparison(measured, bound_T_o=bound),
    }
    paths: tuple[Path, ...] = ()
    if out_dir is not None:
        paths = write_run(out_dir, trajectory=run.trajectory, metrics=metrics,
                          certificate_digest=certificate.digest)
        paths += tuple(plot_all(run, Path(out_dir), metrics=measured, bound=bound,
                                compensation="asde" if "asde" in names else names[0]))
    return ConsensusResult(run, metrics, paths)


def _shown(value: Any, spec: str = ".3g") -> str:
    if value is None:
        return "—"
    if isinstance(value, bool) or isinstance(value, str):
        return str(value)
    return format(value, spec)


def summary(metrics: dict) -> str:
    """The human-readable report of :func:`simulate_certificate`'s ``metrics`` (``design-gains simulate``).

    One row per controller (ΣITAE, final error, convergence times at 0.02 / 0.05 / 0.1 rad, largest
    input), the observers' numbers, and the paper's claims next to ours.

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
    lines.append(f"DFTO convergence {_shown(metrics['dfto_convergence_time'])} s (certified T_o = "
                 f"{_shown(metrics['bounds'].get('T_o'), '.6g')} s); FTDO error after half the run "
                 + ", ".join(_shown(v) for v in metrics["ftdo_error"]))
    for row in metrics.get("paper_comparison", []):
        lines.append(f"  {row['quantity']:<36} ours {_shown(row['ours']):<8} paper {_shown(row['paper']):<6} "
                     f"{'holds' if row['holds'] else 'does not hold'}")
    return "\n".join(lines)
