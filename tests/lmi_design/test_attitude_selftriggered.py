"""The attitude-selftriggered design (wu2025): spec, conditions, numbers, certificate, verification, CLI.

Independent references, built in this file: L + B of §4's graph from its edge list (signed Laplacian,
degrees Σ|a_is| + |ı_i|); the leader's margin from §4's printed bounds and trajectory on a plain grid;
ı from the bounds at t = 0 and the printed initial angles; Q1, Q2 and Lemma 1's t_max written out
from wu2025 (48) with Λ = I, q = 0.5 (docs/reconstruction/wu2025.md).
"""

import json
import math
import tomllib
from fractions import Fraction

import numpy as np
import pytest

from lmi_design.certificate import read_certificate, write_certificate
from lmi_design.cli import main
from lmi_design.designs import attitude_selftriggered as at
from lmi_design.registry import example_text, get_design
from lmi_design.verify import verify
from stability.errors import DimensionError, GraphError, SpecError
from stability.wu2025_problem import WU2025_PROBLEM, AttitudeProblem

PI = math.pi
C, C_BAR = 997 / 1001, 1057 / 1001
# §4's graph as chosen (stability.wu2025_example): receiver ← sender, weight; the leader's links ı_i
EDGES = {(2, 1): -1.0, (3, 1): 1.0, (4, 2): 1.0, (3, 4): -1.0, (4, 3): -1.0}
PINNING = (1.0, -1.0, 0.0, 0.0)


def run(args, capsys):
    code = main(args)
    captured = capsys.readouterr()
    return code, captured.out, captured.err


@pytest.fixture(scope="module")
def certificate():
    return at.design(at.AttitudeSelftriggeredSpec())


def _records(certificate) -> dict:
    return {c["name"]: c for c in certificate.checks}


# --- the spec and the example ------------------------------------------------------------------------

def test_embedded_example_is_section4_in_full() -> None:
    config = tomllib.loads(example_text("attitude-selftriggered"))
    assert AttitudeProblem.from_dict(config) == WU2025_PROBLEM
    spec = at.AttitudeSelftriggeredSpec.from_dict(config)
    assert spec == at.AttitudeSelftriggeredSpec() and spec.is_paper_problem
    assert config == spec.to_dict()  # every section and every key written out, nothing left to a default
    assert config["simulation"] == {"t_end": 20.0, "dt": 0.001} and spec.simulation.steps == 20000


def test_spec_round_trip() -> None:
    config = {"gains": {"G": 4.0, "saturation": 30.0}, "initial": {"rates": [[0.1, 0.0, 0.0]] * 4},
              "simulation": {"t_end": 6.0, "dt": 0.002}}
    spec = at.AttitudeSelftriggeredSpec.from_dict(config)
    again = at.AttitudeSelftriggeredSpec.from_dict(spec.to_dict())
    assert again == spec and again.to_dict() == spec.to_dict() and not spec.is_paper_problem
    assert spec.to_dict()["simulation"] == {"t_end": 6.0, "dt": 0.002} and spec.simulation.steps == 3000
    assert AttitudeProblem.from_dict(spec.to_dict()) == spec.problem  # the problem ignores simulation


@pytest.mark.parametrize(("simulation", "error", "field"), [
    ({"dt": 0.0}, SpecError, "simulation.dt"),
    ({"t_end": -1.0}, SpecError, "simulation.t_end"),
    ({"dt": 0.003}, SpecError, "simulation.dt"),
    ({"dt": 30.0}, SpecError, "simulation.dt"),
    ({"steps": 10}, SpecError, "simulation.steps"),
])
def test_simulation_table_is_validated(simulation, error, field) -> None:
    with pytest.raises(error, match=field):
        at.AttitudeSelftriggeredSpec.from_dict({"simulation": simulation})


