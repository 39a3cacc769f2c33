"""Which actuator a kinematic singularity overloads.

Near a singular configuration ``J^-1 ~ v sigma_min^-1 u^T`` (``v`` the right singular vector of
the smallest singular value), so the rows of ``R = A J^-1`` grow like ``A v / sigma_min``: the
joint with the largest ``|(A v)_i| / tau_i`` needs unbounded torque first.
"""

from __future__ import annotations

import numpy as np

from isodesign.arrays import FloatArray
from isodesign.description.robot import RobotDescription
from isodesign.dynamics.compiled import compiled_model


def singular_joint(robot: RobotDescription, q: FloatArray) -> int:
    """The 1-based joint whose required torque diverges first at configuration ``q`` [rad]."""
    terms = compiled_model(robot).evaluate(np.atleast_2d(np.asarray(q, dtype=float)))
    mass, jacobian = terms.mass_matrix[0], terms.jacobian[0]
    direction = np.linalg.svd(jacobian)[2][-1]
    bounds = np.minimum(robot.torque_upper, -robot.torque_lower)
    return int(np.argmax(np.abs(mass @ direction) / bounds)) + 1
