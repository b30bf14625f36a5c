"""The communication network of a leader-follower multi-agent system.

Conventions (used throughout the toolbox):

* Agents are numbered **followers first, then leaders**.  User-facing ids are
  1-based: agent 1 is the first follower, agent ``n_followers + 1`` the first
  leader.  Messages say "follower k" / "leader k (agent i)".
* ``adjacency[i, j] != 0`` means agent i **receives** from agent j
  (information flows j -> i).
* Weights are signed: positive cooperative, negative antagonistic.  Degrees
  use absolute values, so the Laplacian is ``L = D - A`` with
  ``D = diag(sum_j |a_ij|)``.
* Leaders receive from nobody: a leader's row of the adjacency is zero.

With ``f = n_followers`` the Laplacian splits as ``[[L11, L12], [0, 0]]``
where ``L11`` is ``f x f`` and ``L12`` is ``f x n_leaders``.
"""

from __future__ import annotations

import numbers
from collections import deque
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from stability._checks import real_array
from stability.errors import DimensionError, GraphError, SpecError
from stability.limits import check_size

__all__ = ["Network", "agent_label", "WEIGHT_LIMIT"]

#: Largest ``|a_ij|`` and largest degree ``Σ_j |a_ij|`` of a network.  The Laplacian's entries are
#: then at most 1e100 and a product of two of them (``L11²``, ``L ⊗ BG``, an eigen-solver's
#: rotation) at most ``N·1e200``, finite in float64 (1.8e308) for any ``N`` within ``max_agents``;
#: two symmetric weights of 1e308 made ``L`` overflow to a singular matrix instead (issue 19, F17).
WEIGHT_LIMIT = 1e100


def agent_label(index: int, n_followers: int) -> str:
    """Name the agent with 0-based ``index`` for messages (1-based ids, followers first).

    Examples
    --------
    >>> agent_label(0, 8), agent_label(9, 8)
    ('follower 1', 'leader 2 (agent 10)')
    """
    if index < n_followers:
        return f"follower {index + 1}"
    return f"leader {index - n_followers + 1} (agent {index + 1})"


def _count(value: Any, field: str, minimum: int) -> int:
    # bool is an int subclass; ``n_leaders=True`` is a bug, not a count.
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise SpecError(field, f"expected an integer >= {minimum}, got {value!r}")
    if value < minimum:
        raise SpecError(field, f"expected an integer >= {minimum}, got {value}")
    return int(value)


def _square_float(matrix: Any, field: str) -> np.ndarray:
    """Return a fresh float64 copy of a real square matrix."""
    if isinstance(matrix, np.ndarray) and matrix.dtype.kind == "c":
        raise SpecError(field, f"expected real entries, got dtype {matrix.dtype}")
    if isinstance(matrix, np.ndarray) and matrix.dtype.kind in "fiu":
        arr = np.array(matrix, dtype=np.float64, copy=True)
    else:
        # lists (configs) and object arrays are read strictly: numpy would make true or "1" a weight of 1
        arr = real_array(matrix, field, (None, None))
    if arr.ndim != 2 or arr.shape[0] != arr.shape[1]:
        raise DimensionError(field, f"expected a square N×N matrix, got shape {arr.shape}")
    return arr


def _import_networkx(caller: str) -> Any:
    try:
        import networkx  # optional dependency: only the networkx bridges need it
    except ImportError:
        raise ImportError(
            f"{caller} needs networkx; install it with `pip install networkx` "
            "(or `pip install netcontrol-toolbox[graph]`)"
        ) from None
    return networkx


def _real_weight(value: Any, field: str) -> float:
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise SpecError(field, f"expected a real nonzero weight, got {value!r}")
    w = float(value)
    if not np.isfinite(w) or w == 0.0:
        raise SpecError(field, f"expected a finite nonzero weight, got {w!r}")
    if abs(w) > WEIGHT_LIMIT:
        raise SpecError(field, f"weight {w:g} is too large (|w| ≤ {WEIGHT_LIMIT:g} keeps the Laplacian and its "
                               "products finite in float64)")
    return w


def _check_degrees(a: np.ndarray, n_followers: int, field: str) -> None:
    """Every degree ``Σ_j |a_ij|`` at most :data:`WEIGHT_LIMIT` (entries already are), naming the agent."""
    degrees = np.abs(a).sum(axis=1)
    big = np.flatnonzero(degrees > WEIGHT_LIMIT)
    if big.size:
        i = int(big[0])
        raise SpecError(field, f"{agent_label(i, n_followers)} has degree Σ|a_ij| = {degrees[i]:g}, too large "
                               f"(≤ {WEIGHT_LIMIT:g} keeps the Laplacian and its products finite in float64)")


