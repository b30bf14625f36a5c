"""Tests of stability.xiong2025_conditions (xiong2025 Theorems 1–3: graph, gains, conditions, bounds).

Every number is checked against an independent computation: the graph's
λmin(L + B) against numpy and sympy on the matrix typed by hand from §4 and the
printed 0.1338; the gains against Remark 8 typed again here; ε, η, ζ, σ, T_o,
T_ob and T_ic against the paper's formulas evaluated by hand; the Lyapunov
solutions against their residual and a Kronecker-product solve; the Hurwitz
verdict against numpy's polynomial roots.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
import sympy
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from stability.errors import DimensionError, GraphError, SpecError
from stability.kang2025_theorem import ConditionCheck
from stability.network import Network
from stability.xiong2025_conditions import Xiong2025Bounds, check_xiong2025_conditions, ftdo_matrices, xiong2025_bounds
from stability.xiong2025_example import (
    XIONG2025_NETWORK,
    XIONG2025_PARAMETERS,
    LeaderBounds,
    Xiong2025Parameters,
    leader_gain_matrix,
    xiong2025_parameters,
)

# xiong2025 §4, typed by hand: L with the printed off-diagonal 1s read as -1, B = diag(1, 0, 0, 0, 0).
L_PAPER = np.array([[2, -1, -1, 0, 0], [-1, 2, 0, -1, 0], [-1, 0, 2, -1, 0],
                    [0, -1, -1, 3, -1], [0, 0, 0, -1, 1]], dtype=float)
B_PAPER = np.diag([1.0, 0, 0, 0, 0])
LAM = float(np.linalg.eigvalsh(L_PAPER + B_PAPER)[0])
P = XIONG2025_PARAMETERS
# An illustrative leader: f_01 ≡ 0 and constant g_0k as in §4, unit gradients of f_02, f_03, |u_0| <= 5.
UNIT_LEADER = LeaderBounds((0.0, 1.0, 1.0), (0.0, 0.0), (5.0, 5.0), 1.0, 5.0)
G_BAR = (1.0, 1.0)  # g_i1 = 1, g_i2 = 1/D with D = 1 (D is in the paper's ref. [46], not in the text)


def conditions(params: Xiong2025Parameters = P, **kw: object) -> dict[str, ConditionCheck]:
    kw = {"leader": UNIT_LEADER, "g_bar": G_BAR, **kw}
    return {c.name: c for c in check_xiong2025_conditions(XIONG2025_NETWORK, params, **kw)}  # type: ignore[arg-type]


def scaled_network(s: float) -> Network:
    """The §4 graph with every weight multiplied by s (so λmin(L + B) = s·0.1338)."""
    edges = [[i + 1, j + 1, s * w] for (i, j), w in np.ndenumerate(XIONG2025_NETWORK.adjacency) if w]
    return Network.from_edges(edges, n_followers=5, n_leaders=1)


# ---------------------------------------------------------------------------
# The graph
# ---------------------------------------------------------------------------

def test_network_is_the_paper_graph() -> None:
    net = XIONG2025_NETWORK
    assert (net.n_agents, net.n_followers, net.n_leaders) == (6, 5, 1)
    assert net.adjacency[0, 5] == 1.0 and not net.adjacency[1:5, 5].any()  # only follower 1 hears the leader
    assert np.array_equal(net.follower_laplacian, L_PAPER)
    assert np.array_equal(L_PAPER.sum(axis=1), np.zeros(5))  # the sign reading: rows sum to zero
    assert net.L12[:, 0].tolist() == [-1.0, 0, 0, 0, 0]
    H = leader_gain_matrix(net)
    assert np.array_equal(H, L_PAPER + B_PAPER) and np.array_equal(H, net.L11)
    assert not H.flags.writeable


def test_lambda_min_is_the_printed_0_1338() -> None:
    H = leader_gain_matrix(XIONG2025_NETWORK)
    lam = float(np.linalg.eigvalsh(H)[0])
    assert lam == pytest.approx(LAM, rel=1e-12)
    # independent: the smallest root of det(sI - H), exactly from the integer matrix
    s = sympy.symbols("s")
    poly = sympy.Matrix(L_PAPER.astype(int) + B_PAPER.astype(int)).charpoly(s).as_expr()
    roots = sorted(float(r) for r in sympy.Poly(poly, s).nroots(n=30))
    assert lam == pytest.approx(roots[0], rel=1e-12)
    assert round(lam, 4) == 0.1338


def test_leader_weight_enters_B() -> None:
    net = Network.from_edges([[1, 2, 1.0], [2, 1, 1.0], [2, 3, 2.5]], n_followers=2, n_leaders=1)
    assert leader_gain_matrix(net).tolist() == [[1.0, -1.0], [-1.0, 3.5]]


@pytest.mark.parametrize(("edges", "nf", "nl", "words"), [
    ([[1, 2, 1.0], [2, 1, 1.0], [1, 4, 1.0]], 3, 1, ["follower 3 is not reached by leader 1 (agent 4)"]),
    ([[1, 2, 1.0], [1, 3, 1.0]], 2, 1, ["follower 1 hears follower 2 with weight 1.0 but "
                                        "follower 2 hears follower 1 with weight 0.0"]),
    ([[1, 2, 1.0], [2, 1, 2.0], [1, 3, 1.0]], 2, 1, ["undirected", "weight 2.0"]),
    ([[1, 2, -1.0], [2, 1, -1.0], [1, 3, 1.0]], 2, 1, ["nonnegative", "follower 1 hearing follower 2"]),
    ([[1, 2, 1.0]], 1, 2, ["exactly one leader", "has 2"]),
])
def test_graph_errors_name_the_agents(edges: list, nf: int, nl: int, words: list[str]) -> None:
    with pytest.raises(GraphError) as err:
        leader_gain_matrix(Network.from_edges(edges, n_followers=nf, n_leaders=nl))
    for w in words:
        assert w in str(err.value)


def test_unreached_follower_of_the_paper_graph() -> None:
    # cut 4–5: follower 5 loses its only link
    edges = [[i + 1, j + 1, 1.0] for i, j in np.argwhere(XIONG2025_NETWORK.adjacency)
             if {i, j} != {3, 4}]
    with pytest.raises(GraphError, match="follower 5 is not reached by leader 1"):
        leader_gain_matrix(Network.from_edges(edges, n_followers=5, n_leaders=1))
    with pytest.raises(SpecError, match="network"):
        leader_gain_matrix(L_PAPER)  # type: ignore[arg-type]


# ---------------------------------------------------------------------------
# Parameters (Remark 8, typed again)
# ---------------------------------------------------------------------------

def test_remark8_scenario1() -> None:
    assert (P.n, P.l, P.mu, P.c_n, P.rho, P.varrho) == (3, 4, 2.0, 10.0, 0.8, 1.2)
    assert P.alpha == (2.7,) * 3 and P.beta == (7.8,) * 3
    assert P.k == (24, 24, 216, 216, 864, 864, 1296, 1296)
    assert P.K == ((1.1, 0.8, 0.1), (8.3, 0.8, 0.1), (0.6, 0.8, 0.1))
    assert P.kappa == ((5, 0.2, 0.1), (5, 0.83, 0.1)) and P.tau == (0.1, 0.1)
    assert (P.mu1, P.mu2, P.lambda_) == (0.5, 1.1, 5.0)
    # γ_k = 0.1/λ, 0.1/λ, 0.4/λ (read as quotients): γ_k λ is the round number
    assert [g * LAM for g in P.gamma] == pytest.approx([0.1, 0.1, 0.4], rel=1e-12)
    assert P.gamma[0] == pytest.approx(0.1 / 0.1338, rel=1e-3)


def test_scenario2_changes_only_gamma_and_c3() -> None:
    p2 = xiong2025_parameters(2)
    assert [g * LAM for g in p2.gamma] == pytest.approx([20.0] * 3, rel=1e-12)
    assert p2.c_n == 50.0
    assert dataclasses.replace(p2, gamma=P.gamma, c_n=P.c_n) == P
    assert xiong2025_parameters(1) == P
    with pytest.raises(SpecError, match="scenario"):
        xiong2025_parameters(3)  # type: ignore[arg-type]


def test_eta_zeta_by_hand() -> None:
    # (30): min over K_j2 = 0.8 and κ_j1/τ_j = 50; K_j3 = 0.1 and κ_j3/τ_j = 1
    assert P.eta == pytest.approx(2 ** 0.75 * 0.8, rel=1e-14)
    assert P.zeta == pytest.approx(2 ** 1.05 * 5 ** -0.05 * 0.1, rel=1e-14)


@pytest.mark.parametrize(("change", "cls", "field", "words"), [
    ({"beta": (7.8, 7.8)}, DimensionError, "beta", "expected 3 entries (n = 3, the length of alpha), got 2"),
    ({"gamma": (1.0,) * 4}, DimensionError, "gamma", "got 4"),
    ({"alpha": (2.7,)}, DimensionError, "alpha", "n >= 2"),
    ({"k": (24,) * 7}, DimensionError, "k", "expected 8 entries (2l, l = 4), got 7"),
    ({"K": ((1, 1, 1),) * 2}, DimensionError, "K", "expected 3×3"),
    ({"kappa": ((5, 0.2), (5, 0.83, 0.1))}, DimensionError, "kappa[0]", "expected 3 entries"),
    ({"tau": (0.1,)}, DimensionError, "tau", "expected 2 entries"),
    ({"rho": 1.2}, SpecError, "rho", "expected a finite number in (0, 1), got 1.2"),
    ({"rho": 0.0}, SpecError, "rho", "got 0.0"),
    ({"varrho": 1.0}, SpecError, "varrho", "expected a finite number > 1, got 1.0"),
    ({"l": 1, "k": (1, 1)}, SpecError, "l", ">= 2"),
    ({"alpha": (2.7, -1.0, 2.7)}, SpecError, "alpha[1]", "> 0"),
    ({"tau": (0.1, 0.0)}, SpecError, "tau[1]", "> 0"),
    ({"mu": math.nan}, SpecError, "mu", "nan"),
    ({"K": "gains"}, SpecError, "K", "rows"),
])
def test_parameter_errors_name_the_field(change: dict, cls: type, field: str, words: str) -> None:
    with pytest.raises(cls) as err:
        dataclasses.replace(P, **change)
    assert err.type is cls and err.value.field == field
    assert words in str(err.value)


def test_leader_bounds_validation() -> None:
    assert UNIT_LEADER.n == 3
    with pytest.raises(DimensionError) as err:
        LeaderBounds((0.0, 1.0, 1.0), (0.0,), (5.0, 5.0), 1.0, 5.0)
    assert err.value.field == "g_lipschitz" and "expected 2 entries" in str(err.value)
    with pytest.raises(SpecError, match="u0_bound"):
        LeaderBounds((0.0, 1.0), (0.0,), (5.0,), 1.0, -1.0)


# ---------------------------------------------------------------------------
# FTDO matrices and the Hurwitz verdict
# ---------------------------------------------------------------------------

def test_ftdo_matrices_by_hand() -> None:
    A1, A2 = ftdo_matrices([1, 2, 3, 4, 5, 6])
    assert A1.tolist() == [[-1, 1, 0], [-3, 0, 1], [-5, 0, 0]]
    assert A2.tolist() == [[-2, 1, 0], [-4, 0, 1], [-6, 0, 0]]
    A1, A2 = ftdo_matrices(P.k)
    six = np.polynomial.polynomial.polypow([6.0, 1.0], 4)[::-1]  # (s + 6)^4, highest power first
    assert np.poly(A1) == pytest.approx(six) and np.poly(A2) == pytest.approx(six)
    with pytest.raises(DimensionError, match="k: expected an even number"):
        ftdo_matrices([1, 2, 3])


@settings(max_examples=60, deadline=None)
@given(st.lists(st.floats(-5.0, 60.0, allow_nan=False), min_size=2, max_size=5))
def test_hurwitz_verdict_matches_roots(odd: list[float]) -> None:
    """The exact Routh verdict of A1 agrees with numpy's roots away from the boundary."""
    roots = np.roots([1.0, *odd])
    abscissa = float(roots.real.max())
    assume(abs(abscissa) > 1e-4)
    k = tuple(x for g in odd for x in (g, 1.0))  # A2's gains do not matter here
    p = dataclasses.replace(P, l=len(odd), k=k)
    assert conditions(p)["ftdo_hurwitz_A1"].holds == (abscissa < 0)


