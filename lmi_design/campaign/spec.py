"""A campaign as data: which design, which base config, which axes, what to run at each point.

A campaign file is TOML::

    [campaign]
    name = "zhou2025-delay-uncertainty"
    design = "containment-delay"        # a registered design (design-gains list)
    example = "zhou2025"                # its embedded example as the base; or base = "my.toml"
    run = "design"                      # "design" (+ verify) | "simulate" | "both" (design, verify, simulate)
    seed = 2026                         # the random draws' seed
    outputs = ["bounds.decay_rate"]     # dotted names given their own column (optional): bounds.*,
                                        # gains.*, estimates.* (names the design's schema lists) or
                                        # metrics.* (campaign.outputs.check_name)
    design_once = false                 # true: design the base once; each point re-verifies those
                                        # gains on its own config, then simulates (Monte Carlo)
    batch = 1                           # points per task; a scenario with simulate_certificates
                                        # integrates a task's draws together (--batch overrides)

    [[grid]]                            # the grid: the product of the axes, the last one fastest
    key = "delays.tau2"
    values = [0.1, 0.2, 0.3]            # or range = [start, stop, num] (numpy.linspace, never expanded)
    mode = "set"                        # "set" | "scale" (times the base value) | "add"

    [random]                            # random draws at every grid point (optional)
    draws = 1000
    [[random.vary]]
    key = "simulation.x0"
    distribution = "uniform"            # uniform (low, high) | normal (mean, std)
    low = -1.0                          #   | drop_rows (p) | drop_entries (p, symmetric)
    high = 1.0
    mode = "add"

    [[check]]                           # a stated bound each point must respect (optional)
    name = "settling"
    measured = "metrics.settling_time"
    bound = "bounds.t_max"
    relation = "<="
    horizon = "metrics.t_end"           # optional: no settling time in a run this long = violated

    [simulate]                          # keyword options of the design's simulate_certificate
    t_end = 10.0

Keys are dotted paths into the design's config table; a grid or random key must exist in the base
config (a typo is an error, not a silent new key). The file is read within the limits of
:mod:`stability.limits`, and the number of points (grid × draws) is computed, never enumerated, and
bounded by ``max_points`` (``--max-points``).
"""

from __future__ import annotations

import math
import sys
import tomllib
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from lmi_design.registry import design_names, example_text, get_design
from stability._checks import finite_number
from stability.errors import SpecError
from stability.limits import check_size, check_tree, current, parse_toml, read_text

__all__ = ["GridAxis", "GridRange", "RandomVary", "BoundCheck", "CampaignSpec", "load_campaign", "RUN_MODES",
           "MODES", "DISTRIBUTIONS", "RELATIONS", "integer_at_least"]

RUN_MODES = ("design", "simulate", "both")
MODES = ("set", "scale", "add")
DISTRIBUTIONS = ("uniform", "normal", "drop_rows", "drop_entries")
RELATIONS = ("<=", "<", ">=", ">")
_SECTIONS = {"campaign", "grid", "random", "check", "simulate"}
_CAMPAIGN_KEYS = {"name", "design", "example", "base", "run", "seed", "solver", "outputs", "design_once", "batch"}


def _text(value: Any, name: str, choices: tuple[str, ...] | None = None) -> str:
    if not isinstance(value, str) or not value:
        raise SpecError(name, f"expected a non-empty string, got {value!r}")
    if choices is not None and value not in choices:
        raise SpecError(name, f"expected one of {', '.join(choices)}, got {value!r}")
    return value


def integer_at_least(value: Any, name: str, low: int, meaning: str = "") -> int:
    """``value`` if it is an integer (not a bool) ``>= low``, else a :class:`SpecError` naming ``name``.

    Examples
    --------
    >>> integer_at_least(3, "campaign.batch", 1)
    3
    >>> integer_at_least(0, "--batch", 1, " (points per task)")
    Traceback (most recent call last):
    ...
    stability.errors.SpecError: --batch: expected an integer >= 1 (points per task), got 0
    """
    if isinstance(value, bool) or not isinstance(value, int) or value < low:
        raise SpecError(name, f"expected an integer >= {low}{meaning}, got {value!r}")
    return value


