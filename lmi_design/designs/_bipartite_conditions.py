"""The exact side of the ``bipartite-switching`` design: the stated constants and the conditions that prove them.

The float64 constants ``Ξ0 … Ξ3`` and ``Ξ_λ`` are stated rounded to the safe side (:func:`_directed`,
:func:`stated_from`); :func:`exact_conditions` builds the constant matrix conditions that prove them, the
matrices ``Ξσ, Ξ̆σ, Ξ̄σ, Ξ̂σ`` in :class:`~fractions.Fraction` arithmetic from the Laplacian weights and
parameters read as their decimals; :func:`comparison_from_constants`, :func:`stated_conditions` and
:func:`derived_bounds` give the comparison inequality, the Theorem 1 verdicts and the bounds that follow
from the stated constants.  The stated bounds are evaluated in :data:`DECIMAL_DIGITS`-digit decimal
arithmetic from the exact stored doubles (:func:`derived_values`: no float64 ``log`` or ``pow``, whose
last bits are the platform's libm, so every platform states the same floats and verify compares them
exactly) and rounded up (:func:`upper_decimal`: a pad of 1e-9 relative, then 12 significant digits);
the float64 comparison inequality and settling time remain the records of ``checks`` (compared to
1e-9).  Why this proves what the certificate says: the docstring of
:mod:`lmi_design.designs.bipartite_switching`, which is the only user of this module.
"""

from __future__ import annotations

import math
from decimal import ROUND_CEILING, ROUND_FLOOR, Decimal, Overflow, localcontext
from fractions import Fraction
from typing import TYPE_CHECKING, Mapping

import numpy as np

from lmi_design._exact import rational_identity, rational_matmul, rational_zeros
from lmi_design.conditions import MatrixCondition, Term
from stability.kang2025_theorem import (
    BipartiteControlParameters,
    ComparisonInequality,
    ConditionCheck,
    Theorem1Result,
)
from stability.kang2025_xi import xi_matrices
from stability.settling import SwitchedSettlingTime, switched_fixed_time_bound
from stability.switching_topologies import SwitchingTopologies

if TYPE_CHECKING:
    from lmi_design.designs._bipartite_spec import BipartiteSwitchingSpec

__all__ = [
    "DIGITS",
    "MAX_STEPS",
    "STATED",
    "BOUND_KEYS",
    "exact_conditions",
    "float_constants",
    "stated_from",
    "steps_matching",
    "upper",
    "upper_decimal",
    "derived_values",
    "DECIMAL_DIGITS",
    "comparison_from_constants",
    "stated_conditions",
    "derived_bounds",
]

#: Significant digits of the stated constants, and the relative pad that keeps them strictly safe.
DIGITS = 6
_PAD = 1e-9
#: Significant digits of the derived bounds (``Tc_min`` …), rounded up after the same pad.
DERIVED_DIGITS = 12
#: Decimal digits of the derived bounds' arithmetic (:func:`derived_values`).
DECIMAL_DIGITS = 50
#: Extra units of the last digit the design may add to a stated constant that a first rounding could
#: not prove (the float eigensolver on the wrong side); verify accepts exactly these roundings.
MAX_STEPS = 3
#: Stated constants, with the direction in which each is safe (True: an upper bound).
STATED = {"Xi0": True, "Xi1": False, "Xi2": False, "Xi3": True, "Xi_lambda_min": False}
#: The keys of the certificate's ``bounds``, in the order the report shows them.
BOUND_KEYS = ("Xi0", "Xi1", "Xi2", "Xi3", "Xi_lambda_min", "Tc_min", "Tf_max", "V_residual",
              "V_residual_before_switch", "eta_residual")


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
    """The exact conditions that prove the stated ``Ξ0 … Ξ3`` and ``Ξ_λ`` (module docstring of
    :mod:`lmi_design.designs.bipartite_switching`).

    Parameters
    ----------
    spec : BipartiteSwitchingSpec
    stated : mapping
        ``Xi0``, ``Xi1``, ``Xi2``, ``Xi3``, ``Xi_lambda_min`` (floats, read as their decimals).
    """
    p = spec.parameters
    alpha, beta = _decimal(p.alpha), _decimal(p.beta)
    c = {key: _decimal(stated[key]) for key in STATED}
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


def float_constants(result: Theorem1Result, topologies: SwitchingTopologies) -> dict[str, float]:
    """The float64 constants of ``result`` and ``min_σ λmin(Ξσ)``."""
    c, p = result.constants, result.parameters
    lam = min(float(np.linalg.eigvalsh(xi_matrices(L, p.alpha, p.beta).xi)[0]) for L in topologies.laplacians)
    return {"Xi0": c.xi0, "Xi1": c.xi1, "Xi2": c.xi2, "Xi3": c.xi3, "Xi_lambda_min": lam}


