"""Closed-loop validation: one integration engine, metrics, plots, run records.

A simulation starts from a certificate and records which certificate (digest)
it validated.  Scenarios (one module per design, e.g.
:mod:`sims.delay_stability`) are looked up through the design registry.
"""

from sims.containment import ContainmentRun, ContainmentScenario, containment_metrics, simulate_containment
from sims.delay_stability import ScenarioResult, default_dt, simulate_certificate
from sims.hull import hull_distance, hull_distances
from sims.engine import SimulationOptions, Trajectory, simulate
from sims.history import DelayHistory
from sims.metrics import decay_rate_estimate, iae, itae, mae, rmse, segment_norm, settling_time
from sims.plots import plot_norm
from sims.record import atomic_write, json_ready, write_run

__all__ = [
    "ContainmentRun",
    "ContainmentScenario",
    "containment_metrics",
    "hull_distance",
    "hull_distances",
    "simulate_containment",
    "DelayHistory",
    "ScenarioResult",
    "SimulationOptions",
    "Trajectory",
    "atomic_write",
    "decay_rate_estimate",
    "default_dt",
    "iae",
    "itae",
    "json_ready",
    "mae",
    "plot_norm",
    "rmse",
    "segment_norm",
    "settling_time",
    "simulate",
    "simulate_certificate",
    "write_run",
]
