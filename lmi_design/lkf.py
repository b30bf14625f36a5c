"""Delay-dependent LMIs from Lyapunov–Krasovskii functionals.

The system (docs/derivations/lkf_bessel_legendre.md, eq. (1))

.. math:: \\dot x = (A_0 + E H F_0) x + \\sum_i (A_i + E H F_i) x(t-h_i) + B_w w,
   \\qquad \\|H(t)\\| \\le 1,\\quad \\|w\\| \\le \\|G_0 x + \\textstyle\\sum_i G_i x(t-h_i)\\|

and the functional (eq. (3))

.. math:: V = \\xi^T P \\xi + \\sum_i \\int_{t-h_i}^t x^T S_i x
   + \\sum_i h_i \\int_{-h_i}^0\\int_{t+\\theta}^t \\dot x^T R_i \\dot x,

with ``ξ = col(x, Ω^{(i)}_k)`` the Legendre projections of ``x`` on each
delay interval.  The double integral is bounded by the Bessel–Legendre
inequality of order ``N`` (Seuret & Gouaisbaut 2015); ``N = 0`` is Jensen's
inequality, ``N = 1`` the Wirtinger-based one (Seuret & Gouaisbaut 2013).
The uncertainty and the input bound enter by the S-procedure with scalar
multipliers (lossless for one block; Petersen's lemma).

The construction is exact: every factor is a rational matrix built from the
stored float64 data, so :func:`lmi_design.verify.verify` proves the same
matrix the solver saw.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from fractions import Fraction
from typing import Literal, Sequence

import numpy as np

from lmi_design._exact import as_rational, rational_identity, rational_matmul, rational_zeros
from lmi_design.conditions import ConditionSet, MatrixCondition, Term, Variable
from stability._checks import finite_number, real_array
from stability.errors import DimensionError, SpecError

__all__ = [
    "NormBoundedUncertainty",
    "InputBound",
    "DelaySystem",
    "system_matrix",
    "LKFChoice",
    "BlockStructure",
    "build_lkf_conditions",
    "lyapunov_matrix",
    "lyapunov_terms",
    "multiplier_matrix",
    "exp_lower_bound",
    "check_scales",
    "LKF_SCALE",
    "INEQUALITIES",
]

INEQUALITIES = ("jensen", "wirtinger", "bessel-legendre")


def _check_shape(field: str, array: np.ndarray, rows: int | None, cols: int | None) -> None:
    if array.ndim != 2:
        raise DimensionError(field, f"expected a 2-D matrix, got an array of shape {array.shape}")
    if rows is not None and array.shape[0] != rows:
        raise DimensionError(field, f"expected {rows} rows, got shape {array.shape}")
    if cols is not None and array.shape[1] != cols:
        raise DimensionError(field, f"expected {cols} columns, got shape {array.shape}")


def real_matrix(field: str, value: object, *, rows: int | None = None, cols: int | None = None) -> np.ndarray:
    """A read-only finite float64 matrix from ``value``; errors name ``field`` and the entry (shared by the specs).

    Read by :func:`stability._checks.real_array`: booleans, strings, ``null``, ragged rows and
    non-finite numbers are refused with the entry named (``system.A[0][1]: expected a number, got
    false``) instead of being coerced by numpy.  With ``cols == 1`` a flat list of numbers is read as
    a column.

    Examples
    --------
    >>> real_matrix("system.B", [1.0, 2.0], cols=1).tolist()
    [[1.0], [2.0]]
    >>> real_matrix("system.A", [[-2.0, "0"], [0.0, -0.9]])
    Traceback (most recent call last):
    ...
    stability.errors.SpecError: system.A[0][1]: expected a number, got "0"
    """
    flat = (isinstance(value, np.ndarray) and value.ndim == 1) or (
        isinstance(value, (list, tuple)) and len(value) > 0 and not isinstance(value[0], (list, tuple, np.ndarray)))
    if flat and cols == 1:
        array = real_array(value, field, (rows,)).reshape(-1, 1)
    else:
        array = real_array(value, field, (rows, cols))
    array.setflags(write=False)
    return array


def system_matrix(field: str, value: object, *, rows: int | None = None, cols: int | None = None) -> np.ndarray:
    """Like :func:`real_matrix`, but an object array of exact rationals stays exact.

    The LKF conditions are built from these matrices in exact arithmetic, so a closed loop computed
    from gains in :class:`~fractions.Fraction` arithmetic (products such as ``3·fl(g)`` are not
    floats) is certified as it is, not at its float64 rounding.

    Examples
    --------
    >>> from fractions import Fraction
    >>> system_matrix("A", np.array([[Fraction(1, 3)]], dtype=object))
    array([[Fraction(1, 3)]], dtype=object)
    >>> system_matrix("A", [[0.5]])
    array([[0.5]])
    """
    if not (isinstance(value, np.ndarray) and value.dtype == object):
        return real_matrix(field, value, rows=rows, cols=cols)
    try:
        array = as_rational(value)
    except (TypeError, ValueError) as exc:
        raise SpecError(field, f"expected exact rational entries, got {value!r}") from exc
    _check_shape(field, array, rows, cols)
    array.setflags(write=False)
    return array


@dataclass(frozen=True)
class NormBoundedUncertainty:
    """``ΔA_0 = E H F_0``, ``ΔA_i = E H F_i`` with ``‖H(t)‖ ≤ 1``.

    Parameters
    ----------
    E : (n, p) array_like
    F0 : (p, n) array_like
    F_delayed : sequence of (p, n) array_like, one per delay (zeros if omitted)
    repeated : int, optional
        ``H = I_repeated ⊗ Ĥ`` with one ``Ĥ`` (``‖Ĥ‖ ≤ 1``) repeated on every block — the
        uncertainty shared by identical agents.  The S-procedure then uses the commuting multiplier
        ``Θ ⊗ I`` (``Θ ≻ 0``, ``repeated × repeated``): ``pᵀ(Θ⊗I)p = qᵀ(Θ⊗ĤᵀĤ)q ≤ qᵀ(Θ⊗I)q``, which
        contains the scalar multiplier (``Θ = εI``) and is less conservative.  Default 1: one full block.
    multiplier : {"full", "diagonal"}, optional
        Structure of ``Θ`` for ``repeated > 1``. ``"diagonal"`` (one scalar per block, as if every
        block had its own ``Ĥ``) is sound too, has ``repeated`` instead of ``repeated(repeated+1)/2``
        multiplier scalars, and is much faster to solve; ``"full"`` (default) is less conservative.
    """

    E: np.ndarray
    F0: np.ndarray
    F_delayed: tuple[np.ndarray, ...] = ()
    repeated: int = 1
    multiplier: Literal["full", "diagonal"] = "full"

    def __post_init__(self) -> None:
        if isinstance(self.repeated, bool) or not isinstance(self.repeated, int) or self.repeated < 1:
            raise SpecError("uncertainty.repeated", f"expected an integer ≥ 1, got {self.repeated!r}")
        if self.multiplier not in ("full", "diagonal"):
            raise SpecError("uncertainty.multiplier", f"expected 'full' or 'diagonal', got {self.multiplier!r}")
        object.__setattr__(self, "E", system_matrix("uncertainty.E", self.E))
        object.__setattr__(self, "F0", system_matrix("uncertainty.F0", self.F0))
        if self.E.shape[1] % self.repeated:
            raise DimensionError(
                "uncertainty.repeated", f"E has {self.E.shape[1]} columns, not a multiple of repeated = {self.repeated}"
            )
        object.__setattr__(
            self,
            "F_delayed",
            tuple(
                system_matrix(f"uncertainty.F_delayed[{i}]", f, rows=self.F0.shape[0], cols=self.F0.shape[1])
                for i, f in enumerate(self.F_delayed)
            ),
        )


@dataclass(frozen=True)
class InputBound:
    """An input ``w`` entering through ``B_w`` with ``‖w‖ ≤ ‖G_0 x + Σ G_i x(t−h_i)‖``.

    This is the form of a Lipschitz nonlinearity ``w = g(x(t−h))`` with
    ``g(0) = 0`` and constant ``ℓ``: ``G_i = ℓ I``.
    """

    Bw: np.ndarray
    G0: np.ndarray
    G_delayed: tuple[np.ndarray, ...] = ()

    def __post_init__(self) -> None:
        object.__setattr__(self, "Bw", system_matrix("input.Bw", self.Bw))
        object.__setattr__(self, "G0", system_matrix("input.G0", self.G0))
        object.__setattr__(
            self,
            "G_delayed",
            tuple(
                system_matrix(f"input.G_delayed[{i}]", g, rows=self.G0.shape[0], cols=self.G0.shape[1])
                for i, g in enumerate(self.G_delayed)
            ),
        )


#: Bound of the scale rule of :class:`DelaySystem`: every product of the data that the LKF conditions
#: form (``h``, ``1/h``, ``h·|a|``, ``|f|``) is at most this, so every entry of the factors of ``Φ``
#: is at most its square, 1e100, and a product of two such entries (what an interior-point Schur
#: complement or a Cholesky step forms) at most 1e200, far below float64's 1.8e308.
LKF_SCALE = 1e50
_SCALE = Fraction(LKF_SCALE)  # the float itself, so that an entry of exactly 1e50 at h = 1 passes


def _largest_entry(matrix: np.ndarray) -> tuple[Fraction, tuple[int, ...]]:
    """``(max |m_ij|, (i, j))`` exactly (entries may be exact rationals); ``(0, ())`` for an empty matrix."""
    if matrix.size == 0:
        return Fraction(0), ()
    if matrix.dtype == object:
        index = max(np.ndindex(matrix.shape), key=lambda ij: abs(Fraction(matrix[ij])))
    else:
        index = tuple(int(i) for i in np.unravel_index(int(np.argmax(np.abs(matrix))), matrix.shape))
    return abs(Fraction(matrix[index])), index


def _sci(value: Fraction) -> str:
    """``value`` in ``%g`` form, also past float64's range (a product that would overflow is shown, not raised)."""
    try:
        return f"{float(value):g}"
    except OverflowError:
        exponent = math.log10(abs(value.numerator)) - math.log10(value.denominator)
        whole = math.floor(exponent)
        return f"{'-' if value < 0 else ''}{10 ** (exponent - whole):.6g}e+{whole}"


