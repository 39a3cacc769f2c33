"""A study's plots drawn while the sweep runs, by a forked process.

Drawing is mostly Python holding its interpreter lock, so a child process, unlike a thread,
leaves the sweep's own Python untouched. ``isodesign run`` forks the child as it starts
(:func:`prestart`): it imports matplotlib and loads the font cache on the core that reading
the study leaves idle, lays out the study's figure, draws a list study's curves once the run
has started (they depend on nothing the sweep computes), and a grid's maps or a random study's
distributions as soon as the summaries arrive, while the run merges its tables, two processes
sharing the figures.
Where processes cannot be forked (not Linux), a thread lays out the figure and the drawing
follows the sweep. Should the child fail, the run draws the plots itself, where any error
surfaces.
"""

from __future__ import annotations

import contextlib
import threading
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:  # imported where used: the module itself stays light
    from numpy.typing import NDArray

    from isodesign.plots.plans import CurvePlan, PlotPlan

_READY: list[tuple[Any, Any]] = []
"""A child forked by :func:`prestart` and not yet given a study: (process, connection)."""


def forking_available() -> bool:
    """Whether plots can be drawn in a forked process (Linux)."""
    import multiprocessing
    import sys

    return sys.platform.startswith("linux") and "fork" in multiprocessing.get_all_start_methods()


def prestart() -> None:
    """Fork the plot process now, so that importing matplotlib (a quarter of a second)
    overlaps the run's start-up and preparation, a sizing included (the next
    :class:`PlotWorker` takes it; :func:`discard` stops it if none will)."""
    if forking_available() and not _READY:
        _READY.append(_fork())


def discard() -> None:
    """Stop a prestarted plot process that no run will take (a study without plots)."""
    while _READY:
        process, connection = _READY.pop()
        process.terminate()  # it may still be importing: no need to wait for it
        connection.close()
        process.join()


def _fork() -> tuple[Any, Any]:
    import multiprocessing

    context = multiprocessing.get_context("fork")
    connection, child_end = context.Pipe()
    process = context.Process(target=_serve, args=(child_end,), name="isodesign-plots")
    process.daemon = True
    process.start()
    child_end.close()
    return process, connection


class PlotWorker:
    """The plots of one run: drawn by a (prestarted) child process, or after the sweep.

    Args:
        plan: The study's plot plan (:func:`isodesign.study.outputs.plot_plans.plot_plans`).
        curves: Its curve plan if it draws curves, else ``None``.
        directory: Where the PNG files go (written only after :meth:`begin`).
    """

    def __init__(self, plan: PlotPlan, curves: CurvePlan | None, directory: Path):
        self._plan, self._curves, self._directory = plan, curves, directory
        self._figure: Any = None
        self._summaries: Mapping[str, Mapping[str, NDArray[Any]]] = {}
        self._thread: threading.Thread | None = None
        self._child: Any = None
        self._exiting: Any = None
        self._connection: Any = None
        if forking_available():
            self._child, self._connection = _READY.pop() if _READY else _fork()
            try:
                # plans are plain data: the child never imports the study's schema
                self._connection.send((plan, curves, directory))
            except OSError:
                self.close()
        if self._child is None:
            self._thread = threading.Thread(
                target=self._prepare, name="isodesign-plots", daemon=True
            )
            self._thread.start()

    def _prepare(self) -> None:
        from isodesign.plots.plot_set import empty_figure

        with contextlib.suppress(Exception):
            self._figure = empty_figure(self._plan)

    def begin(self) -> None:
        """Let the child write files: the run has claimed its output folder and started."""
        if self._child is not None:
            with contextlib.suppress(OSError):
                self._connection.send("begin")

    def draw(self, summaries: Mapping[str, Mapping[str, NDArray[Any]]]) -> None:
        """Hand over the sweep's ``summaries``: the child draws them while the run merges its
        tables (:meth:`finish` collects the files)."""
        self._summaries = summaries
        if self._child is not None:
            from isodesign.plots.plans import drawn_columns

            try:  # the columns the figures read: a third less to send
                self._connection.send(drawn_columns(summaries))
            except OSError:
                self._release_child()

    def finish(self) -> list[Path]:
        """The files written, once the plots of the summaries given to :meth:`draw` are drawn."""
        from isodesign.plots.plot_set import write_plots

        if self._child is not None:
            drawn = self._from_child()
            if drawn is not None:
                return drawn
        elif self._thread is not None:
            self._thread.join()
        return write_plots(self._plan, self._curves, self._summaries, self._directory, self._figure)

    def _from_child(self) -> list[Path] | None:
        try:
            status, paths = self._connection.recv()
        except (EOFError, OSError):
            status, paths = "failed", []
        self._release_child()
        return [Path(p) for p in paths] if status == "ok" else None

    def _release_child(self) -> None:
        """Done with the child, whether it drew the plots or not: it exits on its own (a
        process of matplotlib's size takes a hundredth of a second to), :meth:`close` waits."""
        self._connection.close()
        self._exiting, self._child = self._child, None

    def close(self) -> None:
        """Stop a child still drawing (the run failed or was interrupted); wait for it."""
        if self._child is not None:
            if self._child.is_alive():
                self._child.terminate()
            self._child.join()
            self._connection.close()
            self._child = None
        if self._exiting is not None:
            self._exiting.join()
            self._exiting = None


