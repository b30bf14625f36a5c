r"""kang2025 Lemma 6: fixed-time settling under switching with jumps.

The switched calculator of :mod:`stability.settling`, kept in its own module
because its proof (docs/derivations/settling.md §4) and its corrections are
its own.  Import the names from :mod:`stability.settling`, which re-exports
:class:`SwitchedSettlingTime`, :func:`switched_fixed_time_bound`,
:func:`switched_fixed_time_curve` and :func:`kang2025_coefficients`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from stability._checks import finite_number
from stability.errors import SpecError

__all__ = [
    "SwitchedSettlingTime",
    "switched_fixed_time_bound",
    "switched_fixed_time_curve",
    "kang2025_coefficients",
]


@dataclass(frozen=True)
class SwitchedSettlingTime:
    """Settling bound of kang2025 Lemma 6 (switched, with jumps at switches).

    Attributes
    ----------
    bound : float
        ``T_f``: by ``t0 + T_f`` every ``V`` satisfying the assumptions has
        entered ``{V ≤ residual_before_switch}`` (``V = 0`` when ``d4 = 0``).
    residual : float
        ``μ · residual_before_switch``: ``V(t) ≤ residual`` for **all**
        ``t ≥ t0 + T_f`` (a switch may lift ``V`` by ``μ`` right after it).
    residual_before_switch : float
        ``r = min{(d4/((1-χ)d2))^{1/ι}, (d4/((1-χ)d3))^{1/j}}`` (the set printed
        in kang2025 (64)); after ``T_f`` it holds just before every switch and
        from ``ln μ / d1`` after each switch until the next one.
    decay_rate : float
        ``d̃ = d1 - ln μ / Tc > 0``, the linear rate left after paying for the
        jumps.
    min_dwell_time : float
        ``ln μ / d1``: the lemma needs ``Tc`` strictly above it.
    inequality : str
        The assumptions, with the numbers.
    source : str
        Lemma and corrections.

    Examples
    --------
    >>> r = switched_fixed_time_bound(1.0, 1.0, 1.0, 1.0, 0.5, 2.0, mu=4.0, Tc=2.0, chi=0.5)
    >>> print(f"{r.residual_before_switch:.4f} {r.residual:.4f}")
    1.4142 5.6569
    """

    bound: float
    residual: float
    residual_before_switch: float
    decay_rate: float
    min_dwell_time: float
    inequality: str
    source: str

    def __post_init__(self) -> None:
        finite_number(self.bound, "bound", low=0.0)
        finite_number(self.residual_before_switch, "residual_before_switch", low=0.0, low_open=False)
        finite_number(self.decay_rate, "decay_rate", low=0.0)
        finite_number(self.min_dwell_time, "min_dwell_time", low=0.0, low_open=False)
        # The all-time set contains the pre-switch one (μ ≥ 1).
        if not self.residual >= self.residual_before_switch:
            raise SpecError(
                "residual",
                f"expected a value >= residual_before_switch = {self.residual_before_switch!r}, got {self.residual!r}",
            )


def _constants(
    d1: object, d2: object, d3: object, iota: object, j: object, mu: object, chi: object, d4: float
) -> tuple[float, float, float, float, float, float, float]:
    """Validate the Lemma 6 constants; ``χ = 1`` is allowed only when ``d4 = 0``."""
    d1f, d2f, d3f = (finite_number(v, n, low=0.0) for v, n in ((d1, "d1"), (d2, "d2"), (d3, "d3")))
    iotaf = finite_number(iota, "iota", low=0.0, high=1.0)
    jf = finite_number(j, "j", low=1.0)
    muf = finite_number(mu, "mu", low=1.0, low_open=False)
    chif = finite_number(chi, "chi", low=0.0)
    # χ = 1 leaves nothing of d2, d3 to dominate d4: only meaningful for d4 = 0.
    if not (chif < 1.0 or (chif == 1.0 and d4 == 0.0)):
        cond = "(0, 1) when d4 > 0" if d4 > 0.0 else "(0, 1]"
        raise SpecError("chi", f"expected a number in {cond}, got {chif!r}")
    return d1f, d2f, d3f, iotaf, jf, muf, chif


def _dwell(field: str, Tc: object, d1: float, mu: float) -> float:
    """Validate ``Tc > ln μ / d1`` (``Tc = inf``: no switching) and return it."""
    if isinstance(Tc, float | int | np.floating) and not isinstance(Tc, bool) and Tc == math.inf:
        return math.inf
    t = finite_number(Tc, field)
    t_min = math.log(mu) / d1
    if not (t > t_min and t > 0.0):
        raise SpecError(field, f"expected a dwell time > ln(mu)/d1 = {t_min:.6g}, got {t!r}")
    return t


def _numerator(d1: float, d2: float, d3: float, iota: float, j: float, chi: float) -> float:
    """``(1/(1-ι)) ln(1 + d1/(χd2)) + (1/(j-1)) ln(1 + d1/(χd3))`` (kang2025 (13))."""
    return math.log1p(d1 / (chi * d2)) / (1.0 - iota) + math.log1p(d1 / (chi * d3)) / (j - 1.0)


def switched_fixed_time_bound(
    d1: float,
    d2: float,
    d3: float,
    d4: float,
    iota: float,
    j: float,
    *,
    mu: float,
    Tc: float,
    chi: float,
    start_at_switch: bool = True,
) -> SwitchedSettlingTime:
    r"""Fixed time and residual set of kang2025 Lemma 6 (switching with jumps).

    Assumes, on every dwell interval ``[t_s, t_{s+1})`` with ``t_{s+1} - t_s ≥ Tc``,

    .. math:: \dot V \le -d_1 V - d_2 V^{\iota} - d_3 V^{j} + d_4,
              \qquad V(t_s) \le \mu V(t_s^-),

    ``0 < ι < 1 < j``, ``μ ≥ 1`` and ``Tc > ln μ / d1``.  Then with
    ``d̃ = d1 - ln μ / Tc`` (kang2025 (13), read with ``d1`` inside the
    logarithms as printed)

    .. math:: T_f = \frac{1}{\tilde d}\Big[\frac{1}{1-\iota}\ln\Big(1+\frac{d_1}{\chi d_2}\Big)
                    + \frac{1}{j-1}\ln\Big(1+\frac{d_1}{\chi d_3}\Big)\Big]

    and ``V ≤ r = min{(d4/((1-χ)d2))^{1/ι}, (d4/((1-χ)d3))^{1/j}}`` is reached by
    ``t0 + T_f``.  Proof (docs/derivations/settling.md §4): in ``y = V^{1-j}``
    and ``y = V^{1-ι}`` the flow is linear in ``y`` with rate ``d1``, a jump
    multiplies ``y + const`` by at most ``μ^{j-1}`` resp. ``μ^{1-ι}``, and at
    most ``(t - t0)/Tc`` jumps occur in ``(t0, t]`` when ``t0`` is a switching
    instant; ending the first phase when the jump-discounted clock
    ``d1(t-t0) - N ln μ`` reaches the first term makes the jump budget of the
    two phases add up without an extra factor ``μ``.

    **Corrections to kang2025.**  (i) The residual set (64) does not hold for
    all ``t > T_f``: a jump from ``V = r`` lands at ``μ r``.  Proved instead:
    ``V(t) ≤ μ r`` for all ``t ≥ t0 + T_f`` (``residual``), and ``V ≤ r``
    just before every switch (``residual_before_switch``).  (ii) If ``t0`` is
    not a switching instant (the first jump may come at any ``t > t0``), one
    extra jump is possible: ``T_f`` grows by ``min(Tc, ln μ / d̃)``
    (``start_at_switch=False``).  (iii) Lemma 6's "``V ≤ ε`` for any ε > 0"
    holds only for ``d4 = 0``.

    Parameters
    ----------
    d1, d2, d3 : float
        Gains ``> 0`` of ``V``, ``V^ι``, ``V^j``.
    d4 : float
        Constant ``≥ 0``.
    iota, j : float
        Exponents, ``0 < ι < 1 < j``.
    mu : float
        Jump factor ``μ ≥ 1`` (kang2025: ``Ξ0``).
    Tc : float
        Minimum dwell time, ``> ln μ / d1``; ``inf`` for no switching.
    chi : float
        ``χ ∈ (0, 1)`` (``1`` allowed when ``d4 = 0``).  Larger χ: smaller
        ``T_f``, larger residual set (kang2025 Fig. 3).
    start_at_switch : bool
        ``True`` (kang2025: σ switches at ``s·Tc``, ``t0 = 0``): the first jump
        comes no earlier than ``t0 + Tc``.

    Returns
    -------
    SwitchedSettlingTime

    Raises
    ------
    SpecError
        Bad constant, ``χ ∉ (0, 1)``, ``μ < 1`` or ``Tc ≤ ln μ / d1``.

    Examples
    --------
    >>> r = switched_fixed_time_bound(1.0, 1.0, 1.0, 0.0, 0.5, 2.0, mu=math.e, Tc=2.0, chi=1.0)
    >>> print(f"{r.bound:.4f} {r.decay_rate:.2f} {r.residual}")
    4.1589 0.50 0.0
    >>> switched_fixed_time_bound(1.0, 1.0, 1.0, 0.0, 0.5, 2.0, mu=math.e, Tc=0.9, chi=1.0)
    Traceback (most recent call last):
    ...
    stability.errors.SpecError: Tc: expected a dwell time > ln(mu)/d1 = 1, got 0.9
    """
    d4 = finite_number(d4, "d4", low=0.0, low_open=False)
    d1, d2, d3, iota, j, mu, chi = _constants(d1, d2, d3, iota, j, mu, chi, d4)
    Tc = _dwell("Tc", Tc, d1, mu)
    ln_mu = math.log(mu)
    d_tilde = d1 - ln_mu / Tc
    bound = _numerator(d1, d2, d3, iota, j, chi) / d_tilde
    if not start_at_switch:
        # One jump may come right after t0: pay it by the counting argument
        # (ln μ / d̃) or by waiting for the first switch (< Tc), whichever is less.
        bound += min(Tc, ln_mu / d_tilde)
    if d4 == 0.0:
        r = 0.0
    else:
        r = min(_power(d4 / ((1.0 - chi) * d2), 1.0 / iota), _power(d4 / ((1.0 - chi) * d3), 1.0 / j))
        if not math.isfinite(r):
            raise SpecError("iota", f"expected a residual set within float64, got min((d4/((1-chi) d2))^(1/iota), "
                                    f"(d4/((1-chi) d3))^(1/j)) beyond it (iota = {iota:g}, j = {j:g})")
    return SwitchedSettlingTime(
        bound=bound,
        residual=mu * r,
        residual_before_switch=r,
        decay_rate=d_tilde,
        min_dwell_time=ln_mu / d1,
        inequality=(
            f"dV/dt <= -{d1:g} V - {d2:g} V^{iota:g} - {d3:g} V^{j:g} + {d4:g} between switches, "
            f"V(t_s) <= {mu:g} V(t_s^-), dwell >= {Tc:g}, chi = {chi:g}"
            + ("" if start_at_switch else ", t0 not a switching instant")
        ),
        source="kang2025 Lemma 6 eqs. (12)-(13); residual corrected to mu*min{...} (docs/derivations/settling.md §4)",
    )


def _power(base: float, exponent: float) -> float:
    """``base ** exponent`` for ``base >= 0``, ``inf`` where it overflows float64 (a tiny ι makes 1/ι huge)."""
    try:
        return base ** exponent
    except OverflowError:
        return math.inf


def switched_fixed_time_curve(
    Tc: float | Sequence[float] | NDArray[np.float64],
    *,
    d1: float,
    d2: float,
    d3: float,
    iota: float,
    j: float,
    mu: float,
    chi: float,
    start_at_switch: bool = True,
) -> NDArray[np.float64]:
    r"""``T_f`` of :func:`switched_fixed_time_bound` for an array of dwell times.

    For kang2025 Fig. 3 (``T_f`` against ``Tc`` for several χ; (31) with
    ``T_c min`` in place of ``T_c``): take the constants from
    :func:`kang2025_coefficients`.  ``T_f`` does not depend on ``d4``.  As
    ``Tc → ∞``, ``T_f`` tends to its fixed-topology value (``d̃ → d1``); as
    ``Tc ↓ ln μ / d1`` it blows up.

    Parameters
    ----------
    Tc : float or array_like
        Dwell times, each ``> ln μ / d1`` (``inf`` allowed).
    d1, d2, d3, iota, j, mu, chi, start_at_switch
        As in :func:`switched_fixed_time_bound` (``chi = 1`` allowed).

    Returns
    -------
    numpy.ndarray
        ``T_f``, with the shape of ``Tc``.

    Raises
    ------
    SpecError
        As :func:`switched_fixed_time_bound`; a bad entry is named ``Tc[i]``
        (flat index).

    Examples
    --------
    kang2025 §4.1 (Ξ0 = 6.16, Ξ1 = 0.48, Ξ2 = 1.824, a = 0.5, b = 1.5,
    κ_a = 1, κ_b = 2, N = 8, χ = 0.5):

    >>> k = kang2025_coefficients(Xi0=6.16, Xi1=0.48, Xi2=1.824, kappa_a=1.0, kappa_b=2.0, N=8, a=0.5, b=1.5)
    >>> np.round(switched_fixed_time_curve([4.0, 6.0, 8.5, np.inf], chi=0.5, **k), 3)
    array([67.978,  9.787,  6.509,  3.609])
    """
    d1f, d2f, d3f, iotaf, jf, muf, chif = _constants(d1, d2, d3, iota, j, mu, chi, 0.0)
    arr = np.asarray(Tc, dtype=float)
    for i, t in enumerate(arr.reshape(-1)):
        _dwell(f"Tc[{i}]" if arr.ndim else "Tc", float(t), d1f, muf)
    ln_mu = math.log(muf)
    d_tilde = d1f - ln_mu / arr
    out = _numerator(d1f, d2f, d3f, iotaf, jf, chif) / d_tilde
    if not start_at_switch:
        out = out + np.minimum(arr, ln_mu / d_tilde)
    return np.asarray(out, dtype=float)


def kang2025_coefficients(
    *,
    Xi0: float,
    Xi1: float,
    Xi2: float,
    kappa_a: float,
    kappa_b: float,
    N: int,
    a: float,
    b: float,
    d2_with_2a: bool = False,
) -> dict[str, float]:
    r"""Lemma 6 constants of kang2025 (31) from its printed constants.

    (62) gives, between switches, ``V̇ ≤ -Ξ1 V - d2 V^a - d3 V^b + ϖ_max`` and
    (63) the jump ``V(t_s) ≤ Ξ0 V(t_s^-)``, so

    * ``d1 = Ξ1``, ``μ = Ξ0``, ``ι = a``, ``j = b`` ((30), (31));
    * ``d3 = κ_b 2^{2-b} N^{1-b} Ξ2^b`` ((31), (62), (64) agree);
    * ``d2 = κ_a Ξ2^a`` as in (31), or ``κ_a 2^a Ξ2^a`` (``d2_with_2a=True``)
      as in (64) and as (47) gives with ``ηᵀ(Ξ⊗I)η = 2V1``.  The smaller
      (31) constant is a weaker inequality, hence always valid.

    Only these printed constants; the constants derived from the topologies
    and gains (``d1 = min(Ξ1, ρ)``, minima with the κ5, κ6 terms, ``d4``) are
    :class:`stability.kang2025_theorem.ComparisonInequality`.

    Parameters
    ----------
    Xi0, Xi1, Xi2 : float
        kang2025's topology constants (``Ξ0 ≥ 1``, ``Ξ1, Ξ2 > 0``).
    kappa_a, kappa_b : float
        ``min{κ1, κ2}``, ``min{κ3, κ4}`` (``> 0``).
    N : int
        Number of followers (``≥ 1``).
    a, b : float
        Controller exponents, ``0 < a < 1 < b``.
    d2_with_2a : bool
        Use (64)'s ``κ_a 2^a Ξ2^a`` instead of (31)'s ``κ_a Ξ2^a``.

    Returns
    -------
    dict
        Keys ``d1, d2, d3, iota, j, mu`` (keywords of
        :func:`switched_fixed_time_curve` and :func:`switched_fixed_time_bound`).

    Examples
    --------
    >>> k = kang2025_coefficients(Xi0=6.16, Xi1=0.48, Xi2=1.824, kappa_a=1.0, kappa_b=2.0, N=8, a=0.5, b=1.5)
    >>> {key: round(v, 4) for key, v in k.items()}
    {'d1': 0.48, 'd2': 1.3506, 'd3': 2.4634, 'iota': 0.5, 'j': 1.5, 'mu': 6.16}
    """
    Xi1f, Xi2f = finite_number(Xi1, "Xi1", low=0.0), finite_number(Xi2, "Xi2", low=0.0)
    Xi0f = finite_number(Xi0, "Xi0", low=1.0, low_open=False)
    ka, kb = finite_number(kappa_a, "kappa_a", low=0.0), finite_number(kappa_b, "kappa_b", low=0.0)
    if isinstance(N, bool) or not isinstance(N, int | np.integer) or N < 1:
        raise SpecError("N", f"expected an integer >= 1, got {N!r}")
    af, bf = finite_number(a, "a", low=0.0, high=1.0), finite_number(b, "b", low=1.0)
    d2 = ka * Xi2f**af * (2.0**af if d2_with_2a else 1.0)
    d3 = kb * 2.0 ** (2.0 - bf) * float(N) ** (1.0 - bf) * Xi2f**bf
    return {"d1": Xi1f, "d2": d2, "d3": d3, "iota": af, "j": bf, "mu": Xi0f}
