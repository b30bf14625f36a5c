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
  delay system of state dimension n and order N;
* ``containment M`` (issue 20): the full containment-delay condition of a random M-follower team
  (benchmarks/containment_benchmark.py's graphs, ``blocks`` Lyapunov structure, a quarter of the printed
  gains): an LMI of 10·M·n rows whose coupling blocks are sparse (I ⊗ X + L ⊗ Y), and the scaled
  condition of the same team (one agent's LMI, docs/derivations/containment_scaled.md).

Besides the toolbox's solvers (``lmi_design.solve``), three libraries built for structured SDPs are
measured on the same coefficient data (``lmi_design.formulation.to_coefficients``: maximise the margin
t of every LMI, the trace normalisation as one linear constraint), each called directly here — they
are candidates, and the one module that calls a solver (lmi_design/solve.py) takes one only if it wins:

* ``sdpa``: SDPA through sdpa-python (``sdpap``; sparse block-diagonal data by design);
* ``clarabel-direct``: Clarabel's own API with PSD triangle cones (no cvxpy in between; Clarabel's
  chordal decomposition is on by default for sparse PSD cones in 0.11);
* ``chompack``: CHOMPACK's clique conversion of the sparse LMIs (Fukuda et al.), then CVXOPT conelp.

A library that is not installed is reported as such (``pip install sdpa-python chompack``).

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
CANDIDATES = ("sdpa", "clarabel-direct", "chompack")
PRINTED_G1, PRINTED_G2 = [[0.0194, 0.0383]], [[-0.0768], [0.3482]]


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


def _containment_conditions(followers: int, formulation: str):
    from containment_benchmark import _spec  # benchmarks/ is on sys.path
    from lmi_design.designs.containment_delay import formulation_for

    spec = _spec(followers, 3, formulation=formulation)
    G1, G2 = (0.25 * np.array(PRINTED_G1)).tolist(), (0.25 * np.array(PRINTED_G2)).tolist()
    return formulation_for(spec.plant, spec.options).lkf_conditions(G1, G2)


def _conditions(kind: str, size: int, order: int):
    if kind == "dense":
        return _dense_conditions(size)
    if kind == "LKF":
        return _lkf_conditions(size, order)
    return _containment_conditions(size, "scaled" if order else "full")


def _blocks(data):
    # each LMI as F0 + Σ_k x_k F_k ⪰ 0 in x = (y, t): negative conditions negated, −tI the margin
    for constant, stack, sense in zip(data.constants, data.coefficients, data.senses):
        sign = -1.0 if sense == "negative" else 1.0
        identity = np.eye(constant.shape[0])
        yield sign * constant, [sign * m for m in stack] + [-identity]


