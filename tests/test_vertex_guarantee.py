"""models/sensitivity.py, verify/vertex_guarantee.py and the vertex-tolerance parts of verify/tolerance.py,
verify/certify.py and ``squeezeroll certify``.

The guaranteed vertex tolerance D is claimed as a proof: every convex part whose hull vertex i lies
within D of nominal vertex i (for all i at once, in any direction) ends, under the plan, in the same
labelled final set (up to the pairs of final states the guarantee lists as ``equivalent``: one pose
resting on either of two nearly parallel edges), also with every roll off by up to the jaw error.
The tests check it against an independent replay (planner/replay.py on the perturbed hull, the
library's closed-form bounds not used), against the adversarial search's breaking parts (never
below one), against a direct measurement of how far thresholds really move, and on the worked
examples of CONVENTIONS.md.
"""
import dataclasses
import functools
import json
import math
import subprocess
import sys
from typing import NamedTuple

import numpy as np
import pytest

from squeezeroll.models.errors import DegenerateMechanics
from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.part import make_part
from squeezeroll.models.formats.part_files import load_part
from squeezeroll.models.random_part import random_polygon
from squeezeroll.models.sensitivity import VertexSensitivity, angle_move, largest_safe
from squeezeroll.planner.plan import make_plan
from squeezeroll.planner.replay import replay, start_orientations
from squeezeroll.tools.cli import main
from squeezeroll.verify.certify import CertifyConfig, certify
from squeezeroll.verify.evidence import orientations_before
from squeezeroll.verify.tolerance import event_slack, labelled_outcome, smallest_breaking_part
from squeezeroll.verify.vertex_guarantee import plan_events, vertex_guarantee

import shapes
from shapes import TRAPEZOID

SEED = 7
STARTS = ("any", "edges")
#: Random parts of the default run and of the slow one (index i has 3 + i % 10 vertices).
QUICK_PARTS = 15
SLOW_PARTS = 300
#: Relative slack for comparing the proven D with floating-point evidence.
REL = 1e-9


# ---------------------------------------------------------------------- shared cases
class Case(NamedTuple):
    index: int
    start: str
    part: object
    mech: Mechanics
    plan: object
    rep: object


def _n(index):
    return 3 + index % 10


