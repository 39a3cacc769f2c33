"""Wrench capability: the force and moment the operational point can apply (docs/method.md,
*Loads at the operational point*).

An applied wrench ``w = [f; m]`` (what the operational point exerts on its surroundings, base
axes, over the task's components) costs the joint torque ``J_t^T w``: ``tau = A qdd + b + g +
J_t^T w``. Normalised by the half-widths ``h``, actuator i gains

.. math::

    e_{f,i} = J_{v,t}[:, i] / h_i, \\qquad e_{m,i} = J_{\\omega,t}[:, i] / h_i,

which depend on no mass. Holding every ``|f| <= F`` at rest (``qdd = 0``, ``m = 0``) needs
``F |e_f,i| <= min(s_i^+, s_i^-)`` for every actuator, so

.. math::

    f_{iso} = \\min_i \\frac{\\min(s_i^+, s_i^-)}{|e_{f,i}|}, \\qquad
    m_{iso} = \\min_i \\frac{\\min(s_i^+, s_i^-)}{|e_{m,i}|},

for any number of joints and any task (statics need no inverse of ``J``). Requirements that
combine wrenches with accelerations and speed are the rows of :mod:`isodesign.analysis.loads.requirement_rows`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from isodesign.analysis.columns import WRENCH_COLUMNS
from isodesign.analysis.normalise import torque_bounds
from isodesign.analysis.status import Status
from isodesign.arrays import FloatArray, IntArray, row_norms
from isodesign.description.robot import RobotDescription
from isodesign.description.task import Task
from isodesign.dynamics.terms import ConfigurationBatch, JointSpaceTerms
from isodesign.errors import ConfigError


@dataclass(frozen=True, eq=False)
class WrenchMap(ConfigurationBatch):
    """The joint torques of a unit wrench at the operational point, at N configurations.

    Attributes:
        q: (N, n) configurations [rad].
        force: (N, n, m_v) ``J_v,t^T``: joint torque per unit force over the task's linear
            components [N*m/N] (a prismatic joint's force per force [-]).
        moment: (N, n, m_w) ``J_w,t^T`` over the task's angular components [N*m/(N*m)].
        gravity: (N, n) gravity torque ``g`` [N*m].
        task: The task whose components the wrench has.
    """

    q: FloatArray
    force: FloatArray
    moment: FloatArray
    gravity: FloatArray
    task: Task

    def torque(self, force: FloatArray, moment: FloatArray) -> FloatArray:
        """(N, n) joint torque ``J_t^T w`` [N*m] of a wrench (m_v,) force [N], (m_w,) moment [N*m]."""
        return np.einsum("nik,k->ni", self.force, np.asarray(force, dtype=float)) + np.einsum(
            "nik,k->ni", self.moment, np.asarray(moment, dtype=float)
        )


def wrench_map(js: JointSpaceTerms, task: Task) -> WrenchMap:
    """The :class:`WrenchMap` of joint-space terms for ``task``."""
    rows = np.asarray(task.rows)
    transposed = np.swapaxes(js.jacobian[:, rows, :], 1, 2)
    return WrenchMap(
        q=js.q,
        force=transposed[:, :, list(task.linear_rows)],
        moment=transposed[:, :, list(task.angular_rows)],
        gravity=js.gravity,
        task=task,
    )


def evaluate_wrench_map(
    robot: RobotDescription, q: FloatArray, task: Task | None = None
) -> WrenchMap:
    """The :class:`WrenchMap` of ``robot`` at configurations ``q`` (N, n) [rad] (compiled model)."""
    from isodesign.dynamics.compiled import compiled_model

    return wrench_map(compiled_model(robot).evaluate(q), robot.task if task is None else task)


@dataclass(frozen=True, eq=False)
class NormalisedWrench(ConfigurationBatch):
    """The wrench map and gravity of each actuator divided by its torque half-width.

    Attributes:
        q: (N, n) configurations [rad].
        force: (N, n, m_v) rows ``e_f,i`` [1/N].
        moment: (N, n, m_w) rows ``e_m,i`` [1/(N*m)].
        slack_upper: (N, n) ``1 - g_tilde_i`` [-].
        slack_lower: (N, n) ``1 + g_tilde_i`` [-].
        task: The task.
    """

    q: FloatArray
    force: FloatArray
    moment: FloatArray
    slack_upper: FloatArray
    slack_lower: FloatArray
    task: Task

    @property
    def slack(self) -> FloatArray:
        """(N, n) ``min(s+, s-)`` [-]."""
        return np.minimum(self.slack_upper, self.slack_lower)


def normalise_wrench(wrench: WrenchMap, lower: FloatArray, upper: FloatArray) -> NormalisedWrench:
    """Divide ``wrench`` by the torque half-widths and shift gravity by the bounds' centre.

    Raises:
        ConfigError: Bounds of the wrong shape, not finite or with ``lower >= upper``.
    """
    low, high = torque_bounds(lower, upper, wrench.count, wrench.dof)
    return normalised_wrench(wrench, 0.5 * (high - low), 0.5 * (high + low))


def normalised_wrench(
    wrench: WrenchMap, half_width: FloatArray, centre: FloatArray
) -> NormalisedWrench:
    """``wrench`` normalised by (N, n) torque half-widths and centres [N*m], already validated."""
    gravity = (wrench.gravity - centre) / half_width
    scale = (1.0 / half_width)[:, :, None]
    return NormalisedWrench(
        q=wrench.q,
        force=wrench.force * scale,
        moment=wrench.moment * scale,
        slack_upper=1.0 - gravity,
        slack_lower=1.0 + gravity,
        task=wrench.task,
    )


@dataclass(frozen=True, eq=False)
class WrenchCapability:
    """The largest force and moment every direction of which the arm holds at rest.

    Values are NaN (limiting joint 0) for a part the task lacks; with status
    ``"gravity_overload"`` they are 0 and the limiting joint is the most overloaded one. A
    joint whose torque no force reaches never limits (``inf`` if none does).

    Attributes:
        f_iso: (N,) isotropic force [N].
        f_limit_joint: (N,) its limiting actuator, from 1.
        m_iso: (N,) isotropic moment [N*m].
        m_limit_joint: (N,) its limiting actuator.
        status: (N,) ``"ok"`` or ``"gravity_overload"``.
    """

    f_iso: FloatArray
    f_limit_joint: IntArray
    m_iso: FloatArray
    m_limit_joint: IntArray
    status: NDArray[np.str_]

    def to_columns(self, *, units: bool = True) -> dict[str, np.ndarray]:
        """Plain numpy columns keyed by header (``f_iso [N]``) or field name."""
        return {
            (header if units else name): getattr(self, name)
            for name, header in WRENCH_COLUMNS.items()
        }


def isotropic_limit(slack: FloatArray, coefficient: FloatArray) -> tuple[FloatArray, IntArray]:
    """(N,) ``min_r slack / coefficient`` over rows with a positive coefficient, and its row from
    1 (0 where no row limits: the value is then ``inf``)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(coefficient > 0.0, slack / coefficient, np.inf)
    index = np.argmin(ratio, axis=1)
    value = np.take_along_axis(ratio, index[:, None], axis=1)[:, 0]
    return value, np.where(np.isfinite(value), index + 1, 0).astype(np.int64)


@dataclass(frozen=True, eq=False)
class JointStatics(ConfigurationBatch):
    """Per joint, what holding a wrench at rest costs it: the gravity torque and the norms of
    its column of ``J_t``, finite at singular configurations too (statics need no inverse).

    Attributes:
        q: (N, n) configurations [rad].
        gravity: (N, n) ``g`` [N*m].
        force_norm: (N, n) ``|J_v,t[:, i]|`` [N*m/N]; None for a task without linear part.
        moment_norm: (N, n) ``|J_w,t[:, i]|`` [N*m/(N*m)]; None without angular part.
    """

    q: FloatArray
    gravity: FloatArray
    force_norm: FloatArray | None
    moment_norm: FloatArray | None

    @classmethod
    def of_wrench_map(cls, wrench: WrenchMap) -> JointStatics:
        """The statics of a wrench map (its task's components)."""
        norms = [
            row_norms(rows) if rows.shape[2] else None for rows in (wrench.force, wrench.moment)
        ]
        return cls(wrench.q, wrench.gravity, *norms)

    @classmethod
    def of_full_task(cls, q: FloatArray, statics: FloatArray) -> JointStatics:
        """From the (N, n, 3) ``[g_i, |J_v[:, i]|, |J_w[:, i]|]`` of the compiled driver
        (:func:`~isodesign.dynamics.layout.joint_statics`), for the full 6-D task."""
        return cls(q, statics[:, :, 0], statics[:, :, 1], statics[:, :, 2])

    @classmethod
    def of_source(
        cls, q: FloatArray, source: FloatArray | JointSpaceTerms, task: Task
    ) -> JointStatics:
        """From what :func:`~isodesign.analysis.faces.evaluate_faces_bounds_and_source` gives:
        the driver's statics (full task) or the joint-space terms (``task``'s components)."""
        if isinstance(source, JointSpaceTerms):
            return cls.of_wrench_map(wrench_map(source, task))
        return cls.of_full_task(q, source)


def statics_capability(
    statics: JointStatics, lower: FloatArray, upper: FloatArray
) -> WrenchCapability:
    """``f_iso`` and ``m_iso`` of joint statics under torque bounds ``lower``, ``upper`` [N*m],
    (n,) or (N, n).

    Raises:
        ConfigError: Invalid bounds.
    """
    low, high = torque_bounds(lower, upper, statics.count, statics.dof)
    half_width = 0.5 * (high - low)
    gravity = (statics.gravity - 0.5 * (high + low)) / half_width
    coefficients = [
        None if norm is None else norm / half_width
        for norm in (statics.force_norm, statics.moment_norm)
    ]
    return _capability(np.minimum(1.0 - gravity, 1.0 + gravity), coefficients)


def wrench_capability(
    wrench: WrenchMap | NormalisedWrench,
    lower: FloatArray | None = None,
    upper: FloatArray | None = None,
) -> WrenchCapability:
    """``f_iso`` and ``m_iso`` with their limiting actuators at N configurations.

    Args:
        wrench: The wrench map (then ``lower``, ``upper`` are needed) or its normalised form.
        lower: Joint-side lower torque bounds [N*m], (n,) or (N, n).
        upper: Joint-side upper torque bounds [N*m], (n,) or (N, n).

    Raises:
        ConfigError: Invalid or missing bounds.
    """
    if isinstance(wrench, WrenchMap):
        if lower is None or upper is None:
            raise ConfigError("a wrench map needs its torque bounds", key="torque_bounds")
        wrench = normalise_wrench(wrench, lower, upper)
    coefficients = [
        row_norms(rows) if rows.shape[2] else None for rows in (wrench.force, wrench.moment)
    ]
    return _capability(wrench.slack, coefficients)


def _capability(slack: FloatArray, coefficients: list[FloatArray | None]) -> WrenchCapability:
    """The capability from the (N, n) slacks ``min(s+, s-)`` and, for force and moment, the
    (N, n) normalised coefficients (None: the task lacks the part)."""
    count = slack.shape[0]
    overload = slack.min(axis=1) < 0.0
    worst = (np.argmin(slack, axis=1) + 1).astype(np.int64)
    values = []
    for coefficient in coefficients:
        if coefficient is None:
            values.append((np.full(count, np.nan), np.zeros(count, np.int64)))
            continue
        value, joint = isotropic_limit(slack, coefficient)
        value[overload], joint[overload] = 0.0, worst[overload]
        values.append((value, joint))
    status = np.where(overload, Status.GRAVITY_OVERLOAD.value, Status.OK.value).astype("<U16")
    (f_iso, f_joint), (m_iso, m_joint) = values
    return WrenchCapability(f_iso, f_joint, m_iso, m_joint, status)
