r"""The xiong2025 §4 arm and the bounds on its leader that Theorem 1's conditions need.

xiong2025's leader and followers are a single-link arm driven by a DC motor (``D q̈ + B q̇ + N sin q
= I``, ``M İ + H I = u − Km q̇``; the readings are in docs/reconstruction/xiong2025.md).  This module
holds what the *design* needs of it — the constants (:class:`ArmParameters`, ours: the paper takes
them from its ref. [46]) and the leader's bounds on the scenarios' references
(:func:`reference_bounds`, :func:`leader_input_bound`, :func:`leader_bounds`).  The vector fields,
the leader's law and the scenarios are in :mod:`sims.xiong2025_plant`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from stability.errors import SpecError
from stability.xiong2025_example import LeaderBounds

__all__ = ["ArmParameters", "COMMAND_FILTER_TIME", "reference_bounds", "leader_input_bound", "leader_bounds"]

#: Time constant of the command filter ``1/(0.1 s + 1)`` of scenario 2.
COMMAND_FILTER_TIME = 0.1


@dataclass(frozen=True, kw_only=True)
class ArmParameters:
    r"""The arm and motor constants (``D q̈ + B q̇ + N sin q = I``, ``M İ + H I = u − Km q̇``).

    **Our choice, not the paper's**: xiong2025 names ``N, B, D, M, H, Km`` and takes their values
    from its ref. [46], which is not in the text.  The defaults are the set commonly used for this
    benchmark in the backstepping literature (the one-link robot with motor dynamics, e.g. Kwan &
    Lewis, IEEE SMC-A 30(6), 2000; we could not re-read the numbers there).  They give an arm
    that hangs stably: the linearisation at the origin has the characteristic polynomial
    ``s³ + 11s² + 220s + 100`` (poles −0.46 and −5.27 ± 13.7j), the electrical time constant is
    ``M/H = 0.1 s``, and holding the arm at ``q`` takes ``I = N sin q`` (10 A at most).  Following
    scenario 1 then takes ``|u_0| ≤ 48.5 V``, i.e. ``|g_03 u_0| ≈ 1e3``: far above the DFTO's
    ``c_3 = 10`` of Remark 8, which Theorem 1 needs to dominate it (the back-EMF part alone,
    ``(Km/M)·x_02``, reaches 900 at the command's peak speed; :func:`leader_input_bound`).

    Parameters
    ----------
    N : float
        Gravity term ``m g l`` [N·m], ``≥ 0``.
    B : float
        Viscous friction [N·m·s/rad], ``≥ 0``.
    D : float
        Inertia [kg·m²], ``> 0``.
    M : float
        Armature inductance [H], ``> 0``.
    H : float
        Armature resistance [Ω], ``≥ 0``.
    Km : float
        Back-EMF constant [V·s/rad, numerically the torque constant in N·m/A] (torque = ``I``), ``≥ 0``.

    Raises
    ------
    SpecError
        Naming the field.

    Examples
    --------
    >>> ArmParameters().Km, ArmParameters(D=2.0).D
    (10.0, 2.0)
    >>> ArmParameters(M=0.0)
    Traceback (most recent call last):
    ...
    stability.errors.SpecError: M: expected a finite number > 0, got 0.0
    """

    N: float = 10.0
    B: float = 1.0
    D: float = 1.0
    M: float = 0.05
    H: float = 0.5
    Km: float = 10.0

    def __post_init__(self) -> None:
        for name in ("N", "B", "D", "M", "H", "Km"):
            value = getattr(self, name)
            strict = name in ("D", "M")  # they divide
            if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)) \
                    or not math.isfinite(value) or value < 0 or (strict and value == 0):
                raise SpecError(name, f"expected a finite number {'>' if strict else '≥'} 0, got {value!r}")
            object.__setattr__(self, name, float(value))
        # g = (1, 1/D, 1/M), read by every right-hand-side evaluation
        gains = np.array([1.0, 1.0 / self.D, 1.0 / self.M])
        gains.setflags(write=False)
        object.__setattr__(self, "_input_gains", gains)

    @property
    def input_gains(self) -> np.ndarray:
        """``(g_1, g_2, g_3) = (1, 1/D, 1/M)`` (read-only), the input gains of the arm's three channels."""
        return self._input_gains


def leader_input_bound(reference_bounds: ArrayLike, arm: ArmParameters) -> float:
    r"""A bound ``ū_0`` of the leader's input once it tracks exactly (``x_01 = r``): Theorem 1's ``u_0^max``.

    On the reference ``x_03 = D r'' + N sin r + B r'`` and
    ``u_0 = M D r''' + (M N cos r + Km + H B) r' + (M B + H D) r'' + H N sin r``, so
    ``|u_0| ≤ M D ρ_3 + (M N + Km + H B) ρ_1 + (M B + H D) ρ_2 + H N min(1, ρ_0)`` with
    ``ρ_k ≥ |r^{(k)}|``.  It does not cover the start-up transient or the kink of a filtered step.

    Parameters
    ----------
    reference_bounds : array_like, shape (4,)
        ``(ρ_0, ρ_1, ρ_2, ρ_3)``; for ``A sin ωt`` they are ``A ω^k``.
    arm : ArmParameters

    Examples
    --------
    Scenario 1 (``2 sin 2.25t``): 61.2 V (simulated peak 48.5 V), so ``g_03 ū_0 = ū_0/M ≈ 1.2e3``.

    >>> round(leader_input_bound([2 * 2.25**k for k in range(4)], ArmParameters()), 1)
    61.2
    """
    rb = np.asarray(reference_bounds, dtype=float)
    if rb.shape != (4,) or not np.all(np.isfinite(rb) & (rb >= 0)):
        raise SpecError("reference_bounds", f"expected four finite bounds ≥ 0 of |r|, |r'|, |r''|, |r'''|, "
                                            f"got {rb.tolist()}")
    m, d, n, b, h = arm.M, arm.D, arm.N, arm.B, arm.H
    return float(m * d * rb[3] + (m * n + arm.Km + h * b) * rb[1] + (m * b + h * d) * rb[2] + h * n * min(1.0, rb[0]))


def reference_bounds(scenario: int) -> tuple[float, float, float, float]:
    """``(ρ_0, ρ_1, ρ_2, ρ_3)``, bounds of ``|r|, |ṙ|, |r̈|, |r⃛|`` of the command of scenario 1 or 2.

    Scenario 1: ``2 sin 2.25t`` gives ``2·2.25^k``.  Scenario 2: the step of 1.3 through
    ``1/(0.1s + 1)`` is ``r = 1.3(1 − e^{−(t−3.5)/0.1})``, whose derivatives peak just after the step:
    ``1.3/0.1^k``.

    Examples
    --------
    >>> reference_bounds(1), reference_bounds(2)
    ((2.0, 4.5, 10.125, 22.78125), (1.3, 13.0, 130.0, 1300.0))
    """
    if scenario == 1:
        return tuple(2.0 * 2.25**k for k in range(4))
    if scenario == 2:
        return tuple(round(1.3 / COMMAND_FILTER_TIME**k, 9) for k in range(4))
    raise SpecError("scenario", f"expected 1 or 2, got {scenario!r}")


def leader_bounds(arm: ArmParameters, scenario: int) -> LeaderBounds:
    """Theorem 1's bounds on the leader's dynamics for the arm, on the reference of ``scenario``.

    * ``max‖∇f_01‖ = 0``, ``max‖∇f_02‖ = ‖(N/D, B/D)‖``, ``max‖∇f_03‖ = ‖(Km/M, H/M)‖``: global
      (``|cos| ≤ 1``), so they hold wherever the estimates go;
    * ``∇g_0k = 0`` (constant ``g``), ``ḡ_03 = 1/M``;
    * ``max|x_02| ≤ ρ_1``, ``max|x_03| ≤ D ρ_2 + B ρ_1 + N min(1, ρ_0)`` and ``ū_0``
      (:func:`leader_input_bound`) hold once the leader is on its reference (``x_01 = r``).
      They do not cover the leader's start-up transient: that is an assumption of every
      certificate that uses them (the measured leader stays inside them in §4's settings).

    Examples
    --------
    >>> b = leader_bounds(ArmParameters(), 1)
    >>> [round(v, 3) for v in b.f_lipschitz], b.next_state_bound, round(b.g_n_bound * b.u0_bound, 1)
    ([0.0, 10.05, 200.25], (4.5, 24.625), 1224.2)
    """
    rho = reference_bounds(scenario)
    d, m = arm.D, arm.M
    return LeaderBounds(f_lipschitz=(0.0, math.hypot(arm.N / d, arm.B / d), math.hypot(arm.Km / m, arm.H / m)),
                        g_lipschitz=(0.0, 0.0),
                        next_state_bound=(rho[1], d * rho[2] + arm.B * rho[1] + arm.N * min(1.0, rho[0])),
                        g_n_bound=1.0 / m, u0_bound=leader_input_bound(rho, arm))
