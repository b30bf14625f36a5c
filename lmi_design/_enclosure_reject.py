"""Refute a claim from an enclosure, without the exact matrix (private).

:func:`lmi_design._enclosure.enclosure_tier` proves ``T − m·I ≻ 0`` for every
symmetric ``T`` with ``|T − T_hat| <= Delta``.  The converse is just as cheap
when the claim is clearly false: for any vector ``v`` and any such ``T``,

    vᵀ (T − m·I) v  <=  vᵀ (T_hat − m·I) v + |v|ᵀ Delta |v|,

so if the right-hand side, evaluated in exact rational arithmetic on the
float64 entries, is ``<= 0``, then ``T − m·I ≻ 0`` is false for every matrix
of the enclosure, the exact one included, and ``v`` is a witness.  ``v`` is
the float eigenvector of the smallest eigenvalue of ``T_hat`` (the block
spectrum of :mod:`lmi_design._float_reject`); it is tried only when that
eigenvalue is below ``−(tolerance + ‖Delta‖)``, and only the exact bound
decides.  Why it matters: ``verify`` builds a condition's exact matrix (tens of
seconds for an LKF of size 100) only when the enclosure cannot decide; a
certificate whose matrices are plainly wrong is refuted in milliseconds.

Examples
--------
>>> import numpy as np
>>> from fractions import Fraction
>>> out = enclosure_reject(np.array([[1.0, 2.0], [2.0, 1.0]]), np.full((2, 2), 1e-3), Fraction(0))
>>> out.witness is not None
True
>>> enclosure_reject(np.eye(2), np.full((2, 2), 1e-3), Fraction(0)).witness is None
True
"""

from __future__ import annotations

from fractions import Fraction

import numpy as np

from . import _rational as rat
from ._float_reject import _block_spectrum, _min_eigenvector
from ._target import DetailValue, Target, TierOutcome

__all__ = ["enclosure_reject"]

_U_FLOAT = 2.0**-53


def _symmetric_upper(matrix: np.ndarray) -> np.ndarray:
    """The symmetric matrix of ``matrix``'s upper triangle (the enclosure's convention)."""
    out = np.array(matrix, dtype=np.float64, copy=True)
    lower = np.tril_indices(out.shape[0], -1)
    out[lower] = out.T[lower]
    return out


def enclosure_reject(T_hat: np.ndarray, Delta: np.ndarray, m: Fraction) -> TierOutcome:
    """Refute ``T − m·I ≻ 0`` for every symmetric ``T`` with ``|T − T_hat| <= Delta``, if clearly false.

    ``details``: ``lambda_min_A_estimate`` and, on refutation, ``witness_upper_bound_A`` (an upper
    bound on ``vᵀAv/‖v‖²`` over the enclosure).
    """
    det: dict[str, DetailValue] = {}
    T = _symmetric_upper(T_hat)
    radius = _symmetric_upper(Delta)
    if not (np.all(np.isfinite(T)) and np.all(np.isfinite(radius))):
        return TierOutcome(note="skipped: the enclosure is not finite", details=det)
    spectrum = _block_spectrum(T)
    if spectrum is None:
        return TierOutcome(note="eigvalsh failed", details=det)
    w_min, w_max, block_of_min = spectrum
    mf = rat.nearest(m)
    lam_min_A = w_min - mf
    det["lambda_min_A_estimate"] = lam_min_A
    n = T.shape[0]
    # ‖Δ‖₂ <= ‖Δ‖_F moves the eigenvalue at most that far; below it the bound cannot go negative.
    # The threshold only decides whether an exact check is tried: a Frobenius norm that overflows is
    # +inf, which rightly means "never clearly" — not a warning for the user (entries near 1e300).
    with np.errstate(over="ignore"):
        clearly = 10.0 * n * _U_FLOAT * max(abs(w_min), abs(w_max)) + 4.0 * _U_FLOAT * mf + float(np.linalg.norm(radius))
    if not lam_min_A < -clearly:
        return TierOutcome(note=f"λmin(A) ≈ {lam_min_A:.3g} is not clearly below the enclosure's width", details=det)
    v = _min_eigenvector(T, block_of_min)
    if v is None:
        return TierOutcome(note="no float eigenvector", details=det)
    upper = Target(T, m).form_float(v) + Target(radius, Fraction(0)).form_float(np.abs(v))
    if upper > 0:
        return TierOutcome(note="the eigenvector's bound over the enclosure is not <= 0", details=det)
    det["witness_upper_bound_A"] = rat.nearest(upper / sum((Fraction(t) ** 2 for t in v), Fraction(0)))
    return TierOutcome(
        witness=tuple(float(t) for t in v),
        why=f"the eigenvector v of λmin ≈ {lam_min_A:.3g} has vᵀAv <= 0 for every matrix within the rigorous "
        "error bound Δ of the float64 evaluation (vᵀÂv + |v|ᵀΔ|v| <= 0 in exact arithmetic), the exact one included",
        details=det,
    )
