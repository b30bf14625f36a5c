"""Rigorous proofs that a symmetric matrix is negative (or positive) definite.

The certificates of this toolbox end in statements such as ``M ≺ −ε·I``.
This module decides them *without trusting any solver or any floating-point
result it cannot bound*.  A proof is attempted by three tiers, in order:

``float-eigen``
    ``numpy.linalg.eigvalsh`` (per connected block of the sparsity pattern),
    as a quick *reject* only.  If the extreme eigenvalue is clearly on the
    wrong side (beyond a rounding tolerance), the eigenvector is checked
    **exactly** in rational arithmetic and, if the exact check confirms,
    returned as a witness.  This tier never accepts.
``rump-cholesky``
    Rump's verified Cholesky criterion (BIT 46, 2006, Cor. 2.4, in the form
    machine-checked in ValidSDP by Roux and Martin-Dorel): if a floating-point
    Cholesky factorization of ``A − c·I`` runs to completion, with the
    constant ``c`` of the theorem computed exactly, then ``A ≻ 0``.  The
    factorization is an in-house implementation whose operations are exactly
    the ones the theorem is about; LAPACK is not used here.
``exact-ldl``
    For ``n <= exact_max_size``: Sylvester's criterion on the exact rational
    matrix, by fraction-free (Bareiss) integer elimination.  Decides every
    case it can afford; a failing leading minor yields an exactly checked
    witness vector (or, if no float64 vector can carry it, the order of that
    minor).  Its cost grows with the size of the numbers, not only with
    ``n``, so it is bounded twice (issue 19): it is skipped when the binary
    exponent spread of ``A``'s nonzero entries, ``log2(max |a_ij| / min
    |a_ij|)``, exceeds ``stability.limits.current().max_spread`` (the flag
    ``--max-spread``), and it stops when its work budget runs out
    (``exact_work_budget``, see :mod:`lmi_design._exact_ldl`).  Either way the
    answer is ``INCONCLUSIVE`` with the reason; a decided answer is never
    changed.

A fourth tier name, ``input``, marks verdicts read off the entries directly
(a diagonal entry of ``A`` that is <= 0).

Throughout, ``A = −M − ε·I`` for the negative proof (``M ≺ −ε·I ⇔ A ≻ 0``)
and ``A = M − ε·I`` for the positive one; both are exact rational matrices.
A float64 input is read as the exact binary rationals it stores; an object
array of ``fractions.Fraction``/``int`` is read exactly.

This module is the front: it validates the input (the contract is in
:mod:`lmi_design._validation`), reduces the claim to ``A ≻ 0`` and runs the
tiers in order.  Each tier lives, with the
explanation that licenses it, in a private module: ``float-eigen`` in
:mod:`lmi_design._float_reject`, ``rump-cholesky`` (the theorem and its
hypotheses) in :mod:`lmi_design._verified_cholesky`, ``exact-ldl`` in
:mod:`lmi_design._exact_ldl`; the exact matrix ``A`` they share is
:class:`lmi_design._target.Target`, exact conversions are in
:mod:`lmi_design._rational`.  What each verdict means, the application of
the theorem step by step, and timings are in ``docs/verification.md``.

Examples
--------
>>> import numpy as np
>>> from lmi_design.definiteness import prove_negative_definite, Verdict
>>> proof = prove_negative_definite(-2.0 * np.eye(3), margin=1.0)
>>> proof.verdict, proof.tier, proof.claim
(<Verdict.VERIFIED: 'VERIFIED'>, 'rump-cholesky', 'M ≺ −1.0·I')
>>> prove_negative_definite(-2.0 * np.eye(3), margin=3.0).verdict
<Verdict.REFUTED: 'REFUTED'>
"""

from __future__ import annotations

import enum
import math
import numbers
from contextlib import contextmanager
from contextvars import ContextVar
from dataclasses import dataclass
from fractions import Fraction
from types import MappingProxyType
from typing import Any, Iterator, Literal, Mapping

import numpy as np

from stability import limits
from stability.errors import MatrixValidationError, SpecError

from . import _rational as rat
from ._enclosure import enclosure_tier
from ._enclosure_reject import enclosure_reject
from ._exact_ldl import WORK_BUDGET, exact_tier
from ._float_reject import float_reject
from ._target import DetailValue, Target, TierOutcome
from ._validation import check_margin, check_size, validate_matrix
from ._verified_cholesky import rump_tier

