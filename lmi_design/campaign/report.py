"""A campaign's table read back: the summary text and the plots its axes call for.

* one grid axis: each numeric output against the axis (the median over draws, the range shaded);
* two grid axes: a heat map per output (points without a value are grey);
* random draws: per check, the distribution of the measured value with the bound drawn on it, and
  a loud line for every violation.
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from lmi_design.campaign.points import point_position
from lmi_design.campaign.spec import CampaignSpec
from lmi_design.campaign.store import cell_text
from stability.files import atomic_write

__all__ = ["summarise", "plot_campaign", "numeric"]


def numeric(cell: str | None) -> float | None:
    """The float in a table cell, or None (empty, text, inf/nan).

    Examples
    --------
    >>> numeric("2.5"), numeric(""), numeric("inf"), numeric("ok")
    (2.5, None, None, None)
    """
    try:
        value = float(cell)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        return None
    return value if math.isfinite(value) else None


def _value(row: Mapping[str, str], name: str) -> float | None:
    if name in row:
        return numeric(row[name])
    values = json.loads(row.get("values") or "{}")
    cell = values.get(name)
    return None if isinstance(cell, bool) else numeric(cell)


def summarise(spec: CampaignSpec, rows: Sequence[Mapping[str, str]], *, wall_s: float | None = None,
              ran: int | None = None, scheduler: str = "", workers: int | None = None) -> str:
    """The summary table: statuses, checks (violations loudly), outputs over the ``ok`` rows.

    Examples
    --------
    >>> spec = CampaignSpec.from_dict({"campaign": {"design": "delay-stability", "name": "demo"}})
    >>> print(summarise(spec, [{"status": "ok", "point": "0"}]))
    campaign demo: delay-stability, run design; 1 rows in the table
      status: ok 1
    """
    head = f"campaign {spec.name}: {spec.design}, run {spec.run}; {len(rows)} rows in the table"
    if ran is not None and wall_s is not None:
        rate = ran / wall_s if wall_s > 0 else 0.0
        head += f"; this run {ran} points in {wall_s:.1f} s ({rate:.2f} pts/s"
        head += f" on {workers} worker{'s' if workers != 1 else ''}, {scheduler})" if workers else ")"
    lines = [head]
    counts: dict[str, int] = {}
    for row in rows:
        counts[row["status"]] = counts.get(row["status"], 0) + 1
    lines.append("  status: " + ", ".join(f"{k} {v}" for k, v in sorted(counts.items(), key=lambda kv: -kv[1])))
    for reason, n in _reasons(rows):
        lines.append(f"    {n} × {reason}")
    for check in spec.checks:
        column = f"check.{check.name}"
        verdicts = [row.get(column, "missing") for row in rows]
        held, violated = verdicts.count("held"), verdicts.count("violated")
        bound = check.bound if isinstance(check.bound, str) else f"{check.bound:g}"
        horizon = "; a time that never came in a run past the bound counts as violated" if check.horizon else ""
        lines.append(f"  check {check.name} ({check.measured} {check.relation} {bound}): held in {held} of "
                     f"{held + violated} decided points ({verdicts.count('missing')} missing{horizon})")
        if violated:
            bad = [row["point"] for row in rows if row.get(column) == "violated"]
            lines.append(f"  !!! FINDING: {check.name} VIOLATED in {violated} points: {', '.join(bad[:20])}"
                         f"{' …' if len(bad) > 20 else ''}")
    if len(spec.grid) == 2:
        lines += _frontier(spec, rows)
    ok = [row for row in rows if row["status"] == "ok"]
    for name in spec.outputs:
        values = [v for v in (_value(row, name) for row in ok) if v is not None]
        if values:
            lines.append(f"  {name}: min {min(values):.6g}, median {float(np.median(values)):.6g}, "
                         f"max {max(values):.6g} over {len(values)} ok points")
        else:
            lines.append(f"  {name}: no value in any ok row")
    return "\n".join(lines)


def _frontier(spec: CampaignSpec, rows: Sequence[Mapping[str, str]]) -> list[str]:
    """Per value of the first axis, the largest value of the second with an ``ok`` row (e.g. the
    largest certified delay per uncertainty scale)."""
    first, second = spec.grid
    lines = [f"  frontier: largest {second.key} with status ok, per {first.key}"]
    for value in _tried(spec, rows, 0):
        here = [row for row in rows if _key(row.get(first.key)) == _key(cell_text(value))]
        good = [numeric(row.get(second.key)) for row in here if row["status"] == "ok"]
        good = [g for g in good if g is not None]
        tried = len(here)
        shown = f"{max(good):g}" if good else "none"
        lines.append(f"    {first.key} = {cell_text(value)}: {shown} ({len(good)} of {tried} points ok)")
    return lines


def _tried(spec: CampaignSpec, rows: Sequence[Mapping[str, str]], k: int) -> list[Any]:
    """The values of grid axis ``k`` that some row was run at, in the axis's order.

    Not every value of the axis: a run of 10 points (``--limit``) of a 3000 × 3000 grid is summed up
    and drawn over the values it tried, not over 9 million cells. Each row's point index says where
    it lies (:func:`~lmi_design.campaign.points.point_position`).
    """
    positions = set()
    for row in rows:
        try:
            index = int(row.get("point") or "")
        except ValueError:
            continue
        if 0 <= index < spec.n_points:
            positions.add(point_position(spec, index)[0][k])
    axis = spec.grid[k]
    return [axis.values[i] for i in sorted(positions)]


def _reasons(rows: Sequence[Mapping[str, str]], top: int = 3) -> list[tuple[str, int]]:
    tally: dict[str, int] = {}
    for row in rows:
        if row["status"] not in ("ok", "infeasible") and row.get("reason"):
            key = row["reason"][:110]
            tally[key] = tally.get(key, 0) + 1
    return sorted(tally.items(), key=lambda kv: -kv[1])[:top]


def _figure(size: tuple[float, float]) -> Figure:
    figure = Figure(figsize=size, layout="constrained")
    FigureCanvasAgg(figure)
    return figure


def _save(figure: Figure, path: Path) -> Path:
    return atomic_write(path, lambda tmp: figure.savefig(tmp, format="png", dpi=110))


def _slug(name: str) -> str:
    return "".join(c if c.isalnum() else "_" for c in name).strip("_")


def _outputs(spec: CampaignSpec) -> list[str]:
    names = list(spec.outputs)
    for check in spec.checks:
        names.append(check.measured)
    return list(dict.fromkeys(names))


def plot_campaign(spec: CampaignSpec, rows: Sequence[Mapping[str, str]], folder: str | os.PathLike) -> list[Path]:
    """Write the plots the campaign's axes call for into ``folder``; return the files."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    paths: list[Path] = []
    ok = [row for row in rows if row["status"] == "ok"]
    if len(spec.grid) == 1:
        axis = spec.grid[0]
        for name in _outputs(spec):
            paths += _curve(axis.key, name, ok, folder, label=_label(axis))
    elif len(spec.grid) == 2:
        for name in _outputs(spec):
            paths += _heatmap(spec, name, rows, folder)
            paths += _family(spec, name, ok, folder)
    if spec.draws:
        for check in spec.checks:
            paths += _histogram(check, rows, folder)
    return paths


