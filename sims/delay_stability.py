r"""Scenario of the ``delay-stability`` design: simulate what a certificate claims.

A ``delay-stability`` certificate claims that

.. math:: \dot x(t) = A x(t) + \sum_i A_{d,i}\, x(t - h_i)

is asymptotically stable for the stored constant delays
(``certificate.problem["system"] = {"A", "Ad", "h"}``).  This scenario
integrates that system with the engine from the constant initial history
``φ(θ) = x0`` and reports whether the simulated solution decays.

Defaults (see ``docs/simulation.md``):

* ``dt``: ``min(h)/200`` clipped to ``[1e-4, 0.05]``, then lowered to the
  nearest ``min(h)/k`` (integer ``k``) that puts every delay on the grid
  if one exists within a factor 2 (else only ``min(h)``), so the
  solution's breaking points fall on nodes;
* ``t_end``: ``20·max(h)``.  If that run neither diverges nor settles
  (segment norm below ``1e-3`` of the initial norm) the run is repeated
  once, longer: long enough to settle at the measured decay rate (× 1.25),
  at most ``500·max(h)`` or ``100 000`` steps.  Near the stability margin
  the decay is very slow (the benchmark's rightmost root is
  ``−6.9·10⁻⁴`` at ``h = 6``), so a run can end with a negative decay
  rate but ``stable_in_simulation`` false; pass ``t_end`` for a fixed
  horizon.

If the problem has ``uncertainty`` or ``input`` terms only the nominal
system is simulated and the metrics say ``"nominal_only": true``.
"""

from __future__ import annotations

import math
import os
import types
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Mapping

import numpy as np
from numpy.typing import ArrayLike

from sims.engine import SimulationOptions, Trajectory, simulate
from sims.metrics import decay_rate_estimate, segment_norm, settling_time
from sims.plots import plot_norm
from sims.record import write_run
from stability.errors import DimensionError, SpecError

__all__ = ["DESIGN_NAME", "ScenarioResult", "simulate_certificate", "default_dt"]

DESIGN_NAME = "delay-stability"
_SETTLE_FRACTION = 1e-3  # "settled": segment norm below this fraction of the initial norm
_HORIZON_FACTOR = 20.0
_MAX_HORIZON_FACTOR = 500.0
_MAX_STEPS = 100_000
#: The check holding the exact delay margin (lmi_design.designs.delay_stability.MARGIN_CHECK; sims does not
#: import lmi_design).
MARGIN_CHECK = "certified delay below exact margin"


@dataclass(frozen=True)
class ScenarioResult:
    """Outcome of :func:`simulate_certificate`.

    Attributes
    ----------
    trajectory : Trajectory
    metrics : Mapping
        JSON-ready numbers (the ``metrics.json`` of the run record).
    paths : tuple of pathlib.Path
        Files written (empty without ``out_dir``).

    Examples
    --------
    >>> result = ScenarioResult(Trajectory([0.0], [[1.0]]), {"final_norm": 1.0})
    >>> dict(result.metrics), result.paths
    ({'final_norm': 1.0}, ())
    """

    trajectory: Trajectory
    metrics: Mapping[str, Any]
    paths: tuple[Path, ...] = field(default=())

    def __post_init__(self) -> None:
        object.__setattr__(self, "metrics", types.MappingProxyType(dict(self.metrics)))
        object.__setattr__(self, "paths", tuple(Path(p) for p in self.paths))


def default_dt(delays: tuple[float, ...] | list[float]) -> float:
    """The default step for constant delays ``delays`` (see the module).

    Examples
    --------
    >>> default_dt([6.0]), default_dt([1.0, 1.5]), default_dt([100.0])
    (0.03, 0.005, 0.05)
    """
    h_min = min(delays)
    target = min(max(h_min / 200.0, 1e-4), 0.05)
    first = math.ceil(h_min / target - 1e-9)
    for k in range(first, 2 * first + 1):
        dt = h_min / k
        if all(abs(h / dt - round(h / dt)) <= 1e-9 * max(1.0, h / dt) for h in delays):
            return dt
    return h_min / first


