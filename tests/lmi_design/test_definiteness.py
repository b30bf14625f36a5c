"""Adversarial tests of :mod:`lmi_design.definiteness`.

The ground truth is always computed independently of the module under test:
sympy's exact determinants of leading principal minors (Sylvester's
criterion) on the exact rational value of the input, and plain Fraction
arithmetic for witnesses.  The invariant checked everywhere:

    VERIFIED  ⇒ the claim is true,
    REFUTED   ⇒ the claim is false, and a vector witness passes exactly.
"""

from __future__ import annotations

import math
import time
from fractions import Fraction

import numpy as np
import pytest
import scipy.linalg
import sympy
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from lmi_design import _exact_ldl, _rational, _verified_cholesky
from lmi_design._target import Target
from lmi_design.definiteness import (
    DefinitenessProof,
    Verdict,
    prove_negative_definite,
    prove_positive_definite,
    validate_matrix,
)
from stability.errors import MatrixValidationError, SpecError

# --------------------------------------------------------------------------
# Independent ground truth
# --------------------------------------------------------------------------


def exact_rows(M: np.ndarray) -> list[list[Fraction]]:
    """The exact rational value of a float64 or rational matrix."""
    if M.dtype == object:
        return [[Fraction(x) for x in row] for row in M]
    return [[Fraction(float(x)) for x in row] for row in M]


def sympy_positive_definite(rows: list[list[Fraction]]) -> bool:
    """Sylvester's criterion with sympy's exact determinants."""
    n = len(rows)
    A = sympy.Matrix(n, n, lambda i, j: sympy.Rational(rows[i][j].numerator, rows[i][j].denominator))
    return all(A[:k, :k].det(method="bareiss") > 0 for k in range(1, n + 1))


def truly_negative_definite(M: np.ndarray, margin: Fraction | float = 0) -> bool:
    """Is M + margin·I ≺ 0, exactly?"""
    m = Fraction(margin)
    rows = exact_rows(M)
    n = len(rows)
    A = [[-rows[i][j] - (m if i == j else 0) for j in range(n)] for i in range(n)]
    return sympy_positive_definite(A)


def truly_positive_definite(M: np.ndarray, margin: Fraction | float = 0) -> bool:
    m = Fraction(margin)
    rows = exact_rows(M)
    n = len(rows)
    A = [[rows[i][j] - (m if i == j else 0) for j in range(n)] for i in range(n)]
    return sympy_positive_definite(A)


def quad(M: np.ndarray, v: tuple[float, ...], shift: Fraction) -> Fraction:
    """Exact vᵀ(M + shift·I)v."""
    rows = exact_rows(M)
    x = [Fraction(t) for t in v]
    n = len(x)
    return sum(
        (x[i] * (rows[i][j] + (shift if i == j else 0)) * x[j] for i in range(n) for j in range(n)),
        Fraction(0),
    )


def check_negative(M: np.ndarray, proof: DefinitenessProof, margin: Fraction | float = 0) -> bool:
    """Assert the proof is consistent with the exact truth; return the truth."""
    truth = truly_negative_definite(M, margin)
    if proof.verdict is Verdict.VERIFIED:
        assert truth, f"false VERIFIED: {proof}"
        assert proof.margin_proved is not None and Fraction(proof.margin_proved) <= Fraction(margin)
    elif proof.verdict is Verdict.REFUTED:
        assert not truth, f"false REFUTED: {proof}"
        if isinstance(proof.witness, tuple):
            assert any(t != 0 for t in proof.witness)
            assert quad(M, proof.witness, Fraction(margin)) >= 0
        else:
            assert isinstance(proof.witness, int) and 1 <= proof.witness <= M.shape[0]
    return truth


def check_positive(M: np.ndarray, proof: DefinitenessProof, margin: Fraction | float = 0) -> bool:
    truth = truly_positive_definite(M, margin)
    if proof.verdict is Verdict.VERIFIED:
        assert truth, f"false VERIFIED: {proof}"
    elif proof.verdict is Verdict.REFUTED:
        assert not truth, f"false REFUTED: {proof}"
        if isinstance(proof.witness, tuple):
            assert quad(M, proof.witness, -Fraction(margin)) <= 0
    return truth


# --------------------------------------------------------------------------
# Exact constructions with known eigenvalues
# --------------------------------------------------------------------------


