"""A bipartite-switching certificate is closed: verify re-derives every key, and refutes any other (issue 19).

The certificate holds the problem, the stated constants Ξ0 … Ξ_λ and the bounds derived from them, the
exact conditions that prove the constants, the Theorem 1 verdicts and three INFO records (comparison
inequality, float64 constants, guarantee).  Every forgery below recomputes the digest
(tests/lmi_design/closed_forgery.py) and is presented to the reader (the closed schemas) and, past the
schemas, to verify itself.
"""

import math
import sys
import tomllib
from pathlib import Path

import pytest

from lmi_design.certificate import read_certificate, write_certificate
from lmi_design.designs import bipartite_switching as bs
from lmi_design.registry import design_names, example_text, get_design
from lmi_design.verify import condition_check, unchecked_keys, verify

sys.path.insert(0, str(Path(__file__).resolve().parent))
from closed_forgery import EXTRA_KEYS, assert_refuted, assert_untrusted, forged, set_at, ulp_edit  # noqa: E402

DESIGN = "bipartite-switching"
SHARED_WEIGHTS = Path(__file__).resolve().parents[2] / "lmi_design" / "examples" / \
    "bipartite_switching_shared_weights.toml"


def _spec(topologies_text: str | None = None) -> bs.BipartiteSwitchingSpec:
    return bs.spec_from_config(tomllib.loads(example_text(DESIGN)), topologies_text=topologies_text)


@pytest.fixture(scope="module")
def certificate():
    return bs.design(_spec())


@pytest.fixture(scope="module")
def shared_weights():
    return bs.design(_spec(SHARED_WEIGHTS.read_text(encoding="utf-8")))


# --- what the design writes is what verify re-derives ---------------------------------------------

@pytest.mark.parametrize("which", ["certificate", "shared_weights"])
def test_each_embedded_example_verifies_with_no_key_left_unchecked(which, request, tmp_path) -> None:
    cert = request.getfixturevalue(which)
    again = read_certificate(write_certificate(cert, tmp_path / "c.json"))  # both schemas accept it
    report = verify(again)
    assert report.verified, report.message
    assert all(c["holds"] for c in report.claims)
    rebuilt = get_design(DESIGN).rebuild(again)
    assert unchecked_keys(again, rebuilt, report.conditions) == []


def test_sections_hold_only_what_is_rederived(certificate) -> None:
    assert certificate.decision == {} and certificate.gains == {} and certificate.estimates == {}
    assert set(certificate.bounds) == {"Xi0", "Xi1", "Xi2", "Xi3", "Xi_lambda_min", "Tc_min", "Tf_max", "V_residual",
                                       "V_residual_before_switch", "eta_residual"}
    assert None not in certificate.bounds.values()
    conditions = {c.name: c for c in get_design(DESIGN).rebuild(certificate).conditions.conditions}
    checks = {c["name"]: c for c in certificate.checks}
    for name, condition in conditions.items():  # a matrix condition: exactly name, verdict, meaning
        assert checks[name] == condition_check(name, condition.meaning)
    others = set(checks) - set(conditions)
    assert others == {f"theorem1.{c.name}" for c in bs.analyse(_spec()).conditions} | {
        "comparison", "constants (float64)", "guarantee"}


def test_derived_bounds_are_rounded_up_from_their_float64_values(certificate) -> None:
    # Tc_min = ln Ξ0 / Ξ1 (ρ ≥ Ξ1 here) of the stated constants, padded by 1e-9 and rounded up to 12 digits
    b = certificate.bounds
    exact = math.log(b["Xi0"]) / b["Xi1"]
    assert exact < b["Tc_min"] <= exact * (1 + 2e-9) and len(repr(b["Tc_min"]).replace(".", "")) <= 12
    dwell = next(c for c in certificate.checks if c["name"] == "theorem1.dwell_time")
    assert dwell["value"]["values"]["ln(Xi0)/d1"] == b["Tc_min"]  # the gate and the bound are one number


# --- one extra key in each section ----------------------------------------------------------------