__all__ = [
    "Verdict",
    "DefinitenessProof",
    "validate_matrix",
    "prove_negative_definite",
    "prove_positive_definite",
    "prove_negative_definite_enclosure",
    "prove_positive_definite_enclosure",
    "exact_work_pool",
]

Tier = Literal["float-eigen", "rump-cholesky", "exact-ldl", "input", "rump-cholesky-enclosure", "enclosure-witness"]


class Verdict(enum.Enum):
    """Outcome of a definiteness proof.

    ``VERIFIED``: the claim is proved.  ``REFUTED``: the claim is false
    (proved exactly).  ``INCONCLUSIVE``: neither could be proved with the
    tiers allowed; nothing is claimed.

    Examples
    --------
    >>> Verdict("REFUTED") is Verdict.REFUTED
    True
    """

    VERIFIED = "VERIFIED"
    REFUTED = "REFUTED"
    INCONCLUSIVE = "INCONCLUSIVE"


@dataclass(frozen=True)
class DefinitenessProof:
    """A verdict on one claim, with the numbers that support it.

    Attributes
    ----------
    verdict : Verdict
        See :class:`Verdict`.
    tier : {"float-eigen", "rump-cholesky", "exact-ldl", "input", "rump-cholesky-enclosure", "enclosure-witness"}
        The tier that decided; for ``INCONCLUSIVE``, the last tier that ran.
    claim : str
        The statement decided, e.g. ``"M ≺ −0.001·I"`` or ``"M ≻ 0"``.
    margin_proved : float or None
        For ``VERIFIED``: a float ε with the claim proved for it — the
        requested margin rounded *down* to float64 (exact when the margin
        is a float).  ``None`` otherwise.
    details : tuple of (str, value) pairs
        The numbers of the decision (``n``, the shift ``shift_c``, the
        smallest pivot, eigenvalue estimates, ...).  Every number refers to
        ``A`` (``A = −M − ε·I`` for negative, ``M − ε·I`` for positive
        claims).  Read them as a mapping with :attr:`details_map`.
    witness : tuple of float, int or None
        For ``REFUTED``: a vector ``v`` (float64 entries) with
        ``vᵀ A v <= 0`` checked in exact rational arithmetic — for a negative
        claim that is ``vᵀ M v >= −ε‖v‖²``; or, when no such float vector is
        available, the order (1-based) of the first leading principal minor
        of ``A`` that is <= 0.  ``None`` for the other verdicts.
    message : str
        One human sentence.

    Examples
    --------
    >>> import numpy as np
    >>> p = prove_positive_definite(np.array([[2.0, 1.0], [1.0, 2.0]]))
    >>> p.is_verified, p.details_map["n"]
    (True, 2)
    """

    verdict: Verdict
    tier: Tier
    claim: str
    margin_proved: float | None
    details: tuple[tuple[str, DetailValue], ...]
    witness: tuple[float, ...] | int | None
    message: str

    @property
    def details_map(self) -> Mapping[str, DetailValue]:
        """Read-only mapping view of :attr:`details`."""
        return MappingProxyType(dict(self.details))

    @property
    def is_verified(self) -> bool:
        """``True`` iff the verdict is ``VERIFIED``."""
        return self.verdict is Verdict.VERIFIED


# The work left to the exact tier in the enclosing exact_work_pool block (a one-item list, so that
# each run can take its share out of it), or None outside any pool.
_POOL: ContextVar[list[float] | None] = ContextVar("exact_work_pool", default=None)


@contextmanager
def exact_work_pool(total: float = 4 * WORK_BUDGET) -> Iterator[None]:
    """Share one exact-tier work budget among every proof in the block.

    Each proof's exact tier is bounded on its own (``exact_work_budget``);
    a certificate with many conditions could still add those bounds up to
    minutes.  Inside this block every exact run takes what it spends out of
    ``total``, and once it is spent the remaining ones answer
    ``INCONCLUSIVE``, saying so.  Decided answers are never changed.

    Parameters
    ----------
    total : float
        Work units for the whole block (see :func:`lmi_design._exact_ldl.entry_cost`);
        the default is four times the budget of one proof.

    Examples
    --------
    >>> import numpy as np
    >>> from fractions import Fraction
    >>> M = np.array([[1, 1], [1, 1 + Fraction(1, 2**60)]], dtype=object)   # only the exact tier decides it
    >>> prove_positive_definite(M).verdict
    <Verdict.VERIFIED: 'VERIFIED'>
    >>> with exact_work_pool(0.5):
    ...     p = prove_positive_definite(M)
    >>> p.verdict, "shared by this verification" in p.message
    (<Verdict.INCONCLUSIVE: 'INCONCLUSIVE'>, True)
    """
    total = _check_work_budget(total, "exact_work_pool")
    token = _POOL.set([total])
    try:
        yield
    finally:
        _POOL.reset(token)


