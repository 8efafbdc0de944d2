"""Benchmark: the least friction at which a simulated roll does not slip, against the bound of
verify/roll_friction.py (the contact-wrench program), for rolls on several parts.

For each roll the bisection (trajectories/agreement.py) brackets the simulated threshold inside
[0.8, 1.25] x the bound to 0.4 %; the roll must slip at 0.8 x and hold at 1.25 x.  The creep
floor is the judged slip of the roll at 1.25 x the bound (it sticks: what remains is SAP's
regularised friction creeping); the slip below is the slip at 0.8 x.  Writes the table to
reports/simulation_agreement.md (``--write``) and prints it.

    /work/venv/bin/python tools/bench/sim_agreement.py [--speeds 1 0.25 0.1] [--hydroelastic] [--write]
"""
import argparse
import math
import platform
import time
from datetime import date
from importlib import resources
from pathlib import Path

import numpy as np

from squeezeroll.models.part import load_part, make_part
from squeezeroll.models.random_part import random_polygon
from squeezeroll.models.part import part_diagonal
from squeezeroll.trajectories.agreement import agreement_table, state_rolls
from squeezeroll.trajectories.config import TrajectoryConfig, TrajectoryLimits
from squeezeroll.trajectories.sim_config import SimulationConfig

REPORT = Path(__file__).resolve().parents[2] / "reports" / "simulation_agreement.md"
PARTS = Path(str(resources.files("squeezeroll.models").joinpath("parts")))
TOLERANCE = 0.05
#: The trajectories' default speed limit, part diagonals per second (config.DEFAULT_VMAX_PER_DIAG).
DEFAULT_VMAX_DIAG = 0.25


def bench_parts():
    return [load_part(PARTS / "rectangle.json"), load_part(PARTS / "trapezoid.json"),
            load_part(PARTS / "pentagon_fig6.json"), load_part(PARTS / "triangle.json"),
            make_part(random_polygon(12, 0, 0), units="um", name="12-gon (seed 0, #0)")]


def run(models, *, vmax_diag, time_step, workers=None):
    """{model: (rows, wall s)}: the agreement of every bench roll, rolled at ``vmax_diag``
    diagonals per second with the step ``time_step`` (s)."""
    rolls = [r for p in bench_parts() for r in state_rolls(p)]
    tables = {}
    for model in models:
        t0 = time.perf_counter()
        rows = []
        for part in {id(p): p for p, _, _ in rolls}.values():
            limits = TrajectoryLimits(vmax=vmax_diag * part_diagonal(part))
            rows += agreement_table([r for r in rolls if r[0] is part],
                                    SimulationConfig(contact_model=model, time_step=time_step),
                                    TrajectoryConfig(limits=limits), workers=workers)
        tables[model] = (rows, time.perf_counter() - t0)
    return tables