def quick_start(index):
    """The start the default run gives part ``index``: both starts, for parts with odd and even n."""
    return STARTS[(index + index // 10) % 2]


@functools.lru_cache(maxsize=None)
def case(index, start):
    """Random part ``index`` (random_polygon(3 + index % 10, seed=7, index=index)), its default plan."""
    part = make_part(random_polygon(_n(index), seed=SEED, index=index), units="um")
    mech = Mechanics(part.hull)
    plan = make_plan(part, start=start, mech=mech)
    rep = replay(mech, plan.operations, start_orientations(mech, plan.start))
    return Case(index, start, part, mech, plan, rep)


@functools.lru_cache(maxsize=None)
def guarantee(index, start, jaw_error=0.0):
    c = case(index, start)
    return vertex_guarantee(c.mech, c.plan, c.rep, jaw_error=jaw_error)


@functools.lru_cache(maxsize=None)
def events(index, start, jaw_error=0.0):
    c = case(index, start)
    return tuple(plan_events(c.mech, c.plan, c.rep, jaw_error))


def equivalent_states(evs, D):
    """The final states a part within D may pass between (VertexGuarantee.equivalent's rule): the
    events' ``equivalent`` label pairs whose swap is not excluded at D."""
    return tuple((ev.equivalent[0], ev.equivalent[1], ev.gap) for ev in evs
                 if ev.equivalent and ev.equivalent_from < D)


def guaranteed(index, start, jaw_error=0.0, full=False):
    """The guaranteed D: vertex_guarantee's (full) or, quicker, the weakest plan event's (which is
    what vertex_guarantee returns: test_vertex_guarantee_is_its_weakest_event_and_tradeoff)."""
    if full:
        g = guarantee(index, start)
        if jaw_error == 0:
            return g.vertex_tolerance
        at = [d for e, d in g.tradeoff if e == jaw_error]  # the curve's point (it is vertex_guarantee's there)
        return at[0] if at else guarantee(index, start, jaw_error).vertex_tolerance
    return min(ev.safe_D for ev in events(index, start, jaw_error))


@functools.lru_cache(maxsize=None)
def nominal_outcome(index, start, equivalent=()):
    c = case(index, start)
    return labelled_outcome(c.plan, c.mech.hull, equivalent)


def _shifted(plan, shifts):
    """The plan with roll k's translation moved by shifts[k] (part units)."""
    it = iter(shifts)
    ops = tuple(dataclasses.replace(op, x=op.x + float(next(it))) if op.kind == "roll" else op
                for op in plan.operations)
    return dataclasses.replace(plan, operations=ops)


def _n_rolls(plan):
    return sum(op.kind == "roll" for op in plan.operations)


def _random_moves(rng, n, D, count):
    """``count`` (n, 2) vertex moves, every vertex by exactly D in a random direction."""
    a = rng.uniform(0.0, 2 * math.pi, (count, n))
    return list(D * np.stack([np.cos(a), np.sin(a)], axis=-1))


def _steepest_moves(mech, events, D, rng, count=5):
    """Moves of every vertex by exactly D along the linearised steepest descent of the slack of each
    of the ``count`` weakest events (the adversary's idea, tolerance.smallest_breaking_part); a
    vertex the slack does not depend on moves in a random direction."""
    hull = mech.hull
    h = 1e-7 * float(np.ptp(hull, axis=0).max())
    moves = []
    for ev in sorted((e for e in events if e.key), key=lambda e: e.safe_D)[:count]:
        grad = np.zeros_like(hull)
        # An order or stability event depends on its own vertices only; a threshold on all of them.
        moving = range(len(hull)) if ev.kind == "threshold" else ev.vertices
        try:
            for i in moving:
                for k in range(2):
                    dp = np.zeros_like(hull)
                    dp[i, k] = h
                    grad[i, k] = (event_slack(ev, hull + dp, mech) - event_slack(ev, hull - dp, mech)) / (2 * h)
        except (DegenerateMechanics, IndexError):
            continue
        norm = np.hypot(grad[:, 0], grad[:, 1])
        if not np.all(np.isfinite(norm)) or norm.max() == 0:
            continue
        a = rng.uniform(0.0, 2 * math.pi, len(hull))
        u = np.where((norm > 0)[:, None], -grad / np.where(norm > 0, norm, 1.0)[:, None],
                     np.column_stack([np.cos(a), np.sin(a)]))
        moves.append(D * u)
    return moves


def _assert_each_vertex_moves(moves, D):
    for delta in moves:  # the test's own premise: every vertex moves by exactly D
        assert np.allclose(np.hypot(delta[:, 0], delta[:, 1]), D, rtol=1e-12, atol=0)


def _soundness_failures(c, equivalent, D, moves, shift_patterns):
    """(checked, failures): replay of the plan (rolls moved by each pattern) on hull + each move,
    final states compared up to the guarantee's ``equivalent`` pairs."""
    want = nominal_outcome(c.index, c.start, equivalent)
    assert want is not None
    checked, failures = 0, []
    for delta in moves:
        for shifts in shift_patterns:
            # (a state with two edges flat at once is named as in the nominal set when it can be)
            got = labelled_outcome(_shifted(c.plan, shifts), c.mech.hull + delta, equivalent, want)
            if got is None:  # not a strictly convex polygon: outside the family
                continue
            checked += 1
            if got != want:
                failures.append(f"part {c.index} (n = {_n(c.index)}, start {c.start}): vertices moved by {D:.6g}, "
                                f"rolls shifted by {np.round(shifts, 9).tolist()}: ends in {got}, nominal {want}; "
                                f"move {np.round(delta, 12).tolist()}")
    return checked, failures


def _soundness(c, rng, n_random, n_steepest=5, full=False):
    """Failures of the guarantee on case c at jaw error 0 and at half the plan's margin."""
    failures = []
    n, rolls = len(c.mech.hull), _n_rolls(c.plan)
    D = guaranteed(c.index, c.start, full=full)
    if D > 0:
        evs = events(c.index, c.start)
        moves = _random_moves(rng, n, D, n_random) + _steepest_moves(c.mech, evs, D, rng, n_steepest)
        _assert_each_vertex_moves(moves, D)
        checked, bad = _soundness_failures(c, equivalent_states(evs, D), D, moves, [np.zeros(rolls)])
        assert checked > 0, f"part {c.index}: no perturbed part was convex"
        failures += bad
    margin = c.rep.jaw_error_margin
    if margin is None:
        return failures
    E = 0.5 * margin
    D = guaranteed(c.index, c.start, E, full=full)
    patterns = [np.full(rolls, E), np.full(rolls, -E)] + [E * rng.choice([-1.0, 1.0], rolls) for _ in range(2)]
    # The nominal part with the rolls off by E < margin: nothing may change (the margin's meaning).
    failures += _soundness_failures(c, (), 0.0, [np.zeros((n, 2))], patterns)[1]
    if D > 0:
        evs = events(c.index, c.start, E)
        equivalent = equivalent_states(evs, D)
        moves = _random_moves(rng, n, D, n_random) + _steepest_moves(c.mech, evs, D, rng, n_steepest)
        _assert_each_vertex_moves(moves, D)
        for k, delta in enumerate(moves):  # random moves: each sign pattern in turn; steepest: all +E, all -E
            pats = patterns[:2] if k >= n_random else [patterns[k % len(patterns)]]
            failures += _soundness_failures(c, equivalent, D, [delta], pats)[1]
    return failures


# ---------------------------------------------------------------------- 1. angle_move
@pytest.mark.parametrize("a, D", [(1.0, 0.01), (2.0, 0.3), (1.0, 0.25), (5.0, 2.4), (0.7, 0.34)])
def test_angle_move_is_the_largest_turn_of_a_segment_with_ends_moved_by_D(a, D):
    bound = float(angle_move(D, a))
    assert bound == pytest.approx(math.asin(2 * D / a), rel=1e-15)
    rng = np.random.default_rng(1)
    # Segment from (0, 0) to (a, 0), rotated randomly; each end moves by exactly D.
    phi = rng.uniform(0, 2 * math.pi)
    p = np.zeros(2)
    q = a * np.array([math.cos(phi), math.sin(phi)])
    t1, t2 = rng.uniform(0, 2 * math.pi, (2, 200_000))
    w = (q - p)[None, :] + D * np.column_stack([np.cos(t2) - np.cos(t1), np.sin(t2) - np.sin(t1)])
    turn = np.abs(np.mod(np.arctan2(w[:, 1], w[:, 0]) - phi + math.pi, 2 * math.pi) - math.pi)
    assert turn.max() <= bound * (1 + 1e-12)
    assert turn.max() >= 0.97 * bound  # and the bound is approached: it is the supremum


def test_angle_move_is_infinite_when_the_segment_may_collapse_and_broadcasts():
    assert np.isinf(angle_move(0.5, 1.0)) and np.isinf(angle_move(0.8, 1.0)) and np.isinf(angle_move(0.1, 0.0))
    out = angle_move(np.array([0.0, 0.1, 0.5, 0.6]), 1.0)
    assert out[0] == 0.0 and out[1] == pytest.approx(math.asin(0.2)) and np.isinf(out[2:]).all()
    assert np.allclose(angle_move(0.1, np.array([1.0, 2.0])), np.arcsin([0.2, 0.1]))


def test_largest_safe_is_a_point_where_the_bound_holds_next_to_one_where_it_fails():
    gap = np.array([0.3, 0.05, 0.0, 4.0])
    got = largest_safe(lambda D: 2 * D + D ** 2, gap, 1.0)
    exact = np.sqrt(1 + gap) - 1  # 2 D + D^2 = gap
    assert np.all(2 * got[:2] + got[:2] ** 2 < gap[:2])
    assert got[2] == 0.0 and got[3] == 1.0  # no slack at all; the bound holds up to D_max
    assert np.allclose(got[:2], exact[:2], rtol=1e-8)


# ---------------------------------------------------------------------- 2. soundness by replay
@pytest.mark.parametrize("index", range(QUICK_PARTS))
def test_parts_within_the_guarantee_end_in_the_nominal_labelled_set(index):
    c = case(index, quick_start(index))
    failures = _soundness(c, np.random.default_rng(index), n_random=5)
    assert not failures, "\n".join(failures[:5])


@pytest.mark.slow
def test_parts_within_the_guarantee_end_in_the_nominal_labelled_set_on_300_parts():
    failures, proven = [], 0
    for index in range(SLOW_PARTS):
        for start in STARTS:
            c = case(index, start)
            proven += guaranteed(index, start, full=True) > 0
            failures += _soundness(c, np.random.default_rng([index, STARTS.index(start), 1]), n_random=16,
                                   full=True)
    assert proven >= 0.8 * len(STARTS) * SLOW_PARTS  # not vacuous: most plans have a positive guarantee
    assert not failures, f"{len(failures)} failures, e.g.\n" + "\n".join(failures[:10])


# ---------------------------------------------------------------------- 3. guaranteed <= breaking
def _guaranteed_over_breaking(index):
    start = quick_start(index)
    c = case(index, start)
    G = guaranteed(index, start)
    equivalent = equivalent_states(events(index, start), G)
    b = smallest_breaking_part(c.plan, c.mech, list(events(index, start)), equivalent=equivalent)
    if b is None:
        return None, []
    problems = []
    moved = np.hypot(*(b.hull - c.mech.hull).T)
    if moved.max() > b.D * (1 + REL):
        problems.append(f"part {index}: the breaking part moves a vertex by {moved.max():.6g} > its D {b.D:.6g}")
    want = nominal_outcome(index, start, equivalent)
    got = labelled_outcome(c.plan, b.hull, equivalent, want)
    if got is None or got == want or got != b.final_labels:
        problems.append(f"part {index}: the breaking part ends in {got} (claims {b.final_labels}, nominal {want})")
    if G > b.D * (1 + REL):
        problems.append(f"part {index} (start {start}): guaranteed {G:.9g} > breaking {b.D:.9g} ({b.event})")
    return G / b.D, problems


def _check_guaranteed_below_breaking(indices):
    ratios, problems = [], []
    for index in indices:
        r, p = _guaranteed_over_breaking(index)
        problems += p
        if r is not None:
            ratios.append(r)
    assert not problems, "\n".join(problems[:10])
    assert len(ratios) >= 0.8 * len(indices)  # the adversary finds a breaking part for most plans
    assert max(ratios) <= 1 + REL
    return ratios


def test_guaranteed_is_never_above_the_smallest_breaking_part():
    _check_guaranteed_below_breaking(range(10))


@pytest.mark.slow
def test_guaranteed_is_never_above_the_smallest_breaking_part_on_300_parts():
    ratios = _check_guaranteed_below_breaking(range(SLOW_PARTS))
    print(f"guaranteed / breaking over {len(ratios)} plans: min {min(ratios):.3g}, "
          f"median {np.median(ratios):.3g}, max {max(ratios):.3g}")


# ---------------------------------------------------------------------- 4. thresholds move within their bound
def _orientation(hull, label):
    e, j = label
    d = hull[(e + 1) % len(hull)] - hull[e]
    return math.fmod(-math.atan2(d[1], d[0]) + j * math.pi + 4 * math.pi, 2 * math.pi)


def _wrap(a):
    return (a + math.pi) % (2 * math.pi) - math.pi


def _width(hull, theta):
    y = math.sin(theta) * hull[:, 0] + math.cos(theta) * hull[:, 1]
    return float(y.max() - y.min())


def _turn(D, a):
    return math.asin(2 * D / a) if 2 * D < a else math.inf


def _threshold_bound(D, span, a_o, d_o, d_M, diam):
    """The docstring's bound on |T' - T| (models/sensitivity.py), written out again."""
    w_o, w_M = _turn(D, a_o), _turn(D, d_M)
    return (2 * D * span + w_o * (min(diam, d_o + diam * w_o) + 2 * D)
            + w_M * (min(diam, d_M + diam * w_M) + 2 * D))


def _nominal_thresholds(mech, X, x):
    """For a start at F = X rolled by x: {side: (T, idx, lift)} of the nearest maximum of d at or below
    X + x and above it (T: the threshold, part units; idx into mech.max_F; lift in periods)."""
    Y = X + x
    q0 = math.floor((Y - mech.max_F[0]) / mech.X_rev)
    cands = [(float(mech.max_F[k] + q * mech.X_rev), k, q) for q in (q0 - 1, q0, q0 + 1) for k in range(mech.num_states)]
    below = max((c for c in cands if c[0] <= Y), key=lambda c: c[0])
    above = min((c for c in cands if c[0] > Y), key=lambda c: c[0])
    return {"below": (below[0] - X, below[1], below[2]), "above": (above[0] - X, above[1], above[2])}


def _threshold_problems(c, rng, samples):
    """Measured threshold moves against the closed-form bound, for D up to the structural guarantee."""
    mech, plan, hull = c.mech, c.plan, c.mech.hull
    sens = VertexSensitivity(mech)
    D_struct = min(ev.safe_D for ev in sens.structure_events(unstable_starts=plan.start == "edges"))
    if D_struct <= 0:
        return 0, []
    diam = max(float(np.hypot(*(p - q))) for p in hull for q in hull)
    labels_E = mech.edge_orientation_label
    checked, problems = 0, []
    for i, op in enumerate(plan.operations):
        before = orientations_before(mech, plan, c.rep, i)
        if op.kind != "roll" or before is None:
            continue
        labels, Xs, thetas = before
        _, lib_below, lib_above, _ = sens.threshold_safe(np.asarray(Xs), op.x)
        for p, (lab, X, theta_o) in enumerate(zip(labels, Xs, thetas)):
            label = tuple(lab) if isinstance(lab, list) else mech.state_label[lab]
            k_o = labels_E.index(label)
            a_o = float(np.hypot(*(hull[(label[0] + 1) % len(hull)] - hull[label[0]])))
            for side, lib in (("below", lib_below), ("above", lib_above)):
                T, idx, lift = _nominal_thresholds(mech, float(X), op.x)[side]
                if int(lib["maximum"][p]) != idx:
                    problems.append(f"part {c.index}: op {i + 1} from {label}: threshold_safe's {side} maximum is "
                                    f"{int(lib['maximum'][p])}, the nearest is {idx}")
                theta_M = float(mech.max_theta[idx]) + 2 * math.pi * lift
                L, U = (int(v) for v in mech.contact_points(float(mech.max_theta[idx])))
                span = abs(theta_M - float(mech.edge_theta[k_o]))
                d_o, d_M = _width(hull, float(theta_o)), _width(hull, theta_M)
                D = min(D_struct, float(lib["safe"][p]))
                if D <= 0:
                    continue
                moves = _random_moves(rng, len(hull), D, samples)
                for delta in moves:
                    h2 = hull + delta
                    e2 = np.roll(h2, -1, axis=0) - h2
                    if np.any(e2[:, 0] * np.roll(e2, -1, axis=0)[:, 1] - e2[:, 1] * np.roll(e2, -1, axis=0)[:, 0] <= 0):
                        continue
                    try:
                        m2 = Mechanics(h2)
                    except DegenerateMechanics as exc:
                        problems.append(f"part {c.index}: D = {D:.6g} <= structural {D_struct:.6g} breaks the "
                                        f"mechanics: {exc}")
                        continue
                    t_o = float(theta_o) + _wrap(_orientation(h2, label) - float(theta_o))
                    w = h2[U] - h2[L]
                    t_M = theta_M + _wrap(math.pi / 2 - math.atan2(w[1], w[0]) - theta_M)
                    off = np.abs(np.mod(m2.max_theta - t_M + math.pi, 2 * math.pi) - math.pi).min()
                    if off > 1e-9:
                        problems.append(f"part {c.index}: D = {D:.6g}: the maximum with contacts {L}-{U} is gone")
                        continue
                    T2 = float(m2.F(t_M) - m2.F(t_o))
                    bound = _threshold_bound(D, span, a_o, d_o, d_M, diam)
                    checked += 1
                    if abs(T2 - T) > bound * (1 + REL) + 1e-12 * mech.X_rev:
                        problems.append(f"part {c.index}: op {i + 1} from {label} ({side}): threshold moved by "
                                        f"{abs(T2 - T):.6g} > bound {bound:.6g} at D = {D:.6g}")
                    if (T2 >= op.x) if side == "below" else (T2 <= op.x):
                        problems.append(f"part {c.index}: op {i + 1} from {label}: the {side} threshold {T:.9g} "
                                        f"moved to {T2:.9g}, past x = {op.x:.9g}, at D = {D:.6g} <= safe")
    return checked, problems


@pytest.mark.parametrize("index", [3, 5, 7, 11])
def test_thresholds_move_no_more_than_their_bound(index):
    c = case(index, quick_start(index))
    checked, problems = _threshold_problems(c, np.random.default_rng(index), samples=4)
    assert checked > 0
    assert not problems, "\n".join(problems[:5])


@pytest.mark.slow
def test_thresholds_move_no_more_than_their_bound_on_many_parts():
    checked, problems = 0, []
    for index in range(60):
        for start in STARTS:
            k, p = _threshold_problems(case(index, start), np.random.default_rng([index, 5]), samples=12)
            checked += k
            problems += p
    assert checked > 1000
    assert not problems, f"{len(problems)} problems, e.g.\n" + "\n".join(problems[:10])


def _rigid_and_scaled(c, rotation, shift, scale):
    """(mech, plan, rep) of case c's hull turned by ``rotation``, shifted and scaled; rolls scaled."""
    R = np.array([[math.cos(rotation), -math.sin(rotation)], [math.sin(rotation), math.cos(rotation)]])
    mech = Mechanics(scale * (c.mech.hull @ R.T) + shift)
    ops = tuple(dataclasses.replace(op, x=scale * op.x) if op.kind == "roll" else op for op in c.plan.operations)
    plan = dataclasses.replace(c.plan, operations=ops)
    return mech, plan, replay(mech, ops, start_orientations(mech, plan.start))


@pytest.mark.parametrize("index", [11])
def test_guarantee_is_invariant_under_motions_and_scales_with_the_part(index):
    c = case(index, "any")
    g = guarantee(index, "any")
    assert g.vertex_tolerance > 0
    moved = vertex_guarantee(*_rigid_and_scaled(c, 0.7, np.array([3.0, -2.0]), 1.0))
    scaled = vertex_guarantee(*_rigid_and_scaled(c, 0.0, np.zeros(2), 2.5))
    assert moved.vertex_tolerance == pytest.approx(g.vertex_tolerance, rel=1e-6)
    assert scaled.vertex_tolerance == pytest.approx(2.5 * g.vertex_tolerance, rel=1e-6)
    assert moved.weakest.kind == scaled.weakest.kind == g.weakest.kind
    assert [d for _, d in moved.tradeoff] == pytest.approx([d for _, d in g.tradeoff], rel=1e-6, abs=1e-12)
    assert [d for _, d in scaled.tradeoff] == pytest.approx([2.5 * d for _, d in g.tradeoff], rel=1e-6, abs=1e-12)


# ---------------------------------------------------------------------- 5. the trade-off D(e)
def _check_guarantee_and_tradeoff(index, start):
    c = case(index, start)
    g = guarantee(index, start)
    evs = events(index, start)
    assert g.vertex_tolerance == min(ev.safe_D for ev in evs) and g.weakest.safe_D == g.vertex_tolerance
    assert g.weakest in evs and g.jaw_error == 0.0
    assert g.equivalent == equivalent_states(evs, g.vertex_tolerance)
    margin = c.rep.jaw_error_margin
    if margin is None:
        assert g.tradeoff == ()
        return
    e = np.array([t[0] for t in g.tradeoff])
    D = np.array([t[1] for t in g.tradeoff])
    assert e[0] == 0.0 and e[-1] == pytest.approx(margin, rel=1e-12) and np.all(np.diff(e) > 0)
    assert D[0] == g.vertex_tolerance
    assert np.all(np.diff(D) <= 0), D
    assert D[-1] == 0.0
    for k in (len(e) // 2, len(e) - 1):  # a point of the curve is the guarantee at that jaw error
        assert guaranteed(index, start, float(e[k])) == D[k]


# Cases with rolls (a margin) and one without, both starts.
TRADEOFF_CASES = [(3, "any"), (11, "edges"), (0, "any")]


@pytest.mark.parametrize("index, start", TRADEOFF_CASES)
def test_vertex_guarantee_is_its_weakest_event_and_tradeoff_falls_to_zero_at_the_margin(index, start):
    _check_guarantee_and_tradeoff(index, start)


def test_tradeoff_point_is_vertex_guarantee_at_that_jaw_error():
    c = case(3, "any")
    g = guarantee(3, "any")
    e, D = g.tradeoff[4]
    at = vertex_guarantee(c.mech, c.plan, c.rep, jaw_error=e)
    assert at.jaw_error == e and at.vertex_tolerance == D and at.tradeoff == g.tradeoff


@pytest.mark.slow
def test_vertex_guarantee_is_its_weakest_event_and_tradeoff_falls_to_zero_on_300_parts():
    for index in range(SLOW_PARTS):
        for start in STARTS:
            _check_guarantee_and_tradeoff(index, start)


# ---------------------------------------------------------------------- 6. worked examples
RECTANGLE = shapes.RECT


def _planned(vertices, start="any"):
    part = make_part(vertices, units="um")
    mech = Mechanics(part.hull)
    plan = make_plan(part, start=start, mech=mech)
    return part, mech, plan, replay(mech, plan.operations, start_orientations(mech, plan.start))


@pytest.mark.parametrize("start", STARTS)
def test_rectangle_has_no_guarantee_because_its_parallel_edges_split(start):
    part, mech, plan, rep = _planned(RECTANGLE, start)
    g = vertex_guarantee(mech, plan, rep)
    assert g.vertex_tolerance == 0.0
    assert g.weakest.kind == "order" and "parallel" in g.weakest.text
    assert len(mech.edge_theta) == 4
    # Genuine: any error of one vertex splits each orientation with two edges flat into two.
    for move in ([0, 1e-6], [1e-6, 0], [-1e-6, 1e-6]):
        bent = mech.hull.copy()
        bent[2] += move
        assert len(Mechanics(bent).edge_theta) > 4


@pytest.mark.parametrize("start", STARTS)
def test_trapezoid_has_no_guarantee_because_a_contact_line_is_vertical(start):
    part, mech, plan, rep = _planned(TRAPEZOID, start)
    assert mech.num_states == 4
    g = vertex_guarantee(mech, plan, rep)
    assert g.vertex_tolerance == 0.0
    assert g.weakest.kind == "stability"
    _, label, L, U = g.weakest.key
    assert {L, U} == {0, 2} and label[0] == 1  # contact line 0-2 with edge 1 flat
    # Genuine: vertex 2 moved by 1e-6 across the line 0-2, one way or the other, changes the states.
    w = mech.hull[2] - mech.hull[0]
    normal = np.array([-w[1], w[0]]) / np.hypot(*w)
    counts = []
    for sign in (1, -1):
        bent = mech.hull.copy()
        bent[2] += sign * 1e-6 * normal
        counts.append(Mechanics(bent).num_states)
    assert any(m != mech.num_states for m in counts), counts


@pytest.mark.parametrize("start", STARTS)
@pytest.mark.parametrize("index", [2, 12])  # pentagons
def test_generic_pentagon_has_a_positive_guarantee(index, start):
    assert _n(index) == 5 and len(case(index, start).mech.hull) == 5
    assert guaranteed(index, start) > 0


# ---------------------------------------------------------------------- 7. certificate and CLI
SMALL = (4, 4)  # random_polygon(4, seed=7, index=4): a roll, a positive guarantee and a breaking part


@pytest.fixture(scope="module")
def small():
    """(part, mech, plan, scene, G, B): the guarantee and the smallest breaking part found."""
    from squeezeroll.models.drake.scene import build_scene

    part = make_part(random_polygon(SMALL[0], seed=SEED, index=SMALL[1]), units="um")
    mech = Mechanics(part.hull)
    plan = make_plan(part, mech=mech)
    rep = replay(mech, plan.operations, start_orientations(mech, plan.start))
    g = vertex_guarantee(mech, plan, rep)
    b = smallest_breaking_part(plan, mech, plan_events(mech, plan, rep), equivalent=g.equivalent)
    assert b is not None and 0 < g.vertex_tolerance < b.D
    return part, mech, plan, build_scene(part=part), g, b


def test_certificate_verdicts_on_vertex_tolerance(small):
    part, mech, plan, scene, g, b = small
    G, B = g.vertex_tolerance, b.D

    def certified(D, E=0.0):
        return certify(plan, mech, CertifyConfig(vertex_tolerance=D, jaw_error=E, tolerance_samples=10), scene=scene)

    E, G_E = g.tradeoff[len(g.tradeoff) // 2]  # the guarantee at half the margin
    assert E == pytest.approx(0.5 * plan.jaw_error_margin, rel=1e-9)
    cert = certified(0.5 * G_E, E)
    v = cert.vertex_tolerance
    assert v.judged and v.holds and not v.reasons
    t = cert.tolerance  # the certificate carries the guarantee, its trade-off and the breaking part
    assert t["jaw_error"] == E and t["vertex_tolerance_guaranteed"] == G_E
    assert [(x["jaw_error"], x["vertex_tolerance"]) for x in t["tradeoff"]] == list(g.tradeoff)
    assert t["breaking_part"]["vertex_error"] == B and t["breaking_part"]["hull"] == b.hull.tolist()
    assert t["guaranteed_over_breaking"] == pytest.approx(G_E / B)
    assert t["sampled"]["failures"] == 0  # nothing sampled within the proof fails either
    v = certified(2 * B).vertex_tolerance
    assert v.judged and not v.holds and v.reasons[0].startswith("refuted"), v.reasons
    v = certified(math.sqrt(G * B)).vertex_tolerance  # neither proven nor refuted by the breaking part
    assert v.judged and not v.holds
    assert v.reasons[0].startswith("not proven") or v.reasons[0].startswith("refuted"), v.reasons


def _run(capsys, *argv):
    try:
        code = main([str(a) for a in argv])
    except SystemExit as exc:
        code = exc.code
    out, err = capsys.readouterr()
    return code, out, err


@pytest.fixture(scope="module")
def small_plan_file(tmp_path_factory):
    d = tmp_path_factory.mktemp("vg")
    part_path = d / "small.json"
    part_path.write_text(json.dumps({"units": "um", "vertices":
                                     random_polygon(SMALL[0], seed=SEED, index=SMALL[1]).tolist()}))
    plan_path = d / "plan.json"
    assert main(["plan", str(part_path), "-o", str(plan_path)]) == 0
    return d, plan_path


def test_cli_certify_vertex_tolerance_exit_codes_and_breaking_part(capsys, small_plan_file):
    from squeezeroll.planner.plan_file import read_plan

    d, plan_path = small_plan_file
    plan, mech = read_plan(plan_path)
    rep = replay(mech, plan.operations, start_orientations(mech, plan.start))
    G = vertex_guarantee(mech, plan, rep).vertex_tolerance
    assert G > 0
    cert_path, broken_path = d / "cert.json", d / "broken.json"
    code, out, err = _run(capsys, "certify", plan_path, "--vertex-tolerance", 0.5 * G, "--samples", 20,
                          "-o", cert_path, "--breaking-part", broken_path)
    assert code == 0, out + err
    assert "guaranteed vertex tolerance" in out and "[ok] proven: hull vertices off by up to" in out
    t = json.loads(cert_path.read_text())["vertex_tolerance"]
    b = t["breaking_part"]
    assert t["vertex_tolerance_guaranteed"] == pytest.approx(G, rel=1e-12) and b is not None

    code, out, err = _run(capsys, "certify", plan_path, "--vertex-tolerance", 2 * b["vertex_error"], "--samples", 20)
    assert code == 1, out + err
    assert "refuted" in out and "NOT CERTIFIED" in out

    broken = load_part(broken_path)  # the breaking part, as a part file: its vertices in nominal numbering
    assert np.allclose(broken.vertices, b["hull"], rtol=0, atol=1e-12)
    moved = np.hypot(*(np.asarray(b["hull"]) - mech.hull).T)
    assert moved.max() <= b["vertex_error"] * (1 + REL)
    equivalent = tuple((tuple(q["labels"][0]), tuple(q["labels"][1]), q["angle_rad"])
                       for q in t.get("equivalent_final_states", []))
    want = labelled_outcome(plan, mech.hull, equivalent)
    got = labelled_outcome(plan, np.asarray(broken.vertices, dtype=float), equivalent, want)
    assert got is not None and got != want
    assert [list(x) for x in got] == b["final_labels"]


def test_cli_certify_negative_jaw_error_is_one_line_of_bad_input(small_plan_file):
    _, plan_path = small_plan_file
    p = subprocess.run([sys.executable, "-m", "squeezeroll.tools.cli", "certify", str(plan_path),
                        "--vertex-tolerance", "0.001", "--jaw-error", "-1"],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 2
    assert "Traceback" not in p.stderr + p.stdout
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and "--jaw-error" in lines[0], p.stderr


def test_a_degenerate_perturbed_hull_is_skipped_and_nothing_else_is(small, monkeypatch):
    # A perturbed hull the exact mechanics refuse (DegenerateMechanics) has no outcome: the
    # breaking-part search skips it and goes on.  Any other error is a bug and surfaces.
    from squeezeroll.verify import tolerance
    part, mech, plan, _, g, b = small
    rep = replay(mech, plan.operations, start_orientations(mech, plan.start))
    events = plan_events(mech, plan, rep)

    def refusing(error):
        def build(hull):
            if np.array_equal(np.asarray(hull, dtype=float), mech.hull):
                return Mechanics(hull)
            raise error
        return build
    monkeypatch.setattr(tolerance, "Mechanics", refusing(DegenerateMechanics("too close to degenerate")))
    assert labelled_outcome(plan, mech.hull + 1e-3) is None
    assert smallest_breaking_part(plan, mech, events, equivalent=g.equivalent) is None  # nothing else breaks it
    monkeypatch.setattr(tolerance, "Mechanics", refusing(AssertionError("a bug")))
    with pytest.raises(AssertionError, match="a bug"):
        smallest_breaking_part(plan, mech, events, equivalent=g.equivalent)
