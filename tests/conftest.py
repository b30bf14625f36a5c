"""Suite-wide collection order: the long tests first, so that two workers finish together.

With ``-n auto`` (pytest-xdist, ``--dist load --maxschedchunk 1`` in pyproject) a worker takes the
next test as soon as it is free. A notebook started last would run alone for minutes at the end;
started first, the short tests fill in beside it (longest processing time first). The order within
each group is the collection order, so it is the same on every worker, as xdist requires.

``design_certificates`` (session) gives each design's default certificate, designed once.
"""

from __future__ import annotations

import pytest


def _rank(item: pytest.Item) -> int:
    if "test_notebooks.py" in item.nodeid and item.get_closest_marker("slow"):
        return 0
    return 1 if item.get_closest_marker("slow") else 2


def pytest_collection_modifyitems(session: pytest.Session, config: pytest.Config, items: list[pytest.Item]) -> None:
    items.sort(key=_rank)  # stable: the collection order within a group


class _DefaultCertificates:
    """The default certificate of each design, designed on first use and kept for the session."""

    def __init__(self) -> None:
        self._made: dict = {}

    def __getitem__(self, name: str):
        if name not in self._made:
            import tomllib

            from lmi_design.pipeline import design_config
            from lmi_design.registry import example_text

            outcome = design_config(name, tomllib.loads(example_text(name)))
            assert outcome.certificate is not None, outcome.message
            self._made[name] = outcome.certificate
        return self._made[name]


@pytest.fixture(scope="session")
def design_certificates() -> _DefaultCertificates:
    """``design_certificates[name]``: the certificate of a design's embedded default example (lazy)."""
    return _DefaultCertificates()
