"""Every bad value in a design config is refused when the input is read, before any solve (issue 19).

Each case of ../shared/probes/reliability.md that concerns what a spec reads (F3, F5, F8, F11, F13,
F17, the ``[simulation]`` steps) runs here through the spec's ``from_dict`` (which ``verify`` uses to
rebuild a certificate's problem) or through the CLI in-process: exit 2 or a SpecError naming the
field with expected vs actual, quickly, and no output file.
"""

from __future__ import annotations

import copy
import json
import re
import time
import tomllib
import tracemalloc
from pathlib import Path
from typing import Any, Iterator

import numpy as np
import pytest

from lmi_design.certificate import compute_digest
from lmi_design.cli import main
from lmi_design.designs.delay_stability import DelayStabilitySpec
from lmi_design.lkf import LKF_SCALE, DelaySystem, check_scales
from lmi_design.registry import design_names, example_text, get_design
from stability.errors import LimitError, SpecError

A = [[-2.0, 0.0], [0.0, -0.9]]
AD = [[-1.0, 0.0], [-1.0, -1.0]]
#: Parse-time refusals take well under a second; the bound leaves room for a loaded machine.
QUICK = 5.0


def run(args: list[str], capsys) -> tuple[int, str, float]:
    started = time.perf_counter()
    code = main(args)
    elapsed = time.perf_counter() - started
    captured = capsys.readouterr()
    return code, captured.out + captured.err, elapsed


def refused(tmp_path: Path, capsys, design: str, text: str, *expected: str) -> str:
    """Run ``design`` on config ``text``: exit 2, each of ``expected`` in the message, quick, no file."""
    config, out = tmp_path / "c.toml", tmp_path / "c.json"
    config.write_text(text, encoding="utf-8")
    code, message, elapsed = run([design, "--config", str(config), "--out", str(out), "--quiet"], capsys)
    assert code == 2, message
    for part in expected:
        assert part in message, message
    assert "Traceback" not in message
    assert elapsed < QUICK, f"{elapsed:.1f} s"
    assert not out.exists()
    return message


def edited(design: str, pattern: str, replacement: str, example: str | None = None) -> str:
    text, count = re.subn(pattern, replacement, example_text(design, example), count=1, flags=re.M)
    assert count == 1, pattern
    return text


def with_simulation(design: str, **values: Any) -> str:
    """The example config of ``design`` with ``values`` set in its ``[simulation]`` table."""
    config = tomllib.loads(example_text(design))
    config.setdefault("simulation", {}).update(values)
    return to_toml(config)


def to_toml(config: dict) -> str:
    def value(v: Any) -> str:
        if isinstance(v, bool):
            return "true" if v else "false"
        if isinstance(v, str):
            return json.dumps(v)
        if isinstance(v, dict):
            return "{" + ", ".join(f"{k} = {value(x)}" for k, x in v.items()) + "}"
        if isinstance(v, (list, tuple)):
            return "[" + ", ".join(value(x) for x in v) + "]"
        return repr(v)

    top = [f"{k} = {value(v)}" for k, v in config.items() if not isinstance(v, dict)]
    tables = [f"[{k}]\n" + "\n".join(f"{key} = {value(x)}" for key, x in v.items())
              for k, v in config.items() if isinstance(v, dict)]
    return "\n".join(top + tables) + "\n"


# ---------------------------------------------------------------------------
# F5: sizes refused before any allocation that scales with them
# ---------------------------------------------------------------------------

def _a300() -> str:
    n = 300
    rows = [[-1.0 if i == j else 0.0 for j in range(n)] for i in range(n)]
    return f"[system]\nA = {rows}\nAd = {rows}\nh = 1.0\n[lkf]\ninequality = \"bessel-legendre\"\norder = 3\n"


