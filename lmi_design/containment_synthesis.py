"""Gain synthesis for the zhou2025 containment closed loop: alternating LMIs from a nominal design.

With ``G1``, ``G2`` free the LKF condition of :func:`lmi_design.containment.closed_loop` is bilinear
(``P·B G1``, ``P·G2 C``, and ``F2 G1`` inside the uncertainty map). It is linear in the LKF matrices
for fixed gains (step A, the certificate's own condition) and, after a Schur complement of its two
quadratic terms, linear in the gains for fixed LKF matrices (step B, derivation (C8)):

    Φ(G) = Φ_lin(G) + Σ_i h_i² ẋ(G)ᵀ R_i ẋ(G) + q(G)ᵀ Θ̃ q(G) ≺ 0
    ⇔  [[Φ_lin(G),   h_1 ẋ(G)ᵀR_1, h_2 ẋ(G)ᵀR_2, q(G)ᵀΘ̃],
        [h_1 R_1 ẋ(G), −R_1,        0,            0      ],
        [h_2 R_2 ẋ(G), 0,           −R_2,         0      ],
        [Θ̃ q(G),       0,           0,            −Θ̃     ]] ≺ 0      (R_i ≻ 0, Θ̃ ≻ 0),

where ``ẋ(G) = Ξ0 + Σ U G Vᵀ`` and ``q(G) = F0 + Σ U_F G V_Fᵀ`` are the ζ-maps of the closed loop.
A step-B solution keeps the step-A matrices feasible, so the next step A is feasible again; the
iteration stops when the step-A margin no longer grows. The final gains are certified by step A on
the exact, unconvexified condition and proved by :func:`lmi_design.verify.verify`; step B is only a
search device and its matrices are never stored.

Only :mod:`lmi_design.solve` calls a solver; this module builds :class:`ConditionSet` s.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg

from lmi_design.conditions import ConditionSet, MatrixCondition, Term, Variable, evaluate_float
from lmi_design.containment import ContainmentPlant, closed_loop
from lmi_design._exact import to_float
from lmi_design.lkf import (
    BlockStructure,
    LKFChoice,
    _Layout,
    _state_map,
    _xdot_map,
    build_lkf_conditions,
    lyapunov_matrix,
    multiplier_matrix,
)
from stability.errors import InfeasibleError

__all__ = ["nominal_gains", "gain_factors", "gain_step_conditions", "schur_gain_step", "GainFactors"]


def nominal_gains(plant: ContainmentPlant, *, scale: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
    """Delay-free starting gains: Riccati state feedback and observer (derivation (C8), step 0).

    ``G1 = −c BᵀP_c`` with ``AᵀP_c + P_cA − P_cBBᵀP_c + I = 0`` and ``c = scale / (2 min Re λ(L11))``
    makes ``A + λ B G1`` Hurwitz for every eigenvalue λ of ``L11`` (the classical low-gain consensus
    design); ``G2 = P_o Cᵀ`` with ``AP_o + P_oAᵀ − P_oCᵀCP_o + I = 0`` makes ``A − G2 C`` Hurwitz.

    Examples
    --------
    >>> from stability.network import Network
    >>> net = Network.from_edges([[1, 2, 1.0]], n_followers=1, n_leaders=1)
    >>> plant = ContainmentPlant(A=[[0, 1], [-1, 0]], B=[[0], [1]], C=[[1, 0]], D=0.1 * np.eye(2),
    ...                          E=np.zeros((2, 1)), F1=np.zeros((1, 2)), F2=np.zeros((1, 1)),
    ...                          lipschitz=0.5, tau1=0.1, tau2=0.1, network=net)
    >>> G1, G2 = nominal_gains(plant)
    >>> bool(np.all(np.linalg.eigvals(plant.A + plant.B @ G1).real < 0))
    True

    Raises
    ------
    InfeasibleError
        A Riccati equation has no finite stabilising solution (nothing to start the synthesis from).
    """
    A, B, C = plant.A, plant.B, plant.C
    n = plant.n
    try:
        P_c = scipy.linalg.solve_continuous_are(A, B, np.eye(n), np.eye(plant.m))
        P_o = scipy.linalg.solve_continuous_are(A.T, C.T, np.eye(n), np.eye(plant.q))
    except (np.linalg.LinAlgError, ValueError) as exc:
        # no stabilising solution (e.g. (A, B) not stabilisable, or entries so far apart that the
        # Hamiltonian's Schur form loses them): there is no starting point, so nothing is designed
        raise InfeasibleError(f"the starting gains' Riccati equations have no finite stabilising solution for this "
                              f"plant ({exc}); check that (A, B) is stabilisable, (A, C) detectable and A well "
                              "scaled") from None
    smallest = float(np.min(np.linalg.eigvals(plant.network.L11).real))
    c = scale / (2.0 * smallest)
    return -c * B.T @ P_c, P_o @ C.T


@dataclass(frozen=True)
class GainFactors:
    """``ẋ(G) = Ξ0 + Σ U G Vᵀ`` and ``q(G) = F(0) + Σ U_F G V_Fᵀ`` for one gain (ζ coordinates).

    ``state`` and ``uncertainty`` are lists of ``(U, V)``: ``U`` has the rows of ``β`` (resp. of
    ``p``), ``V`` the rows of ζ.
    """

    state: tuple[tuple[np.ndarray, np.ndarray], ...]
    uncertainty: tuple[tuple[np.ndarray, np.ndarray], ...]


def _kron_factors(blocks: dict, K: np.ndarray, Q: np.ndarray, M: int, n: int, column_offset: int,
                  zeta_size: int) -> list[tuple[np.ndarray, np.ndarray]]:
    # A 2×2 block matrix with blocks kron(X_rc, K G Q) is Σ_{c,k} U_{c,k} G V_{c,k}ᵀ with
    # U = col_r(X_rc[:, k] ⊗ K) and V the ζ-embedding of e_k ⊗ Qᵀ in column block c.
    out = []
    rows_K = K.shape[0]
    for c in (0, 1):
        for k in range(M):
            present = [(r, blocks[(r, c)]) for r in (0, 1) if (r, c) in blocks]
            if not present:
                continue
            U = np.zeros((2 * M * rows_K, K.shape[1]))
            for r, X in present:
                U[r * M * rows_K : (r + 1) * M * rows_K] = np.kron(X[:, [k]], K)
            V = np.zeros((zeta_size, Q.shape[0]))
            start = column_offset + (c * M + k) * n
            V[start : start + n, :] = Q.T
            out.append((U, V))
    return out


def gain_factors(plant: ContainmentPlant, layout: _Layout) -> dict[str, GainFactors]:
    """The affine dependence of the closed loop on ``G1`` and ``G2`` (the blocks of derivation (C4)).

    Examples
    --------
    >>> # checked against closed_loop() in tests/lmi_design/test_containment_synthesis.py
    """
    M, n = plant.M, plant.n
    L11 = plant.network.L11
    L3 = plant.network.follower_laplacian
    I_M = np.eye(M)
    x0, _ = layout.offsets[("x",)]
    xh, _ = layout.offsets[("xh", 0)]
    size = layout.size
    # G1 enters through B G1 (and F2 G1 in the uncertainty map), G2 through G2 C.
    g1_now = {(0, 0): L11, (0, 1): -I_M, (1, 0): L11 @ L11, (1, 1): -L11}
    g1_tau2 = {(1, 0): -L3 @ L11, (1, 1): L3}
    g2_now = {(1, 0): L11, (1, 1): -I_M}
    g2_tau2 = {(1, 0): -L11}
    I_n = np.eye(n)
    G1_state = (_kron_factors(g1_now, plant.B, I_n, M, n, x0, size)
                + _kron_factors(g1_tau2, plant.B, I_n, M, n, xh, size))
    G1_unc = (_kron_factors(g1_now, plant.F2, I_n, M, n, x0, size)
              + _kron_factors(g1_tau2, plant.F2, I_n, M, n, xh, size))
    G2_state = (_kron_factors(g2_now, I_n, plant.C, M, n, x0, size)
                + _kron_factors(g2_tau2, I_n, plant.C, M, n, xh, size))
    return {"G1": GainFactors(tuple(G1_state), tuple(G1_unc)), "G2": GainFactors(tuple(G2_state), ())}


def gain_step_conditions(
    plant: ContainmentPlant,
    values: dict,
    *,
    choice: LKFChoice,
    structure: BlockStructure,
    multiplier: str = "diagonal",
) -> ConditionSet:
    """Step B: the Schur-complemented condition, linear in ``G1``, ``G2`` for the LKF matrices ``values``.

    Parameters
    ----------
    plant : ContainmentPlant
    values : dict
        A step-A solution (its ``R_i`` and multiplier must be positive definite).
    choice, structure, multiplier
        As used in step A (Jensen only).

    Returns
    -------
    ConditionSet
        One negative-definite condition in the full variables ``G1`` (m×n) and ``G2`` (n×q).
    """
    zero1, zero2 = np.zeros((plant.m, plant.n)), np.zeros((plant.n, plant.q))
    system = closed_loop(plant, zero1, zero2, multiplier=multiplier)
    layout = _Layout(system, 0)
    return schur_gain_step(system, gain_factors(plant, layout), values, choice=choice, structure=structure,
                           shapes={"G1": (plant.m, plant.n), "G2": (plant.n, plant.q)})


def schur_gain_step(system, factors: dict[str, GainFactors], values: dict, *, choice: LKFChoice,
                    structure: BlockStructure | None, shapes: dict[str, tuple[int, int]]) -> ConditionSet:
    """Step B for any delay system affine in its gains: ``system`` at zero gains and the gains' factors.

    ``factors[name]`` gives ``ẋ(G) − ẋ(0)`` and ``q(G) − q(0)`` as ``Σ U G Vᵀ`` in ζ coordinates of
    the Jensen layout of ``system``; the result is the Schur complement of the module docstring in
    the full variables ``shapes`` (name → rows, columns).
    """
    layout = _Layout(system, 0)
    base = build_lkf_conditions(system, choice, structure=structure)
    phi = next(c for c in base.conditions if c.name == "Phi<0")
    Phi0 = evaluate_float(phi, values)
    # Ξ0 (ẋ = Ξ0 ζ) and F(0) (q = F ζ): the builder's own maps, in float64 for this search step.
    xdot0 = to_float(_xdot_map(system, layout))
    F0 = to_float(_state_map(layout, system.uncertainty.F0, system.uncertainty.F_delayed))
    size_x = system.n
    P = lyapunov_matrix(values, "P", size_x, structure=structure)
    R = [lyapunov_matrix(values, f"R{i + 1}", size_x, structure=structure) for i in range(system.n_delays)]
    theta = multiplier_matrix(values, system.uncertainty)
    h = system.delays
    # Φ_lin(0): Φ at G = 0 without its two quadratic terms.
    Phi_lin = Phi0 - sum(h_i**2 * xdot0.T @ R_i @ xdot0 for h_i, R_i in zip(h, R)) - F0.T @ theta @ F0
    nz, nq = layout.size, theta.shape[0]
    total = nz + len(R) * size_x + nq
    rows_R = [slice(nz + i * size_x, nz + (i + 1) * size_x) for i in range(len(R))]
    rows_q = slice(nz + len(R) * size_x, total)
    constant = np.zeros((total, total))
    constant[:nz, :nz] = Phi_lin
    for i, (h_i, R_i) in enumerate(zip(h, R)):
        constant[rows_R[i], :nz] = h_i * R_i @ xdot0
        constant[:nz, rows_R[i]] = constant[rows_R[i], :nz].T
        constant[rows_R[i], rows_R[i]] = -R_i
    constant[rows_q, :nz] = theta @ F0
    constant[:nz, rows_q] = constant[rows_q, :nz].T
    constant[rows_q, rows_q] = -theta
    constant = (constant + constant.T) / 2
    terms = [Term(None, constant / 2, np.eye(total), hermitian=True)]
    x_start, _ = layout.offsets[("x",)]
    P_rows = np.zeros((nz, size_x))
    P_rows[x_start : x_start + size_x] = P  # Πᵀ P with Π selecting x in ζ
    for name, gain in factors.items():
        for U, V in gain.state:
            left = np.zeros((total, U.shape[1]))
            left[:nz] = P_rows @ U
            for i, (h_i, R_i) in enumerate(zip(h, R)):
                left[rows_R[i]] = h_i * R_i @ U
            right = np.zeros((total, V.shape[1]))
            right[:nz] = V
            terms.append(Term(name, left, right, hermitian=True))
        for U, V in gain.uncertainty:
            left = np.zeros((total, U.shape[1]))
            left[rows_q] = theta @ U
            right = np.zeros((total, V.shape[1]))
            right[:nz] = V
            terms.append(Term(name, left, right, hermitian=True))
    variables = tuple(Variable(name, rows, cols, "full") for name, (rows, cols) in shapes.items())
    condition = MatrixCondition("Schur<0", total, tuple(terms), "negative",
                                "Schur complement of Φ(G) ≺ 0 for fixed LKF matrices (derivation (C8), step B)")
    return ConditionSet(variables, (condition,), ("step B of the alternating gain synthesis",))