def _unknown(table: Mapping[str, Any], allowed: set[str], where: str) -> None:
    extra = sorted(set(table) - allowed)
    if extra:
        raise SpecError(f"{where}.{extra[0]}", f"unknown key; expected one of {', '.join(sorted(allowed))}")


@dataclass(frozen=True)
class GridRange(Sequence):
    """The values of ``range = [start, stop, num]``, computed on demand: ``num`` evenly spaced floats.

    Value ``k`` is ``start + k·step`` (``step = (stop − start)/(num − 1)``) rounded to 12
    significant digits, so that 0.1 + 1·0.1 reads 0.2. Nothing is stored but the three numbers: a
    range of 10⁹ values costs as little as one of 3, and a campaign that runs 10 of its points
    computes 10 values (``--limit``).

    Examples
    --------
    >>> values = GridRange(0.1, 0.3, 3)
    >>> len(values), values[1], tuple(values), values[-1]
    (3, 0.2, (0.1, 0.2, 0.3), 0.3)
    >>> GridRange(6.0, 16.0, 10**9)[10**9 - 1]
    16.0
    """

    start: float
    stop: float
    num: int

    def __post_init__(self) -> None:
        object.__setattr__(self, "start", finite_number(self.start, "range[0]"))
        object.__setattr__(self, "stop", finite_number(self.stop, "range[1]"))
        # len() of a Sequence must fit in a C ssize_t; campaigns are bounded far below by max_points
        if isinstance(self.num, bool) or not isinstance(self.num, int) or not 1 <= self.num <= sys.maxsize:
            raise SpecError("range[2]", f"expected an integer num in [1, {sys.maxsize}], got {self.num!r}")

    def __len__(self) -> int:
        return self.num

    def __getitem__(self, k: Any) -> Any:
        if isinstance(k, slice):
            return tuple(self[i] for i in range(*k.indices(self.num)))
        if k < 0:
            k += self.num
        if not 0 <= k < self.num:
            raise IndexError(f"range value {k} of {self.num}")
        step = (self.stop - self.start) / (self.num - 1) if self.num > 1 else 0.0
        # the same arithmetic as the tuple this used to be: the points' configs, hence their
        # digests, are unchanged
        return float(f"{self.start + k * step:.12g}")

    def __iter__(self) -> Iterator[float]:
        return (self[k] for k in range(self.num))


@dataclass(frozen=True, kw_only=True)
class GridAxis:
    """One grid axis: ``key`` takes each of ``values`` (``mode`` says how it meets the base value).

    ``values`` is a tuple (``values = [...]``) or a :class:`GridRange` (``range = [start, stop, num]``),
    which is never expanded: the campaign's points are computed one by one from their index.

    Examples
    --------
    >>> axis = GridAxis.from_dict({"key": "delays.tau2", "range": [0.1, 0.3, 3]}, 0)
    >>> tuple(axis.values), axis.size
    ((0.1, 0.2, 0.3), 3)
    """

    key: str
    values: tuple | GridRange
    mode: str = "set"

    def __post_init__(self) -> None:
        _text(self.key, "grid.key")
        _text(self.mode, f"grid[{self.key}].mode", MODES)
        if isinstance(self.values, GridRange):
            return  # finite by construction (start and stop are)
        if not isinstance(self.values, tuple) or not self.values:
            raise SpecError(f"grid[{self.key}].values", f"expected a non-empty list, got {self.values!r}")
        if self.mode != "set":
            for value in self.values:
                finite_number(value, f"grid[{self.key}].values")

    @property
    def size(self) -> int:
        """Number of values."""
        return len(self.values)

    @property
    def source(self) -> str:
        """The file's key the values came from: ``range`` or ``values`` (to name it in errors)."""
        return "range" if isinstance(self.values, GridRange) else "values"

    @classmethod
    def from_dict(cls, table: Any, index: int) -> GridAxis:
        """From one ``[[grid]]`` table (``index`` names it in errors)."""
        where = f"grid[{index}]"
        if not isinstance(table, Mapping):
            raise SpecError(where, f"expected a table, got {table!r}")
        _unknown(table, {"key", "values", "range", "mode"}, where)
        if ("values" in table) == ("range" in table):
            raise SpecError(where, "expected exactly one of values = [...] or range = [start, stop, num]")
        if "range" in table:
            spread = table["range"]
            if not isinstance(spread, list) or len(spread) != 3:
                raise SpecError(f"{where}.range", f"expected [start, stop, num], got {spread!r}")
            start, stop = finite_number(spread[0], f"{where}.range[0]"), finite_number(spread[1], f"{where}.range[1]")
            num = spread[2]
            if isinstance(num, bool) or not isinstance(num, int) or num < 1:
                raise SpecError(f"{where}.range[2]", f"expected an integer num >= 1, got {num!r}")
            # before anything is sized by num: an axis alone already has num points
            check_size(num, "max_points", f"{where}.range", "points")
            values: tuple | GridRange = GridRange(start, stop, num)
        else:
            if not isinstance(table["values"], list):
                raise SpecError(f"{where}.values", f"expected a list, got {table['values']!r}")
            values = tuple(table["values"])
        return cls(key=_text(table.get("key"), f"{where}.key"), values=values, mode=table.get("mode", "set"))


