"""Verification of a ``bipartite-switching`` certificate: :func:`rebuild` re-derives every key it holds.

From ``problem`` and the stated constants alone, the verifier runs the design's own analysis
(:func:`lmi_design.designs.bipartite_switching.analyse`, with the certificate's constants) and
recomputes every section the design writes
(:func:`~lmi_design.designs._bipartite_report.certificate_sections`); the exact conditions of
:mod:`lmi_design.designs._bipartite_conditions` prove the stated constants
(:mod:`lmi_design.designs.bipartite_switching`, "What is proved, and how").

Comparison rules:

* ``problem`` and ``assumptions``: whole, exactly, as JSON (types included);
* ``bounds.Xi0`` … ``bounds.Xi_lambda_min``: exactly one of the design's roundings of the float64
  constant (padded by 1e-9, six significant digits on the safe side, plus at most
  :data:`~lmi_design.designs._bipartite_conditions.MAX_STEPS` extra units of the last digit), and
  proved on the safe side by the exact conditions.  The float64 constant comes from LAPACK
  eigenvalues, whose last bits differ between platforms; six digits are ~10⁸ times coarser, so
  another platform finds the same rounding unless the value lies within a few ulps of a multiple of
  the sixth digit (about 1e-8 per constant), and then it is refuted, the safe side;
* the derived bounds (``Tc_min``, ``Tf_max``, the residual sets, ``eta_residual``): exactly, as
  recomputed from the stated constants in decimal arithmetic (the same digits on every platform, each
  rounded up, :func:`~lmi_design.designs._bipartite_conditions.upper_decimal`); a bound one ulp off is
  refuted;
* ``checks``: each exact condition's entry is exactly :func:`~lmi_design.verify.condition_check`
  with its proof's verdict; every other entry (``theorem1.*``, ``comparison``,
  ``constants (float64)``, ``guarantee``) is recomputed whole, floats to 1e-9 relative (float64
  eigenvalues and the same formulas; the records' rule of :mod:`lmi_design.designs._closed_form`),
  strings, verdicts and key sets exactly; an entry that is none of them is refuted;
* ``gains``, ``estimates`` and ``decision`` are empty: any key there is refuted.
"""

from __future__ import annotations

import dataclasses
import math

from lmi_design.certificate import Certificate
from lmi_design.conditions import ConditionSet
from lmi_design.designs._bipartite_conditions import STATED, exact_conditions, stated_from, steps_matching
from lmi_design.designs._bipartite_report import certificate_sections
from lmi_design.designs._bipartite_spec import BipartiteSwitchingSpec
from lmi_design.designs._closed_form import sections_claims
from lmi_design.registry import Claim, Rebuilt
from stability.errors import SpecError

__all__ = ["rebuild", "CONDITIONAL"]

#: Required conditions that do not gate the certificate: they make it conditional.
CONDITIONAL = ("eta_continuity",)


def _stated_of(certificate: Certificate) -> dict[str, float]:
    stated = {}
    for key in STATED:
        value = certificate.bounds.get(key)
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            raise SpecError(f"bounds.{key}", f"expected a finite number, got {value!r}")
        stated[key] = float(value)
    return stated


def rebuild(certificate: Certificate) -> Rebuilt:
    """Rebuild the exact conditions and recompute every section of ``certificate`` (module docstring).

    Examples
    --------
    >>> import tomllib
    >>> from lmi_design.designs.bipartite_switching import design
    >>> from lmi_design.registry import example_text
    >>> cert = design(BipartiteSwitchingSpec.from_dict(tomllib.loads(example_text("bipartite-switching"))))
    >>> claims = rebuild(cert).claims
    >>> all(c.holds for c in claims), {"problem", "bounds.Xi0", "bounds.Tf_max", "checks.guarantee"} <= {
    ...     c.name for c in claims}
    (True, True)
    """
    from lmi_design.designs.bipartite_switching import analyse  # the design imports this module

    spec = BipartiteSwitchingSpec.from_dict(certificate.problem)
    stated = _stated_of(certificate)
    conditions = exact_conditions(spec, stated)
    analysis = analyse(spec, stated=stated)
    if analysis.exact_constants is None:
        return Rebuilt(ConditionSet((), conditions), {}, (
            Claim("certified", "constants stated", "Ξσ not positive definite", False,
                  "the constants are undefined for these parameters: " + analysis.message()),))
    sections = certificate_sections(analysis, conditions)
    # The stated constants are the design's rounding of the float64 ones, not what is stored: the
    # number of extra steps is the one that reproduces the stored value, if any.
    rounded = stated_from(analysis.exact_constants, steps_matching(analysis.exact_constants, certificate.bounds),
                          switches=len(spec.topologies.names) > 1)
    sections = dataclasses.replace(sections, bounds={**sections.bounds, **rounded})
    gating = [c for c in analysis.conditions if c.required and c.name not in CONDITIONAL]
    claims = sections_claims(
        certificate, sections, gating,
        hypotheses="every required Theorem 1 condition but eta_continuity (which makes it conditional)",
        gains="no gains: the design states constants and bounds only",
        bounds="Xi0 … Xi_lambda_min: the design's safe-side rounding of the float64 constants, proved by the exact "
               "conditions; the others: recomputed exactly from the stated constants and problem.parameters")
    claims.append(Claim("bounds defined", "Tf_max stated", analysis.bounds["Tf_max"], analysis.settling is not None,
                        "T_c > Tc_min: the settling bound and the residual sets exist"))
    return Rebuilt(ConditionSet((), conditions), {}, tuple(claims))
