"""containment-delay at scale: certification and simulation, side by side in one run.

Part 0, **formulations** (issue 20). Design + verify (the whole synthesis, then ``design-gains verify``)
of the paper's example and of teams of M = 64, 256 and 1,000 followers (``stability.teams`` random
graphs, 3 leaders up to M = 256, 20 at M = 1,000), with ``design.formulation`` = ``full`` (the team's LMI,
``blocks`` structure) and ``scaled`` (one agent's LMI and two graph facts), each in its own process
under the memory cap; then the **conservatism** of the scaled condition: the largest τ2 each condition
certifies (``max_delay``, bisection to 1e-3) for the same gains — those the scaled synthesis designs on
that graph, and on the paper's graph also the printed ones — and their ratio.

Part 1, **certification** (build + solve + verify). The zhou2025 agents on random directed graphs with
M = 8, 16, 32, 64 followers and 3 leaders (a directed ring through the followers, M more random
follower edges, each leader heard by M/4 random followers: every follower is reached by a leader, so
Assumption 1 holds). The gains are fixed at a quarter of the paper's printed G1, G2: certifiable on
these graphs (the printed gains themselves are not), and nonzero, so the LMI has the coupling of a
real design (with G1 = G2 = 0 it is block-diagonal up to the uncertainty, and sparse solvers look
far better than they are: measured Clarabel 1.4 s against 160 s at M = 8). Each row is one LKF problem of the ``blocks`` form (LMI size
10·M·n): ``design`` builds the conditions, solves with the named solver, writes the certificate and
verifies it in exact arithmetic. Each case runs in its own process under an address-space cap and a timeout, so peak memory
(``ru_maxrss``) is that case's alone and a solver that would exhaust the machine is reported, not
fatal. The first row is the full synthesis of the paper's example (``design``, the README command).

Part 2, **simulation** over 30 s (dt = 0.01): the paper's example (11 agents) and random graphs of
100 + 10 and 1,000 + 20 agents, protocol (2) with H(t) and the nonlinearity. ``engine`` is the
fixed-step RK4 integration alone; ``metrics`` adds the derived signals (exact hull distances of every
follower at every step). The reference is an independent integrator: SciPy's DOP853 (rtol 1e-12) by
the method of steps on intervals of gcd(τ1, τ2) = 0.05, with the delayed states taken from the dense
output of earlier intervals; ``max error`` is the largest absolute deviation of any state at any
recorded time.

Usage::

    python benchmarks/containment_benchmark.py            # everything (about 30 minutes)
    python benchmarks/containment_benchmark.py --quick    # M = 8, 16; 11 and 110 agents
"""

from __future__ import annotations

import argparse
import sys
import time
import tomllib

import numpy as np
from _isolated import run_isolated  # benchmarks/ is the script's folder, hence on sys.path

SOLVERS = ("cvxopt-direct", "clarabel", "scs", "cvxopt")
PRINTED_G1, PRINTED_G2 = [[0.0194, 0.0383]], [[-0.0768], [0.3482]]


def random_edges(n_followers: int, n_leaders: int, seed: int) -> list[list[float]]:
    """Directed ring + n_followers random follower edges + each leader → ⌈M/4⌉ followers (1-based)."""
    from stability.teams import team_edges

    return team_edges("random", n_followers, n_leaders=n_leaders, seed=seed)


def _zhou2025_config() -> dict:
    from lmi_design.registry import example_text

    return tomllib.loads(example_text("containment-delay", "zhou2025"))


def _spec(n_followers: int, n_leaders: int = 3, formulation: str = "full"):
    from lmi_design.designs.containment_delay import ContainmentDelaySpec

    config = _zhou2025_config()
    config["network"] = {"followers": n_followers, "leaders": n_leaders,
                         "edges": random_edges(n_followers, n_leaders, seed=n_followers)}
    config["design"]["formulation"] = formulation
    config.pop("simulation", None)  # the paper's initial states are for 11 agents
    with _team_limits(n_followers):
        return ContainmentDelaySpec.from_dict(config)


#: The largest team whose full design is attempted (the issue's measurement: M = 64 stops with MemoryError).
FULL_LIMIT = 64


def _team(n_followers: int) -> tuple[int, int]:
    return n_followers, (20 if n_followers >= 1000 else 3)


def _team_limits(n_followers: int):
    # what --max-agents / --max-states do on the command line, for a whole case (the design re-reads its spec)
    from stability.limits import using

    return using(max_agents=max(200, n_followers + 20), max_states=max(64, 4 * n_followers))


