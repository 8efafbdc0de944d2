"""trajectories/agreement.py: the simulated roll's least non-slipping friction against the bound of
verify/roll_friction.py (the Drake contact-wrench program).

Settings: SAP, point contact, dt = 1 ms, the default trajectory (vmax = 0.25 diagonal / s) and
simulation config (reports/simulation_agreement.md has the full table and why).  The fast test
brackets three rolls within 5 % (slip at 0.95 x the bound, none at 1.05 x); the slow one
bisects ten rolls on four parts.
"""
from importlib import resources
from pathlib import Path

import pytest

from squeezeroll.models.drake.scene import build_scene
from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.part import make_part
from squeezeroll.models.formats.part_files import load_part
from squeezeroll.models.random_part import random_polygon
from squeezeroll.trajectories.agreement import agreement_table, roll_slip, single_roll_trajectory, state_rolls
from squeezeroll.trajectories.config import TrajectoryConfig
from squeezeroll.trajectories.sim_config import SimulationConfig
from squeezeroll.verify.roll_friction import roll_friction

PARTS = Path(str(resources.files("squeezeroll.models").joinpath("parts")))
#: Agreement required between the simulated threshold and the bound.
TOL_AGREEMENT = 0.05


def part(name):
    return load_part(PARTS / f"{name}.json")


def bound_of(p, theta0, x):
    return roll_friction(Mechanics(p.hull), build_scene(part=p, time_step=0.0), theta0, x).mu


@pytest.mark.parametrize("name, theta0, x", [
    pytest.param("rectangle", 0.0, 40.0, marks=pytest.mark.slow),            # 30 x 10 from its long edge: pivots on a corner, needs cot(atan(1/3)) = 3
    pytest.param("trapezoid", 0.0, -5.775, marks=pytest.mark.slow),          # needs 1.8 at the start
    pytest.param("pentagon_fig6", 0.3752, -4.675, marks=pytest.mark.slow),   # needs 0.5617
])
def test_roll_slips_below_the_bound_and_holds_above(name, theta0, x):
    p = part(name)
    mech = Mechanics(p.hull)
    theta0 = float(mech.state_theta[int(mech.squeeze(theta0))])  # the state itself
    bound = bound_of(p, theta0, x)
    traj = single_roll_trajectory(p, mech, theta0, x)
    below, slip_below = roll_slip(traj, (1 - TOL_AGREEMENT) * bound, SimulationConfig())
    above, slip_above = roll_slip(traj, (1 + TOL_AGREEMENT) * bound, SimulationConfig())
    assert below and not above, (bound, slip_below, slip_above)
    assert slip_below > 3 * slip_above  # sliding stands out of the creep


def test_rectangle_bound_is_the_closed_form():
    # Rolled from its long edge the 30 x 10 rectangle pivots on (0, 0) under (30, 10): cot(atan(10/30)) = 3.
    assert bound_of(part("rectangle"), 0.0, 40.0) == pytest.approx(3.0, rel=1e-6)


@pytest.mark.slow
def test_ten_rolls_on_four_parts_agree_within_five_percent():
    # The benchmark's rolls (tools/bench/sim_agreement.py) on four parts; the triangle's edge-landing roll,
    # which agrees only when rolled slower (reports/simulation_agreement.md), is not among them.
    parts = [part("rectangle"), part("trapezoid"), part("pentagon_fig6"),
             make_part(random_polygon(12, 0, 0), units="um", name="12-gon")]
    rolls = [r for p in parts for r in state_rolls(p)][:10]
    rows = agreement_table(rolls)
    assert len(rows) >= 10 and len({r.part for r in rows}) >= 3
    for r in rows:
        assert r.slips_below and r.holds_above, r
        assert abs(r.relative_error) <= TOL_AGREEMENT, r


@pytest.mark.slow
def test_edge_landing_roll_needs_what_the_landing_model_says():
    # The triangle's roll from state 0 forward lands an edge on the upper jaw: at the default 0.25
    # diagonal/s the landing model says it needs 10 % more than the bound, and the simulated roll slips
    # at the bound and holds at 1.03 x the need at speed (reports/simulation_agreement.md, "Roll speed").
    from squeezeroll.trajectories.dynamic_need import dynamic_need

    p = part("triangle")
    mech = Mechanics(p.hull)
    _, theta0, x = state_rolls(p, mech)[0]
    traj = single_roll_trajectory(p, mech, theta0, x, TrajectoryConfig(landing_allowance=None))  # no stop
    bound = bound_of(p, theta0, x)
    need = dynamic_need(traj).mu_simulated
    assert need > 1.05 * bound
    assert roll_slip(traj, bound, SimulationConfig())[0]
    assert not roll_slip(traj, 1.03 * need, SimulationConfig())[0]
