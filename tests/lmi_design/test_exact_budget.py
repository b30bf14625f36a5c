"""Bounded work in the exact tier (issue 19, F2 and N1).

The exact LDLᵀ of :mod:`lmi_design._exact_ldl` costs about ``n³`` operations on numbers of ``n``
times the entries' bits, so a matrix whose entries span a wide range of magnitudes (the probe's
forged ``P`` goes from 1e-300 to 1e300) made ``verify`` take minutes.  What is checked here:

* past ``stability.limits.current().max_spread`` the exact tier is not started, and the answer is
  INCONCLUSIVE naming the spread, the limit and the flag — on the probe's forged delay-stability
  certificates (built here with the probe's forging logic), within seconds;
* the work budget of the elimination stops it undecided (INCONCLUSIVE with the reason), alone and
  shared by :func:`~lmi_design.definiteness.exact_work_pool`;
* neither limit ever turns an answer into a wrong one: for random small matrices of a wide spread
  a VERIFIED answer is PD and a REFUTED one is not (exact ground truth, independent of the module);
* a refutation prints the exact failing pivot (N1), not its float64 overflow ``-inf``.
"""

from __future__ import annotations

import math
import time
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from lmi_design import _exact_ldl, _rational
from lmi_design.definiteness import Verdict, exact_work_pool, prove_negative_definite, prove_positive_definite
from stability import limits
from stability.errors import SpecError

# --------------------------------------------------------------------------
# Independent ground truth: Sylvester's criterion with Fraction determinants
# --------------------------------------------------------------------------


def exact_rows(M: np.ndarray) -> list[list[Fraction]]:
    return [[Fraction(x) if M.dtype == object else Fraction(float(x)) for x in row] for row in M]


def positive_definite(rows: list[list[Fraction]]) -> bool:
    """Every leading minor > 0, by plain Gaussian elimination in Fractions (pivots = minor ratios)."""
    A = [list(r) for r in rows]
    n = len(A)
    for k in range(n):
        if A[k][k] <= 0:
            return False
        for i in range(k + 1, n):
            f = A[i][k] / A[k][k]
            for j in range(k, n):
                A[i][j] -= f * A[k][j]
    return True


def quad(rows: list[list[Fraction]], v: tuple[float, ...]) -> Fraction:
    x = [Fraction(t) for t in v]
    return sum((x[i] * rows[i][j] * x[j] for i in range(len(x)) for j in range(len(x))), Fraction(0))


def assert_sound(M: np.ndarray, proof, positive: bool) -> None:
    """VERIFIED ⇒ the claim holds; REFUTED ⇒ it fails and a vector witness passes exactly."""
    rows = exact_rows(M)
    claim_rows = rows if positive else [[-x for x in r] for r in rows]
    truth = positive_definite(claim_rows)
    if proof.verdict is Verdict.VERIFIED:
        assert truth, f"false VERIFIED: {proof.message}"
    elif proof.verdict is Verdict.REFUTED:
        assert not truth, f"false REFUTED: {proof.message}"
        if isinstance(proof.witness, tuple):
            assert quad(claim_rows, proof.witness) <= 0


