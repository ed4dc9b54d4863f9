"""Worker processes that draw a run's figures while the main process writes its other outputs.

Matplotlib draws a figure in one thread, and a run's ten figures cost more than the rest of its
outputs together (docs/performance.md, scripts/bench_outputs.py). `auvms run` starts the
workers before it simulates, so that their start-up (a fresh interpreter importing numpy and
matplotlib) overlaps the simulation, which uses one core; after it, each worker gets the series
once and a share of the figures, balanced by their measured cost, while the main process writes
the time series, the recording and the graphs. The figures are the ones `run_figures` draws in
one process, pixel for pixel: the same functions, the same series.

Spawned (not forked) processes: a fork would copy Drake's and Meshcat's threads' locks. On a
one-core machine there are no workers, and everything is drawn in the main process.
"""

from __future__ import annotations

import concurrent.futures
import importlib
import multiprocessing
import os


def _warm_up():
    """Imports matplotlib, numpy and the figure modules before the first figure is asked for."""
    importlib.import_module("auvms_drake.report.figures")


def _draw(series, names, directory, label, title, limits):
    from auvms_drake.report.figures import draw_run_figures

    return draw_run_figures(series, names, directory, label, title, limits)


def shares(names, count: int) -> list[list[str]]:
    """The names split into `count` lists of about equal drawing cost (figures.DRAWING_COST;
    largest first, each to the least loaded list), empty lists dropped."""
    from auvms_drake.report.figures import DRAWING_COST

    loads = [[0, []] for _ in range(count)]
    for name in sorted(names, key=lambda n: -DRAWING_COST.get(n, 3)):
        least = min(loads, key=lambda load: load[0])
        least[0] += DRAWING_COST.get(name, 3)
        least[1].append(name)
    return [share for _, share in loads if share]


class Drawing:
    """The figures being drawn; result() waits for them and gives their paths in the order asked."""

    def __init__(self, futures, names):
        self.futures, self.names = futures, names

    def result(self):
        by_name = {}
        for future in self.futures:
            for path in future.result():
                by_name[path.name] = path
        return [by_name[name] for name in self.names]


class FigureWorkers:
    """A pool of figure-drawing processes (count: default min(2, cores): none on one core).

    Use as a context manager; `draw` hands a run's figures to the workers and returns a
    Drawing."""

    def __init__(self, count: int | None = None):
        cores = os.cpu_count() or 1
        self.count = min(2, cores) if count is None else count
        self.pool = None
        if self.count >= (2 if count is None else 1):
            self.pool = concurrent.futures.ProcessPoolExecutor(
                self.count, mp_context=multiprocessing.get_context("spawn"), initializer=_warm_up)
            # Start every worker now (a pool starts them on demand), so that they import while
            # the caller simulates.
            for _ in range(self.count):
                self.pool.submit(int)

    def draw(self, series, names, directory, label, title, limits=None) -> Drawing:
        if self.pool is None:
            from auvms_drake.report.figures import draw_run_figures

            done = concurrent.futures.Future()
            done.set_result(draw_run_figures(series, names, directory, label, title, limits))
            return Drawing([done], names)
        series = dict(series)  # a plain dict of arrays: pickled once per worker
        futures = [self.pool.submit(_draw, series, share, str(directory), label, title, limits)
                   for share in shares(names, self.count)]
        return Drawing(futures, names)

    def close(self):
        if self.pool is not None:
            self.pool.shutdown(wait=True, cancel_futures=True)
            self.pool = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False


__all__ = ["FigureWorkers", "Drawing", "shares"]
