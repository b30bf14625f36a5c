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
from sims.wu2025_plant import attitude_acceleration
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
        ``signals``/``command``/``adaptation`` methods and ``controller_size``.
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
    names = tuple(rules)
    rows, n, width = len(names), problem.n_followers, 2 + law.controller_size
    model, saturation = problem.model, problem.gains.saturation

    def unpack(x: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        block = x.reshape(rows, n, 3, width)
        return block[..., 0], block[..., 1], block[..., 2:]

    x0 = np.zeros((rows, n, 3, width))
    x0[..., 0] = np.array(problem.initial_angles)
    x0[..., 1] = np.array(problem.initial_rates)
    held = np.zeros((rows, n, 3))

    def rhs(t: float, x: np.ndarray, lookup: Any) -> np.ndarray:
        angles, rates, ctrl = unpack(x)
        signals = law.signals(t, angles, rates, ctrl)
        out = np.empty((rows, n, 3, width))
        out[..., 0] = rates
        out[..., 1] = attitude_acceleration(model, t, rates, held, saturation)
        out[..., 2:] = law.adaptation(signals, ctrl, held)
        return out.reshape(-1)

    steps = options.steps
    n_records = steps // record_every + 1 + (steps % record_every != 0)
    record = {key: np.empty((n_records, rows, n, 3)) for key in ("beta1", "beta2", "command", "applied")}
    executions: list[list[list[list[float]]]] = [[[[] for _ in range(3)] for _ in range(n)] for _ in names]
    intervals: list[list[list[list[float]]]] = [[[[] for _ in range(3)] for _ in range(n)] for _ in names]
    gaps: list[list[list[list[float]]]] = [[[[] for _ in range(3)] for _ in range(n)] for _ in names]
    next_time = np.zeros((rows, n, 3))
    state = {"previous": None, "count": 0}
    report_every = max(1, steps // 10)

    def node(t: float, x: np.ndarray, step: int) -> None:
        angles, rates, ctrl = unpack(x)
        signals = law.signals(t, angles, rates, ctrl)
        command = law.command(t, signals, ctrl)
        previous = state["previous"]
        rate = np.zeros_like(command) if previous is None else (command - previous) / dt
        state["previous"] = command
        for r, name in enumerate(names):
            rule = rules[name]
            if step == 0:
                fires = np.ones((n, 3), dtype=bool)
            elif isinstance(rule, SelfTriggered):
                fires = t >= next_time[r] - 1e-9 * dt
            else:
                fires = rule.fires(command[r], held[r])
            if step > 0:
                gap = np.abs(command[r] - held[r])
                for i, a in zip(*np.nonzero(fires)):
                    gaps[r][i][a].append(float(gap[i, a]))
            held[r] = np.where(fires, command[r], held[r])
            if isinstance(rule, SelfTriggered) and fires.any():
                interval = rule.interval(command[r], rate[r])
                next_time[r] = np.where(fires, t + interval, next_time[r])
                for i, a in zip(*np.nonzero(fires)):
                    intervals[r][i][a].append(float(interval[i, a]))
            for i, a in zip(*np.nonzero(fires)):
                executions[r][i][a].append(t)
        if step % record_every == 0 or step == steps:
            k = state["count"]
            record["beta1"][k], record["beta2"][k] = signals.beta1, signals.beta2
            record["command"][k], record["applied"][k] = command, held
            state["count"] = k + 1
        if progress is not None and step > 0 and step % report_every == 0:
            progress(f"t = {t:.2f} s of {options.t_end:g} s ({100 * step // steps} %)")

    started = time.perf_counter()
    node(0.0, x0.reshape(-1), 0)
    trajectory = simulate(rhs, x0.reshape(-1), options=options,
                          on_step=lambda t, x: node(t, x, int(round(t / dt))),
                          metadata={"design": "attitude-selftriggered"})
    wall = time.perf_counter() - started
    count = state["count"]
    block = trajectory.x.reshape(-1, rows, n, 3, width)
    schemes = {}
    for r, name in enumerate(names):
        computed = isinstance(rules[name], SelfTriggered)
        schemes[name] = SchemeRun(
            name=name, angles=block[:, r, ..., 0], rates=block[:, r, ..., 1],
            beta1=record["beta1"][:count, r], beta2=record["beta2"][:count, r],
            command=record["command"][:count, r], applied=record["applied"][:count, r],
            upsilon=block[:, r, ..., -2], breve=block[:, r, ..., -1],
            executions=tuple(tuple(np.array(e) for e in row) for row in executions[r]),
            gaps=tuple(tuple(np.array(v) for v in row) for row in gaps[r]),
            computed_intervals=tuple(tuple(np.array(v) for v in row) for row in intervals[r]) if computed else None)
    return AttitudeRun(t=trajectory.t, dt=dt, schemes=schemes, diverged=trajectory.diverged,
                       diverged_at=trajectory.diverged_at, wall_time=wall, problem=problem, trajectory=trajectory)
