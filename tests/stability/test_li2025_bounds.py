"""li2025's settling-time numbers (stability.li2025_bounds) against independent computations.

* the estimator's bound π m/(2√(CD)) against a numerical integration of the error dynamics
  ė = −C sig^{1−1/m}(e) − D sig^{1+1/m}(e) (li2025 (17)) from large e(0): the time to reach 1e-6 stays
  below the bound and approaches it as e(0) grows, by the two tails ∫ outside [1e-6, e(0)] written out;
* Lemma 1's constants against V̇ = e·ė evaluated directly;
* Theorem 3's α, β against Lemma 4 on random sliding vectors (and its equality cases), its time against
  the hand formula 2/(αϖ(p2 − 1)) + 2/(βϖ(1 − q2)), the printed formula at half of it.
"""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from stability.errors import SpecError
from stability.li2025_bounds import (
    estimator_lemma1_constants,
    estimator_settling,
    estimator_settling_times,
    theorem3_alpha_beta,
    theorem3_numbers,
)
from stability.li2025_problem import LI2025_PROBLEM, UavGains, UgvGains

TARGET = 1e-6


def _time_to_target(C: float, D: float, m: float, e0: float) -> float:
    """Integrate ė = −C e^{1−1/m} − D e^{1+1/m} (e > 0) from e0 until e = TARGET."""
    def rate(_t, e):
        x = max(e[0], 0.0)
        return [-C * x ** (1.0 - 1.0 / m) - D * x ** (1.0 + 1.0 / m)]

    def reached(_t, e):
        return e[0] - TARGET
    reached.terminal, reached.direction = True, -1
    solution = solve_ivp(rate, (0.0, 100.0), [e0], method="DOP853", events=reached, rtol=1e-11, atol=1e-15)
    assert solution.status == 1, solution.message
    return float(solution.t_events[0][0])


def _tails(C: float, D: float, m: float, e0: float) -> float:
    """Upper bound of the time spent outside [TARGET, e0] from e = ∞ to 0 (each tail under one term alone)."""
    return m / (D * e0 ** (1.0 / m)) + m * TARGET ** (1.0 / m) / C


@pytest.mark.parametrize(("C", "D", "m"), [(3.0, 0.5, 2.0), (2.0, 0.5, 2.0), (2.2, 1.2, 2.0), (1.0, 2.0, 1.0),
                                           (0.7, 3.0, 1.5)])
def test_estimator_bound_against_integration(C, D, m) -> None:
    bound = estimator_settling(UavGains(C=(C, C, C), D=(D, D, D), m=m))["x"].bound
    assert bound == pytest.approx(math.pi * m / (2 * math.sqrt(C * D)), rel=1e-14)
    times = [_time_to_target(C, D, m, e0) for e0 in (1e1, 1e3, 1e6)]
    assert times[0] < times[1] < times[2] < bound
    gaps = [bound - t for t in times]
    assert gaps[0] > gaps[1] > gaps[2]
    # the whole gap is the time spent outside [1e-6, e0]: at most the tails, and the tails vanish as e0 → ∞
    assert gaps[2] <= _tails(C, D, m, 1e6) * (1 + 1e-6) and gaps[2] < 0.02 * bound


def test_section51_estimator_times() -> None:
    times = estimator_settling_times(LI2025_PROBLEM.uav)
    expected = {name: math.pi * 2.0 / (2 * math.sqrt(C * D))
                for name, C, D in (("x", 3.0, 0.5), ("y", 2.0, 0.5), ("theta", 2.2, 1.2))}
    assert list(times) == ["x", "y", "theta"] and times == pytest.approx(expected, rel=1e-14)
    assert max(times.values()) == pytest.approx(math.pi, rel=1e-14)  # T_s is y's: C_y D_y = 1
    for r in estimator_settling(LI2025_PROBLEM.uav).values():
        assert r.residual == 0.0 and r.conservatism == pytest.approx(1.0, rel=1e-9)


def test_lemma1_constants_against_the_derivative_of_V() -> None:
    rng = np.random.default_rng(7)
    for C, D, m in ((3.0, 0.5, 2.0), (1.3, 0.2, 1.0), (0.4, 5.0, 3.5)):
        a, b, c = estimator_lemma1_constants(C, D, m)
        assert c == 1 + 1 / (2 * m)
        for e in rng.uniform(-50.0, 50.0, 20):
            v, e_dot = e * e / 2, -C * np.sign(e) * abs(e) ** (1 - 1 / m) - D * np.sign(e) * abs(e) ** (1 + 1 / m)
            assert e * e_dot == pytest.approx(-a * v ** c - b * v ** (2 - c), rel=1e-12)


