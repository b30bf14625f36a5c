"""xiong2025 §3.3: the command-filtered backstepping law, the four compensations, Theorem 3's W.

Readings checked here: the closed loop (29) against the implementation (any n, N, f, g), the
telescoping of (29) into (33) (sympy), Remark 6's identities, (34)–(35), Remark 4's limits, Remark 8's
gains, and a simulated closed loop (chain of integrators, perfect d̂ = d) inside Theorem 3's conditions.
"""

import math

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from sims.engine import SimulationOptions, simulate
from sims.metrics import settling_time
from sims.xiong2025_controller import (ACDN, ASDE, CDN, NBCDC, REMARK8_GAINS, Compensation, ControllerGains,
                                       control, initial_filter_state, lyapunov, sig)
from stability.errors import DimensionError, SpecError
from stability.settling import xiong2025_tracking_time


def random_problem(seed: int, N: int, n: int):
    """Random gains and arrays of one call; g bounded away from 0 with either sign."""
    rng = np.random.default_rng(seed)
    gains = ControllerGains(K=rng.uniform(0.1, 10, (n, 3)), kappa=rng.uniform(0.1, 10, (n - 1, 3)),
                            tau=rng.uniform(0.05, 1, n - 1), mu1=rng.uniform(0.1, 0.9), mu2=rng.uniform(1.1, 2.5),
                            lambda_=rng.uniform(0, 20))
    g = rng.uniform(0.2, 5, (N, n)) * rng.choice([-1.0, 1.0], (N, n))
    arrays = dict(x=rng.uniform(-5, 5, (N, n)), xc=rng.uniform(-5, 5, (N, n - 1)), x1d=rng.uniform(-5, 5, N),
                  x1d_dot=rng.uniform(-5, 5, N), dhat=rng.uniform(-5, 5, (N, n)), f=rng.uniform(-5, 5, (N, n)), g=g)
    return gains, arrays, rng.uniform(-5, 5, (N, n))


# ---------------------------------------------------------------- the law and the closed loop (29)

@settings(max_examples=80, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), N=st.integers(1, 4), n=st.integers(1, 4),
       compensation=st.sampled_from(list(Compensation)))
def test_law_gives_closed_loop_29(seed, N, n, compensation):
    """Plant ẋ_j = f_j + g_j x_{j+1} + d_j under the law: ė_j is exactly the right-hand side of (29)."""
    gains, a, d = random_problem(seed, N, n)
    out = control(**a, gains=gains, compensation=compensation)
    x, xc, g, K = a["x"], a["xc"], a["g"], gains.K
    assert out.u.shape == (N,) and out.e.shape == out.comp.shape == (N, n)
    assert out.x_d.shape == out.xc_dot.shape == out.xi.shape == (N, n - 1)
    # Definitions: e_1 = x_1 − x_1d, e_j = x_j − x_jc, ξ_j = x_jc − x_jd; the filters (14)/(21).
    np.testing.assert_allclose(out.e, x - np.column_stack([a["x1d"], xc]), atol=1e-12)
    np.testing.assert_allclose(out.xi, xc - out.x_d, atol=1e-12)
    s = out.xi
    filt = -(gains.kappa[:, 0] * np.abs(s) ** gains.mu1 * np.sign(s) + gains.kappa[:, 1] * s
             + gains.kappa[:, 2] * np.abs(s) ** gains.mu2 * np.sign(s)) / gains.tau
    np.testing.assert_allclose(out.xc_dot, filt, rtol=1e-12, atol=1e-12)
    # ė from the plant, with x_{n+1} = u.
    nxt = np.column_stack([x[:, 1:], out.u])
    e_dot = a["f"] + g * nxt + d - np.column_stack([a["x1d_dot"], out.xc_dot])
    # (29), written out term by term from the paper.
    e = out.e
    rhs = -K[:, 0] * e - K[:, 1] * np.sign(e) * np.abs(e) ** gains.mu1 - K[:, 2] * np.sign(e) * np.abs(e) ** gains.mu2
    rhs = rhs + d - compensation.term(e, a["dhat"], gains.lambda_)
    rhs[:, :-1] += g[:, :-1] * (e[:, 1:] + out.xi)
    rhs[:, 1:] -= g[:, :-1] * e[:, :-1]
    scale = 1.0 + np.max(np.abs(g * nxt)) + np.max(np.abs(rhs))
    np.testing.assert_allclose(e_dot, rhs, rtol=0, atol=1e-11 * scale)


