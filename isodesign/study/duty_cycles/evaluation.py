"""A study's duty cycles evaluated on each variant, and the holding torques of its sweep.

A variant's drives are its robot's actuators: the torque ratings a robot file states
(:class:`~isodesign.description.robot.ActuatorRatings`) are multiplied by the variant's
scale factor, as its torque bounds are; the repeated peak torque is the (scaled) torque bound
where not stated; speeds and electrical and thermal data are not scaled. The thermal model's
ambient is 25 degC.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from isodesign.arrays import FloatArray
from isodesign.description.robot import Actuator, RobotDescription
from isodesign.duty.evaluation import Drive, DutyCycleResult, evaluate_duty_cycle
from isodesign.duty.trajectory import Trajectory
from isodesign.study.study_file_reader import Study

RATING_OF = {
    "peak_torque": "repeated_peak_torque",
    "rms_torque": "rated_torque",
    "max_speed": "max_speed",
    "average_torque": "average_torque_limit",
    "voltage": "bus_voltage",
    "winding_temperature": "max_winding_temperature",
}
"""The rating each check (:attr:`~isodesign.duty.ratings.RatingCheck.criterion`) is made against."""

HOLDING_BLOCK = 100_000
"""Configurations per evaluation of the holding torques (bounded memory on large sweeps)."""


@dataclass(frozen=True, eq=False)
class VariantCycle:
    """One cycle evaluated on one variant.

    Attributes:
        variant: The variant's name.
        result: What :func:`~isodesign.duty.evaluation.evaluate_duty_cycle` found.
        drives: The variant's drives, base to tip.
        not_rated: Per joint, the ratings not stated (so not checked).
    """

    variant: str
    result: DutyCycleResult
    drives: tuple[Drive, ...]
    not_rated: tuple[tuple[str, ...], ...]


@dataclass(frozen=True)
class HoldingTorque:
    """The largest gravity torque of one joint over a variant's configurations.

    Attributes:
        variant: The variant's name.
        joint: The joint's name.
        torque: max |g_i| [N*m] over the in-limit configurations, payload held.
        config_id: Where it occurs.
        rated_torque: The drive's rated torque [N*m], None if not stated.
    """

    variant: str
    joint: str
    torque: float
    config_id: int
    rated_torque: float | None

    @property
    def utilisation(self) -> float | None:
        """``torque / rated_torque`` [-], None if not rated."""
        return None if self.rated_torque is None else self.torque / self.rated_torque


def variant_drive(actuator: Actuator, scale: float) -> Drive:
    """The drive of one joint of a variant (see the module docstring)."""
    from isodesign.duty.electrical import DriveElectrical
    from isodesign.duty.ratings import DriveRating
    from isodesign.duty.thermal import WindingThermal

    r = actuator.ratings
    bound = scale * max(abs(actuator.torque_lower), abs(actuator.torque_upper))
    if r is None:
        return Drive(DriveRating(peak_torque=bound))

    def scaled(value: float | None) -> float | None:
        return None if value is None else scale * value

    rating = DriveRating(
        peak_torque=bound if r.repeated_peak_torque is None else scale * r.repeated_peak_torque,
        rated_torque=scaled(r.rated_torque),
        max_speed=r.max_speed,
        average_torque=scaled(r.average_torque_limit),
    )
    electrical = thermal = None
    if r.torque_constant is not None:
        assert r.winding_resistance is not None and r.bus_voltage is not None
        electrical = DriveElectrical(r.torque_constant, r.winding_resistance, r.bus_voltage)
    if r.thermal_resistance is not None and r.thermal_time_constant is not None:
        thermal = WindingThermal(
            r.thermal_resistance,
            r.thermal_time_constant / r.thermal_resistance,
            max_temperature=r.max_winding_temperature,
        )
    return Drive(rating, electrical, thermal)


def _not_rated(checks: Sequence[str]) -> tuple[str, ...]:
    return tuple(rating for criterion, rating in RATING_OF.items() if criterion not in checks)


def evaluate_variant_cycles(
    name: str, robot: RobotDescription, scale: FloatArray, cycles: Sequence[Trajectory]
) -> list[VariantCycle]:
    """Every cycle of ``cycles`` evaluated on variant ``name`` (``robot`` unscaled)."""
    drives = tuple(
        variant_drive(joint.actuator, float(s))
        for joint, s in zip(robot.joints, np.asarray(scale, dtype=float), strict=True)
    )
    evaluated = []
    for cycle in cycles:
        result = evaluate_duty_cycle(robot, cycle, drives)
        not_rated = tuple(
            _not_rated([check.criterion for check in joint.checks]) for joint in result.joints
        )
        evaluated.append(VariantCycle(name, result, drives, not_rated))
    return evaluated


def holding_torques(
    name: str,
    robot: RobotDescription,
    scale: FloatArray,
    blocks: Iterable[tuple[FloatArray, NDArray[np.int64]]],
    payload: float,
) -> list[HoldingTorque]:
    """Per joint, the largest |g_i(q)| over the configurations of ``blocks`` ((m, n) joint
    values [rad], (m,) config_ids) with ``payload`` [kg] held, and the variant's (scaled)
    rated torque."""
    from isodesign.duty.torques import holding_torques

    columns = np.arange(robot.dof)
    worst = np.full(robot.dof, -1.0)
    where = np.zeros(robot.dof, dtype=np.int64)
    for q, ids in blocks:
        if q.shape[0] == 0:
            continue
        gravity = holding_torques(robot, q, payload)
        index = np.argmax(gravity, axis=0)
        better = gravity[index, columns] > worst
        worst = np.where(better, gravity[index, columns], worst)
        where = np.where(better, ids[index], where)
    holding = []
    for j, (joint, s) in enumerate(zip(robot.joints, np.asarray(scale, dtype=float), strict=True)):
        ratings = joint.actuator.ratings
        rated = (
            None if ratings is None or ratings.rated_torque is None else s * ratings.rated_torque
        )
        holding.append(HoldingTorque(name, joint.name, float(worst[j]), int(where[j]), rated))
    return holding if np.all(worst >= 0) else []


def _in_limit_blocks(study: Study) -> Iterator[tuple[FloatArray, NDArray[np.int64]]]:
    """The study's in-limit configurations, :data:`HOLDING_BLOCK` at a time."""
    count = study.configurations.count
    for start in range(0, count, HOLDING_BLOCK):
        block = study.configurations.block(start, min(start + HOLDING_BLOCK, count))
        yield block.q[block.in_limits], block.config_id[block.in_limits]


