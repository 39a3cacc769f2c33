"""Benchmark: a 10^6-configuration PUMA 560 sweep streamed through the study runner.

Runs a grid study (q2 x q3 x q5, 100 values each) through :func:`isodesign.study.runner.run_study`
on the process backend with 2 workers and prints the wall time, the throughput and the peak
memory: the largest sum of resident set sizes of this process and its workers, sampled every
0.1 s with psutil, and ``getrusage`` maxima of self and children as a cross-check.

Usage::

    python benchmarks/bench_sweep.py [--points-per-axis 100] [--workers 2] [--backend process]
"""

from __future__ import annotations

import argparse
import contextlib
import resource
import tempfile
import threading
import time
import warnings
from pathlib import Path

import psutil
import yaml

from isodesign.study.runner import run_study
from isodesign.study.study_file_reader import load_study

MIB = 1024.0**2


class MemorySampler:
    """Peak total RSS [bytes] of this process and all its descendants."""

    def __init__(self, period: float = 0.1):
        self.period = period
        self.peak = 0
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)

    def _total(self) -> int:
        me = psutil.Process()
        total = me.memory_info().rss
        for child in me.children(recursive=True):
            with contextlib.suppress(psutil.Error):
                total += child.memory_info().rss
        return total

    def _run(self) -> None:
        while not self._stop.is_set():
            self.peak = max(self.peak, self._total())
            self._stop.wait(self.period)

    def __enter__(self) -> MemorySampler:
        self._thread.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self._stop.set()
        self._thread.join()


def sweep_study(points: int) -> dict[str, object]:
    """A PUMA grid of ``points**3`` configurations (q5 never exactly 0 for even ``points``)."""
    return {
        "name": "bench_sweep",
        "robot": "puma560",
        "tool": [0, 0, 0.1524],
        "configurations": {
            "kind": "grid",
            "units": "deg",
            "joints": {
                "q1": 0,
                "q2": {"start": -225, "stop": 45, "num": points},
                "q3": {"start": -45, "stop": 225, "num": points},
                "q4": 0,
                "q5": {"start": -90, "stop": 90, "num": points},
                "q6": 0,
            },
        },
        "analyses": ["isotropy"],
        "output": {"chunk_size": 10_000, "map_axes": ["q2", "q3"]},
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points-per-axis", type=int, default=100)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--backend", default="process", choices=["serial", "process", "dask"])
    parser.add_argument(
        "--keep", type=Path, default=None, help="write the outputs here and keep them"
    )
    args = parser.parse_args()

    warnings.simplefilter("ignore")
    with tempfile.TemporaryDirectory() as scratch:
        folder = Path(scratch)
        path = folder / "bench_sweep.yaml"
        path.write_text(yaml.safe_dump(sweep_study(args.points_per_axis)))
        study = load_study(path)
        out = args.keep or folder / "out"
        count = study.configurations.count
        print(f"sweep: {count:,} configurations, backend {args.backend}, {args.workers} workers")
        marks: list[float] = []
        began = time.perf_counter()
        with MemorySampler() as memory:
            result = run_study(
                study,
                out,
                backend=args.backend,
                workers=args.workers,
                progress=lambda done, total: marks.append(time.perf_counter()),
            )
        wall = time.perf_counter() - began
        size = (out / "isotropy.csv").stat().st_size
        self_peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
        child_peak = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss * 1024
        print(f"wall time            {wall:8.1f} s  (stages: "
              + ", ".join(f"{k} {v:.1f} s" for k, v in result.timings.items()) + ")")  # fmt: skip
        print(f"throughput           {count / wall:10,.0f} configurations/s end to end")
        print(
            f"                     {count / result.timings['evaluate']:10,.0f} configurations/s in the chunk stage"
        )
        print(
            f"peak memory (sum)    {memory.peak / MIB:8.0f} MiB  (this process + workers, sampled)"
        )
        print(
            f"peak RSS self/child  {self_peak / MIB:8.0f} / {child_peak / MIB:.0f} MiB  (getrusage)"
        )
        print(f"isotropy.csv         {size / MIB:8.0f} MiB, {result.chunks} chunks, "
              f"status {result.status_counts['base']}")  # fmt: skip


if __name__ == "__main__":
    main()
