"""The runner end to end on the real pipeline: tables, independent values, determinism
across backends, resume, atomicity, maps, sizing hook."""

from __future__ import annotations

import csv
import importlib.metadata
import io
import json
import types
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml
from study_support import GRID_STUDY, LIST_STUDY, write_study

from isodesign.analysis.columns import isotropy_columns
from isodesign.analysis.isotropy import isotropy
from isodesign.dynamics.compiled import evaluate_operational
from isodesign.sizing.outcome.sizing_table import SizingTable
from isodesign.study.outputs.manifest import PACKAGES
from isodesign.study.outputs.tables import CHUNK_DIR
from isodesign.study.requirements_gate import format_violations
from isodesign.study.runner import run_study
from isodesign.study.study_file_reader import Study, load_study
from isodesign.study.study_result import StudyResult

pytestmark = pytest.mark.filterwarnings("ignore:.*triangle inequality")

TABLE_PRECISION = 1e-9
"""Relative agreement of the printed %.10g values with the direct computation."""


class Interrupted(Exception):
    pass


@dataclass(frozen=True)
class GridRun:
    study: Study
    out: Path
    tables: dict[str, bytes]
    result: StudyResult


def table_bytes(out: Path) -> dict[str, bytes]:
    return {name: (out / name).read_bytes() for name in ("isotropy.csv", "ab_curve.csv")}


@pytest.fixture(scope="module")
def grid_run(tmp_path_factory: pytest.TempPathFactory) -> GridRun:
    folder = tmp_path_factory.mktemp("grid")
    study = load_study(write_study(folder, GRID_STUDY))
    out = folder / "serial"
    result = run_study(study, out)
    return GridRun(study, out, table_bytes(out), result)


def test_tables_columns_order_and_status(grid_run: GridRun) -> None:
    out, result = grid_run.out, grid_run.result
    frame = pd.read_csv(out / "isotropy.csv", keep_default_na=False)
    assert tuple(frame.columns) == isotropy_columns(6)
    assert list(zip(frame["variant"], frame["config_id"], strict=True)) == [
        (v, i) for v in ("base", "plus15") for i in range(126)
    ]
    singular = frame[frame["status"] == "singular"]
    # q5 = 0 is the PUMA wrist singularity: the middle of three q5 values
    assert sorted(set(singular["config_id"] % 3)) == [1]
    assert (singular["a_iso [m/s^2]"] == "").all() and (singular["kappa_Ew [-]"] == "").all()
    assert result.status_counts["base"]["singular"] == len(singular) // 2
    assert {p.name for p in result.plots} == {"maps_base.png", "maps_plus15.png"}
    assert all(p.stat().st_size > 10_000 for p in result.plots)
    assert not (out / CHUNK_DIR).exists()
    report = (out / "report.md").read_text()
    assert "| base | a_iso [m/s^2] |" in report and "maps_plus15.png" in report


def test_values_match_a_direct_computation(grid_run: GridRun) -> None:
    study, out = grid_run.study, grid_run.out
    frame = pd.read_csv(out / "isotropy.csv")
    q = study.configurations.block(0, study.configurations.count).q
    op = evaluate_operational(study.robot, q)
    for name, scale in study.variants:
        direct = isotropy(op, study.robot.torque_lower * scale, study.robot.torque_upper * scale)
        rows = frame[frame["variant"] == name]
        ok = direct.status == "ok"
        np.testing.assert_array_equal(rows["status"].to_numpy() == "ok", ok)
        np.testing.assert_allclose(
            rows["a_iso [m/s^2]"].to_numpy()[ok], direct.a_iso[ok], rtol=TABLE_PRECISION
        )
        np.testing.assert_allclose(
            rows["e_max [-]"].to_numpy()[ok], direct.e_max[ok], rtol=TABLE_PRECISION
        )
        np.testing.assert_array_equal(
            rows["b_limit_joint"].to_numpy()[ok], direct.b_limit_joint[ok]
        )
        np.testing.assert_allclose(rows["q3 [rad]"].to_numpy(), q[:, 2], rtol=TABLE_PRECISION)


