"""A sizing whose bound for some joint came out zero (or below, by solver round-off).

The requirements then ask no torque of that joint (a redundant arm meets them with the others),
but the design's zero-width bound cannot be re-analysed: it is reported as the sizing's, with
the key that avoids it, rather than as a bad ``torque_bounds`` argument of the analysis.
"""

from __future__ import annotations

import numpy as np

from isodesign.arrays import FloatArray
from isodesign.errors import ConfigError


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
