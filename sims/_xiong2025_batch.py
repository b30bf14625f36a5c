"""Stage 1 of the xiong2025 cascade for a batch of DFTO initial estimates, in one RK4 integration (private).

A Monte Carlo draw of ``examples/campaigns/xiong2025_monte_carlo.toml`` moves only the DFTO's
initial estimates; the leader (and its command filter) is the same in every draw. Run one at a time
(:func:`sims.xiong2025_loop.simulate_observer`) a draw costs 4 right-hand sides of ~20 numpy calls
on a ``(5, 3)`` array per step, 400 000 steps for 20 s: the time is the calls' overhead, not the
arithmetic. Here the leader is integrated once (as in the single path: its right-hand side on
Python floats) and the estimates of all draws as one ``(B, N, 3)`` array, with the formulas of
:mod:`sims._xiong2025_stage1` (the single path's own, written with a leading axis).

The stepper repeats the engine's (:func:`sims.engine.simulate`) RK4 arithmetic operation for
operation (the same stage combinations, step times from the step index, the node's derivative
reused as the next step's first stage) and its stopping rule, per draw: a draw whose state leaves
``divergence_threshold`` or becomes non-finite, or whose derivative does, stops at that node
(recorded there if still finite, as the engine does) and is dropped from the batch; the others go
on. A draw's records are therefore those of the single path, to the bit on this machine (the
tests compare them).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sims._xiong2025_stage1 import dfto_rhs, leader_rhs
from sims.xiong2025_loop import ConsensusSetting, ObserverRun, observer_options, observer_run
from stability.errors import DimensionError, SpecError

__all__ = ["ObserverBatch", "simulate_observers"]


@dataclass(frozen=True, eq=False)
class ObserverBatch:
    """The records of :func:`simulate_observers`; :meth:`run` gives draw ``b``'s :class:`ObserverRun`.

    Attributes
    ----------
    setting : ConsensusSetting
    dt : float
    steps : ndarray of int, shape (K,)
        The step index of each record (the shared grid).
    leader : ndarray, shape (K, 4)
        ``(x_0, r)`` at the records (up to the leader's divergence, if any).
    xhat : ndarray, shape (K, B, N, 3)
        The estimates; draw ``b``'s rows beyond ``recorded[b]`` are unset.
    recorded : ndarray of int, shape (B,)
        Number of grid records of each draw.
    diverged_step : tuple of (int or None)
        The node at which each draw stopped.
    last : tuple of (ndarray (4 + 3N,) or None)
        A stopped draw's finite state at that node (the engine's last record), else ``None``.
    """

    setting: ConsensusSetting
    dt: float
    steps: np.ndarray
    leader: np.ndarray
    xhat: np.ndarray
    recorded: np.ndarray
    diverged_step: tuple[int | None, ...]
    last: tuple[np.ndarray | None, ...]

    def run(self, b: int) -> ObserverRun:
        """Draw ``b`` as :func:`sims.xiong2025_loop.simulate_observer` would return it."""
        count = int(self.recorded[b])
        y = np.concatenate([self.leader[:count], self.xhat[:count, b].reshape(count, -1)], axis=1)
        t = self.steps[:count] * self.dt
        step = self.diverged_step[b]
        if self.last[b] is not None:
            t, y = np.append(t, step * self.dt), np.vstack([y, self.last[b]])
        return observer_run(self.setting, t, y, self.dt, None if step is None else step * self.dt)


def simulate_observers(setting: ConsensusSetting, xhat_initial: np.ndarray, *, dt: float, t_end: float,
                       record_dt: float | None = None) -> ObserverBatch:
    """:func:`sims.xiong2025_loop.simulate_observer` of ``setting`` for each of the ``B`` initial estimates.

    Parameters
    ----------
    setting : ConsensusSetting
        Everything but the DFTO's initial estimates (its own are ignored).
    xhat_initial : array_like, shape (B, N, 3)
        Finite initial estimates, one ``(N, 3)`` block per draw.
    dt, t_end, record_dt : float
        As in :func:`sims.xiong2025_loop.simulate_observer`.

    Returns
    -------
    ObserverBatch

    Raises
    ------
    DimensionError
        ``xhat_initial`` of another shape, or not finite.
    SpecError
        A grid :func:`sims.xiong2025_loop.simulate_observer` refuses.
    """
    if not isinstance(setting, ConsensusSetting):
        raise SpecError("setting", f"expected a ConsensusSetting, got {type(setting).__name__}")
    n = setting.n_followers
    start = np.array(xhat_initial, dtype=float)
    if start.ndim != 3 or start.shape[1:] != (n, 3) or not np.isfinite(start).all():
        raise DimensionError("xhat_initial", f"expected finite values of shape (B, {n}, 3), got {start.shape}")
    options = observer_options(setting, dt=dt, t_end=t_end, record_dt=record_dt)
    leader_f, dfto_f = leader_rhs(setting), dfto_rhs(setting)

    def derivative(t: float, lead: np.ndarray, xhat: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        # stage1_rhs's evaluation, its leader once for all draws
        return np.array(leader_f(t, float(lead[0]), float(lead[1]), float(lead[2]), float(lead[3]))), \
            dfto_f(xhat, lead[:3])

    dt, steps, every, threshold = options.dt, options.steps, options.record_every, options.divergence_threshold
    n_draws = start.shape[0]
    record_steps = np.array(sorted({0, steps, *range(every, steps + 1, every)}))
    leader = np.empty((record_steps.size, 4))
    records = np.empty((record_steps.size, n_draws, n, 3))
    recorded = np.zeros(n_draws, dtype=int)
    diverged: list[int | None] = [None] * n_draws
    last: list[np.ndarray | None] = [None] * n_draws

    lead, x = np.zeros(4), start  # the leader starts at rest (ConsensusSetting.initial_state), r(0) = 0
    alive = np.arange(n_draws)  # the draws still running, in the rows of x
    leader[0], records[0], recorded[:], count = lead, x, 1, 1

    def stop(bad: np.ndarray, step: int) -> None:
        # the engine's stop: the node's time, and the state if still finite; then drop the draws
        nonlocal x, k1x, alive
        for row in np.flatnonzero(bad):
            b = int(alive[row])
            diverged[b] = step
            if step > 0 and np.isfinite(lead).all() and np.isfinite(x[row]).all():
                last[b] = np.concatenate([lead, x[row].ravel()])
        keep = ~bad
        x, k1x, alive = x[keep], k1x[keep], alive[keep]

    # overflow and inf − inf are how a blow-up shows; detected below, so they must not warn (as the engine)
    with np.errstate(over="ignore", invalid="ignore"):
        k1l, k1x = derivative(0.0, lead, x)
        bad = ~(np.isfinite(k1l).all() & np.isfinite(k1x).all(axis=(1, 2)))
        if bad.any():
            stop(bad, 0)
        for step in range(steps):
            if alive.size == 0:
                break
            t = step * dt  # from the index, so times do not drift (the engine's)
            k2l, k2x = derivative(t + 0.5 * dt, lead + (0.5 * dt) * k1l, x + (0.5 * dt) * k1x)
            k3l, k3x = derivative(t + 0.5 * dt, lead + (0.5 * dt) * k2l, x + (0.5 * dt) * k2x)
            k4l, k4x = derivative(t + dt, lead + dt * k3l, x + dt * k3x)
            lead = lead + (dt / 6.0) * (k1l + 2.0 * k2l + 2.0 * k3l + k4l)
            x = x + (dt / 6.0) * (k1x + 2.0 * k2x + 2.0 * k3x + k4x)
            done = step + 1
            k1l, k1x = derivative(done * dt, lead, x)  # the node's derivative, the next step's first stage
            # the engine's test on the whole state (leader, filter and one draw's estimates) and on its
            # derivative; per draw only when the test on all draws together fails (it rarely does)
            if not (np.abs(lead).max() <= threshold and np.abs(x).max() <= threshold
                    and np.isfinite(k1l).all() and np.isfinite(k1x).all()):
                healthy = (np.abs(lead).max() <= threshold) & (np.abs(x).max(axis=(1, 2)) <= threshold) \
                    & np.isfinite(k1l).all() & np.isfinite(k1x).all(axis=(1, 2))
                stop(~healthy, done)
            if done % every == 0 or done == steps:
                leader[count], records[count, alive] = lead, x
                recorded[alive] = count + 1
                count += 1
    return ObserverBatch(setting, dt, record_steps, leader, records, recorded, tuple(diverged), tuple(last))
