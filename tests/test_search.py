"""planner/search.py (with plan.py and replay.py): shortest sensorless plans.

Truth used here:
- the worked examples of docs/conventions.md and regular shapes (final set lcm(k, 2) states);
- a brute-force breadth-first search over arbitrary sets of state ids, with every distinct roll
  map (one probe in every cell of the thresholds, found here from Mechanics.thresholds, or the
  paper's probes), for random parts with up to 12 states;
- replays: planner/replay.py from dense random orientations, and an independent replay here that
  rolls the actual polygon in small steps and squeezes by grid descent of d;
- invariance under rotating, translating and scaling the part file.
"""
import math

import numpy as np
import pytest

from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.part import make_part
from squeezeroll.models.random_part import random_polygon
from squeezeroll.models.rollsets import MERGE_REL_TOL, paper_roll_set
from squeezeroll.planner.operations import Roll, Squeeze
from squeezeroll.planner.plan import make_plan
from squeezeroll.planner.replay import replay, start_orientations
from squeezeroll.planner.problem import Problem
from squeezeroll.planner.search import search, shortest_length
from shapes import RECT, TRAPEZOID, bfs_depth, regular, rot

TOL = 1e-9
TOL_PRINTED = 5e-7
#: Brute-force roll integrator (as in test_mechanics.py): global error O(dtheta^2).
BRUTE_DTHETA = 4e-3
#: Grid for the brute-force squeeze (rad per step = 2 pi / GRID).
GRID = 2 ** 16
START_ROLL = [(s, r) for s in ("any", "edges") for r in ("exact", "paper")]
#: Strokes (fractions of X_rev) cycled through by the brute-force comparison; the short ones
#: leave some parts without a plan that reaches one class.
STROKES = (1.0, 0.35, 0.1, 0.06)


def part_of(vertices, **kw):
    return make_part(vertices, units="um", **kw)


def mech_of(vertices):
    return Mechanics(part_of(vertices).hull)


def random_parts(count, max_states=12, seed=31):
    """(index, part, mech) for ``count`` random parts with at most ``max_states`` states (n = 3..10)."""
    out, index = [], 0
    while len(out) < count:
        part = part_of(random_polygon(3 + index % 8, seed, index))
        mech = Mechanics(part.hull)
        if mech.num_states <= max_states:
            out.append((index, part, mech))
        index += 1
    return out


# ------------------------------------------------------------------ brute-force search over sets
def merged(values, scale):
    t = np.sort(np.ravel(values))
    return t[np.concatenate([[True], np.diff(t) > MERGE_REL_TOL * scale])] if len(t) else t


def cell_probes(mech, thetas, stroke):
    """One translation inside every cell of [-stroke, stroke] cut by the thresholds of ``thetas``."""
    T = merged(np.concatenate([mech.thresholds(t, -stroke, stroke) for t in thetas]), mech.X_rev)
    ends = np.concatenate([[-stroke], T[(T > -stroke) & (T < stroke)], [stroke]])
    return 0.5 * (ends[:-1] + ends[1:])


def probes_for(mech, thetas, roll_set, stroke):
    if roll_set == "paper":
        p = paper_roll_set(mech)
        return p[np.abs(p) <= stroke]
    return cell_probes(mech, thetas, stroke)


def mask_of(states):
    return int(sum(1 << int(s) for s in set(np.ravel(states).tolist())))


def brute_shortest(mech, start, roll_set, stroke):
    """(smallest reachable set size, operations to first reach one) by BFS over all 2^m sets."""
    m = mech.num_states
    x = probes_for(mech, mech.state_theta, roll_set, stroke)
    maps = np.unique(mech.roll_state(mech.state_theta[None, :], x[:, None]), axis=0) if len(x) else np.zeros((0, m), int)
    masks = np.arange(1 << m)
    bits = (masks[:, None] >> np.arange(m)) & 1
    image = np.zeros((len(maps), 1 << m), dtype=np.int64)
    for k, f in enumerate(maps):
        image[k] = np.bitwise_or.reduce(bits * (1 << f.astype(np.int64)), axis=1)
    starts = {mask_of(range(m))}  # the grasp squeeze (any), or a first squeeze (edges)
    if start == "edges":
        xe = probes_for(mech, mech.edge_theta, roll_set, stroke)
        starts |= {mask_of(mech.roll_state(mech.edge_theta, xi)) for xi in xe}
    depth = bfs_depth(image, starts, m)
    reached = np.flatnonzero(depth > 0)
    sizes = bits[reached].sum(axis=1)
    smallest = int(sizes.min())
    length = int(depth[reached[sizes == smallest]].min())
    if start == "edges" and len(mech.edge_theta) == m and m == smallest:
        length = 0  # already in the goal without any operation
    return smallest, length


