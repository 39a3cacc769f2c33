"""Any task on any arm: the zonotope's faces against independent computations.

References share nothing with :mod:`isodesign.analysis.faces` beyond the robot description:
pinocchio's mass matrix, Jacobian, gravity and ``nonLinearEffects``; an LP per sampled
direction (cvxpy + Clarabel: the largest ``t`` with ``B (tau - g) = t u`` inside the torque
bounds); and pycapacity's acceleration polytope (its hyperplane-shifting method).
"""

from __future__ import annotations

import cvxpy as cp
import numpy as np
import pinocchio as pin
import pytest
from robot_support import random_arm

from isodesign.analysis.faces import evaluate_faces, face_joints, faces_from_operational, task_faces
from isodesign.analysis.isotropy import isotropy, isotropy_from_normalised
from isodesign.analysis.normalise import normalise
from isodesign.description.robot import RobotDescription
from isodesign.description.task import Task, parse_task
from isodesign.dynamics.compiled import compiled_model, evaluate_operational
from isodesign.reference.pinocchio_model import build_pinocchio_model

pytestmark = pytest.mark.filterwarnings(
    "ignore:Importing from numpy.matlib:PendingDeprecationWarning"
)

SEED = 20261215
DIRECTIONS = 200
"""Sampled directions per configuration and quantity for the LP check."""
AGREEMENT = 1e-6
"""Relative agreement required with the LP and with pycapacity [-]."""
FULL = Task()
POSITION = parse_task("vx,vy,vz")
SCARA = parse_task("vx,vy,vz,wz")


@pytest.fixture(scope="module")
def arm7() -> RobotDescription:
    """A general 7-joint arm with asymmetric bounds, strong enough to hold itself."""
    return random_arm(
        SEED, dof=7, lower_ratio=0.7, upper_range=(150.0, 300.0), gravity=(0.0, 0.0, -9.81)
    )


@pytest.fixture(scope="module")
def panda() -> RobotDescription:
    from isodesign.description import load_robot

    return load_robot("panda")


@pytest.fixture(scope="module")
def scara() -> RobotDescription:
    """A SCARA-like general 4-joint arm whose third joint slides (forces in N)."""
    return random_arm(
        SEED + 2, dof=4, prismatic=(2,), upper_range=(150.0, 300.0), gravity=(0.0, 0.0, -9.81)
    )


@pytest.fixture(scope="module")
def arm6() -> RobotDescription:
    return random_arm(
        SEED + 1, dof=6, lower_ratio=0.8, upper_range=(150.0, 300.0), gravity=(0.0, 0.0, -9.81)
    )


def configurations(robot: RobotDescription, count: int, seed: int = SEED) -> np.ndarray:
    return np.random.default_rng(seed).uniform(-np.pi, np.pi, size=(count, robot.dof))


def pinocchio_terms(robot: RobotDescription, q: np.ndarray, task: Task):
    """(B, g, J_t, A) at one configuration, from pinocchio."""
    reference = build_pinocchio_model(robot)
    model, data = reference.model, reference.data
    mass = np.array(pin.crba(model, data, q))
    mass = np.triu(mass) + np.triu(mass, 1).T
    jacobian = reference.tool_jacobian(q)[list(task.rows)]
    gravity = np.array(pin.computeGeneralizedGravity(model, data, q))
    return jacobian @ np.linalg.inv(mass), gravity, jacobian, mass


def task_shift(robot: RobotDescription, config: np.ndarray, task: Task, theta: np.ndarray):
    """``c(theta) = Jdot_t qd - B b(q, qd)`` at ``qd = Jbar theta``, from pinocchio."""
    reference = build_pinocchio_model(robot)
    model, data, frame = reference.model, reference.data, reference.tool_frame_id
    b, gravity, jacobian, mass = pinocchio_terms(robot, config, task)
    qd = np.linalg.solve(mass, jacobian.T) @ np.linalg.inv(b @ jacobian.T) @ theta
    pin.forwardKinematics(model, data, config, qd, np.zeros(model.nv))
    classical = pin.getFrameClassicalAcceleration(
        model, data, frame, pin.LOCAL_WORLD_ALIGNED
    ).vector[list(task.rows)]
    velocity_torque = np.array(pin.nonLinearEffects(model, data, config, qd)) - gravity
    return classical - b @ velocity_torque