def spread_matrix(n: int, exponent: int, *, lift: float = 2.0**-50) -> np.ndarray:
    """The probe's ``D (J + lift·I) D`` with ``D = diag(10^-e … 10^e)``: entries from 10^-2e to 10^2e."""
    scale = [10.0 ** (-exponent + 2 * exponent * i // max(n - 1, 1)) for i in range(n)]
    return np.array([[scale[i] * scale[j] * (1.0 + (lift if i == j else 0.0)) for j in range(n)]
                     for i in range(n)])


# --------------------------------------------------------------------------
# The spread limit
# --------------------------------------------------------------------------


def test_wide_spread_skips_the_exact_tier_with_the_reason() -> None:
    P = spread_matrix(32, 150)
    start = time.perf_counter()
    proof = prove_positive_definite(P)
    assert time.perf_counter() - start < 5.0
    assert proof.verdict is Verdict.INCONCLUSIVE and proof.tier == "rump-cholesky"
    assert "binary exponent spread of 1993.2 bits" in proof.message
    assert "max_spread = 1024" in proof.message and "--max-spread to raise it" in proof.message
    assert proof.details_map["exponent_spread"] == pytest.approx(1993.2)
    assert proof.witness is None and proof.margin_proved is None


def test_the_spread_limit_is_read_from_the_limits_in_force() -> None:
    P = spread_matrix(8, 150)
    with limits.using(max_spread=4096):
        lifted = prove_positive_definite(P)
    assert lifted.tier == "exact-ldl" and lifted.verdict is not Verdict.INCONCLUSIVE
    assert_sound(P, lifted, positive=True)
    with limits.using(max_spread=100):
        assert prove_positive_definite(spread_matrix(8, 20)).verdict is Verdict.INCONCLUSIVE  # 266 bits
    assert prove_positive_definite(spread_matrix(8, 20)).tier == "exact-ldl"  # within 1024


def test_decided_tiers_are_not_affected_by_the_spread() -> None:
    """Only the exact tier is skipped: what the float, input and Cholesky tiers decide stays decided."""
    wide = np.diag([2.0**-1000, 2.0**1000])
    assert prove_positive_definite(wide).tier == "rump-cholesky"
    assert prove_positive_definite(-wide).verdict is Verdict.REFUTED  # tier "input"
    bad = np.array([[2.0**-1000, 2.0**500], [2.0**500, 1.0]])  # λmin ≈ -2^500: float-eigen refutes
    with limits.using(max_spread=1):
        p = prove_positive_definite(bad)
    assert p.verdict is Verdict.REFUTED
    assert_sound(bad, p, positive=True)


def test_spread_of_rational_and_float_matrices() -> None:
    assert _rational.exponent_spread(np.zeros((2, 2))) == 0.0
    assert _rational.exponent_spread(np.array([[3.0]])) == 0.0
    assert _rational.exponent_spread(np.array([1e-300, 0.0, -1e300])) == pytest.approx(1993.157, abs=1e-3)
    q = np.array([Fraction(1, 3), Fraction(-3 * 2**2000), 0], dtype=object)
    assert _rational.exponent_spread(q) == pytest.approx(2000 + 2 * math.log2(3))
    assert _rational.exponent_spread(np.array([2**5000, 1], dtype=object)) == 5000.0


# --------------------------------------------------------------------------
# The work budget
# --------------------------------------------------------------------------


def near_singular(n: int) -> np.ndarray:
    """Exact ``J + 2^-60 I`` with J all ones: PD, and only the exact tier can tell."""
    return np.array([[Fraction(1) + (Fraction(1, 2**60) if i == j else 0) for j in range(n)] for i in range(n)],
                    dtype=object)


def test_budget_exhausted_is_inconclusive_with_the_reason() -> None:
    M = near_singular(12)
    assert prove_positive_definite(M).verdict is Verdict.VERIFIED  # the default budget decides it
    p = prove_positive_definite(M, exact_work_budget=200.0)
    assert p.verdict is Verdict.INCONCLUSIVE and p.tier == "exact-ldl"
    assert "stopped after" in p.message and "work past the budget of 200 units" in p.message
    assert "exact_work_budget= raises it" in p.message
    stopped = p.details_map["exact_stopped_at_order"]
    assert 1 <= stopped < 12 and p.details_map["exact_work"] <= 200.0
    assert p.witness is None and p.margin_proved is None
    # The same for the negative claim, and an unbounded budget decides again.
    q = prove_negative_definite(-M, exact_work_budget=200.0)
    assert q.verdict is Verdict.INCONCLUSIVE and q.tier == "exact-ldl"
    assert prove_positive_definite(M, exact_work_budget=math.inf).verdict is Verdict.VERIFIED


def test_budget_never_hides_a_refutation_it_reached() -> None:
    """A failing minor met before the budget runs out is still a refutation."""
    M = near_singular(6)
    M[0, 0] = Fraction(1) - Fraction(1, 2**60)  # [[1-δ, 1], [1, 1+δ]] has det < 0: fails at order 2
    p = prove_positive_definite(M, exact_work_budget=300.0)
    assert p.verdict is Verdict.REFUTED and p.tier == "exact-ldl"
    assert_sound(M, p, positive=True)


def test_the_budget_charges_large_numbers_before_multiplying_them() -> None:
    """One row of huge integers is charged before the first step, not when it becomes the pivot."""
    K = np.array([[2, 1, 0], [1, 2, 0], [0, 0, 2**200_000]], dtype=object)
    r = _exact_ldl.leading_minors_positive(K, work_budget=1e4)
    assert r.exhausted and r.pivot_ratios == (2.0,) and r.next_bits == 200_001
    assert r.work == 0.0
    full = _exact_ldl.leading_minors_positive(K, work_budget=math.inf)
    assert not full.exhausted and full.failed_order is None


def test_shared_pool_bounds_a_whole_verification() -> None:
    M = near_singular(12)
    needed = prove_positive_definite(M).details_map["exact_work"]
    with exact_work_pool(needed * 1.5):
        first = prove_positive_definite(M)
        second = prove_positive_definite(M)
    assert first.verdict is Verdict.VERIFIED
    assert second.verdict is Verdict.INCONCLUSIVE
    assert "shared by this verification (exact_work_pool)" in second.message
    assert prove_positive_definite(M).verdict is Verdict.VERIFIED  # outside the block: the own budget again


@pytest.mark.parametrize("bad", [0, -1.0, float("nan"), True, "1e8"])
def test_bad_work_budget_is_refused(bad: object) -> None:
    with pytest.raises(SpecError, match="exact_work_budget"):
        prove_positive_definite(np.eye(2), exact_work_budget=bad)  # type: ignore[arg-type]
    with pytest.raises(SpecError, match="exact_work_pool"):
        with exact_work_pool(bad):  # type: ignore[arg-type]
            pass
    with pytest.raises(SpecError, match="exact_work_pool"):
        with exact_work_pool(None):  # type: ignore[arg-type]
            pass


def test_budget_follows_a_limit_when_the_limits_define_one(monkeypatch: pytest.MonkeyPatch) -> None:
    """``stability.limits`` has no budget field yet; once it has ``max_exact_work`` (and a flag), the
    default budget and the message follow it."""
    from types import SimpleNamespace

    in_force = SimpleNamespace(max_spread=1024, max_exact_work=200.0)
    monkeypatch.setattr(limits, "current", lambda: in_force)
    monkeypatch.setattr(limits, "FLAGS", {**limits.FLAGS, "max_exact_work": "--max-exact-work"})
    p = prove_positive_definite(near_singular(12))
    assert p.verdict is Verdict.INCONCLUSIVE and "budget of 200 units" in p.message
    assert "--max-exact-work or exact_work_budget= raises it" in p.message
    assert prove_positive_definite(near_singular(12), exact_work_budget=math.inf).verdict is Verdict.VERIFIED


def test_default_budget_admits_the_documented_range() -> None:
    """A dense 150 × 150 matrix of 53-bit entries (the docs' timing case) is charged within the default
    budget; the charge is computed from the sizes alone, so it is checked here without the elimination."""
    n, bits = 150, 53
    charged = 0.0
    for k in range(n - 1):
        charged += (n - k - 1) * (n - k) // 2 * _exact_ldl.entry_cost((k + 1) * (bits + 8) + bits)
    assert charged < _exact_ldl.WORK_BUDGET


# --------------------------------------------------------------------------
# Never a wrong answer: random small matrices of a wide spread
# --------------------------------------------------------------------------


@st.composite
def wide_symmetric(draw: st.DrawFn) -> np.ndarray:
    """``D (B Bᵀ ± lift·E) D`` with ``D`` powers of two across up to 2^±500: PD, singular or indefinite,
    near the boundary, in float64 (rounded) or exact rationals."""
    n = draw(st.integers(1, 5))
    exps = [draw(st.integers(-500, 500)) for _ in range(n)]
    rank = draw(st.integers(0, n))
    small = st.integers(-4, 4)
    B = [[Fraction(draw(small)) for _ in range(rank)] for _ in range(n)]
    lifts = [Fraction(0), Fraction(1, 2**60), Fraction(-1, 2**60), Fraction(1, 10**6), Fraction(1)]
    lift = draw(st.sampled_from(lifts))
    E = [[Fraction(0)] * n for _ in range(n)]
    for i in range(n):
        for j in range(i, n):
            E[i][j] = E[j][i] = Fraction(draw(small)) if i != j else Fraction(draw(st.integers(0, 4)))
    d = [Fraction(2) ** e for e in exps]
    core = [[sum((B[i][k] * B[j][k] for k in range(rank)), Fraction(0)) + lift * E[i][j] for j in range(n)]
            for i in range(n)]
    exact = np.array([[d[i] * core[i][j] * d[j] for j in range(n)] for i in range(n)], dtype=object)
    if draw(st.booleans()):
        return exact
    rounded = np.array([[float(x) for x in row] for row in exact])
    return (rounded + rounded.T) / 2  # exactly symmetric after rounding


@settings(max_examples=150, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
@given(M=wide_symmetric(), spread=st.sampled_from([16, 1024, 100_000]),
       budget=st.sampled_from([3.0, 100.0, _exact_ldl.WORK_BUDGET]))
def test_property_wide_spread_never_wrong(M: np.ndarray, spread: int, budget: float) -> None:
    with limits.using(max_spread=spread):
        p = prove_positive_definite(M, exact_work_budget=budget)
        q = prove_negative_definite(-M, exact_work_budget=budget)
    assert_sound(M, p, positive=True)
    assert_sound(-M, q, positive=False)
    assert p.verdict is q.verdict  # the same exact matrix A for both claims
    if p.verdict is Verdict.INCONCLUSIVE:
        assert ("max_spread" in p.message) or ("work past the budget" in p.message)
    if spread == 100_000 and budget == _exact_ldl.WORK_BUDGET:
        assert p.verdict is not Verdict.INCONCLUSIVE  # n <= 5: with the limits lifted, the exact tier decides


# --------------------------------------------------------------------------
# N1: the failing pivot is printed exactly
# --------------------------------------------------------------------------


def test_refutation_prints_an_overflowing_pivot_exactly() -> None:
    """Diagonal entries > 0, the pivot of order 2 is 2^200 − 2^2000 (beyond float64): the float tiers
    cannot evaluate it (an entry overflows), the exact tier refutes and prints its size."""
    a = Fraction(2) ** 1100
    M = np.array([[Fraction(2) ** 200, a], [a, Fraction(2) ** 200]], dtype=object)
    p = prove_positive_definite(M)
    assert p.verdict is Verdict.REFUTED and p.tier == "exact-ldl"
    assert "(pivot ≈ -1.15e+602)" in p.message
    assert "inf" not in p.message
    assert_sound(M, p, positive=True)


def test_pivots_of_A_are_reported_where_the_ratios_of_K_overflow() -> None:
    """A subnormal entry makes the integer form's scale 2^-1074: the failing pivot of K is -2^1024 (the
    probe's "pivot ≈ -inf"), the pivot of A is -2^-50, and that is what is printed."""
    A = np.array([[2.0**-1074, 0.0, 0.0], [0.0, 4.0, 4.0], [0.0, 4.0, 4.0 - 2.0**-50]])
    with limits.using(max_spread=2000):  # the spread is 1076 bits
        p = prove_positive_definite(A)
    assert p.verdict is Verdict.REFUTED and p.tier == "exact-ldl", p.message
    assert "order 3" in p.message and "(pivot ≈ -8.88e-16)" in p.message
    assert p.details_map["min_ldl_pivot"] == -(2.0**-50)
    assert_sound(A, p, positive=True)


def test_refutation_prints_a_zero_pivot_as_zero() -> None:
    p = prove_positive_definite(np.array([[1.0, 2.0], [2.0, 4.0]]))
    assert p.verdict is Verdict.REFUTED and "(pivot = 0)" in p.message


def test_ordinary_pivots_print_as_before() -> None:
    M = np.array([[-1, 1], [1, -1 + Fraction(1, 2**60)]], dtype=object)
    p = prove_negative_definite(M)
    assert p.verdict is Verdict.REFUTED and "(pivot ≈ -8.67e-19)" in p.message


@pytest.mark.parametrize("q, text", [
    (Fraction(-13, 10) * 10**370, "-1.3e+370"),
    (Fraction(1, 3) / 10**400, "3.33e-401"),
    (Fraction(-9995, 1000) * 10**400, "-1e+401"),  # rounding carries into a new digit
    (Fraction(2) ** -1074, "4.94e-324"),  # a subnormal float: rounded exactly, not at float precision
    (Fraction(-1, 2), "-0.5"),
    (0, "0"),
    (10**309, "1e+309"),
])
def test_describe(q: Fraction | int, text: str) -> None:
    assert _rational.describe(q) == text


# --------------------------------------------------------------------------
# F2: the probe's forged delay-stability certificates
# --------------------------------------------------------------------------


@pytest.fixture(scope="module")
def jensen_certificate():
    from lmi_design.designs.delay_stability import DelayStabilitySpec, design

    config = {"system": {"A": [[-2.0, 0.0], [0.0, -0.9]], "Ad": [[-1.0, 0.0], [-1.0, -1.0]], "h": 1.0},
              "lkf": {"inequality": "jensen"}}
    return design(DelayStabilitySpec.from_dict(config))


def forge_spread(certificate, n: int, exponent: int = 150):
    """The probe's forge_spread.py: an n-state system, ``P = D (J + 2^-50 I) D`` with entries from
    10^-2e to 10^2e, ``R1 = S1 = I``; the digest recomputed (``replace``)."""
    eye = [[1.0 if i == j else 0.0 for j in range(n)] for i in range(n)]
    minus_eye = [[-1.0 if i == j else 0.0 for j in range(n)] for i in range(n)]
    problem = dict(certificate.problem, system={"A": minus_eye, "Ad": [eye], "h": [1.0]})
    decision = {"P": spread_matrix(n, exponent).tolist(), "R1": eye, "S1": eye}
    return certificate.replace(problem=problem, decision=decision)


@pytest.mark.slow
@pytest.mark.parametrize("n", [64, 128])
def test_forged_spread_certificate_is_not_verified_and_quick(jensen_certificate, n: int) -> None:
    from lmi_design.verify import verify

    forged = forge_spread(jensen_certificate, n)
    # The reader's own limits (magnitude, states) would refuse this file before verify: lift them, so that
    # what is measured is the exact tier's bound.
    with limits.using(max_magnitude=1e301, max_states=4 * n, max_rows=10**6):
        start = time.perf_counter()
        report = verify(forged)
        elapsed = time.perf_counter() - start
    assert report.verdict is not Verdict.VERIFIED
    by_name = {c.name: c for c in report.conditions}
    P = by_name["P>0"]
    assert P.verdict is Verdict.INCONCLUSIVE, P.message
    assert "binary exponent spread of 1993.2 bits" in P.message and "--max-spread" in P.message
    # Whatever else is decided is decided by a proof: Phi's first diagonal entry is -1 (A = -I, Ad = I).
    assert all(c.verdict is not Verdict.REFUTED or c.tier in ("input", "float-eigen", "enclosure-witness", "exact-ldl")
               for c in report.conditions)
    assert elapsed < 60.0, f"verify took {elapsed:.1f} s"  # measured 1.5 s / 4.5 s (n = 64 / 128), 2 shared cores


def test_forged_spread_certificate_small_is_inconclusive(jensen_certificate) -> None:
    from lmi_design.verify import verify

    with limits.using(max_magnitude=1e301):
        report = verify(forge_spread(jensen_certificate, 16))
    P = {c.name: c for c in report.conditions}["P>0"]
    assert P.verdict is Verdict.INCONCLUSIVE and "max_spread = 1024" in P.message
    assert report.verdict is not Verdict.VERIFIED
