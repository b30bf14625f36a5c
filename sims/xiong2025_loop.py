r"""The xiong2025 closed loop: leader, DFTO, followers, FTDO and controller, integrated as a cascade.

The leader (with its command filter in scenario 2) and the DFTO (4) do not depend on the followers,
so the loop is a cascade of two runs on the shared engine (:mod:`sims.engine`, RK4):

1. :func:`simulate_observer` — the leader, its law (:func:`sims.xiong2025_plant.leader_input`) and
   every follower's DFTO, at a fine step ``dt_observer``: the DFTO's sign terms (``c_n`` of the
   last channel, ``γ_k S_k``) chatter at a level proportional to the step, and with gains that
   satisfy Theorem 1 (``γ_3 ≈ 1.6e3``) RK4 is stable only below about ``7e-5`` s;
2. :func:`simulate_followers` — the followers, their FTDOs (7)–(8), command filters and the law
   (13)–(27) for several compensations at once (one copy of the followers per controller), at
   ``dt`` (a multiple of ``2·dt_observer``).  Follower ``i`` tracks ``x_1d = x̂^i_01`` with
   ``ẋ_1d = x̂^i_02``: its DFTO's estimates of the leader's output and of its derivative.

Reading ``ẋ_1d = x̂^i_02`` (the paper only says "``ẋ_i1d`` is the derivative of ``x_i1d``"): the
exact derivative of ``x̂^i_01`` contains the DFTO's sign and ``sig^{1−1/μ}`` corrections, which are
unbounded in rate and discontinuous; ``x̂^i_02`` equals ``ẋ_01`` once the DFTO has converged, which
is all Theorem 3 uses (its analysis starts at ``T_o``).

:func:`simulate_consensus` runs both stages.  The results are :class:`ObserverRun` and
:class:`ConsensusRun`; the derived signals (``u``, ``e``, ``ξ``, ``d̂``) are recomputed from the
recorded states with the same functions the right-hand side uses.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from sims import xiong2025_plant as plant
from sims._xiong2025_stage1 import stage1_rhs
from sims.engine import SimulationOptions, Trajectory, simulate
from sims.xiong2025_controller import Compensation, ControllerGains, control, initial_filter_state
from sims.xiong2025_observers import DFTO, FTDO, DFTOGains, ftdo_initial
from stability._checks import finite_number
from stability.errors import DimensionError, SpecError
from stability.xiong2025_example import XIONG2025_PARAMETERS, Xiong2025Parameters

__all__ = ["ConsensusSetting", "ObserverRun", "ConsensusRun", "simulate_observer", "simulate_followers",
           "simulate_consensus", "COMPENSATIONS", "observer_options", "observer_run"]

#: The four controllers of §4, in the order of the metrics: ASDE, ACDN, CDN, NBCDC.
COMPENSATIONS = (Compensation.ASDE, Compensation.ACDN, Compensation.CDN, Compensation.NBCDC)

Progress = Callable[[str], None]


def _readonly(array: np.ndarray) -> np.ndarray:
    array = np.array(array, dtype=float)
    array.setflags(write=False)
    return array


@dataclass(frozen=True, eq=False, kw_only=True)
class ConsensusSetting:
    """One §4 setting: the gains, the scenario, the initial condition, the plant and the graph.

    Parameters
    ----------
    params : Xiong2025Parameters
        DFTO, FTDO and controller gains (default Remark 8).
    scenario : {1, 2}
        1: ``x_01d = 2 sin 2.25t``; 2: a step of 1.3 at 3.5 s through ``1/(0.1s + 1)``.
    initial : {"a", "b"}
        §4's initial conditions (:func:`sims.xiong2025_plant.initial_conditions`).
    arm : ArmParameters
    adjacency : array_like, shape (N, N), optional
        Default: Fig. 1 (:func:`sims.xiong2025_plant.graph`).
    pinning : array_like, shape (N,), optional
    scales : sequence of float, length N
        ``s_i`` (default 0.1 … 0.5).
    gamma_sum : {"network", "local"}
        The DFTO's ``S_k`` (:class:`sims.xiong2025_observers.DFTO`).
    signs : {"antisymmetric", "as_printed"}
        Reading of the initial conditions.
    x_initial, xhat_initial : array_like, shape (N, 3), optional
        Override (a)/(b) (needed when ``N ≠ 5``).

    Examples
    --------
    >>> s = ConsensusSetting(scenario=2, initial="b")
    >>> s.n_followers, s.initial_state()[1][:, 0].tolist()
    (5, [-30.0, -20.0, 0.0, 20.0, 30.0])
    >>> ConsensusSetting(scales=(0.1, 0.2))
    Traceback (most recent call last):
    ...
    stability.errors.DimensionError: scales: expected 5 entries (one per follower), got 2
    """

    params: Xiong2025Parameters = XIONG2025_PARAMETERS
    scenario: int = 1
    initial: str = "a"
    arm: plant.ArmParameters = field(default_factory=plant.ArmParameters)
    adjacency: np.ndarray | None = None
    pinning: np.ndarray | None = None
    scales: tuple[float, ...] = plant.FOLLOWER_SCALES
    gamma_sum: str = "network"
    signs: str = "antisymmetric"
    x_initial: np.ndarray | None = None
    xhat_initial: np.ndarray | None = None

    def __post_init__(self) -> None:
        if not isinstance(self.params, Xiong2025Parameters):
            raise SpecError("params", f"expected Xiong2025Parameters, got {type(self.params).__name__}")
        if self.params.n != 3:
            raise DimensionError("params", f"expected n = 3 channels (the arm's order), got {self.params.n}")
        if self.scenario not in (1, 2):
            raise SpecError("scenario", f"expected 1 or 2, got {self.scenario!r}")
        if self.initial not in ("a", "b"):
            raise SpecError("initial", f"expected 'a' or 'b', got {self.initial!r}")
        if not isinstance(self.arm, plant.ArmParameters):
            raise SpecError("arm", f"expected ArmParameters, got {type(self.arm).__name__}")
        default_a, default_b = plant.graph()
        adjacency = default_a if self.adjacency is None else self.adjacency
        pinning = default_b if self.pinning is None else self.pinning
        observer = DFTO(adjacency, pinning, self.dfto_gains, self.gamma_sum)  # validates the graph
        object.__setattr__(self, "adjacency", observer.adjacency)
        object.__setattr__(self, "pinning", observer.pinning)
        n_followers = observer.adjacency.shape[0]
        scales = tuple(finite_number(s, f"scales[{i}]") for i, s in enumerate(self.scales))
        if len(scales) != n_followers:
            raise DimensionError("scales", f"expected {n_followers} entries (one per follower), got {len(scales)}")
        object.__setattr__(self, "scales", scales)
        for name in ("x_initial", "xhat_initial"):
            value = getattr(self, name)
            if value is None:
                if n_followers != 5:
                    raise SpecError(name, f"§4's initial conditions are for 5 followers; give {name} for "
                                          f"{n_followers}")
                continue
            array = np.array(value, dtype=float)
            if array.shape != (n_followers, 3) or not np.isfinite(array).all():
                raise DimensionError(name, f"expected finite values of shape ({n_followers}, 3), got {array.shape}")
            object.__setattr__(self, name, _readonly(array))
        plant.initial_conditions(self.initial, signs=self.signs)  # validates signs

    @property
    def n_followers(self) -> int:
        """``N``."""
        return self.adjacency.shape[0]

    @property
    def dfto_gains(self) -> DFTOGains:
        """The DFTO gains of :attr:`params`."""
        p = self.params
        return DFTOGains(alpha=p.alpha, beta=p.beta, gamma=p.gamma, c=p.c_n, mu=p.mu)

    @property
    def controller_gains(self) -> ControllerGains:
        """The controller gains of :attr:`params`."""
        p = self.params
        return ControllerGains(K=p.K, kappa=p.kappa, tau=p.tau, mu1=p.mu1, mu2=p.mu2, lambda_=p.lambda_)

    def initial_state(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(x0 (3,), x (N, 3), xhat (N, 3))`` at ``t = 0``."""
        ic = plant.initial_conditions(self.initial, signs=self.signs) if self.n_followers == 5 else None
        x = ic.x if self.x_initial is None else self.x_initial
        xhat = ic.xhat if self.xhat_initial is None else self.xhat_initial
        return np.zeros(3), np.array(x), np.array(xhat)

    def reference(self, t: float | np.ndarray, r: float | np.ndarray) -> np.ndarray:
        """``(x_01d, ẋ_01d, ẍ_01d, x⃛_01d)`` at ``t``, shape (..., 4); ``r`` is the command filter's state
        (scenario 2)."""
        return plant.sine_reference(t) if self.scenario == 1 else plant.filtered_reference(r, t)


