"""Benchmark: the least friction at which a simulated roll does not slip, against the quasi-static
bound of verify/roll_friction.py and the need at speed of verify/landing.py.

1. ``--parts N`` (default 40) random parts by the paper's generator (n = 3..12,
   trajectories/agreement.agreement_plans), every roll of each one's shortest start-``any``
   plan from every state it starts from (agreement.plan_rolls).  Agreement: the roll slips at
   0.95 x the bound and holds at 1.03 x the need at speed, so that its simulated threshold is
   never more than 5 % below the bound and at most 3 % above the need at speed; a bisection in
   between (agreement.simulated_threshold, 4 steps) gives the threshold to about 0.5 %.
2. The speed study: three rolls on each of five bundled parts at ``--speeds`` (diagonals / s),
   the simulated threshold beside the bound and the landing model.
3. ``--hydroelastic``: the five parts' rolls with compliant hydroelastic contact.

Rows are kept in ``--resume FILE`` (JSON lines, each with its share of its part's wall time) as
they finish, so an interrupted run goes on where it stopped and the tables report the wall
time the rows took.  ``--write`` writes reports/simulation_agreement.md (its sections "Plans" and "Causes", written
by tools/bench/sim_plans.py and sim_causes.py, are kept).

    python tools/bench/sim_agreement.py [--parts 40] [--speeds 1 0.25 0.1] [--hydroelastic] [--write]
"""
import argparse
import json
import platform
import time
from datetime import date
from pathlib import Path

import numpy as np

from squeezeroll.models.part import make_part, part_diagonal

from squeezeroll.models.formats.part_files import bundled_part
from squeezeroll.models.random_part import random_polygon
from squeezeroll.trajectories.agreement import AgreementRow, agreement_plans, agreement_table, plan_rolls, state_rolls
from squeezeroll.trajectories.config import DEFAULT_VMAX_PER_DIAG, TrajectoryConfig, TrajectoryLimits
from squeezeroll.trajectories.sim_config import SimulationConfig

from report_sections import kept_sections  # noqa: E402 (tools/bench/report_sections.py, beside this script)

REPORT = Path(__file__).resolve().parents[2] / "reports" / "simulation_agreement.md"
#: The threshold may lie this far below the bound, and this far above the need at speed.
BELOW, ABOVE = 0.05, 0.03
#: The sections of the report that other benchmarks write (sim_plans.py, sim_causes.py).
OTHERS = ("## Plans", "## Causes")


def bench_parts():
    return [bundled_part("rectangle"), bundled_part("trapezoid"),
            bundled_part("pentagon_fig6"), bundled_part("triangle"),
            make_part(random_polygon(12, 0, 0), units="um", name="12-gon (seed 0, #0)")]


def _key(part, theta0, x, tag):
    return f"{tag}|{part.name}|{theta0:.12g}|{x:.12g}"


def rows_for(rolls, tag, *, config=None, traj_configs=None, resume=None, workers=None, **kw):
    """AgreementRow of every (part, theta0, x) in ``rolls``; ``traj_configs``: {part name:
    TrajectoryConfig}.  Rows already in the ``resume`` file (JSON lines) are read back; new ones
    are appended as each part finishes."""
    done, seconds = {}, {}
    if resume is not None and Path(resume).exists():
        for line in Path(resume).read_text().splitlines():
            d = json.loads(line)
            key = d.pop("key")
            seconds[key] = d.pop("seconds", 0.0)
            done[key] = AgreementRow(**d)
    out = []
    by_part = {}
    for r in rolls:
        by_part.setdefault(r[0].name, []).append(r)
    for name, group in by_part.items():
        todo = [r for r in group if _key(*r, tag) not in done]
        if todo:
            tc = (traj_configs or {}).get(name)
            t0 = time.perf_counter()
            new = agreement_table(todo, config, tc, workers=workers, **kw)
            each = (time.perf_counter() - t0) / len(new)  # the wall time of this part's rows, shared out
            for r, row in zip(todo, new):
                done[_key(*r, tag)] = row
                seconds[_key(*r, tag)] = each
                if resume is not None:
                    with open(resume, "a") as f:
                        f.write(json.dumps({"key": _key(*r, tag), "seconds": each, **_fields(row)}) + "\n")
        out += [done[_key(*r, tag)] for r in group]
    return out, sum(seconds[_key(*r, tag)] for r in rolls)


