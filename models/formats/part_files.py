"""Part files: reading every format into a Part (models/part.py), through one table.

A part file is JSON ``{"name", "units", "vertices": [[x, y], ...]}`` with optional
``thickness`` (part units), ``density`` (kg/m^3) and ``rings`` (the number of vertices in each
ring of the outline, the rings one after another: outer boundaries and holes; default one ring).
The vertices are the outline, in order around it: an outline that crosses itself is an error.  A CSV file holds ``x,y`` rows and needs
its units from the caller; DXF, SVG, STL and GDS/OASIS outlines are read by
models/formats/*.py (GDSII and OASIS also gzip-compressed).  Loaders dispatch on the file
extension through FORMATS (the longest that the name ends in); paths are kept as given for
messages.
"""
import csv
from pathlib import Path

from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.files import read_json
from squeezeroll.models.formats.dxf import list_dxf, load_dxf
from squeezeroll.models.formats.gds import list_gds, load_gds
from squeezeroll.models.formats.stl import load_stl
from squeezeroll.models.formats.svg import list_svg, load_svg
from squeezeroll.models.hull import bbox_diagonal
from squeezeroll.models.part import make_part
from squeezeroll.models.formats.selection import WHOLE_FILE, PartEntry, refuse_selector
from squeezeroll.models.units import canonical_unit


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
        raise SqueezeRollError(f"{path}: 'units' is required in a JSON part file (docs/conventions.md: the file must "
                               f"say which); none given, and squeezeroll never guesses units.")
    if units is not None and canonical_unit(units, where=f"{path}: the units given") != \
            canonical_unit(file_units, where=str(path)):
        raise SqueezeRollError(f"{path}: the file says units {file_units!r} but the units given are {units!r}.")
    name = data.get("name", Path(path).stem)
    if not isinstance(name, str):
        raise SqueezeRollError(f"{path}: 'name' must be a text; given {name!r}.")
    for key in ("thickness", "density"):
        if isinstance(data.get(key), bool):
            raise SqueezeRollError(f"{path}: '{key}' must be a positive number; given {data[key]!r}.")
    return make_part(verts, units=file_units, name=name, thickness=data.get("thickness"),
                     density=data.get("density"), where=str(path), rings=data.get("rings"))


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


def _single(load):
    """The lister of a format that holds one part: that part, as an entry."""
    def list_one(path, units):
        part = load(path, units, WHOLE_FILE)
        lo, hi = part.hull.min(axis=0), part.hull.max(axis=0)
        return [PartEntry(selector=WHOLE_FILE, where="the whole file", size=bbox_diagonal(part.hull), vertices=part.n,
                          centre=tuple(float(c) for c in 0.5 * (lo + hi)), units=part.units)]
    return list_one


#: Names a GDSII or OASIS layout file ends in (each also gzip-compressed, + ".gz").
LAYOUT_EXTENSIONS = (".gds", ".gds2", ".gdsii", ".oas", ".oasis")

#: For each file extension: (loader (path, units or None, Selector) -> Part, lister (path, units)
#: -> [PartEntry]) (models/formats/selection.py).
FORMATS = {
    ".json": (_load_json, _single(_load_json)),
    ".csv": (_load_csv, _single(_load_csv)),
    ".dxf": (load_dxf, list_dxf),
    ".svg": (load_svg, list_svg),
    ".stl": (load_stl, _single(load_stl)),
    **{ext + gz: (load_gds, list_gds) for ext in LAYOUT_EXTENSIONS for gz in ("", ".gz")},
}


def load_part(path, *, units=None, select=WHOLE_FILE):
    """Read a part file; ``units`` is required for formats that do not carry them; ``select``
    names one part of a layout or drawing that holds several (models/formats/selection.py)."""
    return _dispatch(path, lambda load, _, where: load(where, units, select))


def bundled_part_path(name):
    """Path of a part bundled in models/parts/ (e.g. ``"rectangle"``: rectangle.json)."""
    from importlib import resources
    return str(resources.files("squeezeroll.models").joinpath("parts", f"{name}.json"))


def bundled_part_names():
    """The names of the parts bundled in models/parts/, sorted."""
    from importlib import resources
    return sorted(f.name[:-len(".json")] for f in resources.files("squeezeroll.models").joinpath("parts").iterdir()
                  if f.name.endswith(".json"))


def bundled_part(name):
    """A part bundled in models/parts/ (e.g. ``"rectangle"``)."""
    return load_part(bundled_part_path(name))


def list_parts(path, *, units=None):
    """Every part a file holds, with the selector that names it (models.selection.PartEntry)."""
    return _dispatch(path, lambda _, lister, where: lister(where, units))


def format_extension(path):
    """The FORMATS key a file name ends in (the longest: ``chip.gds.gz`` is ``.gds.gz``), else
    its last suffix (lower case)."""
    name = Path(path).name.lower()
    found = [ext for ext in FORMATS if name.endswith(ext)]
    return max(found, key=len) if found else Path(path).suffix.lower()


def _dispatch(path, call):
    where = str(path)
    suffix = format_extension(path)
    if Path(path).is_dir():
        raise SqueezeRollError(f"{where}: is a folder; give a part file ({', '.join(sorted(FORMATS))}).")
    if suffix not in FORMATS:
        raise SqueezeRollError(f"{where}: unknown part format {suffix!r}; use one of {', '.join(sorted(FORMATS))}.")
    try:
        return call(*FORMATS[suffix], where)
    except FileNotFoundError:
        raise SqueezeRollError(f"{where}: no such file.") from None
    except (IsADirectoryError, PermissionError, UnicodeDecodeError, OSError) as exc:
        raise SqueezeRollError(f"{where}: cannot read the file ({exc.__class__.__name__}).") from None
