"""Operational terms as exact affine functions of the inertial design parameters.

At a fixed configuration the mass matrix, gravity and Christoffel symbols are linear in the
inertial parameters, and the Jacobian and its Hessian do not depend on them; hence
``R = A J^-1``, ``g`` and ``Mhat_i = J^-T [Gamma_i - sum_l R_il sym(H_l)] J^-1`` are *affine* in

.. math::

    \\pi = [d_1 \\dots d_n,\\ c_1 \\dots c_{n-1}],

the reflected rotor inertias ``d_i = G_i^2 J_m,i`` [kg*m^2] and the carried masses ``c_i`` [kg]
(motor i+1 on link i, at joint i+1's origin). The basis is read off ``2n`` evaluations of the
model with unit steps: exact up to rounding, so derivatives built on it are exact, and one
model evaluation per configuration serves every NLP iteration. ``J^-1`` (from
:func:`isodesign.dynamics.operational.task_inverse`) gives the joint speeds for the speed limits.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from isodesign.analysis.faces import velocity_weights
from isodesign.arrays import FloatArray
from isodesign.description.robot import RobotDescription
from isodesign.dynamics.compiled import compiled_model, evaluate_operational
from isodesign.dynamics.operational import task_inverse
from isodesign.dynamics.parameters import DesignParameters, nominal_parameters
from isodesign.dynamics.terms import OperationalTerms


@dataclass(frozen=True, eq=False)
class AffineTerms:
    """Operational terms at N configurations, affine in ``pi`` (see the module docstring).

    Attributes:
        base: The terms at the robot's own ``pi0`` (``d = G^2 J_m``, no carried mass).
        nominal: (P,) ``pi0``.
        reflected: (P, N, n, 6) ``dR/dpi``.
        gravity: (P, N, n) ``dg/dpi``.
        velocity_forms: (P, N, n, 6, 6) ``dMhat/dpi``.
        jacobian_inverse: (N, n, 6) ``J^-1`` (NaN at singular configurations).
    """

    base: OperationalTerms
    nominal: FloatArray
    reflected: FloatArray
    gravity: FloatArray
    velocity_forms: FloatArray
    jacobian_inverse: FloatArray

    @property
    def size(self) -> int:
        return int(self.nominal.size)

    def joint_speeds(self, e: float, weights: FloatArray | None) -> FloatArray:
        """(n,) the largest joint speed [rad/s] over the regular configurations at operational
        speed ``e``: ``e max_k |row i of J^-1 W^-1/2|``."""
        rows = self.jacobian_inverse[~self.base.singular] / np.sqrt(velocity_weights(weights))
        return e * np.max(np.linalg.norm(rows, axis=-1), axis=0, initial=0.0)

    def fastest_rows(self, weights: FloatArray | None) -> np.ndarray:
        """(n,) per joint, the row of the regular configuration where :meth:`joint_speeds`
        peaks (-1 when every configuration is singular)."""
        rows = self.jacobian_inverse / np.sqrt(velocity_weights(weights))
        speed = np.where(self.base.singular[:, None], -np.inf, np.linalg.norm(rows, axis=-1))
        if not np.any(~self.base.singular):
            return np.full(self.base.dof, -1)
        return np.argmax(speed, axis=0)

    def at(self, pi: FloatArray) -> OperationalTerms:
        """The operational terms at ``pi``."""
        delta = np.asarray(pi, dtype=float) - self.nominal
        b = self.base
        return OperationalTerms(
            q=b.q,
            reflected=b.reflected + np.tensordot(delta, self.reflected, axes=1),
            gravity=b.gravity + np.tensordot(delta, self.gravity, axes=1),
            velocity_forms=b.velocity_forms + np.tensordot(delta, self.velocity_forms, axes=1),
            jacobian_conditioning=b.jacobian_conditioning,
            singular=b.singular,
        )


def nominal_pi(robot: RobotDescription) -> FloatArray:
    """``pi0``: the robot's reflected inertias and zero carried masses."""
    return np.concatenate([robot.gear_ratios**2 * robot.rotor_inertias, np.zeros(robot.dof - 1)])


def _evaluator(robot: RobotDescription, q: FloatArray):
    """``f(rotor_inertia, carried_mass) -> OperationalTerms``: the compiled path with the
    design parameters ``p`` set."""
    layout = DesignParameters(robot.dof)
    p0 = nominal_parameters(robot)

    def evaluate(rotor: FloatArray, carried: FloatArray) -> OperationalTerms:
        p = p0.copy()
        p[layout.rotor_inertia] = rotor
        p[layout.carried_mass] = carried
        return evaluate_operational(robot, q, p)

    return evaluate


def affine_terms(robot: RobotDescription, q: FloatArray) -> AffineTerms:
    """The affine basis of the operational terms of ``robot`` at ``q`` (``2n`` evaluations),
    for a non-redundant arm (a redundant one's faces are not affine in the drive parameters:
    ``A^-1`` enters them; the methods built on this basis declare so in
    :mod:`isodesign.sizing.objectives`)."""
    n = robot.dof
    q = np.atleast_2d(np.asarray(q, dtype=float))
    evaluate = _evaluator(robot, q)
    rotor0, ratio2 = robot.rotor_inertias, robot.gear_ratios**2
    base = evaluate(rotor0, np.zeros(n))
    regular = ~base.singular
    jacobian = compiled_model(robot).evaluate(q[regular]).jacobian
    inverse = np.full((q.shape[0], n, jacobian.shape[1]), np.nan)
    inverse[regular] = task_inverse(jacobian).joint_velocity
    steps = []
    for i in range(n):
        rotor = rotor0.copy()
        rotor[i] += 1.0 / ratio2[i]
        steps.append(evaluate(rotor, np.zeros(n)))
    for i in range(n - 1):
        carried = np.zeros(n)
        carried[i] = 1.0
        steps.append(evaluate(rotor0, carried))
    return AffineTerms(
        base=base,
        nominal=nominal_pi(robot),
        reflected=np.stack([s.reflected - base.reflected for s in steps]),
        gravity=np.stack([s.gravity - base.gravity for s in steps]),
        velocity_forms=np.stack([s.velocity_forms - base.velocity_forms for s in steps]),
        jacobian_inverse=inverse,
    )
