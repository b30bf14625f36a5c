"""An honest certificate verifies on a platform whose LAPACK or libm differs in the last bits (issue 19).

verify compares ``gains``, ``bounds``, ``problem`` and ``assumptions`` exactly, so no number stored
there may carry a last bit that depends on the platform (MKL, OpenBLAS, Accelerate; another libm).
Each test below plays "another platform": it perturbs the platform-dependent intermediate by a few
ulps — an eigensolver's eigenvalues by k ulps of the largest one (its backward error scales with
``λmax``), a trigonometric function's value, the float input of a rounding — and shows that

* the certificate designed here still verifies there, and
* designing there gives the same gains and bounds (the same JSON),

while the perturbation does reach the quantity it perturbs (without the rounding rule the stored
number would differ).
"""

import json
import math
import tomllib

import mpmath
import numpy as np
import pytest
import scipy.linalg

from lmi_design.designs import attitude_selftriggered as at
from lmi_design.designs import bipartite_switching as bs
from lmi_design.designs import consensus_asde as ca
from lmi_design.designs import formation_uav_ugv as fu
from lmi_design.designs._bipartite_conditions import derived_values, upper, upper_decimal
from lmi_design.designs._common import lambda_min_floor, round_directed
from lmi_design.designs._formation_spec import h_coefficients
from lmi_design.registry import example_text
from lmi_design.verify import verify
from stability.li2025_problem import LiProblem, UgvGains
from stability.xiong2025_conditions import theorem1_observer_gains

EPS = 2.0 ** -52
ULPS = (-4, -1, 1, 4)


def _eigvalsh_off_by(monkeypatch, k: int) -> None:
    """``numpy.linalg.eigvalsh`` whose eigenvalues are k ulps of the largest one away (another LAPACK)."""
    exact = np.linalg.eigvalsh

    def other_platform(a, *args, **kwargs):
        w = exact(a, *args, **kwargs)
        return w + k * EPS * np.max(np.abs(w))

    monkeypatch.setattr(np.linalg, "eigvalsh", other_platform)


def _sections(certificate) -> str:
    return json.dumps({"gains": certificate.gains, "bounds": certificate.bounds, "problem": certificate.problem,
                       "assumptions": certificate.assumptions}, sort_keys=True)


# --- the helpers ------------------------------------------------------------------------------------

@pytest.mark.parametrize("k", ULPS)
def test_round_directed_states_the_same_float_for_a_value_a_few_ulps_off(k) -> None:
    for value in (18.775319139848506, 1.0039539557829775, 0.1338017374909777, 1646.2868613800244, 6.25e-7):
        for up in (True, False):
            stated = round_directed(value, up, digits=6, pad=1e-9)
            assert round_directed(value * (1 + k * EPS), up, digits=6, pad=1e-9) == stated
            assert (stated > value) if up else (stated < value)  # the pad puts it strictly on its safe side


def test_lambda_min_floor_is_below_the_exact_eigenvalue_and_pads_on_the_scale_of_lambda_max() -> None:
    # a graph whose λmin is 1e-6 of λmax: a relative pad of λmin would be below eigvalsh's error
    lam = [1e-6, 1.0]
    assert lambda_min_floor(lam) == 9.98999e-7  # 1e-6 − 1e-9·1, rounded down to six digits
    assert lambda_min_floor([0.1338017374909777, 4.655442381549831]) == 0.133801


# --- consensus-asde: the gains divide by the stated λmin(L + B) ---------------------------------------

@pytest.fixture(scope="module", params=[1, 2], ids=["scenario1", "scenario2"])
def consensus(request):
    spec = ca.ConsensusAsdeSpec.from_dict({"scenario": request.param})
    return spec, ca.design(spec)


