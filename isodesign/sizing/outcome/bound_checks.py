"""Sized torque bounds that describe no drive: zero, or beyond any drive made.

A bound that came out zero (or below, by solver round-off) means the requirements ask no torque
of that joint (a redundant arm meets them with the others), but the design's zero-width bound
cannot be re-analysed: it is reported as the sizing's, with the key that avoids it, rather than
as a bad ``torque_bounds`` argument of the analysis. A bound beyond any drive is a warning: the
design meets the requirements on paper only.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from isodesign.arrays import BoolArray, FloatArray
from isodesign.errors import ConfigError

LARGEST_DRIVE_TORQUE = 1e5
"""Joint torque [N*m] above which a sized bound describes no drive made.

About 85 times the strongest part of the shipped catalogue (ZeroErr eRob170H, 1180 N*m momentary,
``configs/catalogues/strain_wave_actuators.csv``, with its datasheet): room for the larger drives
of heavy industrial arms, while a sizing asking more (a requirement out of the arm's reach, or a
configuration near a singularity: 1e9 N*m is seen) is told so rather than read as a design.
Revolute joints only: a prismatic joint's bound is a force [N].
"""


def check_positive_bounds(torque_bound: FloatArray, method: str) -> None:
    """Raise when a sizing by ``method`` gave a joint a bound the analysis cannot use.

    Raises:
        ConfigError: A bound is not finite or not above zero (key ``sizing``).
    """
    bound = np.asarray(torque_bound, dtype=float)
    unusable = np.flatnonzero(~(np.isfinite(bound) & (bound > 0.0)))
    if unusable.size == 0:
        return
    joint = int(unusable[0]) + 1
    value = float(bound[unusable[0]])
    if not np.isfinite(value):
        raise ConfigError(
            f"the {method} sizing gave joint {joint} a torque bound of {value:g} N*m", key="sizing"
        )
    raise ConfigError(
        f"the {method} sizing gave joint {joint} a torque bound of {value:.3g} N*m (zero within "
        f"solver round-off): the requirements need no torque of joint {joint} at these "
        "configurations, and a zero-width bound cannot be analysed; give joint "
        f"{joint} a positive sizing.lower_bounds entry",
        key="sizing",
    )


def beyond_any_drive(torque_bound: FloatArray, prismatic: Sequence[bool] | BoolArray) -> str | None:
    """The warning for revolute joints sized above :data:`LARGEST_DRIVE_TORQUE`, if any."""
    bound = np.asarray(torque_bound, dtype=float)
    beyond = [
        i
        for i, value in enumerate(bound)
        if not prismatic[i] and np.isfinite(value) and value > LARGEST_DRIVE_TORQUE
    ]
    if not beyond:
        return None
    joints = ", ".join(f"{i + 1} ({bound[i]:.4g} N*m)" for i in beyond)
    return (
        f"the sized torque bound of joint(s) {joints} exceeds any drive made "
        f"(above {LARGEST_DRIVE_TORQUE:.0e} N*m): no real arm meets these requirements here"
    )
