"""models/hull.py: the cleaned convex hull, numbered as docs/conventions.md fixes.

Truth used here: a polygon from random_polygon is strictly convex and counter-clockwise, so
its hull is exactly its vertex set; shuffling it, adding interior points, exact duplicates and
midpoints of edges must not change that set.  Numbering: vertex 0 is the lexicographic minimum
(x, then y), then counter-clockwise (every turn a strict left turn).
"""
import math

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.hull import REL_TOL, convex_hull, signed_area
from squeezeroll.models.random_part import random_polygon
from shapes import RECT

#: Exact arithmetic on the test's own coordinates (copies of input points).
TOL = 1e-9
SQUARE = [[0, 0], [4, 0], [4, 4], [0, 4]]
#: Scales at which cleaning must give the same result (relative tolerance).
SCALES = (1e-6, 1.0, 1e6)


def lexicographic_first(v):
    """Index of the point with the smallest x, then the smallest y."""
    return int(np.lexsort((v[:, 1], v[:, 0]))[0])


def cross(a, b):
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


def assert_numbered(v):
    """Vertex 0 lexicographically first; every turn a strict left turn (convex, CCW)."""
    assert lexicographic_first(v) == 0
    e = np.roll(v, -1, axis=0) - v
    turns = cross(e, np.roll(e, -1, axis=0))
    assert (turns > 0).all()


def same_cycle(a, b):
    """True when the (n, 2) polygons a and b have the same vertices in the same cyclic order."""
    if a.shape != b.shape:
        return False
    return any(np.allclose(np.roll(a, k, axis=0), b, atol=TOL, rtol=0) for k in range(len(a)))


# ------------------------------------------------------------------ numbering
def test_square_numbered_from_lower_left_counter_clockwise():
    h = convex_hull([[4, 4], [0, 4], [0, 0], [4, 0]])  # CCW, but starting elsewhere
    np.testing.assert_allclose(h.vertices, SQUARE, atol=TOL)
    assert h.input_index.tolist() == [2, 3, 0, 1]


def test_vertex_zero_breaks_ties_in_x_by_smallest_y():
    # Two points share the smallest x = 0; vertex 0 is the lower one, (0, 1).
    h = convex_hull([[0, 3], [0, 1], [5, 0], [6, 4]])
    np.testing.assert_allclose(h.vertices[0], [0, 1], atol=TOL)
    assert_numbered(h.vertices)


@settings(max_examples=40, deadline=None)
@given(n=st.integers(3, 12), index=st.integers(0, 10_000), seed=st.integers(0, 3))
def test_random_convex_polygon_keeps_all_vertices_in_convention_order(n, index, seed):
    v = random_polygon(n, seed, index)
    perm = np.random.default_rng(index).permutation(n)
    h = convex_hull(v[perm])
    assert len(h.vertices) == n
    assert_numbered(h.vertices)
    assert same_cycle(h.vertices, v)
    np.testing.assert_array_equal(h.vertices, v[perm][h.input_index])


@settings(max_examples=30, deadline=None)
@given(n=st.integers(3, 10), index=st.integers(0, 10_000))
def test_interior_points_are_dropped_and_listed(n, index):
    rng = np.random.default_rng(index)
    v = random_polygon(n, 7, index)
    # Convex combinations with all weights > 0 lie strictly inside.
    w = rng.dirichlet(np.ones(n), size=4) * 0.98 + 0.02 / n
    pts = np.vstack([v, w @ v])
    h = convex_hull(pts)
    assert same_cycle(h.vertices, v)
    note = [s for s in h.notes if "not convex" in s]
    assert len(note) == 1
    assert f"dropping 4 input vertex index [{n}, {n + 1}, {n + 2}, {n + 3}]" in note[0]


