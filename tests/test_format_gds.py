"""GDSII and OASIS layouts (models/formats/gds.py, read through models/formats/layout_read.py),
from real files that gdstk and KLayout write here; KLayout's own reading (klayout.db, as
tools/bench/layout_corpus.py reads a file) is the reference for the files KLayout writes.

Truth: the trapezoid of docs/conventions.md [[0,0],[5,0],[4,2],[0.5,2.5]] (um) has that hull and
X_rev = 26.642223 (2 x perimeter); a reference maps a point v of its cell to
origin + m R(rot) F v, F = diag(1, -1) when x_reflection is set (the GDSII STRANS order:
reflect about x, magnify, rotate, translate), computed by hand below.
"""
import math
import os
import time
import sys
from pathlib import Path

import gdstk
import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.formats.gds import list_gds, load_gds
from squeezeroll.models.formats.gds_write import write_gds
from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.formats.outline import first_crossing
from squeezeroll.models.part import make_part
from shapes import TRAPEZOID
from squeezeroll.models.formats.part_files import load_part
from squeezeroll.models.formats.selection import PartEntry, Selector

#: tools/bench/ (not installed): its layout_corpus.py reads a layout with klayout.db directly, the
#: reference this file compares with.
BENCH = Path(__file__).resolve().parents[1] / "tools" / "bench"
sys.path.insert(0, str(BENCH))

TRAP = np.array(TRAPEZOID, dtype=float)
TRAP_JSON = os.path.join(os.path.dirname(__file__), "..", "models", "parts", "trapezoid.json")
X_REV_TRAP = 26.642223  # docs/conventions.md: 2 x perimeter of the trapezoid
TOL = 1e-9              # part units, for geometry computed through a transform
GRID_HALF_STEP = 0.5e-3 + 1e-12  # um: half a 1 nm database step (KLayout rounds flattened points to it)
TOL_X_REV = 1e-6
ANY = Selector()


def write_lib(path, cells, *, unit=1e-6, precision=1e-9, oasis=False):
    """Write a library of ``cells`` ({name: [shape or (cell name, Reference kwargs), ...]})."""
    lib = gdstk.Library(unit=unit, precision=precision)
    made = {name: lib.new_cell(name) for name in cells}
    for name, items in cells.items():
        for item in items:
            if isinstance(item, tuple):
                ref_name, kw = item
                made[name].add(gdstk.Reference(made[ref_name], **kw))
            else:
                made[name].add(item)
    (lib.write_oas if oasis else lib.write_gds)(str(path))
    return str(path)


def poly(points, layer=1, datatype=0):
    return gdstk.Polygon(np.asarray(points, dtype=float), layer=layer, datatype=datatype)


def trap_file(tmp_path, name="trap.gds", **kw):
    return write_lib(tmp_path / name, {"TRAP": [poly(TRAP)]}, **kw)


def box(x0, y0, x1, y1):
    return [[x0, y0], [x1, y0], [x1, y1], [x0, y1]]


# --------------------------------------------------------------------- defaults and units
def test_single_cell_single_layer_is_the_part(tmp_path):
    part = load_gds(trap_file(tmp_path), None, ANY)
    assert part.name == "TRAP" and part.units == "um"
    assert np.array_equal(part.hull, TRAP)  # on the 1 nm grid: exact
    assert any("library unit 1e-06 m, grid 1e-09 m" in n for n in part.notes)


def test_nm_grid_with_um_unit_reads_grid_points_exactly(tmp_path):
    # 1 um user unit, 1 nm database unit: (0.7, 0.123) um are 700 and 123 grid steps; scaling by
    # the grid gives 700 * 0.001 = 0.7000000000000001, the loader 700 / 1000 = 0.7 (the nearest
    # double).  KLayout starts a polygon at its lowest-left point: compare the vertex sets.
    pts = [[0.0, 0.0], [5.0, 0.0], [4.0, 2.0], [0.7, 0.123 + 2.0]]
    path = write_lib(tmp_path / "fine.gds", {"C": [poly(pts)]}, unit=1e-6, precision=1e-9)
    assert gdstk.gds_units(path) == (1e-6, 1e-9)
    part = load_gds(path, None, ANY)
    assert part.units == "um"
    assert sorted(part.vertices.tolist()) == sorted(pts)


@pytest.mark.parametrize("unit, name", [(1e-9, "nm"), (1e-3, "mm"), (1.0, "m"), (25.4e-6, "mil")])
def test_canonical_user_unit_is_the_part_unit(tmp_path, unit, name):
    path = trap_file(tmp_path, unit=unit, precision=unit * 1e-3)
    part = load_gds(path, None, ANY)
    assert part.units == name and np.array_equal(part.hull, TRAP)


def test_other_user_unit_is_converted_exactly_to_um(tmp_path):
    # user unit 0.1 um, grid 0.1 nm: a coordinate of 5 user units is 0.5 um, 0.7 is 0.07 um
    # (7000 grid steps / 10000 steps per um).
    pts = np.array([[0.0, 0.0], [5.0, 0.0], [4.0, 2.0], [0.7, 2.5]])
    path = write_lib(tmp_path / "odd.gds", {"C": [poly(pts)]}, unit=1e-7, precision=1e-10)
    part = load_gds(path, None, ANY)
    assert part.units == "um"
    assert sorted(part.vertices.tolist()) == [[0.0, 0.0], [0.07, 0.25], [0.4, 0.2], [0.5, 0.0]]
    assert any("converted to um" in n for n in part.notes)
    with pytest.raises(SqueezeRollError, match=r"odd\.gds: the file says its user unit is 1e-07 m .* but the units "
                                               r"given are 'um' \(1e-06 m\); give none"):
        load_gds(path, "um", ANY)


def test_units_given_must_agree_with_the_library(tmp_path):
    path = trap_file(tmp_path)
    assert load_gds(path, "um", ANY).units == "um"
    assert load_gds(path, "µm", ANY).units == "um"
    with pytest.raises(SqueezeRollError, match=r"trap\.gds: the file says units 'um' \(library unit 1e-06 m, grid "
                                               r"1e-09 m\) but the units given are 'nm'\."):
        load_gds(path, "nm", ANY)