@dataclass(frozen=True, kw_only=True)
class RandomVary:
    """One random input: ``key`` drawn from ``distribution`` with ``params`` at every draw.

    ``uniform`` (``low``, ``high``) and ``normal`` (``mean``, ``std``) draw a value of the base
    value's shape; ``drop_rows`` removes each row of a list (an edge list) with probability ``p``;
    ``drop_entries`` zeroes each nonzero off-diagonal entry of a matrix with probability ``p``
    (``symmetric = true`` drops ``(i, j)`` and ``(j, i)`` together).

    Examples
    --------
    >>> RandomVary.from_dict({"key": "x0", "distribution": "normal", "std": 0.1}, 0).params
    (('mean', 0.0), ('std', 0.1))
    """

    key: str
    distribution: str
    params: tuple = ()
    mode: str = "set"

    _PARAMS = {"uniform": {"low": 0.0, "high": 1.0}, "normal": {"mean": 0.0, "std": 1.0},
               "drop_rows": {"p": 0.1}, "drop_entries": {"p": 0.1, "symmetric": False}}

    def __post_init__(self) -> None:
        _text(self.key, "random.vary.key")
        _text(self.distribution, f"random.vary[{self.key}].distribution", DISTRIBUTIONS)
        _text(self.mode, f"random.vary[{self.key}].mode", MODES)
        p = dict(self.params)
        where = f"random.vary[{self.key}]"
        if self.distribution == "uniform" and not p["low"] < p["high"]:
            raise SpecError(f"{where}.high", f"expected low < high, got low = {p['low']:g}, high = {p['high']:g}")
        if self.distribution == "normal" and not p["std"] >= 0.0:
            raise SpecError(f"{where}.std", f"expected std >= 0, got {p['std']:g}")
        if self.distribution.startswith("drop"):
            if not 0.0 <= p["p"] <= 1.0:
                raise SpecError(f"{where}.p", f"expected a probability in [0, 1], got {p['p']:g}")
            if self.mode != "set":
                raise SpecError(f"{where}.mode", f"expected 'set' for {self.distribution}, got {self.mode!r}")

    @property
    def param(self) -> dict[str, Any]:
        """The distribution's parameters as a dict."""
        return dict(self.params)

    @classmethod
    def from_dict(cls, table: Any, index: int) -> RandomVary:
        """From one ``[[random.vary]]`` table."""
        where = f"random.vary[{index}]"
        if not isinstance(table, Mapping):
            raise SpecError(where, f"expected a table, got {table!r}")
        distribution = _text(table.get("distribution"), f"{where}.distribution", DISTRIBUTIONS)
        defaults = cls._PARAMS[distribution]
        _unknown(table, {"key", "distribution", "mode", *defaults}, where)
        params = []
        for name, default in defaults.items():
            value = table.get(name, default)
            if isinstance(default, bool):
                if not isinstance(value, bool):
                    raise SpecError(f"{where}.{name}", f"expected true or false, got {value!r}")
            else:
                value = finite_number(value, f"{where}.{name}")
            params.append((name, value))
        return cls(key=_text(table.get("key"), f"{where}.key"), distribution=distribution, params=tuple(params),
                   mode=table.get("mode", "set"))


