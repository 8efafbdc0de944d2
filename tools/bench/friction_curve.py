"""Friction-curve benchmark: the exact least friction against the required jaw-error
margin (``squeezeroll friction PART --curve``) on random 12-gons, and the exact minimum at one
margin beside it.

    python tools/bench/friction_curve.py [--parts 20] [--seed 12]

Timed per part: the curve (every step from the resolution to the largest margin any plan has,
for plans of any length and among the shortest) and ``part_friction`` at the default margin.
"""
import argparse
import os
import platform
import time

import numpy as np

from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.part import make_part
from squeezeroll.models.random_part import random_polygon
from squeezeroll.verify.friction_curve import friction_curve
from squeezeroll.verify.part_friction import part_friction


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--parts", type=int, default=20)
    ap.add_argument("--seed", type=int, default=12)
    ap.add_argument("--n", type=int, default=12)
    args = ap.parse_args()
    print(f"machine: {platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}")
    curve_t, fric_t, steps, sloped, evals = [], [], [], 0, []
    for i in range(args.parts):
        part = make_part(random_polygon(args.n, args.seed, i), units="um")
        mech = Mechanics(part.hull)
        t0 = time.perf_counter()
        curve = friction_curve(part, mech)
        curve_t.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        part_friction(part, mech)
        fric_t.append(time.perf_counter() - t0)
        steps.append(len(curve.steps))
        evals.append(curve.evaluations)
        sloped += sum(not (s.flat and s.flat_shortest) for s in curve.steps)
        print(f"  {args.n}-gon {i:2d}: {mech.num_states:2d} states, {len(curve.steps):2d} steps, {curve.evaluations:4d} exact "
              f"evaluations, curve {curve_t[-1]:.2f} s, friction at one margin {fric_t[-1]:.3f} s")
    print(f"friction --curve on a random {args.n}-gon: mean {np.mean(curve_t):.2f} s, median {np.median(curve_t):.2f} s, "
          f"max {np.max(curve_t):.2f} s; {np.mean(steps):.1f} steps on average ({sloped} of {sum(steps)} not flat); "
          f"{np.mean(evals):.0f} exact evaluations per curve")
    print(f"friction at one margin (exact, any length and among the shortest): mean {np.mean(fric_t):.3f} s, "
          f"max {np.max(fric_t):.3f} s (target <= 5 s)")


if __name__ == "__main__":
    main()