# ------------------------------------------------------------------------------ OASIS
def test_oasis_file_reads_in_um(tmp_path):
    part = load_gds(trap_file(tmp_path, "trap.oas", oasis=True), None, ANY)
    assert part.units == "um" and np.array_equal(part.hull, TRAP)
    assert any(n.startswith("OASIS: micrometres by the OASIS standard") for n in part.notes)


def test_oasis_user_unit_is_the_micrometre(tmp_path):
    # OASIS keeps only the grid (steps per um): a library drawn in nm (grid 1 pm) reads back in um,
    # each coordinate / 1000, exactly (5 nm = 5000 steps of 1 pm = 0.005 um).
    path = trap_file(tmp_path, "nm.oas", unit=1e-9, precision=1e-12, oasis=True)
    part = load_gds(path, None, ANY)
    assert part.units == "um"
    assert part.hull.tolist() == (TRAP / 1000).tolist()
    with pytest.raises(SqueezeRollError, match=r"nm\.oas: the file says units 'um' \(micrometres by the OASIS "
                                               r"standard, grid 1e-12 m\) but the units given are 'nm'\."):
        load_gds(path, "nm", ANY)


def test_oasis_polygon_repetition_is_applied(tmp_path):
    # OASIS keeps a polygon's repetition (GDSII writes the copies out): TRAP and TRAP + (10, 0).
    rep = poly(TRAP)
    rep.repetition = gdstk.Repetition(columns=2, rows=1, spacing=(10, 0))
    path = write_lib(tmp_path / "rep.oas", {"C": [rep]}, oasis=True)
    assert len(gdstk.read_oas(path).cells[0].polygons) == 1
    with pytest.raises(SqueezeRollError, match=r"rep\.oas: cell C, layer 1/0 holds 2 polygons"):
        load_gds(path, None, ANY)
    part = load_gds(path, None, Selector(merge=True))
    assert np.array_equal(part.hull, [[0, 0], [15, 0], [14, 2], [10.5, 2.5], [0.5, 2.5]])


# --------------------------------------------------------------- flattening
def test_reference_with_rotation_magnification_reflection_is_flattened(tmp_path):
    origin, rot, mag = np.array([10.0, 5.0]), math.radians(30.0), 2.0
    path = write_lib(tmp_path / "ref.gds", {
        "TOP": [("P", dict(origin=tuple(origin), rotation=rot, magnification=mag, x_reflection=True))],
        "P": [poly(TRAP)]})
    part = load_gds(path, None, ANY)   # the top cell TOP, through its reference
    c, s = math.cos(rot), math.sin(rot)
    R = np.array([[c, -s], [s, c]])
    F = np.diag([1.0, -1.0])
    expected = origin + mag * TRAP @ (R @ F).T   # rows: origin + m R F v
    assert part.name == "TOP"
    # KLayout flattens onto the database grid (as the mask writer and DRC see the cell): each
    # coordinate within half a 1 nm step of the exact transform.
    got = part.vertices[np.lexsort(part.vertices.T[::-1])]
    assert np.allclose(got, expected[np.lexsort(expected.T[::-1])], rtol=0, atol=GRID_HALF_STEP)
    assert any("flattened through 1 referenced cell" in n for n in part.notes)


def test_array_reference_needs_merge_and_gives_the_hull_of_the_copies(tmp_path):
    path = write_lib(tmp_path / "arr.gds", {
        "TOP": [("P", dict(origin=(0, 0), columns=2, rows=1, spacing=(10, 0)))],
        "P": [poly(TRAP)]})
    with pytest.raises(SqueezeRollError, match=r"arr\.gds: cell TOP, layer 1/0 holds 2 polygons \(box \(0, 0\)-\(5, "
                                               r"2\.5\) um; box \(10, 0\)-\(15, 2\.5\) um\); ask for the hull of all "
                                               r"with --merge"):
        load_gds(path, None, ANY)
    part = load_gds(path, None, Selector(merge=True))
    # the hull of TRAP and TRAP + (10, 0): (0,0), (15,0), (14,2), (10.5,2.5), (0.5,2.5)
    assert np.allclose(part.hull, [[0, 0], [15, 0], [14, 2], [10.5, 2.5], [0.5, 2.5]], atol=TOL)


def test_flexpath_with_width_becomes_a_polygon(tmp_path):
    # An L path (0,0)-(10,0)-(10,5), width 2, flush ends, stored as a GDSII PATH element
    # (simple_path): its outline (0,1) (0,-1) (11,-1) (11,5) (9,5) (9,1), whose hull drops the
    # inner corner (9,1).
    path = write_lib(tmp_path / "path.gds", {"C": [gdstk.FlexPath([(0, 0), (10, 0), (10, 5)], 2, layer=3,
                                                                  simple_path=True)]})
    cell = gdstk.read_gds(path).cells[0]
    assert len(cell.paths) == 1 and not cell.polygons   # the file holds a path, not a polygon
    part = load_gds(path, None, ANY)
    assert np.allclose(part.hull, [[0, -1], [11, -1], [11, 5], [9, 5], [0, 1]], atol=TOL)


# ------------------------------------------------------------------ selecting
def several(tmp_path):
    """Two top cells; A has layers 1/0 (two boxes) and 2/5 (TRAP), B one box on 1/0 and a
    reference to C (TRAP on 7/0); C is referenced, so not top-level."""
    return write_lib(tmp_path / "lib.gds", {
        "A": [poly(box(0, 0, 1, 1)), poly(box(2, 0, 3, 2)), poly(TRAP, 2, 5)],
        "B": [poly(box(0, 0, 4, 1)), ("C", dict(origin=(100, 0)))],
        "C": [poly(TRAP, 7, 0)]})


def test_default_cell_needs_a_single_top_cell(tmp_path):
    path = several(tmp_path)
    with pytest.raises(SqueezeRollError, match=r"lib\.gds: the library has 2 top-level cells \('A', 'B'\); pick one "
                                               r"with --cell NAME"):
        load_gds(path, None, ANY)


