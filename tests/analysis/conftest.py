"""Fixtures of the analysis tests: the AKB PUMA 560 (robot file, and built by hand) and a random arm."""

from __future__ import annotations

import warnings

import pytest
from analysis_support import puma_by_hand, random_arm

from isodesign.description.robot import RobotDescription


@pytest.fixture(scope="session")
def puma() -> RobotDescription:
    """The PUMA 560 from the shipped robot file if the loader is available, else built by hand."""
    try:
        from isodesign.description import load_robot
    except ImportError:
        return puma_by_hand()
    with warnings.catch_warnings():
        warnings.simplefilter(
            "ignore"
        )  # the published link-3 moments break the triangle inequality
        return load_robot("puma560")


@pytest.fixture(scope="session")
def puma_reference() -> RobotDescription:
    return puma_by_hand()


@pytest.fixture(scope="session")
def arm() -> RobotDescription:
    return random_arm(2)
