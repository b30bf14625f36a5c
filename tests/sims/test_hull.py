"""Tests of sims.hull: distances to a convex hull against independent references.

References: closed-form answers (interval, square, triangle, segment); the projection's optimality
condition ⟨p − q, v_i − q⟩ ≤ 0 for every vertex (q is then *the* nearest point of the hull);
SciPy's SLSQP on the simplex QP and dense sampling of the simplex (tests only); exact rational
arithmetic on nearly degenerate hulls; and the two methods of the module against each other.
"""

from __future__ import annotations

import itertools
import math
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import minimize

from sims.hull import ENUMERATION_LIMIT, hull_distance, hull_distances, nearest_hull_point
from stability.errors import DimensionError, SpecError

METHODS = ("enumerate", "wolfe")
SQUARE = np.array([[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]])


def slsqp_distance(point: np.ndarray, vertices: np.ndarray) -> float:
    """Independent reference: min ‖p − Vᵀλ‖² over the simplex with a general-purpose NLP solver."""
    scale = max(1e-300, float(np.abs(vertices).max()), float(np.abs(point).max()))
    if scale != 1.0:  # SLSQP's tolerances are absolute: solve the scaled problem
        return scale * slsqp_distance(point / scale, vertices / scale)
    k = vertices.shape[0]
    result = minimize(lambda lam: float(np.sum((lam @ vertices - point) ** 2)), np.full(k, 1.0 / k),
                      jac=lambda lam: 2.0 * vertices @ (lam @ vertices - point), method="SLSQP",
                      bounds=[(0.0, 1.0)] * k, constraints=[{"type": "eq", "fun": lambda lam: lam.sum() - 1.0}],
                      options={"ftol": 1e-16, "maxiter": 1000})
    lam = np.clip(result.x, 0.0, None)
    return float(np.linalg.norm(lam / lam.sum() @ vertices - point))


def exact_distance(point: np.ndarray, vertices: np.ndarray) -> float:
    """Independent reference: face enumeration in exact rational arithmetic (floats are rationals).

    Every affinely independent subset's projection with barycentric coordinates ≥ 0 is a point of
    the hull and the nearest point is one of them (Carathéodory); with Fractions there is no
    conditioning, so thin faces are as exact as fat ones.  Only the final square root rounds.
    """
    p = [Fraction(float(c)) for c in point]
    vs = [[Fraction(float(c)) for c in v] for v in vertices]
    best = min(sum((a - b) ** 2 for a, b in zip(v, p)) for v in vs)
    for size in range(2, min(len(vs), len(p) + 1) + 1):
        for subset in itertools.combinations(vs, size):
            base = subset[0]
            directions = [[a - b for a, b in zip(v, base)] for v in subset[1:]]
            offset = [a - b for a, b in zip(p, base)]
            r = len(directions)
            # the normal equations [G | D·offset], reduced by Gauss–Jordan elimination
            rows = [[sum(x * y for x, y in zip(d, e)) for e in directions] + [sum(x * y for x, y in zip(d, offset))]
                    for d in directions]
            for c in range(r):
                pivot = next((i for i in range(c, r) if rows[i][c] != 0), None)
                if pivot is None:
                    break  # affinely dependent: covered by its subsets
                rows[c], rows[pivot] = rows[pivot], rows[c]
                for i in range(r):
                    if i != c and rows[i][c] != 0:
                        factor = rows[i][c] / rows[c][c]
                        rows[i] = [x - factor * y for x, y in zip(rows[i], rows[c])]
            else:
                mu = [rows[i][r] / rows[i][i] for i in range(r)]
                if min(mu) >= 0 and sum(mu) <= 1:
                    residual = [o - sum(m * d[c] for m, d in zip(mu, directions)) for c, o in enumerate(offset)]
                    best = min(best, sum(x * x for x in residual))
    return math.sqrt(best)


def rotation(angle: float) -> np.ndarray:
    return np.array([[math.cos(angle), -math.sin(angle)], [math.sin(angle), math.cos(angle)]])


# --- known answers ------------------------------------------------------------------------------------

@pytest.mark.parametrize("method", METHODS)
def test_interval(method):
    points = np.array([[-1.0], [0.0], [0.7], [2.0], [5.5]])
    np.testing.assert_allclose(hull_distance(points, [[2.0], [0.0], [1.0]], method=method),
                               [1.0, 0.0, 0.0, 0.0, 3.5], atol=1e-15)


