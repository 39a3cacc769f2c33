"""Duty cycles and seeded catalogues whose ratings sit around what the cycles load."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from catalogue_support import HEADER, cycle_loads, joint_speeds_pinocchio, write_catalogue

from isodesign.description.robot import RobotDescription
from isodesign.duty.trajectory import Trajectory
from isodesign.dynamics.compiled import evaluate_operational
from isodesign.dynamics.parameters import DesignParameters, nominal_parameters
from isodesign.sizing.coefficients import RequirementLevels, requirement_coefficients

DUTY_HEADER = [*HEADER[:4], "average_torque_limit [N*m]", *HEADER[4:]]


def sine_cycle(
    name: str, centre: np.ndarray, amplitude: float, period: float, samples: int,
    payload: float | None = None,
) -> Trajectory:  # fmt: skip
    """One period of ``q = centre + amplitude sin(2 pi t / period + phase_j)`` per joint (the
    phases spread), holding ``payload`` [kg] in the second half (the robot's own throughout
    if None)."""
    t = np.linspace(0.0, period, samples + 1)
    omega = 2 * np.pi / period
    phase = np.linspace(0.0, np.pi, centre.size)
    angle = omega * t[:, None] + phase
    q = centre + amplitude * np.sin(angle)
    qd = amplitude * omega * np.cos(angle)
    qdd = -amplitude * omega**2 * np.sin(angle)
    mass = None if payload is None else np.where(t < period / 2, 0.0, payload)
    return Trajectory(name, t, q, qd, qdd, mass)


def nominal_loads(
    robot: RobotDescription, q: np.ndarray, levels: RequirementLevels,
    cycles: tuple[Trajectory, ...], carried: float,
) -> dict[str, np.ndarray]:  # fmt: skip
    """Per load, (n,) the worst over the configurations or ``cycles`` of the robot with its own
    rotors and ``carried`` kg on every link but the last: the requirement, holding, and each
    cycle statistic of :func:`cycle_loads`."""
    n = robot.dof
    p = nominal_parameters(robot)
    p[DesignParameters(n).carried_mass] = [carried] * (n - 1) + [0.0]
    coefficients = requirement_coefficients(evaluate_operational(robot, q, p))
    loads = [cycle_loads(robot, c, p) for c in cycles]
    worst = {key: np.max([load[key] for load in loads], axis=0) for key in loads[0]}
    worst["need"] = np.max(coefficients.required_symmetric(levels), axis=0)
    worst["holding"] = np.max(np.abs(coefficients.gravity), axis=0)
    return worst


def seeded_duty_catalogue(
    directory: Path, robot: RobotDescription, q: np.ndarray, levels: RequirementLevels,
    cycles: tuple[Trajectory, ...], seed: int, per_joint: int, carried: float = 0.0,
) -> tuple[Path, dict[int, list[str]]]:  # fmt: skip
    """Per joint ``per_joint`` parts whose repeated peak, rated torque, average-torque limit
    and speed each sit around what the requirements, holding and the cycles load with
    ``carried`` kg on the links (some below)."""
    rng = np.random.default_rng(seed)
    loads = nominal_loads(robot, q, levels, cycles, carried)
    need = loads["need"]
    speed = joint_speeds_pinocchio(robot, q, levels.e)
    for cycle in cycles:
        speed = np.maximum(speed, np.max(np.abs(cycle.qd), axis=0))
    rows, allowed = [], {}
    for j in range(robot.dof):
        names = []
        for k in range(per_joint):
            name = f"J{j + 1}-{k}"
            ratio = float(rng.choice([50, 80, 100, 120]))
            reflected = rng.uniform(0.02, 0.4) * (1.0 if j < 3 else 0.2)
            peak = max(need[j], loads["peak"][j]) * rng.uniform(0.9, 2.5)
            rated = min(peak, max(loads["rms"][j], loads["holding"][j]) * rng.uniform(0.7, 2.2))
            average = loads["average"][j] * rng.uniform(0.8, 2.5)
            rows.append([
                name, "test", peak, rated, average,
                speed[j] * rng.choice([0.8, 1.5, 3.0]) + 1e-3, ratio, reflected / ratio**2,
                round(rng.uniform(0.3, 3.0), 3), round(rng.uniform(100, 900), 1), "seeded test part",
            ])  # fmt: skip
            names.append(name)
        allowed[j + 1] = names
    path = write_catalogue(directory / f"duty_{seed}.csv", rows, DUTY_HEADER)
    return path, allowed
