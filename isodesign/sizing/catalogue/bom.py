"""The bill of materials of a selection and its comparison with the continuous optimum.

The required values of the BOM come from a fresh analysis of the selected robot (its own
model evaluation and, for duty cycles, its own inverse dynamics along them: not the search's
affine algebra). The continuous optimum is what the convex sizing would give the same drive
train (the selected inertias and masses held fixed) if torque came in any size: without caps
its LP separates by joint, and its optimum is each joint's worst required torque (the tests
check this against the LP solved by Clarabel).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import cast

import numpy as np
import pandas as pd

from isodesign.arrays import FloatArray
from isodesign.description.robot import RobotDescription
from isodesign.duty.torques import JointFriction
from isodesign.duty.trajectory import Trajectory
from isodesign.sizing.catalogue.duty_checks import CYCLE_CHECKS, cycle_loads, cycle_ratings
from isodesign.sizing.catalogue.parts import Part
from isodesign.sizing.catalogue.ratings import DATASHEET_RATINGS, RatingUse
from isodesign.sizing.coefficients import (
    RequirementCoefficients,
    RequirementLevels,
    requirement_coefficients,
    sizing_faces,
    with_wrench,
)

CHECKS = (
    ("peak", "N*m", "repeated_peak_torque [N*m]", "config", "repeated peak (accelerations)"),
    ("holding", "N*m", "rated_torque [N*m]", "config", "rated (holding)"),
    ("speed", "rad/s", "max_speed [rad/s]", None, "speed"),
    *(
        (prefix, unit, rating, "cycle", label)
        for (prefix, _, unit, label), rating in zip(
            CYCLE_CHECKS,
            ("repeated_peak_torque [N*m]", "rated_torque [N*m]", "max_speed [rad/s]",
             "average_torque_limit [N*m]"),
            strict=True,
        )
    ),
)  # fmt: skip
"""The BOM's checks: column prefix, unit, the catalogue rating it is met with, what names the
place that sets the requirement (a configuration, a cycle or nothing), and the text's name."""
BEARING_CHECKS = (
    ("axial", "N", "max_axial_load [N]", "max_axial_load"),
    ("radial", "N", "max_radial_load [N]", "max_radial_load"),
    ("tilting", "N*m", "max_tilting_moment [N*m]", "max_tilting_moment"),
)
"""The output bearing's checks, reported only (not a selection constraint, never binding):
column prefix, unit, the part's limit column and its :class:`Part` field. The load is the
largest over the configurations at rest with the payload (:func:`_bearing_columns`)."""
RATING_COLUMNS = (
    "repeated_peak_torque [N*m]",
    "rated_torque [N*m]",
    "max_speed [rad/s]",
    "average_torque_limit [N*m]",
    "momentary_torque [N*m]",
)
BOM_COLUMNS = (
    "joint",
    "part",
    "vendor",
    "gear_ratio [-]",
    "output_inertia [kg*m^2]",
    *RATING_COLUMNS,
    *(
        column
        for prefix, unit, _, where, _ in CHECKS
        for column in (
            f"{prefix}_required [{unit}]",
            f"{prefix}_margin [-]",
            *(() if where is None else (f"{prefix}_{where}",)),
        )
    ),
    *(
        column
        for prefix, unit, limit, _ in BEARING_CHECKS
        for column in (
            limit,
            f"{prefix}_required [{unit}]",
            f"{prefix}_margin [-]",
            f"{prefix}_config",
        )
    ),
    "binding",
    "mass [kg]",
    "cost",
    "source",
)
"""Per joint its ratings (as the catalogue gives them), then for each check (the accelerations
and each cycle's peak within the repeated peak, holding and each cycle's RMS torque within the
rated torque, the operational and each cycle's speed within the speed limit, each cycle's
cubic-mean torque within the average-torque limit) the requirement, the margin ``rating /
service factor / required - 1`` and the configuration or cycle that sets the requirement;
then the bearing checks (:data:`BEARING_CHECKS`: the part's limit, the load, the margin and
the configuration, reported only); ``binding`` the required check of least margin."""


NOTHING_REQUIRED = 1e-9
"""A requirement below this [N*m or rad/s] is rounding (gravity about a vertical axis), no load."""


def _margin(allowed: FloatArray, required: FloatArray) -> FloatArray:
    """``allowed / required - 1``, NaN where nothing is required or nothing is rated."""
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(required > NOTHING_REQUIRED, allowed / required - 1.0, np.nan)


NEGLIGIBLE_TORQUE = 1e-9
"""Holding torques below this [N*m] are round-off of a zero (a vertical first axis)."""


def _holding_torques(design: RobotDescription, q: FloatArray) -> FloatArray:
    """:func:`~isodesign.duty.torques.holding_torques`, round-off of a zero set to 0."""
    from isodesign.duty.torques import holding_torques

    holding = holding_torques(design, q)
    return np.where(holding < NEGLIGIBLE_TORQUE, 0.0, holding)


