"""The rated torque a convex design needs, beside its peak bounds: holding against pinocchio's
generalized gravity, the cycle's RMS torque against pinocchio's rnea integrated by
``numpy.trapezoid``."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from isodesign.duty.trajectory import Trajectory
from isodesign.reference.pinocchio_model import build_pinocchio_model
from isodesign.sizing.outcome.rated_need import RATED_COLUMNS
from isodesign.sizing.run import size_design
from isodesign.sizing.sizing_block import SizingSpec


def sine(name: str, centre: np.ndarray, amplitude: float, period: float) -> Trajectory:
    t = np.linspace(0.0, period, 81)
    angle = 2 * np.pi / period * t[:, None] + np.linspace(0, np.pi, centre.size)
    omega = 2 * np.pi / period
    return Trajectory(
        name, t, centre + amplitude * np.sin(angle), amplitude * omega * np.cos(angle),
        -amplitude * omega**2 * np.sin(angle), None,
    )  # fmt: skip


def test_sizing_csv_reports_holding_and_the_worst_rms_beside_the_peak_bound(puma, puma_q):
    q = puma_q[:20]
    cycles = (sine("slow", q[0], 0.3, 3.0), sine("brisk", q[1], 0.4, 1.0))
    spec = SizingSpec.model_validate({"requirements": {"a_iso": 2.0, "b_iso": 8.0}})
    result = size_design(spec, puma, q, cycles=cycles)
    assert result.status == "optimal"
    table = result.table
    assert tuple(table.columns[-len(RATED_COLUMNS) :]) == RATED_COLUMNS
    reference = build_pinocchio_model(result.robot)
    model, data = reference.model, reference.data
    gravity = np.abs([pin.computeGeneralizedGravity(model, data, row) for row in q])
    np.testing.assert_allclose(
        table["holding_torque [N*m]"], gravity.max(axis=0), rtol=1e-9, atol=1e-9
    )
    loaded = gravity.max(axis=0) > 1e-6  # about a vertical axis gravity is rounding
    held = table["holding_config"].to_numpy()[loaded]
    np.testing.assert_array_equal(held, np.argmax(gravity, axis=0)[loaded])
    rms = []
    for c in cycles:
        tau = np.array([pin.rnea(model, data, *r) for r in zip(c.q, c.qd, c.qdd, strict=True)])
        rms.append(np.sqrt(np.trapezoid(tau**2, c.t, axis=0) / c.period))
    worst = np.max(rms, axis=0)
    np.testing.assert_allclose(table["rms_torque [N*m]"], worst, rtol=1e-9)
    assert list(table["rms_cycle"]) == [cycles[k].name for k in np.argmax(rms, axis=0)]
    np.testing.assert_allclose(
        table["rated_torque_needed [N*m]"],
        np.maximum(worst, gravity.max(axis=0)),
        rtol=1e-9,
        atol=1e-9,
    )
    assert (table["rated_torque_needed [N*m]"] < table["torque_bound [N*m]"] * 10).all()


def test_without_cycles_the_rated_need_is_holding(puma, puma_q):
    spec = SizingSpec.model_validate({"requirements": {"a_iso": 2.0, "b_iso": 8.0}})
    table = size_design(spec, puma, puma_q[:10]).table
    assert table["rms_torque [N*m]"].isna().all()
    np.testing.assert_array_equal(table["rated_torque_needed [N*m]"], table["holding_torque [N*m]"])
    assert table["holding_torque [N*m]"].max() > 1.0
