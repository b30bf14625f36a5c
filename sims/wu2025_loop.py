r"""wu2025's closed loop: four quadrotors, one law, several triggering rules in one batch.

Each batch row ("scheme") is a full copy of the followers with its own controller states and its
own held commands; the rows differ only in their :mod:`sims.wu2025_triggering` rule (self-
triggered ``stm``, event-triggered ``etm``, periodic ``ttm``). The state per row, follower and
axis is ``[L_1, L_2, λ̂_1, λ̂_2, Υ̂, ˘]``; RK4 on the shared engine at ``dt`` (§4: 1 ms) with the
commands held between executions (zero-order hold), so the vector field is smooth inside a step.

At every grid node (the engine's ``on_step``) ``ϵ*`` is computed for every row; each rule decides
which channels execute; the executed channels take ``ϵ = ϵ*``. The run records, at every
``record_every``-th node, the states, ``β_1``, ``β_2``, ``ϵ*`` and ``ϵ``, and for every channel all
its execution times, the largest gap ``|ϵ* − ϵ|`` seen just before an execution, and (self-
triggered rows) every computed interval.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from sims.engine import SimulationOptions, Trajectory, simulate
from sims.wu2025_law import ProposedLaw
from sims.wu2025_plant import AttitudePlant
from sims.wu2025_times import TimeTable, stage_times
from sims.wu2025_triggering import RelativeThreshold, SelfTriggered, TimeTriggered, TriggerRule
from stability.errors import SpecError
from stability.wu2025_problem import AttitudeProblem

__all__ = ["SchemeRun", "AttitudeRun", "simulate_attitude", "default_rules"]


def default_rules(problem: AttitudeProblem) -> dict[str, TriggerRule]:
    """``stm`` (36) with the problem's ``g, ḡ, Ϝ``; ``etm`` with ``δ = 0.1``, ``m₁ = g + ḡ``; ``ttm``.

    The event trigger's parameters are ours (ref. [44]'s are not in wu2025): its fixed part is the
    self-triggered rule's own gap budget ``g + ḡ`` of (37).
    """
    g = problem.gains
    return {"stm": SelfTriggered(g=g.g, g_bar=g.g_bar, Fv=g.Fv),
            "etm": RelativeThreshold(delta=0.1, m1=g.g + g.g_bar),
            "ttm": TimeTriggered()}


@dataclass(frozen=True)
class SchemeRun:
    """One scheme's record (arrays indexed by record, follower, axis).

    Attributes
    ----------
    name : str
    angles, rates, beta1, beta2, command, applied : ndarray (K, N, 3)
        ``L_1``, ``L_2``, ``β_1``, ``β_2``, ``ϵ*``, the held ``ϵ``.
    executions : tuple of tuple of ndarray
        ``executions[i][α]``: the execution times of channel ``(i, α)`` (``t = 0`` included).
    gaps : tuple of tuple of ndarray
        ``gaps[i][α]``: ``|ϵ*(t) − ϵ(t)|`` just before each execution after the first (the error
        the held command had accumulated; (37) claims it never exceeds ``g + ḡ`` for ``stm``).
    computed_intervals : tuple of tuple of ndarray or None
        Self-triggered rows: every interval (36) computed, before rounding up to the grid.
    upsilon, breve : ndarray (K, N, 3)
        ``Υ̂`` and ``˘``.
    """

    name: str
    angles: np.ndarray
    rates: np.ndarray
    beta1: np.ndarray
    beta2: np.ndarray
    command: np.ndarray
    applied: np.ndarray
    upsilon: np.ndarray
    breve: np.ndarray
    executions: tuple[tuple[np.ndarray, ...], ...] = field(repr=False)
    gaps: tuple[tuple[np.ndarray, ...], ...] = field(repr=False)
    computed_intervals: tuple[tuple[np.ndarray, ...], ...] | None = field(repr=False)

    @property
    def counts(self) -> np.ndarray:
        """Executions per channel, (N, 3)."""
        return np.array([[len(e) for e in row] for row in self.executions])

    @property
    def largest_gap(self) -> np.ndarray:
        """Largest gap before an execution per channel, (N, 3) (0 where there was none)."""
        return np.array([[float(v.max()) if v.size else 0.0 for v in row] for row in self.gaps])


@dataclass(frozen=True)
class AttitudeRun:
    """A closed-loop run: the times, one :class:`SchemeRun` per scheme, the engine's trajectory."""

    t: np.ndarray
    dt: float
    schemes: Mapping[str, SchemeRun]
    diverged: bool
    diverged_at: float | None
    wall_time: float
    problem: AttitudeProblem = field(repr=False)
    trajectory: Trajectory = field(repr=False)