@pytest.mark.parametrize("n", [1, 2, 3, 5])
def test_closed_loop_29_telescopes_into_33(n):
    """Ẇ along (29) is (33): the g_j e_j e_{j+1} cross terms cancel because of −g_{j−1}e_{j−1} (sympy);
    with +g_{j−1}e_{j−1} (the other reading of the lost sign) they would double instead."""
    sym = lambda name: sp.symbols(f"{name}1:{n + 1}")  # noqa: E731
    e, g, d, c, A = sym("e"), sym("g"), sym("d"), sym("c"), sym("A")  # A_j = K_j1 e + K_j2⌈e⌋^μ1 + K_j3⌈e⌋^μ2
    xi, F, xd_dot = (sp.symbols(f"{s}2:{n + 1}") for s in ("xi", "F", "xd_dot"))  # F_j: filter terms / τ_j

    def w_dot(back_sign):
        e_dot = [-A[j] - c[j] + d[j] + (g[j] * (e[j + 1] + xi[j]) if j < n - 1 else 0)
                 + (back_sign * g[j - 1] * e[j - 1] if j > 0 else 0) for j in range(n)]
        xi_dot = [-F[k] - xd_dot[k] for k in range(n - 1)]
        return sum(ej * v for ej, v in zip(e, e_dot)) + sum(s * v for s, v in zip(xi, xi_dot))

    eq33 = (sum(-e[j] * A[j] + e[j] * (d[j] - c[j]) for j in range(n))
            + sum(xi[j] * g[j] * e[j] for j in range(n - 1)) + sum(-xi[k] * (F[k] + xd_dot[k]) for k in range(n - 1)))
    assert sp.expand(w_dot(-1) - eq33) == 0
    assert sp.expand(w_dot(+1) - eq33) == sp.expand(2 * sum(g[j] * e[j] * e[j + 1] for j in range(n - 1)))


def test_control_example_by_hand():
    """n = 3 integrators, one follower, by hand: x_2d, ẋ_2c, x_3d, u of (13), (14), (20), (27)."""
    x, xc = np.array([[1.0, 2.0, -1.0]]), np.array([[0.5, 3.0]])
    out = control(x, xc, [0.25], [1.0], [[0.5, -0.2, 0.1]], np.zeros((1, 3)), np.ones((1, 3)), REMARK8_GAINS, NBCDC)
    e1, m1, m2 = 0.75, 0.5, 1.1
    x2d = -1.1 * e1 - 0.8 * e1**m1 - 0.1 * e1**m2 + 1.0 - 0.5
    xi2 = 0.5 - x2d
    x2c_dot = -(5 * sig(xi2, m1) + 0.2 * xi2 + 0.1 * sig(xi2, m2)) / 0.1
    e2 = 2.0 - 0.5
    x3d = -8.3 * e2 - 0.8 * e2**m1 - 0.1 * e2**m2 - e1 + x2c_dot + 0.2
    xi3 = 3.0 - x3d
    x3c_dot = -(5 * sig(xi3, m1) + 0.83 * xi3 + 0.1 * sig(xi3, m2)) / 0.1
    e3 = -4.0
    u = -0.6 * e3 - 0.8 * sig(e3, m1) - 0.1 * sig(e3, m2) - e2 + x3c_dot - 0.1
    np.testing.assert_allclose(out.x_d[0], [x2d, x3d], rtol=1e-14)
    np.testing.assert_allclose(out.xc_dot[0], [x2c_dot, x3c_dot], rtol=1e-14)
    np.testing.assert_allclose([out.u[0]], [u], rtol=1e-14)


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), N=st.integers(1, 3), n=st.integers(1, 4),
       compensation=st.sampled_from(list(Compensation)))
def test_initial_filter_state_puts_filters_at_rest(seed, N, n, compensation):
    gains, a, _ = random_problem(seed, N, n)
    a.pop("xc")
    xc = initial_filter_state(**a, gains=gains, compensation=compensation)
    out = control(xc=xc, **a, gains=gains, compensation=compensation)
    assert xc.shape == (N, n - 1)
    np.testing.assert_allclose(out.xi, 0.0, atol=1e-9 * (1 + np.abs(out.x_d).max(initial=0)))


# ---------------------------------------------------------------- the compensations