@dataclass(frozen=True, eq=False)
class ObserverRun:
    """Stage 1 of the cascade: the leader and the DFTO on the grid ``t`` (:func:`simulate_observer`).

    Attributes
    ----------
    t : ndarray, shape (K,)
    x0 : ndarray, shape (K, 3)
        The leader.
    r : ndarray, shape (K,)
        The command filter's state (scenario 2; zero in scenario 1).
    xhat : ndarray, shape (K, N, 3)
        Every follower's estimate of the leader's state.
    u0 : ndarray, shape (K,)
        The leader's input.
    dt : float
        The integration step.
    diverged_at : float or None
    """

    t: np.ndarray
    x0: np.ndarray
    r: np.ndarray
    xhat: np.ndarray
    u0: np.ndarray
    dt: float
    diverged_at: float | None = None

    def __post_init__(self) -> None:
        for name in ("t", "x0", "r", "xhat", "u0"):
            object.__setattr__(self, name, _readonly(getattr(self, name)))

    @property
    def estimation_error(self) -> np.ndarray:
        """``x̂^i_0 − x_0``, shape (K, N, 3)."""
        return self.xhat - self.x0[:, None, :]


def _reporter(progress: Progress | None, label: str, t_end: float) -> Callable[[float, np.ndarray], None] | None:
    # The engine's on_step hook, turned into a message at every tenth of the horizon.
    if progress is None:
        return None
    shown = [0]

    def on_step(t: float, x: np.ndarray) -> None:
        tenth = int(10 * t / t_end + 1e-9)
        if tenth > shown[0]:
            shown[0] = tenth
            progress(f"{label}: {10 * tenth} %")
    return on_step