@pytest.mark.parametrize("k", ULPS)
def test_consensus_certificate_verifies_when_eigvalsh_is_a_few_ulps_off(consensus, monkeypatch, k) -> None:
    spec, certificate = consensus
    here = spec.lambda_min
    _eigvalsh_off_by(monkeypatch, k)
    assert spec.lambda_min != here  # the perturbation reaches λmin(L + B) ...
    old_rule = theorem1_observer_gains(spec.network, spec.parameters, leader=spec.leader_bounds(), margin=1.1)
    assert old_rule.gamma[2] != certificate.gains["gamma"][2]  # ... and the float64 rule's γ_3
    report = verify(certificate)
    assert report.verified, report.message
    again = ca.design(spec)  # designed "there"
    assert _sections(again) == _sections(certificate)


def test_consensus_raised_gains_are_rounded_up_by_the_stated_lambda_min(consensus) -> None:
    spec, certificate = consensus
    stated = certificate.bounds["lambda_min"]
    assert stated < spec.lambda_min  # rounded down: γ_k = 1.1·need_k/λ rounded up, the safe side
    changed = {c["name"]: c["value"] for c in certificate.checks}["design.changed_gains"]
    assert "gamma_3" in changed
    condition = {c["name"]: c["value"] for c in certificate.checks}["theorem1.observer_gamma_3"]["values"]
    assert certificate.gains["gamma"][2] == 1.1 * condition["rhs"] / stated  # IEEE arithmetic of stated numbers
    assert condition["gamma*lambda_min"] >= 1.1 * condition["rhs"]  # γ_3 λmin(L + B) ≥ 1.1 × need


# --- formation-uav-ugv: h_a, h_b in decimal arithmetic; λmin(H) in the assumptions rounded down ----------

@pytest.fixture(scope="module")
def formation():
    spec = fu.FormationUavUgvSpec()
    return spec, fu.design(spec)


@pytest.mark.parametrize("k", ULPS)
def test_formation_certificate_verifies_when_eigvalsh_is_a_few_ulps_off(formation, monkeypatch, k) -> None:
    spec, certificate = formation
    here = fu.analyse(spec).conditions[0].values["lambda_min_H"]
    _eigvalsh_off_by(monkeypatch, k)
    there = fu.analyse(spec).conditions[0].values["lambda_min_H"]
    assert there != here  # the check's float64 λmin(H) moves (compared to 1e-9) ...
    stated = {a["name"]: a for a in certificate.assumptions}["estimator solved jointly"]["value"]["lambda_min_H"]
    assert stated < min(here, there)  # ... the assumption's lower bound does not
    report = verify(certificate)
    assert report.verified, report.message
    assert _sections(fu.design(spec)) == _sections(certificate)


@pytest.mark.parametrize("ugv", [{}, {"r0": 1.5, "delta": 0.37}, {"m2": 1.0, "n2": 3.0, "delta": 2.5},
                                 {"r0": 1.9999, "delta": 1e-3}])
def test_formation_h_coefficients_are_the_correctly_rounded_formula_not_a_platform_pow(ugv) -> None:
    # every correct evaluation gives the correctly rounded value; a float64 pow's last bit is libm's
    g = UgvGains(**ugv)
    with mpmath.workdps(60):
        r0, mu2, delta = (mpmath.mpf(x) for x in (g.r0, g.mu2, g.delta))
        exact = (float((r0 - mu2) / (r0 - 1) * delta ** (mu2 - 1)), float((mu2 - 1) / (r0 - 1) * delta ** (mu2 - r0)))
    assert h_coefficients(g) == exact
    gains = fu.gains_from_problem(LiProblem.from_dict({"ugv": ugv}))["ugv"]
    assert (gains["h_a"], gains["h_b"]) == exact


def test_formation_float64_pow_is_not_the_stated_h_b() -> None:
    # why the decimal evaluation: for §5.1's gains the float64 formula is 2 ulps off the correctly rounded b,
    # a last bit that another libm's pow may put elsewhere
    g = UgvGains()
    float_b = (g.mu2 - 1.0) / (g.r0 - 1.0) * g.delta ** (g.mu2 - g.r0)
    _, b = h_coefficients(g)
    assert float_b != b and abs(float_b - b) <= 2 * np.spacing(abs(b))


