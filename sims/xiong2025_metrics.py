"""The xiong2025 §4 performance numbers of a closed-loop run, and the paper's claims next to them.

From a :class:`sims.xiong2025_loop.ConsensusRun`:

* per controller: the ITAE ``∫_0^{T_f} t |e_i(t)| dt`` of every follower (§4's index, with
  ``e_i = x_i1 − x_01`` the error to the leader's output), the final tracking error (largest over the
  followers), the tracking convergence time and the largest input;
* the DFTO's convergence time (``max_i |x̂^i_01 − x_01|``, the leader-output estimate of Figs. 2 and 6)
  and its final errors per channel;
* the FTDO's error ``d̂_ij − d_ij`` per channel, after the first half of the run, and its
  convergence time.

Of a run of the leader and the DFTO alone (:class:`sims.xiong2025_loop.ObserverRun`, no follower
simulated), :func:`observer_metrics` gives the DFTO's numbers only.

A convergence time is the last time the error exceeds the threshold (:func:`sims.metrics.settling_time`,
interpolated between records); it is ``None`` when the error still exceeds it at the end (not converged).  The paper
does not say which threshold its "converges within 1.2 s" and "within 2.3 s" use; the default
``0.02`` (1 % of scenario 1's amplitude) is ours.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Mapping

import numpy as np

from sims.xiong2025_loop import ConsensusRun, ObserverRun
from sims.xiong2025_plant import DISTURBANCE_AMPLITUDES
from sims.metrics import itae, settling_time
from stability._checks import finite_number
from stability.errors import SpecError

__all__ = ["convergence_time", "ControllerMetrics", "ConsensusMetrics", "consensus_metrics", "observer_metrics",
           "PAPER_CLAIMS", "paper_comparison", "TRACKING_THRESHOLD", "TRACKING_THRESHOLDS", "FTDO_RELATIVE_THRESHOLD"]

#: Default threshold of the tracking and DFTO convergence times [rad] (ours; the paper gives none).
TRACKING_THRESHOLD = 0.02
#: The tracking convergence time is also reported at these thresholds [rad] (the residual set of
#: Theorem 3 depends on the filters' lag and the FTDO's error, docs/reconstruction/xiong2025.md).
TRACKING_THRESHOLDS = (0.02, 0.05, 0.1)
#: The FTDO has converged when ``|d̂_ij − d_ij|`` stays below this fraction of the amplitude of ``d_ij``.
FTDO_RELATIVE_THRESHOLD = 0.05
#: What xiong2025 §4 claims (text, for both scenarios and both initial conditions).
PAPER_CLAIMS: Mapping[str, Any] = {"dfto_convergence_time": 1.2, "tracking_convergence_time": 2.3,
                                   "lowest_itae": "asde"}


def convergence_time(t: np.ndarray, error: np.ndarray, threshold: float) -> float | None:
    """:func:`sims.metrics.settling_time` of ``max`` over the trailing axes, ``None`` when not settled.

    Examples
    --------
    >>> t = np.linspace(0.0, 4.0, 5)
    >>> round(convergence_time(t, np.array([[3.0], [2.0], [0.5], [0.1], [0.1]]), 1.0), 4)  # 2 → 0.5 crosses 1 at 1 + 2/3
    1.6667
    >>> convergence_time(t, np.ones(5), 0.5) is None
    True
    """
    error = np.abs(np.asarray(error, dtype=float))
    largest = error.reshape(error.shape[0], -1).max(axis=1) if error.ndim > 1 else error
    value = settling_time(t, largest, threshold=threshold)
    return None if math.isinf(value) else value


@dataclass(frozen=True)
class ControllerMetrics:
    """Performance of one controller.

    Attributes
    ----------
    itae : tuple of float
        One per follower.
    final_tracking_error : float
        ``max_i |x_i1 − x_01|`` at the end.
    tracking_convergence_time : float or None
        :func:`convergence_time` of ``max_i |x_i1 − x_01|``.
    tracking_convergence_times : mapping of float to (float or None)
        The same at each of :data:`TRACKING_THRESHOLDS`.
    max_input : float
        ``max |u_i|`` over the run.
    ftdo_error : tuple of float
        ``max |d̂_ij − d_ij|`` over the followers and the second half of the run, per channel ``j``.
    ftdo_convergence_time : tuple of float or None
        Per channel, at :data:`FTDO_RELATIVE_THRESHOLD` of the amplitude.
    """

    itae: tuple[float, ...]
    final_tracking_error: float
    tracking_convergence_time: float | None
    tracking_convergence_times: Mapping[float, float | None]
    max_input: float
    ftdo_error: tuple[float, ...]
    ftdo_convergence_time: tuple[float | None, ...]

    def to_dict(self) -> dict:
        """Plain JSON types (non-finite numbers become ``None``)."""
        return {"itae": [_json(v) for v in self.itae], "final_tracking_error": _json(self.final_tracking_error),
                "tracking_convergence_time": self.tracking_convergence_time,
                "tracking_convergence_times": {f"{k:g}": v for k, v in self.tracking_convergence_times.items()},
                "max_input": _json(self.max_input),
                "ftdo_error": [_json(v) for v in self.ftdo_error],
                "ftdo_convergence_time": list(self.ftdo_convergence_time)}


def _json(value: float) -> float | None:
    return float(value) if math.isfinite(value) else None


@dataclass(frozen=True)
class ConsensusMetrics:
    """Everything §4 reports, for one scenario and initial condition (:func:`consensus_metrics`).

    Attributes
    ----------
    controllers : mapping of str to ControllerMetrics
        Keyed by the compensation's value (``"asde"``, ``"acdn"``, ``"cdn"``, ``"nbcdc"``); empty when
        no follower was simulated (:func:`observer_metrics`).
    dfto_convergence_time : float or None
        Of ``max_i |x̂^i_01 − x_01|`` at the tracking threshold.
    dfto_final_error : tuple of float
        ``max_i |x̂^i_0k − x_0k|`` at the end, per channel ``k``.
    threshold : float
    t_end : float
    """

    controllers: Mapping[str, ControllerMetrics]
    dfto_convergence_time: float | None
    dfto_final_error: tuple[float, ...]
    threshold: float
    t_end: float

    @property
    def lowest_itae(self) -> str | None:
        """The controller with the smallest total ITAE over the followers (``None`` without controllers)."""
        if not self.controllers:
            return None
        return min(self.controllers, key=lambda name: sum(self.controllers[name].itae))

    def to_dict(self) -> dict:
        """``metrics.json``'s layout: one key per controller, then the observers' numbers.

        Without controllers the keys that need the followers (``ftdo_error``, ``lowest_itae``) are left out.
        """
        out: dict[str, Any] = {name: m.to_dict() for name, m in self.controllers.items()}
        out["dfto_convergence_time"] = self.dfto_convergence_time
        out["dfto_final_error"] = [_json(v) for v in self.dfto_final_error]
        if self.controllers:
            out["ftdo_error"] = out[next(iter(self.controllers))]["ftdo_error"]
            out["lowest_itae"] = self.lowest_itae
        out["threshold"] = self.threshold
        out["t_end"] = self.t_end
        return out


def consensus_metrics(run: ConsensusRun, *, threshold: float = TRACKING_THRESHOLD) -> ConsensusMetrics:
    """The §4 numbers of ``run`` (module doc).

    ``ftdo_error`` in :meth:`ConsensusMetrics.to_dict` is the first controller's (the FTDO differs
    between controllers only through the followers' states).
    """
    if not isinstance(run, ConsensusRun):
        raise SpecError("run", f"expected a ConsensusRun, got {type(run).__name__}")
    threshold = finite_number(threshold, "threshold", low=0.0)
    t = run.t
    late = t >= t[-1] / 2
    amplitude = np.array(DISTURBANCE_AMPLITUDES)
    controllers = {}
    tracking = np.abs(run.tracking_error)
    for k, compensation in enumerate(run.compensations):
        error = tracking[:, k]
        ftdo = np.abs(run.dhat[:, k] - run.d)  # (K, N, 3)
        controllers[compensation.value] = ControllerMetrics(
            itae=tuple(itae(t, error[:, i]) for i in range(error.shape[1])),
            final_tracking_error=float(error[-1].max()),
            tracking_convergence_time=convergence_time(t, error, threshold),
            tracking_convergence_times={h: convergence_time(t, error, h) for h in TRACKING_THRESHOLDS},
            max_input=float(np.abs(run.u[:, k]).max()),
            ftdo_error=tuple(float(v) for v in ftdo[late].max(axis=(0, 1))),
            ftdo_convergence_time=tuple(convergence_time(t, ftdo[..., j], FTDO_RELATIVE_THRESHOLD * amplitude[j])
                                        for j in range(3)))
    return ConsensusMetrics(controllers, *_dfto(t, run.observer.estimation_error, threshold), threshold, float(t[-1]))


def observer_metrics(observer: ObserverRun, *, t: np.ndarray | None = None,
                     threshold: float = TRACKING_THRESHOLD) -> ConsensusMetrics:
    """The DFTO's numbers of a run of the leader and the DFTO alone: :class:`ConsensusMetrics` without
    controllers.

    ``t`` (default ``observer.t``) are the times to assign to the records: :func:`consensus_metrics`
    uses the followers' record grid, whose times can differ from the observer's in the last bit
    (``k·dt`` against ``m·dt_observer``); pass those to get its numbers exactly.
    """
    if not isinstance(observer, ObserverRun):
        raise SpecError("observer", f"expected an ObserverRun, got {type(observer).__name__}")
    threshold = finite_number(threshold, "threshold", low=0.0)
    t = observer.t if t is None else np.asarray(t, dtype=float)
    if t.shape != observer.t.shape:
        raise SpecError("t", f"expected one time per record, shape {observer.t.shape}, got {t.shape}")
    return ConsensusMetrics({}, *_dfto(t, observer.estimation_error, threshold), threshold, float(t[-1]))


def _dfto(t: np.ndarray, estimation_error: np.ndarray, threshold: float) -> tuple[float | None, tuple[float, ...]]:
    # The DFTO's convergence time (leader-output estimate) and final error per channel.
    estimate = np.abs(estimation_error)  # (K, N, 3)
    return convergence_time(t, estimate[..., 0], threshold), tuple(float(v) for v in estimate[-1].max(axis=0))


def paper_comparison(metrics: ConsensusMetrics, *, bound_T_o: float | None = None) -> list[dict]:
    """Rows ``{quantity, ours, paper, holds}`` of the paper's §4 claims against ``metrics``.

    ``bound_T_o`` (Theorem 1's ``T_o``) adds the row of the measured DFTO time against its bound,
    with ``ratio = measured / bound``. Without controllers (:func:`observer_metrics`) only the DFTO's
    rows are given.
    """
    times = [m.tracking_convergence_time for m in metrics.controllers.values()]
    asde = metrics.controllers.get("asde")
    dfto = metrics.dfto_convergence_time
    rows = [
        {"quantity": "DFTO convergence time [s]", "ours": dfto, "paper": PAPER_CLAIMS["dfto_convergence_time"],
         "holds": dfto is not None and dfto <= PAPER_CLAIMS["dfto_convergence_time"]},
    ]
    if metrics.controllers:  # the tracking claim needs the followers
        rows.append({"quantity": "ASDE tracking convergence time [s]",
                     "ours": asde.tracking_convergence_time if asde else None,
                     "paper": PAPER_CLAIMS["tracking_convergence_time"],
                     "holds": bool(asde and asde.tracking_convergence_time is not None
                                   and asde.tracking_convergence_time <= PAPER_CLAIMS["tracking_convergence_time"])})
    if len(metrics.controllers) > 1:  # comparisons between controllers (of those that ran)
        rows += [
            {"quantity": "all controllers converge", "ours": all(v is not None for v in times), "paper": True,
             "holds": all(v is not None for v in times)},
            {"quantity": "lowest total ITAE", "ours": metrics.lowest_itae, "paper": PAPER_CLAIMS["lowest_itae"],
             "holds": metrics.lowest_itae == PAPER_CLAIMS["lowest_itae"]},
        ]
    if bound_T_o is not None:
        rows.append({"quantity": "DFTO time / T_o (Theorem 1 bound)", "ours": None if dfto is None else dfto / bound_T_o,
                     "paper": None, "holds": dfto is not None and dfto <= bound_T_o})
    return rows
