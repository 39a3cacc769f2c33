"""The curve plots are written as PNG files, also for degenerate configurations."""

from __future__ import annotations

import numpy as np
from analysis_support import WELL_CONDITIONED, WRIST_SINGULAR

from isodesign.analysis.configuration import analyse_configuration
from isodesign.plots.curve_figure import plot_ab_curves, plot_isotropy_curves
from isodesign.reference.pinocchio_terms import operational_terms_pinocchio

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def test_isotropy_curves_and_overlay_are_png_files(puma, tmp_path):
    robot = puma.with_tool(np.array([0.0, 0.0, 0.1524]))
    base = analyse_configuration(robot, WELL_CONDITIONED, evaluator=operational_terms_pinocchio)
    raised = analyse_configuration(
        robot,
        WELL_CONDITIONED,
        scale=np.array([1, 1.15, 1.15, 1, 1, 1]),
        evaluator=operational_terms_pinocchio,
    )
    curves = plot_isotropy_curves(base, tmp_path / "curves.png", title="figure 11")
    overlay = plot_ab_curves(
        [("base", base.ab_curve), ("+15 %", raised.ab_curve)], tmp_path / "sub" / "ab.png"
    )
    for path in (curves, overlay):
        assert path.read_bytes().startswith(PNG_SIGNATURE) and path.stat().st_size > 10_000


def test_singular_configuration_still_plots(puma, tmp_path):
    singular = analyse_configuration(puma, WRIST_SINGULAR, evaluator=operational_terms_pinocchio)
    path = plot_isotropy_curves(singular, tmp_path / "singular.png")
    assert path.read_bytes().startswith(PNG_SIGNATURE)
