"""Tests of stability.li2025_problem's choices that the paper does not print.

Independent references: every assignment of the six hexagon vertices to the six UAVs, enumerated;
the heading loop ``θ̇ = −μ3 sig^{μ4}(θ)`` solved in closed form and by RK4.
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from stability.li2025_problem import LI2025_PROBLEM, LI2025_STRAIGHT_LINE, N_UAV, UavGains


def test_uav_offsets_are_the_minimum_total_distance_assignment():
    start = np.array(LI2025_PROBLEM.uav_positions)[:, :2]
    leader = np.array(LI2025_PROBLEM.leader.position)
    offsets = np.array(LI2025_PROBLEM.uav_offsets)[:, :2]
    vertices = [offsets[k] for k in range(N_UAV)]
    cost = {perm: sum(np.linalg.norm(start[i] - leader - vertices[k]) for i, k in enumerate(perm))
            for perm in itertools.permutations(range(N_UAV))}
    best = min(cost.values())
    assert cost[tuple(range(N_UAV))] == pytest.approx(best, abs=1e-12)
    assert sum(c <= best + 1e-9 for c in cost.values()) == 1  # and it is the only one
    np.testing.assert_allclose(np.linalg.norm(offsets, axis=1), 4.0)
    assert np.array_equal(LI2025_STRAIGHT_LINE.uav_offsets, LI2025_PROBLEM.uav_offsets)


@pytest.mark.parametrize("theta0", [1.5, 3.0, 30.0, 300.0])
def test_heading_loop_reaches_one_radian_within_the_start_free_time_for_mu4_above_one(theta0):
    # Why μ4 > 1 (docs/reconstruction/li2025.md): θ̇ = −μ3 θ^{μ4} from θ0 > 1 reaches 1 at
    # (1 − θ0^{1−μ4})/(μ3(μ4 − 1)) < 1/(μ3(μ4 − 1)), whatever θ0; at μ4 ≤ 1 the time grows without
    # bound with θ0 (log θ0/μ3 at μ4 = 1).
    g = UavGains()
    mu3, mu4 = g.mu3, g.mu4
    assert mu4 > 1.0
    closed_form = (1.0 - theta0 ** (1.0 - mu4)) / (mu3 * (mu4 - 1.0))
    dt, theta, t = 1e-4, theta0, 0.0
    while theta > 1.0:
        k1 = -mu3 * theta ** mu4
        k2 = -mu3 * (theta + dt / 2 * k1) ** mu4
        k3 = -mu3 * (theta + dt / 2 * k2) ** mu4
        k4 = -mu3 * (theta + dt * k3) ** mu4
        theta, t = theta + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4), t + dt
    assert t == pytest.approx(closed_form, abs=2 * dt)
    assert t < 1.0 / (mu3 * (mu4 - 1.0))