def test_cell_by_name_and_unknown_cell(tmp_path):
    path = several(tmp_path)
    part = load_gds(path, None, Selector(cell="C"))   # a referenced cell may be read on its own
    assert part.name == "C" and np.array_equal(part.hull, TRAP)
    with pytest.raises(SqueezeRollError, match=r"lib\.gds: no cell 'D'; the cells are 'A', 'B', 'C'\."):
        load_gds(path, None, Selector(cell="D"))


def test_default_layer_needs_a_single_layer(tmp_path):
    path = several(tmp_path)
    with pytest.raises(SqueezeRollError, match=r"lib\.gds: cell A has polygons on 2 layers \(1/0 \(2 polygons\), "
                                               r"2/5 \(1 polygon\)\); pick one with --layer L/D\."):
        load_gds(path, None, Selector(cell="A"))


def test_layer_by_name_and_part_name_carries_it(tmp_path):
    path = several(tmp_path)
    part = load_gds(path, None, Selector(cell="A", layer="2/5"))
    assert part.name == "A 2/5" and np.array_equal(part.hull, TRAP)
    part = load_gds(path, None, Selector(cell="A", layer="1/0", merge=True))
    assert np.array_equal(part.hull, [[0, 0], [3, 0], [3, 2], [2, 2], [0, 1]])


def test_layer_not_in_the_cell(tmp_path):
    path = several(tmp_path)
    with pytest.raises(SqueezeRollError, match=r"lib\.gds: cell B, layer 2/0: no polygon on that layer; its layers "
                                               r"are 1/0 \(1 polygon\), 7/0 \(1 polygon\)\."):
        load_gds(path, None, Selector(cell="B", layer="2/0"))


def test_layer_must_be_layer_slash_datatype(tmp_path):
    with pytest.raises(SqueezeRollError, match=r"trap\.gds: --layer for a layout must be 'L/D' .* given 'metal'\."):
        load_gds(trap_file(tmp_path), None, Selector(layer="metal"))


def test_outline_selector_is_refused(tmp_path):
    with pytest.raises(SqueezeRollError, match=r"trap\.gds: --outline numbers the outlines of a drawing"):
        load_gds(trap_file(tmp_path), None, Selector(outline=0))


def test_cell_without_polygons(tmp_path):
    lib = gdstk.Library(unit=1e-6, precision=1e-9)
    lib.new_cell("EMPTY").add(gdstk.Label("just text", (0, 0)))
    path = str(tmp_path / "empty_cell.gds")
    lib.write_gds(path)
    with pytest.raises(SqueezeRollError, match=r"empty_cell\.gds: cell EMPTY holds no polygons"):
        load_gds(path, None, ANY)
    assert list_gds(path, None) == []


# ------------------------------------------------------------------ bad polygons
def test_zero_area_polygon(tmp_path):
    path = write_lib(tmp_path / "flat.gds", {"C": [poly([[0, 0], [1, 1], [2, 2], [3, 3]])]})
    with pytest.raises(SqueezeRollError, match=r"flat\.gds: cell C, layer 1/0: the polygon has zero area"):
        load_gds(path, None, ANY)


def test_zero_area_polygon_among_several(tmp_path):
    path = write_lib(tmp_path / "flat2.gds", {"C": [poly(TRAP), poly([[0, 0], [4, 0], [2, 0]])]})
    with pytest.raises(SqueezeRollError, match=r"flat2\.gds: cell C, layer 1/0: polygon 1 of 2 \(box \(0, 0\)-\(4, "
                                               r"0\) um\) has zero area"):
        load_gds(path, None, Selector(merge=True))


def test_self_intersecting_polygon(tmp_path):
    # The bow tie (0,0) (2,2) (2,0) (0,2), as KLayout orders it (0,0) (0,2) (2,0) (2,2): edge 1
    # (0,2)-(2,0) crosses edge 3 (2,2)-(0,0) at (1,1).
    path = write_lib(tmp_path / "bow.gds", {"C": [poly([[0, 0], [2, 2], [2, 0], [0, 2]])]})
    with pytest.raises(SqueezeRollError, match=r"bow\.gds: cell C, layer 1/0: the polygon crosses itself \(edges 1 "
                                               r"and 3 near \(1, 1\) um\); a part outline must be a simple polygon\."):
        load_gds(path, None, ANY)


def test_keyhole_polygon_with_a_hole_is_accepted(tmp_path):
    # gdstk's boolean joins a hole to its outline by a cut line run there and back: touching,
    # not crossing.  The hull is the outer square.
    ring = gdstk.boolean(gdstk.rectangle((0, 0), (10, 10)), gdstk.rectangle((3, 3), (6, 6)), "not")
    assert len(ring) == 1
    path = write_lib(tmp_path / "ring.gds", {"C": ring})
    part = load_gds(path, None, ANY)
    assert np.array_equal(part.hull, box(0, 0, 10, 10))
    # Its mass is the material's: 100 - 3 x 3 = 91 um^2, and a note says how it was read.
    assert part.area == pytest.approx(91) and any("touches itself (a keyhole" in n for n in part.notes)


def test_first_crossing_cases():
    assert first_crossing(TRAP) is None
    i, j, x = first_crossing(np.array([[0, 0], [2, 2], [2, 0], [0, 2]], dtype=float))
    assert (i, j) == (0, 2) and np.allclose(x, [1, 1])
    # Through a vertex: vertex 3 (2,0) lies inside edge 0 (0,0)-(4,0) and its neighbours (4,4),
    # (1,-2) are on opposite sides of it: the outline crosses there.
    i, j, x = first_crossing(np.array([[0, 0], [4, 0], [4, 4], [2, 0], [1, -2], [0, -2]], dtype=float))
    assert (i, j) == (0, 3) and np.allclose(x, [2, 0])
    # Touching without crossing (vertex 3 on edge 0, both neighbours above it): no crossing.
    assert first_crossing(np.array([[0, 0], [4, 0], [4, 4], [2, 0], [0, 4]], dtype=float)) is None
    # Far from the origin: the test works relative to the bounding box.
    assert first_crossing(TRAP + 1e6) is None



