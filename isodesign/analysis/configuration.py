"""Everything the analysis says about one configuration (what ``isodesign analyse`` prints)."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Required, TypedDict

import numpy as np

from isodesign.analysis.ab_curve import ABCurve, ab_curve
from isodesign.analysis.faces import Faces, evaluate_faces, joint_value, velocity_weights
from isodesign.analysis.isotropy import isotropy_from_normalised
from isodesign.analysis.loads.wrench import evaluate_wrench_map, wrench_capability
from isodesign.analysis.manipulability import dynamic_manipulability
from isodesign.analysis.normalise import NormalisedTerms, normalise
from isodesign.analysis.polytope import PolytopeCheck, polytope_check
from isodesign.analysis.status import Status
from isodesign.analysis.surface import IsotropicSurface, SpeedCurve, isotropic_surface
from isodesign.description.robot import TORQUE_SCALE_RANGE, Payload, RobotDescription
from isodesign.description.task import Task
from isodesign.dynamics.terms import FloatArray, OperationalTerms
from isodesign.errors import ConfigError, SolverError

Evaluator = Callable[[RobotDescription, FloatArray], Faces | OperationalTerms]

NORMALISED_LIMIT = 1e100
"""Largest magnitude accepted in E_v, E_w and g_tilde (physical arms are within ~1e6): beyond
it, products and squares in the analysis overflow, so such input is rejected as out of range."""

CHECK_TOLERANCE = 1e-6
"""Relative difference between the Clarabel check of a and the closed form that is warned about."""


@dataclass(frozen=True)
class Yoshikawa:
    """Smallest semi-axes of Yoshikawa's ellipsoids (see :mod:`isodesign.analysis.manipulability`)."""

    combined: float
    combined_gravity: float
    linear: float
    linear_gravity: float
    angular: float
    angular_gravity: float


@dataclass(frozen=True, eq=False)
class ConfigurationAnalysis:
    """The isotropic characteristics of one configuration.

    Float values are NaN and limiting joints 0 when ``status == "singular"``; see
    :class:`~isodesign.analysis.isotropy.IsotropyBatch` for the conventions.

    Attributes:
        robot: The analysed arm (bounds scaled, payload attached).
        q: (n,) configuration [rad].
        weights: (6,) velocity weights (diagonal of W).
        status: ``"ok"``, ``"singular"`` or ``"gravity_overload"``.
        a_iso: Isotropic linear acceleration [m/s^2]; ``a_limit_joint`` its actuator.
        b_iso: Isotropic angular acceleration [rad/s^2]; ``b_limit_joint`` its actuator.
        e_max: Sustainable weighted speed at a = b = 0; ``e_limit_joint`` its actuator.
        kappa_Ev: Condition number of ``E_v`` [-].
        kappa_Ew: Condition number of ``E_w`` [-].
        jacobian_conditioning: ``sigma_min(J)/sigma_max(J)`` [-].
        ab_curve: The a-b isotropicity curve (at e = 0).
        surface: The a-b-e surface (facets, a-e and b-e curves).
        yoshikawa: Yoshikawa's smallest semi-axes, or None if singular or redundant.
        polytope: The convex-optimisation check of a, or None unless status is ok (or the
            check was not asked for, or its solver failed).
        check_warnings: What went wrong with the cross-checks: a solver that failed, or a value
            that disagrees with the closed form (both values given). Never a reason to doubt
            the closed-form values, which do not depend on the checks.
        task: The analysed task.
    """

    robot: RobotDescription
    q: FloatArray
    weights: FloatArray
    status: str
    a_iso: float
    a_limit_joint: int | str
    b_iso: float
    b_limit_joint: int | str
    e_max: float
    e_limit_joint: int | str
    kappa_Ev: float
    kappa_Ew: float
    jacobian_conditioning: float
    ab_curve: ABCurve
    surface: IsotropicSurface
    yoshikawa: Yoshikawa | None
    polytope: PolytopeCheck | None
    task: Task = field(default_factory=Task)
    f_iso: float = math.nan
    f_limit_joint: int = 0
    m_iso: float = math.nan
    m_limit_joint: int = 0
    check_warnings: tuple[str, ...] = ()

    def to_dict(self) -> dict[str, object]:
        """Plain JSON-ready data; every non-finite number (singular values, infinite e_max) is None."""

        def number(value: float) -> float | None:
            return float(value) if math.isfinite(value) else None

        def speed_curve(curve: SpeedCurve) -> list[dict[str, object]]:
            return [
                {"e": number(v.e), curve.quantity: v.value, "limit_joint": v.joint, "face": v.face}
                for v in curve.vertices
            ]

        return {
            "robot": self.robot.name,
            "task": str(self.task),
            "q": self.q.tolist(),
            "status": self.status,
            "a_iso": number(self.a_iso),
            "a_limit_joint": self.a_limit_joint or None,
            "b_iso": number(self.b_iso),
            "b_limit_joint": self.b_limit_joint or None,
            "e_max": number(self.e_max),
            "e_limit_joint": self.e_limit_joint or None,
            "f_iso": number(self.f_iso),
            "f_limit_joint": self.f_limit_joint or None,
            "m_iso": number(self.m_iso),
            "m_limit_joint": self.m_limit_joint or None,
            "kappa_Ev": number(self.kappa_Ev),
            "kappa_Ew": number(self.kappa_Ew),
            "jacobian_conditioning": number(self.jacobian_conditioning),
            "ab_curve": self.ab_curve.to_dict(),
            "a_e_curve": speed_curve(self.surface.a_e_curve),
            "b_e_curve": speed_curve(self.surface.b_e_curve),
            "yoshikawa": None
            if self.yoshikawa is None
            else {k: number(v) for k, v in vars(self.yoshikawa).items()},
            "polytope_a_iso": None if self.polytope is None else self.polytope.a_iso,
            "chebyshev_radius": None if self.polytope is None else self.polytope.chebyshev_radius,
            "check_warnings": list(self.check_warnings),
        }


