"""Study plots: worst-case maps with limiting joints, blank-cell reasons and requirement
contours, checked against the written tables; curve figures for every variant."""

from __future__ import annotations

import csv
import io
import warnings
from pathlib import Path

import numpy as np
import pytest
from matplotlib.contour import ContourSet
from robot_support import ur10_robot_file
from study_support import GRID_STUDY, LIST_STUDY, write_study

from isodesign.plots.map_figure import BLANK_KINDS, MapFigure
from isodesign.plots.plans import MAP_METRICS
from isodesign.plots.worst_case import worst_case_map
from isodesign.study.outputs.plot_plans import plot_plan, requirement_levels
from isodesign.study.runner import run_study
from isodesign.study.study_file_reader import load_study

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"

EDGE_GRID = {
    "kind": "grid",
    "units": "deg",
    "joints": {
        "q1": 0,
        "q2": {"start": -250, "stop": 60, "num": 8},  # joint 2's limits are [-225, 45] deg
        "q3": 30,
        "q4": 0,
        "q5": {"start": -60, "stop": 60, "num": 5},  # q5 = 0: the wrist is singular
        "q6": 0,
    },
}


def _rows(out: Path) -> list[dict[str, str]]:
    return list(csv.DictReader(io.StringIO((out / "isotropy.csv").read_text())))


def _by_variant(rows: list[dict[str, str]], variant: str) -> list[dict[str, str]]:
    return sorted((r for r in rows if r["variant"] == variant), key=lambda r: int(r["config_id"]))


def _columns(rows: list[dict[str, str]]) -> dict[str, np.ndarray]:
    statuses = ("ok", "singular", "gravity_overload", "out_of_limits")
    columns = {"status": np.array([statuses.index(r["status"]) for r in rows], dtype=np.int8)}
    for metric, joint, label in MAP_METRICS:
        columns[metric] = np.array([float(r[label]) if r[label] else np.nan for r in rows])
        columns[joint] = np.array([int(r[joint]) if r[joint] else 0 for r in rows])
    return columns


def test_worst_case_map_is_the_minimum_over_the_other_joints_with_its_joint(tmp_path):
    # GRID_STUDY sweeps q2, q3 and q5; the maps are over (q2, q3), the worst over q5
    study = load_study(write_study(tmp_path, GRID_STUDY))
    run_study(study, tmp_path / "out")
    rows = _by_variant(_rows(tmp_path / "out"), "base")
    columns = _columns(rows)
    worst = worst_case_map(
        plot_plan(study).grid, columns["a_iso"], columns["status"], columns["a_limit_joint"]
    )
    assert worst.others == (4,)
    q = np.array([[float(r[f"q{k} [rad]"]) for k in range(1, 7)] for r in rows])
    q2, q3 = np.unique(q[:, 1]), np.unique(q[:, 2])
    for i, j in np.ndindex(len(q2), len(q3)):
        cell = [r for r, c in zip(rows, q, strict=True) if c[1] == q2[i] and c[2] == q3[j]]
        valued = [r for r in cell if r["a_iso [m/s^2]"]]
        if not valued:
            assert np.isnan(worst.values[i, j]) and worst.joints[i, j] == 0
            assert worst.blank[i, j] > 0
            continue
        lowest = min(valued, key=lambda r: float(r["a_iso [m/s^2]"]))
        assert worst.values[i, j] == float(lowest["a_iso [m/s^2]"])
        assert worst.joints[i, j] == int(lowest["a_limit_joint"])
        assert worst.blank[i, j] == 0


def test_blank_cells_say_singular_or_out_of_limits(tmp_path):
    study = load_study(write_study(tmp_path, GRID_STUDY, configurations=EDGE_GRID))
    run_study(study, tmp_path / "out")
    rows = _by_variant(_rows(tmp_path / "out"), "base")
    columns = _columns(rows)
    worst = worst_case_map(
        plot_plan(study).grid, columns["e_max"], columns["status"], columns["e_limit_joint"]
    )
    assert worst.others == ()  # only the two map joints vary: no "worst over" anything
    statuses = np.array([r["status"] for r in rows]).reshape(8, 5)
    expected = np.select(
        [statuses == "singular", statuses == "out_of_limits"],
        [BLANK_KINDS.index("singular") + 1, BLANK_KINDS.index("out of limits") + 1],
        0,
    )
    assert np.array_equal(worst.blank, expected)
    assert {1, 2} <= set(np.unique(worst.blank))  # both kinds occur in this grid


