r"""What a wu2025 run measured: wu2025 §4's indicators, the executions, the constraints, next to the paper.

Per scheme (:func:`scheme_metrics`):

* §4's indicators per follower, on the synchronisation error ``β_iα1`` (16) over the horizon ``T_h``:
  ``IAE = ∫ Σ_α|β_iα1| dt / 3``, ``ITAE = ∫ t Σ_α|β_iα1| dt / 3``,
  ``RMSE = √(∫ Σ_α β_iα1² dt / (3 T_h))`` (trapezoidal on the record);
* the bipartite error in the original coordinates, ``e_iα = L_iα1 − τ_i y_0α`` (what a user
  flies; the same for every law, whereas ``β`` is in each law's own coordinates): the same three
  indicators on it (``iae_bipartite``, …), its final value and the time after which it stays below
  0.1 and 0.05 rad;
* executions per channel, ``updates_total``, the data transmission rate ``DTR = J_iα/N_TTM``
  (§4: ``N_TTM`` = the time-triggered count, ``t_end/dt + 1``), the shortest realised and (self-
  triggered) computed inter-execution times, and the share of computed intervals shorter than the
  grid step (served one step later: the count is then limited by the grid);
* the largest constraint violation after ``T`` (``max_constraint_violation_after_T``, the largest
  ``max(L − u, ℓ − L)`` over every angle and rate and ``t ≥ T``: ``≤ 0`` means every state is
  inside), and the largest violation at ``t = 0`` (the deferral's starting point);
* the largest gap ``|ϵ* − ϵ|`` before an execution against the ``g + ḡ`` of (37), and the share of
  time the applied command is saturated.

:data:`PAPER_TABLE1` and :data:`PAPER_TABLE2` are the paper's Tables 1 and 2 as printed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from sims.metrics import iae, itae, settling_time
from sims.wu2025_loop import AttitudeRun, SchemeRun
from sims.wu2025_plant import leader_signals
from stability.deferred_constraints import constraint_transform, inverse_constraint_transform
from stability.wu2025_problem import AttitudeProblem

__all__ = ["scheme_metrics", "attitude_metrics", "ExecutionSummary", "summarise_executions", "untf_consensus_offset", "PAPER_TABLE1", "PAPER_TABLE2", "ERROR_THRESHOLDS"]

#: Thresholds [rad] of the original-coordinate convergence times.
ERROR_THRESHOLDS = (0.1, 0.05)
#: wu2025 Table 1 (per follower F1–F4).
PAPER_TABLE1 = {
    "faetc": {"iae": [1.816, 1.552, 2.07, 2.105], "itae": [12.98, 12.89, 12.88, 12.96],
              "rmse": [0.247, 0.2409, 0.2587, 0.2601]},
    "stm": {"iae": [0.805, 0.7638, 0.9405, 1.793], "itae": [2.327, 4.111, 1.56, 8.326],
            "rmse": [0.0846, 0.1233, 0.1104, 0.2075]},
}
#: wu2025 Table 2: executions per channel ``J_iα`` (rows F1–F4, columns φ, θ, ψ) in 20 s at 1 ms.
PAPER_TABLE2 = {
    "ttm": [[20001] * 3] * 4,
    "etm": [[1502, 1487, 978], [1455, 1600, 1075], [1512, 1006, 1006], [1564, 1619, 1114]],
    "stm": [[604, 1036, 550], [900, 971, 690], [914, 1029, 954], [986, 1141, 919]],
}


def untf_consensus_offset(problem: AttitudeProblem, t: float) -> np.ndarray:
    """``S⁻¹(τ_i S(y_0)) − τ_i y_0`` at ``t ≥ T*``, (N, 3): where ``β = 0`` puts the angles, minus the target.

    ``β_iα1 = 0`` for every follower means ``S(L_i) = τ_i S(y_0)`` (``L + B`` nonsingular); the UNTF
    is odd only for symmetric bounds, so the antagonistic faction (``τ_i = −1``) settles at
    ``S⁻¹(−S(y_0)) ≠ −y_0`` when ``C̲ ≠ C̄``. Zero for the leader's faction.

    Examples
    --------
    >>> from stability.wu2025_problem import WU2025_PROBLEM
    >>> untf_consensus_offset(WU2025_PROBLEM, 20.0).round(4)[:2].tolist()
    [[-0.0, 0.0, 0.0], [0.0174, -0.0096, -0.0]]
    """
    lower, upper = -problem.bounds.lower(t)[0], problem.bounds.upper(t)[0]
    y0 = leader_signals(problem.leader, t)[0]
    tau = problem.factions[:, None]
    settled = inverse_constraint_transform(tau * constraint_transform(y0, lower, upper), lower, upper)
    return settled - tau * y0


@dataclass(frozen=True)
class ExecutionSummary:
    """What the metrics take from a scheme's executions: from the per-channel records
    (:func:`summarise_executions`) or kept step by step (a batch of draws, :mod:`sims._wu2025_batch`).

    Attributes
    ----------
    counts : ndarray (N, 3)
        Executions per channel.
    min_realised, min_computed : float or None
        Shortest realised inter-execution time; shortest computed (36) interval (self-triggered).
    below_dt_share : float or None
        Share of the computed intervals shorter than the grid step (self-triggered).
    largest_gap : float
        Largest ``|ϵ* − ϵ|`` before an execution (0 without any).
    beyond_share, beyond_share_after_T : float or None
        Share of the executions (after the first, from 0 and from ``T``) whose gap exceeded (37)'s ``g + ḡ``.
    """

    counts: np.ndarray
    min_realised: float | None
    min_computed: float | None
    below_dt_share: float | None
    largest_gap: float
    beyond_share: float | None
    beyond_share_after_T: float | None


def summarise_executions(scheme: SchemeRun, dt: float, gap_bound: float, T: float) -> ExecutionSummary:
    """The :class:`ExecutionSummary` of a scheme's per-channel records."""
    realised = [float(np.diff(e).min()) for row in scheme.executions for e in row if len(e) > 1]
    computed = None if scheme.computed_intervals is None else \
        min((float(v.min()) for row in scheme.computed_intervals for v in row if v.size), default=None)
    return ExecutionSummary(
        counts=scheme.counts, min_realised=min(realised) if realised else None, min_computed=computed,
        below_dt_share=None if scheme.computed_intervals is None else _below(scheme, dt),
        largest_gap=float(scheme.largest_gap.max()), beyond_share=_share(scheme, gap_bound, t_from=0.0),
        beyond_share_after_T=_share(scheme, gap_bound, t_from=T))


