"""Joint values that look like degrees where radians are read.

Joint values are radians (metres for a prismatic joint). A revolute joint's value beyond a
full turn was almost surely written in degrees: a study without ``units: deg``, or
``analyse --q`` without ``--deg``. The values are used as written; the hint says what was
probably meant.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from isodesign.description.robot import RobotDescription


class UnitWarning(UserWarning):
    """A value that looks like the wrong unit (degrees where radians are read)."""


FULL_TURN = 2.0 * math.pi + 1e-9
"""Largest revolute joint value [rad] not taken as a sign of degrees (a range of
``[-2 pi, 2 pi]`` is common)."""


def joints_beyond_a_turn(robot: RobotDescription, q: ArrayLike) -> list[int]:
    """Revolute joints (from 1) with a value in ``q`` ((m, n) or (n,), rad) beyond a full turn."""
    values = np.atleast_2d(np.asarray(q, dtype=float))
    largest = np.max(np.abs(values), axis=0) if values.size else np.zeros(robot.dof)
    return [
        i
        for i, (joint, value) in enumerate(zip(robot.joints, largest, strict=True), start=1)
        if not joint.is_prismatic and value > FULL_TURN
    ]


def degrees_hint(robot: RobotDescription, q: ArrayLike, remedy: str) -> str | None:
    """A one-line hint if ``q`` [rad] looks like degrees, naming the joints and ``remedy``."""
    joints = joints_beyond_a_turn(robot, q)
    if not joints:
        return None
    values = np.atleast_2d(np.asarray(q, dtype=float))
    largest = max(float(np.max(np.abs(values[:, j - 1]))) for j in joints)
    names = ", ".join(f"q{j}" for j in joints)
    return (
        f"{names} reach up to {largest:g} rad, more than a full turn: the values look like degrees; "
        f"{remedy} if they are"
    )
