"""Fuzzing the CLI with mutated configs and forged certificates (issue 19, item 6).

Hypothesis mutates each design's embedded example config and a real certificate of each design —
drop, add, retype, resize, extreme values, duplicate keys, bad bytes — and runs the result through
``design-gains`` in-process. The property, for every input:

* the exit code is 0, 1 or 2 (never 3, an internal error), and no Python traceback is printed;
* no file is left behind but a complete one (no temporary file; a written certificate reads back);
* the run ends within a wall-time bound;
* a forged certificate whose checked content (problem, gains, bounds, estimates, assumptions,
  checks) differs from what the design wrote is never VERIFIED.

The default run is short (``NETCONTROL_FUZZ_EXAMPLES``, 200 examples in all); a long run selects
the marker and raises the count: ``NETCONTROL_FUZZ_EXAMPLES=5000 pytest -m fuzz tests/test_fuzz_inputs.py``.
"""

from __future__ import annotations

import contextlib
import copy
import io
import json
import math
import os
import time
import tomllib
from pathlib import Path
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from lmi_design.certificate import compute_digest, read_certificate
from lmi_design.cli import main
from lmi_design.registry import design_names, example_text

pytestmark = [pytest.mark.fuzz, pytest.mark.slow]

_TOTAL = int(os.environ.get("NETCONTROL_FUZZ_EXAMPLES", "200"))
#: Designs whose default design takes about a second (containment-delay's takes ~16 s: its configs
#: are fuzzed in the long run only; its certificate is fuzzed in the short run as well).
_FAST = tuple(name for name in design_names() if name != "containment-delay")
_CONFIG_DESIGNS = _FAST if _TOTAL <= 1000 else design_names()
_WALL_S = 120.0
#: What a VERIFIED certificate may not have changed. ``decision`` is not among them: the decision variables
#: are a witness, and a changed witness that still proves every condition is a valid certificate (the
#: gains and bounds derived from it are claims, so a change there that moves them is refuted).
_CHECKED = ("problem", "gains", "bounds", "estimates", "assumptions", "checks", "design", "schema")
_EXTREMES = (1e308, -1e308, 1e-308, 5e-324, 0.0, -0.0, 10**40, -1, True, False, "0", "", None, [], {},
             [[1.0, 2.0], [3.0]], 1e100, 1e-100, 2**63, float("nan"), float("inf"))


def _paths(value: Any, path: tuple = ()) -> list[tuple]:
    out = [path]
    if isinstance(value, dict):
        for key, item in value.items():
            out += _paths(item, path + (key,))
    elif isinstance(value, list):
        for index, item in enumerate(value[:6]):  # enough positions without walking whole matrices
            out += _paths(item, path + (index,))
    return out


def _get(value: Any, path: tuple) -> Any:
    for key in path:
        value = value[key]
    return value


@st.composite
def _mutations(draw: st.DrawFn, document: Any) -> tuple[Any, str | None]:
    """A mutated copy of ``document`` and, for a byte-level mutation, its kind (applied to the text)."""
    mutated = copy.deepcopy(document)
    kind = draw(st.sampled_from(["drop", "add", "retype", "resize", "extreme", "extreme", "duplicate", "bytes"]))
    if kind in ("duplicate", "bytes"):
        return mutated, kind
    paths = [p for p in _paths(mutated) if p]
    path = draw(st.sampled_from(paths))
    parent, key = _get(mutated, path[:-1]), path[-1]
    if kind == "drop":
        del parent[key]
    elif kind == "add":
        target = parent[key] if isinstance(parent[key], (dict, list)) else parent
        if isinstance(target, dict):
            target[draw(st.sampled_from(["zz_extra", "value", "name", "h", "K_extra"]))] = draw(
                st.sampled_from(_EXTREMES))
        else:
            target.append(draw(st.sampled_from(_EXTREMES)))
    elif kind == "retype":
        old = parent[key]
        parent[key] = (str(old) if not isinstance(old, str) else 1.0) if draw(st.booleans()) else [old]
    elif kind == "resize":
        if isinstance(parent[key], list) and parent[key]:
            if draw(st.booleans()):
                parent[key].append(copy.deepcopy(parent[key][-1]))
            else:
                parent[key].pop()
        else:
            parent[key] = [parent[key]] * draw(st.integers(0, 3))
    else:
        parent[key] = draw(st.sampled_from(_EXTREMES))
    return mutated, None


def _toml_value(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return "nan" if math.isnan(value) else ("inf" if value == math.inf else "-inf" if value == -math.inf
                                                  else repr(value))
    if isinstance(value, int):
        return str(value)
    if isinstance(value, str):
        return json.dumps(value)
    if isinstance(value, list):
        return "[" + ", ".join(_toml_value(v) for v in value if v is not None) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{json.dumps(str(k))} = {_toml_value(v)}" for k, v in value.items()
                               if v is not None) + "}"
    return '""'


def _toml(document: dict) -> str:
    """TOML of ``document``: every top-level key one line, tables inline (TOML 1.0)."""
    return "".join(f"{json.dumps(str(k))} = {_toml_value(v)}\n" for k, v in document.items() if v is not None)


