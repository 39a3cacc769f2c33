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
from isodesign.sizing.catalogue.joint_requirements import JointRows
from isodesign.sizing.catalogue.parts import Part
from isodesign.sizing.catalogue.ratings import DATASHEET_RATINGS, RatingUse
from isodesign.sizing.catalogue.search import SearchOutcome
from isodesign.sizing.coefficients import (
    RequirementLevels,
    requirement_coefficients,
    sizing_faces,
)

BOM_COLUMNS = (
    "joint",
    "part",
    "vendor",
    "gear_ratio [-]",
    "output_inertia [kg*m^2]",
    "peak_required [N*m]",
    "repeated_peak_torque [N*m]",
    "peak_margin [-]",
    "peak_config",
    "holding_required [N*m]",
    "rated_torque [N*m]",
    "holding_margin [-]",
    "holding_config",
    "speed_required [rad/s]",
    "max_speed [rad/s]",
    "speed_margin [-]",
    "binding",
    "momentary_torque [N*m]",
    "average_torque_limit [N*m]",
    "mass [kg]",
    "cost",
    "source",
)
"""Per joint, for each check (the accelerations within the repeated peak, holding within the
rated torque, speed within the speed limit) the requirement, the rating, the margin ``rating /
service factor / required - 1`` and the configuration that sets the requirement; ``binding``
the required check of least margin."""

CHECKS = (
    ("peak", "repeated peak"),
    ("holding", "rated (holding)"),
    ("speed", "speed"),
)
"""The BOM's checks: column prefix and the rating each is met with, as the text names them."""


def _margin(allowed: FloatArray, required: FloatArray) -> FloatArray:
    """``allowed / required - 1``, NaN where nothing is required."""
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(required > 0, allowed / required - 1.0, np.nan)


