"""Scenario of the ``formation-uav-ugv`` design: simulate a certificate's problem with both UGV controllers.

The certificate's ``problem`` is a :class:`stability.li2025_problem.LiProblem` plus a
``[simulation]`` table (``t_end``, default 150 s; ``dt``, default 5 ms). One run
(:func:`sims.li2025_loop.simulate_formation`): the estimator and the six UAVs, and the three UGVs
under li2025's controller (``proposed``) and under ref. [11]'s (``baseline``), from the same start.

``metrics.json`` (:func:`sims.li2025_metrics.formation_metrics`):
- per controller: the formation error's convergence time per axis, the residual error,
  ``min_ugv_distance`` next to ``R_in``, ``final_formation_error`` and the saturation usage;
- the estimator's convergence time against its proved bound ``T_s``, and the UAVs' formation
  error;
- the paper's convergence times (:data:`sims.li2025_metrics.PAPER_TIMES`) next to ours, and the
  measured UGV time against Theorem 3's (unproved) number.

Figures after Figs. 4–18 (:mod:`sims.li2025_plots`).
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from sims.li2025_loop import CONTROLLERS, FormationRun, simulate_formation
from sims.li2025_metrics import PAPER_TIMES, formation_metrics
from sims.record import stderr_progress, write_run
from stability.errors import SpecError
from stability.li2025_problem import LiProblem

__all__ = ["FormationResult", "DEFAULT_T_END", "DEFAULT_DT", "simulate_certificate", "summary"]

DESIGN_NAME = "formation-uav-ugv"
#: Horizon [s]: the paper's convergence times are 70–120 s.
DEFAULT_T_END = 150.0
#: RK4 step [s] (converged: benchmarks/li2025_steps.py).
DEFAULT_DT = 5e-3
_RECORD_STEP = 0.1


@dataclass(frozen=True)
class FormationResult:
    """What :func:`simulate_certificate` returns: the run, ``metrics.json`` and the files written."""

    run: FormationRun
    metrics: dict
    paths: tuple[Path, ...]


def simulate_certificate(certificate: Any, *, out_dir: str | os.PathLike | None = None, t_end: float | None = None,
                         progress: bool = False, controllers: Sequence[str] = CONTROLLERS) -> FormationResult:
    """Simulate a ``formation-uav-ugv`` certificate; write ``metrics.json``, the trajectory and the figures.

    ``controllers`` names the UGV controllers run side by side (default both, ``proposed`` and
    ``baseline``); a campaign that checks only the estimator may run one.

    Raises
    ------
    SpecError
        A certificate of another design.
    """
    from sims.li2025_plots import plot_all
    from stability.li2025_bounds import estimator_settling_times

    if certificate.design != DESIGN_NAME:
        raise SpecError("certificate.design", f"expected {DESIGN_NAME!r}, got {certificate.design!r}")
    problem = LiProblem.from_dict(certificate.problem)
    table = certificate.problem.get("simulation", {})
    horizon = float(t_end if t_end is not None else table.get("t_end", DEFAULT_T_END))
    dt = float(table.get("dt", DEFAULT_DT))
    run = simulate_formation(problem, controllers=tuple(controllers), t_end=horizon, dt=dt,
                             record_every=max(1, int(round(_RECORD_STEP / dt))), progress=stderr_progress(progress))
    metrics = formation_metrics(run)
    metrics["design"] = DESIGN_NAME
    scenario = "straight-line" if problem.leader.turn_rate == 0.0 else "circle"
    bounds = estimator_settling_times(problem.uav)
    estimator_bound = max(bounds.values())
    measured = [v for v in metrics["uav"]["estimator_convergence_time"].values() if v is not None]
    unproved = certificate.estimates.get("ugv_formation_time", {})
    metrics["bounds"] = {
        "estimator_T_s": estimator_bound,
        "estimator_measured_over_T_s": (max(measured) / estimator_bound) if len(measured) == 3 else None,
        "theorem3_unproved": unproved.get("value") if isinstance(unproved, dict) else None,
        "note": "T_s is proved (the estimator's error dynamics are exact; li2025's Lemma 1 is cited); Theorem 3's "
                "UGV time is not (the certificate's estimates.ugv_formation_time gives the reasons)",
    }
    metrics["scenario"] = scenario
    metrics["paper"] = PAPER_TIMES[scenario]
    paths: tuple[Path, ...] = ()
    if out_dir is not None:
        paths = write_run(out_dir, trajectory=run.trajectory, metrics=metrics, certificate_digest=certificate.digest)
        paths += plot_all(run, Path(out_dir), estimator_bound=estimator_bound)
    return FormationResult(run, metrics, paths)


def _shown(value: Any) -> str:
    return "—" if value is None else f"{value:.3g}"


def summary(metrics: dict) -> str:
    """The readable report of ``metrics`` (``design-gains simulate``): one row per UGV controller, then the paper's times.

    Examples
    --------
    >>> row = {"formation_convergence_time": {"0.1": {"x": 70.0, "y": 80.0}}, "residual_error": {"x": 0.05, "y": 0.04},
    ...        "min_ugv_distance": 3.5, "final_formation_error": 0.06, "saturated_share": 0.1}
    >>> text = summary({"t_end": 150.0, "scenario": "circle", "R_in": 3.0, "ugv": {"proposed": row},
    ...                 "paper": {"proposed": {"x": 75.0, "y": 75.0}}, "uav": {}, "bounds": {}})
    >>> print(text.splitlines()[2][:35])
    proposed        70      80     0.05
    """
    lines = [f"{metrics['scenario']}, {metrics['t_end']:g} s; convergence = last time max_i |x_gi − x_0 − Δ_i| "
             f"(per axis) is above 0.1 m (— : still above); R_in = {metrics['R_in']:g}",
             f"{'controller':<12}{'t_x':>6}{'t_y':>8}{'resid.':>9}{'min dist':>10}{'final |e|':>11}{'saturated':>11}"]
    for name, m in metrics["ugv"].items():
        times = m["formation_convergence_time"]["0.1"]
        lines.append(f"{name:<12}{_shown(times['x']):>6}{_shown(times['y']):>8}"
                     f"{_shown(max(m['residual_error'].values())):>9}{_shown(m['min_ugv_distance']):>10}"
                     f"{_shown(m['final_formation_error']):>11}{m['saturated_share']:>11.1%}")
    for name, times in metrics.get("paper", {}).items():
        lines.append(f"paper {name}: x ≈ {times.get('x', '—')} s, y ≈ {times.get('y', '—')} s")
    uav = metrics.get("uav", {})
    if uav:
        lines.append(f"estimator convergence (1e-3) {uav['estimator_convergence_time']} s; proved T_s = "
                     f"{_shown(metrics['bounds'].get('estimator_T_s'))} s; UAV formation error at the end "
                     f"{_shown(uav['uav_final_formation_error'])} m")
    return "\n".join(lines)
