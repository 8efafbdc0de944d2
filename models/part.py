"""Part files: reading, validating and writing a prism part.

A part file is JSON ``{"name", "units", "vertices": [[x, y], ...]}`` with optional
``thickness`` (part units; default one tenth of the hull's bounding-box diagonal, a thin
MEMS plate) and ``density`` (kg/m^3; default 2329, silicon).  A CSV file holds ``x,y``
rows and needs its units from the caller (``--units``); DXF, SVG and STL outlines are read by models/format_*.py.  Loaders dispatch on the file
extension through one table; paths are kept as given for messages.
"""
import csv
import hashlib
import importlib
import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.files import read_json
from squeezeroll.models.hull import bbox_diagonal, convex_hull
from squeezeroll.models.selection import WHOLE_FILE, PartEntry, refuse_selector
from squeezeroll.models.units import canonical_unit

#: Default density, kg/m^3 (single-crystal silicon).
DEFAULT_DENSITY_KG_M3 = 2329.0
#: Default thickness as a fraction of the hull's bounding-box diagonal.
DEFAULT_THICKNESS_FRACTION = 0.1


@dataclass(frozen=True)
class Part:
    """A prism part.

    vertices: (N, 2) array, part units, part frame, as given in the file.
    hull: (n, 2) array, part units, part frame: the cleaned convex hull (CONVENTIONS.md order).
    hull_index: (n,) index of each hull vertex in ``vertices``.
    thickness: extrusion depth, part units.  density_kg_m3: kg/m^3.
    notes: what loading changed (dropped vertices, reordering, defaults used).
    """
    name: str
    units: str
    vertices: np.ndarray
    hull: np.ndarray
    thickness: float
    density_kg_m3: float = DEFAULT_DENSITY_KG_M3
    hull_index: np.ndarray = None
    source: str = ""
    notes: list = field(default_factory=list)

    @property
    def n(self):
        """Number of hull vertices (= edges)."""
        return len(self.hull)

    @property
    def sha256(self):
        """Fingerprint of the geometry: sha256 of the canonical JSON of units and input vertices."""
        text = json.dumps({"units": self.units, "vertices": self.vertices.tolist()}, separators=(",", ":"))
        return hashlib.sha256(text.encode()).hexdigest()

    def to_dict(self):
        """The JSON part-file form (input vertices, not the hull)."""
        return {"name": self.name, "units": self.units, "vertices": self.vertices.tolist(),
                "thickness": self.thickness, "density": self.density_kg_m3}

    def with_vertices(self, vertices, *, name=None):
        """A copy with new input vertices (same units, thickness, density)."""
        return make_part(vertices, units=self.units, name=name or self.name, thickness=self.thickness,
                         density=self.density_kg_m3, where=self.source or self.name)


def make_part(vertices, *, units, name="part", thickness=None, density=None, where="part"):
    """Validate and build a Part.  Raises SqueezeRollError with a one-line message."""
    units = canonical_unit(units, where=where)
    hull = convex_hull(vertices, where=where)
    notes = list(hull.notes)
    if thickness is None:
        thickness = DEFAULT_THICKNESS_FRACTION * bbox_diagonal(hull.vertices)
        notes.append(f"thickness not given: using {thickness:.6g} {units} "
                     f"({DEFAULT_THICKNESS_FRACTION:g} x the bounding-box diagonal)")
    thickness = _positive(thickness, "thickness", where)
    if density is None:
        density = DEFAULT_DENSITY_KG_M3
    density = _positive(density, "density", where)
    return Part(name=str(name), units=units, vertices=np.asarray(vertices, dtype=float),
                hull=hull.vertices, thickness=thickness, density_kg_m3=density, hull_index=hull.input_index,
                source=where, notes=notes)


def part_diagonal(part):
    """The part's size: the diagonal of its hull's bounding box, part units."""
    return bbox_diagonal(part.hull)


def _positive(value, key, where):
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise SqueezeRollError(f"{where}: '{key}' must be a positive number; given {value!r}.") from None
    if not math.isfinite(x) or x <= 0:
        raise SqueezeRollError(f"{where}: '{key}' must be a positive number; given {value!r}.")
    return x