@pytest.fixture(scope="module")
def brute_parts():
    return random_parts(200)


@pytest.mark.parametrize("start, roll_set", START_ROLL)
def test_shortest_length_matches_brute_force_bfs_over_sets(brute_parts, start, roll_set):
    reached = unreached = 0
    for index, part, mech in brute_parts:
        stroke = STROKES[index % len(STROKES)] * mech.X_rev
        got = shortest_length(Problem(mech, start=start, roll_set=roll_set, stroke=stroke))
        smallest, length = brute_shortest(mech, start, roll_set, stroke)
        # asymmetric random parts: one class is a state and its pi twin
        if got is None:
            assert smallest > 2, (index, stroke)
            unreached += 1
        else:
            assert (smallest, length) == (2, got), (index, stroke)
            reached += 1
    assert reached >= 100 and unreached >= 5  # both outcomes really exercised


@pytest.mark.parametrize("start, roll_set", START_ROLL)
def test_plan_without_one_class_reaches_the_smallest_set_of_brute_force(brute_parts, start, roll_set):
    # A short stroke: where no plan reaches one class, the plan ends in the smallest set any plan
    # reaches, as early as possible.
    checked = 0
    for index, part, mech in brute_parts[:80]:
        stroke = 0.06 * mech.X_rev
        if shortest_length(Problem(mech, start=start, roll_set=roll_set, stroke=stroke)) is not None:
            continue
        smallest, length = brute_shortest(mech, start, roll_set, stroke)
        plan = make_plan(part, start=start, roll_set=roll_set, stroke=stroke, mech=mech)
        assert not plan.reaches_one_class
        assert (len(plan.final_states), plan.length) == (smallest, length), index
        checked += 1
    assert checked >= 5


def test_exact_roll_set_is_never_longer_than_paper(brute_parts):
    for index, part, mech in brute_parts:
        stroke = STROKES[index % len(STROKES)] * mech.X_rev
        for start in ("any", "edges"):
            exact = shortest_length(Problem(mech, start=start, roll_set="exact", stroke=stroke))
            paper = shortest_length(Problem(mech, start=start, roll_set="paper", stroke=stroke))
            if exact is None:
                assert paper is None, index
            else:
                assert paper is None or exact <= paper, index


def test_edges_start_is_never_longer_than_any_start(brute_parts):
    # A squeeze first is allowed under edges; under any it is compulsory.
    for index, part, mech in brute_parts[:60]:
        assert shortest_length(Problem(mech, start="edges")) <= shortest_length(Problem(mech, start="any"))


# ------------------------------------------------------------------ worked examples
def test_rectangle_shortest_plan_any_is_squeeze_and_one_roll():
    plan = make_plan(part_of(RECT), start="any")
    assert plan.length == 2
    assert [op.kind for op in plan.operations] == ["squeeze", "roll"]
    assert len(plan.final_states) == 2


def test_rectangle_shortest_plan_edges_is_one_roll():
    plan = make_plan(part_of(RECT), start="edges")
    assert plan.length == 1
    assert plan.operations[0].kind == "roll"


@pytest.mark.parametrize("start, roll_set", START_ROLL)
def test_rectangle_lengths_with_both_roll_sets(start, roll_set):
    mech = mech_of(RECT)
    assert shortest_length(Problem(mech, start=start, roll_set=roll_set)) == (2 if start == "any" else 1)


