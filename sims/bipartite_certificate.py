"""Scenario of the ``bipartite-switching`` design: simulate a certificate's setting in closed loop.

The certificate's ``problem`` gives the topologies and the parameters of kang2025 Theorem 1
(α, β, a, b, κ1–κ6, ν, ρ, ϰ, ``T_c``). The closed loop (:mod:`sims.bipartite_switching`) also needs
initial states, the followers' unknown dynamics and the RBF network, which the certificate does not
hold: for the embedded kang2025 topologies (8 followers, 4 leaders) they are §4's
(:mod:`sims.kang2025_cases`); for other topologies they are drawn reproducibly (followers uniform on
``[−5, 5]ⁿ``, leaders on ``[−2, 2]ⁿ``, velocities on ``[−1, 1]ⁿ``, seed 0) and the rows of Table 4 are
reused cyclically. The certificate's optional ``[simulation]`` table
(:class:`lmi_design.designs.bipartite_switching.SimulationSetup`) overrides any of them, the horizon,
the step and the regularisation ``e``. What was used is written into ``metrics.json`` (``setup``).

Runs: the certificate's gains with switching (the certified setting), the comparison law of §4.3
(:class:`~sims.bipartite_switching.ConventionalGains`) and the first topology alone (§4.2's fixed
case). Metrics per run (:func:`sims.bipartite_metrics.bipartite_metrics`): Table 5 per dwell interval
next to the paper's, ``V(t)`` against the certified residual set and ``T_f,max``, the NN error, and
each faction's distance to its target hull (``conv`` of the leaders for C(1), its mirror for C(2)).

**Integration.** The engine's linearly implicit ROS2 at ``dt = 5e-4`` (recorded every 0.01 s), with
the law's own high-gain feedback as the stiff Jacobian (:meth:`sims._bipartite_loop._Loop.stiff`).
The law (22) is stiff at the start (its gain grows like ``‖w_i‖²`` and like ``Θ_i/e``) and
discontinuous (``sign φ``): explicit RK4 diverges at the paper's ``dt = 0.01`` within 0.05 s and
needs ``dt ≈ 5e-5``; ROS2 agrees with RK4 at ``2.5e-5`` to 0.4 % of ``max |p̃|`` at ``5e-4`` and to
1.7 % at 0.01, 100 times faster (``benchmarks/bipartite_integrator.py`` prints the study).
"""

from __future__ import annotations

import json
import os
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from functools import partial
from pathlib import Path
from typing import Any, Callable

import numpy as np

from sims._bipartite_batch import integrate
from sims._bipartite_run import finite_or_none
from sims.bipartite_lyapunov import fit_ideal_weights, lyapunov_v, lyapunov_v1, residual_entry_time
from sims.bipartite_metrics import bipartite_metrics, interval_metrics, table5_comparison
from sims.bipartite_laws import BipartiteGains, ConventionalGains, kang2025_leader_input, kang2025_rbf
from sims.bipartite_switching import (BipartiteRun, BipartiteScenario, _check_step, _initial_state, _run,
                                     simulate_bipartite)
from sims.engine import SimulationOptions
from sims.hull import hull_distances
from sims.kang2025_cases import KANG2025_AMPLITUDE, KANG2025_FREQUENCY, KANG2025_P0, KANG2025_V0
from sims.record import write_run
from stability._checks import in_sequence, item_sequence
from stability.errors import SpecError
from stability.switching_topologies import KANG2025_TOPOLOGIES, load_topologies

__all__ = ["BipartiteResult", "DEFAULT_DT", "scenario_from_certificate", "simulate_certificate", "simulate_certificates",
           "target_hull_distance"]

DESIGN_NAME = "bipartite-switching"
#: Default ROS2 step (module doc: the law is stiff; RK4 at 0.01 diverges).
DEFAULT_DT = 5e-4
_RECORD_STEP = 0.01
_THRESHOLD = 0.01  # t_c of Table 5 and the hull-entry threshold


@dataclass(frozen=True)
class BipartiteResult:
    """What :func:`simulate_certificate` returns: the certified run, the comparison runs, metrics, files."""

    run: BipartiteRun
    scenario: BipartiteScenario
    comparisons: dict
    metrics: dict
    paths: tuple[Path, ...]


