"""Closed-loop validation: one integration engine, metrics, plots, run records.

A simulation starts from a certificate and records which certificate (digest)
it validated.  Scenarios (one module per design, e.g.
:mod:`sims.delay_stability`, :mod:`sims.containment_delay`, :mod:`sims.bipartite_certificate`) are
looked up through the design registry; the closed loops they run (:mod:`sims.containment`,
:mod:`sims.bipartite_switching`, :mod:`sims.xiong2025_loop`) and their metrics, figures and cases
are modules of their own. :mod:`sims.it2_fuzzy` holds the interval type-2 fuzzy approximators, :mod:`sims.saturation`
the input saturation and its smooth approximation. wu2025's quadrotor attitude loop:
:mod:`sims.wu2025_plant`, :mod:`sims.wu2025_law`, :mod:`sims.wu2025_faetc` (the baseline),
:mod:`sims.wu2025_triggering`, :mod:`sims.wu2025_times` (the time-only signals, by block),
:mod:`sims.wu2025_loop`, :mod:`sims.wu2025_metrics`,
:mod:`sims.wu2025_plots` and the scenario :mod:`sims.wu2025_certificate`.
"""

from sims.bipartite_laws import BipartiteGains, ConventionalGains, RBFLayer, kang2025_leader_input, kang2025_rbf
from sims.bipartite_switching import BipartiteRun, BipartiteScenario, simulate_bipartite
from sims.containment import ContainmentRun, ContainmentScenario, containment_metrics, simulate_containment
from sims.delay_stability import ScenarioResult, default_dt, simulate_certificate
from sims.hull import hull_distance, hull_distances
from sims.it2_fuzzy import IT2FuzzySystem
from sims.engine import SimulationOptions, Trajectory, simulate
from sims.history import DelayHistory
from sims.metrics import decay_rate_estimate, iae, itae, mae, rmse, segment_norm, settling_time
from sims.plots import plot_norm
from sims.record import atomic_write, json_ready, write_run
from sims.wu2025_faetc import FaetcGains, FaetcLaw
from sims.wu2025_law import ProposedLaw
from sims.wu2025_loop import AttitudeRun, SchemeRun, default_rules, simulate_attitude
from sims.wu2025_metrics import attitude_metrics, untf_consensus_offset
from sims.wu2025_triggering import RelativeThreshold, SelfTriggered, TimeTriggered
from sims.xiong2025_loop import ConsensusRun, ConsensusSetting, simulate_consensus
from sims.xiong2025_metrics import consensus_metrics

__all__ = [
    "BipartiteGains",
    "BipartiteRun",
    "BipartiteScenario",
    "ConventionalGains",
    "RBFLayer",
    "kang2025_leader_input",
    "kang2025_rbf",
    "simulate_bipartite",
    "ConsensusRun",
    "ConsensusSetting",
    "consensus_metrics",
    "simulate_consensus",
    "IT2FuzzySystem",
    "AttitudeRun",
    "FaetcGains",
    "FaetcLaw",
    "ProposedLaw",
    "RelativeThreshold",
    "SchemeRun",
    "SelfTriggered",
    "TimeTriggered",
    "attitude_metrics",
    "default_rules",
    "simulate_attitude",
    "untf_consensus_offset",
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
