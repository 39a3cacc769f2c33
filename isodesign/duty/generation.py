"""Generated duty cycles: rest-to-rest, time-optimal, jerk-limited moves through waypoints.

Each move between consecutive waypoints starts and ends at rest (zero velocity and
acceleration) and is computed by the Ruckig library (offline, one calculation per move) with
the per-joint velocity, acceleration and jerk limits; the joints are time-synchronised, so
every joint of a move finishes when the slowest one can. After each arrival the arm dwells.
A closed cycle (the default) ends with a move back to the first waypoint, so the cycle repeats
without a jump. The result is sampled every ``sample_period`` from the start of the cycle, with
one more sample at the end of the period (see :mod:`isodesign.duty.trajectory`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from isodesign.arrays import FloatArray
from isodesign.duty.trajectory import Trajectory
from isodesign.duty.waypoints import MotionLimits, Waypoint, check_waypoints
from isodesign.errors import ConfigError

POSITION_TOLERANCE = 1e-9
"""How far [rad] a move may pass its joint limits (round-off of the profile) before it is refused."""


@dataclass(frozen=True)
class _Piece:
    """A dwell (``move`` None, the arm at rest at ``start_q``) or a move, from ``start`` [s]."""

    start: float
    duration: float
    start_q: FloatArray
    payload: float
    move: object | None
    waypoint: int


def _move(start: FloatArray, target: FloatArray, limits: MotionLimits, waypoint: int) -> object:
    from ruckig import InputParameter, Result, Ruckig, RuckigError
    from ruckig import Trajectory as RuckigTrajectory

    dof = start.size
    request = InputParameter(dof)
    request.current_position = start.tolist()
    request.target_position = target.tolist()
    request.max_velocity = limits.velocity.tolist()
    request.max_acceleration = limits.acceleration.tolist()
    request.max_jerk = limits.jerk.tolist()
    profile = RuckigTrajectory(dof)
    try:
        result = Ruckig(dof).calculate(request, profile)
    except RuckigError as error:
        detail = str(error).splitlines()[0] if str(error).strip() else "no profile"
        raise ConfigError(
            f"no move to this waypoint: {detail}", key=f"waypoints.{waypoint}"
        ) from None
    if result != Result.Working:
        raise ConfigError(
            f"no move to this waypoint (Ruckig: {result})", key=f"waypoints.{waypoint}"
        )
    return profile


def _check_extrema(profile: object, joint_limits: FloatArray, waypoint: int) -> None:
    for joint, bound in enumerate(profile.position_extrema):  # type: ignore[attr-defined]
        low, high = joint_limits[joint]
        if bound.min < low - POSITION_TOLERANCE or bound.max > high + POSITION_TOLERANCE:
            raise ConfigError(
                f"the move to this waypoint takes joint {joint + 1} outside its limits",
                key=f"waypoints.{waypoint}",
            )


def _pieces(
    waypoints: Sequence[Waypoint], limits: MotionLimits, joint_limits: FloatArray, closed: bool
) -> list[_Piece]:
    targets = [*range(1, len(waypoints)), *([0] if closed else [])]
    pieces: list[_Piece] = []
    clock, payload = 0.0, 0.0
    for index, waypoint in enumerate(waypoints):
        payload = payload if waypoint.payload is None else float(waypoint.payload)
        if waypoint.dwell > 0:
            pieces.append(_Piece(clock, waypoint.dwell, waypoint.q, payload, None, index))
            clock += waypoint.dwell
        if index >= len(targets):
            break
        target = targets[index]
        profile = _move(waypoint.q, waypoints[target].q, limits, target)
        _check_extrema(profile, joint_limits, target)
        duration = float(profile.duration)  # type: ignore[attr-defined]
        if duration > 0:
            pieces.append(_Piece(clock, duration, waypoint.q, payload, profile, target))
            clock += duration
    return pieces


def _sample_times(period: float, sample_period: float) -> FloatArray:
    count = int(np.ceil(period / sample_period - 1e-9))
    times = np.arange(count) * sample_period
    return np.append(times[times < period], period)


def generate_trajectory(
    name: str,
    waypoints: Sequence[Waypoint],
    limits: MotionLimits,
    joint_limits: FloatArray,
    *,
    sample_period: float,
    closed: bool = True,
) -> Trajectory:
    """The sampled cycle through ``waypoints`` (see the module docstring).

    Args:
        name: The cycle's name.
        waypoints: At least two rest configurations, visited in order.
        limits: Per-joint velocity, acceleration and jerk limits (> 0).
        joint_limits: (n, 2) lower and upper joint limits [rad] (``robot.joint_limits``).
        sample_period: Time between samples [s], > 0.
        closed: Return to the first waypoint at the end of the cycle.

    Raises:
        ConfigError: A non-positive limit or sample period, a waypoint of the wrong length or
            outside the joint limits, or a move Ruckig cannot compute (the key names it).
    """
    joint_limits = np.asarray(joint_limits, dtype=float)
    dof = joint_limits.shape[0]
    limits.checked(dof)
    check_waypoints(waypoints, joint_limits)
    if not (np.isfinite(sample_period) and sample_period > 0):
        raise ConfigError(f"must be finite and > 0 s, got {sample_period:g}", key="sample_period")
    pieces = _pieces(waypoints, limits, joint_limits, closed)
    period = sum(piece.duration for piece in pieces)
    if not period > 0:
        raise ConfigError("the cycle has no duration: no move and no dwell", key="waypoints")
    t = _sample_times(period, sample_period)
    q, qd, qdd = (np.zeros((t.size, dof)) for _ in range(3))
    payload = np.zeros(t.size)
    starts = np.array([piece.start for piece in pieces])
    owner = np.clip(np.searchsorted(starts, t, side="right") - 1, 0, len(pieces) - 1)
    for index, piece in enumerate(pieces):
        rows = np.flatnonzero(owner == index)
        payload[rows] = piece.payload
        if piece.move is None:
            q[rows] = piece.start_q
            continue
        for row in rows:
            position, velocity, acceleration = piece.move.at_time(  # type: ignore[attr-defined]
                min(t[row] - piece.start, piece.duration)
            )
            q[row], qd[row], qdd[row] = position, velocity, acceleration
    held = payload if any(w.payload is not None for w in waypoints) else None
    return Trajectory(name, t, q, qd, qdd, held, sample_period)
