"""Soundness: no certificate ever verifies a delay at which the system is unstable.

Ground truth: the exact delay margin (stability/delay_margin.py) and,
independently, the spectral abscissa of the characteristic equation at the
delay tried.  Both the design path (solve + verify) and an adversarial path
(a verified certificate whose delay is moved past the margin, digest
recomputed) must refuse.
"""

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from lmi_design.designs.delay_stability import DelayStabilitySpec, design
from lmi_design.verify import verify
from stability.delay_margin import exact_delay_margin, spectral_abscissa
from stability.errors import InfeasibleError

entries = st.floats(min_value=-3.0, max_value=3.0, allow_nan=False).map(lambda v: round(v * 16) / 16)


@st.composite
def delay_systems(draw):
    n = draw(st.integers(min_value=1, max_value=3))
    A0 = np.array(draw(st.lists(entries, min_size=n * n, max_size=n * n))).reshape(n, n)
    A1 = np.array(draw(st.lists(entries, min_size=n * n, max_size=n * n))).reshape(n, n)
    return A0, A1


@pytest.mark.slow
@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])
@given(system=delay_systems(), factor=st.floats(min_value=1.02, max_value=3.0), order=st.sampled_from([0, 1, 2]))
def test_no_certificate_above_the_exact_margin(system, factor: float, order: int) -> None:
    A0, A1 = system
    margin = exact_delay_margin(A0, A1)
    assume(margin.status == "finite" and 0.05 < margin.margin < 50)
    h_bad = factor * margin.margin
    # Independent confirmation that the system is unstable at h_bad (a later
    # stability window would make a certificate legitimate there).
    assume(spectral_abscissa(A0, A1, [h_bad]) > 1e-6)
    config = {"system": {"A": A0.tolist(), "Ad": A1.tolist(), "h": h_bad},
              "lkf": {"inequality": "bessel-legendre", "order": order}}
    with pytest.raises(InfeasibleError):
        design(DelayStabilitySpec.from_dict(config))
    # Adversarial: a certificate verified below the margin, moved above it.
    h_good = 0.5 * margin.margin
    config["system"]["h"] = h_good
    try:
        certificate = design(DelayStabilitySpec.from_dict(config))
    except InfeasibleError:
        return  # the LKF is conservative there: nothing to tamper with
    problem = dict(certificate.problem, system=dict(certificate.problem["system"], h=[h_bad]))
    tampered = certificate.replace(problem=problem, bounds=dict(certificate.bounds, certified_delay=[h_bad]))
    assert not verify(tampered).verified


def test_certified_delays_lie_below_the_exact_margin_on_random_systems() -> None:
    rng = np.random.default_rng(7)
    checked = 0
    for _ in range(30):
        A0 = -np.eye(2) * rng.uniform(0.5, 2.0) + 0.5 * rng.standard_normal((2, 2))
        A1 = rng.standard_normal((2, 2))
        margin = exact_delay_margin(A0, A1)
        if margin.status != "finite":
            continue
        for h in (0.5 * margin.margin, 0.9 * margin.margin):
            config = {"system": {"A": A0.tolist(), "Ad": A1.tolist(), "h": h},
                      "lkf": {"inequality": "bessel-legendre", "order": 2}}
            try:
                certificate = design(DelayStabilitySpec.from_dict(config))
            except InfeasibleError:
                continue
            checked += 1
            assert certificate.bounds["certified_delay"][0] < margin.margin
            assert spectral_abscissa(A0, A1, [h]) < 0
    assert checked >= 10