# --- attitude-selftriggered: ı from the bounds at t = 0 without a trigonometric call -------------------

def _trig_off_by(monkeypatch, k: int) -> None:
    """``numpy.sin``, ``numpy.cos`` k ulps off, even at 0 (another platform's vectorised libm, at its worst)."""
    for name in ("sin", "cos"):
        exact = getattr(np, name)
        monkeypatch.setattr(np, name, lambda x, *a, _f=exact, **kw: _f(x, *a, **kw) * (1 + k * EPS) + k * EPS)


@pytest.fixture(scope="module")
def attitude():
    spec = at.AttitudeSelftriggeredSpec()
    return spec, at.design(spec)


@pytest.mark.parametrize("k", ULPS)
def test_attitude_certificate_verifies_when_sin_and_cos_are_a_few_ulps_off(attitude, monkeypatch, k) -> None:
    spec, certificate = attitude
    bounds = spec.problem.bounds
    here = bounds.lower(0.0)
    _trig_off_by(monkeypatch, k)
    assert np.cos(0.0) != 1.0  # the perturbation reaches cos 0, which the bounds at 0 went through
    assert np.array_equal(bounds.lower_at_zero(), here)  # ... not the ones ı is computed from
    report = verify(certificate)
    assert report.verified, report.message
    assert _sections(at.design(spec)) == _sections(certificate)


@pytest.mark.parametrize("k", ULPS)
def test_attitude_certificate_verifies_when_eigvalsh_is_a_few_ulps_off(attitude, monkeypatch, k) -> None:
    _, certificate = attitude
    _eigvalsh_off_by(monkeypatch, k)
    assert verify(certificate).verified


# --- bipartite-switching: stated constants from LAPACK, derived bounds in decimal arithmetic -------------

def _kang_spec(**parameters):
    spec = bs.spec_from_config(tomllib.loads(example_text("bipartite-switching")))
    if not parameters:
        return spec
    d = spec.to_dict()
    d["parameters"] = {**d["parameters"], **parameters}
    return bs.BipartiteSwitchingSpec.from_dict(d)


def _scipy_eigh_off_by(monkeypatch, k: int) -> None:
    exact = scipy.linalg.eigh

    def other_platform(*args, **kwargs):
        w = exact(*args, **kwargs)
        return w + k * EPS * np.max(np.abs(w)) if kwargs.get("eigvals_only") else w

    monkeypatch.setattr(scipy.linalg, "eigh", other_platform)


def _log_off_by(monkeypatch, k: int) -> None:
    for name in ("log", "log1p"):
        exact = getattr(math, name)
        monkeypatch.setattr(math, name, lambda x, _f=exact: _f(x) * (1 + k * EPS))


@pytest.fixture(scope="module")
def bipartite():
    spec = _kang_spec()
    return spec, bs.design(spec)


@pytest.mark.parametrize("k", ULPS)
def test_bipartite_certificate_verifies_when_the_eigensolvers_are_a_few_ulps_off(bipartite, monkeypatch, k) -> None:
    spec, certificate = bipartite
    here = bs.analyse(spec).exact_constants
    _eigvalsh_off_by(monkeypatch, k)
    _scipy_eigh_off_by(monkeypatch, k)
    there = bs.analyse(spec).exact_constants
    assert all(there[key] != here[key] for key in ("Xi1", "Xi2", "Xi3", "Xi_lambda_min"))  # the float constants move
    report = verify(certificate)
    assert report.verified, report.message
    assert _sections(bs.design(spec)) == _sections(certificate)


@pytest.mark.parametrize("k", ULPS)
def test_bipartite_certificate_verifies_when_log_is_a_few_ulps_off(bipartite, monkeypatch, k) -> None:
    spec, certificate = bipartite
    here = bs.analyse(spec).settling.bound
    _log_off_by(monkeypatch, k)
    assert bs.analyse(spec).settling.bound != here  # the float64 T_f of the checks record moves (to 1e-9) ...
    report = verify(certificate)  # ... the stated bounds, from decimal arithmetic, do not
    assert report.verified, report.message
    assert _sections(bs.design(spec)) == _sections(certificate)