class DirectionLP:
    """``max t`` with ``B (tau - g) = t u``, ``lower <= tau <= upper`` (DPP, re-solved)."""

    def __init__(self, b, gravity, lower, upper):
        m, n = b.shape
        self.direction = cp.Parameter(m)
        self.t = cp.Variable()
        tau = cp.Variable(n)
        constraints = [b @ (tau - gravity) == self.t * self.direction, tau >= lower, tau <= upper]
        self.problem = cp.Problem(cp.Maximize(self.t), constraints)

    def reach(self, direction: np.ndarray) -> float:
        self.direction.value = direction
        self.problem.solve(solver=cp.CLARABEL, tol_gap_abs=1e-12, tol_gap_rel=1e-12, tol_feas=1e-12)
        assert self.problem.status == cp.OPTIMAL
        return float(self.t.value)


def sphere(count: int, dimension: int, seed: int) -> np.ndarray:
    points = np.random.default_rng(seed).normal(size=(count, dimension))
    return points / np.linalg.norm(points, axis=1, keepdims=True)


def embed(rows: tuple[int, ...], dimension: int, vectors: np.ndarray) -> np.ndarray:
    """Directions of a part (linear or angular rows of the task) in the task's space."""
    full = np.zeros((vectors.shape[0], dimension))
    full[:, list(rows)] = vectors
    return full


def limiting_direction(norm, k: int, part: str, face: int) -> np.ndarray:
    """Where the ball of a part touches the limiting face ``face`` (from 1) of configuration k."""
    normal = (norm.linear if part == "a" else norm.angular)[k, face - 1]
    sign = 1.0 if norm.slack_upper[k, face - 1] <= norm.slack_lower[k, face - 1] else -1.0
    return sign * normal / np.linalg.norm(normal)


@pytest.mark.parametrize(
    ("robot_name", "task", "facets"),
    [
        ("panda", FULL, 42),
        ("arm7", FULL, 42),
        ("arm7", POSITION, 42),
        ("arm6", POSITION, 30),
        ("scara", SCARA, 8),
    ],
)
def test_isotropic_accelerations_agree_with_an_lp_per_direction(
    robot_name: str, task: Task, facets: int, request: pytest.FixtureRequest
) -> None:
    robot = request.getfixturevalue(robot_name)
    q = configurations(robot, 3)
    faces = evaluate_faces(robot, q, task)
    assert 2 * faces.face_count == facets
    norm = normalise(faces, robot.torque_lower, robot.torque_upper)
    iso = isotropy_from_normalised(norm)
    assert np.all(iso.status == "ok")
    for k, config in enumerate(q):
        b, gravity, _, _ = pinocchio_terms(robot, config, task)
        lp = DirectionLP(b, gravity, robot.torque_lower, robot.torque_upper)
        parts = [("a", task.linear_rows, iso.a_iso, iso.a_limit_joint)]
        if task.angular_rows:
            parts.append(("b", task.angular_rows, iso.b_iso, iso.b_limit_joint))
        for part, rows, value, face in parts:
            reach = [
                lp.reach(u) for u in embed(rows, task.dimension, sphere(DIRECTIONS, len(rows), k))
            ]
            assert min(reach) >= value[k] * (1.0 - 1e-9), (part, k)
            touch = limiting_direction(norm, k, part, int(face[k]))
            at_face = lp.reach(embed(rows, task.dimension, touch[None, :])[0])
            assert at_face == pytest.approx(value[k], rel=AGREEMENT), (part, k)


@pytest.mark.parametrize(
    ("robot_name", "task"),
    [("panda", FULL), ("panda", POSITION), ("arm7", FULL), ("arm6", POSITION), ("scara", SCARA)],
)
def test_isotropic_accelerations_agree_with_pycapacity(
    robot_name: str, task: Task, request: pytest.FixtureRequest
) -> None:
    from pycapacity.algorithms import hyper_plane_shift_method

    robot = request.getfixturevalue(robot_name)
    q = configurations(robot, 5, SEED + 7)
    iso = isotropy(evaluate_faces(robot, q, task), robot.torque_lower, robot.torque_upper)
    for k, config in enumerate(q):
        b, gravity, _, _ = pinocchio_terms(robot, config, task)
        # what pycapacity's acceleration_polytope computes, without its vertex enumeration
        # (qhull, which can fail on a 6-D zonotope and is not needed for the faces)
        normals, offsets = hyper_plane_shift_method(
            b, robot.torque_lower - gravity, robot.torque_upper - gravity
        )
        # it merges faces that coincide, so it may list fewer
        assert normals.shape[0] <= 2 * len(face_joints(robot.dof, task.dimension))
        for rows, value in ((task.linear_rows, iso.a_iso), (task.angular_rows, iso.b_iso)):
            if not rows:
                assert np.isnan(value[k])
                continue
            # the largest ball about 0 in the slice of the other part = 0
            reach = np.linalg.norm(normals[:, list(rows)], axis=1)
            used = reach > 1e-12 * reach.max()
            ball = np.min(np.ravel(offsets)[used] / reach[used])
            assert value[k] == pytest.approx(ball, rel=AGREEMENT)


