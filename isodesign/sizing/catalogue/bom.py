"""The bill of materials of a selection, its comparison with the continuous optimum, and the
diagnosis of an infeasible catalogue.

The required torques of the BOM come from a fresh analysis of the selected robot (its own
model evaluation, not the search's affine algebra). The continuous optimum is what the convex
sizing would give the same drive train (the selected inertias and masses held fixed) if torque
came in any size: without caps its LP separates by joint, and its optimum is each joint's worst
required torque (the tests check this against the LP solved by Clarabel).
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from isodesign.arrays import FloatArray
from isodesign.description.robot import RobotDescription
from isodesign.dynamics.spectra import eigenvalue_range
from isodesign.sizing.catalogue.joint_requirements import JointRows
from isodesign.sizing.catalogue.parts import Part
from isodesign.sizing.catalogue.search import SearchOutcome
from isodesign.sizing.coefficients import (
    RequirementLevels,
    requirement_coefficients,
    sizing_faces,
    with_wrench,
)
from isodesign.sizing.outcome.shortfall import RequirementTerms, face_terms

BOM_COLUMNS = (
    "joint",
    "part",
    "vendor",
    "gear_ratio [-]",
    "output_inertia [kg*m^2]",
    "torque_bound [N*m]",
    "required_torque [N*m]",
    "margin [-]",
    "driving_config",
    "max_joint_speed [rad/s]",
    "required_joint_speed [rad/s]",
    "mass [kg]",
    "cost",
    "source",
)


def bill_of_materials(
    design: RobotDescription,
    q: FloatArray,
    levels: RequirementLevels,
    weights: FloatArray | None,
    chosen: list[Part],
    speeds: FloatArray,
    config_ids: np.ndarray,
) -> tuple[dict[str, pd.DataFrame], dict[str, object]]:
    """The ``bom`` and ``comparison`` tables of the selected ``design``, and the totals.

    ``output_inertia``: each part's rotor inertia as the joint sees it (``ratio^2 J``), as in
    the catalogue's column of that name."""
    coefficients = with_wrench(
        requirement_coefficients(sizing_faces(design, q), weights), design, levels
    )
    required = coefficients.required_symmetric(levels)
    worst = np.max(required, axis=0)
    bound = np.array([p.torque_bound for p in chosen])
    n = len(chosen)
    bom = pd.DataFrame(
        {
            "joint": np.arange(1, n + 1),
            "part": [p.name for p in chosen],
            "vendor": [p.vendor for p in chosen],
            "gear_ratio [-]": [p.gear_ratio for p in chosen],
            "output_inertia [kg*m^2]": [p.reflected_inertia for p in chosen],
            "torque_bound [N*m]": bound,
            "required_torque [N*m]": worst,
            "margin [-]": bound / worst - 1.0,
            "driving_config": np.asarray(config_ids)[np.argmax(required, axis=0)],
            "max_joint_speed [rad/s]": [p.speed_limit for p in chosen],
            "required_joint_speed [rad/s]": speeds,
            "mass [kg]": [p.mass for p in chosen],
            "cost": [p.cost for p in chosen],
            "source": [p.source for p in chosen],
        },
        columns=list(BOM_COLUMNS),
    )
    comparison = pd.DataFrame(
        {
            "joint": np.arange(1, n + 1),
            "catalogue_torque [N*m]": bound,
            "continuous_torque [N*m]": worst,
            "excess_torque [N*m]": bound - worst,
        }
    )
    costs = [p.cost for p in chosen]
    totals: dict[str, object] = {
        "total_mass_kg": float(sum(p.mass for p in chosen)),
        "total_cost": float(sum(costs)) if all(math.isfinite(c) for c in costs) else None,
        "total_torque_bound_Nm": float(np.sum(bound)),
        "continuous_total_torque_Nm": float(np.sum(worst)),
    }
    return {"bom": bom, "comparison": comparison}, totals


