"""Batched NumPy operational-space terms from joint-space terms (docs/method.md, *Velocity terms*).

.. math::

    R = A J^{-1},\\qquad
    \\hat M_i = J^{-T}\\Big[\\Gamma_i - \\sum_l R_{il}\\,\\mathrm{sym}(H_l)\\Big] J^{-1},

so that ``theta^T Mhat_i theta = (b - A J^-1 Jdot qd)_i`` at ``qd = J^-1 theta``. No Python loop
runs over configurations. :func:`task_inverse` is the one NumPy inverse of the Jacobian: these
terms, the faces of a redundant arm and the sizing's joint speeds all take it from there.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from isodesign.arrays import FloatArray
from isodesign.dynamics.terms import SINGULARITY_TOLERANCE, JointSpaceTerms, OperationalTerms
from isodesign.errors import ModelError


def jacobian_conditioning(jacobian: np.ndarray) -> np.ndarray:
    """``sigma_min / sigma_max`` of each (6, n) Jacobian of an (N, 6, n) stack [-]."""
    if jacobian.shape[0] == 0:
        return np.zeros(0)
    sigma = np.linalg.svd(jacobian, compute_uv=False)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = sigma[:, -1] / sigma[:, 0]
    return np.where(np.isfinite(ratio), ratio, 0.0)


@dataclass(frozen=True, eq=False)
class TaskInverse:
    """The inverse of the (task) Jacobian at N configurations (see :func:`task_inverse`).

    Attributes:
        joint_velocity: (N, n, m) ``J#`` with ``qd = J# theta_t``: ``J^-1`` for a square
            Jacobian, the dynamically consistent inverse ``A^-1 J_t^T Lambda_t`` otherwise.
        mobility: (N, n, m) ``A^-1 J_t^T`` (its transpose maps joint torques to task
            accelerations); None when the mass matrix was not given.
        inertia: (N, m, m) ``Lambda_t = (J_t A^-1 J_t^T)^-1``, the task-space inertia; None
            when the mass matrix was not given.
    """

    joint_velocity: FloatArray
    mobility: FloatArray | None = None
    inertia: FloatArray | None = None


def task_inverse(jacobian: FloatArray, mass: FloatArray | None = None) -> TaskInverse:
    """The one NumPy inverse of a stack of (task) Jacobians (N, m, n), regular ones only.

    Without ``mass``, ``jacobian`` is square and the result is ``J^-1`` (LU with partial
    pivoting). Its compiled twin is the Gauss-Jordan inverse of the batch driver
    (``csrc/joint_space_driver.c``), which :func:`isodesign.dynamics.compiled.evaluate_operational`
    runs instead when a compiler is available. With the (N, n, n) mass matrices it is the
    dynamically consistent inverse and its pieces (:class:`TaskInverse`; ``J^-1`` again, up to
    rounding, when ``m = n``).

    Raises:
        ModelError: ``mass`` is None and the Jacobians are not square.
    """
    if mass is None:
        if jacobian.shape[-2] != jacobian.shape[-1]:
            raise ModelError(f"J^-1 needs a square Jacobian, not {jacobian.shape[-2:]}")
        return TaskInverse(np.asarray(np.linalg.inv(jacobian), dtype=float))
    mobility = np.asarray(np.linalg.solve(mass, np.swapaxes(jacobian, -1, -2)), dtype=float)
    inertia = np.linalg.inv(jacobian @ mobility)
    inertia = 0.5 * (inertia + np.swapaxes(inertia, -1, -2))
    return TaskInverse(mobility @ inertia, mobility, inertia)


def operational_terms(
    js: JointSpaceTerms, tolerance: float = SINGULARITY_TOLERANCE
) -> OperationalTerms:
    """The un-normalised operational terms at every configuration of ``js``.

    Args:
        js: Joint-space terms of a non-redundant arm (``J`` square, 6 x 6).
        tolerance: Configurations with ``sigma_min(J)/sigma_max(J)`` below this are singular;
            their ``reflected``, ``gravity`` and ``velocity_forms`` are NaN.

    Returns:
        The terms (no warnings are emitted for singular configurations).

    Raises:
        ModelError: The Jacobian is not square.
    """
    count, rows, n = js.jacobian.shape
    if rows != n:
        raise ModelError(
            f"operational terms need a non-redundant arm: {js.jacobian.shape=} is not (N, 6, 6)"
        )
    conditioning = jacobian_conditioning(js.jacobian)
    singular = ~(conditioning >= tolerance)
    regular = np.flatnonzero(~singular)

    reflected = np.full((count, n, rows), np.nan)
    forms = np.full((count, n, rows, rows), np.nan)
    gravity = np.full((count, n), np.nan)
    if regular.size:
        jac = js.jacobian[regular]
        a = js.mass_matrix[regular]
        inverse = task_inverse(jac).joint_velocity
        r = a @ inverse
        h = js.jacobian_hessian[regular]
        sym_h = 0.5 * (h + np.swapaxes(h, -1, -2))
        inner = js.christoffel[regular] - np.einsum("nil,nljk->nijk", r, sym_h, optimize=True)
        inverse_t = np.swapaxes(inverse, -1, -2)[:, None]
        m = inverse_t @ inner @ inverse[:, None]
        reflected[regular] = r
        forms[regular] = 0.5 * (m + np.swapaxes(m, -1, -2))
        gravity[regular] = js.gravity[regular]
    return OperationalTerms(
        q=js.q,
        reflected=reflected,
        gravity=gravity,
        velocity_forms=forms,
        jacobian_conditioning=conditioning,
        singular=singular,
    )
