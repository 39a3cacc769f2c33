"""Which actuator a kinematic singularity overloads.

Near a singular configuration ``J^-1 ~ v sigma_min^-1 u^T`` (``v`` the right singular vector of
the smallest singular value), so the rows of ``R = A J^-1`` grow like ``A v / sigma_min``: the
joint with the largest ``|(A v)_i| / tau_i`` needs unbounded torque first.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from isodesign.description.robot import FloatArray, RobotDescription
from isodesign.reference.pinocchio_model import build_pinocchio_model


def singular_joint(robot: RobotDescription, q: FloatArray) -> int:
    """The 1-based joint whose required torque diverges first at configuration ``q`` [rad]."""
    reference = build_pinocchio_model(robot)
    config = np.asarray(q, dtype=float)
    mass = np.array(pin.crba(reference.model, reference.data, config))
    mass = np.triu(mass) + np.triu(mass, 1).T
    jacobian = pin.computeFrameJacobian(
        reference.model, reference.data, config, reference.tool_frame_id, pin.LOCAL_WORLD_ALIGNED
    )
    direction = np.linalg.svd(jacobian)[2][-1]
    bounds = np.minimum(robot.torque_upper, -robot.torque_lower)
    return int(np.argmax(np.abs(mass @ direction) / bounds)) + 1
