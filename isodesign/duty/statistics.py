"""The per-joint statistics of one cycle that drive ratings are checked against.

All integrals over the cycle use the trapezoidal weights ``w_k`` of
:func:`~isodesign.duty.trajectory.cycle_weights` (one period, the closing interval included
once), so for a cycle of period ``T``:

* RMS torque (the continuous, rated-torque load): ``sqrt(sum w_k tau_k^2 / T)``;
* cubic-mean torque (the strain-wave gear makers' average load torque, speed-weighted):

  .. math:: T_{av} = \\Bigl(\\sum_k |\\tau_k|^3 |\\dot q_k| w_k \\big/ \\sum_k |\\dot q_k| w_k\\Bigr)^{1/3};

  for a joint that does not move during the cycle (every ``|qd_k| = 0``) the speed weighting is
  undefined and the time-weighted cubic mean ``(sum w_k |tau_k|^3 / T)^(1/3)`` is used: a held
  load wears the gear as the time it is held;
* mean speed ``sum w_k |qd_k| / T``; positive work ``sum w_k max(tau_k qd_k, 0)`` and the
  regenerated (negative) work ``sum w_k max(-tau_k qd_k, 0)``, both >= 0 [J per cycle].

Peaks (``max |tau|``, ``max |qd|``) are taken at the samples.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from isodesign.arrays import FloatArray
from isodesign.duty.torques import CycleTorques
from isodesign.duty.trajectory import cycle_integral
from isodesign.errors import ConfigError


@dataclass(frozen=True)
class JointCycleStatistics:
    """One joint's loads over one cycle (see the module docstring), SI units, joint side.

    Attributes:
        joint: The joint's name.
        peak_torque: max |tau| [N*m].
        peak_torque_time: When it occurs [s] (the first time, if several samples tie).
        rms_torque: RMS torque [N*m].
        cubic_mean_torque: Speed-weighted cubic-mean torque [N*m].
        max_speed: max |qd| [rad/s].
        mean_speed: Time-mean |qd| [rad/s].
        positive_work: Work the drive does per cycle [J].
        regenerated_work: Work done on the drive per cycle [J] (>= 0).
    """

    joint: str
    peak_torque: float
    peak_torque_time: float
    rms_torque: float
    cubic_mean_torque: float
    max_speed: float
    mean_speed: float
    positive_work: float
    regenerated_work: float


@dataclass(frozen=True)
class CycleStatistics:
    """The statistics of every joint over one cycle.

    Attributes:
        cycle: The cycle's name.
        period: Its period [s].
        joints: One entry per joint, base to tip.
    """

    cycle: str
    period: float
    joints: tuple[JointCycleStatistics, ...]


def weighted_rms(values: FloatArray, weights: FloatArray) -> FloatArray:
    """Root-mean-square over the cycle of each column of ``values`` (N, n) [same unit]."""
    return np.sqrt(cycle_integral(weights, np.square(values)) / weights.sum())


def cubic_mean_torque(torque: FloatArray, speed: FloatArray, weights: FloatArray) -> FloatArray:
    """(n,) cubic-mean torque [N*m] of the module docstring for (N, n) torque and speed."""
    cubes = np.abs(torque) ** 3
    speed_weights = np.abs(speed) * weights[:, None]
    moved = speed_weights.sum(axis=0)
    by_speed = np.sum(cubes * speed_weights, axis=0) / np.where(moved > 0, moved, 1.0)
    by_time = cycle_integral(weights, cubes) / weights.sum()
    return np.cbrt(np.where(moved > 0, by_speed, by_time))


def cycle_statistics(
    torques: CycleTorques, joint_names: Sequence[str] | None = None
) -> CycleStatistics:
    """The per-joint statistics of ``torques`` over its cycle.

    Args:
        torques: Joint torques along a trajectory (:func:`~isodesign.duty.torques.cycle_torques`).
        joint_names: One name per joint; ``q1``.. if None.
    """
    trajectory, tau = torques.trajectory, torques.torque
    speed = trajectory.qd
    n = trajectory.dof
    names = [f"q{j}" for j in range(1, n + 1)] if joint_names is None else list(joint_names)
    if len(names) != n:
        raise ConfigError(f"{len(names)} joint names given for {n} joints", key="joint_names")
    weights = trajectory.weights
    power = tau * speed
    peak_index = np.argmax(np.abs(tau), axis=0)
    rms = weighted_rms(tau, weights)
    cubic = cubic_mean_torque(tau, speed, weights)
    positive = cycle_integral(weights, np.maximum(power, 0.0))
    regenerated = cycle_integral(weights, np.maximum(-power, 0.0))
    mean_speed = cycle_integral(weights, np.abs(speed)) / weights.sum()
    joints = tuple(
        JointCycleStatistics(
            joint=names[j],
            peak_torque=float(abs(tau[peak_index[j], j])),
            peak_torque_time=float(trajectory.t[peak_index[j]]),
            rms_torque=float(rms[j]),
            cubic_mean_torque=float(cubic[j]),
            max_speed=float(np.max(np.abs(speed[:, j]))),
            mean_speed=float(mean_speed[j]),
            positive_work=float(positive[j]),
            regenerated_work=float(regenerated[j]),
        )
        for j in range(n)
    )
    return CycleStatistics(trajectory.name, trajectory.period, joints)
