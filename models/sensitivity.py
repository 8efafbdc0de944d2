"""Guaranteed bounds on vertex errors: how far may each hull vertex move before an outcome changes?

The family: convex polygons whose hull vertex i lies within D (part units) of nominal hull
vertex i, for every i, in any combination (vertex errors in the plane).  Three closed-form facts
bound everything (part units, radians):

1. An edge of length ``a`` turns by at most ``asin(2 D / a)`` (both ends move by <= D), so the edge
   orientation where it lies flat moves by at most that; a contact line U - L of length ``l``
   likewise, so a maximum of d (where U - L is vertical) moves by at most ``asin(2 D / l)``.
2. The jaw distance is a width, a sum of two support functions, each off by at most D: the
   perturbed d is within 2 D of the nominal d at every orientation.
3. |dd/dtheta| = |l cos(beta)| <= diameter, so near theta0, d <= d(theta0) + diameter |theta - theta0|.

The outcome of every squeeze and roll is fixed by the combinatorics and the thresholds, so it
survives while no *critical event* happens (``Event.kind``):

- ``order``: two neighbouring edge orientations swap (convexity is lost exactly when two on the
  same jaw do; parallel edges swap at any D > 0);
- ``stability``: a contact line at an edge orientation turns through vertical, so the orientation
  gains or loses stability and a maximum of d enters or leaves a phase;
- ``threshold``: a roll's translation (within the jaw error) meets a threshold of an orientation
  it may start from.  With T = F(theta_M) - F(theta_o) the threshold from o to maximum M,
  ``|T' - T| <= 2 D |theta_M - theta_o| + w_o (sup d near o + 2 D) + w_M (sup d near M + 2 D)``
  with w_o, w_M the moves of fact 1.

While the order and stability hold, the states, maxima and contact phases keep their labels, so
a roll whose translation stays strictly between the perturbed thresholds ends in the same labelled
state.  Each event's largest safe D is found by bisection on its bound (monotone in D), and the
value returned is one at which the bound was evaluated and holds: a proof, not an estimate.
Order and stability gaps keep the mechanics' own resolution (ANGLE_TOL, COS_TOL,
models/mechanics.py) and thresholds the round-off of F, so the tool's replay of any part of the
family agrees with the proof.
"""
import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from squeezeroll.models.mechanics import ANGLE_TOL, COS_TOL
from squeezeroll.models.rollsets import ROUNDING_REL

#: Bisection steps for the largest safe D (each halves the bracket: 2^-60 of the largest D).
BISECTION_STEPS = 60
#: Relative inflation of every bound, for the round-off of evaluating it in floating point.
BOUND_INFLATION = 1e-9


@dataclass(frozen=True)
class Event:
    """One critical event and the largest vertex error (part units) that cannot cause it.

    kind: "order", "stability" or "threshold".  safe_D: largest D proven safe.  gap: the nominal
    distance to the event (rad for order/stability, part units for a threshold).  vertices: the
    hull vertices whose moves drive it.  operation: 1-based plan operation (threshold events).
    text: what happens, in words.  equivalent: see below.  key: what identifies the event on a perturbed part
    (``("order", label_a, label_b)``, ``("stability", label, L, U)`` or ``("threshold", label, x,
    side)`` with label an edge orientation's (e, j) and side "below" / "above").
    """
    kind: str
    safe_D: float
    gap: float
    vertices: tuple
    text: str
    operation: int = None
    key: tuple = ()
    #: Two [e, j] labels a final state may pass between for D > equivalent_from (a state on one of
    #: two nearly parallel edges, or on the two edges of a nearly flat vertex: the same pose to
    #: within the angle between them).
    equivalent: tuple = ()
    equivalent_from: float = math.inf


def angle_move(D, length):
    """Largest turn (rad) of a segment of ``length`` whose two ends each move by <= D; inf when
    2 D >= length (the segment may collapse)."""
    D, length = np.broadcast_arrays(np.asarray(D, dtype=float), np.asarray(length, dtype=float))
    r = np.divide(2.0 * D, length, out=np.full(D.shape, np.inf), where=length > 0)
    return np.where(r < 1.0, np.arcsin(np.minimum(r, 1.0)), np.inf)


