"""sims.bipartite_lyapunov against hand-computed values, independent formulas and inequalities.

* V1 by hand and on the un-gauged error with Ξ(L) written out, above ½ λmin(Ξσ) ‖η‖² on a real run;
* the weight fit against exact recovery and the normal equations; V2 by an explicit sum;
* the entry time into a residual set.
"""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest

from sims.bipartite_lyapunov import fit_ideal_weights, lyapunov_v, lyapunov_v1, residual_entry_time
from sims.bipartite_laws import RBFLayer
from stability.errors import DimensionError, SpecError
from stability.network import Network

from bipartite_toys import GAINS, TOPOLOGIES, errors_run, toy_scenario  # tests/sims (see conftest.py)


# --- Lyapunov functions ------------------------------------------------------------------------------

def test_v1_one_follower_by_hand():
    net = Network.from_edges([[1, 2, 2.0]], n_followers=1, n_leaders=1)  # L = [[2]]
    s = toy_scenario(topologies=(net,), amplitude=np.zeros((1, 2)), frequency=np.zeros((1, 2)),
                     p0=np.zeros((2, 2)), v0=np.zeros((2, 2)))
    p, v = np.array([[[1.0, 2.0]]]), np.array([[[-1.0, 0.5]]])
    run = SimpleNamespace(t=np.array([0.0]), p_error=p, v_error=v, topology=np.array([0]))
    a, b, L = GAINS.alpha, GAINS.beta, 2.0
    expected = sum(0.5 * (2 * a * b * L * L * x * x + 2 * a * L * x * y + b * L * y * y)
                   for x, y in zip(p.ravel(), v.ravel()))
    assert lyapunov_v1(run, s)[0] == pytest.approx(expected, rel=1e-14)


def test_v1_gauged_equals_ungauged_with_the_signed_laplacian():
    """½ Σ_c [e_p; e_v]ᵀ Ξ(L) [e_p; e_v] with e = Y p̃ and L the signed L11, Ξ written out here."""
    s = toy_scenario()
    rng = np.random.default_rng(3)
    p, v = rng.normal(size=(4, 2, 2)), rng.normal(size=(4, 2, 2))
    index = np.array([0, 1, 1, 0])
    run = SimpleNamespace(t=np.arange(4.0), p_error=p, v_error=v, topology=index)
    a, b = GAINS.alpha, GAINS.beta
    for k in range(4):
        L, Y = TOPOLOGIES[index[k]].L11, np.array([1.0, -1.0])
        xi = np.block([[2 * a * b * L @ L, a * L], [a * L, b * L]])
        e = np.concatenate([Y[:, None] * p[k], Y[:, None] * v[k]])
        assert lyapunov_v1(run, s)[k] == pytest.approx(0.5 * np.trace(e.T @ xi @ e), rel=1e-12)


def test_v1_rayleigh_bound_on_a_real_run(toy):
    s, run = toy
    v1 = lyapunov_v1(run, s)
    eta = np.concatenate([run.p_error, run.v_error], axis=1)
    for k in range(run.t.size):
        L, _, Y, _ = s.blocks(int(run.topology[k]))
        L = Y[:, None] * L * Y[None, :]
        a, b = GAINS.alpha, GAINS.beta
        lam = np.linalg.eigvalsh(np.block([[2 * a * b * L @ L, a * L], [a * L, b * L]]))[0]
        assert v1[k] >= 0.5 * lam * np.sum(eta[k] ** 2) * (1 - 1e-12)
    assert set(run.topology.tolist()) == {0, 1}


def test_v1_validation(toy):
    s, run = toy
    with pytest.raises(DimensionError, match="run.topology"):
        lyapunov_v1(SimpleNamespace(t=run.t, p_error=run.p_error, v_error=run.v_error,
                                    topology=np.full(run.t.size, 2)), s)
    with pytest.raises(DimensionError, match=r"N=2"):
        lyapunov_v1(errors_run(run.t, run.p_error[:, :1]), s)
    with pytest.raises(SpecError, match="scenario"):
        lyapunov_v1(run, object())


SMALL_RBF = RBFLayer(neurons=3, bounds=lambda t: (-1.0, 1.0), width=lambda t: 0.7)


