"""Issue 19, campaigns: no campaign file can crash, hang or exhaust the toolbox (probes F6, F14, F16, F20c).

Independent references: the enumeration and the campaign digest as they were before points were
computed from their index (a materialised ``itertools.product`` of the axes, a range expanded into
a tuple, ``dataclasses.asdict`` of the spec), re-implemented here; the names a real certificate
holds (a design run now, its sections flattened), against which the names the campaign admits are
checked; wall time and ``tracemalloc`` peaks for the lazy enumeration. The probes are those of
../shared/probes/reliability.md, run through the CLI in-process.
"""

from __future__ import annotations

import copy
import dataclasses
import hashlib
import itertools
import math
import time
import tracemalloc
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from lmi_design.campaign import CampaignSpec, expand_points, load_campaign, run_point
from lmi_design.campaign import outputs as outputs_module
from lmi_design.campaign.outputs import certificate_names, check_name
from lmi_design.campaign.points import _draw, _lookup, apply_override, canonical_json, draw_seed, point_position
from lmi_design.campaign.progress import Progress
from lmi_design.campaign.report import plot_campaign, summarise
from lmi_design.campaign.runner import LISTED_RANGE, campaign_digest
from lmi_design.campaign.spec import GridRange
from lmi_design.campaign.task import flatten_certificate
from lmi_design.cli import main
from lmi_design.pipeline import design_config
from lmi_design.registry import design_names, example_text
from stability.errors import LimitError, SpecError
from stability.limits import parse_toml, using

SHIPPED = sorted(p for p in (Path(__file__).parents[2] / "examples" / "campaigns").glob("*.toml")
                 if not p.name.endswith("_base.toml"))

F6 = ('[campaign]\nname = "f6"\ndesign = "bipartite-switching"\nrun = "design"\noutputs = ["bounds.Tf_max"]\n\n'
      '[[grid]]\nkey = "parameters.dwell_time"\nrange = [6.0, 16.0, {n}]\n')


def campaign_file(tmp_path: Path, text: str, name: str = "c.toml") -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def one_line(text: str) -> str:
    return " ".join(text.split())


# --- the references: the enumeration and the digest as they were --------------------------------

def eager_range(start: float, stop: float, num: int) -> tuple:
    step = (stop - start) / (num - 1) if num > 1 else 0.0
    return tuple(float(f"{start + k * step:.12g}") for k in range(num))


def eager_points(spec: CampaignSpec, limit: int) -> list[tuple]:
    """(index, digest, inputs, seed) of the first ``limit`` points, enumerated as before: the product
    of the materialised axes, every draw at each grid point."""
    draws, out = max(spec.draws, 1), []
    simulate = canonical_json(dict(spec.simulate))
    for grid_index, values in enumerate(itertools.product(*(tuple(axis.values) for axis in spec.grid))):
        for draw in range(draws):
            if len(out) == limit:
                return out
            config = copy.deepcopy(spec.base)
            for axis, value in zip(spec.grid, values):
                apply_override(config, axis.key, value, axis.mode)
            seed = None
            if spec.draws:
                seed = draw_seed(spec.seed, draw)
                rng = np.random.default_rng(seed)
                for vary in spec.vary:
                    table, leaf = _lookup(config, vary.key)
                    apply_override(config, vary.key, _draw(rng, vary, table[leaf]), vary.mode)
            text = canonical_json({"design": spec.design, "run": spec.run, "solver": spec.solver, "config": config,
                                   "simulate": json_loads(simulate), "design_once": spec.design_once})
            out.append((grid_index * draws + draw, "sha256:" + hashlib.sha256(text.encode()).hexdigest(),
                        tuple((axis.key, value) for axis, value in zip(spec.grid, values)), seed))
    return out


def json_loads(text: str):
    import json

    return json.loads(text)


def eager_campaign_digest(spec: CampaignSpec) -> str:
    """The campaign digest as it was: ``asdict`` of the spec, every axis's values a tuple."""
    table = dataclasses.asdict(spec)
    del table["batch"]
    for entry, axis in zip(table["grid"], spec.grid):
        entry["values"] = tuple(axis.values)
    return "sha256:" + hashlib.sha256(canonical_json(table).encode()).hexdigest()


