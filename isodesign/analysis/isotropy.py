"""Isotropic accelerations a, b and the sustainable speed e_max, batched over configurations.

For face ``i`` (normalised normal ``e_v,i``, ``e_w,i``; for a non-redundant arm, row i of
``E_v``, ``E_w``) and the slacks ``s+ = 1 - g_tilde``, ``s- = 1 + g_tilde``
(:mod:`isodesign.analysis.faces`; docs/method.md, *Isotropic accelerations* and
*Velocity terms*):

.. math::

    a = \\min_i \\frac{\\min(s_i^+, s_i^-)}{|e_{v,i}|}, \\qquad
    b = \\min_i \\frac{\\min(s_i^+, s_i^-)}{|e_{\\omega,i}|}, \\qquad
    e_{max}^2 = \\min_i \\min\\left(\\frac{s_i^+}{\\lambda_i^+}, \\frac{s_i^-}{\\lambda_i^-}\\right),

with ``lambda+ = max(lambda_max(Q_i), 0)``, ``lambda- = -min(lambda_min(Q_i), 0)`` and
``Q_i = W^-1/2 M_i W^-1/2``. Everything is vectorised over the batch (no Python loop over
configurations): it runs on 10^5-10^6 configurations.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from isodesign.analysis.columns import ISOTROPY_COLUMNS
from isodesign.analysis.faces import (
    Faces,
    form_extremes,
    form_scale,
    joint_label,
    weighted_forms,
)
from isodesign.analysis.normalise import NormalisedTerms, normalise
from isodesign.analysis.status import Status
from isodesign.arrays import FloatArray, IntArray, row_norms
from isodesign.description.robot import RobotDescription
from isodesign.dynamics.spectra import eigenvalue_bounds, eigenvalue_range, singular_value_range
from isodesign.dynamics.terms import OperationalTerms

if TYPE_CHECKING:
    from isodesign.analysis.loads.wrench import WrenchCapability


@dataclass(frozen=True, eq=False)
class IsotropyBatch:
    """Isotropic characteristics at N configurations.

    Float values are NaN and limiting joints 0 where ``status == "singular"``, and for a
    task without linear (angular) components ``a_iso`` (``b_iso``) and its kappa. With status
    ``"gravity_overload"`` (gravity alone exceeds a bound: a slack is negative) a, b and e_max
    are 0 and every limiting joint is the most overloaded face. ``e_max`` is ``inf`` when
    no actuator's torque depends on the speed (all ``Q_i = 0``); ``kappa`` is ``inf`` for a
    rank-deficient ``E``.

    The ``*_limit_joint`` arrays hold the limiting *face*, numbered from 1 (0: none); face i
    of a non-redundant arm is actuator i, and :meth:`labels` names the actuators of any face
    (``"2+4"`` for a redundant arm's).

    Attributes:
        a_iso: (N,) isotropic linear acceleration [m/s^2].
        a_limit_joint: (N,) its limiting face (actuator), numbered from 1.
        b_iso: (N,) isotropic angular acceleration [rad/s^2].
        b_limit_joint: (N,) its limiting actuator.
        e_max: (N,) largest weighted operational speed ``sqrt(theta^T W theta)`` at which the
            arm can still hold ``a = b = 0`` in every direction (units of the weighted speed).
        e_limit_joint: (N,) its limiting actuator.
        kappa_Ev: (N,) condition number ``sigma_max / sigma_min`` of ``E_v`` [-].
        kappa_Ew: (N,) condition number of ``E_w`` [-].
        status: (N,) ``"ok"``, ``"singular"`` or ``"gravity_overload"``.
        joints: Per face, the actuators it saturates.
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
    joints: tuple[tuple[int, ...], ...] = ()

    @property
    def count(self) -> int:
        return int(self.a_iso.shape[0])

    def labels(self, faces: IntArray) -> list[str]:
        """The actuators of each limiting face in ``faces`` (from 1; 0 gives ``""``)."""
        names = ("", *(joint_label(j) for j in self.joints))
        return [names[k] for k in np.asarray(faces).tolist()]

    def take(self, index: int | slice | np.ndarray) -> IsotropyBatch:
        """The subset selected by ``index`` (an int keeps a batch of one)."""
        select = [index] if isinstance(index, int | np.integer) else index
        values: dict[str, Any] = {
            name: self.joints if name == "joints" else getattr(self, name)[select]
            for name in self.__dataclass_fields__
        }
        return IsotropyBatch(**values)

    def to_columns(self, *, units: bool = True) -> dict[str, np.ndarray]:
        """Plain numpy columns in table order, keyed by header (``a_iso [m/s^2]``) or field name."""
        return {
            (ISOTROPY_COLUMNS[name] if units else name): getattr(self, name)
            for name in ISOTROPY_COLUMNS
        }


def velocity_extremes(
    norm: NormalisedTerms, weights: FloatArray | None = None
) -> tuple[FloatArray, FloatArray]:
    """(N, F) ``lambda+ = max(lambda_max(Q_i), 0)`` and ``lambda- = -min(lambda_min(Q_i), 0)``.

    ``e^2 lambda+`` is the largest normalised velocity torque against face i over speeds
    ``theta^T W theta <= e^2``, ``-e^2 lambda-`` the smallest. NaN at singular configurations.
    """
    forms = weighted_forms(norm.unscaled_velocity_forms, weights, norm.task)
    # eigenvalues of Mhat / sigma are those of Mhat divided by sigma > 0
    upper, lower = form_extremes(forms, norm.singular)
    return norm.per_support(upper), norm.per_support(lower)


def deciding_velocity_extremes(
    norms: Sequence[NormalisedTerms],
    weights: FloatArray | None = None,
    bounds: FloatArray | None = None,
) -> tuple[FloatArray, FloatArray]:
    """(N, F) ``lambda+``, ``lambda-`` of the weighted forms, exact wherever they can decide e_max.

    ``norms``: the same faces normalised under one or more sets of torque bounds. A face's
    eigenvalues are computed only where, under some of ``norms``, the bounds of
    :func:`~isodesign.dynamics.spectra.eigenvalue_bounds` (``bounds``, computed when None) leave
    its ratio in ``e_max^2`` able to reach the smallest; elsewhere the bound that gives the
    smaller ratio stands in, strictly above the smallest. So e_max and its limiting face are
    those of the exact extremes bit for bit, for configurations that carry gravity (slack >= 0;
    under gravity overload both are overwritten), and typically 1-2 of 6 faces need their
    eigenvalues. Use :func:`velocity_extremes` where the eigenvalues themselves are wanted.
    """
    first = norms[0]
    forms = first.unscaled_velocity_forms
    scale = form_scale(weights, first.task)
    if bounds is None:
        bounds = eigenvalue_bounds(forms, scale=scale)
    low_min, high_min, low_max, high_max = np.moveaxis(bounds, -1, 0)
    upper_outer, lower_outer = np.maximum(high_max, 0.0), np.maximum(-low_min, 0.0)
    upper_inner, lower_inner = np.maximum(low_max, 0.0), np.maximum(-high_min, 0.0)
    needed = np.zeros(forms.shape[:2], dtype=np.bool_)
    for norm in norms:
        nearest = _squared_speed(norm, norm.per_support(upper_outer), norm.per_support(lower_outer))
        farthest = _squared_speed(
            norm, norm.per_support(upper_inner), norm.per_support(lower_inner)
        )
        with np.errstate(invalid="ignore"):
            needed |= nearest <= farthest.min(axis=1, keepdims=True)
    lowest, highest = eigenvalue_range(forms, scale=scale, where=needed)
    upper = np.where(needed, np.maximum(highest, 0.0), upper_outer)
    lower = np.where(needed, -np.minimum(lowest, 0.0), lower_outer)
    upper[first.singular] = np.nan
    lower[first.singular] = np.nan
    return upper, lower


def _squared_speed(norm: NormalisedTerms, upper: FloatArray, lower: FloatArray) -> FloatArray:
    """(N, F) per face, the largest ``e^2`` it sustains given its normalised ``lambda+``, ``lambda-``."""
    return np.minimum(_ratio(norm.slack_upper, upper), _ratio(norm.slack_lower, lower))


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


def _kappa(matrices: FloatArray) -> FloatArray:
    """:func:`condition_numbers`, NaN for matrices without columns (a part the task lacks)."""
    if matrices.shape[2] == 0:
        return np.full(matrices.shape[0], np.nan)
    return condition_numbers(matrices)


def _cleaned(values: FloatArray, clean: np.ndarray, fill: float) -> FloatArray:
    """(N, F, ...) ``values`` with ``fill`` at the configurations not ``clean`` ((N, 1)); the
    array itself when every configuration is (the usual case: no copy)."""
    if clean.all():
        return values
    return np.where(clean.reshape(clean.shape + (1,) * (values.ndim - 2)), values, fill)


def _same_or_clean(
    matrices: FloatArray, rows: FloatArray, clean_rows: FloatArray, clean: np.ndarray
) -> FloatArray:
    """``matrices`` with singular configurations zeroed (reusing ``clean_rows`` if the same)."""
    if matrices is rows:
        return clean_rows
    return _cleaned(matrices, clean, 0.0)


def isotropy_from_normalised(
    norm: NormalisedTerms,
    weights: FloatArray | None = None,
    *,
    form_extremes: tuple[FloatArray, FloatArray] | None = None,
) -> IsotropyBatch:
    """The isotropic characteristics of already normalised terms (see :func:`isotropy`).

    ``form_extremes``: the (N, F) ``lambda+``, ``lambda-`` of the un-normalised weighted forms
    when already known (the sizing's rows, or :func:`deciding_velocity_extremes` shared by
    several variants), so they are not computed again; by default those of
    :func:`deciding_velocity_extremes`.
    """
    singular = norm.singular
    clean = ~singular[:, None]
    linear = _cleaned(norm.linear, clean, 0.0)
    angular = _cleaned(norm.angular, clean, 0.0)
    slack_upper = _cleaned(norm.slack_upper, clean, 1.0)
    slack_lower = _cleaned(norm.slack_lower, clean, 1.0)
    slack = np.minimum(slack_upper, slack_lower)

    a_iso, a_joint = _limited(_ratio(slack, row_norms(linear)))
    b_iso, b_joint = _limited(_ratio(slack, row_norms(angular)))
    if form_extremes is None:
        form_extremes = deciding_velocity_extremes([norm], weights)
    lam_upper, lam_lower = (
        _cleaned(norm.per_support(extremes), clean, 0.0) for extremes in form_extremes
    )
    squared = np.minimum(_ratio(slack_upper, lam_upper), _ratio(slack_lower, lam_lower))
    e_squared, e_joint = _limited(squared)
    e_max = np.sqrt(np.maximum(e_squared, 0.0))
    kappa_v = _kappa(_same_or_clean(norm.torque_linear, norm.linear, linear, clean))
    kappa_w = _kappa(_same_or_clean(norm.torque_angular, norm.angular, angular, clean))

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
    # a task without linear (angular) components has no a_iso (b_iso)
    for present, value, joint in ((linear, a_iso, a_joint), (angular, b_iso, b_joint)):
        if present.shape[2] == 0:
            value[:] = np.nan
            joint[:] = 0
    status = np.full(norm.count, Status.OK.value, dtype="<U16")
    status[overload] = Status.GRAVITY_OVERLOAD.value
    status[singular] = Status.SINGULAR.value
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
        joints=norm.joints,
    )


