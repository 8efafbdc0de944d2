"""A prism part as a value: its outline, convex hull, units, thickness and density, validated.

``thickness`` is in part units (default one tenth of the hull's bounding-box diagonal, a thin
MEMS plate), ``density`` in kg/m^3 (default 2329, silicon).  Part files are read by
models/formats/part_files.py.
"""
import hashlib
import json
import math
from dataclasses import dataclass, field

import numpy as np

from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.hull import bbox_diagonal, convex_hull
from squeezeroll.models.units import canonical_unit

#: Default density, kg/m^3 (single-crystal silicon).
DEFAULT_DENSITY_KG_M3 = 2329.0
#: Default thickness as a fraction of the hull's bounding-box diagonal.
DEFAULT_THICKNESS_FRACTION = 0.1


@dataclass(frozen=True)
class Part:
    """A prism part.

    vertices: (N, 2) array, part units, part frame, as given in the file.
    hull: (n, 2) array, part units, part frame: the cleaned convex hull (docs/conventions.md order).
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


