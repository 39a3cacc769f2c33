"""Warnings for robot-file values that look like the wrong unit (degrees, millimetres).

Robot files are in SI units and radians. An angle beyond a full turn (``alpha: -90``,
``limits: [-160, 160]``) was almost surely written in degrees, and a length above
:data:`LENGTH_LIMIT` (``d: 243.5``) in millimetres. The file still loads as written: the
warning names the file and the key and says what was probably meant. Joint values read as
radians (a study without ``units: deg``, ``analyse --q`` without ``--deg``) get the same
test: :func:`degrees_hint`.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from isodesign.description.robot import RobotDescription

if TYPE_CHECKING:  # the schema imports pydantic: not for the joint-value hint
    from isodesign.description.robot_file_schema import DHJointSpec, RobotFileSpec

ANGLE_LIMIT = 2.0 * math.pi + 1e-9
"""Largest angle [rad] not taken as a sign of degrees: one full turn (a joint range of
``[-2 pi, 2 pi]`` is common)."""
LENGTH_LIMIT = 10.0
"""Largest length [m] not taken as a sign of millimetres: longer than any arm's link."""
JOINT_SPEED_LIMIT = 100.0
"""Largest joint speed [rad/s] not taken as a sign of rpm (a revolute joint's rating)."""
KELVIN_ABOVE = 273.0
"""A winding temperature limit [degC] above this looks like kelvin."""


class UnitWarning(UserWarning):
    """A robot-file value that looks like degrees or millimetres where radians or metres are read."""


def _numbers(values: Sequence[float]) -> str:
    return ", ".join(f"{v:g}" for v in values)


def _warn(file: Path | None, key: str, message: str) -> None:
    where = f"{key}: " if file is None else f"{file}: {key}: "
    warnings.warn(where + message, UnitWarning, stacklevel=4)


def check_angles(file: Path, key: str, values: Sequence[float]) -> None:
    if any(abs(v) > ANGLE_LIMIT for v in values):
        written = ", ".join(f"{v:g}*deg" for v in values)
        meant = _numbers([math.radians(v) for v in values])
        shown = _numbers(values) if len(values) == 1 else f"[{_numbers(values)}]"
        _warn(
            file,
            key,
            f"{shown} rad is more than a full turn: it looks like degrees; write "
            f"{written if len(values) == 1 else '[' + written + ']'} ({meant} rad) if degrees "
            "were meant",
        )


def check_lengths(file: Path | None, key: str, values: Sequence[float]) -> None:
    """Warn if a length [m] looks like millimetres (``file`` None: a command-line option)."""
    if any(abs(v) > LENGTH_LIMIT for v in values):
        shown = _numbers(values) if len(values) == 1 else f"[{_numbers(values)}]"
        meant = [v / 1000.0 for v in values]
        written = _numbers(meant) if len(values) == 1 else f"[{_numbers(meant)}]"
        _warn(
            file,
            key,
            f"{shown} m is longer than an arm: it looks like millimetres; write {written} "
            "if millimetres were meant",
        )


def warn_unlikely_units(spec: RobotFileSpec, joints: Sequence[DHJointSpec], file: Path) -> None:
    """One :class:`UnitWarning` per DH-file value that looks like degrees or millimetres (the
    URDF reader checks ``locked_joints`` the same way)."""
    for i, joint in enumerate(joints, start=1):
        prefix = f"joints.{i}"
        check_angles(file, f"{prefix}.alpha", [joint.alpha])
        check_angles(file, f"{prefix}.offset", [joint.offset])
        check_lengths(file, f"{prefix}.a", [joint.a])
        check_lengths(file, f"{prefix}.d", [joint.d])
        check_lengths(file, f"{prefix}.com", list(joint.com))
        if joint.limits is not None:
            check = check_lengths if joint.type == "prismatic" else check_angles
            check(file, f"{prefix}.limits", list(joint.limits))
        check_drive_ratings(file, prefix, joint)
    check_lengths(file, "tool", list(spec.tool))


def check_drive_ratings(file: Path, prefix: str, joint: DHJointSpec) -> None:
    """Warn if a joint speed [rad/s] looks like rpm or a temperature [degC] like kelvin."""
    speed = joint.max_speed
    if speed is not None and joint.type == "revolute" and speed > JOINT_SPEED_LIMIT:
        _warn(
            file,
            f"{prefix}.max_speed",
            f"{speed:g} rad/s is faster than an arm's joint: it looks like rpm; write "
            f"{speed * math.pi / 30:g} if rpm were meant",
        )
    limit = joint.max_winding_temperature
    if limit is not None and limit > KELVIN_ABOVE:
        _warn(
            file,
            f"{prefix}.max_winding_temperature",
            f"{limit:g} degC looks like kelvin; write {limit - 273.15:g} if kelvin were meant",
        )


def joints_beyond_a_turn(robot: RobotDescription, q: ArrayLike) -> list[int]:
    """Revolute joints (from 1) with a value in ``q`` ((m, n) or (n,), rad) beyond a full turn."""
    values = np.atleast_2d(np.asarray(q, dtype=float))
    largest = np.max(np.abs(values), axis=0) if values.size else np.zeros(robot.dof)
    return [
        i
        for i, (joint, value) in enumerate(zip(robot.joints, largest, strict=True), start=1)
        if not joint.is_prismatic and value > ANGLE_LIMIT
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
