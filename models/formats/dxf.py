"""DXF part files (ezdxf): the model space's closed LWPOLYLINE / POLYLINE / CIRCLE / ELLIPSE /
SPLINE outlines, and the outlines that its LINE / ARC (and open polyline, arc or spline)
entities close, each on its layer, numbered in that order; a sheet with several is read one
outline at a time (models/formats/selection.py).  Every curve (arcs, bulges, ellipses, splines) is
flattened by ezdxf's own path flattening under the chord-error rule of models/formats/curves.py.
Units from the header's ``$INSUNITS``; when the file has none (or 0, unitless), ``--units``
must say.
"""
from pathlib import Path

import numpy as np

from squeezeroll.models.formats.curves import ARC_SEGMENTS, CHORD_ERROR_REL, drawing_size, flatten
from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.formats.common import drawing_entries, drawing_part, resolve_units
from squeezeroll.models.formats.selection import WHOLE_FILE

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
DXF_OUTLINE_TYPES = ("LWPOLYLINE", "POLYLINE", "LINE", "ARC", "CIRCLE", "ELLIPSE", "SPLINE")


def load_dxf(path, units, select=WHOLE_FILE):
    """Part from a DXF drawing: the outline the Selector (models/formats/selection.py) names."""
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
    paths = [(e, _dxf_path(where, e)) for _, e in pieces]
    corners = np.array([(v.x, v.y, v.z) for _, p in paths for v in p.control_vertices()], dtype=float).reshape(-1, 3)
    if not np.isfinite(corners).all():
        raise SqueezeRollError(f"{where}: the outline has non-finite coordinates.")
    size = drawing_size([p for _, p in paths])
    if size <= 0:
        raise SqueezeRollError(f"{where}: the outline has no extent (every point is the same).")
    if np.ptp(corners[:, 2]) > JOIN_REL * size:
        raise SqueezeRollError(f"{where}: the outline is not flat (z from {corners[:, 2].min():g} to "
                               f"{corners[:, 2].max():g}); draw the part in the XY plane.")
    chord = CHORD_ERROR_REL * size
    loops, opens = [], []
    for e, path in paths:
        pts = flatten(path, chord)
        if len(pts) > 2 and np.linalg.norm(pts[0] - pts[-1]) <= JOIN_REL * size:
            loops.append((e.dxf.layer, pts[:-1]))
        elif len(pts) >= 2:
            opens.append((e.dxf.layer, pts))
    loops += _chain(where, opens, JOIN_REL * size)
    notes = [f"DXF: read {len(pieces)} outline entit{'y' if len(pieces) == 1 else 'ies'} "
             f"({', '.join(sorted({k for k, _ in pieces}))}) as {len(loops)} closed outline(s); curves flattened "
             f"with chord error {chord * factor:.3g} {part_units} (models/formats/curves.py)"]
    if factor != 1.0:
        notes.append(f"DXF: coordinates in {DXF_UNIT_NAMES[code]} converted to {part_units} (x {factor:g})")
    if skipped:
        notes.append("DXF: ignored " + ", ".join(f"{k} x{n}" for k, n in sorted(skipped.items())))
    return where, part_units, [(layer, pts * factor) for layer, pts in loops], notes


def _dxf_path(where, e):
    """The entity as an ezdxf.path.Path in world coordinates (arcs as Béziers of <= 30-45 degrees)."""
    from ezdxf.path import make_path
    try:
        return make_path(e, segments=ARC_SEGMENTS)
    except (TypeError, ValueError) as exc:
        raise SqueezeRollError(f"{where}: cannot read the {e.dxftype()} on layer {e.dxf.layer!r} as an outline "
                               f"({exc}).") from None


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
