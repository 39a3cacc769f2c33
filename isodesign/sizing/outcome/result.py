"""The result of a sizing run: the solution re-verified by re-analysis, with its tables."""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from functools import cached_property
from typing import TYPE_CHECKING, Any

import numpy as np

from isodesign.analysis.faces import Faces
from isodesign.arrays import FloatArray
from isodesign.description.robot import RobotDescription
from isodesign.sizing.coefficients import RequirementCoefficients, RequirementLevels
from isodesign.sizing.design import NEGLIGIBLE_MASS, sized_robot
from isodesign.sizing.outcome.bound_checks import beyond_any_drive, check_positive_bounds
from isodesign.sizing.outcome.comparison import compare_designs
from isodesign.sizing.outcome.drivers import Drivers, dominance_warning, driving_configurations
from isodesign.sizing.outcome.rated_need import rated_columns, with_rated_columns
from isodesign.sizing.outcome.shortfall import with_joint_values
from isodesign.sizing.outcome.singular import singular_joint
from isodesign.sizing.outcome.sizing_table import SizingTable, design_table
from isodesign.sizing.outcome.solution import FOUND, SizingSolution
from isodesign.sizing.outcome.verify import Verification, verify_design, worst_of
from isodesign.sizing.problem import SizingProblem

if TYPE_CHECKING:  # pandas is imported for an extra table or when a table is read as a frame
    import pandas as pd


@dataclass(frozen=True, eq=False, kw_only=True)
class MotorChoice:
    """What the NLP chose besides the bounds (None fields: the robot's own).

    Attributes:
        gear_ratio: (n,) gear ratios [-] (signs of the robot's applied).
        rotor_inertia: (n,) motor-side rotor inertias [kg*m^2].
        carried_mass: (n,) mass added to link i at joint i+1's origin [kg].
        motor_mass: (n,) motor masses [kg].
        at_variable_limit: (n,) joints whose motor torque or gear ratio sits at its range limit.
    """

    gear_ratio: FloatArray | None = None
    rotor_inertia: FloatArray | None = None
    carried_mass: FloatArray | None = None
    motor_mass: FloatArray | None = None
    at_variable_limit: np.ndarray | None = None

    def drive_train(
        self, robot: RobotDescription
    ) -> tuple[FloatArray, FloatArray, FloatArray, np.ndarray]:
        """(n,) gear ratios [-] (with the robot's signs), rotor inertias [kg*m^2], motor masses
        [kg] (NaN where not sized) and the joints at a variable limit, the robot's own where
        not chosen."""
        n = robot.dof
        gear = (
            robot.gear_ratios
            if self.gear_ratio is None
            else np.sign(robot.gear_ratios) * np.abs(self.gear_ratio)
        )
        rotors = robot.rotor_inertias if self.rotor_inertia is None else self.rotor_inertia
        masses = np.full(n, np.nan) if self.motor_mass is None else self.motor_mass
        limited = np.zeros(n, bool) if self.at_variable_limit is None else self.at_variable_limit
        return gear, rotors, masses, limited