def test_ab_curve_ends_at_a_iso_and_b_iso(grid_run: GridRun) -> None:
    out = grid_run.out
    iso = pd.read_csv(out / "isotropy.csv").set_index(["variant", "config_id"])
    curve = pd.read_csv(out / "ab_curve.csv")
    assert tuple(curve.columns) == (
        "variant",
        "config_id",
        "vertex",
        "b [rad/s^2]",
        "a [m/s^2]",
        "limit_joint",
    )
    for (variant, cid), vertices in curve.groupby(["variant", "config_id"]):
        first, last = vertices.iloc[0], vertices.iloc[-1]
        row = iso.loc[(variant, cid)]
        assert first["b [rad/s^2]"] == 0 and np.isclose(
            first["a [m/s^2]"], row["a_iso [m/s^2]"], rtol=TABLE_PRECISION
        )
        assert last["a [m/s^2]"] == pytest.approx(0, abs=1e-9)
        assert np.isclose(last["b [rad/s^2]"], row["b_iso [rad/s^2]"], rtol=TABLE_PRECISION)
        assert np.all(np.diff(vertices["a [m/s^2]"]) <= 0) and np.all(
            np.diff(vertices["b [rad/s^2]"]) >= 0
        )


def test_process_backend_is_byte_identical(grid_run: GridRun, tmp_path: Path) -> None:
    study, expected = grid_run.study, grid_run.tables
    run_study(study, tmp_path / "process", backend="process", workers=2)
    assert table_bytes(tmp_path / "process") == expected


def test_resume_after_interruption_is_byte_identical(grid_run: GridRun, tmp_path: Path) -> None:
    study, expected = grid_run.study, grid_run.tables
    out = tmp_path / "resumed"
    seen: list[int] = []

    def stop_after_three(index: int) -> None:
        seen.append(index)
        if len(seen) == 3:
            raise Interrupted

    with pytest.raises(Interrupted):
        run_study(study, out, after_chunk=stop_after_three)
    assert not (out / "isotropy.csv").exists(), "an interrupted run leaves no table"
    assert len(list((out / CHUNK_DIR).rglob("chunk-*.npz"))) == 3
    result = run_study(study, out, resume=True)
    assert result.chunks_resumed == 3 and result.chunks == 7
    assert table_bytes(out) == expected


def test_without_resume_chunks_are_discarded(grid_run: GridRun, tmp_path: Path) -> None:
    study, expected = grid_run.study, grid_run.tables
    out = tmp_path / "fresh"

    def stop(index: int) -> None:
        raise Interrupted

    with pytest.raises(Interrupted):
        run_study(study, out, after_chunk=stop)
    result = run_study(study, out)
    assert result.chunks_resumed == 0
    assert table_bytes(out) == expected


def _interrupt_before_the_merge(study, out: Path) -> None:
    """Run the grid study into ``out`` and stop once all 7 chunks are stored, before the merge."""
    calls: list[int] = []

    def stop_at_end(index: int) -> None:
        calls.append(index)
        if len(calls) == 7:
            raise Interrupted

    with pytest.raises(Interrupted):
        run_study(study, out, after_chunk=stop_at_end)


def test_deleted_chunks_are_recomputed_on_resume(grid_run: GridRun, tmp_path: Path) -> None:
    study, expected = grid_run.study, grid_run.tables
    out = tmp_path / "holes"
    _interrupt_before_the_merge(study, out)
    for chunk in sorted((out / CHUNK_DIR).rglob("chunk-*.npz"))[1::2]:
        chunk.unlink()
    result = run_study(study, out, resume=True)
    assert result.chunks_resumed == 4
    assert table_bytes(out) == expected


