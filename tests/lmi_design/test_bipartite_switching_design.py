"""The bipartite-switching design (kang2025 Theorem 1): stated constants proved exactly, certificate, CLI.

Independent references: the constants brute-forced here from the edge lists (Laplacians and Ξ blocks
built in this file, eigenvalues of Ξi⁻¹Ξj by numpy.linalg.eigvals), the closed forms of
docs/derivations/bipartite_switching.md (S5) for a scalar Laplacian, and
stability.kang2025_theorem.check_theorem1 for the verdicts and d1–d4.
"""

import json
import math
import tomllib
from decimal import Decimal

import numpy as np
import pytest

from lmi_design.certificate import read_certificate
from lmi_design.cli import main
from lmi_design.designs import _bipartite_conditions as bc
from lmi_design.designs import bipartite_switching as bs
from lmi_design.registry import example_text, get_design
from lmi_design.verify import verify
from stability.errors import DimensionError, SpecError
from stability.kang2025_theorem import check_theorem1
from stability.switching_topologies import KANG2025_TOPOLOGIES

BOUND_KEYS = {"Xi0", "Xi1", "Xi2", "Xi3", "Tc_min", "Tf_max"}


def _config(**parameters) -> dict:
    config = tomllib.loads(example_text("bipartite-switching"))
    config["parameters"].update(parameters)
    return config


def _spec(topologies=None, **parameters) -> bs.BipartiteSwitchingSpec:
    config = _config(**parameters)
    if topologies is not None:
        config["topologies"] = tomllib.loads(topologies) if isinstance(topologies, str) else topologies
    return bs.BipartiteSwitchingSpec.from_dict(config)


@pytest.fixture(scope="module")
def example_certificate():
    return bs.design(_spec())


def _topology_toml(followers: int, leaders: int, topologies: list[list[list]]) -> str:
    lines = [f"followers = {followers}", f"leaders = {leaders}"]
    for k, edges in enumerate(topologies):
        lines += ["[[topology]]", f'name = "s{k + 1}"', "edges = " + json.dumps(edges)]
    return "\n".join(lines) + "\n"


def _undirected(links: list[tuple[int, int, float]]) -> list[list]:
    return [edge for i, j, w in links for edge in ([i, j, w], [j, i, w])]


# Three topologies of 4 followers (C(1) = 1, 2; C(2) = 3, 4) and 2 leaders (5, 6), non-unit weights.
THREE = _topology_toml(4, 2, [
    [[1, 5, 1.0], [2, 6, 1.5], [3, 6, -1.0], [4, 5, -2.0]] + _undirected([(1, 2, 1.0), (2, 3, -2.0), (3, 4, 1.0)]),
    [[1, 6, 2.0], [2, 5, 1.0], [3, 5, -1.0], [4, 6, -1.0]]
    + _undirected([(1, 2, 0.5), (1, 3, -1.0), (3, 4, 1.5), (2, 4, -1.0)]),
    [[1, 6, 1.0], [2, 5, 1.2], [3, 6, -1.0], [4, 6, -0.8]] + _undirected([(1, 2, 1.0), (3, 4, 0.7), (2, 3, -0.3)]),
])

def _brute_force(text: str, alpha: float, beta: float) -> dict:
    """Ξ0–Ξ3 from the edge list alone: Laplacians and blocks built here, eigenvalues by numpy."""
    data = tomllib.loads(text)
    nf = data["followers"]
    xis, breves, bars, hats = [], [], [], []
    for top in data["topology"]:
        L = np.zeros((nf, nf))
        for i, j, w in top["edges"]:
            L[i - 1, i - 1] += abs(w)
            if j <= nf:
                L[i - 1, j - 1] = -w
        L2, Z = L @ L, np.zeros((nf, nf))
        xis.append(np.block([[2 * alpha * beta * L2, alpha * L], [alpha * L, beta * L]]))
        breves.append(np.block([[alpha**2 * L2, Z], [Z, beta**2 * L2 - alpha * L]]))
        bars.append(np.block([[L2, Z], [Z, L2]]))
        hats.append(np.block([[alpha**2 * L2, alpha * beta * L2], [alpha * beta * L2, beta**2 * L2]]))

    def eig(A, B):
        return np.sort(np.linalg.eigvals(np.linalg.solve(A, B)).real)

    pairs = [eig(xis[i], xis[j])[-1] for i in range(len(xis)) for j in range(len(xis)) if i != j]
    return {
        "Xi0": max(pairs) if pairs else 1.0,
        "Xi1": min(eig(x, b)[0] for x, b in zip(xis, breves)),
        "Xi2": min(eig(x, b)[0] for x, b in zip(xis, bars)),
        "Xi3": max(eig(x, h)[-1] for x, h in zip(xis, hats)),
        "Xi_lambda_min": min(np.linalg.eigvalsh(x)[0] for x in xis),
    }


