"""Forged certificates for the closed-certificate tests (tests/lmi_design/test_closed_*.py).

A forgery edits a real certificate's content and recomputes the digest with the project's own
:func:`lmi_design.certificate.compute_digest`, as an attacker would (issue 19, probe F1).  It is then
presented two ways: through :meth:`Certificate.from_dict` (the reader: the format's and the design's
closed schemas) and straight to the :class:`Certificate` constructor, which skips the schemas, so
that :func:`lmi_design.verify.verify` alone must refuse it.

Below the forgery itself are the checks that several designs' tests make alike (a certificate
verified from its file, an edit refused both ways, a relabelled design, probe F1 through the CLI):
each test module keeps its own cases and calls them, so that the check is written once.
"""

from __future__ import annotations

import copy
import dataclasses
import json
import math
from pathlib import Path
from typing import Any, Callable

import pytest

from lmi_design.certificate import Certificate, compute_digest, read_certificate, write_certificate
from lmi_design.cli import main
from lmi_design.verify import VerificationReport, verify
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


# --- the checks the closed-certificate tests share ------------------------------------------------


def check_entry(content: dict, name: str) -> dict:
    """The entry of ``content["checks"]`` called ``name`` (the first, if a forgery repeats it)."""
    return next(c for c in content["checks"] if c["name"] == name)


def verifies_from_file(certificate: Certificate, folder: Path, capsys: Any = None) -> Path:
    """``certificate`` written to ``folder``, read back and VERIFIED (and, given ``capsys``, by
    ``design-gains verify`` too: exit 0, the first line VERIFIED); returns the file's path."""
    path = write_certificate(certificate, folder / "c.json")
    report = verify(read_certificate(path))
    assert report.verified, report.message
    if capsys is not None:
        assert main(["verify", str(path)]) == 0 and capsys.readouterr().out.startswith("VERIFIED")
    return path


def verifies_and_reads_back(certificate: Certificate) -> VerificationReport:
    """``certificate`` is VERIFIED, and its content through JSON is admitted by the reader as the same
    certificate; returns the report."""
    report = verify(certificate)
    assert report.verified, report.message
    assert Certificate.from_dict(json.loads(json.dumps(certificate.to_dict()))) == certificate
    return report


def assert_admitted_and_refuted(content: dict, *named: str) -> str:
    """The reader admits ``content`` (the schemas cannot tell), and verify of what it reads refutes it,
    naming each of ``named``; returns the message."""
    report = verify(Certificate.from_dict(content))
    assert report.verdict.value == "REFUTED" and all(name in report.message for name in named), report.message
    return report.message


def refused_both_ways(content: dict, by_schema: str | None = None, by_verify: str | None = None) -> str:
    """The reader refuses ``content`` (its message naming ``by_schema``) and verify, built around the
    schemas, refutes it (naming ``by_verify``); returns verify's message."""
    assert_untrusted(content, *[name for name in (by_schema,) if name is not None])
    return assert_refuted(content, *[name for name in (by_verify,) if name is not None])


def added_check(entry: dict) -> Callable[[dict], None]:
    """An edit appending a copy of ``entry`` to the checks."""
    return lambda content: content["checks"].append(dict(entry))


def extra_key_in_section_refused(certificate: Certificate, section: str, edit: Callable[[dict], Any],
                                 named: str) -> None:
    """``edit`` adds a key to ``section``: the schema names the key, verify names ``named``.  In the
    lists (checks, assumptions) the key ``proved`` goes into an entry, which verify names."""
    key = "proved" if section in ("checks", "assumptions") else named.rsplit(".", 1)[-1]
    refused_both_ways(forged(certificate, edit), key, named)


def extra_key_cases(first_check: str) -> list[tuple[str, Callable[[dict], Any], str, str]]:
    """The extra keys, as ``(section, edit, named by the schema, named by verify)``, that a certificate of
    gains, bounds, estimates, checks (the first called ``first_check``), problem.simulation, decision and
    assumptions refuses (the attitude-selftriggered and formation-uav-ugv tests share them; each adds its
    own sections' cases)."""
    return [
        ("gains", lambda c: c["gains"].update(K_extra=[[1.0e6, 0.0], [0.0, 1.0e6]]), "gains.K_extra", "gains.K_extra"),
        ("bounds", lambda c: c["bounds"].update(max_delay_claimed=99.0), "bounds.max_delay_claimed",
         "bounds.max_delay_claimed"),
        ("estimates", lambda c: c["estimates"].update(settling_time={"value": 1.0, "reason": "made up"}),
         "estimates.settling_time", "estimates.settling_time"),
        ("checks", lambda c: c["checks"].append({"name": "robustness.max_delay", "value": 99.0, "verdict": "VERIFIED",
                                                 "meaning": "made-up, never checked"}),
         "robustness.max_delay", "checks.robustness.max_delay"),
        ("checks", lambda c: c["checks"][0].update(certified_margin=1.0), "checks.0.certified_margin",
         f"checks.{first_check}"),
        ("problem", lambda c: c["problem"]["simulation"].update(horizon=5.0), "problem.simulation.horizon",
         "simulation.horizon"),
        ("decision", lambda c: c["decision"].update(P=[[1.0]]), "decision.P", "decision.P"),
        ("assumptions", lambda c: c["assumptions"].append({"name": "extra guarantee", "statement": "x"}),
         "extra guarantee", "assumptions"),
        ("assumptions", lambda c: c["assumptions"][0].update(proved=True), "assumptions.0.proved", "assumptions"),
    ]


