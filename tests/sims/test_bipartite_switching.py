"""The kang2025 closed loop (sims/bipartite_switching.py) against the protocol written agent by agent.

* the right-hand side equals (16)–(22) and (19) evaluated follower by follower with Python loops;
* the topology switches at multiples of T_c, and every stage of a step uses the step's topology;
* the containment errors (23)–(24) vanish when every follower sits at its (mirrored) hull point;
* validation names the field;
* ROS2's stiff solve equals the dense linear solve with the law's feedback block, and ROS2 agrees with
  fine-step RK4 on the paper's setting (where RK4 at the paper's step diverges);
* the comparison law is the fixed-time reaching law of its docstring, and schedules pick topologies.
"""

import math

import numpy as np
import pytest

from sims.bipartite_laws import BipartiteGains, kang2025_leader_input, kang2025_rbf
from sims.bipartite_switching import BipartiteScenario, simulate_bipartite
from stability.errors import DimensionError, GraphError, SpecError
from stability.network import Network
from stability.switching_topologies import faction_gauge


def _undirected(links):
    return [edge for a, b, w in links for edge in ([a, b, w], [b, a, w])]


TOPOLOGY_1 = _undirected([(1, 2, 1.0), (2, 3, 1.0), (3, 4, 1.0), (4, 5, -1.0), (5, 6, 1.0), (6, 7, 1.0), (7, 8, 1.0)]) \
    + [[1, 9, 1.0], [3, 10, 1.0], [5, 11, -1.0], [7, 12, -1.0]]
TOPOLOGY_2 = _undirected([(1, 2, 1.0), (2, 4, 1.0), (1, 3, 1.0), (3, 8, -1.0), (5, 7, 1.0), (6, 8, 1.0), (5, 6, 1.0)]) \
    + [[2, 10, 1.0], [4, 9, 1.0], [6, 12, -1.0], [8, 11, -1.0]]
GAINS = BipartiteGains(alpha=1.8, beta=1.8, a=0.5, b=1.5, kappa=(1, 1, 2, 2, 0.078, 0.005), nu=29, rho=0.5,
                       sign_gain=0.5)


def scenario(**overrides) -> BipartiteScenario:
    nets = tuple(Network.from_edges(e, n_followers=8, n_leaders=4) for e in (TOPOLOGY_1, TOPOLOGY_2))
    rng = np.random.default_rng(0)
    values = dict(topologies=nets, dwell_time=0.05, gains=GAINS, rbf=kang2025_rbf(),
                  amplitude=rng.uniform(-0.8, 0.8, (8, 2)), frequency=rng.uniform(-0.8, 0.8, (8, 2)),
                  p0=rng.uniform(-1, 1, (12, 2)), v0=rng.uniform(-1, 1, (12, 2)), leader_input=kang2025_leader_input)
    values.update(overrides)
    return BipartiteScenario(**values)


def protocol_by_agent(s: BipartiteScenario, topology: int, t: float, p, v, theta):
    """(ṗ, v̇, θ̂̇) from kang2025 (4), (5), (15)–(22), one agent at a time."""
    net = s.topologies[topology]
    a, N, g = net.adjacency, s.n_followers, s.gains
    low, high = s.rbf.bounds(t)
    centres = np.linspace(low, high, s.rbf.neurons)
    width = s.rbf.width(t)
    v_dot, theta_dot = np.zeros_like(v), np.zeros_like(theta)
    v_dot[N:] = s.leader_input(t)
    for i in range(N):
        w = sum(abs(a[i, j]) * (p[i] - np.sign(a[i, j]) * p[j]) for j in range(net.n_agents) if a[i, j] != 0)
        sv = sum(abs(a[i, j]) * (v[i] - np.sign(a[i, j]) * v[j]) for j in range(net.n_agents) if a[i, j] != 0)
        phi = g.alpha * w + g.beta * sv
        x = np.concatenate([p[i], v[i]])
        delta = np.array([math.exp(-np.sum((x - c) ** 2) / (2 * width ** 2)) for c in centres])
        k1, k2, k3, k4, k5, k6 = g.kappa
        Lam = k1 * (w @ w) ** g.a + k2 * (sv @ sv) ** g.a + k3 * (w @ w) ** g.b + k4 * (sv @ sv) ** g.b
        tr = float(np.sum(theta[i] ** 2))
        Theta = k5 * 2 ** g.a * tr ** g.a + k6 * 2 ** (2 * g.b - 1) * tr ** g.b
        u = -phi - (Lam + Theta) * phi / (phi @ phi + g.regularisation) - g.sign_gain * np.sign(phi) - theta[i].T @ delta
        uncertainty = s.amplitude[i] * v[i] * np.sin(s.frequency[i] * p[i, 1])
        v_dot[i] = uncertainty + u
        theta_dot[i] = g.nu * np.outer(delta, phi) - g.rho * theta[i]
    return v.copy(), v_dot, theta_dot


