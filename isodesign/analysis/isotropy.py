"""Isotropic accelerations a, b and the sustainable speed e_max, batched over configurations.

For row ``i`` of ``E_v``, ``E_w`` and the slacks ``s+ = 1 - g_tilde``, ``s- = 1 + g_tilde``
(docs/method.md, *Isotropic accelerations* and *Velocity terms*):

.. math::

    a = \\min_i \\frac{\\min(s_i^+, s_i^-)}{|e_{v,i}|}, \\qquad
    b = \\min_i \\frac{\\min(s_i^+, s_i^-)}{|e_{\\omega,i}|}, \\qquad
    e_{max}^2 = \\min_i \\min\\left(\\frac{s_i^+}{\\lambda_i^+}, \\frac{s_i^-}{\\lambda_i^-}\\right),

with ``lambda+ = max(lambda_max(Q_i), 0)``, ``lambda- = -min(lambda_min(Q_i), 0)`` and
``Q_i = W^-1/2 M_i W^-1/2``. Everything is vectorised over the batch (no Python loop over
configurations): it runs on 10^5-10^6 configurations.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from isodesign.analysis.normalise import NormalisedTerms, normalise
from isodesign.dynamics.spectra import eigenvalue_range, singular_value_range
from isodesign.dynamics.terms import BoolArray, FloatArray, OperationalTerms
from isodesign.errors import ConfigError

IntArray = NDArray[np.int64]

STATUS_OK = "ok"
STATUS_SINGULAR = "singular"
STATUS_GRAVITY_OVERLOAD = "gravity_overload"
OPERATIONAL_DIMENSION = 6

COLUMN_UNITS = {
    "a_iso": "a_iso [m/s^2]",
    "a_limit_joint": "a_limit_joint",
    "b_iso": "b_iso [rad/s^2]",
    "b_limit_joint": "b_limit_joint",
    "e_max": "e_max [-]",
    "e_limit_joint": "e_limit_joint",
    "kappa_Ev": "kappa_Ev [-]",
    "kappa_Ew": "kappa_Ew [-]",
    "status": "status",
}
"""Field name -> table column header (SI units, ASCII)."""


@dataclass(frozen=True, eq=False)
class IsotropyBatch:
    """Isotropic characteristics at N configurations.

    Float values are NaN and limiting joints 0 where ``status == "singular"``. With status
    ``"gravity_overload"`` (gravity alone exceeds a bound: a slack is negative) a, b and e_max
    are 0 and every limiting joint is the most overloaded actuator. ``e_max`` is ``inf`` when
    no actuator's torque depends on the speed (all ``Q_i = 0``); ``kappa`` is ``inf`` for a
    rank-deficient ``E``.

    Attributes:
        a_iso: (N,) isotropic linear acceleration [m/s^2].
        a_limit_joint: (N,) its limiting actuator, numbered from 1.
        b_iso: (N,) isotropic angular acceleration [rad/s^2].
        b_limit_joint: (N,) its limiting actuator.
        e_max: (N,) largest weighted operational speed ``sqrt(theta^T W theta)`` at which the
            arm can still hold ``a = b = 0`` in every direction (units of the weighted speed).
        e_limit_joint: (N,) its limiting actuator.
        kappa_Ev: (N,) condition number ``sigma_max / sigma_min`` of ``E_v`` [-].
        kappa_Ew: (N,) condition number of ``E_w`` [-].
        status: (N,) ``"ok"``, ``"singular"`` or ``"gravity_overload"``.
    """

    a_iso: FloatArray
    a_limit_joint: IntArray
    b_iso: FloatArray
    b_limit_joint: IntArray
    e_max: FloatArray
    e_limit_joint: IntArray
    kappa_Ev: FloatArray
    kappa_Ew: FloatArray
    status: NDArray[np.str_]

    @property
    def count(self) -> int:
        return int(self.a_iso.shape[0])

    def take(self, index: int | slice | np.ndarray) -> IsotropyBatch:
        """The subset selected by ``index`` (an int keeps a batch of one)."""
        select = [index] if isinstance(index, int | np.integer) else index
        return IsotropyBatch(
            **{name: getattr(self, name)[select] for name in self.__dataclass_fields__}
        )

    def to_columns(self, *, units: bool = True) -> dict[str, np.ndarray]:
        """Plain numpy columns in table order, keyed by header (``a_iso [m/s^2]``) or field name."""
        return {
            (COLUMN_UNITS[name] if units else name): getattr(self, name) for name in COLUMN_UNITS
        }


def velocity_weights(weights: FloatArray | None) -> FloatArray:
    """The validated diagonal of ``W`` (identity by default).

    Raises:
        ConfigError: Not 6 finite positive numbers.
    """
    if weights is None:
        return np.ones(OPERATIONAL_DIMENSION)
    values = np.asarray(weights, dtype=float).reshape(-1)
    if values.shape != (OPERATIONAL_DIMENSION,):
        raise ConfigError(
            f"weights needs {OPERATIONAL_DIMENSION} values (vx, vy, vz, wx, wy, wz), got {values.size}",
            key="weights",
        )
    if not np.all(np.isfinite(values) & (values > 0)):
        raise ConfigError(
            f"weights must be finite and positive, got {values.tolist()}", key="weights"
        )
    return values


def form_extremes(forms: FloatArray, singular: BoolArray) -> tuple[FloatArray, FloatArray]:
    """(N, n) ``max(lambda_max(Q_i), 0)`` and ``-min(lambda_min(Q_i), 0)`` of (N, n, 6, 6)
    symmetric forms, in their own units; NaN at singular configurations.

    Only the extreme eigenvalues are needed, which the compiled kernel gives several times
    faster than ``np.linalg.eigvalsh``.
    """
    if singular.any():
        forms = forms.copy()
        forms[singular] = 0.0
    lowest, highest = eigenvalue_range(forms)
    upper = np.maximum(highest, 0.0)
    lower = -np.minimum(lowest, 0.0)
    upper[singular] = np.nan
    lower[singular] = np.nan
    return upper, lower


def velocity_extremes(
    norm: NormalisedTerms, weights: FloatArray | None = None
) -> tuple[FloatArray, FloatArray]:
    """(N, n) ``lambda+ = max(lambda_max(Q_i), 0)`` and ``lambda- = -min(lambda_min(Q_i), 0)``.

    ``e^2 lambda+`` is the largest normalised velocity torque of actuator i over speeds
    ``theta^T W theta <= e^2``, ``-e^2 lambda-`` the smallest. NaN at singular configurations.
    """
    scale = 1.0 / np.sqrt(velocity_weights(weights))
    forms = norm.unscaled_velocity_forms
    if np.any(scale != 1.0):
        forms = forms * (scale[:, None] * scale[None, :])
    # eigenvalues of Mhat_i / h_i are those of Mhat_i divided by h_i > 0
    upper, lower = form_extremes(forms, norm.singular)
    return upper / norm.half_width, lower / norm.half_width


def condition_numbers(matrices: FloatArray) -> FloatArray:
    """(N,) ``sigma_max / sigma_min`` of (N, n, 3) matrices (``inf`` if rank-deficient).

    The singular values come from the compiled one-sided Jacobi kernel
    (:func:`~isodesign.dynamics.spectra.singular_value_range`), not from the eigenvalues of
    ``E^T E``: squaring would make the relative error of kappa grow like ``eps * kappa^2`` near
    singularities. Rows must be finite (zero those of singular configurations first).
    """
    smallest, largest = singular_value_range(matrices)
    with np.errstate(divide="ignore", invalid="ignore"):
        kappa = largest / smallest
    return np.where(smallest > 0.0, kappa, np.inf)


def _limited(ratio: FloatArray) -> tuple[FloatArray, IntArray]:
    """Row-wise minimum and its 1-based index (0 where every entry is infinite)."""
    index = np.argmin(ratio, axis=1)
    value = np.take_along_axis(ratio, index[:, None], axis=1)[:, 0]
    joint = np.where(np.isfinite(value), index + 1, 0)
    return value, joint.astype(np.int64)


def _ratio(slack: FloatArray, divisor: FloatArray) -> FloatArray:
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(divisor > 0.0, slack / divisor, np.inf)


def isotropy_from_normalised(
    norm: NormalisedTerms, weights: FloatArray | None = None
) -> IsotropyBatch:
    """The isotropic characteristics of already normalised terms (see :func:`isotropy`)."""
    singular = norm.singular
    clean = ~singular[:, None]
    linear = np.where(clean[:, :, None], norm.linear, 0.0)
    angular = np.where(clean[:, :, None], norm.angular, 0.0)
    slack_upper = np.where(clean, norm.slack_upper, 1.0)
    slack_lower = np.where(clean, norm.slack_lower, 1.0)
    slack = np.minimum(slack_upper, slack_lower)

    a_iso, a_joint = _limited(_ratio(slack, np.linalg.norm(linear, axis=2)))
    b_iso, b_joint = _limited(_ratio(slack, np.linalg.norm(angular, axis=2)))
    lam_upper, lam_lower = velocity_extremes(norm, weights)
    lam_upper = np.where(clean, lam_upper, 0.0)
    lam_lower = np.where(clean, lam_lower, 0.0)
    squared = np.minimum(_ratio(slack_upper, lam_upper), _ratio(slack_lower, lam_lower))
    e_squared, e_joint = _limited(squared)
    e_max = np.sqrt(np.maximum(e_squared, 0.0))
    kappa_v = condition_numbers(linear)
    kappa_w = condition_numbers(angular)

    overload = (slack.min(axis=1) < 0.0) & ~singular
    worst = (np.argmin(slack, axis=1) + 1).astype(np.int64)
    for value in (a_iso, b_iso, e_max):
        value[overload] = 0.0
        value[singular] = np.nan
    for joint in (a_joint, b_joint, e_joint):
        joint[overload] = worst[overload]
        joint[singular] = 0
    kappa_v[singular] = np.nan
    kappa_w[singular] = np.nan
    status = np.full(norm.count, STATUS_OK, dtype="<U16")
    status[overload] = STATUS_GRAVITY_OVERLOAD
    status[singular] = STATUS_SINGULAR
    return IsotropyBatch(
        a_iso=a_iso,
        a_limit_joint=a_joint,
        b_iso=b_iso,
        b_limit_joint=b_joint,
        e_max=e_max,
        e_limit_joint=e_joint,
        kappa_Ev=kappa_v,
        kappa_Ew=kappa_w,
        status=status,
    )


def isotropy(
    op: OperationalTerms,
    lower: FloatArray,
    upper: FloatArray,
    weights: FloatArray | None = None,
) -> IsotropyBatch:
    """Isotropic accelerations, sustainable speed and condition numbers at N configurations.

    Args:
        op: Operational terms at N configurations.
        lower: Joint-side lower torque bounds [N*m], (n,) or (N, n).
        upper: Joint-side upper torque bounds [N*m], (n,) or (N, n).
        weights: Diagonal of the velocity weight ``W`` over ``[vx, vy, vz, wx, wy, wz]``
            (default identity, as the paper).

    Returns:
        The :class:`IsotropyBatch`.

    Raises:
        ConfigError: Invalid bounds or weights.
    """
    return isotropy_from_normalised(normalise(op, lower, upper), weights)
