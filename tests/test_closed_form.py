"""verify/closed_form.py: the vectorised closed-form friction of rolls."""
import math

import numpy as np
import pytest

from squeezeroll.models.hull import convex_hull
from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.random_part import random_polygon
from squeezeroll.verify.closed_form import FrictionTable
from squeezeroll.verify.roll_friction import roll_friction_closed_form

import shapes

TOL_MU = 1e-9
RECT, TRAP = np.array(shapes.RECT, float), np.array(shapes.TRAPEZOID, float)


def test_rectangle_from_long_edge_needs_cot_of_diagonal():
    # From the long edge the contact line runs to the far top corner, at atan(1/3): cot = 3.
    # Rolling by 2 either way stays in that phase or its mirror, so both directions need 3.
    need = FrictionTable(Mechanics(RECT)).need([0.0], [2.0, -2.0])
    assert need.ravel() == pytest.approx([3.0, 3.0], abs=TOL_MU)


def test_rectangle_from_short_edge_needs_cot_of_steep_diagonal():
    mech = Mechanics(RECT)
    # From the short edge (state at pi/2) the contact line is at atan(3): cot = 1/3, for a roll
    # that stays inside the first phase (threshold 1).
    assert FrictionTable(mech).need([mech.F(math.pi / 2)], [0.5]).item() == pytest.approx(1 / 3, abs=TOL_MU)


def test_trapezoid_worst_roll_needs_13_over_9():
    # docs/conventions.md: the upper contact switches to vertex (4, 2) at theta = atan(1/7), where
    # cot(beta) = 26/18; a roll of 3.9 from the state at 0 passes it.
    mech = Mechanics(TRAP)
    assert FrictionTable(mech).need(mech.state_F[:1], [3.9]).item() == pytest.approx(13 / 9, abs=TOL_MU)


def test_zero_translation_needs_nothing():
    mech = Mechanics(TRAP)
    assert np.all(FrictionTable(mech).need(mech.state_F, [0.0]) == 0.0)


def test_equals_phase_by_phase_reference_on_random_rolls():
    rng = np.random.default_rng(3)
    worst = 0.0
    for i in range(40):
        mech = Mechanics(convex_hull(random_polygon(int(rng.integers(3, 13)), 11, i)).vertices)
        starts = np.concatenate([mech.state_theta, mech.edge_theta, rng.uniform(0, 2 * np.pi, 3)])
        xs = rng.uniform(-1.3, 1.3, 5) * mech.X_rev
        got = FrictionTable(mech).need(mech.F(starts), xs)
        for a, theta in enumerate(starts):
            for b, x in enumerate(xs):
                ref = roll_friction_closed_form(mech, float(theta), float(x))[0]
                worst = max(worst, abs(got[b, a] - ref) / max(ref, 1e-12))
    assert worst < 1e-9


def test_need_grows_with_translation():
    # The need is a supremum over the motion, and a longer roll covers a shorter one's motion.
    mech = Mechanics(convex_hull(random_polygon(9, 4, 0)).vertices)
    xs = np.linspace(0.01, mech.X_rev, 60)
    for sign in (1, -1):
        need = FrictionTable(mech).need(mech.state_F, sign * xs)
        assert np.all(np.diff(need, axis=0) >= -1e-12)
