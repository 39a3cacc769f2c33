"""The robot file format: pydantic models that check a parsed YAML robot file, key by key.

A robot file (SI units, radians) has these top-level keys:

* ``name`` (required): display name.
* exactly one of ``dh: standard | modified`` (Craig) or ``urdf: PATH`` (relative to the file);
  ``tip: FRAME`` is required with ``urdf`` and not allowed with ``dh``.
* ``gravity: [gx, gy, gz]`` [m/s^2], default ``[0, 0, -9.81]``.
* ``tool: [x, y, z]`` [m], the operational point in the last link frame, default ``[0, 0, 0]``.
* ``task: [vx, vy, vz, wx, wy, wz]`` (or ``"vx,vy,vz"``): the components of the operational
  twist (base-frame axes at the operational point) that the analysis is about; default all six,
  required for arms of fewer than six joints (see :mod:`isodesign.description.task`).
* ``locked_joints: {name: value}`` (``urdf`` only): URDF joints held at a value [rad or m];
  joints off the path to ``tip`` are locked at 0 unless named here.
* ``joints:`` one entry per moving joint, base to tip (see :class:`DHJointSpec` and
  :class:`URDFJointSpec`).

Every number may be written as arithmetic on numbers and the names ``pi`` and ``deg``
(``pi/180``), e.g. ``alpha: -pi/2`` or ``limits: [-160*deg, 160*deg]`` (``+ - * / **`` and
parentheses only). Keys are reported as dotted paths with list entries counted from 1, so
``joints.3.mass`` is the mass of the third joint's link.
"""

from __future__ import annotations

import ast
import math
import operator
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Annotated, Any, Literal, TypeVar

import numpy as np
from pydantic import BaseModel, BeforeValidator, ConfigDict, ValidationError, model_validator

from isodesign.arrays import FloatArray
from isodesign.description.robot import Actuator, ActuatorRatings
from isodesign.errors import ConfigError, ModelError

SpecT = TypeVar("SpecT", bound=BaseModel)

INERTIA_SYMMETRY_TOLERANCE = 1e-9
"""Relative tolerance on ``|I - I^T|`` (relative to the largest entry)."""
INERTIA_EIGENVALUE_TOLERANCE = 1e-12
"""Relative tolerance on negative eigenvalues (relative to the largest entry)."""
TRIANGLE_TOLERANCE = 1e-6
"""Relative tolerance of the triangle inequality on principal moments (relative to the trace)."""


class InertiaWarning(UserWarning):
    """An inertia is positive semi-definite but not physically consistent (triangle inequality)."""


class RobotFileNotice(UserWarning):
    """A default or a simplification that changes the answers, stated once (not a mistake)."""


class DrivesNotStatedNotice(RobotFileNotice):
    """A URDF robot file without ``joints:``: zero rotor inertias, the URDF's effort limits
    (moot for a study whose catalogue sizing supplies the drives)."""


_NAMES = {"pi": math.pi, "deg": math.pi / 180.0}
_BINARY: dict[type[ast.operator], Callable[[float, float], float]] = {
    ast.Add: operator.add,
    ast.Sub: operator.sub,
    ast.Mult: operator.mul,
    ast.Div: operator.truediv,
    ast.Pow: operator.pow,
}
_UNARY: dict[type[ast.unaryop], Callable[[float], float]] = {
    ast.USub: operator.neg,
    ast.UAdd: operator.pos,
}


def _evaluate(node: ast.AST) -> float:
    if isinstance(node, ast.Constant) and isinstance(node.value, int | float):
        if isinstance(node.value, bool):
            raise ValueError("booleans are not numbers")
        return float(node.value)
    if isinstance(node, ast.Name) and node.id in _NAMES:
        return _NAMES[node.id]
    if isinstance(node, ast.BinOp) and type(node.op) in _BINARY:
        return _BINARY[type(node.op)](_evaluate(node.left), _evaluate(node.right))
    if isinstance(node, ast.UnaryOp) and type(node.op) in _UNARY:
        return _UNARY[type(node.op)](_evaluate(node.operand))
    raise ValueError("only numbers, pi, deg, + - * / ** and parentheses are allowed")


