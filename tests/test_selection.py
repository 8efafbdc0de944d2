"""models/formats/selection.py and the selectors of multi-part files: a DXF sheet or an SVG drawing with
several outlines is read one outline at a time (--outline N, --layer NAME) or as the hull of all
(--merge), never silently merged; 'info --list' names every part with its selector."""
import json

import ezdxf
import numpy as np
import pytest

from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.hull import convex_hull
from squeezeroll.models.formats.part_files import list_parts, load_part
from squeezeroll.models.formats.selection import Selector
from squeezeroll.tools.cli import main

import shapes

TOL = 1e-9
TRAPEZOID, RECT = np.array(shapes.TRAPEZOID, dtype=float), np.array(shapes.RECT, dtype=float)


@pytest.fixture
def sheet(tmp_path):
    """A DXF sheet in um: outline 0 (trapezoid, layer PARTS), 1 (rectangle at x = 20, layer PARTS),
    2 (rectangle at y = 20, layer SPARE)."""
    doc = ezdxf.new("R2010", units=13)
    msp = doc.modelspace()
    msp.add_lwpolyline(TRAPEZOID.tolist(), close=True, dxfattribs={"layer": "PARTS"})
    msp.add_lwpolyline((RECT + [20, 0]).tolist(), close=True, dxfattribs={"layer": "PARTS"})
    msp.add_lwpolyline((RECT + [0, 20]).tolist(), close=True, dxfattribs={"layer": "SPARE"})
    path = tmp_path / "sheet.dxf"
    doc.saveas(path)
    return str(path)


def _same_hull(part, points):
    hull = convex_hull(points).vertices  # the hull the loader would make
    return part.hull.shape == hull.shape and np.allclose(part.hull, hull, atol=TOL)


def test_a_sheet_with_several_outlines_is_not_merged_silently(sheet):
    with pytest.raises(SqueezeRollError, match=r"sheet\.dxf: the drawing has 3 closed outlines .*--outline N.*--merge"):
        load_part(sheet)


def test_each_outline_is_read_by_its_number_and_layer(sheet):
    assert _same_hull(load_part(sheet, select=Selector(outline=0)), TRAPEZOID)
    assert _same_hull(load_part(sheet, select=Selector(outline=1)), RECT + [20, 0])
    assert _same_hull(load_part(sheet, select=Selector(layer="SPARE")), RECT + [0, 20])  # the only one there
    assert _same_hull(load_part(sheet, select=Selector(layer="PARTS", outline=1)), RECT + [20, 0])
    merged = load_part(sheet, select=Selector(layer="PARTS", merge=True))
    assert _same_hull(merged, np.concatenate([TRAPEZOID, RECT + [20, 0]]))


@pytest.mark.parametrize("select, words", [
    (Selector(outline=7), r"there is no outline 7; the outlines are numbered 0 to 2"),
    (Selector(layer="PARTS", outline=2), r"there is no outline 2 on layer 'PARTS'"),
    (Selector(layer="NONE"), r"no closed outline on layer 'NONE'; the layers with outlines are 'PARTS', 'SPARE'"),
    (Selector(layer="PARTS"), r"the drawing has 2 closed outlines"),
    (Selector(cell="TOP"), r"--cell names a cell of a layout"),
])
def test_selector_errors_name_the_file_and_what_there_is(sheet, select, words):
    with pytest.raises(SqueezeRollError, match=words):
        load_part(sheet, select=select)


def test_outline_and_merge_exclude_each_other():
    with pytest.raises(SqueezeRollError, match="outline and merge exclude each other"):
        Selector(outline=0, merge=True)


