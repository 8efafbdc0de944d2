"""verify/contact_wrench.py and verify/roll_friction.py: the friction program on the Drake scene, at single
poses and along rolls, against hand-derived optima."""
import math
from dataclasses import replace

import numpy as np
import pytest

from squeezeroll.models.drake.scene import build_scene, pose_scene
from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.hull import convex_hull
from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.part import make_part
from squeezeroll.verify.contact_wrench import FrictionOptions, FrictionProgram, find_contacts, min_friction_at
from squeezeroll.verify.roll_friction import roll_friction, roll_friction_closed_form, roll_pieces
from shapes import RECT, TRAPEZOID

#: Relative accuracy of every friction bound (the bisection's bracket is 5e-7 wide).
TOL_MU = 1e-6
#: g' = m |g| / N of the gravity cases below.
G_RATIO = 0.4


@pytest.fixture(scope="module")
def rect():
    part = make_part(RECT, units="um")
    return part, Mechanics(part.hull), build_scene(part=part, time_step=0.0)


def gravity_for(scene, ratio, direction):
    """Acceleration (part units / s^2, jaw frame) whose weight is ``ratio`` x the default preload."""
    preload = float(scene.scale.force_from_N(FrictionOptions().preload_N))  # scene force units
    a = ratio * preload / (scene.inertia.mass_kg * scene.scale.scene_per_part)
    return tuple(a * np.asarray(direction, dtype=float))


def test_rectangle_roll_needs_cot_of_the_contact_angle(rect):
    # Rolled from its long edge (theta = 0) by x = 2 the 3 x 1 rectangle pivots on (0,0) under (3,1):
    # the contact line leaves the jaw at atan(1/3), the two forces lie along it: mu = cot(atan(1/3)) = 3,
    # the largest over the roll (|cot beta| falls as the part turns).
    part, mech, scene = rect
    dut = roll_friction(mech, scene, 0.0, 2.0)
    assert dut.mu == pytest.approx(3.0, rel=TOL_MU)
    assert dut.mu_lo <= 3.0 <= dut.mu  # the certified bracket holds the truth
    assert dut.theta_worst == 0.0 and dut.achievable
    assert roll_friction_closed_form(mech, 0.0, 2.0) == (pytest.approx(3.0, rel=1e-15), 0.0)


@pytest.mark.parametrize("solver", ["drake", "cvxpy"])
def test_rectangle_program_is_infeasible_below_and_feasible_above_the_bound(rect, solver):
    part, mech, scene = rect
    context = scene.create_context()
    pose_scene(scene, context, 0.0)
    dut = FrictionProgram(scene, context, find_contacts(scene, context, dtheta_sign=+1), FrictionOptions(solver=solver))
    assert not dut.feasible(0.999 * 3.0)
    assert dut.feasible(1.001 * 3.0)
    f = dut.forces(1.001 * 3.0)  # forces of the checked solution: along the contact line (3, 1)
    lower = f[dut.contacts.jaw == 0].sum(axis=0)
    assert lower[1] == pytest.approx(1.0, rel=1e-9) and lower[0] == pytest.approx(3.0, rel=1e-3)


def test_rectangle_negative_roll_pivots_on_the_other_corners(rect):
    # x < 0 turns the part clockwise: it pivots on (3,0) under (0,1); U - L = (-3, 1), |cot beta| = 3.
    part, mech, scene = rect
    dut = roll_friction(mech, scene, 0.0, -2.0)
    assert dut.mu == pytest.approx(3.0, rel=TOL_MU)


def test_contacts_at_an_edge_orientation(rect):
    part, mech, scene = rect
    context = scene.create_context()
    pose_scene(scene, context, 0.0)
    both = find_contacts(scene, context)  # line contacts: both end vertices of each flat edge, at z = -/+ t/2
    assert sorted(both.vertex[both.jaw == 0]) == [0, 0, 1, 1] and sorted(both.vertex[both.jaw == 1]) == [2, 2, 3, 3]
    assert np.allclose(np.abs(both.p_WC[:, 2]), part.thickness / 2 * scene.scale.scene_per_part)
    assert np.allclose(both.n_W[both.jaw == 0], [0, 1, 0]) and np.allclose(both.n_W[both.jaw == 1], [0, -1, 0])
    assert np.abs(both.signed_distance).max() <= 1e-12
    ccw = find_contacts(scene, context, dtheta_sign=+1)  # just past theta = 0 turning counter-clockwise
    assert set(ccw.vertex[ccw.jaw == 0]) == {0} and set(ccw.vertex[ccw.jaw == 1]) == {2}
    cw = find_contacts(scene, context, dtheta_sign=-1)
    assert set(cw.vertex[cw.jaw == 0]) == {1} and set(cw.vertex[cw.jaw == 1]) == {3}
    # Flat on both edges the grasp needs no friction.
    assert min_friction_at(scene, 0.0, context=context).mu == 0.0