@pytest.mark.parametrize("method", METHODS)
def test_square_and_triangle(method):
    points = np.array([[1.0, 1.0], [3.0, 1.0], [-1.0, -1.0], [1.0, 5.0], [2.0, 2.0], [0.5, 0.0]])
    expected = [0.0, 1.0, math.sqrt(2.0), 3.0, 0.0, 0.0]
    np.testing.assert_allclose(hull_distance(points, SQUARE, method=method), expected, atol=1e-14)
    triangle = np.array([[0.0, 0.0], [4.0, 0.0], [0.0, 4.0]])
    # (3, 3) projects onto the hypotenuse x + y = 4 at (2, 2); (5, −1) is nearest to the vertex (4, 0)
    np.testing.assert_allclose(hull_distance([[3.0, 3.0], [5.0, -1.0], [1.0, 1.0]], triangle, method=method),
                               [math.sqrt(2.0), math.sqrt(2.0), 0.0], atol=1e-14)


@pytest.mark.parametrize("method", METHODS)
def test_one_vertex_and_repeated_and_collinear(method):
    np.testing.assert_allclose(hull_distance([[3.0, 4.0]], [[0.0, 0.0]], method=method), [5.0])
    repeated = np.array([[1.0, 1.0], [1.0, 1.0], [1.0, 1.0]])
    np.testing.assert_allclose(hull_distance([[1.0, 2.0], [1.0, 1.0]], repeated, method=method), [1.0, 0.0])
    collinear = np.array([[0.0, 0.0], [1.0, 1.0], [3.0, 3.0], [2.0, 2.0]])  # a segment in the plane
    np.testing.assert_allclose(hull_distance([[2.0, 0.0], [4.0, 4.0], [1.5, 1.5]], collinear, method=method),
                               [math.sqrt(2.0), math.sqrt(2.0), 0.0], atol=1e-14)
    # a triangle in 3-D: the distance of a point above it is its height
    flat = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    np.testing.assert_allclose(hull_distance([[0.2, 0.2, 3.0], [0.2, 0.2, 0.0]], flat, method=method), [3.0, 0.0],
                               atol=1e-14)


@pytest.mark.parametrize("method", METHODS)
def test_vertices_are_at_distance_zero(method):
    rng = np.random.default_rng(1)
    for n, k in ((1, 3), (2, 5), (3, 4), (4, 6)):
        vertices = rng.standard_normal((k, n)) * 10.0
        assert np.all(hull_distance(vertices, vertices, method=method) == 0.0)


@pytest.mark.parametrize("method", METHODS)
def test_convex_combinations_are_inside(method):
    rng = np.random.default_rng(2)
    for n, k in ((2, 3), (2, 6), (3, 5), (4, 5)):
        vertices = rng.standard_normal((k, n))
        points = rng.dirichlet(np.ones(k), size=40) @ vertices
        assert np.max(hull_distance(points, vertices, method=method)) <= 1e-13


# --- against independent references ---------------------------------------------------------------

@pytest.mark.parametrize("seed", range(6))
def test_nearest_point_satisfies_the_projection_condition(seed):
    """q ∈ hull and ⟨p − q, v − q⟩ ≤ 0 for all vertices v: q is the projection (exact certificate)."""
    rng = np.random.default_rng(seed)
    n, k = int(rng.integers(2, 5)), int(rng.integers(3, 9))
    vertices = rng.standard_normal((k, n))
    for point in 3.0 * rng.standard_normal((10, n)):
        q, weights = nearest_hull_point(point, vertices)
        assert np.all(weights >= 0) and weights.sum() == pytest.approx(1.0, abs=1e-14)
        np.testing.assert_allclose(weights @ vertices, q, atol=1e-14)
        assert np.count_nonzero(weights) <= n + 1
        assert np.max((vertices - q) @ (point - q)) <= 1e-12
        assert np.linalg.norm(point - q) == pytest.approx(hull_distance([point], vertices)[0], abs=1e-12)


