"""models/rollsets.py: the paper's roll set, exact cells and the distinct roll maps.

Truth: thresholds come from Mechanics.thresholds (checked against quadrature in
test_mechanics.py); cells and maps are checked against probing and fine scans of x with
Mechanics.roll_state, which knows nothing of cells.
"""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.part import make_part
from squeezeroll.models.random_part import random_polygon
from squeezeroll.models.rollsets import (MERGE_REL_TOL, distinct_roll_maps, exact_cells, margin_to_thresholds,
                                         paper_roll_set)
from shapes import RECT, TRAPEZOID

TOL = 1e-9
TOL_PRINTED = 5e-7
#: Fractions of a cell at which a roll map is probed.
PROBES = (1e-6, 0.01, 0.25, 0.5, 0.75, 0.99, 1 - 1e-6)


def mech_of(vertices):
    return Mechanics(make_part(vertices, units="um").hull)


def random_mech(n, index, seed=0):
    return Mechanics(make_part(random_polygon(n, seed, index), units="um").hull)


@pytest.fixture(scope="module")
def trap():
    return mech_of(TRAPEZOID)


def merged(values, mech):
    t = np.sort(np.ravel(values))
    return t[np.concatenate([[True], np.diff(t) > MERGE_REL_TOL * mech.X_rev])]


def all_thresholds(mech, thetas, lo, hi):
    return merged(np.concatenate([mech.thresholds(t, lo, hi) for t in thetas]), mech)


def roll_maps(mech, thetas, x):
    """(len(x), len(thetas)) state ids after rolling each orientation by each x."""
    return mech.roll_state(np.asarray(thetas)[None, :], np.asarray(x)[:, None])


# ------------------------------------------------------------------ paper set
def test_trapezoid_paper_set_has_a_roll_between_minus_4_5_and_minus_0_980581(trap):
    p = paper_roll_set(trap)
    assert ((p > -4.5) & (p < -0.980581)).any()
    # -2.74029 is the midpoint of -4.5 and -0.980581 (consecutive first thresholds).
    assert np.min(np.abs(p - (-4.5 - 0.9805806756909208) / 2)) < TOL


def test_paper_set_is_the_midpoints_of_the_first_two_thresholds_of_every_edge_orientation(trap):
    firsts = []
    for t in trap.edge_theta:
        T = trap.thresholds(t, -2 * trap.X_rev, 2 * trap.X_rev)
        firsts += list(T[T < 0][-2:]) + list(T[T > 0][:2])
    t = merged(firsts, trap)
    mids = 0.5 * (t[:-1] + t[1:])
    mids = mids[~((t[:-1] < 0) & (t[1:] > 0))]  # the identity midpoint is left out
    np.testing.assert_allclose(paper_roll_set(trap), mids, atol=TOL)


@settings(max_examples=30, deadline=None)
@given(n=st.integers(3, 12), index=st.integers(0, 100_000))
def test_paper_set_holds_no_threshold_and_no_identity(n, index):
    mech = random_mech(n, index)
    p = paper_roll_set(mech)
    assert (np.diff(p) > 0).all()
    margin = margin_to_thresholds(mech, mech.edge_F, p)
    assert (margin > 0).all()
    # the identity midpoint lies between the nearest thresholds either side of 0
    T = all_thresholds(mech, mech.edge_theta, -mech.X_rev, mech.X_rev)
    assert not ((p > T[T < 0].max()) & (p < T[T > 0].min())).any()


def test_rectangle_paper_set():
    # Rectangle thresholds +-1, +-3, +-5, +-7 (first two of each state): midpoints +-2, +-4, +-6.
    np.testing.assert_allclose(paper_roll_set(mech_of(RECT)), [-6, -4, -2, 2, 4, 6], atol=TOL)


# ------------------------------------------------------------------ exact cells
@settings(max_examples=30, deadline=None)
@given(n=st.integers(3, 12), index=st.integers(0, 100_000), frac=st.sampled_from([0.2, 0.7, 1.0, 1.6]),
       edges=st.booleans())
def test_roll_maps_are_constant_within_each_exact_cell(n, index, frac, edges):
    mech = random_mech(n, index)
    stroke = frac * mech.X_rev
    thetas = mech.edge_theta if edges else mech.state_theta
    cells = exact_cells(mech, mech.F(thetas), stroke)
    for lo, hi, x in zip(cells.lo, cells.hi, cells.x):
        a, b = max(lo, -stroke), min(hi, stroke)
        probes = a + (b - a) * np.array(PROBES)
        maps = roll_maps(mech, thetas, np.append(probes, x))
        assert (maps == maps[-1]).all()
        assert a <= x <= b