def rational_orthogonal(n: int, seed: int) -> sympy.Matrix:
    """Cayley transform Q = (I − S)(I + S)⁻¹ of a rational skew matrix:
    exactly orthogonal with rational entries."""
    rng = np.random.default_rng(seed)
    S = sympy.zeros(n, n)
    for i in range(n):
        for j in range(i + 1, n):
            # 0 < |a| < 1, so that Q is far from a signed permutation
            num = int(rng.choice([-3, -2, -1, 1, 2, 3]))
            a = sympy.Rational(num, int(rng.choice([4, 5, 7])))
            S[i, j], S[j, i] = a, -a
    eye = sympy.eye(n)
    Q = (eye - S) * (eye + S).inv()
    assert Q * Q.T == eye
    return Q


def with_eigenvalues(eigs: list[Fraction], seed: int = 0) -> np.ndarray:
    """Exact rational symmetric matrix Q·diag(eigs)·Qᵀ (object array)."""
    n = len(eigs)
    Q = rational_orthogonal(n, seed)
    D = sympy.diag(*[sympy.Rational(e.numerator, e.denominator) for e in eigs])
    A = Q * D * Q.T
    out = np.empty((n, n), dtype=object)
    for i in range(n):
        for j in range(n):
            r = sympy.Rational(A[i, j])
            out[i, j] = Fraction(int(r.p), int(r.q))
    return out


def to_float(M: np.ndarray) -> np.ndarray:
    """Nearest float64 of a rational matrix (stays exactly symmetric)."""
    return np.array([[float(x) for x in row] for row in M], dtype=np.float64)


def block_diag_object(blocks: list[np.ndarray]) -> np.ndarray:
    n = sum(b.shape[0] for b in blocks)
    out = np.empty((n, n), dtype=object)
    out[:, :] = 0
    k = 0
    for b in blocks:
        m = b.shape[0]
        out[k : k + m, k : k + m] = b
        k += m
    return out


# --------------------------------------------------------------------------
# Validation
# --------------------------------------------------------------------------


@pytest.mark.parametrize("bad", [np.nan, np.inf, -np.inf])
@pytest.mark.parametrize("where", [(0, 2), (2, 0), (1, 1)], ids=["upper", "lower", "diag"])
def test_non_finite_anywhere_is_rejected(bad: float, where: tuple[int, int]) -> None:
    M = -np.eye(3)
    M[where] = bad
    for f in (validate_matrix, prove_negative_definite, prove_positive_definite):
        with pytest.raises(MatrixValidationError, match="finite"):
            f(M)


def test_lapack_really_ignores_one_triangle() -> None:
    """Why the check above matters: eigvalsh reads the lower triangle and
    scipy's cholesky the upper one, so a NaN in the other is invisible."""
    M = -np.eye(3)
    M[0, 2] = np.nan  # upper only
    assert np.all(np.isfinite(np.linalg.eigvalsh(M)))
    M = np.eye(3)
    M[2, 0] = np.nan  # lower only
    assert np.all(np.isfinite(scipy.linalg.cholesky(M, check_finite=False)))


def test_one_ulp_asymmetry_is_rejected() -> None:
    M = np.array([[-1.0, 0.1, 0.0], [0.1, -1.0, 0.0], [0.0, 0.0, -1.0]])
    M[1, 0] = np.nextafter(0.1, 1.0)
    with pytest.raises(MatrixValidationError) as info:
        prove_negative_definite(M)
    assert str(info.value) == (
        "expected exact symmetry, M[0,1]=0.1 but M[1,0]=0.10000000000000002"
    )
    R = np.array([[Fraction(-1), Fraction(1, 3)], [Fraction(1, 3) + Fraction(1, 10**30), -1]], dtype=object)
    with pytest.raises(MatrixValidationError, match="exact symmetry"):
        validate_matrix(R)


