"""Cycle statistics against closed forms integrated independently (scipy quad) on an analytic
cycle: the one-joint arm of ``duty_support.pendulum`` on ``q = q0 + A sin(omega t)``."""

from __future__ import annotations

import numpy as np
import pytest
from duty_support import (
    GRAVITY,
    PENDULUM_LENGTH,
    PENDULUM_MASS,
    pendulum,
    pendulum_inertia,
    sine_cycle,
)
from scipy.integrate import quad
from scipy.optimize import minimize_scalar

from isodesign.duty.statistics import cubic_mean_torque, cycle_statistics
from isodesign.duty.torques import cycle_torques
from isodesign.duty.trajectory import Trajectory, cycle_weights
from isodesign.errors import ConfigError

AMPLITUDE, OMEGA, OFFSET = 0.9, 2 * np.pi / 1.6, 0.3
PERIOD = 2 * np.pi / OMEGA
SAMPLES = 40_000
ROBOT = pendulum()


def q(t: float) -> float:
    return OFFSET + AMPLITUDE * np.sin(OMEGA * t)


def qd(t: float) -> float:
    return AMPLITUDE * OMEGA * np.cos(OMEGA * t)


def tau(t: float) -> float:
    qdd = -AMPLITUDE * OMEGA**2 * np.sin(OMEGA * t)
    return pendulum_inertia(ROBOT) * qdd + PENDULUM_MASS * GRAVITY * PENDULUM_LENGTH * np.cos(q(t))


def integral(function, *, kinks: bool = True) -> float:
    points = [PERIOD / 4, 3 * PERIOD / 4] if kinks else None
    value, _ = quad(function, 0.0, PERIOD, points=points, epsabs=1e-13, epsrel=1e-13, limit=400)
    return value


@pytest.fixture(scope="module")
def statistics():
    cycle = sine_cycle(AMPLITUDE, OMEGA, SAMPLES, OFFSET)
    return cycle_statistics(cycle_torques(ROBOT, cycle)).joints[0]


def test_rms_torque_equals_its_closed_form(statistics) -> None:
    expected = np.sqrt(integral(lambda t: tau(t) ** 2, kinks=False) / PERIOD)
    assert statistics.rms_torque == pytest.approx(expected, rel=1e-10)


def test_cubic_mean_torque_equals_its_closed_form(statistics) -> None:
    weighted = integral(lambda t: abs(tau(t)) ** 3 * abs(qd(t)))
    expected = np.cbrt(weighted / integral(lambda t: abs(qd(t))))
    assert statistics.cubic_mean_torque == pytest.approx(expected, rel=1e-9)
    # the speed weighting matters here: the time-weighted cubic mean differs
    by_time = np.cbrt(integral(lambda t: abs(tau(t)) ** 3, kinks=False) / PERIOD)
    assert abs(by_time - expected) > 1e-3 * expected


def test_speeds_work_and_peak_equal_their_closed_forms(statistics) -> None:
    assert statistics.max_speed == pytest.approx(AMPLITUDE * OMEGA, rel=1e-12)
    # |qd| has kinks where qd changes sign: the trapezoid errs by O(h^2) there
    assert statistics.mean_speed == pytest.approx(2 * AMPLITUDE * OMEGA / np.pi, rel=1e-8)
    power = [integral(lambda t, sign=sign: max(sign * tau(t) * qd(t), 0.0)) for sign in (1.0, -1.0)]
    assert statistics.positive_work == pytest.approx(power[0], rel=1e-8)
    assert statistics.regenerated_work == pytest.approx(power[1], rel=1e-8)
    # the rigid arm returns all its work over a closed cycle
    assert statistics.positive_work == pytest.approx(statistics.regenerated_work, rel=1e-9)
    grid = np.linspace(0.0, PERIOD, 20001)
    start = grid[np.argmax(np.abs([tau(t) for t in grid]))]
    peak = minimize_scalar(
        lambda t: -abs(tau(t)),
        bounds=(start - 1e-3, start + 1e-3),
        method="bounded",
        options={"xatol": 1e-12},
    )
    assert statistics.peak_torque == pytest.approx(abs(tau(peak.x)), rel=1e-8)
    assert statistics.peak_torque_time == pytest.approx(peak.x, abs=2 * PERIOD / SAMPLES)


def test_a_cycle_without_motion_falls_back_to_time_weighting() -> None:
    t = np.array([0.0, 0.5, 2.0, 3.0])
    torque = np.array([[1.0], [2.0], [-3.0], [1.0]])
    weights = cycle_weights(t)
    expected = np.cbrt(np.sum(weights * np.abs(torque[:, 0]) ** 3) / 3.0)
    assert cubic_mean_torque(torque, np.zeros_like(torque), weights)[0] == pytest.approx(expected)
    held = Trajectory("hold", t, np.full((4, 1), 0.4), np.zeros((4, 1)), np.zeros((4, 1)), None)
    stats = cycle_statistics(cycle_torques(ROBOT, held)).joints[0]
    gravity = PENDULUM_MASS * GRAVITY * PENDULUM_LENGTH * np.cos(0.4)
    assert stats.cubic_mean_torque == pytest.approx(gravity, rel=1e-12)
    assert stats.rms_torque == pytest.approx(gravity, rel=1e-12)
    assert stats.positive_work == stats.regenerated_work == 0.0


def test_trapezoidal_weights_sum_to_the_period() -> None:
    t = np.array([0.2, 0.3, 0.7, 1.9])
    np.testing.assert_allclose(cycle_weights(t), [0.05, 0.25, 0.8, 0.6])


def test_wrong_joint_names_are_refused() -> None:
    cycle = sine_cycle(AMPLITUDE, OMEGA, 16)
    with pytest.raises(ConfigError, match="2 joint names"):
        cycle_statistics(cycle_torques(ROBOT, cycle), ["a", "b"])
