"""A squeeze's guarded jaw that falls behind its ramp and catches it up (trajectories/squeeze_throw.py),
checked against the squeeze rate model it shares with squeeze_time and against the Drake simulation
of the part of issue 24, whose start 7 it throws into the wrong state.

The Drake runs are slow (CI runs them); the model is a plain function.
"""
import math

import numpy as np
import pytest

from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.part import make_part
from squeezeroll.models.random_part import scaled_random_polygon
from squeezeroll.planner.plan import make_plan
from squeezeroll.trajectories.config import TrajectoryConfig
from squeezeroll.trajectories.dynamic_need import dynamic_need
from squeezeroll.trajectories.jaw_trajectory import build_trajectory
from squeezeroll.trajectories.profiles import make_profile
from squeezeroll.trajectories.run_plan import choose_starts
from squeezeroll.trajectories.sim_config import SimulationConfig
from squeezeroll.trajectories.simulation import simulate_starts
from squeezeroll.trajectories.squeeze_throw import squeeze_catch_up

#: The simulated catch-up against the model's: orientation (deg) and relative spin and lag.
TOL_CATCH_DEG = 1.5
TOL_REL = 0.1


@pytest.fixture(scope="module")
def issue24():
    """random_polygon(8, 4321, 17) scaled to 40 um across, its default plan s, r_24.15, r_21.80 and trajectory."""
    part = make_part(scaled_random_polygon(8, 4321, 17, 40.0), units="um", name="8-gon #17")
    mech = Mechanics(part.hull)
    plan = make_plan(part, mech=mech)
    assert plan.paper_notation() == "s, r_24.15, r_21.80"
    traj = build_trajectory(plan, mech, TrajectoryConfig())
    return part, mech, plan, traj, dynamic_need(traj)


def _squeeze_after_roll_1(traj):
    return next(ph for ph in traj.phases if ph.kind == "squeeze" and ph.op == 1)


def test_a_jaw_that_keeps_up_with_its_ramp_never_catches_up(issue24):
    part, mech, plan, traj, _ = issue24
    ph = _squeeze_after_roll_1(traj)
    theta0 = math.radians(208.74)  # where roll 1 leaves the part (the simulated start of this squeeze)
    ramp = ph.lower.profile
    # A force 1e4 x the grip turns the part faster than the ramp everywhere: the jaw never falls behind.
    assert squeeze_catch_up(mech, theta0, ramp, force_N=1e4 * ph.lower.force_limit_N,
                            damping_N_s=ph.upper.damping_N_s) is None
    # A force 1e-6 x the grip never catches the ramp up before the squeeze's state: behind all the way.
    assert squeeze_catch_up(mech, theta0, ramp, force_N=1e-6 * ph.lower.force_limit_N,
                            damping_N_s=ph.upper.damping_N_s) is None
    # From the state itself there is no squeeze.
    assert squeeze_catch_up(mech, float(mech.state_theta[3]), ramp, force_N=ph.lower.force_limit_N,
                            damping_N_s=ph.upper.damping_N_s) is None


def test_a_catch_up_spins_the_part_faster_than_its_ramp_and_a_stronger_push_lags_less(issue24):
    part, mech, plan, traj, _ = issue24
    ph = _squeeze_after_roll_1(traj)
    theta0 = math.radians(208.74)
    N, c = ph.lower.force_limit_N, ph.upper.damping_N_s
    dut = squeeze_catch_up(mech, theta0, ph.lower.profile, force_N=N, damping_N_s=c)
    assert dut is not None and dut.omega_force > dut.omega_ramp and dut.lag_max > 0
    # It lies between the squeeze's start and its state (168.81 deg).
    assert float(mech.state_theta[3]) < dut.theta < theta0
    stronger = squeeze_catch_up(mech, theta0, ph.lower.profile, force_N=1.5 * N, damping_N_s=c)
    assert stronger is None or stronger.lag_max < dut.lag_max
    # A slower ramp runs less far ahead of the force.
    r = traj.resolved
    slow = make_profile(r.profile, ph.lower.displacement, 0.5 * r.guarded_vmax, r.amax, r.jmax)
    half = squeeze_catch_up(mech, theta0, slow, force_N=N, damping_N_s=c)
    assert half is None or half.lag_max < dut.lag_max


