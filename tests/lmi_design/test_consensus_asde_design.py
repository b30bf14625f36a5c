"""The consensus-asde design (xiong2025 Theorems 1-3): gains, conditions, stated bounds, certificate, CLI.

Independent references: λmin(L + B) from the Laplacian of §4 as read (docs/reconstruction/xiong2025.md,
"Graph"), built in this file; the leader's input bound from the arm's voltage balance on the reference
(written out here from the arm constants); T_o = nμπ/ε, ε and T_ic − T_ob = 2/(ζ(μ2−1)) + 2/(ηθ(1−μ1))
evaluated here from the printed formulas; the published values of docs/reconstruction/xiong2025.md
("Bounds": T_o = 18.775 s, ε = 1.00396, T_ob = 9928.5 s, T_ic − T_ob = 109.05 s, at the float64
λmin; the certificate states T_o = 18.7754 s, ε = 1.00395, at its rounded-down λmin = 0.133801); for
badly conditioned graphs, the exact λmin(L + B) by sympy's root isolation of the characteristic
polynomial and ε, T_o from it in 50-digit arithmetic.
"""

import json
import math
import tomllib

import mpmath
import numpy as np
import pytest
import sympy

from lmi_design.certificate import read_certificate, write_certificate
from lmi_design.cli import main
from lmi_design.designs import consensus_asde as ca
from lmi_design.designs._common import round_directed
from lmi_design.registry import example_text, get_design
from lmi_design.verify import verify
from sims.xiong2025_certificate import setting_from_spec
from stability.errors import DimensionError, GraphError, SpecError
from stability.settling import xiong2025_observer_rate
from stability.xiong2025_example import leader_gain_matrix

# §4: L with its off-diagonal entries read as −1, B = diag(1, 0, 0, 0, 0)
LAPLACIAN = np.array([[2, -1, -1, 0, 0], [-1, 2, 0, -1, 0], [-1, 0, 2, -1, 0], [0, -1, -1, 3, -1],
                      [0, 0, 0, -1, 1]], dtype=float)
PINNING = np.diag([1.0, 0, 0, 0, 0])
LAMBDA = float(np.linalg.eigvalsh(LAPLACIAN + PINNING)[0])
ARM = {"N": 10.0, "B": 1.0, "D": 1.0, "M": 0.05, "H": 0.5, "Km": 10.0}


def run(args, capsys):
    code = main(args)
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def _spec(**config) -> ca.ConsensusAsdeSpec:
    return ca.ConsensusAsdeSpec.from_dict(config)


@pytest.fixture(scope="module")
def certificate():
    return ca.design(_spec())


def _u0_bound(rho: tuple[float, float, float, float], arm=ARM) -> float:
    """|u_0| on the reference: M İ + H I = u − Km q̇ with I = D q̈ + B q̇ + N sin q, each term bounded."""
    N, B, D, M, H, Km = (arm[k] for k in ("N", "B", "D", "M", "H", "Km"))
    # u = M(D r''' + B r'' + N cos(r) r') + H(D r'' + B r' + N sin r) + Km r'
    return M * D * rho[3] + M * B * rho[2] + M * N * rho[1] + H * D * rho[2] + H * B * rho[1] \
        + H * N * min(1.0, rho[0]) + Km * rho[1]


# --- the gains -------------------------------------------------------------------------------------

@pytest.mark.parametrize(("scenario", "rho"), [(1, tuple(2 * 2.25**k for k in range(4))),
                                               (2, tuple(1.3 / 0.1**k for k in range(4)))])