def test_map_figure_titles_contours_and_legend(tmp_path):
    requirements = {"a_iso": {"min": 3.0}, "e_max": {"min": 0.01, "max": 9.0}}
    study = load_study(
        write_study(tmp_path, GRID_STUDY, configurations=EDGE_GRID, requirements=requirements)
    )
    result = run_study(study, tmp_path / "out")
    assert {p.name for p in result.plots} == {"maps_base.png", "maps_plus15.png"}
    assert all(p.read_bytes().startswith(PNG_SIGNATURE) for p in result.plots)
    assert requirement_levels(study, "base") == {
        "a_iso": [("min", 3.0)],
        "e_max": [("min", 0.01), ("max", 9.0)],
    }

    rows = _by_variant(_rows(tmp_path / "out"), "base")
    columns = _columns(rows)
    maps = [
        worst_case_map(plot_plan(study).grid, columns[metric], columns["status"], columns[joint])
        for metric, joint, _ in MAP_METRICS
    ]
    a_values = maps[0].values[np.isfinite(maps[0].values)]
    middle = float(np.round(np.median(a_values), 2))  # crossed by the contour
    labels = [(metric, label) for metric, _, label in MAP_METRICS]
    figure = MapFigure(np.arange(5.0), np.arange(8.0), labels, ("q2 [deg]", "q5 [deg]"))
    joint_labels = ("0", "1", "2", "3", "4", "5", "6")
    levels = {"a_iso": [("min", middle)], "e_max": [("min", 0.01)], "b_iso": [("max", 1.0)]}
    figure.write(tmp_path / "map.png", "title", maps, joint_labels, levels)
    titles = [panel.get_title() for panel in figure.panels[0]]
    assert titles == [
        f"a_iso (required >= {middle:g}: red contour)",
        "b_iso (required <= 1: met in no cell)",
        "e_max (required >= 0.01: met in every cell)",
    ]
    contours = [
        [c for c in panel.collections if isinstance(c, ContourSet)] for panel in figure.panels[0]
    ]
    assert [len(c) for c in contours] == [1, 0, 0]
    legend = [text.get_text() for text in figure.figure.legends[0].get_texts()]
    limiting = sorted({int(j) for m in maps for j in np.unique(m.joints) if j})
    assert limiting and legend == [
        *(f"joint {j}" for j in limiting),
        "singular",
        "out of limits",
        "required",
    ]
    # redrawn for another variant: the old contour and legend are gone
    figure.write(tmp_path / "map2.png", "title", maps, joint_labels, {})
    assert not any(isinstance(c, ContourSet) for c in figure.panels[0, 0].collections)
    assert [t.get_text() for t in figure.figure.legends[-1].get_texts()] == [
        *(f"joint {j}" for j in limiting),
        "singular",
        "out of limits",
    ]
    assert len(figure.figure.legends) == 1


def test_limiting_sets_of_a_redundant_task_get_their_own_legend_entries(tmp_path):
    study = load_study(write_study(tmp_path, GRID_STUDY, configurations=EDGE_GRID))
    run_study(study, tmp_path / "out")
    columns = _columns(_by_variant(_rows(tmp_path / "out"), "base"))
    maps = [
        worst_case_map(plot_plan(study).grid, columns[metric], columns["status"], columns[joint])
        for metric, joint, _ in MAP_METRICS
    ]
    codes = sorted({int(j) for m in maps for j in np.unique(m.joints) if j})
    # the same codes named as faces of a redundant arm: each set is one legend entry
    names = [f"{c}+7" for c in range(0, 8)]
    labels = [(metric, label) for metric, _, label in MAP_METRICS]
    figure = MapFigure(np.arange(5.0), np.arange(8.0), labels, ("q2 [deg]", "q5 [deg]"))
    figure.write(tmp_path / "map.png", "title", maps, names, {})
    legend = [text.get_text() for text in figure.figure.legends[0].get_texts()]
    assert legend[: len(codes)] == [f"joints {c}+7" for c in codes]


