"""verify/checker.py, the independent certificate checker, against verify/certify.py and against
certificates edited by hand.

What is derived here, and from what:

- Agreement: the checker says VERIFIED exactly when certify says ``certified``, for asymmetric
  and symmetric parts (a square, combs, floating-point and grid-rounded regular polygons), plans
  with unreliable wells, certificates with a need at speed, under gravity and adhesion, and with
  their guaranteed tolerances; a certificate that fails on friction alone is REFUTED by a line
  naming "needs mu".  Floating-point regular polygons with an even number of sides have opposite
  edges 1e-16 rad from parallel, which certify merges, and so does the checker.  certify's friction
  is the Drake bound, which exceeds the exact two-force need by ~1e-6 relative
  (tests/test_certify.py TOL_MU), so an mu_available within MU_GAP_REL of certify's need is left
  out of the agreement (counted, never met by the fixed MUS in practice).
- Mutants: a certificate edited so that one of its claims or its evidence is false must be
  refused (exit 1 or 2, never 0, never an exception); one missing a field the checker needs is
  malformed (2).  Where an edit keeps the evidence consistent (operations dropped, duplicated or
  swapped in the plan, the evidence and the replay alike) the truth is certify's certificate of
  the edited plan: the mutant must be refused unless its claims are that certificate's and it
  holds.
- Hard floating-point cases: nearly parallel edges, rolls 1e-9 X_rev from a threshold, parts
  at 1e6 and 1e-6 scale: the checker VERIFIES (then certify certified) or says UNDECIDED, and
  REFUTES only where the truth is a refutation.  The truth in exact arithmetic is the checker's
  own derivation applied to consistent evidence (``_forge``, built from the checker's Hull and
  Checker): it tells whether the plan orients the exact hull, whatever the tool's evidence says.
- The CLI exit codes, the checker's independence (imports, size), and known values from
  docs/conventions.md (trapezoid need 13/9, rectangle need 3, X_rev, thresholds).

Default run: ~70 agreement plans and five mutated bases (plain, unreliable wells, a need at speed,
gravity) plus three symmetric ones; ``-m slow`` runs 1400+ plans, 50 tolerance certificates and
their mutants, and 300+ mutants.  Nothing is written to the repository (files go to pytest's tmp_path).
"""
import ast
import copy
import dataclasses
import functools
import hashlib
import json
import math
import re
import signal
import sys
from collections import Counter
from fractions import Fraction
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings, strategies as st
from flint import arb, fmpq

from squeezeroll.models.drake.scene import build_scene
from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.hull import convex_hull
from squeezeroll.models.part import make_part
from squeezeroll.models.formats.part_files import load_part
from squeezeroll.models.random_part import random_polygon
from squeezeroll.models.pose_bands import ToleranceClass
from squeezeroll.models.wells import well_depths
from squeezeroll.planner.operations import Roll, Squeeze, operation_from_dict
from squeezeroll.planner.plan import make_plan
from squeezeroll.planner.replay import replay, start_orientations
from squeezeroll.tools.cli import main as cli_main
from squeezeroll.trajectories.config import TrajectoryConfig
from squeezeroll.trajectories.dynamic_need import dynamic_need
from squeezeroll.trajectories.jaw_trajectory import build_trajectory
from squeezeroll.verify import checker
from squeezeroll.verify.certificate import VERDICTS
from squeezeroll.verify.certify import CertifyConfig, certify
from squeezeroll.verify.contact_wrench import FrictionOptions
from squeezeroll.verify.vertex_guarantee import prove_class

import shapes
from shapes import regular, rot

ROOT = Path(__file__).resolve().parents[1]
PARTS = ROOT / "models" / "parts"
#: The checker and its own modules (verify/checker_*.py).
CHECKER_FILES = sorted((ROOT / "verify").glob("checker*.py"))
BUNDLED = tuple(sorted(p.stem for p in PARTS.glob("*.json")))
STARTS = ("any", "edges")
ROLL_SETS = ("exact", "paper")
COMBOS = tuple((s, r) for s in STARTS for r in ROLL_SETS)
SEED = 0

#: mu_available values of the agreement plans: with the needs of random parts (~0.4 to ~4) some
#: lie below a plan's need and some above.
MUS = (0.6, 1.1, 1.9, 5.0)
#: certify's need (Drake) and the exact two-force need differ by ~1e-6 relative; closer than
#: this an mu_available is not used to compare verdicts.
MU_GAP_REL = 1e-4
#: mu of the mutated bases: above every base's need.
BASE_MU = 5.0
#: The checker's own agreement tolerance for the certificate's floating-point numbers is
#: checker.AGREE_REL x X_rev; mutants move numbers by EDIT_REL x X_rev, far beyond it.
EDIT_REL = 1e-6
#: A roll "within 1e-9 of a threshold" (fraction of X_rev), as the hard cases ask.
NEAR_REL = 1e-9
#: The checker's printed numbers carry 9 significant digits.
PRINTED_REL = 1e-8
#: The checker's balls carry 128 bits; known rationals are met to this.
BALL_TOL = 1e-25
#: The least well depth of the "wells" plans (um): the Fig. 6 pentagon's states 2 and 7 have wells
#: 0.0011 deep (tests/test_wells.py), so its plan made with this avoids them.
WELL_H = 0.01
#: Gravity along -y strong enough to matter against the 1 uN preload of a micro-part (1e5 g), and
#: adhesion: the need is the Drake program's, and the checker's closed form over each whole phase.
LOADS = FrictionOptions(gravity=(0.0, -9.81e11), adhesion_N=2e-7)
#: Kinds of certificate other than a plain one (_special_cached).
SPECIAL = ("wells", "speed", "gravity")
#: Seconds a single check may take: an ordinary certificate takes milliseconds.
CHECK_SECONDS = 5


# --------------------------------------------------------------------------- parts and certificates
def _vertices(key):
    kind = key[0]
    if kind == "random":  # ("random", n, index)
        return random_polygon(key[1], SEED, key[2])
    if kind == "regular":  # ("regular", k, turn)
        return regular(key[1]) @ rot(key[2]).T
    if kind == "given":  # ("given", name, vertices as tuples)
        return np.array(key[2], dtype=float)
    if kind == "grid":  # ("grid", k, step): the regular k-gon of circumradius 1 rounded to a grid of that step
        return np.round(regular(key[1]) / key[2]) * key[2]
    raise ValueError(key)


@functools.lru_cache(maxsize=24)
def _part(key):
    """(Part, Mechanics, scene) of a part key: ("bundled", stem) or a _vertices key."""
    part = load_part(PARTS / f"{key[1]}.json") if key[0] == "bundled" else \
        make_part(_vertices(key), units="um", name="-".join(map(str, key[:2])))
    return part, Mechanics(part.hull), build_scene(part=part)


@functools.lru_cache(maxsize=64)
def _plan(key, start, roll_set):
    part, mech, _ = _part(key)
    return make_plan(part, start=start, roll_set=roll_set, mech=mech)


def _roundtrip(data):
    return json.loads(json.dumps(data))


def _certify(key, plan, mu):
    """(certificate dict as read back from JSON, the Certificate) of ``plan`` at ``mu``."""
    part, mech, scene = _part(key)
    c = certify(plan, mech, CertifyConfig(mu_available=mu, tolerances=False), scene=scene)
    return _roundtrip(c.to_dict()), c


@functools.lru_cache(maxsize=64)
def _cert_cached(key, start, roll_set, mu):
    return _certify(key, _plan(key, start, roll_set), mu)


def _well_depth_of(key, mech):
    """The least well depth of a "wells" plan (um): WELL_H for the Fig. 6 pentagon, else half-way
    between the two shallowest wells of a state class, so that some wells are unreliable."""
    if key == ("bundled", "pentagon_fig6"):
        return WELL_H
    depth = np.unique(np.round(well_depths(mech), 12))
    return 0.5 * float(depth[0] + depth[1]) if len(depth) > 1 else 0.5 * float(depth[0])


@functools.lru_cache(maxsize=64)
def _special_cached(kind, key, start, roll_set, mu):
    """A part's plan certified at ``mu``: made with its shallow wells unreliable (kind "wells",
    _well_depth_of), with its trajectory's need at speed (kind "speed": rolls that do not stop where
    their edges land, so that the landings' impulses count), or
    under gravity and adhesion (kind "gravity", LOADS: the Drake program's need)."""
    part, mech, scene = _part(key)
    config = CertifyConfig(mu_available=mu, tolerances=False, friction=LOADS if kind == "gravity" else FrictionOptions())
    if kind == "wells":
        plan = make_plan(part, start=start, roll_set=roll_set, mech=mech, min_well_depth=_well_depth_of(key, mech))
        c = certify(plan, mech, config, scene=scene)
    elif kind == "gravity":
        c = certify(_plan(key, start, roll_set), mech, config, scene=scene)
    else:
        plan = _plan(key, start, roll_set)
        traj = build_trajectory(plan, mech, TrajectoryConfig(landing_allowance=None))
        c = certify(plan, mech, config, scene=scene, dynamic=dynamic_need(traj))
    return _roundtrip(c.to_dict()), c


def _cert(key, start="any", roll_set="exact", mu=BASE_MU):
    """(certificate dict, Certificate) of a part key, or of ("wells" | "speed", part key)."""
    d, c = _special_cached(key[0], key[1], start, roll_set, mu) if key[0] in SPECIAL else \
        _cert_cached(key, start, roll_set, mu)
    return copy.deepcopy(d), c


def _check(d):
    """checker.check of a deep copy read back from JSON; an exception is the test's failure."""
    return checker.check(_roundtrip(copy.deepcopy(d)))


def _x_rev(d):
    """X_rev of a certificate's hull (2 x perimeter, docs/conventions.md), float."""
    h = np.asarray(d["part"]["hull"], dtype=float)
    return 2.0 * float(np.linalg.norm(np.roll(h, -1, axis=0) - h, axis=1).sum())


def _size(d):
    h = np.asarray(d["part"]["hull"], dtype=float)
    return float(np.ptp(h, axis=0).max())


# --------------------------------------------------------------------------- the exact truth
#: verify/certificate.py SCHEMA_ID, which the checker requires.
CERT_SCHEMA = "squeezeroll.certificate/2"


def _forge(hull, ops, start="any", mu=None):
    """A certificate for ``hull`` and ``ops`` whose evidence is exactly what the checker derives
    (its Hull, Checker basins, basin_of, _squeeze and Hull.roll): consistent by construction, so
    checking it judges only the hull and the plan itself in exact arithmetic."""
    h = checker.Hull(hull)
    vertices = [list(map(float, v)) for v in hull]
    text = json.dumps({"units": "um", "vertices": vertices}, separators=(",", ":"))
    judged = ["orients", "records"] + ["friction"] * (mu is not None)
    d = {"schema": CERT_SCHEMA, "generator": {}, "certified": True, "reasons": [], "certified_for": judged,
         "not_judged": [v for v in VERDICTS if v not in judged],
         "verdicts": {v: {"judged": v in judged, "holds": True if v in judged else None, "reasons": []} for v in VERDICTS},
         "plan": {"path": None, "sha256": None, "start": start, "operations": ops, "length": len(ops),
                  "paper_notation": make_plan_notation(ops)},
         "part": {"name": "forged", "hull": vertices, "vertices": vertices, "units": "um",
                  "sha256": hashlib.sha256(text.encode()).hexdigest()},
         "evidence": {"schema": "squeezeroll.evidence/1", "states": [h.label[k] for k in h.states], "basins": [],
                      "operations": [], "goal_states": [], "min_well_depth": 0.0,
                      "loads": {"thickness": 1.0, "density_kg_m3": 2329.0, "length_unit_m": 1e-6,
                                "outline": [list(range(len(hull)))]}},
         "replay": {"sets": [], "starts": h.K if start == "edges" else 2 * h.K + CertifyConfig().any_samples},
         "final_states": [], "jaw_error_margin": None, "mu_available": mu,
         "margin_required": None, "config": CertifyConfig(mu_available=mu).to_dict(), "rolls": [], "scene": {},
         "time_s": 0.0, "mechanical_symmetry_order": 2}
    ch = checker.Checker(d)
    d["margin_resolution"] = float(checker.records.resolution(h, 2).mid())
    d["dynamic"] = d["mu_required_dynamic"] = d["vertex_tolerance"] = d["vertex_tolerance_guaranteed"] = None
    d["wells"] = {"depths": [float(w.mid()) for w in ch.depths], "min_well_depth": 0.0}
    d["evidence"]["basins"] = [[float((lo - h.F[k]).mid()), float((hi - h.F[k]).mid())]
                               for (_, lo, hi), k in zip(ch.basins, h.states)]
    current, margin = ([("edge", k) for k in range(h.K)] if start == "edges" else None), None
    for op in ops:
        if op["op"] == "squeeze":
            after = set(range(ch.num_states)) if current is None else \
                {k if kind == "state" else ch._squeeze(k) for kind, k in current}
            d["evidence"]["operations"].append({"op": "squeeze"})
        else:
            entry, after = {"op": "roll", "x": op["x"], "from": []}, set()
            roll = {"operation": len(d["replay"]["sets"]) + 1, "x": op["x"], "per_state": []}
            for kind, idx in current:
                k0 = h.states[idx] if kind == "state" else idx
                Y, phases, need, _ = h.roll(k0, checker.Q(op["x"]))
                t, down, up = ch.basin_of(Y)
                down, up = float(down.mid()), float(up.mid())
                entry["from"].append({"from": idx if kind == "state" else h.label[idx], "phases": phases,
                                      "cell": [op["x"] - down, op["x"] + up], "end_state": t})
                top = float(max(need, key=lambda a: a.mid()).mid())
                roll["per_state"].append({"state": idx if kind == "state" else f"edge orientation {h.label[idx]}",
                                          "theta": float(h.theta[k0].mid()), "mu_required": top, "theta_worst": 0.0,
                                          "achievable": True, "mu_closed_form": top})
                margin = min(down, up) if margin is None else min(margin, down, up)
                after.add(t)
            d["evidence"]["operations"].append(entry)
            roll["mu_required"] = max(e["mu_required"] for e in roll["per_state"])
            d["rolls"].append(roll)
        current = [("state", s) for s in sorted(after)]
        d["replay"]["sets"].append(sorted(after))
    final = d["replay"]["sets"][-1] if ops else sorted(range(ch.num_states))
    d["final_states"], d["evidence"]["goal_states"], d["jaw_error_margin"] = final, list(final), margin
    d["goal_states"] = list(final)
    used = sorted({s for st in d["replay"]["sets"] for s in st} or range(ch.num_states))
    s = min(used, key=lambda s: d["wells"]["depths"][s])
    d["wells"].update(shallowest_depth=d["wells"]["depths"][s], state=s, label=h.label[h.states[s]],
                      relative_to_diameter=float((ch.depths[s] / ch.diameter).mid()),
                      shallow=bool(ch.depths[s] / ch.diameter < checker.SHALLOW_WELL_FRACTION))
    d["mu_required"] = max((r["mu_required"] for r in d["rolls"]), default=0.0)
    return d


