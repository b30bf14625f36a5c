"""The team-size-independent containment condition: one agent's LKF and bounded graph interactions.

In the coordinates ``(e, φ)`` — hull deviation and the observers' own state, ``φ = (L11 ⊗ I)e − φ̃``,
an exact change of coordinates of :func:`lmi_design.containment.closed_loop` — the zhou2025 closed
loop couples the agents only through its two delayed graph terms (docs/derivations/containment_scaled.md
(S1)):

    ė_k = Ā e_k + B̄G1 φ_k + D(w_k + d_k)
    φ̇_k = (Ā − G2C) φ_k + B̄G1 (L3 φ(t−τ2))_k + G2C (L11 e(t−τ2))_k .

Split ``L3 = c3·I − N3`` and ``L11 = c11·I − N11`` with any centres ``c3``, ``c11``. Each agent then
sees an identical 2n-state delay system driven by its neighbours only through
``u = (N3 ⊗ I) φ(t−τ2)``, ``v = (N11 ⊗ I)(I ⊗ C) e(t−τ2)`` and the uncertain part of ``B̄ u``; their
team-wide energies are bounded by ``‖u‖ ≤ ν3 ‖φ(t−τ2)‖``, ``‖v‖ ≤ ν11 ‖(I⊗C) e(t−τ2)‖`` when
``ν ≥ ‖N‖₂``. The S-procedure with one multiplier per interaction, identical for every agent, sums
to a valid inequality for the team, so **one** LMI of the agent's size proves the team's
``V̇ + 2αV ≤ γ‖d‖²`` for ``V = Σ_k V_k(e_k, φ_k)``, whatever M is (:func:`agent_system`).

The graph facts the condition rests on are :class:`GraphFacts`: the centres (any numbers) and the
bounds ``ν``, proved exactly from the edge list by the Schur test ``‖N‖₂² ≤ max_j (AᵀA p)_j/p_j``
(A = |N|, stated weights p > 0; sums over the nonzeros, no eigen-decomposition:
:func:`GraphFacts.conditions`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import numpy as np

from lmi_design._exact import as_rational, rational_identity, rational_zeros
from lmi_design.conditions import MatrixCondition, Term
from lmi_design.containment import ContainmentPlant
from lmi_design.containment_synthesis import GainFactors
from lmi_design.lkf import DelaySystem, InputBound, NormBoundedUncertainty, _Layout, real_matrix
from stability.errors import SpecError
from stability.network import Network

__all__ = ["GRAPH_FACT_KEYS", "GraphFacts", "agent_gain_factors", "agent_system", "interaction_blocks"]

#: The decision keys of the graph facts, in the order of :class:`GraphFacts`' fields.
GRAPH_FACT_KEYS = ("center_L3", "bound_L3", "weights_L3", "center_L11", "bound_L11", "weights_L11")

#: The uncertainty blocks of the agent system, in order (derivation (S3)).
interaction_blocks = ("H on e", "H on phi", "H on the L3 interaction", "L3 interaction", "L11 interaction")


def _laplacians(network: Network) -> dict[str, np.ndarray]:
    return {"L3": network.follower_laplacian, "L11": network.L11}


def _absolute(L: np.ndarray, center: float) -> "scipy.sparse.csr_matrix":
    import scipy.sparse as sp

    return sp.csr_matrix(np.abs(center * np.eye(L.shape[0]) - L))


def _schur_ratio(L: np.ndarray, center: Fraction, weights: tuple[float, ...]) -> Fraction:
    """``max_j (AᵀA p)_j / p_j`` for ``A = |cI − L|`` and the weights p, exactly (over the nonzeros).

    The Schur test: for any p > 0 and q = A p, ‖A x‖² ≤ Σ_i q_i Σ_j a_ij x_j²/p_j ≤ (this) ‖x‖²
    (Cauchy–Schwarz row by row), and ‖N‖₂ ≤ ‖|N|‖₂ = ‖A‖₂. With p = 1 it is at most ‖N‖₁‖N‖∞.
    """
    M = L.shape[0]
    entries: list[tuple[int, int, Fraction]] = []
    rows, cols = np.nonzero(L - np.diag(np.diag(L)))
    for r, c in zip(rows.tolist(), cols.tolist()):
        entries.append((r, c, abs(Fraction(float(L[r, c])))))
    for k in range(M):
        value = abs(center - Fraction(float(L[k, k])))
        if value:
            entries.append((k, k, value))
    p = [Fraction(w) for w in weights]
    q = [Fraction(0)] * M
    for r, c, a in entries:
        q[r] += a * p[c]
    out = [Fraction(0)] * M
    for r, c, a in entries:
        out[c] += a * q[r]
    return max(value / weight for value, weight in zip(out, p))


def _perron_weights(L: np.ndarray, center: float, iterations: int = 300) -> tuple[np.ndarray, float]:
    """Positive weights near the Perron vector of AᵀA (A = |cI − L|) and the float Schur ratio they give."""
    A = _absolute(L, center)
    B = (A.T @ A).tocsr()
    p = np.ones(L.shape[0])
    for _ in range(iterations):
        p = B @ p + 1e-9 * p.max()  # the floor keeps every weight positive on a reducible graph
        p /= p.max()
    p = np.maximum(p, 1e-6)
    ratio = float(np.max((B @ p) / p))
    return p, ratio


def _short(value: float) -> float:
    return float(f"{value:.4g}")


def _weights_tuple(value: object, key: str) -> tuple[float, ...]:
    if isinstance(value, (str, bytes)) or not hasattr(value, "__len__") or not len(value):  # type: ignore[arg-type]
        raise SpecError(f"decision.{key}", f"expected a list of numbers > 0, got {value!r}")
    out = []
    for i, item in enumerate(value):  # type: ignore[union-attr]
        if isinstance(item, bool) or not isinstance(item, (int, float)) or not 0 < float(item) < math.inf:
            raise SpecError(f"decision.{key}[{i}]", f"expected a finite number > 0, got {item!r}")
        out.append(float(item))
    return tuple(out)


@dataclass(frozen=True)
class GraphFacts:
    """The splittings ``L3 = c3·I − N3``, ``L11 = c11·I − N11`` and the bounds ``ν ≥ ‖N‖₂`` they use.

    Parameters
    ----------
    center_L3, center_L11 : float
        The centres ``c3``, ``c11``: any finite numbers (the condition holds for every choice; good
        ones make ``‖N‖`` small).
    bound_L3, bound_L11 : float
        ``ν3``, ``ν11`` > 0. They are claims about the graph: :meth:`conditions` proves
        ``ν² > max_j (AᵀA p)_j/p_j ≥ ‖N‖₂²`` exactly (the Schur test, ``A = |N|``).
    weights_L3, weights_L11 : tuple of float
        The Schur test's weights ``p > 0``, one per follower (any positive weights are sound; near
        the Perron vector of AᵀA the test gives ‖|N|‖₂).

    Examples
    --------
    >>> from stability.teams import ring_team
    >>> facts = GraphFacts.for_network(ring_team(4, n_leaders=2))
    >>> facts.center_L3, facts.center_L11, round(facts.bound_L3, 3)
    (1.0, 1.5, 1.0)
    """

    center_L3: float
    bound_L3: float
    weights_L3: tuple[float, ...]
    center_L11: float
    bound_L11: float
    weights_L11: tuple[float, ...]

    def __post_init__(self) -> None:
        for key in GRAPH_FACT_KEYS:
            value = getattr(self, key)
            if key.startswith("weights"):
                object.__setattr__(self, key, _weights_tuple(value, key))
                continue
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
                raise SpecError(f"decision.{key}", f"expected a finite number, got {value!r}")
            if key.startswith("bound") and not value > 0:
                raise SpecError(f"decision.{key}", f"expected a bound > 0, got {value!r}")
            object.__setattr__(self, key, float(value))

    @classmethod
    def for_network(cls, network: Network) -> "GraphFacts":
        """Centres and weights making the Schur bound small, and the bounds just above it (proved exactly)."""
        out: dict[str, Any] = {}
        for name, L in _laplacians(network).items():
            diag = np.diag(L)
            grid = np.unique(np.concatenate([np.linspace(diag.min(), diag.max(), 21), [np.median(diag)]]))
            candidates = [(_perron_weights(L, float(c), 60)[1], float(c)) for c in grid]
            center = _short(min(candidates)[1])
            weights, _ = _perron_weights(L, center)
            weights = tuple(float(f"{w:.6g}") for w in weights)
            ratio = _schur_ratio(L, Fraction(center), weights)
            bound, factor = (math.sqrt(float(ratio)) if ratio else 1e-6), 1 + 1e-6
            # a short decimal just above √ratio, checked exactly; 6-digit rounding can land below the
            # float estimate by 5e-6 relative, so the factor grows until the exact check holds (1–2 rounds)
            while Fraction(short := float(f"{bound * factor:.6g}")) ** 2 <= ratio:
                factor *= 1 + 1e-5
            out[f"center_{name}"], out[f"bound_{name}"], out[f"weights_{name}"] = center, short, weights
        return cls(**out)

    @classmethod
    def from_decision(cls, decision: Mapping[str, object]) -> "GraphFacts":
        """Read the facts from a certificate's ``decision`` (errors name ``decision.<key>``)."""
        missing = [key for key in GRAPH_FACT_KEYS if key not in decision]
        if missing:
            raise SpecError(f"decision.{missing[0]}", "missing (a scaled certificate states its graph facts)")
        values = dict((key, decision[key]) for key in GRAPH_FACT_KEYS)
        for key in ("weights_L3", "weights_L11"):
            row = values[key]
            if not isinstance(row, (list, tuple)) or len(row) != 1 or not isinstance(row[0], (list, tuple)):
                raise SpecError(f"decision.{key}", f"expected one row of weights [[p_1, …, p_M]], got {row!r}")
            values[key] = row[0]
        return cls(**values)  # type: ignore[arg-type]

    def to_decision(self) -> dict[str, Any]:
        """The facts as ``decision`` keys (the weights as a 1×M matrix, the format's shape for a vector)."""
        return {key: [list(value)] if isinstance(value, tuple) else value
                for key in GRAPH_FACT_KEYS for value in (getattr(self, key),)}

    def conditions(self, network: Network) -> tuple[MatrixCondition, MatrixCondition]:
        """``ν² − max_j (AᵀA p)_j/p_j > 0`` for L3 and L11: two 1×1 conditions whose value is computed exactly.

        The value is a constant of the problem (the edge list) and of the stated facts; verify
        proves its sign like any condition. The Schur test (:func:`_schur_ratio`) makes it a bound on
        ``‖N‖₂``. Weights of another length than the team are refused, naming the key.
        """
        out = []
        for name, L in _laplacians(network).items():
            weights = getattr(self, f"weights_{name}")
            if len(weights) != L.shape[0]:
                raise SpecError(f"decision.weights_{name}",
                                f"expected {L.shape[0]} weights (one per follower), got {len(weights)}")
            center, bound = Fraction(getattr(self, f"center_{name}")), Fraction(getattr(self, f"bound_{name}"))
            slack = bound**2 - _schur_ratio(L, center, weights)
            out.append(MatrixCondition(
                f"graph_{name}", 1, (Term(None, [[Fraction(1)]], [[Fraction(1)]], scale=slack),), "positive",
                f"ν² > max_j (AᵀA p)_j/p_j ≥ ‖N‖₂² for N = {getattr(self, f'center_{name}')!r}·I − {name}, "
                f"A = |N|, p = decision.weights_{name} (ν = decision.bound_{name}): the interaction bound of "
                "derivation (S2), by the Schur test"))
        return out[0], out[1]