def _steps(span: float, dt: float, what: str, span_name: str) -> int:
    # span/dt steps; the error names the step (field ``what``) and what it must divide
    steps = span / dt
    if abs(steps - round(steps)) > 1e-6 * max(1.0, steps):
        raise SpecError(what, f"expected {span_name}/{what} to be an integer, got {span:g}/{dt:g} = {steps:g}")
    return int(round(steps))


def simulate_observer(setting: ConsensusSetting, *, dt: float = 2e-5, t_end: float = 10.0,
                      record_dt: float | None = None, progress: Progress | None = None) -> ObserverRun:
    """Integrate the leader, its command filter and the DFTO by RK4 (stage 1 of the cascade).

    Parameters
    ----------
    setting : ConsensusSetting
    dt : float
        RK4 step (module doc: the sign terms need it small).
    t_end : float
        Horizon; in scenario 2 keep ``3.5/dt`` an integer (the step on the grid).
    record_dt : float, optional
        Recording interval, a multiple of ``dt`` (default ``dt``).  Stage 2 needs ``dt_loop/2``.
    progress : callable, optional
        ``progress(message)`` at the start and at every tenth of the horizon.

    Returns
    -------
    ObserverRun
    """
    options = observer_options(setting, dt=dt, t_end=t_end, record_dt=record_dt)
    x0, _, xhat = setting.initial_state()
    # composed from the validating public functions, an evaluation took 0.7 ms (sims._xiong2025_stage1)
    rhs = stage1_rhs(setting)

    if progress:
        progress(f"leader and DFTO: RK4, dt = {options.dt:g} s, t_end = {options.t_end:g} s")
    trajectory = simulate(rhs, np.concatenate([x0, [0.0], xhat.ravel()]), options=options,
                          on_step=_reporter(progress, "leader and DFTO", options.t_end))
    return observer_run(setting, trajectory.t, trajectory.x, options.dt, trajectory.diverged_at)


