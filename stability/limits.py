"""Bounded work before trust: the documented size limits of every input, and the readers that enforce them.

Every file the toolbox reads (a config, a campaign, a topology file, a certificate) goes through
:func:`read_text` and :func:`parse_json` / :func:`parse_toml` before any heavy arithmetic: at most
``max_file_bytes + 1`` bytes are read, the bytes must be UTF-8, nesting, integer digits and float
magnitudes are bounded, duplicate JSON keys are refused and every float is finite.  The designs then
bound what only they can name (agents, states, topologies, matrix rows) with :func:`check_size`.

A limit is lifted for a user who means it, with the CLI flag named in every message
(``--max-agents 2000``) or in Python with :func:`using`::

    with using(Limits(max_agents=2000)):
        certificate = design(spec)

Past a limit the error is a :class:`~stability.errors.LimitError` (a ``SpecError``: exit code 2 in
the CLI) that names the field, the value, the limit and the flag.
"""

from __future__ import annotations

import json
import math
import os
from contextlib import contextmanager
from contextvars import ContextVar
from dataclasses import dataclass, fields, replace
from pathlib import Path
from typing import Any, Callable, Iterator, Mapping

from stability.errors import DuplicateKeyError, LimitError, SpecError

__all__ = ["Limits", "DEFAULT_LIMITS", "FLAGS", "current", "using", "check_size", "read_text", "parse_json",
           "parse_toml", "check_tree"]


@dataclass(frozen=True, kw_only=True)
class Limits:
    """The size limits of the toolbox's inputs (each overridable, see :data:`FLAGS`).

    Parameters
    ----------
    max_file_bytes : int
        Largest certificate, config or campaign file read (bytes).
    max_agents : int
        Largest number of agents (followers + leaders) of a network.
    max_states : int
        Largest state dimension of an agent or a system matrix.
    max_rows : int
        Longest list anywhere in an input (matrix rows, edges, grid values ...).
    max_topologies : int
        Largest number of topologies of a switching network.
    max_points : int
        Largest number of points of a campaign (grid × draws).
    max_depth : int
        Deepest nesting of lists and tables.
    max_digits : int
        Most decimal digits of an integer.
    max_magnitude : float
        Largest absolute value of a float (products of a few such numbers stay finite in float64).
    max_spread : int
        Widest binary exponent spread (``log2`` of the largest over the smallest nonzero magnitude)
        of the numbers that reach the exact rational tier of verification; past it, that tier answers
        INCONCLUSIVE instead of running for minutes.
    max_exact_work : int
        Work budget of one exact LDLᵀ proof, in the deterministic units of
        :func:`lmi_design._exact_ldl.entry_cost` (the default admits every dense 150-row matrix of
        53-bit entries and stops any input within about 10 s); a verification shares four budgets
        among its conditions. Past it the proof is INCONCLUSIVE.

    Examples
    --------
    >>> Limits().max_agents, Limits(max_agents=5000).max_agents
    (200, 5000)
    >>> Limits(max_agents=0)
    Traceback (most recent call last):
    ...
    stability.errors.SpecError: Limits.max_agents: expected an integer >= 1, got 0
    """

    max_file_bytes: int = 16 * 2**20
    max_agents: int = 200
    max_states: int = 64
    max_rows: int = 100_000
    max_topologies: int = 64
    max_points: int = 10_000_000
    max_depth: int = 32
    max_digits: int = 30
    max_magnitude: float = 1e100
    max_spread: int = 1024
    max_exact_work: int = 300_000_000

    def __post_init__(self) -> None:
        for item in fields(self):
            value = getattr(self, item.name)
            if item.name == "max_magnitude":
                if isinstance(value, bool) or not isinstance(value, (int, float)) or not (
                        math.isfinite(value) and value >= 1.0):
                    raise SpecError(f"Limits.{item.name}", f"expected a finite number >= 1, got {value!r}")
            elif isinstance(value, bool) or not isinstance(value, int) or value < 1:
                raise SpecError(f"Limits.{item.name}", f"expected an integer >= 1, got {value!r}")


DEFAULT_LIMITS = Limits()

#: The CLI flag that lifts each limit.
FLAGS: Mapping[str, str] = {
    "max_file_bytes": "--max-file-size",
    "max_agents": "--max-agents",
    "max_states": "--max-states",
    "max_rows": "--max-rows",
    "max_topologies": "--max-topologies",
    "max_points": "--max-points",
    "max_depth": "--max-depth",
    "max_digits": "--max-digits",
    "max_magnitude": "--max-magnitude",
    "max_spread": "--max-spread",
    "max_exact_work": "--max-exact-work",
}

_CURRENT: ContextVar[Limits] = ContextVar("netcontrol_limits", default=DEFAULT_LIMITS)


