"""A consensus-asde certificate is closed: verify re-derives every key, and refutes any other (issue 19).

The certificate holds the problem, the designed gains, one group of bounds (T_o and the ε, λmin(L + B)
it follows from), the estimates that are not bounds (T_ic − T_ob, η, ζ, T_ob, T_ic, T, each with its
reason), every condition of Theorems 1–3 and the INFO records (the given gains' failures, the changed
gains, Theorem 2's formula, the guarantee).  Every forgery below recomputes the digest
(tests/lmi_design/closed_forgery.py) and is presented to the reader (the closed schemas) and, past the
schemas, to verify itself.
"""

import sys
from pathlib import Path

import pytest

from lmi_design.certificate import read_certificate, write_certificate
from lmi_design.designs import consensus_asde as ca
from lmi_design.registry import design_names, get_design
from lmi_design.verify import unchecked_keys, verify

sys.path.insert(0, str(Path(__file__).resolve().parent))
from closed_forgery import EXTRA_KEYS, assert_refuted, assert_untrusted, forged, set_at, ulp_edit  # noqa: E402

DESIGN = "consensus-asde"
EXAMPLES = {"1a": {"scenario": 1, "initial": "a"}, "1b": {"scenario": 1, "initial": "b"},
            "2a": {"scenario": 2, "initial": "a"}, "2b": {"scenario": 2, "initial": "b"}}


@pytest.fixture(scope="module")
def certificate():
    return ca.design(ca.ConsensusAsdeSpec.from_dict({}))


def _check(content: dict, name: str) -> dict:
    return next(c for c in content["checks"] if c["name"] == name)


# --- what the design writes is what verify re-derives ---------------------------------------------

@pytest.mark.parametrize("example", sorted(EXAMPLES))
def test_each_embedded_example_verifies_with_no_key_left_unchecked(example, tmp_path) -> None:
    assert get_design(DESIGN).examples[example] == f"consensus_asde_{example}.toml"
    cert = ca.design(ca.ConsensusAsdeSpec.from_dict(EXAMPLES[example]))
    again = read_certificate(write_certificate(cert, tmp_path / "c.json"))  # both schemas accept it
    report = verify(again)
    assert report.verified, report.message
    assert all(c["holds"] for c in report.claims)
    assert unchecked_keys(again, get_design(DESIGN).rebuild(again), report.conditions) == []


def test_bounds_hold_t_o_alone_and_estimates_the_rest(certificate) -> None:
    assert set(certificate.bounds) == {"T_o", "epsilon", "lambda_min"}
    assert set(certificate.estimates) == {"T_ic_minus_T_ob", "eta", "zeta", "T_ob", "T_ic", "T"}
    for key, entry in certificate.estimates.items():
        assert isinstance(entry["value"], float) and entry["reason"], key
    assert "Q_i → cQ_i" in certificate.estimates["T_ob"]["reason"]
    assert "B_j" in certificate.estimates["T_ic_minus_T_ob"]["reason"]
    assert certificate.decision == {} and certificate.solver["status"] == "closed-form"
    cited = next(a for a in certificate.assumptions if a["name"] == "T_o rests on Theorem 1")
    assert "ref. [38]" in cited["statement"]


# --- one extra key in each section ----------------------------------------------------------------

@pytest.mark.parametrize("section", sorted(EXTRA_KEYS))
def test_an_extra_key_is_refused_by_the_schema_and_refuted_by_verify(certificate, section) -> None:
    edit, name = EXTRA_KEYS[section]
    content = forged(certificate, edit)
    assert_untrusted(content, name)
    assert_refuted(content, name)


@pytest.mark.parametrize(("entry", "named"), [
    ({"name": "theorem1.observer_robustness", "verdict": "PASS", "value": {"margin": 99.0}, "meaning": "made up"},
     "checks.theorem1.observer_robustness"),
    ({"name": "given.observer_gamma_1", "verdict": "INFO", "value": None, "meaning": "made up"},
     "checks.given.observer_gamma_1"),
    ({"name": "guarantee", "verdict": "INFO", "value": "T = 1 s", "meaning": "a second one"}, "guarantee"),
])
def test_an_extra_check_entry_the_schema_admits_is_refuted(certificate, entry, named) -> None:
    assert_refuted(forged(certificate, lambda c: c["checks"].append(entry)), named)


