"""Roll sets (docs/conventions.md): the paper's finite set and the exact cells of all roll functions.

Positions along the roll are translation coordinates ``X = F(theta)`` (part units, see
mechanics.py); a roll by x from X lands at X + x.  A *threshold* of X is a translation at
which X + x is a maximum of d; the outcome of a roll is constant between consecutive
thresholds, so a roll map acting on a set of orientations is constant on the *cells* cut
by the union of their thresholds.
"""
import math
from dataclasses import dataclass

import numpy as np

#: Thresholds closer than this fraction of X_rev are one (pi twins and symmetric copies
#: coincide up to rounding; a sliver cell between them would split a symmetric set).
MERGE_REL_TOL = 1e-9
#: Round-off of translation coordinates, as a fraction of X_rev: F values are sums of a few
#: closed-form terms no larger than a few X_rev, so they carry errors near 1e-15 X_rev.
ROUNDING_REL = 1e-12


def merged_thresholds(mech, T):
    """Sorted distinct values of the threshold array T, merging those within MERGE_REL_TOL x X_rev."""
    t = np.sort(np.ravel(T))
    keep = np.concatenate([[True], np.diff(t) > MERGE_REL_TOL * mech.X_rev])
    return t[keep]


def threshold_matrix(mech, X, lo, hi):
    """Thresholds of every F value in ``X`` (array (P,), F units) covering [lo, hi].

    Returns a (P, Q) array, each row sorted, with at least every threshold in [lo, hi] and
    the nearest one beyond each end (entries outside may be present).
    """
    return threshold_window(mech, X, lo, hi)[0]


def threshold_window(mech, X, lo, hi):
    """``(T, base)``: the threshold matrix and the lifted basin index just below its first column.

    Row p of T is ``lifted - X[p]`` for one common sorted array of lifted maxima, so a roll
    by x from X[p] lands in basin ``base + #(T[p] <= x)``.
    """
    X = np.asarray(X, dtype=float)
    q0 = math.floor((float(X.min()) + lo - mech.max_F[0]) / mech.X_rev)
    q1 = math.floor((float(X.max()) + hi - mech.max_F[0]) / mech.X_rev) + 1
    lifted = (mech.max_F[None, :] + mech.X_rev * np.arange(q0, q1 + 1)[:, None]).ravel()
    below = mech.max_F[-1] + mech.X_rev * (q0 - 1)  # the maximum just before lifted[0]
    base = int(mech.basin(np.array([0.5 * (below + lifted[0])]))[0])
    return lifted[None, :] - X[:, None], base


@dataclass(frozen=True)
class Cells:
    """Cells of roll translations within a stroke, for one set of F values.

    lo, hi: (C,) cell ends, part units (thresholds; the outermost may lie beyond the stroke).
    x: (C,) the safest translation in each cell (its middle, kept within the stroke).
    margin: (C,) distance from x to the nearer cell end, part units.
    """
    lo: np.ndarray
    hi: np.ndarray
    x: np.ndarray
    margin: np.ndarray


def exact_cells(mech, X, stroke):
    """Every cell of [-stroke, stroke] cut by the thresholds of the F values X, the identity cell
    (the one holding x = 0) left out."""
    return cells_of_thresholds(mech, threshold_matrix(mech, X, -stroke, stroke), stroke)


def cells_of_thresholds(mech, T, stroke):
    """Cells of [-stroke, stroke] cut by the thresholds T (any shape, covering one beyond each end)."""
    t = merged_thresholds(mech, T)
    lo, hi = t[:-1], t[1:]
    keep = (hi > -stroke) & (lo < stroke) & ~((lo < 0) & (hi > 0))
    lo, hi = lo[keep], hi[keep]
    x = np.clip(0.5 * (lo + hi), -stroke, stroke)
    return Cells(lo=lo, hi=hi, x=x, margin=np.minimum(x - lo, hi - x))


