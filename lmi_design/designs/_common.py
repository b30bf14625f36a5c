"""Pieces shared by the design modules: config-key checks, the largest-accepted-value search, the
comparisons of stored and recomputed values, the upward rounding of stated bounds, and the directed
rounding of a float64 value whose last bits depend on the platform."""

from __future__ import annotations

import math
from decimal import ROUND_CEILING, ROUND_FLOOR, Decimal, localcontext
from fractions import Fraction
from typing import Any, Callable, Mapping, TypeVar

import numpy as np
from numpy.typing import ArrayLike

from stability._checks import finite_number, prefixed
from stability.errors import SpecError

__all__ = ["check_keys", "largest_accepted", "prefixed", "matches", "is_number", "MATCH_TOLERANCE", "fixed_grid",
           "STEP_TOLERANCE", "same_json", "section_claims", "round_up", "BOUND_DIGITS", "round_directed", "EIGENVALUE_PAD",
           "lambda_min_floor"]

T = TypeVar("T")


def check_keys(config: Any, allowed: set[str], where: str) -> None:
    """Reject a non-table or an unknown key; the error names ``where.key`` (``key`` at the top level)."""
    if not isinstance(config, Mapping):
        raise SpecError(where or "config", f"expected a table, got {type(config).__name__}")
    unknown = sorted(set(config) - allowed)
    if unknown:
        raise SpecError(f"{where}.{unknown[0]}" if where else unknown[0],
                        f"unknown key; expected one of {', '.join(sorted(allowed))}")


def largest_accepted(
    attempt: Callable[[float], T | None], start: float, *, rel_tol: float, upper_limit: float, lower_limit: float
) -> tuple[float | None, T | None, float | None]:
    """Largest ``s`` with ``attempt(s) is not None`` met by doubling / halving from ``start``, then bisection.

    Returns ``(low, result at low, high)``: ``low`` the largest accepted value met (``None`` if none),
    ``high`` the smallest refused one above it (``None`` if none below ``upper_limit``). Acceptance is
    not assumed monotone; the answer is the largest accepted value the search met.

    Examples
    --------
    >>> largest_accepted(lambda s: s if s <= 3.0 else None, 1.0, rel_tol=1e-3, upper_limit=100, lower_limit=1e-6)
    (3.0, 3.0, 3.001953125)
    """
    scale = start
    best = attempt(scale)
    low, high = (scale, None) if best is not None else (None, scale)
    while low is not None and high is None and scale < upper_limit:
        scale = min(2 * scale, upper_limit)
        result = attempt(scale)
        if result is not None:
            low, best = scale, result
        else:
            high = scale
    while low is None and scale > lower_limit:
        scale /= 2
        result = attempt(scale)
        if result is not None:
            low, best = scale, result
        else:
            high = scale
    if low is not None and high is not None:
        while high - low > rel_tol * low:
            middle = (low + high) / 2
            result = attempt(middle)
            if result is not None:
                low, best = middle, result
            else:
                high = middle
    return low, best, high


#: Relative tolerance of float recomputations of the same formulas (eigenvalues, Lyapunov solves).
MATCH_TOLERANCE = 1e-9


def is_number(value: Any) -> bool:
    """A finite int or float (not a bool)."""
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


def matches(stored: Any, recomputed: Any) -> bool:
    """Equal JSON values, floats up to 1e-9 relative (float recomputations of the same formulas)."""
    if isinstance(recomputed, Mapping):
        return isinstance(stored, Mapping) and set(stored) == set(recomputed) and all(
            matches(stored[k], v) for k, v in recomputed.items())
    if isinstance(recomputed, (list, tuple)):
        return isinstance(stored, (list, tuple)) and len(stored) == len(recomputed) and all(
            matches(s, r) for s, r in zip(stored, recomputed))
    if isinstance(recomputed, float) and not isinstance(recomputed, bool):
        return is_number(stored) and math.isclose(stored, recomputed, rel_tol=MATCH_TOLERANCE, abs_tol=1e-12)
    return type(stored) is type(recomputed) and stored == recomputed


