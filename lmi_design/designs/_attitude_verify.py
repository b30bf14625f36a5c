""":func:`rebuild` of an ``attitude-selftriggered`` certificate: every key it holds, from ``problem`` alone.

There are no matrix conditions (the ``ConditionSet`` is empty) and no decision variables.  From
``problem`` (:class:`~lmi_design.designs._attitude_spec.AttitudeSelftriggeredSpec`) the verifier
runs the design's own analysis (:func:`~lmi_design.designs._attitude_conditions.analyse`) and
recomputes every section the design writes
(:func:`~lmi_design.designs._attitude_report.certificate_sections`):

* ``problem`` and ``assumptions``, whole: the stored problem is the spec's ``to_dict()``, the
  assumptions are those the design states for it;
* ``gains``: every field of the problem's gains and the derived ``ı`` per state;
* ``bounds``: ``trigger_interval_max``, the exact value of ``(g + ḡ)/Ϝ`` rounded up;
* ``estimates`` (not guarantees): Lemma 1's ``t_max``, ``trigger_interval_min`` (no value) and
  ``constraints_from`` (the theorem's ``T*``), each with its reason;
* ``checks``: every condition's record (``σmin(L + B)``, the leader's margin, the exponents,
  ``max ı/limit`` …), Lemma 1's record (``Q1``, ``Q2``, their terms, the reasons), the execution
  interval and the guarantee in words, each entry whole; an entry that is none of them is refuted;
* that a certificate may be issued at all (every condition holds).

Comparison rules (:mod:`lmi_design.designs._closed_form`): ``problem``, ``assumptions``,
``gains`` and ``bounds`` exactly (as JSON, types included: a bound one ulp off is refuted);
``estimates`` and ``checks`` to 1e-9 relative, float recomputations of the same formulas.
"""

from __future__ import annotations

from lmi_design.certificate import Certificate
from lmi_design.conditions import ConditionSet
from lmi_design.designs._attitude_conditions import analyse
from lmi_design.designs._attitude_report import certificate_sections
from lmi_design.designs._attitude_spec import AttitudeSelftriggeredSpec
from lmi_design.designs._closed_form import sections_claims
from lmi_design.registry import Rebuilt

__all__ = ["rebuild"]


def rebuild(certificate: Certificate) -> Rebuilt:
    """Recompute every section of ``certificate`` from its problem (module docstring).

    Examples
    --------
    >>> from lmi_design.designs.attitude_selftriggered import design
    >>> cert = design(AttitudeSelftriggeredSpec())
    >>> claims = rebuild(cert).claims
    >>> all(c.holds for c in claims), {"problem", "estimates.t_max", "checks.lemma1.t_max_unproved"} <= {
    ...     c.name for c in claims}
    (True, True)
    """
    analysis = analyse(AttitudeSelftriggeredSpec.from_dict(certificate.problem))
    claims = sections_claims(certificate, certificate_sections(analysis), analysis.conditions,
                             hypotheses="every hypothesis of wu2025's theorem",
                             gains="problem.gains, and ı = iota_fraction × the limit (11) per state",
                             bounds="(g + g_bar)/Fv of problem.gains, exactly, rounded up to 6 significant digits")
    return Rebuilt(ConditionSet((), ()), {}, tuple(claims))