def test_graph_errors_keep_their_class_and_name_the_follower() -> None:
    with pytest.raises(GraphError, match="graph: follower 4 is not reachable"):
        at.AttitudeSelftriggeredSpec.from_dict({"graph": {"adjacency": [[0, 0, 0, 0], [-1, 0, 0, 0], [1, 0, 0, -1],
                                                                         [0, 0, 0, 0]], "pinning": list(PINNING)}})
    with pytest.raises(DimensionError, match="graph.adjacency"):
        at.AttitudeSelftriggeredSpec.from_dict({"graph": {"adjacency": [[0.0] * 3] * 3, "pinning": list(PINNING)}})


# --- each condition's value for §4, against independent computations ------------------------------------

def _laplacian_plus_pinning() -> np.ndarray:
    m = np.zeros((4, 4))
    for (i, s), w in EDGES.items():
        m[i - 1, s - 1] = -w
    for i in range(4):
        m[i, i] = sum(abs(w) for (r, _), w in EDGES.items() if r == i + 1) + abs(PINNING[i])
    return m


def _leader_margin(t: np.ndarray) -> float:
    leader = (0.4 * np.sin(2 * t), 0.6 * np.cos(2 * t), 0.4 * np.cos(1.5 * t))
    lower = (-(1.7 - 0.3 * np.cos(PI * t / 3)), -(2.1 - 0.3 * np.cos(PI * t / 3)), -(2 - 0.2 * np.sin(PI * t / 2)))
    upper = (2.3 + 0.5 * np.sin(PI * t), 2.1 + 0.2 * np.sin(PI * t), 2 + 0.2 * np.sin(PI * t))
    return min(float(np.min(np.minimum(u - y, y - lo))) for y, lo, u in zip(leader, lower, upper))


def test_condition_values_for_section4() -> None:
    a = at.analyse(at.AttitudeSelftriggeredSpec())
    values = {c.name: c.values for c in a.conditions}
    assert all(c.holds for c in a.conditions) and a.status == "certified" and len(a.conditions) == 9
    sigma = float(np.linalg.svd(_laplacian_plus_pinning(), compute_uv=False)[-1])
    assert values["assumption1_graph"]["sigma_min"] == pytest.approx(sigma, rel=1e-12)
    assert round(sigma, 6) == 0.564041 and values["assumption1_graph"]["followers_reached"] == 4
    assert values["structural_balance"]["tau"] == [1.0, -1.0, 1.0, -1.0]
    leader = values["assumption2_leader"]
    assert leader["margin"] == pytest.approx(_leader_margin(np.linspace(0.0, 20.0, 20_001)), rel=1e-9)
    assert leader["grid_step"] == pytest.approx(1e-3) and leader["t_end"] == 20.0
    # min u − max y0 and min y0 − max ℓ per axis, from the extremes of the printed sinusoids
    guaranteed = min(1.8 - 0.4, -0.4 + 1.4, 1.9 - 0.6, -0.6 + 1.8, 1.8 - 0.4, -0.4 + 1.8)
    assert leader["guaranteed"] == pytest.approx(guaranteed, abs=1e-12) and guaranteed == pytest.approx(1.0)
    assert values["exponents"]["2c-1 as p/r"] == "993/1001" and values["exponents"]["2c_bar-1 as p/r"] == "159/143"
    assert values["iota_limit"]["max_ratio"] == pytest.approx(0.5, rel=1e-12)
    assert values["iota_limit"]["max_ratio"] < 1
    assert values["iota_limit"]["iota_min"] == pytest.approx(0.5 * 1.4 / 3.0)  # φ_2(0) = 3 against C̲(0) = 1.4
    assert (values["trigger_G"]["G"], values["trigger_G"]["g + g_bar"]) == (3.0, 0.6)
    assert values["saturation"]["saturation"] == 50.0