def test_non_hurwitz_gains_fail_the_named_condition() -> None:
    bad = dataclasses.replace(P, k=(-24,) + P.k[1:])
    c = conditions(bad)
    assert not c["ftdo_hurwitz_A1"].holds and c["ftdo_hurwitz_A1"].required
    assert c["ftdo_hurwitz_A2"].holds
    assert c["ftdo_hurwitz_A1"].values["spectral_abscissa"] > 0
    with pytest.raises(SpecError) as err:
        xiong2025_bounds(XIONG2025_NETWORK, bad)
    assert err.value.field == "k" and "A1 is not Hurwitz" in str(err.value)
    # s^2 + 1 (roots ±i) is not Hurwitz; numpy's eigenvalues sit on the axis
    marginal = dataclasses.replace(P, l=2, k=(0.0, 3.0, 1.0, 2.0))
    assert not conditions(marginal)["ftdo_hurwitz_A1"].holds
    assert conditions(marginal)["ftdo_hurwitz_A2"].holds


# ---------------------------------------------------------------------------
# Conditions
# ---------------------------------------------------------------------------

def test_remark8_verdicts() -> None:
    c = conditions()
    assert list(c) == [
        "observer_epsilon", "observer_mu_stated", "observer_mu_required", "observer_c_n",
        "observer_gamma_1", "observer_gamma_2", "observer_gamma_3",
        "ftdo_hurwitz_A1", "ftdo_hurwitz_A2", "ftdo_rho", "ftdo_varrho", "ftdo_exponents",
        "ftdo_small_iota", "tracking_eta", "tracking_zeta", "tracking_sigma", "tracking_mu",
        "tracking_lambda"]
    assert [n for n, x in c.items() if not x.holds] == [
        "observer_mu_stated", "observer_gamma_2", "observer_gamma_3"]
    # the paper's own violation: stated, not required; the proof's condition holds
    assert c["observer_mu_stated"].stated and not c["observer_mu_stated"].required
    assert c["observer_mu_required"].holds and not c["observer_mu_required"].stated
    for x in c.values():
        assert x.source.startswith("xiong2025") and all(math.isfinite(v) for v in x.values.values())
    # scenario 2's γ_k λ = 20 dominate the same leader
    assert [n for n, x in conditions(xiong2025_parameters(2)).items() if not x.holds] == ["observer_mu_stated"]


