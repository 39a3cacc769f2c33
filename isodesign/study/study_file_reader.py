"""Read and fully validate a study file into a frozen :class:`Study`.

Everything that can be wrong with a study is found here, before anything touches the disk:
the schema, the robot file (it is loaded), joint counts of variants and configurations, the
grid size, the requirement variants, the map axes and the sizing block.
"""

from __future__ import annotations

import hashlib
import json
import time
import warnings
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from isodesign.description import Payload, RobotDescription, load_robot
from isodesign.description.robot import TORQUE_SCALE_RANGE
from isodesign.description.robot_file_reader import resolve_task
from isodesign.description.robot_file_schema import DrivesNotStatedNotice
from isodesign.description.task import parse_task
from isodesign.description.units import check_lengths
from isodesign.description.urdf_hint import refuse_urdf
from isodesign.duty.trajectory import Trajectory
from isodesign.errors import ConfigError
from isodesign.sizing.coefficients import check_wrench_task
from isodesign.sizing.objectives import check_arm, check_variants_method
from isodesign.study.configurations import ConfigurationSet, build_configurations
from isodesign.study.duty_cycles.reading import read_duty_cycles
from isodesign.study.load_checks import check_loads
from isodesign.study.study_file_schema import PayloadSpec, StudyFile, VariantSpec, parse_study_data

SIZED_VARIANT = "sized"
"""Name of the extra variant holding the design found by the study's ``sizing`` block."""
SELECTED_VARIANT = "selected"
"""The extra variant's name when the sizing selects catalogue parts (``method: catalogue``)."""


def result_variant(sizing: object) -> str:
    """The variant name under which the study analyses its sizing block's design."""
    return SELECTED_VARIANT if getattr(sizing, "method", None) == "catalogue" else SIZED_VARIANT


@dataclass(frozen=True, eq=False)
class Study:
    """A validated study, ready to run.

    Attributes:
        path: The study file.
        spec: The validated file contents.
        robot: The robot with the study's overrides applied.
        variants: ``(name, scale)`` pairs sorted by name; ``scale`` (n,) multiplies the bounds.
        configurations: The configurations to analyse.
        weights: (6,) velocity weights, the diagonal of W.
        normalised: The study as plain data with defaults filled in and the robot resolved.
        study_hash: SHA-256 (hex, 16 chars) of :attr:`normalised`; keys chunks for resume.
        variant_robots: The robot of each variant whose tool or payload differs from
            :attr:`robot` (bounds not yet scaled); the others use :attr:`robot`.
        duty_cycles: The study's duty cycles, in the order of the file.
        duty_read_seconds: Time [s] taken to read (or generate) :attr:`duty_cycles`.
    """

    path: Path
    spec: StudyFile
    robot: RobotDescription
    variants: tuple[tuple[str, np.ndarray], ...]
    configurations: ConfigurationSet
    weights: np.ndarray
    normalised: dict[str, Any]
    study_hash: str
    variant_robots: dict[str, RobotDescription] = field(default_factory=dict)
    duty_cycles: tuple[Trajectory, ...] = ()
    duty_read_seconds: float = field(default=0.0, compare=False)

    @property
    def name(self) -> str:
        return self.spec.name

    def variant_robot(self, name: str) -> RobotDescription:
        """The robot a variant is analysed on (its own tool and payload, unscaled bounds)."""
        return self.variant_robots.get(name, self.robot)

    @property
    def variant_names(self) -> tuple[str, ...]:
        return tuple(name for name, _ in self.variants)


def study_configuration(study: Study) -> Callable[[int], np.ndarray]:
    """A function giving the joint values [rad] of one config_id of ``study``."""
    return lambda config_id: study.configurations.block(config_id, config_id + 1).q[0]


def study_configuration_text(study: Study) -> Callable[[int], str]:
    """A function giving one config_id of ``study`` as text, in degrees (prismatic joints in m)."""
    q_of = study_configuration(study)
    return lambda config_id: study.robot.describe_configuration(q_of(config_id))


