"""Suite-wide collection order: the long tests first, so that two workers finish together.

With ``-n auto`` (pytest-xdist, ``--dist load --maxschedchunk 1`` in pyproject) a worker takes the
next test as soon as it is free. A notebook started last would run alone for minutes at the end;
started first, the short tests fill in beside it (longest processing time first). The order within
each group is the collection order, so it is the same on every worker, as xdist requires.
"""

from __future__ import annotations

import pytest


def _rank(item: pytest.Item) -> int:
    if "test_notebooks.py" in item.nodeid and item.get_closest_marker("slow"):
        return 0
    return 1 if item.get_closest_marker("slow") else 2


def pytest_collection_modifyitems(session: pytest.Session, config: pytest.Config, items: list[pytest.Item]) -> None:
    items.sort(key=_rank)  # stable: the collection order within a group
