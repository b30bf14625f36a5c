"""Every ``__all__`` is true: ``from <package> import *`` works and binds each name it lists.

A name in ``__all__`` that the module does not define makes ``import *`` raise AttributeError for every
user (``sims`` listed twelve wu2025 names it never imported), and nothing else in the suite notices,
because the tests import the names from the defining modules. The modules are found by walking the
installed packages, so a new package or module with an ``__all__`` is covered without editing this file.
"""

from __future__ import annotations

import importlib
import pkgutil

import pytest

PACKAGES = ("lmi_design", "stability", "sims")


def _modules() -> list[str]:
    names = []
    for root in PACKAGES:
        names.append(root)
        package = importlib.import_module(root)
        names.extend(info.name for info in pkgutil.walk_packages(package.__path__, f"{root}."))
    return sorted(names)


MODULES = _modules()
EXPORTING = [name for name in MODULES if hasattr(importlib.import_module(name), "__all__")]


def test_the_walk_finds_the_packages_with_an_all() -> None:
    # Guards the walk itself: were it to find nothing, every test below would pass vacuously.
    for package in ("lmi_design", "stability", "sims", "lmi_design.campaign"):
        assert package in EXPORTING
    assert len(EXPORTING) > 50


@pytest.mark.parametrize("module", EXPORTING)
def test_import_star_binds_every_name_of_all(module: str) -> None:
    exported = importlib.import_module(module).__all__
    assert all(isinstance(name, str) for name in exported), f"{module}.__all__ holds a non-string"
    assert len(set(exported)) == len(exported), f"{module}.__all__ repeats a name"
    namespace: dict = {}
    exec(f"from {module} import *", namespace)  # noqa: S102 - the statement under test
    missing = sorted(set(exported) - set(namespace))
    assert not missing, f"from {module} import * does not bind {missing}"


def test_sims_exports_the_wu2025_loop() -> None:
    namespace: dict = {}
    exec("from sims import *", namespace)  # noqa: S102
    from sims.wu2025_loop import simulate_attitude
    from sims.wu2025_metrics import untf_consensus_offset

    assert namespace["simulate_attitude"] is simulate_attitude
    assert namespace["untf_consensus_offset"] is untf_consensus_offset