def same_json(stored: Any, recomputed: Any) -> bool:
    """Equal as JSON documents, types included: ``1`` is not ``1.0``, ``True`` is not ``1``, key sets equal.

    Examples
    --------
    >>> same_json({"a": [1.0, "x"]}, {"a": [1.0, "x"]}), same_json({"a": 1}, {"a": 1.0}), same_json([True], [1])
    (True, False, False)
    """
    if isinstance(recomputed, Mapping):
        return isinstance(stored, Mapping) and set(stored) == set(recomputed) and all(
            same_json(stored[k], v) for k, v in recomputed.items())
    if isinstance(recomputed, (list, tuple)):
        return isinstance(stored, (list, tuple)) and len(stored) == len(recomputed) and all(
            same_json(s, r) for s, r in zip(stored, recomputed))
    return type(stored) is type(recomputed) and stored == recomputed


def section_claims(certificate: Any, problem: Any, assumptions: Any) -> list:
    """The claims ``problem`` and ``assumptions``: the stored sections equal, as JSON, the ones the design
    writes for the spec rebuilt from the stored problem (``spec.to_dict()`` and its assumptions).

    A key the spec does not read, a retyped number or an edited assumption therefore refutes the
    certificate (:func:`lmi_design.verify.unchecked_keys` requires both claims).
    """
    from lmi_design.registry import Claim

    return [
        Claim("problem", "stored problem", "the spec's canonical problem", same_json(certificate.problem, problem),
              "the stored problem is exactly what the design writes for the spec it describes"),
        Claim("assumptions", "stored assumptions", "the design's assumptions for this problem",
              same_json(certificate.assumptions, assumptions),
              "the stored assumptions are exactly those the design states for this problem"),
    ]


#: Significant digits of a bound stated by :func:`round_up`.
BOUND_DIGITS = 6


def round_up(value: Fraction, digits: int = BOUND_DIGITS, *, root: bool = False) -> float:
    """The float64 of ``digits`` significant digits at or above ``value`` (``√value`` with ``root``), then up to an ulp.

    Directed rounding of an exact rational: a stated upper bound computed with it is never below the
    real number, and recomputing it gives the same float on every platform (exact rationals, decimal
    arithmetic and the correctly rounded ``float(Fraction)``; no float operation decides the result),
    so ``verify`` compares it exactly: one ulp less is refuted.

    Examples
    --------
    >>> round_up(Fraction(1, 3)), round_up(Fraction(2), root=True), round_up(Fraction(9), root=True)
    (0.333334, 1.41422, 3.0)
    >>> round_up(Fraction(0))
    0.0
    """
    if value < 0:
        raise ValueError(f"expected a value ≥ 0, got {value}")
    if value == 0:
        return 0.0
    with localcontext() as context:
        context.prec, context.rounding = 60, ROUND_CEILING  # the quotient is ≥ value
        decimal = Decimal(value.numerator) / Decimal(value.denominator)
        if root:
            decimal = decimal.sqrt()  # correctly rounded to 60 digits (half-even): the check below decides
        quantum = Decimal(1).scaleb(decimal.adjusted() - (digits - 1))
        out = float(decimal.quantize(quantum, rounding=ROUND_CEILING))

    def below(x: float) -> bool:
        return Fraction(x) ** 2 < value if root else Fraction(x) < value

    while below(out):  # the 60-digit sqrt or the conversion to float fell short: step up to the next float
        out = math.nextafter(out, math.inf)
    return out


