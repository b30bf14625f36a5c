"""The switching signed topology set of kang2025 (§2.2, Assumptions 1–2, Lemmas 1–2).

kang2025 (Kang et al., Drones 2025, 9, 725) steers second-order followers into
the leaders' convex hull (one faction) or its mirror image (the other faction)
while the signed communication graph switches among finitely many topologies
``σ = 1 … s`` with a dwell time ``T_c``.  This module holds the topologies and
the graph checks its analysis needs, none of which needs an SDP solver:

* :class:`SwitchingTopologies` — the topologies with their checks: undirected
  signed follower links (Definition 2, the symmetric ``L`` of (40)),
  structural balance (§2.2, Lemma 1), every follower reached by a leader
  (Assumption 2), all leaders in the camp of faction ``C(1)`` (``Y_l = I``),
  ``L ≻ 0``, and one bipartition for every topology (Assumption 1); the hull
  weights ``W̄σ = -Y L_σ⁻¹ L_σ^l`` of Lemma 2;
* :func:`load_topologies` — the TOML form, and :data:`KANG2025_TOPOLOGIES`,
  the two topologies of the example of §4.

The matrices and constants built from these Laplacians are in
:mod:`stability.kang2025_xi`, the conditions of Theorem 1 in
:mod:`stability.kang2025_theorem`.  Readings of the garbled text are listed in
``docs/reconstruction/kang2025.md``.

Conventions: agents are numbered followers first (1-based in messages),
``a[i][j] != 0`` means i receives from j, positive weights cooperative.  The
*signed follower Laplacian* is ``L_ij = -a_ij`` between followers and
``L_ii = sum_j |a_ij|`` over all of follower i's neighbours, leaders included
(it is :attr:`Network.L11`).  Faction ``C(1)`` (gauge ``Y_i = +1``) cooperates
with the leaders, ``C(2)`` (``Y_i = -1``) is antagonistic to them.
"""

from __future__ import annotations

import numbers
from collections import deque
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from stability._checks import prefixed, readonly
from stability.balance import apply_gauge, structural_balance
from stability.errors import DimensionError, GraphError, SpecError
from stability.limits import check_size, parse_toml
from stability.network import Network, agent_label

__all__ = [
    "faction_gauge",
    "KANG2025_TOPOLOGIES",
    "SwitchingTopologies",
    "load_topologies",
]


# ---------------------------------------------------------------------------
# The example of kang2025 §4
# ---------------------------------------------------------------------------

#: Two topologies for kang2025 §4 (Figure 2 is not in the text; these are built
#: from its description, see docs/reconstruction/kang2025.md): 8 followers,
#: followers 1-4 cooperative with the 4 leaders (agents 9-12), 5-8 antagonistic.
KANG2025_TOPOLOGIES = """\
# kang2025 §4: 8 followers (1-8), 4 leaders (9-12); edges [receiver, sender, weight],
# 1-based, followers first.  Figure 2 is not in the text: these two topologies are
# built from its description (docs/reconstruction/kang2025.md), not fitted.
# Faction C(1) = followers 1-4 (cooperative with the leaders), C(2) = followers 5-8.
# Every follower hears one leader directly (Assumption 4: the leaders' trajectories
# are accessible to the followers); weight +1 for C(1), -1 for C(2).
# Follower links are undirected (both directions listed): +1 inside a faction,
# -1 across.
followers = 8
leaders = 4

[[topology]]   # sigma = 1: each faction a path, one antagonistic link 4-5
name = "sigma1"
edges = [
    [1, 9, 1.0], [2, 10, 1.0], [3, 11, 1.0], [4, 12, 1.0],
    [5, 11, -1.0], [6, 12, -1.0], [7, 9, -1.0], [8, 10, -1.0],
    [1, 2, 1.0], [2, 1, 1.0], [2, 3, 1.0], [3, 2, 1.0], [3, 4, 1.0], [4, 3, 1.0],
    [5, 6, 1.0], [6, 5, 1.0], [6, 7, 1.0], [7, 6, 1.0], [7, 8, 1.0], [8, 7, 1.0],
    [4, 5, -1.0], [5, 4, -1.0],
]

[[topology]]   # sigma = 2: leaders rotated by one, each faction a ring, links 1-5 and 3-7
name = "sigma2"
edges = [
    [1, 10, 1.0], [2, 11, 1.0], [3, 12, 1.0], [4, 9, 1.0],
    [5, 12, -1.0], [6, 9, -1.0], [7, 10, -1.0], [8, 11, -1.0],
    [1, 2, 1.0], [2, 1, 1.0], [2, 3, 1.0], [3, 2, 1.0], [3, 4, 1.0], [4, 3, 1.0],
    [4, 1, 1.0], [1, 4, 1.0],
    [5, 6, 1.0], [6, 5, 1.0], [6, 7, 1.0], [7, 6, 1.0], [7, 8, 1.0], [8, 7, 1.0],
    [8, 5, 1.0], [5, 8, 1.0],
    [1, 5, -1.0], [5, 1, -1.0], [3, 7, -1.0], [7, 3, -1.0],
]
"""


