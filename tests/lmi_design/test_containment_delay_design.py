"""The containment-delay design (zhou2025): LKF extensions, synthesis pieces, certificate, CLI.

Independent references: closed forms for a scalar system (decay and ultimate bound), the closed loop
itself for the gain factors, a brute-force necessary condition for the paper's P1·B = B·P form, and
verification of stored certificates after tampering.
"""

import json
import math
import tomllib

import numpy as np
import pytest

from lmi_design.certificate import Certificate, read_certificate
from lmi_design.cli import main
from lmi_design.conditions import evaluate_float
from lmi_design.containment import closed_loop
from lmi_design.containment_synthesis import gain_factors, gain_step_conditions, nominal_gains
from lmi_design.designs.containment_delay import ContainmentDelaySpec, certify_gains, structure_for
from lmi_design.lkf import (
    BlockStructure,
    DelaySystem,
    LKFChoice,
    _Layout,
    build_lkf_conditions,
    lyapunov_matrix,
)
from lmi_design.registry import example_text
from lmi_design.solve import solve_conditions
from lmi_design.verify import verify
from stability.errors import InfeasibleError

PRINTED_G1 = [[0.0194, 0.0383]]
PRINTED_G2 = [[-0.0768], [0.3482]]


def _spec(example: str = "zhou2025", **design) -> ContainmentDelaySpec:
    config = tomllib.loads(example_text("containment-delay", example))
    config["design"].update(design)
    return ContainmentDelaySpec.from_dict(config)


def test_decay_and_disturbance_against_the_scalar_closed_form() -> None:
    # ẋ = −x + 0.1 x(t − 0.5) + d: decays at most like the real root of s = −1 + 0.1 e^{−0.5 s} (≈ −0.904);
    # the certified rate α must lie below it and the ultimate bound must cover x∞ = d/(1 − 0.1) for d ≡ 1.
    system = DelaySystem([[-1.0]], [[[0.1]]], [0.5], disturbance=[[1.0]])
    for alpha, feasible in ((0.5, True), (0.95, False)):
        conditions = build_lkf_conditions(system, LKFChoice("jensen", decay=alpha))
        result = solve_conditions(conditions)
        assert result.strictly_feasible is feasible
    result = solve_conditions(build_lkf_conditions(system, LKFChoice("jensen", decay=0.5)))
    gamma, P = float(result.values["gamma_disturbance"][0][0]), float(result.values["P"][0][0])
    kappa = math.sqrt(gamma / (2 * 0.5 * P))
    assert kappa >= 1 / 0.9


def test_aligned_block_satisfies_P1B_equals_BP_exactly() -> None:
    B = np.array([[1.0], [2.0]])
    structure = BlockStructure(((1, 2, "P1"),), aligned=(("P1", B),))
    P = lyapunov_matrix({"P_P1_X": [[0.3]], "P_P1_Y": [[0.7]]}, "P", 2, structure=structure)
    assert np.allclose(P @ B, B * (P @ B)[0, 0] / B[0, 0])
    assert np.all(np.linalg.eigvalsh(P) > 0)


def test_paper_form_cannot_certify_an_oscillator_with_B_e2(zhou2025_network) -> None:
    # B = [0, 1]ᵀ: P1·B = B·P forces P1 diagonal, and the (1,1) entry of He(P1 (A + λ B G1)) is
    # 2 p11 A11 = 0 whatever G1: a necessary condition of Φ ≺ 0 (ζ with x = x(t−h)) fails.
    spec = _spec("oscillator", lyapunov="paper")
    structure = structure_for(spec.plant, "paper")
    rng = np.random.default_rng(1)
    for _ in range(3):
        G1, G2 = rng.standard_normal((1, 2)), rng.standard_normal((2, 1))
        system = closed_loop(spec.plant, G1, G2)
        A_sum = system.to_float().A0 + sum(system.to_float().A_delayed)
        P = lyapunov_matrix({"P_P1_X": [[1.3]], "P_P1_Y": [[0.4]]}, "P", system.n, structure=structure)
        assert abs((P @ A_sum + A_sum.T @ P)[0, 0]) < 1e-12
        conditions = build_lkf_conditions(system, LKFChoice("jensen", decay=0.02), structure=structure)
        assert not solve_conditions(conditions, solver="cvxopt-direct").strictly_feasible