def make_plan_notation(ops):
    """planner/plan.py paper_notation of JSON operations."""
    return ", ".join(op.notation() for op in map(operation_from_dict, ops)) or "(no operation)"


def _exact_truth(d):
    """(status, first line) of the plan of certificate ``d`` with evidence the checker derives for
    its hull: does the plan orient the exact hull, whatever the tool's evidence says?"""
    ops = [{k: v for k, v in op.items() if k != "cell"} for op in d["plan"]["operations"]]
    try:
        forged = _forge(d["part"]["hull"], ops, d["plan"]["start"], d["mu_available"])
    except (checker.Refuted, checker.Undecided) as exc:
        return 1, f"{type(exc).__name__}: {exc}"
    status, lines = _check(forged)
    assert status != 2, f"the forged certificate is malformed: {lines}"
    return status, lines[0]


# --------------------------------------------------------------------------- 1. agreement
def _agreement_problem(key, start, roll_set, mu, tally):
    """None when the checker's verdict on certify's certificate of this plan is the one required,
    else a line saying what went wrong.  ``tally`` counts the outcomes."""
    label = f"{key} start={start} rolls={roll_set} mu={mu}"
    try:
        d, c = _cert(key, start, roll_set, mu) if key[0] in SPECIAL else \
            _certify(key, _plan(key, start, roll_set), mu)
    except SqueezeRollError:  # no plan (with unreliable wells): nothing to check
        tally["no plan"] += 1
        return None
    try:
        status, lines = _check(d)
    except Exception as exc:  # noqa: BLE001 - a crash is a wrong verdict
        return f"{label}: the checker raised {type(exc).__name__}: {exc}"
    g = d["mechanical_symmetry_order"]
    if g > 2:
        tally["symmetric"] += 1
    if key[0] == "wells":
        tally["unreliable wells"] += 1
    if any(need and abs(mu - need) <= MU_GAP_REL * need for need in (c.mu_required, c.mu_required_dynamic)):
        tally["mu too near the need"] += 1
        return None
    need = max(c.mu_required or 0.0, c.mu_required_dynamic or 0.0)
    friction_only = not c.friction.holds and c.orients.holds and c.records.holds
    tally["certified" if c.certified else ("friction fails" if friction_only else "other failure")] += 1
    if status == 2:
        return f"{label}: the checker calls certify's certificate malformed: {lines[0][:300]}"
    if (status == 0) != c.certified:
        return f"{label}: certified={c.certified} ({c.reasons[:2]}), the checker says {lines[0][:300]}"
    if friction_only and not (lines[0].startswith("REFUTED") and "needs mu" in lines[0]):
        if not lines[0].startswith("REFUTED"):
            return f"{label}: friction fails (need {need:.6g} > {mu}), the checker says {lines[0][:300]}"
        # refuted first for another claim: a contact under gravity letting go, or a roll ending within
        # round-off of an edge orientation (the evidence's phases are off by a phase the balls prove
        # it enters)
        tally["friction fails: a contact lets go" if "lets go" in lines[0] else
              "friction fails, refuted first for another claim"] += 1
    tally["agree"] += 1
    return None


def _random_keys(indices):
    return [("random", n, i) for i in indices for n in range(3, 13)]


#: Parts certify treats as symmetric, or that are so exactly: regular polygons in floating point
#: (rational, so at most 2- or 4-fold exactly; certify's tolerance SYM_TOL makes them k-fold), on
#: a 1e-3 grid (symmetric only to ~1e-4 of their size: certify takes them as asymmetric, but the
#: even ones are centrally and the 4k-gons 4-fold symmetric exactly), squares, rectangles and combs.
SYMMETRIC_KEYS = [("regular", 3, 0.0), ("regular", 4, 0.0), ("regular", 5, 0.3), ("regular", 6, 0.0),
                  ("regular", 6, 0.3), ("regular", 8, 0.0), ("grid", 3, 1e-3), ("grid", 6, 1e-3), ("grid", 8, 1e-3),
                  ("grid", 12, 1e-3), ("given", "square", ((0, 0), (1, 0), (1, 1), (0, 1))),
                  ("given", "rectangle", ((0, 0), (3, 0), (3, 1), (0, 1))),
                  ("given", "comb", ((0, 0), (4, 0), (4, 1), (3, 2), (1, 2), (0, 1))),
                  ("given", "cross", ((0, 1), (1, 0), (2, 0), (3, 1), (3, 2), (2, 3), (1, 3), (0, 2)))]


def _run_agreement(keys, combos, tally):
    problems, count = [], 0
    for key in keys:
        for start, roll_set in combos:
            mu = MUS[(count + sum(map(ord, str(key)))) % len(MUS)]
            count += 1
            p = _agreement_problem(key, start, roll_set, mu, tally)
            if p:
                problems.append(p)
    return count, problems


@pytest.mark.slow
def test_agreement_on_random_and_bundled_parts():
    # Default subset: one random part of each n = 3..12 under two of the four conventions, and
    # every bundled part under one (25 plans; the slow test below has 1020).
    tally = Counter()
    count, problems = _run_agreement(_random_keys([0]), COMBOS[::2], tally)
    count_b, problems_b = _run_agreement([("bundled", b) for b in BUNDLED], COMBOS[:1], tally)
    count, problems = count + count_b, problems + problems_b
    print(f"\n{count} plans: {dict(tally)}")
    assert count >= 25
    assert tally["friction fails"] > 0 and tally["certified"] > 0  # the MUS straddle the needs
    assert not problems, "\n".join(problems)


def test_symmetric_parts_are_decided():
    # Symmetry is decided like every other claim: VERIFIED exactly when certify certified the plan
    # (an exact quarter or half turn in rationals, or certify's tolerance for 3-, 5- and 6-fold
    # floating-point polygons), never UNDECIDED for it.  The floating-point even polygons' opposite
    # edges, 1e-16 rad from parallel, are one edge orientation as in the model (checker.MERGE_RAD).
    tally = Counter()
    count, problems = _run_agreement(SYMMETRIC_KEYS, [("any", "exact"), ("edges", "exact")], tally)
    print(f"\n{count} plans: {dict(tally)}")
    assert not problems, "\n".join(problems)
    assert tally["symmetric"] >= 8 and tally["agree"] >= 18


WELL_KEYS = [("wells", ("bundled", "pentagon_fig6"))] + [("wells", ("random", n, 1)) for n in range(5, 10)]
GRAVITY_KEYS = [("gravity", ("bundled", b)) for b in BUNDLED]
SPEED_KEYS = [("speed", ("bundled", b)) for b in BUNDLED]


@pytest.mark.slow  # (the quick run mutates one certificate of each kind; test_agreement_on_1000_plans has them all)
def test_plans_with_unreliable_wells_and_needs_at_speed_agree():
    # Plans made with their shallow wells unreliable (the squeeze may end in a shallow well's
    # neighbours), certificates with a trajectory's need at speed and under gravity and adhesion:
    # VERIFIED exactly when certified.
    # (A few of each here; all of them, on four conventions, in test_agreement_on_1000_plans.)
    tally = Counter()
    count, problems = _run_agreement(WELL_KEYS[:3] + SPEED_KEYS[1::2] + GRAVITY_KEYS[3:4], [("any", "exact"), ("edges", "exact")], tally)
    print(f"\n{count} plans: {dict(tally)}")
    assert not problems, "\n".join(problems)
    assert tally["unreliable wells"] >= 5 and tally["agree"] >= 8 and tally["certified"] > 0


@pytest.mark.parametrize("key, order, how", [
    (("given", "square", ((0, 0), (1, 0), (1, 1), (0, 1))), 4, "exactly"),
    (("grid", 8, 1e-3), 4, "exactly"),  # (x, y) -> (-y, x) commutes with rounding to the grid
    (("grid", 6, 1e-3), 2, "exactly"),
    (("regular", 3, 0.0), 6, "within"),
    (("regular", 5, 0.3), 10, "within")])
def test_symmetry_is_exact_in_rationals_or_within_the_models_tolerance(key, order, how):
    # Truth: a quarter turn maps (x, y) to (-y, x), so a square and a grid-rounded octagon are
    # exactly 4-fold symmetric; by Niven's theorem no rational polygon is exactly 3-, 5- or
    # 6-fold, so those hold only within SYM_TOL.
    d, _ = _cert(key)
    assert d["mechanical_symmetry_order"] == order
    assert checker.Hull(d["part"]["hull"]).symmetric(order).startswith(how)
    status, lines = _check(d)
    assert status == 0, lines
    assert (f"{order}-fold symmetry of d, {how}" if order > 2 else "its pi twin") in "\n".join(lines), lines


def test_a_symmetry_the_part_does_not_have_is_refuted():
    # The 3 x 1 rectangle is 2-fold: a certificate claiming 4-fold (and a goal of 4 states) is false.
    d, _ = _cert(("given", "rectangle", ((0, 0), (3, 0), (3, 1), (0, 1))))
    assert d["mechanical_symmetry_order"] == 2
    d["mechanical_symmetry_order"] = 4
    status, lines = _check(d)
    assert status == 1 and lines[0].startswith("REFUTED"), lines
    # The grid hexagon is symmetric only to ~1e-4, beyond SYM_TOL: 6-fold is refuted in balls.
    with pytest.raises(checker.Refuted, match="not 6-fold symmetric"):
        checker.Hull(_cert(("grid", 6, 1e-3))[0]["part"]["hull"]).symmetric(6)


@pytest.mark.slow
def test_agreement_on_1000_plans():
    tally = Counter()
    keys = _random_keys(range(25)) + [("bundled", b) for b in BUNDLED] + SYMMETRIC_KEYS
    keys += [("wells", ("random", n, i)) for n in range(4, 13) for i in range(5)] + [("wells", ("bundled", "pentagon_fig6"))]
    keys += SPEED_KEYS + [("speed", ("random", n, 2)) for n in range(3, 13)]
    keys += GRAVITY_KEYS + [("gravity", ("random", n, 3)) for n in range(3, 13, 3)]
    count, problems = _run_agreement(keys, COMBOS, tally)
    print(f"\n{count} plans: {dict(tally)}")
    assert count >= 1000
    assert tally["friction fails"] > 0 and tally["certified"] > 0
    assert tally["mu too near the need"] <= count // 100
    assert tally["friction fails, refuted first for another claim"] <= count // 100
    assert not problems, f"{len(problems)} of {count}:\n" + "\n".join(problems[:40])


# --------------------------------------------------------------------------- 1b. tolerances
#: The judged class's share of the guaranteed etch bias: that is proven along the bias alone, cell
#: by cell, far beyond what one proof of a class with every error at once absorbs.
JOINT_BIAS = 0.04


@functools.lru_cache(maxsize=32)
def _tol_cert_cached(key, start, judged):
    """A plan certified with its guaranteed tolerances (certify's band replay and bisection) and, when
    ``judged``, with a judged class of a quarter of each guarantee (JOINT_BIAS of the etch bias) at a
    tenth of the jaw-error margin."""
    part, mech, scene = _part(key[1]) if key[0] == "wells" else _part(key)
    plan = make_plan(part, start=start, mech=mech, min_well_depth=_well_depth_of(key[1], mech)) if key[0] == "wells" \
        else _plan(key, start, "exact")
    config = CertifyConfig(mu_available=BASE_MU)
    if judged:
        tol = certify(plan, mech, config, scene=scene).tolerance
        config = CertifyConfig(mu_available=BASE_MU, vertex_tolerance=0.25 * tol["vertex_tolerance_guaranteed"] or None,
                               etch_bias=JOINT_BIAS * tol["etch_bias_guaranteed"] or None,
                               jaw_tilt_rad=0.25 * tol["jaw_tilt_guaranteed_rad"] or None,
                               jaw_error=0.1 * (certify(plan, mech, CertifyConfig(tolerances=False)).jaw_error_margin or 0.0))
    c = certify(plan, mech, config, scene=scene)
    return _roundtrip(c.to_dict()), c, plan, mech


def _tol_cert(key, start="any", judged=False):
    d, c, plan, mech = _tol_cert_cached(key, start, judged)
    return copy.deepcopy(d), c, plan, mech


def _tolerance_problem(key, start, judged, tally):
    d, c, _, _ = _tol_cert(key, start, judged)
    status, lines = _check(d)
    claims = [t for t in (d["vertex_tolerance_guaranteed"], d["vertex_tolerance"]["etch_bias_guaranteed"],
                          d["vertex_tolerance"]["jaw_tilt_guaranteed_rad"]) if t]
    tally["tolerances claimed"] += len(claims) + (d["vertex_tolerance"].get("checked", {}).get("verdict") == "proven")
    if (status == 0) != c.certified:
        return f"{key} {start} judged={judged}: certified={c.certified} ({c.reasons[:1]}), the checker says {lines[0][:300]}"
    if status == 0:
        tally["verified"] += 1
        proven = sum("the band replay re-run in balls" in line for line in lines)
        if proven != len(claims) + (d["vertex_tolerance"].get("checked", {}).get("verdict") == "proven"):
            return f"{key} {start}: {proven} tolerances re-proven of {len(claims)} claimed: {lines}"
    return None


#: (part key, judged) of the quick run's tolerance certificate (the slow run has 50 more).
TOL_QUICK = [(("random", 12, 0), True)]