def test_a_quantity_the_task_lacks_is_said_not_defined(tmp_path, monkeypatch):
    from isodesign.plots import plot_set
    from isodesign.plots import process as plot_process

    made = []

    def recorded(plan):
        made.append(plots_empty_figure(plan))
        return made[-1]

    plots_empty_figure = plot_set.empty_figure
    monkeypatch.setattr(plot_set, "empty_figure", recorded)
    monkeypatch.setattr(plot_process, "forking_available", lambda: False)  # the figure made here
    # variants are drawn in name order on one figure: "position" last
    variants = {"full": [1] * 6, "position": {"scale": [1] * 6, "task": ["vx", "vy", "vz"]}}
    study = load_study(write_study(tmp_path, GRID_STUDY, variants=variants))
    result = run_study(study, tmp_path / "out")
    assert {p.name for p in result.plots} == {"maps_full.png", "maps_position.png"}
    (figure,) = made
    titles = [panel.get_title() for panel in figure.panels[0]]
    assert titles[1] == "b_iso: not defined for this task"
    assert not figure.bars[1].ax.get_visible() and figure.bars[0].ax.get_visible()
    legend = [text.get_text() for text in figure.figure.legends[0].get_texts()]
    assert any(entry.startswith("joints ") and "+" in entry for entry in legend)


def test_grid_title_names_the_joints_the_worst_case_runs_over(tmp_path):
    study = load_study(write_study(tmp_path, GRID_STUDY))
    result = run_study(study, tmp_path / "out")
    assert len(result.plots) == 2
    from isodesign.plots.draw_results import _map_title

    plan = plot_plan(study)
    assert (
        _map_title(plan, "base", (4,)) == "small_grid: variant base - each cell the worst over q5"
    )
    assert _map_title(plan, "base", ()) == "small_grid: variant base"


def test_ur10_list_study_draws_its_curves(tmp_path):
    robot = ur10_robot_file(tmp_path)
    study = {
        "name": "ur10",
        "robot": robot.name,
        "variants": {"base": [1, 1, 1, 1, 1, 1], "strong_wrist": [1, 1, 1, 1.5, 1.5, 1.5]},
        "configurations": {"kind": "list", "units": "deg", "values": [[0, -60, 90, -120, -90, 0]]},
        "analyses": ["isotropy", "ab_curve"],
    }
    result = run_study(load_study(write_study(tmp_path, study)), tmp_path / "out")
    assert [p.name for p in result.plots] == ["curves_config0.png"]
    assert result.plots[0].stat().st_size > 20_000
    assert _rows(tmp_path / "out")[0]["status"] == "ok"


@pytest.mark.parametrize("variants", [1, 3])
def test_curve_figure_legend_lists_every_variant(tmp_path, variants):
    from isodesign.analysis.configuration import analyse_configuration
    from isodesign.description import load_robot
    from isodesign.plots.curve_figure import CurveFigure

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the published link-3 moments (docs/method.md)
        puma = load_robot("puma560")
    q = np.radians([0, 33, -24, 0, 87, 0])
    analyses = [
        (f"v{k}", analyse_configuration(puma, q, scale=np.full(6, 1 + 0.1 * k), check=False))
        for k in range(variants)
    ]
    figure = CurveFigure()
    for name in ("first.png", "second.png"):  # redrawn: the second holds only its own curves
        figure.write(analyses, tmp_path / name)
    ab_lines = [line for line in figure.panels[0].get_lines() if len(line.get_xdata())]
    assert len(ab_lines) == sum(len(a.ab_curve.segments) for _, a in analyses)
    legend = [t.get_text() for t in figure.figure.legends[0].get_texts()]
    assert legend == [f"v{k}" for k in range(variants)]


def test_curves_of_a_redundant_task_name_their_sets_of_joints(tmp_path, monkeypatch):
    study = {
        "name": "panda_curves",
        "robot": "panda",
        "variants": {
            "full": {"scale": [1] * 7},
            "position": {"scale": [1] * 7, "task": ["vx", "vy", "vz"]},
        },
        "configurations": {
            "kind": "list",
            "units": "deg",
            "values": [[0, -30, 0, -120, 0, 90, 45]],
        },
        "analyses": ["isotropy", "ab_curve"],
    }
    from isodesign.plots import curve_figure

    drawn: list[str] = []
    label_piece = curve_figure._label_piece

    def recorded(axes, x, y, joint):
        drawn.append(str(joint))
        label_piece(axes, x, y, joint)

    monkeypatch.setattr(curve_figure, "_label_piece", recorded)
    from isodesign.plots import process as plot_process

    monkeypatch.setattr(plot_process, "forking_available", lambda: False)  # drawn here, recorded
    result = run_study(load_study(write_study(tmp_path, study)), tmp_path / "out")
    assert [p.name for p in result.plots] == ["curves_config0.png"]
    rows = _rows(tmp_path / "out")
    # every limiting label of the tables appears on the curves, sets of joints included
    labels = {r[j] for r in rows for j in ("a_limit_joint", "e_limit_joint") if r[j]}
    assert any("+" in label for label in labels) and labels <= set(drawn)
    assert curve_figure.joint_colour("1+2") == curve_figure.joint_colour("1+2")
    assert curve_figure.joint_colour("2") == curve_figure.joint_colour(2)