def _system(problem: Any) -> tuple[np.ndarray, tuple[np.ndarray, ...], tuple[float, ...]]:
    if not isinstance(problem, Mapping) or not isinstance(problem.get("system"), Mapping):
        raise SpecError("problem.system", "missing; expected a table with A, Ad, h")
    system = problem["system"]
    for key in ("A", "Ad", "h"):
        if key not in system:
            raise SpecError(f"problem.system.{key}", "missing")
    A = np.array(system["A"], dtype=float)
    if A.ndim != 2 or A.shape[0] != A.shape[1] or A.shape[0] == 0:
        raise DimensionError("problem.system.A", f"expected a square matrix, got shape {A.shape}")
    n = A.shape[0]
    Ad = np.array(system["Ad"], dtype=float)
    Ad = Ad[None] if Ad.ndim == 2 else Ad
    if Ad.ndim != 3 or Ad.shape[1:] != (n, n) or Ad.shape[0] == 0:
        raise DimensionError("problem.system.Ad", f"expected a list of {n}×{n} matrices, got shape {Ad.shape}")
    raw = system["h"] if isinstance(system["h"], (list, tuple)) else [system["h"]]
    if len(raw) != Ad.shape[0]:
        raise DimensionError("problem.system.h", f"expected {Ad.shape[0]} delays (one per Ad), got {len(raw)}")
    delays = []
    for i, value in enumerate(raw):
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) or value <= 0:
            raise SpecError(f"problem.system.h[{i}]", f"expected a finite number > 0, got {value!r}")
        delays.append(float(value))
    if not (np.all(np.isfinite(A)) and np.all(np.isfinite(Ad))):
        raise SpecError("problem.system", "expected finite matrices")
    return A, tuple(Ad), tuple(delays)


def _initial(x0: ArrayLike | None, n: int) -> np.ndarray:
    state = np.ones(n) if x0 is None else np.array(x0, dtype=float)
    if state.shape != (n,):
        raise DimensionError("x0", f"expected shape ({n},), got {state.shape}")
    if not np.all(np.isfinite(state)):
        raise SpecError("x0", "expected finite values")
    if not np.any(state):
        raise SpecError("x0", "expected a nonzero state: from a zero history the solution stays at zero")
    return state


def _summary(trajectory: Trajectory, x0: np.ndarray, delays: tuple[float, ...]) -> dict[str, Any]:
    window = max(delays)
    norm = trajectory.norm
    initial = float(np.linalg.norm(x0))  # = max over the constant history segment
    segment = segment_norm(trajectory.t, norm, window=window)
    try:
        rate: float | None = decay_rate_estimate(trajectory.t, norm, window=window)
    except SpecError:  # too few samples (a run that diverged at once)
        rate = None
    threshold = _SETTLE_FRACTION * initial
    settle = settling_time(trajectory.t, norm, threshold=threshold)
    stable = (not trajectory.diverged and rate is not None and rate < 0 and float(segment[-1]) < threshold)
    return {
        "initial_norm": initial,
        "final_norm": float(norm[-1]),
        "final_segment_norm": float(segment[-1]),
        "max_norm": float(norm.max()),
        "decay_rate_estimate": rate,
        "decay_rate_window": window,
        "settling_threshold": threshold,
        "settling_time": settle if math.isfinite(settle) else None,
        "stable_in_simulation": bool(stable),
        "diverged": trajectory.diverged,
        "diverged_at": trajectory.diverged_at,
    }


def _default_horizon_run(run: Callable[[float], Trajectory], step: float, state: np.ndarray,
                         delays: tuple[float, ...]) -> tuple[Trajectory, float, bool]:
    """The default horizon policy (module docstring): 20·max(h), then at most one longer rerun."""
    first = math.ceil(_HORIZON_FACTOR * max(delays) / step - 1e-9)
    cap = max(first, min(math.ceil(_MAX_HORIZON_FACTOR * max(delays) / step - 1e-9), _MAX_STEPS))
    trajectory = run(first * step)
    summary = _summary(trajectory, state, delays)
    if trajectory.diverged or summary["stable_in_simulation"] or cap == first:
        return trajectory, first * step, False
    steps, rate = cap, summary["decay_rate_estimate"]
    if rate is not None and rate < 0 and summary["final_segment_norm"] > 0:
        # time for the segment norm to reach the threshold at the measured rate, with a margin
        needed = math.log(summary["settling_threshold"] / summary["final_segment_norm"]) / rate
        steps = min(cap, max(2 * first, math.ceil(1.25 * (first * step + needed) / step)))
    return run(steps * step), steps * step, True