def _crossing_pairs_brute(p, rel=1e-9):
    """Every crossing (i, j) of the closed polygon p by its definition, pair by pair (exact rationals)."""
    from fractions import Fraction
    q = [(Fraction(x), Fraction(y)) for x, y in np.asarray(p, dtype=float)]
    k = len(q)
    xs, ys = [x for x, _ in q], [y for _, y in q]
    tol = Fraction(rel) * Fraction(math.hypot(float(max(xs) - min(xs)), float(max(ys) - min(ys))))

    def side(i, v):  # sign of v against edge i's line, 0 within tol (distance, compared squared)
        (ax, ay), (bx, by) = q[i], q[(i + 1) % k]
        c = (bx - ax) * (v[1] - ay) - (by - ay) * (v[0] - ax)
        l2 = max((bx - ax) ** 2 + (by - ay) ** 2, tol * tol)
        return 0 if c * c <= tol * tol * l2 else (1 if c > 0 else -1)

    out = set()
    for i in range(k):
        (ax, ay), (bx, by) = q[i], q[(i + 1) % k]
        l2 = max((bx - ax) ** 2 + (by - ay) ** 2, tol * tol)
        for j in range(k):
            gap = (j - i) % k
            if 2 <= gap <= k - 2 and side(i, q[j]) * side(i, q[(j + 1) % k]) < 0 and \
                    side(j, q[i]) * side(j, q[(i + 1) % k]) < 0:
                out.add((i, j))
            along = (bx - ax) * (q[j][0] - ax) + (by - ay) * (q[j][1] - ay)  # = |e_i| x distance along
            if gap not in (0, 1) and side(i, q[j]) == 0 and along > 0 and along * along > tol * tol * l2 and \
                    along < l2 and (l2 - along) ** 2 > tol * tol * l2 and \
                    side(i, q[j - 1]) * side(i, q[(j + 1) % k]) < 0:
                out.add((i, j))
    return out


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(st.integers(0, 6), st.integers(0, 6)), min_size=4, max_size=12))
def test_first_crossing_is_the_smallest_pair_of_brute_force(points):
    # Small integer grids: many touching, collinear and crossing cases.
    p = np.array(points, dtype=float)
    if len(np.unique(p, axis=0)) < len(p):
        return  # coincident vertices are not tested (the loaders drop them first)
    pairs = _crossing_pairs_brute(p)
    got = first_crossing(p)
    assert (got is None) == (not pairs)
    if pairs:
        assert got[:2] == min(pairs)


def test_first_crossing_of_5000_vertices_is_quick():
    t = np.linspace(0, 2 * np.pi, 5000, endpoint=False)
    circle = 1000 * np.column_stack([np.cos(t), np.sin(t)])
    t0 = time.perf_counter()
    assert first_crossing(circle) is None
    assert time.perf_counter() - t0 < 1.0  # a sweep: far below the 25 million pairs of all against all
    bent = circle.copy()
    bent[[10, 2510]] = bent[[2510, 10]]  # two far vertices swapped: edges 9 and 10 cross the far side
    assert first_crossing(bent)[0] == 9


# ------------------------------------------------------------------ files
def test_missing_file(tmp_path):
    with pytest.raises(SqueezeRollError, match=r"nothere\.gds: no such file\."):
        load_gds(str(tmp_path / "nothere.gds"), None, ANY)


def test_folder(tmp_path):
    (tmp_path / "dir.gds").mkdir()
    with pytest.raises(SqueezeRollError, match=r"dir\.gds: is a folder, not a layout file\."):
        load_gds(str(tmp_path / "dir.gds"), None, ANY)


def test_not_a_layout(tmp_path):
    (tmp_path / "text.gds").write_text("this is not a layout")
    with pytest.raises(SqueezeRollError, match=r"text\.gds: not a GDSII or OASIS layout \(it starts b'this is "):
        load_gds(str(tmp_path / "text.gds"), None, ANY)
    (tmp_path / "empty.oas").write_bytes(b"")
    with pytest.raises(SqueezeRollError, match=r"empty\.oas: not a GDSII or OASIS layout \(the file is empty"):
        load_gds(str(tmp_path / "empty.oas"), None, ANY)


def test_truncated_gds_is_one_line_and_prints_nothing(tmp_path, capfd):
    data = open(trap_file(tmp_path), "rb").read()
    (tmp_path / "cut.gds").write_bytes(data[:60])
    with pytest.raises(SqueezeRollError, match=r"cut\.gds: not a readable GDSII file \(KLayout: .+\)\.$") as info:
        load_gds(str(tmp_path / "cut.gds"), None, ANY)
    assert "\n" not in str(info.value)
    assert capfd.readouterr().err == ""  # KLayout's own output stayed in the child's captured stderr


# ------------------------------------------------------------------ listing
def test_list_gds_one_entry_per_cell_and_layer(tmp_path):
    entries = list_gds(several(tmp_path), None)
    assert all(isinstance(e, PartEntry) and e.units == "um" for e in entries)
    assert [e.where for e in entries] == ["cell A, layer 1/0, 2 polygons", "cell A, layer 2/5, 1 polygon",
                                          "cell B, layer 1/0, 1 polygon", "cell B, layer 7/0, 1 polygon",
                                          "cell C, layer 7/0, 1 polygon"]
    assert [e.selector for e in entries] == [Selector(cell="A", layer="1/0", merge=True),
                                             Selector(cell="A", layer="2/5"), Selector(cell="B", layer="1/0"),
                                             Selector(cell="B", layer="7/0"), Selector(cell="C", layer="7/0")]
    a10, a25, b10, b70, c70 = entries
    assert a10.vertices == 5 and a10.size == pytest.approx(math.hypot(3, 2)) and a10.centre == (1.5, 1.0)
    assert a25.vertices == 4 and a25.size == pytest.approx(math.hypot(5, 2.5)) and a25.centre == (2.5, 1.25)
    assert b70.centre == (102.5, 1.25)   # C's trapezoid through B's reference at (100, 0)
    assert c70.centre == (2.5, 1.25)