@pytest.mark.parametrize(
    "bad, fragment",
    [
        (np.zeros((0, 0)), "non-empty"),
        (np.zeros((2, 3)), "expected a square matrix, got shape (2, 3)"),
        (np.zeros(3), "2-D"),
        (np.zeros((2, 2, 2)), "2-D"),
        (-np.eye(2, dtype=np.float32), "got float32"),
        (-np.eye(2, dtype=np.float16), "got float16"),
        (-np.eye(2, dtype=np.int64), "got int64"),
        (-np.eye(2, dtype=np.complex128), "got complex128"),
        (np.eye(2, dtype=bool), "got bool"),
        ([[-1.0, 0.0], [0.0, -1.0]], "numpy.ndarray"),
        (np.array([[-1.0, 0], [0, -1]], dtype=object), "got float"),
        (np.array([[True, 0], [0, -1]], dtype=object), "got bool"),
        (np.ma.masked_array(-np.eye(2)), "masked"),
    ],
)
def test_bad_inputs_are_rejected(bad: object, fragment: str) -> None:
    with pytest.raises(MatrixValidationError) as info:
        prove_negative_definite(bad)  # type: ignore[arg-type]
    assert fragment in str(info.value)
    assert "expected" in str(info.value)


def test_accepted_inputs_and_private_copy() -> None:
    M = -np.eye(2)
    V = validate_matrix(M)
    M[0, 0] = 5.0
    assert V[0, 0] == -1.0
    R = np.array([[np.int64(-2), 1], [1, Fraction(-3, 2)]], dtype=object)
    V = validate_matrix(R)
    assert type(V[0, 0]) is int
    assert prove_negative_definite(R).verdict is Verdict.VERIFIED
    big_endian = (-np.eye(2)).astype(">f8")
    assert prove_negative_definite(big_endian).verdict is Verdict.VERIFIED


@pytest.mark.parametrize("margin", [-1.0, math.nan, math.inf, True, "0.1", None, Fraction(-1, 3)])
def test_bad_margin(margin: object) -> None:
    with pytest.raises(SpecError, match="margin"):
        prove_negative_definite(-np.eye(2), margin=margin)  # type: ignore[arg-type]


@pytest.mark.parametrize("size", [-1, 1.5, True, "3"])
def test_bad_exact_max_size(size: object) -> None:
    with pytest.raises(SpecError, match="exact_max_size"):
        prove_negative_definite(-np.eye(2), exact_max_size=size)  # type: ignore[arg-type]


# --------------------------------------------------------------------------
# Tiny eigenvalues on both sides of zero
# --------------------------------------------------------------------------

TINY_POSITIVE = [Fraction(1, 10**12), Fraction(1, 2**60)]


@pytest.mark.parametrize("delta", TINY_POSITIVE, ids=["1e-12", "2^-60"])
@pytest.mark.parametrize("n, seed", [(2, 0), (3, 1), (5, 2)])
@pytest.mark.parametrize("exact_max_size", [150, 0])
def test_tiny_positive_eigenvalue_never_verifies(
    delta: Fraction, n: int, seed: int, exact_max_size: int
) -> None:
    eigs = [Fraction(-1 - k) for k in range(n - 1)] + [delta]
    M = with_eigenvalues(eigs, seed)
    assert not truly_negative_definite(M)
    p = prove_negative_definite(M, exact_max_size=exact_max_size)
    assert p.verdict is not Verdict.VERIFIED
    check_negative(M, p)
    if exact_max_size:
        assert p.verdict is Verdict.REFUTED
    # Its float64 rounding: whatever its exact truth, the proof must agree.
    Mf = to_float(M)
    check_negative(Mf, prove_negative_definite(Mf, exact_max_size=exact_max_size))


def test_simple_two_by_two_with_known_tiny_eigenvalue() -> None:
    # [[−1, 1], [1, −1 + δ]] has λmax = δ/2 + O(δ²) > 0 exactly (det = −δ < 0).
    for delta in (Fraction(1, 10**12), Fraction(1, 2**60)):
        M = np.array([[-1, 1], [1, -1 + delta]], dtype=object)
        p = prove_negative_definite(M)
        assert p.verdict is Verdict.REFUTED
        check_negative(M, p)


@pytest.mark.parametrize("n, seed", [(2, 0), (3, 1), (5, 2)])
@pytest.mark.parametrize("exact_max_size", [150, 0])
def test_tiny_negative_eigenvalue_is_never_refuted(n: int, seed: int, exact_max_size: int) -> None:
    eigs = [Fraction(-1 - k) for k in range(n - 1)] + [Fraction(-1, 10**12)]
    M = with_eigenvalues(eigs, seed)
    p = prove_negative_definite(M, exact_max_size=exact_max_size)
    assert p.verdict in (Verdict.VERIFIED, Verdict.INCONCLUSIVE)
    check_negative(M, p)
    if exact_max_size:
        assert p.verdict is Verdict.VERIFIED


