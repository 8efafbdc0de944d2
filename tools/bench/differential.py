"""Differential test of the tolerance proofs: certify's band replay and the checker's, against
members of each class replayed one by one with their own mechanics.

    python tools/bench/differential.py [--parts 80] [--seed 29] [--members 12] [--out differential.json]
                                       [--ends-only]

Part i is ``random_polygon(4 + i % 9, seed, i)`` (n = 4..12, um) with its default plan, from the
``any`` and the ``edges`` start by turns.  Its guarantees (vertex error D, etch bias B, jaw tilt G:
verify/vertex_guarantee.py; jaw error E: the plan's jaw-error margin; a guarantee of 0 is replaced
by FLOOR_REL of the shortest edge (D, B), FLOOR_TILT_RAD (G) or FLOOR_REL of X_rev (E)) give each of
the 15 kinds of class (every combination of D, B, G, E) its guarantee: for one error its own, for
several theirs times the largest common scale certify proves (bisection).  That is scaled by a
factor drawn log-uniformly from [0.5, 1] or from [1, 10] (even odds, so that about as many classes
lie inside the guarantees as outside), the tilt at most CLASS_JAW_TILT_MAX_RAD.  Beyond them, the classes
where the pose bands merge into one zone round the circle holding every state (kind "DG merged"):
for each tilt of MERGED_TILTS_RAD, the smallest vertex error found at which they do (bisection on
the zones alone) and MERGED_PAST past it (some of them are outside the model, and so not proven).
For each (part, class) pair:

- certify's verdict: verify/vertex_guarantee.prove_class (planner/band_replay.py) and its band;
- the checker's: verify/checker.Bands.replay in balls, on the part's certificate, and its band;
- members: ``draw_members`` (every other one on the class's boundary) and the nominal hull at the
  class's corners (bias +-B with tilt +-G), every roll off by its own error in [-E, E]; each replayed
  with its own hull, its own tilted jaws and its own rolls (verify/tolerance.member_poses).

A violation: a class proven (by either) with a member ending farther from the nominal final class
than its band.  Refuted: some member ends nearer another state (out of the final pose).  Per part,
one certificate is checked in full (verify/checker.check), judging the proven class of the most
errors (none when none is proven); when VERIFIED, the classes of its pose figures (the three
guarantees, the judged class) have their members replayed against the recorded bands.  Results go
to ``--out`` after each part (written atomically); a run given the same file resumes after the
parts it holds.

``--ends-only`` measures the run's power: certify's and the checker's final tests are given each
final zone's two ends alone (blind to its inside), and the run must then find violations.
"""
import argparse
import dataclasses
import itertools
import json
import math
import time
from pathlib import Path

import numpy as np

from squeezeroll.models.files import write_atomic
from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.part import make_part
from squeezeroll.models.pose_bands import CLASS_JAW_TILT_MAX_RAD, PoseBands, ToleranceClass, biased_hull
from squeezeroll.models.random_part import random_polygon
from squeezeroll.planner import band_replay
from squeezeroll.planner.plan import make_plan
from squeezeroll.planner.replay import replay, start_orientations
from squeezeroll.verify import checker
from squeezeroll.verify.certify import CertifyConfig, certify
from squeezeroll.verify.tolerance import draw_members, member_poses, pose_errors
from squeezeroll.verify.vertex_guarantee import largest_upper, prove_class, vertex_guarantee