def _gains(parameters: dict, regularisation: float) -> BipartiteGains:
    kappa = tuple(parameters[f"kappa{k}"] for k in range(1, 7))
    return BipartiteGains(alpha=parameters["alpha"], beta=parameters["beta"], a=parameters["a"], b=parameters["b"],
                          kappa=kappa, nu=parameters["nu"], rho=parameters["rho"],
                          sign_gain=parameters.get("sign_gain", 0.0), regularisation=regularisation)


def _setup(topologies, table: dict) -> dict:
    # kang2025 §4 for the embedded topologies, drawn reproducibly otherwise; the certificate's
    # [simulation] table overrides either, entry by entry.
    N, M = topologies.n_followers, topologies.n_leaders
    if topologies.to_dict() == load_topologies(KANG2025_TOPOLOGIES).to_dict():
        setup = {"source": "kang2025 §4 (Tables 2–4, sims.kang2025_cases)", "p0": KANG2025_P0, "v0": KANG2025_V0,
                 "amplitude": KANG2025_AMPLITUDE, "frequency": KANG2025_FREQUENCY}
    else:
        n = len(table["p0"][0]) if "p0" in table else len(table["v0"][0]) if "v0" in table else 2
        rng = np.random.default_rng(0)
        p0 = np.vstack([rng.uniform(-5.0, 5.0, (N, n)), rng.uniform(-2.0, 2.0, (M, n))])
        v0 = rng.uniform(-1.0, 1.0, (N + M, n))
        rows = [k % len(KANG2025_AMPLITUDE) for k in range(N)]
        columns = [min(c, 1) for c in range(n)]  # a third axis repeats the y entries, as in the 3-D case
        setup = {"source": "drawn (seed 0; Table 4 rows reused cyclically)", "p0": p0, "v0": v0,
                 "amplitude": np.array(KANG2025_AMPLITUDE)[rows][:, columns],
                 "frequency": np.array(KANG2025_FREQUENCY)[rows][:, columns]}
    given = [key for key in ("p0", "v0", "amplitude", "frequency") if key in table]
    if given:
        setup.update({key: table[key] for key in given})
        setup["source"] += "; from the certificate's [simulation]: " + ", ".join(given)
    return setup


def scenario_from_certificate(certificate: Any, *, controller: str = "proposed", fixed: bool = False
                              ) -> tuple[BipartiteScenario, dict]:
    """The :class:`BipartiteScenario` of a certificate and its setup (initial states, Table 4 rows).

    Parameters
    ----------
    certificate : lmi_design.certificate.Certificate
        A ``bipartite-switching`` certificate.
    controller : {"proposed", "conventional"}
        The certificate's law (22) or the comparison law of kang2025 §4.3.
    fixed : bool
        Keep the first topology (no switching).

    Raises
    ------
    SpecError
        Not a ``bipartite-switching`` certificate (field ``design``), or an unknown ``controller``.
    """
    if getattr(certificate, "design", None) != DESIGN_NAME:
        raise SpecError("design", f"expected a {DESIGN_NAME!r} certificate, got {getattr(certificate, 'design', None)!r}")
    topologies = load_topologies(certificate.problem["topologies"])
    parameters = dict(certificate.problem["parameters"])
    table = dict(certificate.problem.get("simulation", {}))
    gains: BipartiteGains | ConventionalGains = _gains(parameters, table.get("regularisation", 1e-3))
    if controller == "conventional":
        gains = ConventionalGains.conventional_like(gains)
    elif controller != "proposed":
        raise SpecError("controller", f"expected 'proposed' or 'conventional', got {controller!r}")
    setup = _setup(topologies, table)
    scenario = BipartiteScenario(
        topologies=topologies.networks, dwell_time=parameters["dwell_time"], gains=gains, rbf=kang2025_rbf(),
        amplitude=setup["amplitude"], frequency=setup["frequency"], p0=setup["p0"], v0=setup["v0"],
        leader_input=partial(kang2025_leader_input, n=np.shape(setup["p0"])[1]), schedule=(0,) if fixed else None)
    return scenario, setup