def test_iota_per_state_from_the_bounds_at_zero(certificate) -> None:
    lower0, upper0 = ((1.4, 1.8, 2.0), (3.8, 6.0, 5.8)), ((2.3, 2.1, 2.0), (5.0, 7.0, 7.0))
    angles = ((1.8, 2.2, 2.1), (3.0, 2.2, 1.6), (1.1, 0.5, 2.4), (1.5, 2.0, 2.2))
    expected = [[[0.5 * min(1.0, lower0[0][k] / x, upper0[0][k] / x) for k, x in enumerate(row)], [0.5, 0.5, 0.5]]
                for row in angles]  # the rates start at 0: limit 1
    assert np.allclose(certificate.gains["iota"], expected, rtol=1e-12, atol=0)
    assert np.array(certificate.gains["iota"]).shape == (4, 2, 3)
    assert {k: v for k, v in certificate.gains.items() if k != "iota"} == WU2025_PROBLEM.gains.to_dict()


def test_lemma1_record_against_a_hand_computation(certificate) -> None:
    n, q, d, lam = 4, 0.5, 0.2, 1.0
    q1 = min(2 ** C * 9.0, 2 ** C * 9.0, d * lam / 2, 0.02)
    q2 = (15 * n) ** (1 - C_BAR) * min(2 ** C_BAR * 9.0, 2 ** C_BAR * 9.0, d * lam / 2,
                                       2 ** C_BAR * 0.02 * (2 * C_BAR - 1) / (2 * C_BAR))
    t_max = 1 / (q1 * q * (1 - C)) + 1 / (q2 * q * (C_BAR - 1))
    record = _records(certificate)["lemma1.t_max_unproved"]
    value = record["value"]
    assert record["verdict"] == "INFO" and value["proved"] is False
    assert q1 == 0.02 and value["Q1"] == pytest.approx(q1, rel=1e-12) and value["Q2"] == pytest.approx(q2, rel=1e-12)
    assert value["t_max_lemma1_unproved"] == pytest.approx(t_max, rel=1e-12) and round(t_max, 1) == 27078.3
    assert min(value["Q1_terms"].values()) == value["Q1"] and len(value["Q2_terms"]) == 4
    assert (value["q"], value["c"], value["c_bar"]) == (q, C, C_BAR)
    assert len(value["reasons"]) == 4 and [r[:3] for r in value["reasons"]] == ["(a)", "(b)", "(c)", "(d)"]
    assert "k_i·˘_iα" in value["reasons"][0] and "(37)" in value["reasons"][1] and "Λ" in value["reasons"][2]


def test_bounds_state_only_the_trigger_interval(certificate, tmp_path) -> None:
    content = json.loads(write_certificate(certificate, tmp_path / "c.json").read_text())
    bounds, estimates = content["bounds"], content["estimates"]
    assert bounds == {"trigger_interval_max": 0.0600001}
    # what is not proved is an estimate with its reason, never a bound (nor a null in bounds)
    assert set(estimates) == {"t_max", "trigger_interval_min", "constraints_from"}
    assert estimates["t_max"]["value"] == _records(certificate)["lemma1.t_max_unproved"]["value"][
        "t_max_lemma1_unproved"] and all(tag in estimates["t_max"]["reason"] for tag in ("(a)", "(b)", "(c)", "(d)"))
    assert estimates["trigger_interval_min"]["value"] is None and "sup|d eps*/dt|" in estimates[
        "trigger_interval_min"]["reason"]
    assert estimates["constraints_from"]["value"] == WU2025_PROBLEM.gains.T_star == 3.0
    exact = (Fraction(0.1) + Fraction(0.5)) / Fraction(10.0)  # (g + ḡ)/Ϝ of the stored doubles
    assert Fraction(bounds["trigger_interval_max"]) >= exact and bounds["trigger_interval_max"] - 0.06 <= 1e-6
    trigger = _records(certificate)["self_trigger.interval"]["value"]
    assert trigger["lower_formula"] == "(g_bar - g)/max{Fv, sup|d eps*/dt|}" and trigger["sup_rate_known"] is False
    assert trigger["lower_if_rate_at_most_Fv"] == pytest.approx(0.4 / 10)
    names = {a["name"] for a in certificate.assumptions}
    assert {"t_max not proved", "constraints not proved", "our constants", "graph", "leader inside its bounds",
            "self-triggered interval"} <= names
    statement = next(a for a in certificate.assumptions if a["name"] == "t_max not proved")["statement"]
    assert all(tag in statement for tag in ("(a)", "(b)", "(c)", "(d)"))
    assert "27078" not in json.dumps(bounds) and certificate.decision == {}


