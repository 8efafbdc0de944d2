"""design/: the changes (areas against closed forms), the goals (against the planner, the
certificate and the checker), the search (against brute force over a grid of changes: no
smaller change on the grid meets the goals) and ``squeezeroll design`` (files, exit status)."""
import json
import math

import numpy as np
import pytest
from hypothesis import assume, given, settings, strategies as st

from shapes import RECT, TRAPEZOID, regular

from squeezeroll.design.changes import (Change, Family, apply_change, area_change, drawing_grid, families,
                                        too_small)
from squeezeroll.design.goals import Goals, judge
from squeezeroll.design.search import Limits, design
from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.hull import signed_area
from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.part import make_part
from squeezeroll.models.pose_bands import ToleranceClass
from squeezeroll.models.random_part import scaled_random_polygon
from squeezeroll.models.symmetry import is_one_class, mechanical_symmetry_order
from squeezeroll.planner.plan_file import read_plan
from squeezeroll.planner.replay import replay, start_orientations
from squeezeroll.reports.report import make_report
from squeezeroll.tools.cli import main
from squeezeroll.trajectories.pipeline import PipelineConfig
from squeezeroll.verify.checker import check

#: Seed of the random parts.
SEED = 33
#: Areas from gdstk's integer booleans against the closed forms, relative to the part's area.
TOL_AREA_REL = 1e-7


def square(side=10.0):
    return make_part([[0, 0], [side, 0], [side, side], [0, side]], units="um", name="die")


def hexagon_on_grid(r=40.0, grid=1e-3):
    """The regular hexagon of circumradius r with its vertices rounded to ``grid`` (part units)."""
    return make_part(np.round(regular(6, r) / grid) * grid, units="um", name="hexagon")


def run(capsys, *argv):
    try:
        code = main([str(a) for a in argv])
    except SystemExit as exc:
        code = exc.code
    out, err = capsys.readouterr()
    return code, out, err


# --------------------------------------------------------------------------- changes
@pytest.mark.parametrize("s", [0.5, 1.0, 3.25])
def test_chamfer_of_a_right_corner_removes_half_a_square(s):
    part = square()
    new = apply_change(part, Change(Family("chamfer", 0), s), None, 0.5)
    assert len(new) == 5
    # a right-angled corner cut s along both edges: the triangle s * s / 2
    assert area_change(part.vertices, new) == pytest.approx(0.5 * s * s, rel=TOL_AREA_REL)


def test_chamfer_of_a_hexagon_corner_removes_its_triangle():
    part = make_part(regular(6, 40.0), units="um")
    s = 10.0
    new = apply_change(part, Change(Family("chamfer", 2), s), None, 2.0)
    # two legs of s at the interior angle 120 deg: s^2 sin(120 deg) / 2
    assert area_change(part.vertices, new) == pytest.approx(0.5 * s * s * math.sin(2 * math.pi / 3), rel=TOL_AREA_REL)


def test_tab_adds_its_rectangle_and_two_hull_vertices():
    part = square()
    width, h = 0.5, 1.5
    new = apply_change(part, Change(Family("tab", 1), h), None, width)
    assert area_change(part.vertices, new) == pytest.approx(width * h, rel=TOL_AREA_REL)
    changed = part.with_vertices(new)
    assert changed.n == 6  # the tab's outer corners are hull vertices
    assert changed.hull[:, 0].max() == pytest.approx(10.0 + h)


def test_moving_a_vertex_along_an_edge_line_adds_its_triangle():
    part = square()
    s = 2.0
    new = apply_change(part, Change(Family("move", 2, line=0, sign=1), s), None, 0.5)
    # vertex (10, 10) moved out along edge 1's line to (10, 12): the triangle (10,10) (10,12) (0,10)
    assert new[2] == pytest.approx([10.0, 12.0])
    assert area_change(part.vertices, new) == pytest.approx(0.5 * s * 10.0, rel=TOL_AREA_REL)


def test_a_cut_past_the_neighbouring_vertex_does_not_fit():
    assert apply_change(square(), Change(Family("chamfer", 0), 10.0), None, 0.5) is None


