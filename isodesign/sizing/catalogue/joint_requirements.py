"""One joint's requirement as an exact function of its own drive and the drives beyond it.

For a non-redundant arm, row i of ``R = A J^-1``, the gravity torque ``g_i`` and the velocity
form ``Qhat_i`` involve only joint i's reflected inertia ``D_i`` and the links i..n, hence the
masses ``c_i..c_{n-1}`` of the drives i+1..n that ride on them; all are *affine* in those
parameters (:mod:`isodesign.sizing.affine`). The requirement at a configuration,

.. math::

    \\max\\big(g + a|r_v| + b|r_w| + e^2 \\lambda^+(Q),\\; -g + a|r_v| + b|r_w| + e^2 \\lambda^-(Q)\\big)
    \\le \\tau,

is therefore a function of ``(D_i, c)`` that :class:`JointRows` evaluates exactly. Eigenvalues
are the costly part; Weyl's inequalities ``lambda_max(A + B) <= lambda_max(A) + lambda_max(B)``
(and the like for ``lambda_min``) bound them from eigenvalues at a reference mass vector, so
only configurations whose *bound* exceeds the part's torque need an exact eigenvalue. The
answer is exact either way; the bounds only decide where exact work is needed.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from isodesign.analysis.faces import weighted_forms
from isodesign.arrays import FloatArray
from isodesign.description.task import Task
from isodesign.dynamics.spectra import eigenvalue_range
from isodesign.sizing.affine import AffineTerms
from isodesign.sizing.coefficients import RequirementLevels


@dataclass(frozen=True, eq=False)
class JointRows:
    """Joint i's requirement coefficients at N configurations, affine in ``(D_i, c)``.

    ``c`` holds the carried masses of links i..n-1 (the drives i+1..n), L of them; values are
    "at zero": the terms with ``D_i = 0`` and no carried mass.

    Attributes:
        linear0, linear_d, linear_c: (N, 3), (N, 3), (N, L, 3) of ``r_v``.
        angular0, angular_d, angular_c: The same for ``r_w``.
        gravity0, gravity_c: (N,), (N, L) of ``g_i`` [N*m].
        form0, form_d, form_c: (N, 6, 6), (N, 6, 6), (N, L, 6, 6) of ``Qhat_i`` (weighted).
        levels: The requirements.
        wrench: (N,) torque of the asked force and moment, ``F |J_v[:, i]| + M |J_w[:, i]|``
            [N*m]: kinematics alone, the same for every drive (0 without a wrench).
    """

    linear0: FloatArray
    linear_d: FloatArray
    linear_c: FloatArray
    angular0: FloatArray
    angular_d: FloatArray
    angular_c: FloatArray
    gravity0: FloatArray
    gravity_c: FloatArray
    form0: FloatArray
    form_d: FloatArray
    form_c: FloatArray
    levels: RequirementLevels
    wrench: FloatArray | float = 0.0

    @property
    def carried(self) -> int:
        return self.gravity_c.shape[1]

    def static_terms(self, inertia: FloatArray, carried: FloatArray) -> tuple[FloatArray, ...]:
        """(P, N) ``g``-free acceleration torque ``a|r_v| + b|r_w|`` and (N,) gravity ``g`` for
        the reflected inertias ``inertia`` (P,) and carried masses ``carried`` (L,)."""
        lv = self.linear0 + self.linear_c.transpose(0, 2, 1) @ carried
        lw = self.angular0 + self.angular_c.transpose(0, 2, 1) @ carried
        d = inertia[:, None, None]
        acceleration = self.levels.a * np.linalg.norm(lv + d * self.linear_d, axis=-1)
        acceleration += self.levels.b * np.linalg.norm(lw + d * self.angular_d, axis=-1)
        acceleration = acceleration + self.wrench
        return acceleration, self.gravity0 + self.gravity_c @ carried

    def forms(self, inertia: FloatArray, carried: FloatArray, configs: np.ndarray) -> FloatArray:
        """(M, 6, 6) ``Qhat`` for pairs (``inertia[m]``, configuration ``configs[m]``)."""
        base = self.form0[configs] + inertia[:, None, None] * self.form_d[configs]
        if self.carried:
            base = base + np.einsum("l,mlij->mij", carried, self.form_c[configs])
        return base

    def all_forms(self, inertia: FloatArray, carried: FloatArray) -> FloatArray:
        """(P, N, 6, 6) ``Qhat`` for every inertia of ``inertia`` (P,) at every configuration."""
        base = self.form0
        if self.carried:
            base = base + np.einsum("l,nlij->nij", carried, self.form_c)
        return base[None] + inertia[:, None, None, None] * self.form_d[None]

    def required(self, inertia: FloatArray, carried: FloatArray) -> FloatArray:
        """(P, N) exact required symmetric torque [N*m] (every eigenvalue computed)."""
        acceleration, gravity = self.static_terms(inertia, carried)
        if self.levels.e == 0:
            return np.maximum(acceleration + gravity, acceleration - gravity)
        lowest, highest = eigenvalue_range(self.all_forms(inertia, carried))
        e2 = self.levels.e2
        return np.maximum(
            acceleration + gravity + e2 * np.maximum(highest, 0.0),
            acceleration - gravity + e2 * np.maximum(-lowest, 0.0),
        )


def joint_rows(
    affine: AffineTerms,
    levels: RequirementLevels,
    weights: FloatArray | None,
    wrench: FloatArray | float = 0.0,
) -> tuple[JointRows, ...]:
    """Every joint's :class:`JointRows` from the affine basis of the operational terms
    (``wrench``: (N, n) torque of the asked force and moment [N*m], or 0)."""
    base = affine.base
    n = base.dof
    forms = weighted_forms(base.velocity_forms, weights, Task())
    basis_forms = weighted_forms(affine.velocity_forms, weights, Task())
    rows = []
    for i in range(n):
        d0 = affine.nominal[i]
        carried = [n + link for link in range(i, n - 1)]  # the drives beyond joint i
        reflected = base.reflected[:, i] - d0 * affine.reflected[i, :, i]
        form = forms[:, i] - d0 * basis_forms[i, :, i]
        by_mass = affine.reflected[carried][:, :, i].transpose(1, 0, 2)  # (N, L, 6)
        rows.append(
            JointRows(
                linear0=reflected[:, :3],
                linear_d=affine.reflected[i, :, i, :3],
                linear_c=by_mass[..., :3],
                angular0=reflected[:, 3:],
                angular_d=affine.reflected[i, :, i, 3:],
                angular_c=by_mass[..., 3:],
                gravity0=base.gravity[:, i] - d0 * affine.gravity[i, :, i],
                gravity_c=affine.gravity[carried][:, :, i].T.reshape(base.gravity.shape[0], -1),
                form0=form,
                form_d=basis_forms[i, :, i],
                form_c=basis_forms[carried][:, :, i].transpose(1, 0, 2, 3),
                levels=levels,
                wrench=wrench
                if isinstance(wrench, float)
                else np.asarray(wrench, dtype=float)[:, i],
            )
        )
    return tuple(rows)
