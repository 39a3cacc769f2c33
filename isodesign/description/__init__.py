"""Robot descriptions: the numeric robot and the YAML/URDF files it is read from."""

from isodesign.description.builtin import builtin_robot_names
from isodesign.description.loader import load_robot, validate_robot_file
from isodesign.description.robot import Actuator, Inertial, Joint, Payload, RobotDescription
from isodesign.description.schema import InertiaWarning, RobotFileNotice
from isodesign.description.task import Task

__all__ = [
    "Actuator",
    "InertiaWarning",
    "Inertial",
    "Joint",
    "Payload",
    "RobotDescription",
    "RobotFileNotice",
    "Task",
    "builtin_robot_names",
    "load_robot",
    "validate_robot_file",
]
