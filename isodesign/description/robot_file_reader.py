"""Read a YAML robot file (or a built-in robot name) into a :class:`RobotDescription`.

Errors are :class:`~isodesign.errors.ConfigError` with the file and the dotted key path
(list entries counted from 1: ``joints.3.mass``). What loads but deserves a word is a warning:
a physically inconsistent but positive inertia an
:class:`~isodesign.description.robot_file_schema.InertiaWarning` (for a built-in file only through
:func:`validate_robot_file`: its comments state it), a value in a likely wrong unit a
:class:`~isodesign.description.units.UnitWarning`, a default or a locked URDF joint a
:class:`~isodesign.description.robot_file_schema.RobotFileNotice`.
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from isodesign.description.builtin import builtin_robot_names, builtin_robot_path, is_builtin_file
from isodesign.description.dh import DHRow, dh_joint_frames
from isodesign.description.robot import Inertial, Joint, Payload, RobotDescription
from isodesign.description.robot_file_schema import (
    DHJointSpec,
    InertiaWarning,
    RobotFileSpec,
    parse_spec,
    violates_triangle_inequality,
)
from isodesign.description.task import Task, default_task, parse_task
from isodesign.description.units import warn_unlikely_units
from isodesign.description.urdf_hint import refuse_urdf
from isodesign.errors import ConfigError


class _UniqueKeyLoader(yaml.SafeLoader):
    """A safe YAML loader that refuses repeated keys (PyYAML silently keeps the last one)."""

    def construct_mapping(self, node: yaml.MappingNode, deep: bool = False) -> dict[Any, Any]:
        seen: set[Any] = set()
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=deep)
            if key in seen:
                raise yaml.constructor.ConstructorError(
                    None, None, f"duplicate key {key!r}", key_node.start_mark
                )
            seen.add(key)
        return super().construct_mapping(node, deep=deep)


def read_robot_yaml(path: Path) -> dict[str, Any]:
    """The top-level mapping of a YAML robot file (repeated keys are an error)."""
    if not path.is_file():
        raise ConfigError("robot file not found", file=path)
    refuse_urdf(path)
    try:
        data = yaml.load(path.read_text(), Loader=_UniqueKeyLoader)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        problem = getattr(exc, "problem", None) or str(exc)
        raise ConfigError(f"YAML syntax error{where}: {problem}", file=path) from None
    if data is None:
        raise ConfigError("the robot file is empty", file=path)
    if not isinstance(data, dict):
        raise ConfigError(
            f"expected a mapping of keys (name:, dh:, joints:, ...), got {type(data).__name__}",
            file=path,
        )
    return data


def _resolve_source(source: str | Path) -> Path:
    path = Path(source)
    if path.is_file():
        return path
    if path.is_dir():
        raise ConfigError("is a directory, not a robot file", file=source)
    builtin = builtin_robot_path(str(source)) if isinstance(source, str) else None
    if builtin is not None:
        return builtin
    names = ", ".join(builtin_robot_names()) or "none"
    raise ConfigError(
        f"robot file not found, and not a built-in robot name (built-in robots: {names})",
        file=source,
    )


def _dh_joints(spec: RobotFileSpec, file: Path) -> tuple[Joint, ...]:
    entries = [
        parse_spec(DHJointSpec, entry, file=file, prefix=f"joints.{i}")
        for i, entry in enumerate(spec.joints or [], start=1)
    ]
    warn_unlikely_units(spec, entries, file)
    rows = [
        DHRow(
            a=e.a,
            alpha=e.alpha,
            d=e.d,
            offset=e.offset,
            inertial=Inertial(e.mass, np.array(e.com), np.array(e.inertia)),
            kind=e.type,
        )
        for e in entries
    ]
    frames = dh_joint_frames(rows, spec.dh)  # type: ignore[arg-type]
    return tuple(
        Joint(
            name=e.name or f"joint{i}",
            placement=f.placement,
            axis=f.axis,
            inertial=f.inertial,
            actuator=e.to_actuator(),
            link_frame=f.link_frame,
            limits=e.limits,
            kind=e.type,
        )
        for i, (e, f) in enumerate(zip(entries, frames, strict=True), start=1)
    )


def _check_kinematics_keys(spec: RobotFileSpec, file: Path) -> None:
    if spec.dh is None and spec.urdf is None:
        raise ConfigError(
            "missing kinematics: give dh: standard, dh: modified or urdf: PATH", file=file, key="dh"
        )
    if spec.dh is not None and spec.urdf is not None:
        raise ConfigError("give either dh: or urdf:, not both", file=file, key="urdf")
    if spec.urdf is not None and spec.tip is None:
        raise ConfigError(
            "missing required key: urdf: needs tip: FRAME, the URDF frame of the last link",
            file=file,
            key="tip",
        )
    if spec.dh is not None and spec.tip is not None:
        raise ConfigError("tip: is only used with urdf:", file=file, key="tip")
    if spec.dh is not None and spec.locked_joints is not None:
        raise ConfigError("locked_joints: is only used with urdf:", file=file, key="locked_joints")
    if spec.dh is not None and not spec.joints:
        raise ConfigError("dh: needs a non-empty list of joints", file=file, key="joints")


def warn_inconsistent_inertia(joints: Sequence[Joint], file: Path) -> None:
    """One :class:`InertiaWarning` per link whose inertia breaks the triangle inequality."""
    for i, joint in enumerate(joints, start=1):
        if violates_triangle_inequality(joint.inertial.inertia):
            moments = np.linalg.eigvalsh(joint.inertial.inertia)
            warnings.warn(
                f"{file}: joints.{i}.inertia: link of joint {i} ({joint.name}) breaks the "
                f"triangle inequality (principal moments {np.round(moments, 6).tolist()} kg*m^2); "
                "loaded unchanged",
                InertiaWarning,
                stacklevel=3,
            )


def _as_payload(payload: Payload | float | None) -> Payload | None:
    if payload is None or isinstance(payload, Payload):
        return payload
    mass = float(payload)
    if not mass >= 0.0:
        raise ConfigError(f"payload mass must be >= 0 kg, got {mass:g}", key="payload")
    return Payload(mass)


def _as_vector3(value: Sequence[float], key: str) -> np.ndarray:
    vector = np.asarray(value, dtype=float)
    if vector.shape != (3,) or not np.all(np.isfinite(vector)):
        raise ConfigError(f"expected 3 finite numbers, got {value!r}", key=key)
    return vector


def check_task_fits(
    task: Task, joint_count: int, *, file: str | Path | None, key: str = "task"
) -> Task:
    """``task``, if an arm of ``joint_count`` joints can move in all its components.

    Raises:
        ConfigError: The task has more components than the arm has joints.
    """
    if task.dimension > joint_count:
        raise ConfigError(
            f"task {task} has {task.dimension} components but the arm has {joint_count} joints: "
            f"name at most {joint_count}",
            file=file,
            key=key,
        )
    return task


def resolve_task(
    value: object, joint_count: int, *, file: str | Path | None, key: str = "task"
) -> Task:
    """The task given as ``value`` (a Task, ``"vx,vy,vz"``, a list, or None for the default)."""
    where = None if file is None else str(file)
    if value is None:
        task = default_task(joint_count, file=where, key=key)
    elif isinstance(value, Task):
        task = value
    else:
        task = parse_task(value, file=where, key=key)
    return check_task_fits(task, joint_count, file=file, key=key)


NARROWEST_BOUND = 1e-100
"""A joint-side torque bound narrower than this [N*m] overflows the normalised dynamics."""


def _check_finite_bounds(joints: Sequence[Joint], file: Path) -> None:
    """Each stated bound is finite, so is its joint-side product with the gear ratio, and not
    so narrow that dividing by it overflows."""
    for i, joint in enumerate(joints, start=1):
        low, high = joint.actuator.torque_lower, joint.actuator.torque_upper
        if not (np.isfinite(low) and np.isfinite(high)):
            raise ConfigError(
                f"the joint-side torque bound [{low:g}, {high:g}] N*m is not finite "
                "(|gear_ratio| times the stated bound overflows)",
                file=file,
                key=f"joints.{i}",
            )
        if high - low < NARROWEST_BOUND:
            raise ConfigError(
                f"the joint-side torque bound [{low:g}, {high:g}] N*m is narrower than "
                f"{NARROWEST_BOUND:g} N*m: no drive gives so little, and the analysis divides by it",
                file=file,
                key=f"joints.{i}",
            )


def load_robot(
    source: str | Path,
    *,
    tool: Sequence[float] | None = None,
    gravity: Sequence[float] | None = None,
    payload: Payload | float | None = None,
    task: Task | str | Sequence[str] | None = None,
) -> RobotDescription:
    """Load a robot file or a built-in robot.

    Args:
        source: Path of a YAML robot file, or a built-in name (:func:`builtin_robot_names`,
            e.g. ``"puma560"``).
        tool: Overrides the file's operational point [m] in the last link frame.
        gravity: Overrides the file's gravity [m/s^2] in the base frame.
        payload: A :class:`Payload`, or a point mass [kg] at the tool point.
        task: Overrides the file's task (a :class:`Task`, ``"vx,vy,vz"`` or a list).

    Returns:
        The validated robot, with ``source`` set to the file read.

    Raises:
        ConfigError: The file is missing or malformed (message ``FILE: key.path: problem``).
    """
    path = _resolve_source(source)
    data = read_robot_yaml(path)
    spec = parse_spec(RobotFileSpec, data, file=path)
    _check_kinematics_keys(spec, path)
    if spec.urdf is not None:
        from isodesign.description.urdf import urdf_joints  # imports pinocchio

        joints = urdf_joints(spec, path)
        warn_unlikely_units(spec, [], path)
    else:
        joints = _dh_joints(spec, path)
    _check_finite_bounds(joints, path)
    if not is_builtin_file(path):  # a built-in file states its known data in its comments
        warn_inconsistent_inertia(joints, path)
    file_task = None if spec.task is None else resolve_task(spec.task, len(joints), file=path)
    if task is not None:
        resolved = resolve_task(task, len(joints), file=None, key="task")
    else:
        resolved = file_task or resolve_task(None, len(joints), file=path)
    return RobotDescription(
        name=spec.name,
        joints=joints,
        tool=np.array(spec.tool) if tool is None else _as_vector3(tool, "tool"),
        gravity=np.array(spec.gravity) if gravity is None else _as_vector3(gravity, "gravity"),
        payload=_as_payload(payload),
        source=path.resolve(),
        task=resolved,
    )


def validate_robot_file(path: str | Path) -> RobotDescription:
    """Check a robot file (or built-in name) and return the robot; see :func:`load_robot`.

    Unlike :func:`load_robot`, this also reports the known, published quirks of a built-in
    file (an identified inertia that breaks the triangle inequality).
    """
    robot = load_robot(path)
    if robot.source is not None and is_builtin_file(robot.source):
        warn_inconsistent_inertia(robot.joints, robot.source)
    return robot
