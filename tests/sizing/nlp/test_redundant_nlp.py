"""Nonlinear sizing of arms whose faces couple joints: the 7-joint Panda and a reduced task.

The closed-form face rows are checked against the analysis's faces at a design far from the
robot's, and the sized designs against an independent re-analysis in pinocchio: the zonotope of
task accelerations at rest, ``B (tau - g)`` with ``B = J A^-1`` from pinocchio's mass matrix,
its face normals found afresh (a null vector of each subset of ``B``'s columns), must hold the
required ball of accelerations at every configuration.
"""

from __future__ import annotations

import itertools

import casadi as ca
import numpy as np
import pinocchio as pin
import pytest

from isodesign.analysis.faces import task_faces
from isodesign.description import load_robot
from isodesign.description.task import parse_task
from isodesign.reference.pinocchio_model import TOOL_FRAME, build_pinocchio_model
from isodesign.sizing.catalogue.coupled_rows import joint_space_basis
from isodesign.sizing.coefficients import RequirementLevels
from isodesign.sizing.nlp.face_rows import FaceRows
from isodesign.sizing.run import size_design
from isodesign.sizing.sizing_block import SizingSpec

ROW_TOLERANCE = 1e-9
"""Relative agreement of the closed-form rows with the analysis's faces."""
VERIFY_TOLERANCE = 1e-6
"""Relative margin every independently found face must keep."""
BINDING = 1e-4
"""The optimum leaves some face of some configuration within this relative margin (the test
would pass a design far above the requirement otherwise)."""
PANDA_Q_DEG = np.array(
    [
        [10.0, -30.0, 20.0, -120.0, 15.0, 100.0, 45.0],
        [-20.0, 20.0, -10.0, -90.0, 0.0, 80.0, 0.0],
        [40.0, 10.0, -30.0, -60.0, 30.0, 120.0, -30.0],
        [-60.0, -20.0, 50.0, -140.0, -40.0, 60.0, 90.0],
    ]
)


@pytest.fixture(scope="module")
def panda():
    return load_robot("panda")


@pytest.fixture(scope="module")
def reduced(puma):
    return puma.with_task(parse_task("vx,vy,vz"))


def _rows_agree(robot, q, weights):
    basis = joint_space_basis(robot, q)
    rows = FaceRows(basis, robot.task, weights)
    n = robot.dof
    rng = np.random.default_rng(7)
    pi = np.concatenate([rng.uniform(0.5, 3.0, n), rng.uniform(0.0, 2.0, n - 1)])
    pi[:n] *= robot.gear_ratios**2 * robot.rotor_inertias + 1e-3
    faces = task_faces(basis.at(pi[None]), robot.task)
    forms = faces.weighted_forms(weights)
    symbol = ca.SX.sym("pi", pi.size)
    m = robot.task.dimension
    checked = 0
    for k in range(q.shape[0]):
        shared = rows.configuration(k, symbol)
        gamma = rows.christoffel(k, symbol)
        for f in range(len(rows.subsets)):
            face = rows.face(k, f, shared)
            u = rng.normal(size=m)
            value = rows.velocity(k, face, shared, gamma, u)
            out = ca.Function("f", [symbol], [face["c"], face["h"], face["load"], value])(pi)
            c, h, load, velocity = (np.asarray(v, dtype=float).reshape(-1) for v in out)
            expected_c = faces.coupling[k, f]
            if not np.any(expected_c):
                continue
            factor = np.sign(c @ expected_c) / np.max(np.abs(c))
            normal = np.zeros(m)
            normal[list(robot.task.linear_rows)] = faces.linear[k, f]
            normal[list(robot.task.angular_rows)] = faces.angular[k, f]
            np.testing.assert_allclose(factor * c, expected_c, atol=ROW_TOLERANCE)
            scale = np.max(np.abs(normal))
            np.testing.assert_allclose(factor * h, normal, atol=ROW_TOLERANCE * scale)
            assert factor * load == pytest.approx(faces.gravity[k, f], abs=ROW_TOLERANCE * scale)
            form = u @ forms[k, f] @ u
            assert factor * velocity[0] == pytest.approx(
                form, abs=ROW_TOLERANCE * np.max(np.abs(forms[k, f])) * (u @ u)
            )
            checked += 1
    assert checked >= q.shape[0] * len(rows.subsets) // 2


def test_closed_form_rows_are_the_analysis_faces_of_the_panda(panda):
    _rows_agree(panda, np.radians(PANDA_Q_DEG[:2]), np.array([1.0, 1.0, 1.0, 2.0, 2.0, 2.0]))


def test_closed_form_rows_are_the_analysis_faces_of_a_position_task(reduced, puma_q):
    _rows_agree(reduced, puma_q[:2], None)


def _reference(robot, result):
    """Pinocchio's model of ``robot`` rebuilt by hand for the sized design: the carried masses
    as point masses at joint i+1's origin on link i, the reflected rotor inertias as armature."""
    model = build_pinocchio_model(robot).model
    carried = result.table["carried_mass [kg]"].to_numpy()
    for i in range(robot.dof - 1):
        origin = robot.joints[i + 1].placement[:3, 3]
        model.inertias[i + 1] = model.inertias[i + 1] + pin.Inertia(
            carried[i], np.array(origin), np.zeros((3, 3))
        )
    model.armature = result.gear_ratio**2 * result.rotor_inertia
    return model