def test_faces_saturate_the_actuators_outside_their_subset(arm7: RobotDescription) -> None:
    faces = evaluate_faces(arm7, configurations(arm7, 4), FULL)
    assert faces.joints[:3] == ((1, 2), (1, 3), (1, 4)) and len(faces.joints) == 21
    for f, joints in enumerate(faces.joints):
        outside = np.ones(arm7.dof, bool)
        outside[[j - 1 for j in joints]] = False
        assert np.allclose(faces.coupling[:, f, outside], 0.0, atol=1e-12)
        assert np.all(np.max(np.abs(faces.coupling[:, f]), axis=1) == pytest.approx(1.0))
    iso = isotropy(faces, arm7.torque_lower, arm7.torque_upper)
    assert all("+" in label for label in iso.labels(iso.a_limit_joint))


def test_the_zonotope_of_a_non_redundant_arm_is_the_paper_form(arm6: RobotDescription) -> None:
    q = configurations(arm6, 50)
    fast = isotropy(evaluate_operational(arm6, q), arm6.torque_lower, arm6.torque_upper)
    general = isotropy(
        task_faces(compiled_model(arm6).evaluate(q), FULL), arm6.torque_lower, arm6.torque_upper
    )
    well = evaluate_operational(arm6, q).jacobian_conditioning > 1e-3
    for name in ("a_iso", "b_iso", "e_max", "kappa_Ev", "kappa_Ew"):
        assert np.allclose(getattr(general, name)[well], getattr(fast, name)[well], rtol=1e-9)
    for name in ("a_limit_joint", "b_limit_joint", "e_limit_joint"):
        assert np.array_equal(getattr(general, name)[well], getattr(fast, name)[well])
    assert general.labels(general.a_limit_joint[:3]) == [str(j) for j in fast.a_limit_joint[:3]]


@pytest.mark.parametrize(
    ("robot_name", "task"), [("arm7", FULL), ("arm7", POSITION), ("scara", SCARA)]
)
def test_velocity_forms_are_the_task_acceleration_lost_to_speed(
    robot_name: str, task: Task, request: pytest.FixtureRequest
) -> None:
    """``theta^T M theta = -h . (Jdot_t qd - B b)`` at ``qd = Jbar theta``, from pinocchio."""
    arm7 = request.getfixturevalue(robot_name)
    q = configurations(arm7, 3)
    faces = evaluate_faces(arm7, q, task)
    rng = np.random.default_rng(SEED)
    for k, config in enumerate(q):
        normal = np.zeros((faces.face_count, task.dimension))
        normal[:, list(task.linear_rows)] = faces.linear[k]
        normal[:, list(task.angular_rows)] = faces.angular[k]
        for theta in rng.normal(size=(3, task.dimension)):
            expected = -normal @ task_shift(arm7, config, task, theta)
            got = np.einsum("i,fij,j->f", theta, faces.velocity_forms[k], theta)
            assert np.allclose(got, expected, rtol=1e-8, atol=1e-9 * np.abs(expected).max())


def test_a_task_without_angular_part_has_no_b_and_no_curve(arm6: RobotDescription) -> None:
    from isodesign.analysis.ab_curve import ab_curve

    q = configurations(arm6, 4)
    norm = normalise(evaluate_faces(arm6, q, POSITION), arm6.torque_lower, arm6.torque_upper)
    iso = isotropy_from_normalised(norm)
    assert np.all(np.isnan(iso.b_iso)) and np.all(iso.b_limit_joint == 0)
    assert np.all(np.isnan(iso.kappa_Ew)) and np.all(np.isfinite(iso.kappa_Ev))
    assert np.all(np.isfinite(iso.a_iso)) and np.all(np.isfinite(iso.e_max))
    assert ab_curve(norm, 0).vertices == ()