def check_scales(delays: Sequence[tuple[str, float]], in_xdot: Sequence[tuple[str, np.ndarray]],
                 squared: Sequence[tuple[str, np.ndarray]] = ()) -> None:
    """The scale rule of :class:`DelaySystem` on named data; the error names the delay or the entry.

    Parameters
    ----------
    delays : sequence of (field, h)
        Each ``h`` must lie in ``[1/LKF_SCALE, LKF_SCALE]``.
    in_xdot : sequence of (field, matrix)
        Matrices of ``ẋ`` (multiplied by ``h`` in the double-integral term): ``h_max·|a| ≤ LKF_SCALE``.
    squared : sequence of (field, matrix)
        Matrices the S-procedure squares: ``|f| ≤ LKF_SCALE``.

    Examples
    --------
    >>> check_scales([("delays.tau2", 0.35)], [("system.A", np.array([[-1.0, 1e51]]))])
    Traceback (most recent call last):
    ...
    stability.errors.SpecError: system.A[0][1]: 1e+51 in magnitude is too large for the delay h = 0.35 (delays.tau2) (the LKF forms h·|a| = 3.5e+50, which must stay ≤ 1e+50 for its products to be finite in float64)
    """
    for field, h in delays:
        if h > LKF_SCALE:
            raise SpecError(field, f"{h:g} is too large (the LKF forms h² and h·A; h ≤ {LKF_SCALE:g} keeps "
                                   "its products finite in float64)")
        if h < 1 / LKF_SCALE:
            raise SpecError(field, f"{h:g} is too small (the LKF forms 1/h; h ≥ {1 / LKF_SCALE:g} keeps "
                                   "its products finite in float64)")
    if not delays:
        return
    h_field, h = max(delays, key=lambda item: item[1])
    h_max = Fraction(h)
    for field, matrix in in_xdot:
        largest, index = _largest_entry(matrix)
        if h_max * largest > _SCALE:
            raise SpecError(field + "".join(f"[{k}]" for k in index),
                            f"{_sci(largest)} in magnitude is too large for the delay h = {h:g} ({h_field}) (the LKF "
                            f"forms h·|a| = {_sci(h_max * largest)}, which must stay ≤ {LKF_SCALE:g} for its products "
                            "to be finite in float64)")
    for field, matrix in squared:
        largest, index = _largest_entry(matrix)
        if largest > _SCALE:
            raise SpecError(field + "".join(f"[{k}]" for k in index),
                            f"{_sci(largest)} in magnitude is too large (the S-procedure squares it; |f| ≤ {LKF_SCALE:g} "
                            "keeps its products finite in float64)")