# --- constants: stated on the safe side, proved, and equal to an independent computation ----------

@pytest.mark.parametrize(("text", "dwell"), [(KANG2025_TOPOLOGIES, 6.0), (THREE, 60.0)])
def test_stated_constants_match_brute_force_and_are_safe(text, dwell) -> None:
    certificate = bs.design(_spec(text, dwell_time=dwell))
    reference = _brute_force(text, 1.8, 1.8)
    bounds = certificate.bounds
    for key, upper in (("Xi0", True), ("Xi1", False), ("Xi2", False), ("Xi3", True), ("Xi_lambda_min", False)):
        assert bounds[key] == pytest.approx(reference[key], rel=2e-5)
        assert (bounds[key] > reference[key]) if upper else (bounds[key] < reference[key])
        assert len(Decimal(repr(bounds[key])).normalize().as_tuple().digits) <= bs.DIGITS  # a short decimal
    d1 = min(reference["Xi1"], 0.5)
    assert bounds["Tc_min"] == pytest.approx(math.log(reference["Xi0"]) / d1, rel=1e-4)
    assert bounds["Tc_min"] > math.log(reference["Xi0"]) / d1
    assert verify(certificate).verified


def test_example_constants_as_documented(example_certificate) -> None:
    # docs/reconstruction/kang2025.md, "Ours against the paper": 10.167, 0.3939, 0.1410, 11.225, 5.888 s
    b = example_certificate.bounds
    assert (b["Xi0"], b["Xi1"], b["Xi2"], b["Xi3"]) == (10.1673, 0.393883, 0.140999, 11.225)
    assert b["Xi3"] > 1.8 * (4 + math.sqrt(5))  # Ξ3 = β·max λmax(L_σ), (S5)
    assert b["Tc_min"] == pytest.approx(5.888, abs=1e-3)
    assert BOUND_KEYS <= set(b)


def test_scalar_laplacian_closed_forms_and_strictness() -> None:
    # One follower hearing one leader with weight 2, α = β = 1: L = [[2]], Ξ3 = β·λ = 2 exactly, Ξ0 = 1.
    text = _topology_toml(1, 1, [[[1, 2, 2.0]]])
    certificate = bs.design(_spec(text, alpha=1.0, beta=1.0, dwell_time=1.0))
    assert certificate.bounds["Xi0"] == 1.0 and certificate.bounds["Tc_min"] == 0.0
    assert certificate.bounds["Xi3"] == 2.00001  # rounded strictly above the exact 2
    assert not [c for c in verify(certificate).conditions if c.name.startswith("Xi0")]
    # The verifier proves strict definiteness: Ξ3 stated at its exact value is refused (Ξ3Ξ − Ξ̂ is singular).
    exact = certificate.replace(bounds={**certificate.bounds, "Xi3": 2.0})
    report = verify(exact)
    assert {c.name: c.verdict.value for c in report.conditions}["Xi3 s1"] == "REFUTED"


def test_exact_laplacian_reads_decimals() -> None:
    spec = _spec(THREE, dwell_time=60.0)
    for k, L in enumerate(spec.topologies.laplacians):
        exact = bc._exact_laplacian(spec.topologies, k)
        assert np.allclose(np.array(exact, dtype=float), L, rtol=0, atol=1e-15)
    assert bc._exact_laplacian(spec.topologies, 2)[3, 3] == bc._decimal(0.8) + bc._decimal(0.7)  # 4 ← 6 (−0.8), 4 ↔ 3
    assert bc._decimal(0.7) * 10 == 7


