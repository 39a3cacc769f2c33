"""Configuration sets of a study (list, grid, random, workspace), generated block by block.

A :class:`ConfigurationSet` never holds a whole sweep: :meth:`ConfigurationSet.block` makes
the configurations ``start <= config_id < stop`` from plain data (:attr:`ConfigurationSet.spec`),
so a worker process can make its own chunk. Random sets are drawn in fixed blocks of
:data:`RANDOM_BLOCK` from generators seeded by ``(seed, block)``, so the values do not
depend on the chunk size, the backend or the worker count. A workspace is solved here, by
inverse kinematics (:mod:`isodesign.workspace`), into a list with each row's target columns.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from isodesign.description.robot import RobotDescription
from isodesign.description.units import UnitWarning, degrees_hint
from isodesign.errors import ConfigError
from isodesign.study.blocks import ConfigurationBlock, make_block
from isodesign.study.study_file_schema import (
    DEFAULT_MAX_POINTS,
    GridAxis,
    GridConfigurations,
    ListConfigurations,
    RandomConfigurations,
    WorkspaceConfigurations,
)


@dataclass(frozen=True)
class ConfigurationSet:
    """The configurations of a study.

    Attributes:
        kind: ``list``, ``grid``, ``random`` or ``workspace``.
        count: Number of configurations.
        dof: Joints per configuration.
        spec: Plain data from which :func:`make_block` rebuilds any block.
        shape: Grid shape per joint (1 for fixed joints); ``None`` for other kinds.
        axes: Grid values [rad] per joint; ``None`` for other kinds.
        columns: Headers of the per-row values written after the joint values (a workspace's
            target point and tool axis), ``spec["extra"]`` holding them.
        notes: Lines for the report (a workspace's method and unreachable targets).
    """

    kind: str
    count: int
    dof: int
    spec: dict[str, Any]
    shape: tuple[int, ...] | None = None
    axes: tuple[tuple[float, ...], ...] | None = None
    columns: tuple[str, ...] = ()
    notes: tuple[str, ...] = ()

    @property
    def swept_joints(self) -> tuple[int, ...]:
        """0-based joints a grid sweeps (more than one value)."""
        return () if self.shape is None else tuple(i for i, s in enumerate(self.shape) if s > 1)

    def block(self, start: int, stop: int) -> ConfigurationBlock:
        """The configurations ``start <= config_id < stop``."""
        return make_block(self.spec, start, stop)

    def block_spec(self, start: int, stop: int) -> dict[str, Any]:
        """Plain data for one block (a list set ships only its own rows)."""
        if "values" not in self.spec:
            return self.spec
        rows: dict[str, Any] = {
            k: self.spec[k][start:stop] for k in ("values", "extra") if k in self.spec
        }
        return {**self.spec, **rows, "offset": start}


def build_configurations(
    spec: ListConfigurations | GridConfigurations | RandomConfigurations | WorkspaceConfigurations,
    robot: RobotDescription,
    *,
    file: str | Path,
) -> ConfigurationSet:
    """Check a study's ``configurations`` block against the robot and plan its generation.

    Args:
        spec: The validated block.
        robot: The robot (joint count and limits).
        file: The study file, for error messages.

    Raises:
        ConfigError: Joint counts that do not match, non-finite values, or a sweep above
            :data:`~isodesign.study.study_file_schema.DEFAULT_MAX_POINTS` without ``allow_large``.
    """
    n = robot.dof
    limits = [
        None if j.limits is None else [float(j.limits[0]), float(j.limits[1])] for j in robot.joints
    ]
    if isinstance(spec, ListConfigurations):
        for i, row in enumerate(spec.values):
            if len(row) != n:
                raise ConfigError(
                    f"has {len(row)} joint values (config_id {i}), the robot {robot.name!r} "
                    f"has {n}",
                    file=file,
                    key=f"configurations.values.{i + 1}",
                )
            if not all(math.isfinite(v) for v in row):
                raise ConfigError(
                    f"values must be finite (config_id {i})",
                    file=file,
                    key=f"configurations.values.{i + 1}",
                )
        array = np.array(spec.values, dtype=float)
        if spec.units != "deg":
            _warn_if_degrees(robot, array, file)
        values = (robot.from_degrees(array) if spec.units == "deg" else array).tolist()
        return ConfigurationSet(
            "list", len(values), n, {"kind": "list", "values": values, "limits": limits}
        )
    if isinstance(spec, GridConfigurations):
        return _grid(spec, robot, limits, file)
    if isinstance(spec, WorkspaceConfigurations):
        return _workspace(spec, robot, limits, file)
    if spec.count > DEFAULT_MAX_POINTS and not spec.allow_large:
        raise ConfigError(
            f"{spec.count:.3g} configurations is above {DEFAULT_MAX_POINTS:.0e}; "
            "set configurations.allow_large: true to run it anyway",
            file=file,
            key="configurations.count",
        )
    bounds = robot.joint_limits.tolist()
    return ConfigurationSet(
        "random",
        spec.count,
        n,
        {"kind": "random", "seed": spec.seed, "bounds": bounds, "limits": limits},
    )


def _grid(
    spec: GridConfigurations,
    robot: RobotDescription,
    limits: list[list[float] | None],
    file: str | Path,
) -> ConfigurationSet:
    n = robot.dof
    names = [f"q{i + 1}" for i in range(n)]
    for key in spec.joints:
        if key not in names:
            raise ConfigError(
                f"unknown joint (the robot {robot.name!r} has {names[0]}..{names[-1]})",
                file=file,
                key=f"configurations.joints.{key}",
            )
    for key in names:
        if key not in spec.joints:
            raise ConfigError(
                f"required: give every joint {names[0]}..{names[-1]} a value or a start/stop/num",
                file=file,
                key=f"configurations.joints.{key}",
            )
    # the size is checked before any axis is made: num: 1e20 must not reach np.linspace
    shape = tuple(
        entry.num if isinstance(entry, GridAxis) else 1
        for entry in (spec.joints[key] for key in names)
    )
    count = math.prod(shape)
    if count > DEFAULT_MAX_POINTS and not spec.allow_large:
        raise ConfigError(
            f"the grid has {count:.3g} points, above {DEFAULT_MAX_POINTS:.0e}; "
            "set configurations.allow_large: true to run it anyway",
            file=file,
            key="configurations.joints",
        )
    if count > np.iinfo(np.int64).max:
        raise ConfigError(
            f"the grid has {count:.3g} points, more than can be numbered",
            file=file,
            key="configurations.joints",
        )
    axes = []
    for joint, key in zip(robot.joints, names, strict=True):
        entry = spec.joints[key]
        if isinstance(entry, GridAxis):
            try:
                values = np.linspace(entry.start, entry.stop, entry.num)
            except (ValueError, MemoryError):
                raise ConfigError(
                    f"{entry.num:.3g} values do not fit in memory",
                    file=file,
                    key=f"configurations.joints.{key}.num",
                ) from None
        else:
            values = np.array([float(entry)])
        if not np.all(np.isfinite(values)):
            raise ConfigError(
                "values must be finite", file=file, key=f"configurations.joints.{key}"
            )
        axes.append(
            tuple(
                float(v)
                for v in (
                    np.deg2rad(values) if spec.units == "deg" and not joint.is_prismatic else values
                )
            )
        )
    if spec.units != "deg":
        _warn_if_degrees(robot, np.array([[max(a, key=abs) for a in axes]]), file)
    return ConfigurationSet(
        "grid",
        count,
        n,
        {"kind": "grid", "axes": [list(a) for a in axes], "limits": limits},
        shape=shape,
        axes=tuple(axes),
    )


SHOWN_UNREACHABLE = 20
"""Unreachable targets whose positions the report lists (the rest are counted)."""


def _workspace(
    spec: WorkspaceConfigurations,
    robot: RobotDescription,
    limits: list[list[float] | None],
    file: str | Path,
) -> ConfigurationSet:
    from isodesign.workspace.result import TARGET_COLUMNS
    from isodesign.workspace.solve import solve_workspace

    solved = solve_workspace(robot, spec, file=file)
    if solved.count == 0:
        raise ConfigError(
            f"the robot {robot.name!r} reaches none of the {solved.targets.shape[0]} targets",
            file=file,
            key="configurations.region",
        )
    shown = solved.unreachable_positions[:SHOWN_UNREACHABLE].round(4).tolist()
    more = solved.unreachable.size - len(shown)
    listed = "; ".join(str(p) for p in shown) + (f"; and {more} more" if more > 0 else "")
    notes = (
        f"Workspace: {solved.targets.shape[0]} targets, {solved.reached} reached by "
        f"{solved.count} configurations; {solved.method}",
        f"Unreachable targets: {solved.unreachable.size}" + (f" at [m] {listed}" if shown else ""),
    )
    extra = np.column_stack([solved.target_columns()[c] for c in TARGET_COLUMNS])
    plan = {"kind": "list", "values": solved.q.tolist(), "extra": extra.tolist(), "limits": limits}
    return ConfigurationSet(
        "workspace", solved.count, robot.dof, plan, columns=TARGET_COLUMNS, notes=notes
    )


def _warn_if_degrees(robot: RobotDescription, q: np.ndarray, file: str | Path) -> None:
    hint = degrees_hint(robot, q, "write `units: deg` under configurations")
    if hint is not None:
        warnings.warn(
            f"{file}: configurations.units: rad (the default); {hint}", UnitWarning, stacklevel=3
        )