def read_yaml(path: str | Path) -> object:
    """The parsed YAML document of ``path``; ConfigError if missing or unreadable."""
    file = Path(path)
    if file.is_dir():
        raise ConfigError("is a directory, not a file", file=file)
    if not file.is_file():
        raise ConfigError("file not found", file=file)
    refuse_urdf(file)
    try:
        data = yaml.safe_load(file.read_text())
    except yaml.YAMLError as error:
        mark = getattr(error, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        problem = getattr(error, "problem", None) or str(error)
        raise ConfigError(f"YAML syntax error{where}: {problem}", file=file) from None
    except (OSError, UnicodeDecodeError) as error:
        raise ConfigError(f"cannot read the file: {error}", file=file) from None
    if data is None:
        raise ConfigError("the file is empty", file=file)
    return data


def load_study(path: str | Path) -> Study:
    """Read ``path`` and validate everything in it (see the module docstring).

    Raises:
        ConfigError: ``FILE: key.path: what is wrong`` for the first problem found.
    """
    file = Path(path)
    spec = parse_study_data(read_yaml(file), file=file)
    with warnings.catch_warnings():
        if getattr(spec.sizing, "method", None) == "catalogue":
            # the selection supplies every drive: the robot file's own need not be stated
            warnings.simplefilter("ignore", DrivesNotStatedNotice)
        robot = _load_study_robot(spec, file)
    variants_spec: dict[str, Any] = spec.variants or {"base": [1.0] * robot.dof}
    scales, variant_robots = _variants(variants_spec, spec, robot, file)
    _check_sizing(spec, variants_spec, robot, file)
    variants = tuple((name, np.array(scales[name], dtype=float)) for name in sorted(scales))
    configurations = build_configurations(spec.configurations, robot, file=file)
    _check_requirement_variants(spec, variants_spec, file)
    check_loads(spec, [robot, *variant_robots.values()], file)
    _check_map_axes(spec, configurations, file)
    began = time.perf_counter()
    cycles = read_duty_cycles(spec, robot, file)
    read_seconds = time.perf_counter() - began
    weights = np.ones(6) if spec.velocity_weights is None else np.array(spec.velocity_weights)
    normalised = _normalised(spec, robot, variants, variant_robots)
    digest = hashlib.sha256(json.dumps(normalised, sort_keys=True).encode()).hexdigest()[:16]
    return Study(
        file,
        spec,
        robot,
        variants,
        configurations,
        weights,
        normalised,
        digest,
        variant_robots,
        cycles,
        read_seconds,
    )


def _variants(
    variants_spec: dict[str, Any], spec: StudyFile, robot: RobotDescription, file: Path
) -> tuple[dict[str, list[float]], dict[str, RobotDescription]]:
    """Per variant, its torque-bound scale factors, checked, and the robots of the variants
    with their own tool, payload or task."""
    n = robot.dof
    scales: dict[str, list[float]] = {}
    variant_robots: dict[str, RobotDescription] = {}
    if spec.tool is not None:
        check_lengths(file, "tool", spec.tool)
    for name, variant in variants_spec.items():
        if isinstance(variant, VariantSpec) and variant.tool is not None:
            check_lengths(file, f"variants.{name}.tool", variant.tool)
        scale = variant.scale if isinstance(variant, VariantSpec) else variant
        scales[name] = scale = [1.0] * n if scale is None else scale
        if isinstance(variant, VariantSpec) and (variant.tool or variant.payload or variant.task):
            variant_robots[name] = _variant_robot(name, variant, robot, file)
        _check_scale(name, scale, robot, file)
    return scales, variant_robots


def _variant_robot(
    name: str, variant: VariantSpec, robot: RobotDescription, file: Path
) -> RobotDescription:
    """The study's robot with the variant's own tool, payload and task."""
    variant_robot = robot
    if variant.tool is not None:
        variant_robot = variant_robot.with_tool(np.array(variant.tool))
    if variant.payload is not None:
        variant_robot = variant_robot.with_payload(_payload(variant.payload))
    if variant.task is not None:
        task = resolve_task(variant.task, robot.dof, file=file, key=f"variants.{name}.task")
        variant_robot = variant_robot.with_task(task)
    return variant_robot


def _check_scale(name: str, scale: list[float], robot: RobotDescription, file: Path) -> None:
    """A scale factor per joint, each within :data:`TORQUE_SCALE_RANGE`."""
    if len(scale) != robot.dof:
        raise ConfigError(
            f"has {len(scale)} scale factors, the robot {robot.name!r} has {robot.dof} joints",
            file=file,
            key=f"variants.{name}",
        )
    low, high = TORQUE_SCALE_RANGE
    if not all(low <= factor <= high for factor in scale):
        raise ConfigError(
            f"scale factors must lie in [{low:g}, {high:g}], got {list(scale)}",
            file=file,
            key=f"variants.{name}",
        )


def _check_sizing(
    spec: StudyFile, variants_spec: dict[str, Any], robot: RobotDescription, file: Path
) -> None:
    """The sizing block fits the robot, its result variant's name is free, and a catalogue
    selection's parts read."""
    if spec.sizing is not None and result_variant(spec.sizing) in variants_spec:
        raise ConfigError(
            f"the name {result_variant(spec.sizing)!r} is reserved for the sizing result",
            file=file,
            key="variants",
        )
    if spec.sizing is not None:
        try:
            spec.sizing.check_dof(robot.dof)
            check_arm(spec.sizing.method, robot)
            asked = spec.sizing.requirements
            check_wrench_task(asked.f_iso, asked.m_iso, robot)
            check_variants_method(spec.sizing.method, spec.sizing.variants)
            _check_sized_variants(spec.sizing.variants or [], variants_spec)
        except ConfigError as error:
            raise ConfigError(error.detail, file=file, key=error.key) from None
    if getattr(spec.sizing, "method", None) == "catalogue":
        _check_catalogue(spec.sizing, file, robot)


def _check_sized_variants(names: list[str], variants_spec: dict[str, Any]) -> None:
    """The variants ``sizing.variants`` names exist and keep the torque bounds (a scaled one
    is another design, not another use of the one sized)."""
    for index, name in enumerate(names, 1):
        key = f"sizing.variants.{index}"
        if name not in variants_spec:
            known = ", ".join(sorted(variants_spec))
            raise ConfigError(f"unknown variant {name!r} (variants: {known})", key=key)
        variant = variants_spec[name]
        scale = variant.scale if isinstance(variant, VariantSpec) else variant
        if scale is not None and any(factor != 1 for factor in scale):
            raise ConfigError(
                f"variant {name!r} scales the torque bounds ({list(scale)}): it is another "
                "design; name variants that differ by tool and payload only",
                key=key,
            )


def _check_requirement_variants(spec: StudyFile, variants_spec: dict[str, Any], file: Path) -> None:
    """The variants the requirements name exist (the sizing's result variant included)."""
    names = set(variants_spec) | (
        {result_variant(spec.sizing)} if spec.sizing is not None else set()
    )
    if spec.requirements is not None and spec.requirements.variants is not None:
        for i, name in enumerate(spec.requirements.variants):
            if name not in names:
                raise ConfigError(
                    f"unknown variant {name!r} (variants: {', '.join(sorted(names))})",
                    file=file,
                    key=f"requirements.variants.{i + 1}",
                )


def _check_catalogue(sizing: object, file: Path, robot: RobotDescription) -> None:
    """Read the sizing block's catalogue now, so bad parts fail validation (errors in the
    catalogue file name it, its row and column; the others name the study's key)."""
    from isodesign.sizing.catalogue.selection import catalogue_for

    try:
        catalogue_for(sizing, file.parent, robot)  # type: ignore[arg-type]
    except ConfigError as error:
        if error.file is not None:
            raise
        raise ConfigError(error.detail, file=file, key=error.key) from None


def _load_study_robot(spec: StudyFile, file: Path) -> RobotDescription:
    candidate = (file.parent / spec.robot).resolve()
    looks_like_path = "/" in spec.robot or spec.robot.endswith((".yaml", ".yml"))
    if looks_like_path and not candidate.is_file():
        raise ConfigError(f"robot file {candidate} not found", file=file, key="robot")
    payload = None if spec.payload is None else _payload(spec.payload)
    task = None if spec.task is None else parse_task(spec.task, file=str(file), key="task")
    try:
        robot = load_robot(
            candidate if candidate.is_file() else spec.robot,
            tool=spec.tool,
            gravity=spec.gravity,
            payload=payload,
            task=task,
        )
    except ConfigError as error:
        if error.file is None and error.key == "task":
            raise ConfigError(error.detail, file=file, key="task") from None
        if error.file is None or error.file == spec.robot:
            raise ConfigError(error.detail, file=file, key="robot") from None
        raise
    return robot


def _payload(spec: PayloadSpec) -> Payload:
    inertia = np.zeros((3, 3)) if spec.inertia is None else np.array(spec.inertia)
    return Payload(spec.mass, np.diag(inertia) if inertia.ndim == 1 else inertia)


def _check_map_axes(spec: StudyFile, configurations: ConfigurationSet, file: Path) -> None:
    axes = spec.output.map_axes
    if axes is None:
        return
    swept = [f"q{j + 1}" for j in configurations.swept_joints]
    if configurations.kind != "grid":
        raise ConfigError("maps need a grid of configurations", file=file, key="output.map_axes")
    if len(axes) != 2 or len(set(axes)) != 2 or not set(axes) <= set(swept):
        raise ConfigError(
            f"give two different swept joints (swept: {', '.join(swept) or 'none'})",
            file=file,
            key="output.map_axes",
        )


def _normalised(
    spec: StudyFile,
    robot: RobotDescription,
    variants: tuple[tuple[str, np.ndarray], ...],
    variant_robots: dict[str, RobotDescription],
) -> dict[str, Any]:
    data = spec.model_dump(mode="json")
    data["output"].pop("dir", None)  # where results go does not change them
    # keys at their defaults are left out, so studies that predate them keep their hash
    if data.get("duty_cycles") is None:
        data.pop("duty_cycles", None)
    if data.get("requirements") is not None:
        for key, default in (("duty_cycles", None), ("holding", False)):
            if data["requirements"].get(key) == default:
                data["requirements"].pop(key)
    data["variants"] = {
        name: {
            "scale": scale.tolist(),
            "tool": variant_robots[name].tool.tolist(),
            "task": str(variant_robots[name].task),
            "robot_fingerprint": variant_robots[name].fingerprint(),
        }
        if name in variant_robots
        else scale.tolist()
        for name, scale in variants
    }
    data["robot_model"] = {
        "name": robot.name,
        "fingerprint": robot.fingerprint(),
        "task": str(robot.task),
    }
    return data
