"""Benchmark: what a study's default plot set costs, against the usual matplotlib habits.

For each shipped study given (default: the quick-start list study, the CI grid, the workspace
grid and the random example), each in a fresh process (the matplotlib import is counted),
min of ``--repeats``, the wall time of the run's plot stage, i.e. what the user waits for after
the sweep:

(1) isodesign as it runs: the empty figure prepared on a thread while the sweep runs;
(2) the same without that thread (everything after the sweep);
(3) the same drawing code with the usual habits instead of isodesign's choices: ``pyplot``
    figures with constrained layout and ``savefig`` at 110 dpi with default PNG compression,
    no thread (the figures are still reused);

and prints the ratio (3)/(1). Usage::

    MPLBACKEND=Agg python benchmarks/bench_plots.py [--repeats 3] [STUDY ...]
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
STUDIES = (
    "studies/paper_puma560.yaml",
    "studies/ci_smoke.yaml",
    "studies/puma560_workspace.yaml",
    "studies/examples/puma560_random_payload.yaml",
)

RUN = """
import json, sys, tempfile, types, warnings
warnings.simplefilter("ignore")
study_file, mode = sys.argv[1], sys.argv[2]
if mode == "pyplot":  # before any figure module binds isodesign.figures; imports stay lazy
    def new_figure(width, height):
        import matplotlib.pyplot as plt
        return plt.figure(figsize=(width, height), layout="constrained")
    def save_png(figure, target):
        figure.savefig(target, format="png", dpi=110)
    stub = types.ModuleType("isodesign.figures")
    stub.new_figure, stub.save_png = new_figure, save_png
    sys.modules["isodesign.figures"] = stub
import isodesign.study.runner as runner
from isodesign.study.loader import load_study
if mode != "isodesign":
    class NoPreparation:
        def __init__(self, study): pass
        def figure(self): return None
    runner.PlotPreparation = NoPreparation
assert "matplotlib" not in sys.modules  # its import is part of what is timed
result = runner.run_study(load_study(study_file), tempfile.mkdtemp())
print(json.dumps({"plots": result.timings["plots"], "figures": len(result.plots)}))
"""

MODES = ("isodesign", "no_thread", "pyplot")


def _python(code: str, *args: str) -> dict[str, float]:
    environment = {**os.environ, "MPLBACKEND": "Agg", "PYTHONPATH": str(REPO)}
    completed = subprocess.run(
        [sys.executable, "-c", code, *args],
        cwd=REPO,
        env=environment,
        capture_output=True,
        text=True,
        check=True,
    )
    return json.loads(completed.stdout.strip().splitlines()[-1])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("studies", nargs="*", default=list(STUDIES))
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    print(f"{'study':46} {'figures':>7} {'isodesign':>10} {'no thread':>10} {'pyplot':>8} ratio")
    for study in args.studies:
        best = {}
        for mode in MODES:
            runs = [_python(RUN, study, mode) for _ in range(args.repeats)]
            best[mode] = min(run["plots"] for run in runs)
        figures = int(runs[0]["figures"])
        ratio = best["pyplot"] / max(best["isodesign"], 1e-3)
        print(
            f"{study:46} {figures:7d} {best['isodesign']:9.3f}s {best['no_thread']:9.3f}s "
            f"{best['pyplot']:7.3f}s {ratio:4.1f}x"
        )


if __name__ == "__main__":
    main()
