"""Scale benchmark: the command line on a long plan and on a many-vertex part, timed end to end.

    python tools/bench/scale.py [--operations 100001] [--vertices 5000]

- ``squeezeroll replay`` of a valid plan of 10^5 + 1 operations: the shortest plan of the
  3 x 1 rectangle (grasp squeeze and one roll), its roll repeated (each repeat keeps the set).
- ``squeezeroll check`` of the certificate of a 5000-vertex part: a 3000 x 1000 um lens, every vertex
  on its hull, whose plan is the grasp squeeze (certify's default without tolerances, mu 2): the
  checker's work is the hull and the replay from every start.
Wall and CPU (user + system) times of the subprocess, interpreter start included; target under
5 s each on the 2-core box (the CPU time is what an idle box would take; wall times on a box
shared by others are longer).
"""
import argparse
import dataclasses
import json
import os
import platform
import resource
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


def lens(vertices, length=3000.0, c_rel=0.8):
    """(vertices, 2) um: a lens ``length`` wide, 1/3 of it high: the intersection of two discs of
    radius R = length / 1.2 centred at (0, -/+ 0.8 R), its two arcs cut into an odd number of edges
    each (a flat edge in the middle of both).  Its jaw distance has one well per half turn (the
    jump an edge adds to d's slope makes no well at the other edges while 0.8 R > R / 4), so its shortest plan
    is the grasp squeeze alone, and every vertex is on the hull."""
    radius = length / (2 * np.sqrt(1 - c_rel * c_rel))
    c = c_rel * radius
    half = np.arcsin(np.sqrt(1 - c_rel * c_rel))
    lower = vertices // 2 - 1 if (vertices // 2) % 2 == 0 else vertices // 2
    a1 = np.linspace(-half, half, lower + 1)[:-1]
    a2 = np.linspace(-half, half, vertices - lower + 1)[:-1]
    bottom = np.column_stack([radius * np.sin(a1), c - radius * np.cos(a1)])
    top = np.column_stack([-radius * np.sin(a2), -c + radius * np.cos(a2)])
    return np.vstack([bottom, top])


def timed(argv):
    """(wall s, CPU s of the child: user + system, the CompletedProcess) of the command line ``argv``."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    run = subprocess.run(CLI + argv, capture_output=True, text=True)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime), run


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
        wall, cpu, run = timed(["replay", str(path)])
        verdict = run.stdout.strip().splitlines()[-1] if run.stdout.strip() else run.stderr.strip()
        print(f"replay of a {plan.length}-operation plan ({path.stat().st_size / 2 ** 20:.1f} MiB): {wall:.2f} s wall, "
              f"{cpu:.2f} s CPU (target < 5 s); exit {run.returncode}: {verdict}")

        part = make_part(lens(args.vertices), units="um", name="lens")
        mech = Mechanics(part.hull)
        t0 = time.perf_counter()
        cert = certify(make_plan(part, mech=mech), mech, CertifyConfig(mu_available=2.0, tolerances=False))
        made = time.perf_counter() - t0
        path = Path(tmp, "cert.json")
        path.write_text(json.dumps(cert.to_dict()))
        wall, cpu, run = timed(["check", str(path)])
        verdict = (run.stdout.strip().splitlines() or [run.stderr.strip()])[0]
        print(f"check of the certificate of a {len(part.vertices)}-vertex part ({part.n} hull vertices, "
              f"{mech.num_states} states; certify took "
              f"{made:.1f} s): {wall:.2f} s wall, {cpu:.2f} s CPU (target < 5 s); exit {run.returncode}: {verdict}")


if __name__ == "__main__":
    main()
