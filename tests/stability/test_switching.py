"""Tests of stability.switching (kang2025 §3.3 matrices, Ξ0–Ξ3, Theorem 1 conditions).

Every formula is checked against an independent computation: the time
derivative of V1 along the simulated closed loop, the agent-level sums of
(16)–(18), brute-force eigenvalues of inv(A) @ B and of the Kronecker-expanded
``⊗ I_n`` matrices, the per-eigenvalue 2×2 reduction, sympy, and the
comparison inequality (62) evaluated on random states of the closed loop
(29), (19)–(22).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.linalg
from hypothesis import given, settings
from hypothesis import strategies as st

from stability.errors import DimensionError, GraphError, SpecError
from stability.network import Network
from stability.switching import (
    KANG2025_PARAMETERS,
    KANG2025_TOPOLOGIES,
    BipartiteControlParameters,
    ComparisonInequality,
    ConditionCheck,
    SwitchingTopologies,
    check_theorem1,
    load_topologies,
    xi_constants,
    xi_matrices,
)

ALPHA = BETA = 1.8


def params(**over: float) -> BipartiteControlParameters:
    return BipartiteControlParameters.from_dict(
        {**KANG2025_PARAMETERS, "theta_max": 1.0, "epsilon_max": 0.1, **over})


def closed_loop(L: np.ndarray, alpha: float, beta: float) -> np.ndarray:
    """A_σ = [[0, I], [-αL, -βL]] of kang2025 (29)."""
    n = L.shape[0]
    return np.block([[np.zeros((n, n)), np.eye(n)], [-alpha * L, -beta * L]])


def random_signed_laplacian(rng: np.random.Generator, n: int) -> np.ndarray:
    """Y (pinned Laplacian) Y for a random gauge Y: a valid L_σ^f."""
    a = np.triu(rng.uniform(0.2, 2.0, (n, n)) * (rng.random((n, n)) < 0.5), 1)
    a = a + a.T
    pins = rng.uniform(0.3, 2.0, n)
    y = rng.choice([-1.0, 1.0], n)
    return np.diag(y) @ (np.diag(a.sum(1) + pins) - a) @ np.diag(y)


def brute_gen(b: np.ndarray, a: np.ndarray) -> np.ndarray:
    """Eigenvalues of inv(a) @ b by a general (non-symmetric) solver, sorted."""
    ev = np.linalg.eigvals(np.linalg.inv(a) @ b)
    assert np.abs(ev.imag).max() < 1e-8 * max(1.0, np.abs(ev).max())
    return np.sort(ev.real)


# ---------------------------------------------------------------------------
# the matrices of §3.3
# ---------------------------------------------------------------------------

def test_blocks_as_printed():
    L = np.array([[2.0, -1.0], [-1.0, 3.0]])
    m = xi_matrices(L, alpha=0.7, beta=1.3)
    L2 = L @ L
    Z = np.zeros((2, 2))
    np.testing.assert_allclose(m.xi, np.block([[2 * 0.7 * 1.3 * L2, 0.7 * L], [0.7 * L, 1.3 * L]]))
    np.testing.assert_allclose(m.xi_breve, np.block([[0.49 * L2, Z], [Z, 1.69 * L2 - 0.7 * L]]))
    np.testing.assert_allclose(m.xi_bar, np.block([[L2, Z], [Z, L2]]))
    np.testing.assert_allclose(m.xi_hat, np.block([[0.49 * L2, 0.91 * L2], [0.91 * L2, 1.69 * L2]]))
    for mat in (m.xi, m.xi_breve, m.xi_bar, m.xi_hat):
        np.testing.assert_array_equal(mat, mat.T)
        with pytest.raises(ValueError, match="read-only"):
            mat[0, 0] = 1.0


def test_vdot1a_identity_symbolic_sympy():
    """Ξ A + Aᵀ Ξ = -2 Ξ̆ for a generic symmetric L (so V̇1a = -ηᵀ(Ξ̆⊗I)η exactly)."""
    sp = pytest.importorskip("sympy")
    a, b = sp.symbols("alpha beta", positive=True)
    l11, l12, l13, l22, l23, l33 = sp.symbols("l11 l12 l13 l22 l23 l33", real=True)
    L = sp.Matrix([[l11, l12, l13], [l12, l22, l23], [l13, l23, l33]])
    Z, I = sp.zeros(3, 3), sp.eye(3)
    A = sp.BlockMatrix([[Z, I], [-a * L, -b * L]]).as_explicit()
    Xi = sp.BlockMatrix([[2 * a * b * L**2, a * L], [a * L, b * L]]).as_explicit()
    Xib = sp.BlockMatrix([[a**2 * L**2, Z], [Z, b**2 * L**2 - a * L]]).as_explicit()
    assert sp.expand(Xi * A + A.T * Xi + 2 * Xib) == sp.zeros(6, 6)
    # the ½ printed in (39) would need Ξ A + Aᵀ Ξ = -Ξ̆: false
    assert sp.expand(Xi * A + A.T * Xi + Xib) != sp.zeros(6, 6)
    # the (1,1) block is the only one that cancels the cross terms: [[X, αL], [αL, βL]]
    X = sp.Matrix(3, 3, sp.symbols("x0:9"))
    G = sp.BlockMatrix([[X, a * L], [a * L, b * L]]).as_explicit()
    cross = (G * A + A.T * G)[:3, 3:]
    assert sp.expand(cross.subs(dict(zip(X, 2 * a * b * L**2)))) == sp.zeros(3, 3)
    assert sp.solve(list(cross), list(X)) == dict(zip(X, sp.expand(2 * a * b * L**2)))


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_vdot1a_along_simulated_closed_loop(seed):
    """dV1/dt along η(t) = expm(t A⊗I) η0, by central differences, equals -ηᵀ(Ξ̆⊗I)η."""
    rng = np.random.default_rng(seed)
    n_agents, n = 5, 2
    L = random_signed_laplacian(rng, n_agents)
    beta = rng.uniform(0.5, 2.0)
    alpha = 0.8 * 2 * beta**2 * np.linalg.eigvalsh(L)[0]   # Ξ ≻ 0
    m = xi_matrices(L, alpha, beta)
    Ak = np.kron(closed_loop(L, alpha, beta), np.eye(n))
    Xk, Xbk = np.kron(m.xi, np.eye(n)), np.kron(m.xi_breve, np.eye(n))
    eta0 = rng.normal(size=2 * n_agents * n)
    V1 = lambda t: 0.5 * (e := scipy.linalg.expm(t * Ak) @ eta0) @ Xk @ e  # noqa: E731
    t, h = 0.3, 1e-5
    eta = scipy.linalg.expm(t * Ak) @ eta0
    fd = (V1(t + h) - V1(t - h)) / (2 * h)
    assert fd == pytest.approx(-eta @ Xbk @ eta, rel=1e-6)
    # and the chain rule at a random point, exactly
    e = rng.normal(size=2 * n_agents * n)
    assert e @ Xk @ Ak @ e == pytest.approx(-e @ Xbk @ e, rel=1e-10)


def _stack(vectors: list[np.ndarray]) -> np.ndarray:
    return np.concatenate(vectors)


def test_agent_level_sums_match_xi_bar_xi_hat_and_vdot1b():
    """(16)–(18), (42), (44)–(46), (54) from the agents' own variables."""
    rng = np.random.default_rng(7)
    net = load_topologies(KANG2025_TOPOLOGIES).networks[1]
    nf, nl, n = net.n_followers, net.n_leaders, 2
    a = net.adjacency
    p, v = rng.normal(size=(nf, n)), rng.normal(size=(nf, n))
    p0, v0 = rng.normal(size=(nl, n)), rng.normal(size=(nl, n))
    P, Vv = np.vstack([p, p0]), np.vstack([v, v0])
    # (16), (17) with the |a_ij| the extraction lost: w_i = Σ_j |a_ij| (p_i - sgn(a_ij) p_j)
    w = np.array([sum(abs(a[i, j]) * (P[i] - np.sign(a[i, j]) * P[j])
                      for j in range(nf + nl) if a[i, j]) for i in range(nf)])
    s = np.array([sum(abs(a[i, j]) * (Vv[i] - np.sign(a[i, j]) * Vv[j])
                      for j in range(nf + nl) if a[i, j]) for i in range(nf)])
    alpha, beta = 1.3, 0.9
    phi = alpha * w + beta * s                                   # (18)
    L, Ll = net.L11, net.L12
    W = -np.linalg.solve(L, Ll)                                  # un-gauged hull weights
    e_p, e_v = p - W @ p0, v - W @ v0                            # η = [e_p; e_v]
    eta = _stack([e_p.ravel(), e_v.ravel()])
    m = xi_matrices(L, alpha, beta)
    kron = lambda M: np.kron(M, np.eye(n))  # noqa: E731
    np.testing.assert_allclose(w, L @ e_p, atol=1e-12)           # (25) in un-gauged errors
    assert (w**2).sum() + (s**2).sum() == pytest.approx(eta @ kron(m.xi_bar) @ eta, rel=1e-12)
    assert (phi**2).sum() == pytest.approx(eta @ kron(m.xi_hat) @ eta, rel=1e-12)
    r = rng.normal(size=nf * n)                                  # any input to the v-channel
    assert eta @ kron(m.xi) @ _stack([np.zeros(nf * n), r]) == pytest.approx(phi.ravel() @ r)
    # the gauged weights of Lemma 2 are Y W: nonnegative, rows sum to one
    top = load_topologies(KANG2025_TOPOLOGIES)
    np.testing.assert_allclose(top.containment_weights()[1], np.diag(top.gauge) @ W, atol=1e-12)


