"""The need at speed on parts it was not fitted to, one test per cause found.

Causes, each checked against its own truth:

- a squeeze's guarded position ramp throws the part over a shallow rim when its lagging jaw catches
  up (the 8-gon random_polygon(8, 4321, 17)): squeezes are pushes (jaw_trajectory.py); the 8-gon
  holds at 1.03 x its need from every start and slips at 0.97 x;
- a landing's impulse: the simulation delivers it within a step or two, so the model's landing
  time is the step, an upper bound; rolls stop where a landing would bind
  (TrajectoryConfig.landing_allowance), and then need the closed form, which the simulation meets;
- point contact on a flat edge hops between its corners and chatters, locking tangential forces
  up to the friction cone in: the part touches by a sphere at each vertex
  (ContactConfig.part_contact), and a held state needs the closed form;
- slip seen by the forces: a landing can slide for a step by far less than a burst; the contact
  force on the friction cone is judged (simulation.SLIDE_TOL, slip.friction_used).

The quick tests are plain functions; the Drake runs are slow (CI runs them).
"""
import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.part import make_part
from squeezeroll.models.random_part import random_polygon, scaled_random_polygon
from squeezeroll.planner.plan import make_plan
from squeezeroll.trajectories.config import TrajectoryConfig
from squeezeroll.trajectories.dynamic_need import dynamic_need
from squeezeroll.trajectories.jaw_trajectory import build_trajectory, squeeze_time
from squeezeroll.trajectories.prediction import predict
from squeezeroll.trajectories.profiles import make_profile, make_stopping_profile
from squeezeroll.trajectories.run_plan import basin_starts, choose_starts
from squeezeroll.trajectories.sim_config import SimulationConfig
from squeezeroll.trajectories.simulation import simulate_starts
from squeezeroll.trajectories.slip import friction_used

#: The simulated friction used against the closed form where nothing lands at speed.
TOL_USED = 0.01


def _eight_gon_part():
    """random_polygon(8, 4321, 17) scaled to 40 um across: its default plan s, r_24.15, r_21.80."""
    part = make_part(scaled_random_polygon(8, 4321, 17, 40.0), units="um", name="8-gon #17")
    mech = Mechanics(part.hull)
    plan = make_plan(part, mech=mech)
    assert plan.paper_notation() == "s, r_24.15, r_21.80"
    return part, mech, plan


# ----------------------------------------------------------------------------- quick: the pieces
@pytest.mark.parametrize("tilt", [0.0, 0.05])
def test_friction_used_recovers_the_contact_forces(tilt):
    # Two known contact forces on the part: a at the lower jaw (normal +y), c at the upper (inward normal
    # (sin, -cos)); the logged generalized forces are the jaws' joint components and the part's sum.
    rng = np.random.default_rng(3)
    n_up = np.array([math.sin(tilt), -math.cos(tilt)])
    t_up = np.array([math.cos(tilt), math.sin(tilt)])
    ratio_a, ratio_c = rng.uniform(0.0, 1.5, 20), rng.uniform(0.0, 1.5, 20)
    N = rng.uniform(0.5, 2.0, 20)
    f_a = np.stack([ratio_a * N * rng.choice([-1, 1], 20), N], axis=1)
    f_c = (N * 1.3)[:, None] * (n_up[None, :] + (ratio_c * rng.choice([-1, 1], 20))[:, None] * t_up[None, :])
    lower_joint, upper_joint = -f_a[:, 1], -f_c[:, 0]  # the part's forces on the jaws, along their axes
    used = friction_used(lower_joint, upper_joint, f_a + f_c, 1e-3, upper_tilt_rad=tilt)
    assert used[:, 0] == pytest.approx(ratio_a, rel=1e-9, abs=1e-12)
    assert used[:, 1] == pytest.approx(ratio_c, rel=1e-9, abs=1e-12)
    none = friction_used(np.zeros(2), np.zeros(2), np.zeros((2, 2)), 1e-3, upper_tilt_rad=tilt)
    assert np.isnan(none).all()  # no contact: nothing used


