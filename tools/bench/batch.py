"""Batch-report benchmark: a generated wafer of random parts, listed and reported
sequentially, on 2 local processes and on a local Dask cluster of separate worker processes.

    python tools/bench/batch.py [--cells 1000] [--batch-cells 50] [--figures all|none]

The layout is made here with gdstk: CELLS cells P0000..., each one random n-gon (n = 6..12 in
turn, ``random_polygon(n, 0, i)`` scaled to 80 um) on layer 1/0, no top cell; 1 um user unit,
1 nm grid.  ``info --list`` runs on the whole layout (a fresh process); the batches run on the
first BATCH_CELLS cells (a layout of their own, the same parts), and the 1000-cell batch time is
extrapolated from them (printed as such).  The Dask cluster is a ``dask scheduler`` and two
``dask worker`` processes (one thread each, ``--preload squeezeroll.reports.batch`` as a
long-running cluster would be, Dask's profiler off) started here on localhost.
"""
import argparse
import os
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from squeezeroll.models.random_part import random_polygon
from squeezeroll.reports.batch import run_batch
from squeezeroll.reports.report import FIGURES, make_report
from squeezeroll.trajectories.pipeline import PipelineConfig

SIZE_UM = 80.0
SIZES = tuple(range(6, 13))
#: The 10-gon whose single report is timed: random_polygon(10, 0, 1) at 80 um.
TEN_GON = (10, 1)


def make_layout(path, cells):
    """CELLS one-polygon cells of random parts (n = 6..12 in turn), um."""
    import gdstk

    lib = gdstk.Library(unit=1e-6, precision=1e-9)
    for i in range(cells):
        n = SIZES[i % len(SIZES)]
        lib.new_cell(f"P{i:04d}").add(gdstk.Polygon((SIZE_UM * random_polygon(n, 0, i)).tolist(), layer=1))
    lib.write_gds(str(path))


def part_file(path, n, index):
    import json
    path.write_text(json.dumps({"name": f"random-{n}gon-{index}", "units": "um",
                                "vertices": (SIZE_UM * random_polygon(n, 0, index)).tolist()}))
    return path


def one_report_s(path, out, figures, repeat):
    """Median wall and CPU seconds of make_report of ``path`` in this (warm) process."""
    wall, cpu = [], []
    for _ in range(repeat):
        shutil.rmtree(out, ignore_errors=True)
        w, c = time.perf_counter(), time.process_time()
        make_report(path, out, PipelineConfig(), figures=figures)
        wall.append(time.perf_counter() - w)
        cpu.append(time.process_time() - c)
    return statistics.median(wall), statistics.median(cpu)


def dask_cluster(tmp, workers):
    """A ``dask scheduler`` and ``workers`` ``dask worker`` processes on localhost: (address, processes)."""
    from dask.distributed import Client

    dask = str(Path(sys.executable).with_name("dask"))
    # Dask's statistical profiler samples every worker thread each 10 ms; it made this pure-Python
    # work 2 to 3 times slower (measured on this box), so these workers run without it.
    env = {**os.environ, "DASK_DISTRIBUTED__WORKER__PROFILE__ENABLED": "False"}
    info = Path(tmp) / "scheduler.json"
    procs = [subprocess.Popen([dask, "scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
                               "--scheduler-file", str(info)], stderr=subprocess.DEVNULL, stdout=subprocess.DEVNULL)]
    while not info.exists():
        time.sleep(0.1)
    for _ in range(workers):
        procs.append(subprocess.Popen([dask, "worker", "--scheduler-file", str(info), "--nthreads", "1",
                                       "--nworkers", "1", "--no-dashboard", "--host", "127.0.0.1",
                                       "--preload", "squeezeroll.reports.batch"],
                                      stderr=subprocess.DEVNULL, stdout=subprocess.DEVNULL, env=env))
    with Client(scheduler_file=str(info), timeout="30s") as client:
        client.wait_for_workers(workers, timeout=120)
        return client.scheduler.address, procs


def timed_batch(layout, out, figures, **kw):
    """(wall s, BatchResult, the 1-minute load average at the end: other users of the box)."""
    t0 = time.perf_counter()
    res = run_batch(layout, out, PipelineConfig(), progress=False, figures=figures, **kw)
    wall = time.perf_counter() - t0
    assert not res.errors, res.errors[:1]
    return wall, res, os.getloadavg()[0]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cells", type=int, default=1000, help="cells of the layout listed (default 1000)")
    ap.add_argument("--batch-cells", type=int, default=50, help="cells reported in each batch (default 50)")
    ap.add_argument("--figures", choices=("all", "none"), default="all", help="figures the batches draw")
    ap.add_argument("--repeat", type=int, default=3, help="single reports timed (median; default 3)")
    args = ap.parse_args()
    figures = FIGURES if args.figures == "all" else ()
    print(f"machine: {platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}, "
          f"{platform.platform()}; load average {os.getloadavg()[0]:.2f} at the start")
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        layout, subset = tmp / "wafer.gds", tmp / "subset.gds"
        make_layout(layout, args.cells)
        make_layout(subset, args.batch_cells)
        t0 = time.perf_counter()
        listing = subprocess.run([str(Path(sys.executable).with_name("squeezeroll")), "info", str(layout), "--list"],
                                 capture_output=True, text=True, check=True)
        t_list = time.perf_counter() - t0
        print(f"{args.cells}-cell layout ({layout.stat().st_size / 1024:.0f} KiB): 'squeezeroll info --list' "
              f"{t_list:.2f} s in a fresh process ({listing.stdout.splitlines()[0]})")

        ten = part_file(tmp / "ten.json", *TEN_GON)
        make_report(ten, tmp / "warm", PipelineConfig())  # imports and caches, as in a batch worker
        for label, figs in (("every figure", FIGURES), ("--figures none", ())):
            wall, cpu = one_report_s(ten, tmp / "one", figs, args.repeat)
            print(f"one report of the 10-gon {TEN_GON} (no simulation, {label}): {wall:.2f} s wall, {cpu:.2f} s "
                  f"CPU (median of {args.repeat}, warm process)")

        runs = {}
        runs["1 process (this one)"] = timed_batch(subset, tmp / "b1", figures, workers=1)
        per_part = [r["time_s"] for r in runs["1 process (this one)"][1].rows]
        runs["2 local processes"] = timed_batch(subset, tmp / "b2", figures, workers=2)
        address, procs = dask_cluster(tmp, 2)
        try:
            runs["Dask: scheduler + 2 worker processes"] = timed_batch(subset, tmp / "b3", figures,
                                                                        scheduler=address)
        finally:
            for p in procs[::-1]:
                p.terminate()
                p.wait(timeout=30)
        print(f"batch of {args.batch_cells} cells (figures: {args.figures}): per part mean "
              f"{np.mean(per_part):.2f} s, max {np.max(per_part):.2f} s (1 process)")
        seq = runs["1 process (this one)"][0]
        for label, (wall, res, load) in runs.items():
            cpu = sum(r["cpu_s"] for r in res.rows)
            print(f"  {label}: {wall:.1f} s, {args.batch_cells / wall:.2f} parts/s, speed-up {seq / wall:.2f} "
                  f"(load average {load:.1f} at its end); CPU in the reports {cpu:.1f} s ({cpu / wall:.2f} cores "
                  f"busy on average); {args.cells} cells extrapolated: {wall * args.cells / args.batch_cells / 60:.0f} "
                  f"min at this speed, {cpu * args.cells / args.batch_cells / 2 / 60:.0f} min on 2 free cores")


if __name__ == "__main__":
    main()
