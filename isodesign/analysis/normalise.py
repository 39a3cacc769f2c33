"""Normalisation of the faces by the torque bounds (the paper's eq. 12, generalised).

With half-width ``h = (upper - lower) / 2`` and centre ``c = (upper + lower) / 2`` the
normalised torque ``(tau - c) / h`` lies in ``[-1, 1]^n``; asymmetric bounds therefore shift
the centre exactly as gravity does. Each face pair of :class:`~isodesign.analysis.faces.Faces`
is divided by its support ``sigma = sum_k |c_k| h_k`` (``sigma = h_i`` for face i of a
non-redundant arm):

.. math::

    e_v = h_v / \\sigma, \\quad e_\\omega = h_\\omega / \\sigma, \\quad
    \\tilde g = (h \\cdot B g - \\textstyle\\sum_k c_k c_{\\tau,k}) / \\sigma, \\quad
    M = \\hat M / \\sigma, \\qquad s^+ = 1 - \\tilde g, \\quad s^- = 1 + \\tilde g.

For m = n these are the rows of ``E_v = R[:, v] / h``, ``E_w = R[:, w] / h``.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from isodesign.analysis.faces import Faces, as_faces
from isodesign.arrays import BoolArray, FloatArray
from isodesign.description.task import Task
from isodesign.dynamics.terms import ConfigurationBatch, OperationalTerms
from isodesign.errors import ConfigError


@dataclass(frozen=True, eq=False)
class NormalisedTerms(ConfigurationBatch):
    """The F face pairs divided by their torque support, batched over N configurations.

    For a non-redundant arm face i is actuator i (F = n) and the rows are those of the paper's
    ``E_v``, ``E_w``; see :mod:`isodesign.analysis.faces` for the general case.

    Attributes:
        q: (N, n) configurations [rad].
        half_width: (N, n) torque half-width ``h`` [N*m].
        centre: (N, n) torque centre ``c`` [N*m].
        support: (N, F) each face's support ``sigma`` [N*m] (``half_width`` when m = n).
        linear: (N, F, m_v) face normals ``e_v`` [1/(m/s^2)] (rows of ``E_v`` when m = n).
        angular: (N, F, m_w) ``e_w`` [1/(rad/s^2)].
        gravity: (N, F) ``g_tilde`` [-].
        unscaled_velocity_forms: (N, F, m, m) symmetric ``Mhat`` [N*m per unit squared
            speed], kept un-divided: scaling 10^5 x 216 numbers per variant costs more than the
            eigenvalues, which scale with ``1/sigma`` anyway. ``velocity_forms`` gives ``M``.
        slack_upper: (N, F) ``1 - g_tilde`` [-].
        slack_lower: (N, F) ``1 + g_tilde`` [-].
        jacobian_conditioning: (N,) ``sigma_min(J_t) / sigma_max(J_t)``.
        singular: (N,) kinematically singular configurations (their arrays are NaN).
        torque_linear: (N, n, m_v) ``E_v = N J_t^T Lambda_t`` over the linear components, whose
            condition number is reported (the same array as ``linear`` when m = n).
        torque_angular: (N, n, m_w) ``E_w``.
        joints: Per face, the actuators it saturates (from 1).
        task: The task.
    """

    q: FloatArray
    half_width: FloatArray
    centre: FloatArray
    support: FloatArray
    linear: FloatArray
    angular: FloatArray
    gravity: FloatArray
    unscaled_velocity_forms: FloatArray
    slack_upper: FloatArray
    slack_lower: FloatArray
    jacobian_conditioning: FloatArray
    singular: BoolArray
    torque_linear: FloatArray
    torque_angular: FloatArray
    joints: tuple[tuple[int, ...], ...]
    task: Task

    @cached_property
    def velocity_forms(self) -> FloatArray:
        """(N, F, m, m) symmetric ``M = Mhat / sigma`` (per unit squared operational speed)."""
        return self.per_support(self.unscaled_velocity_forms)

    def per_support(self, values: FloatArray) -> FloatArray:
        """(N, F, ...) per-face ``values`` divided by the face's support ``sigma``.

        An absent face (a degenerate subset: zero normal and coupling, so ``sigma = 0`` and
        every value 0) stays 0, as its slack is infinite: it limits nothing.
        """
        support = self.support.reshape(self.support.shape + (1,) * (values.ndim - 2))
        if self._every_face_present:
            return values / support
        out = np.zeros(np.broadcast_shapes(values.shape, support.shape))
        return np.divide(values, support, out=out, where=support != 0.0)

    @cached_property
    def _every_face_present(self) -> bool:
        """No face is absent (every support is non-zero), as for every non-redundant arm."""
        return bool(np.all(self.support != 0.0))

    @property
    def slack(self) -> FloatArray:
        """(N, F) ``min(s+, s-)``: the slack of the nearer face [-]."""
        return np.minimum(self.slack_upper, self.slack_lower)

    def take(self, index: int | slice | np.ndarray) -> NormalisedTerms:
        """The subset of configurations selected by ``index`` (an int keeps a batch of one)."""
        select = [index] if isinstance(index, int | np.integer) else index
        shared = ("joints", "task")
        return NormalisedTerms(
            **{
                name: getattr(self, name) if name in shared else getattr(self, name)[select]
                for name in self.__dataclass_fields__
            }
        )


def torque_bounds(
    lower: FloatArray, upper: FloatArray, count: int, dof: int
) -> tuple[FloatArray, FloatArray]:
    """``lower`` and ``upper`` broadcast to (count, dof) and validated.

    Raises:
        ConfigError: Shapes do not broadcast, a bound is not finite, or ``lower >= upper``.
    """
    given_low, given_high = np.asarray(lower, dtype=float), np.asarray(upper, dtype=float)
    try:
        low = np.broadcast_to(given_low, (count, dof))
        high = np.broadcast_to(given_high, (count, dof))
        # checked as given: (n,) bounds are checked once, not once per configuration
        checked_low, checked_high = np.broadcast_arrays(given_low, given_high)
    except ValueError as error:
        raise ConfigError(
            f"torque bounds of shape {np.shape(lower)} and {np.shape(upper)} do not fit "
            f"{count} configurations of {dof} joints",
            key="torque_bounds",
        ) from error
    if not (np.all(np.isfinite(checked_low)) and np.all(np.isfinite(checked_high))):
        raise ConfigError("torque bounds must be finite", key="torque_bounds")
    bad = np.argwhere(checked_low >= checked_high)
    if bad.size:
        first = tuple(bad[0])
        raise ConfigError(
            f"torque lower bound must be below the upper bound (joint {int(first[-1]) + 1}: "
            f"{checked_low[first]:g} >= {checked_high[first]:g})",
            key="torque_bounds",
        )
    return low, high


def normalise(
    terms: Faces | OperationalTerms, lower: FloatArray, upper: FloatArray
) -> NormalisedTerms:
    """Divide the faces by their support under the torque bounds.

    Args:
        terms: The faces at N configurations (operational terms: those of a non-redundant arm).
        lower: Joint-side lower torque bounds [N*m], shape (n,) or (N, n).
        upper: Joint-side upper torque bounds [N*m], shape (n,) or (N, n).

    Returns:
        The :class:`NormalisedTerms`.

    Raises:
        ConfigError: Bounds of the wrong shape, not finite or with ``lower >= upper``.
    """
    faces = as_faces(terms)
    low, high = torque_bounds(lower, upper, faces.count, faces.dof)
    half_width = 0.5 * (high - low)
    centre = 0.5 * (high + low)
    support = faces.support(half_width)
    if faces.coupling is None:
        scale = 1.0 / support
        gravity = (faces.gravity - faces.centre_load(centre)) * scale
        slack_upper, slack_lower = 1.0 - gravity, 1.0 + gravity
    else:
        # a degenerate subset has no face (zero coupling): it lies at infinity
        absent = support == 0.0
        scale = np.where(absent, 0.0, 1.0 / np.where(absent, 1.0, support))
        gravity = (faces.gravity - faces.centre_load(centre)) * scale
        slack_upper = np.where(absent, np.inf, 1.0 - gravity)
        slack_lower = np.where(absent, np.inf, 1.0 + gravity)
    linear = faces.linear * scale[:, :, None]
    angular = faces.angular * scale[:, :, None]
    if faces.coupling is None:
        torque_linear, torque_angular = linear, angular
    else:
        per_joint = (1.0 / half_width)[:, :, None]
        torque_linear = faces.torque_map[:, :, list(faces.task.linear_rows)] * per_joint
        torque_angular = faces.torque_map[:, :, list(faces.task.angular_rows)] * per_joint
    return NormalisedTerms(
        q=faces.q,
        half_width=half_width,
        centre=centre,
        support=support,
        linear=linear,
        angular=angular,
        gravity=gravity,
        unscaled_velocity_forms=faces.velocity_forms,
        slack_upper=slack_upper,
        slack_lower=slack_lower,
        jacobian_conditioning=faces.jacobian_conditioning,
        singular=faces.singular,
        torque_linear=torque_linear,
        torque_angular=torque_angular,
        joints=faces.joints,
        task=faces.task,
    )
