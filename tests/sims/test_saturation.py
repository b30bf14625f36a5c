"""Input saturation (sims.saturation): wu2025's gap bound against a brute-force maximum."""

import numpy as np
import pytest

from sims.saturation import saturate, saturation_gap, saturation_gap_bound, smooth_saturation
from stability.errors import SpecError


@pytest.mark.parametrize("bound", [0.5, 1.0, 50.0])
def test_the_gap_bound_is_the_brute_force_maximum(bound):
    eps = np.linspace(-20 * bound, 20 * bound, 400001)
    gap = np.abs(saturation_gap(eps, bound))
    assert gap.max() <= saturation_gap_bound(bound) * (1 + 1e-12)
    assert gap.max() == pytest.approx(saturation_gap_bound(bound), rel=1e-8)  # attained at |ε| = ε̄
    assert abs(eps[np.argmax(gap)]) == pytest.approx(bound, rel=1e-4)


def test_decomposition_and_limits():
    eps = np.array([-100.0, -50.0, 0.0, 20.0, 100.0])
    np.testing.assert_allclose(smooth_saturation(eps, 50.0) + saturation_gap(eps, 50.0), saturate(eps, 50.0))
    assert np.all(np.abs(smooth_saturation(eps, 50.0)) < 50.0)
    assert float(saturation_gap(1e-6, 50.0)) == pytest.approx(0.0, abs=1e-12)  # κ ≈ ε near 0
    with pytest.raises(SpecError, match="bound"):
        saturate(1.0, 0.0)