#: The class's errors, by letter.
AXES = {"D": "vertex_error", "B": "etch_bias", "G": "jaw_tilt_rad", "E": "jaw_error"}
#: Every kind of class: each non-empty combination of the four errors.
KINDS = tuple("".join(c) for r in range(1, 5) for c in itertools.combinations("DBGE", r))
#: The ranges of the factor on the guarantees (one drawn at even odds, then log-uniform in it).
FACTORS = ((0.5, 1.0), (1.0, 10.0))
#: A guarantee of 0 is replaced by this fraction of the shortest edge (D, B) or of X_rev (E) ...
FLOOR_REL = 1e-3
#: ... or by this tilt (rad).
FLOOR_TILT_RAD = 1e-3
#: Bisection steps (on log2 of the scale, from 2^-SCALE_FLOOR to 1) of a combined class's scale.
SCALE_STEPS, SCALE_FLOOR = 8, 12
#: Tilts (rad) of the merged classes, and how far past the merging vertex error they lie.
MERGED_TILTS_RAD, MERGED_PAST = (0.05, 0.1, 0.25), (1.0001, 1.05)
#: Bisection steps of the merging vertex error.
MERGE_STEPS = 20
#: Round-off allowed between a proven band and a member's replayed pose (rad).
POSE_TOL = 1e-9
#: Members drawn for each pose figure of a VERIFIED certificate.
FIGURE_MEMBERS = 6


@dataclasses.dataclass(frozen=True)
class Case:
    """A random part with its default plan: index, part, mech (Mechanics), plan, rep (Replay)."""
    index: int
    part: object
    mech: Mechanics
    plan: object
    rep: object


