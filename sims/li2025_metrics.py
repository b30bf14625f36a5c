r"""What a li2025 run measured: formation errors and times per axis, distances, saturation, the estimator.

Per UGV controller (:func:`ugv_metrics`; ``proposed`` and ``baseline``):

* the formation error ``ε_i = x_gi − x_0 − Δ_i`` (the UGV's position against its place in the
  triangle); per axis the convergence time, the last time ``max_i |ε_i,axis|`` is above a threshold
  (:data:`FORMATION_THRESHOLDS`), and the residual, ``max |ε|`` over the last tenth of the run;
  ``final_formation_error``, ``max_i ‖ε_i‖`` at the end;
* ``min_ugv_distance``, the smallest distance between two UGVs over the whole run, next to ``R_in``;
* saturation usage: the share of time steps at which some input is saturated, and the largest
  unsaturated command.

For the UAVs (:func:`uav_metrics`): the estimator's error ``max_i |x̂_i − x_0|`` per coordinate and
its convergence time (against the proved bound ``T_s``), and the formation error
``‖p_i − x_0 − σ_i‖`` (planar) with its convergence time.

:data:`PAPER_TIMES` are the paper's convergence times as read off its text (§5.1, §5.2).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from sims.metrics import settling_time

__all__ = ["ugv_metrics", "uav_metrics", "formation_metrics", "FORMATION_THRESHOLDS", "PAPER_TIMES",
           "ESTIMATOR_THRESHOLD"]

#: Thresholds [m] of the formation convergence times (§5.2 reports a residual of about 0.1).
FORMATION_THRESHOLDS = (0.5, 0.2, 0.1)
#: Threshold of the estimator's convergence time (in the estimated coordinate's unit).
ESTIMATOR_THRESHOLD = 1e-3
#: The paper's convergence times [s] (text of §5.1 and §5.2; the figures are not in the text).
PAPER_TIMES = {
    "circle": {"proposed": {"ugv": 72.0, "x": 75.0, "y": 75.0}, "baseline": {"x": 95.0, "y": 95.0}},
    "straight-line": {"proposed": {"x": 70.0, "y": 80.0}, "baseline": {"x": 108.0, "y": 120.0}},
}


def _finite(value: float) -> float | None:
    return None if not math.isfinite(value) else float(value)


def _axis_times(t: np.ndarray, error: np.ndarray) -> dict[str, dict[str, float | None]]:
    """``{threshold: {"x": time, "y": time}}`` for an error of shape (K, n, 2)."""
    out: dict[str, dict[str, float | None]] = {}
    for threshold in FORMATION_THRESHOLDS:
        out[f"{threshold:g}"] = {axis: _finite(settling_time(t, np.abs(error[..., k]).max(axis=1), threshold=threshold))
                                 for k, axis in enumerate("xy")}
    return out


def ugv_metrics(t: np.ndarray, positions: np.ndarray, commands: np.ndarray, leader_xy: np.ndarray,
                offsets: np.ndarray, *, R_in: float, saturation: float, stopped_at: float | None = None
                ) -> dict[str, Any]:
    """Metrics of one UGV controller; ``positions``, ``commands`` (K, 3, 2), ``leader_xy`` (K, 2).

    A controller stopped at ``stopped_at`` (its command was no longer finite: a pair reached
    ``R_in``) is measured up to that time only, and ``stopped_at`` is reported.

    Examples
    --------
    >>> t = np.linspace(0.0, 10.0, 11)
    >>> offsets = np.array([[-4.0, -4.0], [4.0, -4.0], [0.0, 4.0]])
    >>> positions = offsets[None] + np.exp(-t)[:, None, None]
    >>> m = ugv_metrics(t, positions, np.zeros_like(positions), np.zeros((11, 2)), offsets, R_in=3.0, saturation=5.0)
    >>> round(m["final_formation_error"], 6), m["min_ugv_distance"], m["saturated_share"]
    (6.4e-05, 8.0, 0.0)
    """
    if stopped_at is not None:
        keep = t < stopped_at
        t, positions, commands, leader_xy = t[keep], positions[keep], commands[keep], leader_xy[keep]
    error = positions - leader_xy[:, None, :] - offsets[None]
    tail = t >= t[0] + 0.9 * (t[-1] - t[0])
    pairs = [(i, j) for i in range(positions.shape[1]) for j in range(i + 1, positions.shape[1])]
    distance = np.stack([np.linalg.norm(positions[:, i] - positions[:, j], axis=-1) for i, j in pairs], axis=1)
    return {
        "formation_convergence_time": _axis_times(t, error),
        "residual_error": {axis: float(np.abs(error[tail, :, k]).max()) for k, axis in enumerate("xy")},
        "final_formation_error": float(np.linalg.norm(error[-1], axis=-1).max()),
        "final_formation_error_per_ugv": np.linalg.norm(error[-1], axis=-1).tolist(),
        "min_ugv_distance": float(distance.min()),
        "min_ugv_distance_time": float(t[np.unravel_index(np.argmin(distance), distance.shape)[0]]),
        "R_in": float(R_in),
        "collision_free": bool(distance.min() > R_in) and stopped_at is None,
        "stopped_at": stopped_at,
        "saturated_share": float(np.mean(np.any(np.abs(commands) >= saturation, axis=(1, 2)))),
        "largest_command": float(np.abs(commands).max()),
    }


def uav_metrics(t: np.ndarray, estimates: np.ndarray, leader: np.ndarray, uav_positions: np.ndarray,
                uav_offsets: np.ndarray) -> dict[str, Any]:
    """The estimator's and the UAVs' numbers; ``estimates`` (K, N, 3), ``leader`` (K, ≥3), ``uav_positions`` (K, 6, 3)."""
    estimation = np.abs(estimates - leader[:, None, :3])
    times = {coordinate: _finite(settling_time(t, estimation[..., k].max(axis=1), threshold=ESTIMATOR_THRESHOLD))
             for k, coordinate in enumerate(("x", "y", "theta"))}
    planar = uav_positions[..., :2] - leader[:, None, :2] - uav_offsets[None, :, :2]
    norm = np.linalg.norm(planar, axis=-1)
    return {
        "estimator_convergence_time": times,
        "estimator_final_error": estimation[-1].max(axis=0).tolist(),
        "uav_formation_convergence_time": {f"{threshold:g}": _finite(settling_time(t, norm.max(axis=1),
                                                                                    threshold=threshold))
                                           for threshold in FORMATION_THRESHOLDS},
        "uav_final_formation_error": float(norm[-1].max()),
        "uav_final_formation_error_per_uav": norm[-1].tolist(),
        "uav_final_altitude": uav_positions[-1, :, 2].tolist(),
    }


def formation_metrics(run: Any) -> dict[str, Any]:
    """Every metric of a :class:`sims.li2025_loop.FormationRun`; JSON-ready."""
    problem = run.problem
    leader = run.leader
    out = {"uav": uav_metrics(run.t, run.estimates, leader, run.uav_positions, np.array(problem.uav_offsets)),
           "ugv": {}, "t_end": float(run.t[-1]), "dt": run.dt, "diverged": run.diverged,
           "diverged_at": run.diverged_at, "wall_time_s": run.wall_time}
    for name, record in run.ugv.items():
        out["ugv"][name] = ugv_metrics(run.t, record.positions, record.commands, leader[:, :2],
                                       np.array(problem.ugv_offsets), R_in=problem.ugv.R_in,
                                       saturation=problem.ugv.saturation, stopped_at=record.stopped_at)
    out["R_in"] = problem.ugv.R_in
    return out
