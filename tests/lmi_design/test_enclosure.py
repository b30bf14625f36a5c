"""The float64 enclosure of a condition (evaluate_enclosure) and the tier rump-cholesky-enclosure.

* the exact matrix (evaluate_exact, Fractions) lies in M_float ± Δ entrywise, for random rational
  factors and scales, ill-scaled values (1e-8..1e8) and heavy cancellation;
* a matrix whose exact λmax is +1e-12 is never VERIFIED by the enclosure tier (and the exact path refutes it);
* the enclosure refutes only what is false for every matrix of the enclosure, the exact one included:
  its witness is re-checked against the exact matrix.
"""

from fractions import Fraction

import numpy as np
import pytest

from lmi_design.conditions import ConditionSet, MatrixCondition, Term, Variable, evaluate_enclosure, evaluate_exact
from lmi_design.definiteness import (
    Verdict,
    prove_negative_definite,
    prove_negative_definite_enclosure,
    prove_positive_definite_enclosure,
)
from stability.errors import MatrixValidationError

DENOMINATORS = (1, 2, 3, 5, 7, 10, 1024, 3**20)


def _rational(rng: np.random.Generator, shape: tuple[int, int], density: float = 0.7) -> np.ndarray:
    out = np.empty(shape, dtype=object)
    for index in np.ndindex(shape):
        if rng.random() > density:
            out[index] = Fraction(0)
        else:
            out[index] = Fraction(int(rng.integers(-50, 51)), int(rng.choice(DENOMINATORS)))
    return out


def _value(rng: np.random.Generator, variable: Variable, log_range: float) -> np.ndarray:
    shape = (variable.rows, variable.cols)
    mags = 10.0 ** rng.uniform(-log_range, log_range, shape)
    value = rng.choice([-1.0, 1.0], shape) * mags * rng.standard_normal(shape)
    if variable.kind == "symmetric":
        value = np.triu(value) + np.triu(value, 1).T
    return value


def _random_condition(rng: np.random.Generator, size: int, n_terms: int) -> tuple[MatrixCondition, list[Variable]]:
    variables = [Variable("P", 3, 3, "symmetric"), Variable("G", 2, 3, "full"), Variable("s", 1, 1, "scalar")]
    terms = []
    for _ in range(n_terms):
        kind = int(rng.integers(0, 4))
        scale = rng.choice([Fraction(1), Fraction(-1), Fraction(int(rng.integers(-9, 10)) or 1, 7), Fraction(3, 1 << 60)])
        if kind == 0:
            L = _rational(rng, (size, 3))
            terms.append(Term("P", L, L, hermitian=False, scale=scale))
        elif kind == 1:
            terms.append(Term("P", _rational(rng, (size, 3)), _rational(rng, (size, 3)), hermitian=True, scale=scale))
        elif kind == 2:
            terms.append(Term("G", _rational(rng, (size, 2)), _rational(rng, (size, 3)), hermitian=True, scale=scale))
        else:
            L = _rational(rng, (size, 2))
            terms.append(Term("s" if rng.random() < 0.7 else None, L, L, scale=scale))
    condition = MatrixCondition("random", size, tuple(terms), "negative")
    ConditionSet(tuple(variables), (condition,))  # structural checks
    return condition, variables


def _assert_inside(condition: MatrixCondition, values: dict) -> tuple[np.ndarray, np.ndarray]:
    M, Delta = evaluate_enclosure(condition, values)
    exact = evaluate_exact(condition, values)
    assert M.dtype == np.float64 and Delta.dtype == np.float64
    assert np.all(np.isfinite(Delta)) and np.all(Delta >= 0)
    n = condition.size
    for i in range(n):
        for j in range(n):
            err = abs(exact[i, j] - Fraction(float(M[i, j])))
            assert err <= Fraction(float(Delta[i, j])), (i, j, float(err), Delta[i, j])
    return M, Delta


@pytest.mark.parametrize("seed", range(12))
@pytest.mark.parametrize("log_range", [0.0, 8.0])
def test_exact_matrix_lies_in_the_enclosure(seed: int, log_range: float) -> None:
    rng = np.random.default_rng(seed)
    condition, variables = _random_condition(rng, size=int(rng.integers(1, 7)), n_terms=int(rng.integers(1, 12)))
    values = {v.name: _value(rng, v, log_range) for v in variables}
    _assert_inside(condition, values)


@pytest.mark.parametrize("seed", range(6))
def test_enclosure_under_heavy_cancellation(seed: int) -> None:
    """A big term, its exact negative split into pieces, and a tiny remainder: M_exact is tiny."""
    rng = np.random.default_rng(100 + seed)
    size = 4
    variables = [Variable("P", 3, 3, "symmetric"), Variable("s", 1, 1, "scalar")]
    L = _rational(rng, (size, 3), density=1.0)
    terms = [Term("P", L, L, scale=Fraction(1))]
    terms += [Term("P", L, L, scale=Fraction(-1, 3)) for _ in range(3)]
    tiny = _rational(rng, (size, 2), density=1.0)
    terms.append(Term("s", tiny, tiny, scale=Fraction(1, 10**12)))
    condition = MatrixCondition("cancel", size, tuple(terms), "negative")
    values = {"P": _value(rng, variables[0], 8.0), "s": np.array([[1e-8]])}
    M, Delta = _assert_inside(condition, values)
    assert float(np.max(Delta)) > 0.0


def test_enclosure_is_tight_enough_for_a_plain_definite_condition() -> None:
    L = np.array([[Fraction(1, 3), 0], [0, Fraction(2, 7)]], dtype=object)
    condition = MatrixCondition("P>0", 2, (Term("P", L, L),), "positive")
    M, Delta = evaluate_enclosure(condition, {"P": np.array([[2.0, 0.1], [0.1, 1.0]])})
    assert float(np.max(Delta)) < 1e-14
    assert prove_positive_definite_enclosure(M, Delta).tier == "rump-cholesky-enclosure"
    assert prove_positive_definite_enclosure(M, Delta).verdict is Verdict.VERIFIED


