"""Batched numeric results of the dynamics model: the contract between layers.

Arrays carry a leading batch axis of N configurations. Nothing here is normalised by torque
bounds: normalisation (which changes with every design variant) is done by the analysis.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from isodesign.arrays import BoolArray, FloatArray


class ConfigurationBatch:
    """Shape helpers of every batched result that carries its (N, n) configurations ``q``."""

    q: FloatArray

    @property
    def count(self) -> int:
        """N, the number of configurations."""
        return int(self.q.shape[0])

    @property
    def dof(self) -> int:
        """n, the number of joints."""
        return int(self.q.shape[1])


@dataclass(frozen=True, eq=False)
class JointSpaceTerms:
    """Joint-space terms at N configurations of an n-joint arm.

    Attributes:
        q: (N, n) configurations [rad].
        mass_matrix: (N, n, n) ``A(q)`` including reflected rotor inertia [kg*m^2].
        jacobian: (N, 6, n) operational-point Jacobian, rows ``[v; w]`` in the base frame.
        gravity: (N, n) gravity torque ``g(q)`` [N*m].
        christoffel: (N, n, n, n) ``Gamma[i, j, k]`` with ``b_i = qd^T Gamma_i qd``.
        jacobian_hessian: (N, 6, n, n) ``H[l, j, k] = dJ_lj/dq_k``, so ``(Jdot qd)_l = qd^T H_l qd``.
    """

    q: FloatArray
    mass_matrix: FloatArray
    jacobian: FloatArray
    gravity: FloatArray
    christoffel: FloatArray
    jacobian_hessian: FloatArray


@dataclass(frozen=True, eq=False)
class OperationalTerms(ConfigurationBatch):
    """Un-normalised operational-space terms of docs/method.md at N configurations.

    With ``R = A J^-1``: ``tau = R @ [vdot; wdot] + theta^T Mhat_i theta + g`` for
    ``theta = [v; w] = J qd``.

    Attributes:
        q: (N, n) configurations [rad].
        reflected: (N, n, 6) ``R = A J^-1``; columns 0:3 act on vdot, 3:6 on wdot.
        gravity: (N, n) gravity torque [N*m].
        velocity_forms: (N, n, 6, 6) symmetric ``Mhat_i`` (before division by the bounds).
        jacobian_conditioning: (N,) ``sigma_min(J) / sigma_max(J)`` (NaN where only the
            singularity test was asked for and a cheap bound settled it).
        singular: (N,) True where the conditioning is below the singularity tolerance;
            the other arrays hold NaN there.
    """

    q: FloatArray
    reflected: FloatArray
    gravity: FloatArray
    velocity_forms: FloatArray
    jacobian_conditioning: FloatArray
    singular: BoolArray

    def take(self, index: NDArray[np.intp] | slice) -> OperationalTerms:
        """The subset of configurations selected by ``index``."""
        return OperationalTerms(
            q=self.q[index],
            reflected=self.reflected[index],
            gravity=self.gravity[index],
            velocity_forms=self.velocity_forms[index],
            jacobian_conditioning=self.jacobian_conditioning[index],
            singular=self.singular[index],
        )


SINGULARITY_TOLERANCE = 1e-9
"""Configurations with ``sigma_min(J)/sigma_max(J)`` below this are reported as singular."""