def to_number(value: Any) -> float:
    """A finite float from a YAML number or an arithmetic string such as ``"-pi/2"``."""
    if isinstance(value, bool):
        raise ValueError(f"expected a number, got {value!r}")
    if isinstance(value, int | float):
        number = float(value)
    elif isinstance(value, str):
        try:
            number = _evaluate(ast.parse(value.strip(), mode="eval").body)
        except (SyntaxError, ValueError, ZeroDivisionError, OverflowError) as error:
            raise ValueError(f"cannot read {value!r} as a number ({error})") from None
        if isinstance(number, complex):  # (-1)**0.5
            raise ValueError(f"cannot read {value!r} as a number (it is complex)")
    else:
        raise ValueError(f"expected a number, got {value!r}")
    if not math.isfinite(number):
        raise ValueError(f"expected a finite number, got {value!r}")
    return number


def _vector(value: Any, length: int) -> list[float]:
    if not isinstance(value, list | tuple):
        raise ValueError(f"expected a list of {length} numbers, got {value!r}")
    if len(value) != length:
        raise ValueError(f"expected {length} numbers, got {len(value)}")
    return [to_number(v) for v in value]


def _vector3(value: Any) -> tuple[float, float, float]:
    x, y, z = _vector(value, 3)
    return (x, y, z)


def _non_negative(value: Any) -> float:
    number = to_number(value)
    if number < 0.0:
        raise ValueError(f"must be >= 0, got {number:g}")
    return number


def _positive(value: Any) -> float:
    number = to_number(value)
    if number <= 0.0:
        raise ValueError(f"must be > 0, got {number:g}")
    return number


def _non_zero(value: Any) -> float:
    number = to_number(value)
    if number == 0.0:
        raise ValueError("must not be zero (the motor angle over the joint angle)")
    return number


def _interval(value: Any) -> tuple[float, float]:
    lower, upper = _vector(value, 2)
    if not lower < upper:
        raise ValueError(f"lower {lower:g} must be below upper {upper:g}")
    return (lower, upper)


def _bound(value: Any) -> tuple[float, float]:
    """A torque bound: a positive number ``b`` (meaning ``[-b, b]``) or ``[lower, upper]``."""
    if isinstance(value, list | tuple):
        lower, upper = _interval(value)
        if not lower < 0.0 < upper:
            raise ValueError(f"[lower, upper] = [{lower:g}, {upper:g}] must have lower < 0 < upper")
        return (lower, upper)
    bound = to_number(value)
    if bound <= 0.0:
        raise ValueError(f"must be > 0, got {bound:g}")
    return (-bound, bound)


def _inertia(value: Any) -> tuple[tuple[float, float, float], ...]:
    """A 3x3 list or ``[Ixx, Iyy, Izz, Ixy, Ixz, Iyz]``; checked symmetric and PSD."""
    if (
        isinstance(value, list | tuple)
        and len(value) == 3
        and all(isinstance(row, list | tuple) for row in value)
    ):
        matrix = np.array([_vector(row, 3) for row in value])
    elif isinstance(value, list | tuple) and len(value) == 6:
        ixx, iyy, izz, ixy, ixz, iyz = (to_number(v) for v in value)
        matrix = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
    else:
        raise ValueError(
            f"expected a 3x3 list or 6 numbers [Ixx, Iyy, Izz, Ixy, Ixz, Iyz], got {value!r}"
        )
    scale = max(float(np.abs(matrix).max()), np.finfo(float).tiny)
    if np.abs(matrix - matrix.T).max() > INERTIA_SYMMETRY_TOLERANCE * scale:
        raise ValueError(f"inertia matrix is not symmetric: {matrix.tolist()}")
    eigenvalues = np.linalg.eigvalsh(0.5 * (matrix + matrix.T))
    if eigenvalues.min() < -INERTIA_EIGENVALUE_TOLERANCE * scale:
        raise ValueError(
            f"inertia matrix has a negative eigenvalue {eigenvalues.min():g} "
            "(it must be positive semi-definite)"
        )
    return tuple((float(r[0]), float(r[1]), float(r[2])) for r in matrix)