def upper(value: float) -> float:
    """A float64 value rounded up as a derived bound is stated: :func:`upper_decimal` of its exact value
    (the pad of 1e-9, 12 significant digits).  The stated bounds themselves are :func:`upper_decimal` of
    :func:`derived_values`, not of a float64 evaluation.

    Zero stays zero: a derived bound is zero only exactly (``ln Ξ0 = 0`` for ``Ξ0 = 1``, ``d4 = 0``).

    Examples
    --------
    >>> upper(5.887983711119712), upper(0.0)
    (5.88798371701, 0.0)
    """
    return upper_decimal(Decimal(value))


def upper_decimal(value: Decimal) -> float:
    """A derived bound as stated: ``value`` padded by 1e-9 (relative) and rounded up to 12 significant
    digits, in decimal arithmetic, then to the nearest double (12 digits are exact to far below its ulp).

    Zero stays zero, as in :func:`upper`.

    Examples
    --------
    >>> upper_decimal(Decimal("5.887983711119712")), upper_decimal(Decimal(0))
    (5.88798371701, 0.0)
    """
    if value == 0:
        return 0.0
    with localcontext() as context:
        context.prec = DECIMAL_DIGITS
        padded = value + abs(value) * Decimal(_PAD)
        quantum = Decimal(1).scaleb(padded.adjusted() - (DERIVED_DIGITS - 1))
        return float(padded.quantize(quantum, rounding=ROUND_CEILING))


def derived_values(p: BipartiteControlParameters, n_followers: int, stated: Mapping[str, float], *,
                   settling: bool) -> dict[str, Decimal]:
    """The derived bounds before rounding: ``Tc_min`` and, with ``settling``, ``Tf_max``, ``V_residual``,
    ``V_residual_before_switch`` and (``Ξ_λ > 0``) ``eta_residual``, in decimal arithmetic.

    The formulas of :func:`comparison_from_constants` and
    :func:`stability.settling.switched_fixed_time_bound` (``start_at_switch``), evaluated at
    :data:`DECIMAL_DIGITS` digits from the exact values of the stored doubles (``stated`` and the
    parameters; ``ln``, ``exp``, ``**`` and ``sqrt`` of Python's :mod:`decimal`, software arithmetic
    that gives the same digits on every platform).  A float64 evaluation was within 8.5 eps of these
    values for kang2025's example (``T_f = .../d̃`` amplifies the error of ``d̃ = d1 − ln μ/T_c`` by
    ``d1/d̃``, 54 there and without limit as ``T_c`` nears ``Tc_min``), which 12 digits do not always
    absorb, and a libm's ``log`` or ``pow`` may move it on another platform.  At 50 digits the error is
    below 1e-30 relative for any ``d1/d̃`` up to 1e18, far inside the 1e-9 pad of :func:`upper_decimal`.
    Needs ``Ξ1 > 0`` and, with ``settling``, ``T_c > Tc_min`` (:func:`derived_bounds` checks both).
    """
    with localcontext() as context:
        context.prec = DECIMAL_DIGITS
        D = Decimal
        one, two = D(1), D(2)
        a, b, nu, rho, chi, tc = (D(x) for x in (p.a, p.b, p.nu, p.rho, p.chi, p.dwell_time))
        ka, kb, k5, k6, th, ep = (D(x) for x in (p.kappa_a, p.kappa_b, p.kappa5, p.kappa6, p.theta_max,
                                                   p.epsilon_max))
        xi0, xi1, xi2, xi3 = (D(stated[k]) for k in ("Xi0", "Xi1", "Xi2", "Xi3"))
        n = D(n_followers)

        def power(x: Decimal, y: Decimal) -> Decimal:
            if x == 0:
                return D(0)  # 0^y = 0 for the exponents here (y > 0)
            try:
                return x ** y
            except Overflow:  # a tiny exponent a makes 1/a huge: that candidate of the min is unbounded
                return D("Infinity")

        d1 = min(xi1, rho)
        ln_mu = xi0.ln()
        out = {"Tc_min": ln_mu / d1}
        if not settling:
            return out
        d2 = min(ka * power(two * xi2, a), k5 * power(two * nu, a))
        d3 = power(two, one - b) * power(n, one - b) * min(two * kb * power(xi2, b), k6 * power(two * nu, b))
        d4 = (power(two, a) * k5 * n * power(th, two * a) + power(two, two * b - one) * k6 * n * power(th, two * b)
              + xi3 / (two * xi1) * n * ep * ep + rho / (two * nu) * n * th * th)
        d_tilde = d1 - ln_mu / tc
        numerator = (one + d1 / (chi * d2)).ln() / (one - a) + (one + d1 / (chi * d3)).ln() / (b - one)
        out["Tf_max"] = numerator / d_tilde
        if d4 == 0:
            r = D(0)
        else:
            r = min(power(d4 / ((one - chi) * d2), one / a), power(d4 / ((one - chi) * d3), one / b))
        out["V_residual"], out["V_residual_before_switch"] = xi0 * r, r
        xi_lambda = D(stated["Xi_lambda_min"])
        if xi_lambda > 0:
            out["eta_residual"] = (two * xi0 * r / xi_lambda).sqrt()
        return out