# ---------------------------------------------------------------------------
# positivity
# ---------------------------------------------------------------------------

@settings(max_examples=60, deadline=None)
@given(st.integers(0, 2**32 - 1), st.integers(1, 5), st.floats(0.05, 3.0), st.floats(0.2, 3.0))
def test_positivity_conditions_match_eigenvalues(seed, n_agents, alpha, beta):
    rng = np.random.default_rng(seed)
    L = random_signed_laplacian(rng, n_agents)
    lam = np.linalg.eigvalsh(L)[0]
    m = xi_matrices(L, alpha, beta)
    for closed_form, mats, threshold in (
        (m.xi_positive, (m.xi,), alpha / (2 * beta**2)),
        (m.xi_breve_positive, (m.xi, m.xi_breve), alpha / beta**2),
    ):
        if abs(lam - threshold) < 1e-6 * max(1.0, lam):
            continue   # on the boundary the floating-point verdict is not meaningful
        by_eig = all(np.linalg.eigvalsh(M)[0] > 0 for M in mats)
        assert closed_form == by_eig == (lam > threshold)


def test_positivity_boundary_exact_for_scalar_laplacian():
    # λ = 1, β = 1: Ξ ≻ 0 iff α < 2, Ξ̆ ≻ 0 iff α < 1
    assert xi_matrices([[1.0]], 1.99, 1.0).xi_positive
    assert not xi_matrices([[1.0]], 2.0, 1.0).xi_positive
    assert xi_matrices([[1.0]], 0.99, 1.0).xi_breve_positive
    assert not xi_matrices([[1.0]], 1.0, 1.0).xi_breve_positive
    # the paper's "α < 2β²" without λmin: here α = 1.5 < 2β² = 2 but λmin = 0.5 makes Ξ indefinite
    m = xi_matrices([[0.5]], 1.5, 1.0)
    assert not m.xi_positive and np.linalg.eigvalsh(m.xi)[0] < 0


