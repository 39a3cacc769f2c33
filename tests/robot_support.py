"""Robots shared by every test area: a random general arm and the URDFs of example-robot-data."""

from __future__ import annotations

import importlib.metadata
from pathlib import Path

import numpy as np
import pytest
import yaml

from isodesign.description.robot import Actuator, Inertial, Joint, RobotDescription

SEED = 20261213
UR5_URDF_SUFFIX = "ur_description/urdf/ur5_robot.urdf"
PANDA_URDF_SUFFIX = "panda_description/urdf/panda.urdf"
Z1_URDF_SUFFIX = "z1_description/urdf/z1.urdf"
UR10_URDF_SUFFIX = "ur_description/urdf/ur10_robot.urdf"


def example_robot_urdf(suffix: str) -> Path:
    """A URDF shipped by the ``example-robot-data`` test dependency (skip if absent)."""
    try:
        files = importlib.metadata.files("example-robot-data") or []
    except importlib.metadata.PackageNotFoundError:
        files = []
    for file in files:
        if str(file).endswith(suffix):
            return Path(file.locate()).resolve()
    pytest.skip(f"example-robot-data ({suffix}) is not installed")


def ur5_urdf_path() -> Path:
    """The UR5 URDF of example-robot-data."""
    return example_robot_urdf(UR5_URDF_SUFFIX)


def random_rotation(rng: np.random.Generator) -> np.ndarray:
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    q = q * np.sign(np.diag(r))
    return q if np.linalg.det(q) > 0 else -q


def random_inertia(rng: np.random.Generator, scale: float) -> np.ndarray:
    rotation = random_rotation(rng)
    principal = scale * rng.uniform(0.2, 1.0, size=3)
    return rotation @ np.diag(principal) @ rotation.T


def random_arm(
    seed: int = SEED,
    dof: int = 6,
    prismatic: tuple[int, ...] = (),
    *,
    lower_ratio: float = 1.0,
    upper_range: tuple[float, float] = (5.0, 100.0),
    gravity: tuple[float, float, float] | None = None,
) -> RobotDescription:
    """A general serial arm: random placements, unit axes, inertias, drives, tool and gravity.

    Args:
        seed: Seed of the generator.
        dof: Number of joints.
        prismatic: Indices (from 0) of the joints that slide instead of turning.
        lower_ratio: Each lower torque bound is ``-lower_ratio`` times the upper one
            (asymmetric bounds for ratios other than 1).
        upper_range: Range of the upper torque bounds [N*m].
        gravity: Gravity [m/s^2]; default a random vector of about 9 m/s^2.
    """
    rng = np.random.default_rng(seed)
    joints = []
    for i in range(dof):
        placement = np.eye(4)
        placement[:3, :3] = random_rotation(rng)
        placement[:3, 3] = rng.uniform(-0.3, 0.3, size=3) if i else np.zeros(3)
        axis = rng.normal(size=3)
        gear = rng.choice([-1.0, 1.0]) * rng.uniform(20.0, 100.0)
        bound = rng.uniform(*upper_range)
        joints.append(
            Joint(
                name=f"j{i + 1}",
                placement=placement,
                axis=axis / np.linalg.norm(axis),
                inertial=Inertial(
                    rng.uniform(0.5, 5.0), rng.uniform(-0.2, 0.2, size=3), random_inertia(rng, 0.05)
                ),
                actuator=Actuator(gear, rng.uniform(1e-5, 1e-4), -lower_ratio * bound, bound),
                kind="prismatic" if i in prismatic else "revolute",
            )
        )
    return RobotDescription(
        name="random",
        joints=tuple(joints),
        tool=rng.uniform(-0.1, 0.1, size=3),
        gravity=rng.normal(size=3) * 5.0 if gravity is None else np.array(gravity),
    )


def write_scara(folder: Path) -> Path:
    """A 4-joint SCARA-like robot file (R, R, P, R; a 20 mm-lead screw) naming its task."""
    link = {"mass": 2.0, "com": [0.0, 0.0, 0.05], "inertia": [0.02, 0.02, 0.01, 0.0, 0.0, 0.0]}
    drive = {"gear_ratio": 100.0, "rotor_inertia": 1e-5, "motor_torque_bound": 2.0}
    screw = {"type": "prismatic", "limits": [0.0, 0.2], "gear_ratio": "2*pi/0.02"}
    rows = [
        {"a": 0.35, "alpha": 0.0, "d": 0.4},
        {"a": 0.30, "alpha": "pi", "d": 0.0},
        {"a": 0.0, "alpha": 0.0, "d": 0.1, **screw},
        {"a": 0.0, "alpha": 0.0, "d": 0.05},
    ]
    joints = [{**link, **drive, **row} for row in rows]
    data = {"name": "scara", "dh": "standard", "task": "vx,vy,vz,wz", "joints": joints}
    path = folder / "scara.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def ur10_robot_file(directory: Path) -> Path:
    """A UR10 robot file on the example-robot-data URDF with drives of a UR10-like arm:
    harmonic gears of 101, rotor inertias 1.3e-4 / 2.0e-5 kg*m^2 and motor bounds
    3.3, 3.3, 1.5, 0.55, 0.55, 0.55 N*m, tool 0.1 m along the flange axis."""
    drives = zip([1.3e-4] * 3 + [2.0e-5] * 3, [3.3, 3.3, 1.5, 0.55, 0.55, 0.55], strict=True)
    data = {
        "name": "UR10",
        "urdf": str(example_robot_urdf(UR10_URDF_SUFFIX)),
        "tip": "tool0",
        "tool": [0.0, 0.0, 0.1],
        "joints": [
            {"gear_ratio": 101, "rotor_inertia": inertia, "motor_torque_bound": bound}
            for inertia, bound in drives
        ],
    }
    path = directory / "ur10.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path
