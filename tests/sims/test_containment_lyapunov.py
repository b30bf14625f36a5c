"""The certificate's LKF along simulated runs (sims/containment_lyapunov.py).

* Along the linear part (H ≡ 0, g ≡ 0) of a verified certificate's closed loop, V(t) and e^{2αt}V(t)
  are non-increasing: the check that ties the certificate's matrices to the simulation;
* V(0) for the constant initial history against its closed form;
* gains the certificate does not cover (open loop of the oscillator) make V grow;
* errors name the field.
"""

import dataclasses
import math
import tomllib

import numpy as np
import pytest

from lmi_design.designs.containment_delay import ContainmentDelaySpec, certify_gains, structure_for
from lmi_design.lkf import lyapunov_matrix
from lmi_design.registry import example_text
from sims.containment import simulate_containment
from sims.containment_delay import scenario_from_certificate
from sims.containment_lyapunov import error_coordinates, linear_part, lyapunov_trace
from sims.containment_plots import plot_lyapunov
from stability.errors import SpecError

# one certification of the printed gains (~4 s) for the module: the full suite runs it, the fast loop does not
pytestmark = pytest.mark.slow

PRINTED_G1 = [[0.0194, 0.0383]]
PRINTED_G2 = [[-0.0768], [0.3482]]


@pytest.fixture(scope="module")
def printed_certificate():
    spec = ContainmentDelaySpec.from_dict(tomllib.loads(example_text("containment-delay", "zhou2025")))
    return certify_gains(spec, PRINTED_G1, PRINTED_G2, solver="cvxopt-direct")


@pytest.fixture(scope="module")
def linear_run(printed_certificate):
    scenario, _ = scenario_from_certificate(printed_certificate)
    return simulate_containment(linear_part(scenario), dt=0.01, t_end=15.0)


def test_lkf_is_non_increasing_along_the_linear_part(printed_certificate, linear_run) -> None:
    trace = lyapunov_trace(printed_certificate, linear_run)
    assert trace.value[0] > 0 and np.all(trace.value > 0)
    # strictly decreasing at every step (not just up to the quadrature tolerance)
    assert trace.largest_increase() < 0
    assert trace.largest_weighted_increase() < 0
    assert trace.value[-1] < 1e-3 * trace.value[0]


def test_initial_value_closed_form(printed_certificate, linear_run) -> None:
    # constant history: V(0) = β0ᵀ[P + Σ_i S_i (1 − e^{−2αh_i})/(2α)]β0 and no R part (β̇ = 0 before 0)
    spec = ContainmentDelaySpec.from_dict(printed_certificate.problem)
    structure = structure_for(spec.plant, spec.options.lyapunov)
    values = printed_certificate.decision
    beta0 = error_coordinates(linear_run, spec.plant.network)[0]
    size, alpha = beta0.size, spec.options.decay
    matrix = lyapunov_matrix(values, "P", size, structure=structure)
    for i, h in enumerate((spec.plant.tau2, spec.plant.tau1)):
        matrix = matrix + lyapunov_matrix(values, f"S{i + 1}", size, structure=structure) * (
            -math.expm1(-2 * alpha * h) / (2 * alpha))
    trace = lyapunov_trace(printed_certificate, linear_run)
    # trapezoid rule on e^{2αs}: relative error ≈ (2α dt)²/12 ≈ 1.3e-8 at α = 0.02, dt = 0.01
    assert trace.value[0] == pytest.approx(beta0 @ matrix @ beta0, rel=1e-7)
    assert trace.double_integrals[0] == 0.0


def test_error_coordinates_are_the_run_hull_deviation(printed_certificate, linear_run) -> None:
    spec = ContainmentDelaySpec.from_dict(printed_certificate.problem)
    beta = error_coordinates(linear_run, spec.plant.network)
    M, n = spec.plant.M, spec.plant.n
    e = beta[:, :M * n].reshape(-1, M, n)
    assert np.allclose(np.linalg.norm(e, axis=2), linear_run.hull_deviation, rtol=1e-12, atol=1e-12)
    observer = beta[:, M * n:].reshape(-1, M, n)
    assert np.allclose(np.linalg.norm(observer, axis=2), linear_run.observer_error, rtol=1e-10, atol=1e-12)


def test_gains_outside_the_certificate_make_v_grow(printed_certificate) -> None:
    # Feedback far beyond the certified gains destabilises the delayed loop: V must rise somewhere.
    scenario, _ = scenario_from_certificate(printed_certificate)
    wild = dataclasses.replace(linear_part(scenario), G1=[[-5.0, -5.0]], G2=[[5.0], [5.0]])
    run = simulate_containment(wild, dt=0.01, t_end=5.0)
    assert lyapunov_trace(printed_certificate, run).largest_increase() > 1e-3


def test_plot_and_validation(printed_certificate, linear_run, tmp_path) -> None:
    path = plot_lyapunov(lyapunov_trace(printed_certificate, linear_run), tmp_path / "lyapunov.png")
    assert path.stat().st_size > 0
    with pytest.raises(SpecError, match="design"):
        lyapunov_trace(printed_certificate.replace(design="delay-stability"), linear_run)
    coarse = simulate_containment(linear_part(scenario_from_certificate(printed_certificate)[0]), dt=0.01,
                                  t_end=1.0, record_every=3)
    with pytest.raises(SpecError, match="run"):
        lyapunov_trace(printed_certificate, coarse)
