"""Design ``bipartite-switching``: dwell time and fixed-time bound of kang2025 Theorem 1, proved exactly.

kang2025 (Kang et al., Drones 2025, 9, 725) steers second-order followers into the leaders' convex
hull (faction C(1)) or its mirror image (faction C(2)) while a signed, structurally balanced graph
switches among topologies with a dwell time ``T_c``.  This design takes the topologies and the
controller parameters and returns a certificate of the constants ``Ξ0 … Ξ3``, the minimum dwell
time ``T_c,min``, the settling bound ``T_f,max`` of Lemma 6 and the residual set, with every
condition of Theorem 1 (as reconstructed in docs/reconstruction/kang2025.md) and its verdict.

The four pieces of the pattern: :class:`BipartiteSwitchingSpec`, :func:`design`, :func:`rebuild`
(no simulation scenario is registered yet: ``sims.bipartite_switching`` has no
``simulate_certificate``).

**What is proved, and how.**  No solver is involved.  The constants are computed in float64 by
:mod:`stability.kang2025_xi`, then *stated* rounded to six significant digits in the safe
direction — ``Ξ0``, ``Ξ3`` up, ``Ξ1``, ``Ξ2`` and ``Ξ_λ = min_σ λmin(Ξσ)`` down — after a relative
pad of 1e-9, so that each stated value is strictly on the safe side of the exact one.  Each is then
proved by exact constant matrix conditions (no decision variables; every Laplacian weight and
parameter read as the decimal it prints as, ``1.8 = 9/5``, the matrices built in
:class:`~fractions.Fraction` arithmetic):

* ``Ξ0·Ξi − Ξj ≻ 0`` for all ordered pairs ``i ≠ j``  (``λmax(Ξi⁻¹Ξj) < Ξ0``);
* per σ: ``Ξσ ≻ 0``, ``Ξσ − Ξ_λ·I ≻ 0``, ``Ξ̆σ − Ξ1·Ξσ ≻ 0``, ``Ξ̄σ − Ξ2·Ξσ ≻ 0``,
  ``Ξ3·Ξσ − Ξ̂σ ≻ 0``.

The verifier proves strict definiteness only, which is why the pad is needed; a strict bound is
also a non-strict one.  ``rebuild`` returns these conditions and recomputes, from the stated
constants and ``problem`` alone, ``Tc_min = ln Ξ0 / d1`` (``d1 = min(Ξ1, ρ)``, ``= ln Ξ0/Ξ1`` when
``ρ ≥ Ξ1``), ``Tf_max`` (:func:`stability.settling.switched_fixed_time_bound` with ``d1 … d4`` of
the comparison inequality (62) as corrected in docs/derivations/bipartite_switching.md (S6)), the
residual sets and every Theorem 1 verdict.  Any safe-side constants give a valid comparison
inequality, so these numbers are proved consequences of the stated constants.

**What is not proved** (stated in the certificate's ``assumptions``): the jump bound
``V(t_s) ≤ Ξ0 V(t_s⁻)`` (63) assumes that the error η is continuous at a switch, which holds only
if the hull weights ``W̄σ`` are the same in every topology (condition ``eta_continuity``); when
they differ (as in the kang2025 example) the certificate is *conditional*: its ``Tf_max`` bounds
every ``V`` that obeys (62)–(63), but (63) itself is not proved for the closed loop.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass, field
from decimal import ROUND_CEILING, ROUND_FLOOR, Decimal
from fractions import Fraction
from pathlib import Path
from typing import Any, Mapping

import numpy as np

from lmi_design._exact import rational_identity, rational_matmul, rational_zeros
from lmi_design.certificate import Certificate, toolbox_version
from lmi_design.conditions import ConditionSet, MatrixCondition, Term
from lmi_design.registry import Claim, DesignEntry, Rebuilt
from stability.errors import GraphError, InfeasibleError, SpecError
from stability.kang2025_theorem import (
    BipartiteControlParameters,
    ComparisonInequality,
    ConditionCheck,
    Theorem1Result,
    check_theorem1,
)
from stability.kang2025_xi import xi_matrices
from stability.settling import SwitchedSettlingTime, kang2025_coefficients, switched_fixed_time_bound
from stability.settling import switched_fixed_time_curve
from stability.switching_topologies import KANG2025_TOPOLOGIES, SwitchingTopologies, load_topologies

__all__ = [
    "BipartiteSwitchingSpec",
    "Analysis",
    "Outcome",
    "NotCertifiedError",
    "PAPER_VALUES",
    "analyse",
    "design",
    "run",
    "rebuild",
    "spec_from_config",
    "exact_conditions",
    "comparison_from_constants",
    "stated_conditions",
    "derived_bounds",
    "condition_record",
    "paper_comparison",
    "DESIGN",
]

#: What kang2025 §4 prints for its own (unpublished) topologies of Figure 2.
PAPER_VALUES: Mapping[str, float] = {"Xi0": 6.16, "Xi1": 0.48, "Xi2": 1.824, "Xi3": 5.8, "Tc_min": 3.76}

#: Significant digits of the stated constants, and the relative pad that keeps them strictly safe.
DIGITS = 6
_PAD = 1e-9
#: Stated constants, with the direction in which each is safe (True: an upper bound).
_STATED = {"Xi0": True, "Xi1": False, "Xi2": False, "Xi3": True, "Xi_lambda_min": False}
_BOUND_KEYS = ("Xi0", "Xi1", "Xi2", "Xi3", "Xi_lambda_min", "Tc_min", "Tf_max", "V_residual",
               "V_residual_before_switch", "eta_residual")
#: Required conditions that do not gate the certificate: they make it conditional (see module doc).
_CONDITIONAL = ("eta_continuity",)
_TOL_FLOAT = 1e-4  # stated constant vs. its float recomputation (the exact proof decides the side)
_TOL_DERIVED = 1e-12  # derived numbers recomputed by the same formulas


# ---------------------------------------------------------------------------
# Spec
# ---------------------------------------------------------------------------

def _prefixed(exc: SpecError, prefix: str) -> SpecError:
    message = str(exc)[len(exc.field) + 2:]
    return SpecError(f"{prefix}.{exc.field}", message)


@dataclass(frozen=True, eq=False)
class BipartiteSwitchingSpec:
    """Spec of the ``bipartite-switching`` design.

    Config (docs/configs.md): ``topologies`` — the string ``"kang2025"`` (the embedded example,
    :data:`stability.switching_topologies.KANG2025_TOPOLOGIES`) or a table with ``followers``,
    ``leaders`` and ``[[topologies.topology]]`` tables of ``edges`` (the form
    :func:`~stability.switching_topologies.load_topologies` reads); ``parameters`` — every field
    of :class:`~stability.kang2025_theorem.BipartiteControlParameters` (``dwell_time`` is ``T_c``).

    Examples
    --------
    >>> from lmi_design.registry import example_text
    >>> config = tomllib.loads(example_text("bipartite-switching"))
    >>> spec = BipartiteSwitchingSpec.from_dict(config)
    >>> spec.topologies.names, spec.parameters.dwell_time
    (('sigma1', 'sigma2'), 6.0)
    >>> BipartiteSwitchingSpec.from_dict({**config, "colour": 1})
    Traceback (most recent call last):
    ...
    stability.errors.SpecError: colour: unknown key; expected one of parameters, topologies
    """

    topologies: SwitchingTopologies
    parameters: BipartiteControlParameters

    @classmethod
    def from_dict(cls, config: Mapping[str, Any]) -> "BipartiteSwitchingSpec":
        """Build from a config mapping (a TOML file's tables); errors name the field.

        Raises
        ------
        SpecError
            Unknown or missing key, value out of range (``parameters.a``, ``parameters.chi`` …),
            malformed topology (``topologies.topology[0].edges[3]`` …).
        GraphError
            A topology that is not structurally balanced (the negative cycle is named), has
            directed follower links, a follower no leader reaches, or another bipartition.
        """
        if not isinstance(config, Mapping):
            raise SpecError("config", f"expected a table, got {type(config).__name__}")
        allowed = ("parameters", "topologies")
        unknown = sorted(set(config) - set(allowed))
        if unknown:
            raise SpecError(unknown[0], f"unknown key; expected one of {', '.join(allowed)}")
        for key in allowed:
            if key not in config:
                raise SpecError(key, "missing" + (" (a table, or \"kang2025\")" if key == "topologies" else " table"))
        source = config["topologies"]
        if isinstance(source, str):
            if source != "kang2025":
                raise SpecError("topologies", f"expected \"kang2025\" or a table, got {source!r}")
            source = KANG2025_TOPOLOGIES
        elif not isinstance(source, Mapping):
            raise SpecError("topologies", f"expected \"kang2025\" or a table, got {type(source).__name__}")
        try:
            topologies = load_topologies(source)
        except SpecError as exc:
            raise _prefixed(exc, "topologies") from None
        except GraphError as exc:
            raise GraphError(f"topologies: {exc}") from None
        parameters = config["parameters"]
        try:
            params = BipartiteControlParameters.from_dict(parameters)
        except SpecError as exc:
            if exc.field == "parameters":
                raise
            raise _prefixed(exc, "parameters") from None
        return cls(topologies, params)

    def to_dict(self) -> dict:
        """The certificate's ``problem``: the topologies in full (never a name) and all parameters."""
        return {"topologies": self.topologies.to_dict(), "parameters": self.parameters.to_dict()}

    def with_dwell_time(self, dwell_time: float) -> "BipartiteSwitchingSpec":
        """The same spec with another ``T_c``."""
        try:
            params = BipartiteControlParameters.from_dict({**self.parameters.to_dict(), "dwell_time": dwell_time})
        except SpecError as exc:
            raise _prefixed(exc, "parameters") from None
        return BipartiteSwitchingSpec(self.topologies, params)

    @property
    def is_kang2025_example(self) -> bool:
        """Whether the topologies are the embedded kang2025 ones (then the paper's numbers apply)."""
        return self.topologies.to_dict() == load_topologies(KANG2025_TOPOLOGIES).to_dict()


def spec_from_config(config: Mapping[str, Any], *, topologies_text: str | None = None,
                     dwell_time: float | None = None) -> BipartiteSwitchingSpec:
    """The spec of a config with the CLI's overrides (``--topologies FILE`` text, ``--dwell-time``).

    Raises
    ------
    SpecError
        ``--topologies`` for a file that is not valid TOML; as :meth:`BipartiteSwitchingSpec.from_dict`.
    """
    config = dict(config)
    if topologies_text is not None:
        try:
            config["topologies"] = tomllib.loads(topologies_text)
        except tomllib.TOMLDecodeError as exc:
            raise SpecError("--topologies", f"invalid TOML ({exc})") from None
    if dwell_time is not None:
        parameters = config.get("parameters")
        if not isinstance(parameters, Mapping):
            raise SpecError("parameters", "missing table")
        config["parameters"] = {**parameters, "dwell_time": dwell_time}
    return BipartiteSwitchingSpec.from_dict(config)


# ---------------------------------------------------------------------------
# Exact matrices and conditions
# ---------------------------------------------------------------------------

def _decimal(x: float) -> Fraction:
    """The decimal a stored float prints as (``1.8`` → 9/5): the number the user wrote."""
    return Fraction(repr(float(x)))


def _exact_laplacian(topologies: SwitchingTopologies, k: int) -> np.ndarray:
    # kang2025 / stability.switching_topologies: L_ij = −a_ij between followers, L_ii = Σ_j |a_ij|
    # over all of follower i's neighbours, leaders included (= Network.L11, here exactly).
    net = topologies.networks[k]
    nf = net.n_followers
    a = net.adjacency
    L = rational_zeros(nf, nf)
    for i in range(nf):
        for j in range(a.shape[1]):
            if j != i and a[i, j] != 0:
                w = _decimal(a[i, j])
                L[i, i] += abs(w)
                if j < nf:
                    L[i, j] = -w
    return L


def _blocks(top_left, top_right, bottom_right) -> np.ndarray:
    n = top_left.shape[0]
    out = rational_zeros(2 * n, 2 * n)
    out[:n, :n], out[:n, n:], out[n:, :n], out[n:, n:] = top_left, top_right, top_right.T, bottom_right
    return out


def _exact_xi(L: np.ndarray, alpha: Fraction, beta: Fraction) -> dict[str, np.ndarray]:
    """``Ξσ, Ξ̆σ, Ξ̄σ, Ξ̂σ`` of kang2025 §3.3 (the blocks of :func:`stability.kang2025_xi.xi_matrices`)."""
    L2 = rational_matmul(L, L)
    zero = rational_zeros(*L.shape)
    return {
        "Xi": _blocks(2 * alpha * beta * L2, alpha * L, beta * L),
        "XiBreve": _blocks(alpha**2 * L2, zero, beta**2 * L2 - alpha * L),
        "XiBar": _blocks(L2, zero, L2),
        "XiHat": _blocks(alpha**2 * L2, alpha * beta * L2, beta**2 * L2),
    }


def _combination(name: str, parts: list[tuple[Fraction, np.ndarray]], meaning: str) -> MatrixCondition:
    """``Σ c·M ≻ 0`` for constant symmetric ``M``: each part is the term ``(c/2)·He(M·I)``."""
    size = parts[0][1].shape[0]
    identity = rational_identity(size)
    terms = tuple(Term(None, M, identity, hermitian=True, scale=c / 2) for c, M in parts)
    return MatrixCondition(name, size, terms, "positive", meaning)


def exact_conditions(spec: BipartiteSwitchingSpec, stated: Mapping[str, float]) -> tuple[MatrixCondition, ...]:
    """The exact conditions that prove the stated ``Ξ0 … Ξ3`` and ``Ξ_λ`` (module docstring).

    Parameters
    ----------
    spec : BipartiteSwitchingSpec
    stated : mapping
        ``Xi0``, ``Xi1``, ``Xi2``, ``Xi3``, ``Xi_lambda_min`` (floats, read as their decimals).
    """
    p = spec.parameters
    alpha, beta = _decimal(p.alpha), _decimal(p.beta)
    c = {key: _decimal(stated[key]) for key in _STATED}
    names = spec.topologies.names
    mats = [_exact_xi(_exact_laplacian(spec.topologies, k), alpha, beta) for k in range(len(names))]
    size = mats[0]["Xi"].shape[0]
    identity = rational_identity(size)
    out = []
    for k, (name, m) in enumerate(zip(names, mats)):
        one = Fraction(1)
        out += [
            _combination(f"Xi>0 {name}", [(one, m["Xi"])],
                         f"Ξσ ≻ 0 in topology {k + 1} ({name}): V1 is positive definite (kang2025 (33)-(35))"),
            _combination(f"Xi_lambda_min {name}", [(one, m["Xi"]), (-c["Xi_lambda_min"], identity)],
                         "Ξσ − Ξ_λ·I ≻ 0: λmin(Ξσ) > bounds.Xi_lambda_min (turns the residual set of V into "
                         "bounds.eta_residual)"),
            _combination(f"Xi1 {name}", [(one, m["XiBreve"]), (-c["Xi1"], m["Xi"])],
                         "Ξ̆σ − Ξ1·Ξσ ≻ 0: λmin(Ξσ⁻¹Ξ̆σ) > bounds.Xi1, so V̇1a ≤ −2Ξ1V1 (kang2025 (40)-(41))"),
            _combination(f"Xi2 {name}", [(one, m["XiBar"]), (-c["Xi2"], m["Xi"])],
                         "Ξ̄σ − Ξ2·Ξσ ≻ 0: λmin(Ξσ⁻¹Ξ̄σ) > bounds.Xi2 (kang2025 (47))"),
            _combination(f"Xi3 {name}", [(c["Xi3"], m["Xi"]), (-one, m["XiHat"])],
                         "Ξ3·Ξσ − Ξ̂σ ≻ 0: λmax(Ξσ⁻¹Ξ̂σ) < bounds.Xi3 (kang2025 (57))"),
        ]
    for i, (name_i, mi) in enumerate(zip(names, mats)):
        for j, (name_j, mj) in enumerate(zip(names, mats)):
            if i != j:
                out.append(_combination(
                    f"Xi0 {name_i}->{name_j}", [(c["Xi0"], mi["Xi"]), (Fraction(-1), mj["Xi"])],
                    f"Ξ0·Ξi − Ξj ≻ 0: λmax(Ξi⁻¹Ξj) < bounds.Xi0, the jump of V1 at a switch {name_i} → {name_j} "
                    "(kang2025 (63), Lemma 3)"))
    return tuple(out)


# ---------------------------------------------------------------------------
# Stated constants and what follows from them
# ---------------------------------------------------------------------------

def _directed(value: float, up: bool, *, digits: int = DIGITS, steps: int = 0) -> float:
    """``value`` padded by ``_PAD`` and rounded to ``digits`` significant digits, up or down, then
    moved ``steps`` more units of the last digit in the same direction.

    Examples
    --------
    >>> _directed(10.167251835154635, True), _directed(0.39388356462781515, False)
    (10.1673, 0.393883)
    >>> _directed(2.0, True), _directed(2.0, False), _directed(2.0, False, steps=1)
    (2.00001, 1.99999, 1.99998)
    """
    padded = value + (_PAD * abs(value) if up else -_PAD * abs(value))
    if padded == 0:
        padded = 1e-300 if up else -1e-300
    d = Decimal(repr(padded))
    quantum = Decimal(1).scaleb(d.adjusted() - (digits - 1))
    rounded = d.quantize(quantum, rounding=ROUND_CEILING if up else ROUND_FLOOR)
    rounded += (quantum if up else -quantum) * steps
    return float(rounded)


def _float_constants(result: Theorem1Result, topologies: SwitchingTopologies) -> dict[str, float]:
    """The float64 constants of ``result`` and ``min_σ λmin(Ξσ)``."""
    c, p = result.constants, result.parameters
    lam = min(float(np.linalg.eigvalsh(xi_matrices(L, p.alpha, p.beta).xi)[0]) for L in topologies.laplacians)
    return {"Xi0": c.xi0, "Xi1": c.xi1, "Xi2": c.xi2, "Xi3": c.xi3, "Xi_lambda_min": lam}


def comparison_from_constants(p: BipartiteControlParameters, n_followers: int, *, Xi0: float, Xi1: float,
                              Xi2: float, Xi3: float) -> ComparisonInequality:
    """``V̇ ≤ −d1V − d2V^a − d3V^b + d4``, ``V(t_s) ≤ Ξ0V(t_s⁻)`` from given constants (derivation (S6)).

    The formulas of :func:`stability.kang2025_theorem.check_theorem1` (which computes its own
    constants): ``d1 = min(Ξ1, ρ)``, ``d2 = min(κa(2Ξ2)^a, κ5(2ν)^a)``,
    ``d3 = 2^(1−b) N^(1−b) min(2κbΞ2^b, κ6(2ν)^b)``,
    ``d4 = 2^a κ5 N θmax^(2a) + 2^(2b−1) κ6 N θmax^(2b) + Ξ3/(2Ξ1) N ϵmax² + ρ/(2ν) N θmax²``.
    Every ``d_k`` is monotone in the constants in the direction the stated roundings take, so safe
    constants give a valid (weaker) inequality.  Needs ``Ξ1 > 0``.
    """
    a, b, nu, rho, n = p.a, p.b, p.nu, p.rho, n_followers
    ka, kb, k5, k6, th, ep = p.kappa_a, p.kappa_b, p.kappa5, p.kappa6, p.theta_max, p.epsilon_max
    d1 = min(Xi1, rho)
    d2 = min(ka * (2 * Xi2) ** a, k5 * (2 * nu) ** a)
    d3 = 2 ** (1 - b) * n ** (1 - b) * min(2 * kb * Xi2**b, k6 * (2 * nu) ** b)
    d4 = (2**a * k5 * n * th ** (2 * a) + 2 ** (2 * b - 1) * k6 * n * th ** (2 * b)
          + Xi3 / (2 * Xi1) * n * ep**2 + rho / (2 * nu) * n * th**2)
    return ComparisonInequality(d1, d2, d3, d4, a, b, Xi0, p.dwell_time, p.chi)


def _with(check: ConditionCheck, values: Mapping[str, float], ok: bool) -> ConditionCheck:
    return ConditionCheck(check.name, check.expression, values, "holds" if ok else "fails", check.source,
                          check.stated, check.required)


def stated_conditions(result: Theorem1Result, stated: Mapping[str, float] | None) -> tuple[ConditionCheck, ...]:
    """The Theorem 1 conditions of ``result`` with the constant-dependent ones re-evaluated at the
    stated (safe-side) constants: ``xi_breve_positive`` (``Ξ1 > 0``), ``rho``, ``kappa_a``,
    ``kappa_b``, ``dwell_time``.  A ``dwell_time`` verdict "holds" is then proved.
    """
    if stated is None:
        return result.conditions
    p = result.parameters
    out = []
    for check in result.conditions:
        v = dict(check.values)
        if check.name == "xi_breve_positive":
            v["Xi1"] = stated["Xi1"]
            check = _with(check, v, stated["Xi1"] > 0)
        elif check.name == "rho":
            v["Xi1"] = stated["Xi1"]
            check = _with(check, v, p.rho >= stated["Xi1"])
        elif check.name == "kappa_a":
            lhs, rhs = p.kappa_a * stated["Xi2"] ** p.a, p.nu**p.a * p.kappa5
            check = _with(check, {"kappa_a*Xi2^a": lhs, "nu^a*kappa5": rhs, "Xi2": stated["Xi2"]}, lhs <= rhs)
        elif check.name == "kappa_b":
            lhs, rhs = 2 ** (1 - p.b) * p.kappa_b * stated["Xi2"] ** p.b, p.nu**p.b * p.kappa6
            check = _with(check, {"2^(1-b)*kappa_b*Xi2^b": lhs, "nu^b*kappa6": rhs, "Xi2": stated["Xi2"]},
                          lhs <= rhs)
        elif check.name == "dwell_time":
            d1 = min(stated["Xi1"], p.rho)
            tmin = math.log(stated["Xi0"]) / d1 if d1 > 0 else math.inf
            check = _with(check, {"T_c": p.dwell_time, "ln(Xi0)/d1": tmin, "Xi0": stated["Xi0"], "d1": d1},
                          p.dwell_time > tmin)
        out.append(check)
    return tuple(out)


def derived_bounds(spec: BipartiteSwitchingSpec, stated: Mapping[str, float]
                   ) -> tuple[dict, ComparisonInequality | None, SwitchedSettlingTime | None]:
    """``Tc_min``, ``Tf_max``, the residual sets and ``eta_residual`` from the stated constants
    (``None`` where undefined: ``Ξ1 ≤ 0``, or ``T_c ≤ Tc_min``)."""
    p = spec.parameters
    bounds: dict[str, float | None] = {key: stated[key] for key in _STATED}
    bounds.update(Tc_min=None, Tf_max=None, V_residual=None, V_residual_before_switch=None, eta_residual=None)
    if not stated["Xi1"] > 0:
        return bounds, None, None
    comparison = comparison_from_constants(p, spec.topologies.n_followers, Xi0=stated["Xi0"], Xi1=stated["Xi1"],
                                           Xi2=stated["Xi2"], Xi3=stated["Xi3"])
    bounds["Tc_min"] = comparison.dwell_time_min
    if not p.dwell_time > comparison.dwell_time_min:
        return bounds, comparison, None
    c = comparison
    settling = switched_fixed_time_bound(c.d1, c.d2, c.d3, c.d4, c.iota, c.j, mu=c.mu, Tc=p.dwell_time, chi=c.chi)
    bounds.update(Tf_max=settling.bound, V_residual=settling.residual,
                  V_residual_before_switch=settling.residual_before_switch)
    if stated["Xi_lambda_min"] > 0:
        # V ≥ V1 = ½ηᵀ(Ξσ⊗I)η ≥ ½ Ξ_λ ‖η‖²
        bounds["eta_residual"] = math.sqrt(2 * settling.residual / stated["Xi_lambda_min"])
    return bounds, comparison, settling


# ---------------------------------------------------------------------------
# Analysis (no certificate yet)
# ---------------------------------------------------------------------------

@dataclass(frozen=True, eq=False)
class Analysis:
    """Everything the design computes before it writes a certificate.

    Attributes
    ----------
    spec : BipartiteSwitchingSpec
    theorem : Theorem1Result
        :func:`stability.kang2025_theorem.check_theorem1` (float constants).
    exact_constants : dict or None
        The float constants (``None`` when some ``Ξσ`` is not positive definite).
    stated : dict or None
        The stated, safe-side rounded constants.
    conditions : tuple of ConditionCheck
        Theorem 1's conditions, constant-dependent ones at the stated constants.
    bounds : dict
        The certificate's ``bounds`` (``None`` where undefined).
    comparison : ComparisonInequality or None
    settling : SwitchedSettlingTime or None
    """

    spec: BipartiteSwitchingSpec
    theorem: Theorem1Result
    exact_constants: dict | None
    stated: dict | None
    conditions: tuple[ConditionCheck, ...]
    bounds: dict
    comparison: ComparisonInequality | None
    settling: SwitchedSettlingTime | None
    steps: dict = field(default_factory=dict)

    @property
    def gating_failures(self) -> tuple[ConditionCheck, ...]:
        """Required conditions that fail and refuse the certificate (all but ``eta_continuity``)."""
        return tuple(c for c in self.conditions if c.required and not c.holds and c.name not in _CONDITIONAL)

    @property
    def caveats(self) -> tuple[ConditionCheck, ...]:
        """Required conditions that fail but only make the certificate conditional."""
        return tuple(c for c in self.conditions if c.required and not c.holds and c.name in _CONDITIONAL)

    @property
    def certified(self) -> bool:
        """Whether a certificate can be issued (no gating failure, constants defined)."""
        return not self.gating_failures and self.settling is not None

    @property
    def status(self) -> str:
        """``certified``, ``certified-conditional`` (only ``eta_continuity`` fails) or ``not-certified``."""
        if not self.certified:
            return "not-certified"
        return "certified-conditional" if self.caveats else "certified"

    def message(self) -> str:
        """One sentence: why not certified, or what the certificate is conditional on."""
        failures = self.gating_failures
        if failures:
            parts = []
            for c in failures:
                if c.name == "dwell_time":
                    tmin = c.values["ln(Xi0)/d1"]
                    hint = "; use --dwell-time above it" if math.isfinite(tmin) else ""
                    shown = f"{tmin:.6g} s" if math.isfinite(tmin) else "inf (d1 ≤ 0: no decay)"
                    parts.append(f"dwell time T_c = {c.values['T_c']:g} s is not above T_c,min = ln Ξ0/d1 = {shown} "
                                 f"(Ξ0 = {c.values['Xi0']:g}, d1 = {c.values['d1']:g}){hint}")
                else:
                    values = ", ".join(f"{k} = {_fmt(v)}" for k, v in c.values.items())
                    parts.append(f"condition {c.name} fails: {c.expression} ({values})")
            return "; ".join(parts)
        if self.caveats:
            jump = self.caveats[0].values.get("max|W̄i - W̄1|", float("nan"))
            return (f"conditional: eta_continuity fails (max|W̄i − W̄1| = {jump:.3g}): the hull weights differ "
                    "between topologies, so η jumps at a switch and the jump bound (63) is not proved for the closed "
                    "loop; Tf_max bounds every V that obeys (62)-(63)")
        return "every condition of Theorem 1 holds"


def _fmt(value: float) -> str:
    return f"{value:.6g}" if isinstance(value, float) else str(value)


def _stated_from(constants: Mapping[str, float], steps: Mapping[str, int]) -> dict[str, float]:
    return {key: _directed(constants[key], up, steps=steps.get(key, 0)) for key, up in _STATED.items()}


def analyse(spec: BipartiteSwitchingSpec, *, steps: Mapping[str, int] | None = None) -> Analysis:
    """Evaluate Theorem 1, state the constants and derive the bounds (no proof yet).

    ``steps`` moves stated constants by extra units of their last digit (safe direction); the
    design uses it if a first rounding cannot be proved.
    """
    steps = dict(steps or {})
    result = check_theorem1(spec.topologies, spec.parameters)
    if result.constants is None:
        bounds = {key: None for key in _BOUND_KEYS}
        return Analysis(spec, result, None, None, result.conditions, bounds, None, None, steps)
    constants = _float_constants(result, spec.topologies)
    stated = _stated_from(constants, steps)
    if len(spec.topologies.names) == 1:
        stated["Xi0"] = 1.0  # no switch: Ξ0 = 1 by definition, no condition to prove
    bounds, comparison, settling = derived_bounds(spec, stated)
    return Analysis(spec, result, constants, stated, stated_conditions(result, stated), bounds, comparison,
                    settling, steps)


# ---------------------------------------------------------------------------
# Certificate
# ---------------------------------------------------------------------------

class NotCertifiedError(InfeasibleError):
    """A Theorem 1 condition fails (e.g. ``T_c ≤ T_c,min``); ``analysis`` holds every verdict."""

    def __init__(self, analysis: Analysis) -> None:
        self.analysis = analysis
        super().__init__(analysis.message())


def _json_number(value: Any) -> Any:
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def condition_record(check: ConditionCheck) -> dict:
    """JSON form of a Theorem 1 condition (non-finite values as ``null``)."""
    return {"name": check.name, "expression": check.expression, "verdict": check.verdict,
            "values": {k: _json_number(float(v)) for k, v in check.values.items()}, "source": check.source,
            "stated": check.stated, "required": check.required}


def _comparison_record(c: ComparisonInequality | None) -> dict | None:
    if c is None:
        return None
    return {"d1": c.d1, "d2": c.d2, "d3": c.d3, "d4": c.d4, "iota": c.iota, "j": c.j, "mu": c.mu}


def _assumptions(analysis: Analysis) -> list:
    spec, p = analysis.spec, analysis.spec.parameters
    eta = analysis.theorem.condition("eta_continuity")
    c1, c2 = spec.topologies.factions
    sign = ({"name": "leader inputs bounded by the sign gain",
             "statement": "‖u_0i(t)‖ ≤ ū0 ≤ ϰ for every leader and all t (kang2025 Assumption 3, (52)): the sign "
                          "term dominates the leaders' accelerations",
             "value": {"sign_gain": p.sign_gain, "leader_input_bound": p.leader_input_bound,
                       "checked": p.sign_gain is not None and p.leader_input_bound is not None}})
    return [
        {"name": "dwell time",
         "statement": "every topology stays active at least T_c (> bounds.Tc_min) and the initial time is a "
                      "switching instant; Tf_max counts from it (kang2025 (30), Lemma 6)",
         "value": p.dwell_time},
        {"name": "bounded unknown dynamics",
         "statement": "‖θ_i‖_F ≤ theta_max (Assumption 5) and the RBF approximation error ‖ϵ_i‖ ≤ epsilon_max "
                      "(Assumption 6) along the motion; the paper gives no values, these are the user's",
         "value": {"theta_max": p.theta_max, "epsilon_max": p.epsilon_max}},
        sign,
        {"name": "graph",
         "statement": "in every topology: follower links undirected (a_ij = a_ji), the signed graph "
                      "structurally balanced, every follower reached by a leader, every leader in the camp of C(1) "
                      "(checked)"},
        {"name": "factions fixed",
         "statement": "one bipartition in every topology (Assumption 1; checked); a follower changing faction "
                      "(kang2025 §4.4) is not covered",
         "value": {"C1": list(c1), "C2": list(c2)}},
        {"name": "eta continuity at switches",
         "statement": "the jump bound V(t_s) ≤ Ξ0·V(t_s⁻) (63) assumes the error η does not jump, i.e. equal "
                      "hull weights W̄σ in every topology (or (W̄i − W̄j)p0 = (W̄i − W̄j)v0 = 0 at every switching "
                      "instant, e.g. all leaders at rest at the origin). "
                      + ("It holds for these topologies." if eta.holds else
                         "It FAILS for these topologies: η jumps by ((W̄i − W̄j)p0, (W̄i − W̄j)v0) at a switch "
                         "and Lemma 6 does not cover the additive part, so Tf_max and the residual set are proved "
                         "for every V obeying (62)-(63), not for this closed loop"),
         "value": {"holds": eta.holds, "max|W̄i - W̄1|": float(eta.values["max|W̄i - W̄1|"])}},
        {"name": "controller as analysed",
         "statement": "protocol (18)-(22) with the adaptive law (19) as read in docs/reconstruction/kang2025.md, "
                      "φ/‖φ‖² without the regularisation of Remark 7 (with it φᵀΔ < Λ near φ = 0 and (62) is "
                      "not proved there); the comparison inequality is re-derived in docs/derivations/"
                      "bipartite_switching.md (S6) with (39)'s ½ dropped and (64)'s prefactor corrected to Ξ0"},
        {"name": "exact coefficients",
         "statement": "Laplacian weights and parameters are the decimals they print as (1.8 = 9/5); Ξ0…Ξ3 and "
                      "Xi_lambda_min are proved by exact rational conditions"},
    ]


def _guarantee(analysis: Analysis) -> str:
    b = analysis.bounds
    text = (f"For every V = V1 + V2 obeying kang2025 (62)-(63) with the stated constants and a dwell time "
            f"T_c = {analysis.spec.parameters.dwell_time:g} s > Tc_min = {b['Tc_min']:.6g} s: V(t) ≤ V_residual = "
            f"{b['V_residual']:.6g} for all t ≥ Tf_max = {b['Tf_max']:.6g} s, and V ≤ "
            f"{b['V_residual_before_switch']:.6g} just before every later switch")
    if b["eta_residual"] is not None:
        text += f"; hence ‖η(t)‖ ≤ eta_residual = {b['eta_residual']:.6g}"
    if analysis.caveats:
        text += (". Conditional: eta_continuity fails for these topologies, so (63) — and with it this bound — is "
                 "not proved for the closed loop (assumption 'eta continuity at switches')")
    return text + "."


def _checks(analysis: Analysis) -> list:
    checks = [{"name": f"theorem1.{c.name}", "verdict": "PASS" if c.holds else "FAIL", "value": condition_record(c),
               "meaning": f"kang2025 Theorem 1 condition ({'stated by the paper' if c.stated else 'not stated'}, "
                          f"{'required' if c.required else 'decides the form of d_k only'})"}
              for c in analysis.conditions]
    t = analysis.theorem.constants
    checks.append({"name": "comparison", "verdict": "INFO", "value": _comparison_record(analysis.comparison),
                   "meaning": "d1..d4, μ = Ξ0, ι = a, j = b of (62) from the stated constants (derivation (S6))"})
    checks.append({"name": "constants (float64)", "verdict": "INFO",
                   "value": {**analysis.exact_constants, "Xi0_pair": list(t.xi0_pair) if t.xi0_pair else None,
                             "Xi1_topology": t.xi1_topology, "Xi2_topology": t.xi2_topology,
                             "Xi3_topology": t.xi3_topology},
                   "meaning": "stability.kang2025_xi in float64; bounds state them rounded to the safe side"})
    checks.append({"name": "guarantee", "verdict": "INFO", "value": _guarantee(analysis),
                   "meaning": "what the verified conditions and the recomputed bounds prove"})
    return checks


def _draft(analysis: Analysis) -> Certificate:
    return Certificate.create(
        design="bipartite-switching", problem=analysis.spec.to_dict(), decision={}, gains={},
        bounds=dict(analysis.bounds), assumptions=_assumptions(analysis), checks=_checks(analysis),
        solver={"name": "none", "version": toolbox_version(), "status": "closed-form",
                "note": "no decision variables: constant exact conditions"},
    )


def _certify(analysis: Analysis) -> Certificate:
    from lmi_design.verify import verify

    for _ in range(4):
        draft = _draft(analysis)
        report = verify(draft)
        if report.verified:
            return draft.replace(verification=report.to_dict())
        open_ = [r.name.split()[0] for r in report.conditions if not r.verdict.value == "VERIFIED"]
        if not open_ or any(name not in _STATED for name in open_):
            break
        # a rounding the float eigensolver got wrong: one more unit of the last digit, safe side
        steps = dict(analysis.steps)
        for name in set(open_):
            steps[name] = steps.get(name, 0) + 1
        analysis = analyse(analysis.spec, steps=steps)
        if not analysis.certified:
            raise NotCertifiedError(analysis)
    raise InfeasibleError(f"the stated constants could not be proved ({report.message})")


def design(spec: BipartiteSwitchingSpec, *, solver: str | None = None) -> Certificate:
    """Evaluate Theorem 1, state and prove the constants, return a verified certificate.

    ``solver`` is accepted for the registry's signature and must be ``None`` (nothing is solved).

    Raises
    ------
    NotCertifiedError
        A required condition other than ``eta_continuity`` fails (``T_c ≤ T_c,min``: the message
        has both numbers); ``.analysis`` holds every verdict.
    """
    if solver is not None:
        raise SpecError("--solver", "bipartite-switching solves nothing (closed-form, exact conditions)")
    analysis = analyse(spec)
    if not analysis.certified:
        raise NotCertifiedError(analysis)
    return _certify(analysis)


def _stated_of(certificate: Certificate) -> dict[str, float]:
    stated = {}
    for key in _STATED:
        value = certificate.bounds.get(key)
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            raise SpecError(f"bounds.{key}", f"expected a finite number, got {value!r}")
        stated[key] = float(value)
    return stated


def _close(stored: Any, recomputed: Any, rel: float, abs_tol: float = 0.0) -> bool:
    if recomputed is None or stored is None:
        return stored is None and recomputed is None
    if isinstance(stored, bool) or not isinstance(stored, (int, float)):
        return False
    return math.isclose(stored, recomputed, rel_tol=rel, abs_tol=abs_tol)


def _records_match(stored: Any, recomputed: dict) -> bool:
    if not isinstance(stored, Mapping) or stored.get("verdict") != recomputed["verdict"]:
        return False
    values = stored.get("values")
    if not isinstance(values, Mapping) or set(values) != set(recomputed["values"]):
        return False
    # ℓ and the hull-weight jump come from float eigensolvers: equal up to rounding on any machine
    return all(_close(values[k], v, 1e-9, 1e-12) for k, v in recomputed["values"].items())


def rebuild(certificate: Certificate) -> Rebuilt:
    """Rebuild the exact conditions and recompute every stated number and verdict (module docstring)."""
    spec = BipartiteSwitchingSpec.from_dict(certificate.problem)
    stated = _stated_of(certificate)
    conditions = ConditionSet((), exact_conditions(spec, stated))
    claims = []
    result = check_theorem1(spec.topologies, spec.parameters)
    if result.constants is not None:
        constants = _float_constants(result, spec.topologies)
        for key in _STATED:
            claims.append(Claim(f"bounds.{key}", stated[key], constants[key],
                                _close(stated[key], constants[key], _TOL_FLOAT),
                                "the stated constant is within 1e-4 of its float64 value (stability.kang2025_xi); "
                                "the exact conditions prove it is on the safe side"))
    else:
        claims.append(Claim("bounds", "constants stated", "Ξσ not positive definite", False,
                            "the constants are undefined for these parameters"))
    bounds, comparison, _ = derived_bounds(spec, stated)
    for key in _BOUND_KEYS:
        if key in _STATED:
            continue
        stored = certificate.bounds.get(key)
        claims.append(Claim(f"bounds.{key}", stored, bounds[key], _close(stored, bounds[key], _TOL_DERIVED),
                            "recomputed from the stated constants and problem.parameters (module docstring)"))
    checks = {c.get("name"): c for c in certificate.checks if isinstance(c, Mapping)}
    verdicts = stated_conditions(result, stated if result.constants is not None else None)
    for check in verdicts:
        record = condition_record(check)
        stored = checks.get(f"theorem1.{check.name}", {})
        holds = (_records_match(stored.get("value"), record)
                 and stored.get("verdict") == ("PASS" if check.holds else "FAIL"))
        claims.append(Claim(f"checks.theorem1.{check.name}", (stored.get("value") or {}).get("verdict"),
                            record["verdict"], holds, f"Theorem 1: {check.expression}"))
    missing = [c.name for c in verdicts if f"theorem1.{c.name}" not in checks]
    extra = sorted(n for n in checks if isinstance(n, str) and n.startswith("theorem1.")
                   and n[len("theorem1."):] not in {c.name for c in verdicts})
    if missing or extra:
        claims.append(Claim("checks.theorem1", sorted(checks), [c.name for c in verdicts], False,
                            f"every Theorem 1 condition stated once (missing {missing}, extra {extra})"))
    gating = [c.name for c in verdicts if c.required and not c.holds and c.name not in _CONDITIONAL]
    claims.append(Claim("certified", "no required condition fails (eta_continuity: conditional)", gating or "none",
                        not gating and bounds["Tf_max"] is not None,
                        "a certificate is issued only when every gating condition holds"))
    stored_cmp = checks.get("comparison", {}).get("value")
    recomputed_cmp = _comparison_record(comparison)
    holds = (isinstance(stored_cmp, Mapping) and recomputed_cmp is not None and set(stored_cmp) == set(recomputed_cmp)
             and all(_close(stored_cmp[k], v, _TOL_DERIVED) for k, v in recomputed_cmp.items()))
    claims.append(Claim("checks.comparison", stored_cmp, recomputed_cmp, holds,
                        "d1..d4 of (62) from the stated constants"))
    return Rebuilt(conditions, {}, tuple(claims))


# ---------------------------------------------------------------------------
# Ours against the paper, and the CLI's outcome
# ---------------------------------------------------------------------------

def paper_comparison(bounds: Mapping[str, Any], *, dwell_time: float = 6.0, chi: float = 0.5,
                     n_followers: int = 8, kappa_a: float = 1.0, kappa_b: float = 2.0, a: float = 0.5,
                     b: float = 1.5) -> list[tuple[str, Any, float]]:
    """Rows ``(key, ours, paper)`` for ``Xi0 … Xi3``, ``Tc_min`` and ``Tf_max``.

    The paper prints no ``T_f`` number; its row is (31) / Lemma 6 evaluated with the paper's
    printed constants (:func:`stability.settling.kang2025_coefficients`) at the same ``T_c``, ``χ``.

    Examples
    --------
    >>> rows = paper_comparison({"Xi0": 10.1673, "Xi1": 0.393883, "Xi2": 0.141, "Xi3": 11.2250,
    ...                          "Tc_min": 5.888, "Tf_max": 999.2})
    >>> [(k, p) for k, _, p in rows][-2:]
    [('Tc_min', 3.76), ('Tf_max', 9.787)]
    """
    k = kang2025_coefficients(Xi0=PAPER_VALUES["Xi0"], Xi1=PAPER_VALUES["Xi1"], Xi2=PAPER_VALUES["Xi2"],
                              kappa_a=kappa_a, kappa_b=kappa_b, N=n_followers, a=a, b=b)
    paper_tf = float(switched_fixed_time_curve(dwell_time, chi=chi, **k)) if dwell_time > math.log(k["mu"]) / k["d1"] \
        else math.inf
    rows = [(key, bounds.get(key), PAPER_VALUES[key]) for key in ("Xi0", "Xi1", "Xi2", "Xi3", "Tc_min")]
    rows.append(("Tf_max", bounds.get("Tf_max"), round(paper_tf, 3)))
    return rows


def _paper_rows(spec: BipartiteSwitchingSpec, bounds: Mapping[str, Any]) -> list[tuple[str, Any, float]]:
    p = spec.parameters
    return paper_comparison(bounds, dwell_time=p.dwell_time, chi=p.chi, n_followers=spec.topologies.n_followers,
                            kappa_a=p.kappa_a, kappa_b=p.kappa_b, a=p.a, b=p.b)


@dataclass(frozen=True, eq=False)
class Outcome:
    """What the CLI reports: the certificate (``None`` when not certified), the analysis, the plot."""

    analysis: Analysis
    certificate: Certificate | None
    plot: dict | None = None

    def payload(self, path: Path | None = None) -> dict:
        """The ``--json`` object: ``bounds`` and every condition's value and verdict, also on failure."""
        a = self.analysis
        bounds = dict(self.certificate.bounds) if self.certificate is not None else dict(a.bounds)
        out = {
            "design": "bipartite-switching", "status": a.status, "message": a.message(),
            "certificate": str(path) if path is not None else None,
            "digest": self.certificate.digest if self.certificate is not None else None,
            "verified": self.certificate is not None,
            "bounds": {k: _json_number(v) for k, v in bounds.items()},
            "conditions": [condition_record(c) for c in a.conditions],
            "comparison": _comparison_record(a.comparison),
            "topologies": list(a.spec.topologies.names),
            "paper": ({k: {"ours": _json_number(o), "paper": _json_number(p)}
                       for k, o, p in _paper_rows(a.spec, bounds)} if a.spec.is_kang2025_example else None),
        }
        if self.plot is not None:
            out["plot"] = self.plot
        return out

    def text(self, path: Path | None = None) -> str:
        """Human-readable report (ours next to the paper's numbers for the kang2025 example)."""
        a, spec = self.analysis, self.analysis.spec
        bounds = dict(self.certificate.bounds) if self.certificate is not None else dict(a.bounds)
        top = spec.topologies
        c1, c2 = top.factions
        head = {"certified": f"certified: {path}", "certified-conditional": f"certified (conditional): {path}",
                "not-certified": "NOT certified (no certificate written)"}[a.status]
        lines = [head,
                 f"  topologies {', '.join(top.names)}: {top.n_followers} followers (C(1) = {list(c1)}, "
                 f"C(2) = {list(c2)}), {top.n_leaders} leaders; T_c = {spec.parameters.dwell_time:g} s, "
                 f"χ = {spec.parameters.chi:g}"]
        paper = {k: p for k, _, p in _paper_rows(spec, bounds)} if spec.is_kang2025_example else {}
        exact = a.exact_constants or {}
        lines.append(f"  {'bound':<26}{'stated':>14}{'float64':>16}{'paper':>10}")
        for key in _BOUND_KEYS:
            side = {True: " ≥", False: " ≤"}.get(_STATED.get(key), " [s]" if key in ("Tc_min", "Tf_max") else "")
            value = bounds.get(key)
            shown = "—" if value is None else f"{value:.6g}"
            lines.append(f"  {key + side:<26}{shown:>14}{(f'{exact[key]:.8g}' if key in exact else ''):>16}"
                         f"{(f'{paper[key]:g}' if key in paper else ''):>10}")
        if paper:
            lines.append("  (paper: kang2025 §4 with its own, unpublished topologies; its Tf_max is (31) with its "
                         "printed constants at this T_c, χ)")
        lines.append("  Theorem 1 conditions (constant-dependent ones at the stated constants):")
        for c in a.conditions:
            values = ", ".join(f"{k} = {_fmt(float(v))}" for k, v in c.values.items())
            tag = "" if c.required else " (not required)"
            lines.append(f"    {c.name:<19}{('holds' if c.holds else 'FAILS'):<7}{c.expression}{tag}: {values}")
        if a.status != "certified":
            lines.append(f"  {a.message()}")
        if self.plot is not None:
            lines.append(f"  dwell-time figure: {self.plot['path'] or 'not drawn (' + self.plot['reason'] + ')'}")
        if self.certificate is not None:
            lines.append(f"  digest: {self.certificate.digest}")
        return "\n".join(lines)


def run(spec: BipartiteSwitchingSpec, *, plot_dir: str | Path | None = None) -> Outcome:
    """Design (a certificate only if certified) and, with ``plot_dir``, the T_f-vs-T_c figure.

    The figure is drawn whenever the constants are defined (``Ξ1 > 0``), also when ``T_c`` is too
    short: it shows how large ``T_c`` must be.
    """
    analysis = analyse(spec)
    certificate = None
    if analysis.certified:
        certificate = _certify(analysis)
    plot = None
    if plot_dir is not None and analysis.comparison is None:
        plot = {"path": None, "reason": "T_f is undefined: some Ξσ is indefinite or Ξ1 ≤ 0"}
    elif plot_dir is not None:
        from lmi_design.designs._bipartite_plots import plot_dwell_curves

        c = analysis.comparison
        plot = plot_dwell_curves(Path(plot_dir) / "dwell_time.png", d1=c.d1, d2=c.d2, d3=c.d3, iota=c.iota, j=c.j,
                                 mu=c.mu, chi=spec.parameters.chi, dwell_time=spec.parameters.dwell_time)
    return Outcome(analysis, certificate, plot)



DESIGN = DesignEntry(
    name="bipartite-switching",
    summary="dwell time and fixed-time bound of bipartite containment under switching signed topologies (kang2025)",
    spec_type=BipartiteSwitchingSpec,
    design=design,
    rebuild=rebuild,
    example="bipartite_switching_kang2025.toml",
    scenario=None,
)