def test_out_of_limits_and_requirements(tmp_path: Path) -> None:
    values = [[0, -45, 150, 0, 45, 0], [0, -45, -60, 0, 45, 0], [0, -45, 150, 0, 0, 0]]
    path = write_study(
        tmp_path,
        LIST_STUDY,
        configurations={"kind": "list", "units": "deg", "values": values},
        requirements={"a_iso": {"min": 1.0}, "singular": "ignore"},
    )
    study = load_study(path)
    result = run_study(study, tmp_path / "out")
    rows = list(csv.DictReader(io.StringIO((tmp_path / "out" / "isotropy.csv").read_text())))
    assert [r["status"] for r in rows] == ["ok", "out_of_limits", "singular"]
    assert rows[1]["a_iso [m/s^2]"] == "" and rows[1]["q3 [rad]"] != ""
    assert result.passed and result.requirements is not None
    # curves for the in-limit configurations of a list study; none for the singular one
    names = {p.name for p in result.plots}
    assert names == {"curves_config0.png"}
    assert not any("config1" in n or "config2" in n for n in names)
    # the singular one is said to have none, in the report (the out-of-limits one is not chosen)
    assert result.curves_not_drawn == (2,)
    report = (tmp_path / "out" / "report.md").read_text()
    assert "No curve figure for config_id 2: singular, or overloaded by gravity" in report
    assert result.requirements.verdicts[0].checked == 1
    strict = load_study(
        write_study(
            tmp_path,
            LIST_STUDY,
            filename="strict.yaml",
            configurations={"kind": "list", "units": "deg", "values": values},
            requirements={"a_iso": {"min": 1.0}},
        )
    )
    assert not run_study(strict, tmp_path / "strict").passed, (
        "a singular configuration fails by default"
    )


