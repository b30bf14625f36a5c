"""The formation-uav-ugv design (li2025): spec, conditions, numbers, certificate, verification, CLI.

Independent references, built in this file: H = L + B and H_g from §5.1's edge list as chosen
(docs/reconstruction/li2025.md; λmin(H_g) = 2 − √3 in closed form); the smallest distances from the
printed offsets and Table 1; the estimator's bounds π m/(2√(C D)) in 40-digit decimal arithmetic;
Theorem 3's α, β and times written out from (58)–(63) with Lemma 4 (docs/reconstruction/li2025.md).
"""

import dataclasses
import json
import math
import tomllib
from decimal import Decimal, getcontext
from fractions import Fraction

import numpy as np
import pytest

from lmi_design.certificate import read_certificate, write_certificate
from lmi_design.cli import main
from lmi_design.designs import formation_uav_ugv as fm
from lmi_design.registry import example_text, get_design
from lmi_design.verify import verify
from stability.errors import GraphError, SpecError
from stability.li2025_problem import LI2025_PROBLEM, LI2025_STRAIGHT_LINE, LiProblem

# §5.1's graph as chosen: a UAV ring, a UGV triangle, UAV 1 – UGV 7 (1-based agents); b_1 = b_7 = 1
EDGES = [(1, 2), (2, 3), (3, 4), (4, 5), (5, 6), (6, 1), (7, 8), (8, 9), (9, 7), (1, 7)]
PINNED = (1, 7)
PI = Decimal("3.14159265358979323846264338327950288419716939937510")


def run(args, capsys):
    code = main(args)
    captured = capsys.readouterr()
    return code, captured.out, captured.err


@pytest.fixture(scope="module")
def certificate():
    return fm.design(fm.FormationUavUgvSpec())


def _records(certificate) -> dict:
    return {c["name"]: c for c in certificate.checks}


def _adjacency(edges=EDGES) -> np.ndarray:
    a = np.zeros((9, 9))
    for i, j in edges:
        a[i - 1, j - 1] = a[j - 1, i - 1] = 1.0
    return a


def _h(a: np.ndarray, pinned=PINNED) -> np.ndarray:
    b = np.array([1.0 if k + 1 in pinned else 0.0 for k in range(len(a))])
    return np.diag(a.sum(axis=1) + b) - a


# --- the spec and the examples -----------------------------------------------------------------------

def test_embedded_examples_are_section51_and_experiment2_in_full() -> None:
    config = tomllib.loads(example_text("formation-uav-ugv"))
    assert LiProblem.from_dict(config) == LI2025_PROBLEM
    spec = fm.FormationUavUgvSpec.from_dict(config)
    assert spec == fm.FormationUavUgvSpec() and spec.is_paper_problem and not spec.is_straight_line
    assert config == spec.to_dict()  # every section and every key written out, nothing left to a default
    assert config["simulation"] == {"t_end": 150.0, "dt": 0.005, "varpi": 0.5} and spec.simulation.steps == 30000
    assert example_text("formation-uav-ugv", "circle") == example_text("formation-uav-ugv")
    line = tomllib.loads(example_text("formation-uav-ugv", "straight-line"))
    assert LiProblem.from_dict(line) == LI2025_STRAIGHT_LINE and line["leader"]["turn_rate"] == 0.0
    line_spec = fm.FormationUavUgvSpec.from_dict(line)
    assert line == line_spec.to_dict() and line_spec.is_straight_line and not line_spec.is_paper_problem
    assert {k: v for k, v in line.items() if k != "leader"} == {k: v for k, v in config.items() if k != "leader"}


