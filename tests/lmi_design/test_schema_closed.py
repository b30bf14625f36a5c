"""The certificate's JSON Schemas are closed: a schema-valid certificate with an unknown key cannot exist.

The proof is structural. JSON Schema admits an unknown key in an object only where the object's
schema leaves ``additionalProperties`` open. The walk below visits every subschema of the format's
schema and of each design's schema and asserts that every schema that admits objects closes them
(``additionalProperties: false``; ``patternProperties`` then bound the admitted names), with two
documented exceptions:

* the base schema's design sections (``problem``, ``gains``, ``bounds``) and the decision/estimates
  maps, which each design's schema closes (asserted below for every design: the base and the design
  schema must *both* hold, :meth:`Certificate.from_dict`);
* ``recomputedWhole`` values (a check's or an assumption's ``value``, a verification claim's
  ``stored``/``recomputed``), which ``verify`` recomputes and compares whole, keys included;
* ``solver.residuals``, the solver's own report keyed by condition name, which ``verify`` never
  reads and no reader may take as a guarantee (docs/certificate.md).

Then a generated certificate with one extra key at every object position of a real certificate is
refused by the schemas (the check of the proof on data).
"""

from __future__ import annotations

import copy
from typing import Any, Iterator

import pytest

from lmi_design.certificate import Certificate, certificate_schema, compute_digest, design_schema
from lmi_design.registry import design_names
from stability.errors import UntrustedCertificateError

_DELEGATED = {("properties", "problem"), ("properties", "gains"), ("properties", "bounds")}
_DESIGN_SECTIONS = ("problem", "decision", "gains", "bounds", "estimates")


def _admits_objects(schema: dict) -> bool:
    kind = schema.get("type")
    if isinstance(kind, list):
        return "object" in kind
    return kind == "object" or "properties" in schema or "patternProperties" in schema


def _subschemas(schema: Any, path: tuple = ()) -> Iterator[tuple[tuple, dict]]:
    if not isinstance(schema, dict):
        return
    yield path, schema
    for key in ("properties", "patternProperties", "$defs"):
        for name, sub in schema.get(key, {}).items():
            yield from _subschemas(sub, path + (key, name))
    for key in ("items", "additionalProperties", "not", "if", "then", "else", "contains"):
        if isinstance(schema.get(key), dict):
            yield from _subschemas(schema[key], path + (key,))
    for key in ("oneOf", "anyOf", "allOf", "prefixItems"):
        for index, sub in enumerate(schema.get(key, [])):
            yield from _subschemas(sub, path + (key, index))


def _open_objects(schema: dict, allowed: set) -> list[tuple]:
    out = []
    for path, sub in _subschemas(schema):
        if sub.get("$comment") == "recomputed-whole" or path in allowed:
            continue
        if _admits_objects(sub) and sub.get("additionalProperties") is not False and sub.get("maxProperties") != 0:
            # an additionalProperties *schema* (a map) admits any name: allowed only if the names are bounded
            if not (isinstance(sub.get("additionalProperties"), dict) and "propertyNames" in sub):
                out.append(path)
    return out


def test_the_format_schema_is_closed_but_for_the_design_sections() -> None:
    base = certificate_schema()
    allowed = _DELEGATED | {("properties", "decision"), ("properties", "estimates"),
                            ("properties", "solver", "properties", "residuals")}
    assert _open_objects(base, allowed) == []


@pytest.mark.parametrize("design", design_names())
def test_each_design_schema_closes_its_sections(design: str) -> None:
    schema = design_schema(design)
    assert schema is not None, f"{design}: no schema/designs/{design}.schema.json"
    assert "PLACEHOLDER" not in schema.get("description", ""), f"{design}: the schema is still a placeholder"
    for section in _DESIGN_SECTIONS:
        sub = schema.get("properties", {}).get(section)
        assert isinstance(sub, dict), f"{design}: the schema says nothing of {section}"
        assert sub.get("additionalProperties") is False, f"{design}: {section} is not closed"
    top = dict(schema)
    top.pop("additionalProperties", None)  # the top level is the base schema's, which closes it
    opened = [path for path in _open_objects(top, set()) if path != ()]
    assert opened == [], f"{design}: open objects at {opened}"


def _object_paths(value: Any, path: tuple = ()) -> Iterator[tuple]:
    if isinstance(value, dict):
        yield path
        for key, item in value.items():
            yield from _object_paths(item, path + (key,))
    elif isinstance(value, list):
        for index, item in enumerate(value):
            yield from _object_paths(item, path + (index,))


_WHOLE_KEYS = {"value", "stored", "recomputed"}


# containment-delay's default example takes ~10 s to design: it runs in the full suite, not the fast loop
@pytest.mark.parametrize("design", [pytest.param(name, marks=pytest.mark.slow) if name == "containment-delay" else name
                                    for name in design_names()])
def test_an_extra_key_anywhere_is_refused_by_the_schemas(design: str, design_certificates) -> None:
    content = design_certificates[design].to_dict()
    refused = 0
    for path in _object_paths(content):
        if any(key in _WHOLE_KEYS for key in path if isinstance(key, str)):
            continue  # recomputed whole by verify (tests/lmi_design/test_closed_*.py)
        forged = copy.deepcopy(content)
        target = forged
        for key in path:
            target = target[key]
        target["zz_unchecked"] = 1.0
        forged["digest"] = compute_digest(forged)
        with pytest.raises(UntrustedCertificateError):
            Certificate.from_dict(forged)
        refused += 1
    assert refused > 5