def test_trapezoid_any_is_length_2_with_roll_in_the_worked_interval():
    # Any x in (1.568929, 6.271602) takes states 0, 3 to 0 and 1, 2 to 2; it is the widest such
    # cell (4.70 against 3.52 for (-4.5, -0.980581)), so the margin tie-break picks its middle.
    part = part_of(TRAPEZOID)
    plan = make_plan(part, start="any")
    assert plan.length == 2
    x = plan.rolls[0]
    assert 1.568929 < x < 6.271602
    assert x == pytest.approx(0.5 * (1.568929 + 6.271602), abs=TOL_PRINTED)
    assert plan.sets == [[0, 1, 2, 3], [0, 2]]
    mech = Mechanics(part.hull)
    assert replay(mech, plan.operations[1:], mech.state_theta).state_after[:, 0].tolist() == [0, 2, 2, 0]


@pytest.mark.parametrize("x", [1.6, 3.9, 6.2])
def test_trapezoid_worked_interval_collapses_states(x):
    mech = mech_of(TRAPEZOID)
    assert mech.roll_state(mech.state_theta, x).tolist() == [0, 2, 2, 0]


def test_trapezoid_edges_is_one_roll_in_an_allowed_interval():
    mech = mech_of(TRAPEZOID)
    plan = make_plan(part_of(TRAPEZOID), start="edges")
    assert plan.length == 1
    x = plan.rolls[0]
    allowed = [(-4.5, -0.980581), (1.568929, 2.236068), (4.785578, 5.913023)]
    half = mech.X_rev / 2  # the pi twin of an allowed roll also ends in {0, 2}
    assert any(a + k * half < x < b + k * half for a, b in allowed for k in (-2, -1, 0, 1, 2))
    # widest allowed cell, least travel among equal margins: the middle of (-4.5, -0.980581)
    assert x == pytest.approx(-2.74029, abs=1e-5)
    assert plan.final_states == [0, 2]


@pytest.mark.parametrize("x, reaches", [(-2.74029, True), (1.9, True), (5.3, True), (3.5, False), (6.1, False)])
def test_trapezoid_edges_rolls_inside_and_outside_the_allowed_intervals(x, reaches):
    mech = mech_of(TRAPEZOID)
    rep = replay(mech, [Roll(x=x)], start_orientations(mech, "edges"))
    assert (rep.final_states == [0, 2]) == reaches


# ------------------------------------------------------------------ symmetric parts
SYMMETRIC = {
    "square": (regular(4), 4),
    "regular hexagon": (regular(6), 6),
    "equilateral triangle": (regular(3), 3),
    "rectangle": (np.array(RECT, float), 2),
}


@pytest.mark.parametrize("name", sorted(SYMMETRIC))
@pytest.mark.parametrize("start", ["any", "edges"])
def test_symmetric_part_is_oriented_up_to_its_symmetry(name, start):
    vertices, k = SYMMETRIC[name]
    part = part_of(vertices)
    mech = Mechanics(part.hull)
    plan = make_plan(part, start=start)
    assert plan.symmetry_order == k
    size = math.lcm(k, 2)
    assert plan.mechanical_symmetry_order == size
    if plan.length:
        assert len(plan.final_states) == size
        # the final states are one orbit: equally spaced by 2 pi / lcm(k, 2)
        theta = np.sort(mech.state_theta[plan.final_states])
        np.testing.assert_allclose(np.diff(np.append(theta, theta[0] + 2 * math.pi)), 2 * math.pi / size, atol=TOL)
    if k > 2 and plan.length:
        assert f"oriented up to its {k}-fold symmetry ({size} states)" in plan.oriented_up_to()


def test_square_needs_only_the_grasp_squeeze():
    # All four states are one class of the 4-fold symmetry.
    assert shortest_length(Problem(mech_of(regular(4)), start="any")) == 1


def test_square_edges_start_is_already_oriented():
    # Every edge orientation of a square is a state, all one class: the empty plan.
    assert shortest_length(Problem(mech_of(regular(4)), start="edges")) == 0
    assert make_plan(part_of(regular(4)), start="edges").length == 0


@pytest.mark.parametrize("k", [3, 4, 6])
def test_empty_plan_final_set_is_the_start_set(k):
    # Under the edges start a regular k-gon lies in one of its states, all of one class, so the
    # empty plan ends where it starts: in all lcm(k, 2) states.
    plan = make_plan(part_of(regular(k)), start="edges")
    size = math.lcm(k, 2)
    assert plan.final_states == list(range(size))
    assert f"oriented up to its {k}-fold symmetry ({size} states)" in plan.oriented_up_to()


