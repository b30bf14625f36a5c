"""The attitude-selftriggered certificate is closed (issue 19, F1): verify re-derives every key it holds.

Each forgery recomputes the digest the project's way and is built twice: through the schemas
(``Certificate.from_dict``, a reader's path: refused, naming the key) and directly with the
``Certificate(...)`` constructor, bypassing them (``verify`` answers REFUTED, naming the key).
"""

import sys
from pathlib import Path

import pytest

from lmi_design.designs import attitude_selftriggered as at
from lmi_design.registry import design_names

sys.path.insert(0, str(Path(__file__).resolve().parent))
from closed_forgery import (added_check, assert_admitted_and_refuted, bound_one_ulp_lower_refuted,  # noqa: E402
                            check_entry, estimate_edit_refuted, extra_key_cases, forged, refused_both_ways,
                            relabelled_refused, repeated_or_nameless_check_refused, set_at, verifies_from_file)

DESIGN = "attitude-selftriggered"
FIRST_CHECK = "wu2025.assumption1_graph"  # the first entry of the checks


@pytest.fixture(scope="module")
def certificate():
    return at.design(at.AttitudeSelftriggeredSpec())


def test_the_design_is_closed_and_its_default_certificate_verifies(certificate, tmp_path, capsys) -> None:
    verifies_from_file(certificate, tmp_path, capsys)
    assert certificate.decision == {} and set(certificate.bounds) == {"trigger_interval_max"}
    assert set(certificate.estimates) == {"t_max", "trigger_interval_min", "constraints_from"}


def test_a_certificate_of_another_problem_verifies_from_its_file(tmp_path) -> None:
    # three followers, integers where the paper has floats: the schema takes what the design writes
    config = {"graph": {"adjacency": [[0, 0, 0], [1, 0, 0], [0, -1, 0]], "pinning": [1, 0, 0]},
              "initial": {"angles": [[0.1, 0.2, 0.1]] * 3}, "gains": {"G": 4, "saturation": 30},
              "simulation": {"t_end": 10, "dt": 0.01}}
    verifies_from_file(at.design(at.AttitudeSelftriggeredSpec.from_dict(config)), tmp_path)


# (section, edit, named by the schema, named by verify): the cases shared with formation-uav-ugv
# (closed_forgery.extra_key_cases), then this design's own
EXTRA_KEYS = extra_key_cases(FIRST_CHECK) + [
    ("problem", lambda c: c["problem"]["gains"].update(max_delay=1.0), "problem.gains.max_delay", "gains.max_delay"),
]


@pytest.mark.parametrize(("section", "edit", "by_schema", "by_verify"), EXTRA_KEYS,
                         ids=[f"{case[0]}-{case[2]}" for case in EXTRA_KEYS])
def test_an_extra_key_is_refused_by_the_schema_and_by_verify(certificate, section, edit, by_schema, by_verify) -> None:
    refused_both_ways(forged(certificate, edit), by_schema, by_verify)


@pytest.mark.parametrize("verdict", ["VERIFIED", "PASS", "INFO"])
@pytest.mark.parametrize("name", ["wu2025.robustness", "lemma1.t_max_proved", "max_delay"])
def test_an_extra_check_entry_is_refused_whatever_its_verdict(certificate, name, verdict) -> None:
    content = forged(certificate, added_check({"name": name, "verdict": verdict, "value": 99.0, "meaning": "made up"}))
    refused_both_ways(content, name, f"checks.{name}")


def test_a_repeated_or_nameless_check_entry_is_refused(certificate) -> None:
    repeated_or_nameless_check_refused(certificate, FIRST_CHECK)


@pytest.mark.parametrize(("edit", "named"), [
    (lambda c: check_entry(c, "lemma1.t_max_unproved")["value"].update(Q1=0.021), "checks.lemma1.t_max_unproved"),
    (lambda c: check_entry(c, "wu2025.iota_limit")["value"]["values"].update(max_ratio=0.0),
     "checks.wu2025.iota_limit"),
    (lambda c: check_entry(c, "self_trigger.guarantee").update(value="every interval is proved"),
     "checks.self_trigger.guarantee"),
    (lambda c: check_entry(c, "self_trigger.interval")["value"].update(sup_rate_known=True),
     "checks.self_trigger.interval"),
    (lambda c: check_entry(c, "wu2025.saturation").update(meaning="anything"), "checks.wu2025.saturation"),
])
def test_an_edited_check_value_is_refuted(certificate, edit, named) -> None:
    assert_admitted_and_refuted(forged(certificate, edit), named)


def test_the_bound_one_ulp_on_the_unsafe_side_is_refuted(certificate) -> None:
    bound_one_ulp_lower_refuted(certificate, "trigger_interval_max")  # an upper bound: smaller is the unsafe side
    # and the estimates are recomputed too: a changed t_max is refuted (they are not guarantees, but checked)
    estimate_edit_refuted(certificate, "t_max")


@pytest.mark.parametrize("other", [name for name in design_names() if name != DESIGN])
def test_relabelled_as_another_design_is_refused(certificate, other) -> None:
    relabelled_refused(certificate, other, by_schema=False)  # REFUTED, or refused by the other design's schema


@pytest.mark.parametrize("entry", [True, "0", None])
@pytest.mark.parametrize("path", [("graph", "adjacency", 1, 0), ("initial", "angles", 0, 1)])
def test_a_non_number_in_a_problem_matrix_is_refused(certificate, entry, path) -> None:
    refused_both_ways(forged(certificate, set_at(("problem", *path), entry)), "problem." + ".".join(map(str, path)))