def _check_scales(system: "DelaySystem") -> None:
    """:func:`check_scales` on the data of ``system``."""
    # the rows of ẋ = e_ẋ ζ, which the double-integral term multiplies by h²
    in_xdot = [("system.A", system.A0)] + [(f"system.Ad[{i}]", a) for i, a in enumerate(system.A_delayed)]
    # the S-procedure's qᵀq terms, squares of these entries
    squared = []
    if system.uncertainty is not None:
        unc = system.uncertainty
        in_xdot.append(("uncertainty.E", unc.E))
        squared += [("uncertainty.F0", unc.F0)] + [(f"uncertainty.F_delayed[{i}]", f)
                                                   for i, f in enumerate(unc.F_delayed)]
    if system.input_bound is not None:
        bound = system.input_bound
        in_xdot.append(("input.Bw", bound.Bw))
        squared += [("input.G0", bound.G0)] + [(f"input.G_delayed[{i}]", g) for i, g in enumerate(bound.G_delayed)]
    if system.disturbance is not None:
        in_xdot.append(("disturbance.Bd", system.disturbance))
    check_scales([(f"system.h[{i}]", h) for i, h in enumerate(system.delays)], in_xdot, squared)


@dataclass(frozen=True)
class DelaySystem:
    """A linear system with constant delays, eq. (1) of the derivation.

    Parameters
    ----------
    A0 : (n, n) array_like
        Matrix of the undelayed state.
    A_delayed : sequence of (n, n) array_like
        ``A_i``, one per delay.
    delays : sequence of float
        ``h_i > 0``, constant.
    uncertainty : NormBoundedUncertainty, optional
    input_bound : InputBound, optional
    disturbance : (n, r) array_like, optional
        ``B_d`` of an unbounded-energy disturbance ``d`` added to ``ẋ``: the conditions then prove
        ``V̇ + 2αV ≤ γ‖d‖²`` (α from :class:`LKFChoice`, γ a decision variable), i.e. an ultimate bound
        ``V ≤ γ sup‖d‖² / (2α)`` instead of asymptotic stability.

    Raises
    ------
    SpecError
        Naming the field and entry: a non-number (``system.A[0][1]: expected a number, got false``),
        a delay that is not a finite number > 0, or a breach of the scale rule.
    DimensionError
        Shapes that do not fit together.

    Notes
    -----
    **Scale rule.**  The conditions multiply the data: the double-integral term carries
    ``h_i² ẋᵀRẋ`` (products ``h²·a·a'`` of the entries of ``A_0``, ``A_i``, ``E``, ``B_w``, ``B_d``),
    the Legendre terms carry ``1/h_i``, the S-procedure squares the entries of ``F`` and ``G``.
    Each of ``h_i``, ``1/h_i``, ``h_max·|a|`` for every entry ``a`` of a matrix of ``ẋ`` and ``|f|``
    for every entry of ``F_0, F_i, G_0, G_i`` must be at most :data:`LKF_SCALE` (1e50).  Then every
    entry of the factors of ``Φ`` is at most 1e100 and a product of two of them (an interior-point
    Schur complement, a Cholesky step) at most 1e200, far below float64's 1.8e308: a delay of
    ``1e308`` or an entry of ``-1e308`` is refused here, naming it, instead of overflowing inside the
    solver.  Physical data (delays from 1e-9 s to 1e9 s, rates up to 1e30/s) are far inside.

    Examples
    --------
    >>> sys = DelaySystem([[-2, 0], [0, -0.9]], [[[-1, 0], [-1, -1]]], [1.0])
    >>> sys.n, sys.n_delays
    (2, 1)
    >>> DelaySystem([[-2, 0], [0, -0.9]], [[[-1, 0], [-1, -1]]], [1e308])
    Traceback (most recent call last):
    ...
    stability.errors.SpecError: system.h[0]: 1e+308 is too large (the LKF forms h² and h·A; h ≤ 1e+50 keeps its products finite in float64)
    """

    A0: np.ndarray
    A_delayed: tuple[np.ndarray, ...]
    delays: tuple[float, ...]
    uncertainty: NormBoundedUncertainty | None = None
    input_bound: InputBound | None = None
    disturbance: np.ndarray | None = None

    def __post_init__(self) -> None:
        A0 = system_matrix("system.A", self.A0)
        n = A0.shape[0]
        if A0.shape != (n, n):
            raise DimensionError("system.A", f"expected a square matrix, got shape {A0.shape}")
        object.__setattr__(self, "A0", A0)
        delayed = tuple(system_matrix(f"system.Ad[{i}]", a, rows=n, cols=n) for i, a in enumerate(self.A_delayed))
        if not delayed:
            raise SpecError("system.Ad", "expected at least one delayed matrix, got none")
        object.__setattr__(self, "A_delayed", delayed)
        raw = self.delays
        if isinstance(raw, np.ndarray):
            raw = np.atleast_1d(raw).tolist()
        elif not isinstance(raw, (list, tuple)):
            raw = [raw]
        # finite_number, not float(): True or "1" is a bug in the input, not a delay of 1
        delays = tuple(finite_number(h, f"system.h[{i}]", low=0.0) for i, h in enumerate(raw))
        if len(delays) != len(delayed):
            raise DimensionError("system.h", f"expected {len(delayed)} delays (one per Ad), got {len(delays)}")
        object.__setattr__(self, "delays", delays)
        if self.uncertainty is not None:
            unc = self.uncertainty
            if unc.E.shape[0] != n or unc.F0.shape[1] != n:
                raise DimensionError(
                    "uncertainty", f"expected E with {n} rows and F0 with {n} columns, got {unc.E.shape}, {unc.F0.shape}"
                )
            if unc.E.shape[1] != unc.F0.shape[0]:
                raise DimensionError(
                    "uncertainty", f"H is square here: E has {unc.E.shape[1]} columns, F0 {unc.F0.shape[0]} rows"
                )
            if unc.F_delayed and len(unc.F_delayed) != len(delayed):
                raise DimensionError("uncertainty.F_delayed", f"expected {len(delayed)} matrices, got {len(unc.F_delayed)}")
        if self.input_bound is not None:
            bound = self.input_bound
            if bound.Bw.shape[0] != n or bound.G0.shape[1] != n:
                raise DimensionError("input", f"expected Bw with {n} rows and G0 with {n} columns")
            if bound.G_delayed and len(bound.G_delayed) != len(delayed):
                raise DimensionError("input.G_delayed", f"expected {len(delayed)} matrices, got {len(bound.G_delayed)}")
        if self.disturbance is not None:
            object.__setattr__(self, "disturbance", system_matrix("disturbance.Bd", self.disturbance, rows=n))
        _check_scales(self)

    @property
    def n(self) -> int:
        """State dimension."""
        return self.A0.shape[0]

    @property
    def n_delays(self) -> int:
        """Number of delays."""
        return len(self.delays)

    def to_float(self) -> "DelaySystem":
        """The same system with float64 matrices (exact entries rounded to nearest), for simulation
        and plots; certificates are built from the exact system itself."""

        def rounded(matrix: np.ndarray) -> np.ndarray:
            return np.asarray(matrix, dtype=np.float64)

        uncertainty, bound = self.uncertainty, self.input_bound
        if uncertainty is not None:
            uncertainty = replace(uncertainty, E=rounded(uncertainty.E), F0=rounded(uncertainty.F0),
                                  F_delayed=tuple(map(rounded, uncertainty.F_delayed)))
        if bound is not None:
            bound = replace(bound, Bw=rounded(bound.Bw), G0=rounded(bound.G0), G_delayed=tuple(map(rounded, bound.G_delayed)))
        return replace(self, A0=rounded(self.A0), A_delayed=tuple(map(rounded, self.A_delayed)), uncertainty=uncertainty,
                       input_bound=bound, disturbance=None if self.disturbance is None else rounded(self.disturbance))

    def with_delays(self, delays: Sequence[float]) -> "DelaySystem":
        """The same system with other delays."""
        return DelaySystem(self.A0, self.A_delayed, tuple(delays), self.uncertainty, self.input_bound, self.disturbance)