@pytest.mark.parametrize("study_text", ["grid", "list", "random"])
def test_plots_drawn_by_the_child_process_are_the_ones_drawn_in_process(
    tmp_path, monkeypatch, study_text
):
    from isodesign.plots import process as plot_process

    source = {"grid": GRID_STUDY, "list": LIST_STUDY, "random": RANDOM_STUDY}[study_text]
    study = load_study(write_study(tmp_path, source))
    assert plot_process.forking_available()
    forked = run_study(study, tmp_path / "forked")
    monkeypatch.setattr(plot_process, "forking_available", lambda: False)
    here = run_study(study, tmp_path / "here")
    assert forked.plots and [p.name for p in forked.plots] == [p.name for p in here.plots]
    for mine, theirs in zip(forked.plots, here.plots, strict=True):
        assert mine.read_bytes() == theirs.read_bytes()


LIGHT_DRAWING = """
import pickle, sys
from pathlib import Path
import isodesign.plots.distribution_figure, isodesign.plots.map_figure
import isodesign.plots.plot_set, isodesign.plots.process
from isodesign.plots.draw_curves import plot_curves
from isodesign.plots.draw_results import plot_results
plan, curve_plan, summaries, folder = pickle.loads(Path(sys.argv[1]).read_bytes())
paths = plot_curves(curve_plan, Path(folder)) if curve_plan else []
paths += plot_results(plan, summaries, Path(folder))
heavy = ("pydantic", "yaml", "isodesign.study.study_file_reader", "isodesign.study.chunks",
         "isodesign.study.outputs.plot_plans")
print(" ".join(p.name for p in paths))
print(" ".join(name for name in heavy if name in sys.modules))
print(" ".join(name for name in ("casadi", "isodesign.analysis.faces") if name in sys.modules))
"""


@pytest.mark.parametrize("source", ["grid", "random", "list"])
def test_the_plots_are_drawn_from_the_plans_without_the_study_modules(tmp_path, source):
    """What the plot process needs of a study is its plans: with them and the summaries, a
    fresh interpreter draws the same PNGs without importing the schema (pydantic, yaml), and
    imports the analysis only for curves."""
    import pickle
    import subprocess
    import sys

    spec = {"grid": GRID_STUDY, "random": RANDOM_STUDY, "list": LIST_STUDY}[source]
    study = load_study(write_study(tmp_path, spec))
    captured = {}

    def keep(plan, curves, summaries, directory, figure=None):
        captured.update(plan=plan, curves=curves, summaries=summaries)
        return write_plots(plan, curves, summaries, directory, figure)

    from isodesign.plots import plot_set
    from isodesign.plots import process as plot_process

    write_plots = plot_set.write_plots
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(plot_process, "forking_available", lambda: False)
        patch.setattr(plot_set, "write_plots", keep)
        drawn = run_study(study, tmp_path / "out").plots
    plan, curves, summaries = captured["plan"], captured["curves"], captured["summaries"]
    assert plan.draws_curves == (curves is not None)
    job = tmp_path / "job.pickle"
    job.write_bytes(pickle.dumps((plan, curves, summaries, tmp_path / "fresh")))
    completed = subprocess.run(
        [sys.executable, "-c", LIGHT_DRAWING, str(job)],
        capture_output=True,
        text=True,
        check=True,
        timeout=300,
    )
    names, schema, analysis = [*completed.stdout.splitlines(), "", ""][:3]
    assert drawn and names.split() == [p.name for p in drawn] and not schema
    assert bool(analysis) == (source == "list")
    for path in drawn:
        assert (tmp_path / "fresh" / path.name).read_bytes() == path.read_bytes()


def test_a_failing_plot_process_leaves_the_drawing_to_the_run(tmp_path, monkeypatch):
    from isodesign.plots import process as plot_process

    def broken(connection):
        connection.recv()
        connection.send(("failed", []))
        connection.close()

    monkeypatch.setattr(plot_process, "_serve", broken)
    result = run_study(load_study(write_study(tmp_path, LIST_STUDY)), tmp_path / "out")
    assert result.plots and all(p.stat().st_size > 0 for p in result.plots)


