"""The recomputed figures (reports/figures.py), the examples they show (planner/paper_examples.py), the
roll pose they draw (models/roll_pose.py) and the README written from them (reports/figures_readme.py)."""
import json
import math

import numpy as np
import pytest

from squeezeroll.models.mechanics import Mechanics, rotation
from squeezeroll.models.part import make_part
from squeezeroll.models.formats.part_files import bundled_part
from squeezeroll.models.roll_pose import roll_pose
from squeezeroll.planner.operations import Roll
from squeezeroll.planner.paper_examples import fig1_example, fig2_example, fig5_example, fig6_example, find_fig6_part
from squeezeroll.planner.replay import plan_columns
from squeezeroll.planner.sweep import SweepConfig, sweep
from squeezeroll.reports import figures as fg
from squeezeroll.tools.cmd_figures import make_all
from shapes import RECT

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
#: A figure with axes, text and polygons is well over this; an empty canvas is far below.
MIN_PNG_BYTES = 20_000
#: Closed-form kinematics: round-off only.
TOL = 1e-9
TOP_KEYS = {"samples", "seed", "sizes", "starts", "roll_sets", "curves", "linear", "states", "unreachable",
            "not_two_final_states", "max_length"}
CURVE_KEYS = {"n", "start", "roll_set", "cdf", "counts", "mean", "fraction_below_4", "unreachable"}


def _is_png(path):
    data = path.read_bytes()
    return data[:8] == PNG_SIGNATURE and len(data) > MIN_PNG_BYTES


@pytest.fixture(scope="module")
def small_all(tmp_path_factory):
    """make_all on a small sample: every figure, fig7.json and README.md."""
    out = tmp_path_factory.mktemp("figures")
    written, facts = make_all(out, samples=20, seed=2002, workers=1, progress=False)
    return out, written, facts


@pytest.mark.slow  # every figure and the README: CI runs it
def test_make_all_writes_every_figure_and_the_readme(small_all):
    out, written, _ = small_all
    names = {p.name for p in written}
    assert names >= {"fig1.png", "fig2.png", "fig5.png", "fig6.png", "fig7.png", "fig7_linear.png", "fig7.json",
                     "fig7.csv", "README.md"}
    for name in names:
        assert (out / name).stat().st_size > 0
        if name.endswith(".png"):
            assert _is_png(out / name), name


@pytest.mark.slow  # the figures of a sample sweep: CI runs it
def test_fig7_json_has_the_documented_keys_and_monotone_cdfs_ending_at_1(small_all):
    out, _, _ = small_all
    data = json.loads((out / "fig7.json").read_text())
    assert TOP_KEYS <= data.keys()
    assert (data["samples"], data["seed"], data["sizes"]) == (20, 2002, list(range(3, 13)))
    seen = {(c["n"], c["start"], c["roll_set"]) for c in data["curves"]}
    assert seen == {(n, s, r) for n in range(3, 13) for s in ("any", "edges") for r in ("exact", "paper")}
    for c in data["curves"]:
        assert CURVE_KEYS <= c.keys()
        cdf = np.array(c["cdf"])
        assert len(cdf) == data["max_length"]
        assert np.all((cdf >= 0) & (cdf <= 1)) and np.all(np.diff(cdf) >= 0)
        assert cdf[-1] == pytest.approx(1.0)  # every random part reaches one state pair
        # cdf[k-1] = P(length <= k): the counts say the same.
        assert np.allclose(cdf, np.cumsum(c["counts"])[1:] / c["samples"])
    assert data["unreachable"]["count"] == 0


def test_readme_tables_carry_the_sweeps_numbers(small_all):
    # Every table row of the claims is the sweep's own numbers (fig7.json), recomputed here from its counts:
    # the share of parts with at most 3 operations and the mean length, per n and way of counting.
    out, _, facts = small_all
    text = (out / "README.md").read_text()
    rows = {line.split("|")[1].strip(): line for line in text.splitlines() if line.startswith("| ")}
    data = json.loads((out / "fig7.json").read_text())
    for c in data["curves"]:
        counts = np.asarray(c["counts"], dtype=float)
        at_most_3 = counts[1:4].sum() / c["samples"]  # counts[k]: parts whose shortest plan has k operations
        mean = float(np.dot(np.arange(len(counts)), counts) / counts.sum())
        assert mean == pytest.approx(c["mean"], abs=5e-4)
        assert f"{100 * at_most_3:.1f} %" in text and f"{mean:.3f}" in text, (c["n"], c["start"], c["roll_set"])
        assert str(c["n"]) in rows
    assert facts["fig6"]["plan"] in text and "index 64" in text


def test_fig6_search_finds_the_bundled_pentagon():
    index, hull, searched = find_fig6_part(2002)
    assert (index, searched) == (64, 65)
    bundled = bundled_part("pentagon_fig6")
    assert np.allclose(bundled.hull, hull, atol=1e-3)  # the file rounds to 3 decimals


def test_fig6_facts(small_all):
    f6 = small_all[2]["fig6"]
    assert (f6["states"], f6["length_edges"], f6["length_any"]) == (10, 4, 5)
    assert f6["matches_bundled"] and len(f6["final_states"]) == 2
    assert f6["plan_any"].startswith("s, ")


