"""models/part.py and models/formats/part_files.py: parts, part files (JSON, CSV), validation and one-line errors."""
import json
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

import squeezeroll.models
from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.part import DEFAULT_DENSITY_KG_M3, make_part
from squeezeroll.models.formats.part_files import load_part
from shapes import RECT

TOL = 1e-9
PARTS = Path(squeezeroll.models.__file__).parent / "parts"


def write(path, text):
    path.write_text(text)
    return path


def write_json_part(path, **fields):
    return write(path, json.dumps(fields))


# ------------------------------------------------------------------ reading
def test_bundled_trapezoid_loads_with_its_units_and_hull(tmp_path):
    part = load_part(PARTS / "trapezoid.json")
    assert part.units == "um"
    assert part.name == "trapezoid"
    np.testing.assert_allclose(part.hull, [[0, 0], [5, 0], [4, 2], [0.5, 2.5]], atol=TOL)
    assert part.thickness == pytest.approx(1.0, abs=TOL)
    assert part.density_kg_m3 == pytest.approx(2329.0, abs=TOL)


@pytest.mark.parametrize("name", sorted(p.name for p in PARTS.glob("*.json")))
def test_every_bundled_part_loads(name):
    part = load_part(PARTS / name)
    assert part.n >= 3


def test_comb_drive_is_replaced_by_its_hull_with_a_note():
    part = load_part(PARTS / "comb_drive_L.json")
    # The L's outer corners and the outermost tooth tip (100, 35); the other tips lie below the
    # line from (100, 35) to (20, 80) (at x = 55 it is at y = 35 + 45 * 45 / 80 = 60.3 > 35).
    np.testing.assert_allclose(part.hull, [[0, 0], [120, 0], [120, 20], [100, 35], [20, 80], [0, 80]], atol=TOL)
    assert any("not convex" in n and "dropping 12 input vertex" in n for n in part.notes)


def test_csv_with_header_and_comment_loads_with_units(tmp_path):
    f = write(tmp_path / "rect.csv", "x,y\n# a comment\n0,0\n3,0\n\n3,1\n0,1\n")
    part = load_part(f, units="mm")
    assert part.units == "mm"
    np.testing.assert_allclose(part.hull, RECT, atol=TOL)
    assert part.name == "rect"


def test_micro_sign_spelling_is_canonical_um():
    assert make_part(RECT, units="µm").units == "um"
    assert make_part(RECT, units="μm").units == "um"


def test_default_thickness_is_a_tenth_of_the_diagonal_with_a_note():
    part = make_part(RECT, units="um")
    assert part.thickness == pytest.approx(0.1 * np.sqrt(10), abs=TOL)  # diagonal of 3 x 1 is sqrt(10)
    assert any("thickness not given" in n for n in part.notes)
    assert part.density_kg_m3 == DEFAULT_DENSITY_KG_M3


def test_to_dict_round_trips_through_a_file(tmp_path):
    part = make_part([[0, 0], [0, 4], [4, 4], [4, 0]], units="mm", name="sq", thickness=2.0)
    f = write(tmp_path / "sq.json", json.dumps(part.to_dict()))
    back = load_part(f)
    np.testing.assert_allclose(back.hull, part.hull, atol=TOL)
    assert (back.units, back.name, back.thickness) == ("mm", "sq", 2.0)


def test_clockwise_file_is_accepted_with_a_note(tmp_path):
    f = write_json_part(tmp_path / "cw.json", units="um", vertices=RECT[::-1])
    part = load_part(f)
    np.testing.assert_allclose(part.hull, RECT, atol=TOL)
    assert "input vertices were clockwise: reordered counter-clockwise" in part.notes


def test_file_units_and_matching_option_agree(tmp_path):
    f = write_json_part(tmp_path / "p.json", units="um", vertices=RECT)
    assert load_part(f, units="µm").units == "um"


# ------------------------------------------------------------------ errors
def test_missing_units_is_an_error():
    with pytest.raises(SqueezeRollError, match=r"^gear: 'units' is required .*never guesses units\.$"):
        make_part(RECT, units=None, where="gear")


def test_json_file_without_units_is_an_error(tmp_path):
    f = write_json_part(tmp_path / "nounits.json", vertices=RECT)
    with pytest.raises(SqueezeRollError, match=r"nounits\.json: 'units' is required"):
        load_part(f)


def test_unknown_units_is_an_error_naming_the_value(tmp_path):
    f = write_json_part(tmp_path / "furlong.json", units="furlong", vertices=RECT)
    with pytest.raises(SqueezeRollError, match=r"furlong\.json: 'units' must be one of .*; given 'furlong'\."):
        load_part(f)


