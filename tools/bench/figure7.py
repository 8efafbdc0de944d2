"""Benchmark: the full Fig. 7 sweep (paper Sec. V) on this machine.

5000 random parts for each n = 3..12 (50,000 parts), exact roll set, start conventions any
and edges, all local cores, into a temporary folder (nothing is reused: a fresh checkpoint).
Prints the wall time and parts per second; the target is at most 60 s on 2 cores.  With
``--profile`` it also profiles one chunk per n in this process and prints where the time goes.

    /work/venv/bin/python tools/bench/figure7.py [--samples 5000] [--workers W] [--profile]
"""
import argparse
import cProfile
import io
import pstats
import tempfile
import time

from squeezeroll.models.workers import default_workers
from squeezeroll.planner.sweep import DEFAULT_SEED, SweepConfig, run_chunk, run_sweep, summarize

TARGET_S = 60.0


def profile(config, parts_per_n=250):
    """Profile one chunk per n in this process; print the top functions by total time."""
    keys = tuple(config.keys)
    prof = cProfile.Profile()
    t0 = time.perf_counter()
    prof.enable()
    for n in config.sizes:
        run_chunk((config.seed, n, 0, parts_per_n, keys))
    prof.disable()
    wall = time.perf_counter() - t0
    parts = parts_per_n * len(config.sizes)
    print(f"\nprofile: {parts} parts in one process, {1e3 * wall / parts:.3f} ms/part (profiler overhead included)")
    buf = io.StringIO()
    stats = pstats.Stats(prof, stream=buf).sort_stats("cumulative")
    stats.print_stats(r"squeezeroll|models|planner|reports", 25)
    print(buf.getvalue())


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--samples", type=int, default=5000)
    p.add_argument("--workers", type=int, default=None, help="default: every core")
    p.add_argument("--seed", type=int, default=DEFAULT_SEED)
    p.add_argument("--profile", action="store_true")
    args = p.parse_args(argv)
    config = SweepConfig(samples=args.samples, seed=args.seed, starts=("any", "edges"), roll_sets=("exact",))
    workers = args.workers or default_workers()
    parts = args.samples * len(config.sizes)
    with tempfile.TemporaryDirectory(prefix="squeezeroll-fig7-bench-") as tmp:
        t0 = time.perf_counter()
        run = run_sweep(config, tmp, workers=workers, progress=False)
        wall = time.perf_counter() - t0
        summary = summarize(config, run)
    print(f"Fig. 7 sweep: {parts} parts (n = {config.sizes[0]}..{config.sizes[-1]}, {args.samples} each), "
          f"exact rolls, starts any + edges, {workers} workers")
    print(f"wall time {wall:.1f} s, {parts / wall:.0f} parts/s, {workers * wall / parts * 1e3:.3f} ms per part "
          f"per worker; target <= {TARGET_S:.0f} s: {'met' if wall <= TARGET_S else 'MISSED'}")
    for c in summary["curves"]:
        if c["n"] in (3, 12):
            print(f"  n = {c['n']:2d} start {c['start']:5s}: mean {c['mean']:.3f}, < 4 operations "
                  f"{100 * c['fraction_below_4']:.1f} %")
    if args.profile:
        profile(config)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
