"""The formation-uav-ugv certificate is closed (issue 19, F1): verify re-derives every key it holds.

Each forgery recomputes the digest the project's way and is built twice: through the schemas
(``Certificate.from_dict``, a reader's path: refused, naming the key) and directly with the
``Certificate(...)`` constructor, bypassing them (``verify`` answers REFUTED, naming the key).
"""

import math
import tomllib

import pytest

from lmi_design.certificate import read_certificate, write_certificate
from lmi_design.cli import main
from lmi_design.designs import formation_uav_ugv as fm
from lmi_design.registry import design_names, example_text, get_design
from lmi_design.verify import verify
from stability.errors import UntrustedCertificateError

DESIGN = "formation-uav-ugv"


@pytest.fixture(scope="module")
def certificate():
    return fm.design(fm.FormationUavUgvSpec())


def _named(name):
    return lambda cs: next(c for c in cs if c["name"] == name)


def test_the_design_is_closed_and_its_default_certificate_verifies(certificate, tmp_path, capsys) -> None:
    path = write_certificate(certificate, tmp_path / "c.json")
    report = verify(read_certificate(path))
    assert report.verified, report.message
    assert main(["verify", str(path)]) == 0 and capsys.readouterr().out.startswith("VERIFIED")
    assert certificate.decision == {}
    assert set(certificate.bounds) == {"estimator_time_x", "estimator_time_y", "estimator_time_theta", "estimator_time"}
    assert set(certificate.estimates) == {"uav_tracking_time", "ugv_formation_time", "min_distance_guarantee"}


@pytest.mark.parametrize("example", sorted(get_design(DESIGN).examples))
def test_each_embedded_example_verifies_from_its_file(example, tmp_path) -> None:
    spec = fm.FormationUavUgvSpec.from_dict(tomllib.loads(example_text(DESIGN, example)))
    path = write_certificate(fm.design(spec), tmp_path / "c.json")
    report = verify(read_certificate(path))
    assert report.verified, report.message


# (section, edit, named by the schema, named by verify)
EXTRA_KEYS = [
    ("gains", lambda c: c["gains"].update(K_extra=[[1.0e6, 0.0], [0.0, 1.0e6]]), "gains.K_extra", "gains.K_extra"),
    ("gains", lambda c: c["gains"]["ugv"].update(K3=2.0), "gains.ugv.K3", "gains.ugv.K3"),
    ("bounds", lambda c: c["bounds"].update(max_delay_claimed=99.0), "bounds.max_delay_claimed",
     "bounds.max_delay_claimed"),
    ("estimates", lambda c: c["estimates"].update(settling_time={"value": 1.0, "reason": "made up"}),
     "estimates.settling_time", "estimates.settling_time"),
    ("checks", lambda c: c["checks"].append({"name": "robustness.max_delay", "value": 99.0, "verdict": "VERIFIED",
                                             "meaning": "made-up, never checked"}),
     "robustness.max_delay", "checks.robustness.max_delay"),
    ("checks", lambda c: c["checks"][0].update(certified_margin=1.0), "checks.0.certified_margin",
     "checks.li2025.assumption2_graph"),
    ("problem", lambda c: c["problem"]["ugv"].update(K3=2.0), "problem.ugv.K3", "ugv.K3"),
    ("problem", lambda c: c["problem"]["simulation"].update(horizon=5.0), "problem.simulation.horizon",
     "simulation.horizon"),
    ("decision", lambda c: c["decision"].update(P=[[1.0]]), "decision.P", "decision.P"),
    ("assumptions", lambda c: c["assumptions"].append({"name": "extra guarantee", "statement": "x"}),
     "extra guarantee", "assumptions"),
    ("assumptions", lambda c: c["assumptions"][0].update(proved=True), "assumptions.0.proved", "assumptions"),
]


@pytest.mark.parametrize(("section", "edit", "by_schema", "by_verify"), EXTRA_KEYS,
                         ids=[f"{case[0]}-{case[2]}" for case in EXTRA_KEYS])
def test_an_extra_key_is_refused_by_the_schema_and_by_verify(certificate, forge, section, edit, by_schema,
                                                             by_verify) -> None:
    content = forge.content(certificate, edit)
    assert by_schema in forge.refused_by_schema(content)
    report = forge.verify_direct(content)
    assert report.verdict.value == "REFUTED" and by_verify in report.message, report.message


