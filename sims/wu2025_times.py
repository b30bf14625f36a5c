r"""Time-only signals of the wu2025 loop, evaluated for a block of grid times in one vectorised call.

The laws and the plant need, at every RK4 stage, quantities that depend on ``t`` alone (the
shifting function, the moving bounds, the leader, the disturbance: sums of sinusoids). One time at
a time they cost more than the rest of a stage; :class:`TimeTable` evaluates them for every stage
time of a block of steps at once (:func:`stage_times`) and serves them by exact time. Every
evaluation is elementwise, so a value is the same, bit for bit, whether it came from a block or
from a single time.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

Batch = tuple[int, ...]

__all__ = ["TimeTable", "BatchedTimeTable", "stage_times", "spread"]


def spread(values: np.ndarray, batch: Batch) -> np.ndarray:
    """``values`` (K, *tail) broadcast to (K, *batch, *tail), contiguous.

    Examples
    --------
    >>> spread(np.arange(4.0).reshape(2, 2), (3,)).shape
    (2, 3, 2)
    """
    k, tail = values.shape[0], values.shape[1:]
    shaped = values.reshape(k, *(1,) * len(batch), *tail)
    return np.ascontiguousarray(np.broadcast_to(shaped, (k, *batch, *tail)))


def stage_times(first: int, stop: int, dt: float) -> np.ndarray:
    """Every time :func:`sims.engine.simulate`'s RK4 evaluates for steps ``first … stop − 1``.

    The node ``step·dt``, the stages ``step·dt + dt/2`` and ``step·dt + dt``, and the next node
    ``(step + 1)·dt``, computed with the engine's own float arithmetic (``step·dt + dt`` and
    ``(step + 1)·dt`` may differ in the last bit; both are listed).

    Examples
    --------
    >>> stage_times(0, 2, 0.5).tolist()
    [0.0, 0.5, 0.25, 0.75, 0.5, 1.0, 0.5, 1.0]
    """
    t = np.arange(first, stop) * dt
    return np.concatenate([t, t + 0.5 * dt, t + dt, np.arange(first + 1, stop + 1) * dt])


class TimeTable:
    """``evaluate(times)`` (a tuple of arrays, time first) served one time at a time, by exact time.

    :meth:`fill` evaluates a block of times at once and keeps it; a time outside the block is
    evaluated alone and kept too (a few of them, for callers that ask for the same time again).

    Examples
    --------
    >>> table = TimeTable(lambda t: (t * 2.0, np.stack([t, -t], axis=-1)))
    >>> table.fill(np.array([0.0, 0.5]))
    >>> [v.tolist() for v in table(0.5)], [v.tolist() for v in table(3.0)]
    ([1.0, [0.5, -0.5]], [6.0, [3.0, -3.0]])
    """

    _EXTRA = 16  # times kept outside the block

    def __init__(self, evaluate: Callable[[np.ndarray], tuple[np.ndarray, ...]]) -> None:
        self._evaluate = evaluate
        self._block: dict[float, tuple[np.ndarray, ...]] = {}
        self._extra: dict[float, tuple[np.ndarray, ...]] = {}

    def fill(self, times: np.ndarray) -> None:
        """Evaluate ``times`` in one call; they replace the previous block."""
        times = np.asarray(times, dtype=float)
        values = self._evaluate(times)
        if not isinstance(values, tuple):
            raise TypeError(f"evaluate must return a tuple of arrays, got {type(values).__name__}")
        self._block = dict(zip(times.tolist(), zip(*values)))

    def __call__(self, t: float) -> tuple[np.ndarray, ...]:
        """The values at ``t`` (each without the time axis)."""
        row = self._block.get(t)
        if row is None:
            row = self._extra.get(t)
            if row is None:
                if len(self._extra) >= self._EXTRA:
                    self._extra.clear()
                row = self._extra[t] = tuple(v[0] for v in self._evaluate(np.array([t], dtype=float)))
        return row


class BatchedTimeTable:
    """A :class:`TimeTable` per leading shape (``batch``) of the states the values will meet.

    ``evaluate(times, batch)`` returns its values broadcast to ``batch`` (:func:`spread`): the
    arithmetic of a step then combines arrays of one shape, numpy's fastest case.

    Examples
    --------
    >>> table = BatchedTimeTable(lambda t, batch: (spread(t[:, None] * np.ones(2), batch),))
    >>> table.fill(np.array([1.0]), (3,))
    >>> table(1.0, (3,))[0].shape, table(1.0, ())[0].shape
    ((3, 2), (2,))
    """

    def __init__(self, evaluate: Callable[[np.ndarray, Batch], tuple[np.ndarray, ...]]) -> None:
        self._evaluate = evaluate
        self._tables: dict[Batch, TimeTable] = {}

    def _table(self, batch: Batch) -> TimeTable:
        table = self._tables.get(batch)
        if table is None:
            table = self._tables[batch] = TimeTable(lambda times: self._evaluate(times, batch))
        return table

    def fill(self, times: np.ndarray, batch: Batch) -> None:
        """Evaluate ``times`` for states of leading shape ``batch`` (:meth:`TimeTable.fill`)."""
        self._table(tuple(batch)).fill(times)

    def __call__(self, t: float, batch: Batch) -> tuple[np.ndarray, ...]:
        """The values at ``t`` for states of leading shape ``batch``."""
        return self._table(batch)(t)
