"""trajectories/simulation.py, sim_config.py and sim_rig.py: the Drake simulation of a plan's
trajectory (SAP, point contact, mass-scaled) against the exact kinematics.

The default suite simulates a few starts; ``-m slow`` (CI runs it too) simulates all of them.
"""
import math

import numpy as np
import pytest

from squeezeroll.models.part import part_diagonal
from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.part import make_part
from squeezeroll.models.units import metres_per
from squeezeroll.planner.plan import make_plan
from squeezeroll.planner.replay import replay
from squeezeroll.trajectories.config import TrajectoryConfig
from squeezeroll.trajectories.jaw_trajectory import build_trajectory
from squeezeroll.trajectories.dynamic_need import dynamic_need
from squeezeroll.trajectories.run_plan import choose_starts, simulate_plan
from squeezeroll.trajectories.sim_config import SimulationConfig, resolve_simulation
from squeezeroll.trajectories.simulation import simulate_starts
from shapes import TRAPEZOID

#: Simulated final orientation vs the state's (deg): measured 0.01 deg; the judge allows 0.5.
TOL_FINAL_DEG = 0.1
#: How far the grip sinks the jaws into the part at rest, fraction of the diagonal.
TOL_SINK = 2e-3


@pytest.fixture(scope="module")
def trapezoid():
    part = make_part(TRAPEZOID, units="um", thickness=1.0)
    mech = Mechanics(part.hull)
    return part, mech, {s: make_plan(part, start=s, mech=mech) for s in ("any", "edges")}


def test_setup_scales_the_mass_to_the_inertia_ratio(trapezoid):
    part, mech, plans = trapezoid
    traj = build_trajectory(plans["any"], mech, TrajectoryConfig(landing_allowance=None))  # rolls without stops
    cfg = SimulationConfig()
    dut = resolve_simulation(cfg, traj)
    diag = part_diagonal(part)
    # The step: a thousandth of the diagonal at vmax (1 diag / s by default): 1 ms.
    assert dut.time_step == pytest.approx(cfg.step_fraction * diag / traj.resolved.vmax) == pytest.approx(1e-3)
    # Simulated mass x peak commanded acceleration = inertia_ratio x preload (SI).
    peak_a = max(a["peak_a"] for a in traj.limit_check()["axes"].values()) * metres_per("um")
    assert dut.part_mass_kg * peak_a == pytest.approx(cfg.inertia_ratio * traj.resolved.preload_N, rel=1e-12)
    assert dut.jaw_mass_kg == pytest.approx(cfg.jaw_mass_ratio * dut.part_mass_kg)
    assert dut.relaxation_time == pytest.approx(cfg.relaxation_steps * dut.time_step)
    assert dut.contact.contact_model == "point" and dut.contact.discrete_contact_approximation == "sap"
    assert dut.mass_scale > 1e9  # a 5 um silicon part weighs 4e-14 kg: its inertia is scaled up, not down


@pytest.mark.slow  # Drake simulation: CI runs it
def test_two_starts_end_in_their_planned_states_without_slipping(trapezoid):
    part, mech, plans = trapezoid
    plan = plans["edges"]
    traj = build_trajectory(plan, mech)
    thetas = traj.starts[[0, 5]]  # a state (theta = 0) and an unstable edge orientation (3.2835 rad)
    need = dynamic_need(traj).mu_simulated
    rep = simulate_starts(traj, SimulationConfig(mu=1.25 * need), thetas, workers=1, keep_logs=True)
    want = replay(mech, plan.operations, thetas).state_after[:, -1]
    for r, state in zip(rep.results, want):
        assert r.ok, (r.theta0, r.final_state, r.op_burst, r.grip_lost, r.diverged)
        assert r.final_state == state and abs(r.angle_error_deg) < TOL_FINAL_DEG
        assert max(r.op_burst[0]) < r.slip_limit
        # The log: the lower jaw starts open and ends on the state's width under the upper jaw, less the
        # contacts' compliance (measured 3e-3 um at the 1 uN grip: 6e-4 of the diagonal).
        assert r.log.lower_y[0] == pytest.approx(traj.y_open)
        width = float(mech.jaw_distance(mech.state_theta[state]))
        assert -r.log.lower_y[-1] == pytest.approx(width, abs=TOL_SINK * part_diagonal(part))
    assert rep.real_time_factor > 1.0