def test_designed_observer_gains_match_theorem1_minimum(scenario, rho) -> None:
    spec = _spec(scenario=scenario)
    designed = spec.designed_parameters()
    g03 = 1.0 / ARM["M"]
    assert designed.c_n == pytest.approx(1.1 * g03 * _u0_bound(rho), rel=1e-12)
    if scenario == 1:  # 61.2 V: c_3 = 1.1 × 20 × 61.2
        assert _u0_bound(rho) == pytest.approx(61.2078125) and designed.c_n == pytest.approx(1346.571875)
    grad2 = math.hypot(ARM["N"] / ARM["D"], ARM["B"] / ARM["D"])
    grad3 = math.hypot(ARM["Km"] / ARM["M"], ARM["H"] / ARM["M"])
    given = spec.parameters
    assert designed.gamma[0] == given.gamma[0]  # f_01 = 0, g constant: nothing to dominate
    # Theorem 1's minimum with the stated λmin (bounds.lambda_min: eigvalsh less 1e-9·λmax, six digits, down),
    # so the raised γ_k are rounded up by it and are IEEE arithmetic of stated numbers: exact, on every platform
    stated = 0.133801
    assert stated < LAMBDA < stated * (1 + 1e-5)
    assert designed.gamma[1] == max(given.gamma[1], 1.1 * grad2 / stated)
    assert designed.gamma[2] == max(given.gamma[2], 1.1 * grad3 / stated)
    assert (designed.alpha, designed.K, designed.k) == (given.alpha, given.K, given.k)


def test_certificate_gains_are_json_and_round_trip(certificate) -> None:
    gains = certificate.gains
    assert gains["compensation"] == "asde" and gains["c_n"] == pytest.approx(1346.571875)
    assert gains["K"] == [[1.1, 0.8, 0.1], [8.3, 0.8, 0.1], [0.6, 0.8, 0.1]] and gains["l"] == 4
    assert ca.parameters_from_gains(gains) == _spec().designed_parameters()
    with pytest.raises(SpecError, match="gains.rho"):
        ca.parameters_from_gains({**gains, "rho": 1.5})
    with pytest.raises(SpecError, match="gains.compensation"):
        ca.parameters_from_gains({**gains, "compensation": "acdn"})


# --- bounds ----------------------------------------------------------------------------------------

def test_bounds_and_estimates_against_the_printed_formulas(certificate) -> None:
    b, e = certificate.bounds, certificate.estimates
    mu, n = 2.0, 3
    eps = min(2.7 * (2 * LAMBDA) ** (1 - 1 / (2 * mu)), 7.8 * 5 ** (-1 / (2 * mu)) * (2 * LAMBDA) ** (1 + 1 / (2 * mu)))
    t_o = n * mu * math.pi / eps
    eta = 2 ** 0.75 * min(0.8, 5.0 / 0.1)
    zeta = 2 ** 1.05 * 5 ** -0.05 * min(0.1, 0.1 / 0.1)
    tail = 2 / (zeta * 0.1) + 2 / (eta * (2 ** 0.75 - 1) * 0.5)
    # published (docs/reconstruction/xiong2025.md): 18.775 s, ε = 1.00396, 109.05 s, λmin = 0.1338
    assert round(t_o, 3) == 18.775 and round(eps, 5) == 1.00396 and round(tail, 2) == 109.05
    for key, value, up in (("T_o", t_o, True), ("epsilon", eps, False), ("lambda_min", LAMBDA, False)):
        assert (b[key] >= value if up else b[key] <= value), key  # the safe side
        assert b[key] == pytest.approx(value, rel=2e-5), key
    assert b == {"T_o": 18.7754, "epsilon": 1.00395, "lambda_min": 0.133801}  # nothing else is a bound
    # ε and T_o are Theorem 1's closed form at the stated lambda_min (≤ λmin, and ε increases with λ)
    lam = b["lambda_min"]
    eps_stated = min(2.7 * (2 * lam) ** (1 - 1 / (2 * mu)),
                     7.8 * 5 ** (-1 / (2 * mu)) * (2 * lam) ** (1 + 1 / (2 * mu)))
    assert b["epsilon"] <= eps_stated < eps and b["T_o"] >= n * mu * math.pi / eps_stated > t_o
    assert b["epsilon"] == pytest.approx(eps_stated, rel=1e-5)
    assert b["T_o"] == pytest.approx(n * mu * math.pi / eps_stated, rel=1e-5)
    assert round(b["lambda_min"], 4) == 0.1338
    # not bounds: Theorem 3's time and rates, with their float64 values and a reason each
    for key, value in (("T_ic_minus_T_ob", tail), ("eta", eta), ("zeta", zeta)):
        assert e[key]["value"] == pytest.approx(value, rel=1e-12), key
    assert "B_j" in e["T_ic_minus_T_ob"]["reason"] and "not a bound" in e["T_ic_minus_T_ob"]["reason"]


