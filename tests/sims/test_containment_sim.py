"""Tests of the zhou2025 containment scenario (sims.containment) and its figures.

References, all independent of sims.history and of the vectorised right-hand side:

* the agents (1) and the protocol (2) written agent by agent with Python loops (``agent_derivative``);
* a method-of-steps integrator: SciPy's DOP853 (tight tolerances) on the intervals
  ``[j·h, (j + 1)·h]``, ``h = gcd(τ1, τ2) = 0.05``, with the delayed states taken from the dense
  output of the earlier intervals — the breaking points fall on interval ends, so every solve is of
  a smooth ODE;
* the closed loop of lmi_design.containment (the certificate's model) in (e, φ̃) coordinates.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from lmi_design.containment import ContainmentPlant, closed_loop
from sims.containment import (
    ContainmentRun,
    ContainmentScenario,
    containment_metrics,
    containment_rhs,
    default_step,
    simulate_containment,
    zhou2025_nonlinearity,
    zhou2025_uncertainty,
)
from sims.containment_plots import plot_containment_figures, plot_hull_comparison, plot_snapshots
from stability.errors import DimensionError, SpecError
from stability.network import Network

# --- the zhou2025 example (as read in docs/reconstruction/zhou2025.md) --------------------------------

L11_TEXT = ("2 0 0 0 0 0 0 1 1 3 0 0 0 0 1 0 0 1 3 0 0 0 0 0 0 0 1 2 0 0 0 0 0 0 0 1 2 0 0 0 0 0 1 0 1 2 0 0 "
            "0 1 0 0 0 1 2 0 1 0 0 0 0 0 1 2")
L12_TEXT = "1 0 0 0 1 0 0 1 1 0 0 1 0 0 1 0 0 0 0 0 0 0 0 0"
PAPER_G1 = [[0.0194, 0.0383]]
PAPER_G2 = [[-0.0768], [0.3482]]
PAPER_X0 = np.array([[6, 3], [-5, 4], [4, -6], [-3, -5], [7, 1], [-6, -2], [2, 7], [1, -7], [3, 3], [-3, 3], [0, -4]],
                    dtype=float)


def paper_network() -> Network:
    """The paper's 8-follower / 3-leader graph (the logic of tests/lmi_design/conftest.py)."""
    magnitudes = np.array(L11_TEXT.split(), dtype=float).reshape(8, 8)
    L11 = np.where(np.eye(8, dtype=bool), magnitudes, -magnitudes)
    L12 = -np.array(L12_TEXT.split(), dtype=float).reshape(8, 3)
    adjacency = np.zeros((11, 11))
    adjacency[:8, :8] = -L11 + np.diag(np.diag(L11))
    adjacency[:8, 8:] = -L12
    return Network.from_adjacency(adjacency, n_followers=8)


def small_network() -> Network:
    """Followers 1, 2 and leaders 3, 4; the followers also hear each other (L3 ≠ 0)."""
    return Network.from_edges([[1, 3, 1.0], [1, 2, 0.5], [2, 4, 1.5], [2, 1, 0.8]], n_followers=2, n_leaders=2)


def plant(network: Network, **overrides) -> ContainmentPlant:
    values = dict(A=[[-1.0, 1.6], [-1.6, 0.0]], B=[[1.0], [2.0]], C=[[1.0, 1.0]], D=0.1 * np.eye(2),
                  E=2 * np.eye(2), F1=0.05 * np.eye(2), F2=[[0.05], [0.05]], lipschitz=0.5, tau1=0.2, tau2=0.35,
                  network=network)
    values.update(overrides)
    return ContainmentPlant(**values)


def small_scenario(**overrides) -> ContainmentScenario:
    values = dict(plant=plant(small_network()), G1=[[-0.4, -0.3]], G2=[[0.3], [0.5]],
                  x0=[[2.0, -1.0], [-1.5, 2.5], [1.0, 1.0], [-1.0, 0.5]], phi0=[[0.3, -0.2], [0.1, 0.4]])
    values.update(overrides)
    return ContainmentScenario(**values)


# --- the independent reference ------------------------------------------------------------------------

