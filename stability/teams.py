"""Communication graphs for test teams: rings, lines, stars, grids and random directed graphs.

Every generator returns a :class:`~stability.network.Network` of ``n_followers`` followers (numbered
first) and ``n_leaders`` leaders in which every follower is reached by a leader along directed edges
(Assumption 1 of the containment designs): the follower graph carries a spanning forest rooted at the
followers the leaders talk to. Weights are ``weight`` on every edge. Leader ``j`` (0-based) is heard
by the followers ``pinned(j)``: by default the leaders are spread evenly over the followers' order, so
that each leader is heard by at least one follower and a team with several leaders has a hull to be
contained in. Nothing here is random except :func:`random_team`, which is reproducible from ``seed``.

The edges are built as ``[receiver, sender, weight]`` rows (1-based ids), the format of
``Network.from_edges`` and of a config's ``[network] edges``; :func:`team_edges` gives them without
building the network, for a config file or a campaign.

Examples
--------
>>> net = ring_team(4, n_leaders=2)
>>> net.n_followers, net.n_leaders
(4, 2)
>>> net.L11.tolist()
[[2.0, 0.0, 0.0, -1.0], [-1.0, 1.0, 0.0, 0.0], [0.0, -1.0, 2.0, 0.0], [0.0, 0.0, -1.0, 1.0]]
>>> grid_team(2, 3).n_followers
6
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Literal

import numpy as np

from stability.errors import SpecError
from stability.network import Network

__all__ = ["TEAM_SHAPES", "grid_team", "line_team", "random_team", "ring_team", "star_team", "team_edges",
           "team_network"]

#: The shapes :func:`team_edges` knows.
TEAM_SHAPES = ("ring", "line", "star", "grid", "random")

_Edge = list[float]


def _positive_int(value: object, field: str, minimum: int = 1) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or int(value) < minimum:
        raise SpecError(field, f"expected an integer ≥ {minimum}, got {value!r}")
    return int(value)


def _weight(value: object) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not 0 < float(value) < np.inf:
        raise SpecError("weight", f"expected a finite number > 0, got {value!r}")
    return float(value)


def _pinned(n_followers: int, n_leaders: int) -> list[int]:
    # leader j is heard by the follower at position ⌊j·M/L⌋ of the followers' order (0-based)
    return [(j * n_followers) // n_leaders for j in range(n_leaders)]


def _with_leaders(pairs: set[tuple[int, int]], n_followers: int, n_leaders: int,
                  pinned: Sequence[int] | None) -> set[tuple[int, int]]:
    roots = _pinned(n_followers, n_leaders) if pinned is None else list(pinned)
    if len(roots) != n_leaders:
        raise SpecError("pinned", f"expected one follower per leader ({n_leaders}), got {len(roots)}")
    for j, follower in enumerate(roots):
        follower = _positive_int(follower, f"pinned[{j}]", 0)
        if follower >= n_followers:
            raise SpecError(f"pinned[{j}]", f"expected a follower index < {n_followers}, got {follower}")
        pairs.add((follower, n_followers + j))
    return pairs


def _rows(pairs: set[tuple[int, int]], weight: float) -> list[_Edge]:
    return [[receiver + 1, sender + 1, weight] for receiver, sender in sorted(pairs)]


def team_edges(shape: Literal["ring", "line", "star", "grid", "random"], n_followers: int, *, n_leaders: int = 1,
               weight: float = 1.0, bidirectional: bool = False, columns: int | None = None,
               extra_edges: int | None = None, leader_links: int | None = None, seed: int = 0,
               pinned: Sequence[int] | None = None) -> list[_Edge]:
    """The ``[receiver, sender, weight]`` rows (1-based) of a team of the given shape.

    Parameters
    ----------
    shape : {"ring", "line", "star", "grid", "random"}
        ``ring``: follower k hears follower k − 1 (cyclically); ``line``: the same without the edge
        closing the ring; ``star``: every other follower hears follower 0; ``grid``: followers on a
        ``rows × columns`` grid, each hears its left and upper neighbours (a spanning tree rooted at the
        corner); ``random``: a directed ring, ``extra_edges`` random follower edges (default M) and each
        leader heard by ``leader_links`` random followers (default ⌈M/4⌉), drawn from ``seed``.
    n_followers : int
        M ≥ 1 (for ``grid``: rows × ``columns``).
    n_leaders : int, optional
        At least 1.
    weight : float, optional
        The weight of every edge (> 0: a cooperative graph).
    bidirectional : bool, optional
        Add the reverse of every follower edge (undirected follower graph); not for ``random``.
    columns : int, optional
        Grid width (``grid`` only; M must be a multiple of it).
    extra_edges, leader_links, seed : int, optional
        ``random`` only.
    pinned : sequence of int, optional
        The 0-based follower that hears each leader (deterministic shapes); default spread evenly.

    Raises
    ------
    SpecError
        Naming the argument and the value.

    Examples
    --------
    >>> team_edges("line", 3, n_leaders=1)
    [[1, 4, 1.0], [2, 1, 1.0], [3, 2, 1.0]]
    """
    M = _positive_int(n_followers, "n_followers")
    L = _positive_int(n_leaders, "n_leaders")
    w = _weight(weight)
    if shape not in TEAM_SHAPES:
        raise SpecError("shape", f"expected one of {', '.join(TEAM_SHAPES)}, got {shape!r}")
    pairs: set[tuple[int, int]] = set()
    if shape == "random":
        if bidirectional or pinned is not None:
            raise SpecError("shape", "a random team draws its own links: bidirectional and pinned do not apply")
        rng = np.random.default_rng(_positive_int(seed, "seed", 0))
        pairs = {(k, (k - 1) % M) for k in range(M)} if M > 1 else set()
        extra = M if extra_edges is None else _positive_int(extra_edges, "extra_edges", 0)
        target = min(len(pairs) + extra, M * (M - 1))
        while len(pairs) < target:
            receiver, sender = (int(v) for v in rng.integers(0, M, 2))
            if receiver != sender:
                pairs.add((receiver, sender))
        links = -(-M // 4) if leader_links is None else _positive_int(leader_links, "leader_links")
        if links > M:
            raise SpecError("leader_links", f"expected at most n_followers = {M}, got {links}")
        for j in range(L):
            for follower in rng.choice(M, links, replace=False):
                pairs.add((int(follower), M + j))
        return _rows(pairs, w)
    if shape == "ring":
        pairs = {(k, (k - 1) % M) for k in range(M)} if M > 1 else set()
    elif shape == "line":
        pairs = {(k, k - 1) for k in range(1, M)}
    elif shape == "star":
        pairs = {(k, 0) for k in range(1, M)}
    else:  # grid
        if columns is None:
            raise SpecError("columns", "a grid needs its width, got None")
        width = _positive_int(columns, "columns")
        if M % width:
            raise SpecError("columns", f"expected a divisor of n_followers = {M}, got {width}")
        for k in range(M):
            row, col = divmod(k, width)
            if col:
                pairs.add((k, k - 1))
            if row:
                pairs.add((k, k - width))
    if bidirectional:
        pairs |= {(sender, receiver) for receiver, sender in pairs}
    return _rows(_with_leaders(pairs, M, L, pinned), w)


def team_network(shape: Literal["ring", "line", "star", "grid", "random"], n_followers: int, *,
                 n_leaders: int = 1, **options: object) -> Network:
    """:func:`team_edges` made a :class:`~stability.network.Network` (Assumption 1 checked).

    Examples
    --------
    >>> team_network("star", 5, n_leaders=2).n_agents
    7
    """
    edges = team_edges(shape, n_followers, n_leaders=n_leaders, **options)  # type: ignore[arg-type]
    network = Network.from_edges(edges, n_followers=n_followers, n_leaders=n_leaders)
    network.check_leader_reachability()
    return network


def ring_team(n_followers: int, *, n_leaders: int = 1, weight: float = 1.0, bidirectional: bool = False,
              pinned: Sequence[int] | None = None) -> Network:
    """A (directed or undirected) ring of followers, the leaders heard by evenly spread followers."""
    return team_network("ring", n_followers, n_leaders=n_leaders, weight=weight, bidirectional=bidirectional,
                        pinned=pinned)


def line_team(n_followers: int, *, n_leaders: int = 1, weight: float = 1.0, bidirectional: bool = False,
              pinned: Sequence[int] | None = None) -> Network:
    """A line of followers (follower k hears k − 1), the leaders heard by evenly spread followers."""
    return team_network("line", n_followers, n_leaders=n_leaders, weight=weight, bidirectional=bidirectional,
                        pinned=pinned)


def star_team(n_followers: int, *, n_leaders: int = 1, weight: float = 1.0, bidirectional: bool = False,
              pinned: Sequence[int] | None = None) -> Network:
    """Every follower hears follower 0 (the hub); the leaders heard by evenly spread followers."""
    return team_network("star", n_followers, n_leaders=n_leaders, weight=weight, bidirectional=bidirectional,
                        pinned=pinned)


def grid_team(rows: int, columns: int, *, n_leaders: int = 1, weight: float = 1.0, bidirectional: bool = False,
              pinned: Sequence[int] | None = None) -> Network:
    """Followers on a ``rows × columns`` grid, each hearing its left and upper neighbours."""
    M = _positive_int(rows, "rows") * _positive_int(columns, "columns")
    return team_network("grid", M, n_leaders=n_leaders, weight=weight, bidirectional=bidirectional,
                        columns=columns, pinned=pinned)


def random_team(n_followers: int, *, n_leaders: int = 1, seed: int = 0, weight: float = 1.0,
                extra_edges: int | None = None, leader_links: int | None = None) -> Network:
    """A directed ring, ``extra_edges`` random follower edges and random leader links, from ``seed``.

    Examples
    --------
    >>> random_team(16, n_leaders=3, seed=1) == random_team(16, n_leaders=3, seed=1)
    True
    """
    return team_network("random", n_followers, n_leaders=n_leaders, seed=seed, weight=weight,
                        extra_edges=extra_edges, leader_links=leader_links)
