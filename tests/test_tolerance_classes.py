"""Fabrication tolerances as poses: models/pose_bands.py, planner/band_replay.py,
verify/vertex_guarantee.py, verify/tolerance.py and ``squeezeroll certify`` with a class.

The claim under test: every member of a proven class (hull vertices within D, edges biased by
b in [-B, B], the upper jaw turned by gamma in [-G, G], rolls off by up to E) ends, from every
start, within ``pose_within_rad`` of the nominal final state or its pi twin.  It is checked by
replaying members with their own mechanics (planner/replay.py on the moved hull, the tilted
Mechanics), on the class's boundary (every vertex moved by exactly D, b = +-B, gamma = +-G,
every roll off by +-E) and in the adversary's steepest directions, on the final orientation
itself, never on a label.
"""
import dataclasses
import functools
import json
import math

import numpy as np
import pytest

from squeezeroll.models.errors import DegenerateMechanics, SqueezeRollError
from squeezeroll.models.formats.part_files import bundled_part, load_part
from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.part import make_part
from squeezeroll.models.pose_bands import PoseBands, ToleranceClass, bias_moves, biased_hull
from squeezeroll.models.random_part import random_polygon
from squeezeroll.planner.band_replay import band_replay, roll_ends
from squeezeroll.planner.plan import make_plan
from squeezeroll.planner.replay import replay, start_orientations
from squeezeroll.tools.cli import main
from squeezeroll.verify.certify import CertifyConfig, certify
from squeezeroll.verify.tolerance import (draw_members, event_slack, member_poses, plan_events, pose_error, smallest_breaking_part,
                                          smallest_breaking_scalar)
from squeezeroll.verify.vertex_guarantee import final_class, largest_proven, prove_class, vertex_guarantee

import shapes
from random_cases import SEED, STARTS, case, quick_start

QUICK_PARTS = 12
SLOW_PARTS = 300
#: Round-off allowed between the proven band and a member's replayed pose (rad).
POSE_TOL = 1e-9
#: A combined class's share of the guaranteed etch bias (the other errors: a quarter of theirs).
JOINT_BIAS = 0.04


@functools.lru_cache(maxsize=None)
def guarantee(index, start):
    c = case(index, start)
    return vertex_guarantee(c.mech, c.plan, c.rep)


def _planned(vertices, start="any", units="um"):
    part = make_part(np.asarray(vertices, dtype=float), units=units)
    mech = Mechanics(part.hull)
    plan = make_plan(part, start=start, mech=mech)
    return part, mech, plan, replay(mech, plan.operations, start_orientations(mech, plan.start))


def _steepest(mech, plan, rep, count=4):
    """Unit moves per vertex along the linearised steepest descent of the slack of the ``count``
    nearest critical events (the adversary's directions)."""
    hull = mech.hull
    h = 1e-7 * float(np.ptp(hull, axis=0).max())
    out = []
    for ev in sorted((e for e in plan_events(mech, plan, rep) if e.key), key=lambda e: e.safe_D)[:count]:
        grad = np.zeros_like(hull)
        try:
            for i in range(len(hull)):
                for k in range(2):
                    dp = np.zeros_like(hull)
                    dp[i, k] = h
                    grad[i, k] = (event_slack(ev, hull + dp, mech) - event_slack(ev, hull - dp, mech)) / (2 * h)
        except (DegenerateMechanics, IndexError):
            continue
        norm = np.hypot(grad[:, 0], grad[:, 1])
        if np.all(np.isfinite(norm)) and norm.max() > 0:
            fill = np.tile([1.0, 0.0], (len(hull), 1))
            out.append(np.where((norm > 0)[:, None], -grad / np.where(norm > 0, norm, 1)[:, None], fill))
    return out


def _boundary_moves(rng, mech, plan, rep, D, n_random=6):
    """(n, 2) moves of every vertex by exactly D: random directions and the adversary's."""
    n = len(mech.hull)
    a = rng.uniform(0, 2 * math.pi, (n_random, n))
    moves = list(D * np.stack([np.cos(a), np.sin(a)], axis=-1)) + [D * u for u in _steepest(mech, plan, rep)]
    for m in moves:  # the test's premise: every vertex moves by exactly D
        assert np.allclose(np.hypot(m[:, 0], m[:, 1]), D, rtol=1e-12)
    return moves


