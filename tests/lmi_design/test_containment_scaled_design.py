"""containment-delay with design.formulation = "scaled" (docs/derivations/containment_scaled.md).

* the paper's example and the 64-follower example design, certify and verify; ``auto`` picks by size;
* a forged graph fact (bound lowered, centre moved, fact removed) is REFUTED or refused, by name;
* soundness (property, random small teams with the uncertainty and nonlinearity off): no certificate,
  full or scaled, is issued at a τ2 above the exact delay margin of the nominal closed loop, and where
  the scaled condition is a restriction of the full one (E = 0, unstructured full P) every τ2 it
  certifies the full one certifies too.
"""

from __future__ import annotations

import copy
import json
import tomllib

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from lmi_design._exact import to_float
from lmi_design.certificate import Certificate, compute_digest
from lmi_design.containment import closed_loop
from lmi_design.designs.containment_delay import ContainmentDelaySpec, design
from lmi_design.registry import example_text
from lmi_design.verify import Verdict, verify
from stability.delay_margin import exact_delay_margin
from stability.errors import InfeasibleError, SpecError
from stability.teams import team_edges


def _config(name: str = "zhou2025", **design_options) -> dict:
    config = tomllib.loads(example_text("containment-delay", name))
    config["design"].update(design_options)
    return config


@pytest.fixture(scope="module")
def scaled_certificate() -> Certificate:
    return design(ContainmentDelaySpec.from_dict(_config(formulation="scaled")))


def _reload(content: dict) -> Certificate:
    content["digest"] = compute_digest(content)
    return Certificate.from_dict(json.loads(json.dumps(content)))


def test_the_paper_example_scaled_is_certified_and_verified_from_its_file(scaled_certificate) -> None:
    cert = Certificate.from_dict(json.loads(json.dumps(scaled_certificate.to_dict())))
    report = verify(cert)
    assert report.verdict is Verdict.VERIFIED, report.message
    names = {c.name for c in report.conditions}
    assert {"graph_L3", "graph_L11", "Phi<0", "P>rho", "transient"} <= names
    assert cert.problem["design"]["formulation"] == "scaled"
    assert len(cert.decision["P"]) == 4  # one agent's (e_k, φ_k): the size does not grow with M


@pytest.mark.parametrize("edit, verdict_or_field", [
    (lambda d: d["decision"].__setitem__("bound_L3", d["decision"]["bound_L3"] * 0.999), "graph_L3"),
    (lambda d: d["decision"].__setitem__("bound_L11", d["decision"]["bound_L11"] * 0.5), "graph_L11"),
    (lambda d: d["decision"].__setitem__("center_L11", d["decision"]["center_L11"] + 3.0), "graph_L11"),
])
def test_a_forged_graph_fact_is_refuted_naming_its_condition(scaled_certificate, edit, verdict_or_field) -> None:
    content = copy.deepcopy(scaled_certificate.to_dict())
    edit(content)
    report = verify(_reload(content))
    assert report.verdict is Verdict.REFUTED
    assert verdict_or_field in [c.name for c in report.conditions if c.verdict is Verdict.REFUTED]


def test_a_removed_graph_fact_is_refuted(scaled_certificate) -> None:
    content = copy.deepcopy(scaled_certificate.to_dict())
    del content["decision"]["center_L3"]
    report = verify(_reload(content))
    assert report.verdict is Verdict.REFUTED and "center_L3" in report.message


@pytest.mark.slow
def test_a_full_certificate_relabelled_scaled_is_refuted() -> None:
    full = design(ContainmentDelaySpec.from_dict(_config(formulation="full", G1=[[0.0194, 0.0383]],
                                                         G2=[[-0.0768], [0.3482]])))
    content = copy.deepcopy(full.to_dict())
    content["problem"]["design"]["formulation"] = "scaled"
    assert verify(_reload(content)).verdict is Verdict.REFUTED


def test_auto_resolves_by_the_team_size() -> None:
    small = ContainmentDelaySpec.from_dict(_config())
    assert small.options.formulation == "full" and small.to_dict()["design"]["formulation"] == "full"
    large = ContainmentDelaySpec.from_dict(tomllib.loads(example_text("containment-delay", "team64")))
    assert large.plant.M == 64 and large.options.formulation == "scaled"
    config = tomllib.loads(example_text("containment-delay", "team64"))
    config["design"]["formulation"] = "auto"
    assert ContainmentDelaySpec.from_dict(config).options.formulation == "scaled"
    with pytest.raises(SpecError, match="design.formulation"):
        ContainmentDelaySpec.from_dict(_config(formulation="tiny"))


@pytest.mark.slow
def test_the_64_follower_example_is_certified_with_nonzero_gains() -> None:
    cert = design(ContainmentDelaySpec.from_dict(tomllib.loads(example_text("containment-delay", "team64"))))
    assert verify(Certificate.from_dict(json.loads(json.dumps(cert.to_dict())))).verdict is Verdict.VERIFIED
    assert np.abs(cert.gains["G1"]).max() > 0 and np.abs(cert.gains["G2"]).max() > 0