# The Limits field a CLI flag for the budget would set.  stability.limits does not define it (yet);
# when it does, the default budget and the message follow it without a change here.
_BUDGET_LIMIT = "max_exact_work"


def _work_budget(value: Any) -> float:
    """The budget asked for, or the one in force: ``stability.limits.current().max_exact_work`` if the
    limits define it, else :data:`lmi_design._exact_ldl.WORK_BUDGET`."""
    if value is None:
        value = getattr(limits.current(), _BUDGET_LIMIT, WORK_BUDGET)
    return _check_work_budget(value)


def _check_work_budget(value: Any, name: str = "exact_work_budget") -> float:
    if isinstance(value, bool) or not isinstance(value, numbers.Real) or math.isnan(value) or value <= 0:
        raise SpecError(name, f"expected a number of work units > 0 (math.inf: no limit), got {value!r}")
    return float(value)


def _fmt_margin(margin: Any) -> str:
    if isinstance(margin, (float, np.floating)):
        return repr(float(margin))
    return str(margin)


# --------------------------------------------------------------------------
# The proof driver
# --------------------------------------------------------------------------


def _details(base: dict[str, DetailValue], *more: dict[str, DetailValue] | None) -> tuple:
    out = dict(base)
    for d in more:
        if d:
            out.update(d)
    return tuple(out.items())


def _prove(
    M: np.ndarray,
    margin: Fraction,
    exact_max_size: int,
    claim: str,
    positive: bool,
    work_budget: float = WORK_BUDGET,
) -> DefinitenessProof:
    """Decide ``M ≺ −margin·I`` for a validated ``M`` (``M`` is ``−M_user``
    for a positive claim); ``positive`` only changes the wording."""
    n = M.shape[0]
    T = -M  # exact for floats and for Fractions
    target = Target(T, margin)
    base: dict[str, DetailValue] = {"n": n, "margin": rat.float_down(margin)}

    def decided(tier: Tier, outcome: TierOutcome, *more: dict[str, DetailValue]) -> DefinitenessProof:
        """The proof for a tier that decided: verified, or refuted by its witness."""
        ok = outcome.verified
        return DefinitenessProof(
            verdict=Verdict.VERIFIED if ok else Verdict.REFUTED,
            tier=tier,
            claim=claim,
            margin_proved=rat.float_down(margin) if ok else None,
            details=_details(base, *more, outcome.details),
            witness=None if ok else outcome.witness,
            message=f"{claim} is {'proved' if ok else 'false'}: {outcome.why}.",
        )

    # --- tier "input": a diagonal entry of A that is <= 0 -----------------
    diag = target.diag()
    imin = min(range(n), key=diag.__getitem__)
    if diag[imin] <= 0:
        e = tuple(1.0 if i == imin else 0.0 for i in range(n))
        return decided(
            "input",
            TierOutcome(
                witness=e,
                why=f"A[{imin},{imin}] = {rat.nearest(diag[imin]):.6g} <= 0 (A = "
                f"{'M − εI' if positive else '−M − εI'}), so the unit vector e_{imin} is a witness",
                details={"index": imin, "diagonal_A": rat.nearest(diag[imin])},
            ),
        )

    # --- tier (a): float eigenvalues, quick reject only -------------------
    eig = float_reject(target, positive)
    base.update(eig.details)  # its estimates are reported by every later verdict
    if eig.witness is not None:
        return decided("float-eigen", eig)

    # --- tier (b): Rump's verified Cholesky --------------------------------
    rump = rump_tier(target)
    if rump.verified:
        return decided("rump-cholesky", rump)

    def undecided(tier: Tier, why: str, *more: dict[str, DetailValue]) -> DefinitenessProof:
        notes = [rump.note, eig.note, why]
        return DefinitenessProof(
            verdict=Verdict.INCONCLUSIVE,
            tier=tier,
            claim=claim,
            margin_proved=None,
            details=_details(base, rump.details, *more),
            witness=None,
            message=f"{claim} could not be decided: " + "; ".join(x for x in notes if x) + ".",
        )

    # --- tier (c): exact Sylvester test ------------------------------------
    if n > exact_max_size:
        return undecided("rump-cholesky", f"n = {n} > exact_max_size = {exact_max_size}")
    # The spread of A's entries, read on its integer form A = s·K (the scale cancels): the bits of
    # the minors, and with them the cost, grow like n times it.  Past the limit the tier is not
    # started at all, so a forged 1e-300 … 1e300 matrix costs a scan of its entries, not minutes.
    K, _ = target.integer_form()
    spread = rat.exponent_spread(K)
    spread_detail: dict[str, DetailValue] = {"exponent_spread": round(spread, 1)}
    limit = limits.current().max_spread
    if spread > limit:
        return undecided(
            "rump-cholesky",
            f"the exact tier was not run: the nonzero entries of A span a binary exponent spread of "
            f"{spread:.1f} bits (log2 of largest over smallest magnitude), past the limit max_spread = "
            f"{limit} ({limits.FLAGS['max_spread']} to raise it)",
            spread_detail,
        )
    pool = _POOL.get()
    budget = work_budget if pool is None else min(work_budget, pool[0])
    exact = exact_tier(target, work_budget=budget)
    if pool is not None:
        pool[0] -= float(exact.details.get("exact_work", 0.0))
    if exact.verified or exact.witness is not None:
        return decided("exact-ldl", exact, rump.details, spread_detail)
    if pool is not None and budget < work_budget:
        note = exact.note + " — the rest of the work budget shared by this verification (exact_work_pool)"
    else:
        flag = limits.FLAGS.get(_BUDGET_LIMIT)
        note = exact.note + f"; {flag + ' or ' if flag else ''}exact_work_budget= raises it"
    return undecided("exact-ldl", note, spread_detail, exact.details)


