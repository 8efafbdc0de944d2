"""Mass properties of a part's outline: area moments of polygons with holes, in closed form.

A part's outline is one or more closed rings in the part frame (part units): the material lies
to the left of each ring, so outer boundaries run counter-clockwise and holes clockwise, and the
moments of the outline are the sums of its rings' signed moments (Green's theorem).  The
contacts come from the convex hull (models/hull.py); the area, centre of mass and inertia come
from here.
"""
from dataclasses import dataclass

import numpy as np

from squeezeroll.models.hull import signed_area


@dataclass(frozen=True)
class PolygonMoments:
    """Area moments of a region about its frame's origin (polygon units).

    area: int dA.  centroid: (2,) int (x, y) dA / area.  Sxx, Syy, Sxy: int x^2, y^2, x y dA.
    """
    area: float
    centroid: np.ndarray
    Sxx: float
    Syy: float
    Sxy: float


def _ring_sums(poly):
    """(2 A, 6 A cx, 6 A cy, 12 Sxx, 12 Syy, 24 Sxy) of one ring, signed by its orientation."""
    p = np.asarray(poly, dtype=float)
    x0, y0 = p[:, 0], p[:, 1]
    x1, y1 = np.roll(x0, -1), np.roll(y0, -1)
    c = x0 * y1 - x1 * y0
    return np.array([c.sum(), ((x0 + x1) * c).sum(), ((y0 + y1) * c).sum(),
                     ((x0 * x0 + x0 * x1 + x1 * x1) * c).sum(), ((y0 * y0 + y0 * y1 + y1 * y1) * c).sum(),
                     ((x0 * y1 + 2.0 * x0 * y0 + 2.0 * x1 * y1 + x1 * y0) * c).sum()])


def outline_moments(rings):
    """Closed-form area moments of the region the rings bound (a list of (k, 2) arrays, material
    to the left of each: counter-clockwise outer boundaries, clockwise holes)."""
    two_a, ax, ay, xx, yy, xy = sum(_ring_sums(r) for r in rings)
    area = 0.5 * two_a
    return PolygonMoments(float(area), np.array([ax / (6.0 * area), ay / (6.0 * area)]), float(xx / 12.0),
                          float(yy / 12.0), float(xy / 24.0))


def polygon_moments(poly):
    """Closed-form area moments of a simple polygon ((n, 2), counter-clockwise; a clockwise one
    gives a negative area)."""
    return outline_moments([poly])


def nesting_depths(rings, tol):
    """For each ring (a list of (k, 2) arrays that do not cross), how many of the others enclose
    it: a point of it off their boundaries (farther than ``tol``) tested by ray casting."""
    depth = []
    for r, ring in enumerate(rings):
        n = 0
        for s, other in enumerate(rings):
            if s != r and _encloses(other, ring, tol):
                n += 1
        depth.append(n)
    return depth


def orient_by_nesting(rings, tol):
    """The rings turned so that the material lies to their left by the even-odd rule: a ring
    inside an even number of others bounds material (counter-clockwise), inside an odd number
    a hole (clockwise).  Returns (rings, is_hole list)."""
    depth = nesting_depths(rings, tol)
    out, holes = [], []
    for ring, d in zip(rings, depth):
        hole = d % 2 == 1
        ccw = signed_area(np.asarray(ring, dtype=float)) > 0
        out.append(ring if ccw != hole else ring[::-1])
        holes.append(hole)
    return out, holes


def _encloses(outer, ring, tol):
    """Whether ``outer`` encloses ``ring`` (no crossing between them): the first vertex of ring
    off outer's boundary is inside it."""
    a = np.asarray(outer, dtype=float)
    b = np.roll(a, -1, axis=0)
    d = b - a
    length = np.maximum(np.hypot(d[:, 0], d[:, 1]), tol)
    for q in np.asarray(ring, dtype=float):
        t = np.clip(((q - a) * d).sum(axis=1) / (length * length), 0.0, 1.0)
        if np.hypot(*(a + t[:, None] * d - q).T).min() <= tol:
            continue  # on the boundary: try the next vertex
        cross = (a[:, 1] > q[1]) != (b[:, 1] > q[1])
        x_at = a[cross, 0] + (q[1] - a[cross, 1]) * d[cross, 0] / d[cross, 1]
        return bool(np.count_nonzero(x_at > q[0]) % 2)
    return False  # every vertex on the boundary: the same ring traced again, not enclosed