def test_spec_round_trip() -> None:
    config = {"ugv": {"K1": 6.0, "offsets": [[-5.0, -4.0], [5.0, -4.0], [0.0, 5.0]]}, "leader": {"speed": 0.8},
              "simulation": {"t_end": 90.0, "dt": 0.002, "varpi": 0.3}}
    spec = fm.FormationUavUgvSpec.from_dict(config)
    again = fm.FormationUavUgvSpec.from_dict(spec.to_dict())
    assert again == spec and again.to_dict() == spec.to_dict() and not spec.is_paper_problem
    assert spec.to_dict()["simulation"] == {"t_end": 90.0, "dt": 0.002, "varpi": 0.3} and spec.simulation.steps == 45000
    assert LiProblem.from_dict(spec.to_dict()) == spec.problem  # the problem reads and ignores simulation


@pytest.mark.parametrize(("simulation", "field"), [
    ({"dt": 0.0}, "simulation.dt"),
    ({"t_end": -1.0}, "simulation.t_end"),
    ({"dt": 0.007}, "simulation.dt"),
    ({"dt": 300.0}, "simulation.dt"),
    ({"varpi": 1.0}, "simulation.varpi"),
    ({"varpi": 0.0}, "simulation.varpi"),
    ({"steps": 10}, "simulation.steps"),
])
def test_simulation_table_is_validated(simulation, field) -> None:
    with pytest.raises(SpecError, match=field):
        fm.FormationUavUgvSpec.from_dict({"simulation": simulation})


def test_graph_errors_keep_their_class_and_name_the_section() -> None:
    a = _adjacency([e for e in EDGES if e != (1, 7)])
    with pytest.raises(GraphError, match="^graph: the follower graph is not connected"):
        fm.FormationUavUgvSpec.from_dict({"graph": {"adjacency": a.tolist()}})


# --- each condition's value for §5.1, against independent computations -----------------------------------

def test_condition_values_for_section51() -> None:
    a = fm.analyse(fm.FormationUavUgvSpec())
    values = {c.name: c.values for c in a.conditions}
    assert all(c.holds for c in a.conditions) and a.status == "certified" and len(a.conditions) == 8
    H = _h(_adjacency())
    assert np.array_equal(H, LI2025_PROBLEM.H)
    lam = np.linalg.eigvalsh(H)
    assert values["assumption2_graph"]["lambda_min_H"] == pytest.approx(lam[0], rel=1e-12)
    assert round(lam[0], 3) == 0.131 and round(lam[-1], 2) == 5.54  # the .md's "λ from 0.131 to 5.54"
    assert values["assumption2_graph"]["pinned_followers"] == [1, 7]
    # H_g = [[3, -1, -1], [-1, 2, -1], [-1, -1, 2]]: eigenvalues 2 − √3, 3, 2 + √3
    assert values["ugv_graph"]["lambda_min_H_ugv"] == pytest.approx(2 - math.sqrt(3), rel=1e-12)
    assert values["ugv_graph"]["pinned_ugvs"] == [7]
    assert values["assumption4_offsets"] == {"min_offset_distance": 8.0, "pair": [1, 2], "R_in": 3.0}  # |Δ1 − Δ2|
    assert values["rpf_radii"] == {"R_in": 3.0, "R_out": 6.0, "min_initial_distance": 4.0, "pair": [1, 2]}
    e = values["exponents"]
    assert (e["m"], e["lemma1_c"], e["mu1"], e["r0"], e["p2"]) == (2.0, 1.25, 1.5, 2.0, 1.1)
    assert e["mu2"] == pytest.approx(1.5 / 3.8, rel=1e-15) and e["q2"] == pytest.approx(1 / 3, rel=1e-15)
    # Table 3 is not the text's "odd integers with m > n": n1 = 14 is even, m2 = 1.5 < n2 = 3.8
    assert e["mu1 as m1/n1"] == {"m": 21.0, "n": 14.0, "odd_integers": False, "m_greater_than_n": True}
    assert e["mu2 as m2/n2"] == {"m": 1.5, "n": 3.8, "odd_integers": False, "m_greater_than_n": False}
    gains = values["gains_positive"]
    assert gains["uav.C"] == [3.0, 2.0, 2.2] and gains["ugv.K1"] == 8.0 and gains["ugv.saturation"] == 5.0
    assert len(gains) == 18
    assert values["assumption1_bounds"]["u_b"] == pytest.approx(0.5 * 0.02, rel=1e-15)
    assert values["assumption1_bounds"]["sigma"] == pytest.approx(0.02 * math.sqrt(2), rel=1e-15)
    leader = values["assumption3_leader"]
    assert leader["position_bounded"] and leader["radius"] == pytest.approx(25.0) and leader["acceleration"] == 0.01


