"""planner/linear.py: the paper's linear plan (one roll distance, repeated).

Truth: with x strictly between the second largest and the largest first positive threshold
t1 of the classes, every class but the one with the largest t1 advances by at least one per roll
and none passes it, so the squeeze and mq - 1 rolls orient the part (replayed here).
"""
import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.part import make_part
from squeezeroll.models.random_part import random_polygon
from squeezeroll.planner.linear import first_thresholds_of_states, linear_roll
from squeezeroll.planner.operations import Roll, Squeeze
from squeezeroll.planner.plan import make_plan
from squeezeroll.planner.replay import replay, start_orientations
from squeezeroll.planner.problem import Problem
from squeezeroll.planner.search import shortest_length
from shapes import RECT, TRAPEZOID

TOL = 1e-9


def part_of(vertices):
    return make_part(vertices, units="um")


@settings(max_examples=60, deadline=None)
@given(n=st.integers(3, 14), index=st.integers(0, 100_000), start=st.sampled_from(["any", "edges"]))
def test_linear_plan_orients_random_asymmetric_parts(n, index, start):
    part = part_of(random_polygon(n, 3, index))
    mech = Mechanics(part.hull)
    plan = make_plan(part, start=start, linear=True, mech=mech)
    rep = replay(mech, plan.operations, start_orientations(mech, start, samples=1000, seed=index))
    final = rep.final_states
    # one state and its pi twin
    assert len(final) == 2
    assert final[1] - final[0] == mech.num_states // 2
    assert rep.sets == plan.sets


@settings(max_examples=60, deadline=None)
@given(n=st.integers(3, 14), index=st.integers(0, 100_000))
def test_linear_plan_length_is_the_squeeze_and_mq_minus_one_rolls(n, index):
    part = part_of(random_polygon(n, 3, index))
    mech = Mechanics(part.hull)
    plan = make_plan(part, linear=True, mech=mech)
    mq = mech.num_states // 2  # asymmetric: classes are states modulo the pi turn
    assert plan.length == 1 + (mq - 1)
    assert [op.kind for op in plan.operations] == ["squeeze"] + ["roll"] * (mq - 1)
    assert len(set(plan.rolls)) <= 1
    # never shorter than the shortest plan
    assert plan.length >= shortest_length(Problem(mech, start="any"))


@settings(max_examples=40, deadline=None)
@given(n=st.integers(3, 14), index=st.integers(0, 100_000))
def test_linear_roll_lies_between_the_two_largest_first_thresholds(n, index):
    mech = Mechanics(part_of(random_polygon(n, 3, index)).hull)
    x, margin, rolls = linear_roll(Problem(mech))
    mq = mech.num_states // 2
    if mq == 1:
        assert (x, margin, rolls) == (None, None, 0)
        return
    # first positive thresholds of the class representatives, from Mechanics.thresholds
    t1 = np.sort([mech.thresholds(t, 0.0, mech.X_rev)[0] for t in mech.state_theta[:mq]])
    assert t1[-2] < x < t1[-1]
    assert x == pytest.approx(0.5 * (t1[-2] + t1[-1]), abs=TOL * mech.X_rev)
    assert rolls == mq - 1
    np.testing.assert_allclose(first_thresholds_of_states(mech)[:mq], [mech.thresholds(t, 0.0, mech.X_rev)[0]
                                                                     for t in mech.state_theta[:mq]], atol=TOL)


def test_rectangle_linear_plan():
    # First thresholds: 3 (long edge down) and 1 (short edge down): x = 2, one roll, margin 1.
    plan = make_plan(part_of(RECT), linear=True)
    assert plan.operations == (Squeeze(), Roll(x=2.0))
    assert plan.final_states == [0, 2]
    assert plan.jaw_error_margin == pytest.approx(1.0, abs=TOL)
    assert plan.linear


def test_trapezoid_linear_plan():
    # First thresholds 6.271602 (state 0) and 1.568929 (state 1): x is their mean.
    plan = make_plan(part_of(TRAPEZOID), linear=True)
    assert plan.rolls == [pytest.approx(0.5 * (6.271602 + 1.568929), abs=5e-7)]
    assert plan.final_states == [0, 2]


def test_square_linear_plan_is_the_grasp_squeeze():
    a = 2 * math.pi * np.arange(4) / 4
    plan = make_plan(part_of(np.column_stack([np.cos(a), np.sin(a)])), linear=True)
    assert plan.operations == (Squeeze(),)
    assert plan.jaw_error_margin is None


def test_linear_plan_beyond_the_stroke_is_an_error():
    # The rectangle's linear roll is 2; a stroke of 1.5 cannot do it.
    with pytest.raises(SqueezeRollError, match=r"the linear plan rolls by 2, beyond the stroke 1\.5"):
        make_plan(part_of(RECT), linear=True, stroke=1.5)
