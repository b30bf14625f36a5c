r"""Closed-loop simulation of the zhou2025 observer-based containment protocol.

The agents (followers ``k = 0 … M−1`` first, then leaders ``M … N−1``; ``a_kj`` =
``network.adjacency[k, j]``: k receives from j) and the protocol (2) of zhou2025, as written:

.. math::
   \dot x_k &= (A + EH(t)F_1)\,x_k + (B + EH(t)F_2)\,u_k + D\,g(x_k(t-\tau_1)),
              \qquad y_k = C x_k, \quad u_k = G_1\varphi_k \ (\text{leaders: } u_k = 0),\\
   \dot\varphi_k &= (A + EHF_1)\,\varphi_k
       + (B + EHF_2)\,G_1 \sum_{j\in F} a_{kj}\bigl(\varphi_k - \varphi_j\bigr)(t-\tau_2)
       + G_2\Bigl[\sum_{j} a_{kj}\bigl(y_k - y_j\bigr)(t-\tau_2) - C\varphi_k(t)\Bigr].

The observer of the paper uses the *uncertain* ``A + ΔA``, ``B + ΔB``, which no real follower
knows (docs/reconstruction/zhou2025.md); ``observer="nominal"`` replaces them by ``A``, ``B`` in the
observer only — the implementable variant.

The engine (:func:`sims.engine.simulate`, RK4 with Hermite history) integrates the stacked state
``z = col(x_0, …, x_{N−1}, φ_0, …, φ_{M−1})`` from the constant history ``(x0, phi0)``.  The
right-hand side works on the ``(N + M, n)`` array of rows of ``z``; couplings are one product with a
(sparse, for large networks) matrix, so there is no loop over agents.

Derived signals (:class:`ContainmentRun`), per follower and recorded time:

* containment error ``ε_k = Σ_j a_kj (x_k − x_j)`` (paper (3));
* observer error ``φ̃_k = ε_k − φ_k``;
* hull deviation ``e_k = x_k − Σ_i W_ki x_{M+i}``, ``W = −L11⁻¹L12``: the deviation from the
  hull point follower k is driven to (the certificate's coordinate);
* the exact Euclidean distance of ``x_k`` to the convex hull of the leaders (:mod:`sims.hull`),
  ``≤ ‖e_k‖``;
* the leaders' spread ``Δ(t) = max_{i,j} ‖x_i − x_j‖``, which sizes the Jensen gap of ``g``
  (the part of the nonlinear term that does not vanish at containment).

Default step (:func:`default_step`): the rule of :func:`sims.delay_stability.default_dt` with the
target ``0.01`` instead of ``min τ/200`` — the largest ``min τ/k ≤ 0.01`` that puts both delays on
the grid, searched within a factor 2 — so the breaking points ``j·τ`` fall on nodes.  For zhou2025
(``τ1 = 0.2``, ``τ2 = 0.35``) it is ``0.01``.
"""

from __future__ import annotations

import math
import types
from dataclasses import dataclass, field
from typing import Any, Callable, Mapping

import numpy as np
import scipy.sparse
import scipy.sparse.linalg
from numpy.typing import ArrayLike

from lmi_design.containment import ContainmentPlant
from lmi_design.lkf import real_matrix
from sims._arrays import state_array
from sims.engine import Lookup, RightHandSide, SimulationOptions, Trajectory, simulate
from sims.hull import hull_distances
from sims.metrics import settling_time
from sims.record import json_ready
from stability.errors import DimensionError, SpecError
from stability.network import Network

__all__ = [
    "ContainmentRun",
    "ContainmentScenario",
    "containment_metrics",
    "containment_rhs",
    "default_step",
    "error_vectors",
    "simulate_containment",
    "zhou2025_nonlinearity",
    "zhou2025_uncertainty",
]

_OBSERVERS = ("paper", "nominal")
_TARGET_STEP = 0.01
# ‖H(0)‖₂ may exceed 1 by this much (rounding of a callable that returns exactly norm 1).
_NORM_SLACK = 1e-12
# Couplings use a sparse matrix above this many rows when at most this fraction is nonzero.
_SPARSE_ROWS = 64
_SPARSE_DENSITY = 0.25


def zhou2025_uncertainty(t: float) -> np.ndarray:
    """The paper's ``H(t) = diag(0.1 sin t, 0.1)`` (``p = 2``, ``‖H(t)‖ ≤ 0.1``).

    Examples
    --------
    >>> zhou2025_uncertainty(0.0).tolist()
    [[0.0, 0.0], [0.0, 0.1]]
    """
    return np.array([[0.1 * math.sin(t), 0.0], [0.0, 0.1]])


