"""The worker processes of the stages' parallel loops: how many cores a process may use, a map
over forked processes, and independent tasks run here, on a local process pool or on a Dask
distributed cluster (run_tasks: the Fig. 7 sweep and the batch reports)."""
import os

from squeezeroll.models.errors import SqueezeRollError


def default_workers():
    """The cores this process may use."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - not Linux
        return os.cpu_count() or 1


def parallel_map(fn, jobs, workers):
    """[fn(job) for job in jobs] in ``workers`` forked processes (in this one when 1).

    Fork, not spawn: a worker then needs no fresh import of pydrake; nothing here holds a
    thread (Meshcat is only started after the simulations, in this process)."""
    if workers <= 1 or len(jobs) <= 1:
        return [fn(j) for j in jobs]
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor
    with ProcessPoolExecutor(max_workers=workers, mp_context=multiprocessing.get_context("fork")) as pool:
        return list(pool.map(fn, jobs))


def run_tasks(fn, tasks, *, workers=None, scheduler=None, preload=()):
    """Yield ``(i, result, error)`` for every ``tasks[i]`` as it finishes (any order): ``fn(task)``,
    or the exception it raised (error; result None then), also when its worker died.

    ``fn`` is a top-level function of plain data.  scheduler: a Dask scheduler address
    (``tcp://host:8786``); else ``workers`` local processes (default: every core; 1 runs in this
    process), forked from a forkserver that has imported the modules ``preload``."""
    if not tasks:
        return
    if scheduler is not None:
        yield from _run_dask(fn, tasks, scheduler)
        return
    workers = default_workers() if workers is None else int(workers)
    if workers < 1:
        raise SqueezeRollError(f"workers must be an integer >= 1; given {workers!r}.")
    if workers == 1 or len(tasks) == 1:
        for i, task in enumerate(tasks):
            try:
                yield i, fn(task), None
            except Exception as exc:  # the caller decides whether one task's failure ends the run
                yield i, None, exc
        return
    yield from _run_pool(fn, tasks, workers, preload)


def _run_pool(fn, tasks, workers, preload):
    import multiprocessing
    from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait

    # forkserver: workers fork from a clean preloaded server, never from this (maybe threaded)
    # process; each imports squeezeroll once.
    ctx = multiprocessing.get_context("forkserver")
    ctx.set_forkserver_preload(list(preload))
    pool = ProcessPoolExecutor(max_workers=min(workers, len(tasks)), mp_context=ctx)
    try:
        pending = {pool.submit(fn, t): i for i, t in enumerate(tasks)}
        while pending:
            done, _ = wait(pending, return_when=FIRST_COMPLETED)
            for fut in done:
                i = pending.pop(fut)
                exc = fut.exception()
                yield i, None if exc else fut.result(), exc
    finally:
        pool.shutdown(wait=True, cancel_futures=True)


def _run_dask(fn, tasks, scheduler):
    try:
        from dask.distributed import Client, as_completed
    except ImportError:
        raise SqueezeRollError("a Dask scheduler needs dask.distributed (pip install 'dask[distributed]').") from None
    try:
        client = Client(scheduler, timeout="10s")
    except (OSError, TimeoutError, ValueError) as exc:
        raise SqueezeRollError(f"scheduler {scheduler}: cannot connect to a Dask scheduler "
                               f"({exc.__class__.__name__}: {str(exc).splitlines()[0] if str(exc) else ''}).") \
            from None
    try:
        futures = client.map(fn, tasks, pure=False)
        index = {fut.key: i for i, fut in enumerate(futures)}
        for fut in as_completed(futures):
            exc = fut.exception()
            yield index[fut.key], None if exc else fut.result(), exc
    finally:
        client.close()