def current() -> Limits:
    """The limits in force (the defaults unless inside :func:`using`)."""
    return _CURRENT.get()


@contextmanager
def using(limits: Limits | None = None, **changes: Any) -> Iterator[Limits]:
    """Run a block under other limits: ``using(Limits(...))`` or ``using(max_agents=2000)``.

    Examples
    --------
    >>> with using(max_agents=5):
    ...     current().max_agents
    5
    >>> current().max_agents
    200
    """
    chosen = replace(limits or current(), **changes)
    token = _CURRENT.set(chosen)
    try:
        yield chosen
    finally:
        _CURRENT.reset(token)


def _exceeded(field: str, what: str, value: Any, name: str) -> LimitError:
    limit = getattr(current(), name)
    return LimitError(field, f"{what} {value} exceeds the limit of {limit} ({FLAGS[name]} to raise it)",
                      limit=name, value=value)


def check_size(value: int, name: str, field: str, what: str = "") -> int:
    """``value`` if it is within limit ``name`` (a :class:`Limits` field), else a :class:`LimitError`.

    Examples
    --------
    >>> check_size(8, "max_agents", "topologies.followers", "agents")
    8
    >>> check_size(10**9, "max_agents", "topologies.followers", "agents")
    Traceback (most recent call last):
    ...
    stability.errors.LimitError: topologies.followers: agents 1000000000 exceeds the limit of 200 (--max-agents to raise it)
    """
    if value > getattr(current(), name):
        raise _exceeded(field, what or name.removeprefix("max_"), value, name)
    return value


def read_text(path: str | os.PathLike, *, what: str) -> str:
    """The UTF-8 text of ``path``, reading at most ``max_file_bytes + 1`` bytes.

    Raises
    ------
    SpecError
        Naming ``what`` and the path: unreadable (with the OS reason), too large, or not UTF-8 (with the
        byte and its offset).
    """
    source = Path(path)
    limit = current().max_file_bytes
    try:
        with open(source, "rb") as stream:
            # read(n) allocates n bytes up front: ask for no more than the file can hold (a FIFO or a
            # growing file reports less, and the limit + 1 read still bounds what is taken)
            size = os.fstat(stream.fileno()).st_size
            data = stream.read(min(size, limit) + 1 if size > 0 else limit + 1)
    except OSError as exc:
        raise SpecError(f"{what} {str(source)!r}", f"cannot be read ({exc.strerror or exc})") from exc
    if len(data) > limit:
        raise LimitError(f"{what} {str(source)!r}",
                         f"file larger than the limit of {limit} bytes ({FLAGS['max_file_bytes']} to raise it)",
                         limit="max_file_bytes", value=len(data))
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise SpecError(f"{what} {str(source)!r}",
                        f"not valid UTF-8 (byte 0x{data[exc.start]:02x} at offset {exc.start})") from exc


def _path(parent: str, key: Any) -> str:
    if isinstance(key, int):
        return f"{parent}[{key}]"
    return f"{parent}.{key}" if parent else str(key)


def check_tree(value: Any, where: str = "") -> None:
    """Bound a parsed document: nesting depth, list lengths, integer digits, finite floats within magnitude.

    Walks iteratively (no recursion), so any depth is reported rather than crashing.

    Raises
    ------
    LimitError, SpecError
        Naming the first offending path (``grid[0].values[0]: expected a finite number, got nan``).

    Examples
    --------
    >>> check_tree({"a": [1.0, 2.0]})
    >>> check_tree({"a": [1.0, float("nan")]})
    Traceback (most recent call last):
    ...
    stability.errors.SpecError: a[1]: expected a finite number, got nan
    """
    limits = current()
    stack: list[tuple[Any, str, int]] = [(value, where, 0)]
    while stack:
        item, path, depth = stack.pop()
        if isinstance(item, Mapping) or isinstance(item, (list, tuple)):
            if depth >= limits.max_depth:
                raise _exceeded(path or "document", "nesting depth", depth + 1, "max_depth")
            if isinstance(item, Mapping):
                children = list(item.items())
            else:
                if len(item) > limits.max_rows:
                    raise _exceeded(path or "document", "list length", len(item), "max_rows")
                children = list(enumerate(item))
            for key, child in reversed(children):
                stack.append((child, _path(path, key), depth + 1))
        elif isinstance(item, bool) or item is None or isinstance(item, str):
            continue
        elif isinstance(item, int):
            # len(str(n)) would itself hit Python's 4300-digit limit: compare with a power of ten.
            if abs(item) >= 10 ** limits.max_digits:
                raise LimitError(path or "document", f"integer with more than {limits.max_digits} digits exceeds "
                                 f"the limit ({FLAGS['max_digits']} to raise it)", limit="max_digits", value=None)
        elif isinstance(item, float):
            if not math.isfinite(item):
                beyond = " (a literal beyond float64's range, such as 1e400, reads as inf)" if math.isinf(item) else ""
                raise SpecError(path or "document", f"expected a finite number{beyond}, got {item!r}")
            if abs(item) > limits.max_magnitude:
                raise _exceeded(path or "document", "magnitude", f"{item:g}", "max_magnitude")