@dataclass(frozen=True, kw_only=True)
class BoundCheck:
    """``measured relation bound`` at every point, both dotted names into ``bounds.*``/``metrics.*``.

    ``bound`` may also be a number. A point where either side is missing records ``"missing"``,
    except with ``horizon``: for a measured *time* that a run reports as missing when the event
    never happened (a convergence or entry time of a run that never converged), ``horizon`` names
    the run's length, and a missing time in a run at least as long as the bound is ``"violated"``
    (the event did not happen by the bound); in a shorter run it stays ``"missing"`` (undecided).
    Only with ``<=`` and ``<``.

    Examples
    --------
    >>> BoundCheck(name="T", measured="metrics.t", bound="bounds.t_max").holds(1.0, 2.0)
    True
    >>> BoundCheck(name="T", measured="metrics.t", bound=2.0, horizon="metrics.t_end").verdict(None, 2.0, 5.0)
    'violated'
    """

    name: str
    measured: str
    bound: str | float
    relation: str = "<="
    horizon: str | None = None

    def __post_init__(self) -> None:
        _text(self.name, "check.name")
        _text(self.measured, f"check[{self.name}].measured")
        if not isinstance(self.bound, str):
            object.__setattr__(self, "bound", finite_number(self.bound, f"check[{self.name}].bound"))
        _text(self.relation, f"check[{self.name}].relation", RELATIONS)
        if self.horizon is not None:
            _text(self.horizon, f"check[{self.name}].horizon")
            if self.relation not in ("<=", "<"):
                raise SpecError(f"check[{self.name}].horizon", "expected only with relation '<=' or '<' (a time "
                                                               f"that must come by the bound), got {self.relation!r}")

    def verdict(self, measured: Any, bound: Any, horizon: Any = None) -> str:
        """``"held"``, ``"violated"`` or ``"missing"`` for the point's values (class doc)."""
        def number(x: Any) -> bool:  # an infinite or NaN time compares as it must: not by the bound
            return isinstance(x, (int, float)) and not isinstance(x, bool)

        if not number(bound):
            return "missing"
        if number(measured):
            return "held" if self.holds(float(measured), float(bound)) else "violated"
        if measured is None and self.horizon is not None and number(horizon) and horizon >= bound:
            return "violated"
        return "missing"

    def holds(self, measured: float, bound: float) -> bool:
        """Whether ``measured relation bound``."""
        return {"<=": measured <= bound, "<": measured < bound, ">=": measured >= bound,
                ">": measured > bound}[self.relation]


