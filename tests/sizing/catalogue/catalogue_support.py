"""Catalogue tests: seeded catalogues written as real CSV files, and the exhaustive enumeration
that the exact selection must agree with.

The enumeration shares nothing with the search but the compiled models: every combination of
parts becomes the model's design parameters (rotor inertias, gear ratios, carried masses), the
operational terms are evaluated afresh, and the required torques come from the analysis
layer's coefficients; the joint speeds needed come from pinocchio's Jacobian; along a duty
cycle the torques come from the inverse dynamics with the combination's full parameters (no
affine split) and the cycle's statistics from ``numpy.trapezoid``.
"""

from __future__ import annotations

import csv
import itertools
from pathlib import Path

import numpy as np

from isodesign.description.robot import RobotDescription
from isodesign.duty.torques import cycle_torques
from isodesign.duty.trajectory import Trajectory
from isodesign.dynamics.compiled import evaluate_operational
from isodesign.dynamics.parameters import DesignParameters, nominal_parameters
from isodesign.reference.pinocchio_model import build_pinocchio_model
from isodesign.sizing.catalogue.parts import Part, load_actuators
from isodesign.sizing.coefficients import RequirementLevels, requirement_coefficients

HEADER = [
    "part",
    "vendor",
    "repeated_peak_torque [N*m]",
    "rated_torque [N*m]",
    "max_speed [rad/s]",
    "gear_ratio [-]",
    "rotor_inertia [kg*m^2]",
    "mass [kg]",
    "cost",
    "source",
]


RATED_SHARE = 0.5
"""Rated torque of a seeded part as a share of its repeated peak (the eRob rows: 0.3 to 0.5)."""


def write_catalogue(path: Path, rows: list[list[object]], header: list[str] = HEADER) -> Path:
    with path.open("w", newline="") as stream:
        writer = csv.writer(stream, lineterminator="\n")
        writer.writerow(header)
        writer.writerows(rows)
    return path


def well_conditioned(robot: RobotDescription, count: int, seed: int) -> np.ndarray:
    """The ``count`` best-conditioned of ``20 count`` seeded configurations within the limits."""
    rng = np.random.default_rng(seed)
    limits = robot.joint_limits
    q = rng.uniform(limits[:, 0], limits[:, 1], size=(20 * count, robot.dof))
    conditioning = evaluate_operational(robot, q).jacobian_conditioning
    return q[np.argsort(-conditioning)[:count]]


def nominal_requirement(robot: RobotDescription, q: np.ndarray, levels: RequirementLevels):
    """(n,) worst required torque of the robot as it is (own inertias, nothing carried)."""
    coefficients = requirement_coefficients(evaluate_operational(robot, q))
    return np.max(coefficients.required_symmetric(levels), axis=0)


def joint_speeds_pinocchio(
    robot: RobotDescription, q: np.ndarray, e: float, weights: np.ndarray | None = None
) -> np.ndarray:
    """(n,) ``e max_k |row i of J^-1 W^-1/2|`` from pinocchio's frame Jacobian."""
    scale = np.ones(6) if weights is None else 1.0 / np.sqrt(np.asarray(weights, float))
    reference = build_pinocchio_model(robot)
    worst = np.zeros(robot.dof)
    for config in q:
        jacobian_inverse = np.linalg.inv(reference.tool_jacobian(config))
        worst = np.maximum(worst, np.linalg.norm(jacobian_inverse * scale, axis=1))
    return e * worst


def seeded_catalogue(
    directory: Path, robot: RobotDescription, q: np.ndarray, levels: RequirementLevels,
    seed: int, per_joint: int, inertia: tuple[float, float] = (0.02, 0.4),
) -> tuple[Path, dict[int, list[str]]]:  # fmt: skip
    """A catalogue with ``per_joint`` parts for each joint around its nominal requirement
    (some too weak, some too slow), and the ``allowed`` map that gives each joint its own."""
    rng = np.random.default_rng(seed)
    need = nominal_requirement(robot, q, levels)
    speed = joint_speeds_pinocchio(robot, q, levels.e)
    rows, allowed = [], {}
    for j in range(robot.dof):
        names = []
        for k in range(per_joint):
            name = f"J{j + 1}-{k}"
            ratio = float(rng.choice([50, 80, 100, 120]))
            reflected = rng.uniform(*inertia) * (1.0 if j < 3 else 0.2)
            peak = need[j] * rng.uniform(0.9, 2.5)
            rows.append([
                name, "test", peak, RATED_SHARE * peak,
                speed[j] * rng.choice([0.8, 1.5, 3.0]) + 1e-3, ratio, reflected / ratio**2,
                round(rng.uniform(0.3, 3.0), 3), round(rng.uniform(100, 900), 1), "seeded test part",
            ])  # fmt: skip
            names.append(name)
        allowed[j + 1] = names
    return write_catalogue(directory / f"seeded_{seed}.csv", rows), allowed