# --- F6: lazy points, the size checked by arithmetic ----------------------------------------------

@given(start=st.floats(-1e6, 1e6), stop=st.floats(-1e6, 1e6), num=st.integers(1, 300))
@settings(max_examples=60, deadline=None)
def test_a_range_is_the_tuple_it_used_to_be(start, stop, num):
    lazy = GridRange(start, stop, num)
    assert tuple(lazy) == eager_range(start, stop, num) and len(lazy) == num
    assert [lazy[k] for k in (0, num - 1, -1)] == [eager_range(start, stop, num)[k] for k in (0, num - 1, -1)]
    with pytest.raises(IndexError):
        lazy[num]


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.stem)
def test_shipped_campaigns_keep_their_point_and_campaign_digests(path):
    spec = load_campaign(path)  # through the bounded reader
    lazy = [(p.index, p.digest, p.inputs, p.seed) for p in itertools.islice(expand_points(spec), 25)]
    assert lazy == eager_points(spec, 25)
    assert campaign_digest(spec) == eager_campaign_digest(spec)  # so their folders still --resume


@given(sizes=st.lists(st.integers(1, 4), min_size=0, max_size=3), draws=st.integers(0, 3),
       start=st.integers(0, 40))
@settings(max_examples=30, deadline=None)
def test_points_from_their_index_are_the_enumerated_ones(sizes, draws, start):
    keys = ["system.h", "lkf.order", "system.A"]
    grid = [{"key": "system.h", "range": [1.0, 2.0, sizes[0]]}] if sizes else []
    grid += [{"key": keys[k], "values": [[[-2.0, 0.0], [0.0, -0.9 - j]] for j in range(n)] if k == 2
              else list(range(1, n + 1))} for k, n in enumerate(sizes[1:], start=1)]
    table = {"campaign": {"design": "delay-stability", "seed": 3}, "grid": grid}
    if draws:
        table["random"] = {"draws": draws, "vary": [{"key": "system.Ad", "distribution": "normal", "std": 0.01,
                                                     "mode": "add"}]}
    spec = CampaignSpec.from_dict(table)
    expected = eager_points(spec, spec.n_points)
    assert [(p.index, p.digest, p.inputs, p.seed) for p in expand_points(spec)] == expected
    assert [p.index for p in expand_points(spec, start=start)] == [e[0] for e in expected[start:]]
    assert campaign_digest(spec) == eager_campaign_digest(spec)
    for index, *_ in expected:  # the position is the product's and the draw's
        positions, draw = point_position(spec, index)
        assert draw == index % max(draws, 1)
        assert index // max(draws, 1) == sum(k * math.prod(sizes[a + 1:]) for a, k in enumerate(positions))


def test_a_billion_point_range_is_refused_at_parse_time_naming_the_range_the_limit_and_the_flag(tmp_path):
    path = campaign_file(tmp_path, F6.format(n=10**9))
    started = time.perf_counter()
    with pytest.raises(LimitError) as caught:
        load_campaign(path)
    assert time.perf_counter() - started < 1.0
    assert str(caught.value) == ("grid[0].range: points 1000000000 exceeds the limit of 10000000 "
                                 "(--max-points to raise it)")


