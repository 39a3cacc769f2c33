"""Atomic writes, the chunk store (resume and discard) and the streaming merge."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from isodesign.analysis.columns import isotropy_columns
from isodesign.atomic import atomic_file, atomic_write_text
from isodesign.study.chunks import ChunkResult
from isodesign.study.outputs.chunk_summaries import joined
from isodesign.study.outputs.tables import CHUNK_DIR, ChunkStore, merge_table


def test_isotropy_columns_begin_exactly() -> None:
    assert isotropy_columns(2) == (
        "variant", "config_id", "q1 [rad]", "q2 [rad]", "a_iso [m/s^2]", "a_limit_joint",
        "b_iso [rad/s^2]", "b_limit_joint", "e_max [-]", "e_limit_joint", "kappa_Ev [-]",
        "kappa_Ew [-]", "status", "f_iso [N]", "f_limit_joint", "m_iso [N*m]", "m_limit_joint",
    )  # fmt: skip
    assert isotropy_columns(2, payload=True)[-1] == "max_payload [kg]"


def test_atomic_write_leaves_nothing_partial(tmp_path: Path) -> None:
    target = tmp_path / "table.csv"
    atomic_write_text(target, "old,complete\n")
    with pytest.raises(RuntimeError, match="interrupted"), atomic_file(target) as stream:
        stream.write(b"new,partial")
        raise RuntimeError("interrupted")
    assert target.read_text() == "old,complete\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["table.csv"], "no temporary file left"
    fresh = tmp_path / "fresh.csv"
    with pytest.raises(RuntimeError, match="interrupted"), atomic_file(fresh) as stream:
        stream.write(b"partial")
        raise RuntimeError("interrupted")
    assert not fresh.exists()


def chunk(index: int, variants: tuple[str, ...] = ("a", "b")) -> ChunkResult:
    summary = {
        v: {
            **{
                k: np.full(2, float(index))
                for k in ("a_iso", "b_iso", "e_max", "kappa_Ev", "kappa_Ew")
            },
            **{
                k: np.ones(2, dtype=np.int16)
                for k in ("a_limit_joint", "b_limit_joint", "e_limit_joint")
            },
            "status": np.zeros(2, dtype=np.int8),
        }
        for v in variants
    }
    rows = {v: f"{v},{2 * index}\n{v},{2 * index + 1}\n".encode() for v in variants}
    return ChunkResult(index, rows, {}, summary)


def test_store_resume_and_merge_order(tmp_path: Path) -> None:
    store = ChunkStore(tmp_path, "key1")
    assert store.prepare(resume=False) == set()
    for index in (2, 0, 1):  # completion order is arbitrary
        store.write(chunk(index))
    assert ChunkStore(tmp_path, "key1").prepare(resume=True) == {0, 1, 2}
    merge_table(tmp_path / "t.csv", ("variant", "config_id"), store, "iso", ["a", "b"], [0, 1, 2])
    lines = (tmp_path / "t.csv").read_text().splitlines()
    assert lines == ["variant,config_id"] + [f"{v},{i}" for v in "ab" for i in range(6)]
    summary = joined({i: store.summary(i, ["b"]) for i in range(3)}, [0, 1, 2], ["b"])["b"]
    np.testing.assert_array_equal(summary["a_iso"], [0, 0, 1, 1, 2, 2])
    assert store.rows(0, "ab", "a") == b""


def test_store_discards_without_resume_or_other_key(tmp_path: Path) -> None:
    store = ChunkStore(tmp_path, "key1")
    store.prepare(resume=False)
    store.write(chunk(0))
    assert ChunkStore(tmp_path, "key1").prepare(resume=False) == set()
    store.write(chunk(0))
    assert ChunkStore(tmp_path, "key2").prepare(resume=True) == set(), (
        "chunks of another study are stale"
    )
    assert not (tmp_path / CHUNK_DIR / "key1").exists()
    store2 = ChunkStore(tmp_path, "key2")
    store2.discard()
    assert not (tmp_path / CHUNK_DIR).exists()


@pytest.mark.parametrize("size", [1, 2, 3, 4, 5, 10, 11, 1000, 1001])
def test_the_headline_median_is_numpys(size: int) -> None:
    from isodesign.arrays import finite_median

    rng = np.random.default_rng(size)
    for _ in range(20):
        values = rng.normal(size=size) * 10 ** rng.uniform(-5, 5)
        assert finite_median(values) == float(np.median(values))
