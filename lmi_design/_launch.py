"""The ``design-gains`` executable: the CLI, with a Ctrl-C during start-up answered like one later.

Importing the toolbox (NumPy, SciPy, CVXPY) takes about a second; a Ctrl-C then would be a
``KeyboardInterrupt`` traceback from inside an import, before :func:`lmi_design.cli.main` can catch
it. This module imports nothing heavy itself (``lmi_design/__init__`` loads its names lazily).
"""

from __future__ import annotations

import sys

__all__ = ["main"]


def main() -> int:
    """Import the CLI and run it; a Ctrl-C while importing is one line and exit code 130."""
    try:
        from lmi_design.cli import main as run
    except KeyboardInterrupt:
        print("design-gains: interrupted", file=sys.stderr)
        return 130
    return run()