def test_each_listed_selector_loads_its_entry(tmp_path):
    path = several(tmp_path)
    for e in list_gds(path, None):
        part = load_gds(path, None, e.selector)
        assert len(part.hull) == e.vertices


# ------------------------------------------------------------------ writing
def trapezoid_part():
    return make_part(TRAP.tolist(), units="um", name="trapezoid", thickness=1.0)


def test_write_gds_round_trip(tmp_path):
    out = write_gds(trapezoid_part(), tmp_path / "out.gds")
    assert gdstk.gds_units(str(out)) == (1e-6, 1e-14)   # 5 um reach: grid 1e-8 um keeps it < 1e9 steps
    part = load_gds(str(out), None, ANY)
    assert part.name == "trapezoid" and part.units == "um"
    assert np.array_equal(part.hull, TRAP)
    assert [p.name for p in tmp_path.iterdir()] == ["out.gds"]   # no temporary file left
    again = write_gds(trapezoid_part(), tmp_path / "again.gds")
    assert again.read_bytes() == out.read_bytes()  # fixed timestamp: one part, one file


def test_write_gds_in_the_parts_units(tmp_path):
    part = make_part((TRAP * 1000).tolist(), units="nm", name="big trap")
    out = write_gds(part, tmp_path / "nm.gds")
    back = load_gds(str(out), None, ANY)
    assert back.units == "nm" and back.name == "big_trap" and np.array_equal(back.hull, TRAP * 1000)


def test_write_gds_refuses_what_gdsii_cannot_hold(tmp_path):
    huge = make_part((TRAP * 1e7).tolist(), units="um", name="huge")
    with pytest.raises(SqueezeRollError, match=r"huge\.gds: the part reaches 5e\+07 um from the origin, beyond "
                                               r"GDSII's 32-bit coordinates"):
        write_gds(huge, tmp_path / "huge.gds")
    with pytest.raises(SqueezeRollError, match=r"p\.oas: write_gds writes GDSII; name the file \.gds"):
        write_gds(trapezoid_part(), tmp_path / "p.oas")
    assert list(tmp_path.iterdir()) == []   # a failed write wrote nothing


def test_write_gds_with_jaws_touching_the_rotated_part(tmp_path):
    part = trapezoid_part()
    mech = Mechanics(part.hull)
    theta = 0.3
    out = write_gds(part, tmp_path / "jaws.gds", jaws=(theta, mech))
    cell = gdstk.read_gds(str(out)).cells[0]
    grid = 1e-8  # um, the grid write_gds chose (5.9 um reach)

    def layer(n):
        (p,) = cell.get_polygons(layer=n, datatype=0)
        return p.points

    c, s = math.cos(theta), math.sin(theta)
    rotated = TRAP @ np.array([[c, -s], [s, c]]).T   # R(theta) v, about the origin
    assert np.allclose(np.sort(layer(4), axis=0), np.sort(rotated, axis=0), atol=grid)
    lower, upper = layer(2), layer(3)
    assert lower[:, 1].max() == pytest.approx(rotated[:, 1].min(), abs=grid)   # touches from below
    assert upper[:, 1].min() == pytest.approx(rotated[:, 1].max(), abs=grid)   # touches from above
    assert upper[:, 1].min() - lower[:, 1].max() == pytest.approx(float(mech.jaw_distance(theta)), abs=2 * grid)
    for jaw in (lower, upper):   # each jaw spans the part
        assert jaw[:, 0].min() < rotated[:, 0].min() and jaw[:, 0].max() > rotated[:, 0].max()
    back = load_gds(str(out), None, Selector(layer="1/0"))
    assert np.array_equal(back.hull, TRAP)
    with pytest.raises(SqueezeRollError, match=r"jaws\.gds: cell trapezoid has polygons on 4 layers"):
        load_gds(str(out), None, ANY)


def test_write_gds_refuses_a_mechanics_of_another_hull(tmp_path):
    with pytest.raises(SqueezeRollError, match=r"x\.gds: the jaws' Mechanics is of another hull"):
        write_gds(trapezoid_part(), tmp_path / "x.gds", jaws=(0.0, Mechanics(np.array(box(0, 0, 3, 1), float))))


def test_gds_trapezoid_matches_the_json_part(tmp_path):
    json_part = load_part(TRAP_JSON)
    gds_part = load_gds(str(write_gds(json_part, tmp_path / "trapezoid.gds")), None, ANY)
    assert gds_part.units == json_part.units == "um"
    assert np.array_equal(gds_part.hull, json_part.hull)
    assert Mechanics(gds_part.hull).X_rev == pytest.approx(X_REV_TRAP, abs=TOL_X_REV)
    assert Mechanics(gds_part.hull).X_rev == Mechanics(json_part.hull).X_rev


# ------------------------------------------------------- files KLayout writes, read as KLayout reads them
def kl_layout(dbu=0.001):
    import klayout.db as kdb

    layout = kdb.Layout()
    layout.dbu = dbu
    return layout


def kl_write(layout, path, **options):
    """Write with KLayout (format from the name; ``.gz`` gzip-compressed); options: SaveLayoutOptions."""
    import klayout.db as kdb

    opt = kdb.SaveLayoutOptions()
    opt.format = "OASIS" if ".oas" in path.name else "GDS2"
    for key, value in options.items():
        setattr(opt, key, value)
    layout.write(str(path), opt)
    return str(path)


def assert_reads_as_klayout(path):
    """The listing has KLayout's (cell, layer) parts, shape counts and bbox centres
    (tools/bench/layout_corpus.py, which reads the file with klayout.db directly)."""
    from layout_corpus import compare, klayout_parts  # tools/bench/, on the path below

    entries = [e.to_dict() for e in list_gds(path, None)]
    reference = klayout_parts(path)
    assert entries and compare(entries, reference) == []
    return entries


