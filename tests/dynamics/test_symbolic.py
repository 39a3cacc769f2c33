"""The CasADi model against pinocchio, finite differences and the physics of docs/method.md."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pinocchio as pin
import pytest
from dynamics_support import (
    agree_with_pinocchio,
    close,
    pinocchio_terms,
    samples,
    value,
)
from robot_support import SEED

from isodesign.description.robot import RobotDescription
from isodesign.dynamics.parameters import GROUPS
from isodesign.dynamics.symbolic import SymbolicModel, build_symbolic_model
from isodesign.reference.pinocchio_model import build_pinocchio_model

FD_STEP = 1e-6
FD_TOLERANCE = 1e-6
SPD_MARGIN = 1e-9


@pytest.mark.parametrize("robot_name", ["arm", "payload_arm", "puma"])
def test_terms_agree_with_pinocchio(robot_name: str, request: pytest.FixtureRequest) -> None:
    robot: RobotDescription = request.getfixturevalue(robot_name)
    reference = build_pinocchio_model(robot)
    agree_with_pinocchio(build_symbolic_model(robot), reference.model, reference.tool_frame_id)


def test_ur5_agrees_with_pinocchio_urdf_model(ur5: RobotDescription) -> None:
    from robot_support import ur5_urdf_path

    model = pin.buildModelFromUrdf(str(ur5_urdf_path()))
    model.armature = np.array([j.actuator.reflected_inertia for j in ur5.joints])
    agree_with_pinocchio(build_symbolic_model(ur5), model, model.getFrameId("tool0"))


def test_puma_payload_agrees_with_pinocchio(puma: RobotDescription) -> None:
    from dynamics_support import with_payload

    robot = with_payload(puma.with_tool(np.array([0.0, 0.0, 0.1524])))
    reference = build_pinocchio_model(robot)
    agree_with_pinocchio(build_symbolic_model(robot), reference.model, reference.tool_frame_id)


def test_mass_matrix_is_symmetric_positive_definite(arm: RobotDescription) -> None:
    model = build_symbolic_model(arm)
    for q in samples(arm.dof)[0]:
        a = value(model.mass_matrix, q, model.nominal)
        np.testing.assert_array_equal(a, a.T)
        assert np.linalg.eigvalsh(a).min() > SPD_MARGIN


def _central_difference(function: ca.Function, args: list[np.ndarray], index: int) -> np.ndarray:
    x = args[index]
    columns = []
    for k in range(x.size):
        step = np.zeros_like(x)
        step[k] = FD_STEP * max(1.0, abs(x[k]))
        plus = [a if i != index else x + step for i, a in enumerate(args)]
        minus = [a if i != index else x - step for i, a in enumerate(args)]
        diff = value(function, *plus) - value(function, *minus)
        columns.append(diff.ravel(order="F") / (2 * step[k]))
    return np.stack(columns, axis=1)


def _exact_jacobian(function: ca.Function, args: list[np.ndarray], index: int) -> np.ndarray:
    symbols = [ca.SX.sym(f"x{i}", a.size) for i, a in enumerate(args)]
    out = function(*symbols)
    jac = ca.Function("derivative", symbols, [ca.jacobian(ca.vec(out), symbols[index])])
    return value(jac, *args)


@pytest.mark.parametrize(
    ("name", "arguments"),
    [
        ("mass_matrix", "qp"),
        ("jacobian", "q"),
        ("gravity", "qp"),
        ("velocity_torque", "qvp"),
        ("jdot_qdot", "qv"),
    ],
)
def test_derivatives_match_central_differences(
    name: str, arguments: str, payload_arm: RobotDescription
) -> None:
    model = build_symbolic_model(payload_arm)
    rng = np.random.default_rng(SEED + 3)
    values = {
        "q": rng.uniform(-np.pi, np.pi, payload_arm.dof),
        "v": rng.normal(size=payload_arm.dof),
        "p": model.nominal + rng.uniform(0.1, 1.0, model.nominal.size),
    }
    args = [values[c] for c in arguments]
    function = getattr(model, name)
    for index in range(len(args)):
        exact = _exact_jacobian(function, args, index)
        numeric = _central_difference(function, args, index)
        close(exact, numeric, FD_TOLERANCE)


@pytest.mark.parametrize("group", GROUPS)
def test_every_parameter_group_acts(group: str, payload_arm: RobotDescription) -> None:
    model = build_symbolic_model(payload_arm)
    q = samples(payload_arm.dof)[0][0]
    p = model.nominal.copy()
    p[model.parameters.group(group)] += 0.5
    changed = value(model.mass_matrix, q, p) - value(model.mass_matrix, q, model.nominal)
    assert np.abs(changed).max() > 1e-6


def test_parameters_reproduce_the_robot_they_stand_for(arm: RobotDescription) -> None:
    """Carried and payload masses in p equal the same masses built into the description."""
    from dataclasses import replace

    from isodesign.description.robot import Inertial, Payload

    model = build_symbolic_model(arm)
    layout = model.parameters
    p = model.nominal.copy()
    p[layout.carried_mass] = np.arange(1.0, arm.dof + 1.0)
    p[layout.payload_mass] = 1.5
    joints = list(arm.joints)
    for i, joint in enumerate(joints):
        at = arm.joints[i + 1].placement[:3, 3] if i + 1 < arm.dof else arm.tool_in_joint_frame
        point = Inertial.point_mass(float(i + 1), at)
        mass = joint.inertial.mass + point.mass
        com = (joint.inertial.mass * joint.inertial.com + point.mass * at) / mass
        inertia = sum(
            part.inertia
            + part.mass
            * (
                np.dot(part.com - com, part.com - com) * np.eye(3)
                - np.outer(part.com - com, part.com - com)
            )
            for part in (joint.inertial, point)
        )
        joints[i] = replace(joint, inertial=Inertial(mass, com, inertia))
    lumped = replace(arm, joints=tuple(joints), payload=Payload(1.5))
    reference = build_pinocchio_model(lumped)
    q, qd = samples(arm.dof)
    for k in range(5):
        data = reference.data
        expected = pinocchio_terms(reference.model, data, reference.tool_frame_id, q[k], qd[k])
        close(value(model.mass_matrix, q[k], p), expected["A"])
        close(value(model.gravity, q[k], p).ravel(), expected["g"])
        close(value(model.velocity_torque, q[k], qd[k], p).ravel(), expected["b"])


BOUND_SCALE = 50.0


def _bounds(robot: RobotDescription) -> tuple[np.ndarray, np.ndarray]:
    return robot.torque_lower, robot.torque_upper


def _reflected(model: SymbolicModel, q: np.ndarray) -> np.ndarray:
    """``R = A J^-1`` of a square arm at ``q``."""
    return value(model.mass_matrix, q, model.nominal) @ np.linalg.inv(value(model.jacobian, q))


def test_moving_the_tool_keeps_e_v_and_shifts_e_w(arm: RobotDescription) -> None:
    offset = np.array([0.05, -0.12, 0.2])
    moved = arm.with_tool(arm.tool + offset)
    base, shifted = build_symbolic_model(arm), build_symbolic_model(moved)
    for q in samples(arm.dof)[0][:10]:
        before, after = _reflected(base, q), _reflected(shifted, q)
        r = (value(shifted.tool_position, q) - value(base.tool_position, q)).ravel()
        cross = np.array([[0, -r[2], r[1]], [r[2], 0, -r[0]], [-r[1], r[0], 0]])
        close(after[:, :3], before[:, :3])
        close(after[:, 3:], before[:, 3:] + before[:, :3] @ cross)


def test_model_is_cached_by_fingerprint(arm: RobotDescription) -> None:
    assert build_symbolic_model(arm) is build_symbolic_model(arm)
    heavier = arm.with_payload(None).with_torque_scale(np.full(arm.dof, 2.0))
    assert build_symbolic_model(heavier) is not build_symbolic_model(arm)
    assert build_symbolic_model(heavier).structure == build_symbolic_model(arm).structure


def test_rejects_an_arm_without_joints() -> None:
    from isodesign.errors import ModelError

    with pytest.raises(ModelError, match="has no joints"):
        build_symbolic_model(RobotDescription(name="empty", joints=()))


def test_closed_form_christoffel_equals_differentiated_mass_matrix(
    payload_arm: RobotDescription,
) -> None:
    from isodesign.reference.christoffel import christoffel_by_differentiation

    model = build_symbolic_model(payload_arm)
    q = ca.SX.sym("q", payload_arm.dof)
    p = ca.SX.sym("p", model.parameters.size)
    by_ad = ca.Function(
        "by_ad", [q, p], [christoffel_by_differentiation(model.mass_matrix(q, p), q)]
    )
    for sample in samples(payload_arm.dof)[0][:10]:
        expected = value(by_ad, sample, model.nominal)
        close(value(model.christoffel, sample, model.nominal), expected)
