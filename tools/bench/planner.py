"""Planner benchmark: per-part planning time, scaling with the number of states,
and the paper's linear plan for a 10^5-vertex part.

    python tools/bench/planner.py [--parts 1000] [--sizes 16,32,64,128,256]

Prints the figures recorded in reports/benchmarks.md.  Part generation is outside the
timed region; hull, mechanics (states, thresholds) and planning are inside.
"""
import argparse
import os
import platform
import time

import numpy as np

from squeezeroll.models.hull import convex_hull
from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.part import make_part
from squeezeroll.models.random_part import random_polygon
from squeezeroll.planner.linear import linear_roll
from squeezeroll.planner.plan import make_plan
from squeezeroll.planner.problem import Problem


def near_circular(states, seed=0):
    """A near-circular polygon with ``states`` states, or states + 2 when states / 2 is even: n
    vertices (n = states / 2, made odd) on a circle with a small seeded jitter, so that every
    one of the 2n edge orientations is stable and nothing is symmetric.  (With n even the
    opposite edges are nearly parallel and about half the edge orientations are unstable.)"""
    n = states // 2 | 1
    states = 2 * n
    for attempt in range(1000):
        rng = np.random.default_rng([seed, states, attempt])
        t = 2 * np.pi * (np.arange(n) + rng.uniform(-0.02, 0.02, n)) / n
        r = 1 + rng.uniform(-1e-4, 1e-4, n)
        v = np.column_stack([r * np.cos(t), r * np.sin(t)])
        if Mechanics(convex_hull(v).vertices).num_states == states:
            return v
    raise RuntimeError(f"no near-circular polygon with {states} states")


def bench_random(parts):
    polys = [random_polygon(12, 12, i) for i in range(parts)]
    t0 = time.perf_counter()
    lengths = []
    for v in polys:
        part = make_part(v, units="um", thickness=1.0)
        lengths.append(make_plan(part, start="any", roll_set="exact").length)
    dt = time.perf_counter() - t0
    return dt / parts, np.bincount(lengths)


def bench_scaling(sizes, repeats=3):
    rows = []
    for target in sizes:
        v = near_circular(target)
        m = Mechanics(convex_hull(v).vertices).num_states
        best = np.inf
        for _ in range(repeats if m <= 128 else 1):
            t0 = time.perf_counter()
            part = make_part(v, units="um", thickness=1.0)
            plan = make_plan(part, start="any", roll_set="exact")
            best = min(best, time.perf_counter() - t0)
        rows.append((m, best, plan.length, plan.tie_break_exact))
    return rows


def bench_linear(n_vertices):
    """The linear plan of an n-vertex polygon inscribed in a circle (odd n, jittered angles, so
    nearly every edge orientation is a state): hull, mechanics, symmetry and the plan, timed."""
    n = n_vertices | 1
    rng = np.random.default_rng(5)
    t = 2 * np.pi * (np.arange(n) + rng.uniform(-0.2, 0.2, n)) / n
    v = np.column_stack([np.cos(t), np.sin(t)])
    t0 = time.perf_counter()
    mech = Mechanics(convex_hull(v).vertices)
    x, margin, rolls = linear_roll(Problem(mech))
    return time.perf_counter() - t0, len(mech.hull), mech.num_states, x, margin, rolls


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--parts", type=int, default=1000)
    ap.add_argument("--sizes", default="16,32,64,128,256")
    ap.add_argument("--linear-vertices", type=int, default=100_000)
    args = ap.parse_args()
    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
          f"Python {platform.python_version()}, numpy {np.__version__}")

    per_part, hist = bench_random(args.parts)
    print(f"random 12-gons, exact roll set, start any: {per_part * 1e3:.3f} ms per part over {args.parts} parts "
          f"(target <= 2 ms); plan lengths {dict(enumerate(hist.tolist()))}")

    rows = bench_scaling([int(s) for s in args.sizes.split(",")])
    print("near-circular parts: states, seconds, plan length, tie-breaks exact")
    for m, dt, length, exact in rows:
        print(f"  {m:4d} states: {dt:8.3f} s  length {length:3d}  {'exact' if exact else 'bounded'}")
    ms, ts = np.array([r[0] for r in rows], float), np.array([r[1] for r in rows])
    big = ms >= 32
    slope = np.polyfit(np.log(ms[big]), np.log(ts[big]), 1)[0]
    near128 = [r for r in rows if r[0] >= 128]
    print(f"fitted exponent (>= 32 states): {slope:.2f} (target <= 3); "
          + (f"{near128[0][0]} states: {near128[0][1]:.3f} s (target: 128 states < 2 s)" if near128 else ""))

    dt, nv, m, x, margin, rolls = bench_linear(args.linear_vertices)
    print(f"linear plan, {nv}-vertex hull ({m} states): {dt:.3f} s (target < 1 s); x = {x:.6g}, "
          f"{rolls} rolls, margin {margin:.3g}")


if __name__ == "__main__":
    main()