@dataclass(frozen=True, eq=False)
class StudyDuty:
    """A study's duty results.

    Attributes:
        cycles: Every cycle on every variant, by variant then cycle.
        holding: The worst holding torque of every joint of every variant (empty unless the
            requirements ask for it).
    """

    cycles: tuple[VariantCycle, ...]
    holding: tuple[HoldingTorque, ...]


def holding_payload(robot: RobotDescription, cycles: Sequence[Trajectory]) -> float:
    """The payload [kg] the holding torques are taken with: the heaviest of the variant's
    payload and those the cycles pick up."""
    masses = [0.0 if robot.payload is None else robot.payload.mass]
    masses += [float(np.max(c.payload)) for c in cycles if c.payload is not None]
    return max(masses)


def evaluate_study_duty(
    study: Study, variants: Sequence[tuple[str, RobotDescription, FloatArray]]
) -> StudyDuty:
    """The duty cycles of ``study`` on each of ``variants`` (name, unscaled robot, scale),
    and their holding torques if the requirements ask for them."""
    cycles: list[VariantCycle] = []
    holding: list[HoldingTorque] = []
    requirements = study.spec.requirements
    for name, robot, scale in variants:
        cycles += evaluate_variant_cycles(name, robot, scale, study.duty_cycles)
        if requirements is not None and requirements.holding:
            payload = holding_payload(robot, study.duty_cycles)
            holding += holding_torques(name, robot, scale, _in_limit_blocks(study), payload)
    return StudyDuty(tuple(cycles), tuple(holding))
