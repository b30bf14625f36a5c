r"""When the quadrotors' commands are updated: self-triggered (wu2025 (35)–(36)), event-triggered, periodic.

Between two executions the applied command is held, ``ϵ(t) = ϵ*(t_m)`` (35). Three rules decide
the executions of each channel (follower ``i``, axis ``α``) separately:

* :class:`SelfTriggered`, wu2025 (36): at an execution the controller computes the *next* one,
  ``t_{m+1} = t_m + (g tanh(ϵ(t_m)) + ḡ)/max{Ϝ, |ϵ̇*(t_m)|}``, from current information only: no
  monitoring in between. The interval lies in ``[(ḡ − g)/max{Ϝ, |ϵ̇*|}, (g + ḡ)/Ϝ]``, positive while
  ``ϵ̇*`` is bounded (Zeno-free). ``ϵ̇*(t_m)`` is the backward difference of ``ϵ*`` over one
  integration step (the controller samples its sensors twice: at ``t_m − dt`` and ``t_m``);
* :class:`RelativeThreshold`, the relative-threshold event trigger of wu2025's ref. [44] (Xing et
  al.'s rule): an execution whenever ``|ϵ*(t) − ϵ(t)| ≥ δ|ϵ(t)| + m₁``, which needs ``ϵ*``
  monitored continuously (here at every integration step);
* :class:`TimeTriggered`: every integration step (the paper's TTM: ``20 001`` updates in 20 s at
  ``dt = 1 ms``).

Executions happen on the integration grid: a computed time ``t_{m+1}`` is served at the first
grid node at or after it, so a computed interval below ``dt`` is realised as ``dt`` (the run
reports both).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from stability._checks import finite_number
from stability.errors import SpecError

__all__ = ["SelfTriggered", "RelativeThreshold", "TimeTriggered", "TriggerRule"]


@dataclass(frozen=True, kw_only=True)
class SelfTriggered:
    """wu2025 (36): the next execution from the current command and its rate.

    Parameters
    ----------
    g, g_bar, Fv : float
        ``0 < g < 1``, ``ḡ > g`` (so the interval stays positive for negative commands), ``Ϝ > 0``.

    Examples
    --------
    >>> rule = SelfTriggered(g=0.1, g_bar=0.5, Fv=10.0)
    >>> rule.interval(np.array([100.0, -100.0, 0.0]), np.array([0.0, 0.0, 60.0])).round(4).tolist()
    [0.06, 0.04, 0.0083]
    >>> rule.longest, rule.shortest(sup_rate=60.0)
    (0.06, 0.006666666666666667)
    """

    g: float
    g_bar: float
    Fv: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "g", finite_number(self.g, "g", low=0.0, high=1.0))
        object.__setattr__(self, "g_bar", finite_number(self.g_bar, "g_bar", low=0.0))
        object.__setattr__(self, "Fv", finite_number(self.Fv, "Fv", low=0.0))
        if self.g_bar <= self.g:
            raise SpecError("g_bar", f"expected g_bar > g = {self.g:g} (a positive interval in (36)), got {self.g_bar:g}")

    def interval(self, command: np.ndarray, command_rate: np.ndarray) -> np.ndarray:
        """``(g tanh(ϵ) + ḡ)/max{Ϝ, |ϵ̇*|}``, elementwise."""
        return (self.g * np.tanh(command) + self.g_bar) / np.maximum(self.Fv, np.abs(command_rate))

    @property
    def longest(self) -> float:
        """``(g + ḡ)/Ϝ``: no interval is longer."""
        return (self.g + self.g_bar) / self.Fv

    def shortest(self, *, sup_rate: float) -> float:
        """``(ḡ − g)/max{Ϝ, sup|ϵ̇*|}``: no interval is shorter while ``|ϵ̇*| ≤ sup_rate``."""
        return (self.g_bar - self.g) / max(self.Fv, sup_rate)


@dataclass(frozen=True, kw_only=True)
class RelativeThreshold:
    """Event trigger ``|ϵ* − ϵ| ≥ δ|ϵ| + m₁`` (wu2025's ref. [44]).

    Examples
    --------
    >>> RelativeThreshold(delta=0.1, m1=0.6).fires(np.array([10.0, 10.0]), np.array([8.0, 9.5])).tolist()
    [True, False]
    """

    delta: float
    m1: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "delta", finite_number(self.delta, "delta", low=0.0, high=1.0))
        object.__setattr__(self, "m1", finite_number(self.m1, "m1", low=0.0))

    def fires(self, command: np.ndarray, held: np.ndarray) -> np.ndarray:
        """Which channels execute now."""
        return np.abs(command - held) >= self.delta * np.abs(held) + self.m1


@dataclass(frozen=True)
class TimeTriggered:
    """An execution at every integration step (the paper's TTM)."""

    def fires(self, command: np.ndarray, held: np.ndarray) -> np.ndarray:
        """All channels, always."""
        return np.ones(np.shape(command), dtype=bool)


TriggerRule = SelfTriggered | RelativeThreshold | TimeTriggered