@dataclass(frozen=True, kw_only=True)
class CampaignSpec:
    """A whole campaign (module doc for the file format).

    ``base`` is the design's config table the axes vary; ``simulate`` the keyword options of the
    design's ``simulate_certificate`` (checked against its signature when the campaign runs).
    ``design_once``: the base config is designed once and every point keeps those gains; its
    certificate is the base one with the point's problem, re-verified from scratch (so a point whose
    varied keys the gains do not cover is ``not_verified``, never simulated as if certified).
    ``batch``: points per Dask task (:func:`lmi_design.campaign.task.run_points`). It decides how the
    work is cut, not what a point is: it is in neither a point's digest nor the campaign's, so a
    resume may use another one.

    Examples
    --------
    >>> spec = CampaignSpec.from_dict({"campaign": {"design": "delay-stability", "run": "design"},
    ...                                "grid": [{"key": "system.h", "values": [1.0, 2.0]}]})
    >>> spec.n_points, spec.grid[0].key
    (2, 'system.h')
    """

    name: str
    design: str
    base: dict = field(repr=False)
    run: str = "design"
    seed: int = 0
    solver: str | None = None
    outputs: tuple[str, ...] = ()
    design_once: bool = False
    batch: int = 1
    grid: tuple[GridAxis, ...] = ()
    draws: int = 0
    vary: tuple[RandomVary, ...] = ()
    checks: tuple[BoundCheck, ...] = ()
    simulate: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        _text(self.design, "campaign.design", design_names())
        _text(self.run, "campaign.run", RUN_MODES)
        integer_at_least(self.seed, "campaign.seed", 0)
        integer_at_least(self.draws, "random.draws", 0)
        if not isinstance(self.design_once, bool):
            raise SpecError("campaign.design_once", f"expected true or false, got {self.design_once!r}")
        integer_at_least(self.batch, "campaign.batch", 1, " (points per task)")
        if self.design_once and self.run == "design":
            raise SpecError("campaign.design_once", "expected run = 'simulate' or 'both' (design once, then "
                                                    "verify and simulate each point), got run = 'design'")
        if self.vary and self.draws == 0:
            raise SpecError("random.draws", "expected draws >= 1 with [[random.vary]] entries, got 0")
        keys = [axis.key for axis in self.grid] + [v.key for v in self.vary]
        repeated = sorted({k for k in keys if keys.count(k) > 1})
        if repeated:
            raise SpecError(f"grid/random key {repeated[0]!r}", "varied twice; each key may appear once")
        names = [c.name for c in self.checks]
        if len(set(names)) != len(names):
            raise SpecError("check.name", f"expected distinct names, got {names}")
        if self.run == "design" and (self.simulate or any(_side(c.measured) == "metrics" for c in self.checks)):
            raise SpecError("campaign.run", "expected 'simulate' or 'both' with [simulate] options or checks "
                                            "on metrics.*, got 'design'")
        self._check_size()
        from lmi_design.campaign.outputs import check_name  # what a design can produce lives there

        for k, name in enumerate(self.outputs):
            check_name(name, f"campaign.outputs[{k}]", self.design, self.run)
        for check in self.checks:
            for role in ("measured", "bound", "horizon"):
                name = getattr(check, role)
                if isinstance(name, str):
                    check_name(name, f"check[{check.name}].{role}", self.design, self.run)
        from lmi_design.campaign.points import check_keys  # the override rules live with the points
        check_keys(self)

    def _check_size(self) -> None:
        """Refuse, by arithmetic alone, a campaign of more points than ``max_points``."""
        for k, axis in enumerate(self.grid):
            check_size(axis.size, "max_points", f"grid[{k}].{axis.source}", "points")
        check_size(self.draws, "max_points", "random.draws", "points")
        if self.n_points > current().max_points:
            sizes = " × ".join(str(axis.size) for axis in self.grid) or "1"
            draws = f", {self.draws} draws" if self.draws else ""
            check_size(self.n_points, "max_points", f"campaign (grid {sizes}{draws})", "points")

    @property
    def n_grid(self) -> int:
        """Number of grid points (1 without a grid)."""
        return math.prod(axis.size for axis in self.grid)

    @property
    def n_points(self) -> int:
        """Number of points: grid points times draws (each at least 1)."""
        return self.n_grid * max(self.draws, 1)

    @classmethod
    def from_dict(cls, table: Mapping[str, Any], *, folder: Path | None = None) -> CampaignSpec:
        """From a parsed campaign file; ``folder`` resolves a relative ``base`` path."""
        if not isinstance(table, Mapping):
            raise SpecError("campaign file", f"expected a table, got {type(table).__name__}")
        # a table built in Python has not been through parse_toml: nan in a grid, a huge integer or a
        # deep nesting is refused here, naming the entry, and not as a traceback of a later json.dumps
        check_tree(table)
        _unknown(table, _SECTIONS, "(top level)")
        head = table.get("campaign")
        if not isinstance(head, Mapping):
            raise SpecError("campaign", "expected a [campaign] table with at least design = \"...\"")
        _unknown(head, _CAMPAIGN_KEYS, "campaign")
        design = _text(head.get("design"), "campaign.design", design_names())
        base = _base_config(design, head, folder)
        grid = table.get("grid", [])
        if not isinstance(grid, list):
            raise SpecError("grid", f"expected [[grid]] tables, got {grid!r}")
        random = table.get("random", {})
        if not isinstance(random, Mapping):
            raise SpecError("random", f"expected a [random] table, got {random!r}")
        _unknown(random, {"draws", "vary"}, "random")
        vary = random.get("vary", [])
        if not isinstance(vary, list):
            raise SpecError("random.vary", f"expected [[random.vary]] tables, got {vary!r}")
        checks = table.get("check", [])
        if not isinstance(checks, list):
            raise SpecError("check", f"expected [[check]] tables, got {checks!r}")
        for k, c in enumerate(checks):
            if not isinstance(c, Mapping):
                raise SpecError(f"check[{k}]", f"expected a table, got {c!r}")
            _unknown(c, {"name", "measured", "bound", "relation", "horizon"}, f"check[{k}]")
        simulate = table.get("simulate", {})
        if not isinstance(simulate, Mapping):
            raise SpecError("simulate", f"expected a [simulate] table, got {simulate!r}")
        outputs = head.get("outputs", [])
        if not isinstance(outputs, list) or not all(isinstance(o, str) for o in outputs):
            raise SpecError("campaign.outputs", f"expected a list of dotted names, got {outputs!r}")
        return cls(name=_text(head.get("name", design), "campaign.name"), design=design, base=base,
                   run=head.get("run", "design"), seed=head.get("seed", 0), solver=head.get("solver"),
                   design_once=head.get("design_once", False), batch=head.get("batch", 1),
                   outputs=tuple(outputs), grid=tuple(GridAxis.from_dict(a, k) for k, a in enumerate(grid)),
                   draws=random.get("draws", 0), vary=tuple(RandomVary.from_dict(v, k) for k, v in enumerate(vary)),
                   checks=tuple(BoundCheck(name=c.get("name", f"check{k}"), measured=c.get("measured"),
                                           bound=c.get("bound"), relation=c.get("relation", "<="),
                                           horizon=c.get("horizon"))
                                for k, c in enumerate(checks)),
                   simulate=dict(simulate))