@pytest.mark.parametrize("topology", [0, 1])
def test_rhs_is_the_protocol_agent_by_agent(topology) -> None:
    from sims.bipartite_switching import _Loop

    s = scenario()
    loop = _Loop(s)
    loop.index = topology
    rng = np.random.default_rng(topology + 1)
    p, v = rng.normal(size=(12, 2)), rng.normal(size=(12, 2))
    theta = rng.normal(size=(8, 13, 2))
    z = np.concatenate([p.ravel(), v.ravel(), theta.ravel()])
    got = loop(0.7, z, None)
    p_dot, v_dot, theta_dot = protocol_by_agent(s, topology, 0.7, p, v, theta)
    np.testing.assert_allclose(got, np.concatenate([p_dot.ravel(), v_dot.ravel(), theta_dot.ravel()]),
                               rtol=1e-12, atol=1e-12)


def test_switching_follows_the_dwell_time() -> None:
    s = scenario()
    run = simulate_bipartite(s, dt=0.01, t_end=0.2)
    expected = [int(math.floor(t / 0.05 + 1e-9)) % 2 for t in run.t]
    assert run.topology.tolist() == expected
    assert set(run.topology.tolist()) == {0, 1}


def test_errors_vanish_at_the_hull_points() -> None:
    s = scenario()
    for index in range(2):
        L, L_l, Y, weights = s.blocks(index)
        leaders = s.p0[8:]
        followers = -np.linalg.solve(L, L_l @ leaders)  # w = 0: each follower at its hull point
        assert np.allclose(L @ followers + L_l @ leaders, 0.0)
        # cooperative followers inside the leaders' hull, antagonistic ones inside the mirrored hull
        W = -Y[:, None] * np.linalg.solve(L, L_l)
        assert np.all(W > -1e-12) and np.allclose(W.sum(axis=1), 1.0)
        assert np.allclose(weights, np.linalg.solve(L, L_l))
    assert faction_gauge(s.topologies[0])[:8].tolist() == [1, 1, 1, 1, -1, -1, -1, -1]


def test_signed_laplacian_blocks() -> None:
    # kang2025's L and L_l are the follower blocks of the signed Laplacian (|a_ij| degrees)
    net = Network.from_edges([[1, 2, -2.0], [2, 1, -2.0], [1, 3, 1.0], [2, 3, -0.5]], n_followers=2, n_leaders=1)
    L, L_l = net.L11, net.L12
    assert L.tolist() == [[3.0, 2.0], [2.0, 2.5]]
    assert L_l.tolist() == [[-1.0], [0.5]]


def test_validation_names_the_field() -> None:
    with pytest.raises(SpecError, match="^a"):
        BipartiteGains(alpha=1, beta=1, a=1.2, b=1.5, kappa=(1,) * 6, nu=1, rho=1, sign_gain=0)
    with pytest.raises(SpecError, match="kappa"):
        BipartiteGains(alpha=1, beta=1, a=0.5, b=1.5, kappa=(1,) * 5, nu=1, rho=1, sign_gain=0)
    with pytest.raises(DimensionError, match="amplitude"):
        scenario(amplitude=np.zeros((7, 2)))
    with pytest.raises(SpecError, match="dt"):
        simulate_bipartite(scenario(dwell_time=0.055), dt=0.01, t_end=0.1)
    unbalanced = _undirected([(1, 2, 1.0), (2, 3, -1.0), (3, 1, 1.0)]) + [[1, 4, 1.0]]
    net = Network.from_edges(unbalanced, n_followers=3, n_leaders=1)
    with pytest.raises(GraphError, match="cycle follower"):
        scenario(topologies=(net,), amplitude=np.zeros((3, 2)), frequency=np.zeros((3, 2)),
                 p0=np.zeros((4, 2)), v0=np.zeros((4, 2)))


# ---------------------------------------------------------------------------
# ROS2's stiff block, the comparison law, schedules
# ---------------------------------------------------------------------------

def _dense_jacobian(loop, z):
    # The stiff block written out densely in the state's own ordering, independently of _Loop.stiff.
    agents, n = loop.shape
    N, size = loop.N, agents * n
    L = loop.scenario.blocks(loop.index)[0]
    gain = loop.feedback_gain(z)
    g = loop.scenario.gains
    J = np.zeros((z.size, z.size))
    for i in range(N):
        for c in range(n):
            J[i * n + c, size + i * n + c] = 1.0  # ṗ = v
            for j in range(N):
                J[size + i * n + c, j * n + c] = -g.alpha * gain[i, c] * L[i, j]
                J[size + i * n + c, size + j * n + c] = -g.beta * gain[i, c] * L[i, j]
    return J


@pytest.mark.parametrize("controller", ["proposed", "conventional"])
def test_stiff_solve_is_the_dense_linear_solve(controller) -> None:
    from sims.bipartite_laws import ConventionalGains
    from sims.bipartite_switching import _Loop

    s = scenario()
    if controller == "conventional":
        s = scenario(gains=ConventionalGains.conventional_like(GAINS))
    loop = _Loop(s)
    rng = np.random.default_rng(3)
    z = np.concatenate([s.p0.ravel(), s.v0.ravel(), rng.normal(size=8 * 13 * 2)])
    b = rng.normal(size=z.size)
    h = 0.01
    expected = np.linalg.solve(np.eye(z.size) - h * _dense_jacobian(loop, z), b)
    assert np.allclose(loop.stiff(0.0, z, h)(b), expected, rtol=1e-10, atol=1e-12)


