""":func:`rebuild` of a ``formation-uav-ugv`` certificate: every stated number from ``problem`` alone.

There are no matrix conditions (the ``ConditionSet`` is empty) and no decision variables.  From
``problem`` (:class:`~lmi_design.designs._formation_spec.FormationUavUgvSpec`) the verifier
recomputes, with the design's own formulas (:mod:`lmi_design.designs._formation_conditions`):

* the ``gains``: every field of the UAV and UGV gains and the derived ``mu1``, ``mu2``, ``h_a``, ``h_b``;
* the ``bounds``: the estimator's times (rounded up as stated) and the ``null`` of the others;
* the ``checks``: every condition's values and verdict (``λmin(H)``, ``λmin(H_g)``, the offsets'
  and the start's smallest distances, the exponents, the gains, the leader's bounds), the
  estimator's record, Theorem 3's unproved record (``α``, ``β``, both times, the reasons), the
  UAV and collision records and the guarantee in words;
* that a certificate may be issued at all (every condition holds).

Floats match to 1e-9 relative (:func:`lmi_design.designs._common.matches`): the same
formulas re-evaluated.  Any edit to a number, a gain or the problem is refuted.
"""

from __future__ import annotations

from typing import Any, Mapping

from lmi_design.certificate import Certificate
from lmi_design.conditions import ConditionSet
from lmi_design.designs._closed_form import field_claims, record_claims
from lmi_design.designs._formation_conditions import (
    collision_record,
    estimator_record,
    formation_conditions,
    stated_bounds,
    theorem3_record,
    uav_record,
)
from lmi_design.designs._formation_report import CHECK_PREFIXES, verifiable_checks
from lmi_design.designs._formation_spec import FormationUavUgvSpec, gains_from_problem
from lmi_design.registry import Claim, Rebuilt

__all__ = ["rebuild"]

_NOT_STATED = {"uav_tracking_time": "not proved: Theorem 2 is asymptotic (LaSalle)",
               "ugv_formation_time": "not proved: Theorem 3's time rests on (63), which does not hold as printed",
               "min_distance_guarantee": "not proved: the RPF keeps the UGVs apart only if g_i stays finite"}


def _claims(kind: str, stored: Any, recomputed: Mapping[str, Any], meaning: str) -> list[Claim]:
    return field_claims(kind, stored, recomputed, meaning, _NOT_STATED)


def rebuild(certificate: Certificate) -> Rebuilt:
    """Recompute the gains, the bounds, every condition and every record (module docstring).

    Examples
    --------
    >>> from lmi_design.designs.formation_uav_ugv import design
    >>> cert = design(FormationUavUgvSpec())
    >>> claims = rebuild(cert).claims
    >>> all(c.holds for c in claims), "checks.theorem3.t_max_unproved" in {c.name for c in claims}
    (True, True)
    """
    spec = FormationUavUgvSpec.from_dict(certificate.problem)
    problem = spec.problem
    claims = _claims("gains", certificate.gains, gains_from_problem(problem),
                     "problem.uav and problem.ugv, with mu1 = m1/n1, mu2 = m2/n2 and h_a, h_b of (41)")
    bounds = stated_bounds(problem)
    claims += _claims("bounds", certificate.bounds, bounds,
                      "pi m/(2 sqrt(C D)) of problem.uav, rounded up to 6 significant digits; T_s their maximum")
    conditions = formation_conditions(problem)
    records = verifiable_checks(conditions, estimator_record(problem), uav_record(problem),
                                theorem3_record(problem, spec.simulation.varpi), collision_record(problem), bounds)
    claims += record_claims(certificate.checks, records, CHECK_PREFIXES, conditions,
                            "every hypothesis li2025 states")
    return Rebuilt(ConditionSet((), ()), {}, tuple(claims))