def bill_of_materials(
    design: RobotDescription,
    q: FloatArray,
    levels: RequirementLevels,
    weights: FloatArray | None,
    chosen: list[Part],
    speeds: FloatArray,
    config_ids: np.ndarray,
    ratings: RatingUse = DATASHEET_RATINGS,
) -> tuple[dict[str, pd.DataFrame], dict[str, object]]:
    """The ``bom`` and ``comparison`` tables of the selected ``design``, and the totals.

    ``output_inertia``: each part's rotor inertia as the joint sees it (``ratio^2 J``), as in
    the catalogue's column of that name. Holding is reported whether or not it is required."""
    coefficients = requirement_coefficients(sizing_faces(design, q), weights)
    required = coefficients.required_symmetric(levels)
    worst = np.max(required, axis=0)
    holding = np.abs(coefficients.gravity)
    bound = ratings.peak(chosen)
    rated = np.array([p.rated_torque for p in chosen])
    limit = np.array([p.speed_limit for p in chosen])
    ids = np.asarray(config_ids)
    n = len(chosen)
    margins = {
        "peak": _margin(bound, worst),
        "holding": _margin(rated / ratings.rated_factor, np.max(holding, axis=0)),
        "speed": _margin(limit, speeds),
    }
    bom = pd.DataFrame(
        {
            "joint": np.arange(1, n + 1),
            "part": [p.name for p in chosen],
            "vendor": [p.vendor for p in chosen],
            "gear_ratio [-]": [p.gear_ratio for p in chosen],
            "output_inertia [kg*m^2]": [p.reflected_inertia for p in chosen],
            "peak_required [N*m]": worst,
            "repeated_peak_torque [N*m]": [p.repeated_peak_torque for p in chosen],
            "peak_margin [-]": margins["peak"],
            "peak_config": ids[np.argmax(required, axis=0)],
            "holding_required [N*m]": np.max(holding, axis=0),
            "rated_torque [N*m]": rated,
            "holding_margin [-]": margins["holding"],
            "holding_config": ids[np.argmax(holding, axis=0)],
            "speed_required [rad/s]": speeds,
            "max_speed [rad/s]": limit,
            "speed_margin [-]": margins["speed"],
            "binding": _binding(margins, ratings.holding),
            "momentary_torque [N*m]": [p.momentary_torque for p in chosen],
            "average_torque_limit [N*m]": [p.average_torque_limit for p in chosen],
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
        "binding_checks": list(bom["binding"]),
    }
    return {"bom": bom, "comparison": comparison}, totals


def _binding(margins: dict[str, FloatArray], holding: bool) -> list[str]:
    """Per joint the required check of least margin (``peak``, ``holding`` or ``speed``)."""
    names = [name for name, _ in CHECKS if holding or name != "holding"]
    stacked = np.stack([margins[name] for name in names])
    stacked = np.where(np.isnan(stacked), np.inf, stacked)
    return [names[k] for k in np.argmin(stacked, axis=0)]


def bom_text(bom: pd.DataFrame, totals: dict[str, object]) -> str:
    """The BOM as an aligned text table with its totals and what limits the design (terminal
    and report)."""
    shown = pd.DataFrame({"joint": bom["joint"], "part": bom["part"]})
    for prefix, unit, required, rating in (
        ("peak", "N*m", "peak_required [N*m]", "repeated_peak_torque [N*m]"),
        ("holding", "N*m", "holding_required [N*m]", "rated_torque [N*m]"),
        ("speed", "rad/s", "speed_required [rad/s]", "max_speed [rad/s]"),
    ):
        shown[f"{prefix} need/rating [{unit}]"] = [
            f"{need:.4g} / {have:.4g}"
            for need, have in zip(bom[required], bom[rating], strict=True)
        ]
        shown[f"{prefix} margin"] = [_percent(v) for v in bom[f"{prefix}_margin [-]"]]
    shown["binding"] = [_binding_label(bom, i) for i in range(len(bom))]
    shown["mass [kg]"] = [f"{v:.4g}" for v in bom["mass [kg]"]]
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
    lines.append(limiting_text(list(bom["binding"]), totals))
    return "\n".join(lines)


def _binding_label(bom: pd.DataFrame, row: int) -> str:
    check = bom["binding"].iloc[row]
    return "speed" if check == "speed" else f"{check} @ {bom[f'{check}_config'].iloc[row]}"


def _percent(value: float) -> str:
    return "-" if not math.isfinite(value) else f"{100 * value:+.1f} %"


def limiting_text(binding: list[str], totals: dict[str, object]) -> str:
    """Which rating limits the design: the binding check of each joint, the service factors,
    whether holding was required, and the parts left out for a missing rating."""
    names = dict(CHECKS)
    by_check = {
        names[check]: [j + 1 for j, b in enumerate(binding) if b == check]
        for check, _ in CHECKS
        if check in binding
    }
    text = "limited by: " + "; ".join(
        f"{rating} at joint{'s' if len(joints) > 1 else ''} {', '.join(map(str, joints))}"
        for rating, joints in by_check.items()
    )
    factors = totals.get("service_factors") or {}
    if factors:
        text += " (service factors: " + ", ".join(f"{k} {v:g}" for k, v in factors.items()) + ")"
    if not totals.get("holding", False):
        text += "; holding not required (requirements.holding)"
    lacking = totals.get("ineligible_parts") or {}
    if lacking:
        text += f"; {len(lacking)} part(s) left out for a missing rating: " + ", ".join(
            f"{name} ({column})" for name, column in lacking.items()
        )
    return text


def infeasible_message(
    outcome: SearchOutcome,
    rows: tuple[JointRows, ...],
    speeds: FloatArray,
    allowed: list[np.ndarray],
    parts: tuple[Part, ...],
    carries_masses: bool,
    config_ids: np.ndarray,
    ratings: RatingUse = DATASHEET_RATINGS,
) -> tuple[int, int | None, str]:
    """(0-based joint, configuration, message) of a proved-infeasible search: at the dead end,
    the eligible allowed part closest to meeting the requirements and what it lacks."""
    assert outcome.dead_end is not None
    joint, beyond = outcome.dead_end
    context = ""
    if beyond and carries_masses:
        context = f" with {', '.join(f'{m:g}' for m in beyond)} kg carried beyond it"
    message = (
        f"no combination of the allowed parts meets the requirements: joint {joint + 1}"
        f"{context} fails with every part; "
    )
    allowed_parts = [parts[i] for i in allowed[joint]]
    candidates = [p for p in allowed_parts if ratings.lacking(p) is None]
    if not candidates:
        lacking = ", ".join(f"{p.name} ({ratings.lacking(p)})" for p in allowed_parts)
        return joint, None, message + f"no allowed part has the ratings needed: {lacking}"
    row = rows[joint]
    carried = np.array(beyond, dtype=float) if row.carried else np.zeros(0)
    if carried.size != row.carried:
        carried = np.zeros(row.carried)
    inertia = np.array([p.reflected_inertia for p in candidates])
    required = row.required(inertia, carried)  # (P, N)
    gravity = np.abs(row.static_terms(inertia[:1], carried)[1])  # (N,), the same for every part
    torque = ratings.peak(candidates)
    short = {
        "peak": np.max(required, axis=1) / torque - 1.0,
        "speed": speeds[joint] / np.array([p.speed_limit for p in candidates]) - 1.0,
    }
    holding = ratings.holding_torque(candidates)
    if holding is not None:
        short["holding"] = np.max(gravity) / holding - 1.0
    best = int(np.argmin(np.max(np.stack(list(short.values())), axis=0)))
    part = candidates[best]
    worst = int(np.argmax(required[best]))
    check = max(short, key=lambda name: short[name][best])
    config = int(config_ids[int(np.argmax(gravity)) if check == "holding" else worst])
    message += f"the closest, {part.name}, "
    if check == "peak":
        need, have = float(required[best, worst]), float(torque[best])
        message += (
            f"needs {need:.4g} N*m at configuration {config} and its repeated peak gives "
            f"{have:.4g} N*m (short by {need - have:.4g} N*m, {100 * short['peak'][best]:.1f} %)"
        )
    elif check == "holding":
        need, have = float(np.max(gravity)), float(holding[best])  # type: ignore[index]
        message += (
            f"holds {need:.4g} N*m against gravity at configuration {config} and its rated "
            f"torque gives {have:.4g} N*m (short by {need - have:.4g} N*m)"
        )
    else:
        message += (
            f"reaches {part.speed_limit:.4g} rad/s but the operational speed needs "
            f"{speeds[joint]:.4g} rad/s at joint {joint + 1}"
        )
        if short["peak"][best] > 0:
            message += f", and is short of torque at configuration {config} too"
    return joint, config, message
