"""The containment closed loop (lmi_design/containment.py) against the agents themselves.

* β' = (e, φ̃) from closed_loop() — nominal part, uncertainty blocks and Lipschitz input — gives the
  same derivative as the agents (1) with the protocol (2) of zhou2025, computed agent by agent;
* block-structured Lyapunov matrices: K identical decoupled copies certify exactly what one copy does;
* the repeated-block multiplier contains the scalar one;
* the coefficients are exact: a product such as 3·2·G1[0, 0] is not a float64, and the certified
  closed loop is that of the stored gains, not of a float rounding of it.
"""

from fractions import Fraction

import numpy as np
import pytest

from lmi_design.containment import ContainmentPlant, closed_loop
from lmi_design.lkf import BlockStructure, DelaySystem, LKFChoice, NormBoundedUncertainty, build_lkf_conditions
from lmi_design.solve import solve_conditions
from stability.errors import GraphError, SpecError
from stability.network import Network



def _plant(network, **overrides) -> ContainmentPlant:
    values = dict(A=[[-1.0, 1.6], [-1.6, 0.0]], B=[[1.0], [2.0]], C=[[1.0, 1.0]], D=0.1 * np.eye(2),
                  E=2 * np.eye(2), F1=0.05 * np.eye(2), F2=[[0.05], [0.05]], lipschitz=0.5, tau1=0.2, tau2=0.35,
                  network=network)
    values.update(overrides)
    return ContainmentPlant(**values)


@pytest.mark.parametrize("seed", range(4))
def test_closed_loop_matches_agents_and_protocol(seed: int, zhou2025_network) -> None:
    rng = np.random.default_rng(seed)
    plant = _plant(zhou2025_network)
    net = plant.network
    n, M, N = 2, 8, 11
    G1, G2 = rng.standard_normal((1, 2)), rng.standard_normal((2, 1))
    H = rng.uniform(-1, 1, (2, 2))
    H /= max(1.0, np.linalg.norm(H, 2))
    A_bar, B_bar = plant.A + plant.E @ H @ plant.F1, plant.B + plant.E @ H @ plant.F2
    g = lambda v: 0.5 * np.sin(v)
    x, x1, x2 = (rng.standard_normal((N, n)) for _ in range(3))  # x(t), x(t−τ1), x(t−τ2)
    phi, phi2 = rng.standard_normal((M, n)), rng.standard_normal((M, n))
    a = net.adjacency
    phi_dot = np.array([
        A_bar @ phi[k] + B_bar @ G1 @ sum(a[k, j] * (phi2[k] - phi2[j]) for j in range(M))
        + G2 @ (sum(a[k, j] * (plant.C @ (x2[k] - x2[j])) for j in range(N)) - plant.C @ phi[k])
        for k in range(M)
    ])
    u = np.vstack([phi @ G1.T, np.zeros((N - M, 1))])
    x_dot = x @ A_bar.T + u @ B_bar.T + g(x1) @ plant.D.T
    W = net.containment_weights()
    L11 = net.L11
    e_of = lambda s: (s[:M] - W @ s[M:]).ravel()
    eps_of = lambda s: np.kron(L11, np.eye(n)) @ e_of(s)
    direct = np.concatenate([e_of(x_dot), eps_of(x_dot) - phi_dot.ravel()])

    system = closed_loop(plant, G1, G2, multiplier="full").to_float()
    H_big = np.kron(np.eye(2 * M), H)
    unc = system.uncertainty
    A0 = system.A0 + unc.E @ H_big @ unc.F0
    A2 = system.A_delayed[0] + unc.E @ H_big @ unc.F_delayed[0]
    beta = np.concatenate([e_of(x), eps_of(x) - phi.ravel()])
    beta2 = np.concatenate([e_of(x2), eps_of(x2) - phi2.ravel()])
    w = (g(x1[:M]) - g(W @ x1[M:])).ravel()           # vanishes with e(t − τ1)
    d = (g(W @ x1[M:]) - W @ g(x1[M:])).ravel()        # Jensen gap on the leaders
    model = A0 @ beta + A2 @ beta2 + system.input_bound.Bw @ (w + d)
    np.testing.assert_allclose(model, direct, atol=1e-12)
    # the Lipschitz bound used by the certificate holds: ‖w‖ ≤ ℓ ‖e(t − τ1)‖
    G_tau1 = system.input_bound.G_delayed[1]
    beta1 = np.concatenate([e_of(x1), np.zeros(M * n)])
    assert np.linalg.norm(w) <= np.linalg.norm(G_tau1 @ beta1) + 1e-12


def test_closed_loop_coefficients_are_exact(zhou2025_network) -> None:
    plant = _plant(zhou2025_network)
    g = 0.1  # 3·2·0.1 and 0.05·0.1 both round in float64
    system = closed_loop(plant, [[g, 0.0]], [[0.0], [0.0]])
    degree = Fraction(plant.network.L11[1, 1])  # follower 2 hears followers 1, 7 and leader 10
    assert degree == 3
    # row 2·1 + 1 (second state of follower 2), column 2·1 (first state): A + L11_22 · (B G1)[1, 0]
    entry = system.A0[3, 2]
    assert entry == Fraction(plant.A[1, 0]) + degree * 2 * Fraction(g)
    assert entry != Fraction(float(plant.A[1, 0]) + 3.0 * (2.0 * g))
    assert system.uncertainty.F0[0, 0] == Fraction(0.05) + Fraction(plant.network.L11[0, 0]) * Fraction(0.05) * Fraction(g)
    assert system.A0.dtype == object and system.to_float().A0.dtype == np.float64