def test_straight_line_leader_is_unbounded_but_certified() -> None:
    a = fm.analyse(fm.FormationUavUgvSpec(LI2025_STRAIGHT_LINE))
    values = {c.name: c.values for c in a.conditions}
    assert a.certified and values["assumption1_bounds"]["u_b"] == 0.0
    assert values["assumption3_leader"]["position_bounded"] is False and values["assumption3_leader"]["radius"] is None


def _exact_bound(C: float, D: float, m: float) -> Decimal:
    getcontext().prec = 40
    return PI * Decimal(m) / (2 * (Decimal(C) * Decimal(D)).sqrt())


def test_estimator_bounds_against_decimal_arithmetic(certificate) -> None:
    bounds = certificate.bounds
    assert bounds == {"estimator_time_x": 2.5651, "estimator_time_y": 3.1416, "estimator_time_theta": 1.93352,
                      "estimator_time": 3.1416}
    cited = next(a for a in certificate.assumptions if a["name"] == "estimator bound from a cited lemma")
    assert "Lemma 1" in cited["statement"] and "does not re-derive" in cited["statement"]
    record = _records(certificate)["estimator.settling_times"]["value"]
    assert record["proved"] is True and record["m"] == 2.0
    for name, C, D in (("x", 3.0, 0.5), ("y", 2.0, 0.5), ("theta", 2.2, 1.2)):
        exact = _exact_bound(C, D, 2.0)
        stated = Decimal(Fraction(bounds[f"estimator_time_{name}"]).numerator) / Fraction(
            bounds[f"estimator_time_{name}"]).denominator
        assert exact <= stated <= exact * Decimal("1.00001")  # above the real bound, by < 1e-5
        assert record["coordinates"][name]["T"] == pytest.approx(float(exact), rel=1e-15)
        assert record["coordinates"][name]["c"] == 1.25
    assert record["T_s"] == pytest.approx(math.pi, rel=1e-15) and record["T_s_stated"] == bounds["estimator_time"]


def test_theorem3_record_against_a_hand_computation(certificate) -> None:
    alpha = 2.0 * 6 ** ((1 - 1.1) / 2) * 2 ** ((1.1 + 1) / 2)  # α2 (2n)^((1−p2)/2) 2^((p2+1)/2), n = 3 UGVs
    beta = 1.0 * 2 ** ((1 / 3 + 1) / 2)                          # β2 2^((q2+1)/2)
    ours = 1 / (alpha * 0.5 * (1.05 - 1)) + 1 / (beta * 0.5 * (1 - 2 / 3))  # Lemma 3, exponents (p2+1)/2, (q2+1)/2
    printed = 1 / (alpha * 0.5 * (1.1 - 1)) + 1 / (beta * 0.5 * (1 - 1 / 3))
    record = _records(certificate)["theorem3.t_max_unproved"]
    value = record["value"]
    assert record["verdict"] == "INFO" and value["proved"] is False and value["residual"] is None
    assert value["alpha"] == pytest.approx(alpha, rel=1e-14) and value["beta"] == pytest.approx(beta, rel=1e-14)
    assert value["t_max_unproved"] == pytest.approx(ours, rel=1e-13) and round(ours, 3) == 14.344
    assert value["t_printed_formula"] == pytest.approx(printed, rel=1e-13) and ours == pytest.approx(2 * printed)
    assert (value["lemma3_p"], value["n_components"], value["varpi"]) == (1.05, 6, 0.5)
    assert [r[:3] for r in value["reasons"]] == ["(a)", "(b)", "(c)", "(d)", "(e)"]
    assert "K1 μ_g τ_i ϕ̂_i²" in value["reasons"][0] and "factor 2" in value["reasons"][1]
    assert "|ς̃_i| ≤ η_i" in value["reasons"][2] and "implicit" in value["reasons"][3]
    statement = next(a for a in certificate.assumptions if a["name"] == "ugv formation time not proved")["statement"]
    assert all(tag in statement for tag in ("(a)", "(b)", "(c)", "(d)", "(e)"))
    assert "14.344" not in json.dumps(certificate.bounds) and certificate.decision == {}
    estimate = certificate.estimates["ugv_formation_time"]
    assert estimate["value"] == value["t_max_unproved"] and all(tag in estimate["reason"] for tag in (
        "(a)", "(b)", "(c)", "(d)", "(e)", "7.17222 s"))


