"""A delay-stability certificate is closed: verify re-derives every key it holds and refutes any other (issue 19).

Each forgery recomputes the digest the way the project does (:func:`compute_digest`), then is built
twice: with :meth:`Certificate.from_dict` (the schemas refuse it, naming the key) and with the
``Certificate`` constructor, which bypasses the schemas (verify refutes it, naming the key). The
probe of ../shared/probes/reliability.md F1 (an extra key under bounds, gains or checks) also runs
through ``design-gains verify``.
"""

from __future__ import annotations

import copy
import math
import sys
import tomllib
from pathlib import Path
from typing import Any, Callable

import pytest

from lmi_design.certificate import Certificate
from lmi_design.designs.delay_stability import MARGIN_CHECK, SCAN_REASON, DelayStabilitySpec, design, draft_certificate
from lmi_design.registry import example_text
from lmi_design.verify import verify

sys.path.insert(0, str(Path(__file__).resolve().parent))
from closed_forgery import (added_check, assert_refuted, check_entry, edited_entry_refuted,  # noqa: E402
                            extra_key_in_section_refused, f1_through_the_cli, forged, refused_both_ways,
                            relabelled_refused, set_at, verifies_and_reads_back, well_formed_extra_check_refuted)

A = [[-2.0, 0.0], [0.0, -0.9]]
AD = [[-1.0, 0.0], [-1.0, -1.0]]
#: Every kind of certificate the design writes, small: the embedded example, another inequality, two
#: delays (the exact margin is then an estimate without a number), no crossing at all (exact null),
#: norm-bounded uncertainty and an input bound (no exact margin is defined).
CONFIGS = {
    "example": tomllib.loads(example_text("delay-stability")),
    "jensen": {"system": {"A": A, "Ad": AD, "h": 1.0}, "lkf": {"inequality": "jensen"}},
    "two delays": {"system": {"A": A, "Ad": [AD, [[0.1, 0.0], [0.0, 0.1]]], "h": [1.0, 2.0]},
                   "lkf": {"inequality": "wirtinger"}},
    "delay-independent": {"system": {"A": [[-2.0, 0.0], [0.0, -2.0]], "Ad": [[0.5, 0.0], [0.0, 0.5]], "h": 1.0},
                          "lkf": {"inequality": "jensen"}},
    "uncertainty": {"system": {"A": A, "Ad": AD, "h": 1.0}, "lkf": {"inequality": "wirtinger"},
                    "uncertainty": {"E": [[0.2, 0.0], [0.0, 0.2]], "F0": [[1.0, 0.0], [0.0, 1.0]],
                                    "F_delayed": [[[1.0, 0.0], [0.0, 1.0]]]}},
    "input": {"system": {"A": A, "Ad": AD, "h": 1.0}, "lkf": {"inequality": "jensen"},
              "input": {"Bw": [[1.0, 0.0], [0.0, 1.0]], "G0": [[0.0, 0.0], [0.0, 0.0]],
                        "G_delayed": [[[0.2, 0.0], [0.0, 0.2]]]}},
}


@pytest.fixture(scope="module")
def certificates() -> dict[str, Certificate]:
    return {name: design(DelayStabilitySpec.from_dict(config)) for name, config in CONFIGS.items()}


@pytest.fixture(scope="module")
def certificate(certificates) -> Certificate:
    return certificates["example"]


@pytest.mark.parametrize("name", CONFIGS)
def test_every_kind_of_certificate_verifies_and_fits_the_schema(certificates, name: str) -> None:
    certificate = certificates[name]
    report = verifies_and_reads_back(certificate)
    # residuals are the solver's report; every condition's entry is exactly name, verdict, meaning
    assert all(set(c) == {"name", "verdict", "meaning"} for c in certificate.checks if c["name"] != MARGIN_CHECK)
    assert set(certificate.solver["residuals"]) == {c.name for c in report.conditions}


