"""The status of an analysed configuration, and which statuses carry values."""

from __future__ import annotations

from enum import StrEnum

import numpy as np
from numpy.typing import NDArray


class Status(StrEnum):
    """Why a configuration's values are what they are.

    ``OK``: values defined. ``GRAVITY_OVERLOAD``: gravity alone exceeds a bound, so a, b and
    e_max are 0 (defined). ``SINGULAR``: the task Jacobian is rank-deficient (values left
    empty). ``OUT_OF_LIMITS``: outside the robot file's joint limits (not analysed).
    """

    OK = "ok"
    SINGULAR = "singular"
    GRAVITY_OVERLOAD = "gravity_overload"
    OUT_OF_LIMITS = "out_of_limits"

    @property
    def code(self) -> int:
        """Index into :data:`STATUSES` (how the numeric summaries store a status)."""
        return STATUSES.index(self)


STATUSES: tuple[Status, ...] = tuple(Status)
"""Every status, in the order of their numeric codes."""

DEFINED = (Status.OK, Status.GRAVITY_OVERLOAD)
"""Statuses whose values are defined (gravity overload: a = b = e = 0)."""


def defined_codes(codes: NDArray[np.integer]) -> NDArray[np.bool_]:
    """Which numeric status codes (indices into :data:`STATUSES`) carry defined values."""
    return np.isin(codes, [status.code for status in DEFINED])
