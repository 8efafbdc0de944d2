"""The checker's proof of an etch-bias guarantee made cell by cell (verify/bias_cells.py), in
rationals and balls like the rest of verify/checker.py (standard library and python-flint only).

A member with bias b has every edge line of the hull moved outwards by b.  For a cell [lo, hi]
with centre c and half-width r the checker builds its own rational hull P: every edge keeps the
hull's exact rational direction and moves outwards by a rational approximation of c (so P has the
hull's edge orientations, exactly).  The exact member at any b in the cell is then P biased by
b - c (|b - c| <= r) with each vertex moved by at most D, the round-off of P's offsets, bounded in
balls: it belongs to the class (vertex error D, etch bias r) around P, which the band replay in
balls proves (checker.Bands, on P's own mechanics), judged against the part's final poses (at
the same orientations: P's states may differ from the part's).  The cells must be adjacent and
cover [-B, B].
"""
import copy
from fractions import Fraction

from flint import arb, fmpq


def _ball(q):
    """A Fraction as a ball (exact)."""
    return arb(fmpq(q.numerator, q.denominator))


def _exact(ball):
    """The upper end of a ball as an exact Fraction."""
    m, e = ball.upper().man_exp()
    return Fraction(int(m)) * Fraction(2) ** int(e)


def biased_rational_hull(V, centre):
    """(P, D): P the hull ``V`` (the checker's rational vertices, CCW) with every edge line moved outwards by a
    rational approximation of ``centre`` (a Fraction, part units), each edge's direction exact;
    D (Fraction) bounds how far each vertex of P lies from that of the exact bias; P is None
    when an edge collapses."""
    n, V = len(V), [(Fraction(int(x.p), int(x.q)), Fraction(int(y.p), int(y.q))) for x, y in V]
    N = [(V[(i + 1) % n][1] - V[i][1], V[i][0] - V[(i + 1) % n][0]) for i in range(n)]  # outward normals, rational
    length = [_ball(nx * nx + ny * ny).sqrt() for nx, ny in N]
    c = _ball(centre)
    offset = [Fraction(float((c * a).mid())) for a in length]  # ~ centre |N_j|, rational
    k = [nx * V[i][0] + ny * V[i][1] + q for i, ((nx, ny), q) in enumerate(zip(N, offset))]
    P, D = [], arb(0)
    for i in range(n):
        (ax, ay), (bx, by), j = N[i - 1], N[i], i - 1
        det = ax * by - ay * bx
        P.append(((k[j] * by - k[i] * ay) / det, (ax * k[i] - bx * k[j]) / det))
        # P's offsets differ from the exact ones by (centre - offset / |N|): that moves the vertex by
        # the solution m of [n_(i-1); n_i] m = those differences (n: unit normals).
        dj, di = (c - _ball(offset[m]) / length[m] for m in (j, i))
        ux, uy, vx, vy = _ball(ax) / length[j], _ball(ay) / length[j], _ball(bx) / length[i], _ball(by) / length[i]
        det_u = ux * vy - uy * vx
        mx, my = (dj * vy - di * uy) / det_u, (ux * di - vx * dj) / det_u
        D = D.max((mx * mx + my * my).sqrt())
    E = [(V[(i + 1) % n][0] - V[i][0], V[(i + 1) % n][1] - V[i][1]) for i in range(n)]
    if any((P[(i + 1) % n][0] - P[i][0]) * E[i][0] + (P[(i + 1) % n][1] - P[i][1]) * E[i][1] <= 0 for i in range(n)):
        return None, None
    return P, _exact(D)


def well_depths(h):
    """Per state of the checker's Hull ``h`` (part units): d at the lower of the two maxima around
    it less d at it (models/wells.py)."""
    phases = sorted(p for p, _ in h.maxima)
    out = []
    for k in h.states:
        below = max([p for p in phases if p < k], default=phases[-1])
        above = min([p for p in phases if p >= k], default=phases[0])
        out.append(h.norm_w[below].min(h.norm_w[above]) - h.d_at(k))
    return out


def bias_cells_fact(checker, what, bound, cells, said, ck):
    """The fact line of the claim ``what``: every member with a bias within ``bound["etch_bias"]``,
    rolls off by up to ``bound["jaw_error"]``, ends within ``said`` rad of the final class, proven
    by ``cells`` ([[lo, hi], ...] part units), each re-proven by ``checker`` (a verify/checker.Checker;
    ``ck``: its module, for Hull, Bands and the verdicts); or ck.Refuted / ck.Undecided."""
    h, B = checker.h, Fraction(bound["etch_bias"])
    if bound["vertex_error"] or bound["jaw_tilt_rad"]:
        raise ck.Refuted(f"the {what} guarantee {bound} is proven cell by cell along the bias: only a jaw error may join it")
    cells = [(Fraction(lo), Fraction(hi)) for lo, hi in cells]
    if not cells or any(not lo < hi for lo, hi in cells) or \
            any(a[1] != b[0] for a, b in zip(cells, cells[1:])) or not (cells[0][0] <= -B and cells[-1][1] >= B):
        raise ck.Refuted(f"the {what} guarantee, etch bias {float(B)}: its {len(cells)} cells do not cover [-B, B] one "
                         f"after the other")
    width = arb(0)
    for lo, hi in cells:
        P, D = biased_rational_hull(h.V, (lo + hi) / 2)
        where = f"the {what} guarantee: the cell {float(lo):.6g}..{float(hi):.6g}"
        if P is None:
            raise ck.Refuted(f"{where}: an edge collapses")
        hc = ck.Hull(P)
        if hc.K != h.K or hc.label != h.label:
            raise ck.Refuted(f"{where}: the biased part has other edge orientations than the part")
        bands = ck.Bands(hc, D, (hi - lo) / 2, 0.0)
        bands.h = copy.copy(hc)  # its zones are the biased part's; Bands.replay's final test (which reads
        bands.h.states = h.states  # only the states and their orientations) the part's, at the same orientations
        got = bands.replay(checker.ops, checker.start, checker.ev["goal_states"], bound["jaw_error"],
                           well_depths(hc), checker.ev["min_well_depth"])
        if got is None:
            raise ck.Refuted(f"{where}: the band replay in balls around its biased hull does not prove it"
                             + (f" ({bands.reason})" if bands.reason else ""))
        width = width.max(got)
    if not abs(arb(said) - width) <= ck.POSE_AGREE_RAD:
        raise ck.Refuted(f"the {what} guarantee: every member ends within {float(width.mid())} rad; the certificate "
                         f"says {said}")
    errors = ", ".join(f"{k} {v:g}" for k, v in bound.items() if v)
    return (f"{what} {errors}: every member ends within {float(width.upper()):.9g} rad of the final class "
            f"({len(cells)} cells along the bias, the band replay re-run in balls around each one's own biased hull)")