def test_varpi_changes_only_the_unproved_number() -> None:
    a = fm.analyse(fm.FormationUavUgvSpec.from_dict({"simulation": {"varpi": 0.25}}))
    assert a.theorem3["t_max_unproved"] == pytest.approx(2 * 14.3444362, rel=1e-8)
    assert a.bounds == fm.analyse(fm.FormationUavUgvSpec()).bounds


def test_uav_and_collision_records(certificate) -> None:
    records = _records(certificate)
    uav = records["uav.tracking_time"]["value"]
    assert uav["tracking_time"] is None and uav["proved"] is False and "LaSalle" in uav["reason"]
    collision = records["collision.min_distance"]["value"]
    assert collision["min_distance_guarantee"] is None and collision["proved"] is False
    assert (collision["R_in"], collision["R_out"], collision["min_offset_distance"]) == (3.0, 6.0, 8.0)
    # not proved: estimates, never bounds (nor nulls in bounds)
    assert certificate.estimates["uav_tracking_time"]["value"] is None
    assert "LaSalle" in certificate.estimates["uav_tracking_time"]["reason"]
    assert certificate.estimates["min_distance_guarantee"]["value"] == collision["R_in"]
    assert "not proved" in certificate.estimates["min_distance_guarantee"]["reason"]
    assert "g_i stays finite" in collision["reason"]
    names = {a["name"] for a in certificate.assumptions}
    assert {"estimator solved jointly", "uav tracking not proved", "ugv formation time not proved",
            "collision avoidance not proved", "odd-integer exponents", "our constants", "graph and leader"} <= names


def test_certificate_problem_rebuilds_the_problem(certificate) -> None:
    assert LiProblem.from_dict(certificate.problem) == LI2025_PROBLEM
    assert certificate.problem["simulation"] == {"t_end": 150.0, "dt": 0.005, "varpi": 0.5}
    assert get_design("formation-uav-ugv").scenario == "sims.li2025_certificate"
    assert certificate.gains["ugv"]["h_a"] == pytest.approx((2 - 1.5 / 3.8) * 0.1 ** (1.5 / 3.8 - 1), rel=1e-14)
    assert {k: v for k, v in certificate.gains["uav"].items()} == LI2025_PROBLEM.uav.to_dict()


def test_not_certified_outcome_reports_every_failure() -> None:
    analysis = fm.analyse(fm.FormationUavUgvSpec())
    failing = dataclasses.replace(analysis, conditions=analysis.conditions[:1] + (
        fm.Condition("assumption4_offsets", "min_ij ‖Δ_i − Δ_j‖ > R_in", {"min_offset_distance": 2.0}, False, "s"),))
    error = fm.NotCertifiedError(failing)
    assert str(error) == "condition assumption4_offsets fails: min_ij ‖Δ_i − Δ_j‖ > R_in (min_offset_distance = 2)"
    payload = fm.Outcome(failing, None).payload()
    assert payload["status"] == "not-certified" and not any(payload["proved"].values())
    assert "NOT certified" in fm.Outcome(failing, None).text()


