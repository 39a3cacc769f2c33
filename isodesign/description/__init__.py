"""Robot descriptions: the numeric robot and the YAML/URDF files it is read from.

Names are re-exported lazily, so that importing the numeric robot
(:mod:`~isodesign.description.robot`) does not import the file schema (pydantic).
"""

from __future__ import annotations

from isodesign._lazy import lazy_exports

_EXPORTS = {
    "builtin_robot_names": "builtin",
    "load_robot": "robot_file_reader",
    "validate_robot_file": "robot_file_reader",
    "Actuator": "robot",
    "Inertial": "robot",
    "Joint": "robot",
    "Payload": "robot",
    "RobotDescription": "robot",
    "DrivesNotStatedNotice": "robot_file_schema",
    "InertiaWarning": "robot_file_schema",
    "RobotFileNotice": "robot_file_schema",
    "Task": "task",
}

__all__ = sorted(_EXPORTS)

__getattr__ = lazy_exports(__name__, _EXPORTS)
