"""Gangs: N grippers driven by one trajectory in one Drake diagram (trajectories/simulation.py
``simulate_gang``), each with a part in its own random start orientation; no sensing, so one
plan serves them all and every part must end in the plan's final set."""
from importlib import resources
from pathlib import Path

import numpy as np
import pytest

from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.formats.part_files import load_part
from squeezeroll.planner.plan import make_plan
from squeezeroll.trajectories.run_plan import gang_starts, simulate_plan

PARTS = Path(str(resources.files("squeezeroll.models").joinpath("parts")))


@pytest.fixture(scope="module")
def trapezoid():
    part = load_part(PARTS / "trapezoid.json")
    mech = Mechanics(part.hull)
    return part, mech, make_plan(part, start="any", mech=mech)


@pytest.mark.slow  # over a second of Drake or a whole pipeline: CI runs it (README)
def test_gang_of_four_ends_in_the_final_set(trapezoid):
    part, mech, plan = trapezoid  # s, r_3.92: every orientation ends in state 0 or 2
    sim = simulate_plan(plan, mech, gang=4)
    rep = sim.report
    assert rep.gang and len(rep.results) == 4 and rep.workers == 1
    assert {r.final_state for r in rep.results} <= set(plan.final_states)
    assert all(r.ok for r in rep.results), [(r.theta0, r.final_state, r.op_burst) for r in rep.results]
    # One diagram, one clock: every gripper ran the same simulated time.
    assert len({r.sim_time_s for r in rep.results}) == 1 and rep.sim_time_s == pytest.approx(sim.trajectory.duration)


def test_gang_starts_are_random_and_reproducible(trapezoid):
    part, mech, plan = trapezoid
    a, b = gang_starts(plan, mech, 16), gang_starts(plan, mech, 16)
    assert np.array_equal(a, b) and len(np.unique(a)) == 16
    edges = gang_starts(make_plan(part, start="edges", mech=mech), mech, 16)
    assert set(np.round(edges, 12)) <= set(np.round(mech.edge_theta, 12))  # an edges plan assumes edge orientations


@pytest.mark.slow
def test_gang_of_sixteen_ends_in_the_final_set(trapezoid):
    part, mech, plan = trapezoid
    sim = simulate_plan(plan, mech, gang=16)
    finals = [r.final_state for r in sim.report.results]
    assert len(finals) == 16 and set(finals) <= set(plan.final_states) and sim.ok, finals