def target_hull_distance(run: BipartiteRun, scenario: BipartiteScenario) -> np.ndarray:
    """Distance of each follower to its faction's target, ``(T, N)``: ``conv`` of the leaders' positions
    for C(1), its mirror ``−conv`` for C(2) (the faction signs of the active topology)."""
    N = scenario.n_followers
    faction_signs = np.stack([scenario.blocks(k)[2] for k in range(len(scenario.topologies))])
    signs = faction_signs[np.asarray(run.topology, dtype=int)]  # (T, N)
    return hull_distances(signs[:, :, None] * run.p[:, :N], run.p[:, N:])


def _hull_summary(run: BipartiteRun, scenario: BipartiteScenario) -> dict:
    distance = target_hull_distance(run, scenario)
    entry = finite_or_none(residual_entry_time(run.t, distance.max(axis=1), _THRESHOLD))
    signs = scenario.blocks(int(run.topology[-1]))[2]
    return {"final_max_distance": {"C1": float(distance[-1][signs > 0].max(initial=0.0)),
                                   "C2": float(distance[-1][signs < 0].max(initial=0.0))},
            "entry_time": entry, "threshold": _THRESHOLD,
            "meaning": "distance of each follower to conv(leaders) (C1) or −conv(leaders) (C2); entry_time: "
                       "from then on every follower is within the threshold (None: not by the end of the run)"}


def _printer(label: str) -> Callable[[float], None]:
    # One line rewritten in place on a terminal; a few separate lines in a log file.
    interactive = sys.stderr.isatty()
    shown = [-1.0]

    def report(fraction: float) -> None:
        step = 0.01 if interactive else 0.25
        if fraction < 1.0 and fraction - shown[0] < step or fraction <= shown[0]:
            return
        shown[0] = fraction
        end = "\n" if fraction >= 1.0 or not interactive else ""
        start = "\r" if interactive else ""
        print(f"{start}  {label}: {100 * fraction:5.1f} %", end=end, file=sys.stderr, flush=True)
    return report


def _grid(certificate: Any, scenario: BipartiteScenario, t_end: float | None, dt: float | None
          ) -> tuple[float, float, int]:
    # (horizon, step, record_every): the options, else the certificate's [simulation], else the defaults
    table = certificate.problem.get("simulation", {})
    horizon = float(t_end if t_end is not None else table.get("t_end", 3 * scenario.dwell_time))
    dt = float(dt if dt is not None else table.get("dt", DEFAULT_DT))
    return horizon, dt, max(1, int(round(_RECORD_STEP / dt)))


def _bounds(certificate: Any) -> dict:
    bounds = dict(certificate.bounds)
    parameters = certificate.problem["parameters"]
    bounds.update(theta_max=parameters.get("theta_max"), epsilon_max=parameters.get("epsilon_max"))
    return bounds


def _proposed_metrics(run: BipartiteRun, scenario: BipartiteScenario, setup: dict, bounds: dict,
                      grid: tuple[float, float, int]) -> dict[str, Any]:
    """The metrics of the certified run (``metrics.json`` without the comparison runs); ``grid`` is :func:`_grid`'s."""
    horizon, dt, every = grid
    return {
        "design": DESIGN_NAME, "t_end": horizon, "dt": dt, "record_step": dt * every,
        "method": run.trajectory.metadata["method"],
        "diverged": run.trajectory.diverged, "diverged_at": run.trajectory.diverged_at,
        "setup": {"source": setup["source"], "p0": np.asarray(setup["p0"]).tolist(),
                  "v0": np.asarray(setup["v0"]).tolist(), "amplitude": np.asarray(setup["amplitude"]).tolist(),
                  "frequency": np.asarray(setup["frequency"]).tolist(),
                  "regularisation": scenario.gains.regularisation},
        "proposed": bipartite_metrics(run, scenario, bounds=bounds, threshold=_THRESHOLD),
        "target_hull": _hull_summary(run, scenario),
        "table5": table5_comparison(interval_metrics(run, scenario.dwell_time, threshold=_THRESHOLD), "proposed"),
    }