def _mp_derived(spec, stated) -> dict:
    """The derived bounds of docs/derivations/bipartite_switching.md (S6) and Lemma 6 in mpmath, 80 digits."""
    p, mp = spec.parameters, mpmath.mpf
    n = spec.topologies.n_followers
    a, b, nu, rho, chi, tc = (mp(x) for x in (p.a, p.b, p.nu, p.rho, p.chi, p.dwell_time))
    ka, kb, k5, k6, th, ep = (mp(x) for x in (p.kappa_a, p.kappa_b, p.kappa5, p.kappa6, p.theta_max, p.epsilon_max))
    x0, x1, x2, x3, xl = (mp(stated[k]) for k in ("Xi0", "Xi1", "Xi2", "Xi3", "Xi_lambda_min"))
    d1 = min(x1, rho)
    d2 = min(ka * (2 * x2) ** a, k5 * (2 * nu) ** a)
    d3 = mp(2) ** (1 - b) * mp(n) ** (1 - b) * min(2 * kb * x2 ** b, k6 * (2 * nu) ** b)
    d4 = (mp(2) ** a * k5 * n * th ** (2 * a) + mp(2) ** (2 * b - 1) * k6 * n * th ** (2 * b)
          + x3 / (2 * x1) * n * ep ** 2 + rho / (2 * nu) * n * th ** 2)
    tf = (mpmath.log1p(d1 / (chi * d2)) / (1 - a) + mpmath.log1p(d1 / (chi * d3)) / (b - 1)) / (d1 - mpmath.log(x0) / tc)
    r = min((d4 / ((1 - chi) * d2)) ** (1 / a), (d4 / ((1 - chi) * d3)) ** (1 / b))
    return {"Tc_min": mpmath.log(x0) / d1, "Tf_max": tf, "V_residual": x0 * r, "V_residual_before_switch": r,
            "eta_residual": mpmath.sqrt(2 * x0 * r / xl)}


@pytest.mark.parametrize("parameters", [{}, {"dwell_time": 5.888}, {"dwell_time": 50.0, "chi": 0.9},
                                        {"theta_max": 0.0, "chi": 0.1}])
def test_bipartite_derived_values_are_the_formulas_to_far_below_the_pad(parameters) -> None:
    spec = _kang_spec(**parameters)
    analysis = bs.analyse(spec)
    values = derived_values(spec.parameters, spec.topologies.n_followers, analysis.stated, settling=True)
    with mpmath.workdps(80):
        reference = _mp_derived(spec, analysis.stated)
        for key, value in values.items():
            assert abs(mpmath.mpf(str(value)) / reference[key] - 1) < mpmath.mpf("1e-30"), key
    assert {key: analysis.bounds[key] for key in values} == {key: upper_decimal(v) for key, v in values.items()}


def test_bipartite_float64_tf_near_tc_min_is_too_far_off_for_twelve_digits() -> None:
    # T_f = .../(d1 − ln Ξ0/T_c): at T_c = 5.888 (Tc_min = 5.8879837…) float64 loses 1e-11 of T_f, so its
    # 12-digit rounding was another number than the formula's — and a libm's log one ulp off moves it again
    spec = _kang_spec(dwell_time=5.888)
    analysis = bs.analyse(spec)
    assert upper(analysis.settling.bound) != analysis.bounds["Tf_max"]
    assert analysis.bounds["Tf_max"] == upper_decimal(
        derived_values(spec.parameters, spec.topologies.n_followers, analysis.stated, settling=True)["Tf_max"])


# --- ties: an index or a time named by an extremum is the first within 1e-9, not the last bits' argmin ----

def _bits_noise(x, k: int) -> np.ndarray:
    """−k, 0 or +k ulps by the argument's bits: another platform breaks ties between equal values differently."""
    bits = np.asarray(x, dtype=np.float64).view(np.int64)
    return k * EPS * (((bits >> 7) % 3) - 1)


