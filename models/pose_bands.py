"""Pose bands: where every part of a tolerance class may rest, and which way it turns elsewhere.

A tolerance class (docs/conventions.md "Fabrication and gripper errors") is every part whose hull
vertices lie within ``vertex_error`` D of the nominal ones, grown or etched by a bias b in
[-B, B], between jaws whose upper face is turned by gamma in [-G, G].  For all of them at once
(part units, radians):

1. Edges keep their directions under a bias, turn by at most ``asin(2 D / a)`` under vertex
   errors (a: the edge's shortest length in the class), and an upper-jaw edge lies flat a tilt
   later: every edge orientation of every member lies in a *window* around a nominal one.
2. Outside the windows the contact vertices are the nominal ones, so the contact line is the
   nominal one moved by at most 2 D + B (|w_L| + |w_U|) (w: a vertex's move per unit bias): it
   turns by at most ``asin`` of that over its length.
3. The jaw distance of a member is within ``envelope`` (2 D + the bias term) of the nominal one
   at every orientation, and a tilt changes it only inside the upper windows (for at most G of
   each), by at most ``a sin G`` there (``tilt_rate``).

So d' = l cos(beta) has a known sign everywhere except in *zones*: windows whose candidate
contact lines may stand on either side of vertical, and the orientations near each maximum of
d where the turned line may be vertical.  Between zones every member's d rises or falls with
the nominal one.  A squeeze goes downhill, so it can only come to rest inside a zone that holds
an edge orientation, leave a zone only downhill, and the final pose of a member lies inside the
zone it rests in: the zone's width bounds the pose, not a label.  At D = B = G = 0 the zones
shrink to the mechanics' resolution around the states and maxima.
"""
import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.mechanics import ANGLE_TOL, COS_TOL, TWO_PI, wrap_angle

#: Angle (rad) by which every window and every contact line's turn is widened: the mechanics'
#: own resolution, so that the tool's replay of any member agrees with the bands.
RESOLUTION_RAD = 4.0 * max(ANGLE_TOL, COS_TOL)
#: The largest jaw tilt (rad) a tolerance class may be judged or planned for (certify, plan): beyond it the model
#: of a small tilt does not hold.
CLASS_JAW_TILT_MAX_RAD = 0.25


@dataclass(frozen=True)
class ToleranceClass:
    """vertex_error D and etch_bias B (part units), jaw_tilt_rad G, jaw_error E (part units): the
    fabrication and gripper errors of docs/conventions.md, each at most its bound, in any combination."""
    vertex_error: float = 0.0
    etch_bias: float = 0.0
    jaw_tilt_rad: float = 0.0
    jaw_error: float = 0.0

    def __post_init__(self):
        for name in ("vertex_error", "etch_bias", "jaw_tilt_rad", "jaw_error"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v >= 0):
                raise SqueezeRollError(f"ToleranceClass: {name} must be a number >= 0; given {v!r}.")

    def with_(self, **kw):
        return ToleranceClass(**{**self.to_dict(), **kw})

    def to_dict(self):
        return {"vertex_error": self.vertex_error, "etch_bias": self.etch_bias, "jaw_tilt_rad": self.jaw_tilt_rad,
                "jaw_error": self.jaw_error}


def pose_limits(mech):
    """(num_states,) rad: half the angle from each state to the nearest other state.  A part that
    rests nearer state s than that is in s's pose; farther, it is nearer another state (another
    pose): the line between "within delta of s" and "broken", fixed by the drawing alone."""
    th = mech.state_theta
    gap = np.abs(wrap_angle(th[:, None] - th[None, :]))
    np.fill_diagonal(gap, np.inf)
    return 0.5 * gap.min(axis=1)


def bias_moves(hull):
    """(n, 2) array: each hull vertex's move per unit etch bias (every edge line moved outwards by
    1 along its normal); |w_i| = 1 / cos(half the exterior angle at i)."""
    e = np.roll(hull, -1, axis=0) - hull
    n = np.column_stack([e[:, 1], -e[:, 0]]) / np.hypot(e[:, 0], e[:, 1])[:, None]  # outward (CCW hull)
    n_prev = np.roll(n, 1, axis=0)  # edge i - 1 ends at vertex i
    return (n_prev + n) / (1.0 + np.sum(n_prev * n, axis=1))[:, None]