def _pose_failures(c, members, pose, what):
    """Members (hull, tilt, roll offset) whose final pose is farther than ``pose`` (rad) from the
    nominal final class; the members outside the class (not strictly convex) are skipped."""
    bad, checked = [], 0
    for hull, tilt, x_off in members:
        poses = member_poses(c.plan, hull, tilt, x_off)
        if poses is None:
            continue
        checked += 1
        err = pose_error(c.mech, c.rep, poses)
        if err > pose + POSE_TOL:
            bad.append(f"part {c.index} ({c.start}), {what}: a member ends {err:.6g} rad off > proven {pose:.6g}; "
                       f"tilt {tilt:.6g}, rolls off by {x_off:.6g}, hull {np.round(hull, 12).tolist()}")
    return checked, bad


def _soundness(c, rng):
    """Failures of the three guarantees of case c (and of D at half the jaw-error margin)."""
    g = guarantee(c.index, c.start)
    failures = []
    hull = c.mech.hull
    if g.vertex.value > 0:
        members = [(hull + m, 0.0, 0.0) for m in _boundary_moves(rng, c.mech, c.plan, c.rep, g.vertex.value)]
        failures += _pose_failures(c, members, g.vertex.pose_within_rad, f"D = {g.vertex.value:.6g}")[1]
    margin = c.rep.jaw_error_margin
    if margin:
        E = 0.5 * margin
        b = largest_proven(c.mech, c.plan, c.rep, ToleranceClass(jaw_error=E), "vertex_error")
        if b.value > 0:
            moves = _boundary_moves(rng, c.mech, c.plan, c.rep, b.value, n_random=3)
            members = [(hull + m, 0.0, s * E) for m in moves for s in (-1.0, 1.0)]
            failures += _pose_failures(c, members, b.pose_within_rad, f"D = {b.value:.6g} at E = {E:.6g}")[1]
    if g.etch_bias.value > 0:
        B = g.etch_bias.value
        members = [(biased_hull(hull, s * B), 0.0, 0.0) for s in (-1.0, -0.5, 0.5, 1.0)]
        failures += _pose_failures(c, members, g.etch_bias.pose_within_rad, f"B = {B:.6g}")[1]
    if g.jaw_tilt.value > 0:
        G = g.jaw_tilt.value
        members = [(hull, s * G, 0.0) for s in (-1.0, -0.5, 0.5, 1.0)]
        failures += _pose_failures(c, members, g.jaw_tilt.pose_within_rad, f"G = {G:.6g}")[1]
    # All three at half their bounds at once, at the class's corners.
    tol = ToleranceClass(vertex_error=0.5 * g.vertex.value, etch_bias=0.5 * g.etch_bias.value,
                         jaw_tilt_rad=0.5 * g.jaw_tilt.value)
    proof = prove_class(c.mech, c.plan, c.rep, tol)
    if proof.proven and tol.vertex_error > 0:
        moves = _boundary_moves(rng, c.mech, c.plan, c.rep, tol.vertex_error, n_random=2)
        members = [(biased_hull(hull, sb * tol.etch_bias) + m, sg * tol.jaw_tilt_rad, 0.0)
                   for m in moves for sb in (-1, 1) for sg in (-1, 1)]
        failures += _pose_failures(c, members, proof.pose_within_rad, f"class {tol}")[1]
    return failures


