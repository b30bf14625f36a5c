"""Array helpers of the sims scenarios: validation of initial states and parameters (errors name the field),
and the signed power ``sig`` of the fixed-time laws."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from stability.errors import DimensionError, SpecError

__all__: list[str] = []


def state_array(field_name: str, value: ArrayLike, shape: tuple[int, ...], *, rows: str = "one row per agent"
                ) -> np.ndarray:
    """A read-only finite float array of exactly ``shape``; ``rows`` says what a row is, in the message."""
    try:
        array = np.array(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise SpecError(field_name, f"expected a real array, got {value!r}") from exc
    if array.shape != tuple(shape):
        raise DimensionError(field_name, f"expected shape {tuple(shape)} ({rows}), got {array.shape}")
    if not np.all(np.isfinite(array)):
        raise SpecError(field_name, "expected finite values, found NaN or inf")
    array.setflags(write=False)
    return array


def time_array(t: ArrayLike) -> np.ndarray:
    """A record's times: a non-empty, finite, strictly increasing 1-D float array (field ``t``)."""
    times = np.asarray(t, dtype=float)
    if times.ndim != 1 or times.size < 1:
        raise DimensionError("t", f"expected a non-empty 1-D array, got shape {times.shape}")
    if not np.all(np.isfinite(times)):
        raise SpecError("t", "expected finite times")
    if np.any(np.diff(times) <= 0):
        raise SpecError("t", "expected strictly increasing times")
    return times


def sig(x: ArrayLike, p: float | np.ndarray) -> np.ndarray:
    """``⌈x⌋^p = |x|^p sign x``, elementwise (``p`` broadcast against ``x``).

    Examples
    --------
    >>> sig([-4.0, 0.0, 9.0], 0.5).tolist()
    [-2.0, 0.0, 3.0]
    """
    x = np.asarray(x, dtype=float)
    return np.copysign(np.abs(x) ** p, x)
