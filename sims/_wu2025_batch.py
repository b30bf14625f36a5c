r"""Many draws of one wu2025 problem stepped together: :func:`sims.wu2025_certificate.simulate_certificates`.

The draws share everything but their initial state (and ``ı``, which is sized from it). Their
states are one array ``(B, rows, N, 3, width)``: the loop of :mod:`sims.wu2025_loop` (its
right-hand side, its node: the law, the plant, the trigger rules) with a leading draw axis, so a
stage is one set of numpy calls for every draw and every rule. Every operation is elementwise over
the draws (the law's sums run over followers and rules, never over draws), so each draw gets the
bits of its own run: the same ``ϵ*``, hence the same executions, step for step (the tests check it).

What changes against the single run, and why:

* the RK4 step is :func:`sims.engine.simulate`'s arithmetic on ``(B, n)``, with its divergence test
  per draw; a draw that diverges is parked (its state reset to its finite start, its results
  dropped) so it cannot spoil the others, and the caller reruns it alone for its own report;
* nothing is kept per step: the per-channel execution records become running summaries
  (:class:`sims.wu2025_metrics.ExecutionSummary`: counts, the shortest intervals, the largest gap,
  the shares), the same numbers :func:`sims.wu2025_metrics.summarise_executions` takes from them;
* the states are recorded on the single run's grid, and only what the metrics read (``L_1, L_2,
  β_1, ϵ*, ϵ``): the per-draw :class:`sims.wu2025_loop.AttitudeRun` views have empty ``beta2``,
  ``upsilon``, ``breve``, execution tuples and trajectory states.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from typing import Any

import numpy as np

from sims.engine import SimulationOptions, Trajectory
from sims.wu2025_law import ProposedLaw
from sims.wu2025_loop import AttitudeRun, SchemeRun, _Loop, default_rules
from sims.wu2025_metrics import ExecutionSummary
from stability.wu2025_problem import AttitudeProblem

__all__ = ["BatchDraw", "simulate_draws"]

#: One draw's result: its run view and its execution summaries per scheme, or None (it diverged).
BatchDraw = tuple[AttitudeRun, dict[str, ExecutionSummary]] | None

_RECORDED = ("angles", "rates", "beta1", "command", "applied")


class _BatchLoop(_Loop):
    """:class:`sims.wu2025_loop._Loop` over draws, keeping summaries (:meth:`log`) and the metrics' records."""

    def __init__(self, problems: Sequence[AttitudeProblem], options: SimulationOptions) -> None:
        problem = problems[0]
        law = ProposedLaw(problem, iota=np.stack([p.iota() for p in problems]))
        initial = np.stack([np.stack([np.array(p.initial_angles), np.array(p.initial_rates)], axis=-1)
                            for p in problems])
        g = problem.gains
        self.gap_bound, self.T = g.g + g.g_bar, g.T
        super().__init__(problem, default_rules(problem), law, options, None, initial)
        # the time tables hold every stage time of a block for every draw: fewer steps a block keep
        # them near 40 MB (a block's values do not depend on its length)
        self._BLOCK = min(self._BLOCK, max(5, 2500 // len(problems)))

    def _allocate(self, channels: tuple[int, ...]) -> None:
        # running summaries instead of the per-step log, and only the records the metrics read
        computed = (channels[0], len(self.self_rows), *channels[-2:])
        self.counts = np.zeros(channels, dtype=np.int64)
        self.last_time = np.zeros(channels)
        self.min_realised = np.full(channels, np.inf)
        self.largest_gap = np.zeros(channels)
        # gaps beyond g + ḡ and gaps, from 0 and from T
        self.beyond, self.gaps = np.zeros(channels, dtype=np.int64), np.zeros(channels, dtype=np.int64)
        self.beyond_T, self.gaps_T = np.zeros(channels, dtype=np.int64), np.zeros(channels, dtype=np.int64)
        self.min_computed = np.full(computed, np.inf)
        self.below, self.computed = np.zeros(computed, dtype=np.int64), np.zeros(computed, dtype=np.int64)
        self.records = {key: np.empty((self.n_records, *channels)) for key in _RECORDED}

    def log(self, t: float, step: int, fires: np.ndarray, command: np.ndarray, held: np.ndarray) -> None:
        # an execution after the first: its gap is ϵ* against the command held since the previous one
        # (the single run's |diff| of the logged ϵ*), its interval the time since that one
        later = fires & (self.counts > 0)
        gap = np.abs(command - held)
        np.minimum(self.min_realised, t - self.last_time, out=self.min_realised, where=later)
        np.maximum(self.largest_gap, gap, out=self.largest_gap, where=later)
        beyond = later & (gap > self.gap_bound)
        self.beyond += beyond
        self.gaps += later
        if t >= self.T:
            self.beyond_T += beyond
            self.gaps_T += later
        self.counts += fires
        np.copyto(self.last_time, t, where=fires)

    def log_interval(self, step: int, j: int, fires: np.ndarray, interval: np.ndarray) -> None:
        np.minimum(self.min_computed[:, j], interval, out=self.min_computed[:, j], where=fires)
        self.below[:, j] += fires & (interval < self.dt - 1e-12)
        self.computed[:, j] += fires

    def record_node(self, k: int, x: np.ndarray, signals: Any, command: np.ndarray, applied: np.ndarray) -> None:
        block = x.reshape(self.shape)
        for key, value in zip(_RECORDED, (block[..., 0], block[..., 1], signals.beta1, command, applied)):
            self.records[key][k] = value

    def summary(self, b: int, r: int) -> ExecutionSummary:
        """Draw ``b``'s summary of row ``r``, the numbers :func:`sims.wu2025_metrics.summarise_executions` gives."""
        realised, j = self.min_realised[b, r], self.self_rows.index(r) if r in self.self_rows else None
        computed = None if j is None else self.min_computed[b, j]
        ratio = lambda part, whole: int(part.sum()) / int(whole.sum()) if whole.sum() else None  # noqa: E731
        return ExecutionSummary(
            counts=self.counts[b, r].copy(),
            min_realised=float(realised.min()) if np.isfinite(realised).any() else None,
            min_computed=None if computed is None or not np.isfinite(computed).any() else float(computed.min()),
            below_dt_share=None if j is None else (ratio(self.below[b, j], self.computed[b, j]) or 0.0),
            largest_gap=float(self.largest_gap[b, r].max()),
            beyond_share=ratio(self.beyond[b, r], self.gaps[b, r]),
            beyond_share_after_T=ratio(self.beyond_T[b, r], self.gaps_T[b, r]))

    def draw(self, b: int, problem: AttitudeProblem, wall_time: float) -> tuple[AttitudeRun, dict[str, ExecutionSummary]]:
        """Draw ``b``'s run view (module doc: what it leaves empty) and its summaries."""
        k = self.count
        # the engine's record times: step·dt at every record_every-th step and the last
        t = np.array([min(i * self.record_every, self.steps) * self.dt for i in range(k)])
        n = self.shape[-3]
        empty = np.empty((0, n, 3))
        schemes, summaries = {}, {}
        for r, name in enumerate(self.names):
            row = {key: self.records[key][:k, b, r] for key in _RECORDED}
            schemes[name] = SchemeRun(name=name, beta2=empty, upsilon=empty, breve=empty, executions=(), gaps=(),
                                      computed_intervals=None, **row)
            summaries[name] = self.summary(b, r)
        run = AttitudeRun(t=t, dt=self.dt, schemes=schemes, diverged=False, diverged_at=None, wall_time=wall_time,
                          problem=problem, trajectory=Trajectory(t, np.empty((k, 0)),
                                                                 metadata={"design": "attitude-selftriggered"}))
        return run, summaries


def simulate_draws(problems: Sequence[AttitudeProblem], *, t_end: float, dt: float,
                   record_every: int) -> list[BatchDraw]:
    """The proposed law's ``stm``/``etm``/``ttm`` runs of every problem (one group: module doc), together.

    ``problems`` differ only in their initial state. Returns, per problem, its run view and
    execution summaries, or None when it diverged (the caller reruns it alone). ``wall_time`` is
    the batch's wall time over the number of draws.
    """
    options = SimulationOptions(dt=dt, t_end=t_end, record_every=record_every)
    loop = _BatchLoop(problems, options)
    draws = len(problems)
    started = time.perf_counter()
    parked = _integrate(loop, options, draws)
    wall = (time.perf_counter() - started) / draws
    return [None if parked[b] else loop.draw(b, problem, wall) for b, problem in enumerate(problems)]


def _integrate(loop: _BatchLoop, options: SimulationOptions, draws: int) -> np.ndarray:
    """RK4 on (draws, n) with :func:`sims.engine.simulate`'s arithmetic; returns which draws diverged.

    A diverged draw is parked at its start (finite, so its rows raise no warnings and its node does
    not take the slow path of a state outside its bounds); its results are never read.
    """
    dt, steps, threshold = options.dt, options.steps, options.divergence_threshold
    start = loop.x0.reshape(draws, -1)
    x = start.copy()
    parked = np.zeros(draws, dtype=bool)

    def derivative(t: float, state: np.ndarray) -> np.ndarray:
        return loop.rhs(t, state, None).reshape(draws, -1)

    def park(bad: np.ndarray, k1: np.ndarray | None) -> None:
        parked[bad] = True
        x[bad] = start[bad]
        if k1 is not None:
            k1[bad] = start_rate[bad]

    # as the engine: overflow and inf − inf are how a blow-up shows, detected below
    with np.errstate(over="ignore", invalid="ignore"):
        loop.node(0.0, x)
        k1 = derivative(0.0, x)
        start_rate = k1.copy()
        bad = ~np.isfinite(k1).all(axis=1)
        if bad.any():
            start_rate[bad] = 0.0
            park(bad, k1)
        for step in range(steps):
            t = step * dt
            k2 = derivative(t + 0.5 * dt, x + (0.5 * dt) * k1)
            k3 = derivative(t + 0.5 * dt, x + (0.5 * dt) * k2)
            k4 = derivative(t + dt, x + dt * k3)
            x = x + (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
            t_new = (step + 1) * dt
            bad = ~(np.abs(x).max(axis=1) <= threshold)   # the engine's test, per draw (True for NaN)
            if bad.any():
                park(bad, None)
            loop.node(t_new, x)
            k1 = derivative(t_new, x)
            bad = ~np.isfinite(k1).all(axis=1)
            if bad.any():
                park(bad, k1)
            if parked.all():
                break
    return parked