@dataclass(frozen=True)
class LKFChoice:
    """Which functional and integral inequality to use.

    Parameters
    ----------
    inequality : {"jensen", "wirtinger", "bessel-legendre"}
    order : int, optional
        Order ``N`` of the Bessel–Legendre inequality (``N ≥ 0``); fixed to 0
        for Jensen and 1 for Wirtinger.  The quadratic term then carries
        ``N`` Legendre projections per delay.
    decay : float, optional
        Decay rate ``α ≥ 0`` (default 0): the conditions prove ``V̇ + 2αV ≤ γ‖d‖²`` with the
        exponentially weighted functional (derivation lkf.md eq. (10)); with no disturbance, α > 0
        gives ``‖x(t)‖ ≤ c e^{−αt}``.

    Examples
    --------
    >>> LKFChoice("wirtinger").projections
    1
    >>> LKFChoice("bessel-legendre", order=3).label
    'Bessel-Legendre N=3'
    """

    inequality: Literal["jensen", "wirtinger", "bessel-legendre"]
    order: int | None = None
    decay: float = 0.0

    def __post_init__(self) -> None:
        if isinstance(self.decay, bool) or not isinstance(self.decay, (int, float)) or not 0 <= self.decay < np.inf:
            raise SpecError("lkf.decay", f"expected a finite rate ≥ 0, got {self.decay!r}")
        object.__setattr__(self, "decay", float(self.decay))
        if self.inequality not in INEQUALITIES:
            raise SpecError("lkf.inequality", f"expected one of {', '.join(INEQUALITIES)}, got {self.inequality!r}")
        fixed = {"jensen": 0, "wirtinger": 1}
        if self.inequality in fixed:
            if self.order is not None and self.order != fixed[self.inequality]:
                raise SpecError(
                    "lkf.order", f"{self.inequality} has order {fixed[self.inequality]}, got {self.order!r}"
                )
            object.__setattr__(self, "order", fixed[self.inequality])
        elif not isinstance(self.order, int) or isinstance(self.order, bool) or not 0 <= self.order <= 12:
            raise SpecError("lkf.order", f"expected an integer 0 ≤ N ≤ 12 for bessel-legendre, got {self.order!r}")

    @property
    def projections(self) -> int:
        """Number of Legendre projections per delay in ``ξ``."""
        assert self.order is not None
        return self.order

    @property
    def label(self) -> str:
        """Human-readable name."""
        return {"jensen": "Jensen", "wirtinger": "Wirtinger"}.get(self.inequality, f"Bessel-Legendre N={self.order}")


