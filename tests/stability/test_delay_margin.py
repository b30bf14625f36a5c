"""Tests of :mod:`stability.delay_margin` — the exact delay margin.

Every exact figure is cross-checked by an independent route: closed forms
(scalar arccos formula, Lambert W, a commensurate two-delay example solved by
hand), and the spectral (Chebyshev collocation) method against the
Kronecker-sum crossing method.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
import scipy.special
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from stability.delay_margin import (
    DelayCrossing,
    DelayMarginResult,
    RightmostRoots,
    exact_delay_margin,
    rightmost_roots,
    spectral_abscissa,
)
from stability.errors import DimensionError, SpecError

# The benchmark of the delay literature (e.g. Gu, Kharitonov & Chen 2003;
# Seuret & Gouaisbaut 2013, 2015).  A0 + z A1 is lower triangular, so its
# eigenvalues are -2 - z and -0.9 - z; only the second crosses, giving
# h* = arccos(-0.9) / sqrt(1 - 0.81).  The value below is the output of the
# exact method, kept to 12 digits (the closed form agrees to ~1e-15).
BENCH_A0 = np.array([[-2.0, 0.0], [0.0, -0.9]])
BENCH_A1 = np.array([[-1.0, 0.0], [-1.0, -1.0]])
BENCH_MARGIN = 6.172581371221
BENCH_OMEGA = math.sqrt(0.19)


def scalar_margin(a: float, b: float) -> float:
    """ẋ = -a x - b x(t-h), |a| < b: h* = arccos(-a/b) / sqrt(b² - a²)."""
    return math.acos(-a / b) / math.sqrt(b * b - a * a)


# --------------------------------------------------------------------------
# (i) scalar closed form
# --------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("a", "b"), [(1.0, 2.0), (0.1, 1.0), (0.9, 1.0), (3.0, 10.0), (0.999, 1.0), (-0.5, 1.0), (0.0, 1.0)]
)
def test_scalar_margin_matches_closed_form(a: float, b: float) -> None:
    res = exact_delay_margin([[-a]], [[-b]])
    assert res.status == "finite"
    assert res.method == "kronecker-qep"
    assert math.isclose(res.margin, scalar_margin(a, b), rel_tol=1e-10)
    assert math.isclose(res.omega, math.sqrt(b * b - a * a), rel_tol=1e-10)
    assert res.direction == 1  # scalar crossings are always destabilising
    assert res.residual < 1e-13
    assert res.margin_lower_bound == res.margin


@settings(max_examples=40, deadline=None, database=None)
@given(
    a=st.floats(min_value=-0.95, max_value=0.95),
    b=st.floats(min_value=0.05, max_value=20.0),
)
def test_scalar_margin_property(a: float, b: float) -> None:
    a = a * b  # |a| < b, stable at h = 0 since a + b > 0
    res = exact_delay_margin([[-a]], [[-b]])
    assert math.isclose(res.margin, scalar_margin(a, b), rel_tol=1e-10)


def test_scalar_crossing_family() -> None:
    a, b = 1.0, 2.0
    res = exact_delay_margin([[-a]], [[-b]])
    (c,) = res.crossings
    w = math.sqrt(3.0)
    expected = [(math.acos(-0.5) + 2 * math.pi * k) / w for k in range(4)]
    assert c.delays_up_to(expected[-1] + 1e-9) == pytest.approx(expected, rel=1e-12)
    # Sign of Re ds/dh is branch independent (derivation note, section 3):
    # at every h_k the pair near jω moves from left to right.
    for h in expected:
        reals = []
        for f in (1 - 1e-4, 1.0, 1 + 1e-4):
            roots = rightmost_roots([[-a]], [[-b]], [f * h], n_roots=40).roots
            reals.append(roots[np.argmin(np.abs(roots - 1j * w))].real)
        assert reals[0] < 0 < reals[2]
        assert abs(reals[1]) < 1e-12


def test_tangential_crossing_is_resolved() -> None:
    # A0 - A1 has eigenvalues ±j√2 and Re λ(A0 + e^{-jφ}A1) only touches 0 at
    # φ = π: the root touches the axis at h = π/√2 and goes back.  The QEP root
    # is multiple there; the exact method must still get it to ~1e-15.
    A0 = [[0.0, -2.0], [1.0, -2.0]]
    A1 = [[-4.0, 4.0], [-2.0, 2.0]]
    res = exact_delay_margin(A0, A1)
    assert math.isclose(res.margin, math.pi / math.sqrt(2), rel_tol=1e-13)
    assert math.isclose(res.omega, math.sqrt(2), rel_tol=1e-13)
    assert res.direction == 0 and "tangential" in res.reason
    assert len(res.crossings) == 1
    h = res.margin
    assert abs(spectral_abscissa(A0, A1, [h])) < 1e-12
    assert spectral_abscissa(A0, A1, [0.99 * h]) < 0
    assert spectral_abscissa(A0, A1, [1.01 * h]) < 0  # stable again just after


def test_ratio_rescales_the_ray() -> None:
    plain = exact_delay_margin([[-1.0]], [[-2.0]])
    ray = exact_delay_margin([[-1.0]], [[-2.0]], ratios=[2.0])
    assert math.isclose(ray.margin, plain.margin / 2.0, rel_tol=1e-13)
    assert ray.delays == pytest.approx((plain.margin,), rel=1e-13)


# --------------------------------------------------------------------------
# (ii) the benchmark, cross-checked by the spectral method
# --------------------------------------------------------------------------


def test_benchmark_exact_margin() -> None:
    res = exact_delay_margin(BENCH_A0, BENCH_A1)
    assert res.status == "finite"
    assert math.isclose(res.margin, BENCH_MARGIN, rel_tol=1e-11)
    assert math.isclose(res.margin, math.acos(-0.9) / math.sqrt(0.19), rel_tol=1e-12)
    assert math.isclose(res.omega, BENCH_OMEGA, rel_tol=1e-12)
    assert res.direction == 1 and res.root_velocity.real > 0
    assert len(res.crossings) == 1  # the -2 - z branch never crosses


def test_benchmark_spectral_cross_check() -> None:
    h = BENCH_MARGIN
    at = rightmost_roots(BENCH_A0, BENCH_A1, [h])
    assert abs(at.spectral_abscissa) < 1e-10
    assert abs(abs(at.roots[0].imag) - BENCH_OMEGA) < 1e-8
    assert at.residuals[0] < 1e-13
    assert spectral_abscissa(BENCH_A0, BENCH_A1, [h * (1 - 1e-4)]) < 0
    assert spectral_abscissa(BENCH_A0, BENCH_A1, [h * (1 + 1e-4)]) > 0
    assert spectral_abscissa(BENCH_A0, BENCH_A1, [0.5 * h]) < 0


@pytest.mark.slow
def test_benchmark_scan_agrees_with_exact() -> None:
    scan = exact_delay_margin(BENCH_A0, BENCH_A1, method="spectral-scan")
    assert scan.method == "spectral-scan" and scan.status == "finite"
    assert abs(scan.margin - BENCH_MARGIN) <= 10 * scan.tolerance
    assert scan.margin_lower_bound < scan.margin
    assert math.isclose(scan.omega, BENCH_OMEGA, rel_tol=1e-8)
    assert scan.direction == 1


# --------------------------------------------------------------------------
# (iii) delay-independent and (iv) unstable at h = 0
# --------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("A0", "A1"),
    [
        ([[-3.0]], [[1.0]]),
        ([[-3.0]], [[-2.9]]),
        ([[-3.0, 0.0], [0.0, -3.0]], [[1.0, 1.0], [-1.0, 0.5]]),  # ||A1|| < 3 = -max Re σ(A0)
        (BENCH_A0, np.zeros((2, 2))),
    ],
)
def test_delay_independent(A0: object, A1: object) -> None:
    res = exact_delay_margin(A0, A1)
    assert res.status == "delay-independent" and res.is_delay_independent
    assert res.margin == math.inf and res.margin_lower_bound == math.inf
    assert res.crossings == ()
    for h in (0.1, 1.0, 10.0, 40.0):
        assert spectral_abscissa(A0, A1, [h]) < 0


@pytest.mark.slow
def test_delay_independent_but_not_uniform() -> None:
    # det(A0 + zA1) = 0 at z = ±j: no crossing (s = 0 needs z = 1), but the
    # roots creep towards s = 0 as h grows.  ρ((jωI - A0)^{-1}A1) < 1 for
    # every ω > 0 and → 1 as ω → 0 (Chen–Latchman), so stable for every h.
    A0 = np.array([[-1.0, 1.0], [1.0, -2.0]])
    A1 = np.array([[-1.0, -1.0], [2.0, 1.0]])
    res = exact_delay_margin(A0, A1)
    assert res.status == "delay-independent" and "not uniform" in res.reason
    alphas = [spectral_abscissa(A0, A1, [h]) for h in (1.0, 5.0, 20.0)]
    assert all(a < 0 for a in alphas) and alphas[0] < alphas[1] < alphas[2]
    assert max_gain_spectral_radius(A0, A1) < 1


@pytest.mark.parametrize(
    ("A0", "A1"),
    [
        ([[1.0]], [[-0.5]]),
        ([[0.5, 0.0], [0.0, -1.0]], [[0.2, 0.0], [0.0, 0.3]]),
        ([[-1.0]], [[1.0]]),  # a root at s = 0 for every h
        ([[0.0, 1.0], [-1.0, 0.0]], np.zeros((2, 2))),  # roots ±j for every h
    ],
)
def test_unstable_at_zero(A0: object, A1: object) -> None:
    res = exact_delay_margin(A0, A1)
    assert res.status == "unstable-at-zero"
    assert res.margin == 0.0
    assert res.abscissa_at_zero >= -1e-12
    assert "Hurwitz" in res.reason


# --------------------------------------------------------------------------
# (v) property: random systems, exact margin vs spectral abscissa
# --------------------------------------------------------------------------


def spread(A0: np.ndarray, A1: np.ndarray) -> float:
    # ρ = ||A0|| + ||A1||: the collocation size grows like ρ h, so bounding
    # ρ h keeps every spectral evaluation cheap (filters only huge delays).
    return float(np.linalg.norm(A0, 2) + np.linalg.norm(A1, 2))


def gain_spectral_radius(A0: np.ndarray, A1: np.ndarray, omega: float) -> float:
    n = A0.shape[0]
    g = np.linalg.solve(1j * omega * np.eye(n) - A0, A1)
    return float(np.max(np.abs(np.linalg.eigvals(g))))


def max_gain_spectral_radius(A0: np.ndarray, A1: np.ndarray) -> float:
    # Crossings have |ω| <= ||A0|| + ||A1||; beyond, ρ < 1 automatically.
    top = np.linalg.norm(A0, 2) + np.linalg.norm(A1, 2)
    grid = np.concatenate([np.geomspace(1e-4, 1.0, 200) * top, np.linspace(0.0, top, 2000)[1:]])
    n = A0.shape[0]
    pencil = 1j * grid[:, None, None] * np.eye(n) - A0  # batched over the grid
    g = np.linalg.solve(pencil, np.broadcast_to(A1, pencil.shape))
    return float(np.max(np.abs(np.linalg.eigvals(g))))


@st.composite
def stable_systems(draw: st.DrawFn) -> tuple[np.ndarray, np.ndarray]:
    n = draw(st.sampled_from([2, 3]))
    entries = st.floats(min_value=-2.0, max_value=2.0, allow_nan=False)
    a0 = np.array(draw(st.lists(entries, min_size=n * n, max_size=n * n))).reshape(n, n)
    a1 = np.array(draw(st.lists(entries, min_size=n * n, max_size=n * n))).reshape(n, n)
    # Shift A0 so that A0 + A1 is Hurwitz with abscissa -c: no rejection needed.
    c = draw(st.floats(min_value=0.05, max_value=1.5))
    alpha = float(np.max(np.linalg.eigvals(a0 + a1).real))
    return a0 - (alpha + c) * np.eye(n), a1


@pytest.mark.slow
@settings(max_examples=60, deadline=None, database=None, suppress_health_check=[HealthCheck.too_slow])
@given(stable_systems())
def test_margin_brackets_spectral_sign_change(system: tuple[np.ndarray, np.ndarray]) -> None:
    A0, A1 = system
    res = exact_delay_margin(A0, A1)
    assert res.status in ("finite", "delay-independent")
    if res.status == "delay-independent":
        for h in (1.0, 10.0):
            assert spectral_abscissa(A0, A1, [h]) < 0
        # Independent frequency-domain test (Chen & Latchman 1995): stable
        # independently of delay iff A0 Hurwitz and ρ((jωI - A0)^{-1} A1) < 1.
        assert np.max(np.linalg.eigvals(A0).real) < 0
        assert max_gain_spectral_radius(A0, A1) < 1 + 1e-9
        return
    # At the crossing 1/z ∈ σ((jω*I - A0)^{-1} A1) with |z| = 1.
    assert gain_spectral_radius(A0, A1, res.omega) >= 1 - 1e-9
    h = res.margin
    # Filter degenerate draws: tangential crossings, a second crossing within
    # 2 % (the pair could come back), and huge delays (slow to discretise).
    others = [d for c in res.crossings for d in c.delays_up_to(1.02 * h) if d > h * (1 + 1e-12)]
    assume(res.direction == 1 and not others and h * spread(A0, A1) <= 120.0)
    assume(res.root_velocity.real * 0.02 * h > 1e-6)
    assert spectral_abscissa(A0, A1, [0.98 * h]) < 0
    assert spectral_abscissa(A0, A1, [1.02 * h]) > 0
    # The critical root really is on the axis at h*.
    roots = rightmost_roots(A0, A1, [h])
    assert abs(roots.spectral_abscissa) < 1e-9
    assert abs(abs(roots.roots[0].imag) - res.omega) < 1e-6 * (1 + res.omega)


@pytest.mark.slow
@settings(max_examples=15, deadline=None, database=None, suppress_health_check=[HealthCheck.too_slow])
@given(stable_systems())
def test_exact_method_agrees_with_independent_scan(system: tuple[np.ndarray, np.ndarray]) -> None:
    A0, A1 = system
    res = exact_delay_margin(A0, A1)
    assume(res.status == "finite" and res.direction == 1 and res.margin * spread(A0, A1) <= 60.0)
    h = res.margin
    assume(not [d for c in res.crossings for d in c.delays_up_to(1.2 * h) if d > h * (1 + 1e-12)])
    scan = exact_delay_margin(A0, A1, method="spectral-scan", h_max=1.2 * h, n_scan=40)
    assert scan.status == "finite"
    assert abs(scan.margin - h) <= 10 * scan.tolerance
    assert math.isclose(scan.omega, res.omega, rel_tol=1e-6)


# --------------------------------------------------------------------------
# (vi) several delays along a ray
# --------------------------------------------------------------------------


def test_two_delays_with_zero_second_matrix_matches_single() -> None:
    mats = [BENCH_A1, np.zeros((2, 2))]
    auto = exact_delay_margin(BENCH_A0, mats, ratios=[1.0, 0.7])
    assert auto.method == "kronecker-qep"  # the zero term is merged away
    assert math.isclose(auto.margin, BENCH_MARGIN, rel_tol=1e-11)
    assert auto.delays == pytest.approx((BENCH_MARGIN, 0.7 * BENCH_MARGIN), rel=1e-11)
    scan = exact_delay_margin(BENCH_A0, mats, ratios=[1.0, 0.7], method="spectral-scan")
    assert scan.method == "spectral-scan"
    assert abs(scan.margin - BENCH_MARGIN) <= 10 * scan.tolerance


@pytest.mark.slow
def test_two_delays_with_tiny_second_matrix_is_continuous() -> None:
    # A genuine two-delay system (no merging) next to the benchmark.
    eps = 1e-7
    res = exact_delay_margin(BENCH_A0, [BENCH_A1, eps * np.eye(2)], ratios=[1.0, 0.5])
    assert res.method == "spectral-scan" and res.status == "finite"
    assert abs(res.margin - BENCH_MARGIN) < 1e-4


def test_equal_ratios_are_merged() -> None:
    half = 0.5 * BENCH_A1
    res = exact_delay_margin(BENCH_A0, [half, half], ratios=[2.0, 2.0])
    assert res.method == "kronecker-qep"
    assert math.isclose(res.margin, BENCH_MARGIN / 2.0, rel_tol=1e-11)


def test_zero_ratio_joins_a0() -> None:
    # ẋ = -0.5x + (-0.4)x(t-0) - 2x(t-h) is ẋ = -0.9x - 2x(t-h).
    res = exact_delay_margin([[-0.5]], [[[-0.4]], [[-2.0]]], ratios=[0.0, 1.0])
    assert math.isclose(res.margin, scalar_margin(0.9, 2.0), rel_tol=1e-10)


def test_commensurate_two_delays_closed_form() -> None:
    # s + 0.5 + e^{-sh} + 0.5 e^{-2sh} = 0 on s = jω, z = e^{-jφ}:
    # Re: 0.5 + cos φ + 0.5 cos 2φ = cos φ (1 + cos φ) = 0 → φ = π/2 (ω = 1)
    # or φ = π (ω = 0, not a root).  Hence h* = (π/2)/1.
    res = exact_delay_margin([[-0.5]], [[[-1.0]], [[-0.5]]], ratios=[1.0, 2.0])
    assert res.method == "spectral-scan" and res.status == "finite"
    assert abs(res.margin - math.pi / 2) <= 10 * res.tolerance
    assert math.isclose(res.omega, 1.0, rel_tol=1e-8)
    assert res.direction == 1


def test_scan_inconclusive_is_not_a_claim() -> None:
    # s + 1 + e^{-sh} + 0.5 e^{-2sh}: Re part 1 + c + 0.5(2c² - 1) > 0 for all
    # c = cos φ, so no crossing ever; the scan must not claim a margin.
    res = exact_delay_margin([[-1.0]], [[[-1.0]], [[-0.5]]], ratios=[1.0, 2.0], h_max=5.0, n_scan=20)
    assert res.status == "inconclusive"
    assert math.isnan(res.margin)
    assert "h_max" in res.reason


# --------------------------------------------------------------------------
# the spectral method on its own
# --------------------------------------------------------------------------


@pytest.mark.parametrize(("a", "b", "h"), [(1.0, 2.0, 1.0), (0.5, 1.0, 3.0), (-0.2, 1.0, 0.5), (2.0, 1.0, 5.0)])
def test_rightmost_root_matches_lambert_w(a: float, b: float, h: float) -> None:
    # s = W0(-b h e^{a h}) / h - a: the principal branch is the rightmost root.
    expected = complex(scipy.special.lambertw(-b * h * math.exp(a * h), 0)) / h - a
    r = rightmost_roots([[-a]], [[-b]], [h])
    assert isinstance(r, RightmostRoots)
    assert bool(r.converged[0])
    assert abs(r.roots[0] - complex(expected.real, abs(expected.imag))) < 1e-11
    assert math.isclose(r.spectral_abscissa, expected.real, rel_tol=1e-10, abs_tol=1e-12)


def test_refined_roots_independent_of_n_nodes() -> None:
    coarse = rightmost_roots(BENCH_A0, BENCH_A1, [3.0], n_nodes=16, n_roots=4)
    fine = rightmost_roots(BENCH_A0, BENCH_A1, [3.0], n_nodes=80, n_roots=4)
    assert coarse.n_nodes == 16 and fine.n_nodes == 80
    assert np.allclose(coarse.roots[:4], fine.roots[:4], atol=1e-12)
    assert np.all(fine.residuals[:4] < 1e-13)


def test_no_delay_is_plain_eigenvalues() -> None:
    r = rightmost_roots(BENCH_A0, BENCH_A1, [0.0])
    assert r.n_nodes == 0
    assert np.allclose(np.sort(r.roots.real), np.sort(np.linalg.eigvals(BENCH_A0 + BENCH_A1).real))


def test_results_are_immutable() -> None:
    res = exact_delay_margin(BENCH_A0, BENCH_A1)
    assert isinstance(res, DelayMarginResult) and isinstance(res.crossings[0], DelayCrossing)
    with pytest.raises(dataclasses.FrozenInstanceError):
        res.margin = 1.0  # type: ignore[misc]
    r = rightmost_roots(BENCH_A0, BENCH_A1, [1.0])
    with pytest.raises(ValueError):
        r.roots[0] = 0.0


# --------------------------------------------------------------------------
# validation
# --------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("kwargs", "error", "fragment"),
    [
        (dict(A0=[[1.0, 2.0]], A_delayed=[[1.0]]), DimensionError, "got shape (1, 2)"),
        (dict(A0=[1.0, 2.0], A_delayed=[[1.0]]), DimensionError, "expected a square 2-D matrix"),
        (dict(A0=np.zeros((0, 0)), A_delayed=np.zeros((0, 0))), DimensionError, "at least a 1x1"),
        (dict(A0=BENCH_A0, A_delayed=[[1.0]]), DimensionError, "expected shape (2, 2) to match A0, got (1, 1)"),
        (dict(A0=BENCH_A0, A_delayed=[BENCH_A1, np.eye(3)]), DimensionError, "A_delayed[1]"),
        (dict(A0=[[math.nan]], A_delayed=[[1.0]]), SpecError, "finite"),
        (dict(A0=[[-1.0]], A_delayed=[[math.inf]]), SpecError, "finite"),
        (dict(A0=[[-1.0 + 1j]], A_delayed=[[1.0]]), SpecError, "real matrix"),
        (dict(A0=[[-1.0]], A_delayed=[]), SpecError, "at least one delayed matrix"),
        (dict(A0=[[-1.0]], A_delayed=[[-2.0]], ratios=[-1.0]), SpecError, "expected a value >= 0, got -1.0"),
        (dict(A0=[[-1.0]], A_delayed=[[-2.0]], ratios=[math.nan]), SpecError, "finite"),
        (dict(A0=[[-1.0]], A_delayed=[[-2.0]], ratios=[1.0, 2.0]), DimensionError, "expected 1 value(s)"),
        (dict(A0=[[-1.0]], A_delayed=[[-2.0]], ratios=[0.0]), SpecError, "at least one positive"),
        (dict(A0=[[-1.0]], A_delayed=[[[-2.0]], [[-1.0]]]), SpecError, "expected 2 ratios"),
        (
            dict(A0=[[-1.0]], A_delayed=[[[-2.0]], [[-1.0]]], ratios=[1.0, 2.0], method="exact"),
            SpecError,
            "one distinct delay",
        ),
        (dict(A0=[[-1.0]], A_delayed=[[-2.0]], method="magic"), SpecError, "'magic'"),
        (dict(A0=[[-1.0]], A_delayed=[[-2.0]], h_max=-1.0), SpecError, "h_max"),
        (dict(A0=[[-1.0]], A_delayed=[[-2.0]], n_scan=0), SpecError, "n_scan"),
        (dict(A0=[[-1.0]], A_delayed=[[-2.0]], scan_tol=0.0), SpecError, "scan_tol"),
        (dict(A0=[[-1.0]], A_delayed=[[-2.0]], n_nodes=2), SpecError, "n_nodes"),
    ],
)
def test_exact_delay_margin_validation(kwargs: dict, error: type[Exception], fragment: str) -> None:
    with pytest.raises(error) as info:
        exact_delay_margin(**kwargs)
    assert fragment in str(info.value)


@pytest.mark.parametrize(
    ("delays", "error", "fragment"),
    [
        ([-1.0], SpecError, "delays[0]: expected a value >= 0"),
        ([math.inf], SpecError, "finite"),
        ([1.0, 2.0], DimensionError, "expected 1 value(s), one per delayed matrix, got 2"),
        ("abc", SpecError, "non-negative reals"),
    ],
)
def test_rightmost_roots_validation(delays: object, error: type[Exception], fragment: str) -> None:
    with pytest.raises(error) as info:
        rightmost_roots([[-1.0]], [[-2.0]], delays)
    assert fragment in str(info.value)


def test_validation_errors_are_value_errors() -> None:
    # Callers that do not know the toolbox can catch ValueError.
    with pytest.raises(ValueError):
        exact_delay_margin([[1.0, 2.0]], [[1.0]])
    with pytest.raises(SpecError) as info:
        rightmost_roots([[-1.0]], [[-2.0]], [1.0], n_roots=0)
    assert info.value.field == "n_roots"
