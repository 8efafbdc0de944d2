"""Part files from CAD: DXF, SVG and STL loaders (besides part.py's JSON and CSV).

Each loader is ``(path, units or None) -> Part`` like the ones in part.py's LOADERS table,
and reads only what fixes the outline: the hull is all that matters to the gripper.

- **DXF** (ezdxf): the model space's closed LWPOLYLINE / POLYLINE outlines, or the outline
  that its LINE / ARC (and open polyline) entities close; arcs and bulges are sampled with a
  chord error of at most ``ARC_SAGITTA_REL`` x the drawing's size.  Units from the header's
  ``$INSUNITS``; when the file has none (or 0, unitless), ``--units`` must say, never a guess.
- **SVG** (stdlib XML): ``<polygon>``, ``<polyline>``, ``<rect>`` and ``<path>`` elements with
  straight segments only (M/L/H/V/Z, absolute and relative), through every ``transform``.
  Units from the root's ``width``/``height`` in an absolute CSS unit together with its
  ``viewBox``, or from ``--units`` (user units are then taken in that unit).  SVG's y axis
  points down; it is flipped so that the part frame is right-handed and the part appears as
  drawn.
- **STL** (ASCII and binary): an extruded part.  The extrusion axis is the direction every
  facet normal is parallel or perpendicular to (the one of least extent if several are, as
  for a box); the vertices are projected onto the plane normal to it, seen from its positive
  side (u, v, axis right-handed), and the extent along it is the part's thickness.  STL has
  no units: ``--units`` only.

Errors are SqueezeRollError with one line that names the file.
"""
import math
import re
import struct
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.units import canonical_unit

#: Largest chord error when sampling arcs, relative to the drawing's bounding-box diagonal.
ARC_SAGITTA_REL = 1e-3
#: Endpoints of outline pieces closer than this (relative to the drawing's size) are joined.
JOIN_REL = 1e-6
#: Facet normals within this angle (rad) of parallel / perpendicular to the axis count as such
#: (more for facets whose rounded coordinates make their normal uncertain, up to MAX_NORMAL_TOL_RAD;
#: thinner slivers are not judged).
NORMAL_TOL_RAD = 1e-4
MAX_NORMAL_TOL_RAD = 0.02
#: Relative rounding of STL coordinates (float32 in binary files, ~6 digits in many ASCII ones).
COORD_REL_NOISE = 1e-6


def _make(where, points, units, **kw):
    from squeezeroll.models.part import make_part  # late: part.py's table points here
    return make_part(points, units=units, where=where, **kw)


def _units(where, file_units, given, what):
    """The part's units from the file (``file_units``, canonical or None) and ``--units``."""
    if given is not None:
        given_c = canonical_unit(given, where="--units")
        if file_units is not None and file_units != given_c:
            raise SqueezeRollError(f"{where}: the file says units {file_units!r} ({what}) but --units says "
                                   f"{given!r}.")
        return given_c
    if file_units is None:
        raise SqueezeRollError(f"{where}: the file does not say its units ({what}); give --units (nm, um, mm, "
                               "cm, m, mil, in); squeezeroll never guesses units.")
    return file_units


# =============================================================================== DXF
#: $INSUNITS codes squeezeroll reads: code -> (unit, factor to that unit).  Codes whose unit we
#: do not use are converted exactly to one we do (feet to inches, ...).
DXF_UNITS = {1: ("in", 1.0), 2: ("in", 12.0), 4: ("mm", 1.0), 5: ("cm", 1.0), 6: ("m", 1.0), 7: ("m", 1e3),
             8: ("mil", 1e-3), 9: ("mil", 1.0), 10: ("in", 36.0), 11: ("nm", 0.1), 12: ("nm", 1.0),
             13: ("um", 1.0), 14: ("cm", 10.0)}
DXF_UNIT_NAMES = {0: "unitless", 1: "inches", 2: "feet", 3: "miles", 4: "millimetres", 5: "centimetres",
                  6: "metres", 7: "kilometres", 8: "microinches", 9: "mils", 10: "yards", 11: "angstroms",
                  12: "nanometres", 13: "micrometres", 14: "decimetres", 15: "decametres", 16: "hectometres",
                  17: "gigametres", 18: "astronomical units", 19: "light years", 20: "parsecs"}
DXF_OUTLINE_TYPES = ("LWPOLYLINE", "POLYLINE", "LINE", "ARC")