def _team_config(M: int, seed: int, G1: list, G2: list, tau2: float, formulation: str) -> dict:
    leaders = 1 + seed % 2
    return {
        "system": {"A": [[-1.0, 1.6], [-1.6, 0.0]], "B": [[1.0], [2.0]], "C": [[1.0, 1.0]], "D": [[0.1, 0.0], [0.0, 0.1]]},
        "uncertainty": {"E": [[0.0, 0.0], [0.0, 0.0]], "F1": [[0.0, 0.0], [0.0, 0.0]], "F2": [[0.0], [0.0]]},
        "nonlinearity": {"kind": "none", "gain": 0.0, "lipschitz": 0.0},
        "delays": {"tau1": 0.1, "tau2": tau2},
        "network": {"followers": M, "leaders": leaders,
                    "edges": team_edges("random", M, n_leaders=leaders, seed=seed, extra_edges=seed % 3)},
        "design": {"formulation": formulation, "lyapunov": "full", "multiplier": "full", "decay": 1e-3,
                   "G1": G1, "G2": G2},
    }


def _certified(config: dict) -> bool:
    try:
        design(ContainmentDelaySpec.from_dict(config))
    except InfeasibleError:
        return False
    return True


@pytest.mark.slow
@settings(max_examples=12, deadline=None, database=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.integers(1, 3), st.integers(0, 99), st.floats(-3.0, -0.5), st.floats(-1.0, 1.0), st.floats(0.5, 3.0))
def test_no_certificate_above_the_exact_margin_and_scaled_within_full(M, seed, g1, g2a, g2b) -> None:
    G1, G2 = [[g1, g1 / 2]], [[g2a], [g2b]]
    spec = ContainmentDelaySpec.from_dict(_team_config(M, seed, G1, G2, 0.1, "full"))
    nominal = closed_loop(spec.plant, G1, G2)
    margin = exact_delay_margin(to_float(nominal.A0), to_float(nominal.A_delayed[0]))
    assume(margin.status == "finite")  # stable at τ2 = 0 and unstable for a larger delay
    above = 1.02 * margin.margin
    for formulation in ("full", "scaled"):
        assert not _certified(_team_config(M, seed, G1, G2, above, formulation)), (formulation, margin.margin)
    for fraction in (0.1, 0.4, 0.8):
        tau2 = fraction * margin.margin
        if _certified(_team_config(M, seed, G1, G2, tau2, "scaled")):
            assert _certified(_team_config(M, seed, G1, G2, tau2, "full")), (tau2, margin.margin)


def test_a_team_table_generates_the_edges_it_names() -> None:
    config = _config("team64")
    config["network"] = {"followers": 12, "leaders": 2, "team": {"shape": "ring", "bidirectional": True}}
    spec = ContainmentDelaySpec.from_dict(config)
    assert [list(e) for e in spec.edges] == team_edges("ring", 12, n_leaders=2, bidirectional=True)
    assert spec.to_dict()["network"]["edges"] == [list(e) for e in spec.edges]  # the certificate lists them
    assert "team" not in spec.to_dict()["network"]


@pytest.mark.parametrize("network, field", [
    ({"followers": 4, "leaders": 1}, "network.edges"),
    ({"followers": 4, "leaders": 1, "edges": [[1, 5, 1.0]], "team": {"shape": "ring"}}, "network.edges"),
    ({"followers": 4, "leaders": 1, "team": {"seed": 1}}, "network.team"),
    ({"followers": 4, "leaders": 1, "team": {"shape": "torus"}}, "network.team.shape"),
    ({"followers": 4, "leaders": 1, "team": {"shape": "random", "seed": -1}}, "network.team.seed"),
    ({"followers": 4, "leaders": 1, "team": {"shape": "ring", "colour": "red"}}, "network.team.colour"),
])
def test_a_bad_team_table_names_the_field(network, field) -> None:
    config = _config("team64")
    config["network"] = network
    with pytest.raises(SpecError) as info:
        ContainmentDelaySpec.from_dict(config)
    assert info.value.field == field, str(info.value)


@pytest.mark.slow
def test_a_thousand_follower_team_through_the_cli(tmp_path, capsys) -> None:
    # The done-when: design-gains containment-delay --config with M = 1,000 and formulation = "scaled"
    # designs, certifies and verifies; without --max-agents the size is refused at once, naming the flag.
    from lmi_design.cli import main

    text = example_text("containment-delay", "team64")
    start, end = text.index("[network]"), text.index("[design]")
    config = tmp_path / "team1000.toml"
    config.write_text(text[:start] + '[network]\nfollowers = 1000\nleaders = 20\nteam = { shape = "random", seed = 7 }\n\n'
                      + text[end:], encoding="utf-8")
    out = tmp_path / "team1000.json"
    assert main(["containment-delay", "--config", str(config), "--out", str(out), "--quiet"]) == 2
    assert "--max-agents" in capsys.readouterr().err and not out.exists()
    assert main(["containment-delay", "--config", str(config), "--out", str(out), "--quiet", "--max-agents", "1020"]) == 0
    capsys.readouterr()
    assert main(["verify", str(out), "--max-agents", "1020"]) == 0
    assert capsys.readouterr().out.startswith("VERIFIED")
    certificate = json.loads(out.read_text(encoding="utf-8"))
    assert certificate["problem"]["network"]["followers"] == 1000 and len(certificate["decision"]["P"]) == 4
