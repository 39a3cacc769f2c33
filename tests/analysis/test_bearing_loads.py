"""Joint reaction loads against pinocchio's inverse dynamics: ``data.f`` after ``pin.rnea``.

pinocchio's ``data.f[i]`` is the spatial force that joint i's parent passes to its body,
expressed in the joint's frame (moment about its origin) — the loads isodesign reports. The
applied wrench enters pinocchio as the opposite external force on the last body.
"""

from __future__ import annotations

import warnings

import numpy as np
import pinocchio as pin
import pytest
from robot_support import random_arm

from isodesign.analysis.loads.bearing_loads import BearingLimits, bearing_loads
from isodesign.description.robot import Payload, RobotDescription
from isodesign.errors import ConfigError
from isodesign.reference.pinocchio_model import build_pinocchio_model

SEED = 20261222
AGREEMENT = 1e-9
"""Agreement with pinocchio relative to the largest load of the configuration [-]."""


def robots() -> dict[str, RobotDescription]:
    from isodesign.description import load_robot

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        puma = load_robot("puma560")
    return {
        "puma": puma,
        "panda": load_robot("panda"),
        "prismatic": random_arm(SEED, dof=5, prismatic=(1, 3)),
    }


def pinocchio_loads(robot, q, qd, qdd, wrench):
    """(forces, moments, tau) of pinocchio's rnea with the wrench as an external force."""
    reference = build_pinocchio_model(robot)
    model, data = reference.model, reference.data
    pin.forwardKinematics(model, data, q)
    pin.updateFramePlacements(model, data)
    last = data.oMi[model.njoints - 1]
    tool = data.oMf[reference.tool_frame_id].translation
    external = [pin.Force.Zero() for _ in range(model.njoints)]
    force, moment = -wrench[:3], -wrench[3:] - np.cross(tool - last.translation, wrench[:3])
    external[-1] = pin.Force(last.rotation.T @ force, last.rotation.T @ moment)
    tau = np.array(pin.rnea(model, data, q, qd, qdd, external))
    forces = np.array([data.f[i].linear for i in range(1, model.njoints)])
    moments = np.array([data.f[i].angular for i in range(1, model.njoints)])
    return forces, moments, tau


@pytest.mark.parametrize("name", ["puma", "panda", "prismatic"])
@pytest.mark.parametrize("moving", [False, True])
def test_bearing_loads_are_pinocchios_joint_forces(name: str, moving: bool) -> None:
    robot = robots()[name].with_payload(Payload(1.5, np.diag([4e-3, 5e-3, 6e-3])))
    rng = np.random.default_rng(SEED)
    count = 6
    q = rng.uniform(-np.pi, np.pi, size=(count, robot.dof))
    qd = rng.normal(size=q.shape) if moving else np.zeros(q.shape)
    qdd = rng.normal(size=q.shape) if moving else np.zeros(q.shape)
    wrench = rng.normal(size=(count, 6)) * np.array([20.0, 20.0, 20.0, 2.0, 2.0, 2.0])
    loads = bearing_loads(robot, q, qd if moving else None, qdd if moving else None, wrench)
    for k in range(count):
        forces, moments, tau = pinocchio_loads(robot, q[k], qd[k], qdd[k], wrench[k])
        scale = max(np.abs(forces).max(), np.abs(moments).max())
        assert np.abs(loads.force[k] - forces).max() <= AGREEMENT * scale
        assert np.abs(loads.moment[k] - moments).max() <= AGREEMENT * scale
        assert np.abs(loads.torque[k] - tau).max() <= AGREEMENT * scale
        axes = np.array([j.axis for j in robot.joints])
        axial = np.einsum("ik,ik->i", forces, axes)
        tilting = np.linalg.norm(
            moments - np.einsum("ik,ik->i", moments, axes)[:, None] * axes, axis=1
        )
        radial = np.linalg.norm(forces - axial[:, None] * axes, axis=1)
        assert np.abs(loads.axial_force[k] - axial).max() <= AGREEMENT * scale
        assert np.abs(loads.radial_force[k] - radial).max() <= AGREEMENT * scale
        assert np.abs(loads.tilting_moment[k] - tilting).max() <= AGREEMENT * scale


def test_a_single_configuration_and_the_columns() -> None:
    robot = robots()["puma"]
    loads = bearing_loads(robot, np.zeros(6), wrench=[0.0, 0.0, -10.0, 0.0, 0.0, 0.0])
    assert loads.force.shape == (1, 6, 3)
    columns = loads.to_columns()
    assert list(columns)[:3] == [
        "axial_force_1 [N]",
        "radial_force_1 [N]",
        "tilting_moment_1 [N*m]",
    ]
    assert np.all(columns["axial_force_1 [N]"] >= 0.0)


def test_bad_input_names_its_key() -> None:
    robot = robots()["puma"]
    for kwargs, key in (
        ({"q": np.zeros(5)}, "q"),
        ({"q": np.zeros(6), "qd": np.zeros(4)}, "qd"),
        ({"q": np.zeros(6), "wrench": np.zeros(3)}, "wrench"),
        ({"q": np.full(6, np.nan)}, "q"),
    ):
        with pytest.raises(ConfigError) as error:
            bearing_loads(robot, **kwargs)
        assert error.value.key == key


def test_utilisation_is_each_load_over_its_limit() -> None:
    robot = robots()["puma"]
    loads = bearing_loads(robot, np.zeros((2, 6)), wrench=[0.0, 0.0, -50.0, 0.0, 0.0, 0.0])
    limits = BearingLimits(np.full(6, 1e3), np.full(6, 2e3), np.full(6, 50.0))
    ratio = limits.utilisation(loads)
    assert ratio.shape == (2, 6, 3)
    assert np.allclose(ratio[..., 0], np.abs(loads.axial_force) / 1e3)
    assert np.allclose(ratio[..., 2], loads.tilting_moment / 50.0)
    with pytest.raises(ConfigError) as error:
        BearingLimits(np.full(6, 1e3), np.full(6, -1.0), np.full(6, 50.0))
    assert error.value.key == "max_radial_load"
    with pytest.raises(ConfigError):
        BearingLimits(np.full(5, 1e3), np.full(5, 1e3), np.full(5, 1.0)).utilisation(loads)