def _direct(data, library: str) -> tuple[str, float, float]:
    """(status, margin t, solver seconds) of ``library`` on the coefficient data."""
    import scipy.sparse as sp

    n_x = data.n_scalars + 1
    blocks = list(_blocks(data))
    if library == "clarabel-direct":
        import clarabel

        rows_A, rows_b, cones = [np.append(data.trace_row, 0.0)[None, :]], [np.array([data.trace_bound])], \
            [clarabel.NonnegativeConeT(1)]
        for F0, Fs in blocks:
            n = F0.shape[0]
            rows, cols = np.tril_indices(n)  # row-major lower = column-major upper: Clarabel's svec order
            scale = np.where(rows == cols, 1.0, np.sqrt(2.0))
            rows_A.append(-np.column_stack([F[cols, rows] * scale for F in Fs]))
            rows_b.append(F0[cols, rows] * scale)
            cones.append(clarabel.PSDTriangleConeT(n))
        A = sp.csc_matrix(np.vstack(rows_A))
        q = np.zeros(n_x)
        q[-1] = -1.0
        settings = clarabel.DefaultSettings()
        settings.verbose = False
        start = time.perf_counter()
        solution = clarabel.DefaultSolver(sp.csc_matrix((n_x, n_x)), q, A, np.concatenate(rows_b), cones,
                                          settings).solve()
        return str(solution.status), float(np.asarray(solution.x)[-1]), time.perf_counter() - start
    if library == "sdpa":
        import sdpap

        # min cᵀx, A x − b ∈ J (J: one LP row, then the SDP blocks as full vec), x free
        rows_A = [np.append(-data.trace_row, 0.0)[None, :]]
        rows_b = [np.array([-data.trace_bound])]
        for F0, Fs in blocks:
            rows_A.append(np.column_stack([F.reshape(-1, order="F") for F in Fs]))
            rows_b.append(-F0.reshape(-1, order="F"))
        c = np.zeros(n_x)
        c[-1] = -1.0
        K = sdpap.SymCone(f=n_x)
        J = sdpap.SymCone(l=1, s=tuple(F0.shape[0] for F0, _ in blocks))
        start = time.perf_counter()
        x, _, info, _, _ = sdpap.solve(sp.csc_matrix(np.vstack(rows_A)), sp.csc_matrix(np.concatenate(rows_b)[:, None]),
                                       sp.csc_matrix(c[:, None]), K, J, {"print": "no"})
        return str(info.get("phasevalue")), float(np.asarray(x.todense()).ravel()[-1]), time.perf_counter() - start
    import chompack
    import cvxopt
    from cvxopt import solvers

    # cvxopt conelp: G x + s = h, s ∈ K; s = F(x) ⇒ G = −[vec F_k], h = vec F0
    # 1×1 blocks are linear inequalities (CHOMPACK's clique conversion wants matrices of size ≥ 2)
    scalars = [(F0, Fs) for F0, Fs in blocks if F0.shape[0] == 1]
    matrices = [(F0, Fs) for F0, Fs in blocks if F0.shape[0] > 1]
    G_rows, h_rows = [np.append(data.trace_row, 0.0)[None, :]], [np.array([data.trace_bound])]
    for F0, Fs in scalars + matrices:
        G_rows.append(-np.column_stack([F.reshape(-1, order="F") for F in Fs]))
        h_rows.append(F0.reshape(-1, order="F"))
    G = sp.coo_matrix(np.vstack(G_rows))
    c = np.zeros(n_x)
    c[-1] = -1.0
    dims = {"l": 1 + len(scalars), "q": [], "s": [F0.shape[0] for F0, _ in matrices]}
    problem = (cvxopt.matrix(c), cvxopt.spmatrix(G.data.tolist(), G.row.tolist(), G.col.tolist(), G.shape),
               cvxopt.matrix(np.concatenate(h_rows)), dims)
    start = time.perf_counter()
    converted, _, _ = chompack.convert_conelp(*problem)
    solvers.options["show_progress"] = False
    result = solvers.conelp(*converted)
    return str(result["status"]), float(-result["primal objective"]), time.perf_counter() - start


def _solve_case(kind: str, size: int, order: int, solver: str) -> dict:
    from lmi_design.formulation import to_coefficients
    from lmi_design.solve import solve_conditions

    conditions = _conditions(kind, size, order)
    if solver in CANDIDATES:
        start = time.perf_counter()
        try:
            status, margin, seconds = _direct(to_coefficients(conditions), solver)
        except ImportError as exc:
            return {"error": f"not installed ({exc.name})"}
        return {"time": time.perf_counter() - start, "solver_time": seconds, "status": status, "margin": margin}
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
    parser.add_argument("--only", choices=("dense", "LKF", "containment"), help="one family of problems")
    args = parser.parse_args(argv)
    cases = [("dense", 50, 0), ("dense", 100, 0), ("LKF", 2, 3), ("LKF", 10, 2), ("containment", 8, 0),
             ("containment", 8, 1)]
    if not args.quick:
        cases += [("dense", 200, 0), ("dense", 400, 0), ("LKF", 20, 2), ("containment", 16, 0),
                  ("containment", 1000, 1)]
    if args.only:
        cases = [case for case in cases if case[0] == args.only]
    rows = []
    header = f"{'problem':<24}{'solver':<17}{'solve [s]':>10}{'total [s]':>10}{'peak RSS [MB]':>15}  status"
    print(header)
    print("-" * len(header))
    for kind, size, order in cases:
        label = {"dense": f"dense-LMI {size}", "LKF": f"LKF n={size} N={order}",
                 "containment": f"contain. M={size} {'scaled' if order else 'full'}"}[kind]
        for solver in SOLVERS + CANDIDATES:
            outcome = run_one(kind, size, order, solver, cap_gb=args.cap_gb, timeout=args.timeout)
            rows.append({"problem": label, "solver": solver, **outcome})
            shown_time = f"{outcome['time']:.3f}" if "time" in outcome else "-"
            shown_solve = f"{outcome['solver_time']:.3f}" if "solver_time" in outcome else "-"
            shown_mem = f"{outcome['peak_rss_mb']:.0f}" if "peak_rss_mb" in outcome else "-"
            status = outcome.get("error") or f"{outcome['status']}, margin {outcome['margin']:.2e}"
            print(f"{label:<24}{solver:<17}{shown_solve:>10}{shown_time:>10}{shown_mem:>15}  {status}", flush=True)
    if args.json:
        print(json.dumps(rows, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
