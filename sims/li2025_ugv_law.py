r"""The pieces of li2025's UGV law (§4.2): the repulsive potential (35), the errors (37), the manifold (38), h (41).

Arrays of states and errors are ``(..., N, 2)``: any batch, then the ``N`` UGVs, then the axes
``x, y``. The formulas are the readings of docs/reconstruction/li2025.md §"The UGVs":

* RPF (35): ``J_ij = ρ(R_out² − d²)²/(d² − R_in²)²`` for ``R_in < d ≤ R_out``, 0 beyond, ``∞`` at or
  inside ``R_in`` (:func:`repulsive_potential`, :func:`repulsive_potential_rate`), and the manifold
  gain ``g_i = g0 + Σ_j J_ij`` (:func:`manifold_gain`);
* errors (37): ``e1 = H_g(x − 1x_0 − Δ)``, ``e2 = H_g(ẋ − 1ẋ_0)`` with ``H_g = L_g + B_g``
  (:func:`formation_errors`), so that ``ė1 = e2`` exactly, which (44) uses;
* manifold (38): ``s = K1 tanh(e2) + g_i sig^{μ1}(e1) + g2 h(e1)`` (:func:`sliding_manifold`), with
  ``h`` (41) and its slope ``ν2`` (45) (:func:`h`, :func:`h_slope`);
* ``V_s = ½ Σ_i s_iᵀs_i`` (:func:`sliding_lyapunov`), the ``s``-part of Theorem 3's ``V3``.

The plant (11), the controller (49), the adaptive laws (50)–(51) and the law object are in
:mod:`sims.li2025_ugv`. The public functions check their arguments (errors name them); the
``_``-prefixed kernels do not, so that the law checks once per call instead of once per piece.
"""

from __future__ import annotations

import functools
from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from stability._checks import finite_number
from stability.errors import DimensionError, SpecError
from stability.li2025_problem import UgvGains

__all__ = ["repulsive_potential", "repulsive_potential_rate", "manifold_gain", "h", "h_slope", "formation_errors",
           "sliding_manifold", "sliding_lyapunov"]


# ------------------------------------------------------------------------------------------------ checks
def planar(name: str, value: ArrayLike, n: int | None = None, *, finite: bool = True) -> np.ndarray:
    """A float array ``(..., N, 2)`` (``N = n`` when given; finite unless ``finite=False``); errors name ``name``."""
    try:
        array = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise SpecError(name, f"expected a real array of shape (..., N, 2), got {value!r}") from None
    if array.ndim < 2 or array.shape[-1] != 2 or (n is not None and array.shape[-2] != n):
        want = f"(..., {n if n is not None else 'N'}, 2)"
        raise DimensionError(name, f"expected shape {want} (one row [x, y] per UGV), got {array.shape}")
    if finite and not np.all(np.isfinite(array)):
        raise SpecError(name, "expected finite values, found NaN or inf")
    return array


def _matching(names: Sequence[str], arrays: Sequence[np.ndarray]) -> None:
    for name, array in zip(names[1:], arrays[1:]):
        if array.shape[-2] != arrays[0].shape[-2]:
            raise DimensionError(name, f"expected {arrays[0].shape[-2]} UGVs like {names[0]}, got {array.shape[-2]}")


def _h_parameters(mu2: Any, r0: Any, delta: Any) -> tuple[float, float, float]:
    return (finite_number(mu2, "mu2", low=0.0, high=1.0), finite_number(r0, "r0", low=1.0),
            finite_number(delta, "delta", low=0.0))


def _radii(R_in: Any, R_out: Any, rho: Any) -> tuple[float, float, float]:
    R_in, R_out = finite_number(R_in, "R_in", low=0.0), finite_number(R_out, "R_out", low=0.0)
    if R_in >= R_out:
        raise SpecError("R_in", f"expected R_in < R_out = {R_out:g}, got {R_in:g}")
    return R_in, R_out, finite_number(rho, "rho", low=0.0)


def _gains(gains: Any) -> UgvGains:
    if not isinstance(gains, UgvGains):
        raise SpecError("gains", f"expected a UgvGains, got {type(gains).__name__}")
    return gains