def test_epsilon_by_hand() -> None:
    eps_alpha = 2.7 * (2 * LAM) ** (1 - 1 / 4)
    eps_beta = 7.8 * 5 ** (-1 / 4) * (2 * LAM) ** (1 + 1 / 4)
    c = conditions()["observer_epsilon"]
    assert c.values["epsilon"] == pytest.approx(min(eps_alpha, eps_beta), rel=1e-12)
    assert eps_alpha == pytest.approx(1.0046, abs=1e-4) and eps_beta == pytest.approx(1.0040, abs=1e-4)


def test_gamma_and_c_n_against_the_leader_bounds() -> None:
    c = conditions()
    assert c["observer_gamma_2"].values["gamma*lambda_min"] == pytest.approx(0.1)
    assert c["observer_gamma_2"].values["rhs"] == 1.0
    # the largest gradients Remark 8's γ tolerate: 0.1 for f_02, 0.4 for f_03
    ok = LeaderBounds((0.0, 0.0999, 0.3999), (0.0, 0.0), (5.0, 5.0), 1.0, 5.0)
    assert all(conditions(leader=ok)[f"observer_gamma_{k}"].holds for k in (1, 2, 3))
    # the g-term: max‖∇g_01‖·max|x_02| = 0.5·0.25 adds to the f-term of γ_1
    g = LeaderBounds((0.0, 0.0, 0.0), (0.5, 0.0), (0.25, 5.0), 1.0, 5.0)
    assert conditions(leader=g)["observer_gamma_1"].values["rhs"] == 0.125
    assert not conditions(leader=g)["observer_gamma_1"].holds  # 0.1 < 0.125
    # c_3 = 10 against ḡ_03 ū_0
    assert conditions(leader=LeaderBounds((0, 0, 0), (0, 0), (0, 0), 2.0, 5.0))["observer_c_n"].holds
    assert not conditions(leader=LeaderBounds((0, 0, 0), (0, 0), (0, 0), 2.0, 5.01))["observer_c_n"].holds