def enumerate_selections(
    robot: RobotDescription, q: np.ndarray, levels: RequirementLevels,
    options: list[list[Part]], *, carries_masses: bool, objective: str,
    weights: np.ndarray | None = None, statics: np.ndarray | None = None, holding: bool = False,
    factors: tuple[float, float, float] = (1.0, 1.0, 1.0), cycles: tuple[Trajectory, ...] = (),
) -> tuple[float, tuple[str, ...] | None, int]:  # fmt: skip
    """The optimum over every combination: (objective, part names, feasible combinations).

    A combination is feasible when each joint's requirement is within its repeated peak / the
    first of ``factors``, with ``holding`` its largest ``|g_i|`` within its rated torque / the
    second, and along every cycle (:func:`within_cycle`); a missing rating, NaN, fails every
    comparison. ``statics`` (N, n): a torque [N*m] added to every row (an applied wrench's)."""
    n = robot.dof
    layout = DesignParameters(n)
    speeds = joint_speeds_pinocchio(robot, q, levels.e, weights)
    for cycle in cycles:
        speeds = np.maximum(speeds, np.max(np.abs(cycle.qd), axis=0))
    best, choice, feasible = np.inf, None, 0
    signs = np.sign(robot.gear_ratios)
    for combination in itertools.product(*options):
        if any(p.speed_limit < s for p, s in zip(combination, speeds, strict=True)):
            continue
        p = nominal_parameters(robot)
        p[layout.gear_ratio] = signs * np.array([c.gear_ratio for c in combination])
        p[layout.rotor_inertia] = [c.rotor_inertia for c in combination]
        if carries_masses:
            p[layout.carried_mass] = [c.mass for c in combination[1:]] + [0.0]
        coefficients = requirement_coefficients(evaluate_operational(robot, q, p), weights)
        rows = coefficients.required_symmetric(levels)
        required = np.max(
            rows if statics is None else rows_with(coefficients, levels, statics), axis=0
        )
        peak = np.array([c.repeated_peak_torque for c in combination]) / factors[0]
        meets = required <= peak
        if holding:
            rated = np.array([c.rated_torque for c in combination]) / factors[1]
            meets &= np.max(np.abs(coefficients.gravity), axis=0) <= rated
        for cycle in cycles:
            meets &= within_cycle(robot, cycle, p, combination, factors)
        if np.all(meets):
            feasible += 1
            value = sum(c.mass if objective == "min_mass" else c.cost for c in combination)
            if value < best:
                best, choice = value, tuple(c.name for c in combination)
    return best, choice, feasible


def cycle_loads(robot: RobotDescription, cycle: Trajectory, p: np.ndarray) -> dict[str, np.ndarray]:
    """(n,) peak |tau|, RMS and speed-weighted cubic-mean torque [N*m] of ``robot`` with the
    design parameters ``p`` along ``cycle``, integrated by ``numpy.trapezoid``."""
    tau = cycle_torques(robot, cycle, parameters=p).torque
    t, speed = cycle.t, np.abs(cycle.qd)
    cubes = np.trapezoid(np.abs(tau) ** 3 * speed, t, axis=0) / np.trapezoid(speed, t, axis=0)
    return {
        "peak": np.max(np.abs(tau), axis=0),
        "rms": np.sqrt(np.trapezoid(tau**2, t, axis=0) / (t[-1] - t[0])),
        "average": np.cbrt(cubes),
    }


def within_cycle(
    robot: RobotDescription, cycle: Trajectory, p: np.ndarray, combination: tuple[Part, ...],
    factors: tuple[float, float, float],
) -> np.ndarray:  # fmt: skip
    """(n,) each joint's peak within its repeated peak, RMS within its rated torque and cubic
    mean within its average-torque limit (none stated: unchecked), each over its factor."""
    loads = cycle_loads(robot, cycle, p)
    peak = np.array([c.repeated_peak_torque for c in combination]) / factors[0]
    rated = np.array([c.rated_torque for c in combination]) / factors[1]
    average = np.array([c.average_torque_limit for c in combination]) / factors[2]
    unchecked = np.isnan(average)
    return (
        (loads["peak"] <= peak)
        & (loads["rms"] <= rated)
        & (unchecked | (loads["average"] <= average))
    )


def options_of(path: Path, allowed: dict[int, list[str]], dof: int) -> list[list[Part]]:
    parts = {p.name: p for p in load_actuators(path).parts}
    return [[parts[name] for name in allowed[j + 1]] for j in range(dof)]


def rows_with(coefficients, levels: RequirementLevels, statics: np.ndarray) -> np.ndarray:
    """(N, n) each joint's larger face with ``statics`` added to both faces [N*m]."""
    return np.maximum(
        coefficients.required_upper(levels) + statics,
        coefficients.required_lower(levels) + statics,
    )
