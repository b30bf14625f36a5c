"""The attitude-selftriggered certificate is closed (issue 19, F1): verify re-derives every key it holds.

Each forgery recomputes the digest the project's way and is built twice: through the schemas
(``Certificate.from_dict``, a reader's path: refused, naming the key) and directly with the
``Certificate(...)`` constructor, bypassing them (``verify`` answers REFUTED, naming the key).
"""

import math

import pytest

from lmi_design.certificate import read_certificate, write_certificate
from lmi_design.cli import main
from lmi_design.designs import attitude_selftriggered as at
from lmi_design.registry import design_names, get_design
from lmi_design.verify import verify
from stability.errors import UntrustedCertificateError

DESIGN = "attitude-selftriggered"


@pytest.fixture(scope="module")
def certificate():
    return at.design(at.AttitudeSelftriggeredSpec())


def _named(name):
    return lambda cs: next(c for c in cs if c["name"] == name)


def test_the_design_is_closed_and_its_default_certificate_verifies(certificate, tmp_path, capsys) -> None:
    path = write_certificate(certificate, tmp_path / "c.json")
    report = verify(read_certificate(path))
    assert report.verified, report.message
    assert main(["verify", str(path)]) == 0 and capsys.readouterr().out.startswith("VERIFIED")
    assert certificate.decision == {} and set(certificate.bounds) == {"trigger_interval_max"}
    assert set(certificate.estimates) == {"t_max", "trigger_interval_min", "constraints_from"}


def test_a_certificate_of_another_problem_verifies_from_its_file(tmp_path) -> None:
    # three followers, integers where the paper has floats: the schema takes what the design writes
    config = {"graph": {"adjacency": [[0, 0, 0], [1, 0, 0], [0, -1, 0]], "pinning": [1, 0, 0]},
              "initial": {"angles": [[0.1, 0.2, 0.1]] * 3}, "gains": {"G": 4, "saturation": 30},
              "simulation": {"t_end": 10, "dt": 0.01}}
    path = write_certificate(at.design(at.AttitudeSelftriggeredSpec.from_dict(config)), tmp_path / "c.json")
    report = verify(read_certificate(path))
    assert report.verified, report.message


# (section, edit, named by the schema, named by verify)
EXTRA_KEYS = [
    ("gains", lambda c: c["gains"].update(K_extra=[[1.0e6, 0.0], [0.0, 1.0e6]]), "gains.K_extra", "gains.K_extra"),
    ("bounds", lambda c: c["bounds"].update(max_delay_claimed=99.0), "bounds.max_delay_claimed",
     "bounds.max_delay_claimed"),
    ("estimates", lambda c: c["estimates"].update(settling_time={"value": 1.0, "reason": "made up"}),
     "estimates.settling_time", "estimates.settling_time"),
    ("checks", lambda c: c["checks"].append({"name": "robustness.max_delay", "value": 99.0, "verdict": "VERIFIED",
                                             "meaning": "made-up, never checked"}),
     "robustness.max_delay", "checks.robustness.max_delay"),
    ("checks", lambda c: c["checks"][0].update(certified_margin=1.0), "checks.0.certified_margin",
     "checks.wu2025.assumption1_graph"),
    ("problem", lambda c: c["problem"]["gains"].update(max_delay=1.0), "problem.gains.max_delay", "gains.max_delay"),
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
@pytest.mark.parametrize("name", ["wu2025.robustness", "lemma1.t_max_proved", "max_delay"])
def test_an_extra_check_entry_is_refused_whatever_its_verdict(certificate, forge, name, verdict) -> None:
    content = forge.content(certificate, lambda c: c["checks"].append(
        {"name": name, "verdict": verdict, "value": 99.0, "meaning": "made up"}))
    assert name in forge.refused_by_schema(content)
    report = forge.verify_direct(content)
    assert report.verdict.value == "REFUTED" and f"checks.{name}" in report.message, report.message


def test_a_repeated_or_nameless_check_entry_is_refused(certificate, forge) -> None:
    repeated = forge.content(certificate, lambda c: c["checks"].append(dict(c["checks"][0])))
    report = forge.verify_direct(repeated)
    assert report.verdict.value == "REFUTED" and "checks.wu2025.assumption1_graph" in report.message
    nameless = forge.content(certificate, lambda c: c["checks"].append({"verdict": "PASS"}))
    assert "name" in forge.refused_by_schema(nameless)
    assert forge.verify_direct(nameless).verdict.value == "REFUTED"


@pytest.mark.parametrize(("edit", "named"), [
    (lambda c: _named("lemma1.t_max_unproved")(c["checks"])["value"].update(Q1=0.021), "checks.lemma1.t_max_unproved"),
    (lambda c: _named("wu2025.iota_limit")(c["checks"])["value"]["values"].update(max_ratio=0.0),
     "checks.wu2025.iota_limit"),
    (lambda c: _named("self_trigger.guarantee")(c["checks"]).update(value="every interval is proved"),
     "checks.self_trigger.guarantee"),
    (lambda c: _named("self_trigger.interval")(c["checks"])["value"].update(sup_rate_known=True),
     "checks.self_trigger.interval"),
    (lambda c: _named("wu2025.saturation")(c["checks"]).update(meaning="anything"), "checks.wu2025.saturation"),
])
def test_an_edited_check_value_is_refuted(certificate, forge, edit, named) -> None:
    report = forge.through_schema(forge.content(certificate, edit))
    assert report.verdict.value == "REFUTED" and named in report.message, report.message


def test_the_bound_one_ulp_on_the_unsafe_side_is_refuted(certificate, forge) -> None:
    stored = certificate.bounds["trigger_interval_max"]  # an upper bound: smaller is the unsafe side
    lower = forge.content(certificate, lambda c: c["bounds"].update(trigger_interval_max=math.nextafter(stored, 0.0)))
    report = forge.through_schema(lower)
    assert report.verdict.value == "REFUTED" and "bounds.trigger_interval_max" in report.message
    # and the estimates are recomputed too: a changed t_max is refuted (they are not guarantees, but checked)
    edited = forge.content(certificate, lambda c: c["estimates"]["t_max"].update(
        value=c["estimates"]["t_max"]["value"] * (1 - 1e-6)))
    assert "estimates.t_max" in forge.through_schema(edited).message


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
@pytest.mark.parametrize("path", [("graph", "adjacency", 1, 0), ("initial", "angles", 0, 1)])
def test_a_non_number_in_a_problem_matrix_is_refused(certificate, forge, entry, path) -> None:
    def edit(content):
        target = content["problem"]
        for key in path[:-1]:
            target = target[key]
        target[path[-1]] = entry

    content = forge.content(certificate, edit)
    assert "problem." + ".".join(map(str, path)) in forge.refused_by_schema(content)
    assert forge.verify_direct(content).verdict.value == "REFUTED"
