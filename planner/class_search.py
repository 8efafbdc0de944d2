"""Shortest plans proven for a whole tolerance class: a search over sets of pose-band zones.

A process states a ToleranceClass (models/pose_bands.py: vertex error D, etch bias B, jaw tilt G,
jaw error E).  Its PoseBands cut the circle into *zones* (where some member's d' may have either
sign) and the regions between them (where every member's d rises or falls with the drawing's).
A squeeze from a point of a region first arrives in the zone downhill of it; so the *arrival* of
an orientation is a monotone step function of the lifted angle, with steps at the zones' ends.

A roll by x from a zone [lo, hi] ends, for every member, inside [a(x), b(x)] with (part units)

    a(x) = beta  where  x - e = F(beta) - F(lo) + envelope |beta - lo| + tilt(lo, beta),
    b(x) = beta  where  x + e = F(beta) - F(hi) - envelope |beta - hi| - tilt(hi, beta),

(planner/band_replay.roll_ends; e: the jaw error and the replay's round-off), both increasing in
beta.  So each zone has two sorted rows of *critical translations*, where a(x) or b(x) crosses a
step of the arrival: between consecutive critical translations of a set's zones, the set's
outcome is one set of zones.  The search takes one roll per such cell (in its middle, ``exact``)
or the paper's translations (``paper``), follows every branch the class makes (band_replay.settle:
downhill through uncertain zones, and past wells the class can make too shallow), and stops at
the first layer with a set whose zones all lie in the pose of states of one class.  A set that
holds a set reached at an earlier layer is dropped (a plan from it would be longer), so the
length is exact unless a layer outgrows LAYER_CAP.  Every plan found is proven again by
band_replay on the plan itself: a plan is proven by replaying it, not by the search.
"""
from dataclasses import dataclass

import numpy as np

from squeezeroll.models.mechanics import TWO_PI
from squeezeroll.models.pose_bands import pose_limits
from squeezeroll.models.rollsets import ROUNDING_REL
from squeezeroll.planner.band_replay import reach, settle, tilt_integral, unreliable_zones
from squeezeroll.planner.lexicographic import best_path
from squeezeroll.planner.operations import Roll, Squeeze

#: Sets one layer may hold; beyond it only the smallest sets are kept and lengths past that
#: layer are not proven shortest (and a refusal says so).
LAYER_CAP = 3000
#: Goals of the first successful layer whose best paths are proven by band replay, best first.
GOALS_TRIED = 12
#: Turns of the arrival function laid out on each side of 0 (rad / 2 pi).
TURNS = 3
#: Cells narrower than this (relative to X_rev) are not used: their middle is not resolved.
MIN_CELL_REL = 1e-9


@dataclass(frozen=True)
class ClassPlan:
    """A plan the search found and band replay proved.  operations: (Squeeze, Roll, ...) with
    x in part units; slack: the least distance (part units) from a roll to the nearest critical
    translation of its set: how much farther than the class's jaw error each roll may be off
    before the search's outcome could change; travel: total |x| (part units)."""
    operations: tuple
    slack: float
    travel: float


@dataclass(frozen=True)
class ClassSearch:
    """plan: the ClassPlan, or None.  length_exact: no shorter plan is proven for the class (every
    shorter layer was searched in full).  searched_up_to: every plan of at most this many
    operations was searched in full and none is proven; None with a ``reason``: no plan of any
    length is (every set the class can reach was reached).  sets: sets reached."""
    plan: ClassPlan = None
    length_exact: bool = True
    searched_up_to: int = None
    sets: int = 0
    reason: str = None