def _no_duplicates(pairs: list[tuple[str, Any]]) -> dict:
    out: dict = {}
    for key, value in pairs:
        if key in out:
            raise DuplicateKeyError(f"duplicate key {key!r} in a JSON object (a reader that keeps the first "
                                    "would see another document than the digest covers)")
        out[key] = value
    return out


def _parse_int(digits: str) -> int:
    limit = current().max_digits
    if len(digits.lstrip("-")) > limit:
        raise LimitError("number", f"integer of {len(digits.lstrip('-'))} digits exceeds the limit of {limit} "
                         f"({FLAGS['max_digits']} to raise it)", limit="max_digits", value=len(digits))
    return int(digits)


def _reject_constant(token: str) -> None:
    raise SpecError("number", f"non-finite number {token} is not allowed")


def _parse_checked(parse: Callable[[], Any], *, what: str, invalid: Callable[[ValueError], str]) -> Any:
    """``parse()``, then :func:`check_tree` of the document, every error naming ``what`` (the one error
    mapping of :func:`parse_json` and :func:`parse_toml`).

    Too deep a nesting for the parser is the ``max_depth`` limit; a :class:`DuplicateKeyError` or
    :class:`SpecError` (a limit of the parse hooks, or of :func:`check_tree`) keeps its class and
    message behind ``what:``; any other ``ValueError`` (the format's own decode error) is a
    :class:`SpecError` of ``what`` saying ``invalid(exc)``.  The order matters: both classes are
    ``ValueError`` too.
    """
    try:
        document = parse()
    except RecursionError:
        raise _exceeded(what, "nesting depth", "over 900", "max_depth") from None
    except DuplicateKeyError as exc:
        raise DuplicateKeyError(f"{what}: {exc}") from None
    except SpecError as exc:
        raise exc.renamed(f"{what}: {exc.field}") from None
    except ValueError as exc:
        raise SpecError(what, invalid(exc)) from None
    try:
        check_tree(document)
    except SpecError as exc:
        raise exc.renamed(f"{what}: {exc.field}") from None
    return document


def parse_json(text: str, *, what: str) -> Any:
    """Parse JSON with the limits of :func:`check_tree`, no duplicate keys and no NaN/Infinity/overflow.

    Raises
    ------
    SpecError
        ``what: not valid JSON (...)``, ``what: nesting too deep``, or the offending path.
    DuplicateKeyError
        An object repeats a key.

    Examples
    --------
    >>> parse_json('{"a": [1, 2.5]}', what="certificate")
    {'a': [1, 2.5]}
    >>> parse_json('{"a": 1, "a": 2}', what="certificate")
    Traceback (most recent call last):
    ...
    stability.errors.DuplicateKeyError: certificate: duplicate key 'a' in a JSON object (a reader that keeps the first would see another document than the digest covers)
    """
    # an overflowing literal (1e400) parses to inf, which check_tree then names by its path
    return _parse_checked(lambda: json.loads(text, object_pairs_hook=_no_duplicates, parse_int=_parse_int,
                                             parse_constant=_reject_constant),
                          what=what, invalid=lambda exc: f"not valid JSON ({exc})")


def parse_toml(text: str, *, what: str) -> dict:
    """Parse TOML with the limits of :func:`check_tree` (TOML itself refuses duplicate keys).

    Raises
    ------
    SpecError
        ``what: invalid TOML (...)``, ``what: nesting too deep``, or the offending path.

    Examples
    --------
    >>> parse_toml("a = [1, 2.5]", what="config")
    {'a': [1, 2.5]}
    >>> parse_toml("[system]\\nh = 1e400", what="config")
    Traceback (most recent call last):
    ...
    stability.errors.SpecError: config: system.h: expected a finite number (a literal beyond float64's range, such as 1e400, reads as inf), got inf
    """
    import tomllib

    def invalid(exc: ValueError) -> str:
        if isinstance(exc, tomllib.TOMLDecodeError):
            return f"invalid TOML ({exc})"
        return f"invalid number ({exc})"  # Python's own limit on integer digits (4300)

    # nan, inf and overflowing literals (1e400) parse to non-finite floats, which check_tree names
    return _parse_checked(lambda: tomllib.loads(text), what=what, invalid=invalid)
