"""The a-f and b-m trade-off curves: ends, vertices on the boundary, limiting rows, against the
pinocchio zonotope of ``loads_support``."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from loads_support import margin, reference

from isodesign.analysis.faces import evaluate_faces
from isodesign.analysis.isotropy import isotropy
from isodesign.analysis.loads.requirement_rows import Requirement, evaluate_capability_rows
from isodesign.analysis.loads.trade_off import trade_off_curve, wrench_curves
from isodesign.analysis.loads.wrench import evaluate_wrench_map, wrench_capability
from isodesign.analysis.status import Status
from isodesign.description.robot import RobotDescription
from isodesign.description.task import parse_task
from isodesign.errors import ConfigError

SEED = 20261223
ON_BOUNDARY = 1e-9
"""Largest |margin| [-] of a point of the curve on pinocchio's rows (rounding)."""


@pytest.fixture(scope="module")
def panda() -> RobotDescription:
    from isodesign.description import load_robot

    return load_robot("panda")


@pytest.fixture(scope="module")
def puma_loaded() -> RobotDescription:
    from isodesign.description import load_robot

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return load_robot("puma560")


def configurations(robot: RobotDescription, count: int) -> np.ndarray:
    low, high = robot.joint_limits.T
    return np.random.default_rng(SEED).uniform(0.8 * low, 0.8 * high, size=(count, robot.dof))


@pytest.mark.parametrize("robot_name", ["puma_loaded", "panda"])
def test_the_curves_end_at_the_isotropic_values_and_follow_the_boundary(
    robot_name: str, request: pytest.FixtureRequest
) -> None:
    robot = request.getfixturevalue(robot_name)
    q = configurations(robot, 3)
    rows = evaluate_capability_rows(robot, q)
    iso = isotropy(evaluate_faces(robot, q), robot.torque_lower, robot.torque_upper)
    wrench = wrench_capability(
        evaluate_wrench_map(robot, q), robot.torque_lower, robot.torque_upper
    )
    for k, config in enumerate(q):
        ref = reference(robot, config)
        for curve, start, end in zip(
            wrench_curves(rows, k),
            (iso.a_iso[k], iso.b_iso[k]),
            (wrench.f_iso[k], wrench.m_iso[k]),
            strict=True,
        ):
            assert curve.status == Status.OK
            assert curve.vertices[0].x == 0.0 and curve.vertices[-1].y == 0.0
            assert curve.vertices[0].y == pytest.approx(start, rel=1e-12)
            assert curve.vertices[-1].x == pytest.approx(end, rel=1e-12)
            xs = np.array([v.x for v in curve.vertices])
            assert np.all(np.diff(xs) >= 0.0) and np.all(
                np.diff([v.y for v in curve.vertices]) <= 0.0
            )
            for x in np.linspace(0.0, xs[-1], 7):
                y = float(curve.y_at(x))
                levels = {curve.y_level: y, curve.x_level: x}
                point = (
                    levels.get("a_iso", 0.0),
                    levels.get("b_iso", 0.0),
                    levels.get("f_iso", 0.0),
                    levels.get("m_iso", 0.0),
                )
                assert abs(margin(robot, ref, *point)) <= ON_BOUNDARY
            assert np.isnan(curve.y_at(xs[-1] * 1.01))


def test_each_piece_is_limited_by_its_labelled_row(panda: RobotDescription) -> None:
    q = configurations(panda, 4)
    rows = evaluate_capability_rows(panda, q)
    for k in range(len(q)):
        for curve in wrench_curves(rows, k):
            for start, end in curve.segments:
                x, y = 0.5 * (start.x + end.x), 0.5 * (start.y + end.y)
                requirement = Requirement(**{curve.x_level: x, curve.y_level: y})
                margins = rows.take(k).margins(requirement)[0]
                tight = int(np.argmin(margins))
                assert abs(margins[tight]) <= 1e-12
                labels = {
                    "+".join(map(str, rows.joints[r])) for r in np.flatnonzero(margins <= 1e-12)
                }
                assert str(start.limit_joint) in labels


def test_held_levels_shrink_the_curve_and_can_overload(puma_loaded: RobotDescription) -> None:
    q = configurations(puma_loaded, 1)
    rows = evaluate_capability_rows(puma_loaded, q)
    free = trade_off_curve(rows, 0, "a_iso", "f_iso")
    moving = trade_off_curve(rows, 0, "a_iso", "f_iso", Requirement(b_iso=2.0, e_max=0.3))
    assert moving.vertices[0].y < free.vertices[0].y
    assert moving.vertices[-1].x < free.vertices[-1].x
    assert moving.given == Requirement(b_iso=2.0, e_max=0.3)
    huge = trade_off_curve(rows, 0, "a_iso", "f_iso", Requirement(m_iso=1e6))
    assert huge.status == Status.GRAVITY_OVERLOAD and huge.vertices == ()
    assert [row["curve"] for row in free.to_rows()] == ["a-f"] * len(free.vertices)


def test_a_position_task_has_no_b_m_curve_and_levels_are_checked(panda: RobotDescription) -> None:
    robot = panda.with_task(parse_task("vx,vy,vz"))
    rows = evaluate_capability_rows(robot, configurations(robot, 1))
    a_f, b_m = wrench_curves(rows, 0)
    assert a_f.vertices and b_m.vertices == () and b_m.status == Status.OK
    with pytest.raises(ConfigError) as error:
        trade_off_curve(rows, 0, "a_iso", "a_iso")
    assert error.value.key == "curve"
    with pytest.raises(ConfigError) as error:
        trade_off_curve(rows, 0, "a_iso", "f_iso", Requirement(m_iso=1.0))
    assert error.value.key == "m_iso"
