"""Checker benchmark (issues 13 and 22): re-verifying certificates of random 12-gons, with their
guaranteed tolerances, with the independent checker (verify/checker.py), and the size of the
evidence they carry.

    python tools/bench/checker.py [--parts 20] [--seed 12]

Each certificate is certify's default (shortest plan, start any, mu 2, the three guaranteed
tolerances: vertex error, etch bias, jaw tilt); the checker re-proves every guarantee by its own
band replay in balls, so its time is the time of three band replays and the replay of the plan.
"""
import argparse
import json
import os
import platform
import time
from pathlib import Path

import numpy as np

from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.part import make_part
from squeezeroll.models.random_part import random_polygon
from squeezeroll.planner.plan import make_plan
from squeezeroll.verify import checker
from squeezeroll.verify.certify import CertifyConfig, certify


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--parts", type=int, default=20)
    ap.add_argument("--seed", type=int, default=12)
    args = ap.parse_args()
    lines = len(Path(checker.__file__).read_text().splitlines())
    print(f"machine: {platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}, "
          f"load average {os.getloadavg()[0]:.2f} (shared: times are noisy)")
    times, cpu, sizes, whole, verified, proven, claimed = [], [], [], [], 0, 0, 0
    for i in range(args.parts):
        part = make_part(random_polygon(12, args.seed, i), units="um")
        mech = Mechanics(part.hull)
        plan = make_plan(part, mech=mech)
        cert = certify(plan, mech, CertifyConfig(mu_available=2.0)).to_dict()
        tol = cert["vertex_tolerance"] or {}
        claimed += sum(bool(tol.get(k)) for k in ("vertex_tolerance_guaranteed", "etch_bias_guaranteed",
                                                  "jaw_tilt_guaranteed_rad"))
        text = json.dumps(cert)
        t0, c0 = time.perf_counter(), time.process_time()
        status, out = checker.check(json.loads(text))
        times.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
        proven += sum("the band replay re-run in balls" in line for line in out)
        sizes.append(len(json.dumps(cert["evidence"])))
        whole.append(len(text))
        verified += status == 0
    print(f"checker: {lines} lines (limit 900), imports the standard library and python-flint only")
    print(f"check a random 12-gon's certificate with its tolerances (shortest plan, start any, mu 2): "
          f"wall mean {1e3 * np.mean(times):.0f} ms, median {1e3 * np.median(times):.0f} ms, max {1e3 * np.max(times):.0f} ms; "
          f"CPU mean {1e3 * np.mean(cpu):.0f} ms, max {1e3 * np.max(cpu):.0f} ms (target < 1 s); {verified} of {args.parts} "
          f"VERIFIED; {proven} of {claimed} positive guarantees re-proven")
    print(f"evidence: mean {np.mean(sizes) / 1024:.1f} KiB, max {np.max(sizes) / 1024:.1f} KiB "
          f"(whole certificate: mean {np.mean(whole) / 1024:.1f} KiB)")


if __name__ == "__main__":
    main()
