"""The result of a catalogue selection: its run.json entries, the selected robot re-analysed
with each joint carrying its part's ratings, and the bill of materials as the table of record
(both the tip-to-base and the coupled search)."""

from __future__ import annotations

from dataclasses import replace
from typing import TYPE_CHECKING

import numpy as np

from isodesign.arrays import FloatArray
from isodesign.description.robot import RobotDescription
from isodesign.sizing.catalogue.parts import Catalogue, Part
from isodesign.sizing.catalogue.ratings import RatingUse
from isodesign.sizing.catalogue.search import SearchOutcome
from isodesign.sizing.outcome.result import MotorChoice, SizingResult
from isodesign.sizing.outcome.solution import SizingSolution
from isodesign.sizing.problem import SizingProblem

if TYPE_CHECKING:
    from isodesign.duty.trajectory import Trajectory


def carried_masses(parts: list[Part], carries_masses: bool) -> FloatArray:
    """(n,) mass on each link [kg]: link i carries drive i+1 (the last link nothing)."""
    n = len(parts)
    if not carries_masses:
        return np.zeros(n)
    return np.array([p.mass for p in parts[1:]] + [0.0])


def catalogue_manifest(
    problem: SizingProblem,
    catalogue: Catalogue,
    allowed: list[np.ndarray],
    solver: str,
    ratings: RatingUse,
    cycles: tuple[Trajectory, ...] = (),
) -> dict[str, object]:
    """The selection's entries of run.json before the search (after ``sizing.exclude``)."""
    manifest = problem.manifest("catalogue", solver)
    manifest.update(
        catalogue=list(catalogue.files),
        parts=len(catalogue.parts),
        motors_in_links=problem.spec.motors_in_links,
        service_factors=ratings.factors(),
        holding=ratings.holding,
        duty_cycles=[c.name for c in cycles],
        ineligible_parts=ratings.ineligible(catalogue.parts),
        combinations=float(np.prod([float(a.size) for a in allowed])),
    )
    return manifest


def selected_result(
    problem: SizingProblem,
    chosen: list[Part],
    outcome: SearchOutcome,
    speeds: FloatArray,
    manifest: dict[str, object],
    ratings: RatingUse,
    cycles: tuple[Trajectory, ...] = (),
    *,
    started: float,
    search_time: float,
) -> SizingResult:
    """The result of the selection ``chosen`` found in ``search_time`` [s]: the selected robot
    re-analysed, with its bill of materials as the table of record."""
    from isodesign.sizing.catalogue.bom import bill_of_materials

    levels, carries = problem.levels, not problem.spec.motors_in_links
    solution = SizingSolution(
        status="optimal",
        torque_bound=ratings.peak(chosen),
        levels=levels,
        objective=outcome.objective,
        iterations=outcome.nodes,
        solve_time=search_time,
        wall_time=search_time,
        message=f"exact selection over {manifest['combinations']:.3g} combinations "
        f"({outcome.nodes} partial selections expanded)",
    )
    motors = MotorChoice(
        gear_ratio=np.array([p.gear_ratio for p in chosen]),
        rotor_inertia=np.array([p.rotor_inertia for p in chosen]),
        carried_mass=carried_masses(chosen, carries),
        motor_mass=np.array([p.mass for p in chosen]),
    )
    result = SizingResult.from_solution(
        problem, solution, manifest=manifest, started=started, motors=motors
    )
    if result.robot is None:
        return result
    robot = rated_robot(result.robot, chosen, ratings)
    result = replace(result, robot=robot)
    tables, totals = bill_of_materials(
        robot, problem.q, levels, problem.weights, chosen, speeds, problem.config_ids,
        ratings, cycles, problem.friction,
    )  # fmt: skip
    result.tables.update(tables)
    result.manifest.update(totals)
    # bom.csv is the table of record: the convex sizing.csv's cost, caps and lower bounds mean
    # nothing for a choice among parts, so a selection writes none
    return replace(result, sizing_table=None)


def rated_robot(
    robot: RobotDescription, chosen: list[Part], ratings: RatingUse
) -> RobotDescription:
    """``robot`` with each joint's actuator carrying the ratings of its selected part."""
    joints = tuple(
        replace(joint, actuator=replace(joint.actuator, ratings=ratings.actuator_ratings(part)))
        for joint, part in zip(robot.joints, chosen, strict=True)
    )
    return replace(robot, joints=joints)
