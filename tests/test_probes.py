"""The reliability probes of issue 19 (shared/probes/reliability.md) that no other test file pins.

Each case runs the CLI in-process as the probe did. The other cases live beside the code they
concern: F1 in tests/lmi_design/test_closed_*.py (and below, across designs), F2 and N1 in
test_exact_budget.py, F3, F5, F8, F11, F13 and F17 in test_config_validation.py, F6, F14, F16 and
F20c in test_campaign_inputs.py, F7, F9, F10, F18, F19, F20a and F20b in test_cli_reliability.py.
"""

from __future__ import annotations

import json
import time

import pytest

from lmi_design.certificate import compute_digest
from lmi_design.cli import main
from lmi_design.registry import design_names, example_text

_EXTRA = {
    "bounds": lambda c: c["bounds"].__setitem__("max_delay_claimed", 99.0),
    "gains": lambda c: c["gains"].__setitem__("K_extra", [[1.0e6, 0.0], [0.0, 1.0e6]]),
    "checks": lambda c: c["checks"].append({"name": "robustness.max_delay", "value": 99.0, "verdict": "VERIFIED",
                                            "meaning": "made-up, never checked"}),
}
_NAMED = {"bounds": "max_delay_claimed", "gains": "K_extra", "checks": "robustness.max_delay"}


def _run(args: list[str], capsys) -> tuple[int, str]:
    code = main(args)
    captured = capsys.readouterr()
    return code, captured.out + captured.err


@pytest.mark.slow
@pytest.mark.parametrize("where", sorted(_EXTRA))
@pytest.mark.parametrize("design", design_names())
def test_f1_one_extra_key_with_the_digest_recomputed_is_refuted_naming_it(design, where, design_certificates,
                                                                          tmp_path, capsys) -> None:
    content = design_certificates[design].to_dict()
    _EXTRA[where](content)
    content["digest"] = compute_digest(content)
    path = tmp_path / "forged.json"
    path.write_text(json.dumps(content, indent=1))
    code, out = _run(["verify", str(path)], capsys)
    assert code == 1 and out.startswith("REFUTED") and _NAMED[where] in out.splitlines()[0], out[:400]


@pytest.mark.slow
def test_f4_a_certificate_past_the_size_limit_is_refused_before_it_is_parsed(design_certificates, tmp_path,
                                                                             capsys) -> None:
    content = design_certificates["delay-stability"].to_dict()
    content["bounds"]["padding"] = [0.123456789] * 1_000_000  # 13 MB, under the 16 MiB default
    content["digest"] = compute_digest(content)
    path = tmp_path / "big.json"
    path.write_text(json.dumps(content))
    start = time.perf_counter()
    code, out = _run(["verify", str(path), "--max-file-size", "1000000"], capsys)
    assert code == 2 and "--max-file-size" in out and "Traceback" not in out
    assert time.perf_counter() - start < 2.0
    code, out = _run(["verify", str(path)], capsys)  # a list of 1e6 numbers is past max_rows
    assert code == 2 and "bounds.padding" in out and "--max-rows" in out
    code, out = _run(["verify", str(path), "--max-rows", "2000000"], capsys)  # read: the numbers are named
    assert code == 1 and "bounds.padding" in out.splitlines()[0]


@pytest.mark.parametrize("where", ["top", "nested"])
def test_f12_a_repeated_json_key_is_refuted(where, design_certificates, tmp_path, capsys) -> None:
    text = json.dumps(design_certificates["delay-stability"].to_dict(), indent=2)
    anchor = '"design"' if where == "top" else '"inequality"'
    index = text.index(anchor)
    duplicate = '"design": "bipartite-switching",\n  ' if where == "top" else '"inequality": "jensen", '
    path = tmp_path / "dup.json"
    path.write_text(text[:index] + duplicate + text[index:])
    code, out = _run(["verify", str(path)], capsys)
    assert code == 1 and out.startswith("REFUTED") and "duplicate key" in out


def test_f12_a_repeated_key_in_a_config_is_exit_2(tmp_path, capsys) -> None:
    path = tmp_path / "dup.toml"
    path.write_text(example_text("delay-stability") + "\n[system]\nh = 2.0\n")
    code, out = _run(["delay-stability", "--config", str(path), "--out", str(tmp_path / "c.json")], capsys)
    assert code == 2 and "invalid TOML" in out and not (tmp_path / "c.json").exists()