def _design_verify(n_followers: int, formulation: str) -> dict:
    """The whole synthesis and ``verify`` of a team (M = 8: the paper's graph)."""
    with _team_limits(n_followers):
        return _design_verify_within_limits(n_followers, formulation)


def _design_verify_within_limits(n_followers: int, formulation: str) -> dict:
    from lmi_design.designs.containment_delay import ContainmentDelaySpec, design
    from lmi_design.verify import verify

    if n_followers == 8:
        config = _zhou2025_config()
        config["design"]["formulation"] = formulation
        spec = ContainmentDelaySpec.from_dict(config)
    else:
        spec = _spec(*_team(n_followers), formulation=formulation)
    start = time.perf_counter()
    certificate = design(spec)
    total = time.perf_counter() - start
    start = time.perf_counter()
    report = verify(certificate)
    seconds = time.perf_counter() - start
    return {"design": total, "verify": seconds, "status": report.verdict.value,
            "G1": certificate.gains["G1"], "G2": certificate.gains["G2"]}


def _largest_tau2(n_followers: int, formulation: str, G1: list, G2: list) -> dict:
    from lmi_design.designs.containment_delay import ContainmentDelaySpec, max_delay

    with _team_limits(n_followers):
        if n_followers == 8:
            config = _zhou2025_config()
            config["design"]["formulation"] = formulation
            spec = ContainmentDelaySpec.from_dict(config)
        else:
            spec = _spec(n_followers, 3, formulation=formulation)
        start = time.perf_counter()
        outcome = max_delay(spec.with_gains(G1, G2))
    return {"tau2": outcome.max_delay, "seconds": time.perf_counter() - start, "trials": len(outcome.table)}


def run_formulations(sizes: tuple[int, ...], conservatism: tuple[int, ...], *, cap_gb: float, timeout: float) -> None:
    """Part 0: design + verify by formulation, then the conservatism table (module docstring)."""
    header = f"{'team':<22}{'formulation':<13}{'design [s]':>11}{'verify [s]':>11}{'peak RSS [MB]':>15}  status"
    print(header)
    print("-" * len(header))
    designed: dict[int, tuple[list, list]] = {}
    for m in sizes:
        for formulation in ("full", "scaled"):
            if formulation == "full" and m > FULL_LIMIT:
                print(f"{f'M = {m}':<22}{formulation:<13}{'not run: the full LMI of 10·M·n rows is out of memory at M = 64':>50}")
                continue
            outcome = run_isolated(_design_verify, (m, formulation), cap_gb=cap_gb, timeout=timeout)
            if formulation == "scaled" and "G1" in outcome:
                designed[m] = (outcome["G1"], outcome["G2"])
            label = "paper (M = 8)" if m == 8 else f"M = {m}, {_team(m)[1]} leaders"
            status = outcome.get("error") or outcome.get("status", "")
            cells = "".join(f"{outcome[key]:>{width}.2f}" if key in outcome else f"{'-':>{width}}"
                            for key, width in (("design", 11), ("verify", 11)))
            print(f"{label:<22}{formulation:<13}{cells}{outcome.get('peak_rss_mb', float('nan')):>15.0f}  {status}",
                  flush=True)
    print("design = the whole synthesis (starts, alternating steps, certificate, its verification); verify = "
          "design-gains verify once more\n")
    header = f"{'graph':<16}{'gains':<18}{'τ2 full':>10}{'τ2 scaled':>11}{'ratio':>8}{'full [s]':>10}{'scaled [s]':>11}"
    print(header)
    print("-" * len(header))
    for m in conservatism:
        gains = [("scaled design", designed.get(m) or run_isolated(_design_verify, (m, "scaled"), cap_gb=cap_gb,
                                                                    timeout=timeout))]
        if m == 8:
            gains.append(("printed", (PRINTED_G1, PRINTED_G2)))
        for label, pair in gains:
            if isinstance(pair, dict):
                pair = (pair["G1"], pair["G2"]) if "G1" in pair else None
            if pair is None:
                print(f"{m:<16}{label:<18}  no scaled design")
                continue
            full = run_isolated(_largest_tau2, (m, "full", *pair), cap_gb=cap_gb, timeout=timeout)
            scaled = run_isolated(_largest_tau2, (m, "scaled", *pair), cap_gb=cap_gb, timeout=timeout)
            tf, ts = full.get("tau2"), scaled.get("tau2")
            ratio = f"{ts / tf:>8.3f}" if tf and ts else f"{'-':>8}"
            show = lambda o: f"{o['tau2']:.4g}" if o.get("tau2") else (o.get("error", "none")[:9])  # noqa: E731
            graph = "paper (M = 8)" if m == 8 else f"random M = {m}"
            print(f"{graph:<16}{label:<18}{show(full):>10}{show(scaled):>11}{ratio}"
                  f"{full.get('seconds', float('nan')):>10.1f}{scaled.get('seconds', float('nan')):>11.1f}", flush=True)
    print("τ2 = the largest verified transmission delay for those gains (max_delay, τ1 = 0.2 fixed); ratio = "
          "scaled / full\n")


