"""Target positions in a region: seeded draws uniform in volume, or a grid at a resolution.

A grid covers the region's bounding box with spacing ``resolution`` in each base axis,
centred in the box, and keeps the points inside the region (all of them for a box).
"""

from __future__ import annotations

import numpy as np

from isodesign.arrays import BoolArray, FloatArray
from isodesign.errors import ConfigError
from isodesign.workspace.spec import MAX_TARGETS, BoxRegion, CylinderRegion, ShellRegion

Region = BoxRegion | CylinderRegion | ShellRegion

CONTAINMENT_TOLERANCE = 1e-12
"""Slack [m] of :func:`contains`, so grid points on the region's surface stay in it."""


def perpendicular_basis(axis: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Unit ``axis`` and two unit vectors completing a right-handed orthonormal frame."""
    w = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    helper = np.eye(3)[int(np.argmin(np.abs(w)))]
    u = np.cross(w, helper)
    u /= np.linalg.norm(u)
    return u, np.cross(w, u), w


def sample_region(region: Region, count: int, rng: np.random.Generator) -> FloatArray:
    """(count, 3) positions [m] drawn uniformly in the region's volume."""
    draws = rng.random((count, 3))
    if isinstance(region, BoxRegion):
        low, high = np.array(region.min), np.array(region.max)
        return low + (high - low) * draws
    if isinstance(region, CylinderRegion):
        r_min, r_max = region.radius
        h_min, h_max = region.height
        radius = np.sqrt(r_min**2 + (r_max**2 - r_min**2) * draws[:, 0])
        angle = 2.0 * np.pi * draws[:, 1]
        height = h_min + (h_max - h_min) * draws[:, 2]
        u, v, w = perpendicular_basis(np.array(region.axis))
        local = np.column_stack([radius * np.cos(angle), radius * np.sin(angle), height])
        return np.array(region.centre) + local @ np.vstack([u, v, w])
    radius = np.cbrt(region.r_min**3 + (region.r_max**3 - region.r_min**3) * draws[:, 0])
    # z uniform in [-1, 1] and an azimuth uniform in [0, 2 pi) are uniform on the sphere
    z = 2.0 * draws[:, 1] - 1.0
    azimuth = 2.0 * np.pi * draws[:, 2]
    ring = np.sqrt(1.0 - z**2)
    directions = np.column_stack([ring * np.cos(azimuth), ring * np.sin(azimuth), z])
    return np.array(region.centre) + radius[:, None] * directions


def bounding_box(region: Region) -> tuple[FloatArray, FloatArray]:
    """Lower and upper corners [m] of a box holding the region."""
    if isinstance(region, BoxRegion):
        return np.array(region.min, dtype=float), np.array(region.max, dtype=float)
    if isinstance(region, ShellRegion):
        centre = np.array(region.centre, dtype=float)
        return centre - region.r_max, centre + region.r_max
    w = np.array(region.axis) / np.linalg.norm(region.axis)
    centre = np.array(region.centre, dtype=float)
    ends = [centre + h * w for h in region.height]
    # a disc of radius r about w reaches sqrt(1 - w_k^2) r along base axis k
    reach = region.radius[1] * np.sqrt(np.clip(1.0 - w**2, 0.0, None))
    return np.minimum(*ends) - reach, np.maximum(*ends) + reach


def contains(region: Region, points: FloatArray) -> BoolArray:
    """(m,) whether each of the (m, 3) points [m] lies in the region."""
    tol = CONTAINMENT_TOLERANCE
    if isinstance(region, BoxRegion):
        return np.all(
            (points >= np.array(region.min) - tol) & (points <= np.array(region.max) + tol), axis=1
        )
    offset = points - np.array(region.centre)
    if isinstance(region, ShellRegion):
        distance = np.linalg.norm(offset, axis=1)
        return (distance >= region.r_min - tol) & (distance <= region.r_max + tol)
    w = np.array(region.axis) / np.linalg.norm(region.axis)
    height = offset @ w
    radius = np.linalg.norm(offset - height[:, None] * w, axis=1)
    return (
        (height >= region.height[0] - tol)
        & (height <= region.height[1] + tol)
        & (radius >= region.radius[0] - tol)
        & (radius <= region.radius[1] + tol)
    )


def grid_region(region: Region, resolution: float, *, key: str = "resolution") -> FloatArray:
    """(m, 3) grid points [m] at spacing ``resolution`` [m] inside the region, x varying slowest.

    Raises:
        ConfigError: The grid would have more than :data:`MAX_TARGETS` points (``key``) or none.
    """
    low, high = bounding_box(region)
    steps = np.floor((high - low) / resolution + 1e-9).astype(int) + 1
    total = float(np.prod(steps.astype(float)))
    if total > MAX_TARGETS:
        raise ConfigError(
            f"{resolution:g} m gives {total:.3g} grid points, above {MAX_TARGETS:.0e}: "
            "is it in millimetres? use a coarser resolution",
            key=key,
        )
    margin = (high - low - (steps - 1) * resolution) / 2.0
    axes = [low[k] + margin[k] + resolution * np.arange(steps[k]) for k in range(3)]
    points = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)
    inside = points[contains(region, points)]
    if inside.shape[0] == 0:
        raise ConfigError(
            f"no grid point at {resolution:g} m falls inside the region; use a finer resolution",
            key=key,
        )
    return inside