def test_units_in_file_and_option_that_disagree_is_an_error(tmp_path):
    f = write_json_part(tmp_path / "p.json", units="um", vertices=RECT)
    with pytest.raises(SqueezeRollError, match=r"the file says units 'um' but the units given are 'mm'"):
        load_part(f, units="mm")


def test_nonexistent_file_is_an_error(tmp_path):
    with pytest.raises(SqueezeRollError, match=r"missing\.json: no such file\."):
        load_part(tmp_path / "missing.json")


def test_unreadable_file_is_an_error(tmp_path):
    d = tmp_path / "folder.json"
    d.mkdir()
    with pytest.raises(SqueezeRollError, match=r"folder\.json: is a folder; give a part file"):
        load_part(d)


def test_binary_file_is_an_error(tmp_path):
    f = tmp_path / "bin.json"
    f.write_bytes(b"\xff\xfe\x00\x81")
    with pytest.raises(SqueezeRollError, match=r"bin\.json: cannot read the file"):
        load_part(f)


def test_truncated_json_is_an_error(tmp_path):
    f = write(tmp_path / "trunc.json", '{"units": "um", "vertices": [[0, 0], [1, 0],')
    with pytest.raises(SqueezeRollError, match=r"trunc\.json: not valid JSON \(.* at line 1\)"):
        load_part(f)


def test_json_that_is_not_an_object_is_an_error(tmp_path):
    f = write(tmp_path / "list.json", "[[0, 0], [1, 0], [0, 1]]")
    with pytest.raises(SqueezeRollError, match=r"must be a JSON object with 'units' and 'vertices'"):
        load_part(f)


def test_json_without_vertices_is_an_error(tmp_path):
    f = write_json_part(tmp_path / "novert.json", units="um")
    with pytest.raises(SqueezeRollError, match=r"'vertices' is required"):
        load_part(f)


@pytest.mark.parametrize("verts", [[[0, 0], [1, 0], [0, "a"]], [[0, 0], [1, 0], [0]], [[0, 0], [1, 0], [True, 1]],
                                   "0,0 1,0 0,1"])
def test_vertices_that_are_not_number_pairs_are_an_error(tmp_path, verts):
    f = write_json_part(tmp_path / "bad.json", units="um", vertices=verts)
    with pytest.raises(SqueezeRollError, match=r"'vertices' must be a list of \[x, y\] number pairs"):
        load_part(f)


@pytest.mark.parametrize("literal", ["NaN", "Infinity", "-Infinity"])
def test_non_finite_vertex_in_json_is_an_error(tmp_path, literal):
    # Python's json reads these literals; the part must still be refused (they are not JSON).
    f = write(tmp_path / "nan.json", '{"units": "um", "vertices": [[0, 0], [1, %s], [0, 1]]}' % literal)
    with pytest.raises(SqueezeRollError, match=rf"nan\.json: {literal} is not a JSON number"):
        load_part(f)


def test_duplicates_only_in_file_is_an_error(tmp_path):
    f = write_json_part(tmp_path / "dup.json", units="um", vertices=[[2, 2], [2, 2], [2, 2], [2, 2]])
    with pytest.raises(SqueezeRollError, match=r"dup\.json: 'vertices' needs at least 3 distinct points; given 1\."):
        load_part(f)


def test_collinear_file_is_an_error(tmp_path):
    f = write_json_part(tmp_path / "line.json", units="um", vertices=[[0, 0], [1, 1], [2, 2]])
    with pytest.raises(SqueezeRollError, match=r"line\.json: 'vertices' are all collinear"):
        load_part(f)


@pytest.mark.parametrize("value", [-1, 0, "abc"])
def test_bad_thickness_is_an_error(tmp_path, value):
    f = write_json_part(tmp_path / "t.json", units="um", vertices=RECT, thickness=value)
    with pytest.raises(SqueezeRollError, match=r"'thickness' must be a positive number; given"):
        load_part(f)


def test_bad_density_is_an_error():
    with pytest.raises(SqueezeRollError, match=r"'density' must be a positive number; given -5"):
        make_part(RECT, units="um", density=-5)


def test_csv_without_units_is_an_error(tmp_path):
    f = write(tmp_path / "rect.csv", "0,0\n3,0\n3,1\n0,1\n")
    with pytest.raises(SqueezeRollError, match=r"rect\.csv: 'units' is required"):
        load_part(f)


def test_csv_bad_row_is_an_error_naming_the_line(tmp_path):
    f = write(tmp_path / "bad.csv", "0,0\n3,0\nfoo,1\n0,1\n")
    with pytest.raises(SqueezeRollError, match=r"^.*bad\.csv: line 3 must be 'x,y' numbers; given 'foo,1'\.$"):
        load_part(f, units="um")