@pytest.mark.parametrize("verdict", ["VERIFIED", "PASS", "INFO"])
@pytest.mark.parametrize("name", ["li2025.robustness", "theorem3.t_max_proved", "max_delay"])
def test_an_extra_check_entry_is_refused_whatever_its_verdict(certificate, forge, name, verdict) -> None:
    content = forge.content(certificate, lambda c: c["checks"].append(
        {"name": name, "verdict": verdict, "value": 99.0, "meaning": "made up"}))
    assert name in forge.refused_by_schema(content)
    report = forge.verify_direct(content)
    assert report.verdict.value == "REFUTED" and f"checks.{name}" in report.message, report.message


def test_a_repeated_or_nameless_check_entry_is_refused(certificate, forge) -> None:
    repeated = forge.content(certificate, lambda c: c["checks"].append(dict(c["checks"][0])))
    report = forge.verify_direct(repeated)
    assert report.verdict.value == "REFUTED" and "checks.li2025.assumption2_graph" in report.message
    nameless = forge.content(certificate, lambda c: c["checks"].append({"verdict": "PASS"}))
    assert "name" in forge.refused_by_schema(nameless)
    assert forge.verify_direct(nameless).verdict.value == "REFUTED"


@pytest.mark.parametrize(("edit", "named"), [
    (lambda c: _named("theorem3.t_max_unproved")(c["checks"])["value"].update(t_max_unproved=7.0),
     "checks.theorem3.t_max_unproved"),
    (lambda c: _named("li2025.ugv_graph")(c["checks"])["value"]["values"].update(lambda_min_H_ugv=0.3),
     "checks.li2025.ugv_graph"),
    (lambda c: _named("formation.guarantee")(c["checks"]).update(value="every time is proved"),
     "checks.formation.guarantee"),
    (lambda c: _named("collision.min_distance")(c["checks"])["value"].update(proved=True),
     "checks.collision.min_distance"),
    (lambda c: _named("estimator.settling_times")(c["checks"])["value"]["coordinates"]["x"].update(T=2.0),
     "checks.estimator.settling_times"),
    (lambda c: _named("li2025.exponents")(c["checks"]).update(meaning="anything"), "checks.li2025.exponents"),
])
def test_an_edited_check_value_is_refuted(certificate, forge, edit, named) -> None:
    report = forge.through_schema(forge.content(certificate, edit))
    assert report.verdict.value == "REFUTED" and named in report.message, report.message


@pytest.mark.parametrize("bound", ["estimator_time", "estimator_time_x", "estimator_time_y", "estimator_time_theta"])
def test_a_bound_one_ulp_on_the_unsafe_side_is_refuted(certificate, forge, bound) -> None:
    stored = certificate.bounds[bound]  # settling times are upper bounds: smaller is the unsafe side
    lower = forge.content(certificate, lambda c: c["bounds"].update({bound: math.nextafter(stored, 0.0)}))
    report = forge.through_schema(lower)
    assert report.verdict.value == "REFUTED" and f"bounds.{bound}" in report.message, report.message


def test_the_estimates_are_recomputed_too(certificate, forge) -> None:
    edited = forge.content(certificate, lambda c: c["estimates"]["ugv_formation_time"].update(
        value=c["estimates"]["ugv_formation_time"]["value"] * (1 - 1e-6)))
    assert "estimates.ugv_formation_time" in forge.through_schema(edited).message
    stated = forge.content(certificate, lambda c: c["estimates"]["uav_tracking_time"].update(value=60.0))
    assert "estimates.uav_tracking_time" in forge.refused_by_schema(stated)  # the schema: no value, ever
    assert "estimates.uav_tracking_time" in forge.verify_direct(stated).message


@pytest.mark.parametrize("other", [name for name in design_names() if name != DESIGN])
def test_relabelled_as_another_design_is_refused(certificate, forge, other) -> None:
    content = forge.content(certificate, lambda c: c.update(design=other))
    try:
        report = forge.through_schema(content)  # REFUTED, or refused by the other design's schema
    except UntrustedCertificateError:
        pass
    else:
        assert report.verdict.value == "REFUTED", report.message
    assert forge.verify_direct(content).verdict.value == "REFUTED"


@pytest.mark.parametrize("entry", [True, "0", None])
@pytest.mark.parametrize("path", [("graph", "adjacency", 1, 0), ("ugv", "offsets", 0, 1),
                                  ("initial", "uav_positions", 2, 0)])
def test_a_non_number_in_a_problem_matrix_is_refused(certificate, forge, entry, path) -> None:
    def edit(content):
        target = content["problem"]
        for key in path[:-1]:
            target = target[key]
        target[path[-1]] = entry

    content = forge.content(certificate, edit)
    assert "problem." + ".".join(map(str, path)) in forge.refused_by_schema(content)
    assert forge.verify_direct(content).verdict.value == "REFUTED"