# --- verification ---------------------------------------------------------------------------------------

def test_fresh_certificate_verifies(certificate, tmp_path, capsys) -> None:
    rebuilt = get_design("formation-uav-ugv").rebuild(certificate)
    assert rebuilt.conditions.conditions == () and all(c.holds for c in rebuilt.claims)
    names = {c.name for c in rebuilt.claims}
    assert {"problem", "assumptions", "gains.ugv.K1", "gains.uav.C", "gains.ugv.h_b", "bounds.estimator_time",
            "estimates.ugv_formation_time", "estimates.uav_tracking_time", "estimates.min_distance_guarantee",
            "checks.theorem3.t_max_unproved", "checks.li2025.assumption2_graph", "checks.estimator.settling_times",
            "certified"} <= names
    path = write_certificate(certificate, tmp_path / "c.json")
    code, out, _ = run(["verify", str(path)], capsys)
    assert code == 0 and out.startswith("VERIFIED")


def _edit(certificate, field, edit):
    content = certificate.to_dict()[field]
    edit(content)
    return certificate.replace(**{field: content})


def _check(name):
    return lambda cs: next(c for c in cs if c["name"] == name)


def _theorem3(cs):
    return _check("theorem3.t_max_unproved")(cs)["value"]


@pytest.mark.parametrize(("field", "edit", "named"), [
    ("bounds", lambda b: b.update(estimator_time=3.0), "bounds.estimator_time"),
    ("bounds", lambda b: b.update(estimator_time_x=2.5), "bounds.estimator_time_x"),
    ("bounds", lambda b: b.update(ugv_formation_time=14.344), "bounds.ugv_formation_time"),
    ("bounds", lambda b: b.update(min_distance_guarantee=3.0), "bounds.min_distance_guarantee"),
    ("bounds", lambda b: b.update(uav_tracking_time=10.0), "bounds.uav_tracking_time"),
    ("bounds", lambda b: b.update(settling_time=10.0), "bounds.settling_time"),
    ("estimates", lambda e: e["ugv_formation_time"].update(value=7.0), "estimates.ugv_formation_time"),
    ("estimates", lambda e: e["uav_tracking_time"].update(value=10.0), "estimates.uav_tracking_time"),
    ("estimates", lambda e: e["min_distance_guarantee"].update(reason="proved"), "estimates.min_distance_guarantee"),
    ("estimates", lambda e: e.pop("ugv_formation_time"), "estimates.ugv_formation_time"),
    ("checks", lambda cs: _check("li2025.assumption2_graph")(cs)["value"]["values"].update(lambda_min_H=0.2),
     "checks.li2025.assumption2_graph"),
    ("checks", lambda cs: _check("li2025.assumption4_offsets")(cs)["value"]["values"].update(min_offset_distance=9.0),
     "checks.li2025.assumption4_offsets"),
    ("checks", lambda cs: _check("li2025.gains_positive")(cs).update(verdict="FAIL"), "checks.li2025.gains_positive"),
    ("checks", lambda cs: _theorem3(cs).update(t_max_unproved=7.0), "checks.theorem3.t_max_unproved"),
    ("checks", lambda cs: _theorem3(cs).update(proved=True), "checks.theorem3.t_max_unproved"),
    ("checks", lambda cs: _theorem3(cs)["reasons"].pop(0), "checks.theorem3.t_max_unproved"),
    ("checks", lambda cs: _check("estimator.settling_times")(cs)["value"].update(T_s=3.0),
     "checks.estimator.settling_times"),
    ("checks", lambda cs: cs.remove(_check("collision.min_distance")(cs)), "checks.collision.min_distance"),
    ("checks", lambda cs: cs.append({"name": "li2025.extra", "verdict": "PASS"}), "checks.li2025.extra"),
    ("gains", lambda g: g["ugv"].update(K1=9.0), "gains.ugv.K1"),
    ("gains", lambda g: g["uav"]["C"].__setitem__(1, 2.5), "gains.uav.C"),
    ("gains", lambda g: g["ugv"].update(h_a=6.0), "gains.ugv.h_a"),
    ("problem", lambda p: p["uav"].update(C=[3.0, 2.5, 2.2]), "bounds.estimator_time_y"),
    ("problem", lambda p: p["ugv"].update(alpha2=3.0), "checks.theorem3.t_max_unproved"),
    ("problem", lambda p: p["simulation"].update(varpi=0.4), "checks.theorem3.t_max_unproved"),
    ("problem", lambda p: p["ugv"].update(R_in=7.0), "ugv.R_in"),
])
def test_tampering_is_refuted(certificate, field, edit, named) -> None:
    report = verify(_edit(certificate, field, edit))
    assert report.verdict.value == "REFUTED" and named in report.message, report.message


