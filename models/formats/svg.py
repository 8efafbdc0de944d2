"""SVG part files: ``<polygon>``, ``<polyline>``, ``<rect>`` (rounded or not), ``<circle>``,
``<ellipse>`` and ``<path>`` elements (every command: lines, arcs, quadratic and cubic Béziers,
absolute and relative, parsed by svgelements), through every ``transform``.  Curves are
flattened under the chord-error rule of models/formats/curves.py (the Béziers mapped through the
transforms first: an affine map moves a Bézier's control points exactly).  Units from the
root's ``width``/``height`` in an absolute CSS unit together with its ``viewBox``, or from
``--units`` (user units are then taken in that unit): never from an assumed CSS px size, which
is why the root is read here and not by svgelements.  SVG's y axis points down; it is flipped
so that the part frame is right-handed and the part appears as drawn.
"""
import math
import re
import xml.etree.ElementTree as ET

import numpy as np

from squeezeroll.models.formats.curves import CHORD_ERROR_REL, drawing_size, flatten
from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.formats.common import drawing_entries, drawing_part, resolve_units
from squeezeroll.models.formats.selection import WHOLE_FILE
from squeezeroll.models.units import GIVE_UNITS

SVG_UNITS = {"mm": ("mm", 1.0), "cm": ("cm", 1.0), "in": ("in", 1.0), "pt": ("in", 1.0 / 72.0),
             "pc": ("in", 1.0 / 6.0), "q": ("mm", 0.25)}
_SVG_NS = "{http://www.w3.org/2000/svg}"
_NUMBER = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"


def _svg_length(where, text, attr):
    """(value, unit or None) of an SVG length attribute such as ``30mm``."""
    m = re.fullmatch(rf"\s*({_NUMBER})\s*([a-zA-Z%]*)\s*", text or "")
    if not m:
        raise SqueezeRollError(f"{where}: the <svg> {attr} must be a length such as '30mm'; given {text!r}.")
    return float(m.group(1)), m.group(2).lower() or None


def _svg_units(where, root, units):
    """(part units, (3, 3) matrix from user units to part units with y flipped, note)."""
    w, h, vb = root.get("width"), root.get("height"), root.get("viewBox")
    file_units, scale, note = None, 1.0, None
    if w is not None and h is not None:
        (wv, wu), (hv, hu) = _svg_length(where, w, "width"), _svg_length(where, h, "height")
        if wu != hu:
            raise SqueezeRollError(f"{where}: the <svg> width and height must have the same unit; given {w!r} "
                                   f"and {h!r}.")
        if wu == "%":
            wu = None
        if wu is not None and wu not in SVG_UNITS and wu != "px":
            raise SqueezeRollError(f"{where}: the <svg> width unit {wu!r} is not an absolute length (use mm, cm, in, "
                                   "pt, pc or Q).")
        if wu in SVG_UNITS:
            if vb is None:
                raise SqueezeRollError(f"{where}: the <svg> has width {w!r} but no viewBox, so its user units are "
                                       f"CSS px, whose size programs disagree on; add a viewBox or {GIVE_UNITS}.")
            try:
                vx, vy, vw, vh = (float(t) for t in re.split(r"[\s,]+", vb.strip()))
            except ValueError:
                raise SqueezeRollError(f"{where}: the <svg> viewBox must be four numbers; given {vb!r}.") from None
            if vw <= 0 or vh <= 0 or wv <= 0 or hv <= 0:
                raise SqueezeRollError(f"{where}: the <svg> viewBox and size must be positive; given viewBox {vb!r}, "
                                       f"width {w!r}, height {h!r}.")
            sx, sy = wv / vw, hv / vh
            if abs(sx - sy) > 1e-9 * max(sx, sy):
                raise SqueezeRollError(f"{where}: the viewBox {vb!r} and the size {w!r} x {h!r} scale x and y "
                                       f"differently ({sx:g} and {sy:g} {wu} per user unit).")
            file_units, f = SVG_UNITS[wu]
            scale = sx * f
            note = f"SVG: {scale:g} {file_units} per user unit (width {w}, viewBox {vb})"
    part_units = resolve_units(where, file_units, units, "width and height in mm, cm, in, pt or pc with a viewBox")
    if file_units is None:
        note = f"SVG: user units taken as {part_units} (the units given)"
    return part_units, np.diag([scale, -scale, 1.0]), note