def simulate_attitude(problem: AttitudeProblem, *, rules: Mapping[str, TriggerRule] | None = None,
                      law: Any = None, t_end: float = 20.0, dt: float = 1e-3, record_every: int = 10,
                      progress: Callable[[str], None] | None = None) -> AttitudeRun:
    """Run the closed loop of ``problem`` for every rule in ``rules`` (default :func:`default_rules`).

    Parameters
    ----------
    problem : AttitudeProblem
    rules : mapping of name to rule, optional
    law : object, optional
        The controller (default :class:`sims.wu2025_law.ProposedLaw`); any object with the same
        ``signals``/``command``/``adaptation`` methods and ``controller_size`` (and, optionally,
        ``prepare(times, batch)``: the stage times of the next block of steps, before they are asked
        for, and the leading shape ``(rows,)`` of the states).
    t_end, dt : float
        Horizon and RK4 step (the grid the executions live on).
    record_every : int
        Record every this many steps (executions are logged at every step regardless).
    progress : callable, optional
        Called with a message about every 10 % of the run.

    Examples
    --------
    >>> from stability.wu2025_problem import WU2025_PROBLEM
    >>> run = simulate_attitude(WU2025_PROBLEM, t_end=0.05, dt=1e-3, record_every=10)
    >>> sorted(run.schemes), run.schemes["ttm"].counts[0].tolist()
    (['etm', 'stm', 'ttm'], [51, 51, 51])
    """
    rules = dict(default_rules(problem) if rules is None else rules)
    if not rules:
        raise SpecError("rules", "expected at least one triggering rule, got none")
    law = ProposedLaw(problem) if law is None else law
    options = SimulationOptions(dt=dt, t_end=t_end, record_every=record_every)
    loop = _Loop(problem, rules, law, options, progress)
    started = time.perf_counter()
    loop.node(0.0, loop.x0.reshape(-1))
    trajectory = simulate(loop.rhs, loop.x0.reshape(-1), options=options, on_step=loop.node,
                          metadata={"design": "attitude-selftriggered"})
    wall = time.perf_counter() - started
    return AttitudeRun(t=trajectory.t, dt=dt, schemes=loop.schemes(trajectory), diverged=trajectory.diverged,
                       diverged_at=trajectory.diverged_at, wall_time=wall, problem=problem, trajectory=trajectory)


