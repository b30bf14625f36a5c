r"""li2025's closed loop: the estimator, six UAVs and three UGVs under each UGV controller, in one run.

State, in order:

* the estimates ``(x̂_i, ŷ_i, θ̂_i)`` of every follower (9 × 3), driven by the implicit estimator
  (14)–(16) on the whole follower graph (:class:`sims.li2025_uav.Estimator`);
* the UAVs' positions and headings (6 × 4), driven by (8) under the law (33)–(34) with the
  estimator's ``v̂``, ``ŵ`` (24)–(25), the pitch profile and the speed disturbances;
* for each UGV controller (``proposed``, ``baseline``: :class:`sims.li2025_ugv.UgvLaw`), a copy of
  the three UGVs: positions, velocities (3 × 2 × 2) and the adaptive states ``ς̂``, ``ϕ̂``
  (3 × 3), under (11) with saturation, the attack and the disturbances.

The UAV side does not depend on the UGV controller, so both UGV copies share one estimator and
one UAV formation. RPF singularities cannot be stepped over silently: a UGV pair at or inside
``R_in`` makes the law's command non-finite and the engine stops the run as diverged.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from sims.engine import SimulationOptions, Trajectory, simulate
from sims.li2025_uav import Estimator, _derived_leader, _formation_law, _kinematics, _local_errors
from sims.li2025_ugv import UgvLaw, ugv_acceleration
from stability.errors import SpecError
from stability.li2025_problem import N_UAV, N_UGV, LiProblem
from stability.sinusoids import SinusoidBank

__all__ = ["UgvRecord", "FormationRun", "simulate_formation", "CONTROLLERS"]

#: The UGV controllers: li2025's (49)–(51) and ref. [11]'s (no attack compensation).
CONTROLLERS = ("proposed", "baseline")
_N = N_UAV + N_UGV


@dataclass(frozen=True)
class UgvRecord:
    """One UGV controller's record: positions, velocities, unsaturated commands (K, 3, 2), adaptive states (K, 3, 3).

    ``stopped_at``: the first grid time at which the controller's command was not finite (two UGVs at
    ``R_in``, where the RPF is infinite, or an overflow); its UGVs are frozen from there on. ``None``
    if it never happened.
    """

    positions: np.ndarray
    velocities: np.ndarray
    commands: np.ndarray
    adaptive: np.ndarray
    stopped_at: float | None = None


@dataclass(frozen=True)
class FormationRun:
    """A closed-loop run (arrays indexed by record first)."""

    t: np.ndarray
    dt: float
    leader: np.ndarray = field(repr=False)          #: (K, 8): x, y, θ, ẋ, ẏ, θ̇, ẍ, ÿ
    estimates: np.ndarray = field(repr=False)       #: (K, 9, 3)
    uav_positions: np.ndarray = field(repr=False)   #: (K, 6, 3)
    uav_headings: np.ndarray = field(repr=False)    #: (K, 6)
    ugv: dict = field(repr=False)                   #: controller name → UgvRecord
    diverged: bool = False
    diverged_at: float | None = None
    wall_time: float = 0.0
    problem: LiProblem | None = field(default=None, repr=False)
    trajectory: Trajectory | None = field(default=None, repr=False)


def simulate_formation(problem: LiProblem, *, controllers: Sequence[str] = CONTROLLERS, t_end: float = 150.0,
                       dt: float = 1e-3, record_every: int = 100,
                       progress: Callable[[str], None] | None = None) -> FormationRun:
    """Run the closed loop of ``problem`` with each UGV controller in ``controllers``.

    Examples
    --------
    >>> from stability.li2025_problem import LI2025_PROBLEM
    >>> run = simulate_formation(LI2025_PROBLEM, t_end=0.2, dt=1e-3, record_every=50)
    >>> run.estimates.shape, sorted(run.ugv), run.diverged
    ((5, 9, 3), ['baseline', 'proposed'], False)
    """
    unknown = [c for c in controllers if c not in CONTROLLERS]
    if unknown or not controllers:
        raise SpecError("controllers", f"expected a non-empty subset of {CONTROLLERS}, got {list(controllers)!r}")
    gains = problem.uav
    estimator = Estimator(problem.H, np.array(problem.pinning), np.array(gains.C), np.array(gains.D), gains.m)
    # One batched call of the proposed law serves every controller: the baseline is the proposed law
    # with ϕ̂ held at 0 (its state starts at 0 and its rate is masked), which is exactly UgvLaw("baseline").
    law = UgvLaw(problem, variant="proposed")
    width = law.state_size
    attack_compensated = np.array([name == "proposed" for name in controllers], dtype=float)[:, None, None]
    uav_disturbance = SinusoidBank(list(problem.uav_disturbance))
    ugv_disturbance = SinusoidBank(problem.ugv_disturbance)
    offsets = np.array(problem.uav_offsets)
    n_ctrl = len(controllers)
    sizes = (_N * 3, N_UAV * 4, n_ctrl * N_UGV * (4 + width))

    def unpack(x: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        a, b = sizes[0], sizes[0] + sizes[1]
        return x[:a].reshape(_N, 3), x[a:b].reshape(N_UAV, 4), x[b:].reshape(n_ctrl, N_UGV, 4 + width)

    commands = np.zeros((n_ctrl, N_UGV, 2))

    def rhs(t: float, x: np.ndarray, lookup: object) -> np.ndarray:
        estimates, uav, ugv = unpack(x)
        leader = problem.leader.state(t)
        # the unchecked kernels of sims.li2025_uav: the state is the engine's own float array
        estimate_rates, _ = estimator.unchecked_rate(estimates, leader[:3], leader[3:6])
        v_hat, w_hat = _derived_leader(estimate_rates[:N_UAV], estimates[:N_UAV])
        errors = _local_errors(uav[:, :2], uav[:, 3], estimates[:N_UAV], offsets)
        v, w = _formation_law(errors, v_hat, w_hat, gains.mu1, gains.mu2, gains.mu3, gains.mu4)
        v = v + uav_disturbance(t)
        pitch = gains.pitch_amplitude * math.exp(-t / gains.pitch_time)  # sims.li2025_uav.pitch_profile
        position_rate, heading_rate = _kinematics(uav[:, 3], v, w, pitch)
        out_ugv = np.empty_like(ugv)
        positions, velocities, adaptive = ugv[..., 0:2], ugv[..., 2:4], ugv[..., 4:]
        u, signals = law.command(t, positions, velocities, adaptive)
        commands[:] = u
        out_ugv[..., 0:2] = velocities
        out_ugv[..., 2:4] = ugv_acceleration(t, positions, velocities, u, saturation=problem.ugv.saturation,
                                             attack_amplitude=problem.ugv.attack_amplitude) + ugv_disturbance(t)
        rate = law.adaptation(signals, adaptive)
        rate[..., 1:] *= attack_compensated
        out_ugv[..., 4:] = rate
        # A controller whose command is no longer finite (a pair at R_in: the RPF is infinite; or an
        # overflow of cosh²) is stopped where it is, so that the other controller's run goes on;
        # on_step records when.
        failed = ~np.isfinite(out_ugv).all(axis=(1, 2))
        out_ugv[failed] = 0.0
        return np.concatenate([estimate_rates.ravel(), np.column_stack([position_rate, heading_rate]).ravel(),
                               out_ugv.ravel()])

    x0_estimates = np.zeros((_N, 3))
    x0_uav = np.column_stack([np.array(problem.uav_positions), np.array(problem.uav_headings)])
    x0_ugv = np.zeros((n_ctrl, N_UGV, 4 + width))
    x0_ugv[..., 0:2] = np.array(problem.ugv_positions)
    x0_ugv[..., 2:4] = np.array(problem.ugv_velocities)
    x0 = np.concatenate([x0_estimates.ravel(), x0_uav.ravel(), x0_ugv.ravel()])
    options = SimulationOptions(dt=dt, t_end=t_end, record_every=record_every)
    steps = options.steps
    n_records = steps // record_every + 1 + (steps % record_every != 0)
    recorded = np.zeros((n_records, n_ctrl, N_UGV, 2))
    state = {"count": 0}
    report_every = max(1, steps // 10)

    stopped_at: dict[str, float] = {}

    def on_step(t: float, x: np.ndarray) -> None:
        step = int(round(t / dt))
        for c, name in enumerate(controllers):
            if name not in stopped_at and not np.isfinite(commands[c]).all():
                stopped_at[name] = t
        if step % record_every == 0 or step == steps:
            rhs(t, x, None)  # refreshes the commands at the node
            state["count"] += 1
            recorded[state["count"] - 1] = commands
        if progress is not None and step % report_every == 0:
            progress(f"t = {t:.1f} s of {t_end:g} s ({100 * step // steps} %)")

    started = time.perf_counter()
    rhs(0.0, x0, None)
    recorded[0] = commands
    state["count"] = 1
    trajectory = simulate(rhs, x0, options=options, on_step=on_step, metadata={"design": "formation-uav-ugv"})
    wall = time.perf_counter() - started
    k = len(trajectory.t)
    parts = [unpack(row) for row in trajectory.x]
    estimates = np.array([p[0] for p in parts])
    uav = np.array([p[1] for p in parts])
    ugv = np.array([p[2] for p in parts])
    records = {name: UgvRecord(positions=ugv[:, c, :, 0:2], velocities=ugv[:, c, :, 2:4],
                               commands=recorded[:k, c], adaptive=ugv[:, c, :, 4:], stopped_at=stopped_at.get(name))
               for c, name in enumerate(controllers)}
    leader = np.moveaxis(problem.leader.state(trajectory.t), 0, -1)
    return FormationRun(t=trajectory.t, dt=dt, leader=leader, estimates=estimates, uav_positions=uav[:, :, :3],
                        uav_headings=uav[:, :, 3], ugv=records, diverged=trajectory.diverged,
                        diverged_at=trajectory.diverged_at, wall_time=wall, problem=problem, trajectory=trajectory)