def _certify(case: str, n_followers: int, solver: str) -> dict:
    from lmi_design.designs.containment_delay import ContainmentDelaySpec, design
    from lmi_design.verify import verify
    from stability.errors import InfeasibleError

    if case == "paper design":
        spec = ContainmentDelaySpec.from_dict(_zhou2025_config())
    else:
        spec = _spec(n_followers).with_gains((0.25 * np.array(PRINTED_G1)).tolist(),
                                             (0.25 * np.array(PRINTED_G2)).tolist())
    size = 10 * spec.plant.M * spec.plant.n
    start = time.perf_counter()
    try:
        certificate = design(spec, solver=solver)  # build, solve, certificate, verify
    except InfeasibleError as exc:
        return {"total": time.perf_counter() - start, "size": size, "status": f"infeasible: {str(exc)[:60]}"}
    total = time.perf_counter() - start
    start = time.perf_counter()
    report = verify(certificate)  # once more, alone, for its time
    return {"total": total, "solve": float(certificate.solver["time_s"]), "verify": time.perf_counter() - start,
            "size": size, "status": f"{report.verdict.value}, {certificate.solver['name']}, "
                                    f"margin {certificate.solver['margin']:.2e}"}


def run_certification(case: str, n_followers: int, solver: str, *, cap_gb: float, timeout: float) -> dict:
    """One certification case in a fresh process; its measurements or the reason it stopped."""
    return run_isolated(_certify, (case, n_followers, solver), cap_gb=cap_gb, timeout=timeout)


def _scenario(n_followers: int, n_leaders: int):
    from sims.containment import ContainmentScenario, zhou2025_nonlinearity, zhou2025_uncertainty

    if n_followers == 8:
        from lmi_design.designs.containment_delay import ContainmentDelaySpec

        spec = ContainmentDelaySpec.from_dict(_zhou2025_config())
        x0 = np.asarray(spec.simulation.x0, dtype=float)
    else:
        spec = _spec(n_followers, n_leaders)
        x0 = np.random.default_rng(n_followers).uniform(-7.0, 7.0, (n_followers + n_leaders, 2))
    return ContainmentScenario(plant=spec.plant, G1=PRINTED_G1, G2=PRINTED_G2, x0=x0,
                               uncertainty=zhou2025_uncertainty, nonlinearity=zhou2025_nonlinearity)


def reference_solution(scenario, t_end: float, interval: float = 0.05):
    """DOP853 by the method of steps (module docstring); returns a function t ↦ z(t) on [0, t_end]."""
    from scipy.integrate import solve_ivp

    from sims.containment import containment_rhs

    rhs = containment_rhs(scenario, form="structured")
    initial = scenario.pack(scenario.x0, scenario.phi0)
    pieces = []

    def z_at(s: float) -> np.ndarray:
        if s <= 0.0:
            return initial
        return pieces[min(int(s / interval), len(pieces) - 1)](s)

    def f(t: float, z: np.ndarray) -> np.ndarray:
        return np.asarray(rhs(t, z, lambda tau: z_at(t - tau)), dtype=float)

    z = initial
    for j in range(int(round(t_end / interval))):
        solution = solve_ivp(f, (j * interval, (j + 1) * interval), z, method="DOP853", rtol=1e-12, atol=1e-12,
                             dense_output=True)
        if not solution.success:
            raise RuntimeError(f"reference failed on interval {j}: {solution.message}")
        pieces.append(solution.sol)
        z = solution.y[:, -1]
    return z_at


