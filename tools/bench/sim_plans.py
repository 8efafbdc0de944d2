"""Benchmark: do simulated plans end where the certificate says?  Random parts by the paper's
generator (n = 3..12), each part's shortest plan, simulated in Drake from every start of its
convention at ``--factor`` x the friction its trajectory is certified for (default 1.1; the
need at speed of ``certify --trajectory``, or with ``--static`` the quasi-static need).

Prints one row per part (need, starts, how many end in the planned state without slip, and the
reason of each failure) and the totals; ``--sim`` and ``--traj`` override SimulationConfig and
TrajectoryConfig fields (``name=value``) to measure a cause's share.

``--write`` puts the table in reports/simulation_agreement.md, section "Plans".

    python tools/bench/sim_plans.py [--parts 40] [--factor 1.1] [--start edges] [--sim inertia_ratio=1e-3] [--write]
"""
import argparse
import platform
import time
from datetime import date
from pathlib import Path

from squeezeroll.trajectories.agreement import agreement_plans
from squeezeroll.trajectories.config import TrajectoryConfig
from squeezeroll.trajectories.dynamic_need import dynamic_need
from squeezeroll.trajectories.jaw_trajectory import build_trajectory
from squeezeroll.trajectories.run_plan import simulate_plan
from squeezeroll.trajectories.sim_config import SimulationConfig

from report_sections import replace_section  # noqa: E402 (tools/bench/report_sections.py, beside this script)

REPORT = Path(__file__).resolve().parents[2] / "reports" / "simulation_agreement.md"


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
    ap.add_argument("--write", action="store_true", help=f"write the table into {REPORT}")
    args = ap.parse_args(argv)
    sim = SimulationConfig(**_fields(args.sim))
    traj = TrajectoryConfig(**_fields(args.traj))
    print(f"machine: {platform.machine()}, Python {platform.python_version()}; sim {args.sim or 'default'}, "
          f"traj {args.traj or 'default'}, mu = {args.factor:g} x need, start {args.start}")
    t0 = time.perf_counter()
    total = ok = 0
    failed_parts = 0
    rows = ["| part | need at speed (quasi-static) | plan | ok / starts | wall s | note | failures |",
            "|---|---|---|---|---|---|---|"]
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
        print(f"{part.name:10s} need {need:6.3f} (static {dyn.mu_static:6.3f})  {plan.paper_notation():28s} "
              f"{n_ok:3d}/{len(rs):3d} ok  {res.report.wall_time_s:5.1f} s {note} {'; '.join(why)}", flush=True)
        rows.append(f"| {part.name} | {need:.4f} ({dyn.mu_static:.4f}) | `{plan.paper_notation()}` | {n_ok} / {len(rs)} | "
                    f"{res.report.wall_time_s:.1f} | {note} | {'; '.join(why)} |")
    total_line = (f"{ok} of {total} starts ({100 * ok / max(total, 1):.1f} %) end in the planned state without slip; "
                  f"{failed_parts} parts with a failure; {time.perf_counter() - t0:.0f} s wall")
    print("total: " + total_line)
    if args.write:
        what = "the quasi-static need" if args.static else "the need at speed (`certify --trajectory`)"
        body = ["", f"Measured {date.today().isoformat()} on {platform.machine()} (2 cores shared) by "
                f"`python tools/bench/sim_plans.py --parts {args.parts} --write"
                + (f" --factor {args.factor:g}" if args.factor != 1.1 else "") + (" --static" if args.static else "")
                + (f" --sim {' '.join(args.sim)}" if args.sim else "") + (f" --traj {' '.join(args.traj)}" if args.traj else "")
                + "`.", "",
                f"Every start of each part's shortest start-`{args.start}` plan, simulated at {args.factor:g} x {what}. "
                "The parts are `agreement_plans` (the paper's generator, seed 2002, n = 3..12 in turn); "
                "\"replanned: resolution\" marks plans made again with `--margin` and `--min-well-depth` because the first "
                "relied on what the simulation cannot resolve (`resolution_notes`).", "", *rows, "", total_line]
        replace_section(REPORT, f"## Plans: {args.parts} random parts, every start", "\n".join(body))
        print(f"wrote {REPORT}")
    return 0 if ok == total else 1


if __name__ == "__main__":
    raise SystemExit(main())
