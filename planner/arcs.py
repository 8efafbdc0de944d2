"""Shortest collapse of sets of states by search over arcs of the cyclic state order.

The roll maps are monotone, degree-one circle maps on the states, and they commute with
the part's mechanical symmetry (the pi turn at least).  Work on *classes*: states modulo
that symmetry, ``mq = num_classes = num_states / g`` of them, class c represented by state c.  A roll by x sends
state s to ``basin(state_F[s] + x)`` on the lift, so an arc ``[a, a + L - 1]`` of classes goes
into the arc ``[A', B']`` with ``A' = basin(state_F[a] + x)``, ``B' = basin(state_F[a + L - 1] + x)``,
and both ends are images of the ends (Eppstein 1990, for monotone automata).

A set S collapses to one class under a plan exactly when, for one of its gaps, the arc that
is the complement of that gap collapses on the lift (the other gaps absorb the whole turn).
So ``dist(S) = min over S's gap-complement arcs of dist(arc)``: the table of arc distances
is an exact heuristic for the search over real sets (planner/search.py).
"""
import numpy as np

from squeezeroll.models.rollsets import distance_to_maxima, keeps_margin, threshold_window, usable_cells

UNREACHABLE = np.iinfo(np.int32).max
#: Cap on the number of (arc, cell) pairs evaluated at once (memory, not semantics).
CHUNK = 4_000_000


class ArcTable:
    """Distance (number of rolls) from every arc of classes to a single class.

    mech: Mechanics.  num_classes: number of classes (``mq`` in the arithmetic).  stroke: largest |x| (part units).
    probes: fixed roll translations (the paper's set), or None for every cell (exact).
    min_margin: rolls closer than this (part units) to a threshold of an end are not used.
    spread: (left, right) per class, how far a squeeze ending there may miss it (models/wells.py),
    or None.  The outcome of each end then widens to an arc, so the image of an arc is still
    the arc between its ends' outermost outcomes.
    ``dist[a, L]``: rolls that collapse arc [a, a + L - 1] (L = 1..num_classes), UNREACHABLE if none.
    Exact for min_margin = 0; with a margin it is a lower bound for real sets (their cells
    are cut by their inner states' thresholds too).
    """

    def __init__(self, mech, num_classes, stroke, probes=None, min_margin=0.0, spread=None):
        self.mech, self.num_classes, self.stroke, self.min_margin = mech, num_classes, float(stroke), float(min_margin)
        self.spread = spread
        self.probes = None if probes is None else np.asarray(probes, dtype=float)
        src, dst = self._edges()
        self.dist = self._distances(src, dst)

    # Arc (a, L) has node id a * (mq + 1) + L.
    def _edges(self):
        mech, mq = self.mech, self.num_classes
        a_all, L_all = np.meshgrid(np.arange(mq), np.arange(2, mq + 1), indexing="ij")
        a_all, L_all = a_all.ravel(), L_all.ravel()
        if len(a_all) == 0:
            return np.empty(0, np.int64), np.empty(0, np.int64)
        f = mech.state_F[: 2 * mq - 1]
        if self.probes is None:
            T, base = threshold_window(mech, f, -self.stroke, self.stroke)
            Q = T.shape[1]
            width = 2 * Q - 1
        else:
            width = len(self.probes)
        step = max(1, CHUNK // max(width, 1))
        srcs, dsts = [], []
        for i in range(0, len(a_all), step):
            a, L = a_all[i:i + step], L_all[i:i + step]
            b = a + L - 1
            if self.probes is None:
                # Merge the two sorted threshold rows; in the cell after merged entry j the
                # end a has crossed (number of its entries so far) maxima of the window.
                both = np.concatenate([T[a], T[b]], axis=1)
                order = np.argsort(both, axis=1, kind="stable")
                cuts = np.take_along_axis(both, order, axis=1)
                from_b = order >= Q
                A = base + np.cumsum(~from_b, axis=1)[:, :-1]
                B = base + np.cumsum(from_b, axis=1)[:, :-1]
                lo, hi = cuts[:, :-1], cuts[:, 1:]
                x = lo
                valid = usable_cells(lo, hi, self.min_margin, self.stroke)
            else:
                x = np.broadcast_to(self.probes, (len(a), width))
                A = mech.basin(f[a][:, None] + x)
                B = mech.basin(f[b][:, None] + x)
                valid = np.ones(x.shape, dtype=bool)
                for end in (a, b):
                    gap = distance_to_maxima(mech, f[end][:, None] + x)
                    valid &= keeps_margin(gap, self.min_margin, mech.X_rev)
            if self.spread is not None:
                A = A - self.spread[0][np.mod(A, mq)]
                B = B + self.spread[1][np.mod(B, mq)]
            L2 = B - A + 1
            valid &= L2 <= mq
            u = np.broadcast_to((a * (mq + 1) + L)[:, None], x.shape)[valid]
            v = (np.mod(A, mq) * (mq + 1) + L2)[valid]
            n_nodes = mq * (mq + 1)
            pairs = np.unique(u.astype(np.int64) * n_nodes + v)
            srcs.append(pairs // n_nodes)
            dsts.append(pairs % n_nodes)
        return np.concatenate(srcs), np.concatenate(dsts)

    def _distances(self, src, dst):
        mq = self.num_classes
        n_nodes = mq * (mq + 1)
        dist = np.full(n_nodes, UNREACHABLE, dtype=np.int64)
        dist[np.arange(mq) * (mq + 1) + 1] = 0
        frontier = dist == 0
        d = 0
        while True:
            hit = frontier[dst] & (dist[src] == UNREACHABLE)
            new = np.unique(src[hit])
            if len(new) == 0:
                break
            d += 1
            dist[new] = d
            frontier = np.zeros(n_nodes, dtype=bool)
            frontier[new] = True
        return dist.reshape(mq, mq + 1)

    def set_distances(self, member):
        """Rolls needed to collapse each set: member is a (U, mq) bool matrix, one set a row."""
        member = np.atleast_2d(member)
        mq = self.num_classes
        U = len(member)
        pos = np.arange(2 * mq)
        idx = np.where(np.concatenate([member, member], axis=1), pos, 4 * mq)
        next_at = np.minimum.accumulate(idx[:, ::-1], axis=1)[:, ::-1]  # next member at or after j
        c = np.arange(mq)
        nxt = next_at[:, c + 1]                     # next member after c, in (c, c + mq]
        L = np.where(nxt == c + mq, 1, c + mq - nxt + 1)
        d = self.dist[np.mod(nxt, mq), np.clip(L, 1, mq)]
        d = np.where(member, d, UNREACHABLE)
        return d.min(axis=1) if U else np.empty(0, dtype=np.int64)

    def set_distance(self, classes):
        """Rolls needed to collapse the set of classes (unique ints in [0, mq))."""
        member = np.zeros((1, self.num_classes), dtype=bool)
        member[0, np.asarray(classes, dtype=int)] = True
        return int(self.set_distances(member)[0])