def test_inconclusive_message_has_the_numbers() -> None:
    M = with_eigenvalues([Fraction(-1), Fraction(-1, 2**60)], seed=0)
    p = prove_negative_definite(M, exact_max_size=1)
    assert p.verdict is Verdict.INCONCLUSIVE
    assert p.witness is None and p.margin_proved is None
    assert "Cholesky of A − c·I failed" in p.message
    assert "within rounding" in p.message
    assert "exact_max_size = 1" in p.message
    assert p.details_map["shift_c"] > 0


# --------------------------------------------------------------------------
# A rank-deficient Gram matrix that fools a plain Cholesky
# --------------------------------------------------------------------------


def fooling_gram() -> np.ndarray:
    """G·Gᵀ, G 6×3 small integers: exact (integers), rank 3, and yet both
    numpy's and scipy's LAPACK Cholesky run to completion on it."""
    for seed in range(2000):
        G = np.random.default_rng(seed).integers(-3, 4, size=(6, 3)).astype(np.float64)
        P = G @ G.T  # exact: small integers
        try:
            np.linalg.cholesky(P)
            scipy.linalg.cholesky(P)
        except np.linalg.LinAlgError:
            continue
        return P
    raise AssertionError("no fooling Gram matrix found")


def test_rank_deficient_gram_is_not_verified() -> None:
    P = fooling_gram()
    assert sympy.Matrix(P.astype(int).tolist()).rank() == 3
    np.linalg.cholesky(P)  # the trap: plain Cholesky "succeeds"
    scipy.linalg.cholesky(P)
    p = prove_positive_definite(P)
    assert p.verdict is Verdict.REFUTED
    assert p.tier == "exact-ldl"
    assert isinstance(p.witness, tuple)
    check_positive(P, p)
    q = prove_negative_definite(-P)
    assert q.verdict is Verdict.REFUTED
    check_negative(-P, q)
    # Without the exact tier it must not be verified either.
    assert prove_positive_definite(P, exact_max_size=0).verdict is Verdict.INCONCLUSIVE


# --------------------------------------------------------------------------
# A "solver optimal" point violating its LMI by 5e−8
# --------------------------------------------------------------------------


def test_solver_point_violating_by_5e_8_is_refuted_with_exact_witness() -> None:
    rng = np.random.default_rng(7)
    n = 12
    Q, _ = np.linalg.qr(rng.standard_normal((n, n)))
    lam = np.concatenate([-np.linspace(1.0, 0.1, n - 1), [5e-8]])
    M = (Q * lam) @ Q.T
    M = (M + M.T) / 2  # fl(a+b)/2 is commutative: exactly symmetric
    p = prove_negative_definite(M)
    assert p.verdict is Verdict.REFUTED
    assert p.tier == "float-eigen"
    assert isinstance(p.witness, tuple) and len(p.witness) == n
    v = p.witness
    value = quad(M, v, Fraction(0))  # exact vᵀMv, independently
    assert value >= 0
    assert math.isclose(float(value) / float(sum(Fraction(t) ** 2 for t in v)), 5e-8, rel_tol=1e-6)
    check_negative(M, p)
    # Also refuted against a margin, and its positive mirror.
    check_negative(M, prove_negative_definite(M, margin=1e-9), 1e-9)
    check_positive(-M, prove_positive_definite(-M))


# --------------------------------------------------------------------------
# Ill-scaled blocks
# --------------------------------------------------------------------------

SCALES = [Fraction(1, 10**8), Fraction(1, 10**4), Fraction(1), Fraction(10**4), Fraction(10**8)]


def test_ill_scaled_negative_definite_blocks_verify_with_true_margin() -> None:
    blocks = [
        with_eigenvalues([-s, -2 * s, -3 * s], seed=k) for k, s in enumerate(SCALES)
    ]
    M = to_float(block_diag_object(blocks))
    margin = 0.5e-8
    assert truly_negative_definite(M, margin)
    for size in (150, 0):  # also without the exact tier
        p = prove_negative_definite(M, margin=margin, exact_max_size=size)
        assert p.verdict is Verdict.VERIFIED, p
        assert p.tier == "rump-cholesky"
        assert p.margin_proved == margin
        check_negative(M, p, margin)
    # The margin is real: twice the smallest |eigenvalue| is not provable.
    p = prove_negative_definite(M, margin=2e-8)
    assert p.verdict is Verdict.REFUTED
    check_negative(M, p, 2e-8)


