r"""The baseline wu2025 compares against: a BLF-based fuzzy adaptive event-triggered controller (FAETC).

wu2025 §4 compares its scheme with "the BLF-based fuzzy adaptive event-triggered control (FAETC)
scheme [44]", whose text we do not have. This module is our documented variant of it
(docs/reconstruction/wu2025_faetc.md, with the Lyapunov derivation of every sign): classic
barrier-Lyapunov backstepping, asymptotic (no fixed-time powers), in the ORIGINAL coordinates (no
shifting function, no transformation). For follower ``i`` and axis ``α`` (leading axes: any batch,
then followers, then axes; ``k_i = Σ_s|a_is| + |ı_i|``):

* consensus error ``z_1 = k_i L_i1 − Σ_s a_is L_s1 − ı_i y_0`` (wu2025's ``β_1`` on the raw angles),
  known rate ``ż_1 = k_i L_i2 − Σ_s a_is L_s2 − ı_i ẏ_0``;
* log barrier ``V_1 = ½ log(k_b²/(k_b² − z_1²))`` with a constant ``k_b`` per follower and axis,
  ``k_b = max(kb_min, kb_margin |z_1(0)|)``: a BLF must start inside, ``|z_1(0)| < k_b``;
* virtual control ``α_1 = (−c_1 z_1 + Σ_s a_is L_s2 + ı_i ẏ_0)/k_i``, so ``ż_1 = −c_1 z_1 + k_i z_2``;
* ``z_2 = L_i2 − α_1``; of ``α̇_1`` the part ``(−c_1 ż_1 + ı_i ÿ_0)/k_i`` is known and is cancelled,
  the rest (the neighbours' accelerations) joins ``F + W`` in the lumped unknown that an IT2 fuzzy
  system ``λ̂ᵀμ(L_i2)`` (the problem's memberships, inputs the three rates of follower ``i``)
  estimates, with ``λ̂̇ = Λ(z_2 μ − d λ̂)``;
* stabilising function ``ω = −c_2 z_2 − k_i z_1/(k_b² − z_1²) − λ̂ᵀμ + (−c_1 ż_1 + ı_i ÿ_0)/k_i``;
* relative-threshold event-triggered command (Xing et al., IEEE TAC 2017):
  ``ϵ* = −(1 + δ)(ω tanh(z_2 ω/h) + m̄ tanh(z_2 m̄/h))``, ``m̄ > m_1/(1 − δ)``, executed by
  :class:`sims.wu2025_triggering.RelativeThreshold` ``(δ, m_1)`` (:attr:`FaetcLaw.rule`).

What it does not have, by design (the contrast with wu2025): the barrier bounds the consensus
ERROR, not the states, and it cannot start with the error outside ``k_b`` (no deferral: ``k_b`` is
sized from the initial error instead); there is no saturation compensation (the plant saturates,
:mod:`sims.wu2025_plant`; the design assumes it does not) and no robust term for the disturbance,
which the ``c_2 z_2`` term dominates through Young's inequality (hence ``c_2 > ½``).

The controller state per follower and axis is ``[λ̂ (2M), ∫|z_1|dt, ∫z_1²dt]``: the last two (what
:mod:`sims.wu2025_loop` records as ``upsilon``, ``breve``) are bookkeeping, never fed back: the
channel's running IAE and ISE, integrated by RK4 with the loop.
"""

from __future__ import annotations

from dataclasses import dataclass
from types import SimpleNamespace

import numpy as np

from sims.it2_fuzzy import IT2FuzzySystem
from sims.wu2025_plant import leader_signals
from sims.wu2025_times import BatchedTimeTable, spread
from sims.wu2025_triggering import RelativeThreshold
from stability._checks import finite_number
from stability.errors import SpecError
from stability.wu2025_problem import AttitudeProblem

__all__ = ["FaetcGains", "FaetcLaw", "FaetcSignals", "FAETC_CONTROLLER_STATES", "relative_threshold_command"]

#: Controller states per follower and axis, after ``L_1, L_2``: ``λ̂`` (2M), then the two integrals.
FAETC_CONTROLLER_STATES = ("lambda", "iae", "ise")


