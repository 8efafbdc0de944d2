"""Curved outlines (models/formats/curves.py through format_dxf.py and format_svg.py): circles, fillets,
arcs and Béziers flattened under one chord-error rule, checked against the true curves.

Independent truths: a flattened vertex lies on the true circle to the Bézier form's error
(< 4.2e-6 r for pieces of <= 45 degrees), consecutive vertices keep the chord error, and the
width of a rounded rectangle in direction phi is the closed form (W - 2r)|cos| + (H - 2r)|sin|
+ 2r, which the flattened hull must meet from below within the chord error.
"""
import math

import numpy as np
import pytest

from squeezeroll.models.formats.curves import CHORD_ERROR_REL
from squeezeroll.models.formats.dxf import load_dxf
from squeezeroll.models.formats.svg import load_svg
from squeezeroll.models.mechanics import Mechanics

#: Distance of a <= 45 degree cubic Bézier arc from its circle, per unit radius.
BEZIER_ARC_REL = 4.3e-6
W, H, R = 3.0, 1.0, 0.25  # the rounded rectangle: width, height, fillet radius (mm)


def dxf(tmp_path, name, build):
    import ezdxf
    doc = ezdxf.new("R2010", units=4)
    build(doc.modelspace())
    path = tmp_path / name
    doc.saveas(path)
    return str(path)


def svg(tmp_path, name, body, size='width="4mm" height="2mm" viewBox="0 0 4 2"'):
    path = tmp_path / name
    path.write_text(f'<svg xmlns="http://www.w3.org/2000/svg" {size}>{body}</svg>')
    return str(path)


def rounded_rect_width(phi):
    """Width of the W x H rectangle with fillets of radius R, between parallel jaws at angle phi."""
    return (W - 2 * R) * abs(math.cos(phi)) + (H - 2 * R) * abs(math.sin(phi)) + 2 * R


def assert_rounded_rect(part, chord):
    """The flattened rounded rectangle's width is the closed form, from below, within the chord error
    (each jaw's side may be cut by up to the chord error and the Bézier form's)."""
    mech = Mechanics(part.hull)
    slack = 2 * (chord + BEZIER_ARC_REL * R) + 1e-12
    for phi in np.linspace(0.0, math.pi, 181):
        # jaw_distance(theta) is the part's height after turning it by theta: the width along -theta + pi/2.
        got = float(mech.jaw_distance(phi))
        want = rounded_rect_width(phi + math.pi / 2)
        assert want - slack <= got <= want + 1e-12, (phi, got, want)


def test_a_dxf_circle_is_flattened_on_the_circle_within_the_chord_error(tmp_path):
    part = load_dxf(dxf(tmp_path, "disc.dxf", lambda m: m.add_circle((1.0, 2.0), 1.0)), None)
    chord = CHORD_ERROR_REL * 2 * math.sqrt(2)  # the size is the control points' bounding-box diagonal
    r = np.hypot(part.hull[:, 0] - 1.0, part.hull[:, 1] - 2.0)
    assert np.all(np.abs(r - 1.0) <= BEZIER_ARC_REL)
    gaps = np.linalg.norm(np.roll(part.hull, -1, axis=0) - part.hull, axis=1)
    sagitta = 1.0 - np.sqrt(1.0 - (gaps / 2) ** 2)
    assert sagitta.max() <= chord * (1 + 1e-6) and sagitta.max() > chord / 4  # near the rule, not far finer
    assert any("curves flattened with chord error" in n for n in part.notes)


def test_dxf_fillets_by_bulges_give_the_rounded_rectangle(tmp_path):
    b = math.tan(math.pi / 8)  # a quarter-circle bulge
    pts = [(R, 0, 0), (W - R, 0, b), (W, R, 0), (W, H - R, b), (W - R, H, 0), (R, H, b), (0, H - R, 0), (0, R, b)]
    part = load_dxf(dxf(tmp_path, "rounded.dxf", lambda m: m.add_lwpolyline(pts, format="xyb", close=True)), None)
    assert_rounded_rect(part, CHORD_ERROR_REL * math.hypot(W, H))


def test_svg_rounded_rect_arcs_and_a_rotated_copy_agree_with_the_closed_form(tmp_path):
    chord = CHORD_ERROR_REL * math.hypot(W, H)
    rect = load_svg(svg(tmp_path, "rect.svg", f'<rect x="0" y="0" width="{W}" height="{H}" rx="{R}" ry="{R}"/>'), None)
    assert rect.units == "mm"
    assert_rounded_rect(rect, chord)
    arcs = (f'<path d="M {R} 0 H {W - R} A {R} {R} 0 0 1 {W} {R} V {H - R} A {R} {R} 0 0 1 {W - R} {H} '
            f'H {R} a {R} {R} 0 0 1 {-R} {-R} V {R} A {R} {R} 0 0 1 {R} 0 Z"/>')
    assert_rounded_rect(load_svg(svg(tmp_path, "arcs.svg", arcs), None), chord)
    # Rotated by 90 degrees in the drawing: the same part turned, so its width function is shifted.
    turned = load_svg(svg(tmp_path, "turned.svg", f'<g transform="rotate(90)"><rect width="{W}" height="{H}" '
                                                  f'rx="{R}"/></g>'), None)
    mech, ref = Mechanics(turned.hull), Mechanics(rect.hull)
    for phi in np.linspace(0.0, math.pi, 37):
        assert float(mech.jaw_distance(phi)) == pytest.approx(float(ref.jaw_distance(phi + math.pi / 2)),
                                                                abs=2 * chord + 1e-9)


def test_svg_beziers_are_flattened_onto_the_curve(tmp_path):
    # A closed cubic (and a quadratic) Bézier outline: every vertex lies on the exact curve.
    p0, p1, p2, p3 = np.array([0.0, 0.0]), np.array([1.0, 2.0]), np.array([3.0, 2.0]), np.array([4.0, 0.0])
    body = '<path d="M 0 0 C 1 2 3 2 4 0 Q 2 -1 0 0 Z"/>'
    part = load_svg(svg(tmp_path, "bez.svg", body, size='width="4mm" height="2mm" viewBox="0 0 4 2"'), None)
    t = np.linspace(0.0, 1.0, 20001)[:, None]
    cubic = (1 - t) ** 3 * p0 + 3 * (1 - t) ** 2 * t * p1 + 3 * (1 - t) * t ** 2 * p2 + t ** 3 * p3
    quad = (1 - t) ** 2 * p3 + 2 * (1 - t) * t * np.array([2.0, -1.0]) + t ** 2 * p0
    curve = np.vstack([cubic, quad]) * [1.0, -1.0]  # SVG's y axis points down; the part's up
    for v in part.hull:
        assert np.min(np.linalg.norm(curve - v, axis=1)) < 1e-3 * CHORD_ERROR_REL


def test_a_dxf_spline_outline_is_read(tmp_path):
    import ezdxf
    fit = [(0, 0), (2, -0.5), (4, 0), (4.5, 1.5), (2, 2.5), (-0.5, 1.5), (0, 0)]
    part = load_dxf(dxf(tmp_path, "spline.dxf", lambda m: m.add_spline(fit)), None)
    ref = ezdxf.new().modelspace().add_spline(fit)
    exact = np.array([(v.x, v.y) for v in ref.construction_tool().approximate(4000)])
    chord = CHORD_ERROR_REL * 6.0
    for v in part.hull:  # on ezdxf's own spline, to the chord error of its Bézier form
        assert np.min(np.linalg.norm(exact - v, axis=1)) < chord
