"""The delay-stability design beyond the benchmark: several delays, uncertainty, inputs, spec round trip."""

import numpy as np
import pytest

from lmi_design.designs.delay_stability import DelayStabilitySpec, design, max_delay, rebuild
from lmi_design.verify import verify
from stability.delay_margin import exact_delay_margin, spectral_abscissa
from stability.errors import InfeasibleError, SpecError

A = [[-2.0, 0.0], [0.0, -0.9]]
AD = [[-1.0, 0.0], [-1.0, -1.0]]


@pytest.mark.slow
def test_two_delays_along_a_ray_stay_below_the_exact_margin() -> None:
    spec = DelayStabilitySpec.from_dict({"system": {"A": A, "Ad": [AD, [[0.1, 0.0], [0.0, 0.1]]], "h": [1.0, 2.0]},
                                         "lkf": {"inequality": "wirtinger"}})
    result = max_delay(spec, rel_tol=1e-3)
    exact = exact_delay_margin(spec.system.A0, list(spec.system.A_delayed), ratios=[0.5, 1.0]).margin
    assert result.max_delay is not None and result.max_delay < exact
    delays = result.certificate.bounds["certified_delay"]
    assert delays[0] == pytest.approx(delays[1] / 2)
    assert spectral_abscissa(spec.system.A0, spec.system.A_delayed, delays) < 0
    assert verify(result.certificate).verified


def test_uncertainty_is_part_of_the_certificate() -> None:
    config = {"system": {"A": A, "Ad": AD, "h": 2.0}, "lkf": {"inequality": "wirtinger"},
              "uncertainty": {"E": [[0.2, 0.0], [0.0, 0.2]], "F0": [[1.0, 0.0], [0.0, 1.0]],
                              "F_delayed": [[[1.0, 0.0], [0.0, 1.0]]]}}
    certificate = design(DelayStabilitySpec.from_dict(config))
    assert "eps_uncertainty" in certificate.decision
    assert any(a["name"] == "norm-bounded uncertainty" for a in certificate.assumptions)
    assert verify(certificate).verified
    # the worst case over ‖H‖ ≤ 1 is certified: check a few constant H by the spectral method
    rng = np.random.default_rng(0)
    for _ in range(5):
        H = rng.standard_normal((2, 2))
        H /= np.linalg.norm(H, 2)
        A_h = np.array(A) + 0.2 * H
        Ad_h = np.array(AD) + 0.2 * H
        assert spectral_abscissa(A_h, [Ad_h], [2.0]) < 0
    larger = dict(config, uncertainty=dict(config["uncertainty"], E=[[2.0, 0.0], [0.0, 2.0]]))
    with pytest.raises(InfeasibleError):
        design(DelayStabilitySpec.from_dict(larger))


def test_lipschitz_input_is_part_of_the_certificate() -> None:
    config = {"system": {"A": A, "Ad": AD, "h": 1.0}, "lkf": {"inequality": "jensen"},
              "input": {"Bw": [[1.0, 0.0], [0.0, 1.0]], "G0": [[0.0, 0.0], [0.0, 0.0]],
                        "G_delayed": [[[0.2, 0.0], [0.0, 0.2]]]}}
    certificate = design(DelayStabilitySpec.from_dict(config))
    assert "lambda_input" in certificate.decision
    assert verify(certificate).verified


def test_spec_round_trip_and_rebuild() -> None:
    spec = DelayStabilitySpec.from_dict({"system": {"A": A, "Ad": AD, "h": 0.1},
                                         "lkf": {"inequality": "bessel-legendre", "order": 3}})
    assert DelayStabilitySpec.from_dict(spec.to_dict()) .to_dict() == spec.to_dict()
    certificate = design(spec)
    rebuilt = rebuild(certificate)
    assert [c.name for c in rebuilt.conditions.conditions][-1] == "Phi<0"
    assert all(claim.holds for claim in rebuilt.claims)


@pytest.mark.parametrize(
    ("config", "field"),
    [
        ({}, "system"),
        ({"system": {"A": A, "Ad": AD, "h": 1.0}, "extra": {}}, "extra"),
        ({"system": {"A": A, "Ad": AD, "h": [1.0, -1.0]}}, "system.h[1]"),
        ({"system": {"A": A, "Ad": AD, "h": 1.0}, "solver": {"name": "x"}}, "solver.name"),
        ({"system": {"A": A, "Ad": AD, "h": 1.0}, "uncertainty": {"E": A}}, "uncertainty.F0"),
        ({"system": {"A": A, "Ad": [1.0, 2.0], "h": 1.0}}, "system.Ad"),
        ({"system": {"A": A, "Ad": AD, "h": True}}, "system.h"),
    ],
)
def test_bad_config_names_the_field(config: dict, field: str) -> None:
    with pytest.raises(SpecError) as info:
        DelayStabilitySpec.from_dict(config)
    assert info.value.field == field
