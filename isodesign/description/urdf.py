"""The serial chain of a URDF (read by pinocchio) -> description joints.

Pinocchio merges fixed links into the moving bodies, so every revolute or prismatic joint on
the path from the root to the ``tip`` frame gives one
:class:`~isodesign.description.robot.Joint`: ``placement`` = ``model.jointPlacements[j]``, the
axis of the joint model, the body inertial ``model.inertias[j]`` (already in the joint frame)
and an identity link frame, except for the last joint, whose link frame is the tip frame's
placement (so ``tool`` is in the tip frame).

Joints off that path (gripper fingers) and the joints named in ``locked_joints`` are locked,
at 0 or at the stated value, with pinocchio's ``buildReducedModel``: their bodies become part
of the body they hang from, so their inertia stays in the model.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Mapping
from pathlib import Path

import numpy as np
import pinocchio as pin

from isodesign.description.robot import Inertial, Joint, JointKind
from isodesign.description.robot_file_schema import (
    DrivesNotStatedNotice,
    RobotFileNotice,
    RobotFileSpec,
    URDFJointSpec,
    parse_spec,
)
from isodesign.description.units import check_angles, check_lengths
from isodesign.errors import ConfigError

AXIS_TOLERANCE = 1e-12
"""Largest linear (angular) part of a joint's motion subspace still taken as a pure rotation
(translation)."""
PLACEMENT_TOLERANCE = 1e-12
"""Frames of one name closer than this [m, rad] are one place (a link and its fixed joint)."""


def joint_axes(model: pin.Model) -> list[tuple[JointKind, np.ndarray] | None]:
    """Per joint id, ``(kind, axis in the joint frame)``, or None for other joint types.

    Read from the motion subspace ``S`` (linear part first) at the neutral configuration, so
    every revolute and prismatic model (X/Y/Z, unaligned, and the continuous "unbounded"
    revolute ones) is covered alike.
    """
    data = model.createData()
    pin.forwardKinematics(model, data, pin.neutral(model))
    axes: list[tuple[JointKind, np.ndarray] | None] = [None]
    for joint_id in range(1, model.njoints):
        subspace = np.asarray(data.joints[joint_id].S, dtype=float)
        if subspace.size != 6:
            axes.append(None)
            continue
        linear, angular = subspace.reshape(6)[:3], subspace.reshape(6)[3:]
        if np.abs(linear).max() <= AXIS_TOLERANCE and np.linalg.norm(angular) > 0.5:
            axes.append(("revolute", angular.copy()))
        elif np.abs(angular).max() <= AXIS_TOLERANCE and np.linalg.norm(linear) > 0.5:
            axes.append(("prismatic", linear.copy()))
        else:
            axes.append(None)
    return axes


def read_urdf_model(urdf_path: Path, *, file: Path) -> pin.Model:
    """The fixed-base pinocchio model of ``urdf_path`` (errors reported against ``file``)."""
    if not urdf_path.is_file():
        raise ConfigError(f"URDF file not found: {urdf_path}", file=file, key="urdf")
    try:
        return pin.buildModelFromUrdf(str(urdf_path))
    except (RuntimeError, ValueError) as exc:
        raise ConfigError(
            f"pinocchio cannot read {urdf_path}: {exc}", file=file, key="urdf"
        ) from None


def _same_place(model: pin.Model, frames: list[pin.Frame]) -> bool:
    first = frames[0]
    return all(
        f.parentJoint == first.parentJoint
        and np.abs(f.placement.homogeneous - first.placement.homogeneous).max()
        <= PLACEMENT_TOLERANCE
        for f in frames[1:]
    )


def find_frame(model: pin.Model, name: str, *, file: Path, key: str = "tip") -> pin.Frame:
    """The frame called ``name``; one place named by several frames (a link and the fixed joint
    that carries it) counts as one.

    Raises:
        ConfigError: No frame has that name, or frames of that name are at different places;
            the message lists the candidates.
    """
    matches = [frame for frame in model.frames if frame.name == name]
    if not matches:
        links = ", ".join(frame.name for frame in model.frames if frame.type == pin.FrameType.BODY)
        raise ConfigError(
            f"frame {name!r} not found in the URDF (links: {links})", file=file, key=key
        )
    if len(matches) > 1 and not _same_place(model, matches):
        candidates = "; ".join(
            f"{frame.type.name.lower()} frame on joint {model.names[frame.parentJoint]!r}"
            for frame in matches
        )
        raise ConfigError(
            f"{len(matches)} frames of the URDF are called {name!r}, at different places "
            f"({candidates}); name the link of the operational point",
            file=file,
            key=key,
        )
    bodies = [frame for frame in matches if frame.type == pin.FrameType.BODY]
    return (bodies or matches)[0]


def _path_to(model: pin.Model, frame: pin.Frame) -> list[int]:
    path = []
    joint_id = frame.parentJoint
    while joint_id != 0:
        path.append(joint_id)
        joint_id = model.parents[joint_id]
    return path[::-1]


def _locked_configuration(model: pin.Model, locked: Mapping[int, float]) -> np.ndarray:
    """The neutral configuration with the locked joints at their values [rad or m]."""
    q = pin.neutral(model)
    for joint_id, value in locked.items():
        joint_model = model.joints[joint_id]
        if joint_model.nq == 2:  # continuous: (cos, sin)
            q[joint_model.idx_q : joint_model.idx_q + 2] = (math.cos(value), math.sin(value))
        else:
            q[joint_model.idx_q] = value
    return q


def _locked_joints(
    model: pin.Model, path: list[int], requested: Mapping[str, float], *, file: Path, tip: str
) -> dict[int, float]:
    """Joint ids to lock, with their values: every joint off the path (0 unless requested)
    and the requested ones."""
    locked: dict[int, float] = {}
    for name, value in requested.items():
        if not model.existJointName(name):
            names = ", ".join(model.names[j] for j in range(1, model.njoints))
            raise ConfigError(
                f"no joint {name!r} in the URDF (joints: {names})",
                file=file,
                key=f"locked_joints.{name}",
            )
        joint_id = model.getJointId(name)
        locked[joint_id] = float(value)
        kind = (joint_axes(model)[joint_id] or ("revolute",))[0]
        check = check_lengths if kind == "prismatic" else check_angles
        check(file, f"locked_joints.{name}", [float(value)])
    for joint_id in range(1, model.njoints):
        if joint_id not in path:
            locked.setdefault(joint_id, 0.0)
    if set(path) <= set(locked):
        raise ConfigError(
            f"every joint on the path to {tip!r} is locked", file=file, key="locked_joints"
        )
    return locked


def _notice_locked(
    model: pin.Model, locked: Mapping[int, float], *, file: Path, tip: str, requested: bool
) -> None:
    axes = joint_axes(model)
    values = ", ".join(
        f"{model.names[j]} = {value:g} {'m' if (axes[j] or ('',))[0] == 'prismatic' else 'rad'}"
        for j, value in sorted(locked.items())
    )
    key = "locked_joints" if requested else "tip"
    warnings.warn(
        f"{file}: {key}: locked {values} (joints off the path to {tip!r} at 0 unless "
        "locked_joints says otherwise); their links' inertia stays on the link they hang from",
        RobotFileNotice,
        stacklevel=4,
    )


def chain_to_tip(
    model: pin.Model,
    tip: str,
    *,
    file: Path,
    locked_joints: Mapping[str, float] | None = None,
) -> tuple[pin.Model, list[int], pin.Frame]:
    """The model with every joint off the path to ``tip`` (and each of ``locked_joints``)
    locked, the joint ids from its root to ``tip``'s parent joint, and the tip frame.

    Raises:
        ConfigError: Unknown or ambiguous tip frame or locked joint, a tip fixed to the base,
            or a joint on the path that is neither revolute nor prismatic.
    """
    path = _path_to(model, find_frame(model, tip, file=file))
    if not path:
        raise ConfigError(
            f"frame {tip!r} is fixed to the base: no joints to it", file=file, key="tip"
        )
    locked = _locked_joints(model, path, locked_joints or {}, file=file, tip=tip)
    if locked:
        reference = _locked_configuration(model, locked)
        reduced = pin.buildReducedModel(model, sorted(locked), reference)
        _notice_locked(model, locked, file=file, tip=tip, requested=bool(locked_joints))
        model = reduced
    frame = find_frame(model, tip, file=file)
    path = _path_to(model, frame)
    axes = joint_axes(model)
    for j in path:
        if axes[j] is None:
            raise ConfigError(
                f"joint {model.names[j]!r} is a {model.joints[j].shortname()}; "
                "only revolute, continuous and prismatic joints are supported",
                file=file,
                key="urdf",
            )
    return model, path, frame


def _urdf_limits(model: pin.Model, joint_id: int) -> tuple[float, float] | None:
    joint_model = model.joints[joint_id]
    if joint_model.nq != 1:  # continuous joints (cos, sin) have no limits
        return None
    lower = float(model.lowerPositionLimit[joint_model.idx_q])
    upper = float(model.upperPositionLimit[joint_model.idx_q])
    if math.isfinite(lower) and math.isfinite(upper) and lower < upper:
        return (lower, upper)
    return None


def urdf_joints(spec: RobotFileSpec, file: Path) -> tuple[Joint, ...]:
    """The description joints of a ``urdf:`` robot file ``file`` with top level ``spec``."""
    assert spec.urdf is not None and spec.tip is not None
    model = read_urdf_model((file.parent / spec.urdf).resolve(), file=file)
    model, path, tip_frame = chain_to_tip(
        model, spec.tip, file=file, locked_joints=spec.locked_joints
    )
    axes = joint_axes(model)
    names = [model.names[j] for j in path]
    if spec.joints is None:
        entries = [URDFJointSpec() for _ in path]
        warnings.warn(
            f"{file}: joints: not given, so every rotor inertia is taken as zero and the torque "
            "bounds are the URDF effort limits; add joints: entries with gear_ratio, "
            "rotor_inertia and a torque bound to state the drives",
            DrivesNotStatedNotice,
            stacklevel=3,
        )
    else:
        if len(spec.joints) != len(path):
            raise ConfigError(
                f"{len(spec.joints)} entries, but the chain to {spec.tip!r} has {len(path)} "
                f"joints {names}",
                file=file,
                key="joints",
            )
        entries = [
            parse_spec(URDFJointSpec, entry, file=file, prefix=f"joints.{i}")
            for i, entry in enumerate(spec.joints, start=1)
        ]
    joints = []
    for i, (joint_id, entry) in enumerate(zip(path, entries, strict=True), start=1):
        name = model.names[joint_id]
        if entry.name is not None and entry.name != name:
            raise ConfigError(
                f"{entry.name!r} does not match URDF joint {i} of the chain, {name!r}",
                file=file,
                key=f"joints.{i}.name",
            )
        effort = float(model.effortLimit[model.joints[joint_id].idx_v])
        has_bound = entry.motor_torque_bound is not None or entry.joint_torque_bound is not None
        if not has_bound and not (math.isfinite(effort) and effort > 0.0):
            raise ConfigError(
                f"the URDF gives joint {name!r} no effort limit; "
                "give motor_torque_bound or joint_torque_bound",
                file=file,
                key=f"joints.{i}",
            )
        inertia = model.inertias[joint_id]
        is_last = i == len(path)
        kind, axis = axes[joint_id]  # type: ignore[misc]
        limits = entry.limits if entry.limits is not None else _urdf_limits(model, joint_id)
        if kind == "prismatic" and limits is None:
            raise ConfigError(
                f"the URDF gives prismatic joint {name!r} no finite limits; "
                "give limits: [lower, upper] [m], its stroke",
                file=file,
                key=f"joints.{i}",
            )
        joints.append(
            Joint(
                name=name,
                kind=kind,
                placement=model.jointPlacements[joint_id].homogeneous,
                axis=axis,
                inertial=Inertial(
                    float(inertia.mass), np.array(inertia.lever), np.array(inertia.inertia)
                ),
                actuator=entry.to_actuator(effort_limit=effort),
                link_frame=tip_frame.placement.homogeneous if is_last else np.eye(4),
                limits=limits,
            )
        )
    return tuple(joints)
