"""Whether a closed outline crosses itself (the self-intersection test of layout polygons and of
drawn outlines).  Any length unit; the tolerance is relative to the outline's size."""
import numpy as np

#: Distance from a line, relative to the polygon's size, below which a vertex is on it.
CROSS_REL = 1e-9
#: Candidate (edge, edge) pairs tested at once.
CROSS_CHUNK = 250_000


def first_crossing(p, rel=CROSS_REL):
    """The first self-crossing of the closed polygon p ((k, 2), any units): (edge i, edge j, (2,)
    point near the crossing), or None.

    Edge i runs from vertex i to i+1 (cyclic).  A crossing is two non-adjacent edges whose
    interiors cross (each edge's ends strictly on opposite sides of the other's line), or a
    vertex strictly inside an edge with its two neighbours strictly on opposite sides of that
    edge's line.  "Strictly" means farther than ``rel`` x the polygon's size: touching and
    collinear overlap (keyhole cut lines) are not crossings, and two coincident vertices are not
    tested.  Coordinates are taken relative to the bounding box's corner, so the orientation
    products carry round-off of eps x size^2 only.  O(k^2) work in numpy chunks.
    """
    p = np.asarray(p, dtype=float)
    origin = p.min(axis=0)
    p = p - origin
    k = len(p)
    size = float(np.hypot(*np.ptp(p, axis=0)))
    tol = rel * size
    a, b = p, np.roll(p, -1, axis=0)
    d = b - a
    length = np.hypot(d[:, 0], d[:, 1])
    prev, nxt = np.roll(p, 1, axis=0), np.roll(p, -1, axis=0)
    rows = max(1, CROSS_CHUNK // max(k, 1))
    jj = np.arange(k)
    for start in range(0, k, rows):
        ii = np.arange(start, min(k, start + rows))
        di, ai, li = d[ii][:, None, :], a[ii][:, None, :], np.maximum(length[ii], tol)[:, None]

        def side(q):  # sign of (point q relative to edge i's line), 0 within tol; shape (rows, k)
            c = (di[..., 0] * (q[None, :, 1] - ai[..., 1]) - di[..., 1] * (q[None, :, 0] - ai[..., 0])) / li
            return np.where(np.abs(c) <= tol, 0, np.sign(c))

        s_a, s_b = side(a), side(b)            # ends of edge j against edge i's line
        # Edge j's line against edge i's ends: the same products with i and j swapped.
        dj, aj, lj = d[None, :, :], a[None, :, :], np.maximum(length, tol)[None, :]
        ci_a = (dj[..., 0] * (a[ii][:, None, 1] - aj[..., 1]) - dj[..., 1] * (a[ii][:, None, 0] - aj[..., 0])) / lj
        ci_b = (dj[..., 0] * (b[ii][:, None, 1] - aj[..., 1]) - dj[..., 1] * (b[ii][:, None, 0] - aj[..., 0])) / lj
        t_a = np.where(np.abs(ci_a) <= tol, 0, np.sign(ci_a))
        t_b = np.where(np.abs(ci_b) <= tol, 0, np.sign(ci_b))
        gap = (jj[None, :] - ii[:, None]) % k
        apart = (gap >= 2) & (gap <= k - 2)
        proper = apart & (s_a * s_b < 0) & (t_a * t_b < 0)
        # Vertex j strictly inside edge i, its neighbours strictly on opposite sides.
        along = (di[..., 0] * (a[None, :, 0] - ai[..., 0]) + di[..., 1] * (a[None, :, 1] - ai[..., 1])) / li
        inside = (s_a == 0) & (along > tol) & (along < li - tol) & (gap != 0) & (gap != 1)
        through = inside & (side(prev) * side(nxt) < 0)
        hit = proper | through
        if hit.any():
            r, j = np.argwhere(hit)[0]
            i = int(ii[r])
            x = p[j] if through[r, j] else _meet(a[i], b[i], a[j], b[j])
            return i, int(j), x + origin
    return None


def _meet(a, b, c, e):
    """The crossing point of segments a-b and c-e (known to cross)."""
    d1, d2 = b - a, e - c
    den = d1[0] * d2[1] - d1[1] * d2[0]
    t = ((c[0] - a[0]) * d2[1] - (c[1] - a[1]) * d2[0]) / den
    return a + t * d1
