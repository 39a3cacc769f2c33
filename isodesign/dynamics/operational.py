"""Batched NumPy operational-space terms from joint-space terms (docs/method.md, *Velocity terms*).

.. math::

    R = A J^{-1},\\qquad
    \\hat M_i = J^{-T}\\Big[\\Gamma_i - \\sum_l R_{il}\\,\\mathrm{sym}(H_l)\\Big] J^{-1},

so that ``theta^T Mhat_i theta = (b - A J^-1 Jdot qd)_i`` at ``qd = J^-1 theta``. No Python loop
runs over configurations.
"""

from __future__ import annotations

import numpy as np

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
        inverse = np.linalg.inv(jac)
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