def _norm_off_by(monkeypatch, k: int) -> None:
    exact = np.linalg.norm
    monkeypatch.setattr(np.linalg, "norm",
                        lambda x, *a, **kw: exact(x, *a, **kw) * (1 + float(np.sum(_bits_noise(x, k)))))


def _sin_cos_noisy(monkeypatch, k: int) -> None:
    for name in ("sin", "cos"):
        exact = getattr(np, name)
        monkeypatch.setattr(np, name, lambda x, *a, _f=exact, **kw: _f(x, *a, **kw) * (1 + _bits_noise(x, k)))


@pytest.fixture(scope="module")
def equilateral():
    # the UGV offsets an equilateral triangle of side 8: float64 norms 8.0, 7.999999999999999, 7.999999999999999
    h = 4 * 3 ** 0.5
    config = fu.FormationUavUgvSpec().to_dict()
    config["ugv"]["offsets"] = [[-4.0, -h / 3], [4.0, -h / 3], [0.0, 2 * h / 3]]
    spec = fu.FormationUavUgvSpec.from_dict(config)
    return spec, fu.design(spec)


def test_formation_closest_pair_of_a_tie_is_the_first_pair(equilateral) -> None:
    spec, certificate = equilateral
    values = {c["name"]: c["value"] for c in certificate.checks}["li2025.assumption4_offsets"]["values"]
    assert values["pair"] == [1, 2] and values["min_offset_distance"] == 7.999999999999999  # argmin: [1, 3]


@pytest.mark.parametrize("k", ULPS)
def test_formation_certificate_verifies_when_norm_breaks_ties_otherwise(equilateral, monkeypatch, k) -> None:
    spec, certificate = equilateral
    offsets = np.array(spec.problem.ugv_offsets)
    _norm_off_by(monkeypatch, k)
    distances = [float(np.linalg.norm(offsets[i] - offsets[j])) for i, j in ((0, 1), (0, 2), (1, 2))]
    assert len(set(distances)) > 1  # the platform's last bits order the equal distances
    report = verify(certificate)
    assert report.verified, report.message
    assert _sections(fu.design(spec)) == _sections(certificate)


@pytest.fixture(scope="module")
def periodic_leader():
    # φ0 = 0.4 sin(πt) between constant bounds: the smallest margin, 0.8 at t = 1.5, 3.5, …, 19.5, repeats
    # on the 1 ms grid, equal in exact arithmetic
    config = at.AttitudeSelftriggeredSpec().to_dict()
    config["leader"]["trajectory"][0] = {"constant": 0.0, "terms": [[0.4, "sin", math.pi]]}
    config["bounds"]["angle_lower"][0] = {"constant": -1.2, "terms": []}
    config["bounds"]["angle_upper"][0] = {"constant": 2.3, "terms": []}
    spec = at.AttitudeSelftriggeredSpec.from_dict(config)
    return spec, at.design(spec)


def test_attitude_leader_margin_of_a_tie_is_at_the_first_grid_time(periodic_leader) -> None:
    _, certificate = periodic_leader
    leader = {c["name"]: c["value"] for c in certificate.checks}["wu2025.assumption2_leader"]["values"]
    assert (leader["t"], leader["axis"]) == (1.5, "phi")


@pytest.mark.parametrize("k", ULPS)
def test_attitude_certificate_verifies_when_sin_breaks_ties_otherwise(periodic_leader, monkeypatch, k) -> None:
    spec, certificate = periodic_leader
    grid = np.arange(20_001) * 1e-3
    _sin_cos_noisy(monkeypatch, k)
    leader = spec.problem.leader[0]
    margin = leader(grid) + 1.2
    assert np.count_nonzero(margin == margin.min()) < 10  # the last bits now order the ten equal minima
    report = verify(certificate)
    assert report.verified, report.message
    assert _sections(at.design(spec)) == _sections(certificate)