def test_t_ob_is_an_estimate_never_a_bound(certificate, tmp_path) -> None:
    path = write_certificate(certificate, tmp_path / "c.json")
    content = json.loads(path.read_text())
    assert not {"T_ob", "T_ic", "T", "T_ic_minus_T_ob"} & set(content["bounds"])
    estimates = content["estimates"]
    assert round(estimates["T_ob"]["value"], 1) == 9928.5 and "Q_i → cQ_i" in estimates["T_ob"]["reason"]
    assert estimates["T_ic"]["value"] == pytest.approx(estimates["T_ob"]["value"] + 109.0486, abs=1e-3)
    # T = T_o + max T_ic with the float64 T_o (18.77519 s, at eigvalsh's λmin), an estimate, not the stated bound
    assert estimates["T"]["value"] == pytest.approx(estimates["T_ic"]["value"] + 18.77519, abs=1e-3)
    formula = next(c for c in certificate.checks if c["name"] == "theorem2.T_ob_formula")
    assert formula["verdict"] == "INFO" and formula["value"]["proved"] is False
    assert formula["value"]["T_ob"] == estimates["T_ob"]["value"]
    names = {a["name"] for a in certificate.assumptions}
    assert {"leader bounds", "T_o rests on Theorem 1", "T_ob not a bound", "ASDE compensation",
            "bounded command derivatives", "DFTO not distributed", "arm constants"} <= names
    cited = next(a for a in certificate.assumptions if a["name"] == "T_o rests on Theorem 1")["statement"]
    assert "ref. [38]" in cited and "does not re-derive" in cited
    statement = next(a for a in certificate.assumptions if a["name"] == "leader bounds")["statement"]
    assert "start-up transient is not covered" in statement


# --- the certificate's checks and verification ------------------------------------------------------

def test_checks_name_every_condition_and_the_given_failures(certificate) -> None:
    checks = {c["name"]: c for c in certificate.checks}
    for name in ("theorem1.observer_c_n", "theorem1.observer_gamma_3", "theorem2.ftdo_hurwitz_A1",
                 "theorem2.ftdo_exponents", "theorem3.tracking_sigma", "theorem3.tracking_lambda"):
        assert checks[name]["verdict"] == "PASS" and checks[name]["value"]["required"] is True
    assert checks["theorem1.observer_mu_stated"]["verdict"] == "FAIL"  # μ = 2 ∉ (0, 1]: reported, not required
    assert checks["theorem1.observer_mu_stated"]["value"]["required"] is False
    assert checks["theorem3.tracking_sigma"]["value"]["values"]["sigma"] == pytest.approx(0.2)
    given = sorted(n for n in checks if n.startswith("given."))
    assert given == ["given.observer_c_n", "given.observer_gamma_2", "given.observer_gamma_3"]
    assert checks["given.observer_c_n"]["value"]["values"]["c_n"] == 10.0
    changed = checks["design.changed_gains"]["value"]
    assert set(changed) == {"c_3", "gamma_2", "gamma_3"} and changed["c_3"]["given"] == 10.0
    assert certificate.solver["status"] == "closed-form" and certificate.decision == {}


def test_verify_has_no_matrix_conditions_and_recomputes_everything(certificate) -> None:
    rebuilt = get_design("consensus-asde").rebuild(certificate)
    assert rebuilt.conditions.conditions == () and rebuilt.conditions.variables == ()
    report = verify(certificate)
    assert report.verified, report.message
    names = {c["name"] for c in report.claims}
    assert {"gains.c_n", "gains.gamma", "bounds.T_o", "estimates.T_ob", "estimates.T_ic_minus_T_ob",
            "checks.theorem1.observer_c_n", "checks.given.observer_c_n", "checks.theorem2.T_ob_formula",
            "checks.guarantee", "problem", "assumptions", "certified"} <= names


def _edit(certificate, field, edit):
    content = certificate.to_dict()[field]
    edit(content)
    return certificate.replace(**{field: content})


