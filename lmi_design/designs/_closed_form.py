"""What the closed-form designs share: an evaluated condition, the failure message, certification, claims.

``attitude-selftriggered`` and ``formation-uav-ugv`` solve nothing: every condition is a number
computed from the problem, and the certificate states the bounds the paper proves. The pieces
they have in common live here once:

* :class:`Condition`, one hypothesis evaluated (its values, verdict and source);
* :func:`failure_message`, the sentence that names each failing condition with its values;
* :func:`certify`, a verified certificate (the verifier must agree, or it is a bug);
* :func:`field_claims`, verify's claims for a (nested) table of stated numbers.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from lmi_design.certificate import Certificate, toolbox_version
from lmi_design.designs._common import matches
from lmi_design.registry import Claim
from stability.errors import InfeasibleError

__all__ = ["Condition", "Verdicts", "NotCertifiedError", "failure_message", "certify", "field_claims",
           "record_claims"]


@dataclass(frozen=True)
class Condition:
    """One hypothesis a paper states, evaluated.

    Attributes
    ----------
    name : str
        Short id, e.g. ``"assumption1_graph"``.
    expression : str
        The condition in the paper's symbols.
    values : dict
        The quantities it uses (JSON values: numbers, lists, strings, booleans).
    holds : bool
    source : str
        Where the paper states it.

    Examples
    --------
    >>> c = Condition("radii", "0 < R_in < R_out", {"R_in": 3.0, "R_out": 6.0}, True, "li2025 (35)")
    >>> c.verdict, c.record()["required"]
    ('holds', True)
    """

    name: str
    expression: str
    values: dict
    holds: bool
    source: str

    @property
    def verdict(self) -> str:
        """``holds`` or ``fails``."""
        return "holds" if self.holds else "fails"

    def record(self) -> dict:
        """JSON form: expression, values, verdict, required (always: every condition gates), source."""
        return {"expression": self.expression, "values": dict(self.values), "verdict": self.verdict,
                "required": True, "source": self.source}


class Verdicts:
    """The verdict properties of a closed-form analysis with a ``conditions`` tuple (a mixin).

    Subclasses set ``ALL_HOLD``, the sentence of :meth:`message` when nothing fails.
    """

    conditions: tuple[Condition, ...]
    ALL_HOLD = "every condition holds"

    @property
    def gating_failures(self) -> tuple[Condition, ...]:
        """The conditions that fail (each refuses the certificate)."""
        return tuple(c for c in self.conditions if not c.holds)

    @property
    def certified(self) -> bool:
        """Whether a certificate can be issued: every condition holds."""
        return not self.gating_failures

    @property
    def status(self) -> str:
        """``certified`` or ``not-certified``."""
        return "certified" if self.certified else "not-certified"

    def message(self) -> str:
        """One sentence: each failing condition with its values, or that all hold."""
        return failure_message(self.conditions, self.ALL_HOLD)


class NotCertifiedError(InfeasibleError):
    """A condition fails; the message names each failing one with its values. ``analysis`` holds every verdict."""

    def __init__(self, analysis: Verdicts) -> None:
        self.analysis = analysis
        super().__init__(analysis.message())


def failure_message(conditions: Sequence[Condition], all_hold: str) -> str:
    """Each failing condition with its values (``condition NAME fails: EXPR (k = v, …)``), or ``all_hold``.

    Examples
    --------
    >>> failure_message([Condition("c", "0 < c < 1", {"c": 1.5}, False, "")], "all hold")
    'condition c fails: 0 < c < 1 (c = 1.5)'
    """
    parts = [f"condition {c.name} fails: {c.expression} ("
             + ", ".join(f"{k} = {v:.6g}" if isinstance(v, float) else f"{k} = {v}" for k, v in c.values.items())
             + ")" for c in conditions if not c.holds]
    return "; ".join(parts) or all_hold


def certify(*, design: str, problem: dict, gains: dict, bounds: dict, assumptions: dict, checks: list,
            note: str) -> Certificate:
    """A certificate of a closed-form design, verified by :func:`lmi_design.verify.verify` before it is returned.

    Raises
    ------
    InfeasibleError
        The verifier refutes the draft: the design and its ``rebuild`` share every formula, so this
        is a bug, never an input error.
    """
    from lmi_design.verify import verify

    draft = Certificate.create(design=design, problem=problem, decision={}, gains=gains, bounds=bounds,
                               assumptions=assumptions, checks=checks,
                               solver={"name": "none", "version": toolbox_version(), "status": "closed-form",
                                       "note": note})
    report = verify(draft)
    if not report.verified:
        raise InfeasibleError(f"the certificate could not be verified ({report.message})")
    return draft.replace(verification=report.to_dict())


def field_claims(kind: str, stored: Any, recomputed: Mapping[str, Any], meaning: str,
                 not_stated: Mapping[str, str] | None = None) -> list[Claim]:
    """One claim per leaf of ``recomputed`` (nested tables such as ``gains.ugv`` recurse), plus one for extra keys.

    A leaf whose recomputed value is ``None`` (a bound deliberately not stated) takes its meaning
    from ``not_stated``.

    Examples
    --------
    >>> [c.holds for c in field_claims("bounds", {"T": 1.0, "x": 2}, {"T": 1.0}, "a bound")]
    [True, False]
    """
    stored = stored if isinstance(stored, Mapping) else {}
    not_stated = not_stated or {}
    claims = []
    for key, value in recomputed.items():
        if isinstance(value, Mapping):
            claims += field_claims(f"{kind}.{key}", stored.get(key), value, meaning, not_stated)
        else:
            claims.append(Claim(f"{kind}.{key}", stored.get(key), value, key in stored and matches(stored[key], value),
                                not_stated.get(key, meaning) if value is None else meaning))
    extra = sorted(set(stored) - set(recomputed))
    if extra:
        claims.append(Claim(kind, sorted(stored), list(recomputed), False, f"unknown {kind} stated: {extra}"))
    return claims


def record_claims(stored_checks: Sequence[Any], records: Sequence[Mapping[str, Any]], prefixes: tuple[str, ...],
                  conditions: Sequence[Condition], hypotheses: str) -> list[Claim]:
    """The claims on a closed-form certificate's ``checks``: one per recomputed record, one against
    stored records under ``prefixes`` that nothing recomputes, and one that every condition holds.

    ``hypotheses`` names what must hold for a certificate to be issued (e.g. "every hypothesis
    li2025 states").

    Examples
    --------
    >>> record = {"name": "p.a", "verdict": "holds", "meaning": "m"}
    >>> ok = Condition("a", "x > 0", {"x": 1}, True, "here")
    >>> [c.holds for c in record_claims([record, {"name": "p.b"}], [record], ("p.",), [ok], "it")]
    [True, False, True]
    """
    checks = {c.get("name"): c for c in stored_checks if isinstance(c, Mapping)}
    claims = []
    for record in records:
        stored = checks.get(record["name"])
        claims.append(Claim(f"checks.{record['name']}", (stored or {}).get("verdict"), record["verdict"],
                            matches(stored, record), record["meaning"]))
    names = {r["name"] for r in records}
    extra = sorted(n for n in checks if isinstance(n, str) and n.startswith(prefixes) and n not in names)
    if extra:
        claims.append(Claim("checks", extra, "not recomputed", False, f"records nobody recomputes: {extra}"))
    failing = [c.name for c in conditions if not c.holds]
    claims.append(Claim("certified", "every condition holds", failing or "none", not failing,
                        f"a certificate is issued only when {hypotheses} holds"))
    return claims