# ---------------------------------------------------------------------------
# Topologies
# ---------------------------------------------------------------------------

def _components(sign: np.ndarray) -> list[list[int]]:
    """Connected components of the undirected link graph ``sign != 0``."""
    n = sign.shape[0]
    seen = [False] * n
    out = []
    for root in range(n):
        if seen[root]:
            continue
        seen[root] = True
        comp, queue = [root], deque([root])
        while queue:
            u = queue.popleft()
            for v in map(int, np.flatnonzero(sign[u])):
                if not seen[v]:
                    seen[v] = True
                    comp.append(v)
                    queue.append(v)
        out.append(comp)
    return out


def faction_gauge(net: Network, where: str = "network") -> np.ndarray:
    """The gauge ``Y`` of one signed topology (followers then leaders, leaders +1), after kang2025's checks.

    Checks: undirected follower links, at least one leader, structural balance (the odd cycle is
    named), every follower reached by a leader (Assumption 2), every leader in one camp, and
    ``L ≻ 0``; errors start with ``where``.

    Raises
    ------
    GraphError
        Naming the asymmetric follower pair, the odd cycle, the unreachable follower or the leaders.

    Examples
    --------
    >>> net = Network.from_edges([[1, 2, -1.0], [2, 1, -1.0], [1, 3, 1.0]], n_followers=2, n_leaders=1)
    >>> faction_gauge(net).tolist()
    [1.0, -1.0, 1.0]
    """
    nf = net.n_followers
    a = net.adjacency
    # kang2025 Definition 2 / the proof's symmetric L: follower links undirected, a_ij = a_ji
    ff = a[:nf, :nf]
    bad = np.argwhere(np.triu(ff != ff.T))
    if bad.size:
        i, j = (int(k) for k in bad[0])
        raise GraphError(
            f"{where}: the follower links must be undirected (a_ij = a_ji among followers, "
            f"kang2025 Definition 2); follower {i + 1} hears follower {j + 1} with weight "
            f"{float(ff[i, j])!r} but follower {j + 1} hears follower {i + 1} with weight "
            f"{float(ff[j, i])!r}"
        )
    if net.n_leaders == 0:
        raise GraphError(
            f"{where}: bipartite containment needs at least one leader; there are none")
    res = structural_balance(net)
    if not res.balanced:
        cycle = res.negative_cycle or ()
        names = " → ".join(agent_label(k - 1, nf) for k in cycle + cycle[:1])
        raise GraphError(
            f"{where}: the signed graph is not structurally balanced (kang2025 §2.2); the cycle "
            f"{names} has an odd number of antagonistic links"
        )
    try:
        net.check_leader_reachability()
    except GraphError as exc:
        raise GraphError(f"{where} (kang2025 Assumption 2): {exc}") from None
    # Gauge of each connected component chosen so that its first leader is +1; a
    # leader left at -1 would need Y_l != I, which kang2025's bipartition excludes.
    gauge = np.array(res.gauge, dtype=np.float64)
    sign = np.sign(a) + np.sign(a).T
    for comp in _components(sign):
        leaders = sorted(k for k in comp if k >= nf)
        # every component has a leader: all followers are reachable from one
        s = gauge[leaders[0]]
        gauge[comp] *= s
        odd = [k for k in leaders if gauge[k] < 0]
        if odd:
            raise GraphError(
                f"{where}: {agent_label(leaders[0], nf)} and {agent_label(odd[0], nf)} end up in opposite "
                "camps of the signed graph; kang2025's bipartition puts every leader in the "
                "camp of faction C(1) (Y_l = I)"
            )
    lam = float(np.linalg.eigvalsh(net.L11).min())
    # Implied by the checks above in exact arithmetic (gauged L11 is a pinned Laplacian);
    # kept because tiny weights can make it fail in floating point.
    if not lam > 0:
        raise GraphError(
            f"{where}: the signed follower Laplacian must be positive definite, got "
            f"λmin(L) = {lam:.6g}"
        )
    return gauge