@pytest.mark.parametrize(("edit", "named"), [
    (lambda c: _check(c, "theorem2.T_ob_formula")["value"].update(T_ob=1.0), "checks.theorem2.T_ob_formula"),
    (lambda c: _check(c, "theorem2.T_ob_formula")["value"].update(proved=True), "checks.theorem2.T_ob_formula"),
    (lambda c: _check(c, "given.observer_c_n")["value"]["values"].update(c_n=2000.0), "checks.given.observer_c_n"),
    (lambda c: _check(c, "design.changed_gains")["value"].pop("gamma_2"), "checks.design.changed_gains"),
    (lambda c: _check(c, "guarantee").update(value="Every follower tracks the leader within 2.3 s."),
     "checks.guarantee"),
    (lambda c: _check(c, "theorem1.observer_mu_stated").update(verdict="PASS"), "checks.theorem1.observer_mu_stated"),
    (lambda c: _check(c, "theorem3.tracking_sigma")["value"]["values"].update(sigma=0.3),
     "checks.theorem3.tracking_sigma"),
])
def test_an_edited_check_entry_is_refuted(certificate, edit, named) -> None:
    assert_refuted(forged(certificate, edit), named)


# --- stored numbers one ulp off; estimates recomputed too ------------------------------------------

@pytest.mark.parametrize(("key", "up"), [("T_o", False), ("epsilon", True), ("lambda_min", True)])
def test_a_bound_one_ulp_on_the_unsafe_side_is_refuted(certificate, key, up) -> None:
    assert_refuted(forged(certificate, ulp_edit("bounds", key, up)), f"bounds.{key}")


def test_a_gain_one_ulp_off_is_refuted(certificate) -> None:
    assert_refuted(forged(certificate, ulp_edit("gains", "c_n", True)), "gains.c_n")


@pytest.mark.parametrize("key", ["T_ic_minus_T_ob", "eta", "zeta", "T_ob", "T_ic", "T"])
def test_an_edited_estimate_is_refuted(certificate, key) -> None:
    value = certificate.estimates[key]["value"]
    assert_refuted(forged(certificate, set_at(("estimates", key, "value"), value * (1 + 1e-6))), f"estimates.{key}")
    assert_refuted(forged(certificate, set_at(("estimates", key, "reason"), "a proved bound")), f"estimates.{key}")
    assert_refuted(forged(certificate, lambda c: c["bounds"].__setitem__(key, value)), f"bounds.{key}")


# --- another design's name, retyped problem entries ------------------------------------------------

@pytest.mark.parametrize("other", [name for name in design_names() if name != DESIGN] + ["no-such-design"])
def test_relabelled_as_another_design_is_refused(certificate, other) -> None:
    content = forged(certificate, set_at(("design",), other))
    assert_untrusted(content)
    if other != "no-such-design":
        assert_refuted(content)


@pytest.mark.parametrize(("path", "value"), [
    (("problem", "graph", "adjacency", 0, 1), True),
    (("problem", "graph", "adjacency", 0, 1), "1"),
    (("problem", "graph", "pinning", 1), False),
    (("problem", "parameters", "K", 0, 0), "1.1"),
    (("problem", "arm", "M"), True),
    (("gains", "K", 0, 0), True),
])
def test_a_retyped_matrix_entry_is_refused(certificate, path, value) -> None:
    content = forged(certificate, set_at(path, value))
    assert_untrusted(content, ".".join(str(p) for p in path[:2]))
    assert_refuted(content)


def test_an_int_for_a_float_is_refuted_exactly(certificate) -> None:
    # 1 is a JSON number the schema admits; the stored problem must still be the spec's, types included
    content = forged(certificate, set_at(("problem", "graph", "adjacency", 0, 1), 1))
    assert_refuted(content, "problem")