E_, DH_ = (st.floats(1e-6, 1e3) | st.floats(-1e3, -1e-6) for _ in range(2))
LAM_ = st.floats(0.0, 50.0)


@given(e=E_, dhat=E_, lam=LAM_)
def test_remark6_identities(e, dhat, lam):
    """Remark 6, as they enter the law (−c): sign(d̂e) < 0: −c_ACDN = (1 − E)d̂, −c_ASDE = (1 − 2E)d̂;
    sign(d̂e) > 0: −c_ACDN = −d̂ + E d̂, −c_ASDE = −d̂; E = e^{−λ|e|}."""
    E = math.exp(-lam * abs(e))
    acdn, asde = -float(ACDN.term(e, dhat, lam)), -float(ASDE.term(e, dhat, lam))
    tol = dict(rel=1e-12, abs=1e-12 * abs(dhat))
    if dhat * e < 0:
        assert acdn == pytest.approx((1 - E) * dhat, **tol) and asde == pytest.approx((1 - 2 * E) * dhat, **tol)
    else:
        assert acdn == pytest.approx(-dhat + E * dhat, **tol) and asde == pytest.approx(-dhat, **tol)


@given(e=E_ | st.just(0.0), dhat=E_ | st.just(0.0), d=st.floats(-1e3, 1e3), lam=LAM_)
def test_inequality_34_35(e, dhat, d, lam):
    """(34)–(35): the compensation's share of eė, e(d − c), is ≤ −e·d̃ (d̃ = d̂ − d) for NBCDC, CDN, ASDE,
    with (34)'s identity for ASDE; ACDN only within |d̂|/(eλ) (so Theorem 3 does not cover it)."""
    E, tol = math.exp(-lam * abs(e)), 1e-9 * (1 + abs(e) * (abs(d) + abs(dhat)))
    bound = -e * (dhat - d)
    for c in (NBCDC, CDN, ASDE):
        assert e * (d - float(c.term(e, dhat, lam))) <= bound + tol
    identity = -(1 - E) * (abs(e * dhat) - e * dhat) - e * (dhat - d)
    assert e * (d - float(ASDE.term(e, dhat, lam))) == pytest.approx(identity, rel=1e-9, abs=tol)
    slack = abs(dhat) / (math.e * lam) if lam > 0 else abs(e * dhat)
    assert e * (d - float(ACDN.term(e, dhat, lam))) <= bound + slack + tol


def test_acdn_violates_35():
    """A harmful estimate near e = 0: ACDN compensates only (1 − e^{−λ|e|}) of it."""
    e, dhat, d = 0.2, 1.0, 1.0
    assert e * (d - float(ACDN.term(e, dhat))) - (-e * (dhat - d)) == pytest.approx(math.exp(-1.0) * 0.2)


def test_remark4_limits_and_broadcast():
    e, dhat = np.array([-2.0, -0.3, 0.0, 0.4, 1.5]), np.array([[1.0], [-2.0]])
    np.testing.assert_allclose(ASDE.term(e, dhat, 0.0), NBCDC.term(e, dhat))   # λ = 0: plain compensation
    np.testing.assert_allclose(ACDN.term(e, dhat, 0.0), 0.0)                   # ACDN at λ = 0: none
    nz = e != 0
    for c in (ASDE, ACDN):                                                      # λ → ∞: CDN
        np.testing.assert_allclose(c.term(e, dhat, 1e4)[:, nz], CDN.term(e, dhat)[:, nz], atol=1e-12)
    assert NBCDC.term(e, dhat).shape == (2, 5)
    assert float(CDN.term(1e-200, 1e-200)) == 1e-200                           # no underflow of d̂·e
    np.testing.assert_array_equal(ASDE.term(0.0, dhat), dhat)                  # e = 0: ASDE compensates fully


# ---------------------------------------------------------------- gains, inputs, W