def _svg_transform(where, text):
    """(3, 3) matrix of an SVG transform list."""
    M = np.eye(3)
    if not text:
        return M
    pos = 0
    for m in re.finditer(r"\s*,?\s*(matrix|translate|scale|rotate|skewX|skewY)\s*\(([^)]*)\)\s*", text):
        if m.start() != pos:
            break
        pos = m.end()
        name = m.group(1)
        args = [float(a) for a in re.findall(_NUMBER, m.group(2))]
        want = {"matrix": (6,), "translate": (1, 2), "scale": (1, 2), "rotate": (1, 3), "skewX": (1,),
                "skewY": (1,)}[name]
        if len(args) not in want:
            raise SqueezeRollError(f"{where}: transform {name}() needs {' or '.join(map(str, want))} numbers; "
                                   f"given {m.group(2).strip()!r}.")
        if name == "matrix":
            a, b, c, d, e, f = args
            T = np.array([[a, c, e], [b, d, f], [0, 0, 1]])
        elif name == "translate":
            T = np.array([[1, 0, args[0]], [0, 1, args[1] if len(args) > 1 else 0.0], [0, 0, 1]])
        elif name == "scale":
            T = np.diag([args[0], args[1] if len(args) > 1 else args[0], 1.0])
        elif name == "rotate":
            r = math.radians(args[0])
            T = np.array([[math.cos(r), -math.sin(r), 0], [math.sin(r), math.cos(r), 0], [0, 0, 1]])
            if len(args) == 3:
                cx, cy = args[1], args[2]
                T = np.array([[1, 0, cx], [0, 1, cy], [0, 0, 1]]) @ T @ np.array([[1, 0, -cx], [0, 1, -cy], [0, 0, 1]])
        elif name == "skewX":
            T = np.array([[1, math.tan(math.radians(args[0])), 0], [0, 1, 0], [0, 0, 1]])
        else:
            T = np.array([[1, 0, 0], [math.tan(math.radians(args[0])), 1, 0], [0, 0, 1]])
        M = M @ T
    if text[pos:].strip():
        raise SqueezeRollError(f"{where}: cannot read transform {text!r}.")
    return M


def _svg_points(where, text, tag):
    nums = [float(t) for t in re.findall(_NUMBER, text or "")]
    if len(nums) % 2 or len(nums) < 4:
        raise SqueezeRollError(f"{where}: <{tag}> 'points' must be at least two x,y pairs; given {text!r}.")
    return np.array(nums).reshape(-1, 2)


def _svg_segments(where, tag, el):
    """svgelements segments of a curved or path element (in its user units), or None for others."""
    import svgelements as se

    def num(name, default=None):
        text = el.get(name)
        if text is None:
            if default is None:
                raise SqueezeRollError(f"{where}: <{tag}> needs a numeric {name!r} (user units).")
            return default
        try:
            return float(text)
        except ValueError:
            raise SqueezeRollError(f"{where}: <{tag}> {name!r} must be a number in user units; given {text!r}.") \
                from None
    if tag == "path":
        d = el.get("d")
        if not d or not d.strip():
            raise SqueezeRollError(f"{where}: <path> has no 'd' data.")
        try:
            path = se.Path(d)
            segments = list(path)
        except Exception as exc:  # svgelements raises ValueError, IndexError, ... on malformed data
            raise SqueezeRollError(f"{where}: cannot read <path> d={d[:40]!r} ({exc.__class__.__name__}).") from None
        if not segments or not isinstance(segments[0], se.Move):
            raise SqueezeRollError(f"{where}: <path> data must start with M; given {d[:30]!r}.")
        return segments
    if tag == "rect":
        shape = se.Rect(num("x", 0.0), num("y", 0.0), num("width"), num("height"), rx=el.get("rx"), ry=el.get("ry"))
    elif tag == "circle":
        r = num("r")
        shape = se.Circle(num("cx", 0.0), num("cy", 0.0), r)
    elif tag == "ellipse":
        shape = se.Ellipse(num("cx", 0.0), num("cy", 0.0), num("rx"), num("ry"))
    else:
        return None
    return list(se.Path(shape))


