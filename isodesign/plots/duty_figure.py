"""The figure of one duty cycle on one set of drives: a row per joint with

- the torque over time, with the drive's rated torque, repeated peak torque and the cycle's
  RMS torque as horizontal lines;
- the torque-speed plane: the cycle's operating points (q̇, τ), its RMS point (mean |q̇|,
  RMS τ) and the drive's envelope (the repeated peak up to the speed limit, the voltage limit
  ``|R τ / k_t + k_t q̇| <= V_bus`` where electrical data exist), the rated torque dashed;
- where thermal data exist, the winding temperature from the ambient over repeated cycles, up to
  :data:`WARM_UP_TIME_CONSTANTS` thermal time constants: per cycle the band between its lowest
  and highest temperature, with the periodic steady state's peak and the winding limit.

The warm-up is exact for the first-order model (:mod:`isodesign.duty.thermal`): from the
ambient, ``T(kT + s) = T_p(s) - theta_p(0) e^{-(kT + s)/tau}``, ``T_p`` the periodic steady
state and ``theta_p(0)`` its rise at the cycle's start.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np
from matplotlib.artist import Artist
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from numpy.typing import NDArray

from isodesign.arrays import FloatArray
from isodesign.duty.evaluation import Drive, DutyCycleResult
from isodesign.duty.thermal import ThermalResponse, WindingThermal
from isodesign.plots.base import TICKS, joint_colour, new_figure, save_png

WARM_UP_TIME_CONSTANTS = 5.0
"""The warm-up panel spans this many thermal time constants (99.3 % of the way to the steady
state), and at least :data:`WARM_UP_MIN_CYCLES` cycles."""
WARM_UP_MIN_CYCLES = 3
WARM_UP_CYCLES_DRAWN = 300
"""At most this many cycles' bands are evaluated (evenly spaced over the span)."""
SAMPLES_PER_CYCLE = 2000
"""At most this many samples of a cycle are drawn (evenly strided, the extremes kept)."""
Colour = tuple[float, float, float]
"""An RGB colour."""
RATED_COLOUR, PEAK_COLOUR, RMS_COLOUR, WARM_COLOUR = "#1f77b4", "#e8390e", "#2ca02c", "#ff7f0e"


