"""Benchmark: friction-bound bisection with Drake MathematicalProgram + Clarabel vs cvxpy + Clarabel.

Both solve the same margin problems (verify/contact_wrench.py) on the same configurations: the
phase ends of random rolls of random convex parts (with the contacts valid inside each phase),
without loads and with gravity + adhesion.  Prints ms per feasibility solve, ms per
configuration (a whole bisection, program construction included) and the largest relative
difference of the two bounds.

    /work/venv/bin/python tools/bench/friction_solvers.py [--parts 10] [--rolls 3] [--seed 0]
"""
import argparse
import math
import time

import numpy as np

from squeezeroll.models.drake.scene import build_scene, pose_scene
from squeezeroll.models.hull import convex_hull
from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.part import make_part
from squeezeroll.verify.contact_wrench import FrictionOptions, FrictionProgram, find_contacts
from squeezeroll.verify.roll_friction import roll_pieces


def configurations(rng, parts, rolls):
    """Yield (scene, context, contacts) at the phase ends of random rolls."""
    for _ in range(parts):
        part = make_part(convex_hull(rng.uniform(-1, 1, size=(rng.integers(3, 9), 2))).vertices, units="um")
        mech = Mechanics(part.hull)
        scene = build_scene(part=part, time_step=0.0)
        context = scene.create_context()
        for _ in range(rolls):
            theta0, x = rng.uniform(0, 2 * math.pi), rng.uniform(-0.5, 0.5) * mech.X_rev
            for piece in roll_pieces(mech, theta0, x):
                for theta, sign in ((piece.theta_a, +1), (piece.theta_b, -1)):
                    pose_scene(scene, context, theta)
                    yield scene, context, find_contacts(scene, context, dtheta_sign=sign)


def run(label, configs, options):
    rows = {}
    for solver in ("drake", "cvxpy"):
        opts = FrictionOptions(**{**options, "solver": solver})
        mus, solves, solve_s, total_s = [], 0, 0.0, 0.0
        for scene, context, contacts in configs:
            t0 = time.perf_counter()
            program = FrictionProgram(scene, context, contacts, opts)
            bound = program.bound()
            total_s += time.perf_counter() - t0
            mus.append(bound.mu)
            solves += program.n_solves
            solve_s += program.solve_time_s
        rows[solver] = (np.array(mus), solves, solve_s, total_s)
    n = len(configs)
    print(f"\n{label}: {n} configurations")
    print(f"{'solver':<28}{'solves':>8}{'ms/solve':>10}{'ms/config':>11}")
    for solver, name in (("drake", "Drake MathProg + Clarabel"), ("cvxpy", "cvxpy (Parameter) + Clarabel")):
        mus, solves, solve_s, total_s = rows[solver]
        print(f"{name:<28}{solves:>8}{1e3 * solve_s / solves:>10.3f}{1e3 * total_s / n:>11.2f}")
    a, b = rows["drake"][0], rows["cvxpy"][0]
    finite = np.isfinite(a) & np.isfinite(b) & (a > 0)
    diff = np.max(np.abs(a[finite] - b[finite]) / a[finite]) if finite.any() else 0.0
    print(f"largest relative difference of the bounds: {diff:.2e}; same infinite ones: "
          f"{bool(np.array_equal(np.isinf(a), np.isinf(b)))}")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--parts", type=int, default=10)
    ap.add_argument("--rolls", type=int, default=3)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args(argv)
    configs = list(configurations(np.random.default_rng(args.seed), args.parts, args.rolls))
    run("two contact forces only", configs, {})
    # Gravity in the jaw plane of about 0.3 x the preload, plus adhesion 0.2 x the preload per jaw.
    scene = configs[0][0]
    preload_N = FrictionOptions().preload_N
    g = 0.3 * float(scene.scale.force_from_N(preload_N)) / (scene.inertia.mass_kg * scene.scale.scene_per_part)
    run("gravity (-x, y) and adhesion", [c for c in configs if c[0] is scene],
        {"gravity": (-0.6 * g, 0.8 * g), "adhesion_N": 0.2 * preload_N})


if __name__ == "__main__":
    main()
