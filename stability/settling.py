r"""Settling-time bounds of the fixed-time lemmas, one calculator per lemma.

Each calculator takes the constants of a differential inequality for a
Lyapunov function ``V ≥ 0`` and returns a frozen result that carries the bound,
the residual set (``V ≤ residual`` after the bound), the inequality it assumes
and the lemma it comes from.  Where the worst case is a 1-D ODE, the result
also carries the **exact** settling time of the comparison system (the
inequality with equality, from ``V0 = ∞``), so the conservatism of each lemma
is visible.

* :func:`fixed_time_bound` — ``V̇ ≤ -aV^p - bV^q``, ``0<p<1<q``
  (Polyakov 2012 Lemma 1 with k = 1);
* :func:`symmetric_fixed_time_bound` — ``V̇ ≤ -aV^c - bV^{2-c}``, ``1<c≤2``
  (li2025 Lemma 1, Parsegov et al. 2012; exact);
* :func:`practical_fixed_time_bound` — ``V̇ ≤ -aV^p - bV^q + c``
  (wu2025 Lemma 1, li2025 Lemma 3, xiong2025 Theorem 3's split);
* :func:`switched_fixed_time_bound` — ``V̇ ≤ -d1V - d2V^ι - d3V^j + d4``
  between switches, ``V(t_s) ≤ μV(t_s^-)``, dwell ``≥ Tc`` (kang2025 Lemma 6);
* :func:`xiong2025_observer_time` — per channel
  ``V̇ ≤ -εV^{1-1/(2μ)} - εV^{1+1/(2μ)}`` (xiong2025 Theorem 1);
* :func:`xiong2025_disturbance_observer_time` — two phases
  ``V̇_2 ≤ -r2V_2^{1+σ}``, then ``V̇_1 ≤ -r1V_1^{1-r}`` (xiong2025 Theorem 2);
* :func:`xiong2025_tracking_time` — ``Ẇ ≤ -ηW^{(1+μ1)/2} - ζW^{(1+μ2)/2} + Θ``
  after the disturbance observer (xiong2025 Theorem 3);

plus :func:`switched_fixed_time_curve` (``T_f`` against the dwell time, for
kang2025 Fig. 3), :func:`kang2025_coefficients` (kang2025 (31)/(62) constants
→ Lemma 6 constants) and :func:`xiong2025_observer_rate` (DFTO gains → ε).

The switched calculator (kang2025 Lemma 6 and its helpers) lives in
:mod:`stability._settling_switched` and is re-exported here; import every name
from this module.

Where a paper's printed statement claims more than its lemma proves, the
calculator implements what is proved and says so in its docstring.  Every
reading of the garbled source text is in docs/reconstruction/settling_lemmas.md
and every derivation, with the bound/measured ratios of the tests, in
docs/derivations/settling.md.  The corrections that change what is claimed:

* kang2025 Lemma 6 / (64): the residual set ``V ≤ min{...}`` holds only just
  before each switch; a jump can lift ``V`` to ``μ`` times it, so the set that
  holds for all ``t ≥ T_f`` is ``V ≤ μ·min{...}``.  When the initial time is
  not a switching instant, ``T_f`` needs one more jump's worth of time.
* li2025 Lemma 1 holds for ``c ∈ (1, 2]``; li2025's estimator exponent
  ``m ∈ (0, 1]`` needs ``m ≥ 1/2`` to be covered by it.
* wu2025 Lemma 1 typesets the residual radius as ``P/((1-q)Q1)^{1/c}``; the
  proof gives ``(P/((1-q)Q1))^{1/c}`` (the printed one is smaller when P > 1).
* xiong2025 Theorem 1 prints ``ε < 0`` and ``μ ∈ (0, 1]``; it needs ``ε > 0``
  and ``μ ≥ 1`` (its own example has μ = 2).

Examples
--------
>>> r = fixed_time_bound(a=1.0, b=1.0, p=0.5, q=1.5)
>>> print(f"{r.bound:.4f} {r.comparison_time:.4f}")
4.0000 3.1416
>>> r = switched_fixed_time_bound(d1=0.48, d2=1.3506, d3=2.4634, d4=0.0, iota=0.5, j=1.5,
...                               mu=6.16, Tc=6.0, chi=0.5)
>>> print(f"T_f = {r.bound:.3f} s, needs Tc > {r.min_dwell_time:.3f} s")
T_f = 9.787 s, needs Tc > 3.788 s
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np
import scipy.integrate
import scipy.special

from stability._checks import finite_number
from stability._settling_switched import (
    SwitchedSettlingTime,
    kang2025_coefficients,
    switched_fixed_time_bound,
    switched_fixed_time_curve,
)
from stability.errors import SpecError

__all__ = [
    "SettlingTime",
    "SwitchedSettlingTime",
    "fixed_time_bound",
    "symmetric_fixed_time_bound",
    "practical_fixed_time_bound",
    "switched_fixed_time_bound",
    "switched_fixed_time_curve",
    "kang2025_coefficients",
    "xiong2025_observer_rate",
    "xiong2025_observer_time",
    "xiong2025_disturbance_observer_time",
    "xiong2025_tracking_time",
]

Split = Literal["both", "sublinear", "superlinear"]

# Relative slack allowed between a closed-form bound and a quadrature of the
# same quantity (li2025 Lemma 1 is exact, so bound == comparison time there).
_REL_TOL = 1e-9


# --------------------------------------------------------------------------
# results
# --------------------------------------------------------------------------


@dataclass(frozen=True)
class SettlingTime:
    """A settling-time bound of a (practical) fixed-time inequality.

    Attributes
    ----------
    bound : float
        The lemma's bound: every ``V`` satisfying ``inequality`` has entered
        ``{V ≤ residual}`` by this time (and stays there), whatever ``V(0)``.
    residual : float
        Radius of the residual set in ``V`` (``0.0``: exact convergence).
    comparison_time : float
        Exact time for the comparison system (``inequality`` with equality)
        to reach ``residual`` from ``V0 = ∞``: the least bound the inequality
        allows; ``comparison_time ≤ bound``.
    time_from_v0 : float or None
        The same from the given ``V0`` (``None`` when no ``V0`` was given).
    inequality : str
        The differential inequality assumed, with the numbers.
    source : str
        Lemma (paper, equation) the bound comes from, and any correction.

    Examples
    --------
    >>> r = symmetric_fixed_time_bound(a=2.0, b=8.0, c=1.5)
    >>> print(f"{r.bound:.6f} {r.conservatism:.6f}")
    0.785398 1.000000
    >>> SettlingTime(1.0, 0.0, 2.0, None, "", "")
    Traceback (most recent call last):
    ...
    stability.errors.SpecError: comparison_time: expected a value <= bound = 1.0, got 2.0
    """

    bound: float
    residual: float
    comparison_time: float
    time_from_v0: float | None
    inequality: str
    source: str

    def __post_init__(self) -> None:
        finite_number(self.bound, "bound", low=0.0)
        finite_number(self.residual, "residual", low=0.0, low_open=False)
        finite_number(self.comparison_time, "comparison_time", low=0.0)
        # A comparison time above the bound would mean the bound is wrong.
        if self.comparison_time > self.bound * (1.0 + _REL_TOL):
            raise SpecError(
                "comparison_time", f"expected a value <= bound = {self.bound!r}, got {self.comparison_time!r}"
            )
        if self.time_from_v0 is not None:
            finite_number(self.time_from_v0, "time_from_v0", low=0.0, low_open=False)
            if self.time_from_v0 > self.comparison_time * (1.0 + _REL_TOL):
                raise SpecError(
                    "time_from_v0",
                    f"expected a value <= comparison_time = {self.comparison_time!r}, got {self.time_from_v0!r}",
                )

    @property
    def conservatism(self) -> float:
        """``bound / comparison_time`` (``≥ 1``; 1 means the lemma is tight)."""
        return self.bound / self.comparison_time


# --------------------------------------------------------------------------
# exact settling time of the comparison system
# --------------------------------------------------------------------------

# An exponent above this is treated as +inf in exp(): exp(700) ~ 1e304 is the
# last safe double, and a term that large makes the integrand 0 to 300 digits.
_EXP_CAP = 700.0


def _regularized_beta(m: float, log_u: float) -> float:
    """``I_x(m, 1-m)`` at ``x = u/(1+u)``, accurate for ``x`` near 0 and near 1.

    ``x`` and ``1 - x`` are both formed from ``log u`` (``expit``), so a huge
    ``V0`` (``u ~ 1e40``) does not round ``1 - x`` to zero before the
    complement is taken.
    """
    x = float(scipy.special.expit(log_u))
    if x <= 0.5:
        return float(scipy.special.betainc(m, 1.0 - m, x))
    return 1.0 - float(scipy.special.betainc(1.0 - m, m, float(scipy.special.expit(-log_u))))


def _fixed_time_exact(a: float, b: float, p: float, q: float, v0: float = math.inf) -> float:
    r"""Exact time for ``V̇ = -a V^p - b V^q`` (``0<p<1<q``) to go from ``v0`` to 0.

    With ``u = (b/a) V^{q-p}`` and ``m = (1-p)/(q-p) ∈ (0, 1)``,

    .. math:: T(V_0) = \int_0^{V_0} \frac{dV}{aV^p + bV^q}
              = \frac{(a/b)^m}{a (q-p)} B(m, 1-m)\, I_{x_0}(m, 1-m),
              \qquad x_0 = \frac{u_0}{1+u_0},

    and ``B(m, 1-m) = π / sin(π m)`` (so ``T(∞) = π (a/b)^m / (a (q-p) sin πm)``).
    Derivation: docs/derivations/settling.md §1.

    Examples
    --------
    >>> round(_fixed_time_exact(1.0, 1.0, 0.5, 1.5), 12) == round(math.pi, 12)
    True
    """
    m = (1.0 - p) / (q - p)
    scale = (a / b) ** m / (a * (q - p)) * math.pi / math.sin(math.pi * m)
    if math.isinf(v0):
        return scale
    if v0 <= 0.0:
        return 0.0
    log_u = math.log(b / a) + (q - p) * math.log(v0)
    return scale * _regularized_beta(m, log_u)


def _practical_time_exact(
    a: float, b: float, p: float, q: float, c: float, v_end: float, v0: float = math.inf
) -> float:
    r"""Exact time for ``V̇ = -a V^p - b V^q + c`` to fall from ``v0`` to ``v_end``.

    ``v_end`` must lie above the equilibrium (``a v_end^p + b v_end^q > c``),
    so the integrand ``1/(aV^p + bV^q - c)`` is finite on ``[v_end, v0]``.  In
    ``s = ln V`` the integrand ``1/(a e^{(p-1)s} + b e^{(q-1)s} - c e^{-s})``
    decays exponentially as ``s → ∞`` and has its hump near
    ``s* = ln(a/b)/(q-p)`` (where the two power terms are equal); ``quad``
    is split there.  Returns 0 when ``v0 <= v_end``.

    Examples
    --------
    With ``c = 0`` it is the closed form of :func:`_fixed_time_exact` minus the
    time from ``v_end`` to 0:

    >>> t = _practical_time_exact(1.0, 2.0, 0.5, 2.0, 0.0, 0.25)
    >>> abs(t - (_fixed_time_exact(1.0, 2.0, 0.5, 2.0) - _fixed_time_exact(1.0, 2.0, 0.5, 2.0, 0.25))) < 1e-10
    True
    """
    if v0 <= v_end:
        return 0.0

    def integrand(s: float) -> float:
        # Exponents capped: past _EXP_CAP the term dominates and the
        # integrand is 0 to double precision; the cap only avoids overflow.
        return 1.0 / (
            a * math.exp(min((p - 1.0) * s, _EXP_CAP))
            + b * math.exp(min((q - 1.0) * s, _EXP_CAP))
            - c * math.exp(min(-s, _EXP_CAP))
        )

    s_lo = math.log(v_end)
    s_hi = math.log(v0) if math.isfinite(v0) else math.inf
    s_star = math.log(a / b) / (q - p)
    cuts = [s_lo] + [s for s in (s_star,) if s_lo < s < s_hi] + [s_hi]
    total = 0.0
    for lo, hi in zip(cuts[:-1], cuts[1:]):
        val, _err = scipy.integrate.quad(integrand, lo, hi, limit=200, epsabs=0.0, epsrel=1e-12)
        total += val
    return total


# --------------------------------------------------------------------------
# smooth fixed-time lemmas
# --------------------------------------------------------------------------


def _exponents(p: object, q: object, names: tuple[str, str] = ("p", "q")) -> tuple[float, float]:
    """Validate ``0 < p < 1 < q`` (the sub- and super-linear exponents)."""
    return finite_number(p, names[0], low=0.0, high=1.0), finite_number(q, names[1], low=1.0)


def _v0(v0: object) -> float | None:
    if v0 is None:
        return None
    # V0 = inf is allowed: it is the worst case the bound covers.
    if isinstance(v0, float | int) and not isinstance(v0, bool) and v0 == math.inf:
        return math.inf
    return finite_number(v0, "v0", low=0.0, low_open=False)


def fixed_time_bound(a: float, b: float, p: float, q: float, *, v0: float | None = None) -> SettlingTime:
    r"""Fixed-time bound of ``V̇ ≤ -a V^p - b V^q``, ``0 < p < 1 < q``.

    .. math:: T \le \frac{1}{a(1-p)} + \frac{1}{b(q-1)}

    (Polyakov 2012, IEEE TAC 57(8), Lemma 1 with ``k = 1``; the same bound is
    wu2025 Lemma 1 / li2025 Lemma 3 with no constant term).  Proof: from
    ``∞`` to 1 under ``-bV^q`` alone takes at most ``1/(b(q-1))``, from 1 to
    0 under ``-aV^p`` alone at most ``1/(a(1-p))``.

    ``comparison_time`` is the exact worst case ``∫_0^∞ dV/(aV^p + bV^q)`` in
    closed form (an incomplete Beta function, docs/derivations/settling.md
    §1); ``time_from_v0`` the same from ``v0``.

    Parameters
    ----------
    a, b : float
        Gains ``> 0`` of the sub-linear (``V^p``) and super-linear (``V^q``) terms.
    p, q : float
        Exponents, ``0 < p < 1 < q``.
    v0 : float, optional
        Initial value ``V(0) ≥ 0`` for ``time_from_v0``.

    Returns
    -------
    SettlingTime
        With ``residual = 0``.

    Raises
    ------
    SpecError
        A gain is not ``> 0`` or an exponent is outside its range.

    Examples
    --------
    >>> r = fixed_time_bound(2.0, 0.5, 0.5, 3.0, v0=1e6)
    >>> print(f"{r.bound:.4f} {r.comparison_time:.4f} {r.time_from_v0:.4f}")
    2.0000 1.4105 1.4105
    >>> fixed_time_bound(1.0, 1.0, 1.5, 3.0)
    Traceback (most recent call last):
    ...
    stability.errors.SpecError: p: expected a finite number in (0, 1), got 1.5
    """
    a, b = finite_number(a, "a", low=0.0), finite_number(b, "b", low=0.0)
    p, q = _exponents(p, q)
    v = _v0(v0)
    return SettlingTime(
        bound=1.0 / (a * (1.0 - p)) + 1.0 / (b * (q - 1.0)),
        residual=0.0,
        comparison_time=_fixed_time_exact(a, b, p, q),
        time_from_v0=None if v is None else _fixed_time_exact(a, b, p, q, v),
        inequality=f"dV/dt <= -{a:g} V^{p:g} - {b:g} V^{q:g}",
        source="Polyakov 2012 (IEEE TAC 57(8)) Lemma 1, k = 1",
    )


def symmetric_fixed_time_bound(a: float, b: float, c: float, *, v0: float | None = None) -> SettlingTime:
    r"""Fixed-time bound of ``V̇ ≤ -a V^c - b V^{2-c}``, ``1 < c < 2`` (li2025 Lemma 1).

    .. math:: T \le \frac{\pi}{2\sqrt{ab}\,(c-1)}

    li2025 Lemma 1 (its eq. (3)), from Parsegov et al. 2012.  The bound is
    **exact** for the comparison system: with ``k = c - 1`` and ``u = V^k``,
    ``∫_0^∞ dV/(aV^{1+k} + bV^{1-k}) = (1/k)∫_0^∞ du/(b + a u²) = π/(2k√(ab))``
    (so ``conservatism == 1``).  Here ``c`` is the super-linear exponent
    (li2025 states ``c ∈ (1, 2)``; then ``2 - c ∈ (0, 1)``).

    Parameters
    ----------
    a, b : float
        Gains ``> 0`` of ``V^c`` and ``V^{2-c}``.
    c : float
        Exponent in ``(1, 2]`` (li2025 states ``(1, 2)``; ``c = 2`` is the
        limit ``V̇ ≤ -aV² - b``, same formula).
    v0 : float, optional
        Initial value for ``time_from_v0``.

    Returns
    -------
    SettlingTime

    Examples
    --------
    li2025 (21): ``ė = -C sig^{1-1/m}(e) - D sig^{1+1/m}(e)`` with ``V = e²/2``
    gives ``a = D 2^{1+k}``, ``b = C 2^{1-k}``, ``k = 1/(2m)`` and
    ``T = π m / (2√(CD))``:

    >>> C, D, m = 2.0, 3.0, 0.8
    >>> k = 1 / (2 * m)
    >>> r = symmetric_fixed_time_bound(D * 2 ** (1 + k), C * 2 ** (1 - k), 1 + k)
    >>> abs(r.bound - math.pi * m / (2 * math.sqrt(C * D))) < 1e-12
    True
    """
    a, b = finite_number(a, "a", low=0.0), finite_number(b, "b", low=0.0)
    c = finite_number(c, "c")
    # c = 2 (a constant term b) still gives the integral π/(2√(ab)); above 2
    # the "sub-linear" power 2 - c is negative and the lemma does not apply.
    if not 1.0 < c <= 2.0:
        raise SpecError("c", f"expected a number in (1, 2], got {c!r}")
    v = _v0(v0)
    bound = math.pi / (2.0 * math.sqrt(a * b) * (c - 1.0))
    # The closed form and the Beta-function route agree to rounding; the
    # comparison time is capped at the bound so that "exact" stays exact.
    exact = min(bound, _fixed_time_exact(b, a, 2.0 - c, c))
    from_v0 = None if v is None else min(exact, _fixed_time_exact(b, a, 2.0 - c, c, v))
    return SettlingTime(
        bound=bound,
        residual=0.0,
        comparison_time=exact,
        time_from_v0=from_v0,
        inequality=f"dV/dt <= -{a:g} V^{c:g} - {b:g} V^{2.0 - c:g}",
        source="li2025 Lemma 1 eq. (3) (Parsegov et al. 2012); exact for the comparison system",
    )


def practical_fixed_time_bound(
    a: float,
    b: float,
    p: float,
    q: float,
    c: float,
    *,
    theta: float,
    split: Split = "both",
    v0: float | None = None,
) -> SettlingTime:
    r"""Practical fixed-time bound of ``V̇ ≤ -a V^p - b V^q + c``, ``0 < p < 1 < q``.

    A fraction ``1 - θ`` of the chosen term(s) is spent on ``c``.  Outside the
    residual set the inequality becomes a fixed-time one with the rest:

    * ``split="both"``: ``r = min{(c/((1-θ)a))^{1/p}, (c/((1-θ)b))^{1/q}}``,
      ``T ≤ 1/(θa(1-p)) + 1/(θb(q-1))``;
    * ``split="sublinear"``: ``r = (c/((1-θ)a))^{1/p}``,
      ``T ≤ 1/(θa(1-p)) + 1/(b(q-1))``;
    * ``split="superlinear"``: ``r = (c/((1-θ)b))^{1/q}``,
      ``T ≤ 1/(a(1-p)) + 1/(θb(q-1))``.

    ``"both"`` is wu2025 Lemma 1 (``Q1, Q2, c, c̄, P, q`` = ``a, b, p, q, c, θ``)
    and li2025 Lemma 3 (``α, β, p, q, η, ϖ`` with li2025's ``p > 1 > q``: pass
    ``a=β, b=α, p=q_li, q=p_li``); ``"sublinear"`` is the form xiong2025
    Theorem 3 uses.  Proof: if ``V > r`` then the ``(1-θ)`` part alone exceeds
    ``c``, so ``V̇ ≤ -θ(...)``; and ``V̇ < 0`` on ``V = r``, so the set is
    invariant (docs/derivations/settling.md §2).

    ``comparison_time`` is the exact time for ``V̇ = -aV^p - bV^q + c`` from
    ``∞`` to ``r`` (``quad`` in ``ln V``).

    Parameters
    ----------
    a, b : float
        Gains ``> 0``.
    p, q : float
        Exponents, ``0 < p < 1 < q``.
    c : float
        Constant term ``≥ 0``.
    theta : float
        Splitting factor in ``(0, 1)`` (``1`` allowed only when ``c = 0``).
    split : {"both", "sublinear", "superlinear"}
        Which term(s) pay for ``c``.
    v0 : float, optional
        Initial value for ``time_from_v0``.

    Returns
    -------
    SettlingTime

    Raises
    ------
    SpecError
        Bad gain, exponent, ``theta`` or ``split``.

    Examples
    --------
    >>> r = practical_fixed_time_bound(1.0, 1.0, 0.5, 2.0, 0.1, theta=0.5)
    >>> print(f"{r.residual:.4f} {r.bound:.4f} {r.comparison_time:.4f}")
    0.0400 6.0000 2.3709
    >>> practical_fixed_time_bound(1.0, 1.0, 0.5, 2.0, 0.1, theta=1.0)
    Traceback (most recent call last):
    ...
    stability.errors.SpecError: theta: expected a number in (0, 1) when c > 0, got 1.0
    """
    a, b = finite_number(a, "a", low=0.0), finite_number(b, "b", low=0.0)
    p, q = _exponents(p, q)
    c = finite_number(c, "c", low=0.0, low_open=False)
    theta = finite_number(theta, "theta")
    # θ = 1 leaves nothing to absorb c: only meaningful without a constant.
    if not (0.0 < theta < 1.0 or (theta == 1.0 and c == 0.0)):
        cond = "(0, 1) when c > 0" if c > 0.0 else "(0, 1]"
        raise SpecError("theta", f"expected a number in {cond}, got {theta!r}")
    if split not in ("both", "sublinear", "superlinear"):
        raise SpecError("split", f"expected 'both', 'sublinear' or 'superlinear', got {split!r}")
    v = _v0(v0)

    ta = theta if split in ("both", "sublinear") else 1.0
    tb = theta if split in ("both", "superlinear") else 1.0
    bound = 1.0 / (ta * a * (1.0 - p)) + 1.0 / (tb * b * (q - 1.0))
    if c == 0.0:
        r = 0.0
        exact = _fixed_time_exact(a, b, p, q)
        from_v0 = None if v is None else _fixed_time_exact(a, b, p, q, v)
    else:
        candidates = []
        if split in ("both", "sublinear"):
            candidates.append((c / ((1.0 - theta) * a)) ** (1.0 / p))
        if split in ("both", "superlinear"):
            candidates.append((c / ((1.0 - theta) * b)) ** (1.0 / q))
        r = min(candidates)
        exact = _practical_time_exact(a, b, p, q, c, r)
        from_v0 = None if v is None else _practical_time_exact(a, b, p, q, c, r, v)
    return SettlingTime(
        bound=bound,
        residual=r,
        comparison_time=exact,
        time_from_v0=from_v0,
        inequality=f"dV/dt <= -{a:g} V^{p:g} - {b:g} V^{q:g} + {c:g}  (theta = {theta:g}, split = {split})",
        source="wu2025 Lemma 1 / li2025 Lemma 3 (split 'both'); xiong2025 Theorem 3 (split 'sublinear')",
    )


# --------------------------------------------------------------------------
# xiong2025 Theorems 1-3
# --------------------------------------------------------------------------


def _observer_mu(mu: object) -> float:
    m = finite_number(mu, "mu")
    # The DFTO has sig^{1-1/μ}: a negative power of the error for μ < 1.
    if not m >= 1.0:
        raise SpecError("mu", f"expected an exponent parameter >= 1, got {m!r}")
    return m


def xiong2025_observer_rate(alpha: float, beta: float, lambda_min: float, n_followers: int, mu: float) -> float:
    r"""Largest ε the DFTO gains of xiong2025 Theorem 1 (4) guarantee.

    Theorem 1 sets ``α_k = ε/(2λ)^{1-1/(2μ)}`` and
    ``β_k = ε N^{1/(2μ)}/(2λ)^{1+1/(2μ)}``, ``λ = λ_min(L + B)``.  With
    ``V = x̃ᵀ(L+B)x̃/2`` per channel, ``ξ = (L+B)x̃`` and ``ξᵀξ ≥ 2λV`` this
    gives ``V̇ ≤ -ε V^{1-1/(2μ)} - ε V^{1+1/(2μ)}``; larger gains only help, so
    ``ε = min(α(2λ)^{1-1/(2μ)}, β N^{-1/(2μ)} (2λ)^{1+1/(2μ)})``.

    Parameters
    ----------
    alpha, beta : float
        DFTO gains ``α_k``, ``β_k`` (``> 0``; the smallest over ``k``).
    lambda_min : float
        ``λ_min(L + B) > 0``.
    n_followers : int
        ``N ≥ 1``.
    mu : float
        Exponent parameter ``μ ≥ 1``.

    Returns
    -------
    float
        ε for :func:`xiong2025_observer_time`.

    Examples
    --------
    xiong2025 Remark 8 (α = 2.7, β = 7.8, μ = 2, λ_min = 0.1338, N = 5):
    both gains give ε ≈ 1, which is how the reading was confirmed.

    >>> round(xiong2025_observer_rate(2.7, 7.8, 0.1338, 5, 2.0), 4)
    1.0039
    """
    al = finite_number(alpha, "alpha", low=0.0)
    be = finite_number(beta, "beta", low=0.0)
    lam = finite_number(lambda_min, "lambda_min", low=0.0)
    if isinstance(n_followers, bool) or not isinstance(n_followers, int | np.integer) or n_followers < 1:
        raise SpecError("n_followers", f"expected an integer >= 1, got {n_followers!r}")
    m = _observer_mu(mu)
    k = 1.0 / (2.0 * m)
    return min(al * (2.0 * lam) ** (1.0 - k), be * float(n_followers) ** (-k) * (2.0 * lam) ** (1.0 + k))


def xiong2025_observer_time(n: int, mu: float, epsilon: float) -> SettlingTime:
    r"""DFTO settling bound of xiong2025 Theorem 1: ``T_o = n μ π / ε``.

    Assumes, for each of the ``n`` state channels ``k`` once channels
    ``1..k-1`` have converged (the cascade of [38]),
    ``V̇_k ≤ -ε V_k^{1-1/(2μ)} - ε V_k^{1+1/(2μ)}`` — li2025 Lemma 1's form with
    ``a = b = ε``, ``c = 1 + 1/(2μ)``, whose exact time is ``π μ / ε``; the
    channels add up.  xiong2025 prints ``ε < 0`` and ``μ ∈ (0, 1]``; read
    ``ε > 0`` (the gains are positive) and ``μ ≥ 1`` (the observer has
    ``sig^{1-1/μ}``; the paper's own example uses μ = 2).

    Parameters
    ----------
    n : int
        Number of state channels (``≥ 1``).
    mu : float
        Exponent parameter ``μ ≥ 1``.
    epsilon : float
        ``ε > 0`` (e.g. from :func:`xiong2025_observer_rate`).

    Returns
    -------
    SettlingTime
        ``bound = n π μ / ε``, ``residual = 0``.

    Examples
    --------
    >>> r = xiong2025_observer_time(3, 2.0, 1.0)
    >>> print(f"{r.bound:.4f} {r.conservatism:.1f}")
    18.8496 1.0
    """
    if isinstance(n, bool) or not isinstance(n, int | np.integer) or n < 1:
        raise SpecError("n", f"expected an integer >= 1, got {n!r}")
    m = _observer_mu(mu)
    eps = finite_number(epsilon, "epsilon", low=0.0)
    channel = symmetric_fixed_time_bound(eps, eps, 1.0 + 1.0 / (2.0 * m))
    return SettlingTime(
        bound=n * channel.bound,
        residual=0.0,
        comparison_time=n * channel.comparison_time,
        time_from_v0=None,
        inequality=f"each of {n} channels in cascade: {channel.inequality}",
        source="xiong2025 Theorem 1 (T_o = n mu pi / eps; eps > 0, mu >= 1 read for the printed eps < 0, mu in (0,1])",
    )


def xiong2025_disturbance_observer_time(
    lambda_max_p1: float,
    lambda_min_p2: float,
    r1: float,
    r2: float,
    rho: float,
    varrho: float,
    *,
    upsilon: float | None = None,
) -> SettlingTime:
    r"""FTDO settling bound of xiong2025 Theorem 2.

    .. math:: T_{ob} \le \frac{\lambda_{\max}^r(P_1)}{r_1 r} + \frac{1}{r_2\,\sigma\,\Upsilon^\sigma},
              \qquad r = 1-\rho,\ \sigma = \varrho - 1,\ 0 < \Upsilon \le \lambda_{\min}(P_2).

    Assumed (the proof is omitted in xiong2025 and refers to [44]): a far
    phase ``V̇_2 ≤ -r2 V_2^{1+σ}`` with ``V_2 = ζᵀP_2ζ`` until ``V_2 ≤ Υ``
    (then ``|ζ| ≤ 1``, so ``V_1 = ζᵀP_1ζ ≤ λ_max(P_1)``), followed by a near
    phase ``V̇_1 ≤ -r1 V_1^{1-r}``.  The two terms are the exact times of the
    two comparison systems (``∞ → Υ`` and ``λ_max(P_1) → 0``), so the bound
    is tight for them.  ``r_i = λ_min(Q_i)/λ_max(P_i)``.

    Parameters
    ----------
    lambda_max_p1, lambda_min_p2, r1, r2 : float
        Positive constants of the two Lyapunov functions.
    rho, varrho : float
        FTDO exponents, ``0 < ρ < 1 < ϱ``.
    upsilon : float, optional
        ``Υ ∈ (0, λ_min(P_2)]``; default ``λ_min(P_2)`` (the smallest bound).

    Returns
    -------
    SettlingTime
        ``residual = 0``; ``comparison_time == bound``.

    Raises
    ------
    SpecError
        A constant is not ``> 0``, ``ρ ∉ (0, 1)``, ``ϱ ≤ 1`` or ``Υ > λ_min(P_2)``.

    Examples
    --------
    >>> r = xiong2025_disturbance_observer_time(2.0, 0.5, 0.25, 0.5, 0.8, 1.2)
    >>> print(f"{r.bound:.4f}")
    34.4610
    """
    lp1 = finite_number(lambda_max_p1, "lambda_max_p1", low=0.0)
    lp2 = finite_number(lambda_min_p2, "lambda_min_p2", low=0.0)
    r1f, r2f = finite_number(r1, "r1", low=0.0), finite_number(r2, "r2", low=0.0)
    rhof, vrf = _exponents(rho, varrho, ("rho", "varrho"))
    ups = lp2 if upsilon is None else finite_number(upsilon, "upsilon", low=0.0)
    if ups > lp2:
        raise SpecError("upsilon", f"expected a value in (0, lambda_min_p2 = {lp2!r}], got {ups!r}")
    r, sigma = 1.0 - rhof, vrf - 1.0
    bound = lp1**r / (r1f * r) + 1.0 / (r2f * sigma * ups**sigma)
    return SettlingTime(
        bound=bound,
        residual=0.0,
        comparison_time=bound,
        time_from_v0=None,
        inequality=(
            f"dV2/dt <= -{r2f:g} V2^{1 + sigma:g} until V2 <= {ups:g}, "
            f"then dV1/dt <= -{r1f:g} V1^{1 - r:g} from V1 <= {lp1:g}"
        ),
        source="xiong2025 Theorem 2 (two-phase bound; proof in its ref. [44])",
    )


def xiong2025_tracking_time(
    eta: float,
    zeta: float,
    mu1: float,
    mu2: float,
    disturbance_bound: float,
    observer_time: float,
    *,
    theta: float | None = None,
) -> SettlingTime:
    r"""ASDE tracking settling bound of xiong2025 Theorem 3, eq. (31)/(41).

    Assumes, after the FTDO has converged (``t ≥ T_ob``),

    .. math:: \dot W \le -\eta W^{(1+\mu_1)/2} - \zeta W^{(1+\mu_2)/2} + \Theta,
              \qquad 0 < \mu_1 < 1 < \mu_2,

    with xiong2025's ``η = 2^{(1+μ1)/2} min{K_j2, κ_j1/τ_j}``,
    ``ζ = 2^{(1+μ2)/2} (2n-1)^{(1-μ2)/2} min{K_j3, κ_j3/τ_j}`` and
    ``Θ ≤ ½Σδ_j² + ½ΣB_j²``.  Split ``θ = 2^{(1+μ1)/2} - 1`` (xiong2025's
    choice, default) of the η-term only (:func:`practical_fixed_time_bound`,
    ``split="sublinear"``):

    .. math:: T_{ic} = T_{ob} + \frac{2}{\zeta(\mu_2 - 1)} + \frac{2}{\eta\,\theta\,(1-\mu_1)},
              \qquad W \le \Big(\frac{\Theta}{(1-\theta)\eta}\Big)^{2/(1+\mu_1)}.

    ``comparison_time`` is ``T_ob`` plus the exact time of the comparison
    system from ``W = ∞``.

    Parameters
    ----------
    eta, zeta : float
        ``η, ζ > 0`` of (30).
    mu1, mu2 : float
        Exponents ``0 < μ1 < 1 < μ2``.
    disturbance_bound : float
        ``Θ ≥ 0`` after the FTDO has converged.
    observer_time : float
        ``T_ob ≥ 0`` (:func:`xiong2025_disturbance_observer_time`, max over ``j``).
    theta : float, optional
        Split of the η term, default ``2^{(1+μ1)/2} - 1``.

    Returns
    -------
    SettlingTime
        ``bound = T_ic``, ``residual`` the radius of (39).

    Examples
    --------
    xiong2025 Remark 8 gains (η = 2^{0.75}·0.8, ζ = 2^{1.05}·5^{-0.05}·0.1):

    >>> eta = 2 ** 0.75 * 0.8
    >>> zeta = 2 ** 1.05 * 5 ** -0.05 * 0.1
    >>> r = xiong2025_tracking_time(eta, zeta, 0.5, 1.1, 1.0, observer_time=0.0)
    >>> print(f"{r.bound:.2f} {r.residual:.4f}")
    109.05 3.0991
    """
    eta_f, zeta_f = finite_number(eta, "eta", low=0.0), finite_number(zeta, "zeta", low=0.0)
    m1 = finite_number(mu1, "mu1", low=0.0, high=1.0)
    m2 = finite_number(mu2, "mu2", low=1.0)
    theta_bound = finite_number(disturbance_bound, "disturbance_bound", low=0.0, low_open=False)
    t_ob = finite_number(observer_time, "observer_time", low=0.0, low_open=False)
    p, q = (1.0 + m1) / 2.0, (1.0 + m2) / 2.0
    th = 2.0**p - 1.0 if theta is None else theta
    part = practical_fixed_time_bound(eta_f, zeta_f, p, q, theta_bound, theta=th, split="sublinear")
    return SettlingTime(
        bound=t_ob + part.bound,
        residual=part.residual,
        comparison_time=t_ob + part.comparison_time,
        time_from_v0=None,
        inequality=f"for t >= T_ob = {t_ob:g}: {part.inequality}",
        source="xiong2025 Theorem 3 eq. (31) (theta = 2^((1+mu1)/2) - 1 by default, residual (39))",
    )