def test_a_jaw_that_does_not_touch_is_an_error(rect):
    part, mech, scene = rect
    context = scene.create_context()
    pose = pose_scene(scene, context, 0.3)
    scene.lower_jaw_joint.set_translation(scene.plant_context(context), pose.lower_jaw_y - 0.01)
    with pytest.raises(SqueezeRollError, match=r"the lower jaw must touch the part .* it is apart from it by 0.01"):
        find_contacts(scene, context)


def test_trapezoid_worked_example_needs_13_over_9():
    # docs/conventions.md: rolling the trapezoid from its state at 0, the upper contact switches to (4,2) at
    # theta = atan(1/7), where cot(beta) = 26/18 = 13/9.
    part = make_part(TRAPEZOID, units="um")
    mech = Mechanics(part.hull)
    dut = roll_friction(mech, build_scene(part=part, time_step=0.0), 0.0, 2.0)
    assert dut.mu == pytest.approx(13 / 9, rel=TOL_MU)
    assert dut.theta_worst == pytest.approx(math.atan(1 / 7), abs=1e-12)


@pytest.mark.slow  # hundreds of Drake programs: CI runs it
def test_drake_bound_equals_closed_form_on_random_rolls():
    # Random convex parts, random start orientations, random rolls up to half a revolution each way.
    rng = np.random.default_rng(20020511)
    count = 0
    for _ in range(20):
        pts = rng.uniform(-1, 1, size=(rng.integers(3, 9), 2)) * rng.uniform(0.5, 2.0, size=2)
        part = make_part(convex_hull(pts).vertices, units="um")  # random points: the part is their hull
        mech = Mechanics(part.hull)
        scene = build_scene(part=part, time_step=0.0)
        context = scene.create_context()
        for _ in range(5):
            theta0 = rng.uniform(0, 2 * math.pi)
            x = rng.uniform(-0.5, 0.5) * mech.X_rev
            expect, theta_expect = roll_friction_closed_form(mech, theta0, x)
            dut = roll_friction(mech, scene, theta0, x, context=context)
            assert dut.mu == pytest.approx(expect, rel=TOL_MU), (part.hull.tolist(), theta0, x)
            assert dut.mu_lo <= expect * (1 + 1e-12) and expect <= dut.mu * (1 + 1e-12)
            assert len(dut.evaluations) == 2 * len(roll_pieces(mech, theta0, x))
            count += 1
    assert count >= 100


def test_adhesion_lowers_the_bound(rect):
    # The two forces still lie along the contact line: tangential 3 N, normal N per jaw, and the cone
    # |ft| <= mu (fn + a) gives mu = 3 N / (N + a) = 2 for a = 0.5, N = 1.
    part, mech, scene = rect
    dut = roll_friction(mech, scene, 0.0, 2.0, FrictionOptions(adhesion_N=0.5e-6))
    assert dut.mu == pytest.approx(2.0, rel=TOL_MU)
    assert dut.theta_worst == 0.0


@pytest.mark.parametrize("direction", [(-1, 0), (1, 0)])
def test_gravity_along_the_jaws(rect, direction):
    # In the phase of the roll from 0 the centre of mass is the midpoint of L = (0,0), U = (3,1), so the
    # moment balance about it makes f_L - f_U parallel to U - L: with f_L = (a, N), f_U = (b, -N),
    # a - b = 2 N cot(beta) and a + b = m g (either sign): mu = cot(beta) + g'/2, largest at theta = 0:
    # 3 + 0.4/2 = 3.2 for gravity along -x and along +x alike.
    part, mech, scene = rect
    dut = roll_friction(mech, scene, 0.0, 2.0, FrictionOptions(gravity=gravity_for(scene, G_RATIO, direction)))
    assert dut.mu == pytest.approx(3.0 + G_RATIO / 2, rel=TOL_MU)
    assert dut.theta_worst == 0.0


