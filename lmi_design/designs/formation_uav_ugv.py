"""Design ``formation-uav-ugv``: fixed-time UAV–UGV formation with a distributed estimator, collision
avoidance, input saturation, actuator attacks and disturbances (li2025), closed form.

li2025 (Y. Li et al., Entropy 2025, 27, 538) has six UAVs (unicycles) estimate a virtual leader with a
fixed-time sliding-mode estimator and track it in formation, while three UGVs (double integrators
under saturation, attacks and disturbances) keep a triangle around it with a repulsive potential
in their sliding manifold.  Nothing is synthesised: the problem
(:class:`~stability.li2025_problem.LiProblem`) carries every gain.  This design checks the
hypotheses the paper states, each with its value and verdict, and states what follows from them —
only the estimator's settling times.

The four pieces of the pattern: :class:`FormationUavUgvSpec`
(:mod:`lmi_design.designs._formation_spec`), :func:`design`, :func:`rebuild`
(:mod:`lmi_design.designs._formation_verify`) and the scenario ``sims.li2025_certificate``.  The
conditions and numbers are :mod:`lmi_design.designs._formation_conditions` (the formulas in
:mod:`stability.li2025_bounds`); the certificate's records and the CLI's report
:mod:`lmi_design.designs._formation_report`.

**What is certified.**  A certificate is issued when every condition holds.  ``bounds`` states the
estimator's ``estimator_time_x``, ``_y``, ``_theta`` (``π m/(2√(C D))``, rounded up) and
``estimator_time = T_s``, their maximum (3.1416 s for §5.1), resting on li2025's Lemma 1, which
it cites (an assumption says so).  ``estimates`` holds what is *not* a guarantee, each with its
reason: ``uav_tracking_time`` (no value: Theorem 2 is asymptotic), ``ugv_formation_time``
(Theorem 3's time, 14.344 s for §5.1 with our ϖ; 7.172 s by the printed formula; its proof
fails, docs/certificate.md) and ``min_distance_guarantee`` (li2025's ``R_in``, unproved).  The
certificate is closed: ``verify`` re-derives every key (:mod:`~lmi_design.designs._formation_verify`).
"""

from __future__ import annotations

from lmi_design.certificate import Certificate
from lmi_design.designs._closed_form import NotCertifiedError, certify
from lmi_design.designs._formation_conditions import (
    UNPROVED_REASONS,
    Condition,
    FormationAnalysis,
    analyse,
)
from lmi_design.designs._formation_report import Outcome, certificate_sections
from lmi_design.designs._formation_spec import FormationSimulation, FormationUavUgvSpec, gains_from_problem
from lmi_design.designs._formation_verify import rebuild
from lmi_design.registry import DesignEntry
from stability.errors import SpecError

__all__ = [
    "FormationUavUgvSpec",
    "FormationSimulation",
    "FormationAnalysis",
    "Condition",
    "NotCertifiedError",
    "Outcome",
    "UNPROVED_REASONS",
    "analyse",
    "design",
    "run",
    "rebuild",
    "gains_from_problem",
    "DESIGN",
]


def _certify(analysis: FormationAnalysis) -> Certificate:
    return certify(design="formation-uav-ugv", sections=certificate_sections(analysis),
                   note="no decision variables: closed-form conditions of li2025")


def design(spec: FormationUavUgvSpec, *, solver: str | None = None) -> Certificate:
    """Check li2025's conditions and return a verified certificate.

    ``solver`` is accepted for the registry's signature and must be ``None`` (nothing is solved).

    Raises
    ------
    NotCertifiedError
        A condition fails (``condition assumption4_offsets fails: …``); ``.analysis`` holds every verdict.

    Examples
    --------
    >>> cert = design(FormationUavUgvSpec())
    >>> cert.bounds["estimator_time"], cert.gains["ugv"]["K1"], cert.verification["verdict"]
    (3.1416, 8.0, 'VERIFIED')
    """
    if solver is not None:
        raise SpecError("--solver", "formation-uav-ugv solves nothing (closed-form conditions)")
    analysis = analyse(spec)
    if not analysis.certified:
        raise NotCertifiedError(analysis)
    return _certify(analysis)


def run(spec: FormationUavUgvSpec) -> Outcome:
    """The CLI's run: the analysis and, when certified, the verified certificate."""
    analysis = analyse(spec)
    return Outcome(analysis, _certify(analysis) if analysis.certified else None)


DESIGN = DesignEntry(
    name="formation-uav-ugv",
    summary="fixed-time UAV-UGV formation: estimator, collision avoidance, saturation, attacks (li2025), closed form",
    spec_type=FormationUavUgvSpec,
    design=design,
    rebuild=rebuild,
    example="formation_uav_ugv.toml",
    scenario="sims.li2025_certificate",
    examples={"circle": "formation_uav_ugv.toml", "straight-line": "formation_uav_ugv_straight_line.toml",
              "table1-order": "formation_uav_ugv_table1_order.toml"},
)