def _peak_check(
    coefficients: RequirementCoefficients,
    levels: RequirementLevels,
    bound: FloatArray,
    ids: np.ndarray,
) -> tuple[FloatArray, FloatArray, np.ndarray]:
    """The peak check's required torque, rating and driving configuration per joint. When faces
    couple joints, a joint's peak margin is that of its tightest face and ``peak_required`` the
    bound over one plus that margin; the driving configuration is that face's."""
    if coefficients.coupling is None:
        required = coefficients.required_symmetric(levels)
        return np.max(required, axis=0), bound, ids[np.argmax(required, axis=0)]
    face_margin = coefficients.margins(-bound, bound, levels)
    tightest = np.min(face_margin, axis=0)
    return bound / (1.0 + tightest), bound, ids[np.argmin(face_margin, axis=0)]


NEGLIGIBLE_LOAD = 1e-9
"""Bearing loads below this [N or N*m] are round-off of a zero (no axial force on a horizontal
axis under gravity alone)."""


def _bearing_columns(
    design: RobotDescription, q: FloatArray, chosen: list[Part], ids: np.ndarray
) -> dict[str, object]:
    """Per joint the largest axial force, radial force and tilting moment its output bearing
    carries over the configurations ``q`` at rest with the payload (the bearing loads of the
    selected ``design``), the part's limits and the margins (NaN where the part states none)."""
    from isodesign.analysis.loads.bearing_loads import bearing_loads

    loads = bearing_loads(design, q)
    values = (np.abs(loads.axial_force), loads.radial_force, loads.tilting_moment)
    columns: dict[str, object] = {}
    for (prefix, unit, limit, field), load in zip(BEARING_CHECKS, values, strict=True):
        have = np.array([getattr(p, field) for p in chosen], dtype=float)
        need = np.max(load, axis=0)
        need = np.where(need < NEGLIGIBLE_LOAD, 0.0, need)
        columns[limit] = have
        columns[f"{prefix}_required [{unit}]"] = need
        columns[f"{prefix}_margin [-]"] = _margin(have, need)
        columns[f"{prefix}_config"] = ids[np.argmax(load, axis=0)]
    return columns


def _part_columns(chosen: list[Part]) -> dict[str, object]:
    """The BOM's columns that describe the parts themselves (the checks go between them)."""
    return {
        "joint": np.arange(1, len(chosen) + 1),
        "part": [p.name for p in chosen],
        "vendor": [p.vendor for p in chosen],
        "gear_ratio [-]": [p.gear_ratio for p in chosen],
        "output_inertia [kg*m^2]": [p.reflected_inertia for p in chosen],
        "repeated_peak_torque [N*m]": [p.repeated_peak_torque for p in chosen],
        "rated_torque [N*m]": [p.rated_torque for p in chosen],
        "max_speed [rad/s]": [p.speed_limit for p in chosen],
        "average_torque_limit [N*m]": [p.average_torque_limit for p in chosen],
        "momentary_torque [N*m]": [p.momentary_torque for p in chosen],
        "mass [kg]": [p.mass for p in chosen],
        "cost": [p.cost for p in chosen],
        "source": [p.source for p in chosen],
    }


def bill_of_materials(
    design: RobotDescription,
    q: FloatArray,
    levels: RequirementLevels,
    weights: FloatArray | None,
    chosen: list[Part],
    speeds: FloatArray,
    config_ids: np.ndarray,
    ratings: RatingUse = DATASHEET_RATINGS,
    cycles: Sequence[Trajectory] = (),
    friction: JointFriction | None = None,
) -> tuple[dict[str, pd.DataFrame], dict[str, object]]:
    """The ``bom`` and ``comparison`` tables of the selected ``design``, and the totals.

    ``output_inertia``: each part's rotor inertia as the joint sees it (``ratio^2 J``), as in
    the catalogue's column of that name. Holding is reported whether or not it is required;
    coupled faces: :func:`_peak_check`."""
    coefficients = with_wrench(
        requirement_coefficients(sizing_faces(design, q), weights), design, levels
    )
    holding = _holding_torques(design, q)
    bound = ratings.peak(chosen)
    ids = np.asarray(config_ids)
    n = len(chosen)
    columns = _part_columns(chosen)
    checks = {
        "peak": _peak_check(coefficients, levels, bound, ids),
        "holding": (
            np.max(holding, axis=0),
            ratings.rated(chosen),
            ids[np.argmax(holding, axis=0)],
        ),
        "speed": (speeds, np.array([p.speed_limit for p in chosen]), None),
    }
    allowed = cycle_ratings(chosen, ratings)
    for prefix, (load, names) in cycle_loads(design, cycles, friction).items():
        checks[prefix] = (load, allowed[prefix], np.array(names, dtype=object))
    margins = {}
    for (prefix, unit, _, where, _), (need, have, place) in zip(
        CHECKS, checks.values(), strict=True
    ):
        margins[prefix] = _margin(have, need)
        columns[f"{prefix}_required [{unit}]"] = need
        columns[f"{prefix}_margin [-]"] = margins[prefix]
        if where is not None:
            columns[f"{prefix}_{where}"] = place
    columns.update(_bearing_columns(design, q, chosen, ids))
    columns["binding"] = _binding(margins, ratings.holding)
    worst = checks["peak"][0]  # per joint (a face's share when faces couple joints)
    bom = pd.DataFrame(columns, columns=list(BOM_COLUMNS))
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
    """Per joint the required check of least margin (a prefix of :data:`CHECKS`); checks
    without a requirement or a rating (NaN margins) never bind."""
    names = [name for name, *_ in CHECKS if holding or name != "holding"]
    stacked = np.stack([margins[name] for name in names])
    stacked = np.where(np.isnan(stacked), np.inf, stacked)
    return [names[k] for k in np.argmin(stacked, axis=0)]


