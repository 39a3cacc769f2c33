"""The figure of a random study's distributions, built once and redrawn for every variant.

Three panels, a_iso, b_iso and e_max over the sampled configurations: how many configurations
reach each level, stacked by the actuator that limits it there. A designer reads how the
workspace sample spreads and which motor stops the arm how often; the worst configuration and
the median are in each panel's title, a required value is a vertical line. Values spanning more
than two decades are binned on a logarithmic axis.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.collections import PolyCollection
from matplotlib.patches import Patch
from matplotlib.ticker import FuncFormatter, MaxNLocator, NullLocator
from numpy.typing import NDArray

from isodesign.arrays import finite_median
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

BINS = 40
"""Histogram bins per panel."""
LOG_SPAN = 100.0
"""Values whose largest is more than this times their smallest get logarithmic bins."""
PLAIN = FuncFormatter(lambda value, _: f"{value:g}")


class DistributionFigure:
    """Histograms of a random study's isotropy values, per variant, stacked by limiting actuator.

    Args:
        labels: ``(metric, axis label)`` of the three panels.
    """

    def __init__(self, labels: Sequence[tuple[str, str]]):
        self.figure = new_figure(13.0, 4.6)
        self.figure.subplots_adjust(left=0.07, right=0.99, bottom=0.24, top=0.8, wspace=0.18)
        self.panels = self.figure.subplots(1, len(labels))
        self.labels = labels
        for column, (axes, (_, label)) in enumerate(zip(self.panels, labels, strict=True)):
            axes.set_xlabel(label)
            axes.yaxis.set_major_locator(MaxNLocator(TICKS, integer=True))
            axes.grid(True, alpha=0.3)
            fixed_label_positions(axes)
            if column == 0:
                axes.set_ylabel("configurations")
                axes.yaxis.set_label_coords(-0.19, 0.5)
        self.counts: dict[str, dict[str, int]] = {}
        """Per metric, the configurations drawn per limiting label (of the last write)."""
        self._transient: list[Any] = []

    def write(
        self,
        path: Path | Any,
        title: str,
        values: Mapping[str, tuple[NDArray[np.float64], NDArray[np.int64], NDArray[np.int64]]],
        joint_labels: Sequence[str],
        levels: Mapping[str, Sequence[tuple[str, float]]],
    ) -> None:
        """Draw one variant and write the PNG to ``path`` (a path or a binary stream).

        Args:
            path: Output file or stream.
            title: Figure title.
            values: Per metric, ``(values, limiting codes, config ids)`` of the configurations
                where it is defined; ``joint_labels[code]`` names a code's actuator(s).
            levels: Per metric, the required ``(kind, value)`` pairs.
        """
        for artist in self._transient:
            artist.remove()
        self._transient = []
        self.counts = {}
        counted = sum(
            np.bincount(codes, minlength=len(joint_labels)) for _, codes, _ in values.values()
        )
        present = [int(code) for code in np.flatnonzero(counted)]
        colours = dict(zip(present, limit_colours([joint_labels[c] for c in present]), strict=True))
        for axes, (metric, _) in zip(self.panels, self.labels, strict=True):
            shown, codes, ids = values[metric]
            axes.set_title(
                _panel_title(metric, shown, ids, codes, joint_labels),
                fontsize=9,
                y=1.0,
                pad=TITLE_PAD,
            )
            finite = np.isfinite(shown)
            if not finite.any():
                axes.set_xscale("linear")
                continue
            bands = {code: shown[finite][codes[finite] == code] for code in present}
            self.counts[metric] = {
                joint_labels[code]: int(band.size) for code, band in bands.items() if band.size
            }
            self._draw_histogram(axes, bands, colours, levels.get(metric, []))
        handles = limit_handles(present, [colours[c] for c in present], joint_labels)
        if any(levels.values()):
            handles.append(Patch(color=REQUIREMENT_COLOUR, label="required"))
        self._transient.extend(bottom_legend(self.figure, handles))
        self.figure.suptitle(title, fontsize=12)
        save_png(self.figure, path)

    def _draw_histogram(
        self,
        axes: Any,
        bands: Mapping[int, NDArray[np.float64]],
        colours: Mapping[int, Any],
        levels: Sequence[tuple[str, float]],
    ) -> None:
        """One panel's histogram, a band per limiting code stacked in the order of ``bands``
        (finite values), each required value a vertical line."""
        scale, _, span = _binning(np.concatenate(list(bands.values())))
        edges = np.linspace(*span, BINS + 1)
        bins = 10.0**edges if scale == "log" else edges
        axes.set_xscale(scale)
        if scale == "log":  # plain numbers ("10^-3" would go through mathtext), no minor ticks
            axes.xaxis.set_major_formatter(PLAIN)
            axes.xaxis.set_minor_locator(NullLocator())
        stacked = np.zeros(BINS)
        polygons, band_colours = [], []
        for code, band in bands.items():
            if band.size == 0:
                continue
            position = np.log10(band) if scale == "log" else band
            top = stacked + np.histogram(position, BINS, range=span)[0]
            polygons.append(_band(bins, stacked, top))
            band_colours.append(colours[code])
            stacked = top
        # one collection, its limits set below: no per-patch bookkeeping of the axes
        bars = PolyCollection(polygons, facecolors=band_colours, edgecolors="none")
        self._transient.append(axes.add_collection(bars, autolim=False))
        for _, level in levels:
            self._transient.append(axes.axvline(level, color=REQUIREMENT_COLOUR, linewidth=2))
        axes.set_xlim(bins[0], bins[-1])
        axes.set_ylim(0.0, 1.05 * max(float(stacked.max()), 1.0))


def _binning(values: NDArray[np.float64]) -> tuple[str, NDArray[np.float64], tuple[float, float]]:
    """The axis scale, the values where they are binned (their logarithm on a log axis) and
    the span of the bins (uniform there, which ``np.histogram`` counts fastest)."""
    low, high = float(values.min()), float(values.max())
    if low > 0.0 and high > LOG_SPAN * low:
        return "log", np.log10(values), (float(np.log10(low)), float(np.log10(high)))
    if high == low:
        high = low + max(abs(low), 1.0) * 1e-6
    return "linear", values, (low, high)


def _band(
    edges: NDArray[np.float64], low: NDArray[np.float64], high: NDArray[np.float64]
) -> NDArray[np.float64]:
    """The polygon between two step curves over the bins ``edges`` (bars stacked on ``low``)."""
    x = np.repeat(edges, 2)[1:-1]
    return np.column_stack(
        [
            np.concatenate([x, x[::-1]]),
            np.concatenate([np.repeat(high, 2), np.repeat(low, 2)[::-1]]),
        ]
    )


def _panel_title(
    metric: str,
    values: NDArray[np.float64],
    ids: NDArray[np.int64],
    codes: NDArray[np.int64],
    joint_labels: Sequence[str],
) -> str:
    if values.size == 0:
        return f"{metric}: not defined for this task"
    worst = int(np.argmin(values))
    finite = values[np.isfinite(values)]
    median = f", median {finite_median(finite):.3g}" if finite.size else ""
    return (
        f"{metric}{median}\nworst {values[worst]:.3g}: config {int(ids[worst])}, "
        f"joint {joint_labels[int(codes[worst])]}"
    )