class _Loop:
    """One batch run's state: the held commands, the triggers, the per-step log; ``rhs`` and ``node`` for the engine.

    The state is ``(rows, N, 3, 2 + controller_size)``, or ``(*draws, rows, N, 3, …)`` with leading
    draw axes (``initial``: the draws' ``[L_1, L_2]``, (*draws, N, 3, 2); :mod:`sims._wu2025_batch`
    steps them together; every operation is elementwise over them). Per step the engine calls :meth:`node` once
    and :meth:`rhs` four times; their cost is the number of numpy calls, so everything that is
    constant over a step is computed once at the node (the saturated held command) and the node's
    law signals are reused by the first stage, which evaluates at the same ``(t, x)``. The log keeps,
    at every step, which channels executed, ``ϵ*`` and (self-triggered rows) the interval (36);
    :meth:`schemes` turns it into the per-channel records (:meth:`_allocate`, :meth:`log`,
    :meth:`log_interval` and :meth:`record_node` are what a batch of draws replaces, to keep
    summaries instead).
    """

    _BLOCK = 250  # steps whose stage times are evaluated at once (sims.wu2025_times)

    def __init__(self, problem: AttitudeProblem, rules: dict[str, TriggerRule], law: Any,
                 options: SimulationOptions, progress: Callable[[str], None] | None,
                 initial: np.ndarray | None = None) -> None:
        self.names, self.rules, self.law, self.progress = tuple(rules), rules, law, progress
        self.dt, self.steps, self.t_end = options.dt, options.steps, options.t_end
        self.record_every = options.record_every
        if initial is None:
            initial = np.stack([np.array(problem.initial_angles), np.array(problem.initial_rates)], axis=-1)
        draws = initial.shape[:-3]
        rows, n, width = len(self.names), problem.n_followers, 2 + law.controller_size
        self.shape = (*draws, rows, n, 3, width)
        self.x0 = np.zeros(self.shape)
        self.x0[..., :2] = initial[..., None, :, :, :]   # the same start in every row
        self.plant = AttitudePlant(problem.model, problem.gains.saturation)
        channels = self.shape[:-1]
        self.disturbance = TimeTable(lambda times: (self.plant.disturbance(times, channels),))
        self.prepare = getattr(law, "prepare", None)
        self.self_rows = [r for r, name in enumerate(self.names) if isinstance(rules[name], SelfTriggered)]
        self.held = np.zeros(channels)
        self.saturated = self.plant.saturate(self.held)
        self.next_time = np.zeros(channels)
        self.previous: np.ndarray | None = None
        self.node_state: tuple[float, np.ndarray, Any] | None = None   # (t, x, signals) of the last node
        self.done = -1
        self.n_records = self.steps // self.record_every + 1 + (self.steps % self.record_every != 0)
        self.count = 0
        self.report_every = max(1, self.steps // 10)
        self._allocate(channels)

    def _allocate(self, channels: tuple[int, ...]) -> None:
        """What :meth:`log`, :meth:`log_interval` and :meth:`record_node` fill: the per-step log
        (step = index) and the records every ``record_every`` steps."""
        self.fired = np.zeros((self.steps + 1, *channels), dtype=bool)
        self.commands = np.full((self.steps + 1, *channels), np.nan)
        self.intervals = np.full((self.steps + 1, len(self.self_rows), *channels[-2:]), np.nan)
        self.record = {key: np.empty((self.n_records, *channels)) for key in ("beta1", "beta2", "command", "applied")}

    def unpack(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        block = x.reshape(self.shape)
        return block[..., 0], block[..., 1], block[..., 2:]

    def _prepare(self, step: int) -> None:
        """Evaluate the time-only signals of steps ``step … step + _BLOCK − 1`` at once."""
        times = stage_times(step, min(step + self._BLOCK, self.steps), self.dt)
        self.disturbance.fill(times)
        if self.prepare is not None:
            self.prepare(times, self.shape[:-3])

    def rhs(self, t: float, x: np.ndarray, lookup: Any) -> np.ndarray:
        angles, rates, ctrl = self.unpack(x)
        node = self.node_state
        if node is not None and node[0] == t and np.count_nonzero(node[1] != x) == 0:
            signals = node[2]
        else:
            signals = self.law.signals(t, angles, rates, ctrl)
        out = np.empty(self.shape)
        out[..., 0] = rates
        out[..., 1] = self.plant.acceleration(rates, self.saturated, self.disturbance(t)[0])
        out[..., 2:] = self.law.adaptation(signals, ctrl, self.held)
        return out.reshape(-1)

    def node(self, t: float, x: np.ndarray) -> None:
        """A grid node: ``ϵ*`` for every row, each rule's executions, the held commands, the log."""
        dt, step = self.dt, int(round(t / self.dt))
        if step % self._BLOCK == 0 and step < self.steps:
            self._prepare(step)
        angles, rates, ctrl = self.unpack(x)
        signals = self.law.signals(t, angles, rates, ctrl)
        self.node_state = (t, x.copy(), signals)
        command = self.law.command(t, signals, ctrl)
        held = self.held
        fires = np.ones(held.shape, dtype=bool)
        row = lambda r: (..., r, slice(None), slice(None))  # noqa: E731  (row r of every draw)
        if step > 0:
            for r, name in enumerate(self.names):
                rule, at = self.rules[name], row(r)
                if isinstance(rule, SelfTriggered):
                    fires[at] = t >= self.next_time[at] - 1e-9 * dt
                elif not isinstance(rule, TimeTriggered):
                    fires[at] = rule.fires(command[at], held[at])
        for j, r in enumerate(self.self_rows):
            at = row(r)
            if fires[at].any():
                rate = np.zeros_like(command[at]) if self.previous is None else (command[at] - self.previous[at]) / dt
                interval = self.rules[self.names[r]].interval(command[at], rate)
                self.next_time[at] = np.where(fires[at], t + interval, self.next_time[at])
                self.log_interval(step, j, fires[at], interval)
        self.previous = command
        self.log(t, step, fires, command, held)   # before the update: the gap needs the command held until now
        np.copyto(held, command, where=fires)
        self.saturated = self.plant.saturate(held)
        self.done = step
        if step % self.record_every == 0 or step == self.steps:
            self.record_node(self.count, x, signals, command, held)
            self.count += 1
        if self.progress is not None and step > 0 and step % self.report_every == 0:
            self.progress(f"t = {t:.2f} s of {self.t_end:g} s ({100 * step // self.steps} %)")

    def log(self, t: float, step: int, fires: np.ndarray, command: np.ndarray, held: np.ndarray) -> None:
        """Keep the step's executions and ``ϵ*`` (``held``: the commands held until now, unused here)."""
        self.fired[step], self.commands[step] = fires, command

    def log_interval(self, step: int, j: int, fires: np.ndarray, interval: np.ndarray) -> None:
        """Keep the intervals (36) computed at ``step`` in the ``j``-th self-triggered row."""
        self.intervals[step, j] = interval

    def record_node(self, k: int, x: np.ndarray, signals: Any, command: np.ndarray, applied: np.ndarray) -> None:
        """Record ``k``: the node's signals and commands (the engine records the states)."""
        record = self.record
        record["beta1"][k], record["beta2"][k] = signals.beta1, signals.beta2
        record["command"][k], record["applied"][k] = command, applied

    def schemes(self, trajectory: Trajectory) -> dict[str, SchemeRun]:
        """The per-scheme records from the log and the engine's trajectory."""
        rows, n, _, width = self.shape
        block = trajectory.x.reshape(-1, rows, n, 3, width)
        fired, commands, intervals = (a[:self.done + 1] for a in (self.fired, self.commands, self.intervals))
        times = np.arange(self.done + 1) * self.dt    # step·dt, the engine's node times

        Channels = tuple[tuple[np.ndarray, ...], ...]

        def channels(r: int, values: Callable[[np.ndarray, int, int], np.ndarray]) -> Channels:
            """``values(executed, i, a)`` per follower ``i`` and axis ``a`` of row ``r``."""
            return tuple(tuple(values(fired[:, r, i, a], i, a) for a in range(3)) for i in range(n))

        out = {}
        for r, name in enumerate(self.names):
            k, j = self.count, self.self_rows.index(r) if r in self.self_rows else None
            out[name] = SchemeRun(
                name=name, angles=block[:, r, ..., 0], rates=block[:, r, ..., 1],
                beta1=self.record["beta1"][:k, r], beta2=self.record["beta2"][:k, r],
                command=self.record["command"][:k, r], applied=self.record["applied"][:k, r],
                upsilon=block[:, r, ..., -2], breve=block[:, r, ..., -1],
                executions=channels(r, lambda at, i, a: times[at]),
                # the command held before an execution is ϵ* of the one before: the gap is their difference
                gaps=channels(r, lambda at, i, a: np.abs(np.diff(commands[at, r, i, a]))),
                computed_intervals=None if j is None else channels(r, lambda at, i, a: intervals[at, j, i, a]))
        return out
