"""An independent checker of squeezeroll certificates (``squeezeroll check CERT``): it re-derives
every claim from the part's vertices, importing only the standard library, python-flint and its own
modules (checker_input: the strict schema, the exact hull, the plan file; checker_records: the
certificate's records of itself and what is trusted; checker_friction: the friction claims).

Trusted (checker_records.TRUSTED lists the fields, docs/checker.md shows them): the vertices and
their unit, the plan's operations and start (bound to its plan file by sha256 when it is found), the
configuration (the question asked), the trajectory's speeds; rational arithmetic; FLINT's balls
(``arb``, outward rounding, 128 bits); and the model: a rigid convex polygon between parallel jaws
rolling without slip (F = integral of d moves by x), squeezes into the basin's state, the two-force
need |cot beta|, verify/landing.py's landing impulses, and models/pose_bands.py's bounds.
Derived: the hull (the exact convex hull of the vertices), edge orientations, contacts, states and
maxima from exact signs; the replay from every start (unreliable wells: a squeeze may end in the run
of shallow neighbours, depths in balls) with each roll's phases, end state and cell; the final set is
one class of the claimed symmetry (exactly by a half or quarter turn in rationals, else within
SYM_TOL in balls); margins; the need at every phase end and at speed; each guaranteed tolerance and
the judged class by the band replay re-run in balls at its bound; every verdict and recorded figure.
A comparison the balls cannot decide is named, never guessed; with gravity or adhesion the need over
each whole phase by subdivision (the two contact forces are unique).
"""
import bisect
import functools
import itertools
import json
import math
import os
import sys

from flint import arb, ctx

from squeezeroll.verify import checker_friction as friction, checker_records as records
from squeezeroll.verify.checker_input import (Malformed, Q, Refuted, Undecided, bind_plan, cross, hull_against_exact,
                                              outline_moments, outline_rings, part_sha256, plan_file, validate)
from squeezeroll.verify.checker_records import AGREE_REL, agree as _agree, ball, num as _num

from squeezeroll.verify.checker_bias import bias_cells_fact
from squeezeroll.verify.checker_pose import final_pose

ctx.prec = 128
#: models/wells.py SHALLOW_WELL_FRACTION: a well shallower than this fraction of the diameter is shallow.
SHALLOW_WELL_FRACTION = 1e-3
TWO_PI = 2 * arb.pi()
#: squeezeroll takes edge orientations closer than 1e-9 rad as one: the checker too when certainly
#: within MERGE_RAD (the two agree to round-off), apart beyond NEAR_PARALLEL_RAD; between, undecided.
MERGE_RAD, NEAR_PARALLEL_RAD = 1e-13, 1e-8
#: models/pose_bands.py RESOLUTION_RAD: every window and contact line's turn is widened by it.
BAND_PAD = arb(Q(4e-9))
#: planner/band_replay.py: each roll's jaw error is widened by this fraction of X_rev (its round-off).
BAND_ROUND_REL = arb(Q(4e-12))
#: Steps of the search for a tolerance class's roll ends, and then of making them safe.
NEWTON_STEPS = 8
#: A pose band (rad) the certificate claims must agree with the balls to this.
POSE_AGREE_RAD = 1e-9
#: Rolls longer than this many turns are beyond any plan squeezeroll makes; not checked.
MAX_TURNS = 4
#: models/symmetry.py SYM_TOL: a part whose phases repeat to this (rad, and relative lengths) is
#: taken as symmetric; a rational part can be exactly so only by pi or pi/2 (Niven's theorem).
SYM_TOL = 1e-7


#: How a fact line names a claim this checker does not decide, and a field it takes as given (the
#: report shows them so).
NOT_CHECKED, TRUSTED = "not checked: ", "trusted: "


def _lt(a, b, what):
    """a < b for balls (or rationals), decided, else Undecided naming ``what``."""
    a, b = arb(a), arb(b)
    if a < b or a >= b:
        return a < b
    raise Undecided(f"{what} ({ball(a)} against {ball(b)})")


def _arg_cmp(u, v):
    """Exact order of the arguments in [0, 2 pi) of two vectors (0: the same direction)."""
    half_u, half_v = (0 if w[1] > 0 or (w[1] == 0 and w[0] > 0) else 1 for w in (u, v))
    c = cross(u, v)
    return half_u - half_v if half_u != half_v else (-1 if c > 0 else (1 if c < 0 else 0))


