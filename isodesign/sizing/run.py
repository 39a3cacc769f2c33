"""Size a design from a study's ``sizing:`` block: the entry point of the study runner.

The method named by ``sizing.method`` is looked up in :data:`isodesign.sizing.objectives.METHODS`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from isodesign.arrays import FloatArray
from isodesign.description.robot import RobotDescription
from isodesign.sizing.coefficients import check_wrench_task
from isodesign.sizing.contracts import SizingMethod
from isodesign.sizing.objectives import METHODS, check_arm, check_variants_method, resolve
from isodesign.sizing.outcome.result import SizingResult
from isodesign.sizing.problem import SizingProblem
from isodesign.sizing.sizing_block import SizingSpec

if TYPE_CHECKING:
    from isodesign.duty.torques import JointFriction
    from isodesign.duty.trajectory import Trajectory


def size_design(
    spec: SizingSpec,
    robot: RobotDescription,
    q: FloatArray,
    study_dir: str | Path | None = None,
    *,
    weights: FloatArray | None = None,
    config_ids: np.ndarray | None = None,
    cycles: Sequence[Trajectory] = (),
    friction: JointFriction | None = None,
    variant_robots: dict[str, RobotDescription] | None = None,
) -> SizingResult:
    """Size the actuators of ``robot`` to meet ``spec`` at every configuration of ``q``.

    Args:
        spec: The validated ``sizing:`` block.
        robot: The robot as the study sets it up (tool, gravity, payload applied).
        q: (N, n) configurations [rad].
        study_dir: The study's folder (a catalogue's path is relative to it).
        weights: The study's velocity weights, used unless ``spec.velocity_weights`` is set.
        config_ids: (N,) the study's ``config_id`` of each configuration (default 0..N-1).
        cycles: Duty cycles (sampled trajectories): a catalogue selection carries each within
            every rating; every method reports the rated torque they need.
        friction: Per-joint friction along the cycles (None: none).
        variant_robots: The robot of each study variant ``spec.variants`` may name.

    Returns:
        The :class:`SizingResult`; infeasible requirements give status ``infeasible`` with the
        joint and configuration responsible, never an exception.

    Raises:
        ConfigError: A per-joint list of ``spec`` does not match the robot, or ``spec.variants``
            names a variant not in ``variant_robots`` or asks a method that sizes one robot.
    """
    check_variants_method(spec.method, spec.variants)
    problem = SizingProblem.from_spec(
        spec,
        robot,
        q,
        weights=weights,
        study_dir=study_dir,
        config_ids=config_ids,
        variant_robots=variant_robots,
    )
    problem = replace(problem, duty_cycles=tuple(cycles), friction=friction)
    check_arm(spec.method, robot)
    check_wrench_task(spec.requirements.f_iso, spec.requirements.m_iso, robot)
    method: SizingMethod = resolve(METHODS[spec.method].entry)
    return method(problem)
