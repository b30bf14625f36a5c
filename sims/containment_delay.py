"""Scenario of the ``containment-delay`` design: simulate a certificate's gains in closed loop.

The certificate's ``problem`` gives the agents, graph, delays, nonlinearity and the simulation setup
(``problem.simulation``: horizon, initial states, ``H(t)``, observer form). The run checks the
certificate's statement against the simulation (``bound_check`` in the metrics): every follower's
hull deviation must stay below ``transient_gain·e^{−αt}‖β(0)‖ + radius_per_leader_spread·Δ_max``
with ``Δ_max`` the largest leader spread seen. It also runs the open loop (``G1 = G2 = 0``) and the
certificate's gains at ``τ2 ∈ {0.1, 0.35, 0.75}`` (not certified there unless they equal the
certificate's τ2) for the comparison figure of zhou2025 Fig. 5, and the linear part of the closed loop
(``H ≡ 0``, ``g ≡ 0``) along which the certificate's functional ``V`` must be non-increasing
(``lyapunov_check``, :mod:`sims.containment_lyapunov`).
"""

from __future__ import annotations

import dataclasses
import math
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from sims.containment import ContainmentRun, ContainmentScenario, containment_metrics, simulate_containment, \
    zhou2025_uncertainty
from sims.containment_lyapunov import error_coordinates, linear_part, lyapunov_trace
from sims.containment_plots import (
    plot_containment_error,
    plot_hull_comparison,
    plot_hull_distance,
    plot_lyapunov,
    plot_observer_error,
    plot_snapshots,
)
from sims.record import write_run
from stability.errors import SpecError

__all__ = ["ContainmentResult", "simulate_certificate", "scenario_from_certificate", "COMPARISON_DELAYS"]

DESIGN_NAME = "containment-delay"
COMPARISON_DELAYS = (0.1, 0.35, 0.75)
# V along the run is computed by the trapezoid rule and second-order differences: a relative rise per
# step below this is quadrature error, not an increase (measured rises are ≤ −1e-10 on both examples).
_QUADRATURE_TOLERANCE = 1e-8


@dataclass(frozen=True)
class ContainmentResult:
    """What :func:`simulate_certificate` returns: the closed-loop run, its metrics and the files written."""

    run: ContainmentRun
    metrics: dict
    paths: tuple[Path, ...]


def _default_x0(N: int, n: int) -> np.ndarray:
    # Deterministic spread-out starts when the config gives none.
    rng = np.random.default_rng(0)
    return rng.uniform(-3.0, 3.0, (N, n))


def scenario_from_certificate(certificate: Any, *, G1: Any = None, G2: Any = None, tau2: float | None = None
                              ) -> tuple[ContainmentScenario, dict]:
    """The :class:`ContainmentScenario` of a certificate (optionally other gains or τ2) and its setup."""
    from lmi_design.designs.containment_delay import ContainmentDelaySpec

    if getattr(certificate, "design", None) != DESIGN_NAME:
        raise SpecError("design", f"expected a {DESIGN_NAME!r} certificate, got {getattr(certificate, 'design', None)!r}")
    spec = ContainmentDelaySpec.from_dict(certificate.problem)
    plant = spec.plant if tau2 is None else dataclasses.replace(spec.plant, tau2=tau2)
    setup = spec.simulation
    N, n = plant.network.n_agents, plant.n
    x0 = _default_x0(N, n) if setup.x0 is None else np.asarray(setup.x0, dtype=float)
    phi0 = None if setup.phi0 is None else np.asarray(setup.phi0, dtype=float)
    p = plant.E.shape[1]
    if setup.uncertainty == "paper":
        uncertainty = zhou2025_uncertainty if p == 2 else (lambda t: np.diag([0.1 * math.sin(t)] + [0.1] * (p - 1)))
    else:
        uncertainty = None
    scenario = ContainmentScenario(
        plant=plant, G1=certificate.gains["G1"] if G1 is None else G1, G2=certificate.gains["G2"] if G2 is None else G2,
        x0=x0, phi0=phi0, uncertainty=uncertainty, nonlinearity=spec.nonlinearity, observer=setup.observer)
    return scenario, {"t_end": setup.t_end, "dt": setup.dt}


def _bound_check(run: ContainmentRun, bounds: dict, beta0: float) -> dict:
    # ‖e_k(t)‖ ≤ ‖β(t)‖ ≤ c e^{−αt}‖β(0)‖ + κ √M ℓ Δ_max (certificate statement, module docstring), with
    # β(0) in the coordinates of the certificate's condition ((e, φ̃) full, (e, φ) scaled).
    if "transient_gain" not in bounds:
        return {}
    spread = float(np.max(run.leader_spread))
    envelope = bounds["transient_gain"] * np.exp(-bounds["decay_rate"] * run.t) * beta0 \
        + bounds["radius_per_leader_spread"] * spread
    deviation = np.max(run.hull_deviation, axis=1)
    ratio = float(np.max(deviation / envelope))
    return {"bound_check": {"holds": bool(ratio <= 1.0), "max_ratio_measured_to_bound": ratio,
                            "max_leader_spread": spread, "beta0_norm": beta0,
                            "final_bound": float(envelope[-1]),
                            "meaning": "max_k ‖e_k(t)‖ against the certificate's envelope; ratio ≤ 1 required"}}


