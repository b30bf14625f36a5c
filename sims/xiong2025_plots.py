r"""The figures of xiong2025 §4 (the paper's Figs. 2–10) for one closed-loop run.

From a :class:`sims.xiong2025_loop.ConsensusRun` (one scenario, one initial condition, all four
controllers):

* :func:`plot_estimation` — the leader's output ``x_01`` and every follower's DFTO estimate
  ``x̂^i_01``, then ``max_i |x̂^i_0k − x_0k|`` per channel on a log axis with the threshold and
  Theorem 1's ``T_o`` (Figs. 2, 6);
* :func:`plot_tracking` — ``x_i1`` of every follower against ``x_01``, one controller (Figs. 3, 7);
* :func:`plot_errors_inputs` — one follower's tracking error ``x_i1 − x_01`` and input ``u_i``
  under every controller (Figs. 4, 8);
* :func:`plot_disturbance` — one follower's disturbances ``d_ij`` and FTDO estimates ``d̂_ij``,
  ``j = 1, 2, 3`` (Figs. 5, 9);
* :func:`plot_itae` — grouped bars of the ITAE per follower and controller (Fig. 10);
* :func:`plot_all` — the five into a folder under fixed names.

The paper shows follower 4 in scenario 1 and follower 5 in scenario 2; those are the defaults of
``follower`` (1-based, as in the labels).  The paper draws initial conditions (a) and (b) side by
side in one figure; here a figure is one run, and its title names the scenario and the initial
condition.

As :mod:`sims.bipartite_plots`: Matplotlib's object API on the Agg canvas, no pyplot state, each
file written atomically through :func:`sims.record.atomic_write` (the helpers of
:mod:`sims._figures`).  Bad arguments raise :class:`~stability.errors.SpecError` naming the field,
before anything is written.
"""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np

from sims._figures import DECADES, gaps_at_zero, new_figure, save_png, symlog_threshold, time_axes
from sims.xiong2025_controller import Compensation
from sims.xiong2025_loop import ConsensusRun
from sims.xiong2025_metrics import TRACKING_THRESHOLD, ConsensusMetrics, ControllerMetrics, consensus_metrics
from stability._checks import finite_number
from stability.errors import SpecError

__all__ = ["plot_estimation", "plot_tracking", "plot_errors_inputs", "plot_disturbance", "plot_itae", "plot_all",
           "FIGURE_FILES"]

#: The file names of :func:`plot_all`, in the order of its result.
FIGURE_FILES = ("estimation.png", "tracking.png", "errors_inputs.png", "disturbance.png", "itae.png")

#: The follower §4 shows, per scenario (1-based).
_PAPER_FOLLOWER = {1: 4, 2: 5}
# One colour per controller, the same in every figure; the proposed ASDE drawn heavier.
_CONTROLLER_COLOURS = {"asde": "C3", "acdn": "C1", "cdn": "C2", "nbcdc": "C0"}
_BOUND_STYLE = dict(color="k", linestyle="-.", linewidth=1.0)


# --- arguments -------------------------------------------------------------------------------------

def _check_run(run: object) -> ConsensusRun:
    if not isinstance(run, ConsensusRun):
        raise SpecError("run", f"expected a ConsensusRun, got {type(run).__name__}")
    return run


def _check_follower(run: ConsensusRun, follower: object) -> int:
    """The 0-based index of the 1-based ``follower`` (default: §4's, or the last if there are fewer)."""
    count = run.setting.n_followers
    if follower is None:
        return min(_PAPER_FOLLOWER[run.setting.scenario], count) - 1
    if isinstance(follower, bool) or not isinstance(follower, (int, np.integer)) or not 1 <= follower <= count:
        raise SpecError("follower", f"expected an integer follower in 1 … {count} (1-based), got {follower!r}")
    return int(follower) - 1