RANDOM_STUDY = {
    "name": "small_random",
    "robot": "puma560",
    "tool": [0, 0, 0.1524],
    "variants": {"base": [1, 1, 1, 1, 1, 1], "plus15": [1, 1.15, 1.15, 1, 1, 1]},
    "configurations": {"kind": "random", "count": 3000, "seed": 5},
    "analyses": ["isotropy"],
    "requirements": {"a_iso": {"min": 0.5}, "singular": "ignore"},
    "output": {"chunk_size": 1000},
}


def test_a_random_study_plots_its_distributions_by_limiting_actuator(tmp_path, monkeypatch):
    """Per variant, the histogram of each quantity holds every configuration of the table
    where it is defined, split by the limiting actuator the table names; the panel titles
    name the table's worst configuration."""
    from isodesign.plots import process as plot_process
    from isodesign.plots.distribution_figure import DistributionFigure

    drawn = {}
    write = DistributionFigure.write

    def recorded(self, path, title, values, joint_labels, levels):
        write(self, path, title, values, joint_labels, levels)
        drawn[title.split("variant ")[1].split(",")[0]] = (
            dict(self.counts),
            [panel.get_title() for panel in self.panels],
        )

    monkeypatch.setattr(DistributionFigure, "write", recorded)
    monkeypatch.setattr(plot_process, "forking_available", lambda: False)  # drawn here
    study = load_study(write_study(tmp_path, RANDOM_STUDY))
    result = run_study(study, tmp_path / "out")
    assert [p.name for p in result.plots] == ["distributions_base.png", "distributions_plus15.png"]
    rows = _rows(tmp_path / "out")
    for variant in ("base", "plus15"):
        counts, titles = drawn[variant]
        table = _by_variant(rows, variant)
        for (metric, joint, label), title in zip(MAP_METRICS, titles, strict=True):
            values = [(float(r[label]), r[joint], int(r["config_id"])) for r in table if r[label]]
            finite = [v for v in values if np.isfinite(v[0])]
            expected = {}
            for _, limiting, _ in finite:
                expected[limiting] = expected.get(limiting, 0) + 1
            assert counts[metric] == expected, (variant, metric)
            worst = min(values)
            assert f"worst {worst[0]:.3g}: config {worst[2]}, joint {worst[1]}" in title


def test_a_random_study_draws_curves_only_when_asked(tmp_path):
    output = {"chunk_size": 1000, "curve_plots_limit": 2}
    study = load_study(write_study(tmp_path, RANDOM_STUDY, output=output))
    names = [p.name for p in run_study(study, tmp_path / "out").plots]
    assert len(names) == 4 and names[2:] == ["distributions_base.png", "distributions_plus15.png"]
    assert all(name.startswith("curves_config") for name in names[:2])


def test_every_set_of_limiting_actuators_gets_its_own_colour():
    """A 7-joint arm on a 3-D task has 21 five-actuator faces, more than the 20 shades of the
    palette for sets: every set still gets a colour, and no two the same."""
    from itertools import combinations

    from isodesign.plots.base import limit_colours

    for joints, size in ((7, 5), (9, 4)):
        labels = ["+".join(map(str, c)) for c in combinations(range(1, joints + 1), size)]
        colours = limit_colours(["2", *labels])
        assert len(colours) == len(labels) + 1
        assert len({tuple(np.round(c[:3], 6)) for c in colours}) == len(labels) + 1


PANDA_RANDOM = {
    "name": "panda_random",
    "robot": "panda",
    "payload": {"mass": 3.0},
    "variants": {"position": {"scale": [1] * 7, "task": ["vx", "vy", "vz"]}},
    "configurations": {"kind": "random", "count": 200, "seed": 7},
    "analyses": ["isotropy"],
}


def test_a_panda_sample_limited_by_more_than_twenty_faces_gets_its_plots_and_report(tmp_path):
    study = load_study(write_study(tmp_path, PANDA_RANDOM))
    result = run_study(study, tmp_path / "out")
    rows = _rows(tmp_path / "out")
    labels = {r[joint] for r in rows for joint in ("a_limit_joint", "e_limit_joint") if r[joint]}
    assert len(labels) > 20
    assert [p.name for p in result.plots] == ["distributions_position.png"]
    assert result.plots[0].read_bytes().startswith(PNG_SIGNATURE)
    assert (tmp_path / "out" / "report.md").exists() and (tmp_path / "out" / "run.json").exists()
