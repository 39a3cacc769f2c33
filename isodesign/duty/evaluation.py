"""One duty cycle on one robot: torques, statistics, electrical and thermal loads, rating checks.

:func:`evaluate_duty_cycle` is the entry point for studies and the catalogue selection;
:meth:`DutyCycleResult.rows` is one table row per joint (units in the keys) for a
``duty_cycle.csv``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

from isodesign.arrays import FloatArray
from isodesign.description.robot import RobotDescription
from isodesign.duty.electrical import (
    DriveElectrical,
    ElectricalStatistics,
    drive_currents,
    electrical_statistics,
)
from isodesign.duty.ratings import DriveRating, RatingCheck, rating_checks
from isodesign.duty.statistics import CycleStatistics, JointCycleStatistics, cycle_statistics
from isodesign.duty.thermal import ThermalResponse, WindingThermal, periodic_temperature
from isodesign.duty.torques import CycleTorques, JointFriction, cycle_torques
from isodesign.duty.trajectory import Trajectory
from isodesign.errors import ConfigError


@dataclass(frozen=True)
class Drive:
    """What is known of one joint's drive.

    Args:
        rating: Mechanical ratings (joint side).
        electrical: Torque constant, resistance and bus voltage, if known.
        thermal: Winding thermal data, if known (used only with ``electrical``: the losses
            come from the current).
    """

    rating: DriveRating = field(default_factory=DriveRating)
    electrical: DriveElectrical | None = None
    thermal: WindingThermal | None = None


@dataclass(frozen=True, eq=False)
class JointDuty:
    """One joint's loads over the cycle and its drive's checks.

    Attributes:
        statistics: Torque and speed statistics.
        electrical: Current, loss and voltage statistics, None without electrical data.
        thermal: Periodic steady-state winding temperature, None without thermal data.
        checks: The rating checks that could be made.
    """

    statistics: JointCycleStatistics
    electrical: ElectricalStatistics | None = None
    thermal: ThermalResponse | None = None
    checks: tuple[RatingCheck, ...] = ()

    @property
    def limiting(self) -> RatingCheck | None:
        """The check of highest utilisation (the rating the drive fails on first), if any."""
        return max(self.checks, key=lambda check: check.utilisation, default=None)


@dataclass(frozen=True, eq=False)
class DutyCycleResult:
    """Everything :func:`evaluate_duty_cycle` found for one cycle.

    Attributes:
        torques: The joint torques along the cycle.
        statistics: Per-joint statistics.
        joints: Per-joint loads and checks, base to tip.
    """

    torques: CycleTorques
    statistics: CycleStatistics
    joints: tuple[JointDuty, ...]

    @property
    def failed(self) -> tuple[RatingCheck, ...]:
        """Every check with a utilisation above 1."""
        return tuple(c for joint in self.joints for c in joint.checks if not c.passed)

    def rows(self) -> list[dict[str, object]]:
        """One row per joint: the statistics, electrical and thermal figures (empty where not
        known) and the limiting check, keys with units (joint side; N and m/s if prismatic)."""
        return [_row(self.statistics.cycle, joint) for joint in self.joints]


def _row(cycle: str, joint: JointDuty) -> dict[str, object]:
    s, e, th, limiting = joint.statistics, joint.electrical, joint.thermal, joint.limiting
    return {
        "cycle": cycle,
        "joint": s.joint,
        "peak_torque [N*m]": s.peak_torque,
        "peak_torque_time [s]": s.peak_torque_time,
        "rms_torque [N*m]": s.rms_torque,
        "cubic_mean_torque [N*m]": s.cubic_mean_torque,
        "max_speed [rad/s]": s.max_speed,
        "mean_speed [rad/s]": s.mean_speed,
        "positive_work [J]": s.positive_work,
        "regenerated_work [J]": s.regenerated_work,
        "peak_current [A]": "" if e is None else e.peak_current,
        "rms_current [A]": "" if e is None else e.rms_current,
        "mean_copper_loss [W]": "" if e is None else e.mean_copper_loss,
        "voltage_margin [V]": "" if e is None else e.voltage_margin,
        "peak_winding_temperature [degC]": "" if th is None else th.peak_temperature,
        "mean_winding_temperature [degC]": "" if th is None else th.mean_temperature,
        "limiting_rating": "" if limiting is None else limiting.criterion,
        "utilisation [-]": "" if limiting is None else limiting.utilisation,
    }


def _joint_duty(
    statistics: JointCycleStatistics,
    drive: Drive | None,
    trajectory: Trajectory,
    torque: FloatArray,
    speed: FloatArray,
) -> JointDuty:
    if drive is None:
        return JointDuty(statistics)
    electrical = thermal = None
    if drive.electrical is not None:
        currents = drive_currents(torque, speed, drive.electrical)
        electrical = electrical_statistics(
            trajectory.t, trajectory.weights, currents, drive.electrical
        )
        if drive.thermal is not None:
            thermal = periodic_temperature(trajectory.t, currents.copper_loss, drive.thermal)
    checks = rating_checks(
        statistics,
        drive.rating,
        None if electrical is None else (drive.electrical, electrical),  # type: ignore[arg-type]
        None if thermal is None else (drive.thermal, thermal),  # type: ignore[arg-type]
    )
    return JointDuty(statistics, electrical, thermal, checks)


def evaluate_duty_cycle(
    robot: RobotDescription,
    trajectory: Trajectory,
    drives: Sequence[Drive | None] | None = None,
    *,
    parameters: FloatArray | None = None,
    friction: JointFriction | None = None,
) -> DutyCycleResult:
    """Torques, statistics and drive checks of ``trajectory`` on ``robot``.

    Args:
        robot: The arm as the analysis sets it up (tool, gravity, payload inertia).
        trajectory: The cycle (:func:`~isodesign.duty.generation.generate_trajectory` or
            :func:`~isodesign.duty.cycle_csv.read_logged_cycle`).
        drives: One entry per joint (None: statistics only for that joint); none if None.
        parameters: Design parameters ``p`` (a sized design's rotors, gears, carried masses).
        friction: Per-joint viscous and Coulomb friction; none if None.

    Raises:
        ConfigError: The cycle, drives, parameters or friction do not fit the robot.
    """
    if drives is not None and len(drives) != robot.dof:
        raise ConfigError(f"{len(drives)} drives given for {robot.dof} joints", key="drives")
    torques = cycle_torques(robot, trajectory, parameters=parameters, friction=friction)
    statistics = cycle_statistics(torques, [joint.name for joint in robot.joints])
    joints = tuple(
        _joint_duty(
            statistics.joints[j],
            None if drives is None else drives[j],
            trajectory,
            torques.torque[:, j],
            trajectory.qd[:, j],
        )
        for j in range(robot.dof)
    )
    return DutyCycleResult(torques, statistics, joints)
