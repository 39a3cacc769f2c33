"""Per-configuration required-torque coefficients: the isotropic surface, un-normalised.

docs/method.md, *From analysis to sizing*: with ``R = A J^-1`` split into rows ``r_v,i``, ``r_w,i``,
gravity ``g_i`` and the weighted velocity forms ``Qhat_i = W^-1/2 Mhat_i W^-1/2``, the
requirement ``(a, b, e)`` is met at a configuration iff, for every joint ``i``,

.. math::

    \\tau_{upper,i} \\ge g_i + a |r_{v,i}| + b |r_{w,i}| + e^2 \\max(\\lambda_{max}(\\hat Q_i), 0)

    -\\tau_{lower,i} \\ge -g_i + a |r_{v,i}| + b |r_{w,i}| - e^2 \\min(\\lambda_{min}(\\hat Q_i), 0)

Both right-hand sides are linear in ``(a, b, e^2)``; for fixed inertias they do not depend on
the torque bounds, which makes the sizing problem an LP in the bounds. A force ``F`` [N] and a
moment ``M`` [N*m] applied at the operational point at the same time add ``F |J_v[:, i]| +
M |J_w[:, i]|`` to both sides (``J^T w`` maximised over the balls; docs/method.md, *Loads at
the operational point*): the same for any inertia and any bound, so the rows stay linear.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from isodesign.analysis.faces import Faces, as_faces
from isodesign.arrays import FloatArray
from isodesign.description.robot import RobotDescription
from isodesign.dynamics.terms import BoolArray, ConfigurationBatch, OperationalTerms
from isodesign.errors import ConfigError

SATURATED = 1e-9
"""A face saturates a joint when their coupling ``|c_k|`` (largest 1) is above this."""


@dataclass(frozen=True)
class RequirementLevels:
    """Isotropic requirements met together.

    Args:
        a: Linear acceleration magnitude [m/s^2], >= 0 (0: not required).
        b: Angular acceleration magnitude [rad/s^2], >= 0.
        e: Weighted operational speed ``sqrt(theta^T W theta)`` [-], >= 0.
        f: Force the operational point applies, in any direction [N], >= 0.
        m: Moment it applies, in any direction [N*m], >= 0.
    """

    a: float = 0.0
    b: float = 0.0
    e: float = 0.0
    f: float = 0.0
    m: float = 0.0

    def __post_init__(self) -> None:
        for name in ("a", "b", "e", "f", "m"):
            value = getattr(self, name)
            if not np.isfinite(value) or value < 0:
                raise ConfigError(f"requirement {name} must be finite and >= 0, got {value}")

    @property
    def e2(self) -> float:
        return self.e**2

    @property
    def wrench(self) -> bool:
        """Whether a force or a moment is asked."""
        return self.f > 0.0 or self.m > 0.0

    def scaled(self, t: float) -> RequirementLevels:
        """The budget-form family: ``(t a, t b, sqrt(t) e, t f, t m)``, i.e. ``e^2`` scaled by
        ``t``."""
        return RequirementLevels(
            t * self.a, t * self.b, float(np.sqrt(t)) * self.e, t * self.f, t * self.m
        )

    def direction(self) -> tuple[float, ...]:
        """``(a, b, e^2, f, m)`` over their largest (all 0 when nothing is asked)."""
        values = (self.a, self.b, self.e2, self.f, self.m)
        top = max(values)
        return tuple(round(v / top, 12) for v in values) if top > 0 else values


@dataclass(frozen=True, eq=False)
class RequirementCoefficients(ConfigurationBatch):
    """Coefficients of the required torque at N configurations of an n-joint arm.

    One row per face pair of :class:`~isodesign.analysis.faces.Faces`: for a non-redundant arm
    face i is joint i (``coupling`` None) and the rows read ``tau_i >= required_i``; with a
    coupling ``c`` (a redundant arm or a reduced task) face f needs
    ``sum_k |c_fk| tau_k >= required_f`` of symmetric bounds ``tau``.

    Attributes:
        q: (N, n) configurations [rad].
        linear: (N, n) ``|r_v,i|`` [N*m per m/s^2] (joint side).
        angular: (N, n) ``|r_w,i|`` [N*m per rad/s^2].
        velocity_upper: (N, n) ``max(lambda_max(Qhat_i), 0)`` [N*m].
        velocity_lower: (N, n) ``-min(lambda_min(Qhat_i), 0)`` [N*m].
        gravity: (N, n) gravity torque ``g_i`` [N*m].
        singular: (N,) kinematically singular configurations (their coefficients are NaN).
        coupling: (N, F, n) each face's ``c = B^T h``; None when face i is joint i.
        joints: Per face, the joints it saturates (from 1); empty: face i is joint i.
        force: (N, F) ``|J_v c|`` [N*m per N] (face i joint i: ``|J_v[:, i]|``); None: no
            wrench attached (:func:`with_wrench`), the force and moment terms are 0.
        moment: (N, F) ``|J_w c|`` [N*m per N*m].
        holding: (N, n, 3) per joint, when faces couple joints and a wrench is attached: its
            gravity torque ``g_i`` [N*m], ``|J_v[:, i]|`` and ``|J_w[:, i]|``, the terms of the
            holding row ``tau_i >= |g_i| + F |J_v[:, i]| + M |J_w[:, i]|`` (the wrench held at
            rest, ``qdd = 0``); None otherwise.
    """

    q: FloatArray
    linear: FloatArray
    angular: FloatArray
    velocity_upper: FloatArray
    velocity_lower: FloatArray
    gravity: FloatArray
    singular: BoolArray
    coupling: FloatArray | None = None
    joints: tuple[tuple[int, ...], ...] = ()
    force: FloatArray | None = None
    moment: FloatArray | None = None
    holding: FloatArray | None = None

    def holding_torque(self, levels: RequirementLevels) -> FloatArray | None:
        """(N, n) the symmetric bound each joint needs to hold ``levels``' wrench at rest
        [N*m] (None without holding rows)."""
        if self.holding is None or not levels.wrench:
            return None
        h = self.holding
        return np.abs(h[..., 0]) + levels.f * h[..., 1] + levels.m * h[..., 2]

    def wrench_torque(self, levels: RequirementLevels) -> FloatArray | float:
        """(N, F) the torque of the force and moment of ``levels`` on each face [N*m] (0 when
        none is asked).

        Raises:
            ConfigError: A force or moment asked of coefficients without the wrench attached.
        """
        if not levels.wrench:
            return 0.0
        if self.force is None or self.moment is None:
            raise ConfigError("a force or moment requirement needs the wrench coefficients")
        return levels.f * self.force + levels.m * self.moment

    def capacity(self, lower: FloatArray, upper: FloatArray) -> tuple[FloatArray, FloatArray]:
        """(N, F) what the bounds ``lower <= tau <= upper`` [N*m] offer each face pair:
        ``sum_k c+_k upper_k - c-_k lower_k`` and ``sum_k c-_k upper_k - c+_k lower_k``."""
        if self.coupling is None:
            return np.broadcast_to(upper, self.gravity.shape), np.broadcast_to(
                -np.asarray(lower), self.gravity.shape
            )
        plus, minus = np.maximum(self.coupling, 0.0), np.maximum(-self.coupling, 0.0)
        return plus @ upper - minus @ lower, minus @ upper - plus @ lower

    def face_margins(
        self, lower: FloatArray, upper: FloatArray, levels: RequirementLevels
    ) -> FloatArray:
        """(N, F) smallest relative margin ``(offered - required) / offered`` of each face pair."""
        offered_upper, offered_lower = self.capacity(lower, upper)
        # a face no torque reaches (zero coupling) lies at infinity: never binding
        absent = np.zeros(offered_upper.shape, bool)
        if self.coupling is not None:
            absent = ~np.any(self.coupling, axis=-1)
        margins = np.minimum(
            (offered_upper - self.required_upper(levels)) / np.where(absent, 1.0, offered_upper),
            (offered_lower - self.required_lower(levels)) / np.where(absent, 1.0, offered_lower),
        )
        return np.where(absent, np.inf, margins)

    def margins(
        self, lower: FloatArray, upper: FloatArray, levels: RequirementLevels
    ) -> FloatArray:
        """(N, n) per joint, the smallest relative margin of the faces that saturate it (face i
        is joint i for a non-redundant arm)."""
        faces = self.face_margins(lower, upper, levels)
        if self.coupling is None:
            return faces
        involved = np.abs(self.coupling) > SATURATED
        return np.where(involved, faces[:, :, None], np.inf).min(axis=1)

    def dynamic_upper(self, levels: RequirementLevels) -> FloatArray:
        """(N, n) acceleration, wrench and velocity torque against the upper face [N*m]."""
        return (
            levels.a * self.linear
            + levels.b * self.angular
            + self.wrench_torque(levels)
            + levels.e2 * self.velocity_upper
        )

    def dynamic_lower(self, levels: RequirementLevels) -> FloatArray:
        """(N, n) acceleration, wrench and velocity torque against the lower face [N*m]."""
        return (
            levels.a * self.linear
            + levels.b * self.angular
            + self.wrench_torque(levels)
            + levels.e2 * self.velocity_lower
        )

    def required_upper(self, levels: RequirementLevels) -> FloatArray:
        """(N, n) smallest ``tau_upper`` meeting ``levels`` [N*m]."""
        return self.gravity + self.dynamic_upper(levels)

    def required_lower(self, levels: RequirementLevels) -> FloatArray:
        """(N, n) smallest ``-tau_lower`` meeting ``levels`` [N*m]."""
        return -self.gravity + self.dynamic_lower(levels)

    def required_symmetric(self, levels: RequirementLevels) -> FloatArray:
        """(N, n) smallest symmetric bound ``tau`` (``-tau <= torque <= tau``) [N*m]; with faces
        that couple joints, the largest share ``|c_k| required`` a face asks of joint k."""
        face = np.maximum(self.required_upper(levels), self.required_lower(levels))
        if self.coupling is None:
            return face
        return np.max(np.abs(self.coupling) * face[:, :, None], axis=1)

    def take(self, index: np.ndarray | slice) -> RequirementCoefficients:
        return RequirementCoefficients(
            q=self.q[index],
            linear=self.linear[index],
            angular=self.angular[index],
            velocity_upper=self.velocity_upper[index],
            velocity_lower=self.velocity_lower[index],
            gravity=self.gravity[index],
            singular=self.singular[index],
            coupling=None if self.coupling is None else self.coupling[index],
            joints=self.joints,
            force=None if self.force is None else self.force[index],
            moment=None if self.moment is None else self.moment[index],
            holding=None if self.holding is None else self.holding[index],
        )


def stacked_coefficients(parts: list[RequirementCoefficients]) -> RequirementCoefficients:
    """The rows of every part one after the other (one design meeting them all: the
    coefficients of several variants' robots at the same configurations)."""
    if len(parts) == 1:
        return parts[0]

    def joined(name: str) -> np.ndarray:
        return np.concatenate([getattr(part, name) for part in parts])

    def optional(name: str) -> np.ndarray | None:
        values = [getattr(part, name) for part in parts]
        return None if any(v is None for v in values) else np.concatenate(values)

    couplings = [part.coupling for part in parts]
    return RequirementCoefficients(
        q=joined("q"),
        linear=joined("linear"),
        angular=joined("angular"),
        velocity_upper=joined("velocity_upper"),
        velocity_lower=joined("velocity_lower"),
        gravity=joined("gravity"),
        singular=joined("singular"),
        coupling=None if couplings[0] is None else np.concatenate(couplings),  # type: ignore[arg-type]
        joints=parts[0].joints,
        force=optional("force"),
        moment=optional("moment"),
        holding=optional("holding"),
    )


def requirement_coefficients(
    terms: Faces | OperationalTerms, weights: FloatArray | None = None
) -> RequirementCoefficients:
    """The required-torque coefficients of every configuration in ``terms``.

    Args:
        terms: The faces (operational terms: a non-redundant arm's), NaN where singular.
        weights: The 6 diagonal velocity weights of ``W`` [-]; identity if None.

    Returns:
        The batched coefficients; fully vectorised (compiled extreme eigenvalues of the forms).
    """
    faces = as_faces(terms)
    upper, lower = faces.velocity_extremes(weights)
    return RequirementCoefficients(
        q=np.asarray(faces.q, dtype=float),
        linear=faces.linear_norm,
        angular=faces.angular_norm,
        velocity_upper=upper,
        velocity_lower=lower,
        gravity=np.asarray(faces.gravity, dtype=float),
        singular=np.asarray(faces.singular, dtype=bool),
        coupling=faces.coupling,
        joints=() if faces.coupling is None else faces.joints,
    )


def sizing_faces(robot: RobotDescription, q: FloatArray) -> Faces:
    """The faces of ``robot`` at ``q`` (one configuration or (N, n)) for its task: the compiled
    operational terms of a non-redundant 6-joint arm, the zonotope's faces otherwise."""
    from isodesign.analysis.faces import evaluate_faces

    return evaluate_faces(robot, np.atleast_2d(np.asarray(q, dtype=float)))


def with_wrench(
    coefficients: RequirementCoefficients, robot: RobotDescription, levels: RequirementLevels
) -> RequirementCoefficients:
    """``coefficients`` (at their configurations, for ``robot``'s task) with the force and
    moment terms attached when ``levels`` asks for a wrench, else unchanged. The terms are
    statics: they depend on the kinematics alone, not on any inertia or bound.

    When faces couple joints (a redundant arm, a task with fewer components) the holding rows
    come too: a face lets the arm move internally, holding the wrench at rest does not.

    Raises:
        ConfigError: A wrench on a part the task lacks (the key names the level).
    """
    from dataclasses import replace

    from isodesign.analysis.loads.wrench import evaluate_wrench_map

    if not levels.wrench:
        return coefficients
    task = robot.task
    check_wrench_task(levels.f, levels.m, robot)
    wrench = evaluate_wrench_map(robot, coefficients.q, task)
    parts = []
    for rows in (wrench.force, wrench.moment):  # (N, n, k): J_t^T, the part's columns
        if coefficients.coupling is None:
            parts.append(np.linalg.norm(rows, axis=-1))
        else:
            parts.append(np.linalg.norm(coefficients.coupling @ rows, axis=-1))
    holding = None
    if coefficients.coupling is not None:
        own = [np.linalg.norm(rows, axis=-1) for rows in (wrench.force, wrench.moment)]
        holding = np.stack([wrench.gravity, *own], axis=-1)
    return replace(coefficients, force=parts[0], moment=parts[1], holding=holding)


def check_wrench_task(force: float, moment: float, robot: RobotDescription) -> None:
    """Raise unless ``robot``'s task has the parts a force [N] or moment [N*m] > 0 needs.

    Raises:
        ConfigError: ``sizing.requirements.m_iso`` on a task without angular components (or
            ``f_iso`` without linear ones).
    """
    task = robot.task
    for name, value, present, part in (
        ("f_iso", force, task.linear_rows, "linear"),
        ("m_iso", moment, task.angular_rows, "angular"),
    ):
        if value > 0 and not present:
            raise ConfigError(
                f"the task {task} has no {part} components, so {name} cannot be required",
                key=f"sizing.requirements.{name}",
            )
