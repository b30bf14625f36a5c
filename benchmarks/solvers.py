"""Solver comparison: time and peak memory, side by side in one run.

Two families of problems, each solved by every solver in its own subprocess
(so peak memory is that solver's alone, read from ``ru_maxrss``) under an
address-space cap, so a solver that would exhaust the machine is stopped and
reported instead of taking the run down:

* ``dense-LMI n``: one dense n×n LMI ``C + Σ_k y_k M_k ⪯ −t I`` in 10 scalar
  variables (plus ``y_k ≥ t``), feasible by construction;
``solve`` is the solver call alone, ``total`` adds building the formulation
from the exact conditions and the float64 residual check.

* ``LKF n×N``: the Bessel–Legendre LKF conditions of a random stable
  delay system of state dimension n and order N.

Usage::

    python benchmarks/solvers.py            # full table (a few minutes)
    python benchmarks/solvers.py --quick    # small sizes only

The table printed is the one quoted in the README ("Solvers").
"""

from __future__ import annotations

import argparse
import json
import sys
import time

import numpy as np
from _isolated import run_isolated  # benchmarks/ is the script's folder, hence on sys.path

SOLVERS = ("cvxopt-direct", "clarabel", "scs", "cvxopt")


def _dense_conditions(size: int, n_vars: int = 10, seed: int = 0):
    from lmi_design.conditions import ConditionSet, MatrixCondition, Term, Variable

    rng = np.random.default_rng(seed)
    coefficients = []
    for _ in range(n_vars):
        # Dyadic entries (multiples of 2⁻¹⁰) keep the exact rationals small.
        sample = np.round(rng.standard_normal((size, size)) * 1024) / 1024
        coefficients.append((sample + sample.T) / 2)
    y_star = rng.uniform(0.5, 1.0, n_vars)
    constant = -sum(y * m for y, m in zip(y_star, coefficients)) - np.eye(size)
    constant = np.round(constant * 1024) / 1024
    constant = (constant + constant.T) / 2
    identity = np.eye(size)
    terms = [Term(None, constant / 2, identity, hermitian=True)]
    variables = []
    conditions = []
    for k, matrix in enumerate(coefficients):
        name = f"y{k}"
        variables.append(Variable(name, 1, 1, "scalar"))
        terms.append(Term(name, matrix / 2, identity, hermitian=True))
        conditions.append(MatrixCondition(f"{name}>0", 1, (Term(name, [[1]], [[1]]),), "positive"))
    conditions.append(MatrixCondition("LMI", size, tuple(terms), "negative"))
    return ConditionSet(tuple(variables), tuple(conditions))


def _lkf_conditions(n: int, order: int, seed: int = 0):
    from lmi_design.lkf import DelaySystem, LKFChoice, build_lkf_conditions

    rng = np.random.default_rng(seed)
    A0 = -2.0 * np.eye(n) + 0.3 * rng.standard_normal((n, n))
    A1 = 0.3 * rng.standard_normal((n, n))
    return build_lkf_conditions(DelaySystem(A0, (A1,), (0.3,)), LKFChoice("bessel-legendre", order=order))


def _solve_case(kind: str, size: int, order: int, solver: str) -> dict:
    from lmi_design.solve import solve_conditions

    conditions = _dense_conditions(size) if kind == "dense" else _lkf_conditions(size, order)
    start = time.perf_counter()
    result = solve_conditions(conditions, solver=solver)
    elapsed = time.perf_counter() - start
    return {"time": elapsed, "solver_time": result.solve_time, "status": result.status.value, "margin": result.margin,
            "worst_residual": max(result.residuals.values()) if result.residuals else None}


def run_one(kind: str, size: int, order: int, solver: str, *, cap_gb: float, timeout: float) -> dict:
    """Solve one problem in a fresh process and return its measurements."""
    return run_isolated(_solve_case, (kind, size, order, solver), cap_gb=cap_gb, timeout=timeout)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="small sizes only")
    parser.add_argument("--cap-gb", type=float, default=8.0, help="address-space cap per solve")
    parser.add_argument("--timeout", type=float, default=300.0)
    parser.add_argument("--json", action="store_true")
    args = parser.parse_args(argv)
    cases = [("dense", 50, 0), ("dense", 100, 0), ("LKF", 2, 3), ("LKF", 10, 2)]
    if not args.quick:
        cases += [("dense", 200, 0), ("dense", 400, 0), ("LKF", 20, 2)]
    rows = []
    header = f"{'problem':<16}{'solver':<15}{'solve [s]':>10}{'total [s]':>10}{'peak RSS [MB]':>15}  status"
    print(header)
    print("-" * len(header))
    for kind, size, order in cases:
        label = f"dense-LMI {size}" if kind == "dense" else f"LKF n={size} N={order}"
        for solver in SOLVERS:
            outcome = run_one(kind, size, order, solver, cap_gb=args.cap_gb, timeout=args.timeout)
            rows.append({"problem": label, "solver": solver, **outcome})
            shown_time = f"{outcome['time']:.3f}" if "time" in outcome else "-"
            shown_solve = f"{outcome['solver_time']:.3f}" if "solver_time" in outcome else "-"
            shown_mem = f"{outcome['peak_rss_mb']:.0f}" if "peak_rss_mb" in outcome else "-"
            status = outcome.get("error") or f"{outcome['status']}, margin {outcome['margin']:.2e}"
            print(f"{label:<16}{solver:<15}{shown_solve:>10}{shown_time:>10}{shown_mem:>15}  {status}", flush=True)
    if args.json:
        print(json.dumps(rows, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
