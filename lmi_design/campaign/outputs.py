"""The names a campaign may give in ``outputs`` and in its checks, and where they come from.

A point's values are the flattened sections of its certificate and of its simulation's metrics
(:func:`lmi_design.campaign.task.flatten`): ``bounds.Tf_max``, ``gains.uav.k1``,
``bounds.certified_delay[0]``, ``estimates.T_ob`` (an estimate's value), ``metrics.t_end``. A name
no point can ever have is a typo, and a typo found after a campaign of hours is an empty column:
:func:`check_name` refuses it when the campaign is read, and says which name was meant.

What a design's certificate may hold comes, in this order, from

1. its closed JSON Schema (``lmi_design/schema/designs/<design>.schema.json``, read with
   :func:`lmi_design.certificate.design_schema`): the ``properties`` of ``bounds``, ``gains`` and
   ``estimates``, deeper ``properties`` for nested tables, ``patternProperties`` for numbered names;
2. nothing, while that schema is a placeholder (its description says ``PLACEHOLDER``) or a section
   is left open: then every name of the section is accepted. (Designing the embedded example to
   learn its names would cost seconds to minutes at every parse; a recorded list would go stale
   as the designs move numbers between sections, as format 2.0 did from ``bounds`` to ``estimates``.)

What a scenario's simulation measures (``metrics.*``) is declared by no scenario today: a scenario
module may set ``METRIC_NAMES``, a tree as below, and its names are then checked; without it any
``metrics.*`` name is accepted (but only a campaign that simulates has metrics).

The names are held as a tree of :class:`Names`: a table (its keys, the tree below each), a list (an
entry ``[i]`` must be named, and what lies below is not known), a leaf (a number or a string:
nothing below it), or ``None`` where nothing is known and every name is accepted.
"""

from __future__ import annotations

import difflib
import importlib
import re
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from stability.errors import SpecError

__all__ = ["SECTIONS", "Names", "certificate_names", "metric_names", "check_name"]

#: The sections a point's values come from (the first part of every name).
SECTIONS = ("bounds", "estimates", "gains", "metrics")
_CERTIFICATE_SECTIONS = ("bounds", "estimates", "gains")
_SCALARS = {"number", "integer", "string", "boolean", "null"}
_PART = re.compile(r"^([^.\[\]]+)((?:\[\d+\])*)$")


@dataclass(frozen=True)
class Names:
    """One node of the tree of names (module doc): ``kind`` is ``"table"``, ``"list"`` or ``"leaf"``.

    A table admits its ``keys`` and any key matching one of ``patterns`` (a schema's
    ``patternProperties``, matched with ``re.search`` as JSON Schema does); ``None`` below a key
    means nothing is known there.

    Examples
    --------
    >>> table = Names("table", {"Tf_max": Names("leaf")}, ("^rate_[0-9]+$",))
    >>> table.admits("Tf_max"), table.admits("rate_3"), table.admits("rate")
    (True, True, False)
    """

    kind: str
    keys: Mapping[str, Names | None] = field(default_factory=dict)
    patterns: tuple[str, ...] = ()

    def admits(self, key: str) -> bool:
        """Whether a table holds ``key`` (listed, or by pattern)."""
        return key in self.keys or any(re.search(pattern, key) for pattern in self.patterns)


def _schema_tree(schema: Any, defs: Mapping[str, Any], depth: int = 0) -> Names | None:
    """The names a (sub)schema admits; ``None`` if it admits anything (or says nothing).

    An object is closed by ``additionalProperties: false`` (a design's section also by ``properties``
    with no ``additionalProperties``: the base schema leaves the sections to the design's).
    """
    if not isinstance(schema, Mapping) or depth > 32:
        return None
    ref = schema.get("$ref")
    if isinstance(ref, str) and ref.startswith("#/$defs/"):
        return _schema_tree(defs.get(ref.removeprefix("#/$defs/")), defs, depth + 1)
    kind = schema.get("type")
    kinds = set(kind) if isinstance(kind, list) else {kind}
    if kinds == {"array"}:
        return Names("list")
    if kinds and kinds <= _SCALARS:
        return Names("leaf")
    properties = schema.get("properties", {})
    patterns = schema.get("patternProperties", {})
    extra = schema.get("additionalProperties")
    if not isinstance(properties, Mapping) or not isinstance(patterns, Mapping) or kinds - {"object", None}:
        return None
    closed = extra is False or (extra is None and depth == 0 and "properties" in schema)
    if not closed:
        return None  # an open object, a map, or no object at all: its keys cannot be listed
    return Names("table", {key: _schema_tree(sub, defs, depth + 1) for key, sub in properties.items()},
                 tuple(str(pattern) for pattern in patterns))


def _closed_schema(design: str) -> dict | None:
    from lmi_design.certificate import design_schema

    schema = design_schema(design)
    if not isinstance(schema, Mapping) or "PLACEHOLDER" in str(schema.get("description", "")):
        return None
    return dict(schema)