@pytest.mark.slow  # Drake simulation: CI runs it
def test_too_little_friction_slips_and_fails(trapezoid):
    # From theta = 0 the roll by -2.74 needs |cot beta| = 1.8 at its start; at mu = 1.2 the jaws slide.
    part, mech, plans = trapezoid
    traj = build_trajectory(plans["edges"], mech)
    rep = simulate_starts(traj, SimulationConfig(mu=1.2), traj.starts[:1], workers=1)
    r = rep.results[0]
    assert r.slipped and not r.ok
    assert max(r.op_burst[0]) > 5 * r.slip_limit


@pytest.mark.slow  # Drake simulation: CI runs it
def test_creep_and_bursts_are_judged_per_operation(trapezoid):
    # The same run judged three ways: as configured it holds; with an operation's total slip limit below
    # the creep it measured it fails as creep; with a burst limit below its largest burst, as slip.
    part, mech, plans = trapezoid
    traj = build_trajectory(plans["edges"], mech)
    config = SimulationConfig(mu=2.5)
    (held,) = simulate_starts(traj, config, traj.starts[:1], workers=1, keep_logs=True).results
    assert held.ok and held.failure is None
    total, burst = max(held.op_slip[0]), max(held.op_burst[0])
    diag = part_diagonal(part)
    assert 0 < burst < total < held.op_slip_limit
    from squeezeroll.trajectories.simulation import judge
    log = held.log
    crept = judge(traj, SimulationConfig(mu=2.5, op_slip_threshold=0.5 * total / diag), held.theta0, log, None,
                  0.0, 0.0, held.predicted_state)
    assert crept.slipped and crept.failure.startswith("creep in operation 1")
    burst_cfg = SimulationConfig(mu=2.5, slip_threshold=0.5 * burst / diag)
    slipped = judge(traj, burst_cfg, held.theta0, log, None, 0.0, 0.0, held.predicted_state)
    assert slipped.failure.startswith("slip in operation 1: a burst")


def test_slow_rolls_get_shorter_steps(trapezoid):
    # The step is step_fraction x diag per vmax, but no longer than the default speed's step scaled by the
    # slowest roll's speed over the default (a slowed roll, or a slow vmax), so that a roll creeps no further.
    from squeezeroll.trajectories.config import TrajectoryLimits
    part, mech, plans = trapezoid
    plan, diag = plans["edges"], part_diagonal(part)

    def step(**kw):
        kw.setdefault("landing_allowance", None)  # rolls without stops
        return resolve_simulation(SimulationConfig(), build_trajectory(plan, mech, TrajectoryConfig(**kw)))
    default = step()
    assert default.time_step == pytest.approx(2.5e-4 * diag / (0.25 * diag))  # 1 ms
    assert step(roll_vmax=(0.25 * diag / 4,)).time_step == pytest.approx(default.time_step / 4)
    slow = step(limits=TrajectoryLimits(vmax=0.1 * diag))
    assert slow.time_step == pytest.approx(default.time_step * 0.4) and slow.relaxation_time == default.relaxation_time
    fast = step(limits=TrajectoryLimits(vmax=1.0 * diag))
    assert fast.time_step == pytest.approx(default.time_step / 4)
    assert fast.relaxation_time == pytest.approx(default.relaxation_time / 4)
    # A roll that stops where its edges land lasts longer than the one move: its step is as much shorter.
    traj = build_trajectory(plan, mech)
    (roll,) = [ph for ph in traj.phases if ph.kind == "roll"]
    (one,) = [ph for ph in build_trajectory(plan, mech, TrajectoryConfig(landing_allowance=None)).phases
              if ph.kind == "roll"]
    assert len(roll.upper.profile.pieces) > 1 and roll.duration > one.duration
    stopped = resolve_simulation(SimulationConfig(), traj)
    assert stopped.time_step == pytest.approx(default.time_step * one.duration / roll.duration, rel=1e-9)
    assert stopped.relaxation_time == default.relaxation_time


@pytest.mark.slow  # Drake simulation: CI runs it
def test_a_slowed_roll_creeps_no_further(trapezoid):
    # A roll at a third of vmax gets a step a third as long (sim_config.resolve_simulation): SAP's creep
    # per step falls with dt^2, so the roll's total creep stays that of the full-speed roll.
    part, mech, plans = trapezoid
    plan = plans["edges"]
    full = build_trajectory(plan, mech, TrajectoryConfig(landing_allowance=None))  # one move each, no stops
    slow = build_trajectory(plan, mech, TrajectoryConfig(roll_vmax=(full.resolved.vmax / 3,), landing_allowance=None))
    creep = []
    for traj in (full, slow):
        (r,) = simulate_starts(traj, SimulationConfig(mu=2.5), traj.starts[:1], workers=1).results
        assert r.ok, r.failure
        creep.append(max(r.op_slip[0]))
    assert resolve_simulation(SimulationConfig(), slow).time_step == pytest.approx(
        resolve_simulation(SimulationConfig(), full).time_step / 3)
    assert creep[1] < 1.5 * creep[0]


