"""The batched forward kinematics and Jacobian against pinocchio; the joint window; duplicates."""

from __future__ import annotations

import numpy as np
import pytest
from workspace_support import pinocchio_tool_frames, robot

from isodesign.reference.pinocchio_model import build_pinocchio_model
from isodesign.workspace.ik import JointWindow
from isodesign.workspace.kinematics import ChainKinematics
from isodesign.workspace.solutions import distinct


@pytest.mark.parametrize("name", ["ur5", "puma560", "panda", "planar3"])
def test_poses_and_jacobian_match_pinocchio(name: str) -> None:
    arm = robot(name)
    q = np.random.default_rng(3).uniform(-3, 3, (12, arm.dof))
    poses = ChainKinematics.of(arm).poses(q, jacobian=True)
    points, frames = pinocchio_tool_frames(arm, q)
    np.testing.assert_allclose(poses.position, points, atol=1e-12)
    np.testing.assert_allclose(poses.rotation, frames, atol=1e-12)
    reference = build_pinocchio_model(arm)
    for row in range(len(q)):
        np.testing.assert_allclose(poses.jacobian[row], reference.tool_jacobian(q[row]), atol=1e-12)


def test_the_window_wraps_by_turns_and_clamps_to_the_nearer_limit() -> None:
    window = JointWindow(
        np.array([-np.pi, -1.0, 0.0]), np.array([np.pi, 1.0, 0.5]), np.array([True, True, False])
    )
    q = np.array([[3 * np.pi / 2, 2 * np.pi + 0.5, 0.7], [-7.0, 4.0, -0.2], [0.1, 3.0, 0.2]])
    projected = window.project(q)
    # 3 pi / 2 is -pi / 2 a turn down; 2 pi + 0.5 is 0.5; a slide is clamped
    np.testing.assert_allclose(projected[0], [-np.pi / 2, 0.5, 0.5])
    # -7 is -7 + 2 pi; 4 rad is 2.28 rad short of -1 (a turn down) and 3 rad past +1
    np.testing.assert_allclose(projected[1], [-7 + 2 * np.pi, -1.0, 0.0])
    # 3 rad is 2 rad past +1 and 2.28 rad short of -1
    np.testing.assert_allclose(projected[2], [0.1, 1.0, 0.2])


def test_distinct_drops_repeats_up_to_whole_turns() -> None:
    base = np.array([0.1, -1.2, 2.0])
    q = np.array(
        [
            base,
            base + np.array([2 * np.pi, 0, -2 * np.pi]),
            base + 1e-8,
            base + np.array([0, 0.01, 0]),
            base,
        ]
    )
    assert distinct(q, np.array([True, True, True])).tolist() == [0, 3]
    # a prismatic joint does not wrap
    assert distinct(q[:2], np.array([True, True, False])).tolist() == [0, 1]
