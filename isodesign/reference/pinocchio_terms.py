"""Operational-space terms from pinocchio, one configuration at a time (the independent reference).

This is deliberately the straightforward path of docs/method.md (*Evaluating it fast*): ``crba``, the frame Jacobian,
``computeGeneralizedGravity`` and, for the velocity forms, 21 gravity-free ``rnea`` calls that
polarise the quadratic form

.. math::

    f_i(\\vartheta) = \\mathrm{rnea}(q,\\ \\dot q = J^{-1}\\vartheta,\\
    \\ddot q = -J^{-1} \\dot J \\dot q)_i = \\vartheta^T \\hat M_i \\vartheta,

i.e. the velocity torque ``b - A J^-1 Jdot qd`` at zero operational acceleration. It shares
no code with the CasADi model, so agreement between the two is a real check; it is also the
baseline of the speed benchmark.
"""

from __future__ import annotations

from itertools import combinations

import numpy as np
import pinocchio as pin

from isodesign.analysis.faces import non_redundant
from isodesign.description.robot import RobotDescription
from isodesign.dynamics.terms import SINGULARITY_TOLERANCE, FloatArray, OperationalTerms
from isodesign.errors import ConfigError
from isodesign.reference.pinocchio_model import PinocchioReference, build_pinocchio_model


def _velocity_torque(
    reference: PinocchioReference, q: FloatArray, jacobian_inverse: FloatArray, theta: FloatArray
) -> FloatArray:
    """Gravity-free torque at operational velocity ``theta`` and zero operational acceleration [N*m]."""
    model, data = reference.model, reference.data
    qd = jacobian_inverse @ theta
    pin.forwardKinematics(model, data, q, qd, np.zeros(model.nv))
    jdot_qd = pin.getFrameClassicalAcceleration(
        model, data, reference.tool_frame_id, pin.LOCAL_WORLD_ALIGNED
    ).vector
    qdd = -jacobian_inverse @ jdot_qd
    return np.array(pin.rnea(model, data, q, qd, qdd))


def _velocity_forms(
    reference: PinocchioReference, q: FloatArray, jacobian_inverse: FloatArray
) -> FloatArray:
    """(n, 6, 6) symmetric ``Mhat_i`` by polarisation over unit vectors and their pairwise sums."""
    n = q.shape[0]
    unit = np.eye(6)
    diagonal = np.array(
        [_velocity_torque(reference, q, jacobian_inverse, unit[k]) for k in range(6)]
    )
    forms = np.zeros((n, 6, 6))
    for k in range(6):
        forms[:, k, k] = diagonal[k]
    for j, k in combinations(range(6), 2):
        both = _velocity_torque(reference, q, jacobian_inverse, unit[j] + unit[k])
        off = 0.5 * (both - diagonal[j] - diagonal[k])
        forms[:, j, k] = off
        forms[:, k, j] = off
    return forms


def operational_terms_pinocchio(
    robot: RobotDescription,
    q: FloatArray,
    *,
    tolerance: float = SINGULARITY_TOLERANCE,
) -> OperationalTerms:
    """The operational terms of ``robot`` at each row of ``q``, computed with pinocchio.

    Args:
        robot: The arm (tool point, gravity, payload and reflected rotor inertia included).
        q: (N, n) or (n,) configurations [rad].
        tolerance: Configurations with ``sigma_min(J)/sigma_max(J)`` below this are flagged
            singular; their ``reflected``, ``gravity`` and ``velocity_forms`` are NaN.

    Returns:
        The batched :class:`OperationalTerms` (about 350 us per configuration).

    Raises:
        ConfigError: ``q`` does not have ``robot.dof`` columns or the arm is not 6-joint.
    """
    configurations = np.atleast_2d(np.asarray(q, dtype=float))
    n = robot.dof
    if not non_redundant(robot):
        raise ConfigError(
            f"the pinocchio reference needs a non-redundant 6-joint arm with the full task; "
            f"{robot.name!r} has {n} joints and task {robot.task}",
            key="task",
        )
    if configurations.ndim != 2 or configurations.shape[1] != n:
        raise ConfigError(f"q has shape {np.shape(q)} but the robot has {n} joints", key="q")
    count = configurations.shape[0]
    reference = build_pinocchio_model(robot)
    gravity_free = pin.Model(reference.model)
    gravity_free.gravity.linear = np.zeros(3)
    velocity_reference = PinocchioReference(
        gravity_free, gravity_free.createData(), reference.tool_frame_id
    )
    model, data = reference.model, reference.data

    reflected = np.full((count, n, 6), np.nan)
    gravity = np.full((count, n), np.nan)
    velocity_forms = np.full((count, n, 6, 6), np.nan)
    conditioning = np.zeros(count)
    for index, config in enumerate(configurations):
        mass_matrix = np.array(pin.crba(model, data, config))
        mass_matrix = 0.5 * (mass_matrix + mass_matrix.T)
        jacobian = reference.tool_jacobian(config)
        singular_values = np.linalg.svd(jacobian, compute_uv=False)
        conditioning[index] = singular_values[-1] / singular_values[0]
        if conditioning[index] < tolerance:
            continue
        reflected[index] = np.linalg.solve(jacobian.T, mass_matrix).T
        gravity[index] = pin.computeGeneralizedGravity(model, data, config)
        inverse = np.asarray(np.linalg.inv(jacobian), dtype=float)
        velocity_forms[index] = _velocity_forms(velocity_reference, config, inverse)
    singular = conditioning < tolerance
    return OperationalTerms(
        q=configurations.copy(),
        reflected=reflected,
        gravity=gravity,
        velocity_forms=velocity_forms,
        jacobian_conditioning=conditioning,
        singular=singular,
    )