def default_evaluator() -> Evaluator:
    """The faces from the compiled CasADi path (which itself falls back to CasADi's interpreter
    without a C compiler) for the robot's task; pass ``operational_terms_pinocchio`` to use the
    reference instead (6-joint arms, full task)."""
    return evaluate_faces


def prepared_robot(
    robot: RobotDescription,
    *,
    scale: FloatArray | None = None,
    payload: float | Payload | None = None,
) -> RobotDescription:
    """``robot`` with its torque bounds scaled joint by joint and a payload attached.

    Raises:
        ConfigError: Wrong number of scale factors, a factor <= 0, or a negative payload mass.
    """
    if scale is not None:
        factors = np.asarray(scale, dtype=float).reshape(-1)
        if factors.shape != (robot.dof,):
            raise ConfigError(
                f"scale needs {robot.dof} values (one per joint), got {factors.size}", key="scale"
            )
        if not np.all(np.isfinite(factors) & (factors > 0.0)):
            raise ConfigError(
                f"scale factors must be positive, got {factors.tolist()}", key="scale"
            )
        low, high = TORQUE_SCALE_RANGE
        if not np.all((factors >= low) & (factors <= high)):
            raise ConfigError(
                f"scale factors must lie in [{low:g}, {high:g}], got {factors.tolist()}",
                key="scale",
            )
        robot = robot.with_torque_scale(factors)
    if payload is not None:
        if not isinstance(payload, Payload):
            mass = float(payload)
            if not (math.isfinite(mass) and mass >= 0.0):
                raise ConfigError(f"payload mass must be >= 0 kg, got {payload}", key="payload")
            payload = Payload(mass)
        robot = robot.with_payload(payload)
    return robot


def _joint(face: int, joints: tuple[tuple[int, ...], ...]) -> int | str:
    """The actuators of a limiting face (from 1; 0: none) as :func:`joint_value` gives them."""
    return 0 if face == 0 else joint_value(joints[int(face) - 1])


