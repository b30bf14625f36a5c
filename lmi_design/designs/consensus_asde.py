"""Design ``consensus-asde``: fixed-time consensus tracking with ASDE (xiong2025 Theorems 1–3), closed form.

xiong2025 (G. Xiong et al., Electronics 2025, 14, 1503) makes third-order strict-feedback followers
(§4: a single-link arm driven by a DC motor) track a leader through a distributed fixed-time
observer (DFTO, Theorem 1), a fixed-time disturbance observer (FTDO, Theorem 2) and the adaptive
selective disturbance elimination backstepping controller (ASDE, Theorem 3).  This design takes the
scenario, the arm, the parameters and the graph and returns a certificate of the gains, every
condition of the three theorems with its verdict, and the bounds that are proved.

The four pieces of the pattern: :class:`ConsensusAsdeSpec` (module
:mod:`lmi_design.designs._consensus_spec`), :func:`design`, :func:`rebuild`
(:mod:`lmi_design.designs._consensus_verify`) and the scenario :mod:`sims.xiong2025_certificate`
(``design-gains simulate``).  The certificate's records and the CLI's report are
:mod:`lmi_design.designs._consensus_report`.

**The gains.**  With ``observer_gains = "theorem1"`` (default) the DFTO's ``c_n`` and ``γ_k`` are
raised, where needed, to ``margin`` × Theorem 1's minimum for the leader bounds of the arm
(:func:`stability.xiong2025_conditions.theorem1_observer_gains`): the paper's ``c_3 = 10`` cannot
dominate ``g_03·u_0 ≈ 1.2e3`` of our arm (docs/reconstruction/xiong2025.md, "DFTO").  With
``"as-given"`` the parameters are certified unchanged — and the paper's are refused.  Both
conditions the raised gains serve are lower bounds (``c_n ≥ ḡ_0n ū_0``, ``γ_k λmin(L + B) ≥
need_k``), so up is their safe side: ``γ_k = margin·need_k/λ`` divides by the *stated*
``bounds.lambda_min`` (the ``eigvalsh`` value less ``1e-9·λmax``, rounded down to six digits), which
rounds ``γ_k`` up and makes it IEEE arithmetic of stated numbers — the same float on every platform,
whatever its LAPACK (:meth:`~lmi_design.designs._consensus_spec.ConsensusAsdeSpec.designed_parameters`).
``c_n = margin·ḡ_0n ū_0`` uses no LAPACK or libm.

**What is certified.**  A certificate is issued only if every required condition holds
(``observer_mu_stated``, the printed ``μ ∈ (0, 1]`` that the paper's own ``μ = 2`` violates, and
``ftdo_small_iota`` are reported but not required).  Its ``bounds`` hold ``T_o`` (Theorem 1) and the
constants it follows from (``epsilon``, ``lambda_min``), ``epsilon`` and ``T_o`` evaluated at the
stated ``lambda_min`` — a lower bound of ``λmin(L + B)``, and ``ε`` increases with ``λ`` — so they stay
on the safe side however badly conditioned ``L + B`` is
(:func:`~lmi_design.designs._consensus_verify.stated_bounds`); ``T_o`` rests on Theorem 1 as xiong2025
cites it from its ref. [38], which the toolbox does not re-derive (the assumption "T_o rests on
Theorem 1").  Every other number is an *estimate* (``estimates``, each with its reason,
:data:`~lmi_design.designs._consensus_verify.ESTIMATE_REASONS`): Theorem 2's ``T_ob`` is not
invariant under the scaling ``Q → cQ`` of its own Lyapunov function, so it is no bound as printed,
and ``T_ic``, ``T`` contain it; Theorem 3's ``T_ic_minus_T_ob`` (and its rates ``eta``, ``zeta``) is
the time to reach a residual set that grows with ``B_j = sup|ẋ_jd|``, which may be infinite.
"""

from __future__ import annotations

from dataclasses import dataclass

