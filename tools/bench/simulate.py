"""Benchmark: simulate the shortest plan of a random 12-gon from all its 2n edge starts in Drake.

The part is ``models/random_part.random_polygon(12, seed, index)`` (in um), its plan the
shortest for start ``edges``; every edge orientation is simulated on its own one-gripper
diagram, spread over worker processes (default: every core the process may use).  Prints the
wall time (target <= 60 s on the 2-core machine), the real-time factor (simulated seconds per
wall second, over all starts), the per-start cost and the verdicts; ``--gang N`` also times a
gang of N grippers (the trapezoid's start-any plan) in one diagram.

    python tools/bench/simulate.py [--seed 0] [--index 0] [--workers 2] [--gang 16] [--baseline-damping 0.075]
"""
import argparse
import os
import time

import numpy as np

from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.part import make_part
from squeezeroll.models.formats.part_files import bundled_part
from squeezeroll.models.random_part import random_polygon
from squeezeroll.planner.plan import make_plan
from squeezeroll.trajectories.run_plan import simulate_plan

TARGET_S = 60.0


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--index", type=int, default=0)
    ap.add_argument("--workers", type=int)
    ap.add_argument("--gang", type=int, default=0, help="also time a gang of this many grippers")
    ap.add_argument("--baseline-damping", type=float, metavar="F",
                    help="also simulate the plan with the compliant damping F (e.g. the old 0.075), side by side")
    ap.add_argument("--rounds", type=int, default=3, help="interleaved rounds of --baseline-damping (default 3)")
    ap.add_argument("--compare-profiles", action="store_true",
                    help="also simulate the plan with minimum-jerk profiles (same limits)")
    args = ap.parse_args(argv)

    t0 = time.perf_counter()
    part = make_part(random_polygon(12, args.seed, args.index), units="um", name=f"12-gon {args.seed}/{args.index}")
    mech = Mechanics(part.hull)
    plan = make_plan(part, start="edges", mech=mech)
    t_plan = time.perf_counter() - t0
    sim = simulate_plan(plan, mech, starts="all", workers=args.workers)
    t_total = time.perf_counter() - t0
    rep = sim.report
    per_start = [r.wall_time_s for r in rep.results]
    print(f"part {part.name}: {part.n} vertices, {len(mech.edge_theta)} edge orientations, {mech.num_states} states; "
          f"plan {plan.paper_notation()} (length {plan.length})")
    print(f"trajectory {sim.trajectory.duration:.2f} s, dt {rep.setup.time_step * 1e3:g} ms "
          f"({sim.trajectory.duration / rep.setup.time_step:.0f} steps per start), mu {sim.mu:.3g}")
    print(f"cpus available: {len(os.sched_getaffinity(0))}, workers: {rep.workers}")
    print(f"wall: {rep.wall_time_s:.2f} s simulating {len(rep.results)} starts ({t_total:.2f} s with planning "
          f"{t_plan:.2f} s and start-up); target <= {TARGET_S:.0f} s: {'met' if t_total <= TARGET_S else 'MISSED'}")
    print(f"real-time factor: {rep.real_time_factor:.1f} over all starts ({rep.sim_time_s:.0f} s simulated); "
          f"per start {min(per_start):.2f}-{max(per_start):.2f} s wall, "
          f"{sim.trajectory.duration / (sum(per_start) / len(per_start)):.1f} x real time in one process")
    print(f"verdicts: {sum(r.ok for r in rep.results)} of {len(rep.results)} starts end in the planned state "
          f"without slipping")
    if args.baseline_damping is not None:
        # Interleaved rounds of the baseline and the default, so that the shared machine's drift hits both.
        from squeezeroll.trajectories.config import TrajectoryConfig
        base_cfg = TrajectoryConfig(damping_fraction=args.baseline_damping)
        walls = {"baseline": [], "default": []}
        rtfs = {"baseline": [], "default": []}
        for _ in range(args.rounds):
            for name, cfg in (("baseline", base_cfg), ("default", TrajectoryConfig())):
                s = simulate_plan(plan, mech, starts="all", workers=args.workers, trajectory_config=cfg)
                walls[name].append(s.report.wall_time_s)
                rtfs[name].append(s.report.real_time_factor)
        med = {k: float(np.median(v)) for k, v in walls.items()}
        med_rtf = {k: float(np.median(v)) for k, v in rtfs.items()}
        print(f"damping {args.baseline_damping:g} (baseline) against the default, {args.rounds} interleaved rounds: "
              f"median wall {med['baseline']:.2f} / {med['default']:.2f} s, median real-time factor "
              f"{med_rtf['baseline']:.1f} / {med_rtf['default']:.1f}; default / baseline: wall "
              f"{med['default'] / med['baseline']:.3f}, real-time factor {med_rtf['default'] / med_rtf['baseline']:.3f}")
    if args.compare_profiles:
        from squeezeroll.models.part import part_diagonal
        from squeezeroll.trajectories.config import TrajectoryConfig, TrajectoryLimits
        diag = part_diagonal(part)
        for kind, s in (("scurve", sim), ("minjerk", None)):
            if s is None:
                s = simulate_plan(plan, mech, starts="all", workers=args.workers,
                                  trajectory_config=TrajectoryConfig(limits=TrajectoryLimits(profile=kind)))
            roll = [ph for ph in s.trajectory.phases if ph.kind == "roll"]
            peaks = s.trajectory.limit_check()["axes"]["upper"]
            burst = max(max(max(p) for p in r.op_burst) for r in s.report.results) / diag
            err = max(abs(r.angle_error_deg) for r in s.report.results)
            print(f"{kind:>8}: trajectory {s.trajectory.duration:.2f} s (rolls {sum(p.duration for p in roll):.2f} s), "
                  f"upper-jaw peaks a {peaks['peak_a'] / diag:.2f} diag/s^2 j {peaks['peak_j'] / diag:.1f} diag/s^3; "
                  f"{sum(r.ok for r in s.report.results)}/{len(s.report.results)} ok, largest slip burst "
                  f"{burst:.1e} diag, largest final error {err:.3f} deg, {s.report.wall_time_s:.1f} s wall")
    if args.gang:
        trapezoid = bundled_part("trapezoid")
        tmech = Mechanics(trapezoid.hull)
        tplan = make_plan(trapezoid, start="any", mech=tmech)
        g = simulate_plan(tplan, tmech, gang=args.gang)
        finals = sorted({r.final_state for r in g.report.results})
        print(f"gang of {args.gang} (trapezoid, {tplan.paper_notation()}): {g.report.wall_time_s:.2f} s wall for "
              f"{g.trajectory.duration:.2f} s simulated (real-time factor {g.report.real_time_factor:.2f}); "
              f"final states {finals} (plan: {tplan.final_states}); "
              f"{sum(r.ok for r in g.report.results)} of {args.gang} ok")
    return 0 if t_total <= TARGET_S else 1


if __name__ == "__main__":
    raise SystemExit(main())