# ---------------------------------------------------------------------- closed forms of the pieces
def test_bias_moves_every_edge_line_by_the_bias_along_its_normal():
    # A square of side 2 biased by b is the square of side 2 + 2 b; a triangle's edges keep their
    # directions and move by exactly b (distance between the parallel lines).
    sq = np.array([[0, 0], [2, 0], [2, 2], [0, 2]], dtype=float)
    assert np.allclose(biased_hull(sq, 0.25), [[-0.25, -0.25], [2.25, -0.25], [2.25, 2.25], [-0.25, 2.25]])
    tri = np.array([[0, 0], [4, 0], [1, 3]], dtype=float)
    for b in (0.3, -0.2):
        moved = biased_hull(tri, b)
        for i in range(3):
            e0, e1 = tri[(i + 1) % 3] - tri[i], moved[(i + 1) % 3] - moved[i]
            assert abs(e0[0] * e1[1] - e0[1] * e1[0]) < 1e-12  # parallel
            normal = np.array([e0[1], -e0[0]]) / np.hypot(*e0)
            assert np.dot(moved[i] - tri[i], normal) == pytest.approx(b, abs=1e-12)
    # |w| = 1 / cos(half the exterior angle): sqrt(2) at a right angle.
    assert np.allclose(np.hypot(*bias_moves(sq).T), math.sqrt(2))


def test_a_tilted_upper_jaw_turns_the_upper_edge_orientations_only():
    hull = np.array(shapes.RECT, dtype=float)
    flat, tilted = Mechanics(hull), Mechanics(hull, upper_tilt_rad=0.01)
    low = lambda m: sorted(np.round(m.edge_theta[m.lower_edge >= 0], 12))  # noqa: E731
    up = lambda m: sorted(np.round(np.mod(m.edge_theta[m.upper_edge >= 0], 2 * math.pi), 12))  # noqa: E731
    assert low(tilted) == low(flat)
    assert np.allclose(up(tilted), np.mod(np.array(up(flat)) + 0.01, 2 * math.pi))
    # The jaw distance becomes the vertical extent from the lowest vertex to the one touching the
    # turned face: below the parallel one by at most tan(G) x the width, and equal outside the
    # upper windows.
    th = np.linspace(0, 2 * math.pi, 2001)
    diff = flat.jaw_distance(th) - tilted.jaw_distance(th)
    assert diff.min() >= -1e-12 and diff.max() <= 3 * math.sin(0.01) + 1e-12


def test_at_no_error_the_zones_hold_each_state_once_and_are_points():
    part, mech, plan, rep = _planned(random_polygon(9, seed=SEED, index=4))
    bands = PoseBands(mech, ToleranceClass())
    held = [s for z in bands.zones for s in z.states]
    assert sorted(held) == list(range(mech.num_states))
    assert max(z.hi - z.lo for z in bands.zones) < 1e-7
    assert sum(z.can_stop for z in bands.zones) == mech.num_states  # a state in each basin, nothing else


@pytest.mark.parametrize("index", [2, 5, 9])
def test_roll_ends_bracket_every_members_roll(index):
    # The roll's end before its squeeze, for members of the class, lies inside roll_ends' bracket.
    c = case(index, "any")
    tol = ToleranceClass(vertex_error=0.004, etch_bias=0.003, jaw_tilt_rad=0.002, jaw_error=0.01)
    bands = PoseBands(c.mech, tol)
    rng = np.random.default_rng(index)
    theta0 = c.mech.state_theta
    for x in (0.37 * c.mech.X_rev, -0.21 * c.mech.X_rev):
        a, b = roll_ends(bands, theta0, theta0, x, tol.jaw_error)
        for _ in range(20):
            r = rng.uniform(-1, 1, (len(c.mech.hull), 2)) * tol.vertex_error / math.sqrt(2)
            member = Mechanics(biased_hull(c.mech.hull, rng.uniform(-1, 1) * tol.etch_bias) + r,
                               upper_tilt_rad=rng.uniform(-1, 1) * tol.jaw_tilt_rad)
            e = rng.uniform(-1, 1) * tol.jaw_error
            end = member.roll_theta(theta0, x + e)  # from the nominal states' orientations, by its own kinematics
            assert np.all(end >= a - 1e-12) and np.all(end <= b + 1e-12)
        assert np.all(a <= b)


def test_proof_is_monotone_in_the_vertex_error():
    c = case(7, "any")
    Ds = np.geomspace(1e-6, 0.5, 40)
    proven = [prove_class(c.mech, c.plan, c.rep, ToleranceClass(vertex_error=float(D))).proven for D in Ds]
    first_fail = proven.index(False) if False in proven else len(proven)
    assert all(proven[:first_fail]) and not any(proven[first_fail:])