def test_guaranteed_tolerances_are_re_proven():
    # certify's guarantees (vertex error, etch bias, jaw tilt) and a judged class of half of each with
    # a jaw error: the checker's own band replay in balls proves each at its bound (the truth:
    # certify's band replay proved them there), and VERIFIED exactly when certified.
    tally, problems = Counter(), []
    for key, judged in TOL_QUICK:
        p = _tolerance_problem(key, "any", judged, tally)
        problems += [p] if p else []
    assert not problems, "\n".join(problems)
    assert tally["verified"] == 1 and tally["tolerances claimed"] == 4  # three guarantees and the judged class


@pytest.mark.slow
def test_guaranteed_tolerances_are_re_proven_on_many_plans():
    tally, problems = Counter(), []
    keys = [("bundled", b) for b in BUNDLED] + [("random", n, i) for n in range(3, 13) for i in range(2)]
    for key in keys:
        for start in STARTS:
            for judged in (False, True) if key[0] == "bundled" else (False,):
                p = _tolerance_problem(key, start, judged, tally)
                problems += [p] if p else []
    for start in STARTS:  # with unreliable wells
        p = _tolerance_problem(("wells", ("bundled", "pentagon_fig6")), start, False, tally)
        problems += [p] if p else []
    print(f"\n{dict(tally)}")
    assert not problems, "\n".join(problems)
    assert tally["verified"] >= 40


def _proven_by_certify(plan, mech, bound):
    """Whether certify's band replay (planner/band_replay.py) proves ``bound`` (a ToleranceClass dict)."""
    rep = replay(mech, plan.operations, start_orientations(mech, plan.start), plan.min_well_depth)
    return prove_class(mech, plan, rep, ToleranceClass(**bound)).proven


def _mutants_tolerance(d, plan, mech):
    """(label, mutant, expect): each guarantee scaled (refused exactly when certify's own band replay
    does not prove the scaled class), its pose band moved, its records made inconsistent or deleted."""
    tol, out = d["vertex_tolerance"], []
    classes = {"vertex_tolerance_guaranteed": ("vertex_error", {"jaw_error": tol["jaw_error"]}),
               "etch_bias_guaranteed": ("etch_bias", tol["etch_bias"]["with"]),
               "jaw_tilt_guaranteed_rad": ("jaw_tilt_rad", tol["jaw_tilt"]["with"])}
    for key, (axis, base) in classes.items():
        value = tol[key]
        if not value:
            continue
        node = {"vertex_tolerance_guaranteed": None, "etch_bias_guaranteed": "etch_bias", "jaw_tilt_guaranteed_rad": "jaw_tilt"}[key]

        def scaled(c, key=key, node=node, f=1.0):
            c["vertex_tolerance"][key] *= f
            if node is None:
                c["vertex_tolerance_guaranteed"] *= f
            else:
                c["vertex_tolerance"][node]["guaranteed"] *= f
        for f in (1.5, 3.0):
            bound = {**{k: 0.0 for k in ("vertex_error", "etch_bias", "jaw_tilt_rad", "jaw_error")}, **base, axis: value * f}
            expect = REFUSE if not _proven_by_certify(plan, mech, bound) else None
            if expect:  # (a class certify also proves is no false claim)
                out.append((f"{key} x {f}", _edited(d, lambda c, s=scaled, f=f: s(c, f=f)), expect))
        pose = ("vertex_tolerance", "pose_within_rad") if node is None else ("vertex_tolerance", node, "pose_within_rad")

        def moved(c, pose=pose):  # (1e-6 rad: 1000 x the checker's agreement, checker.POSE_AGREE_RAD)
            parent = functools.reduce(lambda n, k: n[k], pose[:-1], c)
            parent[pose[-1]] += 1e-6
        out += [(f"{key}: its pose band + 1e-6 rad", _edited(d, moved), REFUSE),
                (f"{key}: its pose band deleted", _edited(d, _delete(pose)), MALFORMED),
                (f"{key}: no pose band", _edited(d, lambda c, pose=pose: functools.reduce(lambda n, k: n[k], pose[:-1], c).update(
                    {pose[-1]: None})), REFUSE),
                (f"{key} edited alone", _edited(d, lambda c, key=key: c["vertex_tolerance"].update({key: 2 * c["vertex_tolerance"][key]})), REFUSE)]
    out += [("vertex_tolerance_guaranteed (top level) doubled", _edited(d, lambda c: c.update(
        vertex_tolerance_guaranteed=2 * c["vertex_tolerance_guaranteed"] + 1.0)), REFUSE),
            ("jaw_error NaN", _edited(d, lambda c: c["vertex_tolerance"].update(jaw_error=math.nan)), REFUSE)]
    if tol.get("checked", {}).get("verdict") == "proven":
        for axis in ("vertex_error", "etch_bias", "jaw_tilt_rad", "jaw_error"):
            bound = {**{k: tol["checked"][k] for k in ("vertex_error", "etch_bias", "jaw_tilt_rad", "jaw_error")}}
            bound[axis] = 3.0 * bound[axis] + (0.0 if bound[axis] else 1e-3 * _size(d))
            if not _proven_by_certify(plan, mech, bound):
                out.append((f"judged class: {axis} raised to {bound[axis]:.3g}",
                            _edited(d, lambda c, b=bound: c["vertex_tolerance"]["checked"].update(b)), REFUSE))
    out += [(f"field {'.'.join(p)} deleted", _edited(d, _delete(p)), MALFORMED)
            for p in (("vertex_tolerance",), ("vertex_tolerance", "jaw_error"), ("vertex_tolerance", "etch_bias"),
                      ("vertex_tolerance", "jaw_tilt"), ("vertex_tolerance_guaranteed",))]
    return out


def _run_tolerance_mutants(bases):
    count, problems = 0, []
    for key, start, judged in bases:
        d, c, plan, mech = _tol_cert(key, start, judged)
        assert c.certified and _check(d)[0] == 0, f"base {key} {start}: not a certified, verified certificate"
        for label, mutant, expect in _mutants_tolerance(d, plan, mech):
            count += 1
            p = _wrong(f"[tolerance] {key} {start}: {label}", mutant, expect)
            problems += [p] if p else []
    return count, problems


def test_tolerance_mutants_are_refused():
    count, problems = _run_tolerance_mutants([(("random", 12, 0), "any", True)])
    assert count >= 15
    assert not problems, f"{len(problems)} of {count}:\n" + "\n".join(problems)


@pytest.mark.slow
def test_tolerance_mutants_are_refused_on_every_base():
    bases = [(("bundled", b), s, j) for b in ("pentagon_fig6", "triangle", "comb_drive_L") for s in STARTS for j in (False, True)]
    count, problems = _run_tolerance_mutants(bases + [(("wells", ("bundled", "pentagon_fig6")), "any", False)])
    print(f"\n{count} tolerance mutants")
    assert not problems, f"{len(problems)} of {count}:\n" + "\n".join(problems[:40])


# --------------------------------------------------------------------------- 2. mutants
REFUSE, MALFORMED, FRICTION = "refuse", "malformed", "friction"


def _ops(d):
    return d["plan"]["operations"], d["evidence"]["operations"]


def _rolls(d):
    return [i for i, op in enumerate(d["plan"]["operations"]) if op["op"] == "roll"]


def _set_x(d, i, x):
    """The roll at operation i by x, in the plan and in the evidence alike."""
    d["plan"]["operations"][i]["x"] = x
    d["evidence"]["operations"][i]["x"] = x
    return d


def _with_mu(c, mu):
    """mu_available set alike at the top level and in the config (its one source), as a careful tamperer would."""
    c["mu_available"] = c["config"]["mu_available"] = mu


def _edited(d, edit):
    out = copy.deepcopy(d)
    edit(out)
    return out


def _delete(path):
    def edit(d):
        node = d
        for k in path[:-1]:
            node = node[k]
        del node[path[-1]]
    return edit


def _mutants_x(d):
    X = _x_rev(d)
    out = []
    for i in _rolls(d):
        x = d["plan"]["operations"][i]["x"]
        for e in d["evidence"]["operations"][i]["from"][:2]:
            lo, hi = e["cell"]
            out += [(f"op {i + 1}: x into the cell above", _set_x(copy.deepcopy(d), i, hi + 1e-3 * X), REFUSE),
                    (f"op {i + 1}: x into the cell below", _set_x(copy.deepcopy(d), i, lo - 1e-3 * X), REFUSE),
                    (f"op {i + 1}: x onto the upper threshold", _set_x(copy.deepcopy(d), i, hi), REFUSE),
                    (f"op {i + 1}: x onto the lower threshold", _set_x(copy.deepcopy(d), i, lo), REFUSE),
                    (f"op {i + 1}: x one ulp past the upper threshold",
                     _set_x(copy.deepcopy(d), i, math.nextafter(hi, math.inf)), REFUSE)]
        out += [(f"op {i + 1}: x negated", _set_x(copy.deepcopy(d), i, -x), REFUSE),
                (f"op {i + 1}: x + X_rev/2 (the pi twin)", _set_x(copy.deepcopy(d), i, x + X / 2), REFUSE),
                (f"op {i + 1}: x changed in the plan only",
                 _edited(d, lambda c, i=i, x=x: c["plan"]["operations"][i].update(x=x * (1 + 1e-12))), REFUSE)]
    return out


def _mutants_operations(d):
    """Plan operations dropped, duplicated, swapped while the evidence is left alone."""
    n = len(d["plan"]["operations"])
    out = []
    for j in range(n):
        out.append((f"op {j + 1} dropped from the plan",
                    _edited(d, lambda c, j=j: c["plan"]["operations"].pop(j)), REFUSE))
        out.append((f"op {j + 1} duplicated in the plan",
                    _edited(d, lambda c, j=j: c["plan"]["operations"].insert(j, copy.deepcopy(c["plan"]["operations"][j]))),
                    REFUSE))
    for j in range(n - 1):
        def swap(c, j=j):
            ops = c["plan"]["operations"]
            ops[j], ops[j + 1] = ops[j + 1], ops[j]
        if d["plan"]["operations"][j] != d["plan"]["operations"][j + 1]:
            out.append((f"ops {j + 1} and {j + 2} swapped in the plan", _edited(d, swap), REFUSE))
    return out


def _consistent_operation_edits(d, which=None):
    """(label, new operation list, edit) with plan, evidence and replay sets edited alike."""
    n = len(d["plan"]["operations"])
    edits = []
    for j in range(n):
        edits.append((f"op {j + 1} dropped everywhere", lambda L, j=j: L.pop(j)))
        edits.append((f"op {j + 1} duplicated everywhere", lambda L, j=j: L.insert(j, copy.deepcopy(L[j]))))
    for j in range(n - 1):
        def swap(L, j=j):
            L[j], L[j + 1] = L[j + 1], L[j]
        edits.append((f"ops {j + 1} and {j + 2} swapped everywhere", swap))
    if which is not None:
        edits = [e for e in edits if which(e[0])]
    out = []
    for label, edit in edits:
        c = copy.deepcopy(d)
        for L in (c["plan"]["operations"], c["evidence"]["operations"], c["replay"]["sets"]):
            edit(L)
        out.append((label, c))
    return out


