"""Benchmark: do simulated plans end where the certificate says?  Random parts by the paper's
generator (n = 3..12), each part's shortest plan, simulated in Drake from every start of its
convention at ``--factor`` x the plan's friction need (default 1.1).

Prints one row per part (need, starts, how many end in the planned state without slip, and the
reason of each failure) and the totals; ``--sim`` and ``--traj`` override SimulationConfig and
TrajectoryConfig fields (``name=value``) to measure a cause's share.

    python tools/bench/sim_plans.py [--parts 40] [--factor 1.1] [--start edges] [--sim inertia_ratio=1e-3]
"""
import argparse
import platform
import time

import numpy as np

from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.part import make_part, part_diagonal
from squeezeroll.models.wells import shallowest_well
from squeezeroll.models.random_part import random_polygon
from squeezeroll.planner.plan import make_plan
from squeezeroll.trajectories.config import TrajectoryConfig
from squeezeroll.trajectories.run_plan import plan_friction_need, simulate_plan, choose_starts
from squeezeroll.trajectories.sim_config import SimulationConfig

SEED = 2002
MAX_NEED = 2.0
#: Wells shallower than this fraction of the diagonal are below the contact model's resolution.
WELL_RESOLUTION = 1e-3


def bench_plans(count, *, start="edges", seed=SEED, max_need=MAX_NEED, well_resolution=WELL_RESOLUTION):
    """``count`` (part, mech, plan, need, note): random n-gons, n = 3..12 in turn, index 0, 1, ...
    of ``seed``, keeping those whose plan needs friction in (0, max_need].  A plan that relies on a
    well shallower than ``well_resolution`` x diag (what the contact model resolves) is made again
    with that min_well_depth; a part without such a plan is left out (counted in ``skipped``)."""
    out, index = [], {n: 0 for n in range(3, 13)}
    while len(out) < count:
        for n in range(3, 13):
            if len(out) == count:
                break
            while True:
                i = index[n]
                index[n] += 1
                part = make_part(random_polygon(n, seed, i), units="um", name=f"{n}-gon #{i}")
                mech = Mechanics(part.hull)
                plan = make_plan(part, start=start, mech=mech)
                floor = well_resolution * part_diagonal(part)
                note = ""
                if shallowest_well(mech, plan.sets)[1] < floor:
                    try:
                        plan = make_plan(part, start=start, mech=mech, min_well_depth=floor)
                    except SqueezeRollError:
                        continue
                    if not plan.reaches_one_class:
                        continue
                    note = "(replanned: wells)"
                need = plan_friction_need(plan, mech, choose_starts(plan, mech, "all"))
                if 0.0 < need <= max_need:
                    out.append((part, mech, plan, need, note))
                    break
    return out


def _fields(pairs):
    return {k: float(v) for k, v in (p.split("=", 1) for p in pairs)}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--parts", type=int, default=40)
    ap.add_argument("--factor", type=float, default=1.1, help="friction = this x the plan's need")
    ap.add_argument("--start", default="edges", choices=("edges", "any"))
    ap.add_argument("--sim", nargs="*", default=[], help="SimulationConfig overrides name=value")
    ap.add_argument("--traj", nargs="*", default=[], help="TrajectoryConfig overrides name=value")
    ap.add_argument("--workers", type=int)
    args = ap.parse_args(argv)
    sim = SimulationConfig(**_fields(args.sim))
    traj = TrajectoryConfig(**_fields(args.traj))
    print(f"machine: {platform.machine()}, Python {platform.python_version()}; sim {args.sim or 'default'}, "
          f"traj {args.traj or 'default'}, mu = {args.factor:g} x need, start {args.start}")
    t0 = time.perf_counter()
    total = ok = 0
    failed_parts = 0
    for part, mech, plan, need, note in bench_plans(args.parts, start=args.start):
        res = simulate_plan(plan, mech, mu=args.factor * need, trajectory_config=traj, sim_config=sim,
                            workers=args.workers)
        rs = res.report.results
        n_ok = sum(r.ok for r in rs)
        total += len(rs)
        ok += n_ok
        failed_parts += n_ok < len(rs)
        why = sorted({r.failure for r in rs if not r.ok})
        print(f"{part.name:10s} need {need:6.3f}  {plan.paper_notation():28s} {n_ok:3d}/{len(rs):3d} ok  "
              f"{res.report.wall_time_s:5.1f} s {note} {'; '.join(why)}", flush=True)
    print(f"total: {ok}/{total} starts ok ({100 * ok / max(total, 1):.1f} %), {failed_parts} parts with a failure, "
          f"{time.perf_counter() - t0:.0f} s wall")
    return 0 if ok == total else 1


if __name__ == "__main__":
    raise SystemExit(main())
