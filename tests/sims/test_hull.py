"""Tests of sims.hull: distances to a convex hull against independent references.

References: closed-form answers (interval, square, triangle, segment); the projection's optimality
condition ⟨p − q, v_i − q⟩ ≤ 0 for every vertex (q is then *the* nearest point of the hull);
SciPy's SLSQP on the simplex QP and dense sampling of the simplex (tests only); exact rational
arithmetic on nearly degenerate hulls (face enumeration in general, the exact planar hull in the
plane); and the three methods of the module against each other.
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

import sims._hull_facets
import sims.hull
from sims.hull import ENUMERATION_LIMIT, hull_distance, hull_distances, nearest_hull_point
from stability.errors import DimensionError, SpecError

METHODS = ("enumerate", "facets", "wolfe")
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


def exact_planar_distance(point: np.ndarray, vertices: np.ndarray) -> float:
    """Independent reference in the plane, for many vertices: the exact hull, then the exact distance.

    Andrew's monotone chain with exact (rational) orientation signs gives the hull's vertices; the
    point is inside if it is on the left of (or on) every edge, else the distance is the least
    distance to an edge.  Only the final square root rounds.
    """
    p = tuple(Fraction(float(c)) for c in point)
    vs = sorted({tuple(Fraction(float(c)) for c in v) for v in vertices})

    def turn(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    def squared_to_segment(a, b):
        e, w = (b[0] - a[0], b[1] - a[1]), (p[0] - a[0], p[1] - a[1])
        t = min(max((w[0] * e[0] + w[1] * e[1]) / (e[0] * e[0] + e[1] * e[1]), Fraction(0)), Fraction(1))
        return (w[0] - t * e[0]) ** 2 + (w[1] - t * e[1]) ** 2

    if len(vs) == 1:
        return math.sqrt((p[0] - vs[0][0]) ** 2 + (p[1] - vs[0][1]) ** 2)
    chains = []
    for sequence in (vs, vs[::-1]):
        chain = []
        for v in sequence:
            while len(chain) >= 2 and turn(chain[-2], chain[-1], v) <= 0:
                chain.pop()
            chain.append(v)
        chains.append(chain[:-1])
    hull = chains[0] + chains[1]
    edges = list(zip(hull, hull[1:] + hull[:1]))
    if len(hull) >= 3 and all(turn(a, b, p) >= 0 for a, b in edges):
        return 0.0
    return math.sqrt(min(squared_to_segment(a, b) for a, b in edges))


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
    for n, k in ((1, 3), (2, 5), (3, 4), (4, 6), (2, 12), (3, 9)):
        vertices = rng.standard_normal((k, n)) * 10.0
        distances = hull_distance(vertices, vertices, method=method)
        if method == "facets":  # distances to edges through matrix products: zero to rounding
            radius = np.linalg.norm(vertices - vertices.mean(axis=0), axis=1).max()
            assert np.all(distances <= 1e-15 * radius)
        else:
            assert np.all(distances == 0.0)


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


def test_many_vertices_use_facets_and_agree():
    rng = np.random.default_rng(4)
    vertices = rng.standard_normal((30, 3))  # Σ C(30, s≤4) = 31 930 subsets > ENUMERATION_LIMIT
    assert sum(math.comb(30, s) for s in range(1, 5)) > ENUMERATION_LIMIT
    points = 3.0 * rng.standard_normal((6, 3))
    auto = hull_distance(points, vertices)
    np.testing.assert_array_equal(auto, hull_distance(points, vertices, method="facets"))
    np.testing.assert_allclose(auto, hull_distance(points, vertices, method="wolfe"), rtol=0, atol=1e-13)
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


# --- the facets method: hulls through their boundaries ---------------------------------------------

KINDS = ("random", "collinear", "coincident", "repeated", "thin", "flat", "lattice", "needle")


def degenerate_hull(rng: np.random.Generator, n: int, k: int, kind: str, spread: float, offset: float,
                    thinness: float) -> np.ndarray:
    """Vertices of one of the kinds of hull that break boundary methods, rotated and moved."""
    if kind == "collinear":
        vertices = rng.standard_normal((k, 1)) * rng.standard_normal(n)
    elif kind == "coincident":
        vertices = np.repeat(rng.standard_normal((1, n)), k, axis=0)
    elif kind == "repeated":
        vertices = rng.standard_normal((max(1, k // 3), n))[rng.integers(0, max(1, k // 3), k)]
    elif kind in ("thin", "flat", "needle"):
        vertices = rng.standard_normal((k, n))
        vertices[:, -1] *= thinness  # thin: a slab; flat: in a hyperplane; needle: thin in all but one
        if kind == "flat":
            vertices[:, -1] = 0.0
        if kind == "needle":
            vertices[:, 1:] *= thinness
        vertices = vertices @ np.linalg.qr(rng.standard_normal((n, n)))[0]
    elif kind == "lattice":  # many exactly collinear and coplanar vertices, repeats
        vertices = rng.integers(-2, 3, (k, n)).astype(float)
    else:
        vertices = rng.standard_normal((k, n))
    return vertices * spread + offset * rng.standard_normal(n)


def probe_points(rng: np.random.Generator, vertices: np.ndarray) -> np.ndarray:
    """Points inside, on edges and faces, just off them (10⁻¹⁴…1 of the size), far away, and vertices."""
    k, n = vertices.shape
    size = max(float(np.ptp(vertices, axis=0).max()), 1e-300)
    inside = rng.dirichlet(np.full(k, 0.5), size=5) @ vertices
    pairs = rng.integers(0, k, (5, 2))
    t = rng.uniform(0.0, 1.0, (5, 1))
    on_edges = t * vertices[pairs[:, 0]] + (1.0 - t) * vertices[pairs[:, 1]]
    base = np.vstack([inside, on_edges])
    near = base + rng.standard_normal(base.shape) * (10.0 ** rng.uniform(-14, 0, (len(base), 1)) * size)
    far = vertices.mean(axis=0) + 3.0 * size * rng.standard_normal((3, n))
    return np.vstack([base, near, far, vertices[:2]])


@st.composite
def hull_problems(draw, dimensions, max_k):
    n = draw(st.sampled_from(dimensions))
    k = draw(st.integers(1, max_k))
    kind = draw(st.sampled_from(KINDS))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    spread = 10.0 ** draw(st.floats(-3.0, 3.0))
    offset = spread * 10.0 ** draw(st.floats(-2.0, 2.0))
    thinness = 10.0 ** draw(st.floats(-16.0, -4.0))
    vertices = degenerate_hull(rng, n, k, kind, spread, offset, thinness)
    return vertices, probe_points(rng, vertices)


def scale_of(points: np.ndarray, vertices: np.ndarray) -> float:
    return max(float(np.abs(points).max()), float(np.abs(vertices).max()), 1e-300)


@settings(max_examples=60, deadline=None)
@given(problem=hull_problems(dimensions=(2,), max_k=30))
def test_facets_against_the_exact_planar_hull(problem):
    vertices, points = problem
    exact = [exact_planar_distance(p, vertices) for p in points]
    np.testing.assert_allclose(hull_distance(points, vertices, method="facets"), exact, rtol=0,
                               atol=1e-13 * scale_of(points, vertices))


@settings(max_examples=40, deadline=None)
@given(problem=hull_problems(dimensions=(1, 2, 3), max_k=7))
def test_facets_against_exact_arithmetic(problem):
    vertices, points = problem
    exact = [exact_distance(p, vertices) for p in points]
    np.testing.assert_allclose(hull_distance(points, vertices, method="facets"), exact, rtol=0,
                               atol=1e-13 * scale_of(points, vertices))


@settings(max_examples=40, deadline=None)
@given(problem=hull_problems(dimensions=(2, 3), max_k=30))
def test_facets_against_the_other_methods(problem):
    vertices, points = problem
    scale = scale_of(points, vertices)
    facets = hull_distance(points, vertices, method="facets")
    if vertices.shape[0] <= 12:
        np.testing.assert_allclose(facets, hull_distance(points, vertices, method="enumerate"), rtol=0,
                                   atol=1e-13 * scale)
    # Wolfe's algorithm can be off by far more on thin hulls (see the xfail below): where the two
    # differ, exact arithmetic decides, and must side with facets
    wolfe = hull_distance(points, vertices, method="wolfe")
    for point, value, other in zip(points, facets, wolfe):
        if abs(value - other) > 1e-13 * scale:
            assert value == pytest.approx(exact_distance(point, vertices), abs=1e-13 * scale)


# hypothesis found it (facets against Wolfe): a hull 4.5e-10 thin, a point 1.1e-9 from it
THIN_FOR_WOLFE = np.array([
    [0.6438450971956372, 1.7272106038297435, 2.558613453468217],
    [2.2856734641202934, 0.11081869129020017, 1.222617397832564],
    [0.7992213411330306, 1.4946649267339347, 1.2920736900083976],
    [2.141087560624237, 0.37282976489217123, 3.054731605098011],
    [1.894316773113696, 0.47319885517337523, 1.212791260081242],
    [1.3408781749828464, 0.9233653533184778, 0.3063883179665934],
    [0.3949827253351914, 1.9468652094350691, 2.3978941377473277]])
POINT_FOR_WOLFE = np.array([0.7215952131139812, 1.6375461931741586, 2.3073904216796968])


# The exact methods must find it to rounding; Wolfe's algorithm stops early on this hull by an amount
# that depends on the machine's floating-point kernels: 5.7e-11 too far on one machine (KKT residual
# 4e-17), exact on another. What is asserted of it is the documented error (sims.hull), not luck.
@pytest.mark.parametrize(("method", "tolerance"), [("enumerate", 1e-14), ("facets", 1e-14), ("wolfe", 1e-10)])
def test_thin_polyhedron_found_against_wolfe(method, tolerance):
    exact = exact_distance(POINT_FOR_WOLFE, THIN_FOR_WOLFE)
    assert exact == pytest.approx(1.1193991274757334e-09, rel=1e-15)
    assert hull_distance([POINT_FOR_WOLFE], THIN_FOR_WOLFE, method=method)[0] == pytest.approx(exact, abs=tolerance)


def test_exact_planar_reference_agrees_with_face_enumeration():
    rng = np.random.default_rng(20)
    for kind in KINDS:
        vertices = degenerate_hull(rng, 2, 6, kind, 1.0, 0.5, 1e-9)
        points = probe_points(rng, vertices)
        for point in points:
            assert exact_planar_distance(point, vertices) == exact_distance(point, vertices)


def test_facets_large_batch_regression():
    """Many leaders, many followers, a few times: the case auto used to hand to Wolfe point by point."""
    rng = np.random.default_rng(21)
    leaders = 5.0 * rng.standard_normal((5, 20, 2))
    followers = 4.0 * rng.standard_normal((5, 200, 2))
    followers[:, :50] = np.einsum("tmk,tkn->tmn", rng.dirichlet(np.ones(20), size=(5, 50)), leaders)  # inside
    followers[:, 50:60] = leaders[:, :10]  # at leaders
    facets = hull_distances(followers, leaders, method="facets")
    np.testing.assert_array_equal(hull_distances(followers, leaders), facets)  # what auto uses
    np.testing.assert_allclose(facets, hull_distances(followers, leaders, method="wolfe"), rtol=0, atol=1e-12)
    assert np.all(facets[:, :50] == 0.0)
    for t, m in itertools.product(range(5), range(0, 200, 7)):
        assert facets[t, m] == pytest.approx(exact_planar_distance(followers[t, m], leaders[t]), abs=1e-13)


def test_facets_in_3d_against_exact_arithmetic_with_many_vertices():
    rng = np.random.default_rng(22)
    leaders = rng.standard_normal((3, 9, 3))
    leaders[1, :, 2] *= 1e-7  # a thin one
    leaders[2, :, 2] = 0.25  # a flat one: a polygon in space
    followers = 1.5 * rng.standard_normal((3, 5, 3))
    facets = hull_distances(followers, leaders, method="facets")
    for t, m in itertools.product(range(3), range(5)):
        assert facets[t, m] == pytest.approx(exact_distance(followers[t, m], leaders[t]), abs=1e-14)


@pytest.mark.parametrize("rank", [0, 1, 2, 3])
def test_facets_in_affine_subspaces_of_4d(rank):
    """The affine hull is found by an SVD; within it the hull is a point, interval, polygon, polyhedron."""
    rng = np.random.default_rng(23 + rank)
    basis = np.linalg.qr(rng.standard_normal((4, 4)))[0][:rank]
    vertices = rng.standard_normal((7, rank)) @ basis + rng.standard_normal(4)  # rank 0: one point, 7 times
    inside = rng.dirichlet(np.ones(7), size=4) @ vertices
    points = np.vstack([inside, vertices.mean(axis=0) + rng.standard_normal((6, 4))])
    exact = [exact_distance(p, vertices) for p in points]
    np.testing.assert_allclose(hull_distance(points, vertices, method="facets"), exact, rtol=0, atol=1e-13)


@pytest.fixture
def fallbacks(monkeypatch):
    """The calls "facets" makes to enumeration or Wolfe's algorithm: (method, number of hulls)."""
    calls = []
    classic = sims.hull._classic

    def recording(method, points, vertices):
        calls.append((method, points.shape[0]))
        return classic(method, points, vertices)

    monkeypatch.setattr(sims.hull, "_classic", recording)
    return calls