def prove_negative_definite(
    M: np.ndarray, *, margin: float | int | Fraction = 0.0, exact_max_size: int = 150,
    exact_work_budget: float | None = None,
) -> DefinitenessProof:
    """Prove or refute ``M ≺ −margin·I`` (strict), rigorously.

    Parameters
    ----------
    M : numpy.ndarray
        Exactly symmetric float64 matrix (entries read as exact binary
        rationals) or object array of ``fractions.Fraction``/``int``; see
        :func:`validate_matrix`.
    margin : float, int or fractions.Fraction, keyword-only
        ε >= 0.  A float is read as its exact binary value.
    exact_max_size : int, keyword-only
        Largest ``n`` for the exact tier (its cost grows like n³ big-integer
        operations on n·bits-bit numbers).
    exact_work_budget : float or None, keyword-only
        Most work the exact tier may spend, in the units of
        :func:`lmi_design._exact_ldl.entry_cost` (``math.inf``: no limit).
        ``None``: ``stability.limits.current().max_exact_work`` if the limits
        define it, else :data:`lmi_design._exact_ldl.WORK_BUDGET` (3e8), which
        admits every ``n <= 150`` matrix of 53-bit entries without an
        exponent spread and stops any input within about 10 s.
        The exact tier is also skipped when the exponent spread of ``A``'s
        entries exceeds ``stability.limits.current().max_spread``.

    Returns
    -------
    DefinitenessProof
        ``VERIFIED`` means ``M + ε·I ≺ 0`` is a theorem about the exact input;
        ``REFUTED`` means it is false (with an exactly checked witness);
        ``INCONCLUSIVE`` claims nothing (its message says why: ``n`` too
        large, the spread past ``max_spread``, or the work budget spent).

    Raises
    ------
    MatrixValidationError
        Bad matrix (before any arithmetic).
    SpecError
        Bad ``margin``, ``exact_max_size`` or ``exact_work_budget``.

    Examples
    --------
    >>> import numpy as np
    >>> from fractions import Fraction
    >>> prove_negative_definite(np.array([[-2.0, 1.0], [1.0, -2.0]])).verdict
    <Verdict.VERIFIED: 'VERIFIED'>

    An exact matrix with eigenvalues −1 and +2⁻⁶⁰ is refuted by the exact tier:

    >>> Q = [[Fraction(3, 5), Fraction(-4, 5)], [Fraction(4, 5), Fraction(3, 5)]]
    >>> lam = [Fraction(-1), Fraction(1, 2**60)]
    >>> M = np.array([[sum(Q[i][k] * lam[k] * Q[j][k] for k in range(2))
    ...                for j in range(2)] for i in range(2)], dtype=object)
    >>> p = prove_negative_definite(M)
    >>> p.verdict, p.tier
    (<Verdict.REFUTED: 'REFUTED'>, 'exact-ldl')

    Entries from 2⁻¹⁰⁰⁰ to 2¹⁰⁰⁰ are past the default spread limit of the exact tier:

    >>> W = np.array([[2.0**-1000, 1.0], [1.0, 2.0**1000 * (1 + 2**-52)]])
    >>> p = prove_positive_definite(W)
    >>> p.verdict, "max_spread = 1024 (--max-spread to raise it)" in p.message
    (<Verdict.INCONCLUSIVE: 'INCONCLUSIVE'>, True)
    """
    A = validate_matrix(M)
    m = check_margin(margin)
    size = check_size(exact_max_size)
    budget = _work_budget(exact_work_budget)
    claim = f"M ≺ −{_fmt_margin(margin)}·I" if m else "M ≺ 0"
    return _prove(A, m, size, claim, positive=False, work_budget=budget)


