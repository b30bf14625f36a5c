"""The team-size-independent condition (lmi_design/containment_scaled.py, derivation containment_scaled.md).

* (S1) the coordinates (e, φ) of the closed loop: T·closed_loop·T⁻¹ has the agent-local form, exactly,
  the uncertain blocks included (a random H);
* (S2) the graph facts: the stated ν is above the spectral norm (numpy, independent) and a lowered ν or a
  moved centre changes the exact 1×1 value's sign or value;
* the gain factors reproduce agent_system at random gains.
"""

from __future__ import annotations

import dataclasses
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from lmi_design._exact import to_float
from lmi_design.conditions import evaluate_exact
from lmi_design.containment import ContainmentPlant, closed_loop
from lmi_design.containment_scaled import GraphFacts, agent_gain_factors, agent_system
from lmi_design.lkf import _Layout, _state_map, _xdot_map
from stability.errors import SpecError
from stability.teams import random_team, ring_team, star_team


def _plant(network, *, E=0.2, tau2=0.3) -> ContainmentPlant:
    return ContainmentPlant(A=[[-1.0, 1.6], [-1.6, 0.0]], B=[[1.0], [2.0]], C=[[1.0, 1.0]], D=0.1 * np.eye(2),
                            E=E * np.eye(2), F1=0.05 * np.eye(2), F2=[[0.05], [0.05]], lipschitz=0.5,
                            tau1=0.2, tau2=tau2, network=network)


G1, G2 = np.array([[0.0194, 0.0383]]), np.array([[-0.0768], [0.3482]])


def _transform(M: int, n: int, L11: np.ndarray) -> np.ndarray:
    # (e, φ) = T (e, φ̃) with φ = (L11 ⊗ I) e − φ̃; T is its own inverse
    I = np.eye(M * n)
    return np.block([[I, np.zeros_like(I)], [np.kron(L11, np.eye(n)), -I]])


@pytest.mark.parametrize("network", [ring_team(5, n_leaders=2), random_team(6, n_leaders=2, seed=3),
                                     star_team(4, n_leaders=1)], ids=["ring", "random", "star"])
def test_the_closed_loop_in_e_phi_coordinates_is_agent_local_but_for_the_delayed_graph_terms(network) -> None:
    plant = _plant(network)
    M, n = plant.M, plant.n
    system = closed_loop(plant, G1, G2)
    T = _transform(M, n, network.L11)
    rng = np.random.default_rng(0)
    H = rng.normal(size=(2, 2))
    H /= np.linalg.norm(H, 2)
    unc = system.uncertainty
    F0, F_tau2 = to_float(unc.F0), to_float(unc.F_delayed[0])
    H_big = np.kron(np.eye(unc.repeated), H)
    A_now = to_float(system.A0) + to_float(unc.E) @ H_big @ F0
    A_del = to_float(system.A_delayed[0]) + to_float(unc.E) @ H_big @ F_tau2
    A_bar, B_bar = plant.A + plant.E @ H @ plant.F1, plant.B + plant.E @ H @ plant.F2
    I_M, Z = np.eye(M), np.zeros((M * n, M * n))
    expected_now = np.block([[np.kron(I_M, A_bar), np.kron(I_M, B_bar @ G1)], [Z, np.kron(I_M, A_bar - G2 @ plant.C)]])
    expected_del = np.block([[Z, Z], [np.kron(network.L11, G2 @ plant.C), np.kron(network.follower_laplacian, B_bar @ G1)]])
    assert np.allclose(T @ A_now @ T, expected_now, atol=1e-12)
    assert np.allclose(T @ A_del @ T, expected_del, atol=1e-12)
    # the Lipschitz input enters e only
    Bw = to_float(system.input_bound.Bw)
    assert np.allclose(T @ Bw, np.vstack([np.kron(I_M, plant.D), np.zeros((M * n, n * M))]))