def _bezier_path(segments, M):
    """ezdxf.path.Path of svgelements ``segments`` mapped by the affine (3, 3) ``M``."""
    import svgelements as se
    from ezdxf.path import Path

    def p(pt):
        x, y, _ = M @ np.array([float(pt[0]), float(pt[1]), 1.0])
        return (x, y)
    out = None
    for seg in segments:
        if isinstance(seg, se.Move):
            if out is None:
                out = Path(p(seg.end))
            else:
                out.move_to(p(seg.end))
        elif isinstance(seg, se.Close):
            out.close_sub_path()
        elif isinstance(seg, se.Line):
            out.line_to(p(seg.end))
        elif isinstance(seg, se.QuadraticBezier):
            out.curve3_to(p(seg.end), p(seg.control))
        elif isinstance(seg, se.CubicBezier):
            out.curve4_to(p(seg.end), p(seg.control1), p(seg.control2))
        elif isinstance(seg, se.Arc):
            for c in seg.as_cubic_curves():  # pieces of at most 30 degrees
                out.curve4_to(p(c.end), p(c.control1), p(c.control2))
    return out


def load_svg(path, units, select=WHOLE_FILE):
    """Part from an SVG drawing: the outline the Selector (models/formats/selection.py) names."""
    return drawing_part(_read_svg(path, units), select, "SVG")


def list_svg(path, units):
    """Every outline (element) of an SVG drawing (models.selection.PartEntry)."""
    return drawing_entries(_read_svg(path, units))


def _read_svg(path, units):
    """(where, part units, [(None, (k, 2) points in part units)], notes): one outline per element."""
    where = str(path)
    try:
        root = ET.parse(where).getroot()
    except ET.ParseError as exc:
        raise SqueezeRollError(f"{where}: not a readable SVG file (XML error: {exc}).") from None
    if root.tag not in ("svg", _SVG_NS + "svg"):
        raise SqueezeRollError(f"{where}: the root element must be <svg>; given <{root.tag.split('}')[-1]}>.")
    part_units, M_root, unit_note = _svg_units(where, root, units)
    paths = []

    def visit(el, M):
        tag = el.tag.split("}")[-1]
        if tag in ("defs", "clipPath", "mask", "symbol", "marker", "pattern", "metadata", "title", "desc"):
            return
        if tag == "svg" and el is not root:
            raise SqueezeRollError(f"{where}: nested <svg> elements (their own viewport) are not read; flatten the "
                                   "drawing.")
        if tag == "use":
            raise SqueezeRollError(f"{where}: <use> elements (clones) are not read; unlink the clones first.")
        M = M @ _svg_transform(where, el.get("transform"))
        if tag in ("polygon", "polyline"):
            from ezdxf.path import from_vertices
            pts = _svg_points(where, el.get("points"), tag)
            paths.append((tag, from_vertices([tuple((M @ np.array([x, y, 1.0]))[:2]) for x, y in pts])))
        else:
            segments = _svg_segments(where, tag, el)
            if segments is not None:
                path = _bezier_path(segments, M)
                if path is not None:
                    paths.append((tag, path))
        for child in el:
            visit(child, M)

    visit(root, M_root)
    if not paths:
        raise SqueezeRollError(f"{where}: no outline found (wanted a <polygon>, <polyline>, <rect>, <circle>, "
                               "<ellipse> or <path>).")
    size = drawing_size([p for _, p in paths])
    if not np.isfinite(size):
        raise SqueezeRollError(f"{where}: the outline has non-finite coordinates.")
    chord = CHORD_ERROR_REL * size
    points = [flatten(p, chord) for _, p in paths]
    counts = {}
    for tag, _ in paths:
        counts[tag] = counts.get(tag, 0) + 1
    curved = any(path.has_curves for _, path in paths)
    notes = [f"SVG: read {', '.join(f'{n} <{k}>' for k, n in sorted(counts.items()))}", unit_note,
             "SVG: y axis flipped (SVG's points down) so the part appears as drawn"]
    if curved:
        notes.append(f"SVG: curves flattened with chord error {chord:.3g} {part_units} (models/formats/curves.py)")
    return where, part_units, [(None, p) for p in points if len(p)], notes


