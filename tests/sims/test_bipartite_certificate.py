"""The bipartite-switching scenario: a certificate's setting in closed loop, the run record, the CLI.

Independent references: the certificate's own ``problem`` for the scenario's gains and topologies,
the hull distance by non-negative least squares (scipy.optimize.nnls with the convexity row weighted
up) for the faction targets, and kang2025's printed Table 5 for the paper column.
"""

import json
import math
import tomllib

import numpy as np
import pytest
from scipy.optimize import nnls

from lmi_design.certificate import write_certificate
from lmi_design.cli import main
from lmi_design.designs import bipartite_switching as bs
from lmi_design.registry import example_text, get_design
from sims.bipartite_certificate import scenario_from_certificate, simulate_certificate, target_hull_distance
from sims.bipartite_metrics import PAPER_TABLE5
from sims.bipartite_laws import BipartiteGains, ConventionalGains
from stability.errors import SpecError
from stability.switching_topologies import load_topologies


@pytest.fixture(scope="module")
def certificate():
    return bs.design(bs.BipartiteSwitchingSpec.from_dict(tomllib.loads(example_text("bipartite-switching"))))


@pytest.fixture(scope="module")
def short_result(certificate, tmp_path_factory):
    out = tmp_path_factory.mktemp("run")
    return simulate_certificate(certificate, out_dir=out, t_end=0.2), out


def test_the_design_registers_the_scenario() -> None:
    assert get_design("bipartite-switching").scenario == "sims.bipartite_certificate"


def test_scenario_is_the_certificates_problem(certificate) -> None:
    scenario, setup = scenario_from_certificate(certificate)
    parameters = certificate.problem["parameters"]
    gains = scenario.gains
    assert isinstance(gains, BipartiteGains)
    assert gains.kappa == tuple(parameters[f"kappa{k}"] for k in range(1, 7))
    assert (gains.alpha, gains.beta, gains.nu, gains.rho, gains.sign_gain) == (
        parameters["alpha"], parameters["beta"], parameters["nu"], parameters["rho"], parameters["sign_gain"])
    assert scenario.dwell_time == parameters["dwell_time"]
    networks = load_topologies(certificate.problem["topologies"]).networks
    assert all(np.array_equal(a.adjacency, b.adjacency) for a, b in zip(scenario.topologies, networks))
    assert setup["source"].startswith("kang2025")
    conventional, _ = scenario_from_certificate(certificate, controller="conventional")
    assert isinstance(conventional.gains, ConventionalGains)
    assert conventional.gains.k1 == parameters["kappa1"] + parameters["kappa2"]
    fixed, _ = scenario_from_certificate(certificate, fixed=True)
    assert [fixed.topology_index(t) for t in (0.0, 6.0, 12.0)] == [0, 0, 0]
    assert [scenario.topology_index(t) for t in (0.0, 6.0, 12.0)] == [0, 1, 0]


def test_other_topologies_get_a_reproducible_drawn_setup() -> None:
    text = (__import__("pathlib").Path(bs.__file__).parents[1] / "examples"
            / "bipartite_switching_shared_weights.toml").read_text()
    config = tomllib.loads(example_text("bipartite-switching"))
    config["topologies"] = tomllib.loads(text)
    cert = bs.design(bs.BipartiteSwitchingSpec.from_dict(config))
    first, setup = scenario_from_certificate(cert)
    second, _ = scenario_from_certificate(cert)
    assert setup["source"].startswith("drawn")
    assert np.array_equal(first.p0, second.p0) and np.abs(first.p0[:8]).max() <= 5.0


def test_bad_arguments_name_the_field(certificate) -> None:
    with pytest.raises(SpecError, match="^controller"):
        scenario_from_certificate(certificate, controller="pid")

    class Other:
        design = "containment-delay"

    with pytest.raises(SpecError, match="^design"):
        scenario_from_certificate(Other())


