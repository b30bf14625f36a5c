"""The LKF builder against independent computations.

* the derivative identities (4)–(5) of docs/derivations/lkf.md, checked on a
  simulated trajectory by finite differences of V computed by quadrature;
* the Bessel–Legendre bound (7) holds along that trajectory;
* dimension and validation errors.
"""

from fractions import Fraction

import numpy as np
import pytest
from numpy.polynomial import legendre

from lmi_design.conditions import evaluate_float
from lmi_design.lkf import DelaySystem, InputBound, LKFChoice, NormBoundedUncertainty, build_lkf_conditions
from lmi_design.solve import solve_conditions
from stability.errors import DimensionError, SpecError

A0 = np.array([[-2.0, 0.0], [0.0, -0.9]])
A1 = np.array([[-1.0, 0.0], [-1.0, -1.0]])


def _simulate(h: float, dt: float, t_end: float) -> tuple[np.ndarray, np.ndarray]:
    """RK4 method of steps with h/dt integer and constant initial history."""
    lag = int(round(h / dt))
    steps = int(round(t_end / dt))
    x = np.zeros((steps + lag + 1, 2))
    x[: lag + 1] = [1.0, -0.5]
    half = np.zeros_like(x)  # delayed values at half steps, by linear interpolation of a fine grid
    for k in range(lag, lag + steps):
        xd0, xd1 = x[k - lag], x[k - lag + 1]
        xdm = 0.5 * (xd0 + xd1)
        f = lambda y, d: A0 @ y + A1 @ d
        k1 = f(x[k], xd0)
        k2 = f(x[k] + dt / 2 * k1, xdm)
        k3 = f(x[k] + dt / 2 * k2, xdm)
        k4 = f(x[k] + dt * k3, xd1)
        x[k + 1] = x[k] + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    del half
    t = (np.arange(steps + lag + 1) - lag) * dt
    return t, x


def _trapezoid(values: np.ndarray, dt: float) -> np.ndarray:
    return dt * (values[0] / 2 + values[1:-1].sum(axis=0) + values[-1] / 2)


@pytest.mark.parametrize("order", [0, 1, 2])
def test_derivative_of_V_matches_the_lmi_terms(order: int) -> None:
    """Finite differences of V along a trajectory equal ζᵀΦ₀ζ − h∫ẋᵀRẋ (identity before the bound)."""
    h, dt = 1.0, 1e-3
    choice = LKFChoice("bessel-legendre", order=order)
    system = DelaySystem(A0, (A1,), (h,))
    conditions = build_lkf_conditions(system, choice)
    rng = np.random.default_rng(order)
    values = {}
    for variable in conditions.variables:
        sample = rng.standard_normal((variable.rows, variable.cols))
        values[variable.name] = sample @ sample.T + np.eye(variable.rows)
    t, x = _simulate(h, dt, 3.0)
    lag = int(round(h / dt))
    xdot = np.gradient(x, dt, axis=0)
    s_grid = np.linspace(-1.0, 1.0, lag + 1)  # u = (2(s − t) + h)/h over the window

    def state(k: int):
        window = x[k - lag : k + 1]
        omegas = [
            _trapezoid(legendre.legval(s_grid, np.eye(order + 1)[j])[:, None] * window, dt) / h for j in range(order)
        ]
        zeta = np.concatenate([x[k], x[k - lag], *omegas])
        xi = np.concatenate([x[k], *omegas])
        weights = (np.arange(lag + 1) * dt)[:, None]  # s − t + h
        double = h * _trapezoid(weights * np.einsum("ij,jk,ik->i", xdot[k - lag : k + 1], values["R1"], xdot[k - lag : k + 1])[:, None], dt)[0]
        single = _trapezoid(np.einsum("ij,jk,ik->i", window, values["S1"], window)[:, None], dt)[0]
        V = xi @ values["P"] @ xi + single + h * 0 + double
        integral = _trapezoid(np.einsum("ij,jk,ik->i", xdot[k - lag : k + 1], values["R1"], xdot[k - lag : k + 1])[:, None], dt)[0]
        return zeta, V, integral

    phi = evaluate_float(conditions.conditions[-1], values)
    # Φ without the Bessel–Legendre terms: add them back, then subtract h∫ẋᵀRẋ explicitly.
    from lmi_design.lkf import _Layout, _chi

    layout = _Layout(system, order)
    bessel = sum(
        (2 * k + 1) * np.array(_chi(layout, 0, k).T @ np.asarray(values["R1"], dtype=object) @ _chi(layout, 0, k), dtype=float)
        for k in range(order + 1)
    )
    phi_identity = phi + bessel
    for k in range(3 * lag, 3 * lag + 200, 40):
        zeta, V_now, integral = state(k)
        _, V_next, _ = state(k + 1)
        _, V_prev, _ = state(k - 1)
        dV = (V_next - V_prev) / (2 * dt)
        predicted = zeta @ phi_identity @ zeta - h * integral
        assert dV == pytest.approx(predicted, rel=2e-3, abs=2e-3)
        # The Bessel–Legendre bound (7): V̇ ≤ ζᵀΦζ along the trajectory.
        assert dV <= zeta @ phi @ zeta + 2e-3 * (1 + abs(dV))


