"""Which part of a file to read: files with several parts (layouts, drawings) and the selectors
that name one of them (``--cell``, ``--layer``, ``--outline``, ``--merge``).

A GDSII/OASIS layout holds cells with polygons on layers (layer/datatype); a DXF or SVG drawing
holds closed outlines, DXF ones on named layers.  A part is one cell on one layer, or one
outline; several polygons or outlines form one part only when ``merge`` asks for the hull of
them all.  Formats that hold one part (JSON, CSV, STL) take no selector.
"""
from dataclasses import dataclass
from typing import Optional, Tuple

from squeezeroll.models.errors import SqueezeRollError


@dataclass(frozen=True)
class Selector:
    """cell: a layout cell's name (None: the single top cell).  layer: "L/D" for a layout, a layer
    name for a DXF drawing (None: the only one).  outline: the index of one outline of a drawing,
    as ``info --list`` numbers them (None: the only one).  merge: the hull of every polygon or
    outline that the other fields leave."""
    cell: Optional[str] = None
    layer: Optional[str] = None
    outline: Optional[int] = None
    merge: bool = False

    def __post_init__(self):
        if self.outline is not None and (not isinstance(self.outline, int) or self.outline < 0):
            raise SqueezeRollError(f"outline must be an index >= 0; given {self.outline!r}.")
        if self.outline is not None and self.merge:
            raise SqueezeRollError("outline and merge exclude each other: one outline, or the hull of all.")

    @property
    def given(self):
        return self.cell is not None or self.layer is not None or self.outline is not None or self.merge

    def words(self):
        """The selector as command-line options (for messages and report rows)."""
        out = []
        if self.cell is not None:
            out.append(f"--cell {self.cell}")
        if self.layer is not None:
            out.append(f"--layer {self.layer}")
        if self.outline is not None:
            out.append(f"--outline {self.outline}")
        if self.merge:
            out.append("--merge")
        return " ".join(out)


#: The selector that reads a single-part file as it is.
WHOLE_FILE = Selector()


@dataclass(frozen=True)
class PartEntry:
    """One part a file holds (``info --list``): the selector that names it, where it is (layer or
    cell/layer), its size and vertex count (part units), the centre of its bounding box."""
    selector: Selector
    where: str
    size: float
    vertices: int
    centre: Tuple[float, float]
    units: str

    def to_dict(self):
        return {"selector": self.selector.words(), "where": self.where, "size": self.size,
                "vertices": self.vertices, "centre": list(self.centre), "units": self.units}


def refuse_selector(where, select, kind):
    """For formats that hold one part: a selector is an error naming it."""
    if select.given:
        raise SqueezeRollError(f"{where}: a {kind} file holds one part; {select.words()} selects parts of layouts "
                               f"(.gds, .oas) and drawings (.dxf, .svg).")


def describe_outlines(numbered):
    """Short words for a few numbered outlines [(i, (layer, points)), ...] for an error message."""
    words = []
    for i, (layer, pts) in numbered[:6]:
        lo, hi = pts.min(axis=0), pts.max(axis=0)
        words.append(f"{i}" + (f" on {layer!r}" if layer is not None else "")
                     + f" at ({0.5 * (lo[0] + hi[0]):.4g}, {0.5 * (lo[1] + hi[1]):.4g})")
    more = len(numbered) - 6
    return "; ".join(words) + (f"; and {more} more" if more > 0 else "")