@pytest.mark.parametrize("delta", [Fraction(1, 10**12), Fraction(1, 2**60)], ids=["1e-12", "2^-60"])
def test_ill_scaled_near_singular_blocks_never_verify(delta: Fraction) -> None:
    blocks = [with_eigenvalues([-s, -2 * s, -3 * s], seed=k) for k, s in enumerate(SCALES)]
    # One near-singular block per scale: eigenvalues −s, −2s, +δ·s.
    for k, s in enumerate(SCALES):
        bad = list(blocks)
        bad[k] = with_eigenvalues([-s, -2 * s, delta * s], seed=10 + k)
        M = block_diag_object(bad)
        for size in (150, 0):
            p = prove_negative_definite(M, exact_max_size=size)
            assert p.verdict is not Verdict.VERIFIED
            check_negative(M, p)
        Mf = to_float(M)
        check_negative(Mf, prove_negative_definite(Mf))


# --------------------------------------------------------------------------
# Rounding of rational input and of the margin
# --------------------------------------------------------------------------


def test_rational_input_whose_rounding_is_definite_is_not_verified() -> None:
    """M = [[−1, x], [x, −x²]] is exactly singular; for some x its float64
    rounding is exactly negative definite.  Tier (b) works on the rounding,
    so it must pay for the rounding error (the radius ρ)."""
    found = 0
    for den in range(3, 60):
        x = Fraction(1, den)
        M = np.array([[Fraction(-1), x], [x, -x * x]], dtype=object)
        Mf = to_float(M)
        if not truly_negative_definite(Mf):
            continue
        found += 1
        for size in (150, 0):
            p = prove_negative_definite(M, exact_max_size=size)
            assert p.verdict is not Verdict.VERIFIED
            check_negative(M, p)
        assert prove_negative_definite(Mf).verdict is Verdict.VERIFIED
    assert found


def test_rational_input_uses_the_rounding_radius() -> None:
    third = Fraction(1, 3)
    M = np.array([[-1, third, 0], [third, -1, third], [0, third, -1]], dtype=object)
    p = prove_negative_definite(M, exact_max_size=0)
    assert p.verdict is Verdict.VERIFIED and p.tier == "rump-cholesky"
    assert 0 < p.details_map["rounding_radius"] < 1e-15
    check_negative(M, p)


def test_margin_is_exact() -> None:
    M = -2.0 * np.eye(4)
    p = prove_negative_definite(M, margin=1)
    assert p.verdict is Verdict.VERIFIED and p.margin_proved == 1.0
    assert p.claim == "M ≺ −1·I"
    q = prove_negative_definite(M, margin=3)
    assert q.verdict is Verdict.REFUTED and q.tier == "input"
    check_negative(M, q, 3)
    assert q.witness == (1.0, 0.0, 0.0, 0.0)
    # Exactly on the boundary: strict claim is false.
    assert prove_negative_definite(M, margin=2.0).verdict is Verdict.REFUTED
    # float 0.1 is above 1/10, so −fl(0.1)·I ≺ −(1/10)·I but not ≺ −fl(0.1)·I.
    N = -0.1 * np.eye(3)
    assert prove_negative_definite(N, margin=0.1).verdict is Verdict.REFUTED
    p = prove_negative_definite(N, margin=Fraction(1, 10))
    assert p.verdict is Verdict.VERIFIED
    assert Fraction(p.margin_proved) <= Fraction(1, 10) < Fraction(0.1)
    assert p.claim == "M ≺ −1/10·I"


def test_positive_definite_mirror() -> None:
    p = prove_positive_definite(2.0 * np.eye(3), margin=1.0)
    assert p.verdict is Verdict.VERIFIED and p.claim == "M ≻ 1.0·I"
    q = prove_positive_definite(2.0 * np.eye(3), margin=2.5)
    assert q.verdict is Verdict.REFUTED
    check_positive(2.0 * np.eye(3), q, 2.5)
    assert prove_positive_definite(np.array([[1.0, 2.0], [2.0, 1.0]])).verdict is Verdict.REFUTED


# --------------------------------------------------------------------------
# Extremes of the float range
# --------------------------------------------------------------------------


