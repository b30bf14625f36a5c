"""The registry of designs.

Each design is one module under :mod:`lmi_design.designs` exposing ``DESIGN``,
a :class:`DesignEntry` with the four pieces of the toolbox's pattern: the
spec class, ``design(spec, ...) -> Certificate``, ``rebuild(certificate) ->
Rebuilt`` (used by verification) and the name of its simulation scenario.
Adding a design means adding its module here and nothing else.
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass, field
from importlib import resources
from typing import Any, Callable

from lmi_design.conditions import ConditionSet
from stability.errors import SpecError

__all__ = ["DesignEntry", "Claim", "Rebuilt", "design_names", "get_design", "example_text"]

_MODULES = {
    "delay-stability": "lmi_design.designs.delay_stability",
    "containment-delay": "lmi_design.designs.containment_delay",
    "bipartite-switching": "lmi_design.designs.bipartite_switching",
    "consensus-asde": "lmi_design.designs.consensus_asde",
    "attitude-selftriggered": "lmi_design.designs.attitude_selftriggered",
    "formation-uav-ugv": "lmi_design.designs.formation_uav_ugv",
}


@dataclass(frozen=True)
class Claim:
    """A number the certificate states, recomputed from ``problem`` and ``decision``.

    ``holds`` is True when the stored value equals the recomputed one
    (exactly, or within the stated relative tolerance for derived floats).
    """

    name: str
    stored: Any
    recomputed: Any
    holds: bool
    meaning: str = ""


@dataclass(frozen=True)
class Rebuilt:
    """What verification needs: the conditions, the decision values, the claims."""

    conditions: ConditionSet
    values: dict
    claims: tuple[Claim, ...]


@dataclass(frozen=True)
class DesignEntry:
    """The four pieces of one design plus its CLI text."""

    name: str
    summary: str
    spec_type: type
    design: Callable[..., Any]
    rebuild: Callable[[Any], Rebuilt]
    example: str
    scenario: str | None = None
    examples: dict[str, str] = field(default_factory=dict)
    #: ``restate(certificate, spec) -> Certificate``: the certificate's decision kept, every other
    #: section derived for ``spec`` (not verified) — what a design-once campaign needs for each point.
    #: ``None`` for a design whose certificate is a function of its problem alone (closed forms):
    #: such a point is designed again.
    restate: Callable[[Any, Any], Any] | None = None


def design_names() -> tuple[str, ...]:
    """Names of the registered designs."""
    return tuple(_MODULES)


def get_design(name: str) -> DesignEntry:
    """The registered design called ``name``.

    Raises
    ------
    SpecError
        Naming the unknown design and the known ones.
    """
    if name not in _MODULES:
        raise SpecError("design", f"expected one of {', '.join(_MODULES)}, got {name!r}")
    return importlib.import_module(_MODULES[name]).DESIGN


def example_text(name: str, example: str | None = None) -> str:
    """The embedded TOML example of a design (its default, or the named one of ``examples``).

    Raises
    ------
    SpecError
        For an unknown example name, listing the known ones.
    """
    entry = get_design(name)
    filename = entry.example
    if example is not None:
        if example not in entry.examples:
            known = ", ".join(entry.examples) or "none"
            raise SpecError("--example", f"expected one of {known} for {name}, got {example!r}")
        filename = entry.examples[example]
    return resources.files("lmi_design").joinpath(f"examples/{filename}").read_text("utf-8")
