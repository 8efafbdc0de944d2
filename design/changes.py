"""Changes to a drawing where the gripper sees it, the convex hull, each a one-parameter family.

A family is a kind and a place; its ``size`` (part units) is the free parameter:

- ``chamfer`` of hull vertex i: the corner is cut along the two drawn edges that meet there,
  ``size`` from the vertex on each (the cut is the new edge).
- ``tab`` on hull edge e: a rectangle ``min_feature`` wide, centred on the edge's midpoint,
  standing ``size`` out along the edge's outward normal (its two outer corners become hull
  vertices).
- ``move`` of hull vertex i: the vertex moved by ``size`` along the line of edge i-1 (``out``
  lengthens that edge, ``in`` shortens it) or of edge i.

Each family touches hull edges (``touches``), which ``--keep`` protects.  Applied, a change
gives the drawing's new vertices, snapped to the drawing's grid; ``area_change`` is the area of
the symmetric difference between the old and new drawings (gdstk's boolean), part units^2.
"""
import math
from dataclasses import dataclass

import numpy as np

from squeezeroll.models.formats.outline import first_crossing
from squeezeroll.models.hull import signed_area
from squeezeroll.models.symmetry import hull_symmetry_order

KINDS = ("chamfer", "tab", "move")
#: The grids the drawing's coordinates are tested against, as 10**-k part units: from the
#: coarsest (a drawing in whole units is still taken on the 1e-3 grid write_gds keeps) to the finest.
GRID_DIGITS = (3, 9)
#: area_change: gdstk's boolean works on integers of this fraction of the drawing's size.
AREA_PRECISION_REL = 1e-9
#: A coordinate within this many grid steps of a grid point is on it.
ON_GRID_STEPS = 1e-6


@dataclass(frozen=True)
class Family:
    """One place for a change: kind (of KINDS), index (hull vertex for chamfer and move, hull
    edge for tab), line ('edge i-1' or 'edge i': the line a move follows), sign (+1 out, -1 in)."""
    kind: str
    index: int
    line: int = 0
    sign: int = 1

    def where(self, n):
        """The place in words (hull numbering of ``info``; n hull vertices)."""
        if self.kind == "tab":
            return f"hull edge {self.index}"
        if self.kind == "chamfer":
            return f"hull vertex {self.index}"
        edge = (self.index - 1) % n if self.line == 0 else self.index
        return f"hull vertex {self.index}, {'out' if self.sign > 0 else 'in'} along hull edge {edge}"

    def touches(self, n):
        """The hull edges the change alters (n hull vertices)."""
        return (self.index,) if self.kind == "tab" else ((self.index - 1) % n, self.index)


@dataclass(frozen=True)
class Change:
    """A Family at a size (part units)."""
    family: Family
    size: float

    def to_dict(self, n):
        return {"kind": self.family.kind, "where": self.family.where(n), "size": float(self.size)}


def drawing_grid(vertices):
    """The drawing's grid step (part units): the coarsest 10**-k, k in GRID_DIGITS, that every
    coordinate lies on; None when none does."""
    v = np.asarray(vertices, dtype=float)
    for k in range(GRID_DIGITS[0], GRID_DIGITS[1] + 1):
        scaled = v * 10.0 ** k
        if np.abs(scaled - np.round(scaled)).max() <= ON_GRID_STEPS:
            return 10.0 ** -k
    return None


def snap(points, grid):
    """``points`` rounded to the grid (unchanged when grid is None)."""
    return points if grid is None else np.round(np.asarray(points) / grid) * grid


def _unit(v):
    return v / math.hypot(*v)


def _insert(P, j, points):
    return np.vstack([P[:j + 1], points, P[j + 1:]])


