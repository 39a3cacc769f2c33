"""Workspace IK checked by pinocchio: every configuration reaches its target, in its region and
cone, within the joint limits; duplicates removed; unreachable targets reported; seeded."""

from __future__ import annotations

import math

import numpy as np
import pytest
from workspace_support import (
    ANGLE_TOLERANCE,
    REACH_TOLERANCE,
    cone_angles,
    inside,
    pinocchio_tool_frames,
    robot,
)

from isodesign.workspace.solve import solve_workspace
from isodesign.workspace.spec import parse_workspace

UR5_BOX = {"box": {"min": [0.3, -0.4, 0.0], "max": [0.7, 0.4, 0.5]}}
DOWN_CONE = {"axis": [0, 0, -1], "cone": 30}


def solve(name: str, **block: object):
    spec = parse_workspace({"seed": 1, **block})
    return block, solve_workspace(robot(name), spec)


def check_solutions(name: str, block: dict, solutions) -> np.ndarray:
    """Every row by pinocchio: at its target, in the region, in the limits; the frames."""
    arm = robot(name)
    points, frames = pinocchio_tool_frames(arm, solutions.q)
    assert np.linalg.norm(points - solutions.position, axis=1).max() <= REACH_TOLERANCE
    assert inside(block["region"], points, REACH_TOLERANCE).all()
    assert inside(block["region"], solutions.targets, 1e-12).all()
    limits = arm.joint_limits
    assert (solutions.q >= limits[:, 0]).all() and (solutions.q <= limits[:, 1]).all()
    np.testing.assert_allclose(solutions.tool_axis, frames[:, :, 2], atol=1e-12)
    return frames


def wrapped_gap(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.max(np.abs(np.angle(np.exp(1j * (a - b))))))


@pytest.mark.parametrize("name", ["ur5", "puma560", "panda"])
def test_cone_solutions_reach_their_targets_inside_the_cone(name: str) -> None:
    region = (
        UR5_BOX if name == "ur5" else {"box": {"min": [0.3, -0.2, 0.0], "max": [0.5, 0.2, 0.3]}}
    )
    spec, solutions = solve(name, region=region, orientation=DOWN_CONE, count=40)
    frames = check_solutions(name, spec, solutions)
    assert cone_angles(frames, DOWN_CONE["axis"]).max() <= math.radians(30) + ANGLE_TOLERANCE
    assert solutions.reached >= 30  # most of these boxes is reachable with the tool down


def test_a_fixed_frame_is_met_by_every_solution() -> None:
    rotation = np.array([[1.0, 0, 0], [0, -1, 0], [0, 0, -1]])  # roll 180 deg: tool z down
    spec, solutions = solve("ur5", region=UR5_BOX, orientation={"rpy": [180, 0, 0]}, count=30)
    frames = check_solutions("ur5", spec, solutions)
    assert np.abs(frames - rotation).max() <= 1e-6
    assert solutions.count > 30  # several IK branches per target


def test_position_only_leaves_the_orientation_free() -> None:
    spec, solutions = solve("ur5", region=UR5_BOX, count=30, ik={"seeds": 4})
    frames = check_solutions("ur5", spec, solutions)
    # nothing holds the tool axis: the solutions point it many ways
    assert cone_angles(frames, [0, 0, -1]).max() > math.radians(90)


def test_a_grid_of_targets_in_a_cylinder_and_a_shell() -> None:
    cylinder = {"cylinder": {"centre": [0, 0, 0.2], "radius": [0.3, 0.5], "height": [0, 0.2]}}
    shell = {"shell": {"centre": [0, 0, 0.1], "r_min": 0.35, "r_max": 0.5}}
    for region in (cylinder, shell):
        spec, solutions = solve("ur5", region=region, orientation=DOWN_CONE, resolution=0.1)
        check_solutions("ur5", spec, solutions)
        # the shell's poles lie on the base axis, which the shoulder offset keeps the tool from
        assert solutions.reached >= 0.95 * solutions.targets.shape[0]


def test_targets_beyond_reach_are_reported_not_dropped() -> None:
    # the UR5 reaches less than 1 m from its shoulder: this box straddles the boundary
    spec, solutions = solve(
        "ur5", region={"box": {"min": [0.5, -0.1, 0.0], "max": [1.5, 0.1, 0.2]}}, count=60
    )
    far = np.linalg.norm(solutions.targets - [0, 0, 0.089], axis=1) > 1.0
    assert far.sum() > 10
    assert set(np.flatnonzero(far)) <= set(solutions.unreachable.tolist())
    assert solutions.reached + solutions.unreachable.size == 60
    np.testing.assert_array_equal(
        solutions.unreachable_positions, solutions.targets[solutions.unreachable]
    )
    assert not set(solutions.target_index.tolist()) & set(solutions.unreachable.tolist())
    check_solutions("ur5", spec, solutions)


