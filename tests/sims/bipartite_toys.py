"""The toy kang2025 setting shared by tests/sims/test_bipartite_lyapunov.py and test_bipartite_metrics.py.

Two followers, one antagonistic to the other (Y = [1, −1]), one leader whose link moves from F1 to F2
at each switch; the module-scoped run is the fixture ``toy`` (tests/sims/conftest.py).
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from sims.bipartite_laws import BipartiteGains, kang2025_rbf
from sims.bipartite_switching import BipartiteScenario
from stability.network import Network

GAINS = BipartiteGains(alpha=1.0, beta=2.0, a=0.5, b=1.5, kappa=(0.1, 0.1, 0.1, 0.1, 0.01, 0.01), nu=2.0,
                       rho=1.0, sign_gain=0.0)
# Follower 2 antagonistic to follower 1 (Y = [1, −1]); the leader link moves from F1 to F2 at each switch.
TOPOLOGIES = (Network.from_edges([[1, 2, -1.0], [2, 1, -1.0], [1, 3, 1.0]], n_followers=2, n_leaders=1),
              Network.from_edges([[1, 2, -2.0], [2, 1, -2.0], [2, 3, -1.0]], n_followers=2, n_leaders=1))


def toy_scenario(**overrides) -> BipartiteScenario:
    values = dict(topologies=TOPOLOGIES, dwell_time=0.5, gains=GAINS, rbf=kang2025_rbf(),
                  amplitude=np.full((2, 2), 0.3), frequency=np.full((2, 2), 0.5),
                  p0=[[1.0, -1.0], [0.5, 0.2], [0.3, 0.1]], v0=np.zeros((3, 2)), leader_input=lambda t: np.zeros(2))
    values.update(overrides)
    return BipartiteScenario(**values)


def errors_run(t, p, v=None):
    p = np.asarray(p, dtype=float)
    return SimpleNamespace(t=np.asarray(t, dtype=float), p_error=p, v_error=np.zeros_like(p) if v is None else v)
