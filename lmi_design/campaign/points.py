"""A campaign's points: the base config with one grid value per axis and one random draw, and its digest.

Point ``n`` is grid point ``n // draws`` (the axes in file order, the last one fastest) with draw
``n % draws``; each point is computed from its index alone (:func:`point_position`), so a campaign
of 10⁹ points costs nothing until its points are asked for, and ``--limit 10`` makes 10. Draw ``d``
uses ``numpy.random.default_rng(seed)`` with
``seed = SeedSequence([campaign seed, d]).generate_state(1)[0]``, the same at every grid point
(common random numbers: the grid's effect is not blurred by different draws), and stored in the
point's row so that one point can be reproduced on its own. The digest of a point is the SHA-256
of its canonical JSON (design, full config, run, solver, simulate options, design_once):
``--resume`` keys on it.
"""

from __future__ import annotations

import copy
import hashlib
import json
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from stability.errors import SpecError

__all__ = ["CampaignPoint", "expand_points", "point_position", "apply_override", "check_keys", "canonical_json"]


def canonical_json(value: Any) -> str:
    """Sorted keys, no spaces, no NaN: the text a digest is taken of."""
    return json.dumps(value, sort_keys=True, separators=(",", ":"), allow_nan=False)


@dataclass(frozen=True)
class CampaignPoint:
    """One pure task: everything needed to design (and simulate) one point, nothing shared.

    Attributes
    ----------
    index : int
        Position in the campaign (``grid_index · max(draws, 1) + draw``).
    design, run, solver : str
        As in the campaign.
    config_json : str
        The full config table of this point (canonical JSON, so the point stays hashable).
    inputs : tuple of (key, value)
        The grid values of this point.
    draws : tuple of (key, value)
        The random values of this point (empty without ``[random]``).
    seed : int or None
        The draw's seed (None without ``[random]``).
    simulate_json : str
        The ``[simulate]`` options (canonical JSON).
    design_once : bool
        The gains come from the campaign's base design (:mod:`lmi_design.campaign.spec`).
    """

    index: int
    design: str
    run: str
    solver: str | None
    config_json: str
    inputs: tuple
    draws: tuple
    seed: int | None
    simulate_json: str = "{}"
    design_once: bool = False

    @property
    def config(self) -> dict:
        """A fresh copy of the config table."""
        return json.loads(self.config_json)

    @property
    def simulate_options(self) -> dict:
        """A fresh copy of the ``[simulate]`` options."""
        return json.loads(self.simulate_json)

    @property
    def digest(self) -> str:
        """``sha256:`` of the point's spec (what ``--resume`` keys on)."""
        text = canonical_json({"design": self.design, "run": self.run, "solver": self.solver,
                               "config": self.config, "simulate": self.simulate_options,
                               "design_once": self.design_once})
        return "sha256:" + hashlib.sha256(text.encode()).hexdigest()


def _lookup(config: Mapping[str, Any], key: str) -> tuple[Mapping[str, Any], str]:
    *parents, leaf = key.split(".")
    table: Any = config
    for depth, part in enumerate(parents):
        if not isinstance(table, Mapping) or part not in table:
            known = ", ".join(sorted(table)) if isinstance(table, Mapping) else "(not a table)"
            raise SpecError(f"key {key!r}", f"no table {'.'.join(parents[:depth + 1])!r} in the base config "
                                            f"(it has: {known})")
        table = table[part]
    if not isinstance(table, Mapping):
        raise SpecError(f"key {key!r}", f"{'.'.join(parents)!r} is not a table in the base config")
    return table, leaf


def _combine(base: Any, value: Any, mode: str, key: str) -> Any:
    if mode == "set":
        return value
    try:
        array = np.asarray(base, dtype=float)
    except (TypeError, ValueError):
        raise SpecError(f"key {key!r}", f"mode {mode!r} needs a numeric base value, got {base!r}") from None
    out = array * value if mode == "scale" else array + np.asarray(value, dtype=float)
    return out.tolist() if out.ndim else float(out)


def apply_override(config: dict, key: str, value: Any, mode: str = "set") -> None:
    """Set dotted ``key`` of ``config`` in place (``mode`` ``set``, ``scale`` or ``add``).

    The key must exist in ``config``, except that ``set`` may add a new key to an existing table.

    Examples
    --------
    >>> config = {"delays": {"tau2": 0.35}, "uncertainty": {"E": [[2.0, 0.0], [0.0, 2.0]]}}
    >>> apply_override(config, "delays.tau2", 0.5)
    >>> apply_override(config, "uncertainty.E", 0.5, "scale")
    >>> config
    {'delays': {'tau2': 0.5}, 'uncertainty': {'E': [[1.0, 0.0], [0.0, 1.0]]}}
    """
    table, leaf = _lookup(config, key)
    if leaf not in table and mode != "set":
        raise SpecError(f"key {key!r}", f"not in the base config (table has: {', '.join(sorted(table))})")
    table[leaf] = _combine(table.get(leaf), value, mode, key)  # type: ignore[index]