@pytest.mark.parametrize(("field", "edit", "named"), [
    ("bounds", lambda b: b.update(T_o=b["T_o"] * 0.999), "bounds.T_o"),
    ("bounds", lambda b: b.update(T_o=b["T_o"] * 1.001), "bounds.T_o"),
    ("bounds", lambda b: b.update(epsilon=1.004), "bounds.epsilon"),
    ("bounds", lambda b: b.update(T_ic_minus_T_ob=109.049), "bounds.T_ic_minus_T_ob"),
    ("bounds", lambda b: b.update(T_ob=9928.5), "bounds.T_ob"),
    ("bounds", lambda b: b.pop("lambda_min"), "bounds.lambda_min"),
    ("estimates", lambda e: e["T_ic_minus_T_ob"].update(value=100.0), "estimates.T_ic_minus_T_ob"),
    ("estimates", lambda e: e.pop("T"), "estimates.T"),
    ("gains", lambda g: g.update(c_n=1300.0), "gains.c_n"),
    ("gains", lambda g: g["gamma"].__setitem__(2, 1600.0), "gains.gamma"),
    ("gains", lambda g: g["K"][0].__setitem__(0, 2.0), "gains.K"),
    ("problem", lambda p: p["arm"].update(M=0.1), "gains.c_n"),
    ("problem", lambda p: p.update(margin=1.2), "gains.c_n"),
    ("problem", lambda p: p.update(observer_gains="as-given"), "gains.c_n"),
    ("checks", lambda cs: next(c for c in cs if c["name"] == "theorem1.observer_mu_stated").update(verdict="PASS"),
     "checks.theorem1.observer_mu_stated"),
    ("checks", lambda cs: cs.remove(next(c for c in cs if c["name"] == "given.observer_c_n")),
     "checks.given.observer_c_n"),
])
def test_tampering_is_refuted(certificate, field, edit, named) -> None:
    report = verify(_edit(certificate, field, edit))
    assert report.verdict.value == "REFUTED" and named in report.message, report.message


def test_tampered_file_fails_design_gains_verify(certificate, tmp_path, capsys) -> None:
    path = write_certificate(_edit(certificate, "bounds", lambda b: b.update(T_o=10.0)), tmp_path / "c.json")
    code, out, _ = run(["verify", str(path)], capsys)
    assert code == 1 and out.startswith("REFUTED") and "bounds.T_o" in out
    content = certificate.to_dict()
    content["gains"]["c_n"] = 20.0  # digest left as it was
    path.write_text(json.dumps(content), encoding="utf-8")
    code, out, _ = run(["verify", str(path)], capsys)
    assert code == 1 and out.startswith("REFUTED: digest")


# --- the CLI -----------------------------------------------------------------------------------------

@pytest.mark.parametrize("example", ["1a", "1b", "2a", "2b"])
def test_each_example_certifies_and_verifies(example, tmp_path, capsys) -> None:
    cert = tmp_path / f"{example}.json"
    code, out, _ = run(["consensus-asde", "--example", example, "--out", str(cert), "--json"], capsys)
    assert code == 0
    payload = json.loads(out)
    assert payload["status"] == "certified" and payload["certificate"] == str(cert)
    problem = read_certificate(cert).problem
    assert (problem["scenario"], problem["initial"]) == (int(example[0]), example[1])
    assert "T_ob" not in payload["bounds"] and payload["proved"]["T_o"]
    assert payload["bounds"] == read_certificate(cert).bounds
    assert payload["estimates"] == read_certificate(cert).estimates
    code, out, _ = run(["verify", str(cert), "--json"], capsys)
    assert code == 0 and json.loads(out)["verdict"] == "VERIFIED"


def test_default_text_report(tmp_path, capsys, monkeypatch) -> None:
    monkeypatch.chdir(tmp_path)
    code, out, _ = run(["consensus-asde"], capsys)
    assert code == 0 and (tmp_path / "consensus-asde.cert.json").exists()
    assert out.startswith("certified: consensus-asde.cert.json") and "λmin(L+B) = 0.133802" in out
    assert "c_3             10 → 1346.57" in out and "γ_3" in out
    assert "estimates (NOT bounds)" in out and "9928.46" in out and "1.2 s" in out and "2.3 s" in out
    assert "observer_mu_stated    FAILS   no" in out


