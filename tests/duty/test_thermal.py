"""The winding-temperature model against its closed forms and an independent ODE integration."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from isodesign.duty.electrical import DriveElectrical, drive_currents, electrical_statistics
from isodesign.duty.thermal import WindingThermal, periodic_temperature, temperature_over_cycles
from isodesign.duty.trajectory import cycle_weights
from isodesign.errors import ConfigError

THERMAL = WindingThermal(thermal_resistance=0.8, thermal_capacitance=60.0, ambient_temperature=30.0)
ELECTRICAL = DriveElectrical(torque_constant=4.0, resistance=0.35, bus_voltage=48.0)


def irregular_cycle() -> tuple[np.ndarray, np.ndarray]:
    """Times with steps both below and above the series threshold of h / tau, and a current of
    a sine, a hold and a pulse (so that the losses have kinks and jumps between samples)."""
    t = np.concatenate([np.linspace(0.0, 2.0, 201), np.linspace(2.0, 6.0, 21)[1:], [6.01, 7.0]])
    current = 3.0 * np.sin(2.0 * t) ** 2 + np.where((t > 2.5) & (t < 4.0), 6.0, 0.0)
    return t, current


def losses(current: np.ndarray) -> np.ndarray:
    return ELECTRICAL.resistance * current**2


def integrate(t: np.ndarray, power: np.ndarray, start: float) -> tuple[np.ndarray, float]:
    """C dT/dt = P - (T - T_amb) / R_th with P linear between samples, by DOP853 restarted at
    every sample (P is smooth within a step): the temperature at the samples and its time mean
    (the integral of T carried as a second state)."""
    temperatures, state = [start], np.array([start, 0.0])
    for k in range(t.size - 1):

        def slope(time: float, y: np.ndarray, k: int = k) -> np.ndarray:
            share = (time - t[k]) / (t[k + 1] - t[k])
            loss = power[k] + share * (power[k + 1] - power[k])
            rise = y[0] - THERMAL.ambient_temperature
            return np.array([(loss - rise / 0.8) / THERMAL.thermal_capacitance, y[0]])

        step = solve_ivp(slope, (t[k], t[k + 1]), state, method="DOP853", rtol=1e-13, atol=1e-13)
        state = step.y[:, -1]
        temperatures.append(state[0])
    return np.array(temperatures), state[1] / (t[-1] - t[0])


def test_a_constant_loss_gives_the_step_response() -> None:
    t = np.linspace(0.0, 10.0, 11)
    power = np.full(t.size, 25.0)
    response = temperature_over_cycles(t, power, THERMAL, cycles=20)
    tau = THERMAL.time_constant
    expected = THERMAL.ambient_temperature + 0.8 * 25.0 * (1.0 - np.exp(-response.t / tau))
    np.testing.assert_allclose(response.temperature, expected, rtol=1e-13)
    assert response.t[-1] == pytest.approx(200.0)


def test_periodic_state_repeats_and_matches_an_independent_integration() -> None:
    t, current = irregular_cycle()
    power = losses(current)
    response = periodic_temperature(t, power, THERMAL)
    temperatures, _ = integrate(t, power, response.temperature[0])
    np.testing.assert_allclose(response.temperature, temperatures, rtol=1e-11)
    assert response.temperature[-1] == pytest.approx(response.temperature[0], rel=1e-12)
    assert response.peak_temperature > response.temperature[0]


def test_periodic_mean_is_ambient_plus_r_th_times_r_i_rms_squared() -> None:
    t, current = irregular_cycle()
    response = periodic_temperature(t, losses(current), THERMAL)
    stats = electrical_statistics(
        t,
        cycle_weights(t),
        drive_currents(current * ELECTRICAL.torque_constant, 0 * t, ELECTRICAL),
        ELECTRICAL,
    )
    exact = THERMAL.ambient_temperature + 0.8 * ELECTRICAL.resistance * stats.rms_current**2
    assert response.mean_temperature == pytest.approx(exact, rel=1e-13)
    _, mean = integrate(t, losses(current), response.temperature[0])
    assert mean == pytest.approx(exact, rel=1e-11)


def test_repeated_cycles_approach_the_periodic_state() -> None:
    t, current = irregular_cycle()
    power = losses(current)
    periodic = periodic_temperature(t, power, THERMAL)
    cycles = 60
    warm = temperature_over_cycles(t, power, THERMAL, cycles=cycles)
    assert warm.temperature.size == cycles * (t.size - 1) + 1
    last = warm.temperature[-t.size :]
    gap = abs(warm.temperature[0] - periodic.temperature[0])
    decay = np.exp(-(cycles - 1) * (t[-1] - t[0]) / THERMAL.time_constant)
    np.testing.assert_allclose(
        last - periodic.temperature,
        -gap * decay * np.exp(-(t - t[0]) / THERMAL.time_constant),
        atol=1e-9,
    )
    hot = temperature_over_cycles(
        t, power, THERMAL, cycles=1, initial_temperature=periodic.temperature[0]
    )
    np.testing.assert_allclose(hot.temperature, periodic.temperature, rtol=1e-13)


@pytest.mark.parametrize(
    ("arguments", "key"),
    [
        ({"thermal_resistance": 0.0, "thermal_capacitance": 1.0}, "thermal.thermal_resistance"),
        ({"thermal_resistance": 1.0, "thermal_capacitance": -1.0}, "thermal.thermal_capacitance"),
        (
            {"thermal_resistance": 1.0, "thermal_capacitance": 1.0, "max_temperature": 20.0},
            "thermal.max_temperature",
        ),
    ],
)
def test_bad_thermal_data_are_refused(arguments: dict, key: str) -> None:
    with pytest.raises(ConfigError) as error:
        WindingThermal(**arguments)
    assert error.value.key == key


def test_negative_losses_are_refused() -> None:
    with pytest.raises(ConfigError, match=">= 0 W"):
        periodic_temperature(np.array([0.0, 1.0]), np.array([1.0, -1.0]), THERMAL)