def _load_json(path, units, select):
    refuse_selector(path, select, "JSON part")
    data = read_json(path, what="part file")
    if not isinstance(data, dict):
        raise SqueezeRollError(f"{path}: a part file must be a JSON object with 'units' and 'vertices'.")
    if "vertices" not in data:
        raise SqueezeRollError(f"{path}: 'vertices' is required (a list of [x, y] pairs); not given.")
    verts = data["vertices"]
    if not isinstance(verts, list) or not all(
            isinstance(v, list) and len(v) == 2 and all(isinstance(c, (int, float)) and not isinstance(c, bool)
                                                        for c in v) for v in verts):
        raise SqueezeRollError(f"{path}: 'vertices' must be a list of [x, y] number pairs.")
    file_units = data.get("units")
    if file_units is None:
        raise SqueezeRollError(f"{path}: 'units' is required in a JSON part file (CONVENTIONS.md: the file must "
                               f"say which); none given, and squeezeroll never guesses units.")
    if units is not None and canonical_unit(units, where=f"{path}: the units given") != \
            canonical_unit(file_units, where=str(path)):
        raise SqueezeRollError(f"{path}: the file says units {file_units!r} but the units given are {units!r}.")
    return make_part(verts, units=file_units,
                     name=data.get("name", Path(path).stem), thickness=data.get("thickness"),
                     density=data.get("density"), where=str(path))


def _load_csv(path, units, select):
    refuse_selector(path, select, "CSV")
    rows = []
    with open(path, newline="") as fh:
        for lineno, row in enumerate(csv.reader(fh), start=1):
            if not row or not "".join(row).strip() or row[0].lstrip().startswith("#"):
                continue
            if lineno == 1 and not rows and len(row) == 2 and not any(_is_number(c) for c in row):
                continue  # a header row such as "x,y"
            if len(row) != 2:
                raise SqueezeRollError(f"{path}: line {lineno} must have 2 columns (x,y); given {len(row)}.")
            if not all(_is_number(c) for c in row):
                raise SqueezeRollError(f"{path}: line {lineno} must be 'x,y' numbers; given {','.join(row)!r}.")
            rows.append([float(row[0]), float(row[1])])
    return make_part(rows, units=units, name=Path(path).stem, where=str(path))


def _is_number(text):
    try:
        float(text)
    except ValueError:
        return False
    return True


def _format_function(module, name):
    """A function of a CAD format module (models/format_*.py), imported when first used: those
    modules build their Part with this one, and most runs read JSON only."""
    def call(*args):
        return getattr(importlib.import_module(f"squeezeroll.models.{module}"), name)(*args)
    return call


def _single(load):
    """The lister of a format that holds one part: that part, as an entry."""
    def list_one(path, units):
        part = load(path, units, WHOLE_FILE)
        lo, hi = part.hull.min(axis=0), part.hull.max(axis=0)
        return [PartEntry(selector=WHOLE_FILE, where="the whole file", size=bbox_diagonal(part.hull), vertices=part.n,
                          centre=tuple(float(c) for c in 0.5 * (lo + hi)), units=part.units)]
    return list_one


_load_stl = _format_function("format_stl", "load_stl")
_gds = (_format_function("format_gds", "load_gds"), _format_function("format_gds", "list_gds"))
#: For each file extension: (loader (path, units or None, Selector) -> Part, lister (path, units)
#: -> [PartEntry]) (models/selection.py).
FORMATS = {
    ".json": (_load_json, _single(_load_json)),
    ".csv": (_load_csv, _single(_load_csv)),
    ".dxf": (_format_function("format_dxf", "load_dxf"), _format_function("format_dxf", "list_dxf")),
    ".svg": (_format_function("format_svg", "load_svg"), _format_function("format_svg", "list_svg")),
    ".stl": (_load_stl, _single(_load_stl)),
    ".gds": _gds,
    ".oas": _gds,
}


def load_part(path, *, units=None, select=WHOLE_FILE):
    """Read a part file; ``units`` is required for formats that do not carry them; ``select``
    names one part of a layout or drawing that holds several (models/selection.py)."""
    return _dispatch(path, lambda load, _, where: load(where, units, select))


def bundled_part_path(name):
    """Path of a part bundled in models/parts/ (e.g. ``"rectangle"``: rectangle.json)."""
    from importlib import resources
    return str(resources.files("squeezeroll.models").joinpath("parts", f"{name}.json"))


def bundled_part(name):
    """A part bundled in models/parts/ (e.g. ``"rectangle"``)."""
    return load_part(bundled_part_path(name))


def list_parts(path, *, units=None):
    """Every part a file holds, with the selector that names it (models.selection.PartEntry)."""
    return _dispatch(path, lambda _, lister, where: lister(where, units))


def _dispatch(path, call):
    where = str(path)
    suffix = Path(path).suffix.lower()
    if suffix not in FORMATS:
        raise SqueezeRollError(f"{where}: unknown part format {suffix!r}; use one of {', '.join(sorted(FORMATS))}.")
    try:
        return call(*FORMATS[suffix], where)
    except FileNotFoundError:
        raise SqueezeRollError(f"{where}: no such file.") from None
    except (IsADirectoryError, PermissionError, UnicodeDecodeError, OSError) as exc:
        raise SqueezeRollError(f"{where}: cannot read the file ({exc.__class__.__name__}).") from None