def analyse_configuration(
    robot: RobotDescription,
    q: FloatArray,
    *,
    weights: FloatArray | None = None,
    scale: FloatArray | None = None,
    payload: float | Payload | None = None,
    evaluator: Evaluator | None = None,
    check: bool = True,
) -> ConfigurationAnalysis:
    """Analyse one configuration: a, b, e_max, kappas, a-b curve, surface and comparisons.

    Args:
        robot: The arm.
        q: (n,) joint configuration [rad].
        weights: Diagonal of the velocity weight ``W`` over ``[v; w]`` (default identity).
        scale: (n,) factors multiplying the torque bounds joint by joint.
        payload: Payload at the tool point: a mass [kg] (point mass) or a :class:`Payload`.
        evaluator: Computes the operational terms (default :func:`default_evaluator`).
        check: Also compute a by Clarabel (:mod:`isodesign.analysis.polytope`) as a cross-check.

    Returns:
        The :class:`ConfigurationAnalysis`.

    Raises:
        ConfigError: Bad q, weights, scale or payload, or ones so far out of range that the
            normalised terms overflow.
    """
    config = np.asarray(q, dtype=float).reshape(-1)
    if config.shape != (robot.dof,):
        raise ConfigError(f"q needs {robot.dof} joint values, got {config.size}", key="q")
    if not np.all(np.isfinite(config)):
        raise ConfigError(f"q must be finite, got {config.tolist()}", key="q")
    w = velocity_weights(weights)
    robot = prepared_robot(robot, scale=scale, payload=payload)
    op = (evaluator or default_evaluator())(robot, config[None, :])
    norm = normalise(op, robot.torque_lower, robot.torque_upper)
    if not norm.singular[0] and not all(
        np.all(np.abs(x) < NORMALISED_LIMIT) for x in (norm.linear, norm.angular, norm.gravity)
    ):
        raise ConfigError(
            f"the normalised dynamics exceed {NORMALISED_LIMIT:.0e} (they would overflow): the "
            "payload, tool or torque-bound scale is far out of range"
        )
    iso = isotropy_from_normalised(norm, w)
    status = str(iso.status[0])
    yoshikawa = None
    if not norm.singular[0] and norm.torque_linear is norm.linear:
        batch = dynamic_manipulability(norm)
        yoshikawa = Yoshikawa(**{k: float(getattr(batch, k)[0]) for k in vars(batch)})
    return ConfigurationAnalysis(
        robot=robot,
        q=config,
        weights=w,
        status=status,
        a_iso=float(iso.a_iso[0]),
        a_limit_joint=_joint(iso.a_limit_joint[0], iso.joints),
        b_iso=float(iso.b_iso[0]),
        b_limit_joint=_joint(iso.b_limit_joint[0], iso.joints),
        e_max=float(iso.e_max[0]),
        e_limit_joint=_joint(iso.e_limit_joint[0], iso.joints),
        kappa_Ev=float(iso.kappa_Ev[0]),
        kappa_Ew=float(iso.kappa_Ew[0]),
        jacobian_conditioning=float(norm.jacobian_conditioning[0]),
        ab_curve=ab_curve(norm, 0),
        surface=isotropic_surface(norm, 0, weights=w),
        yoshikawa=yoshikawa,
        task=norm.task,
        **_held(robot, config, norm.task),
        **_cross_check(
            norm, float(iso.a_iso[0]), check and status == Status.OK and norm.linear.shape[2] > 0
        ),
    )


class _Held(TypedDict):
    f_iso: float
    f_limit_joint: int
    m_iso: float
    m_limit_joint: int


def _held(robot: RobotDescription, config: FloatArray, task: Task) -> _Held:
    """The wrench capability at rest of one configuration (statics: singular ones too)."""
    held = wrench_capability(
        evaluate_wrench_map(robot, config[None, :], task), robot.torque_lower, robot.torque_upper
    )
    return _Held(
        f_iso=float(held.f_iso[0]),
        f_limit_joint=int(held.f_limit_joint[0]),
        m_iso=float(held.m_iso[0]),
        m_limit_joint=int(held.m_limit_joint[0]),
    )


class _CrossCheck(TypedDict, total=False):
    polytope: Required[PolytopeCheck | None]
    check_warnings: tuple[str, ...]


def _cross_check(norm: NormalisedTerms, a_iso: float, wanted: bool) -> _CrossCheck:
    """The Clarabel check of ``a_iso`` and what to warn about it (it never aborts the analysis)."""
    if not wanted:
        return {"polytope": None}
    try:
        polytope = polytope_check(norm, 0)
    except SolverError as error:
        return {
            "polytope": None,
            "check_warnings": (
                f"the Clarabel check of a failed ({error}); a = {a_iso:.6g} m/s^2 from the "
                "closed form stands",
            ),
        }
    difference = abs(polytope.a_iso - a_iso) / max(abs(a_iso), np.finfo(float).tiny)
    if difference <= CHECK_TOLERANCE:
        return {"polytope": polytope}
    message = (
        f"the Clarabel check gives a = {polytope.a_iso:.6g} m/s^2 (solver status "
        f"{polytope.status}), the closed form a = {a_iso:.6g} m/s^2: relative difference "
        f"{difference:.2g}"
    )
    return {"polytope": polytope, "check_warnings": (message,)}