def test_unreliable_wells_are_followed_both_ways():
    # The Fig. 6 pentagon's state 2 has a well 0.0011 um deep.  Its default plan lands there: with
    # wells under H = 0.01 unreliable (a squeeze may overshoot them) the band replay follows the
    # overshoot and the class is no longer proven, while the plan made with --min-well-depth H is.
    part = bundled_part("pentagon_fig6")
    mech = Mechanics(part.hull)
    H = 0.01
    reliant = make_plan(part, mech=mech)
    rep = replay(mech, reliant.operations, start_orientations(mech, reliant.start))
    bands = PoseBands(mech, ToleranceClass(vertex_error=1e-4))
    trusting = band_replay(bands, reliant.operations, reliant.start, final_class(mech, rep), rep.sets, 0.0)
    wary = band_replay(bands, reliant.operations, reliant.start, final_class(mech, rep), rep.sets, H)
    assert trusting.proven and not wary.proven
    assert all(set(a) <= set(b) for a, b in zip(trusting.sets, wary.sets))
    aware = make_plan(part, mech=mech, min_well_depth=H)
    rep_h = replay(mech, aware.operations, start_orientations(mech, aware.start), min_well_depth=H)
    assert vertex_guarantee(mech, aware, rep_h).vertex.value > 0


# ---------------------------------------------------------------------- the parts designers make
@pytest.mark.parametrize("start", STARTS)
@pytest.mark.parametrize("name", ["rectangle", "comb_drive_L"])
def test_rectilinear_bundled_parts_have_a_positive_tolerance_with_a_small_pose_band(name, start):
    part = bundled_part(name)
    mech = Mechanics(part.hull)
    plan = make_plan(part, start=start, mech=mech)
    rep = replay(mech, plan.operations, start_orientations(mech, plan.start))
    g = vertex_guarantee(mech, plan, rep)
    size = float(np.ptp(mech.hull, axis=0).max())
    assert g.vertex.value > 0.01 * size  # a percent of the part, not nanometres
    assert 0 < g.vertex.pose_within_rad < 0.25
    assert g.etch_bias.value > 0 and g.jaw_tilt.value > 0
    # At a tenth of the guarantee the band is a tenth too: delta(D) -> 0 with D.
    small = prove_class(mech, plan, rep, ToleranceClass(vertex_error=0.1 * g.vertex.value))
    assert small.proven and small.pose_within_rad < 0.15 * g.vertex.pose_within_rad + 1e-8
    assert g.marginal == ()


@pytest.mark.parametrize("start", STARTS)
def test_the_trapezoid_is_marginal_where_edge_1_lies_flat_and_has_no_tolerance(start):
    part, mech, plan, rep = _planned(shapes.TRAPEZOID, start)
    g = vertex_guarantee(mech, plan, rep)
    assert g.vertex.value == 0 and g.etch_bias.value == 0 and g.jaw_tilt.value == 0
    assert g.vertex.pose_within_rad is None
    assert {(m["edge"], m["jaw"]) for m in g.marginal} == {(1, 0), (1, 1)}
    assert all(sorted(m["contact_line"]) == [0, 2] for m in g.marginal)
    assert "no nominal state" in g.vertex.holds_open and "0-2" in g.vertex.holds_open
    # And it is real: tiny errors end 1.37 rad away (docs/conventions.md: the drawing sits on a bifurcation).
    b = smallest_breaking_part(plan, mech, rep, plan_events(mech, plan, rep))
    assert b is not None and b.D < 1e-6 and b.pose_error_rad > 1.0


def _grid(vertices, step=1e-3):
    """Vertices (um) on a 1 nm grid."""
    return np.round(np.asarray(vertices, dtype=float) / step) * step


