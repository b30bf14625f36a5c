"""Private argument checks shared by the stability and simulation modules.

A finite-number check that raises :class:`~stability.errors.SpecError` naming
the field, the exponent pair ``0 < p < 1 < q`` of a fixed-time inequality, and
read-only float64 copies of arrays, used by
:mod:`stability.switching_topologies`, :mod:`stability.kang2025_xi`,
:mod:`stability.kang2025_theorem`, :mod:`stability.settling` and its private
calculator modules.  Nothing here is public API.
"""

from __future__ import annotations

from collections.abc import Sequence

import math
import numbers
from typing import Any

import numpy as np

from stability.errors import DimensionError, SpecError

__all__: list[str] = []


def finite_number(value: Any, name: str, *, low: float | None = None,
                  high: float | None = None, low_open: bool = True) -> float:
    """A finite real above ``low`` (and below ``high``); SpecError naming ``name`` otherwise."""
    if low is not None and high is not None:
        want = f"a finite number in ({low:g}, {high:g})"
    elif low is not None:
        want = f"a finite number {'>' if low_open else '>='} {low:g}"
    else:
        want = "a finite number"
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise SpecError(name, f"expected {want}, got {value!r}")
    x = float(value)
    bad = not math.isfinite(x)
    if low is not None:
        bad = bad or (x <= low if low_open else x < low)
    if high is not None:
        bad = bad or x >= high
    if bad:
        raise SpecError(name, f"expected {want}, got {x!r}")
    return x


def exponents(p: Any, q: Any, names: tuple[str, str] = ("p", "q")) -> tuple[float, float]:
    """Validate ``0 < p < 1 < q`` (the sub- and super-linear exponents of a fixed-time inequality)."""
    return finite_number(p, names[0], low=0.0, high=1.0), finite_number(q, names[1], low=1.0)


def readonly(a: np.ndarray) -> np.ndarray:
    """A float64 copy of ``a`` that cannot be written to (``-0.0`` normalised to ``0.0``)."""
    a = np.array(a, dtype=np.float64, copy=True) + 0.0
    a.setflags(write=False)
    return a


def real_vector(value: Any, name: str, length: int | None = None, why: str = "", *,
                low: float | None = None, low_open: bool = True) -> tuple[float, ...]:
    """A tuple of finite reals (of ``length`` when given, each above ``low``); errors name ``name``."""
    if isinstance(value, (str, bytes)) or not isinstance(value, Sequence | np.ndarray):
        raise SpecError(name, f"expected a sequence of numbers, got {value!r}")
    items = list(value)
    if length is not None and len(items) != length:
        raise DimensionError(name, f"expected {length} entries{why}, got {len(items)}")
    return tuple(finite_number(v, f"{name}[{i}]", low=low, low_open=low_open)
                 for i, v in enumerate(items))


def real_matrix(value: Any, name: str, rows: int, why: str) -> tuple[tuple[float, float, float], ...]:
    """``rows`` rows of three finite reals (gain triples); errors name ``name`` and the row."""
    if isinstance(value, (str, bytes)) or not isinstance(value, Sequence | np.ndarray):
        raise SpecError(name, f"expected {rows} rows of 3 gains, got {value!r}")
    if len(value) != rows:
        raise DimensionError(name, f"expected {rows}×3{why}, got {len(value)} rows")
    return tuple(real_vector(r, f"{name}[{i}]", 3, " (gains 1, 2, 3)")  # type: ignore[misc]
                 for i, r in enumerate(value))


def prefixed(error: SpecError, prefix: str) -> SpecError:
    """The same error, of the same class, with its field under ``prefix`` (``c`` → ``gains.c``).

    Examples
    --------
    >>> str(prefixed(SpecError("c", "expected 0 < c < 1, got 2"), "gains"))
    'gains.c: expected 0 < c < 1, got 2'
    """
    return error.renamed(f"{prefix}.{error.field}")


def item_sequence(value: Any, name: str) -> Sequence:
    """``value`` if it is a sequence of items (not a string), else a :class:`SpecError` naming ``name``.

    Examples
    --------
    >>> item_sequence([1, 2], "certificates")
    [1, 2]
    >>> item_sequence("abc", "certificates")
    Traceback (most recent call last):
    ...
    stability.errors.SpecError: certificates: expected a sequence of certificates, got str
    """
    if isinstance(value, (str, bytes)) or not isinstance(value, Sequence):
        raise SpecError(name, f"expected a sequence of {name}, got {type(value).__name__}")
    return value


def in_sequence(error: SpecError, sequence: str, index: int) -> SpecError:
    """``error`` raised for item ``index`` of ``sequence``: its field under ``sequence[index]``.

    A field that names the item itself (``certificate.design``, the name a single-item call uses)
    loses that first part, so a batch and a single call name the same field.

    Examples
    --------
    >>> str(in_sequence(SpecError("certificate.design", "expected 'x', got 'y'"), "certificates", 2))
    "certificates[2].design: expected 'x', got 'y'"
    >>> in_sequence(SpecError("dt", "expected dt > 0, got 0"), "certificates", 0).field
    'certificates[0].dt'
    """
    item = sequence[:-1] if sequence.endswith("s") else sequence
    return error.renamed(f"{sequence}[{index}].{error.field.removeprefix(f'{item}.')}")


def nested_floats(array: np.ndarray) -> Any:
    """``array`` as nested tuples of floats (read-only, hashable: a frozen spec's table)."""
    return tuple(nested_floats(row) for row in array) if array.ndim > 1 else tuple(float(x) for x in array)


def real_table(value: Any, name: str, shape: tuple[int, ...]) -> tuple:
    """A finite real table of exactly ``shape``, as nested tuples of floats; errors name ``name``.

    Examples
    --------
    >>> real_table([[1, 2], [3, 4]], "graph.adjacency", (2, 2))
    ((1.0, 2.0), (3.0, 4.0))
    >>> real_table([1, 2], "graph.pinning", (3,))
    Traceback (most recent call last):
    ...
    stability.errors.DimensionError: graph.pinning: expected shape (3,), got (2,)
    """
    try:
        array = np.array(value, dtype=float)
    except (TypeError, ValueError):
        raise SpecError(name, f"expected a table of numbers of shape {shape}, got {value!r}") from None
    if array.shape != tuple(shape):
        raise DimensionError(name, f"expected shape {tuple(shape)}, got {array.shape}")
    if not np.isfinite(array).all():
        raise SpecError(name, "expected finite numbers")
    return nested_floats(array)

