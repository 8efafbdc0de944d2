"""verify/landing.py and trajectories/dynamic_need.py: the friction a roll needs at speed.

Independent truths: the quasi-static limit (the closed form of roll_friction), the jump of the
centre of mass's vertical speed at a landing measured by finite differences of the exact roll
kinematics, monotonicity in speed and mass, and the allowance's bisection against its own
definition.  The simulation's agreement is in test_simulation_agreement.py.
"""
import math
from importlib import resources
from pathlib import Path

import numpy as np
import pytest

from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.part import make_part
from squeezeroll.models.formats.part_files import load_part
from squeezeroll.models.random_part import random_polygon
from squeezeroll.planner.plan import make_plan
from squeezeroll.trajectories.agreement import single_roll_trajectory, state_rolls
from squeezeroll.trajectories.config import TrajectoryConfig
from squeezeroll.trajectories.dynamic_need import dynamic_need, simulated_inertia
from squeezeroll.trajectories.jaw_trajectory import build_trajectory
from squeezeroll.verify.landing import LandingInertia, dynamic_roll_friction, landing_need, landings
from squeezeroll.verify.roll_friction import roll_friction_closed_form

PARTS = Path(str(resources.files("squeezeroll.models").joinpath("parts")))
#: Relative agreement of a finite-difference speed jump with the closed form.
TOL_FD = 1e-4
#: The landing model itself: rolls that do not stop where their edges land.
UNSTOPPED = TrajectoryConfig(landing_allowance=None)


@pytest.fixture(scope="module")
def triangle_roll():
    """The triangle's roll from state 0 forward: an edge lands on the upper jaw (the need at speed
    exceeds the bound there; reports/simulation_agreement.md)."""
    part = load_part(PARTS / "triangle.json")
    mech = Mechanics(part.hull)
    _, theta0, x = state_rolls(part, mech)[0]
    traj = single_roll_trajectory(part, mech, theta0, x, UNSTOPPED)
    return part, mech, theta0, x, traj, simulated_inertia(traj)


def upper_landing(mech, theta0, x):
    return next(lg for lg in landings(mech, theta0, x) if lg[2] == 1)


def test_the_need_at_zero_speed_is_the_quasi_static_one(triangle_roll):
    _, mech, theta0, x, _, inertia = triangle_roll
    mu, found = dynamic_roll_friction(mech, theta0, x, lambda s: 0.0, inertia)
    assert mu == pytest.approx(roll_friction_closed_form(mech, theta0, x)[0], rel=1e-12)
    assert any(lg.jaw == 1 for lg in found)


def test_the_need_grows_with_speed_and_mass(triangle_roll):
    _, mech, theta0, x, _, inertia = triangle_roll
    theta, _, _, verts = upper_landing(mech, theta0, x)
    speeds = np.linspace(0.0, 2.0, 21)
    needs = [landing_need(mech, theta, verts, v, inertia) for v in speeds]
    assert np.all(np.diff(needs) > 0)
    heavier = LandingInertia(**{**inertia.to_dict(), "mass_kg": 2 * inertia.mass_kg, "com_P": inertia.com_P})
    assert landing_need(mech, theta, verts, 0.5, heavier) > landing_need(mech, theta, verts, 0.5, inertia)


def test_the_speed_jump_matches_the_exact_kinematics(triangle_roll):
    # The centre of mass's height below the upper jaw, y(theta) = (R com)_y - max_i (R v_i)_y, has a kink at
    # an upper landing; the roll turns at omega = speed / d, so the vertical speed jumps by
    # omega * (y'(theta+) - y'(theta-)), which must be the model's |b_x - c_x| omega.
    part, mech, theta0, x, _, inertia = triangle_roll
    theta, _, _, (a, b, c) = upper_landing(mech, theta0, x)
    com = np.asarray(inertia.com_P)

    def height(t):
        R = np.array([[math.cos(t), -math.sin(t)], [math.sin(t), math.cos(t)]])
        return (R @ com)[1] - (mech.hull @ R.T)[:, 1].max()
    h = 1e-7
    jump = (height(theta + 2 * h) - height(theta + h)) / h - (height(theta - h) - height(theta - 2 * h)) / h
    R = np.array([[math.cos(theta), -math.sin(theta)], [math.sin(theta), math.cos(theta)]])
    bx, cx = (R @ mech.hull[b])[0], (R @ mech.hull[c])[0]
    assert abs(jump) == pytest.approx(abs(bx - cx), rel=TOL_FD)


def test_a_landing_on_the_lower_jaw_needs_nothing_more():
    # Rolls whose landings are all on the lower jaw need the quasi-static bound at any speed.
    found = 0
    for seed in range(30):
        part = make_part(random_polygon(6, 7, seed), units="um", name=f"p{seed}")
        mech = Mechanics(part.hull)
        for _, theta0, x in state_rolls(part, mech):
            if landings(mech, theta0, x) and all(lg[2] == 0 for lg in landings(mech, theta0, x)):
                traj = single_roll_trajectory(part, mech, theta0, x)
                mu, _ = dynamic_roll_friction(mech, theta0, x, lambda s: 1e3, simulated_inertia(traj))
                assert mu == pytest.approx(roll_friction_closed_form(mech, theta0, x)[0], rel=1e-12)
                found += 1
    assert found >= 5