def _orthogonal_rational(n: int) -> np.ndarray:
    """An exactly orthogonal rational matrix (a product of 3-4-5 Givens rotations), not float-exact."""
    Q = np.empty((n, n), dtype=object)
    for i in range(n):
        for j in range(n):
            Q[i, j] = Fraction(int(i == j))
    c, s = Fraction(3, 5), Fraction(4, 5)
    for k in range(n - 1):
        G = np.empty((n, n), dtype=object)
        for i in range(n):
            for j in range(n):
                G[i, j] = Fraction(int(i == j))
        G[k, k], G[k, k + 1], G[k + 1, k], G[k + 1, k + 1] = c, -s, s, c
        Q = Q.dot(G)
    return Q


@pytest.mark.parametrize("n", [2, 5, 8])
def test_a_tiny_positive_eigenvalue_is_never_verified(n: int) -> None:
    """M_exact = Q diag(−1, …, −1, +1e−12) Qᵀ with Q exactly orthogonal: λmax(M_exact) = +1e−12 exactly."""
    Q = _orthogonal_rational(n)
    lam = np.diag([-1.0] * (n - 1) + [1e-12])
    condition = MatrixCondition("Phi", n, (Term("Lam", Q, Q),), "negative")
    values = {"Lam": lam}
    M, Delta = _assert_inside(condition, values)
    proof = prove_negative_definite_enclosure(M, Delta)
    assert proof.verdict is not Verdict.VERIFIED
    if proof.verdict is Verdict.REFUTED:  # 1e-12 is far above this enclosure's width: refuted, rightly
        exact, v = evaluate_exact(condition, values), [Fraction(x) for x in proof.witness]
        assert sum(v[i] * exact[i, j] * v[j] for i in range(n) for j in range(n)) >= 0
    # ... also with no radius at all (the float matrix itself is the claim's counterexample)
    assert prove_negative_definite_enclosure(M, np.zeros_like(M)).verdict is not Verdict.VERIFIED
    assert prove_negative_definite(evaluate_exact(condition, values)).verdict is Verdict.REFUTED


def test_the_enclosure_refutes_only_what_the_radius_cannot_save() -> None:
    M = np.diag([-1.0, 1.0])
    refuted = prove_negative_definite_enclosure(M, np.full((2, 2), 1e-3))
    assert refuted.verdict is Verdict.REFUTED and refuted.tier == "enclosure-witness"
    witness = np.array(refuted.witness)
    assert abs(witness[1]) > 0.99  # the eigenvector of +1
    # a radius that could make M negative definite (or unknown) refutes nothing
    for Delta in (np.full((2, 2), 1.5), np.full((2, 2), np.inf)):
        assert prove_negative_definite_enclosure(M, Delta).verdict is Verdict.INCONCLUSIVE


def test_enclosure_witnesses_hold_for_the_exact_matrix() -> None:
    """Random conditions evaluated in float64 with their bound: every enclosure refutation is an exact one."""
    rng = np.random.default_rng(31)
    refuted = 0
    for trial in range(40):
        n = int(rng.integers(2, 7))
        condition = MatrixCondition("Phi", n, (Term("X", _rational(rng, (n, n)), _rational(rng, (n, n)), hermitian=True),),
                                    "negative")
        values = {"X": rng.standard_normal((n, n)) * 10.0 ** rng.uniform(-3, 3)}
        M, Delta = _assert_inside(condition, values)
        proof = prove_negative_definite_enclosure(M, Delta)
        if proof.verdict is Verdict.REFUTED:
            refuted += 1
            exact = evaluate_exact(condition, values)
            v = [Fraction(x) for x in proof.witness]
            assert sum(v[i] * exact[i, j] * v[j] for i in range(n) for j in range(n)) >= 0
            assert prove_negative_definite(exact).verdict is Verdict.REFUTED
    assert refuted > 10  # He(L X Rᵀ) with random X is mostly indefinite


def test_the_radius_is_respected() -> None:
    M = np.array([[-1.0, 0.0], [0.0, -1.0]])
    assert prove_negative_definite_enclosure(M, np.full((2, 2), 0.4)).verdict is Verdict.VERIFIED
    # M + [[0, 0.5], [0.5, 0]]·(1.0) has eigenvalue 0: a radius of 1 on the off-diagonal must not verify
    Delta = np.array([[0.0, 1.0], [1.0, 0.0]])
    assert prove_negative_definite_enclosure(M, Delta).verdict is Verdict.INCONCLUSIVE
    assert prove_negative_definite_enclosure(M, np.full((2, 2), 0.4), margin=0.5).verdict is Verdict.INCONCLUSIVE


def test_only_the_upper_triangle_is_read() -> None:
    M = np.array([[-1.0, 0.25], [np.inf, -1.0]])
    Delta = np.array([[0.0, 0.0], [5.0, 0.0]])
    assert prove_negative_definite_enclosure(M, Delta).verdict is Verdict.VERIFIED


def test_bad_enclosure_input_is_rejected() -> None:
    with pytest.raises(MatrixValidationError):
        prove_negative_definite_enclosure(np.eye(2), -np.ones((2, 2)))
    with pytest.raises(MatrixValidationError):
        prove_negative_definite_enclosure(np.eye(2), np.ones((3, 3)))
    with pytest.raises(MatrixValidationError):
        prove_negative_definite_enclosure(np.eye(2).astype(object), np.ones((2, 2)))