# ---------------------------------------------------------------------------
# the constants Ξ0 … Ξ3
# ---------------------------------------------------------------------------

def test_constants_against_brute_force_and_kronecker():
    top = load_topologies(KANG2025_TOPOLOGIES)
    c = xi_constants(top, ALPHA, BETA)
    ms = [xi_matrices(L, ALPHA, BETA) for L in top.laplacians]
    for n in (1, 3):
        K = lambda M: np.kron(M, np.eye(n))  # noqa: E731
        xi0 = max(brute_gen(K(ms[j].xi), K(ms[i].xi))[-1] for i in range(2) for j in range(2) if i != j)
        xi1 = min(brute_gen(K(m.xi_breve), K(m.xi))[0] for m in ms)
        xi2 = min(brute_gen(K(m.xi_bar), K(m.xi))[0] for m in ms)
        xi3 = max(brute_gen(K(m.xi_hat), K(m.xi))[-1] for m in ms)
        assert (c.xi0, c.xi1, c.xi2, c.xi3) == pytest.approx((xi0, xi1, xi2, xi3), rel=1e-8)
    # ⊗ I_n repeats each eigenvalue n times and adds none
    ev = brute_gen(ms[1].xi, ms[0].xi)
    np.testing.assert_allclose(brute_gen(np.kron(ms[1].xi, np.eye(3)), np.kron(ms[0].xi, np.eye(3))),
                               np.repeat(ev, 3), rtol=1e-8)


def per_eigenvalue(lam: float, alpha: float, beta: float) -> tuple[float, float, float]:
    """λmin(Ξ⁻¹Ξ̆), λmin(Ξ⁻¹Ξ̄), λmax(Ξ⁻¹Ξ̂) of the 2×2 blocks for one eigenvalue λ of L."""
    X = np.array([[2 * alpha * beta * lam**2, alpha * lam], [alpha * lam, beta * lam]])
    Xb = np.diag([alpha**2 * lam**2, beta**2 * lam**2 - alpha * lam])
    e1 = brute_gen(Xb, X)[0]
    e2 = brute_gen(lam**2 * np.eye(2), X)[0]
    e3 = brute_gen(lam**2 * np.outer([alpha, beta], [alpha, beta]), X)[-1]
    return e1, e2, e3


def test_constants_reduce_to_eigenvalues_of_L():
    """Ξσ, Ξ̆σ, Ξ̄σ, Ξ̂σ are polynomials in L: Ξ1–Ξ3 follow from L's spectrum alone."""
    top = load_topologies(KANG2025_TOPOLOGIES)
    c = xi_constants(top, ALPHA, BETA)
    lams = np.concatenate([np.linalg.eigvalsh(L) for L in top.laplacians])
    vals = np.array([per_eigenvalue(lam, ALPHA, BETA) for lam in lams])
    assert c.xi1 == pytest.approx(vals[:, 0].min(), rel=1e-9)
    assert c.xi2 == pytest.approx(vals[:, 1].min(), rel=1e-9)
    assert c.xi3 == pytest.approx(vals[:, 2].max(), rel=1e-9)
    assert c.xi3 == pytest.approx(BETA * lams.max(), rel=1e-12)     # Ξ3 = β max λmax(L_σ)


