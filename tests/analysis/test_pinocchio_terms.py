"""The pinocchio reference terms against other pinocchio algorithms (Coriolis matrix, dJ/dt)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from analysis_support import WELL_CONDITIONED, WRIST_SINGULAR

from isodesign.errors import ConfigError
from isodesign.reference.pinocchio_model import build_pinocchio_model
from isodesign.reference.pinocchio_terms import operational_terms_pinocchio

TERMS_TOLERANCE = 1e-9
"""Relative agreement of torques computed by different pinocchio algorithms [-]."""


def _configurations(seed: int, count: int) -> np.ndarray:
    return np.random.default_rng(seed).uniform(-np.pi, np.pi, (count, 6))


@pytest.mark.parametrize("robot_name", ["puma", "arm"])
def test_terms_reproduce_the_joint_space_dynamics(robot_name, request):
    robot = request.getfixturevalue(robot_name)
    q = _configurations(1, 4)
    op = operational_terms_pinocchio(robot, q)
    reference = build_pinocchio_model(robot)
    model, data, frame = reference.model, reference.data, reference.tool_frame_id
    rng = np.random.default_rng(2)
    for k, config in enumerate(q):
        theta, theta_dot = rng.normal(size=6), rng.normal(size=6)
        mass_matrix = pin.crba(model, data, config)
        mass_matrix = np.triu(mass_matrix) + np.triu(mass_matrix, 1).T
        jacobian = pin.computeFrameJacobian(model, data, config, frame, pin.LOCAL_WORLD_ALIGNED)
        qd = np.linalg.solve(jacobian, theta)
        coriolis = pin.computeCoriolisMatrix(model, data, config, qd)
        pin.computeJointJacobiansTimeVariation(model, data, config, qd)
        jacobian_rate = pin.getFrameJacobianTimeVariation(
            model, data, frame, pin.LOCAL_WORLD_ALIGNED
        )
        # in LOCAL_WORLD_ALIGNED, dJ/dt qd is the classical acceleration of the tool point
        jdot_qd = jacobian_rate @ qd
        qdd = np.linalg.solve(jacobian, theta_dot - jdot_qd)
        expected = (
            mass_matrix @ qdd + coriolis @ qd + pin.computeGeneralizedGravity(model, data, config)
        )
        velocity_torque = np.einsum("j,ijk,k->i", theta, op.velocity_forms[k], theta)
        got = op.reflected[k] @ theta_dot + velocity_torque + op.gravity[k]
        assert np.allclose(
            got, expected, rtol=TERMS_TOLERANCE, atol=TERMS_TOLERANCE * np.abs(expected).max()
        )


def test_velocity_forms_are_symmetric(arm):
    op = operational_terms_pinocchio(arm, _configurations(3, 3))
    assert np.array_equal(op.velocity_forms, np.swapaxes(op.velocity_forms, 2, 3))


def test_wrist_singularity_is_flagged_with_nan_terms(puma):
    op = operational_terms_pinocchio(puma, np.array([WRIST_SINGULAR, WELL_CONDITIONED]))
    assert op.singular.tolist() == [True, False]
    assert np.isnan(op.reflected[0]).all() and np.isnan(op.velocity_forms[0]).all()
    assert np.isfinite(op.reflected[1]).all() and np.isfinite(op.velocity_forms[1]).all()
    assert op.jacobian_conditioning[1] > 1e-3


def test_single_configuration_is_a_batch_of_one(puma):
    op = operational_terms_pinocchio(puma, WELL_CONDITIONED)
    assert op.count == 1 and op.reflected.shape == (1, 6, 6)


def test_wrong_number_of_joint_values_is_rejected(puma):
    with pytest.raises(ConfigError, match="robot has 6 joints"):
        operational_terms_pinocchio(puma, np.zeros((2, 5)))
