"""The certificate: the toolbox's main artifact (docs/certificate.md).

A certificate stands alone: it holds every input (``problem``) and every
decision variable (``decision``, each float64 stored as its shortest
round-trip repr, so the exact binary value survives), what is guaranteed
(``gains``, ``bounds``) under which ``assumptions``, the ``checks`` made, the
``solver`` report and the ``verification`` result.  ``digest`` is
``"sha256:"`` + the hex SHA-256 of the canonical JSON of everything else
(sorted keys, separators ``,`` ``:``, UTF-8, ``ensure_ascii``).

Files are written atomically (temporary file in the same folder, flushed,
then renamed) and validated on read: JSON Schema first, then the digest.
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

from stability.errors import CertificateError, DigestMismatchError
from stability.files import atomic_write

__all__ = [
    "SCHEMA_ID",
    "Certificate",
    "canonical_json",
    "compute_digest",
    "write_certificate",
    "read_certificate",
    "certificate_schema",
    "toolbox_version",
]

SCHEMA_ID = "netcontrol-certificate/1.0"
_FIELDS = (
    "schema",
    "design",
    "created",
    "toolbox_version",
    "problem",
    "decision",
    "gains",
    "bounds",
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
    """The JSON Schema shipped with the package (``lmi_design/schema/certificate.schema.json``)."""
    text = resources.files("lmi_design").joinpath("schema/certificate.schema.json").read_text("utf-8")
    return json.loads(text)


def _reject_constant(token: str) -> None:
    raise CertificateError(f"certificate: non-finite number {token} is not allowed in JSON")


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
    schema: str = SCHEMA_ID
    digest: str = field(default="")

    def __post_init__(self) -> None:
        for name in ("problem", "decision", "gains", "bounds", "assumptions", "checks", "solver", "verification"):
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
               checks: list, solver: dict, verification: dict | None = None) -> "Certificate":
        """A new certificate stamped with the current UTC time and toolbox version."""
        return cls(
            design=design, problem=problem, decision=decision, gains=gains, bounds=bounds, assumptions=assumptions,
            checks=checks, solver=solver, verification=verification or {},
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
        """Validate ``content`` against the schema and the digest, then build.

        Raises
        ------
        CertificateError
            Naming the first field that fails the schema.
        DigestMismatchError
            When the digest does not match the content.
        """
        validator = jsonschema.Draft202012Validator(certificate_schema())
        errors = sorted(validator.iter_errors(dict(content)), key=lambda e: list(e.absolute_path))
        if errors:
            first = errors[0]
            where = ".".join(str(p) for p in first.absolute_path) or "certificate"
            raise CertificateError(f"{where}: {first.message}")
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

    Raises
    ------
    CertificateError
        If the file is missing, not JSON, contains NaN/Infinity, fails the
        schema (the message names the field) or the digest.
    """
    source = Path(path)
    try:
        text = source.read_text(encoding="utf-8")
    except OSError as exc:
        raise CertificateError(f"certificate file {str(source)!r}: cannot be read ({exc.strerror})") from exc
    try:
        content = json.loads(text, parse_constant=_reject_constant)
    except json.JSONDecodeError as exc:
        raise CertificateError(f"certificate file {str(source)!r}: not valid JSON ({exc})") from exc
    if not isinstance(content, dict):
        raise CertificateError(f"certificate: expected a JSON object, got {type(content).__name__}")
    return Certificate.from_dict(content)