def _billion_followers(design: str) -> str:
    if design == "bipartite-switching":  # the probe's sed command
        return edited(design, r'^topologies = "kang2025"',
                      '[topologies]\nfollowers = 1000000000\nleaders = 4\n[[topologies.topology]]\nname = "s1"\n'
                      "edges = [[1, 2, 1.0], [2, 1000000001, 1.0]]")
    return edited(design, r"^followers = \d+", "followers = 1000000000")


@pytest.mark.parametrize(("design", "text", "field"), [
    ("delay-stability", _a300(), "system.A: states 300 exceeds the limit of 64 (--max-states"),
    ("bipartite-switching", _billion_followers("bipartite-switching"),
     "topologies.followers: agents (followers + leaders) 1000000004 exceeds the limit of 200 (--max-agents"),
    ("containment-delay", _billion_followers("containment-delay"),
     "network.followers: agents (followers + leaders) 1000000003 exceeds the limit of 200 (--max-agents"),
    # the full condition's LMI has the closed loop's 2·M·n rows: limited; the scaled one does not grow with M
    ("containment-delay", _billion_followers("containment-delay").replace("followers = 1000000000", "followers = 40")
     .replace("[design]", '[design]\nformulation = "full"'),
     "network.followers: closed-loop states (2 × followers × n) of the full condition"),
    ("consensus-asde", to_toml({"graph": {"adjacency": [[0.0] * 250] * 250, "pinning": [1.0] * 250}}),
     "graph.adjacency: agents (followers + the leader) 251 exceeds the limit of 200"),
    ("attitude-selftriggered", to_toml({"graph": {"adjacency": [[0.0] * 250] * 250, "pinning": [1.0] * 250}}),
     "graph.pinning: agents (followers + the leader) 251 exceeds the limit of 200"),
])
def test_f5_sizes_are_refused_at_parse_time(tmp_path, capsys, design, text, field) -> None:
    refused(tmp_path, capsys, design, text, field)


@pytest.mark.parametrize(("design", "config"), [
    ("delay-stability", {"system": {"A": [[-1.0] * 300] * 300, "Ad": [[0.0] * 300] * 300, "h": 1.0}}),
    ("bipartite-switching", {**tomllib.loads(example_text("bipartite-switching")),
                             "topologies": {"followers": 10**9, "leaders": 4,
                                            "topology": [{"edges": [[1, 2, 1.0], [2, 10**9 + 1, 1.0]]}]}}),
])
def test_f5_from_dict_refuses_before_allocating(design, config) -> None:
    spec_type = get_design(design).spec_type
    tracemalloc.start()
    started = time.perf_counter()
    try:
        with pytest.raises(LimitError):
            spec_type.from_dict(config)
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert time.perf_counter() - started < 1.0
    assert peak < 5_000_000  # bytes: nothing that grows with the size (the probe asked for 8.5 TiB / 6.94 EiB)


def test_limits_can_be_raised_for_a_user_who_means_it() -> None:
    from stability.limits import using

    config = {"system": {"A": [[-1.0 if i == j else 0.0 for j in range(70)] for i in range(70)],
                         "Ad": [[0.0] * 70] * 70, "h": 1.0}}
    with pytest.raises(LimitError, match="--max-states"):
        DelayStabilitySpec.from_dict(config)
    with using(max_states=70):
        assert DelayStabilitySpec.from_dict(config).system.n == 70


def test_the_number_of_delays_is_bounded() -> None:
    with pytest.raises(LimitError, match=r"^system\.Ad: delays 65 exceeds the limit of 64"):
        DelayStabilitySpec.from_dict({"system": {"A": [[-1.0]], "Ad": [[[0.1]]] * 65, "h": [1.0] * 65}})


# ---------------------------------------------------------------------------
# F8: delays and entries whose LKF products would overflow float64
# ---------------------------------------------------------------------------