def simulate_certificate(certificate: Any, *, out_dir: str | os.PathLike | None = None, t_end: float | None = None,
                         comparisons: bool = True) -> ContainmentResult:
    """Simulate a ``containment-delay`` certificate; write ``metrics.json``, ``trajectories.npz`` and figures.

    Parameters
    ----------
    certificate : lmi_design.certificate.Certificate
    out_dir : path, optional
        Run record folder (:func:`sims.record.write_run`).
    t_end : float, optional
        Override ``problem.simulation.t_end``.
    comparisons : bool
        Also simulate the open loop, the τ2 comparison and the linear part (extra runs; figures
        ``open_loop.png``, ``tau2_comparison.png``, ``lyapunov.png``; metrics ``open_loop``,
        ``tau2_comparison``, ``lyapunov_check``).

    Returns
    -------
    ContainmentResult
    """
    scenario, setup = scenario_from_certificate(certificate)
    horizon = setup["t_end"] if t_end is None else t_end
    run = simulate_containment(scenario, dt=setup["dt"], t_end=horizon)
    metrics: dict[str, Any] = {"design": DESIGN_NAME, "t_end": float(horizon),
                               "observer": scenario.observer, **containment_metrics(run)}
    formulation = certificate.problem.get("design", {}).get("formulation", "full")
    beta0 = float(np.linalg.norm(error_coordinates(run, scenario.plant.network, formulation=formulation)[0]))
    metrics.update(_bound_check(run, certificate.bounds, beta0))
    figures = {
        "containment_error.png": lambda path: plot_containment_error(run, path),
        "observer_error.png": lambda path: plot_observer_error(run, path),
        "hull_distance.png": lambda path: plot_hull_distance(run, path),
        "snapshots.png": lambda path: plot_snapshots(run, path, times=tuple(
            t for t in (0.0, horizon / 3, 2 * horizon / 3, horizon))),
    }
    if comparisons:
        plant = scenario.plant
        zero = (np.zeros((plant.m, plant.n)), np.zeros((plant.n, plant.q)))
        open_loop = simulate_containment(dataclasses.replace(scenario, G1=zero[0], G2=zero[1]), dt=setup["dt"],
                                         t_end=horizon)
        metrics["open_loop"] = containment_metrics(open_loop)
        runs = {"certified gains": run, "open loop (G1 = G2 = 0)": open_loop}
        delays = {}
        for tau2 in COMPARISON_DELAYS:
            if tau2 == plant.tau2:
                compared = run  # the certified run itself: no second simulation of the same scenario
            else:
                other, _ = scenario_from_certificate(certificate, tau2=tau2)
                compared = simulate_containment(other, dt=None, t_end=horizon)
            label = f"τ2 = {tau2}" + (" (certified)" if tau2 == plant.tau2 else " (not certified)")
            delays[label] = compared
            metrics.setdefault("tau2_comparison", {})[str(tau2)] = containment_metrics(compared)
        linear = simulate_containment(linear_part(scenario), dt=setup["dt"], t_end=horizon)
        trace = lyapunov_trace(certificate, linear)
        metrics["lyapunov_check"] = {
            "holds": bool(trace.largest_increase() <= _QUADRATURE_TOLERANCE),
            "largest_relative_increase": trace.largest_increase(),
            "largest_relative_increase_weighted": trace.largest_weighted_increase(),
            "V_initial": float(trace.value[0]), "V_final": float(trace.value[-1]),
            "meaning": "max over steps of (V(t+dt) − V(t))/V(0) along the linear part (H ≡ 0, g ≡ 0); "
                       f"≤ {_QUADRATURE_TOLERANCE:g} (quadrature) required: Φ ≺ 0 proves V̇ ≤ −2αV there",
        }
        figures["lyapunov.png"] = lambda path: plot_lyapunov(trace, path)
        figures["open_loop.png"] = lambda path: plot_hull_comparison(runs, path)
        figures["tau2_comparison.png"] = lambda path: plot_hull_comparison(delays, path)
    paths: tuple[Path, ...] = ()
    if out_dir is not None:
        paths = write_run(out_dir, trajectory=run.trajectory, metrics=metrics, certificate_digest=certificate.digest,
                          figures=figures)
    return ContainmentResult(run, metrics, paths)
