"""models/part.py and models/formats/part_files.py: parts, part files (JSON, CSV), validation and one-line errors."""
import json
from pathlib import Path

import numpy as np
import pytest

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
    with pytest.raises(SqueezeRollError, match=r"folder\.json: cannot read the file \(IsADirectoryError\)"):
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
