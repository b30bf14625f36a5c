"""Progress of a campaign: points done / infeasible / failed / remaining, the rate and an ETA, as one line.

Examples
--------
>>> state = Progress(total=100, skipped=10, done=30, failed=2, elapsed=12.0, infeasible=3)
>>> state.line()
'[############------------------] 40/100  ok 25  infeasible 3  failed 2  remaining 60  2.50 pts/s  ETA 24 s'
"""

from __future__ import annotations

import sys
from dataclasses import dataclass
from typing import TextIO

__all__ = ["Progress", "ProgressBar"]


@dataclass(frozen=True)
class Progress:
    """A snapshot: ``done`` counts this run's finished points, ``infeasible`` those among them whose
    design the conditions refused (an answer, not a failure), ``failed`` those whose status is
    neither ``ok`` nor ``infeasible`` (invalid, not_verified, diverged, failed, lost), ``skipped``
    the points a resume found already in the table."""

    total: int
    skipped: int
    done: int
    failed: int
    elapsed: float
    infeasible: int = 0

    @property
    def remaining(self) -> int:
        """Points neither in the table before nor finished now."""
        return max(self.total - self.skipped - self.done, 0)

    @property
    def rate(self) -> float:
        """This run's points per second (0 before the first one)."""
        return self.done / self.elapsed if self.elapsed > 0 and self.done else 0.0

    @property
    def eta(self) -> float | None:
        """Seconds left at the current rate (None before the first point)."""
        return self.remaining / self.rate if self.rate > 0 else None

    def line(self, width: int = 30) -> str:
        """The progress bar and its numbers."""
        finished = self.skipped + self.done
        filled = int(width * finished / self.total) if self.total else width
        eta = "?" if self.eta is None else f"{self.eta:.0f} s"
        return (f"[{'#' * filled}{'-' * (width - filled)}] {finished}/{self.total}  "
                f"ok {self.done - self.failed - self.infeasible}  infeasible {self.infeasible}  "
                f"failed {self.failed}  remaining {self.remaining}  {self.rate:.2f} pts/s  ETA {eta}")


class ProgressBar:
    """Writes :class:`Progress` lines to a stream: in place on a terminal, else (a log file) a line
    whenever another whole percent of the points is finished, and the last one.

    A log gets at most about a hundred lines however large the campaign, and never lags: a line
    held back for a time limit would wait for the next finished task, minutes later when a task is
    a batch of many points.

    Examples
    --------
    >>> import io
    >>> log = io.StringIO()
    >>> bar = ProgressBar(log)
    >>> for done in (1, 2, 3, 150, 200):
    ...     bar(Progress(total=200, skipped=0, done=done, failed=0, elapsed=float(done)))
    >>> [line.split()[1] for line in log.getvalue().splitlines()]
    ['1/200', '2/200', '150/200', '200/200']
    """

    def __init__(self, stream: TextIO | None = None) -> None:
        self.stream = stream if stream is not None else sys.stderr
        self._percent = -1
        self._tty = bool(getattr(self.stream, "isatty", lambda: False)())

    def __call__(self, state: Progress) -> None:
        final = state.remaining == 0
        if self._tty:
            self.stream.write("\r" + state.line() + ("\n" if final else ""))
        else:
            percent = 100 * (state.skipped + state.done) // state.total if state.total else 100
            if final or percent > self._percent:
                self.stream.write(state.line() + "\n")
                self._percent = percent
        self.stream.flush()