def biased_hull(hull, bias):
    """The hull with every edge line moved outwards by ``bias`` (part units; < 0 etches)."""
    return np.asarray(hull, dtype=float) + bias * bias_moves(np.asarray(hull, dtype=float))


def _within(lo, width, centre):
    """Whether angles [lo, lo + width] all lie strictly within pi/2 of ``centre`` (mod 2 pi)."""
    t = np.mod(lo - centre + 0.5 * math.pi, TWO_PI)
    return (t > 0) & (t + width < math.pi)


@dataclass(frozen=True)
class Zone:
    """An interval of orientations [lo, hi] (rad, lo in [0, 2 pi), hi > lo) where the sign of d'
    of some member may differ from the nominal one.  rise_before / rise_after: the sign of d'
    in the regions before and after it (True: rising).  can_stop: a squeeze may come to rest in
    it (it holds an edge orientation).  states: the nominal states inside.  why: what makes it
    uncertain, in words."""
    lo: float
    hi: float
    rise_before: bool
    rise_after: bool
    can_stop: bool
    states: tuple
    why: str

    @property
    def exits_before(self):  # d rises before it: going back is downhill
        return self.rise_before

    @property
    def exits_after(self):
        return not self.rise_after


class PoseBands:
    """The zones of one Mechanics (models/mechanics.py) and one ToleranceClass.

    ``valid`` is False (with ``invalid_reason``) when the class reaches a degenerate member (an
    edge or a contact line may collapse, or the envelope reaches the jaw distance): nothing is
    proven there.  zones: tuple of Zone sorted by lo; region j runs from zone j to zone j + 1."""

    def __init__(self, mech, tol):
        self.mech, self.tol = mech, tol
        V = mech.hull
        D, B = tol.vertex_error, tol.etch_bias
        w = bias_moves(V)
        self.w_norm = np.hypot(w[:, 0], w[:, 1])
        e = np.roll(V, -1, axis=0) - V
        a = np.hypot(e[:, 0], e[:, 1])
        u = e / a[:, None]
        growth = np.abs(np.sum((np.roll(w, -1, axis=0) - w) * u, axis=1))  # |d a_e / d b|
        self.edge_min = a - B * growth
        self.edge_max = a + B * growth + 2 * D
        self.invalid_reason = None
        if np.any(self.edge_min <= 2 * D):
            k = int(np.argmin(self.edge_min - 2 * D))
            self.invalid_reason = f"edge {k} may collapse (length {a[k]:.4g}, vertex error {D:.4g}, bias {B:.4g})"
        #: |d_member - d| at every orientation is at most this (part units).
        self.envelope = 2 * D + B * float(np.max(self.w_norm[mech.lower_vertex] + self.w_norm[mech.upper_vertex]))
        #: The drawing's least jaw distance (part units; d is least at an edge orientation).
        self.d_min = float(np.min(mech.jaw_distance(mech.edge_theta)))
        if self.invalid_reason is None and self.envelope + self.tilt_height >= 0.5 * self.d_min:
            self.invalid_reason = f"the jaw distance may change by {self.envelope:.4g}, half its least value"
        self.valid = self.invalid_reason is None

    # ---------------------------------------------------------------- bounds
    def line_turn(self, L, U):
        """Largest turn (rad) of the contact line from vertex L to U (arrays) over the class."""
        V = self.mech.hull
        wv = V[U] - V[L]
        length = np.hypot(wv[..., 0], wv[..., 1])
        move = 2 * self.tol.vertex_error + self.tol.etch_bias * (self.w_norm[L] + self.w_norm[U])
        r = move / np.maximum(length - self.tol.etch_bias * (self.w_norm[L] + self.w_norm[U]), 1e-300)
        return np.where(r < 1, np.arcsin(np.minimum(r, 1.0)), np.inf) + RESOLUTION_RAD

    @cached_property
    def window(self):
        """(K,) half-width (rad) of the window around each nominal edge orientation."""
        m, D = self.mech, self.tol.vertex_error
        half = np.zeros(len(m.edge_theta))
        for edges in (m.lower_edge, m.upper_edge):
            on = edges >= 0
            r = 2 * D / np.maximum(self.edge_min[edges[on]], 1e-300)  # (an invalid class: inf)
            half[on] = np.maximum(half[on], np.where(r < 1, np.arcsin(np.minimum(r, 1.0)), np.inf))
        return half + np.where(m.upper_edge >= 0, self.tol.jaw_tilt_rad, 0.0) + RESOLUTION_RAD

    @cached_property
    def tilt_rate(self):
        """(K,) the most a tilt changes d (part units) inside the window of each edge orientation:
        the flat upper edge's height change, longest edge x sin G (0 where no upper edge lies flat)."""
        m, G = self.mech, self.tol.jaw_tilt_rad
        up = m.upper_edge >= 0
        out = np.zeros(len(m.edge_theta))
        out[up] = self.edge_max[m.upper_edge[up]] * math.sin(G)
        return out

    @property
    def tilt_height(self):
        """The most a tilt changes d anywhere (part units)."""
        return float(np.max(self.tilt_rate))

    # ---------------------------------------------------------------- zones
    @cached_property
    def zones(self):
        """The zones (tuple of Zone, sorted by lo); empty when the class is not valid."""
        return self._zones() if self.valid else ()

    @cached_property
    def clusters(self):
        """The windows and the maxima's uncertain orientations, merged on the circle: [(lo, hi,
        [(kind, index), ...]), ...] (kind "window": edge orientation index; "maximum": phase),
        or None when they cover every orientation."""
        m = self.mech
        K = len(m.edge_theta)
        th = m.edge_theta
        pieces = []  # (lo, hi, kind, index) on the lifted line
        for k in range(K):
            pieces.append((th[k] - self.window[k], th[k] + self.window[k], "window", k))
        tau = self.line_turn(m.lower_vertex, m.upper_vertex)
        for p in range(K):  # the orientations of phase p where its turned line may be vertical
            lo = th[p] + 0.5 * math.pi - tau[p] - m.beta_start[p]
            hi = th[p] + 0.5 * math.pi + tau[p] - m.beta_start[p]
            lo, hi = max(lo, th[p]), min(hi, th[p] + m.dtheta[p])
            if lo <= hi:
                pieces.append((lo, hi, "maximum", p))
        return _merge_circular(pieces)

    def _zones(self):
        m = self.mech
        clusters = self.clusters
        if clusters is None:
            self.invalid_reason, self.valid = "the class's windows cover every orientation", False
            return ()
        state_of = {int(k): s for s, k in enumerate(m.state_edge)}
        parts = [(lo, hi, [k for kind, k in members if kind == "window"],
                  [p for kind, p in members if kind == "maximum"]) for lo, hi, members in clusters]
        # A cluster with a maximum or a state in it is uncertain: d turns inside it.
        ask = [i for i, (_, _, windows, maxima) in enumerate(parts)
               if not maxima and not any(k in state_of for k in windows)]
        certain = set(np.asarray(ask)[self._certain([parts[i][:3] for i in ask])].tolist()) if ask else set()
        zones = [z for i, z in enumerate(parts) if i not in certain]
        if not zones:
            raise SqueezeRollError("PoseBands: no zone: the jaw distance would have no minimum")
        zones.sort(key=lambda z: np.mod(z[0], TWO_PI))
        rises = self._regions_rise([z[1] for z in zones], [z[0] for z in zones[1:] + zones[:1]])
        out = []
        for j, (lo, hi, windows, maxima) in enumerate(zones):
            before, after = rises[j - 1], rises[j]
            shift = TWO_PI * math.floor(lo / TWO_PI)
            states = tuple(sorted(state_of[k] for k in windows if k in state_of))
            why = self._why(windows, maxima)
            out.append(Zone(lo=float(lo - shift), hi=float(hi - shift), rise_before=before, rise_after=after,
                            can_stop=bool(windows) or (not before and after), states=states, why=why))
        return tuple(out)

    def _contact_ranges(self, lo, hi, windows):
        """{("L" or "U", vertex): (a, b)}: the orientations (lifted near [lo, hi]) where each vertex
        may be a member's contact on that jaw inside a cluster of windows: from the window of the
        edge orientation where it becomes the contact to that of the one where it stops (a member's
        contact changes only where one of its edges lies flat, inside those windows)."""
        m = self.mech
        K = len(m.edge_theta)
        mid = 0.5 * (lo + hi)
        ks = sorted(windows, key=lambda k: m.edge_theta[k] + TWO_PI * round((mid - m.edge_theta[k]) / TWO_PI))
        phases = [(ks[0] - 1) % K] + list(ks)  # the phase before the cluster, then those after each window

        def at(k):  # the lifted orientation k and its window
            theta = m.edge_theta[k] + TWO_PI * round((mid - m.edge_theta[k]) / TWO_PI)
            return theta - self.window[k], theta + self.window[k]
        out = {}
        for jaw, vertex in (("L", m.lower_vertex), ("U", m.upper_vertex)):
            for i, p in enumerate(phases):
                key = (jaw, int(vertex[p]))
                starts = i > 0 and int(vertex[phases[i - 1]]) != key[1]  # it becomes the contact at p
                a = at(p)[0] if starts else -math.inf if i == 0 else out[key][0]
                b = math.inf if i == len(phases) - 1 else at(phases[i + 1])[1]  # (a later phase may extend it)
                out[key] = (a, b)
        return out

    def _certain(self, clusters):
        """(C,) bool: for each cluster (lo, hi, windows) of windows, whether every candidate contact
        line keeps one side of vertical over the orientations where both its ends may be contacts,
        the same for all (then no member has a minimum or a maximum there)."""
        V = self.mech.hull
        rows, lo, span = [], [], []
        for c, (a, b, windows) in enumerate(clusters):
            ranges = self._contact_ranges(a, b, windows)
            for (jl, l), (la, lb) in ranges.items():
                for (ju, u), (ua, ub) in ranges.items():
                    if jl == "L" and ju == "U":
                        r0, r1 = max(a, la, ua), min(b, lb, ub)
                        if r0 <= r1:
                            rows.append((c, l, u))
                            lo.append(r0)
                            span.append(r1 - r0)
        owner, LL, UU = (np.array(x) for x in zip(*rows))
        lo, span = np.array(lo), np.array(span)
        wv = V[UU] - V[LL]
        tau = self.line_turn(LL, UU)
        finite = np.isfinite(tau)  # a contact line that may collapse may point anywhere
        tau = np.where(finite, tau, 0.0)
        start = np.arctan2(wv[:, 1], wv[:, 0]) + lo - tau
        rising = _within(start, span + 2 * tau, 0.0) & finite
        falling = _within(start, span + 2 * tau, math.pi) & finite
        first = np.flatnonzero(np.r_[True, owner[1:] != owner[:-1]])
        if len(first) != len(clusters):  # a cluster without a candidate line: nothing is known there
            return np.zeros(len(clusters), dtype=bool)
        return np.logical_and.reduceat(rising, first) | np.logical_and.reduceat(falling, first)

    def _regions_rise(self, starts, ends):
        """(Z,) bool: whether d rises over each region (starts[j], ends[j]) between two zones
        (lifted; an end below its start is one turn later).  Every piece of a region (between
        edge orientations) must agree: the nominal line's sign at each piece's middle."""
        m = self.mech
        a = np.asarray(starts, dtype=float)
        b = np.asarray(ends, dtype=float)
        b = np.where(b <= a, b + TWO_PI * np.ceil((a - b) / TWO_PI), b)
        lifts = np.arange(math.floor(a.min() / TWO_PI) - 1, math.floor(b.max() / TWO_PI) + 2)
        cuts = np.sort((m.edge_theta[None, :] + TWO_PI * lifts[:, None]).ravel())
        mids, owner = [], []
        for j in range(len(a)):
            pts = np.concatenate([[a[j]], cuts[(cuts > a[j]) & (cuts < b[j])], [b[j]]])
            mids.append(0.5 * (pts[:-1] + pts[1:]))
            owner.append(np.full(len(pts) - 1, j))
        mid, owner = np.concatenate(mids), np.concatenate(owner)
        _, r, k = m.phase_of(mid)
        signs = np.cos(m.beta_start[k] + r - m.edge_theta[k]) > 0
        first = np.flatnonzero(np.r_[True, owner[1:] != owner[:-1]])
        rising = np.logical_and.reduceat(signs, first)
        if not np.array_equal(rising, np.logical_or.reduceat(signs, first)):
            j = int(np.flatnonzero(rising != np.logical_or.reduceat(signs, first))[0])
            raise SqueezeRollError(f"PoseBands: d changes direction between zones at {a[j]:.6g}..{b[j]:.6g} rad "
                                   f"(the bands are inconsistent)")
        return rising.tolist()

    def _why(self, windows, maxima):
        m = self.mech
        parts = []
        for k in windows:
            e, j = m.edge_orientation_label[k]
            parts.append(f"[{e}, {j}]")
        what = ("edge orientation" + ("s " if len(parts) > 1 else " ") + ", ".join(parts)) if parts else ""
        if maxima:
            lines = ", ".join(f"{int(m.lower_vertex[p])}-{int(m.upper_vertex[p])}" for p in maxima)
            what += (" and " if what else "") + f"the vertical contact line{'s' if len(maxima) > 1 else ''} {lines}"
        return what

    # ---------------------------------------------------------------- queries
    @cached_property
    def region_rises(self):
        """(Z,) bool: d rises in region j (from zone j to zone j + 1)."""
        return np.array([z.rise_after for z in self.zones])

    @cached_property
    def _bounds(self):
        """(lo, hi, region_lo, region_hi): the zones' ends and the regions' ends (lifted)."""
        lo = np.array([z.lo for z in self.zones])
        hi = np.array([z.hi for z in self.zones])
        r_hi = np.roll(lo, -1)
        r_hi[-1] += TWO_PI
        return lo, hi, hi, r_hi

    def zones_meeting(self, a, b):
        """Zone indices where a squeeze from some orientation in [a, b] (rad, lifted) may first
        arrive: the zones [a, b] meets and the zones its regions run into downhill."""
        Z = len(self.zones)
        if b - a >= TWO_PI:
            return set(range(Z))
        lo, hi, r_lo, r_hi = self._bounds
        out = set(np.flatnonzero(_meets(a, b, lo, hi)).tolist())
        j = np.flatnonzero(_meets(a, b, r_lo, r_hi))
        out.update(np.where(self.region_rises[j], j, (j + 1) % Z).tolist())
        return out



