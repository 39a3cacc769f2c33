"""Fixtures of the dynamics tests (the builders live in dynamics_support.py)."""

from __future__ import annotations

import pytest
from dynamics_support import puma_or_skip, ur5_robot, with_payload
from robot_support import SEED, random_arm

from isodesign.description.robot import RobotDescription


@pytest.fixture(scope="session")
def arm() -> RobotDescription:
    return random_arm()


@pytest.fixture(scope="session")
def payload_arm() -> RobotDescription:
    return with_payload(random_arm(SEED + 7))


@pytest.fixture(scope="session")
def puma() -> RobotDescription:
    return puma_or_skip()


@pytest.fixture(scope="session")
def ur5(tmp_path_factory: pytest.TempPathFactory) -> RobotDescription:
    return ur5_robot(tmp_path_factory.mktemp("ur5"))
