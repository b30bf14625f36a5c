r"""The xiong2025 §4 plant: a single-link arm driven by a DC motor, leader and followers, and the scenarios.

State ``x = (x_1, x_2, x_3)``: link angle [rad], angular velocity [rad/s], motor current [A].  The
leader (§4) and follower ``i`` (``s_i = 0.1, 0.2, …, 0.5`` scale the nonlinear terms, as printed) are

.. math::
   \dot x_{01} &= x_{02}, & \dot x_{02} &= f_2(\bar x_{02}) + x_{03}/D, & \dot x_{03} &= f_3(\bar x_{03}) + u_0/M,\\
   \dot x_{i1} &= x_{i2} + d_{i1}, & \dot x_{i2} &= s_i f_2(\bar x_{i2}) + x_{i3}/D + d_{i2}, &
   \dot x_{i3} &= s_i f_3(\bar x_{i3}) + u_i/M + d_{i3},

with ``f_2 = −(N/D) sin x_1 − (B/D) x_2`` and ``f_3 = −(Km/M) x_2 − (H/M) x_3`` (the text prints
``f_03 = K m M H M x 03``: the minus signs and the ``x_02`` of the back-EMF term are lost; the
motor's voltage balance ``M ẋ_3 = −Km x_2 − H x_3 + u`` needs them).  So ``f_1 = 0`` and
``g = (1, 1/D, 1/M)``.

* :class:`ArmParameters` — ``N, B, D, M, H, Km`` (ours: the paper takes them from its ref. [46]);
  with :func:`leader_input_bound`, :func:`reference_bounds` and :func:`leader_bounds` it lives in
  :mod:`stability.xiong2025_leader` (the design needs it) and is re-exported here;
* :func:`f`, :func:`g`, :func:`drift`, :func:`input_gains` — the nominal functions;
* :func:`model`, :func:`leader_rhs`, :func:`follower_model`, :func:`follower_rhs` — the vector fields;
* :func:`leader_input`, :func:`leader_input_bound` — our tracking law for the leader (the paper
  gives none) and a bound of its input;
* the scenarios: :func:`graph`, :func:`disturbance`, :func:`sine_reference`, :func:`step_command`,
  :func:`command_filter_rhs`, :func:`filtered_reference`, :func:`initial_conditions`.

Shapes: the model functions take any leading axes (``x`` of shape ``(..., 3)``, ``u`` and the scale
of shape ``(...)``); followers are rows.  Non-finite values are passed through (a diverging closed
loop must reach the engine, which reports it), only shapes are checked.  The readings are collected
in docs/reconstruction/xiong2025.md.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

import numpy as np
from numpy.typing import ArrayLike

from stability.errors import DimensionError, SpecError
from stability.xiong2025_example import XIONG2025_NETWORK
from stability.xiong2025_leader import (
    COMMAND_FILTER_TIME,
    ArmParameters,
    leader_bounds,
    leader_input_bound,
    reference_bounds,
)

__all__ = [
    "ArmParameters", "f", "g", "drift", "input_gains", "model", "leader_rhs", "follower_model",
    "follower_rhs", "leader_functions", "LEADER_POLE", "leader_input", "leader_input_bound", "reference_bounds",
    "leader_bounds",
    "FOLLOWER_SCALES", "LAPLACIAN", "PINNING", "graph", "disturbance", "DISTURBANCE_AMPLITUDES",
    "sine_reference", "step_command", "COMMAND_FILTER_TIME", "command_filter_rhs", "filtered_reference",
    "InitialConditions", "initial_conditions",
]

_ORDER = 3


def _channel(j: object) -> int:
    if isinstance(j, bool) or not isinstance(j, (int, np.integer)) or not 1 <= j <= _ORDER:
        raise SpecError("j", f"expected a channel index 1, 2 or 3, got {j!r}")
    return int(j)


def _states(name: str, x: ArrayLike, width: int) -> np.ndarray:
    array = np.asarray(x, dtype=float)
    if array.ndim < 1 or array.shape[-1] < width:
        raise DimensionError(name, f"expected shape (..., k) with k ≥ {width} (states x_1…x_k last), "
                                   f"got {array.shape}")
    return array


def f(j: int, xbar: ArrayLike, arm: ArmParameters, scale: ArrayLike = 1.0) -> np.ndarray:
    """``scale·f_j(x̄_j)``: ``f_1 = 0``, ``f_2 = −(N/D) sin x_1 − (B/D) x_2``,
    ``f_3 = −(Km/M) x_2 − (H/M) x_3``.

    Parameters
    ----------
    j : {1, 2, 3}
    xbar : array_like, shape (..., k), k ≥ j
        ``x_1 … x_k`` in the last axis; entries beyond ``j`` are ignored.
    arm : ArmParameters
    scale : array_like, shape (...) or scalar
        ``s_i`` of the followers; 1 for the leader.

    Returns
    -------
    numpy.ndarray, shape (...)

    Examples
    --------
    >>> arm = ArmParameters()
    >>> float(f(2, [math.pi / 2, 1.0], arm)), f(3, [[0.0, 1.0, 2.0]] * 2, arm, [1.0, 0.1]).tolist()
    (-11.0, [-220.0, -22.0])
    """
    j = _channel(j)
    x = _states("xbar", xbar, j)
    if x.shape[-1] < _ORDER:  # f_j reads x_1 … x_j only: pad, and take channel j of the drift
        x = np.concatenate([x, np.zeros(x.shape[:-1] + (_ORDER - x.shape[-1],))], axis=-1)
    return drift(x, arm, scale)[..., j - 1]


def g(j: int, arm: ArmParameters) -> float:
    """``g_j``, constant for the arm: ``g_1 = 1``, ``g_2 = 1/D``, ``g_3 = 1/M``.

    Examples
    --------
    >>> [g(j, ArmParameters()) for j in (1, 2, 3)]
    [1.0, 1.0, 20.0]
    """
    return float(arm.input_gains[_channel(j) - 1])


def drift(x: ArrayLike, arm: ArmParameters, scale: ArrayLike = 1.0) -> np.ndarray:
    """``(f_1, f_2, f_3)`` at ``x`` (shape ``(..., 3)``), times ``scale`` (shape ``(...)``): the controller's ``f``.

    Examples
    --------
    >>> drift([[0.0, 1.0, 2.0]], ArmParameters(), [0.5]).tolist()
    [[0.0, -0.5, -110.0]]
    """
    x = _states("x", x, _ORDER)
    out = np.empty(x.shape[:-1] + (_ORDER,))
    out[..., 0] = 0.0
    out[..., 1] = -(arm.N / arm.D) * np.sin(x[..., 0]) - (arm.B / arm.D) * x[..., 1]
    out[..., 2] = -(arm.Km / arm.M) * x[..., 1] - (arm.H / arm.M) * x[..., 2]
    return out * np.asarray(scale, dtype=float)[..., None]


def input_gains(arm: ArmParameters) -> np.ndarray:
    """``(g_1, g_2, g_3) = (1, 1/D, 1/M)``, shape (3,); broadcast it to ``(N, 3)`` for the controller.

    Examples
    --------
    >>> input_gains(ArmParameters()).tolist()
    [1.0, 1.0, 20.0]
    """
    return arm.input_gains.copy()


def model(x: ArrayLike, u: ArrayLike, arm: ArmParameters, scale: ArrayLike = 1.0) -> np.ndarray:
    """The nominal vector field ``f_j + g_j x_{j+1}`` (``x_4 = u``), shape ``(..., 3)``, without disturbance.

    Parameters
    ----------
    x : array_like, shape (..., 3)
    u : array_like, shape (...)
    arm : ArmParameters
    scale : array_like, shape (...) or scalar

    Examples
    --------
    >>> model([0.0, 0.0, 1.0], 0.5, ArmParameters()).tolist()
    [0.0, 1.0, 0.0]
    """
    x = _states("x", x, _ORDER)
    u = np.asarray(u, dtype=float)
    if u.shape != x.shape[:-1]:
        raise DimensionError("u", f"expected shape {x.shape[:-1]} (one input per state row), got {u.shape}")
    shifted = np.concatenate([x[..., 1:_ORDER], u[..., None]], axis=-1)
    return drift(x, arm, scale) + arm.input_gains * shifted


def leader_rhs(x0: ArrayLike, u0: float, arm: ArmParameters) -> np.ndarray:
    """The leader (§4): ``ẋ_0 = model(x_0, u_0)``, unscaled and undisturbed; shape (3,).

    Examples
    --------
    Hanging at rest needs no input.

    >>> leader_rhs([0.0, 0.0, 0.0], 0.0, ArmParameters()).tolist()
    [0.0, 0.0, 0.0]
    """
    x0 = np.asarray(x0, dtype=float)
    if x0.shape != (_ORDER,):
        raise DimensionError("x0", f"expected shape (3,) (the leader's state), got {x0.shape}")
    return model(x0, np.asarray(u0, dtype=float), arm)


def _rows(name: str, value: ArrayLike, shape: tuple[int, ...], rows: str) -> np.ndarray:
    array = np.asarray(value, dtype=float)
    if array.shape != shape:
        raise DimensionError(name, f"expected shape {shape} ({rows}), got {array.shape}")
    return array


def follower_model(x: ArrayLike, u: ArrayLike, s: ArrayLike, arm: ArmParameters) -> np.ndarray:
    """``f_ij + g_ij x_{i,j+1}`` (``x_{i4} = u_i``), shape (N, 3): the model term of the FTDO (7)–(8).

    Parameters
    ----------
    x : array_like, shape (N, 3)
    u : array_like, shape (N,)
    s : array_like, shape (N,)
        The scales ``s_i`` (:data:`FOLLOWER_SCALES`).
    arm : ArmParameters
    """
    x = _states("x", x, _ORDER)
    if x.ndim != 2 or x.shape[1] != _ORDER:
        raise DimensionError("x", f"expected shape (N, 3) (one row per follower), got {x.shape}")
    n = x.shape[0]
    return model(x, _rows("u", u, (n,), "one input per follower"), arm, _rows("s", s, (n,), "one scale per follower"))


def follower_rhs(x: ArrayLike, u: ArrayLike, d: ArrayLike, s: ArrayLike, arm: ArmParameters) -> np.ndarray:
    """The followers (§4): ``ẋ_ij = s_i f_j + g_j x_{i,j+1} + d_ij``, shape (N, 3).

    Parameters
    ----------
    x : array_like, shape (N, 3)
    u : array_like, shape (N,)
    d : array_like, shape (N, 3)
        Disturbances ``d_i1, d_i2, d_i3`` (:func:`disturbance`).
    s : array_like, shape (N,)
    arm : ArmParameters

    Examples
    --------
    >>> follower_rhs([[0.0, 0.0, 0.0]], [0.0], [[1.0, 2.0, 3.0]], [0.1], ArmParameters()).tolist()
    [[1.0, 2.0, 3.0]]
    """
    nominal = follower_model(x, u, s, arm)
    return nominal + _rows("d", d, nominal.shape, "one row of three disturbances per follower")


def leader_functions(arm: ArmParameters) -> tuple[Callable[[int, np.ndarray], np.ndarray],
                                                Callable[[int, np.ndarray], float]]:
    """``(f0, g0)`` in the form the DFTO takes: ``f0(k, x̄) = f_k(x̄)``, ``g0(k, x̄) = g_k`` (leader, unscaled).

    Examples
    --------
    >>> f0, g0 = leader_functions(ArmParameters())
    >>> f0(2, np.zeros((5, 2))).shape, g0(3, np.zeros((5, 3)))
    ((5,), 20.0)
    """
    return (lambda k, xbar: f(k, xbar, arm)), (lambda k, xbar: g(k, arm))


#: Triple pole of the leader's tracking law (:func:`leader_input`).
LEADER_POLE = 5.0


def leader_input(x0: ArrayLike, reference: ArrayLike, arm: ArmParameters, *, pole: float = LEADER_POLE) -> np.ndarray:
    r"""Our leader law: feedback linearisation, so that ``y_0 = x_01`` tracks ``x_01d``.

    xiong2025 gives ``x_01d`` but not how the leader, a strict-feedback system driven by ``u_0``,
    follows it.  With ``z = (x_1, x_2, f_2 + x_3/D) = (y, ẏ, ÿ)``,
    ``ż_3 = −(N/D) cos x_1·x_2 − (B/D) z_3 + (f_3 + u_0/M)/D``; setting ``ż_3 = v`` with
    ``v = r''' − 3p(z_3 − r'') − 3p²(z_2 − r') − p³(z_1 − r)`` makes the error obey
    ``(s + p)³ e = 0``.  The default ``p = 5`` settles in about 2 s and keeps the input of the
    start-up transient below the steady-state peak of scenario 1 (48.5 V, reached at 2.8 s; ``p = 10``
    needs 66 V at ``t = 0``).  No disturbance acts on the leader.

    Parameters
    ----------
    x0 : array_like, shape (..., 3)
    reference : array_like, shape (..., 4)
        ``(r, r', r'', r''')`` of ``x_01d`` (:func:`sine_reference`, :func:`filtered_reference`).
    arm : ArmParameters
    pole : float
        ``p > 0``.

    Returns
    -------
    numpy.ndarray, shape (...)
        ``u_0`` [V].

    Examples
    --------
    On the reference the law is its feedforward: holding ``x_1 = π/2`` takes ``u_0 = H N``.

    >>> float(leader_input([math.pi / 2, 0.0, 10.0], [math.pi / 2, 0.0, 0.0, 0.0], ArmParameters()))
    5.0
    """
    if isinstance(pole, bool) or not isinstance(pole, (int, float)) or not math.isfinite(pole) or pole <= 0:
        raise SpecError("pole", f"expected a finite number > 0, got {pole!r}")
    x = _states("x0", x0, _ORDER)
    r = np.asarray(reference, dtype=float)
    if r.shape != x.shape[:-1] + (4,):
        raise DimensionError("reference", f"expected shape {x.shape[:-1] + (4,)} (r, r', r'', r'''), got {r.shape}")
    x1, x2 = x[..., 0], x[..., 1]
    f_value = drift(x, arm)
    z3 = f_value[..., 1] + x[..., 2] / arm.D
    v = r[..., 3] - 3 * pole * (z3 - r[..., 2]) - 3 * pole**2 * (x2 - r[..., 1]) - pole**3 * (x1 - r[..., 0])
    return arm.M * (arm.D * v + arm.N * np.cos(x1) * x2 + arm.B * z3 - f_value[..., 2])


# --- the scenarios of §4 ---------------------------------------------------------------------------

#: ``s_i`` "from 0.1 to 0.5" (§4), followers 1–5.
FOLLOWER_SCALES = (0.1, 0.2, 0.3, 0.4, 0.5)
#: ``B = diag(1, 0, 0, 0, 0)``: only follower 1 hears the leader (stability.xiong2025_example's graph).
PINNING = tuple(float(b) for b in XIONG2025_NETWORK.adjacency[:5, 5])
#: The Laplacian of Fig. 1 (the text lost its minus signs; λ_min(L + B) = 0.1338 confirms them),
#: from the same graph: ``L = L11 − B``.
LAPLACIAN = tuple(tuple(float(v) for v in row) for row in XIONG2025_NETWORK.L11 - np.diag(PINNING))
#: ``(d_i1, d_i2, d_i3) = (10, 2, 1)·sin(πt)`` for every follower, signs as printed (§4).
DISTURBANCE_AMPLITUDES = (10.0, 2.0, 1.0)


def graph() -> tuple[np.ndarray, np.ndarray]:
    """``(adjacency (5, 5), pinning (5,))`` of Fig. 1: ``a_ij = −L_ij`` off the diagonal, ``b_i``.

    Examples
    --------
    >>> a, b = graph()
    >>> a.sum(axis=1).tolist(), round(float(np.linalg.eigvalsh(np.diag(a.sum(1)) - a + np.diag(b))[0]), 4)
    ([2.0, 2.0, 2.0, 3.0, 1.0], 0.1338)
    """
    return np.array(XIONG2025_NETWORK.adjacency[:5, :5]), np.array(PINNING, dtype=float)


def disturbance(t: float, n_followers: int = 5) -> np.ndarray:
    """``d_ij(t)``, shape (n_followers, 3): ``(10, 2, 1)·sin(πt)`` in every row (both scenarios).

    Examples
    --------
    >>> disturbance(0.5, 2).tolist()
    [[10.0, 2.0, 1.0], [10.0, 2.0, 1.0]]
    """
    return np.tile(np.array(DISTURBANCE_AMPLITUDES) * math.sin(math.pi * t), (n_followers, 1))


def sine_reference(t: ArrayLike, amplitude: float = 2.0, frequency: float = 2.25) -> np.ndarray:
    """Scenario 1's ``x_01d = 2 sin(2.25t)`` and its derivatives ``(r, r', r'', r''')``, shape ``(..., 4)``.

    Examples
    --------
    >>> sine_reference(0.0).tolist()
    [0.0, 4.5, -0.0, -22.78125]
    """
    wt = np.asarray(t, dtype=float) * frequency
    a, w = amplitude, frequency
    return np.stack([a * np.sin(wt), a * w * np.cos(wt), -a * w**2 * np.sin(wt), -a * w**3 * np.cos(wt)], axis=-1)


def step_command(t: float, level: float = 1.3, at: float = 3.5) -> float:
    """Scenario 2's command: ``0`` for ``t ≤ 3.5``, ``1.3`` after (keep ``t = 3.5`` on the step grid).

    Examples
    --------
    >>> step_command(3.5), step_command(3.6)
    (0.0, 1.3)
    """
    if np.ndim(t):
        return np.where(np.asarray(t) > at, float(level), 0.0)
    return float(level) if t > at else 0.0


def command_filter_rhs(r: float, t: float) -> float:
    """``ṙ = (c(t) − r)/τ``, ``τ = 0.1``: the filter state ``r`` is ``x_01d`` of scenario 2.

    Examples
    --------
    >>> command_filter_rhs(0.3, 4.0)
    10.0
    """
    return (step_command(t) - r) / COMMAND_FILTER_TIME


def filtered_reference(r: float, t: float) -> np.ndarray:
    """``(r, ṙ, r̈, r⃛)`` of the filtered step, shape (4,): ``ṙ = (c − r)/τ``, ``r̈ = −ṙ/τ``,
    ``r⃛ = ṙ/τ²``.

    Exact away from the step (``c`` is constant there); ``ṙ`` jumps at ``t = 3.5 s``.

    Examples
    --------
    >>> filtered_reference(1.0, 4.0).round(6).tolist()
    [1.0, 3.0, -30.0, 300.0]
    """
    rate = command_filter_rhs(r, t)
    tau = COMMAND_FILTER_TIME
    return np.stack(np.broadcast_arrays(r, rate, -rate / tau, rate / tau**2), axis=-1)


@dataclass(frozen=True, eq=False)
class InitialConditions:
    """Initial states of §4: ``x0`` (3,) the leader, ``x`` (5, 3) the followers, ``xhat`` (5, 3) the DFTO."""

    x0: np.ndarray
    x: np.ndarray
    xhat: np.ndarray


_SIGNS = {"antisymmetric": (-1.0, -1.0, 1.0, 1.0, 1.0), "as_printed": (1.0,) * 5}


def initial_conditions(case: str = "a", *, signs: str = "antisymmetric") -> InitialConditions:
    """Initial conditions (a) and (b) of §4: only ``x_i1`` and ``x̂^i_01`` are nonzero.

    The text prints ``x_i1 = 3, 2, 0, 2, 3`` (a) / ``30, 20, 0, 20, 30`` (b) and
    ``x̂^i_01 = 2, 1, 0, 1, 2`` / ``20, 10, 0, 10, 20``.  It lost every minus sign elsewhere
    (the Laplacian, Theorem 1's ``ε``), and magnitudes mirrored about follower 3's zero read as a
    spread on both sides of the leader (at 0): ``signs="antisymmetric"`` (default) gives
    ``−3, −2, 0, 2, 3``, five distinct outputs, each estimate between its follower and the leader.
    ``signs="as_printed"`` keeps all positive (followers 1 and 5, 2 and 4 then start together).
    The figures are not in the text, so neither reading can be checked against them.

    Examples
    --------
    >>> ic = initial_conditions("b")
    >>> ic.x[:, 0].tolist(), ic.xhat[:, 0].tolist(), ic.x0.tolist()
    ([-30.0, -20.0, 0.0, 20.0, 30.0], [-20.0, -10.0, 0.0, 10.0, 20.0], [0.0, 0.0, 0.0])
    """
    if case not in ("a", "b"):
        raise SpecError("case", f"expected 'a' or 'b', got {case!r}")
    if signs not in _SIGNS:
        raise SpecError("signs", f"expected one of {', '.join(_SIGNS)}, got {signs!r}")
    scale = 1.0 if case == "a" else 10.0
    sign = np.array(_SIGNS[signs])
    x, xhat = np.zeros((5, _ORDER)), np.zeros((5, _ORDER))
    x[:, 0] = scale * sign * np.array([3.0, 2.0, 0.0, 2.0, 3.0])
    xhat[:, 0] = scale * sign * np.array([2.0, 1.0, 0.0, 1.0, 2.0])
    arrays = (np.zeros(_ORDER), x, xhat)
    for a in arrays:
        a.setflags(write=False)
    return InitialConditions(*arrays)
