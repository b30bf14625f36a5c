"""Tests of stability.kang2025_xi (kang2025 §3.3 matrices, Ξ0–Ξ3).

Every formula is checked against an independent computation: the time
derivative of V1 along the simulated closed loop, the agent-level sums of
(16)–(18), brute-force eigenvalues of inv(A) @ B and of the Kronecker-expanded
``⊗ I_n`` matrices, the per-eigenvalue 2×2 reduction and sympy.
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg
from hypothesis import given, settings
from hypothesis import strategies as st

from stability.errors import DimensionError, SpecError
from stability.kang2025_xi import xi_constants, xi_matrices
from stability.switching_topologies import KANG2025_TOPOLOGIES, load_topologies

ALPHA = BETA = 1.8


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
