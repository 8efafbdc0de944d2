"""The etch-bias guarantee proven cell by cell along the bias: verify/bias_cells.py.

Soundness: every member with a bias in [-B, B], replayed with its own mechanics (planner/replay.py
on the biased hull) from every start of the plan's convention, ends within the proven pose band of
the nominal final class, and so in its pose.  The members tried are those at 0, +-B, random biases,
and every cell's two ends and the biases just inside them.  Tightness: against the smallest breaking
bias the scan finds (verify/tolerance.py), an upper bound on the true tolerance.
"""
import functools

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from squeezeroll.models.formats.part_files import bundled_part
from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.part import make_part
from squeezeroll.models.pose_bands import ToleranceClass, biased_hull
from squeezeroll.models.random_part import random_polygon
from squeezeroll.planner.plan import make_plan
from squeezeroll.planner.replay import replay, start_orientations
from squeezeroll.verify.bias_cells import prove_bias_cell
from squeezeroll.verify.tolerance import member_poses, pose_errors, smallest_breaking_scalar
from squeezeroll.verify.vertex_guarantee import final_class, largest_bias, largest_proven, largest_upper

#: Round-off allowed between the proven band and a member's replayed pose (rad).
POSE_TOL = 1e-9
#: Random 12-gons (seed 2002) whose default plans break at some bias the scan finds.
BROKEN_12GONS = (3, 6, 11)
#: The one of them the default run tries.
QUICK_12GON = 11
#: Each of them: guaranteed / smallest breaking bias found is at least this (the cells stop within
#: bias_cells.CELL_REL of what they can prove, and the proofs around each biased hull lose a little more).
TIGHT_RATIO = 0.9


@functools.lru_cache(maxsize=None)
def _planned(n, seed, index, start="any"):
    part = make_part(random_polygon(n, seed, index), units="um")
    mech = Mechanics(part.hull)
    plan = make_plan(part, start=start, mech=mech)
    return mech, plan, replay(mech, plan.operations, start_orientations(mech, plan.start))


def _members(bound, rng, count=4):
    """Biases (part units) to replay: 0, +-B, ``count`` uniform in [-B, B], every cell's ends and
    a relative 1e-6 inside each."""
    B = bound.value
    out = [0.0, -B, B, *rng.uniform(-B, B, count)]
    for lo, hi in bound.cells:
        step = 1e-6 * (hi - lo)
        out += [lo, lo + step, hi - step, hi]
    return [b for b in out if -B <= b <= B]


def _unsound(mech, plan, rep, bound, biases):
    """Biases whose member ends beyond the proven pose band (or out of its pose), with how far."""
    bad = []
    for b in biases:
        poses = member_poses(plan, biased_hull(mech.hull, b))
        assert poses is not None, f"the member at bias {b} is not a convex polygon"
        err, limit = pose_errors(mech, rep, poses)
        if err.max() > bound.pose_within_rad + POSE_TOL or np.any(err >= limit):
            bad.append((b, float(err.max()), bound.pose_within_rad))
    return bad


@settings(max_examples=4, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(n=st.integers(3, 12), index=st.integers(0, 10_000), start=st.sampled_from(["any", "edges"]))
def test_every_member_within_the_guarantee_ends_in_the_proven_band(n, index, start):
    mech, plan, rep = _planned(n, 31, index, start)
    bound = largest_bias(mech, plan, rep, ToleranceClass())
    if bound.value == 0:
        return
    assert bound.cells[0][0] <= -bound.value and bound.cells[-1][1] >= bound.value
    assert all(a[1] == b[0] for a, b in zip(bound.cells, bound.cells[1:]))
    assert _unsound(mech, plan, rep, bound, _members(bound, np.random.default_rng(index))) == []


@pytest.mark.slow
@pytest.mark.parametrize("index", range(200))
def test_every_member_within_the_guarantee_ends_in_the_proven_band_many_parts(index):
    mech, plan, rep = _planned(3 + index % 10, 47, index, ("any", "edges")[index % 2])
    bound = largest_bias(mech, plan, rep, ToleranceClass())
    if bound.value > 0:
        assert _unsound(mech, plan, rep, bound, _members(bound, np.random.default_rng(index), count=12)) == []


def test_with_a_jaw_error_every_roll_off_by_it_stays_in_the_band():
    mech, plan, rep = _planned(12, 2002, 11)
    E = 0.25 * rep.jaw_error_margin
    bound = largest_bias(mech, plan, rep, ToleranceClass(jaw_error=E))
    assert bound.value > 0 and bound.base.jaw_error == E
    for b in _members(bound, np.random.default_rng(0)):
        for x_off in (-E, E):
            err, limit = pose_errors(mech, rep, member_poses(plan, biased_hull(mech.hull, b), x_offset=x_off))
            assert err.max() <= bound.pose_within_rad + POSE_TOL and np.all(err < limit), (b, x_off)


@pytest.mark.parametrize("index", [pytest.param(i, marks=pytest.mark.slow) if i != QUICK_12GON else i for i in BROKEN_12GONS])
def test_the_guarantee_is_nearly_the_smallest_breaking_bias(index):
    mech, plan, rep = _planned(12, 2002, index)
    bound = largest_bias(mech, plan, rep, ToleranceClass())
    breaking = smallest_breaking_scalar(plan, mech, rep, "etch_bias", largest_upper(mech)["etch_bias"])
    assert breaking is not None
    # Sound: the breaking member lies beyond the guarantee; tight: not far beyond, and far beyond
    # what one proof around the drawing reaches (bisection on the class around the nominal hull).
    assert TIGHT_RATIO * abs(breaking.value) <= bound.value < abs(breaking.value)
    assert bound.value >= 2 * largest_proven(mech, plan, rep, ToleranceClass(), "etch_bias").value


def test_the_rectangle_is_guaranteed_nearly_to_where_it_ceases_to_exist():
    # The 30 x 10 um rectangle biased by b is (30 + 2b) x (10 + 2b): no part exists at b <= -5 um, so
    # no tolerance reaches 5 um; every smaller bias keeps a rectangle, which the plan orients (the scan
    # finds no other break).
    part = bundled_part("rectangle")
    mech = Mechanics(part.hull)
    plan = make_plan(part, mech=mech)
    rep = replay(mech, plan.operations, start_orientations(mech, plan.start))
    bound = largest_bias(mech, plan, rep, ToleranceClass())
    assert 0.95 * 5.0 <= bound.value < 5.0
    assert abs(smallest_breaking_scalar(plan, mech, rep, "etch_bias", largest_upper(mech)["etch_bias"]).value) >= 5.0 - 1e-6


def test_a_cell_around_a_breaking_bias_is_not_proven():
    mech, plan, rep = _planned(12, 2002, 6)
    b = smallest_breaking_scalar(plan, mech, rep, "etch_bias", largest_upper(mech)["etch_bias"]).value
    got = prove_bias_cell(mech, plan, rep, final_class(mech, rep), b - 1e-3 * abs(b), b + 1e-3 * abs(b))
    assert not got.proven and got.reason