def isotropy(
    op: Faces | OperationalTerms,
    lower: FloatArray,
    upper: FloatArray,
    weights: FloatArray | None = None,
    *,
    form_extremes: tuple[FloatArray, FloatArray] | None = None,
) -> IsotropyBatch:
    """Isotropic accelerations, sustainable speed and condition numbers at N configurations.

    Args:
        op: The faces at N configurations (operational terms: a non-redundant arm's).
        lower: Joint-side lower torque bounds [N*m], (n,) or (N, n).
        upper: Joint-side upper torque bounds [N*m], (n,) or (N, n).
        weights: Diagonal of the velocity weight ``W`` over ``[vx, vy, vz, wx, wy, wz]``
            (default identity, as the paper).
        form_extremes: The weighted forms' extreme eigenvalues, if already known
            (:func:`isotropy_from_normalised`).

    Returns:
        The :class:`IsotropyBatch`.

    Raises:
        ConfigError: Invalid bounds or weights.
    """
    return isotropy_from_normalised(
        normalise(op, lower, upper), weights, form_extremes=form_extremes
    )


def isotropy_of_variants(
    robot: RobotDescription,
    q: FloatArray,
    bounds: Sequence[tuple[FloatArray, FloatArray]],
    weights: FloatArray | None = None,
) -> tuple[Faces, list[IsotropyBatch]]:
    """The isotropy of ``robot`` at configurations ``q`` (N, n) [rad] under each pair of
    torque bounds ``(lower, upper)`` [N*m], the batched analysis of a study.

    The faces are evaluated once (with bounds on their velocity forms' eigenvalues from the
    compiled driver, and the conditioning of J only where the singularity test needs it: NaN
    elsewhere in ``Faces.jacobian_conditioning``) and the eigenvalues that can decide e_max
    are solved once for all ``bounds`` (:func:`deciding_velocity_extremes`).

    Returns:
        The faces and, per pair of bounds, the :class:`IsotropyBatch`.
    """
    from isodesign.analysis.faces import evaluate_faces_and_form_bounds

    faces, form_bounds = evaluate_faces_and_form_bounds(robot, q, weights)
    return faces, _of_variants(faces, form_bounds, bounds, weights)


