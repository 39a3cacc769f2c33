"""A sizing problem: the study's ``sizing:`` block applied to a robot and its configurations.

Every method reads the same :class:`SizingProblem`: per-joint costs, caps and lower bounds as
arrays (no cap: ``inf``; no lower bound: 0), shared-motor groups numbered from 0, the robot's
own bounds and the requirement levels.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from isodesign.arrays import FloatArray
from isodesign.description.robot import RobotDescription
from isodesign.errors import ConfigError
from isodesign.sizing.coefficients import RequirementLevels
from isodesign.sizing.design import baseline_bounds
from isodesign.sizing.sizing_block import SizingSpec

if TYPE_CHECKING:
    from isodesign.duty.torques import JointFriction
    from isodesign.duty.trajectory import Trajectory


def requirement_levels(spec: SizingSpec) -> RequirementLevels:
    """The ``requirements`` of ``spec`` as :class:`RequirementLevels`."""
    r = spec.requirements
    return RequirementLevels(r.a_iso, r.b_iso, r.e_max, r.f_iso, r.m_iso)


def _payload_mass(robot: RobotDescription) -> float:
    return 0.0 if robot.payload is None else float(robot.payload.mass)


def _named_robots(
    spec: SizingSpec, robot: RobotDescription, robots: dict[str, RobotDescription]
) -> tuple[tuple[str, RobotDescription], ...]:
    """The robots of the variants ``spec.variants`` names, in its order, checked against
    ``robot``: the same joints, bounds and task (tool and payload may differ)."""
    named = []
    for index, name in enumerate(spec.variants or (), 1):
        variant = robots.get(name)
        if variant is None:
            known = ", ".join(sorted(robots)) or "none"
            raise ConfigError(
                f"unknown variant {name!r} (variants: {known})", key=f"sizing.variants.{index}"
            )
        if variant.dof != robot.dof or str(variant.task) != str(robot.task):
            raise ConfigError(
                f"variant {name!r} analyses another task or arm; one design covers variants "
                "that differ by tool and payload only",
                key=f"sizing.variants.{index}",
            )
        named.append((name, variant))
    return tuple(named)


def joint_values(values: FloatArray | list | None, n: int, default: float) -> FloatArray:
    """(n,) floats from an optional per-joint list whose None / NaN entries mean ``default``."""
    if values is None:
        return np.full(n, default)
    array = np.array([default if v is None else v for v in values], dtype=float)
    array[np.isnan(array)] = default
    return array


@dataclass(frozen=True, eq=False, kw_only=True)
class SizingProblem:
    """What a sizing method solves.

    Attributes:
        spec: The validated ``sizing:`` block.
        robot: The robot as the study sets it up (tool, gravity, payload applied).
        q: (N, n) configurations [rad].
        levels: The requirements met together at every configuration.
        weights: Velocity weights ``W`` (the spec's, else the study's; identity if None).
        cost: (n,) cost per N*m of joint-side bound.
        caps: (n,) largest allowed bound [N*m] (``inf``: no cap).
        lower_bounds: (n,) smallest allowed bound [N*m] (0: none).
        shared_motors: Groups of 0-based joints that use one motor type.
        baseline: (n,) the robot's own symmetric bounds [N*m].
        study_dir: The study's folder (files the spec names are relative to it).
        config_ids: (N,) the study's ``config_id`` of each configuration (messages and tables
            name configurations by it).
        excluded_ids: The ``config_id`` of the configurations ``sizing.exclude`` left out.
        duty_cycles: Cycles every drive must carry within its ratings (method catalogue).
        friction: Per-joint friction along those cycles (None: none).
        variant_robots: ``(name, robot)`` of each study variant ``sizing.variants`` names, all
            met by one design (empty: ``robot`` alone).
    """

    spec: SizingSpec
    robot: RobotDescription
    q: FloatArray
    levels: RequirementLevels
    weights: FloatArray | None
    cost: FloatArray
    caps: FloatArray
    lower_bounds: FloatArray
    shared_motors: tuple[tuple[int, ...], ...]
    baseline: FloatArray
    study_dir: Path | None = None
    config_ids: np.ndarray
    excluded_ids: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    duty_cycles: tuple[Trajectory, ...] = ()
    friction: JointFriction | None = None
    variant_robots: tuple[tuple[str, RobotDescription], ...] = ()

    @classmethod
    def from_spec(
        cls,
        spec: SizingSpec,
        robot: RobotDescription,
        q: FloatArray,
        *,
        weights: FloatArray | None = None,
        study_dir: str | Path | None = None,
        config_ids: np.ndarray | None = None,
        variant_robots: dict[str, RobotDescription] | None = None,
    ) -> SizingProblem:
        """Check ``spec`` against ``robot`` and ``q`` and build the problem.

        ``variant_robots``: the robot of every variant ``spec.variants`` names.

        Raises:
            ConfigError: A per-joint list of ``spec``, or ``q``, does not fit the robot, or a
                variant ``spec.variants`` names is not among ``variant_robots``.
        """
        configurations = np.atleast_2d(np.asarray(q, dtype=float))
        if configurations.shape[1] != robot.dof:
            raise ConfigError(
                f"q has {configurations.shape[1]} columns, the robot {robot.dof} joints", key="q"
            )
        spec.check_dof(robot.dof)
        n, count = robot.dof, configurations.shape[0]
        ids = np.arange(count) if config_ids is None else np.asarray(config_ids, dtype=np.int64)
        if ids.shape != (count,):
            raise ConfigError(f"{ids.size} config ids for {count} configurations", key="config_ids")
        return cls(
            spec=spec,
            robot=robot,
            q=configurations,
            levels=requirement_levels(spec),
            weights=weights
            if spec.velocity_weights is None
            else np.asarray(spec.velocity_weights, dtype=float),
            cost=joint_values(spec.cost, n, 1.0),
            caps=joint_values(spec.caps, n, np.inf),
            lower_bounds=joint_values(spec.lower_bounds, n, 0.0),
            shared_motors=tuple(tuple(j - 1 for j in g) for g in spec.shared_motors),
            baseline=baseline_bounds(robot),
            study_dir=None if study_dir is None else Path(study_dir),
            config_ids=ids,
            variant_robots=_named_robots(spec, robot, variant_robots or {}),
        )

    def covered_robots(self) -> tuple[tuple[str | None, RobotDescription], ...]:
        """``(variant, robot)`` of every robot the design must serve (variant None: the study's
        own robot)."""
        return self.variant_robots or ((None, self.robot),)

    def rows_of_every_robot(self) -> SizingProblem:
        """The problem with its configurations repeated once per covered robot, in the order
        of :meth:`covered_robots` (the rows of stacked coefficients keep their config ids)."""
        count = len(self.covered_robots())
        if count == 1:
            return self
        return replace(
            self, q=np.tile(self.q, (count, 1)), config_ids=np.tile(self.config_ids, count)
        )

    def sized_for(self) -> dict[str, object]:
        """What the sizing covered, for run.json: the variants' names (None: the study's own
        robot), and per robot its tool [m] and payload mass [kg]."""
        return {
            "variants": None if not self.variant_robots else [n for n, _ in self.variant_robots],
            "robots": [
                {"variant": name, "tool": robot.tool.tolist(), "payload_kg": _payload_mass(robot)}
                for name, robot in self.covered_robots()
            ],
        }

    @property
    def dof(self) -> int:
        return self.robot.dof

    def motor_speed_limits(self) -> FloatArray:
        """(n,) motor speed limits [rad/s] (inf where unknown): the spec's, else the robot's."""
        setting = self.spec.nlp.motor_speed_max
        if setting is None:
            values = [j.actuator.motor_speed_max for j in self.robot.joints]
        elif isinstance(setting, list):
            values = list(setting)
        else:
            values = [setting] * self.dof
        return np.array([np.inf if v is None else float(v) for v in values])

    def index_of(self, config_id: int) -> int:
        """The row of ``q`` of the configuration named ``config_id``."""
        return int(np.flatnonzero(self.config_ids == config_id)[0])

    def excluding(self, conditioning: FloatArray) -> tuple[SizingProblem, np.ndarray]:
        """The problem without the configurations ``sizing.exclude`` leaves out, and the mask of
        those kept, from (N,) ``sigma_min / sigma_max`` of J."""
        keep = np.ones(self.q.shape[0], dtype=bool)
        if self.spec.exclude is not None:
            with np.errstate(divide="ignore"):
                kappa = np.where(conditioning > 0, 1.0 / conditioning, np.inf)
            keep = kappa <= self.spec.exclude.kappa_J_above
        if np.all(keep):
            return self, keep
        if not np.any(keep):
            raise ConfigError(
                f"leaves out all {keep.size} configurations (the smallest kappa(J) is "
                f"{float(np.min(kappa)):.4g})",
                key="sizing.exclude.kappa_J_above",
            )
        return (
            replace(
                self,
                q=self.q[keep],
                config_ids=self.config_ids[keep],
                excluded_ids=np.concatenate([self.excluded_ids, self.config_ids[~keep]]),
            ),
            keep,
        )

    def budget(self) -> tuple[float, FloatArray]:
        """The ``max_scale`` budget and the per-joint weights it is spent with (ones: torque)."""
        budget = self.spec.budget
        assert budget is not None
        weights = self.cost if budget.kind == "cost" else np.ones(self.dof)
        if budget.amount is not None:
            return float(budget.amount), weights
        scale = np.asarray(budget.match_scale, dtype=float)
        return float(weights @ (self.baseline * (scale - 1.0))), weights

    def manifest(self, method: str, solver: str) -> dict[str, object]:
        """The problem's entries of run.json."""
        levels = self.levels
        data: dict[str, object] = {
            "method": method,
            "objective": self.spec.objective,
            "solver": solver,
            "requirements": {
                "a_iso": levels.a,
                "b_iso": levels.b,
                "e_max": levels.e,
                **({"f_iso": levels.f, "m_iso": levels.m} if levels.wrench else {}),
            },
            "configurations": int(self.q.shape[0]),
            "caps": [None if not np.isfinite(c) else float(c) for c in self.caps],
            "sized_for": self.sized_for(),
        }
        if self.spec.exclude is not None:
            data["excluded"] = {
                "kappa_J_above": self.spec.exclude.kappa_J_above,
                "count": int(self.excluded_ids.size),
                "config_ids": [int(i) for i in self.excluded_ids],
            }
        return data