class Hull:
    """The exact mechanics of a convex polygon.  Group k is the k-th edge orientation by theta in
    [0, 2 pi); phase k runs from group k to k + 1 with lower/upper contact vertices LU[k] and
    w[k] = U - L; F[k] is F at group k with F[0] = 0."""

    def __init__(self, vertices):
        V = [(Q(x), Q(y)) for x, y in vertices]
        n = len(V)
        if n < 3 or min(range(n), key=lambda i: V[i]) != 0:
            raise Refuted("the hull needs 3 or more vertices, vertex 0 the one with the smallest x, then y")
        E = [(V[(i + 1) % n][0] - V[i][0], V[(i + 1) % n][1] - V[i][1]) for i in range(n)]
        wraps = sum(_arg_cmp(E[(i + 1) % n], E[i]) < 0 for i in range(n))  # a simple polygon turns once
        if any(cross(E[i], E[(i + 1) % n]) <= 0 for i in range(n)) or wraps != 1:
            raise Refuted("the hull is not a strictly convex, counter-clockwise polygon turning once")
        self.V, self.n = V, n
        # [e, j]: R(theta) u points along +x for u = edge e (j = 0) or its opposite (j = 1), so
        # theta is the argument of g = (u_x, -u_y).
        items = [it for e, u in enumerate(E) for it in ((e, 0, (u[0], -u[1])), (e, 1, (-u[0], u[1])))]
        items.sort(key=functools.cmp_to_key(lambda a, b: _arg_cmp(a[2], b[2])))
        self.g, jaws = [], []
        for e, j, g in items:  # one group when certainly nearer than the tool's 1e-9 rad (MERGE_RAD)
            if self.g and (_arg_cmp(self.g[-1], g) == 0 or self._theta(g) - self._theta(self.g[-1]) < MERGE_RAD):
                jaws[-1][j] = e
                continue
            self.g.append(g)
            jaws.append({j: e})
        if len(self.g) > 1 and self._theta(self.g[0]) + TWO_PI - self._theta(self.g[-1]) < MERGE_RAD:
            jaws[0] = {**jaws.pop(), **jaws[0]}  # across 2 pi: the tool's group at 0 (its last edge on a jaw)
            self.g.pop()
        self.K = K = len(self.g)
        self.label = [[d[0], 0] if 0 in d else [d[1], 1] for d in jaws]
        self.flat = jaws  # per group {jaw: the edge flat on it}
        theta = [self._theta(g) for g in self.g] + [self._theta(self.g[0]) + 2 * arb.pi()]
        for k in range(K):
            if not theta[k + 1] - theta[k] > NEAR_PARALLEL_RAD:
                raise Undecided(f"the edge orientations {self.label[k]} and {self.label[(k + 1) % K]} lie within "
                                f"{NEAR_PARALLEL_RAD:g} rad: the certificate's model takes such edges as parallel, "
                                f"the exact hull does not")
        self.LU, self.w = self._contacts(theta), []
        for L, U in self.LU:
            self.w.append((V[U][0] - V[L][0], V[U][1] - V[L][1]))
        # cot beta at group k with the contacts of phase p: d'/d there, an exact rational.
        self.cot_after = [self._cot(k, k) for k in range(K)]
        self.cot_before = [self._cot(k, (k - 1) % K) for k in range(K)]
        self.states = [k for k in range(K) if self.cot_before[k] < 0 < self.cot_after[k]]
        F = [arb(0)]
        for k in range(K):  # each phase adds |w| (cos beta_start - cos beta_end)
            F.append(F[-1] + self.wcos(k, k) - self.wcos((k + 1) % K, k))
        self.X_rev, self.F = F[-1], F[:-1]
        # A maximum of d inside phase k, where beta passes pi/2: F_k + |w| cos beta_start.
        self.maxima = [(k, self.F[k] + self.wcos(k, k)) for k in range(K)
                       if self.cot_after[k] > 0 > self.cot_before[(k + 1) % K]]
        if not self.states or len(self.maxima) != len(self.states):
            raise Refuted("the states and the maxima of d do not alternate")
        self.norm_w = [arb(wx * wx + wy * wy).sqrt() for wx, wy in self.w]  # |w_k|: d at a maximum in phase k
        self.theta = theta

    def _contacts(self, theta):
        """[L, U] of each phase: phase 0's lowest and highest vertices by a scan in balls, each later
        one's by the walk round the groups (an edge flat on a jaw hands its contact to its other end)."""
        V, n, K = self.V, self.n, self.K
        mid = (theta[0] + theta[1]) / 2
        y = [mid.sin() * arb(vx) + mid.cos() * arb(vy) for vx, vy in V]
        L, U = min(range(n), key=lambda i: y[i].mid()), max(range(n), key=lambda i: y[i].mid())
        if not all(i == L or y[L] < y[i] for i in range(n)) or not all(i == U or y[i] < y[U] for i in range(n)):
            raise Undecided("the contact vertices of phase 0")
        out, now = [[L, U]], [L, U]
        for k in list(range(1, K)) + [0]:
            for jaw, e in self.flat[k].items():
                ends = (e, (e + 1) % n)
                if now[jaw] not in ends:
                    raise Undecided(f"the contacts at the edge orientation {self.label[k]}")
                now[jaw] = ends[1] if now[jaw] == ends[0] else ends[0]
            out.append(list(now))
        if out.pop() != out[0]:
            raise Undecided("the contacts round one turn")
        return out

    def d_at(self, k):
        """The jaw distance d at group k (part units): |w| sin beta with the contacts of phase k."""
        (gx, gy), (wx, wy) = self.g[k], self.w[k]
        return arb(gy * wx + gx * wy) / arb(gx * gx + gy * gy).sqrt()

    def symmetric(self, order):
        """How d(theta + 2 pi / order) = d(theta): "exactly" (a rational half or quarter turn maps each
        phase's contact vector onto the one K / order on), or "within" SYM_TOL by models/symmetry.py's
        test in balls (each phase's span, |w| / max |w| and starting beta); else Refuted."""
        K = self.K
        if order < 2 or K % order or len(self.states) % order:
            raise Refuted(f"{order}-fold symmetry: {K} edge orientations and {len(self.states)} states do not divide")
        s = K // order
        if {(k + s) % K for k in self.states} != set(self.states):
            raise Refuted(f"{order}-fold symmetry: turning by 2 pi / {order} does not map the states onto states")
        if order in (2, 4):  # R(2 pi / order) is rational: compare exactly (R(-phi) w_k = w_(k+s))
            turn, back = ((lambda v: (-v[0], -v[1])),) * 2 if order == 2 else ((lambda v: (-v[1], v[0])), (lambda v: (v[1], -v[0])))
            if all(self.w[(k + s) % K] == back(self.w[k]) and _arg_cmp(turn(self.g[k]), self.g[(k + s) % K]) == 0
                   for k in range(K)):
                return "exactly"
        top = max(self.norm_w, key=lambda a: a.mid())
        rows = [(self.theta[k + 1] - self.theta[k], self.norm_w[k] / top,
                 (self.wcos(k, k) / self.norm_w[k]).acos()) for k in range(K)]
        worst = max((abs(a - b) for k in range(K) for a, b in zip(rows[k], rows[(k + s) % K])), key=lambda a: a.upper())
        if worst <= arb(SYM_TOL):
            return f"within the model's tolerance {SYM_TOL:g} (phases differ by at most {_num(worst.upper())})"
        if worst > arb(SYM_TOL):
            raise Refuted(f"the part is not {order}-fold symmetric: its phases differ by {_num(worst)} > {SYM_TOL:g}")
        raise Undecided(f"whether the part is {order}-fold symmetric to {SYM_TOL:g} ({ball(worst)})")

    @staticmethod
    def _theta(g):
        """The argument of g in [0, 2 pi), its branch decided exactly."""
        if g[1] == 0:
            return arb(0) if g[0] > 0 else arb.pi()
        t = arb.atan2(arb(g[1]), arb(g[0]))
        return t if g[1] > 0 else t + 2 * arb.pi()

    def _cot(self, k, p):
        (gx, gy), (wx, wy) = self.g[k], self.w[p]
        return (gx * wx - gy * wy) / (gy * wx + gx * wy)

    def wcos(self, k, p):
        """|w_p| cos beta at group k with the contacts of phase p: (g . (w_x, -w_y)) / |g|."""
        (gx, gy), (wx, wy) = self.g[k], self.w[p]
        return arb(gx * wx - gy * wy) / arb(gx * gx + gy * gy).sqrt()

    def roll(self, k0, x):
        """(end F value Y, phases passed, two-force needs, landings) of a roll by x (exact) from group
        k0: the needs are the largest |cot beta| at the start and the phase ends inside, and at the
        end; a landing is (group, travel) of each phase end inside (travel = |F there - F at k0|)."""
        K, Y = self.K, self.F[k0] + arb(x)
        forward = x > 0
        if abs(arb(x)) > MAX_TURNS * self.X_rev:
            raise Undecided(f"a roll by {float(x):g}: longer than {MAX_TURNS} turns, beyond any plan")
        k, q = k0, 0
        phases, landings = [k0 if forward else (k0 - 1) % K], []
        need = arb(abs(self.cot_after[k0] if forward else self.cot_before[k0]))
        while True:
            nk, nq = ((k + 1) % K, q + (k + 1 == K)) if forward else ((k - 1) % K, q - (k == 0))
            pos = self.F[nk] + nq * self.X_rev
            if not (_lt(pos, Y, "where a roll ends against an edge orientation") if forward
                    else _lt(Y, pos, "where a roll ends against an edge orientation")):
                break
            need = max(need, arb(abs(self.cot_before[nk])), arb(abs(self.cot_after[nk])), key=lambda a: a.mid())
            k, q = nk, nq
            phases.append(k if forward else (k - 1) % K)
            landings.append((nk, abs(pos - self.F[k0])))
        p = phases[-1]
        start, sq = (k, q) if forward else (nk, nq)  # the group where phase p begins
        c = (self.wcos(start, p) - (Y - self.F[start] - sq * self.X_rev)) / self.norm_w[p]  # cos beta at the end
        end = abs(c) / (1 - c * c).sqrt()
        turn = c.acos() - (self.wcos(p, p) / self.norm_w[p]).acos()  # from theta_p to the roll's end
        self.arcs = [(i, self.theta[i], self.theta[i + 1]) for i in phases[:-1]] + \
            [(p, self.theta[p], self.theta[p] + turn) if forward else (p, self.theta[p] + turn, self.theta[p + 1])]
        return Y, [self.LU[i] for i in phases], (need, end), landings