def test_constants_do_not_depend_on_the_gauge_if_it_is_common():
    """Ξσ(YLY) = (I₂⊗Y) Ξσ(L) (I₂⊗Y): with one Y for all σ (Assumption 1) nothing changes."""
    top = load_topologies(KANG2025_TOPOLOGIES)
    Y = np.diag(top.gauge)
    c = xi_constants(top, ALPHA, BETA)
    g = xi_constants([Y @ L @ Y for L in top.laplacians], ALPHA, BETA)
    assert (g.xi0, g.xi1, g.xi2, g.xi3) == pytest.approx((c.xi0, c.xi1, c.xi2, c.xi3), rel=1e-10)
    # a gauge that differed between topologies would change Ξ0
    Y2 = np.diag(np.r_[-1.0, top.gauge[1:]])
    h = xi_constants([Y @ top.laplacians[0] @ Y, Y2 @ top.laplacians[1] @ Y2], ALPHA, BETA)
    assert h.xi0 != pytest.approx(c.xi0, rel=1e-3)


def test_single_and_identical_topologies_give_xi0_one():
    top = load_topologies(KANG2025_TOPOLOGIES)
    one = xi_constants([top.laplacians[0]], ALPHA, BETA)
    assert one.xi0 == 1.0 and one.xi0_pair is None and one.dwell_time_min == 0.0
    same = xi_constants([top.laplacians[0]] * 3, ALPHA, BETA)
    assert same.xi0 == pytest.approx(1.0, abs=1e-12) and same.xi1 == pytest.approx(one.xi1)


@st.composite
def laplacian_family(draw):
    seed = draw(st.integers(0, 2**32 - 1))
    k = draw(st.integers(1, 3))
    n_agents = draw(st.integers(1, 4))
    rng = np.random.default_rng(seed)
    Ls = [random_signed_laplacian(rng, n_agents) for _ in range(k)]
    beta = draw(st.floats(0.3, 3.0))
    lam = min(np.linalg.eigvalsh(L)[0] for L in Ls)
    alpha = draw(st.floats(0.05, 0.95)) * 2 * beta**2 * lam      # Ξσ ≻ 0 in every topology
    return Ls, alpha, beta


@settings(max_examples=50, deadline=None)
@given(laplacian_family(), st.floats(0.3, 3.0), st.floats(0.3, 3.0))
def test_properties_and_scaling_laws(family, t, c_scale):
    Ls, alpha, beta = family
    c = xi_constants(Ls, alpha, beta)
    assert c.xi0 >= 1 - 1e-9
    assert c.xi1 < alpha / (2 * beta)                  # Rayleigh quotient at [1, 0]
    assert 0 < c.xi2 < 1 / (2 * alpha * beta)
    assert c.xi2 / c.xi3 <= 1 / beta**2 * (1 + 1e-9)   # the bound the paper's (Ξ2, Ξ3) violates
    # (α, β) -> (t²α, tβ): Ξσ -> DΞσD, D = diag(t^(3/2), t^(1/2)); Ξ̆σ, Ξ̂σ -> t·D(·)D
    s1 = xi_constants(Ls, t**2 * alpha, t * beta)
    assert s1.xi0 == pytest.approx(c.xi0, rel=1e-7)
    assert (s1.xi1, s1.xi3) == pytest.approx((t * c.xi1, t * c.xi3), rel=1e-7, abs=1e-12)
    # (α, L) -> (cα, cL): the same with tc = c
    s2 = xi_constants([c_scale * L for L in Ls], c_scale * alpha, beta)
    assert s2.xi0 == pytest.approx(c.xi0, rel=1e-7)
    assert (s2.xi1, s2.xi3) == pytest.approx((c_scale * c.xi1, c_scale * c.xi3), rel=1e-7,
                                             abs=1e-12)
    # reversing the pair order: eigenvalues of Ξj⁻¹Ξi are the reciprocals of those of Ξi⁻¹Ξj
    if len(Ls) == 2:
        lo = brute_gen(xi_matrices(Ls[1], alpha, beta).xi, xi_matrices(Ls[0], alpha, beta).xi)[0]
        rev = xi_constants(Ls[::-1], alpha, beta)
        assert rev.xi0 == pytest.approx(c.xi0, rel=1e-9)
        assert c.xi0 == pytest.approx(max(brute_gen(xi_matrices(Ls[1], alpha, beta).xi,
                                                    xi_matrices(Ls[0], alpha, beta).xi)[-1],
                                          1 / lo), rel=1e-7)


def test_constants_refuse_indefinite_xi_naming_the_topology():
    with pytest.raises(SpecError, match=r"^alpha: .*topology 2.*λmin\(L_σ\) = 0\.5"):
        xi_constants([[[1.0]], [[0.5]]], alpha=1.5, beta=1.0)


def test_laplacian_validation():
    with pytest.raises(SpecError, match=r"laplacians\[0\]: expected a symmetric matrix.*L\[1\]\[2\]"):
        xi_constants([[[1.0, -1.0], [0.0, 1.0]]], 1.0, 1.0)
    with pytest.raises(DimensionError, match=r"laplacians\[1\]: expected shape \(1, 1\)"):
        xi_constants([[[1.0]], np.eye(2)], 1.0, 1.0)
    with pytest.raises(SpecError, match="beta: expected a finite number > 0, got -1.0"):
        xi_matrices([[1.0]], 1.0, -1.0)