def _warm() -> None:
    """What every figure needs first: matplotlib, the figure modules, the fonts, the PNG writer
    (the analysis of a configuration only once a study's curves are asked for)."""
    from matplotlib import font_manager
    from PIL import PngImagePlugin  # noqa: F401

    import isodesign.plots.distribution_figure
    import isodesign.plots.draw_results
    import isodesign.plots.map_figure  # noqa: F401

    font_manager.findfont(font_manager.FontProperties())


def _warm_curves() -> None:
    import isodesign.analysis.configuration
    import isodesign.plots.curve_figure
    import isodesign.plots.draw_curves  # noqa: F401


def _serve(connection: Any) -> None:
    """The plot process: draw one study's plots, then send ``("ok", paths)`` or
    ``("failed", [])``; exits quietly when the parent goes away."""
    import warnings

    warnings.simplefilter("ignore")  # the parent reports; the child never writes to a terminal
    try:
        from isodesign.collector import collector_paused

        with collector_paused():
            _warm()
        from isodesign.plots.draw_results import empty_result_figure, plot_results

        plan, curve_job, directory = connection.recv()
        figure = empty_result_figure(plan)
        if curve_job is not None:
            with collector_paused():
                _warm_curves()
            from isodesign.plots.curve_figure import CurveFigure
            from isodesign.plots.draw_curves import plot_curves

            curve_figure = CurveFigure()
        if connection.recv() != "begin":
            return
        directory.mkdir(parents=True, exist_ok=True)
        curves = []
        if curve_job is not None:
            curves = _in_two(
                lambda share: plot_curves(curve_job, directory, curve_figure, share),
                len(curve_job.configurations),
            )
        if figure is not None and not connection.poll():  # the sweep is still running: draw
            figure.figure.canvas.draw()  # once, its first drawing costs most
        summaries = connection.recv()
        results = []
        if plan.draws_results:
            results = _in_two(
                lambda share: plot_results(plan, summaries, directory, figure, share),
                len(summaries),
            )
        connection.send(("ok", [str(path) for path in curves + results]))
    except EOFError:
        return
    except Exception:  # the parent draws the plots itself, where the error surfaces
        with contextlib.suppress(Exception):
            connection.send(("failed", []))
    finally:
        connection.close()


def _in_two(draw: Callable[[tuple[int, int]], list[Path]], items: int) -> list[Path]:
    """The ``items`` figures ``draw`` makes, half of them in a process forked from this one
    with the figure already laid out: two cores draw once the sweep leaves them (their order is
    that of one process drawing them all)."""
    import multiprocessing
    import os

    from isodesign.plots.plot_set import plot_order

    if items < 2:
        return draw((0, 1))
    reader, writer = multiprocessing.Pipe(duplex=False)
    pid = os.fork()
    if pid == 0:  # the helper: draw its share, report, and leave without any clean-up
        code = 1
        try:
            reader.close()
            writer.send([str(path) for path in draw((1, 2))])
            code = 0
        finally:
            os._exit(code)
    writer.close()
    try:
        mine = draw((0, 2))
        theirs = [Path(path) for path in reader.recv()]
    finally:
        reader.close()
        os.waitpid(pid, 0)
    return sorted([*mine, *theirs], key=plot_order)
