"""The certificate: the toolbox's main artifact (docs/certificate.md).

A certificate stands alone: it holds every input (``problem``) and every
decision variable (``decision``, each float64 stored as its shortest
round-trip repr, so the exact binary value survives), what is guaranteed
(``gains``, ``bounds``) under which ``assumptions``, the ``estimates`` that are
*not* guarantees (each with its reason), the ``checks`` made, the ``solver``
report and the ``verification`` result.  ``digest`` is
``"sha256:"`` + the hex SHA-256 of the canonical JSON of everything else
(sorted keys, separators ``,`` ``:``, UTF-8, ``ensure_ascii``).

Files are written atomically (temporary file in the same folder, flushed,
then renamed) and validated on read within the limits of
:mod:`stability.limits` (size, depth, digits, no duplicate keys): the closed
JSON Schema of the format, the closed schema of its design, then the digest.

The format is closed: ``verify`` re-derives or re-checks every key under
``problem``, ``decision``, ``gains``, ``bounds``, ``estimates``,
``assumptions`` and ``checks``; ``solver`` and ``verification`` are reports of
the issuing run, never read by ``verify`` and never a guarantee.
"""

from __future__ import annotations

import copy
import hashlib
import json
import math
import os
from dataclasses import dataclass, field
from datetime import datetime, timezone
from importlib import metadata, resources
from pathlib import Path
from typing import Any, Mapping

import jsonschema

from stability import limits
from stability.errors import (
    CertificateError,
    DigestMismatchError,
    DuplicateKeyError,
    LimitError,
    SpecError,
    UntrustedCertificateError,
)
from stability.files import atomic_write

__all__ = [
    "SCHEMA_ID",
    "Certificate",
    "canonical_json",
    "compute_digest",
    "write_certificate",
    "read_certificate",
    "certificate_schema",
    "design_schema",
    "toolbox_version",
]

#: Version 2.0 closed the format (every key re-checked, ``estimates`` apart from ``bounds``); 1.0
#: certificates cannot say which of their numbers were checked and are refused.
SCHEMA_ID = "netcontrol-certificate/2.0"
_FIELDS = (
    "schema",
    "design",
    "created",
    "toolbox_version",
    "problem",
    "decision",
    "gains",
    "bounds",
    "estimates",
    "assumptions",
    "checks",
    "solver",
    "verification",
)


def toolbox_version() -> str:
    """The installed toolbox version."""
    try:
        return metadata.version("netcontrol-toolbox")
    except metadata.PackageNotFoundError:  # pragma: no cover - running from a bare checkout
        return "0+unknown"


def certificate_schema() -> dict:
    """The JSON Schema of the format shipped with the package (``lmi_design/schema/certificate.schema.json``)."""
    text = resources.files("lmi_design").joinpath("schema/certificate.schema.json").read_text("utf-8")
    return json.loads(text)


def design_schema(design: str) -> dict | None:
    """The closed JSON Schema of one design's sections (``lmi_design/schema/designs/<design>.schema.json``).

    ``None`` when the package ships no schema of that name (an unknown design).

    Examples
    --------
    >>> design_schema("no-such-design") is None
    True
    """
    if not isinstance(design, str) or not design.replace("-", "").isalnum():
        return None
    entry = resources.files("lmi_design").joinpath(f"schema/designs/{design}.schema.json")
    if not entry.is_file():
        return None
    return json.loads(entry.read_text("utf-8"))


def _schema_errors(schema: dict, content: Mapping[str, Any]) -> str | None:
    validator = jsonschema.Draft202012Validator(schema)
    errors = sorted(validator.iter_errors(dict(content)), key=lambda e: [str(p) for p in e.absolute_path])
    if not errors:
        return None
    first = errors[0]
    where = ".".join(str(p) for p in first.absolute_path) or "certificate"
    if first.validator == "additionalProperties":
        # name the unknown key itself, the one thing a reader of the message needs
        extra = sorted(set(first.instance) - set(first.schema.get("properties", {})))
        pattern = first.schema.get("patternProperties", {})
        import re

        extra = [k for k in extra if not any(re.search(p, k) for p in pattern)]
        if extra:
            key = f"{where}.{extra[0]}" if where != "certificate" else extra[0]
            return f"{key}: unknown key (the format is closed; verify re-checks every key it allows)"
    return f"{where}: {first.message}"


def _check_finite(value: Any, path: str) -> None:
    if isinstance(value, float) and not math.isfinite(value):
        raise CertificateError(f"{path}: expected a finite number, got {value!r}")
    if isinstance(value, Mapping):
        for key, item in value.items():
            _check_finite(item, f"{path}.{key}")
    elif isinstance(value, (list, tuple)):
        for index, item in enumerate(value):
            _check_finite(item, f"{path}[{index}]")


def canonical_json(content: Mapping[str, Any]) -> bytes:
    """Canonical JSON bytes: sorted keys, ``,``/``:`` separators, ASCII, no NaN.

    Examples
    --------
    >>> canonical_json({"b": 1.0, "a": [0.1, "é"]})
    b'{"a":[0.1,"\\\\u00e9"],"b":1.0}'
    """
    _check_finite(content, "certificate")
    return json.dumps(content, sort_keys=True, separators=(",", ":"), ensure_ascii=True, allow_nan=False).encode(
        "utf-8"
    )


