"""Robots and the independent pinocchio check of the workspace tests."""

from __future__ import annotations

import warnings
from functools import cache
from pathlib import Path

import numpy as np
import pinocchio as pin

from isodesign.description import load_robot
from isodesign.description.robot import RobotDescription
from isodesign.reference.pinocchio_model import build_pinocchio_model

UR5_FILE = Path(__file__).resolve().parents[2] / "studies" / "examples" / "robots" / "ur5.yaml"
REACH_TOLERANCE = 1e-6
"""Largest distance [m] of a solution's tool point from its target."""
ANGLE_TOLERANCE = 1e-6
"""Largest excess [rad] of a solution's tool axis over its cone."""


@cache
def robot(name: str) -> RobotDescription:
    """A built-in robot by name, or the example UR5 (``ur5``), loaded quietly."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the UR5 file states no drives: not about kinematics
        return load_robot(UR5_FILE if name == "ur5" else name)


def pinocchio_tool_frames(arm: RobotDescription, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Tool points (m, 3) [m] and tool frames (m, 3, 3) of postures ``q`` by pinocchio: the
    reference model's tool frame turned into the last link frame."""
    reference = build_pinocchio_model(arm)
    link_rotation = np.array(arm.joints[-1].link_frame[:3, :3])
    points, frames = [], []
    for row in np.atleast_2d(q):
        pin.framesForwardKinematics(reference.model, reference.data, row)
        placement = reference.data.oMf[reference.tool_frame_id]
        points.append(np.array(placement.translation))
        frames.append(np.array(placement.rotation) @ link_rotation)
    return np.array(points).reshape(-1, 3), np.array(frames).reshape(-1, 3, 3)


def cone_angles(frames: np.ndarray, axis: list[float]) -> np.ndarray:
    """Angles [rad] between each frame's z axis and ``axis``."""
    unit = np.array(axis, dtype=float) / np.linalg.norm(axis)
    return np.arccos(np.clip(frames[:, :, 2] @ unit, -1.0, 1.0))


def inside(region: dict, points: np.ndarray, tolerance: float) -> np.ndarray:
    """Whether each point [m] lies in the region written as in a study (within ``tolerance``)."""
    ((kind, shape),) = region.items()
    if kind == "box":
        low, high = np.array(shape["min"]) - tolerance, np.array(shape["max"]) + tolerance
        return ((points >= low) & (points <= high)).all(axis=1)
    offset = points - np.array(shape["centre"])
    if kind == "shell":
        r = np.sqrt((offset**2).sum(axis=1))
        return (r >= shape.get("r_min", 0) - tolerance) & (r <= shape["r_max"] + tolerance)
    axis = np.array(shape.get("axis", [0, 0, 1]), dtype=float)
    axis /= np.sqrt(axis @ axis)
    height = offset @ axis
    r = np.sqrt(((offset - np.outer(height, axis)) ** 2).sum(axis=1))
    (r_low, r_high), (h_low, h_high) = shape["radius"], shape["height"]
    return (
        (r >= r_low - tolerance)
        & (r <= r_high + tolerance)
        & (height >= h_low - tolerance)
        & (height <= h_high + tolerance)
    )