def stated_from(constants: Mapping[str, float], steps: Mapping[str, int], *, switches: bool = True
                ) -> dict[str, float]:
    """The stated constants: each float constant rounded to its safe side, ``steps`` extra units out.

    Without switches (one topology) ``Ξ0 = 1`` by definition, and no condition proves it.
    """
    stated = {key: _directed(constants[key], up, steps=steps.get(key, 0)) for key, up in STATED.items()}
    if not switches:
        stated["Xi0"] = 1.0
    return stated


def steps_matching(constants: Mapping[str, float], stored: Mapping[str, object]) -> dict[str, int]:
    """For each stated constant, the extra steps (at most :data:`MAX_STEPS`) whose rounding is exactly
    ``stored``'s value; 0 where none is (the recomputed constant then differs from the stored one).

    Examples
    --------
    >>> steps_matching({"Xi0": 10.167251835154639, "Xi1": 0.3938835646278124, "Xi2": 0.1409995840415224,
    ...                 "Xi3": 11.224922359499615, "Xi_lambda_min": 1.1877804959657683},
    ...                {"Xi0": 10.1675, "Xi1": 0.393883, "Xi2": 0.14})
    {'Xi0': 2, 'Xi1': 0, 'Xi2': 0, 'Xi3': 0, 'Xi_lambda_min': 0}
    """
    out = {}
    for key, up in STATED.items():
        value = stored.get(key)
        out[key] = next((k for k in range(MAX_STEPS + 1)
                         if type(value) is float and _directed(constants[key], up, steps=k) == value), 0)
    return out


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
    ``kappa_b``, ``dwell_time`` (against ``ln Ξ0/d1`` rounded up, :func:`upper`: the stated ``Tc_min``).
    A ``dwell_time`` verdict "holds" is then proved.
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
            tmin = upper_decimal(derived_values(p, 0, stated, settling=False)["Tc_min"]) if d1 > 0 else math.inf
            check = _with(check, {"T_c": p.dwell_time, "ln(Xi0)/d1": tmin, "Xi0": stated["Xi0"], "d1": d1},
                          p.dwell_time > tmin)
        out.append(check)
    return tuple(out)


def derived_bounds(spec: BipartiteSwitchingSpec, stated: Mapping[str, float]
                   ) -> tuple[dict, ComparisonInequality | None, SwitchedSettlingTime | None]:
    """``Tc_min``, ``Tf_max``, the residual sets and ``eta_residual`` from the stated constants, each
    rounded up (:func:`derived_values` in decimal arithmetic, :func:`upper_decimal`; ``None`` where
    undefined: ``Ξ1 ≤ 0``, or ``T_c ≤ Tc_min``), with the float64 comparison inequality and settling
    time (the records of ``checks``)."""
    p = spec.parameters
    n = spec.topologies.n_followers
    bounds: dict[str, float | None] = {key: stated[key] for key in STATED}
    bounds.update(Tc_min=None, Tf_max=None, V_residual=None, V_residual_before_switch=None, eta_residual=None)
    if not stated["Xi1"] > 0:
        return bounds, None, None
    comparison = comparison_from_constants(p, n, Xi0=stated["Xi0"], Xi1=stated["Xi1"], Xi2=stated["Xi2"],
                                           Xi3=stated["Xi3"])
    bounds["Tc_min"] = upper_decimal(derived_values(p, n, stated, settling=False)["Tc_min"])
    if not p.dwell_time > bounds["Tc_min"]:
        return bounds, comparison, None
    c = comparison
    settling = switched_fixed_time_bound(c.d1, c.d2, c.d3, c.d4, c.iota, c.j, mu=c.mu, Tc=p.dwell_time, chi=c.chi)
    # V ≥ V1 = ½ηᵀ(Ξσ⊗I)η ≥ ½ Ξ_λ ‖η‖² gives eta_residual = √(2 V_residual/Ξ_λ)
    exact = derived_values(p, n, stated, settling=True)
    bounds.update({key: upper_decimal(value) for key, value in exact.items()})
    return bounds, comparison, settling
