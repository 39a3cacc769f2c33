"""The largest payload against pinocchio (the payload appended as a body) and the direct path.

With the mass found, the requirement holds on pinocchio's A, J and g (the zonotope and holding
rows of ``loads_support``) and fails at ``m (1 + 1e-6)``; with speed, the same on isodesign's
direct evaluation of the robot with that payload (no interpolation in the payload mass).
"""

from __future__ import annotations

import warnings
from dataclasses import replace

import numpy as np
import pytest
from loads_support import margin, reference
from robot_support import random_arm

from isodesign.analysis.loads.payload import max_payload, max_payloads, payload_terms
from isodesign.analysis.loads.requirement_rows import Requirement, evaluate_capability_rows
from isodesign.description.robot import Payload, RobotDescription
from isodesign.description.task import parse_task
from isodesign.dynamics.compiled import compiled_model
from isodesign.errors import ConfigError

SEED = 20261221
ABOVE = 1.0 + 1e-6
"""The factor on the largest payload at which the requirement must fail."""
MET = 1e-9
"""Margin [-] within which the requirement counts as met at the largest payload (rounding)."""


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


REQUIREMENTS = {
    "puma_loaded": Requirement(a_iso=1.0, b_iso=3.0, f_iso=20.0, m_iso=1.0),
    "panda": Requirement(a_iso=2.0, b_iso=5.0, f_iso=10.0, m_iso=1.0),
}


@pytest.mark.parametrize("robot_name", ["puma_loaded", "panda"])
def test_the_largest_payload_meets_the_requirement_on_pinocchio_and_fails_just_above(
    robot_name: str, request: pytest.FixtureRequest
) -> None:
    robot = request.getfixturevalue(robot_name)
    requirement = REQUIREMENTS[robot_name]
    found = 0
    for config in configurations(robot, 8):
        limit = max_payload(robot, config, requirement)
        if limit.status != "ok":
            assert limit.status == "infeasible"
            assert margin(robot, reference(robot, config), *_levels(requirement)) < 0.0
            continue
        found += 1
        heaviest = limit.max_payload
        at = margin(
            robot.with_payload(Payload(heaviest)),
            reference_with(robot, config, heaviest),
            *_levels(requirement),
        )
        above = margin(
            robot.with_payload(Payload(heaviest * ABOVE)),
            reference_with(robot, config, heaviest * ABOVE),
            *_levels(requirement),
        )
        assert -MET <= at <= 1e-6
        assert above < 0.0
    assert found >= 4


def _levels(requirement: Requirement) -> tuple[float, float, float, float]:
    return requirement.a_iso, requirement.b_iso, requirement.f_iso, requirement.m_iso


def reference_with(robot: RobotDescription, config: np.ndarray, mass: float):
    return reference(robot.with_payload(Payload(mass)), config)


@pytest.mark.parametrize("robot_name", ["puma_loaded", "panda"])
def test_with_speed_and_inertia_the_direct_evaluation_agrees(
    robot_name: str, request: pytest.FixtureRequest
) -> None:
    robot = request.getfixturevalue(robot_name)
    requirement = Requirement(a_iso=1.0, f_iso=5.0, e_max=0.4)
    gyration = np.diag([2e-3, 3e-3, 1e-3])
    found = 0
    for config in configurations(robot, 4):
        limit = max_payload(robot, config, requirement, gyration=gyration)
        if limit.status != "ok":
            continue
        found += 1
        for mass, met in ((limit.max_payload, True), (limit.max_payload * ABOVE, False)):
            loaded = robot.with_payload(Payload(mass, mass * gyration))
            value = evaluate_capability_rows(loaded, config[None])
            assert (value.margin(requirement)[0] >= -MET) == met
    assert found >= 2


def test_the_terms_are_affine_in_the_payload_mass(panda: RobotDescription) -> None:
    q = configurations(panda, 3)
    gyration = np.diag([1e-3, 2e-3, 3e-3])
    terms = payload_terms(panda, q, gyration)
    mass = 3.7
    loaded = panda.with_payload(Payload(mass, mass * gyration))
    direct = compiled_model(loaded).evaluate(q)
    interpolated = terms.joint_space(np.full(len(q), mass))
    for name in ("mass_matrix", "gravity", "christoffel", "jacobian", "jacobian_hessian"):
        expected = getattr(direct, name)
        assert np.allclose(
            getattr(interpolated, name), expected, rtol=1e-12, atol=1e-12 * np.abs(expected).max()
        )


def test_a_payload_that_relieves_a_joint_gives_an_interval_above_zero() -> None:
    """A general arm with asymmetric bounds (lower = -0.3 upper), asked to hold 1 % more force
    than it can empty: a payload pulls the limiting joint towards the bounds' centre, so the
    feasible masses form an interval above 0, whose ends pinocchio confirms."""
    robot = random_arm(0, lower_ratio=0.3, upper_range=(150.0, 300.0), gravity=(0.0, 0.0, -9.81))
    config = np.random.default_rng(0).uniform(-np.pi, np.pi, size=(20, 6))[0]
    base = evaluate_capability_rows(robot, config[None])
    force = float(base.isotropic("f_iso")[0][0]) * 1.01
    limit = max_payload(robot, config, Requirement(f_iso=force))
    assert limit.status == "ok" and 0.0 < limit.min_payload < limit.max_payload
    ends = (
        (limit.min_payload, True),
        (limit.min_payload * (1.0 - 1e-6), False),
        (limit.max_payload, True),
        (limit.max_payload * ABOVE, False),
    )
    for mass, met in ends:
        value = margin(
            robot.with_payload(Payload(mass)), reference_with(robot, config, mass), force=force
        )
        assert (value >= -MET) == met, mass


def test_bad_input_is_a_config_error(panda: RobotDescription) -> None:
    with pytest.raises(ConfigError) as error:
        max_payload(panda.with_task(parse_task("vx,vy,vz")), np.zeros(7), Requirement(b_iso=1.0))
    assert error.value.key == "b_iso"
    with pytest.raises(ConfigError) as error:
        max_payload(panda, np.zeros(6), Requirement(a_iso=1.0))
    assert error.value.key == "q"


def test_the_batch_is_the_configurations_one_by_one(puma_loaded: RobotDescription) -> None:
    q = configurations(puma_loaded, 10)
    requirement = Requirement(a_iso=1.0, f_iso=20.0, e_max=0.2)
    batch = max_payloads(puma_loaded, q, requirement)
    assert batch.to_columns()["max_payload [kg]"] is batch.max_payload
    for k, config in enumerate(q):
        one = max_payload(puma_loaded, config, requirement)
        assert one.status == batch.status[k]
        assert np.allclose(one.max_payload, batch.max_payload[k], rtol=1e-11, equal_nan=True)
        assert one.limit_joint == batch.limit(k).limit_joint


def test_interpolated_faces_are_the_faces_of_the_interpolated_terms(
    puma_loaded: RobotDescription,
) -> None:
    q = configurations(puma_loaded, 5)
    terms = payload_terms(puma_loaded, q, np.diag([1e-3, 2e-3, 3e-3]))
    assert terms.faces is not None
    masses = np.linspace(0.5, 12.0, len(q))
    low, high = puma_loaded.torque_lower, puma_loaded.torque_upper
    fast = terms.rows(masses, low, high)
    exact = replace(terms, faces=None).rows(masses, low, high)
    for name in (
        "linear",
        "angular",
        "force",
        "moment",
        "speed_upper",
        "speed_lower",
        "slack_upper",
    ):
        assert np.allclose(getattr(fast, name), getattr(exact, name), rtol=1e-10, atol=1e-13)