# --- the exact conditions hold and fail as they should ---------------------------------------------

@pytest.mark.parametrize(("key", "factor", "condition"), [
    ("Xi1", 1.01, "Xi1 sigma2"),      # attained in σ2
    ("Xi2", 1.01, "Xi2 sigma1"),      # attained in σ1
    ("Xi3", 0.99, "Xi3 sigma2"),
    ("Xi0", 0.99, "Xi0 sigma1->sigma2"),
    ("Xi_lambda_min", 1.01, None),
])
def test_constant_on_the_wrong_side_is_refuted(example_certificate, key, factor, condition) -> None:
    bounds = {**example_certificate.bounds, key: example_certificate.bounds[key] * factor}
    report = verify(example_certificate.replace(bounds=bounds))
    assert report.verdict.value == "REFUTED"
    refuted = {c.name for c in report.conditions if c.verdict.value == "REFUTED"}
    assert refuted and (condition is None or condition in refuted)
    assert all(name.split()[0] == key for name in refuted)


def test_constant_moved_to_the_safe_side_still_fails_its_claims(example_certificate) -> None:
    # Ξ1 lowered: every condition still holds, but Tc_min, Tf_max, … no longer follow from the stored Ξ1.
    bounds = {**example_certificate.bounds, "Xi1": 0.39}
    report = verify(example_certificate.replace(bounds=bounds))
    assert all(c.verdict.value == "VERIFIED" for c in report.conditions)
    false = {c["name"] for c in report.claims if not c["holds"]}
    assert {"bounds.Tc_min", "bounds.Tf_max"} <= false and report.verdict.value == "REFUTED"


@pytest.mark.parametrize("edit", [
    lambda p: p["parameters"].update(alpha=1.85),
    lambda p: p["parameters"].update(beta=1.75),
    lambda p: p["parameters"].update(dwell_time=7.0),
    lambda p: p["parameters"].update(theta_max=2.0),
    lambda p: p["parameters"].update(kappa3=1.0),
    lambda p: p["parameters"].update(chi=0.6),
    lambda p: p["parameters"].update(sign_gain=0.4),
    lambda p: p["topologies"]["topology"][0]["edges"][p["topologies"]["topology"][0]["edges"].index([1, 9, 1.0])]
    .__setitem__(2, 1.1),
])
def test_tampered_problem_is_refuted(example_certificate, edit) -> None:
    problem = example_certificate.to_dict()["problem"]  # a copy: the fixture is shared
    edit(problem)
    report = verify(example_certificate.replace(problem=problem))
    assert report.verdict.value == "REFUTED", report.message


@pytest.mark.parametrize("field", ["Tc_min", "Tf_max", "V_residual", "eta_residual"])
def test_tampered_derived_bound_is_refuted(example_certificate, field) -> None:
    bounds = {**example_certificate.bounds, field: example_certificate.bounds[field] * 0.999}
    report = verify(example_certificate.replace(bounds=bounds))
    assert report.verdict.value == "REFUTED" and f"bounds.{field}" in report.message


def test_tampered_verdict_or_digest_is_refuted(example_certificate, tmp_path, capsys) -> None:
    checks = [dict(c, verdict="PASS", value={**c["value"], "verdict": "holds"})
              if c["name"] == "theorem1.eta_continuity" else c for c in example_certificate.checks]
    report = verify(example_certificate.replace(checks=checks))
    assert report.verdict.value == "REFUTED" and "checks.theorem1.eta_continuity" in report.message
    path = tmp_path / "c.json"
    content = example_certificate.to_dict()
    content["bounds"]["Xi1"] = 0.4  # edited in the file, digest left as it was
    path.write_text(json.dumps(content), encoding="utf-8")
    code, out, _ = run(["verify", str(path)], capsys)
    assert code == 1 and out.startswith("REFUTED: digest")


# --- verdicts against stability.kang2025_theorem ---------------------------------------------------

