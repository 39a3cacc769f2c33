"""One joint's torque along each duty cycle as an exact function of its own drive and the drives
beyond it.

Along a fixed trajectory (positions, speeds, accelerations and payload at every sample), joint
i's torque involves only the links i..n and what rides on them, and every term of the inverse
dynamics is linear in a point mass or in the reflected rotor inertia ``D_i = G_i^2 J_m,i``
(which adds ``D_i qdd_i`` to joint i alone), so at sample k

.. math::

    \\tau_{i,k} = \\tau^0_{i,k} + D_i \\ddot q_{i,k} + \\sum_l c_l T_{i,kl},

with ``c`` the carried masses of links i..n-1 (the drives i+1..n). The coefficients come from
``n`` evaluations of the compiled inverse dynamics (:func:`isodesign.duty.cycle_torques`) with
unit steps: exact up to rounding. Friction, a function of the trajectory alone, is in ``tau^0``.
The cycle's loads — peak ``|tau|``, RMS and cubic-mean torque — are those of
:mod:`isodesign.duty.statistics` (the same trapezoidal weights); their lower bounds over a box
of carried masses bound ``|tau_k|`` from below sample by sample, which the three statistics
are monotone in.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from isodesign.arrays import FloatArray
from isodesign.description.robot import RobotDescription
from isodesign.duty.statistics import cubic_mean_torque, weighted_rms
from isodesign.duty.torques import JointFriction, cycle_torques
from isodesign.duty.trajectory import Trajectory
from isodesign.dynamics.parameters import DesignParameters, nominal_parameters


@dataclass(frozen=True)
class CycleLoads:
    """The loads of P parts over one cycle, each (P,) [N*m]."""

    peak: FloatArray
    rms: FloatArray
    average: FloatArray


@dataclass(frozen=True, eq=False)
class CycleRows:
    """Joint i's torque along one cycle at N samples, affine in ``(D_i, c)``.

    Attributes:
        cycle: The cycle's name.
        torque0: (N,) the torque with ``D_i = 0`` and nothing carried, friction included [N*m].
        acceleration: (N,) ``qdd_i``, the coefficient of ``D_i`` [rad/s^2].
        torque_c: (N, L) the torque per kg carried on links i..n-1 [N*m/kg].
        speed: (N,) ``qd_i`` [rad/s].
        weights: (N,) the cycle's trapezoidal weights [s].
    """

    cycle: str
    torque0: FloatArray
    acceleration: FloatArray
    torque_c: FloatArray
    speed: FloatArray
    weights: FloatArray

    @property
    def max_speed(self) -> float:
        """max |qd_i| [rad/s]."""
        return float(np.max(np.abs(self.speed)))

    def torque(self, inertia: FloatArray, carried: FloatArray) -> FloatArray:
        """(P, N) the torque for reflected inertias ``inertia`` (P,) and ``carried`` (L,) [kg]."""
        fixed = self.torque0 + self.torque_c @ np.asarray(carried, float)
        return fixed[None, :] + np.asarray(inertia, float)[:, None] * self.acceleration[None, :]

    def loads(self, inertia: FloatArray, carried: FloatArray) -> CycleLoads:
        """The exact loads of each part."""
        return self._loads(np.abs(self.torque(inertia, carried)))

    def least_loads(self, inertia: FloatArray, low: FloatArray, high: FloatArray) -> CycleLoads:
        """Lower bounds of the loads over every carried mass vector in ``[low, high]``."""
        slope = self.torque_c
        least = np.minimum(slope * low, slope * high).sum(axis=1)
        most = np.maximum(slope * low, slope * high).sum(axis=1)
        moving = np.asarray(inertia, float)[:, None] * self.acceleration[None, :]
        lowest = self.torque0 + least + moving
        highest = self.torque0 + most + moving
        return self._loads(np.maximum(np.maximum(lowest, -highest), 0.0))

    def _loads(self, magnitude: FloatArray) -> CycleLoads:
        """The loads of (P, N) torque magnitudes ``|tau|``."""
        columns = magnitude.T
        speed = np.broadcast_to(self.speed[:, None], columns.shape)
        return CycleLoads(
            peak=np.max(magnitude, axis=1),
            rms=weighted_rms(columns, self.weights),
            average=cubic_mean_torque(columns, speed, self.weights),
        )


def cycle_rows(
    robot: RobotDescription,
    cycles: Sequence[Trajectory],
    friction: JointFriction | None = None,
) -> tuple[tuple[CycleRows, ...], ...]:
    """Per joint (base to tip), the :class:`CycleRows` of each cycle."""
    n = robot.dof
    layout = DesignParameters(n)
    base = nominal_parameters(robot)
    base[layout.rotor_inertia] = 0.0
    base[layout.carried_mass] = 0.0
    per_joint: list[list[CycleRows]] = [[] for _ in range(n)]
    for cycle in cycles:
        rigid = cycle_torques(robot, cycle, parameters=base).torque
        steps = []
        for link in range(n - 1):
            p = base.copy()
            p[layout.carried_mass.start + link] = 1.0
            steps.append(cycle_torques(robot, cycle, parameters=p).torque - rigid)
        losses = 0.0 if friction is None else friction.torque(cycle.qd)
        torque0 = rigid + losses
        for i in range(n):
            by_mass = [steps[link][:, i] for link in range(i, n - 1)]
            per_joint[i].append(
                CycleRows(
                    cycle=cycle.name,
                    torque0=np.ascontiguousarray(torque0[:, i]),
                    acceleration=np.ascontiguousarray(cycle.qdd[:, i]),
                    torque_c=np.stack(by_mass, axis=1) if by_mass else np.zeros((cycle.count, 0)),
                    speed=np.ascontiguousarray(cycle.qd[:, i]),
                    weights=cycle.weights,
                )
            )
    return tuple(tuple(rows) for rows in per_joint)