def certificate_names(design: str) -> dict[str, Names | None]:
    """Per certificate section (``bounds``, ``gains``, ``estimates``), the tree of names ``design``
    may give, or ``None`` where they are not known (module doc for the sources).

    Examples
    --------
    >>> sorted(certificate_names("bipartite-switching")["bounds"].keys)[:3]
    ['Tc_min', 'Tf_max', 'V_residual']
    """
    schema = _closed_schema(design)
    out: dict[str, Names | None] = {section: None for section in _CERTIFICATE_SECTIONS}
    if schema is None:
        return out
    defs = schema.get("$defs", {})
    properties = schema.get("properties", {})
    for section in _CERTIFICATE_SECTIONS:
        tree = _schema_tree(properties.get(section) if isinstance(properties, Mapping) else None, defs)
        if section == "estimates" and tree is not None and tree.kind == "table":
            # a campaign reads an estimate's value by its name alone (task.flatten_certificate)
            tree = Names("table", {key: Names("leaf") for key in tree.keys}, tree.patterns)
        out[section] = tree if tree is None or tree.kind == "table" else None
    return out


def metric_names(design: str) -> Names | None:
    """The names the design's scenario declares for its metrics (``METRIC_NAMES``), or ``None``.

    A scenario declares them as nested mappings: a key to the mapping below it, or to ``None``
    where the names below are not fixed (``{"t_end": None, "uav": {"estimator_convergence_time": None}}``).

    Examples
    --------
    >>> metric_names("delay-stability") is None   # no scenario declares its metrics yet
    True
    """
    from lmi_design.registry import get_design

    scenario = get_design(design).scenario
    if scenario is None:
        return None
    declared = getattr(importlib.import_module(scenario), "METRIC_NAMES", None)
    return _declared(declared)


def _declared(tree: Any) -> Names | None:
    if not isinstance(tree, Mapping):
        return None
    return Names("table", {str(key): _declared(value) for key, value in tree.items()})


def _parts(name: str) -> list[tuple[str, str]] | None:
    parts = []
    for piece in name.split("."):
        match = _PART.match(piece)
        if match is None:
            return None
        parts.append((match.group(1), match.group(2)))
    return parts


def _meant(section: str, walked: str, key: str, tree: Names, trees: Mapping[str, Names | None]) -> str | None:
    """The name meant: the same key in another section (moved, as bounds → estimates in format
    2.0), else the closest key at the same level."""
    if walked == section:
        for other, other_tree in trees.items():
            if other != section and other_tree is not None and key in other_tree.keys:
                return f"{other}.{key}"
    # keys, not whole names: a shared "bounds." would make any key look close
    close = difflib.get_close_matches(key, list(tree.keys), n=1, cutoff=0.6)
    return f"{walked}.{close[0]}" if close else None


def check_name(name: Any, field: str, design: str, run: str) -> str:
    """``name`` if a point of a ``design`` campaign run as ``run`` can have a value of that name.

    Raises
    ------
    SpecError
        Naming ``field``: not a dotted name of a known section, a name the design's certificate
        cannot hold (with the name meant), or ``metrics.*`` in a campaign that does not simulate.

    Examples
    --------
    >>> check_name("bounds.Tf_max", "campaign.outputs[0]", "bipartite-switching", "design")
    'bounds.Tf_max'
    >>> check_name("bounds.Tf_maxx", "campaign.outputs[0]", "bipartite-switching", "design")
    Traceback (most recent call last):
    ...
    stability.errors.SpecError: campaign.outputs[0]: "bounds.Tf_maxx" is not an output of bipartite-switching (did you mean bounds.Tf_max?)
    """
    if not isinstance(name, str):
        raise SpecError(field, f"expected a dotted name like bounds.x, got {name!r}")
    parts = _parts(name)
    if parts is None or len(parts) < 2 or parts[0][1] or parts[0][0] not in SECTIONS:
        raise SpecError(field, f"expected a dotted name starting {', '.join(s + '.' for s in SECTIONS[:-1])} "
                               f"or {SECTIONS[-1]}., got {name!r}")
    section = parts[0][0]
    if section == "metrics":
        if run == "design":
            raise SpecError(field, f"{name!r} is a simulation's metric; expected run = 'simulate' or 'both', "
                                   "got run = 'design' (nothing is simulated)")
        trees: dict[str, Names | None] = {"metrics": metric_names(design)}
    else:
        trees = certificate_names(design)

    def refuse(hint: str) -> SpecError:
        return SpecError(field, f'"{name}" is not an output of {design} ({hint})')

    tree, walked = trees[section], section
    for key, indices in parts[1:]:
        if tree is None:
            return name  # not known below here: accepted
        if tree.kind == "leaf":
            raise refuse(f"did you mean {walked}?")
        if tree.kind == "list":
            raise refuse(f"{walked} is a list: name an entry, as {walked}[0]")
        if not tree.admits(key):
            meant = _meant(section, walked, key, tree, trees)
            if meant is not None:
                raise refuse(f"did you mean {meant}{name[len(walked) + 1 + len(key):]}?")
            if tree.keys:
                known = sorted(f"{walked}.{k}" for k in tree.keys)
                raise refuse(f"expected one of {', '.join(known[:12])}{' …' if len(known) > 12 else ''}")
            raise refuse(f"its certificate has no {walked}")
        tree, walked = tree.keys.get(key), f"{walked}.{key}"
        if indices:
            if tree is not None and tree.kind != "list":
                raise refuse(f"{walked} is {'a table' if tree.kind == 'table' else 'a number'}, not a list")
            tree, walked = None, walked + indices
    if tree is not None and tree.kind == "table" and (tree.keys or tree.patterns):
        known = sorted(f"{walked}.{k}" for k in tree.keys)
        raise refuse(f"{walked} is a table: name one of {', '.join(known[:12])}{' …' if len(known) > 12 else ''}")
    if tree is not None and tree.kind == "list":
        raise refuse(f"{walked} is a list: name an entry, as {walked}[0]")
    return name