def _pinocchio_terms(robot, result, q):
    """Per configuration: the mass matrix, gravity torque and task Jacobian from pinocchio."""
    model = _reference(robot, result)
    data = model.createData()
    frame = model.getFrameId(TOOL_FRAME)
    for config in q:
        mass = pin.crba(model, data, config)
        mass = np.triu(mass) + np.triu(mass, 1).T
        gravity = pin.computeGeneralizedGravity(model, data, config).copy()
        jacobian = pin.computeFrameJacobian(model, data, config, frame, pin.LOCAL_WORLD_ALIGNED)
        yield mass, gravity, np.array(jacobian)[list(robot.task.rows)]


def _independent_margin(robot, result, q, levels) -> np.ndarray:
    """(N,) smallest relative margin over freshly computed faces at rest (pinocchio)."""
    linear, angular = list(robot.task.linear_rows), list(robot.task.angular_rows)
    tau = result.torque_bound
    n, m = robot.dof, robot.task.dimension
    margins = []
    for mass, gravity, jt in _pinocchio_terms(robot, result, q):
        b = jt @ np.linalg.inv(mass)
        worst = np.inf
        for subset in itertools.combinations(range(n), m - 1):
            h = np.linalg.svd(b[:, list(subset)].T)[2][-1]
            c = b.T @ h
            if np.max(np.abs(c)) < 1e-9 * np.linalg.norm(b):
                continue
            offered = np.abs(c) @ tau
            need = levels.a * np.linalg.norm(h[linear]) + levels.b * np.linalg.norm(h[angular])
            worst = min(worst, (offered - abs(c @ gravity) - need) / offered)
        margins.append(worst)
    return np.array(margins)


def _sized(robot, q, requirements, objective="min_cost"):
    spec = SizingSpec.model_validate(
        {
            "method": "nlp",
            "objective": objective,
            "requirements": requirements,
            "nlp": {"gear_ratio_range": [0.3, 3.0]},
        }
    )
    result = size_design(spec, robot, q)
    assert result.status == "optimal", result.message
    assert result.verification is not None and result.verification.met
    return result


def test_the_panda_nlp_design_holds_every_face_in_pinocchio(panda):
    q = np.radians(PANDA_Q_DEG)
    result = _sized(panda, q, {"a_iso": 8.0, "b_iso": 30.0})
    margin = _independent_margin(panda, result, q, RequirementLevels(a=8.0, b=30.0))
    assert np.all(margin >= -VERIFY_TOLERANCE), margin
    assert np.min(margin) <= BINDING, margin
    # the design is not the robot's own
    assert not np.allclose(result.torque_bound, panda.torque_upper)


def test_a_position_task_nlp_design_holds_every_face_in_pinocchio(reduced, puma_q):
    q = puma_q[:6]
    result = _sized(reduced, q, {"a_iso": 3.0}, "min_mass")
    margin = _independent_margin(reduced, result, q, RequirementLevels(a=3.0))
    assert np.all(margin >= -VERIFY_TOLERANCE), margin
    assert np.min(margin) <= BINDING, margin


def test_the_panda_nlp_with_speed_is_verified_and_keeps_the_motor_speeds(panda):
    """The analysis re-verifies the design with its velocity terms, and the joint speeds of the
    dynamically consistent inverse (from pinocchio's mass matrix) stay within each motor's
    limit at the sized gear ratios."""
    q = np.radians(PANDA_Q_DEG)
    e = 0.5
    result = _sized(panda, q, {"a_iso": 10.0, "b_iso": 30.0, "e_max": e})
    limit = np.array([joint.actuator.motor_speed_max for joint in panda.joints])
    slack = []
    for mass, _, jt in _pinocchio_terms(panda, result, q):
        inverse = np.linalg.solve(mass, jt.T)
        jbar = inverse @ np.linalg.inv(jt @ inverse)
        speed = e * np.linalg.norm(jbar, axis=1) * np.abs(result.gear_ratio)
        slack.append(1.0 - speed / limit)
    assert np.min(slack) >= -1e-6, slack
    # a face or a motor speed binds: the design is no larger than it needs to be
    assert min(np.min(result.verification.margin), np.min(slack)) <= BINDING


def test_a_force_on_the_panda_nlp_is_a_one_line_error_naming_the_key(panda):
    from isodesign.errors import ConfigError

    spec = SizingSpec.model_validate(
        {"method": "nlp", "requirements": {"a_iso": 1.0, "f_iso": 10.0}}
    )
    with pytest.raises(ConfigError, match="use method: convex") as raised:
        size_design(spec, panda, np.radians(PANDA_Q_DEG[:1]))
    assert raised.value.key == "sizing.requirements"
    assert "\n" not in str(raised.value)


def test_the_panda_nlp_sizes_the_ready_pose_whose_faces_half_vanish(panda):
    """At q2 = 0 the axes of joints 1 and 3 align: 10 of the 21 faces couple no actuator and
    others only by rounding; the NLP leaves them out as the analysis does, and the design is
    re-verified."""
    q = np.radians(np.array([[0.0, 0.0, 0.0, -90.0, 0.0, 90.0, 45.0]]))
    result = _sized(panda, q, {"a_iso": 10.0, "b_iso": 30.0})
    assert np.min(result.verification.margin) <= BINDING