@pytest.mark.slow
def test_run_record_holds_metrics_figures_and_the_paper_columns(certificate, short_result) -> None:
    result, out = short_result
    names = {p.name for p in result.paths}
    assert {"metrics.json", "trajectories.npz", "lyapunov.png", "error_comparison.png", "plane.png",
            "position_errors.png", "velocity_errors.png", "nn_approximation.png", "control.png"} <= names
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["certificate_digest"] == certificate.digest
    assert metrics["dt"] == 5e-4 and metrics["method"] == "ros2" and metrics["record_step"] == pytest.approx(0.01)
    assert {"proposed", "conventional", "fixed_topology", "table5", "table5_conventional", "target_hull"} <= set(metrics)
    paper = [row["paper"] for row in metrics["table5"]]
    assert [r["mae"] for r in paper] == [list(r.mae) for r in PAPER_TABLE5["proposed"]]
    assert metrics["proposed"]["settling_time"]["Tf_max"] == pytest.approx(certificate.bounds["Tf_max"])
    assert not metrics["diverged"]


def _nnls_hull_distance(point: np.ndarray, vertices: np.ndarray) -> float:
    # min ‖Vλ − x‖ over λ ≥ 0 with Σλ = 1 enforced by a heavily weighted extra row
    weight = 1e6
    A = np.vstack([vertices.T, weight * np.ones(len(vertices))])
    b = np.concatenate([point, [weight]])
    lam, _ = nnls(A, b)
    return float(np.linalg.norm(vertices.T @ lam - point))


@pytest.mark.slow
def test_target_hull_distance_is_the_faction_hull(short_result) -> None:
    result, _ = short_result
    run, scenario = result.run, result.scenario
    distance = target_hull_distance(run, scenario)
    N = scenario.n_followers
    signs = scenario.blocks(0)[2]
    for k in (0, run.t.size - 1):
        for i in range(N):
            expected = _nnls_hull_distance(signs[i] * run.p[k, i], run.p[k, N:])
            assert distance[k, i] == pytest.approx(expected, abs=1e-6)


@pytest.mark.slow
def test_cli_simulates_and_refuses_a_bad_horizon(certificate, tmp_path, capsys) -> None:
    path = write_certificate(certificate, tmp_path / "cert.json")
    assert main(["simulate", str(path), "--t-end", "-1", "--out", str(tmp_path / "bad")]) == 2
    assert "--t-end" in capsys.readouterr().err and not (tmp_path / "bad").exists()
    assert main(["simulate", str(path), "--t-end", "0.05", "--out", str(tmp_path / "ok"), "--json"]) == 0
    payload = json.loads(capsys.readouterr().out)
    assert payload["metrics"]["design"] == "bipartite-switching"
    assert math.isclose(payload["metrics"]["t_end"], 0.05)


def test_simulation_table_of_the_certificate_drives_the_run(tmp_path) -> None:
    config = tomllib.loads(example_text("bipartite-switching"))
    p0 = [[0.5 * k, -0.25 * k, 0.1 * k] for k in range(12)]
    config["simulation"] = {"t_end": 0.06, "dt": 1e-3, "regularisation": 0.01, "p0": p0,
                            "v0": [[0.0, 0.0, 0.0]] * 12, "amplitude": [[0.1, 0.2, 0.3]] * 8,
                            "frequency": [[0.5, 0.5, 0.5]] * 8}
    cert = bs.design(bs.BipartiteSwitchingSpec.from_dict(config))
    scenario, setup = scenario_from_certificate(cert)
    assert scenario.p0.tolist() == p0 and scenario.n == 3 and scenario.gains.regularisation == 0.01
    assert "from the certificate's [simulation]: p0, v0, amplitude, frequency" in setup["source"]
    result = simulate_certificate(cert, comparisons=False)
    assert result.metrics["t_end"] == 0.06 and result.metrics["dt"] == 1e-3
    assert result.run.p.shape[-1] == 3 and result.metrics["setup"]["regularisation"] == 0.01