def simulate_certificate(
    certificate: Any,
    *,
    dt: float | None = None,
    t_end: float | None = None,
    x0: ArrayLike | None = None,
    out_dir: str | os.PathLike | None = None,
) -> ScenarioResult:
    """Simulate the delay system a ``delay-stability`` certificate is about.

    Parameters
    ----------
    certificate : lmi_design.certificate.Certificate
        Or any object with ``design``, ``problem``, ``digest`` (and
        optionally ``bounds`` and ``checks``) attributes. ``certified_delay``
        is copied from the bounds, ``exact_delay_margin`` from the check
        :data:`MARGIN_CHECK` (``null`` when no crossing exists).
    dt, t_end : float, optional
        Step and horizon; defaults in the module documentation.
    x0 : array_like, optional
        Constant initial history ``φ(θ) = x0`` (default: ones).
    out_dir : path, optional
        Write the run record there (:func:`sims.record.write_run`) with the
        figure ``norm.png``.

    Returns
    -------
    ScenarioResult

    Raises
    ------
    SpecError
        Wrong design, malformed ``problem.system`` (naming the field), bad
        ``x0``, ``dt`` or ``t_end``.

    Examples
    --------
    >>> from types import SimpleNamespace
    >>> cert = SimpleNamespace(design="delay-stability", digest="sha256:demo", bounds={},
    ...                        problem={"system": {"A": [[-2.0]], "Ad": [[[-1.0]]], "h": [1.0]}})
    >>> result = simulate_certificate(cert, t_end=20.0)
    >>> result.metrics["stable_in_simulation"], result.metrics["decay_rate_estimate"] < 0
    (True, True)
    """
    design = getattr(certificate, "design", None)
    if design != DESIGN_NAME:
        raise SpecError("design", f"expected a {DESIGN_NAME!r} certificate, got {design!r}")
    problem = certificate.problem
    A, Ad, delays = _system(problem)
    state = _initial(x0, A.shape[0])
    nominal_only = isinstance(problem, Mapping) and ("uncertainty" in problem or "input" in problem)
    step = default_dt(delays) if dt is None else dt
    if isinstance(step, bool) or not isinstance(step, (int, float)) or not math.isfinite(step) or step <= 0:
        raise SpecError("dt", f"expected a finite number > 0, got {step!r}")
    terms = tuple(zip(Ad, delays))

    def rhs(t: float, x: np.ndarray, lookup) -> np.ndarray:
        out = A @ x
        for matrix, h in terms:
            out = out + matrix @ lookup(h)
        return out

    def run(horizon: float) -> Trajectory:
        return simulate(rhs, state, options=SimulationOptions(dt=step, t_end=horizon), tau_max=max(delays))

    if t_end is not None:
        trajectory, horizon, extended = run(t_end), float(t_end), False
    else:
        trajectory, horizon, extended = _default_horizon_run(run, step, state, delays)
    metrics: dict[str, Any] = {
        "design": DESIGN_NAME,
        "certificate_digest": certificate.digest,
        "delays": list(delays),
        "dt": float(step),
        "t_end": float(horizon),
        "steps": int(trajectory.metadata["steps"]),  # fewer than t_end/dt if the run diverged
        "t_end_extended": extended,
        "x0": state.tolist(),
        "nominal_only": bool(nominal_only),
    }
    if nominal_only:
        metrics["nominal_note"] = ("the certificate covers uncertainty/input terms; only the nominal system "
                                   "(H = 0, w = 0) was simulated")
    metrics.update(_summary(trajectory, state, delays))
    bounds = getattr(certificate, "bounds", None) or {}
    if "certified_delay" in bounds:
        metrics["certified_delay"] = bounds["certified_delay"]
    # The exact margin is a reference value, not a bound: the value of a check (docs/certificate.md).
    for check in getattr(certificate, "checks", None) or ():
        if isinstance(check, Mapping) and check.get("name") == MARGIN_CHECK and isinstance(check.get("value"), Mapping):
            metrics["exact_delay_margin"] = check["value"].get("exact")
    paths: tuple[Path, ...] = ()
    if out_dir is not None:
        title = f"{DESIGN_NAME}: h = {list(delays)}  ({certificate.digest[:19]}…)"

        def figure(path: Path) -> Path:
            return plot_norm(trajectory, path, title=title, window=max(delays))

        paths = write_run(out_dir, trajectory=trajectory, metrics=metrics, certificate_digest=certificate.digest,
                          figures={"norm.png": figure})
    return ScenarioResult(trajectory, metrics, paths)
