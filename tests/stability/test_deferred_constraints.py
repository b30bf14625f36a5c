"""wu2025 §3.1 (stability.deferred_constraints): the shifting function (10) and the UNTF (12)–(14),
against closed forms, finite differences and the properties the paper states (Remark 1)."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from stability.deferred_constraints import (ShiftingFunction, constraint_transform, constraint_transform_bound_rate,
                                            constraint_transform_gradient, inverse_constraint_transform, iota_limit)
from stability.errors import SpecError


@pytest.mark.parametrize("order", [1, 2, 3])
def test_shifting_function_has_remark_1s_properties(order):
    h = ShiftingFunction(T_star=3.0, iota=0.2, order=order)
    t = np.linspace(0.0, 5.0, 5001)
    values = h(t)
    assert values[0] == pytest.approx(0.2) and np.all(np.diff(values) >= 0) and np.all(values[t >= 3.0] == 1.0)
    # C^{n+1}: derivatives 1..n+1 tend to 0 at T* from the left (they are 0 after), the (n+2)-th jumps
    for k in range(1, order + 2):
        assert abs(float(h.derivative(3.0 - 1e-9, k))) < 1e-6
    assert abs(float(h.derivative(3.0 - 1e-12, order + 2))) > 0.1
    # each derivative is the finite difference of the one below
    for k in range(1, order + 3):
        mid = np.linspace(0.1, 2.9, 29)
        step = 1e-6
        fd = (h.derivative(mid + step, k - 1) - h.derivative(mid - step, k - 1)) / (2 * step)
        np.testing.assert_allclose(h.derivative(mid, k), fd, rtol=1e-5, atol=1e-6)


def test_no_deferral_is_the_special_case_iota_one():
    h = ShiftingFunction(T_star=3.0, iota=1.0, order=2)
    assert np.all(h(np.linspace(0, 5, 11)) == 1.0) and np.all(h.derivative(np.linspace(0, 5, 11)) == 0.0)


def test_iota_limit_puts_the_shifted_state_inside():
    lower0, upper0 = np.array([1.7 - 0.3, 2.1 - 0.3]), np.array([2.3, 2.1])  # §4's bounds at t = 0
    state0 = np.array([3.0, -2.2])
    limit = iota_limit(lower0, upper0, state0)
    s = 0.999 * limit * state0
    assert np.all((s > -lower0) & (s < upper0))
    s = 1.001 * limit * state0
    assert not np.all((s > -lower0) & (s < upper0))
    with pytest.raises(SpecError, match="bounds"):
        iota_limit([0.0], [1.0], [1.0])


@settings(max_examples=200, deadline=None)
@given(st.floats(0.1, 10), st.floats(0.1, 10), st.floats(-1e3, 1e3, allow_subnormal=True))
def test_iota_limit_is_in_the_unit_interval_for_any_state(lower0, upper0, state0):
    # a subnormal state overflows the ratio (CI found 5e-324); the limit is then 1, not a warning
    limit = float(iota_limit([lower0], [upper0], [state0])[0])
    assert 0 < limit <= 1
    assert -lower0 < 0.999 * limit * state0 < upper0


@settings(max_examples=200, deadline=None)
@given(st.floats(0.1, 10), st.floats(0.1, 10), st.floats(-0.999, 0.999))
def test_transform_inverse_gradient_and_blow_up(lower, upper, fraction):
    s = fraction * (upper if fraction > 0 else lower)
    S = float(constraint_transform(s, lower, upper))
    assert float(inverse_constraint_transform(S, lower, upper)) == pytest.approx(s, rel=1e-9, abs=1e-12)
    assert math.copysign(1.0, S) == math.copysign(1.0, s) or s == 0
    h = 1e-7 * min(lower, upper)
    if -lower < s - h and s + h < upper:
        fd = (constraint_transform(s + h, lower, upper) - constraint_transform(s - h, lower, upper)) / (2 * h)
        assert float(constraint_transform_gradient(s, lower, upper)) == pytest.approx(float(fd), rel=1e-5)


@pytest.mark.parametrize("lower, upper", [(1.7, 2.3), (2.0, 2.0), (5.0, 0.5)])
def test_transform_is_unbounded_exactly_at_the_bounds(lower, upper):
    gaps = np.logspace(-1, -9, 9)
    near_upper = constraint_transform(upper - gaps * upper, lower, upper)
    near_lower = constraint_transform(-lower + gaps * lower, lower, upper)
    # grows like 1/gap: each decade closer multiplies S by about 10, without bound
    assert np.all(np.diff(near_upper) > 0) and near_upper[-1] > 1e8 * min(lower, upper) / 2
    assert np.all(np.diff(near_lower) < 0) and near_lower[-1] < -1e8 * min(lower, upper) / 2
    np.testing.assert_allclose(near_upper[1:] / near_upper[:-1], 10.0, rtol=0.2)
    assert constraint_transform(upper, lower, upper) == np.inf and constraint_transform(-lower, lower, upper) == -np.inf
    assert constraint_transform(upper + 1.0, lower, upper) == np.inf


def test_unconstrained_symmetric_and_constant_bounds_are_special_cases():
    s = np.linspace(-3, 3, 13)
    np.testing.assert_array_equal(constraint_transform(s, np.inf, np.inf), s)  # no constraint: S = s
    big = constraint_transform(s, 1e9, 1e9)
    np.testing.assert_allclose(big, s, rtol=1e-8)
    symmetric = constraint_transform(s[np.abs(s) < 2], 2.0, 2.0)
    np.testing.assert_allclose(symmetric, -symmetric[::-1])  # odd for symmetric bounds
    assert np.all(constraint_transform_bound_rate(s[np.abs(s) < 2], 2.0, 2.0, 0.0, 0.0) == 0.0)


def test_bound_rate_is_the_time_derivative_along_moving_bounds():
    # §4's angle bounds of φ: C_lower = 1.7 − 0.3cos(πt/3), C_upper = 2.3 + 0.5 sin(πt), s fixed
    lower = lambda t: 1.7 - 0.3 * np.cos(np.pi * t / 3)  # noqa: E731
    upper = lambda t: 2.3 + 0.5 * np.sin(np.pi * t)  # noqa: E731
    lower_rate = lambda t: 0.1 * np.pi * np.sin(np.pi * t / 3)  # noqa: E731
    upper_rate = lambda t: 0.5 * np.pi * np.cos(np.pi * t)  # noqa: E731
    t, step, s = np.linspace(0.0, 6.0, 61), 1e-6, 0.8
    fd = (constraint_transform(s, lower(t + step), upper(t + step)) - constraint_transform(s, lower(t - step), upper(t - step))) / (2 * step)
    np.testing.assert_allclose(constraint_transform_bound_rate(s, lower(t), upper(t), lower_rate(t), upper_rate(t)), fd,
                               rtol=1e-5, atol=1e-8)
