"""The numbers a ``consensus-asde`` certificate states, and :func:`rebuild`, which recomputes them.

One computation for the design and the verifier: :func:`stated_bounds` evaluates the closed forms
of xiong2025 Theorems 1 and 3 (:mod:`stability.xiong2025_conditions`, :mod:`stability.settling`) in
float64 and states each to :data:`DIGITS` significant digits on the safe side, after a relative pad
of 1e-9 (far above the float64 error of these few operations; for ``lambda_min`` the pad is relative to
``λmax(L + B)``, the scale of ``eigvalsh``'s error) — rates rounded down, times up:

``lambda_min ≤ λmin(L + B)``;
``epsilon ≤ ε = min_k min(α_k(2λ)^(1−1/(2μ)), β_k N^(−1/(2μ))(2λ)^(1+1/(2μ)))`` (Theorem 1);
``T_o ≥ nμπ/ε``; ``eta ≤ η``, ``zeta ≤ ζ`` (30);
``T_ic_minus_T_ob ≥ 2/(ζ(μ2−1)) + 2/(η·θ(1−μ1))``, ``θ = 2^((1+μ1)/2) − 1`` (31).

``T_ob``, ``T_ic`` and ``T`` are never stated (``null``): Theorem 2's ``T_ob`` changes under
``Q_i → cQ_i`` and is not a bound (docs/reconstruction/xiong2025.md, "Bounds"); its value with
``Q = I`` is reported in the check ``theorem2.T_ob_formula`` with ``"proved": false``.

There are no matrix conditions (the ``ConditionSet`` is empty): the certificate's content is the
closed-form conditions and bounds, every one of which :func:`rebuild` recomputes from ``problem``
and ``gains`` — the gains themselves (the design rule applied to ``problem``), every condition's
values and verdict, the stated bounds (on the safe side of their recomputed value and within
2e-5 of it) and the records of the given parameters.
"""

from __future__ import annotations

from decimal import ROUND_CEILING, ROUND_FLOOR, Decimal
from typing import Any, Mapping

import numpy as np

from lmi_design.certificate import Certificate
from lmi_design.conditions import ConditionSet
from lmi_design.designs._consensus_report import verifiable_checks
from lmi_design.designs._consensus_spec import (
    ConsensusAsdeSpec,
    gains_from_parameters,
    parameters_from_gains,
)
from lmi_design.designs._common import is_number, matches
from lmi_design.registry import Claim, Rebuilt
from stability.errors import SpecError
from stability.network import Network
from stability.settling import xiong2025_observer_rate, xiong2025_observer_time, xiong2025_tracking_time
from stability.xiong2025_conditions import check_xiong2025_conditions, xiong2025_bounds
from stability.xiong2025_example import Xiong2025Parameters, leader_gain_matrix

__all__ = ["BOUND_KEYS", "STATED", "NOT_STATED", "DIGITS", "stated_bounds", "rebuild"]

#: Significant digits of the stated bounds.
DIGITS = 6
_PAD = 1e-9
_WINDOW = 2e-5  # a stated number is its recomputed value moved by the pad and one rounding step
#: The stated bounds and the direction in which each is rounded (the safe side).
STATED: Mapping[str, str] = {"lambda_min": "down", "epsilon": "down", "T_o": "up", "eta": "down", "zeta": "down",
                             "T_ic_minus_T_ob": "up"}
#: Keys present in ``bounds`` as ``null``: Theorem 2's T_ob and what contains it (not proved).
NOT_STATED = ("T_ob", "T_ic", "T")
BOUND_KEYS = ("T_o", "T_ic_minus_T_ob", "epsilon", "lambda_min", "eta", "zeta") + NOT_STATED


def _directed(value: float, up: bool) -> float:
    """``value`` padded by 1e-9 (relative) and rounded to :data:`DIGITS` significant digits, up or down.

    Examples
    --------
    >>> _directed(18.77518978, True), _directed(1.00396087, False)
    (18.7752, 1.00396)
    """
    padded = value + (_PAD * abs(value) if up else -_PAD * abs(value))
    if padded == 0:
        return 0.0
    d = Decimal(repr(padded))
    quantum = Decimal(1).scaleb(d.adjusted() - (DIGITS - 1))
    return float(d.quantize(quantum, rounding=ROUND_CEILING if up else ROUND_FLOOR))


def _raw(key: str, network: Network, p: Xiong2025Parameters) -> float:
    """The float64 value of bound ``key`` (module docstring), the pad of ``lambda_min`` applied."""
    if key == "lambda_min":
        eig = np.linalg.eigvalsh(leader_gain_matrix(network))
        return float(eig[0] - _PAD * abs(eig[-1]))  # eigvalsh errors scale with the largest eigenvalue
    if key in ("epsilon", "T_o"):
        lam = float(np.linalg.eigvalsh(leader_gain_matrix(network))[0])
        eps = min(xiong2025_observer_rate(a, b, lam, network.n_followers, p.mu) for a, b in zip(p.alpha, p.beta))
        return eps if key == "epsilon" else xiong2025_observer_time(p.n, p.mu, eps).bound
    if key == "eta":
        return p.eta
    if key == "zeta":
        return p.zeta
    return xiong2025_tracking_time(p.eta, p.zeta, p.mu1, p.mu2, 0.0, 0.0).bound


