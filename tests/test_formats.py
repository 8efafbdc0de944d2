"""DXF, SVG and STL part files (models/format_*.py), each from small real files made here.

Truth: the 3 x 1 rectangle of docs/conventions.md drawn in each format has the hull
[[0,0],[3,0],[3,1],[0,1]] (vertex 0 smallest x then y, counter-clockwise) in the file's units.
"""
import json
import math
import re
import struct

import numpy as np
import pytest

from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.formats.dxf import load_dxf
from squeezeroll.models.formats.stl import load_stl
from squeezeroll.models.formats.svg import load_svg
from squeezeroll.models.formats.part_files import FORMATS, load_part

import shapes

RECT = np.array(shapes.RECT, float)
TOL = 1e-9


def hull_is_rect(part, scale=1.0, offset=(0.0, 0.0)):
    return part.hull.shape == (4, 2) and np.allclose(part.hull, RECT * scale + np.asarray(offset), atol=TOL)


# ------------------------------------------------------------------------------ DXF
def dxf_doc(units=4):
    import ezdxf
    doc = ezdxf.new("R2010", units=units if units is not None else 0)
    if units is None:
        del doc.header["$INSUNITS"]
    return doc


def test_dxf_closed_lwpolyline_in_mm(tmp_path):
    doc = dxf_doc(4)
    doc.modelspace().add_lwpolyline(RECT.tolist(), close=True)
    doc.modelspace().add_text("title")  # not geometry: ignored and noted
    path = tmp_path / "rect.dxf"
    doc.saveas(path)
    part = load_dxf(str(path), None)
    assert part.units == "mm" and hull_is_rect(part)
    assert any("ignored TEXT x1" in n for n in part.notes)


def test_dxf_polyline_entity(tmp_path):
    doc = dxf_doc(13)  # 13 = micrometres
    doc.modelspace().add_polyline2d(RECT.tolist(), close=True)
    path = tmp_path / "rect_poly.dxf"
    doc.saveas(path)
    part = load_dxf(str(path), None)
    assert part.units == "um" and hull_is_rect(part)


def test_dxf_lines_and_arc_outline_is_sampled(tmp_path):
    # A 3 x 1 rectangle whose right side is a half disc of radius 0.5 centred at (3, 0.5):
    # the hull's right end is sampled on the arc, every sample at distance 0.5 from the centre.
    doc = dxf_doc(4)
    msp = doc.modelspace()
    msp.add_line((0, 0), (3, 0))
    msp.add_arc((3, 0.5), 0.5, -90, 90)
    msp.add_line((3, 1), (0, 1))
    msp.add_line((0, 0), (0, 1))  # reversed direction: the chain must flip it
    path = tmp_path / "slot.dxf"
    doc.saveas(path)
    part = load_dxf(str(path), None)
    right = part.hull[part.hull[:, 0] > 3 + 1e-9]
    assert len(right) >= 3
    assert np.allclose(np.hypot(right[:, 0] - 3, right[:, 1] - 0.5), 0.5, rtol=0.0, atol=4.3e-6 * 0.5)
    assert part.hull[:, 0].max() == pytest.approx(3.5, abs=1e-3)  # flattened: chord error 1e-3 x size


def test_dxf_bulge_arcs(tmp_path):
    # Bulge +1 on the side (3,0)->(3,1) is a counter-clockwise half circle bulging out to x = 3.5;
    # bulge -1 bulges inwards and leaves the hull the rectangle.
    for bulge, right in ((1.0, 3.5), (-1.0, 3.0)):
        doc = dxf_doc(4)
        doc.modelspace().add_lwpolyline([(0, 0, 0), (3, 0, bulge), (3, 1, 0), (0, 1, 0)], format="xyb", close=True)
        path = tmp_path / f"bulge{bulge:+.0f}.dxf"
        doc.saveas(path)
        part = load_dxf(str(path), None)
        assert part.hull[:, 0].max() == pytest.approx(right, abs=1e-12)
        on_arc = part.hull[part.hull[:, 0] > 3 + 1e-9]
        # On the arc to its Bezier form's error (45-degree pieces: 4.2e-6 x the radius, models/formats/curves.py).
        assert np.allclose(np.hypot(on_arc[:, 0] - 3, on_arc[:, 1] - 0.5), 0.5, rtol=0.0, atol=4.3e-6 * 0.5)


