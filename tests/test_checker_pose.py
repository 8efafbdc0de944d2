"""verify/checker_pose.py, the checker's final test of a tolerance class, and certify's
(planner/band_replay.reach), against the definition checked point by point: a zone is in a
state's pose when every point of it lies nearer that state than its pose limit, on the circle.
"""
import math
from fractions import Fraction

import numpy as np
import pytest
from flint import arb, fmpq
from hypothesis import assume, given, settings, strategies as st

from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.pose_bands import pose_limits
from squeezeroll.models.random_part import random_polygon
from squeezeroll.planner.band_replay import reach
from squeezeroll.verify import checker  # noqa: F401 - sets the balls' precision, as the checker runs
from squeezeroll.verify.checker_pose import final_pose, in_pose, pose_limits as ball_limits

#: Points per zone of the brute-force test.
POINTS = 4001
#: Ends nearer a pose's edge than this (rad) are left out: the brute force cannot tell.
EDGE_RAD = 1e-6


def ball(x):
    return arb(fmpq(*Fraction(float(x)).as_integer_ratio()))


def circle_distance(a, b):
    """The angle (rad) on the circle between orientations a and b (floats or arrays)."""
    d = np.mod(np.asarray(a) - b, 2 * math.pi)
    return np.minimum(d, 2 * math.pi - d)


zones = st.tuples(st.floats(-20, 20), st.floats(0, 7), st.floats(0, 2 * math.pi), st.floats(0.01, math.pi / 2))


def _points(zone):
    """(lo, hi, centre, limit, the distances of POINTS points of [lo, hi] from centre on the circle)."""
    lo, width, centre, limit = zone
    return lo, lo + width, centre, limit, circle_distance(np.linspace(lo, lo + width, POINTS), centre)


def _clear_of_the_edge(d, limit):
    assume(abs(d[0] - limit) > EDGE_RAD and abs(d[-1] - limit) > EDGE_RAD)


@settings(max_examples=300, deadline=None)
@given(zone=zones)
def test_a_zone_is_in_a_pose_exactly_when_every_point_of_it_is(zone):
    lo, hi, centre, limit, d = _points(zone)
    _clear_of_the_edge(d, limit)
    got = in_pose(ball(lo), ball(hi), ball(centre), ball(limit))
    inside = bool(np.all(d < limit))
    assert (got is not None) == inside, (zone, got, d.max())
    if inside:  # the distance it gives is the farthest point's
        assert float(got.mid()) == pytest.approx(max(d[0], d[-1]), abs=1e-9)


@settings(max_examples=300, deadline=None)
@given(zone=zones)
def test_certifys_reach_bounds_every_point_of_the_zone(zone):
    lo, hi, centre, limit, d = _points(zone)
    r = reach(lo, hi, centre)
    assert r >= d.max() - 1e-12
    _clear_of_the_edge(d, limit)
    assert (r < limit) == bool(np.all(d < limit)), (zone, r)


def test_a_zone_round_the_circle_holding_every_state_is_in_no_pose():
    # The 4-gon's merged zone 1.5819..7.8145 rad (6.23 rad long): its ends lie 0.306 and 0.256 rad from
    # state 0 (at 1.275 rad; its pose limit 0.537), and it holds every state.
    mech = Mechanics(random_polygon(4, 3, 192))
    theta, final = mech.state_theta, (0, 3)
    zone = (1.58188, 7.81452)
    assert reach(*zone, theta[0]) > math.pi / 2 > pose_limits(mech)[0]
    assert final_pose([tuple(map(ball, zone))], [ball(t) for t in theta], final) is None
    narrow = (theta[0] - 0.1, theta[0] + 0.2)  # within 0.2 of state 0, its limit 0.537
    width = final_pose([tuple(map(ball, narrow))], [ball(t) for t in theta], final)
    assert float(width.mid()) == pytest.approx(0.2, abs=1e-12)


@pytest.mark.parametrize("n", [4, 7, 12])
def test_the_balls_pose_limits_are_the_tools(n):
    mech = Mechanics(random_polygon(n, 5, n))
    got = [float(b.mid()) for b in ball_limits([ball(t) for t in mech.state_theta])]
    assert got == pytest.approx(pose_limits(mech).tolist(), abs=1e-12)