def test_estimator_rejects_m_below_one() -> None:
    with pytest.raises(SpecError, match="^m: expected a finite number >= 1, got 0.5"):
        estimator_lemma1_constants(1.0, 1.0, 0.5)


def test_theorem3_alpha_beta_against_lemma4() -> None:
    alpha2, beta2, p2, q2, n = 2.0, 1.0, 1.1, 1 / 3, 6
    alpha, beta = theorem3_alpha_beta(alpha2, beta2, p2, q2, n)
    assert alpha == pytest.approx(alpha2 * n ** ((1 - p2) / 2) * 2 ** ((p2 + 1) / 2), rel=1e-15)
    assert beta == pytest.approx(beta2 * 2 ** ((q2 + 1) / 2), rel=1e-15)
    P, Q = (p2 + 1) / 2, (q2 + 1) / 2
    rng = np.random.default_rng(3)
    for s in rng.normal(size=(200, n)) * rng.uniform(0.01, 100.0, size=(200, 1)):
        v = 0.5 * float(s @ s)
        assert alpha2 * np.sum(np.abs(s) ** (p2 + 1)) >= alpha * v ** P * (1 - 1e-12)
        assert beta2 * np.sum(np.abs(s) ** (q2 + 1)) >= beta * v ** Q * (1 - 1e-12)
    # the equality cases: all components equal (power mean, P > 1), one component (Q < 1)
    equal, single = np.full(n, 0.7), np.eye(n)[0] * 0.7
    assert alpha2 * np.sum(equal ** (p2 + 1)) == pytest.approx(alpha * (0.5 * equal @ equal) ** P, rel=1e-12)
    assert beta2 * np.sum(single ** (q2 + 1)) == pytest.approx(beta * (0.5 * single @ single) ** Q, rel=1e-12)


def test_theorem3_time_against_the_hand_formula() -> None:
    g = UgvGains()
    for varpi in (0.2, 0.5, 0.9):
        r = theorem3_numbers(g, 3, varpi)
        alpha = 2.0 * 6 ** (-0.05) * 2 ** 1.05
        beta = 2 ** (2 / 3)
        assert (r.alpha, r.beta) == pytest.approx((alpha, beta), rel=1e-14)
        assert (r.p, r.q, r.n_components, r.varpi) == (pytest.approx(1.05), pytest.approx(2 / 3), 6, varpi)
        ours = 2 / (alpha * varpi * 0.1) + 2 / (beta * varpi * (2 / 3))
        assert r.t_max == pytest.approx(ours, rel=1e-13)
        assert r.t_printed == pytest.approx(1 / (alpha * varpi * 0.1) + 1 / (beta * varpi * (2 / 3)), rel=1e-13)
        assert r.t_max == pytest.approx(2 * r.t_printed, rel=1e-13)
    assert theorem3_numbers(g, 3, 0.5).t_max == pytest.approx(14.3444362, rel=1e-8)


def test_theorem3_time_covers_its_comparison_system() -> None:
    # V̇ = −αV^P − βV^Q (ζ = 0) from a large V0 reaches 1e-9 before Lemma 3's time (ϖ only adds margin)
    r = theorem3_numbers(UgvGains(), 3, 0.5)
    rate = lambda _t, v: [-r.alpha * max(v[0], 0) ** r.p - r.beta * max(v[0], 0) ** r.q]  # noqa: E731
    reached = lambda _t, v: v[0] - 1e-9  # noqa: E731
    reached.terminal = True
    solution = solve_ivp(rate, (0.0, 1e3), [1e8], events=reached, rtol=1e-10, atol=1e-14)
    assert solution.status == 1 and solution.t_events[0][0] < r.settling.comparison_time <= r.t_max * r.varpi


@pytest.mark.parametrize(("args", "field"), [((3, 0.0), "varpi"), ((3, 1.5), "varpi"), ((0, 0.5), "n_ugv"),
                                              ((True, 0.5), "n_ugv"), ((2.0, 0.5), "n_ugv")])
def test_theorem3_bad_input(args, field) -> None:
    with pytest.raises(SpecError, match=f"^{field}:"):
        theorem3_numbers(UgvGains(), *args)
