r"""The Lyapunov function of kang2025 along a run (:mod:`sims.bipartite_switching`), and the fitted ideal weights.

* :func:`lyapunov_v1` — ``V1`` (33) at every sample, with the recorded active topology;
* :class:`IdealWeights`, :func:`fit_ideal_weights` — least-squares weights ``θ*`` over the run, standing in
  for the paper's unknown ideal weights, and the measured ``θ_max``, ``ϵ_max`` they imply;
* :func:`lyapunov_v` — ``V = V1 + V2`` (34), ``V2`` measured against the fitted weights;
* :func:`residual_entry_time` — entry into a certificate's residual set ``{V ≤ level}``.

``run`` may be any object with the arrays used (a :class:`~sims.bipartite_switching.BipartiteRun` or a
stand-in).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from sims._bipartite_run import finite_or_none, scenario_errors
from sims.bipartite_switching import BipartiteScenario
from sims._arrays import time_array
from stability._checks import finite_number, readonly
from stability.errors import DimensionError, SpecError
from stability.kang2025_xi import xi_matrices

__all__ = [
    "lyapunov_v1",
    "IdealWeights",
    "fit_ideal_weights",
    "lyapunov_v",
    "residual_entry_time",
]


def lyapunov_v1(run: Any, scenario: BipartiteScenario) -> np.ndarray:
    r"""``V1 = ½ Σ_c η_cᵀ Ξσ η_c`` (kang2025 (33)) at every sample, ``η_c = [p̃_{·c}; ṽ_{·c}] ∈ R^{2N}``.

    ``Ξσ = xi_matrices(Y L Y, α, β).xi`` of the recorded active topology ``σ = run.topology``: ``p̃ = Y e``
    is gauged, and ``Ξ(L)`` on the un-gauged ``e`` equals ``Ξ(Y L Y)`` on ``p̃`` (``Y² = I``). At a switching
    sample the new ``Ξσ`` is used, as is the new ``p̃``.

    Examples
    --------
    One follower (``L = [[1]]``, ``α = 1``, ``β = 2``: ``Ξ = [[4, 1], [1, 2]]``), ``p̃ = (1, 0)``, ``ṽ = (1, 1)``:

    >>> from types import SimpleNamespace
    >>> from sims.bipartite_laws import BipartiteGains, kang2025_rbf
    >>> from stability.network import Network
    >>> gains = BipartiteGains(alpha=1.0, beta=2.0, a=0.5, b=1.5, kappa=(1, 1, 1, 1, 1, 1), nu=1.0, rho=1.0,
    ...                        sign_gain=0.0)
    >>> s = BipartiteScenario(topologies=(Network.from_edges([[1, 2, 1.0]], n_followers=1, n_leaders=1),),
    ...                       dwell_time=1.0, gains=gains, rbf=kang2025_rbf(), amplitude=np.zeros((1, 2)),
    ...                       frequency=np.zeros((1, 2)), p0=np.zeros((2, 2)), v0=np.zeros((2, 2)),
    ...                       leader_input=lambda t: np.zeros(2))
    >>> run = SimpleNamespace(t=np.array([0.0]), p_error=np.array([[[1.0, 0.0]]]),
    ...                       v_error=np.array([[[1.0, 1.0]]]), topology=np.array([0]))
    >>> lyapunov_v1(run, s).tolist()  # ½(4 + 2 + 2) + ½·2
    [5.0]
    """
    t, p, v = scenario_errors(run, scenario)
    index = np.asarray(run.topology)
    if index.shape != t.shape or index.dtype.kind not in "iu" \
            or index.min() < 0 or index.max() >= len(scenario.topologies):
        raise DimensionError("run.topology", f"expected {t.size} indices in [0, {len(scenario.topologies)}), "
                                             f"got shape {index.shape}, dtype {index.dtype}")
    eta = np.concatenate([p, v], axis=1)  # (T, 2N, n)
    g = scenario.gains
    values = np.empty(t.size)
    for sigma in np.unique(index):
        L, _, Y, _ = scenario.blocks(int(sigma))
        xi = xi_matrices(Y[:, None] * L * Y[None, :], g.alpha, g.beta).xi
        rows = index == sigma
        values[rows] = 0.5 * np.einsum("tac,ab,tbc->t", eta[rows], xi, eta[rows])
    return values


@dataclass(frozen=True)
class IdealWeights:
    """Least-squares weights ``θ*_i`` (``theta``, (N, m, n), read-only) of one run and the measured constants.

    kang2025 assumes ideal weights with ``‖θ_i‖_F ≤ θ_max`` (Assumption 5) and ``‖g_i − θ_iᵀδ_i‖ ≤ ϵ_max``
    (Assumption 6) but never gives them; these are the best constant fit over the recorded samples, so
    ``theta_norm_max`` and ``epsilon_max`` are this run's values of those constants, not the paper's.
    """

    theta: np.ndarray
    theta_norm_max: float
    epsilon_max: float
    samples: int
    ridge: float

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready summary (without the weights)."""
        return {"theta_norm_max": finite_or_none(self.theta_norm_max),
                "epsilon_max": finite_or_none(self.epsilon_max), "samples": self.samples, "ridge": self.ridge}