def simulate_certificate(certificate: Any, *, out_dir: str | os.PathLike | None = None, t_end: float | None = None,
                         dt: float | None = None, comparisons: bool = True, progress: bool = False
                         ) -> BipartiteResult:
    """Simulate a ``bipartite-switching`` certificate; write ``metrics.json``, ``trajectories.npz``, figures.

    Parameters
    ----------
    certificate : lmi_design.certificate.Certificate
    out_dir : path, optional
        Run record folder (:func:`sims.record.write_run`).
    t_end : float, optional
        Horizon; default the certificate's ``[simulation] t_end``, else three dwell intervals
        (kang2025 Table 5).
    dt : float, optional
        ROS2 step (module doc), must divide ``T_c``; default ``[simulation] dt``, else
        :data:`DEFAULT_DT`.
    comparisons : bool
        Also run the comparison law of §4.3 and the fixed first topology.
    progress : bool
        Show each run's progress on stderr.

    Returns
    -------
    BipartiteResult
    """
    from sims.bipartite_plots import plot_bipartite_figures

    scenario, setup = scenario_from_certificate(certificate)
    horizon, dt, every = grid = _grid(certificate, scenario, t_end, dt)
    bounds = _bounds(certificate)

    def simulate(s: BipartiteScenario, label: str) -> BipartiteRun:
        return simulate_bipartite(s, dt=dt, t_end=horizon, record_every=every,
                                  progress=_printer(label) if progress else None)

    run = simulate(scenario, "certified gains, switching")
    metrics = _proposed_metrics(run, scenario, setup, bounds, grid)
    runs = {"proposed, switching": run}
    others: dict[str, BipartiteRun] = {}
    if comparisons:
        conventional, _ = scenario_from_certificate(certificate, controller="conventional")
        fixed, _ = scenario_from_certificate(certificate, fixed=True)
        for key, label, s in (("conventional", "conventional law (§4.3), switching", conventional),
                              ("fixed_topology", "proposed, first topology fixed", fixed)):
            other = simulate(s, label)
            others[key] = other
            runs[label] = other
            metrics[key] = {"diverged": other.trajectory.diverged,
                            "intervals": [m.to_dict() for m in interval_metrics(other, s.dwell_time,
                                                                                threshold=_THRESHOLD)],
                            "target_hull": _hull_summary(other, s)}
        metrics["table5_conventional"] = table5_comparison(
            interval_metrics(others["conventional"], conventional.dwell_time, threshold=_THRESHOLD), "ref31")
    paths: tuple[Path, ...] = ()
    if out_dir is not None:
        paths = write_run(out_dir, trajectory=run.trajectory, metrics=metrics,
                          certificate_digest=certificate.digest, figures=_figures(run, scenario, runs, bounds))
        paths += tuple(plot_bipartite_figures(run, Path(out_dir), faction_signs=scenario.blocks(0)[2],
                                              dwell_time=scenario.dwell_time))
    return BipartiteResult(run, scenario, others, metrics, paths)


def _figures(run: BipartiteRun, scenario: BipartiteScenario, runs: dict[str, BipartiteRun], bounds: dict
             ) -> dict[str, Callable[[Path], object]]:
    from sims.bipartite_plots import plot_error_comparison, plot_lyapunov_residual

    lyapunov = {"V1 (errors)": lyapunov_v1(run, scenario),
                "V (θ* fitted)": lyapunov_v(run, scenario, fit_ideal_weights(run, scenario))}
    levels = {f"V_residual{suffix}": bounds[key] for key, suffix in (("V_residual", ""),
                                                                    ("V_residual_before_switch", " before switch"))
              if bounds.get(key) is not None}
    return {
        "error_comparison.png": lambda path: plot_error_comparison(runs, path, threshold=_THRESHOLD,
                                                                   dwell_time=scenario.dwell_time),
        "lyapunov.png": lambda path: plot_lyapunov_residual(run.t, lyapunov, path, levels=levels,
                                                            Tf_max=bounds.get("Tf_max"),
                                                            dwell_time=scenario.dwell_time),
    }


