"""PNG plots of the isotropy curves in the style of Bowling & Khatib's figures 6 and 9-13.

Each piece of a curve is coloured and labelled by its limiting actuator. Matplotlib runs on
the Agg backend (no display needed); the functions write a file and return its path.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from isodesign.analysis.ab_curve import ABCurve
from isodesign.analysis.configuration import ConfigurationAnalysis
from isodesign.analysis.surface import SpeedCurve

_COLOURS = plt.get_cmap("tab10").colors


def _colour(joint: int) -> tuple[float, float, float]:
    return _COLOURS[(joint - 1) % len(_COLOURS)]


def _label_piece(axes: Axes, x: np.ndarray, y: np.ndarray, joint: int) -> None:
    middle = len(x) // 2
    axes.annotate(
        f"{joint}",
        (x[middle], y[middle]),
        textcoords="offset points",
        xytext=(4, 4),
        color=_colour(joint),
        fontsize=9,
        fontweight="bold",
    )


def _draw_ab(axes: Axes, curve: ABCurve, *, label: str | None = None, style: str = "-") -> None:
    for segment in curve.segments:
        xs = np.array([segment.b_start, segment.b_end])
        ys = np.array([segment.a_start, segment.a_end])
        axes.plot(xs, ys, style, color=_colour(segment.limit_joint), linewidth=2)
        _label_piece(axes, np.linspace(*xs, 3), np.linspace(*ys, 3), segment.limit_joint)
    if label is not None and curve.vertices:
        first = curve.vertices[0]
        axes.plot([], [], style, color="0.3", label=label)
        axes.plot([first.b], [first.a], "o", color="0.3", markersize=3)


def _draw_speed(axes: Axes, curve: SpeedCurve) -> None:
    for start, end in zip(curve.vertices[:-1], curve.vertices[1:], strict=True):
        if not np.isfinite(end.e):
            axes.axhline(start.value, color=_colour(start.joint), linewidth=2)
            continue
        e = np.linspace(start.e, end.e, 60)
        value = curve.value_at(e)
        axes.plot(e, value, color=_colour(start.joint), linewidth=2)
        _label_piece(axes, e, value, start.joint)


def _finish(axes: Axes, xlabel: str, ylabel: str) -> None:
    axes.set_xlabel(xlabel)
    axes.set_ylabel(ylabel)
    axes.set_xlim(left=0.0)
    axes.set_ylim(bottom=0.0)
    axes.grid(True, alpha=0.3)


def _save(figure: Figure, path: Path) -> Path:
    # supxlabel: constrained layout keeps the note clear of the axis labels
    figure.supxlabel("numbers on the curves: limiting actuator", fontsize=8, color="0.4")
    path.parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(path, dpi=120)
    plt.close(figure)
    return path


def plot_isotropy_curves(
    analysis: ConfigurationAnalysis, path: str | Path, *, title: str | None = None
) -> Path:
    """Three panels: the a-b curve, the a-e curve (b = 0) and the b-e curve (a = 0).

    Numbers on the curves are the limiting actuators. A singular or overloaded configuration
    gives empty panels with the status in the title.

    Args:
        analysis: The analysed configuration.
        path: Output PNG file.
        title: Figure title (default: robot name, q and status).

    Returns:
        The written path.
    """
    path = Path(path)
    figure, (ab_axes, ae_axes, be_axes) = plt.subplots(1, 3, figsize=(13, 4), layout="constrained")
    _draw_ab(ab_axes, analysis.ab_curve)
    _finish(ab_axes, "|w-dot| [rad/s^2]", "|v-dot| [m/s^2]")
    ab_axes.set_title("isotropic accelerations (e = 0)")
    _draw_speed(ae_axes, analysis.surface.a_e_curve)
    _finish(ae_axes, "e (weighted speed)", "|v-dot| [m/s^2]")
    ae_axes.set_title("a-e (w-dot = 0)")
    _draw_speed(be_axes, analysis.surface.b_e_curve)
    _finish(be_axes, "e (weighted speed)", "|w-dot| [rad/s^2]")
    be_axes.set_title("b-e (v-dot = 0)")
    if title is None:
        q = ", ".join(f"{v:.3g}" for v in analysis.q)
        title = f"{analysis.robot.name}  q = [{q}] rad  ({analysis.status})"
    figure.suptitle(title)
    return _save(figure, path)


def plot_ab_curves(
    curves: Sequence[tuple[str, ABCurve]], path: str | Path, *, title: str | None = None
) -> Path:
    """Overlay several a-b curves (e.g. the paper's base design against +15 % on joints 2, 3).

    Args:
        curves: ``(label, curve)`` pairs; each variant gets its own line style, each piece
            the colour and number of its limiting actuator.
        path: Output PNG file.
        title: Figure title.

    Returns:
        The written path.
    """
    path = Path(path)
    figure, axes = plt.subplots(figsize=(6, 4.5), layout="constrained")
    styles = ["-", "--", "-.", ":"]
    for k, (label, curve) in enumerate(curves):
        _draw_ab(axes, curve, label=label, style=styles[k % len(styles)])
    _finish(axes, "|w-dot| [rad/s^2]", "|v-dot| [m/s^2]")
    if curves:
        axes.legend()
    if title:
        axes.set_title(title)
    return _save(figure, path)