def test_paper_parameters_as_given_are_refused(tmp_path, capsys) -> None:
    config, cert = tmp_path / "c.toml", tmp_path / "c.json"
    config.write_text('observer_gains = "as-given"\n')
    code, out, err = run(["consensus-asde", "--config", str(config), "--out", str(cert), "--json"], capsys)
    assert code == 1 and not cert.exists() and not list(tmp_path.glob("*.tmp"))
    for name in ("observer_c_n", "observer_gamma_2", "observer_gamma_3"):
        assert f"condition {name} fails" in err
    assert "observer_gamma_1" not in err and "observer_mu_stated" not in err  # holds / not required
    payload = json.loads(out)
    assert payload["status"] == "not-certified" and payload["certificate"] is None
    assert {c["name"]: c["verdict"] for c in payload["conditions"]}["observer_c_n"] == "fails"
    with pytest.raises(ca.NotCertifiedError, match=r"observer_c_n fails: .*c_n = 10") as info:
        ca.design(_spec(observer_gains="as-given"))
    assert [c.name for c in info.value.analysis.gating_failures] == ["observer_c_n", "observer_gamma_2",
                                                                      "observer_gamma_3"]


@pytest.mark.parametrize(("k", "named"), [
    ([24, 24, 216, 216, 864, 864, -1296, 1296], "ftdo_hurwitz_A1"),  # a negative gain
    ([24, 1, 216, 1, 864, 1, 1296, 1], "ftdo_hurwitz_A2"),  # s^4 + s^3 + s^2 + s + 1: roots on |s| = 1
])
def test_non_hurwitz_ftdo_gains_exit_1(tmp_path, capsys, k, named) -> None:
    config, cert = tmp_path / "c.toml", tmp_path / "c.json"
    config.write_text(f"[parameters]\nk = {k}\n")
    code, out, err = run(["consensus-asde", "--config", str(config), "--out", str(cert), "--json"], capsys)
    assert code == 1 and not cert.exists() and f"condition {named} fails" in err
    payload = json.loads(out)
    assert payload["bounds"]["T_o"] is None and payload["T_ob_formula"] is None


@pytest.mark.parametrize(("toml", "field"), [
    ("[parameters]\nrho = 1.2\n", "parameters.rho"),
    ("[parameters]\nvarrho = 0.9\n", "parameters.varrho"),
    ("[parameters]\nK = [[1.1, 0.8, 0.1], [8.3, 0.8, 0.1]]\n", "parameters.K"),
    ("[parameters]\nalpha = [2.7, 2.7]\n", "parameters.alpha"),
    ("[parameters]\ncolour = 1\n", "parameters.colour"),
    ("[graph]\nadjacency = [[0, 1, 0, 0, 0], [1, 0, 0, 0, 0], [0, 0, 0, 0, 0], [0, 0, 0, 0, 0]]\n", "graph.adjacency"),
    ("[graph]\nadjacency = [[0, 1, 0], [0, 0, 0], [0, 0, 0]]\npinning = [1, 0, 0]\n", "graph.adjacency"),
    ("[graph]\nadjacency = [[0, -1], [-1, 0]]\npinning = [1, 0]\n", "graph.adjacency"),
    ("[graph]\npinning = [1, 0, 0, 0]\n", "graph.pinning"),
    ("[graph]\nadjacency = [[0, 1, 1, 0, 0], [1, 0, 0, 0, 0], [1, 0, 0, 0, 1], [0, 0, 0, 0, 0], [0, 0, 1, 0, 0]]\n",
     "follower 4"),
    ("[arm]\nM = 0.0\n", "arm.M"),
    ("margin = 0.9\n", "margin"),
    ('observer_gains = "paper"\n', "observer_gains"),
    ("scenario = 3\n", "scenario"),
    ('initial = "c"\n', "initial"),
    ("[simulation]\ndt = -1.0\n", "simulation.dt"),
    ("[graph]\nadjacency = [[0, 1], [1, 0]]\npinning = [1, 0]\n[simulation]\nscales = [0.1, 0.2]\n",
     "simulation.x_initial"),
    ("[simulation]\nx_initial = [[1.0, 0.0]]\n", "simulation.x_initial"),
])
def test_bad_input_exits_2_naming_the_field(tmp_path, capsys, toml, field) -> None:
    config, cert = tmp_path / "c.toml", tmp_path / "c.json"
    config.write_text(toml)
    code, _, err = run(["consensus-asde", "--config", str(config), "--out", str(cert)], capsys)
    assert code == 2 and field in err, err
    assert not cert.exists()


