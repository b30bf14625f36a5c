"""The leader-and-DFTO right-hand side of :func:`sims.xiong2025_loop.simulate_observer`, lean (private).

Stage 1 of the cascade runs at ``dt_observer = 5e-5`` s: 200 000 RK4 steps, 800 000 right-hand
sides, for a 10 s run. Composed from the public, validating functions of
:mod:`sims.xiong2025_plant` and :mod:`sims.xiong2025_observers` one evaluation took about 0.7 ms,
nearly all of it argument checks and the allocations of general ``(..., 3)`` broadcasting on a
3-vector. Here the same formulas, in the same order, are evaluated on the shapes stage 1 has: the
leader's three states (and the command filter's) as Python floats (``math``), the estimates as one
``(..., N, 3)`` array, every constant computed once. The leading axes of the estimates are draws of
the Monte Carlo batch (:mod:`sims._xiong2025_batch`): every operation on them is elementwise or one
``(N, N) @ (N, 3)`` product per draw, so a draw's derivative does not depend on the others'.
``tests/sims/test_xiong2025_loop.py`` checks that :func:`stage1_rhs` and the composed public
functions give the same derivative to rounding at random states, in both scenarios.
"""

from __future__ import annotations

import math
from typing import Callable

import numpy as np

from sims import xiong2025_plant as plant

__all__ = ["leader_rhs", "dfto_rhs", "stage1_rhs"]

#: ``leader(t, x1, x2, x3, r) -> (ẋ1, ẋ2, ẋ3, ṙ)``.
LeaderRhs = Callable[[float, float, float, float, float], tuple[float, float, float, float]]
#: ``dfto(xhat (..., N, 3), x0 (3,)) -> d xhat/dt (..., N, 3)``.
DftoRhs = Callable[[np.ndarray, np.ndarray], np.ndarray]


def leader_rhs(setting) -> LeaderRhs:
    """The leader under our law and the command filter (scenario 2; ``ṙ = 0`` in scenario 1).

    ``setting`` is a :class:`sims.xiong2025_loop.ConsensusSetting` (validated there).
    """
    arm = setting.arm
    N, B, D, M, H, Km = arm.N, arm.B, arm.D, arm.M, arm.H, arm.Km
    g1, g2, g3 = (float(v) for v in np.asarray(arm.input_gains, dtype=float))
    pole = plant.LEADER_POLE
    p3, p3sq, p3cube = 3 * pole, 3 * pole**2, pole**3
    scenario = setting.scenario
    tau = plant.COMMAND_FILTER_TIME

    def reference(t: float, r: float) -> tuple[float, float, float, float]:
        if scenario == 1:
            wt, a, w = t * 2.25, 2.0, 2.25  # plant.sine_reference's defaults
            return a * math.sin(wt), a * w * math.cos(wt), -a * w**2 * math.sin(wt), -a * w**3 * math.cos(wt)
        rate = plant.command_filter_rhs(r, t)
        return r, rate, -rate / tau, rate / tau**2

    def rhs(t: float, x1: float, x2: float, x3: float, r: float) -> tuple[float, float, float, float]:
        ref0, ref1, ref2, ref3 = reference(t, r)
        # drift (plant.drift), our tracking law (plant.leader_input), model (plant.model)
        f2 = -(N / D) * math.sin(x1) - (B / D) * x2
        f3 = -(Km / M) * x2 - (H / M) * x3
        z3 = f2 + x3 / D
        v = ref3 - p3 * (z3 - ref2) - p3sq * (x2 - ref1) - p3cube * (x1 - ref0)
        u0 = M * (D * v + N * math.cos(x1) * x2 + B * z3 - f3)
        return g1 * x2, f2 + g2 * x3, f3 + g3 * u0, plant.command_filter_rhs(r, t) if scenario == 2 else 0.0

    return rhs


def dfto_rhs(setting) -> DftoRhs:
    """The DFTO (4) at ``u = 0`` (the followers do not know ``u_0``), for estimates of shape ``(..., N, 3)``.

    ``setting`` is a :class:`sims.xiong2025_loop.ConsensusSetting` (validated there).
    """
    arm, gains = setting.arm, setting.dfto_gains
    n = gains.n
    N, B, D, M, H, Km = arm.N, arm.B, arm.D, arm.M, arm.H, arm.Km
    g1, g2, _ = (float(v) for v in np.asarray(arm.input_gains, dtype=float))
    coupling = np.diag(setting.adjacency.sum(axis=1) + setting.pinning) - setting.adjacency  # L + B
    alpha, beta, gamma = np.array(gains.alpha), np.array(gains.beta), np.array(gains.gamma)
    low, high, c = 1.0 - 1.0 / gains.mu, 1.0 + 1.0 / gains.mu, gains.c
    local = setting.gamma_sum == "local"

    def rhs(xhat: np.ndarray, x0: np.ndarray) -> np.ndarray:
        # the model at u = 0, then the fixed-time terms of the local errors
        model = np.empty(xhat.shape)
        model[..., 0] = g1 * xhat[..., 1]
        model[..., 1] = (-(N / D) * np.sin(xhat[..., 0]) - (B / D) * xhat[..., 1]) + g2 * xhat[..., 2]
        model[..., 2] = -(Km / M) * xhat[..., 1] - (H / M) * xhat[..., 2]
        xi = coupling @ (xhat - x0)  # one (N, N) @ (N, 3) product per draw
        sign = np.sign(xi)
        size = np.abs(xi)
        s = np.cumsum(size if local else size.sum(axis=-2, keepdims=True), axis=-1)
        estimate = model - sign * (alpha * size**low + beta * size**high + gamma * s)
        estimate[..., n - 1] -= c * sign[..., n - 1]
        return estimate

    return rhs


def stage1_rhs(setting) -> Callable[[float, np.ndarray, object], np.ndarray]:
    """``rhs(t, y, lookup)`` for ``y = (x_0 (3), r, x̂ (N·3))``: :func:`leader_rhs` and :func:`dfto_rhs`
    for the engine (:func:`sims.engine.simulate`).

    ``setting`` is a :class:`sims.xiong2025_loop.ConsensusSetting` (validated there).
    """
    leader, dfto = leader_rhs(setting), dfto_rhs(setting)
    n_followers = setting.n_followers

    def rhs(t: float, y: np.ndarray, lookup: object) -> np.ndarray:
        out = np.empty(y.shape)
        out[:4] = leader(t, float(y[0]), float(y[1]), float(y[2]), float(y[3]))
        out[4:] = dfto(y[4:].reshape(n_followers, 3), y[:3]).ravel()
        return out

    return rhs
