"""planner/bottleneck.py with the friction cost: least-friction plans of any length."""
import numpy as np
import pytest

from squeezeroll.models.hull import convex_hull
from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.random_part import random_polygon
from squeezeroll.planner.bottleneck import least_bottleneck
from squeezeroll.planner.replay import replay
from squeezeroll.planner.problem import Problem
from squeezeroll.planner.search import search
from squeezeroll.verify.friction_objective import FRICTION_OBJECTIVE, set_need
from shapes import TRAPEZOID

TOL_MU = 1e-9


def _problem(mech, margin_fraction=1e-3):
    return Problem(mech=mech, placement="inner", min_margin=margin_fraction * mech.X_rev)


def _brute_force_min_max(problem, depth):
    """min over roll sequences of length <= depth (after the grasp squeeze) that collapse the
    states to one class, of the largest per-roll need; exhaustive over every cell."""
    mq = problem.num_classes
    if mq == 1:
        return 0.0  # the grasp squeeze alone orients it
    best = np.inf
    frontier = [(tuple(range(mq)), 0.0)]
    for _ in range(depth):
        nxt = {}
        for classes, value in frontier:
            pos = problem.mech.state_F[list(classes)]
            x, lo, hi, margin, images = problem.steps_from(pos, np.array(classes))
            cost = set_need(problem, pos, x)
            for c in range(len(x)):
                img = tuple(sorted(set(images[c].tolist())))
                v = max(value, float(cost[c]))
                if len(img) == 1:
                    best = min(best, v)
                elif v < nxt.get(img, np.inf) and v < best:
                    nxt[img] = v
        frontier = list(nxt.items())
    return best


@pytest.mark.parametrize("index", range(6))
def test_least_bottleneck_equals_exhaustive_search(index):
    mech = Mechanics(convex_hull(random_polygon(5, 21, index)).vertices)
    problem = _problem(mech)
    got = least_bottleneck(problem, lambda pos, x: set_need(problem, pos, x))
    depth = max(len(got.ops) - 1, 1) + 1  # the bottleneck plan's rolls, and one more
    assert got.exact
    assert got.value == pytest.approx(_brute_force_min_max(problem, depth), abs=TOL_MU)


def test_any_length_never_needs_more_than_the_shortest():
    for i in range(10):
        mech = Mechanics(convex_hull(random_polygon(8, 22, i)).vertices)
        problem = _problem(mech)
        shortest = search(problem, FRICTION_OBJECTIVE)
        best = least_bottleneck(problem, lambda pos, x: set_need(problem, pos, x))
        assert best.value <= shortest.objective_values[0] + TOL_MU


def test_bottleneck_plan_replays_to_one_class_and_its_value():
    mech = Mechanics(convex_hull(random_polygon(7, 23, 1)).vertices)
    problem = _problem(mech)
    best = least_bottleneck(problem, lambda pos, x: set_need(problem, pos, x))
    ops = best.ops
    rep = replay(mech, ops, mech.edge_theta)
    assert len({s % problem.num_classes for s in rep.final_states}) == 1
    # The value is the largest need of the rolls over the replayed sets before them.
    needs = [set_need(problem, mech.state_F[rep.sets[i - 1]], [op.x])[0]
             for i, op in enumerate(ops) if op.kind == "roll"]
    assert max(needs) == pytest.approx(best.value, abs=TOL_MU)


def test_trapezoid_minimum_friction_is_13_over_9():
    # docs/conventions.md worked example: the part's minimum friction coefficient (start any).
    mech = Mechanics(np.array(TRAPEZOID, float))
    problem = _problem(mech)
    best = least_bottleneck(problem, lambda pos, x: set_need(problem, pos, x))
    assert best.value == pytest.approx(13 / 9, abs=1e-9)


def test_no_plan_within_a_tiny_stroke_gives_none():
    mech = Mechanics(np.array(TRAPEZOID, float))
    problem = Problem(mech=mech, stroke=0.1, placement="inner", min_margin=0.01)
    assert least_bottleneck(problem, lambda pos, x: set_need(problem, pos, x)) is None

