"""benchmarks/exact_tier.py stays runnable: with python-flint both tests agree, without it the script says so."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))
import exact_tier  # noqa: E402


def test_a_small_row(capsys) -> None:
    assert exact_tier.main(["--sizes", "12"]) == 0
    out = capsys.readouterr().out
    assert "not installed" in out or out.strip().splitlines()[-1].endswith("True")


def test_the_charpoly_sign_rule_sees_an_indefinite_matrix() -> None:
    import numpy as np
    import pytest

    pytest.importorskip("flint")
    K = np.array([[2, 3], [3, 2]], dtype=object)  # eigenvalues 5 and −1
    assert not exact_tier._flint_positive(K)
    assert exact_tier._flint_positive(np.array([[2, 1], [1, 2]], dtype=object))
