"""Tests of :mod:`stability.settling` — the settling-time calculators.

Acceptance criterion: every bound is checked against the **worst-case
comparison system** of the inequality it assumes (the inequality with
equality, the constant term at its worst sign ``+c``, jumps ``V ← μV`` at
every allowed switch), integrated from ``V0`` across ``1e-6 … 1e12`` and
over hypothesis-drawn parameters: the bound is never below the measured time.

Two independent ways of measuring:

* the time of a 1-D autonomous ODE is ``t = ∫ dV / g(V)``; this file
  integrates it by ``quad`` in the substitutions ``y = V^{1-q}`` (above 1)
  and ``y = V^{1-p}`` (below 1) — a different route from the module's Beta
  function / log-variable quadrature;
* genuine time stepping: ``solve_ivp`` in ``x = ln V`` with terminal events
  (huge ``V0`` is harmless in ``ln V``), restarted at every jump.

Switched systems (kang2025 Lemma 6) use a semi-analytic simulator: the flow
between jumps is a time shift along one tabulated time-to-level function
``G(x)`` (``dG/dx = 1/h(x)``, ``h = -ẋ``), so a jump costs one root find;
``solve_ivp`` checks it.

``python tests/stability/test_settling.py`` prints the bound/measured table of
docs/derivations/settling.md.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Iterator

import numpy as np
import pytest
import scipy.integrate
import scipy.optimize
from hypothesis import given, settings
from hypothesis import strategies as st

from stability.errors import SpecError
from stability.settling import (
    SettlingTime,
    SwitchedSettlingTime,
    fixed_time_bound,
    kang2025_coefficients,
    practical_fixed_time_bound,
    switched_fixed_time_bound,
    switched_fixed_time_curve,
    symmetric_fixed_time_bound,
    xiong2025_disturbance_observer_time,
    xiong2025_observer_rate,
    xiong2025_observer_time,
    xiong2025_tracking_time,
)

V0_GRID = np.logspace(-6, 12, 10)
# Relative slack for "bound >= measured": quadrature / ODE tolerances only.
# Where a bound is exact (li2025 Lemma 1) the ratio is 1 to this precision.
TOL = 1e-7

# kang2025 §4.1 printed constants.
KANG = kang2025_coefficients(Xi0=6.16, Xi1=0.48, Xi2=1.824, kappa_a=1.0, kappa_b=2.0, N=8, a=0.5, b=1.5)


# ==========================================================================
# measuring helpers (independent of the module)
# ==========================================================================


def power_rate(a: float, b: float, p: float, q: float, c: float = 0.0) -> Callable[[float], float]:
    """``g(V) = aV^p + bV^q - c`` (so ``V̇ = -g(V)`` is the comparison system)."""
    return lambda v: a * v**p + b * v**q - c


def quad_time(a: float, b: float, p: float, q: float, c: float, v_end: float, v0: float) -> float:
    """``∫_{v_end}^{v0} dV/(aV^p + bV^q - c)`` by quad, ``y = V^{1-q}`` above 1, ``y = V^{1-p}`` below.

    With ``dV/dy = V^q/(1-q)`` resp. ``V^p/(1-p)`` the integrands are
    ``1/((q-1)(aV^{p-q} + b - cV^{-q}))`` and ``1/((1-p)(a + bV^{q-p} - cV^{-p}))``:
    bounded on ``y ∈ [0, 1]``, ``v0 = ∞`` and ``v_end = 0`` are the finite end
    ``y = 0``, and ``V`` is only formed through ``ln V`` (no overflow at 1e300).
    """
    if v0 <= v_end:
        return 0.0

    def upper(y: float) -> float:
        if y <= 0.0:
            return 1.0 / ((q - 1.0) * b)
        ln_v = math.log(y) / (1.0 - q)
        return 1.0 / ((q - 1.0) * (a * math.exp((p - q) * ln_v) + b - c * math.exp(-q * ln_v)))

    def lower(y: float) -> float:
        if y <= 0.0:
            return 1.0 / ((1.0 - p) * a)  # only reached with c = 0
        ln_v = math.log(y) / (1.0 - p)
        return 1.0 / ((1.0 - p) * (a + b * math.exp((q - p) * ln_v) - c * math.exp(-p * ln_v)))

    total, lo, hi = 0.0, v_end, v0
    if hi > 1.0:
        top_lo = max(1.0, lo)
        y_hi = 0.0 if math.isinf(hi) else math.exp((1.0 - q) * math.log(hi))
        total, hi = total + _quad_decades(upper, y_hi, top_lo ** (1.0 - q)), top_lo
    if lo < hi:
        total += _quad_decades(lower, lo ** (1.0 - p), hi ** (1.0 - p))
    return total


def _quad_decades(f: Callable[[float], float], y0: float, y1: float) -> float:
    """quad on ``[y0, y1]`` with a break at every decade above ``y0`` (the integrand
    changes on the scale of ``y0`` near a residual level)."""
    start = max(y0, 1e-300 * y1)
    points = [y for y in start * 10.0 ** np.arange(1, 300) if y < y1][:40] if y0 > 0 else None
    val, _ = scipy.integrate.quad(f, y0, y1, points=points, epsabs=0.0, epsrel=1e-10, limit=400)
    return float(val)


def ivp_time(g: Callable[[float], float], v0: float, v_end: float, *, eps: float = 1e-14) -> float:
    """Time for ``V̇ = -g(V)`` from ``v0`` to ``v_end`` by solve_ivp in ``x = ln V``.

    ``v_end = 0`` is replaced by ``eps`` (the remaining time is below
    ``eps^{1-p}/(a(1-p))``, ~1e-7 for the exponents used).
    """
    if v0 <= v_end:
        return 0.0
    target = math.log(max(v_end, eps))

    def rhs(_t: float, x: np.ndarray) -> list[float]:
        return [-g(math.exp(x[0])) * math.exp(-x[0])]

    def hit(_t: float, x: np.ndarray) -> float:
        return x[0] - target

    hit.terminal = True  # type: ignore[attr-defined]
    hit.direction = -1  # type: ignore[attr-defined]
    sol = scipy.integrate.solve_ivp(rhs, (0.0, 1e6), [math.log(v0)], method="LSODA", events=hit, rtol=1e-10, atol=1e-12)
    assert sol.t_events[0].size == 1, sol.message
    return float(sol.t_events[0][0])


@dataclasses.dataclass
class SwitchedComparison:
    """``V̇ = -d1V - d2V^ι - d3V^j + d4`` between jumps ``V ← μV``: Lemma 6's worst case.

    ``G(x)`` = time for the flow to go from ``x = ln V`` down to ``ln level``
    (``level = 0``: to ``V = 0``), tabulated once with dense output; a flow of
    duration ``T`` from ``x`` is the root of ``G(x') = G(x) - T``.
    """

    d1: float
    d2: float
    d3: float
    d4: float
    iota: float
    j: float
    mu: float
    level: float
    x_max: float

    def __post_init__(self) -> None:
        if self.level > 0.0:
            self.x_lo, head = math.log(self.level), 0.0
        else:
            # Below 1e-200 the time to 0 is < (1e-200)^{1-ι}/(d2(1-ι)): added as a (tiny) upper bound.
            self.x_lo = math.log(1e-200)
            head = 1e-200 ** (1.0 - self.iota) / (self.d2 * (1.0 - self.iota))
        sol = scipy.integrate.solve_ivp(
            lambda x, _g: [1.0 / self.h(x)], (self.x_lo, self.x_max), [head],
            method="RK45", rtol=1e-12, atol=1e-15, dense_output=True,
        )
        self._G = sol.sol

    def h(self, x: float) -> float:
        """``-ẋ`` at ``x = ln V``."""
        d1, d2, d3, d4, i, j = self.d1, self.d2, self.d3, self.d4, self.iota, self.j
        return d1 + d2 * math.exp((i - 1.0) * x) + d3 * math.exp(min((j - 1.0) * x, 700.0)) - d4 * math.exp(-x)

    def G(self, x: float) -> float:
        return float(self._G(x)[0])

    def first_hit(self, v0: float, jumps: Iterator[float], t_stop: float) -> float:
        """First time ``V ≤ level`` from ``V(0) = v0`` with jumps at the given times.

        Returns ``inf`` if not reached by ``t_stop`` (then a bound ``< t_stop`` is violated).
        """
        self.n_jumps = 0
        if v0 <= self.level:
            return 0.0
        t, x, ln_mu = 0.0, math.log(v0), math.log(self.mu)
        for tj in jumps:
            gx = self.G(x)
            if gx <= tj - t:
                return t + gx
            if tj > t_stop:
                return math.inf
            target = gx - (tj - t)
            x = scipy.optimize.brentq(lambda y: self.G(y) - target, self.x_lo, x, xtol=1e-13, rtol=1e-14)
            x += ln_mu
            t = tj
            self.n_jumps += 1
            assert x <= self.x_max, "jump above the table"
        raise AssertionError("unreachable")


def periodic(first: float, period: float) -> Iterator[float]:
    t = first
    while True:
        yield t
        t += period


def random_dwell(period: float, seed: int, spread: float) -> Iterator[float]:
    """Jumps with dwell ``Tc(1 + spread·Exp(1))``: any dwell ``≥ Tc`` is allowed."""
    rng = np.random.default_rng(seed)
    t = 0.0
    while True:
        t += period * (1.0 + spread * rng.exponential())
        yield t


def switched_ivp_hit(d1: float, d2: float, d3: float, d4: float, iota: float, j: float, mu: float,
                     level: float, v0: float, jumps: Iterator[float], t_stop: float) -> float:
    """Genuine time stepping of the same system: solve_ivp in ``ln V`` between jumps."""
    if v0 <= level:
        return 0.0
    target = math.log(level) if level > 0 else math.log(1e-14)

    def rhs(_t: float, x: np.ndarray) -> list[float]:
        return [-d1 - d2 * math.exp((iota - 1) * x[0]) - d3 * math.exp(min((j - 1) * x[0], 700.0))
                + d4 * math.exp(-x[0])]

    def hit(_t: float, x: np.ndarray) -> float:
        return x[0] - target

    hit.terminal = True  # type: ignore[attr-defined]
    hit.direction = -1  # type: ignore[attr-defined]
    t, x = 0.0, math.log(v0)
    for tj in jumps:
        sol = scipy.integrate.solve_ivp(rhs, (t, tj), [x], method="LSODA", events=hit, rtol=1e-11, atol=1e-13)
        if sol.t_events[0].size:
            return float(sol.t_events[0][0])
        if tj > t_stop:
            return math.inf
        x, t = float(sol.y[0, -1]) + math.log(mu), tj
    raise AssertionError("unreachable")


def switched_measured(bound: SwitchedSettlingTime, c: dict[str, float], d4: float, v0: float,
                      jumps: Iterator[float], v_top: float | None = None) -> float:
    """Measured entry time into ``{V ≤ residual_before_switch}`` (``V = 0`` for ``d4 = 0``)."""
    level = bound.residual_before_switch
    top = math.log(max(v0 if v_top is None else v_top, 1.0)) + math.log(c["mu"]) + 1.0
    sim = SwitchedComparison(c["d1"], c["d2"], c["d3"], d4, c["iota"], c["j"], c["mu"], level, top)
    t = sim.first_hit(v0, jumps, t_stop=2.0 * bound.bound + 1.0)
    switched_measured.n_jumps = sim.n_jumps  # type: ignore[attr-defined]
    return t


# ==========================================================================
# 1. fixed time: V̇ ≤ -aV^p - bV^q
# ==========================================================================


FIXED_CASES = [
    (1.0, 1.0, 0.5, 1.5), (2.0, 0.5, 0.5, 3.0), (1.0, 1.0, 0.1, 1.1), (0.3, 7.0, 0.9, 5.0), (5.0, 0.01, 0.2, 1.5),
]


@pytest.mark.parametrize("a,b,p,q", FIXED_CASES)
def test_fixed_time_bound_above_measured_and_exact_value(a: float, b: float, p: float, q: float) -> None:
    res = fixed_time_bound(a, b, p, q)
    assert res.bound == pytest.approx(1 / (a * (1 - p)) + 1 / (b * (q - 1)), rel=1e-15)
    # the closed form (Beta function) against an independent quadrature
    assert res.comparison_time == pytest.approx(quad_time(a, b, p, q, 0.0, 0.0, math.inf), rel=1e-9)
    for v0 in V0_GRID:
        measured = quad_time(a, b, p, q, 0.0, 0.0, v0)
        assert measured <= res.bound * (1 + TOL)
        assert fixed_time_bound(a, b, p, q, v0=v0).time_from_v0 == pytest.approx(measured, rel=1e-8, abs=1e-14)


@pytest.mark.parametrize("a,b,p,q", FIXED_CASES[:3])
def test_fixed_time_quadrature_against_time_stepping(a: float, b: float, p: float, q: float) -> None:
    g = power_rate(a, b, p, q)
    for v0 in (1e-6, 1.0, 1e12):
        stepped = ivp_time(g, v0, 0.0)
        # stepping stops at 1e-14; the rest of the way to 0 is < 1e-14^{1-p}/(a(1-p))
        rest = 1e-14 ** (1 - p) / (a * (1 - p))
        exact = fixed_time_bound(a, b, p, q, v0=v0).time_from_v0
        assert exact is not None
        assert stepped - 1e-8 <= exact <= stepped + rest + 1e-8


@settings(max_examples=60, deadline=None)
@given(
    a=st.floats(1e-2, 1e2), b=st.floats(1e-2, 1e2),
    p=st.floats(0.05, 0.95), q=st.floats(1.05, 6.0),
    log_v0=st.floats(-6.0, 12.0),
)
def test_fixed_time_bound_hypothesis(a: float, b: float, p: float, q: float, log_v0: float) -> None:
    res = fixed_time_bound(a, b, p, q, v0=10.0**log_v0)
    measured = quad_time(a, b, p, q, 0.0, 0.0, 10.0**log_v0)
    assert res.time_from_v0 == pytest.approx(measured, rel=1e-7, abs=1e-12)
    assert measured <= res.comparison_time * (1 + TOL) <= res.bound * (1 + 2 * TOL)


# ==========================================================================
# 2. li2025 Lemma 1: V̇ ≤ -aV^c - bV^{2-c}, exact
# ==========================================================================


@pytest.mark.parametrize("a,b,c", [(1.0, 1.0, 1.5), (2.0, 8.0, 1.2), (0.1, 30.0, 1.9), (1.0, 3.0, 2.0)])
def test_symmetric_bound_is_exact(a: float, b: float, c: float) -> None:
    res = symmetric_fixed_time_bound(a, b, c)
    # sub-linear gain b with exponent 2 - c (0 when c = 2: the constant b), super-linear a, c
    exact = quad_time(b, a, 2 - c, c, 0.0, 0.0, math.inf)
    assert res.bound == pytest.approx(math.pi / (2 * math.sqrt(a * b) * (c - 1)), rel=1e-15)
    assert exact == pytest.approx(res.bound, rel=1e-9)
    assert res.conservatism == pytest.approx(1.0, abs=1e-9)
    for v0 in V0_GRID:
        assert quad_time(b, a, 2 - c, c, 0.0, 0.0, v0) <= res.bound * (1 + TOL)


def test_li2025_estimator_error_settles_within_lemma1_bound() -> None:
    """li2025 (21): ė = -C sig^{1-1/m}(e) - D sig^{1+1/m}(e), simulated; T = π m / (2√(CD))."""
    C, D, m = 1.5, 0.7, 0.8
    k = 1 / (2 * m)
    res = symmetric_fixed_time_bound(D * 2 ** (1 + k), C * 2 ** (1 - k), 1 + k)
    assert res.bound == pytest.approx(math.pi * m / (2 * math.sqrt(C * D)), rel=1e-14)
    # |e| obeys d|e|/dt = -C|e|^{1-1/m} - D|e|^{1+1/m}; in ln|e| it is a 1-D ODE
    g = lambda e: C * e ** (1 - 1 / m) + D * e ** (1 + 1 / m)  # noqa: E731
    times = [ivp_time(g, e0, 0.0, eps=1e-10) for e0 in (1e-3, 1.0, 1e6)]
    assert max(times) <= res.bound
    assert max(times) == pytest.approx(res.bound, rel=1e-3)  # the lemma is tight as e0 → ∞


# ==========================================================================
# 3. practical: V̇ ≤ -aV^p - bV^q + c (wu2025 Lemma 1, li2025 Lemma 3)
# ==========================================================================


PRACTICAL_CASES = [
    (1.0, 1.0, 0.5, 2.0, 0.1, 0.5, "both"),
    (2.0, 0.5, 0.3, 1.5, 3.0, 0.2, "both"),
    (1.0, 1.0, 0.5, 2.0, 0.1, 0.9, "sublinear"),
    (0.5, 4.0, 0.7, 3.0, 10.0, 0.5, "superlinear"),
    (1.0, 1.0, 0.5, 2.0, 1e-6, 0.01, "both"),
]


def _practical_measured(a: float, b: float, p: float, q: float, c: float, r: float, v0: float) -> float:
    return quad_time(a, b, p, q, c, r, v0)


@pytest.mark.parametrize("a,b,p,q,c,theta,split", PRACTICAL_CASES)
def test_practical_bound_above_measured(a: float, b: float, p: float, q: float, c: float, theta: float,
                                        split: str) -> None:
    res = practical_fixed_time_bound(a, b, p, q, c, theta=theta, split=split)  # type: ignore[arg-type]
    ra = (c / ((1 - theta) * a)) ** (1 / p)
    rb = (c / ((1 - theta) * b)) ** (1 / q)
    want_r = {"both": min(ra, rb), "sublinear": ra, "superlinear": rb}[split]
    assert res.residual == pytest.approx(want_r, rel=1e-14)
    assert res.comparison_time == pytest.approx(_practical_measured(a, b, p, q, c, res.residual, math.inf), rel=1e-8)
    for v0 in V0_GRID:
        assert _practical_measured(a, b, p, q, c, res.residual, v0) <= res.bound * (1 + TOL)
    # the set is invariant: V̇ < 0 on its boundary for the worst sign of c
    assert power_rate(a, b, p, q, c)(res.residual) > 0


def test_practical_time_stepping_agrees() -> None:
    a, b, p, q, c = 2.0, 0.5, 0.3, 1.5, 3.0
    res = practical_fixed_time_bound(a, b, p, q, c, theta=0.2)
    g = power_rate(a, b, p, q, c)
    for v0 in (1e3, 1e12):
        t = ivp_time(g, v0, res.residual)
        assert t == pytest.approx(practical_fixed_time_bound(a, b, p, q, c, theta=0.2, v0=v0).time_from_v0, rel=1e-7)
        assert t <= res.bound


@settings(max_examples=50, deadline=None)
@given(
    a=st.floats(1e-2, 1e2), b=st.floats(1e-2, 1e2),
    p=st.floats(0.05, 0.95), q=st.floats(1.05, 5.0),
    c=st.floats(1e-4, 1e2), theta=st.floats(0.02, 0.98),
    split=st.sampled_from(["both", "sublinear", "superlinear"]),
    log_v0=st.floats(-6.0, 12.0),
)
def test_practical_bound_hypothesis(a: float, b: float, p: float, q: float, c: float, theta: float,
                                    split: str, log_v0: float) -> None:
    res = practical_fixed_time_bound(a, b, p, q, c, theta=theta, split=split, v0=10.0**log_v0)  # type: ignore[arg-type]
    measured = _practical_measured(a, b, p, q, c, res.residual, 10.0**log_v0)
    assert res.time_from_v0 == pytest.approx(measured, rel=1e-6, abs=1e-12)
    assert measured <= res.bound * (1 + TOL)


def test_practical_without_constant_is_fixed_time() -> None:
    res = practical_fixed_time_bound(1.0, 2.0, 0.5, 2.0, 0.0, theta=1.0)
    ref = fixed_time_bound(1.0, 2.0, 0.5, 2.0)
    assert (res.residual, res.bound, res.comparison_time) == (0.0, ref.bound, ref.comparison_time)


def test_li2025_lemma3_mapping() -> None:
    """li2025 Lemma 3 has its super-linear exponent first (p > 1 > q): same bound, swapped roles."""
    alpha, beta, p_li, q_li, eta, w = 2.0, 3.0, 1.1, 1 / 3, 0.5, 0.6  # exponents of li2025 Table 3
    res = practical_fixed_time_bound(beta, alpha, q_li, p_li, eta, theta=w)
    assert res.bound == pytest.approx(1 / (alpha * w * (p_li - 1)) + 1 / (beta * w * (1 - q_li)))
    radii = ((eta / ((1 - w) * alpha)) ** (1 / p_li), (eta / ((1 - w) * beta)) ** (1 / q_li))
    assert res.residual == pytest.approx(min(radii))


# ==========================================================================
# 4. kang2025 Lemma 6: switched, jumps at switches
# ==========================================================================


def test_kang2025_printed_numbers() -> None:
    # Ξ0 = 6.16, Ξ1 = 0.48: ln Ξ0/Ξ1 = 3.788 s (printed 3.76 s: rounding of Ξ1)
    assert math.log(6.16) / 0.48 == pytest.approx(3.788, abs=5e-4)
    # (31) evaluated by hand at T_c = 6 s, χ = 0.5
    chi, Tc = 0.5, 6.0
    d2 = 1.0 * 1.824**0.5
    d3 = 2.0 * 2 ** (2 - 1.5) * 8 ** (1 - 1.5) * 1.824**1.5
    by_hand = (1 / (1 - 0.5) * math.log(1 + 0.48 / (chi * d2)) + 1 / (1.5 - 1) * math.log(1 + 0.48 / (chi * d3))) / (
        0.48 - math.log(6.16) / Tc
    )
    r = switched_fixed_time_bound(d4=0.0, Tc=Tc, chi=chi, **KANG)
    assert r.bound == pytest.approx(by_hand, rel=1e-14)
    assert r.min_dwell_time == pytest.approx(math.log(6.16) / 0.48)


def test_kang2025_fig3_shape() -> None:
    """Fig. 3: T_f falls with T_c towards the fixed-topology value; larger χ, smaller T_f, larger set."""
    tc = np.linspace(3.8, 8.5, 50)
    curves = {chi: switched_fixed_time_curve(tc, chi=chi, **KANG) for chi in (0.2, 0.5, 0.8)}
    for curve in curves.values():
        assert np.all(np.diff(curve) < 0)
        assert curve[0] > 10 * curve[-1]  # blows up near T_c min
    assert np.all(curves[0.8] < curves[0.5]) and np.all(curves[0.5] < curves[0.2])
    steady = switched_fixed_time_curve(np.array([1500.0, 2000.0, np.inf]), chi=0.5, **KANG)
    # Fig. 3b: nearly flat for T_c in [1500, 2000], at the fixed-topology value
    assert steady[-1] < steady[1] < steady[0] < steady[-1] * (1 + 3e-3)
    sets = [switched_fixed_time_bound(d4=1.0, Tc=6.0, chi=chi, **KANG).residual for chi in (0.2, 0.5, 0.8)]
    assert sets[0] < sets[1] < sets[2]
    # T_f = T_c somewhere in Fig. 3a's range (the paper's "until T_f = T_c")
    assert (curves[0.5] - tc)[0] > 0 > (curves[0.5] - tc)[-1]
    # the scalar and vector forms agree
    assert switched_fixed_time_curve(6.0, chi=0.5, **KANG) == pytest.approx(
        switched_fixed_time_bound(d4=0.0, Tc=6.0, chi=0.5, **KANG).bound)


@pytest.mark.parametrize("Tc", [4.0, 6.0, 8.5])
@pytest.mark.parametrize("chi", [0.3, 0.5, 0.9])
@pytest.mark.parametrize("d4", [0.0, 0.5])
def test_switched_bound_kang2025_constants(Tc: float, chi: float, d4: float) -> None:
    r = switched_fixed_time_bound(d4=d4, Tc=Tc, chi=chi, **KANG)
    for v0 in V0_GRID:
        measured = switched_measured(r, KANG, d4, v0, periodic(Tc, Tc))
        assert measured <= r.bound * (1 + TOL), (v0, measured, r.bound)


def test_switched_semi_analytic_against_time_stepping() -> None:
    for d4, Tc, chi in ((0.0, 6.0, 0.5), (0.5, 4.5, 0.3)):
        r = switched_fixed_time_bound(d4=d4, Tc=Tc, chi=chi, **KANG)
        for v0 in (1e-3, 10.0, 1e12):
            semi = switched_measured(r, KANG, d4, v0, periodic(Tc, Tc))
            stepped = switched_ivp_hit(KANG["d1"], KANG["d2"], KANG["d3"], d4, KANG["iota"], KANG["j"], KANG["mu"],
                                       r.residual_before_switch, v0, periodic(Tc, Tc), t_stop=2 * r.bound)
            # d4 = 0: stepping stops at V = 1e-14, the rest is < 2·(1e-14)^{1/2}/d2
            rest = 0.0 if d4 > 0 else 2 * 1e-7 / KANG["d2"]
            assert stepped - 1e-6 <= semi <= stepped + rest + 1e-6


def _log_uniform(lo: float, hi: float) -> st.SearchStrategy[float]:
    return st.floats(math.log10(lo), math.log10(hi)).map(lambda e: 10.0**e)


# Small d2, d3 make the comparison system slow enough to see many jumps before it settles.
switched_params = st.fixed_dictionaries({
    "d1": _log_uniform(0.1, 5.0),
    "d2": _log_uniform(0.003, 20.0),
    "d3": _log_uniform(0.003, 20.0),
    "iota": st.floats(0.1, 0.95),
    "j": st.floats(1.1, 4.0),
    "mu": _log_uniform(1.0, 20.0),
})

# Cases where the worst case jumps many times before settling (the kang2025 constants
# settle before the first switch); the first is near the largest ratio measured/bound found.
JUMPY_CASES = [
    dict(d1=3.34, d2=0.0183, d3=0.00537, iota=0.915, j=3.66, mu=1.93, slack=0.46),
    dict(d1=1.0, d2=0.05, d3=0.02, iota=0.5, j=2.0, mu=10.0, slack=0.2),
    dict(d1=0.3, d2=0.01, d3=0.5, iota=0.8, j=1.3, mu=3.0, slack=1.0),
]


@pytest.mark.parametrize("case", JUMPY_CASES)
@pytest.mark.parametrize("chi,d4", [(1.0, 0.0), (0.5, 0.0), (0.5, 1e-4)])
def test_switched_bound_with_many_jumps(case: dict[str, float], chi: float, d4: float) -> None:
    c = {k: v for k, v in case.items() if k != "slack"}
    Tc = math.log(c["mu"]) / c["d1"] * (1 + case["slack"])
    r = switched_fixed_time_bound(d4=d4, Tc=Tc, chi=chi, **c)
    measured = switched_measured(r, c, d4, 1e12, periodic(Tc, Tc))
    assert switched_measured.n_jumps >= (3 if d4 == 0 else 1)  # type: ignore[attr-defined]
    assert measured <= r.bound * (1 + TOL)


@settings(max_examples=40, deadline=None)
@given(
    c=switched_params,
    slack=st.floats(0.05, 3.0),
    chi=st.floats(0.1, 0.9),
    d4=st.one_of(st.just(0.0), st.floats(0.01, 10.0)),
    log_v0=st.floats(-6.0, 12.0),
    seed=st.integers(0, 2**16),
    spread=st.sampled_from([0.0, 0.3, 2.0]),
)
@pytest.mark.slow
def test_switched_bound_hypothesis(c: dict[str, float], slack: float, chi: float, d4: float, log_v0: float,
                                   seed: int, spread: float) -> None:
    Tc = math.log(c["mu"]) / c["d1"] * (1 + slack) + 1e-3
    r = switched_fixed_time_bound(d4=d4, Tc=Tc, chi=chi, **c)
    jumps = random_dwell(Tc, seed, spread) if spread else periodic(Tc, Tc)
    measured = switched_measured(r, c, d4, 10.0**log_v0, jumps)
    assert measured <= r.bound * (1 + TOL)


@pytest.mark.parametrize("offset", [1e-9, 0.5, 0.999])
def test_switched_start_between_switches(offset: float) -> None:
    """t0 not a switching instant: the first jump at t0 + offset·Tc needs the extra term."""
    for d4, Tc in ((0.0, 4.0), (0.5, 6.0)):
        r = switched_fixed_time_bound(d4=d4, Tc=Tc, chi=0.5, start_at_switch=False, **KANG)
        r0 = switched_fixed_time_bound(d4=d4, Tc=Tc, chi=0.5, **KANG)
        assert r.bound == pytest.approx(r0.bound + min(Tc, math.log(KANG["mu"]) / r0.decay_rate))
        for v0 in V0_GRID:
            measured = switched_measured(r, KANG, d4, v0, periodic(offset * Tc, Tc), v_top=v0 * KANG["mu"])
            assert measured <= r.bound * (1 + TOL)


@settings(max_examples=40, deadline=None)
@given(c=switched_params, slack=st.floats(0.05, 3.0), chi=st.floats(0.1, 0.9), d4=st.floats(0.01, 10.0))
def test_switched_residual_invariance_after_entry(c: dict[str, float], slack: float, chi: float, d4: float) -> None:
    """From V = r just before a switch: the jump gives μr ≤ residual, and V ≤ r again before the next switch."""
    Tc = math.log(c["mu"]) / c["d1"] * (1 + slack) + 1e-3
    res = switched_fixed_time_bound(d4=d4, Tc=Tc, chi=chi, **c)
    r = res.residual_before_switch
    sim = SwitchedComparison(c["d1"], c["d2"], c["d3"], d4, c["iota"], c["j"], c["mu"], r, math.log(r * c["mu"]) + 1)
    assert r * c["mu"] <= res.residual * (1 + 1e-12)
    assert sim.G(math.log(r * c["mu"])) <= Tc  # back inside before the next switch
    assert sim.h(math.log(r)) > 0  # the flow cannot cross r upwards


def test_kang2025_residual_set_64_is_exceeded_after_a_jump() -> None:
    """The printed (64) set V ≤ min{...} fails right after switches; μ·min{...} holds."""
    d1, d2, d3, d4, iota, j, mu, Tc, chi = 1.0, 1.0, 1e-6, 1.0, 0.5, 2.0, 4.0, 2.0, 0.01
    res = switched_fixed_time_bound(d1, d2, d3, d4, iota, j, mu=mu, Tc=Tc, chi=chi)

    def rhs(_t: float, x: np.ndarray) -> list[float]:
        return [-d1 - d2 * math.exp((iota - 1) * x[0]) - d3 * math.exp((j - 1) * x[0]) + d4 * math.exp(-x[0])]

    x, after, before = math.log(10.0), [], []
    for _ in range(40):
        sol = scipy.integrate.solve_ivp(rhs, (0.0, Tc), [x], rtol=1e-11, atol=1e-13)
        before.append(math.exp(sol.y[0, -1]))
        x = float(sol.y[0, -1]) + math.log(mu)
        after.append(math.exp(x))
    assert max(after[20:]) > 1.5 * res.residual_before_switch  # (64) violated
    assert max(after[20:]) <= res.residual
    assert max(before[20:]) <= res.residual_before_switch * (1 + 1e-9)


def test_switched_without_jumps_is_the_linear_fixed_time_bound() -> None:
    r = switched_fixed_time_bound(1.0, 2.0, 3.0, 0.0, 0.5, 2.0, mu=1.0, Tc=math.inf, chi=1.0)
    assert r.bound == pytest.approx(2 * math.log(1 + 1 / 2) + math.log(1 + 1 / 3))
    sim = SwitchedComparison(1.0, 2.0, 3.0, 0.0, 0.5, 2.0, 1.0, 0.0, math.log(1e12) + 1)
    assert sim.G(math.log(1e12)) <= r.bound


def test_kang2025_coefficients_2a_variant() -> None:
    k = kang2025_coefficients(Xi0=6.16, Xi1=0.48, Xi2=1.824, kappa_a=1.0, kappa_b=2.0, N=8, a=0.5, b=1.5,
                              d2_with_2a=True)
    assert k["d2"] == pytest.approx(2**0.5 * KANG["d2"])
    # a larger d2 only shortens T_f: the printed (31) constant is the conservative one
    assert switched_fixed_time_curve(6.0, chi=0.5, **k) < switched_fixed_time_curve(6.0, chi=0.5, **KANG)


# ==========================================================================
# 5. xiong2025 Theorems 1-3
# ==========================================================================

# xiong2025 §4: the printed L with its off-diagonal entries read as -1 (INDEX.md), B = diag(1, 0, 0, 0, 0).
XIONG_L = np.array(
    [[2, -1, -1, 0, 0], [-1, 2, 0, -1, 0], [-1, 0, 2, -1, 0], [0, -1, -1, 3, -1], [0, 0, 0, -1, 1]], float
)
XIONG_H = XIONG_L + np.diag([1.0, 0, 0, 0, 0])


def test_xiong2025_gain_reading_gives_epsilon_one() -> None:
    lam = float(np.linalg.eigvalsh(XIONG_H)[0])
    assert lam == pytest.approx(0.1338, abs=5e-5)
    k = 1 / 4  # μ = 2
    from_alpha = 2.7 * (2 * lam) ** (1 - k)
    from_beta = 7.8 * 5**-k * (2 * lam) ** (1 + k)
    assert from_alpha == pytest.approx(1.0, abs=6e-3) and from_beta == pytest.approx(1.0, abs=6e-3)
    assert xiong2025_observer_rate(2.7, 7.8, lam, 5, 2.0) == pytest.approx(min(from_alpha, from_beta))


def _sig(z: np.ndarray, e: float) -> np.ndarray:
    return np.sign(z) * np.abs(z) ** e


def test_xiong2025_observer_inequality_and_simulation() -> None:
    """One DFTO channel on the paper's graph (static leader): V̇ ≤ -εV^{1-k} - εV^{1+k}, settles by π μ/ε."""
    alpha, beta, mu = 2.7, 7.8, 2.0
    lam = float(np.linalg.eigvalsh(XIONG_H)[0])
    eps = xiong2025_observer_rate(alpha, beta, lam, 5, mu)
    k = 1 / (2 * mu)
    rng = np.random.default_rng(7)
    for _ in range(300):  # the per-channel inequality at random errors over 12 decades
        x = 10.0 ** rng.uniform(-6, 6) * rng.standard_normal(5)
        xi = XIONG_H @ x
        V = 0.5 * x @ XIONG_H @ x
        Vdot = -alpha * np.sum(np.abs(xi) ** (2 - 1 / mu)) - beta * np.sum(np.abs(xi) ** (2 + 1 / mu))
        assert Vdot <= -eps * (V ** (1 - k) + V ** (1 + k)) * (1 - 1e-12)

    def rhs(_t: float, x: np.ndarray) -> np.ndarray:
        xi = XIONG_H @ x
        return -alpha * _sig(xi, 1 - 1 / mu) - beta * _sig(xi, 1 + 1 / mu)

    def small(_t: float, x: np.ndarray) -> float:
        return 0.5 * x @ XIONG_H @ x - 1e-14

    small.terminal = True  # type: ignore[attr-defined]
    per_channel = xiong2025_observer_time(1, mu, eps)
    for scale in (1e-3, 1.0, 1e3, 1e6):
        sol = scipy.integrate.solve_ivp(rhs, (0, 50), scale * rng.standard_normal(5), method="LSODA",
                                        events=small, rtol=1e-9, atol=1e-14)
        assert sol.t_events[0].size == 1
        assert sol.t_events[0][0] <= per_channel.bound
    assert xiong2025_observer_time(3, mu, eps).bound == pytest.approx(3 * math.pi * mu / eps)


@pytest.mark.parametrize("eps,mu", [(1.0, 2.0), (0.3, 1.0), (5.0, 4.0)])
def test_xiong2025_observer_channel_comparison(eps: float, mu: float) -> None:
    k = 1 / (2 * mu)
    res = xiong2025_observer_time(1, mu, eps)
    assert quad_time(eps, eps, 1 - k, 1 + k, 0.0, 0.0, math.inf) == pytest.approx(res.bound, rel=1e-9)


@settings(max_examples=30, deadline=None)
@given(lp1=st.floats(0.1, 100.0), lp2=st.floats(0.01, 10.0), r1=st.floats(0.01, 10.0), r2=st.floats(0.01, 10.0),
       rho=st.floats(0.5, 0.99), varrho=st.floats(1.01, 1.5), frac=st.floats(0.05, 1.0), log_v0=st.floats(-6, 12))
def test_xiong2025_disturbance_observer_comparison(lp1: float, lp2: float, r1: float, r2: float, rho: float,
                                                   varrho: float, frac: float, log_v0: float) -> None:
    """Far phase V̇2 = -r2 V2^{1+σ} from V0 to Υ (stepped), then V̇1 = -r1 V1^{1-r} from λmax(P1) to 0."""
    res = xiong2025_disturbance_observer_time(lp1, lp2, r1, r2, rho, varrho, upsilon=frac * lp2)
    r, sigma, ups = 1 - rho, varrho - 1, frac * lp2
    far = ivp_time(lambda v: r2 * v ** (1 + sigma), 10.0**log_v0, ups)
    near = ivp_time(lambda v: r1 * v ** (1 - r), lp1, 0.0, eps=1e-12)
    assert far + near <= res.bound * (1 + 1e-6)
    assert xiong2025_disturbance_observer_time(lp1, lp2, r1, r2, rho, varrho).bound <= res.bound


def test_xiong2025_tracking_paper_gains() -> None:
    """Remark 8 gains: η = 2^{0.75}·min(0.8, 5/0.1), ζ = 2^{1.05}·5^{-0.05}·min(0.1, 0.1/0.1)."""
    eta = 2**0.75 * min(0.8, 5 / 0.1)
    zeta = 2**1.05 * 5**-0.05 * min(0.1, 0.1 / 0.1)
    theta_bar = 1.0
    res = xiong2025_tracking_time(eta, zeta, 0.5, 1.1, theta_bar, observer_time=2.0)
    th = 2**0.75 - 1
    assert res.bound == pytest.approx(2.0 + 2 / (zeta * 0.1) + 2 / (eta * th * 0.5))
    assert res.residual == pytest.approx((theta_bar / (eta * (2 - 2**0.75))) ** (2 / 1.5))
    for v0 in V0_GRID:
        assert 2.0 + quad_time(eta, zeta, 0.75, 1.05, theta_bar, res.residual, v0) <= res.bound


# ==========================================================================
# 6. validation
# ==========================================================================

BAD_INPUTS = [
    (fixed_time_bound, dict(a=0.0, b=1.0, p=0.5, q=2.0), "a", "> 0"),
    (fixed_time_bound, dict(a=1.0, b=-1.0, p=0.5, q=2.0), "b", "> 0"),
    (fixed_time_bound, dict(a=1.0, b=1.0, p=1.0, q=2.0), "p", "(0, 1)"),
    (fixed_time_bound, dict(a=1.0, b=1.0, p=0.5, q=1.0), "q", "> 1"),
    (fixed_time_bound, dict(a=1.0, b=1.0, p=0.5, q=2.0, v0=-1.0), "v0", ">= 0"),
    (fixed_time_bound, dict(a=float("nan"), b=1.0, p=0.5, q=2.0), "a", "finite"),
    (fixed_time_bound, dict(a=True, b=1.0, p=0.5, q=2.0), "a", "finite"),
    (symmetric_fixed_time_bound, dict(a=1.0, b=1.0, c=2.5), "c", "(1, 2]"),
    (symmetric_fixed_time_bound, dict(a=1.0, b=1.0, c=1.0), "c", "(1, 2]"),
    (practical_fixed_time_bound, dict(a=1.0, b=1.0, p=0.5, q=2.0, c=0.1, theta=0.0), "theta", "(0, 1)"),
    (practical_fixed_time_bound, dict(a=1.0, b=1.0, p=0.5, q=2.0, c=0.1, theta=1.0), "theta", "when c > 0"),
    (practical_fixed_time_bound, dict(a=1.0, b=1.0, p=0.5, q=2.0, c=-0.1, theta=0.5), "c", ">= 0"),
    (practical_fixed_time_bound, dict(a=1.0, b=1.0, p=0.5, q=2.0, c=0.1, theta=0.5, split="all"), "split", "'both'"),
    (switched_fixed_time_bound, dict(d1=1.0, d2=1.0, d3=1.0, d4=0.1, iota=0.5, j=2.0, mu=2.0, Tc=1.0, chi=1.0),
     "chi", "(0, 1) when d4 > 0"),
    (switched_fixed_time_bound, dict(d1=1.0, d2=1.0, d3=1.0, d4=0.1, iota=0.5, j=2.0, mu=2.0, Tc=1.0, chi=0.0),
     "chi", "> 0"),
    (switched_fixed_time_bound, dict(d1=1.0, d2=1.0, d3=1.0, d4=0.1, iota=0.5, j=2.0, mu=2.0, Tc=0.5, chi=0.5),
     "Tc", "> ln(mu)/d1 = 0.693147, got 0.5"),
    (switched_fixed_time_bound, dict(d1=1.0, d2=1.0, d3=1.0, d4=0.1, iota=0.5, j=2.0, mu=0.5, Tc=1.0, chi=0.5),
     "mu", ">= 1"),
    (switched_fixed_time_bound, dict(d1=1.0, d2=0.0, d3=1.0, d4=0.1, iota=0.5, j=2.0, mu=2.0, Tc=1.0, chi=0.5),
     "d2", "> 0"),
    (switched_fixed_time_bound, dict(d1=1.0, d2=1.0, d3=1.0, d4=0.1, iota=1.5, j=2.0, mu=2.0, Tc=1.0, chi=0.5),
     "iota", "(0, 1)"),
    (switched_fixed_time_bound, dict(d1=1.0, d2=1.0, d3=1.0, d4=0.1, iota=0.5, j=0.9, mu=2.0, Tc=1.0, chi=0.5),
     "j", "> 1"),
    (switched_fixed_time_bound, dict(d1=1.0, d2=1.0, d3=1.0, d4=-0.1, iota=0.5, j=2.0, mu=2.0, Tc=1.0, chi=0.5),
     "d4", ">= 0"),
    (switched_fixed_time_curve, dict(Tc=[1.0, 0.6], d1=1.0, d2=1.0, d3=1.0, iota=0.5, j=2.0, mu=2.0, chi=0.5),
     "Tc[1]", "got 0.6"),
    (kang2025_coefficients, dict(Xi0=0.9, Xi1=0.48, Xi2=1.8, kappa_a=1.0, kappa_b=2.0, N=8, a=0.5, b=1.5),
     "Xi0", ">= 1"),
    (kang2025_coefficients, dict(Xi0=6.0, Xi1=0.48, Xi2=1.8, kappa_a=1.0, kappa_b=2.0, N=0, a=0.5, b=1.5), "N", ">= 1"),
    (xiong2025_observer_time, dict(n=3, mu=0.5, epsilon=1.0), "mu", ">= 1"),
    (xiong2025_observer_time, dict(n=3, mu=2.0, epsilon=-1.0), "epsilon", "> 0"),
    (xiong2025_observer_time, dict(n=0, mu=2.0, epsilon=1.0), "n", ">= 1"),
    (xiong2025_observer_rate, dict(alpha=2.7, beta=7.8, lambda_min=0.0, n_followers=5, mu=2.0), "lambda_min", "> 0"),
    (xiong2025_disturbance_observer_time, dict(lambda_max_p1=1.0, lambda_min_p2=0.5, r1=1.0, r2=1.0, rho=0.8,
                                               varrho=1.2, upsilon=0.6), "upsilon", "lambda_min_p2 = 0.5"),
    (xiong2025_disturbance_observer_time, dict(lambda_max_p1=1.0, lambda_min_p2=0.5, r1=1.0, r2=1.0, rho=1.2,
                                               varrho=1.2), "rho", "(0, 1)"),
    (xiong2025_tracking_time, dict(eta=1.0, zeta=1.0, mu1=1.0, mu2=1.1, disturbance_bound=1.0, observer_time=0.0),
     "mu1", "(0, 1)"),
    (xiong2025_tracking_time, dict(eta=1.0, zeta=1.0, mu1=0.5, mu2=1.1, disturbance_bound=1.0, observer_time=-1.0),
     "observer_time", ">= 0"),
]


@pytest.mark.parametrize("func,kwargs,field,fragment", BAD_INPUTS)
def test_bad_input_names_the_field(func: Callable[..., object], kwargs: dict[str, object], field: str,
                                   fragment: str) -> None:
    with pytest.raises(SpecError) as info:
        func(**kwargs)
    assert info.value.field == field
    msg = str(info.value)
    assert msg.startswith(f"{field}: expected") and "got" in msg and fragment in msg, msg


def test_results_are_frozen_and_validated() -> None:
    r = fixed_time_bound(1.0, 1.0, 0.5, 1.5)
    with pytest.raises(dataclasses.FrozenInstanceError):
        r.bound = 1.0  # type: ignore[misc]
    with pytest.raises(SpecError, match="comparison_time"):
        SettlingTime(bound=1.0, residual=0.0, comparison_time=2.0, time_from_v0=None, inequality="", source="")
    with pytest.raises(SpecError, match="residual"):
        SwitchedSettlingTime(bound=1.0, residual=0.5, residual_before_switch=1.0, decay_rate=1.0, min_dwell_time=0.0,
                             inequality="", source="")
    assert "Polyakov" in r.source and "V^0.5" in r.inequality


# ==========================================================================
# the bound/measured table of docs/derivations/settling.md
# ==========================================================================


def ratio_table() -> list[tuple[str, str, float, float, float]]:
    """Rows ``(calculator, case, bound, worst measured over V0 ∈ [1e-6, 1e12], ratio)``."""
    rows: list[tuple[str, str, float, float, float]] = []
    for a, b, p, q in FIXED_CASES:
        res = fixed_time_bound(a, b, p, q)
        worst = max(quad_time(a, b, p, q, 0.0, 0.0, v) for v in V0_GRID)
        rows.append(("fixed_time_bound", f"a={a:g} b={b:g} p={p:g} q={q:g}", res.bound, worst, res.bound / worst))
    for a, b, c in [(1.0, 1.0, 1.5), (2.0, 8.0, 1.2)]:
        res = symmetric_fixed_time_bound(a, b, c)
        worst = max(quad_time(b, a, 2 - c, c, 0.0, 0.0, v) for v in V0_GRID)
        rows.append(("symmetric (li2025 L1)", f"a={a:g} b={b:g} c={c:g}", res.bound, worst, res.bound / worst))
    for a, b, p, q, c, th, split in PRACTICAL_CASES[:4]:
        res = practical_fixed_time_bound(a, b, p, q, c, theta=th, split=split)  # type: ignore[arg-type]
        worst = max(_practical_measured(a, b, p, q, c, res.residual, v) for v in V0_GRID)
        rows.append(("practical (wu L1/li L3)", f"a={a:g} b={b:g} p={p:g} q={q:g} c={c:g} θ={th:g} {split}",
                     res.bound, worst, res.bound / worst))
    for case in JUMPY_CASES:
        c = {k: v for k, v in case.items() if k != "slack"}
        Tc = math.log(c["mu"]) / c["d1"] * (1 + case["slack"])
        for chi, d4 in ((1.0, 0.0), (0.5, 1e-4)):
            r = switched_fixed_time_bound(d4=d4, Tc=Tc, chi=chi, **c)
            worst = max(switched_measured(r, c, d4, v, periodic(Tc, Tc)) for v in V0_GRID)
            n = switched_measured.n_jumps  # type: ignore[attr-defined]
            text = ", ".join(f"{k}={v:g}" for k, v in c.items())
            rows.append(("switched (kang2025 L6)", f"{text}, Tc={Tc:.4g} χ={chi:g} d4={d4:g} ({n} jumps from 1e12)",
                         r.bound, worst, r.bound / worst))
    for Tc in (4.0, 6.0, 8.5, 2000.0):
        for d4 in (0.0, 0.5):
            r = switched_fixed_time_bound(d4=d4, Tc=Tc, chi=0.5, **KANG)
            worst = max(switched_measured(r, KANG, d4, v, periodic(Tc, Tc)) for v in V0_GRID)
            rows.append(("switched (kang2025 L6)", f"kang2025 §4, Tc={Tc:g} χ=0.5 d4={d4:g}", r.bound, worst,
                         r.bound / worst))
    lam = float(np.linalg.eigvalsh(XIONG_H)[0])
    eps = xiong2025_observer_rate(2.7, 7.8, lam, 5, 2.0)
    ch = xiong2025_observer_time(1, 2.0, eps)
    rows.append(("xiong2025 Th1 channel", f"comparison, ε={eps:.4f} μ=2", ch.bound, ch.comparison_time,
                 ch.conservatism))
    eta, zeta = 2**0.75 * 0.8, 2**1.05 * 5**-0.05 * 0.1
    tr = xiong2025_tracking_time(eta, zeta, 0.5, 1.1, 1.0, observer_time=0.0)
    worst = max(quad_time(eta, zeta, 0.75, 1.05, 1.0, tr.residual, v) for v in V0_GRID)
    rows.append(("xiong2025 Th3", "Remark 8 gains, Θ=1, T_ob=0", tr.bound, worst, tr.bound / worst))
    return rows


@pytest.mark.slow
def test_ratio_table_never_below_one() -> None:
    rows = ratio_table()
    assert all(ratio >= 1 - TOL for *_, ratio in rows)


if __name__ == "__main__":  # pragma: no cover - prints the table of docs/derivations/settling.md
    print("| calculator | case | bound | worst measured | bound / measured |")
    print("|---|---|---:|---:|---:|")
    for name, case, bound, worst, ratio in ratio_table():
        print(f"| {name} | {case} | {bound:.5g} | {worst:.5g} | {ratio:.4f} |")