@pytest.mark.parametrize("direction, expect", [
    ((0, -1), 3.0 * (1 - G_RATIO / 2) / (1 - G_RATIO)),  # down: upper jaw presses N - mg; mu = 4.0 there
    ((0, 1), 3.0 * (1 + G_RATIO / 2)),                    # up: the lower jaw's contact is the worst; 3.6
])
def test_gravity_across_the_jaws(rect, direction, expect):
    # f_L = (a, N), f_U = (b, -(N - gamma)), gamma = m g downwards: a + b = 0 and a - b = (2N - gamma) cot(beta),
    # so |a| = (1 - g'/2) 3 N at theta = 0; mu = max(|a| / N, |a| / (N - gamma)).
    part, mech, scene = rect
    dut = roll_friction(mech, scene, 0.0, 2.0, FrictionOptions(gravity=gravity_for(scene, G_RATIO, direction)))
    assert dut.mu == pytest.approx(expect, rel=TOL_MU)


@pytest.mark.parametrize("direction", [(-1, 0), (1, 0)])
def test_gravity_on_a_flat_grasp_needs_half_its_ratio(rect, direction):
    # Both long edges flat: each jaw presses N and the two jaws' friction carries m g: mu = m g / (2 N) = 0.2.
    part, mech, scene = rect
    opts = FrictionOptions(gravity=gravity_for(scene, G_RATIO, direction))
    assert min_friction_at(scene, 0.0, options=opts).mu == pytest.approx(G_RATIO / 2, rel=TOL_MU)


def test_weight_beyond_the_preload_is_not_achievable(rect):
    # Gravity down of 1.5 N: the upper jaw would have to pull; no friction helps.
    part, mech, scene = rect
    dut = min_friction_at(scene, 0.0, dtheta_sign=+1, options=FrictionOptions(gravity=gravity_for(scene, 1.5, (0, -1))))
    assert not dut.achievable and dut.mu == math.inf


def test_roll_with_gravity_is_no_less_than_dense_sampling():
    part = make_part([[-0.9, -0.2], [0.6, -0.7], [1.1, 0.5], [-0.3, 0.9]], units="um")
    mech = Mechanics(part.hull)
    scene = build_scene(part=part, time_step=0.0)
    context = scene.create_context()
    opts = FrictionOptions(gravity=gravity_for(scene, 0.5, (math.cos(2.0), math.sin(2.0))))
    dut = roll_friction(mech, scene, 0.3, 0.3 * mech.X_rev, opts, context=context)
    dense = [min_friction_at(scene, t, options=opts, context=context).mu
             for p in roll_pieces(mech, 0.3, 0.3 * mech.X_rev) for t in np.linspace(p.theta_a, p.theta_b, 12)[1:-1]]
    assert dut.mu >= max(dense) * (1 - TOL_MU)


@pytest.mark.parametrize("preload", [1e-3, 1.0, 1e3])
def test_preload_does_not_matter_without_gravity_or_adhesion(rect, preload):
    part, mech, scene = rect
    assert roll_friction(mech, scene, 0.0, 2.0, FrictionOptions(preload_N=preload * 1e-6)).mu == pytest.approx(3.0, rel=TOL_MU)


def test_scale_invariance():
    # The same outline in um and in mm, and the same physical part as 3000 x 1000 um, need the same mu.
    def mu(vertices, units, x, adhesion=0.0):
        part = make_part(vertices, units=units)
        return roll_friction(Mechanics(part.hull), build_scene(part=part, time_step=0.0), 0.2, x,
                             FrictionOptions(adhesion_N=adhesion * 1e-6)).mu
    base = mu(TRAPEZOID, "um", 3.0)
    assert mu(TRAPEZOID, "mm", 3.0) == pytest.approx(base, rel=TOL_MU)
    assert mu(np.array(TRAPEZOID) * 1000.0, "um", 3000.0) == pytest.approx(base, rel=TOL_MU)
    assert mu(TRAPEZOID, "mm", 3.0, adhesion=0.3) == pytest.approx(mu(TRAPEZOID, "um", 3.0, adhesion=0.3), rel=TOL_MU)


