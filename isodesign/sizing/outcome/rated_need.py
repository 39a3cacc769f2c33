"""The continuous (rated) torque a sized design needs, beside its peak bounds in ``sizing.csv``.

A drive's rated torque must hold the arm and its payload at rest (``max_k |g_i(q_k)|`` over the
study's configurations, the inverse dynamics at rest) and carry every duty cycle's RMS torque (the sized arm's own inverse
dynamics along the cycle, :func:`isodesign.duty.cycle_torques`, friction included). The columns
report both, where each is set, and the larger as ``rated_torque_needed [N*m]``; a design
without cycles reports holding alone.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from isodesign.arrays import FloatArray
from isodesign.description.robot import RobotDescription
from isodesign.sizing.outcome.sizing_table import SizingTable

if TYPE_CHECKING:
    from isodesign.duty.torques import JointFriction
    from isodesign.duty.trajectory import Trajectory

RATED_COLUMNS = (
    "holding_torque [N*m]",
    "holding_config",
    "rms_torque [N*m]",
    "rms_cycle",
    "rated_torque_needed [N*m]",
)
"""The columns appended to ``sizing.csv``, in order."""


def rated_columns(
    design: RobotDescription,
    q: FloatArray,
    config_ids: np.ndarray,
    cycles: Sequence[Trajectory] = (),
    friction: JointFriction | None = None,
) -> dict[str, object]:
    """The :data:`RATED_COLUMNS` of ``design`` at configurations ``q`` and along ``cycles``
    (:class:`~isodesign.duty.trajectory.Trajectory`) with ``friction``."""
    from isodesign.duty.torques import holding_torques

    n = design.dof
    gravity = holding_torques(design, q)  # (N, n)
    holding = np.max(gravity, axis=0)
    rms, names = np.full(n, np.nan), np.array([""] * n, dtype=object)
    if cycles:
        from isodesign.duty.statistics import weighted_rms
        from isodesign.duty.torques import cycle_torques

        each = np.array(
            [
                weighted_rms(cycle_torques(design, c, friction=friction).torque, c.weights)
                for c in cycles
            ]
        )  # (C, n)
        worst = np.argmax(each, axis=0)
        rms = each[worst, np.arange(n)]
        names = np.array([cycles[k].name for k in worst], dtype=object)
    return {
        "holding_torque [N*m]": holding,
        "holding_config": np.asarray(config_ids)[np.argmax(gravity, axis=0)],
        "rms_torque [N*m]": rms,
        "rms_cycle": names,
        "rated_torque_needed [N*m]": np.fmax(holding, rms),
    }


def with_rated_columns(table: SizingTable, columns: dict[str, object]) -> SizingTable:
    """``table`` with the :data:`RATED_COLUMNS` after its own."""
    rated = {name: np.asarray(columns[name]) for name in RATED_COLUMNS}
    return SizingTable({**table.columns, **rated})
