"""PNG plots of the isotropy curves in the style of Bowling & Khatib's figures 6 and 9-13.

Each piece of a curve is coloured and labelled by its limiting actuator; variants drawn on
the same axes differ by line style. Figures are drawn without pyplot on a fixed layout
(:mod:`isodesign.plots.base`); the functions write a file and return its path.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator

from isodesign.analysis.ab_curve import ABCurve
from isodesign.analysis.configuration import ConfigurationAnalysis
from isodesign.analysis.surface import SpeedCurve
from isodesign.plots.base import (
    TICKS,
    TITLE_PAD,
    fixed_label_positions,
    joint_colour,
    new_figure,
    save_png,
)

_STYLES = ("-", "--", "-.", ":")
NOTE = "numbers on the curves: limiting actuator"


def _label_piece(axes: Axes, x: np.ndarray, y: np.ndarray, joint: int | str) -> None:
    middle = len(x) // 2
    axes.annotate(
        f"{joint}",
        (x[middle], y[middle]),
        textcoords="offset points",
        xytext=(4, 4),
        color=joint_colour(joint),
        fontsize=9,
        fontweight="bold",
    )


def _draw_ab(axes: Axes, curve: ABCurve, *, label: str | None = None, style: str = "-") -> None:
    for segment in curve.segments:
        xs = np.array([segment.b_start, segment.b_end])
        ys = np.array([segment.a_start, segment.a_end])
        axes.plot(xs, ys, style, color=joint_colour(segment.limit_joint), linewidth=2)
        _label_piece(
            axes, np.linspace(xs[0], xs[1], 3), np.linspace(ys[0], ys[1], 3), segment.limit_joint
        )
    if label is not None and curve.vertices:
        first = curve.vertices[0]
        axes.plot([], [], style, color="0.3", label=label)
        axes.plot([first.b], [first.a], "o", color="0.3", markersize=3)


def _draw_speed(axes: Axes, curve: SpeedCurve, style: str = "-") -> None:
    for start, end in zip(curve.vertices[:-1], curve.vertices[1:], strict=True):
        if not np.isfinite(end.e):
            axes.axhline(start.value, linestyle=style, color=joint_colour(start.joint), linewidth=2)
            continue
        e = np.linspace(start.e, end.e, 60)
        value = curve.value_at(e)
        axes.plot(e, value, style, color=joint_colour(start.joint), linewidth=2)
        _label_piece(axes, e, value, start.joint)


def _finish(axes: Axes, xlabel: str, ylabel: str) -> None:
    axes.set_xlabel(xlabel)
    axes.set_ylabel(ylabel)
    _limits_from_zero(axes)
    axes.grid(True, alpha=0.3)


def _limits_from_zero(axes: Axes) -> None:
    axes.set_autoscale_on(True)
    axes.relim()
    axes.autoscale_view()
    axes.set_xlim(left=0.0)
    axes.set_ylim(bottom=0.0)


def _save(figure: Figure, path: Path, note: str = NOTE) -> Path:
    figure.text(0.5, 0.015, note, ha="center", va="bottom", fontsize=8, color="0.4")
    save_png(figure, path)
    return path


class CurveFigure:
    """The three-panel curve figure (a-b, a-e at b = 0, b-e at a = 0), made once and redrawn
    for every configuration with :meth:`write`: the axes and their ticks, the costly part of a
    figure, are kept; only the curves, legend and title change."""

    def __init__(self) -> None:
        self.figure = new_figure(13.0, 4.3)
        self.figure.subplots_adjust(left=0.05, right=0.99, bottom=0.2, top=0.85, wspace=0.22)
        self.panels = self.figure.subplots(1, 3)
        labels = (
            ("isotropic accelerations (e = 0)", "|w-dot| [rad/s^2]", "|v-dot| [m/s^2]"),
            ("a-e (w-dot = 0)", "e (weighted speed)", "|v-dot| [m/s^2]"),
            ("b-e (v-dot = 0)", "e (weighted speed)", "|w-dot| [rad/s^2]"),
        )
        for axes, (title, xlabel, ylabel) in zip(self.panels, labels, strict=True):
            axes.set_title(title, fontsize=10, y=1.0, pad=TITLE_PAD)
            axes.xaxis.set_major_locator(MaxNLocator(TICKS))
            axes.yaxis.set_major_locator(MaxNLocator(TICKS))
            _finish(axes, xlabel, ylabel)
            fixed_label_positions(axes)
        self.figure.text(0.5, 0.015, NOTE, ha="center", va="bottom", fontsize=8, color="0.4")
        self._legend: Any = None

    def write(
        self,
        analyses: Sequence[tuple[str, ConfigurationAnalysis]],
        path: str | Path,
        *,
        title: str | None = None,
    ) -> Path:
        """Draw every variant of one configuration overlaid and write the PNG.

        Args:
            analyses: ``(variant, analysis)`` pairs of the same configuration; one line style
                each. A variant whose status is not ``ok`` draws nothing and says so in the
                legend.
            path: Output PNG file.
            title: Figure title (default: robot name, q and status of the first analysis).

        Returns:
            The written path.
        """
        ab_axes, ae_axes, be_axes = self.panels
        for axes in self.panels:
            for artist in [*axes.lines, *axes.texts]:
                artist.remove()
        if self._legend is not None:
            self._legend.remove()
            self._legend = None
        for k, (label, analysis) in enumerate(analyses):
            style = _STYLES[k % len(_STYLES)]
            ok = analysis.status == "ok"
            _draw_ab(ab_axes, analysis.ab_curve, style=style)
            if ok:
                _draw_speed(ae_axes, analysis.surface.a_e_curve, style)
                _draw_speed(be_axes, analysis.surface.b_e_curve, style)
            if label:
                shown = label if ok else f"{label} ({analysis.status})"
                ab_axes.plot([], [], style, color="0.3", label=shown)
        for axes in self.panels:
            _limits_from_zero(axes)
        if any(label for label, _ in analyses):
            self._legend = self.figure.legend(loc="lower left", ncol=4, fontsize=8)
        if title is None:
            first = analyses[0][1]
            q = ", ".join(f"{v:.3g}" for v in first.q)
            title = f"{first.robot.name}  q = [{q}] rad  ({first.status})"
        self.figure.suptitle(title, fontsize=11)
        path = Path(path)
        save_png(self.figure, path)
        return path


def plot_configuration_curves(
    analyses: Sequence[tuple[str, ConfigurationAnalysis]],
    path: str | Path,
    *,
    title: str | None = None,
) -> Path:
    """Every variant of one configuration overlaid on the three panels of :class:`CurveFigure`."""
    return CurveFigure().write(analyses, path, title=title)


def plot_isotropy_curves(
    analysis: ConfigurationAnalysis, path: str | Path, *, title: str | None = None
) -> Path:
    """The a-b, a-e and b-e curves of one analysis (:func:`plot_configuration_curves`).

    A singular or overloaded configuration gives empty panels with the status in the title.
    """
    return plot_configuration_curves([("", analysis)], path, title=title)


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
    figure = new_figure(6.0, 4.5)
    figure.subplots_adjust(left=0.12, right=0.97, bottom=0.16, top=0.9)
    axes = figure.subplots()
    for k, (label, curve) in enumerate(curves):
        _draw_ab(axes, curve, label=label, style=_STYLES[k % len(_STYLES)])
    _finish(axes, "|w-dot| [rad/s^2]", "|v-dot| [m/s^2]")
    if curves:
        axes.legend()
    if title:
        axes.set_title(title, fontsize=10)
    return _save(figure, path)
