"""The matrices of kang2025 §3.3 and the constants ``Ξ0 … Ξ3`` of its Theorem 1.

For one topology with signed follower Laplacian ``L = L_σ^f`` (see
:mod:`stability.switching_topologies`) and the gains ``α, β`` of the composite
error ``φ = αw + βs`` (18), kang2025 (Kang et al., Drones 2025, 9, 725)
builds its Lyapunov function ``V1 = ½ ηᵀ(Ξσ ⊗ I_n)η`` (33) and the bounds on
its derivative from four ``2N×2N`` matrices:

* :func:`xi_matrices` → :class:`XiMatrices` — ``Ξσ`` (33), ``Ξ̆σ`` (39),
  ``Ξ̄σ`` (44)–(46), ``Ξ̂σ`` (54);
* :func:`xi_constants` → :class:`XiConstants` — ``Ξ0`` (the jump of ``V1``
  at a switch, (63)), ``Ξ1`` (40)–(41), ``Ξ2`` (47), ``Ξ3`` (57), extreme
  eigenvalues of symmetric pencils ``(B, Ξσ)``, and the dwell time
  ``ln Ξ0 / Ξ1`` of (30).

No SDP solver is needed.  The symbolic derivations are in
``docs/derivations/bipartite_switching.md``; the factor ``½`` of (39) and the
printed ``Ξ2`` are discussed in ``docs/reconstruction/kang2025.md``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.linalg

from stability._checks import finite_number, readonly
from stability.errors import DimensionError, SpecError
from stability.switching_topologies import SwitchingTopologies

__all__ = [
    "XiMatrices",
    "xi_matrices",
    "XiConstants",
    "xi_constants",
]


# ---------------------------------------------------------------------------
# helpers
# ---------------------------------------------------------------------------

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
    al = finite_number(alpha, "alpha", low=0.0)
    be = finite_number(beta, "beta", low=0.0)
    L2 = L @ L
    Z = np.zeros_like(L)
    return XiMatrices(
        laplacian=readonly(L), alpha=al, beta=be,
        xi=readonly(np.block([[2 * al * be * L2, al * L], [al * L, be * L]])),
        xi_breve=readonly(np.block([[al**2 * L2, Z], [Z, be**2 * L2 - al * L]])),
        xi_bar=readonly(np.block([[L2, Z], [Z, L2]])),
        xi_hat=readonly(np.block([[al**2 * L2, al * be * L2], [al * be * L2, be**2 * L2]])),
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
        The topology attaining each extremum: the first within 1e-9 (relative) of it, so that a tie
        is not broken by the eigensolver's last bits (:data:`TIE_TOLERANCE`); ``xi0_pair`` likewise.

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
    pairs = [(i + 1, j + 1) for i in range(len(mats)) for j in range(len(mats)) if i != j]
    # V1 after a switch i -> j: ½ηᵀΞjη <= λmax(Ξi⁻¹Ξj) · ½ηᵀΞiη (Lemma 3)
    e0 = [float(_gen_eigvals(mats[j - 1].xi, mats[i - 1].xi)[-1]) for i, j in pairs]
    xi0, pair = (max(e0), pairs[_first_extreme(e0, largest=True)]) if pairs else (1.0, None)
    k1, k2, k3 = _first_extreme(e1), _first_extreme(e2), _first_extreme(e3, largest=True)
    return XiConstants(xi0=xi0, xi1=min(e1), xi2=min(e2), xi3=max(e3), xi0_pair=pair,
                       xi1_topology=k1 + 1, xi2_topology=k2 + 1, xi3_topology=k3 + 1)


#: Relative gap within which two topologies (or pairs) tie for an extremum: the first of them is named.
TIE_TOLERANCE = 1e-9


def _first_extreme(values: Sequence[float], *, largest: bool = False) -> int:
    """The first index whose value is within :data:`TIE_TOLERANCE` (relative) of the extremum.

    Not ``argmin``: topologies whose constants are equal, or equal to the float64 error, would be
    named by the last bits of the eigensolver — kang2025's two topologies have Ξ1 equal to 6e-16
    relative (the float64 values differ by 9e-15, in the wrong order), so the index would depend on
    the platform's LAPACK, and a certificate's checks compare it exactly.

    Examples
    --------
    >>> _first_extreme([0.3938835646278161, 0.3938835646278124]), _first_extreme([1.0, 3.0, 2.0], largest=True)
    (0, 1)
    """
    best = max(values) if largest else min(values)
    return next(k for k, v in enumerate(values) if abs(v - best) <= TIE_TOLERANCE * abs(best))