def zhou2025_nonlinearity(x: np.ndarray) -> np.ndarray:
    """The paper's ``g(x) = 0.5 sin(x)``, elementwise (Lipschitz constant 0.5).

    Examples
    --------
    >>> zhou2025_nonlinearity(np.array([[0.0, np.pi / 2]])).tolist()
    [[0.0, 0.5]]
    """
    return 0.5 * np.sin(x)


def default_step(delays: tuple[float, ...] | list[float], *, target: float = _TARGET_STEP) -> float:
    """The default step for the delays: ``min τ/k ≤ target`` with every delay on the grid if possible.

    The rule of :func:`sims.delay_stability.default_dt` with a fixed target: ``k`` runs from
    ``ceil(min τ/target)`` up to twice that, and the first ``min τ/k`` of which every delay is an
    integer multiple is taken; if there is none, ``min τ/ceil(min τ/target)`` (only ``min τ`` on the
    grid).

    Examples
    --------
    >>> default_step([0.2, 0.35]), default_step([0.2, 0.75]), default_step([0.005, 0.0125])
    (0.01, 0.01, 0.0025)
    """
    h_min = min(delays)
    first = math.ceil(h_min / min(target, h_min) - 1e-9)
    for k in range(first, 2 * first + 1):
        dt = h_min / k
        if all(abs(h / dt - round(h / dt)) <= 1e-9 * max(1.0, h / dt) for h in delays):
            return dt
    return h_min / first


