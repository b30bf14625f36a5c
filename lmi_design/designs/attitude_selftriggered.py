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
``trigger_interval_max = (g + ḡ)/Ϝ`` (rounded up); ``t_max``, ``constraints_from`` and
``trigger_interval_min`` are ``null``.  Lemma 1's ``t_max`` (27 078 s for §4) is kept in the check
``lemma1.t_max_unproved`` with ``"proved": false`` and the four reasons it is not a bound for this
controller (docs/certificate.md).
"""

from __future__ import annotations

from dataclasses import dataclass

from lmi_design.certificate import Certificate
from lmi_design.designs._closed_form import NotCertifiedError, Verdicts, certify
from lmi_design.designs._attitude_conditions import (
    UNPROVED_REASONS,
    Condition,
    attitude_conditions,
    lemma1_record,
    stated_bounds,
    trigger_record,
)
from lmi_design.designs._attitude_report import Outcome, certificate_assumptions, certificate_checks
from lmi_design.designs._attitude_spec import AttitudeSelftriggeredSpec, AttitudeSimulation, gains_from_problem
from lmi_design.designs._attitude_verify import rebuild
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


@dataclass(frozen=True, eq=False)
class AttitudeAnalysis(Verdicts):
    """Everything the design computes before it writes a certificate.

    Attributes
    ----------
    spec : AttitudeSelftriggeredSpec
    conditions : tuple of Condition
        :func:`~lmi_design.designs._attitude_conditions.attitude_conditions` (every one required).
    lemma1 : dict
        Lemma 1's unproved ``t_max`` with ``Q1``, ``Q2``, their terms, ``q`` and the reasons.
    trigger : dict
        The execution interval of (36): stated upper bound, lower bound as a formula.
    bounds : dict
        The certificate's ``bounds``.

    Examples
    --------
    >>> a = analyse(AttitudeSelftriggeredSpec())
    >>> a.status, a.bounds["trigger_interval_max"], a.bounds["t_max"], round(a.lemma1["t_max_lemma1_unproved"])
    ('certified', 0.0600001, None, 27078)
    """

    spec: AttitudeSelftriggeredSpec
    conditions: tuple[Condition, ...]
    lemma1: dict
    trigger: dict
    bounds: dict

    ALL_HOLD = "every condition of wu2025's theorem holds"



def analyse(spec: AttitudeSelftriggeredSpec) -> AttitudeAnalysis:
    """Evaluate every condition and the stated numbers (no certificate yet)."""
    if not isinstance(spec, AttitudeSelftriggeredSpec):
        raise SpecError("spec", f"expected AttitudeSelftriggeredSpec, got {type(spec).__name__}")
    problem = spec.problem
    return AttitudeAnalysis(spec, attitude_conditions(problem, spec.simulation.t_end), lemma1_record(problem),
                            trigger_record(problem), stated_bounds(problem))


def _certify(analysis: AttitudeAnalysis) -> Certificate:
    return certify(design="attitude-selftriggered", problem=analysis.spec.to_dict(), gains=gains_from_problem(analysis.spec.problem),
                   bounds=dict(analysis.bounds), assumptions=certificate_assumptions(analysis),
                   checks=certificate_checks(analysis), note="no decision variables: closed-form conditions of wu2025's theorem")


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
    >>> cert.bounds["t_max"], cert.gains["G"], len(cert.gains["iota"]), cert.verification["verdict"]
    (None, 3.0, 4, 'VERIFIED')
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