def test_gain_factors_reproduce_the_closed_loop() -> None:
    spec = _spec("oscillator")
    plant = spec.plant
    rng = np.random.default_rng(2)
    G1, G2 = rng.standard_normal((1, 2)), rng.standard_normal((2, 1))
    zero = closed_loop(plant, np.zeros((1, 2)), np.zeros((2, 1)))
    full = closed_loop(plant, G1, G2).to_float()
    layout = _Layout(zero, 0)
    factors = gain_factors(plant, layout)
    xdot = np.zeros((zero.n, layout.size))
    F = np.zeros((zero.uncertainty.E.shape[1], layout.size))
    for name, G in (("G1", G1), ("G2", G2)):
        for U, V in factors[name].state:
            xdot += U @ G @ V.T
        for U, V in factors[name].uncertainty:
            F += U @ G @ V.T
    x, h = layout.offsets[("x",)][0], layout.offsets[("xh", 0)][0]
    size = zero.n
    zero = zero.to_float()
    assert np.allclose(xdot[:, x:x + size], full.A0 - zero.A0)
    assert np.allclose(xdot[:, h:h + size], full.A_delayed[0] - zero.A_delayed[0])
    assert np.allclose(F[:, x:x + size], full.uncertainty.F0 - zero.uncertainty.F0)
    assert np.allclose(F[:, h:h + size], full.uncertainty.F_delayed[0] - zero.uncertainty.F_delayed[0])


@pytest.mark.slow
def test_gain_step_is_the_schur_complement_of_phi() -> None:
    spec = _spec("zhou2025", decay=0.02)
    plant = spec.plant
    G1, G2 = nominal_gains(plant, scale=0.125)
    structure = structure_for(plant, "blocks")
    choice = LKFChoice("jensen", decay=0.02)
    conditions = build_lkf_conditions(closed_loop(plant, G1, G2), choice, structure=structure)
    values = solve_conditions(conditions, solver="cvxopt-direct").values
    phi = evaluate_float(next(c for c in conditions.conditions if c.name == "Phi<0"), values)
    step = gain_step_conditions(plant, values, choice=choice, structure=structure)
    matrix = evaluate_float(step.conditions[0], {"G1": G1, "G2": G2})
    k = phi.shape[0]
    schur = matrix[:k, :k] - matrix[:k, k:] @ np.linalg.solve(matrix[k:, k:], matrix[k:, :k])
    assert np.max(np.abs(schur - phi)) < 1e-9 * max(1.0, np.max(np.abs(phi)))


@pytest.fixture(scope="module")
def printed_certificate() -> Certificate:
    return certify_gains(_spec("zhou2025"), PRINTED_G1, PRINTED_G2, solver="cvxopt-direct")


def test_printed_gains_certified_and_verified(printed_certificate: Certificate) -> None:
    assert verify(printed_certificate).verified
    assert printed_certificate.gains == {"G1": PRINTED_G1, "G2": PRINTED_G2}
    bounds = printed_certificate.bounds
    assert bounds["ultimate_gain"] > 0 and bounds["transient_gain"] >= 1


def test_one_gain_entry_changed_by_one_percent_fails(printed_certificate: Certificate) -> None:
    gains = json.loads(json.dumps(printed_certificate.gains))
    gains["G1"][0][0] *= 1.01
    tampered = printed_certificate.replace(gains=gains)  # digest recomputed
    report = verify(tampered)
    assert not report.verified
    assert any(c["name"] == "gains.G1" and not c["holds"] for c in report.claims)


def test_lyapunov_matrices_scaled_by_minus_one_fail(printed_certificate: Certificate) -> None:
    decision = {name: (np.asarray(value) * (-1 if name.startswith(("P_", "S", "R")) else 1)).tolist()
                for name, value in printed_certificate.decision.items()}
    assert not verify(printed_certificate.replace(decision=decision)).verified