def test_sigma_by_hand() -> None:
    c = conditions()["tracking_sigma"]
    hand = 2 * min(1.1 - 0.5 - 1 / 2, 8.3 - 0.5 - 1 / 2, 0.6 - 0.5, 0.2 / 0.1 - 0.5 - 1 / 2,
                   0.83 / 0.1 - 0.5 - 1 / 2)
    assert c.values["sigma"] == pytest.approx(hand) and hand == pytest.approx(0.2)
    # ḡ_2 = 1/D enters K_21 and κ_32/τ_3: both 7.8 - ḡ_2/2, negative beyond ḡ_2 = 15.6
    assert conditions(g_bar=(1.0, 15.0))["tracking_sigma"].holds
    big = conditions(g_bar=(1.0, 16.0))["tracking_sigma"]
    assert not big.holds and big.values["sigma"] == pytest.approx(2 * (7.8 - 8.0))


def test_failing_conditions_are_reported_not_raised() -> None:
    c = conditions(dataclasses.replace(P, mu=0.8))
    assert not c["observer_epsilon"].holds and not c["observer_mu_required"].holds
    assert c["observer_mu_stated"].holds
    c = conditions(dataclasses.replace(P, rho=0.7))  # ρ_4 = 4·0.7 - 3 < 0
    assert not c["ftdo_exponents"].holds and c["ftdo_exponents"].values["rho_4"] == pytest.approx(-0.2)
    assert not c["ftdo_small_iota"].holds and not c["ftdo_small_iota"].required
    c = conditions(dataclasses.replace(P, mu1=1.2, lambda_=-1.0,
                                       K=((1.1, 0.0, 0.1), (8.3, 0.8, 0.1), (0.6, 0.8, -0.1))))
    assert [n for n in ("tracking_eta", "tracking_zeta", "tracking_mu", "tracking_lambda")
            if not c[n].holds] == ["tracking_eta", "tracking_zeta", "tracking_mu", "tracking_lambda"]