@pytest.mark.parametrize("table, message", [
    ({"grid": [{"key": "system.h", "range": [1.0, 2.0, 4000]}, {"key": "lkf.order", "range": [1, 3, 4000]}]},
     "campaign (grid 4000 × 4000): points 16000000 exceeds the limit of 10000000 (--max-points to raise it)"),
    ({"grid": [{"key": "system.h", "range": [1.0, 2.0, 1000]}],
      "random": {"draws": 20000, "vary": [{"key": "system.Ad", "distribution": "normal", "std": 0.1,
                                                      "mode": "add"}]}},
     "campaign (grid 1000, 20000 draws): points 20000000 exceeds the limit of 10000000 (--max-points to raise it)"),
    ({"random": {"draws": 10**12, "vary": [{"key": "system.Ad", "distribution": "normal", "std": 0.1,
                                                      "mode": "add"}]}},
     "random.draws: points 1000000000000 exceeds the limit of 10000000 (--max-points to raise it)"),
    ({"grid": [{"key": "system.h", "range": [1.0, 2.0, 10**29]}]},
     "grid[0].range: points 100000000000000000000000000000 exceeds the limit of 10000000 (--max-points to raise it)"),
])
def test_too_many_points_are_counted_not_enumerated(table, message):
    started = time.perf_counter()
    with pytest.raises(LimitError) as caught:
        CampaignSpec.from_dict({"campaign": {"design": "delay-stability"}, **table})
    assert str(caught.value) == message and time.perf_counter() - started < 1.0


def test_with_the_limit_raised_a_billion_points_cost_nothing_until_asked_for(tmp_path):
    path = campaign_file(tmp_path, F6.format(n=10**9))
    with using(max_points=2 * 10**9):
        spec = load_campaign(path)
    tracemalloc.start()
    started = time.perf_counter()
    first = list(itertools.islice(expand_points(spec), 10))
    last = list(expand_points(spec, start=10**9 - 2))
    digest = campaign_digest(spec)
    elapsed = time.perf_counter() - started
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert elapsed < 0.5 and peak < 2 * 2**20  # milliseconds and kilobytes, not 58 s and 3.6 GB
    assert spec.n_points == 10**9 and [p.index for p in first] == list(range(10))
    assert [p.inputs[0][1] for p in first[:2]] == [6.0, 6.00000001] and [p.index for p in last] == [10**9 - 2,
                                                                                                    10**9 - 1]
    assert last[-1].inputs == (("parameters.dwell_time", 16.0),) and last[-1].config["parameters"]["dwell_time"] == 16.0
    assert len(spec.grid[0].values) > LISTED_RANGE and digest.startswith("sha256:")
    with using(max_points=2 * 10**9):  # the same campaign in three numbers: the same digest
        assert campaign_digest(load_campaign(path)) == digest


@pytest.mark.slow
def test_cli_refuses_a_billion_points_at_once_and_runs_ten_with_the_flag(tmp_path, capsys):
    path = campaign_file(tmp_path, F6.format(n=10**9).replace("bipartite-switching", "delay-stability")
                         .replace("bounds.Tf_max", "bounds.certified_delay[0]")
                         .replace("parameters.dwell_time", "system.h").replace("6.0, 16.0", "1.0, 4.0"))
    out = tmp_path / "out"
    started = time.perf_counter()
    assert main(["sweep", str(path), "--out", str(out), "--limit", "1", "--quiet"]) == 2
    err = one_line(capsys.readouterr().err)
    assert time.perf_counter() - started < 5.0 and not out.exists() and "Traceback" not in err
    assert "grid[0].range: points 1000000000 exceeds the limit of 10000000 (--max-points to raise it)" in err
    assert main(["sweep", str(path), "--out", str(out), "--limit", "10", "--quiet", "--no-plots", "--json",
                 "--workers", "1", "--max-points", "1000000000"]) == 0
    payload = json_loads(capsys.readouterr().out)
    assert (payload["total"], payload["ran"], payload["counts"]) == (10, 10, {"ok": 10})


def test_a_large_two_axis_grid_is_summed_up_over_the_values_tried():
    spec = CampaignSpec.from_dict({"campaign": {"design": "delay-stability", "outputs": ["bounds.certified_delay[0]"]},
                                   "grid": [{"key": "system.h", "range": [1.0, 4.0, 3000]},
                                            {"key": "lkf.order", "range": [1, 3000, 3000]}]})
    rows = [{"point": str(p.index), "status": "ok", "reason": "", "system.h": repr(p.inputs[0][1]),
             "lkf.order": repr(p.inputs[1][1]), "bounds.certified_delay[0]": repr(p.inputs[0][1]), "values": "{}"}
            for p in itertools.chain(itertools.islice(expand_points(spec), 3),
                                     itertools.islice(expand_points(spec, start=3000), 2))]
    started = time.perf_counter()
    text = summarise(spec, rows)
    assert time.perf_counter() - started < 1.0
    assert text.count("    system.h = ") == 2  # the two values of h tried, not 3000 lines