def test_what_the_exact_margin_becomes(certificates) -> None:
    def reference(name: str):
        return next((c for c in certificates[name].checks if c["name"] == MARGIN_CHECK), None)

    assert reference("example")["verdict"] == "PASS"
    assert reference("example")["value"] == {"certified": 4.0, "exact": pytest.approx(6.1725813712)}
    assert reference("delay-independent")["value"] == {"certified": 1.0, "exact": None}
    assert reference("two delays") is None
    assert certificates["two delays"].estimates == {"exact_delay_margin": {"value": None, "reason": SCAN_REASON}}
    for name in ("uncertainty", "input"):
        assert reference(name) is None and certificates[name].estimates == {}
    assert all(certificates[name].estimates == {} for name in ("example", "jensen", "delay-independent"))


_EXTRA: dict[str, tuple[Callable[[dict], Any], str]] = {
    "gains": (lambda c: c["gains"].update(K_extra=[[1.0e6, 0.0], [0.0, 1.0e6]]), "gains.K_extra"),
    "bounds": (lambda c: c["bounds"].update(max_delay_claimed=99.0), "bounds.max_delay_claimed"),
    "estimates": (lambda c: c["estimates"].update(margin_guess={"value": 9.0, "reason": "made up"}),
                  "estimates.margin_guess"),
    "problem": (lambda c: c["problem"]["system"].update(B=[[1.0], [0.0]]), "system.B"),
    "decision": (lambda c: c["decision"].update(Q1=[[1.0, 0.0], [0.0, 1.0]]), "Q1"),
    # checks and assumptions are lists: the extra key goes into an entry, which is then no longer the
    # entry the design writes (the message names the entry)
    "checks": (lambda c: c["checks"][0].update(proved=True), "checks.P>0"),
    "assumptions": (lambda c: c["assumptions"][0].update(proved=True), "assumptions"),
}


@pytest.mark.parametrize("section", _EXTRA)
def test_an_extra_key_is_refused_by_the_schema_and_refuted_by_verify(certificate, section: str) -> None:
    extra_key_in_section_refused(certificate, section, *_EXTRA[section])


@pytest.mark.parametrize("verdict", ["VERIFIED", "PASS"])
def test_a_made_up_check_entry_is_refused_and_refuted(certificate, verdict: str) -> None:
    content = forged(certificate, added_check(
        {"name": "robustness.max_delay", "value": 99.0, "verdict": verdict, "meaning": "made up, never checked"}))
    refused_both_ways(content, "checks", "checks.robustness.max_delay")


@pytest.mark.parametrize("entry", [
    {"name": "S2>0", "verdict": "VERIFIED", "meaning": "a second delay's condition"},  # no such condition here
    {"name": "Phi<0", "verdict": "VERIFIED", "meaning": "a second copy"},
    {"name": MARGIN_CHECK, "verdict": "PASS", "value": {"certified": 9.0, "exact": 99.0}, "meaning": "made up"},
])
@pytest.mark.parametrize("which", ["example", "two delays"])
def test_a_well_formed_extra_check_entry_is_refuted(certificates, entry: dict, which: str) -> None:
    # the schema admits these shapes and names; only verify can tell that nothing proves them
    well_formed_extra_check_refuted(certificates[which], entry)


@pytest.mark.parametrize(("edit", "named", "well_formed"), [
    (lambda c: _margin(c)["value"].update(exact=_margin(c)["value"]["exact"] * 1.01), MARGIN_CHECK, True),
    (lambda c: _margin(c)["value"].update(exact=_margin(c)["value"]["exact"] * (1 - 1e-6)), MARGIN_CHECK, True),
    (lambda c: _margin(c)["value"].update(certified=math.nextafter(4.0, 0.0)), MARGIN_CHECK, True),
    (lambda c: _margin(c).update(verdict="FAIL"), MARGIN_CHECK, True),
    (lambda c: _margin(c).update(meaning="a guarantee"), MARGIN_CHECK, True),
    (lambda c: c["checks"][-2].update(verdict="INCONCLUSIVE"), "checks.Phi<0", True),
    (lambda c: c["checks"][-2].update(verdict="PASS"), "checks.Phi<0", False),
    (lambda c: c["checks"][-2].update(value=-0.05), "checks.Phi<0", False),  # a residual is the solver's report
    (lambda c: c["estimates"].update(exact_delay_margin={"value": None, "reason": "made up"}),
     "estimates.exact_delay_margin", True),
])
def test_an_edited_check_entry_is_refuted(certificate, edit, named: str, well_formed: bool) -> None:
    edited_entry_refuted(certificate, edit, named, well_formed)