def _activations(run: Any, scenario: BipartiteScenario, t: np.ndarray) -> np.ndarray:
    N = scenario.n_followers
    p, v = np.asarray(run.p, dtype=float), np.asarray(run.v, dtype=float)
    if p.shape[:2] != (t.size, scenario.p0.shape[0]) or v.shape != p.shape:
        raise DimensionError("run.p", f"expected shape (T={t.size}, N+M={scenario.p0.shape[0]}, n) for p and v, "
                                      f"got {p.shape} and {v.shape}")
    return scenario.rbf.activations_over(t, np.concatenate([p[:, :N], v[:, :N]], axis=2))  # (T, N, m)


def fit_ideal_weights(run: Any, scenario: BipartiteScenario, *, ridge: float = 1e-8) -> IdealWeights:
    r"""Per follower, ``θ*_i = argmin (1/T) Σ_t ‖g_i(t) − θ_iᵀδ_i(t)‖² + ridge ‖θ_i‖_F²`` over the T samples.

    ``δ_i(t) = scenario.rbf.activations(t, hstack(p_F, v_F))[i]`` and ``g_i = run.uncertainty``. The ridge
    is per sample (the data term is a mean), so its meaning does not change with ``record_every``;
    ``ridge = 0`` gives the minimum-norm least-squares solution.

    The ideal weights are not unique: the wide Gaussian units of kang2025 are nearly collinear, so a much
    smaller residual can be bought with a much larger ``‖θ‖_F`` (on a 1 s toy run, ridge 1e-4 … 1e-12 moves
    ``theta_norm_max`` from 0.9 to 1.5e3 and ``epsilon_max`` only from 0.030 to 0.015). The pair
    ``(theta_norm_max, epsilon_max)`` is one point of that trade-off, chosen by ``ridge``.

    Examples
    --------
    With ``g ≡ 0`` the fit is ``θ* = 0`` and the measured constants vanish:

    >>> from types import SimpleNamespace
    >>> from sims.bipartite_laws import BipartiteGains, kang2025_rbf
    >>> from stability.network import Network
    >>> gains = BipartiteGains(alpha=1.0, beta=2.0, a=0.5, b=1.5, kappa=(1, 1, 1, 1, 1, 1), nu=1.0, rho=1.0,
    ...                        sign_gain=0.0)
    >>> s = BipartiteScenario(topologies=(Network.from_edges([[1, 2, 1.0]], n_followers=1, n_leaders=1),),
    ...                       dwell_time=1.0, gains=gains, rbf=kang2025_rbf(), amplitude=np.zeros((1, 2)),
    ...                       frequency=np.zeros((1, 2)), p0=np.zeros((2, 2)), v0=np.zeros((2, 2)),
    ...                       leader_input=lambda t: np.zeros(2))
    >>> run = SimpleNamespace(t=np.array([0.0, 1.0]), p=np.ones((2, 2, 2)), v=np.zeros((2, 2, 2)),
    ...                       uncertainty=np.zeros((2, 1, 2)))
    >>> w = fit_ideal_weights(run, s)
    >>> w.theta.shape, w.theta_norm_max, w.epsilon_max
    ((1, 13, 2), 0.0, 0.0)
    """
    if not isinstance(scenario, BipartiteScenario):
        raise SpecError("scenario", f"expected a BipartiteScenario, got {type(scenario).__name__}")
    lam = finite_number(ridge, "ridge", low=0.0, low_open=False)
    t = time_array(run.t)
    delta = _activations(run, scenario, t)  # (T, N, m)
    g = np.asarray(run.uncertainty, dtype=float)
    N, n, m = scenario.n_followers, scenario.n, scenario.rbf.neurons
    if g.shape != (t.size, N, n):
        raise DimensionError("run.uncertainty", f"expected shape (T={t.size}, N={N}, n={n}), got {g.shape}")
    theta = np.empty((N, m, n))
    # the ridge as extra rows √λ I: lstsq on the stacked system avoids squaring the condition number
    prior = math.sqrt(lam * t.size) * np.eye(m)
    for i in range(N):
        A = np.vstack([delta[:, i, :], prior])
        b = np.vstack([g[:, i, :], np.zeros((m, n))])
        theta[i] = np.linalg.lstsq(A, b, rcond=None)[0]
    residual = g - np.einsum("tim,imc->tic", delta, theta)
    return IdealWeights(theta=readonly(theta), theta_norm_max=float(np.linalg.norm(theta, axis=(1, 2)).max()),
                        epsilon_max=float(np.linalg.norm(residual, axis=2).max()), samples=int(t.size),
                        ridge=lam)


