"""Whether a closed outline crosses itself (the self-intersection test of part outlines, layout
polygons and drawn outlines).  Any length unit; the tolerance is relative to the outline's size."""
import numpy as np

#: Distance from a line, relative to the polygon's size, below which a vertex is on it.
CROSS_REL = 1e-9
#: Candidate (edge, edge) pairs tested at once.
CROSS_CHUNK = 250_000


def first_crossing(p, rel=CROSS_REL, nxt=None):
    """The first self-crossing of the closed polygon p ((k, 2), any units): (edge i, edge j, (2,)
    point near the crossing), or None.

    Edge i runs from vertex i to i+1 (cyclic), or to ``nxt[i]`` when given (several closed
    rings in one array: outline_crossing).  A crossing is two non-adjacent edges whose
    interiors cross (each edge's ends strictly on opposite sides of the other's line), or a
    vertex strictly inside an edge with its two neighbours strictly on opposite sides of that
    edge's line.  "Strictly" means farther than ``rel`` x the polygon's size: touching and
    collinear overlap (keyhole cut lines) are not crossings, and two coincident vertices are not
    tested.  Coordinates are taken relative to the bounding box's corner, so the orientation
    products carry round-off of eps x size^2 only.  "First" is the smallest (i, j).

    Only pairs of edges whose bounding boxes (grown by the tolerance) overlap are tested: the
    edges sorted by their smallest x, each against those that start before it ends (a sweep
    along x), then the y extents compared; about O(k log k) for a part's outline.
    """
    p = np.asarray(p, dtype=float)
    origin = p.min(axis=0)
    p = p - origin
    k = len(p)
    nxt = (np.arange(k) + 1) % k if nxt is None else np.asarray(nxt, dtype=int)
    if k < 4:
        return None
    size = float(np.hypot(*np.ptp(p, axis=0)))
    tol = rel * size
    a, b = p, p[nxt]
    lo, hi = np.minimum(a, b) - tol, np.maximum(a, b) + tol
    order = np.argsort(lo[:, 0], kind="stable")
    xlo = lo[order, 0]
    # For the r-th edge along x: the later ones (in that order) that start before it ends.
    reach = np.searchsorted(xlo, hi[order, 0], side="right")
    count = np.maximum(reach - np.arange(k) - 1, 0)
    best = None
    starts = np.concatenate([[0], np.cumsum(count)])
    r0 = 0
    while r0 < k:  # rows r0..r1-1 hold at most CROSS_CHUNK candidate pairs (one row may hold more)
        r1 = max(r0 + 1, int(np.searchsorted(starts, starts[r0] + CROSS_CHUNK, side="right")) - 1)
        r1 = min(r1, k)
        rows = np.repeat(np.arange(r0, r1), count[r0:r1])
        cols = rows + 1 + (np.arange(len(rows)) - np.repeat(starts[r0:r1] - starts[r0], count[r0:r1]))
        i, j = order[rows], order[cols]
        keep = (lo[i, 1] <= hi[j, 1]) & (lo[j, 1] <= hi[i, 1])
        i, j = i[keep], j[keep]
        for u, v in ((i, j), (j, i)):  # the vertex test is one-sided: both orders
            hit = _crossings(p, nxt, u, v, tol)
            if hit is not None and (best is None or hit[:2] < best[:2]):
                best = hit
        r0 = r1
    if best is None:
        return None
    i, j, x = best
    return i, j, x + origin


def _crossings(p, nxt, i, j, tol):
    """The smallest (i, j, point) among the pairs (edge i[m], edge j[m]) that cross, or None."""
    a, b = p, p[nxt]
    prv = np.empty_like(nxt)
    prv[nxt] = np.arange(len(nxt))
    d = b - a
    length = np.maximum(np.hypot(d[:, 0], d[:, 1]), tol)

    def side(e, q):  # sign of point(s) q against edge e's line, 0 within tol
        c = (d[e, 0] * (q[:, 1] - a[e, 1]) - d[e, 1] * (q[:, 0] - a[e, 0])) / length[e]
        return np.where(np.abs(c) <= tol, 0, np.sign(c))

    s_a, s_b = side(i, a[j]), side(i, b[j])       # ends of edge j against edge i's line
    t_a, t_b = side(j, a[i]), side(j, b[i])       # ends of edge i against edge j's line
    apart = (j != i) & (j != nxt[i]) & (i != nxt[j])
    proper = apart & (s_a * s_b < 0) & (t_a * t_b < 0)
    # Vertex j strictly inside edge i, its neighbours strictly on opposite sides.
    along = (d[i, 0] * (a[j, 0] - a[i, 0]) + d[i, 1] * (a[j, 1] - a[i, 1])) / length[i]
    inside = (s_a == 0) & (along > tol) & (along < length[i] - tol) & (j != i) & (j != nxt[i])
    through = inside & (side(i, p[prv[j]]) * side(i, p[nxt[j]]) < 0)
    hit = np.flatnonzero(proper | through)
    if not len(hit):
        return None
    m = hit[np.lexsort((j[hit], i[hit]))[0]]
    ii, jj = int(i[m]), int(j[m])
    x = p[jj] if through[m] else _meet(a[ii], b[ii], a[jj], b[jj])
    return ii, jj, x


def outline_crossing(rings, rel=CROSS_REL):
    """The first crossing among closed rings (a list of (k_r, 2) arrays, one length unit), a ring
    with itself or with another: ((ring, edge), (ring, edge), (2,) point) or None.  Edge e of a
    ring runs from its vertex e to e + 1 (cyclic); the tolerance is relative to all the rings'
    size (first_crossing)."""
    sizes = [len(r) for r in rings]
    first = np.concatenate([[0], np.cumsum(sizes)])
    nxt = np.concatenate([np.roll(np.arange(f, f + n), -1) for f, n in zip(first, sizes)])
    hit = first_crossing(np.concatenate(rings), rel, nxt=nxt)
    if hit is None:
        return None
    i, j, x = hit
    ri, rj = (int(np.searchsorted(first, e, side="right")) - 1 for e in (i, j))
    return (ri, i - int(first[ri])), (rj, j - int(first[rj])), x


def _meet(a, b, c, e):
    """The crossing point of segments a-b and c-e (known to cross)."""
    d1, d2 = b - a, e - c
    den = d1[0] * d2[1] - d1[1] * d2[0]
    t = ((c[0] - a[0]) * d2[1] - (c[1] - a[1]) * d2[0]) / den
    return a + t * d1