def bom_text(bom: pd.DataFrame, totals: dict[str, object]) -> str:
    """The BOM as an aligned text table with its totals and what limits the design (terminal
    and report); a check is shown when something is required of it."""
    shown = pd.DataFrame({"joint": bom["joint"], "part": bom["part"]})
    for prefix, unit, rating, _, _ in CHECKS:
        need = bom[f"{prefix}_required [{unit}]"]
        if not np.any(np.nan_to_num(need.to_numpy(float)) > 0):
            continue
        shown[f"{prefix} need/rating [{unit}]"] = [
            f"{a:.4g} / {b:.4g}" for a, b in zip(need, bom[rating], strict=True)
        ]
        shown[f"{prefix} margin"] = [_percent(v) for v in bom[f"{prefix}_margin [-]"]]
    for prefix, unit, limit, _ in BEARING_CHECKS:
        if not np.any(np.isfinite(bom[limit].to_numpy(float))):
            continue  # no part states the limit
        shown[f"{prefix} load/limit [{unit}]"] = [
            f"{a:.4g} / {b:.4g}" for a, b in zip(bom[f"{prefix}_required [{unit}]"], bom[limit],
                                                 strict=True)
        ]  # fmt: skip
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
    lines.append(limiting_text(bom, totals))
    return "\n".join(lines)


def _binding_label(bom: pd.DataFrame, row: int, name: str | None = None) -> str:
    """``check @ place`` of the binding check of ``row`` (``name`` in place of the check)."""
    check = bom["binding"].iloc[row]
    where = {prefix: place for prefix, _, _, place, _ in CHECKS}[check]
    label = check if name is None else name
    return label if where is None else f"{label} @ {bom[f'{check}_{where}'].iloc[row]}"


def _percent(value: float) -> str:
    return "-" if not math.isfinite(value) else f"{100 * value:+.1f} %"


def limiting_text(bom: pd.DataFrame, totals: dict[str, object]) -> str:
    """Which rating limits the design: the binding check of each joint (with the configuration
    or cycle that sets it), the service factors, whether holding was required, the
    average-torque limits the catalogue does not state, and the parts left out for a missing
    rating."""
    names = {prefix: label for prefix, *_, label in CHECKS}
    binding = list(bom["binding"])
    by_check = {
        names[check]: [_binding_label(bom, j, f"joint {j + 1}")
                       for j, b in enumerate(binding) if b == check]
        for check in names
        if check in binding
    }  # fmt: skip
    text = "limited by: " + "; ".join(
        f"{rating} at {', '.join(joints)}" for rating, joints in by_check.items()
    )
    factors = cast("dict[str, float]", totals.get("service_factors") or {})
    if factors:
        text += " (service factors: " + ", ".join(f"{k} {v:g}" for k, v in factors.items()) + ")"
    if not totals.get("holding", False):
        text += "; holding not required (requirements.holding)"
    unstated = [
        int(j) for j, need, limit in zip(
            bom["joint"], bom["average_required [N*m]"], bom["average_torque_limit [N*m]"],
            strict=True,
        ) if math.isfinite(need) and not math.isfinite(limit)
    ]  # fmt: skip
    if unstated:
        text += (
            "; cubic-mean torque unchecked at joint(s) "
            f"{', '.join(map(str, unstated))} (no average-torque limit in the catalogue)"
        )
    overloaded = [
        f"joint {j} {prefix}"
        for prefix, *_ in BEARING_CHECKS
        for j, margin in zip(bom["joint"], bom[f"{prefix}_margin [-]"], strict=True)
        if margin < 0.0
    ]
    if overloaded:
        text += (
            f"; output bearing above its limit at rest ({', '.join(overloaded)}; reported, "
            "not a selection constraint)"
        )
    lacking = cast("dict[str, str]", totals.get("ineligible_parts") or {})
    if lacking:
        text += f"; {len(lacking)} part(s) left out for a missing rating: " + ", ".join(
            f"{name} ({column})" for name, column in lacking.items()
        )
    return text