def _exact(plant: ContainmentPlant, G1: object, G2: object) -> dict[str, np.ndarray]:
    n, m, q = plant.n, plant.m, plant.q
    real_matrix("gains.G1", G1, rows=m, cols=n)
    real_matrix("gains.G2", G2, rows=n, cols=q)
    exact = {name: as_rational(np.asarray(value, dtype=np.float64)) for name, value in (
        ("A", plant.A), ("B", plant.B), ("C", plant.C), ("D", plant.D), ("E", plant.E), ("F1", plant.F1),
        ("F2", plant.F2), ("G1", G1), ("G2", G2))}
    exact["G1"], exact["G2"] = exact["G1"].reshape(m, n), exact["G2"].reshape(n, q)
    return exact


def _width(plant: ContainmentPlant) -> int:
    # every uncertainty block of the agent system is padded to one width (the builder's repeated form)
    return max(plant.E.shape[1], plant.n, plant.q)


def _pad(matrix: np.ndarray, rows: int | None = None, cols: int | None = None) -> np.ndarray:
    out = rational_zeros(rows or matrix.shape[0], cols or matrix.shape[1])
    out[: matrix.shape[0], : matrix.shape[1]] = matrix
    return out


def agent_system(plant: ContainmentPlant, G1: object, G2: object, facts: GraphFacts, *,
                 jensen_gap: bool = True) -> DelaySystem:
    """One agent's ``(e_k, φ_k)`` system with its graph interactions bounded (derivation (S3)), exact.

    Delays ``(τ2, τ1)`` as in :func:`lmi_design.containment.closed_loop`. The uncertainty has five
    blocks of one width ``b`` (:data:`interaction_blocks`) with one multiplier each
    (``multiplier = "diagonal"``): ``H`` on the e-row and on the φ-row (‖H‖ ≤ 1 per agent), ``H`` on the
    L3 interaction, and the two interactions themselves, whose bounds hold for the team's sum only —
    which is what the one multiplier shared by all agents needs.

    Examples
    --------
    >>> from stability.teams import ring_team
    >>> net = ring_team(3)
    >>> plant = ContainmentPlant(A=[[-1.0]], B=[[1.0]], C=[[1.0]], D=[[0.1]], E=[[0.1]], F1=[[0.1]],
    ...                          F2=[[0.1]], lipschitz=0.5, tau1=0.2, tau2=0.3, network=net)
    >>> system = agent_system(plant, [[-0.1]], [[0.2]], GraphFacts.for_network(net))
    >>> system.n, system.uncertainty.repeated
    (2, 5)
    """
    x = _exact(plant, G1, G2)
    n, q, r, b = plant.n, plant.q, plant.E.shape[1], _width(plant)
    c3, nu3 = Fraction(facts.center_L3), Fraction(facts.bound_L3)
    c11, nu11 = Fraction(facts.center_L11), Fraction(facts.bound_L11)
    BG1, G2C, F2G1 = x["B"].dot(x["G1"]), x["G2"].dot(x["C"]), x["F2"].dot(x["G1"])
    Z, I = rational_zeros(n, n), rational_identity(n)
    A0 = np.block([[x["A"], BG1], [Z, x["A"] - G2C]])
    A_tau2 = np.block([[Z, Z], [c11 * G2C, c3 * BG1]])
    A_tau1 = rational_zeros(2 * n, 2 * n)
    zero_r = rational_zeros(n, r)
    columns = [np.vstack([x["E"], zero_r]), np.vstack([zero_r, x["E"]]), np.vstack([zero_r, -x["E"]]),
               np.vstack([Z, -BG1]), np.vstack([rational_zeros(n, q), -x["G2"]])]
    E = np.hstack([_pad(block, cols=b) for block in columns])
    zero_q = rational_zeros(r, n)
    now = [np.hstack([x["F1"], F2G1]), np.hstack([zero_q, x["F1"]]), rational_zeros(r, 2 * n),
           rational_zeros(n, 2 * n), rational_zeros(q, 2 * n)]
    delayed = [rational_zeros(r, 2 * n), np.hstack([zero_q, c3 * F2G1]), np.hstack([zero_q, nu3 * F2G1]),
               np.hstack([Z, nu3 * I]), np.hstack([nu11 * x["C"], rational_zeros(q, n)])]
    F0 = np.vstack([_pad(block, rows=b) for block in now])
    F_tau2 = np.vstack([_pad(block, rows=b) for block in delayed])
    uncertainty = NormBoundedUncertainty(E, F0, (F_tau2, rational_zeros(*F0.shape)), repeated=5, multiplier="diagonal")
    Bw = np.vstack([x["D"], Z])
    G_tau1 = np.hstack([Fraction(plant.lipschitz) * I, Z])
    zero_G = rational_zeros(*G_tau1.shape)
    return DelaySystem(A0, (A_tau2, A_tau1), (plant.tau2, plant.tau1), uncertainty,
                       InputBound(Bw, zero_G, (zero_G, G_tau1)), Bw if jensen_gap else None)