def run_simulation(n_followers: int, n_leaders: int, *, t_end: float = 30.0, dt: float = 0.01,
                   reference: bool = True) -> dict:
    from sims.containment import containment_rhs, simulate_containment
    from sims.engine import SimulationOptions, simulate

    scenario = _scenario(n_followers, n_leaders)
    plant = scenario.plant
    options = SimulationOptions(dt=dt, t_end=t_end)
    start = time.perf_counter()
    trajectory = simulate(containment_rhs(scenario), scenario.pack(scenario.x0, scenario.phi0), options=options,
                          tau_max=max(plant.tau1, plant.tau2))
    engine = time.perf_counter() - start
    start = time.perf_counter()
    simulate_containment(scenario, dt=dt, t_end=t_end)
    with_metrics = time.perf_counter() - start
    row = {"agents": plant.network.n_agents, "engine": engine, "with_metrics": with_metrics}
    if reference:
        start = time.perf_counter()
        z_at = reference_solution(scenario, t_end)
        row["reference"] = time.perf_counter() - start
        exact = np.array([z_at(float(t)) for t in trajectory.t])
        row["max_error"] = float(np.max(np.abs(np.asarray(trajectory.x) - exact)))
    return row


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="M = 8, 16 and 11, 110 agents only")
    parser.add_argument("--cap-gb", type=float, default=12.0, help="address-space cap per certification case")
    parser.add_argument("--timeout", type=float, default=900.0, help="seconds per certification case")
    parser.add_argument("--sizes", type=int, nargs="+", help="follower counts M (default 8 16 32 64)")
    parser.add_argument("--solvers", nargs="+", choices=SOLVERS, help="solvers (default: all)")
    parser.add_argument("--skip-certification", action="store_true")
    parser.add_argument("--skip-formulations", action="store_true")
    parser.add_argument("--team-sizes", type=int, nargs="+", help="Part 0 teams (default 8 64 256 1000)")
    parser.add_argument("--conservatism-sizes", type=int, nargs="+",
                        help="Part 0 graphs for the τ2 comparison (default 8 16; 32 takes hours with the full LMI)")
    parser.add_argument("--skip-simulation", action="store_true")
    args = parser.parse_args(argv)
    sizes = args.sizes or ((8, 16) if args.quick else (8, 16, 32, 64))
    solvers = args.solvers or SOLVERS
    if not args.skip_formulations:
        run_formulations(tuple(args.team_sizes or ((8, 64) if args.quick else (8, 64, 256, 1000))),
                         tuple(args.conservatism_sizes or ((8,) if args.quick else (8, 16))),
                         cap_gb=args.cap_gb, timeout=args.timeout)
    if not args.skip_certification:
        header = (f"{'case':<16}{'solver':<15}{'LMI':>6}{'total [s]':>10}{'solve [s]':>10}{'verify [s]':>11}"
                  f"{'peak RSS [MB]':>15}  status")
        print(header)
        print("-" * len(header))
        cases = [("paper design", 8, "auto")] + [(f"M = {m}", m, solver) for m in sizes for solver in solvers]
        for case, m, solver in cases:
            outcome = run_certification("paper design" if case == "paper design" else "fixed gains", m, solver,
                                        cap_gb=args.cap_gb, timeout=args.timeout)
            cell = lambda key, width, fmt=".2f": (f"{outcome[key]:{width}{fmt}}" if key in outcome  # noqa: E731
                                                  and outcome[key] == outcome[key] else f"{'-':>{width}}")
            status = outcome.get("error") or outcome.get("status", "")
            size = f"{outcome['size']:>6}" if "size" in outcome else f"{'-':>6}"
            print(f"{case:<16}{solver:<15}{size}{cell('total', 10)}{cell('solve', 10)}{cell('verify', 11)}"
                  f"{cell('peak_rss_mb', 15, '.0f')}  {status}", flush=True)
        print("total = build + solve + certificate + verification (design()); solve = the final solver call;\n"
              "verify = design-gains verify of the certificate, run once more alone; 'paper design' is the whole\n"
              "synthesis (all starts and iterations) of the README example\n")
    if not args.skip_simulation:
        header = f"{'agents':>7}{'engine [s]':>12}{'with metrics [s]':>18}{'reference [s]':>15}{'max error':>12}"
        print(header)
        print("-" * len(header))
        for followers, leaders in ((8, 3), (100, 10)) + (() if args.quick else ((1000, 20),)):
            row = run_simulation(followers, leaders)
            print(f"{row['agents']:>7}{row['engine']:>12.3f}{row['with_metrics']:>18.3f}{row['reference']:>15.1f}"
                  f"{row['max_error']:>12.2e}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
