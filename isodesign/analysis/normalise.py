"""Normalisation of the operational terms by the torque bounds (docs/method.md, *Normalisation by the torque bounds*).

With half-width ``h = (upper - lower) / 2`` and centre ``c = (upper + lower) / 2`` the
normalised torque ``(tau - c) / h`` lies in ``[-1, 1]^n``; asymmetric bounds therefore shift
the centre exactly as gravity does.

.. math::

    E_v = R_{:, 0:3} / h, \\quad E_\\omega = R_{:, 3:6} / h, \\quad
    \\tilde g = (g - c) / h, \\quad M_i = \\hat M_i / h_i,

    s^+ = 1 - \\tilde g, \\qquad s^- = 1 + \\tilde g.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from isodesign.dynamics.terms import BoolArray, ConfigurationBatch, FloatArray, OperationalTerms
from isodesign.errors import ConfigError


@dataclass(frozen=True, eq=False)
class NormalisedTerms(ConfigurationBatch):
    """Operational terms divided by the torque half-widths, batched over N configurations.

    Attributes:
        q: (N, n) configurations [rad].
        half_width: (N, n) torque half-width ``h`` [N*m].
        centre: (N, n) torque centre ``c`` [N*m].
        linear: (N, n, 3) ``E_v`` [1/(m/s^2)].
        angular: (N, n, 3) ``E_w`` [1/(rad/s^2)].
        gravity: (N, n) ``g_tilde`` [-].
        unscaled_velocity_forms: (N, n, 6, 6) symmetric ``Mhat_i`` [N*m per unit squared
            speed], kept un-divided: scaling 10^5 x 216 numbers per variant costs more than the
            eigenvalues, which scale with ``1/h_i`` anyway. ``velocity_forms`` gives ``M_i``.
        slack_upper: (N, n) ``1 - g_tilde`` [-].
        slack_lower: (N, n) ``1 + g_tilde`` [-].
        jacobian_conditioning: (N,) ``sigma_min(J) / sigma_max(J)``.
        singular: (N,) kinematically singular configurations (their arrays are NaN).
    """

    q: FloatArray
    half_width: FloatArray
    centre: FloatArray
    linear: FloatArray
    angular: FloatArray
    gravity: FloatArray
    unscaled_velocity_forms: FloatArray
    slack_upper: FloatArray
    slack_lower: FloatArray
    jacobian_conditioning: FloatArray
    singular: BoolArray

    @cached_property
    def velocity_forms(self) -> FloatArray:
        """(N, n, 6, 6) symmetric ``M_i = Mhat_i / h_i`` (per unit squared operational speed)."""
        return self.unscaled_velocity_forms / self.half_width[:, :, None, None]

    @property
    def slack(self) -> FloatArray:
        """(N, n) ``min(s+, s-)``: the slack of the nearer face [-]."""
        return np.minimum(self.slack_upper, self.slack_lower)

    def take(self, index: int | slice | np.ndarray) -> NormalisedTerms:
        """The subset of configurations selected by ``index`` (an int keeps a batch of one)."""
        select = [index] if isinstance(index, int | np.integer) else index
        return NormalisedTerms(
            **{name: getattr(self, name)[select] for name in self.__dataclass_fields__}
        )


def torque_bounds(
    lower: FloatArray, upper: FloatArray, count: int, dof: int
) -> tuple[FloatArray, FloatArray]:
    """``lower`` and ``upper`` broadcast to (count, dof) and validated.

    Raises:
        ConfigError: Shapes do not broadcast, a bound is not finite, or ``lower >= upper``.
    """
    try:
        low = np.broadcast_to(np.asarray(lower, dtype=float), (count, dof))
        high = np.broadcast_to(np.asarray(upper, dtype=float), (count, dof))
    except ValueError as error:
        raise ConfigError(
            f"torque bounds of shape {np.shape(lower)} and {np.shape(upper)} do not fit "
            f"{count} configurations of {dof} joints",
            key="torque_bounds",
        ) from error
    if not (np.all(np.isfinite(low)) and np.all(np.isfinite(high))):
        raise ConfigError("torque bounds must be finite", key="torque_bounds")
    bad = np.argwhere(low >= high)
    if bad.size:
        joint = int(bad[0, 1]) + 1
        raise ConfigError(
            f"torque lower bound must be below the upper bound (joint {joint}: "
            f"{low[tuple(bad[0])]:g} >= {high[tuple(bad[0])]:g})",
            key="torque_bounds",
        )
    return low, high


def normalise(op: OperationalTerms, lower: FloatArray, upper: FloatArray) -> NormalisedTerms:
    """Divide the operational terms by the torque bounds.

    Args:
        op: Un-normalised operational terms at N configurations.
        lower: Joint-side lower torque bounds [N*m], shape (n,) or (N, n).
        upper: Joint-side upper torque bounds [N*m], shape (n,) or (N, n).

    Returns:
        The :class:`NormalisedTerms`.

    Raises:
        ConfigError: Bounds of the wrong shape, not finite or with ``lower >= upper``.
    """
    low, high = torque_bounds(lower, upper, op.count, op.dof)
    half_width = 0.5 * (high - low)
    centre = 0.5 * (high + low)
    scale = 1.0 / half_width
    gravity = (op.gravity - centre) * scale
    return NormalisedTerms(
        q=op.q,
        half_width=half_width,
        centre=centre,
        linear=op.reflected[:, :, :3] * scale[:, :, None],
        angular=op.reflected[:, :, 3:] * scale[:, :, None],
        gravity=gravity,
        unscaled_velocity_forms=op.velocity_forms,
        slack_upper=1.0 - gravity,
        slack_lower=1.0 + gravity,
        jacobian_conditioning=op.jacobian_conditioning,
        singular=op.singular,
    )
