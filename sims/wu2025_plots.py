"""Figures of a wu2025 run, after the paper's Figs. 2–13, plus the executions against Table 2.

* ``angles.png`` (Fig. 2) and ``rates.png`` (Fig. 3): every follower's angles / rates with the
  moving bounds ``ℓ(t)``, ``u(t)``, the bipartite targets ``±y_0`` (angles) and ``T`` marked;
* ``sync_errors.png`` (Fig. 4): ``β_iα1`` per follower and axis, one line per scheme;
* ``indicators.png`` (Fig. 5): IAE, ITAE, RMSE per follower, ours and the paper's Table 1;
* ``inputs_F<i>.png`` (Figs. 6–9): the applied command ``ϵ`` and ``±ϵ̄`` per axis;
* ``intervals_F<i>.png`` (Figs. 10–13): the self-triggered inter-execution times, realised and
  computed, with ``(g + ḡ)/Ϝ``;
* ``executions.png``: executions per channel for every scheme, next to Table 2.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from sims._figures import new_figure, save_png, time_axes
from sims.wu2025_loop import AttitudeRun
from sims.wu2025_metrics import PAPER_TABLE1, PAPER_TABLE2
from sims.wu2025_plant import leader_signals

__all__ = ["plot_states", "plot_sync_errors", "plot_indicators", "plot_inputs", "plot_intervals",
           "plot_executions", "plot_all"]

_AXES = ("φ", "θ", "ψ")
_COLOURS = ("tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown")


def plot_states(run: AttitudeRun, path: str | os.PathLike, *, order: int = 0, scheme: str = "stm") -> Path:
    """Angles (``order = 0``, Fig. 2) or rates (``order = 1``, Fig. 3) of ``scheme`` with the bounds."""
    record = run.schemes[scheme]
    values = record.angles if order == 0 else record.rates
    bounds = run.problem.bounds
    lower, upper = bounds.lower(run.t)[order], bounds.upper(run.t)[order]
    what = "angles" if order == 0 else "rates"
    figure, axes = time_axes(3, f"{what} of F1–F{values.shape[1]} ({scheme}); bounds from T = {run.problem.gains.T:g} s")
    y0 = leader_signals(run.problem.leader, run.t)[order]
    for a, ax in enumerate(axes):
        for i in range(values.shape[1]):
            ax.plot(run.t, values[:, i, a], color=_COLOURS[i % len(_COLOURS)], lw=1.0, label=f"F{i + 1}")
        ax.plot(run.t, y0[a], "k:", lw=1.0, label="y0" if order == 0 else "ẏ0")
        ax.plot(run.t, -y0[a], "k-.", lw=0.8, label="−y0" if order == 0 else "−ẏ0")
        ax.plot(run.t, lower[a], color="grey", lw=1.2, ls="--", label="bounds")
        ax.plot(run.t, upper[a], color="grey", lw=1.2, ls="--")
        ax.axvline(run.problem.gains.T, color="grey", lw=0.6)
        ax.set_ylabel(f"{_AXES[a]}{'' if order == 0 else '̇'} [rad{'' if order == 0 else '/s'}]")
    axes[0].legend(loc="upper right", fontsize=7, ncol=4)
    return save_png(figure, path)


def plot_sync_errors(run: AttitudeRun, path: str | os.PathLike) -> Path:
    """``β_iα1`` of every scheme (Fig. 4): one row per follower, one column per axis."""
    n = run.problem.n_followers
    figure = new_figure((10.0, 1.0 + 2.0 * n))
    axes = figure.subplots(n, 3, sharex=True, squeeze=False)
    for s, (name, record) in enumerate(run.schemes.items()):
        for i in range(n):
            for a in range(3):
                axes[i, a].plot(run.t, record.beta1[:, i, a], color=_COLOURS[s % len(_COLOURS)], lw=0.9, label=name)
    for i in range(n):
        axes[i, 0].set_ylabel(f"F{i + 1}: β_i·1")
    for a in range(3):
        axes[0, a].set_title(_AXES[a])
        axes[-1, a].set_xlabel("t [s]")
    axes[0, 0].legend(fontsize=7)
    figure.suptitle("synchronisation errors β_iα1 (16)")
    return save_png(figure, path)


def plot_indicators(metrics: Mapping[str, Any], path: str | os.PathLike) -> Path:
    """IAE, ITAE, RMSE per follower of every scheme in ``metrics["schemes"]``, with Table 1 hatched (Fig. 5)."""
    schemes = metrics["schemes"]
    figure = new_figure((10.0, 3.6))
    axes = figure.subplots(1, 3)
    bars = [(name, schemes[name], False) for name in schemes] + \
        [(f"paper {name}", PAPER_TABLE1[name], True) for name in PAPER_TABLE1]
    width = 0.8 / len(bars)
    for ax, key in zip(axes, ("iae", "itae", "rmse")):
        for k, (label, values, paper) in enumerate(bars):
            x = np.arange(len(values[key])) + (k - (len(bars) - 1) / 2) * width
            ax.bar(x, values[key], width, label=label, color=_COLOURS[k % len(_COLOURS)],
                   hatch="//" if paper else None, alpha=0.55 if paper else 0.9)
        ax.set_xticks(range(len(bars[0][1][key])), [f"F{i + 1}" for i in range(len(bars[0][1][key]))])
        ax.set_title(key.upper())
    axes[0].legend(fontsize=7)
    figure.suptitle("performance indicators: ours (solid) and wu2025 Table 1 (hatched)")
    return save_png(figure, path)


def plot_inputs(run: AttitudeRun, path: str | os.PathLike, *, follower: int, scheme: str = "stm") -> Path:
    """The applied command of one follower (1-based) per axis, with ``±ϵ̄`` (Figs. 6–9)."""
    record = run.schemes[scheme]
    bound = run.problem.gains.saturation
    figure, axes = time_axes(3, f"F{follower}: applied command ϵ ({scheme}) and the saturation ±{bound:g}")
    for a, ax in enumerate(axes):
        ax.step(run.t, np.clip(record.applied[:, follower - 1, a], -bound, bound), where="post", lw=0.8,
                color=_COLOURS[a])
        ax.axhline(bound, color="grey", ls="--", lw=0.8)
        ax.axhline(-bound, color="grey", ls="--", lw=0.8)
        ax.set_ylabel(f"sat(ϵ_{_AXES[a]})")
    return save_png(figure, path)


def plot_intervals(run: AttitudeRun, path: str | os.PathLike, *, follower: int, scheme: str = "stm") -> Path:
    """Inter-execution times of one follower's channels (Figs. 10–13), with the longest ``(g + ḡ)/Ϝ``."""
    record = run.schemes[scheme]
    g = run.problem.gains
    figure, axes = time_axes(3, f"F{follower}: inter-execution times ({scheme})")
    for a, ax in enumerate(axes):
        times = record.executions[follower - 1][a]
        if times.size > 1:
            ax.plot(times[1:], np.diff(times), ".", ms=2.5, color=_COLOURS[a], label="realised")
        ax.axhline((g.g + g.g_bar) / g.Fv, color="grey", ls="--", lw=0.8, label="(g+ḡ)/Ϝ")
        ax.axhline(run.dt, color="grey", ls=":", lw=0.8, label="dt")
        ax.set_ylabel(f"{_AXES[a]} [s]")
    axes[0].legend(fontsize=7, loc="upper right")
    return save_png(figure, path)


