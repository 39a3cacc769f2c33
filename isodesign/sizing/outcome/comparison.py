"""Side-by-side isotropy of designs: the paper's "+15 %" against the optimal use of its budget."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from isodesign.arrays import FloatArray
from isodesign.description.robot import RobotDescription
from isodesign.sizing.coefficients import (
    RequirementLevels,
    requirement_coefficients,
    sizing_faces,
    with_wrench,
)

if TYPE_CHECKING:
    import pandas as pd


def achievable_scale(
    robot: RobotDescription,
    q: FloatArray,
    levels: RequirementLevels,
    weights: FloatArray | None = None,
) -> float:
    """The largest ``t`` such that ``levels.scaled(t)`` holds at every configuration of ``q``
    with the robot's own bounds (NaN if a configuration is singular)."""
    coefficients = with_wrench(
        requirement_coefficients(sizing_faces(robot, q), weights), robot, levels
    )
    if np.any(coefficients.singular):
        return float("nan")
    slack_upper = robot.torque_upper - coefficients.gravity
    slack_lower = -robot.torque_lower + coefficients.gravity
    with np.errstate(divide="ignore", invalid="ignore"):
        upper = np.where(
            coefficients.dynamic_upper(levels) > 0,
            slack_upper / coefficients.dynamic_upper(levels),
            np.inf,
        )
        lower = np.where(
            coefficients.dynamic_lower(levels) > 0,
            slack_lower / coefficients.dynamic_lower(levels),
            np.inf,
        )
    return float(max(np.min(np.minimum(upper, lower)), 0.0))


def compare_designs(
    designs: dict[str, RobotDescription],
    q: FloatArray,
    levels: RequirementLevels,
    *,
    weights: FloatArray | None = None,
    reference: str | None = None,
) -> pd.DataFrame:
    """One row per design: worst-case and median a, b, e_max over ``q``, the limiting joints at
    the worst configuration, condition numbers, the achievable requirement scale and the torque
    added over ``reference`` (the first design by default), with changes in percent."""
    import pandas as pd

    from isodesign.analysis.isotropy import isotropy

    names = list(designs)
    reference = names[0] if reference is None else reference
    base_bound = designs[reference].torque_upper
    rows = []
    for name in names:
        robot = designs[name]
        op = sizing_faces(robot, q)
        batch = isotropy(op, robot.torque_lower, robot.torque_upper, weights)
        row: dict[str, object] = {"design": name}
        for metric, unit in (("a_iso", "m/s^2"), ("b_iso", "rad/s^2"), ("e_max", "-")):
            values = np.asarray(getattr(batch, metric), dtype=float)
            worst = int(np.nanargmin(values))
            row[f"{metric}_min [{unit}]"] = float(values[worst])
            row[f"{metric}_median [{unit}]"] = float(np.nanmedian(values))
            joint_field = {
                "a_iso": "a_limit_joint",
                "b_iso": "b_limit_joint",
                "e_max": "e_limit_joint",
            }
            row[f"{metric}_limit_joint"] = int(getattr(batch, joint_field[metric])[worst])
        row["kappa_Ev_median [-]"] = float(np.nanmedian(batch.kappa_Ev))
        row["kappa_Ew_median [-]"] = float(np.nanmedian(batch.kappa_Ew))
        row["scale [-]"] = achievable_scale(robot, q, levels, weights)
        row["added_torque [N*m]"] = float(np.sum(robot.torque_upper - base_bound))
        for i, bound in enumerate(robot.torque_upper, 1):
            row[f"torque_bound_{i} [N*m]"] = float(bound)
        rows.append(row)
    table = pd.DataFrame(rows)
    for column in [
        c for c in table.columns if c.endswith(("_min [m/s^2]", "_min [rad/s^2]", "_min [-]"))
    ]:
        base = float(table.loc[table["design"] == reference, column].iloc[0])
        table[column.split(" ")[0] + "_change [%]"] = 100.0 * (table[column] / base - 1.0)
    return table