def test_dxf_feet_are_converted_exactly(tmp_path):
    doc = dxf_doc(2)  # feet -> inches, x 12
    doc.modelspace().add_lwpolyline(RECT.tolist(), close=True)
    path = tmp_path / "feet.dxf"
    doc.saveas(path)
    part = load_dxf(str(path), None)
    assert part.units == "in" and hull_is_rect(part, scale=12.0)


def test_dxf_without_units_needs_units(tmp_path):
    for name, units in (("nounits.dxf", None), ("unitless.dxf", 0)):
        doc = dxf_doc(units)
        doc.modelspace().add_lwpolyline(RECT.tolist(), close=True)
        path = tmp_path / name
        doc.saveas(path)
        with pytest.raises(SqueezeRollError, match=rf"{name}: the file does not say its units .*give its units \(the units argument; --units on the command line"):
            load_dxf(str(path), None)
        part = load_dxf(str(path), "um")
        assert part.units == "um" and hull_is_rect(part)


def test_dxf_units_conflict(tmp_path):
    doc = dxf_doc(4)
    doc.modelspace().add_lwpolyline(RECT.tolist(), close=True)
    path = tmp_path / "mm.dxf"
    doc.saveas(path)
    with pytest.raises(SqueezeRollError, match=r"mm.dxf: the file says units 'mm' .* but the units given are 'um'"):
        load_dxf(str(path), "um")


def test_dxf_open_outline_is_an_error(tmp_path):
    doc = dxf_doc(4)
    msp = doc.modelspace()
    msp.add_line((0, 0), (3, 0))
    msp.add_line((3, 0), (3, 1))
    msp.add_line((3, 1), (0, 1))
    path = tmp_path / "open.dxf"
    doc.saveas(path)
    with pytest.raises(SqueezeRollError, match=r"open.dxf: the LINE/ARC outline is not closed: an open end at"):
        load_dxf(str(path), None)


def test_dxf_broken_files(tmp_path):
    garbage = tmp_path / "garbage.dxf"
    garbage.write_text("this is not a drawing\n")
    with pytest.raises(SqueezeRollError, match=r"garbage.dxf: not a readable DXF file"):
        load_dxf(str(garbage), "mm")
    truncated = tmp_path / "truncated.dxf"
    truncated.write_text("0\nSECTION\n2\nHEADER\n")
    with pytest.raises(SqueezeRollError, match=r"truncated.dxf: not a readable DXF file"):
        load_dxf(str(truncated), "mm")
    doc = dxf_doc(4)
    doc.modelspace().add_text("a label")
    empty = tmp_path / "text.dxf"
    doc.saveas(empty)
    with pytest.raises(SqueezeRollError, match=r"text.dxf: no outline in the model space .*found TEXT x1"):
        load_dxf(str(empty), None)


def test_dxf_unsupported_unit_code(tmp_path):
    doc = dxf_doc(3)  # miles
    doc.modelspace().add_lwpolyline(RECT.tolist(), close=True)
    path = tmp_path / "miles.dxf"
    doc.saveas(path)
    with pytest.raises(SqueezeRollError, match=r"miles.dxf: \$INSUNITS = 3 \(miles\) is not a length unit"):
        load_dxf(str(path), None)


# ------------------------------------------------------------------------------ SVG
SVG_HEAD = '<svg xmlns="http://www.w3.org/2000/svg" {size}>'


def svg(tmp_path, name, body, size='width="3mm" height="1mm" viewBox="0 0 3 1"'):
    path = tmp_path / name
    path.write_text(SVG_HEAD.format(size=size) + body + "</svg>")
    return str(path)


def test_svg_polygon_in_mm_is_flipped_to_appear_as_drawn(tmp_path):
    # SVG's y axis points down: the drawn points (0,0) (3,0) (3,1) (0,1) become y = 0, 0, -1, -1.
    part = load_svg(svg(tmp_path, "rect.svg", '<polygon points="0,0 3,0 3,1 0,1"/>'), None)
    assert part.units == "mm" and hull_is_rect(part, offset=(0.0, -1.0))


def test_svg_handedness_kept(tmp_path):
    # A right triangle drawn with its right angle at the top left of the screen must keep it
    # at the top left: hull vertex 0 (smallest x, then y) is the lower left (0, -1).
    # Unflipped it would be [[0,0],[3,0],[0,1]], the mirror image (right angle at the bottom).
    part = load_svg(svg(tmp_path, "tri.svg", '<polygon points="0,0 3,0 0,1"/>'), None)
    assert np.allclose(part.hull, [[0, -1], [3, 0], [0, 0]], atol=TOL)