def violates_triangle_inequality(inertia: FloatArray) -> bool:
    """Whether the principal moments break ``I_a + I_b >= I_c`` (with :data:`TRIANGLE_TOLERANCE`)."""
    moments = np.linalg.eigvalsh(0.5 * (inertia + np.transpose(inertia)))
    slack = TRIANGLE_TOLERANCE * max(float(moments.sum()), np.finfo(float).tiny)
    return bool(moments[0] + moments[1] < moments[2] - slack)


Number = Annotated[float, BeforeValidator(to_number)]
NonNegative = Annotated[float, BeforeValidator(_non_negative)]
Positive = Annotated[float, BeforeValidator(_positive)]
NonZero = Annotated[float, BeforeValidator(_non_zero)]
Vector3 = Annotated[tuple[float, float, float], BeforeValidator(_vector3)]
Interval = Annotated[tuple[float, float], BeforeValidator(_interval)]
Bound = Annotated[tuple[float, float], BeforeValidator(_bound)]
Inertia3 = Annotated[tuple[tuple[float, float, float], ...], BeforeValidator(_inertia)]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


RATING_KEYS = (
    "rated_torque",
    "repeated_peak_torque",
    "max_speed",
    "average_torque_limit",
    "torque_constant",
    "winding_resistance",
    "bus_voltage",
    "thermal_resistance",
    "thermal_time_constant",
    "max_winding_temperature",
)
"""The actuator keys of :class:`~isodesign.description.robot.ActuatorRatings`."""
ELECTRICAL_KEYS = ("torque_constant", "winding_resistance", "bus_voltage")
THERMAL_KEYS = ("thermal_resistance", "thermal_time_constant")
RATING_GROUPS = (
    (ELECTRICAL_KEYS, ()),
    (THERMAL_KEYS, ELECTRICAL_KEYS),
    (("max_winding_temperature",), THERMAL_KEYS),
)
"""Keys stated all together or not at all, and the keys each group needs."""
AMBIENT_TEMPERATURE = 25.0
"""The ambient temperature [degC] of the winding's thermal model."""


