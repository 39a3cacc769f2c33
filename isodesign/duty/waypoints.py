"""The inputs of a generated cycle: waypoints with dwells and payloads, and per-joint motion limits."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from isodesign.arrays import FloatArray
from isodesign.errors import ConfigError


@dataclass(frozen=True, eq=False)
class Waypoint:
    """A configuration the arm comes to rest at.

    Args:
        q: (n,) joint positions [rad] (m for a prismatic joint).
        dwell: Time at rest there before the next move [s], >= 0.
        payload: Payload mass held at the tool point from this waypoint on [kg]; None keeps
            the previous waypoint's (0 before the first that sets one).
    """

    q: FloatArray
    dwell: float = 0.0
    payload: float | None = None

    def __post_init__(self) -> None:
        array = np.array(self.q, dtype=float).reshape(-1)
        array.setflags(write=False)
        object.__setattr__(self, "q", array)


@dataclass(frozen=True, eq=False)
class MotionLimits:
    """Per-joint limits of a generated move, all > 0.

    Args:
        velocity: (n,) [rad/s] (m/s if prismatic).
        acceleration: (n,) [rad/s^2].
        jerk: (n,) [rad/s^3].
    """

    velocity: FloatArray
    acceleration: FloatArray
    jerk: FloatArray

    def __post_init__(self) -> None:
        for name in ("velocity", "acceleration", "jerk"):
            array = np.array(getattr(self, name), dtype=float).reshape(-1)
            array.setflags(write=False)
            object.__setattr__(self, name, array)

    def checked(self, dof: int) -> MotionLimits:
        """These limits, after checking there are ``dof`` finite positive values of each kind."""
        for name in ("velocity", "acceleration", "jerk"):
            values = getattr(self, name)
            if values.shape != (dof,):
                raise ConfigError(
                    f"{values.size} values given, one per joint ({dof}) is needed",
                    key=f"limits.{name}",
                )
            bad = np.flatnonzero(~(np.isfinite(values) & (values > 0)))
            if bad.size:
                raise ConfigError(
                    f"joint {bad[0] + 1}: must be finite and > 0, got {values[bad[0]]:g}",
                    key=f"limits.{name}",
                )
        return self


def check_waypoints(waypoints: Sequence[Waypoint], joint_limits: FloatArray) -> None:
    """ConfigError unless there are >= 2 waypoints of ``n`` finite values inside the (n, 2)
    ``joint_limits``, with finite non-negative dwells and payloads."""
    dof = joint_limits.shape[0]
    if len(waypoints) < 2:
        raise ConfigError(
            f"{len(waypoints)} waypoint(s) given, at least 2 are needed", key="waypoints"
        )
    for index, waypoint in enumerate(waypoints):
        key = f"waypoints.{index}"
        if waypoint.q.shape != (dof,):
            raise ConfigError(
                f"{waypoint.q.size} joint values given, the robot has {dof} joints", key=f"{key}.q"
            )
        if not np.all(np.isfinite(waypoint.q)):
            raise ConfigError("joint values must be finite", key=f"{key}.q")
        outside = np.flatnonzero(
            (waypoint.q < joint_limits[:, 0]) | (waypoint.q > joint_limits[:, 1])
        )
        if outside.size:
            j = outside[0]
            raise ConfigError(
                f"joint {j + 1} at {waypoint.q[j]:g} is outside its limits "
                f"[{joint_limits[j, 0]:g}, {joint_limits[j, 1]:g}] (radians, or metres if prismatic)",
                key=f"{key}.q",
            )
        if not (np.isfinite(waypoint.dwell) and waypoint.dwell >= 0):
            raise ConfigError(
                f"must be finite and >= 0 s, got {waypoint.dwell:g}", key=f"{key}.dwell"
            )
        if waypoint.payload is not None and not (
            np.isfinite(waypoint.payload) and waypoint.payload >= 0
        ):
            raise ConfigError(
                f"must be finite and >= 0 kg, got {waypoint.payload:g}", key=f"{key}.payload"
            )