# ---------------------------------------------------------------------------
# topologies: the example, the loader, the graph checks
# ---------------------------------------------------------------------------

def test_example_fits_the_description_of_section_4():
    top = load_topologies(KANG2025_TOPOLOGIES)
    assert (top.n_followers, top.n_leaders) == (8, 4)
    assert top.factions == ((1, 2, 3, 4), (5, 6, 7, 8))
    for net, L in zip(top.networks, top.laplacians):
        a = net.adjacency
        np.testing.assert_array_equal(a[:8, :8], a[:8, :8].T)            # undirected follower links
        assert net.reachable_followers() == tuple(range(1, 9))
        assert (a[:8, 8:] != 0).sum(axis=1).tolist() == [1] * 8           # each hears one leader
        y = np.concatenate([top.gauge, np.ones(4)])
        assert (y[:, None] * a * y[None, :] >= 0).all()                   # Lemma 1 signs
        np.testing.assert_array_equal(L, net.L11)
        assert np.linalg.eigvalsh(L)[0] > 0
    for w in top.containment_weights():
        assert (w >= 0).all()
        np.testing.assert_allclose(w.sum(axis=1), 1.0)


def test_signed_follower_laplacian_degrees_count_leaders():
    # follower 1: hears leader 3 (+2) and follower 2 (-1): L11 = 3, L12 = +1
    net = Network.from_edges([[1, 3, 2.0], [1, 2, -1.0], [2, 1, -1.0]], n_followers=2, n_leaders=1)
    np.testing.assert_array_equal(SwitchingTopologies([net]).laplacians[0], [[3.0, 1.0], [1.0, 1.0]])


def test_roundtrip_and_names():
    top = load_topologies(KANG2025_TOPOLOGIES)
    again = load_topologies(top.to_dict())
    assert again.names == top.names
    for x, y in zip(again.networks, top.networks):
        assert x == y
    unnamed = load_topologies({"followers": 1, "leaders": 1, "topology": [{"edges": [[1, 2, 1.0]]}]})
    assert unnamed.names == ("sigma1",)


@pytest.mark.parametrize(("data", "error", "pattern"), [
    ("followers = [", SpecError, r"^toml: expected valid TOML"),
    ({"followers": 1, "leaders": 1, "topology": [], "extra": 1}, SpecError, r"^extra: unknown key"),
    ({"followers": 1, "topology": [{"edges": []}]}, SpecError, r"^leaders: missing"),
    ({"followers": 0, "leaders": 1, "topology": [{"edges": []}]}, SpecError,
     r"^followers: expected an integer >= 1, got 0"),
    ({"followers": 1, "leaders": 1, "topology": []}, SpecError, r"^topology: expected a non-empty"),
    ({"followers": 1, "leaders": 1, "topology": [{"edge": []}]}, SpecError,
     r"^topology\[0\]\.edge: unknown key"),
    ({"followers": 1, "leaders": 1, "topology": [{"name": "x"}]}, SpecError,
     r"^topology\[0\]\.edges: missing"),
    ({"followers": 1, "leaders": 1, "topology": [{"edges": [[1, 2, 1.0]]}, {"edges": [[1, 3, 1.0]]}]},
     SpecError, r"^topology\[1\]\.edges\[0\]: sender: expected an agent id in 1\.\.2, got 3"),
    ({"followers": 1, "leaders": 1, "topology": [{"edges": [[2, 1, 1.0]]}]}, GraphError,
     r"^topology\[0\]\.edges\[0\].*leaders receive from nobody"),
    ({"followers": 1, "leaders": 1, "topology": [{"edges": [[1, 2, 1.0]], "name": 3}]}, SpecError,
     r"^topology\[0\]\.name: expected a non-empty string"),
])
def test_loader_errors_name_the_field(data, error, pattern):
    with pytest.raises(error, match=pattern):
        load_topologies(data)


def toml(edges_per_topology: list[list[list[float]]], followers: int = 3, leaders: int = 1) -> dict:
    return {"followers": followers, "leaders": leaders,
            "topology": [{"edges": e} for e in edges_per_topology]}


def test_asymmetric_follower_pair_is_named():
    data = toml([[[1, 4, 1.0], [2, 1, 1.0], [1, 2, 1.0], [3, 2, 1.0], [2, 3, 0.5]]])
    with pytest.raises(GraphError, match=r"topology 1 \(sigma1\): the follower links must be "
                       r"undirected.*follower 2 hears follower 3 with weight 0\.5 but follower 3 "
                       r"hears follower 2 with weight 1\.0"):
        load_topologies(data)
    one_way = toml([[[1, 4, 1.0], [2, 1, 1.0], [3, 2, 1.0], [2, 3, 1.0]]])
    with pytest.raises(GraphError, match=r"follower 1 hears follower 2 with weight 0\.0 but "
                       r"follower 2 hears follower 1 with weight 1\.0"):
        load_topologies(one_way)


