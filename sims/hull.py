r"""Euclidean distance from points to the convex hull of a finite set of vertices.

The distance of ``p`` to ``conv{v_1, …, v_K}`` is the value of the small quadratic program

.. math:: \min_{\lambda}\ \Bigl\|p - \sum_i \lambda_i v_i\Bigr\|_2
          \quad\text{s.t.}\quad \lambda \ge 0,\ \textstyle\sum_i \lambda_i = 1 .

No solver library is used (the toolbox calls a solver from one module of ``lmi_design`` only); two
exact finite methods are implemented here.

``"wolfe"``
    Wolfe's minimum-norm-point algorithm (P. Wolfe, *Finding the nearest point in a polytope*,
    Math. Programming 11, 1976) on the translated vertices ``v_i − p``: an active-set method that
    keeps an affinely independent corral and terminates after finitely many steps with the exact
    active face.  One point at a time; works for any ``K`` and ``n``.
``"enumerate"``
    Vectorised over many points (and many hulls): by Carathéodory the nearest point is the
    orthogonal projection of ``p`` onto the affine hull of some affinely independent subset ``S`` of
    at most ``n + 1`` vertices, with nonnegative barycentric coordinates.  Every subset's projection
    whose coordinates are ``≥ 0`` is a point of the hull, so the smallest such distance is the exact
    distance.  The projections of all points onto one subset share one orthonormal basis of its
    affine hull, so the cost is ``Σ_{s ≤ n+1} C(K, s)`` batched projections: fast for few vertices
    (zhou2025: 3 leaders in the plane, 7 subsets), hopeless for many.

``"auto"`` (the default) enumerates when there are at most :data:`ENUMERATION_LIMIT` subsets and
runs Wolfe's algorithm point by point otherwise.

Both work on coordinates centred at the vertices' mean and scaled by their radius ``R``, so the
result is invariant to translation and scale and the tolerances below are relative.  Both are
backward stable whatever the shape of the hull (thin, nearly collinear, clustered or repeated
vertices): projections go through orthonormal bases (Gram–Schmidt with reorthogonalisation for the
batched faces, an SVD for Wolfe's corral), never through Gram inverses, which square the
conditioning of a thin face; and Wolfe's optimality test is relative to the current distance, not
to ``R``.  The error is then a small multiple of the rounding unit times ``R`` plus the distance
(about ``1e-14`` of that in practice), plus the rounding of the input coordinates themselves, which
centring exposes when they are large compared with ``R``.  A face whose vertices become affinely
dependent if moved by less than ``1e-14·R`` is treated as degenerate and dropped; such a face lies
within about that distance of its proper faces, so this costs at most a small multiple of that.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
from numpy.typing import ArrayLike

from stability.errors import DimensionError, SpecError

__all__ = ["ENUMERATION_LIMIT", "hull_distance", "hull_distances", "nearest_hull_point"]

#: ``"auto"`` enumerates faces when ``Σ_{s ≤ n+1} C(K, s)`` is at most this.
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

_METHODS = ("auto", "enumerate", "wolfe")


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


def _method(method: str, k: int, n: int) -> str:
    if method not in _METHODS:
        raise SpecError("method", f"expected one of {list(_METHODS)}, got {method!r}")
    if method == "auto":
        return "enumerate" if _subset_count(k, n) <= ENUMERATION_LIMIT else "wolfe"
    return method


def _normalise(points: np.ndarray, vertices: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Centre at the vertices' mean and scale by their radius, per hull (leading axis).

    Nothing is squared before scaling (squares under- or overflow beyond 1e±154).  The scale is at
    least 1e-100 of the farthest point's offset, so that no squared scaled offset overflows: a hull
    that much smaller than a point's offset is one point to rounding, for that point.
    """
    centre = vertices.mean(axis=-2, keepdims=True)
    offsets, shifted = points - centre, vertices - centre
    reach = np.maximum(offsets.max(axis=(-2, -1)), -offsets.min(axis=(-2, -1)))
    spread = np.abs(shifted).max(axis=(-2, -1))
    unit = np.where(spread > 0, spread, 1.0)[..., None, None]
    radius = np.sqrt(((shifted / unit) ** 2).sum(axis=-1).max(axis=-1)) * unit[..., 0, 0]
    radius = np.maximum(radius, 1e-100 * reach)
    radius = np.where(radius > 0, radius, 1.0)[..., None, None]  # points at the one vertex: any scale
    return offsets / radius, shifted / radius, radius[..., 0, 0]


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


def _distances(points: np.ndarray, vertices: np.ndarray, method: str) -> np.ndarray:
    """(B, P) distances for normalised-or-not points (B, P, n) and vertices (B, K, n)."""
    scaled_p, scaled_v, radius = _normalise(points, vertices)
    b, p, n = points.shape
    k = vertices.shape[1]
    if _method(method, k, n) == "wolfe":
        out = np.empty((b, p))
        for h in range(b):
            for i in range(p):
                corral, weights = _wolfe(scaled_v[h] - scaled_p[h, i])
                out[h, i] = np.linalg.norm(weights @ (scaled_v[h, corral] - scaled_p[h, i]))
        return out * radius[:, None]
    out = np.empty((b, p))
    # Temporaries are (hulls, points, n): block both axes so that each stays below _BLOCK elements.
    points_per_block = max(1, min(p, _BLOCK // n))
    hulls_per_block = max(1, _BLOCK // (points_per_block * n))
    for start in range(0, b, hulls_per_block):
        stop = min(b, start + hulls_per_block)
        for first in range(0, p, points_per_block):
            last = min(p, first + points_per_block)
            squared = _enumerate(scaled_p[start:stop, first:last], scaled_v[start:stop])
            out[start:stop, first:last] = np.sqrt(squared)
    return out * radius[:, None]


def hull_distance(points: ArrayLike, hull_vertices: ArrayLike, *, method: str = "auto") -> np.ndarray:
    """Euclidean distance of each point to the convex hull of ``hull_vertices``.

    Parameters
    ----------
    points : array_like, shape (P, n)
    hull_vertices : array_like, shape (K, n)
        Any finite set (interior points, repeats and affinely dependent sets are fine).
    method : {"auto", "enumerate", "wolfe"}
        See the module.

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
    method : {"auto", "enumerate", "wolfe"}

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
