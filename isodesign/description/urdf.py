"""The serial chain of a URDF (read by pinocchio) -> description joints.

Pinocchio merges fixed links into the moving bodies, so every revolute joint on the path from
the root to the ``tip`` frame gives one :class:`~isodesign.description.robot.Joint`:
``placement`` = ``model.jointPlacements[j]``, the axis of the joint model, the body inertial
``model.inertias[j]`` (already in the joint frame) and an identity link frame, except for the
last joint, whose link frame is the tip frame's placement (so ``tool`` is in the tip frame).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pinocchio as pin

from isodesign.description.robot import Inertial, Joint
from isodesign.description.schema import RobotFileSpec, URDFJointSpec, parse_spec
from isodesign.errors import ConfigError

AXIS_TOLERANCE = 1e-12
"""Largest linear part of a joint's motion subspace still taken as a pure rotation."""


def joint_axes(model: pin.Model) -> list[np.ndarray | None]:
    """Per joint id, the rotation axis in the joint frame, or None if the joint is not revolute.

    Read from the motion subspace ``S`` at the neutral configuration, so every revolute model
    (RX/RY/RZ, unaligned, and the continuous "unbounded" ones) is covered alike.
    """
    data = model.createData()
    pin.forwardKinematics(model, data, pin.neutral(model))
    axes: list[np.ndarray | None] = [None]
    for joint_id in range(1, model.njoints):
        subspace = np.asarray(data.joints[joint_id].S, dtype=float)
        if subspace.size != 6:
            axes.append(None)
            continue
        motion = subspace.reshape(6)
        revolute = np.abs(motion[:3]).max() <= AXIS_TOLERANCE and np.linalg.norm(motion[3:]) > 0.5
        axes.append(motion[3:].copy() if revolute else None)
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


def chain_to_tip(model: pin.Model, tip: str, *, file: Path) -> tuple[list[int], pin.Frame]:
    """Joint ids from the root to ``tip``'s parent joint, checked revolute and serial."""
    if not model.existFrame(tip):
        frames = ", ".join(frame.name for frame in model.frames if frame.type == pin.FrameType.BODY)
        raise ConfigError(
            f"frame {tip!r} not found in the URDF (links: {frames})", file=file, key="tip"
        )
    frame = model.frames[model.getFrameId(tip)]
    path = []
    joint_id = frame.parentJoint
    while joint_id != 0:
        path.append(joint_id)
        joint_id = model.parents[joint_id]
    path.reverse()
    if not path:
        raise ConfigError(
            f"frame {tip!r} is fixed to the base: no joints to it", file=file, key="tip"
        )
    off_path = [model.names[j] for j in range(1, model.njoints) if j not in path]
    if off_path:
        raise ConfigError(
            f"joints {off_path} are not on the path from the root to {tip!r}; "
            "only serial chains are supported (fix them in the URDF or choose another tip)",
            file=file,
            key="tip",
        )
    axes = joint_axes(model)
    for j in path:
        if axes[j] is None:
            raise ConfigError(
                f"joint {model.names[j]!r} is a {model.joints[j].shortname()}; "
                "only revolute and continuous joints are supported",
                file=file,
                key="urdf",
            )
    return path, frame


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
    path, tip_frame = chain_to_tip(model, spec.tip, file=file)
    axes = joint_axes(model)
    names = [model.names[j] for j in path]
    if spec.joints is None:
        entries = [URDFJointSpec() for _ in path]
    else:
        if len(spec.joints) != len(path):
            raise ConfigError(
                f"{len(spec.joints)} entries, but the chain to {spec.tip!r} has {len(path)} "
                f"revolute joints {names}",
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
        joints.append(
            Joint(
                name=name,
                placement=model.jointPlacements[joint_id].homogeneous,
                axis=axes[joint_id],
                inertial=Inertial(
                    float(inertia.mass), np.array(inertia.lever), np.array(inertia.inertia)
                ),
                actuator=entry.to_actuator(effort_limit=effort),
                link_frame=tip_frame.placement.homogeneous if is_last else np.eye(4),
                limits=entry.limits if entry.limits is not None else _urdf_limits(model, joint_id),
            )
        )
    return tuple(joints)