from lmi_design.certificate import Certificate
from lmi_design.designs._closed_form import certify
from lmi_design.designs._consensus_report import (
    PAPER_CLAIMS,
    Outcome,
    certificate_sections,
    changed_gains,
    condition_record,
    format_value,
)
from lmi_design.designs._consensus_spec import (
    ConsensusAsdeSpec,
    ConsensusSimulation,
    gains_from_parameters,
    parameters_from_gains,
)
from lmi_design.designs._consensus_verify import BOUND_KEYS, ESTIMATE_REASONS, rebuild, stated_numbers
from lmi_design.registry import DesignEntry
from stability.errors import InfeasibleError, SpecError
from stability.kang2025_theorem import ConditionCheck
from stability.xiong2025_conditions import check_xiong2025_conditions
from stability.xiong2025_example import LeaderBounds, Xiong2025Parameters

__all__ = [
    "ConsensusAsdeSpec",
    "ConsensusSimulation",
    "ConsensusAnalysis",
    "NotCertifiedError",
    "Outcome",
    "PAPER_CLAIMS",
    "analyse",
    "design",
    "run",
    "rebuild",
    "parameters_from_gains",
    "gains_from_parameters",
    "changed_gains",
    "condition_record",
    "DESIGN",
]


@dataclass(frozen=True, eq=False)
class ConsensusAnalysis:
    """Everything the design computes before it writes a certificate.

    Attributes
    ----------
    spec : ConsensusAsdeSpec
    given, designed : Xiong2025Parameters
        The spec's parameters and the ones certified (equal for ``observer_gains = "as-given"``).
    leader : LeaderBounds
        :func:`stability.xiong2025_leader.leader_bounds` of the arm and scenario.
    g_bar : tuple of float
        ``(1, 1/D)`` of Theorem 3's σ.
    conditions, given_conditions : tuple of ConditionCheck
        :func:`~stability.xiong2025_conditions.check_xiong2025_conditions` for ``designed`` and ``given``.
    bounds : dict
        The certificate's ``bounds``: ``T_o``, ``epsilon``, ``lambda_min`` (every value ``None`` when
        the bounds of Theorems 1-3 are undefined).
    estimates : dict
        The certificate's ``estimates``: ``{name: {"value", "reason"}}`` (values ``None`` when undefined).
    formula : dict or None
        Theorem 2's unproved ``T_ob``, ``T_ic``, ``T`` with ``Q = I``.
    bounds_error : str or None
        Why the bounds are undefined (e.g. ``A1`` not Hurwitz).

    Examples
    --------
    >>> a = analyse(ConsensusAsdeSpec.from_dict({}))
    >>> a.status, round(a.designed.c_n, 2), a.bounds["T_o"], round(a.estimates["T_ob"]["value"], 1)
    ('certified', 1346.57, 18.7754, 9928.5)
    >>> a = analyse(ConsensusAsdeSpec.from_dict({"observer_gains": "as-given"}))
    >>> a.status, [c.name for c in a.gating_failures]
    ('not-certified', ['observer_c_n', 'observer_gamma_2', 'observer_gamma_3'])
    """

    spec: ConsensusAsdeSpec
    given: Xiong2025Parameters
    designed: Xiong2025Parameters
    leader: LeaderBounds
    g_bar: tuple[float, ...]
    conditions: tuple[ConditionCheck, ...]
    given_conditions: tuple[ConditionCheck, ...]
    bounds: dict
    estimates: dict
    formula: dict | None
    bounds_error: str | None = None

    @property
    def gating_failures(self) -> tuple[ConditionCheck, ...]:
        """Required conditions that fail at the designed gains (each refuses the certificate)."""
        return tuple(c for c in self.conditions if c.required and not c.holds)

    @property
    def certified(self) -> bool:
        """Whether a certificate can be issued: no gating failure and the bounds defined."""
        return not self.gating_failures and self.formula is not None

    @property
    def status(self) -> str:
        """``certified`` or ``not-certified``."""
        return "certified" if self.certified else "not-certified"

    def message(self) -> str:
        """One sentence: why not certified (each failing condition with its values), or that all hold."""
        parts = [f"condition {c.name} fails: {c.expression} ("
                 + ", ".join(f"{k} = {format_value(float(v))}" for k, v in c.values.items()) + ")"
                 for c in self.gating_failures]
        if not parts and self.bounds_error is not None:
            parts.append(f"the bounds are undefined: {self.bounds_error}")
        return "; ".join(parts) or "every required condition of Theorems 1-3 holds"


