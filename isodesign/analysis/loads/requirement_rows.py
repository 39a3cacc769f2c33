"""Requirement rows: accelerations, wrenches and speed demanded together (docs/method.md,
*Loads at the operational point*).

A :class:`Requirement` asks for every ``|vdot| <= a``, ``|wdot| <= b``, ``|f| <= F``,
``|m| <= M`` and every speed ``theta^T W theta <= e^2`` at once, with ``w = [f; m]`` the
wrench the operational point applies. Each face of the admissible set (actuator i of a
non-redundant arm; :mod:`isodesign.analysis.faces`) gives two rows, the maxima of its terms
over the independent balls adding up:

.. math::

    a |e_v| + b |e_\\omega| + F |e_f| + M |e_m| + e^2 \\lambda^\\pm \\le s^\\pm .

For a face with coupling ``c = B^T h`` (``B = J_t A^-1``) the wrench costs the task
acceleration ``B J_t^T w``, so ``h . B J_t^T w = (J_t c) . w``: ``e_f`` and ``e_m`` are the
linear and angular parts of ``J_t c`` divided by the face's support (``J_t[:, i] / h_i`` for
actuator i when m = n). With spare joints (m < n) a face lets the arm accelerate internally;
holding a wrench at rest without moving (``qdd = 0``) adds one *holding* row per actuator,
``F |e_f,i| + M |e_m,i| <= min(s_i^+, s_i^-)`` with the actuator's own slack, so that the rows'
limit along F alone is ``f_iso`` (:mod:`isodesign.analysis.loads.wrench`) for every arm. Every
coefficient is independent of the torque bounds before normalisation and the right-hand sides
are linear in them: the rows are LP rows for the sizing, as those without wrench.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numpy as np

from isodesign.analysis.faces import Faces, faces_from_operational, task_faces
from isodesign.analysis.isotropy import velocity_extremes
from isodesign.analysis.loads.wrench import (
    WrenchMap,
    isotropic_limit,
    normalised_wrench,
    wrench_map,
)
from isodesign.analysis.normalise import NormalisedTerms, normalise
from isodesign.arrays import BoolArray, FloatArray, IntArray, row_norms
from isodesign.description.robot import RobotDescription
from isodesign.description.task import Task
from isodesign.dynamics.operational import operational_terms
from isodesign.dynamics.terms import ConfigurationBatch, JointSpaceTerms
from isodesign.errors import ConfigError

LEVELS = ("a_iso", "b_iso", "f_iso", "m_iso", "e_max")
"""The requirement levels, named as the study requirements name them."""

_ANGULAR = {"b_iso", "m_iso"}


@dataclass(frozen=True)
class Requirement:
    """Levels demanded at the same time (each 0 by default: not asked).

    Attributes:
        a_iso: Every linear acceleration up to this [m/s^2].
        b_iso: Every angular acceleration up to this [rad/s^2].
        f_iso: Every force the operational point applies up to this [N].
        m_iso: Every moment it applies up to this [N*m].
        e_max: Every weighted operational speed up to this (units of the weighted speed).

    Raises:
        ConfigError: A level that is negative or not finite (the key names it).
    """

    a_iso: float = 0.0
    b_iso: float = 0.0
    f_iso: float = 0.0
    m_iso: float = 0.0
    e_max: float = 0.0

    def __post_init__(self) -> None:
        for field in fields(self):
            value = float(getattr(self, field.name))
            if not (math.isfinite(value) and value >= 0.0):
                raise ConfigError(
                    f"a requirement level must be finite and >= 0, got {value:g}", key=field.name
                )
            object.__setattr__(self, field.name, value)

    def check_task(self, task: Task) -> None:
        """Raise unless ``task`` has the parts the asked levels need.

        Raises:
            ConfigError: A level > 0 on a part the task lacks (a moment on a position task).
        """
        for name in LEVELS[:4]:
            angular = name in _ANGULAR
            present = task.angular_rows if angular else task.linear_rows
            if getattr(self, name) > 0.0 and not present:
                part = "angular" if angular else "linear"
                raise ConfigError(
                    f"task {task} has no {part} components, so {name} cannot be required",
                    key=name,
                )


@dataclass(frozen=True, eq=False)
class CapabilityRows(ConfigurationBatch):
    """The normalised requirement rows at N configurations (R rows per configuration).

    Each row has one coefficient per level (the same on both sides) and, per side, the
    coefficient of ``e^2`` and the slack. NaN at singular configurations.

    Attributes:
        q: (N, n) configurations [rad].
        linear: (N, R) ``|e_v|``, coefficient of a [1/(m/s^2)].
        angular: (N, R) ``|e_w|``, coefficient of b [1/(rad/s^2)].
        force: (N, R) ``|e_f|``, coefficient of F [1/N].
        moment: (N, R) ``|e_m|``, coefficient of M [1/(N*m)].
        speed_upper: (N, R) ``lambda+``, coefficient of ``e^2`` on the upper side.
        speed_lower: (N, R) ``lambda-`` on the lower side.
        slack_upper: (N, R) ``s+`` [-].
        slack_lower: (N, R) ``s-`` [-].
        joints: Per row, the actuators it saturates (from 1).
        holding: (R,) True for the holding rows (redundant arms only).
        singular: (N,) rank-deficient task Jacobian.
        task: The task.
    """

    q: FloatArray
    linear: FloatArray
    angular: FloatArray
    force: FloatArray
    moment: FloatArray
    speed_upper: FloatArray
    speed_lower: FloatArray
    slack_upper: FloatArray
    slack_lower: FloatArray
    joints: tuple[tuple[int, ...], ...]
    holding: BoolArray
    singular: BoolArray
    task: Task

    def coefficient(self, level: str) -> FloatArray:
        """(N, R) the rows' coefficient of ``level`` (one of ``a_iso``, ``b_iso``, ``f_iso``,
        ``m_iso``; ``e_max`` has one per side)."""
        names = dict(
            zip(LEVELS[:4], (self.linear, self.angular, self.force, self.moment), strict=True)
        )
        if level not in names:
            raise ConfigError(f"no coefficient {level!r}; choose one of {LEVELS[:4]}", key=level)
        return names[level]

    def left_sides(self, requirement: Requirement) -> tuple[FloatArray, FloatArray]:
        """(N, R) each row's combined left-hand side, upper and lower side [-].

        Raises:
            ConfigError: The requirement asks for a part the task lacks.
        """
        requirement.check_task(self.task)
        common = np.zeros_like(self.slack_upper)
        for level in LEVELS[:4]:
            value = getattr(requirement, level)
            if value > 0.0:
                common = common + value * self.coefficient(level)
        squared = requirement.e_max**2
        if squared == 0.0:
            return common, common
        return common + squared * self.speed_upper, common + squared * self.speed_lower

    def margins(self, requirement: Requirement) -> FloatArray:
        """(N, R) ``min(s+ - upper side, s- - lower side)``: negative where a row fails [-]."""
        upper, lower = self.left_sides(requirement)
        return np.minimum(self.slack_upper - upper, self.slack_lower - lower)

    def margin(self, requirement: Requirement) -> FloatArray:
        """(N,) the smallest row margin (NaN at singular configurations) [-]."""
        margin = self.margins(requirement).min(axis=1)
        margin[self.singular] = np.nan
        return margin

    def met(self, requirement: Requirement) -> BoolArray:
        """(N,) True where every row holds (False at singular configurations)."""
        return self.margin(requirement) >= 0.0

    def isotropic(self, level: str) -> tuple[FloatArray, IntArray]:
        """(N,) the largest ``level`` alone and its limiting row from 1 (0 under gravity overload
        with the most overloaded row, as :class:`~isodesign.analysis.isotropy.IsotropyBatch`)."""
        slack = np.minimum(self.slack_upper, self.slack_lower)
        value, row = isotropic_limit(slack, self.coefficient(level))
        overload = slack.min(axis=1) < 0.0
        value[overload] = 0.0
        row[overload] = np.argmin(slack[overload], axis=1) + 1
        value[self.singular] = np.nan
        row[self.singular] = 0
        return value, row

    def take(self, index: int | slice | np.ndarray) -> CapabilityRows:
        """The subset of configurations selected by ``index`` (an int keeps a batch of one)."""
        select = [index] if isinstance(index, int | np.integer) else index
        shared = ("joints", "holding", "task")
        return CapabilityRows(
            **{
                name: getattr(self, name) if name in shared else getattr(self, name)[select]
                for name in self.__dataclass_fields__
            }
        )


def capability_rows(
    norm: NormalisedTerms,
    faces: Faces,
    wrench: WrenchMap,
    weights: FloatArray | None = None,
) -> CapabilityRows:
    """The requirement rows of normalised faces and their wrench map.

    Args:
        norm: ``faces`` normalised by the torque bounds.
        faces: The faces (their couplings carry the wrench to each face).
        wrench: The wrench map at the same configurations and task.
        weights: Diagonal of the velocity weight ``W`` (default identity).
    """
    if faces.coupling is None:
        force, moment = wrench.force, wrench.moment
    else:
        force, moment = faces.coupling @ wrench.force, faces.coupling @ wrench.moment
    speed_upper, speed_lower = velocity_extremes(norm, weights)
    columns = {
        "linear": row_norms(norm.linear),
        "angular": row_norms(norm.angular),
        "force": norm.per_support(row_norms(force)),
        "moment": norm.per_support(row_norms(moment)),
        "speed_upper": speed_upper,
        "speed_lower": speed_lower,
        "slack_upper": norm.slack_upper,
        "slack_lower": norm.slack_lower,
    }
    joints = norm.joints
    holding = np.zeros(len(joints), dtype=bool)
    if norm.task.dimension < norm.dof:
        held = normalised_wrench(wrench, norm.half_width, norm.centre)
        zero = np.zeros(held.slack_upper.shape)
        extra = {
            "linear": zero,
            "angular": zero,
            "force": row_norms(held.force),
            "moment": row_norms(held.moment),
            "speed_upper": zero,
            "speed_lower": zero,
            "slack_upper": held.slack_upper,
            "slack_lower": held.slack_lower,
        }
        columns = {k: np.concatenate([v, extra[k]], axis=1) for k, v in columns.items()}
        joints = joints + tuple((i + 1,) for i in range(norm.dof))
        holding = np.concatenate([holding, np.ones(norm.dof, dtype=bool)])
    return CapabilityRows(
        q=norm.q, joints=joints, holding=holding, singular=norm.singular, task=norm.task, **columns
    )


def faces_of_joint_space(js: JointSpaceTerms, task: Task) -> Faces:
    """The faces of joint-space terms: the paper's form for a 6-joint arm and the full task,
    the zonotope otherwise (the NumPy twin of :func:`~isodesign.analysis.faces.evaluate_faces`)."""
    if task.is_full and js.q.shape[1] == task.dimension:
        return faces_from_operational(operational_terms(js), task)
    return task_faces(js, task)


def rows_of_joint_space(
    js: JointSpaceTerms,
    task: Task,
    lower: FloatArray,
    upper: FloatArray,
    weights: FloatArray | None = None,
) -> CapabilityRows:
    """:func:`capability_rows` of joint-space terms under torque bounds ``lower``, ``upper`` [N*m]."""
    faces = faces_of_joint_space(js, task)
    return capability_rows(normalise(faces, lower, upper), faces, wrench_map(js, task), weights)


def evaluate_capability_rows(
    robot: RobotDescription,
    q: FloatArray,
    weights: FloatArray | None = None,
    task: Task | None = None,
) -> CapabilityRows:
    """The requirement rows of ``robot`` (its bounds, payload and task by default) at
    configurations ``q`` (N, n) [rad], from one evaluation of the compiled model."""
    from isodesign.dynamics.compiled import compiled_model

    task = robot.task if task is None else task
    js = compiled_model(robot).evaluate(q)
    return rows_of_joint_space(js, task, robot.torque_lower, robot.torque_upper, weights)
