"""Conditions: exact and float evaluation agree, symmetry is structural, bad terms are refused."""

from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from lmi_design.conditions import ConditionSet, MatrixCondition, Term, Variable, evaluate_exact, evaluate_float
from lmi_design.formulation import to_coefficients, to_cvxpy


def _random_set(rng: np.random.Generator) -> ConditionSet:
    size = 4
    P = Variable("P", 3, 3, "symmetric")
    G = Variable("G", 3, 2, "full")
    eps = Variable("eps", 1, 1, "scalar")
    terms = (
        Term("P", rng.integers(-3, 4, (size, 3)) / 4, rng.integers(-3, 4, (size, 3)) / 8, hermitian=True),
        Term("G", rng.integers(-3, 4, (size, 3)) / 2, rng.integers(-3, 4, (size, 2)), hermitian=True),
        Term("eps", np.eye(size)[:, :2], np.eye(size)[:, :2], scale=-3),
        Term(None, np.eye(size), np.eye(size), scale=Fraction(-1, 3)),
    )
    return ConditionSet((P, G, eps), (MatrixCondition("M", size, terms, "negative"),))


def _random_values(conditions: ConditionSet, rng: np.random.Generator) -> dict:
    values = {}
    for variable in conditions.variables:
        sample = rng.standard_normal((variable.rows, variable.cols))
        values[variable.name] = sample + sample.T if variable.kind == "symmetric" else sample
    return values


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 10_000))
def test_exact_float_and_coefficient_evaluations_agree(seed: int) -> None:
    rng = np.random.default_rng(seed)
    conditions = _random_set(rng)
    values = _random_values(conditions, rng)
    exact = evaluate_exact(conditions.conditions[0], values)
    assert np.all(exact == exact.T)  # exactly symmetric, entry by entry
    as_float = np.array(exact, dtype=float)
    np.testing.assert_allclose(evaluate_float(conditions.conditions[0], values), as_float, atol=1e-12)
    data = to_coefficients(conditions)
    y = np.concatenate([_pack(v, values[v.name]) for v, _ in data.layout])
    affine = data.constants[0] + np.tensordot(y, data.coefficients[0], axes=1)
    np.testing.assert_allclose(affine, as_float, atol=1e-12)
    unpacked = data.unpack(y)
    for name, value in values.items():
        np.testing.assert_allclose(unpacked[name], value)


def _pack(variable: Variable, value: np.ndarray) -> np.ndarray:
    if variable.kind == "symmetric":
        rows, cols = np.triu_indices(variable.rows)
        return value[rows, cols]
    return value.ravel()


def test_cvxpy_expression_matches_exact_value() -> None:
    import cvxpy as cp

    from lmi_design.formulation import _cvxpy_matrix

    rng = np.random.default_rng(3)
    conditions = _random_set(rng)
    values = _random_values(conditions, rng)
    variables = {}
    for variable in conditions.variables:
        variables[variable.name] = cp.Variable((variable.rows, variable.cols), symmetric=variable.kind == "symmetric")
        variables[variable.name].value = values[variable.name]
    expression = _cvxpy_matrix(conditions.conditions[0], variables)
    exact = np.array(evaluate_exact(conditions.conditions[0], values), dtype=float)
    np.testing.assert_allclose(expression.value, exact, atol=1e-12)
    assert len(to_cvxpy(conditions).problem.constraints) == 2  # the condition and the trace normalisation


def test_non_symmetric_term_is_refused() -> None:
    with pytest.raises(ValueError, match="symmetric only for L = R"):
        Term("P", np.eye(2), 2 * np.eye(2))
    with pytest.raises(ValueError, match="needs a He term"):
        ConditionSet(
            (Variable("G", 2, 2, "full"),),
            (MatrixCondition("M", 2, (Term("G", np.eye(2), np.eye(2)),), "negative"),),
        )


def test_variable_validation() -> None:
    P = Variable("P", 2, 2, "symmetric")
    with pytest.raises(ValueError, match="expected shape"):
        P.check_value(np.eye(3))
    with pytest.raises(ValueError, match="exact symmetry"):
        P.check_value(np.array([[1.0, 0.1], [np.nextafter(0.1, 1), 1.0]]))
    with pytest.raises(ValueError, match="finite"):
        P.check_value(np.array([[1.0, np.nan], [np.nan, 1.0]]))
    with pytest.raises(ValueError, match="scalar is 1×1"):
        Variable("e", 2, 1, "scalar")
    assert Variable("e", 1, 1, "scalar").check_value(np.float64(2.0)).shape == (1, 1)


def test_check_values_names_missing_and_extra() -> None:
    conditions = _random_set(np.random.default_rng(0))
    with pytest.raises(ValueError, match="missing"):
        conditions.check_values({"P": np.eye(3)})
    values = _random_values(conditions, np.random.default_rng(1))
    values["Q"] = np.eye(2)
    with pytest.raises(ValueError, match="unknown decision variables"):
        conditions.check_values(values)


@pytest.mark.parametrize("bad", [True, "0.5", None, [[1.0, "0"]], [[False]]])
def test_check_values_refuses_what_numpy_would_coerce(bad) -> None:
    # a certificate built past the schema must not have "0.5" or true read as numbers
    conditions = ConditionSet((Variable("x", 1, 1, "scalar"),), ())
    with pytest.raises(ValueError, match="decision.x"):
        conditions.check_values({"x": bad})
    assert conditions.check_values({"x": 0.5})["x"].tolist() == [[0.5]]