def agent_derivative(scenario, t, x, phi, x1, x2, phi2):
    """(ẋ, φ̇) from the model and protocol (2), agent by agent."""
    p = scenario.plant
    net = p.network
    a, M, N = net.adjacency, net.n_followers, net.n_agents
    H = np.zeros((p.E.shape[1],) * 2) if scenario.uncertainty is None else np.asarray(scenario.uncertainty(t))
    A_bar, B_bar = p.A + p.E @ H @ p.F1, p.B + p.E @ H @ p.F2
    A_obs, B_obs = (A_bar, B_bar) if scenario.observer == "paper" else (p.A, p.B)
    G1, G2, C = scenario.G1, scenario.G2, p.C
    g = scenario.nonlinearity
    x_dot = np.zeros_like(x)
    for k in range(N):
        u = G1 @ phi[k] if k < M else np.zeros(p.m)
        x_dot[k] = A_bar @ x[k] + B_bar @ u + p.D @ np.asarray(g(x1[k][None]))[0]
    phi_dot = np.zeros_like(phi)
    for k in range(M):
        follower_sum = sum(a[k, j] * (phi2[k] - phi2[j]) for j in range(M))
        output_sum = sum(a[k, j] * (C @ x2[k] - C @ x2[j]) for j in range(N))
        phi_dot[k] = A_obs @ phi[k] + B_obs @ G1 @ follower_sum + G2 @ (output_sum - C @ phi[k])
    return x_dot, phi_dot


def method_of_steps(scenario, t_end: float, step: float = 0.05):
    """Dense reference solution z(t) on [0, t_end] (see the module)."""
    p = scenario.plant
    tau1, tau2 = p.tau1, p.tau2
    assert all(abs(tau / step - round(tau / step)) < 1e-12 for tau in (tau1, tau2))
    initial = scenario.pack(scenario.x0, scenario.phi0)
    pieces = []

    def z_at(s):
        if s <= 0.0:
            return initial
        return pieces[min(int(s / step), len(pieces) - 1)](s)

    def f(t, z):
        x, phi = scenario.unpack(z)
        x1, _ = scenario.unpack(z_at(t - tau1))
        x2, phi2 = scenario.unpack(z_at(t - tau2))
        x_dot, phi_dot = agent_derivative(scenario, t, x, phi, x1, x2, phi2)
        return scenario.pack(x_dot, phi_dot)

    z = initial
    for j in range(int(round(t_end / step))):
        solution = solve_ivp(f, (j * step, (j + 1) * step), z, method="DOP853", rtol=1e-12, atol=1e-13,
                             dense_output=True)
        assert solution.success
        pieces.append(solution.sol)
        z = solution.y[:, -1]
    return np.vectorize(z_at, signature="()->(d)")


@pytest.fixture(scope="module", params=["paper", "nominal"])
def reference(request):
    scenario = small_scenario(observer=request.param)
    return scenario, method_of_steps(scenario, 2.0)


# --- (1) accuracy -------------------------------------------------------------------------------------

def test_engine_matches_the_method_of_steps_with_fourth_order(reference):
    scenario, exact = reference
    errors = {}
    for dt in (0.05, 0.025, 0.0125, 0.01):
        run = simulate_containment(scenario, dt=dt, t_end=2.0)
        errors[dt] = float(np.max(np.abs(run.trajectory.x - exact(run.t))))
    orders = [math.log2(errors[a] / errors[b]) for a, b in ((0.05, 0.025), (0.025, 0.0125))]
    assert all(3.7 < order < 4.3 for order in orders), (errors, orders)
    assert errors[0.01] <= 1e-6 and errors[0.0125] <= 1e-6, errors


def test_dense_and_structured_forms_give_the_same_run():
    scenario = ContainmentScenario(plant=plant(paper_network()), G1=PAPER_G1, G2=PAPER_G2, x0=PAPER_X0,
                                   phi0=np.full((8, 2), 0.1))
    from sims.engine import SimulationOptions, simulate

    runs = [simulate(containment_rhs(scenario, form=form), scenario.pack(scenario.x0, scenario.phi0),
                     options=SimulationOptions(dt=0.01, t_end=3.0), tau_max=0.35) for form in ("dense", "structured")]
    np.testing.assert_allclose(runs[0].x, runs[1].x, rtol=0, atol=1e-12)


# --- (2) the right-hand side: the protocol, the certificate's closed loop, the leaders -----------------

def random_states(scenario, rng):
    N, M, n = scenario.n_agents, scenario.plant.M, scenario.plant.n
    x, x1, x2 = (3.0 * rng.standard_normal((N, n)) for _ in range(3))
    phi, phi1, phi2 = (rng.standard_normal((M, n)) for _ in range(3))
    return x, phi, x1, phi1, x2, phi2


