"""Plans for a process tolerance: planner/class_search.py, planner/class_plan.py and
``squeezeroll plan --vertex-tolerance / --etch-bias / --jaw-tilt / --objective tolerance``.

The claims under test, each against its own truth:

- a plan found for a class is proven for it: members of the class replayed with their own
  mechanics (on the class's boundary and inside) end within the proven pose of the nominal
  final state, and certify, reading the plan file alone, judges the recorded class proven;
- it is the shortest: no plan of fewer operations is proven by band replay, by brute force over
  a grid of roll translations, and no plan is shorter than the drawing's own shortest plan;
- a refusal is true: the class really merges states no plan can tell apart, and the refusal is
  monotone (a larger class is refused too);
- the ``tolerance`` objective's D grows with the length allowed, each D is proven by a plan of that
  length, and slightly more is not.
"""
import itertools
import json

import numpy as np
import pytest

from squeezeroll.models.formats.part_files import bundled_part
from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.part import make_part
from squeezeroll.models.pose_bands import PoseBands, ToleranceClass
from squeezeroll.models.random_part import random_polygon
from squeezeroll.planner.band_replay import band_replay
from squeezeroll.planner.class_plan import most_tolerant_plan, plan_for_class
from squeezeroll.planner.operations import Roll, Squeeze
from squeezeroll.planner.plan import make_plan
from squeezeroll.planner.plan_file import read_plan, write_plan
from squeezeroll.planner.replay import replay, start_orientations
from squeezeroll.tools.cli import main
from squeezeroll.verify.certify import CertifyConfig, certify
from squeezeroll.verify.tolerance import breaks, draw_members, member_poses, pose_errors
from squeezeroll.verify.vertex_guarantee import final_class, largest_proven, prove_class

#: Parts are scaled to this size (um) across, as in the benchmark (tools/bench/class_plans.py).
SIZE_UM = 100.0
QUICK = [(6, 0), (8, 0), (8, 2), (10, 2), (12, 1), (12, 2)]
SLOW = [(n, i) for n in range(3, 13) for i in range(4)]
#: Round-off allowed between a proven pose band and a member's replayed pose (rad).
POSE_SLACK_RAD = 1e-7


def scaled_part(n, i, seed=0):
    V = np.asarray(random_polygon(n, seed, i), dtype=float)
    V = V * SIZE_UM / np.max(np.hypot(*(V[:, None] - V[None]).transpose(2, 0, 1)))
    return make_part(V, units="um", name=f"random_{n}_{i}")


def _assert_members_in_pose(plan, mech, tol, count=24, seed=0):
    rep = replay(mech, plan.operations, start_orientations(mech, plan.start), plan.min_well_depth)
    proof = prove_class(mech, plan, rep, tol)
    assert proof.proven, proof.reason
    replayed = 0
    for m in draw_members(mech.hull, tol, count, seed=seed):  # every other one on the class's boundary
        poses = member_poses(plan, m.hull, m.tilt_rad, m.x_offset)
        if poses is None:  # not strictly convex with the drawing's vertices: outside the class
            continue
        replayed += 1
        err, limit = pose_errors(mech, rep, poses)
        assert np.all(err <= proof.pose_within_rad + POSE_SLACK_RAD)
        assert np.all(err < limit)
    return replayed


def _nominal_length(part, mech, start):
    return make_plan(part, start=start, mech=mech).length


@pytest.mark.parametrize("n, i", QUICK)
@pytest.mark.parametrize("D", [0.1, 0.25])
def test_a_class_plan_orients_every_member_and_is_no_shorter_than_the_drawings(n, i, D):
    part = scaled_part(n, i)
    mech = Mechanics(part.hull)
    tol = ToleranceClass(vertex_error=D)
    res = plan_for_class(part, tol, mech=mech)
    if res.plan is None:
        assert res.refusal and "no plan" in res.refusal
        return
    assert res.plan.length >= _nominal_length(part, mech, "any")
    assert res.plan.tolerance_class == tol
    assert _assert_members_in_pose(res.plan, mech, tol) >= 12  # of 24 (the others are not strictly convex)


@pytest.mark.parametrize("start", ["any", "edges"])
def test_every_error_of_a_process_is_planned_for(start):
    """Vertex error, etch bias, jaw tilt and jaw error together, both start conventions."""
    part = scaled_part(7, 2)
    mech = Mechanics(part.hull)
    tol = ToleranceClass(vertex_error=0.05, etch_bias=0.05, jaw_tilt_rad=np.radians(0.2), jaw_error=0.05)
    res = plan_for_class(part, tol, start=start, mech=mech)
    assert res.plan is not None, res.refusal
    assert _assert_members_in_pose(res.plan, mech, tol, count=32) >= 16