class ActuatorSpec(_Strict):
    """The drive keys of one joint (shared by DH and URDF files).

    Args:
        name: Joint name; default ``joint{i}`` (DH) or the URDF joint name. With ``urdf`` a given
            name must match the URDF joint.
        limits: ``[lo, hi]`` joint range [rad], ``lo < hi``; default none (DH) or the URDF limits.
        gear_ratio: Motor angle over joint angle ``G`` [-], non-zero, sign kept; default 1
            (direct drive).
        rotor_inertia: Motor-side rotor (+ drive) inertia ``J_m`` [kg*m^2] >= 0; the joint sees
            ``G^2 J_m``; default 0.
        motor_torque_bound: Motor-side bound [N*m]: ``b > 0`` (symmetric) or ``[lower, upper]``
            with ``lower < 0 < upper``; the joint-side bound is ``|G|`` times it.
        joint_torque_bound: Joint-side bound [N*m], same forms. Exactly one of the two is
            required with ``dh``; with ``urdf`` neither means the URDF effort limit.
        motor_speed_max: Motor speed limit [rad/s] > 0; default unknown.
        rated_torque: Rated (continuous) torque [N*m] > 0, joint side; default unknown.
        repeated_peak_torque: Repeated peak torque [N*m] > 0; default the torque bound.
        max_speed: Maximum joint speed [rad/s] > 0; default unknown.
        average_torque_limit: The gear's average (cubic-mean) torque limit [N*m] > 0.
        torque_constant: ``k_t`` referred to the joint [N*m/A], non-zero; with
            ``winding_resistance`` [ohm] >= 0 and ``bus_voltage`` [V] > 0 (all three or none).
        thermal_resistance: Winding-to-ambient [K/W] > 0; with ``thermal_time_constant``
            [s] > 0 (both or neither, and only with the electrical data).
        max_winding_temperature: Winding temperature limit [degC] above the 25 degC ambient
            (only with the thermal data).
        viscous_friction: Joint-side viscous friction [N*m*s/rad] >= 0; default 0. With
            ``coulomb_friction`` [N*m] >= 0 (default 0) it enters the duty cycles' torques as
            ``viscous_friction * qd + coulomb_friction * sign(qd)``.
    """

    name: str | None = None
    limits: Interval | None = None
    gear_ratio: NonZero = 1.0
    rotor_inertia: NonNegative = 0.0
    motor_torque_bound: Bound | None = None
    joint_torque_bound: Bound | None = None
    motor_speed_max: Positive | None = None
    rated_torque: Positive | None = None
    repeated_peak_torque: Positive | None = None
    max_speed: Positive | None = None
    average_torque_limit: Positive | None = None
    torque_constant: NonZero | None = None
    winding_resistance: NonNegative | None = None
    bus_voltage: Positive | None = None
    thermal_resistance: Positive | None = None
    thermal_time_constant: Positive | None = None
    max_winding_temperature: Number | None = None
    viscous_friction: NonNegative = 0.0
    coulomb_friction: NonNegative = 0.0

    @model_validator(mode="after")
    def _at_most_one_bound(self) -> ActuatorSpec:
        if self.motor_torque_bound is not None and self.joint_torque_bound is not None:
            raise ValueError(
                "give exactly one of motor_torque_bound and joint_torque_bound, not both"
            )
        return self

    @model_validator(mode="after")
    def _rating_groups(self) -> ActuatorSpec:
        for group, needs in RATING_GROUPS:
            given = [name for name in group if getattr(self, name) is not None]
            if given and len(given) < len(group):
                missing = ", ".join(name for name in group if name not in given)
                raise ValueError(f"{given[0]} is given without {missing}")
            if given and any(getattr(self, name) is None for name in needs):
                raise ValueError(f"{given[0]} needs {', '.join(needs)} too")
        limit = self.max_winding_temperature
        if limit is not None and not limit > AMBIENT_TEMPERATURE:
            raise ValueError(
                f"max_winding_temperature {limit:g} degC must be above the "
                f"{AMBIENT_TEMPERATURE:g} degC ambient"
            )
        return self

    def ratings(self) -> ActuatorRatings | None:
        """The stated ratings, None if none is."""
        values = {name: getattr(self, name) for name in RATING_KEYS}
        if all(value is None for value in values.values()):
            return None
        return ActuatorRatings(**values)

    def to_actuator(self, *, effort_limit: float | None = None) -> Actuator:
        """The :class:`Actuator`; ``effort_limit`` [N*m] is the bound if none is given."""
        gear = abs(self.gear_ratio)
        if self.motor_torque_bound is not None:
            lower, upper = gear * self.motor_torque_bound[0], gear * self.motor_torque_bound[1]
        elif self.joint_torque_bound is not None:
            lower, upper = self.joint_torque_bound
        elif effort_limit is not None:
            lower, upper = -effort_limit, effort_limit
        else:
            raise ModelError("no torque bound given and no effort limit to default to")
        return Actuator(
            gear_ratio=self.gear_ratio,
            rotor_inertia=self.rotor_inertia,
            torque_lower=lower,
            torque_upper=upper,
            motor_speed_max=self.motor_speed_max,
            ratings=self.ratings(),
            viscous_friction=self.viscous_friction,
            coulomb_friction=self.coulomb_friction,
        )


class URDFJointSpec(ActuatorSpec):
    """A joint of a ``urdf:`` file: the actuator keys only (inertia comes from the URDF)."""