def load_dxf(path, units):
    """Part from a DXF drawing (see the module docstring)."""
    import ezdxf

    where = str(path)
    if not Path(path).is_file():
        raise FileNotFoundError(where)
    try:
        doc = ezdxf.readfile(where)
    except Exception as exc:  # ezdxf raises OSError, DXFStructureError, StopIteration, ... on bad input
        detail = str(exc).strip().splitlines()[0] if str(exc).strip() else exc.__class__.__name__
        raise SqueezeRollError(f"{where}: not a readable DXF file ({detail}).") from None
    code = doc.header.get("$INSUNITS", 0)
    try:
        code = int(code)
    except (TypeError, ValueError):
        raise SqueezeRollError(f"{where}: $INSUNITS must be an integer unit code; given {code!r}.") from None
    if code != 0 and code not in DXF_UNITS:
        raise SqueezeRollError(f"{where}: $INSUNITS = {code} ({DXF_UNIT_NAMES.get(code, 'unknown code')}) is not a "
                               "length unit squeezeroll reads; save the drawing in nm, um, mm, cm, m, mil or in.")
    file_units, factor = DXF_UNITS.get(code, (None, 1.0))
    part_units = _units(where, file_units, units, f"$INSUNITS = {code}, {DXF_UNIT_NAMES[code]}")

    pieces, skipped = [], {}
    for e in doc.modelspace():
        kind = e.dxftype()
        if kind == "POLYLINE" and not (e.is_2d_polyline or e.is_3d_polyline):
            kind = "POLYLINE (mesh)"
        if kind not in DXF_OUTLINE_TYPES:
            skipped[kind] = skipped.get(kind, 0) + 1
            continue
        pieces.append((kind, e))
    if not pieces:
        found = ", ".join(f"{k} x{n}" for k, n in sorted(skipped.items())) or "nothing"
        raise SqueezeRollError(f"{where}: no outline in the model space (wanted a closed LWPOLYLINE/POLYLINE or "
                               f"LINE/ARC entities; found {found}).")
    corners = np.concatenate([_dxf_corners(e) for _, e in pieces])
    size = float(np.linalg.norm(np.ptp(corners[:, :2], axis=0)))
    if not np.isfinite(corners).all():
        raise SqueezeRollError(f"{where}: the outline has non-finite coordinates.")
    if size <= 0:
        raise SqueezeRollError(f"{where}: the outline has no extent (every point is the same).")
    if np.ptp(corners[:, 2]) > JOIN_REL * size:
        raise SqueezeRollError(f"{where}: the outline is not flat (z from {corners[:, 2].min():g} to "
                               f"{corners[:, 2].max():g}); draw the part in the XY plane.")
    sagitta = ARC_SAGITTA_REL * size
    loops, opens = [], []
    for kind, e in pieces:
        pts, closed = _dxf_sample(e, sagitta)
        if closed or (len(pts) > 2 and np.linalg.norm(pts[0] - pts[-1]) <= JOIN_REL * size):
            loops.append(pts)
        elif len(pts) >= 2:
            opens.append((kind, pts))
    loops += _chain(where, opens, JOIN_REL * size)
    points = np.concatenate(loops) * factor
    notes = [f"DXF: read {len(pieces)} outline entit{'y' if len(pieces) == 1 else 'ies'} "
             f"({', '.join(sorted({k for k, _ in pieces}))}) as {len(loops)} closed outline(s); arcs sampled "
             f"with chord error <= {sagitta * factor:.3g} {part_units}"]
    if factor != 1.0:
        notes.append(f"DXF: coordinates in {DXF_UNIT_NAMES[code]} converted to {part_units} (x {factor:g})")
    if skipped:
        notes.append("DXF: ignored " + ", ".join(f"{k} x{n}" for k, n in sorted(skipped.items())))
    part = _make(where, points, part_units, name=Path(path).stem)
    part.notes[:0] = notes
    return part


def _arc_points(center, radius, a0, a1, sagitta):
    """(k, 2) points on the circle arc from angle a0 to a1 (rad, any sign of a1 - a0), ends
    included, with chord error at most ``sagitta``; every point exactly on the arc."""
    step = 2.0 * math.acos(max(1.0 - sagitta / radius, -1.0)) if radius > sagitta else math.pi / 2
    k = max(1, math.ceil(abs(a1 - a0) / step))
    a = a0 + (a1 - a0) * np.arange(k + 1) / k
    return np.column_stack([center[0] + radius * np.cos(a), center[1] + radius * np.sin(a)])


