"""Shared fixtures: the zhou2025 example graph as read (docs/reconstruction/zhou2025.md), and the
forger of the closed-certificate tests (``forge``, tests/lmi_design/test_closed_*.py)."""

from typing import Any, Callable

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


class Forger:
    """Forged copies of a certificate, as an attacker makes them: an edit of the content, the digest
    recomputed the project's way (:func:`lmi_design.certificate.compute_digest`), then built the way
    a reader does (:meth:`through_schema`) or directly, bypassing the schemas (:meth:`verify_direct`)."""

    @staticmethod
    def content(certificate: Any, edit: Callable[[dict], Any]) -> dict:
        from lmi_design.certificate import compute_digest

        content = certificate.to_dict()
        edit(content)
        content["digest"] = compute_digest(content)
        return content

    @staticmethod
    def refused_by_schema(content: dict) -> str:
        """The message of the :class:`~stability.errors.UntrustedCertificateError` the schemas raise."""
        from lmi_design.certificate import Certificate
        from stability.errors import UntrustedCertificateError

        with pytest.raises(UntrustedCertificateError) as info:
            Certificate.from_dict(content)
        return str(info.value)

    @staticmethod
    def through_schema(content: dict) -> Any:
        """``verify`` of the certificate built by :meth:`Certificate.from_dict` (the schemas accept it)."""
        from lmi_design.certificate import Certificate
        from lmi_design.verify import verify

        return verify(Certificate.from_dict(content))

    @staticmethod
    def verify_direct(content: dict) -> Any:
        """``verify`` of the certificate built with the ``Certificate(...)`` constructor (no schema)."""
        from lmi_design.certificate import Certificate
        from lmi_design.verify import verify

        return verify(Certificate(**content))


@pytest.fixture(scope="session")
def forge() -> Forger:
    """:class:`Forger`: forged certificates built through the schemas and around them."""
    return Forger()