def test_relaxation_time_is_set_in_the_context(trapezoid):
    from pydrake.systems.analysis import Simulator

    from squeezeroll.trajectories.sim_rig import Rig
    part, mech, plans = trapezoid
    traj = build_trajectory(plans["any"], mech)
    setup = resolve_simulation(SimulationConfig(), traj)
    rig = Rig(setup, 1)
    context = Simulator(rig.diagram).get_mutable_context()
    rig.set_initial_state(context, 0, 0.4, traj.y_open)
    scene = rig.grippers[0].scene
    sg_context = scene.scene_graph.GetMyContextFromRoot(context)
    inspector = scene.scene_graph.get_query_output_port().Eval(sg_context).inspector()
    assert scene.part_geometry is None and len(scene.part_geometries) == part.n  # a sphere per vertex
    for gid in (*scene.part_geometries, scene.lower_jaw_geometry):
        tau = inspector.GetProximityProperties(gid).GetProperty("material", "relaxation_time")
        assert tau == pytest.approx(setup.relaxation_time)
    assert scene.part_joint.get_rotation(scene.plant.GetMyContextFromRoot(context)) == pytest.approx(0.4)


def test_start_choices(trapezoid):
    part, mech, plans = trapezoid
    assert np.array_equal(choose_starts(plans["edges"], mech, "all"), mech.edge_theta)
    assert len(choose_starts(plans["edges"], mech, "3")) == 3
    any_starts = choose_starts(plans["any"], mech, "all")  # one in every basin: each squeezes to its own state
    assert np.array_equal(mech.squeeze(any_starts), np.arange(mech.num_states))
    assert np.all((0 <= any_starts) & (any_starts < 2 * math.pi))
    assert len(choose_starts(plans["any"], mech, "5")) == 5
    with pytest.raises(SqueezeRollError, match=r"starts must be 'all' or a positive integer; given 'some'"):
        choose_starts(plans["any"], mech, "some")


def test_config_validates(trapezoid):
    with pytest.raises(SqueezeRollError, match=r"'contact_model' must be one of point, hydroelastic_with_fallback"):
        SimulationConfig(contact_model="tamsi")
    with pytest.raises(SqueezeRollError, match=r"SimulationConfig: 'inertia_ratio' must be a positive number"):
        SimulationConfig(inertia_ratio=0.0)


def test_default_friction_is_a_margin_over_the_need_at_speed(trapezoid):
    # The edges plan's roll needs 1.8 (= cot of the contact line from state 0); from some edge
    # orientations it lands an edge on the upper jaw, which at full speed would need more as
    # simulated (2.14), so the roll stops there and needs 1.8 at speed too.  simulate_plan adds 25 %
    # to the need at speed.
    part, mech, plans = trapezoid
    unstopped = dynamic_need(build_trajectory(plans["edges"], mech, TrajectoryConfig(landing_allowance=None)))
    assert unstopped.mu_simulated > 1.1 * 1.8
    sim = simulate_plan(plans["edges"], mech, starts="1", workers=1)
    assert sim.need.mu_static == pytest.approx(1.8, rel=1e-9)
    assert sim.need.mu_simulated == pytest.approx(1.8, rel=1e-5)
    assert sim.mu == pytest.approx(1.25 * sim.need.mu_simulated)
    assert sim.ok and sim.to_dict()["per_start"][0]["ok"]


@pytest.mark.slow
@pytest.mark.parametrize("start", ["edges", "any"])
def test_every_start_of_the_trapezoid_plans(trapezoid, start):
    part, mech, plans = trapezoid
    sim = simulate_plan(plans[start], mech, starts="all")
    bad = [(r.theta0, r.final_state, r.predicted_state, r.op_burst, r.grip_lost)
           for r in sim.report.results if not r.ok]
    assert sim.ok, bad
    assert len(sim.report.results) == (len(mech.edge_theta) if start == "edges" else mech.num_states)