def check_keys(spec: Any) -> None:
    """Every grid and random key must exist in ``spec.base`` (raises SpecError naming the key)."""
    for item in (*spec.grid, *spec.vary):
        table, leaf = _lookup(spec.base, item.key)
        if leaf not in table:
            raise SpecError(f"key {item.key!r}", f"not in the base config (table has: {', '.join(sorted(table))})")


def _draw(rng: np.random.Generator, vary: Any, base: Any) -> Any:
    p = vary.param
    if vary.distribution in ("uniform", "normal"):
        shape = np.shape(base) if vary.mode != "set" or isinstance(base, list) else ()
        sample = (rng.uniform(p["low"], p["high"], size=shape) if vary.distribution == "uniform"
                  else rng.normal(p["mean"], p["std"], size=shape))
        return sample.tolist() if np.ndim(sample) else float(sample)
    if not isinstance(base, list):
        raise SpecError(f"random.vary[{vary.key}]", f"{vary.distribution} needs a list base value, got {base!r}")
    if vary.distribution == "drop_rows":
        keep = rng.random(len(base)) >= p["p"]
        return [row for row, kept in zip(base, keep) if kept]
    matrix = np.array(base, dtype=float)
    if matrix.ndim != 2 or matrix.shape[0] != matrix.shape[1]:
        raise SpecError(f"random.vary[{vary.key}]", f"drop_entries needs a square matrix, got shape {matrix.shape}")
    drop = rng.random(matrix.shape) < p["p"]
    if p["symmetric"]:
        drop = np.triu(drop, 1)
        drop = drop | drop.T
    np.fill_diagonal(drop, False)
    matrix[drop] = 0.0
    return matrix.tolist()


def draw_seed(campaign_seed: int, draw: int) -> int:
    """The seed of draw ``draw`` (module doc)."""
    return int(np.random.SeedSequence([campaign_seed, draw]).generate_state(1)[0])


def point_position(spec: Any, index: int) -> tuple[tuple[int, ...], int]:
    """Where point ``index`` lies: the index into each grid axis's values, and its draw.

    Mixed-radix arithmetic on the index (the last axis fastest, the draw fastest of all), so any
    point is found at once, in a grid of any size.

    Examples
    --------
    >>> from lmi_design.campaign.spec import CampaignSpec
    >>> spec = CampaignSpec.from_dict({"campaign": {"design": "delay-stability"},
    ...                                "grid": [{"key": "system.h", "values": [1.0, 2.0]},
    ...                                         {"key": "lkf.order", "values": [1, 2, 3]}]})
    >>> [point_position(spec, n)[0] for n in (0, 1, 3, 5)]
    [(0, 0), (0, 1), (1, 0), (1, 2)]
    """
    grid_index, draw = divmod(index, max(spec.draws, 1))
    positions = []
    for axis in reversed(spec.grid):
        grid_index, k = divmod(grid_index, axis.size)
        positions.append(k)
    return tuple(reversed(positions)), draw


def _point(spec: Any, index: int, simulate_json: str) -> CampaignPoint:
    positions, draw = point_position(spec, index)
    values = [axis.values[k] for axis, k in zip(spec.grid, positions)]
    config = copy.deepcopy(spec.base)
    for axis, value in zip(spec.grid, values):
        apply_override(config, axis.key, value, axis.mode)
    drawn, seed = [], None
    if spec.draws:
        seed = draw_seed(spec.seed, draw)
        rng = np.random.default_rng(seed)
        for vary in spec.vary:
            table, leaf = _lookup(config, vary.key)
            value = _draw(rng, vary, table[leaf])
            apply_override(config, vary.key, value, vary.mode)
            drawn.append((vary.key, value))
    return CampaignPoint(index=index, design=spec.design, run=spec.run, solver=spec.solver,
                         config_json=canonical_json(config),
                         inputs=tuple((axis.key, value) for axis, value in zip(spec.grid, values)),
                         draws=tuple(drawn), seed=seed, simulate_json=simulate_json,
                         design_once=spec.design_once)


def expand_points(spec: Any, *, start: int = 0) -> Iterator[CampaignPoint]:
    """The campaign's points in order, from index ``start``, each made only when asked for.

    Nothing is enumerated ahead: the first point of a campaign of 10⁹ comes as fast as that of a
    campaign of one, and a ``start`` deep in the campaign is reached at once (:func:`point_position`).

    Raises
    ------
    SpecError
        A grid or random key not in the base config, or a mode that does not fit its value.

    Examples
    --------
    >>> from lmi_design.campaign.spec import CampaignSpec
    >>> spec = CampaignSpec.from_dict({"campaign": {"design": "delay-stability"},
    ...                                "grid": [{"key": "system.h", "values": [1.0, 2.0]}]})
    >>> [(p.index, p.inputs) for p in expand_points(spec)]
    [(0, (('system.h', 1.0),)), (1, (('system.h', 2.0),))]
    >>> [p.index for p in expand_points(spec, start=1)]
    [1]
    """
    simulate_json = canonical_json(dict(spec.simulate))
    for index in range(max(start, 0), spec.n_points):
        yield _point(spec, index, simulate_json)
