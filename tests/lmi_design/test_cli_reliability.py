"""The CLI under bad input, bad places to write and interruptions (issue 19; ../shared/probes/reliability.md).

Every case runs in-process through :func:`lmi_design.cli.main`. The property each time: the exit code
says what happened (2 bad input, 3 internal error, 130 interrupted), stderr holds one line naming the
field or the flag and no traceback, and no file is left behind but a complete one.
"""

from __future__ import annotations

import json
import os
import signal
import stat
import subprocess
import sys
from pathlib import Path
from types import SimpleNamespace

import pytest

from lmi_design import cli
from lmi_design.certificate import read_certificate
from lmi_design.cli import main
from lmi_design.registry import example_text
from stability import limits
from stability.files import atomic_write
from stability.limits import DEFAULT_LIMITS, FLAGS

SMALL = ('[system]\nA = [[-2.0, 0.0], [0.0, -0.9]]\nAd = [[-1.0, 0.0], [-1.0, -1.0]]\nh = 1.0\n'
         '[lkf]\ninequality = "jensen"\n')


def run(args, capsys):
    code = main(args)
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def one_line(err: str) -> str:
    """The single line of a failed command's stderr (asserting there is only one, and no traceback)."""
    assert "Traceback" not in err
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    return lines[0]


def entries(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir())


@pytest.fixture(scope="module")
def certificate(tmp_path_factory) -> Path:
    """A delay-stability certificate of the small config (about a second)."""
    folder = tmp_path_factory.mktemp("cert")
    (folder / "small.toml").write_text(SMALL)
    path = folder / "small.json"
    assert main(["delay-stability", "--config", str(folder / "small.toml"), "--out", str(path), "--quiet"]) == 0
    return path


# --- F7: bytes that are not UTF-8 ------------------------------------------------------------------


def test_f7_config_not_utf8_names_the_file_and_the_offset(tmp_path, capsys) -> None:
    text = example_text("delay-stability").encode()
    config = tmp_path / "ds.toml"
    config.write_bytes(text + b"# caf\xe9\n")
    out = tmp_path / "f7.json"
    code, _, err = run(["delay-stability", "--config", str(config), "--out", str(out), "--quiet"], capsys)
    line = one_line(err)
    assert code == 2
    assert f"--config {str(config)!r}: not valid UTF-8 (byte 0xe9 at offset {len(text) + 5})" in line
    assert entries(tmp_path) == ["ds.toml"]


def test_f7_certificate_not_utf8_is_exit_2(certificate, tmp_path, capsys) -> None:
    data = certificate.read_bytes()
    at = data.index(b'"jensen"') + len(b'"jensen')
    forged = tmp_path / "f7cert.json"
    forged.write_bytes(data[:at] + b"\xff" + data[at:])
    for command in (["verify", str(forged)], ["simulate", str(forged), "--out", str(tmp_path / "run")]):
        code, out, err = run(command, capsys)
        assert code == 2 and out == ""
        assert f"not valid UTF-8 (byte 0xff at offset {at})" in one_line(err)
    assert entries(tmp_path) == ["f7cert.json"]


def test_f7_topologies_and_campaign_not_utf8(tmp_path, capsys) -> None:
    topologies = tmp_path / "t.toml"
    topologies.write_bytes(b"followers = 2\n# \xff\n")
    code, _, err = run(["bipartite-switching", "--topologies", str(topologies), "--out", str(tmp_path / "b.json"),
                        "--quiet"], capsys)
    assert code == 2 and f"--topologies {str(topologies)!r}: not valid UTF-8 (byte 0xff at offset 16)" in one_line(err)
    campaign = tmp_path / "c.toml"
    campaign.write_bytes(b'[campaign]\nname = "caf\xe9"\n')
    code, _, err = run(["sweep", str(campaign), "--out", str(tmp_path / "c-out"), "--quiet"], capsys)
    assert code == 2 and "not valid UTF-8 (byte 0xe9 at offset 22)" in one_line(err) and str(campaign) in err
    assert entries(tmp_path) == ["c.toml", "t.toml"]


# --- F9: huge integers, deep nesting, overflow ---------------------------------------------------------