def prove_positive_definite(
    M: np.ndarray, *, margin: float | int | Fraction = 0.0, exact_max_size: int = 150,
    exact_work_budget: float | None = None,
) -> DefinitenessProof:
    """Prove or refute ``M ≻ margin·I`` (strict), rigorously.

    Implemented as :func:`prove_negative_definite` of ``−M`` (negation is
    exact); a witness ``v`` of a refutation satisfies ``vᵀMv <= ε‖v‖²``.

    Parameters
    ----------
    M : numpy.ndarray
        See :func:`prove_negative_definite`.
    margin : float, int or fractions.Fraction, keyword-only
        ε >= 0.
    exact_max_size : int, keyword-only
        Largest ``n`` for the exact tier.
    exact_work_budget : float or None, keyword-only
        Most work the exact tier may spend (see :func:`prove_negative_definite`).

    Returns
    -------
    DefinitenessProof

    Examples
    --------
    >>> import numpy as np
    >>> G = np.array([[1.0, 2.0], [2.0, 4.0]])   # singular Gram matrix
    >>> p = prove_positive_definite(G)
    >>> p.verdict, p.tier, p.witness
    (<Verdict.REFUTED: 'REFUTED'>, 'exact-ldl', (-2.0, 1.0))
    >>> prove_positive_definite(np.eye(2), margin=0.5).claim
    'M ≻ 0.5·I'
    """
    A = validate_matrix(M)
    m = check_margin(margin)
    size = check_size(exact_max_size)
    budget = _work_budget(exact_work_budget)
    claim = f"M ≻ {_fmt_margin(margin)}·I" if m else "M ≻ 0"
    return _prove(-A, m, size, claim, positive=True, work_budget=budget)


def _check_enclosure(M: Any, Delta: Any) -> tuple[np.ndarray, np.ndarray]:
    if not isinstance(M, np.ndarray) or not isinstance(Delta, np.ndarray):
        raise MatrixValidationError("expected numpy arrays for M_float and Delta")
    if M.dtype != np.float64 or Delta.dtype != np.float64:
        raise MatrixValidationError(f"expected float64 M_float and Delta, got {M.dtype} and {Delta.dtype}")
    if M.ndim != 2 or M.shape[0] != M.shape[1] or M.shape[0] == 0 or Delta.shape != M.shape:
        raise MatrixValidationError(f"expected square M_float and Delta of one shape, got {M.shape} and {Delta.shape}")
    if np.any(np.isnan(M)) or np.any(np.isnan(Delta)) or np.any(Delta < 0):
        raise MatrixValidationError("expected M_float without NaN and Delta >= 0 without NaN")
    return M, Delta


def _prove_enclosure(T: np.ndarray, Delta: np.ndarray, margin: Any, claim: str) -> DefinitenessProof:
    m = check_margin(margin)
    outcome = enclosure_tier(T, Delta, m)
    details = _details({"n": T.shape[0], "margin": rat.float_down(m)}, outcome.details)
    if outcome.verified:
        return DefinitenessProof(
            verdict=Verdict.VERIFIED, tier="rump-cholesky-enclosure", claim=claim,
            margin_proved=rat.float_down(m), details=details, witness=None,
            message=f"{claim} is proved: {outcome.why}.",
        )
    rejected = enclosure_reject(T, Delta, m)
    if rejected.witness is not None:
        return DefinitenessProof(
            verdict=Verdict.REFUTED, tier="enclosure-witness", claim=claim, margin_proved=None,
            details=_details(dict(details), rejected.details), witness=rejected.witness,
            message=f"{claim} is false: {rejected.why}.",
        )
    return DefinitenessProof(
        verdict=Verdict.INCONCLUSIVE, tier="rump-cholesky-enclosure", claim=claim, margin_proved=None,
        details=details, witness=None,
        message=f"{claim} could not be decided from the enclosure ({outcome.note}; {rejected.note}); "
        "the exact matrix decides it.",
    )