def test_edges_under_the_minimum_feature_are_refused():
    part = square()
    small = apply_change(part, Change(Family("chamfer", 0), 0.3), None, 1.0)  # cut 0.42 long < 1
    assert "minimum feature" in too_small(part.vertices, small, 1.0)
    wide = apply_change(part, Change(Family("chamfer", 0), 0.8), None, 1.0)   # cut 1.13 long
    assert too_small(part.vertices, wide, 1.0) is None


def test_tabs_go_only_on_drawn_edges():
    L = make_part([[0, 0], [12, 0], [12, 2], [2, 2], [2, 8], [0, 8]], units="um")
    bridge = next(e for e in range(L.n) if tuple(L.hull[e]) == (12.0, 2.0))  # hull edge over the notch
    assert apply_change(L, Change(Family("tab", bridge), 1.0), None, 0.5) is None
    assert apply_change(L, Change(Family("tab", 0), 1.0), None, 0.5) is not None


@pytest.mark.parametrize("coords, grid", [([[0, 0], [100, 0], [0, 100]], 1e-3),
                                          ([[0, 0], [1.234, 0], [0, 2.5]], 1e-3),
                                          ([[0, 0], [1.2345678, 0], [0, 2.5]], 1e-7),
                                          ([[0, 0], [math.pi, 0], [0, 1]], None)])
def test_drawing_grid_is_the_coarsest_power_of_ten_every_coordinate_is_on(coords, grid):
    got = drawing_grid(coords)
    assert got == (pytest.approx(grid) if grid else None)


def test_a_symmetric_drawing_is_searched_at_one_place_per_orbit():
    fams = families(square())
    assert {f.index for f in fams} == {0} and len(fams) == 6  # chamfer, tab, four moves
    asym = make_part(TRAPEZOID, units="um")
    assert len(families(asym)) == 6 * 4


def test_kept_edges_are_not_touched():
    for f in families(square(), keep=(0, 2)):
        assert not {0, 2} & set(f.touches(4))
    assert {(f.kind, f.index) for f in families(square(), keep=(0, 2)) if f.kind == "tab"} == {("tab", 1), ("tab", 3)}


# --------------------------------------------------------------------------- goals
def test_a_square_cannot_be_oriented_fully():
    got = judge(square(), Goals(orient="full"))
    assert got.failed[0][0] == "orient" and "4-fold" in got.failed[0][1]


def test_the_rectangle_meets_full_orientation_and_the_certificate_is_checked():
    got = judge(make_part(RECT, units="um"), Goals(orient="full", mu=3.5), certified=True)
    assert got.met, got.failed
    assert check(got.cert.to_dict())[0] == 0
    assert got.mu_required <= 3.5


def test_the_trapezoid_is_marginal():
    got = judge(make_part(TRAPEZOID, units="um"), Goals())
    assert [g for g, _ in got.failed] == ["marginal"]


def test_the_class_goal_is_the_planners_proof():
    hexagon = hexagon_on_grid()
    got = judge(hexagon, Goals(tolerance=ToleranceClass(vertex_error=0.1)))
    assert got.failed[0][0] == "tolerance" and "6-fold symmetric" in got.failed[0][1]


# --------------------------------------------------------------------------- search against brute force
def _brute(part, goals, limits, sizes=57):
    """The smallest area change on a grid of sizes of every family that meets the goals with a
    certificate the checker verifies (cheap test first, then certified in order of area)."""
    area0 = abs(signed_area(part.vertices))
    met = []
    for fam in families(part, limits.keep):
        for s in np.linspace(limits.min_feature, 0.9 * float(np.ptp(part.hull, axis=0).max()), sizes):
            new = apply_change(part, Change(fam, float(s)), drawing_grid(part.vertices), limits.min_feature)
            if new is None or too_small(part.vertices, new, limits.min_feature):
                continue
            frac = area_change(part.vertices, new) / area0
            if frac > limits.max_area_change:
                continue
            changed = part.with_vertices(new)
            if judge(changed, goals).met:
                met.append((frac, changed))
    for frac, changed in sorted(met, key=lambda m: m[0]):
        if judge(changed, goals, certified=True).met:
            return frac
    return None


def _replays(judgement):
    """The plan replayed from every start of its convention ends in one class of the part's symmetry."""
    mech = Mechanics(judgement.part.hull)
    plan = judgement.plan
    rep = replay(mech, plan.operations, start_orientations(mech, plan.start))
    return rep.final_states == plan.final_states and is_one_class(rep.final_states, mech.num_states,
                                                                   mechanical_symmetry_order(mech))


