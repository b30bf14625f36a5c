r"""Euclidean distance from points to the convex hull of a finite set of vertices.

The distance of ``p`` to ``conv{v_1, …, v_K}`` is the value of the small quadratic program

.. math:: \min_{\lambda}\ \Bigl\|p - \sum_i \lambda_i v_i\Bigr\|_2
          \quad\text{s.t.}\quad \lambda \ge 0,\ \textstyle\sum_i \lambda_i = 1 .

No solver library is used (the toolbox calls a solver from one module of ``lmi_design`` only); three
exact finite methods are implemented here.

``"facets"``
    Through the hull's boundary, vectorised over many points and many hulls (in
    :func:`hull_distances`, one hull per time step).  Per hull: its affine hull, of dimension ``r``,
    from an SVD of the centred vertices (a direction whose singular value is at most ``1e-14·R`` is
    dropped, which moves no vertex by more than about that); the squared distance is the one within
    the affine hull plus the squared residual across it (Pythagoras, exact since the hull lies in
    its affine hull).  Within it the hull is a point (``r = 0``), an interval (``r = 1``), a convex
    polygon (``r = 2``: Andrew's monotone chain, vectorised over the hulls) or a convex polyhedron
    (``r = 3``: Qhull's triangulated facets from ``scipy.spatial.ConvexHull``, run on whitened
    coordinates so that thin hulls do not defeat it).  Every edge and facet gives affine functions
    of a point (the signed distance to its line or plane, offsets along and across it), evaluated
    for all points by one matrix product per hull.  A point on the inner side of every edge or facet
    by more than ``1e-14·(R + ‖p − c‖)`` (``c`` the vertices' mean), above their rounding error, is
    inside; any other point is at the least distance to the boundary's edges and facets: exact
    outside, and at most about that margin for a point of the hull so close to a facet's plane.
    Each boundary is checked against all the vertices (they must be within ``4e-14·R`` of it).
    Hulls with ``r > 3``, and the rare ones whose boundary Qhull cannot find or that fail the check,
    are left to ``"enumerate"`` (at most :data:`ENUMERATION_LIMIT` subsets) or ``"wolfe"``.  The
    cost is a fixed one per hull (in 3-D mostly Qhull's, about 0.1 ms) plus a few passes over
    points × edges: for 1000 followers of 20 leaders in the plane over 3001 time steps a quarter of
    a second on a quiet machine, where Wolfe's algorithm took six to ten minutes.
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
    Math. Programming 11, 1976) on the translated vertices ``v_i − p``: an active-set method that
    keeps an affinely independent corral and terminates after finitely many steps with the exact
    active face.  One point at a time; works for any ``K`` and ``n``; :func:`nearest_hull_point`
    uses it, for the weights.

``"auto"`` (the default) enumerates when that is cheaper by a rough cost model (subsets × points
against a cost per hull plus points × edges: a simplex with few points, say, like zhou2025's three
leaders in the plane) and uses ``"facets"`` otherwise; in more than 3 dimensions it enumerates up to
:data:`ENUMERATION_LIMIT` subsets, and beyond that ``"facets"`` handles the hulls of dimension at
most 3 and hands the others to Wolfe's algorithm.

All work on coordinates centred at the vertices' mean and scaled by their radius ``R``, so the
result is invariant to translation and scale and the tolerances below are relative.  The methods are
accurate whatever the shape of the hull (thin, nearly collinear, clustered or repeated vertices):
projections go through orthonormal bases (Gram–Schmidt with reorthogonalisation for the batched
faces, an SVD for Wolfe's corral and for the affine hull), never through Gram inverses, which square
the conditioning of a thin face, so enumeration is backward stable; the facets' normals are accurate
to a few rounding units (an edge's in the plane; a triangle's by compensated arithmetic, which a
plain cross product is not for a sliver), their inside test has a margin above its rounding error,
and every boundary is checked against its hull's vertices.  The error is then a small multiple of
the rounding unit times ``R`` plus the distance (about ``1e-14`` of that in practice), plus the
rounding of the input coordinates themselves, which centring exposes when they are large compared
with ``R``.  A face whose vertices become affinely dependent if moved by less than ``1e-14·R`` is
treated as degenerate and dropped; such a face lies within about that distance of its proper faces,
so this costs at most a small multiple of that.  ``"facets"`` gives exactly zero for the points of
the hull except those within about ``1e-14·R`` of its boundary (vertices included), which get a
value of that order.  Wolfe's optimality test is relative to the current distance, not to ``R``, yet
on thin hulls the algorithm can still stop early: a known case (a hull 4.5e-10 thin in space) is off
by 5.7e-11 (``test_thin_polyhedron_found_against_wolfe``).  ``"auto"`` uses it only where
``"facets"`` does not apply and there are too many subsets to enumerate.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
from numpy.typing import ArrayLike

from stability.errors import DimensionError, SpecError

__all__ = ["ENUMERATION_LIMIT", "hull_distance", "hull_distances", "nearest_hull_point"]

#: Enumeration is used (by ``"auto"``, and where ``"facets"`` does not apply) only when
#: ``Σ_{s ≤ n+1} C(K, s)`` is at most this; Wolfe's algorithm beyond it.
ENUMERATION_LIMIT = 512

# Wolfe's stopping rule ‖x‖² − min_i ⟨x, q_i⟩ ≤ _WOLFE_TOL · ‖x‖ · max_i ‖q_i‖: the rounding level of
# the dots when x is orthogonal to its face to rounding (see _affine_minimiser).
_WOLFE_TOL = 1e-14
# A face whose vertices become affinely dependent if moved by less than this (in units of the hull's
# radius) is degenerate here: a height or singular value this small is within ~50 rounding units of
# the noise in computing it.
_DEGENERATE = 1e-14
# Elements (points × vertices × dimension) handled per vectorised block, to bound the memory.
_BLOCK = 1 << 21
# Elements per temporary in the evaluation of boundaries: cache-sized blocks run about 3× faster.
_CACHE = 1 << 16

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


def _normalise(points: np.ndarray, vertices: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Centre at the vertices' mean and scale by their radius, per hull (leading axis).

    Nothing is squared before scaling (squares under- or overflow beyond 1e±154).  The scale is at
    least 1e-100 of the farthest point's offset, so that no squared scaled offset overflows: a hull
    that much smaller than a point's offset is one point to rounding, for that point.
    """
    centre = vertices.mean(axis=-2, keepdims=True)
    offsets, shifted = points - centre, vertices - centre
    reach = np.maximum(offsets.max(axis=(-2, -1)), -offsets.min(axis=(-2, -1)))
    radius = _radius(shifted, reach)[..., None, None]
    return offsets / radius, shifted / radius, radius[..., 0, 0]


