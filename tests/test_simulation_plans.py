"""Simulated plans end where the certificate says (trajectories/run_plan.py), and when they cannot,
the output says why: the defects of random_polygon(6, 2002, 5)'s plan reproduced, and the need at
speed checked in Drake.

The Drake runs are slow (CI runs them); the resolution notes are plain functions.
"""
import math

import numpy as np
import pytest

from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.part import make_part, part_diagonal
from squeezeroll.models.random_part import random_polygon
from squeezeroll.planner.plan import make_plan
from squeezeroll.trajectories.agreement import agreement_plans, resolution_notes, roll_slip, single_roll_trajectory
from squeezeroll.trajectories.config import TrajectoryConfig
from squeezeroll.trajectories.dynamic_need import dynamic_need
from squeezeroll.trajectories.jaw_trajectory import build_trajectory
from squeezeroll.trajectories.run_plan import simulate_plan
from squeezeroll.trajectories.sim_config import SimulationConfig
from squeezeroll.trajectories.simulation import simulate_starts


#: The landing model itself: rolls that do not stop where their edges land.
UNSTOPPED = TrajectoryConfig(landing_allowance=None)


def random_part(n, index):
    part = make_part(random_polygon(n, 2002, index), units="um", name=f"{n}-gon #{index}")
    return part, Mechanics(part.hull)


@pytest.fixture(scope="module")
def hexagon():
    """random_polygon(6, 2002, 5): its start-edges plan s, r_-1.03 needs 1.403 and keeps 0.037 um from
    the threshold; at a compliant damping of 7.5 % of the preload at vmax a guarded ramp throws 4 of its
    12 starts past state 3 into state 4 by a vertex landing on the compliant upper jaw in the last squeeze."""
    part, mech = random_part(6, 5)
    plan = make_plan(part, start="edges", mech=mech)
    assert plan.paper_notation() == "s, r_-1.03"
    return part, mech, plan


@pytest.mark.slow
def test_the_hexagon_ends_in_its_planned_state_from_every_start(hexagon):
    part, mech, plan = hexagon
    sim = simulate_plan(plan, mech, mu=1.6134)  # 1.15 x the need, as in the report of the defect
    assert sim.need.mu_dynamic == pytest.approx(1.403, abs=1e-3)  # no edge lands on the upper jaw
    assert sim.ok, [(math.degrees(r.theta0), r.failure) for r in sim.report.results if not r.ok]
    assert not sim.unresolved


@pytest.mark.slow
def test_a_push_does_not_throw_the_part(hexagon):
    # At a damping of 7.5 % of the preload at vmax a guarded ramp throws 4 of 12 starts; the
    # push's own damper holds them even at 0.5 %.
    part, mech, plan = hexagon
    for damping in (0.075, 0.005):
        traj = build_trajectory(plan, mech, TrajectoryConfig(damping_fraction=damping))
        starts = mech.edge_theta[[4, 5]]  # 147.9 and 166.2 deg, which squeeze into state 3
        rep = simulate_starts(traj, SimulationConfig(mu=1.6134), starts, workers=2)
        assert all(r.ok and not r.flew for r in rep.results), [r.failure for r in rep.results]


def test_a_thrown_part_is_named_as_such():
    # A start whose squeeze left both jaws (flew) and ended in another state: the failure names the
    # operation that went wrong and the squeeze that threw it, not the next roll's slip.
    from squeezeroll.trajectories.simulation import StartResult
    r = StartResult(theta0=0.1, predicted_state=3, predicted_theta=0.5, final_theta=0.9, final_state=4,
                    angle_error_deg=23.0, slip=np.zeros((7, 2)), op_slip=[(0.0, 0.0), (0.0, 0.0)],
                    op_burst=[(0.0, 0.0), (0.0, 0.0)], slip_limit=1.0, op_slip_limit=1.0, grip_lost=[],
                    flew=[(5, "squeeze")], op_states=[(3, 3), (4, 3)], in_state=False, slipped=False, diverged=None,
                    sim_time_s=1.0, wall_time_s=1.0, phase_ops=(0, 0, 0, 1, 1, 1, 1),
                    op_friction=[(0.0, 0.0), (0.5, 0.5)], op_slides=[(0, 0), (0, 0)])
    assert r.failure == "kinematics: operation 2 ends in state 4, the plan in 3; thrown off both jaws in squeeze (phase 6)"