def test_error_classes() -> None:
    with pytest.raises(DimensionError, match="parameters.K"):
        _spec(parameters={"K": [[1.0, 0.8, 0.1]] * 2})
    with pytest.raises(DimensionError, match="graph.pinning"):
        _spec(graph={"pinning": [1.0]})
    with pytest.raises(GraphError, match="follower 2 is not reached"):
        _spec(graph={"adjacency": [[0, 0], [0, 0]], "pinning": [1, 0]}, simulation={
            "scales": [0.1, 0.2], "x_initial": [[0, 0, 0]] * 2, "xhat_initial": [[0, 0, 0]] * 2})
    with pytest.raises(SpecError, match="symmetric"):
        _spec(graph={"adjacency": [[0, 1], [0, 0]], "pinning": [1, 0]})


# --- the spec ------------------------------------------------------------------------------------------

def test_spec_round_trip_and_simulation_setting() -> None:
    config = tomllib.loads(example_text("consensus-asde", "2b"))
    spec = ca.ConsensusAsdeSpec.from_dict({**config, "simulation": {"t_end": 6.0, "dt": 1e-3, "dt_observer": 1e-4}})
    again = ca.ConsensusAsdeSpec.from_dict(spec.to_dict())
    assert again.to_dict() == spec.to_dict() and again.parameters == spec.parameters
    assert spec.to_dict()["simulation"] == {"t_end": 6.0, "dt": 1e-3, "dt_observer": 1e-4}
    assert "simulation" not in _spec().to_dict() and spec.is_paper_graph
    setting = setting_from_spec(spec, spec.designed_parameters())
    assert (setting.scenario, setting.initial, setting.n_followers) == (2, "b", 5)
    assert setting.params.c_n == pytest.approx(1.1 * 20 * _u0_bound((1.3, 13.0, 130.0, 1300.0)))


def test_another_graph_certifies_with_its_own_lambda(tmp_path) -> None:
    # three followers on a path, the leader pinning follower 1 with weight 2
    a = [[0, 1, 0], [1, 0, 1], [0, 1, 0]]
    spec = _spec(graph={"adjacency": a, "pinning": [2, 0, 0]},
                 simulation={"scales": [0.1, 0.2, 0.3], "x_initial": [[1, 0, 0]] * 3, "xhat_initial": [[0, 0, 0]] * 3})
    lam = float(np.linalg.eigvalsh(np.array([[3, -1, 0], [-1, 2, -1], [0, -1, 1]], dtype=float))[0])
    certificate = ca.design(spec)
    assert certificate.bounds["lambda_min"] == pytest.approx(lam, rel=2e-5) and certificate.bounds["lambda_min"] <= lam
    assert verify(certificate).verified and not spec.is_paper_graph
    assert setting_from_spec(spec, ca.parameters_from_gains(certificate.gains)).n_followers == 3


# --- a badly conditioned graph: ε and T_o at the stated λmin(L + B), not at eigvalsh's -----------------

def _pinned_chain(pin: int, weight: float, n: int = 5) -> tuple[list, list]:
    """n followers on a path, the leader pinning follower ``pin + 1`` with ``weight``."""
    return [[1.0 if abs(i - j) == 1 else 0.0 for j in range(n)] for i in range(n)], \
        [weight if i == pin else 0.0 for i in range(n)]


def _exact_lambda_min(adjacency: list, pinning: list) -> tuple[sympy.Rational, sympy.Rational]:
    """A rational interval ``[lo, hi]`` (width < 1e-40) holding the exact λmin(L + B) of the float weights:
    sympy's root isolation of the characteristic polynomial of the rational matrix (no float eigensolver)."""
    n = len(pinning)
    w = [[sympy.Rational(x) for x in row] for row in adjacency]  # Rational(float) is the float's exact value
    h = sympy.Matrix(n, n, lambda i, j: sum(w[i]) + sympy.Rational(pinning[i]) if i == j else -w[i][j])
    roots = sympy.Poly(h.charpoly().as_expr()).intervals(eps=sympy.Rational(1, 10**40))
    lo, hi = min(roots, key=lambda root: root[0][0])[0]
    return lo, hi