@pytest.mark.parametrize(("system", "message"), [
    ({"h": 1e308}, "system.h: 1e+308 is too large (the LKF forms h² and h·A; h ≤ 1e+50 keeps its products finite"),
    ({"h": [1.0, 1e60], "Ad": [AD, AD]}, "system.h[1]: 1e+60 is too large"),
    ({"h": 1e-60}, "system.h: 1e-60 is too small (the LKF forms 1/h"),
    ({"A": [[-1e308, 0.0], [0.0, -0.9]], "h": 4.0},
     "system.A[0][0]: 1e+308 in magnitude is too large for the delay h = 4 (system.h[0]) (the LKF forms h·|a| = "
     "4e+308"),
    ({"Ad": [[-1.0, 0.0], [-1.0, -3e49]], "h": 10.0}, "system.Ad[0][1][1]: 3e+49 in magnitude is too large"),
])
def test_f8_overflowing_products_are_refused_naming_the_field(system, message) -> None:
    config = {"system": {"A": A, "Ad": AD, "h": 1.0, **system}}
    with pytest.raises(SpecError) as info:
        DelayStabilitySpec.from_dict(config)
    assert str(info.value).startswith(message), str(info.value)


def test_f8_uncertainty_and_input_entries_are_bounded_too() -> None:
    base = {"system": {"A": A, "Ad": AD, "h": 1.0}}
    with pytest.raises(SpecError, match=r"^uncertainty\.F0\[1\]\[1\]: 1e\+60 in magnitude is too large \(the "
                                        r"S-procedure squares it"):
        DelayStabilitySpec.from_dict({**base, "uncertainty": {"E": A, "F0": [[1.0, 0.0], [0.0, 1e60]]}})
    with pytest.raises(SpecError, match=r"^input\.Bw\[0\]\[0\]: 1e\+51 in magnitude is too large for the delay"):
        DelayStabilitySpec.from_dict({**base, "input": {"Bw": [[1e51], [0.0]], "G0": [[1.0, 0.0]]}})


def test_f8_the_rule_keeps_the_lkf_finite_at_its_edge() -> None:
    # h·|a| at the rule's limit is accepted: the functional's largest factor, h²·a², is then 1e100
    DelaySystem([[-LKF_SCALE]], [[[0.0]]], [1.0])
    DelaySystem([[-1.0]], [[[0.0]]], [LKF_SCALE])
    with pytest.raises(SpecError, match=r"^A\[0\]\[0\]: 1e\+50 in magnitude is too large for the delay h = 2 \(h\)"):
        check_scales([("h", 2.0)], [("A", np.array([[-LKF_SCALE]]))])


@pytest.mark.parametrize(("pattern", "replacement", "field"), [
    (r"^h = 4\.0", "h = 1e308", "system.h"),
    (r"^A = .*", "A = [[-1e308, 0.0], [0.0, -0.9]]", "system.A[0][0]"),
])
def test_f8_cli_exits_2_naming_the_field(tmp_path, capsys, pattern, replacement, field) -> None:
    # the config reader or the spec answers first, either way naming the field
    refused(tmp_path, capsys, "delay-stability", edited("delay-stability", pattern, replacement), field)


@pytest.mark.parametrize(("design", "pattern", "replacement", "message"), [
    ("delay-stability", r"^h = 4\.0", "h = 1e308", "system.h: 1e+308 is too large"),
    ("delay-stability", r"^A = .*", "A = [[-1e308, 0.0], [0.0, -0.9]]",
     "system.A[0][0]: 1e+308 in magnitude is too large for the delay h = 4"),
    ("bipartite-switching", r'^topologies = "kang2025"',
     '[topologies]\nfollowers = 2\nleaders = 1\n[[topologies.topology]]\nname = "s1"\n'
     "edges = [[1, 2, 1e308], [2, 1, 1e308], [1, 3, 1.0], [2, 3, 1.0]]",
     "topologies.topology[0].edges[0]: weight 1e+308 is too large"),
])
def test_f8_f17_past_a_raised_magnitude_limit_the_spec_answers(tmp_path, capsys, design, pattern, replacement,
                                                                message) -> None:
    # --max-magnitude lifts the reader's generic bound; what only the spec knows still holds
    config, out = tmp_path / "c.toml", tmp_path / "c.json"
    config.write_text(edited(design, pattern, replacement), encoding="utf-8")
    code, text, elapsed = run([design, "--config", str(config), "--out", str(out), "--quiet",
                               "--max-magnitude", "1.7e308"], capsys)
    assert code == 2 and message in text and "Traceback" not in text, text
    assert elapsed < QUICK and not out.exists()