BRUTE_CASES = {
    "square, one pose": (square(), Goals(orient="full"), Limits(min_feature=0.5)),
    "trapezoid, marginal": (make_part(TRAPEZOID, units="um"), Goals(), Limits(min_feature=0.1)),
    "rectangle, mu 2": (make_part(RECT, units="um"), Goals(mu=2.0), Limits(min_feature=0.1, max_area_change=0.1)),
}
SLOW = pytest.mark.slow


@pytest.mark.parametrize("name", [n if n.startswith("square") else pytest.param(n, marks=SLOW) for n in BRUTE_CASES])
def test_no_smaller_change_on_a_grid_meets_the_goals(name):
    part, goals, limits = BRUTE_CASES[name]
    got = design(part, goals, limits)
    brute = _brute(part, goals, limits)
    if brute is None:
        assert got.best is None or got.best.area_change <= limits.max_area_change
    else:
        assert got.best is not None, got.refusal
        assert got.best.area_change <= brute * (1 + 1e-9), (got.best.change, brute)
    if got.best is not None:
        assert got.best.met and got.best.area_change <= limits.max_area_change
        assert check(got.best.judgement.cert.to_dict())[0] == 0
        assert _replays(got.best.judgement)


def test_a_drawing_that_meets_the_goals_is_unchanged():
    got = design(make_part(RECT, units="um"), Goals(orient="full"), Limits(min_feature=0.1))
    assert not got.changed and got.best.change is None and got.to_dict()["changed"] is False


@pytest.mark.slow
def test_nothing_within_the_limits_is_a_refusal_naming_the_goal():
    # a squeeze alone ends in every state; only an exactly regular part is oriented by one operation
    got = design(make_part(RECT, units="um"), Goals(max_length=1), Limits(min_feature=0.1))
    assert got.best is None
    assert got.refusal.startswith("at most 1 operations is not met by any change up to 10 %")


def test_keeping_every_edge_leaves_nothing_to_change():
    got = design(square(), Goals(orient="full"), Limits(min_feature=0.5, keep=(0, 1, 2, 3)))
    assert got.best is None and "every hull edge is kept" in got.refusal and got.refusal.startswith("one pose")


@pytest.mark.parametrize("kw, words", [({"mu": 0.0}, "mu must be a positive number"),
                                       ({"max_length": 0}, "max_length must be a positive integer"),
                                       ({"orient": "half"}, "orient must be one of hull, full"),
                                       ({"min_well_depth": -1.0}, "min_well_depth must be a length >= 0")])
def test_goals_are_validated(kw, words):
    with pytest.raises(SqueezeRollError, match=words):
        Goals(**kw)


# --------------------------------------------------------------------------- the command
def test_design_writes_a_checked_part_plan_and_certificate(tmp_path, capsys):
    src = tmp_path / "die.json"
    src.write_text(json.dumps({"name": "die", "units": "um", "vertices": [[0, 0], [10, 0], [10, 10], [0, 10]]}))
    out = tmp_path / "out"
    code, text, err = run(capsys, "design", src, "--orient", "full", "--min-feature", "0.5", "--json", "-o", out)
    assert code == 0, err
    d = json.loads(text)
    assert d["changed"] and d["goals_met"] and d["final_states"] and len(d["final_states"]) == 2
    assert {"kind", "where", "size"} <= set(d["changes"][0])
    for key in ("area_change", "plan_length", "mu_required", "vertex_tolerance_guaranteed", "alternatives"):
        assert key in d
    assert d["check"]["verified"]
    part = json.loads((out / "part.json").read_text())
    assert part["name"] == "die_design" and part["units"] == "um"
    plan, _ = read_plan(out / "plan.json")
    assert len(plan.final_states) == 2
    assert run(capsys, "check", out / "cert.json")[0] == 0
    from squeezeroll.models.formats.part_files import load_part
    gds = load_part(out / "part.gds")
    assert np.allclose(gds.hull, make_part(part["vertices"], units="um").hull, atol=1e-9)
    assert "what to change" in (out / "index.html").read_text()