@dataclass(frozen=True)
class BlockStructure:
    """Agent-wise structure of the Lyapunov matrices ``P``, ``S_i``, ``R_i``.

    The state is a stack of groups; group ``g`` is ``count`` copies of a block of ``size``
    components. Each LKF matrix is ``blockdiag_g(I_count ⊗ X̂_tag)``; groups with the same tag share
    ``X̂`` (zhou2025 uses one ``P1`` for both error blocks: two groups, one tag). Networked systems of
    identical agents have Kronecker-structured functionals of this kind; with it the number of
    decision variables no longer grows with the number of agents. Supported for Jensen (order 0).

    Parameters
    ----------
    groups : tuple of (count, size, tag)
    aligned : tuple of (tag, B), optional
        Blocks ``P̂_tag`` of ``P`` constrained to ``P̂ B = B P̄`` (zhou2025's ``P1 B = B P``, the
        constraint behind its change of variables ``V1 = P G1``). They are parametrised losslessly as
        ``P̂ = B X Bᵀ + B⊥ Y B⊥ᵀ`` with ``X, Y ≻ 0`` (``[B B⊥]`` invertible, ``B⊥`` an exact basis of
        the null space of ``Bᵀ``), so the variables are ``P_tag_X`` and ``P_tag_Y``.
    weights : tuple of (tuple of float or None), optional
        One entry per group: positive weights ``w_k`` of its copies, ``X = blockdiag_k(w_k X̂)`` —
        the graph weighting ``diag(q) ⊗ X̂`` that a directed graph needs (identical blocks can be
        infeasible for any gain when ``L11 + L11ᵀ`` is indefinite). The weights are fixed data, read
        as exact binary rationals; ``None`` means all ones.

    Examples
    --------
    >>> BlockStructure(((8, 2, "e"), (8, 2, "e"))).dimension
    32
    """

    groups: tuple[tuple[int, int, str], ...]
    aligned: tuple[tuple[str, np.ndarray], ...] = ()
    weights: tuple[tuple[float, ...] | None, ...] = ()

    def __post_init__(self) -> None:
        groups = tuple((int(c), int(b), str(t)) for c, b, t in self.groups)
        if not groups:
            raise SpecError("lkf.structure", "expected at least one group, got none")
        sizes: dict[str, int] = {}
        for count, size, tag in groups:
            if count < 1 or size < 1:
                raise SpecError("lkf.structure", f"expected positive count and size, got ({count}, {size}, {tag!r})")
            if sizes.setdefault(tag, size) != size:
                raise SpecError("lkf.structure", f"groups sharing tag {tag!r} must have equal block sizes")
        object.__setattr__(self, "groups", groups)
        aligned = []
        for tag, B in self.aligned:
            if tag not in sizes:
                raise SpecError("lkf.structure.aligned", f"unknown tag {tag!r}; expected one of {sorted(sizes)}")
            B = real_matrix("lkf.structure.aligned", B, rows=sizes[tag])
            if np.linalg.matrix_rank(B) != B.shape[1] or B.shape[1] >= B.shape[0]:
                raise SpecError("lkf.structure.aligned", f"expected B with full column rank < {sizes[tag]}, got shape {B.shape}")
            aligned.append((tag, B))
        object.__setattr__(self, "aligned", tuple(aligned))
        weights = tuple(self.weights) or (None,) * len(groups)
        if len(weights) != len(groups):
            raise SpecError("lkf.structure.weights", f"expected {len(groups)} entries (one per group), got {len(weights)}")
        checked = []
        for (count, _, tag), entry in zip(groups, weights):
            if entry is None:
                checked.append(None)
                continue
            values = tuple(float(w) for w in entry)
            if len(values) != count or not all(np.isfinite(w) and w > 0 for w in values):
                raise SpecError("lkf.structure.weights", f"group {tag!r}: expected {count} positive weights, got {entry!r}")
            checked.append(values)
        object.__setattr__(self, "weights", tuple(checked))

    def aligned_basis(self, tag: str) -> tuple[np.ndarray, np.ndarray] | None:
        """``(B, B⊥)`` as exact rational matrices for an aligned tag, else ``None``."""
        for name, B in self.aligned:
            if name == tag:
                return _aligned_basis(B)
        return None

    @property
    def dimension(self) -> int:
        """Total state dimension covered."""
        return sum(count * size for count, size, _ in self.groups)

    @property
    def tags(self) -> tuple[tuple[str, int], ...]:
        """Distinct tags with their block sizes, in first-seen order."""
        seen: dict[str, int] = {}
        for _, size, tag in self.groups:
            seen.setdefault(tag, size)
        return tuple(seen.items())

    def slices(self):
        """``(tag, column slice)`` of every copy of every block."""
        for tag, cols, _ in self.weighted_slices():
            yield tag, cols

    def weighted_slices(self):
        """``(tag, column slice, weight)`` of every copy of every block (weight a Fraction)."""
        offset = 0
        for (count, size, tag), weights in zip(self.groups, self.weights):
            for k in range(count):
                yield tag, slice(offset, offset + size), Fraction(1) if weights is None else Fraction(weights[k])
                offset += size


