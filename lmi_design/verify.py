"""Independent verification of a certificate.

:func:`verify` rebuilds every condition from the certificate's ``problem``
and ``decision`` alone — never from a stored matrix or solver output — in
exact rational arithmetic, and proves each definiteness claim with
:mod:`lmi_design.definiteness` (float eigenvalues as a quick reject, a
verified Cholesky, an exact LDLᵀ).  It also recomputes every stated gain and
bound (:class:`~lmi_design.registry.Claim`) and checks the digest.

The certificate is a closed format: every key under ``problem``,
``decision``, ``gains``, ``bounds``, ``estimates``, ``assumptions`` and
``checks`` must be re-derived by the design's ``rebuild`` (a claim of that
name, a decision variable a condition uses, or a condition it proves);
a key nothing re-derives is named and the certificate REFUTED
(:func:`unchecked_keys`).

The answer is VERIFIED only if every condition is proved, every claim
holds and every key is re-derived; REFUTED if any condition is disproved,
any claim is false, any key is not re-derived, the digest is wrong or the
decision is malformed; otherwise INCONCLUSIVE.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Mapping, Sequence

from lmi_design.certificate import Certificate, compute_digest
from lmi_design.conditions import evaluate_enclosure, evaluate_exact
from lmi_design.definiteness import (
    Verdict,
    exact_work_pool,
    prove_negative_definite,
    prove_negative_definite_enclosure,
    prove_positive_definite,
    prove_positive_definite_enclosure,
)
from lmi_design.registry import Rebuilt, get_design
from stability import limits
from stability.errors import LimitError, SpecError

__all__ = ["ConditionResult", "VerificationReport", "verify", "unchecked_keys", "condition_check"]

#: Sections whose keys are named one by one by the design's claims (``bounds.Tf_max`` …).
_KEYED = ("gains", "bounds", "estimates")
#: Sections a design re-derives as a whole (a claim of exactly this name).
_WHOLE = ("problem", "assumptions")


@dataclass(frozen=True)
class ConditionResult:
    """The proof outcome of one condition."""

    name: str
    sense: str
    size: int
    verdict: Verdict
    tier: str
    message: str
    meaning: str = ""

    def to_dict(self) -> dict:
        """JSON-ready form."""
        return {
            "name": self.name, "sense": self.sense, "size": self.size, "verdict": self.verdict.value,
            "tier": self.tier, "message": self.message, "meaning": self.meaning,
        }


@dataclass(frozen=True)
class VerificationReport:
    """The outcome of :func:`verify`.

    Attributes
    ----------
    verdict : Verdict
    design : str
    digest_ok : bool
    conditions : tuple of ConditionResult
    claims : tuple of dict
        Each stated number with its recomputed value and whether it holds.
    message : str
        One sentence for people.
    """

    verdict: Verdict
    design: str
    digest_ok: bool
    conditions: tuple[ConditionResult, ...]
    claims: tuple[dict, ...]
    message: str

    @property
    def verified(self) -> bool:
        """True only for VERIFIED."""
        return self.verdict is Verdict.VERIFIED

    def to_dict(self) -> dict:
        """JSON-ready form (also stored in the certificate's ``verification`` field)."""
        return {
            "verdict": self.verdict.value,
            "design": self.design,
            "digest_ok": self.digest_ok,
            "conditions": [c.to_dict() for c in self.conditions],
            "claims": list(self.claims),
            "message": self.message,
        }


def condition_check(name: str, meaning: str, verdict: str = "VERIFIED") -> dict:
    """The ``checks`` entry of a matrix condition: exactly its name, its proof's verdict and its meaning.

    :func:`verify` compares every such entry with its own proof; designs write them with this
    function (``verdict="VERIFIED"``: a certificate is issued only when every condition is proved).

    Examples
    --------
    >>> condition_check("P>0", "Lyapunov matrix")
    {'name': 'P>0', 'verdict': 'VERIFIED', 'meaning': 'Lyapunov matrix'}
    """
    return {"name": name, "verdict": verdict, "meaning": meaning}


def unchecked_keys(certificate: Certificate, rebuilt: Rebuilt, results: Sequence[ConditionResult]) -> list[str]:
    """The keys of ``certificate`` that nothing in ``rebuilt`` re-derives (empty for a closed certificate).

    * ``problem`` and ``assumptions``: the design must state a claim of exactly that name (it
      re-derived the whole section from the spec);
    * ``gains``, ``bounds``, ``estimates``: every key (every leaf of a nested table) is named by a
      claim (``bounds.Tf_max``), or a table by a claim that compares it whole;
    * ``decision``: every variable is one the conditions use;
    * ``checks``: each name once; a matrix condition's entry equals :func:`condition_check` (verdict
      VERIFIED: whether its proof agrees is the condition's own verdict); any other entry is named by a
      claim ``checks.<name>``; every condition has its entry.

    Examples
    --------
    >>> from lmi_design.conditions import ConditionSet
    >>> from lmi_design.registry import Claim, Rebuilt
    >>> cert = Certificate.create(design="x", problem={}, decision={}, gains={}, bounds={"T": 1.0, "extra": 9.0},
    ...                           assumptions=[], checks=[], solver={"name": "n", "version": "1", "status": "s"})
    >>> rebuilt = Rebuilt(ConditionSet((), ()), {}, (Claim("problem", {}, {}, True), Claim("assumptions", [], [], True),
    ...                                              Claim("bounds.T", 1.0, 1.0, True)))
    >>> unchecked_keys(cert, rebuilt, ())
    ['bounds.extra']
    """
    named = {claim.name for claim in rebuilt.claims}
    out = [section for section in _WHOLE if section not in named]

    def walk(path: str, value: Any) -> None:
        if path in named:
            return
        if isinstance(value, Mapping) and value:
            for key, item in value.items():
                walk(f"{path}.{key}", item)
        else:
            out.append(path)

    for section in _KEYED:
        for key, value in getattr(certificate, section).items():
            walk(f"{section}.{key}", value)
    out += [f"decision.{key}" for key in certificate.decision if key not in rebuilt.values]
    proved = {result.name: result for result in results}
    seen: set[Any] = set()
    for index, check in enumerate(certificate.checks):
        name = check.get("name") if isinstance(check, Mapping) else None
        if not isinstance(name, str) or name in seen:
            out.append(f"checks[{index}] ({name!r}: {'repeated' if name in seen else 'no name'})")
            continue
        seen.add(name)
        if name in proved:
            # a certificate is issued only when every condition is proved, so its entry says VERIFIED; whether
            # the proof agrees is the condition's own verdict (reported with it, not again here)
            if dict(check) != condition_check(name, proved[name].meaning):
                out.append(f"checks.{name} (expected exactly name, verdict VERIFIED, meaning)")
        elif f"checks.{name}" not in named:
            out.append(f"checks.{name}")
    out += [f"checks.{name} (missing)" for name in proved if name not in seen]
    return out


def verify(certificate: Certificate, *, exact_max_size: int = 150) -> VerificationReport:
    """Rebuild and prove every condition of ``certificate``.

    Parameters
    ----------
    certificate : Certificate
    exact_max_size : int
        Largest condition size for the exact rational tier.

    Returns
    -------
    VerificationReport
    """
    digest_ok = compute_digest(certificate.to_dict()) == certificate.digest
    if not digest_ok:
        return VerificationReport(Verdict.REFUTED, certificate.design, False, (), (), "digest does not match content")
    try:
        entry = get_design(certificate.design)
        rebuilt = entry.rebuild(certificate)
    except LimitError:
        raise  # past a documented size limit: the caller's input error, with the flag that lifts it
    except (SpecError, ValueError, KeyError, TypeError) as exc:
        return VerificationReport(
            Verdict.REFUTED, certificate.design, True, (), (), f"problem or decision cannot be rebuilt: {exc}"
        )
    claims = tuple(
        {"name": c.name, "stored": c.stored, "recomputed": c.recomputed, "holds": c.holds, "meaning": c.meaning}
        for c in rebuilt.claims
    )
    with exact_work_pool(4 * limits.current().max_exact_work):
        results = _prove_all(rebuilt, exact_max_size)
    return _report(certificate, rebuilt, claims, results)


def _prove_all(rebuilt: Rebuilt, exact_max_size: int) -> list[ConditionResult]:
    # one budget for the exact tier of all conditions: a certificate of many conditions cannot add
    # up many budgets (each proof is also bounded on its own)
    results = []
    for condition in rebuilt.conditions.conditions:
        negative = condition.sense == "negative"
        # Fast path: float64 evaluation with a rigorous error bound; it decides what is clear either
        # way, and the exact rebuild (tens of seconds for a large LKF) runs only for the rest.
        M_float, delta = evaluate_enclosure(condition, rebuilt.values)
        enclosure = prove_negative_definite_enclosure if negative else prove_positive_definite_enclosure
        proof = enclosure(M_float, delta, margin=0.0)
        if proof.verdict is Verdict.INCONCLUSIVE:
            # Exact path: rebuild M exactly and decide (verify or refute).
            matrix = evaluate_exact(condition, rebuilt.values)
            prove = prove_negative_definite if negative else prove_positive_definite
            proof = prove(matrix, margin=0.0, exact_max_size=exact_max_size)
        results.append(
            ConditionResult(
                condition.name, condition.sense, condition.size, proof.verdict, proof.tier, proof.message,
                condition.meaning,
            )
        )
    return results


def _report(certificate: Certificate, rebuilt: Rebuilt, claims: tuple[dict, ...],
            results: list[ConditionResult]) -> VerificationReport:
    false_claims = [c["name"] for c in claims if not c["holds"]]
    refuted = [r.name for r in results if r.verdict is Verdict.REFUTED]
    open_ = [r.name for r in results if r.verdict is Verdict.INCONCLUSIVE]
    unchecked = unchecked_keys(certificate, rebuilt, results)
    if refuted or false_claims or unchecked:
        parts = []
        if unchecked:
            parts.append(f"key(s) that verify does not re-derive: {', '.join(unchecked)}")
        if refuted:
            parts.append(f"condition(s) refuted: {', '.join(refuted)}")
        if false_claims:
            parts.append(f"stated value(s) not supported: {', '.join(false_claims)}")
        verdict, message = Verdict.REFUTED, "; ".join(parts)
    elif open_:
        verdict, message = Verdict.INCONCLUSIVE, f"not proved either way: {', '.join(open_)}"
    else:
        verdict = Verdict.VERIFIED
        message = f"all {len(results)} conditions proved and {len(claims)} stated values recomputed"
    return VerificationReport(verdict, certificate.design, True, tuple(results), claims, message)
