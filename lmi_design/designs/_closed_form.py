"""What the closed-form designs share: an evaluated condition, the failure message, certification, claims.

``attitude-selftriggered`` and ``formation-uav-ugv`` solve nothing: every condition is a number
computed from the problem, and the certificate states the bounds the paper proves. The pieces
they have in common live here once:

* :class:`Condition`, one hypothesis evaluated (its values, verdict and source);
* :func:`failure_message`, the sentence that names each failing condition with its values;
* :class:`Sections`, everything a certificate holds, computed once from the spec — by the design
  to write it and by ``rebuild`` to re-derive it, so what is written is what verify recomputes;
* :func:`certify`, a verified certificate (the verifier must agree, or it is a bug);
* :func:`sections_claims`, verify's claims on every key of the certificate (from
  :func:`field_claims`, :func:`record_claims` and :func:`~lmi_design.designs._common.section_claims`).

How stored and recomputed numbers are compared (the same code computes both, so only a different
platform's last bit could differ — and that would refute an honest certificate on another machine):

* ``problem`` and ``assumptions``: exactly, as JSON, types included
  (:func:`~lmi_design.designs._common.same_json`);
* ``gains`` and ``bounds``: exactly, as JSON text (:func:`same_text`: also ``-0.0`` is not ``0.0``):
  a bound edited by one ulp is refuted.  So these sections, and ``problem`` and ``assumptions``,
  hold no number whose last bits a platform's LAPACK or libm decides: exact rationals
  (:func:`~lmi_design.designs._common.round_up`), decimal arithmetic, IEEE arithmetic of stated
  numbers, or a float64 value stated rounded far coarser than its error, on its safe side
  (:func:`~lmi_design.designs._common.round_directed`, ``lambda_min_floor``; another float only when
  the value lies within a few ulps of a multiple of its last digit, and then refuted, the safe side).
  tests/lmi_design/test_platform_rounding.py perturbs each platform-dependent intermediate;
* ``estimates`` and the ``checks`` records: whole, floats to 1e-9 relative (:func:`close`), float
  recomputations of the same formulas whose last bits another platform's LAPACK, libm or SIMD
  may change (eigenvalues, powers, sines); no absolute slack, so a recomputed 0.0 accepts only 0.0;
  strings, booleans, integers and key sets exactly.  Neither section is a guarantee.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Callable

from lmi_design.certificate import Certificate, toolbox_version
from lmi_design.designs._common import MATCH_TOLERANCE, section_claims
from lmi_design.registry import Claim
from stability.errors import InfeasibleError

__all__ = ["Condition", "Verdicts", "NotCertifiedError", "failure_message", "Sections", "certify", "close",
           "same_text", "field_claims", "record_claims", "sections_claims"]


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

    def check(self, paper: str) -> dict:
        """The certificate's ``checks`` entry ``<paper>.<name>``: PASS or FAIL, with :meth:`record` as its value.

        Examples
        --------
        >>> Condition("radii", "0 < R_in < R_out", {"R_in": 3.0}, True, "li2025 (35)").check("li2025")["name"]
        'li2025.radii'
        """
        return {"name": f"{paper}.{self.name}", "verdict": "PASS" if self.holds else "FAIL", "value": self.record(),
                "meaning": f"{self.source}: {self.expression} (required)"}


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


def same_text(stored: Any, recomputed: Any) -> bool:
    """The same canonical JSON text (sorted keys): exact floats, ``-0.0`` apart from ``0.0``, ``1`` from ``1.0``.

    Examples
    --------
    >>> same_text({"T": 0.0600001}, {"T": 0.0600001}), same_text(-0.0, 0.0), same_text(0.06, 0.060000000000000005)
    (True, False, False)
    """
    return json.dumps(stored, sort_keys=True) == json.dumps(recomputed, sort_keys=True)


def close(stored: Any, recomputed: Any) -> bool:
    """Equal JSON values, floats to 1e-9 relative with no absolute slack and the same sign.

    Types as JSON has them (``1`` is not ``1.0``, ``True`` is not ``1``), key sets equal.  Unlike
    :func:`~lmi_design.designs._common.matches` a recomputed ``0.0`` accepts only ``0.0`` (not
    ``-0.0``, ``5e-324`` or anything within 1e-12): a forged record differs from the recomputed
    one in its JSON text, or it is refuted.

    Examples
    --------
    >>> close({"a": [1.0, "x"]}, {"a": [1.0 + 1e-12, "x"]}), close(1e-300, 0.0), close(-0.0, 0.0), close(1, 1.0)
    (True, False, False, False)
    """
    if isinstance(recomputed, Mapping):
        return isinstance(stored, Mapping) and set(stored) == set(recomputed) and all(
            close(stored[k], v) for k, v in recomputed.items())
    if isinstance(recomputed, (list, tuple)):
        return isinstance(stored, (list, tuple)) and len(stored) == len(recomputed) and all(
            close(a, b) for a, b in zip(stored, recomputed))
    if type(recomputed) is float:
        return (type(stored) is float and math.isclose(stored, recomputed, rel_tol=MATCH_TOLERANCE, abs_tol=0.0)
                and math.copysign(1.0, stored) == math.copysign(1.0, recomputed))
    return type(stored) is type(recomputed) and stored == recomputed


@dataclass(frozen=True)
class Sections:
    """Every section of a closed-form certificate but ``decision`` (always empty) and the reports.

    The design and its ``rebuild`` build this from the same analysis of the spec; the values are
    stored as their JSON form (tuples become lists, numpy floats plain floats), so the sections
    held in memory are exactly the ones a reader of the file gets back.

    Attributes
    ----------
    problem : dict
        The spec's ``to_dict()``.
    gains, bounds : dict
        The gains and the proved bounds.
    estimates : dict
        ``{name: {"value": number or None, "reason": str}}``: numbers that are not guarantees.
    assumptions, checks : list
        What the statement takes for granted, and the recomputed records (every entry whole).

    Examples
    --------
    >>> Sections({}, {"k": (1.0, 2.0)}, {}, {}, [], []).gains
    {'k': [1.0, 2.0]}
    """

    problem: dict
    gains: dict
    bounds: dict
    estimates: dict
    assumptions: list
    checks: list

    def __post_init__(self) -> None:
        for name in ("problem", "gains", "bounds", "estimates", "assumptions", "checks"):
            object.__setattr__(self, name, json.loads(json.dumps(getattr(self, name), allow_nan=False)))


def certify(*, design: str, sections: Sections, note: str) -> Certificate:
    """A certificate of a closed-form design, verified by :func:`lmi_design.verify.verify` before it is returned.

    Raises
    ------
    InfeasibleError
        The verifier refutes the draft: the design and its ``rebuild`` share every formula, so this
        is a bug, never an input error.
    """
    from lmi_design.verify import verify

    draft = Certificate.create(design=design, problem=sections.problem, decision={}, gains=sections.gains,
                               bounds=sections.bounds, estimates=sections.estimates,
                               assumptions=sections.assumptions, checks=sections.checks,
                               solver={"name": "none", "version": toolbox_version(), "status": "closed-form",
                                       "note": note})
    report = verify(draft)
    if not report.verified:
        raise InfeasibleError(f"the certificate could not be verified ({report.message})")
    return draft.replace(verification=report.to_dict())


def field_claims(kind: str, stored: Any, recomputed: Mapping[str, Any], meaning: str, *,
                 same: Callable[[Any, Any], bool] = same_text, whole: bool = False) -> list[Claim]:
    """One claim per leaf of ``recomputed``, one refuting claim per stored key it does not have.

    Nested tables (``gains.ugv``) recurse, unless ``whole``: then each entry (an estimate's
    ``{"value", "reason"}``) is one claim compared whole.  ``same`` compares a stored leaf with its
    recomputed value (exact JSON equality by default).  An extra key's claim is named by its path
    (``bounds.max_delay_claimed``), so verify's message names it.

    Examples
    --------
    >>> [(c.name, c.holds) for c in field_claims("bounds", {"T": 1.0, "x": 2}, {"T": 1.0}, "a bound")]
    [('bounds.T', True), ('bounds.x', False)]
    >>> [c.holds for c in field_claims("bounds", {"T": 1.0000000001}, {"T": 1.0}, "a bound")]  # exact
    [False]
    """
    stored = stored if isinstance(stored, Mapping) else {}
    claims = []
    for key, value in recomputed.items():
        if isinstance(value, Mapping) and not whole:
            claims += field_claims(f"{kind}.{key}", stored.get(key), value, meaning, same=same)
        else:
            claims.append(Claim(f"{kind}.{key}", stored.get(key), value, key in stored and same(stored[key], value),
                                meaning))
    claims += [Claim(f"{kind}.{key}", stored[key], None, False, f"unknown key: nothing in {kind} is called {key!r}")
               for key in sorted(set(stored) - set(recomputed), key=str)]
    return claims


def record_claims(stored_checks: Sequence[Any], records: Sequence[Mapping[str, Any]],
                  conditions: Sequence[Condition], hypotheses: str) -> list[Claim]:
    """The claims on a closed-form certificate's ``checks``: each record recomputed whole, each
    stored entry nothing recomputes refuted, and that every condition holds.

    A closed-form design has no matrix condition, so every stored entry must be one of ``records``,
    exactly once; one that is not (whatever its name or verdict), a repeated name or an entry
    without a name is a false claim named after it (``checks.<name>``).  ``hypotheses`` names what
    must hold for a certificate to be issued (e.g. "every hypothesis li2025 states").

    Examples
    --------
    >>> record = {"name": "p.a", "verdict": "holds", "meaning": "m"}
    >>> ok = Condition("a", "x > 0", {"x": 1}, True, "here")
    >>> [(c.name, c.holds) for c in record_claims([record, {"name": "made.up"}], [record], [ok], "it")]
    [('checks.p.a', True), ('checks.made.up', False), ('certified', True)]
    """
    names = [c.get("name") if isinstance(c, Mapping) else None for c in stored_checks]
    stored = {name: entry for name, entry in zip(names, stored_checks) if isinstance(name, str)}
    claims = []
    for record in records:
        name = record["name"]
        entry = stored.get(name)
        claims.append(Claim(f"checks.{name}", (entry or {}).get("verdict"), record["verdict"],
                            names.count(name) == 1 and close(entry, record), record["meaning"]))
    known = {r["name"] for r in records}
    claims += [Claim(f"checks.{name}", entry, None, False, "a check entry nothing recomputes")
               for name, entry in stored.items() if name not in known]
    claims += [Claim(f"checks[{index}]", entry, None, False, "a check entry without a name")
               for index, (name, entry) in enumerate(zip(names, stored_checks)) if not isinstance(name, str)]
    failing = [c.name for c in conditions if not c.holds]
    claims.append(Claim("certified", "every condition holds", failing or "none", not failing,
                        f"a certificate is issued only when {hypotheses} holds"))
    return claims


def sections_claims(certificate: Certificate, sections: Sections, conditions: Sequence[Condition], *,
                    hypotheses: str, gains: str, bounds: str) -> list[Claim]:
    """Every claim a closed-form ``rebuild`` states: the certificate against ``sections`` recomputed from its problem.

    ``problem`` and ``assumptions`` whole, ``gains`` and ``bounds`` leaf by leaf exactly,
    ``estimates`` entry by entry, ``checks`` record by record (module docstring: the comparison
    rules), and that every condition holds.  ``gains`` and ``bounds`` are the meanings of those
    claims (how the numbers follow from the problem).  Together they name every key the
    certificate may hold, so :func:`lmi_design.verify.unchecked_keys` finds none left.
    """
    claims = section_claims(certificate, sections.problem, sections.assumptions)
    claims += field_claims("gains", certificate.gains, sections.gains, gains)
    claims += field_claims("bounds", certificate.bounds, sections.bounds, bounds)
    claims += field_claims("estimates", certificate.estimates, sections.estimates,
                           "an estimate, NOT a guarantee: its value and reason recomputed from problem",
                           same=close, whole=True)
    claims += record_claims(certificate.checks, sections.checks, conditions, hypotheses)
    return claims