def test_unbalanced_graph_names_a_negative_cycle():
    tri = [[1, 4, 1.0], [1, 2, 1.0], [2, 1, 1.0], [2, 3, 1.0], [3, 2, 1.0], [1, 3, -1.0], [3, 1, -1.0]]
    with pytest.raises(GraphError, match=r"not structurally balanced.*cycle follower \d → "
                       r"follower \d → follower \d → follower \d has an odd number"):
        load_topologies(toml([tri]))


def test_unreachable_follower_is_named():
    data = toml([[[1, 4, 1.0], [2, 1, 1.0], [1, 2, 1.0]]])
    with pytest.raises(GraphError, match=r"topology 1 \(sigma1\) \(kang2025 Assumption 2\): "
                       r"follower 3 is not reachable"):
        load_topologies(data)


def test_leaders_in_opposite_camps_are_refused():
    data = toml([[[1, 2, 1.0], [1, 3, -1.0]]], followers=1, leaders=2)
    with pytest.raises(GraphError, match=r"leader 1 \(agent 2\) and leader 2 \(agent 3\) end up in "
                       r"opposite camps"):
        load_topologies(data)


def test_section_2_2_follower_5_contradicts_section_4_factions():
    """kang2025 §2.2: F5 hears L3 with a > 0, cooperates with F4, competes with F6.

    By Lemma 1 that puts F5 with the leaders and F4 (faction C(1)), F6 in C(2) — while
    §4 puts followers 5–8 in C(2).  A topology with the §2.2 links switched with one
    obeying §4 violates Assumption 1, and the error names follower 5.
    """
    text = KANG2025_TOPOLOGIES
    top = load_topologies(text)
    edges = [e for e in top.to_dict()["topology"][0]["edges"] if 5 not in e[:2]]
    section22 = edges + [[5, 11, 1.0], [5, 4, 1.0], [4, 5, 1.0], [5, 6, -1.0], [6, 5, -1.0]]
    alone = load_topologies({"followers": 8, "leaders": 4, "topology": [{"edges": section22}]})
    assert alone.factions == ((1, 2, 3, 4, 5), (6, 7, 8))
    mixed = {"followers": 8, "leaders": 4,
             "topology": [{"edges": section22}, top.to_dict()["topology"][1]]}
    with pytest.raises(GraphError, match=r"^follower 5 is in faction C\(1\) \(cooperative with the "
                       r"leaders, Y = \+1\) in topology 1 \(sigma1\) but in C\(2\) .* in topology 2 "
                       r"\(sigma2\); kang2025 Assumption 1"):
        load_topologies(mixed)


def test_topology_counts_must_agree():
    a = Network.from_edges([[1, 2, 1.0]], n_followers=1, n_leaders=1)
    b = Network.from_edges([[1, 2, 1.0]], n_followers=1, n_leaders=2)
    with pytest.raises(DimensionError, match=r"networks\[1\]: expected 1 followers and 1 leaders"):
        SwitchingTopologies([a, b])
    with pytest.raises(SpecError, match="names: expected distinct names"):
        SwitchingTopologies([a, a], names=("x", "x"))


# ---------------------------------------------------------------------------
# Theorem 1
# ---------------------------------------------------------------------------

def test_parameters_validation():
    base = {**KANG2025_PARAMETERS, "theta_max": 1.0, "epsilon_max": 0.1}
    with pytest.raises(SpecError, match=r"^b: expected a finite number > 1, got 1\.0"):
        BipartiteControlParameters.from_dict({**base, "b": 1.0})
    with pytest.raises(SpecError, match=r"^chi: expected a finite number in \(0, 1\)"):
        BipartiteControlParameters.from_dict({**base, "chi": 1.0})
    with pytest.raises(SpecError, match=r"^sigma: unknown key"):
        BipartiteControlParameters.from_dict({**base, "sigma": 29.0})
    with pytest.raises(SpecError, match=r"^theta_max: missing"):
        BipartiteControlParameters.from_dict(dict(KANG2025_PARAMETERS))
    with pytest.raises(SpecError, match=r"^kappa5: expected a finite number > 0, got True"):
        BipartiteControlParameters.from_dict({**base, "kappa5": True})
    with pytest.raises(SpecError, match=r"^epsilon_max: expected a finite number >= 0"):
        BipartiteControlParameters.from_dict({**base, "epsilon_max": -0.1})