def test_f8_containment_delays_and_matrices() -> None:
    config = tomllib.loads(example_text("containment-delay"))
    spec_type = get_design("containment-delay").spec_type
    config["delays"]["tau2"] = 1e308
    with pytest.raises(SpecError, match=r"^delays\.tau2: 1e\+308 is too large"):
        spec_type.from_dict(config)
    config["delays"]["tau2"] = 0.35
    config["system"]["A"] = [[-1.0, 1e60], [-1.6, 0.0]]
    with pytest.raises(SpecError, match=r"^system\.A\[0\]\[1\]: 1e\+60 in magnitude is too large for the delay"):
        spec_type.from_dict(config)


# ---------------------------------------------------------------------------
# F11: initial states' shapes at parse time
# ---------------------------------------------------------------------------

def test_f11_containment_x0_row_length_at_parse_time(tmp_path, capsys) -> None:
    text = edited("containment-delay", r"^x0 = \[\[6\.0, 3\.0\],", "x0 = [[6.0, 3.0, 1.0],")
    refused(tmp_path, capsys, "containment-delay", text, "simulation.x0[0]: expected 2 numbers, got 3")


@pytest.mark.parametrize(("design", "simulation", "message"), [
    ("containment-delay", {"x0": [[1.0, 2.0]] * 10}, "simulation.x0: expected 11 rows (one row per agent"),
    ("containment-delay", {"phi0": [[1.0, 2.0]] * 7 + [[1.0]]}, "simulation.phi0[7]: expected 2 numbers, got 1"),
    ("containment-delay", {"x0": [[1.0, False]] * 11}, "simulation.x0[0][1]: expected a number, got false"),
    ("bipartite-switching", {"p0": [[0.0, 0.0]] * 12, "v0": [[0.0, 0.0, 0.0]] * 12},
     "simulation.v0[0]: expected 2 numbers, got 3"),
    ("bipartite-switching", {"p0": [[0.0, "1"]] * 12}, 'simulation.p0[0][1]: expected a number, got "1"'),
    ("bipartite-switching", {"amplitude": [[0.0, 0.0]] * 7}, "simulation.amplitude: expected 8 rows (one row per "
                                                             "follower), got 7"),
    ("consensus-asde", {"x_initial": [[1.0, 0.0, 0.0]] * 4 + [[1.0, 0.0]]},
     "simulation.x_initial[4]: expected 3 numbers, got 2"),
    ("consensus-asde", {"scales": [0.1, 0.2, True, 0.4, 0.5]}, "simulation.scales[2]: expected a number, got true"),
])
def test_initial_shapes_of_every_design_at_parse_time(design, simulation, message) -> None:
    config = tomllib.loads(example_text(design))
    config.setdefault("simulation", {}).update(simulation)
    with pytest.raises(SpecError) as info:
        get_design(design).spec_type.from_dict(config)
    assert str(info.value).startswith(message), str(info.value)


@pytest.mark.parametrize(("design", "section", "value", "message"), [
    ("attitude-selftriggered", "initial", {"angles": [[0.1, 0.2, 0.3]] * 3},
     "initial.angles: expected 4 rows, got 3"),
    ("attitude-selftriggered", "initial", {"rates": [[0.1, 0.2, "0.3"]] * 4},
     'initial.rates[0][2]: expected a number, got "0.3"'),
    ("formation-uav-ugv", "initial", {"ugv_positions": [[0.0, 1.0], [1.0, 0.0], [2.0, 0.0, 0.0]]},
     "initial.ugv_positions[2]: expected 2 numbers, got 3"),
])
def test_initial_tables_of_the_closed_form_designs(design, section, value, message) -> None:
    with pytest.raises(SpecError) as info:
        get_design(design).spec_type.from_dict({section: value})
    assert str(info.value).startswith(message), str(info.value)


