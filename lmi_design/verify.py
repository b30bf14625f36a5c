"""Independent verification of a certificate.

:func:`verify` rebuilds every condition from the certificate's ``problem``
and ``decision`` alone — never from a stored matrix or solver output — in
exact rational arithmetic, and proves each definiteness claim with
:mod:`lmi_design.definiteness` (float eigenvalues as a quick reject, a
verified Cholesky, an exact LDLᵀ).  It also recomputes every stated gain and
bound (:class:`~lmi_design.registry.Claim`) and checks the digest.

The answer is VERIFIED only if every condition is proved and every claim
holds; REFUTED if any condition is disproved, any claim is false, the
digest is wrong or the decision is malformed; otherwise INCONCLUSIVE.
"""

from __future__ import annotations

from dataclasses import dataclass

from lmi_design.certificate import Certificate, compute_digest
from lmi_design.conditions import evaluate_enclosure, evaluate_exact
from lmi_design.definiteness import (
    Verdict,
    prove_negative_definite,
    prove_negative_definite_enclosure,
    prove_positive_definite,
    prove_positive_definite_enclosure,
)
from lmi_design.registry import get_design
from stability.errors import SpecError

__all__ = ["ConditionResult", "VerificationReport", "verify"]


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
    except (SpecError, ValueError, KeyError, TypeError) as exc:
        return VerificationReport(
            Verdict.REFUTED, certificate.design, True, (), (), f"problem or decision cannot be rebuilt: {exc}"
        )
    claims = tuple(
        {"name": c.name, "stored": c.stored, "recomputed": c.recomputed, "holds": c.holds, "meaning": c.meaning}
        for c in rebuilt.claims
    )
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
    false_claims = [c["name"] for c in claims if not c["holds"]]
    refuted = [r.name for r in results if r.verdict is Verdict.REFUTED]
    open_ = [r.name for r in results if r.verdict is Verdict.INCONCLUSIVE]
    if refuted or false_claims:
        parts = []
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
