"""Forged certificates for the closed-certificate tests (tests/lmi_design/test_closed_*.py).

A forgery edits a real certificate's content and recomputes the digest with the project's own
:func:`lmi_design.certificate.compute_digest`, as an attacker would (issue 19, probe F1).  It is then
presented two ways: through :meth:`Certificate.from_dict` (the reader: the format's and the design's
closed schemas) and straight to the :class:`Certificate` constructor, which skips the schemas, so
that :func:`lmi_design.verify.verify` alone must refuse it.
"""

from __future__ import annotations

import copy
import dataclasses
import math
from typing import Any, Callable

import pytest

from lmi_design.certificate import Certificate, compute_digest
from lmi_design.verify import verify
from stability.errors import UntrustedCertificateError

#: One extra key per section (issue 19): (section, edit of the content, the name a message must give).
EXTRA_KEYS: dict[str, tuple[Callable[[dict], Any], str]] = {
    "gains": (lambda c: c["gains"].__setitem__("K_extra", [[1.0e6, 0.0], [0.0, 1.0e6]]), "K_extra"),
    "bounds": (lambda c: c["bounds"].__setitem__("max_delay_claimed", 99.0), "max_delay_claimed"),
    "estimates": (lambda c: c["estimates"].__setitem__("made_up", {"value": 1.0, "reason": "never computed"}),
                  "made_up"),
    "checks": (lambda c: c["checks"].append({"name": "robustness.max_delay", "verdict": "VERIFIED", "value": 99.0,
                                             "meaning": "made-up, never checked"}), "robustness.max_delay"),
    "problem": (lambda c: c["problem"].__setitem__("zz_extra", 1.0), "zz_extra"),
    "decision": (lambda c: c["decision"].__setitem__("X_extra", [[1.0]]), "X_extra"),
    "assumptions": (lambda c: c["assumptions"].append({"name": "made up", "statement": "never checked"}),
                    "assumptions"),
}


def forged(certificate: Certificate, edit: Callable[[dict], Any]) -> dict:
    """``certificate``'s content edited by ``edit`` (in place on a copy), the digest recomputed."""
    content = copy.deepcopy(certificate.to_dict())
    edit(content)
    content["digest"] = compute_digest(content)
    return content


def constructed(content: dict) -> Certificate:
    """A certificate built from ``content`` by the constructor alone: no schema is consulted."""
    return Certificate(**{f.name: content[f.name] for f in dataclasses.fields(Certificate)})


def assert_untrusted(content: dict, *named: str) -> None:
    """The reader refuses ``content`` (a schema), and its message names each of ``named``."""
    with pytest.raises(UntrustedCertificateError) as info:
        Certificate.from_dict(content)
    for name in named:
        assert name in str(info.value), str(info.value)


def assert_refuted(content: dict, *named: str) -> str:
    """verify refutes ``content`` built without the schemas, naming each of ``named``; returns the message."""
    report = verify(constructed(content))
    assert report.verdict.value == "REFUTED", report.message
    for name in named:
        assert name in report.message, report.message
    return report.message


def set_at(path: tuple, value: Any) -> Callable[[dict], None]:
    """An edit that sets ``content[path[0]][path[1]]… = value``."""
    def edit(content: dict) -> None:
        target = content
        for key in path[:-1]:
            target = target[key]
        target[path[-1]] = value
    return edit


def ulp_edit(section: str, key: str, up: bool) -> Callable[[dict], None]:
    """An edit moving ``content[section][key]`` by one ulp, up or down."""
    def edit(content: dict) -> None:
        value = content[section][key]
        content[section][key] = math.nextafter(value, math.inf if up else -math.inf)
    return edit