def evaluate(scenario, form, t, x, phi, x1, phi1, x2, phi2):
    delayed = {scenario.plant.tau1: scenario.pack(x1, phi1), scenario.plant.tau2: scenario.pack(x2, phi2)}
    z_dot = containment_rhs(scenario, form=form)(t, scenario.pack(x, phi), delayed.__getitem__)
    return scenario.unpack(z_dot)


@pytest.mark.parametrize("form", ["dense", "structured"])
@pytest.mark.parametrize("observer", ["paper", "nominal"])
def test_rhs_is_the_protocol_agent_by_agent(form, observer):
    rng = np.random.default_rng(0)
    scenario = ContainmentScenario(plant=plant(paper_network()), G1=rng.standard_normal((1, 2)),
                                   G2=rng.standard_normal((2, 1)), x0=PAPER_X0, observer=observer)
    for _ in range(3):
        t = float(rng.uniform(0.0, 30.0))
        x, phi, x1, phi1, x2, phi2 = random_states(scenario, rng)
        x_dot, phi_dot = evaluate(scenario, form, t, x, phi, x1, phi1, x2, phi2)
        x_ref, phi_ref = agent_derivative(scenario, t, x, phi, x1, x2, phi2)
        np.testing.assert_allclose(x_dot, x_ref, rtol=0, atol=1e-12)
        np.testing.assert_allclose(phi_dot, phi_ref, rtol=0, atol=1e-12)


@pytest.mark.parametrize("form", ["dense", "structured"])
def test_rhs_agrees_with_the_certificates_closed_loop(form):
    """β = (e, φ̃): β̇ from the simulated states = closed_loop(plant, G1, G2) plus the nonlinear terms."""
    rng = np.random.default_rng(1)
    the_plant = plant(paper_network())
    net = the_plant.network
    M = net.n_followers
    G1, G2 = rng.standard_normal((1, 2)), rng.standard_normal((2, 1))
    paper = ContainmentScenario(plant=the_plant, G1=G1, G2=G2, x0=PAPER_X0)
    nominal = ContainmentScenario(plant=the_plant, G1=G1, G2=G2, x0=PAPER_X0, observer="nominal")
    system = closed_loop(the_plant, G1, G2).to_float()  # exact Fractions → float64 for the comparison
    W, L11, L3 = net.containment_weights(), net.L11, net.follower_laplacian
    e_of = lambda s: (s[:M] - W @ s[M:]).ravel()
    eps_of = lambda s: (L11 @ s[:M] + net.L12 @ s[M:]).ravel()
    g = zhou2025_nonlinearity
    for _ in range(3):
        t = float(rng.uniform(0.0, 30.0))
        H = zhou2025_uncertainty(t)
        x, phi, x1, phi1, x2, phi2 = random_states(paper, rng)
        x_dot, phi_dot = evaluate(paper, form, t, x, phi, x1, phi1, x2, phi2)
        simulated = np.concatenate([e_of(x_dot), eps_of(x_dot) - phi_dot.ravel()])

        unc = system.uncertainty
        H_big = np.kron(np.eye(2 * M), H)
        A0 = system.A0 + unc.E @ H_big @ unc.F0
        A2 = system.A_delayed[0] + unc.E @ H_big @ unc.F_delayed[0]
        beta = np.concatenate([e_of(x), eps_of(x) - phi.ravel()])
        beta2 = np.concatenate([e_of(x2), eps_of(x2) - phi2.ravel()])
        w = (g(x1[:M]) - g(W @ x1[M:])).ravel()
        d = (g(W @ x1[M:]) - W @ g(x1[M:])).ravel()  # the Jensen gap on the leaders
        model = A0 @ beta + A2 @ beta2 + system.input_bound.Bw @ (w + d)
        np.testing.assert_allclose(simulated, model, rtol=0, atol=1e-11)

        # the nominal observer lacks exactly ΔA φ_k + ΔB G1 Σ_F a_kj (φ_k − φ_j)(t − τ2)
        _, phi_dot_nominal = evaluate(nominal, form, t, x, phi, x1, phi1, x2, phi2)
        E, F1, F2 = the_plant.E, the_plant.F1, the_plant.F2
        missing = phi @ (E @ H @ F1).T + (L3 @ phi2) @ (E @ H @ F2 @ G1).T
        np.testing.assert_allclose(phi_dot - phi_dot_nominal, missing, rtol=0, atol=1e-12)