def test_a_refusal_is_one_line_and_writes_nothing(tmp_path, capsys):
    src = tmp_path / "rect.json"
    src.write_text(json.dumps({"name": "rect", "units": "um", "vertices": RECT}))
    out = tmp_path / "out"
    code, text, err = run(capsys, "design", src, "--max-length", "1", "--min-feature", "0.1", "-o", out)
    assert code == 1
    assert len(text.strip().splitlines()) == 1 and "at most 1 operations" in text and "the limit is 2 %" in text
    assert not out.exists()


@pytest.mark.parametrize("argv, words", [(["--max-area-change", "0"], "--max-area-change must be a percentage"),
                                         (["--keep", "a"], "--keep must be hull edge indices"),
                                         (["--keep", "7"], "--keep names hull edges 0 to 3"),
                                         (["--orient", "half"], "invalid choice")])
def test_bad_options_are_one_line_and_status_2(tmp_path, capsys, argv, words):
    src = tmp_path / "die.json"
    src.write_text(json.dumps({"name": "die", "units": "um", "vertices": [[0, 0], [10, 0], [10, 10], [0, 10]]}))
    code, _, err = run(capsys, "design", src, "--orient", "full", *argv, "-o", tmp_path / "out")
    assert code == 2 and words in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "out").exists()


# --------------------------------------------------------------------------- the square die and the hexagon (slow)
@pytest.mark.slow
@pytest.mark.parametrize("part, corner_deg", [(square(100.0), 90.0), (hexagon_on_grid(), 120.0)])
def test_no_larger_than_the_hand_chamfer_that_meets_the_goal(part, corner_deg):
    goals = Goals(orient="full", tolerance=ToleranceClass(vertex_error=0.1))
    hand = part.with_vertices(apply_change(part, Change(Family("chamfer", 0), 10.0), drawing_grid(part.vertices), 2.0))
    assert judge(hand, goals, certified=True).met  # a designer's hand chamfer: D 0.34 um (square), 0.137 (hexagon)
    got = design(part, goals, Limits(min_feature=2.0))
    area0 = abs(signed_area(part.vertices))
    hand_area = 0.5 * 10.0 ** 2 * math.sin(math.radians(corner_deg)) / area0
    assert got.best is not None and got.best.area_change <= hand_area
    assert got.best.judgement.vertex_tolerance_guaranteed >= 0.1
    assert len(got.best.judgement.plan.final_states) == 2
    assert check(got.best.judgement.cert.to_dict())[0] == 0


@pytest.mark.slow
@settings(max_examples=4, deadline=None, derandomize=True)
@given(n=st.integers(4, 6), index=st.integers(0, 10_000))
def test_random_parts_get_a_checked_change_no_grid_change_beats(n, index):
    """A random part asked for less friction than its drawing needs: the answer is certified,
    checked and replayed, and no change on the brute-force grid with a smaller area meets the
    goals; or it is refused and the brute force finds nothing within the limit either."""
    part = make_part(scaled_random_polygon(n, SEED, index, 100.0), units="um")
    need = judge(part, Goals(mu=1e3)).mu_required
    assume(need > 0)
    goals, limits = Goals(mu=0.9 * need), Limits(min_feature=2.0)
    got = design(part, goals, limits)
    brute = _brute(part, goals, limits, sizes=25)
    if got.best is None:
        assert brute is None and "the limit is 2 %" in got.refusal
        return
    assert got.best.met and check(got.best.judgement.cert.to_dict())[0] == 0 and _replays(got.best.judgement)
    assert got.best.judgement.mu_required <= goals.mu
    assert brute is None or got.best.area_change <= brute * (1 + 1e-9)


@pytest.mark.slow
def test_the_report_says_what_to_change_when_its_friction_fails(tmp_path):
    src = tmp_path / "rect.json"
    src.write_text(json.dumps({"name": "rect", "units": "um", "vertices": (10 * np.array(RECT)).tolist()}))
    ok = make_report(src, tmp_path / "ok", PipelineConfig(mu_available=3.5), figures=())
    assert ok.certified and ok.data["what_to_change"] is None
    bad = make_report(src, tmp_path / "bad", PipelineConfig(mu_available=2.5), figures=())
    section = bad.data["what_to_change"]
    assert not bad.certified and section["certificate_fails"] == ["friction"]
    assert section["goals_met"] and section["changed"] and section["mu_required"] <= 2.5
    assert "What to change" in bad.html.read_text()
    assert (tmp_path / "bad" / section["figure"]).stat().st_size > 1000
    assert "What to change" not in ok.html.read_text()