def test_klayout_skewed_array_is_the_hull_of_its_copies(tmp_path):
    import klayout.db as kdb

    layout = kl_layout()
    top, sub = layout.create_cell("TOP"), layout.create_cell("SUB")
    sub.shapes(layout.layer(1, 0)).insert(kdb.Box(0, 0, 1000, 500))   # (0,0)-(1,0.5) um
    # array vectors a = (3, 1) um and b = (1, 2) um (not orthogonal), 2 x 2: copies at 0, a, b, a + b
    top.insert(kdb.CellInstArray(sub.cell_index(), kdb.Trans(), kdb.Vector(3000, 1000), kdb.Vector(1000, 2000), 2, 2))
    path = kl_write(layout, tmp_path / "skew.gds")
    assert_reads_as_klayout(path)
    part = load_gds(path, None, Selector(cell="TOP", merge=True))
    # hull of the four boxes' corners, by hand: (1,2.5) lies above the line (4,3.5)-(0,0.5), (2,2.5) below
    # the line (4,3.5)-(1,2.5); (4,1) is the first corner seen turning from (1,0).
    assert part.hull.tolist() == [[0, 0], [1, 0], [4, 1], [5, 3], [5, 3.5], [4, 3.5], [1, 2.5], [0, 0.5]]


def test_klayout_paths_with_every_end_type(tmp_path):
    import klayout.db as kdb

    layout = kl_layout()
    cell = layout.create_cell("P")
    spine = [kdb.Point(0, 0), kdb.Point(10000, 0)]        # (0,0)-(10,0) um, width 2 um
    ends = {0: (0, 0, False), 1: (1000, 1000, False), 2: (500, 1500, False), 3: (1000, 1000, True)}
    for datatype, (bgn, end, round_) in ends.items():     # flush, square, variable, round
        cell.shapes(layout.layer(3, datatype)).insert(kdb.Path(spine, 2000, bgn, end, round_))
    path = kl_write(layout, tmp_path / "paths.gds")   # GDSII path types 0, 2, 4 (extensions given), 1 (round)
    assert_reads_as_klayout(path)
    # OASIS has no round ends: KLayout writes the round path as a flush path and two CIRCLEs (3 shapes)
    assert "3 polygons" in assert_reads_as_klayout(kl_write(layout, tmp_path / "paths.oas"))[3]["where"]
    hull = {d: load_gds(path, None, Selector(layer=f"3/{d}")).hull for d in ends}
    assert hull[0].tolist() == box(0, -1, 10, 1)          # flush: the spine's length
    assert hull[1].tolist() == box(-1, -1, 11, 1)         # square: half the width beyond each end
    assert hull[2].tolist() == box(-0.5, -1, 11.5, 1)     # variable: 0.5 um before, 1.5 um after
    caps = hull[3][np.abs(hull[3][:, 0] - 5) > 5]         # the round caps' points beyond the spine's ends
    r = np.hypot(caps[:, 0] - np.where(caps[:, 0] < 5, 0, 10), caps[:, 1])
    assert len(caps) >= 8 and np.all(np.abs(r - 1) < 0.05)  # on the 1 um end circles, as KLayout approximates them


def test_klayout_boxes_properties_and_texts(tmp_path):
    import klayout.db as kdb

    layout = kl_layout()
    cell = layout.create_cell("C")
    shape = cell.shapes(layout.layer(1, 0)).insert(kdb.Box(0, 0, 3000, 1000))   # the 3 x 1 rectangle
    shape.set_property("role", "part")
    cell.shapes(layout.layer(1, 0)).insert(kdb.Text("label", kdb.Trans(kdb.Point(500, 500))))
    cell.shapes(layout.layer(2, 0)).insert(kdb.Text("only text", kdb.Trans(kdb.Point(0, 0))))
    path = kl_write(layout, tmp_path / "props.gds")
    (entry,) = assert_reads_as_klayout(path)   # texts are not parts: layer 2/0 is not listed
    assert entry["where"] == "cell C, layer 1/0, 1 polygon"
    assert load_gds(path, None, ANY).hull.tolist() == box(0, 0, 3, 1)


def test_klayout_zero_width_path_is_listed_and_refused_as_a_part(tmp_path):
    import klayout.db as kdb

    layout = kl_layout()
    layout.create_cell("Z").shapes(layout.layer(1, 0)).insert(
        kdb.Path([kdb.Point(0, 0), kdb.Point(5000, 0), kdb.Point(5000, 3000)], 0))   # an L of width 0
    path = kl_write(layout, tmp_path / "zero.gds")
    assert_reads_as_klayout(path)   # KLayout makes it a polygon there and back along the spine
    with pytest.raises(SqueezeRollError, match=r"zero\.gds: cell Z, layer 1/0: the polygon has zero area"):
        load_gds(path, None, ANY)


@pytest.mark.parametrize("dbu_um, steps_per_um", [(0.00025, 4000), (1e-4, 10000)])
@pytest.mark.parametrize("name", ["odd.gds", "odd.oas"])
def test_klayout_odd_database_units_read_exactly(tmp_path, dbu_um, steps_per_um, name):
    import klayout.db as kdb

    layout = kl_layout(dbu_um)
    steps = [[0, 0], [5 * steps_per_um, 0], [4 * steps_per_um, 2 * steps_per_um], [2801, 10001]]
    layout.create_cell("T").shapes(layout.layer(1, 0)).insert(kdb.Polygon([kdb.Point(x, y) for x, y in steps]))
    path = kl_write(layout, tmp_path / name)
    assert_reads_as_klayout(path)
    part = load_gds(path, None, ANY)
    assert part.units == "um"
    # whole grid steps / steps per um: the double nearest each true coordinate (2801 / 4000 = 0.70025)
    assert sorted(part.vertices.tolist()) == sorted([[x / steps_per_um, y / steps_per_um] for x, y in steps])


@pytest.mark.parametrize("name", ["trap.gds.gz", "trap.oas.gz"])
def test_gzip_compressed_layouts(tmp_path, name):
    import klayout.db as kdb

    layout = kl_layout()
    layout.create_cell("TRAP").shapes(layout.layer(1, 0)).insert(
        kdb.Polygon([kdb.Point(round(x * 1000), round(y * 1000)) for x, y in TRAP]))
    path = kl_write(layout, tmp_path / name)
    assert open(path, "rb").read(2) == b"\x1f\x8b"
    assert_reads_as_klayout(path)
    part = load_part(path)              # through the loader table: .gds.gz and .oas.gz are layouts
    assert np.array_equal(part.hull, TRAP)
    assert any("(gzip-compressed)" in n for n in part.notes)


