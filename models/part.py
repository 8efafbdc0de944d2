"""A prism part as a value: its outline, convex hull, units, thickness and density, validated.

The outline is what the part is: one or more closed rings of its vertices (``ring_sizes``: the
vertices are the rings one after another; a ring inside an odd number of others is a hole).  Its
area, centre of mass and inertia come from the outline (models/mass.py); the contacts with the
jaws from the convex hull (models/hull.py).  An outline that crosses itself (or rings that cross
each other) is an error naming the crossing edges.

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
from squeezeroll.models.formats.outline import outline_crossing
from squeezeroll.models.hull import REL_TOL, bbox_diagonal, brief_list, convex_hull, signed_area
from squeezeroll.models.mass import orient_by_nesting, outline_moments
from squeezeroll.models.units import canonical_unit, metres_per

#: Default density, kg/m^3 (single-crystal silicon).
DEFAULT_DENSITY_KG_M3 = 2329.0
#: Default thickness as a fraction of the hull's bounding-box diagonal.
DEFAULT_THICKNESS_FRACTION = 0.1
#: Sizes (bounding-box extent, metres) of the parts the tool is made for; outside, a note asks
#: whether the units are right.
MICRO_PART_M = (1e-7, 0.1)


@dataclass(frozen=True)
class Part:
    """A prism part.

    vertices: (N, 2) array, part units, part frame, as given in the file.
    hull: (n, 2) array, part units, part frame: the cleaned convex hull (docs/conventions.md order).
    hull_index: (n,) index of each hull vertex in ``vertices``.
    thickness: extrusion depth, part units.  density_kg_m3: kg/m^3.
    notes: what loading changed (dropped vertices, reordering, defaults used).
    ring_sizes: the vertices of each ring of the outline, in order ((N,): one polygon).
    rings: per ring, the indices into ``vertices`` that trace it with the material to the left
    (counter-clockwise outer boundaries, clockwise holes), repeated vertices dropped.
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
    ring_sizes: tuple = None
    rings: tuple = None

    @property
    def outline(self):
        """The outline's rings: a list of (k, 2) arrays, part units, part frame, material to the left."""
        return [self.vertices[r] for r in self.rings]

    @property
    def moments(self):
        """models.mass.PolygonMoments of the outline (part units): area, centroid, second moments."""
        return outline_moments(self.outline)

    @property
    def area(self):
        """The part's own area (holes out), part units^2."""
        return self.moments.area

    @property
    def hull_area(self):
        """The convex hull's area, part units^2."""
        return signed_area(self.hull)

    @property
    def n(self):
        """Number of hull vertices (= edges)."""
        return len(self.hull)

    @property
    def sha256(self):
        """Fingerprint of the geometry: sha256 of the canonical JSON of units and input vertices (and
        ring sizes, when the outline has several rings: geometry_text)."""
        return hashlib.sha256(geometry_text(self.units, self.vertices.tolist(), self.ring_sizes).encode()).hexdigest()

    def to_dict(self):
        """The JSON part-file form (input vertices and rings, not the hull)."""
        return {"name": self.name, "units": self.units, "vertices": self.vertices.tolist(),
                **({"rings": list(self.ring_sizes)} if len(self.ring_sizes) > 1 else {}),
                "thickness": self.thickness, "density": self.density_kg_m3}

    def with_vertices(self, vertices, *, name=None):
        """A copy with new input vertices, one polygon (same units, thickness, density)."""
        return make_part(vertices, units=self.units, name=name or self.name, thickness=self.thickness,
                         density=self.density_kg_m3, where=self.source or self.name)


def geometry_text(units, vertices, ring_sizes):
    """The canonical JSON a part's sha256 is taken of: units and vertices (lists of [x, y]), and the
    ring sizes when the outline has more than one ring."""
    data = {"units": units, "vertices": vertices}
    if ring_sizes is not None and len(ring_sizes) > 1:
        data["rings"] = list(ring_sizes)
    return json.dumps(data, separators=(",", ":"))


