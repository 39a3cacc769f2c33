"""The workspace schema: a Cartesian region, a tool orientation, a sample plan and IK options.

A study's ``configurations`` block of ``kind: workspace`` (and :func:`parse_workspace`) reads::

    region: {box: {min: [0.3, -0.4, 0.0], max: [0.7, 0.4, 0.5]}}   # [m], or cylinder / shell
    orientation: {axis: [0, 0, -1], cone: 30}    # tool z axis within 30 deg of down
    count: 500                                   # or resolution: 0.05 [m]
    seed: 1
    ik: {solutions: all}                         # or one (first), or one with nearest_to

Lengths are in metres, every orientation angle (``cone``, ``rpy``) in degrees. The tool frame
is the robot's last link frame moved to the operational point; its z axis is the *tool axis*.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from isodesign.description.robot_file_schema import parse_spec

Vector3 = Annotated[list[float], Field(min_length=3, max_length=3)]
Range = Annotated[list[float], Field(min_length=2, max_length=2)]

MAX_TARGETS = 1_000_000
"""A sample plan above this many targets is a typo (a resolution in mm), not a study."""

ROTATION_TOLERANCE = 1e-6
"""Largest deviation of a given rotation matrix from orthonormal, det +1."""


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


def _nonzero(value: list[float]) -> list[float]:
    if not float(np.linalg.norm(value)) > 0.0:
        raise ValueError("must be a non-zero direction")
    return value


class BoxRegion(_Strict):
    """An axis-aligned box in the base frame, corners ``min`` and ``max`` [m]."""

    min: Vector3
    max: Vector3

    @model_validator(mode="after")
    def _ordered(self) -> BoxRegion:
        for k, (low, high) in enumerate(zip(self.min, self.max, strict=True)):
            if low > high:
                raise ValueError(f"min[{'xyz'[k]}] ({low:g}) is above max[{'xyz'[k]}] ({high:g})")
        return self


class CylinderRegion(_Strict):
    """A (hollow) cylinder: radii ``radius: [r_min, r_max]`` [m] about ``axis`` through
    ``centre`` [m], heights ``height: [h_min, h_max]`` [m] along ``axis`` from ``centre``."""

    centre: Vector3
    axis: Vector3 = [0.0, 0.0, 1.0]
    radius: Range
    height: Range

    _axis = field_validator("axis")(_nonzero)

    @field_validator("radius")
    @classmethod
    def _radius(cls, value: list[float]) -> list[float]:
        if value[0] < 0:
            raise ValueError(f"r_min ({value[0]:g}) must be >= 0")
        if value[0] > value[1]:
            raise ValueError(f"r_min ({value[0]:g}) is above r_max ({value[1]:g})")
        return value

    @field_validator("height")
    @classmethod
    def _height(cls, value: list[float]) -> list[float]:
        if value[0] > value[1]:
            raise ValueError(f"h_min ({value[0]:g}) is above h_max ({value[1]:g})")
        return value


class ShellRegion(_Strict):
    """A spherical shell about ``centre`` [m], radii ``r_min`` to ``r_max`` [m]."""

    centre: Vector3
    r_min: Annotated[float, Field(ge=0)] = 0.0
    r_max: Annotated[float, Field(gt=0)]

    @model_validator(mode="after")
    def _ordered(self) -> ShellRegion:
        if self.r_min > self.r_max:
            raise ValueError(f"r_min ({self.r_min:g}) is above r_max ({self.r_max:g})")
        return self


class RegionSpec(_Strict):
    """Exactly one of ``box``, ``cylinder`` or ``shell``."""

    box: BoxRegion | None = None
    cylinder: CylinderRegion | None = None
    shell: ShellRegion | None = None

    @model_validator(mode="after")
    def _one(self) -> RegionSpec:
        given = [k for k in ("box", "cylinder", "shell") if getattr(self, k) is not None]
        if len(given) != 1:
            raise ValueError(f"give exactly one of box, cylinder, shell (got {given or 'none'})")
        return self

    @property
    def kind(self) -> str:
        """``box``, ``cylinder`` or ``shell``: the one given."""
        return next(k for k in ("box", "cylinder", "shell") if getattr(self, k) is not None)

    @property
    def shape(self) -> BoxRegion | CylinderRegion | ShellRegion:
        return getattr(self, self.kind)  # type: ignore[no-any-return]


class OrientationSpec(_Strict):
    """The tool orientation: a cone or a fixed frame.

    Args:
        axis: Direction (base frame) the tool z axis points along, within ``cone``.
        cone: Half-angle of the cone about ``axis`` [deg], 0 to 180 (0: exactly along it).
        rpy: Fixed tool frame as roll, pitch, yaw [deg]: ``R = Rz(yaw) Ry(pitch) Rx(roll)``.
        matrix: Fixed tool frame as a 3x3 rotation matrix (columns: tool axes in the base frame).
    """

    axis: Vector3 | None = None
    cone: float | None = None
    rpy: Vector3 | None = None
    matrix: Annotated[list[Vector3], Field(min_length=3, max_length=3)] | None = None

    @field_validator("axis")
    @classmethod
    def _axis(cls, value: list[float] | None) -> list[float] | None:
        return None if value is None else _nonzero(value)

    @field_validator("cone")
    @classmethod
    def _cone(cls, value: float | None) -> float | None:
        if value is not None and not 0.0 <= value <= 180.0:
            raise ValueError(f"{value:g} deg is outside 0..180 (the cone's half-angle, degrees)")
        return value

    @field_validator("matrix")
    @classmethod
    def _rotation(cls, value: list[list[float]] | None) -> list[list[float]] | None:
        if value is None:
            return value
        rotation = np.array(value, dtype=float)
        deviation = np.abs(rotation.T @ rotation - np.eye(3)).max()
        if deviation > ROTATION_TOLERANCE or np.linalg.det(rotation) < 0:
            raise ValueError("is not a rotation matrix (orthonormal with determinant +1)")
        return value

    @model_validator(mode="after")
    def _one(self) -> OrientationSpec:
        kinds = [k for k in ("axis", "rpy", "matrix") if getattr(self, k) is not None]
        if len(kinds) != 1:
            raise ValueError(
                f"give exactly one of axis (with cone), rpy, matrix (got {kinds or 'none'})"
            )
        if self.cone is not None and self.axis is None:
            raise ValueError("cone needs an axis")
        return self


class IKOptions(_Strict):
    """Inverse-kinematics options.

    Args:
        solutions: ``all`` keeps every distinct solution found, ``one`` keeps one per target
            (the first seed's, or the one nearest ``nearest_to``).
        nearest_to: Preferred posture (n joint values, ``units``) for ``solutions: one``.
        units: Units of ``nearest_to``: ``rad`` (default) or ``deg`` (prismatic joints in m).
        seeds: Random initial postures per target, >= 1.
        tolerance: Position error [m] (and orientation error [rad]) of a converged solution.
        max_iterations: Damped-least-squares iterations per seed.
    """

    solutions: Literal["all", "one"] = "all"
    nearest_to: list[float] | None = None
    units: Literal["deg", "rad"] = "rad"
    seeds: Annotated[int, Field(ge=1, le=1000)] = 8
    tolerance: Annotated[float, Field(gt=0, le=1e-3)] = 1e-9
    max_iterations: Annotated[int, Field(ge=1, le=10_000)] = 100

    @model_validator(mode="after")
    def _preference(self) -> IKOptions:
        if self.nearest_to is not None and self.solutions != "one":
            raise ValueError("nearest_to picks one solution: write solutions: one")
        return self


class WorkspaceConfigurations(_Strict):
    """Configurations reaching targets in a Cartesian region (see the module docstring).

    Args:
        kind: ``workspace``.
        region: Where the targets are.
        orientation: The tool orientation at every target; none for a position-only task.
        count: Number of targets drawn uniformly in the region's volume (seeded).
        resolution: Spacing [m] of a grid of targets over the region (instead of ``count``).
        seed: Seed of the targets and of the IK seeds, >= 0.
        ik: Inverse-kinematics options.
    """

    kind: Literal["workspace"] = "workspace"
    region: RegionSpec
    orientation: OrientationSpec | None = None
    count: Annotated[int, Field(ge=1, le=MAX_TARGETS)] | None = None
    resolution: Annotated[float, Field(gt=0)] | None = None
    seed: Annotated[int, Field(ge=0)] = 0
    ik: IKOptions = IKOptions()

    @model_validator(mode="after")
    def _plan(self) -> WorkspaceConfigurations:
        if (self.count is None) == (self.resolution is None):
            raise ValueError("give exactly one of count, resolution")
        return self


def parse_workspace(
    data: Any, *, file: str | Path | None = None, prefix: str = "configurations"
) -> WorkspaceConfigurations:
    """A workspace block validated; the first problem a ConfigError naming ``prefix.key``."""
    return parse_spec(WorkspaceConfigurations, data, file=file, prefix=prefix)


def looks_like_radians(values: list[float]) -> bool:
    """Whether angles read as degrees look like radians: all within a half turn as radians
    (``3.1416`` included) and some a fraction (``0.5236``) rather than a round number of degrees."""
    return any(v != round(v) for v in values) and all(abs(v) <= math.pi + 1e-3 for v in values)
