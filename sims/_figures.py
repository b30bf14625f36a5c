"""The Agg-canvas figure helpers shared by the figure modules (:mod:`sims.plots`,
:mod:`sims.containment_plots`, :mod:`sims.bipartite_plots`, :mod:`sims.bipartite_space_plots`,
:mod:`sims.xiong2025_plots`).

A figure is a :class:`~matplotlib.figure.Figure` on its own
:class:`~matplotlib.backends.backend_agg.FigureCanvasAgg`: no pyplot state, no GUI backend, no global
``matplotlib.use`` call, so drawing one changes nothing for the caller's own plots. It is written as a
PNG through :func:`sims.record.atomic_write` (temporary file + rename).
"""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from scipy.spatial import ConvexHull, QhullError

from sims.record import atomic_write

__all__: list[str] = []

# Points whose second singular value (centred) is below this fraction of the first are collinear.
_COLLINEAR = 1e-9


def new_figure(size: tuple[float, float] = (7.0, 4.5)) -> Figure:
    """An empty figure of ``size`` inches, constrained layout, on an Agg canvas."""
    figure = Figure(figsize=size, layout="constrained")
    FigureCanvasAgg(figure)
    return figure


def save_png(figure: Figure, path: str | os.PathLike) -> Path:
    """Write ``figure`` as a PNG (120 dpi) to ``path`` atomically; return the file written."""
    return atomic_write(path, lambda temporary: figure.savefig(temporary, format="png", dpi=120))


def time_axes(n: int, title: str, *, xlabel: str = "t [s]") -> tuple[Figure, np.ndarray]:
    """A figure of ``n`` stacked axes sharing the time axis, with ``title``."""
    figure = new_figure((7.5, 1.0 + 2.3 * n))
    axes = figure.subplots(n, 1, sharex=True, squeeze=False)[:, 0]
    axes[-1].set_xlabel(xlabel)
    figure.suptitle(title)
    return figure, axes


#: A symlog axis is used when the peak exceeds this many times the median magnitude.
DECADES = 100.0


def symlog_threshold(values: np.ndarray) -> float | None:
    """The linear range of a symlog axis when ``values`` span decades (peak > 100 × median), else ``None``."""
    magnitude = np.abs(values[np.isfinite(values)])
    if magnitude.size == 0:
        return None
    peak, typical = float(magnitude.max()), float(np.median(magnitude))
    if peak == 0 or peak <= DECADES * typical:
        return None
    # the bulk of the curve stays linear, the initial peak is compressed; a power of ten keeps the
    # ticks at ±linthresh apart from those of the logarithmic part
    return 10.0 ** math.ceil(math.log10(max(typical, peak * 1e-4)))


def gaps_at_zero(values: np.ndarray) -> np.ndarray:
    """Zeros (inside the hull) as NaN: a log axis cannot show them, and the line must break there."""
    return np.where(values > 0, values, np.nan)


def hull_outline(points: np.ndarray) -> np.ndarray:
    """Closed outline (rows) of the convex hull of planar points; a segment or a point if degenerate."""
    centred = points - points.mean(axis=0)
    singular = np.linalg.svd(centred, compute_uv=False) if points.shape[0] > 1 else np.zeros(1)
    if points.shape[0] >= 3 and singular.size > 1 and singular[1] > _COLLINEAR * singular[0]:
        try:
            hull = ConvexHull(points)
            return points[np.append(hull.vertices, hull.vertices[0])]
        except QhullError:  # nearly collinear beyond the check above: draw the segment
            pass
    if singular[0] == 0:
        return points[:1]
    direction = np.linalg.svd(centred)[2][0]
    along = centred @ direction
    return points[[int(np.argmin(along)), int(np.argmax(along))]]
