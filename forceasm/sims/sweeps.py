"""Sweeps through any ``concurrent.futures.Executor``, with a content-keyed result cache and a progress bar.

Every Monte-Carlo sweep of :mod:`forceasm.sims` (the compliant-wrist insertion, the fixture
insertion) runs its trials with :func:`run_ordered` and caches them with
:func:`run_cached`, so a user can pass a local pool, a thread pool or a cluster's
executor (e.g. Dask's ``distributed.Client(...).get_executor()``) to any of them.
"""

from __future__ import annotations

import contextlib
import os
import pickle
from concurrent.futures import Executor, ProcessPoolExecutor, as_completed
from pathlib import Path
from typing import Callable, Iterator, Sequence

def code_digest(source: str, stop_at: str | None = None) -> str:
    r"""The syntax tree of ``source`` as text, for a results hash: without docstrings, cut before ``stop_at``.

    Editing prose or comments leaves it unchanged; editing code changes it. Imports from
    this package are written as from ``sims`` (its name in the repository before it moved
    under :mod:`forceasm`), so the move left the hashes of the committed tables alone.

    >>> code_digest('def f(x):\n    "doc"\n    return x  # why') == code_digest('def f(x):\n    return x')
    True
    >>> code_digest("from forceasm.sims import wrist") == code_digest("from sims import wrist")
    True
    """
    import ast
    import textwrap

    tree = ast.parse(textwrap.dedent(source))
    if stop_at is not None:
        names = [getattr(node, "name", None) for node in tree.body]
        if stop_at not in names:
            raise ValueError(f"stop_at {stop_at!r} is not a top-level definition of the source")
        tree.body = tree.body[:names.index(stop_at)]
    for node in ast.walk(tree):
        body = getattr(node, "body", None)
        if (isinstance(body, list) and body and isinstance(body[0], ast.Expr)
                and isinstance(body[0].value, ast.Constant) and isinstance(body[0].value.value, str)):
            node.body = body[1:] or [ast.Pass()]
        if isinstance(node, ast.ImportFrom) and node.level == 0 and node.module and (
                node.module == "forceasm.sims" or node.module.startswith("forceasm.sims.")):
            node.module = node.module.removeprefix("forceasm.")
    return ast.dump(tree)


#: The progress bar that :func:`run_ordered` reports to while :func:`progress_bar` is active.
_BAR = None


@contextlib.contextmanager
def progress_bar(description: str) -> Iterator[object]:
    """Show a tqdm bar (count, rate, ETA) over every job that :func:`run_ordered` runs inside the block.

    Each call of :func:`run_ordered` adds its jobs to the bar's total, so a sweep made
    of several batches shows one bar; cached results are not counted.
    """
    from tqdm import tqdm

    global _BAR
    outer, _BAR = _BAR, tqdm(total=0, desc=description, unit="trial", smoothing=0.05, dynamic_ncols=True)
    try:
        yield _BAR
    finally:
        _BAR.close()
        _BAR = outer


def cluster_executor(scheduler: str | None = None, workers: int | None = None) -> contextlib.AbstractContextManager:
    """A context manager yielding the ``Executor`` a sweep runs on.

    ``scheduler`` is ``None`` (a local process pool of ``workers``, :func:`default_executor`),
    ``"local"`` (a Dask ``distributed.LocalCluster`` of ``workers`` single-threaded worker
    processes on this machine) or the address of a running Dask scheduler
    (``"tcp://host:8786"``), whose workers must have this repository and its venv.
    """
    if scheduler is None:
        return default_executor(workers)
    if workers is not None and scheduler != "local":
        raise ValueError("workers is set by the cluster when a scheduler address is given; pass one or the other")

    @contextlib.contextmanager
    def dask_executor():
        from distributed import Client, LocalCluster

        with contextlib.ExitStack() as stack:
            if scheduler == "local":
                cluster = stack.enter_context(LocalCluster(
                    n_workers=workers or os.cpu_count() or 1, threads_per_worker=1, processes=True,
                    dashboard_address=None))
                client = stack.enter_context(Client(cluster))
            else:
                client = stack.enter_context(Client(scheduler))
            yield client.get_executor(pure=False)

    return dask_executor()


def default_executor(max_workers: int | None = None) -> Executor:
    """A local process pool sized to the machine (``os.cpu_count()``), with ``spawn`` workers.

    ``spawn`` because Drake's plant is not fork-safe once built in the parent.
    """
    import multiprocessing

    return ProcessPoolExecutor(max_workers=max_workers or os.cpu_count() or 1,
                               mp_context=multiprocessing.get_context("spawn"))


def run_ordered(func: Callable, jobs: Sequence, *, executor: Executor | None = None,
                on_result: Callable[[int, object], None] | None = None) -> list:
    """``[func(job) for job in jobs]`` computed through ``executor.submit``, results in job order.

    ``func`` and the jobs must be picklable for a process pool. ``on_result(index,
    result)`` is called as each job finishes (completion order). Without an executor a
    :func:`default_executor` of at most ``len(jobs)`` workers is created and shut down.
    """
    if not jobs:
        return []

    def drain(pool: Executor) -> list:
        futures = {pool.submit(func, job): i for i, job in enumerate(jobs)}
        if _BAR is not None:
            _BAR.total += len(jobs)
            _BAR.refresh()
        results: list = [None] * len(jobs)
        for future in as_completed(futures):
            index = futures[future]
            results[index] = future.result()
            if _BAR is not None:
                _BAR.update(1)
            if on_result is not None:
                on_result(index, results[index])
        return results

    if executor is not None:
        return drain(executor)
    with default_executor(min(len(jobs), os.cpu_count() or 1)) as pool:
        return drain(pool)


def run_cached(func: Callable, jobs: Sequence, paths: Sequence[Path], *,
               executor: Executor | None = None) -> list:
    """:func:`run_ordered` that reuses the pickled result at ``paths[i]`` when it exists.

    The caller keys each path by everything the result depends on (the job, the
    settings, the model's source, the Drake version), so a cached result is what the
    code would compute now. Each fresh result is written as it finishes, through a
    temporary file and a rename, so an interrupted sweep keeps its finished work.
    """
    todo = [i for i, path in enumerate(paths) if not Path(path).is_file()]

    def store(k: int, result) -> None:
        path = Path(paths[todo[k]])
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_suffix(f".{os.getpid()}.tmp")
        tmp.write_bytes(pickle.dumps(result))
        tmp.replace(path)

    fresh = run_ordered(func, [jobs[i] for i in todo], executor=executor, on_result=store)
    done = dict(zip(todo, fresh))
    return [done[i] if i in done else pickle.loads(Path(paths[i]).read_bytes()) for i in range(len(jobs))]