@pytest.mark.parametrize("form", ["dense", "structured"])
def test_leaders_follow_the_open_loop(form):
    """Leaders (u = 0): ẋ = (A + ΔA)x + D g(x(t − τ1)), whatever the followers and observers do."""
    rng = np.random.default_rng(2)
    scenario = ContainmentScenario(plant=plant(paper_network()), G1=PAPER_G1, G2=PAPER_G2, x0=PAPER_X0)
    p = scenario.plant
    for _ in range(3):
        t = float(rng.uniform(0.0, 30.0))
        x, phi, x1, phi1, x2, phi2 = random_states(scenario, rng)
        x_dot, _ = evaluate(scenario, form, t, x, phi, x1, phi1, x2, phi2)
        A_bar = p.A + p.E @ zhou2025_uncertainty(t) @ p.F1
        expected = x[8:] @ A_bar.T + zhou2025_nonlinearity(x1[8:]) @ p.D.T
        np.testing.assert_allclose(x_dot[8:], expected, rtol=0, atol=1e-13)
    # over a run: other followers, observers and gains leave the leaders' trajectories unchanged
    other_x0 = PAPER_X0.copy()
    other_x0[:8] = rng.standard_normal((8, 2))
    other = ContainmentScenario(plant=p, G1=[[-0.5, 0.2]], G2=[[0.1], [0.2]], x0=other_x0, phi0=np.ones((8, 2)))
    first, second = (simulate_containment(s, t_end=3.0) for s in (scenario, other))
    np.testing.assert_allclose(first.x[:, 8:], second.x[:, 8:], rtol=0, atol=1e-13)
    assert np.max(np.abs(first.x[:, :8] - second.x[:, :8])) > 0.1


# --- (3) the run's derived signals and the metrics ------------------------------------------------------

@pytest.fixture(scope="module")
def paper_run():
    scenario = ContainmentScenario(plant=plant(paper_network()), G1=PAPER_G1, G2=PAPER_G2, x0=PAPER_X0)
    return scenario, simulate_containment(scenario)


def test_derived_signals(paper_run):
    scenario, run = paper_run
    T = run.t.shape[0]
    assert run.t[-1] == pytest.approx(30.0) and run.metadata["dt"] == pytest.approx(0.01) and T == 3001
    assert run.x.shape == (T, 11, 2) and run.phi.shape == (T, 8, 2)
    for name in ("containment_error", "observer_error", "hull_deviation", "hull_distance"):
        assert getattr(run, name).shape == (T, 8)
        assert not getattr(run, name).flags.writeable
    net = scenario.plant.network
    i = 1234
    eps = net.laplacian[:8] @ run.x[i]
    np.testing.assert_allclose(run.containment_error[i], np.linalg.norm(eps, axis=1), rtol=1e-12)
    np.testing.assert_allclose(run.observer_error[i], np.linalg.norm(eps - run.phi[i], axis=1), rtol=1e-12)
    deviation = run.x[i, :8] - net.containment_weights() @ run.x[i, 8:]
    np.testing.assert_allclose(run.hull_deviation[i], np.linalg.norm(deviation, axis=1), rtol=1e-12)
    leaders = run.x[i, 8:]
    spread = max(np.linalg.norm(a - b) for a in leaders for b in leaders)
    assert run.leader_spread[i] == pytest.approx(spread, rel=1e-12)
    # Σ_i W_ki x_i is a point of the hull, so the distance to the hull is at most ‖e_k‖
    assert np.all(run.hull_distance <= run.hull_deviation + 1e-12)
    assert run.hull_distance[0].max() > 1.0 and run.hull_distance[-1].max() < 1e-2


def test_metrics_of_the_paper_example(paper_run):
    _, run = paper_run
    metrics = containment_metrics(run)
    json.dumps(metrics, allow_nan=False)
    worst = run.hull_distance.max(axis=1)
    assert metrics["max_hull_distance_final"] == worst[-1]
    entry = metrics["hull_entry_time"]
    assert 0.0 < entry < 30.0
    assert np.all(worst[run.t > entry + 1e-9] <= 1e-2) and np.any(worst[run.t < entry] > 1e-2)
    assert metrics["final_containment_error"] == pytest.approx(run.containment_error[-1].max())
    assert metrics["final_observer_error"] == pytest.approx(run.observer_error[-1].max())
    assert metrics["final_hull_deviation"] == pytest.approx(run.hull_deviation[-1].max())
    assert metrics["max_leader_spread"] == pytest.approx(run.leader_spread.max())
    assert metrics["diverged"] is False and metrics["diverged_at"] is None
    assert containment_metrics(run, threshold=1e-6)["hull_entry_time"] is None  # not reached by t = 30