def apply_change(part, change, grid, tab_width):
    """(N', 2) the drawing's vertices after ``change`` (part units, part frame), snapped to
    ``grid``; a tab is ``tab_width`` (part units) wide at its base.  None when the change does not fit (its cut passes the neighbouring vertex, or the
    tab's edge is not a drawn edge)."""
    P = np.asarray(part.vertices, dtype=float)
    N, n, f, s = len(P), part.n, change.family, float(change.size)
    if f.kind == "tab":
        j0, j1 = int(part.hull_index[f.index]), int(part.hull_index[(f.index + 1) % n])
        if (j0 + 1) % N != j1 and (j1 + 1) % N != j0:
            return None  # the hull edge bridges a notch: there is no drawn edge to put a tab on
        a, b = (j0, j1) if (j0 + 1) % N == j1 else (j1, j0)
        u = _unit(P[b] - P[a])
        hull = part.hull
        e = hull[(f.index + 1) % n] - hull[f.index]
        out = _unit(np.array([e[1], -e[0]]))  # the hull is counter-clockwise: outward is to the right
        mid, half = 0.5 * (P[a] + P[b]), 0.5 * tab_width
        lo, hi = mid - half * u, mid + half * u
        return _insert(P, a, snap(np.array([lo, lo + s * out, hi + s * out, hi]), grid))
    j = int(part.hull_index[f.index])
    v = P[j]
    if f.kind == "chamfer":
        prev, nxt = P[j - 1], P[(j + 1) % N]
        if s >= min(math.hypot(*(prev - v)), math.hypot(*(nxt - v))):
            return None
        cut = snap(np.array([v + s * _unit(prev - v), v + s * _unit(nxt - v)]), grid)
        return np.vstack([P[:j], cut, P[j + 1:]])
    hull = part.hull
    other = hull[(f.index - 1) % n] if f.line == 0 else hull[(f.index + 1) % n]
    moved = P.copy()
    moved[j] = snap(v + f.sign * s * _unit(v - other), grid)
    return moved


def families(part, keep=()):
    """Every Family of ``part`` that leaves the hull edges ``keep`` untouched.  When the drawing is
    its own hull and nothing is kept, one place of each orbit of the hull's k-fold symmetry stands
    for all k (the others give the same part turned)."""
    n = part.n
    k = hull_symmetry_order(part.hull) if len(part.vertices) == n and not keep else 1
    out = []
    for i in range(n // k if n % k == 0 else n):
        out += [Family("chamfer", i), Family("tab", i)]
        out += [Family("move", i, line, sign) for line in (0, 1) for sign in (1, -1)]
    kept = set(keep)
    return [f for f in out if not kept.intersection(f.touches(n))]


def too_small(old, new, min_feature):
    """Why the drawing ``new`` ((N', 2), part units) breaks the minimum feature against ``old``,
    or None: every edge it has that ``old`` has not is at least ``min_feature`` long, and it does
    not cross itself."""
    old_edges = {tuple(map(tuple, e)) for e in zip(old, np.roll(old, -1, axis=0))}
    for a, b in zip(new, np.roll(new, -1, axis=0)):
        if (tuple(a), tuple(b)) not in old_edges and math.hypot(*(b - a)) < min_feature:
            return f"an edge {math.hypot(*(b - a)):.3g} long, under the minimum feature {min_feature:g}"
    if first_crossing(new) is not None:
        return "the outline would cross itself"
    return None


def area_change(old, new):
    """Area of the symmetric difference of the drawings ``old`` and ``new`` ((N, 2) arrays, part
    units), part units^2."""
    import gdstk

    from squeezeroll.models.hull import bbox_diagonal

    precision = AREA_PRECISION_REL * bbox_diagonal(old)  # gdstk's default (1e-3) is coarser than a micro-part's change
    return float(sum(p.area() for p in gdstk.boolean(gdstk.Polygon(old), gdstk.Polygon(new), "xor",
                                                     precision=precision)))


def drawing_area(vertices):
    """Area of the drawing (part units^2)."""
    return abs(signed_area(np.asarray(vertices, dtype=float)))