# ---------------------------------------------------------------------------
# F13: booleans and strings inside matrices
# ---------------------------------------------------------------------------

@pytest.mark.parametrize(("entry", "shown"), [("false", "false"), ('"0"', '"0"'), ("true", "true")])
def test_f13_cli_names_the_entry(tmp_path, capsys, entry, shown) -> None:
    text = edited("delay-stability", r"^A = .*", f"A = [[-2.0, {entry}], [0.0, -0.9]]")
    refused(tmp_path, capsys, "delay-stability", text, f"system.A[0][1]: expected a number, got {shown}")


def _numeric_leaves(value: Any, path: str = "") -> Iterator[str]:
    if isinstance(value, dict):
        for key, item in value.items():
            yield from _numeric_leaves(item, f"{path}.{key}" if path else key)
    elif isinstance(value, list):
        for index, item in enumerate(value):
            yield from _numeric_leaves(item, f"{path}[{index}]")
    elif isinstance(value, (int, float)) and not isinstance(value, bool):
        yield path


def _set(document: Any, path: str, value: Any) -> None:
    parts = re.findall(r"[^.\[\]]+|\[\d+\]", path)
    for part in parts[:-1]:
        document = document[int(part[1:-1])] if part.startswith("[") else document[part]
    last = parts[-1]
    document[int(last[1:-1]) if last.startswith("[") else last] = value


def _sampled_leaves(problem: dict) -> list[str]:
    # one leaf per pattern (indices collapsed): every field, not every entry of every matrix
    seen, out = set(), []
    for path in _numeric_leaves(problem):
        pattern = re.sub(r"\[\d+\]", "[i]", path)
        if pattern not in seen:
            seen.add(pattern)
            out.append(path)
    return out


@pytest.mark.parametrize("design", design_names())
def test_f13_every_number_of_every_design_refuses_a_bool_or_a_string(design) -> None:
    """Every numeric leaf of the design's problem (as a certificate states it), replaced by ``false``
    or ``"0"``, is a SpecError naming that leaf, its record (an edge), or a field inside its table."""
    spec_type = get_design(design).spec_type
    problem = json.loads(json.dumps(spec_type.from_dict(tomllib.loads(example_text(design))).to_dict()))
    failures = []
    for path in _sampled_leaves(problem):
        for bad in (False, "0"):
            document = copy.deepcopy(problem)
            _set(document, path, bad)
            try:
                spec_type.from_dict(document)
            except SpecError as exc:
                section = path.split(".")[0].split("[")[0]
                if not (exc.field == path or path.startswith(exc.field + "[") or exc.field.startswith(section)):
                    failures.append(f"{path} = {bad!r}: named {exc.field!r}")
            except Exception as exc:  # noqa: BLE001 - what the test is for
                failures.append(f"{path} = {bad!r}: {type(exc).__name__}: {exc}")
            else:
                failures.append(f"{path} = {bad!r}: accepted")
    assert not failures, "\n".join(failures)


@pytest.mark.parametrize(("design", "path"), [
    ("delay-stability", "system.A[0][1]"), ("delay-stability", "system.Ad[0][1][0]"),
    ("containment-delay", "system.B[1][0]"), ("containment-delay", "uncertainty.F2[0][0]"),
    ("containment-delay", "simulation.x0[3][1]"),
    ("consensus-asde", "graph.adjacency[0][1]"), ("consensus-asde", "graph.pinning[1]"),
    ("consensus-asde", "parameters.K[0][1]"),
    ("attitude-selftriggered", "graph.adjacency[0][1]"), ("attitude-selftriggered", "graph.pinning[1]"),
    ("attitude-selftriggered", "initial.angles[2][1]"),
    ("formation-uav-ugv", "graph.adjacency[0][1]"), ("formation-uav-ugv", "ugv.offsets[1][0]"),
])
def test_f13_matrix_entries_are_named_exactly(design, path) -> None:
    spec_type = get_design(design).spec_type
    problem = json.loads(json.dumps(spec_type.from_dict(tomllib.loads(example_text(design))).to_dict()))
    _set(problem, path, False)
    with pytest.raises(SpecError) as info:
        spec_type.from_dict(problem)
    # real_array says "a number"; the gain tables of xiong2025 say "a finite number" (finite_number)
    assert re.match(rf"{re.escape(path)}: expected a (finite )?number, got (false|False)$", str(info.value)), \
        str(info.value)