def prove_negative_definite_enclosure(
    M_float: np.ndarray, Delta: np.ndarray, *, margin: float | int | Fraction = 0.0
) -> DefinitenessProof:
    """Prove ``M ≺ −margin·I`` for every symmetric ``M`` with ``|M − M_float| <= Delta``.

    The tier ``rump-cholesky-enclosure``: Rump's criterion on the (power-of-two
    scaled) ``−M_float − margin·I`` with its diagonal lowered by a rigorous
    upper bound on ``‖DΔD‖₂`` (see :mod:`lmi_design._enclosure`).  If it
    fails and the claim is clearly false, the tier ``enclosure-witness``
    refutes it for every matrix of the enclosure with an eigenvector whose
    quadratic form is bounded on the wrong side in exact arithmetic
    (:mod:`lmi_design._enclosure_reject`).  Anything in between is
    ``INCONCLUSIVE``: the exact matrix decides it (:func:`prove_negative_definite`).

    Parameters
    ----------
    M_float : numpy.ndarray
        float64 square matrix; only its upper triangle (with the diagonal) is read.
    Delta : numpy.ndarray
        float64 entrywise radius, same shape, ``>= 0`` (``inf`` allowed);
        only its upper triangle is read.
    margin : float, int or fractions.Fraction, keyword-only
        ε >= 0.

    Returns
    -------
    DefinitenessProof
        ``VERIFIED`` (tier ``"rump-cholesky-enclosure"``), ``REFUTED`` (tier
        ``"enclosure-witness"``, with the witness) or ``INCONCLUSIVE``.

    Raises
    ------
    MatrixValidationError
        Bad shapes or dtypes, NaN, or a negative radius.
    SpecError
        Bad ``margin``.

    Examples
    --------
    >>> import numpy as np
    >>> M = np.array([[-2.0, 1.0], [1.0, -2.0]])
    >>> p = prove_negative_definite_enclosure(M, np.full((2, 2), 1e-3))
    >>> p.verdict, p.tier
    (<Verdict.VERIFIED: 'VERIFIED'>, 'rump-cholesky-enclosure')
    >>> prove_negative_definite_enclosure(M, np.full((2, 2), 2.0)).verdict
    <Verdict.INCONCLUSIVE: 'INCONCLUSIVE'>
    >>> p = prove_negative_definite_enclosure(-M, np.full((2, 2), 1e-3))
    >>> p.verdict, p.tier
    (<Verdict.REFUTED: 'REFUTED'>, 'enclosure-witness')
    """
    M, D = _check_enclosure(M_float, Delta)
    claim = f"M ≺ −{_fmt_margin(margin)}·I" if check_margin(margin) else "M ≺ 0"
    return _prove_enclosure(-M, D, margin, claim)


def prove_positive_definite_enclosure(
    M_float: np.ndarray, Delta: np.ndarray, *, margin: float | int | Fraction = 0.0
) -> DefinitenessProof:
    """Prove ``M ≻ margin·I`` for every symmetric ``M`` with ``|M − M_float| <= Delta``.

    See :func:`prove_negative_definite_enclosure` (it refutes only a clearly false claim).

    Parameters
    ----------
    M_float, Delta : numpy.ndarray
        As for :func:`prove_negative_definite_enclosure`.
    margin : float, int or fractions.Fraction, keyword-only
        ε >= 0.

    Returns
    -------
    DefinitenessProof

    Examples
    --------
    >>> import numpy as np
    >>> prove_positive_definite_enclosure(np.eye(2), np.full((2, 2), 0.25)).verdict
    <Verdict.VERIFIED: 'VERIFIED'>
    """
    M, D = _check_enclosure(M_float, Delta)
    claim = f"M ≻ {_fmt_margin(margin)}·I" if check_margin(margin) else "M ≻ 0"
    return _prove_enclosure(M, D, margin, claim)
