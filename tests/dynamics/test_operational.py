"""Batched NumPy operational terms against per-configuration linear algebra and the dynamics."""

from __future__ import annotations

import numpy as np
import pytest
from robot_support import SEED

from isodesign.description.robot import RobotDescription
from isodesign.dynamics.layout import split_joint_space
from isodesign.dynamics.operational import operational_terms, task_inverse
from isodesign.dynamics.symbolic import build_symbolic_model
from isodesign.dynamics.terms import JointSpaceTerms
from isodesign.errors import ModelError

RELATIVE_TOLERANCE = 1e-9
COUNT = 60


def _close(actual: np.ndarray, expected: np.ndarray) -> None:
    scale = max(1.0, float(np.max(np.abs(expected))))
    np.testing.assert_allclose(
        actual, expected, rtol=RELATIVE_TOLERANCE, atol=RELATIVE_TOLERANCE * scale
    )


def _joint_space(robot: RobotDescription, q: np.ndarray) -> JointSpaceTerms:
    model = build_symbolic_model(robot)
    flat = np.array(model.joint_space(q.T, model.nominal)).T
    return split_joint_space(q, flat)


@pytest.fixture(scope="module")
def sample(payload_arm: RobotDescription) -> tuple[JointSpaceTerms, np.ndarray]:
    q = np.random.default_rng(SEED).uniform(-np.pi, np.pi, (COUNT, payload_arm.dof))
    return _joint_space(payload_arm, q), q


def test_matches_per_configuration_inverse(sample: tuple[JointSpaceTerms, np.ndarray]) -> None:
    js, _ = sample
    op = operational_terms(js)
    assert not op.singular.any()
    for k in range(COUNT):
        inverse = np.linalg.inv(js.jacobian[k])
        r = js.mass_matrix[k] @ inverse
        _close(op.reflected[k], r)
        _close(op.gravity[k], js.gravity[k])
        for i in range(js.q.shape[1]):
            inner = js.christoffel[k, i].copy()
            for row in range(6):
                h = js.jacobian_hessian[k, row]
                inner -= r[i, row] * 0.5 * (h + h.T)
            _close(op.velocity_forms[k, i], inverse.T @ inner @ inverse)
        sigma = np.linalg.svd(js.jacobian[k], compute_uv=False)
        _close(op.jacobian_conditioning[k], sigma[-1] / sigma[0])


def test_velocity_forms_give_the_velocity_torque(
    sample: tuple[JointSpaceTerms, np.ndarray], payload_arm: RobotDescription
) -> None:
    """theta^T Mhat_i theta == (b - A J^-1 Jdot qd)_i with qd = J^-1 theta."""
    js, q = sample
    model = build_symbolic_model(payload_arm)
    op = operational_terms(js)
    rng = np.random.default_rng(SEED + 1)
    for k in range(0, COUNT, 6):
        theta = rng.normal(size=6)
        qd = np.linalg.solve(js.jacobian[k], theta)
        b = np.array(model.velocity_torque(q[k], qd, model.nominal)).ravel()
        jdot = np.array(model.jdot_qdot(q[k], qd)).ravel()
        expected = b - op.reflected[k] @ jdot
        _close(np.einsum("a,iab,b->i", theta, op.velocity_forms[k], theta), expected)
        np.testing.assert_array_equal(
            op.velocity_forms[k], np.swapaxes(op.velocity_forms[k], -1, -2)
        )


def test_singular_configurations_are_flagged_with_nan(puma: RobotDescription) -> None:
    q = np.zeros((3, 6))
    q[1] = [0.3, -0.8, 1.2, 0.4, 0.7, 0.1]
    q[2] = [0.3, -0.8, 1.2, 0.4, 0.0, 0.1]  # q5 = 0: wrist axes 4 and 6 align
    op = operational_terms(_joint_space(puma, q))
    np.testing.assert_array_equal(op.singular, [True, False, True])
    for array in (op.reflected, op.gravity, op.velocity_forms):
        assert np.isnan(array[op.singular]).all()
        assert np.isfinite(array[~op.singular]).all()
    assert op.jacobian_conditioning[1] > 1e-3


def test_tolerance_decides_singularity(sample: tuple[JointSpaceTerms, np.ndarray]) -> None:
    js, _ = sample
    op = operational_terms(js, tolerance=1.0)
    assert op.singular.all()
    assert np.isnan(op.reflected).all()


def test_empty_batch(sample: tuple[JointSpaceTerms, np.ndarray]) -> None:
    js, _ = sample
    empty = JointSpaceTerms(
        *(
            np.asarray(a)[:0]
            for a in (
                js.q,
                js.mass_matrix,
                js.jacobian,
                js.gravity,
                js.christoffel,
                js.jacobian_hessian,
            )
        )
    )
    assert operational_terms(empty).count == 0


def test_rejects_a_non_square_jacobian(sample: tuple[JointSpaceTerms, np.ndarray]) -> None:
    js, _ = sample
    redundant = JointSpaceTerms(
        q=js.q[:, :5],
        mass_matrix=js.mass_matrix[:, :5, :5],
        jacobian=js.jacobian[:, :, :5],
        gravity=js.gravity[:, :5],
        christoffel=js.christoffel[:, :5, :5, :5],
        jacobian_hessian=js.jacobian_hessian[:, :, :5, :5],
    )
    with pytest.raises(ModelError, match="non-redundant"):
        operational_terms(redundant)


def test_task_inverse_maps_task_velocities_to_joint_velocities(
    sample: tuple[JointSpaceTerms, np.ndarray],
) -> None:
    js, _ = sample
    square = task_inverse(js.jacobian)
    assert square.mobility is None and square.inertia is None
    _close(js.jacobian @ square.joint_velocity, np.broadcast_to(np.eye(6), js.jacobian.shape))
    consistent = task_inverse(js.jacobian, js.mass_matrix)
    _close(consistent.joint_velocity, square.joint_velocity)
    # a position task of the same arm: J_t J# = I, and J# theta is the joint velocity of least
    # kinetic energy among those giving theta (its A-weighted residual is A-orthogonal)
    jt = js.jacobian[:, :3]
    position = task_inverse(jt, js.mass_matrix)
    _close(jt @ position.joint_velocity, np.broadcast_to(np.eye(3), (COUNT, 3, 3)))
    theta = np.random.default_rng(SEED).normal(size=(COUNT, 3, 1))
    qd = position.joint_velocity @ theta
    other = np.linalg.pinv(jt) @ theta  # another joint velocity giving theta
    energy = (np.swapaxes(qd, 1, 2) @ js.mass_matrix @ qd)[:, 0, 0]
    energy_other = (np.swapaxes(other, 1, 2) @ js.mass_matrix @ other)[:, 0, 0]
    assert np.all(energy <= energy_other * (1 + 1e-12))
    with pytest.raises(ModelError, match="square"):
        task_inverse(jt)