def usable_cells(lo, hi, min_margin, window):
    """Which cells (lo, hi) (arrays, part units) hold a roll with |x| <= window that keeps at
    least min_margin (part units) from both ends.  Decided on the cell's width and ends, never
    on a margin recomputed from a placed x (whose round-off grows with |x|, not with the margin)."""
    if min_margin <= 0:
        return (hi > lo) & (hi > -window) & (lo < window)
    return (hi - lo >= 2 * min_margin) & (hi - min_margin >= -window) & (lo + min_margin <= window)


def keeps_margin(gap, min_margin, x_rev):
    """Which measured distances to the nearest threshold (array, part units) keep a required
    margin: at least min_margin less the round-off of F (ROUNDING_REL x X_rev), or, with no
    margin required, off the threshold."""
    return gap >= min_margin - ROUNDING_REL * x_rev if min_margin > 0 else gap > 0


def first_thresholds(mech, X):
    """First and second thresholds of each F value in each direction: (P, 4) array
    [second negative, first negative, first positive, second positive], part units."""
    T = threshold_matrix(mech, X, -2 * mech.X_rev, 2 * mech.X_rev)
    rows = []
    for row in T:
        neg, pos = row[row < 0], row[row > 0]
        rows.append([neg[-2], neg[-1], pos[0], pos[1]])
    return np.array(rows)


def paper_roll_set(mech):
    """The paper's finite roll set: midpoints between consecutive first-two thresholds (both
    directions) of every edge orientation, the identity midpoint left out.  Sorted, part units."""
    t = merged_thresholds(mech, first_thresholds(mech, mech.edge_F))
    mid = 0.5 * (t[:-1] + t[1:])
    identity = (t[:-1] < 0) & (t[1:] > 0)
    return mid[~identity]


def gaps_to_maxima(mech, Y):
    """(below, above): distances (F units) from each F value in the array Y to the nearest
    lifted maximum of d at or below it and above it."""
    Y = np.asarray(Y, dtype=float)
    q = np.floor((Y - mech.max_F[0]) / mech.X_rev)
    r = Y - q * mech.X_rev
    i = np.clip(np.searchsorted(mech.max_F, r, side="right"), 1, mech.num_states)
    above = np.where(i < mech.num_states, mech.max_F[np.minimum(i, mech.num_states - 1)], mech.max_F[0] + mech.X_rev)
    return r - mech.max_F[i - 1], above - r


def distance_to_maxima(mech, Y):
    """Distance (F units) from each F value in the array Y to the nearest lifted maximum of d."""
    below, above = gaps_to_maxima(mech, Y)
    return np.minimum(below, above)


def threshold_gaps(mech, X, x):
    """(below, above): for each translation in ``x``, the distance down to the nearest threshold
    of any F value in X and up to the nearest one (the cell of the set that holds x)."""
    x = np.atleast_1d(np.asarray(x, dtype=float))
    below, above = gaps_to_maxima(mech, np.asarray(X, dtype=float)[None, :] + x[:, None])
    return below.min(axis=1), above.min(axis=1)


def margin_to_thresholds(mech, X, x):
    """Distance from each translation in ``x`` to the nearest threshold of any F value in X.

    A threshold of X_p is where X_p + x meets a maximum of d, so this is the distance from
    each X_p + x to the nearest (lifted) maximum, minimised over p.  O(len(x) len(X) log num_states).
    """
    x = np.atleast_1d(np.asarray(x, dtype=float))
    return distance_to_maxima(mech, np.asarray(X, dtype=float)[None, :] + x[:, None]).min(axis=1)


def distinct_roll_maps(mech, stroke):
    """The complete set of distinct roll functions on the states within [-stroke, stroke].

    Returns a list of (x, lo, hi, image) with image a (num_states,) array of state ids, one entry per
    distinct map (the first cell that gives it; x is that cell's safest translation), the
    identity left out.
    """
    cells = exact_cells(mech, mech.state_F, stroke)
    images = np.mod(mech.basin(mech.state_F[:, None] + cells.x[None, :]), mech.num_states).T
    _, first = np.unique(images, axis=0, return_index=True)
    ident = np.arange(mech.num_states)
    return [(float(cells.x[i]), float(cells.lo[i]), float(cells.hi[i]), images[i])
            for i in sorted(first) if not np.array_equal(images[i], ident)]