def test_theorem1_on_the_example():
    top = load_topologies(KANG2025_TOPOLOGIES)
    res = check_theorem1(top, params(sign_gain=1.0, leader_input_bound=0.5))
    c = res.constants
    assert [x.name for x in res.conditions] == [
        "xi_positive", "xi_breve_positive", "rho", "kappa_a", "kappa_b", "dwell_time",
        "sign_gain", "eta_continuity"]
    verdicts = {x.name: x.verdict for x in res.conditions}
    assert verdicts.pop("eta_continuity") == "fails"       # the leaders are rewired: η jumps
    assert set(verdicts.values()) == {"holds"}
    assert res.stated_hold and not res.holds
    assert res.lambda_min == pytest.approx(1.0) and res.lambda_max == pytest.approx(4 + math.sqrt(5))
    assert c.dwell_time_min == pytest.approx(math.log(c.xi0) / c.xi1)
    assert res.dwell_time_min == pytest.approx(c.dwell_time_min)      # ρ >= Ξ1 so d1 = Ξ1
    assert res.condition("dwell_time").values["T_c"] == 6.0
    with pytest.raises(KeyError, match="no condition 'nope'"):
        res.condition("nope")


def test_comparison_constants_formulas():
    top = load_topologies(KANG2025_TOPOLOGIES)
    p = params()
    res = check_theorem1(top, p)
    c, d = res.constants, res.comparison
    N, a, b = 8, 0.5, 1.5
    assert d.d1 == c.xi1 and d.mu == c.xi0 and (d.iota, d.j, d.chi, d.dwell_time) == (a, b, 0.5, 6.0)
    assert d.d2 == pytest.approx(1.0 * (2 * c.xi2) ** a)               # κa (2Ξ2)^a
    assert d.d3 == pytest.approx(2.0 * 2 ** (2 - b) * N ** (1 - b) * c.xi2**b)
    assert d.d4 == pytest.approx(2**a * 0.078 * N + 2 ** (2 * b - 1) * 0.005 * N
                                 + c.xi3 / (2 * c.xi1) * N * 0.01 + 0.5 / 58 * N)
    pr = res.comparison_as_printed
    assert pr.d2 == pytest.approx(c.xi2**a) and pr.d3 == pytest.approx(d.d3)
    # the ultimate bound: μ·min over the two powers
    ra = (d.d4 / (0.5 * d.d2)) ** (1 / a)
    rb = (d.d4 / (0.5 * d.d3)) ** (1 / b)
    assert d.residual_bound == pytest.approx(c.xi0 * min(ra, rb))


def test_fallbacks_when_the_stated_conditions_fail():
    top = load_topologies(KANG2025_TOPOLOGIES)
    res0 = check_theorem1(top, params())
    xi1, xi2 = res0.constants.xi1, res0.constants.xi2
    # ρ < Ξ1: d1 = ρ and the dwell time grows accordingly
    res = check_theorem1(top, params(rho=0.1))
    assert res.condition("rho").verdict == "fails" and res.comparison.d1 == 0.1
    assert res.dwell_time_min == pytest.approx(math.log(res.constants.xi0) / 0.1)
    assert res.condition("dwell_time").verdict == "fails"     # 23 s > T_c = 6 s
    # κ5, κ6 too small: d2, d3 take the θ̃ terms
    res = check_theorem1(top, params(kappa5=1e-4, kappa6=1e-6))
    assert res.condition("kappa_a").verdict == res.condition("kappa_b").verdict == "fails"
    assert res.comparison.d2 == pytest.approx(1e-4 * 58**0.5)
    assert res.comparison.d3 == pytest.approx(2**-0.5 * 8**-0.5 * 1e-6 * 58**1.5)
    assert res.comparison.d2 < 1.0 * (2 * xi2) ** 0.5
    # short dwell time
    assert check_theorem1(top, params(dwell_time=1.0)).condition("dwell_time").verdict == "fails"
    # sign gain below the leaders' input bound
    bad = check_theorem1(top, params(sign_gain=0.2, leader_input_bound=0.5))
    assert bad.condition("sign_gain").verdict == "fails" and not bad.holds
    assert xi1 > 0


def test_xi_not_positive_or_xi1_not_positive():
    top = load_topologies(KANG2025_TOPOLOGIES)   # λmin = 1, β = 1.8: thresholds 6.48 and 3.24
    res = check_theorem1(top, params(alpha=7.0))
    assert res.constants is None and res.comparison is None and res.dwell_time_min == math.inf
    assert [x.verdict for x in res.conditions] == ["fails", "fails"]
    res = check_theorem1(top, params(alpha=4.0))
    assert res.condition("xi_positive").holds and not res.condition("xi_breve_positive").holds
    assert res.constants.xi1 < 0 and res.comparison is None and not res.holds
    assert res.constants.dwell_time_min == math.inf


def test_equal_hull_weights_keep_eta_continuous():
    # σ2 = 2·σ1 (every weight doubled): L and L^l scale together, W̄ is unchanged
    top = load_topologies(KANG2025_TOPOLOGIES)
    e1 = top.to_dict()["topology"][0]["edges"]
    twice = load_topologies({"followers": 8, "leaders": 4,
                             "topology": [{"edges": e1}, {"edges": [[i, j, 2 * w] for i, j, w in e1]}]})
    res = check_theorem1(twice, params())
    assert res.condition("eta_continuity").holds
    assert res.constants.xi0 > 1