def test_huge_and_subnormal_entries() -> None:
    big = np.finfo(np.float64).max / 4
    M = -big * np.eye(3)
    assert prove_negative_definite(M).verdict is Verdict.VERIFIED
    S = np.array([[-big, big], [big, -big]])  # singular
    p = prove_negative_definite(S)
    assert p.verdict is Verdict.REFUTED
    check_negative(S, p)
    tiny = -5e-324 * np.eye(3)  # smallest subnormal
    p = prove_negative_definite(tiny)
    assert p.verdict is Verdict.VERIFIED
    check_negative(tiny, p)
    assert prove_negative_definite(np.zeros((3, 3))).verdict is Verdict.REFUTED


def test_dense_random_negative_definite_verifies_by_rump() -> None:
    rng = np.random.default_rng(11)
    n = 150
    B = rng.standard_normal((n, n))
    M = -(B @ B.T) / n - np.eye(n)
    M = (M + M.T) / 2
    p = prove_negative_definite(M, margin=0.5, exact_max_size=0)
    assert p.verdict is Verdict.VERIFIED and p.tier == "rump-cholesky"


@pytest.mark.slow
def test_minus_identity_2000_verifies_quickly() -> None:
    t0 = time.perf_counter()
    p = prove_negative_definite(-np.eye(2000))
    elapsed = time.perf_counter() - t0
    assert p.verdict is Verdict.VERIFIED
    assert p.tier == "rump-cholesky"
    assert p.details_map["n"] == 2000
    print(f"-I(2000): {elapsed:.2f} s")
    assert elapsed < 30.0


# --------------------------------------------------------------------------
# The verified Cholesky itself
# --------------------------------------------------------------------------


def scalar_cholesky(At: np.ndarray) -> tuple[bool, list[list[float]]]:
    """Literal transcription of the theorem's cholesky_spec with Python
    floats: left-to-right sums, one rounding per operation."""
    n = At.shape[0]
    R = [[0.0] * n for _ in range(n)]
    for j in range(n):
        for i in range(j + 1):
            s = float(At[i, j])
            for k in range(i):
                s = s - R[k][i] * R[k][j]
            if i < j:
                R[i][j] = s / R[i][i]
            elif s > 0:
                R[j][j] = math.sqrt(s)
            else:
                return False, R
    return True, R


@pytest.mark.parametrize("n", [1, 2, 5, 17, 40])
@pytest.mark.parametrize("block", [1, 3, 8, 64])
def test_blocked_cholesky_is_bit_identical_to_the_theorem_order(n: int, block: int) -> None:
    rng = np.random.default_rng(n * 100 + block)
    A = rng.standard_normal((n, n))
    A[rng.random((n, n)) < 0.3] = 0.0  # zeros exercise the skipped updates
    A = np.triu(A, 1) + np.triu(A, 1).T
    A += np.diag(np.abs(A).sum(axis=1) + rng.random(n))  # diagonally dominant: PD
    run = _verified_cholesky._cholesky_l2r(A, block=block)
    ok, R = scalar_cholesky(A)
    assert run.ok and ok
    assert np.array_equal(np.triu(run.factor), np.array(R))
    # An indefinite matrix fails at the same pivot.
    A[n - 1, n - 1] = -1.0
    run = _verified_cholesky._cholesky_l2r(A, block=block)
    assert not run.ok and run.index == n - 1
    assert not scalar_cholesky(A)[0]


def test_float_environment_and_constant() -> None:
    assert _verified_cholesky._float_environment_ok()
    u, eta = Fraction(1, 2**53), Fraction(1, 2**1075)
    n, tr, md = 7, Fraction(13, 2), Fraction(3)
    expected = (n + 1) * u / (1 - 2 * (n + 1) * u) * tr + 4 * eta * n * (2 * (n + 1) + md)
    assert _verified_cholesky._rump_constant(n, tr, md) == expected


# --------------------------------------------------------------------------
# Exact arithmetic helpers
# --------------------------------------------------------------------------


def test_directed_rounding() -> None:
    for q in [Fraction(1, 3), Fraction(-1, 3), Fraction(1, 10), Fraction(2**-1080), Fraction(10**400), Fraction(0)]:
        lo, hi = _rational.float_down(q), _rational.float_up(q)
        assert Fraction(lo) <= q if math.isfinite(lo) else lo == -math.inf
        assert q <= Fraction(hi) if math.isfinite(hi) else hi == math.inf
        if math.isfinite(lo) and math.isfinite(hi):
            assert hi == lo or math.nextafter(lo, math.inf) == hi


