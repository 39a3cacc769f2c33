"""The result of a sizing run and its tables (``sizing.csv`` and companions)."""

from __future__ import annotations

import os
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from isodesign.description.robot import FloatArray, RobotDescription
from isodesign.sizing.verify import Verification

FLOAT_FORMAT = "%.10g"
"""Float format of the written tables (fixed, so reruns are byte-identical)."""

SIZING_COLUMNS = (
    "joint",
    "torque_bound [N*m]",
    "motor_torque_bound [N*m]",
    "gear_ratio [-]",
    "rotor_inertia [kg*m^2]",
    "binding_configs",
)
"""The leading columns of ``sizing.csv``; more follow."""


@dataclass(frozen=True, eq=False)
class SizingResult:
    """A sized design, or why there is none.

    Attributes:
        status: ``optimal``, ``optimal_inaccurate``, ``infeasible``, ``solver_error`` or
            ``not_verified`` (a solution whose re-analysis misses a requirement).
        robot: The sized robot (symmetric bounds, new rotors, gears and carried motor masses);
            None without a solution.
        torque_bound: (n,) joint-side symmetric bounds [N*m] (NaN without a solution).
        gear_ratio: (n,) gear ratios [-] (signs of the robot's).
        rotor_inertia: (n,) motor-side rotor inertias [kg*m^2].
        motor_mass: (n,) motor masses [kg] (NaN unless the NLP sized them).
        binding_configs: (n,) configurations at which each joint's requirement is active.
        objective: The optimal objective (cost, scale ``t`` or motor mass [kg]).
        scale: The requirement scale ``t`` of ``max_scale`` (None otherwise).
        table: ``sizing.csv`` as a DataFrame (one row per joint).
        manifest: Plain data for run.json (objective, solver, status, iterations, times, ...).
        message: Human-readable outcome.
        limiting_joint: 1-based joint responsible for infeasibility, if known.
        limiting_config: 0-based configuration responsible for infeasibility, if known.
        verification: The re-analysis of the sized design (None without a solution).
        tables: Extra tables by name (``pareto``, ``comparison``).
    """

    status: str
    robot: RobotDescription | None
    torque_bound: FloatArray
    gear_ratio: FloatArray
    rotor_inertia: FloatArray
    motor_mass: FloatArray
    binding_configs: np.ndarray
    objective: float
    scale: float | None
    table: pd.DataFrame
    manifest: dict[str, object]
    message: str = ""
    limiting_joint: int | None = None
    limiting_config: int | None = None
    verification: Verification | None = None
    tables: dict[str, pd.DataFrame] = field(default_factory=dict)

    @property
    def found(self) -> bool:
        return self.status in ("optimal", "optimal_inaccurate")


def _atomic_csv(frame: pd.DataFrame, path: Path) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(handle, "w", newline="") as stream:
            frame.to_csv(stream, index=False, float_format=FLOAT_FORMAT, lineterminator="\n")
        os.replace(temporary, path)
    except BaseException:
        Path(temporary).unlink(missing_ok=True)
        raise


def write_sizing_table(result: SizingResult, path: str | Path) -> Path:
    """Write ``result.table`` to ``path`` (atomically) and return the path."""
    target = Path(path)
    _atomic_csv(result.table, target)
    return target


def write_sizing_tables(result: SizingResult, out_dir: str | Path) -> list[Path]:
    """Write ``sizing.csv`` and ``sizing_<name>.csv`` for every extra table into ``out_dir``."""
    directory = Path(out_dir)
    written = [write_sizing_table(result, directory / "sizing.csv")]
    for name, frame in sorted(result.tables.items()):
        target = directory / f"sizing_{name}.csv"
        _atomic_csv(frame, target)
        written.append(target)
    return written