def test_the_agent_system_with_the_real_interactions_is_the_team() -> None:
    # Substitute u = (N3 ⊗ I)φ(t−τ2), v = (N11 ⊗ C) e(t−τ2) and the uncertain interaction into M copies of
    # the agent system: the team's (e, φ) matrices of (S1) come back.
    network = random_team(5, n_leaders=2, seed=1)
    plant = _plant(network)
    facts = GraphFacts.for_network(network)
    agent = agent_system(plant, G1, G2, facts)
    M, n = plant.M, plant.n
    E = to_float(agent.uncertainty.E)
    b = E.shape[1] // 5
    H = np.diag([0.3, -0.7])
    N3 = facts.center_L3 * np.eye(M) - network.follower_laplacian
    N11 = facts.center_L11 * np.eye(M) - network.L11
    F0, Ft = to_float(agent.uncertainty.F0), to_float(agent.uncertainty.F_delayed[0])
    E_blocks = [E[:, a * b : (a + 1) * b] for a in range(5)]
    # per agent: p1 = H q1, p2 = H q2 (agent-local); the interactions are team maps of the delayed states
    now = np.kron(np.eye(M), to_float(agent.A0) + E_blocks[0][:, :2] @ H @ F0[0:2] + E_blocks[1][:, :2] @ H @ F0[b : b + 2])
    delayed = np.kron(np.eye(M), to_float(agent.A_delayed[0]) + E_blocks[1][:, :2] @ H @ Ft[b : b + 2])
    # p_c = (I⊗H)(N3 ⊗ F2G1) φ(t−τ2), p_u = (N3 ⊗ I) φ(t−τ2), p_v = (N11 ⊗ C) e(t−τ2), in agent-interleaved order
    sel_e = np.kron(np.eye(M), np.hstack([np.eye(n), np.zeros((n, n))]))
    sel_phi = np.kron(np.eye(M), np.hstack([np.zeros((n, n)), np.eye(n)]))
    F2G1 = plant.F2 @ G1
    p_c = np.kron(np.eye(M), H) @ np.kron(N3, F2G1) @ sel_phi
    p_u = np.kron(N3, np.eye(n)) @ sel_phi
    p_v = np.kron(N11, plant.C) @ sel_e
    delayed = delayed + np.kron(np.eye(M), E_blocks[2][:, :2]) @ p_c + np.kron(np.eye(M), E_blocks[3][:, :n]) @ p_u \
        + np.kron(np.eye(M), E_blocks[4][:, :1]) @ p_v
    # the team's (e, φ) form, agent-interleaved
    A_bar, B_bar = plant.A + plant.E @ H @ plant.F1, plant.B + plant.E @ H @ plant.F2
    order = np.concatenate([np.r_[k * n : (k + 1) * n, M * n + k * n : M * n + (k + 1) * n] for k in range(M)])
    I_M, Z = np.eye(M), np.zeros((M * n, M * n))
    team_now = np.block([[np.kron(I_M, A_bar), np.kron(I_M, B_bar @ G1)], [Z, np.kron(I_M, A_bar - G2 @ plant.C)]])
    team_del = np.block([[Z, Z], [np.kron(network.L11, G2 @ plant.C), np.kron(network.follower_laplacian, B_bar @ G1)]])
    assert np.allclose(now, team_now[np.ix_(order, order)], atol=1e-12)
    assert np.allclose(delayed, team_del[np.ix_(order, order)], atol=1e-12)


@settings(max_examples=25, deadline=None, database=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.integers(2, 30), st.integers(1, 4), st.integers(0, 10_000))
def test_the_stated_bounds_are_above_the_spectral_norm(M: int, leaders: int, seed: int) -> None:
    network = random_team(M, n_leaders=leaders, seed=seed)
    facts = GraphFacts.for_network(network)
    for name, L in (("L3", network.follower_laplacian), ("L11", network.L11)):
        N = getattr(facts, f"center_{name}") * np.eye(M) - L
        assert np.linalg.norm(N, 2) <= getattr(facts, f"bound_{name}")
    for condition in facts.conditions(network):
        assert evaluate_exact(condition, {})[0, 0] > 0


@pytest.mark.parametrize("M", [8, 16, 64, 256])
def test_the_facts_of_the_benchmark_teams_are_found_at_once(M: int) -> None:
    # regression: a 6-digit rounding below √(‖N‖₁‖N‖∞) was raised one ulp at a time (1e10 steps, a hang)
    from stability.limits import using

    with using(max_agents=300):
        network = random_team(M, n_leaders=3, seed=M)
    facts = GraphFacts.for_network(network)
    for condition in facts.conditions(network):
        assert evaluate_exact(condition, {})[0, 0] > 0
    assert facts.bound_L3 == float(f"{facts.bound_L3:.6g}")  # a short decimal


