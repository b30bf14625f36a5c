"""The formation-uav-ugv certificate is closed (issue 19, F1): verify re-derives every key it holds.

Each forgery recomputes the digest the project's way and is built twice: through the schemas
(``Certificate.from_dict``, a reader's path: refused, naming the key) and directly with the
``Certificate(...)`` constructor, bypassing them (``verify`` answers REFUTED, naming the key).
"""

import sys
import tomllib
from pathlib import Path

import pytest

from lmi_design.designs import formation_uav_ugv as fm
from lmi_design.registry import design_names, example_text, get_design

sys.path.insert(0, str(Path(__file__).resolve().parent))
from closed_forgery import (added_check, assert_admitted_and_refuted, bound_one_ulp_lower_refuted,  # noqa: E402
                            check_entry, estimate_edit_refuted, extra_key_cases, forged, refused_both_ways,
                            relabelled_refused, repeated_or_nameless_check_refused, set_at, verifies_from_file)

DESIGN = "formation-uav-ugv"
FIRST_CHECK = "li2025.assumption2_graph"  # the first entry of the checks


@pytest.fixture(scope="module")
def certificate():
    return fm.design(fm.FormationUavUgvSpec())


def test_the_design_is_closed_and_its_default_certificate_verifies(certificate, tmp_path, capsys) -> None:
    verifies_from_file(certificate, tmp_path, capsys)
    assert certificate.decision == {}
    assert set(certificate.bounds) == {"estimator_time_x", "estimator_time_y", "estimator_time_theta", "estimator_time"}
    assert set(certificate.estimates) == {"uav_tracking_time", "ugv_formation_time", "min_distance_guarantee"}


@pytest.mark.parametrize("example", sorted(get_design(DESIGN).examples))
def test_each_embedded_example_verifies_from_its_file(example, tmp_path) -> None:
    spec = fm.FormationUavUgvSpec.from_dict(tomllib.loads(example_text(DESIGN, example)))
    verifies_from_file(fm.design(spec), tmp_path)


# (section, edit, named by the schema, named by verify): the cases shared with attitude-selftriggered
# (closed_forgery.extra_key_cases), then this design's own
EXTRA_KEYS = extra_key_cases(FIRST_CHECK) + [
    ("gains", lambda c: c["gains"]["ugv"].update(K3=2.0), "gains.ugv.K3", "gains.ugv.K3"),
    ("problem", lambda c: c["problem"]["ugv"].update(K3=2.0), "problem.ugv.K3", "ugv.K3"),
]


@pytest.mark.parametrize(("section", "edit", "by_schema", "by_verify"), EXTRA_KEYS,
                         ids=[f"{case[0]}-{case[2]}" for case in EXTRA_KEYS])
def test_an_extra_key_is_refused_by_the_schema_and_by_verify(certificate, section, edit, by_schema, by_verify) -> None:
    refused_both_ways(forged(certificate, edit), by_schema, by_verify)


@pytest.mark.parametrize("verdict", ["VERIFIED", "PASS", "INFO"])
@pytest.mark.parametrize("name", ["li2025.robustness", "theorem3.t_max_proved", "max_delay"])
def test_an_extra_check_entry_is_refused_whatever_its_verdict(certificate, name, verdict) -> None:
    content = forged(certificate, added_check({"name": name, "verdict": verdict, "value": 99.0, "meaning": "made up"}))
    refused_both_ways(content, name, f"checks.{name}")


def test_a_repeated_or_nameless_check_entry_is_refused(certificate) -> None:
    repeated_or_nameless_check_refused(certificate, FIRST_CHECK)


@pytest.mark.parametrize(("edit", "named"), [
    (lambda c: check_entry(c, "theorem3.t_max_unproved")["value"].update(t_max_unproved=7.0),
     "checks.theorem3.t_max_unproved"),
    (lambda c: check_entry(c, "li2025.ugv_graph")["value"]["values"].update(lambda_min_H_ugv=0.3),
     "checks.li2025.ugv_graph"),
    (lambda c: check_entry(c, "formation.guarantee").update(value="every time is proved"),
     "checks.formation.guarantee"),
    (lambda c: check_entry(c, "collision.min_distance")["value"].update(proved=True),
     "checks.collision.min_distance"),
    (lambda c: check_entry(c, "estimator.settling_times")["value"]["coordinates"]["x"].update(T=2.0),
     "checks.estimator.settling_times"),
    (lambda c: check_entry(c, "li2025.exponents").update(meaning="anything"), "checks.li2025.exponents"),
])
def test_an_edited_check_value_is_refuted(certificate, edit, named) -> None:
    assert_admitted_and_refuted(forged(certificate, edit), named)


@pytest.mark.parametrize("bound", ["estimator_time", "estimator_time_x", "estimator_time_y", "estimator_time_theta"])
def test_a_bound_one_ulp_on_the_unsafe_side_is_refuted(certificate, bound) -> None:
    bound_one_ulp_lower_refuted(certificate, bound)  # settling times are upper bounds: smaller is the unsafe side


def test_the_estimates_are_recomputed_too(certificate) -> None:
    estimate_edit_refuted(certificate, "ugv_formation_time")
    stated = forged(certificate, lambda c: c["estimates"]["uav_tracking_time"].update(value=60.0))
    # the schema: no value, ever
    refused_both_ways(stated, "estimates.uav_tracking_time", "estimates.uav_tracking_time")


@pytest.mark.parametrize("other", [name for name in design_names() if name != DESIGN])
def test_relabelled_as_another_design_is_refused(certificate, other) -> None:
    relabelled_refused(certificate, other, by_schema=False)  # REFUTED, or refused by the other design's schema


@pytest.mark.parametrize("entry", [True, "0", None])
@pytest.mark.parametrize("path", [("graph", "adjacency", 1, 0), ("ugv", "offsets", 0, 1),
                                  ("initial", "uav_positions", 2, 0)])
def test_a_non_number_in_a_problem_matrix_is_refused(certificate, entry, path) -> None:
    refused_both_ways(forged(certificate, set_at(("problem", *path), entry)), "problem." + ".".join(map(str, path)))