def test_sizing_block_adds_the_sized_variant(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    calls: dict[str, object] = {}

    def fake_size_design(
        spec, robot, q, study_dir, *, weights=None, config_ids=None, variant_robots=None, **_
    ):  # type: ignore[no-untyped-def]
        calls.update(q=q, study_dir=study_dir, variants=sorted(variant_robots or {}))
        table = SizingTable(
            {"joint": np.arange(1, 7), "torque_bound [N*m]": robot.torque_upper * 2}
        )
        return types.SimpleNamespace(
            status="optimal", robot=robot.with_torque_scale(np.full(6, 2.0)), sizing_table=table,
            manifest={"objective": "fake"}, tables={},
        )  # fmt: skip

    monkeypatch.setattr("isodesign.sizing.run.size_design", fake_size_design)
    path = write_study(tmp_path, LIST_STUDY, sizing={"requirements": {"a_iso": 1.0}})
    study = load_study(path)
    result = run_study(study, tmp_path / "out")
    frame = pd.read_csv(tmp_path / "out" / "isotropy.csv")
    assert list(dict.fromkeys(frame["variant"])) == ["base", "sized"]
    base = frame[frame["variant"] == "base"]["a_iso [m/s^2]"].to_numpy()
    sized = frame[frame["variant"] == "sized"]["a_iso [m/s^2]"].to_numpy()
    ok = ~np.isnan(base)
    assert ok.sum() == 2
    # gravity fixed, bounds doubled: every slack grows, so a grows by more than a factor 2
    assert np.all(sized[ok] > 2 * base[ok])
    assert (tmp_path / "out" / "sizing.csv").read_text().startswith("joint,torque_bound [N*m]")
    assert calls["study_dir"] == tmp_path and np.asarray(calls["q"]).shape == (3, 6)
    assert calls["variants"] == ["base"]  # the study's variants, for sizing.variants
    assert result.sizing is not None and result.sizing.status == "optimal"


def test_manifest_and_normalised_copy(grid_run: GridRun) -> None:
    manifest = json.loads((grid_run.out / "run.json").read_text())
    assert manifest["study"]["hash"] == grid_run.study.study_hash
    assert manifest["backend"] == "threads" and manifest["workers"] >= 1
    assert {"isodesign", "numpy", "casadi", "pin", "dask", "distributed"} <= set(
        manifest["versions"]
    )
    assert all(manifest["versions"][k] for k in ("isodesign", "numpy", "casadi"))
    for name in PACKAGES:  # the header read gives what importlib.metadata's parser gives
        try:
            expected = importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            expected = None
        assert manifest["versions"][name] == expected, name
    assert {"evaluate", "merge", "total"} <= set(manifest["timings_s"])
    assert manifest["configurations"] == 126 and manifest["chunks"] == 7
    assert manifest["outputs"]["isotropy"] == "isotropy.csv"
    assert isinstance(manifest["command"], list)
    copy = yaml.safe_load((grid_run.out / "study.normalised.yaml").read_text())
    assert copy == grid_run.study.normalised
    assert copy["output"]["chunk_size"] == 20 and copy["robot_model"]["fingerprint"]


def test_a_failed_sizing_fails_the_run_without_a_sized_variant(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    def infeasible(
        spec, robot, q, study_dir, *, weights=None, config_ids=None, variant_robots=None, **_
    ):  # type: ignore[no-untyped-def]
        return types.SimpleNamespace(
            status="infeasible", robot=None, table=pd.DataFrame({"joint": [1, 2, 3, 4, 5, 6]}),
            manifest={"status": "infeasible"}, tables={},
        )  # fmt: skip

    monkeypatch.setattr("isodesign.sizing.run.size_design", infeasible)
    path = write_study(
        tmp_path,
        LIST_STUDY,
        sizing={"requirements": {"a_iso": 1.0}},
        requirements={"a_iso": {"min": 1.0}, "variants": ["sized"]},
    )
    result = run_study(load_study(path), tmp_path / "out")
    frame = pd.read_csv(tmp_path / "out" / "isotropy.csv")
    assert set(frame["variant"]) == {"base"}
    assert result.sizing is not None and result.sizing.status == "infeasible"
    assert not result.passed
    assert result.requirements is not None and not result.requirements.passed
    assert format_violations(result.requirements) == [
        "requirement a_iso >= 1 m/s^2 not met: no design was selected, so variant 'sized' was "
        "not analysed; sizing infeasible"
    ]


def test_chunks_a_crash_left_unreadable_are_recomputed_on_resume(
    grid_run: GridRun, tmp_path: Path
) -> None:
    """Chunk files are not flushed to the disk: one truncated (as a system crash may leave
    it), or whose rows fall short, is computed again, and the tables are the same."""
    study, expected = grid_run.study, grid_run.tables
    out = tmp_path / "crashed"
    _interrupt_before_the_merge(study, out)
    chunks = sorted((out / CHUNK_DIR).rglob("chunk-*.npz"))
    chunks[0].write_bytes(chunks[0].read_bytes()[:100])
    rows = chunks[3].with_suffix(".rows")
    rows.write_bytes(rows.read_bytes()[:-10])
    result = run_study(study, out, resume=True)
    assert result.chunks_resumed == 5
    assert table_bytes(out) == expected


def test_violations_of_a_redundant_arm_name_the_limiting_actuators_of_the_table(
    tmp_path: Path,
) -> None:
    """The Panda's faces are sets of actuators: each violation names the set the table gives
    its configuration (``1+2``), in the report too, not the code the summaries store."""
    panda = yaml.safe_load(
        (Path(__file__).resolve().parents[2] / "studies" / "panda.yaml").read_text()
    )
    panda["requirements"] = {"a_iso": {"min": 100.0}}
    panda["output"] = {"plots": False}
    study = load_study(write_study(tmp_path, panda))
    result = run_study(study, tmp_path / "out")
    assert not result.passed and result.requirements is not None
    table = pd.read_csv(tmp_path / "out" / "isotropy.csv", keep_default_na=False, dtype=str)
    limiting = {(r.variant, int(r.config_id)): r.a_limit_joint for r in table.itertuples()}
    worst = [v for verdict in result.requirements.verdicts for v in verdict.worst]
    assert worst and any("+" in str(v.limit_joint) for v in worst)
    assert all(v.limit_joint == limiting[v.variant, v.config_id] for v in worst)
    report = (tmp_path / "out" / "report.md").read_text()
    assert f"limiting joint {worst[0].limit_joint}" in report