def test_list_names_every_outline_with_its_selector_size_and_place(sheet):
    entries = list_parts(sheet)
    assert [e.selector for e in entries] == [Selector(outline=i) for i in range(3)]
    assert [e.where for e in entries] == ["outline 0, layer 'PARTS'", "outline 1, layer 'PARTS'",
                                          "outline 2, layer 'SPARE'"]
    assert entries[1].centre == pytest.approx((21.5, 0.5)) and entries[1].vertices == 4
    assert entries[0].size == pytest.approx(np.hypot(5, 2.5)) and entries[0].units == "um"


def test_single_part_formats_take_no_selector(tmp_path):
    path = tmp_path / "p.json"
    path.write_text(json.dumps({"units": "um", "vertices": TRAPEZOID.tolist()}))
    with pytest.raises(SqueezeRollError, match=r"p\.json: a JSON part file holds one part; --outline 1"):
        load_part(path, select=Selector(outline=1))
    [entry] = list_parts(path)
    assert entry.selector == Selector() and entry.vertices == 4


def test_svg_outlines_are_selected_like_dxf_ones(tmp_path):
    path = tmp_path / "two.svg"
    path.write_text('<svg xmlns="http://www.w3.org/2000/svg" width="30mm" height="10mm" viewBox="0 0 30 10">'
                    '<polygon points="0,0 3,0 3,1 0,1"/><rect x="10" y="0" width="2" height="2"/></svg>')
    with pytest.raises(SqueezeRollError, match="the drawing has 2 closed outlines"):
        load_part(path)
    square = load_part(path, select=Selector(outline=1))
    assert np.ptp(square.hull, axis=0) == pytest.approx([2.0, 2.0])  # mm, y flipped
    assert len(list_parts(path)) == 2
    with pytest.raises(SqueezeRollError, match=r"no closed outline on layer 'A'.*none \(the format has no layers\)"):
        load_part(path, select=Selector(layer="A"))


def test_cli_info_list_and_plan_of_one_outline(sheet, capsys):
    assert main(["info", sheet, "--list", "--json"]) == 0
    listed = json.loads(capsys.readouterr().out)["parts"]
    assert [p["selector"] for p in listed] == ["--outline 0", "--outline 1", "--outline 2"]
    assert main(["plan", sheet, "--outline", "0", "--json"]) == 0
    plan = json.loads(capsys.readouterr().out)
    assert plan["length"] == 2  # the trapezoid (docs/conventions.md): the grasp squeeze and one roll
    assert main(["plan", sheet]) == 2
    err = capsys.readouterr().err
    assert "3 closed outlines" in err and len(err.strip().splitlines()) == 1
    with pytest.raises(SystemExit) as exc:  # argparse refuses it before the command runs
        main(["plan", sheet, "--outline", "-1"])
    assert exc.value.code == 2 and "--outline must be an integer from 0 to 1000000" in capsys.readouterr().err


def test_the_same_part_from_json_dxf_svg_and_gds_has_the_same_hull_x_rev_and_plan(tmp_path):
    # The trapezoid of docs/conventions.md (um) in four formats: X_rev = 26.642223 and the same plan.
    import gdstk

    from squeezeroll.models.mechanics import Mechanics
    from squeezeroll.planner.plan import make_plan

    (tmp_path / "t.json").write_text(json.dumps({"units": "um", "vertices": TRAPEZOID.tolist()}))
    doc = ezdxf.new("R2010", units=13)
    doc.modelspace().add_lwpolyline(TRAPEZOID.tolist(), close=True)
    doc.saveas(tmp_path / "t.dxf")
    flipped = " ".join(f"{x},{2.5 - y}" for x, y in TRAPEZOID)  # SVG's y points down; the loader flips it
    (tmp_path / "t.svg").write_text('<svg xmlns="http://www.w3.org/2000/svg" width="0.005mm" height="0.0025mm" '
                                    f'viewBox="0 0 5 2.5"><polygon points="{flipped}"/></svg>')
    lib = gdstk.Library(unit=1e-6, precision=1e-9)
    lib.new_cell("T").add(gdstk.Polygon(TRAPEZOID.tolist(), layer=1))
    lib.write_gds(str(tmp_path / "t.gds"))
    parts = {ext: load_part(tmp_path / f"t.{ext}") for ext in ("json", "dxf", "svg", "gds")}
    ref = parts["json"]
    for ext, part in parts.items():
        hull = part.hull * (1e3 if part.units == "mm" else 1.0)  # the SVG's size is in mm
        assert np.allclose(hull - hull[0], ref.hull - ref.hull[0], atol=1e-9), ext
        mech = Mechanics(hull)
        assert mech.X_rev == pytest.approx(26.642223, abs=1e-6), ext
        assert make_plan(part.with_vertices(hull - hull[0]) if part.units != "um" else part).paper_notation() == \
            make_plan(ref).paper_notation(), ext