def test_trivially_contained_run():
    """Stationary leaders (A = 0, g = 0, H = 0), followers at their hull points, φ = 0: nothing moves."""
    the_plant = plant(paper_network(), A=np.zeros((2, 2)))
    leaders = np.array([[3.0, 3.0], [-3.0, 3.0], [0.0, -4.0]])
    followers = the_plant.network.containment_weights() @ leaders
    scenario = ContainmentScenario(plant=the_plant, G1=PAPER_G1, G2=PAPER_G2, x0=np.vstack([followers, leaders]),
                                   uncertainty=None, nonlinearity=np.zeros_like)
    run = simulate_containment(scenario, t_end=5.0, record_every=10)
    metrics = containment_metrics(run)
    json.dumps(metrics, allow_nan=False)
    assert metrics["hull_entry_time"] == 0.0
    assert metrics["max_hull_distance"] <= 1e-12 and metrics["max_hull_distance_final"] <= 1e-12
    assert metrics["final_containment_error"] <= 1e-12 and metrics["final_observer_error"] <= 1e-12
    assert metrics["final_hull_deviation"] <= 1e-12
    assert metrics["max_leader_spread"] == pytest.approx(7.615773105863909)  # ‖(3, 3) − (0, −4)‖
    assert run.t.shape == (51,) and not run.diverged


def test_divergence_is_reported_not_raised():
    scenario = small_scenario(G1=[[1.0, 1.0]], G2=[[-5.0], [-5.0]], phi0=np.ones((2, 2)))  # A − G2C unstable
    run = simulate_containment(scenario, t_end=30.0, divergence_threshold=1e6)
    assert run.diverged and run.diverged_at is not None and run.t[-1] == pytest.approx(run.diverged_at)
    metrics = containment_metrics(run)
    json.dumps(metrics, allow_nan=False)
    assert metrics["diverged"] is True and metrics["hull_entry_time"] is None


def test_default_step():
    assert default_step([0.2, 0.35]) == pytest.approx(0.01)
    assert default_step([0.2, 0.1]) == pytest.approx(0.01) and default_step([0.2, 0.75]) == pytest.approx(0.01)
    dt = default_step([0.013, 0.03])  # 0.013/2 puts 0.013 on the grid; 0.03 cannot be (within a factor 2)
    assert dt <= 0.01 and 0.013 / dt == pytest.approx(round(0.013 / dt))
    run = simulate_containment(small_scenario(plant=plant(small_network(), tau2=0.1)), t_end=0.5)
    assert run.metadata["dt"] == pytest.approx(0.01) and run.metadata["observer"] == "paper"


# --- (4) validation -------------------------------------------------------------------------------------

@pytest.mark.parametrize(
    ("overrides", "error", "field"),
    [
        (dict(plant="zhou2025"), SpecError, "plant"),
        (dict(G1=[[1.0, 2.0, 3.0]]), DimensionError, "gains.G1"),
        (dict(G2=[[1.0, 2.0]]), DimensionError, "gains.G2"),
        (dict(G1=[[math.nan, 0.0]]), SpecError, "gains.G1"),
        (dict(x0=np.zeros((3, 2))), DimensionError, "x0"),
        (dict(x0=[[math.nan, 0.0]] * 4), SpecError, "x0"),
        (dict(phi0=np.zeros((4, 2))), DimensionError, "phi0"),
        (dict(phi0=[[0.0, math.inf]] * 2), SpecError, "phi0"),
        (dict(uncertainty=lambda t: 2.0 * np.eye(2)), SpecError, "uncertainty.H"),
        (dict(uncertainty=lambda t: np.eye(3)), DimensionError, "uncertainty.H"),
        (dict(uncertainty=lambda t: [[math.nan, 0.0], [0.0, 0.0]]), SpecError, "uncertainty.H"),
        (dict(uncertainty="sin"), SpecError, "uncertainty.H"),
        (dict(nonlinearity=lambda x: x[:, :1]), DimensionError, "nonlinearity"),
        (dict(nonlinearity=lambda x: np.full_like(x, math.nan)), SpecError, "nonlinearity"),
        (dict(nonlinearity=None), SpecError, "nonlinearity"),
        (dict(observer="luenberger"), SpecError, "observer"),
    ],
)
def test_scenario_validation_names_the_field(overrides, error, field):
    with pytest.raises(error) as info:
        small_scenario(**overrides)
    # the strict reader names the row or entry inside the field (gains.G1[0]: expected 2 numbers, got 3)
    assert info.value.field == field or info.value.field.startswith(field + "[")