def simulate_certificates(certificates: Sequence[Any], *, t_end: float | None = None, dt: float | None = None,
                          comparisons: bool = True) -> list[dict[str, Any]]:
    """:func:`simulate_certificate`'s metrics for many certificates, their runs integrated together.

    With ``comparisons=False`` the certificates are grouped by everything but their initial states
    (``[simulation] p0``, ``v0``): the problem without them, the horizon and the step. Each group's
    certified runs are one ROS2 integration with a leading axis of draws (:mod:`sims._bipartite_batch`:
    the engine's step on the kernel of one run, every stage evaluated for all draws in one set of numpy
    calls), recorded on the grid of one run (about 3.7 MB a draw for 18 s at ``dt = 5e-4``); each draw's
    metrics are then computed from its own record by the functions one run uses. Each draw gets the
    numbers of its own run bit for bit (the kernel computes every draw's rows and inverses apart from the
    others'). A draw that diverges stops alone, and its metrics say so (``diverged``, ``diverged_at``) as
    its own run's would. With ``comparisons=True`` (the comparison law and the fixed topology, not
    batched) this is a loop over :func:`simulate_certificate`.

    Parameters
    ----------
    certificates : sequence of lmi_design.certificate.Certificate
        ``bipartite-switching`` certificates.
    t_end, dt, comparisons
        As :func:`simulate_certificate`, for every certificate.

    Returns
    -------
    list of dict
        In order, ``simulate_certificate(c, t_end=t_end, dt=dt, comparisons=comparisons).metrics`` for each.

    Raises
    ------
    SpecError
        Not a sequence (field ``certificates``), or what :func:`simulate_certificate` raises for a
        certificate (before anything is integrated; the field under ``certificates[i]``, e.g.
        ``certificates[1].dt``).

    Examples
    --------
    >>> import tomllib
    >>> from lmi_design.designs import bipartite_switching as bs
    >>> from lmi_design.registry import example_text
    >>> c = bs.design(bs.BipartiteSwitchingSpec.from_dict(tomllib.loads(example_text("bipartite-switching"))))
    >>> moved = c.replace(problem={**c.problem, "simulation": {"p0": (np.array(KANG2025_P0) + 0.5).tolist()}})
    >>> both = simulate_certificates([c, moved], t_end=0.05, comparisons=False)
    >>> both[0] == simulate_certificate(c, t_end=0.05, comparisons=False).metrics, both[1]["setup"]["p0"][0]
    (True, [3.5, 4.5])
    """
    item_sequence(certificates, "certificates")
    if comparisons:
        return [simulate_certificate(c, t_end=t_end, dt=dt, comparisons=True).metrics for c in certificates]
    draws, groups = [], {}
    for k, certificate in enumerate(certificates):
        try:
            scenario, setup = scenario_from_certificate(certificate)
            grid = _grid(certificate, scenario, t_end, dt)
            _check_step(scenario, grid[1])
            options = SimulationOptions(dt=grid[1], t_end=grid[0], record_every=grid[2], method="ros2")
        except SpecError as error:
            raise in_sequence(error, "certificates", k) from error
        draws.append((scenario, setup, _bounds(certificate), grid))
        groups.setdefault(_group_key(certificate, scenario, grid), (options, []))[1].append(k)
    metrics: list[dict[str, Any]] = [{}] * len(draws)
    for options, members in groups.values():
        initial = np.stack([_initial_state(draws[k][0]) for k in members])
        for k, trajectory in zip(members, integrate(draws[members[0]][0], initial, options)):
            scenario, setup, bounds, grid = draws[k]
            metrics[k] = _proposed_metrics(_run(scenario, trajectory), scenario, setup, bounds, grid)
    return metrics


def _group_key(certificate: Any, scenario: BipartiteScenario, grid: tuple[float, float, int]) -> str:
    # everything a run depends on but its initial state (the state's shape included)
    problem = dict(certificate.problem)
    problem["simulation"] = {k: v for k, v in problem.get("simulation", {}).items() if k not in ("p0", "v0")}
    return json.dumps([problem, scenario.p0.shape, grid], sort_keys=True, default=str)