def test_structured_lkf_on_identical_copies_matches_one_copy() -> None:
    A, Ad = np.array([[-2.0, 0.0], [0.0, -0.9]]), np.array([[-1.0, 0.0], [-1.0, -1.0]])
    K = 3
    for h, expected in ((4.4, True), (4.5, False)):
        copies = DelaySystem(np.kron(np.eye(K), A), (np.kron(np.eye(K), Ad),), (h,))
        conditions = build_lkf_conditions(copies, LKFChoice("jensen"), structure=BlockStructure(((K, 2, "a"),)))
        assert {v.name for v in conditions.variables} == {"P_a", "S1_a", "R1_a"}
        assert solve_conditions(conditions).strictly_feasible is expected
        single = build_lkf_conditions(DelaySystem(A, (Ad,), (h,)), LKFChoice("jensen"))
        assert solve_conditions(single).strictly_feasible is expected


def test_repeated_multiplier_contains_the_scalar_one() -> None:
    A = np.kron(np.eye(2), np.array([[-1.0, 1.0], [-1.0, -0.5]]))
    Ad = 0.2 * np.eye(4)
    E, F = np.kron(np.eye(2), 0.6 * np.eye(2)), np.eye(4)
    scalar = DelaySystem(A, (Ad,), (0.5,), uncertainty=NormBoundedUncertainty(E, F))
    repeated = DelaySystem(A, (Ad,), (0.5,), uncertainty=NormBoundedUncertainty(E, F, repeated=2))
    margin_scalar = solve_conditions(build_lkf_conditions(scalar, LKFChoice("jensen"))).margin
    margin_repeated = solve_conditions(build_lkf_conditions(repeated, LKFChoice("jensen"))).margin
    assert margin_repeated >= margin_scalar - 1e-7


def test_structure_validation() -> None:
    with pytest.raises(SpecError, match="lkf.structure"):
        BlockStructure(((2, 2, "a"), (1, 3, "a")))
    system = DelaySystem(np.eye(2) * -1, (np.zeros((2, 2)),), (1.0,))
    with pytest.raises(SpecError, match="order 0"):
        build_lkf_conditions(system, LKFChoice("wirtinger"), structure=BlockStructure(((2, 1, "a"),)))
    with pytest.raises(SpecError, match="covering"):
        build_lkf_conditions(system, LKFChoice("jensen"), structure=BlockStructure(((3, 1, "a"),)))
    with pytest.raises(SpecError, match="uncertainty.repeated"):
        NormBoundedUncertainty(np.eye(2), np.eye(2), repeated=0)


def test_plant_validation_names_the_field(zhou2025_network) -> None:
    with pytest.raises(SpecError, match="delays.tau2"):
        _plant(zhou2025_network, tau2=-0.1)
    with pytest.raises(SpecError, match="system.B"):
        _plant(zhou2025_network, B=[[1.0, 2.0, 3.0]])
    unreachable = Network.from_edges([[1, 2, 1.0]], n_followers=2, n_leaders=1)
    with pytest.raises(GraphError, match="2"):
        _plant(unreachable)


PRINTED_G1 = [[0.0194, 0.0383]]
PRINTED_G2 = [[-0.0768], [0.3482]]


@pytest.mark.slow
def test_paper_gains_are_certified_with_separate_blocks(zhou2025_network) -> None:
    """The printed G1, G2 on the printed example: certified (and proved) with separate Lyapunov blocks."""
    from lmi_design.conditions import evaluate_enclosure
    from lmi_design.definiteness import (
        Verdict,
        prove_negative_definite_enclosure,
        prove_positive_definite_enclosure,
    )

    system = closed_loop(_plant(zhou2025_network), PRINTED_G1, PRINTED_G2, multiplier="full", jensen_gap=False)
    structure = BlockStructure(((8, 2, "e"), (8, 2, "obs")))
    conditions = build_lkf_conditions(system, LKFChoice("jensen"), structure=structure)
    result = solve_conditions(conditions, solver="cvxopt-direct")
    assert result.strictly_feasible
    values = conditions.check_values(result.values)
    for condition in conditions.conditions:
        # the rigorous float enclosure (verify()'s fast path); the exact path is covered elsewhere
        negative = condition.sense == "negative"
        prove = prove_negative_definite_enclosure if negative else prove_positive_definite_enclosure
        assert prove(*evaluate_enclosure(condition, values)).verdict is Verdict.VERIFIED, condition.name


@pytest.mark.slow
def test_paper_structure_cannot_certify_the_paper_gains(zhou2025_network) -> None:
    system = closed_loop(_plant(zhou2025_network), PRINTED_G1, PRINTED_G2, multiplier="full", jensen_gap=False)
    structure = BlockStructure(((8, 2, "P1"), (8, 2, "P1")))
    conditions = build_lkf_conditions(system, LKFChoice("jensen"), structure=structure)
    assert not solve_conditions(conditions, solver="cvxopt-direct").strictly_feasible
