r"""Input saturation and its smooth approximation (wu2025 (3)–(4)).

An actuator that saturates at ``ε̄`` applies ``sat(ε) = ε`` for ``|ε| ≤ ε̄`` and ``ε̄ sign ε`` beyond
(:func:`saturate`). wu2025 writes it as a smooth part plus a bounded gap,

.. math:: \operatorname{sat}(\epsilon) = \kappa(\epsilon) + \Delta(\epsilon), \qquad
          \kappa(\epsilon) = \bar\epsilon \tanh(\epsilon/\bar\epsilon), \qquad
          |\Delta(\epsilon)| \le \bar\epsilon\,(1 - \tanh 1),

so the design sees the differentiable ``κ`` and treats ``Δ`` as a bounded disturbance
(:func:`smooth_saturation`, :func:`saturation_gap`, :func:`saturation_gap_bound`). The bound is
attained at ``|ε| = ε̄``: there ``Δ = ε̄ − ε̄ tanh 1``; inside, ``ε − ε̄ tanh(ε/ε̄)`` grows with ``|ε|``;
beyond, ``ε̄(1 − tanh(|ε|/ε̄))`` decreases to 0.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from stability._checks import finite_number

__all__ = ["saturate", "smooth_saturation", "saturation_gap", "saturation_gap_bound"]


def saturate(value: ArrayLike, bound: float) -> np.ndarray:
    """``sat(ε)`` of wu2025 (3): ``ε`` clipped to ``[−ε̄, ε̄]``, ``ε̄ > 0``.

    Examples
    --------
    >>> saturate([-80.0, 10.0, 60.0], 50.0).tolist()
    [-50.0, 10.0, 50.0]
    """
    bound = finite_number(bound, "bound", low=0.0)
    return np.clip(np.asarray(value, dtype=float), -bound, bound)


def smooth_saturation(value: ArrayLike, bound: float) -> np.ndarray:
    """``κ(ε) = ε̄ tanh(ε/ε̄)`` of wu2025 (4).

    Examples
    --------
    >>> round(float(smooth_saturation(50.0, 50.0)), 4)  # ε̄ tanh 1
    38.0797
    """
    bound = finite_number(bound, "bound", low=0.0)
    return bound * np.tanh(np.asarray(value, dtype=float) / bound)


def saturation_gap(value: ArrayLike, bound: float) -> np.ndarray:
    """``Δ(ε) = sat(ε) − κ(ε)`` of wu2025 (4)."""
    return saturate(value, bound) - smooth_saturation(value, bound)


def saturation_gap_bound(bound: float) -> float:
    """``Δ̄ = ε̄(1 − tanh 1)``, the largest ``|Δ(ε)|`` (attained at ``|ε| = ε̄``).

    Examples
    --------
    >>> round(saturation_gap_bound(50.0), 4)
    11.9203
    """
    bound = finite_number(bound, "bound", low=0.0)
    return bound * (1.0 - math.tanh(1.0))
