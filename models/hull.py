"""Convex hull of a part's points, cleaned and numbered as docs/conventions.md fixes.

Only the convex hull matters to a two-jaw gripper.  The hull is computed with Qhull
(scipy), then vertices closer than ``REL_TOL`` x the part's size to a neighbour or to the
line through their neighbours are dropped.  Vertex 0 has the smallest x, then the
smallest y; vertices run counter-clockwise; edge e runs from vertex e to e+1.
"""
from dataclasses import dataclass, field

import numpy as np

from squeezeroll.models.errors import SqueezeRollError

#: Tolerance for duplicate and collinear points, relative to the part's size
#: (the diagonal of its bounding box).
REL_TOL = 1e-11
#: Part sizes (bounding-box extent, part units) the tool computes with: squares of lengths (areas,
#: inertia, norms) stay far from double-precision overflow and underflow.  Outside it, the
#: vertices belong in another unit.
SIZE_RANGE = (1e-100, 1e100)
#: Double-precision round-off of one coordinate, relative to its magnitude.
EPS = float(np.finfo(float).eps)
#: Round-off of the coordinates, relative to the part's size, beyond which its shape is not
#: resolved (a part 4.5e9 times its size from the origin).
RESOLVED_REL = 1e-6


@dataclass(frozen=True)
class HullResult:
    """The cleaned hull and what cleaning did to the input.

    vertices: (n, 2) array, part units, part frame, counter-clockwise from vertex 0.
    input_index: (n,) index of each hull vertex in the input list.
    notes: human-readable lines (dropped interior, duplicate, collinear points; reordering).
    """
    vertices: np.ndarray
    input_index: np.ndarray
    notes: list = field(default_factory=list)


def bbox_diagonal(p):
    """Size of a point set ((N, 2) array, part units): the diagonal of its bounding box (0 if empty)."""
    p = np.asarray(p, dtype=float)
    return float(np.hypot(*(p.max(axis=0) - p.min(axis=0)))) if len(p) else 0.0


def signed_area(p):
    """Signed area of the polygon p ((N, 2) array): positive when counter-clockwise."""
    x, y = p[:, 0], p[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y))


def _check_scale(p, where):
    """Refuse a point set too large or small for double precision, or too far from its origin
    for its coordinates to resolve its own shape (RESOLVED_REL of its size)."""
    extent = float(np.ptp(p, axis=0).max()) if len(p) else 0.0
    if extent == 0.0:
        return  # one point, repeated: the distinct-points check says so
    lo, hi = SIZE_RANGE
    if not lo <= extent <= hi:
        raise SqueezeRollError(f"{where}: the part is {extent:.3g} part units across, outside the {lo:g} .. {hi:g} "
                               f"this tool computes in; give its vertices in a {'larger' if extent < lo else 'smaller'} "
                               f"unit.")
    offset = float(np.abs(p).max())
    if EPS * offset > RESOLVED_REL * extent:
        raise SqueezeRollError(f"{where}: the part lies {offset:.3g} part units from the origin, {offset / extent:.3g} "
                               f"times its size: too far for its coordinates to resolve its shape; move the origin "
                               f"near the part.")


def convex_hull(points, *, where="part"):
    """Clean convex hull of ``points``.

    points: (N, 2) array-like, part units.  ``where`` names the source in error messages.
    Raises SqueezeRollError for NaN/inf, fewer than 3 distinct points, or collinear input.
    """
    p = np.asarray(points, dtype=float)
    if p.ndim != 2 or p.shape[1] != 2:
        raise SqueezeRollError(f"{where}: 'vertices' must be a list of [x, y] pairs; given shape {p.shape}.")
    bad = ~np.isfinite(p).all(axis=1)
    if bad.any():
        raise SqueezeRollError(
            f"{where}: 'vertices' must be finite numbers; vertex {int(np.flatnonzero(bad)[0])} is {p[bad][0].tolist()}.")
    _check_scale(p, where)
    size = bbox_diagonal(p)
    tol = REL_TOL * size
    notes = []
    keep = _distinct(p, tol)
    if len(keep) < len(p):
        notes.append(f"dropped {len(p) - len(keep)} duplicate point(s): input index "
                     f"{brief_list(sorted(set(range(len(p))) - set(keep.tolist())))}")
    if len(keep) < 3:
        raise SqueezeRollError(f"{where}: 'vertices' needs at least 3 distinct points; given {len(keep)}.")
    q = p[keep]
    centred = q - q.mean(axis=0)
    if np.linalg.svd(centred, compute_uv=False)[-1] <= tol * np.sqrt(len(q)):
        raise SqueezeRollError(f"{where}: 'vertices' are all collinear; a part needs area.")
    from scipy.spatial import ConvexHull, QhullError  # here: the CLI starts without scipy
    try:
        hull = ConvexHull(q)
    except QhullError as exc:  # degenerate beyond the SVD test above
        raise SqueezeRollError(f"{where}: the convex hull cannot be formed ({str(exc).splitlines()[0]}).") from None
    idx = keep[hull.vertices]  # counter-clockwise for 2-D hulls (scipy documents this)
    idx = _drop_collinear(p, idx, tol)
    interior = sorted(set(keep.tolist()) - set(idx.tolist()))
    if interior:
        notes.append(f"input is not convex or has collinear points: the contacts use its hull, dropping "
                     f"{len(interior)} input vertex index {brief_list(interior)}")
    if len(keep) >= 3 and signed_area(q) < 0:
        notes.append("input vertices were clockwise: reordered counter-clockwise")
    v = p[idx]
    start = int(np.lexsort((v[:, 1], v[:, 0]))[0])
    idx = np.roll(idx, -start)
    return HullResult(vertices=p[idx].copy(), input_index=idx, notes=notes)


def brief_list(indices, most=10):
    """A list of indices for a note, cut to its first ``most`` entries."""
    head = ", ".join(str(i) for i in indices[:most])
    return f"[{head}{', ...' if len(indices) > most else ''}]"


def _distinct(p, tol):
    """Indices of the first occurrence of each point, merging points within ``tol``."""
    from scipy.spatial import cKDTree
    drop = set()
    for i, j in cKDTree(p).query_pairs(tol):
        drop.add(max(i, j))
    return np.asarray([i for i in range(len(p)) if i not in drop], dtype=int)


def _drop_collinear(p, idx, tol):
    """Remove hull vertices within ``tol`` of the line through their two neighbours."""
    idx = np.asarray(idx, dtype=int)
    while len(idx) > 3:
        a, b, c = p[np.roll(idx, 1)], p[idx], p[np.roll(idx, -1)]
        ac, ab = c - a, b - a
        dist = np.abs(ac[:, 0] * ab[:, 1] - ac[:, 1] * ab[:, 0]) / np.maximum(np.hypot(ac[:, 0], ac[:, 1]), tol)
        flat = dist <= tol
        if not flat.any() or flat.all():
            break
        # Drop every other vertex of each run of flat ones: dropping a vertex changes the
        # test of its neighbours, so they are tested again in the next pass.
        shift = int(np.flatnonzero(~flat)[0])
        flat, idx = np.roll(flat, -shift), np.roll(idx, -shift)
        start = flat & ~np.roll(flat, 1)
        run_start = np.maximum.accumulate(np.where(start, np.arange(len(flat)), 0))
        drop = flat & ((np.arange(len(flat)) - run_start) % 2 == 0)
        idx = idx[~drop]
    return idx
