"""Observer-based containment under state and transmission delays (zhou2025): the closed loop.

For fixed gains ``G1`` (m×n) and ``G2`` (n×q), the followers' errors under the protocol (2) of
zhou2025 form a linear delay system with norm-bounded uncertainty and a Lipschitz input — exactly
the foundation's :class:`~lmi_design.lkf.DelaySystem` — so certifying given gains is the LKF builder
applied to :func:`closed_loop` (docs/derivations/containment_delay.md).

Coordinates (derivation eq. (C3)): ``e = x_F − (W ⊗ I) x_L`` with ``W = −L11⁻¹L12`` — each
follower's deviation from the point of the leaders' hull it is driven to, so the distance of
follower k to the hull is at most ``‖e_k‖`` — and the observer error ``φ̃ = ε − φ`` with
``ε = (L11 ⊗ I) e``. In these coordinates no inverse of L11 appears, so every coefficient is exact,
and the Lipschitz bound of the nonlinearity is exactly ``‖w‖ ≤ ℓ‖e(t − τ1)‖``:

    ė  = (I⊗A + L11⊗BG1) e − (I⊗BG1) φ̃ + (I⊗D)(w + d)
    φ̃̇ = (L11²⊗BG1 + L11⊗G2C) e + (I⊗(A − G2C) − L11⊗BG1) φ̃
         − (L3L11⊗BG1 + L11⊗G2C) e(t−τ2) + (L3⊗BG1) φ̃(t−τ2) + (L11⊗D)(w + d)

plus the uncertainty ``A → A + E H F1``, ``B → B + E H F2`` in every block. ``w`` is the part of
the nonlinear term that vanishes with ``e``; ``d = Υ1(W x_L) − (W ⊗ I)Υ2(x_L)`` is the Jensen gap of
g on the leaders, which does not (docs/reconstruction/zhou2025.md) and is treated as a disturbance.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from lmi_design._exact import as_rational, rational_identity, rational_zeros
from lmi_design.lkf import DelaySystem, InputBound, NormBoundedUncertainty, check_scales, real_matrix
from stability.errors import DimensionError, SpecError
from stability.network import Network

__all__ = ["ContainmentPlant", "closed_loop"]


@dataclass(frozen=True)
class ContainmentPlant:
    """Agents (1) of zhou2025 on a network, with the delays and bounds the guarantee needs.

    Parameters
    ----------
    A, B, C, D : array_like
        ``ẋ_k = (A + ΔA)x_k + (B + ΔB)u_k + D g(x_k(t − τ1))``, ``y_k = C x_k``.
    E, F1, F2 : array_like
        ``[ΔA ΔB] = E H(t) [F1 F2]``, ``‖H(t)‖ ≤ 1``, one H for all agents.
    lipschitz : float
        ``‖g(a) − g(b)‖ ≤ ℓ‖a − b‖`` (per agent, Euclidean).
    tau1, tau2 : float
        State delay in the nonlinearity and transmission delay (> 0).
    network : Network
        Followers first, then leaders; Assumption 1 (every follower reached by a leader) is checked.

    Raises
    ------
    SpecError
        Naming the field and entry (``system.A[0][1]: expected a number, got false``); a delay or an
        entry past the scale rule of :func:`lmi_design.lkf.check_scales` (``τ·|a| ≤ 1e50``, ``|F| ≤
        1e50``: the closed loop's LKF must stay finite in float64).
    DimensionError
        Shapes that do not fit together.

    Examples
    --------
    >>> net = Network.from_edges([[1, 2, 1.0]], n_followers=1, n_leaders=1)
    >>> plant = ContainmentPlant(A=[[0.0]], B=[[1.0]], C=[[1.0]], D=[[0.1]], E=[[0.0]], F1=[[0.0]],
    ...                          F2=[[0.0]], lipschitz=0.5, tau1=0.2, tau2=0.35, network=net)
    >>> plant.n, plant.m, plant.q, plant.M
    (1, 1, 1, 1)
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    E: np.ndarray
    F1: np.ndarray
    F2: np.ndarray
    lipschitz: float
    tau1: float
    tau2: float
    network: Network

    def __post_init__(self) -> None:
        A = real_matrix("system.A", self.A)
        n = A.shape[0]
        if A.shape != (n, n):
            raise DimensionError("system.A", f"expected a square matrix, got shape {A.shape}")
        B = real_matrix("system.B", self.B, rows=n)
        C = real_matrix("system.C", self.C, cols=n)
        D = real_matrix("system.D", self.D, rows=n, cols=n)
        E = real_matrix("uncertainty.E", self.E, rows=n)
        F1 = real_matrix("uncertainty.F1", self.F1, rows=E.shape[1], cols=n)
        F2 = real_matrix("uncertainty.F2", self.F2, rows=E.shape[1], cols=B.shape[1])
        for name, value in (("A", A), ("B", B), ("C", C), ("D", D), ("E", E), ("F1", F1), ("F2", F2)):
            object.__setattr__(self, name, value)
        for field, value in (("nonlinearity.lipschitz", self.lipschitz),):
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not 0 <= value < np.inf:
                raise SpecError(field, f"expected a finite number ≥ 0, got {value!r}")
        for field, value in (("delays.tau1", self.tau1), ("delays.tau2", self.tau2)):
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not 0 < value < np.inf:
                raise SpecError(field, f"expected a finite delay > 0, got {value!r}")
        # the LKF of the closed loop multiplies these by the delays and squares F1, F2, ℓ (lkf.check_scales)
        check_scales([("delays.tau1", float(self.tau1)), ("delays.tau2", float(self.tau2))],
                     [("system.A", A), ("system.B", B), ("system.C", C), ("system.D", D), ("uncertainty.E", E)],
                     [("uncertainty.F1", F1), ("uncertainty.F2", F2), ("nonlinearity.lipschitz", np.array(float(self.lipschitz)))])
        if not isinstance(self.network, Network):
            raise SpecError("network", f"expected a Network, got {type(self.network).__name__}")
        if self.network.n_leaders < 1:
            raise SpecError("network.leaders", "containment needs at least one leader, got 0")
        self.network.check_leader_reachability()
        self.network.containment_weights()  # W ≥ 0 with unit row sums (cooperative graph)

    @property
    def n(self) -> int:
        """State dimension of one agent."""
        return self.A.shape[0]

    @property
    def m(self) -> int:
        """Input dimension."""
        return self.B.shape[1]

    @property
    def q(self) -> int:
        """Output dimension."""
        return self.C.shape[0]

    @property
    def M(self) -> int:
        """Number of followers."""
        return self.network.n_followers


def closed_loop(
    plant: ContainmentPlant, G1: np.ndarray, G2: np.ndarray, *, multiplier: str = "diagonal", jensen_gap: bool = True
) -> DelaySystem:
    """The error system in ``(e, φ̃)`` coordinates for gains ``G1``, ``G2`` (derivation eq. (C4)).

    Delays are ``(τ2, τ1)``: ``A_delayed[0]`` acts on ``β(t − τ2)``; ``A_delayed[1] = 0`` exists so
    that the Lipschitz input can be bounded by ``e(t − τ1)``.

    Parameters
    ----------
    plant : ContainmentPlant
    G1, G2 : array_like
        Gains, m×n and n×q.
    multiplier : {"diagonal", "full", "scalar"}
        Structure of the S-procedure multiplier of the repeated uncertainty (derivation (C5)):
        one δ per agent block, the full commuting Θ, or the paper's single δ (Lemma 2 on the whole
        block, as if ``I ⊗ H`` were an arbitrary full-block uncertainty).
    jensen_gap : bool
        Include the Jensen gap ``d`` of the nonlinearity as a disturbance through the same ``B_w``
        (derivation (C7)); without it the system describes the case ``d ≡ 0`` only.

    Raises
    ------
    DimensionError
        If ``G1`` is not m×n or ``G2`` not n×q.
    """
    n, m, q, M = plant.n, plant.m, plant.q, plant.M
    real_matrix("gains.G1", G1, rows=m, cols=n)  # validation (shape, finite), naming the field
    real_matrix("gains.G2", G2, rows=n, cols=q)
    if multiplier not in ("diagonal", "full", "scalar"):
        raise SpecError("design.multiplier", f"expected 'diagonal', 'full' or 'scalar', got {multiplier!r}")
    # Exact arithmetic throughout: products such as 3·G1[i, j] or F2·G1 are not float64 numbers, and
    # the certificate must prove the closed loop of the stored gains, not of a rounding of it.
    exact = {name: as_rational(np.asarray(value, dtype=np.float64)) for name, value in (
        ("A", plant.A), ("B", plant.B), ("C", plant.C), ("D", plant.D), ("E", plant.E), ("F1", plant.F1),
        ("F2", plant.F2), ("G1", G1), ("G2", G2), ("L11", plant.network.L11), ("L3", plant.network.follower_laplacian))}
    A, B, C, D, E, F1, F2 = (exact[k] for k in ("A", "B", "C", "D", "E", "F1", "F2"))
    L11, L3 = exact["L11"], exact["L3"]
    G1, G2 = exact["G1"].reshape(m, n), exact["G2"].reshape(n, q)
    I_M = rational_identity(M)
    BG1, G2C, F2G1 = B.dot(G1), G2.dot(C), F2.dot(G1)
    L11_sq, L3_L11 = L11.dot(L11), L3.dot(L11)
    zero = rational_zeros(M * n, M * n)
    A0 = np.block([
        [np.kron(I_M, A) + np.kron(L11, BG1), -np.kron(I_M, BG1)],
        [np.kron(L11_sq, BG1) + np.kron(L11, G2C), np.kron(I_M, A - G2C) - np.kron(L11, BG1)],
    ])
    A_tau2 = np.block([
        [zero, zero],
        [-(np.kron(L3_L11, BG1) + np.kron(L11, G2C)), np.kron(L3, BG1)],
    ])
    A_tau1 = rational_zeros(2 * M * n, 2 * M * n)
    p = E.shape[1]
    zero_F = rational_zeros(M * p, M * n)
    F0 = np.block([
        [np.kron(I_M, F1) + np.kron(L11, F2G1), -np.kron(I_M, F2G1)],
        [np.kron(L11_sq, F2G1), np.kron(I_M, F1) - np.kron(L11, F2G1)],
    ])
    F_tau2 = np.block([[zero_F, zero_F], [-np.kron(L3_L11, F2G1), np.kron(L3, F2G1)]])
    E_big = np.kron(rational_identity(2 * M), E)
    # one H(t) for every agent and both error blocks: H_big = I_{2M} ⊗ H (repeated block)
    uncertainty = NormBoundedUncertainty(E_big, F0, (F_tau2, rational_zeros(*F0.shape)),
                                         repeated=1 if multiplier == "scalar" else 2 * M,
                                         multiplier="full" if multiplier == "scalar" else multiplier)
    Bw = np.vstack([np.kron(I_M, D), np.kron(L11, D)])
    G_tau1 = np.hstack([Fraction(plant.lipschitz) * rational_identity(M * n), rational_zeros(M * n, M * n)])
    zero_G = rational_zeros(*G_tau1.shape)
    input_bound = InputBound(Bw, zero_G, (zero_G, G_tau1))
    return DelaySystem(A0, (A_tau2, A_tau1), (plant.tau2, plant.tau1), uncertainty, input_bound,
                       Bw if jensen_gap else None)