def test_a_rank_deficient_task_jacobian_is_singular(arm7: RobotDescription) -> None:
    js = compiled_model(arm7).evaluate(configurations(arm7, 2))
    jacobian = js.jacobian.copy()
    jacobian[0, 1] = 2.0 * jacobian[0, 0]  # two task rows parallel
    from dataclasses import replace

    faces = task_faces(replace(js, jacobian=jacobian), FULL)
    assert faces.singular.tolist() == [True, False]
    iso = isotropy(faces, arm7.torque_lower, arm7.torque_upper)
    assert iso.status.tolist() == ["singular", "ok"] and np.isnan(iso.a_iso[0])


def test_a_non_redundant_arm_keeps_its_fast_path(arm6: RobotDescription) -> None:
    q = configurations(arm6, 3)
    faces = evaluate_faces(arm6, q)
    assert faces.coupling is None and faces.joints == tuple((i,) for i in range(1, 7))
    reference = faces_from_operational(evaluate_operational(arm6, q))
    assert np.array_equal(faces.linear, reference.linear)


def test_analyse_json_of_a_position_task_on_the_panda(capsys: pytest.CaptureFixture[str]) -> None:
    import json

    from isodesign.cli.app import main

    q = "--q=0,-0.785,0,-2.356,0,1.571,0.785"
    assert main(["analyse", "panda", q, "--task", "vx,vy,vz", "--json"]) == 0
    result = json.loads(capsys.readouterr().out)
    assert result["task"] == "vx,vy,vz" and result["status"] == "ok"
    assert result["b_iso"] is None and result["b_limit_joint"] is None
    assert result["kappa_Ew"] is None and result["ab_curve"] == []
    assert result["a_iso"] > 0 and result["a_limit_joint"].count("+") == 4  # n - m + 1 = 5 joints
    assert main(["analyse", "panda", q, "--json"]) == 0
    full = json.loads(capsys.readouterr().out)
    assert full["a_limit_joint"].count("+") == 1 and len(full["ab_curve"]) >= 2


def _holds_still(b, gravity, lower, upper, shift) -> bool:
    """Whether some torque within the bounds gives zero task acceleration against ``shift``."""
    tau = cp.Variable(b.shape[1])
    problem = cp.Problem(
        cp.Minimize(0), [b @ (tau - gravity) == -shift, tau >= lower, tau <= upper]
    )
    problem.solve(solver=cp.CLARABEL)
    return problem.status == cp.OPTIMAL


@pytest.mark.parametrize("task", [FULL, POSITION])
def test_e_max_is_the_speed_at_which_the_arm_can_no_longer_hold_still(
    arm7: RobotDescription, task: Task
) -> None:
    """Below e_max every sampled task velocity leaves zero acceleration reachable (an LP on
    pinocchio's dynamics at ``qd = Jbar theta``); just above it, the limiting face's worst
    velocity does not."""
    q = configurations(arm7, 2, SEED + 3)
    norm = normalise(evaluate_faces(arm7, q, task), arm7.torque_lower, arm7.torque_upper)
    iso = isotropy_from_normalised(norm)
    for k, config in enumerate(q):
        b, gravity, _, _ = pinocchio_terms(arm7, config, task)

        def shift(theta: np.ndarray, config: np.ndarray = config) -> np.ndarray:
            return task_shift(arm7, config, task, theta)

        e_max, face = iso.e_max[k], int(iso.e_limit_joint[k]) - 1
        bounds = (arm7.torque_lower, arm7.torque_upper)
        for theta in sphere(40, task.dimension, k) * e_max * (1 - 1e-6):
            assert _holds_still(b, gravity, *bounds, shift(theta))
        form = norm.velocity_forms[k, face]
        values, vectors = np.linalg.eigh(form)
        upper = norm.slack_upper[k, face] / max(values[-1], 1e-300)
        lower = norm.slack_lower[k, face] / max(-values[0], 1e-300)
        worst = vectors[:, -1] if upper <= lower else vectors[:, 0]
        assert np.sqrt(min(upper, lower)) == pytest.approx(e_max, rel=1e-9)
        assert not _holds_still(b, gravity, *bounds, shift(worst * e_max * (1 + 1e-4)))
        assert _holds_still(b, gravity, *bounds, shift(worst * e_max * (1 - 1e-4)))
