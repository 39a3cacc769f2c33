"""Benchmark: the sizing stage of ``isodesign run`` (``timings_s.sizing`` in run.json) on the
shipped 20,000-configuration PUMA 560 study, against what a user would otherwise do.

(1) ``python -m isodesign run studies/examples/puma560_random_sizing.yaml --quiet`` in a fresh
    process, ``--repeats`` times: ``timings_s.sizing`` and ``timings_s.total`` from run.json, and
    whether cvxpy was imported by the run.
(2) The stage alone in a fresh process (the study loaded as ``run`` loads it): wall time and
    CPU time (all threads; what load from other processes changes least).
(3) In a fresh process, the straightforward way on the same configurations: the same
    requirement coefficients (dynamics of the 20,000 configurations, the same ``exclude``),
    then ``import cvxpy`` and one LP over every row (40,000 rows per joint) solved with Clarabel;
    and the LP the sizing poses on its candidate rows (``lp_min_cost``, cvxpy + Clarabel).
    Its bounds are checked against the run's ``sizing.csv`` (relative 1e-6).

Target: ``timings_s.sizing`` < 0.5 s. The last lines are a compact summary to paste. Usage::

    python benchmarks/bench_sizing_stage.py [--repeats 3]
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
STUDY = REPO / "studies" / "examples" / "puma560_random_sizing.yaml"
TARGET_S = 0.5
AGREEMENT = 1e-6

NAIVE = r"""
import json, sys, time
import numpy as np
t0 = time.perf_counter()
from isodesign.study.study_file_reader import load_study
from isodesign.sizing.problem import SizingProblem
from isodesign.sizing.coefficients import requirement_coefficients, sizing_faces
from isodesign.sizing.convex.per_joint import ConvexSizing
study = load_study(sys.argv[1])
block = study.configurations.block(0, study.configurations.count)
q = block.q[block.in_limits]
problem = SizingProblem.from_spec(study.spec.sizing, study.robot, q, weights=study.weights,
                                  study_dir=study.path.parent)
t1, c1 = time.perf_counter(), time.process_time()
op = sizing_faces(problem.robot, problem.q)
problem, keep = problem.excluding(op.jacobian_conditioning)
op = op.take(np.flatnonzero(keep))
c = requirement_coefficients(op, problem.weights)
t2 = time.perf_counter()
import cvxpy as cp
t3 = time.perf_counter()
levels = problem.levels
n = c.dof
typical = np.abs(c.gravity) + c.linear + c.angular + c.velocity_upper + c.velocity_lower
unit = np.maximum(np.median(typical, axis=0), 1e-9)
x = cp.Variable(n)
rows = np.ones((c.count, 1)) @ cp.reshape(x, (1, n), order="C")
lp = cp.Problem(cp.Minimize(unit @ x), [
    x >= 0,
    rows >= (c.gravity + c.dynamic_upper(levels)) / unit,
    rows >= (-c.gravity + c.dynamic_lower(levels)) / unit,
])
lp.solve(solver=cp.CLARABEL)
t4, c4 = time.perf_counter(), time.process_time()
sizing = ConvexSizing.from_problem(problem, c)
candidate = sizing.lp_min_cost(levels)
t5 = time.perf_counter()
print(json.dumps({
    "coefficients": t2 - t1, "import_cvxpy": t3 - t2, "full_lp": t4 - t3, "cpu": c4 - c1,
    "candidate_lp": t5 - t4, "status": str(lp.status), "rows": int(2 * c.count),
    "full_bound": (np.asarray(x.value) * unit).tolist(),
    "candidate_bound": candidate.torque_bound.tolist(),
}))
"""

STAGE = r"""
import json, sys, time
from isodesign.study import runner
from isodesign.study.study_file_reader import load_study
study = load_study(sys.argv[1])
wall, cpu = time.perf_counter(), time.process_time()
result = runner._size(study)
print(json.dumps({"wall": time.perf_counter() - wall, "cpu": time.process_time() - cpu,
                  "cvxpy": "cvxpy" in sys.modules, "status": result.status}))