def test_csv_row_with_three_columns_is_an_error(tmp_path):
    f = write(tmp_path / "cols.csv", "0,0\n3,0,7\n3,1\n")
    with pytest.raises(SqueezeRollError, match=r"cols\.csv: line 2 must have 2 columns \(x,y\); given 3\."):
        load_part(f, units="um")


def test_csv_first_row_with_one_number_is_an_error(tmp_path):
    # "1" is not a header such as "x,y": it is a bad data row, and dropping it silently changes the part.
    f = write(tmp_path / "one.csv", "1\n0,0\n3,0\n3,1\n")
    with pytest.raises(SqueezeRollError, match=r"line 1"):
        load_part(f, units="um")


def test_unknown_extension_is_an_error(tmp_path):
    f = write(tmp_path / "part.txt", "0 0\n")
    with pytest.raises(SqueezeRollError, match=r"part\.txt: unknown part format '\.txt'; use one of \.csv, \.dxf, \.gds, \.gds\.gz, .*, \.stl, \.svg"):
        load_part(f)


def test_errors_are_value_errors():
    # One project error type, a ValueError subclass.
    assert issubclass(SqueezeRollError, ValueError)


# ------------------------------------------------------------------ the part is its outline, not its hull
#: An L-bracket 120 x 80 um with 20 um arms: the 120 x 20 bar A = [0,120] x [0,20] and the 20 x 60
#: arm B = [0,20] x [20,80] on it.
L_BRACKET = [[0, 0], [120, 0], [120, 20], [20, 20], [20, 80], [0, 80]]
#: Round-off of sums of products of coordinates of size 100 (um^4 and um^2).
TOL_MOMENT = 1e-9


def test_l_bracket_area_centroid_and_polar_moment_are_its_own():
    dut = make_part(L_BRACKET, units="um")
    # Areas: A 2400 + B 1200 = 3600 um^2; the hull adds the triangle (20,20), (120,20), (20,80) of
    # 100 x 60 / 2 = 3000: 6600 um^2.
    assert dut.area == pytest.approx(3600, rel=TOL_MOMENT)
    assert dut.hull_area == pytest.approx(6600, rel=TOL_MOMENT)
    # Centroid: (2400 (60, 10) + 1200 (10, 50)) / 3600 = (130/3, 70/3) um.
    np.testing.assert_allclose(dut.moments.centroid, [130 / 3, 70 / 3], rtol=TOL_MOMENT)
    # Polar moment about the centroid: each rectangle's A (w^2 + h^2) / 12 plus A |d|^2 to the
    # centroid: A: 2400 x 14800 / 12 = 2960000, d = (50/3, -40/3), 2400 x 4100/9; B: 1200 x 4000 / 12
    # = 400000, d = (-100/3, 80/3), 1200 x 16400/9; in all 6640000 um^4.
    m = dut.moments
    polar_c = m.Sxx + m.Syy - m.area * float(np.dot(m.centroid, m.centroid))
    assert polar_c == pytest.approx(6_640_000, rel=TOL_MOMENT)


def test_a_hole_is_taken_out_of_the_mass_and_noted():
    # A 10 x 10 square with a 6 x 6 hole (given clockwise or not: the nesting decides): 100 - 36 = 64.
    outer, hole = [[0, 0], [10, 0], [10, 10], [0, 10]], [[2, 2], [8, 2], [8, 8], [2, 8]]
    for h in (hole, hole[::-1]):
        dut = make_part(outer + h, units="um", rings=[4, 4])
        assert dut.area == pytest.approx(64) and dut.hull_area == pytest.approx(100)
        np.testing.assert_allclose(dut.moments.centroid, [5, 5])
        assert any("1 hole(s)" in n for n in dut.notes)
    # An off-centre hole moves the centroid away from it: (100 (5,5) - 4 (8,8)) / 96.
    dut = make_part(outer + [[7, 7], [9, 7], [9, 9], [7, 9]], units="um", rings=[4, 4])
    np.testing.assert_allclose(dut.moments.centroid, (100 * 5 - 4 * 8) / 96 * np.ones(2))


def test_rings_round_trip_through_a_part_file_and_enter_the_fingerprint(tmp_path):
    outer, hole = [[0, 0], [10, 0], [10, 10], [0, 10]], [[2, 2], [8, 2], [8, 8], [2, 8]]
    part = make_part(outer + hole, units="um", rings=[4, 4], thickness=1.0)
    (tmp_path / "p.json").write_text(json.dumps(part.to_dict()))
    back = load_part(tmp_path / "p.json")
    assert back.ring_sizes == (4, 4) and back.area == pytest.approx(64) and back.sha256 == part.sha256
    assert make_part(outer, units="um").sha256 == make_part(outer, units="um", rings=[4]).sha256