def _check_compensation(run: ConsensusRun, compensation: object) -> int:
    """Index of ``compensation`` (a :class:`Compensation` or its value) on the run's controller axis."""
    known = [c.value for c in run.compensations]
    if not isinstance(compensation, (Compensation, str)):
        raise SpecError("compensation", f"expected one of {known}, got {compensation!r}")
    return run.controller(compensation)  # SpecError naming ``compensation`` with the expected values


def _check_bound(bound: object) -> float | None:
    """``T_o`` as a float > 0 (``inf`` allowed: no bound within the axis) or ``None``."""
    if bound is None:
        return None
    if isinstance(bound, bool) or not isinstance(bound, (int, float, np.integer, np.floating)) or not bound > 0:
        raise SpecError("bound", f"expected a number > 0 (Theorem 1's T_o) or None, got {bound!r}")
    return float(bound)


def _check_metrics(metrics: object, field: str) -> ConsensusMetrics:
    if not isinstance(metrics, ConsensusMetrics):
        raise SpecError(field, f"expected a ConsensusMetrics{' or a ConsensusRun' if field != 'metrics' else ''}, "
                               f"got {type(metrics).__name__}")
    if not metrics.controllers:
        raise SpecError(f"{field}.controllers", "expected at least one controller, got none")
    counts = set()
    for name, m in metrics.controllers.items():
        if not isinstance(m, ControllerMetrics):
            raise SpecError(f"{field}.controllers[{name!r}]", f"expected ControllerMetrics, got {type(m).__name__}")
        counts.add(len(m.itae))
    if len(counts) != 1 or 0 in counts:
        raise SpecError(f"{field}.controllers", f"expected one ITAE per follower for every controller, got "
                                               f"{ {name: len(m.itae) for name, m in metrics.controllers.items()} }")
    return metrics


# --- drawing helpers -------------------------------------------------------------------------------

def _setting_label(run: ConsensusRun) -> str:
    return f"scenario {run.setting.scenario}, initial condition ({run.setting.initial})"


def _controller_label(name: str) -> str:
    return name.upper()


def _controller_style(k: int, name: str) -> dict:
    return dict(color=_CONTROLLER_COLOURS.get(name, f"C{(k + 4) % 10}"), linewidth=1.4 if name == "asde" else 1.0,
                label=_controller_label(name))


