"""GDSII and OASIS layouts (plain or gzip-compressed): a part is one cell, flattened, on one layer.

The file is read as KLayout reads it (models/formats/layout_read.py: ``klayout.db`` in a child
process, so that no file can take the caller down): every cell but KLayout's meta cells, each
flattened per layer/datatype with references, arrays, boxes and paths made polygons on the
database grid; texts are not parts.

Units come from the file, never from a guess.  A GDSII library says its user unit in metres and
its grid, the database unit; OASIS stores only the grid (steps per micrometre) and its user unit
is the micrometre by the standard (a library drawn in nm and written to OASIS reads back in um,
coordinates / 1000).  The part's units are the canonical unit (models/units.py) equal to the
user unit when there is one (1e-6 m: um, 1e-9 m: nm, ...); otherwise coordinates are converted
exactly to um (noted).  ``--units``, when given, must agree with the file.

Coordinates are read exactly: KLayout gives whole database units, and they are divided by the
whole number of grid steps per part unit (700 steps of 1 nm are 0.7 um, the double nearest it);
when a part unit is no whole number of steps they are multiplied by the step.

Selection (models/formats/selection.py): ``--cell`` (default the single top-level cell), ``--layer L/D``
(default the only layer/datatype of the flattened cell), ``--merge`` for the hull of several
polygons (= the hull of their union).  Each selected polygon must have area and must not cross
itself; polygons that touch themselves (GDSII's keyhole form of a polygon with holes, whose
cut line runs there and back) are accepted, with a note: one ring whose area is the material's
(the mass is the outline's, the contacts the hull's).
"""
import gzip
import math
import re
import zlib
from dataclasses import dataclass, field

import numpy as np

from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.formats.common import make_outline_part, resolve_units
from squeezeroll.models.formats.layout_read import LayoutReadError, read_layout
from squeezeroll.models.formats.outline import first_crossing
from squeezeroll.models.units import CANONICAL, METRES_PER_UNIT, canonical_unit, metres_per

#: First bytes of a GDSII stream (a HEADER record: length 6, type 0x00, data type 0x02), of an
#: OASIS file and of a gzip stream.
GDS_MAGIC = b"\x00\x06\x00\x02"
OAS_MAGIC = b"%SEMI-OASIS\r\n"
GZIP_MAGIC = b"\x1f\x8b"
#: GDSII record types: UNITS (the library's units), BGNSTR (a cell begins); the UNITS record is
#: looked for among this many first records.
GDS_UNITS, GDS_BGNSTR, GDS_HEADER_RECORDS = 0x03, 0x05, 64
#: A library unit within this (relative) of a canonical unit is that unit.
UNIT_REL_TOL = 1e-9
#: |area| at or below this x size^2 is zero.
ZERO_AREA_REL = 1e-12
#: Names shown in one error message before "and N more".
LIST_MOST = 10


@dataclass
class _Layout:
    """A read layout: KLayout's reading (layout_read.LayoutData), part units and the number of
    grid steps per part unit."""
    where: str
    kind: str            # "GDSII" or "OASIS"
    data: object         # layout_read.LayoutData
    units: str           # part units (canonical)
    steps_part: float    # grid steps per part unit
    notes: list = field(default_factory=list)

    def to_part(self, flat):
        """[x0, y0, x1, y1, ...] database units -> (k, 2) part units, exactly when a part unit
        is a whole number of grid steps."""
        q = np.asarray(flat, dtype=float).reshape(-1, 2)
        n = round(self.steps_part)
        if n >= 1 and abs(self.steps_part - n) <= UNIT_REL_TOL * n:
            return q / n  # dividing by a whole number: the double nearest the true value
        return q * (1.0 / self.steps_part)


