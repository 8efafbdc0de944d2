"""Guaranteed vertex tolerance benchmark (issue 11) on random 12-gons (the paper's generator).

    python tools/bench/vertex_tolerance.py [--parts 1000] [--ratio-parts 300] [--seed 2002] [--workers 2]

1. ``--parts`` parts: the guaranteed tolerance of the default plan (rolls, margin, travel) and of
   the tolerance-optimal plan (``plan --objective tolerance``), median and 10th percentile, as a
   fraction of the part's bounding-box diagonal; the time per part of each (plan + guarantee).
2. ``--ratio-parts`` parts: guaranteed / smallest breaking vertex error found by the adversarial
   search (never above 1 if the guarantee is sound), and which kind of event binds the guarantee.
"""
import argparse
import os
import platform
import time
from collections import Counter
from concurrent.futures import ProcessPoolExecutor

import numpy as np

from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.part import make_part, part_diagonal
from squeezeroll.models.random_part import random_polygon
from squeezeroll.planner.objectives import TOLERANCE_OBJECTIVE
from squeezeroll.planner.plan import make_plan
from squeezeroll.planner.replay import replay, start_orientations
from squeezeroll.verify.tolerance import smallest_breaking_part
from squeezeroll.verify.vertex_guarantee import plan_events, vertex_guarantee


def _guarantee(part, mech, start, objective=None):
    t0 = time.perf_counter()
    plan = make_plan(part, start=start, mech=mech, **({} if objective is None else {"objective": objective}))
    rep = replay(mech, plan.operations, start_orientations(mech, plan.start))
    g = vertex_guarantee(mech, plan, rep)
    threshold_only = min((e.safe_D for e in plan_events(mech, plan, rep) if e.kind == "threshold"), default=np.inf)
    return plan, rep, g, threshold_only, time.perf_counter() - t0


def one_part(job):
    seed, i, start, with_ratio = job
    part = make_part(random_polygon(12, seed, i), units="um")
    mech = Mechanics(part.hull)
    diag = part_diagonal(part)
    plan, rep, g, thr, t_default = _guarantee(part, mech, start)
    _, _, g_tol, thr_tol, t_tol = _guarantee(part, mech, start, TOLERANCE_OBJECTIVE)
    out = {"default": g.vertex_tolerance / diag, "tolerance": g_tol.vertex_tolerance / diag,
           "threshold_default": thr / diag, "threshold_tolerance": thr_tol / diag,
           "t_default": t_default, "t_tolerance": t_tol, "kind": g.weakest.kind}
    if with_ratio:
        t0 = time.perf_counter()
        b = smallest_breaking_part(plan, mech, plan_events(mech, plan, rep), equivalent=g.equivalent)
        out["t_search"] = time.perf_counter() - t0
        out["ratio"] = None if b is None else g.vertex_tolerance / b.D
        out["harmful_kind"] = g.weakest.kind
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--parts", type=int, default=1000)
    ap.add_argument("--ratio-parts", type=int, default=300)
    ap.add_argument("--seed", type=int, default=2002)
    ap.add_argument("--start", default="any", choices=("any", "edges"))
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()
    print(f"machine: {platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}, "
          f"{args.workers} worker processes")
    jobs = [(args.seed, i, args.start, i < args.ratio_parts) for i in range(max(args.parts, args.ratio_parts))]
    t0 = time.perf_counter()
    with ProcessPoolExecutor(args.workers) as pool:
        rows = list(pool.map(one_part, jobs, chunksize=4))
    wall = time.perf_counter() - t0
    rows_all = rows[:args.parts]
    print(f"{len(rows_all)} random 12-gons (seed {args.seed}), start {args.start}; D as a fraction of the "
          f"bounding-box diagonal; wall {wall:.0f} s")
    print("plan        median D    10th pct D   median threshold-only D   mean time/part")
    for key in ("default", "tolerance"):
        D = np.array([r[key] for r in rows_all])
        T = np.array([r["threshold_" + key] for r in rows_all])
        t = np.array([r["t_" + key] for r in rows_all])
        print(f"{key:<10s}  {np.median(D):.3e}   {np.percentile(D, 10):.3e}    {np.median(T):.3e}"
              f"                 {t.mean():.3f} s")
    better = sum(r["tolerance"] > r["default"] * (1 + 1e-9) for r in rows_all)
    print(f"tolerance-optimal plan raises the guarantee on {better} of {len(rows_all)} parts "
          f"(the part's order/stability events bind both on the rest)")
    print("weakest event of the default plan: " + ", ".join(f"{k} {v}" for k, v in
                                                            Counter(r["kind"] for r in rows_all).most_common()))
    ratio_rows = [r for r in rows if "ratio" in r]
    ratios = np.array([r["ratio"] for r in ratio_rows if r["ratio"] is not None])
    none = sum(r["ratio"] is None for r in ratio_rows)
    print(f"guaranteed / smallest breaking found, {len(ratio_rows)} parts ({none} with no break found): "
          f"median {np.median(ratios):.3f}, 10th pct {np.percentile(ratios, 10):.3f}, "
          f"max {ratios.max():.4f} (never above 1: {bool(ratios.max() <= 1 + 1e-9)}); "
          f"search {np.mean([r['t_search'] for r in ratio_rows]):.2f} s/part")
    for kind in ("order", "stability", "threshold"):
        sel = [r["ratio"] for r in ratio_rows if r["ratio"] is not None and r["harmful_kind"] == kind]
        if sel:
            print(f"  bound by {kind:<9s}: {len(sel):4d} parts, median ratio {np.median(sel):.3f}")


if __name__ == "__main__":
    main()