def synthetic_fit_run(target):
    rng = np.random.default_rng(7)
    T = 40
    p, v = rng.uniform(-1.5, 1.5, (T, 3, 2)), rng.uniform(-1.5, 1.5, (T, 3, 2))
    t = np.linspace(0.0, 1.0, T)
    delta = np.stack([SMALL_RBF.activations(tk, np.hstack([p[k, :2], v[k, :2]])) for k, tk in enumerate(t)])
    return SimpleNamespace(t=t, p=p, v=v, uncertainty=target(delta, rng)), delta


def test_fit_recovers_exact_weights():
    theta = np.random.default_rng(1).normal(size=(2, 3, 2))
    run, _ = synthetic_fit_run(lambda d, rng: np.einsum("tim,imc->tic", d, theta))
    w = fit_ideal_weights(run, toy_scenario(rbf=SMALL_RBF), ridge=0.0)
    assert np.allclose(w.theta, theta, atol=1e-8) and w.epsilon_max < 1e-9
    assert w.theta_norm_max == pytest.approx(max(np.linalg.norm(theta[i]) for i in range(2)))
    assert not w.theta.flags.writeable and w.samples == 40


def test_fit_solves_the_ridge_normal_equations():
    run, delta = synthetic_fit_run(lambda d, rng: rng.normal(size=(d.shape[0], 2, 2)))
    ridge = 1e-2
    w = fit_ideal_weights(run, toy_scenario(rbf=SMALL_RBF), ridge=ridge)
    T = run.t.size
    for i in range(2):
        D, G = delta[:, i], run.uncertainty[:, i]
        expected = np.linalg.solve(D.T @ D / T + ridge * np.eye(3), D.T @ G / T)
        assert np.allclose(w.theta[i], expected, atol=1e-10)
    residual = run.uncertainty - np.einsum("tim,imc->tic", delta, w.theta)
    assert w.epsilon_max == pytest.approx(np.linalg.norm(residual, axis=2).max())


def test_fit_on_a_real_run_beats_the_adapted_weights(toy):
    s, run = toy
    delta = np.stack([s.rbf.activations(tk, np.hstack([run.p[k, :2], run.v[k, :2]])) for k, tk in enumerate(run.t)])
    # the regressors the fit uses are the simulator's: θ̂ᵀδ reproduces the recorded estimate
    assert np.allclose(np.einsum("tim,timc->tic", delta, run.theta), run.estimate, atol=1e-12)
    w = fit_ideal_weights(run, s, ridge=0.0)
    best = np.sum((run.uncertainty - np.einsum("tim,imc->tic", delta, w.theta)) ** 2)
    for frozen in (np.zeros_like(w.theta), run.theta[-1]):
        assert best <= np.sum((run.uncertainty - np.einsum("tim,imc->tic", delta, frozen)) ** 2) * (1 + 1e-9)


def test_v_adds_the_weight_error(toy):
    s, run = toy
    ideal = fit_ideal_weights(run, s)
    expected = [sum(np.sum((ideal.theta[i] - run.theta[k, i]) ** 2) for i in range(2)) / (2 * GAINS.nu)
                for k in range(run.t.size)]
    assert np.allclose(lyapunov_v(run, s, ideal) - lyapunov_v1(run, s), expected, rtol=1e-12, atol=1e-14)
    # θ̂ held at θ* all along: V2 = 0
    frozen = SimpleNamespace(**{k: getattr(run, k) for k in ("t", "p_error", "v_error", "topology")},
                             theta=np.broadcast_to(run.theta[3], run.theta.shape))
    assert np.allclose(lyapunov_v(frozen, s, SimpleNamespace(theta=run.theta[3])), lyapunov_v1(run, s))
    with pytest.raises(DimensionError, match="ideal.theta"):
        lyapunov_v(run, s, SimpleNamespace(theta=np.zeros((2, 3, 2))))


# --- entry times -------------------------------------------------------------------------------------

def test_residual_entry_time():
    t = [0.0, 1.0, 2.0, 3.0]
    assert residual_entry_time(t, [3.0, 1.0, 1.0, 0.0], 1.0) == 1.0  # ≤ counts as inside
    assert residual_entry_time(t, [0.0, 0.0, 0.0, 0.0], 0.0) == 0.0
    assert residual_entry_time(t, [0.0, 0.0, 0.0, 2.0], 1.0) == math.inf
    assert residual_entry_time(t, [0.0, math.nan, 0.0, 0.0], 1.0) == 2.0
    with pytest.raises(DimensionError, match="values"):
        residual_entry_time(t, [0.0], 1.0)
    with pytest.raises(SpecError, match="level"):
        residual_entry_time(t, [0.0] * 4, math.inf)