# ------------------------------------------------------------------------------------------------ RPF (35)
@functools.lru_cache(maxsize=8)
def _pair_index(n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The pairs ``i < j`` (two index arrays) and, row ``i``, the pairs holding ``i`` in the order of ``j``."""
    first, second = np.triu_indices(n, 1)
    rows = np.array([[k for k in range(first.size) if i in (first[k], second[k])] for i in range(n)], dtype=int)
    return first, second, rows.reshape(n, n - 1)


def _pairs(x: np.ndarray, v: np.ndarray | None, R_in: float, R_out: float,
           rho: float) -> tuple[np.ndarray, np.ndarray | None]:
    """``J`` and, when ``v`` is given, ``J̇`` (``nan`` where ``J`` is infinite) of the pairs ``i < j``, (..., P).

    ``J`` is symmetric (and so is ``J̇``, bit for bit), so each pair is computed once.
    """
    first, second, _ = _pair_index(x.shape[-2])
    diff = x.take(first, axis=-2) - x.take(second, axis=-2)   # take: a quarter of fancy indexing's cost
    square = diff * diff
    w = square[..., 0] + square[..., 1]                # d²
    inside = w <= R_in * R_in
    gap = w - R_in * R_in
    reach = np.maximum(R_out * R_out - w, 0.0)         # 0 beyond R_out makes J and J̇ vanish there
    # gap = 0 only at R_in, overwritten below: the callers ignore division by zero
    J = rho * reach ** 2 / gap ** 2
    rate = None
    if v is not None:
        # dJ/d(d²) = −2ρ(R_out² − d²)(R_out² − R_in²)/(d² − R_in²)³: zero at R_out, hence J is C¹ there
        slope = -2.0 * rho * (R_out * R_out - R_in * R_in) * reach / gap ** 3
        product = diff * (v.take(first, axis=-2) - v.take(second, axis=-2))
        rate = 2.0 * slope * (product[..., 0] + product[..., 1])
    if inside.any():                                   # rare (a collision): cheaper than np.where every time
        J[inside] = np.inf
        if rate is not None:
            rate[inside] = np.nan
    return J, rate


def _row_sums(pairs: np.ndarray, n: int) -> np.ndarray:
    """Row sums ``Σ_{j≠i}`` (..., n) of the symmetric zero-diagonal matrix with these pairs (..., P), in ``j``'s order.

    For ``n ≤ 3`` (the law's three UGVs) bit for bit the matrix's ``sum(axis=-1)``; numpy's
    reduction order differs beyond, by rounding.
    """
    rows = _pair_index(n)[2]
    if rows.shape[1] == 0:
        return np.zeros(pairs.shape[:-1] + (n,))
    total = pairs.take(rows[:, 0], axis=-1)
    for k in range(1, rows.shape[1]):
        total = total + pairs.take(rows[:, k], axis=-1)
    return total


def _gain(x: np.ndarray, v: np.ndarray, g0: float, R_in: float, R_out: float,
          rho: float) -> tuple[np.ndarray, np.ndarray]:
    """``g_i = g0 + Σ_j J_ij`` and ``ġ_i = Σ_j J̇_ij``, each (..., N), from the pairs (:func:`manifold_gain` unchecked)."""
    J, rate = _pairs(x, v, R_in, R_out, rho)
    n = x.shape[-2]
    return g0 + _row_sums(J, n), _row_sums(rate, n)


def _potential(x: np.ndarray, v: np.ndarray | None, R_in: float, R_out: float,
               rho: float) -> tuple[np.ndarray, np.ndarray | None]:
    """``J`` (..., N, N) and, when ``v`` is given, ``J̇`` (``nan`` where ``J`` is infinite): :func:`_pairs`, as matrices."""
    first, second, _ = _pair_index(x.shape[-2])
    matrices = []
    with np.errstate(divide="ignore", invalid="ignore"):
        values = _pairs(x, v, R_in, R_out, rho)
    for pairs in values:
        if pairs is None:
            matrices.append(None)
            continue
        # no self-repulsion: d_ii = 0 is not a collision, the diagonal is 0
        full = np.zeros(pairs.shape[:-1] + (x.shape[-2], x.shape[-2]))
        full[..., first, second] = full[..., second, first] = pairs
        matrices.append(full)
    return matrices[0], matrices[1]


def repulsive_potential(positions: ArrayLike, R_in: float, R_out: float, rho: float) -> np.ndarray:
    """``J_ij`` of li2025 (35), (..., N, N): zero diagonal, 0 beyond ``R_out``, ``inf`` at or inside ``R_in``.

    Examples
    --------
    >>> J = repulsive_potential([[0.0, 0.0], [4.0, 0.0], [20.0, 0.0]], 3.0, 6.0, 0.001)
    >>> round(float(J[0, 1]), 6), float(J[0, 2]), float(J[1, 1])   # 0.001·20²/7²
    (0.008163, 0.0, 0.0)
    >>> float(repulsive_potential([[0.0, 0.0], [3.0, 0.0]], 3.0, 6.0, 0.001)[0, 1])
    inf
    """
    x = planar("positions", positions)
    return _potential(x, None, *_radii(R_in, R_out, rho))[0]


def repulsive_potential_rate(positions: ArrayLike, velocities: ArrayLike, R_in: float, R_out: float,
                             rho: float) -> np.ndarray:
    """``J̇_ij = dJ_ij/d(d²) · 2(x_i − x_j)·(ẋ_i − ẋ_j)``, (..., N, N) (``nan`` at or inside ``R_in``).

    Examples
    --------
    Two UGVs 4 apart closing at speed 1: ``dJ/d(d²) = −2ρ·20·27/7³``, ``d(d²)/dt = −8``.

    >>> rate = repulsive_potential_rate([[0.0, 0.0], [4.0, 0.0]], [[0.5, 0.0], [-0.5, 0.0]], 3.0, 6.0, 0.001)
    >>> round(float(rate[0, 1]), 6), bool(rate[0, 1] == rate[1, 0])
    (0.02519, True)
    """
    x, v = planar("positions", positions), planar("velocities", velocities)
    _matching(("positions", "velocities"), (x, v))
    return _potential(x, v, *_radii(R_in, R_out, rho))[1]


def manifold_gain(positions: ArrayLike, velocities: ArrayLike, *, g0: float, R_in: float, R_out: float,
                  rho: float) -> tuple[np.ndarray, np.ndarray]:
    """``g_i = g0 + Σ_{j≠i} J_ij`` of (38) and its rate ``ġ_i = Σ_j J̇_ij``, each (..., N).

    Examples
    --------
    >>> g, rate = manifold_gain([[0.0, 0.0], [10.0, 0.0]], [[1.0, 0.0], [0.0, 0.0]], g0=0.01, R_in=3.0,
    ...                         R_out=6.0, rho=0.001)
    >>> g.tolist(), rate.tolist()
    ([0.01, 0.01], [0.0, 0.0])
    """
    x, v = planar("positions", positions), planar("velocities", velocities)
    _matching(("positions", "velocities"), (x, v))
    g0 = finite_number(g0, "g0", low=0.0)
    J, rate = _potential(x, v, *_radii(R_in, R_out, rho))
    return g0 + J.sum(axis=-1), rate.sum(axis=-1)


# ------------------------------------------------------------------------------------------------ h (41), ν2 (45)
def _h_coefficients(mu2: float, r0: float, delta: float) -> tuple[float, float]:
    """``a, b`` of (41): the ones making ``h`` and ``h'`` continuous at ``|e| = δ``."""
    return (r0 - mu2) / (r0 - 1.0) * delta ** (mu2 - 1.0), (mu2 - 1.0) / (r0 - 1.0) * delta ** (mu2 - r0)


def _h(e: np.ndarray, mu2: float, r0: float, delta: float, magnitude: np.ndarray | None = None) -> np.ndarray:
    """``h(e)``; ``magnitude``: ``|e|`` if already at hand (so for every kernel below)."""
    a, b = _h_coefficients(mu2, r0, delta)
    magnitude = np.abs(e) if magnitude is None else magnitude
    # the polynomial branch near 0 replaces sig^{μ2}, whose slope μ2|e|^{μ2−1} is infinite at 0 (ν2 in (49))
    return np.where(magnitude > delta, magnitude ** mu2, a * magnitude + b * magnitude ** r0) * np.sign(e)


def _h_slope(e: np.ndarray, mu2: float, r0: float, delta: float, magnitude: np.ndarray | None = None) -> np.ndarray:
    a, b = _h_coefficients(mu2, r0, delta)
    magnitude = np.abs(e) if magnitude is None else magnitude
    far = np.maximum(magnitude, delta)                 # keeps |e|^{μ2−1} finite where the branch is unused
    return np.where(magnitude > delta, mu2 * far ** (mu2 - 1.0), a + b * r0 * magnitude ** (r0 - 1.0))


def h(e: ArrayLike, mu2: float, r0: float, delta: float) -> np.ndarray:
    """``h(e)`` of li2025 (41), elementwise: ``sig^{μ2}(e)`` beyond ``δ``, ``(a|e| + b|e|^{r0}) sign e`` within.

    Examples
    --------
    >>> h([-1.0, 0.05, 0.1], 0.5, 2.0, 0.1).round(4).tolist()   # a = 1.5/√0.1, b = −0.5/0.1^1.5
    [-1.0, 0.1976, 0.3162]
    """
    return _h(np.asarray(e, dtype=float), *_h_parameters(mu2, r0, delta))


def h_slope(e: ArrayLike, mu2: float, r0: float, delta: float) -> np.ndarray:
    """``ν2 = h'(e)`` of li2025 (45), elementwise: ``μ2|e|^{μ2−1}`` beyond ``δ``, ``a + b r0|e|^{r0−1}`` within.

    Examples
    --------
    >>> h_slope([0.0, 0.1, 1.0], 0.5, 2.0, 0.1).round(4).tolist()   # finite at 0: a
    [4.7434, 1.5811, 0.5]
    """
    return _h_slope(np.asarray(e, dtype=float), *_h_parameters(mu2, r0, delta))


# ------------------------------------------------------------------------------------------------ errors (37)
def graph_matrix(adjacency_ugv: ArrayLike, pinning_ugv: ArrayLike, n: int | None = None) -> np.ndarray:
    """``H_g = L_g + B_g = diag(Σ_j a_ij + b_i) − A_g`` from the UGV block; errors name the argument."""
    try:
        a, b = np.asarray(adjacency_ugv, dtype=float), np.asarray(pinning_ugv, dtype=float)
    except (TypeError, ValueError):
        raise SpecError("adjacency_ugv", "expected real arrays for adjacency_ugv and pinning_ugv") from None
    m = a.shape[0] if a.ndim == 2 else -1
    if a.ndim != 2 or a.shape != (m, m) or (n is not None and m != n):
        raise DimensionError("adjacency_ugv", f"expected a square {n or 'N'}×{n or 'N'} matrix, got {a.shape}")
    if b.shape != (m,):
        raise DimensionError("pinning_ugv", f"expected {m} weights b_i, got shape {b.shape}")
    for name, array in (("adjacency_ugv", a), ("pinning_ugv", b)):
        if not np.all(np.isfinite(array)) or np.any(array < 0):
            raise SpecError(name, "expected finite nonnegative weights")
    return np.diag(a.sum(axis=1) + b) - a


def formation_errors(positions: ArrayLike, velocities: ArrayLike, leader_position: ArrayLike,
                     leader_velocity: ArrayLike, offsets: ArrayLike, adjacency_ugv: ArrayLike,
                     pinning_ugv: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """``e1, e2`` of li2025 (37), each (..., N, 2).

    ``e1_i = Σ_j a_ij(x_i − x_j − (Δ_i − Δ_j)) + b_i(x_i − x_0 − Δ_i)`` and
    ``e2_i = Σ_j a_ij(ẋ_i − ẋ_j) + b_i(ẋ_i − ẋ_0)``, i.e. ``H_g(x − 1x_0 − Δ)`` and ``H_g(ẋ − 1ẋ_0)``
    (the text's ``Δ_ij`` in ``e2`` is a typo: the offsets are constant).

    Examples
    --------
    Two UGVs in their slots around a leader at the origin, the second 1 too far right:

    >>> e1, e2 = formation_errors([[-1.0, 0.0], [2.0, 0.0]], [[0.0, 0.0]] * 2, [0.0, 0.0], [0.0, 0.0],
    ...                           [[-1.0, 0.0], [1.0, 0.0]], [[0, 1], [1, 0]], [1, 0])
    >>> e1.tolist(), e2.tolist()
    ([[-1.0, 0.0], [1.0, 0.0]], [[0.0, 0.0], [0.0, 0.0]])
    """
    x, v = planar("positions", positions), planar("velocities", velocities)
    _matching(("positions", "velocities"), (x, v))
    n = x.shape[-2]
    offsets = planar("offsets", offsets, n)
    if offsets.ndim != 2:
        raise DimensionError("offsets", f"expected shape ({n}, 2), got {offsets.shape}")
    x0, v0 = _point("leader_position", leader_position), _point("leader_velocity", leader_velocity)
    H = graph_matrix(adjacency_ugv, pinning_ugv, n)
    return _errors(x, v, x0, v0, offsets, H)


def _point(name: str, value: ArrayLike) -> np.ndarray:
    try:
        array = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise SpecError(name, f"expected [x, y], got {value!r}") from None
    if array.ndim < 1 or array.shape[-1] != 2:
        raise DimensionError(name, f"expected shape (..., 2), got {array.shape}")
    if not np.all(np.isfinite(array)):
        raise SpecError(name, "expected finite values, found NaN or inf")
    return array


def _errors(x: np.ndarray, v: np.ndarray, x0: np.ndarray, v0: np.ndarray, offsets: np.ndarray,
            H: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    # H_g 1 = b, so H_g(x − 1x_0 − Δ) is (37) with Δ_ij = Δ_i − Δ_j expanded
    return H @ (x - x0[..., None, :] - offsets), H @ (v - v0[..., None, :])


# ------------------------------------------------------------------------------------------------ manifold (38)
def _manifold(e1: np.ndarray, e2: np.ndarray, g: np.ndarray, gains: UgvGains, magnitude: np.ndarray | None = None,
              sig_e1: np.ndarray | None = None) -> np.ndarray:
    """``s`` of (38); ``magnitude = |e1|`` and ``sig_e1 = sig^{μ1}(e1)`` if already at hand."""
    magnitude = np.abs(e1) if magnitude is None else magnitude
    sig_e1 = np.copysign(magnitude ** gains.mu1, e1) if sig_e1 is None else sig_e1     # sig(e1, μ1)
    return (gains.K1 * np.tanh(e2) + g[..., None] * sig_e1
            + gains.g2 * _h(e1, gains.mu2, gains.r0, gains.delta, magnitude))


def sliding_manifold(e1: ArrayLike, e2: ArrayLike, g: ArrayLike, gains: UgvGains) -> np.ndarray:
    """``s_i = K1 tanh(e2_i) + g_i sig^{μ1}(e1_i) + g2 h(e1_i)`` of li2025 (38), (..., N, 2).

    ``g`` is (..., N), broadcast over the axes; ``tanh``, ``sig`` and ``h`` act per axis.

    Examples
    --------
    >>> gains = UgvGains()
    >>> sliding_manifold([[0.0, 0.0]], [[1.0, 0.0]], [0.01], gains).round(4).tolist()   # K1 tanh 1
    [[6.0928, 0.0]]
    """
    e1, e2 = planar("e1", e1), planar("e2", e2)
    if e1.shape != e2.shape:
        raise DimensionError("e2", f"expected the shape of e1 {e1.shape}, got {e2.shape}")
    try:
        g = np.asarray(g, dtype=float)
    except (TypeError, ValueError):
        raise SpecError("g", f"expected positive gains g_i, got {g!r}") from None
    if g.shape != e1.shape[:-1]:
        raise DimensionError("g", f"expected shape {e1.shape[:-1]} (one g_i per UGV), got {g.shape}")
    if not np.all(g > 0):
        raise SpecError("g", f"expected positive gains g_i (g0 > 0, J ≥ 0), got {g.tolist()}")
    return _manifold(e1, e2, g, _gains(gains))


def sliding_lyapunov(s: ArrayLike) -> np.ndarray:
    """``V_s = ½ Σ_i s_iᵀs_i``, the manifold part of Theorem 3's ``V3``, shape (...).

    Examples
    --------
    >>> float(sliding_lyapunov([[1.0, 2.0], [0.0, -2.0]]))
    4.5
    """
    s = planar("s", s)
    return 0.5 * np.einsum("...ik,...ik->...", s, s)