def test_edge_vertex_numbering_edge_e_runs_from_vertex_e_to_e_plus_1():
    h = convex_hull(SQUARE)
    edges = np.roll(h.vertices, -1, axis=0) - h.vertices
    # Counter-clockwise square from (0,0): +x, +y, -x, -y.
    np.testing.assert_allclose(edges, [[4, 0], [0, 4], [-4, 0], [0, -4]], atol=TOL)


# ------------------------------------------------------------------ cleaning
def test_exact_duplicate_is_dropped_with_a_note():
    h = convex_hull(SQUARE + [[0, 0]])  # a closed polygon repeats its first point
    np.testing.assert_allclose(h.vertices, SQUARE, atol=TOL)
    assert any("dropped 1 duplicate point(s): input index [4]" in s for s in h.notes)


def test_collinear_midpoint_is_dropped():
    pts = [[0, 0], [2, 0], [4, 0], [4, 4], [0, 4]]
    h = convex_hull(pts)
    np.testing.assert_allclose(h.vertices, SQUARE, atol=TOL)
    assert any("dropping 1 input vertex index [1]" in s for s in h.notes)


def test_non_convex_input_replaced_by_hull_with_note_listing_dropped_vertex():
    # A square with a notch: vertex 3 (2, 1) is a reflex vertex.
    pts = [[0, 0], [4, 0], [4, 4], [2, 1], [0, 4]]
    h = convex_hull(pts)
    np.testing.assert_allclose(h.vertices, SQUARE, atol=TOL)
    assert h.notes == ["input is not convex or has collinear points: the contacts use its hull, "
                       "dropping 1 input vertex index [3]"]


def test_clockwise_input_reordered_with_a_note():
    pts = [[0, 0], [0, 4], [4, 4], [4, 0]]
    h = convex_hull(pts)
    np.testing.assert_allclose(h.vertices, SQUARE, atol=TOL)
    assert h.input_index.tolist() == [0, 3, 2, 1]
    assert h.notes == ["input vertices were clockwise: reordered counter-clockwise"]


def test_counter_clockwise_convex_input_has_no_notes():
    assert convex_hull(SQUARE).notes == []


@pytest.mark.parametrize("scale", SCALES)
def test_near_duplicate_within_relative_tolerance_is_dropped_at_every_scale(scale):
    # Displaced by 1e-3 x REL_TOL x the diagonal: a duplicate whatever the units.
    eps = 1e-3 * REL_TOL * 4 * math.sqrt(2)
    pts = np.array(SQUARE + [[0, 4 + eps]], dtype=float) * scale
    h = convex_hull(pts)
    assert h.input_index.tolist() == [0, 1, 2, 3]
    assert any("duplicate" in s for s in h.notes)


@pytest.mark.parametrize("scale", SCALES)
def test_nearly_collinear_point_within_tolerance_is_dropped_at_every_scale(scale):
    eps = 1e-3 * REL_TOL * 4 * math.sqrt(2)
    pts = np.array([[0, 0], [2, -eps], [4, 0], [4, 4], [0, 4]], dtype=float) * scale
    h = convex_hull(pts)
    assert h.input_index.tolist() == [0, 2, 3, 4]


@pytest.mark.parametrize("scale", SCALES)
def test_point_well_outside_tolerance_is_kept_at_every_scale(scale):
    # 1e-6 of the size is a real (if small) corner, five orders above REL_TOL.
    eps = 1e-6 * 4
    pts = np.array([[0, 0], [2, -eps], [4, 0], [4, 4], [0, 4]], dtype=float) * scale
    h = convex_hull(pts)
    assert h.input_index.tolist() == [0, 1, 2, 3, 4]
    assert h.notes == []


