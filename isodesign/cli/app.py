"""The ``isodesign`` console script (and ``python -m isodesign``).

It imports nothing heavy before it knows the command: ``run`` forks its plot process first,
so that matplotlib is imported on the core the start-up leaves idle, then the commands
(:mod:`isodesign.cli.commands`) parse the rest.
"""

from __future__ import annotations

import os
import sys


def main(argv: list[str] | None = None) -> int:
    """Entry point of the console script; returns the exit code."""
    args = sys.argv[1:] if argv is None else argv
    # the commands parallelise over configurations themselves, and BLAS's own threads, idle on
    # batches of 6x6 matrices, would spin on the core the plot process imports matplotlib on
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    if args[:1] != ["run"]:
        from isodesign.cli.commands import dispatch

        return dispatch(args)
    from isodesign.plots import process as plot_process

    # a study's plots need matplotlib: it is imported on the core that reading the study leaves
    # idle (stopped if the study has no plots)
    plot_process.prestart()
    from isodesign.collector import collector_paused

    # the modules of a run, imported ahead; frozen when the run is this process's command line
    with collector_paused(freeze=argv is None):
        from isodesign.cli.commands import dispatch, register

        register(only="run")
    try:
        return dispatch(args)
    finally:
        plot_process.discard()


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