def test_condition_argument_errors() -> None:
    with pytest.raises(DimensionError) as err:
        conditions(leader=LeaderBounds((0.0, 1.0), (0.0,), (5.0,), 1.0, 5.0))
    assert err.value.field == "leader.f_lipschitz" and "expected n = 3" in str(err.value)
    with pytest.raises(DimensionError) as err:
        conditions(g_bar=(1.0, 1.0, 20.0))
    assert err.value.field == "g_bar" and "got 3" in str(err.value)
    with pytest.raises(SpecError, match="leader"):
        conditions(leader=(0.0, 1.0, 1.0))
    with pytest.raises(SpecError, match="params"):
        check_xiong2025_conditions(XIONG2025_NETWORK, {}, leader=UNIT_LEADER, g_bar=G_BAR)  # type: ignore[arg-type]


@settings(max_examples=40, deadline=None)
@given(eps=st.floats(0.05, 20.0), scale=st.floats(0.2, 5.0), mu=st.floats(1.0, 4.0))
def test_epsilon_and_T_o_round_trip(eps: float, scale: float, mu: float) -> None:
    """Gains built from ε and λ by Theorem 1's formulas give back ε, and T_o = nμπ/ε."""
    net = scaled_network(scale)
    lam = scale * LAM
    a = eps / (2 * lam) ** (1 - 1 / (2 * mu))
    b = eps * 5 ** (1 / (2 * mu)) / (2 * lam) ** (1 + 1 / (2 * mu))
    p = dataclasses.replace(P, alpha=(a,) * 3, beta=(b, 2 * b, b), mu=mu)
    c = {x.name: x for x in check_xiong2025_conditions(net, p, leader=UNIT_LEADER, g_bar=G_BAR)}
    assert c["observer_epsilon"].values["lambda_min"] == pytest.approx(lam, rel=1e-10)
    assert c["observer_epsilon"].values["epsilon"] == pytest.approx(eps, rel=1e-10)
    assert xiong2025_bounds(net, p).T_o == pytest.approx(3 * mu * math.pi / eps, rel=1e-10)


