"""Shared by the dynamics tests: the pinocchio comparison, a payload case, the PUMA 560, the UR5
(the random arm and the example-robot-data URDFs come from ``robot_support``)."""

from __future__ import annotations

import warnings
from pathlib import Path

import casadi as ca
import numpy as np
import pinocchio as pin
import yaml
from robot_support import SEED, random_inertia, ur5_urdf_path

from isodesign.description.robot import Payload, RobotDescription
from isodesign.dynamics.symbolic import SymbolicModel

RELATIVE_TOLERANCE = 1e-9
SAMPLES = 50


def close(actual: np.ndarray, expected: np.ndarray, tolerance: float = RELATIVE_TOLERANCE) -> None:
    scale = max(1.0, float(np.max(np.abs(expected))))
    np.testing.assert_allclose(actual, expected, rtol=tolerance, atol=tolerance * scale)


def samples(dof: int, seed: int = SEED) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    return rng.uniform(-np.pi, np.pi, (SAMPLES, dof)), rng.normal(0.0, 2.0, (SAMPLES, dof))


def value(function: ca.Function, *args: object) -> np.ndarray:
    return np.array(function(*args), dtype=float)


def pinocchio_terms(
    model: pin.Model, data: pin.Data, frame: int, q: np.ndarray, qd: np.ndarray
) -> dict[str, np.ndarray]:
    a = pin.crba(model, data, q)
    a = np.triu(a) + np.triu(a, 1).T
    jac = pin.computeFrameJacobian(model, data, q, frame, pin.LOCAL_WORLD_ALIGNED)
    gravity = pin.computeGeneralizedGravity(model, data, q)
    b = pin.nonLinearEffects(model, data, q, qd) - gravity
    pin.forwardKinematics(model, data, q, qd, np.zeros(model.nv))
    pin.updateFramePlacements(model, data)
    acc = pin.getFrameClassicalAcceleration(model, data, frame, pin.LOCAL_WORLD_ALIGNED)
    return {
        "A": a,
        "J": jac,
        "g": gravity,
        "b": b,
        "jdot_qdot": np.concatenate([acc.linear, acc.angular]),
    }


def symbolic_terms(model: SymbolicModel, q: np.ndarray, qd: np.ndarray) -> dict[str, np.ndarray]:
    p = model.nominal
    return {
        "A": value(model.mass_matrix, q, p),
        "J": value(model.jacobian, q),
        "g": value(model.gravity, q, p).ravel(),
        "b": value(model.velocity_torque, q, qd, p).ravel(),
        "jdot_qdot": value(model.jdot_qdot, q, qd).ravel(),
    }


def agree_with_pinocchio(model: SymbolicModel, pin_model: pin.Model, frame: int) -> None:
    """A, J, g, b and Jdot qd of ``model`` equal pinocchio's at seeded configurations."""
    data = pin_model.createData()
    qs, qds = samples(model.dof)
    for q, qd in zip(qs, qds, strict=True):
        expected = pinocchio_terms(pin_model, data, frame, q, qd)
        actual = symbolic_terms(model, q, qd)
        for name, term in expected.items():
            close(actual[name], term)


def with_payload(robot: RobotDescription, seed: int = SEED + 1) -> RobotDescription:
    rng = np.random.default_rng(seed)
    return robot.with_payload(Payload(2.5, random_inertia(rng, 0.01)))


def puma_or_skip() -> RobotDescription:
    from isodesign.description import load_robot

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the AKB link-3 triangle-inequality warning
        return load_robot("puma560")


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
