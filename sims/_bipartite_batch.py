"""ROS2 for many kang2025 runs at once: the engine's step with a leading axis of draws.

:func:`integrate` steps ``B`` runs that differ only in their initial states (Monte Carlo draws) in one
array ``(B, dim)``: every stage evaluates :class:`sims._bipartite_loop._Loop`'s kernel once for all of
them, so numpy's per-call overhead, which is what one run of these tiny arrays costs, is paid once per
stage instead of ``B`` times. The arithmetic is the engine's ROS2 step (:func:`sims.engine.simulate`:
``W k1 = f(t, x)``, ``W k2 = f(t + dt, x + dt k1) − 2 k1``, ``x + 3/2 dt k1 + 1/2 dt k2``) on the same
kernel, and the kernel computes each run's rows apart from the others' (per-run products and inverses),
so every draw gets the numbers its own run gives, bit for bit (tests/sims/test_bipartite_batch.py).

Also as the engine: the topology is updated at each node before the node's derivative (the schedule is
time-based, so one index serves every draw), the record is on the engine's grid (every
``record_every``-th node and the last), and a draw whose state exceeds the divergence threshold or whose
derivative is not finite stops there, with its last finite state recorded; the others go on.
"""

from __future__ import annotations

import math
from collections.abc import Iterator

import numpy as np

from sims._bipartite_loop import _Loop
from sims.bipartite_switching import BipartiteScenario, _metadata
from sims.engine import SimulationOptions, Trajectory

__all__: list[str] = []

# the engine's ROS2 γ = 1 + 1/√2 (sims.engine)
_GAMMA = 1.0 + 1.0 / math.sqrt(2.0)


class _Record:
    """Each draw's samples on the engine's grid: the running draws share the sample count; a stopped
    draw keeps its own count and, when it stopped off the grid, its last time."""

    def __init__(self, initial: np.ndarray, samples: int) -> None:
        B, dim = initial.shape
        self.times = np.empty(samples)
        self.states = np.empty((B, samples, dim))
        self.times[0], self.states[:, 0] = 0.0, initial
        self.count = 1
        self.counts = np.ones(B, dtype=int)
        self.last_time: dict[int, float] = {}

    def sample(self, t: float, draws: np.ndarray, X: np.ndarray) -> None:
        self.times[self.count], self.states[draws, self.count] = t, X
        self.count += 1
        self.counts[draws] = self.count

    def stop(self, draw: int, t: float, x: np.ndarray) -> None:
        # the engine keeps the last finite state, at the time it stopped (the record shows the growth)
        if np.isfinite(x).all():
            self.states[draw, self.count] = x
            self.counts[draw] = self.count + 1
            self.last_time[draw] = t

    def times_of(self, draw: int) -> np.ndarray:
        t = self.times[:self.counts[draw]].copy()
        if draw in self.last_time:
            t[-1] = self.last_time[draw]
        return t


def integrate(scenario: BipartiteScenario, initial: np.ndarray, options: SimulationOptions) -> Iterator[Trajectory]:
    """ROS2 runs of ``scenario`` from each row of ``initial`` ``(B, dim)``: yields ``B`` engine trajectories,
    in order, once all are integrated.

    ``scenario`` gives everything but the initial states (its own are not used); ``options.method`` must
    be ``"ros2"``. A draw's trouble (blow-up, non-finite derivative) ends that draw only, as
    ``diverged=True`` with the time, like :func:`sims.engine.simulate`.
    """
    loop = _Loop(scenario)
    dt, steps, every, threshold = options.dt, options.steps, options.record_every, options.divergence_threshold
    h = _GAMMA * dt
    record = _Record(initial, steps // every + 1 + (steps % every != 0))
    B = initial.shape[0]
    diverged_at: list[float | None] = [None] * B
    done = np.zeros(B, dtype=int)
    draws = np.arange(B)  # the running draws, rows of X
    X = np.array(initial, dtype=float)
    # overflow and inf − inf are how a blow-up shows; detected below, so they must not warn (as the engine)
    with np.errstate(over="ignore", invalid="ignore"):
        pieces = loop.evaluate(X)
        K1 = loop.derivative(0.0, X, pieces)
        healthy = np.isfinite(K1).all(axis=1)
        if not healthy.all():
            for row in np.flatnonzero(~healthy):
                diverged_at[draws[row]] = 0.0
            X, K1, draws = X[healthy], K1[healthy], draws[healthy]
            pieces = loop.evaluate(X)  # the running draws' rows, as after a step
        for step in range(steps if draws.size else 0):
            t, t_new = step * dt, (step + 1) * dt
            inverse = loop.inverse(h, pieces)
            S1 = loop.solve(inverse, K1)
            stage = X + dt * S1
            S2 = loop.solve(inverse, loop.derivative(t + dt, stage, loop.evaluate(stage)) - 2.0 * S1)
            X = X + (1.5 * dt) * S1 + (0.5 * dt) * S2
            done[draws] = step + 1
            healthy = np.abs(X).max(axis=1) <= threshold  # False for NaN and inf too
            loop.on_step(t_new, None)
            pieces = loop.evaluate(X)
            K1 = loop.derivative(t_new, X, pieces)
            healthy &= np.isfinite(K1).all(axis=1)
            if not healthy.all():
                for row in np.flatnonzero(~healthy):
                    diverged_at[draws[row]] = t_new
                    record.stop(draws[row], t_new, X[row])
                X, K1, draws = X[healthy], K1[healthy], draws[healthy]
                if not draws.size:
                    break
                pieces = loop.evaluate(X)  # the running draws' rows (each computed apart: the same numbers)
            if (step + 1) % every == 0 or step + 1 == steps:
                record.sample(t_new, draws, X)
    base = {"method": options.method, "interpolation": "cubic-hermite", "dt": dt, "record_every": every,
            "tau_max": 0.0, "divergence_threshold": threshold}
    for b in range(B):  # one at a time: a Trajectory copies its arrays
        yield Trajectory(record.times_of(b), record.states[b, :record.counts[b]], diverged=diverged_at[b] is not None,
                         diverged_at=diverged_at[b], metadata={**base, "steps": int(done[b]), **_metadata(scenario)})
