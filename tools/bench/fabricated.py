"""Benchmark: the yield of fabricated parts in simulation beside the certificate's verdict.

For each case (a bundled part, its default plan for a start convention, a tolerance class),
``certify`` judges the class (proven / refuted, with its breaking member), then
``simulate_fabricated`` (trajectories/fabricated.py) draws ``--parts`` members (seed 0, every
other on the class's boundary) and simulates each from every start in Drake, one start a task on
``--workers`` local processes.  For a refuted class the certificate's breaking vertex member,
pushed along its own direction to the class bound, is simulated too.  Prints one Markdown row per
run: the verdict, the yield, the parts the kinematic replay says orient (and on how many parts
the two agree), the worst pose error against its limit, the wall time per part and per
simulated start, and the load average.

    python tools/bench/fabricated.py [--parts 3] [--workers 2]
"""
import argparse
import os
import platform
import time

import numpy as np

from squeezeroll.models.formats.part_files import bundled_part
from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.pose_bands import ToleranceClass
from squeezeroll.planner.plan import make_plan
from squeezeroll.trajectories.fabricated import simulate_fabricated
from squeezeroll.verify.certify import CertifyConfig, certify
from squeezeroll.verify.tolerance import DrawnMember

#: (part, start, vertex error D in part units, jaw tilt G in rad)
CASES = (("rectangle", "edges", 0.5, 0.02), ("rectangle", "edges", 2.0, 0.0),
         ("pentagon_fig6", "any", 0.05, 0.0), ("pentagon_fig6", "any", 0.2, 0.0))


def pushed(cert, D):
    """The certificate's breaking vertex member moved along its direction to the bound D (or None)."""
    b = (cert.get("vertex_tolerance") or {}).get("breaking_part")
    if not b or b["kind"] != "vertex_error":
        return None
    nominal = np.array(cert["part"]["vertices"], dtype=float)
    return nominal + D / b["value"] * (np.array(b["hull"]) - nominal)


def row(what, verdict, fab):
    d = fab.to_dict()
    w = d["worst"]["worst_start"]
    starts = sum(len(p.results) for p in fab.parts)
    return (f"| {what} | {verdict} | {d['oriented']} / {d['parts']} ({100 * d['yield']:.0f} %) | "
            f"{d['predicted_oriented']} / {d['parts']} | {d['agree_with_kinematics']} / {d['parts']} | {w['pose_error_rad']:.3g} / {w['limit_rad']:.3g} | "
            f"{d['time_per_part_s']:.1f} s | {fab.wall_time_s / starts:.2f} s | {os.getloadavg()[0]:.1f} |")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--parts", type=int, default=3)
    ap.add_argument("--workers", type=int, default=2)
    args = ap.parse_args(argv)
    print(f"{platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}, "
          f"{args.workers} worker processes")
    print("| case | certificate | oriented in simulation | oriented by the replay | parts on which both agree "
          "| worst pose error / limit (rad) | wall per part | wall per start | load |")
    print("|---|---|---|---|---|---|---|---|---|")
    t0 = time.perf_counter()
    for name, start, D, G in CASES:
        part = bundled_part(name)
        mech = Mechanics(part.hull)
        plan = make_plan(part, start=start, mech=mech)
        cert = certify(plan, mech, CertifyConfig(vertex_tolerance=D, jaw_tilt_rad=G or None,
                                                 breaking_search=True)).to_dict()
        holds = cert["verdicts"]["vertex_tolerance"]["holds"]
        verdict = "proven" if holds else "refuted" if holds is False else "undecided"
        cls = f"D = {D:g} {part.units}" + (f", G = {G:g} rad" if G else "")
        what = f"{name} {plan.paper_notation()} (start {start}), {cls}"
        fab = simulate_fabricated(plan, mech, tol=ToleranceClass(vertex_error=D, jaw_tilt_rad=G), count=args.parts,
                                  workers=args.workers)
        print(row(what, verdict, fab), flush=True)
        hull = pushed(cert, D) if not holds else None
        if hull is not None:
            b = cert["vertex_tolerance"]["breaking_part"]
            fab = simulate_fabricated(plan, mech, members=[DrawnMember(hull, 0.0, 0.0, False)], workers=args.workers)
            print(row(f"{name}: the breaking member (found at {b['value']:.4g}) pushed to D = {D:g}", verdict, fab),
                  flush=True)
    print(f"total {time.perf_counter() - t0:.0f} s")


if __name__ == "__main__":
    main()