def _dxf_vertices(e):
    """(OCS points (k, 3), bulges (k,), closed, ocs) of a polyline entity."""
    if e.dxftype() == "LWPOLYLINE":
        pts = np.array([[x, y] for x, y, _ in e.get_points("xyb")], dtype=float).reshape(-1, 2)
        bulge = np.array([b for _, _, b in e.get_points("xyb")], dtype=float)
        pts = np.column_stack([pts, np.full(len(pts), float(e.dxf.elevation))])
        return pts, bulge, bool(e.closed), e.ocs()
    verts = list(e.vertices)
    pts = np.array([list(v.dxf.location) for v in verts], dtype=float).reshape(-1, 3)
    bulge = np.array([float(v.dxf.get("bulge", 0.0)) for v in verts])
    if e.is_3d_polyline:
        return pts, np.zeros(len(pts)), bool(e.is_closed), None
    return pts, bulge, bool(e.is_closed), e.ocs()


def _dxf_corners(e):
    """(k, 3) WCS points that bound an entity (for the drawing's size and flatness)."""
    kind = e.dxftype()
    if kind == "LINE":
        return np.array([list(e.dxf.start), list(e.dxf.end)], dtype=float)
    if kind == "ARC":
        return np.array([list(v) for v in e.vertices([0, 90, 180, 270])], dtype=float)
    pts, _, _, ocs = _dxf_vertices(e)
    if ocs is not None and len(pts):
        pts = np.array([list(v) for v in ocs.points_to_wcs(pts.tolist())], dtype=float)
    return pts.reshape(-1, 3)


def _dxf_sample(e, sagitta):
    """((k, 2) WCS points along an entity, closed?)."""
    from ezdxf.math import bulge_to_arc
    kind = e.dxftype()
    if kind == "LINE":
        return np.array([list(e.dxf.start)[:2], list(e.dxf.end)[:2]], dtype=float), False
    if kind == "ARC":
        a0 = math.radians(e.dxf.start_angle)
        span = math.radians((e.dxf.end_angle - e.dxf.start_angle) % 360.0) or 2 * math.pi
        ocs_pts = _arc_points(list(e.dxf.center)[:2], float(e.dxf.radius), a0, a0 + span, sagitta)
        z = float(list(e.dxf.center)[2])
        wcs = e.ocs().points_to_wcs([(x, y, z) for x, y in ocs_pts])
        return np.array([[v.x, v.y] for v in wcs]), False
    pts, bulge, closed, ocs = _dxf_vertices(e)
    out = []
    k = len(pts)
    for i in range(k if closed else k - 1):
        p, q = pts[i], pts[(i + 1) % k]
        out.append(p[:2])
        if abs(bulge[i]) > 1e-12 and np.linalg.norm(q[:2] - p[:2]) > 0:
            c, a0, a1, r = bulge_to_arc(tuple(p[:2]), tuple(q[:2]), float(bulge[i]))
            if bulge[i] > 0:   # counter-clockwise from p to q
                a1 = a1 if a1 > a0 else a1 + 2 * math.pi
            else:              # clockwise: bulge_to_arc returns the arc from q to p
                a0, a1 = a1, a0
                a1 = a1 if a1 < a0 else a1 - 2 * math.pi
            out.extend(_arc_points((c.x, c.y), r, a0, a1, sagitta)[1:-1])
    if not closed and k:
        out.append(pts[-1][:2])
    z = pts[0][2] if k else 0.0
    pts2 = np.array(out, dtype=float).reshape(-1, 2)
    if ocs is not None and len(pts2):
        pts2 = np.array([[v.x, v.y] for v in ocs.points_to_wcs([(x, y, z) for x, y in pts2])])
    return pts2, closed


def _chain(where, opens, tol):
    """Join open pieces (kind, (k, 2) points) end to end into closed loops; error at an open end."""
    loops = []
    remaining = list(opens)
    while remaining:
        kind, chain = remaining.pop(0)
        chain = [p for p in chain]
        while np.linalg.norm(chain[0] - chain[-1]) > tol:
            for i, (_, pts) in enumerate(remaining):
                if np.linalg.norm(pts[0] - chain[-1]) <= tol:
                    chain += list(pts[1:])
                elif np.linalg.norm(pts[-1] - chain[-1]) <= tol:
                    chain += list(pts[::-1][1:])
                else:
                    continue
                remaining.pop(i)
                break
            else:
                x, y = chain[-1]
                raise SqueezeRollError(f"{where}: the LINE/ARC outline is not closed: an open end at "
                                       f"({x:.6g}, {y:.6g}).")
        loops.append(np.array(chain))
    return loops


