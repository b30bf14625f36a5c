"""The exact tier: today's Bareiss elimination (gmpy2) against python-flint, side by side in one run.

Sylvester's test on an integer symmetric positive definite matrix K (n = 50 … 200, entries of about
40 bits, what a scaled certificate's float64 matrices become): ``leading_minors_positive`` (the
toolbox's fraction-free Bareiss elimination, GMP integers through gmpy2) next to FLINT's
``fmpz_mat.charpoly`` (C), with K ≻ 0 read from the characteristic polynomial — a real symmetric
matrix is positive definite iff the coefficients of det(λI − K) alternate strictly in sign (all its
roots are real, so Descartes' rule counts them exactly). Both answers must agree; the ratio is
Bareiss / FLINT in the same process. python-flint is not a dependency of the toolbox: the script says
so and stops if it is missing (``pip install python-flint``).

Usage: ``python benchmarks/exact_tier.py [--sizes 50 100 150 200]``.
"""

from __future__ import annotations

import argparse
import sys
import time

import numpy as np


def _spd(n: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    A = rng.integers(-2**20, 2**20, (n, n))
    K = A @ A.T // 4 + np.eye(n, dtype=np.int64) * 2**40
    return np.array([[int(x) for x in row] for row in K], dtype=object)


def _flint_positive(K: np.ndarray) -> bool:
    import flint

    coefficients = flint.fmpz_mat(K.tolist()).charpoly().coeffs()  # c_0 … c_n, monic
    n = len(coefficients) - 1
    return all((c > 0) if (n - i) % 2 == 0 else (c < 0) for i, c in enumerate(coefficients))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=[50, 100, 150, 200])
    args = parser.parse_args(argv)
    try:
        import flint  # noqa: F401
    except ImportError:
        print("python-flint is not installed (pip install python-flint): nothing to compare")
        return 0
    from lmi_design._exact_ldl import leading_minors_positive

    header = f"{'n':>5}{'Bareiss gmpy2 [s]':>19}{'FLINT charpoly [s]':>20}{'ratio':>8}  agree"
    print(header)
    print("-" * len(header))
    for n in args.sizes:
        K = _spd(n, seed=n)
        start = time.perf_counter()
        bareiss = leading_minors_positive(K, work_budget=float("inf")).failed_order is None
        t_bareiss = time.perf_counter() - start
        start = time.perf_counter()
        flint_answer = _flint_positive(K)
        t_flint = time.perf_counter() - start
        print(f"{n:>5}{t_bareiss:>19.3f}{t_flint:>20.3f}{t_bareiss / t_flint:>8.1f}  {bareiss == flint_answer}",
              flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
