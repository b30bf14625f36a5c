r"""Euclidean distance from points to the convex hull of a finite set of vertices.

The distance of ``p`` to ``conv{v_1, …, v_K}`` is the value of the small quadratic program

.. math:: \min_{\lambda}\ \Bigl\|p - \sum_i \lambda_i v_i\Bigr\|_2
          \quad\text{s.t.}\quad \lambda \ge 0,\ \textstyle\sum_i \lambda_i = 1 .

No solver library is used (the toolbox calls a solver from one module of ``lmi_design`` only); three
exact finite methods are implemented, ``"facets"`` and ``"wolfe"`` in private modules of their own.

``"facets"``
    Through the hull's boundary, vectorised over many points and many hulls (in
    :func:`hull_distances`, one hull per time step): within its affine hull the hull is a point, an
    interval, a convex polygon or a convex polyhedron (Qhull), and every edge and facet gives affine
    functions of a point, evaluated for all points by one matrix product per hull (see
    :mod:`sims._hull_facets`).  Hulls of affine dimension above 3, and the rare ones whose boundary
    Qhull cannot find or that fail the check against their vertices, are left to ``"enumerate"`` (at
    most :data:`ENUMERATION_LIMIT` subsets) or ``"wolfe"``.  The cost is a fixed one per hull (in
    3-D mostly Qhull's, about 0.1 ms) plus a few passes over points × edges: for 1000 followers of
    20 leaders in the plane over 3001 time steps a quarter of a second on a quiet machine, where
    Wolfe's algorithm took six to ten minutes.
``"enumerate"``
    Vectorised over many points (and many hulls): by Carathéodory the nearest point is the
    orthogonal projection of ``p`` onto the affine hull of some affinely independent subset ``S`` of
    at most ``n + 1`` vertices, with nonnegative barycentric coordinates.  Every subset's projection
    whose coordinates are ``≥ 0`` is a point of the hull, so the smallest such distance is the exact
    distance.  The projections of all points onto one subset share one orthonormal basis of its
    affine hull, so the cost is ``Σ_{s ≤ n+1} C(K, s)`` batched projections: fast for few vertices
    (zhou2025: 3 leaders in the plane, 7 subsets), hopeless for many.
``"wolfe"``
    Wolfe's minimum-norm-point algorithm (P. Wolfe, *Finding the nearest point in a polytope*,
    Math. Programming 11, 1976) on the translated vertices ``v_i − p``, an active-set method (see
    :mod:`sims._hull_wolfe`).  One point at a time; works for any ``K`` and ``n``;
    :func:`nearest_hull_point` uses it, for the weights.

``"auto"`` (the default) enumerates when that is cheaper by a rough cost model (subsets × points
against a cost per hull plus points × edges: a simplex with few points, say, like zhou2025's three
leaders in the plane) and uses ``"facets"`` otherwise; in more than 3 dimensions it enumerates up to
:data:`ENUMERATION_LIMIT` subsets, and beyond that ``"facets"`` handles the hulls of dimension at
most 3 and hands the others to Wolfe's algorithm.

All work on coordinates centred at the vertices' mean and scaled by their radius ``R``
(:mod:`sims._hull_scale`), so the result is invariant to translation and scale and the tolerances
below are relative.  The methods are accurate whatever the shape of the hull (thin, nearly
collinear, clustered or repeated vertices): projections go through orthonormal bases (Gram–Schmidt
with reorthogonalisation for the batched faces, an SVD for Wolfe's corral and for the affine hull),
never through Gram inverses, which square the conditioning of a thin face, so enumeration is
backward stable; the facets' normals are accurate to a few rounding units, their inside test has a
margin above its rounding error, and every boundary is checked against its hull's vertices.  The
error is then a small multiple of the rounding unit times ``R`` plus the distance (about ``1e-14``
of that in practice), plus the rounding of the input coordinates themselves, which centring exposes
when they are large compared with ``R``.  A face whose vertices become affinely dependent if moved
by less than ``1e-14·R`` is treated as degenerate and dropped; such a face lies within about that
distance of its proper faces, so this costs at most a small multiple of that.  ``"facets"`` gives
exactly zero for the points of the hull except those within about ``1e-14·R`` of its boundary
(vertices included), which get a value of that order.  Wolfe's optimality test is relative to the
current distance, not to ``R``, yet on thin hulls the algorithm can still stop early: a known case
(a hull 4.5e-10 thin in space) is off by up to 5.7e-11, exact on some machines: where it stops
depends on the rounding of the machine's floating-point kernels (``test_thin_polyhedron_found_against_wolfe``).
``"auto"`` uses it only where ``"facets"`` does not apply and there are too many subsets to
enumerate.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
from numpy.typing import ArrayLike

from sims._hull_facets import facets
from sims._hull_scale import BLOCK, DEGENERATE, normalise
from sims._hull_wolfe import wolfe
from stability.errors import DimensionError, SpecError

__all__ = ["ENUMERATION_LIMIT", "hull_distance", "hull_distances", "nearest_hull_point"]

#: Enumeration is used (by ``"auto"``, and where ``"facets"`` does not apply) only when
#: ``Σ_{s ≤ n+1} C(K, s)`` is at most this; Wolfe's algorithm beyond it.
ENUMERATION_LIMIT = 512

# Rough cost of "facets" per hull, (fixed, per point), for n = 0 … 3 in the unit in which enumeration
# costs about n²·(10 + points) per subset (~16 ns on the reference machine; in 3-D Qhull dominates).
_FACETS_COST = ((0, 0), (190, 5), (940, 12), (9400, 62))

_METHODS = ("auto", "enumerate", "facets", "wolfe")


def _as_array(value: ArrayLike, field: str, ndim: int) -> np.ndarray:
    try:
        array = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise SpecError(field, f"expected a real array, got {value!r}") from exc
    if array.ndim != ndim:
        raise DimensionError(field, f"expected a {ndim}-D array, got shape {array.shape}")
    if not np.all(np.isfinite(array)):
        raise SpecError(field, "expected finite values, found NaN or inf")
    return array


def _subset_count(k: int, n: int) -> int:
    return sum(math.comb(k, s) for s in range(1, min(k, n + 1) + 1))


def _method(method: str, k: int, n: int, m: int) -> str:
    """The method for hulls of ``k`` vertices in ``n`` dimensions with ``m`` points each."""
    if method not in _METHODS:
        raise SpecError("method", f"expected one of {list(_METHODS)}, got {method!r}")
    if method != "auto":
        return method
    subsets = _subset_count(k, n)
    if subsets > ENUMERATION_LIMIT:
        return "facets"
    if n > 3:
        return "enumerate"
    fixed, per_point = _FACETS_COST[n]
    return "enumerate" if subsets * n * n * (10 + m) <= fixed + per_point * m else "facets"


def _classic_method(k: int, n: int) -> str:
    """What ``"facets"`` falls back to: enumeration if there are few subsets, else Wolfe's algorithm."""
    return "enumerate" if _subset_count(k, n) <= ENUMERATION_LIMIT else "wolfe"