def test_bow_tie_is_an_error_naming_the_crossing_edges():
    with pytest.raises(SqueezeRollError, match=r"bow: the outline crosses itself: the edges from vertex 0 to 1 and "
                                               r"from vertex 2 to 3 cross near \(50, 50\) um"):
        make_part([[0, 0], [100, 100], [100, 0], [0, 100]], units="um", where="bow")


def test_rings_that_cross_each_other_are_an_error():
    a, b = [[0, 0], [10, 0], [10, 2], [0, 2]], [[4, -3], [6, -3], [6, 5], [4, 5]]  # a plus sign
    with pytest.raises(SqueezeRollError, match=r"rings 0 and 1 of the outline cross \(the edges from vertex 0 to 1 "
                                               r"and from vertex 5 to 6 cross near \(6, 0\) um\); outlines that "
                                               r"overlap would count the overlap twice"):
        make_part(a + b, units="um", rings=[4, 4])


@pytest.mark.parametrize("rings", [[4, 4], [2, 5], ["4", "3"], [4.5, 2.5], 7])
def test_bad_rings_are_an_error(rings):
    with pytest.raises(SqueezeRollError, match=r"'rings' must be the number of vertices in each ring"):
        make_part([[0, 0], [1, 0], [1, 1], [0, 1], [5, 5], [6, 5], [6, 6]], units="um", rings=rings)


@pytest.mark.parametrize("vertices, units, noted", [
    ([[0, 0], [1e12, 0], [0, 1e12]], "um", True),   # 10^6 m across
    ([[0, 0], [0.05, 0], [0, 0.05]], "um", True),   # 50 nm
    ([[0, 0], [100, 0], [0, 100]], "mm", False),    # 10 cm: the largest made for
    ([[0, 0], [0.1, 0], [0, 0.1]], "um", False),    # 0.1 um: the smallest
])
def test_sizes_outside_a_micro_part_get_a_note(vertices, units, noted):
    notes = make_part(vertices, units=units).notes
    assert any("are its units" in n for n in notes) == noted


def test_a_folder_given_as_a_part_says_so(tmp_path):
    with pytest.raises(SqueezeRollError, match=r"is a folder; give a part file \(\.csv, "):
        load_part(tmp_path)


def test_info_and_the_report_data_show_both_areas(tmp_path, capsys):
    from squeezeroll.models.mechanics import Mechanics
    from squeezeroll.models.summary import part_summary
    from squeezeroll.tools.cli import main
    path = tmp_path / "bracket.json"
    path.write_text(json.dumps({"units": "um", "vertices": L_BRACKET}))
    assert main(["info", str(path)]) == 0
    assert "area 3600 um^2 (the hull's: 6600 um^2), centre of mass (43.3333, 23.3333) um" in capsys.readouterr().out
    part = load_part(path)
    data = part_summary(part, Mechanics(part.hull))
    assert (data["area"], data["hull_area"]) == pytest.approx((3600, 6600))
    assert data["centre_of_mass"] == pytest.approx([130 / 3, 70 / 3])


@settings(max_examples=30, deadline=None)
@given(n=st.integers(3, 12), index=st.integers(0, 10_000), s=st.floats(0.1, 0.8), hole_clockwise=st.booleans())
def test_a_scaled_copy_as_a_hole_obeys_the_scaling_laws(n, index, s, hole_clockwise):
    # A random convex polygon P (area A, centroid c, polar moment J about c) with the hole s (P - o) + o,
    # o its vertex mean (inside P): the hole has area s^2 A, centroid o + s (c - o), polar moment s^4 J
    # about its centroid; the part is P minus the hole (parallel-axis theorem for the moments).
    from squeezeroll.models.mass import polygon_moments
    from squeezeroll.models.random_part import random_polygon
    P = 100 * random_polygon(n, seed=5, index=index)
    o = P.mean(axis=0)
    hole = s * (P - o) + o
    mP = polygon_moments(P)
    A, c = mP.area, mP.centroid
    J = mP.Sxx + mP.Syy - A * float(c @ c)
    dut = make_part(np.vstack([P, hole[::-1] if hole_clockwise else hole]), units="um", rings=[n, n]).moments
    a_h, c_h = s * s * A, o + s * (c - o)
    area = A - a_h
    centroid = (A * c - a_h * c_h) / area
    polar = (J + A * float((c - centroid) @ (c - centroid))) - (s ** 4 * J + a_h * float((c_h - centroid) @ (c_h - centroid)))
    assert dut.area == pytest.approx(area, rel=1e-9)
    np.testing.assert_allclose(dut.centroid, centroid, rtol=1e-9, atol=1e-9 * 100)
    assert dut.Sxx + dut.Syy - dut.area * float(dut.centroid @ dut.centroid) == pytest.approx(polar, rel=1e-8)