@dataclass(frozen=True, eq=False, kw_only=True)
class SizingResult:
    """A sized design, or why there is none.

    Attributes:
        status: ``optimal``, ``optimal_inaccurate``, ``infeasible`` (proven), ``solver_error``
            or ``not_verified`` (a solution whose re-analysis misses a requirement).
        robot: The sized robot (symmetric bounds, new rotors, gears and carried motor masses);
            None without a solution.
        torque_bound: (n,) joint-side symmetric bounds [N*m] (NaN without a solution).
        gear_ratio: (n,) gear ratios [-] (signs of the robot's).
        rotor_inertia: (n,) motor-side rotor inertias [kg*m^2].
        motor_mass: (n,) motor masses [kg] (NaN unless the NLP sized them).
        binding_config_count: (n,) how many configurations bind each joint (its requirement
            within ``binding_tolerance`` of the bound there).
        objective: The optimal objective (cost, scale ``t`` or motor mass [kg]).
        scale: The requirement scale ``t`` of ``max_scale`` (None otherwise).
        sizing_table: ``sizing.csv`` (one row per joint); None without a design and for a
            catalogue selection (its table is ``bom.csv``). :attr:`table` is it as a DataFrame.
        manifest: Plain data for run.json (objective, solver, status, iterations, times, ...).
        message: Human-readable outcome.
        limiting_joint: 1-based joint responsible for infeasibility, if known.
        limiting_config: 0-based configuration responsible for infeasibility, if known.
        verification: The re-analysis of the sized design (None without a solution).
        tables: Extra tables by name (``pareto``, ``comparison``).
        drivers: Per joint, the configuration that sets its bound (None without a solution).
        warnings: What the designer should know (near-singular configurations dominating).
    """

    status: str
    robot: RobotDescription | None
    torque_bound: FloatArray
    gear_ratio: FloatArray
    rotor_inertia: FloatArray
    motor_mass: FloatArray
    binding_config_count: np.ndarray
    objective: float
    scale: float | None
    sizing_table: SizingTable | None
    manifest: dict[str, object]
    message: str = ""
    limiting_joint: int | None = None
    limiting_config: int | None = None
    verification: Verification | None = None
    tables: dict[str, pd.DataFrame] = field(default_factory=dict)
    drivers: Drivers | None = None
    warnings: tuple[str, ...] = ()

    @property
    def found(self) -> bool:
        return self.status in FOUND

    @cached_property
    def table(self) -> pd.DataFrame | None:
        """``sizing.csv`` as a DataFrame (imports pandas); None without one."""
        return None if self.sizing_table is None else self.sizing_table.frame

    @classmethod
    def from_solution(
        cls,
        problem: SizingProblem,
        solution: SizingSolution,
        *,
        manifest: dict[str, object],
        started: float,
        tables: dict[str, pd.DataFrame] | None = None,
        motors: MotorChoice | None = None,
        reference_levels: RequirementLevels | None = None,
        known: tuple[Faces, RequirementCoefficients] | None = None,
    ) -> SizingResult:
        """Re-verify ``solution`` by re-analysis, count binding configurations, build tables.

        Args:
            problem: The problem solved.
            solution: The method's solution.
            manifest: The method's entries of run.json.
            started: ``time.perf_counter()`` when the sizing began.
            tables: Extra tables (``pareto`` ...), completed here with ``comparison``.
            motors: The NLP's motors and gears (None: the robot's own).
            reference_levels: The levels the comparison table scales (default the solution's).
            known: The terms and coefficients at ``problem.q`` with the robot's own inertias,
                reused by the re-verification when the design keeps them (``motors`` None).
        """
        motors = MotorChoice() if motors is None else motors
        train = motors.drive_train(problem.robot)
        gear, rotors, masses, _ = train
        solution = _with_joint_values(problem, _with_singular_joint(problem, solution))
        manifest = _solution_manifest(manifest, solution)
        tables = {} if tables is None else dict(tables)
        common: dict[str, Any] = {
            "torque_bound": solution.torque_bound,
            "gear_ratio": gear,
            "rotor_inertia": rotors,
            "motor_mass": masses,
            "objective": solution.objective,
            "scale": solution.scale,
            "tables": tables,
        }
        if not solution.found:
            manifest["total_time_s"] = time.perf_counter() - started
            return cls(
                status=solution.status,
                robot=None,
                binding_config_count=np.zeros(problem.dof, int),
                sizing_table=None,
                manifest=manifest,
                message=solution.message,
                limiting_joint=solution.limiting_joint,
                limiting_config=solution.limiting_config,
                **common,
            )
        design, verification = _sized_and_verified(problem, solution, motors, known)
        drivers, warnings, binding, status, message = _verdict(problem, solution, verification)
        manifest.update(
            status=status,
            message=message,
            verified=bool(verification.met),
            worst_relative_margin=verification.worst_margin,
            drivers=drivers.to_manifest(),
            warnings=list(warnings),
            total_time_s=time.perf_counter() - started,
        )
        reference = solution.levels if reference_levels is None else reference_levels
        _add_extra_tables(problem, design, reference, tables, manifest)
        return cls(
            status=status,
            robot=design,
            binding_config_count=binding,
            sizing_table=_design_table(
                problem, solution, train, binding, verification, drivers, design, motors
            ),
            manifest=manifest,
            message=message,
            verification=verification,
            drivers=drivers,
            warnings=warnings,
            **common,
        )


def _with_singular_joint(problem: SizingProblem, solution: SizingSolution) -> SizingSolution:
    """``solution``, naming the joint a singular configuration overloads first when the
    method found the configuration but not the joint."""
    if solution.found or solution.limiting_joint is not None or "singular" not in solution.message:
        return solution
    assert solution.limiting_config is not None
    q = problem.q[problem.index_of(solution.limiting_config)]
    joint = singular_joint(problem.robot, q)
    return replace(
        solution,
        limiting_joint=joint,
        message=f"{solution.message}; joint {joint} would need unbounded torque first",
    )


def _joint_values(problem: SizingProblem) -> Callable[[int], str | None]:
    """The joint values of a config_id of ``problem`` as text (None: not one of its)."""

    def values(config: int) -> str | None:
        if not np.any(problem.config_ids == config):
            return None
        return problem.robot.describe_configuration(problem.q[problem.index_of(config)])

    return values


def _with_joint_values(problem: SizingProblem, solution: SizingSolution) -> SizingSolution:
    """``solution`` whose message gives the joint values of the configurations it names."""
    if solution.found:
        return solution
    return replace(solution, message=with_joint_values(solution.message, _joint_values(problem)))


def _solution_manifest(manifest: dict[str, object], solution: SizingSolution) -> dict[str, object]:
    """The method's entries of run.json with the solution's."""
    return {
        **manifest,
        **solution.details,
        "status": solution.status,
        "objective_value": float(solution.objective) if np.isfinite(solution.objective) else None,
        "scale": solution.scale,
        "iterations": solution.iterations,
        "solve_time_s": solution.solve_time,
        "message": solution.message,
        "limiting_joint": solution.limiting_joint,
        "limiting_config": solution.limiting_config,
    }


