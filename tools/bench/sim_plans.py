"""Benchmark: do simulated plans end where the certificate says?  Random parts by the paper's
generator (n = 3..12), each part's shortest plan, simulated in Drake from every start of its
convention at ``--factor`` x the friction its trajectory is certified for (default 1.1; the
need at speed of ``certify --trajectory``, or with ``--static`` the quasi-static need).

Prints one row per part (need, starts, how many end in the planned state without slip, and the
reason of each failure) and the totals; ``--sim`` and ``--traj`` override SimulationConfig and
TrajectoryConfig fields (``name=value``) to measure a cause's share.

    python tools/bench/sim_plans.py [--parts 40] [--factor 1.1] [--start edges] [--sim inertia_ratio=1e-3]
"""
import argparse
import platform
import time

from squeezeroll.trajectories.agreement import agreement_plans
from squeezeroll.trajectories.config import TrajectoryConfig
from squeezeroll.trajectories.dynamic_need import dynamic_need
from squeezeroll.trajectories.jaw_trajectory import build_trajectory
from squeezeroll.trajectories.run_plan import simulate_plan
from squeezeroll.trajectories.sim_config import SimulationConfig


def _fields(pairs):
    return {k: float(v) for k, v in (p.split("=", 1) for p in pairs)}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--parts", type=int, default=40)
    ap.add_argument("--factor", type=float, default=1.1, help="friction = this x the trajectory's certified need")
    ap.add_argument("--static", action="store_true", help="... x the quasi-static need instead (no edge landings)")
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
    for part, mech, plan, note in agreement_plans(args.parts, start=args.start):
        dyn = dynamic_need(build_trajectory(plan, mech, traj), sim)
        need = dyn.mu_static if args.static else dyn.mu_dynamic
        res = simulate_plan(plan, mech, mu=args.factor * need, trajectory_config=traj, sim_config=sim,
                            workers=args.workers)
        rs = res.report.results
        n_ok = sum(r.ok for r in rs)
        total += len(rs)
        ok += n_ok
        failed_parts += n_ok < len(rs)
        why = sorted({r.failure for r in rs if not r.ok})
        print(f"{part.name:10s} need {need:6.3f} (static {dyn.mu_static:6.3f})  {plan.paper_notation():28s} {n_ok:3d}/{len(rs):3d} ok  "
              f"{res.report.wall_time_s:5.1f} s {note} {'; '.join(why)}", flush=True)
    print(f"total: {ok}/{total} starts ok ({100 * ok / max(total, 1):.1f} %), {failed_parts} parts with a failure, "
          f"{time.perf_counter() - t0:.0f} s wall")
    return 0 if ok == total else 1


if __name__ == "__main__":
    raise SystemExit(main())
