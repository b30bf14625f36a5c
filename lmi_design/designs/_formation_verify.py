""":func:`rebuild` of a ``formation-uav-ugv`` certificate: every key it holds, from ``problem`` alone.

There are no matrix conditions (the ``ConditionSet`` is empty) and no decision variables.  From
``problem`` (:class:`~lmi_design.designs._formation_spec.FormationUavUgvSpec`) the verifier runs
the design's own analysis (:func:`~lmi_design.designs._formation_conditions.analyse`) and
recomputes every section the design writes
(:func:`~lmi_design.designs._formation_report.certificate_sections`):

* ``problem`` and ``assumptions``, whole: the stored problem is the spec's ``to_dict()``, the
  assumptions are those the design states for it;
* ``gains``: every field of the UAV and UGV gains and the derived ``mu1``, ``mu2``, ``h_a``, ``h_b``;
* ``bounds``: the estimator's times, rounded up as stated, and ``T_s``;
* ``estimates`` (not guarantees): ``uav_tracking_time`` (no value), Theorem 3's
  ``ugv_formation_time`` and li2025's ``min_distance_guarantee``, each with its reason;
* ``checks``: every condition's record (``λmin(H)``, ``λmin(H_g)``, the offsets' and the start's
  smallest distances, the exponents, the gains, the leader's bounds), the estimator's record,
  Theorem 3's record (``α``, ``β``, both times, the reasons), the UAV and collision records and
  the guarantee in words, each entry whole; an entry that is none of them is refuted;
* that a certificate may be issued at all (every condition holds).

Comparison rules (:mod:`lmi_design.designs._closed_form`): ``problem``, ``assumptions``,
``gains`` and ``bounds`` exactly (as JSON, types included: a bound one ulp off is refuted);
``estimates`` and ``checks`` to 1e-9 relative, float recomputations of the same formulas.
"""

from __future__ import annotations

from lmi_design.certificate import Certificate
from lmi_design.conditions import ConditionSet
from lmi_design.designs._closed_form import sections_claims
from lmi_design.designs._formation_conditions import analyse
from lmi_design.designs._formation_report import certificate_sections
from lmi_design.designs._formation_spec import FormationUavUgvSpec
from lmi_design.registry import Rebuilt

__all__ = ["rebuild"]


def rebuild(certificate: Certificate) -> Rebuilt:
    """Recompute every section of ``certificate`` from its problem (module docstring).

    Examples
    --------
    >>> from lmi_design.designs.formation_uav_ugv import design
    >>> cert = design(FormationUavUgvSpec())
    >>> claims = rebuild(cert).claims
    >>> all(c.holds for c in claims), {"problem", "estimates.ugv_formation_time", "checks.theorem3.t_max_unproved"} <= {
    ...     c.name for c in claims}
    (True, True)
    """
    analysis = analyse(FormationUavUgvSpec.from_dict(certificate.problem))
    claims = sections_claims(certificate, certificate_sections(analysis), analysis.conditions,
                             hypotheses="every hypothesis li2025 states",
                             gains="problem.uav and problem.ugv, with mu1 = m1/n1, mu2 = m2/n2 and h_a, h_b of (41)",
                             bounds="pi m/(2 sqrt(C D)) of problem.uav, rounded up to 6 significant digits; T_s "
                                    "their maximum")
    return Rebuilt(ConditionSet((), ()), {}, tuple(claims))
