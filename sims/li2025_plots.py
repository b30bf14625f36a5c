"""Figures of a li2025 run, after the paper's Figs. 4–18.

* ``trajectories_3d.png`` (Figs. 4–5): the UAVs in 3-D, the UGVs and the virtual leader on the ground;
* ``top_view.png`` (Fig. 6): the plane, with the UGV triangle and the UAV formation drawn at four times;
* ``ugv_errors.png`` (Figs. 7–12, 15–18): the x- and y-axis formation errors of every UGV, one column per controller;
* ``ugv_distances.png``: every pair's distance with ``R_in`` and ``R_out``;
* ``ugv_inputs.png``: the applied (saturated) inputs;
* ``uav_errors.png``: the estimator's error and the UAVs' planar formation errors.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import numpy as np

from sims._figures import new_figure, save_png

__all__ = ["plot_trajectories", "plot_top_view", "plot_ugv_errors", "plot_ugv_distances", "plot_ugv_inputs",
           "plot_uav_errors", "plot_all"]

_COLOURS = ("tab:blue", "tab:orange", "tab:green", "tab:red", "tab:purple", "tab:brown", "tab:pink", "tab:olive",
            "tab:cyan")


def plot_trajectories(run: Any, path: str | os.PathLike, *, controller: str = "proposed") -> Path:
    """UAVs in 3-D, UGVs (``controller``) and the leader on the ground."""
    figure = new_figure((7.5, 6.0))
    ax = figure.add_subplot(projection="3d")
    for i in range(run.uav_positions.shape[1]):
        p = run.uav_positions[:, i]
        ax.plot(p[:, 0], p[:, 1], p[:, 2], lw=0.9, color=_COLOURS[i % 9], label=f"UAV {i + 1}")
    ugv = run.ugv[controller].positions
    for i in range(ugv.shape[1]):
        ax.plot(ugv[:, i, 0], ugv[:, i, 1], 0.0 * ugv[:, i, 0], lw=1.2, ls="--", color=_COLOURS[(6 + i) % 9],
                label=f"UGV {i + 1}")
    ax.plot(run.leader[:, 0], run.leader[:, 1], 0.0 * run.leader[:, 0], "k:", lw=1.2, label="leader")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    ax.legend(fontsize=6, ncol=2, loc="upper left")
    ax.set_title(f"trajectories (UGVs: {controller})")
    return save_png(figure, path)


def plot_top_view(run: Any, path: str | os.PathLike, *, controller: str = "proposed") -> Path:
    """The plane, with the UGV triangle and the UAV formation at four times (Fig. 6)."""
    figure = new_figure((7.0, 6.5))
    ax = figure.subplots()
    ugv = run.ugv[controller].positions
    ax.plot(run.leader[:, 0], run.leader[:, 1], "k:", lw=1.0, label="leader")
    for i in range(ugv.shape[1]):
        ax.plot(ugv[:, i, 0], ugv[:, i, 1], lw=0.8, color=_COLOURS[(6 + i) % 9], label=f"UGV {i + 1}")
    for i in range(run.uav_positions.shape[1]):
        ax.plot(run.uav_positions[:, i, 0], run.uav_positions[:, i, 1], lw=0.5, color=_COLOURS[i % 9], alpha=0.6)
    for k in np.linspace(0, len(run.t) - 1, 4).astype(int):
        triangle = np.vstack([ugv[k], ugv[k, :1]])
        ax.plot(triangle[:, 0], triangle[:, 1], "o--", color="grey", mfc="none", ms=7, lw=0.8)
        ax.plot(run.uav_positions[k, :, 0], run.uav_positions[k, :, 1], "^", color="black", ms=4)
        ax.annotate(f"t = {run.t[k]:.0f} s", ugv[k].mean(axis=0), fontsize=7, color="grey")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.legend(fontsize=7)
    ax.set_title(f"top view: UGV triangle (○) and UAVs (▲) at four times ({controller})")
    return save_png(figure, path)


def plot_ugv_errors(run: Any, path: str | os.PathLike) -> Path:
    """x- and y-axis formation errors ``x_gi − x_0 − Δ_i`` of every UGV, one column per controller."""
    names = list(run.ugv)
    figure = new_figure((4.0 * len(names) + 1.0, 5.5))
    axes = figure.subplots(2, len(names), sharex=True, squeeze=False)
    offsets = np.array(run.problem.ugv_offsets)
    for c, name in enumerate(names):
        error = run.ugv[name].positions - run.leader[:, None, :2] - offsets[None]
        for k, axis in enumerate("xy"):
            for i in range(error.shape[1]):
                axes[k, c].plot(run.t, error[:, i, k], lw=0.9, color=_COLOURS[(6 + i) % 9], label=f"UGV {i + 1}")
            axes[k, c].axhline(0.0, color="grey", lw=0.5)
            axes[k, c].set_ylabel(f"{axis}-axis error [m]")
        axes[0, c].set_title(name)
        axes[-1, c].set_xlabel("t [s]")
    axes[0, 0].legend(fontsize=7)
    return save_png(figure, path)


def plot_ugv_distances(run: Any, path: str | os.PathLike) -> Path:
    """Every UGV pair's distance, both controllers, with ``R_in`` and ``R_out``."""
    figure = new_figure((7.5, 4.0))
    ax = figure.subplots()
    styles = ("-", "--", ":")
    for c, (name, record) in enumerate(run.ugv.items()):
        p = record.positions
        for k, (i, j) in enumerate(((0, 1), (0, 2), (1, 2))):
            ax.plot(run.t, np.linalg.norm(p[:, i] - p[:, j], axis=-1), ls=styles[c % 3], color=_COLOURS[k],
                    lw=0.9, label=f"{name}: UGV {i + 1}–{j + 1}")
    ax.axhline(run.problem.ugv.R_in, color="red", lw=1.0, label="R_in")
    ax.axhline(run.problem.ugv.R_out, color="grey", lw=0.8, ls="--", label="R_out")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("distance [m]")
    ax.legend(fontsize=6, ncol=2)
    return save_png(figure, path)


