"""Checker benchmark: re-verifying certificates of random 12-gons, with their
guaranteed tolerances, with the independent checker (verify/checker.py), and the size of the
evidence they carry.

    python tools/bench/checker.py [--parts 20] [--seed 12] [--vertices 5000] [--operations 100001]

Each certificate is certify's default (shortest plan, start any, mu 2, the three guaranteed
tolerances: vertex error, etch bias, jaw tilt); the checker re-proves every guarantee by its own
band replay in balls, so its time is the time of three band replays and the replay of the plan.

Scale: the certificate of a part of ``--vertices`` vertices (an ellipse-like convex outline, its
shortest plan, without tolerances), and of a plan of ``--operations`` operations: the Fig. 6
pentagon's shortest plan followed by its last roll repeated (from the final pair it ends in that
pair again).  certify needs a Drake program per roll and start (hours for 10^5 rolls), so that
certificate is certify's own of the shortest plan with the repeated roll's records repeated: what
certify writes for it, but for its time.
"""
import argparse
import copy
import json
import os
import platform
import time
from pathlib import Path

import numpy as np

from squeezeroll.models.formats.part_files import load_part
from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.part import make_part
from squeezeroll.models.random_part import random_polygon
from squeezeroll.planner.plan import make_plan
from squeezeroll.verify import checker
from squeezeroll.verify.certify import CertifyConfig, certify


PENTAGON = Path(__file__).resolve().parents[2] / "models" / "parts" / "pentagon_fig6.json"


def _timed_check(cert):
    """(status, first line, wall s, CPU s) of the checker on a certificate dict as read from JSON."""
    cert = json.loads(json.dumps(cert))
    t0, c0 = time.perf_counter(), time.process_time()
    status, lines = checker.check(cert, check_plan_file=False)
    return status, lines[0], time.perf_counter() - t0, time.process_time() - c0


def large_part(n, seed):
    """The certificate (dict) of the shortest plan of an n-vertex convex part, without tolerances."""
    phi = np.sort(np.random.default_rng(seed).uniform(0.0, 2 * np.pi, n))
    vertices = np.round(np.c_[300 * np.cos(phi) + 20 * np.sin(2 * phi), 100 * np.sin(phi)], 6)
    part = make_part(vertices, units="um")
    mech = Mechanics(part.hull)
    return certify(make_plan(part, mech=mech), mech, CertifyConfig(mu_available=2.0, tolerances=False)).to_dict()


def long_plan(operations):
    """The certificate (dict) of the pentagon's shortest plan with its last roll repeated up to ``operations``."""
    part = load_part(PENTAGON)
    mech = Mechanics(part.hull)
    d = certify(make_plan(part, mech=mech), mech, CertifyConfig(mu_available=2.0, tolerances=False)).to_dict()
    d = json.loads(json.dumps(d))
    ops, ev, sets, rolls = d["plan"]["operations"], d["evidence"]["operations"], d["replay"]["sets"], d["rolls"]
    final, last = sets[-1], len(ops) - 1
    entry = {**ev[last], "from": [f for f in ev[last]["from"] if f["from"] in final]}
    roll = {**rolls[-1], "per_state": [p for p in rolls[-1]["per_state"] if p["state"] in final]}
    roll["mu_required"] = max(p["mu_required"] for p in roll["per_state"])
    assert sorted(f["end_state"] for f in entry["from"]) == final, "the last roll does not keep the final pair"
    while len(ops) < operations:
        ops.append({"op": "roll", "x": ops[last]["x"]})  # (no cell: the plan's cell was for the set before it)
        ev.append(copy.deepcopy(entry))
        sets.append(list(final))
        rolls.append({**copy.deepcopy(roll), "operation": len(ops)})
    d["plan"]["length"] = len(ops)
    d["plan"]["paper_notation"] = ", ".join("s" if op["op"] == "squeeze" else f"r_{op['x']:.2f}" for op in ops)
    return d


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--parts", type=int, default=20)
    ap.add_argument("--seed", type=int, default=12)
    ap.add_argument("--vertices", type=int, default=5000)
    ap.add_argument("--operations", type=int, default=10**5 + 1)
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
    big = large_part(args.vertices, args.seed)
    status, first, wall, cpu = _timed_check(big)
    print(f"check a {len(big['part']['vertices'])}-vertex part's certificate ({len(big['part']['hull'])} hull vertices): "
          f"wall {wall:.2f} s, CPU {cpu:.2f} s (target < 5 s): {first[:80]}")
    long = long_plan(args.operations)
    status, first, wall, cpu = _timed_check(long)
    print(f"check the certificate of a plan of {len(long['plan']['operations'])} operations "
          f"({len(json.dumps(long)) / 2 ** 20:.0f} MiB): wall {wall:.2f} s, CPU {cpu:.2f} s (target < 5 s): {first[:80]}")


if __name__ == "__main__":
    main()