@settings(max_examples=25, deadline=None)
@given(n=st.integers(3, 9), index=st.integers(0, 10_000))
def test_cleaning_is_scale_invariant_on_random_dirty_input(n, index):
    rng = np.random.default_rng(index)
    v = random_polygon(n, 11, index)
    size = float(np.linalg.norm(np.ptp(v, axis=0)))
    mids = 0.5 * (v + np.roll(v, -1, axis=0))                     # collinear midpoints
    dup = v[rng.integers(0, n, 2)] + 1e-3 * REL_TOL * size         # near-duplicates
    inner = rng.dirichlet(np.ones(n), size=2) @ v * 0.5            # interior (centroid is 0)
    pts = np.vstack([v, mids, dup, inner])[rng.permutation(2 * n + 4)]
    results = [convex_hull(pts * s) for s in SCALES]
    for r, s in zip(results, SCALES):
        assert r.input_index.tolist() == results[0].input_index.tolist()
        assert r.notes == results[0].notes
        np.testing.assert_allclose(r.vertices / s, results[0].vertices / SCALES[0], rtol=0, atol=TOL * size)
    assert same_cycle(results[1].vertices, v)


def test_signed_area_is_positive_for_counter_clockwise():
    assert signed_area(np.array(SQUARE, float)) == pytest.approx(16.0, abs=TOL)
    assert signed_area(np.array(SQUARE[::-1], float)) == pytest.approx(-16.0, abs=TOL)


# ------------------------------------------------------------------ errors
def test_fewer_than_three_distinct_points_is_an_error():
    with pytest.raises(SqueezeRollError, match=r"needs at least 3 distinct points; given 2"):
        convex_hull([[0, 0], [1, 1], [0, 0]], where="parts/gear.json")


def test_duplicates_only_is_an_error_naming_the_source():
    with pytest.raises(SqueezeRollError, match=r"^parts/gear\.json: 'vertices' needs at least 3 distinct points; "
                                               r"given 1\.$"):
        convex_hull([[1, 1], [1, 1], [1, 1]], where="parts/gear.json")


@pytest.mark.parametrize("scale", SCALES)
def test_all_collinear_is_an_error(scale):
    with pytest.raises(SqueezeRollError, match=r"all collinear; a part needs area"):
        convex_hull(np.array([[0, 0], [1, 1], [2, 2], [5, 5]], dtype=float) * scale)


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_non_finite_coordinate_is_an_error_naming_the_vertex(bad):
    with pytest.raises(SqueezeRollError, match=r"must be finite numbers; vertex 2 is "):
        convex_hull([[0, 0], [1, 0], [bad, 1]])


def test_wrong_shape_is_an_error():
    with pytest.raises(SqueezeRollError, match=r"must be a list of \[x, y\] pairs; given shape \(3, 3\)"):
        convex_hull([[0, 0, 0], [1, 0, 0], [0, 1, 0]])


@pytest.mark.parametrize("scale, words", [(1e200, "give its vertices in a smaller unit"),
                                          (1e-200, "give its vertices in a larger unit")])
def test_a_part_beyond_double_precision_gets_a_one_line_size_error(scale, words):
    # Coordinates near 1e200 would otherwise end in a scipy message ("value of p too large").
    with pytest.raises(SqueezeRollError, match=words):
        convex_hull(scale * np.array(RECT))


def test_a_part_too_far_from_its_origin_to_resolve_is_refused():
    with pytest.raises(SqueezeRollError, match="too far for its coordinates to resolve its shape"):
        convex_hull(1e12 + np.array(RECT))


@pytest.mark.parametrize("scale", [1e-90, 1e90])
def test_parts_at_the_ends_of_the_size_range_plan_like_the_unit_part(scale):
    # Scale invariance: the shortest plan of the 3 x 1 rectangle has the same length and final
    # set at any size, and its rolls scale with it.
    from squeezeroll.models.part import make_part
    from squeezeroll.planner.plan import make_plan
    rect = np.array(RECT, dtype=float)
    unit, scaled = make_plan(make_part(rect, units="um")), make_plan(make_part(scale * rect, units="um"))
    assert scaled.length == unit.length and scaled.final_states == unit.final_states
    assert np.allclose(np.array(scaled.rolls) / scale, unit.rolls, rtol=1e-9)
