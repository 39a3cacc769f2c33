"""The duty-cycle figure: the warm-up band against the thermal model's own repetition, the
torque-speed envelope against the voltage the electrical model computes, and the figure's
layout (a thermal column only where thermal data exist)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from duty_support import pendulum, sine_cycle
from PIL import Image

from isodesign.duty.electrical import DriveElectrical, drive_currents
from isodesign.duty.evaluation import Drive, evaluate_duty_cycle
from isodesign.duty.ratings import DriveRating
from isodesign.duty.thermal import WindingThermal, periodic_temperature, temperature_over_cycles
from isodesign.plots.base import PNG_DPI
from isodesign.plots.duty_figure import (
    drawn_samples,
    plot_duty_cycle,
    torque_speed_envelope,
    warm_up_band,
    warm_up_cycles,
)

THERMAL = WindingThermal(2.0, 3.0, max_temperature=130.0)  # tau = 6 s
ELECTRICAL = DriveElectrical(torque_constant=-4.0, resistance=1.6, bus_voltage=48.0)


def _losses(samples: int) -> tuple[np.ndarray, np.ndarray]:
    t = np.linspace(0.0, 1.5, samples)
    return t, 40.0 + 30.0 * np.sin(2 * np.pi * t / 1.5) ** 2 + 20.0 * (t > 0.9)


def test_warm_up_band_equals_the_cycles_repeated_from_the_ambient() -> None:
    t, power = _losses(301)
    cycles = warm_up_cycles(1.5, THERMAL)
    assert cycles == 20  # 5 tau / T
    start, low, high = warm_up_band(periodic_temperature(t, power, THERMAL), THERMAL, cycles)
    repeated = temperature_over_cycles(t, power, THERMAL, cycles).temperature
    per_cycle = np.lib.stride_tricks.sliding_window_view(repeated, t.size)[:: t.size - 1]
    np.testing.assert_allclose(start, 1.5 * np.arange(cycles), rtol=0, atol=1e-12)
    np.testing.assert_allclose(low, per_cycle.min(axis=1), rtol=1e-12)
    np.testing.assert_allclose(high, per_cycle.max(axis=1), rtol=1e-12)
    assert low[0] == pytest.approx(THERMAL.ambient_temperature, abs=1e-9)


def test_drawn_samples_keep_the_ends_and_every_extreme() -> None:
    values = np.random.default_rng(3).normal(size=(10_001, 2))
    where = drawn_samples(values.shape[0], values, limit=100)
    assert where.size <= 100 + 2 + 4 and where[0] == 0 and where[-1] == 10_000
    for column in range(2):
        assert values[where, column].max() == values[:, column].max()
        assert values[where, column].min() == values[:, column].min()


def test_envelope_is_the_peak_cut_by_the_voltage_the_electrical_model_computes() -> None:
    drive = Drive(DriveRating(peak_torque=60.0, max_speed=9.0), ELECTRICAL)
    speed, low, high = torque_speed_envelope(drive, 1.0)
    assert speed[0] == -9.0 and speed[-1] == 9.0  # the speed limit, not the span asked for
    for bound in (low, high):
        voltage = np.abs(drive_currents(bound, speed, ELECTRICAL).voltage)
        at_peak = np.isclose(np.abs(bound), 60.0, rtol=1e-12)
        np.testing.assert_allclose(voltage[~at_peak], 48.0, rtol=1e-12)
        assert np.all(voltage[at_peak] <= 48.0 * (1 + 1e-12))
    assert np.any(high < 60.0) and np.any(high == 60.0)  # both limits bind somewhere
    assert np.all(low <= high)


def test_without_resistance_the_voltage_limits_the_speed_only() -> None:
    drive = Drive(DriveRating(peak_torque=60.0), DriveElectrical(4.0, 0.0, 48.0))
    speed, _, high = torque_speed_envelope(drive, 100.0)
    assert speed[-1] == pytest.approx(12.0, rel=1e-15) and np.all(high == 60.0)


@pytest.mark.parametrize(("thermal", "columns"), [(None, 2), (THERMAL, 3)])
def test_the_figure_has_a_thermal_column_only_with_thermal_data(
    thermal: WindingThermal | None, columns: int, tmp_path: Path
) -> None:
    robot = pendulum()
    drive = Drive(DriveRating(peak_torque=40.0, rated_torque=15.0), ELECTRICAL, thermal)
    result = evaluate_duty_cycle(robot, sine_cycle(1.0, 4.0, 400), [drive])
    assert (result.joints[0].thermal is not None) == (thermal is not None)
    path = plot_duty_cycle(result, [drive], [False], tmp_path / "duty.png", "a pendulum")
    with Image.open(path) as image:
        assert image.size == (round(4.6 * columns * PNG_DPI), round(3.3 * PNG_DPI))