def test_certificate_problem_rebuilds_the_problem(certificate) -> None:
    assert AttitudeProblem.from_dict(certificate.problem) == WU2025_PROBLEM
    assert certificate.problem["simulation"] == {"t_end": 20.0, "dt": 0.001}
    assert get_design("attitude-selftriggered").scenario == "sims.wu2025_certificate"


# --- verification ---------------------------------------------------------------------------------------

def test_fresh_certificate_verifies(certificate, tmp_path, capsys) -> None:
    rebuilt = get_design("attitude-selftriggered").rebuild(certificate)
    assert rebuilt.conditions.conditions == () and all(c.holds for c in rebuilt.claims)
    names = {c.name for c in rebuilt.claims}
    assert {"problem", "assumptions", "gains.iota", "gains.c", "bounds.trigger_interval_max", "estimates.t_max",
            "estimates.trigger_interval_min", "estimates.constraints_from", "checks.lemma1.t_max_unproved",
            "checks.wu2025.assumption1_graph", "checks.wu2025.assumption2_leader", "certified"} <= names
    path = write_certificate(certificate, tmp_path / "c.json")
    code, out, _ = run(["verify", str(path)], capsys)
    assert code == 0 and out.startswith("VERIFIED")


def _edit(certificate, field, edit):
    content = certificate.to_dict()[field]
    edit(content)
    return certificate.replace(**{field: content})


def _check(name):
    return lambda cs: next(c for c in cs if c["name"] == name)


@pytest.mark.parametrize(("field", "edit", "named"), [
    ("checks", lambda cs: _check("lemma1.t_max_unproved")(cs)["value"].update(Q1=0.03), "checks.lemma1.t_max_unproved"),
    ("checks", lambda cs: _check("lemma1.t_max_unproved")(cs)["value"].update(t_max_lemma1_unproved=2000.0),
     "checks.lemma1.t_max_unproved"),
    ("checks", lambda cs: _check("lemma1.t_max_unproved")(cs)["value"].update(proved=True), "checks.lemma1"),
    ("checks", lambda cs: _check("lemma1.t_max_unproved")(cs)["value"]["reasons"].pop(0), "checks.lemma1"),
    ("checks", lambda cs: _check("wu2025.assumption1_graph")(cs)["value"]["values"].update(sigma_min=0.6),
     "checks.wu2025.assumption1_graph"),
    ("checks", lambda cs: _check("wu2025.assumption2_leader")(cs)["value"]["values"].update(margin=1.2),
     "checks.wu2025.assumption2_leader"),
    ("checks", lambda cs: _check("wu2025.saturation")(cs).update(verdict="FAIL"), "checks.wu2025.saturation"),
    ("checks", lambda cs: cs.remove(_check("self_trigger.interval")(cs)), "checks.self_trigger.interval"),
    ("checks", lambda cs: cs.append({"name": "wu2025.extra", "verdict": "PASS"}), "checks.wu2025.extra"),
    ("bounds", lambda b: b.update(trigger_interval_max=0.05), "bounds.trigger_interval_max"),
    ("bounds", lambda b: b.update(t_max=27078.3), "bounds.t_max"),
    ("bounds", lambda b: b.update(trigger_interval_min=0.04), "bounds.trigger_interval_min"),
    ("bounds", lambda b: b.update(settling_time=10.0), "bounds.settling_time"),
    ("estimates", lambda e: e["t_max"].update(value=2000.0), "estimates.t_max"),
    ("estimates", lambda e: e["trigger_interval_min"].update(value=0.04), "estimates.trigger_interval_min"),
    ("estimates", lambda e: e["constraints_from"].update(reason="proved"), "estimates.constraints_from"),
    ("estimates", lambda e: e.pop("t_max"), "estimates.t_max"),
    ("gains", lambda g: g.update(b1=8.0), "gains.b1"),
    ("gains", lambda g: g["iota"][1][0].__setitem__(0, 0.3), "gains.iota"),
    ("problem", lambda p: p["gains"].update(d21=0.03), "gains.d21"),
    ("problem", lambda p: p["bounds"]["angle_lower"][0].update(constant=-1.8), "gains.iota"),
    ("problem", lambda p: p["simulation"].update(t_end=10.0), "checks.wu2025.assumption2_leader"),
])
def test_tampering_is_refuted(certificate, field, edit, named) -> None:
    report = verify(_edit(certificate, field, edit))
    assert report.verdict.value == "REFUTED" and named in report.message, report.message


