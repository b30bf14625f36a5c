r"""Closed loop of kang2025: neuroadaptive fixed-time bipartite containment under switching topologies.

Followers ``i = 1..N`` (kang2025 (4)) and leaders ``N+1..N+M`` ((5)) in ``n`` dimensions,

.. math::
    \dot p_i = v_i,\quad \dot v_i = g_i(p_i, v_i) + u_i, \qquad
    \dot p_{0l} = v_{0l},\quad \dot v_{0l} = u_0(t),

with the protocol of kang2025 §3 written for follower ``i`` in physical coordinates, on the topology
``σ(t)`` active at ``t`` (a signed adjacency, ``|a_ij|`` the weights, ``sgn a_ij`` the relation):

* (16)–(17) ``w_i = Σ_j |a_ij| (p_i − sgn(a_ij) p_j)``, ``s_i`` the same with velocities (leaders
  included in the sums);
* (18) ``φ_i = α w_i + β s_i``;
* (19) ``θ̂̇_i = ν δ_i(x_i, t) φ_iᵀ − ρ θ̂_i`` (leakage), ``θ̂_i ∈ R^{m×n}``, ``x_i = (p_i, v_i)``;
* (20)–(21) ``Λ_i = κ1 (w_iᵀw_i)^a + κ2 (s_iᵀs_i)^a + κ3 (w_iᵀw_i)^b + κ4 (s_iᵀs_i)^b``,
  ``Θ_i = κ5 2^a (tr θ̂_iᵀθ̂_i)^a + κ6 2^{2b−1} (tr θ̂_iᵀθ̂_i)^b`` (powers as the proof uses them:
  κ1, κ2 with ``a``, κ3, κ4 with ``b``; docs/reconstruction/kang2025.md);
* (22) with the regularisation of Remark 7:
  ``u_i = −φ_i − (Λ_i + Θ_i) φ_i / (‖φ_i‖² + e) − ϰ sign(φ_i) − θ̂_iᵀ δ_i``.

The laws and the network are :mod:`sims.bipartite_laws`'s; the right-hand side, ROS2's stiff block and
the recorded signals are evaluated by :mod:`sims._bipartite_loop`. The RBF network (15) has ``m``
Gaussian units ``δ_k = exp(−‖x_i − c_k(t)‖² / (2 W_k(t)²))``; the centres and widths are functions of
time (:class:`RBFLayer`). The topology switches every dwell
time ``T_c`` through the list of topologies, cyclically (kang2025 §4: 1, 2, 1, 2, …) or as a given
``schedule``; the switching
instants must be grid nodes, and the active topology is updated in the engine's ``on_step`` hook, so
every stage of a step (RK4 or ROS2) sees the topology of the step's start and the derivative stored at a
switching node is the right-hand one.

The bipartite containment errors (23)–(24) are ``p̃ = Y(p + L⁻¹L_l p_0)``, ``ṽ`` likewise, with
``Y`` the followers' faction signs (:func:`stability.switching_topologies.faction_gauge`), ``L`` and
``L_l`` the follower blocks ``Network.L11``, ``Network.L12`` of the signed Laplacian
(``L_ii = Σ_j |a_ij|`` over all neighbours, ``L_ij = −a_ij``, ``L_l = −A_{FL}``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from sims._arrays import state_array
from sims._bipartite_loop import _Loop, derived_signals
from sims.bipartite_laws import BipartiteGains, ConventionalGains, RBFLayer
from sims.engine import SimulationOptions, Trajectory, simulate
from stability._checks import finite_number
from stability.errors import DimensionError, SpecError
from stability.network import Network
from stability.switching_topologies import faction_gauge

__all__ = ["BipartiteScenario", "BipartiteRun", "simulate_bipartite"]


@dataclass(frozen=True, kw_only=True)
class BipartiteScenario:
    """Agents, topologies and protocol of one kang2025 run.

    Parameters
    ----------
    topologies : sequence of Network
        Signed networks on the same agents (followers first), used in turn for ``dwell_time`` each.
    dwell_time : float
        ``T_c > 0``.
    gains : BipartiteGains or ConventionalGains
        The proposed neuroadaptive law (22) or the comparison law of §4.3.
    rbf : RBFLayer
    amplitude, frequency : array_like, shape (N, n)
        Follower uncertainty (kang2025 Table 4): ``g_ic = A_ic v_ic sin(f_ic p_iy)`` (``p_iy`` the
        second coordinate, as printed for both channels).
    p0, v0 : array_like, shape (N + M, n)
        Initial positions and velocities (followers first).
    leader_input : callable
        ``u_0(t) -> (n,)``, common to every leader.
    schedule : sequence of int, optional
        Topology index of dwell interval ``k`` is ``schedule[k mod len(schedule)]``; default
        ``0, 1, …, K−1`` (kang2025 §4: σ = 1, 2, 1, 2, …). A faction switch (§4.4) is a schedule
        that moves on to topologies with another bipartition.
    """

    topologies: tuple[Network, ...]
    dwell_time: float
    gains: BipartiteGains
    rbf: RBFLayer
    amplitude: np.ndarray
    frequency: np.ndarray
    p0: np.ndarray
    v0: np.ndarray
    leader_input: Callable[[float], np.ndarray]
    schedule: tuple[int, ...] | None = None
    _blocks: tuple = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        topologies = tuple(self.topologies)
        if not topologies or not all(isinstance(t, Network) for t in topologies):
            raise SpecError("topologies", "expected one or more Network objects")
        N, agents = topologies[0].n_followers, topologies[0].n_agents
        for k, topology in enumerate(topologies):
            if (topology.n_followers, topology.n_agents) != (N, agents):
                raise DimensionError(f"topologies[{k}]", f"expected {N} followers of {agents} agents, got "
                                                         f"{topology.n_followers} of {topology.n_agents}")
        object.__setattr__(self, "topologies", topologies)
        object.__setattr__(self, "dwell_time", finite_number(self.dwell_time, "dwell_time", low=0.0))
        if not isinstance(self.gains, (BipartiteGains, ConventionalGains)):
            raise SpecError("gains", f"expected BipartiteGains or ConventionalGains, got {type(self.gains).__name__}")
        schedule = tuple(range(len(topologies))) if self.schedule is None else tuple(self.schedule)
        if not schedule or not all(isinstance(k, (int, np.integer)) and not isinstance(k, bool)
                                   and 0 <= k < len(topologies) for k in schedule):
            raise SpecError("schedule", f"expected topology indices in [0, {len(topologies)}), got {self.schedule!r}")
        object.__setattr__(self, "schedule", tuple(int(k) for k in schedule))
        p0 = np.array(self.p0, dtype=float)
        if p0.ndim != 2 or p0.shape[0] != agents:
            raise DimensionError("p0", f"expected shape ({agents}, n), got {p0.shape}")
        n = p0.shape[1]
        if n < 2:
            raise DimensionError("p0", f"expected at least 2 coordinates (g uses p_iy), got {n}")
        for name, shape, rows in (("p0", (agents, n), "one row per agent"), ("v0", (agents, n), "one row per agent"),
                                  ("amplitude", (N, n), "one row per follower"),
                                  ("frequency", (N, n), "one row per follower")):
            object.__setattr__(self, name, state_array(name, getattr(self, name), shape, rows=rows))
        # per topology: L, L_l (Network.L11, L12: L_ii = Σ_j |a_ij|, L_ij = −a_ij), Y of the followers
        # (stability.switching_topologies checks balance, reachability, undirected follower links) and the
        # hull weights L⁻¹L_l, constant on a dwell interval.
        blocks = []
        for k, topology in enumerate(topologies):
            L, L_l = topology.L11, topology.L12
            Y = faction_gauge(topology, f"topologies[{k}]")[:N]
            blocks.append((L, L_l, Y, np.linalg.solve(L, L_l)))
        object.__setattr__(self, "_blocks", tuple(blocks))

    @property
    def n_followers(self) -> int:
        """``N``."""
        return self.topologies[0].n_followers

    @property
    def n(self) -> int:
        """Space dimension."""
        return self.p0.shape[1]

    def topology_index(self, t: float) -> int:
        """Index of the topology active on the dwell interval ``[k T_c, (k+1) T_c)`` containing ``t``."""
        interval = int(math.floor(t / self.dwell_time + 1e-9))
        return self.schedule[interval % len(self.schedule)]

    def blocks(self, index: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """``(L, L_l, Y, L⁻¹L_l)`` of topology ``index``."""
        return self._blocks[index]


@dataclass(frozen=True)
class BipartiteRun:
    """A recorded kang2025 run (arrays read-only): ``t`` (T,), ``p``, ``v`` (T, N+M, n), ``theta`` (T, N, m, n),
    ``p_error``, ``v_error`` (T, N, n) the containment errors (23)–(24), ``topology`` (T,) the active index,
    ``uncertainty`` (T, N, n) the unknown dynamics ``g_i``, ``estimate`` (T, N, n) the network's ``θ̂_iᵀδ_i``,
    ``nn_error`` (T, N, n) ``g_i − θ̂_iᵀδ_i``, ``control`` (T, N, n) and the engine's ``trajectory``."""

    t: np.ndarray
    p: np.ndarray
    v: np.ndarray
    theta: np.ndarray
    p_error: np.ndarray
    v_error: np.ndarray
    topology: np.ndarray
    uncertainty: np.ndarray
    estimate: np.ndarray
    nn_error: np.ndarray
    control: np.ndarray
    trajectory: Trajectory