# ---------------------------------------------------------------------------
# F17: an edge weight of 1e308
# ---------------------------------------------------------------------------

def test_f17_huge_symmetric_weight_names_the_edge(tmp_path, capsys) -> None:
    text = edited("bipartite-switching", r'^topologies = "kang2025"',
                  '[topologies]\nfollowers = 2\nleaders = 1\n[[topologies.topology]]\nname = "s1"\n'
                  "edges = [[1, 2, 1e308], [2, 1, 1e308], [1, 3, 1.0], [2, 3, 1.0]]")
    message = refused(tmp_path, capsys, "bipartite-switching", text, "topologies.topology[0].edges[0]")
    assert "λmin" not in message


@pytest.mark.parametrize(("design", "edit", "message"), [
    ("bipartite-switching",
     lambda c: c.update(topologies={"followers": 2, "leaders": 1, "topology": [
         {"edges": [[1, 2, 1e308], [2, 1, 1e308], [1, 3, 1.0], [2, 3, 1.0]]}]}),
     "topologies.topology[0].edges[0]: weight 1e+308 is too large"),
    ("containment-delay", lambda c: c["network"]["edges"].__setitem__(0, [1, 8, 1e308]),
     "network.edges[0]: weight 1e+308 is too large"),
    ("consensus-asde", lambda c: c.update(graph={"pinning": [1e200, 0.0, 0.0, 0.0, 0.0]}),
     "graph.adjacency: weight a[1][6] = 1e+200"),
    ("attitude-selftriggered", lambda c: c.update(graph={"pinning": [1e200, 0.0, 0.0, 0.0],
                                                         "adjacency": [[0, 1, 0, 0], [1, 0, 1, 0], [0, 1, 0, 1],
                                                                       [0, 0, 1, 0]]}),
     "graph.adjacency: weight a[1][5] = 1e+200"),
])
def test_f17_every_design_names_a_huge_weight(design, edit, message) -> None:
    config = tomllib.loads(example_text(design))
    edit(config)
    with pytest.raises(SpecError) as info:
        get_design(design).spec_type.from_dict(config)
    assert str(info.value).startswith(message), str(info.value)


# ---------------------------------------------------------------------------
# [simulation]: dt <= 0, dt larger than the horizon, horizons whose grids never end
# ---------------------------------------------------------------------------

@pytest.mark.parametrize("design", ["containment-delay", "bipartite-switching", "consensus-asde",
                                    "attitude-selftriggered", "formation-uav-ugv"])
@pytest.mark.parametrize("dt", [0.0, -1.0, 60.0])
def test_dt_not_positive_or_larger_than_the_horizon(tmp_path, capsys, design, dt) -> None:
    refused(tmp_path, capsys, design, with_simulation(design, t_end=30.0, dt=dt), "simulation.dt")


def test_bipartite_dt_larger_than_the_default_horizon() -> None:
    config = {**tomllib.loads(example_text("bipartite-switching")), "simulation": {"dt": 20.0}}
    with pytest.raises(SpecError, match=r"^simulation\.dt: expected a step ≤ the horizon t_end = 18 \(three dwell "
                                        r"intervals\), got 20$"):
        get_design("bipartite-switching").spec_type.from_dict(config)


