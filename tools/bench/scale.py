"""Scale benchmark: the command line on a long plan and on a many-vertex part, timed end to end.

    python tools/bench/scale.py [--operations 100001] [--vertices 5000]

- ``squeezeroll replay`` of a valid plan of 10^5 + 1 operations: the shortest plan of the
  3 x 1 rectangle (grasp squeeze and one roll), its roll repeated (each repeat keeps the set).
- ``squeezeroll check`` of the certificate of a 5000-vertex part: a 3000 x 1000 um comb-drive plate
  whose bottom edge is cut by 1249 notches (its hull is the plate's rectangle; certify's default
  without tolerances, mu 2).  The checker builds the hull from all 5000 vertices.
Wall times of the subprocess (interpreter start included); target under 5 s each on the 2-core box.
"""
import argparse
import dataclasses
import json
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.part import make_part
from squeezeroll.planner.operations import Roll, Squeeze
from squeezeroll.planner.plan import make_plan
from squeezeroll.planner.plan_file import write_plan
from squeezeroll.verify.certify import CertifyConfig, certify

CLI = [sys.executable, "-m", "squeezeroll.tools.cli"]


def long_plan(operations):
    """The rectangle's shortest plan (start any) with its roll repeated to ``operations`` in all."""
    part = make_part([[0, 0], [30, 0], [30, 10], [0, 10]], units="um", name="rectangle")
    mech = Mechanics(part.hull)
    plan = make_plan(part, mech=mech)
    first, roll = plan.operations
    assert isinstance(first, Squeeze) and isinstance(roll, Roll)
    ops = (first,) + (roll,) * (operations - 1)
    sets = [plan.sets[0]] + [plan.sets[1]] * (operations - 1)
    return dataclasses.replace(plan, operations=ops, sets=sets), mech


def comb(vertices, width=3000.0, height=1000.0, depth=20.0):
    """(vertices, 2) um: a width x height comb-drive plate, its bottom edge cut by (vertices - 4) / 4
    rectangular notches ``depth`` deep (an outline of ``vertices`` vertices whose hull is the plate's
    rectangle)."""
    teeth = (vertices - 4) // 4
    pitch = width / (teeth + 1)
    out = [(0.0, 0.0)]
    for k in range(teeth):
        x0 = pitch * (k + 0.75)
        out += [(x0, 0.0), (x0, depth), (x0 + pitch / 2, depth), (x0 + pitch / 2, 0.0)]
    out += [(width, 0.0), (width, height), (0.0, height)]
    return np.array(out)


def timed(argv):
    t0 = time.perf_counter()
    run = subprocess.run(CLI + argv, capture_output=True, text=True)
    return time.perf_counter() - t0, run


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--operations", type=int, default=100_001)
    ap.add_argument("--vertices", type=int, default=5000)
    args = ap.parse_args()
    print(f"machine: {platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}, "
          f"load average {os.getloadavg()[0]:.2f} (shared: times are noisy)")
    with tempfile.TemporaryDirectory() as tmp:
        plan, mech = long_plan(args.operations)
        path = Path(tmp, "long_plan.json")
        write_plan(plan, path, mech)
        wall, run = timed(["replay", str(path)])
        verdict = run.stdout.strip().splitlines()[-1] if run.stdout.strip() else run.stderr.strip()
        print(f"replay of a {plan.length}-operation plan ({path.stat().st_size / 2 ** 20:.1f} MiB): {wall:.2f} s wall "
              f"(target < 5 s); exit {run.returncode}: {verdict}")

        part = make_part(comb(args.vertices), units="um", name="comb")
        mech = Mechanics(part.hull)
        t0 = time.perf_counter()
        cert = certify(make_plan(part, mech=mech), mech, CertifyConfig(mu_available=2.0, tolerances=False))
        made = time.perf_counter() - t0
        path = Path(tmp, "cert.json")
        path.write_text(json.dumps(cert.to_dict()))
        wall, run = timed(["check", str(path)])
        verdict = (run.stdout.strip().splitlines() or [run.stderr.strip()])[0]
        print(f"check of the certificate of a {len(part.vertices)}-vertex part ({part.n} hull vertices, "
              f"{mech.num_states} states; certify took "
              f"{made:.1f} s): {wall:.2f} s wall (target < 5 s); exit {run.returncode}: {verdict}")


if __name__ == "__main__":
    main()
