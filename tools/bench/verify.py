"""Verification benchmark: certifying the shortest plan of random 12-gons, the
`friction` computation on random 12-gons, and the time per friction solve.

    python tools/bench/verify.py [--parts 5]

Certify: replay, Drake contact-wrench bound of every roll from every state before it,
jaw-error margin (scene building included).  Friction: minimum friction coefficient over
plans of any length and among shortest plans, with the plan that attains it.
"""
import argparse
import os
import platform
import time

import numpy as np

from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.part import make_part
from squeezeroll.models.random_part import random_polygon
from squeezeroll.planner.plan import make_plan
from squeezeroll.verify.certify import CertifyConfig, certify
from squeezeroll.verify.part_friction import part_friction


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--parts", type=int, default=5)
    ap.add_argument("--seed", type=int, default=12)
    args = ap.parse_args()
    print(f"machine: {platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}")
    cert_t, fric_t, configs = [], [], 0
    for i in range(args.parts):
        part = make_part(random_polygon(12, args.seed, i), units="um", thickness=1.0)
        mech = Mechanics(part.hull)
        plan = make_plan(part, mech=mech)
        t0 = time.perf_counter()
        cert = certify(plan, mech, CertifyConfig()).to_dict()
        cert_t.append(time.perf_counter() - t0)
        n_cfg = sum(len(r["per_state"]) for r in cert["rolls"])
        t0 = time.perf_counter()
        pf = part_friction(part, mech)
        fric_t.append(time.perf_counter() - t0)
        print(f"  12-gon {i}: {mech.num_states} states, plan {plan.paper_notation()}: certify {cert_t[-1]:.3f} s "
              f"({n_cfg} roll-state pairs, mu_required {cert['mu_required']:.4g}); friction {fric_t[-1]:.3f} s "
              f"(mu_min {pf.mu_min:.4g}, shortest {pf.mu_min_shortest:.4g}, plan length {pf.plan.length})")
        configs += n_cfg
    print(f"certify shortest plan of a random 12-gon: mean {np.mean(cert_t):.3f} s, max {np.max(cert_t):.3f} s "
          f"(target <= 2 s)")
    print(f"squeezeroll friction on a random 12-gon: mean {np.mean(fric_t):.3f} s, max {np.max(fric_t):.3f} s "
          f"(target <= 5 s)")
    print(f"Drake bound per roll-state pair (all phases of the roll): {1e3 * sum(cert_t) / max(configs, 1):.1f} ms")
    print("time per friction solve and the solver routes: python tools/bench/friction_solvers.py")


if __name__ == "__main__":
    main()