@pytest.mark.parametrize(
    ("value", "words"),
    [
        # The words are the reader's (stability.limits); what the CLI owes is exit 2, one line, the file
        # and the field or the flag.
        ("1" + "0" * 400, ["system.h", "digits", "--max-digits"]),
        ("1" + "0" * 5000, ["digits"]),  # past Python's own 4300 digits: refused by the parser
        ("1e400", ["1e400"]),
        ("1e308", ["system.h", "1e+308", "--max-magnitude"]),
    ],
)
def test_f9_huge_numbers_are_exit_2(tmp_path, capsys, value: str, words: list[str]) -> None:
    config = tmp_path / "f9.toml"
    config.write_text(example_text("delay-stability").replace("\nh = 4.0", f"\nh = {value}", 1))
    assert f"h = {value}" in config.read_text()
    code, _, err = run(["delay-stability", "--config", str(config), "--out", str(tmp_path / "f9.json"),
                        "--quiet"], capsys)
    line = one_line(err)
    assert code == 2 and str(config) in line
    for word in words:
        assert word in line
    assert entries(tmp_path) == ["f9.toml"]


def test_f9_deep_toml_is_exit_2_in_one_line(tmp_path, capsys) -> None:
    # 3000 nested arrays: tomllib recursed into a RecursionError with thousands of traceback lines.
    config = tmp_path / "deep.toml"
    config.write_text("x = " + "[" * 3000 + "]" * 3000 + "\n" + example_text("delay-stability"))
    code, _, err = run(["delay-stability", "--config", str(config), "--quiet"], capsys)
    line = one_line(err)
    assert code == 2 and "nesting depth" in line and "--max-depth" in line and len(line) < 300
    # 40 levels parse, and the limit (32) names the field.
    config.write_text("x = " + "[" * 40 + "]" * 40 + "\n" + example_text("delay-stability"))
    code, _, err = run(["delay-stability", "--config", str(config), "--quiet"], capsys)
    line = one_line(err)
    assert code == 2 and "x[0][0]" in line and "32" in line and "--max-depth" in line


# --- the limit flags --------------------------------------------------------------------------------


INPUT_COMMANDS = (["verify", "c.json"], ["simulate", "c.json"], ["sweep", "c.toml"], ["delay-stability"],
                  ["containment-delay"], ["bipartite-switching"], ["consensus-asde"], ["attitude-selftriggered"],
                  ["formation-uav-ugv"])


@pytest.mark.parametrize("command", INPUT_COMMANDS, ids=lambda c: c[0])
def test_every_input_command_takes_every_limit_flag(command) -> None:
    parser = cli.build_parser()
    values = {name: (2.0 if name == "max_magnitude" else 7) for name in FLAGS}
    argv = list(command)
    for name, flag in FLAGS.items():
        argv += [flag, str(values[name])]
    args = parser.parse_args(argv)
    assert {name: getattr(args, name) for name in FLAGS} == values


@pytest.mark.parametrize(
    ("flag", "value", "words"),
    [
        ("--max-agents", "0", "expected an integer >= 1, got 0"),
        ("--max-agents", "-5", "expected an integer >= 1, got -5"),
        ("--max-states", "1.5", "expected an integer >= 1, got '1.5'"),
        ("--max-file-size", "16M", "expected an integer >= 1, got '16M'"),
        ("--max-depth", "", "expected an integer >= 1, got ''"),
        ("--max-magnitude", "nan", "expected a finite number >= 1, got nan"),
        ("--max-magnitude", "inf", "expected a finite number >= 1, got inf"),
        ("--max-magnitude", "0.5", "expected a finite number >= 1, got 0.5"),
        ("--max-spread", "many", "expected an integer >= 1, got 'many'"),
    ],
)
def test_a_bad_limit_value_is_exit_2_naming_the_flag(capsys, flag: str, value: str, words: str) -> None:
    with pytest.raises(SystemExit) as info:
        main(["verify", "c.json", flag, value])
    err = capsys.readouterr().err
    assert info.value.code == 2 and f"argument {flag}: {words}" in err and "Traceback" not in err


def test_limit_flags_are_in_force_during_the_command_only(certificate, monkeypatch, capsys) -> None:
    seen = []

    def spy(certificate):
        seen.append(limits.current())
        raise ZeroDivisionError("stop here")

    monkeypatch.setattr(cli, "verify", spy)
    code, _, _ = run(["verify", str(certificate), "--max-agents", "500", "--max-magnitude", "1e200",
                      "--max-file-size", "100000"], capsys)
    assert code == 3 and len(seen) == 1
    assert (seen[0].max_agents, seen[0].max_magnitude, seen[0].max_file_bytes) == (500, 1e200, 100000)
    assert seen[0].max_states == DEFAULT_LIMITS.max_states  # the others keep their defaults
    assert limits.current() == DEFAULT_LIMITS


