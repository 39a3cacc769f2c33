"""Shared fixtures of the sizing tests: the PUMA 560 at a seeded set of regular configurations."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from isodesign.description import load_robot
from isodesign.description.robot import RobotDescription
from isodesign.dynamics.compiled import evaluate_operational

TOOL = np.array([0.0, 0.0, 0.1524])
"""The paper's operational point, 6 in out from the wrist [m]."""
MIN_CONDITIONING = 0.05
"""Keep configurations whose sigma_min/sigma_max(J) is above this (well away from singular)."""


def regular_configurations(robot: RobotDescription, count: int, seed: int) -> np.ndarray:
    """``count`` seeded configurations within the joint limits, away from singularities."""
    rng = np.random.default_rng(seed)
    limits = robot.joint_limits
    q = rng.uniform(limits[:, 0], limits[:, 1], size=(8 * count, robot.dof))
    op = evaluate_operational(robot, q)
    keep = np.flatnonzero(op.jacobian_conditioning > MIN_CONDITIONING)[:count]
    assert keep.size == count
    return q[keep]


@pytest.fixture(scope="session")
def puma() -> RobotDescription:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return load_robot("puma560", tool=TOOL)


@pytest.fixture(scope="session")
def puma_q(puma: RobotDescription) -> np.ndarray:
    return regular_configurations(puma, 60, seed=5)
