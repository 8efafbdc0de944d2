"""trajectories/jaw_trajectory.py, config.py and prediction.py: the jaw motion of a plan and what
it does to the part by the exact kinematics."""
import math

import numpy as np
import pytest

from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.part import make_part
from squeezeroll.planner.plan import make_plan
from squeezeroll.planner.replay import replay
from squeezeroll.trajectories.config import TrajectoryConfig, TrajectoryLimits
from squeezeroll.trajectories.jaw_trajectory import build_trajectory, grasp_widths
from squeezeroll.trajectories.prediction import predict
from shapes import TRAPEZOID

#: Orientations compared after exact kinematics (rad).
TOL_THETA = 1e-9


@pytest.fixture(scope="module")
def trapezoid():
    part = make_part(TRAPEZOID, units="um", thickness=1.0)
    return part, Mechanics(part.hull)


@pytest.fixture(scope="module")
def plans(trapezoid):
    part, mech = trapezoid
    return {start: make_plan(part, start=start, mech=mech) for start in ("any", "edges")}


def test_any_plan_phases_grasp_squeeze_then_roll_and_squeeze(trapezoid, plans):
    part, mech = trapezoid
    plan = plans["any"]  # s, r_3.92 (docs/conventions.md worked example: x in (1.568929, 6.271602))
    dut = build_trajectory(plan, mech)
    kinds = [(ph.kind, ph.lower.mode, ph.upper.mode) for ph in dut.phases]
    assert kinds == [("approach", "position", "compliant"), ("grasp", "compliant", "compliant"),
                     ("settle", "compliant", "compliant"), ("roll", "compliant", "position"),
                     ("settle", "compliant", "position"), ("squeeze", "compliant", "compliant"),
                     ("settle", "compliant", "compliant")]
    roll = dut.phases[3]
    x = plan.operations[1].x
    assert roll.active_axis == "upper" and roll.upper.displacement == -x  # x > 0 moves the upper jaw LEFT
    assert roll.lower.force_N == dut.resolved.preload_N  # the compliant jaw pushes with the preload
    r = dut.resolved
    for ph in (dut.phases[1], dut.phases[5]):  # pushes: the preload through a damper that stops at the squeeze speed
        assert ph.active_axis == "lower" and ph.lower.force_N == r.preload_N
        assert ph.lower.force_N / ph.lower.damping_N_s == pytest.approx(r.guarded_vmax)
    assert roll.lower.damping_N_s == pytest.approx(r.damping_N_s)
    assert all(a.t1 == pytest.approx(b.t0) for a, b in zip(dut.phases, dut.phases[1:]))
    assert dut.limit_check()["ok"]


def test_edges_plan_grips_with_the_upper_jaw_holding(trapezoid, plans):
    part, mech = trapezoid
    dut = build_trajectory(plans["edges"], mech)  # a single roll: the part must keep its edge orientation
    assert dut.phases[0].upper.mode == "position" and dut.phases[1].upper.mode == "position"
    assert dut.phases[1].op is None and dut.phases[3].kind == "roll" and dut.phases[3].op == 0


def test_open_gripper_clears_the_widest_part_and_the_grasp_push_has_time_to_reach_the_narrowest(trapezoid, plans):
    part, mech = trapezoid
    dut = build_trajectory(plans["any"], mech)
    d_min, d_max = grasp_widths(mech)
    # The narrowest grasp: edge 0 flat, (0.5, 2.5) on top, 2.5 high.  The widest: the part's diameter,
    # the largest distance between two vertices, |(5, 0) - (0.5, 2.5)| = sqrt(26.5).
    assert d_min == pytest.approx(2.5) and d_max == pytest.approx(math.sqrt(26.5))
    r = dut.resolved
    assert -dut.y_open == pytest.approx(d_max + r.clearance)
    approach = dut.phases[0].lower.displacement
    assert -dut.y_open - approach == pytest.approx(d_max + r.approach_margin)  # no contact before the push
    # The push closes the free gap at the squeeze speed: from the widest width to where the part is met.
    free = d_max + r.approach_margin - float(np.min(mech.jaw_distance(dut.starts)))
    assert dut.phases[1].duration >= free / r.guarded_vmax
    edges = build_trajectory(plans["edges"], mech)  # a held grasp: no squeeze, only the free gap
    free = d_max + r.approach_margin - float(np.min(mech.jaw_distance(edges.starts)))
    assert edges.phases[1].duration == pytest.approx(free / r.guarded_vmax)


def test_prediction_reaches_the_replayed_state_from_every_start(trapezoid, plans):
    part, mech = trapezoid
    for start, plan in plans.items():
        dut = build_trajectory(plan, mech)
        want = replay(mech, plan.operations, dut.starts).state_after[:, -1]
        got = [predict(dut, th).final_state for th in dut.starts[:64]]
        assert got == want[:64].tolist(), start