def _check_agents(n_followers: int, n_leaders: int, field: str) -> None:
    # before anything N×N is allocated: followers = 1e9 asked numpy for 6.94 EiB
    check_size(n_followers + n_leaders, "max_agents", field, "agents (followers + leaders)")


@dataclass(frozen=True, eq=False)
class Network:
    """A weighted, signed, directed leader-follower communication graph.

    Parameters
    ----------
    adjacency : array_like, shape (N, N)
        ``adjacency[i, j] != 0`` means agent i receives from agent j.  Stored
        as a read-only float64 copy.  Must be finite with a zero diagonal, and
        the leaders' rows (the last ``n_leaders``) must be zero.
    n_followers : int
        Number of followers (>= 1); they are agents ``1 .. n_followers``.
    n_leaders : int
        Number of leaders (>= 0); they are the last ``n_leaders`` agents.

    Raises
    ------
    DimensionError
        If ``adjacency`` is not ``N×N`` with ``N = n_followers + n_leaders``.
    SpecError
        If a count is invalid or an entry is not finite.
    GraphError
        If an agent receives from itself or a leader receives from anyone.

    Examples
    --------
    Follower 1 hears leader 1 (agent 3); follower 2 hears follower 1:

    >>> net = Network([[0, 0, 1], [2, 0, 0], [0, 0, 0]], n_followers=2, n_leaders=1)
    >>> net.laplacian.tolist()
    [[1.0, 0.0, -1.0], [-2.0, 2.0, 0.0], [0.0, 0.0, 0.0]]
    >>> net.L11.tolist(), net.L12.tolist()
    ([[1.0, 0.0], [-2.0, 2.0]], [[-1.0], [0.0]])
    """

    adjacency: np.ndarray
    n_followers: int
    n_leaders: int

    def __post_init__(self) -> None:
        nf = _count(self.n_followers, "n_followers", 1)
        nl = _count(self.n_leaders, "n_leaders", 0)
        a = _square_float(self.adjacency, "adjacency")
        n = nf + nl
        if a.shape != (n, n):
            raise DimensionError(
                "adjacency",
                f"expected {n}×{n} (n_followers + n_leaders = {nf} + {nl}), "
                f"got {a.shape[0]}×{a.shape[1]}",
            )
        bad = np.argwhere(~np.isfinite(a))
        if bad.size:
            i, j = bad[0]
            raise SpecError(
                "adjacency",
                f"expected finite entries, got a[{i + 1}][{j + 1}] = {a[i, j]} "
                f"({agent_label(i, nf)} receiving from {agent_label(j, nf)})",
            )
        big = np.argwhere(np.abs(a) > WEIGHT_LIMIT)
        if big.size:
            i, j = big[0]
            raise SpecError(
                "adjacency",
                f"weight a[{i + 1}][{j + 1}] = {a[i, j]:g} ({agent_label(i, nf)} receiving from "
                f"{agent_label(j, nf)}) is too large (|w| ≤ {WEIGHT_LIMIT:g} keeps the Laplacian and its "
                "products finite in float64)",
            )
        _check_degrees(a, nf, "adjacency")
        loops = np.flatnonzero(np.diag(a))
        if loops.size:
            raise GraphError(
                "adjacency: expected a zero diagonal (no self-loops), got "
                + ", ".join(f"a[{i + 1}][{i + 1}] = {a[i, i]} ({agent_label(i, nf)})" for i in loops)
            )
        for k in range(nl):
            senders = np.flatnonzero(a[nf + k])
            if senders.size:
                raise GraphError(
                    f"adjacency: {agent_label(nf + k, nf)} receives from "
                    + ", ".join(agent_label(j, nf) for j in senders)
                    + "; leaders receive from nobody (their rows must be zero)"
                )
        a = a + 0.0  # turns -0.0 into 0.0 so equal networks hash equally
        a.setflags(write=False)
        object.__setattr__(self, "adjacency", a)
        object.__setattr__(self, "n_followers", nf)
        object.__setattr__(self, "n_leaders", nl)

    # -- value semantics (the generated ones would compare arrays ambiguously)
    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Network):
            return NotImplemented
        return (
            self.n_followers == other.n_followers
            and self.n_leaders == other.n_leaders
            and np.array_equal(self.adjacency, other.adjacency)
        )

    def __hash__(self) -> int:
        return hash((self.n_followers, self.n_leaders, self.adjacency.tobytes()))

    # -- constructors -------------------------------------------------------
    @classmethod
    def from_edges(
        cls, edges: Iterable[Sequence[Any]], *, n_followers: int, n_leaders: int
    ) -> Network:
        """Build a network from ``[[receiver, sender, weight], ...]`` (1-based ids).

        Parameters
        ----------
        edges : iterable of (int, int, float)
            Each edge says that agent ``receiver`` hears agent ``sender``
            with the (signed, nonzero) ``weight``.
        n_followers, n_leaders : int
            Agent counts; ids run from 1 to ``n_followers + n_leaders``.

        Raises
        ------
        SpecError
            On a malformed edge, an id out of range, a self-loop, a zero,
            non-finite or too large weight (``|w| > WEIGHT_LIMIT``), or a
            duplicate edge (the message gives ``edges[k]`` with the 0-based
            index and the offending value); a degree above ``WEIGHT_LIMIT``
            (field ``edges``, naming the agent).
        LimitError
            More agents than ``max_agents`` (:mod:`stability.limits`), before
            the ``N×N`` adjacency is allocated.
        GraphError
            If an edge makes a leader receive.

        Examples
        --------
        >>> net = Network.from_edges([[1, 3, 1.0], [2, 1, -0.5]], n_followers=2, n_leaders=1)
        >>> net.adjacency.tolist()
        [[0.0, 0.0, 1.0], [-0.5, 0.0, 0.0], [0.0, 0.0, 0.0]]
        """
        nf = _count(n_followers, "n_followers", 1)
        nl = _count(n_leaders, "n_leaders", 0)
        _check_agents(nf, nl, "n_followers + n_leaders")
        n = nf + nl
        a = np.zeros((n, n))
        seen: dict[tuple[int, int], int] = {}
        for k, edge in enumerate(edges):
            field = f"edges[{k}]"
            if isinstance(edge, (str, bytes)) or not isinstance(edge, Sequence) or len(edge) != 3:
                raise SpecError(field, f"expected [receiver, sender, weight], got {edge!r}")
            ids = []
            for role, value in zip(("receiver", "sender"), edge[:2]):
                if isinstance(value, bool) or not isinstance(value, numbers.Integral):
                    raise SpecError(field, f"{role}: expected an integer agent id, got {value!r}")
                if not 1 <= value <= n:
                    raise SpecError(
                        field, f"{role}: expected an agent id in 1..{n}, got {value}"
                    )
                ids.append(int(value) - 1)
            i, j = ids
            w = _real_weight(edge[2], field)
            if i == j:
                raise SpecError(
                    field, f"self-loop on agent {i + 1} ({agent_label(i, nf)}): {list(edge)!r}"
                )
            if i >= nf:
                raise GraphError(
                    f"{field} = {list(edge)!r}: {agent_label(i, nf)} would receive from "
                    f"{agent_label(j, nf)}; leaders receive from nobody"
                )
            if (i, j) in seen:
                raise SpecError(
                    field,
                    f"duplicate edge {i + 1} <- {j + 1} (already given as edges[{seen[i, j]}]): "
                    f"{list(edge)!r}",
                )
            seen[i, j] = k
            a[i, j] = w
        _check_degrees(a, nf, "edges")
        return cls(a, n_followers=nf, n_leaders=nl)

    @classmethod
    def from_adjacency(cls, matrix: Any, *, n_followers: int) -> Network:
        """Build a network from an ``N×N`` adjacency; the last ``N - n_followers`` agents lead.

        Examples
        --------
        >>> Network.from_adjacency([[0, 1], [0, 0]], n_followers=1).n_leaders
        1
        """
        nf = _count(n_followers, "n_followers", 1)
        a = _square_float(matrix, "adjacency")
        if nf > a.shape[0]:
            raise DimensionError(
                "n_followers",
                f"expected at most {a.shape[0]} (the adjacency's size), got {nf}",
            )
        return cls(a, n_followers=nf, n_leaders=a.shape[0] - nf)

    @classmethod
    def from_networkx(
        cls, graph: Any, *, followers: Sequence[Any], leaders: Sequence[Any]
    ) -> Network:
        """Build a network from a ``networkx.DiGraph``.

        **Edge convention:** an edge ``u -> v`` means information flows from
        ``u`` to ``v``, i.e. **v receives from u**, so it sets
        ``adjacency[v, u] = weight``.  (This is the transpose of
        ``networkx.to_numpy_array``.)  A missing ``weight`` attribute counts as
        1.0, as in networkx.  ``followers`` and ``leaders`` list every node
        exactly once and fix the agent order.

        Requires the optional dependency networkx (``pip install
        netcontrol-toolbox[graph]``).

        Examples
        --------
        >>> import networkx as nx
        >>> g = nx.DiGraph()
        >>> g.add_edge("boss", "a", weight=2.0)   # a hears boss
        >>> g.add_edge("a", "b")                  # b hears a, weight 1
        >>> net = Network.from_networkx(g, followers=["a", "b"], leaders=["boss"])
        >>> net.adjacency.tolist()
        [[0.0, 0.0, 2.0], [1.0, 0.0, 0.0], [0.0, 0.0, 0.0]]
        """
        nx = _import_networkx("Network.from_networkx")
        if not isinstance(graph, nx.DiGraph) or graph.is_multigraph():
            raise SpecError(
                "graph",
                f"expected a networkx.DiGraph (not a multigraph), got {type(graph).__name__}; "
                "for an undirected graph pass graph.to_directed()",
            )
        followers, leaders = list(followers), list(leaders)
        order = followers + leaders
        index: dict[Any, int] = {}
        for k, node in enumerate(order):
            if node in index:
                raise SpecError("followers/leaders", f"node {node!r} is listed twice")
            index[node] = k
        missing = [v for v in graph.nodes if v not in index]
        if missing:
            raise SpecError("followers/leaders", f"graph nodes not listed: {missing!r}")
        absent = [v for v in order if v not in graph]
        if absent:
            raise SpecError("followers/leaders", f"listed nodes not in the graph: {absent!r}")
        n = len(order)
        a = np.zeros((n, n))
        for u, v, data in graph.edges(data=True):
            field = f"graph.edges[{u!r}, {v!r}]['weight']"
            if u == v:
                raise SpecError(field, f"self-loop on node {u!r}")
            a[index[v], index[u]] = _real_weight(data.get("weight", 1.0), field)
        nf = _count(len(followers), "len(followers)", 1)
        return cls(a, n_followers=nf, n_leaders=len(leaders))

    def to_networkx(self, *, nodes: Sequence[Any] | None = None) -> Any:
        """Return a ``networkx.DiGraph`` with edge ``j -> i`` for each ``a[i, j] != 0``.

        Parameters
        ----------
        nodes : sequence, optional
            Node labels in agent order (followers then leaders); default the
            1-based ids.  Each node gets a ``role`` attribute.

        Examples
        --------
        >>> net = Network.from_edges([[1, 2, 3.0]], n_followers=1, n_leaders=1)
        >>> list(net.to_networkx().edges(data="weight"))
        [(2, 1, 3.0)]
        """
        nx = _import_networkx("Network.to_networkx")
        labels = list(range(1, self.n_agents + 1)) if nodes is None else list(nodes)
        if len(labels) != self.n_agents or len(set(labels)) != self.n_agents:
            raise SpecError("nodes", f"expected {self.n_agents} distinct labels, got {labels!r}")
        g = nx.DiGraph()
        for k, v in enumerate(labels):
            g.add_node(v, role="follower" if k < self.n_followers else "leader")
        for i, j in np.argwhere(self.adjacency):
            g.add_edge(labels[j], labels[i], weight=float(self.adjacency[i, j]))
        return g

    def to_dict(self) -> dict[str, Any]:
        """Return a JSON-ready edge-list form; :meth:`from_dict` inverts it exactly.

        Examples
        --------
        >>> net = Network.from_edges([[1, 2, 0.5]], n_followers=1, n_leaders=1)
        >>> net.to_dict()
        {'n_followers': 1, 'n_leaders': 1, 'edges': [[1, 2, 0.5]]}
        >>> Network.from_dict(net.to_dict()) == net
        True
        """
        edges = [[int(i) + 1, int(j) + 1, float(self.adjacency[i, j])]
                 for i, j in np.argwhere(self.adjacency)]
        return {"n_followers": self.n_followers, "n_leaders": self.n_leaders, "edges": edges}

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> Network:
        """Rebuild a network from :meth:`to_dict` output.

        Examples
        --------
        >>> Network.from_dict({"n_followers": 1, "n_leaders": 1, "edges": [[1, 2, 1.0]]}).n_agents
        2
        """
        if not isinstance(data, Mapping):
            raise SpecError("network", f"expected a mapping, got {type(data).__name__}")
        keys = {"n_followers", "n_leaders", "edges"}
        if set(data) != keys:
            raise SpecError(
                "network",
                f"expected keys {sorted(keys)}, missing {sorted(keys - set(data))}, "
                f"unknown {sorted(map(str, set(data) - keys))}",
            )
        return cls.from_edges(
            data["edges"], n_followers=data["n_followers"], n_leaders=data["n_leaders"]
        )

    # -- matrices -----------------------------------------------------------
    @property
    def n_agents(self) -> int:
        """Total number of agents, ``n_followers + n_leaders``."""
        return self.n_followers + self.n_leaders

    @property
    def laplacian(self) -> np.ndarray:
        """``L = D - A`` with ``D = diag(sum_j |a_ij|)`` (a fresh ``N×N`` array).

        Examples
        --------
        >>> Network([[0, -2], [0, 0]], n_followers=1, n_leaders=1).laplacian.tolist()
        [[2.0, 2.0], [0.0, 0.0]]
        """
        a = self.adjacency
        return np.diag(np.abs(a).sum(axis=1)) - a

    @property
    def L11(self) -> np.ndarray:
        """Follower block ``L[:f, :f]`` of the Laplacian (``f = n_followers``)."""
        return self.laplacian[: self.n_followers, : self.n_followers]

    @property
    def L12(self) -> np.ndarray:
        """Followers-from-leaders block ``L[:f, f:]`` (shape ``f × n_leaders``)."""
        return self.laplacian[: self.n_followers, self.n_followers :]

    @property
    def follower_laplacian(self) -> np.ndarray:
        """Laplacian of the follower-only subgraph (zhou2025's ``L3``).

        Unlike :attr:`L11`, the degrees count follower neighbours only, so the
        links from leaders do not appear at all.

        Examples
        --------
        >>> net = Network([[0, 1, 5], [0, 0, 0], [0, 0, 0]], n_followers=2, n_leaders=1)
        >>> net.follower_laplacian.tolist(), net.L11.tolist()
        ([[1.0, -1.0], [0.0, 0.0]], [[6.0, -1.0], [0.0, 0.0]])
        """
        f = self.n_followers
        a = self.adjacency[:f, :f]
        return np.diag(np.abs(a).sum(axis=1)) - a

    @property
    def is_signed(self) -> bool:
        """Whether some weight is negative (antagonistic)."""
        return bool((self.adjacency < 0).any())

    # -- checks ---------------------------------------------------------------
    def reachable_followers(self) -> tuple[int, ...]:
        """1-based ids of the followers reached from some leader along directed paths.

        Information flows ``j -> i`` when ``a[i, j] != 0``; signs do not matter.

        Examples
        --------
        >>> net = Network.from_edges([[1, 4, 1.0], [3, 2, 1.0]], n_followers=3, n_leaders=1)
        >>> net.reachable_followers()
        (1,)
        """
        hears = self.adjacency != 0
        reached = np.zeros(self.n_agents, dtype=bool)
        queue = deque(range(self.n_followers, self.n_agents))
        reached[self.n_followers :] = True
        while queue:
            j = queue.popleft()
            # the agents that receive from j
            for i in np.flatnonzero(hears[:, j] & ~reached):
                reached[i] = True
                queue.append(int(i))
        return tuple(int(i) + 1 for i in np.flatnonzero(reached[: self.n_followers]))

    def check_leader_reachability(self) -> None:
        """Raise :class:`GraphError` naming the followers no leader reaches.

        Examples
        --------
        >>> net = Network.from_edges([[1, 3, 1.0]], n_followers=2, n_leaders=1)
        >>> net.check_leader_reachability()  # doctest: +ELLIPSIS
        Traceback (most recent call last):
        ...
        stability.errors.GraphError: follower 2 is not reachable from any leader ...
        """
        reached = set(self.reachable_followers())
        missing = [k for k in range(1, self.n_followers + 1) if k not in reached]
        if not missing:
            return
        who = ", ".join(f"follower {k}" for k in missing)
        verb = "is" if len(missing) == 1 else "are"
        why = " (the network has no leaders)" if self.n_leaders == 0 else ""
        raise GraphError(
            f"{who} {verb} not reachable from any leader along directed paths{why}; "
            "every follower must hear a leader directly or through other followers"
        )

    def check_L11_invertible(self, *, rtol: float | None = None) -> None:
        """Raise :class:`GraphError` if ``L11`` is singular to working precision.

        ``L11`` counts as singular when its smallest singular value is at most
        ``rtol`` times its largest; the default ``rtol`` is
        ``n_followers * machine epsilon`` (numpy's ``matrix_rank`` rule).

        In exact arithmetic, leader reachability of every follower makes
        ``L11`` nonsingular whatever the signs (it is then weakly chained
        diagonally dominant); for cooperative graphs the converse holds too,
        so the message also names any unreachable followers.

        Examples
        --------
        >>> Network.from_edges([[1, 2, 1.0]], n_followers=1, n_leaders=1).check_L11_invertible()
        """
        if rtol is not None and not rtol >= 0:
            raise SpecError("rtol", f"expected a nonnegative tolerance, got {rtol!r}")
        s = np.linalg.svd(self.L11, compute_uv=False)
        tol = self.n_followers * np.finfo(float).eps if rtol is None else float(rtol)
        if s[-1] > tol * s[0]:
            return
        cond = np.inf if s[-1] == 0 else s[0] / s[-1]
        reached = set(self.reachable_followers())
        unreached = [k for k in range(1, self.n_followers + 1) if k not in reached]
        hint = ""
        if unreached:
            names = ", ".join(f"follower {k}" for k in unreached)
            hint = f"; not reachable from any leader: {names}"
        raise GraphError(
            f"L11 ({self.n_followers}×{self.n_followers} follower block of the Laplacian) is "
            f"singular: smallest singular value {s[-1]:.3g}, condition number {cond:.3g} "
            f"(threshold rtol = {tol:.3g}){hint}"
        )

    def containment_weights(self, *, rtol: float = 1e-9) -> np.ndarray:
        """Return ``W = -L11^{-1} L12``: where each follower converges in the leaders' hull.

        For a cooperative graph in which every follower is reachable from a
        leader, ``W`` is row-stochastic, and the containment dynamics
        ``x_f' = -L11 x_f - L12 x_l`` settle at ``x_f = W x_l``.  This is
        checked: every entry must be ``>= -rtol`` and every row must sum to 1
        within ``rtol``.  Since each row sums to 1, ``rtol`` is relative to the
        row sum.  Entries in ``[-rtol, 0)`` are rounding noise and are returned
        as 0.

        Raises
        ------
        GraphError
            If the graph is signed (use the gauge transformation of
            :func:`stability.balance.structural_balance` first), has no
            leaders, ``L11`` is singular, or the check fails (naming the
            follower rows and their values).

        Examples
        --------
        >>> net = Network.from_edges([[1, 2, 1.0], [1, 3, 3.0]], n_followers=1, n_leaders=2)
        >>> net.containment_weights().tolist()
        [[0.25, 0.75]]
        """
        if self.is_signed:
            raise GraphError(
                "containment weights need a cooperative graph (all weights >= 0); this one "
                "has negative weights: for a structurally balanced graph apply the gauge "
                "transformation D A D (stability.balance.structural_balance, apply_gauge) first"
            )
        if self.n_leaders == 0:
            raise GraphError("containment weights need at least one leader; the network has none")
        if not rtol >= 0:
            raise SpecError("rtol", f"expected a nonnegative tolerance, got {rtol!r}")
        self.check_L11_invertible()
        w = np.linalg.solve(self.L11, -self.L12)
        _check_row_stochastic(w, rtol)
        w[(w < 0)] = 0.0
        return w


def _check_row_stochastic(w: np.ndarray, rtol: float) -> None:
    """Raise :class:`GraphError` naming follower rows that are not stochastic."""
    problems = []
    for k, row in enumerate(w):
        neg = row < -rtol
        total = row.sum()
        if neg.any() or abs(total - 1.0) > rtol:
            problems.append(
                f"follower {k + 1}: row {np.array2string(row, precision=6)} "
                f"(sum {total:.12g}, min {row.min():.3g})"
            )
    if problems:
        raise GraphError(
            f"containment weights W = -L11^-1 L12 are not nonnegative with unit row sums "
            f"(rtol = {rtol:g}); ill-conditioned L11? " + "; ".join(problems)
        )