# ------------------------------------------------------------------ replay
@pytest.mark.parametrize("start, roll_set", START_ROLL)
def test_every_plan_replays_to_its_final_set_from_dense_random_orientations(start, roll_set):
    for index, part, mech in random_parts(50, seed=41):
        plan = make_plan(part, start=start, roll_set=roll_set, mech=mech)
        assert plan.length == shortest_length(Problem(mech, start=start, roll_set=roll_set))
        theta0 = start_orientations(mech, start, samples=2000, seed=index)
        rep = replay(mech, plan.operations, theta0)
        assert rep.sets == plan.sets, index
        assert rep.final_states == plan.final_states
        assert len(plan.final_states) == 2


def test_any_plan_replays_from_orientations_near_every_edge_orientation():
    # The most delicate starts: just either side of each edge orientation.
    for index, part, mech in random_parts(30, seed=43):
        plan = make_plan(part, start="any", mech=mech)
        theta0 = np.concatenate([mech.edge_theta - 1e-9, mech.edge_theta + 1e-9])
        assert replay(mech, plan.operations, theta0).final_states == plan.final_states


class BruteForce:
    """Independent kinematics of one polygon: small-step rolls and grid-descent squeezes."""

    def __init__(self, hull):
        self.hull = np.asarray(hull, float)
        e = np.roll(self.hull, -1, axis=0) - self.hull
        phi = np.arctan2(e[:, 1], e[:, 0])
        self.E = np.mod(np.concatenate([-phi, math.pi - phi]), 2 * math.pi)
        self.h = 2 * math.pi / GRID
        t = np.arange(GRID) * self.h
        y = np.sin(t)[:, None] * self.hull[:, 0] + np.cos(t)[:, None] * self.hull[:, 1]
        d = y.max(axis=1) - y.min(axis=1)
        left, right = np.roll(d, 1), np.roll(d, -1)
        i = np.arange(GRID)
        nxt = np.where((left < d) & (left <= right), i - 1, np.where(right < d, i + 1, i)) % GRID
        for _ in range(20):
            nxt = nxt[nxt]
        self.sink = nxt

    def squeeze(self, theta):
        """Descend d on the grid, then snap to the exact edge orientation there (a state)."""
        t = self.sink[int(round((theta % (2 * math.pi)) / self.h)) % GRID] * self.h
        gap = np.abs(np.mod(self.E - t + math.pi, 2 * math.pi) - math.pi)
        assert gap.min() < 2 * self.h
        return float(self.E[np.argmin(gap)])

    def roll(self, theta0, x):
        P = self.hull @ rot(theta0).T
        theta, left, sgn = float(theta0), abs(float(x)), math.copysign(1.0, x)
        while left > 0:
            d0 = np.ptp(P[:, 1])
            dx = min(left, BRUTE_DTHETA * d0)
            dth = sgn * dx / np.ptp(self._turn(P, sgn * 0.5 * dx / d0)[:, 1])  # midpoint rule
            P = self._turn(P, dth)
            theta += dth
            left -= dx
        return theta

    @staticmethod
    def _turn(P, dth):
        """Rotate about the lower contact (leftmost lower vertex for a CCW roll); the lower jaw follows."""
        y = P[:, 1]
        low = np.flatnonzero(y <= y.min() + 1e-12 * np.ptp(P))
        pivot = P[low[np.argmin(math.copysign(1.0, dth) * P[low, 0])]]
        Q = (P - pivot) @ rot(dth).T + pivot
        return Q - [0.0, Q[:, 1].min()]

    def replay(self, operations, theta0):
        """Final orientations (rad in [0, 2 pi)) from each start; orientations after a squeeze are
        shared, so each distinct one is rolled once."""
        cache = {}

        def run(k, theta):
            if k == len(operations):
                return theta % (2 * math.pi)
            key = (k, round(theta, 9))
            if key not in cache:
                op = operations[k]
                after = theta if op.kind == "squeeze" else self.roll(theta, op.x)
                cache[key] = run(k + 1, self.squeeze(after))
            return cache[key]

        return np.array([run(0, t) for t in theta0])