def drawn_samples(
    count: int, values: FloatArray, limit: int = SAMPLES_PER_CYCLE
) -> NDArray[np.int64]:
    """Indices of at most ``limit`` evenly strided samples of ``count``, with the first, the
    last and those of the extremes of ``values`` ((count,) or (count, n)) added."""
    stride = max(1, -(-count // limit))
    extremes = np.concatenate(
        [np.argmax(values, axis=0).ravel(), np.argmin(values, axis=0).ravel()]
    )
    every = np.concatenate([np.arange(0, count, stride), [count - 1], extremes])
    return np.unique(every).astype(np.int64)


def warm_up_band(
    periodic: ThermalResponse, thermal: WindingThermal, cycles: int
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """From the ambient, per drawn cycle (at most :data:`WARM_UP_CYCLES_DRAWN` of ``cycles``):
    its start time [s] and its lowest and highest winding temperature [degC] (module docstring);
    over :func:`drawn_samples` of each cycle."""
    t = periodic.t - periodic.t[0]
    period = float(t[-1])
    rise0 = float(periodic.temperature[0] - thermal.ambient_temperature)
    drawn = np.unique(np.linspace(0, cycles - 1, min(cycles, WARM_UP_CYCLES_DRAWN)).round())
    where = drawn_samples(t.size, periodic.temperature)
    start = drawn * period
    at = start[:, None] + t[None, where]
    temperature = periodic.temperature[None, where] - rise0 * np.exp(-at / thermal.time_constant)
    return start, temperature.min(axis=1), temperature.max(axis=1)


def warm_up_cycles(period: float, thermal: WindingThermal) -> int:
    """How many cycles the warm-up panel spans (module docstring)."""
    return max(
        WARM_UP_MIN_CYCLES, int(np.ceil(WARM_UP_TIME_CONSTANTS * thermal.time_constant / period))
    )


def torque_speed_envelope(
    drive: Drive, speed_span: float
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """The drive's envelope in the torque-speed plane: (speeds, lowest, highest torque) over
    the speed limit (or ``speed_span`` if none is stated): the repeated peak torque, cut by the
    voltage limit where electrical data exist."""
    peak = drive.rating.peak_torque
    speed_limit = drive.rating.max_speed
    e = drive.electrical
    if e is not None and e.resistance == 0.0:
        no_load = e.bus_voltage / abs(e.torque_constant)
        speed_limit = no_load if speed_limit is None else min(speed_limit, no_load)
    top = speed_span if speed_limit is None else speed_limit
    speed = np.linspace(-top, top, 401)
    high = np.full(speed.size, np.inf if peak is None else peak)
    low = -high
    if e is not None and e.resistance > 0.0:
        k = abs(e.torque_constant)
        high = np.minimum(high, k * (e.bus_voltage - k * speed) / e.resistance)
        low = np.maximum(low, k * (-e.bus_voltage - k * speed) / e.resistance)
    return speed, low, high


def _time_panel(
    axes: Axes, t: FloatArray, torque: FloatArray, drive: Drive | None, rms: float, colour: Colour
) -> None:
    axes.plot(t, torque, color=colour, linewidth=0.9)
    lines = [(rms, RMS_COLOUR, ":", "RMS")]
    if drive is not None and drive.rating.rated_torque is not None:
        lines.append((drive.rating.rated_torque, RATED_COLOUR, "--", "rated"))
    if drive is not None and drive.rating.peak_torque is not None:
        lines.append((drive.rating.peak_torque, PEAK_COLOUR, "-", "repeated peak"))
    for value, line_colour, style, label in lines:
        axes.axhline(value, color=line_colour, linestyle=style, linewidth=1.0, label=label)
        if label != "RMS":
            axes.axhline(-value, color=line_colour, linestyle=style, linewidth=1.0)


def _plane_panel(
    axes: Axes,
    speed: FloatArray,
    torque: FloatArray,
    drive: Drive | None,
    rms_point: tuple[float, float],
    colour: Colour,
) -> None:
    axes.plot(speed, torque, color=colour, linewidth=0.8, label="cycle")
    axes.plot(
        *rms_point, marker="*", markersize=11, color=RMS_COLOUR, linestyle="", label="RMS point"
    )
    if drive is not None:
        span = 1.2 * max(float(np.max(np.abs(speed))), 1e-9)
        ws, low, high = torque_speed_envelope(drive, span)
        if np.all(np.isfinite(high)):
            axes.plot(
                np.concatenate([ws, ws[::-1], ws[:1]]),
                np.concatenate([high, low[::-1], high[:1]]),
                color=PEAK_COLOUR,
                linewidth=1.2,
                label="envelope",
            )
        rated = drive.rating.rated_torque
        if rated is not None:
            for value in (rated, -rated):
                axes.plot(
                    [-ws[-1], ws[-1]],
                    [value, value],
                    color=RATED_COLOUR,
                    linestyle="--",
                    linewidth=1.0,
                )


def _thermal_panel(axes: Axes, periodic: ThermalResponse, thermal: WindingThermal) -> None:
    cycles = warm_up_cycles(float(periodic.t[-1] - periodic.t[0]), thermal)
    start, low, high = warm_up_band(periodic, thermal, cycles)
    edges = np.append(start, cycles * float(periodic.t[-1] - periodic.t[0]))
    axes.fill_between(
        edges,
        np.append(low, low[-1]),
        np.append(high, high[-1]),
        step="post",
        color=WARM_COLOUR,
        alpha=0.6,
        linewidth=0,
    )
    for bound in (low, high):
        axes.step(
            edges, np.append(bound, bound[-1]), where="post", color=WARM_COLOUR, linewidth=0.8
        )
    axes.axhline(
        float(np.max(periodic.temperature)),
        color=WARM_COLOUR,
        linestyle=":",
        linewidth=1.0,
        label="steady peak",
    )
    if thermal.max_temperature is not None:
        axes.axhline(
            thermal.max_temperature, color=PEAK_COLOUR, linewidth=1.0, label="winding limit"
        )


def plot_duty_cycle(
    result: DutyCycleResult,
    drives: Sequence[Drive | None],
    prismatic: Sequence[bool],
    path: Path,
    title: str,
) -> Path:
    """Draw the figure of ``result`` (one cycle on ``drives``, base to tip) to ``path``."""
    joints = result.joints
    thermal = [
        d.thermal if d is not None and j.thermal is not None else None
        for d, j in zip(drives, joints, strict=True)
    ]
    columns = 3 if any(th is not None for th in thermal) else 2
    figure = new_figure(4.6 * columns, 2.3 * len(joints) + 1.0)
    figure.subplots_adjust(
        left=0.07,
        right=0.98,
        top=1 - 0.8 / (2.3 * len(joints) + 1.0),
        bottom=0.5 / (2.3 * len(joints) + 1.0),
        hspace=0.45,
        wspace=0.25,
    )
    figure.suptitle(title, fontsize=11, y=1 - 0.12 / figure.get_figheight(), va="top")
    trajectory = result.torques.trajectory
    where = drawn_samples(trajectory.count, result.torques.torque, limit=20 * SAMPLES_PER_CYCLE)
    t = trajectory.t[where]
    for j, (joint, drive) in enumerate(zip(joints, drives, strict=True)):
        s, colour = joint.statistics, joint_colour(j + 1)
        torque_unit, speed_unit = ("N", "m/s") if prismatic[j] else ("N*m", "rad/s")
        torque, speed = result.torques.torque[where, j], trajectory.qd[where, j]
        time_axes = figure.add_subplot(len(joints), columns, j * columns + 1)
        _time_panel(time_axes, t, torque, drive, s.rms_torque, colour)
        time_axes.set_ylabel(f"{s.joint}: τ [{torque_unit}]", fontsize=8)
        plane = figure.add_subplot(len(joints), columns, j * columns + 2)
        _plane_panel(plane, speed, torque, drive, (s.mean_speed, s.rms_torque), colour)
        plane.set_ylabel(f"τ [{torque_unit}]", fontsize=8)
        if j == len(joints) - 1:
            time_axes.set_xlabel("t [s]", fontsize=8)
            plane.set_xlabel(f"q̇ [{speed_unit}]", fontsize=8)
        axes_list = [time_axes, plane]
        winding = thermal[j]
        if winding is not None and joint.thermal is not None:
            heat = figure.add_subplot(len(joints), columns, j * columns + 3)
            _thermal_panel(heat, joint.thermal, winding)
            heat.set_ylabel("winding [degC]", fontsize=8)
            heat.set_xlabel("t from the ambient [s]", fontsize=8)
            axes_list.append(heat)
        for axes in axes_list:
            axes.tick_params(labelsize=7)
            axes.locator_params(nbins=TICKS)
    _legend(figure, thermal=columns == 3)
    save_png(figure, path)
    return path


def _legend(figure: Figure, thermal: bool) -> None:
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    handles: list[Artist] = [
        Line2D([], [], color=PEAK_COLOUR, label="repeated peak torque; envelope"),
        Line2D([], [], color=RATED_COLOUR, linestyle="--", label="rated torque"),
        Line2D([], [], color=RMS_COLOUR, linestyle=":", label="RMS torque"),
        Line2D([], [], color=RMS_COLOUR, marker="*", linestyle="", label="RMS point"),
    ]
    if thermal:
        handles += [
            Patch(color=WARM_COLOUR, alpha=0.6, label="winding, per cycle"),
            Line2D([], [], color=WARM_COLOUR, linestyle=":", label="steady peak"),
            Line2D([], [], color=PEAK_COLOUR, label="winding limit"),
        ]
    figure.legend(
        handles=handles,
        loc="upper center",
        ncol=len(handles),
        fontsize=8,
        bbox_to_anchor=(0.5, 1 - 0.4 / figure.get_figheight()),
        frameon=False,
    )
