"""A workspace block solved: targets in the region, IK from several seeds each, distinct solutions.

Targets are drawn from a generator seeded by ``(seed, 0)``; the IK seeds of round ``r`` by
``(seed, r + 1)``. A target no seed reaches gets one more round of as many fresh seeds before
it is reported unreachable. For an arm with more joints than the task needs (a 7-joint arm, or a
cone that leaves the tool free to tilt and spin) the free motion is settled by the seed: each
iteration takes the least-norm step, so a seed converges to a nearby solution and distinct
seeds give distinct postures; ``solutions: one`` with ``nearest_to`` keeps the one found nearest
a preferred posture (nearest among those found, not an optimum over the whole family).
"""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np

from isodesign.arrays import FloatArray
from isodesign.description.robot import RobotDescription
from isodesign.description.units import UnitWarning, check_lengths, degrees_hint
from isodesign.errors import ConfigError
from isodesign.workspace.ik import JointWindow, solve_batch
from isodesign.workspace.kinematics import ChainKinematics
from isodesign.workspace.orientation import OrientationGoal, orientation_goal
from isodesign.workspace.regions import BoxRegion, CylinderRegion, grid_region, sample_region
from isodesign.workspace.result import WorkspaceSolutions
from isodesign.workspace.solutions import distinct, nearest
from isodesign.workspace.spec import IKOptions, WorkspaceConfigurations

RETRY_ROUNDS = 1
"""Extra rounds of fresh seeds for targets that no seed of the first round reached."""


def workspace_targets(
    spec: WorkspaceConfigurations, *, file: str | Path | None = None, key: str = "configurations"
) -> FloatArray:
    """(T, 3) target positions [m] of a validated workspace block."""
    shape = spec.region.shape
    _warn_millimetres(spec, file, key)
    if spec.count is not None:
        return sample_region(shape, spec.count, np.random.default_rng([spec.seed, 0]))
    assert spec.resolution is not None
    try:
        return grid_region(shape, spec.resolution, key=f"{key}.resolution")
    except ConfigError as error:
        raise ConfigError(error.detail, file=file, key=error.key) from None


def solve_workspace(
    robot: RobotDescription,
    spec: WorkspaceConfigurations,
    *,
    file: str | Path | None = None,
    key: str = "configurations",
) -> WorkspaceSolutions:
    """Joint configurations of ``robot`` reaching the targets of ``spec`` (see the module).

    Raises:
        ConfigError: ``ik.nearest_to`` of the wrong length, or a grid that is empty or too fine.
    """
    targets = workspace_targets(spec, file=file, key=key)
    goal = orientation_goal(spec.orientation, file=file, key=f"{key}.orientation")
    preferred = _preferred(robot, spec.ik, file, f"{key}.ik")
    chain = ChainKinematics.of(robot)
    limits = robot.joint_limits
    window = JointWindow(limits[:, 0], limits[:, 1], ~robot.prismatic)
    per_target: list[list[FloatArray]] = [[] for _ in range(targets.shape[0])]
    pending = np.arange(targets.shape[0])
    for round_ in range(1 + RETRY_ROUNDS):
        rng = np.random.default_rng([spec.seed, round_ + 1])
        seeds = window.seeds(rng, (pending.size, spec.ik.seeds)).reshape(-1, robot.dof)
        owner = np.repeat(pending, spec.ik.seeds)
        result = solve_batch(
            chain,
            goal,
            window,
            targets[owner],
            seeds,
            tolerance=spec.ik.tolerance,
            max_iterations=spec.ik.max_iterations,
        )
        for row in np.flatnonzero(result.converged):
            per_target[owner[row]].append(result.q[row])
        pending = np.array([t for t in pending if not per_target[t]], dtype=np.int64)
        if not pending.size:
            break
    return _collect(robot, goal, spec.ik, preferred, targets, per_target, chain)


def _collect(
    robot: RobotDescription,
    goal: OrientationGoal,
    ik: IKOptions,
    preferred: FloatArray | None,
    targets: FloatArray,
    per_target: list[list[FloatArray]],
    chain: ChainKinematics,
) -> WorkspaceSolutions:
    revolute = ~robot.prismatic
    rows, owners = [], []
    for target, found in enumerate(per_target):
        if not found:
            continue
        solutions = np.array(found)
        solutions = solutions[distinct(solutions, revolute)]
        if ik.solutions == "one":
            pick = 0 if preferred is None else nearest(solutions, preferred, revolute)
            solutions = solutions[pick : pick + 1]
        rows.append(solutions)
        owners.append(np.full(solutions.shape[0], target, dtype=np.int64))
    q = np.concatenate(rows) if rows else np.zeros((0, robot.dof))
    tool_axis = chain.poses(q).tool_axis if q.size else np.zeros((0, 3))
    choice = "every distinct solution" if ik.solutions == "all" else "one solution"
    if preferred is not None:
        choice += " (nearest the preferred posture)"
    method = (
        f"damped least squares from {ik.seeds} random seeds per target "
        f"(tolerance {ik.tolerance:g} m), {choice} per target; {goal.describe()}"
    )
    return WorkspaceSolutions(
        q=q,
        target_index=np.concatenate(owners) if owners else np.zeros(0, dtype=np.int64),
        targets=targets,
        tool_axis=tool_axis,
        unreachable=np.array(
            [t for t, found in enumerate(per_target) if not found], dtype=np.int64
        ),
        method=method,
    )


def _preferred(
    robot: RobotDescription, ik: IKOptions, file: str | Path | None, key: str
) -> FloatArray | None:
    if ik.nearest_to is None:
        return None
    if len(ik.nearest_to) != robot.dof:
        raise ConfigError(
            f"has {len(ik.nearest_to)} joint values, the robot {robot.name!r} has {robot.dof}",
            file=file,
            key=f"{key}.nearest_to",
        )
    values = np.array(ik.nearest_to, dtype=float)
    if ik.units == "deg":
        return robot.from_degrees(values)
    hint = degrees_hint(robot, values, f"write `units: deg` under {key}")
    if hint is not None:
        where = f"{file}: {key}.nearest_to" if file is not None else f"{key}.nearest_to"
        warnings.warn(f"{where}: {hint}", UnitWarning, stacklevel=3)
    return values


def _warn_millimetres(spec: WorkspaceConfigurations, file: str | Path | None, key: str) -> None:
    shape = spec.region.shape
    if isinstance(shape, BoxRegion):
        lengths = {"min": shape.min, "max": shape.max}
    elif isinstance(shape, CylinderRegion):
        lengths = {"centre": shape.centre, "radius": shape.radius, "height": shape.height}
    else:
        lengths = {"centre": shape.centre, "r_max": [shape.r_max]}
    if spec.resolution is not None:
        lengths["resolution"] = [spec.resolution]
    where = None if file is None else Path(file)
    for name, values in lengths.items():
        field = name if name == "resolution" else f"region.{spec.region.kind}.{name}"
        check_lengths(where, f"{key}.{field}", list(values))
