"""Benchmark: does the need at speed hold on random parts it was not fitted to?

Plans: part k (k = 0, 1, ...) is ``random_polygon(n, SEED, k)`` with n = 3 + k mod 10, scaled to
40 um across (its two farthest vertices), planned by default (``plan``) for start ``any`` when
(k div 10) is even and ``edges`` when odd.  SEED was drawn once (Python's ``secrets``) and is
written here.  A plan the simulation cannot decide (trajectories/agreement.resolution_notes) is
made again with ``--margin`` and ``--min-well-depth`` as in agreement_plans; a plan without a
roll, or needing more than AGREEMENT_MAX_NEED, is recorded as skipped.

For each plan, its default trajectory, its need at speed ``mu`` (``certify --trajectory``) and:

- every start of its convention (``simulate --starts all``) at HOLD x mu: how many end in the
  planned state without slip (no burst, no creep, no step whose contact force reaches the
  friction cone: trajectories/simulation.py), and why the others fail; a failure after a
  squeeze that threw the part off both jaws (StartResult.flew) is told apart from one without;
  the friction each roll used there (the largest over its starts: the simulated need, since
  nothing slides);
- tightness at TIGHT x mu: for each roll whose need binds (its need at speed is the plan's),
  one start per distinct orientation the plan puts before that roll, the one that used the
  most friction in that roll at HOLD x first, until one slips in that roll (its burst or
  total over the limit, a slide, or a lost grip in it).

Rows are kept in reports/sim_unseen.json, rewritten atomically after each plan, so a stopped
run resumes where it stopped (``--plans`` may grow between runs).  ``--write`` puts the table in
reports/benchmarks.md.  Plans run in parallel, one task each (models/workers.run_tasks).

    python tools/bench/sim_unseen.py --plans 200 --workers 2 [--write]
    python tools/bench/sim_unseen.py --plans 200 --report-only --write   # the table of the rows so far
"""
import argparse
import json
import math
import platform
import time
from datetime import datetime, timezone
from pathlib import Path

import numpy as np

from report_sections import replace_section  # noqa: E402 (tools/bench/report_sections.py, beside this script)

ROOT = Path(__file__).resolve().parents[2]
RESULTS = ROOT / "reports" / "sim_unseen.json"
REPORT = ROOT / "reports" / "benchmarks.md"
#: Drawn once with secrets.randbelow(10**6) for this benchmark; not used by any fit.
SEED = 296541
ACROSS_UM = 40.0
#: The models the rows were simulated with: rows of another model are not mixed in.
MODEL = "landing impulse within one time step; squeezes pushed; rolls stop at binding landings; slides judged by the contact force in rolls"
HOLD = 1.03
TIGHT = 0.97
#: A roll's need binds when it is within this relative distance of the plan's need at speed.
BINDS_REL = 1e-9