@pytest.mark.parametrize("case", range(5))
def test_plans_replay_with_brute_force_kinematics(case):
    index, part, mech = [p for p in random_parts(40, seed=47) if p[2].num_states >= 6][case]
    start = ("any", "edges")[case % 2]
    plan = make_plan(part, start=start, roll_set=("exact", "paper")[case // 3], mech=mech)
    brute = BruteForce(part.hull)
    rng = np.random.default_rng(case)
    theta0 = brute.E.copy() if start == "edges" else rng.uniform(0, 2 * math.pi, 40)
    final = brute.replay(plan.operations, theta0)
    want = mech.state_theta[plan.final_states]
    gap = np.abs(np.mod(final[:, None] - want[None, :] + math.pi, 2 * math.pi) - math.pi).min(axis=1)
    assert (gap < 1e-6).all()
    assert len(plan.rolls) >= 1


# ------------------------------------------------------------------ margin
def set_thresholds(mech, thetas, x):
    return np.concatenate([mech.thresholds(t, x - mech.X_rev, x + mech.X_rev) for t in thetas])


def margins_by_hand(mech, plan, replayed_sets):
    """Distance from each commanded x to the nearest threshold of the orientations before it
    (every edge orientation before a first roll, else the replayed set of states)."""
    out = []
    for k, op in enumerate(plan.operations):
        if op.kind == "roll":
            before = mech.state_theta[replayed_sets[k - 1]] if k else mech.edge_theta
            out.append(float(np.min(np.abs(set_thresholds(mech, before, op.x) - op.x))))
    return out


@pytest.mark.parametrize("start, roll_set", START_ROLL)
def test_jaw_error_margin_is_the_distance_to_the_nearest_threshold(start, roll_set):
    for index, part, mech in random_parts(40, seed=53):
        plan = make_plan(part, start=start, roll_set=roll_set, mech=mech)
        rep = replay(mech, plan.operations, start_orientations(mech, start, samples=500))
        hand = margins_by_hand(mech, plan, rep.sets)
        if not hand:
            assert plan.jaw_error_margin is None
            continue
        assert plan.jaw_error_margin == pytest.approx(min(hand), abs=TOL * mech.X_rev)
        assert rep.jaw_error_margin == pytest.approx(min(hand), abs=TOL * mech.X_rev)


def test_trapezoid_margins_of_worked_plans():
    # any: the middle of (1.568929, 6.271602) is 2.351336 from either end;
    # edges: the middle of (-4.5, -0.980581) is 1.759710 from either end.
    part = part_of(TRAPEZOID)
    assert make_plan(part, start="any").jaw_error_margin == pytest.approx((6.271602 - 1.568929) / 2, abs=TOL_PRINTED)
    assert make_plan(part, start="edges").jaw_error_margin == pytest.approx((4.5 - 0.980581) / 2, abs=TOL_PRINTED)


@pytest.mark.parametrize("start", ["any", "edges"])
def test_a_roll_moved_across_a_threshold_changes_the_outcome(start):
    changed = 0
    for index, part, mech in random_parts(30, seed=59):
        plan = make_plan(part, start=start, mech=mech)
        rolls = [k for k, op in enumerate(plan.operations) if op.kind == "roll"]
        if not rolls:
            continue
        k = rolls[-1]
        x = plan.operations[k].x
        before = mech.state_theta[plan.sets[k - 1]] if k else mech.edge_theta
        T = np.unique(set_thresholds(mech, before, x))
        above = T[T > x]
        assert above[0] - x >= plan.jaw_error_margin - TOL
        x_new = 0.5 * (above[0] + above[1])  # just across the next threshold, before the one after
        ops = list(plan.operations)
        ops[k] = Roll(x=x_new)
        rep = replay(mech, ops, start_orientations(mech, start, samples=500))
        assert rep.final_states != plan.final_states
        # while any x inside the margin keeps it
        ops[k] = Roll(x=x + 0.99 * (above[0] - x))
        assert replay(mech, ops, start_orientations(mech, start, samples=500)).final_states == plan.final_states
        changed += 1
    assert changed >= 10


# ------------------------------------------------------------------ invariance
@pytest.mark.parametrize("start, roll_set", START_ROLL)
def test_plan_is_invariant_under_rotation_translation_and_scale(start, roll_set):
    rng = np.random.default_rng(61)
    for index, part, mech in random_parts(25, seed=67):
        scale = 10.0 ** rng.uniform(-4, 4)
        moved_v = scale * (part.vertices @ rot(rng.uniform(0, 2 * math.pi)).T) + rng.normal(size=2) * 100 * scale
        moved = part_of(moved_v)
        mech2 = Mechanics(moved.hull)
        assert mech2.X_rev == pytest.approx(scale * mech.X_rev, rel=1e-9)
        # thresholds (over all states) scale with the part
        T1 = np.sort(np.concatenate([mech.thresholds(t, -mech.X_rev, mech.X_rev) for t in mech.state_theta]))
        T2 = np.sort(np.concatenate([mech2.thresholds(t, -mech2.X_rev, mech2.X_rev) for t in mech2.state_theta]))
        np.testing.assert_allclose(T2 / scale, T1, rtol=0, atol=1e-8 * mech.X_rev)
        p1 = make_plan(part, start=start, roll_set=roll_set, mech=mech)
        p2 = make_plan(moved, start=start, roll_set=roll_set, mech=mech2)
        assert p2.length == p1.length
        assert len(p2.final_states) == len(p1.final_states)
        np.testing.assert_allclose(np.array(p2.rolls) / scale, p1.rolls, rtol=0, atol=1e-7 * mech.X_rev)
        if p1.jaw_error_margin is not None:
            assert p2.jaw_error_margin / scale == pytest.approx(p1.jaw_error_margin, rel=1e-6)


# ------------------------------------------------------------------ problem validation and search result
@pytest.mark.parametrize("kw, match", [
    ({"start": "random"}, r"Problem: 'start' must be one of any, edges; given 'random'"),
    ({"roll_set": "all"}, r"Problem: 'roll_set' must be one of exact, paper; given 'all'"),
    ({"stroke": -1.0}, r"Problem: stroke must be a positive length; given -1\.0"),
    ({"stroke": float("nan")}, r"Problem: stroke must be a positive length"),
])
def test_problem_rejects_bad_conventions(kw, match):
    from squeezeroll.models.errors import SqueezeRollError
    with pytest.raises(SqueezeRollError, match=match):
        Problem(mech_of(RECT), **kw)


def test_search_sets_follow_the_operations():
    for index, part, mech in random_parts(20, seed=71):
        res = search(Problem(mech, start="any"))
        assert len(res.sets) == len(res.ops)
        assert res.ops[0] == Squeeze()
        assert res.sets[0] == list(range(mech.num_states))
        assert res.reaches_one_class


def test_short_stroke_without_a_collapsing_plan_reports_the_smallest_set():
    # The rectangle's first thresholds are 1 and 3: with stroke 0.5 no roll changes anything.
    mech = mech_of(RECT)
    assert shortest_length(Problem(mech, start="any", stroke=0.5)) is None
    plan = make_plan(part_of(RECT), start="any", stroke=0.5)
    assert not plan.reaches_one_class
    assert plan.final_states == [0, 1, 2, 3]
    assert "not fully oriented" in plan.oriented_up_to()


def test_a_variant_shares_the_caches_that_do_not_depend_on_what_changed():
    # Problem.SHARED_CACHES names cached properties of Problem; variant hands each one on when
    # the fields it depends on agree, and computes it afresh when they do not.
    import functools
    base = Problem(Mechanics(make_part(TRAPEZOID, units="um").hull), start="any")
    for name in Problem.SHARED_CACHES:
        assert isinstance(getattr(Problem, name), functools.cached_property), name
        getattr(base, name)
    other = base.variant(start="edges")
    assert all(other.__dict__[name] is base.__dict__[name] for name in Problem.SHARED_CACHES)
    paper = base.variant(roll_set="paper")
    assert paper.__dict__["mechanical_symmetry_order"] == base.mechanical_symmetry_order
    assert "arcs" not in paper.__dict__ and "probes" not in paper.__dict__