def _radius(shifted: np.ndarray, reach: np.ndarray) -> np.ndarray:
    """The scale of :func:`_normalise`: the centred vertices' radius, at least 1e-100·reach, else 1."""
    spread = np.abs(shifted).max(axis=(-2, -1))
    unit = np.where(spread > 0, spread, 1.0)[..., None, None]
    radius = np.sqrt(((shifted / unit) ** 2).sum(axis=-1).max(axis=-1)) * unit[..., 0, 0]
    radius = np.maximum(radius, 1e-100 * reach)
    return np.where(radius > 0, radius, 1.0)  # points at the one vertex: any scale


# --- Wolfe's minimum-norm-point algorithm ---------------------------------------------------------

def _affine_minimiser(corral: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
    """The point ``x`` of least norm in the affine hull of the rows, and its weights α (Σα = 1, any sign).

    ``None`` when the rows are affinely dependent to rounding (the differences from the first row
    have a singular value below :data:`_DEGENERATE`).  A full SVD of those differences gives ``x``
    as the projection of the first row onto the orthogonal complement of the face, which makes ``x``
    orthogonal to the face to rounding relative to ‖x‖.  Forming ``Σ α_i q_i`` instead leaves a
    component of size ε·max‖q_i‖ in the face, which swamps Wolfe's test ⟨x, q_j⟩ < ‖x‖² for faces
    thinner than ε·max‖q_i‖/‖x‖; a Gram inverse would also square the conditioning of a thin face.
    """
    base = corral[0]
    r = corral.shape[0] - 1
    if r == 0:
        return np.ones(1), base.copy()
    left, singular, right = np.linalg.svd((corral[1:] - base).T)  # (n, n), (min(n, r),), (r, r)
    if singular.shape[0] < r or singular[-1] <= _DEGENERATE:  # (more than n + 1 rows: dependent)
        return None
    coords = left.T @ base
    beta = -(right.T @ (coords[:r] / singular))  # base + β @ differences = x
    x = left[:, r:] @ coords[r:]  # zero if the corral spans the space
    return np.concatenate(([1.0 - beta.sum()], beta)), x


def _wolfe(q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Least-norm point of conv(rows of q): (indices of the corral, their weights)."""
    k, n = q.shape
    squared = np.einsum("ij,ij->i", q, q)
    scale = float(squared.max())
    corral = [int(np.argmin(squared))]
    weights = np.ones(1)
    x = q[corral[0]]
    if scale == 0.0:
        return np.array(corral), weights
    # Each major step adds a vertex and each minor step removes one; the corral never exceeds n + 1
    # vertices, so this bound is never reached in exact arithmetic.
    for _ in range(50 * (k + n) + 100):
        dots = q @ x
        j = int(np.argmin(dots))
        norm2 = float(x @ x)
        # ‖x − x*‖² ≤ ‖x‖² − min_j ⟨x, q_j⟩, so the test must be relative to ‖x‖, not to the hull (an
        # absolute one accepts ‖x‖ up to √tol·max‖q_i‖); j in the corral is the rounding floor.
        if norm2 - float(dots[j]) <= _WOLFE_TOL * math.sqrt(norm2 * scale) or j in corral:
            break
        previous = (list(corral), weights)
        corral.append(j)
        weights = np.append(weights, 0.0)
        while True:
            solved = _affine_minimiser(q[corral])
            if solved is None:  # q_j (nearly) in the corral's affine hull: it offers no real descent
                corral = []
                break
            alpha, x_new = solved
            if np.all(alpha > 0):
                weights = alpha
                break
            # Move from the weights towards α until the first weight reaches zero; drop it; repeat.
            leaving = alpha <= 0
            gap = weights - alpha  # ≥ weights > 0 where leaving, except a zero weight with α = 0
            ratios = np.full(len(corral), np.inf)
            ratios[leaving] = weights[leaving] / np.maximum(gap[leaving], np.finfo(float).tiny)
            first = int(np.argmin(ratios))
            weights = weights + min(float(ratios[first]), 1.0) * (alpha - weights)
            keep = weights > 0
            keep[first] = False
            corral = [c for c, kept in zip(corral, keep) if kept]
            weights = weights[keep]
            if not corral:  # rounding only
                break
            weights = weights / weights.sum()
            if len(corral) == 1:
                x_new = q[corral[0]]
                break
        if not corral:
            corral, weights = previous
            break
        if float(x_new @ x_new) >= norm2:  # Wolfe's steps decrease ‖x‖ strictly; no decrease = rounding floor
            corral, weights = previous
            break
        x = x_new
    return np.array(corral), weights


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
    scaled_p, scaled_v, _ = _normalise(p[None], vertices)
    corral, weights = _wolfe(scaled_v - scaled_p)
    full = np.zeros(vertices.shape[0])
    full[corral] = weights
    return full @ vertices, full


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
            independent = heights.min(axis=1) > _DEGENERATE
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


# --- facets: the hull's boundary, per hull, in the coordinates of its affine hull ------------------

def _convex_polygons(vertices: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Counterclockwise hull vertices of many planar point sets (G, K, 2): indices (G, H) and counts (G,).

    Andrew's monotone chain, vectorised over the sets: the points sorted lexicographically, the lower
    chain left to right and the upper one right to left.  A point that makes no strict left turn with
    its current neighbours in a chain lies on or beyond the chord of two of the points, so it is no
    vertex of that chain; all such points are removed at once, until none is left.  Rows past a set's
    count repeat its last vertex.  A turn misjudged by rounding keeps or drops a point within a few
    rounding units of a chord; the callers check the polygon against all the points.
    """
    g, k, _ = vertices.shape
    order = np.lexsort((vertices[..., 1], vertices[..., 0]), axis=-1)
    chain = np.concatenate([order, order[:, ::-1]], axis=1)  # (G, 2K)
    x = np.take_along_axis(vertices[..., 0], chain, axis=1)
    y = np.take_along_axis(vertices[..., 1], chain, axis=1)
    size = 2 * k
    position = np.arange(size)
    fixed = np.zeros(size, dtype=bool)
    fixed[[0, k - 1, k, size - 1]] = True  # the extreme points end both chains
    alive = np.ones((g, size), dtype=bool)
    rows = np.arange(g)[:, None]
    for _ in range(size):
        before = np.maximum.accumulate(np.where(alive, position, 0), axis=1)  # last alive ≤ i
        after = np.minimum.accumulate(np.where(alive, position, size - 1)[:, ::-1], axis=1)[:, ::-1]
        prev, nxt = before[:, :-2], after[:, 2:]  # for the positions 1 … size − 2
        px, py, nx, ny = x[rows, prev], y[rows, prev], x[rows, nxt], y[rows, nxt]
        cx, cy = x[:, 1:-1], y[:, 1:-1]
        turn = (cx - px) * (ny - py) - (cy - py) * (nx - px)
        drop = alive[:, 1:-1] & ~fixed[1:-1] & (turn <= 0)
        if not drop.any():
            break
        alive[:, 1:-1] &= ~drop
    alive[:, [k, size - 1]] = False  # the extreme points, again
    counts = alive.sum(axis=1)
    first = np.argsort(~alive, axis=1, kind="stable")[:, :max(int(counts.max()), 1)]
    last = np.take_along_axis(first, np.maximum(counts - 1, 0)[:, None], axis=1)
    first = np.where(np.arange(first.shape[1]) < counts[:, None], first, last)
    return np.take_along_axis(chain, first, axis=1), counts


def _check(squared: np.ndarray, p: int, tolerance: np.ndarray | float) -> np.ndarray:
    """Per hull: is every vertex (columns ``p`` onward) within ``tolerance`` of the computed polytope?

    The polytope's vertices are vertices of the hull, so it lies in the hull; if the hull's vertices
    are within ``tolerance`` of it, so is the hull, and every distance is right to ``tolerance``.
    """
    return squared[:, p:].max(axis=1, initial=0.0) <= np.square(tolerance)


def _polygon_squared(cloud: np.ndarray, p: int) -> tuple[np.ndarray, np.ndarray]:
    """Squared distances (S, P) to convex polygons, and which of them passed their check.

    ``cloud`` (S, 3, P + K): planar points as homogeneous columns, the last K of them the vertices.
    Each edge (outward unit normal ``n``, direction ``u``, length ``L``) gives two affine functions of
    a point: its signed distance ``s`` to the edge's line and its offset ``t`` along it from the edge's
    midpoint; the squared distance to the edge is ``s² + max(|t| − L/2, 0)²``, and all of them for all
    points are one matrix product per polygon.  A point is inside if every ``s`` is at most
    ``−1e-14·(1 + ‖point‖)``, more than their rounding error, so only points of the polygon pass; the
    others get the distance to the boundary: exact outside, and at most about that bound for a point
    of the polygon that fails the test (such a point is that close to an edge's line).
    """
    steps_total, _, columns = cloud.shape
    out = np.full((steps_total, p), np.nan)
    ok = np.zeros(steps_total, dtype=bool)
    vertices = cloud[:, :2, p:].transpose(0, 2, 1)
    indices, counts = _convex_polygons(vertices)
    for h in np.unique(counts):
        if h < 3:  # collinear to rounding: left to the fallback
            continue
        steps = np.flatnonzero(counts == h)
        corners = np.take_along_axis(vertices[steps], indices[steps, :h, None], axis=1)  # (S, H, 2)
        edges = np.roll(corners, -1, axis=1) - corners
        lengths = np.hypot(edges[..., 0], edges[..., 1])
        good = lengths.min(axis=1) > 0
        unit = edges / np.where(lengths > 0, lengths, 1.0)[..., None]
        normal = np.stack([unit[..., 1], -unit[..., 0]], axis=-1)
        half = 0.5 * lengths
        forms = np.empty((len(steps), 2 * h, 3))  # rows: s for each edge, then t for each edge
        forms[:, :h, :2] = normal
        forms[:, :h, 2] = -np.einsum("shc,shc->sh", normal, corners)
        forms[:, h:, :2] = unit
        forms[:, h:, 2] = -(np.einsum("shc,shc->sh", unit, corners) + half)
        part = cloud if len(steps) == steps_total else cloud[steps]
        squared = np.empty((len(steps), columns))
        width = min(columns, max(1, _CACHE // (2 * h)))
        per_block = max(1, _CACHE // (2 * h * width))
        for start in range(0, len(steps), per_block):
            stop = min(len(steps), start + per_block)
            for first in range(0, columns, width):
                last = min(columns, first + width)
                chunk = part[start:stop, :, first:last]
                values = forms[start:stop] @ chunk  # (s, 2H, w)
                signed, along = values[:, :h], values[:, h:]
                reach = np.sqrt(chunk[:, 0] ** 2 + chunk[:, 1] ** 2)
                inside = signed.max(axis=1) <= -_DEGENERATE * (1.0 + reach)
                np.abs(along, out=along)
                along -= half[start:stop, :, None]
                np.maximum(along, 0.0, out=along)
                along *= along
                signed *= signed
                along += signed
                block = along.min(axis=1)
                block[inside] = 0.0
                squared[start:stop, first:last] = block
        out[steps] = squared[:, :p]
        ok[steps] = good & _check(squared, p, 4 * _DEGENERATE)
    return out, ok


_SPLITTER = 134217729.0  # 2**27 + 1: Dekker's split of a double into two halves of 26 bits


def _two_product(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``a·b = p + e`` exactly (Dekker; no overflow for the normalised coordinates here)."""
    p = a * b
    c = _SPLITTER * a
    a_hi = c - (c - a)
    c = _SPLITTER * b
    b_hi = c - (c - b)
    a_lo, b_lo = a - a_hi, b - b_hi
    return p, ((a_hi * b_hi - p) + a_hi * b_lo + a_lo * b_hi) + a_lo * b_lo


def _two_difference(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``a − b = s + e`` exactly (Knuth's TwoSum)."""
    s = a - b
    virtual = s - a
    return s, (a - (s - virtual)) - (b + virtual)


def _accurate_normals(a: np.ndarray, b: np.ndarray, c: np.ndarray) -> np.ndarray:
    """``(b − a) × (c − a)`` (…, 3) to a few rounding units of its own size, however thin the triangle.

    The differences are split exactly into a rounded part and its error, the products of the rounded
    parts are formed exactly and subtracted exactly; only terms a rounding unit smaller than the
    products are rounded.  A plain cross product is only accurate to ε·|b − a|·|c − a|, which for a
    sliver (a vertex near the middle of the opposite edge) is much more than the result.
    """
    u, u_err = _two_difference(b, a)
    v, v_err = _two_difference(c, a)
    out = np.empty(np.broadcast(a, b, c).shape)
    for i, j, k in ((0, 1, 2), (1, 2, 0), (2, 0, 1)):
        p, p_err = _two_product(u[..., j], v[..., k])
        q, q_err = _two_product(u[..., k], v[..., j])
        s, s_err = _two_difference(p, q)
        small = ((u[..., j] * v_err[..., k] + u_err[..., j] * v[..., k])
                 - (u[..., k] * v_err[..., j] + u_err[..., k] * v[..., j]))
        out[..., i] = s + (s_err + (p_err - q_err) + small)
    return out


def _polyhedron_squared(cloud: np.ndarray, p: int, whiten: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Squared distances (S, P) to convex polyhedra, and which of them passed their check.

    ``cloud`` (S, 4, P + K) as for :func:`_polygon_squared`; ``whiten`` (S, 3, 3) maps the vertices
    to coordinates in which they are spread alike in all directions.  Qhull
    (``scipy.spatial.ConvexHull``, facets triangulated) finds the boundary in those coordinates (an
    affine map changes no face, and a thin hull would make Qhull fail), the triangles turned to run
    counterclockwise about its outward normals.  Then, as in the plane, one matrix product of affine
    functions per polyhedron: each triangle's signed distance ``s`` (its unit normal accurate to a few
    rounding units, see :func:`_accurate_normals`) and the in-plane distances to its three sides (all
    ≥ 0: the foot of the point is in the triangle, and the squared distance to it is ``s²``), and
    for each edge its offset along it from its midpoint and two coordinates across it.  The inside
    test and its tolerance are those of the plane.  A polyhedron on which Qhull fails, or whose
    triangles do not close up or include one of zero area, is left to the fallback.
    """
    from scipy.spatial import ConvexHull, QhullError

    steps_total, _, columns = cloud.shape
    out = np.full((steps_total, p), np.nan)
    ok = np.zeros(steps_total, dtype=bool)
    vertices = cloud[:, :3, p:].transpose(0, 2, 1)  # (S, K, 3)
    k = vertices.shape[1]
    spread = vertices @ whiten
    mirrored = np.linalg.det(whiten) < 0  # then counterclockwise there is clockwise here
    hulls: dict[int, list[tuple[int, np.ndarray]]] = {}
    for step in range(steps_total):
        try:
            hull = ConvexHull(spread[step])
        except (QhullError, ValueError):
            continue
        oriented = hull.simplices.copy()
        # Qhull's outward normals, in the whitened coordinates, against the triangles' own there
        own = np.cross(*(spread[step][oriented[:, 1:]] - spread[step][oriented[:, :1]]).transpose(1, 0, 2))
        turned = (np.einsum("fc,fc->f", own, hull.equations[:, :3]) < 0) != mirrored[step]
        oriented[turned] = oriented[turned][:, ::-1]
        hulls.setdefault(len(oriented), []).append((step, oriented))
    for f, found in hulls.items():
        steps = np.array([step for step, _ in found])
        triangles = np.stack([oriented for _, oriented in found])  # (S, F, 3)
        corners = vertices[steps]
        tri = np.take_along_axis(corners[:, None], triangles[..., None], axis=2)  # (S, F, 3, 3)
        raw = _accurate_normals(tri[:, :, 0], tri[:, :, 1], tri[:, :, 2])
        twice_area = np.sqrt(np.einsum("sfc,sfc->sf", raw, raw))
        ends = np.stack([triangles, np.roll(triangles, -1, axis=2)], axis=-1).reshape(len(steps), 3 * f, 2)
        codes, backward = ends[..., 0] * k + ends[..., 1], ends[..., 1] * k + ends[..., 0]
        closed = np.all(np.sort(codes, axis=1) == np.sort(backward, axis=1), axis=1)  # each edge once each way
        good = closed & (twice_area.min(axis=1) > 0)
        if not good.any():
            continue
        steps, tri, raw, twice_area, corners = steps[good], tri[good], raw[good], twice_area[good], corners[good]
        count, e = len(steps), 3 * f // 2
        pairs = ends[good][(ends[good][..., 0] < ends[good][..., 1])].reshape(count, e, 2)
        normal = raw / twice_area[..., None]  # outward, the corners counterclockwise about it
        sides = np.roll(tri, -1, axis=2) - tri  # A→B, B→C, C→A
        sides /= np.sqrt(np.einsum("sfkc,sfkc->sfk", sides, sides))[..., None]
        inward = np.cross(normal[:, :, None], sides)  # in the plane, into the triangle
        start = np.take_along_axis(corners, pairs[..., :1], axis=1)
        segment = np.take_along_axis(corners, pairs[..., 1:], axis=1) - start
        seg_length = np.sqrt(np.einsum("sec,sec->se", segment, segment))
        along = segment / seg_length[..., None]
        axis = np.eye(3)[np.argmin(np.abs(along), axis=2)]  # the axis least aligned with the edge
        across1 = np.cross(along, axis)
        across1 /= np.sqrt(np.einsum("sec,sec->se", across1, across1))[..., None]
        across2 = np.cross(along, across1)
        forms = np.empty((count, 4 * f + 3 * e, 4))
        row = 0
        rows = ((normal, tri[:, :, 0]), (inward.reshape(count, 3 * f, 3), tri.reshape(count, 3 * f, 3)),
                (across1, start), (across2, start), (along, start))
        for direction, origin in rows:
            forms[:, row:row + direction.shape[1], :3] = direction
            forms[:, row:row + direction.shape[1], 3] = -np.einsum("sjc,sjc->sj", direction, origin)
            row += direction.shape[1]
        half = 0.5 * seg_length
        forms[:, 4 * f + 2 * e:, 3] -= half  # offsets along the edges from their midpoints
        part = cloud[steps]
        squared = np.empty((count, columns))
        width = min(columns, max(1, _CACHE // forms.shape[1]))
        per_block = max(1, _CACHE // (forms.shape[1] * width))
        for first_step in range(0, count, per_block):
            block = slice(first_step, first_step + per_block)
            for first in range(0, columns, width):
                chunk = part[block, :, first:first + width]
                values = forms[block] @ chunk  # (s, J, w)
                reach = np.sqrt(np.einsum("scw,scw->sw", chunk[:, :3], chunk[:, :3]))
                signed = values[:, :f]
                inside = signed.max(axis=1) <= -_DEGENERATE * (1.0 + reach)
                feet = (values[:, f:4 * f].reshape(len(chunk), f, 3, -1) >= 0).all(axis=2)
                face = np.where(feet, signed * signed, np.inf).min(axis=1)
                across = values[:, 4 * f:4 * f + 2 * e]
                across *= across
                beyond = values[:, 4 * f + 2 * e:]
                np.abs(beyond, out=beyond)
                beyond -= half[block, :, None]
                np.maximum(beyond, 0.0, out=beyond)
                beyond *= beyond
                beyond += across[:, :e]
                beyond += across[:, e:]
                np.minimum(face, beyond.min(axis=1), out=face)
                face[inside] = 0.0
                squared[block, first:first + width] = face
        out[steps] = squared[:, :p]
        ok[steps] = _check(squared, p, 4 * _DEGENERATE)
    return out, ok


def _facets_block(points: np.ndarray, vertices: np.ndarray) -> np.ndarray:
    """(B, P) distances of points (B, P, n) to the hulls of vertices (B, K, n); see :func:`_facets`."""
    b, p, n = points.shape
    k = vertices.shape[1]
    # scaled as by _normalise, into homogeneous columns: the points, then the vertices
    centre = vertices.mean(axis=1, keepdims=True)
    shifted = vertices - centre
    cloud = np.empty((b, n + 1, p + k))
    offsets = cloud[:, :n, :p]
    np.subtract(points.transpose(0, 2, 1), centre.transpose(0, 2, 1), out=offsets)
    reach = np.maximum(offsets.max(axis=(1, 2)), -offsets.min(axis=(1, 2)))
    radius = _radius(shifted, reach)
    scaled = shifted / radius[:, None, None]
    offsets /= radius[:, None, None]
    cloud[:, :n, p:] = scaled.transpose(0, 2, 1)
    cloud[:, n] = 1.0
    mean = scaled.mean(axis=1)  # ≈ 0; centring again makes the SVD's span the affine hull's
    centred = scaled - mean[:, None]
    _, singular, right = np.linalg.svd(centred, full_matrices=False)
    ranks = np.count_nonzero(singular > _DEGENERATE, axis=1)
    squared = np.full((b, p), np.nan)
    pending = np.zeros(b, dtype=bool)
    for r in np.unique(ranks):
        steps = np.flatnonzero(ranks == r)
        if r > 3:
            pending[steps] = True
            continue
        if r == n:  # full-dimensional: the coordinates as they are
            inner, across = (cloud if len(steps) == b else cloud[steps]), 0.0
        else:  # coordinates in the affine hull (orthonormal rows of the SVD) and the residual across it
            basis = right[steps, :r]  # (S, r, n)
            offsets = cloud[steps, :n] - mean[steps, :, None]  # (S, n, P + K)
            coords = basis @ offsets
            residual = offsets[:, :, :p] - basis.transpose(0, 2, 1) @ coords[:, :, :p]
            across = np.einsum("snp,snp->sp", residual, residual)
            inner = np.concatenate([coords, np.ones((len(steps), 1, p + k))], axis=1)
        ok = np.ones(len(steps), dtype=bool)
        if r == 0:
            within = np.zeros((len(steps), p))
        elif r == 1:
            line = inner[:, 0]
            low, high = line[:, p:].min(axis=1, keepdims=True), line[:, p:].max(axis=1, keepdims=True)
            within = np.maximum(np.maximum(low - line[:, :p], line[:, :p] - high), 0.0) ** 2
        elif r == 2:
            within, ok = _polygon_squared(inner, p)
        else:  # for Qhull: coordinates along the principal directions, divided by their singular values
            axes = np.eye(3)[None] if r < n else right[steps, :3].transpose(0, 2, 1)  # columns
            within, ok = _polyhedron_squared(inner, p, axes / singular[steps, None, :3])
        squared[steps] = within + across
        pending[steps[~ok]] = True
    out = np.sqrt(squared) * radius[:, None]
    if pending.any():
        scaled_p, scaled_v, scale = _normalise(points[pending], vertices[pending])
        out[pending] = _classic(_classic_method(k, n), scaled_p, scaled_v) * scale[:, None]
    return out


def _facets(points: np.ndarray, vertices: np.ndarray) -> np.ndarray:
    """(B, P) distances of points (B, P, n) to the hulls of vertices (B, K, n), through their boundaries.

    Per hull, in coordinates centred and scaled as by :func:`_normalise`: the affine hull from an SVD
    of the centred vertices (a direction with a singular value at most :data:`_DEGENERATE` is dropped,
    which moves no vertex by more than about that); the squared distance is the one within the affine
    hull plus the squared residual across it (Pythagoras).  Within it the hull is a point (r = 0), an
    interval (r = 1), a polygon (r = 2) or a polyhedron (r = 3); hulls of higher dimension, and those
    whose boundary fails its check, are left to enumeration or Wolfe's algorithm.
    """
    b, p, n = points.shape
    k = vertices.shape[1]
    out = np.empty((b, p))
    # blocks of hulls, and of points if there are very many (each block computes its boundaries)
    width = min(p, max(1, _BLOCK // (n + 1) - k))
    per_block = max(1, _BLOCK // ((n + 1) * (width + k)))
    for start in range(0, b, per_block):
        for first in range(0, p, width):
            out[start:start + per_block, first:first + width] = _facets_block(
                points[start:start + per_block, first:first + width], vertices[start:start + per_block])
    return out


def _classic(method: str, points: np.ndarray, vertices: np.ndarray) -> np.ndarray:
    """(B, P) distances, in the units of the (normalised) input, by ``"enumerate"`` or ``"wolfe"``."""
    b, p, n = points.shape
    if method == "wolfe":
        out = np.empty((b, p))
        for h in range(b):
            for i in range(p):
                corral, weights = _wolfe(vertices[h] - points[h, i])
                out[h, i] = np.linalg.norm(weights @ (vertices[h, corral] - points[h, i]))
        return out
    out = np.empty((b, p))
    # Temporaries are (hulls, points, n): block both axes so that each stays below _BLOCK elements.
    points_per_block = max(1, min(p, _BLOCK // max(n, 1)))
    hulls_per_block = max(1, _BLOCK // (points_per_block * max(n, 1)))
    for start in range(0, b, hulls_per_block):
        stop = min(b, start + hulls_per_block)
        for first in range(0, p, points_per_block):
            last = min(p, first + points_per_block)
            squared = _enumerate(points[start:stop, first:last], vertices[start:stop])
            out[start:stop, first:last] = np.sqrt(squared)
    return out


def _distances(points: np.ndarray, vertices: np.ndarray, method: str) -> np.ndarray:
    """(B, P) distances of points (B, P, n) to the hulls of vertices (B, K, n)."""
    k, n = vertices.shape[1:]
    chosen = _method(method, k, n, points.shape[1])
    if chosen == "facets":
        return _facets(points, vertices)
    scaled_p, scaled_v, radius = _normalise(points, vertices)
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