def test_remark8_gains_and_theorem3_constants():
    """Remark 8, and (30) with g ≡ 1 (the chain below): η = 1.345, ζ = 0.191 (settling_lemmas.md), σ ≥ 0."""
    G = REMARK8_GAINS
    np.testing.assert_array_equal(G.K, [[1.1, 0.8, 0.1], [8.3, 0.8, 0.1], [0.6, 0.8, 0.1]])
    np.testing.assert_array_equal(G.kappa, [[5, 0.2, 0.1], [5, 0.83, 0.1]])
    assert G.tau.tolist() == [0.1, 0.1] and (G.mu1, G.mu2, G.lambda_, G.n) == (0.5, 1.1, 5.0, 3)
    eta = 2 ** ((1 + G.mu1) / 2) * min(G.K[:, 1].min(), (G.kappa[:, 0] / G.tau).min())
    zeta = 2 ** ((1 + G.mu2) / 2) * (2 * G.n - 1) ** ((1 - G.mu2) / 2) * min(G.K[:, 2].min(),
                                                                            (G.kappa[:, 2] / G.tau).min())
    assert (round(eta, 3), round(zeta, 3)) == (1.345, 0.191)
    g = 1.0
    sigma = 2 * min(*(G.K[:-1, 0] - 0.5 - g**2 / 2), G.K[-1, 0] - 0.5, *(G.kappa[:, 1] / G.tau - 0.5 - g**2 / 2))
    assert sigma == pytest.approx(0.2)


@pytest.mark.parametrize("kwargs, error, field", [
    (dict(K=[[1, 1, 1]] * 3, kappa=[[1, 1, 1]], tau=[1, 1]), DimensionError, "kappa"),
    (dict(K=[[1, 1]] * 3, kappa=[[1, 1, 1]] * 2, tau=[1, 1]), DimensionError, "K"),
    (dict(K=[[1, 1, 1]] * 3, kappa=[[1, 1, 1]] * 2, tau=[1]), DimensionError, "tau"),
    (dict(K=[[1, 0, 1]] * 3, kappa=[[1, 1, 1]] * 2, tau=[1, 1]), SpecError, "K"),
    (dict(K=[[1, 1, 1]] * 3, kappa=[[1, 1, math.inf]] * 2, tau=[1, 1]), SpecError, "kappa"),
    (dict(K=[[1, 1, 1]] * 3, kappa=[[1, 1, 1]] * 2, tau=[1, 1], mu1=1.0), SpecError, "mu1"),
    (dict(K=[[1, 1, 1]] * 3, kappa=[[1, 1, 1]] * 2, tau=[1, 1], lambda_=-1.0), SpecError, "lambda_"),
    (dict(K=[[1, 1, 1]] * 3, kappa=[[1, 1, 1]] * 2, tau=[1, 1], mu2=True), SpecError, "mu2"),
])
def test_gains_validation(kwargs, error, field):
    with pytest.raises(error) as info:
        ControllerGains(**{"mu1": 0.5, "mu2": 1.5, **kwargs})
    assert info.value.field == field


def test_control_input_errors():
    gains, a, _ = random_problem(0, 2, 3)
    for name, bad in (("x", np.zeros((2, 2))), ("xc", np.zeros((2, 3))), ("x1d", np.zeros(3)),
                      ("dhat", np.zeros((3, 3))), ("g", np.zeros((2, 3)))):
        with pytest.raises(SpecError) as info:
            control(**{**a, name: bad}, gains=gains, compensation=ASDE)
        assert info.value.field == name
    with pytest.raises(SpecError, match="compensation"):
        control(**a, gains=gains, compensation="asde")
    with pytest.raises(SpecError, match="lambda_"):
        ASDE.term(1.0, 1.0, -0.5)


def test_lyapunov_shapes():
    W = lyapunov(np.ones((7, 2, 3)), np.full((7, 2, 2), 2.0))
    assert W.shape == (7, 2) and np.all(W == 0.5 * (3 + 8))
    with pytest.raises(DimensionError, match="xi"):
        lyapunov(np.ones((2, 3)), np.ones((2, 3)))


# ---------------------------------------------------------------- closed loop inside Theorem 3

N_F, N_X, T_END = 3, 3, 5.0
X10 = np.array([2.0, 0.0, -2.0])
ZERO, ONE = np.zeros((N_F, N_X)), np.ones((N_F, N_X))


def _reference(t):
    return np.full(N_F, 0.5 * math.sin(t)), np.full(N_F, 0.5 * math.cos(t))


def _disturbance(t):
    return np.tile([math.sin(2 * t), 0.6 * math.cos(t), 0.4], (N_F, 1))


def _unpack(t, y):
    x, xc = y[:N_F * N_X].reshape(N_F, N_X), y[N_F * N_X:].reshape(N_F, N_X - 1)
    return x, xc, *_reference(t), _disturbance(t)


