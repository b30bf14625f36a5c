"""Switching signed topologies for bipartite containment (kang2025 §3.3, Theorem 1).

kang2025 (Kang et al., Drones 2025, 9, 725) steers second-order followers into
the leaders' convex hull (one faction) or its mirror image (the other faction)
while the signed communication graph switches among finitely many topologies
with a dwell time ``T_c``.  This module holds the graph-and-gain side of its
analysis, which needs no SDP solver:

* :class:`SwitchingTopologies` — the topologies with their checks (undirected
  signed follower links, structural balance, every follower reached by a
  leader, all leaders in one camp, ``L ≻ 0``, one bipartition for every
  topology), and :func:`load_topologies` for the TOML form.
* :func:`xi_matrices` — the four ``2N×2N`` matrices of §3.3 built from the
  signed follower Laplacian ``L = L_σ^f``, and :func:`xi_constants` — the
  constants ``Ξ0 … Ξ3`` (generalised symmetric eigenvalue problems).
* :func:`check_theorem1` — the conditions of Theorem 1 as reconstructed from
  its proof, each as a :class:`ConditionCheck`, and the constants
  ``d1 … d4`` of the comparison inequality (62) that kang2025 Lemma 6 takes
  (:class:`ComparisonInequality`; the settling time itself is computed by
  :mod:`stability.settling`).

Readings of the garbled text and the errors found in the paper are listed in
``docs/reconstruction/kang2025.md``; the symbolic derivations are in
``docs/derivations/bipartite_switching.md``.

Conventions: agents are numbered followers first (1-based in messages),
``a[i][j] != 0`` means i receives from j, positive weights cooperative.  The
*signed follower Laplacian* is ``L_ij = -a_ij`` between followers and
``L_ii = sum_j |a_ij|`` over all of follower i's neighbours, leaders included
(it is :attr:`Network.L11`).  Faction ``C(1)`` (gauge ``Y_i = +1``) cooperates
with the leaders, ``C(2)`` (``Y_i = -1``) is antagonistic to them.
"""

from __future__ import annotations

import math
import numbers
import tomllib
from collections import deque
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any, Literal

import numpy as np
import scipy.linalg

from stability.balance import apply_gauge, structural_balance
from stability.errors import DimensionError, GraphError, SpecError
from stability.network import Network, _label