@pytest.mark.parametrize("seed", range(5))
def test_against_slsqp_and_between_methods(seed):
    rng = np.random.default_rng(10 + seed)
    for _ in range(8):
        n, k = int(rng.integers(1, 5)), int(rng.integers(1, 7))
        scale = 10.0 ** rng.uniform(-3, 3)
        vertices = scale * rng.standard_normal((k, n))
        points = 1.5 * scale * rng.standard_normal((6, n))
        enumerated = hull_distance(points, vertices, method="enumerate")
        wolfe = hull_distance(points, vertices, method="wolfe")
        np.testing.assert_allclose(enumerated, wolfe, rtol=0, atol=1e-12 * scale)
        for point, value in zip(points, enumerated):
            # SLSQP's point is feasible, so it is an upper bound; it is also accurate to ~1e-7 here
            reference = slsqp_distance(point, vertices)
            assert value <= reference + 1e-12 * scale
            assert value == pytest.approx(reference, abs=1e-6 * scale)


def test_against_dense_sampling_of_the_simplex():
    rng = np.random.default_rng(3)
    vertices = rng.standard_normal((4, 3))
    samples = rng.dirichlet(np.ones(4), size=200_000) @ vertices  # points of the hull
    samples = np.vstack([samples, vertices])
    for point in 2.0 * rng.standard_normal((5, 3)):
        brute = np.sqrt(np.min(np.sum((samples - point) ** 2, axis=1)))
        value = hull_distance([point], vertices)[0]
        assert value <= brute + 1e-14
        assert brute - value <= 2e-2  # sampling resolution


def test_many_vertices_use_wolfe_and_agree():
    rng = np.random.default_rng(4)
    vertices = rng.standard_normal((30, 3))  # Σ C(30, s≤4) = 31 930 subsets > ENUMERATION_LIMIT
    assert sum(math.comb(30, s) for s in range(1, 5)) > ENUMERATION_LIMIT
    points = 3.0 * rng.standard_normal((6, 3))
    auto = hull_distance(points, vertices)
    np.testing.assert_allclose(auto, hull_distance(points, vertices, method="wolfe"), atol=0)
    for point, value in zip(points, auto):  # the projection condition certifies the value
        q, weights = nearest_hull_point(point, vertices)
        assert np.all(weights >= 0) and np.max((vertices - q) @ (point - q)) <= 1e-12
        assert value == pytest.approx(np.linalg.norm(point - q), abs=1e-13)


def test_batch_over_times_equals_one_at_a_time():
    rng = np.random.default_rng(5)
    followers = rng.standard_normal((7, 5, 2)) * 3.0
    leaders = rng.standard_normal((7, 3, 2))
    batch = hull_distances(followers, leaders)
    assert batch.shape == (7, 5)
    for t in range(7):
        np.testing.assert_allclose(batch[t], hull_distance(followers[t], leaders[t], method="wolfe"), atol=1e-13)
    np.testing.assert_allclose(hull_distances(followers, leaders, method="wolfe"), batch, atol=1e-13)


# --- nearly degenerate hulls (issue 3) -----------------------------------------------------------------

# hypothesis found it: a segment of length 62 with an extra vertex 6.78e-6 from one end.  Wolfe's old
# absolute stopping rule accepted ‖x‖ up to √1e-14 of the hull's size and returned 3.39e-6 (half the
# short edge) for the midpoint of the short edge.
ISSUE_3 = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 6.78e-6], [0.0, 0.0, 62.0]])


def segment_distance(point: np.ndarray, top: float) -> float:
    """Closed form: distance to the segment from the origin to (0, 0, top)."""
    return math.hypot(point[0], point[1], point[2] - min(max(point[2], 0.0), top))


@pytest.mark.parametrize("method", METHODS)
def test_nearly_collinear_hull_of_issue_3(method):
    weights = np.array([[0.3, 0.3, 0.4], [0.5, 0.5, 0.0], [1 / 3, 1 / 3, 1 / 3], [0.9, 0.1, 0.0],
                        [1e-4, 1.0 - 1e-4, 0.0], [0.0, 0.5, 0.5], [0.0, 0.0, 1.0]])
    inside = weights @ ISSUE_3
    assert np.max(hull_distance(inside, ISSUE_3, method=method)) <= 1e-14 * 62.0
    outside = np.array([[1.0, 0.0, 30.0], [0.0, 0.0, -1.0], [0.0, 0.0, 63.0], [2e-6, 0.0, 3.39e-6],
                        [3e-7, 4e-7, 1e-6], [0.0, 1e-9, 3.39e-6], [-5.0, 12.0, 70.0]])
    expected = [segment_distance(p, 62.0) for p in outside]
    assert expected[0] == 1.0
    np.testing.assert_allclose(hull_distance(outside, ISSUE_3, method=method), expected, rtol=1e-15,
                               atol=1e-14 * 62.0)
    points = np.vstack([inside, outside])
    np.testing.assert_allclose(hull_distance(points, ISSUE_3, method=method),
                               [exact_distance(p, ISSUE_3) for p in points], rtol=1e-15, atol=1e-14 * 62.0)


