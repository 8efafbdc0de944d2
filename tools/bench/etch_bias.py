"""Etch-bias benchmark: how tight the guaranteed etch bias is (verify/bias_cells.py).

    python tools/bench/etch_bias.py [--parts 300] [--seed 2002] [--workers 1] [--resume FILE]

``--parts`` random parts by the paper's generator (n = 3..12 vertices, cycling), default plans:
the guaranteed etch bias B (cells along the bias, each proven around its own biased hull) against
the smallest breaking bias the scan finds (verify/tolerance.smallest_breaking_scalar: an upper
bound on the truth), and beside it the bias a single proof around the drawing reaches
(bisection, vertex_guarantee.largest_proven) and the vertex error's guaranteed / breaking.
Prints the ratio distribution (median, 10th percentile, min, count) and the time per part.
Rows are appended to ``--resume`` (one JSON line per part) as they finish, so an interrupted run
goes on where it stopped.
"""
import argparse
import json
import os
import platform
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.part import make_part
from squeezeroll.models.pose_bands import ToleranceClass
from squeezeroll.models.random_part import random_polygon
from squeezeroll.planner.plan import make_plan
from squeezeroll.planner.replay import replay, start_orientations
from squeezeroll.verify.tolerance import plan_events, smallest_breaking_part, smallest_breaking_scalar
from squeezeroll.verify.vertex_guarantee import largest_bias, largest_proven, largest_upper


def row(job):
    """One part's figures (part units, seconds)."""
    seed, i = job
    n = 3 + i % 10
    part = make_part(random_polygon(n, seed, i), units="um", name=f"random-{n}-{i}")
    mech = Mechanics(part.hull)
    plan = make_plan(part, mech=mech)
    rep = replay(mech, plan.operations, start_orientations(mech, plan.start))
    base, upper = ToleranceClass(), largest_upper(mech)["etch_bias"]
    t0 = time.perf_counter()
    cells = largest_bias(mech, plan, rep, base)
    t1 = time.perf_counter()
    single = largest_proven(mech, plan, rep, base, "etch_bias").value
    t2 = time.perf_counter()
    breaking = smallest_breaking_scalar(plan, mech, rep, "etch_bias", upper)
    t3 = time.perf_counter()
    vertex = largest_proven(mech, plan, rep, base, "vertex_error").value
    vertex_breaking = smallest_breaking_part(plan, mech, rep, plan_events(mech, plan, rep))
    return {"index": i, "n": n, "operations": len(plan.operations), "upper": upper, "bias": cells.value,
            "cells": len(cells.cells), "bias_single": single, "bias_breaking": None if breaking is None else abs(breaking.value),
            "vertex": vertex, "vertex_breaking": None if vertex_breaking is None else vertex_breaking.D,
            "t_cells": t1 - t0, "t_single": t2 - t1, "t_breaking": t3 - t2}


def _stats(ratios):
    r = np.asarray(ratios)
    return (f"{np.median(r):7.3f} {np.percentile(r, 10):9.3f} {r.min():7.3f} {len(r):6d}" if len(r) else
            "      -         -       -      0")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--parts", type=int, default=300)
    ap.add_argument("--seed", type=int, default=2002)
    ap.add_argument("--workers", type=int, default=1)
    ap.add_argument("--resume", type=Path, default=None, help="JSON lines file of the rows done (read, then appended)")
    args = ap.parse_args()
    print(f"machine: {platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}, "
          f"{args.workers} worker process(es)")
    done = {}
    if args.resume is not None and args.resume.exists():
        for line in args.resume.read_text().splitlines():
            if line.strip():
                r = json.loads(line)
                if r.get("seed") == args.seed:
                    done[r["index"]] = r
    todo = [(args.seed, i) for i in range(args.parts) if i not in done]
    t0 = time.perf_counter()
    with ProcessPoolExecutor(args.workers) as pool:
        for r in pool.map(row, todo, chunksize=1):
            r["seed"] = args.seed
            done[r["index"]] = r
            if args.resume is not None:
                with open(args.resume, "a") as f:  # one whole line per part: a cut run loses at most one
                    f.write(json.dumps(r) + "\n")
    wall = time.perf_counter() - t0
    rows = [done[i] for i in range(args.parts)]
    print(f"{args.parts} random parts (n = 3..12, seed {args.seed}), default plans; {len(todo)} run now in {wall:.0f} s")
    print("guaranteed / smallest breaking found     median  10th pct     min  count")
    broken = [r for r in rows if r["bias_breaking"]]
    print("  etch bias, cells along the bias     " + _stats([r["bias"] / r["bias_breaking"] for r in broken]))
    print("  etch bias, one proof at the drawing " + _stats([r["bias_single"] / r["bias_breaking"] for r in broken]))
    print("  vertex error (for comparison)       " + _stats([r["vertex"] / r["vertex_breaking"] for r in rows
                                                           if r["vertex_breaking"]]))
    unbroken = [r for r in rows if not r["bias_breaking"]]
    at_upper = sum(r["bias"] >= (1 - 1e-9) * r["upper"] for r in unbroken)
    print(f"no breaking bias found up to the shortest edge: {len(unbroken)} parts; their guarantee / that upper end: "
          f"median {np.median([r['bias'] / r['upper'] for r in unbroken]) if unbroken else float('nan'):.3f}, "
          f"{at_upper} reach it")
    cells = np.array([r["cells"] for r in rows])
    tc, ts, tb = (np.array([r[k] for r in rows]) for k in ("t_cells", "t_single", "t_breaking"))
    print(f"cells per guarantee: median {np.median(cells):.0f}, max {cells.max()}")
    print(f"time per part: cells mean {tc.mean():.2f} s (max {tc.max():.2f} s); one proof at the drawing "
          f"{ts.mean():.2f} s; breaking scan {tb.mean():.2f} s")


if __name__ == "__main__":
    main()