def plan_spec(k):
    """(n, index, start) of plan k."""
    return 3 + k % 10, k, "any" if (k // 10) % 2 == 0 else "edges"


def _make_plan(n, k, start):
    from squeezeroll.models.mechanics import Mechanics
    from squeezeroll.models.part import make_part
    from squeezeroll.models.random_part import scaled_random_polygon
    from squeezeroll.trajectories.agreement import resolvable_plan
    part = make_part(scaled_random_polygon(n, SEED, k, ACROSS_UM), units="um", name=f"{n}-gon #{k}")
    mech = Mechanics(part.hull)
    plan, note = resolvable_plan(part, mech, start)
    return part, mech, plan, note


def _slips_in(res, op, traj):
    """Whether StartResult ``res`` slipped in plan operation ``op`` (0-based): its burst or total
    over the limits, a slide, or a lost grip in one of its phases."""
    if max(res.op_burst[op]) > res.slip_limit or max(res.op_slip[op]) > res.op_slip_limit or max(res.op_slides[op]):
        return True
    return any(traj.phases[i].op == op for i, _ in res.grip_lost)


def plan_task(k):
    """The row of plan k (plain data)."""
    from squeezeroll.trajectories.agreement import AGREEMENT_MAX_NEED
    from squeezeroll.trajectories.config import TrajectoryConfig
    from squeezeroll.trajectories.dynamic_need import dynamic_need
    from squeezeroll.planner.replay import orientations_before
    from squeezeroll.trajectories.jaw_trajectory import build_trajectory
    from squeezeroll.trajectories.run_plan import choose_starts
    from squeezeroll.trajectories.sim_config import SimulationConfig
    from squeezeroll.trajectories.simulation import simulate_starts
    t0 = time.perf_counter()
    n, index, start = plan_spec(k)
    part, mech, plan, note = _make_plan(n, index, start)
    row = {"k": k, "n": n, "index": index, "start": start, "note": note}
    if plan is None:
        return {**row, "skipped": note, "wall_s": time.perf_counter() - t0}
    traj = build_trajectory(plan, mech, TrajectoryConfig())
    need = dynamic_need(traj)
    row.update(plan=plan.paper_notation(), mu_static=need.mu_static, mu=need.mu_dynamic)
    if need.mu_static <= 0 or need.mu_static > AGREEMENT_MAX_NEED:
        return {**row, "skipped": "no roll" if need.mu_static <= 0 else f"need above {AGREEMENT_MAX_NEED:g}",
                "wall_s": time.perf_counter() - t0}
    thetas = choose_starts(plan, mech, "all")
    hold = simulate_starts(traj, SimulationConfig(mu=HOLD * need.mu_dynamic), thetas, workers=1)
    row["starts"] = len(thetas)
    row["hold_ok"] = sum(r.ok for r in hold.results)
    row["hold_failures"] = [{"start": i, "theta0_deg": math.degrees(r.theta0), "failure": r.failure,
                             "thrown": [ph for ph, _ in r.flew]}
                            for i, r in enumerate(hold.results) if not r.ok]
    row["thrown_starts"] = sum(bool(r.flew) for r in hold.results)
    # Tightness: each binding roll from the orientation whose start used the most friction in it first.
    before, _ = orientations_before(mech, traj.operations, thetas)
    tight = SimulationConfig(mu=TIGHT * need.mu_dynamic)
    rolls = []
    for roll in need.rolls:
        if roll.mu_simulated < (1.0 - BINDS_REL) * need.mu_dynamic:
            continue
        op = roll.operation - 1
        used = np.array([max(r.op_friction[op]) for r in hold.results])
        tried, slipped_from, seen = 0, None, set()
        for i in np.argsort(-used, kind="stable"):
            key = round(float(before[i, op]), 12)
            if key in seen:
                continue
            seen.add(key)
            res = simulate_starts(traj, tight, thetas[i:i + 1], workers=1).results[0]
            tried += 1
            if _slips_in(res, op, traj):
                slipped_from = {"start": int(i), "theta0_deg": math.degrees(thetas[i]), "failure": res.failure}
                break
        rolls.append({"operation": roll.operation, "mu": roll.mu_simulated, "mu_static": roll.mu_static,
                      "used_at_hold": float(used.max()), "tried": tried, "slips": slipped_from})
    row["binding_rolls"] = rolls
    row["wall_s"] = time.perf_counter() - t0
    return row


def load():
    if RESULTS.exists():
        return json.loads(RESULTS.read_text())
    return {"seed": SEED, "model": MODEL, "hold": HOLD, "tight": TIGHT, "rows": {}, "runs": []}


def save(data):
    from squeezeroll.models.files import write_atomic
    write_atomic(RESULTS, json.dumps(data, indent=1) + "\n")


def summary(data, plans):
    rows = [data["rows"][str(k)] for k in range(plans) if str(k) in data["rows"]]
    sim = [r for r in rows if "skipped" not in r and "error" not in r]
    out = {"plans": len(rows), "simulated": len(sim), "skipped": len(rows) - len(sim) - sum("error" in r for r in rows),
           "errors": sum("error" in r for r in rows),
           "starts": sum(r["starts"] for r in sim), "hold_ok": sum(r["hold_ok"] for r in sim),
           "plans_failing": sum(r["hold_ok"] < r["starts"] for r in sim),
           "failures_after_throw": sum(bool(f["thrown"]) for r in sim for f in r["hold_failures"]),
           "thrown_starts": sum(r["thrown_starts"] for r in sim),
           "binding": sum(len(r["binding_rolls"]) for r in sim),
           "binding_slip": sum(b["slips"] is not None for r in sim for b in r["binding_rolls"]),
           "used_ratio": [b["used_at_hold"] / b["mu"] for r in sim for b in r["binding_rolls"]],
           "cpu_s": sum(r["wall_s"] for r in rows)}
    return out, rows


def table(data, plans):
    s, rows = summary(data, plans)
    lines = [f"| plan | n | start | plan | need at speed (quasi-static) | ok / starts at {HOLD} x | thrown | failures | "
             f"binding rolls: friction used at {HOLD} x / need at speed; slips at {TIGHT} x |",
             "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        if "error" in r:
            lines.append(f"| {r['k']} | {r['n']} | {r['start']} | | | | | error: {r['error']} | |")
            continue
        if "skipped" in r:
            lines.append(f"| {r['k']} | {r['n']} | {r['start']} | `{r.get('plan', '')}` | | skipped: {r['skipped']} | | | |")
            continue
        fails = "; ".join(sorted({f["failure"] + (" (after a throw)" if f["thrown"] else "") for f in r["hold_failures"]}))
        bind = ", ".join(f"op {b['operation']}: {b['used_at_hold'] / b['mu']:.3f}; "
                         + ("slips" if b["slips"] else f"holds ({b['tried']} tried)") for b in r["binding_rolls"])
        lines.append(f"| {r['k']} | {r['n']} | {r['start']} | `{r['plan']}` | {r['mu']:.4f} ({r['mu_static']:.4f}) | "
                     f"{r['hold_ok']} / {r['starts']} | {r['thrown_starts']} | {fails} | {bind} |")
    return s, lines


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--plans", type=int, default=200)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--write", action="store_true", help=f"write the table into {REPORT}")
    ap.add_argument("--report-only", action="store_true", help="run nothing: the table of the rows kept so far")
    args = ap.parse_args(argv)
    from squeezeroll.models.workers import run_tasks
    data = load()
    if data.get("seed") != SEED:
        raise SystemExit(f"{RESULTS}: rows of seed {data.get('seed')}, not {SEED}; move it away to start afresh.")
    if data.get("model") != MODEL:
        raise SystemExit(f"{RESULTS}: rows of another model ({data.get('model')!r}); move it away to start afresh.")
    todo = [] if args.report_only else [k for k in range(args.plans) if str(k) not in data["rows"]]
    print(f"machine: {platform.machine()}, Python {platform.python_version()}; seed {SEED}; {len(todo)} of "
          f"{args.plans} plans to run on {args.workers} workers", flush=True)
    run = {"started": datetime.now(timezone.utc).isoformat(timespec="seconds"), "workers": args.workers,
           "plans_done": 0, "wall_s": 0.0}
    if todo:
        data["runs"].append(run)
    t0 = time.perf_counter()
    for i, row, error in run_tasks(plan_task, todo, workers=args.workers,
                                   preload=("squeezeroll.trajectories.simulation",)):
        k = todo[i]
        if error is not None:
            n, index, start = plan_spec(k)
            row = {"k": k, "n": n, "index": index, "start": start, "error": f"{error.__class__.__name__}: {error}",
                   "wall_s": 0.0}
        data["rows"][str(k)] = row
        run["plans_done"] += 1
        run["wall_s"] = time.perf_counter() - t0
        save(data)
        what = row.get("skipped") or row.get("error") or (
            f"{row['hold_ok']}/{row['starts']} ok, thrown {row['thrown_starts']}, binding "
            + ", ".join("slips" if b["slips"] else f"holds({b['tried']})" for b in row["binding_rolls"]))
        print(f"[{run['wall_s']:7.0f} s] plan {k:3d} ({row['n']}-gon, {row['start']}): {what}", flush=True)
    s, lines = table(data, args.plans)
    total = (f"{s['plans']} plans ({s['simulated']} simulated, {s['skipped']} skipped, {s['errors']} errors): "
             f"{s['hold_ok']} of {s['starts']} starts hold at {HOLD} x the need at speed ({s['plans_failing']} plans with "
             f"a failing start, {s['failures_after_throw']} failures after a squeeze threw the part; "
             f"{s['thrown_starts']} starts thrown in all); {s['binding_slip']} of {s['binding']} binding rolls slip "
             f"at {TIGHT} x; the friction a binding roll used at {HOLD} x is "
             + (f"{min(s['used_ratio']):.3f} to {max(s['used_ratio']):.3f} x its need at speed" if s['used_ratio'] else "-")
             + f"; simulation time summed over plans {s['cpu_s']:.0f} s")
    print("total: " + total)
    if args.write:
        walls = ", ".join(f"{r['plans_done']} plans in {r['wall_s']:.0f} s on {r['workers']} workers ({r['started']})"
                          for r in data["runs"] if r["plans_done"])
        body = ["", f"`python tools/bench/sim_unseen.py --plans {args.plans} --write` (the table of plans 0..{args.plans - 1}) "
                f"on {platform.machine()} Python {platform.python_version()} (2 cores, shared with other jobs: "
                f"noisy).  Runs: {walls}.  Seed {SEED}, drawn once; rows in `reports/sim_unseen.json`.", "",
                total, "", *lines]
        replace_section(REPORT, "## Need at speed on unseen parts (issue 24)", "\n".join(body))
        print(f"wrote {REPORT}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