def test_nearly_collinear_hull_of_issue_3_methods_agree_and_certify():
    points = np.vstack([np.random.default_rng(7).dirichlet(np.ones(3), size=30) @ ISSUE_3,
                        [[1.0, 0.0, 30.0], [2e-6, 0.0, 3.39e-6], [0.0, 0.0, -1.0]]])
    np.testing.assert_allclose(hull_distance(points, ISSUE_3, method="wolfe"),
                               hull_distance(points, ISSUE_3, method="enumerate"), rtol=0, atol=1e-14 * 62.0)
    for point in points:
        q, weights = nearest_hull_point(point, ISSUE_3)
        assert np.all(weights >= 0) and weights.sum() == pytest.approx(1.0, abs=1e-15)
        assert np.max((ISSUE_3 - q) @ (point - q)) <= 1e-12


def thin_hulls():
    """Hulls on which the old code was wrong, with the kinds of points it got wrong."""
    # a triangle of base 62 and height h: both methods returned up to about h for interior points (Wolfe's
    # x had rounding noise ε·62 along the base, swamping ⟨x, q_apex⟩; the Gram condition is (62/h)²)
    for height in (1e-6, 1e-9, 1e-12):
        yield f"triangle height {height:g}", np.array([[0.0, 0.0], [62.0, 0.0], [31.0, height]])
    # a rotated needle: the angle at its tip is ~width/60, so the old Gram inverse (condition
    # (60/width)²) gave garbage barycentric coordinates that could pass as feasible
    for width in (1e-6, 1e-8):
        yield f"needle width {width:g}", np.array([[60.0, 0.0], [0.0, 0.0], [0.0, width]]) @ rotation(0.8).T
    # a cluster of 1e-8 and one far vertex, in space; and a tetrahedron 1e-9 thin
    cluster = 1e-8 * np.random.default_rng(8).standard_normal((4, 3)) + [0.1, -0.2, 0.3]
    yield "cluster and far vertex", np.vstack([[40.0, 25.0, -10.0], cluster])
    yield "flat tetrahedron", np.array([[0.0, 0.0, 0.0], [5.0, 0.0, 0.0], [0.0, 5.0, 0.0], [1.0, 1.0, 1e-9]])


@pytest.mark.parametrize(("name", "vertices"), list(thin_hulls()), ids=[name for name, _ in thin_hulls()])
def test_thin_hulls_against_exact_arithmetic(name, vertices):
    rng = np.random.default_rng(9)
    k, n = vertices.shape
    spread = np.ptp(vertices, axis=0).max()
    inside = rng.dirichlet(np.full(k, 0.5), size=12) @ vertices
    # outside: near the hull (on the scale of its thin dimension and above) and far from it
    offsets = rng.standard_normal((12, n)) * (10.0 ** rng.uniform(-10, 0, 12) * spread)[:, None]
    points = np.vstack([inside, inside + offsets])
    exact = np.array([exact_distance(p, vertices) for p in points])
    scale = float(np.abs(points).max())
    for method in METHODS:
        np.testing.assert_allclose(hull_distance(points, vertices, method=method), exact, rtol=0,
                                   atol=1e-13 * scale, err_msg=method)


@pytest.mark.parametrize("angle", [0.1, 0.6, 1.1])
@pytest.mark.parametrize("method", METHODS)
def test_points_beside_a_needle_are_not_inside_it(method, angle):
    # the old enumeration returned 0 for most of these: the Gram condition of the needle is ~1e21
    needle = np.array([[60.0, 0.0], [0.0, 0.0], [0.0, 1e-9]]) @ rotation(angle).T
    points = np.column_stack([np.linspace(1.0, 59.0, 30), np.full(30, -1e-4)]) @ rotation(angle).T
    exact = [exact_distance(p, needle) for p in points]
    np.testing.assert_allclose(exact, 1e-4, rtol=1e-9)  # the rotation rounds, by ~ε·60
    np.testing.assert_allclose(hull_distance(points, needle, method=method), exact, rtol=0, atol=1e-13 * 60.0)