def test_prediction_of_a_roll_follows_the_exact_roll_map(trapezoid, plans):
    part, mech = trapezoid
    plan = plans["any"]
    dut = build_trajectory(plan, mech)
    th0 = 0.3
    pred = predict(dut, th0)
    state = mech.squeeze_theta(th0)  # the grasp squeeze takes 0.3 rad to state 0 (basin of theta = 0)
    assert pred.theta_end[2] == pytest.approx(float(state), abs=TOL_THETA) and pred.state_after[2] == 0
    x = plan.operations[1].x
    assert pred.theta_end[3] == pytest.approx(float(mech.roll_theta(state, x)), abs=TOL_THETA)
    # During the roll the upper jaw moves by -x and the lower jaw's face follows the jaw distance.
    t = np.linspace(dut.phases[3].t0, dut.phases[3].t1, 50)[1:-1]
    p = predict(dut, th0, t)
    assert np.allclose(p.lower_y, -mech.jaw_distance(p.theta), atol=1e-12)
    assert pred.upper_x_end[3] - pred.upper_x_end[2] == pytest.approx(-x)


def test_squeeze_rolls_the_part_down_to_its_state_with_the_upper_jaw_following(trapezoid, plans):
    part, mech = trapezoid
    dut = build_trajectory(plans["any"], mech)
    th0 = 0.9  # in the basin of state 0 (maxima at 1.5708 and -1.5708): the squeeze turns it to 0
    p = predict(dut, th0)
    assert p.theta_end[1] == pytest.approx(0.0, abs=TOL_THETA)
    # Rolling without slip: the upper jaw moves by -(F(0) - F(0.9)) while the part turns from 0.9 to 0.
    assert p.upper_x_end[1] == pytest.approx(-(float(mech.F(0.0)) - float(mech.F(th0))))
    assert p.lower_y_end[1] == pytest.approx(-float(mech.jaw_distance(0.0)))


@pytest.mark.slow  # two whole trajectories: CI runs it
def test_minjerk_trajectory_is_slower_but_within_the_same_limits(trapezoid, plans):
    part, mech = trapezoid
    fast = build_trajectory(plans["any"], mech)
    slow = build_trajectory(plans["any"], mech, TrajectoryConfig(limits=TrajectoryLimits(profile="minjerk")))
    assert slow.duration > fast.duration and slow.limit_check()["ok"]


def test_limits_default_to_the_part_size(trapezoid, plans):
    part, mech = trapezoid
    dut = build_trajectory(plans["any"], mech, TrajectoryConfig(limits=TrajectoryLimits(vmax=2.0)))
    diag = math.hypot(5, 2.5)
    assert (dut.resolved.vmax, dut.resolved.amax, dut.resolved.jmax) == pytest.approx((2.0, 2 * diag, 20 * diag))
    peaks = dut.limit_check()["axes"]["upper"]
    assert peaks["peak_v"] <= 2.0 * (1 + 1e-9) and peaks["ok"]


@pytest.mark.parametrize("make, message", [
    (lambda: TrajectoryLimits(vmax=0), r"TrajectoryLimits: 'vmax' must be a positive number or null; given 0"),
    (lambda: TrajectoryLimits(profile="linear"), r"'profile' must be one of scurve, minjerk; given 'linear'"),
    (lambda: TrajectoryConfig(preload_N=-1e-6), r"'preload_N' must be a positive number; given -1e-06"),
    (lambda: TrajectoryConfig(guarded_speed_fraction=1.5), r"'guarded_speed_fraction' must be in \(0, 1\]; given 1.5"),
])
def test_configs_validate_at_construction(make, message):
    with pytest.raises(SqueezeRollError, match=message):
        make()


def test_config_round_trips_through_a_dict():
    c = TrajectoryConfig(limits=TrajectoryLimits(vmax=3.0, profile="minjerk"), preload_N=2e-6, settle_s=0.1)
    assert TrajectoryConfig.from_dict(c.to_dict()) == c
    with pytest.raises(SqueezeRollError, match=r"unknown TrajectoryConfig field\(s\) \['speed'\]"):
        TrajectoryConfig.from_dict({"speed": 1})


def test_any_plan_must_start_with_the_grasp_squeeze(trapezoid, plans):
    part, mech = trapezoid
    plan = plans["edges"]
    bad = type(plan)(**{**plan.__dict__, "start": "any"})
    with pytest.raises(SqueezeRollError, match=r"must begin with the grasp squeeze; given 'roll' first"):
        build_trajectory(bad, mech)