def _meets(a, b, lo, hi):
    """Whether the lifted interval [a, b] meets [lo, hi] + 2 pi k for some k (arrays lo, hi)."""
    k = np.ceil((a - hi) / TWO_PI)  # the first lift whose hi reaches a
    return lo + k * TWO_PI <= b


def _merge_circular(pieces):
    """Merge intervals (lo, hi, kind, index) on the circle: [(lo, hi, [(kind, index), ...]), ...]
    with lo lifted to [0, 2 pi) or just below; None when they cover the whole circle."""
    items = sorted(((np.mod(lo, TWO_PI), np.mod(lo, TWO_PI) + (hi - lo), kind, i) for lo, hi, kind, i in pieces))
    merged = []
    for lo, hi, kind, i in items:
        if merged and lo <= merged[-1][1]:
            merged[-1][1] = max(merged[-1][1], hi)
            merged[-1][2].append((kind, i))
        else:
            merged.append([lo, hi, [(kind, i)]])
    # The last cluster may run past 2 pi into the first ones.
    while len(merged) > 1 and merged[-1][1] >= merged[0][0] + TWO_PI:
        first = merged.pop(0)
        merged[-1][1] = max(merged[-1][1], first[1] + TWO_PI)
        merged[-1][2].extend(first[2])
    if merged[-1][1] - merged[-1][0] >= TWO_PI or (len(merged) == 1 and merged[0][1] - merged[0][0] >= TWO_PI):
        return None
    return [(lo, hi, members) for lo, hi, members in merged]
