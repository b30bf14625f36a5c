"""A containment-delay certificate is closed: verify re-derives every key it holds and refutes any other (issue 19).

The design of the embedded examples takes 16–50 s, so most tests use two followers and one leader
with two states and fixed gains (a tenth of a second); the embedded examples are checked in the slow
test at the end. Each forgery recomputes the digest (:func:`compute_digest`) and is built twice: with
:meth:`Certificate.from_dict` (the schemas refuse it, naming the key) and with the ``Certificate``
constructor, which bypasses the schemas (verify refutes it, naming the key).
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
from lmi_design.designs.containment_delay import STATED_CONSTANTS, ContainmentDelaySpec, design, draft_certificate
from lmi_design.registry import example_text, get_design
from lmi_design.verify import verify

sys.path.insert(0, str(Path(__file__).resolve().parent))
from closed_forgery import (added_check, assert_refuted, assert_untrusted, bound_one_ulp_lower_refuted,  # noqa: E402
                            edited_entry_refuted, extra_key_in_section_refused, f1_through_the_cli, forged,
                            refused_both_ways, relabelled_refused, set_at, verifies_and_reads_back,
                            well_formed_extra_check_refuted)

SMALL = {
    "system": {"A": [[-1.0, 0.5], [-0.5, -1.0]], "B": [[1.0], [2.0]], "C": [[1.0, 1.0]],
               "D": [[0.1, 0.0], [0.0, 0.1]]},
    "uncertainty": {"E": [[0.1, 0.0], [0.0, 0.1]], "F1": [[0.05, 0.0], [0.0, 0.05]], "F2": [[0.05], [0.05]]},
    "nonlinearity": {"kind": "sin", "gain": 0.5, "lipschitz": 0.5},
    "delays": {"tau1": 0.1, "tau2": 0.1},
    "network": {"followers": 2, "leaders": 1, "edges": [[1, 3, 1.0], [2, 1, 1.0]]},
    "design": {"lyapunov": "blocks", "G1": [[0.0, 0.0]], "G2": [[0.0], [0.0]], "leader_spread": 2.0},
    "simulation": {"t_end": 1.0},
}


def _config(**design_options) -> dict:
    config = copy.deepcopy(SMALL)
    config["design"].update(design_options)
    return {section: {k: v for k, v in table.items() if v is not None} for section, table in config.items()}


#: Every Lyapunov form and multiplier (their decision variables differ), the synthesis (its history
#: goes to solver.synthesis) and no leader spread (no containment_radius).
CONFIGS = {
    "blocks": _config(),
    "full, full multiplier": _config(lyapunov="full", multiplier="full"),
    "paper, scalar multiplier": _config(lyapunov="paper", multiplier="scalar"),
    "synthesis": _config(G1=None, G2=None, lyapunov="full", iterations=1),
    "no leader spread": _config(leader_spread=None),
}


@pytest.fixture(scope="module")
def certificates() -> dict[str, Certificate]:
    return {name: design(ContainmentDelaySpec.from_dict(config)) for name, config in CONFIGS.items()}


@pytest.fixture(scope="module")
def certificate(certificates) -> Certificate:
    return certificates["blocks"]


@pytest.mark.parametrize("name", CONFIGS)
def test_every_kind_of_certificate_verifies_and_fits_the_schema(certificates, name: str) -> None:
    certificate = certificates[name]
    report = verifies_and_reads_back(certificate)
    names = [c["name"] for c in certificate.checks]
    assert names == [c.name for c in report.conditions] + ["guarantee"]  # P>rho and transient included
    assert all(set(c) == {"name", "verdict", "meaning"} for c in certificate.checks[:-1])
    assert certificate.estimates == {}
    assert ("containment_radius" in certificate.bounds) == (name != "no leader spread")


def test_the_history_and_the_residuals_are_the_solvers_report(certificates) -> None:
    synthesis = certificates["synthesis"].solver["synthesis"]
    assert [entry["step"] for entry in synthesis][:1] == ["A"] and all("margin" in entry for entry in synthesis)
    assert certificates["blocks"].solver["synthesis"] == [
        {"step": "A", "margin": certificates["blocks"].solver["margin"], "gains": "fixed"}]
    for certificate in certificates.values():
        assert not {"synthesis", "residuals"} & {c["name"] for c in certificate.checks}


def test_the_bounds_are_rounded_up_from_the_exact_formulas(certificate) -> None:
    from fractions import Fraction

    b = certificate.bounds
    gamma = Fraction(certificate.decision["gamma_disturbance"][0][0])
    kappa2 = gamma / (2 * Fraction(b["decay_rate"]) * Fraction(b["lyapunov_floor"]))
    assert Fraction(b["ultimate_gain"]) ** 2 >= kappa2 > Fraction(b["ultimate_gain"] * (1 - 1e-5)) ** 2
    assert Fraction(b["transient_gain"]) ** 2 >= Fraction(b["transient_constant"]) / Fraction(b["lyapunov_floor"])
    assert Fraction(b["radius_per_leader_spread"]) ** 2 >= Fraction(b["ultimate_gain"]) ** 2 * 2 * Fraction(0.5) ** 2
    assert Fraction(b["containment_radius"]) >= Fraction(b["radius_per_leader_spread"]) * 2
    assert all(len(repr(b[key]).replace(".", "").strip("0")) <= 6 for key in ("ultimate_gain", "transient_gain"))


_EXTRA: dict[str, tuple[Callable[[dict], Any], str]] = {
    "gains": (lambda c: c["gains"].update(K_extra=[[1.0e6, 0.0], [0.0, 1.0e6]]), "gains.K_extra"),
    "bounds": (lambda c: c["bounds"].update(max_delay_claimed=99.0), "bounds.max_delay_claimed"),
    "estimates": (lambda c: c["estimates"].update(hull_entry_time={"value": 3.0, "reason": "made up"}),
                  "estimates.hull_entry_time"),
    "problem": (lambda c: c["problem"]["design"].update(colour="blue"), "design.colour"),
    "decision": (lambda c: c["decision"].update(Q1=[[1.0]]), "Q1"),
    # checks and assumptions are lists: the extra key goes into an entry (the message names the entry)
    "checks": (lambda c: c["checks"][0].update(proved=True), "checks.P_e>0"),
    "assumptions": (lambda c: c["assumptions"][0].update(proved=True), "assumptions"),
}


@pytest.mark.parametrize("section", _EXTRA)
def test_an_extra_key_is_refused_by_the_schema_and_refuted_by_verify(certificate, section: str) -> None:
    extra_key_in_section_refused(certificate, section, *_EXTRA[section])


@pytest.mark.parametrize("verdict", ["VERIFIED", "PASS", "INFO"])
def test_a_made_up_check_entry_is_refused_and_refuted(certificate, verdict: str) -> None:
    content = forged(certificate, added_check(
        {"name": "robustness.max_delay", "value": 99.0, "verdict": verdict, "meaning": "made up, never checked"}))
    refused_both_ways(content, "checks", "checks.robustness.max_delay")


@pytest.mark.parametrize("entry", [
    {"name": "S1_obs>0", "verdict": "VERIFIED", "meaning": "a condition of another form"},
    {"name": "P>rho", "verdict": "VERIFIED", "meaning": "a second copy"},
    {"name": "guarantee", "verdict": "INFO", "value": "‖β(t)‖ → 0", "meaning": "a second guarantee"},
])
def test_a_well_formed_extra_check_entry_is_refuted(certificates, entry: dict) -> None:
    well_formed_extra_check_refuted(certificates["full, full multiplier"], entry)


@pytest.mark.parametrize(("edit", "named", "well_formed"), [
    (lambda c: c["checks"][-1].update(value=c["checks"][-1]["value"] + " (and asymptotic)"), "checks.guarantee",
     True),
    (lambda c: c["checks"][-1].update(meaning="a guarantee of more"), "checks.guarantee", True),
    (lambda c: c["checks"].pop(), "checks.guarantee", True),
    (lambda c: c["checks"][-2].update(verdict="INCONCLUSIVE"), "checks.transient", True),
    (lambda c: c["checks"][-2].update(value=-0.05), "checks.transient", False),  # residuals are the solver's
    (lambda c: c["checks"].append({"name": "synthesis", "verdict": "INFO", "value": [], "meaning": "history"}),
     "checks.synthesis", False),  # where version 1.0 kept the history
])
def test_an_edited_check_entry_is_refuted(certificate, edit, named: str, well_formed: bool) -> None:
    edited_entry_refuted(certificate, edit, named, well_formed)


@pytest.mark.parametrize("key", ["transient_gain", "ultimate_gain", "radius_per_leader_spread", "containment_radius"])
def test_a_bound_one_ulp_smaller_is_refuted(certificate, key: str) -> None:
    bound_one_ulp_lower_refuted(certificate, key)


@pytest.mark.parametrize(("key", "value"), [("tau2", math.nextafter(0.1, 1.0)), ("tau1", 0.2),
                                            ("decay_rate", math.nextafter(0.02, 1.0))])
def test_a_restated_parameter_must_be_the_problems(certificate, key: str, value: float) -> None:
    assert_refuted(forged(certificate, lambda c: c["bounds"].update({key: value})), f"bounds.{key}")


def test_the_stated_constants_are_proved_by_their_conditions(certificate) -> None:
    report = verify(certificate)
    claims = {c["name"]: c for c in report.claims}
    for key, condition in STATED_CONSTANTS.items():
        assert claims[f"bounds.{key}"]["recomputed"] == f"proved by the condition {condition}"
    # ρ above λmin(P): the floor's condition fails; c below λmax(P + Σ h S): the ceiling's fails
    assert_refuted(forged(certificate, lambda c: c["bounds"].update(
        lyapunov_floor=c["bounds"]["lyapunov_floor"] * 2)), "P>rho")
    assert_refuted(forged(certificate, lambda c: c["bounds"].update(
        transient_constant=c["bounds"]["transient_constant"] / 2)), "transient")
    for bad in (0.0, -1.0, 1, "1.0", None):
        content = forged(certificate, set_at(("bounds", "lyapunov_floor"), bad))
        assert_refuted(content, "bounds.lyapunov_floor")
        if bad != 1:  # JSON cannot tell 1 from 1.0; verify wants the float the design writes
            assert_untrusted(content, "lyapunov_floor")


def test_gains_are_the_decisions(certificate) -> None:
    def bump(content: dict, section: str) -> None:
        content[section]["G1"][0][0] = 0.01

    assert_refuted(forged(certificate, lambda c: bump(c, "gains")), "gains.G1")
    assert_refuted(forged(certificate, lambda c: bump(c, "decision")), "gains.G1")


@pytest.mark.parametrize("other", ["delay-stability", "bipartite-switching"])
def test_relabelled_as_another_design_is_refused_or_refuted(certificate, other: str) -> None:
    relabelled_refused(certificate, other, by_schema=True)


@pytest.mark.parametrize("entry", [True, "0", None])
@pytest.mark.parametrize("matrix", [("system", "A"), ("uncertainty", "E")])
def test_a_non_number_in_a_problem_matrix_is_refused_and_refuted(certificate, entry, matrix) -> None:
    section, name = matrix
    content = forged(certificate, set_at(("problem", section, name, 0, 1), entry))
    refused_both_ways(content, f"problem.{section}.{name}", f"{section}.{name}")


def test_a_retyped_problem_number_is_refuted(certificate) -> None:
    content = forged(certificate, lambda c: c["problem"]["network"].update(followers=2.0))
    assert_refuted(content, "problem")


@pytest.mark.parametrize("where", ["bounds", "gains", "checks"])
def test_probe_f1_through_the_cli(certificate, tmp_path, capsys, where: str) -> None:
    # ../shared/probes/scripts/forge_extra.py, then design-gains verify
    f1_through_the_cli(certificate, tmp_path, capsys, where)


@pytest.mark.slow
@pytest.mark.parametrize("example", sorted(get_design("containment-delay").examples))
def test_the_embedded_examples_are_closed(example: str) -> None:
    certificate = design(ContainmentDelaySpec.from_dict(tomllib.loads(example_text("containment-delay", example))))
    verifies_and_reads_back(certificate)
    content = forged(certificate, lambda c: c["bounds"].update(max_delay_claimed=99.0))
    refused_both_ways(content, "bounds.max_delay_claimed", "bounds.max_delay_claimed")


def test_a_kept_decision_is_reissued_for_another_problem(certificate) -> None:
    # design once (campaigns): the same gains and LKF matrices for other initial states and a shorter
    # τ1, every other section (c_T and the bounds after it, the restated delays) re-derived
    config = copy.deepcopy(CONFIGS["blocks"])
    config["simulation"]["x0"] = [[1.0, 0.0], [0.0, 1.0], [2.0, 2.0]]
    config["delays"]["tau1"] = 0.05
    reissued = draft_certificate(ContainmentDelaySpec.from_dict(config), certificate.decision, certificate.solver)
    assert verify(reissued).verified, verify(reissued).message
    assert reissued.bounds["tau1"] == 0.05 and reissued.gains == certificate.gains
    assert reissued.bounds["transient_constant"] <= certificate.bounds["transient_constant"]