def test_phi_size_and_names() -> None:
    system = DelaySystem(A0, (A1, 0.5 * A1), (1.0, 2.0))
    conditions = build_lkf_conditions(system, LKFChoice("bessel-legendre", order=2))
    names = [c.name for c in conditions.conditions]
    assert names == ["P>0", "S1>0", "R1>0", "S2>0", "R2>0", "Phi<0"]
    # ζ = x, x(t−h1), x(t−h2), 2 projections per delay
    assert conditions.conditions[-1].size == 2 * (1 + 2 + 4)
    assert conditions.variable("P").rows == 2 * (1 + 4)


def test_factors_are_exact_rationals() -> None:
    system = DelaySystem(A0, (A1,), (0.1,))
    conditions = build_lkf_conditions(system, LKFChoice("wirtinger"))
    term = conditions.conditions[-1].terms[0]
    entries = set(term.right.ravel())
    # 1/h with h the float nearest 0.1, exactly
    assert Fraction(1) / Fraction(0.1) in entries
    assert all(isinstance(v, Fraction) for v in term.left.ravel())


def test_uncertainty_and_input_add_multipliers() -> None:
    system = DelaySystem(
        A0, (A1,), (1.0,),
        uncertainty=NormBoundedUncertainty(0.1 * np.eye(2), np.eye(2), (np.eye(2),)),
        input_bound=InputBound(np.eye(2), np.zeros((2, 2)), (0.1 * np.eye(2),)),
    )
    conditions = build_lkf_conditions(system, LKFChoice("jensen"))
    assert {v.name for v in conditions.variables} >= {"eps_uncertainty", "lambda_input"}
    assert conditions.conditions[-1].size == 2 * 4


def test_uncertainty_reduces_the_certified_delay() -> None:
    nominal = DelaySystem(A0, (A1,), (4.0,))
    uncertain = DelaySystem(A0, (A1,), (4.0,), uncertainty=NormBoundedUncertainty(0.5 * np.eye(2), np.eye(2)))
    assert solve_conditions(build_lkf_conditions(nominal, LKFChoice("jensen"))).strictly_feasible
    assert not solve_conditions(build_lkf_conditions(uncertain, LKFChoice("jensen"))).strictly_feasible


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"A0": [[1, 2, 3]], "A_delayed": ([[1]],), "delays": (1.0,)}, "system.A"),
        ({"A0": np.eye(2), "A_delayed": (np.eye(3),), "delays": (1.0,)}, "system.Ad[0]"),
        ({"A0": np.eye(2), "A_delayed": (np.eye(2),), "delays": (-1.0,)}, "system.h[0]"),
        ({"A0": np.eye(2), "A_delayed": (np.eye(2),), "delays": (1.0, 2.0)}, "system.h"),
        ({"A0": [[np.nan, 0], [0, 1]], "A_delayed": (np.eye(2),), "delays": (1.0,)}, "system.A[0][0]"),  # the entry (issue 19)
    ],
)
def test_bad_system_names_the_field(kwargs: dict, field: str) -> None:
    with pytest.raises(SpecError) as info:
        DelaySystem(**kwargs)
    assert info.value.field == field


def test_bad_lkf_choice() -> None:
    with pytest.raises(SpecError, match="lkf.inequality"):
        LKFChoice("jenson")
    with pytest.raises(SpecError, match="lkf.order"):
        LKFChoice("bessel-legendre", order=-1)
    with pytest.raises(SpecError, match="lkf.order"):
        LKFChoice("wirtinger", order=3)
    with pytest.raises(DimensionError):
        DelaySystem(np.eye(2), (np.eye(2),), (1.0,), uncertainty=NormBoundedUncertainty(np.eye(3), np.eye(3)))