def analyse(spec: ConsensusAsdeSpec) -> ConsensusAnalysis:
    """Design the gains, evaluate every condition and state the bounds (no certificate yet)."""
    if not isinstance(spec, ConsensusAsdeSpec):
        raise SpecError("spec", f"expected ConsensusAsdeSpec, got {type(spec).__name__}")
    leader = spec.leader_bounds()
    given = spec.parameters
    designed = spec.designed_parameters(leader)
    check = lambda p: check_xiong2025_conditions(spec.network, p, leader=leader, g_bar=spec.g_bar)  # noqa: E731
    conditions = check(designed)
    given_conditions = conditions if designed == given else check(given)
    try:
        bounds, estimates, formula = stated_numbers(spec.network, designed)
        error = None
    except SpecError as exc:
        bounds = {key: None for key in BOUND_KEYS}
        estimates = {key: {"value": None, "reason": reason} for key, reason in ESTIMATE_REASONS.items()}
        formula, error = None, str(exc)
    return ConsensusAnalysis(spec, given, designed, leader, spec.g_bar, conditions, given_conditions, bounds,
                             estimates, formula, error)


class NotCertifiedError(InfeasibleError):
    """A required condition of Theorems 1–3 fails; the message names each with its values.

    ``analysis`` holds every verdict.
    """

    def __init__(self, analysis: ConsensusAnalysis) -> None:
        self.analysis = analysis
        super().__init__(analysis.message())


def _certify(analysis: ConsensusAnalysis) -> Certificate:
    return certify(design="consensus-asde", sections=certificate_sections(analysis),
                   note="no decision variables: closed-form conditions and bounds of xiong2025 Theorems 1-3")


def design(spec: ConsensusAsdeSpec, *, solver: str | None = None) -> Certificate:
    """Design the observer gains, check Theorems 1–3 and return a verified certificate.

    ``solver`` is accepted for the registry's signature and must be ``None`` (nothing is solved).

    Raises
    ------
    NotCertifiedError
        A required condition fails (``condition observer_c_n fails: …``) or the bounds are undefined;
        ``.analysis`` holds every verdict.

    Examples
    --------
    >>> cert = design(ConsensusAsdeSpec.from_dict({"scenario": 2}))
    >>> cert.bounds["T_o"], "T" in cert.bounds, cert.gains["compensation"], cert.verification["verdict"]
    (18.7754, False, 'asde', 'VERIFIED')
    """
    if solver is not None:
        raise SpecError("--solver", "consensus-asde solves nothing (closed-form conditions)")
    analysis = analyse(spec)
    if not analysis.certified:
        raise NotCertifiedError(analysis)
    return _certify(analysis)


def run(spec: ConsensusAsdeSpec) -> Outcome:
    """The CLI's run: the analysis and, when certified, the verified certificate."""
    analysis = analyse(spec)
    return Outcome(analysis, _certify(analysis) if analysis.certified else None)


DESIGN = DesignEntry(
    name="consensus-asde",
    summary="fixed-time consensus tracking with DFTO, FTDO and ASDE backstepping (xiong2025), closed form",
    spec_type=ConsensusAsdeSpec,
    design=design,
    rebuild=rebuild,
    example="consensus_asde_1a.toml",
    scenario="sims.xiong2025_certificate",
    examples={"1a": "consensus_asde_1a.toml", "1b": "consensus_asde_1b.toml", "2a": "consensus_asde_2a.toml",
              "2b": "consensus_asde_2b.toml"},
)