def _margin(content: dict) -> dict:
    return check_entry(content, MARGIN_CHECK)


def test_the_margin_compares_to_1e9_relative_and_everything_else_exactly(certificate) -> None:
    # the exact margin comes from eigenvalue solvers: another platform's last bits say the same
    content = forged(certificate, lambda c: _margin(c)["value"].update(
        exact=math.nextafter(_margin(c)["value"]["exact"], math.inf)))
    assert verify(Certificate(**content)).verified
    content = forged(certificate, lambda c: _margin(c)["value"].update(exact=6))  # an integer: not what is written
    assert_refuted(content, MARGIN_CHECK)


def test_the_estimate_without_number_is_recomputed_whole(certificates) -> None:
    content = forged(certificates["two delays"], lambda c: c["estimates"]["exact_delay_margin"].update(
        reason="measured 9.0 by hand"))
    assert_refuted(content, "estimates.exact_delay_margin")
    content = forged(certificates["two delays"], lambda c: c["estimates"].clear())
    assert_refuted(content, "estimates.exact_delay_margin")


def test_a_bound_one_ulp_larger_is_refuted(certificate) -> None:
    content = forged(certificate, lambda c: c["bounds"].update(certified_delay=[math.nextafter(4.0, math.inf)]))
    Certificate.from_dict(content)  # well-formed
    assert_refuted(content, "bounds.certified_delay")
    # the assumption restating the delays is recomputed whole as well
    content = forged(certificate, lambda c: c["assumptions"][0].update(value=[math.nextafter(4.0, math.inf)]))
    assert_refuted(content, "assumptions")


@pytest.mark.parametrize("other", ["containment-delay", "bipartite-switching", "no-such-design"])
def test_relabelled_as_another_design_is_refused_or_refuted(certificate, other: str) -> None:
    relabelled_refused(certificate, other, by_schema=True)


@pytest.mark.parametrize("entry", [True, "0", None, [0.0]])
def test_a_non_number_in_a_problem_matrix_is_refused_and_refuted(certificate, entry) -> None:
    content = forged(certificate, set_at(("problem", "system", "A", 0, 1), entry))
    refused_both_ways(content, "problem.system.A", "system.A[0][1]")


def test_a_retyped_problem_number_is_refuted(certificate) -> None:
    # an integer where the design writes a float: the problem is compared as JSON, types included
    content = forged(certificate, lambda c: c["problem"]["system"]["A"][0].__setitem__(1, 0))
    Certificate.from_dict(content)  # a number: the schema cannot tell
    assert_refuted(content, "problem")


@pytest.mark.parametrize("where", ["bounds", "gains", "checks"])
def test_probe_f1_through_the_cli(certificate, tmp_path, capsys, where: str) -> None:
    # ../shared/probes/scripts/forge_extra.py, then design-gains verify
    f1_through_the_cli(certificate, tmp_path, capsys, where)


def test_the_simulation_reads_the_margin_from_its_check(certificate) -> None:
    import sims.delay_stability as scenario

    assert scenario.MARGIN_CHECK == MARGIN_CHECK
    metrics = scenario.simulate_certificate(certificate, t_end=8.0).metrics
    assert metrics["exact_delay_margin"] == _margin(copy.deepcopy(certificate.to_dict()))["value"]["exact"]
    assert metrics["certified_delay"] == [4.0]


def test_a_kept_decision_is_reissued_for_another_problem(certificate) -> None:
    # design once (campaigns): the same P, S, R for a slightly smaller Ad, every other section re-derived
    config = copy.deepcopy(CONFIGS["example"])
    config["system"]["Ad"] = [[0.99 * v for v in row] for row in config["system"]["Ad"]]
    spec = DelayStabilitySpec.from_dict(config)
    reissued = draft_certificate(spec, certificate.decision, certificate.solver)
    assert verify(reissued).verified
    assert _margin(reissued.to_dict())["value"]["exact"] != _margin(certificate.to_dict())["value"]["exact"]
    # keeping the base's sections instead leaves a stale reference, which verify refutes
    stale = certificate.replace(problem=spec.to_dict())
    assert_refuted(stale.to_dict(), MARGIN_CHECK)
