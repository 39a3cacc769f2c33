"""Generated cycles: within their limits, at their waypoints for their dwells, bad input refused."""

from __future__ import annotations

import numpy as np
import pytest

from isodesign.duty.generation import generate_trajectory
from isodesign.duty.waypoints import MotionLimits, Waypoint
from isodesign.errors import ConfigError

JOINT_LIMITS = np.array([[-2.0, 2.0], [-1.5, 1.5], [-3.0, 3.0]])
LIMITS = MotionLimits([1.5, 1.0, 2.0], [4.0, 3.0, 6.0], [40.0, 20.0, 80.0])
WAYPOINTS = [
    Waypoint([0.0, 0.0, 0.0], dwell=0.3),
    Waypoint([1.2, -0.8, 2.0], dwell=0.5, payload=2.0),
    Waypoint([-0.7, 0.9, -1.0], dwell=0.2, payload=0.0),
]
PERIOD = 1e-3
LIMIT_TOLERANCE = 1e-9


@pytest.fixture(scope="module")
def cycle():
    return generate_trajectory("pick", WAYPOINTS, LIMITS, JOINT_LIMITS, sample_period=PERIOD)


def test_velocity_acceleration_and_jerk_stay_within_their_limits(cycle) -> None:
    assert np.all(np.abs(cycle.qd) <= LIMITS.velocity * (1 + LIMIT_TOLERANCE))
    assert np.all(np.abs(cycle.qdd) <= LIMITS.acceleration * (1 + LIMIT_TOLERANCE))
    jerk = np.diff(cycle.qdd, axis=0) / np.diff(cycle.t)[:, None]
    assert np.all(np.abs(jerk) <= LIMITS.jerk * (1 + 1e-6))


def test_moves_are_time_optimal_for_their_slowest_joint(cycle) -> None:
    """Each move drives some joint at one of its limits (else it could be faster)."""
    moving = np.append(np.any(np.abs(cycle.qd) > 1e-12, axis=1), False)
    edges = np.flatnonzero(np.diff(moving.astype(int)))
    starts, stops = edges[::2] + 1, edges[1::2] + 1
    assert len(starts) == 3
    for start, stop in zip(starts, stops, strict=True):
        velocity = np.abs(cycle.qd[start:stop]).max(axis=0) / LIMITS.velocity
        acceleration = np.abs(cycle.qdd[start:stop]).max(axis=0) / LIMITS.acceleration
        assert max(velocity.max(), acceleration.max()) > 0.99


def test_the_arm_rests_at_each_waypoint_for_its_dwell(cycle) -> None:
    for waypoint in WAYPOINTS:
        at = np.all(np.abs(cycle.q - waypoint.q) < 1e-12, axis=1) & np.all(cycle.qd == 0, axis=1)
        rows = np.flatnonzero(at)
        assert rows.size
        # the longest run of samples at rest there lasts the dwell (within a sample)
        runs = np.split(rows, np.flatnonzero(np.diff(rows) > 1) + 1)
        longest = max(cycle.t[run[-1]] - cycle.t[run[0]] for run in runs)
        assert waypoint.dwell - 2 * PERIOD <= longest <= waypoint.dwell + 2 * PERIOD


def test_a_closed_cycle_ends_where_it_starts(cycle) -> None:
    np.testing.assert_allclose(cycle.q[-1], cycle.q[0], atol=1e-12)
    np.testing.assert_allclose(cycle.qd[-1], 0.0, atol=1e-12)
    assert cycle.period == pytest.approx(cycle.t[-1])
    assert np.allclose(np.diff(cycle.t)[:-1], PERIOD)


def test_the_payload_is_held_from_its_waypoint_on(cycle) -> None:
    at_second = np.flatnonzero(np.all(np.abs(cycle.q - WAYPOINTS[1].q) < 1e-12, axis=1))
    at_third = np.flatnonzero(np.all(np.abs(cycle.q - WAYPOINTS[2].q) < 1e-12, axis=1))
    assert np.all(cycle.payload[: at_second[0]] == 0.0)
    assert np.all(cycle.payload[at_second[0] : at_third[0]] == 2.0)
    assert np.all(cycle.payload[at_third[0] :] == 0.0)


def test_an_open_cycle_stops_at_its_last_waypoint() -> None:
    cycle = generate_trajectory(
        "open", WAYPOINTS, LIMITS, JOINT_LIMITS, sample_period=PERIOD, closed=False
    )
    np.testing.assert_allclose(cycle.q[-1], WAYPOINTS[-1].q, atol=1e-12)
    assert cycle.payload is not None


def test_without_payloads_the_robot_keeps_its_own() -> None:
    bare = [Waypoint(w.q, dwell=w.dwell) for w in WAYPOINTS]
    cycle = generate_trajectory("bare", bare, LIMITS, JOINT_LIMITS, sample_period=0.01)
    assert cycle.payload is None


@pytest.mark.parametrize(
    ("limits", "key"),
    [
        (MotionLimits([1.5, 0.0, 2.0], LIMITS.acceleration, LIMITS.jerk), "limits.velocity"),
        (MotionLimits(LIMITS.velocity, [4.0, -3.0, 6.0], LIMITS.jerk), "limits.acceleration"),
        (MotionLimits(LIMITS.velocity, LIMITS.acceleration, [40.0, 20.0]), "limits.jerk"),
        (MotionLimits(LIMITS.velocity, LIMITS.acceleration, [40.0, np.inf, 1.0]), "limits.jerk"),
    ],
)
def test_bad_limits_are_refused_naming_the_key(limits: MotionLimits, key: str) -> None:
    with pytest.raises(ConfigError) as error:
        generate_trajectory("bad", WAYPOINTS, limits, JOINT_LIMITS, sample_period=PERIOD)
    assert error.value.key == key


@pytest.mark.parametrize(
    ("waypoints", "key", "words"),
    [
        ([WAYPOINTS[0], Waypoint([0.0, 1.6, 0.0])], "waypoints.1.q", "joint 2 at 1.6 is outside"),
        ([WAYPOINTS[0], Waypoint([0.0, 0.0])], "waypoints.1.q", "2 joint values"),
        ([WAYPOINTS[0], Waypoint([0.0, 0.0, 0.1], dwell=-1.0)], "waypoints.1.dwell", ">= 0"),
        ([WAYPOINTS[0], Waypoint([0.0, 0.0, 0.1], payload=-2.0)], "waypoints.1.payload", ">= 0"),
        ([WAYPOINTS[0]], "waypoints", "at least 2"),
    ],
)
def test_bad_waypoints_are_refused_naming_the_key(waypoints, key: str, words: str) -> None:
    with pytest.raises(ConfigError, match=words) as error:
        generate_trajectory("bad", waypoints, LIMITS, JOINT_LIMITS, sample_period=PERIOD)
    assert error.value.key == key


@pytest.mark.parametrize("period", [0.0, -1e-3, np.nan])
def test_a_bad_sample_period_is_refused(period: float) -> None:
    with pytest.raises(ConfigError) as error:
        generate_trajectory("bad", WAYPOINTS, LIMITS, JOINT_LIMITS, sample_period=period)
    assert error.value.key == "sample_period"