"""


def _environment() -> dict[str, str]:
    environment = {**os.environ, "MPLBACKEND": "Agg", "PYTHONPATH": str(REPO)}
    environment.pop("PYTHONDONTWRITEBYTECODE", None)
    return environment


def run_once(out: Path) -> tuple[dict[str, float], bool, np.ndarray]:
    """One ``isodesign run`` of the study: its timings, whether cvxpy was imported, the bounds."""
    probe = (
        "import runpy, sys; sys.argv = ['isodesign', 'run', sys.argv[1], '--quiet', '--force',"
        " '--out', sys.argv[2]]\ntry:\n    runpy.run_module('isodesign', run_name='__main__')\n"
        "finally:\n    print('CVXPY', 'cvxpy' in sys.modules, file=sys.stderr)"
    )
    done = subprocess.run(
        [sys.executable, "-c", probe, str(STUDY), str(out)],
        env=_environment(), capture_output=True, text=True, check=False,
    )  # fmt: skip
    if done.returncode != 0:
        raise SystemExit(f"isodesign run failed ({done.returncode}): {done.stderr[-2000:]}")
    timings = json.loads((out / "run.json").read_text())["timings_s"]
    imported = "CVXPY True" in done.stderr
    import pandas as pd

    bound = pd.read_csv(out / "sizing.csv")["torque_bound [N*m]"].to_numpy()
    return timings, imported, bound


def child(script: str) -> dict[str, object]:
    """The JSON line ``script`` prints, run on the study in a fresh process."""
    done = subprocess.run(
        [sys.executable, "-c", script, str(STUDY)],
        env=_environment(), capture_output=True, text=True, check=True,
    )  # fmt: skip
    result: dict[str, object] = json.loads(done.stdout.strip().splitlines()[-1])
    return result


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    print(f"load average before: {os.getloadavg()[0]:.2f} on {os.cpu_count()} CPUs")
    runs, imported_any, bound = [], False, np.empty(0)
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(args.repeats):
            timings, imported, bound = run_once(Path(tmp) / "out")
            runs.append(timings)
            imported_any |= imported
            print(f"(1) run {i + 1}: timings_s.sizing {timings['sizing']:.3f} s, "
                  f"total {timings['total']:.3f} s, cvxpy imported: {imported}")  # fmt: skip
    stages = [child(STAGE) for _ in range(args.repeats)]
    for i, r in enumerate(stages):
        print(f"(2) stage {i + 1}: wall {r['wall']:.3f} s, CPU {r['cpu']:.3f} s, "
              f"cvxpy imported: {r['cvxpy']}, {r['status']}")  # fmt: skip
    naive = [child(NAIVE) for _ in range(args.repeats)]
    for i, r in enumerate(naive):
        print(f"(3) naive {i + 1}: coefficients {r['coefficients']:.3f} s + import cvxpy "
              f"{r['import_cvxpy']:.3f} s + full LP ({r['rows']} rows over 6 joints, {r['status']}) "
              f"{r['full_lp']:.3f} s (CPU {r['cpu']:.3f} s); candidate-row LP {r['candidate_lp']:.3f} s")  # fmt: skip
        for key in ("full_bound", "candidate_bound"):
            np.testing.assert_allclose(np.asarray(r[key]), bound, rtol=AGREEMENT, atol=1e-9)
    print(f"    the LPs' bounds agree with sizing.csv to {AGREEMENT:g} (relative)")
    sizing = min(t["sizing"] for t in runs)
    naive_stage = min(
        float(r["coefficients"]) + float(r["import_cvxpy"]) + float(r["full_lp"]) for r in naive
    )
    lp_stage = min(
        float(r["coefficients"]) + float(r["import_cvxpy"]) + float(r["candidate_lp"])
        for r in naive
    )
    print(f"load average after: {os.getloadavg()[0]:.2f}")
    print("summary (best of runs):")
    print(f"  timings_s.sizing {sizing:.3f} s (target < {TARGET_S} s: "
          f"{'met' if sizing < TARGET_S else 'NOT met'}); cvxpy imported: {imported_any}")  # fmt: skip
    print(f"  the stage alone: wall {min(float(r['wall']) for r in stages):.3f} s")
    print(f"  naive: coefficients + import cvxpy + full LP {naive_stage:.3f} s "
          f"({naive_stage / sizing:.1f}x)")  # fmt: skip
    cpu, naive_cpu = min(float(r["cpu"]) for r in stages), min(float(r["cpu"]) for r in naive)
    print(f"  CPU: the stage {cpu:.3f} s, naive {naive_cpu:.3f} s ({naive_cpu / cpu:.1f}x)")
    print(f"  coefficients + import cvxpy + candidate-row LP {lp_stage:.3f} s "
          f"({lp_stage / sizing:.1f}x)")  # fmt: skip


if __name__ == "__main__":
    main()