def table(rows):
    lines = ["| part | theta0 [rad] | x | bound | simulated | error | creep at 1.25x | slip at 0.8x |",
             "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        sim = "no bracket" if not (r.slips_below and r.holds_above) else f"{r.mu_sim:.4f}"
        err = f"{100 * r.relative_error:+.2f} %" if math.isfinite(r.relative_error) else "-"
        lines.append(f"| {r.part} | {r.theta0:.4f} | {r.x:+.4g} | {r.bound:.4f} | {sim} | {err} | "
                     f"{r.slip_at_hi:.1e} | {r.slip_at_lo:.1e} |")
    return lines


def summary(rows):
    ok = [r for r in rows if r.slips_below and r.holds_above]
    errs = np.array([r.relative_error for r in ok])
    good = len(ok) == len(rows) and bool(np.all(np.abs(errs) <= TOLERANCE))
    within = int(np.sum(np.abs(errs) <= TOLERANCE))
    unbracketed = f", {len(rows) - len(ok)} not bracketed in [0.8, 1.25] x" if len(ok) < len(rows) else ""
    return (f"{within} of {len(rows)} rolls within {100 * TOLERANCE:.0f} % (largest |error| "
            f"{100 * np.max(np.abs(errs)):.2f} %, mean {100 * np.mean(errs):+.2f} % of the bracketed{unbracketed}); "
            f"every roll slips at 0.8 x: "
            f"{all(r.slips_below for r in rows)}.  Creep floor (slip burst at 1.25 x) at most "
            f"{max(r.slip_at_hi for r in rows):.1e}, sliding at 0.8 x at least {min(r.slip_at_lo for r in rows):.1e} "
            f"of the diagonal."), good


def markdown(results, *, time_step):
    """results: {(model, vmax_diag): (rows, wall s)}."""
    main = results[("point", DEFAULT_VMAX_DIAG)]
    lines = ["# Simulation against the friction bound", "",
             f"Machine: {platform.machine()}, Python {platform.python_version()}, 2 cores shared with other jobs; "
             f"measured {date.today().isoformat()} by `tools/bench/sim_agreement.py --write`.", "",
             f"Settings: SAP, time step {time_step * 1e3:g} ms, every other setting the default of",
             "TrajectoryConfig and SimulationConfig (point contact, relaxation 3 steps, mass scaled to an inertia",
             "ratio of 3e-3, compliant damping 7.5 % of the preload at vmax), rolls at the default vmax of",
             f"{DEFAULT_VMAX_DIAG:g} part diagonals per second unless a table says otherwise.", "",
             "Each roll: the part is gripped in a state (the upper jaw holding), rolled by x, and settled.  The",
             "simulated threshold is the least mu (static = dynamic) at which the roll does not slip (a slip",
             "burst above `SimulationConfig.slip_threshold` = 1e-3 of the diagonal within 50 ms, or a lost",
             "grip), by bisection inside [0.8, 1.25] x the bound to 0.4 %.  The bound is `verify/roll_friction.py`",
             "(Drake contact-wrench program, certified bisection); the closed form max |cot beta| is the same",
             "number here (no gravity, no adhesion).  Creep: the largest slip burst at 1.25 x the bound (the roll",
             "sticks; SAP's regularised friction creeps); sliding: at 0.8 x.  Slips are fractions of the part's",
             "diagonal.", ""]
    rows, wall = main
    text, _ = summary(rows)
    lines += [f"## Point contact, SAP: {len(rows)} rolls on {len({r.part for r in rows})} parts ({wall:.0f} s wall)",
              ""] + table(rows) + ["", text, ""]
    speeds = sorted({v for m, v in results if m == "point"}, reverse=True)
    if len(speeds) > 1:
        lines += ["## Roll speed", "",
                  "The bound is quasi-static.  Where it is reached at an edge landing (the need jumps up as a",
                  "new vertex lands on a jaw), the simulated part lands with some momentum and needs more",
                  "friction for an instant; the excess vanishes as the roll slows (and would at a micro-part's",
                  "true inertia, which the simulation scales up to stay well conditioned).", "",
                  "| part | theta0 | x | bound | " + " | ".join(f"error at {v:g} diag/s" for v in speeds) + " |",
                  "|---|---|---|---|" + "---|" * len(speeds)]
        by_speed = {v: results[("point", v)][0] for v in speeds}
        for i, r in enumerate(rows):
            errs = [by_speed[v][i].relative_error for v in speeds]
            cells = [f"{100 * e:+.2f} %" if math.isfinite(e) else "no bracket" for e in errs]
            lines.append(f"| {r.part} | {r.theta0:.4f} | {r.x:+.4g} | {r.bound:.4f} | " + " | ".join(cells) + " |")
        lines += [""] + [f"At {v:g} diag/s: " + summary(by_speed[v])[0] for v in speeds] + [""]
    for (model, v), (rows_m, wall_m) in results.items():
        if model == "point":
            continue
        lines += [f"## {model} contact, SAP, at {v:g} diag/s ({wall_m:.0f} s wall)", "",
                  "The part compliant-hydroelastic (its modulus from `hydroelastic_stiffness` = 1e6), the jaws rigid.",
                  "Its patches spread an edge's support while the edge is about to lift, so rolls need less",
                  "friction than the bound, and sliding parts are thrown out of a stiff patch: the point model is",
                  "the one that agrees.", ""] + table(rows_m) + ["", summary(rows_m)[0], ""]
    return "\n".join(lines) + "\n"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--speeds", nargs="+", type=float, default=[1.0, DEFAULT_VMAX_DIAG, 0.1],
                    help="roll speed limits to study (diagonals per second) with point contact")
    ap.add_argument("--hydroelastic", action="store_true", help="also hydroelastic contact at the default speed")
    ap.add_argument("--time-step", type=float, default=1e-3, help="s")
    ap.add_argument("--workers", type=int)
    ap.add_argument("--write", action="store_true", help=f"write {REPORT}")
    args = ap.parse_args(argv)
    results = {}
    for v in sorted(set(args.speeds) | {DEFAULT_VMAX_DIAG}, reverse=True):
        results[("point", v)] = run(["point"], vmax_diag=v, time_step=args.time_step, workers=args.workers)["point"]
    if args.hydroelastic:
        results[("hydroelastic_with_fallback", DEFAULT_VMAX_DIAG)] = run(
            ["hydroelastic_with_fallback"], vmax_diag=DEFAULT_VMAX_DIAG, time_step=args.time_step,
            workers=args.workers)["hydroelastic_with_fallback"]
    text = markdown(results, time_step=args.time_step)
    print(text)
    if args.write:
        from squeezeroll.models.files import write_atomic
        write_atomic(REPORT, text)
        print(f"wrote {REPORT}")
    return 0 if summary(results[("point", DEFAULT_VMAX_DIAG)][0])[1] else 1


if __name__ == "__main__":
    raise SystemExit(main())