def test_model_writes_the_part_as_a_gds_cell_with_the_jaws_at_a_state(tmp_path, capsys):
    from squeezeroll.models.formats.gds import list_gds
    path = tmp_path / "t.json"
    path.write_text(json.dumps({"name": "t", "units": "um", "vertices": TRAPEZOID.tolist()}))
    assert main(["model", str(path), "-o", str(tmp_path / "m"), "--gds", "--jaws-at", "1"]) == 0
    entries = list_gds(str(tmp_path / "m" / "t.gds"), None)
    assert [e.selector.layer for e in entries] == ["1/0", "2/0", "3/0", "4/0"]  # hull, jaws, turned part
    assert _same_hull(load_part(tmp_path / "m" / "t.gds", select=Selector(layer="1/0")), TRAPEZOID)
    assert main(["model", str(path), "-o", str(tmp_path / "m"), "--jaws-at", "1"]) == 2
    assert "give it with --gds" in capsys.readouterr().err
    assert main(["model", str(path), "-o", str(tmp_path / "m"), "--gds", "--jaws-at", "9"]) == 2


@pytest.mark.slow  # four whole reports
def test_batch_of_a_drawing_reports_each_outline_in_its_row(sheet, tmp_path):
    from squeezeroll.reports.batch import run_batch
    from squeezeroll.trajectories.pipeline import PipelineConfig

    res = run_batch(sheet, tmp_path / "out", PipelineConfig(mu_available=2.0), progress=False)
    assert [r["file"] for r in res.rows] == [f"sheet.dxf --outline {i}" for i in range(3)]
    assert all(r["status"] == "ok" for r in res.rows)
    assert res.rows[0]["states"] == 4 and res.rows[0]["plan_length"] == 2  # the trapezoid
    html = (tmp_path / "out" / "index.html").read_text()
    for r in res.rows:
        assert f"href='{r['report']}'" in html and (tmp_path / "out" / r["report"]).is_file()
    again = run_batch(sheet, tmp_path / "out", PipelineConfig(mu_available=2.0), progress=False)
    assert again.reused == 3 and again.computed == 0


def test_layout_errors_through_the_cli_are_one_line_naming_file_cell_and_layer(tmp_path, capsys):
    import gdstk

    lib = gdstk.Library(unit=1e-6, precision=1e-9)
    cell = lib.new_cell("TOP")
    cell.add(gdstk.Polygon(TRAPEZOID.tolist(), layer=1), gdstk.Polygon((RECT + [20, 0]).tolist(), layer=1))
    path = tmp_path / "chip.gds"
    lib.write_gds(str(path))
    for argv, words in ((["--cell", "NOPE"], "no cell 'NOPE'"), (["--layer", "5/0"], "no polygon on that layer"),
                        ([], "holds 2 polygons")):
        assert main(["info", str(path), *argv]) == 2
        err = capsys.readouterr().err
        assert words in err and "chip.gds" in err and len(err.strip().splitlines()) == 1, err
    assert main(["info", str(path), "--merge", "--json"]) == 0
    # The hull of both polygons: (0, 0), (23, 0), (23, 1), (0.5, 2.5); the other corners lie inside.
    assert json.loads(capsys.readouterr().out)["hull"] == [[0.0, 0.0], [23.0, 0.0], [23.0, 1.0], [0.5, 2.5]]