def _side(name: Any) -> str:
    return name.split(".", 1)[0] if isinstance(name, str) else "number"


def _parse(text: str, what: str) -> dict:
    """:func:`~stability.limits.parse_toml`, naming the entry of a non-finite number.

    ``parse_toml`` refuses ``nan``, ``inf`` and an overflowing ``1e400`` as the parser reads them,
    before anything knows where they are (``number: nan overflows float64``). Then the text, known
    to be valid TOML, is read again with plain floats and :func:`~stability.limits.check_tree` finds
    the entry: ``grid[0].values[0]: expected a finite number, got nan``.
    """
    try:
        return parse_toml(text, what=what)
    except SpecError as exc:
        if exc.field != f"{what}: number":
            raise
        try:
            document = tomllib.loads(text)
        except (RecursionError, ValueError):  # TOMLDecodeError is a ValueError
            raise exc from None
        literal = exc.message.split()[0] if exc.message else ""
        try:
            check_tree(document)
        except SpecError as located:
            message = located.message
            if literal.lstrip("+-") not in ("nan", "inf"):
                message = f"expected a finite number, got {literal} (it overflows float64)"
            raise type(located)(f"{what}: {located.field}", message) from None
        raise


def _base_config(design: str, head: Mapping[str, Any], folder: Path | None) -> dict:
    if "example" in head and "base" in head:
        raise SpecError("campaign.base", "expected one of base = \"file.toml\" or example = \"name\", got both")
    if "base" in head:
        path = Path(_text(head["base"], "campaign.base"))
        if not path.is_absolute() and folder is not None:
            path = folder / path
        return _parse(read_text(path, what="campaign.base"), f"campaign.base {str(path)!r}")
    example = head.get("example")
    if example is not None:
        _text(example, "campaign.example", tuple(get_design(design).examples) or None)
    return parse_toml(example_text(design, example), what=f"{design}'s embedded example")


def load_campaign(path: str | Path) -> CampaignSpec:
    """Read and validate a campaign file, within the limits in force (:mod:`stability.limits`).

    At most ``max_file_bytes + 1`` bytes are read; bytes that are not UTF-8, deep nesting, long
    integers and non-finite or huge numbers are refused naming the entry, and the number of points
    is computed (never enumerated) and checked against ``max_points``.

    Raises
    ------
    SpecError
        An unreadable or invalid file, naming the field and the value
        (``CAMPAIGN.toml 'f16.toml': grid[0].values[0]: expected a finite number, got nan``).

    Examples
    --------
    >>> import tempfile
    >>> folder = Path(tempfile.mkdtemp())
    >>> _ = (folder / "c.toml").write_text('[campaign]\\ndesign = "delay-stability"\\n'
    ...                                    '[[grid]]\\nkey = "system.h"\\nrange = [1.0, 4.0, 1000000000]\\n')
    >>> load_campaign(folder / "c.toml")
    Traceback (most recent call last):
    ...
    stability.errors.LimitError: grid[0].range: points 1000000000 exceeds the limit of 10000000 (--max-points to raise it)
    """
    path = Path(path)
    table = _parse(read_text(path, what="CAMPAIGN.toml"), f"CAMPAIGN.toml {str(path)!r}")
    return CampaignSpec.from_dict(table, folder=path.parent)