def _fields(row):
    return {k: getattr(row, k) for k in AgreementRow.__dataclass_fields__}


def bracketed(r):
    return r.slips_below and r.holds_above


#: Allowed on the bracket's ends: the bound (certified to 5e-7) and the closed-form need at speed differ by that.
END_TOL = 1e-6


def agrees(r):
    return bracketed(r) and r.relative_error >= -BELOW - END_TOL and r.dynamic_error <= ABOVE + END_TOL


def table(rows, *, dynamic=True):
    head = "| part | theta0 [rad] | x | bound | at speed | simulated | vs bound | vs at speed | creep | slip below |"
    lines = [head, "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        sim = f"{r.mu_sim:.4f}" if bracketed(r) else "no bracket"
        e1 = f"{100 * r.relative_error:+.2f} %" if bracketed(r) else "-"
        e2 = f"{100 * r.dynamic_error:+.2f} %" if bracketed(r) else "-"
        lines.append(f"| {r.part} | {r.theta0:.4f} | {r.x:+.4g} | {r.bound:.4f} | {r.dynamic:.4f} | {sim} | {e1} | "
                     f"{e2} | {r.slip_at_hi:.1e} | {r.slip_at_lo:.1e} |")
    return lines


def summary(rows):
    ok = [r for r in rows if bracketed(r)]
    e1 = np.array([r.relative_error for r in ok]) if ok else np.zeros(1)
    e2 = np.array([r.dynamic_error for r in ok]) if ok else np.zeros(1)
    good = sum(agrees(r) for r in rows)
    needs = np.array([r.bound for r in rows])
    landing = [r for r in rows if r.dynamic > r.bound * (1 + 1e-6)]
    text = (f"{good} of {len(rows)} rolls agree (simulated threshold >= {1 - BELOW:g} x the bound and <= "
            f"{1 + ABOVE:g} x the need at speed); {len(rows) - len(ok)} not bracketed.  Bounds from "
            f"{needs.min():.3g} to {needs.max():.3g}.  Simulated / bound - 1: min {100 * e1.min():+.2f} %, median "
            f"{100 * np.median(e1):+.2f} %, max {100 * e1.max():+.2f} %; simulated / need at speed - 1: max "
            f"{100 * e2.max():+.2f} %.  {len(landing)} rolls land an edge on the upper jaw and need more at speed "
            f"(by up to {100 * max((r.dynamic / r.bound - 1 for r in landing), default=0):.1f} %).  Creep at the "
            f"upper end of the rolls that hold there at most {max(r.slip_at_hi for r in rows if r.holds_above):.1e}, "
            f"slip at the lower end of those that slip there at least "
            f"{min(r.slip_at_lo for r in rows if r.slips_below):.1e} of the diagonal.")
    return text, good == len(rows)


def random_rows(count, *, resume, workers):
    plans = agreement_plans(count, start="any")
    rolls = [r for part, mech, plan, _ in plans for r in plan_rolls(part, mech, plan)]
    rows, wall = rows_for(rolls, "random", resume=resume, workers=workers, lo=1 - BELOW, hi=1 + ABOVE, iterations=4)
    return rows, plans, wall


def speed_rows(speeds, *, resume, workers, model="point"):
    rolls = [r for p in bench_parts() for r in state_rolls(p)]
    out = {}
    for v in speeds:
        tcs = {p.name: TrajectoryConfig(limits=TrajectoryLimits(vmax=v * part_diagonal(p))) for p in bench_parts()}
        out[v] = rows_for(rolls, f"{model}@{v:g}", config=SimulationConfig(contact_model=model), traj_configs=tcs,
                          resume=resume, workers=workers, lo=0.8, hi=1.25, iterations=7)
    return out


def markdown(random, speeds, hydro, *, kept=""):
    rows, plans, wall = random
    cfg = SimulationConfig()
    lines = ["# Simulation against the friction bound", "",
             f"Machine: {platform.machine()}, Python {platform.python_version()}, 2 cores shared with other jobs; "
             f"measured {date.today().isoformat()} by `tools/bench/sim_agreement.py --write`.", "",
             "Settings: SAP, point contact, every setting the default of TrajectoryConfig and SimulationConfig",
             f"(time step 1 ms at the default vmax of {DEFAULT_VMAX_PER_DIAG:g} part diagonals per second, relaxation 3 steps,",
             f"mass scaled to an inertia ratio of {cfg.inertia_ratio:g}, compliant damping "
             f"{100 * TrajectoryConfig().damping_fraction:g} % of the preload at vmax) unless a table says otherwise.",
             "",
             "Each roll: the part is gripped in a state (the upper jaw holding), rolled by x, and settled.  The",
             "simulated threshold is the least mu (static = dynamic) at which the roll does not slip: no slip burst",
             f"above {cfg.slip_threshold:g} of the diagonal while the roll travels {cfg.slip_window:g} of it, no operation's",
             f"total slip above {cfg.op_slip_threshold:g} of it, no lost grip.  The bound is `verify/roll_friction.py` (Drake",
             "contact-wrench program, certified bisection; here the closed form max |cot beta|, no gravity or",
             "adhesion).  The need at speed is `verify/landing.py` with the simulation's masses and its time",
             "step as the landing time (`trajectories/dynamic_need.py`).  Creep: the largest slip",
             "burst at the bracket's upper end (the roll sticks; SAP's regularised friction creeps); slip below: at",
             "its lower end.  Slips are fractions of the part's diagonal.", ""]
    lines += ["## What the simulation resolves", "",
              "- Rolls: point contact touches at the vertices the rigid model pivots on, and a roll ends within a",
              "  few tenths of a degree of the rigid model's orientation (section Causes).  Its friction threshold is",
              "  the quasi-static bound, raised where an edge lands on the upper jaw by the landing's impulse",
              "  (`verify/landing.py`, with the simulation's scaled masses: the real micro-part's is negligible).",
              "- Slip: SAP's regularised friction creeps a sticking contact, by about preload x dt^2 / mass per",
              f"  step.  A burst above {cfg.slip_threshold:g} of the diagonal per {cfg.slip_window:g} of it travelled, or",
              f"  a total above {cfg.op_slip_threshold:g} of it per operation, is slip; the creep at the upper end of",
              "  each bracket below shows how far under that a holding roll stays.  A roll slowed below vmax gets a",
              "  shorter step so that it creeps no further.",
              "- Not resolved: a plan that keeps less jaw-error margin than that creep (a holding roll may still",
              "  cross its threshold), and a well shallower than 1e-3 of the diagonal (each contact sinks 2-3e-4 of",
              "  it under the grip, and the position loop errs by 1e-4).  `simulate` names both",
              "  (`agreement.resolution_notes`); `plan --margin` and `--min-well-depth` make plans it resolves.",
              "- Squeezes: with the upper jaw compliant along x, a vertex landing on it jolts the part; at a compliant",
              "  damping of 7.5 % of the preload at vmax this threw a part past its state (section Causes); 15 %",
              "  (the default) keeps squeezes slow enough.", ""]
    text, _ = summary(rows)
    lines += [f"## {len(rows)} rolls of {len(plans)} random parts ({wall:.0f} s wall)", "",
              "Every roll of each part's shortest start-`any` plan, from every state the plan puts before it;",
              "the parts are `agreement_plans` (paper generator, seed 2002, n = 3..12 in turn, plan needs up to 2;",
              "plans the simulation cannot resolve made again with `plan --min-well-depth` and `--margin`:",
              f"{sum(1 for p in plans if p[3])} of them).  The bracket is [{1 - BELOW:g} x the bound, {1 + ABOVE:g} x the "
              "need at speed]: a roll agrees when it slips at its lower end and holds at its upper end.", "",
              text, ""]
    bad = [r for r in rows if not agrees(r)]
    if bad:
        lines += ["Rolls that do not agree:", ""] + table(bad) + [""]
    speeds_sorted = sorted(speeds, reverse=True)
    main = speeds[DEFAULT_VMAX_PER_DIAG][0]
    lines += ["## Roll speed: the landing model", "",
              "Where an edge lands on the upper (held) jaw, the part's centre of mass and the compliant lower jaw",
              "must change their vertical speed at once; the impulse, delivered over the contact's landing time,",
              "adds to the quasi-static forces (`verify/landing.py`).  The need at speed grows with the speed and",
              "with the (scaled) mass; other rolls need the bound at any speed.", "",
              "| part | theta0 | x | bound | " + " | ".join(f"at speed / simulated, {v:g} diag/s" for v in speeds_sorted)
              + " |", "|---|---|---|---|" + "---|" * len(speeds_sorted)]
    for i, r in enumerate(main):
        cells = []
        for v in speeds_sorted:
            q = speeds[v][0][i]
            cells.append(f"{q.dynamic:.4f} / " + (f"{q.mu_sim:.4f}" if bracketed(q) else "no bracket"))
        lines.append(f"| {r.part} | {r.theta0:.4f} | {r.x:+.4g} | {r.bound:.4f} | " + " | ".join(cells) + " |")
    lines += [""] + [f"At {v:g} diag/s ({speeds[v][1]:.0f} s wall): " + summary(speeds[v][0])[0] for v in speeds_sorted]
    lines += ["", f"### The five parts at {DEFAULT_VMAX_PER_DIAG:g} diag/s", ""] + table(main) + [""]
    if hydro is not None:
        h_rows, h_wall = hydro
        lines += [f"## hydroelastic_with_fallback contact, SAP, at {DEFAULT_VMAX_PER_DIAG:g} diag/s ({h_wall:.0f} s wall)", "",
                  "The part compliant-hydroelastic (its modulus from `hydroelastic_stiffness` = 1e6), the jaws rigid.",
                  "Its patches spread an edge's support while the edge is about to lift, so rolls need less",
                  "friction than the bound, and sliding parts are thrown out of a stiff patch: the point model is",
                  "the one that agrees.", ""] + table(h_rows) + ["", summary(h_rows)[0], ""]
    lines += ["## All rolls of the random parts", ""] + table(rows) + [""]
    return "\n".join(lines) + "\n" + ("\n" + kept if kept else "")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--parts", type=int, default=40, help="random parts of section 1")
    ap.add_argument("--speeds", nargs="+", type=float, default=[1.0, DEFAULT_VMAX_PER_DIAG, 0.1],
                    help="roll speed limits of the speed study (diagonals per second)")
    ap.add_argument("--hydroelastic", action="store_true", help="also hydroelastic contact at the default speed")
    ap.add_argument("--resume", help="JSON-lines file of finished rows (read, then appended to)")
    ap.add_argument("--workers", type=int)
    ap.add_argument("--write", action="store_true", help=f"write {REPORT}")
    args = ap.parse_args(argv)
    random = random_rows(args.parts, resume=args.resume, workers=args.workers)
    speeds = speed_rows(sorted(set(args.speeds) | {DEFAULT_VMAX_PER_DIAG}), resume=args.resume, workers=args.workers)
    hydro = None
    if args.hydroelastic:
        hydro = speed_rows([DEFAULT_VMAX_PER_DIAG], resume=args.resume, workers=args.workers,
                           model="hydroelastic_with_fallback")[DEFAULT_VMAX_PER_DIAG]
    text = markdown(random, speeds, hydro, kept=kept_sections(REPORT, OTHERS))
    print(text)
    if args.write:
        from squeezeroll.models.files import write_atomic
        write_atomic(REPORT, text)
        print(f"wrote {REPORT}")
    return 0 if summary(random[0])[1] else 1


if __name__ == "__main__":
    raise SystemExit(main())
