r"""The certificate's Lyapunov–Krasovskii functional evaluated along a simulated containment run.

This ties a ``containment-delay`` certificate to the simulation: the functional whose derivative the
verified LMI bounds (docs/derivations/lkf.md (3) with the decay weights of (10)),

.. math::
    V(t) = \beta^\top P \beta
         + \sum_i \int_{t-h_i}^{t} e^{2\alpha(s-t)} \beta^\top S_i \beta \, ds
         + \sum_i h_i \int_{-h_i}^{0}\!\int_{t+\theta}^{t} e^{2\alpha(s-t)}
           \dot\beta^\top R_i \dot\beta \, ds\, d\theta ,

with delays ``(h_1, h_2) = (τ2, τ1)`` and ``β = (e, φ̃)`` the hull deviation and observer error of
docs/derivations/containment_delay.md (C3) for a certificate of the full condition, or
``β_k = (e_k, φ_k)`` agent by agent with ``P`` acting on each agent's block (``V = Σ_k V_k``,
docs/derivations/containment_scaled.md (S4)) for a scaled one, computed here from the agents' and
observers' states alone. The double integral is written as the single integral
``h_i ∫_{t−h_i}^{t} (s − t + h_i) e^{2α(s−t)} β̇ᵀR_iβ̇ ds`` (order of integration exchanged).

``β̇`` is taken from the recorded trajectory by second-order differences, not from the certificate's
closed-loop matrices, so the check does not reuse the model it checks. The initial history is
constant (the simulation engine's), so ``β(s) = β(0)`` and ``β̇(s) = 0`` for ``s < 0``.

Along the *linear part* (``H ≡ 0``, no nonlinearity, hence ``d ≡ 0``), ``Φ ≺ 0`` proves
``V̇ ≤ −2αV``: both ``V(t)`` and ``e^{2αt}V(t)`` are non-increasing. With the nonlinearity or the
uncertainty switched on the statement is ``V̇ + 2αV ≤ γ‖d‖²`` instead.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.integrate import cumulative_trapezoid

from sims.containment import ContainmentRun, ContainmentScenario, error_vectors
from stability.errors import SpecError
from stability.network import Network

__all__ = ["LyapunovTrace", "error_coordinates", "linear_part", "lyapunov_trace"]


@dataclass(frozen=True)
class LyapunovTrace:
    """``V(t)`` of a certificate along a run, and its parts.

    Attributes
    ----------
    t : (T,) recorded times.
    value : (T,) ``V(t)``.
    quadratic : (T,) ``βᵀPβ``.
    single_integrals, double_integrals : (T,) the ``S_i`` and ``R_i`` parts, summed over the delays.
    decay : float
        ``α`` of the certificate: ``e^{2αt}V(t)`` is non-increasing along the linear part.
    """

    t: np.ndarray
    value: np.ndarray
    quadratic: np.ndarray
    single_integrals: np.ndarray
    double_integrals: np.ndarray
    decay: float

    def largest_increase(self) -> float:
        """``max_k (V(t_{k+1}) − V(t_k)) / V(0)``: ≤ 0 (up to quadrature error) when V is non-increasing."""
        return float(np.max(np.diff(self.value)) / self.value[0]) if self.value[0] > 0 else 0.0

    def largest_weighted_increase(self) -> float:
        """The same for ``e^{2αt}V(t)``, which the certificate proves non-increasing along the linear part."""
        weighted = np.exp(2 * self.decay * self.t) * self.value
        return float(np.max(np.diff(weighted)) / weighted[0]) if weighted[0] > 0 else 0.0


def error_coordinates(run: ContainmentRun, network: Network, *, formulation: str = "full") -> np.ndarray:
    """``β(t)`` of every recorded time in the coordinates of a certificate's ``formulation`` (shape ``(T, 2Mn)``).

    ``full``: ``(e, φ̃)`` — all hull deviations, then all observer errors; ``scaled``: ``(e_k, φ_k)``
    agent by agent (the observers' own states). ``e = x_F − (W ⊗ I)x_L`` with ``W = −L11⁻¹L12``,
    ``ε = (L11 ⊗ I)e``, ``φ̃ = ε − φ`` (derivation (C3)), from the run's states, by the same
    :func:`sims.containment.error_vectors` that gives the run its hull deviations.
    """
    M = network.n_followers
    if run.x.shape[1] != network.n_agents or run.phi.shape[1] != M:
        raise SpecError("run", f"expected {M} followers and {network.n_leaders} leaders, got states of shape "
                               f"{run.x.shape} and observers {run.phi.shape}")
    eps, e = error_vectors(run.x, network)
    T = run.t.size
    if formulation == "scaled":
        return np.concatenate([e, run.phi], axis=2).reshape(T, -1)
    if formulation != "full":
        raise SpecError("formulation", f"expected 'full' or 'scaled', got {formulation!r}")
    return np.concatenate([e.reshape(T, -1), (eps - run.phi).reshape(T, -1)], axis=1)


def _quadratic(vectors: np.ndarray, matrix: np.ndarray) -> np.ndarray:
    # xᵀ X x for every row; a matrix of one agent's size acts on every agent's block (I ⊗ X, never formed)
    T, size = vectors.shape
    block = matrix.shape[0]
    if block == size:
        return np.einsum("ti,ij,tj->t", vectors, matrix, vectors)
    blocks = vectors.reshape(T, size // block, block)
    return np.einsum("tki,ij,tkj->t", blocks, matrix, blocks)


def _window_integral(t: np.ndarray, grid: np.ndarray, integrand: np.ndarray, h: float) -> np.ndarray:
    # ∫_{t−h}^{t} f = C(t) − C(t − h), C the trapezoid-rule primitive on ``grid`` (linear between nodes).
    primitive = cumulative_trapezoid(integrand, grid, initial=0.0)
    return np.interp(t, grid, primitive) - np.interp(t - h, grid, primitive)


def lyapunov_trace(certificate: Any, run: ContainmentRun) -> LyapunovTrace:
    """Evaluate the certificate's functional ``V`` along ``run`` (module docstring).

    Parameters
    ----------
    certificate : lmi_design.certificate.Certificate
        A ``containment-delay`` certificate (its ``decision`` holds P, S_i, R_i).
    run : ContainmentRun
        A run of the certificate's agents and graph, recorded at every step (uniform times from 0).

    Returns
    -------
    LyapunovTrace

    Raises
    ------
    SpecError
        For another design's certificate, or a run of other dimensions or with non-uniform times.
    """
    from lmi_design.designs.containment_delay import ContainmentDelaySpec, formulation_for

    if getattr(certificate, "design", None) != "containment-delay":
        raise SpecError("design", f"expected a 'containment-delay' certificate, got {getattr(certificate, 'design', None)!r}")
    spec = ContainmentDelaySpec.from_dict(certificate.problem)
    plant = spec.plant
    form = formulation_for(plant, spec.options, certificate.decision)
    beta = error_coordinates(run, plant.network, formulation=form.name)
    t = np.asarray(run.t, dtype=float)
    steps = np.diff(t)
    if t[0] != 0.0 or t.size < 3 or not np.allclose(steps, steps[0], rtol=1e-9, atol=0.0):
        raise SpecError("run", "expected uniform recorded times from 0 (record_every=1)")
    dt = float(steps[0])
    size = beta.shape[1]
    values = {name: np.asarray(value, dtype=float) for name, value in certificate.decision.items()}
    P = form.lyapunov(values, "P")
    delays = (plant.tau2, plant.tau1)
    alpha = spec.options.decay
    # Prepend the constant history on a grid of the same step, far enough back for the longest delay.
    # β̇ jumps at 0 (from the constant history's 0), so its grid repeats t = 0 with the value 0 on the
    # left: the trapezoid rule then integrates nothing across the jump.
    history = int(np.ceil(max(delays) / dt)) + 1
    t_past = dt * np.arange(-history, 0)
    t_S = np.concatenate([t_past, t])
    beta_ext = np.concatenate([np.repeat(beta[:1], history, axis=0), beta])
    t_R = np.concatenate([t_past, [0.0], t])
    beta_dot = np.gradient(beta, t, axis=0, edge_order=2)
    beta_dot[0] = (beta[1] - beta[0]) / dt  # one-sided at the jump
    beta_dot_ext = np.concatenate([np.zeros((history + 1, size)), beta_dot])
    quadratic = _quadratic(beta, P)
    decay_factor = np.exp(-2 * alpha * t)  # e^{2α(s−t)} = e^{2αs} e^{−2αt}
    single = np.zeros_like(t)
    double = np.zeros_like(t)
    for i, h in enumerate(delays):
        S, R = form.lyapunov(values, f"S{i + 1}"), form.lyapunov(values, f"R{i + 1}")
        f_S = np.exp(2 * alpha * t_S) * _quadratic(beta_ext, S)
        f_R = np.exp(2 * alpha * t_R) * _quadratic(beta_dot_ext, R)
        single += decay_factor * _window_integral(t, t_S, f_S, h)
        # h ∫ (s − t + h) w(s) g(s) ds = h [∫ s w g − (t − h) ∫ w g]
        double += h * decay_factor * (_window_integral(t, t_R, t_R * f_R, h) - (t - h) * _window_integral(t, t_R, f_R, h))
    value = quadratic + single + double
    return LyapunovTrace(t, value, quadratic, single, double, float(alpha))


def linear_part(scenario: ContainmentScenario) -> ContainmentScenario:
    """The scenario without uncertainty (``H ≡ 0``) and without the nonlinearity (``g ≡ 0``)."""
    return dataclasses.replace(scenario, uncertainty=None, nonlinearity=np.zeros_like)