# ---------------------------------------------------------------------------
# Bounds
# ---------------------------------------------------------------------------

def _kron_lyapunov(A: np.ndarray, Q: np.ndarray) -> np.ndarray:
    """Solve AᵀP + PA = -Q as (I⊗Aᵀ + Aᵀ⊗I) vec P = -vec Q (column-major vec)."""
    n = A.shape[0]
    M = np.kron(np.eye(n), A.T) + np.kron(A.T, np.eye(n))
    return np.linalg.solve(M, -Q.flatten(order="F")).reshape((n, n), order="F")


def test_bounds_of_remark8() -> None:
    b = xiong2025_bounds(XIONG2025_NETWORK, P)
    assert isinstance(b, Xiong2025Bounds)
    A1, A2 = ftdo_matrices(P.k)
    for A, Pm, Q in ((A1, b.P1, b.Q1), (A2, b.P2, b.Q2)):
        assert np.array_equal(Q, np.eye(4))
        res = Q + Pm @ A + A.T @ Pm
        assert np.abs(res).max() <= 1e-9 * np.abs(Pm).max()
        assert np.array_equal(Pm, Pm.T) and np.linalg.eigvalsh(Pm)[0] > 0
        assert Pm == pytest.approx(_kron_lyapunov(A, Q), rel=1e-6)
    # T_o = nμπ/ε
    assert b.T_o == pytest.approx(3 * 2 * math.pi / b.epsilon, rel=1e-12)
    assert b.T_o == pytest.approx(18.78, abs=0.01)
    # T_ob = λmax(P1)^r/(r1 r) + 1/(r2 σ Υ^σ), r = 0.2, σ = 0.2, Υ = λmin(P2), Q = I
    e1, e2 = np.linalg.eigvalsh(b.P1), np.linalg.eigvalsh(b.P2)
    hand = e1[-1] ** 0.2 / ((1 / e1[-1]) * 0.2) + 1 / ((1 / e2[-1]) * 0.2 * e2[0] ** 0.2)
    assert b.upsilon == pytest.approx(e2[0]) and b.T_ob == pytest.approx(hand, rel=1e-9)
    # T_ic = T_ob + 2/(ζ(μ2-1)) + 2/(η(2^((1+μ1)/2) - 1)(1-μ1)), η, ζ typed from (30)
    eta, zeta = 2 ** 0.75 * 0.8, 2 ** 1.05 * 5 ** -0.05 * 0.1
    t_ic = b.T_ob + 2 / (zeta * 0.1) + 2 / (eta * (2 ** 0.75 - 1) * 0.5)
    assert b.T_ic == pytest.approx((t_ic,) * 5, rel=1e-12)
    assert b.T_ic[0] - b.T_ob == pytest.approx(109.05, abs=0.01)
    assert b.T == pytest.approx(b.T_o + t_ic, rel=1e-12)
    assert not b.P1.flags.writeable


