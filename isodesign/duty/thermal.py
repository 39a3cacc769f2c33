"""First-order winding temperature of a drive repeating a cycle.

The winding (heat capacity ``C`` [J/K]) loses heat to the ambient through ``R_th`` [K/W]:

.. math:: C \\dot T = P(t) - (T - T_{amb}) / R_{th},\\qquad \\tau_{th} = R_{th} C,

with the copper loss ``P = R I^2`` at a fixed winding resistance ``R`` (give it at the hot
temperature of interest: the model is linear in ``T``; a temperature-dependent ``R(T)`` is not
modelled). ``P`` is taken linear between samples, as the trapezoidal cycle integrals take it.
Over a step ``h`` from ``P_0`` to ``P_1`` the rise ``theta = T - T_amb`` is then exactly

.. math::

    \\theta(h) = e^{-h/\\tau}\\theta(0) + R_{th}\\bigl[P_0 (a - b) + P_1 b\\bigr],\\quad
    a = 1 - e^{-h/\\tau},\\ b = 1 - \\tau a / h.

The periodic steady state of the repeated cycle solves ``theta(0) = theta(T)`` in closed form:
``theta(0) = V / (1 - e^{-T/tau})``, with ``V`` the rise over one cycle from ``theta = 0``.
Its time mean is exactly ``R_th`` times the mean loss, i.e. ``T_amb + R_th R I_rms^2``.
Temperatures are in degrees Celsius (differences in K).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from isodesign.arrays import FloatArray
from isodesign.errors import ConfigError

BLOCK_SPAN = 20.0
"""Time constants per block of the unrolled recursion (``e^20``: far from overflow)."""
SERIES_BELOW = 1e-3
"""Below this ``h / tau`` the weight ``b`` is summed from its series (no cancellation)."""


@dataclass(frozen=True)
class WindingThermal:
    """The thermal data of one drive's winding.

    Args:
        thermal_resistance: Winding-to-ambient ``R_th`` [K/W], > 0.
        thermal_capacitance: Winding heat capacity ``C`` [J/K], > 0.
        ambient_temperature: ``T_amb`` [degC].
        max_temperature: Winding temperature limit [degC] (insulation class), if known.
    """

    thermal_resistance: float
    thermal_capacitance: float
    ambient_temperature: float = 25.0
    max_temperature: float | None = None

    def __post_init__(self) -> None:
        for name in ("thermal_resistance", "thermal_capacitance"):
            value = getattr(self, name)
            if not (np.isfinite(value) and value > 0):
                raise ConfigError(f"must be finite and > 0, got {value:g}", key=f"thermal.{name}")
        limit = self.max_temperature
        if limit is not None and not (np.isfinite(limit) and limit > self.ambient_temperature):
            raise ConfigError(
                f"must be above the ambient {self.ambient_temperature:g} degC, got {limit:g}",
                key="thermal.max_temperature",
            )

    @property
    def time_constant(self) -> float:
        """``tau_th = R_th C`` [s]."""
        return self.thermal_resistance * self.thermal_capacitance


@dataclass(frozen=True, eq=False)
class ThermalResponse:
    """Winding temperature at the samples of a cycle.

    Attributes:
        t: (M,) times [s].
        temperature: (M,) winding temperature [degC].
        mean_temperature: Time mean over the span (exact for the model) [degC].
    """

    t: FloatArray
    temperature: FloatArray
    mean_temperature: float

    @property
    def peak_temperature(self) -> float:
        """Highest sampled temperature [degC]."""
        return float(np.max(self.temperature))


def _step_weights(steps: FloatArray, tau: float) -> tuple[FloatArray, FloatArray]:
    """``a`` and ``b`` of the module docstring for each step ``h``."""
    x = steps / tau
    a = -np.expm1(-x)
    series = x / 2 - x**2 / 6 + x**3 / 24 - x**4 / 120
    b = np.where(x < SERIES_BELOW, series, 1.0 - a / np.where(x > 0, x, 1.0))
    return a, b


def _rise_from_zero(t: FloatArray, power: FloatArray, thermal: WindingThermal) -> FloatArray:
    """(N,) rise over one pass of the samples starting from ``theta = 0`` [K].

    The recursion ``theta_{k+1} = e^{-h_k/tau} theta_k + u_k`` is unrolled over blocks of at most
    :data:`BLOCK_SPAN` time constants, ``theta_k = e^{-r_k/tau} (theta_0 + sum_{j<k} u_j
    e^{r_{j+1}/tau})`` with ``r`` the time since the block's start, so that it runs as NumPy
    cumulative sums without overflow (the terms are >= 0: no cancellation)."""
    tau = thermal.time_constant
    a, b = _step_weights(np.diff(t), tau)
    inputs = thermal.thermal_resistance * (power[:-1] * (a - b) + power[1:] * b)
    elapsed = t - t[0]
    rise = np.zeros(t.size)
    first = 0
    while first < t.size - 1:
        last = int(np.searchsorted(elapsed, elapsed[first] + BLOCK_SPAN * tau, side="right")) - 1
        last = max(last, first + 1)
        since = (elapsed[first + 1 : last + 1] - elapsed[first]) / tau
        grown = np.cumsum(inputs[first:last] * np.exp(since))
        rise[first + 1 : last + 1] = np.exp(-since) * (rise[first] + grown)
        first = last
    return rise


def _check(t: FloatArray, power: FloatArray) -> tuple[FloatArray, FloatArray]:
    t, power = np.asarray(t, dtype=float), np.asarray(power, dtype=float)
    if t.ndim != 1 or t.shape != power.shape or t.size < 2 or np.any(np.diff(t) <= 0):
        raise ConfigError("losses need >= 2 samples at strictly increasing times", key="power")
    if not np.all(np.isfinite(power) & (power >= 0)):
        raise ConfigError("losses must be finite and >= 0 W", key="power")
    return t, power


def _mean(t: FloatArray, power: FloatArray, rise: FloatArray, thermal: WindingThermal) -> float:
    """Exact time mean of the temperature: integrating the model, the mean rise is
    ``R_th mean(P) - tau (theta_end - theta_start) / span``."""
    span = t[-1] - t[0]
    energy = float(np.sum(0.5 * (power[1:] + power[:-1]) * np.diff(t)))
    mean_rise = (
        thermal.thermal_resistance * energy / span
        - thermal.time_constant * (rise[-1] - rise[0]) / span
    )
    return float(thermal.ambient_temperature + mean_rise)


def periodic_temperature(
    t: FloatArray, power: FloatArray, thermal: WindingThermal
) -> ThermalResponse:
    """The periodic steady state of the cycle of losses ``power`` [W] at times ``t`` [s],
    repeated forever (the span ``t[-1] - t[0]`` is the period)."""
    t, power = _check(t, power)
    free = _rise_from_zero(t, power, thermal)
    decay = np.exp(-(t - t[0]) / thermal.time_constant)
    start = free[-1] / -np.expm1(-(t[-1] - t[0]) / thermal.time_constant)
    rise = decay * start + free
    return ThermalResponse(t, thermal.ambient_temperature + rise, _mean(t, power, rise, thermal))


def temperature_over_cycles(
    t: FloatArray,
    power: FloatArray,
    thermal: WindingThermal,
    cycles: int,
    initial_temperature: float | None = None,
) -> ThermalResponse:
    """The temperature over ``cycles`` repetitions of the cycle, from ``initial_temperature``
    [degC] (the ambient if None): ``cycles * (N - 1) + 1`` samples, for a plot."""
    t, power = _check(t, power)
    if cycles < 1:
        raise ConfigError(f"at least 1 cycle is needed, got {cycles}", key="cycles")
    free = _rise_from_zero(t, power, thermal)
    decay = np.exp(-(t - t[0]) / thermal.time_constant)
    start = thermal.ambient_temperature if initial_temperature is None else initial_temperature
    start -= thermal.ambient_temperature
    period = t[-1] - t[0]
    times, rises = [t[:1]], [np.array([start])]
    for cycle in range(cycles):
        rise = decay * start + free
        times.append(t[1:] + cycle * period)
        rises.append(rise[1:])
        start = rise[-1]
    all_t, all_rise = np.concatenate(times), np.concatenate(rises)
    all_power = np.concatenate([power[:1], *[power[1:]] * cycles])
    return ThermalResponse(
        all_t, thermal.ambient_temperature + all_rise, _mean(all_t, all_power, all_rise, thermal)
    )