def largest_safe(bound, gap, D_max):
    """Largest D in [0, D_max] (arrays broadcast) with bound(D) < gap, bound increasing in D.
    Returns the lower end of the bisection bracket, where the bound was evaluated and holds
    (0 where even D -> 0 does not)."""
    gap = np.asarray(gap, dtype=float)
    lo = np.zeros(np.broadcast(gap, np.asarray(D_max)).shape)
    hi = np.broadcast_to(np.asarray(D_max, dtype=float), lo.shape).copy()
    ok_hi = _holds(bound, hi, gap)
    lo = np.where(ok_hi, hi, lo)
    for _ in range(BISECTION_STEPS):
        mid = 0.5 * (lo + hi)
        ok = _holds(bound, mid, gap) & ~ok_hi
        lo = np.where(ok, mid, lo)
        hi = np.where(ok | ok_hi, hi, mid)
    return np.where(gap > 0, lo, 0.0)


def _holds(bound, D, gap):
    with np.errstate(invalid="ignore", over="ignore"):
        b = bound(D) * (1.0 + BOUND_INFLATION)
    return np.isfinite(b) & (b < gap)


class VertexSensitivity:
    """The bounds of one Mechanics (models/mechanics.py), cached per part."""

    def __init__(self, mech):
        self.mech = mech
        V = mech.hull
        self.n = len(V)
        e = np.roll(V, -1, axis=0) - V
        #: (n,) edge lengths, part units; edge e runs from vertex e to e + 1.
        self.edge_length = np.hypot(e[:, 0], e[:, 1])
        #: (K,) the edge that lies flat at each edge orientation (lower jaw first).
        self.flat_edge = np.where(mech.lower_edge >= 0, mech.lower_edge, mech.upper_edge)
        self.diameter = float(mech.jaw_distance(mech.max_theta).max())
        #: (num_states,) length of the contact line at each maximum of d (= d there), part units.
        self.max_length = mech.jaw_distance(mech.max_theta)
        #: D at which some edge may collapse (every angle bound is infinite from there).
        self.D_max = 0.5 * float(self.edge_length.min())
        self.x_round = 4.0 * ROUNDING_REL * mech.X_rev
        self._structure = {}

    # ------------------------------------------------------------------ structure
    def structure_events(self, unstable_starts=False, final_labels=()):
        """The order and stability events of the part.  unstable_starts: the plan starts at every
        edge orientation (start ``edges``), so a vertex that may turn concave is not harmless (the
        two orientations of its edges would merge into one start).  final_labels: the [e, j] of
        the plan's final states (a swap that moves one of them is reported as ``equivalent``)."""
        key = (bool(unstable_starts), frozenset(tuple(lab) for lab in final_labels))
        if key not in self._structure:
            self._structure[key] = self._structure_events(*key)
        return self._structure[key]

    def _structure_events(self, unstable_starts, final_labels):
        mech, a = self.mech, self.edge_length
        K = len(mech.edge_theta)
        labels = mech.edge_orientation_label
        events = []
        merged = np.flatnonzero((mech.lower_edge >= 0) & (mech.upper_edge >= 0))
        for k in merged:  # parallel edges flat at once: any error may split the orientation
            e0, e1 = int(mech.lower_edge[k]), int(mech.upper_edge[k])
            events.append(Event("order", 0.0, 0.0, _edge_vertices(e0, self.n) + _edge_vertices(e1, self.n),
                                f"edges {e0} and {e1} are parallel: any vertex error may split the orientation "
                                f"[{e0}, 0] / [{e1}, 1] into two"))
        ka = np.arange(K)
        kb = (ka + 1) % K
        ea, eb = self.flat_edge[ka], self.flat_edge[kb]
        gap = mech.dtheta.copy()
        swap = self._swap_safe(ka, kb)
        harmless, relabel, state = self._harmless_swap(ka, kb, swap, unstable_starts)
        for i in range(K):
            la, lb = labels[ka[i]], labels[kb[i]]
            what = (f"vertex {int(ea[i])} may turn concave (the hull would lose it)" if la[1] == lb[1] else
                    f"edge orientations [{la[0]}, {la[1]}] and [{lb[0]}, {lb[1]}] may swap")
            safe, equivalent = swap[i], ()
            if harmless[i] > swap[i]:
                safe = harmless[i]
                what += " (harmless while no contact line between their edges turns through vertical)"
            elif relabel[i] > swap[i]:
                safe = relabel[i]
                what += (" (the state may pass from one to the other, harmless while no contact line between "
                         "their edges turns through vertical)")
                if tuple(labels[state[i]]) in final_labels:  # the final pose may then rest on either edge
                    equivalent = (tuple(la), tuple(lb))
            events.append(Event("order", float(safe), float(gap[i]),
                                tuple(sorted(set(_edge_vertices(int(ea[i]), self.n) + _edge_vertices(int(eb[i]), self.n)))),
                                f"{what} ({gap[i]:.3g} rad apart)", key=("order", labels[ka[i]], labels[kb[i]]),
                                equivalent=equivalent, equivalent_from=float(swap[i])))
        # At orientation k the contact line of phase k (after) and of phase k - 1 (before).
        for side, phase, beta in (("after", ka, mech.beta_start),
                                  ("before", (ka - 1) % K, mech.beta_start + mech.dtheta)):
            gap = np.abs(beta[phase] - 0.5 * math.pi)
            l = mech.contact_length[phase]
            # The mechanics takes |cos(beta)| <= COS_TOL as vertical: beta must stay that far off.
            safe = largest_safe(lambda D: angle_move(D, a[self.flat_edge]) + angle_move(D, l), gap - COS_TOL,
                                self.D_max)
            for k in range(K):
                L, U = int(mech.lower_vertex[phase[k]]), int(mech.upper_vertex[phase[k]])
                lab = labels[k]
                events.append(Event("stability", float(safe[k]), float(gap[k]),
                                    tuple(sorted({L, U, *_edge_vertices(int(self.flat_edge[k]), self.n)})),
                                    f"at [{lab[0]}, {lab[1]}] the contact line {L}-{U} {side} it may turn "
                                    f"through vertical ({gap[k]:.3g} rad from it): the orientation may change "
                                    f"stability", key=("stability", lab, L, U)))
        return events

    def _swap_safe(self, ka, kb):
        """Largest D at which neighbouring edge orientations ka, kb cannot swap (each moves by its
        edge's turn)."""
        a = self.edge_length
        ea, eb = self.flat_edge[ka], self.flat_edge[kb]
        # The mechanics merges orientations nearer than ANGLE_TOL: they must stay that far apart.
        return largest_safe(lambda D: angle_move(D, a[ea]) + angle_move(D, a[eb]), self.mech.dtheta - ANGLE_TOL,
                            self.D_max)

    def _harmless_swap(self, ka, kb, swap, unstable_starts):
        """For each neighbouring pair (ka, kb) of edge orientations: (harmless, relabel, state), the
        largest D up to which the pair may swap without changing a state or a maximum, the largest
        up to which it may swap with only the state passing from one to the other (``state``: the
        nominal state's orientation index, -1 where none), 0 where not proven.

        On different jaws the phases around the pair have contact lines joining an end of one
        flat edge to an end of the other: P0 (before both), P1 (between, nominal order), P1'
        (between, swapped) and P2 (after both).  While each keeps its side of vertical over the
        pair's perturbed window no maximum lies between the two in either order, and which of
        them is a state follows from the lines' sides (``_states_between``): the swap is harmless
        when that is the same in both orders, a relabel when the state passes to the other one,
        and not covered when a state would appear or vanish.  A vertex that may turn concave (a
        same-jaw pair) has lines P0, P1, P2 from the contacts before, between and after it; a lost
        vertex merges its two edges into one, flat within the pair's window: the same rules.
        Capped at the neighbouring pairs' own swap bounds, so no three orientations reorder
        together."""
        mech, a, V, n = self.mech, self.edge_length, self.mech.hull, self.n
        K = len(ka)
        pair, role, gaps, edges, lengths, rises = [], [], [], [], [], []
        for i in range(K):
            A, B = ka[i], kb[i]
            if mech.lower_edge[A] >= 0 and mech.upper_edge[A] >= 0 or mech.lower_edge[B] >= 0 and mech.upper_edge[B] >= 0:
                continue
            jaw_a = 0 if mech.lower_edge[A] >= 0 else 1
            jaw_b = 0 if mech.lower_edge[B] >= 0 else 1
            e_a, e_b = int(self.flat_edge[A]), int(self.flat_edge[B])
            if jaw_a != jaw_b:  # (vertex on A's jaw, on B's): before an edge lies flat its far end
                ends = {"P0": ((e_a + 1) % n, (e_b + 1) % n), "P1": (e_a, (e_b + 1) % n),  # touches
                        "P1'": ((e_a + 1) % n, e_b), "P2": (e_a, e_b)}  # the jaw, after it its start
                lines = {r: (va, vb) if jaw_a == 0 else (vb, va) for r, (va, vb) in ends.items()}
            elif not unstable_starts:  # from the contact on this jaw to the other jaw's contact
                other = int(mech.upper_vertex[A] if jaw_a == 0 else mech.lower_vertex[A])
                ends = {"P0": (e_a + 1) % n, "P1": e_a, "P2": e_b}
                lines = {r: (v, other) if jaw_a == 0 else (other, v) for r, v in ends.items()}
            else:  # a start at either orientation would merge with the other: not covered
                continue
            for r, (lv, uv) in lines.items():
                w = V[uv] - V[lv]
                c0 = math.atan2(w[1], w[0]) + mech.edge_theta[A]  # beta of this line over the pair: [c0, c1]
                c1 = c0 + mech.dtheta[A]
                z_lo = math.pi / 2 + math.pi * math.floor((c0 - math.pi / 2) / math.pi)
                for gap, edge in ((c0 - z_lo, a[e_a]), (z_lo + math.pi - c1, a[e_b])):
                    pair.append(i)
                    role.append(r)
                    gaps.append(gap)
                    edges.append(edge)
                    lengths.append(math.hypot(*w))
                    rises.append(math.cos(0.5 * (c0 + c1)) > 0)  # d rises along this line
        harmless, relabel, state = np.zeros(K), np.zeros(K), np.full(K, -1)
        if not pair:
            return harmless, relabel, state
        pair, edges, lengths, role, rises = map(np.array, (pair, edges, lengths, role, rises))
        safe = largest_safe(lambda D: angle_move(D, edges) + angle_move(D, lengths), np.array(gaps) - COS_TOL,
                            self.D_max)
        cap = np.minimum(np.roll(swap, 1), np.roll(swap, -1))
        for i in np.unique(pair):
            sel = pair == i
            up = dict(zip(role[sel].tolist(), rises[sel].tolist()))
            A, B = int(ka[i]), int(kb[i])
            nominal = _states_between(A, B, up["P0"], up["P1"], up["P2"])
            if "P1'" in up:  # the swapped order: B first, then A
                other = _states_between(B, A, up["P0"], up["P1'"], up["P2"])
            else:  # the vertex lost: one merged edge, a state where d turns from falling to rising, named
                other = [-1] if not up["P0"] and up["P2"] else []  # by either edge
            if up["P0"] and not up["P2"] or len(nominal) != len(other):
                continue  # a state or a maximum would appear or vanish
            D = min(float(safe[sel].min()), float(cap[i]))
            if not nominal or nominal == other:
                harmless[i] = D
            else:
                relabel[i] = D
                state[i] = nominal[0]
        return harmless, relabel, state

    @cached_property
    def relabel(self):
        """{state orientation index: (pair gap rad, the other flat edge's length, swap-safe D)} for
        the pairs whose swap may move the state to its neighbour (see _harmless_swap)."""
        mech, a = self.mech, self.edge_length
        K = len(mech.edge_theta)
        ka, kb = np.arange(K), (np.arange(K) + 1) % K
        swap = self._swap_safe(ka, kb)
        _, relabel, state = self._harmless_swap(ka, kb, swap, False)
        out = {}
        for i in np.flatnonzero(state >= 0):
            other = kb[i] if state[i] == ka[i] else ka[i]
            out[int(state[i])] = (float(mech.dtheta[i]), float(a[self.flat_edge[other]]), float(swap[i]))
        return out

    # ------------------------------------------------------------------ thresholds
    def threshold_safe(self, X, x, jaw_error=0.0):
        """Largest safe D for rolls by ``x`` (part units, broadcast) from F values ``X`` (F units of
        edge orientations or states), with the jaw off by up to ``jaw_error``: the roll ends in the
        same basin for every part of the family.  Returns (safe_D, below, above, k_o): below / above
        are dicts of the threshold on each side (``gap``: nominal distance, part units; ``maximum``:
        its index in ``mech.max_F``; ``safe``: safe D for that side), k_o the edge-orientation index of
        each start."""
        mech = self.mech
        X, x = np.broadcast_arrays(np.asarray(X, dtype=float), np.asarray(x, dtype=float))
        theta_o = mech.F_inverse(X)
        k_o = self.orientation_index(theta_o)
        a_o = self.edge_length[self.flat_edge[k_o]]
        # A state that a swap may move to its neighbouring orientation turns that much further.
        far, a_far, swap_at = np.zeros(k_o.shape), np.ones(k_o.shape), np.full(k_o.shape, np.inf)
        for k, (g, a_other, D_swap) in self.relabel.items():
            on = k_o == k
            far[on], a_far[on], swap_at[on] = g, a_other, D_swap

        def move_o(D):
            own = angle_move(D, a_o)
            return np.where(D > swap_at, np.maximum(own, far + angle_move(D, a_far)), own)
        d_o = mech.jaw_distance(theta_o)
        Y = X + x
        q = np.floor((Y - mech.max_F[0]) / mech.X_rev)
        r = Y - q * mech.X_rev
        i = np.searchsorted(mech.max_F, r, side="right")  # maxima [0, i) are at or below r
        sides = {}
        for name, idx, lift in (("below", i - 1, q), ("above", i, q)):
            wrap = idx >= mech.num_states
            idx = np.where(wrap, idx - mech.num_states, idx)
            lift = np.where(wrap, lift + 1, lift)
            T_pos = mech.max_F[idx] + lift * mech.X_rev
            gap = np.abs(Y - T_pos) - jaw_error - self.x_round
            theta_M = mech.max_theta[idx] + 2 * math.pi * lift
            span = np.abs(theta_M - theta_o)
            d_M = self.max_length[idx]  # the contact line's length there

            def bound(D, span=span, d_M=d_M):
                w_o, w_M = move_o(D), angle_move(D, d_M)
                return (2 * D * span + w_o * (np.minimum(self.diameter, d_o + self.diameter * w_o) + 2 * D)
                        + w_M * (np.minimum(self.diameter, d_M + self.diameter * w_M) + 2 * D))
            sides[name] = {"gap": np.abs(Y - T_pos), "maximum": idx, "safe": largest_safe(bound, gap, self.D_max)}
        safe = np.minimum(sides["below"]["safe"], sides["above"]["safe"])
        return safe, sides["below"], sides["above"], k_o

    def orientation_index(self, theta):
        """Index of the edge orientation at each ``theta`` (rad, lifted; nearest one)."""
        r = np.mod(np.asarray(theta, dtype=float), 2 * math.pi)
        d = np.abs(np.mod(r[..., None] - self.mech.edge_theta + math.pi, 2 * math.pi) - math.pi)
        return np.argmin(d, axis=-1)

    def maximum_contacts(self, idx):
        """Contact vertices (L, U) of the phase that holds maximum ``idx``."""
        L, U = self.mech.contact_points(self.mech.max_theta[idx])
        return int(L), int(U)


def _states_between(first, second, before, mid, after):
    """Which of two neighbouring edge orientations is a state, from whether d rises on the
    contact line before, between and after them (it can only turn from falling to rising)."""
    return ([first] if not before and mid else []) + ([second] if not mid and after else [])


def _edge_vertices(e, n):
    return (int(e), int((e + 1) % n))