def bom_text(bom: pd.DataFrame, totals: dict[str, object]) -> str:
    """The BOM as an aligned text table with its totals (terminal and report)."""
    shown = bom[
        [
            "joint",
            "part",
            "vendor",
            "gear_ratio [-]",
            "torque_bound [N*m]",
            "required_torque [N*m]",
            "margin [-]",
            "driving_config",
            "mass [kg]",
        ]
    ].copy()
    for column in ("gear_ratio [-]", "torque_bound [N*m]", "required_torque [N*m]", "mass [kg]"):
        shown[column] = [f"{v:.4g}" for v in shown[column]]
    shown["margin [-]"] = [f"{100 * v:+.1f} %" for v in shown["margin [-]"]]
    lines = [shown.to_string(index=False)]
    total = f"total: {totals['total_mass_kg']:.4g} kg"
    if totals.get("total_cost") is not None:
        total += f", cost {totals['total_cost']:.6g}"
    total += (
        f"; torque bounds {totals['total_torque_bound_Nm']:.5g} N*m against "
        f"{totals['continuous_total_torque_Nm']:.5g} N*m for the continuous optimum of the same "
        "drive train (what the catalogue's steps cost)"
    )
    lines.append(total)
    return "\n".join(lines)


def infeasible_message(
    outcome: SearchOutcome,
    rows: tuple[JointRows, ...],
    speeds: FloatArray,
    allowed: list[np.ndarray],
    parts: tuple[Part, ...],
    carries_masses: bool,
    config_ids: np.ndarray,
    fastest: np.ndarray,
) -> tuple[int, int | None, str]:
    """(0-based joint, configuration, message) of a proved-infeasible search: at the dead end,
    the allowed part closest to meeting the requirement and what it lacks (``fastest``: per
    joint, the row where the operational speed asks the most joint speed)."""
    assert outcome.dead_end is not None
    joint, beyond = outcome.dead_end
    candidates = [parts[i] for i in allowed[joint]]
    row = rows[joint]
    carried = np.array(beyond, dtype=float) if row.carried else np.zeros(0)
    if carried.size != row.carried:
        carried = np.zeros(row.carried)
    inertia = np.array([p.reflected_inertia for p in candidates])
    required = row.required(inertia, carried)  # (P, N)
    torque = np.array([p.torque_bound for p in candidates])
    relative = np.max(required, axis=1) / torque - 1.0
    speed_short = speeds[joint] / np.array([p.speed_limit for p in candidates]) - 1.0
    shortfall = np.maximum(relative, speed_short)
    best = int(np.argmin(shortfall))
    part = candidates[best]
    worst = int(np.argmax(required[best]))
    config = int(config_ids[worst])
    context = ""
    if beyond and carries_masses:
        context = f" with {', '.join(f'{m:g}' for m in beyond)} kg carried beyond it"
    message = (
        f"no combination of the allowed parts meets the requirements: joint {joint + 1}"
        f"{context} fails with every part; the closest, {part.name}, "
    )
    if relative[best] >= speed_short[best]:
        need = float(required[best, worst])
        terms = _part_terms(row, inertia[best], carried, worst).text()
        message += (
            f"needs {need:.4g} N*m at configuration {config}, {terms}, and gives "
            f"{part.torque_bound:.4g} N*m (short by {need - part.torque_bound:.4g} N*m, "
            f"{100 * relative[best]:.1f} %)"
        )
        return joint, config, message
    fast = int(config_ids[fastest[joint]])
    message += (
        f"reaches {part.speed_limit:.4g} rad/s but the operational speed needs "
        f"{speeds[joint]:.4g} rad/s at joint {joint + 1} at configuration {fast}, driven by speed"
    )
    if relative[best] > 0:
        message += f", and is short of torque at configuration {config} too"
    return joint, fast, message


def _part_terms(
    row: JointRows, inertia: float, carried: FloatArray, config: int
) -> RequirementTerms:
    """The acceleration, speed and gravity torques of ``row``'s requirement at row ``config``
    with a drive of reflected ``inertia`` [kg*m^2] and the ``carried`` masses beyond it."""
    acceleration, gravity = row.static_terms(np.array([inertia]), carried)
    e2 = row.levels.e2
    lowest, highest = eigenvalue_range(row.forms(np.array([inertia]), carried, np.array([config])))
    return face_terms(
        float(acceleration[0, config]),
        e2 * max(float(highest[0]), 0.0),
        e2 * max(-float(lowest[0]), 0.0),
        float(gravity[config]),
    )