def test_facets_falls_back_in_more_dimensions(fallbacks):
    rng = np.random.default_rng(24)
    vertices, points = rng.standard_normal((6, 4)), 2.0 * rng.standard_normal((5, 4))
    facets = hull_distance(points, vertices, method="facets")
    assert fallbacks == [("enumerate", 1)]
    np.testing.assert_array_equal(facets, hull_distance(points, vertices, method="enumerate"))
    many = rng.standard_normal((5, 30, 4))  # Σ C(30, s≤5) subsets > ENUMERATION_LIMIT: Wolfe
    followers = rng.standard_normal((5, 3, 4))
    fallbacks.clear()
    facets = hull_distances(followers, many, method="facets")
    assert fallbacks == [("wolfe", 5)]
    np.testing.assert_array_equal(facets, hull_distances(followers, many, method="wolfe"))


def test_facets_falls_back_where_qhull_fails(fallbacks, monkeypatch):
    import scipy.spatial

    def failing(*args, **kwargs):
        raise scipy.spatial.QhullError("QH6154 (simulated)")

    monkeypatch.setattr(scipy.spatial, "ConvexHull", failing)
    rng = np.random.default_rng(27)
    leaders, followers = rng.standard_normal((4, 8, 3)), 2.0 * rng.standard_normal((4, 6, 3))
    leaders[2] = np.repeat(leaders[2, :1], 8, axis=0)  # a point: no Qhull
    facets = hull_distances(followers, leaders, method="facets")
    assert fallbacks == [("enumerate", 3)]
    np.testing.assert_allclose(facets, hull_distances(followers, leaders, method="enumerate"), rtol=0, atol=1e-14)