def test_svg_path_absolute_and_relative(tmp_path):
    body = '<path d="M 0 0 h 3 V 1 l -3 0 z"/>'
    assert hull_is_rect(load_svg(svg(tmp_path, "path.svg", body), None), offset=(0.0, -1.0))
    body = '<path d="m0,0 3,0 0,1 -3,0Z"/>'  # implicit relative linetos after m
    assert hull_is_rect(load_svg(svg(tmp_path, "path2.svg", body), None), offset=(0.0, -1.0))


def test_svg_transform_and_viewbox_scale(tmp_path):
    # viewBox 0 0 30 10 on 3 cm x 1 cm: one user unit is 0.1 cm; the group's translate moves
    # the rectangle by (10, 0) user units = 1 cm.
    body = '<g transform="translate(10 0)"><rect x="0" y="0" width="20" height="10"/></g>'
    part = load_svg(svg(tmp_path, "g.svg", body, size='width="3cm" height="1cm" viewBox="0 0 30 10"'), None)
    assert part.units == "cm"
    assert np.allclose(part.hull, [[1, -1], [3, -1], [3, 0], [1, 0]], atol=TOL)


def test_svg_without_physical_units_needs_units(tmp_path):
    path = svg(tmp_path, "px.svg", '<polyline points="0,0 3,0 3,1 0,1"/>', size='width="300" height="100"')
    with pytest.raises(SqueezeRollError, match=r"px.svg: the file does not say its units .*give its units \(the units argument; --units on the command line"):
        load_svg(path, None)
    part = load_svg(path, "um")
    assert part.units == "um" and hull_is_rect(part, offset=(0.0, -1.0))
    no_viewbox = svg(tmp_path, "novb.svg", '<polygon points="0,0 3,0 3,1"/>', size='width="3mm" height="1mm"')
    with pytest.raises(SqueezeRollError, match=r"novb.svg: .* no viewBox"):
        load_svg(no_viewbox, None)


def test_svg_broken_files(tmp_path):
    bad_xml = tmp_path / "bad.svg"
    bad_xml.write_text("<svg><polygon points='0,0 1,0'")
    with pytest.raises(SqueezeRollError, match=r"bad.svg: not a readable SVG file \(XML error"):
        load_svg(str(bad_xml), "mm")
    with pytest.raises(SqueezeRollError, match=r"nod.svg: <path> has no 'd' data"):
        load_svg(svg(tmp_path, "nod.svg", '<path d=" "/>'), None)
    with pytest.raises(SqueezeRollError, match=r"empty.svg: no outline found"):
        load_svg(svg(tmp_path, "empty.svg", "<text>hi</text>"), None)
    with pytest.raises(SqueezeRollError, match=r"odd.svg: <polygon> 'points' must be"):
        load_svg(svg(tmp_path, "odd.svg", '<polygon points="0,0 3"/>'), None)
    with pytest.raises(SqueezeRollError, match=r"stretch.svg: the viewBox .* scale x and y differently"):
        load_svg(svg(tmp_path, "stretch.svg", '<polygon points="0,0 3,0 3,1"/>',
                     size='width="3mm" height="2mm" viewBox="0 0 3 1"'), None)


# ------------------------------------------------------------------------------ STL
def box_triangles(size, axis=2, origin=(0.0, 0.0, 0.0)):
    """(12, 3, 3) triangles of a box with edge lengths ``size`` (outward normals)."""
    sx, sy, sz = size
    c = np.array([[x, y, z] for x in (0, sx) for y in (0, sy) for z in (0, sz)]) + np.asarray(origin)
    faces = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
    tris = []
    for a, b, cc, d in faces:
        tris += [(c[a], c[b], c[cc]), (c[a], c[cc], c[d])]
    return np.array(tris)


def prism_triangles(polygon, thickness):
    """Triangles of the prism of a convex CCW polygon extruded along +z by ``thickness``."""
    P = np.asarray(polygon, float)
    bot = np.column_stack([P, np.zeros(len(P))])
    top = np.column_stack([P, np.full(len(P), thickness)])
    tris = []
    for i in range(1, len(P) - 1):
        tris += [(bot[0], bot[i + 1], bot[i]), (top[0], top[i], top[i + 1])]
    for i in range(len(P)):
        j = (i + 1) % len(P)
        tris += [(bot[i], bot[j], top[j]), (bot[i], top[j], top[i])]
    return np.array(tris)


