"""Fabrication-tolerance benchmark: how tight the proofs are, per class.

    python tools/bench/vertex_tolerance.py [--parts 300] [--seed 2002] [--workers 2] [--class-parts 48]

1. The bundled parts and ``--parts`` random 12-gons (the paper's generator), default plans: the
   guaranteed vertex error D, etch bias B and jaw tilt G (proofs on pose bands) against the
   smallest breaking member the adversarial searches find (an upper bound on the truth):
   guaranteed / found, median and 10th percentile, and the time per part.
2. ``--class-parts`` random parts (n = 6..12) scaled to 100 um across: at D = 0.05, 0.1, 0.25,
   0.5 um, how many default plans are proven, refuted (a breaking member within D) or undecided.
"""
import argparse
import os
import platform
import time
from concurrent.futures import ProcessPoolExecutor

import numpy as np

from squeezeroll.models.formats.part_files import bundled_part
from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.part import make_part
from squeezeroll.models.pose_bands import ToleranceClass
from squeezeroll.models.random_part import random_polygon
from squeezeroll.planner.plan import make_plan
from squeezeroll.planner.replay import replay, start_orientations
from squeezeroll.verify.tolerance import plan_events, smallest_breaking_part, smallest_breaking_scalar
from squeezeroll.verify.vertex_guarantee import CLASS_JAW_TILT_MAX_RAD, largest_upper, prove_class, vertex_guarantee

BUNDLED = ("rectangle", "trapezoid", "comb_drive_L", "pentagon_fig6", "triangle")
CLASS_D_UM = (0.05, 0.1, 0.25, 0.5)


def _planned(part):
    mech = Mechanics(part.hull)
    plan = make_plan(part, mech=mech)
    return mech, plan, replay(mech, plan.operations, start_orientations(mech, plan.start))


def tightness(part):
    """{axis: (guaranteed, smallest breaking found or None)}, the pose band at D, and the times."""
    mech, plan, rep = _planned(part)
    t0 = time.perf_counter()
    g = vertex_guarantee(mech, plan, rep)
    t_proof = time.perf_counter() - t0
    t0 = time.perf_counter()
    b = smallest_breaking_part(plan, mech, rep, plan_events(mech, plan, rep))
    bias = smallest_breaking_scalar(plan, mech, rep, "etch_bias", largest_upper(mech)["etch_bias"])
    tilt = smallest_breaking_scalar(plan, mech, rep, "jaw_tilt_rad", CLASS_JAW_TILT_MAX_RAD)
    t_search = time.perf_counter() - t0
    return {"name": part.name, "n": len(mech.hull),
            "vertex": (g.vertex.value, None if b is None else b.D),
            "bias": (g.etch_bias.value, None if bias is None else abs(bias.value)),
            "tilt": (g.jaw_tilt.value, None if tilt is None else abs(tilt.value)),
            "pose": g.vertex.pose_within_rad, "open": g.vertex.holds_open, "t_proof": t_proof, "t_search": t_search}


def _random(job):
    seed, i = job
    return tightness(make_part(random_polygon(12, seed, i), units="um"))


def verdicts(job):
    """Proven / refuted / undecided for the default plan of one part scaled to 100 um at each D."""
    seed, i = job
    n = 6 + i % 7
    v = random_polygon(n, seed, i)
    span = max(float(np.hypot(*(p - q))) for p in v for q in v)
    part = make_part(v * (100.0 / span), units="um")
    mech, plan, rep = _planned(part)
    b = smallest_breaking_part(plan, mech, rep, plan_events(mech, plan, rep))
    out = {}
    for D in CLASS_D_UM:
        if prove_class(mech, plan, rep, ToleranceClass(vertex_error=D)).proven:
            out[D] = "proven"
        elif b is not None and b.D <= D:
            out[D] = "refuted"
        else:
            out[D] = "undecided"
    return out


def _ratios(rows, axis):
    r = np.array([g / f for g, f in (row[axis] for row in rows) if f])
    return r


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--parts", type=int, default=300)
    ap.add_argument("--class-parts", type=int, default=48)
    ap.add_argument("--seed", type=int, default=2002)
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args()
    print(f"machine: {platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}, "
          f"{args.workers} worker processes")
    print("bundled parts, default plans (guaranteed / smallest breaking found):")
    for name in BUNDLED:
        r = tightness(bundled_part(name))
        cells = []
        for axis, unit in (("vertex", "um"), ("bias", "um"), ("tilt", "rad")):
            g, f = r[axis]
            cells.append(f"{axis} {g:.4g} / {'-' if f is None else f'{f:.4g}'} {unit}"
                         + (f" ({g / f:.2f})" if f else ""))
        print(f"  {name:14s} " + "; ".join(cells) + f"; pose band {r['pose'] if r['pose'] is None else round(r['pose'], 4)} rad")
        if r["vertex"][0] == 0:
            print(f"  {'':14s} held open by: {r['open'][:160]}")
    t0 = time.perf_counter()
    with ProcessPoolExecutor(args.workers) as pool:
        rows = list(pool.map(_random, [(args.seed, i) for i in range(args.parts)], chunksize=2))
        classes = list(pool.map(verdicts, [(args.seed + 1, i) for i in range(args.class_parts)], chunksize=2))
    wall = time.perf_counter() - t0
    print(f"{args.parts} random 12-gons (seed {args.seed}), default plans; wall {wall:.0f} s")
    print("class        parts with a break found   median   10th pct   min")
    for axis in ("vertex", "bias", "tilt"):
        r = _ratios(rows, axis)
        print(f"  {axis:10s} {len(r):10d}            {np.median(r):8.3f} {np.percentile(r, 10):9.3f} {r.min():7.3f}")
    tp, ts = np.array([r["t_proof"] for r in rows]), np.array([r["t_search"] for r in rows])
    print(f"time per part: proofs (three bounds) mean {tp.mean():.2f} s, median {np.median(tp):.2f} s; "
          f"breaking searches mean {ts.mean():.2f} s")
    print(f"{args.class_parts} random parts (n = 6..12, seed {args.seed + 1}) scaled to 100 um across, default plans:")
    for D in CLASS_D_UM:
        got = [c[D] for c in classes]
        print(f"  D = {D:4g} um: proven {got.count('proven'):3d}, refuted {got.count('refuted'):3d}, "
              f"undecided {got.count('undecided'):3d}")


if __name__ == "__main__":
    main()
