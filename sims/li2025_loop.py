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
from sims.li2025_uav import Estimator, _derived_leader, _formation_law, _frame
from sims.li2025_ugv import UgvLaw, _plant
from sims.saturation import saturate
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


class _TimeSignals:
    """The loop's functions of time alone: the leader's state, the disturbances, ``cos φ`` and ``sin φ`` of the pitch.

    Kept for the last few times: RK4's two midpoint stages share their time, and a step's last stage
    is often the next node's time (``t + dt == (k + 1) dt`` in floating point), so up to half of the
    evaluations are spared.
    """

    def __init__(self, problem: LiProblem) -> None:
        self._leader, self._gains = problem.leader, problem.uav
        self._uav = SinusoidBank(list(problem.uav_disturbance))
        self._ugv = SinusoidBank(problem.ugv_disturbance)
        self._cache: dict[float, tuple] = {}

    def __call__(self, t: float) -> tuple:
        """``(leader (8,), UAV speed disturbance (6,), UGV disturbance (3, 2), cos φ, sin φ)`` at ``t`` (read only)."""
        hit = self._cache.get(t)
        if hit is None:
            if len(self._cache) >= 4:
                self._cache.clear()
            pitch = self._gains.pitch_amplitude * math.exp(-t / self._gains.pitch_time)  # li2025_uav.pitch_profile
            arrays = (self._leader.state(t), self._uav(t), self._ugv(t))
            for array in arrays:
                array.setflags(write=False)                # shared by the evaluations at t
            hit = self._cache[t] = (*arrays, np.cos(pitch), np.sin(pitch))
        return hit


class _RightHandSide:
    """The loop's ``ẋ = f(t, x)``: the estimator, the UAVs and the UGV copies through the unchecked kernels.

    Those are the public functions' formulas in the same order, so the derivative is theirs bit for
    bit (tests/sims/test_li2025_loop.py), at about half the cost: no argument checks, the pieces the
    laws share computed once, contiguous arrays for the many small numpy calls, the functions of time
    kept per time (:class:`_TimeSignals`).

    Attributes
    ----------
    commands : (n_ctrl, 3, 2) numpy.ndarray
        The unsaturated UGV commands of the last evaluation.
    """

    def __init__(self, problem: LiProblem, controllers: Sequence[str]) -> None:
        gains = problem.uav
        self._mu = (gains.mu1, gains.mu2, gains.mu3, gains.mu4)
        self._estimator = Estimator(problem.H, np.array(problem.pinning), np.array(gains.C), np.array(gains.D),
                                    gains.m)
        # One batched call of the proposed law serves every controller: the baseline is the proposed law
        # with ϕ̂ held at 0 (its state starts at 0 and its rate is masked), which is exactly UgvLaw("baseline").
        self.law = UgvLaw(problem, variant="proposed")
        self._attack_compensated = np.array([name == "proposed" for name in controllers],
                                            dtype=float)[:, None, None]
        self._saturation, self._attack = problem.ugv.saturation, problem.ugv.attack_amplitude
        self._signals = _TimeSignals(problem)
        self._offsets = np.asfortranarray(problem.uav_offsets, dtype=float)
        self._blocks = (_N * 3, _N * 3 + N_UAV * 4, (len(controllers), N_UGV, 4 + self.law.state_size))
        self.commands = np.zeros((len(controllers), N_UGV, 2))

    def unpack(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Views of the estimates (..., 9, 3), the UAVs (..., 6, 4) and the UGV copies (..., n_ctrl, 3, 7) in ``x``."""
        a, b, ugv_shape = self._blocks
        lead = x.shape[:-1]
        return x[..., :a].reshape(lead + (_N, 3)), x[..., a:b].reshape(lead + (N_UAV, 4)), \
            x[..., b:].reshape(lead + ugv_shape)

    def __call__(self, t: float, x: np.ndarray, lookup: object = None) -> np.ndarray:
        """``ẋ`` at ``(t, x)``, a new array; the commands are left in :attr:`commands`."""
        leader, uav_push, ugv_push, cos_pitch, sin_pitch = self._signals(t)
        estimates, uav, ugv = self.unpack(x)
        out = np.empty_like(x)     # fresh: the engine keeps the four RK4 stages
        out_estimates, out_uav, out_ugv = self.unpack(out)
        estimate_rates, _ = self._estimator.unchecked_rate(estimates, leader[:3], leader[3:6])
        out_estimates[:] = estimate_rates
        # The UAV kernels work column by column (x, y, θ of all agents): column-major copies make the
        # columns contiguous, which halves the cost of each small numpy call (potrs' solution is column-major).
        uav_columns, estimate_columns = np.asfortranarray(uav), np.asfortranarray(estimates[:N_UAV])
        v_hat, w_hat = _derived_leader(estimate_rates[:N_UAV], estimate_columns)
        xe, ye, te, cos_heading, sin_heading = _frame(uav_columns[:, :2], uav_columns[:, 3], estimate_columns,
                                                      self._offsets)
        v, w = _formation_law(xe, ye, te, v_hat, w_hat, *self._mu)
        v = v + uav_push
        planar = v * cos_pitch                     # (8), as sims.li2025_uav.uav_kinematics
        out_uav[:, 0], out_uav[:, 1], out_uav[:, 2] = planar * cos_heading, planar * sin_heading, v * sin_pitch
        out_uav[:, 3] = w
        # contiguous copies of the UGV blocks, for the same reason
        positions = np.ascontiguousarray(ugv[..., 0:2])
        velocities = np.ascontiguousarray(ugv[..., 2:4])
        adaptive = np.ascontiguousarray(ugv[..., 4:])
        with np.errstate(over="ignore", invalid="ignore", divide="ignore"):  # a collision's inf/NaN: see below
            u, _, varsigma_rate, phi_rate = self.law.unchecked_step(leader, positions, velocities, adaptive)
            self.commands[:] = u
            out_ugv[..., 0:2] = velocities
            out_ugv[..., 2:4] = _plant(positions, velocities, saturate(u, self._saturation), self._attack) + ugv_push
            out_ugv[..., 4] = varsigma_rate
            out_ugv[..., 5:] = phi_rate * self._attack_compensated
        # A controller whose command is no longer finite (a pair at R_in: the RPF is infinite; or an
        # overflow of cosh²) is stopped where it is, so that the other controller's run goes on;
        # simulate_formation's on_step records when.
        if not np.isfinite(out_ugv).all():
            out_ugv[~np.isfinite(out_ugv).all(axis=(1, 2))] = 0.0
        return out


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
    rhs = _RightHandSide(problem, controllers)
    commands, width, n_ctrl = rhs.commands, rhs.law.state_size, len(controllers)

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
        # commands hold the last stage's; one reduction in the usual case that all are finite
        if not np.isfinite(commands).all():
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
    estimates, uav, ugv = rhs.unpack(np.array(trajectory.x))   # a writable copy, batched over the records
    records = {name: UgvRecord(positions=ugv[:, c, :, 0:2], velocities=ugv[:, c, :, 2:4],
                               commands=recorded[:k, c], adaptive=ugv[:, c, :, 4:], stopped_at=stopped_at.get(name))
               for c, name in enumerate(controllers)}
    leader = np.moveaxis(problem.leader.state(trajectory.t), 0, -1)
    return FormationRun(t=trajectory.t, dt=dt, leader=leader, estimates=estimates, uav_positions=uav[:, :, :3],
                        uav_headings=uav[:, :, 3], ugv=records, diverged=trajectory.diverged,
                        diverged_at=trajectory.diverged_at, wall_time=wall, problem=problem, trajectory=trajectory)
