"""Build a pinocchio model from a :class:`RobotDescription` (the independent reference).

The model has one revolute or prismatic joint per description joint, the link inertias (plus payload on
the last body), ``model.armature`` set to the reflected rotor inertias ``G^2 J_m`` and an
operational frame named :data:`TOOL_FRAME` at the tool point.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from isodesign.arrays import FloatArray
from isodesign.description.robot import RobotDescription

TOOL_FRAME = "isodesign_tool"


@dataclass(frozen=True, eq=False)
class PinocchioReference:
    """A pinocchio model and data with the id of the operational frame."""

    model: pin.Model
    data: pin.Data
    tool_frame_id: int

    def tool_jacobian(self, q: FloatArray) -> FloatArray:
        """(6, n) Jacobian of the operational point at ``q``, rows ``[v; w]`` in base-frame axes."""
        return np.array(
            pin.computeFrameJacobian(
                self.model, self.data, q, self.tool_frame_id, pin.LOCAL_WORLD_ALIGNED
            )
        )


_ALIGNED = {
    "revolute": (pin.JointModelRX, pin.JointModelRY, pin.JointModelRZ),
    "prismatic": (pin.JointModelPX, pin.JointModelPY, pin.JointModelPZ),
}
_UNALIGNED = {
    "revolute": pin.JointModelRevoluteUnaligned,
    "prismatic": pin.JointModelPrismaticUnaligned,
}


def _joint_model(axis: FloatArray, kind: str) -> pin.JointModel:
    for unit, joint_type in enumerate(_ALIGNED[kind]):
        if np.allclose(axis, np.eye(3)[unit], atol=1e-15):
            return joint_type()
    return _UNALIGNED[kind](np.asarray(axis, dtype=float))


def build_pinocchio_model(robot: RobotDescription) -> PinocchioReference:
    """The pinocchio model of ``robot`` (gravity, armature, payload and tool frame included)."""
    model = pin.Model()
    model.name = robot.name
    parent = 0
    for joint in robot.joints:
        placement = pin.SE3(np.array(joint.placement[:3, :3]), np.array(joint.placement[:3, 3]))
        parent = model.addJoint(parent, _joint_model(joint.axis, joint.kind), placement, joint.name)
        inertial = joint.inertial
        model.appendBodyToJoint(
            parent,
            pin.Inertia(inertial.mass, np.array(inertial.com), np.array(inertial.inertia)),
            pin.SE3.Identity(),
        )
    tool = robot.tool_in_joint_frame
    if robot.payload is not None:
        rotation = robot.joints[-1].link_frame[:3, :3]
        payload_inertia = rotation @ robot.payload.inertia @ rotation.T
        model.appendBodyToJoint(
            parent,
            pin.Inertia(robot.payload.mass, np.array(tool), payload_inertia),
            pin.SE3.Identity(),
        )
    frame = pin.Frame(
        TOOL_FRAME, parent, pin.SE3(np.eye(3), np.array(tool)), pin.FrameType.OP_FRAME
    )
    tool_frame_id = model.addFrame(frame)
    model.armature = np.array([j.actuator.reflected_inertia for j in robot.joints])
    model.gravity.linear = np.array(robot.gravity)
    return PinocchioReference(model, model.createData(), tool_frame_id)