def test_limit_flags_reach_the_readers(certificate, tmp_path, capsys) -> None:
    config = tmp_path / "small.toml"
    config.write_text(SMALL)
    size = len(SMALL.encode())
    code, _, err = run(["delay-stability", "--config", str(config), "--max-file-size", str(size - 1)], capsys)
    line = one_line(err)
    assert code == 2 and str(config) in line and str(size - 1) in line and "--max-file-size" in line
    # config -> system -> A -> a row is depth 3
    code, _, err = run(["delay-stability", "--config", str(config), "--max-depth", "2"], capsys)
    assert code == 2 and "system.A" in one_line(err) and "--max-depth" in err
    code, _, err = run(["verify", str(certificate), "--max-file-size", "100"], capsys)
    assert code == 2 and "--max-file-size" in one_line(err)
    # and lifted, the same inputs pass
    assert main(["verify", str(certificate), "--max-file-size", str(10 * certificate.stat().st_size)]) == 0
    capsys.readouterr()


# --- F10: --out checked before any work --------------------------------------------------------------


@pytest.fixture
def no_design(monkeypatch):
    """Make reading the config fail loudly, so a test proves --out was refused before the work began."""
    def too_late(*args, **kwargs):
        raise AssertionError("the design started before --out was checked")

    monkeypatch.setattr(cli, "_load_config", too_late)


@pytest.mark.parametrize(
    ("make", "words"),
    [
        (lambda tmp: tmp / "dir", "is a directory (expected the path of a file)"),
        (lambda tmp: tmp / "missing" / "c.json", "does not exist"),
        (lambda tmp: tmp / "plain" / "c.json", "is not a folder"),
        (lambda tmp: Path("/proc/f10.json"), "cannot create files in /proc"),
        (lambda tmp: Path("/dev/null"), "is not a regular file"),
    ],
    ids=["directory", "missing-parent", "parent-is-a-file", "proc", "device"],
)
@pytest.mark.parametrize("design", ["delay-stability", "bipartite-switching", "consensus-asde"])
def test_f10_bad_out_is_exit_2_before_the_design(tmp_path, capsys, no_design, make, words: str, design: str) -> None:
    if not Path("/proc/self").is_dir():
        pytest.skip("needs Linux's /proc and /dev")
    (tmp_path / "dir").mkdir()
    (tmp_path / "plain").write_text("a file")
    out = make(tmp_path)
    code, _, err = run([design, "--out", str(out), "--quiet"], capsys)
    line = one_line(err)
    assert code == 2 and line.startswith(f"design-gains: error: --out {out}: ") and words in line
    assert entries(tmp_path) == ["dir", "plain"] and entries(tmp_path / "dir") == []


def test_f10_folder_outputs(certificate, tmp_path, capsys, no_design) -> None:
    plain = tmp_path / "plain"
    plain.write_text("a file")
    for command in (["simulate", str(certificate), "--out", str(plain)],
                    ["sweep", str(tmp_path / "c.toml"), "--out", str(plain)],
                    ["delay-stability", "--max-delay", "--compare", "--out", str(plain)]):
        code, _, err = run(command, capsys)
        assert code == 2 and f"--out {plain}: is not a folder" in one_line(err), command
    code, _, err = run(["bipartite-switching", "--plot-dwell", str(plain), "--out", str(tmp_path / "b.json")], capsys)
    assert code == 2 and f"--plot-dwell {plain}: is not a folder" in one_line(err)
    code, _, err = run(["simulate", str(certificate), "--out", str(tmp_path / "no" / "run")], capsys)
    assert code == 2 and "does not exist" in one_line(err)
    code, _, err = run(["sweep", str(tmp_path / "c.toml"), "--out", "/proc/f10-out"], capsys)
    assert code == 2 and "cannot create files in /proc" in one_line(err)
    assert entries(tmp_path) == ["plain"]


@pytest.mark.parametrize("command", [["delay-stability"], ["delay-stability", "--max-delay", "--compare"],
                                     ["simulate", "c.json"]], ids=lambda c: "-".join(c))
def test_f10_an_empty_out_is_not_the_working_folder(capsys, no_design, command) -> None:
    code, _, err = run([*command, "--out", ""], capsys)
    assert code == 2 and one_line(err) == "design-gains: error: --out: expected a path, got ''"


def test_f10_t_end_is_checked_before_the_certificate_is_read(tmp_path, capsys) -> None:
    code, _, err = run(["simulate", str(tmp_path / "missing.json"), "--t-end", "-1"], capsys)
    assert code == 2 and "--t-end: expected a finite number > 0, got -1.0" in one_line(err)


