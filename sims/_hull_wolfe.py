"""Wolfe's minimum-norm-point algorithm: the point of a convex hull nearest to a point, one at a time.

P. Wolfe, *Finding the nearest point in a polytope*, Math. Programming 11, 1976, on the translated
vertices ``v_i − p`` (the ``"wolfe"`` method of :mod:`sims.hull`): an active-set method that keeps an
affinely independent corral and terminates after finitely many steps with the exact active face.
One point at a time; works for any ``K`` and ``n``; :func:`sims.hull.nearest_hull_point` uses it,
for the weights.

The affine minimiser of the corral goes through an SVD of its differences, never through a Gram
inverse, which squares the conditioning of a thin face.  Wolfe's optimality test is relative to the
current distance, not to the hull's radius ``R``, yet on thin hulls the algorithm can still stop
early: a known case (a hull 4.5e-10 thin in space) is off by up to 5.7e-11, depending on the
machine's rounding (``test_thin_polyhedron_found_against_wolfe``).  :mod:`sims.hull`'s ``"auto"`` uses it only where
``"facets"`` does not apply and there are too many subsets to enumerate.
"""

from __future__ import annotations

import math

import numpy as np

from sims._hull_scale import DEGENERATE

__all__: list[str] = []

# Wolfe's stopping rule ‖x‖² − min_i ⟨x, q_i⟩ ≤ _WOLFE_TOL · ‖x‖ · max_i ‖q_i‖: the rounding level of
# the dots when x is orthogonal to its face to rounding (see _affine_minimiser).
_WOLFE_TOL = 1e-14


def _affine_minimiser(corral: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
    """The point ``x`` of least norm in the affine hull of the rows, and its weights α (Σα = 1, any sign).

    ``None`` when the rows are affinely dependent to rounding (the differences from the first row
    have a singular value below :data:`DEGENERATE`).  A full SVD of those differences gives ``x``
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
    if singular.shape[0] < r or singular[-1] <= DEGENERATE:  # (more than n + 1 rows: dependent)
        return None
    coords = left.T @ base
    beta = -(right.T @ (coords[:r] / singular))  # base + β @ differences = x
    x = left[:, r:] @ coords[r:]  # zero if the corral spans the space
    return np.concatenate(([1.0 - beta.sum()], beta)), x


def wolfe(q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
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
