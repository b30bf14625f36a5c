"""The leader-and-DFTO right-hand side of :func:`sims.xiong2025_loop.simulate_observer`, lean (private).

Stage 1 of the cascade runs at ``dt_observer = 5e-5`` s: 200 000 RK4 steps, 800 000 right-hand
sides, for a 10 s run. Composed from the public, validating functions of
:mod:`sims.xiong2025_plant` and :mod:`sims.xiong2025_observers` one evaluation took about 0.7 ms,
nearly all of it argument checks and the allocations of general ``(..., 3)`` broadcasting on a
3-vector. Here the same formulas, in the same order, are evaluated on the one shape stage 1 has:
the leader's three states as Python floats (``math``), the estimates as one ``(N, 3)`` array, every
constant computed once. ``tests/sims/test_xiong2025_loop.py`` checks that both give the same
derivative to rounding at random states, in both scenarios.
"""

from __future__ import annotations

import math
from typing import Callable

import numpy as np

from sims import xiong2025_plant as plant

__all__ = ["stage1_rhs"]


def stage1_rhs(setting) -> Callable[[float, np.ndarray, object], np.ndarray]:
    """``rhs(t, y, lookup)`` for ``y = (x_0 (3), r, x̂ (N·3))``: the leader under our law, the
    command filter (scenario 2) and the DFTO (4) at ``u = 0`` (the followers do not know ``u_0``).

    ``setting`` is a :class:`sims.xiong2025_loop.ConsensusSetting` (validated there).
    """
    arm, n_followers = setting.arm, setting.n_followers
    gains = setting.dfto_gains
    n = gains.n
    N, B, D, M, H, Km = arm.N, arm.B, arm.D, arm.M, arm.H, arm.Km
    g = np.asarray(arm.input_gains, dtype=float)
    g1, g2, g3 = (float(v) for v in g)
    pole = plant.LEADER_POLE
    p3, p3sq, p3cube = 3 * pole, 3 * pole**2, pole**3
    coupling = np.diag(setting.adjacency.sum(axis=1) + setting.pinning) - setting.adjacency  # L + B
    alpha, beta, gamma = np.array(gains.alpha), np.array(gains.beta), np.array(gains.gamma)
    low, high, c = 1.0 - 1.0 / gains.mu, 1.0 + 1.0 / gains.mu, gains.c
    local = setting.gamma_sum == "local"
    scenario = setting.scenario
    tau = plant.COMMAND_FILTER_TIME
    out = np.empty(4 + 3 * n_followers)

    def reference(t: float, r: float) -> tuple[float, float, float, float]:
        if scenario == 1:
            wt, a, w = t * 2.25, 2.0, 2.25  # plant.sine_reference's defaults
            return a * math.sin(wt), a * w * math.cos(wt), -a * w**2 * math.sin(wt), -a * w**3 * math.cos(wt)
        rate = plant.command_filter_rhs(r, t)
        return r, rate, -rate / tau, rate / tau**2

    def rhs(t: float, y: np.ndarray, lookup: object) -> np.ndarray:
        x1, x2, x3, r = float(y[0]), float(y[1]), float(y[2]), float(y[3])
        ref0, ref1, ref2, ref3 = reference(t, r)
        # leader: drift (plant.drift), our tracking law (plant.leader_input), model (plant.model)
        f2 = -(N / D) * math.sin(x1) - (B / D) * x2
        f3 = -(Km / M) * x2 - (H / M) * x3
        z3 = f2 + x3 / D
        v = ref3 - p3 * (z3 - ref2) - p3sq * (x2 - ref1) - p3cube * (x1 - ref0)
        u0 = M * (D * v + N * math.cos(x1) * x2 + B * z3 - f3)
        out[0], out[1], out[2] = g1 * x2, f2 + g2 * x3, f3 + g3 * u0
        out[3] = plant.command_filter_rhs(r, t) if scenario == 2 else 0.0
        # DFTO (4): the model at u = 0, then the fixed-time terms of the local errors
        xhat = y[4:].reshape(n_followers, 3)
        model = np.empty((n_followers, 3))
        model[:, 0] = g1 * xhat[:, 1]
        model[:, 1] = (-(N / D) * np.sin(xhat[:, 0]) - (B / D) * xhat[:, 1]) + g2 * xhat[:, 2]
        model[:, 2] = -(Km / M) * xhat[:, 1] - (H / M) * xhat[:, 2]
        xi = coupling @ (xhat - y[:3])
        sign = np.sign(xi)
        size = np.abs(xi)
        s = np.cumsum(size if local else size.sum(axis=0, keepdims=True), axis=-1)
        estimate = model - sign * (alpha * size**low + beta * size**high + gamma * s)
        estimate[:, n - 1] -= c * sign[:, n - 1]
        out[4:] = estimate.ravel()
        return out.copy()

    return rhs