def test_a_large_two_axis_grid_plots_only_the_cells_tried(tmp_path):
    spec = CampaignSpec.from_dict({"campaign": {"design": "delay-stability", "outputs": ["bounds.certified_delay[0]"]},
                                   "grid": [{"key": "system.h", "range": [1.0, 4.0, 3000]},
                                            {"key": "lkf.order", "range": [1, 3000, 3000]}]})
    rows = [{"point": str(p.index), "status": "ok", "reason": "", "system.h": repr(p.inputs[0][1]),
             "lkf.order": repr(p.inputs[1][1]), "bounds.certified_delay[0]": "1.0", "values": "{}"}
            for p in itertools.islice(expand_points(spec), 4)]
    started = time.perf_counter()
    names = {p.name for p in plot_campaign(spec, rows, tmp_path)}
    assert names == {"heatmap_bounds_certified_delay_0.png", "curves_bounds_certified_delay_0.png"}
    assert time.perf_counter() - started < 30.0  # 1 × 4 cells; 9 million cells and 3000 ticks took minutes


# --- F14: names a design cannot produce are refused when the campaign is read ---------------------

def test_f14_a_typo_in_outputs_names_the_entry_and_the_name_meant(tmp_path, capsys):
    text = ('[campaign]\nname = "f14"\ndesign = "bipartite-switching"\nrun = "design"\noutputs = ["bounds.Tf_maxx"]\n\n'
            '[[grid]]\nkey = "parameters.dwell_time"\nvalues = [6.0]\n')
    with pytest.raises(SpecError) as caught:
        load_campaign(campaign_file(tmp_path, text))
    assert str(caught.value) == ('campaign.outputs[0]: "bounds.Tf_maxx" is not an output of bipartite-switching '
                                 '(did you mean bounds.Tf_max?)')
    out = tmp_path / "out"
    started = time.perf_counter()
    assert main(["sweep", str(tmp_path / "c.toml"), "--out", str(out), "--quiet"]) == 2
    assert time.perf_counter() - started < 5.0 and not out.exists()  # before a cluster starts or a folder appears
    assert "did you mean bounds.Tf_max?" in capsys.readouterr().err


@pytest.mark.parametrize("design", design_names())
def test_every_name_a_real_certificate_gives_is_admitted(design):
    """The other side: no name a design really gives is refused (its embedded example, designed now)."""
    if design in ("containment-delay",):
        pytest.skip("tens of seconds to design; its names come from the same schema walk as the others'")
    certificate = design_config(design, parse_toml(example_text(design), what="example")).certificate
    assert certificate is not None
    names = flatten_certificate(certificate)
    assert names  # every design states something
    for name in names:
        assert check_name(name, "campaign.outputs[0]", design, "design") == name
    closed = certificate_names(design)
    for section in ("bounds", "gains", "estimates"):  # and the schema lists what the certificate has
        if closed[section] is not None:
            assert set(getattr(certificate, section)) <= set(closed[section].keys)


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.stem)
def test_every_shipped_campaign_names_only_what_its_design_gives(path):
    spec = load_campaign(path)
    names = certificate_names(spec.design)
    assert names["bounds"] is not None, f"{spec.design}: no closed schema, its names are not checked"
    for name in (*spec.outputs, *(c.bound for c in spec.checks if isinstance(c.bound, str))):
        assert check_name(name, "x", spec.design, spec.run) == name


