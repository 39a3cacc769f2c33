"""Robots shared by the dynamics tests: a random general arm, a payload case, the PUMA 560, the UR5."""

from __future__ import annotations

import importlib.metadata
import warnings
from pathlib import Path

import numpy as np
import pytest
import yaml

from isodesign.description.robot import Actuator, Inertial, Joint, Payload, RobotDescription

SEED = 20261213


def random_rotation(rng: np.random.Generator) -> np.ndarray:
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    q = q * np.sign(np.diag(r))
    return q if np.linalg.det(q) > 0 else -q


def random_inertia(rng: np.random.Generator, scale: float) -> np.ndarray:
    rotation = random_rotation(rng)
    principal = scale * rng.uniform(0.2, 1.0, size=3)
    return rotation @ np.diag(principal) @ rotation.T


def random_arm(seed: int = SEED, dof: int = 6) -> RobotDescription:
    """A general serial arm: random placements, unit axes, inertias, drives and tool."""
    rng = np.random.default_rng(seed)
    joints = []
    for i in range(dof):
        placement = np.eye(4)
        placement[:3, :3] = random_rotation(rng)
        placement[:3, 3] = rng.uniform(-0.3, 0.3, size=3) if i else np.zeros(3)
        axis = rng.normal(size=3)
        gear = rng.choice([-1.0, 1.0]) * rng.uniform(20.0, 100.0)
        bound = rng.uniform(5.0, 100.0)
        joints.append(
            Joint(
                name=f"j{i + 1}",
                placement=placement,
                axis=axis / np.linalg.norm(axis),
                inertial=Inertial(
                    rng.uniform(0.5, 5.0), rng.uniform(-0.2, 0.2, size=3), random_inertia(rng, 0.05)
                ),
                actuator=Actuator(gear, rng.uniform(1e-5, 1e-4), -bound, bound),
            )
        )
    return RobotDescription(
        name="random",
        joints=tuple(joints),
        tool=rng.uniform(-0.1, 0.1, size=3),
        gravity=rng.normal(size=3) * 5.0,
    )


def with_payload(robot: RobotDescription, seed: int = SEED + 1) -> RobotDescription:
    rng = np.random.default_rng(seed)
    return robot.with_payload(Payload(2.5, random_inertia(rng, 0.01)))


def puma_or_skip() -> RobotDescription:
    from isodesign.description import load_robot

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the AKB link-3 triangle-inequality warning
        return load_robot("puma560")


UR5_URDF_SUFFIX = "ur_description/urdf/ur5_robot.urdf"


def ur5_urdf_path() -> Path:
    """The UR5 URDF shipped by the ``example-robot-data`` test dependency (skip if absent)."""
    try:
        files = importlib.metadata.files("example-robot-data") or []
    except importlib.metadata.PackageNotFoundError:
        files = []
    for file in files:
        if str(file).endswith(UR5_URDF_SUFFIX):
            return Path(file.locate()).resolve()
    pytest.skip("example-robot-data (UR5 URDF) is not installed")


def ur5_robot(directory: Path) -> RobotDescription:
    """The UR5 loaded through a ``urdf:`` robot file with random drives."""
    from isodesign.description import load_robot

    rng = np.random.default_rng(SEED + 5)
    joints = [
        {"gear_ratio": float(rng.uniform(50, 120)), "rotor_inertia": float(rng.uniform(1e-5, 1e-4))}
        for _ in range(6)
    ]
    data = {"name": "ur5", "urdf": str(ur5_urdf_path()), "tip": "tool0", "joints": joints}
    path = directory / "ur5.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return load_robot(path)
