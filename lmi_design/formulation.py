"""Turn a :class:`~lmi_design.conditions.ConditionSet` into a solver problem.

The problem is kept apart from the solver (cvxpy's own discipline): this
module builds, :mod:`lmi_design.solve` solves.  Two formulations exist:

* a cvxpy problem (for Clarabel, SCS, CVXOPT through cvxpy);
* the coefficient matrices ``M(y) = C + Σ_k y_k M_k`` of every condition,
  fed to CVXOPT's ``solvers.sdp`` directly.  CVXOPT works in the space of the
  decision variables (its Schur complement is ``#y × #y``) and so scales to
  dense LMIs of several hundred rows that exhaust memory through cvxpy,
  whose conic form carries a ``n(n+1)/2``-dimensional PSD cone variable.

Both maximise a common margin ``t``: every negative condition
``M ⪯ −t I``, every positive one ``M ⪰ t I``.  All conditions built so far
are homogeneous in the decision variables, so the scale is fixed by a trace
normalisation ``Σ tr X + Σ scalars ≤ Σ dims``; feasibility is then
``t* > 0``, and it is the verifier, not ``t*``, that decides.
"""

from __future__ import annotations

from dataclasses import dataclass

import cvxpy as cp
import numpy as np

from lmi_design.conditions import ConditionSet, MatrixCondition, Variable

__all__ = ["CvxpyFormulation", "CoefficientFormulation", "to_cvxpy", "to_coefficients"]


@dataclass(frozen=True)
class CvxpyFormulation:
    """A cvxpy problem with handles to its variables and margin."""

    problem: cp.Problem
    variables: dict[str, cp.Variable]
    margin: cp.Variable


@dataclass(frozen=True)
class CoefficientFormulation:
    """Affine coefficient data ``M_j(y) = C_j + Σ_k y_k M_jk`` for each condition.

    Attributes
    ----------
    constants : tuple of ndarray
        ``C_j``.
    coefficients : tuple of ndarray
        ``M_jk`` stacked as ``(n_scalars, size_j, size_j)``.
    senses : tuple of str
    unpack : callable
        Maps the scalar vector ``y`` to the dict of variable values.
    trace_row : ndarray
        The linear functional of the trace normalisation.
    trace_bound : float
    """

    constants: tuple[np.ndarray, ...]
    coefficients: tuple[np.ndarray, ...]
    senses: tuple[str, ...]
    layout: tuple[tuple[Variable, int], ...]
    trace_row: np.ndarray
    trace_bound: float

    @property
    def n_scalars(self) -> int:
        """Number of scalar decision variables ``y`` (the margin excluded)."""
        return int(self.trace_row.size)

    def unpack(self, y: np.ndarray) -> dict[str, np.ndarray]:
        """Values of the named variables from the scalar vector ``y``."""
        values = {}
        for variable, offset in self.layout:
            chunk = np.asarray(y[offset : offset + variable.n_scalars], dtype=np.float64)
            if variable.kind == "symmetric":
                matrix = np.zeros((variable.rows, variable.rows))
                rows, cols = np.triu_indices(variable.rows)
                matrix[rows, cols] = chunk
                matrix[cols, rows] = chunk
                values[variable.name] = matrix
            else:
                values[variable.name] = chunk.reshape(variable.rows, variable.cols)
        return values


def _trace_bound(conditions: ConditionSet) -> float:
    return float(sum(v.rows for v in conditions.variables if v.kind in ("symmetric", "scalar")))