def _mutants_evidence(d):
    X, m = _x_rev(d), len(d["evidence"]["states"])
    out = []
    for i in _rolls(d):
        entries = d["evidence"]["operations"][i]["from"]
        for j in sorted({0, len(entries) - 1}):
            at = f"op {i + 1} from {entries[j]['from']}"

            def ev(c, i=i, j=j):
                return c["evidence"]["operations"][i]["from"][j]
            other = entries[(j + 1) % len(entries)]["from"]
            out += [
                (f"{at}: end_state changed", _edited(d, lambda c, ev=ev: ev(c).update(end_state=(ev(c)["end_state"] + 1) % m)), REFUSE),
                (f"{at}: end_state changed to its twin",
                 _edited(d, lambda c, ev=ev: ev(c).update(end_state=(ev(c)["end_state"] + m // 2) % m)), REFUSE),
                (f"{at}: last phase dropped", _edited(d, lambda c, ev=ev: ev(c)["phases"].pop()), REFUSE),
                (f"{at}: a phase appended", _edited(d, lambda c, ev=ev: ev(c)["phases"].append(ev(c)["phases"][-1])), REFUSE),
                (f"{at}: first phase's contacts swapped", _edited(d, lambda c, ev=ev: ev(c)["phases"][0].reverse()), REFUSE),
                (f"{at}: cell's lower end moved", _edited(d, lambda c, ev=ev: ev(c)["cell"].__setitem__(0, ev(c)["cell"][0] - EDIT_REL * X)), REFUSE),
                (f"{at}: cell's upper end moved", _edited(d, lambda c, ev=ev: ev(c)["cell"].__setitem__(1, ev(c)["cell"][1] + EDIT_REL * X)), REFUSE),
            ]
            if other != entries[j]["from"]:
                out.append((f"{at}: from label changed", _edited(d, lambda c, ev=ev, e=other: ev(c).update({"from": e})), REFUSE))
        out.append((f"op {i + 1}: one orientation's entry dropped",
                    _edited(d, lambda c, i=i: c["evidence"]["operations"][i]["from"].pop()), REFUSE))
    for s in sorted({0, m - 1}):
        out += [(f"basin {s}: lower end moved", _edited(d, lambda c, s=s: c["evidence"]["basins"][s].__setitem__(0, c["evidence"]["basins"][s][0] - EDIT_REL * X)), REFUSE),
                (f"basin {s}: upper end moved", _edited(d, lambda c, s=s: c["evidence"]["basins"][s].__setitem__(1, c["evidence"]["basins"][s][1] + EDIT_REL * X)), REFUSE)]
    out += [("basins: one appended", _edited(d, lambda c: c["evidence"]["basins"].append([-1.0, 1.0])), REFUSE),
            ("states: two swapped", _edited(d, lambda c: c["evidence"]["states"].__setitem__(
                slice(0, 2), c["evidence"]["states"][1::-1])), REFUSE),
            ("states: a jaw changed", _edited(d, lambda c: c["evidence"]["states"][0].__setitem__(1, 1 - c["evidence"]["states"][0][1])), REFUSE),
            ("states: the last one dropped", _edited(d, lambda c: c["evidence"]["states"].pop()), REFUSE),
            ("states: one appended", _edited(d, lambda c: c["evidence"]["states"].append([0, 1])), REFUSE)]
    return out


def _mutants_sets(d):
    m = len(d["evidence"]["states"])
    final = d["final_states"]
    other = sorted({(s + 1) % m for s in final})
    out = []
    for j, s in enumerate(d["replay"]["sets"]):
        if len(s) > 1:
            out.append((f"replay set {j + 1}: a state dropped", _edited(d, lambda c, j=j: c["replay"]["sets"][j].pop()), REFUSE))
        missing = sorted(set(range(m)) - set(s))
        if missing:
            out.append((f"replay set {j + 1}: a state added",
                        _edited(d, lambda c, j=j, a=missing[0]: c["replay"]["sets"].__setitem__(j, sorted(c["replay"]["sets"][j] + [a]))),
                        REFUSE))
    out += [("final_states: another class", _edited(d, lambda c: c.update(final_states=other)), REFUSE),
            ("goal_states: another class", _edited(d, lambda c: c["evidence"].update(goal_states=other)), REFUSE),
            ("final, goal and last replay set: another class",
             _edited(d, lambda c: (c.update(final_states=other), c["evidence"].update(goal_states=other),
                                   c["replay"]["sets"].__setitem__(-1, other))), REFUSE),
            ("final_states: one state only", _edited(d, lambda c: c.update(final_states=final[:1])), REFUSE),
            ("goal_states: all states", _edited(d, lambda c: c["evidence"].update(goal_states=list(range(m)))), REFUSE)]
    return out


def _mutants_claims(d):
    X = _x_rev(d)
    out = []
    need = d["mu_required"] or 0.0  # certify's (Drake) need of the whole plan
    if need > 0:
        # certify's need is the Drake bound, >= the exact need up to ~1e-6: 1e-3 below is below both.
        for f in (1 - 1e-3, 0.5):
            out.append((f"mu_available = {f:g} x the need", _edited(d, lambda c, f=f: _with_mu(c, need * f)), FRICTION))
        out.append(("mu_available = 0", _edited(d, lambda c: _with_mu(c, 0.0)), MALFORMED))
        out.append(("mu_available < 0", _edited(d, lambda c: _with_mu(c, -1.0)), MALFORMED))
        out.append(("mu_available lowered at the top level only", _edited(d, lambda c: c.update(mu_available=need / 2)), REFUSE))
    margin = d["jaw_error_margin"]
    if margin is not None:
        for label, value in (("x (1 + 1e-6)", margin * (1 + EDIT_REL)), ("x 2", 2 * margin),
                             ("+ 1e-6 X_rev", margin + EDIT_REL * X), ("inf", math.inf)):
            out.append((f"jaw_error_margin {label}", _edited(d, lambda c, v=value: c.update(jaw_error_margin=v)), REFUSE))
        out.append(("margin_required above the margin", _edited(d, lambda c: c.update(margin_required=margin * 1.01)), REFUSE))
    if d["plan"]["start"] == "edges" and d["plan"]["operations"] and d["plan"]["operations"][0]["op"] == "roll":
        out.append(("start edges -> any before a first roll", _edited(d, lambda c: c["plan"].update(start="any")), REFUSE))
    return out


def _moved_hull(d, i, rel, angle):
    s = _size(d)

    def edit(c):
        v = c["part"]["hull"][i]
        v[0] += rel * s * math.cos(angle)
        v[1] += rel * s * math.sin(angle)
    return _edited(d, edit)


def _mutants_hull(d, rels=(1e-6, 1e-3)):
    n = len(d["part"]["hull"])
    out = []
    for rel in rels:
        for i in range(n):
            for angle in (0.3, 0.3 + math.pi / 2, 0.3 + math.pi):
                out.append((f"hull vertex {i} moved by {rel:g} of the size at {angle:.2f} rad",
                            _moved_hull(d, i, rel, angle), REFUSE))
    hull = d["part"]["hull"]
    centroid = np.mean(np.asarray(hull, dtype=float), axis=0).tolist()
    out += [("hull clockwise", _edited(d, lambda c: c["part"].update(hull=[hull[0]] + hull[:0:-1])), REFUSE),
            ("hull non-convex: a vertex pulled to the centroid",
             _edited(d, lambda c: c["part"]["hull"].__setitem__(2, centroid)), REFUSE),
            ("hull: a vertex duplicated", _edited(d, lambda c: c["part"]["hull"].insert(2, list(hull[2]))), REFUSE),
            ("hull: an edge's midpoint inserted",
             _edited(d, lambda c: c["part"]["hull"].insert(2, [(hull[1][0] + hull[2][0]) / 2, (hull[1][1] + hull[2][1]) / 2])), REFUSE),
            ("hull: numbering starts at vertex 1", _edited(d, lambda c: c["part"].update(hull=hull[1:] + hull[:1])), REFUSE),
            ("hull: a vertex dropped", _edited(d, lambda c: c["part"]["hull"].pop(1)), REFUSE),
            ("hull: two vertices", _edited(d, lambda c: c["part"].update(hull=hull[:2])), REFUSE)]
    return out


def _mutants_nonfinite(d):
    """Infinities and NaNs (which Python's json reads and writes) in x, the hull and the numbers
    the certificate claims."""
    out = []
    if d["jaw_error_margin"] is not None:
        out.append(("jaw_error_margin NaN", _edited(d, lambda c: c.update(jaw_error_margin=math.nan)), REFUSE))
    for i in _rolls(d)[:1]:
        out.append((f"op {i + 1}: a cell's upper end NaN",
                    _edited(d, lambda c, i=i: c["evidence"]["operations"][i]["from"][0]["cell"].__setitem__(1, math.nan)), REFUSE))
    out.append(("basin 0: NaN", _edited(d, lambda c: c["evidence"]["basins"][0].__setitem__(0, math.nan)), REFUSE))
    for i in _rolls(d)[:1]:
        for v in (math.inf, -math.inf, math.nan):
            out.append((f"op {i + 1}: x = {v}", _set_x(copy.deepcopy(d), i, v), REFUSE))
    for v in (math.inf, math.nan):
        out.append((f"hull coordinate {v}", _edited(d, lambda c, v=v: c["part"]["hull"][1].__setitem__(0, v)), REFUSE))
    return out


def _required_paths(d):
    """Paths of the fields the checker reads and cannot do without."""
    paths = [("schema",), ("evidence",), ("plan",), ("plan", "operations"), ("plan", "start"), ("part",), ("part", "hull"),
             ("evidence", "states"), ("evidence", "basins"), ("evidence", "operations"), ("evidence", "goal_states"),
             ("final_states",), ("replay",), ("replay", "sets")]
    rolls = _rolls(d)
    if rolls:
        i = rolls[0]
        paths += [("jaw_error_margin",), ("plan", "operations", i, "x"), ("plan", "operations", i, "op"),
                  ("evidence", "operations", i, "from")]
        paths += [("evidence", "operations", i, "from", 0, k) for k in ("from", "phases", "cell", "end_state")]
    return paths


def _mutants_deleted(d):
    out = [(f"field {'.'.join(map(str, p))} deleted", _edited(d, _delete(p)), MALFORMED) for p in _required_paths(d)]
    for i in _rolls(d)[:1]:
        out.append((f"evidence operation {i + 1}'s x deleted", _edited(d, _delete(("evidence", "operations", i, "x"))), REFUSE))
    out += [("certificate empty", {}, MALFORMED), ("certificate a list", [d], MALFORMED),
            ("schema of another version", _edited(d, lambda c: c.update(schema="squeezeroll.certificate/1")), MALFORMED), ("hull null", _edited(d, lambda c: c["part"].update(hull=None)), MALFORMED)]
    return out


def _mutants_incomplete_evidence(d):
    """Evidence cut short or contradicting the plan where the checker needs no number from it."""
    out = [("basins: the last one dropped", _edited(d, lambda c: c["evidence"]["basins"].pop()), REFUSE),
           ("basins: all dropped", _edited(d, lambda c: c["evidence"].update(basins=[])), REFUSE)]
    for j, op in enumerate(d["plan"]["operations"]):
        if op["op"] == "squeeze":
            out.append((f"op {j + 1}: the evidence of the squeeze says roll",
                        _edited(d, lambda c, j=j: c["evidence"]["operations"].__setitem__(j, {"op": "roll", "x": 1.0, "from": []})),
                        REFUSE))
    return out


def _reliable_sets(d):
    """The sets of certificate d's plan replayed by planner/replay.py with every well reliable."""
    mech = Mechanics(np.asarray(d["part"]["hull"], dtype=float))
    ops = [Squeeze() if op["op"] == "squeeze" else Roll(x=op["x"]) for op in d["plan"]["operations"]]
    return [list(map(int, st)) for st in replay(mech, ops, start_orientations(mech, d["plan"]["start"])).sets]


def _mutants_wells(d):
    """The wells: every state's depth, the shallowest the plan relies on, the least depth."""
    X, wells = _x_rev(d), d["wells"]
    out = [(f"well depth of state {s} moved", _edited(d, lambda c, s=s: c["wells"]["depths"].__setitem__(
        s, c["wells"]["depths"][s] + EDIT_REL * X)), REFUSE) for s in range(len(wells["depths"]))]
    out += [("shallowest well moved", _edited(d, lambda c: c["wells"].update(shallowest_depth=wells["shallowest_depth"] * (1 + EDIT_REL))), REFUSE),
            ("a well depth dropped", _edited(d, lambda c: c["wells"]["depths"].pop()), REFUSE),
            ("least well depth above every well", _edited(d, lambda c: (c["evidence"].update(min_well_depth=10 * X), c["wells"].update(min_well_depth=10 * X))), REFUSE),
            ("least well depth negative", _edited(d, lambda c: (c["evidence"].update(min_well_depth=-1.0), c["wells"].update(min_well_depth=-1.0))), REFUSE),
            ("least well depth edited in the evidence only", _edited(d, lambda c: c["evidence"].update(min_well_depth=wells["min_well_depth"] + 1e-3)), REFUSE)]
    if wells["min_well_depth"] and _reliable_sets(d) != d["replay"]["sets"]:  # replayed as reliable, the sets are wrong
        out.append(("least well depth 0 (wells taken as reliable)",
                    _edited(d, lambda c: (c["evidence"].update(min_well_depth=0.0), c["wells"].update(min_well_depth=0.0))), REFUSE))
    out += [(f"field {'.'.join(p)} deleted", _edited(d, _delete(p)), MALFORMED)
            for p in (("wells",), ("wells", "depths"), ("wells", "shallowest_depth"), ("evidence", "min_well_depth"))]
    return out


def _mutants_speed(d):
    """The need at speed: every recorded landing's travel, speed and needs, the inertias, the totals."""
    if d["dynamic"] is None:
        return [("a need at speed claimed without its record", _edited(d, lambda c: c.update(mu_required_dynamic=1.0)), MALFORMED)]
    X, out = _x_rev(d), []
    for r, roll in enumerate(d["dynamic"]["rolls"]):
        def rec(c, r=r):
            return c["dynamic"]["rolls"][r]
        for j, _ in enumerate(roll["landing_speeds"]):
            for k, what in enumerate(("travel", "speed", "need (physical)", "need (simulated)")):
                out.append((f"roll {r}: landing {j}'s {what} x (1 + 1e-6)", _edited(d, lambda c, rec=rec, j=j, k=k: rec(c)["landing_speeds"][j].__setitem__(
                    k, rec(c)["landing_speeds"][j][k] * (1 + EDIT_REL) + (EDIT_REL * X if k == 0 else 0.0))), REFUSE))
            out.append((f"roll {r}: landing {j} dropped", _edited(d, lambda c, rec=rec, j=j: rec(c)["landing_speeds"].pop(j)), REFUSE))
        if roll["landing_speeds"]:
            out.append((f"roll {r}: peak speed below a landing's", _edited(d, lambda c, rec=rec: rec(c).update(
                peak_speed=0.5 * min(v for _, v, *_ in rec(c)["landing_speeds"]))), REFUSE))
        for key in ("mu_physical", "mu_simulated"):
            out.append((f"roll {r}: {key} x (1 + 1e-6)", _edited(d, lambda c, rec=rec, key=key: rec(c).update({key: rec(c)[key] * (1 + EDIT_REL)})), REFUSE))
        out.append((f"roll {r}: landing_speeds deleted", _edited(d, _delete(("dynamic", "rolls", r, "landing_speeds"))), MALFORMED))
    for which in ("physical", "simulated"):
        for key in ("mass_kg", "jaw_mass_kg", "preload_N", "landing_time_s", "length_unit_m"):
            # The real part's landing adds only ~2e-8 of the need (the jaw's mass ~3e-14 per doubling),
            # so a small edit moves it by less than the round-off the checker allows (verify/checker_friction.py NEED_REL).
            f = 1000 if key == "jaw_mass_kg" else 2
            out.append((f"{which} {key} x {f}", _edited(d, lambda c, w=which, k=key, f=f: c["dynamic"]["inertia"][w].update(
                {k: c["dynamic"]["inertia"][w][k] * f})), REFUSE))
        out.append((f"{which} centre of mass moved", _edited(d, lambda c, w=which: c["dynamic"]["inertia"][w]["com_P"].__setitem__(
            0, c["dynamic"]["inertia"][w]["com_P"][0] + 0.1 * _size(d))), REFUSE))
    need = d["mu_required_dynamic"]
    static = max(e["mu_closed_form"] for r in d["rolls"] for e in r["per_state"])
    out += [("mu_required_dynamic x (1 + 1e-6)", _edited(d, lambda c: (c.update(mu_required_dynamic=need * (1 + EDIT_REL)),
                                                                        c["dynamic"].update(mu_dynamic=need * (1 + EDIT_REL)))), REFUSE),
            ("mu_required_dynamic edited alone", _edited(d, lambda c: c.update(mu_required_dynamic=need * 0.99)), REFUSE),
            ("mu_available between the static need and the need at speed",
             _edited(d, lambda c: _with_mu(c, 0.5 * (static + need))), REFUSE),
            ("a roll's record dropped", _edited(d, lambda c: c["dynamic"]["rolls"].pop()), REFUSE)]
    out += [(f"field {'.'.join(p)} deleted", _edited(d, _delete(p)), MALFORMED)
            for p in (("dynamic",), ("dynamic", "rolls"), ("dynamic", "inertia"), ("mu_required_dynamic",))]
    return out


def _mutants_loads(d):
    """Under gravity and adhesion: the mass, the loads and mu edited so that the need over a whole
    phase exceeds mu or a contact lets go (the closed form of the two unique contact forces)."""
    if not d["config"]["friction"]["adhesion_N"] and not any(d["config"]["friction"]["gravity"]):
        return []
    need, loads, friction = d["mu_required"], d["evidence"]["loads"], d["config"]["friction"]  # (Drake's need)
    h = np.asarray(d["part"]["hull"], dtype=float)
    area = 0.5 * abs(np.sum(h[:, 0] * np.roll(h[:, 1], -1) - np.roll(h[:, 0], -1) * h[:, 1]))
    weight_N = loads["density_kg_m3"] * loads["thickness"] * area * loads["length_unit_m"] ** 4 * abs(friction["gravity"][1])
    f = 10 * (friction["preload_N"] + friction["adhesion_N"]) / weight_N  # then m g is 10 x the grip and the pull-in
    return [(f"density x {f:.3g} (m g 10 x the preload and adhesion: the upper contact lets go)",
             _edited(d, lambda c: c["evidence"]["loads"].update(density_kg_m3=f * loads["density_kg_m3"])), REFUSE),
            ("thickness negative", _edited(d, lambda c: c["evidence"]["loads"].update(thickness=-1.0)), REFUSE),
            (f"gravity x {f:.3g}", _edited(d, lambda c: c["config"]["friction"].update(gravity=[f * g for g in friction["gravity"]])), REFUSE),
            ("mu_available 1e-3 below the need", _edited(d, lambda c: _with_mu(c, need * (1 - 1e-3))), FRICTION),
            ("mu_available half the need", _edited(d, lambda c: _with_mu(c, need * 0.5)), FRICTION)] + \
        [(f"field {'.'.join(p)} deleted", _edited(d, _delete(p)), MALFORMED)
         for p in (("evidence", "loads"), ("evidence", "loads", "thickness"), ("config", "friction", "gravity"))]


def _mutants_symmetry(d):
    """The symmetry order claimed: doubled, halved, 3, 1, 0, deleted."""
    g = d["mechanical_symmetry_order"]
    out = [(f"mechanical_symmetry_order {v}", _edited(d, lambda c, v=v: c.update(mechanical_symmetry_order=v)), REFUSE)
           for v in sorted({2 * g, g // 2, 3, 1, 0} - {g})]
    return out + [("mechanical_symmetry_order deleted", _edited(d, _delete(("mechanical_symmetry_order",))), MALFORMED)]


MUTANT_FAMILIES = {
    "loads": _mutants_loads,
    "wells": _mutants_wells,
    "speed": _mutants_speed,
    "symmetry": _mutants_symmetry,
    "incomplete-evidence": _mutants_incomplete_evidence,
    "x": _mutants_x,
    "operations": _mutants_operations,
    "evidence": _mutants_evidence,
    "sets": _mutants_sets,
    "claims": _mutants_claims,
    "hull": _mutants_hull,
    "nonfinite": _mutants_nonfinite,
    "deleted": _mutants_deleted,
}

#: (part key, start) of the certified certificates mutated (roll set exact, mu BASE_MU).
BASES_DEFAULT = [(("bundled", "trapezoid"), "any"), (("random", 8, 0), "edges"), (("wells", ("bundled", "pentagon_fig6")), "any"),
                 (("speed", ("bundled", "trapezoid")), "any"), (("gravity", ("bundled", "trapezoid")), "any")]
BASES_SLOW = BASES_DEFAULT + [(("bundled", "trapezoid"), "edges"), (("bundled", "pentagon_fig6"), "any"),
                              (("bundled", "comb_drive_L"), "edges"), (("bundled", "rectangle"), "any"),
                              (("bundled", "triangle"), "edges"), (("random", 8, 0), "any"),
                              (("random", 12, 1), "edges"), (("random", 9, 0), "any"), (("random", 11, 0), "edges"),
                              (("wells", ("bundled", "pentagon_fig6")), "edges"), (("wells", ("random", 9, 1)), "any"),
                              (("speed", ("bundled", "pentagon_fig6")), "edges"), (("speed", ("bundled", "triangle")), "any"),
                              (("gravity", ("bundled", "pentagon_fig6")), "edges"), (("gravity", ("random", 7, 3)), "any")]
#: Symmetric certified parts (the square and the grid octagon exactly 4-fold, the float triangle
#: 6-fold within SYM_TOL) for the families whose mutants stay false on them.
BASES_SYMMETRIC = [(("given", "square", ((0, 0), (1, 0), (1, 1), (0, 1))), "any"), (("grid", 8, 1e-3), "edges"),
                   (("regular", 3, 0.0), "any")]
SYMMETRIC_FAMILIES = ("symmetry", "hull", "x", "wells", "claims")


def _base(key, start):
    d, c = _cert(key, start, "exact", BASE_MU)
    assert c.certified and _check(d)[0] == 0, f"base {key} {start} is not a certified, verified certificate"
    return d


def _wrong(label, mutant, expect):
    """None when the checker's answer on ``mutant`` is what ``expect`` requires, else a line."""
    try:
        status, lines = _check(mutant)
    except Exception as exc:  # noqa: BLE001 - a crash is a wrong answer
        return f"{label}: the checker raised {type(exc).__name__}: {exc}"
    first = lines[0][:240]
    if expect == MALFORMED and status != 2:
        return f"{label}: expected malformed (2), got {status}: {first}"
    if expect == FRICTION and not (status == 1 and lines[0].startswith("REFUTED") and "needs mu" in lines[0]):
        return f"{label}: expected REFUTED naming 'needs mu', got {status}: {first}"
    if status not in (1, 2):
        return f"{label}: expected refused, got {status}: {first}"
    return None


def _run_mutants(bases, families):
    count, problems = 0, []
    for key, start in bases:
        d = _base(key, start)
        for fam in families:
            for label, mutant, expect in MUTANT_FAMILIES[fam](d):
                count += 1
                p = _wrong(f"[{fam}] {key} {start}: {label}", mutant, expect)
                if p:
                    problems.append(p)
    return count, problems


@pytest.mark.parametrize("family", sorted(MUTANT_FAMILIES))
def test_mutants_are_refused(family):
    count, problems = _run_mutants(BASES_DEFAULT, [family])
    assert count > 0
    assert not problems, f"{len(problems)} of {count}:\n" + "\n".join(problems)


def test_mutants_of_symmetric_parts_are_refused():
    count, problems = _run_mutants(BASES_SYMMETRIC, SYMMETRIC_FAMILIES)
    assert count > 50
    assert not problems, f"{len(problems)} of {count}:\n" + "\n".join(problems)


@pytest.mark.slow
@pytest.mark.parametrize("family", sorted(MUTANT_FAMILIES))
def test_mutants_are_refused_on_every_base(family):
    count, problems = _run_mutants(BASES_SLOW, [family])
    assert not problems, f"{len(problems)} of {count}:\n" + "\n".join(problems[:40])


@pytest.mark.slow
def test_mutant_suite_has_300_or_more():
    total = sum(len(MUTANT_FAMILIES[f](_base(k, s))) for k, s in BASES_SLOW for f in MUTANT_FAMILIES)
    print(f"\n{total} mutants over {len(BASES_SLOW)} bases")
    assert total >= 300


def _claims(d):
    """What the checker reads of a certificate, numbers rounded to 1e-9 X_rev."""
    X = _x_rev(d)

    def r(v):
        return None if v is None else round(v / (checker.AGREE_REL * X))
    ev = d["evidence"]
    ops = [{"x": e.get("x"), "from": [(json.dumps(f["from"]), f["phases"], f["end_state"], [r(v) for v in f["cell"]])
                                      for f in e.get("from", [])]} for e in ev["operations"]]
    return (d["plan"]["start"], [op.get("x") for op in d["plan"]["operations"]], d["part"]["hull"], ev["states"],
            [[r(v) for v in b] for b in ev["basins"]], ops, d["replay"]["sets"][:len(ev["operations"])],
            d["final_states"], ev["goal_states"], r(d["jaw_error_margin"]), d["plan"]["length"],
            d["plan"]["paper_notation"], d["replay"]["starts"], [(ro["operation"], len(ro["per_state"])) for ro in d["rolls"]])


def _consistent_edit_problems(bases, which=None):
    """Operations dropped, duplicated or swapped in plan, evidence and replay alike.  The truth is
    certify's certificate of the edited plan: unless the mutant's claims are that certificate's
    and it orients within friction, the checker must refuse; if they are and it does, VERIFY."""
    count, problems, verified = 0, [], 0
    for key, start in [(k, s) for k, s in bases if k[0] not in SPECIAL]:  # (certify_plan of a plain plan)
        d = _base(key, start)
        plan = _plan(key, start, "exact")
        for label, mutant in _consistent_operation_edits(d, which):
            count += 1
            ops = tuple(Squeeze() if op["op"] == "squeeze" else Roll(x=op["x"]) for op in mutant["plan"]["operations"])
            truth_d, truth = _certify(key, dataclasses.replace(plan, operations=ops, sets=[]), BASE_MU)
            true_claims = _claims(mutant) == _claims(truth_d) and truth.orients.holds and truth.friction.holds
            try:
                status, lines = _check(mutant)
            except Exception as exc:  # noqa: BLE001
                problems.append(f"{key} {start}: {label}: the checker raised {type(exc).__name__}: {exc}")
                continue
            if (status == 0) != true_claims:
                problems.append(f"{key} {start}: {label}: claims true={true_claims}, the checker says {lines[0][:240]}")
            verified += status == 0
    return count, problems, verified


@pytest.mark.slow  # 80 certificates of edited plans
def test_consistent_operation_edits_are_judged_by_the_truth():
    # Default subset: edits of the first two operations only.
    count, problems, _ = _consistent_edit_problems(BASES_DEFAULT, which=lambda s: "op 1 " in s or "ops 1 " in s)
    assert count > 0
    assert not problems, "\n".join(problems)


@pytest.mark.slow
def test_consistent_operation_edits_on_every_base():
    count, problems, verified = _consistent_edit_problems(BASES_SLOW)
    print(f"\n{count} consistent edits, {verified} verified (true)")
    assert not problems, "\n".join(problems)


def test_a_second_squeeze_changes_nothing():
    # The trapezoid's plan with its grasp squeeze doubled (squeeze, squeeze, roll): a squeeze of
    # a set of states leaves it as it is, so the plan still orients; certify's certificate of it
    # (its own evidence and replay) must be verified.
    key = ("bundled", "trapezoid")
    plan = _plan(key, "any", "exact")
    ops = (Squeeze(),) + tuple(plan.operations)
    sets = [plan.sets[0]] + list(plan.sets)  # the second squeeze keeps the set the first one made
    d, c = _certify(key, dataclasses.replace(plan, operations=ops, sets=sets), BASE_MU)
    assert c.orients.holds and c.friction.holds and d["replay"]["sets"][:2] == [[0, 1, 2, 3]] * 2
    status, lines = _check(d)
    assert status == 0, lines


def test_hull_moved_by_a_billionth_of_the_size_is_refused():
    # Evidence computed for a slightly different part: a hull vertex moved by 1e-9 of the part's
    # size, everything else as certify wrote it (1e-6 and 1e-3 are in the "hull" family).
    problems, count = [], 0
    for key, start in BASES_DEFAULT:
        d = _base(key, start)
        for i in range(len(d["part"]["hull"])):
            for angle in (0.3, 0.3 + math.pi / 2, 0.3 + math.pi):
                count += 1
                p = _wrong(f"{key} {start}: hull vertex {i} moved by 1e-9 of the size at {angle:.2f} rad",
                           _moved_hull(d, i, 1e-9, angle), REFUSE)
                if p:
                    problems.append(p)
    assert not problems, f"{len(problems)} of {count}:\n" + "\n".join(problems)


# Seven points of an irregular heptagon visited every second one: a {7/2} star polygon.  Every
# turn is to the left and vertex 0 has the smallest x, but it winds twice and one point lies
# inside the others' convex hull: it is no convex hull.  Found by searching rolls that the
# checker's own mechanics of this polygon takes to a state and its pi twin.
STAR = [[-1.089703761084141, 0.6406918259334736], [-0.09950991938205893, -1.1462174485522936],
        [1.2413362987693108, -0.12072340275598353], [-0.2863089149210653, 1.0683425966747677],
        [-0.6030724489915149, -0.2267473823009392], [0.8953984071762492, -0.9383653020457585],
        [0.5266730139156333, 0.5766742898056496]]
STAR_ROLLS = (-13.189519723631115, -13.009764769987079)


def test_star_polygon_hull_is_refused():
    ops = [{"op": "squeeze"}] + [{"op": "roll", "x": x} for x in STAR_ROLLS]
    # The true part of these points (their convex hull, 6 vertices; the star's outline crosses itself,
    # which make_part refuses) is not oriented by the plan:
    part = make_part(convex_hull(STAR).vertices, units="um")
    mech = Mechanics(part.hull)
    rep = replay(mech, (Squeeze(),) + tuple(Roll(x=x) for x in STAR_ROLLS), start_orientations(mech, "any"))
    assert len(part.hull) == 6 and len(rep.final_states) > 2
    # ... but a certificate that gives the star as its hull, with consistent evidence, must be refused.
    # The checker's hull test refuses the star (it turns twice), so no certificate of it can be forged.
    with pytest.raises(checker.Refuted, match="turning once"):
        _forge(STAR, ops, mu=BASE_MU)


def test_forged_evidence_of_a_convex_hull_is_what_certify_writes():
    # The forger (the checker's own derivation) is faithful on a convex hull: its certificate of
    # the trapezoid's plan is verified, and its claims are certify's.
    d = _base(("bundled", "trapezoid"), "any")
    forged = _forge(d["part"]["hull"], [{k: v for k, v in op.items() if k != "cell"} for op in d["plan"]["operations"]],
                    "any", BASE_MU)
    assert _check(forged)[0] == 0
    assert _claims(forged)[3:] == _claims(d)[3:]


class _Hang(BaseException):
    pass


def test_a_roll_of_1e15_is_decided_promptly():
    # A roll of 1e15 part units (the plan's and the evidence's x alike, everything else stale)
    # must be refused within CHECK_SECONDS; the outcome is periodic in x with period X_rev.
    d = _base(("bundled", "trapezoid"), "any")
    mutant = _set_x(copy.deepcopy(d), _rolls(d)[0], 1e15)

    def alarm(*_):
        raise _Hang()
    old = signal.signal(signal.SIGALRM, alarm)
    signal.alarm(CHECK_SECONDS)
    try:
        status, lines = _check(mutant)
    except _Hang:
        pytest.fail(f"the checker did not return within {CHECK_SECONDS} s on a roll of x = 1e15")
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)
    assert status in (1, 2), lines


# --------------------------------------------------------------------------- 3. hard floating point
def _hard_problem(label, key, start, *, refute_truth=None):
    """The checker on certify's certificate of a hard part: VERIFIED (then certify certified) or
    UNDECIDED; REFUTED only where the plan does not orient the exact hull (``_exact_truth``)."""
    d, c = _cert(key, start, "exact", BASE_MU)
    try:
        status, lines = _check(d)
    except Exception as exc:  # noqa: BLE001
        return f"{label}: the checker raised {type(exc).__name__}: {exc}"
    if status == 0:
        return None if c.certified else f"{label}: VERIFIED, certify did not certify: {c.reasons[:2]}"
    if lines[0].startswith("UNDECIDED"):
        return None
    truth_status, truth = _exact_truth(d)
    if status == 1 and lines[0].startswith("REFUTED") and truth_status != 0:
        return None  # a true refutation: the plan does not orient the exact hull
    return (f"{label}: {lines[0][:300]}; yet with the checker's own evidence the plan on the exact hull gives: "
            f"{truth[:200]}")


def _near_parallel(eps, L=3.5):
    """The trapezoid with its top edge turned by eps rad off the bottom edge's direction."""
    return ("given", f"near-parallel {eps:g}", ((0, 0), (5, 0), (4, 2), (4 - L * math.cos(eps), 2 + L * math.sin(eps))))


def _bent(eps):
    """The trapezoid with its bottom edge bent down by eps rad at its midpoint (two edges eps apart)."""
    return ("given", f"bent {eps:g}", ((0, 0), (2.5, -2.5 * math.tan(eps)), (5, 0), (4, 2), (0.5, 2.5)))


TRAPEZOID = tuple(map(tuple, shapes.TRAPEZOID))
RECTANGLE = ("given", "rectangle 3 x 1", ((0, 0), (3, 0), (3, 1), (0, 1)))


def _scaled(vertices, s, name):
    return ("given", name, tuple((x * s, y * s) for x, y in vertices))


@pytest.mark.parametrize("eps", [1e-12, 1e-10, 1e-8])
@pytest.mark.parametrize("shape", ["near-parallel", "bent"])
def test_nearly_parallel_edges(shape, eps):
    key = _near_parallel(eps) if shape == "near-parallel" else _bent(eps)
    problems = [p for start in STARTS if (p := _hard_problem(f"{shape} {eps:g} start {start}", key, start))]
    assert not problems, "\n".join(problems)


@pytest.mark.parametrize("scale", [1e6, 1e-6, 2.0 ** 20, 2.0 ** -20])
@pytest.mark.parametrize("which", ["random 7", pytest.param("random 10", marks=pytest.mark.slow)])
def test_parts_at_large_and_small_scale(which, scale):
    V = tuple(map(tuple, random_polygon(int(which.split()[1]), SEED, 1).tolist()))
    key = _scaled(V, scale, f"{which} x {scale:g}")
    problems = [p for start in STARTS if (p := _hard_problem(f"{which} x {scale:g} start {start}", key, start))]
    assert not problems, "\n".join(problems)


@pytest.mark.parametrize("scale", [1e6, 2.0 ** -20])
def test_trapezoid_scaled_exactly_is_verified(scale):
    # The trapezoid's contact line at edge 1 is exactly vertical (cot beta = 0); scaling by 1e6
    # or a power of two keeps the floats exact, so the degeneracy and the verdict stay.
    for start in STARTS:
        d, c = _cert(_scaled(TRAPEZOID, scale, f"trapezoid x {scale:g}"), start)
        assert c.certified and _check(d)[0] == 0


def test_trapezoid_scaled_by_1e_6_is_refuted_as_it_truly_fails():
    # x 1e-6 rounds the vertices: in exact arithmetic edge 1 becomes a (tiny) stable state that
    # the tool's COS_TOL hides, and from it the plan's roll ends outside the goal.  The truth (the
    # checker's own evidence for the exact hull) is that the plan does not orient: refuted.
    for start in STARTS:
        d, c = _cert(_scaled(TRAPEZOID, 1e-6, "trapezoid x 1e-6"), start)
        truth_status, truth = _exact_truth(d)
        assert truth_status != 0, truth
        status, lines = _check(d)
        assert status == 1 and not lines[0].startswith("VERIFIED"), lines


def _threshold_cases(key, start):
    """(label, x, inside) of rolls NEAR_REL X_rev inside and outside each end of the first roll's
    cell (the intersection of the cells of the orientations before it)."""
    d = _base(key, start)
    i = _rolls(d)[0]
    entries = d["evidence"]["operations"][i]["from"]
    lo, hi = max(e["cell"][0] for e in entries), min(e["cell"][1] for e in entries)
    delta = NEAR_REL * _x_rev(d)
    return d, i, [("above the lower threshold", lo + delta, True), ("below the lower threshold", lo - delta, False),
                  ("below the upper threshold", hi - delta, True), ("above the upper threshold", hi + delta, False)]


@pytest.mark.parametrize("key,start", [BASES_DEFAULT[0], pytest.param(*BASES_DEFAULT[1], marks=pytest.mark.slow)])
def test_roll_a_billionth_of_x_rev_from_a_threshold(key, start):
    d, i, cases = _threshold_cases(key, start)
    plan = _plan(key, start, "exact")
    problems = []
    for label, x, inside in cases:
        # Stale evidence (only x edited): its margin claim, and outside also its cell, are false.
        stale = _set_x(copy.deepcopy(d), i, x)
        if (p := _wrong(f"stale, x {label}", stale, REFUSE)):
            problems.append(p)
        # Fresh evidence: certify's certificate of the moved plan.  The tool's thresholds carry
        # errors near 1e-15 X_rev (rollsets.ROUNDING_REL 1e-12 bounds them), far below NEAR_REL,
        # so its replay is the truth: inside, the plan still orients; outside, the first
        # orientation ends elsewhere.
        ops = list(plan.operations)
        ops[i] = Roll(x=x)
        fresh, c = _certify(key, dataclasses.replace(plan, operations=tuple(ops)), BASE_MU)
        part, mech, _ = _part(key)
        rep = replay(mech, tuple(ops), start_orientations(mech, start))
        orients = [int(s) for s in rep.final_states] == fresh["goal_states"]
        status, lines = _check(fresh)
        if inside and not orients:
            problems.append(f"fresh, x {label}: the tool's replay does not orient ({rep.final_states})")
        if not orients and status == 0:
            problems.append(f"fresh, x {label}: the plan does not orient, the checker says VERIFIED")
        if orients and status != 0 and not lines[0].startswith("UNDECIDED"):
            problems.append(f"fresh, x {label}: the plan orients, the checker says {lines[0][:240]}")
    assert not problems, "\n".join(problems)


def test_roll_moved_exactly_across_a_threshold_is_refuted():
    # The trapezoid's plan (start any) rolls every state by x in (1.568929, 6.271602); past
    # 6.271602 state 0 reaches the next maximum of d and the plan ends in more than two states.  The
    # checker must refute both the stale certificate and certify's fresh one.
    key = ("bundled", "trapezoid")
    d = _base(key, "any")
    i = _rolls(d)[0]
    hi = min(e["cell"][1] for e in d["evidence"]["operations"][i]["from"])  # the plan's cell's upper end
    x = hi + NEAR_REL * _x_rev(d)
    plan = _plan(key, "any", "exact")
    fresh, c = _certify(key, dataclasses.replace(plan, operations=(Squeeze(), Roll(x=x))), BASE_MU)
    assert not c.orients.holds
    for which, cert in (("stale", _set_x(copy.deepcopy(d), i, x)), ("fresh", fresh)):
        status, lines = _check(cert)
        assert status == 1 and lines[0].startswith("REFUTED"), (which, lines)


# --------------------------------------------------------------------------- 4. the CLI
def _cli(argv, capsys):
    capsys.readouterr()  # what came before
    try:
        rc = cli_main([str(a) for a in argv])
    except SystemExit as exc:  # argparse
        rc = exc.code
    except Exception as exc:  # noqa: BLE001 - a traceback is a failure of the CLI
        pytest.fail(f"squeezeroll {' '.join(map(str, argv))} raised {type(exc).__name__}: {exc}")
    out, err = capsys.readouterr()
    return rc, out, err


@pytest.fixture(scope="module")
def cli_files(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("check_cli")
    plan, cert = tmp / "plan.json", tmp / "cert.json"
    assert cli_main(["plan", str(PARTS / "trapezoid.json"), "-o", str(plan)]) == 0
    assert cli_main(["certify", str(plan), "--mu", "2", "-o", str(cert)]) == 0
    return tmp, plan, cert


def test_cli_check_verifies_a_good_certificate(cli_files, capsys):
    _, _, cert = cli_files
    rc, out, _ = _cli(["check", cert], capsys)
    assert rc == 0 and out.startswith("VERIFIED")
    assert checker.main([str(cert)]) == 0  # the checker alone (python -m squeezeroll.verify.checker)


def test_cli_check_refutes_a_refuted_certificate(cli_files, capsys):
    tmp, plan, _ = cli_files
    low = tmp / "cert_low_mu.json"
    assert cli_main(["certify", str(plan), "--mu", "1", "-o", str(low)]) == 1  # the trapezoid needs 13/9
    capsys.readouterr()
    rc, out, _ = _cli(["check", low], capsys)
    assert rc == 1 and out.startswith("REFUTED") and "needs mu" in out


def _malformed_files(tmp, cert):
    data = json.loads(cert.read_text())
    files = {}

    def write(name, text):
        files[name] = tmp / f"{name}.json"
        files[name].write_text(text)
    write("not-json", "{ this is not json")
    write("a-list", "[1, 2, 3]")
    no_evidence = copy.deepcopy(data)
    del no_evidence["evidence"]
    write("no-evidence", json.dumps(no_evidence))
    no_hull = copy.deepcopy(data)
    del no_hull["part"]["hull"]
    write("no-hull", json.dumps(no_hull))
    inf_x = copy.deepcopy(data)
    i = _rolls(inf_x)[0]
    _set_x(inf_x, i, math.inf)
    write("infinite-x", json.dumps(inf_x))  # JSON's Infinity, which Python's json reads
    files["missing"] = tmp / "no-such-certificate.json"
    return files


@pytest.mark.parametrize("case", ["not-json", "a-list", "no-evidence", "no-hull", "infinite-x", "missing"])
def test_cli_check_malformed_is_exit_2_with_one_line(cli_files, capsys, case):
    tmp, _, cert = cli_files
    path = _malformed_files(tmp, cert)[case]
    rc, out, err = _cli(["check", path], capsys)
    assert rc == 2, (rc, out, err)
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err, err


# --------------------------------------------------------------------------- 5. independence
def test_checker_imports_only_the_standard_library_and_flint():
    # The checker is verify/checker.py and its own modules verify/checker_*.py: they import the
    # standard library, python-flint and one another, nothing of the tool they check.
    own = {f"squeezeroll.verify.{p.stem}" for p in CHECKER_FILES}
    for path in CHECKER_FILES:
        modules = set()
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.Import):
                modules |= {a.name for a in node.names}
            elif isinstance(node, ast.ImportFrom):
                assert node.level == 0, f"relative import in {path.name} (line {node.lineno})"
                modules |= {f"{node.module}.{a.name}" if node.module == "squeezeroll.verify" else node.module
                            for a in node.names}
        foreign = {m for m in modules if m not in own and m.split(".")[0] not in sys.stdlib_module_names
                   and m.split(".")[0] != "flint"}
        assert not foreign, f"{path.name} imports {sorted(foreign)}"


def test_checker_modules_are_at_most_900_lines():
    assert len(CHECKER_FILES) >= 2
    for path in CHECKER_FILES:
        assert len(path.read_text().splitlines()) <= 900, path.name


# --------------------------------------------------------------------------- 6. known values
def _needs_before(d, i):
    """The checker's two-force need (a ball) of the roll at operation i, over the orientations
    before it (the set after operation i - 1)."""
    h = checker.Hull(d["part"]["hull"])
    x = checker.Q(d["plan"]["operations"][i]["x"])
    before = d["replay"]["sets"][i - 1]
    return max((n for s in before for n in h.roll(h.states[s], x)[2]), key=lambda b: b.mid())


def _printed_need(lines):
    line = next(ln for ln in lines if "it needs at most" in ln)
    return float(line.split("it needs at most ")[1].split(",")[0])


def test_trapezoid_need_is_13_over_9():
    # docs/conventions.md: start any, the roll's need is cot beta = 26/18 where the upper contact
    # switches to vertex (4, 2).
    d = _base(("bundled", "trapezoid"), "any")
    status, lines = _check(d)
    assert status == 0
    assert _printed_need(lines) == pytest.approx(13 / 9, rel=PRINTED_REL)
    need = _needs_before(d, _rolls(d)[0])
    assert abs(need - fmpq(13, 9)) < arb(BALL_TOL)


def test_rectangle_need_is_3():
    # docs/conventions.md: the 3 x 1 rectangle's roll from the long edge needs cot(atan(1/3)) = 3.
    d = _base(RECTANGLE, "any")
    assert d["part"]["hull"] == [[0, 0], [3, 0], [3, 1], [0, 1]]
    assert checker.Hull(d["part"]["hull"]).X_rev == 16  # 2 x perimeter 8, exactly
    status, lines = _check(d)
    assert status == 0
    assert _printed_need(lines) == pytest.approx(3.0, rel=PRINTED_REL)
    assert abs(_needs_before(d, _rolls(d)[0]) - 3) < arb(BALL_TOL)


def test_mu_at_the_exact_need_is_enough_and_one_ulp_less_is_not():
    # The rectangle needs exactly 3 (a rational the balls hold exactly).
    d = _base(RECTANGLE, "any")
    assert _check(_edited(d, lambda c: _with_mu(c, 3.0)))[0] == 0
    status, lines = _check(_edited(d, lambda c: _with_mu(c, math.nextafter(3.0, 0))))
    assert status == 1 and "needs mu" in lines[0]
    # 13/9 is not a float: the float nearest to it is below it, so it is not enough.
    t = _base(("bundled", "trapezoid"), "any")
    assert Fraction(13 / 9) < Fraction(13, 9)
    status, lines = _check(_edited(t, lambda c: _with_mu(c, 13 / 9)))
    assert status == 1 and "needs mu" in lines[0]
    assert _check(_edited(t, lambda c: _with_mu(c, math.nextafter(13 / 9, 2))))[0] == 0


def test_trapezoid_x_rev_and_thresholds_are_the_conventions():
    # X_rev = 2 x perimeter = 2 (5 + sqrt 5 + sqrt 12.5 + sqrt 6.5) = 26.642223; from the state at
    # 0 the thresholds are -4.5 and 6.271602, from the state at 1.768192: -0.980581 and 1.568929.
    d = _base(("bundled", "trapezoid"), "any")
    ch = checker.Checker(d)
    d["mechanical_symmetry_order"], d["evidence"]["min_well_depth"] = 2, 0.0
    d["dynamic"] = d["mu_required_dynamic"] = d["vertex_tolerance"] = d["vertex_tolerance_guaranteed"] = None
    d["wells"] = {"depths": [float(w.mid()) for w in ch.depths], "min_well_depth": 0.0}
    h = ch.h
    perimeter = 5 + arb(5).sqrt() + arb(fmpq(25, 2)).sqrt() + arb(fmpq(13, 2)).sqrt()
    assert abs(h.X_rev - 2 * perimeter) < arb(BALL_TOL)
    assert h.label[h.states[0]] == [0, 0] and h.label[h.states[1]] == [3, 0]
    (_, lo0, hi0), (_, lo1, hi1) = ch.basins[0], ch.basins[1]
    assert abs(lo0 - h.F[h.states[0]] + fmpq(9, 2)) < arb(BALL_TOL)
    assert float((hi0 - h.F[h.states[0]]).mid()) == pytest.approx(6.271602, abs=1e-6)
    assert float((lo1 - h.F[h.states[1]]).mid()) == pytest.approx(-0.980581, abs=1e-6)
    assert float((hi1 - h.F[h.states[1]]).mid()) == pytest.approx(1.568929, abs=1e-6)


def test_gravity_on_a_non_convex_part_agrees_with_its_own_mass():
    # The comb drive's L is not its hull: certify's Drake program and the checker's exact balance both
    # put its weight at its own centre of mass (the loads' outline), so they agree.
    d, c = _cert(("gravity", ("bundled", "comb_drive_L")))
    ev = d["evidence"]["loads"]["outline"]
    assert len(ev) == 1 and len(ev[0]) == len(d["part"]["vertices"])  # the whole outline, not the hull
    status, lines = _check(d)
    assert (status == 0) == c.certified, lines
    assert "under gravity or adhesion" in "\n".join(lines)


def test_an_outline_weighed_as_its_hull_is_refuted():
    # The evidence weighs the comb drive's L as its hull (the hull's vertex indices as the one ring): the
    # checker derives the outline from part.vertices itself (area and centroid, exact) and refuses it.
    d, _ = _cert(("gravity", ("bundled", "comb_drive_L")))
    hull = [d["part"]["vertices"].index(v) for v in d["part"]["hull"]]
    d["evidence"]["loads"]["outline"] = [hull]
    _refuted_naming(d, "evidence.loads.outline")


# --------------------------------------------------------------------------- 7. an attacker's edits
# Each edit makes a claim or a recorded figure of a certificate certify wrote false (or the file not a
# certificate); the checker must answer REFUTED naming the field, or malformed (exit 2) naming it.
PENTAGON = ("bundled", "pentagon_fig6")
#: The judged vertex-error class of the pentagon's plan: proven (its guarantee is 0.0986 um).
CLASS_OK, CLASS_BAD = 0.05, 1.0


@functools.lru_cache(maxsize=4)
def _class_cert_cached(vertex_tolerance):
    """The pentagon's plan certified at mu BASE_MU and margin 0.3, with the judged vertex-error class
    (None: without tolerances, which checks in milliseconds)."""
    part, mech, scene = _part(PENTAGON)
    plan = _plan(PENTAGON, "any", "exact")
    c = certify(plan, mech, CertifyConfig(mu_available=BASE_MU, margin_required=0.3, vertex_tolerance=vertex_tolerance,
                                          tolerances=vertex_tolerance is not None), scene=scene)
    return _roundtrip(c.to_dict()), c


def _class_cert(vertex_tolerance=CLASS_OK):
    d, c = _class_cert_cached(vertex_tolerance)
    return copy.deepcopy(d), c


def _plain_cert():
    return _class_cert(None)


def _rehash(c):
    c["part"]["sha256"] = checker.part_sha256(c["part"])


def _refuted_naming(d, field):
    status, lines = _check(d)
    assert status == 1 and lines[0].startswith("REFUTED") and field in lines[0], lines[0]


def _malformed_naming(d, field):
    status, lines = _check(d)
    assert status == 2 and f"malformed certificate: {field}" in lines[0], lines[0]


def test_the_class_bases_are_what_certify_says():
    ok, c_ok = _class_cert(CLASS_OK)
    bad, c_bad = _class_cert(CLASS_BAD)
    assert c_ok.certified and ok["vertex_tolerance"]["checked"]["verdict"] == "proven"
    assert not c_bad.certified and bad["vertex_tolerance"]["checked"]["verdict"] == "refuted"
    assert _check(ok)[0] == 0
    assert _check(bad)[0] == 1


def test_a_hull_of_fewer_vertices_than_the_parts_is_refuted():
    # The pentagon's vertices and sha256 with the hull, plan and evidence of four of its vertices: that
    # 4-gon's plan does not orient the pentagon, and the hull is not the pentagon's.
    part, _, _ = _part(PENTAGON)
    four = [list(map(float, v)) for i, v in enumerate(part.hull) if i != 2]
    d, c = _cert(("given", "four", tuple(map(tuple, four))))
    assert c.certified and _check(d)[0] == 0
    d["part"]["vertices"] = [list(map(float, v)) for v in part.vertices]
    _rehash(d)
    _refuted_naming(d, "part.hull")


def test_vertices_outside_the_hull_are_refuted():
    d = _base(("bundled", "trapezoid"), "any")
    d["part"]["vertices"].append([100.0, 100.0])
    _rehash(d)
    _refuted_naming(d, "part.hull")
    # ... and a vertex inside it keeps the hull but makes another outline (a notch): its mass is not
    # the one the evidence weighed.
    e = _base(("bundled", "trapezoid"), "any")
    e["part"]["vertices"].append([1.0, 1.0])
    _rehash(e)
    _refuted_naming(e, "evidence.loads.outline")


@pytest.mark.parametrize("unit", ["mm", "m"])
def test_units_edited_with_the_sha256_are_refuted(unit):
    # Under gravity the unit decides the weight: metres per unit come from the hashed part.units, and
    # the loads' length_unit_m that disagrees with it is refuted; set alike, the needs recorded
    # (certify's in um) are not the part's.
    d = _base(("gravity", ("bundled", "trapezoid")), "any")
    d["part"]["units"] = unit
    _rehash(d)
    _refuted_naming(d, "evidence.loads.length_unit_m")
    d["evidence"]["loads"]["length_unit_m"] = {"mm": 1e-3, "m": 1.0}[unit]
    assert _check(d)[0] == 1


def test_length_unit_of_the_loads_is_the_parts():
    d = _base(("gravity", ("bundled", "trapezoid")), "any")
    d["evidence"]["loads"]["length_unit_m"] = 1e-3
    _refuted_naming(d, "evidence.loads.length_unit_m")


@pytest.mark.parametrize("verdict", ["refuted", "not proven", "Proven", "proven", None])
def test_a_refuted_class_with_its_verdicts_flipped_is_refuted(verdict):
    # The class of vertex error 1.0 is refuted by certify; flipping certified and the verdicts (and
    # checked.verdict to anything, or deleting it) leaves the class judged by the configuration, and
    # the checker's own band replay does not prove it.
    d, _ = _class_cert(CLASS_BAD)
    d["certified"], d["reasons"] = True, []
    d["certified_for"], d["not_judged"] = ["orients", "records", "friction", "margin", "vertex_tolerance"], []
    d["verdicts"]["vertex_tolerance"] = {"judged": True, "holds": True, "reasons": []}
    if verdict is None:
        del d["vertex_tolerance"]["checked"]["verdict"]
        _malformed_naming(d, "vertex_tolerance.checked.verdict")
    elif verdict == "Proven":
        d["vertex_tolerance"]["checked"]["verdict"] = verdict
        _malformed_naming(d, "vertex_tolerance.checked.verdict")
    else:
        d["vertex_tolerance"]["checked"]["verdict"] = verdict
        _refuted_naming(d, "judged class")


def test_the_judged_class_is_the_configurations():
    d, _ = _class_cert()
    d["config"]["vertex_tolerance"] = CLASS_BAD  # the class certify proved is 0.05
    _refuted_naming(d, "vertex_tolerance.checked.vertex_error")
    e, _ = _class_cert()
    e["config"]["etch_bias"] = 0.5  # a bias in the configuration the record does not judge
    _refuted_naming(e, "vertex_tolerance.checked.etch_bias")
    f, _ = _class_cert()
    del f["vertex_tolerance"]["checked"]["etch_bias"]
    f["config"]["etch_bias"] = 0.5
    _malformed_naming(f, "vertex_tolerance.checked.etch_bias")
    g, _ = _class_cert()
    g["config"]["jaw_tilt"] = g["config"].pop("jaw_tilt_rad")
    _malformed_naming(g, "config.jaw_tilt")


def test_the_guarantees_jaw_error_is_the_configurations():
    # A guarantee proven at jaw error 0 claimed at 0.1 (and re-proven there by the checker) is not what
    # was asked: the jaw error of the guarantees is the configuration's.
    d, _ = _class_cert()
    d["vertex_tolerance"]["jaw_error"] = 0.1
    _refuted_naming(d, "vertex_tolerance.jaw_error")


def test_top_level_copies_of_the_config_are_the_configs():
    d, _ = _plain_cert()
    d["mu_available"] = None
    _refuted_naming(d, "mu_available")
    e, _ = _plain_cert()
    e["margin_required"] = None
    _refuted_naming(e, "margin_required")
    f, _ = _plain_cert()
    f["config"]["mu_available"] = 0.3
    _refuted_naming(f, "mu_available")


@pytest.mark.parametrize("name, edit, field", [
    ("mu_required lowered", lambda c: c.update(mu_required=0.5 * c["mu_required"]), "mu_required"),
    ("a start's need lowered", lambda c: c["rolls"][0]["per_state"][0].update(mu_required=0.5), "per_state"),
    ("a start's closed form lowered", lambda c: c["rolls"][0]["per_state"][0].update(mu_closed_form=0.1), "mu_closed_form"),
    ("a start's need dropped", lambda c: c["rolls"][0]["per_state"].pop(), "rolls[operation 2]"),
    ("a roll's need lowered", lambda c: c["rolls"][0].update(mu_required=0.1), "rolls[operation 2].mu_required"),
    ("a roll dropped", lambda c: c["rolls"].pop(), "rolls"),
    ("margin_resolution above the margin", lambda c: c.update(margin_resolution=2 * c["jaw_error_margin"]), "margin_resolution"),
    ("the shallowest well's state", lambda c: c["wells"].update(state=(c["wells"]["state"] + 1) % 10), "wells.state"),
    ("the shallowest well's label", lambda c: c["wells"].update(label=[9, 9]), "wells.label"),
    ("the shallowest well relative to the diameter", lambda c: c["wells"].update(relative_to_diameter=0.5), "relative_to_diameter"),
    ("replay.starts", lambda c: c["replay"].update(starts=c["replay"]["starts"] + 1), "replay.starts"),
    ("plan.paper_notation", lambda c: c["plan"].update(paper_notation="s, r_1.00"), "plan.paper_notation"),
    ("plan.length", lambda c: c["plan"].update(length=1), "plan.length"),
    ("a recorded cell moved", lambda c: c["plan"]["operations"][1].update(cell=[-10.0, 10.0]), "plan.operations[1].cell"),
    ("orients.holds false", lambda c: c["verdicts"]["orients"].update(holds=False), "verdicts.orients.holds"),
    ("reasons says refuted", lambda c: c.update(reasons=["refuted"]), "reasons"),
    ("a verdict's reasons", lambda c: c["verdicts"]["friction"].update(reasons=["refuted"]), "verdicts.friction.reasons"),
    ("certified false", lambda c: c.update(certified=False), "certified"),
    ("certified_for without friction", lambda c: c["certified_for"].remove("friction"), "certified_for"),
    ("margin not judged", lambda c: c["verdicts"]["margin"].update(judged=False, holds=None), "verdicts.margin.judged"),
    ("goal_states another class", lambda c: c.update(goal_states=[0, 5]), "the final set"),
    ("jaw_error_margin without a roll", lambda c: c.update(jaw_error_margin=2 * c["jaw_error_margin"]), "jaw_error_margin"),
])
def test_recorded_figures_and_verdicts_are_derived(name, edit, field):
    d, _ = _plain_cert()
    edit(d)
    _refuted_naming(d, field)


@pytest.mark.parametrize("name, edit, field", [
    ("an operation named regrasp", lambda c: c["plan"]["operations"][1].update(op="regrasp"), "plan.operations[1].op"),
    ("an operation named Roll", lambda c: c["plan"]["operations"][1].update(op="Roll"), "plan.operations[1].op"),
    ("start null", lambda c: c["plan"].update(start=None), "plan.start"),
    ("start sideways", lambda c: c["plan"].update(start="sideways"), "plan.start"),
    ("units furlong", lambda c: c["part"].update(units="furlong"), "part.units"),
    ("units null", lambda c: c["part"].update(units=None), "part.units"),
    ("another evidence schema", lambda c: c["evidence"].update(schema="squeezeroll.evidence/0"), "evidence.schema"),
    ("adhesion -1 uN", lambda c: c["config"]["friction"].update(adhesion_N=-1e-6), "config.friction.adhesion_N"),
    ("preload 0", lambda c: c["config"]["friction"].update(preload_N=0.0), "config.friction.preload_N"),
    ("gravity NaN", lambda c: c["config"]["friction"].update(gravity=[0.0, math.nan]), "config.friction.gravity[1]"),
    ("density negative", lambda c: c["evidence"]["loads"].update(density_kg_m3=-1.0), "evidence.loads.density_kg_m3"),
    ("an evidence operation a list", lambda c: c["evidence"]["operations"].__setitem__(1, [1]), "evidence.operations[1]"),
    ("vertex_tolerance.checked a string", lambda c: c["vertex_tolerance"].update(checked="proven"), "vertex_tolerance.checked"),
    ("x true", lambda c: c["plan"]["operations"][1].update(x=True), "plan.operations[1].x"),
    ("a state id a float", lambda c: c["replay"]["sets"][0].__setitem__(0, 0.0), "replay.sets[0][0]"),
    ("an unknown field", lambda c: c.update(certified_by="me"), "certified_by"),
    ("a verdict unknown", lambda c: c["certified_for"].append("yield"), "certified_for[4]"),
    ("certified a string", lambda c: c.update(certified="true"), "certified"),
    ("symmetry order 1", lambda c: c.update(mechanical_symmetry_order=1), "mechanical_symmetry_order"),
    ("the schema version 3", lambda c: c.update(schema="squeezeroll.certificate/3"), "schema"),
])
def test_malformed_fields_are_named(name, edit, field):
    d, _ = _class_cert() if "vertex_tolerance" in field else _plain_cert()
    edit(d)
    _malformed_naming(d, field)


@pytest.mark.parametrize("key, field, value", [
    ("mass_kg", "dynamic.inertia.physical.mass_kg", 2.0),
    ("com_P", "dynamic.inertia.physical.com_P", None),
    ("length_unit_m", "dynamic.inertia.physical.length_unit_m", 1e3),
])
def test_the_physical_inertia_is_the_hulls_and_the_loads(key, field, value):
    d = _base(("speed", ("bundled", "trapezoid")), "any")
    phys = d["dynamic"]["inertia"]["physical"]
    if key == "com_P":
        phys["com_P"] = [phys["com_P"][0] + 1.0, phys["com_P"][1]]
    else:
        phys[key] *= value
    _refuted_naming(d, field)


def _files(tmp_path, d, plan_text):
    (tmp_path / "plan.json").write_text(plan_text)
    d["plan"]["path"], d["plan"]["sha256"] = "plan.json", hashlib.sha256(plan_text.encode()).hexdigest()
    (tmp_path / "cert.json").write_text(json.dumps(d))
    return tmp_path / "cert.json"


def _cli_check(path, capsys):
    status = cli_main(["check", str(path)])
    out = capsys.readouterr()
    return status, (out.out + out.err).strip()


def test_a_need_at_speed_under_gravity_is_refuted():
    # The landing model holds without gravity or adhesion (certify refuses to write it with them).
    d = _base(("speed", ("bundled", "trapezoid")), "any")
    d["config"]["friction"]["gravity"] = [0.0, -9.81e6]
    _refuted_naming(d, "dynamic")


def test_the_plan_file_binds_the_operations(tmp_path, capsys):
    from squeezeroll.planner.plan_file import plan_to_dict
    plan = _plan(PENTAGON, "any", "exact")
    d, _ = _plain_cert()
    text = json.dumps(plan_to_dict(plan), indent=2)
    status, out = _cli_check(_files(tmp_path, d, text), capsys)
    assert status == 0 and "is not found" not in out and "names no plan file" not in out, out
    # The certificate's copy of a roll differs from the file's: refuted, naming it.
    e = copy.deepcopy(d)
    status, out = _cli_check(_files(tmp_path, e, text.replace(repr(plan.operations[1].x), repr(-plan.operations[1].x))), capsys)
    assert status == 1 and "plan.operations" in out, out
    # The file named is another (its sha256 is not the recorded one): refuted.
    f = copy.deepcopy(d)
    path = _files(tmp_path, f, text)
    (tmp_path / "plan.json").write_text(text + " ")
    status, out = _cli_check(path, capsys)
    assert status == 1 and "plan.sha256" in out, out
    # No file there: checked from the certificate's copy, and said so.
    (tmp_path / "plan.json").unlink()
    status, out = _cli_check(path, capsys)
    assert status == 0 and "not checked: the plan file plan.json is not found" in out, out


def test_a_malformed_certificate_is_one_line_naming_the_file_and_field(tmp_path, capsys):
    d, _ = _plain_cert()
    d["evidence"]["operations"][1] = "roll"
    path = tmp_path / "cert.json"
    path.write_text(json.dumps(d))
    status, out = _cli_check(path, capsys)
    assert status == 2 and len(out.splitlines()) == 1, out
    assert str(path) in out and "evidence.operations[1]" in out and "must be" in out, out


def test_trusted_fields_are_the_documented_ones():
    # docs/checker.md lists, in its table, each field the checker trusts and each it does not check,
    # with the checker's own names for them.
    text = (ROOT / "docs" / "checker.md").read_text()
    rows = [line.split("|")[1:4] for line in text.splitlines() if line.startswith("| `")]
    documented = {(status.strip(), field.strip().strip("`")) for field, status, _ in rows}
    own = {("trusted", f) for f in checker.records.TRUSTED} | {("not checked", f) for f in checker.records.NOT_CHECKED}
    assert {r for r in documented if r[0] in ("trusted", "not checked")} == own
    assert any(status == "derived" for status, _ in documented)


def test_numbers_are_printed_to_nine_digits():
    # Balls are printed by their midpoints to 9 significant digits (checker_records.num), never in
    # FLINT's 128-bit form: no run of more than 12 digits in any line, verified or refuted.
    def significant(number):
        return len(number.split("e")[0].replace(".", "").lstrip("0"))
    d, _ = _plain_cert()
    for mu, want in ((1.5, 0), (0.3, 1)):
        _with_mu(d, mu)
        status, lines = _check(d)
        digits = [significant(m) for line in lines for m in re.findall(r"\d+\.?\d*(?:e[-+]?\d+)?", line)]
        assert status == want and max(digits) <= 12, lines


# --------------------------------------------------------------------------- 8. every figure is derived
#: Fields (paths with list indices left out) the checker takes as given or does not decide
#: (checker_records.TRUSTED and NOT_CHECKED), and wells.state: pi twins' wells are equal, so either
#: is the shallowest.
GIVEN_FIELDS = ("config", "part.vertices", "plan.operations.x", "evidence.loads.thickness",
                "evidence.loads.density_kg_m3", "evidence.min_well_depth", "scene", "time_s", "generator",
                "rolls.per_state.theta_worst", "rolls.per_state.forces", "wells.state", "dynamic.rolls.peak_speed",
                "dynamic.rolls.theta_worst", "dynamic.inertia.simulated",
                "dynamic.inertia.physical.jaw_mass_kg", "dynamic.inertia.physical.landing_time_s",
                "dynamic.inertia.physical.preload_N")
#: Random parts of the property test (n, index).
FIGURE_PARTS = [(5, 0), (7, 2), (9, 1)]


def _leaves(node, path=(), where=()):
    """(path with indices, path without them) of every number and boolean below ``node``."""
    if isinstance(node, dict):
        for k, v in node.items():
            yield from _leaves(v, path + (k,), where + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _leaves(v, path + (i,), where)
    elif isinstance(node, (bool, int, float)):
        yield path, ".".join(where)


def _figures(d):
    """Paths of the numbers and booleans of ``d`` the checker derives: all but the given fields, a landing's
    jaw speed (its second entry) and, under loads, each start's need (checked only from below)."""
    loads = d["config"]["friction"]["adhesion_N"] or any(d["config"]["friction"]["gravity"])
    return [p for p, name in _leaves(d) if not any(name == g or name.startswith(g + ".") for g in GIVEN_FIELDS)
            and not (name == "dynamic.rolls.landing_speeds" and p[-1] == 1)
            and not (loads and name == "rolls.per_state.mu_required")]


@functools.lru_cache(maxsize=8)
def _figure_cert(n, index, start):
    key = ("random", n, index)
    part, mech, scene = _part(key)
    c = certify(_plan(key, start, "exact"), mech, CertifyConfig(mu_available=BASE_MU, margin_required=1e-6,
                                                                   tolerances=False), scene=scene)
    return _roundtrip(c.to_dict())


def _edited_figure(d, path):
    """d with the number at ``path`` moved by 1e-3 of itself and 1e-6 X_rev (far beyond round-off), an
    integer by one, a boolean flipped."""
    out = copy.deepcopy(d)
    parent = functools.reduce(lambda n, k: n[k], path[:-1], out)
    v = parent[path[-1]]
    parent[path[-1]] = (not v) if isinstance(v, bool) else v + 1 if isinstance(v, int) else \
        v * (1 + 1e-3) + EDIT_REL * _x_rev(d)
    return out


def _verified_edits(d):
    """The paths of the derived figures of ``d`` whose edit the checker still VERIFIES (none may be)."""
    assert _check(d)[0] == 0
    return [p for p in _figures(d) if _check(_edited_figure(d, p))[0] == 0]


def test_every_recorded_figure_of_a_certificate_is_derived():
    # Every number and boolean of a certificate but the fields named as given, each moved far beyond
    # round-off in turn (228 edits), is refused.
    d = _figure_cert(*FIGURE_PARTS[0], "any")
    assert len(_figures(d)) > 200
    assert not _verified_edits(d)


@settings(max_examples=40, deadline=None, suppress_health_check=list(HealthCheck))
@given(part=st.sampled_from(FIGURE_PARTS), start=st.sampled_from(STARTS), pick=st.floats(0, 1, exclude_max=True))
def test_a_recorded_figure_of_a_random_part_is_derived(part, start, pick):
    # Property: on random parts under both conventions, any derived figure moved is refused.
    d = _figure_cert(*part, start)
    figures = _figures(d)
    path = figures[int(pick * len(figures))]
    status, lines = _check(_edited_figure(d, path))
    assert status != 0, f"{path}: {lines[0]}"


@pytest.mark.slow
@pytest.mark.parametrize("base", [("plain", p, s) for p in FIGURE_PARTS for s in STARTS] +
                         [("special", k, "any") for k in SPECIAL])
def test_every_recorded_figure_is_derived_on_every_base(base):
    kind, key, start = base
    d = _figure_cert(*key, start) if kind == "plain" else _base((key, ("bundled", "trapezoid")), start)
    assert not _verified_edits(d)


@pytest.mark.slow  # (planning for a class takes ~10 s)
def test_a_class_the_plan_was_planned_for_is_the_plan_files(tmp_path, capsys):
    # certify judges the class a plan file records (planned for it); the checker reads the class from
    # that file, and without the file says it took the certificate's record of it.
    from squeezeroll.planner.class_plan import plan_for_class
    from squeezeroll.planner.plan_file import write_plan
    part, mech, scene = _part(PENTAGON)
    plan = plan_for_class(part, ToleranceClass(vertex_error=0.1), mech=mech).plan
    path = tmp_path / "plan.json"
    write_plan(plan, path, mech)
    cert = certify(plan, mech, CertifyConfig(tolerance_curves=False), plan_path=path, scene=scene).to_dict()
    cert["plan"]["path"] = "plan.json"
    assert cert["vertex_tolerance"]["checked"]["class_from"].startswith("the plan")
    (tmp_path / "cert.json").write_text(json.dumps(cert))
    status, out = _cli_check(tmp_path / "cert.json", capsys)
    assert status == 0 and "judged class vertex_error 0.1" in out and "record of it" not in out, out
    path.unlink()
    status, out = _cli_check(tmp_path / "cert.json", capsys)
    assert status == 0 and "the class the plan was planned for is the certificate's record of it" in out, out


def test_a_vertex_the_tool_drops_as_collinear_is_said():
    # A vertex 1e-12 below the 3 x 1 rectangle's long edge: the tool drops it (within 1e-11 of the size of
    # the edge's line, models/hull.py), the exact hull keeps it; the checker says so and checks the rest.
    d, c = _cert(("given", "rectangle+", ((0, 0), (1.5, -1e-12), (3, 0), (3, 1), (0, 1))))
    assert len(d["part"]["hull"]) == 4 and c.certified
    status, lines = _check(d)
    assert status == 0 and any(line.startswith("  - trusted: part.hull leaves out 1 of the exact hull's 5") for line in lines), lines


def _nodes(node, path=()):
    """Every path below ``node`` (dict keys and list indices), itself first."""
    yield path
    children = node.items() if isinstance(node, dict) else enumerate(node) if isinstance(node, list) else ()
    for k, v in children:
        yield from _nodes(v, path + (k,))


JSON_VALUES = st.recursive(st.none() | st.booleans() | st.integers(-10**30, 10**30) | st.floats() | st.text(max_size=8),
                           lambda inner: st.lists(inner, max_size=3) | st.dictionaries(st.text(max_size=5), inner, max_size=3),
                           max_leaves=6)


@settings(max_examples=100, deadline=None, suppress_health_check=list(HealthCheck))
@given(pick=st.floats(0, 1, exclude_max=True), value=JSON_VALUES, delete=st.booleans())
def test_any_field_replaced_or_deleted_is_answered_without_a_traceback(pick, value, delete):
    # Fuzz: any node of a certificate replaced by any JSON value, or deleted: the checker answers (0, 1 or
    # 2) and never raises; malformed is one line.
    d = _figure_cert(*FIGURE_PARTS[0], "edges")
    paths = list(_nodes(d))[1:]
    path = paths[int(pick * len(paths))]
    out = copy.deepcopy(d)
    parent = functools.reduce(lambda n, k: n[k], path[:-1], out)
    if delete:
        del parent[path[-1]]
    else:
        parent[path[-1]] = value
    status, lines = checker.check(out)
    assert status in (0, 1, 2) and (status != 2 or len(lines) == 1)


def test_a_plan_file_named_without_the_certificate_s_folder_is_looked_for_here(tmp_path, monkeypatch):
    # check(cert) without a folder looks for the named plan file in the working folder only: here none
    # is found, so the certificate's own copy is checked, and said so.
    monkeypatch.chdir(tmp_path)
    d, _ = _plain_cert()
    d["plan"]["path"], d["plan"]["sha256"] = "plan.json", "0" * 64
    status, lines = checker.check(d)
    assert status == 0 and any("plan.json is not found" in line for line in lines), lines