def test_duplicate_solutions_are_removed() -> None:
    # a full pose of a 6-joint arm has at most 8 solutions modulo whole turns: 32 seeds
    # converge to repeats of them, and each repeat must go
    _, solutions = solve(
        "ur5", region=UR5_BOX, orientation={"rpy": [180, 0, 0]}, count=10, ik={"seeds": 32}
    )
    per_target = np.bincount(solutions.target_index, minlength=10)
    assert per_target.max() <= 8
    assert per_target.max() >= 4
    revolute = ~robot("ur5").prismatic
    assert revolute.all()
    for target in range(10):
        rows = solutions.q[solutions.target_index == target]
        for i in range(len(rows)):
            for j in range(i):
                assert wrapped_gap(rows[i], rows[j]) > 1e-3


def test_solutions_one_keeps_one_per_target_and_nearest_to_picks_the_nearest() -> None:
    block = {"region": UR5_BOX, "orientation": {"rpy": [180, 0, 0]}, "count": 12}
    _, every = solve("ur5", **block)
    _, first = solve("ur5", **block, ik={"solutions": "one"})
    preferred = [0, -90, 90, -90, -90, 0]
    _, near = solve(
        "ur5", **block, ik={"solutions": "one", "nearest_to": preferred, "units": "deg"}
    )
    for one in (first, near):
        assert np.array_equal(one.target_index, np.unique(every.target_index))
    goal = np.radians(preferred)
    for row, target in enumerate(near.target_index):
        candidates = every.q[every.target_index == target]
        gaps = [np.linalg.norm(np.angle(np.exp(1j * (c - goal)))) for c in candidates]
        assert np.allclose(near.q[row], candidates[int(np.argmin(gaps))])
        assert np.allclose(first.q[row], candidates[0])


def test_seeded_runs_are_reproducible_and_the_seed_matters() -> None:
    block = {"region": UR5_BOX, "orientation": DOWN_CONE, "count": 20}
    _, a = solve("ur5", **block)
    _, b = solve("ur5", **block)
    np.testing.assert_array_equal(a.q, b.q)
    np.testing.assert_array_equal(a.targets, b.targets)
    np.testing.assert_array_equal(a.target_index, b.target_index)
    other = solve_workspace(robot("ur5"), parse_workspace({**block, "seed": 2}))
    assert not np.allclose(other.targets, a.targets)


def test_narrow_limits_are_respected() -> None:
    # the Panda's fourth joint lives in [-176, -4] deg and its sixth in [-1, 215] deg
    spec, solutions = solve(
        "panda",
        region={"shell": {"centre": [0, 0, 0.333], "r_min": 0.3, "r_max": 0.6}},
        count=30,
        ik={"seeds": 4},
    )
    check_solutions("panda", spec, solutions)
    assert solutions.reached >= 20


def test_a_rotation_matrix_is_the_same_goal_as_its_rpy() -> None:
    block = {"region": UR5_BOX, "count": 8}
    _, by_rpy = solve("ur5", **block, orientation={"rpy": [180, 0, 0]})
    matrix = [[1, 0, 0], [0, -1, 0], [0, 0, -1]]
    _, by_matrix = solve("ur5", **block, orientation={"matrix": matrix})
    assert np.array_equal(by_rpy.target_index, by_matrix.target_index)
    np.testing.assert_allclose(by_rpy.q, by_matrix.q, atol=1e-6)


def test_a_redundant_arm_keeps_distinct_postures_per_target() -> None:
    # the Panda has a joint to spare even for a full pose: each seed settles its own posture
    block = {"region": {"box": {"min": [0.3, -0.2, 0.2], "max": [0.5, 0.2, 0.4]}}, "count": 10}
    spec, solutions = solve("panda", **block, orientation={"rpy": [180, 0, 0]}, ik={"seeds": 6})
    frames = check_solutions("panda", spec, solutions)
    assert np.abs(frames - np.diag([1.0, -1.0, -1.0])).max() <= 1e-6
    per_target = np.bincount(solutions.target_index, minlength=10)
    assert np.median(per_target) >= 3