def stated_bounds(network: Network, params: Xiong2025Parameters) -> tuple[dict, dict]:
    """``(bounds, formula)``: the certificate's ``bounds`` and Theorem 2's unproved numbers with ``Q = I``.

    ``formula`` holds ``T_ob``, ``T_ic = T_ob + T_ic_minus_T_ob`` and ``T = T_o + max T_ic`` as
    :func:`~stability.xiong2025_conditions.xiong2025_bounds` evaluates them (``Q1 = Q2 = I``,
    ``Υ = λmin(P2)``), marked ``"proved": False``.

    Raises
    ------
    SpecError
        As :func:`~stability.xiong2025_conditions.xiong2025_bounds`: ``A1``/``A2`` not Hurwitz (naming
        ``k``), ``μ < 1``, ``μ1 ∉ (0, 1)``, ``μ2 ≤ 1``, ``η`` or ``ζ`` not positive.

    Examples
    --------
    >>> from stability.xiong2025_example import XIONG2025_NETWORK, XIONG2025_PARAMETERS
    >>> bounds, formula = stated_bounds(XIONG2025_NETWORK, XIONG2025_PARAMETERS)
    >>> bounds["T_o"], bounds["epsilon"], bounds["T_ic_minus_T_ob"], bounds["T_ob"], round(formula["T_ob"], 1)
    (18.7752, 1.00396, 109.049, None, 9928.5)
    """
    b = xiong2025_bounds(network, params)
    stated = {key: _directed(_raw(key, network, params), direction == "up") for key, direction in STATED.items()}
    bounds = {key: stated.get(key) for key in BOUND_KEYS}
    formula = {"T_ob": b.T_ob, "T_ic": max(b.T_ic), "T": b.T, "Q1": "I", "Q2": "I", "upsilon": b.upsilon,
               "proved": False}
    return bounds, formula


# ---------------------------------------------------------------------------
# Verification
# ---------------------------------------------------------------------------

def _bound_claims(bounds: Mapping[str, Any], network: Network, params: Xiong2025Parameters) -> list[Claim]:
    claims = []
    try:
        xiong2025_bounds(network, params)
    except SpecError as exc:
        return [Claim("bounds", dict(bounds), f"undefined ({exc})", False,
                      "the bounds of Theorems 1-3 exist for the stated gains")]
    for key, direction in STATED.items():
        value, raw = bounds.get(key), _raw(key, network, params)
        safe = is_number(value) and (value >= raw if direction == "up" else value <= raw)
        holds = safe and abs(value - raw) <= _WINDOW * abs(raw)
        claims.append(Claim(f"bounds.{key}", value, raw, holds,
                            f"on the safe side ({direction}) of its float64 value and within {_WINDOW:g} of it "
                            "(module docstring)"))
    for key in NOT_STATED:
        claims.append(Claim(f"bounds.{key}", bounds.get(key), None, key in bounds and bounds[key] is None,
                            "not stated: Theorem 2's T_ob is not a proved bound (docs/reconstruction/xiong2025.md)"))
    extra = sorted(set(bounds) - set(BOUND_KEYS))
    if extra:
        claims.append(Claim("bounds", sorted(bounds), list(BOUND_KEYS), False, f"unknown bounds stated: {extra}"))
    return claims


def rebuild(certificate: Certificate) -> Rebuilt:
    """Recompute the gains, every condition, the stated bounds and the check records (module docstring).

    The ``ConditionSet`` is empty: nothing here is a matrix inequality.
    """
    spec = ConsensusAsdeSpec.from_dict(certificate.problem)
    stored_gains = parameters_from_gains(certificate.gains)
    leader = spec.leader_bounds()
    given, designed = spec.parameters, spec.designed_parameters(leader)
    claims = []
    recomputed_gains = gains_from_parameters(designed)
    for key, value in recomputed_gains.items():
        stored = certificate.gains.get(key)
        claims.append(Claim(f"gains.{key}", stored, value, matches(stored, value),
                            "the design rule (problem.observer_gains, margin) applied to problem"))
    conditions = check_xiong2025_conditions(spec.network, stored_gains, leader=leader, g_bar=spec.g_bar)
    given_conditions = check_xiong2025_conditions(spec.network, given, leader=leader, g_bar=spec.g_bar)
    claims += _bound_claims(certificate.bounds, spec.network, stored_gains)
    try:
        formula = stated_bounds(spec.network, stored_gains)[1]
    except SpecError:
        formula = None
    records = verifiable_checks(conditions, given_conditions, given, stored_gains, formula)
    checks = {c.get("name"): c for c in certificate.checks if isinstance(c, Mapping)}
    for record in records:
        stored = checks.get(record["name"])
        claims.append(Claim(f"checks.{record['name']}", (stored or {}).get("verdict"), record["verdict"],
                            matches(stored, record), record.get("meaning", "")))
    names = {r["name"] for r in records}
    prefixes = ("theorem1.", "theorem2.", "theorem3.", "given.", "design.")
    extra = sorted(n for n in checks if isinstance(n, str) and n.startswith(prefixes) and n not in names)
    if extra:
        claims.append(Claim("checks", sorted(extra), "not recomputed", False, f"records nobody recomputes: {extra}"))
    gating = [c.name for c in conditions if c.required and not c.holds]
    claims.append(Claim("certified", "every required condition holds", gating or "none",
                        not gating and formula is not None,
                        "a certificate is issued only when every required condition of Theorems 1-3 holds"))
    return Rebuilt(ConditionSet((), ()), {}, tuple(claims))