def observer_options(setting: ConsensusSetting, *, dt: float, t_end: float,
                     record_dt: float | None = None) -> SimulationOptions:
    """The engine's options of :func:`simulate_observer` (and of its batched form,
    :mod:`sims._xiong2025_batch`), its arguments validated.

    Raises
    ------
    SpecError
        ``record_dt`` not a multiple of ``dt``, ``t_end`` not one of ``record_dt``, or (scenario 2)
        the step time 3.5 s off the grid.
    """
    dt = finite_number(dt, "dt", low=0.0)
    t_end = finite_number(t_end, "t_end", low=0.0)
    record_dt = dt if record_dt is None else finite_number(record_dt, "record_dt", low=0.0)
    every = _steps(record_dt, dt, "dt", "record_dt")
    _steps(t_end, record_dt, "record_dt", "t_end")
    if setting.scenario == 2:
        _steps(3.5, dt, "dt", "the step time 3.5")
    return SimulationOptions(dt=dt, t_end=t_end, record_every=every)


def observer_run(setting: ConsensusSetting, t: np.ndarray, y: np.ndarray, dt: float,
                 diverged_at: float | None) -> ObserverRun:
    """The :class:`ObserverRun` of stage-1 records ``y = (x_0, r, x̂)`` (one row per time of ``t``)."""
    r = y[:, 3]
    u0 = plant.leader_input(y[:, :3], setting.reference(t, r), setting.arm)
    return ObserverRun(t, y[:, :3], r, y[:, 4:].reshape(-1, setting.n_followers, 3), u0, dt, diverged_at)


@dataclass(frozen=True, eq=False)
class ConsensusRun:
    """Stage 2 of the cascade: followers, FTDOs, filters and control for each compensation.

    Arrays have a leading time axis ``K`` (the recording grid) and a controller axis ``C`` in the
    order of :attr:`compensations`.

    Attributes
    ----------
    setting : ConsensusSetting
    compensations : tuple of Compensation
    observer : ObserverRun
        Stage 1, recorded on the stage-2 grid (``observer.t == t``).
    t : ndarray, shape (K,)
    x : ndarray, shape (K, C, N, 3)
    z : ndarray, shape (K, C, N, 3, l)
        FTDO states; ``z[..., 1]`` is ``d̂``.
    xc : ndarray, shape (K, C, N, 2)
        Command-filter states.
    u, e, xi, dhat : ndarray
        ``u`` (K, C, N), ``e`` (K, C, N, 3), ``ξ`` (K, C, N, 2), ``d̂`` (K, C, N, 3).
    d : ndarray, shape (K, N, 3)
        The disturbances.
    dt : float
    diverged_at : float or None
        First time a run left the finite range (all controllers stop together).
    trajectory : Trajectory or None
        The engine's record of stage 2 (for :func:`sims.record.write_run`).
    """

    setting: ConsensusSetting
    compensations: tuple[Compensation, ...]
    observer: ObserverRun
    t: np.ndarray
    x: np.ndarray
    z: np.ndarray
    xc: np.ndarray
    u: np.ndarray
    e: np.ndarray
    xi: np.ndarray
    dhat: np.ndarray
    d: np.ndarray
    dt: float
    diverged_at: float | None = None
    trajectory: Trajectory | None = None

    def __post_init__(self) -> None:
        for name in ("t", "x", "z", "xc", "u", "e", "xi", "dhat", "d"):
            object.__setattr__(self, name, _readonly(getattr(self, name)))

    @property
    def tracking_error(self) -> np.ndarray:
        """``x_i1 − x_01`` (the leader's output, not the DFTO's estimate), shape (K, C, N)."""
        return self.x[..., 0] - self.observer.x0[:, None, None, 0]

    def controller(self, compensation: Compensation | str) -> int:
        """Index of ``compensation`` (or its value, e.g. ``"asde"``) on the controller axis."""
        for k, c in enumerate(self.compensations):
            if c is compensation or c.value == compensation:
                return k
        raise SpecError("compensation", f"expected one of {[c.value for c in self.compensations]}, "
                                        f"got {compensation!r}")


