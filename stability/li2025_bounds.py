r"""li2025's settling-time numbers: the estimator's proved bounds and Theorem 3's (unproved) time.

Pure functions of the gains, shared by the ``formation-uav-ugv`` design (which states what is
proved and records what is not) and its simulation (which measures both):

* :func:`estimator_settling` / :func:`estimator_settling_times`: li2025 (20), (22), (23),
  ``T_ix, T_iy, T_iθ = π m/(2√(C D))`` per estimated coordinate, through
  :func:`stability.settling.symmetric_fixed_time_bound` (li2025 Lemma 1, exact for its comparison
  system).  **Proved**: the implicit estimator makes
  ``ė = −C sig^{1−1/m}(e) − D sig^{1+1/m}(e)`` hold exactly (docs/reconstruction/li2025.md), so
  ``T_s = max{T_ix, T_iy, T_iθ}`` bounds the time by which every estimate equals the leader's
  (the text's "``T_s < max``" should read ``T_s ≤ max``).
* :func:`theorem3_numbers`: ``α``, ``β`` of li2025 (63) and Lemma 3's time with the exponents
  ``(p2+1)/2``, ``(q2+1)/2`` that (58)–(62) give, next to the printed formula.  **Not a proved
  bound** (the design's ``theorem3.t_max_unproved`` record lists why).

Examples
--------
>>> from stability.li2025_problem import LI2025_PROBLEM
>>> {k: round(v, 4) for k, v in estimator_settling_times(LI2025_PROBLEM.uav).items()}
{'x': 2.5651, 'y': 3.1416, 'theta': 1.9335}
>>> n = theorem3_numbers(LI2025_PROBLEM.ugv, 3, 0.5)
>>> round(n.alpha, 4), round(n.beta, 4), round(n.t_max, 3), round(n.t_printed, 3)
(3.7862, 1.5874, 14.344, 7.172)
"""

from __future__ import annotations

import numbers
from dataclasses import dataclass
from typing import Any

from stability._checks import finite_number
from stability.errors import SpecError
from stability.settling import SettlingTime, practical_fixed_time_bound, symmetric_fixed_time_bound

__all__ = ["COORDINATES", "estimator_lemma1_constants", "estimator_settling", "estimator_settling_times",
           "Theorem3Numbers", "theorem3_alpha_beta", "theorem3_numbers"]

#: The estimated coordinates of the leader, in the order of ``UavGains.C`` and ``UavGains.D``.
COORDINATES = ("x", "y", "theta")


def estimator_lemma1_constants(C: float, D: float, m: float) -> tuple[float, float, float]:
    r"""``(a, b, c)`` of li2025 Lemma 1 for one coordinate of the estimator (li2025 (17)–(19)).

    ``V = e²/2`` and ``ė = −C sig^{1−1/m}(e) − D sig^{1+1/m}(e)`` give, with ``k = 1/(2m)`` and
    ``|e| = (2V)^{1/2}``,

    .. math:: \dot V = -C|e|^{2-1/m} - D|e|^{2+1/m} = -C 2^{1-k} V^{1-k} - D 2^{1+k} V^{1+k},

    i.e. Lemma 1's ``V̇ ≤ −a V^c − b V^{2−c}`` with ``a = D 2^{1+k}``, ``b = C 2^{1−k}``,
    ``c = 1 + k`` (``c ∈ (1, 3/2]`` for ``m ≥ 1``).

    Examples
    --------
    >>> estimator_lemma1_constants(2.0, 0.5, 2.0)
    (1.189207115002721, 3.363585661014858, 1.25)
    """
    C, D = finite_number(C, "C", low=0.0), finite_number(D, "D", low=0.0)
    # m ≥ 1: below 1 the power 1 − 1/m is negative (singular at e = 0), see li2025.md
    m = finite_number(m, "m", low=1.0, low_open=False)
    k = 1.0 / (2.0 * m)
    return D * 2.0 ** (1.0 + k), C * 2.0 ** (1.0 - k), 1.0 + k