def _asin(r):
    """asin of a ball r >= 0, or None (an unbounded turn) unless r < 1 is proven."""
    return r.asin() if r < 1 else None


def _top(balls):
    """A ball holding the largest of ``balls``."""
    return functools.reduce(arb.max, list(balls))


def _near(t, centre):
    """t lifted by whole turns to within half a turn of centre (decided on midpoints)."""
    return t + TWO_PI * round(float(((centre - t) / TWO_PI).mid()))


def _within(lo, width, centre):
    """Whether the angles [lo, lo + width] lie strictly within pi/2 of centre, proven."""
    t = lo - centre + arb.pi() / 2
    t -= TWO_PI * int(float((t / TWO_PI).mid()) // 1)
    return bool(t > 0 and t + width < arb.pi())


def _meets(a, b, lo, hi):
    """Whether [a, b] may meet [lo, hi] + 2 pi k for some k (not proven apart)."""
    k0 = round(float(((a - hi) / TWO_PI).mid()))
    return any(not (lo + k * TWO_PI > b) and not (hi + k * TWO_PI < a) for k in (k0 - 1, k0, k0 + 1))


class Bands:
    """models/pose_bands.py's zones of a tolerance class (vertex error D, etch bias B: part units; jaw
    tilt G: rad) and planner/band_replay.py on them, in balls.  Choices made on midpoints (merging,
    lifting) only widen what may happen; every sign the proof rests on is proven."""

    def __init__(self, h, D, B, G):
        D, B, G = (arb(Q(v)) for v in (D, B, G))
        self.h, self.D, self.B, self.G, K, n = h, D, B, G, h.K, h.n
        V = self.V = [(arb(x), arb(y)) for x, y in h.V]
        e = [(V[(i + 1) % n][0] - V[i][0], V[(i + 1) % n][1] - V[i][1]) for i in range(n)]
        a = [(ex * ex + ey * ey).sqrt() for ex, ey in e]
        nrm = [(ey / ai, -ex / ai) for (ex, ey), ai in zip(e, a)]  # outward normals
        w = [tuple((nrm[i - 1][c] + nrm[i][c]) / (1 + nrm[i - 1][0] * nrm[i][0] + nrm[i - 1][1] * nrm[i][1]) for c in (0, 1))
             for i in range(n)]  # each vertex's move per unit bias
        self.wn = [(x * x + y * y).sqrt() for x, y in w]
        growth = [abs(((w[(i + 1) % n][0] - w[i][0]) * e[i][0] + (w[(i + 1) % n][1] - w[i][1]) * e[i][1]) / a[i]) for i in range(n)]
        emin = [ai - B * gi for ai, gi in zip(a, growth)]
        emax = [ai + B * gi + 2 * D for ai, gi in zip(a, growth)]
        self.reason = None if all(m > 2 * D for m in emin) else "an edge may collapse"
        self.env = 2 * D + B * _top(self.wn[L] + self.wn[U] for L, U in h.LU)
        self.d_min = functools.reduce(arb.min, (h.d_at(k) for k in range(K)))
        self.half, self.rate = [], []
        for k in range(K):
            turns = [_asin(2 * D / emin[edge]) if emin[edge] > 0 else None for edge in h.flat[k].values()]
            self.half.append(None if None in turns else _top(turns) + (self.G if 1 in h.flat[k] else 0) + BAND_PAD)
            self.rate.append(emax[h.flat[k][1]] * self.G.sin() if 1 in h.flat[k] else arb(0))
        self.tilt_h = _top(self.rate)
        if self.reason is None and (None in self.half or not self.env + self.tilt_h < self.d_min / 2):
            self.reason = "the jaw distance may change by half its least value"
        self.beta = [(h.wcos(p, p) / h.norm_w[p]).acos() for p in range(K)]
        self.th_f = [float(t.mid()) for t in h.theta[:K]]
        self.zones = self._zones() if self.reason is None else []

    def turn(self, L, U):
        """The largest turn (rad) of the contact line from vertex L to U over the class, or None."""
        (xl, yl), (xu, yu) = self.V[L], self.V[U]
        length = ((xu - xl) * (xu - xl) + (yu - yl) * (yu - yl)).sqrt()  # (a ball ** 2 is NaN when it holds 0)
        grow = self.B * (self.wn[L] + self.wn[U])
        t = _asin((2 * self.D + grow) / (length - grow)) if length - grow > 0 else None
        return None if t is None else t + BAND_PAD

    def phase_of(self, t):
        """(phase p, t - theta_p, turns q) of the orientation t."""
        th = self.h.theta
        q = math.floor(float(((t - th[0]) / TWO_PI).mid()))
        u = t - q * TWO_PI
        p = max(bisect.bisect_right(self.th_f, float(u.mid())) - 1, 0)
        return p, u - th[p], q

    def F(self, t):
        """F at the orientation t (part units): F_p + |w_p| (cos beta_p - cos(beta_p + t - theta_p))."""
        h = self.h
        p, r, q = self.phase_of(t)
        if not (r >= 0 and r <= h.theta[p + 1] - h.theta[p]):
            raise Undecided("the phase of an end of a pose band")
        return h.F[p] + q * h.X_rev + h.wcos(p, p) - h.norm_w[p] * (self.beta[p] + r).cos()

    def _zones(self):
        h, K = self.h, self.h.K
        pieces = [(h.theta[k] - self.half[k], h.theta[k] + self.half[k], [k], []) for k in range(K)]
        for p in range(K):  # where the turned contact line of phase p may be vertical
            tau = self.turn(*h.LU[p])
            if tau is None:
                self.reason = "a contact line may collapse"
                return []
            lo = (h.theta[p] + arb.pi() / 2 - tau - self.beta[p]).max(h.theta[p])
            hi = (h.theta[p] + arb.pi() / 2 + tau - self.beta[p]).min(h.theta[p + 1])
            if not lo > hi:
                pieces.append((lo, hi, [], [p]))
        shifted = [(lo - q, hi - q, ks, ps) for lo, hi, ks, ps in pieces
                   for q in [TWO_PI * int(float((lo / TWO_PI).mid()) // 1)]]
        merged = []  # on the circle, as pose_bands._merge_circular: joined unless proven apart

        def join(into, hi, ks, ps):
            into[1], into[2], into[3] = into[1].max(hi), into[2] + ks, into[3] + ps
        for lo, hi, ks, ps in sorted(shifted, key=lambda z: z[0].mid()):
            if merged and not lo > merged[-1][1]:
                join(merged[-1], hi, ks, ps)
            else:
                merged.append([lo, hi, list(ks), list(ps)])
        while len(merged) > 1 and not merged[-1][1] < merged[0][0] + TWO_PI:
            first = merged.pop(0)
            join(merged[-1], first[1] + TWO_PI, first[2], first[3])
        if not merged[-1][1] - merged[-1][0] < TWO_PI:
            self.reason = "the windows cover every orientation"
            return []
        ask = [c for c in merged if not c[3] and not any(k in h.states for k in c[2])]
        certain = self._certain(ask)
        zones = [c for c in merged if not any(c is a for a, sure in zip(ask, certain) if sure)]
        rises = [self._rises(z[1], nxt[0] + (TWO_PI if j == len(zones) - 1 else 0))
                 for j, (z, nxt) in enumerate(zip(zones, zones[1:] + zones[:1]))]
        return [(lo, hi, rises[j - 1], rises[j], bool(ks) or (not rises[j - 1] and rises[j]),
                 sorted(h.states.index(k) for k in ks if k in h.states)) for j, (lo, hi, ks, _) in enumerate(zones)]

    def _certain(self, clusters):
        """For each cluster of windows: whether every candidate contact line, where both its ends may
        be contacts, keeps one side of vertical, the same side for all (proven)."""
        h, K, out = self.h, self.h.K, []
        for lo, hi, ks, _ in clusters:
            mid = (lo + hi) / 2
            ks = sorted(ks, key=lambda k: _near(h.theta[k], mid).mid())
            phases = [(ks[0] - 1) % K] + ks
            ranges = {}
            for jaw in (0, 1):
                for i, p in enumerate(phases):
                    key, v = (jaw, h.LU[p][jaw]), h.LU[p][jaw]
                    at = _near(h.theta[p], mid)
                    begin = at - self.half[p] if i > 0 and h.LU[phases[i - 1]][jaw] != v else None if i == 0 else ranges[key][0]
                    end = None if i == len(phases) - 1 else _near(h.theta[phases[i + 1]], mid) + self.half[phases[i + 1]]
                    ranges[key] = (begin, end)
            rising = falling = True
            rows = 0
            for (l, (la, lb)), (u, (ua, ub)) in itertools.product(*([(v, r) for (j, v), r in ranges.items() if j == jaw]
                                                                    for jaw in (0, 1))):
                r0 = functools.reduce(arb.max, [lo] + [x for x in (la, ua) if x is not None])
                r1 = functools.reduce(arb.min, [hi] + [x for x in (lb, ub) if x is not None])
                if r0 > r1:  # not both contacts anywhere in the cluster
                    continue
                rows, tau = rows + 1, self.turn(l, u)
                if tau is None:
                    rising = falling = False
                    continue
                start = arb.atan2(arb(h.V[u][1] - h.V[l][1]), arb(h.V[u][0] - h.V[l][0])) + r0 - tau
                rising &= _within(start, r1 - r0 + 2 * tau, arb(0))
                falling &= _within(start, r1 - r0 + 2 * tau, arb.pi())
            out.append((rising or falling, rows > 0))
        # a cluster without a candidate line knows nothing, and then (as certify) none is certain
        return [sure for sure, _ in out] if all(rows for _, rows in out) else [False] * len(out)

    def _rises(self, a, b):
        """Whether d rises over the region (a, b) between two zones: the drawing's d' at the middle of
        each piece between edge orientations, each sign proven and all the same."""
        h = self.h
        cuts = sorted((_near(h.theta[k], (a + b) / 2) for k in range(h.K)), key=lambda c: c.mid())
        pts = [a] + [c for c in cuts if a.mid() < c.mid() < b.mid()] + [b]
        signs = set()
        for u, v in zip(pts, pts[1:]):
            p, r, _ = self.phase_of((u + v) / 2)
            c = (self.beta[p] + r).cos()
            if not (c > 0 or c < 0):
                raise Undecided("the sign of d' between two pose bands")
            signs.add(bool(c > 0))
        if len(signs) != 1:
            raise Undecided("d changes direction between two pose bands")
        return signs.pop()


    def tilt(self, u, v):
        """The most a tilt changes the integral of d between u and v: the upper windows' overlap with
        [u, v] (at most G of each) times the flat edge's height change there."""
        if not self.G > 0:
            return arb(0)
        a, b, out = u.min(v), u.max(v), arb(0)
        af, bf = float(a.mid()), float(b.mid())  # (which lifts of each window may meet [a, b])
        for k in (k for k in range(self.h.K) if self.rate[k] > 0):
            for lift in range(math.floor(af / math.tau) - 1, math.floor(bf / math.tau) + 2):
                cf, hf = self.th_f[k] + lift * math.tau, float(self.half[k].mid())
                if cf - hf < bf + 1e-6 and cf + hf > af - 1e-6:  # (else far apart: no overlap)
                    c = self.h.theta[k] + lift * TWO_PI
                    out += (b.min(c + self.half[k]) - a.max(c - self.half[k])).max(arb(0)).min(self.G) * self.rate[k]
        return out

    def roll_end(self, theta0, x, lowest):
        """An orientation no member rolled from theta0 by x (balls; part units) ends below (lowest) or
        above: where the bound on the travel (d +- envelope, the tilt's windows) reaches x, proven
        on the safe side (the bound's slope is at least d_min - envelope - tilt)."""
        forward = x > 0
        step, sign = (1 if forward else -1), (1 if lowest == forward else -1)
        target, slope = abs(x), self.d_min - self.env - self.tilt_h
        F0 = self.F(theta0)

        def residual(t):
            theta = theta0 + step * t
            return step * (self.F(theta) - F0) + sign * (self.env * t + self.tilt(theta0, theta)) - target
        t, below, above = 0.0, 0.0, float((target / slope).mid()) * 2  # the residual rises at least at slope
        for _ in range(4 * NEWTON_STEPS):  # on midpoints: where to look; Newton kept in its bracket
            res, (p, r, _) = float(residual(arb(t)).mid()), self.phase_of(theta0 + step * arb(t))
            below, above = (t, above) if res < 0 else (below, t)
            new = t - res / float((self.h.norm_w[p] * (self.beta[p] + r).sin() + sign * self.env).max(slope).mid())
            new = new if below < new < above else 0.5 * (below + above)
            t, done = new, abs(new - t) <= 1e-15 * (1 + t)
            if done:
                break
        for _ in range(NEWTON_STEPS):  # proven: residual <= 0 (the least turn) or >= 0 (the most)
            r = residual(arb(t))
            if (r <= 0) if sign > 0 else (r >= 0):
                return theta0 + step * arb(t)
            delta = float(((r.upper() if sign > 0 else r.lower()) / slope.lower()).mid()) * (1 + 1e-9)
            t = max(t - delta, 0.0) if t - delta != t else math.nextafter(t, -math.inf if delta > 0 else math.inf)
        raise Undecided("where a tolerance class's roll ends")

    def meeting(self, a, b):
        """Zones a squeeze from orientations in [a, b] may first arrive in: those [a, b] meets and
        those its regions run into downhill."""
        Z, out = len(self.zones), set()
        if not b - a < TWO_PI:
            return set(range(Z))
        for j, (lo, hi, _, rise_after, _, _) in enumerate(self.zones):
            out |= {j} if _meets(a, b, lo, hi) else set()
            if _meets(a, b, hi, self.zones[(j + 1) % Z][0] + (TWO_PI if j == Z - 1 else 0)):  # the region after zone j
                out.add(j if rise_after else (j + 1) % Z)
        return out

    def replay(self, ops, start, final, jaw_error, depths, min_depth):
        """planner/band_replay.py's replay: the largest distance (rad) a member ends from the final
        class's nearest state, or None when some final zone is not proven inside its pose (every
        point of it: verify/checker_pose.py, a test of its own)."""
        h, Z = self.h, len(self.zones)
        if not Z:
            return None
        shallow = [min_depth > 0 and (len(z[5]) != 1 or not depths[z[5][0]] - 2 * self.env >= arb(Q(min_depth)))
                   for z in self.zones]
        current = [(h.theta[k] - self.half[k], h.theta[k] + self.half[k]) for k in range(h.K)] if start == "edges" else None
        e = arb(Q(jaw_error)) + BAND_ROUND_REL * h.X_rev
        for op in ops:
            if op["op"] == "squeeze":
                entry = set(range(Z)) if current is None else set().union(*(self.meeting(a, b) for a, b in current))
            elif current is None:
                return None
            else:
                x = arb(Q(op["x"]))
                entry = set().union(*(self.meeting(self.roll_end(a, x - e, True), self.roll_end(b, x + e, False))
                                      for a, b in current))
            stops, stack, seen = set(), list(entry), set()
            while stack:  # settle: downhill out of each zone, and past an unreliable well
                j = stack.pop()
                if j in seen:
                    continue
                seen.add(j)
                _, _, before, after, can_stop, _ = self.zones[j]
                stack += [(j + 1) % Z] * (not after) + [(j - 1) % Z] * before
                if can_stop:
                    stops.add(j)
                    for step in (1, -1) if shallow[j] else ():
                        k = (j + step) % Z
                        while not self.zones[k][4] and k != j:
                            k = (k + step) % Z
                        stack.append(k)
            current = [self.zones[j][:2] for j in sorted(stops)]
        if current is None:
            return None
        width = final_pose(current, [h.theta[k] for k in h.states], final)
        if width is None:
            self.reason = "a final zone is not proven inside the pose of a final state"
        return width


class Checker:
    def __init__(self, cert, plan=None, plan_note=None):
        """cert: a certificate dict (checker_input.validate passed); plan: the plan file it names (a dict), or
        None with ``plan_note`` saying why not."""
        self.cert, self.ev, part = cert, cert["evidence"], cert["part"]
        self.ops, self.start = cert["plan"]["operations"], cert["plan"]["start"]
        self.plan, self.plan_class = plan, False if plan is None else bind_plan(cert, plan)
        self.notes = [NOT_CHECKED + plan_note] if plan_note else []  # lines said after the claims
        if part_sha256(part) != part["sha256"]:
            raise Refuted("part.sha256 is not the fingerprint of part.units and part.vertices")
        self.notes += [TRUSTED + note for note in [hull_against_exact(part["vertices"], part["hull"])] if note]
        h = self.h = Hull(part["hull"])
        self.num_states = len(h.states)
        if self.ev["states"] != [h.label[k] for k in h.states]:
            raise Refuted(f"the evidence's states {self.ev['states']} are not the hull's "
                          f"{[h.label[k] for k in h.states]}")
        # Basin of state i: between the maxima just below and just above it (lifted).
        mx = [f for _, f in sorted(h.maxima, key=lambda km: km[1].mid())]
        self.basins = []
        mx_mid = [float(f.mid()) for f in mx]
        for i, k in enumerate(h.states):
            j = bisect.bisect_left(mx_mid, float(h.F[k].mid())) - 1  # the last maximum below, proven next
            if j >= 0:  # else below the first maximum: the basin wraps from the last one, a period down
                lo, hi = mx[j], mx[j + 1] if j + 1 < len(mx) else mx[0] + h.X_rev
            else:
                j, lo, hi = len(mx) - 1, mx[-1] - h.X_rev, mx[0]
            if not _lt(lo, h.F[k], "a maximum of d against a state") or not _lt(h.F[k], hi, "a state against a maximum of d"):
                raise Refuted(f"state {i} has no maximum of d above it in its basin")
            self.basins.append((j, lo, hi))
        if sorted(b[0] for b in self.basins) != list(range(self.num_states)):
            raise Refuted("each basin of d must hold exactly one state")
        self.basin_lo = [float(lo.mid()) for _, lo, _ in self.basins]
        # A state's well: d at the lower of the maxima around it less d at it (part units).
        phase = [k for k, _ in sorted(h.maxima, key=lambda km: km[1].mid())]
        self.depths = [h.norm_w[phase[j]].min(h.norm_w[phase[(j + 1) % len(phase)]]) - h.d_at(k)
                       for (j, _, _), k in zip(self.basins, h.states)]
        self.diameter = _top(h.norm_w[k] for k in phase)  # the largest d, at a maximum

    def basin_of(self, Y):
        """(state, distance down to the maximum below, up to the one above) of the F value Y."""
        h, m = self.h, self.num_states
        q0 = int(float((Y - self.basins[0][1]).mid()) // float(h.X_rev.mid()))
        for q in (q0 - 1, q0, q0 + 1):  # the basins are sorted: look near where Y falls, decide there
            near = bisect.bisect_right(self.basin_lo, float((Y - q * h.X_rev).mid())) - 1
            for i in (c for c in (near - 1, near, near + 1) if 0 <= c < m):
                _, lo, hi = self.basins[i]
                if _lt(lo + q * h.X_rev, Y, "an F value against a maximum of d") and \
                        _lt(Y, hi + q * h.X_rev, "an F value against a maximum of d"):
                    return i, Y - lo - q * h.X_rev, hi + q * h.X_rev - Y
        raise Refuted("an F value lies in no basin")

    def run(self):
        h, cert, ev = self.h, self.cert, self.ev
        records.configuration(cert)
        self.outline = outline_moments(outline_rings(cert["part"]))
        records.outline_figures(cert, self.outline)
        records.unit_figures(cert, h, self.outline)
        self.judged = records.judged_class(cert, self.plan_class, self.notes)
        self.resolution = records.resolution(h, cert["mechanical_symmetry_order"])
        self.resolution_f = float(self.resolution.mid())
        _agree(cert["margin_resolution"], self.resolution, h.X_rev.mid(), "margin_resolution")
        spread = self._spread(ev["min_well_depth"])
        if len(ev["basins"]) != self.num_states:
            raise Refuted(f"the evidence has {len(ev['basins'])} basins for {self.num_states} states")
        for i, ((lo, hi), (_, blo, bhi)) in enumerate(zip(ev["basins"], self.basins)):
            _agree(lo, blo - h.F[h.states[i]], h.X_rev.mid(), f"the basin of state {i} (below)")
            _agree(hi, bhi - h.F[h.states[i]], h.X_rev.mid(), f"the basin of state {i} (above)")
        if len(ev["operations"]) != len(self.ops):
            raise Refuted("the evidence has another number of operations than the plan")
        if self.start == "edges":
            current = [("edge", k) for k in range(h.K)]
        elif self.ops and self.ops[0]["op"] == "squeeze":
            current = None  # unknown: the grasp squeeze takes it to some state, and every state is met
        else:
            raise Refuted("a plan for start 'any' must begin with the grasp squeeze")
        if len(cert["replay"]["sets"]) != len(self.ops):
            raise Refuted(f"replay.sets: {len(cert['replay']['sets'])} sets for {len(self.ops)} operations")
        margin, needs, sets, rolls, arcs, self.froms, cache, seen = None, [], [], {}, [], [], {}, {}
        for i, (op, eop) in enumerate(zip(self.ops, ev["operations"]), start=1):
            if eop["op"] != op["op"]:
                raise Refuted(f"operation {i}: the evidence is for a {eop['op']}, the plan has a {op['op']}")
            if op["op"] == "squeeze":  # a set of states stays; an edge orientation goes to its basin's state
                after = set(range(self.num_states)) if current is None else \
                    {k if kind == "state" else self._squeeze(k) for kind, k in current}
            else:
                if eop["x"] != op["x"] or len(eop["from"]) != len(current):
                    raise Refuted(f"operation {i}: the evidence is for another roll or other orientations")
                key = (op["x"], tuple(current))
                if key in seen and seen[key][0] == eop["from"]:  # the same roll from the same set, the same evidence
                    after, derived = seen[key][1], seen[key][2]
                else:
                    after, derived = set(), []
                    for (kind, idx), e in zip(current, eop["from"]):
                        margin = self._roll_from(i, op["x"], kind, idx, e, cache, margin, needs, arcs)
                        derived.append(cache[self.k0(kind, idx), op["x"]])
                        after.add(derived[-1][4])
                    seen[key] = (eop["from"], after, derived)
                for (kind, idx), (*_, top, uppers, first) in zip(current, derived):
                    what = self.what(i, kind, idx)
                    rolls.setdefault(i, []).append((what, top, uppers))
                    state = idx if kind == "state" else "edge orientation [{}, {}]".format(*h.label[idx])
                    self.froms.append((i, what, first, top, state, h.theta[self.k0(kind, idx)]))
            if spread:  # a squeeze ending in a shallow well may end in the run of shallow neighbours around it
                m = self.num_states
                after = {t % m for u in after for t in range(u - spread[u][0], u + spread[u][1] + 1)}
            current = [("state", s) for s in sorted(after)]
            sets.append(sorted(after))
            if sets[-1] != cert["replay"]["sets"][i - 1]:
                raise Refuted(f"replay.sets[{i - 1}]: the replay reaches {sets[-1]} after operation {i}; the "
                              f"certificate says {cert['replay']['sets'][i - 1]}")
        if not self.ops:
            if not all(k in h.states for k in range(h.K)):
                raise Refuted("a plan with no operation starts in unstable edge orientations")
            sets.append(sorted(h.states.index(k) for k in range(h.K)))
        facts = [self._goal(sets[-1]), *self._margin(margin), *friction.two_force(self, needs, arcs), self._shallowest(sets)]
        facts += friction.at_speed(self, rolls) + self._tolerances()
        records.plan_figures(cert, h, self)
        if self.plan is not None:
            records.plan_records(self.plan, cert, h, sets, margin)
        records.friction_figures(cert, self.froms, self.loaded)
        config = cert["config"]
        judged = {"orients": True, "records": True, "friction": config["mu_available"] is not None,
                  "margin": config["margin_required"] is not None, "vertex_tolerance": self.judged is not None}
        undecided = records.verdicts(cert, judged)
        if undecided:
            raise Undecided(f"not certified, for what this checker does not check: {undecided[0]}")
        return facts + self.notes + \
            [f"{TRUSTED}{field} ({why})" for field, why in records.TRUSTED.items()
             if cert["dynamic"] is not None or not field.startswith("dynamic")] + \
            [f"{NOT_CHECKED}{field} ({why})" for field, why in records.NOT_CHECKED.items()]

    def k0(self, kind, idx):
        """The group of a state id or an edge orientation's group."""
        return self.h.states[idx] if kind == "state" else idx

    def what(self, i, kind, idx):
        """How a message names the roll at operation i from a state or an edge orientation."""
        return f"operation {i} from {'state' if kind == 'state' else 'edge orientation'} " \
               f"{idx if kind == 'state' else self.h.label[idx]}"

    def _roll_from(self, i, x, kind, idx, e, cache, margin, needs, arcs):
        """Check the evidence ``e`` of the roll at operation i by x from a state or edge orientation against
        the roll (kept in ``cache``); add its needs and arcs; return the margin with its gaps."""
        h, k0, what = self.h, self.k0(kind, idx), self.what(i, kind, idx)
        label = idx if kind == "state" else h.label[idx]
        if e["from"] != label:
            raise Refuted(f"{what}: the evidence rolls from {e['from']}")
        if (k0, x) not in cache:  # (a roll is a function of where it starts and x)
            Y, phases, need, landed = h.roll(k0, Q(x))
            t, down, up = self.basin_of(Y)
            cache[k0, x] = (phases, need, h.arcs, down, t, up, arb(Q(x)) - down, arb(Q(x)) + up,
                            max(need, key=lambda a: a.mid()), friction.upper(self, landed, forward=x > 0), what)
        phases, need, roll_arcs, down, t, up, lo, hi, *_ = cache[k0, x]
        if e["end_state"] != t or e["phases"] != phases:
            raise Refuted(f"{what}: the roll passes {phases} and ends in state {t}; the evidence "
                          f"says {e['phases']} and {e['end_state']}")
        _agree(e["cell"][0], lo, h.X_rev.mid(), f"{what}: the threshold below")
        _agree(e["cell"][1], hi, h.X_rev.mid(), f"{what}: the threshold above")
        for gap in (down, up):
            margin = gap if margin is None or gap.mid() < margin.mid() else margin
        needs += [(what, n) for n in need]
        arcs.append((what, roll_arcs))
        return margin

    def _tolerances(self):
        """Each guaranteed tolerance (vertex error, etch bias, jaw tilt; with the jaw error) and a judged class
        certify proved: the band replay in balls at the bound proves it, and the pose band agrees."""
        tol, cert = self.cert["vertex_tolerance"], self.cert
        if tol is None:
            if cert["vertex_tolerance_guaranteed"] is not None:
                raise Refuted("a vertex tolerance is claimed without its record")
            return []
        if (cert["vertex_tolerance_guaranteed"], tol["etch_bias_guaranteed"], tol["jaw_tilt_guaranteed_rad"]) != \
                (tol["vertex_tolerance_guaranteed"], tol["etch_bias"]["guaranteed"], tol["jaw_tilt"]["guaranteed"]):
            raise Refuted("the certificate's guaranteed tolerances are not its records'")
        claims = [("vertex error", {"vertex_error": tol["vertex_tolerance_guaranteed"], "jaw_error": tol["jaw_error"]},
                   tol["pose_within_rad"])]
        claims += [(what.replace("_", " "), {**tol[what]["with"], axis: tol[what]["guaranteed"]}, tol[what]["pose_within_rad"])
                   for what, axis in (("etch_bias", "etch_bias"), ("jaw_tilt", "jaw_tilt_rad"))]
        if self.judged is not None:
            claims.append(("judged class", self.judged, tol["checked"].get("pose_within_rad")))
        out = []
        for what, c, said in claims:
            bound = {k: c.get(k, 0.0) for k in ("vertex_error", "etch_bias", "jaw_tilt_rad", "jaw_error")}  # (a claim's zeros)
            if said is None and what != "judged class":  # nothing is claimed proven: the bound must be 0
                if any(bound[k] for k in ("vertex_error", "etch_bias", "jaw_tilt_rad")):
                    raise Refuted(f"the {what} guarantee {bound} is claimed without a pose band")
                out.append(f"{what}: no tolerance is claimed (certify proves none)")
                continue
            if not all(v >= 0 for v in bound.values()):  # (a NaN or infinity is malformed: not a rational)
                raise Refuted(f"the {what} guarantee: bounds must be >= 0; given {bound}")
            cells = (tol["etch_bias"] if what == "etch bias" else tol["checked"] if what == "judged class" else {}).get("cells")
            if cells is not None:  # proven cell by cell along the bias: verify/checker_bias.py
                out.append(bias_cells_fact(self, what, bound, cells, said, sys.modules[__name__]))
                continue
            bands = Bands(self.h, bound["vertex_error"], bound["etch_bias"], bound["jaw_tilt_rad"])
            width = bands.replay(self.ops, self.start, self.ev["goal_states"], bound["jaw_error"], self.depths,
                                 self.ev["min_well_depth"])
            if width is None:
                raise Refuted(f"the {what} guarantee {bound}: the band replay in balls does not prove it"
                              + (f" ({bands.reason})" if bands.reason else ""))
            if said is None or not abs(arb(said) - width) <= POSE_AGREE_RAD:
                raise Refuted(f"the {what} guarantee: every member ends within {_num(width)} rad; the certificate says {said}")
            out.append(f"{what} {', '.join(f'{k} {v:g}' for k, v in bound.items() if v)}: every member ends within "
                       f"{_num(width.upper())} rad of the final class (the band replay re-run in balls)")
        return out

    def _spread(self, min_depth):
        """[(below, above)] per state: how many states beyond it a squeeze ending there may end in, with wells
        under ``min_depth`` (part units) unreliable (models/wells.py; None for 0); the depths agree."""
        h, m = self.h, self.num_states
        said = self.cert["wells"]
        if len(said["depths"]) != m or said["min_well_depth"] != min_depth:
            raise Refuted(f"the wells are for {len(said['depths'])} states and depth {said['min_well_depth']}, not {m} and {min_depth}")
        for i, (d, true) in enumerate(zip(said["depths"], self.depths)):
            _agree(d, true, h.X_rev.mid(), f"the well depth of state {i}")
        self.shallow = [False] * m
        if not min_depth:
            return None
        if not min_depth > 0:
            raise Refuted(f"a least well depth must be positive; given {min_depth}")
        self.shallow = [_lt(d, Q(min_depth), f"the well of state {i} against the least depth")
                        for i, d in enumerate(self.depths)]
        if all(self.shallow):
            raise Refuted(f"every well is shallower than {min_depth}: no squeeze is reliable")

        def run(c, step):  # states passed from c up to the first deep one
            k = 1
            while self.shallow[(c + step * k) % m]:
                k += 1
            return k if self.shallow[c] else 0
        return [(run(c, -1), run(c, 1)) for c in range(m)]

    def _shallowest(self, sets):
        """The shallowest well the sets rely on (those not planned as unreliable), against the certificate's."""
        used = sorted({s for st in sets for s in st} or range(self.num_states))
        reliable = [s for s in used if not self.shallow[s]] or used
        low = functools.reduce(arb.min, [self.depths[s] for s in reliable])  # (> 0: states are strict minima of d)
        wells, h = self.cert["wells"], self.h
        _agree(wells["shallowest_depth"], low, h.X_rev.mid(), "wells.shallowest_depth")
        s = wells["state"]  # (pi twins' wells are equal: either is the shallowest)
        if s not in reliable or wells["label"] != h.label[h.states[s]]:
            raise Refuted(f"wells.state, wells.label: the certificate says {s} {wells['label']}, not one of the states "
                          f"{reliable} the plan relies on with its label")
        _agree(wells["shallowest_depth"], self.depths[s], h.X_rev.mid(), f"wells.state: the well of state {s}")
        if not abs(arb(wells["relative_to_diameter"]) - low / self.diameter) <= AGREE_REL * (1 + low / self.diameter):
            raise Refuted(f"wells.relative_to_diameter: the certificate says {wells['relative_to_diameter']}, the checker "
                          f"derives {_num(low / self.diameter)}")
        shallow = _lt(low / self.diameter, arb(Q(SHALLOW_WELL_FRACTION)), "the shallowest well against a thousandth of the diameter")
        if wells["shallow"] != shallow:
            raise Refuted(f"wells.shallow: the certificate says {wells['shallow']}; the well is {_num(low / self.diameter)} "
                          f"of the diameter (shallow below {SHALLOW_WELL_FRACTION})")
        unreliable = f"; wells under {self.ev['min_well_depth']} replayed as unreliable" if self.ev["min_well_depth"] else ""
        return f"the shallowest well the plan relies on is {_num(low)} deep (part units){unreliable}"

    def _squeeze(self, k):
        """The state a squeeze takes group k to: itself when stable, else the basin holding it."""
        return self.h.states.index(k) if k in self.h.states else self.basin_of(self.h.F[k])[0]

    def _goal(self, final):
        cert = self.cert
        if not final == self.ev["goal_states"] == cert["final_states"] == cert["goal_states"]:
            raise Refuted(f"the final set is {final}; the certificate's goal is {self.ev['goal_states']}")
        order = cert["mechanical_symmetry_order"]
        how = self.h.symmetric(order)
        q = self.num_states // order
        if not final or final != sorted((final[0] % q) + q * j for j in range(order)):
            raise Refuted(f"the final set {final} is not one class of the part's {order}-fold symmetry")
        if order == 2:
            return f"the plan ends in states {final}: one state and its pi twin (parallel jaws cannot tell them apart)"
        why = ("a quarter turn is rational and maps each contact phase onto the one K / 4 on" if how == "exactly" else
               "not exact in its coordinates" if order == 4 else f"no rational polygon is exactly {order}-fold: Niven's theorem")
        return f"the plan ends in states {final}: one class of the part's {order}-fold symmetry of d, {how} ({why})"

    def _margin(self, margin):
        cert = self.cert
        if margin is None:
            if cert["jaw_error_margin"] is not None:
                raise Refuted(f"jaw_error_margin: the certificate says {cert['jaw_error_margin']}; the plan has no roll")
            return []
        if not margin > self.resolution:  # (certify's orients fails there: the tool's model does not decide it)
            raise Undecided(f"whether the plan orients: a roll lies {_num(margin)} from a threshold, within the "
                            f"mechanics' resolution {_num(self.resolution)}")
        _agree(cert["jaw_error_margin"], margin, self.h.X_rev.mid(), "jaw_error_margin")
        req = cert["margin_required"]
        if req is not None and not margin >= arb(req) * (1 - AGREE_REL):
            raise Refuted(f"the margin {_num(margin)} is less than the required {req}")
        return [f"every roll keeps at least {_num(margin.lower())} (part units) from each threshold"
                + (f", at least the required {req} to {AGREE_REL:g} of it" if req is not None else "")]

def check(cert, *, folder=None, check_plan_file=True, where=None):
    """(exit status, lines) of a certificate dict: 0 VERIFIED, 1 refuted or undecided, 2 malformed.  folder: the
    certificate's, where its plan file is looked for first (then the working folder); check_plan_file: look
    for it at all (else the certificate's own copy of the plan is checked, and said so); where: the
    certificate's name in a malformed line."""
    try:
        validate(cert)
        plan, note = plan_file(cert, folder) if check_plan_file else \
            (None, "the plan file is not looked for: the operations are the certificate's own copy")
        facts = Checker(cert, plan, note).run()
    except Refuted as exc:
        return 1, [f"REFUTED: {exc}"]
    except Undecided as exc:
        return 1, [f"UNDECIDED: {exc}"]
    except Malformed as exc:
        return 2, [f"malformed certificate: {where + ': ' if where else ''}{exc}"]
    return 0, ["VERIFIED"] + [f"  - {f}" for f in facts]


def main(argv=None):
    """``squeezeroll check CERT``."""
    try:
        path = (sys.argv[1:] if argv is None else argv)[0]
        with open(path) as fh:
            cert = json.load(fh)
    except (OSError, IndexError, ValueError, RecursionError) as exc:
        print(f"squeezeroll check: error: cannot read the certificate ({exc})", file=sys.stderr)
        return 2
    status, lines = check(cert, folder=os.path.dirname(path), where=path)
    return print("\n".join(lines)) or status


if __name__ == "__main__":  # python -m squeezeroll.verify.checker CERT: the checker alone
    sys.exit(main())