def test_a_margin_below_the_creep_limit_is_named():
    # random_polygon(9, 2002, 5) made with wells of 1e-3 diag: its plan keeps 5.7e-5 um from a threshold.
    part, mech = random_part(9, 5)
    plan = make_plan(part, start="edges", mech=mech, min_well_depth=1e-3 * part_diagonal(part))
    notes = resolution_notes(plan, mech)
    assert len(notes) == 1 and "from a threshold, less than the creep the simulation passes as no slip" in notes[0]


def test_a_well_below_the_contact_resolution_is_named():
    # random_polygon(9, 2002, 0): its start-edges plan ends in state 0, whose well is 3.4e-7 um deep.
    part, mech = random_part(9, 0)
    notes = resolution_notes(make_plan(part, start="edges", mech=mech), mech)
    assert any("state 0's well is 3.38e-07 um deep" in n for n in notes)


def test_the_agreement_parts_are_resolvable():
    for part, mech, plan, _ in agreement_plans(12):
        assert not resolution_notes(plan, mech), part.name


@pytest.mark.slow
def test_the_need_at_speed_is_what_the_simulation_needs():
    # random_polygon(5, 2002, 0): its roll lands an edge on the upper jaw.  Without a stop, at 1.1 x the
    # quasi-static need a start slides (1.567 is needed at the default speed) and at 1.03 x the need at speed
    # none does; the single roll holds at 1.03 x it.  With the stop (the default) 1.03 x the bound holds.
    part, mech = random_part(5, 0)
    plan = make_plan(part, start="edges", mech=mech)
    need = dynamic_need(build_trajectory(plan, mech, UNSTOPPED))
    assert need.mu_simulated > 1.1 * need.mu_static
    low = simulate_plan(plan, mech, mu=1.1 * need.mu_static, trajectory_config=UNSTOPPED)
    assert any(r.failure and r.failure.startswith(("slip in operation 1", "slide in operation 1"))
               for r in low.report.results)
    high = simulate_plan(plan, mech, mu=1.03 * need.mu_dynamic, trajectory_config=UNSTOPPED)
    assert high.ok, [(r.theta0, r.failure) for r in high.report.results if not r.ok]
    stopped = simulate_plan(plan, mech, mu=1.03 * need.mu_static)
    assert stopped.need.mu_dynamic == pytest.approx(need.mu_static, rel=1e-5)
    assert stopped.ok, [(r.theta0, r.failure) for r in stopped.report.results if not r.ok]
    before = mech.edge_theta[np.argmax([dynamic_need(build_trajectory(plan, mech, UNSTOPPED, starts=[t])).mu_simulated
                                     for t in mech.edge_theta])]
    traj = single_roll_trajectory(part, mech, float(before), plan.operations[0].x, UNSTOPPED)
    assert not roll_slip(traj, 1.03 * need.mu_simulated, SimulationConfig())[0]


@pytest.mark.slow
def test_random_plans_hold_at_a_margin_over_the_need_at_speed():
    # Three of the agreement parts whose rolls land an edge on the upper jaw.
    chosen = []
    for part, mech, plan, _ in agreement_plans(20):
        need = dynamic_need(build_trajectory(plan, mech, UNSTOPPED))
        if need.mu_simulated > 1.02 * need.mu_static:
            chosen.append((part, mech, plan, need))
        if len(chosen) == 3:
            break
    assert len(chosen) == 3
    for part, mech, plan, need in chosen:
        sim = simulate_plan(plan, mech, mu=1.05 * need.mu_dynamic, trajectory_config=UNSTOPPED)
        assert sim.ok, (part.name, [(r.theta0, r.failure) for r in sim.report.results if not r.ok])


@pytest.mark.slow
def test_landing_rolls_of_random_plans_hold_at_1_03_x_the_need_at_speed():
    # The three rolls (from states, start-any plans of the agreement parts) whose landings add the most
    # at speed: each slips at the quasi-static bound and holds at 1.03 x the need at speed.
    from squeezeroll.trajectories.agreement import plan_rolls
    rolls = []
    for part, mech, plan, _ in agreement_plans(10, start="any"):
        for _, theta0, x in plan_rolls(part, mech, plan):
            traj = single_roll_trajectory(part, mech, theta0, x, UNSTOPPED)
            need = dynamic_need(traj)
            rolls.append((need.mu_simulated / need.mu_static, traj, need))
    rolls.sort(key=lambda r: -r[0])
    assert rolls[2][0] > 1.05
    for _, traj, need in rolls[:3]:
        assert roll_slip(traj, need.mu_static, SimulationConfig())[0], traj.part.name
        assert not roll_slip(traj, 1.03 * need.mu_simulated, SimulationConfig())[0], traj.part.name
