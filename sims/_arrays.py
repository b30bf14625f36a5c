"""Validation of the initial-state and parameter arrays of the sims scenarios (errors name the field)."""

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
