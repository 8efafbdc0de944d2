"""The worker processes of the stages' parallel loops: how many cores a process may use, and a
map over forked processes."""
import os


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
