"""SVG part files (stdlib XML): ``<polygon>``, ``<polyline>``, ``<rect>`` and ``<path>``
elements with straight segments only (M/L/H/V/Z, absolute and relative), through every
``transform``.  Units from the root's ``width``/``height`` in an absolute CSS unit together
with its ``viewBox``, or from ``--units`` (user units are then taken in that unit).  SVG's
y axis points down; it is flipped so that the part frame is right-handed and the part
appears as drawn.
"""
import math
import re
import xml.etree.ElementTree as ET

import numpy as np

from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.formats import drawing_entries, drawing_part, resolve_units
from squeezeroll.models.selection import WHOLE_FILE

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
                                       "CSS px, whose size programs disagree on; add a viewBox or give --units.")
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
        note = f"SVG: user units taken as {part_units} (--units)"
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


def _svg_path(where, d):
    """Points of a path's straight segments (M/L/H/V/Z, absolute and relative)."""
    tokens = re.findall(rf"[a-zA-Z]|{_NUMBER}", d or "")
    if not tokens:
        raise SqueezeRollError(f"{where}: <path> has no 'd' data.")
    pts, cmd, i = [], None, 0
    cur = np.zeros(2)
    start = None
    while i < len(tokens):
        t = tokens[i]
        if t.isalpha():
            if t not in "MmLlHhVvZz":
                raise SqueezeRollError(f"{where}: <path> uses the curve command {t!r}; only straight segments "
                                       "(M, L, H, V, Z) are read: convert curves to lines first.")
            cmd = t
            i += 1
            if cmd in "Zz":
                if start is not None:
                    cur = start.copy()
                cmd = None
            continue
        if cmd is None:
            raise SqueezeRollError(f"{where}: <path> data must start with M; given {d[:30]!r}.")
        need = 1 if cmd in "HhVv" else 2
        try:
            vals = [float(v) for v in tokens[i:i + need]]
        except ValueError:
            vals = []
        if len(vals) < need:
            raise SqueezeRollError(f"{where}: <path> command {cmd!r} needs {need} number(s) at token {i}.")
        i += need
        rel = cmd.islower()
        if cmd in "Hh":
            cur = np.array([vals[0] + (cur[0] if rel else 0.0), cur[1]])
        elif cmd in "Vv":
            cur = np.array([cur[0], vals[0] + (cur[1] if rel else 0.0)])
        else:
            cur = np.array(vals) + (cur if rel else 0.0)
        if cmd in "Mm":
            start = cur.copy()
            cmd = "l" if rel else "L"  # later pairs after a moveto are linetos
        pts.append(cur.copy())
    return np.array(pts)


def load_svg(path, units, select=WHOLE_FILE):
    """Part from an SVG drawing: the outline the Selector (models/selection.py) names."""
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
    points, counts = [], {}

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
            p = _svg_points(where, el.get("points"), tag)
        elif tag == "path":
            p = _svg_path(where, el.get("d"))
        elif tag == "rect":
            if el.get("rx") or el.get("ry"):
                raise SqueezeRollError(f"{where}: <rect> has rounded corners (rx/ry); only straight outlines are "
                                       "read.")
            try:
                x, y = float(el.get("x", 0)), float(el.get("y", 0))
                w, h = float(el.get("width")), float(el.get("height"))
            except (TypeError, ValueError):
                raise SqueezeRollError(f"{where}: <rect> needs numeric x, y, width and height (user units).") \
                    from None
            p = np.array([[x, y], [x + w, y], [x + w, y + h], [x, y + h]])
        elif tag in ("circle", "ellipse"):
            raise SqueezeRollError(f"{where}: <{tag}> is a curve; only straight outlines (polygon, polyline, rect, "
                                   "path with M/L/H/V/Z) are read.")
        else:
            p = None
        if p is not None and len(p):
            points.append((np.column_stack([p, np.ones(len(p))]) @ M.T)[:, :2])
            counts[tag] = counts.get(tag, 0) + 1
        for child in el:
            visit(child, M)

    visit(root, M_root)
    if not points:
        raise SqueezeRollError(f"{where}: no outline found (wanted a <polygon>, <polyline>, <rect> or <path> with "
                               "straight segments).")
    notes = [f"SVG: read {', '.join(f'{n} <{k}>' for k, n in sorted(counts.items()))}", unit_note,
             "SVG: y axis flipped (SVG's points down) so the part appears as drawn"]
    return where, part_units, [(None, p) for p in points], notes