def test_f15_a_negative_dt_is_refused_when_the_config_is_read(tmp_path, capsys) -> None:
    text = "\n".join("dt = -1.0" if line.startswith("dt = ") else line
                     for line in example_text("attitude-selftriggered").splitlines())
    path = tmp_path / "dt.toml"
    path.write_text(text + "\n")
    start = time.perf_counter()
    code, out = _run(["attitude-selftriggered", "--config", str(path), "--out", str(tmp_path / "c.json")], capsys)
    assert code == 2 and "simulation.dt" in out and time.perf_counter() - start < 5.0


# --- found by the long fuzz run (tests/test_fuzz_inputs.py, NETCONTROL_FUZZ_EXAMPLES=1200) ---------------

def _config_with(design: str, start: str, line: str, tmp_path) -> str:
    lines = example_text(design).splitlines()
    index = next(i for i, text in enumerate(lines) if text.startswith(start))
    path = tmp_path / "fuzzed.toml"
    path.write_text("\n".join(lines[:index] + [line] + lines[index + 1:]) + "\n")
    return str(path)


def test_fuzz_a_tiny_alpha_is_not_certified_rather_than_a_complex_power(tmp_path, capsys) -> None:
    # α = 1e-100 made Ξ2 negative (numerically), and Ξ2^a complex: an internal error (exit 3) before
    config = _config_with("bipartite-switching", "alpha = ", "alpha = 1e-100", tmp_path)
    code, out = _run(["bipartite-switching", "--config", config, "--out", str(tmp_path / "c.json")], capsys)
    assert code == 1 and "xi2_positive" in out and not (tmp_path / "c.json").exists()


@pytest.mark.slow
def test_fuzz_a_plant_without_a_riccati_solution_is_not_certified(tmp_path, capsys) -> None:
    # A[0][0] = 2^63 left scipy's CARE solver without a finite solution: LinAlgError, exit 3 before
    config = _config_with("containment-delay", "A = ", "A = [[9223372036854775808, 1.6], [-1.6, 0.0]]", tmp_path)
    code, out = _run(["containment-delay", "--config", config, "--out", str(tmp_path / "c.json"), "--quiet"], capsys)
    assert code == 1 and "Riccati" in out and not (tmp_path / "c.json").exists()


def test_fuzz_sinusoid_terms_that_are_not_a_list_are_named(tmp_path, capsys) -> None:
    # {"constant": 0.0, "terms": 1e-308} was a TypeError ('float' object is not iterable), exit 3 before
    from stability.errors import SpecError
    from stability.sinusoids import SinusoidSum

    with pytest.raises(SpecError, match="terms: expected a list"):
        SinusoidSum.from_dict({"constant": 0.0, "terms": 1e-308})


def test_fuzz_a_tiny_exponent_a_leaves_the_residual_set_to_the_other_candidate(tmp_path, capsys) -> None:
    # a = 1e-100 made (d4/((1-chi) d2))^(1/a) overflow (OverflowError, then decimal.Overflow): exit 3 before.
    # That candidate of the min is unbounded, so the residual set is the other one's.
    config = _config_with("bipartite-switching", "a = ", "a = 1e-100", tmp_path)
    out_file = tmp_path / "c.json"
    code, out = _run(["bipartite-switching", "--config", config, "--out", str(out_file)], capsys)
    assert code == 0 and "Traceback" not in out
    assert main(["verify", str(out_file)]) == 0
    bounds = json.loads(out_file.read_text())["bounds"]
    assert 0 < bounds["V_residual_before_switch"] < float("inf")


def test_fuzz_an_exponent_b_whose_powers_overflow_is_exit_2(tmp_path, capsys) -> None:
    # b = 1e100 made ν^b overflow inside Theorem 1 (OverflowError, exit 3 before)
    config = _config_with("bipartite-switching", "b = ", "b = 1e100", tmp_path)
    code, out = _run(["bipartite-switching", "--config", config, "--out", str(tmp_path / "c.json")], capsys)
    assert code == 2 and "parameters" in out and "overflow" in out and not (tmp_path / "c.json").exists()
