"""Time-series figures of kang2025 runs (:mod:`sims.bipartite_switching`), after the paper's Figs. 5–10.

* :func:`plot_channels` — positions or velocities of followers and leaders per coordinate (Figs. 5, 6);
* :func:`plot_nn_approximation` — the unknown dynamics ``g_i`` against the network's ``θ̂_iᵀδ_i`` (Fig. 7);
* :func:`plot_control` — the inputs ``u_i`` (Fig. 8);
* :func:`plot_errors` — the bipartite containment errors ``p̃`` or ``ṽ`` (Figs. 9, 10);
* :func:`plot_error_comparison` — ``‖p̃(t)‖₂``, ``‖ṽ(t)‖₂`` of several runs, log scale;
* :func:`plot_lyapunov_residual` — Lyapunov curves against residual-set levels and ``T_f,max``;
* :func:`plot_bipartite_figures` — the standard set of one run into a folder, including the
  spatial figures of :mod:`sims.bipartite_space_plots` (the plane, Fig. 4, and the 3-D case, Fig. 13).

Followers are coloured by faction (shades of blue for the cooperative C(1), of red for the
antagonistic C(2), one shade per follower), leaders are black; thin grey vertical lines mark the
switching instants. The run does not carry its scenario, so the faction signs ``Y`` (a row of
``scenario.blocks(k)[2]``) and the dwell time are arguments; without a dwell time the switches are
read off the recorded topology index.

As :mod:`sims.containment_plots`: Matplotlib's object API on the Agg canvas, no pyplot state, each
file written through :func:`sims.record.atomic_write` (the helpers of :mod:`sims._figures`; the
checks and styles shared with :mod:`sims.bipartite_space_plots` are in :mod:`sims._bipartite_figures`).
"""

from __future__ import annotations

import math
import os
from pathlib import Path
from typing import Mapping, Sequence

import numpy as np

from sims._bipartite_figures import (
    check_run,
    check_signs,
    dwell_instants,
    follower_colours,
    follower_labels,
    positive_number,
    switch_times,
)
from sims._figures import gaps_at_zero, new_figure, save_png, symlog_threshold, time_axes
from sims.bipartite_space_plots import plot_plane, plot_space
from sims.bipartite_switching import BipartiteRun
from stability.errors import SpecError

__all__ = [
    "plot_bipartite_figures",
    "plot_channels",
    "plot_control",
    "plot_error_comparison",
    "plot_errors",
    "plot_lyapunov_residual",
    "plot_nn_approximation",
]

_SWITCH_STYLE = dict(color="0.55", linewidth=0.6, zorder=0)


# --- arguments -------------------------------------------------------------------------------------

def _check_quantity(quantity: object) -> str:
    if quantity not in ("p", "v"):
        raise SpecError("quantity", f"expected 'p' (positions) or 'v' (velocities), got {quantity!r}")
    return quantity


# --- drawing helpers -------------------------------------------------------------------------------

def _coordinate(c: int, n: int) -> str:
    return "xyz"[c] if n <= 3 else str(c + 1)


def _mark_switches(axis, instants: np.ndarray) -> None:
    for k, instant in enumerate(instants):
        axis.axvline(instant, label="switch" if k == 0 else None, **_SWITCH_STYLE)