def write_ascii_stl(path, tris):
    lines = ["solid part"]
    for t in tris:
        corners = [f"      vertex {float(x)!r} {float(y)!r} {float(z)!r}" for x, y, z in t]
        lines += ["  facet normal 0 0 0", "    outer loop"] + corners + ["    endloop", "  endfacet"]
    path.write_text("\n".join(lines + ["endsolid part"]) + "\n")
    return str(path)


def write_binary_stl(path, tris, header=b"binary stl made by the test suite"):
    out = header.ljust(80, b" ") + struct.pack("<I", len(tris))
    for t in tris:
        out += struct.pack("<3f", 0, 0, 0) + struct.pack("<9f", *np.asarray(t, float).ravel()) + b"\0\0"
    path.write_bytes(out)
    return str(path)


def test_stl_ascii_prism(tmp_path):
    trap = shapes.TRAPEZOID  # the trapezoid of docs/conventions.md
    part = load_stl(write_ascii_stl(tmp_path / "trap.stl", prism_triangles(trap, 0.25)), "um")
    assert part.units == "um" and part.thickness == pytest.approx(0.25)
    assert np.allclose(part.hull, trap, atol=1e-6)


def test_stl_binary_box_least_extent_axis(tmp_path):
    # A 3 x 0.2 x 1 box: every axis is parallel or perpendicular to every facet normal; the
    # extrusion axis is y (least extent 0.2), and the outline is (z, x) = 1 x 3, right-handed.
    tris = box_triangles((3.0, 0.2, 1.0))
    part = load_stl(write_binary_stl(tmp_path / "box.stl", tris, header=b"solid lies: binary after all"), "mm")
    assert part.thickness == pytest.approx(0.2, rel=1e-6)
    assert np.allclose(np.ptp(part.hull, axis=0), [1.0, 3.0], atol=1e-6)


def test_stl_rotated_prism(tmp_path):
    # The 3 x 1 x 0.1 plate turned by 30 degrees about x: the axis is found along the turned z,
    # the outline is still 3 x 1 and the thickness 0.1.
    a = math.radians(30)
    R = np.array([[1, 0, 0], [0, math.cos(a), -math.sin(a)], [0, math.sin(a), math.cos(a)]])
    tris = box_triangles((3.0, 1.0, 0.1)) @ R.T
    part = load_stl(write_ascii_stl(tmp_path / "turned.stl", tris), "um")
    assert part.thickness == pytest.approx(0.1, abs=1e-9)
    edges = np.linalg.norm(np.roll(part.hull, -1, axis=0) - part.hull, axis=1)
    assert sorted(np.round(edges, 9)) == [1.0, 1.0, 3.0, 3.0]


def test_stl_rounded_coordinates_and_slivers(tmp_path):
    # A 1000 um gear-like 60-gon plate written with 6 significant digits: its side facets are
    # slivers whose normals carry the rounding; the axis is still found, and the hull has 60 vertices.
    a = np.linspace(0, 2 * math.pi, 60, endpoint=False)
    poly = np.column_stack([500 + 500 * np.cos(a), 500 + 500 * np.sin(a)])
    tris = prism_triangles(poly, 2.0)
    path = tmp_path / "gear.stl"
    lines = ["solid gear"]
    for t in tris:
        lines += ["facet normal 0 0 0", "outer loop"] + [f"vertex {x:.6g} {y:.6g} {z:.6g}" for x, y, z in t] + \
                 ["endloop", "endfacet"]
    path.write_text("\n".join(lines + ["endsolid gear"]) + "\n")
    part = load_stl(str(path), "um")
    assert part.thickness == pytest.approx(2.0, abs=1e-3) and part.n == 60


