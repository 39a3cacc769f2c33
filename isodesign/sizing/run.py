"""Size a design from a study's ``sizing:`` block: the entry point of the study runner."""

from __future__ import annotations

import time
from dataclasses import replace
from pathlib import Path

import numpy as np
import pandas as pd

from isodesign.description.robot import FloatArray, RobotDescription
from isodesign.errors import ConfigError
from isodesign.sizing.comparison import compare_designs
from isodesign.sizing.convex import ConvexSizing, ConvexSolution
from isodesign.sizing.design import baseline_bounds, sized_robot
from isodesign.sizing.requirements import (
    RequirementLevels,
    operational_terms,
    requirement_coefficients,
)
from isodesign.sizing.result import SizingResult
from isodesign.sizing.singular import singular_joint
from isodesign.sizing.spec import SizingSpec
from isodesign.sizing.verify import verify_design


def requirement_levels(spec: SizingSpec) -> RequirementLevels:
    """The ``requirements`` of ``spec`` as :class:`RequirementLevels`."""
    r = spec.requirements
    return RequirementLevels(r.a_iso, r.b_iso, r.e_max)


def _budget(spec: SizingSpec, baseline: FloatArray) -> tuple[float, FloatArray]:
    assert spec.budget is not None
    weights = np.ones(baseline.size)
    if spec.budget.kind == "cost":
        weights = np.ones(baseline.size) if spec.cost is None else np.asarray(spec.cost, float)
    if spec.budget.amount is not None:
        return float(spec.budget.amount), weights
    scale = np.asarray(spec.budget.match_scale, dtype=float)
    return float(weights @ (baseline * (scale - 1.0))), weights


def size_design(
    spec: SizingSpec,
    robot: RobotDescription,
    q: FloatArray,
    study_dir: str | Path | None = None,
    *,
    weights: FloatArray | None = None,
) -> SizingResult:
    """Size the actuators of ``robot`` to meet ``spec`` at every configuration of ``q``.

    Args:
        spec: The validated ``sizing:`` block.
        robot: The robot as the study sets it up (tool, gravity, payload applied).
        q: (N, n) configurations [rad].
        study_dir: The study's folder (for relative paths; unused by the built-in families).
        weights: The study's velocity weights, used unless ``spec.velocity_weights`` is set.

    Returns:
        The :class:`SizingResult`; infeasible requirements give status ``infeasible`` with the
        joint and configuration responsible, never an exception.

    Raises:
        ConfigError: A per-joint list of ``spec`` does not match the robot.
    """
    del study_dir
    configurations = np.atleast_2d(np.asarray(q, dtype=float))
    if configurations.shape[1] != robot.dof:
        raise ConfigError(
            f"q has {configurations.shape[1]} columns, the robot {robot.dof} joints", key="q"
        )
    spec.check_dof(robot.dof)
    weights = spec.velocity_weights if spec.velocity_weights is not None else weights
    levels = requirement_levels(spec)
    started = time.perf_counter()
    if spec.method == "nlp":
        from isodesign.sizing.nlp import size_nlp

        return size_nlp(spec, robot, configurations, levels, weights=weights)

    coefficients = requirement_coefficients(operational_terms(robot, configurations), weights)
    baseline = baseline_bounds(robot)
    sizing = ConvexSizing.from_spec(spec, coefficients, robot)
    budget: float | None = None
    if spec.objective == "max_scale":
        budget, budget_cost = _budget(spec, baseline)
        solution = sizing.max_scale(levels, budget, budget_cost)
    else:
        solution = sizing.min_cost(levels)
    tables: dict[str, pd.DataFrame] = {}
    if spec.pareto is not None:
        tables["pareto"] = sizing.pareto(levels, list(spec.pareto.scales))
    manifest: dict[str, object] = {
        "method": "convex",
        "objective": spec.objective,
        "solver": "CLARABEL (cvxpy)",
        "requirements": {"a_iso": levels.a, "b_iso": levels.b, "e_max": levels.e},
        "configurations": int(configurations.shape[0]),
        "budget": budget,
    }
    return finish(
        spec,
        robot,
        configurations,
        solution,
        weights=weights,
        manifest=manifest,
        tables=tables,
        started=started,
        cost=sizing.cost,
        caps=sizing.caps,
        lower_bounds=sizing.lower_bounds,
        reference_levels=levels,
    )


