"""The signed graph of wu2025 §4 (Figure 1 is not in the text: our choice, documented here).

wu2025 (C. Wu et al., Drones 2025, 9, 591) has a leader ``L0`` and four quadrotors ``F1``–``F4`` in two
factions, ``N1 = {F1, F3}`` and ``N2 = {F2, F4}``; Assumption 1 asks for a spanning tree rooted at the
leader and an invertible ``L + B``. Figure 1 (the topology) did not survive the text extraction, so
:data:`WU2025_NETWORK` is a graph of our choice that has every property §2.1 and §4 require:

* the leader reaches ``F1`` cooperatively (``ı_1 = 1``) and ``F2`` antagonistically (``ı_2 = −1``);
* ``F3`` hears ``F1`` and ``F4`` hears ``F2`` (cooperative, inside each faction);
* ``F2`` hears ``F1``, and ``F3`` and ``F4`` hear each other, antagonistically (across the factions);
* so it is structurally balanced with the gauge ``τ = (1, −1, 1, −1)`` (leader ``+1``), every
  follower is reached from the leader, and ``L + B`` (``Network.L11``, degrees ``Σ|a_is| + |ı_i|``)
  is nonsingular.

In wu2025's notation ``a_is`` is the weight with which follower ``i`` hears ``s`` (``Network``'s
``adjacency[i, s]``) and ``B = diag(|ı_i|)``. The paper's ``λmin(L + B)`` in the consensus bound is
"the minimum singular value" (:func:`wu2025_sigma_min`).
"""

from __future__ import annotations

import numpy as np

from stability.balance import structural_balance
from stability.errors import GraphError
from stability.network import Network

__all__ = ["WU2025_NETWORK", "WU2025_FACTIONS", "wu2025_sigma_min", "check_wu2025_graph"]

#: Our choice for Figure 1: receiver, sender, weight (1-based; agent 5 is the leader L0).
_EDGES = ((1, 5, 1.0), (2, 5, -1.0), (2, 1, -1.0), (3, 1, 1.0), (4, 2, 1.0), (3, 4, -1.0), (4, 3, -1.0))
#: Leader and four followers, followers first (the toolbox's numbering).
WU2025_NETWORK: Network = Network.from_edges([list(e) for e in _EDGES], n_followers=4, n_leaders=1)
#: ``τ_i``: +1 for ``N1 = {F1, F3}`` (the leader's faction), −1 for ``N2 = {F2, F4}``.
WU2025_FACTIONS: tuple[float, ...] = (1.0, -1.0, 1.0, -1.0)


def wu2025_sigma_min(network: Network) -> float:
    """The smallest singular value of ``L + B`` (wu2025's "``λmin(L + B)``" in ``‖Y* − τ⊗Y0*‖ ≤ ‖β‖/λmin``).

    Examples
    --------
    >>> round(wu2025_sigma_min(WU2025_NETWORK), 6)
    0.564041
    """
    return float(np.linalg.svd(network.L11, compute_uv=False)[-1])


def check_wu2025_graph(network: Network) -> np.ndarray:
    """Check Assumption 1 and structural balance; return the followers' gauge ``τ``.

    Raises
    ------
    GraphError
        A follower the leader does not reach (named), a graph that is not structurally balanced (the
        negative cycle is named), more than one leader, or a leader in the faction ``−1``.

    Examples
    --------
    >>> check_wu2025_graph(WU2025_NETWORK).tolist()
    [1.0, -1.0, 1.0, -1.0]
    """
    if network.n_leaders != 1:
        raise GraphError(f"expected one leader (wu2025 §2.1), got {network.n_leaders}")
    network.check_leader_reachability()
    balance = structural_balance(network)
    if not balance.balanced:
        raise GraphError(f"the signed graph is not structurally balanced: negative cycle {balance.negative_cycle}")
    gauge = balance.gauge * balance.gauge[-1]  # the leader's faction is +1
    return gauge[: network.n_followers]