def _integral(t: np.ndarray, values: np.ndarray) -> float:
    return float(np.sum(0.5 * (values[1:] + values[:-1]) * np.diff(t)))


def _violation(run: AttitudeRun, scheme: SchemeRun) -> np.ndarray:
    """``max(L − u, ℓ − L)`` per record, follower, order and axis, (K, N, 2, 3)."""
    bounds = run.problem.bounds
    lower = np.moveaxis(bounds.lower(run.t), -1, 0)[:, None]   # (K, 1, 2, 3)
    upper = np.moveaxis(bounds.upper(run.t), -1, 0)[:, None]
    states = np.stack([scheme.angles, scheme.rates], axis=-2)   # (K, N, 2, 3)
    return np.maximum(states - upper, lower - states)


def scheme_metrics(run: AttitudeRun, name: str, executions: ExecutionSummary | None = None) -> dict[str, Any]:
    """The metrics of one scheme of ``run`` (module doc); JSON-ready.

    ``executions`` replaces the summary of the scheme's execution records (:func:`summarise_executions`).

    Examples
    --------
    >>> from sims.wu2025_loop import simulate_attitude
    >>> from stability.wu2025_problem import WU2025_PROBLEM
    >>> run = simulate_attitude(WU2025_PROBLEM, t_end=0.05, record_every=5)
    >>> m = scheme_metrics(run, "ttm")
    >>> m["updates_total"], m["dtr"][0][0], len(m["iae"])
    (612, 1.0, 4)
    """
    scheme = run.schemes[name]
    problem = run.problem
    t = run.t
    horizon = float(t[-1] - t[0])
    abs_sum = np.abs(scheme.beta1).sum(axis=-1) / 3.0                          # (K, N)
    square_sum = (scheme.beta1 ** 2).sum(axis=-1)
    y0 = np.moveaxis(leader_signals(problem.leader, t)[0], -1, 0)               # (K, 3)
    error = scheme.angles - problem.factions[None, :, None] * y0[:, None, :]    # (K, N, 3)
    worst = np.abs(error).max(axis=(1, 2))
    e_sum, e_square = np.abs(error).sum(axis=-1) / 3.0, (error ** 2).sum(axis=-1)
    violation = _violation(run, scheme)
    after = t >= problem.gains.T - 1e-12
    n_ttm = int(round(horizon / run.dt)) + 1
    g = problem.gains
    summary = summarise_executions(scheme, run.dt, g.g + g.g_bar, g.T) if executions is None else executions
    counts = summary.counts
    out: dict[str, Any] = {
        "iae": [iae(t, abs_sum[:, i]) for i in range(problem.n_followers)],
        "itae": [itae(t, abs_sum[:, i]) for i in range(problem.n_followers)],
        "rmse": [_rms(t, square_sum[:, i], horizon) for i in range(problem.n_followers)],
        "iae_bipartite": [iae(t, e_sum[:, i]) for i in range(problem.n_followers)],
        "itae_bipartite": [itae(t, e_sum[:, i]) for i in range(problem.n_followers)],
        "rmse_bipartite": [_rms(t, e_square[:, i], horizon) for i in range(problem.n_followers)],
        "final_beta1": float(np.abs(scheme.beta1[-1]).max()),
        "final_bipartite_error": float(worst[-1]),
        "bipartite_error_final_per_follower": np.abs(error[-1]).max(axis=-1).tolist(),
        "bipartite_error_final": error[-1].tolist(),
        "executions": counts.tolist(),
        "updates_total": int(counts.sum()),
        "dtr": (counts / n_ttm).tolist(),
        "time_triggered_count": n_ttm,
        "min_inter_execution_time": summary.min_realised,
        "min_computed_interval": summary.min_computed,
        "computed_intervals_below_dt_share": summary.below_dt_share,
        "max_constraint_violation_after_T": float(violation[after].max()) if after.any() else None,
        "max_constraint_violation_at_start": float(violation[0].max()),
        "largest_gap_before_execution": summary.largest_gap,
        "gap_bound_37": g.g + g.g_bar,
        "share_of_executions_beyond_gap_bound_37": summary.beyond_share,
        "share_of_executions_beyond_gap_bound_37_after_T": summary.beyond_share_after_T,
        "saturated_share": float(np.mean(np.abs(scheme.applied) >= g.saturation)),
        "largest_command": float(np.abs(scheme.command).max()),
    }
    for threshold in ERROR_THRESHOLDS:
        out[f"bipartite_convergence_time_{threshold:g}"] = _finite(settling_time(t, worst, threshold=threshold))
        beta_worst = np.abs(scheme.beta1).max(axis=(1, 2))
        out[f"beta1_convergence_time_{threshold:g}"] = _finite(settling_time(t, beta_worst, threshold=threshold))
    return out