def _finish(axes, instants: np.ndarray) -> None:
    for axis in axes:
        _mark_switches(axis, instants)
        axis.grid(True, which="both", alpha=0.3)
    handles, _ = axes[0].get_legend_handles_labels()
    axes[0].legend(loc="upper right", fontsize="small", ncols=min(4, 1 + len(handles) // 5))


# --- one run -------------------------------------------------------------------------------------

def _per_coordinate(run: BipartiteRun, values: np.ndarray, path: str | os.PathLike, *, symbol: str, title: str,
                    signs: np.ndarray | None, dwell_time: float | None, leaders: np.ndarray | None = None,
                    dashed: np.ndarray | None = None, symlog: bool = False) -> Path:
    """Followers' ``values`` (T, N, n) per coordinate; optional leaders (black) and dashed companions."""
    N, n = values.shape[1:]
    colours, labels = follower_colours(N, signs), follower_labels(N, signs)
    linthresh = symlog_threshold(values) if symlog else None
    figure, axes = time_axes(n, title, xlabel="t")
    for c, axis in enumerate(axes):
        for i in range(N):
            axis.plot(run.t, values[:, i, c], color=colours[i], linewidth=0.9, label=labels[i])
            if dashed is not None:
                axis.plot(run.t, dashed[:, i, c], color=colours[i], linewidth=0.9, linestyle="--")
        if leaders is not None:
            for j in range(leaders.shape[1]):
                axis.plot(run.t, leaders[:, j, c], color="k", linewidth=1.3, label="leaders" if j == 0 else None)
        if linthresh is not None:
            axis.set_yscale("symlog", linthresh=linthresh)
        axis.set_ylabel(f"{symbol}_{_coordinate(c, n)}")
    if dashed is not None:  # which style is which, once
        axes[0].plot([], [], color="0.3", linestyle="-", label="g_i (solid)")
        axes[0].plot([], [], color="0.3", linestyle="--", label="θ̂_iᵀδ_i (dashed)")
    _finish(axes, switch_times(run, dwell_time))
    return save_png(figure, path)


def plot_channels(run: BipartiteRun, path: str | os.PathLike, *, quantity: str = "p",
                  faction_signs: Sequence[float] | None = None, dwell_time: float | None = None,
                  title: str | None = None) -> Path:
    """Followers' and leaders' positions (``quantity="p"``, Fig. 5) or velocities (``"v"``, Fig. 6) vs time.

    One subplot per coordinate; followers by faction when ``faction_signs`` is given (else one
    colour each), leaders black, switches as thin vertical lines (at ``k·dwell_time``, or where the
    recorded topology index changes).

    Returns
    -------
    pathlib.Path
        The file written.

    Raises
    ------
    SpecError
        Naming ``run``, ``quantity``, ``faction_signs`` or ``dwell_time``.
    """
    run, quantity = check_run(run), _check_quantity(quantity)
    signs = check_signs(run, faction_signs)
    values = run.p if quantity == "p" else run.v
    N = run.p_error.shape[1]
    default = "positions" if quantity == "p" else "velocities"
    return _per_coordinate(run, values[:, :N], path, symbol=quantity, title=title or default, signs=signs,
                           dwell_time=positive_number("dwell_time", dwell_time, optional=True), leaders=values[:, N:])


def plot_nn_approximation(run: BipartiteRun, path: str | os.PathLike, *,
                          faction_signs: Sequence[float] | None = None, dwell_time: float | None = None,
                          title: str = "unknown dynamics and their NN estimate") -> Path:
    """``g_i`` (solid) and ``θ̂_iᵀδ_i`` (dashed, same colour) per coordinate (Fig. 7); returns the file.

    Raises
    ------
    SpecError
        Naming ``run``, ``faction_signs`` or ``dwell_time``.
    """
    run = check_run(run)
    return _per_coordinate(run, run.uncertainty, path, symbol="g", title=title,
                           signs=check_signs(run, faction_signs),
                           dwell_time=positive_number("dwell_time", dwell_time, optional=True), dashed=run.estimate)


def plot_control(run: BipartiteRun, path: str | os.PathLike, *, faction_signs: Sequence[float] | None = None,
                 dwell_time: float | None = None, title: str = "control inputs") -> Path:
    """``u_i`` per coordinate (Fig. 8); a symlog axis when the peak is over 100 times the median magnitude.

    The fixed-time terms make the first inputs thousands of times larger than the later ones; on
    a linear axis the switching transients would be flat lines.

    Raises
    ------
    SpecError
        Naming ``run``, ``faction_signs`` or ``dwell_time``.
    """
    run = check_run(run)
    return _per_coordinate(run, run.control, path, symbol="u", title=title, signs=check_signs(run, faction_signs),
                           dwell_time=positive_number("dwell_time", dwell_time, optional=True), symlog=True)


def plot_errors(run: BipartiteRun, path: str | os.PathLike, *, quantity: str = "p",
                faction_signs: Sequence[float] | None = None, dwell_time: float | None = None,
                title: str | None = None) -> Path:
    """Bipartite containment errors ``p̃`` (Fig. 9) or ``ṽ`` (``quantity="v"``, Fig. 10) per coordinate.

    Raises
    ------
    SpecError
        Naming ``run``, ``quantity``, ``faction_signs`` or ``dwell_time``.
    """
    run, quantity = check_run(run), _check_quantity(quantity)
    values = run.p_error if quantity == "p" else run.v_error
    default = "position errors p̃" if quantity == "p" else "velocity errors ṽ"
    return _per_coordinate(run, values, path, symbol="p̃" if quantity == "p" else "ṽ", title=title or default,
                           signs=check_signs(run, faction_signs),
                           dwell_time=positive_number("dwell_time", dwell_time, optional=True))


# --- several runs, certificates ----------------------------------------------------------------------

def plot_error_comparison(runs: Mapping[str, BipartiteRun], path: str | os.PathLike, *, threshold: float = 0.01,
                          dwell_time: float | None = None,
                          title: str = "bipartite containment errors") -> Path:
    """``‖p̃(t)‖₂`` (top) and ``‖ṽ(t)‖₂`` (bottom) of several runs (label → run), log scale.

    The norms stack all followers and coordinates. Use it for the proposed against the conventional
    controller, or a fixed against a switching topology.

    Parameters
    ----------
    runs : Mapping of str to BipartiteRun
    path : path
    threshold : float
        Level drawn on both panels, ``> 0``.
    dwell_time : float, optional
        Draw the switching instants ``k·T_c`` over the longest run.
    title : str

    Returns
    -------
    pathlib.Path

    Raises
    ------
    SpecError
        No runs (field ``runs``), a value that is not a run (``runs[label]``), a bad ``threshold``
        or ``dwell_time``.
    """
    if not isinstance(runs, Mapping) or not runs:
        raise SpecError("runs", "expected a non-empty mapping label → BipartiteRun")
    for label, run in runs.items():
        if not isinstance(run, BipartiteRun):
            raise SpecError(f"runs[{label!r}]", f"expected a BipartiteRun, got {type(run).__name__}")
    threshold = positive_number("threshold", threshold)
    dwell_time = positive_number("dwell_time", dwell_time, optional=True)
    figure, axes = time_axes(2, title, xlabel="t")
    for k, (label, run) in enumerate(runs.items()):
        for axis, errors in zip(axes, (run.p_error, run.v_error)):
            norm = np.sqrt(np.sum(errors * errors, axis=(1, 2)))
            axis.plot(run.t, gaps_at_zero(norm), color=f"C{k % 10}", linewidth=1.0, label=str(label))
    for axis, name in zip(axes, ("‖p̃(t)‖₂", "‖ṽ(t)‖₂")):
        axis.axhline(threshold, color="k", linestyle="--", linewidth=1.0, label=f"{threshold:g}")
        axis.set_yscale("log")
        axis.set_ylabel(name)
    instants = np.empty(0)
    if dwell_time is not None:
        start = min(float(run.t[0]) for run in runs.values())
        instants = dwell_instants(start, max(float(run.t[-1]) for run in runs.values()), dwell_time)
    _finish(axes, instants)
    return save_png(figure, path)


def plot_lyapunov_residual(t: Sequence[float], values: Mapping[str, Sequence[float]], path: str | os.PathLike, *,
                           levels: Mapping[str, float], Tf_max: float | None = None, dwell_time: float | None = None,
                           title: str = "Lyapunov functions and residual sets") -> Path:
    """Curves ``V(t)`` (label → values on ``t``, log scale) with residual-set levels and ``T_f,max``.

    A level whose label is also a curve's is drawn dashed in that curve's colour; other levels in
    grey. Non-positive values leave gaps (a log axis cannot show them).

    Parameters
    ----------
    t : array_like, shape (T,)
        Finite, non-decreasing times.
    values : Mapping of str to array_like, shape (T,)
    path : path
    levels : Mapping of str to float
        Horizontal lines, each ``> 0`` (may be empty).
    Tf_max : float, optional
        The settling-time bound; a vertical line when finite (``None`` or ``inf``: none).
    dwell_time : float, optional
        Draw the switching instants ``k·T_c``.
    title : str

    Returns
    -------
    pathlib.Path

    Raises
    ------
    SpecError
        Naming ``t``, ``values`` or ``values[label]``, ``levels`` or ``levels[label]``, ``Tf_max``
        or ``dwell_time``.

    Examples
    --------
    >>> import tempfile
    >>> t = np.linspace(0.0, 4.0, 41)
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     out = plot_lyapunov_residual(t, {"V": 5.0 * np.exp(-2.0 * t) + 0.1}, Path(folder) / "V.png",
    ...                                  levels={"V": 0.1}, Tf_max=2.5, dwell_time=1.0)
    ...     print(out.name, out.read_bytes()[:4])
    V.png b'\\x89PNG'
    """
    try:
        times = np.asarray(t, dtype=float)
    except (TypeError, ValueError):
        raise SpecError("t", "expected a 1-D array of times") from None
    if times.ndim != 1 or times.size == 0 or not np.all(np.isfinite(times)) or np.any(np.diff(times) < 0):
        raise SpecError("t", f"expected a non-empty, finite, non-decreasing 1-D array, got shape {times.shape}")
    if not isinstance(values, Mapping) or not values:
        raise SpecError("values", "expected a non-empty mapping label → array")
    curves = {}
    for label, series in values.items():
        try:
            curve = np.asarray(series, dtype=float)
        except (TypeError, ValueError):
            curve = None
        if curve is None or curve.shape != times.shape:
            raise SpecError(f"values[{label!r}]", f"expected an array of shape {times.shape} (one value per t)")
        curves[label] = curve
    if not isinstance(levels, Mapping):
        raise SpecError("levels", f"expected a mapping label → level, got {type(levels).__name__}")
    lines = {label: positive_number(f"levels[{label!r}]", level) for label, level in levels.items()}
    Tf_max = positive_number("Tf_max", Tf_max, optional=True, infinite=True)
    dwell_time = positive_number("dwell_time", dwell_time, optional=True)
    figure = new_figure()
    axis = figure.subplots()
    colours = {}
    for k, (label, curve) in enumerate(curves.items()):
        colours[label] = f"C{k % 10}"
        axis.plot(times, gaps_at_zero(curve), color=colours[label], linewidth=1.1, label=str(label))
    for label, level in lines.items():
        axis.axhline(level, color=colours.get(label, "0.4"), linestyle="--", linewidth=0.9,
                     label=f"residual level {label} = {level:.3g}")
    if Tf_max is not None and math.isfinite(Tf_max):
        axis.axvline(Tf_max, color="k", linestyle="-.", linewidth=1.0, label=f"T_f,max = {Tf_max:.3g}")
    if dwell_time is not None:
        _mark_switches(axis, dwell_instants(float(times[0]), float(times[-1]), dwell_time))
    axis.set_yscale("log")
    axis.set_xlabel("t")
    axis.set_ylabel("V(t)")
    axis.set_title(title)
    axis.grid(True, which="both", alpha=0.3)
    axis.legend(loc="best", fontsize="small")
    return save_png(figure, path)


def plot_bipartite_figures(run: BipartiteRun, out_dir: str | os.PathLike, *, faction_signs: Sequence[float],
                           dwell_time: float | None) -> tuple[Path, ...]:
    """Write the standard figures of one run into ``out_dir``; return their paths.

    Files: ``plane.png`` (``n ≥ 2``), ``positions.png``, ``velocities.png``, ``nn_approximation.png``,
    ``control.png``, ``position_errors.png``, ``velocity_errors.png``, ``space.png`` (``n = 3``).
    The arguments are checked before the first file is written.

    Examples
    --------
    >>> import tempfile
    >>> from sims.bipartite_laws import BipartiteGains, kang2025_rbf
    >>> from sims.bipartite_switching import BipartiteScenario, simulate_bipartite
    >>> from stability.network import Network
    >>> net = Network.from_edges([[1, 2, 1.0]], n_followers=1, n_leaders=1)
    >>> gains = BipartiteGains(alpha=1.0, beta=2.0, a=0.5, b=1.5, kappa=(0.1, 0.1, 0.1, 0.1, 0.01, 0.01),
    ...                        nu=1.0, rho=1.0, sign_gain=0.0)
    >>> s = BipartiteScenario(topologies=(net,), dwell_time=0.5, gains=gains, rbf=kang2025_rbf(),
    ...                       amplitude=np.zeros((1, 2)), frequency=np.zeros((1, 2)),
    ...                       p0=[[1.0, -1.0], [0.0, 0.0]], v0=np.zeros((2, 2)), leader_input=lambda t: np.zeros(2))
    >>> run = simulate_bipartite(s, dt=0.01, t_end=1.0)
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     paths = plot_bipartite_figures(run, folder, faction_signs=s.blocks(0)[2], dwell_time=s.dwell_time)
    ...     print([p.name for p in paths], {p.read_bytes()[:4] for p in paths})  # doctest: +NORMALIZE_WHITESPACE
    ['plane.png', 'positions.png', 'velocities.png', 'nn_approximation.png', 'control.png',
     'position_errors.png', 'velocity_errors.png'] {b'\\x89PNG'}
    """
    run = check_run(run)
    signs = check_signs(run, faction_signs, required=True)
    dwell_time = positive_number("dwell_time", dwell_time, optional=True)
    folder, n = Path(out_dir), run.p.shape[2]
    common = dict(faction_signs=signs, dwell_time=dwell_time)
    paths = [plot_plane(run, folder / "plane.png", **common)] if n >= 2 else []
    paths += [
        plot_channels(run, folder / "positions.png", quantity="p", **common),
        plot_channels(run, folder / "velocities.png", quantity="v", **common),
        plot_nn_approximation(run, folder / "nn_approximation.png", **common),
        plot_control(run, folder / "control.png", **common),
        plot_errors(run, folder / "position_errors.png", quantity="p", **common),
        plot_errors(run, folder / "velocity_errors.png", quantity="v", **common),
    ]
    if n == 3:
        paths.append(plot_space(run, folder / "space.png", faction_signs=signs))
    return tuple(paths)