def _comparison_samples(seed: int, n_samples: int):
    """Random states of the closed loop (29) with the controller (20)–(22) and law (19)."""
    rng = np.random.default_rng(seed)
    top = load_topologies(KANG2025_TOPOLOGIES)
    p = params(theta_max=1.5, epsilon_max=0.3, sign_gain=0.6, leader_input_bound=0.6)
    res = check_theorem1(top, p)
    cmp = res.comparison
    N, n, m_rbf = 8, 2, 5
    al, be, a, b = p.alpha, p.beta, p.a, p.b
    for k in range(n_samples):
        L = top.laplacians[k % 2]
        Xi = xi_matrices(L, al, be).xi
        scale_eta, scale_th = 10.0 ** rng.uniform(-3, 3), 10.0 ** rng.uniform(-3, 3)
        e_p, e_v = scale_eta * rng.normal(size=(N, n)), scale_eta * rng.normal(size=(N, n))
        eta = np.concatenate([e_p.ravel(), e_v.ravel()])
        w, s = L @ e_p, L @ e_v
        phi = al * w + be * s
        theta = rng.normal(size=(N, m_rbf, n))
        theta *= (p.theta_max * rng.random(N) / np.linalg.norm(theta, axis=(1, 2)))[:, None, None]
        theta_t = scale_th * rng.normal(size=(N, m_rbf, n))       # θ̃ = θ - θ̂
        theta_h = theta - theta_t
        delta = rng.random((N, m_rbf))                              # RBF values in (0, 1)
        eps = rng.normal(size=(N, n))
        eps *= (p.epsilon_max * rng.random(N) / np.linalg.norm(eps, axis=1))[:, None]
        xi_in = rng.normal(size=(N, n))
        xi_in *= (p.leader_input_bound * rng.random(N) / np.linalg.norm(xi_in, axis=1))[:, None]
        ww, ss = (w**2).sum(1), (s**2).sum(1)
        Lam = p.kappa1 * ww**a + p.kappa2 * ss**a + p.kappa3 * ww**b + p.kappa4 * ss**b     # (20)
        tr = (theta_h**2).sum(axis=(1, 2))
        Th = p.kappa5 * 2**a * tr**a + p.kappa6 * 2 ** (2 * b - 1) * tr**b                 # (21)
        nphi = (phi**2).sum(1)
        r = (-(Lam + Th)[:, None] * phi / nphi[:, None] - p.sign_gain * np.sign(phi)
             + np.einsum("imn,im->in", theta_t, delta) + eps + xi_in)
        # V̇1 = ηᵀ(Ξ⊗I)(A⊗I)η + ηᵀ(Ξ⊗I)[0; r], the second term being φᵀr (42)
        Vdot1 = (eta @ np.kron(Xi, np.eye(n)) @ np.kron(closed_loop(L, al, be), np.eye(n)) @ eta
                 + phi.ravel() @ r.ravel())
        theta_h_dot = p.nu * np.einsum("im,in->imn", delta, phi) - p.rho * theta_h          # (19)
        Vdot2 = -(theta_t * theta_h_dot).sum() / p.nu
        V = 0.5 * eta @ np.kron(Xi, np.eye(n)) @ eta + (theta_t**2).sum() / (2 * p.nu)
        yield V, Vdot1 + Vdot2, cmp


def test_comparison_inequality_holds_on_random_closed_loop_states():
    """V̇ <= -d1 V - d2 V^a - d3 V^b + d4, kang2025 (62), with our d1 … d4."""
    worst = -math.inf
    for V, Vdot, c in _comparison_samples(3, 400):
        bound = -c.d1 * V - c.d2 * V**c.iota - c.d3 * V**c.j + c.d4
        assert Vdot <= bound + 1e-9 * max(1.0, abs(bound))
        worst = max(worst, Vdot - bound)
    assert worst < 0


# ---------------------------------------------------------------------------
# records
# ---------------------------------------------------------------------------

def test_records_are_frozen_and_validated():
    rec = ConditionCheck("x", "1 < 2", {"lhs": 1.0}, "holds", "(0)", True, True)
    with pytest.raises(TypeError):
        rec.values["lhs"] = 2.0  # type: ignore[index]
    with pytest.raises(AttributeError):
        rec.verdict = "fails"  # type: ignore[misc]
    with pytest.raises(SpecError, match="verdict: expected 'holds' or 'fails'"):
        ConditionCheck("x", "", {}, "maybe", "", True, True)  # type: ignore[arg-type]
    kw = dict(d1=1.0, d2=1.0, d3=1.0, d4=0.0, iota=0.5, j=1.5, mu=1.0, dwell_time=1.0, chi=0.5)
    with pytest.raises(SpecError, match=r"^mu: expected a finite number >= 1"):
        ComparisonInequality(**{**kw, "mu": 0.9})
    with pytest.raises(SpecError, match=r"^iota: expected a finite number in \(0, 1\)"):
        ComparisonInequality(**{**kw, "iota": 1.0})
    assert ComparisonInequality(**kw).dwell_time_min == 0.0