def test_slivers_and_thin_polyhedra_need_no_fallback(fallbacks):
    """Normals from compensated arithmetic and Qhull on whitened coordinates handle both exactly."""
    rng = np.random.default_rng(28)
    # the bottom facet z = 0 is a sliver: its third vertex is 1e-9 off the middle of its long edge
    sliver = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.5, 1e-9, 0.0], [0.5, 0.5, 1.0], [0.5, -0.5, 1.0]])
    points = np.vstack([probe_points(rng, sliver), [[0.5, 0.0, -1e-3], [0.5, 2e-9, 0.0], [0.3, 0.0, -2.0]]])
    np.testing.assert_allclose(hull_distance(points, sliver, method="facets"),
                               [exact_distance(p, sliver) for p in points], rtol=0, atol=1e-15)
    for thinness in (1e-12, 1e-9):
        thin = degenerate_hull(rng, 3, 7, "thin", 1.0, 0.0, thinness)
        points = probe_points(rng, thin)[::2]
        np.testing.assert_allclose(hull_distance(points, thin, method="facets"),
                                   [exact_distance(p, thin) for p in points], rtol=0, atol=1e-14)
    assert fallbacks == []


@pytest.mark.parametrize("n", [2, 3])
def test_facets_blocks_change_only_rounding(monkeypatch, n):
    rng = np.random.default_rng(26)
    leaders, followers = rng.standard_normal((7, 15, n)), 2.0 * rng.standard_normal((7, 40, n))
    leaders[3, :, -1] = 0.0  # a lower-dimensional hull among them
    reference = hull_distances(followers, leaders, method="facets")
    monkeypatch.setattr(sims._hull_facets, "BLOCK", 1 << 7)  # blocks of hulls and of points
    monkeypatch.setattr(sims._hull_facets, "_CACHE", 1 << 6)  # blocks of the boundary evaluation
    # the same but for the rounding of matrix products of other shapes
    np.testing.assert_allclose(hull_distances(followers, leaders, method="facets"), reference, rtol=0, atol=1e-14)


@pytest.mark.parametrize(("k", "n", "m", "method"), [
    (3, 2, 8, "enumerate"), (3, 2, 1000, "facets"), (20, 2, 1, "facets"), (4, 3, 8, "enumerate"),
    (20, 3, 1, "facets"), (6, 4, 5, "enumerate"), (30, 4, 5, "facets"), (2, 1, 1, "enumerate")])
def test_auto_chooses_the_cheaper_method(k, n, m, method):
    assert sims.hull._method("auto", k, n, m) == method
    rng = np.random.default_rng(25)
    vertices, points = rng.standard_normal((k, n)), 2.0 * rng.standard_normal((min(m, 50), n))
    np.testing.assert_array_equal(hull_distance(points, vertices), hull_distance(points, vertices, method=method))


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
