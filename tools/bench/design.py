"""Design-for-orientability benchmark: the time ``design`` takes per part (target: under 60 s on a
2-core box) and what it proposes, on a symmetric die, a hexagon, over-friction and marginal parts, and random parts.

    python tools/bench/design.py [--parts 4] [--seed 33]

The parts: the square die 100 um and the regular hexagon 80 um on a 1 nm grid with one pose and
vertex errors up to 0.1 um (beside the hand chamfer of 10 um that meets it), the beam 200 x 10 um
at mu 1 (refused) and 4, the L-bracket 120 x 80 um with 20 um arms at mu 1, the trapezoid of the
worked examples (marginal; minimum feature 0.1 um), and ``--parts`` random n-gons 100 um across
(n = 4..7) asked for 0.9 x their drawing's minimum friction coefficient (verify/part_friction.py).  Prints one row per part and the
median and largest time.
"""
import argparse
import math
import os
import platform
import time

import numpy as np

from squeezeroll.design.changes import Change, Family, apply_change, area_change, drawing_area, drawing_grid
from squeezeroll.design.goals import Goals, judge
from squeezeroll.design.search import Limits, design
from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.part import make_part
from squeezeroll.models.pose_bands import ToleranceClass
from squeezeroll.models.random_part import scaled_random_polygon
from squeezeroll.verify.part_friction import part_friction

HAND_CHAMFER_UM = 10.0
TARGET_S = 60.0


def _hexagon():
    a = 2 * math.pi * np.arange(6) / 6
    return np.round(40.0 * np.column_stack([np.cos(a), np.sin(a)]), 3)


def cases(parts, seed):
    """(name, Part, Goals, Limits, hand chamfer or None)."""
    one_pose = Goals(orient="full", tolerance=ToleranceClass(vertex_error=0.1))
    F = Limits(min_feature=2.0)
    square = make_part([[0, 0], [100, 0], [100, 100], [0, 100]], units="um", name="square_die")
    beam = make_part([[0, 0], [200, 0], [200, 10], [0, 10]], units="um", name="beam")
    out = [("square die 100 um, one pose, D 0.1", square, one_pose, F, True),
           ("hexagon 80 um on 1 nm, one pose, D 0.1", make_part(_hexagon(), units="um", name="hexagon"), one_pose, F,
            True),
           ("beam 200 x 10 um, mu 1", beam, Goals(mu=1.0), F, False),
           ("beam 200 x 10 um, mu 4", beam, Goals(mu=4.0), F, False),
           ("L-bracket 120 x 80 um, mu 1", make_part([[0, 0], [120, 0], [120, 20], [20, 20], [20, 80], [0, 80]],
                                                     units="um", name="L_bracket"), Goals(mu=1.0), F, False),
           ("trapezoid (marginal), F 0.1 um", make_part([[0, 0], [5, 0], [4, 2], [0.5, 2.5]], units="um",
                                                        name="trapezoid"), Goals(), Limits(min_feature=0.1), False)]
    for i in range(parts):
        n = 4 + i % 4
        part = make_part(scaled_random_polygon(n, seed, i, 100.0), units="um", name=f"random_{n}gon_{i}")
        need = part_friction(part, Mechanics(part.hull)).mu_min
        if need > 0:
            out.append((f"random {n}-gon #{i}, mu {0.9 * need:.3g} (0.9 x its least)", part, Goals(mu=0.9 * need), F,
                        False))
    return out


def _hand(part, goals):
    """(area change, met) of the hand chamfer of HAND_CHAMFER_UM at hull vertex 0."""
    new = apply_change(part, Change(Family("chamfer", 0), HAND_CHAMFER_UM), drawing_grid(part.vertices), 2.0)
    return (area_change(part.vertices, new) / drawing_area(part.vertices),
            judge(part.with_vertices(new), goals, certified=True).met)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--parts", type=int, default=4, help="random parts (default 4)")
    ap.add_argument("--seed", type=int, default=33)
    args = ap.parse_args()
    print(f"design benchmark: {platform.processor() or platform.machine()}, {os.cpu_count()} cores")
    print(f"{'part and goals':<50s} {'time s':>7s} {'judged':>6s}  answer")
    times = []
    for name, part, goals, limits, hand in cases(args.parts, args.seed):
        t0 = time.perf_counter()
        res = design(part, goals, limits)
        dt = time.perf_counter() - t0
        times.append(dt)
        if res.best is None:
            answer = f"refused: {res.refusal}"
        elif not res.changed:
            answer = "the drawing meets the goals"
        else:
            j, c = res.best.judgement, res.best.change
            answer = (f"{c.family.kind} of {c.family.where(part.n)}, {c.size:.4g} um: {100 * res.best.area_change:.3g} "
                      f"% area, mu {j.mu_required:.3g}, {j.plan.length} ops, D {j.vertex_tolerance_guaranteed:.3g} um")
        print(f"{name:<50s} {dt:7.1f} {res.evaluations:6d}  {answer}")
        if hand:
            area, met = _hand(part, goals)
            print(f"{'':<50s} {'':>7s} {'':>6s}  hand chamfer {HAND_CHAMFER_UM:g} um: {100 * area:.3g} % area, "
                  f"{'meets' if met else 'does not meet'} the goals")
    print(f"time per part: median {np.median(times):.1f} s, largest {max(times):.1f} s (target under {TARGET_S:g} s) "
          f"over {len(times)} parts")


if __name__ == "__main__":
    main()
