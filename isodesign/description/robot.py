"""The validated, numeric description of a serial arm: kinematics, inertia, actuators.

Every robot file (DH or URDF) is turned into this one form, so the symbolic dynamics, the
pinocchio reference and the analysis never see the file format.

Conventions (all SI, radians):

* Joint ``i`` moves its *joint frame* along ``axis`` (a unit vector in that frame): a
  revolute joint turns it about the axis by ``q_i`` [rad], a prismatic one slides it along the
  axis by ``q_i`` [m]; ``placement`` is the 4x4 pose of joint ``i``'s frame, at ``q_i = 0``, in
  joint ``i-1``'s frame (joint 0 is the base). For modified (Craig) DH the joint frame is the link
  frame; for standard DH the link frame is ``link_frame`` inside the joint frame.
* The body moved by joint ``i`` (link ``i``, plus any lumped masses) is ``inertial``,
  expressed in joint ``i``'s frame.
* The operational point is ``tool`` in the last *link* frame.
* ``torque_lower``/``torque_upper`` are joint-side bounds in N*m (in N for a prismatic joint).
* A prismatic joint's ``gear_ratio`` is motor radians per joint metre (a ball screw of lead
  ``l`` [m/turn] has ``2 pi / l``), so the reflected rotor inertia ``G^2 J_m`` is in kg and the
  joint force bound is ``|G|`` times the motor torque bound.
* ``task`` names the components of the operational twist the analysis is about; it does not
  change the dynamics, so it is not part of :meth:`RobotDescription.fingerprint`.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Literal

import numpy as np

from isodesign.arrays import BoolArray, FloatArray
from isodesign.description.task import Task
from isodesign.errors import ModelError

JointKind = Literal["revolute", "prismatic"]
JOINT_KINDS: tuple[JointKind, ...] = ("revolute", "prismatic")


TORQUE_SCALE_RANGE = (1e-6, 1e6)
"""Torque-bound scale factors outside this range are typos, not designs; they would also make
the normalised dynamics overflow or vanish, so studies and ``analyse --scale`` reject them."""


def _frozen_array(values: object, shape: tuple[int, ...]) -> FloatArray:
    array = np.array(values, dtype=float).reshape(shape)
    array.setflags(write=False)
    return array


@dataclass(frozen=True, eq=False)
class Inertial:
    """Rigid-body inertia.

    Args:
        mass: Mass in [kg], >= 0.
        com: Centre of mass [m] in the frame the inertial is expressed in.
        inertia: 3x3 rotational inertia about the centre of mass in [kg*m^2].
    """

    mass: float
    com: FloatArray
    inertia: FloatArray

    def __post_init__(self) -> None:
        object.__setattr__(self, "com", _frozen_array(self.com, (3,)))
        object.__setattr__(self, "inertia", _frozen_array(self.inertia, (3, 3)))

    @staticmethod
    def zero() -> Inertial:
        return Inertial(0.0, np.zeros(3), np.zeros((3, 3)))

    @staticmethod
    def point_mass(mass: float, position: FloatArray) -> Inertial:
        return Inertial(mass, np.asarray(position, dtype=float), np.zeros((3, 3)))

    def transformed(self, pose: FloatArray) -> Inertial:
        """This inertial, expressed in frame F, re-expressed in the frame in which F is ``pose``."""
        rotation, translation = pose[:3, :3], pose[:3, 3]
        return Inertial(
            self.mass,
            rotation @ self.com + translation,
            rotation @ self.inertia @ rotation.T,
        )


@dataclass(frozen=True)
class ActuatorRatings:
    """What a drive's datasheet rates, joint side (N, m/s if prismatic); None where not stated.

    A duty cycle is checked against each stated rating (:mod:`isodesign.duty.ratings`); the
    repeated peak torque defaults to the actuator's torque bound.

    Args:
        rated_torque: Rated (continuous) torque [N*m], the RMS torque limit.
        repeated_peak_torque: Repeated (start/stop) peak torque [N*m].
        max_speed: Maximum joint speed [rad/s].
        average_torque_limit: The gear's limit for the cubic-mean load torque [N*m].
        torque_constant: ``k_t`` referred to the joint [N*m/A].
        winding_resistance: Terminal winding resistance [ohm].
        bus_voltage: Supply voltage [V].
        thermal_resistance: Winding-to-ambient thermal resistance [K/W].
        thermal_time_constant: Winding thermal time constant [s].
        max_winding_temperature: Winding temperature limit [degC].
    """

    rated_torque: float | None = None
    repeated_peak_torque: float | None = None
    max_speed: float | None = None
    average_torque_limit: float | None = None
    torque_constant: float | None = None
    winding_resistance: float | None = None
    bus_voltage: float | None = None
    thermal_resistance: float | None = None
    thermal_time_constant: float | None = None
    max_winding_temperature: float | None = None

    def to_dict(self) -> dict[str, float]:
        """The stated ratings by name (the unstated left out)."""
        return {k: v for k, v in self.__dict__.items() if v is not None}


@dataclass(frozen=True, eq=False)
class Actuator:
    """The drive of one joint.

    Args:
        gear_ratio: Motor angle over joint angle [-] (over joint travel [rad/m] for a prismatic
            joint), non-zero, sign kept.
        rotor_inertia: Motor-side rotor inertia [kg*m^2]; the joint sees ``gear_ratio**2`` times it.
        torque_lower: Joint-side lower torque bound [N*m] (force [N] if prismatic), < ``torque_upper``.
        torque_upper: Joint-side upper torque bound [N*m] (force [N] if prismatic).
        motor_speed_max: Motor speed limit [rad/s], if known.
        ratings: The drive's rated values for duty cycles, if any are stated.
        viscous_friction: Joint-side viscous friction [N*m*s/rad] (N*s/m if prismatic), >= 0:
            its torque ``viscous_friction * qd`` enters the duty cycles' torques.
        coulomb_friction: Joint-side Coulomb friction [N*m] (N if prismatic), >= 0:
            ``coulomb_friction * sign(qd)`` along the duty cycles (none at rest).
    """

    gear_ratio: float
    rotor_inertia: float
    torque_lower: float
    torque_upper: float
    motor_speed_max: float | None = None
    ratings: ActuatorRatings | None = None
    viscous_friction: float = 0.0
    coulomb_friction: float = 0.0

    @property
    def reflected_inertia(self) -> float:
        """Rotor inertia seen at the joint, ``G^2 J_m`` [kg*m^2] (a mass [kg] if prismatic)."""
        return self.gear_ratio**2 * self.rotor_inertia


@dataclass(frozen=True, eq=False)
class Joint:
    """One joint and the link it moves (see the module docstring for frames).

    ``limits`` are in rad for a revolute joint, in m for a prismatic one.
    """

    name: str
    placement: FloatArray
    axis: FloatArray
    inertial: Inertial
    actuator: Actuator
    link_frame: FloatArray = field(default_factory=lambda: np.eye(4))
    limits: tuple[float, float] | None = None
    kind: JointKind = "revolute"

    def __post_init__(self) -> None:
        object.__setattr__(self, "placement", _frozen_array(self.placement, (4, 4)))
        axis = np.array(self.axis, dtype=float).reshape(3)
        object.__setattr__(self, "axis", _frozen_array(axis / np.linalg.norm(axis), (3,)))
        object.__setattr__(self, "link_frame", _frozen_array(self.link_frame, (4, 4)))
        if self.kind not in JOINT_KINDS:
            raise ModelError(f"joint {self.name!r}: kind must be one of {JOINT_KINDS}")

    @property
    def is_prismatic(self) -> bool:
        return self.kind == "prismatic"


@dataclass(frozen=True, eq=False)
class Payload:
    """A rigid body held at the operational point.

    Args:
        mass: Mass [kg], >= 0.
        inertia: 3x3 inertia about its centre of mass (at the tool point), axes of the last
            link frame [kg*m^2]; zero for a point mass.
    """

    mass: float
    inertia: FloatArray = field(default_factory=lambda: np.zeros((3, 3)))

    def __post_init__(self) -> None:
        object.__setattr__(self, "inertia", _frozen_array(self.inertia, (3, 3)))


@dataclass(frozen=True, eq=False)
class RobotDescription:
    """A serial arm of revolute and prismatic joints, ready for modelling.

    Args:
        name: Display name.
        joints: The joints from base to tip.
        tool: Operational point [m] in the last link frame.
        gravity: Gravity vector [m/s^2] in the base frame.
        payload: Optional payload at the tool point.
        source: The file it was read from, if any.
        task: The twist components the analysis is about (all six by default; the robot-file
            loader resolves it and requires one for arms of fewer than six joints).
    """

    name: str
    joints: tuple[Joint, ...]
    tool: FloatArray = field(default_factory=lambda: np.zeros(3))
    gravity: FloatArray = field(default_factory=lambda: np.array([0.0, 0.0, -9.81]))
    payload: Payload | None = None
    source: Path | None = None
    task: Task = field(default_factory=Task)

    def __post_init__(self) -> None:
        object.__setattr__(self, "joints", tuple(self.joints))
        object.__setattr__(self, "tool", _frozen_array(self.tool, (3,)))
        object.__setattr__(self, "gravity", _frozen_array(self.gravity, (3,)))

    @property
    def dof(self) -> int:
        return len(self.joints)

    @property
    def tool_in_joint_frame(self) -> FloatArray:
        """The operational point [m] in the last joint frame."""
        link_frame = self.joints[-1].link_frame
        return link_frame[:3, :3] @ self.tool + link_frame[:3, 3]

    @property
    def torque_lower(self) -> FloatArray:
        return np.array([j.actuator.torque_lower for j in self.joints])

    @property
    def torque_upper(self) -> FloatArray:
        return np.array([j.actuator.torque_upper for j in self.joints])

    @property
    def gear_ratios(self) -> FloatArray:
        return np.array([j.actuator.gear_ratio for j in self.joints])

    @property
    def rotor_inertias(self) -> FloatArray:
        return np.array([j.actuator.rotor_inertia for j in self.joints])

    @property
    def prismatic(self) -> BoolArray:
        """(n,) True for the prismatic joints."""
        return np.array([j.is_prismatic for j in self.joints], dtype=bool)

    def from_degrees(self, q: FloatArray) -> FloatArray:
        """Joint values written in degrees (revolute) and metres (prismatic) -> rad and m."""
        values = np.asarray(q, dtype=float)
        return np.where(self.prismatic, values, np.deg2rad(values))

    def describe_configuration(self, q: FloatArray) -> str:
        """``[q1, ..., qn] deg`` for messages, a prismatic joint's value in m (``0.1 m``)."""
        parts = [
            f"{value:.4g} m" if sliding else f"{np.rad2deg(value):.4g}"
            for value, sliding in zip(np.asarray(q, dtype=float), self.prismatic, strict=True)
        ]
        return "[" + ", ".join(parts) + "] deg"

    @property
    def joint_limits(self) -> FloatArray:
        """(n, 2) joint limits [rad, or m if prismatic]; ``[-pi, pi]`` where none is given."""
        return np.array(
            [j.limits if j.limits is not None else (-np.pi, np.pi) for j in self.joints]
        )

    def with_tool(self, tool: FloatArray) -> RobotDescription:
        return replace(self, tool=np.asarray(tool, dtype=float))

    def with_gravity(self, gravity: FloatArray) -> RobotDescription:
        return replace(self, gravity=np.asarray(gravity, dtype=float))

    def with_payload(self, payload: Payload | None) -> RobotDescription:
        return replace(self, payload=payload)

    def with_task(self, task: Task) -> RobotDescription:
        return replace(self, task=task)

    def with_torque_scale(self, scale: FloatArray) -> RobotDescription:
        """Every joint's torque bounds multiplied by ``scale[i]`` (> 0)."""
        joints = tuple(
            replace(
                j,
                actuator=replace(
                    j.actuator,
                    torque_lower=j.actuator.torque_lower * s,
                    torque_upper=j.actuator.torque_upper * s,
                ),
            )
            for j, s in zip(self.joints, np.asarray(scale, dtype=float), strict=True)
        )
        return replace(self, joints=joints)

    def to_dict(self) -> dict[str, object]:
        """Plain-data form (JSON-serialisable, no source path): the model and the task."""

        def inertial(i: Inertial) -> dict[str, object]:
            return {"mass": i.mass, "com": i.com.tolist(), "inertia": i.inertia.tolist()}

        return {
            "name": self.name,
            "task": list(self.task.components),
            "tool": self.tool.tolist(),
            "gravity": self.gravity.tolist(),
            "payload": None
            if self.payload is None
            else {"mass": self.payload.mass, "inertia": self.payload.inertia.tolist()},
            "joints": [
                {
                    "name": j.name,
                    "kind": j.kind,
                    "placement": j.placement.tolist(),
                    "axis": j.axis.tolist(),
                    "link_frame": j.link_frame.tolist(),
                    "limits": None if j.limits is None else list(j.limits),
                    "inertial": inertial(j.inertial),
                    "actuator": {
                        "gear_ratio": j.actuator.gear_ratio,
                        "rotor_inertia": j.actuator.rotor_inertia,
                        "torque_lower": j.actuator.torque_lower,
                        "torque_upper": j.actuator.torque_upper,
                        "motor_speed_max": j.actuator.motor_speed_max,
                        # stated only when present: older plain data and fingerprints stay
                        **(
                            {}
                            if j.actuator.ratings is None
                            else {"ratings": j.actuator.ratings.to_dict()}
                        ),
                        **_friction_of(j.actuator),
                    },
                }
                for j in self.joints
            ],
        }

    @staticmethod
    def from_dict(data: dict[str, object]) -> RobotDescription:
        """Inverse of :meth:`to_dict` (used to ship a robot to worker processes as plain data)."""
        payload = data.get("payload")
        joints = []
        for j in data["joints"]:  # type: ignore[attr-defined]
            joints.append(
                Joint(
                    name=j["name"],
                    kind=j.get("kind", "revolute"),
                    placement=np.array(j["placement"]),
                    axis=np.array(j["axis"]),
                    link_frame=np.array(j["link_frame"]),
                    limits=None if j["limits"] is None else tuple(j["limits"]),
                    inertial=Inertial(
                        j["inertial"]["mass"],
                        np.asarray(j["inertial"]["com"]),
                        np.asarray(j["inertial"]["inertia"]),
                    ),
                    actuator=_actuator(j["actuator"]),
                )
            )
        return RobotDescription(
            name=str(data["name"]),
            joints=tuple(joints),
            tool=np.array(data["tool"]),
            gravity=np.array(data["gravity"]),
            payload=None
            if payload is None
            else Payload(payload["mass"], np.array(payload["inertia"])),  # type: ignore[index]
            task=Task(tuple(data.get("task", Task().components))),  # type: ignore[arg-type]
        )

    def fingerprint(self) -> str:
        """A content hash of everything the dynamics depend on (cache key for compiled code).

        The task is left out: selecting other twist components changes no dynamics term.
        """
        data = self.to_dict()
        del data["task"]
        for joint in data["joints"]:  # type: ignore[attr-defined]
            for key in ("ratings", "viscous_friction", "coulomb_friction"):
                joint["actuator"].pop(key, None)  # ratings and friction change no model term
        text = json.dumps(data, sort_keys=True, separators=(",", ":"))
        return hashlib.sha256(text.encode()).hexdigest()[:16]


def _friction_of(actuator: Actuator) -> dict[str, float]:
    """The actuator's friction coefficients, stated only when present (older plain data and
    fingerprints stay as they were)."""
    values = {
        "viscous_friction": actuator.viscous_friction,
        "coulomb_friction": actuator.coulomb_friction,
    }
    return {key: value for key, value in values.items() if value != 0.0}


def _actuator(data: dict[str, object]) -> Actuator:
    """An :class:`Actuator` from the plain data of :meth:`RobotDescription.to_dict`."""
    fields = dict(data)
    ratings = fields.pop("ratings", None)
    return Actuator(
        **fields,  # type: ignore[arg-type]
        ratings=None if ratings is None else ActuatorRatings(**ratings),  # type: ignore[arg-type]
    )