def estimator_settling(uav: Any) -> dict[str, SettlingTime]:
    """Lemma 1's settling time of each estimated coordinate, ``{"x", "y", "theta"} → SettlingTime``.

    ``uav`` is a :class:`~stability.li2025_problem.UavGains` (``C``, ``D`` per coordinate, ``m``).
    Each bound is ``π m/(2√(C D))`` (``ab = 4CD``, ``c − 1 = 1/(2m)``) and equals the comparison
    system's exact time from ``e(0) = ∞`` (``conservatism == 1``).

    Examples
    --------
    >>> from stability.li2025_problem import UavGains
    >>> import math
    >>> r = estimator_settling(UavGains())["y"]
    >>> round(r.bound, 12) == round(math.pi, 12), round(r.conservatism, 12)
    (True, 1.0)
    """
    out = {}
    for name, C, D in zip(COORDINATES, uav.C, uav.D):
        try:
            a, b, c = estimator_lemma1_constants(C, D, uav.m)
        except SpecError as error:  # name the coordinate: C[0] is C_x
            raise SpecError(f"uav.{error.field}[{name}]", error.message) from None
        out[name] = symmetric_fixed_time_bound(a, b, c)
    return out


def estimator_settling_times(uav: Any) -> dict[str, float]:
    """``{"x": T_ix, "y": T_iy, "theta": T_iθ}`` [s], li2025 (20), (22), (23); ``T_s`` is their maximum.

    Examples
    --------
    >>> from stability.li2025_problem import UavGains
    >>> import math
    >>> times = estimator_settling_times(UavGains(C=(1.0, 1.0, 1.0), D=(1.0, 4.0, 1.0), m=1.0))
    >>> {k: round(v / math.pi, 12) for k, v in times.items()}
    {'x': 0.5, 'y': 0.25, 'theta': 0.5}
    """
    return {name: r.bound for name, r in estimator_settling(uav).items()}


def theorem3_alpha_beta(alpha2: float, beta2: float, p2: float, q2: float, n_components: int) -> tuple[float, float]:
    r"""``α``, ``β`` of li2025 (63) for the sliding variables' part of ``V3``.

    With ``N = n_components`` scalar sliding variables ``s_ij`` (``2n`` for ``n`` planar UGVs) and
    ``V_s = ½ Σ s_ij²`` (the ``s`` part of ``V3``, (52)), the controller's terms give in (57)
    ``−α2 Σ|s_ij|^{p2+1} − β2 Σ|s_ij|^{q2+1}``.  Lemma 4 with ``x_k = s_ij²``:

    * ``P = (p2+1)/2 > 1``: ``Σ x_k^P ≥ N^{1−P} (Σ x_k)^P``, ``N^{1−P} = N^{(1−p2)/2}`` ((58)'s
      ``m^{(1−p2)/2}``);
    * ``Q = (q2+1)/2 ∈ (0, 1)``: ``Σ x_k^Q ≥ (Σ x_k)^Q``;

    and ``Σ x_k = 2V_s``, so ``(Σ x_k)^P = 2^P V_s^P``.  Hence
    ``V̇ ≤ −α V_s^P − β V_s^Q + (the rest of (62))`` with

    .. math:: \alpha = \alpha_2\, N^{(1-p_2)/2}\, 2^{(p_2+1)/2}, \qquad \beta = \beta_2\, 2^{(q_2+1)/2}.

    These multiply ``V_s`` only: (62) gives no ``V^P``, ``V^Q`` term for the ``ϕ̂`` part of ``V3``
    (only ``−K1 μ_g τ ϕ̂²``) and one for the ``ς̃`` part whose coefficient depends on the proof's free
    ``o_i > 1/2``, so (63) in ``V3`` does not follow with them.

    Examples
    --------
    >>> a, b = theorem3_alpha_beta(2.0, 1.0, 1.1, 1 / 3, 6)
    >>> round(a, 6), round(b, 6)
    (3.786203, 1.587401)
    """
    alpha2, beta2 = finite_number(alpha2, "alpha2", low=0.0), finite_number(beta2, "beta2", low=0.0)
    p2 = finite_number(p2, "p2", low=1.0)
    q2 = finite_number(q2, "q2", low=0.0, high=1.0)
    n = _positive_int(n_components, "n_components")
    return alpha2 * n ** ((1.0 - p2) / 2.0) * 2.0 ** ((p2 + 1.0) / 2.0), beta2 * 2.0 ** ((q2 + 1.0) / 2.0)