def test_tampered_files_fail_design_gains_verify(certificate, tmp_path, capsys) -> None:
    tampered = _edit(certificate, "bounds", lambda b: b.update(estimator_time=1.0))
    path = write_certificate(tampered, tmp_path / "c.json")
    code, out, _ = run(["verify", str(path)], capsys)
    assert code == 1 and out.startswith("REFUTED") and "bounds.estimator_time" in out
    content = certificate.to_dict()
    content["gains"]["ugv"]["K1"] = 9.0  # digest left as it was
    path.write_text(json.dumps(content), encoding="utf-8")
    code, out, _ = run(["verify", str(path)], capsys)
    assert code == 1 and out.startswith("REFUTED: digest")


# --- the CLI --------------------------------------------------------------------------------------------

def test_default_run_writes_a_verified_certificate(tmp_path, capsys, monkeypatch) -> None:
    monkeypatch.chdir(tmp_path)
    code, out, _ = run(["formation-uav-ugv"], capsys)
    assert code == 0 and out.startswith("certified: formation-uav-ugv.cert.json")
    assert "lambda_min_H = 0.130568" in out and "3.1416 s  proved" in out
    assert "estimates (NOT guarantees)" in out and "ugv_formation_time     14.3444 s  Theorem 3's time" in out
    assert "printed formula 7.17222 s" in out
    assert "(a) ζ of (63)" in out and "Theorem 2 is asymptotic" in out
    code, out, _ = run(["verify", "formation-uav-ugv.cert.json", "--json"], capsys)
    assert code == 0 and json.loads(out)["verdict"] == "VERIFIED"


def test_json_output(tmp_path, capsys) -> None:
    cert = tmp_path / "a.json"
    code, out, _ = run(["formation-uav-ugv", "--out", str(cert), "--json"], capsys)
    assert code == 0
    payload = json.loads(out)
    assert payload["status"] == "certified" and payload["certificate"] == str(cert) and payload["paper_problem"]
    assert payload["bounds"] == read_certificate(cert).bounds and payload["digest"] == read_certificate(cert).digest
    assert payload["proved"] == {"estimator_time_x": True, "estimator_time_y": True, "estimator_time_theta": True,
                                 "estimator_time": True}
    assert payload["estimates"] == read_certificate(cert).estimates
    assert payload["theorem3_unproved"]["proved"] is False and payload["simulation"]["steps"] == 30000
    assert {c["name"]: c["verdict"] for c in payload["conditions"]}["assumption4_offsets"] == "holds"


def test_example_straight_line(tmp_path, capsys) -> None:
    cert = tmp_path / "s.json"
    code, out, _ = run(["formation-uav-ugv", "--example", "straight-line", "--out", str(cert), "--json"], capsys)
    payload = json.loads(out)
    assert code == 0 and payload["straight_line"] and not payload["paper_problem"]
    assert LiProblem.from_dict(read_certificate(cert).problem) == LI2025_STRAIGHT_LINE
    assert verify(read_certificate(cert)).verified
    config = tmp_path / "c.toml"
    config.write_text("[leader]\nspeed = 0.4\n")
    code, _, err = run(["formation-uav-ugv", "--example", "circle", "--config", str(config)], capsys)
    assert code == 2 and "--config and --example" in err