def test_stl_plate_with_a_hole_has_the_area_of_its_top_face(tmp_path):
    # A 10 x 10 x 1 plate with a 4 x 4 square hole: the top face's boundary is the outer square
    # (counter-clockwise) and the hole (clockwise): area 100 - 16 = 84, centroid (5, 5); the hull
    # is the outer square.
    outer = np.array([[0, 0], [10, 0], [10, 10], [0, 10]], float)
    inner = np.array([[3, 3], [7, 3], [7, 7], [3, 7]], float)
    def z(p, h):
        return np.column_stack([p, np.full(len(p), h)])
    tris = []
    for i in range(4):
        j = (i + 1) % 4
        for h, up in ((1.0, True), (0.0, False)):  # the annulus, facing +z on top and -z below
            o, q = z(outer, h), z(inner, h)
            quad = [(o[i], o[j], q[j]), (o[i], q[j], q[i])]
            tris += quad if up else [t[::-1] for t in quad]
        for ring, out in ((outer, True), (inner, False)):  # walls: outward, and into the hole
            a, b = z(ring, 0.0), z(ring, 1.0)
            wall = [(a[i], a[j], b[j]), (a[i], b[j], b[i])]
            tris += wall if out else [t[::-1] for t in wall]
    part = load_stl(write_ascii_stl(tmp_path / "holed.stl", tris), "um")
    assert part.area == pytest.approx(84) and part.hull_area == pytest.approx(100)
    assert np.allclose(part.moments.centroid, [5, 5]) and len(part.rings) == 2
    assert any("1 hole(s)" in n for n in part.notes)


def test_stl_needs_units(tmp_path):
    path = write_ascii_stl(tmp_path / "nounits.stl", box_triangles((3, 1, 0.1)))
    with pytest.raises(SqueezeRollError, match=r"nounits.stl: STL files carry no units; give its units \(the units argument; --units"):
        load_stl(path, None)


def test_stl_broken_files(tmp_path):
    good = write_binary_stl(tmp_path / "good.stl", box_triangles((3, 1, 0.1)))
    cut = tmp_path / "cut.stl"
    cut.write_bytes(open(good, "rb").read()[:-7])
    with pytest.raises(SqueezeRollError, match=r"cut.stl: neither ASCII STL nor a complete binary STL \(the header "
                                               r"says 12 facets = 684 bytes; the file has 677\)"):
        load_stl(str(cut), "mm")
    bad = tmp_path / "badvertex.stl"
    bad.write_text("solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0\nendloop\nendfacet\nendsolid\n")
    with pytest.raises(SqueezeRollError, match=r"badvertex.stl: line 4 must be 'vertex x y z'"):
        load_stl(str(bad), "mm")
    empty = tmp_path / "empty.stl"
    empty.write_text("solid x\nendsolid x\n")
    with pytest.raises(SqueezeRollError, match=r"empty.stl: the ASCII STL has no facets"):
        load_stl(str(empty), "mm")
    # A tetrahedron is not extruded: its normals are neither parallel nor perpendicular to an axis.
    tet = np.array([[[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 0, 0], [0, 0, 1], [1, 0, 0]],
                    [[0, 0, 0], [0, 1, 0], [0, 0, 1]], [[1, 0, 0], [0, 0, 1], [0, 1, 0]]], float)
    with pytest.raises(SqueezeRollError, match=r"tet.stl: not an extruded part"):
        load_stl(write_ascii_stl(tmp_path / "tet.stl", tet), "mm")


# ------------------------------------------------------------------------------ dispatch
def test_dispatch_by_extension_and_missing_file(tmp_path):
    assert {".dxf", ".svg", ".stl", ".gds", ".oas"} <= set(FORMATS)
    path = svg(tmp_path, "UPPER.SVG", '<polygon points="0,0 3,0 3,1 0,1"/>')
    assert load_part(path).units == "mm"
    with pytest.raises(SqueezeRollError, match=r"missing.stl: no such file"):
        load_part(str(tmp_path / "missing.stl"), units="mm")
    with pytest.raises(SqueezeRollError, match=r"part.step: unknown part format '.step'; use one of .*\.dxf"):
        load_part(str(tmp_path / "part.step"))


@pytest.mark.parametrize("field, value, message", [
    ("name", 5, "'name' must be a text; given 5"),
    ("name", None, "'name' must be a text; given None"),
    ("thickness", True, "'thickness' must be a positive number; given True"),
    ("density", False, "'density' must be a positive number; given False"),
])
def test_a_json_part_field_of_the_wrong_type_is_named(tmp_path, field, value, message):
    path = tmp_path / "p.json"
    path.write_text(json.dumps({"units": "um", "vertices": [[0, 0], [3, 0], [3, 1], [0, 1]], field: value}))
    with pytest.raises(SqueezeRollError, match=re.escape(f"{path}: {message}.")):
        load_part(path)