_SCHEMA = {
    "description": "a closed test schema",
    "$defs": {"estimate": {"type": "object", "additionalProperties": False,
                           "properties": {"value": {"type": "number"}, "reason": {"type": "string"}}}},
    "properties": {
        "bounds": {"type": "object", "additionalProperties": False,
                   "properties": {"Tf_max": {"type": "number"}, "delay": {"type": "array"}},
                   "patternProperties": {"^rate_[0-9]+$": {"type": "number"}}},
        "gains": {"type": "object", "additionalProperties": False,
                  "properties": {"uav": {"type": "object", "additionalProperties": False,
                                         "properties": {"mu4": {"type": "number"}, "C": {"type": "array"}}},
                                 "table": {"type": "object"}}},
        "estimates": {"type": "object", "additionalProperties": False,
                      "properties": {"T_ob": {"$ref": "#/$defs/estimate"}}},
    },
}


@pytest.fixture
def closed_schema(monkeypatch):
    monkeypatch.setattr(outputs_module, "_closed_schema", lambda design: _SCHEMA)


@pytest.mark.parametrize("name, hint", [
    ("bounds.T_ob", "did you mean estimates.T_ob?"),             # moved to estimates (format 2.0)
    ("bounds.Tf_maxx", "did you mean bounds.Tf_max?"),
    ("bounds.dealy[0]", "did you mean bounds.delay[0]?"),         # the rest of the name kept
    ("gains.uav.mu5", "did you mean gains.uav.mu4?"),             # nested
    ("gains.uva.mu4", "did you mean gains.uav.mu4?"),
    ("bounds.zzz", "expected one of bounds.Tf_max, bounds.delay"),
    ("estimates.T_ob.value", "did you mean estimates.T_ob?"),     # an estimate is named by its name
    ("bounds.delay", "bounds.delay is a list: name an entry, as bounds.delay[0]"),
    ("gains.uav", "gains.uav is a table: name one of gains.uav.C, gains.uav.mu4"),
    ("bounds.Tf_max[0]", "bounds.Tf_max is a number, not a list"),
    ("gains.uav[0]", "gains.uav is a table, not a list"),
])
def test_a_name_not_in_the_closed_schema_is_refused_with_the_name_meant(closed_schema, name, hint):
    with pytest.raises(SpecError) as caught:
        check_name(name, "campaign.outputs[2]", "some-design", "design")
    message = str(caught.value)
    assert message.startswith(f'campaign.outputs[2]: "{name}" is not an output of some-design')
    if hint is not None:
        assert message.endswith(f"({hint})")


@pytest.mark.parametrize("name", ["bounds.Tf_max", "bounds.delay[3]", "bounds.rate_12", "gains.uav.mu4",
                                  "gains.uav.C[2]", "gains.table.anything.below", "estimates.T_ob"])
def test_a_name_the_closed_schema_admits_is_accepted(closed_schema, name):
    assert check_name(name, "campaign.outputs[0]", "some-design", "design") == name


def test_a_placeholder_schema_or_an_open_section_checks_nothing(monkeypatch):
    placeholder = {"description": "PLACEHOLDER: to be closed", "type": "object"}
    monkeypatch.setattr("lmi_design.certificate.design_schema", lambda design: placeholder)
    assert certificate_names("delay-stability") == {"bounds": None, "estimates": None, "gains": None}
    assert check_name("bounds.whatever[0].x", "o", "delay-stability", "design") == "bounds.whatever[0].x"
    open_bounds = {"description": "closed elsewhere", "properties": {"bounds": {"type": "object",
                                                                                "additionalProperties": True}}}
    monkeypatch.setattr("lmi_design.certificate.design_schema", lambda design: open_bounds)
    assert check_name("bounds.anything", "o", "delay-stability", "design") == "bounds.anything"