def lyapunov_v(run: Any, scenario: BipartiteScenario, ideal: IdealWeights) -> np.ndarray:
    r"""``V = V1 + V2``, ``V2 = (1/(2ν)) Σ_i ‖θ*_i − θ̂_i(t)‖_F²`` (kang2025 (34), ``σ`` there is ``ν``).

    ``θ*`` are fitted weights (:func:`fit_ideal_weights`), so ``V2`` is a measurement, not the paper's.

    Raises
    ------
    SpecError
        If the scenario's law has no adaptation gain ``ν`` (the comparison law: no ``V2``), field
        ``scenario.gains``.
    DimensionError
        If ``ideal.theta`` (field ``ideal.theta``) or ``run.theta`` does not match ``(N, m, n)``.
    """
    nu = getattr(scenario.gains, "nu", None)
    if nu is None:
        raise SpecError("scenario.gains", f"expected the neuroadaptive law's gains (ν defines V2), got "
                                          f"{type(scenario.gains).__name__}")
    v1 = lyapunov_v1(run, scenario)
    theta_hat = np.asarray(run.theta, dtype=float)
    star = np.asarray(ideal.theta, dtype=float)
    shape = (scenario.n_followers, scenario.rbf.neurons, scenario.n)
    if star.shape != shape:
        raise DimensionError("ideal.theta", f"expected shape {shape}, got {star.shape}")
    if theta_hat.shape != (v1.size,) + shape:
        raise DimensionError("run.theta", f"expected shape {(v1.size,) + shape}, got {theta_hat.shape}")
    return v1 + np.sum((star[None] - theta_hat) ** 2, axis=(1, 2, 3)) / (2.0 * nu)


def residual_entry_time(t: Any, values: Any, level: float) -> float:
    """The earliest recorded time after which ``values ≤ level`` at every later sample.

    ``t[0]`` if always, ``math.inf`` if the last sample is above. No interpolation: the answer is a sample time.

    Examples
    --------
    >>> residual_entry_time([0.0, 1.0, 2.0, 3.0], [5.0, 0.5, 2.0, 0.1], 1.0)
    3.0
    >>> residual_entry_time([0.0, 1.0], [0.5, 0.5], 1.0), residual_entry_time([0.0, 1.0], [0.5, 2.0], 1.0)
    (0.0, inf)
    """
    times = time_array(t)
    x = np.asarray(values, dtype=float)
    if x.shape != times.shape:
        raise DimensionError("values", f"expected shape {times.shape} (one per time), got {x.shape}")
    bound = finite_number(level, "level")
    above = np.flatnonzero(~(x <= bound))  # NaN counts as above
    if above.size == 0:
        return float(times[0])
    return math.inf if above[-1] == times.size - 1 else float(times[above[-1] + 1])