def test_default_uncertainty_needs_p_2():
    one_dimensional = plant(small_network(), E=[[1.0], [0.0]], F1=[[0.1, 0.0]], F2=[[0.1]])
    with pytest.raises(DimensionError, match="uncertainty=None") as info:
        small_scenario(plant=one_dimensional)
    assert info.value.field == "uncertainty.H"
    assert small_scenario(plant=one_dimensional, uncertainty=None).uncertainty is None


@pytest.mark.parametrize(
    ("call", "field"),
    [
        (lambda s: simulate_containment(s, dt=0.3), "dt"),
        (lambda s: simulate_containment(s, dt=-0.01), "dt"),
        (lambda s: simulate_containment(s, t_end=1.005), "t_end"),
        (lambda s: simulate_containment(s, record_every=0), "record_every"),
        (lambda s: simulate_containment("scenario"), "scenario"),
        (lambda s: containment_rhs(s, form="sparse"), "form"),
        (lambda s: containment_metrics(s), "run"),
    ],
)
def test_run_validation_names_the_field(call, field):
    with pytest.raises(SpecError) as info:
        call(small_scenario())
    assert info.value.field == field


def test_metrics_threshold_validation():
    run = simulate_containment(small_scenario(), t_end=0.2)
    for bad in (-1.0, math.nan, "0.01", True):
        with pytest.raises(SpecError) as info:
            containment_metrics(run, threshold=bad)
        assert info.value.field == "threshold"
    assert isinstance(run, ContainmentRun) and not run.x.flags.writeable


# --- figures --------------------------------------------------------------------------------------------

PNG = b"\x89PNG"


def test_figures(paper_run, tmp_path):
    _, run = paper_run
    paths = plot_containment_figures(run, tmp_path, prefix="tau035_")
    assert [p.name for p in paths] == ["tau035_containment_error.png", "tau035_observer_error.png",
                                       "tau035_hull_distance.png", "tau035_snapshots.png"]
    assert all(p.read_bytes()[:4] == PNG for p in paths)
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(p.name for p in paths)  # no temporaries left


def test_comparison_figure(paper_run, tmp_path):
    _, run = paper_run
    short = simulate_containment(small_scenario(), t_end=1.0)
    comparison = plot_hull_comparison({"τ2 = 0.35 (paper)": run, "small": short}, tmp_path / "compare.png")
    assert comparison.read_bytes()[:4] == PNG
    with pytest.raises(SpecError) as info:
        plot_hull_comparison({}, tmp_path / "none.png")
    assert info.value.field == "runs"
    with pytest.raises(SpecError) as info:
        plot_snapshots(short, tmp_path / "late.png", times=(5.0,))
    assert info.value.field == "times"


@pytest.mark.parametrize("leaders", [1, 2, 3])
def test_snapshots_with_degenerate_hulls(tmp_path, leaders):
    """One leader (a point), two (a segment), three collinear (a segment): all drawable."""
    positions = {1: [[0.0, 0.0]], 2: [[0.0, 0.0], [2.0, 1.0]], 3: [[0.0, 0.0], [1.0, 1.0], [2.0, 2.0]]}[leaders]
    edges = [[1, 2 + i, 1.0] for i in range(leaders)]
    net = Network.from_edges(edges, n_followers=1, n_leaders=leaders)
    the_plant = plant(net, A=np.zeros((2, 2)))
    scenario = ContainmentScenario(plant=the_plant, G1=[[-0.3, -0.3]], G2=[[0.2], [0.2]],
                                   x0=[[3.0, -1.0]] + positions, uncertainty=None, nonlinearity=np.zeros_like)
    run = simulate_containment(scenario, t_end=1.0)
    path = plot_snapshots(run, tmp_path / "snap.png", times=(0.0, 0.5, 1.0, 7.0))
    assert path.read_bytes()[:4] == PNG