def repeated_or_nameless_check_refused(certificate: Certificate, first: str) -> None:
    """A copy of the first check (called ``first``) is refuted naming it; a check without a name is
    refused by the schema, naming ``name``, and refuted."""
    repeated = forged(certificate, lambda c: c["checks"].append(dict(c["checks"][0])))
    assert_refuted(repeated, f"checks.{first}")
    refused_both_ways(forged(certificate, added_check({"verdict": "PASS"})), "name")


def well_formed_extra_check_refuted(certificate: Certificate, entry: dict) -> None:
    """A check entry the schema admits (a known name and shape) that the design did not write, or a
    second copy, is refuted: verify names it, or says it is repeated."""
    content = forged(certificate, added_check(entry))
    Certificate.from_dict(content)  # the schema admits the shape and the name; only verify can tell
    message = assert_refuted(content)
    assert f"checks.{entry['name']}" in message or f"{entry['name']!r}: repeated" in message


def edited_entry_refuted(certificate: Certificate, edit: Callable[[dict], Any], named: str,
                         well_formed: bool) -> None:
    """``edit`` changes an entry: the schema admits it if ``well_formed`` (else refuses it, naming the
    checks), and verify refutes it, naming ``named``."""
    content = forged(certificate, edit)
    if well_formed:
        Certificate.from_dict(content)
    else:
        assert_untrusted(content, "checks")
    assert_refuted(content, named)


def bound_one_ulp_lower_refuted(certificate: Certificate, key: str) -> None:
    """``bounds[key]``, an upper bound, one ulp toward zero (the unsafe side): well-formed, and refuted
    naming the bound."""
    lower = forged(certificate, set_at(("bounds", key), math.nextafter(certificate.bounds[key], 0.0)))
    assert_admitted_and_refuted(lower, f"bounds.{key}")


def estimate_edit_refuted(certificate: Certificate, key: str) -> None:
    """The estimates are recomputed too (they are not guarantees, but checked): ``estimates[key]``
    a millionth smaller is refuted, naming it."""
    def edit(content: dict) -> None:
        content["estimates"][key]["value"] *= 1 - 1e-6

    assert_admitted_and_refuted(forged(certificate, edit), f"estimates.{key}")


def relabelled_refused(certificate: Certificate, other: str, *, by_schema: bool) -> None:
    """The certificate relabelled as the design ``other`` is refuted by verify, built around the schemas;
    read, it is refused by the schema if ``by_schema``, else it is refused or REFUTED (the other
    design's schema may admit the shape)."""
    content = forged(certificate, lambda c: c.update(design=other))
    if by_schema:
        assert_untrusted(content)
    else:
        try:
            report = verify(Certificate.from_dict(content))
        except UntrustedCertificateError:
            pass
        else:
            assert report.verdict.value == "REFUTED", report.message
    assert_refuted(content)


#: Probe F1 of ../shared/probes/reliability.md: where the made-up key goes, its name, its edit.
F1_EXTRAS: dict[str, tuple[str, Callable[[dict], Any]]] = {
    "bounds": ("max_delay_claimed", lambda c: c["bounds"].__setitem__("max_delay_claimed", 99.0)),
    "gains": ("K_extra", lambda c: c["gains"].__setitem__("K_extra", [[1.0e6, 0.0], [0.0, 1.0e6]])),
    "checks": ("robustness.max_delay", lambda c: c["checks"].append(
        {"name": "robustness.max_delay", "value": 99.0, "verdict": "VERIFIED", "meaning": "made-up, never checked"})),
}


def f1_through_the_cli(certificate: Certificate, folder: Path, capsys: Any, where: str) -> None:
    """Probe F1 as a user runs it (../shared/probes/scripts/forge_extra.py, then ``design-gains verify``):
    the written file verifies (exit 0), the file with a made-up key under ``where`` and its digest
    recomputed is REFUTED (exit 1), naming the key."""
    source = write_certificate(certificate, folder / "cert.json")
    content = json.loads(source.read_text())
    extra, edit = F1_EXTRAS[where]
    edit(content)
    content["digest"] = compute_digest(content)
    forgery = folder / "forged.json"
    forgery.write_text(json.dumps(content, indent=2))
    assert main(["verify", str(source)]) == 0
    capsys.readouterr()
    assert main(["verify", str(forgery)]) == 1
    out = capsys.readouterr()
    assert "REFUTED" in out.out + out.err and extra in out.out + out.err
