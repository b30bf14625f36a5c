"""IT2 fuzzy systems (sims.it2_fuzzy): memberships, the unnormalised type reduction (6), the
adaptation law (22), and that the regressor can represent a smooth function (least squares)."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sims.it2_fuzzy import IT2FuzzySystem
from stability.errors import DimensionError, SpecError

PAPER = dict(centres=[20.0, 10.0, 0.0, -10.0, -20.0], lower_height=0.5, upper_height=0.8, lower_width=2.0,
             upper_width=4.0)


@settings(max_examples=100, deadline=None)
@given(st.lists(st.floats(-30, 30), min_size=3, max_size=3))
def test_lower_membership_never_exceeds_upper_and_both_in_unit_interval(c):
    fls = IT2FuzzySystem(**PAPER, n_inputs=3)
    lower, upper = fls.memberships(c)
    assert np.all(0 <= lower) and np.all(lower <= upper) and np.all(upper < 1)
    mu = fls.basis(c)
    assert np.all(mu[:5] <= mu[5:])  # h_lower <= h_upper, rule by rule


def test_type_reduction_is_the_printed_sum():
    fls = IT2FuzzySystem(**PAPER, n_inputs=2)
    rng = np.random.default_rng(0)
    left, right = rng.normal(size=5), rng.normal(size=5)
    c = np.array([1.5, -3.0])
    # h^m = Π_n £^m_n: the height enters once per input
    h_lower = [(0.5 * np.exp(-0.5 * ((c - k) / 2.0) ** 2)).prod() for k in PAPER["centres"]]
    h_upper = [(0.8 * np.exp(-0.5 * ((c - k) / 4.0) ** 2)).prod() for k in PAPER["centres"]]
    expected = 0.5 * sum(hl * yl + hu * yr for hl, hu, yl, yr in zip(h_lower, h_upper, left, right))
    assert float(fls.output(np.concatenate([left, right]), c)) == pytest.approx(expected, rel=1e-14)


def test_the_regressor_represents_a_smooth_function_by_least_squares():
    # Universal approximation in practice: with centres every 2 units, a smooth function on [-8, 8]
    # is fitted by the linear-in-λ output to a small error.
    fls = IT2FuzzySystem(centres=np.arange(-10.0, 10.5, 2.0), lower_height=0.5, upper_height=0.8,
                         lower_width=1.0, upper_width=2.0, n_inputs=1)
    x = np.linspace(-8, 8, 400)[:, None]
    target = np.sin(x[:, 0]) + 0.1 * x[:, 0] ** 2
    Phi = fls.basis(x)
    weights, *_ = np.linalg.lstsq(Phi, target, rcond=None)
    assert np.abs(fls.output(weights, x) - target).max() < 0.05


def test_adaptation_law_and_bad_input():
    fls = IT2FuzzySystem(**PAPER, n_inputs=3)
    c, weights = np.zeros(3), np.ones(10)
    rate = fls.adaptation_rate(weights, c, 2.0, gain=3.0, leakage=0.2)
    np.testing.assert_allclose(rate, 3.0 * (2.0 * fls.basis(c) - 0.2 * weights))
    with pytest.raises(SpecError, match="lower_height"):
        IT2FuzzySystem(**{**PAPER, "lower_height": 0.9}, n_inputs=3)
    with pytest.raises(SpecError, match="lower_width"):
        IT2FuzzySystem(**{**PAPER, "lower_width": 5.0}, n_inputs=3)
    with pytest.raises(DimensionError, match="c: expected shape"):
        fls.basis([0.0, 0.0])
    with pytest.raises(DimensionError, match="weights"):
        fls.output(np.ones(9), c)
    with pytest.raises(SpecError, match="gain"):
        fls.adaptation_rate(weights, c, 1.0, gain=0.0, leakage=0.2)
