r"""wu2025's quadrotor attitude dynamics (1)–(2) and the leader, on any leading axes.

Follower ``i``'s Euler angles ``L_1 = (φ, θ, ψ)`` and rates ``L_2`` obey (2):

.. math:: \dot L_1 = L_2, \qquad \dot L_2 = F(L_2) + J + W(t),

.. math:: F = \Bigl(\frac{\dotθ\dotψ(O_y − O_z) − Q_φ\dotφ}{O_x},\
          \frac{\dotφ\dotψ(O_z − O_x) − Q_θ\dotθ}{O_y},\
          \frac{\dotφ\dotθ(O_x − O_y) − Q_ψ\dotψ}{O_z}\Bigr),

``J = sat(ϵ)`` the saturated input (3) per unit inertia (``J = H/O``) and ``W`` the disturbance
(§4 gives it per unit inertia: ``W_φ = 0.3 cos(πt/9)``, …). The text prints the damping term of
the second row as "``θ̇ Q θ i , y``": a lost fraction bar, read as ``Q_θ θ̇ / O_y`` like the
other rows (docs/reconstruction/wu2025.md).

The leader (Assumption 2) is a known trajectory ``y_0(t)`` with two known derivatives
(:func:`leader_signals`).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from sims.saturation import saturate
from stability._checks import finite_number
from stability.errors import DimensionError
from stability.wu2025_parameters import AttitudeModel, SinusoidSum

__all__ = ["coupling", "attitude_acceleration", "leader_signals", "AttitudePlant"]


class AttitudePlant:
    """(2)–(3) for one model and saturation, constants precomputed: what the loop calls at every stage.

    The constants come tiled to the shape of the rates (cached per shape), so that the products
    need no broadcasting; the arithmetic is :func:`coupling`'s, operation for operation.

    Examples
    --------
    >>> from stability.wu2025_parameters import WU2025_MODEL
    >>> plant = AttitudePlant(WU2025_MODEL, 50.0)
    >>> rates = np.zeros(3)
    >>> plant.acceleration(rates, plant.saturate(np.array([80.0, -1.0, 0.0])), plant.disturbance(np.array([0.0]))[0])
    array([50.3, -1. ,  0.3])
    """

    def __init__(self, model: AttitudeModel, saturation: float) -> None:
        self.model = model
        self.saturation = finite_number(saturation, "saturation", low=0.0)
        self._bounds = np.array(-self.saturation), np.array(self.saturation)
        ox, oy, oz = model.inertia
        # F_α = L̇_β L̇_γ (O_β − O_γ)/O_α − Q_α L̇_α/O_α with (α, β, γ) cyclic: one gather per factor
        self._left, self._right = np.array([1, 0, 0]), np.array([2, 2, 1])
        self._constants = np.array([[oy - oz, oz - ox, ox - oy], model.inertia, model.damping])
        self._tiled: dict[tuple[int, ...], np.ndarray] = {}

    def coupling(self, rates: np.ndarray) -> np.ndarray:
        """``F(L_2)``, rates (..., 3) (no validation: see :func:`coupling`)."""
        tiled = self._tiled.get(rates.shape)
        if tiled is None:
            tiled = self._tiled[rates.shape] = np.ascontiguousarray(
                np.broadcast_to(self._constants.reshape(3, *(1,) * (rates.ndim - 1), 3), (3, *rates.shape)))
        gyro, inertia, damping = tiled
        rates = np.ascontiguousarray(rates)   # a view of the loop's state: one copy beats three strided reads
        return rates.take(self._left, axis=-1) * rates.take(self._right, axis=-1) * gyro / inertia \
            - damping * rates / inertia

    def saturate(self, command: np.ndarray) -> np.ndarray:
        """``sat(ϵ)`` (3); the loop calls it once per step, the held command being constant in between."""
        # np.minimum/np.maximum: np.clip's own bits, without its wrapper's cost
        return np.minimum(np.maximum(command, self._bounds[0]), self._bounds[1])

    def disturbance(self, times: np.ndarray, shape: tuple[int, ...] = (3,)) -> np.ndarray:
        """``W(t)``, (K, *shape) for times (K,) (``shape`` ends in the 3 axes; ``W`` is the same along the rest)."""
        w = np.stack([w(times) for w in self.model.disturbance], axis=-1)
        return np.ascontiguousarray(np.broadcast_to(w.reshape(len(w), *(1,) * (len(shape) - 1), 3), (len(w), *shape)))

    def acceleration(self, rates: np.ndarray, saturated: np.ndarray, disturbance: np.ndarray) -> np.ndarray:
        """``L̈ = F(L_2) + sat(ϵ) + W`` from the saturated command and ``W(t)``."""
        return self.coupling(rates) + saturated + disturbance


def coupling(model: AttitudeModel, rates: ArrayLike) -> np.ndarray:
    """``F(L_2)`` of (2): gyroscopic coupling and damping per unit inertia, shape of ``rates`` (..., 3).

    Examples
    --------
    >>> from stability.wu2025_parameters import WU2025_MODEL
    >>> coupling(WU2025_MODEL, [1.0, 0.0, 0.0]).round(4).tolist()  # damping only: −Q φ̇ / O_x
    [-7.3171, 0.0, 0.0]
    """
    rates = np.asarray(rates, dtype=float)
    if rates.shape[-1:] != (3,):
        raise DimensionError("rates", f"expected shape (..., 3) (φ̇, θ̇, ψ̇ last), got {rates.shape}")
    return AttitudePlant(model, 1.0).coupling(rates)


def attitude_acceleration(model: AttitudeModel, t: float, rates: ArrayLike, command: ArrayLike,
                          saturation: float) -> np.ndarray:
    """``L̈ = F(L_2) + sat(ϵ) + W(t)`` of (2)–(3), for rates and commands of shape (..., 3).

    Examples
    --------
    >>> from stability.wu2025_parameters import WU2025_MODEL
    >>> attitude_acceleration(WU2025_MODEL, 0.0, [0.0, 0.0, 0.0], [80.0, -1.0, 0.0], 50.0).round(3).tolist()
    [50.3, -1.0, 0.3]
    """
    disturbance = np.array([float(w(t)) for w in model.disturbance])
    return coupling(model, rates) + saturate(command, saturation) + disturbance


def leader_signals(leader: tuple[SinusoidSum, SinusoidSum, SinusoidSum], t: ArrayLike) -> np.ndarray:
    """``(y_0, ẏ_0, ÿ_0)`` at ``t``, shape (3, 3, ...): derivative order × axis.

    Examples
    --------
    >>> from stability.wu2025_parameters import WU2025_LEADER
    >>> leader_signals(WU2025_LEADER, 0.0).round(3).tolist()
    [[0.0, 0.6, 0.4], [0.8, 0.0, 0.0], [0.0, -2.4, -0.9]]
    """
    return np.array([[f.derivative(t, k) for f in leader] for k in range(3)])
