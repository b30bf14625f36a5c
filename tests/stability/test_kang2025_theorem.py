"""Tests of stability.kang2025_theorem (kang2025 Theorem 1 conditions, the constants d1–d4).

The conditions and the constants of the comparison inequality (62) are checked
on the example of §4, on parameters that make each condition fail, and against
(62) evaluated on random states of the closed loop (29), (19)–(22).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from stability.errors import SpecError
from stability.kang2025_theorem import (
    KANG2025_PARAMETERS,
    BipartiteControlParameters,
    ComparisonInequality,
    ConditionCheck,
    check_theorem1,
)
from stability.kang2025_xi import xi_matrices
from stability.switching_topologies import KANG2025_TOPOLOGIES, load_topologies


def params(**over: float) -> BipartiteControlParameters:
    return BipartiteControlParameters.from_dict(
        {**KANG2025_PARAMETERS, "theta_max": 1.0, "epsilon_max": 0.1, **over})


def closed_loop(L: np.ndarray, alpha: float, beta: float) -> np.ndarray:
    """A_σ = [[0, I], [-αL, -βL]] of kang2025 (29)."""
    n = L.shape[0]
    return np.block([[np.zeros((n, n)), np.eye(n)], [-alpha * L, -beta * L]])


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