@pytest.mark.parametrize("vertices", [
    [[0, 0], [10, 0], [10, 10], [0, 10]],                                                  # a square
    [[0, 0], [40, 0], [40, 10], [10, 10], [10, 30], [0, 30]],                              # an L
    [[0, 0], [60, 0], [60, 8], [50, 8], [50, 20], [45, 20], [45, 8], [30, 8], [30, 20], [25, 20], [25, 8],
     [0, 8]],                                                                              # a comb
], ids=["square", "L", "comb"])
def test_rectilinear_parts_on_a_grid_have_a_positive_tolerance(vertices):
    part, mech, plan, rep = _planned(_grid(vertices))
    g = vertex_guarantee(mech, plan, rep)
    size = float(np.ptp(mech.hull, axis=0).max())
    assert g.vertex.value > 1e-2 * size
    # A percent of the size moves the pose by a few edge turns: asin(2 D / a) is 0.02 to 0.1 rad here.
    at = prove_class(mech, plan, rep, ToleranceClass(vertex_error=1e-2 * size))
    assert at.proven and at.pose_within_rad < 0.15


@pytest.mark.parametrize("k", [5, 6, 8])
def test_a_regular_polygon_on_a_grid_is_told_apart_from_its_turns_only_to_a_grid_step(k):
    # On a 1 nm grid a regular k-gon of 20 um is symmetric to ~1e-4 of its size, not to the 1e-7 the
    # tool treats as symmetric, so its plan tells apart orientations 2 pi / k apart by their
    # nanometre differences: the guarantee is positive but tiny, and tight, because a member that
    # small really ends at a turned copy (2 pi / lcm(k, 2) away, with the pi twins).
    part, mech, plan, rep = _planned(_grid(shapes.regular(k, 10.0)))
    g = vertex_guarantee(mech, plan, rep)
    b = smallest_breaking_part(plan, mech, rep, plan_events(mech, plan, rep))
    assert 0 < g.vertex.value <= b.D < 2 * g.vertex.value < 1e-3
    turns = b.pose_error_rad / (2 * math.pi / math.lcm(k, 2))  # a turned copy, or its pi twin
    assert abs(turns - round(turns)) < 1e-3 and round(turns) >= 1


# ---------------------------------------------------------------------- soundness on random parts
@pytest.mark.parametrize("index", range(QUICK_PARTS))
def test_members_of_each_proven_class_end_within_its_pose_band(index):
    c = case(index, quick_start(index))
    failures = _soundness(c, np.random.default_rng(index))
    assert not failures, "\n".join(failures[:5])


#: The slow runs' parts in chunks, so that the workers share them.
CHUNKS = [range(k, min(k + 50, SLOW_PARTS)) for k in range(0, SLOW_PARTS, 50)]


@pytest.mark.slow
@pytest.mark.parametrize("chunk", CHUNKS, ids=lambda r: f"parts{r.start}-{r.stop - 1}")
def test_members_of_each_proven_class_end_within_its_pose_band_on_300_parts(chunk):
    failures, positive = [], {"vertex": 0, "bias": 0, "tilt": 0}
    for index in chunk:
        c = case(index, STARTS[index % 2])
        failures += _soundness(c, np.random.default_rng([index, 3]))
        g = guarantee(c.index, c.start)
        positive["vertex"] += g.vertex.value > 0
        positive["bias"] += g.etch_bias.value > 0
        positive["tilt"] += g.jaw_tilt.value > 0
    assert all(v > 0.8 * len(chunk) for v in positive.values()), positive  # the test tests something
    assert not failures, f"{len(failures)} failures, e.g.\n" + "\n".join(failures[:10])


def _below_breaking(indices):
    problems, ratios = [], []
    for index in indices:
        c = case(index, quick_start(index))
        g = guarantee(c.index, c.start)
        b = smallest_breaking_part(c.plan, c.mech, c.rep, plan_events(c.mech, c.plan, c.rep))
        for axis, bound in (("etch_bias", g.etch_bias.value), ("jaw_tilt_rad", g.jaw_tilt.value)):
            s = smallest_breaking_scalar(c.plan, c.mech, c.rep, axis, 4 * bound + 1e-3 if bound else 1e-3)
            if s is not None and abs(s.value) < bound:
                problems.append(f"part {index}: {axis} {s.value:.6g} breaks it below the guarantee {bound:.6g}")
        if b is not None:
            ratios.append(g.vertex.value / b.D)
            if b.D < g.vertex.value:
                problems.append(f"part {index}: a part off by {b.D:.6g} breaks it below the guarantee "
                                f"{g.vertex.value:.6g}")
    return problems, ratios


