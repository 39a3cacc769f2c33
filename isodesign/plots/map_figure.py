"""The figure of a grid study's maps, built once and redrawn for every variant.

Two rows over the map joints ``(qi, qj)``: a_iso, b_iso and e_max (with the required value as
a contour), and under each the actuator that limits it. Cells without a value are coloured by
why. The axes, colour bars and ticks are made once per study (the costly part of a figure);
each variant only sets new cell values, titles, contours and legend, then writes its PNG.
"""

from __future__ import annotations

import warnings
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.colors import BoundaryNorm, ListedColormap
from matplotlib.patches import Patch
from matplotlib.ticker import MaxNLocator
from numpy.typing import NDArray

from isodesign.plots.base import (
    REQUIREMENT_COLOUR,
    TICKS,
    TITLE_PAD,
    bottom_legend,
    fixed_label_positions,
    limit_colours,
    limit_handles,
    new_figure,
    save_png,
)

BLANK_KINDS = ("singular", "out of limits", "singular or out of limits")
"""Why a map cell has no value, in the order of its code (1, 2, 3; 0 = it has one)."""
BLANK_COLOURS = ("0.6", "#f2c6c6", "#c9b6d9")


class MapFigure:
    """The two-row map figure of one study, redrawn per variant with :meth:`write`.

    Args:
        x: (nj,) values of the horizontal joint [deg]; ``y``: (ni,) of the vertical one.
        labels: ``(metric, colour-bar label)`` of the three columns.
        axis_names: ``(vertical, horizontal)`` axis labels.
    """

    def __init__(
        self,
        x: NDArray[np.float64],
        y: NDArray[np.float64],
        labels: Sequence[tuple[str, str]],
        axis_names: tuple[str, str],
    ):
        self.figure = new_figure(15.0, 8.2)
        self.figure.subplots_adjust(
            left=0.05, right=0.93, bottom=0.13, top=0.9, wspace=0.42, hspace=0.3
        )
        self.panels = self.figure.subplots(2, len(labels), sharex=True, sharey=True)
        self.labels = labels
        empty = np.full((len(y), len(x)), np.nan)
        blank_cmap = ListedColormap(BLANK_COLOURS)
        blank_norm = BoundaryNorm(np.arange(0.5, len(BLANK_KINDS) + 1.5), len(BLANK_KINDS))
        self.values, self.bars, self.joints, self.blanks = [], [], [], []
        for column, (metric, label) in enumerate(labels):
            top, bottom = self.panels[0, column], self.panels[1, column]
            mesh = top.pcolormesh(x, y, empty, shading="nearest", cmap="viridis")
            # inside the panel's own width, so both rows keep the same panel sizes
            bar = self.figure.colorbar(mesh, cax=top.inset_axes((1.03, 0.0, 0.05, 1.0)))
            bar.set_label(label)
            bar.locator = MaxNLocator(TICKS)
            self.values.append(mesh)
            self.bars.append(bar)
            self.joints.append(bottom.pcolormesh(x, y, empty, shading="nearest"))
            bottom.set_title(f"actuator limiting {metric}", fontsize=10, y=1.0, pad=TITLE_PAD)
            for panel in (top, bottom):
                self.blanks.append(
                    panel.pcolormesh(
                        x, y, empty, shading="nearest", cmap=blank_cmap, norm=blank_norm
                    )
                )
                panel.xaxis.set_major_locator(MaxNLocator(TICKS))
                panel.yaxis.set_major_locator(MaxNLocator(TICKS))
                fixed_label_positions(panel)
            bottom.set_xlabel(axis_names[1])
            if column == 0:
                top.set_ylabel(axis_names[0])
                bottom.set_ylabel(axis_names[0])
        self.x, self.y = x, y
        self._transient: list[Any] = []

    def write(
        self,
        path: Path | Any,
        title: str,
        maps: Sequence[Any],
        joint_labels: Sequence[str],
        levels: Mapping[str, Sequence[tuple[str, float]]],
    ) -> None:
        """Draw ``maps`` (one :class:`~isodesign.plots.worst_case.WorstCaseMap` per column) and
        write the PNG to ``path`` (a path or a binary stream).

        ``joint_labels[code]`` names the actuator (``"2"``) or actuators (``"1+2"``) of a
        limiting code of the maps (0: none); each one present gets a colour and a legend entry.
        """
        for artist in self._transient:
            artist.remove()
        self._transient = []
        present = sorted({int(c) for m in maps for c in np.unique(m.joints) if c})
        colours = limit_colours([joint_labels[c] for c in present])
        category = np.zeros(len(joint_labels), dtype=float)
        category[present] = np.arange(1, len(present) + 1)
        joint_cmap = ListedColormap(colours or ["white"])
        joint_norm = BoundaryNorm(np.arange(0.5, max(len(present), 1) + 1.5), max(len(present), 1))
        for column, ((metric, _), worst) in enumerate(zip(self.labels, maps, strict=True)):
            top = self.panels[0, column]
            values = worst.values
            finite = values[np.isfinite(values)]
            shown = np.where(np.isposinf(values), finite.max() if finite.size else np.nan, values)
            mesh = self.values[column]
            mesh.set_array(np.ma.masked_invalid(shown))
            self.bars[column].ax.set_visible(bool(finite.size))
            if finite.size:
                mesh.set_clim(finite.min(), finite.max())
            joints = self.joints[column]
            joints.set_cmap(joint_cmap)
            joints.set_norm(joint_norm)
            joints.set_array(np.ma.masked_equal(category[worst.joints], 0))
            for blank in self.blanks[2 * column : 2 * column + 2]:
                blank.set_array(np.ma.masked_equal(worst.blank, 0))
            required = levels.get(metric, [])
            if finite.size or np.any(worst.blank):
                top.set_title(
                    metric + _requirement_note(finite, required), fontsize=10, y=1.0, pad=TITLE_PAD
                )
            else:
                top.set_title(
                    f"{metric}: not defined for this task", fontsize=10, y=1.0, pad=TITLE_PAD
                )
            for _, level in required:
                if finite.size and finite.min() < level < finite.max():
                    with warnings.catch_warnings():
                        warnings.simplefilter("ignore", UserWarning)
                        contour = top.contour(
                            self.x, self.y, shown, levels=[level], colors=REQUIREMENT_COLOUR
                        )
                    self._transient.append(contour)
        handles = limit_handles(present, colours, joint_labels) + _legend(maps, bool(levels))
        self._transient.extend(bottom_legend(self.figure, handles))
        self.figure.suptitle(title, fontsize=12)
        save_png(self.figure, path)


def _requirement_note(finite: NDArray[np.float64], levels: Sequence[tuple[str, float]]) -> str:
    """``(required >= 3: red contour)``, or where the requirement holds when no contour crosses."""
    if not levels:
        return ""
    notes = []
    for kind, level in levels:
        sign = ">=" if kind == "min" else "<="
        if finite.size and finite.min() < level < finite.max():
            where = "red contour"
        else:
            met = finite.size > 0 and (
                finite.min() >= level if kind == "min" else finite.max() <= level
            )
            where = "met in every cell" if met else "met in no cell"
        notes.append(f"required {sign} {level:g}: {where}")
    return f" ({'; '.join(notes)})"


def _legend(maps: Sequence[Any], contoured: bool) -> list[Patch]:
    blanks = sorted({int(b) for m in maps for b in np.unique(m.blank) if b})
    handles = [
        Patch(facecolor=BLANK_COLOURS[b - 1], edgecolor="0.3", label=BLANK_KINDS[b - 1])
        for b in blanks
    ]
    if contoured:
        handles.append(Patch(facecolor="none", edgecolor=REQUIREMENT_COLOUR, label="required"))
    return handles
