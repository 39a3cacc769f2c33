"""What every figure shares: made quickly (no pyplot, a fixed layout, fast PNG writing), the
colours of the limiting actuators and their legend.

A study draws its figures on every run, so their cost counts. Matplotlib's automatic layouts
(constrained or tight) measure every text artist and draw twice; here each figure is laid out
with fixed margins instead, axis labels and titles sit at fixed offsets (matplotlib would
otherwise measure every tick label to keep clear of them), each figure is drawn once on the Agg
canvas and written as a PNG with light zlib compression (about four times faster than the
default, files about a third larger).
"""

from __future__ import annotations

import zlib
from collections.abc import Sequence
from pathlib import Path
from typing import IO, Any

import numpy as np
from matplotlib import colormaps
from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.patches import Patch

PNG_DPI = 100
"""Resolution of the written figures: sharp on a screen and in a Markdown report."""

PNG_COMPRESSION = 1
"""zlib level of the PNG writer (1 fast ... 9 small)."""

TICKS = 6
"""At most this many ticks per axis: legible, and ticks are much of a figure's drawing time."""

_COLOURS = colormaps["tab10"].colors  # type: ignore[attr-defined]  # a ListedColormap

REQUIREMENT_COLOUR = "#e8390e"
"""A required value: a map's contour, a distribution's vertical line."""


def joint_colour(joint: int | str) -> tuple[float, float, float]:
    """The colour of actuator ``joint`` (from 1) in every plot; a redundant arm's face, the
    actuators ``"1+2"`` it saturates, gets one of a second palette, the same for the same set."""
    if isinstance(joint, str) and not joint.isdigit():
        palette = colormaps["tab20b"].colors  # type: ignore[attr-defined]  # a ListedColormap
        return palette[zlib.crc32(joint.encode()) % len(palette)]
    return _COLOURS[(int(joint) - 1) % len(_COLOURS)]


def new_figure(width: float, height: float) -> Figure:
    """An empty figure of ``width`` x ``height`` inches on its own Agg canvas."""
    figure = Figure(figsize=(width, height))
    FigureCanvasAgg(figure)
    return figure


def save_png(figure: Figure, target: str | Path | IO[bytes]) -> None:
    """Write ``figure`` as a PNG file (a path, or a binary stream)."""
    if isinstance(target, str | Path):
        Path(target).parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(
        target, format="png", dpi=PNG_DPI, pil_kwargs={"compress_level": PNG_COMPRESSION}
    )


TITLE_PAD = 6.0
"""Gap between an axes and its title [points], the title at a fixed height (``y=1``)."""


def fixed_label_positions(axes: Axes) -> None:
    """Axis labels at fixed offsets (in axes fractions) instead of clear of the tick labels,
    which matplotlib would measure on every drawing: a tenth of a figure's cost. The offsets
    leave room for tick labels of up to six characters."""
    axes.xaxis.set_label_coords(0.5, -0.11)
    axes.yaxis.set_label_coords(-0.14, 0.5)


def limit_colours(labels: Sequence[str]) -> list[Any]:
    """A colour per limiting label: a single actuator keeps its colour of every plot, a set
    of actuators (a redundant arm's face) gets one of a second palette, and beyond its 20
    shades (a 7-joint arm on a 3-D task has 21 faces of five actuators) evenly spaced hues."""
    palette = colormaps["tab20b"].colors  # type: ignore[attr-defined]  # listed: five hues of four shades, hues first
    shades = [palette[k] for shade in (0, 2, 1, 3) for k in range(shade, len(palette), 4)]
    missing = sum(not label.isdigit() for label in labels) - len(shades)
    if missing > 0:
        hues = colormaps["turbo"](np.linspace(0.05, 0.95, missing))
        shades += [tuple(float(v) for v in hue[:3]) for hue in hues]
    extra = iter(shades)
    return [joint_colour(int(label)) if label.isdigit() else next(extra) for label in labels]


def limit_handles(
    codes: Sequence[int], colours: Sequence[Any], labels: Sequence[str]
) -> list[Patch]:
    """A legend entry per limiting code: ``joint 2``, or ``joints 1+2`` for a set."""
    return [
        Patch(color=colour, label=f"joint{'s' if '+' in labels[c] else ''} {labels[c]}")
        for c, colour in zip(codes, colours, strict=True)
    ]


def bottom_legend(figure: Any, handles: Sequence[Patch]) -> list[Any]:
    """The figure's legend of ``handles`` along its bottom edge (none without handles)."""
    if not handles:
        return []
    return [
        figure.legend(handles=handles, loc="lower center", ncol=min(len(handles), 8), fontsize=9)
    ]
