"""The ``design-gains`` CLI: exit codes, messages naming the field, no partial files."""

import json
import subprocess
import sys

import pytest

from lmi_design.cli import main
from lmi_design.registry import design_names, get_design


def run(args, capsys):
    code = main(args)
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def test_list_and_example(capsys) -> None:
    code, out, _ = run(["list"], capsys)
    assert code == 0 and "delay-stability" in out
    names = design_names()
    lines = out.splitlines()
    assert len(lines) == len(names)
    # One design a line; the name column is the longest name and two spaces, so no name runs into its
    # summary (it read "attitude-selftriggeredfixed-time" with a 20-character column).
    width = max(map(len, names)) + 2
    for line, name in zip(lines, names):
        assert line.startswith(name) and line[len(name):width].strip() == ""
        assert line[width:] == get_design(name).summary
    code, out, _ = run(["example", "delay-stability"], capsys)
    assert code == 0 and "[system]" in out and "Ad" in out


def test_design_then_verify(tmp_path, capsys) -> None:
    cert = tmp_path / "c.json"
    code, out, _ = run(["delay-stability", "--out", str(cert), "--json"], capsys)
    assert code == 0
    payload = json.loads(out)
    assert payload["status"] == "certified" and payload["bounds"]["certified_delay"] == [4.0]
    code, out, _ = run(["verify", str(cert), "--json"], capsys)
    assert code == 0 and json.loads(out)["verdict"] == "VERIFIED"


def test_max_delay_json(tmp_path, capsys) -> None:
    config = tmp_path / "c.toml"
    config.write_text(
        '[system]\nA = [[-2.0, 0.0], [0.0, -0.9]]\nAd = [[-1.0, 0.0], [-1.0, -1.0]]\nh = 4.0\n'
        '[lkf]\ninequality = "jensen"\n'
    )
    cert = tmp_path / "max.json"
    code, out, _ = run(["delay-stability", "--config", str(config), "--max-delay", "--json", "--out", str(cert)], capsys)
    assert code == 0
    payload = json.loads(out)
    assert 4.47 < payload["max_delay"] < 4.4722
    assert payload["exact_delay_margin"] == pytest.approx(6.1725, abs=1e-4)
    assert main(["verify", str(cert)]) == 0


@pytest.mark.parametrize(
    ("toml", "field"),
    [
        ('[system]\nA = [[1.0, 2.0, 3.0]]\nAd = [[1.0]]\nh = 1.0\n', "system.A"),
        ('[system]\nA = [[-1.0]]\nAd = [[0.5]]\nh = -1.0\n', "system.h"),
        ('[system]\nA = [[-1.0]]\nAd = [[0.5]]\nh = "one"\n', "system.h"),
        ('[system]\nA = [[-1.0]]\nAd = [[0.5]]\n', "system.h"),
        ('[system]\nA = [[-1.0]]\nAd = [[0.5]]\nh = 1.0\nQ = 3\n', "system.Q"),
        ('[system]\nA = [[-1.0]]\nAd = [[0.5]]\nh = 1.0\n[lkf]\ninequality = "jenson"\n', "lkf.inequality"),
        ('[system]\nA = [[-1.0]]\nAd = [[0.5]]\nh = 1.0\n[lkf]\ninequality = "bessel-legendre"\norder = -2\n', "lkf.order"),
        ('[system]\nA = [[-1.0]]\nAd = [[0.5, 1.0]]\nh = 1.0\n', "system.Ad[0]"),
        ('[system\nA = 1', "--config"),
    ],
)
def test_bad_input_exits_2_naming_the_field(tmp_path, capsys, toml: str, field: str) -> None:
    config = tmp_path / "bad.toml"
    config.write_text(toml)
    out_file = tmp_path / "never.json"
    code, out, err = run(["delay-stability", "--config", str(config), "--out", str(out_file)], capsys)
    assert code == 2
    assert field in err
    assert not out_file.exists()
    assert not list(tmp_path.glob("*.tmp"))


def test_infeasible_exits_1_without_file(tmp_path, capsys) -> None:
    config = tmp_path / "c.toml"
    config.write_text('[system]\nA = [[-2.0, 0.0], [0.0, -0.9]]\nAd = [[-1.0, 0.0], [-1.0, -1.0]]\nh = 7.0\n')
    out_file = tmp_path / "c.json"
    code, _, err = run(["delay-stability", "--config", str(config), "--out", str(out_file)], capsys)
    assert code == 1 and "not certified" in err
    assert not out_file.exists()


def test_verify_bad_files(tmp_path, capsys) -> None:
    # JSON that no design wrote is refuted (exit 1); a file that cannot be read is bad input (exit 2).
    bad = tmp_path / "bad.json"
    bad.write_text("[]")
    code, out, _ = run(["verify", str(bad)], capsys)
    assert code == 1 and out.startswith("REFUTED") and "expected a JSON object" in out
    code, _, err = run(["verify", str(tmp_path / "missing.json")], capsys)
    assert code == 2 and "missing.json" in err and "cannot be read" in err


def test_verify_tampered_digest_exits_1(tmp_path, capsys) -> None:
    cert = tmp_path / "c.json"
    assert main(["delay-stability", "--out", str(cert), "--quiet"]) == 0
    capsys.readouterr()
    content = json.loads(cert.read_text())
    content["decision"]["R1"][0][0] = -1.0
    cert.write_text(json.dumps(content))
    code, out, _ = run(["verify", str(cert), "--json"], capsys)
    assert code == 1 and json.loads(out)["verdict"] == "REFUTED"


def test_unknown_solver_is_exit_2(capsys) -> None:
    with pytest.raises(SystemExit) as info:
        main(["delay-stability", "--solver", "mosek"])
    assert info.value.code == 2


def test_console_script_entry_point(tmp_path) -> None:
    result = subprocess.run(
        [sys.executable, "-m", "lmi_design.cli", "list"], capture_output=True, text=True, check=False
    )
    assert result.returncode == 0 and "delay-stability" in result.stdout
