"""Shared fixtures: the zhou2025 example graph as read (docs/reconstruction/zhou2025.md).

The forged certificates of the closed-certificate tests (tests/lmi_design/test_closed_*.py), and the
checks those tests share, are in tests/lmi_design/closed_forgery.py."""

import numpy as np
import pytest

from stability.network import Network

L11_TEXT = "2 0 0 0 0 0 0 1 1 3 0 0 0 0 1 0 0 1 3 0 0 0 0 0 0 0 1 2 0 0 0 0 0 0 0 1 2 0 0 0 0 0 1 0 1 2 0 0 0 1 0 0 0 1 2 0 1 0 0 0 0 0 1 2"
L12_TEXT = "1 0 0 0 1 0 0 1 1 0 0 1 0 0 1 0 0 0 0 0 0 0 0 0"


def read_laplacian() -> tuple[np.ndarray, np.ndarray]:
    magnitudes11 = np.array(L11_TEXT.split(), dtype=float).reshape(8, 8)
    L11 = np.where(np.eye(8, dtype=bool), magnitudes11, -magnitudes11)  # off-diagonals read as negative
    L12 = -np.array(L12_TEXT.split(), dtype=float).reshape(8, 3)
    return L11, L12


def paper_network() -> Network:
    L11, L12 = read_laplacian()
    adjacency = np.zeros((11, 11))
    adjacency[:8, :8] = -L11 + np.diag(np.diag(L11))
    adjacency[:8, 8:] = -L12
    return Network.from_adjacency(adjacency, n_followers=8)



@pytest.fixture(scope="session")
def zhou2025_laplacian() -> tuple[np.ndarray, np.ndarray]:
    """``(L11, L12)`` of the paper's §4, off-diagonal entries read as negative."""
    return read_laplacian()


@pytest.fixture(scope="session")
def zhou2025_network() -> Network:
    """The paper's 8-follower / 3-leader graph."""
    return paper_network()