def _verdict(
    problem: SizingProblem, solution: SizingSolution, verification: Verification
) -> tuple[Drivers, tuple[str, ...], np.ndarray, str, str]:
    """What the re-analysis says of a design: its drivers, warnings, (n,) binding counts, and
    the status and message (``not_verified`` where it misses a requirement)."""
    drivers = driving_configurations(
        verification.required, verification.conditioning, problem.config_ids
    )
    exclude = problem.spec.exclude
    warning = dominance_warning(drivers, None if exclude is None else exclude.kappa_J_above)
    warnings: tuple[str, ...] = () if warning is None else (warning,)
    implausible = beyond_any_drive(solution.torque_bound, problem.robot.prismatic)
    warnings += () if implausible is None else (implausible,)
    binding = np.sum(verification.margin <= problem.spec.binding_tolerance, axis=0).astype(int)
    if verification.met:
        return drivers, warnings, binding, solution.status, solution.message
    row, joint = verification.worst
    config = int(problem.config_ids[row])
    message = with_joint_values(
        f"re-analysis misses the requirement at configuration {config}, joint {joint} "
        f"(relative margin {verification.worst_margin:.3g})",
        _joint_values(problem),
    )
    return drivers, warnings, binding, "not_verified", message


def _sized_and_verified(
    problem: SizingProblem,
    solution: SizingSolution,
    motors: MotorChoice,
    known: tuple[Faces, RequirementCoefficients] | None,
) -> tuple[RobotDescription, Verification]:
    """The sized robot (on the first robot it covers) and its re-analysis on every robot it
    covers (reusing ``known`` when there is one robot and the inertias are its own)."""
    check_positive_bounds(solution.torque_bound, problem.spec.method)
    gear, rotors, _, _ = motors.drive_train(problem.robot)
    designs = [
        sized_robot(
            robot,
            torque_bound=solution.torque_bound,
            gear_ratio=gear,
            rotor_inertia=rotors,
            carried_mass=motors.carried_mass,
        )
        for _, robot in problem.covered_robots()
    ]
    reuse = known if motors.gear_ratio is None and motors.rotor_inertia is None else None
    verification = worst_of(
        [
            verify_design(design, problem.q, solution.levels, weights=problem.weights, known=reuse)
            for design in designs
        ]
    )
    design = designs[0]
    return design, verification


def _add_extra_tables(
    problem: SizingProblem,
    design: RobotDescription,
    reference: RequirementLevels,
    tables: dict[str, pd.DataFrame],
    manifest: dict[str, object],
) -> None:
    """Add the ``comparison`` table (the robot as it is, with ``compare_with_scale`` bounds,
    and the sized design at the ``reference`` levels) when asked for, and record the extra
    tables in ``manifest``."""
    if problem.spec.compare_with_scale is not None:
        robot = problem.robot
        scale = np.asarray(problem.spec.compare_with_scale, dtype=float)
        designs = {"base": robot, "scaled": robot.with_torque_scale(scale), "optimal": design}
        comparison = compare_designs(designs, problem.q, reference, weights=problem.weights)
        tables["comparison"] = comparison
        manifest["comparison"] = comparison.to_dict(orient="records")
    if "pareto" in tables:
        manifest["pareto"] = tables["pareto"].to_dict(orient="records")


def _design_table(
    problem: SizingProblem,
    solution: SizingSolution,
    drive_train: tuple[FloatArray, FloatArray, FloatArray, np.ndarray],
    binding: np.ndarray,
    verification: Verification,
    drivers: Drivers,
    design: RobotDescription,
    motors: MotorChoice,
) -> SizingTable:
    """``sizing.csv`` of a verified design (``design``: the sized robot), the rated torque it
    needs after the peak bounds."""
    gear, rotors, masses, limited = drive_train
    carried = np.zeros(problem.dof) if motors.carried_mass is None else motors.carried_mass
    rated = rated_columns(
        design, problem.q, problem.config_ids, problem.duty_cycles, problem.friction
    )
    table = design_table(
        bound=solution.torque_bound,
        gear=gear,
        rotors=rotors,
        binding=binding,
        cost=problem.cost,
        caps=problem.caps,
        lower_bounds=problem.lower_bounds,
        masses=masses,
        link_masses=np.array([joint.inertial.mass for joint in design.joints]),
        carried=np.where(np.abs(carried) > NEGLIGIBLE_MASS, carried, 0.0),
        nominal=problem.baseline,
        groups=problem.shared_motors,
        margin=verification.margin,
        at_variable_limit=limited,
        above_nominal=problem.spec.budget is not None,
        tolerance=problem.spec.binding_tolerance,
        drivers=drivers,
        sized_for=";".join(name for name, _ in problem.variant_robots) or "study",
    )
    return with_rated_columns(table, rated)
