"""Design ``attitude-selftriggered``: fuzzy adaptive fixed-time bipartite consensus of quadrotor attitudes
with deferred full-state constraints and self-triggered inputs (wu2025), closed form.

wu2025 (C. Wu et al., Drones 2025, 9, 591) makes ``N`` quadrotors' attitudes follow a leader's, or
its mirror image (two antagonistic factions), while every angle and rate enters moving bounds by
``T*``, through IT2 fuzzy adaptive backstepping with a self-triggered, saturated input.  Nothing is
synthesised: the problem (:class:`~stability.wu2025_problem.AttitudeProblem`) carries every gain.
This design checks the theorem's hypotheses, each with its value and verdict, and states what
follows from them — only the self-triggered interval's upper bound.

The four pieces of the pattern: :class:`AttitudeSelftriggeredSpec`
(:mod:`lmi_design.designs._attitude_spec`), :func:`design`, :func:`rebuild`
(:mod:`lmi_design.designs._attitude_verify`) and the scenario ``sims.wu2025_certificate``.  The
conditions and numbers are :mod:`lmi_design.designs._attitude_conditions`; the certificate's records
and the CLI's report :mod:`lmi_design.designs._attitude_report`.

**What is certified.**  A certificate is issued when every condition holds.  ``bounds`` states
the one proved number, ``trigger_interval_max = (g + ḡ)/Ϝ`` (rounded up).  ``estimates`` holds
what is *not* a guarantee, each with its reason: Lemma 1's ``t_max`` (27 078 s for §4; its proof
fails for this controller, four reasons, docs/certificate.md), ``trigger_interval_min`` (no
value: it needs ``sup|ϵ̇*|``) and ``constraints_from`` (the theorem's ``T*``, resting on the same
steps).  The certificate is closed: ``verify`` re-derives every key (:mod:`~lmi_design.designs._attitude_verify`).
"""

from __future__ import annotations

from lmi_design.certificate import Certificate
from lmi_design.designs._attitude_conditions import (
    UNPROVED_REASONS,
    AttitudeAnalysis,
    Condition,
    analyse,
)
from lmi_design.designs._attitude_report import Outcome, certificate_sections
from lmi_design.designs._attitude_spec import AttitudeSelftriggeredSpec, AttitudeSimulation, gains_from_problem
from lmi_design.designs._attitude_verify import rebuild
from lmi_design.designs._closed_form import NotCertifiedError, certify
from lmi_design.registry import DesignEntry
from stability.errors import SpecError

__all__ = [
    "AttitudeSelftriggeredSpec",
    "AttitudeSimulation",
    "AttitudeAnalysis",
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


def _certify(analysis: AttitudeAnalysis) -> Certificate:
    return certify(design="attitude-selftriggered", sections=certificate_sections(analysis),
                   note="no decision variables: closed-form conditions of wu2025's theorem")


def design(spec: AttitudeSelftriggeredSpec, *, solver: str | None = None) -> Certificate:
    """Check wu2025's conditions and return a verified certificate.

    ``solver`` is accepted for the registry's signature and must be ``None`` (nothing is solved).

    Raises
    ------
    NotCertifiedError
        A condition fails (``condition assumption2_leader fails: …``); ``.analysis`` holds every verdict.

    Examples
    --------
    >>> cert = design(AttitudeSelftriggeredSpec())
    >>> cert.bounds, cert.gains["G"], round(cert.estimates["t_max"]["value"]), cert.verification["verdict"]
    ({'trigger_interval_max': 0.0600001}, 3.0, 27078, 'VERIFIED')
    """
    if solver is not None:
        raise SpecError("--solver", "attitude-selftriggered solves nothing (closed-form conditions)")
    analysis = analyse(spec)
    if not analysis.certified:
        raise NotCertifiedError(analysis)
    return _certify(analysis)


def run(spec: AttitudeSelftriggeredSpec) -> Outcome:
    """The CLI's run: the analysis and, when certified, the verified certificate."""
    analysis = analyse(spec)
    return Outcome(analysis, _certify(analysis) if analysis.certified else None)


DESIGN = DesignEntry(
    name="attitude-selftriggered",
    summary="fixed-time bipartite attitude consensus, deferred constraints, self-triggered input (wu2025), closed form",
    spec_type=AttitudeSelftriggeredSpec,
    design=design,
    rebuild=rebuild,
    example="attitude_selftriggered.toml",
    scenario="sims.wu2025_certificate",
)