def _byte_mutation(text: str, kind: str | None, data: st.DataObject) -> bytes:
    raw = text.encode("utf-8")
    if kind == "bytes":
        at = data.draw(st.integers(0, len(raw)))
        return raw[:at] + data.draw(st.sampled_from([b"\xff", b"\xe9", b"\x00", b"[" * 5000, b"9" * 5000])) + raw[at:]
    if kind == "duplicate":
        if raw.lstrip().startswith(b"{"):
            first = raw.index(b'"')
            end = raw.index(b",", first)
            return raw[:first] + raw[first:end] + b", " + raw[first:]
        line = raw.split(b"\n")[0]
        return line + b"\n" + raw
    return raw


def _zeros(value: Any) -> Any:
    if isinstance(value, dict):
        return {k: _zeros(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_zeros(v) for v in value]
    return 0.0 if isinstance(value, float) and value == 0.0 else value


def _design_would_write(design: str, content: dict) -> dict:
    """What design ``design`` writes for ``content``'s problem (and, with decision variables, its decision)."""
    from lmi_design.certificate import Certificate
    from lmi_design.registry import get_design

    entry = get_design(design)
    spec = entry.spec_type.from_dict(content["problem"])
    if entry.restate is not None:
        return entry.restate(Certificate.from_dict(content), spec).to_dict()
    return entry.design(spec).to_dict()


def _canonical(value: Any) -> str:
    # json keeps 1, 1.0 and true apart, which Python's == does not; -0.0 is the number 0.0 (a problem
    # with -0.0 for 0.0 is the same problem, and its certificate says the same)
    return json.dumps(_zeros(value), sort_keys=True, allow_nan=True)


def _run(args: list[str]) -> tuple[int, str, float]:
    out, err = io.StringIO(), io.StringIO()
    start = time.perf_counter()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(args)
    return code, err.getvalue() + out.getvalue(), time.perf_counter() - start


def _assert_clean(code: int, text: str, wall: float, folder: Path) -> None:
    assert code in (0, 1, 2), f"exit {code}: {text[-2000:]}"
    assert "Traceback" not in text, text[-4000:]
    assert wall < _WALL_S, f"took {wall:.1f} s"
    leftovers = [p.name for p in folder.iterdir() if ".tmp" in p.name]
    assert not leftovers, leftovers


_SETTINGS = settings(max_examples=max(1, _TOTAL // 2 // len(design_names())), deadline=None, derandomize=True,
                     suppress_health_check=list(HealthCheck), database=None)


@pytest.mark.parametrize("design", design_names())
def test_forged_certificates_are_never_verified_and_never_crash(design: str, design_certificates,
                                                                  tmp_path_factory) -> None:
    original = design_certificates[design].to_dict()

    @_SETTINGS
    @given(data=st.data())
    def check(data: st.DataObject) -> None:
        folder = tmp_path_factory.mktemp("cert")
        mutated, kind = data.draw(_mutations(original))
        try:
            mutated["digest"] = compute_digest(mutated)
            text = json.dumps(mutated, indent=1)
        except (ValueError, TypeError):  # NaN/inf cannot be hashed canonically: write it as a forger would
            text = json.dumps(mutated, indent=1, allow_nan=True)
        path = folder / "forged.json"
        path.write_bytes(_byte_mutation(text, kind, data))
        code, output, wall = _run(["verify", str(path)])
        _assert_clean(code, output, wall, folder)
        if code == 0:
            assert kind is None, f"VERIFIED a certificate with a {kind} mutation"
            changed = [k for k in _CHECKED if _canonical(mutated.get(k)) != _canonical(original.get(k))]
            if changed:
                # a changed problem can be another problem the same witness proves (Ad[0][0] = -1 -> 1e-100
                # leaves the delay-stability LKF feasible and the exact margin equal): then every checked
                # section must be what the design itself writes for that problem and decision
                expected = _design_would_write(design, mutated)
                differ = [k for k in _CHECKED if _canonical(mutated.get(k)) != _canonical(expected.get(k))]
                assert not differ, f"VERIFIED a certificate with {changed} changed, differing from the design in {differ}"

    check()


@pytest.mark.parametrize("design", _CONFIG_DESIGNS)
def test_mutated_configs_exit_cleanly(design: str, tmp_path_factory) -> None:
    config = tomllib.loads(example_text(design))

    @_SETTINGS
    @given(data=st.data())
    def check(data: st.DataObject) -> None:
        folder = tmp_path_factory.mktemp("config")
        mutated, kind = data.draw(_mutations(config))
        path = folder / "config.toml"
        path.write_bytes(_byte_mutation(_toml(mutated), kind, data))
        out = folder / "out.json"
        code, output, wall = _run([design, "--config", str(path), "--out", str(out), "--quiet"])
        _assert_clean(code, output, wall, folder)
        if out.exists():
            assert code == 0, output[-2000:]
            read_certificate(out)

    check()