def test_bounds_options_and_errors() -> None:
    base = xiong2025_bounds(XIONG2025_NETWORK, P)
    half = xiong2025_bounds(XIONG2025_NETWORK, P, upsilon=base.upsilon / 2)
    assert half.T_ob > base.T_ob and half.upsilon == base.upsilon / 2
    Q = np.diag([1.0, 2.0, 3.0, 4.0])
    b = xiong2025_bounds(XIONG2025_NETWORK, P, Q1=Q, Q2=2 * np.eye(4))
    A1, _ = ftdo_matrices(P.k)
    assert np.abs(Q + b.P1 @ A1 + A1.T @ b.P1).max() <= 1e-9 * np.abs(b.P1).max()
    assert b.P2 == pytest.approx(2 * base.P2, rel=1e-9)
    for kw, cls, field in [({"Q1": np.eye(3)}, DimensionError, "Q1"),
                           ({"Q2": -np.eye(4)}, SpecError, "Q2"),
                           ({"Q1": [[1.0, 0.5, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]},
                            SpecError, "Q1"),
                           ({"upsilon": 2 * base.upsilon}, SpecError, "upsilon")]:
        with pytest.raises(cls) as err:
            xiong2025_bounds(XIONG2025_NETWORK, P, **kw)
        assert err.value.field == field
    for change, field in [({"mu": 0.8}, "mu"), ({"mu1": 1.2}, "mu1"), ({"mu2": 0.9}, "mu2")]:
        with pytest.raises(SpecError) as err:
            xiong2025_bounds(XIONG2025_NETWORK, dataclasses.replace(P, **change))
        assert err.value.field == field


def test_package_exports() -> None:
    import stability
    import stability.xiong2025_conditions as conditions
    import stability.xiong2025_example as example

    for mod in (conditions, example):
        for name in mod.__all__:
            assert name in stability.__all__ and getattr(stability, name) is getattr(mod, name)


def test_theorem2_bound_is_not_scale_invariant_so_not_proved() -> None:
    # Q_i → c Q_i scales P_i by c and leaves every hypothesis of Theorem 2 unchanged (A_i Hurwitz,
    # Q_i ≻ 0, 0 < Υ ≤ λmin(P2) with Υ scaled too); a bound would not move. The printed one does,
    # monotonically towards 0 (term 1 ∝ c1^r, term 2 ∝ c2^(−σ)), so it is reported as not proved.
    base = xiong2025_bounds(XIONG2025_NETWORK, P)
    times = [xiong2025_bounds(XIONG2025_NETWORK, P, Q1=c * np.eye(4), Q2=np.eye(4) / c).T_ob
             for c in (1.0, 1e-2, 1e-4, 1e-6)]
    assert all(a > b for a, b in zip(times, times[1:])) and times[-1] < 0.2 * times[0]
    assert base.proved["T_ob"] is False and base.proved["T"] is False and base.proved["T_o"] is True
    # The exact scaling law of the printed formula: T_ob(c1 Q1, c2 Q2) = term1·c1^r + term2·c2^(−σ).
    r, sigma = 1 - P.rho, P.varrho - 1
    p1, p2 = np.linalg.eigvalsh(base.P1), np.linalg.eigvalsh(base.P2)
    term1 = p1[-1] ** r / (r * np.linalg.eigvalsh(base.Q1)[0] / p1[-1])
    term2 = 1.0 / (sigma * (np.linalg.eigvalsh(base.Q2)[0] / p2[-1]) * p2[0] ** sigma)
    assert base.T_ob == pytest.approx(term1 + term2, rel=1e-9)
    for c1, c2 in ((1e-2, 1e3), (10.0, 0.5)):
        scaled = xiong2025_bounds(XIONG2025_NETWORK, P, Q1=c1 * np.eye(4), Q2=c2 * np.eye(4)).T_ob
        assert scaled == pytest.approx(term1 * c1 ** r + term2 * c2 ** -sigma, rel=1e-6)


def test_theorem1_observer_gains_meet_exactly_the_conditions_they_target():
    from stability.xiong2025_conditions import theorem1_observer_gains

    lead = LeaderBounds((0.0, 10.05, 200.25), (0.0, 0.0), (4.5, 24.625), 20.0, 61.2)
    lam = float(np.linalg.eigvalsh(leader_gain_matrix(XIONG2025_NETWORK))[0])
    designed = theorem1_observer_gains(XIONG2025_NETWORK, XIONG2025_PARAMETERS, leader=lead, margin=1.0)
    checks = {c.name: c for c in check_xiong2025_conditions(XIONG2025_NETWORK, designed, leader=lead,
                                                            g_bar=(1.0, 1.0))}
    for name in ("observer_c_n", "observer_gamma_1", "observer_gamma_2", "observer_gamma_3"):
        assert checks[name].holds
    # margin 1: the minimum itself, recomputed by hand (γ_k λ = the gradient bound; c_3 = ḡ ū)
    assert designed.c_n == pytest.approx(20.0 * 61.2)
    assert designed.gamma[1] * lam == pytest.approx(10.05) and designed.gamma[2] * lam == pytest.approx(200.25)
    assert designed.gamma[0] == XIONG2025_PARAMETERS.gamma[0]  # already enough: f_01 = 0, g_01 constant
    assert designed.alpha == XIONG2025_PARAMETERS.alpha and designed.k == XIONG2025_PARAMETERS.k
    with pytest.raises(SpecError, match="margin"):
        theorem1_observer_gains(XIONG2025_NETWORK, XIONG2025_PARAMETERS, leader=lead, margin=0.9)