# --- F18: the umask -----------------------------------------------------------------------------------


@pytest.mark.parametrize(("mask", "expected"), [(0o022, 0o644), (0o027, 0o640)])
def test_f18_certificate_mode_follows_the_umask(tmp_path, capsys, mask: int, expected: int) -> None:
    config = tmp_path / "small.toml"
    config.write_text(SMALL)
    old = os.umask(mask)
    try:
        code, _, _ = run(["delay-stability", "--config", str(config), "--out", str(tmp_path / "c.json")], capsys)
    finally:
        os.umask(old)
    assert code == 0 and stat.S_IMODE((tmp_path / "c.json").stat().st_mode) == expected


# --- F19: the --compare folder whole or not at all -----------------------------------------------------


@pytest.fixture
def fake_compare(certificate, monkeypatch):
    """delay_stability.compare answering at once with three certified results (the real one takes ~7 s)."""
    from lmi_design.designs import delay_stability

    cert = read_certificate(certificate)
    results = tuple(SimpleNamespace(lkf=SimpleNamespace(label=label), max_delay=value, certificate=cert,
                                    exact_delay_margin=6.17)
                    for label, value in (("Jensen", 4.47), ("Wirtinger", 6.06), ("Bessel-Legendre N=2", 6.17)))
    monkeypatch.setattr(delay_stability, "compare", lambda spec, **kwargs: results)
    return results


@pytest.mark.parametrize("error", [OSError(28, "No space left on device"), KeyboardInterrupt()])
def test_f19_compare_folder_is_not_left_half_written(tmp_path, capsys, monkeypatch, fake_compare, error) -> None:
    calls = []
    real = cli.write_certificate

    def second_fails(certificate, path):
        calls.append(path)
        if len(calls) == 2:
            raise error
        return real(certificate, path)

    monkeypatch.setattr(cli, "write_certificate", second_fails)
    out = tmp_path / "f19"
    code, out_text, err = run(["delay-stability", "--max-delay", "--compare", "--out", str(out)], capsys)
    assert code == (130 if isinstance(error, KeyboardInterrupt) else 2)
    line = one_line(err)
    assert len(calls) == 2 and out_text == ""
    assert line == ("design-gains: interrupted" if isinstance(error, KeyboardInterrupt)
                    else "design-gains: error: No space left on device")
    assert entries(tmp_path) == []  # neither f19 nor its temporary sibling


def test_f19_compare_folder_appears_whole(tmp_path, capsys, fake_compare) -> None:
    out = tmp_path / "f19"
    code, text, _ = run(["delay-stability", "--max-delay", "--compare", "--out", str(out), "--json"], capsys)
    assert code == 0
    written = json.loads(text)["certificates"]
    assert entries(out) == ["bessel-legendre-n2.json", "jensen.json", "wirtinger.json"]
    assert sorted(written.values()) == [str(out / name) for name in entries(out)]
    assert entries(tmp_path) == ["f19"]
    # a second run into the same folder replaces those files and keeps the user's own
    (out / "notes.txt").write_text("mine")
    assert main(["delay-stability", "--max-delay", "--compare", "--out", str(out), "--quiet"]) == 0
    assert entries(out) == ["bessel-legendre-n2.json", "jensen.json", "notes.txt", "wirtinger.json"]
    assert entries(tmp_path) == ["f19"]
    capsys.readouterr()


# --- F20a: Ctrl-C and unexpected errors -----------------------------------------------------------------


def test_f20a_ctrl_c_in_a_design_is_one_line_exit_130_and_no_file(tmp_path, capsys, monkeypatch) -> None:
    def interrupted_while_writing(certificate, path):
        def half(temporary: Path) -> None:
            temporary.write_text('{"half": ')
            raise KeyboardInterrupt

        return atomic_write(path, half)

    monkeypatch.setattr(cli, "write_certificate", interrupted_while_writing)
    config = tmp_path / "small.toml"
    config.write_text(SMALL)
    code, out, err = run(["delay-stability", "--config", str(config), "--out", str(tmp_path / "c.json")], capsys)
    assert code == 130 and out == "" and one_line(err) == "design-gains: interrupted"
    assert entries(tmp_path) == ["small.toml"]


