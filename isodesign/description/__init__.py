"""Robot descriptions: the numeric robot and the YAML/URDF files it is read from.

Names are re-exported lazily, so that importing the numeric robot
(:mod:`~isodesign.description.robot`) does not import the file schema (pydantic).
"""

from __future__ import annotations

from isodesign._lazy import lazy_exports

_EXPORTS = {
    "builtin_robot_names": "builtin",
    "load_robot": "loader",
    "validate_robot_file": "loader",
    "Actuator": "robot",
    "Inertial": "robot",
    "Joint": "robot",
    "Payload": "robot",
    "RobotDescription": "robot",
    "DrivesNotStatedNotice": "schema",
    "InertiaWarning": "schema",
    "RobotFileNotice": "schema",
    "Task": "task",
}

__all__ = sorted(_EXPORTS)

__getattr__ = lazy_exports(__name__, _EXPORTS)
