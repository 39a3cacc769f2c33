"""Benchmark: what a study's default plot set costs, against the usual matplotlib habits.

For each shipped study given (default: the quick-start list study, the CI grid, the workspace
grid and the random example), each in a fresh process (the matplotlib import is counted),
min of ``--repeats``, the wall time of the run's plot stage, i.e. what the user waits for after
the sweep, and of the whole run (study read, sweep, tables, plots, report):

(1) isodesign as ``isodesign run`` runs it: the plot process forked as the command starts
    (matplotlib imported while the study is read and the run prepared), the figure laid out
    and a list study's curves drawn while the sweep runs, maps or distributions drawn while
    the tables are merged, the figures shared by two processes;
(2) the same drawing in the run's own process, after the sweep;
(3) the same drawing code with the usual habits instead of isodesign's choices: ``pyplot``
    figures with constrained layout and ``savefig`` at 110 dpi with default PNG compression,
    after the sweep (the figures are still reused);

and prints the ratio (3)/(1) of the plot stages. Usage::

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
import json, sys, tempfile, time, types, warnings
began = time.perf_counter()
warnings.simplefilter("ignore")
study_file, mode = sys.argv[1], sys.argv[2]
from isodesign.plots import process as plot_process
if mode == "isodesign":
    plot_process.prestart()  # as `isodesign run` does as it starts
if mode != "isodesign":
    plot_process.forking_available = lambda: False
    plot_process.PlotWorker._prepare = lambda self: None  # everything after the sweep
if mode == "pyplot":  # before any figure module binds isodesign.plots.base; imports stay lazy
    def new_figure(width, height):
        import matplotlib.pyplot as plt
        return plt.figure(figsize=(width, height), layout="constrained")
    def save_png(figure, target):
        figure.savefig(target, format="png", dpi=110)
    def real(name):  # everything else from the real module, loaded on first use
        import importlib.util, os, isodesign
        path = os.path.join(os.path.dirname(isodesign.__file__), "plots", "base.py")
        spec = importlib.util.spec_from_file_location("isodesign_plots_base_as_shipped", path)
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        return getattr(module, name)
    stub = types.ModuleType("isodesign.plots.base")
    stub.new_figure, stub.save_png = new_figure, save_png
    stub.fixed_label_positions = lambda axes: None  # matplotlib places the labels
    stub.__getattr__ = real
    sys.modules["isodesign.plots.base"] = stub
import isodesign.study.runner as runner
from isodesign.study.study_file_reader import load_study
assert "matplotlib" not in sys.modules  # its import is part of what is timed
study = load_study(study_file)
result = runner.run_study(study, tempfile.mkdtemp())
plot_process.discard()
seconds = time.perf_counter() - began
print(json.dumps({"plots": result.timings["plots"], "run": seconds, "figures": len(result.plots)}))
"""

MODES = ("isodesign", "in_process", "pyplot")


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
    print(f"{'study':46} {'figures':>7} {'isodesign':>10} {'in process':>11} {'pyplot':>8} "
          f"ratio   whole run: isodesign, in process")  # fmt: skip
    for study in args.studies:
        best, whole = {}, {}
        for mode in MODES:
            runs = [_python(RUN, study, mode) for _ in range(args.repeats)]
            best[mode] = min(run["plots"] for run in runs)
            whole[mode] = min(run["run"] for run in runs)
        figures = int(runs[0]["figures"])
        ratio = best["pyplot"] / max(best["isodesign"], 1e-3)
        print(
            f"{study:46} {figures:7d} {best['isodesign']:9.3f}s {best['in_process']:10.3f}s "
            f"{best['pyplot']:7.3f}s {ratio:4.1f}x   {whole['isodesign']:.2f} s, "
            f"{whole['in_process']:.2f} s"
        )


if __name__ == "__main__":
    main()
