"""The toolbox's exceptions, in one place.

Every exception subclasses a built-in (``ValueError`` for bad input,
``RuntimeError`` for failures while computing), so callers that do not know
the toolbox can still catch them.  Messages state what was expected and what
was found, and name the offending field or matrix.

The module lives in :mod:`stability`, the lowest layer, so that every package
raises the same classes (imports point down only).
"""

from __future__ import annotations

__all__ = [
    "ToolboxError",
    "SpecError",
    "LimitError",
    "DimensionError",
    "GraphError",
    "MatrixValidationError",
    "CertificateError",
    "UntrustedCertificateError",
    "DigestMismatchError",
    "DuplicateKeyError",
    "SolverError",
    "InfeasibleError",
]


class ToolboxError(Exception):
    """Base class of every exception raised on purpose by the toolbox."""


class SpecError(ToolboxError, ValueError):
    """A design spec, config file or argument is invalid.

    Parameters
    ----------
    field : str
        Dotted path of the offending field, e.g. ``"system.A"``.
    message : str
        What was expected and what was found.

    Examples
    --------
    >>> error = SpecError("c", "expected 0 < c < 1, got 2")
    >>> str(error.renamed("gains.c"))
    'gains.c: expected 0 < c < 1, got 2'
    """

    def __init__(self, field: str, message: str) -> None:
        self.field = field
        self.message = message
        super().__init__(f"{field}: {message}")

    def renamed(self, field: str) -> SpecError:
        """The same error, of the same class and message, naming ``field`` (a caller's fuller path)."""
        return type(self)(field, self.message)


class LimitError(SpecError):
    """An input exceeds a documented size limit (:mod:`stability.limits`); the message names the flag.

    Parameters
    ----------
    field, message : str
        As :class:`SpecError`.
    limit : str
        The :class:`~stability.limits.Limits` field exceeded, e.g. ``"max_agents"``.
    value : object
        The value found (``None`` when too large to keep).
    """

    def __init__(self, field: str, message: str, *, limit: str = "", value: object = None) -> None:
        super().__init__(field, message)
        self.limit = limit
        self.value = value

    def renamed(self, field: str) -> "LimitError":
        """The same error naming ``field``."""
        return LimitError(field, self.message, limit=self.limit, value=self.value)


class DimensionError(SpecError):
    """A matrix has the wrong shape (expected vs actual in the message)."""


class GraphError(ToolboxError, ValueError):
    """A communication graph fails a structural requirement.

    The message names the agents (1-based, followers first) responsible.
    """


class MatrixValidationError(ToolboxError, ValueError):
    """A matrix handed to a definiteness proof is not a finite, square,
    exactly symmetric float64 (or exact rational) matrix."""


class CertificateError(ToolboxError, ValueError):
    """A certificate file is malformed; the message names the field."""


class UntrustedCertificateError(CertificateError):
    """A certificate file is JSON, but not one any design wrote: it fails the closed schema, repeats a key
    or its digest does not match. ``verify`` answers REFUTED (exit code 1), not a read error."""


class DigestMismatchError(UntrustedCertificateError):
    """The stored digest does not match the certificate's canonical content."""


class DuplicateKeyError(UntrustedCertificateError):
    """A JSON object of the certificate repeats a key.

    The digest is computed on the parsed object, in which the last value wins; a reader that keeps the
    first would see another certificate under the same digest, so the file is refused.
    """


class SolverError(ToolboxError, RuntimeError):
    """The solver failed or returned a status the toolbox cannot use."""


class InfeasibleError(ToolboxError, RuntimeError):
    """The conditions were found infeasible (or could not be certified)."""