@pytest.mark.parametrize("table, message", [
    ({"campaign": {"design": "delay-stability", "outputs": ["bounds.h"]}},
     'campaign.outputs[0]: "bounds.h" is not an output of delay-stability (expected one of bounds.certified_delay)'),
    ({"campaign": {"design": "delay-stability", "outputs": ["bounds.certified_delay[0]", "gains.K"]}},
     'campaign.outputs[1]: "gains.K" is not an output of delay-stability (its certificate has no gains)'),
    ({"campaign": {"design": "delay-stability", "outputs": ["bounds.certified_delay[0", "x"]}},
     "campaign.outputs[0]: expected a dotted name starting bounds., estimates., gains. or metrics., "
     "got 'bounds.certified_delay[0'"),
    ({"campaign": {"design": "delay-stability", "outputs": ["metrics.t_end"]}},
     "campaign.outputs[0]: 'metrics.t_end' is a simulation's metric; expected run = 'simulate' or 'both', "
     "got run = 'design' (nothing is simulated)"),
    ({"campaign": {"design": "delay-stability", "run": "simulate"},
      "check": [{"name": "T", "measured": "metrics.t", "bound": "bounds.certified_dealy[0]"}]},
     'check[T].bound: "bounds.certified_dealy[0]" is not an output of delay-stability '
     '(did you mean bounds.certified_delay[0]?)'),
])
def test_campaign_names_are_checked_when_the_campaign_is_read(table, message):
    with pytest.raises(SpecError) as caught:
        CampaignSpec.from_dict(table)
    assert str(caught.value) == message


def test_metric_names_are_checked_where_a_scenario_declares_them(monkeypatch):
    import sims.delay_stability as scenario

    table = {"campaign": {"design": "delay-stability", "run": "simulate", "outputs": ["metrics.settle_time"]}}
    CampaignSpec.from_dict(table)  # no scenario declares its metrics today: any metrics.* name is accepted
    monkeypatch.setattr(scenario, "METRIC_NAMES", {"settling_time": None, "t_end": None}, raising=False)
    with pytest.raises(SpecError) as caught:
        CampaignSpec.from_dict(table)
    assert str(caught.value) == ('campaign.outputs[0]: "metrics.settle_time" is not an output of delay-stability '
                                 '(did you mean metrics.settling_time?)')


def test_an_estimate_is_a_value_of_the_point():
    from types import SimpleNamespace

    certificate = SimpleNamespace(bounds={"T_o": 1.5}, gains={}, estimates={
        "T_ob": {"value": 2.5, "reason": "not invariant under Q -> cQ"}, "T": {"value": None, "reason": "B_j may be"}})
    assert flatten_certificate(certificate) == {"bounds.T_o": 1.5, "estimates.T_ob": 2.5, "estimates.T": None}


# --- F16 and F9: bad numbers and shapes are exit 2 naming the entry --------------------------------

F16 = ('[campaign]\nname = "f16"\ndesign = "bipartite-switching"\nrun = "design"\noutputs = ["bounds.Tf_max"]\n\n'
       '[[grid]]\nkey = "parameters.dwell_time"\nvalues = {values}\n')
NON_FINITE = [("[nan]", "grid[0].values[0]", "nan"), ("[1.0, inf]", "grid[0].values[1]", "inf"),
              ("[-inf]", "grid[0].values[0]", "-inf")]


@pytest.mark.parametrize("values, entry, shown", NON_FINITE)
def test_f16_a_non_finite_grid_value_names_the_entry(tmp_path, values, entry, shown):
    with pytest.raises(SpecError) as caught:
        load_campaign(campaign_file(tmp_path, F16.format(values=values)))
    message = str(caught.value)
    assert f"c.toml': {entry}: expected a finite number" in message and message.endswith(f", got {shown}")


