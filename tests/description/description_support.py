"""Shared helpers of the description tests: a valid DH robot as plain data, random configurations."""

from __future__ import annotations

import copy
from pathlib import Path
from typing import Any

import numpy as np
import yaml


def two_link_robot() -> dict[str, Any]:
    """A valid modified-DH 2-link robot file as plain data (a fresh copy each call)."""
    joint = {
        "a": 0.0,
        "alpha": 0.0,
        "d": 0.1,
        "mass": 1.0,
        "com": [0.1, 0.0, 0.0],
        "inertia": [0.01, 0.02, 0.02, 0.0, 0.0, 0.0],
        "gear_ratio": 50.0,
        "rotor_inertia": 1e-5,
        "motor_torque_bound": 0.5,
    }
    second = dict(joint, a=0.3, alpha="pi/2", limits=[-1.0, 1.0])
    return copy.deepcopy(
        {"name": "two link", "dh": "modified", "task": ["vx", "vy"], "joints": [joint, second]}
    )


def write_yaml(directory: Path, data: Any, name: str = "robot.yaml") -> Path:
    path = directory / name
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    return path


def random_configurations(count: int, dof: int, seed: int) -> np.ndarray:
    return np.random.default_rng(seed).uniform(-np.pi, np.pi, size=(count, dof))