def make_part(vertices, *, units, name="part", thickness=None, density=None, where="part", rings=None):
    """Validate and build a Part.  rings: the number of vertices in each ring of the outline, the
    vertices being the rings one after another (None: one polygon).  Raises SqueezeRollError
    with a one-line message."""
    units = canonical_unit(units, where=where)
    hull = convex_hull(vertices, where=where)
    p = np.asarray(vertices, dtype=float)
    ring_sizes, ring_index, ring_notes = _outline(p, rings, units, where)
    notes = list(hull.notes) + ring_notes + _size_notes(p, units)
    if thickness is None:
        thickness = DEFAULT_THICKNESS_FRACTION * bbox_diagonal(hull.vertices)
        notes.append(f"thickness not given: using {thickness:.6g} {units} "
                     f"({DEFAULT_THICKNESS_FRACTION:g} x the bounding-box diagonal)")
    thickness = _positive(thickness, "thickness", where)
    if density is None:
        density = DEFAULT_DENSITY_KG_M3
    density = _positive(density, "density", where)
    return Part(name=str(name), units=units, vertices=p, hull=hull.vertices, thickness=thickness,
                density_kg_m3=density, hull_index=hull.input_index, source=where, notes=notes,
                ring_sizes=ring_sizes, rings=ring_index)


def _outline(p, rings, units, where):
    """(ring sizes, oriented rings as index arrays, notes) of the vertices p ((N, 2)) read as the
    rings ``rings`` (sizes; None: one ring).  Refuses rings that cross or have no area."""
    if rings is None:
        rings = (len(p),)
    sizes = _ring_sizes(rings, len(p), where)
    tol = REL_TOL * bbox_diagonal(p)
    starts = np.concatenate([[0], np.cumsum(sizes)[:-1]])
    index = []
    for first, k in zip(starts, sizes):
        idx = np.arange(first, first + k)
        step = np.hypot(*(p[idx] - p[np.roll(idx, 1)]).T)
        idx = idx[step > tol] if (step > tol).any() else idx[:1]  # repeated vertices (a closing copy too)
        index.append(idx)
    hit = outline_crossing([p[idx] for idx in index]) if min(map(len, index)) >= 3 else None
    if hit is not None:
        (ra, ea), (rb, eb), x = hit
        a, b = index[ra], index[rb]

        def edge(idx, e):
            return f"vertex {idx[e]} to {idx[(e + 1) % len(idx)]}"
        edges = f"the edges from {edge(a, ea)} and from {edge(b, eb)} cross near ({x[0]:.6g}, {x[1]:.6g}) {units}"
        if ra != rb:
            raise SqueezeRollError(f"{where}: rings {ra} and {rb} of the outline cross ({edges}); outlines that "
                                   f"overlap would count the overlap twice in the part's mass: draw them as one.")
        raise SqueezeRollError(f"{where}: the outline crosses itself{'' if len(sizes) == 1 else f' (ring {ra})'}: "
                               f"{edges}; a part outline must be a simple polygon, its vertices in order around it.")
    for r, idx in enumerate(index):
        what = "the outline" if len(sizes) == 1 else f"ring {r} of the outline"
        if len(idx) < 3 or abs(signed_area(p[idx] - p[idx].min(axis=0))) <= tol * bbox_diagonal(p[idx]):
            raise SqueezeRollError(f"{where}: {what} has no area ({len(idx)} distinct vertices in order); a part "
                                   f"outline needs area.")
    turned, holes = orient_by_nesting([p[idx] for idx in index], tol)
    index = [idx if np.array_equal(p[idx], t) else idx[::-1] for idx, t in zip(index, turned)]
    notes = []
    if any(holes):
        notes.append(f"the outline has {sum(holes)} hole(s): ring {brief_list([r for r, h in enumerate(holes) if h])}, "
                     f"inside an odd number of other rings")
    return tuple(int(k) for k in sizes), tuple(index), notes


def _ring_sizes(rings, n, where):
    try:
        sizes = [int(k) for k in rings]
        ok = all(k == r and not isinstance(r, bool) for k, r in zip(sizes, rings))
    except (TypeError, ValueError):
        ok = False
    if not ok or not sizes or any(k < 3 for k in sizes) or sum(sizes) != n:
        raise SqueezeRollError(f"{where}: 'rings' must be the number of vertices in each ring of the outline (whole "
                               f"numbers of at least 3, adding up to the {n} vertices); given {rings!r}.")
    return sizes


def _size_notes(p, units):
    """A note when the part's size (largest bounding-box extent) is outside MICRO_PART_M."""
    extent_m = float(np.ptp(p, axis=0).max()) * metres_per(units)
    lo, hi = MICRO_PART_M
    if lo <= extent_m <= hi:
        return []
    return [f"the part is {extent_m:.3g} m across, outside the {lo * 1e6:g} um to {hi * 100:g} cm of the parts this "
            f"tool is made for: are its units ({units}) right?"]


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