def test_integer_form_is_exact() -> None:
    rng = np.random.default_rng(5)
    M = rng.standard_normal((4, 4)) * np.logspace(-8, 8, 4)
    K, s = _rational.integer_matrix(M)
    assert all(Fraction(float(M[i, j])) == s * K[i, j] for i in range(4) for j in range(4))


def test_python_int_backend_agrees_with_gmpy2() -> None:
    """Both integer types give the same minors, ratios and witness (when
    gmpy2 is absent both runs use int, and the test is trivially true)."""
    cases = [
        fooling_gram(),
        to_float(with_eigenvalues([Fraction(-1), Fraction(-2), Fraction(1, 2**60)])),
        to_float(with_eigenvalues([Fraction(-1), Fraction(-2), Fraction(-3, 2**40)], seed=3)),
    ]
    for C in cases:
        K = _rational.integer_matrix(C)[0]
        a = _exact_ldl.leading_minors_positive(K, use_gmpy2=True)
        b = _exact_ldl.leading_minors_positive(K, use_gmpy2=False)
        assert b.backend == "python-int"
        assert (a.failed_order, a.pivot_ratios, a.witness, a.max_bits) == (
            b.failed_order, b.pivot_ratios, b.witness, b.max_bits,
        )


# --------------------------------------------------------------------------
# Property-based: random exact rational matrices, n <= 6
# --------------------------------------------------------------------------

small_fractions = st.fractions(min_value=-3, max_value=3, max_denominator=7)


@st.composite
def rational_symmetric(draw: st.DrawFn) -> np.ndarray:
    n = draw(st.integers(1, 6))
    kind = draw(st.sampled_from(["random", "minus-gram", "minus-gram-low-rank"]))
    E = np.empty((n, n), dtype=object)
    for i in range(n):
        for j in range(i, n):
            E[i, j] = E[j, i] = draw(small_fractions)
    if kind == "random":
        return E
    r = n if kind == "minus-gram" else draw(st.integers(1, n))
    B = np.array([[draw(small_fractions) for _ in range(r)] for _ in range(n)], dtype=object)
    M = -B.dot(B.T)
    eps = draw(st.sampled_from([Fraction(0), Fraction(1, 10**6), Fraction(1, 2**40)]))
    return M + E * eps - np.eye(n, dtype=object) * draw(st.sampled_from([0, Fraction(1, 10**9), 1]))