class ZoneMaps:
    """The arrival function, the settling of each zone and each zone's class for one PoseBands."""

    def __init__(self, bands, num_classes, min_well_depth=0.0):
        self.bands, self.mech = bands, bands.mech
        zones = bands.zones
        self.Z = Z = len(zones)
        lo = np.array([z.lo for z in zones])
        hi = np.array([z.hi for z in zones])
        ends = np.empty(2 * Z)  # one turn from lo[0]: zone j ends at hi[j], region j at lo[j + 1]
        ends[0::2] = hi
        ends[1::2] = np.append(lo[1:], lo[0] + TWO_PI)
        arrive = np.empty(2 * Z, dtype=int)
        arrive[0::2] = np.arange(Z)
        arrive[1::2] = np.where(bands.region_rises, np.arange(Z), np.arange(Z) + 1)
        k = np.arange(-TURNS, TURNS + 1)
        self.steps = (ends[None, :] + TWO_PI * k[:, None]).ravel()        # (M,) lifted, increasing
        self.arrival = np.append((arrive[None, :] + Z * k[:, None]).ravel(), arrive[0] + Z * (TURNS + 1))
        unreliable = unreliable_zones(bands, min_well_depth)
        self.settle = np.zeros((Z, Z), dtype=bool)  # settle[j]: where a squeeze arriving in zone j rests
        for j in range(Z):
            self.settle[j, list(settle(bands, {j: None}, unreliable))] = True
        self.num_classes = num_classes
        self.zone_class = np.array([self.interval_class([(a, b)]) for a, b in zip(lo, hi)])
        self.e = bands.tol.jaw_error + 4.0 * ROUNDING_REL * self.mech.X_rev

    def critical(self, lo, hi):
        """(Ca, Cb), (M,) each: the translations (part units) at which the least (most) end of a roll
        from [lo, hi] crosses each step of the arrival (both increasing)."""
        m, b, s = self.mech, self.bands, self.steps
        Fs = m.F(s)
        Ca = Fs - m.F(lo) + b.envelope * np.abs(s - lo) + tilt_integral(b, np.full(s.shape, lo), s) + self.e
        Cb = Fs - m.F(hi) - b.envelope * np.abs(s - hi) - tilt_integral(b, np.full(s.shape, hi), s) - self.e
        return Ca, Cb

    def arrivals(self, A, B):
        """(C, Z) bool: the zones met by lifted arrival ranges [A, B] ((C, k) int each), unioned
        over k."""
        C = A.shape[0]
        out = np.zeros((C, self.Z), dtype=bool)
        span = B - A
        full = (span >= self.Z - 1).any(axis=1)
        rows = np.repeat(np.arange(C), A.shape[1])
        a, sp = A.ravel(), span.ravel()
        for d in range(int(min(sp.max(initial=0), self.Z - 1)) + 1):
            sel = sp >= d
            out[rows[sel], np.mod(a[sel] + d, self.Z)] = True
        out[full] = True
        return out

    def rest(self, arrived):
        """(C, Z) bool: where squeezes arriving in ``arrived`` ((C, Z) bool) come to rest."""
        return (arrived.astype(np.int32) @ self.settle.astype(np.int32)) > 0

    def squeeze(self, intervals):
        """(Z,) bool: where a squeeze from the lifted ``intervals`` [(lo, hi), ...] rests."""
        lo = np.array([a for a, _ in intervals])
        hi = np.array([b for _, b in intervals])
        A = self.arrival[np.searchsorted(self.steps, lo, side="left")]
        B = self.arrival[np.searchsorted(self.steps, hi, side="left")]
        return self.rest(self.arrivals(A[None, :], B[None, :]))[0]

    def interval_class(self, intervals):
        """The class every lifted interval [(lo, hi), ...] lies in the pose of (nearer one of its
        states than half the angle to the next state), or -1."""
        th, limit = self.mech.state_theta, pose_limits(self.mech)
        found = set()
        for lo, hi in intervals:
            far = np.array([reach(lo, hi, t) for t in th])
            s = int(np.argmin(far))
            if not far[s] < limit[s]:
                return -1
            found.add(s % self.num_classes)
        return found.pop() if len(found) == 1 else -1

    def goal_class(self, rows):
        """(C,) the class every zone of each row lies in the pose of, or -1."""
        cls = np.where(rows, self.zone_class[None, :], -2)
        top = cls.max(axis=1)
        low = np.where(rows, self.zone_class[None, :], np.iinfo(int).max).min(axis=1)
        return np.where((low == top) & (low >= 0), top, -1)