def part_case(seed, index):
    """Part ``index`` of ``seed`` (n = 4 + index % 9, um) and its default plan."""
    n = 4 + index % 9
    start = ("any", "edges")[(index // 9) % 2]
    return plan_case(index, make_part(random_polygon(n, seed, index), units="um"), start)


def plan_case(index, part, start="any"):
    """A Case of ``part`` with its default plan from ``start``."""
    mech = Mechanics(part.hull)
    plan = make_plan(part, start=start, mech=mech)
    return Case(index, part, mech, plan, replay(mech, plan.operations, start_orientations(mech, plan.start)))


def guarantees(case):
    """{letter: the guaranteed error}, each 0 replaced by its floor (see the module)."""
    mech = case.mech
    g = vertex_guarantee(mech, case.plan, case.rep)
    edge = float(np.min(np.hypot(*(np.roll(mech.hull, -1, axis=0) - mech.hull).T)))
    margin = case.rep.jaw_error_margin or 0.0
    out = {"D": g.vertex.value, "B": g.etch_bias.value, "G": g.jaw_tilt.value, "E": margin}
    floors = {"D": FLOOR_REL * edge, "B": FLOOR_REL * edge, "G": FLOOR_TILT_RAD, "E": FLOOR_REL * mech.X_rev}
    return {k: v if v > 0 else floors[k] for k, v in out.items()}


def combined(case, kind, base):
    """{letter: guarantee} of the class ``kind``: ``base`` (each error's own guarantee) for one error;
    for several, times the largest common scale at which certify proves the class (or 2^-SCALE_FLOOR)."""
    if len(kind) == 1:
        return base
    lo, hi = -float(SCALE_FLOOR), 0.0  # log2 of the scale
    if prove_class(case.mech, case.plan, case.rep, class_of(kind, base, 1.0)).proven:
        lo = hi
    for _ in range(SCALE_STEPS if lo < hi else 0):
        mid = 0.5 * (lo + hi)
        proven = prove_class(case.mech, case.plan, case.rep, class_of(kind, base, 2.0 ** mid)).proven
        lo, hi = (mid, hi) if proven else (lo, mid)
    return {k: v * 2.0 ** lo for k, v in base.items()}


def merged_classes(case):
    """[ToleranceClass]: for each tilt of MERGED_TILTS_RAD, the vertex error (bisection, below an edge's
    collapse) at which the pose bands merge into one zone (or cover the circle) times each of MERGED_PAST."""
    out = []
    for G in MERGED_TILTS_RAD:
        def one_zone(D):  # (none: the class is outside the model, its windows cover the circle)
            return len(PoseBands(case.mech, ToleranceClass(vertex_error=D, jaw_tilt_rad=G)).zones) <= 1
        lo, hi = 0.0, largest_upper(case.mech)["vertex_error"]
        for _ in range(MERGE_STEPS):
            lo, hi = (lo, 0.5 * (lo + hi)) if one_zone(0.5 * (lo + hi)) else (0.5 * (lo + hi), hi)
        out += [ToleranceClass(vertex_error=f * hi, jaw_tilt_rad=G) for f in MERGED_PAST]
    return out


def class_of(kind, base, factor):
    """The ToleranceClass of ``kind`` (letters of AXES) at ``factor`` x ``base`` (the tilt capped)."""
    values = {AXES[k]: factor * base[k] for k in kind}
    if "jaw_tilt_rad" in values:
        values["jaw_tilt_rad"] = min(values["jaw_tilt_rad"], CLASS_JAW_TILT_MAX_RAD)
    return ToleranceClass(**values)


def members(case, tol, count, rng):
    """[(hull, tilt_rad, per-roll x offsets)]: ``count`` drawn members (draw_members, every other one
    on the boundary) and the nominal hull at the corners bias +-B, tilt +-G; each roll's error is its
    own, in [-E, E] (on the boundary +-E)."""
    rolls = sum(op.kind == "roll" for op in case.plan.operations)
    E = tol.jaw_error
    out = []
    for m in draw_members(case.mech.hull, tol, count, seed=int(rng.integers(2 ** 31))):
        size = np.full(rolls, E) if m.on_boundary else rng.uniform(0, E, rolls)
        out.append((m.hull, m.tilt_rad, size * rng.choice([-1.0, 1.0], rolls)))
    for b in sorted({-tol.etch_bias, tol.etch_bias}):
        for g in sorted({-tol.jaw_tilt_rad, tol.jaw_tilt_rad}):
            if b or g:
                out.append((biased_hull(case.mech.hull, b), g, E * rng.choice([-1.0, 1.0], rolls)))
    return out


def member_error(case, hull, tilt_rad, offsets):
    """(farthest, nearest to its limit, that limit) rad: the member's largest distance from the nominal
    final class over its final poses, the distance of the pose nearest (or past) its pose limit and
    that limit (it ends in another pose when the second reaches the third); None when the member is
    not a strictly convex polygon (outside the class)."""
    it = iter(offsets)
    ops = tuple(dataclasses.replace(op, x=op.x + next(it)) if op.kind == "roll" else op for op in case.plan.operations)
    poses = member_poses(dataclasses.replace(case.plan, operations=ops), hull, tilt_rad)
    if poses is None:
        return None
    err, limit = pose_errors(case.mech, case.rep, poses)
    k = int(np.argmax(err - limit))
    return float(err.max()), float(err[k]), float(limit[k])


def certificate(case, judged, tolerances=True):
    """The part's certificate (a JSON dict) judging the class ``judged`` (None: none; with
    ``tolerances`` False, no guarantees either) and its Checker (None when the checker refuses the
    part itself)."""
    given = judged.to_dict() if judged is not None else {}
    config = CertifyConfig(tolerance_samples=16, tolerances=tolerances,
                           **{("vertex_tolerance" if k == "vertex_error" else k): v for k, v in given.items() if v})
    cert = json.loads(json.dumps(certify(case.plan, case.mech, config).to_dict()))
    try:
        return cert, checker.Checker(cert)
    except (checker.Refuted, checker.Undecided):  # (the certificate's check says why)
        return cert, None


def checker_band(chk, tol):
    """The checker's band (rad) for ``tol``: a float, "not proven" or "undecided"."""
    bands = checker.Bands(chk.h, tol.vertex_error, tol.etch_bias, tol.jaw_tilt_rad)
    try:
        width = bands.replay(chk.ops, chk.start, chk.ev["goal_states"], tol.jaw_error, chk.depths,
                             chk.ev["min_well_depth"])
    except checker.Undecided:
        return "undecided"
    return "not proven" if width is None else float(width.upper())


def judge(case, tol, chk, count, rng):
    """One (part, class) pair: the two verdicts, the members replayed and the violations."""
    proof = prove_class(case.mech, case.plan, case.rep, tol)
    band = checker_band(chk, tol) if chk is not None else "not run"
    worst, refuted, replayed, bad = 0.0, False, 0, []
    for hull, tilt, offsets in members(case, tol, count, rng):
        got = member_error(case, hull, tilt, offsets)
        if got is None:
            continue
        replayed += 1
        err, at, limit = got
        worst, refuted = max(worst, err), refuted or at >= limit
        for who, width in (("certify", proof.pose_within_rad if proof.proven else None),
                           ("checker", band if isinstance(band, float) else None)):
            if width is not None and err > width + POSE_TOL:
                bad.append(f"part {case.index}, class {tol.to_dict()}: {who} proves {width:.6g} rad; a member "
                           f"(tilt {tilt:.6g}, rolls off by {np.round(offsets, 9).tolist()}) ends {err:.6g} rad off")
    return {"class": tol.to_dict(), "certify": proof.pose_within_rad if proof.proven else "not proven",
            "checker": band, "members": replayed, "refuted": refuted, "worst_rad": worst, "violations": bad}


def figures(case, cert, rng):
    """Violations of a VERIFIED certificate's pose figures: members of each figure's class that end
    farther than the recorded band."""
    t = cert["vertex_tolerance"]
    claims = [({"vertex_error": t["vertex_tolerance_guaranteed"], "jaw_error": t["jaw_error"]}, t["pose_within_rad"])]
    claims += [({**t[k]["with"], axis: t[k]["guaranteed"]}, t[k]["pose_within_rad"])
               for k, axis in (("etch_bias", "etch_bias"), ("jaw_tilt", "jaw_tilt_rad"))]
    if t.get("checked", {}).get("verdict") == "proven":
        claims.append(({k: t["checked"][k] for k in AXES.values()}, t["checked"]["pose_within_rad"]))
    bad, replayed = [], 0
    for bound, said in claims:
        if said is None:
            continue
        tol = ToleranceClass(**bound)
        for hull, tilt, offsets in members(case, tol, FIGURE_MEMBERS, rng):
            got = member_error(case, hull, tilt, offsets)
            replayed += got is not None
            if got is not None and got[0] > said + POSE_TOL:
                bad.append(f"part {case.index}: VERIFIED certificate says {said:.6g} rad for {bound}; a member ends "
                           f"{got[0]:.6g} rad off")
    return replayed, bad


def run_part(seed, index, count):
    """Every kind of class of part ``index``, and its certificate: a JSON-able dict."""
    t0 = time.perf_counter()
    case = part_case(seed, index)
    rng = np.random.default_rng([seed, index])
    base = guarantees(case)
    factors = {k: float(math.exp(rng.uniform(*np.log(FACTORS[int(rng.integers(2))])))) for k in KINDS}
    classes = {k: class_of(k, combined(case, k, base), factors[k]) for k in KINDS}
    proven = [k for k in KINDS if prove_class(case.mech, case.plan, case.rep, classes[k]).proven]
    cert, chk = certificate(case, classes[max(proven, key=len)] if proven else None)
    status, lines = checker.check(cert)
    pairs = [{"kind": k, "factor": factors[k], **judge(case, classes[k], chk, count, rng)} for k in KINDS]
    pairs += [{"kind": "DG merged", "factor": None, **judge(case, tol, chk, count, rng)} for tol in merged_classes(case)]
    replayed, bad = figures(case, cert, rng) if status == 0 else (0, [])
    return {"index": index, "n": len(case.mech.hull), "start": case.plan.start, "guarantees": base, "pairs": pairs,
            "certificate": {"check": lines[0], "certified": cert["certified"], "members": replayed, "violations": bad},
            "seconds": time.perf_counter() - t0}


def summary(parts):
    """Lines of counts over the parts' results."""
    pairs = [p for r in parts for p in r["pairs"]]
    certs = [r["certificate"] for r in parts]

    def count(rows, test):
        return sum(bool(test(p)) for p in rows)

    def by_certify(p):
        return p["certify"] != "not proven"

    def by_checker(p):
        return isinstance(p["checker"], float)
    merged = [p for p in pairs if p["kind"] == "DG merged"]
    viol = [v for p in pairs for v in p["violations"]] + [v for c in certs for v in c["violations"]]
    return [f"parts {len(parts)} (n = {sorted({r['n'] for r in parts})}), (part, class) pairs {len(pairs)}",
            f"proven by certify {count(pairs, by_certify)}, by the checker {count(pairs, by_checker)} (verdicts "
            f"differ on {count(pairs, lambda p: by_certify(p) != by_checker(p))}); refuted by a member "
            f"{count(pairs, lambda p: p['refuted'])}; neither {count(pairs, lambda p: not by_certify(p) and not p['refuted'])}; "
            f"checker undecided {count(pairs, lambda p: p['checker'] == 'undecided')}",
            f"of them merged classes {len(merged)}: proven by certify {count(merged, by_certify)}, by the checker "
            f"{count(merged, by_checker)}, refuted by a member {count(merged, lambda p: p['refuted'])}",
            f"members replayed {sum(p['members'] for p in pairs)} (in proven classes "
            f"{sum(p['members'] for p in pairs if by_certify(p))}), proven classes with a member outside the band: "
            f"{count(pairs, lambda p: p['violations'])}",
            f"certificates {len(certs)}: VERIFIED {count(certs, lambda c: c['check'] == 'VERIFIED')}, certified "
            f"{count(certs, lambda c: c['certified'])}; members of their figures replayed "
            f"{sum(c['members'] for c in certs)}; VERIFIED figures with a member outside: "
            f"{count(certs, lambda c: c['violations'])}",
            f"violations {len(viol)}"] + [f"  {v}" for v in viol[:20]]


def ends_only():
    """Give certify's and the checker's final tests each final zone's two ends alone, as points."""
    reach = band_replay.reach
    band_replay.reach = lambda lo, hi, theta: max(reach(lo, lo, theta), reach(hi, hi, theta))
    final_pose = checker.final_pose
    checker.final_pose = lambda zones, theta, final: final_pose([(e, e) for z in zones for e in z], theta, final)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--parts", type=int, default=80)
    ap.add_argument("--seed", type=int, default=29)
    ap.add_argument("--members", type=int, default=12, help="members drawn per (part, class) pair")
    ap.add_argument("--out", type=Path, default=Path("differential.json"))
    ap.add_argument("--ends-only", action="store_true", help="the final tests blind to each zone's inside (power)")
    args = ap.parse_args()
    if args.ends_only:
        ends_only()
    fresh = {"seed": args.seed, "members": args.members, "ends_only": args.ends_only, "parts": []}
    done = json.loads(args.out.read_text()) if args.out.exists() else fresh
    if (done["seed"], done["members"], done["ends_only"]) != (args.seed, args.members, args.ends_only):
        raise SystemExit(f"{args.out}: holds seed {done['seed']}, {done['members']} members per pair, ends only "
                         f"{done['ends_only']}; given {args.seed}, {args.members}, {args.ends_only}")
    have = {r["index"] for r in done["parts"]}
    t0 = time.perf_counter()
    for i in range(args.parts):
        if i in have:
            continue
        done["parts"].append(run_part(args.seed, i, args.members))
        write_atomic(args.out, json.dumps(done))
        r = done["parts"][-1]
        print(f"part {i} (n = {r['n']}, {r['start']}): {sum(p['certify'] != 'not proven' for p in r['pairs'])} of "
              f"{len(r['pairs'])} classes proven, {r['certificate']['check']}; {r['seconds']:.1f} s", flush=True)
    print(f"seed {args.seed}, {args.members} members drawn per pair{', final tests on the ends only' * args.ends_only}; "
          f"this run {time.perf_counter() - t0:.0f} s")
    print("\n".join(summary(done["parts"])))


if __name__ == "__main__":
    main()