@pytest.mark.parametrize("values, entry, shown", NON_FINITE[:1])
def test_f16_through_the_cli_exit_2_naming_the_entry(tmp_path, capsys, values, entry, shown):
    path = campaign_file(tmp_path, F16.format(values=values))
    out = tmp_path / "out"
    assert main(["sweep", str(path), "--out", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err and not out.exists()
    assert f"{entry}: expected a finite number" in err and f", got {shown}" in err


def test_a_table_built_in_python_is_bounded_too():
    with pytest.raises(SpecError) as caught:
        CampaignSpec.from_dict({"campaign": {"design": "delay-stability"},
                                "grid": [{"key": "system.h", "values": [1.0, float("nan")]}]})
    assert str(caught.value) == "grid[0].values[1]: expected a finite number, got nan"


@pytest.mark.parametrize("text, words", [
    ('[campaign]\ndesign = "delay-stability"\n[[grid]]\nkey = "system.h"\nvalues = [1' + "0" * 400 + "]\n",
     "grid[0].values[0]: integer with more than 30 digits"),
    ('[campaign]\ndesign = "delay-stability"\nseed = 1e400\n', "campaign.seed: expected a finite number"),
    ('[campaign]\ndesign = "delay-stability"\nx = ' + "[" * 3000 + "]" * 3000 + "\n", "nesting depth"),
    ('[campaign]\ndesign = "delay-stability"\n[[grid]]\nkey = "system.h"\nvalues = [1e200]\n',
     "grid[0].values[0]: magnitude 1e+200 exceeds the limit"),
])
def test_f9_style_campaigns_are_refused_naming_the_entry(tmp_path, capsys, text, words):
    path = campaign_file(tmp_path, text)
    with pytest.raises(SpecError) as caught:
        load_campaign(path)
    assert words in one_line(str(caught.value))
    assert main(["sweep", str(path), "--out", str(tmp_path / "out"), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert words in one_line(err) and "Traceback" not in err


def test_a_bad_byte_or_a_bad_base_file_names_the_file(tmp_path):
    path = tmp_path / "c.toml"
    path.write_bytes(b'[campaign]\ndesign = "delay-stability"\nname = "caf\xe9"\n')
    with pytest.raises(SpecError, match=r"not valid UTF-8 \(byte 0xe9 at offset 49\)"):
        load_campaign(path)
    (tmp_path / "base.toml").write_text(example_text("delay-stability").replace("h = 4.0", "h = nan"))
    with pytest.raises(SpecError) as caught:
        load_campaign(campaign_file(tmp_path, '[campaign]\ndesign = "delay-stability"\nbase = "base.toml"\n'))
    assert "campaign.base" in str(caught.value) and "system.h: expected a finite number, got nan" in str(caught.value)


# --- F20c: an infeasible design is an answer of the campaign, not a failure -----------------------

def test_f20c_an_infeasible_point_is_counted_infeasible_not_failed(tmp_path, capsys):
    text = ('[campaign]\nname = "f20inf"\ndesign = "bipartite-switching"\nrun = "design"\noutputs = ["bounds.Tf_max"]\n'
            '\n[[grid]]\nkey = "parameters.dwell_time"\nvalues = [1.0]\n')
    path = campaign_file(tmp_path, text)
    (point,) = expand_points(load_campaign(path))
    result = run_point(point)
    assert result.status == "infeasible" and "T_c,min" in result.reason
    out = tmp_path / "out"
    assert main(["sweep", str(path), "--out", str(out), "--workers", "1", "--no-plots"]) == 0
    captured = capsys.readouterr()
    assert "status: infeasible 1" in captured.out
    assert "1/1  ok 0  infeasible 1  failed 0  remaining 0" in captured.err  # the progress bar too
    assert main(["sweep", str(path), "--out", str(out), "--resume", "--quiet", "--json"]) == 0
    assert json_loads(capsys.readouterr().out)["counts"] == {"infeasible": 1}


def test_progress_counts_infeasible_apart_from_failed():
    state = Progress(total=10, skipped=0, done=6, failed=1, elapsed=3.0, infeasible=2)
    assert "ok 3  infeasible 2  failed 1  remaining 4" in state.line()
    assert "ok 6  infeasible 0  failed 0" in Progress(total=6, skipped=0, done=6, failed=0, elapsed=1.0).line()


def test_the_callers_limits_travel_with_each_task() -> None:
    # a worker process starts with the default limits; run_points applies the driver's
    from lmi_design.campaign.points import expand_points
    from lmi_design.campaign.spec import CampaignSpec
    from lmi_design.campaign.task import run_points
    from stability.limits import Limits

    spec = CampaignSpec.from_dict({"campaign": {"design": "delay-stability"},
                                   "grid": [{"key": "system.h", "values": [1.0]}]})
    points = list(expand_points(spec))
    assert [r.status for r in run_points(points)] == ["ok"]
    tight = run_points(points, limits=Limits(max_states=1))
    assert tight[0].status == "invalid" and "--max-states" in tight[0].reason