def _finish(axes) -> None:
    for axis in axes:
        axis.grid(True, which="both", alpha=0.3)
        handles, _ = axis.get_legend_handles_labels()
        if handles:
            axis.legend(loc="best", fontsize="small", ncols=min(4, 1 + len(handles) // 4))


def _finite_positive(values: np.ndarray) -> np.ndarray:
    """Values a log axis can show; zeros and non-finite values become gaps (NaN)."""
    return gaps_at_zero(np.where(np.isfinite(values), values, np.nan))


# --- figures ---------------------------------------------------------------------------------------

def plot_estimation(run: ConsensusRun, path: str | os.PathLike, *, threshold: float = TRACKING_THRESHOLD,
                    bound: float | None = None, title: str | None = None) -> Path:
    """The DFTO's estimate of the leader's output (Figs. 2, 6).

    Top: ``x_01`` (black) and every follower's ``x̂^i_01``.  Bottom: ``max_i |x̂^i_0k − x_0k|`` for
    the channels ``k = 1, 2, 3`` on a log axis, with ``threshold`` (dashed) and Theorem 1's bound
    ``T_o`` (dash-dotted vertical line).  A bound beyond the time axis is not drawn; its legend
    entry says so and the axis keeps the run's span.

    Parameters
    ----------
    run : ConsensusRun
    path : path
        The PNG to write.
    threshold : float
        Level of the bottom panel, ``> 0`` (default: the metrics' tracking threshold, 0.02 rad).
    bound : float, optional
        ``T_o`` of Theorem 1 [s], ``> 0`` (``inf`` allowed).
    title : str, optional
        Default: ``"leader output estimation (DFTO), scenario s, initial condition (x)"``.

    Returns
    -------
    pathlib.Path
        The file written.

    Raises
    ------
    SpecError
        Naming ``run``, ``threshold`` or ``bound``.
    """
    run = _check_run(run)
    threshold = finite_number(threshold, "threshold", low=0.0)
    bound = _check_bound(bound)
    t, observer = run.t, run.observer
    figure, axes = time_axes(2, title or f"leader output estimation (DFTO), {_setting_label(run)}")
    for i in range(observer.xhat.shape[1]):
        axes[0].plot(t, observer.xhat[:, i, 0], color=f"C{i % 10}", linewidth=0.9, linestyle="--",
                     label=f"x̂^{i + 1}_01")
    axes[0].plot(t, observer.x0[:, 0], color="k", linewidth=1.4, label="x_01 (leader)")
    axes[0].set_ylabel("x_01, x̂^i_01 [rad]")
    error = np.abs(observer.estimation_error).max(axis=1)  # (K, 3)
    for k in range(error.shape[1]):
        axes[1].plot(t, _finite_positive(error[:, k]), color=f"C{k % 10}", linewidth=1.0,
                     label=f"max_i |x̂^i_0{k + 1} − x_0{k + 1}|")
    axes[1].axhline(threshold, color="k", linestyle="--", linewidth=0.9, label=f"threshold {threshold:g}")
    axes[1].set_yscale("log")
    axes[1].set_ylabel("estimation error")
    if bound is not None:
        if bound <= t[-1]:
            for axis in axes:
                axis.axvline(bound, label=f"T_o (Theorem 1) = {bound:.3g} s" if axis is axes[1] else None,
                             **_BOUND_STYLE)
        else:  # a legend entry only: stretching the axis would squeeze the run
            value = f"{bound:.3g} s" if math.isfinite(bound) else "∞"
            axes[1].plot([], [], label=f"T_o (Theorem 1) = {value}, beyond t_end = {t[-1]:g} s", **_BOUND_STYLE)
    _finish(axes)
    return save_png(figure, path)


def plot_tracking(run: ConsensusRun, path: str | os.PathLike, *, compensation: Compensation | str = "asde",
                  title: str | None = None) -> Path:
    """Every follower's output ``x_i1`` against the leader's ``x_01`` (black) under one controller (Figs. 3, 7).

    Parameters
    ----------
    run : ConsensusRun
    path : path
    compensation : Compensation or str
        One of the run's controllers (default ``"asde"``, the paper's).
    title : str, optional

    Returns
    -------
    pathlib.Path

    Raises
    ------
    SpecError
        Naming ``run`` or ``compensation``.
    """
    run = _check_run(run)
    k = _check_compensation(run, compensation)
    name = _controller_label(run.compensations[k].value)
    figure, axes = time_axes(1, title or f"leader output tracking ({name}), {_setting_label(run)}")
    axis = axes[0]
    for i in range(run.x.shape[2]):
        axis.plot(run.t, run.x[:, k, i, 0], color=f"C{i % 10}", linewidth=1.0, label=f"x_{i + 1}1")
    axis.plot(run.t, run.observer.x0[:, 0], color="k", linewidth=1.4, linestyle="--", label="x_01 (leader)")
    axis.set_ylabel("x_i1 [rad]")
    _finish(axes)
    return save_png(figure, path)


def plot_errors_inputs(run: ConsensusRun, path: str | os.PathLike, *, follower: int | None = None,
                       title: str | None = None) -> Path:
    """One follower's tracking error ``x_i1 − x_01`` (top) and input ``u_i`` (bottom), every controller (Figs. 4, 8).

    The input panel is symlog when its peak exceeds its median magnitude 100 times (the fixed-time
    terms make the first inputs much larger than the later ones).

    Parameters
    ----------
    run : ConsensusRun
    path : path
    follower : int, optional
        1-based; default 4 in scenario 1, 5 in scenario 2 (as §4).
    title : str, optional

    Returns
    -------
    pathlib.Path

    Raises
    ------
    SpecError
        Naming ``run`` or ``follower``.
    """
    run = _check_run(run)
    i = _check_follower(run, follower)
    figure, axes = time_axes(2, title or f"follower {i + 1}: tracking error and control input, "
                                          f"{_setting_label(run)}")
    error = run.tracking_error
    for k, compensation in enumerate(run.compensations):
        style = _controller_style(k, compensation.value)
        axes[0].plot(run.t, error[:, k, i], **style)
        axes[1].plot(run.t, run.u[:, k, i], **style)
    axes[0].axhline(0.0, color="0.5", linewidth=0.6, zorder=0)
    axes[0].set_ylabel(f"x_{i + 1}1 − x_01 [rad]")
    linthresh = symlog_threshold(run.u[:, :, i])
    if linthresh is not None:
        axes[1].set_yscale("symlog", linthresh=linthresh)
    axes[1].set_ylabel(f"u_{i + 1}")
    _finish(axes)
    return save_png(figure, path)


def plot_disturbance(run: ConsensusRun, path: str | os.PathLike, *, follower: int | None = None,
                     compensation: Compensation | str = "asde", title: str | None = None) -> Path:
    """One follower's disturbances ``d_ij`` (black) and FTDO estimates ``d̂_ij`` (dashed), ``j = 1, 2, 3``.

    Figs. 5 and 9, one panel per channel.

    Parameters
    ----------
    run : ConsensusRun
    path : path
    follower : int, optional
        1-based; default 4 in scenario 1, 5 in scenario 2.
    compensation : Compensation or str
        The controller whose loop the FTDO ran in (default ``"asde"``).
    title : str, optional

    Returns
    -------
    pathlib.Path

    Raises
    ------
    SpecError
        Naming ``run``, ``follower`` or ``compensation``.
    """
    run = _check_run(run)
    i = _check_follower(run, follower)
    k = _check_compensation(run, compensation)
    compensation = run.compensations[k].value
    figure, axes = time_axes(3, title or f"disturbance observation (FTDO, {_controller_label(compensation)}), "
                                          f"follower {i + 1}, {_setting_label(run)}")
    colour = _controller_style(k, compensation)["color"]
    for j, axis in enumerate(axes):
        axis.plot(run.t, run.d[:, i, j], color="k", linewidth=1.2, label=f"d_{i + 1}{j + 1}")
        axis.plot(run.t, run.dhat[:, k, i, j], color=colour, linewidth=1.1, linestyle="--",
                  label=f"d̂_{i + 1}{j + 1}")
        axis.set_ylabel(f"d_{i + 1}{j + 1}, d̂_{i + 1}{j + 1}")
    _finish(axes)
    return save_png(figure, path)


def plot_itae(metrics_or_run: ConsensusMetrics | ConsensusRun, path: str | os.PathLike, *,
              title: str | None = None) -> Path:
    """Grouped bars of the ITAE ``∫ t |x_i1 − x_01| dt`` per follower, one bar per controller (Fig. 10).

    The axis is logarithmic when the positive values span more than two decades.

    Parameters
    ----------
    metrics_or_run : ConsensusMetrics or ConsensusRun
        A run is reduced with :func:`sims.xiong2025_metrics.consensus_metrics`.
    path : path
    title : str, optional
        Default ``"ITAE per follower"``, with the scenario and initial condition when given a run
        (metrics do not carry them).

    Returns
    -------
    pathlib.Path

    Raises
    ------
    SpecError
        Naming ``metrics_or_run`` (neither metrics nor a run) or ``metrics_or_run.controllers``.
    """
    default = "ITAE per follower"
    if isinstance(metrics_or_run, ConsensusRun):
        default = f"{default}, {_setting_label(metrics_or_run)}"
        metrics_or_run = consensus_metrics(metrics_or_run)
    metrics = _check_metrics(metrics_or_run, "metrics_or_run")
    names = list(metrics.controllers)
    values = np.array([metrics.controllers[name].itae for name in names], dtype=float)  # (C, N)
    values = np.where(np.isfinite(values), values, np.nan)
    n_controllers, n_followers = values.shape
    width = 0.8 / n_controllers
    figure = new_figure((7.5, 4.0))
    axis = figure.subplots()
    positive = values[values > 0]
    log = positive.size > 0 and positive.max() > DECADES * positive.min()  # more than two decades: log axis
    for k, name in enumerate(names):
        style = _controller_style(k, name)
        offsets = np.arange(n_followers) + (k - (n_controllers - 1) / 2) * width
        axis.bar(offsets, values[k], width, color=style["color"], label=style["label"], log=log)
    if log:  # zero bars vanish below the axis
        axis.set_ylim(bottom=positive.min() / 2.0)
    axis.set_xticks(np.arange(n_followers), [f"follower {i + 1}" for i in range(n_followers)])
    axis.set_ylabel("ITAE ∫ t |x_i1 − x_01| dt")
    axis.set_title(title or default)
    axis.grid(True, axis="y", which="both", alpha=0.3)
    axis.legend(loc="best", fontsize="small", ncols=min(4, n_controllers))
    return save_png(figure, path)


def plot_all(run: ConsensusRun, out_dir: str | os.PathLike, *, metrics: ConsensusMetrics | None = None,
             bound: float | None = None, follower: int | None = None,
             compensation: Compensation | str = "asde") -> tuple[Path, ...]:
    """Write the five §4 figures of ``run`` into ``out_dir`` (created if missing); return their paths.

    Files, in this order (:data:`FIGURE_FILES`): ``estimation.png`` (:func:`plot_estimation`, with
    ``bound``), ``tracking.png`` (:func:`plot_tracking`, with ``compensation``), ``errors_inputs.png``
    (:func:`plot_errors_inputs`, with ``follower``), ``disturbance.png`` (:func:`plot_disturbance`,
    with both) and ``itae.png`` (:func:`plot_itae` of ``metrics``, default
    :func:`~sims.xiong2025_metrics.consensus_metrics` of ``run``).  The arguments are checked before
    the first file is written.

    Parameters
    ----------
    run : ConsensusRun
    out_dir : path
    metrics : ConsensusMetrics, optional
    bound : float, optional
        Theorem 1's ``T_o`` [s].
    follower : int, optional
        1-based; default §4's (4 in scenario 1, 5 in scenario 2).
    compensation : Compensation or str
        The controller of the tracking and disturbance figures (default ``"asde"``).

    Returns
    -------
    tuple of pathlib.Path

    Raises
    ------
    SpecError
        Naming ``run``, ``metrics``, ``bound``, ``follower`` or ``compensation``.

    Examples
    --------
    >>> import tempfile
    >>> from sims.xiong2025_loop import ConsensusSetting, simulate_consensus
    >>> run = simulate_consensus(ConsensusSetting(scenario=2, initial="b"), dt=1e-3, dt_observer=1e-4,
    ...                          t_end=0.1, record_dt=0.01)
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     paths = plot_all(run, folder, bound=0.05)
    ...     print([p.name for p in paths], {p.read_bytes()[:4] for p in paths})  # doctest: +NORMALIZE_WHITESPACE
    ['estimation.png', 'tracking.png', 'errors_inputs.png', 'disturbance.png', 'itae.png'] {b'\\x89PNG'}
    """
    run = _check_run(run)
    metrics = consensus_metrics(run) if metrics is None else _check_metrics(metrics, "metrics")
    bound = _check_bound(bound)
    _check_follower(run, follower)
    _check_compensation(run, compensation)
    estimation, tracking, errors_inputs, disturbance, itae = (Path(out_dir) / name for name in FIGURE_FILES)
    return (
        plot_estimation(run, estimation, bound=bound),
        plot_tracking(run, tracking, compensation=compensation),
        plot_errors_inputs(run, errors_inputs, follower=follower),
        plot_disturbance(run, disturbance, follower=follower, compensation=compensation),
        plot_itae(metrics, itae, title=f"ITAE per follower, {_setting_label(run)}"),
    )