@pytest.mark.parametrize("parameters", [{}, {"rho": 0.3}, {"kappa5": 0.01}, {"kappa6": 0.0001}, {"dwell_time": 5.0}])
def test_verdicts_and_comparison_match_check_theorem1(parameters) -> None:
    spec = _spec(**parameters)
    result = check_theorem1(spec.topologies, spec.parameters)
    analysis = bs.analyse(spec)
    assert [(c.name, c.verdict) for c in analysis.conditions] == [(c.name, c.verdict) for c in result.conditions]
    c = result.constants
    ours = bs.comparison_from_constants(spec.parameters, 8, Xi0=c.xi0, Xi1=c.xi1, Xi2=c.xi2, Xi3=c.xi3)
    assert ours == result.comparison
    for name in ("d1", "d2", "d3", "mu"):  # safe-side constants: weaker d1..d3, larger μ, d4
        assert getattr(analysis.comparison, name) == pytest.approx(getattr(result.comparison, name), rel=1e-4)
    assert analysis.comparison.d4 >= result.comparison.d4


def test_single_topology_and_continuous_eta_give_an_unconditional_certificate() -> None:
    # σ2 = 2·σ1 (all weights doubled): the hull weights are equal, η is continuous, nothing is conditional.
    edges = [[1, 3, 1.0]] + _undirected([(1, 2, -1.0)]) + [[2, 3, -1.0]]
    text = _topology_toml(2, 1, [edges, [[i, j, 2 * w] for i, j, w in edges]])
    spec = _spec(text, dwell_time=30.0)
    certificate = bs.design(spec)
    assert {c["name"]: c["verdict"] for c in certificate.checks}["theorem1.eta_continuity"] == "PASS"
    assert bs.analyse(spec).status == "certified" and verify(certificate).verified
    assert "FAILS" not in next(a for a in certificate.assumptions if a["name"] == "eta continuity at switches")[
        "statement"]


def test_example_is_conditional_and_says_so(example_certificate) -> None:
    assert bs.analyse(_spec()).status == "certified-conditional"
    names = {a["name"] for a in example_certificate.assumptions}
    assert {"dwell time", "bounded unknown dynamics", "leader inputs bounded by the sign gain", "graph",
            "factions fixed", "eta continuity at switches", "controller as analysed"} <= names
    eta = next(a for a in example_certificate.assumptions if a["name"] == "eta continuity at switches")
    assert eta["value"]["holds"] is False and "not for this closed loop" in eta["statement"]
    guarantee = next(c for c in example_certificate.checks if c["name"] == "guarantee")["value"]
    assert "Conditional" in guarantee


def test_not_certified_raises_with_every_verdict() -> None:
    with pytest.raises(bs.NotCertifiedError, match=r"T_c = 5 s .* T_c,min = .*5\.88") as info:
        bs.design(_spec(dwell_time=5.0))
    assert [c.name for c in info.value.analysis.gating_failures] == ["dwell_time"]
    # α ≥ 2β²ℓ: Ξσ indefinite, the constants are undefined
    with pytest.raises(bs.NotCertifiedError, match="xi_positive"):
        bs.design(_spec(alpha=10.0, beta=1.0))


def test_problem_round_trip_and_inline_topologies(example_certificate) -> None:
    spec = bs.BipartiteSwitchingSpec.from_dict(example_certificate.problem)
    assert spec.to_dict() == example_certificate.problem and spec.is_kang2025_example
    inline = _spec(tomllib.loads(THREE), dwell_time=60.0)
    assert inline.topologies.names == ("s1", "s2", "s3") and not inline.is_kang2025_example
    assert get_design("bipartite-switching").rebuild(example_certificate).conditions.variables == ()


def test_paper_comparison_rows(example_certificate) -> None:
    rows = {k: (ours, paper) for k, ours, paper in bs.paper_comparison(example_certificate.bounds)}
    assert rows["Xi0"] == (10.1673, 6.16) and rows["Tc_min"][1] == 3.76
    assert rows["Tf_max"] == (example_certificate.bounds["Tf_max"], 9.787)


# --- CLI -------------------------------------------------------------------------------------------

