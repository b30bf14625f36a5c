""":func:`rebuild` of an ``attitude-selftriggered`` certificate: every stated number from ``problem`` alone.

There are no matrix conditions (the ``ConditionSet`` is empty) and no decision variables.  From
``problem`` (:class:`~lmi_design.designs._attitude_spec.AttitudeSelftriggeredSpec`) the verifier
recomputes, with the design's own formulas (:mod:`lmi_design.designs._attitude_conditions`):

* the ``gains``: every field of the problem's gains and the derived ``ı`` per state;
* the ``bounds``: ``trigger_interval_max`` (exactly) and the ``null`` of the others;
* the ``checks``: every condition's values and verdict (``σmin(L + B)``, the leader's margin, the
  exponents, ``max ı/limit`` …), Lemma 1's unproved record (``Q1``, ``Q2``, their terms,
  ``t_max_lemma1_unproved``, the reasons), the execution interval and the guarantee in words;
* that a certificate may be issued at all (every condition holds).

Floats match to 1e-9 relative (:func:`lmi_design.designs._common.matches`): the same
formulas re-evaluated.  Any edit to a number, a gain or the problem is refuted.
"""

from __future__ import annotations

from typing import Any, Mapping

from lmi_design.certificate import Certificate
from lmi_design.conditions import ConditionSet
from lmi_design.designs._attitude_conditions import (
    attitude_conditions,
    lemma1_record,
    stated_bounds,
    trigger_record,
)
from lmi_design.designs._attitude_report import CHECK_PREFIXES, verifiable_checks
from lmi_design.designs._attitude_spec import AttitudeSelftriggeredSpec, gains_from_problem
from lmi_design.designs._closed_form import field_claims, record_claims
from lmi_design.registry import Claim, Rebuilt

__all__ = ["rebuild"]

_NOT_STATED = {"trigger_interval_min": "a formula: sup|d eps*/dt| is not known a priori",
               "t_max": "not proved: Lemma 1's t_max rests on steps (25), (37)-(41) that do not hold as printed",
               "constraints_from": "not proved: rests on the same steps as t_max"}


def _field_claims(kind: str, stored: Any, recomputed: Mapping[str, Any], meaning: str) -> list[Claim]:
    return field_claims(kind, stored, recomputed, meaning, _NOT_STATED)


def rebuild(certificate: Certificate) -> Rebuilt:
    """Recompute the gains, the bounds, every condition and every record (module docstring).

    Examples
    --------
    >>> from lmi_design.designs.attitude_selftriggered import design
    >>> cert = design(AttitudeSelftriggeredSpec())
    >>> claims = rebuild(cert).claims
    >>> all(c.holds for c in claims), "checks.lemma1.t_max_unproved" in {c.name for c in claims}
    (True, True)
    """
    spec = AttitudeSelftriggeredSpec.from_dict(certificate.problem)
    problem = spec.problem
    claims = _field_claims("gains", certificate.gains, gains_from_problem(problem),
                           "problem.gains, and ı = iota_fraction × the limit (11) per state")
    bounds = stated_bounds(problem)
    claims += _field_claims("bounds", certificate.bounds, bounds,
                            "(g + g_bar)/Fv of problem.gains, exactly, rounded up to 6 significant digits")
    conditions = attitude_conditions(problem, spec.simulation.t_end)
    records = verifiable_checks(conditions, lemma1_record(problem), trigger_record(problem), bounds)
    claims += record_claims(certificate.checks, records, CHECK_PREFIXES, conditions,
                            "every hypothesis of wu2025's theorem")
    return Rebuilt(ConditionSet((), ()), {}, tuple(claims))