def test_a_lowered_bound_or_a_moved_centre_is_seen_by_the_exact_value() -> None:
    network = random_team(12, n_leaders=3, seed=5)
    facts = GraphFacts.for_network(network)
    low = dataclasses.replace(facts, bound_L3=facts.bound_L3 * (1 - 1e-3))
    assert evaluate_exact(low.conditions(network)[0], {})[0, 0] < 0
    moved = dataclasses.replace(facts, center_L3=facts.center_L3 + 5.0)
    assert evaluate_exact(moved.conditions(network)[0], {})[0, 0] < 0
    # the weights are part of the claim: uniform weights give the weaker 1-∞ test, which the stated ν fails
    uniform = dataclasses.replace(facts, weights_L11=(1.0,) * 12)
    assert evaluate_exact(uniform.conditions(network)[1], {})[0, 0] < 0


def test_the_schur_test_is_never_below_the_spectral_norm_whatever_the_weights() -> None:
    from lmi_design.containment_scaled import _schur_ratio

    rng = np.random.default_rng(3)
    for seed in range(20):
        network = random_team(int(rng.integers(2, 25)), n_leaders=2, seed=seed)
        L = network.L11
        center = float(rng.uniform(0, 4))
        weights = tuple(float(w) for w in rng.uniform(0.01, 1.0, L.shape[0]))
        ratio = float(_schur_ratio(L, Fraction(center), weights))
        assert np.linalg.norm(center * np.eye(L.shape[0]) - L, 2) ** 2 <= ratio * (1 + 1e-12)


def test_facts_are_read_strictly() -> None:
    with pytest.raises(SpecError, match="decision.bound_L3"):
        GraphFacts(1.0, 0.0, (1.0,), 1.0, 1.0, (1.0,))
    with pytest.raises(SpecError, match="decision.center_L11"):
        GraphFacts(1.0, 1.0, (1.0,), True, 1.0, (1.0,))  # type: ignore[arg-type]
    with pytest.raises(SpecError, match="decision.bound_L11"):
        GraphFacts.from_decision({"center_L3": 1.0, "bound_L3": 1.0, "weights_L3": [[1.0]], "center_L11": 1.0,
                                  "weights_L11": [[1.0]]})
    with pytest.raises(SpecError, match="decision.weights_L3: expected one row"):
        GraphFacts.from_decision({"center_L3": 1.0, "bound_L3": 1.0, "weights_L3": [1.0], "center_L11": 1.0,
                                  "bound_L11": 1.0, "weights_L11": [[1.0]]})
    with pytest.raises(SpecError, match=r"decision.weights_L3\[1\]"):
        GraphFacts(1.0, 1.0, (1.0, 0.0), 1.0, 1.0, (1.0,))
    network = random_team(3, seed=1)
    with pytest.raises(SpecError, match="decision.weights_L3: expected 3 weights"):
        GraphFacts(1.0, 9.0, (1.0,), 1.0, 9.0, (1.0, 1.0, 1.0)).conditions(network)


def test_gain_factors_reproduce_the_agent_system() -> None:
    network = random_team(6, n_leaders=2, seed=2)
    plant = _plant(network)
    facts = GraphFacts.for_network(network)
    zero = agent_system(plant, np.zeros((1, 2)), np.zeros((2, 1)), facts)
    layout = _Layout(zero, 0)
    factors = agent_gain_factors(plant, facts, layout)
    rng = np.random.default_rng(4)
    for _ in range(3):
        g1, g2 = rng.normal(size=(1, 2)), rng.normal(size=(2, 1))
        system = agent_system(plant, g1, g2, facts)
        xdot = to_float(_xdot_map(system, layout)) - to_float(_xdot_map(zero, layout))
        q = to_float(_state_map(layout, system.uncertainty.F0, system.uncertainty.F_delayed)) \
            - to_float(_state_map(layout, zero.uncertainty.F0, zero.uncertainty.F_delayed))
        xdot_f = sum(U @ g1 @ V.T for U, V in factors["G1"].state) + sum(U @ g2 @ V.T for U, V in factors["G2"].state)
        q_f = sum(U @ g1 @ V.T for U, V in factors["G1"].uncertainty)
        assert np.allclose(xdot, xdot_f, atol=1e-13) and np.allclose(q, q_f, atol=1e-13)