def _compensations(compensations: Sequence[Compensation]) -> tuple[Compensation, ...]:
    out = tuple(compensations)
    if not out or not all(isinstance(c, Compensation) for c in out) or len(set(out)) != len(out):
        raise SpecError("compensations", f"expected distinct Compensation members, got {compensations!r}")
    return out


def _derived(setting: ConsensusSetting, compensations: tuple[Compensation, ...], x: np.ndarray, z: np.ndarray,
             xc: np.ndarray, xhat: np.ndarray) -> tuple[np.ndarray, ...]:
    """``(u, e, ξ, d̂)`` for states with leading axes ``(..., C, N)``; one control call for all rows."""
    shape = x.shape[:-1]
    n_rows = int(np.prod(shape))
    rows = lambda a: a.reshape(n_rows, *a.shape[len(shape):])  # noqa: E731
    scales = np.broadcast_to(np.array(setting.scales), shape)
    estimate = np.broadcast_to(xhat[..., None, :, :], shape + (3,))
    per_row = tuple(compensations[k] for k in np.broadcast_to(np.arange(len(compensations))[:, None], shape).ravel())
    dhat = z[..., 1]
    out = control(rows(x), rows(xc), rows(estimate[..., 0]), rows(estimate[..., 1]), rows(dhat),
                  plant.drift(rows(x), setting.arm, scales.ravel()),
                  np.broadcast_to(plant.input_gains(setting.arm), (n_rows, 3)), setting.controller_gains, per_row)
    return out.u.reshape(shape), out.e.reshape(shape + (3,)), out.xi.reshape(shape + (2,)), dhat