def _embed(size: int, start: int, block: np.ndarray) -> np.ndarray:
    # V with Vᵀ ζ = blockᵀ ζ[start : start + rows(block)]
    out = np.zeros((size, block.shape[1]))
    out[start : start + block.shape[0]] = block
    return out


def agent_gain_factors(plant: ContainmentPlant, facts: GraphFacts, layout: _Layout) -> dict[str, GainFactors]:
    """The affine dependence of :func:`agent_system` on ``G1`` and ``G2``: ``Σ U G Vᵀ`` in ζ coordinates.

    Checked against :func:`agent_system` at random gains in tests/lmi_design/test_containment_scaled.py.
    """
    n, m, q, b = plant.n, plant.m, plant.q, _width(plant)
    B, C, F2 = plant.B, plant.C, plant.F2
    c3, nu3, c11 = facts.center_L3, facts.bound_L3, facts.center_L11
    size = layout.size
    x0, _ = layout.offsets[("x",)]
    xh, _ = layout.offsets[("xh", 0)]
    p0, _ = layout.offsets[("p",)]
    I_n = np.eye(n)

    def rows(top: np.ndarray | None, bottom: np.ndarray | None, width: int) -> np.ndarray:
        return np.vstack([np.zeros((n, width)) if top is None else top, np.zeros((n, width)) if bottom is None else bottom])

    G1_state = [
        (rows(B, None, m), _embed(size, x0 + n, I_n)),                   # B G1 φ_k in ė_k
        (rows(None, c3 * B, m), _embed(size, xh + n, I_n)),              # c3 B G1 φ_k(t−τ2) in φ̇_k
        (rows(None, -B, m), _embed(size, p0 + 3 * b, I_n)),              # −B G1 u_k in φ̇_k
    ]
    p_rows = plant.E.shape[1]

    def unc(block: int, K: np.ndarray) -> np.ndarray:
        out = np.zeros((5 * b, K.shape[1]))
        out[block * b : block * b + p_rows] = K
        return out

    G1_unc = [
        (unc(0, F2), _embed(size, x0 + n, I_n)),                         # F2 G1 φ_k in q1
        (unc(1, c3 * F2), _embed(size, xh + n, I_n)),                    # c3 F2 G1 φ_k(t−τ2) in q2
        (unc(2, nu3 * F2), _embed(size, xh + n, I_n)),                   # ν3 F2 G1 φ_k(t−τ2) in q_c
    ]
    G2_state = [
        (rows(None, -I_n, n), _embed(size, x0 + n, C.T)),                # −G2 C φ_k in φ̇_k
        (rows(None, c11 * I_n, n), _embed(size, xh, C.T)),               # c11 G2 C e_k(t−τ2) in φ̇_k
        (rows(None, -I_n, n), _embed(size, p0 + 4 * b, np.eye(q))),      # −G2 v_k in φ̇_k
    ]
    return {"G1": GainFactors(tuple(G1_state), tuple(G1_unc)), "G2": GainFactors(tuple(G2_state), ())}