def _curve(key: str, name: str, rows: Sequence[Mapping[str, str]], folder: Path, *, label: str) -> list[Path]:
    by_x: dict[float, list[float]] = {}
    for row in rows:
        x, y = numeric(row.get(key)), _value(row, name)
        if x is not None and y is not None:
            by_x.setdefault(x, []).append(y)
    if not by_x:
        return []
    xs = np.array(sorted(by_x))
    groups = [np.array(by_x[x]) for x in xs]
    figure = _figure((6.5, 4.0))
    ax = figure.subplots()
    ax.plot(xs, [np.median(g) for g in groups], "o-", lw=1.2, label="median" if max(map(len, groups)) > 1 else name)
    if max(map(len, groups)) > 1:
        ax.fill_between(xs, [g.min() for g in groups], [g.max() for g in groups], alpha=0.25, label="range over draws")
        ax.legend(fontsize=8)
    ax.set(xlabel=label, ylabel=name, title=f"{name} against {key} (ok points)")
    ax.grid(alpha=0.3)
    return [_save(figure, folder / f"curve_{_slug(name)}.png")]


def _heatmap(spec: CampaignSpec, name: str, rows: Sequence[Mapping[str, str]], folder: Path) -> list[Path]:
    first, second = spec.grid
    values_a, values_b = _tried(spec, rows, 0), _tried(spec, rows, 1)
    grid = np.full((len(values_a), len(values_b)), np.nan)
    index_a = {_key(cell_text(v)): i for i, v in enumerate(values_a)}
    index_b = {_key(cell_text(v)): j for j, v in enumerate(values_b)}
    cells: dict[tuple[int, int], list[float]] = {}
    for row in rows:
        a, b = _key(row.get(first.key)), _key(row.get(second.key))
        y = _value(row, name) if row["status"] == "ok" else None
        if a in index_a and b in index_b and y is not None:
            cells.setdefault((index_a[a], index_b[b]), []).append(y)
    if not cells:
        return []
    for (i, j), ys in cells.items():
        grid[i, j] = float(np.median(ys))
    figure = _figure((6.8, 4.8))
    ax = figure.subplots()
    ax.set_facecolor("0.85")  # points without a value (infeasible, failed) stay grey
    image = ax.imshow(np.ma.masked_invalid(grid), origin="lower", aspect="auto", cmap="viridis")
    ax.set_yticks(range(len(values_a)), [f"{v:g}" if isinstance(v, (int, float)) else str(v) for v in values_a])
    ax.set_xticks(range(len(values_b)), [f"{v:g}" if isinstance(v, (int, float)) else str(v)
                                         for v in values_b], rotation=45)
    ax.set(ylabel=_label(first), xlabel=_label(second), title=f"{name} (grey: no certified value)")
    figure.colorbar(image, ax=ax, label=name)
    return [_save(figure, folder / f"heatmap_{_slug(name)}.png")]