class _Rolls:
    """Every distinct roll from a set of sources (lifted intervals), within |x| <= window."""

    def __init__(self, maps, window, probes):
        self.maps, self.window, self.probes = maps, float(window), probes
        self._crit = {}

    def critical(self, key, lo, hi):
        if key not in self._crit:
            self._crit[key] = self.maps.critical(lo, hi)
        return self._crit[key]

    def from_sources(self, sources):
        """(x, slack, rows (C, Z) bool) for sources [(key, lo, hi), ...]."""
        crit = [self.critical(*s) for s in sources]
        Ca = np.array([c[0] for c in crit])
        Cb = np.array([c[1] for c in crit])
        W = self.window
        if self.probes is None:
            cuts = np.concatenate([Ca.ravel(), Cb.ravel()])
            cuts = np.unique(np.concatenate([[-W, W], cuts[np.abs(cuts) < W]]))
            lo, hi = cuts[:-1], cuts[1:]
            keep = hi - lo > MIN_CELL_REL * self.maps.mech.X_rev
            x, slack = 0.5 * (lo + hi)[keep], 0.5 * (hi - lo)[keep]
        else:
            x = np.asarray(self.probes, dtype=float)
            both = np.concatenate([Ca, Cb], axis=1)  # (2k, M) rows increasing
            slack = np.min(np.abs(both[:, :, None] - x[None, None, :]), axis=(0, 1))
        A = np.stack([self.maps.arrival[np.searchsorted(r, x, side="left")] for r in Ca], axis=1)
        B = np.stack([self.maps.arrival[np.searchsorted(r, x, side="left")] for r in Cb], axis=1)
        return x, slack, self.maps.rest(self.maps.arrivals(A, B))


def _packed(rows):
    """(C, W) uint64 bit rows of (C, Z) bool rows."""
    b = np.packbits(rows, axis=1)
    pad = (-b.shape[1]) % 8
    return np.ascontiguousarray(np.pad(b, ((0, 0), (0, pad)))).view(np.uint64)


def _holds_one(new, old, chunk=256):
    """(C,) bool: each packed row of ``new`` holds (is a superset of) some packed row of ``old``."""
    out = np.zeros(len(new), dtype=bool)
    if not len(old):
        return out
    for i in range(0, len(new), chunk):
        n = new[i:i + chunk]
        out[i:i + chunk] = ((old[None, :, :] & ~n[:, None, :]) == 0).all(axis=2).any(axis=1)
    return out