# ----------------------------------------------------------------------------------- reading
def load_gds(path, units, select):
    """Part from a GDSII or OASIS layout: the cell and layer the Selector names.

    path: str.  units: ``--units`` (str or None; must agree with the file).  select: a
    models.selection.Selector (cell, layer "L/D", merge; outline is refused).  The part's name
    is the cell's, with the layer when the cell has several.
    """
    where = str(path)
    if select.outline is not None:
        raise SqueezeRollError(f"{where}: --outline numbers the outlines of a drawing (.dxf, .svg); a layout's part "
                               f"is a cell (--cell NAME) on a layer (--layer L/D).")
    lay = _read_layout(path, units, cell=select.cell, top=True)
    cell = _pick_cell(lay, select.cell)
    groups = cell.layers
    key = _pick_layer(lay, cell, groups, select.layer)
    ctx = f"{where}: cell {cell.name}, layer {key[0]}/{key[1]}"
    pts = [lay.to_part(p) for p in groups[key]]
    if len(pts) > 1 and not select.merge:
        raise SqueezeRollError(f"{ctx} holds {len(pts)} polygons ({_describe_boxes(pts, lay.units)}); ask for the "
                               f"hull of all with --merge, or put the part in a cell of its own.")
    touching = []
    for i, p in enumerate(pts):
        which = "the polygon" if len(pts) == 1 else f"polygon {i} of {len(pts)} ({_box_words(p, lay.units)})"
        _check_polygon(ctx, which, p, lay.units)
        q = _clean_ring(p)
        if len(np.unique(q, axis=0)) < len(q):
            touching.append(f"{lay.kind}: {which} touches itself (a keyhole: a hole joined to its outline by a cut line "
                            f"run there and back): read as one ring, its area the material's, the hole left out")
    name = cell.name if len(groups) == 1 else f"{cell.name} {key[0]}/{key[1]}"
    part = make_outline_part(where, np.concatenate(pts), lay.units, name=name, rings=[len(p) for p in pts])
    refs = cell.called
    part.notes[:0] = lay.notes + [
        f"{lay.kind}: the part is cell {cell.name}, layer {key[0]}/{key[1]}: "
        + ("1 polygon" if len(pts) == 1 else f"the hull of {len(pts)} polygons (--merge)")
        + (f", flattened through {refs} referenced cell{'s' if refs != 1 else ''}" if refs else "")] + touching
    return part


def list_gds(path, units):
    """One models.selection.PartEntry per (cell, layer/datatype) with polygons, for every cell of
    the layout in KLayout's order (the order the file first names them), each flattened; sizes
    and centres in part units."""
    from squeezeroll.models.hull import bbox_diagonal, convex_hull
    from squeezeroll.models.formats.selection import PartEntry, Selector

    lay = _read_layout(path, units)
    out = []
    for cell in lay.data.cells:
        for (layer, datatype), polys in cell.layers.items():
            pts = lay.to_part(np.concatenate(polys))
            try:
                n = len(convex_hull(pts).vertices)
            except SqueezeRollError:
                n = 0  # degenerate (no area): listed, with no hull
            lo, hi = pts.min(axis=0), pts.max(axis=0)
            k = len(polys)
            out.append(PartEntry(selector=Selector(cell=cell.name, layer=f"{layer}/{datatype}", merge=k > 1),
                                 where=f"cell {cell.name}, layer {layer}/{datatype}, {k} polygon{'s' if k > 1 else ''}",
                                 size=bbox_diagonal(pts), vertices=n,
                                 centre=tuple(float(c) for c in 0.5 * (lo + hi)), units=lay.units))
    return out


def _layout_header(path):
    """(kind "GDSII" or "OASIS", gzip-compressed or not, (user unit m, grid m) of a GDSII
    library, or None: OASIS, or a GDSII stream without them) of a layout file, from its first
    bytes."""
    where = str(path)
    try:
        with open(path, "rb") as fh:
            packed = fh.read(len(GZIP_MAGIC)) == GZIP_MAGIC
            fh.seek(0)
            with (gzip.GzipFile(fileobj=fh) if packed else fh) as stream:
                head = stream.read(len(OAS_MAGIC))
                if head.startswith(GDS_MAGIC):
                    stream.seek(0)
                    return "GDSII", packed, _gds_units(stream)
    except FileNotFoundError:
        raise SqueezeRollError(f"{where}: no such file.") from None
    except IsADirectoryError:
        raise SqueezeRollError(f"{where}: is a folder, not a layout file.") from None
    except (EOFError, zlib.error, gzip.BadGzipFile) as exc:
        raise SqueezeRollError(f"{where}: not a readable gzip stream ({exc.__class__.__name__}: {exc}).") from None
    except OSError as exc:
        raise SqueezeRollError(f"{where}: cannot read the file ({exc.__class__.__name__}).") from None
    if head == OAS_MAGIC:
        return "OASIS", packed, None
    what = "the file is empty" if not head else f"it starts {head[:8]!r}"
    raise SqueezeRollError(f"{where}: not a GDSII or OASIS layout ({what}{' once unzipped' if packed else ''}; a "
                           f"GDSII stream starts with a HEADER record, an OASIS file with '%SEMI-OASIS').")


