"""The a-b isotropicity curve: shape, exactness and feasibility through the dynamics."""

from __future__ import annotations

import numpy as np
import pytest
from analysis_support import (
    WELL_CONDITIONED,
    WRIST_SINGULAR,
    joint_torques,
    unit_directions,
    within_bounds,
)

from isodesign.analysis.ab_curve import ab_curve, ab_curves
from isodesign.analysis.isotropy import isotropy_from_normalised
from isodesign.analysis.normalise import normalise
from isodesign.dynamics.terms import OperationalTerms
from isodesign.errors import ConfigError
from isodesign.reference.pinocchio_terms import operational_terms_pinocchio

OVERSHOOT = 1.000001
POINTS_PER_SEGMENT = 5
DIRECTIONS_PER_POINT = 100
CURVE_TOLERANCE = 1e-12
"""Relative round-off allowed in the piecewise-linear curve [-]."""

OFFSET_TOOL = np.array([0.0, 0.0, 0.1524])
"""The paper's operational point about 6 in beyond the wrist [m]."""


def _normalised(robot, q):
    op = operational_terms_pinocchio(robot, q)
    return normalise(op, robot.torque_lower, robot.torque_upper)


@pytest.fixture(scope="module")
def coupled(puma):
    robot = puma.with_tool(OFFSET_TOOL)
    q = np.vstack([WELL_CONDITIONED, np.random.default_rng(21).uniform(-np.pi, np.pi, (5, 6))])
    return robot, _normalised(robot, q)


@pytest.mark.parametrize("robot_name", ["puma", "arm"])
def test_curve_is_decreasing_and_concave_and_ends_at_a_and_b(robot_name, request):
    robot = request.getfixturevalue(robot_name).with_tool(OFFSET_TOOL)
    norm = _normalised(robot, np.random.default_rng(22).uniform(-np.pi, np.pi, (8, 6)))
    iso = isotropy_from_normalised(norm)
    for k, curve in enumerate(ab_curves(norm)):
        b = np.array([v.b for v in curve.vertices])
        a = np.array([v.a for v in curve.vertices])
        assert curve.status == "ok" and len(curve.segments) == len(curve.vertices) - 1
        assert a[0] == pytest.approx(iso.a_iso[k], rel=CURVE_TOLERANCE) and a[-1] == 0.0
        assert b[0] == 0.0 and b[-1] == pytest.approx(iso.b_iso[k], rel=CURVE_TOLERANCE)
        assert np.all(np.diff(b) >= 0.0) and np.all(np.diff(a) <= 0.0)
        slopes = np.diff(a) / np.diff(b)
        assert np.all(np.diff(slopes) <= CURVE_TOLERANCE * np.abs(slopes[:-1]))
        assert curve.vertices[-1].limit_joint == iso.b_limit_joint[k]


def test_curve_is_the_exact_envelope_of_the_actuator_lines(coupled):
    _, norm = coupled
    for k in range(norm.count):
        curve = ab_curve(norm, k)
        b = np.linspace(0.0, curve.b_iso, 301)
        p = np.linalg.norm(norm.linear[k], axis=1)
        w = np.linalg.norm(norm.angular[k], axis=1)
        expected = ((norm.slack[k][:, None] - w[:, None] * b[None, :]) / p[:, None]).min(axis=0)
        assert np.allclose(curve.a_at(b), np.maximum(expected, 0.0), rtol=1e-10, atol=1e-12)
        for segment in curve.segments:
            middle = 0.5 * (segment.b_start + segment.b_end)
            line = (norm.slack[k] - w * middle) / p
            assert int(np.argmin(line)) + 1 == segment.limit_joint


def test_points_on_the_curve_are_feasible_and_just_beyond_are_not(coupled):
    robot, norm = coupled
    curve = ab_curve(norm, 0)
    q = WELL_CONDITIONED
    rng = np.random.default_rng(23)
    for segment in curve.segments:
        joint = segment.limit_joint
        for t in np.linspace(0.0, 1.0, POINTS_PER_SEGMENT):
            b = (1 - t) * segment.b_start + t * segment.b_end
            a = (1 - t) * segment.a_start + t * segment.a_end
            theta_dot = np.hstack(
                [
                    a * unit_directions(rng, DIRECTIONS_PER_POINT),
                    b * unit_directions(rng, DIRECTIONS_PER_POINT),
                ]
            )
            e_v, e_w = norm.linear[0, joint - 1], norm.angular[0, joint - 1]
            sign = 1.0 if norm.slack_upper[0, joint - 1] <= norm.slack_lower[0, joint - 1] else -1.0
            worst = sign * np.hstack([a * e_v / np.linalg.norm(e_v), b * e_w / np.linalg.norm(e_w)])
            theta_dot = np.vstack([theta_dot, worst])
            zero = np.zeros_like(theta_dot)
            assert within_bounds(robot, joint_torques(robot, q, zero, theta_dot)).all()
            beyond = joint_torques(robot, q, zero[:1], OVERSHOOT * worst[None])
            assert not within_bounds(robot, beyond).any()


def test_decoupled_actuators_give_a_rectangle():
    reflected = np.zeros((1, 6, 6))
    reflected[0, :3, :3] = np.diag([2.0, 3.0, 4.0])
    reflected[0, 3:, 3:] = np.diag([0.5, 0.25, 1.0])
    op = OperationalTerms(
        q=np.zeros((1, 6)),
        reflected=reflected,
        gravity=np.zeros((1, 6)),
        velocity_forms=np.zeros((1, 6, 6, 6)),
        jacobian_conditioning=np.ones(1),
        singular=np.zeros(1, dtype=bool),
    )
    curve = ab_curve(normalise(op, -np.ones(6), np.ones(6)), 0)
    assert [(v.b, v.a, v.limit_joint) for v in curve.vertices] == [
        (0.0, 0.25, 3),
        (1.0, 0.25, 6),
        (1.0, 0.0, 6),
    ]
    assert curve.a_at(np.array([0.5]))[0] == pytest.approx(0.25)


def test_a_slice_at_speed_lies_inside_the_curve_at_rest(coupled):
    _, norm = coupled
    rest = ab_curve(norm, 0)
    moving = ab_curve(norm, 0, speed=0.5 * isotropy_from_normalised(norm).e_max[0])
    assert moving.status == "ok" and moving.a_iso < rest.a_iso and moving.b_iso < rest.b_iso
    b = np.linspace(0.0, moving.b_iso, 50)
    assert np.all(moving.a_at(b) <= rest.a_at(b) + 1e-12)


def test_beyond_e_max_there_is_no_curve(coupled):
    _, norm = coupled
    curve = ab_curve(norm, 0, speed=1.01 * isotropy_from_normalised(norm).e_max[0])
    assert curve.status == "gravity_overload" and curve.vertices == ()


def test_singular_configuration_has_an_empty_curve(puma):
    curve = ab_curve(_normalised(puma, WRIST_SINGULAR), 0)
    assert curve.status == "singular" and curve.vertices == () and curve.to_dict() == []


def test_negative_speed_is_rejected(coupled):
    with pytest.raises(ConfigError, match="speed must be finite and >= 0"):
        ab_curve(coupled[1], 0, speed=-1.0)