@pytest.mark.parametrize("section", sorted(EXTRA_KEYS))
def test_an_extra_key_is_refused_by_the_schema_and_refuted_by_verify(certificate, section) -> None:
    edit, name = EXTRA_KEYS[section]
    content = forged(certificate, edit)
    assert_untrusted(content, name if section != "assumptions" else "assumptions")
    assert_refuted(content, name)


@pytest.mark.parametrize(("entry", "named"), [
    ({"name": "theorem1.robustness", "verdict": "PASS", "value": {"margin": 99.0}, "meaning": "made up"},
     "checks.theorem1.robustness"),
    ({"name": "Xi>0 sigma9", "verdict": "VERIFIED", "meaning": "made up"}, "checks.Xi>0 sigma9"),
    ({"name": "comparison", "verdict": "INFO", "value": None, "meaning": "a second one"}, "comparison"),
])
def test_an_extra_check_entry_the_schema_admits_is_refuted(certificate, entry, named) -> None:
    content = forged(certificate, lambda c: c["checks"].append(entry))
    assert_refuted(content, named)


@pytest.mark.parametrize(("edit", "named"), [
    (lambda c: next(x for x in c["checks"] if x["name"] == "comparison")["value"].update(d4=2.3),
     "checks.comparison"),
    (lambda c: next(x for x in c["checks"] if x["name"] == "constants (float64)")["value"].update(Xi1=0.4),
     "checks.constants (float64)"),
    (lambda c: next(x for x in c["checks"] if x["name"] == "guarantee").update(value="V(t) = 0 for all t ≥ 1 s."),
     "checks.guarantee"),
    (lambda c: next(x for x in c["checks"] if x["name"] == "theorem1.rho")["value"]["values"].update(rho=0.6),
     "checks.theorem1.rho"),
    (lambda c: next(x for x in c["checks"] if x["name"] == "theorem1.rho").update(meaning="edited"),
     "checks.theorem1.rho"),
    # a matrix condition's entry carries no value (the solver's residuals belong in solver.residuals)
    (lambda c: next(x for x in c["checks"] if x["name"] == "Xi1 sigma2").update(value=0.01), "checks.Xi1 sigma2"),
])
def test_an_edited_check_entry_is_refuted(certificate, edit, named) -> None:
    assert_refuted(forged(certificate, edit), named)


# --- stored numbers one ulp off, on the unsafe side ------------------------------------------------

@pytest.mark.parametrize(("key", "up"), [
    ("Xi0", False), ("Xi3", False), ("Xi1", True), ("Xi2", True), ("Xi_lambda_min", True),  # constants
    ("Tc_min", False), ("Tf_max", False), ("V_residual", False), ("V_residual_before_switch", False),
    ("eta_residual", False),  # derived bounds: each an upper bound
])
def test_a_bound_one_ulp_on_the_unsafe_side_is_refuted(certificate, key, up) -> None:
    content = forged(certificate, ulp_edit("bounds", key, up))
    assert_refuted(content, f"bounds.{key}")  # the schemas admit any number: verify is what refuses it


# --- another design's name, retyped problem entries ------------------------------------------------

@pytest.mark.parametrize("other", [name for name in design_names() if name != DESIGN] + ["no-such-design"])
def test_relabelled_as_another_design_is_refused(certificate, other) -> None:
    content = forged(certificate, set_at(("design",), other))
    assert_untrusted(content)
    if other != "no-such-design":
        assert_refuted(content)


@pytest.mark.parametrize("value", [True, "1.0", 1])
def test_a_retyped_edge_weight_is_refused(certificate, value) -> None:
    content = forged(certificate, set_at(("problem", "topologies", "topology", 0, "edges", 0, 2), value))
    if value == 1:  # an int is a JSON number: the schema admits it, the exact problem claim does not
        assert_refuted(content, "problem")
        return
    assert_untrusted(content, "problem.topologies.topology.0.edges.0")
    assert_refuted(content)


@pytest.mark.parametrize(("path", "value"), [(("problem", "parameters", "alpha"), True),
                                             (("problem", "parameters", "dwell_time"), "6.0"),
                                             (("problem", "topologies", "followers"), 8.5)])
def test_a_retyped_parameter_is_refused(certificate, path, value) -> None:
    content = forged(certificate, set_at(path, value))
    assert_untrusted(content, ".".join(path[:3]))
    assert_refuted(content)