@settings(max_examples=30, deadline=None)
@given(n=st.integers(3, 12), index=st.integers(0, 100_000), frac=st.sampled_from([0.2, 0.7, 1.0, 1.6]))
def test_exact_cells_tile_the_stroke_but_the_identity_cell(n, index, frac):
    mech = random_mech(n, index)
    stroke = frac * mech.X_rev
    cells = exact_cells(mech, mech.state_F, stroke)
    T = all_thresholds(mech, mech.state_theta, -stroke - mech.X_rev, stroke + mech.X_rev)
    inside = T[(T > -stroke) & (T < stroke)]
    ends = np.union1d(cells.lo, cells.hi)
    # every threshold in the stroke is a cell end, every cell end a threshold
    assert all(np.min(np.abs(ends - t)) < TOL * mech.X_rev for t in inside)
    assert all(np.min(np.abs(T - e)) < TOL * mech.X_rev for e in ends)
    # with the identity cell (last negative threshold, first positive one) they form a chain
    # of consecutive cells from beyond -stroke to beyond +stroke
    identity = (T[T < 0].max(), T[T > 0].min())
    lo = np.sort(np.append(cells.lo, identity[0]))
    hi = np.sort(np.append(cells.hi, identity[1]))
    np.testing.assert_allclose(hi[:-1], lo[1:], rtol=0, atol=TOL * mech.X_rev)
    assert lo[0] <= -stroke and hi[-1] >= stroke
    assert not ((cells.lo < 0) & (cells.hi > 0)).any()


@settings(max_examples=20, deadline=None)
@given(n=st.integers(3, 12), index=st.integers(0, 100_000))
def test_exact_cell_margin_is_the_distance_to_the_nearer_end(n, index):
    mech = random_mech(n, index)
    cells = exact_cells(mech, mech.state_F, mech.X_rev)
    np.testing.assert_allclose(cells.margin, np.minimum(cells.x - cells.lo, cells.hi - cells.x), atol=TOL)
    np.testing.assert_allclose(margin_to_thresholds(mech, mech.state_F, cells.x), cells.margin,
                               atol=TOL * mech.X_rev)


def test_trapezoid_edge_cells_split_where_unstable_orientations_cross_a_maximum(trap):
    # (1.568929, 6.271602) is one cell for the states but three for the edge orientations:
    # 2.236068 and 4.785578 are thresholds of the unstable [2, 1] at 1.107149.
    cells = exact_cells(trap, trap.edge_F, trap.X_rev)
    inner = [(lo, hi) for lo, hi in zip(cells.lo, cells.hi) if 1.5 < lo < 6.0]
    np.testing.assert_allclose([lo for lo, _ in inner][:4], [1.568929, 2.236068, 4.785578, 5.913023],
                               atol=TOL_PRINTED)
    state_maps = roll_maps(trap, trap.state_theta, [1.9, 3.5, 5.5, 6.1])
    assert (state_maps == state_maps[0]).all()
    edge_sets = [sorted(set(r)) for r in roll_maps(trap, trap.edge_theta, [1.9, 3.5, 5.5, 6.1])]
    assert edge_sets[0] == [0, 2] and edge_sets[2] == [0, 2]
    assert edge_sets[1] != [0, 2] and edge_sets[3] != [0, 2]


# ------------------------------------------------------------------ distinct roll maps
@settings(max_examples=30, deadline=None)
@given(n=st.integers(3, 12), index=st.integers(0, 100_000), frac=st.sampled_from([0.3, 1.0]))
def test_distinct_roll_maps_have_no_duplicates_and_no_identity(n, index, frac):
    mech = random_mech(n, index)
    maps = distinct_roll_maps(mech, frac * mech.X_rev)
    images = [tuple(int(v) for v in img) for _, _, _, img in maps]
    assert len(set(images)) == len(images)
    assert tuple(range(mech.num_states)) not in images
    for x, lo, hi, img in maps:
        assert lo < x < hi or x == frac * mech.X_rev or x == -frac * mech.X_rev
        assert roll_maps(mech, mech.state_theta, [x])[0].tolist() == list(img)


def grid_maps(mech, stroke, points):
    x = np.linspace(-stroke, stroke, points)
    maps = {tuple(r) for r in roll_maps(mech, mech.state_theta, x).tolist()}
    maps.discard(tuple(range(mech.num_states)))
    return maps


@pytest.mark.parametrize("vertices", [TRAPEZOID, RECT], ids=["trapezoid", "rectangle"])
def test_distinct_roll_maps_of_worked_examples_match_a_fine_scan(vertices):
    mech = mech_of(vertices)
    maps = {tuple(int(v) for v in img) for *_, img in distinct_roll_maps(mech, mech.X_rev)}
    assert maps == grid_maps(mech, mech.X_rev, 40001)
    assert len(maps) == 7


@pytest.mark.slow  # over a second of Drake or a whole pipeline: CI runs it (README)
def test_distinct_roll_maps_match_a_fine_scan_on_random_parts():
    checked = 0
    for index in range(60):
        mech = random_mech(3 + index % 8, index, seed=21)
        stroke = mech.X_rev * (1.0 if index % 2 else 0.45)
        points = 40001
        step = 2 * stroke / (points - 1)
        T = all_thresholds(mech, mech.state_theta, -stroke, stroke)
        if np.diff(T).min() < 4 * step:  # a cell too narrow for the scan to be sure to hit
            continue
        maps = {tuple(int(v) for v in img) for *_, img in distinct_roll_maps(mech, stroke)}
        assert maps == grid_maps(mech, stroke, points), index
        checked += 1
    assert checked >= 20