def _rms(t: np.ndarray, square_sum: np.ndarray, horizon: float) -> float | None:
    # a run that diverged at its first node has one record: no time to average over
    return math.sqrt(_integral(t, square_sum) / (3.0 * horizon)) if horizon > 0 else None


def _below(scheme: SchemeRun, dt: float) -> float:
    """Share of the computed (36) intervals shorter than the grid step (realised as ``dt``)."""
    values = np.concatenate([v for row in scheme.computed_intervals for v in row])
    return float(np.mean(values < dt - 1e-12)) if values.size else 0.0


def _share(scheme: SchemeRun, bound: float, *, t_from: float) -> float | None:
    """Share of the executions after ``t_from`` whose pre-execution gap exceeded ``bound``."""
    beyond = total = 0
    for times_row, gaps_row in zip(scheme.executions, scheme.gaps):
        for times, gaps in zip(times_row, gaps_row):
            late = times[1:] >= t_from  # gaps start at the second execution
            beyond += int(np.sum(gaps[late] > bound))
            total += int(np.sum(late))
    return beyond / total if total else None


def _finite(value: float) -> float | None:
    return None if not math.isfinite(value) else float(value)


def attitude_metrics(run: AttitudeRun, executions: dict[str, ExecutionSummary] | None = None) -> dict[str, Any]:
    """Every scheme's metrics, the paper's tables and the run's facts; JSON-ready.

    ``executions``: per scheme, an :class:`ExecutionSummary` that replaces its records' (:func:`scheme_metrics`).
    """
    executions = executions or {}
    return {
        "schemes": {name: scheme_metrics(run, name, executions.get(name)) for name in run.schemes},
        "paper": {"table1": PAPER_TABLE1, "table2": PAPER_TABLE2},
        "t_end": float(run.t[-1]), "dt": run.dt, "diverged": run.diverged, "diverged_at": run.diverged_at,
        "wall_time_s": run.wall_time,
        "constraint_time_T": run.problem.gains.T,
        "factions": run.problem.factions.tolist(),
        "untf_consensus_offset_final": untf_consensus_offset(run.problem, float(run.t[-1])).tolist(),
    }