def cblock_sizes(data):
    """[(uncompressed, compressed) byte counts] of the OASIS CBLOCK records (id 34, comp-type 0:
    raw deflate) found in ``data``, each checked by inflating it."""
    import zlib

    def varint(i):
        n, shift = 0, 0
        while True:
            n |= (data[i] & 0x7F) << shift
            shift += 7
            i += 1
            if not data[i - 1] & 0x80:
                return n, i

    found, i = [], data.find(b"\x22\x00")
    while i >= 0:
        try:
            size, j = varint(i + 2)
            packed_size, j = varint(j)
            if len(zlib.decompress(data[j:j + packed_size], -15)) == size:
                found.append((size, packed_size))
        except (zlib.error, IndexError):
            pass
        i = data.find(b"\x22\x00", i + 1)
    return found


def test_cblock_compressed_oasis(tmp_path):
    import klayout.db as kdb

    layout = kl_layout()
    cell = layout.create_cell("TRAP")
    cell.shapes(layout.layer(1, 0)).insert(kdb.Polygon([kdb.Point(round(x * 1000), round(y * 1000)) for x, y in TRAP]))
    packed = kl_write(layout, tmp_path / "cblock.oas", oasis_compression_level=10, oasis_write_cblocks=True)
    assert cblock_sizes(open(packed, "rb").read())   # the cell's records are in a deflated CBLOCK
    assert_reads_as_klayout(packed)
    assert np.array_equal(load_gds(packed, None, ANY).hull, TRAP)


def test_pcell_context_info_cell_is_not_a_part(tmp_path):
    # KLayout writes a PCell's context into a $$$CONTEXT_INFO$$$ cell; gdstk shows it as a cell.
    import klayout.db as kdb

    class Square(kdb.PCellDeclarationHelper):
        def __init__(self):
            super().__init__()
            self.param("side", self.TypeDouble, "side (um)", default=2.0)

        def produce_impl(self):
            s = round(self.side / self.layout.dbu)
            self.cell.shapes(self.layout.layer(1, 0)).insert(kdb.Box(0, 0, s, s))

    lib = kdb.Library()
    lib.layout().register_pcell("SQUARE", Square())
    lib.register("SQUEEZEROLL_TEST")
    layout = kl_layout()
    top = layout.create_cell("TOP")
    square = layout.create_cell("SQUARE", "SQUEEZEROLL_TEST", {"side": 3.0})
    top.insert(kdb.CellInstArray(square.cell_index(), kdb.Trans(kdb.Point(10000, 0))))
    path = kl_write(layout, tmp_path / "pcell.gds")
    assert "$$$CONTEXT_INFO$$$" in [c.name for c in gdstk.read_gds(path).cells]
    entries = assert_reads_as_klayout(path)
    assert [e["selector"] for e in entries] == ["--cell SQUARE --layer 1/0", "--cell TOP --layer 1/0"]
    assert load_gds(path, None, ANY).hull.tolist() == box(10, 0, 13, 3)


def test_oasis_context_info_and_ghost_cells_are_not_parts(tmp_path):
    # KLayout keeps an OASIS file's $$$CONTEXT_INFO$$$ cell as a cell, and makes a referenced but
    # undefined cell a ghost cell: neither is a part, and the part's notes say why.
    lib = gdstk.Library(unit=1e-6, precision=1e-9)
    lib.new_cell("$$$CONTEXT_INFO$$$").add(poly(box(0, 0, 1, 1)))
    lib.new_cell("T").add(poly(TRAP), gdstk.Reference("MISSING"))
    path = str(tmp_path / "meta.oas")
    lib.write_oas(path)
    assert [e.selector.cell for e in list_gds(path, None)] == ["T"]
    part = load_gds(path, None, ANY)
    assert np.array_equal(part.hull, TRAP)
    assert "OASIS: cell $$$CONTEXT_INFO$$$ is not a part: a KLayout meta cell" in part.notes
    assert "OASIS: cell MISSING is not a part: referenced but not defined in the file" in part.notes


def test_an_array_of_a_billion_copies_is_refused_before_flattening(tmp_path):
    # A GDSII AREF of 32767 x 32767 copies (the most its 16-bit counts hold; what a bit flip in an
    # OASIS repetition asks for too): 1073676289 shapes, beyond MAX_FLAT_SHAPES.
    from squeezeroll.models.formats.layout_read import MAX_FLAT_SHAPES

    path = write_lib(tmp_path / "huge.gds", {
        "TOP": [("P", dict(origin=(0, 0), columns=32767, rows=32767, spacing=(10, 10)))], "P": [poly(TRAP)]})
    assert 32767 ** 2 > MAX_FLAT_SHAPES
    with pytest.raises(SqueezeRollError, match=r"huge\.gds: not a readable GDSII file \(cell TOP flattens to 1073676289 "
                                               r"shapes; at most 10000000 are read, and a part is a few polygons\)\.$"):
        list_gds(path, None)


def test_klayout_warnings_become_the_parts_notes(tmp_path, monkeypatch):
    # KLayout prints its warnings to stdout before the child's JSON line (this one is what it says
    # for a duplicate OASIS cell name, e.g. in its own testdata/oasis/duplicate_cellname.oas).
    import subprocess
    import sys

    from squeezeroll.models.formats import layout_read

    path = trap_file(tmp_path)
    real = subprocess.run([sys.executable, "-m", layout_read.__name__, path, "", "top"], capture_output=True)
    said = (b"Warning: In file " + path.encode() + b":\nWarning: Same cell name TRAP, but different IDs: 3 and 0, "
            b"renaming first to TRAP_id$3 (position=1070)\n")
    monkeypatch.setattr(layout_read.subprocess, "run", lambda *a, **k: subprocess.CompletedProcess(
        [], returncode=0, stdout=said + real.stdout, stderr=b""))
    part = load_gds(path, None, ANY)
    assert ("KLayout: Same cell name TRAP, but different IDs: 3 and 0, renaming first to TRAP_id$3 (position=1070)"
            in part.notes)