def _aligned_basis(B: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    # Exact rational null space of Bᵀ (sympy), so P̂ = B X Bᵀ + B⊥ Y B⊥ᵀ is exact in the verifier.
    import sympy

    exact = as_rational(B)
    nullspace = sympy.Matrix(exact.T.tolist()).nullspace()
    perp = np.array([[Fraction(int(sympy.fraction(v)[0]), int(sympy.fraction(v)[1])) for v in vector] for vector in nullspace],
                    dtype=object).T
    return exact, perp


def exp_lower_bound(exponent: float) -> Fraction:
    """A rational ``c ≤ e^{−exponent}`` (``exponent ≥ 0``): ``math.exp`` is within a few ulps, so a
    relative ``2⁻⁴⁰`` below it is a guaranteed lower bound (a smaller factor on the negative integral
    terms only weakens ``V̇``'s bound, so the LMI stays sound)."""
    import math

    if exponent == 0:
        return Fraction(1)
    return Fraction(math.exp(-exponent)) * (1 - Fraction(1, 2**40))


class _Layout:
    """Block positions in ``ζ = col(x, x(t−h_i), Ω^{(i)}_k, w, p)``."""

    def __init__(self, system: DelaySystem, projections: int) -> None:
        n = system.n
        self.n = n
        self.offsets: dict[tuple, tuple[int, int]] = {}
        position = 0

        def add(key: tuple, width: int) -> None:
            nonlocal position
            self.offsets[key] = (position, width)
            position += width

        add(("x",), n)
        for i in range(system.n_delays):
            add(("xh", i), n)
        for i in range(system.n_delays):
            for k in range(projections):
                add(("omega", i, k), n)
        if system.input_bound is not None:
            add(("w",), system.input_bound.Bw.shape[1])
        if system.disturbance is not None:
            add(("d",), system.disturbance.shape[1])
        if system.uncertainty is not None:
            add(("p",), system.uncertainty.E.shape[1])
        self.size = position

    def select(self, key: tuple, coefficient: object = 1) -> np.ndarray:
        """``e_key``: the (width × size) matrix picking a block of ζ, times a coefficient."""
        start, width = self.offsets[key]
        out = rational_zeros(width, self.size)
        for r in range(width):
            out[r, start + r] = Fraction(coefficient)
        return out

    def block(self, key: tuple, matrix: np.ndarray) -> np.ndarray:
        """``M e_key`` for an exact matrix ``M`` whose columns match the block."""
        start, width = self.offsets[key]
        out = rational_zeros(matrix.shape[0], self.size)
        out[:, start : start + width] = matrix
        return out


def _chi(layout: _Layout, i: int, k: int) -> np.ndarray:
    """``χ_k = ∫ ℓ_k ẋ = x − (−1)^k x(t−h) − Σ_{j<k} (2j+1)(1 − (−1)^{k+j}) Ω_j`` (derivation eq. (6))."""
    chi = layout.select(("x",)) - layout.select(("xh", i), (-1) ** k)
    for j in range(k):
        weight = (2 * j + 1) * (1 - (-1) ** (k + j))
        if weight:
            chi = chi - layout.select(("omega", i, j), weight)
    return chi


def _state_map(layout: _Layout, current: np.ndarray, delayed: tuple[np.ndarray, ...]) -> np.ndarray:
    """The map ζ ↦ M0 x(t) + Σ_i M_i x(t − h_i), exact (q = F ζ of the uncertainty, G ζ of the input bound)."""
    out = layout.block(("x",), as_rational(current))
    for i, matrix in enumerate(delayed):
        out = out + layout.block(("xh", i), as_rational(matrix))
    return out


def _xdot_map(system: DelaySystem, layout: _Layout) -> np.ndarray:
    """``e_xdot`` with ``ẋ = e_xdot ζ`` (eq. (1)), exact."""
    e_xdot = _state_map(layout, system.A0, system.A_delayed)
    if system.input_bound is not None:
        e_xdot = e_xdot + layout.block(("w",), as_rational(system.input_bound.Bw))
    if system.disturbance is not None:
        e_xdot = e_xdot + layout.block(("d",), as_rational(system.disturbance))
    if system.uncertainty is not None:
        e_xdot = e_xdot + layout.block(("p",), as_rational(system.uncertainty.E))
    return e_xdot


def _structured_terms(name: str, left: np.ndarray, right: np.ndarray, structure: BlockStructure | None,
                      **options) -> list[Term]:
    """``L X Rᵀ`` for the full matrix X, or Σ over copies ``w_k L_k X̂ R_kᵀ`` when X = blockdiag(w_k X̂),
    with an aligned P block expanded as ``B X Bᵀ + B⊥ Y B⊥ᵀ``."""
    if structure is None:
        return [Term(name, left, right, **options)]
    out = []
    scale = Fraction(options.pop("scale", 1))
    for tag, cols, weight in structure.weighted_slices():
        basis = structure.aligned_basis(tag) if name == "P" else None
        if basis is None:
            out.append(Term(f"{name}_{tag}", left[:, cols], right[:, cols], scale=scale * weight, **options))
        else:
            for suffix, factor in zip(("X", "Y"), basis):
                out.append(Term(f"{name}_{tag}_{suffix}", rational_matmul(left[:, cols], factor),
                                rational_matmul(right[:, cols], factor), scale=scale * weight, **options))
    return out


def build_lkf_conditions(
    system: DelaySystem, choice: LKFChoice, *, structure: BlockStructure | None = None
) -> ConditionSet:
    """Build the LKF stability conditions of ``system`` for ``choice``.

    The result contains ``P ≻ 0``, ``S_i ≻ 0``, ``R_i ≻ 0``, the multipliers
    ``ε > 0`` / ``λ > 0`` when uncertainty or inputs are present, and
    ``Φ ≺ 0`` (derivation eq. (9)).  Each condition's ``meaning`` cites the
    term of ``V̇`` it bounds.  With ``structure`` the Lyapunov matrices are
    block-Kronecker structured (:class:`BlockStructure`); the conditions are
    then on the small blocks ``X̂`` and ``Φ`` is unchanged in form.

    Examples
    --------
    >>> sys = DelaySystem([[-2, 0], [0, -0.9]], [[[-1, 0], [-1, -1]]], [4.0])
    >>> conditions = build_lkf_conditions(sys, LKFChoice("jensen"))
    >>> [c.name for c in conditions.conditions]
    ['P>0', 'S1>0', 'R1>0', 'Phi<0']
    >>> conditions.conditions[-1].size
    4
    """
    layout = _Layout(system, choice.projections)
    n = system.n
    N = choice.projections
    h = [Fraction(value) for value in system.delays]

    e_xdot = _xdot_map(system, layout)  # ẋ = e_xdot ζ (eq. (1))

    # ξ = Π ζ and ξ̇ = Π_d ζ, with h_i Ω̇_k = χ_k (eq. (5)).
    rows = [layout.select(("x",))]
    rows_dot = [e_xdot]
    for i in range(system.n_delays):
        for k in range(N):
            rows.append(layout.select(("omega", i, k)))
            rows_dot.append(_chi(layout, i, k) * (Fraction(1) / h[i]))
    Pi = np.vstack(rows)
    Pi_dot = np.vstack(rows_dot)
    size_xi = Pi.shape[0]

    if structure is not None:
        if N != 0:
            raise SpecError("lkf.structure", f"block structure is supported for order 0 (Jensen) only, got order {N}")
        if structure.dimension != n:
            raise SpecError("lkf.structure", f"expected groups covering the state dimension {n}, got {structure.dimension}")

    variables: list[Variable] = []
    conditions: list[MatrixCondition] = []

    def declare(name: str, size: int, kind: str, what: str) -> None:
        # A decision variable and its positivity condition X ≻ 0 (or x > 0 for a scalar).
        variables.append(Variable(name, size, size, kind))
        conditions.append(
            MatrixCondition(f"{name}>0", size, (Term(name, rational_identity(size), rational_identity(size)),),
                            "positive", what)
        )

    def aligned(name: str, tag: str):
        # (B, B⊥) when the P block of this tag is constrained to P̂ B = B P̄, else None.
        return structure.aligned_basis(tag) if name == "P" and structure is not None else None

    def lyapunov(name: str, size: int, what: str) -> None:
        # Declare P, S_i or R_i (or its structured blocks) with its positivity condition.
        if structure is None:
            parts = ((name, size),)
        else:
            parts = []
            for tag, block in structure.tags:
                basis = aligned(name, tag)
                if basis is None:
                    parts.append((f"{name}_{tag}", block))
                else:  # P̂ = B X Bᵀ + B⊥ Y B⊥ᵀ ≻ 0  ⇔  X ≻ 0, Y ≻ 0
                    parts += [(f"{name}_{tag}_X", basis[0].shape[1]), (f"{name}_{tag}_Y", basis[1].shape[1])]
        for part, block in parts:
            declare(part, block, "symmetric", what)

    def terms(name: str, left: np.ndarray, right: np.ndarray, **options) -> list[Term]:
        return _structured_terms(name, left, right, structure, **options)

    lyapunov("P", size_xi, "V ≥ λmin(P)‖x(t)‖²: positivity of the quadratic term (eq. (3))")
    phi_terms: list[Term] = terms("P", Pi.T, Pi_dot.T, hermitian=True)  # d/dt ξᵀPξ = He(ξᵀ P ξ̇)
    alpha = Fraction(choice.decay)
    if alpha:
        phi_terms += terms("P", Pi.T, Pi.T, scale=2 * alpha)  # + 2α ξᵀPξ (lkf.md eq. (10))
    for i in range(system.n_delays):
        # e^{2α(s−t)} ≥ e^{−2αh_i} on [t−h_i, t]: the weighted integrals lose at most this factor
        weight = exp_lower_bound(2 * choice.decay * system.delays[i])
        S_name, R_name = f"S{i + 1}", f"R{i + 1}"
        lyapunov(S_name, n, f"the single integral term of delay {i + 1} is nonnegative (eq. (3))")
        lyapunov(R_name, n, f"the double integral term of delay {i + 1} is nonnegative (eq. (3))")
        e_x, e_xh = layout.select(("x",)), layout.select(("xh", i))
        phi_terms += terms(S_name, e_x.T, e_x.T)
        phi_terms += terms(S_name, e_xh.T, e_xh.T, scale=-weight)
        phi_terms += terms(R_name, e_xdot.T, e_xdot.T, scale=h[i] ** 2)
        # −h ∫ ẋᵀRẋ ≤ −Σ_{k=0}^{N} (2k+1) χ_kᵀ R χ_k  (Bessel–Legendre, eq. (7)).
        for k in range(N + 1):
            chi = _chi(layout, i, k)
            phi_terms += terms(R_name, chi.T, chi.T, scale=-(2 * k + 1) * weight)

    def s_procedure(name: str, q: np.ndarray, p: np.ndarray, what: str) -> None:
        # ε (qᵀq − pᵀp) ≥ 0 added to V̇ with a scalar multiplier ε > 0 (eq. (8)).
        declare(name, 1, "scalar", what)
        phi_terms.append(Term(name, q.T, q.T))
        phi_terms.append(Term(name, p.T, p.T, scale=-1))

    if system.uncertainty is not None:
        unc = system.uncertainty
        F = _state_map(layout, unc.F0, unc.F_delayed)
        e_p = layout.select(("p",))
        K = unc.repeated
        b = unc.E.shape[1] // K
        if K == 1:
            s_procedure("eps_uncertainty", F, e_p, "S-procedure multiplier of pᵀp ≤ qᵀq, p = H q, ‖H‖ ≤ 1 (eq. (8))")
        elif unc.multiplier == "diagonal":
            # Θ = diag(θ_a): block a alone is a full-block S-procedure with its own scalar.
            for a in range(K):
                rows = list(range(a * b, (a + 1) * b))
                s_procedure(f"theta_uncertainty_{a + 1}", F[rows, :], e_p[rows, :],
                            f"S-procedure multiplier of block {a + 1} of the repeated uncertainty (eq. (8))")
        else:
            # q(Θ⊗I)q − p(Θ⊗I)p with Θ ⊗ I_b written as Σ_r over the r-th component of every block.
            declare("Theta_uncertainty", K, "symmetric",
                    "S-procedure multiplier Θ ⊗ I of the repeated uncertainty I ⊗ Ĥ (eq. (8'))")
            for r in range(b):
                columns = [a * b + r for a in range(K)]
                phi_terms.append(Term("Theta_uncertainty", F.T[:, columns], F.T[:, columns]))
                phi_terms.append(Term("Theta_uncertainty", e_p.T[:, columns], e_p.T[:, columns], scale=-1))
    if system.input_bound is not None:
        bound = system.input_bound
        s_procedure("lambda_input", _state_map(layout, bound.G0, bound.G_delayed), layout.select(("w",)),
                    "S-procedure multiplier of wᵀw ≤ ‖G ζ‖² (eq. (8))")
    if system.disturbance is not None:
        declare("gamma_disturbance", 1, "scalar", "gain of the disturbance in V̇ + 2αV ≤ γ‖d‖² (lkf.md eq. (10))")
        e_d = layout.select(("d",))
        phi_terms.append(Term("gamma_disturbance", e_d.T, e_d.T, scale=-1))

    conditions.append(
        MatrixCondition(
            "Phi<0", layout.size, tuple(phi_terms), "negative",
            f"V̇ ≤ ζᵀΦζ < 0 for ζ ≠ 0 ({choice.label}, derivation eq. (9))",
        )
    )
    if system.disturbance is not None:
        guarantee = (f"guarantee: V̇ + 2αV ≤ γ‖d‖² with α = {choice.decay!r} for the constant delays stored in the "
                     "problem (ultimate bound V ≤ γ sup‖d‖²/(2α))")
    elif choice.decay:
        guarantee = f"guarantee: exponential stability with rate α = {choice.decay!r} for the constant delays stored"
    else:
        guarantee = "guarantee: asymptotic stability for the constant delays stored in the problem"
    notes = (f"LKF with {N} Legendre projection(s) per delay, {choice.label} inequality", guarantee)
    return ConditionSet(tuple(variables), tuple(conditions), notes)


def lyapunov_matrix(values: dict, name: str, size: int, *, structure: BlockStructure | None = None) -> np.ndarray:
    """The full float64 matrix ``P``, ``S_i`` or ``R_i`` of a solution, expanding a block structure.

    Parameters
    ----------
    values : mapping of str to array
        Decision values (as in a certificate's ``decision``).
    name : str
        ``"P"``, ``"S1"``, ``"R2"``, …
    size : int
        Full dimension.
    structure : BlockStructure, optional

    Examples
    --------
    >>> s = BlockStructure(((2, 1, "a"), (1, 1, "b")))
    >>> lyapunov_matrix({"P_a": [[2.0]], "P_b": [[3.0]]}, "P", 3, structure=s).diagonal().tolist()
    [2.0, 2.0, 3.0]
    """
    if structure is None:
        return np.array(values[name], dtype=np.float64).reshape(size, size)
    out = np.zeros((size, size))
    for tag, cols, weight in structure.weighted_slices():
        basis = structure.aligned_basis(tag) if name == "P" else None
        if basis is None:
            block = np.array(values[f"{name}_{tag}"], dtype=np.float64)
        else:
            B, perp = (np.array(b, dtype=np.float64) for b in basis)
            X = np.array(values[f"{name}_{tag}_X"], dtype=np.float64)
            Y = np.array(values[f"{name}_{tag}_Y"], dtype=np.float64)
            block = B @ X @ B.T + perp @ Y @ perp.T
        out[cols, cols] = float(weight) * block
    return out


def multiplier_matrix(values: dict, uncertainty: NormBoundedUncertainty) -> np.ndarray:
    """The S-procedure multiplier on ``p`` (``εI``, ``Θ ⊗ I`` or ``diag(θ_a) ⊗ I``) of a solution."""
    K = uncertainty.repeated
    b = uncertainty.E.shape[1] // K
    if K == 1:
        return float(np.asarray(values["eps_uncertainty"]).ravel()[0]) * np.eye(b)
    if uncertainty.multiplier == "diagonal":
        theta = [float(np.asarray(values[f"theta_uncertainty_{a + 1}"]).ravel()[0]) for a in range(K)]
        return np.kron(np.diag(theta), np.eye(b))
    return np.kron(np.array(values["Theta_uncertainty"], dtype=np.float64), np.eye(b))


def lyapunov_terms(name: str, size: int, *, structure: BlockStructure | None = None, scale: object = 1) -> list[Term]:
    """Terms whose sum is ``scale ·`` the full matrix ``P``, ``S_i`` or ``R_i`` (size × size), for extra
    conditions on a solution such as ``P − ρI ≻ 0``; the same variables as :func:`build_lkf_conditions`.

    Examples
    --------
    >>> from lmi_design.conditions import MatrixCondition, evaluate_float
    >>> s = BlockStructure(((2, 1, "a"),))
    >>> c = MatrixCondition("P", 2, tuple(lyapunov_terms("P", 2, structure=s)), "positive")
    >>> evaluate_float(c, {"P_a": [[3.0]]}).tolist()
    [[3.0, 0.0], [0.0, 3.0]]
    """
    identity = rational_identity(size)
    return _structured_terms(name, identity, identity, structure, scale=scale)