def _gds_units(stream):
    """(user unit m, grid m) from the UNITS record of a GDSII stream (read from its start):
    the database unit in user units and in metres, two 8-byte GDSII reals, exactly; None if
    the stream has none before its first cell."""
    for _ in range(GDS_HEADER_RECORDS):
        head = stream.read(4)
        if len(head) < 4:
            break
        size, rec_type = int.from_bytes(head[:2], "big"), head[2]
        body = stream.read(max(size - 4, 0))
        if rec_type == GDS_UNITS and len(body) == 16:
            dbu_user, dbu_m = _gds_real8(body[:8]), _gds_real8(body[8:])
            return (dbu_m / dbu_user if dbu_user else math.inf), dbu_m
        if rec_type == GDS_BGNSTR or size < 4:
            break
    return None


def _gds_real8(b):
    """A GDSII 8-byte real: sign, 7-bit excess-64 base-16 exponent, 56-bit fraction."""
    sign = -1.0 if b[0] & 0x80 else 1.0
    return sign * float(int.from_bytes(b[1:], "big")) * 2.0 ** (4 * ((b[0] & 0x7F) - 64) - 56)


def _read_layout(path, units, *, cell=None, top=False):
    """The _Layout of a GDSII or OASIS file (format from its first bytes), flattened as
    layout_read.read_layout's ``cell`` and ``top`` say."""
    where = str(path)
    kind, packed, gds_units = _layout_header(path)
    try:
        data = read_layout(where, cell=cell, top=top)
    except LayoutReadError as exc:
        raise SqueezeRollError(f"{where}: not a readable {kind} file ({exc}).") from None
    if kind == "GDSII" and gds_units is None:
        raise SqueezeRollError(f"{where}: not a readable GDSII file (no UNITS record before the first cell; the "
                               f"library must say its user unit and grid).")
    unit_m, grid_m = gds_units or (1e-6, data.dbu_um * 1e-6)
    if not (math.isfinite(unit_m) and math.isfinite(grid_m) and unit_m > 0 and grid_m > 0):
        raise SqueezeRollError(f"{where}: the {kind} library's unit ({unit_m:g} m) and grid ({grid_m:g} m) must be "
                               f"positive lengths.")
    named = _canonical_of(unit_m)
    if kind == "OASIS":
        what = f"micrometres by the OASIS standard, grid {grid_m:g} m"
    else:
        what = f"library unit {unit_m:g} m, grid {grid_m:g} m"
    notes = [f"KLayout: {m}" for m in data.warnings]
    notes += [f"{kind}: cell {name} is not a part: {why}" for name, why in data.skipped]
    if named is not None:
        part_units = resolve_units(where, named, units, what)
    else:
        if units is not None:
            given = canonical_unit(units, where=f"{where}: the units given")
            raise SqueezeRollError(f"{where}: the file says its user unit is {unit_m:g} m ({what}) but the units "
                                   f"given are {units!r} ({metres_per(given):g} m); give none: the coordinates are "
                                   f"converted exactly to um.")
        part_units = "um"
        notes.append(f"{kind}: the user unit {unit_m:g} m is none of "
                     f"{', '.join(sorted(set(METRES_PER_UNIT) - set(CANONICAL)))}: coordinates converted to um "
                     f"(x {unit_m / 1e-6:.12g}), from the {grid_m:g} m grid")
    notes.insert(0, f"{kind}{' (gzip-compressed)' if packed else ''}: {what}; part units {part_units}")
    return _Layout(where=where, kind=kind, data=data, units=part_units,
                   steps_part=_whole(metres_per(part_units) / grid_m), notes=notes)


def _canonical_of(unit_m):
    """The canonical unit of ``unit_m`` metres, or None."""
    for name, m in METRES_PER_UNIT.items():
        if name not in CANONICAL and abs(unit_m - m) <= UNIT_REL_TOL * m:
            return name
    return None