def test_a_dying_or_hanging_reader_is_one_line(tmp_path, monkeypatch):
    import signal
    import subprocess

    from squeezeroll.models.formats import layout_read

    path = trap_file(tmp_path)
    dead = subprocess.CompletedProcess([], returncode=-signal.SIGSEGV, stdout=b"", stderr=b"")
    monkeypatch.setattr(layout_read.subprocess, "run", lambda *a, **k: dead)
    with pytest.raises(SqueezeRollError, match=r"trap\.gds: not a readable GDSII file \(KLayout's reader died with "
                                               r"SIGSEGV\)\.$"):
        load_gds(path, None, ANY)
    monkeypatch.undo()
    with pytest.raises(layout_read.LayoutReadError, match=r"^the read took over 0\.001 s and was stopped$"):
        layout_read.read_layout(path, timeout_s=0.001)


# -------------------------------------------------------------------------- fuzzing: never a crash
FUZZ_SCRIPT = """
import json, sys
sys.path.insert(0, %r)
from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.formats.part_files import list_parts
from layout_corpus import compare, klayout_parts
for path in sys.argv[1:]:
    try:
        entries = [e.to_dict() for e in list_parts(path)]
    except SqueezeRollError as exc:
        print(json.dumps({"path": path, "error": str(exc)}), flush=True)
        continue
    reference = klayout_parts(path)
    differ = [reference] if isinstance(reference, str) else compare(entries, reference)
    print(json.dumps({"path": path, "parts": len(entries), "differ": differ}), flush=True)
"""


def fuzz_bases(tmp_path):
    """Layouts of both formats with references, skewed arrays, paths, texts and properties (bytes)."""
    import klayout.db as kdb

    layout = kl_layout()
    top, sub = layout.create_cell("TOP"), layout.create_cell("SUB")
    sub.shapes(layout.layer(1, 0)).insert(kdb.Polygon([kdb.Point(round(x * 1000), round(y * 1000)) for x, y in TRAP]))
    sub.shapes(layout.layer(2, 5)).insert(kdb.Box(0, 0, 1000, 3000)).set_property("k", "v")
    top.shapes(layout.layer(3, 0)).insert(kdb.Path([kdb.Point(0, 0), kdb.Point(9000, 0), kdb.Point(9000, 4000)], 2000,
                                                   1000, 1000, True))
    top.shapes(layout.layer(1, 0)).insert(kdb.Text("t", kdb.Trans(kdb.Point(1, 2))))
    top.insert(kdb.CellInstArray(sub.cell_index(), kdb.Trans(kdb.Point(50000, 0)), kdb.Vector(20000, 3000),
                                 kdb.Vector(-2000, 15000), 3, 2))
    top.insert(kdb.CellInstArray(sub.cell_index(), kdb.ICplxTrans(2.0, 30.0, True, kdb.Vector(-50000, 7000))))
    names = ["base.gds", "base.oas", "cblock.oas"]
    paths = [kl_write(layout, tmp_path / names[0]), kl_write(layout, tmp_path / names[1]),
             kl_write(layout, tmp_path / names[2], oasis_compression_level=10, oasis_write_cblocks=True)]
    return [(name, open(p, "rb").read()) for name, p in zip(names, paths)]


def mutate(data, rng):
    """Truncated, bit-flipped, overwritten, cut-and-spliced or repeated bytes of a layout."""
    b = bytearray(data)
    how = rng.integers(5)
    if how == 0:
        return bytes(b[:rng.integers(1, len(b))])
    if how == 1:
        for i in rng.integers(0, len(b), rng.integers(1, 6)):
            b[i] ^= 1 << int(rng.integers(8))
    elif how == 2:
        for i in rng.integers(0, len(b), rng.integers(1, 4)):
            b[i] = int(rng.integers(256))
    elif how == 3:
        i, j = sorted(rng.integers(0, len(b), 2))
        b = b[:i] + b[j:]
    else:
        i, j = sorted(rng.integers(0, len(b), 2))
        b = b[:j] + b[i:j] + b[j:]
    return bytes(b)


def run_fuzz(tmp_path, count, seed):
    """Read ``count`` mutated layouts in one child process: each is a one-line error naming it,
    or parts that agree with klayout.db's reading of the same bytes."""
    import json
    import subprocess
    import sys

    rng = np.random.default_rng(seed)
    bases = fuzz_bases(tmp_path)
    paths = []
    for k in range(count):
        name, data = bases[k % len(bases)]
        path = tmp_path / f"fuzz{k}_{name}"
        path.write_bytes(mutate(data, rng))
        paths.append(str(path))
    # The reader runs in a process of its own: a crash is this test's failure, not a dead pytest worker.
    run = subprocess.run([sys.executable, "-c", FUZZ_SCRIPT % str(BENCH), *paths], capture_output=True, text=True,
                         timeout=3600)
    assert run.returncode == 0, f"the reader died (exit status {run.returncode}): {run.stderr[-2000:]}"
    # (klayout.db, read in that process for the comparison, prints its warnings there too)
    results = [json.loads(line) for line in run.stdout.splitlines() if line.startswith("{")]
    assert [r["path"] for r in results] == paths
    for r in results:
        if "error" in r:   # a one-line error naming the file
            assert r["error"].startswith(r["path"] + ": ") and "\n" not in r["error"], r
        else:              # or read as klayout.db reads it
            assert r["differ"] == [], r
    return results


def test_fuzzed_layouts_are_read_or_refused_in_one_line(tmp_path):
    results = run_fuzz(tmp_path, 12, seed=23)
    assert any("error" in r for r in results) and any("parts" in r for r in results)


@pytest.mark.slow  # a few hundred reads, each in a child process
def test_many_fuzzed_layouts_are_read_or_refused_in_one_line(tmp_path):
    results = run_fuzz(tmp_path, 360, seed=2002)
    assert sum("error" in r for r in results) > 50 and sum("parts" in r for r in results) > 50
