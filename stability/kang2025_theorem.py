"""The conditions of kang2025 Theorem 1 and the comparison inequality (62).

kang2025 (Kang et al., Drones 2025, 9, 725) states that its neuroadaptive
fixed-time controller (20)–(22) with the adaptive law (19) achieves bipartite
containment under switching topologies if the gains satisfy (32) and the
dwell time (30).  This module evaluates those conditions as reconstructed from
the proof, without an SDP solver:

* :class:`BipartiteControlParameters` — the gains and bounds, and
  :data:`KANG2025_PARAMETERS`, the values printed in §4;
* :func:`check_theorem1` → :class:`Theorem1Result` — each condition as a
  :class:`ConditionCheck` (``Ξσ ≻ 0`` (33)–(35), the conditions (32), the
  dwell time (30), the sign gain (52), the continuity of ``η`` that (63)
  assumes), and the constants ``d1 … d4`` of the comparison inequality (62)
  that kang2025 Lemma 6 (12)–(13) takes (:class:`ComparisonInequality`; the
  settling time itself is computed by :mod:`stability.settling`).

The topologies are :class:`~stability.switching_topologies.SwitchingTopologies`,
the constants ``Ξ0 … Ξ3`` come from :mod:`stability.kang2025_xi`.  Readings of
the garbled text and the errors found in the paper are listed in
``docs/reconstruction/kang2025.md``; the symbolic derivations are in
``docs/derivations/bipartite_switching.md``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any, Literal

import numpy as np

from stability._checks import finite_number
from stability.errors import SpecError
from stability.kang2025_xi import XiConstants, xi_constants
from stability.switching_topologies import SwitchingTopologies

__all__ = [
    "KANG2025_PARAMETERS",
    "BipartiteControlParameters",
    "ConditionCheck",
    "ComparisonInequality",
    "Theorem1Result",
    "check_theorem1",
]


# ---------------------------------------------------------------------------
# The parameters of kang2025 §4
# ---------------------------------------------------------------------------

#: The controller parameters printed in kang2025 §4 (``ν`` is the paper's "σ = 29").
#: The bounds ``theta_max`` (Assumption 5) and ``epsilon_max`` (Assumption 6) are
#: not given by the paper and must be added by the user.
KANG2025_PARAMETERS: Mapping[str, float] = MappingProxyType({
    "alpha": 1.8, "beta": 1.8, "a": 0.5, "b": 1.5,
    "kappa1": 1.0, "kappa2": 1.0, "kappa3": 2.0, "kappa4": 2.0,
    "kappa5": 0.078, "kappa6": 0.005, "nu": 29.0, "rho": 0.5, "chi": 0.5,
    "dwell_time": 6.0,
})


# ---------------------------------------------------------------------------
# Theorem 1
# ---------------------------------------------------------------------------

_PARAMETER_FIELDS = ("alpha", "beta", "a", "b", "kappa1", "kappa2", "kappa3", "kappa4", "kappa5",
                     "kappa6", "nu", "rho", "chi", "dwell_time", "theta_max", "epsilon_max",
                     "sign_gain", "leader_input_bound")


@dataclass(frozen=True)
class BipartiteControlParameters:
    """Gains and bounds of kang2025's controller (20)–(22) and adaptive law (19).

    Parameters
    ----------
    alpha, beta : float
        Gains of ``φ = αw + βs`` (18), > 0.
    a, b : float
        Fractional powers, ``0 < a < 1 < b``.
    kappa1 … kappa6 : float
        Gains of ``Λᵢ`` (20) and ``Θᵢ`` (21), > 0.
    nu, rho : float
        Adaptation gain and leakage of (19), > 0 (``nu`` is the paper's "σ = 29").
    chi : float
        Split parameter of Lemma 6 and the residual set (64), ``0 < chi < 1``.
    dwell_time : float
        ``T_c``, the dwell time of every topology, > 0.
    theta_max : float
        Assumption 5: ``‖θᵢ‖_F <= theta_max`` (>= 0).  Not given by the paper.
    epsilon_max : float
        Assumption 6: ``‖ϵᵢ‖ <= epsilon_max`` (>= 0).  Not given by the paper.
    sign_gain : float, optional
        ``ϰ`` of the sign term in (22), >= 0.
    leader_input_bound : float, optional
        Assumption 3: ``‖u_0i‖ <= leader_input_bound``.  With ``sign_gain`` it
        gives the check (52) ``ϰ >= leader_input_bound``.

    Raises
    ------
    SpecError
        Naming the field, with the expected range and the value found.

    Examples
    --------
    >>> p = BipartiteControlParameters.from_dict(
    ...     {**KANG2025_PARAMETERS, "theta_max": 1.0, "epsilon_max": 0.1})
    >>> p.kappa_a, p.kappa_b
    (1.0, 2.0)
    >>> BipartiteControlParameters.from_dict({**p.to_dict(), "a": 1.5})
    Traceback (most recent call last):
    ...
    stability.errors.SpecError: a: expected a finite number in (0, 1), got 1.5
    """

    alpha: float
    beta: float
    a: float
    b: float
    kappa1: float
    kappa2: float
    kappa3: float
    kappa4: float
    kappa5: float
    kappa6: float
    nu: float
    rho: float
    chi: float
    dwell_time: float
    theta_max: float
    epsilon_max: float
    sign_gain: float | None = None
    leader_input_bound: float | None = None

    def __post_init__(self) -> None:
        for name in ("alpha", "beta", "kappa1", "kappa2", "kappa3", "kappa4", "kappa5", "kappa6",
                     "nu", "rho", "dwell_time"):
            object.__setattr__(self, name, finite_number(getattr(self, name), name, low=0.0))
        object.__setattr__(self, "a", finite_number(self.a, "a", low=0.0, high=1.0))
        object.__setattr__(self, "b", finite_number(self.b, "b", low=1.0))
        object.__setattr__(self, "chi", finite_number(self.chi, "chi", low=0.0, high=1.0))
        for name in ("theta_max", "epsilon_max"):
            object.__setattr__(self, name, finite_number(getattr(self, name), name, low=0.0,
                                                         low_open=False))
        for name in ("sign_gain", "leader_input_bound"):
            if getattr(self, name) is not None:
                object.__setattr__(self, name, finite_number(getattr(self, name), name,
                                                             low=0.0, low_open=False))

    @property
    def kappa_a(self) -> float:
        """``κa = min(κ1, κ2)``."""
        return min(self.kappa1, self.kappa2)

    @property
    def kappa_b(self) -> float:
        """``κb = min(κ3, κ4)``."""
        return min(self.kappa3, self.kappa4)

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> BipartiteControlParameters:
        """Build from a mapping; unknown and missing keys are errors naming the key."""
        if not isinstance(data, Mapping):
            raise SpecError("parameters", f"expected a mapping, got {type(data).__name__}")
        for key in data:
            if key not in _PARAMETER_FIELDS:
                raise SpecError(str(key), f"unknown key; expected keys {list(_PARAMETER_FIELDS)}")
        missing = [k for k in _PARAMETER_FIELDS[:16] if k not in data]
        if missing:
            raise SpecError(missing[0], f"missing; required keys {list(_PARAMETER_FIELDS[:16])}")
        return cls(**dict(data))

    def to_dict(self) -> dict[str, float]:
        """The mapping read by :meth:`from_dict` (optional entries left out when unset).

        Examples
        --------
        >>> d = {**KANG2025_PARAMETERS, "theta_max": 1.0, "epsilon_max": 0.0}
        >>> BipartiteControlParameters.from_dict(d).to_dict() == d
        True
        """
        out = {k: getattr(self, k) for k in _PARAMETER_FIELDS}
        return {k: v for k, v in out.items() if v is not None}


Verdict = Literal["holds", "fails"]


@dataclass(frozen=True, eq=False)
class ConditionCheck:
    """One condition of kang2025 Theorem 1 (or of its proof), evaluated.

    Attributes
    ----------
    name : str
        Short id, e.g. ``"rho"``.
    expression : str
        The inequality in the paper's symbols.
    values : mapping of str to float
        Both sides and the quantities they use (read-only).
    verdict : {"holds", "fails"}
    source : str
        Where it comes from, e.g. ``"kang2025 (32), (59)-(62)"``.
    stated : bool
        Whether Theorem 1 (32) or (30) states it (``False``: the proof needs it
        but the theorem does not say so).
    required : bool
        Whether the convergence argument needs it.  ``False`` for conditions
        that only decide which term a constant ``d_k`` takes (the bound stays
        valid with the other term).

    Examples
    --------
    >>> c = ConditionCheck("rho", "ρ >= Ξ1", {"rho": 0.5, "Xi1": 0.4}, "holds", "(32)",
    ...                    stated=True, required=False)
    >>> c.values["rho"], c.holds
    (0.5, True)
    """

    name: str
    expression: str
    values: Mapping[str, float]
    verdict: Verdict
    source: str
    stated: bool
    required: bool

    def __post_init__(self) -> None:
        if self.verdict not in ("holds", "fails"):
            raise SpecError("verdict", f"expected 'holds' or 'fails', got {self.verdict!r}")
        object.__setattr__(self, "values", MappingProxyType(dict(self.values)))

    @property
    def holds(self) -> bool:
        """``verdict == "holds"``."""
        return self.verdict == "holds"


@dataclass(frozen=True)
class ComparisonInequality:
    """``V̇ <= -d1 V - d2 V^ι - d3 V^j + d4`` between switches, ``V(t_s) <= μ V(t_s⁻)``.

    The form kang2025 Lemma 6 (12)–(13) takes (its settling time is computed
    by :mod:`stability.settling`), with the dwell time ``T_c`` and the split
    ``χ``.  For kang2025 Theorem 1: ``ι = a``, ``j = b``, ``μ = Ξ0``.

    Raises
    ------
    SpecError
        If ``d1, d2, d3 <= 0``, ``d4 < 0``, not ``0 < ι < 1 < j``, ``μ < 1``,
        ``T_c <= 0`` or ``χ`` outside ``(0, 1)``.

    Examples
    --------
    >>> c = ComparisonInequality(d1=0.5, d2=1.0, d3=1.0, d4=0.0, iota=0.5, j=1.5, mu=2.0,
    ...                          dwell_time=2.0, chi=0.5)
    >>> round(c.dwell_time_min, 6), c.residual_bound
    (1.386294, 0.0)
    """

    d1: float
    d2: float
    d3: float
    d4: float
    iota: float
    j: float
    mu: float
    dwell_time: float
    chi: float

    def __post_init__(self) -> None:
        for name in ("d1", "d2", "d3", "dwell_time"):
            object.__setattr__(self, name, finite_number(getattr(self, name), name, low=0.0))
        object.__setattr__(self, "d4", finite_number(self.d4, "d4", low=0.0, low_open=False))
        object.__setattr__(self, "iota", finite_number(self.iota, "iota", low=0.0, high=1.0))
        object.__setattr__(self, "j", finite_number(self.j, "j", low=1.0))
        object.__setattr__(self, "mu", finite_number(self.mu, "mu", low=1.0, low_open=False))
        object.__setattr__(self, "chi", finite_number(self.chi, "chi", low=0.0, high=1.0))

    @property
    def dwell_time_min(self) -> float:
        """``ln μ / d1``: the dwell time Lemma 6 needs (strictly exceeded)."""
        return math.log(self.mu) / self.d1

    @property
    def residual_bound(self) -> float:
        """Ultimate bound on ``V``: ``μ · min((d4/((1-χ)d2))^(1/ι), (d4/((1-χ)d3))^(1/j))``.

        Above the ``min`` the ``d4`` term is dominated and ``V`` decreases; a
        switch multiplies ``V`` by at most ``μ``, and the dwell time brings it
        back below the ``min`` before the next switch.  (kang2025 (64) prints a
        factor ``Ξ1`` instead of ``μ = Ξ0``.)
        """
        ra = (self.d4 / ((1 - self.chi) * self.d2)) ** (1 / self.iota)
        rb = (self.d4 / ((1 - self.chi) * self.d3)) ** (1 / self.j)
        return self.mu * min(ra, rb)


@dataclass(frozen=True, eq=False)
class Theorem1Result:
    """Outcome of :func:`check_theorem1`.

    Attributes
    ----------
    parameters : BipartiteControlParameters
    constants : XiConstants or None
        ``None`` when some ``Ξσ`` is not positive definite.
    conditions : tuple of ConditionCheck
        In the order ``xi_positive``, ``xi_breve_positive``, ``rho``,
        ``kappa_a``, ``kappa_b``, ``dwell_time``, ``sign_gain`` (only when
        both ``sign_gain`` and ``leader_input_bound`` are given),
        ``eta_continuity``.
    comparison : ComparisonInequality or None
        The comparison inequality (62) as reconstructed:
        ``d1 = min(Ξ1, ρ)``, ``d2 = min(κa(2Ξ2)^a, κ5(2ν)^a)``,
        ``d3 = 2^(1-b) N^(1-b) min(2κbΞ2^b, κ6(2ν)^b)``,
        ``d4 = ϖmax = 2^a κ5 N θmax^(2a) + 2^(2b-1) κ6 N θmax^(2b)
        + Ξ3/(2Ξ1) N ϵmax² + ρ/(2ν) N θmax²``, ``μ = Ξ0``.  Under the
        ``rho``, ``kappa_a``, ``kappa_b`` conditions these are the paper's
        ``d1 = Ξ1``, ``d2 = 2^a κa Ξ2^a``, ``d3 = 2^(2-b) N^(1-b) κb Ξ2^b``.
        ``None`` when ``Ξ1 <= 0``.
    comparison_as_printed : ComparisonInequality or None
        The same with the paper's printed (31), (61), (62):
        ``d1 = Ξ1``, ``d2 = κa Ξ2^a`` (no ``2^a``),
        ``d4 = 2^a κ5 N^(1-a) θmax^(2a) + 2^(2b-1) κ6 θmax^(2b)
        + Ξ3/(2Ξ1) N ϵmax² + ρ/(2ν) θmax^(2b)``, for comparison only.
    lambda_min, lambda_max : float
        Extreme eigenvalues of the ``L_σ`` over all topologies.

    Examples
    --------
    One follower hearing one leader, ``L = [[1]]``:

    >>> from stability.network import Network
    >>> top = SwitchingTopologies([Network.from_edges([[1, 2, 1.0]], n_followers=1, n_leaders=1)])
    >>> p = BipartiteControlParameters.from_dict(
    ...     {**KANG2025_PARAMETERS, "theta_max": 0.0, "epsilon_max": 0.0})
    >>> res = check_theorem1(top, p)
    >>> res.holds, res.dwell_time_min, res.comparison.d4
    (True, 0.0, 0.0)
    >>> res.condition("rho").values["Xi1"] == res.constants.xi1
    True
    """

    parameters: BipartiteControlParameters
    constants: XiConstants | None
    conditions: tuple[ConditionCheck, ...]
    comparison: ComparisonInequality | None
    comparison_as_printed: ComparisonInequality | None
    lambda_min: float
    lambda_max: float

    @property
    def holds(self) -> bool:
        """Whether every condition the convergence argument needs holds."""
        return all(c.holds for c in self.conditions if c.required)

    @property
    def stated_hold(self) -> bool:
        """Whether every condition Theorem 1 states ((30), (32)) holds."""
        return all(c.holds for c in self.conditions if c.stated)

    def condition(self, name: str) -> ConditionCheck:
        """The condition called ``name`` (KeyError naming the known ones otherwise)."""
        for c in self.conditions:
            if c.name == name:
                return c
        raise KeyError(f"no condition {name!r}; known: {[c.name for c in self.conditions]}")

    @property
    def dwell_time_min(self) -> float:
        """``ln Ξ0 / d1`` with ``d1 = min(Ξ1, ρ)`` (``inf`` if ``Ξ1 <= 0`` or Ξ undefined)."""
        if self.comparison is None:
            return math.inf
        return self.comparison.dwell_time_min


def _verdict(ok: bool) -> Verdict:
    return "holds" if ok else "fails"


def check_theorem1(topologies: SwitchingTopologies,
                   parameters: BipartiteControlParameters) -> Theorem1Result:
    """Evaluate the conditions of kang2025 Theorem 1 as reconstructed from its proof.

    Raises :class:`~stability.errors.SpecError` naming ``parameters`` when a power of the theorem's
    constants (``ν^b``, ``Ξ2^a`` …) overflows float64 (the fuzz run's ``b = 1e100``): the conditions
    and bounds could not be stated as finite numbers.

    Conditions (``ℓ = min_σ λmin(L_σ)``):

    * ``xi_positive``: ``α < 2β²ℓ`` — ``Ξσ ≻ 0`` (33)–(35) (the paper's
      "iff ``L ≻ 0`` and ``α < 2β²``" misses ``ℓ``);
    * ``xi_breve_positive``: ``α < β²ℓ`` — ``Ξ̆σ ≻ 0``, i.e. ``Ξ1 > 0``; read
      as the first condition of (32) with the lost ``ℓ`` restored;
    * ``rho``: ``ρ >= Ξ1`` (32), so that ``-ρV2 <= -Ξ1V2`` in (62);
    * ``kappa_a``: ``κa Ξ2^a <= ν^a κ5`` (32), so that ``d2`` is the ``κa`` term;
    * ``kappa_b``: ``2^(1-b) κb Ξ2^b <= ν^b κ6`` (32), so that ``d3`` is the ``κb`` term;
    * ``dwell_time``: ``T_c > ln Ξ0 / d1`` (30) with ``d1 = min(Ξ1, ρ)``;
    * ``sign_gain``: ``ϰ >= ū0`` (52), if both are given;
    * ``eta_continuity``: the hull weights ``W̄σ`` are equal in every topology,
      so that the error ``η`` does not jump at a switch — the proof's (63)
      assumes it (not stated by the paper).

    Parameters
    ----------
    topologies : SwitchingTopologies
    parameters : BipartiteControlParameters

    Examples
    --------
    >>> from stability.switching_topologies import KANG2025_TOPOLOGIES, load_topologies
    >>> top = load_topologies(KANG2025_TOPOLOGIES)
    >>> p = BipartiteControlParameters.from_dict(
    ...     {**KANG2025_PARAMETERS, "theta_max": 1.0, "epsilon_max": 0.1})
    >>> res = check_theorem1(top, p)
    >>> [(c.name, c.verdict) for c in res.conditions]  # doctest: +NORMALIZE_WHITESPACE
    [('xi_positive', 'holds'), ('xi_breve_positive', 'holds'), ('rho', 'holds'),
     ('kappa_a', 'holds'), ('kappa_b', 'holds'), ('dwell_time', 'holds'),
     ('eta_continuity', 'fails')]
    >>> round(res.constants.xi0, 3), round(res.constants.dwell_time_min, 3)
    (10.167, 5.888)
    """
    try:
        return _check_theorem1(topologies, parameters)
    except OverflowError as exc:
        p = parameters
        raise SpecError("parameters", f"expected parameters whose Theorem 1 constants are finite in float64, got an "
                                      f"overflow ({exc}) with a = {p.a:g}, b = {p.b:g}, nu = {p.nu:g}") from None


def _check_theorem1(topologies: SwitchingTopologies,
                    parameters: BipartiteControlParameters) -> Theorem1Result:
    """The body of :func:`check_theorem1` (which turns a float overflow into a SpecError)."""
    if not isinstance(topologies, SwitchingTopologies):
        raise SpecError("topologies",
                        f"expected SwitchingTopologies, got {type(topologies).__name__}")
    if not isinstance(parameters, BipartiteControlParameters):
        raise SpecError("parameters",
                        f"expected BipartiteControlParameters, got {type(parameters).__name__}")
    p = parameters
    al, be = p.alpha, p.beta
    eig = [np.linalg.eigvalsh(L) for L in topologies.laplacians]
    ell = float(min(e[0] for e in eig))
    lam_max = float(max(e[-1] for e in eig))
    n = topologies.n_followers
    conds: list[ConditionCheck] = []
    conds.append(ConditionCheck(
        "xi_positive", "α < 2β²ℓ, ℓ = min_σ λmin(L_σ)  (Ξσ ≻ 0)",
        {"alpha": al, "2*beta^2*ell": 2 * be**2 * ell, "ell": ell},
        _verdict(al < 2 * be**2 * ell), "kang2025 (33)-(35), Schur complement on βL",
        True, True))
    conds.append(ConditionCheck(
        "xi_breve_positive", "α < β²ℓ  (Ξ̆σ ≻ 0, Ξ1 > 0)",
        {"alpha": al, "beta^2*ell": be**2 * ell, "ell": ell},
        _verdict(al < be**2 * ell), "kang2025 (32) first condition (ℓ restored), (40)-(41)",
        True, True))
    if not conds[0].holds:
        return Theorem1Result(p, None, tuple(conds), None, None, ell, lam_max)
    c = xi_constants(topologies, al, be)
    a, b, nu, rho = p.a, p.b, p.nu, p.rho
    if not c.xi2 > 0:
        # Ξ2^a and Ξ2^b of (47), (51) are real only for Ξ2 > 0 (a fractional power of a negative
        # number is complex): the theorem's constants do not apply, so nothing is certified
        conds.append(ConditionCheck(
            "xi2_positive", "Ξ2 > 0 (Ξ2^a, Ξ2^b of (47), (51) defined)", {"Xi2": c.xi2}, _verdict(False),
            "kang2025 (47), (51)", True, True))
        return Theorem1Result(p, None, tuple(conds), None, None, ell, lam_max)
    ka, kb, k5, k6 = p.kappa_a, p.kappa_b, p.kappa5, p.kappa6
    conds.append(ConditionCheck(
        "rho", "ρ >= Ξ1", {"rho": rho, "Xi1": c.xi1}, _verdict(rho >= c.xi1),
        "kang2025 (32), (59)-(62): -ρV2 <= -Ξ1V2", True, False))
    lhs, rhs = ka * c.xi2**a, nu**a * k5
    conds.append(ConditionCheck(
        "kappa_a", "κa Ξ2^a <= ν^a κ5, κa = min(κ1, κ2)",
        {"kappa_a*Xi2^a": lhs, "nu^a*kappa5": rhs, "Xi2": c.xi2}, _verdict(lhs <= rhs),
        "kang2025 (32), (47), (51), (62)", True, False))
    lhs, rhs = 2 ** (1 - b) * kb * c.xi2**b, nu**b * k6
    conds.append(ConditionCheck(
        "kappa_b", "2^(1-b) κb Ξ2^b <= ν^b κ6, κb = min(κ3, κ4)",
        {"2^(1-b)*kappa_b*Xi2^b": lhs, "nu^b*kappa6": rhs, "Xi2": c.xi2}, _verdict(lhs <= rhs),
        "kang2025 (32), (47), (51), (62)", True, False))
    d1 = min(c.xi1, rho)
    tmin = math.log(c.xi0) / d1 if d1 > 0 else math.inf
    conds.append(ConditionCheck(
        "dwell_time", "T_c > ln Ξ0 / d1, d1 = min(Ξ1, ρ)  (= ln Ξ0/Ξ1 when ρ >= Ξ1)",
        {"T_c": p.dwell_time, "ln(Xi0)/d1": tmin, "Xi0": c.xi0, "d1": d1},
        _verdict(p.dwell_time > tmin), "kang2025 (30), Lemma 6 (13)", True, True))
    if p.sign_gain is not None and p.leader_input_bound is not None:
        conds.append(ConditionCheck(
            "sign_gain", "ϰ >= ū0 (‖u_0i‖ <= ū0, Assumption 3)",
            {"sign_gain": p.sign_gain, "leader_input_bound": p.leader_input_bound},
            _verdict(p.sign_gain >= p.leader_input_bound), "kang2025 (52)", False, True))
    weights = topologies.containment_weights()
    jump = max(float(np.abs(w - weights[0]).max()) for w in weights)
    conds.append(ConditionCheck(
        "eta_continuity", "W̄σ = -Y L_σ⁻¹ L_σ^l equal for every σ (η continuous at switches)",
        {"max|W̄i - W̄1|": jump}, _verdict(jump <= 1e-12),
        "kang2025 (63) assumes η(t_s) = η(t_s⁻); not stated", False, True))

    comparison = printed = None
    if c.xi1 > 0:
        th, ep = p.theta_max, p.epsilon_max
        d2 = min(ka * (2 * c.xi2) ** a, k5 * (2 * nu) ** a)
        d3 = 2 ** (1 - b) * n ** (1 - b) * min(2 * kb * c.xi2**b, k6 * (2 * nu) ** b)
        d4 = (2**a * k5 * n * th ** (2 * a) + 2 ** (2 * b - 1) * k6 * n * th ** (2 * b)
              + c.xi3 / (2 * c.xi1) * n * ep**2 + rho / (2 * nu) * n * th**2)
        comparison = ComparisonInequality(d1, d2, d3, d4, a, b, c.xi0, p.dwell_time, p.chi)
        d4p = (2**a * k5 * n ** (1 - a) * th ** (2 * a) + 2 ** (2 * b - 1) * k6 * th ** (2 * b)
               + c.xi3 / (2 * c.xi1) * n * ep**2 + rho / (2 * nu) * th ** (2 * b))
        printed = ComparisonInequality(
            c.xi1, ka * c.xi2**a, kb * 2 ** (2 - b) * n ** (1 - b) * c.xi2**b, d4p, a, b, c.xi0,
            p.dwell_time, p.chi)
    return Theorem1Result(p, c, tuple(conds), comparison, printed, ell, lam_max)