def _epsilon_at(lam: sympy.Rational, gains: dict, n_followers: int) -> mpmath.mpf:
    """Theorem 1's ε = min_k min(α_k(2λ)^(1−1/(2μ)), β_k N^(−1/(2μ))(2λ)^(1+1/(2μ))), to 50 digits."""
    with mpmath.workdps(50):
        two_lam = 2 * mpmath.mpf(lam.p) / lam.q
        k = 1 / (2 * mpmath.mpf(gains["mu"]))
        return min(min(mpmath.mpf(a) * two_lam ** (1 - k), mpmath.mpf(b) * mpmath.mpf(n_followers) ** -k
                       * two_lam ** (1 + k)) for a, b in zip(gains["alpha"], gains["beta"]))


# follower 3 pinned with 1e-7 (n·λmax/λmin ≈ 9e8), follower 5 with 2.8905e-8 (≈ 3e9): eigvalsh's error,
# about n·eps·λmax, exceeds the 1e-9 pad of ε relative to λmin once n·λmax/λmin > 4.5e6
BADLY_CONDITIONED = [(2, 1e-7), (4, 2.8905e-8)]


@pytest.mark.parametrize(("pin", "weight"), BADLY_CONDITIONED, ids=["mid-1e-7", "end-2.8905e-8"])
def test_badly_conditioned_graph_states_epsilon_below_and_t_o_above_the_exact_values(pin, weight) -> None:
    adjacency, pinning = _pinned_chain(pin, weight)
    lo, hi = _exact_lambda_min(adjacency, pinning)
    spec = _spec(graph={"adjacency": adjacency, "pinning": pinning})
    top = float(np.linalg.eigvalsh(leader_gain_matrix(spec.network))[-1])
    assert 5 * top / float(lo) > 4.5e6  # badly conditioned: beyond what a pad of 1e-9 relative to ε covers
    certificate = ca.design(spec)
    b, g = certificate.bounds, certificate.gains
    eps_exact = _epsilon_at(lo, g, 5)  # ≤ ε(λmin): lo ≤ λmin and ε increases with λ (μ = 2 ≥ 1)
    with mpmath.workdps(50):
        t_o_exact = len(g["alpha"]) * g["mu"] * mpmath.pi / eps_exact  # nμπ/ε(lo) ≥ nμπ/ε(λmin)
    assert b["lambda_min"] <= lo
    assert b["epsilon"] <= eps_exact and b["T_o"] >= t_o_exact  # the safe side of the exact values
    assert b["epsilon"] == pytest.approx(float(_epsilon_at(sympy.Rational(b["lambda_min"]), g, 5)), rel=2e-6)
    assert verify(certificate).verified


@pytest.mark.parametrize(("pin", "weight"), BADLY_CONDITIONED, ids=["mid-1e-7", "end-2.8905e-8"])
def test_the_float_lambda_min_overstates_and_epsilon_at_it_would_not_be_a_bound(pin, weight) -> None:
    # why ε is evaluated at the stated lambda_min: the previous rule — ε in float64 at eigvalsh's λmin,
    # padded by 1e-9 relative to ε — exceeds the exact ε (on this platform's LAPACK; another may err the
    # other way, and this test then has nothing to show)
    adjacency, pinning = _pinned_chain(pin, weight)
    lo, hi = _exact_lambda_min(adjacency, pinning)
    spec = _spec(graph={"adjacency": adjacency, "pinning": pinning})
    lam_float = float(np.linalg.eigvalsh(leader_gain_matrix(spec.network))[0])
    if not lam_float > hi:
        pytest.skip("this platform's eigvalsh does not overstate λmin(L + B) for this graph")
    g = ca.design(spec).gains
    eps_float = min(xiong2025_observer_rate(a, b, lam_float, 5, g["mu"]) for a, b in zip(g["alpha"], g["beta"]))
    eps_exact = _epsilon_at(hi, g, 5)  # ≥ ε(λmin)
    assert eps_float * (1 - 1e-9) > eps_exact  # the pad does not cover eigvalsh's error
    if (pin, weight) == (4, 2.8905e-8):  # nor, here, the rounding down to six digits: 6.25379e-10 > 6.2537899e-10
        assert round_directed(eps_float, False, digits=6, pad=1e-9) > eps_exact
