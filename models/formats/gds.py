"""GDSII (.gds) and OASIS (.oas) layouts (gdstk): a part is one cell, flattened, on one layer.

Why gdstk and not KLayout's ``klayout.db`` module: gdstk is a small pip wheel (a few MB, numpy
its only dependency) against KLayout's much larger one, it reads both GDSII and OASIS, and
``Cell.get_polygons`` flattens references and arrays with their transforms (rotation,
magnification, x reflection) and turns paths with a width into polygons: everything this
loader needs, in one call.

Units come from the file, never from a guess.  A GDSII library says its user unit in metres
(gdstk's ``lib.unit``) and its grid, the database unit (``lib.precision``); gdstk gives polygon
coordinates in user units.  OASIS stores only the grid (steps per micrometre): its user unit is
the micrometre by the standard, and gdstk's ``read_oas`` reports ``lib.unit = 1e-6`` (a library
drawn in nm and written to OASIS reads back in um, coordinates / 1000).  The part's units are
the canonical unit (models/units.py) equal to the user unit when there is one (1e-6 m: um,
1e-9 m: nm, ...); otherwise coordinates are converted exactly to um (noted).  ``--units``, when
given, must agree with the file.

Coordinates on the grid are read exactly: gdstk scales the file's integers by a floating factor
(700 grid steps of 1 nm come back as 0.7000000000000001 um), so coordinates within
``GRID_SNAP`` steps of the grid are put back on it and divided by the whole number of steps per
part unit (0.7 exactly).  Flattened geometry that a rotation takes off the grid is kept as
gdstk computes it.

Selection (models/formats/selection.py): ``--cell`` (default the single top-level cell), ``--layer L/D``
(default the only layer/datatype of the flattened cell), ``--merge`` for the hull of several
polygons (= the hull of their union).  Each selected polygon must have area and must not cross
itself; polygons that touch themselves (GDSII's keyhole form of a polygon with holes, whose
cut line runs there and back) are accepted: only the hull matters to the gripper.
"""
import math
import os
import re
import sys
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.formats.common import make_outline_part, resolve_units
from squeezeroll.models.formats.outline import first_crossing
from squeezeroll.models.units import CANONICAL, METRES_PER_UNIT, canonical_unit, metres_per

#: First bytes of a GDSII stream (a HEADER record: length 6, type 0x00, data type 0x02) and of
#: an OASIS file.
GDS_MAGIC = b"\x00\x06\x00\x02"
OAS_MAGIC = b"%SEMI-OASIS\r\n"
#: A library unit within this (relative) of a canonical unit is that unit.
UNIT_REL_TOL = 1e-9
#: Coordinates within this many grid steps (plus round-off) of the grid are on it.
GRID_SNAP = 1e-6
#: |area| at or below this x size^2 is zero.
ZERO_AREA_REL = 1e-12
#: Names shown in one error message before "and N more".
LIST_MOST = 10


@dataclass
class _Layout:
    """A read layout: gdstk library, part units and the map from gdstk's coordinates to them."""
    where: str
    kind: str            # "GDSII" or "OASIS"
    lib: object          # gdstk.Library
    units: str           # part units (canonical)
    steps_user: float    # grid steps per user unit (lib.unit / lib.precision)
    steps_part: float    # grid steps per part unit
    notes: list = field(default_factory=list)

    def to_part(self, p):
        """(k, 2) gdstk coordinates (user units) -> (k, 2) part units; grid points exactly."""
        q = np.asarray(p, dtype=float) * self.steps_user           # grid steps
        r = np.round(q)
        on_grid = np.abs(q - r) <= GRID_SNAP + 16 * np.finfo(float).eps * np.abs(q)
        q = np.where(on_grid, r, q)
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
    lay = _read_layout(path, units)
    where = lay.where
    if select.outline is not None:
        raise SqueezeRollError(f"{where}: --outline numbers the outlines of a drawing (.dxf, .svg); a layout's part "
                               f"is a cell (--cell NAME) on a layer (--layer L/D).")
    cell = _pick_cell(lay, select.cell)
    groups = _layer_groups(cell)
    key = _pick_layer(lay, cell, groups, select.layer)
    polys = groups[key]
    ctx = f"{where}: cell {cell.name}, layer {key[0]}/{key[1]}"
    pts = [lay.to_part(p.points) for p in polys]
    if len(polys) > 1 and not select.merge:
        raise SqueezeRollError(f"{ctx} holds {len(polys)} polygons ({_describe_boxes(pts, lay.units)}); ask for the "
                               f"hull of all with --merge, or put the part in a cell of its own.")
    for i, p in enumerate(pts):
        which = "the polygon" if len(pts) == 1 else f"polygon {i} of {len(pts)} ({_box_words(p, lay.units)})"
        _check_polygon(ctx, which, p, lay.units)
    name = cell.name if len(groups) == 1 else f"{cell.name} {key[0]}/{key[1]}"
    part = make_outline_part(where, np.concatenate(pts), lay.units, name=name)
    refs = len(cell.dependencies(True))
    part.notes[:0] = lay.notes + [
        f"{lay.kind}: the part is cell {cell.name}, layer {key[0]}/{key[1]}: "
        + ("1 polygon" if len(pts) == 1 else f"the hull of {len(pts)} polygons (--merge)")
        + (f", flattened through {refs} referenced cell{'s' if refs != 1 else ''}" if refs else "")]
    return part