def to_cvxpy(conditions: ConditionSet) -> CvxpyFormulation:
    """Build the maximal-margin cvxpy problem of ``conditions``.

    Each condition matrix is assembled from its terms, which are symmetric by
    construction (``He`` or ``L X Lᵀ`` with symmetric ``X``); the assembled
    expression is asserted symmetric before ``>>`` is applied, because cvxpy
    silently constrains only the symmetric part of a non-symmetric matrix.
    """
    variables: dict[str, cp.Variable] = {}
    for variable in conditions.variables:
        if variable.kind == "symmetric":
            variables[variable.name] = cp.Variable((variable.rows, variable.rows), symmetric=True, name=variable.name)
        else:
            variables[variable.name] = cp.Variable((variable.rows, variable.cols), name=variable.name)
    margin = cp.Variable(name="margin")
    constraints = []
    probe = np.random.default_rng(0)
    for name, var in variables.items():
        sample = probe.standard_normal(var.shape)
        var.value = sample + sample.T if var.is_symmetric() else sample
    for condition in conditions.conditions:
        matrix = _cvxpy_matrix(condition, variables)
        _assert_symmetric(condition.name, np.asarray(matrix.value))
        identity = np.eye(condition.size)
        if condition.sense == "negative":
            constraints.append(matrix << -margin * identity)
        else:
            constraints.append(matrix >> margin * identity)
    for var in variables.values():
        var.value = None
    trace = 0
    for variable in conditions.variables:
        if variable.kind == "symmetric":
            trace = trace + cp.trace(variables[variable.name])
        elif variable.kind == "scalar":
            trace = trace + variables[variable.name][0, 0]
    if not isinstance(trace, int):  # no symmetric or scalar variable: nothing to normalise
        constraints.append(trace <= _trace_bound(conditions))
    return CvxpyFormulation(cp.Problem(cp.Maximize(margin), constraints), variables, margin)


def _assert_symmetric(name: str, sample: np.ndarray) -> None:
    # cvxpy's structural is_symmetric() misses L X Lᵀ, so the check is made on
    # the value at a random point: a non-symmetric assembly shows at once.
    scale = max(1.0, float(np.max(np.abs(sample))))
    if np.max(np.abs(sample - sample.T)) > 1e-12 * scale:
        raise AssertionError(f"condition {name}: assembled matrix is not symmetric")


def _cvxpy_matrix(condition: MatrixCondition, variables: dict[str, cp.Variable]) -> cp.Expression:
    total = 0
    for term in condition.terms:
        left, right = term.float_factors()
        if term.variable is None:
            core = cp.Constant(left @ right.T)
        else:
            variable = variables[term.variable]
            if variable.shape == (1, 1) and left.shape[1] != 1:
                core = variable[0, 0] * (left @ right.T)
            else:
                core = left @ variable @ right.T
        total = total + (core + core.T if term.hermitian else core)
    return total


def to_coefficients(conditions: ConditionSet) -> CoefficientFormulation:
    """Affine coefficient matrices of every condition (float64, for CVXOPT)."""
    layout = []
    offset = 0
    for variable in conditions.variables:
        layout.append((variable, offset))
        offset += variable.n_scalars
    n_scalars = offset
    offsets = {variable.name: (variable, start) for variable, start in layout}
    constants, coefficients = [], []
    for condition in conditions.conditions:
        size = condition.size
        constant = np.zeros((size, size))
        stack = np.zeros((n_scalars, size, size))
        for term in condition.terms:
            left, right = term.float_factors()
            if term.variable is None:
                core = left @ right.T
                constant += core + core.T if term.hermitian else core
                continue
            variable, start = offsets[term.variable]
            if variable.kind == "scalar":
                core = left @ right.T
                stack[start] += core + core.T if term.hermitian else core
                continue
            # Contribution of entry X_ab: L[:, a] R[:, b]ᵀ (plus transpose for He).
            outer = np.einsum("ia,jb->abij", left, right)
            if term.hermitian:
                outer = outer + np.swapaxes(outer, 2, 3)
            if variable.kind == "symmetric":
                rows, cols = np.triu_indices(variable.rows)
                block = outer[rows, cols] + np.where((rows != cols)[:, None, None], outer[cols, rows], 0.0)
            else:
                block = outer.reshape(variable.rows * variable.cols, size, size)
            stack[start : start + variable.n_scalars] += block
        constants.append((constant + constant.T) / 2)
        coefficients.append((stack + np.swapaxes(stack, 1, 2)) / 2)
    trace_row = np.zeros(n_scalars)
    for variable, start in layout:
        if variable.kind == "symmetric":
            rows, cols = np.triu_indices(variable.rows)
            trace_row[start : start + variable.n_scalars] = (rows == cols).astype(float)
        elif variable.kind == "scalar":
            trace_row[start] = 1.0
    return CoefficientFormulation(
        tuple(constants),
        tuple(coefficients),
        tuple(c.sense for c in conditions.conditions),
        tuple(layout),
        trace_row,
        _trace_bound(conditions),
    )