@pytest.mark.slow
def test_ros2_agrees_with_fine_rk4_on_the_paper_setting() -> None:
    from sims.kang2025_cases import kang2025_scenario

    s = kang2025_scenario()
    reference = simulate_bipartite(s, dt=5e-5, t_end=0.5, method="rk4")
    run = simulate_bipartite(s, dt=1e-3, t_end=0.5)
    assert run.trajectory.metadata["method"] == "ros2" and not run.trajectory.diverged
    deviation = np.abs(run.p_error - reference.p_error).max(axis=(1, 2))
    assert (deviation / np.abs(reference.p_error).max(axis=(1, 2))).max() < 0.03
    assert simulate_bipartite(s, dt=0.01, t_end=0.5, method="rk4").trajectory.diverged  # why ROS2 is the default


def test_conventional_law_is_the_fixed_time_reaching_law() -> None:
    from sims.bipartite_laws import ConventionalGains
    from sims.bipartite_switching import _Loop

    gains = ConventionalGains.conventional_like(GAINS)
    assert (gains.k1, gains.k2, gains.a, gains.b, gains.sign_gain) == (2.0, 4.0, 0.5, 1.5, 0.5)
    s = scenario(gains=gains)
    loop = _Loop(s)
    z = np.concatenate([s.p0.ravel(), s.v0.ravel(), np.zeros(8 * 13 * 2)])
    p, v, u, theta_dot, estimate = loop.parts(0.0, z)
    L, L_l = s.blocks(0)[:2]
    phi = gains.alpha * (L @ p[:8] + L_l @ p[8:]) + gains.beta * (L @ v[:8] + L_l @ v[8:])
    sig = lambda x, r: np.abs(x) ** r * np.sign(x)  # noqa: E731
    assert np.allclose(u, -phi - 2.0 * sig(phi, 0.5) - 4.0 * sig(phi, 1.5) - 0.5 * np.sign(phi))
    assert not theta_dot.any() and not estimate.any()


def test_schedule_picks_the_topology_of_each_interval() -> None:
    s = scenario(schedule=(1, 0, 0))
    times = [s.dwell_time * k for k in (0.0, 0.99, 1.0, 2.0, 3.0, 4.0)]
    assert [s.topology_index(t) for t in times] == [1, 1, 0, 0, 1, 0]
    with pytest.raises(SpecError, match="^schedule"):
        scenario(schedule=(0, 2))
    with pytest.raises(SpecError, match="^gains"):
        scenario(gains="fast")


# ---------------------------------------------------------------------------
# The batched forms: the run's signals and the network at every sample at once
# ---------------------------------------------------------------------------

@pytest.mark.parametrize("controller", ["proposed", "conventional"])
def test_recorded_signals_are_the_law_sample_by_sample(controller) -> None:
    from sims.bipartite_laws import ConventionalGains
    from sims.bipartite_switching import _Loop

    s = scenario() if controller == "proposed" else scenario(gains=ConventionalGains.conventional_like(GAINS))
    run = simulate_bipartite(s, dt=0.01, t_end=0.2)  # four switches
    loop, N = _Loop(s), s.n_followers
    for k, (t, z) in enumerate(zip(run.t, run.trajectory.x)):
        loop.index = s.topology_index(float(t))
        p, v, u, _, estimate = loop.parts(float(t), z)
        _, _, Y, weights = s.blocks(loop.index)
        np.testing.assert_allclose(run.control[k], u, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(run.estimate[k], estimate, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(run.uncertainty[k], s.amplitude * v[:N] * np.sin(s.frequency * p[:N, 1:2]),
                                   rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(run.p_error[k], Y[:, None] * (p[:N] + weights @ p[N:]), rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(run.v_error[k], Y[:, None] * (v[:N] + weights @ v[N:]), rtol=1e-12, atol=1e-12)
        assert run.topology[k] == loop.index and np.array_equal(run.p[k], p) and np.array_equal(run.v[k], v)


def test_network_is_the_gaussian_of_each_centre() -> None:
    rbf = kang2025_rbf()
    rng = np.random.default_rng(5)
    times, inputs = np.array([0.0, 0.3, 0.3, 7.0]), rng.normal(scale=3.0, size=(4, 8, 4))
    batch = rbf.activations_over(times, inputs)
    for t, x, delta in zip(times, inputs, batch):
        low, high = rbf.bounds(t)
        centres = np.linspace(low, high, rbf.neurons)
        expected = np.exp(-((x[:, None, :] - centres[None, :, None]) ** 2).sum(axis=2) / (2 * rbf.width(t) ** 2))
        np.testing.assert_allclose(rbf.activations(t, x), expected, rtol=1e-12, atol=1e-300)
        np.testing.assert_allclose(delta, expected, rtol=1e-12, atol=1e-300)