__all__ = [
    "KANG2025_TOPOLOGIES",
    "KANG2025_PARAMETERS",
    "SwitchingTopologies",
    "load_topologies",
    "XiMatrices",
    "xi_matrices",
    "XiConstants",
    "xi_constants",
    "BipartiteControlParameters",
    "ConditionCheck",
    "ComparisonInequality",
    "Theorem1Result",
    "check_theorem1",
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

#: The controller parameters printed in kang2025 §4 (``ν`` is the paper's "σ = 29").
#: The bounds ``theta_max`` (Assumption 5) and ``epsilon_max`` (Assumption 6) are
#: not given by the paper and must be added by the user.
KANG2025_PARAMETERS: Mapping[str, float] = MappingProxyType({
    "alpha": 1.8, "beta": 1.8, "a": 0.5, "b": 1.5,
    "kappa1": 1.0, "kappa2": 1.0, "kappa3": 2.0, "kappa4": 2.0,
    "kappa5": 0.078, "kappa6": 0.005, "nu": 29.0, "rho": 0.5, "chi": 0.5,
    "dwell_time": 6.0,
})


# ---------------------------------------------------------------------------
# helpers
# ---------------------------------------------------------------------------

def _number(value: Any, name: str, *, low: float | None = None, high: float | None = None,
            low_open: bool = True) -> float:
    """A finite real above ``low`` (and below ``high``); SpecError naming ``name`` otherwise."""
    if low is not None and high is not None:
        want = f"a finite number in ({low:g}, {high:g})"
    elif low is not None:
        want = f"a finite number {'>' if low_open else '>='} {low:g}"
    else:
        want = "a finite number"
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise SpecError(name, f"expected {want}, got {value!r}")
    x = float(value)
    bad = not math.isfinite(x)
    if low is not None:
        bad = bad or (x <= low if low_open else x < low)
    if high is not None:
        bad = bad or x >= high
    if bad:
        raise SpecError(name, f"expected {want}, got {x!r}")
    return x


def _readonly(a: np.ndarray) -> np.ndarray:
    a = np.array(a, dtype=np.float64, copy=True) + 0.0
    a.setflags(write=False)
    return a


def _symmetric_laplacian(value: Any, name: str) -> np.ndarray:
    """A float64 copy of a finite, symmetric square matrix."""
    arr = np.asarray(value)
    if arr.dtype.kind not in "biuf":
        raise SpecError(name, f"expected a real numeric matrix, got dtype {arr.dtype}")
    arr = np.array(arr, dtype=np.float64, copy=True)
    if arr.ndim != 2 or arr.shape[0] != arr.shape[1] or arr.shape[0] == 0:
        raise DimensionError(name, f"expected a square N×N matrix (N >= 1), got shape {arr.shape}")
    if not np.isfinite(arr).all():
        raise SpecError(name, "expected finite entries, got a non-finite one")
    asym = np.abs(arr - arr.T)
    scale = max(1.0, float(np.abs(arr).max()))
    if asym.max() > 1e-12 * scale:
        i, j = np.unravel_index(int(np.argmax(asym)), asym.shape)
        raise SpecError(
            name,
            f"expected a symmetric matrix (kang2025 needs an undirected follower graph), got "
            f"L[{i + 1}][{j + 1}] = {float(arr[i, j])!r} but "
            f"L[{j + 1}][{i + 1}] = {float(arr[j, i])!r}",
        )
    # rounding-level asymmetry only: symmetrise so that eigh sees what we checked
    return (arr + arr.T) / 2


def _gen_eigvals(b: np.ndarray, a: np.ndarray) -> np.ndarray:
    """Eigenvalues of ``a⁻¹ b`` for symmetric ``b`` and symmetric positive definite ``a``."""
    return scipy.linalg.eigh(b, a, eigvals_only=True)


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


def _check_topology(net: Network, where: str) -> np.ndarray:
    """Run the per-topology checks; return the full gauge (leaders +1)."""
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
        names = " → ".join(_label(k - 1, nf) for k in cycle + cycle[:1])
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
                f"{where}: {_label(leaders[0], nf)} and {_label(odd[0], nf)} end up in opposite "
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
        gauges = [_check_topology(net, f"topology {k + 1} ({names[k]})")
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
        object.__setattr__(self, "gauge", _readonly(gauges[0][:nf]))
        object.__setattr__(self, "laplacians", tuple(_readonly(n.L11) for n in nets))
        object.__setattr__(self, "_full_gauge", _readonly(gauges[0]))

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
        return tuple(_readonly(apply_gauge(net, self._full_gauge).containment_weights())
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


def _prefixed(exc: SpecError, prefix: str) -> SpecError:
    message = str(exc)[len(exc.field) + 2:]
    return type(exc)(f"{prefix}.{exc.field}", message)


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
        try:
            data: Any = tomllib.loads(text_or_mapping)
        except tomllib.TOMLDecodeError as exc:
            raise SpecError("toml", f"expected valid TOML, got a parse error: {exc}") from None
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
    tops = data["topology"]
    if isinstance(tops, (str, bytes, Mapping)) or not isinstance(tops, Sequence) or not tops:
        raise SpecError("topology", "expected a non-empty list of tables ([[topology]]), got "
                        f"{tops!r}")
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
            raise _prefixed(exc, where) from None
        except GraphError as exc:
            raise GraphError(f"{where}.{exc}") from None
        nets.append(net)
        names.append(name)
    return SwitchingTopologies(tuple(nets), tuple(names))


# ---------------------------------------------------------------------------
# The matrices of §3.3 and the constants Ξ0 … Ξ3
# ---------------------------------------------------------------------------

@dataclass(frozen=True, eq=False)
class XiMatrices:
    """The ``2N×2N`` matrices of kang2025 §3.3 for one topology (``L = L_σ^f``).

    With the closed loop ``η̇ = (A_σ ⊗ I_n) η``, ``A_σ = [[0, I], [-αL, -βL]]``
    (kang2025 (29), ``η`` the stacked position and velocity errors):

    * ``xi = [[2αβL², αL], [αL, βL]]`` — ``V1 = ½ ηᵀ(Ξσ ⊗ I_n)η`` (33);
    * ``xi_breve = [[α²L², 0], [0, β²L² - αL]]`` — exactly
      ``V̇1a = -ηᵀ(Ξ̆σ ⊗ I_n)η`` since ``Ξσ A_σ + A_σᵀ Ξσ = -2 Ξ̆σ`` (the
      ``½`` printed in (39) is a slip, see docs/reconstruction/kang2025.md);
    * ``xi_bar = [[L², 0], [0, L²]]`` — ``Σ wᵢᵀwᵢ + Σ sᵢᵀsᵢ = ηᵀ(Ξ̄σ ⊗ I_n)η`` (44)–(46);
    * ``xi_hat = [[α²L², αβL²], [αβL², β²L²]]`` — ``φᵀφ = ηᵀ(Ξ̂σ ⊗ I_n)η`` (54).

    Positivity (Schur complement on the ``βL`` block, everything a function of
    the symmetric ``L``): ``Ξσ ≻ 0`` iff ``λmin(L) > α/(2β²)``; ``Ξ̆σ ≻ 0`` as
    well iff ``λmin(L) > α/β²`` (then ``Ξ1 > 0``).

    Examples
    --------
    >>> m = xi_matrices([[2.0]], alpha=1.0, beta=1.0)
    >>> m.xi.tolist(), m.xi_breve.tolist()
    ([[8.0, 2.0], [2.0, 2.0]], [[4.0, 0.0], [0.0, 2.0]])
    >>> m.xi_positive, m.xi_breve_positive
    (True, True)
    """

    laplacian: np.ndarray
    alpha: float
    beta: float
    xi: np.ndarray
    xi_breve: np.ndarray
    xi_bar: np.ndarray
    xi_hat: np.ndarray

    @property
    def lambda_min(self) -> float:
        """``λmin(L)``."""
        return float(np.linalg.eigvalsh(self.laplacian)[0])

    @property
    def xi_positive(self) -> bool:
        """Whether ``Ξσ ≻ 0``, i.e. ``α < 2β² λmin(L)``."""
        return bool(self.alpha < 2 * self.beta**2 * self.lambda_min)

    @property
    def xi_breve_positive(self) -> bool:
        """Whether ``Ξσ ≻ 0`` and ``Ξ̆σ ≻ 0``, i.e. ``α < β² λmin(L)``."""
        return bool(self.alpha < self.beta**2 * self.lambda_min)


def xi_matrices(laplacian: Any, alpha: float, beta: float) -> XiMatrices:
    """Build the matrices ``Ξσ, Ξ̆σ, Ξ̄σ, Ξ̂σ`` of kang2025 §3.3 from ``L = L_σ^f``.

    Parameters
    ----------
    laplacian : array_like, shape (N, N)
        The (symmetric) signed follower Laplacian of one topology.
    alpha, beta : float
        The gains of the composite error ``φ = αw + βs`` (18), both > 0.

    Raises
    ------
    SpecError, DimensionError
        If ``laplacian`` is not a finite symmetric square matrix or a gain is
        not a finite positive number.

    Examples
    --------
    >>> m = xi_matrices([[1.0, 0.0], [0.0, 3.0]], alpha=1.0, beta=2.0)
    >>> m.xi.shape, float(m.xi_hat[0, 2]), float(m.xi_hat[1, 3])
    ((4, 4), 2.0, 18.0)
    """
    L = _symmetric_laplacian(laplacian, "laplacian")
    al = _number(alpha, "alpha", low=0.0)
    be = _number(beta, "beta", low=0.0)
    L2 = L @ L
    Z = np.zeros_like(L)
    return XiMatrices(
        laplacian=_readonly(L), alpha=al, beta=be,
        xi=_readonly(np.block([[2 * al * be * L2, al * L], [al * L, be * L]])),
        xi_breve=_readonly(np.block([[al**2 * L2, Z], [Z, be**2 * L2 - al * L]])),
        xi_bar=_readonly(np.block([[L2, Z], [Z, L2]])),
        xi_hat=_readonly(np.block([[al**2 * L2, al * be * L2], [al * be * L2, be**2 * L2]])),
    )


@dataclass(frozen=True)
class XiConstants:
    """The constants ``Ξ0 … Ξ3`` of kang2025 Theorem 1 (topologies numbered from 1).

    Attributes
    ----------
    xi0 : float
        ``max_{i≠j} λmax(Ξi⁻¹ Ξj)`` over ordered pairs of distinct topologies:
        the factor by which ``V1`` can jump at a switch, (63).  ``1`` for a
        single topology (no switch).  Always ``>= 1``.
    xi1 : float
        ``min_σ λmin(Ξσ⁻¹ Ξ̆σ)``: ``V̇1a <= -2 Ξ1 V1`` (40)–(41).
    xi2 : float
        ``min_σ λmin(Ξσ⁻¹ Ξ̄σ)``: ``ηᵀ(Ξ̄σ⊗I)η >= 2 Ξ2 V1`` (47).
    xi3 : float
        ``max_σ λmax(Ξσ⁻¹ Ξ̂σ)`` (57); equals ``β max_σ λmax(L_σ)``.
    xi0_pair : tuple of int or None
        ``(i, j)`` attaining ``xi0`` (``None`` for one topology).
    xi1_topology, xi2_topology, xi3_topology : int
        The topology attaining each extremum.

    Examples
    --------
    >>> c = xi_constants([[[2.0]]], alpha=1.0, beta=1.0)
    >>> c.xi0, round(c.xi1, 6), round(c.xi3, 6), c.dwell_time_min
    (1.0, 0.42265, 2.0, 0.0)
    """

    xi0: float
    xi1: float
    xi2: float
    xi3: float
    xi0_pair: tuple[int, int] | None
    xi1_topology: int
    xi2_topology: int
    xi3_topology: int

    @property
    def dwell_time_min(self) -> float:
        """``ln Ξ0 / Ξ1``, kang2025 (30) (``inf`` when ``Ξ1 <= 0``)."""
        if not self.xi1 > 0:
            return math.inf
        return math.log(self.xi0) / self.xi1


def _laplacians_of(topologies: Any) -> tuple[np.ndarray, ...]:
    if isinstance(topologies, SwitchingTopologies):
        return topologies.laplacians
    if (isinstance(topologies, (str, bytes)) or not isinstance(topologies, Sequence)
            or not topologies):
        raise SpecError("topologies", "expected SwitchingTopologies or a non-empty sequence of "
                        f"Laplacians, got {topologies!r}")
    mats = tuple(_symmetric_laplacian(L, f"laplacians[{k}]") for k, L in enumerate(topologies))
    for k, L in enumerate(mats[1:], start=1):
        if L.shape != mats[0].shape:
            raise DimensionError(f"laplacians[{k}]",
                                 f"expected shape {mats[0].shape}, got {L.shape}")
    return mats


def xi_constants(topologies: SwitchingTopologies | Sequence[Any], alpha: float,
                 beta: float) -> XiConstants:
    """Compute ``Ξ0 … Ξ3`` (kang2025 (30)–(32), (57), (63)).

    Each is an extreme generalised eigenvalue of a symmetric pencil
    ``(B, Ξσ)`` with ``Ξσ ≻ 0`` (``scipy.linalg.eigh(B, Ξσ)``).  The Kronecker
    factor ``⊗ I_n`` only repeats every eigenvalue ``n`` times, so the
    ``2N×2N`` matrices suffice.

    Parameters
    ----------
    topologies : SwitchingTopologies or sequence of array_like
        The topologies, or their symmetric signed follower Laplacians.
    alpha, beta : float
        The gains (> 0).

    Raises
    ------
    SpecError
        If some ``Ξσ`` is not positive definite (``α >= 2β² λmin(L_σ)``): the
        constants are then undefined; the message names the topology.

    Examples
    --------
    >>> c = xi_constants([[[2.0]], [[4.0]]], alpha=1.0, beta=1.0)
    >>> c.xi0_pair, round(c.xi0, 4), c.xi3, c.xi3_topology
    ((1, 2), 4.6667, 4.0, 2)
    """
    mats = [xi_matrices(L, alpha, beta) for L in _laplacians_of(topologies)]
    for k, m in enumerate(mats):
        if not m.xi_positive:
            raise SpecError(
                "alpha",
                f"expected α < 2β²·λmin(L_σ) = {2 * m.beta**2 * m.lambda_min:.6g} "
                "so that Ξσ ≻ 0 "
                f"(kang2025 (33)) in topology {k + 1}, got α = {m.alpha!r} (β = {m.beta!r}, "
                f"λmin(L_σ) = {m.lambda_min:.6g})",
            )
    e1 = [float(_gen_eigvals(m.xi_breve, m.xi)[0]) for m in mats]
    e2 = [float(_gen_eigvals(m.xi_bar, m.xi)[0]) for m in mats]
    e3 = [float(_gen_eigvals(m.xi_hat, m.xi)[-1]) for m in mats]
    xi0, pair = 1.0, None
    for i, mi in enumerate(mats):
        for j, mj in enumerate(mats):
            if i != j:
                # V1 after a switch i -> j: ½ηᵀΞjη <= λmax(Ξi⁻¹Ξj) · ½ηᵀΞiη (Lemma 3)
                v = float(_gen_eigvals(mj.xi, mi.xi)[-1])
                if pair is None or v > xi0:
                    xi0, pair = v, (i + 1, j + 1)
    k1, k2, k3 = int(np.argmin(e1)), int(np.argmin(e2)), int(np.argmax(e3))
    return XiConstants(xi0=xi0, xi1=e1[k1], xi2=e2[k2], xi3=e3[k3], xi0_pair=pair,
                       xi1_topology=k1 + 1, xi2_topology=k2 + 1, xi3_topology=k3 + 1)


# ---------------------------------------------------------------------------
# Theorem 1
# ---------------------------------------------------------------------------

_PARAMETER_FIELDS = ("alpha", "beta", "a", "b", "kappa1", "kappa2", "kappa3", "kappa4", "kappa5",
                     "kappa6", "nu", "rho", "chi", "dwell_time", "theta_max", "epsilon_max",
                     "sign_gain", "leader_input_bound")


@dataclass(frozen=True)
class BipartiteControlParameters:
    """Gains and bounds of kang2025's controller (20)–(22) and adaptive law (19).

    Parameters
    ----------
    alpha, beta : float
        Gains of ``φ = αw + βs`` (18), > 0.
    a, b : float
        Fractional powers, ``0 < a < 1 < b``.
    kappa1 … kappa6 : float
        Gains of ``Λᵢ`` (20) and ``Θᵢ`` (21), > 0.
    nu, rho : float
        Adaptation gain and leakage of (19), > 0 (``nu`` is the paper's "σ = 29").
    chi : float
        Split parameter of Lemma 6 and the residual set (64), ``0 < chi < 1``.
    dwell_time : float
        ``T_c``, the dwell time of every topology, > 0.
    theta_max : float
        Assumption 5: ``‖θᵢ‖_F <= theta_max`` (>= 0).  Not given by the paper.
    epsilon_max : float
        Assumption 6: ``‖ϵᵢ‖ <= epsilon_max`` (>= 0).  Not given by the paper.
    sign_gain : float, optional
        ``ϰ`` of the sign term in (22), >= 0.
    leader_input_bound : float, optional
        Assumption 3: ``‖u_0i‖ <= leader_input_bound``.  With ``sign_gain`` it
        gives the check (52) ``ϰ >= leader_input_bound``.

    Raises
    ------
    SpecError
        Naming the field, with the expected range and the value found.

    Examples
    --------
    >>> p = BipartiteControlParameters.from_dict(
    ...     {**KANG2025_PARAMETERS, "theta_max": 1.0, "epsilon_max": 0.1})
    >>> p.kappa_a, p.kappa_b
    (1.0, 2.0)
    >>> BipartiteControlParameters.from_dict({**p.to_dict(), "a": 1.5})
    Traceback (most recent call last):
    ...
    stability.errors.SpecError: a: expected a finite number in (0, 1), got 1.5
    """

    alpha: float
    beta: float
    a: float
    b: float
    kappa1: float
    kappa2: float
    kappa3: float
    kappa4: float
    kappa5: float
    kappa6: float
    nu: float
    rho: float
    chi: float
    dwell_time: float
    theta_max: float
    epsilon_max: float
    sign_gain: float | None = None
    leader_input_bound: float | None = None

    def __post_init__(self) -> None:
        for name in ("alpha", "beta", "kappa1", "kappa2", "kappa3", "kappa4", "kappa5", "kappa6",
                     "nu", "rho", "dwell_time"):
            object.__setattr__(self, name, _number(getattr(self, name), name, low=0.0))
        object.__setattr__(self, "a", _number(self.a, "a", low=0.0, high=1.0))
        object.__setattr__(self, "b", _number(self.b, "b", low=1.0))
        object.__setattr__(self, "chi", _number(self.chi, "chi", low=0.0, high=1.0))
        for name in ("theta_max", "epsilon_max"):
            object.__setattr__(self, name, _number(getattr(self, name), name, low=0.0,
                                                   low_open=False))
        for name in ("sign_gain", "leader_input_bound"):
            if getattr(self, name) is not None:
                object.__setattr__(self, name, _number(getattr(self, name), name, low=0.0,
                                                       low_open=False))

    @property
    def kappa_a(self) -> float:
        """``κa = min(κ1, κ2)``."""
        return min(self.kappa1, self.kappa2)

    @property
    def kappa_b(self) -> float:
        """``κb = min(κ3, κ4)``."""
        return min(self.kappa3, self.kappa4)

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> BipartiteControlParameters:
        """Build from a mapping; unknown and missing keys are errors naming the key."""
        if not isinstance(data, Mapping):
            raise SpecError("parameters", f"expected a mapping, got {type(data).__name__}")
        for key in data:
            if key not in _PARAMETER_FIELDS:
                raise SpecError(str(key), f"unknown key; expected keys {list(_PARAMETER_FIELDS)}")
        missing = [k for k in _PARAMETER_FIELDS[:16] if k not in data]
        if missing:
            raise SpecError(missing[0], f"missing; required keys {list(_PARAMETER_FIELDS[:16])}")
        return cls(**dict(data))

    def to_dict(self) -> dict[str, float]:
        """The mapping read by :meth:`from_dict` (optional entries left out when unset).

        Examples
        --------
        >>> d = {**KANG2025_PARAMETERS, "theta_max": 1.0, "epsilon_max": 0.0}
        >>> BipartiteControlParameters.from_dict(d).to_dict() == d
        True
        """
        out = {k: getattr(self, k) for k in _PARAMETER_FIELDS}
        return {k: v for k, v in out.items() if v is not None}


Verdict = Literal["holds", "fails"]


@dataclass(frozen=True, eq=False)
class ConditionCheck:
    """One condition of kang2025 Theorem 1 (or of its proof), evaluated.

    Attributes
    ----------
    name : str
        Short id, e.g. ``"rho"``.
    expression : str
        The inequality in the paper's symbols.
    values : mapping of str to float
        Both sides and the quantities they use (read-only).
    verdict : {"holds", "fails"}
    source : str
        Where it comes from, e.g. ``"kang2025 (32), (59)-(62)"``.
    stated : bool
        Whether Theorem 1 (32) or (30) states it (``False``: the proof needs it
        but the theorem does not say so).
    required : bool
        Whether the convergence argument needs it.  ``False`` for conditions
        that only decide which term a constant ``d_k`` takes (the bound stays
        valid with the other term).

    Examples
    --------
    >>> c = ConditionCheck("rho", "ρ >= Ξ1", {"rho": 0.5, "Xi1": 0.4}, "holds", "(32)",
    ...                    stated=True, required=False)
    >>> c.values["rho"], c.holds
    (0.5, True)
    """

    name: str
    expression: str
    values: Mapping[str, float]
    verdict: Verdict
    source: str
    stated: bool
    required: bool

    def __post_init__(self) -> None:
        if self.verdict not in ("holds", "fails"):
            raise SpecError("verdict", f"expected 'holds' or 'fails', got {self.verdict!r}")
        object.__setattr__(self, "values", MappingProxyType(dict(self.values)))

    @property
    def holds(self) -> bool:
        """``verdict == "holds"``."""
        return self.verdict == "holds"


@dataclass(frozen=True)
class ComparisonInequality:
    """``V̇ <= -d1 V - d2 V^ι - d3 V^j + d4`` between switches, ``V(t_s) <= μ V(t_s⁻)``.

    The form kang2025 Lemma 6 (12)–(13) takes (its settling time is computed
    by :mod:`stability.settling`), with the dwell time ``T_c`` and the split
    ``χ``.  For kang2025 Theorem 1: ``ι = a``, ``j = b``, ``μ = Ξ0``.

    Raises
    ------
    SpecError
        If ``d1, d2, d3 <= 0``, ``d4 < 0``, not ``0 < ι < 1 < j``, ``μ < 1``,
        ``T_c <= 0`` or ``χ`` outside ``(0, 1)``.

    Examples
    --------
    >>> c = ComparisonInequality(d1=0.5, d2=1.0, d3=1.0, d4=0.0, iota=0.5, j=1.5, mu=2.0,
    ...                          dwell_time=2.0, chi=0.5)
    >>> round(c.dwell_time_min, 6), c.residual_bound
    (1.386294, 0.0)
    """

    d1: float
    d2: float
    d3: float
    d4: float
    iota: float
    j: float
    mu: float
    dwell_time: float
    chi: float

    def __post_init__(self) -> None:
        for name in ("d1", "d2", "d3", "dwell_time"):
            object.__setattr__(self, name, _number(getattr(self, name), name, low=0.0))
        object.__setattr__(self, "d4", _number(self.d4, "d4", low=0.0, low_open=False))
        object.__setattr__(self, "iota", _number(self.iota, "iota", low=0.0, high=1.0))
        object.__setattr__(self, "j", _number(self.j, "j", low=1.0))
        object.__setattr__(self, "mu", _number(self.mu, "mu", low=1.0, low_open=False))
        object.__setattr__(self, "chi", _number(self.chi, "chi", low=0.0, high=1.0))

    @property
    def dwell_time_min(self) -> float:
        """``ln μ / d1``: the dwell time Lemma 6 needs (strictly exceeded)."""
        return math.log(self.mu) / self.d1

    @property
    def residual_bound(self) -> float:
        """Ultimate bound on ``V``: ``μ · min((d4/((1-χ)d2))^(1/ι), (d4/((1-χ)d3))^(1/j))``.

        Above the ``min`` the ``d4`` term is dominated and ``V`` decreases; a
        switch multiplies ``V`` by at most ``μ``, and the dwell time brings it
        back below the ``min`` before the next switch.  (kang2025 (64) prints a
        factor ``Ξ1`` instead of ``μ = Ξ0``.)
        """
        ra = (self.d4 / ((1 - self.chi) * self.d2)) ** (1 / self.iota)
        rb = (self.d4 / ((1 - self.chi) * self.d3)) ** (1 / self.j)
        return self.mu * min(ra, rb)


@dataclass(frozen=True, eq=False)
class Theorem1Result:
    """Outcome of :func:`check_theorem1`.

    Attributes
    ----------
    parameters : BipartiteControlParameters
    constants : XiConstants or None
        ``None`` when some ``Ξσ`` is not positive definite.
    conditions : tuple of ConditionCheck
        In the order ``xi_positive``, ``xi_breve_positive``, ``rho``,
        ``kappa_a``, ``kappa_b``, ``dwell_time``, ``sign_gain`` (only when
        both ``sign_gain`` and ``leader_input_bound`` are given),
        ``eta_continuity``.
    comparison : ComparisonInequality or None
        The comparison inequality (62) as reconstructed:
        ``d1 = min(Ξ1, ρ)``, ``d2 = min(κa(2Ξ2)^a, κ5(2ν)^a)``,
        ``d3 = 2^(1-b) N^(1-b) min(2κbΞ2^b, κ6(2ν)^b)``,
        ``d4 = ϖmax = 2^a κ5 N θmax^(2a) + 2^(2b-1) κ6 N θmax^(2b)
        + Ξ3/(2Ξ1) N ϵmax² + ρ/(2ν) N θmax²``, ``μ = Ξ0``.  Under the
        ``rho``, ``kappa_a``, ``kappa_b`` conditions these are the paper's
        ``d1 = Ξ1``, ``d2 = 2^a κa Ξ2^a``, ``d3 = 2^(2-b) N^(1-b) κb Ξ2^b``.
        ``None`` when ``Ξ1 <= 0``.
    comparison_as_printed : ComparisonInequality or None
        The same with the paper's printed (31), (61), (62):
        ``d1 = Ξ1``, ``d2 = κa Ξ2^a`` (no ``2^a``),
        ``d4 = 2^a κ5 N^(1-a) θmax^(2a) + 2^(2b-1) κ6 θmax^(2b)
        + Ξ3/(2Ξ1) N ϵmax² + ρ/(2ν) θmax^(2b)``, for comparison only.
    lambda_min, lambda_max : float
        Extreme eigenvalues of the ``L_σ`` over all topologies.

    Examples
    --------
    One follower hearing one leader, ``L = [[1]]``:

    >>> top = SwitchingTopologies([Network.from_edges([[1, 2, 1.0]], n_followers=1, n_leaders=1)])
    >>> p = BipartiteControlParameters.from_dict(
    ...     {**KANG2025_PARAMETERS, "theta_max": 0.0, "epsilon_max": 0.0})
    >>> res = check_theorem1(top, p)
    >>> res.holds, res.dwell_time_min, res.comparison.d4
    (True, 0.0, 0.0)
    >>> res.condition("rho").values["Xi1"] == res.constants.xi1
    True
    """

    parameters: BipartiteControlParameters
    constants: XiConstants | None
    conditions: tuple[ConditionCheck, ...]
    comparison: ComparisonInequality | None
    comparison_as_printed: ComparisonInequality | None
    lambda_min: float
    lambda_max: float

    @property
    def holds(self) -> bool:
        """Whether every condition the convergence argument needs holds."""
        return all(c.holds for c in self.conditions if c.required)

    @property
    def stated_hold(self) -> bool:
        """Whether every condition Theorem 1 states ((30), (32)) holds."""
        return all(c.holds for c in self.conditions if c.stated)

    def condition(self, name: str) -> ConditionCheck:
        """The condition called ``name`` (KeyError naming the known ones otherwise)."""
        for c in self.conditions:
            if c.name == name:
                return c
        raise KeyError(f"no condition {name!r}; known: {[c.name for c in self.conditions]}")

    @property
    def dwell_time_min(self) -> float:
        """``ln Ξ0 / d1`` with ``d1 = min(Ξ1, ρ)`` (``inf`` if ``Ξ1 <= 0`` or Ξ undefined)."""
        if self.comparison is None:
            return math.inf
        return self.comparison.dwell_time_min


def _verdict(ok: bool) -> Verdict:
    return "holds" if ok else "fails"


def check_theorem1(topologies: SwitchingTopologies,
                   parameters: BipartiteControlParameters) -> Theorem1Result:
    """Evaluate the conditions of kang2025 Theorem 1 as reconstructed from its proof.

    Conditions (``ℓ = min_σ λmin(L_σ)``):

    * ``xi_positive``: ``α < 2β²ℓ`` — ``Ξσ ≻ 0`` (33)–(35) (the paper's
      "iff ``L ≻ 0`` and ``α < 2β²``" misses ``ℓ``);
    * ``xi_breve_positive``: ``α < β²ℓ`` — ``Ξ̆σ ≻ 0``, i.e. ``Ξ1 > 0``; read
      as the first condition of (32) with the lost ``ℓ`` restored;
    * ``rho``: ``ρ >= Ξ1`` (32), so that ``-ρV2 <= -Ξ1V2`` in (62);
    * ``kappa_a``: ``κa Ξ2^a <= ν^a κ5`` (32), so that ``d2`` is the ``κa`` term;
    * ``kappa_b``: ``2^(1-b) κb Ξ2^b <= ν^b κ6`` (32), so that ``d3`` is the ``κb`` term;
    * ``dwell_time``: ``T_c > ln Ξ0 / d1`` (30) with ``d1 = min(Ξ1, ρ)``;
    * ``sign_gain``: ``ϰ >= ū0`` (52), if both are given;
    * ``eta_continuity``: the hull weights ``W̄σ`` are equal in every topology,
      so that the error ``η`` does not jump at a switch — the proof's (63)
      assumes it (not stated by the paper).

    Parameters
    ----------
    topologies : SwitchingTopologies
    parameters : BipartiteControlParameters

    Examples
    --------
    >>> top = load_topologies(KANG2025_TOPOLOGIES)
    >>> p = BipartiteControlParameters.from_dict(
    ...     {**KANG2025_PARAMETERS, "theta_max": 1.0, "epsilon_max": 0.1})
    >>> res = check_theorem1(top, p)
    >>> [(c.name, c.verdict) for c in res.conditions]  # doctest: +NORMALIZE_WHITESPACE
    [('xi_positive', 'holds'), ('xi_breve_positive', 'holds'), ('rho', 'holds'),
     ('kappa_a', 'holds'), ('kappa_b', 'holds'), ('dwell_time', 'holds'),
     ('eta_continuity', 'fails')]
    >>> round(res.constants.xi0, 3), round(res.constants.dwell_time_min, 3)
    (10.167, 5.888)
    """
    if not isinstance(topologies, SwitchingTopologies):
        raise SpecError("topologies",
                        f"expected SwitchingTopologies, got {type(topologies).__name__}")
    if not isinstance(parameters, BipartiteControlParameters):
        raise SpecError("parameters",
                        f"expected BipartiteControlParameters, got {type(parameters).__name__}")
    p = parameters
    al, be = p.alpha, p.beta
    eig = [np.linalg.eigvalsh(L) for L in topologies.laplacians]
    ell = float(min(e[0] for e in eig))
    lam_max = float(max(e[-1] for e in eig))
    n = topologies.n_followers
    conds: list[ConditionCheck] = []
    conds.append(ConditionCheck(
        "xi_positive", "α < 2β²ℓ, ℓ = min_σ λmin(L_σ)  (Ξσ ≻ 0)",
        {"alpha": al, "2*beta^2*ell": 2 * be**2 * ell, "ell": ell},
        _verdict(al < 2 * be**2 * ell), "kang2025 (33)-(35), Schur complement on βL",
        True, True))
    conds.append(ConditionCheck(
        "xi_breve_positive", "α < β²ℓ  (Ξ̆σ ≻ 0, Ξ1 > 0)",
        {"alpha": al, "beta^2*ell": be**2 * ell, "ell": ell},
        _verdict(al < be**2 * ell), "kang2025 (32) first condition (ℓ restored), (40)-(41)",
        True, True))
    if not conds[0].holds:
        return Theorem1Result(p, None, tuple(conds), None, None, ell, lam_max)
    c = xi_constants(topologies, al, be)
    a, b, nu, rho = p.a, p.b, p.nu, p.rho
    ka, kb, k5, k6 = p.kappa_a, p.kappa_b, p.kappa5, p.kappa6
    conds.append(ConditionCheck(
        "rho", "ρ >= Ξ1", {"rho": rho, "Xi1": c.xi1}, _verdict(rho >= c.xi1),
        "kang2025 (32), (59)-(62): -ρV2 <= -Ξ1V2", True, False))
    lhs, rhs = ka * c.xi2**a, nu**a * k5
    conds.append(ConditionCheck(
        "kappa_a", "κa Ξ2^a <= ν^a κ5, κa = min(κ1, κ2)",
        {"kappa_a*Xi2^a": lhs, "nu^a*kappa5": rhs, "Xi2": c.xi2}, _verdict(lhs <= rhs),
        "kang2025 (32), (47), (51), (62)", True, False))
    lhs, rhs = 2 ** (1 - b) * kb * c.xi2**b, nu**b * k6
    conds.append(ConditionCheck(
        "kappa_b", "2^(1-b) κb Ξ2^b <= ν^b κ6, κb = min(κ3, κ4)",
        {"2^(1-b)*kappa_b*Xi2^b": lhs, "nu^b*kappa6": rhs, "Xi2": c.xi2}, _verdict(lhs <= rhs),
        "kang2025 (32), (47), (51), (62)", True, False))
    d1 = min(c.xi1, rho)
    tmin = math.log(c.xi0) / d1 if d1 > 0 else math.inf
    conds.append(ConditionCheck(
        "dwell_time", "T_c > ln Ξ0 / d1, d1 = min(Ξ1, ρ)  (= ln Ξ0/Ξ1 when ρ >= Ξ1)",
        {"T_c": p.dwell_time, "ln(Xi0)/d1": tmin, "Xi0": c.xi0, "d1": d1},
        _verdict(p.dwell_time > tmin), "kang2025 (30), Lemma 6 (13)", True, True))
    if p.sign_gain is not None and p.leader_input_bound is not None:
        conds.append(ConditionCheck(
            "sign_gain", "ϰ >= ū0 (‖u_0i‖ <= ū0, Assumption 3)",
            {"sign_gain": p.sign_gain, "leader_input_bound": p.leader_input_bound},
            _verdict(p.sign_gain >= p.leader_input_bound), "kang2025 (52)", False, True))
    weights = topologies.containment_weights()
    jump = max(float(np.abs(w - weights[0]).max()) for w in weights)
    conds.append(ConditionCheck(
        "eta_continuity", "W̄σ = -Y L_σ⁻¹ L_σ^l equal for every σ (η continuous at switches)",
        {"max|W̄i - W̄1|": jump}, _verdict(jump <= 1e-12),
        "kang2025 (63) assumes η(t_s) = η(t_s⁻); not stated", False, True))

    comparison = printed = None
    if c.xi1 > 0:
        th, ep = p.theta_max, p.epsilon_max
        d2 = min(ka * (2 * c.xi2) ** a, k5 * (2 * nu) ** a)
        d3 = 2 ** (1 - b) * n ** (1 - b) * min(2 * kb * c.xi2**b, k6 * (2 * nu) ** b)
        d4 = (2**a * k5 * n * th ** (2 * a) + 2 ** (2 * b - 1) * k6 * n * th ** (2 * b)
              + c.xi3 / (2 * c.xi1) * n * ep**2 + rho / (2 * nu) * n * th**2)
        comparison = ComparisonInequality(d1, d2, d3, d4, a, b, c.xi0, p.dwell_time, p.chi)
        d4p = (2**a * k5 * n ** (1 - a) * th ** (2 * a) + 2 ** (2 * b - 1) * k6 * th ** (2 * b)
               + c.xi3 / (2 * c.xi1) * n * ep**2 + rho / (2 * nu) * th ** (2 * b))
        printed = ComparisonInequality(
            c.xi1, ka * c.xi2**a, kb * 2 ** (2 - b) * n ** (1 - b) * c.xi2**b, d4p, a, b, c.xi0,
            p.dwell_time, p.chi)
    return Theorem1Result(p, c, tuple(conds), comparison, printed, ell, lam_max)