@dataclass(frozen=True, kw_only=True, eq=False)
class ContainmentScenario:
    """Agents, protocol gains, initial states and the simulated uncertainty of one containment run.

    Parameters
    ----------
    plant : lmi_design.containment.ContainmentPlant
        ``A, B, C, D, E, F1, F2``, the delays ``tau1`` (in ``g``), ``tau2`` (transmission) and the
        network (followers first).
    G1 : array_like, (m, n)
        Control gain, ``u_k = G1 φ_k``.
    G2 : array_like, (n, q)
        Observer gain.
    x0 : array_like, (N, n)
        Agent states, the constant history on ``[−max τ, 0]``; row k is agent k.
    phi0 : array_like, (M, n), optional
        Observer states (constant history); default zeros.
    uncertainty : callable or None
        ``t ↦ H(t)`` (``p × p``, ``p = E.shape[1]``), one for all agents; ``‖H(0)‖₂ ≤ 1`` is checked.
        Default :func:`zhou2025_uncertainty` (needs ``p = 2``); ``None`` means ``H ≡ 0``.
    nonlinearity : callable
        ``g``, called on the ``(N, n)`` array of delayed states ``x(t − τ1)`` (one row per agent)
        and returning an array of that shape — an elementwise function qualifies.  Default
        :func:`zhou2025_nonlinearity`.  Its Lipschitz constant is the plant's to state; it is not
        checked here.
    observer : {"paper", "nominal"}
        ``"paper"``: protocol (2) as written (``A + ΔA``, ``B + ΔB`` in the observer);
        ``"nominal"``: ``A``, ``B`` in the observer.

    Raises
    ------
    SpecError
        Naming the field: ``plant``, ``gains.G1``/``gains.G2``, ``x0``, ``phi0``,
        ``uncertainty.H``, ``nonlinearity``, ``observer``.
    DimensionError
        Wrong shapes (a :class:`SpecError` too).

    Examples
    --------
    >>> from stability.network import Network
    >>> net = Network.from_edges([[1, 2, 1.0], [1, 3, 1.0]], n_followers=1, n_leaders=2)
    >>> plant = ContainmentPlant(A=[[-1.0]], B=[[1.0]], C=[[1.0]], D=[[0.1]], E=[[1.0]], F1=[[0.1]],
    ...                          F2=[[0.1]], lipschitz=0.5, tau1=0.2, tau2=0.3, network=net)
    >>> scenario = ContainmentScenario(plant=plant, G1=[[-1.0]], G2=[[0.5]], x0=[[3.0], [0.0], [1.0]],
    ...                                uncertainty=lambda t: [[np.sin(t)]])
    >>> scenario.phi0.tolist(), scenario.observer
    ([[0.0]], 'paper')
    >>> ContainmentScenario(plant=plant, G1=[[-1.0]], G2=[[0.5]], x0=[[3.0], [0.0], [1.0]],
    ...                     uncertainty=lambda t: [[2.0]])
    Traceback (most recent call last):
    ...
    stability.errors.SpecError: uncertainty.H: expected ‖H(0)‖₂ ≤ 1, got 2
    """

    plant: ContainmentPlant
    G1: np.ndarray
    G2: np.ndarray
    x0: np.ndarray
    phi0: np.ndarray | None = None
    uncertainty: Callable[[float], ArrayLike] | None = zhou2025_uncertainty
    nonlinearity: Callable[[np.ndarray], ArrayLike] = zhou2025_nonlinearity
    observer: str = "paper"

    def __post_init__(self) -> None:
        plant = self.plant
        if not isinstance(plant, ContainmentPlant):
            raise SpecError("plant", f"expected a ContainmentPlant, got {type(plant).__name__}")
        n, m, q, M = plant.n, plant.m, plant.q, plant.M
        N = plant.network.n_agents
        object.__setattr__(self, "G1", real_matrix("gains.G1", self.G1, rows=m, cols=n))
        object.__setattr__(self, "G2", real_matrix("gains.G2", self.G2, rows=n, cols=q))
        object.__setattr__(self, "x0", state_array("x0", self.x0, (N, n)))
        phi0 = np.zeros((M, n)) if self.phi0 is None else self.phi0
        object.__setattr__(self, "phi0", state_array("phi0", phi0, (M, n)))
        if self.observer not in _OBSERVERS:
            raise SpecError("observer", f"expected one of {list(_OBSERVERS)}, got {self.observer!r}")
        if self.uncertainty is not None:
            if not callable(self.uncertainty):
                raise SpecError("uncertainty.H", f"expected a callable t ↦ H(t) or None, got {self.uncertainty!r}")
            p = plant.E.shape[1]
            H0 = np.asarray(self.uncertainty(0.0), dtype=float)
            if H0.shape != (p, p):
                hint = (" (the default is the zhou2025 H(t), 2×2; pass uncertainty=None for H ≡ 0)"
                        if self.uncertainty is zhou2025_uncertainty else "")
                raise DimensionError("uncertainty.H", f"expected H(0) of shape ({p}, {p}), got {H0.shape}{hint}")
            if not np.all(np.isfinite(H0)):
                raise SpecError("uncertainty.H", "expected finite entries of H(0), found NaN or inf")
            norm = float(np.linalg.norm(H0, 2))
            if norm > 1.0 + _NORM_SLACK:
                raise SpecError("uncertainty.H", f"expected ‖H(0)‖₂ ≤ 1, got {norm:.6g}")
        if not callable(self.nonlinearity):
            raise SpecError("nonlinearity", f"expected a callable g, got {self.nonlinearity!r}")
        g0 = np.asarray(self.nonlinearity(np.array(self.x0)), dtype=float)
        if g0.shape != (N, n):
            raise DimensionError("nonlinearity", f"g(x0) must have the shape of x0, {(N, n)}, got {g0.shape}")
        if not np.all(np.isfinite(g0)):
            raise SpecError("nonlinearity", "g(x0) is not finite")

    @property
    def n_agents(self) -> int:
        """``N``, followers and leaders."""
        return self.plant.network.n_agents

    @property
    def state_size(self) -> int:
        """Length of the engine's state ``(N + M)·n``."""
        return (self.n_agents + self.plant.M) * self.plant.n

    def pack(self, x: ArrayLike, phi: ArrayLike) -> np.ndarray:
        """The engine's state ``col(x_0 … x_{N−1}, φ_0 … φ_{M−1})`` from ``x`` (N, n) and ``phi`` (M, n).

        Examples
        --------
        >>> from stability.network import Network
        >>> net = Network.from_edges([[1, 2, 1.0]], n_followers=1, n_leaders=1)
        >>> plant = ContainmentPlant(A=[[0.0]], B=[[1.0]], C=[[1.0]], D=[[0.0]], E=[[0.0]], F1=[[0.0]],
        ...                          F2=[[0.0]], lipschitz=0.0, tau1=0.1, tau2=0.1, network=net)
        >>> s = ContainmentScenario(plant=plant, G1=[[1.0]], G2=[[1.0]], x0=[[1.0], [2.0]], uncertainty=None)
        >>> z = s.pack([[1.0], [2.0]], [[3.0]])
        >>> z.tolist(), [a.tolist() for a in s.unpack(z)]
        ([1.0, 2.0, 3.0], [[[1.0], [2.0]], [[3.0]]])
        """
        n = self.plant.n
        x = np.asarray(x, dtype=float).reshape(self.n_agents, n)
        phi = np.asarray(phi, dtype=float).reshape(self.plant.M, n)
        return np.concatenate([x.ravel(), phi.ravel()])

    def unpack(self, z: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """``(x (N, n), phi (M, n))`` from the engine's state (views when ``z`` is an array)."""
        n, N = self.plant.n, self.n_agents
        rows = np.asarray(z, dtype=float).reshape(N + self.plant.M, n)
        return rows[:N], rows[N:]


def _coupling(matrix: np.ndarray) -> np.ndarray | scipy.sparse.csr_array:
    """Dense for small or dense matrices (lower overhead), CSR otherwise."""
    if matrix.shape[0] > _SPARSE_ROWS and np.count_nonzero(matrix) <= _SPARSE_DENSITY * matrix.size:
        return scipy.sparse.csr_array(matrix)
    return matrix


class _AffineInH:
    """Matrices ``build(H(t))`` for a ``build`` affine in ``H``, updated in place, cached for the last t.

    ``build(H) = build(0) + Σ_ab H_ab (build(e_a e_bᵀ) − build(0))`` holds exactly for an affine
    ``build``; evaluating it is one small product instead of the products with E, F1, F2, G1.
    """

    def __init__(self, build: Callable[[np.ndarray], tuple[np.ndarray, ...]], p: int,
                 uncertainty: Callable[[float], ArrayLike] | None) -> None:
        def flat(H: np.ndarray) -> np.ndarray:
            return np.concatenate([block.ravel() for block in build(H)])

        shapes = [block.shape for block in build(np.zeros((p, p)))]
        self._base = flat(np.zeros((p, p)))
        slopes = np.stack([flat(unit) - self._base for unit in np.eye(p * p).reshape(p * p, p, p)])  # (p², L)
        # Most entries (Kronecker zeros, the gains' blocks) do not depend on H: update only the others.
        self._varying = np.flatnonzero(np.any(slopes != 0, axis=0))
        self._slopes = np.ascontiguousarray(slopes[:, self._varying])
        self._base_varying = self._base[self._varying]
        self._buffer = self._base.copy()
        offsets = np.cumsum([0] + [math.prod(shape) for shape in shapes])
        # views into the buffer: updating it updates the matrices the caller holds
        self.blocks = tuple(self._buffer[start:stop].reshape(shape)
                            for start, stop, shape in zip(offsets[:-1], offsets[1:], shapes))
        self._uncertainty = uncertainty
        self._t: float | None = None

    def update(self, t: float) -> None:
        if self._uncertainty is None or t == self._t:
            return
        H = np.asarray(self._uncertainty(t), dtype=float)
        varying = H.reshape(-1) @ self._slopes  # row vector times (p², L): NumPy's fast layout
        varying += self._base_varying
        self._buffer[self._varying] = varying
        self._t = t


def _models(scenario: ContainmentScenario, H: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """``(Ā, B̄G1, Ā_o, B̄_oG1)`` for this H; ``_o`` is the observer's model of the plant."""
    plant = scenario.plant
    A_bar = plant.A + plant.E @ H @ plant.F1
    BG1_bar = (plant.B + plant.E @ H @ plant.F2) @ scenario.G1
    if scenario.observer == "paper":
        return A_bar, BG1_bar, A_bar, BG1_bar
    return A_bar, BG1_bar, plant.A, plant.B @ scenario.G1


def _dense_rhs(scenario: ContainmentScenario) -> RightHandSide:
    """Small networks: the linear part assembled as Kronecker products, two products per call."""
    plant = scenario.plant
    network = plant.network
    n, M, N = plant.n, plant.M, network.n_agents
    G2C = scenario.G2 @ plant.C
    to_followers = np.eye(N, M)
    laplacian_rows, follower_laplacian = network.laplacian[:M], network.follower_laplacian

    def build(H: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        A_bar, BG1_bar, A_obs, BG1_obs = _models(scenario, H)
        current = np.block([[np.kron(np.eye(N), A_bar), np.kron(to_followers, BG1_bar)],
                            [np.zeros((M * n, N * n)), np.kron(np.eye(M), A_obs - G2C)]])
        delayed = np.block([[np.zeros((N * n, (N + M) * n))],
                            [np.kron(laplacian_rows, G2C), np.kron(follower_laplacian, BG1_obs)]])
        return current, delayed

    matrices = _AffineInH(build, plant.E.shape[1], scenario.uncertainty)
    current, delayed = matrices.blocks
    g, DT, size = scenario.nonlinearity, plant.D.T, N * n
    tau1, tau2 = float(plant.tau1), float(plant.tau2)

    def rhs(t: float, z: np.ndarray, lookup: Lookup) -> np.ndarray:
        matrices.update(t)
        out = current @ z
        out += delayed @ lookup(tau2)
        nonlinear = np.asarray(g(lookup(tau1)[:size].reshape(N, n)), dtype=float) @ DT
        out[:size] += nonlinear.reshape(-1)
        return out

    return rhs


def _structured_rhs(scenario: ContainmentScenario) -> RightHandSide:
    """Large networks: products on the (N + M, n) rows of the state with a sparse coupling matrix."""
    plant = scenario.plant
    network = plant.network
    n, M, N = plant.n, plant.M, network.n_agents
    G2C = scenario.G2 @ plant.C

    def build(H: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        A_bar, BG1_bar, A_obs, BG1_obs = _models(scenario, H)
        return A_bar.T, np.hstack([BG1_bar.T, (A_obs - G2C).T]), np.vstack([G2C.T, BG1_obs.T])

    matrices = _AffineInH(build, plant.E.shape[1], scenario.uncertainty)
    A_barT, current_gain, delayed_gain = matrices.blocks
    # Rows 2k and 2k+1 give ε_k(t−τ2) = Σ_j a_kj (x_k − x_j) and Σ_{j∈F} a_kj (φ_k − φ_j) from the
    # rows of z(t−τ2); the interleaving makes the product's (2M, n) result an (M, 2n) view.
    coupling = np.zeros((2 * M, N + M))
    coupling[0::2, :N] = network.laplacian[:M]
    coupling[1::2, N:] = network.follower_laplacian
    coupling = _coupling(coupling)
    g, DT, rows = scenario.nonlinearity, plant.D.T, N + M
    tau1, tau2 = float(plant.tau1), float(plant.tau2)

    def rhs(t: float, z: np.ndarray, lookup: Lookup) -> np.ndarray:
        matrices.update(t)
        state = z.reshape(rows, n)
        out = np.empty((rows, n))
        agents, observers = out[:N], out[N:]
        np.matmul(state[:N], A_barT, out=agents)
        agents += np.asarray(g(lookup(tau1).reshape(rows, n)[:N]), dtype=float) @ DT
        current = state[N:] @ current_gain  # (M, 2n): [B̄G1 φ_k | (A_o − G2C) φ_k]
        agents[:M] += current[:, :n]
        np.matmul((coupling @ lookup(tau2).reshape(rows, n)).reshape(M, 2 * n), delayed_gain, out=observers)
        observers += current[:, n:]
        return out.reshape(-1)

    return rhs


_FORMS = ("auto", "dense", "structured")
# "auto" assembles the dense matrices up to this state size ((N + M)·n); beyond, the structured form.
_DENSE_STATE = 256


def containment_rhs(scenario: ContainmentScenario, *, form: str = "auto") -> RightHandSide:
    """The engine's right-hand side ``f(t, z, lookup)`` for the stacked state (see :meth:`ContainmentScenario.pack`).

    Parameters
    ----------
    scenario : ContainmentScenario
    form : {"auto", "dense", "structured"}
        ``"dense"`` assembles the linear part as two ``(N + M)n``-square matrices (fastest for small
        networks); ``"structured"`` multiplies the ``(N + M, n)`` rows of the state by the
        (sparse) coupling and the ``n``-square blocks (memory linear in the number of edges);
        ``"auto"`` takes the dense form up to a state size of 256.  Both compute the same
        derivative up to rounding.

    ``lookup(τ1)`` and ``lookup(τ2)`` are each asked once per call.

    Examples
    --------
    One follower hearing one leader, everything scalar: ``ẋ_L = −x_L``, ``ẋ_F = −x_F + φ``,
    ``φ̇ = −φ + (x_F − x_L)(t − τ2) − φ`` (``G1 = G2 = 1``, ``H ≡ 0``, ``g ≡ 0``):

    >>> from stability.network import Network
    >>> net = Network.from_edges([[1, 2, 1.0]], n_followers=1, n_leaders=1)
    >>> plant = ContainmentPlant(A=[[-1.0]], B=[[1.0]], C=[[1.0]], D=[[0.0]], E=[[0.0]], F1=[[0.0]],
    ...                          F2=[[0.0]], lipschitz=0.0, tau1=0.1, tau2=0.2, network=net)
    >>> s = ContainmentScenario(plant=plant, G1=[[1.0]], G2=[[1.0]], x0=[[1.0], [0.0]], uncertainty=None,
    ...                         nonlinearity=np.zeros_like)
    >>> delayed = {0.1: s.pack([[0.0], [0.0]], [[0.0]]), 0.2: s.pack([[5.0], [1.0]], [[9.0]])}
    >>> z = s.pack([[1.0], [2.0]], [[3.0]])
    >>> [containment_rhs(s, form=f)(0.0, z, delayed.__getitem__).tolist() for f in ("dense", "structured")]
    [[2.0, -2.0, -2.0], [2.0, -2.0, -2.0]]
    """
    if not isinstance(scenario, ContainmentScenario):
        raise SpecError("scenario", f"expected a ContainmentScenario, got {type(scenario).__name__}")
    if form not in _FORMS:
        raise SpecError("form", f"expected one of {list(_FORMS)}, got {form!r}")
    if form == "dense" or (form == "auto" and scenario.state_size <= _DENSE_STATE):
        return _dense_rhs(scenario)
    return _structured_rhs(scenario)


@dataclass(frozen=True, kw_only=True, eq=False)
class ContainmentRun:
    """A recorded containment run and its derived signals (all arrays read-only).

    Attributes
    ----------
    t : (T,) recorded times.
    x : (T, N, n) agent states (followers first).
    phi : (T, M, n) observer states.
    containment_error : (T, M) ``‖ε_k(t)‖``, ``ε_k = Σ_j a_kj (x_k − x_j)``.
    observer_error : (T, M) ``‖ε_k(t) − φ_k(t)‖``.
    hull_deviation : (T, M) ``‖x_k − Σ_i W_ki x_{M+i}‖``.
    hull_distance : (T, M) exact distance of ``x_k`` to the leaders' convex hull.
    leader_spread : (T,) ``max_{i,j} ‖x_i − x_j‖`` over the leaders.
    diverged : bool
    diverged_at : float or None
    trajectory : sims.engine.Trajectory
        The engine's record of the stacked state (for :func:`sims.record.write_run`).
    metadata : Mapping
        How the run was made (the engine's entries plus the scenario's).
    """

    t: np.ndarray
    x: np.ndarray
    phi: np.ndarray
    containment_error: np.ndarray
    observer_error: np.ndarray
    hull_deviation: np.ndarray
    hull_distance: np.ndarray
    leader_spread: np.ndarray
    diverged: bool
    diverged_at: float | None
    trajectory: Trajectory
    metadata: Mapping[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        T = self.t.shape[0]
        M = self.phi.shape[1]
        for name, shape in (("x", (T,) + self.x.shape[1:]), ("phi", (T,) + self.phi.shape[1:]),
                            ("containment_error", (T, M)), ("observer_error", (T, M)),
                            ("hull_deviation", (T, M)), ("hull_distance", (T, M)), ("leader_spread", (T,))):
            value = np.asarray(getattr(self, name), dtype=float)
            if value.shape != shape:
                raise DimensionError(name, f"expected shape {shape}, got {value.shape}")
            value.setflags(write=False)
            object.__setattr__(self, name, value)
        object.__setattr__(self, "metadata", types.MappingProxyType(dict(self.metadata)))

    @property
    def n_followers(self) -> int:
        """``M``."""
        return self.phi.shape[1]


def _solve(matrix: np.ndarray | scipy.sparse.csr_array, rhs: np.ndarray) -> np.ndarray:
    if scipy.sparse.issparse(matrix):
        return scipy.sparse.linalg.splu(scipy.sparse.csc_array(matrix)).solve(rhs)
    return np.linalg.solve(matrix, rhs)


def error_vectors(x: np.ndarray, network: Network) -> tuple[np.ndarray, np.ndarray]:
    """``(ε, e)`` of every recorded time, each ``(T, M, n)``: ``ε_k = Σ_j a_kj (x_k − x_j)`` and the hull
    deviation ``e_k = x_k − Σ_i W_ki x_{M+i}``, ``W = −L11⁻¹L12`` (derivation (C3)), from states ``x`` (T, N, n).
    """
    T, N, n = x.shape
    M = network.n_followers
    by_agent = x.transpose(1, 0, 2).reshape(N, T * n)  # one product for all times

    def per_follower(product: np.ndarray) -> np.ndarray:
        return product.reshape(M, T, n).transpose(1, 0, 2)

    eps = per_follower(_coupling(network.laplacian[:M]) @ by_agent)
    # W = −L11⁻¹L12, already checked row-stochastic by the plant; network.containment_weights()
    # would repeat that check, whose SVD of L11 dominates everything else for 1,000 followers.
    weights = np.maximum(_solve(_coupling(network.L11), -network.L12), 0.0)
    deviation = x[:, :M] - per_follower(weights @ by_agent[M:])
    return eps, deviation


def _derived(scenario: ContainmentScenario, trajectory: Trajectory) -> dict[str, np.ndarray]:
    plant = scenario.plant
    network = plant.network
    n, M, N = plant.n, plant.M, network.n_agents
    T = trajectory.t.shape[0]
    x = trajectory.x[:, :N * n].reshape(T, N, n)
    phi = trajectory.x[:, N * n:].reshape(T, M, n)
    # A diverged run ends with huge states; their norms may overflow, which is reported, not warned.
    with np.errstate(over="ignore", invalid="ignore"):
        eps, deviation = error_vectors(x, network)
        leaders = x[:, M:]
        spread = np.zeros(T)
        for i in range(1, leaders.shape[1]):  # K − 1 vectorised passes; (T, K, K) could be large
            gaps = np.linalg.norm(leaders[:, i:] - leaders[:, :-i], axis=-1)
            np.maximum(spread, gaps.max(axis=1), out=spread)
        finite = np.isfinite(x).all(axis=(1, 2))
        if finite.all():
            distance = hull_distances(x[:, :M], leaders)
        else:  # the engine keeps finite states only; this is for records made elsewhere
            distance = np.full((T, M), np.inf)
            distance[finite] = hull_distances(x[finite][:, :M], leaders[finite])
        return {
            "x": x, "phi": phi,
            "containment_error": np.linalg.norm(eps, axis=-1),
            "observer_error": np.linalg.norm(eps - phi, axis=-1),
            "hull_deviation": np.linalg.norm(deviation, axis=-1),
            "hull_distance": distance,
            "leader_spread": spread,
        }


def simulate_containment(
    scenario: ContainmentScenario,
    *,
    dt: float | None = None,
    t_end: float = 30.0,
    record_every: int = 1,
    divergence_threshold: float = 1e12,
) -> ContainmentRun:
    """Integrate the agents and observers of ``scenario`` and derive the containment signals.

    Parameters
    ----------
    scenario : ContainmentScenario
    dt : float, optional
        Step, at most ``min(τ1, τ2)``; default :func:`default_step` of the delays (0.01 for zhou2025).
    t_end : float
        Horizon, an integer multiple of ``dt`` (the engine's rule).
    record_every : int
        Record every k-th node (first and last always).
    divergence_threshold : float
        The run stops, ``diverged=True``, when a state entry exceeds this.

    Returns
    -------
    ContainmentRun

    Raises
    ------
    SpecError
        ``scenario`` is not a :class:`ContainmentScenario`, ``dt > min(τ1, τ2)`` (field ``dt``), or
        an engine option is invalid (its field).

    Examples
    --------
    Two leaders at 0 and 1 (stationary: ``A = 0``), one follower starting at 3 and hearing both:

    >>> from stability.network import Network
    >>> net = Network.from_edges([[1, 2, 1.0], [1, 3, 1.0]], n_followers=1, n_leaders=2)
    >>> plant = ContainmentPlant(A=[[0.0]], B=[[1.0]], C=[[1.0]], D=[[0.0]], E=[[0.0]], F1=[[0.0]],
    ...                          F2=[[0.0]], lipschitz=0.0, tau1=0.1, tau2=0.1, network=net)
    >>> s = ContainmentScenario(plant=plant, G1=[[-1.0]], G2=[[1.0]], x0=[[3.0], [0.0], [1.0]],
    ...                         uncertainty=None, nonlinearity=np.zeros_like)
    >>> run = simulate_containment(s, t_end=20.0)
    >>> round(float(run.hull_distance[0, 0]), 12), bool(run.hull_distance[-1, 0] < 1e-3), run.diverged
    (2.0, True, False)
    """
    if not isinstance(scenario, ContainmentScenario):
        raise SpecError("scenario", f"expected a ContainmentScenario, got {type(scenario).__name__}")
    plant = scenario.plant
    delays = (float(plant.tau1), float(plant.tau2))
    step = default_step(delays) if dt is None else dt
    if isinstance(step, bool) or not isinstance(step, (int, float)) or not math.isfinite(step) or step <= 0:
        raise SpecError("dt", f"expected a finite number > 0, got {step!r}")
    if step > min(delays) * (1 + 1e-12):
        raise SpecError("dt", f"expected dt ≤ min(τ1, τ2) = {min(delays)} (delayed values would be "
                              f"extrapolated), got {step}")
    options = SimulationOptions(dt=float(step), t_end=t_end, record_every=record_every,
                                divergence_threshold=divergence_threshold)
    initial = scenario.pack(scenario.x0, scenario.phi0)
    metadata = {
        "scenario": "containment", "observer": scenario.observer,
        "tau1": delays[0], "tau2": delays[1],
        "n_followers": plant.M, "n_leaders": plant.network.n_leaders, "n": plant.n,
        "uncertainty": None if scenario.uncertainty is None else getattr(scenario.uncertainty, "__name__", "callable"),
        "nonlinearity": getattr(scenario.nonlinearity, "__name__", "callable"),
    }
    trajectory = simulate(containment_rhs(scenario), initial, options=options, tau_max=max(delays),
                          metadata=metadata)
    return ContainmentRun(t=trajectory.t, diverged=trajectory.diverged, diverged_at=trajectory.diverged_at,
                          trajectory=trajectory, metadata=trajectory.metadata, **_derived(scenario, trajectory))


def _number(value: Any) -> float | None:
    value = float(value)
    return value if math.isfinite(value) else None


def containment_metrics(run: ContainmentRun, *, threshold: float = 1e-2) -> dict[str, Any]:
    """Summary numbers of a run, JSON-ready (plain floats, bools, ``None``).

    Keys
    ----
    ``max_hull_distance_final``
        ``max_k dist(x_k(t_f), Co(leaders))`` at the last recorded time ``t_f``.
    ``max_hull_distance``
        The same maximum over the whole record.
    ``hull_entry_time``
        First time after which every follower stays within ``threshold`` of the hull: the last
        upward crossing of ``threshold`` by ``max_k dist`` located by linear interpolation
        (:func:`sims.metrics.settling_time`); ``0.0`` if never above; ``None`` if still above at
        the end or the run diverged.
    ``final_containment_error``, ``final_observer_error``, ``final_hull_deviation``
        ``max_k`` of ``‖ε_k‖``, ``‖φ̃_k‖``, ``‖e_k‖`` at ``t_f``.
    ``max_leader_spread``, ``final_leader_spread``
        ``max_t Δ(t)`` and ``Δ(t_f)``.
    ``diverged``, ``diverged_at``, ``t_final``, ``threshold``, ``observer``, ``dt``.

    Non-finite values (a diverged run) are reported as ``None``.

    Raises
    ------
    SpecError
        ``run`` is not a :class:`ContainmentRun`, or ``threshold`` is not a finite number ``≥ 0``.

    Examples
    --------
    >>> from stability.network import Network
    >>> net = Network.from_edges([[1, 2, 1.0], [1, 3, 1.0]], n_followers=1, n_leaders=2)
    >>> plant = ContainmentPlant(A=[[0.0]], B=[[1.0]], C=[[1.0]], D=[[0.0]], E=[[0.0]], F1=[[0.0]],
    ...                          F2=[[0.0]], lipschitz=0.0, tau1=0.1, tau2=0.1, network=net)
    >>> s = ContainmentScenario(plant=plant, G1=[[-1.0]], G2=[[1.0]], x0=[[0.5], [0.0], [1.0]],
    ...                         uncertainty=None, nonlinearity=np.zeros_like)
    >>> m = containment_metrics(simulate_containment(s, t_end=1.0))
    >>> m["hull_entry_time"], m["max_hull_distance_final"], m["diverged"]
    (0.0, 0.0, False)
    """
    if not isinstance(run, ContainmentRun):
        raise SpecError("run", f"expected a ContainmentRun, got {type(run).__name__}")
    if isinstance(threshold, bool) or not isinstance(threshold, (int, float)) or not math.isfinite(threshold) \
            or threshold < 0:
        raise SpecError("threshold", f"expected a finite number ≥ 0, got {threshold!r}")
    worst = run.hull_distance.max(axis=1)
    entry: float | None = None
    if not run.diverged and np.all(np.isfinite(worst)):
        settled = settling_time(run.t, worst, threshold=float(threshold))
        entry = settled if math.isfinite(settled) else None
    with np.errstate(invalid="ignore"):
        spread_max = run.leader_spread.max()
    metrics = {
        "threshold": float(threshold),
        "t_final": float(run.t[-1]),
        "dt": run.metadata.get("dt"),
        "observer": run.metadata.get("observer"),
        "max_hull_distance_final": _number(worst[-1]),
        "max_hull_distance": _number(worst.max()),
        "hull_entry_time": entry,
        "final_containment_error": _number(run.containment_error[-1].max()),
        "final_observer_error": _number(run.observer_error[-1].max()),
        "final_hull_deviation": _number(run.hull_deviation[-1].max()),
        "max_leader_spread": _number(spread_max),
        "final_leader_spread": _number(run.leader_spread[-1]),
        "diverged": bool(run.diverged),
        "diverged_at": None if run.diverged_at is None else float(run.diverged_at),
    }
    return json_ready(metrics)