def finish(
    spec: SizingSpec,
    robot: RobotDescription,
    q: FloatArray,
    solution: ConvexSolution,
    *,
    weights: FloatArray | None,
    manifest: dict[str, object],
    tables: dict[str, pd.DataFrame],
    started: float,
    cost: FloatArray,
    caps: FloatArray,
    lower_bounds: FloatArray,
    gear_ratio: FloatArray | None = None,
    rotor_inertia: FloatArray | None = None,
    carried_mass: FloatArray | None = None,
    motor_mass: FloatArray | None = None,
    reference_levels: RequirementLevels | None = None,
    at_variable_limit: np.ndarray | None = None,
) -> SizingResult:
    """Re-verify a solution, count binding configurations and assemble the result."""
    n = robot.dof
    manifest = {
        **manifest,
        "status": solution.status,
        "objective_value": None
        if not np.isfinite(solution.objective)
        else float(solution.objective),
        "scale": solution.scale,
        "iterations": solution.iterations,
        "solve_time_s": solution.solve_time,
        "message": solution.message,
        "limiting_joint": solution.limiting_joint,
        "limiting_config": solution.limiting_config,
    }
    gear = (
        robot.gear_ratios if gear_ratio is None else np.sign(robot.gear_ratios) * np.abs(gear_ratio)
    )
    rotors = robot.rotor_inertias if rotor_inertia is None else np.asarray(rotor_inertia, float)
    masses = np.full(n, np.nan) if motor_mass is None else np.asarray(motor_mass, float)
    limited = np.zeros(n, bool) if at_variable_limit is None else np.asarray(at_variable_limit)
    if not solution.found and solution.limiting_joint is None and "singular" in solution.message:
        joint = singular_joint(robot, q[solution.limiting_config])
        solution = replace(
            solution,
            limiting_joint=joint,
            message=f"{solution.message}; joint {joint} would need unbounded torque first",
        )
        manifest.update(limiting_joint=joint, message=solution.message)
    if not solution.found:
        manifest["total_time_s"] = time.perf_counter() - started
        table = _table(
            robot,
            solution.torque_bound,
            gear,
            rotors,
            np.zeros(n, int),
            cost,
            caps,
            lower_bounds,
            masses,
            spec,
            None,
            limited,
        )
        return SizingResult(
            solution.status, None, solution.torque_bound, gear, rotors, masses, np.zeros(n, int),
            solution.objective, solution.scale, table, manifest, solution.message,
            solution.limiting_joint, solution.limiting_config, None, tables,
        )  # fmt: skip
    design = sized_robot(
        robot,
        torque_bound=solution.torque_bound,
        gear_ratio=gear,
        rotor_inertia=rotors,
        carried_mass=carried_mass,
    )
    verification = verify_design(design, q, solution.levels, weights=weights)
    binding = np.sum(verification.margin <= spec.binding_tolerance, axis=0).astype(int)
    status, message = solution.status, solution.message
    if not verification.met:
        config, joint = verification.worst
        status = "not_verified"
        message = (
            f"re-analysis misses the requirement at configuration {config}, joint {joint} "
            f"(relative margin {verification.worst_margin:.3g})"
        )
    manifest.update(
        status=status,
        message=message,
        verified=bool(verification.met),
        worst_relative_margin=verification.worst_margin,
        total_time_s=time.perf_counter() - started,
    )
    if spec.compare_with_scale is not None:
        scale = np.asarray(spec.compare_with_scale, dtype=float)
        designs = {
            "base": robot,
            "scaled": robot.with_torque_scale(scale),
            "optimal": design,
        }
        reference = solution.levels if reference_levels is None else reference_levels
        comparison = compare_designs(designs, q, reference, weights=weights)
        tables["comparison"] = comparison
        manifest["comparison"] = comparison.to_dict(orient="records")
    if "pareto" in tables:
        manifest["pareto"] = tables["pareto"].to_dict(orient="records")
    table = _table(
        robot,
        solution.torque_bound,
        gear,
        rotors,
        binding,
        cost,
        caps,
        lower_bounds,
        masses,
        spec,
        verification.margin,
        limited,
    )
    return SizingResult(
        status, design, solution.torque_bound, gear, rotors, masses, binding, solution.objective,
        solution.scale, table, manifest, message, None, None, verification, tables,
    )  # fmt: skip


def _table(
    robot: RobotDescription,
    bound: FloatArray,
    gear: FloatArray,
    rotors: FloatArray,
    binding: np.ndarray,
    cost: FloatArray,
    caps: FloatArray,
    lower_bounds: FloatArray,
    masses: FloatArray,
    spec: SizingSpec,
    margin: FloatArray | None,
    limited: np.ndarray,
) -> pd.DataFrame:
    n = robot.dof
    tolerance = spec.binding_tolerance
    group = np.zeros(n, dtype=int)
    for index, joints in enumerate(spec.shared_motors, 1):
        group[[j - 1 for j in joints]] = index
    nominal = baseline_bounds(robot)
    return pd.DataFrame(
        {
            "joint": np.arange(1, n + 1),
            "torque_bound [N*m]": bound,
            "motor_torque_bound [N*m]": bound / np.abs(gear),
            "gear_ratio [-]": gear,
            "rotor_inertia [kg*m^2]": rotors,
            "binding_configs": binding,
            "cost": cost,
            "motor_mass [kg]": masses,
            "cap [N*m]": np.where(np.isfinite(caps), caps, np.nan),
            "lower_bound [N*m]": np.where(lower_bounds > 0, lower_bounds, np.nan),
            "at_cap": np.isfinite(caps) & (bound >= caps * (1 - tolerance)),
            "at_lower_bound": ((lower_bounds > 0) & (bound <= lower_bounds * (1 + tolerance)))
            | ((spec.objective == "max_scale") & (bound <= nominal * (1 + tolerance))),
            "at_variable_limit": limited,
            "shared_motor_group": group,
            "nominal_torque_bound [N*m]": nominal,
            "added_torque [N*m]": bound - nominal,
            "worst_margin [-]": np.full(n, np.nan) if margin is None else np.min(margin, axis=0),
        }
    )