@pytest.mark.parametrize("kind", ["scurve", "minjerk"])
def test_a_stopping_profile_rests_at_each_stop_and_keeps_the_limits(kind):
    stops = [0.7, 2.0, 2.05]
    dut = make_stopping_profile(kind, -3.0, stops, 1.0, 2.0, 20.0)
    assert len(dut.pieces) == 4 and dut.duration == pytest.approx(sum(p.duration for p in dut.pieces))
    p, v, a, _ = dut.evaluate(np.asarray(dut.t_starts[1:]))
    assert p == pytest.approx([-0.7, -2.0, -2.05], abs=1e-12) and np.all(np.abs(v) < 1e-12)
    t = np.linspace(-0.1, dut.duration + 0.1, 20001)
    p, v, a, j = dut.evaluate(t)
    assert p[0] == 0.0 and p[-1] == pytest.approx(-3.0, abs=1e-12) and np.all(np.diff(p) <= 1e-12)  # monotone
    assert np.allclose(np.gradient(p, t)[5:-5], v[5:-5], atol=2e-3)  # v is the derivative of p
    assert max(dut.peaks()[0], np.abs(v).max()) <= 1.0 * (1 + 1e-9)
    single = make_stopping_profile(kind, -3.0, [], 1.0, 2.0, 20.0)  # no stop: the one rest-to-rest move
    assert single.duration == pytest.approx(make_profile(kind, -3.0, 1.0, 2.0, 20.0).duration)
    assert dut.duration > single.duration
    assert dut.to_dict()["kind"] == "sequence" and len(dut.to_dict()["pieces"]) == 4


@settings(max_examples=25, deadline=None)
@given(n=st.integers(3, 12), seed=st.integers(0, 10_000))
def test_every_basin_gets_a_start(n, seed):
    mech = Mechanics(random_polygon(n, seed, 0))
    starts = basin_starts(mech)
    assert np.array_equal(mech.squeeze(starts), np.arange(mech.num_states))


def test_a_push_squeezes_every_start_to_its_state_within_its_phase():
    # The push's time law (prediction) reaches each state before the phase ends: the phase lasts the
    # free gap at the squeeze speed plus 1.5 x the longest squeeze (squeeze_time, the same law).
    part, mech, plan = _eight_gon_part()
    traj = build_trajectory(plan, mech)
    r = traj.resolved
    grasp = traj.phases[1]
    rolling = squeeze_time(mech, traj.starts, damping_N_s=r.damping_N_s, force_N=r.preload_N, speed=r.guarded_vmax)
    free = traj.d_max + r.approach_margin - float(np.min(mech.jaw_distance(traj.starts)))
    assert grasp.duration == pytest.approx(free / r.guarded_vmax + 1.5 * rolling)
    for th in traj.starts[::97]:
        p = predict(traj, th)
        assert p.state_after[1] == mech.squeeze(th)  # in its state at the end of the grasp
    # The law itself: never faster than the squeeze speed nor than the dampers let the preload turn it.
    th0 = float(traj.starts[5])
    target = float(mech.squeeze_theta(th0))
    t = np.linspace(grasp.t0, grasp.t1, 4001)
    p = predict(traj, th0, t)
    gap = -p.lower_y
    assert np.all(np.diff(gap) <= 1e-12) and -np.diff(gap).max() / np.diff(t)[0] <= r.guarded_vmax * (1 + 1e-6)
    assert p.theta[-1] == pytest.approx(target, abs=1e-9)


def test_the_default_trajectory_needs_the_closed_form_at_speed():
    part, mech, plan = _eight_gon_part()
    need = dynamic_need(build_trajectory(plan, mech))
    unstopped = dynamic_need(build_trajectory(plan, mech, TrajectoryConfig(landing_allowance=None)))
    assert unstopped.mu_dynamic > 1.05 * unstopped.mu_static  # the 8-gon lands hard when its rolls do not stop
    assert need.mu_dynamic == pytest.approx(need.mu_static, rel=1e-5) and need.mu_static == unstopped.mu_static


# ----------------------------------------------------------------------------- slow: Drake
@pytest.mark.slow
def test_the_8_gon_holds_at_1_03_and_slips_at_0_97():
    # A guarded ramp's catch-up throws the part over a 0.095 um rim from start 7; the push does not.
    part, mech, plan = _eight_gon_part()
    traj = build_trajectory(plan, mech)
    need = dynamic_need(traj)
    thetas = choose_starts(plan, mech, "all")
    hold = simulate_starts(traj, SimulationConfig(mu=1.03 * need.mu_dynamic), thetas, workers=2).results
    assert all(r.ok for r in hold), [r.failure for r in hold if not r.ok]
    assert not any(r.flew for r in hold)
    used = max(max(f) for r in hold for f in r.op_friction)
    assert used == pytest.approx(need.mu_static, rel=TOL_USED)  # the simulated need is the closed form
    worst = int(np.argmax([max(max(f) for f in r.op_friction) for r in hold]))
    tight = simulate_starts(traj, SimulationConfig(mu=0.97 * need.mu_dynamic), thetas[worst:worst + 1],
                            workers=1).results[0]
    assert not tight.ok and tight.slipped