def _faction(y: float) -> str:
    return "C(1) (cooperative with the leaders, Y = +1)" if y > 0 else \
        "C(2) (antagonistic to the leaders, Y = -1)"


@dataclass(frozen=True, eq=False)
class SwitchingTopologies:
    """The topologies ``σ = 1 … s`` of a switching signed leader-follower network.

    Construction checks, for every topology, what kang2025's analysis needs:
    undirected follower links (``a_ij = a_ji`` between followers), structural
    balance (the message names a cycle with an odd number of antagonistic
    links), every follower reached by a leader (Assumption 2), every leader in
    the camp of faction ``C(1)``, a positive definite signed follower
    Laplacian; and across topologies, one bipartition (Assumption 1: the
    message names the first follower whose faction differs).

    Parameters
    ----------
    networks : sequence of Network
        One network per topology, all with the same agent counts.
    names : sequence of str, optional
        One label per topology (default ``"sigma1"``, ``"sigma2"``, …).

    Attributes
    ----------
    gauge : numpy.ndarray
        ``Y_f``, the followers' gauge (``+1`` for ``C(1)``, ``-1`` for ``C(2)``).
    laplacians : tuple of numpy.ndarray
        The signed follower Laplacians ``L_σ^f`` (read-only).

    Raises
    ------
    GraphError
        If a check fails.
    DimensionError, SpecError
        On inconsistent agent counts or bad arguments.

    Examples
    --------
    Follower 1 hears leader 3; followers 1 and 2 are antagonistic:

    >>> net = Network.from_edges([[1, 3, 1.0], [1, 2, -1.0], [2, 1, -1.0]],
    ...                          n_followers=2, n_leaders=1)
    >>> top = SwitchingTopologies([net])
    >>> top.gauge.tolist(), top.factions
    ([1.0, -1.0], ((1,), (2,)))
    >>> top.laplacians[0].tolist()
    [[2.0, 1.0], [1.0, 1.0]]
    """

    networks: tuple[Network, ...]
    names: tuple[str, ...] = ()
    gauge: np.ndarray = field(init=False, repr=False)
    laplacians: tuple[np.ndarray, ...] = field(init=False, repr=False)
    _full_gauge: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        nets = tuple(self.networks) if isinstance(self.networks, Sequence) else None
        if not nets:
            raise SpecError("networks",
                            f"expected a non-empty sequence of Network, got {self.networks!r}")
        for k, net in enumerate(nets):
            if not isinstance(net, Network):
                raise SpecError(f"networks[{k}]", f"expected a Network, got {type(net).__name__}")
        names = (tuple(self.names) if self.names
                 else tuple(f"sigma{k + 1}" for k in range(len(nets))))
        if len(names) != len(nets) or not all(isinstance(n, str) and n for n in names):
            raise SpecError("names", f"expected {len(nets)} non-empty strings, got {self.names!r}")
        if len(set(names)) != len(names):
            raise SpecError("names", f"expected distinct names, got {list(names)!r}")
        first = nets[0]
        for k, net in enumerate(nets[1:], start=1):
            if (net.n_followers, net.n_leaders) != (first.n_followers, first.n_leaders):
                raise DimensionError(
                    f"networks[{k}]",
                    f"expected {first.n_followers} followers and {first.n_leaders} leaders (as "
                    f"topology 1), got {net.n_followers} and {net.n_leaders}",
                )
        gauges = [faction_gauge(net, f"topology {k + 1} ({names[k]})")
                  for k, net in enumerate(nets)]
        nf = first.n_followers
        for k in range(1, len(nets)):
            diff = np.flatnonzero(gauges[k][:nf] != gauges[0][:nf])
            if diff.size:
                i = int(diff[0])
                raise GraphError(
                    f"follower {i + 1} is in faction {_faction(gauges[0][i])} in topology 1 "
                    f"({names[0]}) but in {_faction(gauges[k][i])} in topology {k + 1} "
                    f"({names[k]}); kang2025 Assumption 1 needs the same bipartition in "
                    "every topology"
                )
        object.__setattr__(self, "networks", nets)
        object.__setattr__(self, "names", names)
        object.__setattr__(self, "gauge", readonly(gauges[0][:nf]))
        object.__setattr__(self, "laplacians", tuple(readonly(n.L11) for n in nets))
        object.__setattr__(self, "_full_gauge", readonly(gauges[0]))

    @property
    def n_followers(self) -> int:
        """Number of followers ``N``."""
        return self.networks[0].n_followers

    @property
    def n_leaders(self) -> int:
        """Number of leaders ``M``."""
        return self.networks[0].n_leaders

    @property
    def factions(self) -> tuple[tuple[int, ...], tuple[int, ...]]:
        """``(C(1), C(2))`` as 1-based follower ids."""
        y = self.gauge
        return (tuple(int(k) + 1 for k in np.flatnonzero(y > 0)),
                tuple(int(k) + 1 for k in np.flatnonzero(y < 0)))

    def containment_weights(self) -> tuple[np.ndarray, ...]:
        """``W̄_σ = -Y L_σ⁻¹ L_σ^l`` per topology (kang2025 Lemma 2).

        Row ``i`` gives the point ``Σ_j W̄_ij p_0j`` of the leaders' hull that the
        gauged position ``Y_i p_i`` of follower ``i`` is driven to; entries are
        nonnegative and rows sum to one.

        Examples
        --------
        >>> net = Network.from_edges([[1, 2, -1.0]], n_followers=1, n_leaders=1)
        >>> SwitchingTopologies([net]).containment_weights()[0].tolist()
        [[1.0]]
        """
        return tuple(readonly(apply_gauge(net, self._full_gauge).containment_weights())
                     for net in self.networks)

    def to_dict(self) -> dict[str, Any]:
        """The mapping form read by :func:`load_topologies` (which inverts it).

        Examples
        --------
        >>> top = load_topologies(KANG2025_TOPOLOGIES)
        >>> load_topologies(top.to_dict()).to_dict() == top.to_dict()
        True
        """
        return {
            "followers": self.n_followers,
            "leaders": self.n_leaders,
            "topology": [{"name": name, "edges": net.to_dict()["edges"]}
                         for name, net in zip(self.names, self.networks)],
        }