# --- vectorised face enumeration --------------------------------------------------------------------

def _orthonormal_basis(directions: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Orthonormal rows Q (B, r, n) and lower-triangular T (B, r, r) with ``directions = T @ Q``.

    Classical Gram–Schmidt with one reorthogonalisation ("twice is enough"): Q is orthonormal and
    T @ Q reproduces the directions to rounding however thin the face, so the projections below are
    backward stable (normal equations would square the conditioning).  ``T[:, i, i]`` is the height
    of direction ``i`` over the span of the previous ones.  Vectorised over the hulls: r ≤ n is small,
    so for many hulls these few (B, n) passes cost less than a batched LAPACK call per hull.
    """
    b, r, n = directions.shape
    basis = np.empty_like(directions)
    factor = np.zeros((b, r, r))
    for i in range(r):
        w = directions[:, i]
        if i:
            previous = basis[:, :i]
            c = np.einsum("bjn,bn->bj", previous, w)
            w = w - np.einsum("bj,bjn->bn", c, previous)
            again = np.einsum("bjn,bn->bj", previous, w)
            w = w - np.einsum("bj,bjn->bn", again, previous)
            factor[:, i, :i] = c + again
        height = np.sqrt(np.einsum("bn,bn->b", w, w))
        factor[:, i, i] = height
        basis[:, i] = w / np.where(height > 0, height, 1.0)[:, None]
    return basis, factor


def _triangular_inverse(factor: np.ndarray, diagonal: np.ndarray) -> np.ndarray:
    """Inverse (B, r, r) of lower-triangular matrices with the given (nonzero) diagonal, row by row.

    Its error is that of back substitution (triangular inverses are computed stably), and one
    matrix product by it is cheaper than r² substitution passes over every point.
    """
    b, r, _ = factor.shape
    inverse = np.zeros_like(factor)
    for i in range(r):
        inverse[:, i, i] = 1.0 / diagonal[:, i]
        for j in range(i):
            inverse[:, i, j] = -np.einsum("bk,bk->b", factor[:, i, j:i], inverse[:, j:i, j]) / diagonal[:, i]
    return inverse


def _enumerate(points: np.ndarray, vertices: np.ndarray) -> np.ndarray:
    """Squared distances (B, P) of points (B, P, n) to the hulls of vertices (B, K, n)."""
    n = points.shape[2]
    k = vertices.shape[1]
    best = np.full(points.shape[:2], np.inf)
    for i in range(k):  # the vertices: always feasible, so `best` is finite afterwards
        offsets = points - vertices[:, i:i + 1]
        np.minimum(best, np.einsum("bpn,bpn->bp", offsets, offsets), out=best)
    for size in range(2, min(k, n + 1) + 1):
        r = size - 1
        for subset in itertools.combinations(range(k), size):
            base = vertices[:, subset[0]]  # (B, n)
            basis, factor = _orthonormal_basis(vertices[:, subset[1:]] - base[:, None])  # (B, r, n), (B, r, r)
            heights = np.diagonal(factor, axis1=1, axis2=2)  # (B, r), ≥ 0
            independent = heights.min(axis=1) > DEGENERATE
            if not independent.any():
                continue
            inverse = _triangular_inverse(factor, np.where(independent[:, None], heights, 1.0))
            offsets = points - base[:, None]  # (B, P, n)
            coords = basis @ offsets.transpose(0, 2, 1)  # (B, r, P): the projection in the basis
            mu = inverse.transpose(0, 2, 1) @ coords  # its barycentric coordinates: coords = factorᵀ μ
            # Accept only points of the hull (λ ≥ 0); the residual is then the distance to that very
            # point, so every accepted value is an upper bound and the least one is the distance.
            feasible = independent[:, None] & (mu >= 0).all(axis=1) & (mu.sum(axis=1) <= 1)
            if r == n:  # a full-dimensional simplex: the projection is the point itself
                best[feasible] = 0.0
                continue
            residual = offsets - coords.transpose(0, 2, 1) @ basis
            squared = np.einsum("bpn,bpn->bp", residual, residual)
            np.minimum(best, np.where(feasible, squared, np.inf), out=best)
    return best


# --- the methods, on a batch of hulls ---------------------------------------------------------------

def _classic(method: str, points: np.ndarray, vertices: np.ndarray) -> np.ndarray:
    """(B, P) distances, in the units of the (normalised) input, by ``"enumerate"`` or ``"wolfe"``."""
    b, p, n = points.shape
    if method == "wolfe":
        out = np.empty((b, p))
        for h in range(b):
            for i in range(p):
                corral, weights = wolfe(vertices[h] - points[h, i])
                out[h, i] = np.linalg.norm(weights @ (vertices[h, corral] - points[h, i]))
        return out
    out = np.empty((b, p))
    # Temporaries are (hulls, points, n): block both axes so that each stays below BLOCK elements.
    points_per_block = max(1, min(p, BLOCK // max(n, 1)))
    hulls_per_block = max(1, BLOCK // (points_per_block * max(n, 1)))
    for start in range(0, b, hulls_per_block):
        stop = min(b, start + hulls_per_block)
        for first in range(0, p, points_per_block):
            last = min(p, first + points_per_block)
            squared = _enumerate(points[start:stop, first:last], vertices[start:stop])
            out[start:stop, first:last] = np.sqrt(squared)
    return out


def _fallback(points: np.ndarray, vertices: np.ndarray) -> np.ndarray:
    """(B, P) distances for the hulls ``"facets"`` leaves: by enumeration if there are few subsets, else Wolfe's."""
    k, n = vertices.shape[1:]
    scaled_p, scaled_v, scale = normalise(points, vertices)
    return _classic(_classic_method(k, n), scaled_p, scaled_v) * scale[:, None]


def _distances(points: np.ndarray, vertices: np.ndarray, method: str) -> np.ndarray:
    """(B, P) distances of points (B, P, n) to the hulls of vertices (B, K, n)."""
    k, n = vertices.shape[1:]
    chosen = _method(method, k, n, points.shape[1])
    if chosen == "facets":
        return facets(points, vertices, _fallback)
    scaled_p, scaled_v, radius = normalise(points, vertices)
    return _classic(chosen, scaled_p, scaled_v) * radius[:, None]


def hull_distance(points: ArrayLike, hull_vertices: ArrayLike, *, method: str = "auto") -> np.ndarray:
    """Euclidean distance of each point to the convex hull of ``hull_vertices``.

    Parameters
    ----------
    points : array_like, shape (P, n)
    hull_vertices : array_like, shape (K, n)
        Any finite set (interior points, repeats and affinely dependent sets are fine).
    method : {"auto", "enumerate", "facets", "wolfe"}
        See the module: ``"auto"`` enumerates for few vertices and points and uses ``"facets"``
        otherwise; all give the same distances to rounding.

    Returns
    -------
    numpy.ndarray, shape (P,)
        Zero (up to rounding) for points of the hull.

    Raises
    ------
    DimensionError
        Arrays of the wrong rank, no vertex, or dimensions that differ.
    SpecError
        Non-finite values, or an unknown ``method``.

    Examples
    --------
    >>> triangle = [[0.0, 0.0], [4.0, 0.0], [0.0, 4.0]]
    >>> hull_distance([[1.0, 1.0], [-3.0, 0.0], [4.0, 4.0], [4.0, 0.0]], triangle).round(12).tolist()
    [0.0, 3.0, 2.828427124746, 0.0]
    >>> hull_distance([[5.0]], [[0.0], [2.0]], method="wolfe").tolist()  # an interval
    [3.0]

    Many vertices (here ``"auto"`` is ``"facets"``): a regular 12-gon of radius 1 contains its centre
    and is at distance ``2 − cos(π/12)`` from ``(2, 0)``, whose nearest point is an edge's midpoint:

    >>> angles = np.linspace(0.0, 2.0 * np.pi, 12, endpoint=False) + np.pi / 12
    >>> polygon = np.column_stack([np.cos(angles), np.sin(angles)])
    >>> d = hull_distance([[0.0, 0.0], [2.0, 0.0]], polygon)
    >>> float(d[0]), bool(abs(d[1] - (2.0 - np.cos(np.pi / 12))) < 1e-15)
    (0.0, True)
    """
    p = _as_array(points, "points", 2)
    vertices = _as_array(hull_vertices, "hull_vertices", 2)
    if vertices.shape[0] == 0:
        raise DimensionError("hull_vertices", "expected at least one vertex, got none")
    if vertices.shape[1] != p.shape[1]:
        raise DimensionError("hull_vertices",
                             f"expected points of dimension {p.shape[1]} (as points), got shape {vertices.shape}")
    if p.shape[0] == 0:
        return np.zeros(0)
    return _distances(p[None], vertices[None], method)[0]


def hull_distances(x_followers: ArrayLike, x_leaders: ArrayLike, *, method: str = "auto") -> np.ndarray:
    """Distance of each follower to the leaders' convex hull, at every time.

    Parameters
    ----------
    x_followers : array_like, shape (T, M, n)
    x_leaders : array_like, shape (T, K, n)
        The hull at time ``t`` is ``conv(x_leaders[t])``.
    method : {"auto", "enumerate", "facets", "wolfe"}
        As :func:`hull_distance`; the cost model of ``"auto"`` counts ``M`` points per hull.  For
        many leaders ``"facets"`` costs a fixed amount per time step (in 3-D mostly Qhull's) plus a
        few passes over followers × hull edges.

    Returns
    -------
    numpy.ndarray, shape (T, M)

    Raises
    ------
    DimensionError, SpecError
        As :func:`hull_distance` (fields ``x_followers``, ``x_leaders``).

    Examples
    --------
    Two leaders on a segment that moves up by one per time step:

    >>> leaders = [[[0.0, 0.0], [2.0, 0.0]], [[0.0, 1.0], [2.0, 1.0]]]
    >>> followers = [[[1.0, 0.0], [3.0, 0.0]], [[1.0, 0.0], [3.0, 0.0]]]
    >>> hull_distances(followers, leaders).round(12).tolist()
    [[0.0, 1.0], [1.0, 1.414213562373]]
    """
    followers = _as_array(x_followers, "x_followers", 3)
    leaders = _as_array(x_leaders, "x_leaders", 3)
    t, m, n = followers.shape
    if leaders.shape[0] != t or leaders.shape[2] != n or leaders.shape[1] == 0:
        raise DimensionError("x_leaders", f"expected shape ({t}, K ≥ 1, {n}) (as x_followers), got {leaders.shape}")
    if t == 0 or m == 0:
        return np.zeros((t, m))
    return _distances(followers, leaders, method)


def nearest_hull_point(point: ArrayLike, hull_vertices: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """The point of ``conv(hull_vertices)`` nearest to ``point`` and its barycentric weights.

    Wolfe's minimum-norm-point algorithm (see the module).

    Parameters
    ----------
    point : array_like, shape (n,)
    hull_vertices : array_like, shape (K, n)

    Returns
    -------
    nearest : numpy.ndarray, shape (n,)
    weights : numpy.ndarray, shape (K,)
        ``λ ≥ 0`` with ``Σλ = 1`` and ``nearest = λ @ hull_vertices``; at most ``n + 1`` nonzero.

    Examples
    --------
    >>> square = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]
    >>> nearest, weights = nearest_hull_point([2.0, 0.5], square)
    >>> nearest.tolist(), weights.tolist()
    ([1.0, 0.5], [0.0, 0.5, 0.5, 0.0])
    """
    p = _as_array(point, "point", 1)
    vertices = _as_array(hull_vertices, "hull_vertices", 2)
    if vertices.shape[0] == 0 or vertices.shape[1] != p.shape[0]:
        raise DimensionError("hull_vertices", f"expected shape (K ≥ 1, {p.shape[0]}), got {vertices.shape}")
    scaled_p, scaled_v, _ = normalise(p[None], vertices)
    corral, weights = wolfe(scaled_v - scaled_p)
    full = np.zeros(vertices.shape[0])
    full[corral] = weights
    return full @ vertices, full