def isotropy_and_wrench_of_variants(
    robot: RobotDescription,
    q: FloatArray,
    bounds: Sequence[tuple[FloatArray, FloatArray]],
    weights: FloatArray | None = None,
) -> tuple[Faces, list[IsotropyBatch], list[WrenchCapability]]:
    """:func:`isotropy_of_variants` and, per pair of bounds, the wrench capability at rest
    (:func:`~isodesign.analysis.loads.wrench.statics_capability`) from the same evaluation, finite at
    singular configurations too."""
    from isodesign.analysis.faces import evaluate_faces_bounds_and_source
    from isodesign.analysis.loads.wrench import JointStatics, statics_capability

    faces, form_bounds, source = evaluate_faces_bounds_and_source(robot, q, weights, statics=True)
    statics = JointStatics.of_source(faces.q, source, robot.task)  # type: ignore[arg-type]
    results = _of_variants(faces, form_bounds, bounds, weights)
    wrenches = [statics_capability(statics, lower, upper) for lower, upper in bounds]
    return faces, results, wrenches


def _of_variants(
    faces: Faces,
    form_bounds: FloatArray,
    bounds: Sequence[tuple[FloatArray, FloatArray]],
    weights: FloatArray | None,
) -> list[IsotropyBatch]:
    norms = [normalise(faces, lower, upper) for lower, upper in bounds]
    extremes = deciding_velocity_extremes(norms, weights, form_bounds)
    return [isotropy_from_normalised(n, weights, form_extremes=extremes) for n in norms]