def plot_executions(metrics: Mapping[str, Any], path: str | os.PathLike) -> Path:
    """Executions per channel of every event/self-triggered scheme, next to Table 2 (log scale)."""
    schemes = {name: m for name, m in metrics["schemes"].items() if name != "ttm"}
    figure = new_figure((10.0, 3.8))
    ax = figure.subplots()
    labels = [f"J{i + 1}{a + 1}" for i in range(4) for a in range(3)]
    series = [(name, np.ravel(m["executions"]), False) for name, m in schemes.items()]
    series += [(f"paper {name}", np.ravel(PAPER_TABLE2[name]), True) for name in ("etm", "stm")]
    width = 0.8 / len(series)
    for k, (label, values, paper) in enumerate(series):
        x = np.arange(len(values)) + (k - (len(series) - 1) / 2) * width
        ax.bar(x, values, width, label=label, color=_COLOURS[k % len(_COLOURS)], hatch="//" if paper else None,
               alpha=0.55 if paper else 0.9)
    ax.set_xticks(range(len(labels)), labels[:len(series[0][1])])
    ax.set_ylabel("executions")
    ax.legend(fontsize=7)
    ax.set_title(f"executions per channel (time-triggered: {metrics['schemes'].get('ttm', {}).get('time_triggered_count', '—')})")
    return save_png(figure, path)


def plot_all(run: AttitudeRun, out_dir: str | os.PathLike, *, metrics: Mapping[str, Any]) -> tuple[Path, ...]:
    """Write every figure of the module doc into ``out_dir``; return the paths.

    Examples
    --------
    >>> import tempfile
    >>> from sims.wu2025_loop import simulate_attitude
    >>> from sims.wu2025_metrics import attitude_metrics
    >>> from stability.wu2025_problem import WU2025_PROBLEM
    >>> run = simulate_attitude(WU2025_PROBLEM, t_end=0.1, record_every=10)
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     paths = plot_all(run, folder, metrics=attitude_metrics(run))
    ...     print(len(paths), {p.read_bytes()[:4] for p in paths})
    13 {b'\\x89PNG'}
    """
    folder = Path(out_dir)
    folder.mkdir(parents=True, exist_ok=True)
    scheme = "stm" if "stm" in run.schemes else next(iter(run.schemes))
    paths = [plot_states(run, folder / "angles.png", order=0, scheme=scheme),
             plot_states(run, folder / "rates.png", order=1, scheme=scheme),
             plot_sync_errors(run, folder / "sync_errors.png"),
             plot_indicators(metrics, folder / "indicators.png"),
             plot_executions(metrics, folder / "executions.png")]
    for i in range(1, run.problem.n_followers + 1):
        paths.append(plot_inputs(run, folder / f"inputs_F{i}.png", follower=i, scheme=scheme))
        paths.append(plot_intervals(run, folder / f"intervals_F{i}.png", follower=i, scheme=scheme))
    return tuple(paths)
