"""Backends: the same bytes from serial, a Dask cluster at an address and a LocalCluster the
runner starts; option checks."""

from __future__ import annotations

from pathlib import Path

import pytest
from study_support import GRID_STUDY, write_study

from isodesign.errors import ConfigError
from isodesign.study.backends import SerialBackend, check_backend_options
from isodesign.study.runner import run_study
from isodesign.study.study_file_reader import load_study

pytestmark = pytest.mark.filterwarnings(
    "ignore:.*triangle inequality", "ignore::DeprecationWarning"
)


def tables(out: Path) -> tuple[bytes, bytes]:
    return (out / "isotropy.csv").read_bytes(), (out / "ab_curve.csv").read_bytes()


def test_dask_cluster_and_local_cluster_are_byte_identical(tmp_path: Path) -> None:
    from distributed import LocalCluster

    study = load_study(write_study(tmp_path, GRID_STUDY))
    run_study(study, tmp_path / "serial", backend="serial")
    expected = tables(tmp_path / "serial")
    run_study(study, tmp_path / "threads", backend="threads", workers=2)
    assert tables(tmp_path / "threads") == expected
    with LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None
    ) as cluster:
        result = run_study(
            study, tmp_path / "remote", backend="dask", scheduler=cluster.scheduler_address
        )
    assert tables(tmp_path / "remote") == expected
    assert result.chunks == 7
    manifest = (tmp_path / "remote" / "run.json").read_text()
    assert '"backend": "dask"' in manifest and '"workers": 2' in manifest
    run_study(study, tmp_path / "local", backend="dask", workers=2)
    assert tables(tmp_path / "local") == expected


def test_backend_options_are_checked() -> None:
    with pytest.raises(
        ConfigError,
        match=r"--backend: unknown backend 'gpu' \(choose threads, serial, process, dask\)",
    ):
        check_backend_options("gpu", None, None)
    with pytest.raises(ConfigError, match=r"--workers: must be >= 1, got 0"):
        check_backend_options("process", 0, None)
    with pytest.raises(ConfigError, match=r"--scheduler: a scheduler address needs --backend dask"):
        check_backend_options("process", 2, "tcp://127.0.0.1:8786")


def test_serial_backend_keeps_order() -> None:
    backend = SerialBackend()
    assert list(backend.map_unordered(lambda x: x * x, range(5))) == [0, 1, 4, 9, 16]
    assert backend.workers == 1


def test_thread_backend_shares_the_kernel_threads_and_runs_one_task_alone() -> None:
    import threading

    from isodesign.native import default_threads
    from isodesign.study.backends import ThreadBackend

    def where(_: int) -> tuple[str, int]:
        return threading.current_thread().name, default_threads()

    backend = ThreadBackend(2)
    try:
        many = list(backend.map_unordered(where, range(6)))
        alone = list(backend.map_unordered(where, range(1)))
    finally:
        backend.close()
    assert all(name.startswith("isodesign-chunk") for name, _ in many)
    assert {threads for _, threads in many} == {max(1, default_threads() // 2)}
    assert alone == [(threading.current_thread().name, default_threads())]