def run(args, capsys):
    code = main(args)
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def test_cli_design_verify_round_trip(tmp_path, capsys) -> None:
    cert = tmp_path / "c.json"
    code, out, _ = run(["bipartite-switching", "--out", str(cert), "--json"], capsys)
    assert code == 0
    payload = json.loads(out)
    assert payload["status"] == "certified-conditional" and payload["verified"]
    assert payload["bounds"] == read_certificate(cert).bounds and BOUND_KEYS <= set(payload["bounds"])
    assert {c["name"]: c["verdict"] for c in payload["conditions"]}["dwell_time"] == "holds"
    assert payload["paper"]["Xi2"] == {"ours": 0.140999, "paper": 1.824}
    code, out, _ = run(["verify", str(cert), "--json"], capsys)
    assert code == 0 and json.loads(out)["verdict"] == "VERIFIED"
    code, out, _ = run(["bipartite-switching", "--out", str(cert)], capsys)
    assert code == 0 and "certified (conditional)" in out and "3.76" in out and "eta_continuity" in out


def test_cli_dwell_time_below_minimum_exits_1_with_json(tmp_path, capsys) -> None:
    cert = tmp_path / "c.json"
    code, out, err = run(["bipartite-switching", "--dwell-time", "5", "--json", "--out", str(cert)], capsys)
    assert code == 1 and not cert.exists()
    payload = json.loads(out)
    assert payload["status"] == "not-certified" and payload["certificate"] is None
    assert BOUND_KEYS <= set(payload["bounds"]) and payload["bounds"]["Tf_max"] is None
    dwell = next(c for c in payload["conditions"] if c["name"] == "dwell_time")
    assert dwell["verdict"] == "fails" and dwell["values"]["T_c"] == 5.0
    assert len(payload["conditions"]) == 8
    assert "T_c = 5 s" in err and "5.88798" in err


def test_cli_topologies_file_and_plot(tmp_path, capsys) -> None:
    path = tmp_path / "three.toml"
    path.write_text(THREE, encoding="utf-8")
    cert, figures = tmp_path / "c.json", tmp_path / "fig"
    code, out, _ = run(["bipartite-switching", "--topologies", str(path), "--dwell-time", "60", "--out", str(cert),
                        "--plot-dwell", str(figures), "--json"], capsys)
    assert code == 0
    payload = json.loads(out)
    png = figures / "dwell_time.png"
    assert payload["plot"]["path"] == str(png) and png.read_bytes()[:4] == b"\x89PNG"
    assert payload["paper"] is None and payload["topologies"] == ["s1", "s2", "s3"]
    assert payload["plot"]["crossing"]["0.5"] > payload["bounds"]["Tc_min"]
    assert [p.name for p in figures.iterdir()] == ["dwell_time.png"]  # no temporary left behind
    assert main(["verify", str(cert)]) == 0
    # the figure is drawn also when T_c is too short: it shows how long T_c must be
    code, _, _ = run(["bipartite-switching", "--dwell-time", "5", "--plot-dwell", str(tmp_path / "f2")], capsys)
    assert code == 1 and (tmp_path / "f2" / "dwell_time.png").exists()


UNBALANCED = _topology_toml(3, 1, [[[1, 4, 1.0]] + _undirected([(1, 2, 1.0), (2, 3, -1.0), (3, 1, 1.0)])])
DIRECTED = _topology_toml(2, 1, [[[1, 3, 1.0], [2, 1, 1.0]]])
UNREACHED = _topology_toml(3, 1, [[[1, 4, 1.0]] + _undirected([(1, 2, 1.0)])])
MIXED_FACTIONS = _topology_toml(2, 1, [[[1, 3, 1.0]] + _undirected([(1, 2, 1.0)]),
                                       [[1, 3, 1.0]] + _undirected([(1, 2, -1.0)])])


