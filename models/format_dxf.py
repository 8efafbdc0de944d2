"""DXF part files (ezdxf): the model space's closed LWPOLYLINE / POLYLINE outlines, and the
outlines that its LINE / ARC (and open polyline) entities close, each on its layer, numbered
in that order; a sheet with several is read one outline at a time (models/selection.py).  Arcs
and bulges are sampled with a chord error of at most ``ARC_SAGITTA_REL`` x the drawing's size.
Units from the header's ``$INSUNITS``; when the file has none (or 0, unitless), ``--units``
must say.
"""
import math
from pathlib import Path

import numpy as np

from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.formats import drawing_entries, drawing_part, resolve_units
from squeezeroll.models.selection import WHOLE_FILE

#: Largest chord error when sampling arcs, relative to the drawing's bounding-box diagonal.
ARC_SAGITTA_REL = 1e-3
#: Endpoints of outline pieces closer than this (relative to the drawing's size) are joined.
JOIN_REL = 1e-6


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


def load_dxf(path, units, select=WHOLE_FILE):
    """Part from a DXF drawing: the outline the Selector (models/selection.py) names."""
    return drawing_part(_read_dxf(path, units), select, "DXF")


def list_dxf(path, units):
    """Every closed outline of a DXF drawing (models.selection.PartEntry)."""
    return drawing_entries(_read_dxf(path, units))


def _read_dxf(path, units):
    """(where, part units, [(layer, (k, 2) points in part units)], notes) of a DXF drawing."""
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
    part_units = resolve_units(where, file_units, units, f"$INSUNITS = {code}, {DXF_UNIT_NAMES[code]}")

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
            loops.append((e.dxf.layer, pts))
        elif len(pts) >= 2:
            opens.append((e.dxf.layer, pts))
    loops += _chain(where, opens, JOIN_REL * size)
    notes = [f"DXF: read {len(pieces)} outline entit{'y' if len(pieces) == 1 else 'ies'} "
             f"({', '.join(sorted({k for k, _ in pieces}))}) as {len(loops)} closed outline(s); arcs sampled "
             f"with chord error <= {sagitta * factor:.3g} {part_units}"]
    if factor != 1.0:
        notes.append(f"DXF: coordinates in {DXF_UNIT_NAMES[code]} converted to {part_units} (x {factor:g})")
    if skipped:
        notes.append("DXF: ignored " + ", ".join(f"{k} x{n}" for k, n in sorted(skipped.items())))
    return where, part_units, [(layer, pts * factor) for layer, pts in loops], notes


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
    """Join open pieces (layer, (k, 2) points) end to end into closed loops (layer, points), each
    on the layer of its first piece; error at an open end."""
    loops = []
    remaining = list(opens)
    while remaining:
        layer, chain = remaining.pop(0)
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
        loops.append((layer, np.array(chain)))
    return loops


#: Absolute CSS length units an SVG document may give its size in: unit -> (part unit, factor).
#: px and unitless sizes are not physical (their DPI has varied between programs).