def test_fig1_part_has_six_states_and_two_rolls(small_all):
    f1 = small_all[2]["fig1"]
    assert (f1["states"], f1["length"], f1["rolls"]) == (6, 3, 2)
    assert len(f1["final_states"]) == 2


@pytest.mark.slow  # the figures of a sample sweep: CI runs it
def test_each_figure_function_writes_a_png(tmp_path):
    assert fg.plot_fig2(tmp_path / "f2.png", fig2_example())["states"] == 4
    assert fg.plot_fig5(tmp_path / "f5.png", fig5_example())["to"] == [3, 1]  # the paper's example, on the trapezoid
    fg.plot_fig1(tmp_path / "f1.png", fig1_example(2002))
    fg.plot_fig6(tmp_path / "f6.png", fig6_example(2002))
    summary, _ = sweep(SweepConfig(samples=8, seed=1, sizes=(3, 4), starts=("edges",), roll_sets=("exact",)),
                       tmp_path, workers=1, progress=False)
    fg.plot_fig7(summary, tmp_path)
    for name in ("f1.png", "f2.png", "f5.png", "f6.png", "fig7.png", "fig7_linear.png"):
        assert _is_png(tmp_path / name), name


def test_roll_pose_of_the_rectangle_matches_the_closed_form():
    # 3 x 1 rectangle, state 0 (long edge down), roll by x = 2: the part pivots on vertex 0 at
    # the origin and turns by alpha with cos(alpha) = 0.6 (docs/conventions.md).  Vertex 2 = (3, 1)
    # goes to (3 cos a - sin a, 3 sin a + cos a) = (1, 3); the upper jaw, moved left by 2 from
    # x = 3, still touches it there (no slip), at height d = 3.
    mech = Mechanics(make_part(RECT, units="um").hull)
    theta1, t, mark = roll_pose(mech, 0.0, 2.0)
    assert theta1 == pytest.approx(math.acos(0.6), abs=TOL)
    P = (rotation(theta1) @ mech.hull.T).T + t
    assert np.allclose(P[0], [0, 0], atol=TOL) and np.allclose(P[2], [1, 3], atol=TOL)
    assert np.allclose(mark, [1, 3], atol=TOL)
    assert P[:, 1].max() - P[:, 1].min() == pytest.approx(float(mech.jaw_distance(theta1)), abs=TOL)


def test_roll_pose_keeps_the_part_on_the_lower_jaw():
    mech = Mechanics(bundled_part("trapezoid").hull)
    for x in (-11.0, -5.77, -0.5, 0.7, 3.0, 9.0):
        theta1, t, _ = roll_pose(mech, mech.state_theta[0], x)
        P = (rotation(theta1) @ mech.hull.T).T + t
        assert P[:, 1].min() == pytest.approx(0.0, abs=TOL)


def test_plan_columns_follow_the_mechanics():
    part = bundled_part("pentagon_fig6")
    mech = Mechanics(part.hull)
    ops = [Roll(x=-3.24), Roll(x=7.70), Roll(x=-3.24), Roll(x=-2.06)]
    cols, arrows = plan_columns(mech, mech.edge_theta, ["?"] * len(mech.edge_theta), ops, "start")
    assert [len(c.thetas) for c in cols] == [10, 6, 4, 4, 2]
    for k, pairs in enumerate(arrows):
        assert sorted({j for _, j in pairs}) == list(range(len(cols[k + 1].thetas)))  # every state is hit


def test_the_claims_statistics_on_a_hand_made_summary():
    from squeezeroll.planner.sweep_claims import (below_four, count_views, fraction_at_most, mean_trend,
                                                  pooled_by_state_pairs)
    # Two sizes, one convention: n = 4 orients 96 % within 3 operations, n = 5 only 90 %.
    curves = [{"n": 4, "start": "edges", "roll_set": "exact", "cdf": [0.5, 0.8, 0.96, 1.0], "mean": 1.74,
               "by_state_pairs": {"2": {"count": 3, "mean": 1.0}, "3": {"count": 1, "mean": 3.0}}},
              {"n": 5, "start": "edges", "roll_set": "exact", "cdf": [0.4, 0.7, 0.9, 1.0], "mean": 2.0,
               "by_state_pairs": {"2": {"count": 1, "mean": 2.0}}}]
    summary = {"starts": ["edges"], "roll_sets": ["exact"], "curves": curves}
    assert fraction_at_most(curves[0], 3) == 0.96 and fraction_at_most(curves[0], 9) == 1.0
    assert fraction_at_most(curves[0], 0) == 0.0
    views = count_views(summary)
    assert [k for k, _, _ in views] == ["edges/exact"]
    assert below_four(views, [4, 5]) == {"edges/exact": (0.9, 5, 4)}  # holds up to n = 4 at 95 %
    slope, drops = mean_trend(views[0][2], [4, 5])
    assert slope == pytest.approx(0.26) and drops == []
    assert pooled_by_state_pairs(summary, "edges", "exact") == {2: (4, 5.0), 3: (1, 3.0)}
