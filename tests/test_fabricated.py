"""trajectories/fabricated.py without Drake: the commanded motion a fabricated part gets, and its starts.
(The simulations themselves: tests/test_simulation_cli.py, simulate --fabricated.)"""
import math

import numpy as np
import pytest

from squeezeroll.models.formats.part_files import bundled_part
from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.pose_bands import ToleranceClass
from squeezeroll.planner.plan import make_plan
from squeezeroll.trajectories.config import TrajectoryConfig, resolve
from squeezeroll.trajectories.fabricated import class_members, member_trajectory, reaching_config
from squeezeroll.trajectories.jaw_trajectory import build_trajectory
from squeezeroll.verify.tolerance import DrawnMember

TOL_LEN = 1e-9


@pytest.fixture(scope="module")
def rectangle():
    part = bundled_part("rectangle")  # 30 x 10 um
    mech = Mechanics(part.hull)
    return part, mech, make_plan(part, start="edges", mech=mech)


def test_the_open_gripper_clears_a_part_thicker_or_thinner_by_its_jaw_distance_change(rectangle):
    # The top edge raised by 0.3 um: the jaw distance grows by 0.3 cos(theta) at most (the top vertices'
    # heights in the jaw frame), largest flat on the long edge; so the approach and its clearance grow by
    # exactly 0.3 um over their defaults (2 %, 20 % of the diagonal).  A squeeze's push closes until the
    # part stops it, so it reaches the member without more.
    part, mech, plan = rectangle
    hull = mech.hull + np.where(mech.hull[:, 1:] > 5, [0.0, 0.3], [0.0, 0.0])
    config = reaching_config(plan, mech, [DrawnMember(hull, 0.0, 0.0, False)], TrajectoryConfig())
    base = resolve(TrajectoryConfig(), part)
    diag = math.hypot(30, 10)
    assert base.approach_margin == pytest.approx(0.02 * diag)
    assert config.approach_margin == pytest.approx(base.approach_margin + 0.3, abs=TOL_LEN)
    assert config.clearance == pytest.approx(base.clearance + 0.3, abs=TOL_LEN)


def test_a_fabricated_part_gets_the_nominal_commands_and_starts_at_its_own_edge_orientations(rectangle):
    # A member on the boundary of 0.5 um: its opposite edges are no longer parallel, so it has 8 edge
    # orientations where the drawing has 4; the trajectory's phases (the commanded motion) are the
    # drawing's, the part and its kinematics the member's.
    part, mech, plan = rectangle
    (member,), skipped = class_members(mech, ToleranceClass(vertex_error=0.5), 1)
    traj = build_trajectory(plan, mech)
    dut, starts = member_trajectory(traj, plan, member)
    assert skipped == 0 and member.on_boundary
    assert dut.phases == traj.phases and dut.operations == traj.operations
    assert np.allclose(dut.part.hull[np.lexsort(dut.part.hull.T[::-1])],
                       member.hull[np.lexsort(member.hull.T[::-1])])
    assert len(mech.edge_theta) == 4 and len(starts) == 8
    assert np.allclose(starts, Mechanics(member.hull).edge_theta)