@pytest.mark.parametrize(("topologies", "parameters", "expected"), [
    (UNBALANCED, {}, "odd number of antagonistic links"),
    (UNBALANCED, {}, "cycle follower"),
    (DIRECTED, {}, "undirected"),
    (UNREACHED, {}, "follower 3 is not reachable"),
    (MIXED_FACTIONS, {}, "Assumption 1"),
    (None, {"a": 1.2}, "parameters.a"),
    (None, {"a": 0.0}, "parameters.a"),
    (None, {"b": 1.0}, "parameters.b"),
    (None, {"chi": 1.0}, "parameters.chi"),
    (None, {"chi": 0.0}, "parameters.chi"),
    (None, {"colour": 1}, "parameters.colour"),
    (None, {"dwell_time": -1.0}, "parameters.dwell_time"),
])
def test_cli_bad_input_exits_2_naming_the_field(tmp_path, capsys, topologies, parameters, expected) -> None:
    config = tmp_path / "c.toml"
    text = example_text("bipartite-switching")
    for key, value in parameters.items():
        if f"\n{key} =" in text:
            text = "\n".join(f"{key} = {value}" if line.startswith(f"{key} =") else line for line in text.split("\n"))
        else:
            text += f"{key} = {value}\n"
    config.write_text(text, encoding="utf-8")
    args = ["bipartite-switching", "--config", str(config), "--out", str(tmp_path / "c.json")]
    if topologies is not None:
        (tmp_path / "t.toml").write_text(topologies, encoding="utf-8")
        args += ["--topologies", str(tmp_path / "t.toml")]
    code, _, err = run(args, capsys)
    assert code == 2 and expected in err, err
    assert not (tmp_path / "c.json").exists()


def test_cli_config_errors(tmp_path, capsys) -> None:
    bad = tmp_path / "t.toml"
    bad.write_text("followers = [", encoding="utf-8")
    code, _, err = run(["bipartite-switching", "--topologies", str(bad)], capsys)
    assert code == 2 and "--topologies" in err
    code, _, err = run(["bipartite-switching", "--topologies", str(tmp_path / "missing.toml")], capsys)
    assert code == 2 and "--topologies" in err and "cannot be read" in err
    config = tmp_path / "c.toml"
    config.write_text('topologies = "kang2024"\n[parameters]\n', encoding="utf-8")
    code, _, err = run(["bipartite-switching", "--config", str(config)], capsys)
    assert code == 2 and "topologies" in err
    code, _, err = run(["bipartite-switching", "--solver", "scs"], capsys)
    assert code == 2 and "--solver" in err
    code, out, _ = run(["example", "bipartite-switching"], capsys)
    assert code == 0 and 'topologies = "kang2025"' in out and "[[topology]]" not in out


# ---------------------------------------------------------------------------
# The optional [simulation] table
# ---------------------------------------------------------------------------

def test_simulation_table_is_optional_and_round_trips(example_certificate) -> None:
    assert "simulation" not in example_certificate.problem  # no table given: the problem is unchanged
    config = _config()
    config["simulation"] = {"t_end": 12.0, "dt": 1e-3, "regularisation": 0.01,
                            "p0": [[float(k), 0.0] for k in range(12)]}
    spec = bs.BipartiteSwitchingSpec.from_dict(config)
    problem = spec.to_dict()
    assert problem["simulation"]["t_end"] == 12.0 and problem["simulation"]["p0"][3] == [3.0, 0.0]
    again = bs.BipartiteSwitchingSpec.from_dict(json.loads(json.dumps(problem)))
    assert again.to_dict() == problem
    assert spec.with_dwell_time(7.0).simulation == spec.simulation


@pytest.mark.parametrize(("table", "field", "error"), [
    ({"t_end": -1.0}, "simulation.t_end", SpecError),
    ({"dt": "small"}, "simulation.dt", SpecError),
    ({"p0": [[0.0, 1.0]]}, "simulation.p0", DimensionError),
    ({"v0": [[0.0]] * 12}, "simulation.v0", DimensionError),
    ({"p0": [[0.0, 0.0]] * 12, "v0": [[0.0, 0.0, 0.0]] * 12}, "simulation.v0", DimensionError),
    ({"amplitude": [[float("nan"), 0.0]] * 8}, "simulation.amplitude", SpecError),
    ({"frequency": "fast"}, "simulation.frequency", SpecError),
    ({"colour": 1}, "simulation.colour", SpecError),
])
def test_simulation_table_errors_name_the_field(table, field, error) -> None:
    config = _config()
    config["simulation"] = table
    with pytest.raises(error, match=f"^{field}"):
        bs.BipartiteSwitchingSpec.from_dict(config)