def simulate_bipartite(scenario: BipartiteScenario, *, dt: float = 5e-4, t_end: float = 18.0,
                       record_every: int | None = None, method: str = "ros2",
                       progress: Callable[[float], None] | None = None) -> BipartiteRun:
    """Integrate a kang2025 scenario (ROS2 by default) and derive its signals.

    Parameters
    ----------
    scenario : BipartiteScenario
    dt : float
        Step; ``T_c`` must be an integer multiple of it (switching instants on the grid).
    method : {"ros2", "rk4"}
        The engine's scheme. The law is stiff (its feedback gain grows like ``‖w_i‖²`` and
        ``Θ_i/e``) and discontinuous (``sign φ``): explicit RK4 diverges at the paper's
        ``dt = 0.01`` for the §4 setting and needs ``dt ≈ 5e-5``; ROS2 with the law's own
        high-gain feedback as ``J`` (:meth:`sims._bipartite_loop._Loop.stiff`) is stable at 0.01, and at the default
        ``5e-4`` agrees with RK4 at ``2.5e-5`` to 0.4 % (``benchmarks/bipartite_integrator.py``).
    t_end : float
        Horizon (kang2025 Table 5: three dwell intervals of 6 s).
    record_every : int, optional
        Record every k-th node; default ``max(1, round(0.01/dt))`` (a sample every 0.01 s).
    progress : callable, optional
        ``progress(fraction)`` about a hundred times during the run (and with 1.0 at the end).

    Returns
    -------
    BipartiteRun

    Raises
    ------
    SpecError
        If ``T_c/dt`` is not an integer (field ``dt``) or an engine option is invalid.

    Examples
    --------
    One cooperative follower hearing one stationary leader at the origin, no uncertainty:

    >>> from sims.bipartite_laws import BipartiteGains, kang2025_rbf
    >>> net = Network.from_edges([[1, 2, 1.0]], n_followers=1, n_leaders=1)
    >>> gains = BipartiteGains(alpha=1.0, beta=2.0, a=0.5, b=1.5, kappa=(0.1, 0.1, 0.1, 0.1, 0.01, 0.01),
    ...                        nu=1.0, rho=1.0, sign_gain=0.0)
    >>> s = BipartiteScenario(topologies=(net,), dwell_time=1.0, gains=gains, rbf=kang2025_rbf(),
    ...                       amplitude=np.zeros((1, 2)), frequency=np.zeros((1, 2)),
    ...                       p0=[[1.0, -1.0], [0.0, 0.0]], v0=np.zeros((2, 2)), leader_input=lambda t: np.zeros(2))
    >>> run = simulate_bipartite(s, dt=0.001, t_end=10.0, record_every=1000)
    >>> bool(np.abs(run.p_error[-1]).max() < 1e-2), run.topology.tolist()[:3]
    (True, [0, 0, 0])
    """
    _check_step(scenario, dt)
    if record_every is None:
        record_every = max(1, int(round(0.01 / dt)))
    loop = _Loop(scenario)
    report_every = max(1, int(round(t_end / dt)) // 100)
    counter = iter(range(1, 1 << 62))

    def reporting(t: float, z: np.ndarray) -> None:
        loop.on_step(t, z)
        if next(counter) % report_every == 0:
            progress(min(t / t_end, 1.0))

    on_step = loop.on_step if progress is None else reporting
    options = SimulationOptions(dt=dt, t_end=t_end, record_every=record_every, method=method)
    trajectory = simulate(loop, _initial_state(scenario), options=options, on_step=on_step, stiff=loop.stiff,
                          metadata=_metadata(scenario))
    if progress is not None:
        progress(1.0)
    return _run(scenario, trajectory)


# The pieces of simulate_bipartite that sims._bipartite_batch shares: a batch's draws are checked, started,
# labelled and turned into runs exactly as one run is.

def _check_step(scenario: BipartiteScenario, dt: float) -> None:
    if not isinstance(scenario, BipartiteScenario):
        raise SpecError("scenario", f"expected a BipartiteScenario, got {type(scenario).__name__}")
    ratio = scenario.dwell_time / dt
    if abs(ratio - round(ratio)) > 1e-9 * max(1.0, ratio):
        raise SpecError("dt", f"expected dt dividing the dwell time {scenario.dwell_time} (switching on the grid), "
                              f"got T_c/dt = {ratio:.6g}")


def _initial_state(scenario: BipartiteScenario) -> np.ndarray:
    # (p, v, θ̂) with the weights starting at zero
    N, n, m = scenario.n_followers, scenario.n, scenario.rbf.neurons
    return np.concatenate([scenario.p0.ravel(), scenario.v0.ravel(), np.zeros(N * m * n)])


def _metadata(scenario: BipartiteScenario) -> dict:
    return {"scenario": "bipartite-switching", "dwell_time": scenario.dwell_time,
            "topologies": len(scenario.topologies), "n_followers": scenario.n_followers, "n": scenario.n}


def _run(scenario: BipartiteScenario, trajectory: Trajectory) -> BipartiteRun:
    arrays = derived_signals(scenario, trajectory.t, trajectory.x)
    for value in arrays.values():
        value.setflags(write=False)
    return BipartiteRun(t=trajectory.t, trajectory=trajectory, **arrays)