def test_every_command_that_reads_a_part_takes_the_selectors():
    from squeezeroll.tools.cli import build_parser

    sub = next(a for a in build_parser()._actions if a.dest == "command")
    readers = {name: {a.dest for a in p._actions} for name, p in sub.choices.items()
               if any(a.dest == "part" for a in p._actions)}
    assert set(readers) == {"info", "plan", "friction", "model", "certify", "report", "design"}
    for name, dests in readers.items():
        assert {"units", "cell", "layer", "outline", "merge"} <= dests, name


@pytest.fixture
def chip(tmp_path):
    """A layout with the trapezoid on layer 1/0 and the 3 x 1 rectangle on layer 2/0."""
    import gdstk

    lib = gdstk.Library(unit=1e-6, precision=1e-9)
    lib.new_cell("TOP").add(gdstk.Polygon(TRAPEZOID.tolist(), layer=1),
                            gdstk.Polygon((RECT + [20, 0]).tolist(), layer=2))
    path = tmp_path / "chip.gds"
    lib.write_gds(str(path))
    return path


def test_every_part_command_reads_the_part_its_selectors_name(chip, tmp_path, capsys):
    plan = tmp_path / "plan.json"
    commands = (["info", str(chip)], ["plan", str(chip), "-o", str(plan)], ["friction", str(chip)],
                ["model", str(chip), "-o", str(tmp_path / "m")], ["report", str(chip), "-q", "-o", str(tmp_path / "r")])
    for argv in commands:  # a layer the layout lacks: the selector reaches the reader
        assert main([*argv, "--layer", "5/0"]) == 2, argv
        err = capsys.readouterr().err
        assert "no polygon on that layer" in err and len(err.strip().splitlines()) == 1, err
    assert main(["plan", str(chip), "--layer", "1/0", "-o", str(plan)]) == 0
    assert "4 states" in capsys.readouterr().out  # the trapezoid (docs/conventions.md)
    # The plan is for the trapezoid on 1/0, not for the rectangle on 2/0.
    assert main(["certify", str(plan), "--part", str(chip), "--layer", "1/0"]) == 0
    assert main(["certify", str(plan), "--part", str(chip), "--layer", "2/0"]) == 1
    capsys.readouterr()
    assert main(["certify", str(plan), "--layer", "1/0"]) == 2
    assert "--layer 1/0 select a part of a part file; given no part file" in capsys.readouterr().err
    assert main(["report", "--batch", str(chip), "--layer", "1/0", "-o", str(tmp_path / "b")]) == 2
    assert "select one part" in capsys.readouterr().err


def test_merged_outlines_count_once_each_and_nested_ones_are_holes(sheet, tmp_path):
    # Two separate outlines: their areas add (trapezoid 9.5 by the shoelace formula + rectangle 3), their hull is the hull
    # of both.  A square with a square inside it: the inner one is a hole (100 - 36).
    merged = load_part(sheet, select=Selector(layer="PARTS", merge=True))
    assert merged.area == pytest.approx(9.5 + 3.0) and len(merged.rings) == 2
    doc = ezdxf.new("R2010", units=13)
    doc.modelspace().add_lwpolyline([(0, 0), (10, 0), (10, 10), (0, 10)], close=True)
    doc.modelspace().add_lwpolyline([(2, 2), (8, 2), (8, 8), (2, 8)], close=True)
    doc.saveas(tmp_path / "washer.dxf")
    washer = load_part(str(tmp_path / "washer.dxf"), select=Selector(merge=True))
    assert washer.area == pytest.approx(64) and washer.hull_area == pytest.approx(100)
    assert any("1 hole(s)" in n for n in washer.notes)