@dataclass(frozen=True, kw_only=True)
class FaetcGains:
    """The FAETC's gains (module doc); the defaults mirror the proposed law's where one exists.

    Parameters
    ----------
    c1, c2 : float
        Step gains (wu2025's ``b1 = j1 = 9``); ``c2 > ½`` (Young's inequality on the residual).
    h : float
        Smoothing width of the tanh terms (wu2025's ``h2 = 3``).
    delta, m1 : float
        The event trigger's relative and fixed thresholds, ``0 < δ < 1``, ``m_1 > 0``.
    m_bar : float, optional
        ``m̄ > m_1/(1 − δ)``; default ``1.1 m_1/(1 − δ)``.
    kb_margin, kb_min : float
        ``k_b = max(kb_min, kb_margin |z_1(0)|)``, ``kb_margin > 1``, ``kb_min > 0``.

    Examples
    --------
    >>> round(FaetcGains().m_bar, 6)
    0.733333
    >>> FaetcGains(m_bar=0.5)
    Traceback (most recent call last):
    ...
    stability.errors.SpecError: m_bar: expected m_bar > m1/(1 - delta) = 0.666667 (the trigger's gap dominated), got 0.5
    """

    c1: float = 9.0
    c2: float = 9.0
    h: float = 3.0
    delta: float = 0.1
    m1: float = 0.6
    m_bar: float | None = None
    kb_margin: float = 1.5
    kb_min: float = 0.5

    def __post_init__(self) -> None:
        put = lambda name, value: object.__setattr__(self, name, value)  # noqa: E731
        for name in ("c1", "h", "m1", "kb_min"):
            put(name, finite_number(getattr(self, name), name, low=0.0))
        put("c2", finite_number(self.c2, "c2", low=0.5))
        put("delta", finite_number(self.delta, "delta", low=0.0, high=1.0))
        put("kb_margin", finite_number(self.kb_margin, "kb_margin", low=1.0))
        floor = self.m1 / (1.0 - self.delta)
        put("m_bar", 1.1 * floor if self.m_bar is None else finite_number(self.m_bar, "m_bar", low=0.0))
        if self.m_bar <= floor:
            raise SpecError("m_bar", f"expected m_bar > m1/(1 - delta) = {floor:g} (the trigger's gap dominated), "
                                     f"got {self.m_bar:g}")


def relative_threshold_command(omega: np.ndarray, beta2: np.ndarray, gains: FaetcGains) -> np.ndarray:
    """``ϵ* = −(1 + δ)(ω tanh(z_2 ω/h) + m̄ tanh(z_2 m̄/h))``, Xing et al.'s command for a relative threshold.

    Whatever ``ϵ`` the trigger holds (``|ϵ* − ϵ| < δ|ϵ| + m_1``), ``z_2 ϵ ≤ z_2 ω + 0.557 h``: the
    step-2 inequality of docs/reconstruction/wu2025_faetc.md. ``ω tanh(z_2 ω/h)`` is even in ``ω``:
    the command always opposes ``z_2``, with magnitude about ``(1 + δ)(|ω| + m̄)``.

    Examples
    --------
    >>> g = FaetcGains()
    >>> relative_threshold_command(np.array([-30.0, 30.0]), np.array([2.0, 2.0]), g).round(3).tolist()
    [-33.366, -33.366]
    """
    omega, beta2 = np.asarray(omega, dtype=float), np.asarray(beta2, dtype=float)
    return -(1.0 + gains.delta) * (omega * np.tanh(beta2 * omega / gains.h)
                                   + gains.m_bar * np.tanh(beta2 * gains.m_bar / gains.h))


@dataclass(frozen=True)
class FaetcSignals:
    """The FAETC's intermediate signals at one time, each of shape (..., N, 3) unless noted."""

    beta1: np.ndarray           #: ``z_1``, the consensus error (raw angles)
    beta2: np.ndarray           #: ``z_2 = L_2 − α_1``
    virtual: np.ndarray         #: ``α_1``
    virtual_rate: np.ndarray    #: the known part of ``α̇_1``, ``(−c_1 ż_1 + ı ÿ_0)/k``
    barrier_gap: np.ndarray     #: ``k_b² − z_1²`` (> 0 while the barrier holds)
    mu: np.ndarray              #: (..., N, 3, 2M), the same regressor for a follower's three axes