# =============================================================================== SVG
#: Absolute CSS length units an SVG document may give its size in: unit -> (part unit, factor).
#: px and unitless sizes are not physical (their DPI has varied between programs).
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
    part_units = _units(where, file_units, units, "width and height in mm, cm, in, pt or pc with a viewBox")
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


def load_svg(path, units):
    """Part from an SVG drawing (see the module docstring)."""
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
            points.append(np.column_stack([p, np.ones(len(p))]) @ M.T)
            counts[tag] = counts.get(tag, 0) + 1
        for child in el:
            visit(child, M)

    visit(root, M_root)
    if not points:
        raise SqueezeRollError(f"{where}: no outline found (wanted a <polygon>, <polyline>, <rect> or <path> with "
                               "straight segments).")
    pts = np.concatenate(points)[:, :2]
    part = _make(where, pts, part_units, name=Path(path).stem)
    part.notes[:0] = [f"SVG: read {', '.join(f'{n} <{k}>' for k, n in sorted(counts.items()))}", unit_note,
                      "SVG: y axis flipped (SVG's points down) so the part appears as drawn"]
    return part


# =============================================================================== STL
def _read_stl_triangles(where, data):
    """(T, 3, 3) float array of triangle corners from ASCII or binary STL bytes."""
    if len(data) >= 84:
        (count,) = struct.unpack_from("<I", data, 80)
        if len(data) == 84 + 50 * count:
            if count == 0:
                raise SqueezeRollError(f"{where}: the binary STL has no facets.")
            rec = np.frombuffer(data, dtype=np.dtype([("n", "<f4", 3), ("v", "<f4", (3, 3)), ("a", "<u2")]),
                                count=count, offset=84)
            return rec["v"].astype(float)
    head = data[:512].lstrip().lower()
    if not head.startswith(b"solid"):
        if len(data) >= 84:
            (count,) = struct.unpack_from("<I", data, 80)
            raise SqueezeRollError(f"{where}: neither ASCII STL nor a complete binary STL (the header says {count} "
                                   f"facets = {84 + 50 * count} bytes; the file has {len(data)}).")
        raise SqueezeRollError(f"{where}: not an STL file ({len(data)} bytes, no 'solid' header).")
    try:
        text = data.decode("ascii")
    except UnicodeDecodeError:
        raise SqueezeRollError(f"{where}: starts with 'solid' but is not ASCII STL, nor a complete binary STL.") \
            from None
    verts = []
    for lineno, line in enumerate(text.splitlines(), start=1):
        words = line.split()
        if words and words[0].lower() == "vertex":
            try:
                if len(words) != 4:
                    raise ValueError
                verts.append([float(w) for w in words[1:]])
            except ValueError:
                raise SqueezeRollError(f"{where}: line {lineno} must be 'vertex x y z'; given {line.strip()!r}.") \
                    from None
    if not verts:
        raise SqueezeRollError(f"{where}: the ASCII STL has no facets.")
    if len(verts) % 3:
        raise SqueezeRollError(f"{where}: the ASCII STL has {len(verts)} vertex lines, not three per facet.")
    return np.array(verts).reshape(-1, 3, 3)


def extrusion_axis(where, tri):
    """Unit extrusion axis of triangles tri ((T, 3, 3)): every facet normal is parallel or
    perpendicular to it; among such axes the one of least extent.

    The axis is a cap's normal, so it is the first facet normal n0, or, when n0 is a side's,
    the first normal n1 not parallel to n0 (a cap) or their cross product (both sides): three
    candidates, each checked against every facet.  A facet's tolerance grows with the noise
    its coordinates' rounding puts on its normal; slivers too thin to have a reliable normal
    are not judged."""
    e1, e2 = tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]
    n = np.cross(e1, e2)
    area2 = np.linalg.norm(n, axis=1)
    longest = np.max(np.linalg.norm(np.stack([e1, e2, tri[:, 2] - tri[:, 1]], axis=1), axis=2), axis=1)
    altitude = np.divide(area2, longest, out=np.zeros_like(area2), where=longest > 0)
    scale = float(np.abs(tri).max()) or 1.0
    noise = np.divide(COORD_REL_NOISE * scale, altitude, out=np.full_like(area2, np.inf), where=altitude > 0)
    tol = np.maximum(NORMAL_TOL_RAD, noise)
    ok = tol <= MAX_NORMAL_TOL_RAD
    if not ok.any():
        raise SqueezeRollError(f"{where}: every facet of the STL is degenerate (zero area or too thin).")
    n, tol = n[ok] / area2[ok, None], tol[ok]
    pts = tri.reshape(-1, 3)
    cands = [n[0]]
    off = np.abs(n @ n[0]) < np.cos(tol + tol[0])
    if off.any():
        n1 = n[int(np.argmax(off))]
        c = np.cross(n[0], n1)
        cands += [n1, c / np.linalg.norm(c)]
    axes = []
    for a in cands:
        d = np.abs(n @ a)
        if np.all((d >= np.cos(tol)) | (d <= np.sin(tol))):
            a = a * (1.0 if a[np.argmax(np.abs(a))] > 0 else -1.0)  # point along its largest positive component
            axes.append((float(np.ptp(pts @ a)), a))
    if not axes:
        raise SqueezeRollError(f"{where}: not an extruded part: no direction is parallel or perpendicular to every "
                               "facet normal.")
    return min(axes, key=lambda t: t[0])[1]