def compute_digest(content: Mapping[str, Any]) -> str:
    """``"sha256:" + hex`` of the canonical JSON of ``content`` without its ``digest`` field."""
    body = {key: value for key, value in content.items() if key != "digest"}
    return "sha256:" + hashlib.sha256(canonical_json(body)).hexdigest()


@dataclass(frozen=True)
class Certificate:
    """A certificate's content (all fields JSON-ready plain data).

    Build one with :meth:`create`; read one with :func:`read_certificate`;
    change one with :meth:`replace` (which recomputes the digest). The
    mappings are deep-copied in, but the fields are plain dicts and lists:
    editing them in place does not update the digest, so
    :func:`~lmi_design.verify.verify` refutes such a certificate
    ("digest does not match content").
    """

    design: str
    problem: dict
    decision: dict
    gains: dict
    bounds: dict
    assumptions: list
    checks: list
    solver: dict
    verification: dict
    created: str
    toolbox_version: str
    estimates: dict = field(default_factory=dict)
    schema: str = SCHEMA_ID
    digest: str = field(default="")

    def __post_init__(self) -> None:
        for name in ("problem", "decision", "gains", "bounds", "estimates", "assumptions", "checks", "solver",
                     "verification"):
            object.__setattr__(self, name, copy.deepcopy(getattr(self, name)))
        body = self._body()
        _check_finite(body, "certificate")
        expected = compute_digest(body)
        if not self.digest:
            object.__setattr__(self, "digest", expected)
        elif self.digest != expected:
            raise DigestMismatchError(f"digest: expected {expected}, stored {self.digest}")

    @classmethod
    def create(cls, *, design: str, problem: dict, decision: dict, gains: dict, bounds: dict, assumptions: list,
               checks: list, solver: dict, verification: dict | None = None,
               estimates: dict | None = None) -> "Certificate":
        """A new certificate stamped with the current UTC time and toolbox version.

        ``estimates`` holds numbers that are *not* guarantees, each ``{"value": ..., "reason": ...}``.
        """
        return cls(
            design=design, problem=problem, decision=decision, gains=gains, bounds=bounds, assumptions=assumptions,
            checks=checks, solver=solver, verification=verification or {}, estimates=estimates or {},
            created=datetime.now(timezone.utc).replace(microsecond=0).isoformat(),
            toolbox_version=toolbox_version(),
        )

    def _body(self) -> dict:
        return {name: getattr(self, name) for name in _FIELDS}

    def to_dict(self) -> dict:
        """The full content, digest included (a deep copy)."""
        out = copy.deepcopy(self._body())
        out["digest"] = self.digest
        return out

    def replace(self, **changes: Any) -> "Certificate":
        """A copy with some fields changed and the digest recomputed."""
        content = self._body()
        content.update(changes)
        return Certificate(**content)

    @classmethod
    def from_dict(cls, content: Mapping[str, Any]) -> "Certificate":
        """Validate ``content`` against the format's schema, its design's schema and the digest, then build.

        Raises
        ------
        UntrustedCertificateError
            Naming the first field that fails a schema (an unknown key by its name, an unknown design);
            ``verify`` answers REFUTED for such a file.
        DigestMismatchError
            When the digest does not match the content.
        """
        if content.get("schema") != SCHEMA_ID and isinstance(content.get("schema"), str):
            raise UntrustedCertificateError(
                f"schema: expected {SCHEMA_ID!r}, got {content['schema']!r} (a 1.0 certificate cannot say which of "
                "its numbers were checked; issue it again with this toolbox)")
        problem = _schema_errors(certificate_schema(), content)
        if problem is None:
            schema = design_schema(content["design"])
            if schema is None:
                problem = f"design: no registered design is called {content['design']!r}"
            else:
                problem = _schema_errors(schema, content)
        if problem is not None:
            raise UntrustedCertificateError(problem)
        data = {name: content[name] for name in _FIELDS}
        return cls(**data, digest=content["digest"])


def write_certificate(certificate: Certificate, path: str | os.PathLike) -> Path:
    """Write ``certificate`` to ``path`` atomically and return the path.

    The JSON goes to a temporary file in the target folder, is flushed and
    fsynced, and is renamed over ``path``; a crash leaves either the old
    file or the new one, never a partial one.
    """
    text = json.dumps(certificate.to_dict(), indent=2, sort_keys=True, ensure_ascii=True, allow_nan=False) + "\n"
    return atomic_write(path, lambda temporary: temporary.write_text(text, encoding="utf-8"))


def read_certificate(path: str | os.PathLike) -> Certificate:
    """Read and validate a certificate file.

    The file is read within :mod:`stability.limits` (at most ``max_file_bytes + 1`` bytes, depth,
    integer digits, finite floats) before anything else.

    Raises
    ------
    LimitError
        The file exceeds a limit (the message names it and the flag that lifts it).
    CertificateError
        If the file is missing, not UTF-8, not JSON or contains NaN/Infinity (a read error).
    UntrustedCertificateError
        If it repeats a key (:class:`~stability.errors.DuplicateKeyError`), fails a schema (the
        message names the field or the unknown key) or the digest.
    """
    source = Path(path)
    try:
        content = limits.parse_json(limits.read_text(source, what="certificate file"), what="certificate")
    except (LimitError, DuplicateKeyError):
        raise
    except SpecError as exc:
        raise CertificateError(str(exc)) from None
    if not isinstance(content, dict):
        raise UntrustedCertificateError(f"certificate: expected a JSON object, got {type(content).__name__}")
    return Certificate.from_dict(content)