class FaetcLaw:
    """The FAETC baseline for one :class:`AttitudeProblem` (module doc).

    It has :class:`sims.wu2025_law.ProposedLaw`'s interface, so :func:`sims.wu2025_loop.simulate_attitude` runs it.

    Controller state per follower and axis: ``[λ̂ (2M), ∫|z_1|dt, ∫z_1²dt]``
    (:data:`FAETC_CONTROLLER_STATES`), ``controller_size = 2M + 2``.

    As for :class:`sims.wu2025_law.ProposedLaw`, a step's cost is its number of numpy calls: the
    leader comes from a :class:`sims.wu2025_times.BatchedTimeTable` (:meth:`prepare`), the three
    graph products are one einsum, the memberships one ``exp``; the operations are the formulas' own.

    Examples
    --------
    >>> from stability.wu2025_problem import WU2025_PROBLEM
    >>> law = FaetcLaw(WU2025_PROBLEM)
    >>> law.controller_size, law.rule
    (12, RelativeThreshold(delta=0.1, m1=0.6))
    >>> L = np.array(WU2025_PROBLEM.initial_angles), np.zeros((4, 3))
    >>> ctrl = np.zeros((4, 3, law.controller_size))
    >>> signals = law.signals(0.0, *L, ctrl)
    >>> bool(np.all(np.abs(signals.beta1) < law.kb)), law.command(0.0, signals, ctrl).shape
    (True, (4, 3))

    The barrier is sized from the initial error: ``k_b = 1.5 |z_1(0)|`` unless that is below 0.5.

    >>> law.kb[1].round(2).tolist()
    [11.7, 10.8, 8.55]
    """

    def __init__(self, problem: AttitudeProblem, *, gains: FaetcGains = FaetcGains()) -> None:
        if not isinstance(gains, FaetcGains):
            raise SpecError("gains", f"expected FaetcGains, got {type(gains).__name__}")
        self.problem = problem
        self.gains = gains
        self.lb = problem.network.L11                  # L + B = diag(k_i) − A
        self.degree = np.diag(self.lb).copy()          # k_i
        self.adjacency = np.array(problem.adjacency)
        self.pinning = np.array(problem.pinning)
        pg = problem.gains
        (low, up), (narrow, wide) = pg.membership_heights, pg.membership_widths
        self.fuzzy = IT2FuzzySystem(centres=list(pg.membership_centres), lower_height=low, upper_height=up,
                                    lower_width=narrow, upper_width=wide, n_inputs=3)
        self.basis_size = self.fuzzy.size
        self.controller_size = self.basis_size + 2
        y0 = leader_signals(problem.leader, 0.0)[0]
        self.initial_error = self._error(np.array(problem.initial_angles), y0)
        self.kb = np.maximum(gains.kb_min, gains.kb_margin * np.abs(self.initial_error))
        for array in (self.initial_error, self.kb):
            array.setflags(write=False)
        # constants of the step: (L + B) on the angles and on the rates and A on the rates in one
        # einsum, k_b², the gains as 0-d arrays (numpy multiplies by them faster than by floats)
        self._graph = np.stack([self.lb, self.lb, self.adjacency])
        self._kb2 = self.kb ** 2
        self._c = SimpleNamespace(c1=np.array(-gains.c1), minus_half=np.array(-0.5), half=np.array(0.5))
        self._layouts: dict[tuple[int, ...], SimpleNamespace] = {}
        self._times = BatchedTimeTable(self._time_block)

    @property
    def rule(self) -> RelativeThreshold:
        """The event trigger the command was designed for, ``|ϵ* − ϵ| ≥ δ|ϵ| + m_1``."""
        return RelativeThreshold(delta=self.gains.delta, m1=self.gains.m1)

    def _error(self, x: np.ndarray, leader: np.ndarray) -> np.ndarray:
        """``(L + B) x − ı leader`` per axis: ``z_1`` for angles, ``ż_1`` for rates."""
        return np.einsum("ij,...jk->...ik", self.lb, x) - self.pinning[:, None] * leader

    def _time_block(self, times: np.ndarray, batch: tuple[int, ...]) -> tuple[np.ndarray, ...]:
        """``ı y_0``, ``ı ẏ_0``, ``ı ÿ_0`` per follower, (K, *batch, N, 3) each, for times (K,)."""
        pin = self.pinning[:, None]
        return tuple(spread(pin * v[:, None, :], batch)
                     for v in np.moveaxis(leader_signals(self.problem.leader, times), -1, 1))

    def prepare(self, times: np.ndarray, batch: tuple[int, ...] = ()) -> None:
        """Evaluate the leader at ``times`` at once, for states of leading shape ``batch`` (the loop's next block)."""
        self._times.fill(times, batch)

    def _layout(self, batch: tuple[int, ...]) -> SimpleNamespace:
        """The constants of :meth:`signals` tiled to states of leading shape ``batch`` (no broadcasting in a step).

        The memberships are laid out (3 inputs, B·N, 2M): the product over the inputs is then a
        reduction over the first axis, sequential as in :meth:`sims.it2_fuzzy.IT2FuzzySystem.basis`.
        """
        layout = self._layouts.get(batch)
        if layout is None:
            entries = int(np.prod(batch, dtype=int)) * len(self.degree)
            fuzzy = self.fuzzy
            tile = lambda lower, upper: np.ascontiguousarray(np.broadcast_to(  # noqa: E731  (2M, 3) -> (3, B·N, 2M)
                np.concatenate([lower, upper]).T[:, None, :], (3, entries, self.basis_size)))
            channel = lambda v: np.ascontiguousarray(np.broadcast_to(v, (*batch, len(self.degree), 3)))  # noqa: E731
            layout = self._layouts[batch] = SimpleNamespace(
                centres=tile(fuzzy.centres, fuzzy.centres), widths=tile(fuzzy.lower_width, fuzzy.upper_width),
                heights=tile(fuzzy.lower_height, fuzzy.upper_height), k=channel(self.degree[:, None]),
                kb2=channel(self._kb2))
        return layout

    def barrier(self, beta1: np.ndarray) -> np.ndarray:
        """``V_1 = ½ log(k_b²/(k_b² − z_1²))`` (NaN where ``|z_1| ≥ k_b``: the barrier has failed)."""
        gap = self.kb ** 2 - np.asarray(beta1) ** 2
        return np.where(gap > 0, 0.5 * np.log(self.kb ** 2 / np.where(gap > 0, gap, 1.0)), np.nan)

    def signals(self, t: float, L1: np.ndarray, L2: np.ndarray, ctrl: np.ndarray) -> FaetcSignals:
        """``z_1, z_2, α_1`` and what the command needs at ``t`` (states (..., N, 3), ``ctrl`` (..., N, 3, 2M+2))."""
        c, batch = self._c, L1.shape[:-2]
        layout = self._layout(batch)
        pin_y0, pin_y0_rate, pin_y0_accel = self._times(t, batch)
        # (L + B) L_1, (L + B) L_2, A L_2: one einsum, the matrix index first so that each is contiguous
        states = np.concatenate((L1[..., None, :], L2[..., None, :], L2[..., None, :]), axis=-2)
        coupled = np.einsum("xij,...jxk->x...ik", self._graph, states)
        z1 = coupled[0] - pin_y0
        z1_rate = coupled[1] - pin_y0_rate
        virtual = (c.c1 * z1 + coupled[2] + pin_y0_rate) / layout.k
        virtual_rate = (c.c1 * z1_rate + pin_y0_accel) / layout.k
        # IT2FuzzySystem.basis(L_2), lower and upper memberships in one exp, inputs first (_layout)
        rates = L2.reshape(-1, 3).T[:, :, None].repeat(self.basis_size, axis=-1)       # (3, B·N, 2M)
        z = (rates - layout.centres) / layout.widths
        mu = c.half * np.multiply.reduce(layout.heights * np.exp(c.minus_half * z ** 2), axis=0)
        mu = mu.reshape(*L2.shape[:-1], 1, self.basis_size).repeat(3, axis=-2)
        return FaetcSignals(z1, L2 - virtual, virtual, virtual_rate, layout.kb2 - z1 * z1, mu)

    def command(self, t: float, signals: FaetcSignals, ctrl: np.ndarray) -> np.ndarray:
        """The pre-trigger command ``ϵ*`` (..., N, 3); NaN on a channel whose barrier has failed."""
        g = self.gains
        z1, z2, gap = signals.beta1, signals.beta2, signals.barrier_gap
        # Outside the barrier k z1/gap changes sign and would push the wrong way: report it, never use it.
        inside = gap > 0
        if np.count_nonzero(inside) == inside.size:
            push = self.degree[:, None] * z1 / gap
        else:
            push = np.where(inside, self.degree[:, None] * z1 / np.where(inside, gap, 1.0), np.nan)
        estimate = np.sum(ctrl[..., :self.basis_size] * signals.mu, axis=-1)
        omega = -g.c2 * z2 - push - estimate + signals.virtual_rate
        return relative_threshold_command(omega, z2, g)

    def adaptation(self, signals: FaetcSignals, ctrl: np.ndarray, applied: np.ndarray) -> np.ndarray:
        """``d ctrl/dt``: ``λ̂̇ = Λ(z_2 μ − d λ̂)`` and the two integrands.

        ``applied`` is unused: the baseline has no saturation compensator.
        """
        pg = self.problem.gains
        m = self.basis_size
        rate = np.empty_like(ctrl)
        rate[..., :m] = pg.adaptation_gain * (signals.beta2[..., None] * signals.mu - pg.d * ctrl[..., :m])
        rate[..., -2] = np.abs(signals.beta1)
        rate[..., -1] = signals.beta1 * signals.beta1
        return rate