def load_stl(path, units):
    """Part from an STL mesh of an extruded part (see the module docstring)."""
    where = str(path)
    data = Path(path).read_bytes()
    tri = _read_stl_triangles(where, data)
    if not np.isfinite(tri).all():
        raise SqueezeRollError(f"{where}: the STL has non-finite vertex coordinates.")
    if units is None:
        raise SqueezeRollError(f"{where}: STL files carry no units; give --units (nm, um, mm, cm, m, mil, in).")
    part_units = canonical_unit(units, where="--units")
    axis = extrusion_axis(where, tri)
    e = np.eye(3)[int(np.argmin(np.abs(axis)))]
    u = e - (e @ axis) * axis
    u /= np.linalg.norm(u)
    v = np.cross(axis, u)
    pts = tri.reshape(-1, 3)
    if np.allclose(np.abs(axis), [0, 0, 1]):
        u, v = np.array([1.0, 0, 0]), np.array([0, 1.0, 0])  # extruded along z: keep x and y as they are
    elif np.allclose(np.abs(axis), [1, 0, 0]):
        u, v = np.array([0, 1.0, 0]), np.array([0, 0, 1.0])
    elif np.allclose(np.abs(axis), [0, 1, 0]):
        u, v = np.array([0, 0, 1.0]), np.array([1.0, 0, 0])
    p2 = np.column_stack([pts @ u, pts @ v])
    thickness = float(np.ptp(pts @ axis))
    if thickness <= 0:
        raise SqueezeRollError(f"{where}: the STL is flat (no extent along its extrusion axis); an extruded part "
                               "has two faces.")
    part = _make(where, np.unique(p2, axis=0), part_units, name=Path(path).stem, thickness=thickness)
    part.notes[:0] = [f"STL: {len(tri)} facets; extrusion axis ({axis[0]:.6g}, {axis[1]:.6g}, {axis[2]:.6g}), "
                      f"thickness {thickness:.6g} {part_units}; outline projected onto the plane normal to it, "
                      f"seen from its positive side"]
    return part


#: Loader of each extension handled here, to merge into part.py's LOADERS table.
FORMAT_LOADERS = {".dxf": load_dxf, ".svg": load_svg, ".stl": load_stl}
#: Every extension a part file may have (part.py's and these).
PART_EXTENSIONS = (".json", ".csv") + tuple(FORMAT_LOADERS)


def load_any_part(path, *, units=None):
    """``part.load_part`` for every format, whether or not part.py's LOADERS table has these
    loaders yet (same messages)."""
    from squeezeroll.models import part as part_module
    suffix = Path(path).suffix.lower()
    where = str(path)
    if suffix in part_module.LOADERS:
        return part_module.load_part(path, units=units)
    if suffix not in FORMAT_LOADERS:
        raise SqueezeRollError(f"{where}: unknown part format {suffix!r}; use one of "
                               f"{', '.join(sorted(set(PART_EXTENSIONS) | set(part_module.LOADERS)))}.")
    try:
        return FORMAT_LOADERS[suffix](where, units)
    except FileNotFoundError:
        raise SqueezeRollError(f"{where}: no such file.") from None
    except (IsADirectoryError, PermissionError, UnicodeDecodeError, OSError) as exc:
        raise SqueezeRollError(f"{where}: cannot read the file ({exc.__class__.__name__}).") from None
