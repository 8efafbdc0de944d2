"""Plans for a process tolerance: default plans against plans searched for the class.

    python tools/bench/class_plans.py [--parts 48] [--seed 2003] [--workers 2] [--objective-parts 12]

1. ``--parts`` random parts (n = 6 + i mod 7, ``random_polygon(n, seed, i)``) scaled to 100 um
   across, at D = 0.05, 0.1, 0.25, 0.5 um: how many have a proven plan, with the drawing's default
   plan (band replay, verify/vertex_guarantee.prove_class) and with ``plan --vertex-tolerance D``
   (planner/class_plan.py); the lengths of each (mean over the parts both prove) and the time per
   part of the class search.  Every class plan is proven again here with prove_class, the function
   certify uses.  The parts refused are listed with the reason.
2. ``--objective-parts`` of them: the ``tolerance`` objective, D by plan length (shortest, + 1,
   + 2) against the default plan's guarantee, and its time.
Both on ``--workers`` processes; times are per part, wall-clock within the worker.
"""
import argparse
import os
import platform
import time
from concurrent.futures import ProcessPoolExecutor

import numpy as np

from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.part import make_part
from squeezeroll.models.pose_bands import ToleranceClass
from squeezeroll.models.random_part import random_polygon
from squeezeroll.planner.class_plan import most_tolerant_plan, plan_for_class
from squeezeroll.planner.plan import make_plan
from squeezeroll.planner.replay import replay, start_orientations
from squeezeroll.verify.vertex_guarantee import largest_proven, prove_class

CLASS_D_UM = (0.05, 0.1, 0.25, 0.5)
SIZE_UM = 100.0


def bench_part(seed, i):
    n = 6 + i % 7
    v = np.asarray(random_polygon(n, seed, i), dtype=float)
    span = float(np.max(np.hypot(*(v[:, None] - v[None]).transpose(2, 0, 1))))
    return make_part(v * (SIZE_UM / span), units="um", name=f"random_polygon({n}, {seed}, {i})")


def _replay(mech, plan):
    return replay(mech, plan.operations, start_orientations(mech, plan.start), plan.min_well_depth)


def one_part(job):
    """Per D: (default proven, default length, class plan proven, its length, refusal, seconds)."""
    seed, i = job
    part = bench_part(seed, i)
    mech = Mechanics(part.hull)
    default = make_plan(part, mech=mech)
    rep = _replay(mech, default)
    out = {"name": part.name}
    for D in CLASS_D_UM:
        tol = ToleranceClass(vertex_error=D)
        t0 = time.perf_counter()
        res = plan_for_class(part, tol, mech=mech)
        dt = time.perf_counter() - t0
        proven = res.plan is not None and prove_class(mech, res.plan, _replay(mech, res.plan), tol).proven
        out[D] = {"default": prove_class(mech, default, rep, tol).proven, "default_length": default.length,
                  "class": proven, "length": res.plan.length if res.plan is not None else None,
                  "refusal": res.refusal, "seconds": dt}
    return out


def objective(job):
    seed, i = job
    part = bench_part(seed, i)
    mech = Mechanics(part.hull)
    default = make_plan(part, mech=mech)
    d0 = largest_proven(mech, default, _replay(mech, default), ToleranceClass(), "vertex_error").value
    t0 = time.perf_counter()
    res = most_tolerant_plan(part, mech=mech)
    dt = time.perf_counter() - t0
    rows = res.plan.tolerance_by_length if res.plan is not None else ()
    return {"name": part.name, "default": d0, "by_length": [r["vertex_tolerance"] for r in rows], "seconds": dt}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--parts", type=int, default=48)
    ap.add_argument("--objective-parts", type=int, default=12)
    ap.add_argument("--seed", type=int, default=2003)
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()
    print(f"machine: {platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}, "
          f"{args.workers} worker processes")
    t0 = time.perf_counter()
    with ProcessPoolExecutor(args.workers) as pool:
        rows = list(pool.map(one_part, [(args.seed, i) for i in range(args.parts)]))
        objs = list(pool.map(objective, [(args.seed, i) for i in range(args.objective_parts)]))
    wall = time.perf_counter() - t0
    print(f"{args.parts} random parts (n = 6..12, seed {args.seed}) scaled to {SIZE_UM:g} um across; wall {wall:.0f} s")
    print("   D [um]   default plans proven   class plans proven   lengths (both proven): default / class   "
          "class search s/part: median  max")
    for D in CLASS_D_UM:
        r = [row[D] for row in rows]
        both = [x for x in r if x["default"] and x["class"]]
        sec = np.array([x["seconds"] for x in r])
        dl = np.mean([x["default_length"] for x in both]) if both else float("nan")
        cl = np.mean([x["length"] for x in both]) if both else float("nan")
        longer = sum(1 for x in r if x["class"] and not x["default"])
        print(f"  {D:6g}   {sum(x['default'] for x in r):8d} ({100 * np.mean([x['default'] for x in r]):3.0f} %)   "
              f"{sum(x['class'] for x in r):10d} ({100 * np.mean([x['class'] for x in r]):3.0f} %)       "
              f"{dl:.2f} / {cl:.2f}; {longer} proven only by a class plan"
              f"{'':14s}{np.median(sec):.3f} {sec.max():6.3f}")
        for row, x in zip(rows, r):
            if not x["class"]:
                print(f"      refused: {row['name']}: {x['refusal'][:150]}")
    print(f"the tolerance objective on {args.objective_parts} of them: D [um] by length (shortest, +1, +2) "
          f"against the default plan's guarantee")
    for o in objs:
        cells = " ".join("-" if d is None else f"{d:.4g}" for d in o["by_length"])
        print(f"  {o['name']:26s} default {o['default']:.4g}   by length: {cells}   ({o['seconds']:.1f} s)")
    gain = [o["by_length"][0] / o["default"] for o in objs if o["by_length"] and o["by_length"][0] and o["default"]]
    if gain:
        print(f"  shortest-length D / default plan's D: median {np.median(gain):.2f}, min {np.min(gain):.2f}")


if __name__ == "__main__":
    main()