def test_a_horizon_whose_grid_never_ends_is_refused(tmp_path, capsys) -> None:
    # the attitude design checks its leader on a 1 ms grid of [0, t_end]: 1e99 s ran without end
    refused(tmp_path, capsys, "attitude-selftriggered", with_simulation("attitude-selftriggered", t_end=1e99),
            "simulation.t_end", "--max-points")


@pytest.mark.parametrize("design", ["containment-delay", "bipartite-switching", "consensus-asde",
                                    "formation-uav-ugv"])
def test_simulation_steps_are_bounded(design) -> None:
    config = tomllib.loads(example_text(design))
    config.setdefault("simulation", {}).update(t_end=1e6, dt=1e-3)
    with pytest.raises(LimitError, match=r"^simulation\.t_end: steps \(t_end/dt\) 1000000000 exceeds"):
        get_design(design).spec_type.from_dict(config)


# ---------------------------------------------------------------------------
# F3 / verify: the same checks protect the rebuild of a certificate's problem
# ---------------------------------------------------------------------------

def _forged_bipartite(template: dict, n: int) -> dict:
    # /work/shared/probes/scripts/forge_bip.py: a ring of n followers, each pinned to a leader
    def topology(name: str) -> dict:
        edges = []
        for i in range(1, n + 1):
            j = i % n + 1
            edges += [[i, j, 1.0], [j, i, 1.0], [i, n + 1 + (i % 4), 1.0]]
        return {"name": name, "edges": edges}

    forged = copy.deepcopy(template)
    forged["problem"]["topologies"] = {"followers": n, "leaders": 4, "topology": [topology("s1"), topology("s2")]}
    forged["digest"] = compute_digest(forged)
    return forged


def test_f3_forged_400_follower_certificate_is_refused_at_once(tmp_path, capsys) -> None:
    cert = tmp_path / "bip.json"
    assert main(["bipartite-switching", "--quiet", "--out", str(cert)]) == 0
    capsys.readouterr()
    forged = _forged_bipartite(json.loads(cert.read_text(encoding="utf-8")), 400)
    started = time.perf_counter()
    with pytest.raises(LimitError, match=r"^topologies\.followers: agents \(followers \+ leaders\) 404 exceeds"):
        get_design("bipartite-switching").spec_type.from_dict(forged["problem"])
    assert time.perf_counter() - started < 0.1
    path = tmp_path / "bip400.json"
    path.write_text(json.dumps(forged), encoding="utf-8")
    code, message, elapsed = run(["verify", str(path)], capsys)
    assert code != 0 and "VERIFIED" not in message.split("\n")[0], message
    assert "404 exceeds the limit of 200" in message, message
    assert elapsed < QUICK, f"{elapsed:.1f} s (53 s and 1.4 GB before)"


def test_f13_forged_certificate_with_a_string_entry_is_not_verified(tmp_path, capsys) -> None:
    config, cert = tmp_path / "j.toml", tmp_path / "j.json"
    config.write_text('[system]\nA = [[-2.0, 0.0], [0.0, -0.9]]\nAd = [[-1.0, 0.0], [-1.0, -1.0]]\nh = 1.0\n'
                      '[lkf]\ninequality = "jensen"\n', encoding="utf-8")
    assert main(["delay-stability", "--config", str(config), "--quiet", "--out", str(cert)]) == 0
    capsys.readouterr()
    for bad in ("0", False):
        forged = json.loads(cert.read_text(encoding="utf-8"))
        forged["problem"]["system"]["A"][0][1] = bad
        forged["digest"] = compute_digest(forged)
        path = tmp_path / "forged.json"
        path.write_text(json.dumps(forged), encoding="utf-8")
        code, message, _ = run(["verify", str(path)], capsys)
        assert code != 0 and not message.startswith("VERIFIED"), message
        # the schema (problem.system.A.0.1) or the spec (system.A[0][1]) answers first
        assert "system.A[0][1]" in message or "system.A.0.1" in message, message