@pytest.mark.parametrize("method", METHODS)
@pytest.mark.parametrize(
    ("vertices", "point", "expected"),
    [
        ([[0.0], [4.755360108751072e-160]], [1.0], 1.0),  # hypothesis: a hull 1e-160 small was inf (overflow)
        ([[0.0, 0.0], [0.0, 7.339178265278859e-155]], [0.0, 1.0], 1.0),
        ([[0.0], [1e200]], [3e200], 2e200),  # the radius overflowed: nan
        ([[0.0]], [1e200], 1e200),
        ([[0.0]], [1e-200], 1e-200),  # underflowed to 0
        ([[0.0, 0.0], [1e-170, 0.0], [0.0, 1e-170]], [1e-171, -3e-171], 3e-171),
    ],
)
def test_extreme_scales(method, vertices, point, expected):
    assert hull_distance([point], vertices, method=method)[0] == pytest.approx(expected, rel=1e-14)


def test_translation_and_scale_invariance():
    rng = np.random.default_rng(6)
    vertices, points = rng.standard_normal((4, 2)), 2.0 * rng.standard_normal((10, 2))
    base = hull_distance(points, vertices)
    shifted = hull_distance(1e3 * points + 5e4, 1e3 * vertices + 5e4)
    np.testing.assert_allclose(shifted, 1e3 * base, rtol=1e-9, atol=1e-6)


# --- properties -------------------------------------------------------------------------------------

coordinates = st.floats(-100.0, 100.0, allow_nan=False, allow_infinity=False)


@settings(max_examples=60, deadline=None)
@given(data=st.data(), n=st.integers(1, 3), k=st.integers(1, 5))
def test_properties(data, n, k):
    vertices = np.array(data.draw(st.lists(st.lists(coordinates, min_size=n, max_size=n), min_size=k, max_size=k)))
    point = np.array(data.draw(st.lists(coordinates, min_size=n, max_size=n)))
    weights = np.array(data.draw(st.lists(st.floats(0.0, 1.0), min_size=k, max_size=k)))
    scale = max(1.0, float(np.abs(vertices).max()), float(np.abs(point).max()))
    for method in METHODS:
        distance = hull_distance([point], vertices, method=method)[0]
        # no farther than the nearest vertex, never negative
        assert 0.0 <= distance <= np.min(np.linalg.norm(vertices - point, axis=1)) + 1e-12 * scale
        if weights.sum() > 1e-3:
            inside = (weights / weights.sum()) @ vertices
            assert hull_distance([inside], vertices, method=method)[0] <= 1e-9 * scale


# --- validation -------------------------------------------------------------------------------------

@pytest.mark.parametrize(
    ("call", "error", "field"),
    [
        (lambda: hull_distance([1.0, 2.0], SQUARE), DimensionError, "points"),
        (lambda: hull_distance([[1.0, 2.0]], [[1.0, 2.0, 3.0]]), DimensionError, "hull_vertices"),
        (lambda: hull_distance([[1.0, 2.0]], np.zeros((0, 2))), DimensionError, "hull_vertices"),
        (lambda: hull_distance([[math.nan, 2.0]], SQUARE), SpecError, "points"),
        (lambda: hull_distance([[1.0, 2.0]], [[math.inf, 0.0]]), SpecError, "hull_vertices"),
        (lambda: hull_distance([[1.0, 2.0]], SQUARE, method="qp"), SpecError, "method"),
        (lambda: hull_distances(np.zeros((3, 2, 2)), np.zeros((4, 2, 2))), DimensionError, "x_leaders"),
        (lambda: hull_distances(np.zeros((3, 2)), np.zeros((3, 2, 2))), DimensionError, "x_followers"),
        (lambda: nearest_hull_point([1.0], SQUARE), DimensionError, "hull_vertices"),
    ],
)
def test_bad_inputs_name_the_field(call, error, field):
    with pytest.raises(error) as info:
        call()
    assert info.value.field == field