def load_topologies(text_or_mapping: str | Mapping[str, Any]) -> SwitchingTopologies:
    """Read switching topologies from TOML text or the equivalent mapping.

    The form (ids 1-based, followers first; list both directions of an
    undirected follower link)::

        followers = 8
        leaders = 4
        [[topology]]
        name = "sigma1"            # optional
        edges = [[receiver, sender, weight], ...]

    Parameters
    ----------
    text_or_mapping : str or mapping
        TOML text, or a mapping with keys ``followers``, ``leaders``,
        ``topology`` (a list of mappings with ``edges`` and optional ``name``).

    Raises
    ------
    SpecError
        On invalid TOML, a missing or unknown key, or a malformed value; the
        message names the field, e.g. ``topology[1].edges[3]`` (0-based).
    LimitError
        More agents than ``max_agents`` (field ``followers``) or topologies
        than ``max_topologies`` (field ``topology``), checked before any
        topology is built (:mod:`stability.limits`).
    GraphError
        If a topology fails a check of :class:`SwitchingTopologies`.

    Examples
    --------
    >>> top = load_topologies(KANG2025_TOPOLOGIES)
    >>> top.names, top.factions
    (('sigma1', 'sigma2'), ((1, 2, 3, 4), (5, 6, 7, 8)))
    >>> load_topologies({"followers": 1, "leaders": 1, "topology": [{"edges": [[1, 2, 1.0]]}],
    ...                  "leader": 2})  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    stability.errors.SpecError: leader: unknown key; expected keys ['followers', ...]
    """
    if isinstance(text_or_mapping, str):
        # the bounded reader (depth, digits, magnitude, non-finite), as for every config
        data: Any = parse_toml(text_or_mapping, what="toml")
    else:
        data = text_or_mapping
    if not isinstance(data, Mapping):
        raise SpecError("topologies", f"expected TOML text or a mapping, got {type(data).__name__}")
    keys = ["followers", "leaders", "topology"]
    for key in data:
        if key not in keys:
            raise SpecError(str(key), f"unknown key; expected keys {keys}")
    for key in keys:
        if key not in data:
            raise SpecError(key, "missing; expected keys " + str(keys))
    for key in ("followers", "leaders"):
        v = data[key]
        if isinstance(v, bool) or not isinstance(v, numbers.Integral) or v < 1:
            raise SpecError(key, f"expected an integer >= 1, got {v!r}")
    # Sizes before any topology is built: each costs N×N (followers = 1e9 asked for 6.94 EiB) and
    # the analysis repeats eigen-solves per topology.
    check_size(data["followers"] + data["leaders"], "max_agents", "followers", "agents (followers + leaders)")
    tops = data["topology"]
    if isinstance(tops, (str, bytes, Mapping)) or not isinstance(tops, Sequence) or not tops:
        raise SpecError("topology", "expected a non-empty list of tables ([[topology]]), got "
                        f"{tops!r}")
    check_size(len(tops), "max_topologies", "topology", "topologies")
    nets, names = [], []
    for t, top in enumerate(tops):
        where = f"topology[{t}]"
        if not isinstance(top, Mapping):
            raise SpecError(where, f"expected a table, got {type(top).__name__}")
        for key in top:
            if key not in ("name", "edges"):
                raise SpecError(f"{where}.{key}", "unknown key; expected keys ['edges', 'name']")
        if "edges" not in top:
            raise SpecError(f"{where}.edges", "missing; expected [[receiver, sender, weight], ...]")
        name = top.get("name", f"sigma{t + 1}")
        if not isinstance(name, str) or not name:
            raise SpecError(f"{where}.name", f"expected a non-empty string, got {name!r}")
        edges = top["edges"]
        if isinstance(edges, (str, bytes, Mapping)) or not isinstance(edges, Sequence):
            raise SpecError(f"{where}.edges",
                            f"expected a list of [receiver, sender, weight], got {edges!r}")
        try:
            net = Network.from_edges(edges, n_followers=data["followers"],
                                     n_leaders=data["leaders"])
        except SpecError as exc:
            raise prefixed(exc, where) from None
        except GraphError as exc:
            raise GraphError(f"{where}.{exc}") from None
        nets.append(net)
        names.append(name)
    return SwitchingTopologies(tuple(nets), tuple(names))
