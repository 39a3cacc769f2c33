"""Robot descriptions: the numeric robot and the YAML/URDF files it is read from.

Package map:

- ``robot``: the validated numeric description (kinematics, inertia, actuators).
- ``robot_file_schema``: the robot file format, checked key by key (pydantic).
- ``robot_file_reader``: a robot file or a built-in robot name into a ``RobotDescription``.
- ``builtin``: the robot files shipped with isodesign.
- ``dh``: Denavit-Hartenberg tables into joint placements, link frames and inertials.
- ``urdf``: the serial chain of a URDF (read by pinocchio); ``urdf_hint``: what to write when a
  URDF is given where a robot file is expected.
- ``task``: which components of the operational twist the analysis is about.
- ``units``: warnings for values that look like the wrong unit.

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