@pytest.fixture(scope="module")
def start7(issue24):
    """Start 7 of 16 (theta0 = 218.4 deg) at 1.05 x the need at speed, with its log."""
    part, mech, plan, traj, need = issue24
    theta0 = choose_starts(plan, mech, "all")[6]
    assert math.degrees(theta0) == pytest.approx(218.39, abs=0.01)
    rep = simulate_starts(traj, SimulationConfig(mu=1.05 * need.mu_dynamic), [theta0], workers=1, keep_logs=True)
    return theta0, rep.results[0]


@pytest.mark.slow
def test_the_issue_24_slip_is_a_squeeze_throw_into_the_wrong_state(issue24, start7):
    """What was reported as 'slip in operation 3' is the squeeze of roll 1 throwing the part past
    the far rim of state 3 (into state 2); roll 2 then starts from an orientation the plan does not
    hold, and regrips.  Fails with the old judge, which named the later slip."""
    part, mech, plan, traj, need = issue24
    _, res = start7
    assert not res.ok
    assert res.failure.startswith("kinematics: operation 2 ends in state 2, the plan in 3; thrown off both jaws "
                                  "in squeeze (phase 6; its jaw")
    assert res.op_states[1] == (2, 3) and (5, "squeeze") in res.flew


@pytest.mark.slow
def test_the_catch_up_model_agrees_with_the_simulated_squeeze(issue24, start7):
    part, mech, plan, traj, need = issue24
    _, res = start7
    log = res.log
    ph = _squeeze_after_roll_1(traj)
    at = np.flatnonzero(log.phase == ph.index)
    base = log.lower_y[at[0] - 1]
    command = base + ph.lower.position(log.times[at] - ph.t0)[0]
    lag = command - log.lower_y[at]  # how far the jaw is behind its ramp (um)
    spin = np.abs(np.gradient(log.theta[at], log.times[at]))
    caught = at[np.argmax(spin)]  # the catch-up ends at the fastest spin, before the snap
    dut = res.catch_ups[ph.index]
    assert dut.theta0 == pytest.approx(float(log.theta[at[0]]))
    assert math.degrees(dut.theta) == pytest.approx(math.degrees(log.theta[caught]), abs=TOL_CATCH_DEG)
    assert dut.omega_force == pytest.approx(spin.max(), rel=TOL_REL)
    assert dut.lag_max == pytest.approx(lag.max(), rel=TOL_REL)
    assert dut.omega_force > 2.5 * dut.omega_ramp  # the part spins far faster than its ramp lets it roll


@pytest.mark.slow
def test_the_throw_does_not_depend_on_friction_and_a_slower_squeeze_does_not_throw(issue24, start7):
    part, mech, plan, traj, need = issue24
    theta0, _ = start7
    more = simulate_starts(traj, SimulationConfig(mu=1.3 * need.mu_dynamic), [theta0], workers=1).results[0]
    assert (5, "squeeze") in more.flew  # thrown at 1.3 x too: not a friction shortfall
    slow = build_trajectory(plan, mech, TrajectoryConfig(guarded_speed_fraction=0.5))
    held = simulate_starts(slow, SimulationConfig(mu=1.05 * need.mu_dynamic), [theta0], workers=1).results[0]
    assert held.ok and not held.flew, held.failure


@pytest.mark.slow
@pytest.mark.xfail(strict=True, reason="issue 24: the squeeze after roll 1 throws start 7 over the 0.095 um rim of "
                                       "state 3; where a thrown part lands is not modelled (squeeze_throw.py)")
def test_the_issue_24_part_holds_at_1_03_x_its_need_from_every_start(issue24):
    part, mech, plan, traj, need = issue24
    rep = simulate_starts(traj, SimulationConfig(mu=1.03 * need.mu_dynamic), choose_starts(plan, mech, "all"),
                          workers=2)
    assert rep.ok, [(round(math.degrees(r.theta0), 1), r.failure) for r in rep.results if not r.ok]