def test_the_real_part_adds_little(triangle_roll):
    # The 40 um triangle weighs 6e-12 kg and the default silicon jaw 3e-10 kg: landing in 1 us at the default
    # speed, the jaw's impulse is 0.3 % of the grip and adds 7e-5 of the need.
    *_, traj, _ = triangle_roll
    need = dynamic_need(traj)
    assert need.mu_static < need.mu_physical < need.mu_static * (1 + 1e-4)
    assert need.mu_simulated > 1.05 * need.mu_static  # the simulation's scaled masses land hard
    assert need.mu_dynamic == need.mu_simulated


def test_inertia_is_validated():
    with pytest.raises(SqueezeRollError, match="'landing_time_s' must be a positive number"):
        LandingInertia(mass_kg=1.0, com_P=(0.0, 0.0), jaw_mass_kg=1.0, preload_N=1.0, landing_time_s=0.0,
                       length_unit_m=1.0)


@pytest.fixture(scope="module")
def pentagon_plan():
    part = make_part(random_polygon(5, 2002, 0), units="um", name="5-gon #0")
    mech = Mechanics(part.hull)
    return part, mech, make_plan(part, start="edges", mech=mech)


def test_an_allowance_stops_only_the_landings_above_it(pentagon_plan):
    # With an allowance F the rolls stop only where a landing would need more than (1 + F) x the quasi-static
    # need: the need at speed stays within it, and one step more (a smaller F) stops at least as often.
    _, mech, plan = pentagon_plan
    full = dynamic_need(build_trajectory(plan, mech, UNSTOPPED))
    excess = full.mu_dynamic / full.mu_static - 1.0
    for allowance in (0.5 * excess, 0.9 * excess, 1.1 * excess):
        traj = build_trajectory(plan, mech, TrajectoryConfig(landing_allowance=allowance))
        need = dynamic_need(traj)
        assert need.mu_dynamic <= (1 + allowance) * need.mu_static * (1 + 1e-12)
        (roll,) = [ph for ph in traj.phases if ph.kind == "roll"]
        assert (len(roll.upper.profile.pieces) > 1) == (allowance < excess)
    with pytest.raises(SqueezeRollError, match="'landing_allowance' must be"):
        TrajectoryConfig(landing_allowance=-0.1)


def test_roll_speeds_are_validated(pentagon_plan):
    _, mech, plan = pentagon_plan
    with pytest.raises(SqueezeRollError, match="gives 2 speed"):
        build_trajectory(plan, mech, TrajectoryConfig(roll_vmax=(0.1, 0.1)))
    with pytest.raises(SqueezeRollError, match="exceeds the speed limit"):
        build_trajectory(plan, mech, TrajectoryConfig(roll_vmax=(100.0,)))
    with pytest.raises(SqueezeRollError, match="'roll_vmax' must be a positive number"):
        TrajectoryConfig(roll_vmax=(-1.0,))


def test_a_roll_comes_to_rest_where_a_landing_would_bind(pentagon_plan):
    # The default trajectory stops each roll at the landings whose need at full speed exceeds the plan's
    # quasi-static need: there the jaw is at rest, so the need at speed is the quasi-static one.
    part, mech, plan = pentagon_plan
    unstopped = build_trajectory(plan, mech, UNSTOPPED)
    need_full = dynamic_need(unstopped)
    assert need_full.mu_dynamic > 1.1 * need_full.mu_static
    stopped = build_trajectory(plan, mech, TrajectoryConfig())
    need = dynamic_need(stopped)
    assert need.mu_dynamic == pytest.approx(need.mu_static, rel=1e-5)  # the speed profile is sampled (4001)
    assert need.mu_static == pytest.approx(need_full.mu_static, rel=1e-15)
    (roll,) = [ph for ph in stopped.phases if ph.kind == "roll"]
    (full,) = need_full.rolls
    binding = sorted({travel for travel, _, mu_p, mu_s in full.landing_speeds if max(mu_p, mu_s) > need.mu_static})
    assert binding and len(roll.upper.profile.pieces) == len(binding) + 1
    tau = np.linspace(0.0, roll.duration, 20001)
    p, v, _, _ = roll.upper.profile.evaluate(tau)
    for travel in binding:  # at rest where the edge lands
        at = np.argmin(np.abs(np.abs(p) - travel))
        assert abs(v[at]) < 1e-3 * roll.upper.profile.peaks()[0]
    assert p[-1] == pytest.approx(roll.upper.displacement, abs=1e-12)
    assert roll.duration > next(ph for ph in unstopped.phases if ph.kind == "roll").duration
    assert stopped.limit_check()["ok"]


def test_a_non_convex_parts_landings_use_its_own_mass_and_centre():
    # The L-bracket (tests/test_part.py): mass rho h 3600 um^2 (not the hull's 6600), centre of mass
    # (130/3, 70/3) um, in the physical and in the simulated inertia (there the density is scaled,
    # the centre kept), which are what every landing's need is computed with.
    from squeezeroll.trajectories.dynamic_need import physical_inertia
    part = make_part([[0, 0], [120, 0], [120, 20], [20, 20], [20, 80], [0, 80]], units="um")
    mech = Mechanics(part.hull)
    _, theta0, x = state_rolls(part, mech)[0]
    traj = single_roll_trajectory(part, mech, theta0, x, UNSTOPPED)
    phys, sim = physical_inertia(traj), simulated_inertia(traj)
    assert phys.mass_kg == pytest.approx(part.density_kg_m3 * part.thickness * 3600 * 1e-18, rel=1e-12)
    for inertia in (phys, sim):
        np.testing.assert_allclose(inertia.com_P, [130 / 3, 70 / 3], rtol=1e-12)
