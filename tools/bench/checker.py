"""Checker benchmark (issue 13): re-verifying certificates of random 12-gons with the independent
checker (verify/checker.py), and the size of the evidence they carry.

    python tools/bench/checker.py [--parts 20] [--seed 12]
"""
import argparse
import json
import os
import platform
import time

import numpy as np

from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.part import make_part
from squeezeroll.models.random_part import random_polygon
from squeezeroll.planner.plan import make_plan
from squeezeroll.verify.certify import CertifyConfig, certify
from squeezeroll.verify.checker import check


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--parts", type=int, default=20)
    ap.add_argument("--seed", type=int, default=12)
    args = ap.parse_args()
    print(f"machine: {platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}")
    times, sizes, whole, verified = [], [], [], 0
    for i in range(args.parts):
        part = make_part(random_polygon(12, args.seed, i), units="um")
        mech = Mechanics(part.hull)
        plan = make_plan(part, mech=mech)
        cert = certify(plan, mech, CertifyConfig(mu_available=2.0)).to_dict()
        text = json.dumps(cert)
        t0 = time.perf_counter()
        status, _ = check(json.loads(text))
        times.append(time.perf_counter() - t0)
        sizes.append(len(json.dumps(cert["evidence"])))
        whole.append(len(text))
        verified += status == 0
    print(f"check a random 12-gon's certificate (shortest plan, start any, mu 2): mean {1e3 * np.mean(times):.1f} ms, "
          f"max {1e3 * np.max(times):.1f} ms (target <= 1 s); {verified} of {args.parts} VERIFIED")
    print(f"evidence: mean {np.mean(sizes) / 1024:.1f} KiB, max {np.max(sizes) / 1024:.1f} KiB "
          f"(whole certificate: mean {np.mean(whole) / 1024:.1f} KiB)")


if __name__ == "__main__":
    main()