def test_drake_and_cvxpy_agree():
    part = make_part(TRAPEZOID, units="mm")
    scene = build_scene(part=part, time_step=0.0)
    context = scene.create_context()
    pose_scene(scene, context, 1.0)
    contacts = find_contacts(scene, context)
    for opts in (FrictionOptions(), FrictionOptions(adhesion_N=0.2e-6, gravity=gravity_for(scene, 0.3, (1, 0)))):
        a = FrictionProgram(scene, context, contacts, opts).bound()
        b = FrictionProgram(scene, context, contacts, replace(opts, solver="cvxpy")).bound()
        assert a.mu == pytest.approx(b.mu, rel=TOL_MU)


def test_zero_roll_needs_nothing(rect):
    part, mech, scene = rect
    assert roll_friction_closed_form(mech, 0.4, 0.0) == (0.0, 0.4)
    dut = roll_friction(mech, scene, 0.4, 0.0)
    assert dut.mu == 0.0 and dut.evaluations == []


@pytest.mark.parametrize("kwargs, message", [
    ({"preload_N": 0.0}, r"FrictionOptions: 'preload_N' must be a positive force \(N\); given 0.0"),
    ({"adhesion_N": -1.0}, r"'adhesion_N' must be a non-negative force \(N\); given -1.0"),
    ({"gravity": (1.0,)}, r"'gravity' must be two finite numbers"),
    ({"solver": "mosek"}, r"'solver' must be one of drake, cvxpy; given 'mosek'"),
])
def test_options_validate(kwargs, message):
    with pytest.raises(SqueezeRollError, match=message):
        FrictionOptions(**kwargs)


def test_options_round_trip():
    opts = FrictionOptions(preload_N=2e-6, gravity=(0.0, -9.81e6), adhesion_N=1e-7)
    assert FrictionOptions.from_dict(opts.to_dict()) == opts
    with pytest.raises(SqueezeRollError, match=r"unknown FrictionOptions field\(s\) \['mu'\]"):
        FrictionOptions.from_dict({"mu": 1})


def test_lifted_start_orientations_give_the_same_need():
    # theta and theta + 2 pi k are one orientation; round-off of the lifted angle must not add a phase.
    part = make_part(TRAPEZOID, units="um")
    mech = Mechanics(part.hull)
    for theta in mech.edge_theta:
        for x in (2.0, -2.0, 30.0, -30.0):
            expect = roll_friction_closed_form(mech, theta, x)[0]
            for k in (1, -2, 5):
                assert roll_friction_closed_form(mech, theta + 2 * math.pi * k, x)[0] == pytest.approx(expect, rel=1e-12)


def test_gravity_acts_at_a_non_convex_parts_own_centre_of_mass():
    # The L-bracket [[0,0],[120,0],[120,20],[20,20],[20,80],[0,80]] (um) at theta = 0, rolling
    # counter-clockwise: lower contact L = (0,0), upper U = (20,80) (the hull's top edge's right
    # end), its own centre of mass c = (130/3, 70/3) (tests/test_part.py).  With f_L = (a, N),
    # f_U = (b, -N) and the weight G = (-g' N, 0) along -x at c, force balance a + b = g' N and the
    # moment about c, N (L_x - U_x) = a (L_y - c_y) + b (U_y - c_y), give
    # a = N ((U_x - L_x) + g' (U_y - c_y)) / (U_y - L_y) = N (20 + 0.4 x 170/3) / 80 = 8/15 N, and
    # b = (0.4 - 8/15) N: mu = 8/15.  The hull's centre (47.9, 30.9) would give 0.4955.
    part = make_part([[0, 0], [120, 0], [120, 20], [20, 20], [20, 80], [0, 80]], units="um")
    scene = build_scene(part=part, time_step=0.0)
    opts = FrictionOptions(gravity=gravity_for(scene, G_RATIO, (-1, 0)))
    assert scene.inertia.mass_kg == pytest.approx(part.density_kg_m3 * part.thickness * 3600 * 1e-18, rel=1e-12)
    dut = min_friction_at(scene, 0.0, dtheta_sign=+1, options=opts)
    assert dut.mu == pytest.approx(8 / 15, rel=TOL_MU)