class DHJointSpec(ActuatorSpec):
    """A joint of a ``dh:`` file: the DH row, the link's inertia and the actuator keys.

    Args:
        type: ``revolute`` (default; ``theta_i = q_i + offset``) or ``prismatic`` (the joint
            variable is d: ``d_i = d + q_i`` [m], ``theta_i = offset``). A prismatic joint
            needs ``limits`` [m], its bounds are forces [N] and its ``gear_ratio`` is motor
            radians per joint metre (``2 pi / lead`` for a screw of ``lead`` m per turn).
        a: DH link length [m] (``a_{i-1}`` for modified, ``a_i`` for standard DH).
        alpha: DH link twist [rad] (``alpha_{i-1}`` for modified, ``alpha_i`` for standard).
        d: DH link offset [m] (``d_i``; its value at ``q_i = 0`` if prismatic).
        offset: Joint angle at ``q_i = 0`` [rad] (``theta_i = q_i + offset``); default 0.
        mass: Link mass [kg] >= 0 (0 is a massless link).
        com: Centre of mass [m] in the link frame.
        inertia: Inertia about the centre of mass in the link frame [kg*m^2]: a 3x3 list or
            ``[Ixx, Iyy, Izz, Ixy, Ixz, Iyz]`` with the products as tensor entries (URDF
            convention); symmetric and positive semi-definite.
    """

    type: Literal["revolute", "prismatic"] = "revolute"
    a: Number
    alpha: Number
    d: Number
    offset: Number = 0.0
    mass: NonNegative
    com: Vector3
    inertia: Inertia3

    @model_validator(mode="after")
    def _exactly_one_bound(self) -> DHJointSpec:
        if self.motor_torque_bound is None and self.joint_torque_bound is None:
            raise ValueError("give exactly one of motor_torque_bound and joint_torque_bound")
        if self.type == "prismatic" and self.limits is None:
            raise ValueError("a prismatic joint needs limits: [lower, upper] [m], its stroke")
        return self


class RobotFileSpec(_Strict):
    """The top level of a robot file (see the module docstring).

    Which of ``dh``/``urdf``/``tip`` go together, and the ``joints`` entries, are checked by the
    loader, which knows the file and reports the key.
    """

    name: str
    dh: Literal["standard", "modified"] | None = None
    urdf: str | None = None
    tip: str | None = None
    gravity: Vector3 = (0.0, 0.0, -9.81)
    tool: Vector3 = (0.0, 0.0, 0.0)
    task: Any = None  # checked by parse_task, which names the components
    locked_joints: dict[str, Number] | None = None
    joints: list[dict[str, Any]] | None = None


def _key_path(location: Sequence[int | str], prefix: str = "") -> str:
    parts = [prefix] if prefix else []
    parts += [str(part + 1) if isinstance(part, int) else str(part) for part in location]
    return ".".join(parts)


def _error_message(error: Mapping[str, Any], model: type[BaseModel]) -> str:
    if error["type"] == "extra_forbidden":
        keys = ", ".join(model.model_fields) if len(error["loc"]) == 1 else "see the docs"
        return f"unknown key (valid keys here: {keys})"
    if error["type"] == "missing":
        return "missing required key"
    message = str(error["msg"])
    return message.removeprefix("Value error, ")


def parse_spec(
    model: type[SpecT], data: Any, *, file: Path | str | None, prefix: str = ""
) -> SpecT:
    """``model`` validated from ``data``; the first problem raised as a ConfigError."""
    try:
        return model.model_validate(data)
    except ValidationError as exc:
        errors = exc.errors()
        if isinstance(data, dict):
            order = list(data)
            errors.sort(
                key=lambda e: (
                    order.index(e["loc"][0]) if e["loc"] and e["loc"][0] in order else len(order)
                )
            )
        first = errors[0]
        more = f" (and {len(errors) - 1} more problem(s))" if len(errors) > 1 else ""
        key = _key_path(first["loc"], prefix) or None
        raise ConfigError(_error_message(first, model) + more, file=file, key=key) from None
