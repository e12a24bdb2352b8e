"""Where the runs of a sweep execute, for semiactive.sweep() and the ``semiactive sweep --executor dask``
driver (python3 -m semiactive.dask_driver). An executor is ``execute(indices, on_result)``: it runs the runs
of the sweep file with those indices and calls ``on_result(result)`` once per run, from the calling thread,
as runs finish; the C++ sweep writes the rows. A worker runs a run by its index: every process expands the
sweep file into the same runs (the Monte Carlo draws are machine-independent), so a task is two small
values, and the sweep file must be readable by the workers at the same path."""

import functools
import os
import sys
import uuid

from . import _core


@functools.lru_cache(maxsize=16)
def _plan(spec, modified):
    """The sweep file expanded once per process (and again when the file changes)."""
    del modified  # part of the cache key only
    return _core.SweepPlan(spec)


def run_task(spec, index):
    """One run of the sweep file ``spec`` (an absolute path), the task a Dask worker executes: the result
    as a dict (index, scenario_name, metrics as JSON text or None, wall_time_s, error)."""
    return _plan(spec, os.stat(spec).st_mtime_ns).run(index)


def error_result(index, message):
    """The result of a run that did not come back (its task failed): a row with the error."""
    return {"index": index, "scenario_name": "", "metrics": None, "wall_time_s": 0.0, "error": message}


def _progress_bar(total, show):
    if not show:
        return None
    from tqdm import tqdm
    # disable=None: only on a terminal.
    return tqdm(total=total, unit="run", file=sys.stderr, disable=None, dynamic_ncols=True, smoothing=0.1)


def thread_executor(spec, jobs=None, progress=True):
    """Local threads (``jobs``, default the CPU count): the runs release the GIL."""
    from concurrent.futures import ThreadPoolExecutor, as_completed
    spec = os.path.abspath(spec)
    workers = jobs or os.cpu_count() or 1

    def execute(indices, on_result):
        bar = _progress_bar(len(indices), progress)
        with ThreadPoolExecutor(max_workers=workers) as pool:
            futures = {pool.submit(run_task, spec, i): i for i in indices}
            for future in as_completed(futures):
                try:
                    result = future.result()
                except Exception as e:  # the task raises only for a bad index or an unreadable file
                    result = error_result(futures[future], f"{type(e).__name__}: {e}")
                on_result(result)
                if bar is not None:
                    bar.update(1)
        if bar is not None:
            bar.close()

    return execute, workers


def dask_executor(spec, client=None, jobs=None, progress=True):
    """A dask.distributed cluster: ``client`` (a Client), or a LocalCluster of ``jobs`` single-threaded
    worker processes (default the CPU count) started here and closed at the end. Each run is one task; a
    task whose worker dies is run again elsewhere by the scheduler, and a task that fails for good (an
    error in the task, or too many dead workers) is a row with its error."""
    from distributed import as_completed
    spec = os.path.abspath(spec)
    workers = jobs or os.cpu_count() or 1

    def execute(indices, on_result):
        own = None
        dask_client = client
        if dask_client is None:
            from distributed import Client, LocalCluster
            own = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                               dashboard_address=None)
            dask_client = Client(own)
        try:
            bar = _progress_bar(len(indices), progress)
            token = uuid.uuid4().hex  # a sweep's tasks are distinct from another sweep's on the same cluster
            futures = [dask_client.submit(run_task, spec, i, key=f"semiactive-run-{i}-{token}")
                       for i in indices]
            index_of = {f.key: i for f, i in zip(futures, indices)}
            for future in as_completed(futures):
                i = index_of[future.key]
                try:
                    result = future.result()
                except Exception as e:
                    result = error_result(i, f"dask: {type(e).__name__}: {e}")
                future.release()
                on_result(result)
                if bar is not None:
                    bar.update(1)
            if bar is not None:
                bar.close()
        finally:
            if own is not None:
                dask_client.close()
                own.close()

    return execute, workers


__all__ = ["dask_executor", "error_result", "run_task", "thread_executor"]
