"""The one status type and its "values defined" test."""

from __future__ import annotations

import numpy as np

from isodesign.analysis.status import STATUSES, Status, defined_codes


def test_codes_follow_the_declaration_order_and_read_as_text() -> None:
    assert [s.value for s in STATUSES] == ["ok", "singular", "gravity_overload", "out_of_limits"]
    assert [s.code for s in STATUSES] == [0, 1, 2, 3]
    assert Status.OK == "ok" and f"{Status.GRAVITY_OVERLOAD}" == "gravity_overload"


def test_only_ok_and_gravity_overload_carry_values() -> None:
    codes = np.array([s.code for s in STATUSES], dtype=np.int8)
    assert defined_codes(codes).tolist() == [True, False, True, False]