def simulate_followers(setting: ConsensusSetting, observer: ObserverRun,
                       compensations: Sequence[Compensation] = COMPENSATIONS, *, dt: float = 2.5e-4,
                       t_end: float | None = None, record_dt: float = 0.01,
                       progress: Progress | None = None) -> ConsensusRun:
    """Integrate the followers for each compensation by RK4 (stage 2), driven by ``observer``.

    Parameters
    ----------
    setting : ConsensusSetting
        The setting ``observer`` was run with.
    observer : ObserverRun
        Recorded every ``dt/2`` (RK4's stages read the DFTO at ``t``, ``t + dt/2``, ``t + dt``).
    compensations : sequence of Compensation
    dt : float
    t_end : float, optional
        Default: the observer's horizon.
    record_dt : float
        Recording interval (a multiple of ``dt``).
    progress : callable, optional

    Raises
    ------
    SpecError
        ``observer`` not on the grid ``dt/2``, or shorter than ``t_end``.
    """
    compensations = _compensations(compensations)
    dt = finite_number(dt, "dt", low=0.0)
    half = observer.t[1] - observer.t[0] if len(observer.t) > 1 else math.nan
    if not math.isclose(half, dt / 2, rel_tol=1e-9):
        raise SpecError("observer", f"expected an observer recorded every dt/2 = {dt / 2:g} s, got {half:g} s")
    t_end = float(observer.t[-1]) if t_end is None else finite_number(t_end, "t_end", low=0.0)
    if t_end > observer.t[-1] + 1e-9 or observer.diverged_at is not None:
        raise SpecError("observer", f"expected a finite observer run up to t_end = {t_end:g} s, "
                                    f"it ends at {observer.t[-1]:g} s (diverged at {observer.diverged_at})")
    every = _steps(record_dt, dt, "dt", "record_dt")
    _steps(t_end, record_dt, "record_dt", "t_end")
    arm, n, n_c, order = setting.arm, setting.n_followers, len(compensations), setting.params.l
    ftdo = FTDO(setting.params.k, setting.params.rho, setting.params.varrho)
    scales = np.tile(np.array(setting.scales), n_c)
    gains = setting.controller_gains
    per_row = tuple(c for c in compensations for _ in range(n))
    g = np.broadcast_to(plant.input_gains(arm), (n_c * n, 3))
    sizes = (n_c * n * 3, n_c * n * 3 * order)

    def split(y: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        return (y[:sizes[0]].reshape(n_c * n, 3), y[sizes[0]:sizes[0] + sizes[1]].reshape(n_c * n, 3, order),
                y[sizes[0] + sizes[1]:].reshape(n_c * n, 2))

    def rhs(t: float, y: np.ndarray, lookup: object) -> np.ndarray:
        x, z, xc = split(y)
        estimate = observer.xhat[int(round(t / half))]
        out = control(x, xc, np.tile(estimate[:, 0], n_c), np.tile(estimate[:, 1], n_c), z[..., 1],
                      plant.drift(x, arm, scales), g, gains, per_row)
        d = plant.disturbance(t, n_c * n)  # the same disturbance on every controller's copy
        nominal = plant.follower_model(x, out.u, scales, arm)  # known to the FTDO; the plant adds d
        x_dot = nominal + d
        z_dot = ftdo.rhs(z, x, nominal)
        return np.concatenate([x_dot.ravel(), z_dot.ravel(), out.xc_dot.ravel()])

    _, x_start, xhat_start = setting.initial_state()
    x_start = np.tile(x_start, (n_c, 1))
    z_start = ftdo_initial(x_start, order)
    xc_start = initial_filter_state(x_start, np.tile(xhat_start[:, 0], n_c), np.tile(xhat_start[:, 1], n_c),
                                    z_start[..., 1], plant.drift(x_start, arm, scales), g, gains, per_row)
    if progress:
        progress(f"followers, FTDO and {n_c} controllers ({', '.join(c.value for c in compensations)}): "
                 f"RK4, dt = {dt:g} s, t_end = {t_end:g} s")
    trajectory = simulate(rhs, np.concatenate([x_start.ravel(), z_start.ravel(), xc_start.ravel()]),
                          options=SimulationOptions(dt=dt, t_end=t_end, record_every=every),
                          on_step=_reporter(progress, "followers", t_end))
    k_count = len(trajectory.t)
    x = trajectory.x[:, :sizes[0]].reshape(k_count, n_c, n, 3)
    z = trajectory.x[:, sizes[0]:sizes[0] + sizes[1]].reshape(k_count, n_c, n, 3, order)
    xc = trajectory.x[:, sizes[0] + sizes[1]:].reshape(k_count, n_c, n, 2)
    index = np.rint(trajectory.t / half).astype(int)
    sampled = ObserverRun(observer.t[index], observer.x0[index], observer.r[index], observer.xhat[index],
                          observer.u0[index], observer.dt)
    u, e, xi, dhat = _derived(setting, compensations, x, z, xc, sampled.xhat)
    d = np.array([plant.disturbance(t, n) for t in trajectory.t]).reshape(k_count, n, 3)
    return ConsensusRun(setting, compensations, sampled, trajectory.t, x, z, xc, u, e, xi, dhat, d, dt,
                        trajectory.diverged_at, trajectory)


def simulate_consensus(setting: ConsensusSetting, compensations: Sequence[Compensation] = COMPENSATIONS, *,
                       dt: float = 2.5e-4, dt_observer: float = 2.5e-5, t_end: float = 10.0,
                       record_dt: float = 0.01, progress: Progress | None = None) -> ConsensusRun:
    """Both stages of the cascade (module doc): the DFTO at ``dt_observer``, the followers at ``dt``.

    ``dt`` must be an even multiple of ``dt_observer``.

    Examples
    --------
    A short run of the two controllers at the ends of Remark 4's family:

    >>> run = simulate_consensus(ConsensusSetting(), (Compensation.ASDE, Compensation.NBCDC), dt=1e-3,
    ...                          dt_observer=1e-4, t_end=0.2, record_dt=0.1)
    >>> run.x.shape, run.t.tolist(), run.diverged_at is None
    ((3, 2, 5, 3), [0.0, 0.1, 0.2], True)
    """
    dt = finite_number(dt, "dt", low=0.0)
    dt_observer = finite_number(dt_observer, "dt_observer", low=0.0)
    _steps(dt / 2, dt_observer, "dt_observer", "dt/2")
    observer = simulate_observer(setting, dt=dt_observer, t_end=t_end, record_dt=dt / 2, progress=progress)
    return simulate_followers(setting, observer, compensations, dt=dt, t_end=t_end, record_dt=record_dt,
                              progress=progress)