def test_tampered_files_fail_design_gains_verify(certificate, tmp_path, capsys) -> None:
    tampered = _edit(certificate, "checks", lambda cs: _check("lemma1.t_max_unproved")(cs)["value"].update(Q1=0.1))
    path = write_certificate(tampered, tmp_path / "c.json")
    code, out, _ = run(["verify", str(path)], capsys)
    assert code == 1 and out.startswith("REFUTED") and "checks.lemma1.t_max_unproved" in out
    content = certificate.to_dict()
    content["gains"]["G"] = 4.0  # digest left as it was
    path.write_text(json.dumps(content), encoding="utf-8")
    code, out, _ = run(["verify", str(path)], capsys)
    assert code == 1 and out.startswith("REFUTED: digest")
    broken = _edit(certificate, "problem", lambda p: p["gains"].update(c=1.5))
    report = verify(broken)
    assert report.verdict.value == "REFUTED" and "gains.c" in report.message


# --- the CLI --------------------------------------------------------------------------------------------

def test_default_run_writes_a_verified_certificate(tmp_path, capsys, monkeypatch) -> None:
    monkeypatch.chdir(tmp_path)
    code, out, _ = run(["attitude-selftriggered"], capsys)
    assert code == 0 and out.startswith("certified: attitude-selftriggered.cert.json")
    assert "sigma_min = 0.564041" in out and "estimates (NOT guarantees)" in out
    assert "t_max                   27078.3 s  Lemma 1's number" in out
    assert "(a) wu2025's Step 1" in out and "0.0600001 s" in out
    code, out, _ = run(["verify", "attitude-selftriggered.cert.json", "--json"], capsys)
    assert code == 0 and json.loads(out)["verdict"] == "VERIFIED"


def test_json_output(tmp_path, capsys) -> None:
    cert = tmp_path / "a.json"
    code, out, _ = run(["attitude-selftriggered", "--out", str(cert), "--json"], capsys)
    assert code == 0
    payload = json.loads(out)
    assert payload["status"] == "certified" and payload["certificate"] == str(cert) and payload["paper_problem"]
    assert payload["bounds"] == read_certificate(cert).bounds and payload["digest"] == read_certificate(cert).digest
    assert payload["proved"] == {"trigger_interval_max": True}
    assert payload["estimates"] == read_certificate(cert).estimates and payload["estimates"]["t_max"]["value"] > 2.7e4
    assert payload["t_max_lemma1_unproved"]["proved"] is False and payload["simulation"]["steps"] == 20000
    assert {c["name"]: c["verdict"] for c in payload["conditions"]}["assumption1_graph"] == "holds"


def test_solver_is_refused(tmp_path, capsys) -> None:
    cert = tmp_path / "a.json"
    code, _, err = run(["attitude-selftriggered", "--solver", "clarabel", "--out", str(cert)], capsys)
    assert code == 2 and "--solver" in err and not cert.exists()
    with pytest.raises(SpecError, match="--solver"):
        at.design(at.AttitudeSelftriggeredSpec(), solver="clarabel")