def test_solver_is_refused(tmp_path, capsys) -> None:
    cert = tmp_path / "a.json"
    code, _, err = run(["formation-uav-ugv", "--solver", "clarabel", "--out", str(cert)], capsys)
    assert code == 2 and "--solver" in err and not cert.exists()
    with pytest.raises(SpecError, match="--solver"):
        fm.design(fm.FormationUavUgvSpec(), solver="clarabel")


def _graph_toml(edges, pinning) -> str:
    return f"[graph]\nadjacency = {_adjacency(edges).tolist()}\npinning = {list(pinning)}\n"


_DISCONNECTED = _graph_toml([e for e in EDGES if e != (1, 7)], [1.0, 0, 0, 0, 0, 0, 1.0, 0, 0])


@pytest.mark.parametrize(("toml", "field", "value"), [
    ("[ugv]\nR_in = 6.0\n", "ugv.R_in", "expected R_in < R_out = 6, got 6"),
    ("[ugv]\nR_in = 7.5\n", "ugv.R_in", "got 7.5"),
    ("[ugv]\noffsets = [[-1.0, 0.0], [1.0, 0.0], [0.0, 4.0]]\n", "ugv.offsets", "‖Δ_1 − Δ_2‖ > R_in = 3"),
    ("[ugv]\np2 = 1.0\n", "ugv.p2", "expected p2 > 1 (li2025 (49)), got 1"),
    ("[ugv]\np2 = 0.5\n", "ugv.p2", "got 0.5"),
    ("[ugv]\nq2 = 1.0\n", "ugv.q2", "expected a finite number in (0, 1), got 1.0"),
    ("[ugv]\nq2 = 0.0\n", "ugv.q2", "got 0.0"),
    ("[ugv]\nq2 = -0.5\n", "ugv.q2", "got -0.5"),
    (_DISCONNECTED, "graph: the follower graph is not connected", "Assumption 2"),
    (_graph_toml(EDGES, [0.0] * 9), "graph: follower 1", "not reachable"),
    (_graph_toml(EDGES, [1.0] + [0.0] * 8), "graph: no UGV is pinned", "singular"),
    ("[initial]\nugv_positions = [[0.0, 1.0], [0.0, 9.0], [2.0, 1.0]]\n", "initial.ugv_positions", "got 2"),
    ("[uav]\nm = 0.5\n", "uav.m", "got 0.5"),
    ("[uav]\nC = [3.0, 0.0, 2.2]\n", "uav.C[1]", "got 0.0"),
    ("[simulation]\ndt = 0.007\n", "simulation.dt", "got dt = 0.007"),
    ("[simulation]\nvarpi = 1.5\n", "simulation.varpi", "got 1.5"),
    ("[plant]\nmass = 1.0\n", "plant", "unknown key"),
])
def test_bad_input_exits_2_naming_the_field_and_value(tmp_path, capsys, toml, field, value) -> None:
    config, cert = tmp_path / "c.toml", tmp_path / "c.json"
    config.write_text(toml)
    code, out, err = run(["formation-uav-ugv", "--config", str(config), "--out", str(cert)], capsys)
    assert code == 2 and field in err and value in err, err
    assert not cert.exists() and not list(tmp_path.glob("*.json")) and out == ""


def test_list_and_example(capsys) -> None:
    code, out, _ = run(["list"], capsys)
    assert code == 0 and "formation-uav-ugv" in out
    code, out, _ = run(["example", "formation-uav-ugv"], capsys)
    assert code == 0 and out == example_text("formation-uav-ugv") and "[simulation]" in out