def _positive_int(value: Any, name: str) -> int:
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or value < 1:
        raise SpecError(name, f"expected an integer >= 1, got {value!r}")
    return int(value)


@dataclass(frozen=True)
class Theorem3Numbers:
    """Theorem 3's numbers for one set of UGV gains: **not a proved bound** (module docstring).

    Attributes
    ----------
    alpha, beta : float
        (63)'s constants for the sliding variables' part of ``V3`` (:func:`theorem3_alpha_beta`).
    p, q : float
        Lemma 3's exponents as (58)–(62) give them: ``(p2+1)/2 > 1`` and ``(q2+1)/2 ∈ (0, 1)``.
    varpi : float
        Lemma 3's ``ϖ ∈ (0, 1)`` (not in the paper's tables; ours).
    n_ugv, n_components : int
        The UGVs and their scalar sliding variables (``2 n_ugv``, Lemma 4's dimension).
    t_max : float
        Lemma 3's time with ``p``, ``q``: ``2/(αϖ(p2−1)) + 2/(βϖ(1−q2))`` [s].
    t_printed : float
        The printed ``T3 = 1/(αϖ(p2−1)) + 1/(βϖ(1−q2))`` with the same ``α``, ``β`` (Lemma 3 with
        ``p2``, ``q2`` in place of ``p``, ``q``): half of ``t_max``.
    settling : SettlingTime
        :func:`~stability.settling.practical_fixed_time_bound` with ``a = β``, ``b = α``, split
        ``"both"``; its ``c`` is 0 because ``ζ`` is not a constant (the time does not depend on it,
        the residual set does, so no residual is stated).
    """

    alpha: float
    beta: float
    p: float
    q: float
    varpi: float
    n_ugv: int
    n_components: int
    t_max: float
    t_printed: float
    settling: SettlingTime

    def to_dict(self) -> dict:
        """JSON form (``settling`` as its inequality and source)."""
        return {"alpha": self.alpha, "beta": self.beta, "p": self.p, "q": self.q, "varpi": self.varpi,
                "n_ugv": self.n_ugv, "n_components": self.n_components, "t_max": self.t_max,
                "t_printed": self.t_printed, "inequality": self.settling.inequality, "source": self.settling.source}


def theorem3_numbers(ugv: Any, n_ugv: int, varpi: float) -> Theorem3Numbers:
    """``α``, ``β`` and Lemma 3's time for li2025 Theorem 3 (a :class:`~stability.li2025_problem.UgvGains`).

    Raises
    ------
    SpecError
        ``n_ugv`` not an integer ``≥ 1``, ``varpi ∉ (0, 1)``, or a gain out of range.

    Examples
    --------
    >>> from stability.li2025_problem import UgvGains
    >>> n = theorem3_numbers(UgvGains(), 3, 0.5)
    >>> n.p, round(n.q, 12), n.n_components, round(n.t_max / n.t_printed, 12)
    (1.05, 0.666666666667, 6, 2.0)
    >>> theorem3_numbers(UgvGains(), 3, 1.0)
    Traceback (most recent call last):
    ...
    stability.errors.SpecError: varpi: expected a finite number in (0, 1), got 1.0
    """
    n_ugv = _positive_int(n_ugv, "n_ugv")
    varpi = finite_number(varpi, "varpi", low=0.0, high=1.0)
    alpha, beta = theorem3_alpha_beta(ugv.alpha2, ugv.beta2, ugv.p2, ugv.q2, 2 * n_ugv)
    p, q = (ugv.p2 + 1.0) / 2.0, (ugv.q2 + 1.0) / 2.0
    # li2025's p > 1 > q is Lemma 3's (α, p) on the super-linear side: a = β with the sub-linear q
    settling = practical_fixed_time_bound(beta, alpha, q, p, 0.0, theta=varpi, split="both")
    printed = 1.0 / (alpha * varpi * (ugv.p2 - 1.0)) + 1.0 / (beta * varpi * (1.0 - ugv.q2))
    return Theorem3Numbers(alpha, beta, p, q, varpi, n_ugv, 2 * n_ugv, settling.bound, printed, settling)
