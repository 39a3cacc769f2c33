"""The duty-cycle columns of the bill of materials: each cycle's loads on the selected arm
against the selected parts' ratings.

The loads come from a fresh evaluation of the selected robot (its own inverse dynamics along
each cycle, :func:`isodesign.duty.cycle_torques`, and :func:`isodesign.duty.cycle_statistics`),
not from the search's affine rows. Per joint and check the worst cycle sets the requirement.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from isodesign.arrays import FloatArray
from isodesign.description.robot import RobotDescription
from isodesign.duty.statistics import cycle_statistics
from isodesign.duty.torques import JointFriction, cycle_torques
from isodesign.duty.trajectory import Trajectory
from isodesign.sizing.catalogue.parts import Part
from isodesign.sizing.catalogue.ratings import RatingUse

CYCLE_CHECKS = (
    ("cycle_peak", "peak_torque", "N*m", "repeated peak (cycle peak)"),
    ("rms", "rms_torque", "N*m", "rated (cycle RMS)"),
    ("cycle_speed", "max_speed", "rad/s", "speed (cycle)"),
    ("average", "cubic_mean_torque", "N*m", "average-torque limit (cycle cubic mean)"),
)
"""Per check: the BOM's column prefix, the :class:`~isodesign.duty.statistics.JointCycleStatistics`
field that loads it, its unit and the rating it is met with, as the text names it."""


def cycle_loads(
    design: RobotDescription,
    cycles: Sequence[Trajectory],
    friction: JointFriction | None = None,
) -> dict[str, tuple[FloatArray, list[str]]]:
    """Per check prefix: (n,) the worst load over ``cycles`` and the cycle that sets it per
    joint (NaN and "" without cycles)."""
    n = design.dof
    result = {}
    stats = [cycle_statistics(cycle_torques(design, c, friction=friction)) for c in cycles]
    for prefix, field, _, _ in CYCLE_CHECKS:
        if not stats:
            result[prefix] = (np.full(n, np.nan), [""] * n)
            continue
        loads = np.array([[getattr(j, field) for j in s.joints] for s in stats])  # (C, n)
        worst = np.argmax(loads, axis=0)
        result[prefix] = (loads[worst, np.arange(n)], [stats[k].cycle for k in worst])
    return result


def cycle_ratings(chosen: list[Part], ratings: RatingUse) -> dict[str, FloatArray]:
    """Per check prefix: (n,) what the chosen parts allow, over their service factors (NaN for
    an average-torque limit the catalogue does not state)."""
    bounds = ratings.bounds(chosen)
    average = np.where(np.isinf(bounds.average), np.nan, bounds.average)
    return {
        "cycle_peak": bounds.peak,
        "rms": bounds.rated,
        "cycle_speed": np.array([p.speed_limit for p in chosen]),
        "average": average,
    }