def test_f20a_ctrl_c_in_verify_and_simulate(certificate, tmp_path, capsys, monkeypatch) -> None:
    import sims.delay_stability

    def interrupt(*args, **kwargs):
        raise KeyboardInterrupt

    def half_a_run(certificate, *, out_dir, **kwargs):
        (Path(out_dir) / "trajectories.npz").write_bytes(b"part")
        raise KeyboardInterrupt

    monkeypatch.setattr(sims.delay_stability, "simulate_certificate", half_a_run)
    code, _, err = run(["simulate", str(certificate), "--out", str(tmp_path / "run")], capsys)
    assert code == 130 and one_line(err) == "design-gains: interrupted"
    assert entries(tmp_path) == []  # the run folder was never made visible
    monkeypatch.setattr(cli, "verify", interrupt)
    code, _, err = run(["verify", str(certificate)], capsys)
    assert code == 130 and one_line(err) == "design-gains: interrupted"
    with pytest.raises(KeyboardInterrupt):
        main(["--debug", "verify", str(certificate)])


def test_f20a_ctrl_c_seen_through_a_c_level_error(certificate, capsys, monkeypatch) -> None:
    # A SIGINT inside C code surfaced as a SystemError holding the KeyboardInterrupt (seen mid exact
    # arithmetic in containment-delay): still "interrupted", not an internal error.
    def fail(certificate):
        try:
            raise KeyboardInterrupt
        except KeyboardInterrupt:
            raise SystemError("<function Fraction.numerator> returned a result with an exception set")

    monkeypatch.setattr(cli, "verify", fail)
    code, _, err = run(["verify", str(certificate)], capsys)
    assert code == 130 and one_line(err) == "design-gains: interrupted"


@pytest.mark.parametrize(
    ("error", "code", "words"),
    [
        (ZeroDivisionError("boom\n  on two lines"),
         3, "design-gains: internal error: ZeroDivisionError: boom on two lines (run with --debug for the traceback)"),
        (MemoryError("Unable to allocate 8.50 TiB"), 2, "out of memory (MemoryError: Unable to allocate 8.50 TiB)"),
        (RecursionError("maximum recursion depth exceeded"), 2, "RecursionError: maximum recursion depth exceeded"),
    ],
    ids=["internal", "memory", "recursion"],
)
def test_f20a_unexpected_errors_are_one_line(certificate, capsys, monkeypatch, error, code: int, words: str) -> None:
    def fail(certificate):
        raise error

    monkeypatch.setattr(cli, "verify", fail)
    got, out, err = run(["verify", str(certificate)], capsys)
    line = one_line(err)
    assert got == code and out == "" and words in line
    if isinstance(error, MemoryError):
        assert all(flag in line for flag in ("--max-agents", "--max-states", "--max-points"))
    if isinstance(error, RecursionError):
        assert "--max-depth" in line
    with pytest.raises(type(error)):
        main(["--debug", "verify", str(certificate)])
    with pytest.raises(type(error)):  # also after the command, where one adds it on reading the hint
        main(["verify", str(certificate), "--debug"])
    capsys.readouterr()


def test_f20a_a_long_internal_message_is_cut(certificate, capsys, monkeypatch) -> None:
    def fail(certificate):
        raise ValueError("x" * 5000)

    monkeypatch.setattr(cli, "verify", fail)
    code, _, err = run(["verify", str(certificate)], capsys)
    assert code == 3 and len(one_line(err)) < 600 and err.rstrip().endswith("(run with --debug for the traceback)")


def _hear_sigint() -> None:
    # A shell without job control starts background jobs with SIGINT ignored, and a child inherits that;
    # Python then installs no handler and the signal would be dropped. Ctrl-C reaches a foreground command.
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def test_f20a_a_real_sigint_mid_compare(tmp_path) -> None:
    # The signal itself, in a child process: interrupted once the search has begun (its first progress
    # line), the command prints one line, exits 130 and leaves neither the folder nor a temporary one.
    config = tmp_path / "small.toml"
    config.write_text(SMALL)
    out = tmp_path / "cmp"
    child = subprocess.Popen([sys.executable, "-m", "lmi_design.cli", "delay-stability", "--config", str(config),
                              "--max-delay", "--compare", "--out", str(out)],
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, preexec_fn=_hear_sigint)
    try:
        first = child.stderr.readline()
        assert first.startswith("  … "), first
        child.send_signal(signal.SIGINT)
        _, rest = child.communicate(timeout=120)
    finally:
        child.kill()
        child.wait()
    lines = [line for line in rest.splitlines() if not line.startswith("  … ")]
    assert child.returncode == 130 and lines == ["design-gains: interrupted"], rest
    assert entries(tmp_path) == ["small.toml"]
