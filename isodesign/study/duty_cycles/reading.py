"""A study's duty cycles read and checked: the ``duty_cycles`` block as :class:`Trajectory`
objects, and the drive ratings the requirements on them need.

A generated cycle is computed here (Ruckig, a few moves), a logged one read from its CSV file
(relative to the study file), so every error in a cycle is found before anything runs. Keys
of the duty library (``waypoints.0.q``, 0-based) are reported as the study's
(``duty_cycles.<name>.waypoints.1.q``, entries counted from 1).
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from isodesign.description.robot import RobotDescription
from isodesign.duty.trajectory import Trajectory
from isodesign.errors import ConfigError
from isodesign.study.study_file_schema import GeneratedCycleSpec, LoggedCycleSpec, StudyFile

_LIST_ENTRY = re.compile(r"^(waypoints)\.(\d+)")


def _study_key(name: str, key: str | None) -> str:
    """The duty library's key of cycle ``name`` as a study key (list entries from 1)."""
    if not key:
        return f"duty_cycles.{name}"
    key = _LIST_ENTRY.sub(lambda m: f"{m.group(1)}.{int(m.group(2)) + 1}", key)
    return f"duty_cycles.{name}.{key}"


def _to_radians(values: list[float], robot: RobotDescription, units: str) -> np.ndarray:
    """Joint values or rates in the cycle's ``units`` as SI (prismatic joints stay in m)."""
    array = np.asarray(values, dtype=float)
    if units != "deg" or array.size != robot.dof:
        return array
    return np.where(robot.prismatic, array, np.deg2rad(array))


def _check_waypoint(
    q: list[float], robot: RobotDescription, units: str, file: Path, key: str
) -> None:
    """ConfigError unless ``q`` has a value per joint within its limits, told in ``units``."""
    if len(q) != robot.dof:
        raise ConfigError(
            f"{len(q)} joint values given, the robot has {robot.dof} joints", file=file, key=key
        )
    limits = robot.joint_limits
    values = _to_radians(q, robot, units)
    for j in np.flatnonzero((values < limits[:, 0]) | (values > limits[:, 1])):
        unit = "m" if robot.prismatic[j] else units
        low, high = limits[j] if unit != "deg" else np.rad2deg(limits[j])
        raise ConfigError(
            f"joint {j + 1} at {q[j]:g} {unit} is outside its limits [{low:g}, {high:g}] {unit}",
            file=file,
            key=key,
        )


def _generated(
    name: str, spec: GeneratedCycleSpec, robot: RobotDescription, file: Path
) -> Trajectory:
    from isodesign.duty.generation import generate_trajectory
    from isodesign.duty.waypoints import MotionLimits, Waypoint

    for index, waypoint in enumerate(spec.waypoints, start=1):
        _check_waypoint(
            waypoint.q, robot, spec.units, file, f"duty_cycles.{name}.waypoints.{index}.q"
        )
    waypoints = [
        Waypoint(_to_radians(w.q, robot, spec.units), w.dwell, w.payload) for w in spec.waypoints
    ]
    limits = MotionLimits(
        *(
            _to_radians(getattr(spec.limits, kind), robot, spec.units)
            for kind in ("velocity", "acceleration", "jerk")
        )
    )
    try:
        return generate_trajectory(
            name,
            waypoints,
            limits,
            robot.joint_limits,
            sample_period=spec.sample_period,
            closed=spec.closed,
        )
    except ConfigError as error:
        raise ConfigError(error.detail, file=file, key=_study_key(name, error.key)) from None


def _logged(name: str, spec: LoggedCycleSpec, robot: RobotDescription, file: Path) -> Trajectory:
    from isodesign.duty.cycle_csv import read_logged_cycle

    path = file.parent / spec.file
    if not path.is_file():
        raise ConfigError(f"cycle file {path} not found", file=file, key=f"duty_cycles.{name}.file")
    try:
        return read_logged_cycle(path, robot, name=name)
    except ConfigError as error:
        if error.file is not None:
            raise
        raise ConfigError(error.detail, file=file, key=_study_key(name, error.key)) from None


def read_duty_cycles(
    spec: StudyFile, robot: RobotDescription, file: Path
) -> tuple[Trajectory, ...]:
    """The study's duty cycles in the order of the file, checked against ``robot``.

    Raises:
        ConfigError: A cycle that cannot be read or generated (study or CSV file and key named),
            or a requirement on a cycle that does not exist or on a joint without a rating.
    """
    cycles = tuple(
        _logged(name, cycle, robot, file)
        if isinstance(cycle, LoggedCycleSpec)
        else _generated(name, cycle, robot, file)
        for name, cycle in (spec.duty_cycles or {}).items()
    )
    _check_duty_requirements(spec, robot, file)
    return cycles


def _check_names(asked: list[str] | None, spec: StudyFile, file: Path, key: str) -> None:
    """Every cycle name in ``asked`` (at ``key``) is one of the study's ``duty_cycles``."""
    names = list(spec.duty_cycles or {})
    for index, name in enumerate(asked or (), start=1):
        if name not in names:
            raise ConfigError(
                f"unknown duty cycle {name!r} (cycles: {', '.join(names) or 'none'})",
                file=file,
                key=f"{key}.{index}",
            )


def _check_duty_requirements(spec: StudyFile, robot: RobotDescription, file: Path) -> None:
    """The cycles the requirements and the sizing name exist; a gate on cycles or holding has
    a rated torque at every joint of the robot file (the catalogue's variant brings its own)."""
    if spec.sizing is not None:
        asked = spec.sizing.requirements.duty_cycles
        _check_names(asked, spec, file, "sizing.requirements.duty_cycles")
    requirements = spec.requirements
    if requirements is None:
        return
    _check_names(requirements.duty_cycles, spec, file, "requirements.duty_cycles")
    gated = "duty_cycles" if requirements.duty_cycles else "holding" if requirements.holding else ""
    if not gated or getattr(spec.sizing, "method", None) == "catalogue":
        return
    for number, joint in enumerate(robot.joints, start=1):
        ratings = joint.actuator.ratings
        if ratings is None or ratings.rated_torque is None:
            raise ConfigError(
                f"joint {number} ({joint.name}) has no rated_torque: the gate checks the RMS "
                f"(and holding) torque against it; state joints.{number}.rated_torque in the "
                "robot file",
                file=file,
                key=f"requirements.{gated}",
            )


def sizing_duty_cycles(spec: StudyFile, cycles: tuple[Trajectory, ...]) -> tuple[Trajectory, ...]:
    """The study's ``cycles`` that ``sizing.requirements.duty_cycles`` names, in its order:
    those a catalogue selection carries within every rating (every sizing reports the rated
    torque they need)."""
    asked = [] if spec.sizing is None else spec.sizing.requirements.duty_cycles or []
    by_name = {cycle.name: cycle for cycle in cycles}
    return tuple(by_name[name] for name in asked)