def test_paper_structure_refuses_the_printed_gains() -> None:
    with pytest.raises(InfeasibleError, match="tau2|--max-delay"):
        certify_gains(_spec("zhou2025", lyapunov="paper"), PRINTED_G1, PRINTED_G2, solver="cvxopt-direct")


@pytest.mark.parametrize(
    ("edit", "field"),
    [
        (lambda c: c["delays"].update(tau2=-0.1), "delays.tau2"),
        (lambda c: c["system"].update(A=[[0.0, float("nan")], [1.0, 0.0]]), "system.A"),
        (lambda c: c["system"].update(B=[[1.0, 2.0, 3.0]]), "system.B"),
        (lambda c: c["design"].update(colour="blue"), "design.colour"),
        (lambda c: c["nonlinearity"].update(lipschitz=0.1), "nonlinearity.lipschitz"),
        (lambda c: c["network"].update(edges=[[2, 1, 1.0], [3, 2, 1.0], [1, 5, 1.0], [1, 3, 1.0]]), "follower 4"),
    ],
)
def test_bad_input_names_the_field(edit, field, tmp_path, capsys) -> None:
    config = tomllib.loads(example_text("containment-delay", "oscillator"))
    edit(config)
    path = tmp_path / "bad.toml"
    path.write_text(_to_toml(config), encoding="utf-8")
    out = tmp_path / "cert.json"
    assert main(["containment-delay", "--config", str(path), "--out", str(out), "--quiet"]) == 2
    assert field in capsys.readouterr().err
    assert not out.exists()


@pytest.mark.slow
def test_malformed_toml_and_infeasible_exit_codes(tmp_path, capsys) -> None:
    path = tmp_path / "bad.toml"
    path.write_text("[system\nA = 1", encoding="utf-8")
    assert main(["containment-delay", "--config", str(path), "--quiet"]) == 2
    assert "invalid TOML" in capsys.readouterr().err
    config = tomllib.loads(example_text("containment-delay", "zhou2025"))
    config["design"].update(G1=[[5.0, 5.0]], G2=[[-0.0768], [0.3482]], lyapunov="blocks")
    config["delays"]["tau2"] = 3.0
    path.write_text(_to_toml(config), encoding="utf-8")
    out = tmp_path / "cert.json"
    assert main(["containment-delay", "--config", str(path), "--out", str(out), "--quiet"]) == 1
    assert "--max-delay" in capsys.readouterr().err
    assert not out.exists()


def _to_toml(config: dict) -> str:
    def value(v):
        if isinstance(v, str):
            return json.dumps(v)
        if isinstance(v, bool):
            return "true" if v else "false"
        if isinstance(v, float) and math.isnan(v):
            return "nan"
        if isinstance(v, (list, tuple)):
            return "[" + ", ".join(value(x) for x in v) + "]"
        return repr(v)

    lines = []
    for section, table in config.items():
        lines.append(f"[{section}]")
        lines += [f"{key} = {value(v)}" for key, v in table.items()]
    return "\n".join(lines) + "\n"


@pytest.mark.slow
def test_cli_design_verify_simulate_zhou2025(tmp_path, capsys) -> None:
    out = tmp_path / "cert.json"
    assert main(["containment-delay", "--example", "zhou2025", "--out", str(out), "--quiet"]) == 0
    assert "G1 =" in capsys.readouterr().out
    assert main(["verify", str(out)]) == 0
    run = tmp_path / "run"
    assert main(["simulate", str(out), "--out", str(run), "--json"]) == 0
    metrics = json.loads((run / "metrics.json").read_text())
    assert metrics["max_hull_distance_final"] <= 1e-2
    assert metrics["bound_check"]["holds"]
    assert (run / "trajectories.npz").exists()
    for key in ("hull_entry_time", "final_containment_error", "final_observer_error"):
        assert key in metrics
    assert read_certificate(out).design == "containment-delay"