def test_no_breaking_member_is_found_below_a_guarantee():
    problems, ratios = _below_breaking(range(QUICK_PARTS // 2))
    assert ratios and not problems, "\n".join(problems)


@pytest.mark.slow
@pytest.mark.parametrize("chunk", CHUNKS[:3], ids=lambda r: f"parts{r.start}-{r.stop - 1}")
def test_no_breaking_member_is_found_below_a_guarantee_on_150_parts(chunk):
    problems, ratios = _below_breaking(chunk)
    assert len(ratios) > len(chunk) // 3 and not problems, "\n".join(problems[:10])


# ---------------------------------------------------------------------- verdicts of a judged class
@pytest.fixture(scope="module")
def pentagon():
    part = bundled_part("pentagon_fig6")
    mech = Mechanics(part.hull)
    plan = make_plan(part, mech=mech)
    return part, mech, plan


def test_a_class_is_proven_inside_its_guarantee_and_refuted_past_its_breaking_member(pentagon):
    part, mech, plan = pentagon
    cert = certify(plan, mech, CertifyConfig(breaking_search=True))
    t = cert.tolerance
    D, brk = t["vertex_tolerance_guaranteed"], t["breaking_part"]["vertex_error"]
    assert 0 < D <= brk
    rep = replay(mech, plan.operations, start_orientations(mech, plan.start))
    inside = prove_class(mech, plan, rep, ToleranceClass(vertex_error=0.99 * D))
    assert inside.proven and inside.pose_within_rad <= t["pose_within_rad"]
    past = certify(plan, mech, CertifyConfig(vertex_tolerance=1.01 * brk, tolerance_samples=20))
    assert not past.vertex_tolerance.holds and past.vertex_tolerance.reasons[0].startswith("refuted")


@pytest.mark.slow
def test_a_bias_and_a_tilt_class_flip_at_the_guarantee_and_the_breaking_member(pentagon):
    part, mech, plan = pentagon
    t = certify(plan, mech, CertifyConfig(breaking_search=True)).tolerance
    for key, field in (("etch_bias", "etch_bias"), ("jaw_tilt", "jaw_tilt_rad")):
        bound, found = t[key]["guaranteed"], t[key]["breaking"]
        assert bound > 0
        assert certify(plan, mech, CertifyConfig(**{field: 0.99 * bound})).vertex_tolerance.holds
        if found is not None:
            c = certify(plan, mech, CertifyConfig(**{field: 1.01 * abs(found["value"])}, tolerance_samples=20))
            assert c.vertex_tolerance.reasons[0].startswith("refuted")


@pytest.mark.slow
def test_a_combined_class_is_judged_as_a_whole(pentagon):
    part, mech, plan = pentagon
    g = certify(plan, mech, CertifyConfig()).tolerance
    # (the etch bias is guaranteed along the bias alone, cell by cell: far more than one proof of every
    # error at once absorbs, so the combined class takes a smaller share of it)
    half = CertifyConfig(vertex_tolerance=0.25 * g["vertex_tolerance_guaranteed"],
                         etch_bias=JOINT_BIAS * g["etch_bias_guaranteed"], jaw_tilt_rad=0.25 * g["jaw_tilt_guaranteed_rad"])
    assert certify(plan, mech, half).vertex_tolerance.holds
    whole = dataclasses.replace(half, vertex_tolerance=g["vertex_tolerance_guaranteed"],
                                etch_bias=g["etch_bias_guaranteed"], jaw_tilt_rad=g["jaw_tilt_guaranteed_rad"],
                                tolerance_samples=20)
    got = certify(plan, mech, whole).vertex_tolerance
    # Each bound alone is proven; all at once need not be (the errors add up): never "proven" by luck.
    assert got.holds or got.reasons[0].split(":")[0] in ("refuted", "not proven")


def test_the_curves_fall_as_the_jaw_error_and_the_tilt_grow(pentagon):
    part, mech, plan = pentagon
    t = certify(plan, mech, CertifyConfig(tolerance_curves=True)).tolerance
    D_e = [p["vertex_tolerance"] for p in t["tradeoff"]]
    D_g = [p["vertex_tolerance"] for p in t["tilt_tradeoff"]]
    assert len(D_e) > 2 and len(D_g) > 2
    assert D_e[0] == pytest.approx(t["vertex_tolerance_guaranteed"], rel=1e-6)
    assert all(a >= b - 1e-12 for a, b in zip(D_e, D_e[1:])) and D_e[-1] == 0.0
    assert all(a >= b - 1e-12 for a, b in zip(D_g, D_g[1:]))


def test_the_guarantee_scales_with_the_part_and_ignores_its_placement():
    c = case(11, "any")
    g = guarantee(11, "any")
    R = shapes.rot(0.7)
    moved = 3.0 * (c.mech.hull @ R.T) + np.array([5.0, -2.0])
    part, mech, plan, rep = _planned(moved)
    g2 = vertex_guarantee(mech, plan, rep)
    assert g2.vertex.value == pytest.approx(3.0 * g.vertex.value, rel=1e-5)
    assert g2.vertex.pose_within_rad == pytest.approx(g.vertex.pose_within_rad, rel=1e-4)
    assert g2.jaw_tilt.value == pytest.approx(g.jaw_tilt.value, rel=1e-5)


# ---------------------------------------------------------------------- the command line
def _run(capsys, *argv):
    code = main(list(argv))
    out = capsys.readouterr()
    return code, out.out, out.err


def test_cli_certify_judges_a_class_and_writes_the_breaking_part(capsys, tmp_path):
    plan_path, brk = tmp_path / "plan.json", tmp_path / "broken.json"
    assert _run(capsys, "plan", "models/parts/pentagon_fig6.json", "-o", str(plan_path))[0] == 0
    code, out, _ = _run(capsys, "certify", str(plan_path), "--vertex-tolerance", "0.01", "--etch-bias", "0.01",
                        "--jaw-tilt", "0.002", "--breaking-part", str(brk), "--json")
    data = json.loads(out)
    assert code == 0 and data["verdicts"]["vertex_tolerance"]["holds"]
    t = data["vertex_tolerance"]
    for key in ("pose_within_rad", "marginal_states", "etch_bias_guaranteed", "jaw_tilt_guaranteed_rad"):
        assert key in t
    assert t["etch_bias"]["pose_within_rad"] is not None
    broken = load_part(str(brk))
    poses = member_poses(make_plan(bundled_part("pentagon_fig6")), broken.hull)
    assert poses is not None
    code, out, _ = _run(capsys, "certify", str(plan_path), "--vertex-tolerance", "0.2", "--members", "10")
    assert code == 1 and "refuted" in out


def test_cli_certify_names_the_trapezoids_marginal_state(capsys, tmp_path):
    plan_path = tmp_path / "plan.json"
    assert _run(capsys, "plan", "models/parts/trapezoid.json", "-o", str(plan_path))[0] == 0
    code, out, _ = _run(capsys, "certify", str(plan_path))
    assert code == 0
    assert "marginal: [1, 0]" in out and "vertical" in out


@pytest.mark.parametrize("argv, message", [
    (["--jaw-tilt", "-0.1"], "--jaw-tilt"), (["--etch-bias", "nan"], "--etch-bias"), (["--jaw-tilt", "0.5"], "0.25"),
])
def test_cli_certify_refuses_a_bad_class_in_one_line(capsys, tmp_path, argv, message):
    plan_path = tmp_path / "plan.json"
    assert _run(capsys, "plan", "models/parts/triangle.json", "-o", str(plan_path))[0] == 0
    with pytest.raises(SystemExit) as exit_:
        _run(capsys, "certify", str(plan_path), *argv)
    err = capsys.readouterr().err
    assert exit_.value.code == 2 and message in err and len(err.strip().splitlines()) == 1


def test_drawn_members_alternate_between_the_class_boundary_and_its_inside():
    # Every other member (the first included) has each vertex exactly D from the drawing's and the tilt
    # at +-G; the others lie inside (vertices within D, |tilt| < G); the same seed draws the same parts.
    hull = np.array(shapes.TRAPEZOID, dtype=float)
    tol = ToleranceClass(vertex_error=0.1, jaw_tilt_rad=0.02)
    members = list(draw_members(hull, tol, 6, seed=3))
    moved = [np.hypot(*(m.hull - hull).T) for m in members]
    for k, (m, r) in enumerate(zip(members, moved)):
        if k % 2 == 0:
            assert m.on_boundary and np.allclose(r, 0.1, rtol=1e-12) and abs(m.tilt_rad) == pytest.approx(0.02)
        else:
            assert not m.on_boundary and np.all(r < 0.1) and abs(m.tilt_rad) < 0.02
    again = list(draw_members(hull, tol, 6, seed=3))
    assert all(np.array_equal(a.hull, b.hull) and a.tilt_rad == b.tilt_rad for a, b in zip(members, again))


def test_drawing_no_member_is_refused():
    with pytest.raises(SqueezeRollError, match="must be a positive integer; given 0"):
        list(draw_members(np.array(shapes.TRAPEZOID, dtype=float), ToleranceClass(vertex_error=0.1), 0))


@pytest.mark.parametrize("axis, key", [("jaw_tilt_rad", "jaw_tilt"), ("etch_bias", "etch_bias")])
def test_a_guarantee_a_breaking_member_lies_within_is_withdrawn_and_checked(pentagon, monkeypatch, axis, key):
    # A breaking member planted at half the proven bound (as if the searches had found one the proof
    # missed): certify withdraws that guarantee (0, no pose band, the member named) and keeps the others;
    # the checker verifies what is left.  Without the plant the guarantee stands.
    import importlib

    from squeezeroll.verify.checker import check
    from squeezeroll.verify.tolerance import Member

    certify_module = importlib.import_module("squeezeroll.verify.certify")
    part, mech, plan = pentagon
    config = CertifyConfig(breaking_search=True, tolerance_curves=False)
    honest = certify(plan, mech, config).tolerance
    bound = honest[key]["guaranteed"]
    assert bound > 0 and "withdrawn" not in honest[key]["holds_open"]
    real = certify_module.smallest_breaking_scalar

    def planted(plan_, mech_, rep_, which, upper):
        if which != axis:
            return real(plan_, mech_, rep_, which, upper)
        return Member(which, -0.5 * bound, mech_.hull, 0.0, 1.0, 0.5, "planted")
    monkeypatch.setattr(certify_module, "smallest_breaking_scalar", planted)
    cert = certify(plan, mech, config)
    t = cert.tolerance
    assert t[key]["guaranteed"] == 0.0 and t[key]["pose_within_rad"] is None
    assert t[key]["holds_open"].startswith("withdrawn: a member with") and "cells" not in t[key]
    assert t["vertex_tolerance_guaranteed"] == honest["vertex_tolerance_guaranteed"]
    status, lines = check(json.loads(json.dumps(cert.to_dict())))
    assert status == 0, lines


def test_a_vertex_guarantee_a_breaking_part_lies_within_is_withdrawn_with_its_curves(pentagon, monkeypatch):
    # The same for the vertex error: its guarantee and the trade-off curves that start from it go.
    import importlib

    from squeezeroll.verify.checker import check
    from squeezeroll.verify.tolerance import Member

    certify_module = importlib.import_module("squeezeroll.verify.certify")
    part, mech, plan = pentagon
    config = CertifyConfig(breaking_search=True, tolerance_curves=True)
    D = certify(plan, mech, config).tolerance["vertex_tolerance_guaranteed"]
    monkeypatch.setattr(certify_module, "smallest_breaking_part",
                        lambda plan_, mech_, rep_, events, **kw: Member("vertex_error", 0.5 * D, mech_.hull, 0.0, 1.0, 0.5,
                                                                         "planted"))
    cert = certify(plan, mech, config)
    t = cert.tolerance
    assert D > 0 and t["vertex_tolerance_guaranteed"] == 0.0 and t["pose_within_rad"] is None
    assert t["weakest_event"]["text"].startswith("withdrawn") and t["tradeoff"] == [] == t["tilt_tradeoff"]
    status, lines = check(json.loads(json.dumps(cert.to_dict())))
    assert status == 0, lines
