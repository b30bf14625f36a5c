"""Private argument checks shared by the stability, design and simulation modules.

A finite-number check that raises :class:`~stability.errors.SpecError` naming
the field, the exponent pair ``0 < p < 1 < q`` of a fixed-time inequality,
read-only float64 copies of arrays, and :func:`real_array`, the one strict
reader of the matrices and vectors of a config or a certificate (every spec's
``from_dict`` reads its numbers through it, directly or through
:func:`real_table` and :func:`lmi_design.lkf.real_matrix`).  Nothing here is
public API.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import json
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


def shown(value: Any) -> str:
    """``value`` as a config or certificate spells it, for messages: ``false``, ``"0"``, ``null``, ``1e+308``.

    Examples
    --------
    >>> shown(False), shown("0"), shown(None), shown(1e308), shown([1, 2]), shown({"a": 1})
    ('false', '"0"', 'null', '1e+308', 'a list of 2 items', 'a table')
    """
    if isinstance(value, (bool, np.bool_)):
        return "true" if value else "false"
    if value is None:
        return "null"
    if isinstance(value, str):
        # a string may be a whole file's worth: show its start only
        return json.dumps(value if len(value) <= 40 else value[:40] + "…", ensure_ascii=False)
    if isinstance(value, Mapping):
        return "a table"
    if isinstance(value, (list, tuple)):
        return f"a list of {len(value)} item{'s' if len(value) != 1 else ''}"
    if isinstance(value, np.ndarray):
        return f"an array of shape {value.shape}"
    if isinstance(value, float):
        return f"{value:g}" if abs(value) >= 1e16 or (value and abs(value) < 1e-4) else repr(value)
    text = repr(value)
    return text if len(text) <= 60 else text[:60] + "…"


_UNITS = {1: ("number", "numbers"), 2: ("row", "rows"), 3: ("matrix", "matrices")}
_WANTED = {0: "a number", 1: "a list of numbers", 2: "a matrix (a list of rows of numbers)",
           3: "a list of matrices"}


def _is_list(value: Any) -> bool:
    return isinstance(value, (list, tuple)) or (isinstance(value, np.ndarray) and value.ndim >= 1)


def _entry_name(name: str, index: tuple[int, ...]) -> str:
    return name + "".join(f"[{i}]" for i in index)


def real_array(value: Any, name: str, shape: tuple[int | None, ...], *, square: bool = False,
               limit: tuple[str, str] | None = None, why: str = "") -> np.ndarray:
    """The finite real array of ``shape`` that ``value`` spells, read strictly; errors name the entry.

    This is the one reader of the matrices and vectors of the specs (config files and certificates'
    ``problem``).  Unlike ``np.array(value, dtype=float)`` it refuses what numpy would coerce or
    reshape: booleans (``false`` would become 0), strings (``"0"``), ``null``, tables, non-finite
    numbers, ragged rows and extra or missing nesting, naming the entry (``system.A[0][1]``) with
    what was expected and what was found.

    Parameters
    ----------
    value : nested lists/tuples of numbers, or a numeric numpy array
    name : str
        The field, e.g. ``"system.A"``; entries are named ``name[i][j]``.
    shape : tuple of int or None
        The expected shape; ``None`` for a free length, fixed by the first row met at that depth.
    square : bool
        Require the last two lengths equal (a square matrix of free size).
    limit : (str, str), optional
        ``(Limits field, what)``, e.g. ``("max_states", "states")``: every free length is checked
        with :func:`stability.limits.check_size` before any entry is read, so a huge size is refused
        before work or memory that grows with it.
    why : str
        Appended to a length mismatch message, e.g. ``" (one row per agent, followers first)"``.

    Returns
    -------
    numpy.ndarray
        A fresh float64 array of the shape read (``-0.0`` normalised to ``0.0``).

    Raises
    ------
    SpecError
        ``name[i][j]: expected a number, got false`` / ``expected a finite number, got nan`` /
        ``name: expected a matrix (a list of rows of numbers), got 3.0``.
    DimensionError
        ``name[0]: expected 2 numbers, got 3`` / ``name: expected 2 rows, got 3``.
    LimitError
        A free length past ``limit``.

    Examples
    --------
    >>> real_array([[1, 2], [3, 4.5]], "system.A", (None, None), square=True).tolist()
    [[1.0, 2.0], [3.0, 4.5]]
    >>> real_array([[-2.0, False], [0.0, -0.9]], "system.A", (None, None))
    Traceback (most recent call last):
    ...
    stability.errors.SpecError: system.A[0][1]: expected a number, got false
    >>> real_array([[6.0, 3.0, 1.0], [4.0, 8.0]], "simulation.x0", (2, 2))
    Traceback (most recent call last):
    ...
    stability.errors.DimensionError: simulation.x0[0]: expected 2 numbers, got 3
    >>> real_array([[1.0, 0.0]], "system.A", (None, None), square=True)
    Traceback (most recent call last):
    ...
    stability.errors.DimensionError: system.A[0]: expected 1 number (a square matrix: one per row), got 2
    """
    shape = tuple(shape)
    ndim = len(shape)
    if isinstance(value, np.ndarray) and value.dtype.kind in "fiu":
        return _numeric_array(value, name, shape, square=square, limit=limit, why=why)
    if isinstance(value, np.ndarray):
        value = value.tolist() if value.dtype == object else value
    sizes: list[int | None] = list(shape)
    # Breadth first: every length of a level is checked (and limited) before the next level is read.
    level: list[tuple[Any, tuple[int, ...]]] = [(value, ())]
    for depth in range(ndim):
        following: list[tuple[Any, tuple[int, ...]]] = []
        for item, index in level:
            if not _is_list(item):
                raise SpecError(_entry_name(name, index), f"expected {_WANTED[min(ndim - depth, 3)]}, got {shown(item)}")
            length = len(item)
            if sizes[depth] is None:
                if limit is not None:
                    from stability.limits import check_size  # the limits module reads configs with these helpers

                    check_size(length, limit[0], _entry_name(name, index), limit[1])
                sizes[depth] = length
                if square and depth == ndim - 2 and sizes[depth + 1] is None:
                    sizes[depth + 1] = length
            if depth < ndim - 1 and length and not any(_is_list(child) for child in item):
                # a flat list where rows were expected: the whole value is the wrong kind, say so there
                raise SpecError(_entry_name(name, index), f"expected {_WANTED[min(ndim - depth, 3)]}, got a flat "
                                                          f"list of {length} value{'s' if length != 1 else ''}")
            if length != sizes[depth]:
                unit = _UNITS.get(ndim - depth, ("item", "items"))[sizes[depth] != 1]
                note = " (a square matrix: one per row)" if square and depth == ndim - 1 else why if depth == 0 else ""
                raise DimensionError(_entry_name(name, index), f"expected {sizes[depth]} {unit}{note}, got {length}")
            following.extend((child, index + (k,)) for k, child in enumerate(item))
        level = following
    out = np.empty(len(level), dtype=np.float64)
    for k, (item, index) in enumerate(level):
        out[k] = _real_entry(item, _entry_name(name, index))
    return out.reshape(tuple(sizes)) + 0.0


def _real_entry(item: Any, name: str) -> float:
    if isinstance(item, (bool, np.bool_)) or not isinstance(item, numbers.Real):
        kind = "a number" if not _is_list(item) else "a number, not a list (one level of nesting too many)"
        raise SpecError(name, f"expected {kind}, got {shown(item)}")
    try:
        number = float(item)
    except OverflowError:  # an exact rational or integer beyond float64
        raise SpecError(name, f"expected a finite number, got {shown(item)} (beyond float64)") from None
    if not math.isfinite(number):
        raise SpecError(name, f"expected a finite number, got {shown(number)}")
    return number


def _numeric_array(value: np.ndarray, name: str, shape: tuple[int | None, ...], *, square: bool,
                   limit: tuple[str, str] | None, why: str) -> np.ndarray:
    # A numeric numpy array (the Python API): its shape is known, check it whole.
    if value.ndim != len(shape):
        raise DimensionError(name, f"expected {_WANTED[min(len(shape), 3)]}, got an array of shape {value.shape}")
    for depth, (want, got) in enumerate(zip(shape, value.shape)):
        if want is None and limit is not None:
            from stability.limits import check_size

            check_size(got, limit[0], name, limit[1])
        if (want is not None and got != want) or (square and depth == len(shape) - 1 and got != value.shape[-2]):
            wanted = ", ".join(str(s) if s is not None else "·" for s in shape) + ("," if len(shape) == 1 else "")
            raise DimensionError(name, f"expected shape ({wanted}){' (square)' if square else ''}{why}, "
                                       f"got {value.shape}")
    array = np.array(value, dtype=np.float64, copy=True)
    bad = np.argwhere(~np.isfinite(array))
    if bad.size:
        index = tuple(int(i) for i in bad[0])
        raise SpecError(_entry_name(name, index), f"expected a finite number, got {shown(float(array[index]))}")
    return array + 0.0


def real_table(value: Any, name: str, shape: tuple[int, ...]) -> tuple:
    """A finite real table of exactly ``shape``, as nested tuples of floats (read by :func:`real_array`).

    Examples
    --------
    >>> real_table([[1, 2], [3, 4]], "graph.adjacency", (2, 2))
    ((1.0, 2.0), (3.0, 4.0))
    >>> real_table([1, 2], "graph.pinning", (3,))
    Traceback (most recent call last):
    ...
    stability.errors.DimensionError: graph.pinning: expected 3 numbers, got 2
    >>> real_table([[0, True], [1, 0]], "graph.adjacency", (2, 2))
    Traceback (most recent call last):
    ...
    stability.errors.SpecError: graph.adjacency[0][1]: expected a number, got true
    """
    return nested_floats(real_array(value, name, shape))


def grid_steps(span: float, step: float, field: str, what: str = "time steps") -> int:
    """``ceil(span/step)``, the steps of a time grid, if within ``max_points``; else a LimitError naming ``field``.

    Checked before the grid is built or run: ``t_end = 1e99`` made the attitude design's leader check
    (a grid of step 1 ms on ``[0, t_end]``) run without end.  ``span`` and ``step`` are finite and
    ``> 0`` (checked by the caller); a ratio past float64 counts as too many.

    Examples
    --------
    >>> grid_steps(20.0, 0.001, "simulation.t_end")
    20000
    >>> grid_steps(1e99, 0.001, "simulation.t_end", "steps (t_end/dt)")
    Traceback (most recent call last):
    ...
    stability.errors.LimitError: simulation.t_end: steps (t_end/dt) 1e+102 exceeds the limit of 10000000 (--max-points to raise it)
    """
    from stability.limits import check_size

    ratio = span / step
    check_size(math.ceil(ratio - 1e-9) if ratio <= 2.0**53 else float(f"{ratio:.3g}"), "max_points", field, what)
    return max(1, math.ceil(ratio - 1e-9))