def round_directed(value: float, up: bool, *, digits: int, pad: float, scale: float | None = None) -> float:
    """A float64 ``value`` as a certificate states it: moved by ``pad·scale`` to its safe side, then
    rounded to ``digits`` significant digits in the same direction (``up``: never below ``value``).

    ``scale`` is ``|value|`` unless given (an eigenvalue's error scales with the largest one).  Why:
    a value computed through LAPACK or libm (eigenvalues, powers, logarithms) may differ in its last
    bits on another platform (MKL, OpenBLAS, Accelerate; another libm), and verify compares the stated
    number exactly with its own recomputation.  The pad exceeds that error, so the stated number is on
    the safe side of the exact one on every platform; the rounding is far coarser than the error, so
    every platform states the same float, unless the value lies within the error (a few ulps) of a
    multiple of the last digit — a chance of about error/unit per number (1e-15/1e-6 = 1e-9 for six
    digits), and then verify refutes, the safe side.

    Examples
    --------
    >>> round_directed(18.77531914, True, digits=6, pad=1e-9), round_directed(1.00395396, False, digits=6, pad=1e-9)
    (18.7754, 1.00395)
    >>> round_directed(2.0, True, digits=6, pad=1e-9), round_directed(0.0, False, digits=6, pad=1e-9)
    (2.00001, 0.0)
    """
    shift = pad * (abs(value) if scale is None else abs(scale))
    padded = value + shift if up else value - shift
    if padded == 0:
        return 0.0
    d = Decimal(repr(padded))
    quantum = Decimal(1).scaleb(d.adjusted() - (digits - 1))
    return float(d.quantize(quantum, rounding=ROUND_CEILING if up else ROUND_FLOOR))


#: Relative pad (to ``max|λ|``) of a stated smallest eigenvalue of a symmetric matrix (:func:`lambda_min_floor`).
EIGENVALUE_PAD = 1e-9


def lambda_min_floor(eigenvalues: ArrayLike, digits: int = BOUND_DIGITS) -> float:
    """A lower bound of ``λmin`` of a symmetric matrix from its float64 eigenvalues (``eigvalsh``, ascending),
    the same float on every platform: ``λ_1 − 1e-9·max|λ|``, then :func:`round_directed` down.

    LAPACK's symmetric eigensolvers are backward stable: each computed eigenvalue is within
    ``c·n·eps·‖A‖₂`` of the exact one, whatever the library, so two platforms differ by that much
    relative to ``λmax``, not to ``λmin`` (which may be far smaller: the relative difference in
    ``λmin`` itself reached 1.4e-11 over random graphs).  Measured: numpy's ``eigvalsh`` within
    0.8 ulp of ``λmax`` of the exact ``λmin`` (mpmath, 50 digits) for the xiong2025 and li2025
    graphs, within ``0.5·n·eps·λmax`` over random weighted graphs of 3–200 nodes, and LAPACK's
    drivers ev, evd, evr, evx within ``0.04·n·eps·λmax`` of each other.  The pad
    ``1e-9·λmax`` exceeds ``n·eps·λmax`` for ``n`` up to 4·10⁶, and six digits are ~10⁷ times
    coarser than the platform differences.

    Examples
    --------
    >>> lambda_min_floor([0.1338017374909777, 4.655442381549831])
    0.133801
    """
    lam = np.asarray(eigenvalues, dtype=float)
    top = float(np.max(np.abs(lam)))
    return round_directed(float(lam[0]) - EIGENVALUE_PAD * top, False, digits=digits, pad=EIGENVALUE_PAD)


#: ``t_end/dt`` must be an integer to this (float division of decimal inputs).
STEP_TOLERANCE = 1e-9


def fixed_grid(t_end: Any, dt: Any) -> tuple[float, float]:
    """A ``[simulation]`` table's horizon and step: both ``> 0``, ``t_end/dt`` an integer (errors name the field).

    Examples
    --------
    >>> fixed_grid(20, 0.001)
    (20.0, 0.001)
    >>> fixed_grid(150.0, 0.007)
    Traceback (most recent call last):
    ...
    stability.errors.SpecError: simulation.dt: expected t_end/dt an integer (t_end = 150), got dt = 0.007 (t_end/dt = 21428.6)
    """
    t_end = finite_number(t_end, "simulation.t_end", low=0.0)
    dt = finite_number(dt, "simulation.dt", low=0.0)
    ratio = t_end / dt
    if ratio < 1.0 - STEP_TOLERANCE or abs(ratio - round(ratio)) > STEP_TOLERANCE * max(1.0, ratio):
        raise SpecError("simulation.dt", f"expected t_end/dt an integer (t_end = {t_end:g}), got dt = "
                                         f"{dt:g} (t_end/dt = {ratio:g})")
    return t_end, dt