@pytest.mark.slow
def test_a_landing_at_speed_needs_at_most_the_model_and_a_stopped_one_the_closed_form():
    # Plan 11 of the unseen-parts benchmark: r_25.35 from its edge orientations; from start 4 an edge lands
    # on the upper jaw.  Unstopped, the landing step uses at most the model's need (impulse in one step)
    # and more than the closed form; with the stop, the closed form, and it slides just below it.
    part = make_part(scaled_random_polygon(4, 296541, 11, 40.0), units="um", name="4-gon #11")
    mech = Mechanics(part.hull)
    plan = make_plan(part, start="edges", mech=mech)
    thetas = choose_starts(plan, mech, "all")
    unstopped = build_trajectory(plan, mech, TrajectoryConfig(landing_allowance=None))
    model = dynamic_need(unstopped)
    assert model.mu_dynamic > 1.1 * model.mu_static
    runs = simulate_starts(unstopped, SimulationConfig(mu=1.03 * model.mu_dynamic), thetas, workers=2).results
    used = max(max(f) for r in runs for f in r.op_friction)
    assert all(r.ok for r in runs) and model.mu_static * 1.05 < used <= model.mu_dynamic * (1 + TOL_USED)
    traj = build_trajectory(plan, mech)
    need = dynamic_need(traj)
    runs = simulate_starts(traj, SimulationConfig(mu=1.03 * need.mu_dynamic), thetas, workers=2).results
    assert all(r.ok for r in runs), [r.failure for r in runs if not r.ok]
    used = [max(max(f) for f in r.op_friction) for r in runs]
    assert max(used) == pytest.approx(need.mu_static, rel=TOL_USED)
    worst = int(np.argmax(used))
    tight = simulate_starts(traj, SimulationConfig(mu=0.97 * need.mu_dynamic), thetas[worst:worst + 1],
                            workers=1).results[0]
    assert tight.slipped


@pytest.mark.slow
def test_vertex_contact_holds_a_flat_edge_without_chatter():
    # Plan 10 of the unseen-parts benchmark (a triangle, r_-20.48, r_18.74 from its edge orientations): each
    # state rests an edge flat on a jaw.  With the hull's single point contact the edge chatters between its
    # corners and the rolls after it use more than their need (up to the whole cone); a sphere at each vertex holds it still, and
    # the rolls use their closed-form need.
    part = make_part(scaled_random_polygon(3, 296541, 10, 40.0), units="um", name="3-gon #10")
    mech = Mechanics(part.hull)
    plan = make_plan(part, start="edges", mech=mech)
    traj = build_trajectory(plan, mech)
    need = dynamic_need(traj)
    thetas = choose_starts(plan, mech, "all")
    mu = 1.5 * need.mu_static
    runs = {contact: simulate_starts(traj, SimulationConfig(mu=mu, part_contact=contact), thetas, workers=2,
                                     keep_logs=True).results for contact in ("hull", "vertices")}

    def chatter(r):  # the lower jaw's force in the settling after the last squeeze, relative to the preload
        last = max(ph.index for ph in traj.phases if ph.kind == "settle" and traj.phases[ph.index - 1].kind == "squeeze")
        at = r.log.phase == last
        return float(np.std(r.log.lower_force_N[at])) / traj.resolved.preload_N
    assert max(chatter(r) for r in runs["hull"]) > 0.05
    assert max(chatter(r) for r in runs["vertices"]) < 1e-3
    static = [max(rl.mu_static for rl in need.rolls if rl.operation == op + 1) for op in range(len(plan.operations))]

    def excess(r):  # the most friction an operation used over its closed-form need
        return max(max(f) / s for f, s in zip(r.op_friction, static))
    assert all(r.ok for r in runs["vertices"]) and max(excess(r) for r in runs["vertices"]) < 1 + TOL_USED
    assert max(excess(r) for r in runs["hull"]) > 1.05  # measured 1.11 at this friction