@pytest.mark.slow
@settings(max_examples=200, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
@given(M=rational_symmetric(), margin=st.sampled_from([Fraction(0), Fraction(1, 1000), Fraction(1, 3)]))
def test_property_rational(M: np.ndarray, margin: Fraction) -> None:
    p = prove_negative_definite(M, margin=margin)
    assert p.verdict is not Verdict.INCONCLUSIVE  # n <= 6: the exact tier decides
    check_negative(M, p, margin)
    q = prove_positive_definite(-M, margin=margin)
    assert q.verdict is p.verdict
    check_positive(-M, q, margin)
    r = prove_negative_definite(M, margin=margin, exact_max_size=0)
    check_negative(M, r, margin)


@settings(max_examples=150, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
@given(
    n=st.integers(1, 5),
    data=st.data(),
)
def test_property_float(n: int, data: st.DataObject) -> None:
    fl = st.floats(min_value=-4, max_value=4, allow_nan=False, allow_infinity=False, width=64)
    B = np.array([[data.draw(fl) for _ in range(n)] for _ in range(n)])
    E = np.array([[data.draw(fl) for _ in range(n)] for _ in range(n)])
    scale = data.draw(st.sampled_from([0.0, 1e-12, 1e-3, 1.0]))
    M = -(B @ B.T) + scale * (E + E.T)
    M = (M + M.T) / 2
    p = prove_negative_definite(M)
    assert p.verdict is not Verdict.INCONCLUSIVE
    check_negative(M, p)
    check_negative(M, prove_negative_definite(M, exact_max_size=0))


# --------------------------------------------------------------------------
# Near the boundary, tier (b) alone: never a false VERIFIED
# --------------------------------------------------------------------------


@pytest.mark.parametrize("n", [3, 8])
@pytest.mark.parametrize("seed", range(4))
@pytest.mark.parametrize("top", [1e-6, 1e-10, 1e-13, 1e-15, -1e-15, -1e-13, -1e-10, -1e-6])
def test_near_boundary_float_matrices_tier_b_only(n: int, seed: int, top: float) -> None:
    rng = np.random.default_rng(seed)
    Q, _ = np.linalg.qr(rng.standard_normal((n, n)))
    lam = np.concatenate([-rng.uniform(0.5, 2.0, n - 1), [top]])
    M = (Q * lam) @ Q.T
    M = (M + M.T) / 2
    for size in (0, 150):
        p = prove_negative_definite(M, exact_max_size=size)
        check_negative(M, p)
        if size:
            assert p.verdict is not Verdict.INCONCLUSIVE
    if top >= 1e-10:
        assert prove_negative_definite(M).verdict is Verdict.REFUTED
    if top <= -1e-6:
        assert prove_negative_definite(M, exact_max_size=0).verdict is Verdict.VERIFIED


def test_integer_form_of_the_target_is_exact() -> None:
    rng = np.random.default_rng(2)
    M = rng.standard_normal((4, 4)) * 1e3
    M = (M + M.T) / 2
    margin = Fraction(1, 3)
    t = Target(-M, margin)
    K, s = t.integer_form()
    for i in range(4):
        for j in range(4):
            assert s * K[i, j] == -Fraction(float(M[i, j])) - (margin if i == j else 0)


def test_witness_falls_back_to_the_minor_order() -> None:
    """The exact null vector (−(2^60+1), 1) of this rank-one matrix has no
    float64 representation, and no rounding of it is a witness: the
    refutation then names the failing leading minor instead."""
    a = 2**60 + 1
    M = np.array([[1, a], [a, a * a]], dtype=object)
    p = prove_positive_definite(M)
    assert p.verdict is Verdict.REFUTED and p.tier == "exact-ldl"
    assert p.witness == 2
    assert p.details_map["failed_minor_order"] == 2
    check_positive(M, p)


def test_proof_object_is_frozen_and_hashable() -> None:
    p = prove_negative_definite(-np.eye(2))
    with pytest.raises(AttributeError):
        p.verdict = Verdict.REFUTED  # type: ignore[misc]
    assert hash(p) == hash(prove_negative_definite(-np.eye(2)))
    with pytest.raises(TypeError):
        p.details_map["n"] = 3  # type: ignore[index]


def test_works_without_gmpy2() -> None:
    """gmpy2 is optional: with its import blocked the exact tier runs on
    Python ints and decides the same way."""
    import subprocess
    import sys
    from pathlib import Path

    code = (
        "import sys; sys.modules['gmpy2'] = None\n"
        "import numpy as np\n"
        "from lmi_design import _exact_ldl\n"
        "from lmi_design.definiteness import prove_negative_definite\n"
        "assert not _exact_ldl.HAVE_GMPY2\n"
        "Q = np.array([[0.6, -0.8], [0.8, 0.6]])\n"
        "M = (Q * np.array([-1.0, 2.0**-60])) @ Q.T\n"
        "M = (M + M.T) / 2\n"
        "p = prove_negative_definite(M * 2.0**70)\n"
        "print(p.verdict.value, p.tier, p.details_map.get('integer_backend'))\n"
    )
    root = Path(__file__).resolve().parents[2]
    out = subprocess.run(
        [sys.executable, "-c", code], cwd=root, capture_output=True, text=True, check=True
    ).stdout.split()
    M = np.array([[0.6, -0.8], [0.8, 0.6]])
    M = (M * np.array([-1.0, 2.0**-60])) @ M.T
    M = (M + M.T) / 2 * 2.0**70
    p = prove_negative_definite(M)
    assert out[:2] == [p.verdict.value, p.tier]
    if p.tier == "exact-ldl":
        assert out[2] == "python-int"


def test_huge_nonpositive_diagonal_is_refuted_without_overflow() -> None:
    from fractions import Fraction

    from lmi_design.definiteness import Verdict, prove_positive_definite

    matrix = np.array([[Fraction(-(10**400)), Fraction(0)], [Fraction(0), Fraction(1)]], dtype=object)
    proof = prove_positive_definite(matrix)
    assert proof.verdict is Verdict.REFUTED and proof.tier == "input"