def list_gds(path, units):
    """One models.selection.PartEntry per (cell, layer/datatype) with polygons, for every cell of
    the library in file order, each flattened; sizes and centres in part units."""
    from squeezeroll.models.hull import bbox_diagonal, convex_hull
    from squeezeroll.models.formats.selection import PartEntry, Selector

    lay = _read_layout(path, units)
    out = []
    for cell in lay.lib.cells:
        for (layer, datatype), polys in sorted(_layer_groups(cell).items()):
            pts = lay.to_part(np.concatenate([p.points for p in polys]))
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


def _read_layout(path, units):
    """The _Layout of a GDSII or OASIS file (format from its first bytes)."""
    import gdstk

    where = str(path)
    p = Path(path)
    try:
        with open(p, "rb") as fh:
            head = fh.read(len(OAS_MAGIC))
    except FileNotFoundError:
        raise SqueezeRollError(f"{where}: no such file.") from None
    except IsADirectoryError:
        raise SqueezeRollError(f"{where}: is a folder, not a layout file.") from None
    except OSError as exc:
        raise SqueezeRollError(f"{where}: cannot read the file ({exc.__class__.__name__}).") from None
    if head.startswith(GDS_MAGIC):
        kind, reader = "GDSII", gdstk.read_gds
    elif head == OAS_MAGIC:
        kind, reader = "OASIS", gdstk.read_oas
    else:
        what = "the file is empty" if not head else f"it starts {head[:8]!r}"
        raise SqueezeRollError(f"{where}: not a GDSII or OASIS layout ({what}; a GDSII stream starts with a HEADER "
                               f"record, an OASIS file with '%SEMI-OASIS').")
    lib, exc, messages = _gdstk_call(reader, where)
    if exc is not None:
        detail = messages[0].removeprefix("[GDSTK]").strip() if messages else str(exc) or exc.__class__.__name__
        detail = detail.rstrip(".")
        raise SqueezeRollError(f"{where}: not a readable {kind} file (gdstk: {detail}).")
    unit_m, grid_m = float(lib.unit), float(lib.precision)
    if not (math.isfinite(unit_m) and math.isfinite(grid_m) and unit_m > 0 and grid_m > 0):
        raise SqueezeRollError(f"{where}: the {kind} library's unit ({unit_m:g} m) and grid ({grid_m:g} m) must be "
                               f"positive lengths.")
    named = _canonical_of(unit_m)
    if kind == "OASIS":
        what = f"micrometres by the OASIS standard, grid {grid_m:g} m"
    else:
        what = f"library unit {unit_m:g} m, grid {grid_m:g} m"
    notes = [f"gdstk: {m}" for m in messages]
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
    steps_user = _whole(unit_m / grid_m)
    steps_part = _whole(metres_per(part_units) / grid_m)
    notes.insert(0, f"{kind}: {what}; part units {part_units}")
    return _Layout(where=where, kind=kind, lib=lib, units=part_units, steps_user=steps_user,
                   steps_part=steps_part, notes=notes)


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


def _gdstk_call(fn, *args):
    """(fn(*args) or None, the exception or None, the lines gdstk printed).

    gdstk prints '[GDSTK] ...' to the C-level stderr before it raises, and the command line
    promises one line per error: the stream is captured here for the duration of the call
    and the text goes into the error (or, after a read that worked, the part's notes).
    Output of other threads during the call lands there too; reads are short.
    """
    try:
        sys.stderr.flush()
        saved = os.dup(2)
    except (OSError, ValueError, AttributeError):  # no usable stderr: call as it is
        try:
            return fn(*args), None, []
        except (OSError, RuntimeError, ValueError) as exc:
            return None, exc, []
    result, error = None, None
    with tempfile.TemporaryFile() as tmp:
        os.dup2(tmp.fileno(), 2)
        try:
            result = fn(*args)
        except (OSError, RuntimeError, ValueError) as exc:
            error = exc
        finally:
            os.dup2(saved, 2)
            os.close(saved)
        tmp.seek(0)
        text = tmp.read().decode(errors="replace")
    return result, error, [line.strip() for line in text.splitlines() if line.strip()]


def _pick_cell(lay, name):
    """The cell named ``name``, or the single top-level cell."""
    where = lay.where
    if name is not None:
        for cell in lay.lib.cells:
            if cell.name == name:
                return cell
        names = [c.name for c in lay.lib.cells]
        raise SqueezeRollError(f"{where}: no cell {name!r}; the cells are {_names(names) or 'none'}.")
    tops = lay.lib.top_level()
    if len(tops) == 1:
        return tops[0]
    if not tops:
        raise SqueezeRollError(f"{where}: the library has no cells.")
    raise SqueezeRollError(f"{where}: the library has {len(tops)} top-level cells ({_names([c.name for c in tops])}); "
                           f"pick one with --cell NAME ('squeezeroll info {where} --list' lists every cell and layer).")


def _layer_groups(cell):
    """{(layer, datatype): [gdstk.Polygon, ...]} of the cell flattened (references, arrays, paths)."""
    groups = {}
    for poly in cell.get_polygons(apply_repetitions=True, include_paths=True, depth=None):
        groups.setdefault((int(poly.layer), int(poly.datatype)), []).append(poly)
    return groups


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
        raise SqueezeRollError(f"{where}: cell {cell.name} holds no polygons (references and paths flattened); nothing "
                               f"to read as a part.")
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


# ----------------------------------------------------------------------------------- writing