def _proven(mech, ops, start, tol):
    rep = replay(mech, ops, start_orientations(mech, start))
    if len(set(np.asarray(rep.final_states) % (mech.num_states // 2))) != 1:
        return False
    return band_replay(PoseBands(mech, tol), ops, start, final_class(mech, rep), rep.sets).proven


def _no_shorter_on_a_grid(n, i, points, pairs):
    """Brute force: every plan s, r_x with x on ``points`` grid points over the stroke (and s, r_x,
    r_y on ``pairs`` points each): none shorter than the search's plan is proven by band replay."""
    part = scaled_part(n, i)
    mech = Mechanics(part.hull)
    tol = ToleranceClass(vertex_error=0.5)
    res = plan_for_class(part, tol, mech=mech)
    length = res.plan.length if res.plan is not None else np.inf
    assert length > 2  # (the parts below are chosen so: the test must have something to refute)
    grid = np.linspace(-mech.X_rev, mech.X_rev, points + 2)[1:-1]
    assert not any(_proven(mech, (Squeeze(), Roll(x=x)), "any", tol) for x in grid)
    if length > 3 and pairs:
        coarse = np.linspace(-mech.X_rev, mech.X_rev, pairs + 2)[1:-1]
        assert not any(_proven(mech, (Squeeze(), Roll(x=x), Roll(x=y)), "any", tol)
                       for x, y in itertools.product(coarse, coarse))


def test_no_shorter_plan_is_proven_on_a_grid_of_rolls():
    _no_shorter_on_a_grid(6, 2, 400, 0)


@pytest.mark.slow
@pytest.mark.parametrize("n, i", [(8, 4), (8, 5), (8, 0), (12, 0), (12, 1), (12, 2)])
def test_no_shorter_plan_is_proven_on_a_grid_of_rolls_full(n, i):
    _no_shorter_on_a_grid(n, i, 800, 50)


def test_the_class_plans_length_is_the_drawings_at_a_vanishing_class():
    for n, i in QUICK:
        part = scaled_part(n, i)
        mech = Mechanics(part.hull)
        res = plan_for_class(part, ToleranceClass(vertex_error=1e-9), mech=mech)
        assert res.plan is not None and res.plan.length == _nominal_length(part, mech, "any")


def test_a_refusal_names_the_states_no_plan_tells_apart_and_is_monotone():
    """random_polygon(10, 0, 1) at D = 0.5 um: states 0 and 1 (0.07 rad apart) lie in one zone:
    a member may rest in either, so no plan separates them; the refusal holds for 1 um too, and
    a plan is found at 0.1 um."""
    part = scaled_part(10, 1)
    mech = Mechanics(part.hull)
    bands = PoseBands(mech, ToleranceClass(vertex_error=0.5))
    assert any(set(z.states) >= {0, 1} for z in bands.zones)
    assert abs(mech.state_theta[1] - mech.state_theta[0]) < 0.1
    for D in (0.5, 1.0):
        res = plan_for_class(part, ToleranceClass(vertex_error=D), mech=mech)
        assert res.plan is None and "no plan of any length" in res.refusal and "[0, 1]" in res.refusal
    assert plan_for_class(part, ToleranceClass(vertex_error=0.1), mech=mech).plan is not None


def test_the_trapezoid_plan_survives_both_sides_of_its_bifurcation():
    """The trapezoid's states [1, 0] and [1, 1] are marginal (a contact line exactly vertical):
    its default plan breaks at 1e-9 um; the plan for D = 0.1 um holds for members that make them
    stable and members that make them unstable."""
    part = bundled_part("trapezoid")
    mech = Mechanics(part.hull)
    default = make_plan(part, mech=mech)
    rep0 = replay(mech, default.operations, start_orientations(mech, "any"))
    tol = ToleranceClass(vertex_error=0.1)
    assert not prove_class(mech, default, rep0, tol).proven
    plan = plan_for_class(part, tol, mech=mech).plan
    rep = replay(mech, plan.operations, start_orientations(mech, "any"))
    hull = mech.hull
    broke_default = 0
    for v in range(len(hull)):
        for dx in (-0.1, 0.1):  # each vertex pushed along x: the vertical contact line 0-2 leans either way
            member = hull.copy()
            member[v, 0] += dx
            assert breaks(plan, mech, rep, member) is None
            broke_default += breaks(default, mech, rep0, member) is not None
    assert broke_default > 0
    assert _assert_members_in_pose(plan, mech, tol) >= 12


def test_the_plan_file_records_the_class_and_certify_judges_it(tmp_path):
    part = bundled_part("pentagon_fig6")
    mech = Mechanics(part.hull)
    tol = ToleranceClass(vertex_error=0.1)
    plan = plan_for_class(part, tol, mech=mech).plan
    path = tmp_path / "plan.json"
    write_plan(plan, path, mech)
    assert json.loads(path.read_text())["tolerance_class"] == tol.to_dict()
    again, mech2 = read_plan(path)
    assert again.tolerance_class == tol
    cert = certify(again, mech2, CertifyConfig(tolerance_curves=False), plan_path=path)
    checked = cert.tolerance["checked"]
    assert checked["verdict"] == "proven" and checked["vertex_error"] == 0.1 and checked["class_from"].startswith("the plan")
    # The drawing's default plan is not proven for this class (its guarantee is 0.0986 um).
    default = make_plan(part, mech=mech)
    rep = replay(mech, default.operations, start_orientations(mech, "any"))
    assert not prove_class(mech, default, rep, tol).proven


@pytest.mark.slow
def test_a_class_given_to_certify_wins_over_the_plans(tmp_path):
    part = bundled_part("pentagon_fig6")
    mech = Mechanics(part.hull)
    plan = plan_for_class(part, ToleranceClass(vertex_error=0.1), mech=mech).plan
    other = certify(plan, mech, CertifyConfig(vertex_tolerance=0.5, tolerance_curves=False))
    checked = other.tolerance["checked"]
    assert checked["vertex_error"] == 0.5 and checked["verdict"] != "proven" and checked["class_from"] == "the configuration"


def test_a_corrupt_class_in_a_plan_file_is_one_line(tmp_path, capsys):
    part = bundled_part("rectangle")
    plan = plan_for_class(part, ToleranceClass(vertex_error=0.1)).plan
    path = tmp_path / "plan.json"
    write_plan(plan, path)
    data = json.loads(path.read_text())
    data["tolerance_class"]["vertex_error"] = -1
    path.write_text(json.dumps(data))
    assert main(["certify", str(path)]) == 2
    err = capsys.readouterr().err
    assert "tolerance_class" in err and len(err.strip().splitlines()) == 1


def test_the_tolerance_objective_buys_tolerance_with_operations():
    part = bundled_part("pentagon_fig6")
    mech = Mechanics(part.hull)
    res = most_tolerant_plan(part, mech=mech)
    rows = res.plan.tolerance_by_length
    assert [r["length"] for r in rows] == [5, 6, 7]
    D = [r["vertex_tolerance"] for r in rows]
    assert D == sorted(D) and D[-1] > D[0] > 0
    # The figure of the shortest length is at least the default plan's own guarantee (to the
    # bisection's precision, a factor of 1.001), and the largest: a plan of that length is
    # proven at it, none at 1 % more.
    default = make_plan(part, mech=mech)
    rep = replay(mech, default.operations, start_orientations(mech, "any"))
    assert D[0] >= (1 - 2e-3) * largest_proven(mech, default, rep, ToleranceClass(), "vertex_error").value
    for L, d in zip((5, 6, 7), D):
        at = plan_for_class(part, ToleranceClass(vertex_error=d), mech=mech).plan
        assert at is not None and at.length <= L
        above = plan_for_class(part, ToleranceClass(vertex_error=1.01 * d), mech=mech).plan
        assert above is None or above.length > L
    # The plan chosen is the shortest one reaching the largest D, and certify proves its class.
    assert res.plan.length == 7 and res.plan.tolerance_class.vertex_error == D[-1]
    rep = replay(mech, res.plan.operations, start_orientations(mech, "any"))
    assert prove_class(mech, res.plan, rep, ToleranceClass(vertex_error=D[-1])).proven


def test_cli_plans_for_a_class_and_refuses_in_one_line(tmp_path, capsys):
    out = tmp_path / "plan.json"
    assert main(["plan", "models/parts/pentagon_fig6.json", "--vertex-tolerance", "0.1", "-o", str(out)]) == 0
    text = capsys.readouterr().out
    assert "proven for the class (vertices within 0.1 um)" in text and "length 5" in text
    assert main(["certify", str(out)]) == 0
    assert "the class the plan was planned for" in capsys.readouterr().out
    assert main(["plan", "models/parts/pentagon_fig6.json", "--vertex-tolerance", "2"]) == 1
    lines = capsys.readouterr().out.strip().splitlines()
    assert len(lines) == 1 and "no plan" in lines[0] and "vertices within 2 um" in lines[0]


@pytest.mark.parametrize("argv, message", [
    (["--vertex-tolerance", "0.1", "--linear"], "linear"),
    (["--vertex-tolerance", "0.1", "--objective", "friction"], "least-friction"),
    (["--objective", "tolerance", "--vertex-tolerance", "0.1"], "--objective tolerance"),
    (["--vertex-tolerance", "0.1", "--margin", "0.5"], "--margin"),
    (["--jaw-tilt", "0.3"], "0.25"),
])
def test_cli_refuses_what_a_class_plan_cannot_take(capsys, argv, message):
    try:
        code = main(["plan", "models/parts/pentagon_fig6.json", *argv])
    except SystemExit as exc:
        code = exc.code
    err = capsys.readouterr().err
    assert code == 2 and message in err and len(err.strip().splitlines()) == 1


@pytest.mark.slow
@pytest.mark.parametrize("D", [0.05, 0.1, 0.25, 0.5])
def test_class_plans_on_random_parts_hold_for_their_members(D):
    """40 random parts (n = 3..12) per D: every plan found holds for 16 members each, and is no
    shorter than the drawing's; at the smaller D, what is refused is refused at the larger."""
    replayed = planned = 0
    for n, i in SLOW:
        part = scaled_part(n, i, seed=3)
        mech = Mechanics(part.hull)
        tol = ToleranceClass(vertex_error=D)
        res = plan_for_class(part, tol, mech=mech)
        if res.plan is None:
            bigger = plan_for_class(part, ToleranceClass(vertex_error=2 * D), mech=mech)
            assert bigger.plan is None
            continue
        assert res.plan.length >= _nominal_length(part, mech, "any")
        replayed += _assert_members_in_pose(res.plan, mech, tol, count=16, seed=n * 100 + i)
        planned += 1
    # Members that are not strictly convex with the drawing's vertices are outside the class (small
    # random parts have nearly flat vertices): at least a third of the draws are replayed.
    assert planned >= len(SLOW) // 2 and replayed >= 16 * planned // 3


@pytest.mark.slow
def test_the_pipeline_plans_for_the_class_or_says_why_not(tmp_path):
    from squeezeroll.trajectories.pipeline import PipelineConfig, run_pipeline
    proven = run_pipeline("models/parts/pentagon_fig6.json", PipelineConfig(vertex_tolerance=0.1))
    assert proven.plan.tolerance_class == ToleranceClass(vertex_error=0.1) and proven.class_refusal is None
    assert proven.certificate.tolerance["checked"]["verdict"] == "proven"
    refused = run_pipeline("models/parts/pentagon_fig6.json", PipelineConfig(vertex_tolerance=2.0))
    assert refused.plan.tolerance_class is None and "no plan" in refused.class_refusal
    assert refused.plan.operations == make_plan(bundled_part("pentagon_fig6")).operations


def test_a_class_that_holds_an_exactly_symmetric_part_is_refused_with_it():
    """A regular hexagon on a 1 nm grid is 6-fold symmetric only to 2.5e-4 um: the tool orients
    it up to 2-fold symmetry.  The class of 0.01 um holds the exactly symmetric hexagon (each
    vertex within 6.4e-4 um), which ends 60 deg apart from starts 60 deg apart: no plan exists,
    and the refusal says so.  Checked by replaying that member."""
    angles = 2 * np.pi * np.arange(6) / 6
    grid = np.round(10 * np.column_stack([np.cos(angles), np.sin(angles)]), 3)
    part = make_part(grid, units="um", name="hexagon_on_a_grid")
    mech = Mechanics(part.hull)
    plan = make_plan(part, mech=mech)
    assert plan.symmetry_order == 2 and plan.reaches_one_class
    res = plan_for_class(part, ToleranceClass(vertex_error=0.01), mech=mech)
    assert res.plan is None and "exactly 6-fold symmetric" in res.refusal
    exact = 10 * np.column_stack([np.cos(angles), np.sin(angles)])
    order = np.argmin(np.hypot(*(mech.hull[:, None] - exact[None]).transpose(2, 0, 1)), axis=1)
    member = exact[order]  # the drawing's numbering
    assert np.abs(member - mech.hull).max() <= 0.01
    rep = replay(mech, plan.operations, start_orientations(mech, "any"))
    err, limit = pose_errors(mech, rep, member_poses(plan, member))
    assert np.any(err >= limit)  # the symmetric member breaks the drawing's plan


@pytest.mark.slow
def test_simulate_fabricated_draws_from_the_class_the_plan_was_planned_for(tmp_path, capsys):
    """A class plan's members, drawn from the class the plan file records, orient in Drake."""
    out = tmp_path / "plan.json"
    assert main(["plan", "models/parts/rectangle.json", "--start", "edges", "--vertex-tolerance", "0.5",
                 "--jaw-tilt", "0.02", "-o", str(out)]) == 0
    capsys.readouterr()
    assert main(["simulate", str(out), "--fabricated", "1", "--workers", "2", "--json"]) == 0
    fab = json.loads(capsys.readouterr().out)["fabricated"]
    assert fab["parts"] == 1 and fab["oriented"] == 1 and fab["yield"] == 1.0
