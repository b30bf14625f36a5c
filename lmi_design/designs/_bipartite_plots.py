"""The T_f-vs-T_c figure of the ``bipartite-switching`` design (kang2025 Fig. 3), PNG, written atomically.

Drawn with Matplotlib's object API (no pyplot state), as :mod:`sims.plots` does.  The file is written
to a temporary file in the target folder, fsynced and renamed (``lmi_design`` may not import
``sims.record.atomic_write``: imports point down only).
"""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np
import scipy.optimize
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from stability.files import atomic_write
from stability.settling import switched_fixed_time_curve

__all__ = ["CHI_VALUES", "dwell_crossing", "plot_dwell_curves"]

#: The χ of the curves (kang2025 Fig. 3 does not print its values); the spec's χ is added.
CHI_VALUES = (0.1, 0.3, 0.5, 0.7, 0.9)


def dwell_crossing(*, d1: float, d2: float, d3: float, iota: float, j: float, mu: float, chi: float) -> float:
    """The dwell time at which ``T_f(T_c) = T_c`` (``T_f`` decreases from ∞, so the root is unique).

    Examples
    --------
    >>> t = dwell_crossing(d1=0.48, d2=1.3506, d3=2.4634, iota=0.5, j=1.5, mu=6.16, chi=0.5)
    >>> print(f"{t:.3f}")
    7.396
    """
    k = dict(d1=d1, d2=d2, d3=d3, iota=iota, j=j, mu=mu, chi=chi)
    t_min = math.log(mu) / d1

    def gap(tc: float) -> float:
        return float(switched_fixed_time_curve(tc, **k)) - tc

    lo = t_min * (1 + 1e-12) + 1e-12
    hi = max(2 * t_min, 1.0)
    while gap(hi) > 0:
        hi *= 2
    return float(scipy.optimize.brentq(gap, lo, hi, xtol=1e-10, rtol=1e-12))


def _atomic_png(figure: Figure, path: Path) -> Path:
    return atomic_write(path, lambda temporary: figure.savefig(temporary, format="png", dpi=120))


def plot_dwell_curves(path: str | os.PathLike, *, d1: float, d2: float, d3: float, iota: float, j: float,
                      mu: float, chi: float, dwell_time: float | None = None,
                      chis: tuple[float, ...] = CHI_VALUES) -> dict:
    """Write kang2025 Fig. 3: ``T_f`` (Lemma 6) against ``T_c`` for several χ, two panels.

    (a) ``T_c`` from just above ``T_c,min = ln μ / d1`` to 8.5 s as in the paper (further if needed
    to show ``1.5·T_c,min`` and every crossing), log scale, with the line ``T_f = T_c`` and, per χ,
    the dwell time where the curve crosses it; (b)
    ``1500 ≤ T_c ≤ 2000`` s, where ``T_f`` approaches its fixed-topology value (dashed).

    Returns
    -------
    dict
        ``path`` (str), ``chi`` (the values drawn) and ``crossing`` (χ → ``T_c`` with ``T_f = T_c``).

    Examples
    --------
    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     out = plot_dwell_curves(Path(folder) / "f.png", d1=0.48, d2=1.3506, d3=2.4634, iota=0.5, j=1.5,
    ...                             mu=6.16, chi=0.5, dwell_time=6.0)
    ...     print(Path(out["path"]).read_bytes()[:4], round(out["crossing"]["0.5"], 3))
    b'\\x89PNG' 7.396
    """
    target = Path(path)
    k = dict(d1=d1, d2=d2, d3=d3, iota=iota, j=j, mu=mu)
    values = tuple(sorted(set(chis) | {chi}))
    t_min = math.log(mu) / d1
    crossings = {f"{x:g}": dwell_crossing(chi=x, **k) for x in values}
    upper = max(8.5, 1.5 * t_min, (dwell_time or 0.0) * 1.2, 1.15 * max(crossings.values()))
    span = upper - t_min
    near = t_min + np.geomspace(span * 1e-4, span, 400)
    far = np.linspace(1500.0, 2000.0, 200)
    figure = Figure(figsize=(11.0, 4.6), layout="constrained")
    FigureCanvasAgg(figure)
    left, right = figure.subplots(1, 2)
    for n, x in enumerate(values):
        colour = f"C{n}"
        tf_near = switched_fixed_time_curve(near, chi=x, **k)
        crossing = crossings[f"{x:g}"]
        width = 2.0 if x == chi else 1.0
        left.semilogy(near, tf_near, color=colour, linewidth=width,
                      label=f"χ = {x:g} (T_f = T_c at {crossing:.3g} s)")
        right.plot(far, switched_fixed_time_curve(far, chi=x, **k), color=colour, linewidth=width, label=f"χ = {x:g}")
        right.axhline(float(switched_fixed_time_curve(math.inf, chi=x, **k)), color=colour, linestyle="--",
                      linewidth=0.8)
    left.semilogy(near, near, color="black", linestyle=":", label="T_f = T_c")
    left.axvline(t_min, color="grey", linewidth=0.8)
    if dwell_time is not None and dwell_time > t_min:
        tf = float(switched_fixed_time_curve(dwell_time, chi=chi, **k))
        left.plot([dwell_time], [tf], "o", color="black", label=f"T_c = {dwell_time:g} s: T_f = {tf:.4g} s")
    left.set_xlim(t_min, upper)
    left.set_xlabel("dwell time T_c [s]")
    left.set_ylabel("settling bound T_f [s]")
    left.set_title(f"(a) T_c,min = ln μ/d1 = {t_min:.4g} s < T_c ≤ {upper:.3g} s")
    left.grid(True, which="both", alpha=0.3)
    left.legend(loc="upper right", fontsize="small")
    right.set_xlabel("dwell time T_c [s]")
    right.set_ylabel("settling bound T_f [s]")
    right.set_title("(b) 1500 s ≤ T_c ≤ 2000 s; dashed: fixed topology")
    right.grid(True, alpha=0.3)
    right.legend(loc="upper right", fontsize="small")
    figure.suptitle("kang2025 Lemma 6: fixed-time bound under dwell-time switching")
    _atomic_png(figure, target)
    return {"path": str(target), "chi": list(values), "crossing": crossings}