def _family(spec: CampaignSpec, name: str, rows: Sequence[Mapping[str, str]], folder: Path) -> list[Path]:
    """``name`` against the second axis, one curve per value of the first (e.g. T_f against T_c per χ)."""
    first, second = spec.grid
    figure = _figure((6.8, 4.4))
    ax = figure.subplots()
    drawn: list[float] = []
    for value in _tried(spec, rows, 0):
        by_x: dict[float, list[float]] = {}
        for row in rows:
            x, y = numeric(row.get(second.key)), _value(row, name)
            if _key(row.get(first.key)) == _key(cell_text(value)) and x is not None and y is not None:
                by_x.setdefault(x, []).append(y)
        if by_x:
            xs = sorted(by_x)
            ys = [float(np.median(by_x[x])) for x in xs]
            drawn += ys
            ax.plot(xs, ys, "o-", ms=3, lw=1.1, label=f"{_label(first)} = {cell_text(value)}")
    if not drawn:
        return []
    if min(drawn) > 0 and max(drawn) / min(drawn) > 100:
        ax.set_yscale("log")
    ax.set(xlabel=_label(second), ylabel=name, title=f"{name} against {second.key} (ok points)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    return [_save(figure, folder / f"curves_{_slug(name)}.png")]


def _label(axis: Any) -> str:
    """An axis's name, saying how its values meet the base value."""
    return {"set": axis.key, "scale": f"{axis.key} (× base)", "add": f"{axis.key} (base +)"}[axis.mode]


def _key(cell: str | None) -> str:
    value = numeric(cell)
    return repr(value) if value is not None else str(cell)


def _histogram(check: Any, rows: Sequence[Mapping[str, str]], folder: Path) -> list[Path]:
    measured = [v for v in (_value(row, check.measured) for row in rows) if v is not None]
    if not measured:
        return []
    bounds = ([check.bound] if not isinstance(check.bound, str)
              else [v for v in (_value(row, check.bound) for row in rows) if v is not None])
    violated = sum(row.get(f"check.{check.name}") == "violated" for row in rows)
    figure = _figure((6.5, 4.0))
    ax = figure.subplots()
    bins: Any = min(40, max(5, len(measured) // 10))
    span = [*measured, *bounds]
    # a bound decades away from the draws (a loose one) would squeeze them into one bar: log axis
    if min(span) > 0 and max(span) / min(span) > 30:
        bins = np.geomspace(min(measured), max(measured) * (1 + 1e-9), bins + 1)
        ax.set_xscale("log")
    ax.hist(measured, bins=bins, color="tab:blue", alpha=0.8)
    if bounds:
        low, high = min(bounds), max(bounds)
        ax.axvline(low, color="red", lw=1.5, label=f"certified bound {low:.4g}" + (f"–{high:.4g}" if high > low else ""))
        ax.legend(fontsize=8)
    ax.set(xlabel=check.measured, ylabel="points",
           title=f"{check.name}: {len(measured)} draws, {violated} violations")
    return [_save(figure, folder / f"hist_{_slug(check.name)}.png")]
