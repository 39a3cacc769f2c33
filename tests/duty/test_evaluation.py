"""A whole cycle evaluated against its drives: electrical closed forms and the rating checks."""

from __future__ import annotations

import numpy as np
import pytest
from duty_support import GRAVITY, PENDULUM_LENGTH, PENDULUM_MASS, pendulum, puma

from isodesign.duty.electrical import DriveElectrical
from isodesign.duty.evaluation import Drive, evaluate_duty_cycle
from isodesign.duty.ratings import DriveRating
from isodesign.duty.thermal import WindingThermal
from isodesign.duty.torques import JointFriction
from isodesign.duty.trajectory import Trajectory
from isodesign.errors import ConfigError

SPEED, VISCOUS, SAMPLES = 3.0, 0.4, 3600
HOLDING = PENDULUM_MASS * GRAVITY * PENDULUM_LENGTH
ELECTRICAL = DriveElectrical(torque_constant=2.5, resistance=0.6, bus_voltage=12.0)
THERMAL = WindingThermal(1.5, 40.0, ambient_temperature=20.0, max_temperature=30.0)


def spinning() -> Trajectory:
    """One turn at constant speed: ``tau = m g l cos(w t) + b w``."""
    t = np.linspace(0.0, 2 * np.pi / SPEED, SAMPLES + 1)
    column = np.ones((t.size, 1))
    return Trajectory("spin", t, SPEED * t[:, None], SPEED * column, 0 * column, None)


@pytest.fixture(scope="module")
def result():
    drive = Drive(
        DriveRating(peak_torque=20.0, rated_torque=9.0, max_speed=4.0, average_torque=12.0),
        ELECTRICAL,
        THERMAL,
    )
    friction = JointFriction([VISCOUS], [0.0])
    return evaluate_duty_cycle(pendulum(), spinning(), [drive], friction=friction)


def test_currents_and_voltage_margin_equal_their_closed_forms(result) -> None:
    electrical = result.joints[0].electrical
    offset = VISCOUS * SPEED
    assert electrical.peak_current == pytest.approx((HOLDING + offset) / 2.5, rel=1e-12)
    rms = np.sqrt(HOLDING**2 / 2 + offset**2) / 2.5
    assert electrical.rms_current == pytest.approx(rms, rel=1e-12)
    assert electrical.mean_copper_loss == pytest.approx(0.6 * rms**2, rel=1e-12)
    voltage = 0.6 * (HOLDING + offset) / 2.5 + 2.5 * SPEED
    assert electrical.voltage_margin == pytest.approx(12.0 - voltage, rel=1e-12)
    assert electrical.voltage_margin_time == pytest.approx(0.0, abs=1e-12)
    thermal = result.joints[0].thermal
    assert thermal.mean_temperature == pytest.approx(20.0 + 1.5 * 0.6 * rms**2, rel=1e-12)


def test_every_rating_is_checked_against_its_statistic(result) -> None:
    joint = result.joints[0]
    stats = joint.statistics
    checks = {check.criterion: check for check in joint.checks}
    assert set(checks) == {
        "peak_torque",
        "rms_torque",
        "max_speed",
        "average_torque",
        "voltage",
        "winding_temperature",
    }
    assert checks["peak_torque"].demand == stats.peak_torque
    assert checks["rms_torque"].utilisation == pytest.approx(stats.rms_torque / 9.0)
    assert checks["max_speed"].utilisation == pytest.approx(SPEED / 4.0)
    assert checks["average_torque"].demand == stats.cubic_mean_torque
    assert checks["voltage"].demand == pytest.approx(12.0 - joint.electrical.voltage_margin)
    rise = joint.thermal.peak_temperature - 20.0
    assert checks["winding_temperature"].utilisation == pytest.approx(rise / 10.0)
    assert stats.rms_torque == pytest.approx(np.sqrt(HOLDING**2 / 2 + (VISCOUS * SPEED) ** 2))
    failing = {check.criterion for check in result.failed}
    assert failing == {c for c, check in checks.items() if check.utilisation > 1}
    assert joint.limiting.utilisation == max(check.utilisation for check in joint.checks)


def test_rows_carry_units_and_leave_unknown_figures_empty() -> None:
    robot = puma()
    t = np.linspace(0.0, 1.0, 5)
    still = Trajectory("still", t, np.zeros((5, 6)), np.zeros((5, 6)), np.zeros((5, 6)), None)
    drives = [Drive(DriveRating(rated_torque=100.0))] + [None] * 5
    rows = evaluate_duty_cycle(robot, still, drives).rows()
    assert [row["joint"] for row in rows] == [joint.name for joint in robot.joints]
    assert rows[0]["limiting_rating"] == "rms_torque"
    assert rows[1]["limiting_rating"] == "" and rows[1]["rms_current [A]"] == ""
    assert "cubic_mean_torque [N*m]" in rows[0]


def test_a_drive_list_of_the_wrong_length_is_refused() -> None:
    with pytest.raises(ConfigError, match="2 drives given for 1 joints"):
        evaluate_duty_cycle(pendulum(), spinning(), [Drive(), Drive()])


@pytest.mark.parametrize("name", ["peak_torque", "rated_torque", "max_speed", "average_torque"])
def test_non_positive_ratings_are_refused(name: str) -> None:
    with pytest.raises(ConfigError) as error:
        DriveRating(**{name: 0.0})
    assert error.value.key == f"rating.{name}"


def test_bad_electrical_data_are_refused() -> None:
    with pytest.raises(ConfigError, match="non-zero"):
        DriveElectrical(0.0, 1.0, 24.0)
    with pytest.raises(ConfigError, match="> 0 V"):
        DriveElectrical(1.0, 1.0, -24.0)