def _whole(x):
    """x, as the whole number it is within UNIT_REL_TOL (grid steps per unit usually are)."""
    n = round(x)
    return float(n) if n >= 1 and abs(x - n) <= UNIT_REL_TOL * n else x


def _pick_cell(lay, name):
    """The layout_read.LayoutCell named ``name``, or the single top-level cell."""
    where = lay.where
    cells = lay.data.cells
    if name is not None:
        for cell in cells:
            if cell.name == name:
                return cell
        raise SqueezeRollError(f"{where}: no cell {name!r}; the cells are {_names([c.name for c in cells]) or 'none'}.")
    tops = [c for c in cells if c.top]
    if len(tops) == 1:
        return tops[0]
    if not tops:
        raise SqueezeRollError(f"{where}: the library has no cells.")
    raise SqueezeRollError(f"{where}: the library has {len(tops)} top-level cells ({_names([c.name for c in tops])}); "
                           f"pick one with --cell NAME ('squeezeroll info {where} --list' lists every cell and layer).")


def _pick_layer(lay, cell, groups, layer):
    """The (layer, datatype) a "L/D" selector names, or the only one with polygons."""
    where = lay.where
    found = ", ".join(f"{a}/{b} ({_count(len(g))})" for (a, b), g in sorted(groups.items()))
    if layer is not None:
        m = re.fullmatch(r"\s*(\d+)\s*/\s*(\d+)\s*", str(layer))
        if not m:
            raise SqueezeRollError(f"{where}: --layer for a layout must be 'L/D' (layer and datatype, whole numbers, "
                                   f"e.g. 1/0); given {layer!r}.")
        key = (int(m.group(1)), int(m.group(2)))
        if key not in groups:
            raise SqueezeRollError(f"{where}: cell {cell.name}, layer {key[0]}/{key[1]}: no polygon on that layer"
                                   + (f"; its layers are {found}" if groups else "; the cell holds no polygons") + ".")
        return key
    if len(groups) == 1:
        return next(iter(groups))
    if not groups:
        raise SqueezeRollError(f"{where}: cell {cell.name} holds no polygons (references, boxes and paths flattened; "
                               f"texts are not parts); nothing to read as a part.")
    raise SqueezeRollError(f"{where}: cell {cell.name} has polygons on {len(groups)} layers ({found}); pick one with "
                           f"--layer L/D.")


def _count(k):
    return f"{k} polygon{'s' if k != 1 else ''}"


def _names(names):
    shown = ", ".join(repr(n) for n in names[:LIST_MOST])
    return shown + (f" and {len(names) - LIST_MOST} more" if len(names) > LIST_MOST else "")


def _box_words(p, units):
    lo, hi = p.min(axis=0), p.max(axis=0)
    return f"box ({lo[0]:.6g}, {lo[1]:.6g})-({hi[0]:.6g}, {hi[1]:.6g}) {units}"


def _describe_boxes(pts, units):
    words = "; ".join(_box_words(p, units) for p in pts[:6])
    return words + (f"; and {len(pts) - 6} more" if len(pts) > 6 else "")


# ------------------------------------------------------------------------ polygon checks
def _check_polygon(ctx, which, p, units):
    """Refuse a polygon ((k, 2), part units) that crosses itself or has no area."""
    from squeezeroll.models.hull import bbox_diagonal, signed_area

    q = _clean_ring(p)
    size = bbox_diagonal(q)
    if len(q) >= 4 and size > 0:
        hit = first_crossing(q)
        if hit is not None:
            i, j, x = hit
            raise SqueezeRollError(f"{ctx}: {which} crosses itself (edges {i} and {j} near ({x[0]:.6g}, {x[1]:.6g}) "
                                   f"{units}); a part outline must be a simple polygon.")
    if len(q) < 3 or size == 0 or abs(signed_area(q - q.min(axis=0))) <= ZERO_AREA_REL * size * size:
        raise SqueezeRollError(f"{ctx}: {which} has zero area ({len(q)} distinct vertices); a part outline needs "
                               f"area.")


def _clean_ring(p):
    """The polygon without repeated consecutive vertices (nor a closing copy of the first)."""
    p = np.asarray(p, dtype=float)
    if len(p) < 2:
        return p
    keep = np.any(p != np.roll(p, 1, axis=0), axis=1)
    return p[keep] if keep.any() else p[:1]