def _run(compensation):
    """Chain of integrators (f = 0, g = 1), Remark 8 gains, known disturbance, d̂ = d, ξ(0) = 0."""
    def rhs(t, y, lookup):
        x, xc, r, r_dot, d = _unpack(t, y)
        out = control(x, xc, r, r_dot, d, ZERO, ONE, REMARK8_GAINS, compensation)
        return np.concatenate([(np.column_stack([x[:, 1:], out.u]) + d).ravel(), out.xc_dot.ravel()])

    x0 = np.column_stack([X10, np.zeros((N_F, N_X - 1))])
    r, r_dot = _reference(0.0)
    xc0 = initial_filter_state(x0, r, r_dot, _disturbance(0.0), ZERO, ONE, REMARK8_GAINS, compensation)
    tr = simulate(rhs, np.concatenate([x0.ravel(), xc0.ravel()]),
                  options=SimulationOptions(dt=1e-3, t_end=T_END, record_every=10))
    outs = [control(*_unpack(t, y), ZERO, ONE, REMARK8_GAINS, compensation) for t, y in zip(tr.t, tr.x)]
    return tr, np.array([lyapunov(o.e, o.xi) for o in outs]), np.array([o.e[:, 0] for o in outs])


@pytest.fixture(scope="module")
def runs():
    return {c: _run(c) for c in (ASDE, NBCDC, ACDN)}


@pytest.mark.slow
@pytest.mark.parametrize("compensation", [ASDE, NBCDC])
def test_closed_loop_w_decreases_and_tracking_converges(runs, compensation):
    """W_i never exceeds W_i(0) by more than 5 %, falls to ≤ 0.05 on [4, 5] s (the far followers: 1-s
    window maxima decrease, ≥ 10⁴-fold in all), and |e_1| < 1e-2 by 3.6 s.

    Measured (dt = 1e-3): W_i(0) = 445, 9–14, 697–742; max W on [4, 5]: 3.5e-3 (ASDE), 1.1e-2 (NBCDC);
    |e_1| < 1e-2 from 2.46/0.69/3.18 s (ASDE), 3.34/1.41/3.55 s (NBCDC); Theorem 3's bound
    T_ic − T_ob = 109 s.  The follower starting at x_1 = x_1d(0) has W rise again (0.6 → 0.9 on [1, 3]
    with NBCDC).  W's residual comes from bursts of ξ_3 (Remark 8's ⌈·⌋^0.5 filters; they shrink with dt).
    """
    tr, W, e1 = runs[compensation]
    assert not tr.diverged
    assert np.all(W <= 1.05 * W[0])
    window_max = np.array([W[(tr.t >= a) & (tr.t < a + 1)].max(axis=0) for a in range(int(T_END))])
    far = W[0] > 100
    assert np.all(np.diff(window_max[:, far], axis=0) < 0)
    tail = W[tr.t >= 4.0]
    assert np.all(tail <= 0.05) and np.all(tail.max(axis=0) <= 1e-3 * W[0])
    times = [settling_time(tr.t, np.abs(e1[:, i]), threshold=1e-2) for i in range(N_F)]
    assert max(times) < 3.6
    assert np.abs(e1[tr.t >= 4.0]).max() < 2e-3
    G = REMARK8_GAINS
    eta = 2 ** 0.75 * min(G.K[:, 1].min(), (G.kappa[:, 0] / G.tau).min())
    zeta = 2 ** 1.05 * 5 ** -0.05 * min(G.K[:, 2].min(), (G.kappa[:, 2] / G.tau).min())
    assert max(times) < xiong2025_tracking_time(eta, zeta, G.mu1, G.mu2, 1.0, observer_time=0.0).bound


@pytest.mark.slow
def test_closed_loop_remark12_acdn_worst(runs):
    """Remark 12: ACDN's compensation vanishes at e → 0, leaving a residual tracking error (~d/λ) that
    ASDE's e^{−λ|e|}d̂ term removes; measured max |e_1| on [4, 5] s: ACDN 0.13, NBCDC 7e-4, ASDE 1e-5."""
    tail = {c: np.abs(runs[c][2][runs[c][0].t >= 4.0]).max() for c in runs}
    assert tail[ACDN] > 0.05
    assert tail[ACDN] > 50 * tail[NBCDC] and tail[ACDN] > 1000 * tail[ASDE]
