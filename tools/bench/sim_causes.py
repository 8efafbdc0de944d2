"""Benchmark: which cause put the hexagon random_polygon(6, 2002, 5) in the wrong
state, by changing one setting at
a time.

The part is ``random_polygon(6, 2002, 5)`` (um), its plan the shortest for start ``edges``
(``s, r_-1.03``, need 1.403), simulated at mu = 1.6134 from the four edge orientations that
squeeze into state 3 (the ones that fail at a compliant damping of 7.5 % of the preload at vmax,
OLD_DAMPING).  Each row changes one setting from that baseline (contact compliance through the time step
and SAP's relaxation, roll and squeeze speed, the scaled masses, the compliant damping) and
prints how many of the four end in the planned state, the roll's end orientation against the
rigid model's, and the failure.

``--write`` puts the table in reports/simulation_agreement.md, section "Causes".

    python tools/bench/sim_causes.py [--write]
"""
import argparse
import math
import platform
import time
from datetime import date
from pathlib import Path

import numpy as np

from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.part import make_part
from squeezeroll.models.random_part import random_polygon
from squeezeroll.planner.plan import make_plan
from squeezeroll.trajectories.config import TrajectoryConfig, TrajectoryLimits
from squeezeroll.trajectories.jaw_trajectory import build_trajectory
from squeezeroll.trajectories.prediction import predict
from squeezeroll.trajectories.sim_config import SimulationConfig
from squeezeroll.trajectories.simulation import simulate_starts

from report_sections import replace_section  # noqa: E402 (tools/bench/report_sections.py, beside this script)

REPORT = Path(__file__).resolve().parents[2] / "reports" / "simulation_agreement.md"

MU = 1.6134
OLD_DAMPING = 0.075
#: (what, SimulationConfig fields, TrajectoryConfig fields) changed from the OLD_DAMPING baseline.
VARIANTS = [
    ("baseline (damping 7.5 %)", {}, {}),
    ("time step / 2.5 (0.4 ms)", {"step_fraction": 1e-4}, {}),
    ("SAP relaxation 1 step", {"relaxation_steps": 1.0}, {}),
    ("SAP relaxation 10 steps", {"relaxation_steps": 10.0}, {}),
    ("squeeze at 1/4 speed", {}, {"guarded_speed_fraction": 0.25}),
    ("everything at 1/4 speed", {}, {"vmax_factor": 0.25}),
    ("masses / 3 (inertia ratio 1e-3)", {"inertia_ratio": 1e-3}, {}),
    ("jaws 10 x lighter", {"jaw_mass_ratio": 0.1}, {}),
    ("damping 10 %", {}, {"damping_fraction": 0.1}),
    ("damping 15 % (the new default)", {}, {"damping_fraction": 0.15}),
]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--write", action="store_true", help=f"write the table into {REPORT}")
    args = ap.parse_args(argv)
    part = make_part(random_polygon(6, 2002, 5), units="um", name="6-gon #5")
    mech = Mechanics(part.hull)
    plan = make_plan(part, start="edges", mech=mech)
    starts = mech.edge_theta[[4, 5, 6, 7]]
    print(f"{part.name}: {plan.paper_notation()}, mu = {MU}, starts "
          + ", ".join(f"{math.degrees(t):.1f}" for t in starts) + " deg")
    print(f"{'change':34s} {'ok':>4s}  {'turn: sim - rigid [deg]':>28s}  {'wall s':>6s}  failure")
    rows = ["| change from the old baseline | planned state | the roll's turn, simulated - rigid [deg] | failure |",
            "|---|---|---|---|"]
    for what, sim_kw, traj_kw in VARIANTS:
        traj_kw = {"damping_fraction": OLD_DAMPING, **traj_kw}
        factor = traj_kw.pop("vmax_factor", 1.0)
        base = TrajectoryConfig()
        vmax = factor * base.limits.resolve(part)[0]
        limits = TrajectoryLimits(vmax=vmax, amax=factor * base.limits.resolve(part)[1],
                                  jmax=factor * base.limits.resolve(part)[2])
        traj = build_trajectory(plan, mech, TrajectoryConfig(limits=limits, **traj_kw))
        t0 = time.perf_counter()
        rep = simulate_starts(traj, SimulationConfig(mu=MU, **sim_kw), starts, keep_logs=True)
        roll = next(ph for ph in traj.phases if ph.kind == "roll")
        errs = []
        for r in rep.results:
            i = np.flatnonzero(r.log.phase == roll.index)[-1]
            rigid = predict(traj, r.theta0, r.log.times[i:i + 1]).theta[0]
            start = predict(traj, r.theta0).theta_end[roll.index - 1]
            # How much further (+) or less far (-) the simulated part turned than the rigid model's.
            errs.append(math.degrees((r.log.theta[i] - rigid) * np.sign(rigid - start)))
        fails = sorted({r.failure for r in rep.results if not r.ok})
        print(f"{what:34s} {sum(r.ok for r in rep.results):>2d}/4  {np.mean(errs):>+28.3f}  "
              f"{time.perf_counter() - t0:6.1f}  {'; '.join(fails)}", flush=True)
        rows.append(f"| {what} | {sum(r.ok for r in rep.results)} of 4 | {np.mean(errs):+.3f} | {'; '.join(fails)} |")
    if args.write:
        body = ["", f"Measured {date.today().isoformat()} on {platform.machine()} by `python tools/bench/sim_causes.py "
                "--write`.", "", f"`random_polygon(6, 2002, 5)` (um), plan `{plan.paper_notation()}` (start edges, need "
                f"1.403, 0.037 um from its threshold), mu = {MU}, the four starts that squeeze into state 3; one setting "
                "changed at a time from the old baseline (compliant damping 7.5 % of the preload at vmax).  The roll "
                "itself turns the part a few tenths of a degree *less* far than the rigid model (the plan keeps 2.6 "
                "degrees), so the roll is not the cause: the squeeze after it is, where a vertex lands on the "
                "compliant upper jaw and throws the part off both jaws past state 3 (the failures name it).", "", *rows]
        replace_section(REPORT, "## Causes: the hexagon of issue 10, one setting at a time", "\n".join(body))
        print(f"wrote {REPORT}")


if __name__ == "__main__":
    main()