def plot_ugv_inputs(run: Any, path: str | os.PathLike) -> Path:
    """The applied inputs ``sat(u)`` of every UGV and axis, one column per controller."""
    names = list(run.ugv)
    bound = run.problem.ugv.saturation
    figure = new_figure((4.0 * len(names) + 1.0, 5.0))
    axes = figure.subplots(2, len(names), sharex=True, squeeze=False)
    for c, name in enumerate(names):
        u = np.clip(run.ugv[name].commands, -bound, bound)
        for k, axis in enumerate("xy"):
            for i in range(u.shape[1]):
                axes[k, c].plot(run.t, u[:, i, k], lw=0.7, color=_COLOURS[(6 + i) % 9], label=f"UGV {i + 1}")
            axes[k, c].axhline(bound, color="grey", ls="--", lw=0.7)
            axes[k, c].axhline(-bound, color="grey", ls="--", lw=0.7)
            axes[k, c].set_ylabel(f"sat(u_{axis})")
        axes[0, c].set_title(name)
        axes[-1, c].set_xlabel("t [s]")
    return save_png(figure, path)


def plot_uav_errors(run: Any, path: str | os.PathLike, *, bound: float | None = None) -> Path:
    """The estimator's largest error per coordinate (log scale, with the bound ``T_s``) and the UAVs' formation errors."""
    figure = new_figure((7.5, 6.0))
    top, bottom = figure.subplots(2, 1, sharex=True)
    estimation = np.abs(run.estimates - run.leader[:, None, :3]).max(axis=1)
    for k, name in enumerate(("x̂ − x0", "ŷ − y0", "θ̂ − θ0")):
        top.semilogy(run.t, np.maximum(estimation[:, k], 1e-12), lw=0.9, label=name)
    if bound is not None:
        top.axvline(bound, color="red", lw=0.8, label=f"T_s = {bound:.3g} s")
    top.set_ylabel("max_i |error|")
    top.legend(fontsize=7)
    planar = run.uav_positions[..., :2] - run.leader[:, None, :2] - np.array(run.problem.uav_offsets)[None, :, :2]
    for i in range(planar.shape[1]):
        bottom.plot(run.t, np.linalg.norm(planar[:, i], axis=-1), lw=0.9, color=_COLOURS[i], label=f"UAV {i + 1}")
    bottom.set_ylabel("‖p_i − x0 − σ_i‖ [m]")
    bottom.set_xlabel("t [s]")
    bottom.legend(fontsize=7, ncol=3)
    return save_png(figure, path)


def plot_all(run: Any, out_dir: str | os.PathLike, *, estimator_bound: float | None = None) -> tuple[Path, ...]:
    """Write every figure of the module doc into ``out_dir``; return the paths."""
    folder = Path(out_dir)
    folder.mkdir(parents=True, exist_ok=True)
    return (plot_trajectories(run, folder / "trajectories_3d.png"), plot_top_view(run, folder / "top_view.png"),
            plot_ugv_errors(run, folder / "ugv_errors.png"), plot_ugv_distances(run, folder / "ugv_distances.png"),
            plot_ugv_inputs(run, folder / "ugv_inputs.png"),
            plot_uav_errors(run, folder / "uav_errors.png", bound=estimator_bound))