def class_search(maps, start, window, probes=None, max_length=12, verify=None):
    """The shortest plan proven for the class of ``maps`` (ZoneMaps) from every start of ``start``
    ("any" or "edges") with rolls |x| <= window (part units), among plans of at most
    ``max_length`` operations (ClassSearch).  verify(operations) -> bool proves a candidate
    plan (band replay on the plan itself); a candidate it refuses is passed over."""
    Z, rolls = maps.Z, _Rolls(maps, window, probes)
    rows, layer_of = [None], [0]  # nodes: (Z,) bool rows and their layers; node 0 is the start
    packed = np.zeros((0, (Z + 63) // 64), dtype=np.uint64)  # rows[1:], packed
    index = {}  # row bytes -> node
    src, dst, xs, slacks, is_roll, elayer = [], [], [], [], [], []  # edges

    def add(parent, layer, x, slack, out, roll):
        """Nodes and edges for the rows ``out`` ((C, Z) bool) reached from ``parent`` at ``layer``
        (by rolls x with their slack, or a squeeze); a row that holds one reached sooner is dropped."""
        nonlocal packed
        keys = [r.tobytes() for r in out]
        uniq = {}
        for i, k in enumerate(keys):
            if k in index and layer_of[index[k]] < layer:
                continue  # reached sooner
            uniq.setdefault(k, []).append(i)
        cand = [k for k in uniq if k not in index]
        if cand:
            new_rows = np.array([out[uniq[k][0]] for k in cand])
            older = packed[np.array(layer_of[1:]) < layer] if len(packed) else packed
            keep = ~_holds_one(_packed(new_rows), older)
            for k, r, ok in zip(cand, new_rows, keep):
                if ok:
                    index[k] = len(rows)
                    rows.append(r)
                    layer_of.append(layer)
            added = new_rows[keep]
            if len(added):
                packed = np.concatenate([packed, _packed(added)])
        for k, idx in uniq.items():
            if k not in index:
                continue
            for i in idx:
                src.append(parent)
                dst.append(index[k])
                xs.append(float(x[i]) if roll else 0.0)
                slacks.append(float(slack[i]) if roll else np.inf)
                is_roll.append(roll)
                elayer.append(layer - 1)

    m = maps.mech
    if start == "edges":
        windows = [(float(t - w), float(t + w)) for t, w in zip(m.edge_theta, maps.bands.window)]
        if maps.interval_class(windows) >= 0:
            return ClassSearch(plan=ClassPlan(operations=(), slack=np.inf, travel=0.0), searched_up_to=0)
        add(0, 1, [0.0], [np.inf], maps.squeeze(windows)[None, :], False)
        x, slack, out = rolls.from_sources([(("edge", k), a, b) for k, (a, b) in enumerate(windows)])
        add(0, 1, x, slack, out, True)
    else:
        add(0, 1, [0.0], [np.inf], maps.squeeze([(0.0, TWO_PI)])[None, :], False)
    zones = maps.bands.zones
    searched = 0  # every plan of at most this many operations was searched in full, none proven
    complete = True  # the newest layer holds every set a shortest plan may pass through
    for layer in range(1, max_length + 1):
        frontier = [i for i in range(1, len(rows)) if layer_of[i] == layer]
        if not frontier:
            return ClassSearch(searched_up_to=None if complete else searched, sets=len(rows) - 1,
                               reason=_exhausted(maps, rows[1:]) if complete else None)
        goals = [i for i in frontier if maps.goal_class(rows[i][None, :])[0] >= 0]
        if goals:
            plan = _best(len(rows), goals, src, dst, xs, slacks, is_roll, elayer, verify)
            if plan is not None:
                return ClassSearch(plan=plan, length_exact=complete, searched_up_to=layer - 1 if complete else searched,
                                   sets=len(rows) - 1)
        if complete:
            searched = layer
        if layer == max_length:
            break
        if len(frontier) > LAYER_CAP:
            complete = False
            frontier = sorted(frontier, key=lambda i: int(rows[i].sum()))[:LAYER_CAP]
        for i in frontier:
            members = np.flatnonzero(rows[i])
            x, slack, out = rolls.from_sources([(("zone", int(j)), zones[j].lo, zones[j].hi) for j in members])
            if len(x):
                add(i, layer + 1, x, slack, out, True)
    return ClassSearch(searched_up_to=searched, sets=len(rows) - 1, length_exact=complete)


def _exhausted(maps, rows):
    """Why no plan of any length is proven when every set reachable has been reached: a zone every
    reachable set holds that lies in no pose (it holds states of several classes), or in general."""
    always = np.logical_and.reduce(rows)
    for j in np.flatnonzero(always & (maps.zone_class < 0)):
        z = maps.bands.zones[j]
        if len(z.states) > 1:
            return (f"a member may rest anywhere in {z.lo:.4g}..{z.hi:.4g} rad, which holds states {list(z.states)} "
                    f"({z.why}), and no roll takes every member out of it")
    return (f"the search reached every set of zones plans can bring the class to ({len(rows)}), and none lies "
            f"in the pose of one class")


def _best(n_nodes, goals, src, dst, xs, slacks, is_roll, elayer, verify):
    """The best plan to one of ``goals`` that ``verify`` proves: the largest slack, then the least
    travel (planner/lexicographic.py), trying the GOALS_TRIED best goals in turn."""
    src, dst, lay = np.array(src), np.array(dst), np.array(elayer)
    slack, travel = np.array(slacks), np.abs(np.array(xs))
    roll = np.array(is_roll)
    scored = []
    for g in goals:
        found = best_path(n_nodes, 0, np.array([g]), src, dst, lay, [("max_min", slack), ("min_sum", travel)])
        if found is not None:
            scored.append((-found[1][0], found[1][1], found[0]))
    scored.sort(key=lambda s: (s[0], s[1]))
    for neg_slack, tr, path in scored[:GOALS_TRIED]:
        ops = tuple(Roll(x=xs[e]) if roll[e] else Squeeze() for e in path)
        if verify is None or verify(ops):
            return ClassPlan(operations=ops, slack=float(-neg_slack), travel=float(tr))
    return None