def test_leader_leaving_its_bounds_is_not_certified(tmp_path, capsys) -> None:
    # 1.9 sin(0.01t) passes the problem's own check on [0, 100] but meets φ's upper bound 1.8 near t = 157.5
    config, cert = tmp_path / "c.toml", tmp_path / "c.json"
    config.write_text('[leader]\ntrajectory = [{ constant = 0.0, terms = [[1.9, "sin", 0.01]] }, 0.0, 0.0]\n'
                      '[simulation]\nt_end = 200.0\n')
    code, out, err = run(["attitude-selftriggered", "--config", str(config), "--out", str(cert), "--json"], capsys)
    assert code == 1 and not cert.exists() and not list(tmp_path.glob("*.tmp"))
    assert "condition assumption2_leader fails" in err and "margin = -0.09" in err
    payload = json.loads(out)
    assert payload["status"] == "not-certified" and payload["certificate"] is None
    assert not any(payload["proved"].values())
    with pytest.raises(at.NotCertifiedError, match="assumption2_leader") as info:
        at.design(at.AttitudeSelftriggeredSpec.from_dict(tomllib.loads(config.read_text())))
    assert [c.name for c in info.value.analysis.gating_failures] == ["assumption2_leader"]


_UNREACHED = "[graph]\nadjacency = [[0, 0, 0, 0], [-1, 0, 0, 0], [1, 0, 0, -1], [0, 0, 0, 0]]\npinning = [1, -1, 0, 0]\n"


@pytest.mark.parametrize(("toml", "field", "value"), [
    ("[bounds]\nangle_lower = [3.0, -2.1, -2.0]\n", "bounds.angle_lower[0]", "lower 3 >= upper 1.8"),
    ("[bounds]\nrate_lower = [-5.0, 6.5, -7.0]\n", "bounds.rate_lower[1]", "lower 6.5"),
    ("[gains]\nT_star = 4.0\n", "gains.T_star", "got 4"),
    ("[gains]\nc = 1.2\n", "gains.c", "got 1.2"),
    ("[gains]\nc = 0.0\n", "gains.c", "got 0.0"),
    ("[gains]\nc_bar = 0.9\n", "gains.c_bar", "got 0.9"),
    ("[gains]\nc_bar = 1.0\n", "gains.c_bar", "got 1.0"),
    ("[gains]\nsaturation = 0.0\n", "gains.saturation", "got 0.0"),
    ("[gains]\nsaturation = -1.0\n", "gains.saturation", "got -1.0"),
    (_UNREACHED, "graph: follower 4", "not reachable"),
    ("[gains]\ncolour = 1\n", "gains.colour", "unknown gain"),
    ("[simulation]\ndt = 0.003\n", "simulation.dt", "got dt = 0.003"),
    ("[simulation]\nt_end = -1.0\n", "simulation.t_end", "got -1.0"),
    ("[plant]\nmass = 1.0\n", "plant", "unknown key"),
])
def test_bad_input_exits_2_naming_the_field_and_value(tmp_path, capsys, toml, field, value) -> None:
    config, cert = tmp_path / "c.toml", tmp_path / "c.json"
    config.write_text(toml)
    code, out, err = run(["attitude-selftriggered", "--config", str(config), "--out", str(cert)], capsys)
    assert code == 2 and field in err and value in err, err
    assert not cert.exists() and not list(tmp_path.glob("*.json")) and out == ""


def test_list_and_example(capsys) -> None:
    code, out, _ = run(["list"], capsys)
    assert code == 0 and "attitude-selftriggered" in out
    code, out, _ = run(["example", "attitude-selftriggered"], capsys)
    assert code == 0 and out == example_text("attitude-selftriggered") and "[simulation]" in out
