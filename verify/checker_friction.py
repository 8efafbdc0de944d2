"""The friction claims the independent checker (verify/checker.py) derives: the two-force need
|cot beta| at every phase end, the need over every whole phase under gravity or adhesion (the two
contact forces are unique, bounded by subdivision in balls), and the need at a trajectory's speeds
(verify/landing.py's landing impulses).  Standard library and python-flint only.
"""
from flint import arb

from squeezeroll.verify.checker_input import METRES_PER_UNIT, Malformed, Q, Refuted, Undecided
from squeezeroll.verify.checker_records import AGREE_REL, CLOSED_FORM_REL, ball, num as _num

#: Under gravity or adhesion, the need over a phase is bounded to this fraction (without mu), halving
#: each phase at most LOAD_DEPTH times.
LOAD_REL, LOAD_DEPTH = 1e-6, 40
#: The need at speed is written in floating point: it must agree with the balls to this (relative).
NEED_REL = 1e-12


def _top(balls):
    """The largest of some balls (by midpoint; the balls are the checker's to 128 bits)."""
    return max(balls, key=lambda a: a.mid(), default=arb(0))


def landing_need(h, k, a, b, c, speed, inertia):
    """The friction (a ball; None: unbounded) an upper landing at group k (upper contact b to c, lower
    a) needs at jaw speed ``speed`` (part units / s), verify/landing.py's closed form: the jump
    omega |b_x - c_x| delivered by impulses at a and c over the landing time, plus N (c - a) / d."""
    gx, gy = (arb(v) for v in h.g[k])
    cos, sin = gx / (gx * gx + gy * gy).sqrt(), gy / (gx * gx + gy * gy).sqrt()  # theta is the argument of g

    def turned(p):  # R(theta) p, jaw frame
        return (cos * arb(p[0]) - sin * arb(p[1]), sin * arb(p[0]) + cos * arb(p[1]))
    pa, pb, pc = (turned(h.V[i]) for i in (a, b, c))
    com = turned([Q(v) for v in inertia["com_P"]])
    m, mj, t = (arb(Q(inertia[key])) for key in ("mass_kg", "jaw_mass_kg", "landing_time_s"))
    d = pc[1] - pa[1]
    dv = arb(Q(speed)) / d * abs(pb[0] - pc[0])
    P_ay, P_cy = mj * dv, -(m + mj) * dv
    P_ax = ((pa[0] - com[0]) * P_ay + (pc[0] - com[0]) * P_cy) / ((pa[1] - com[1]) - (pc[1] - com[1]))
    N = arb(Q(inertia["preload_N"])) / arb(Q(inertia["length_unit_m"]))
    f_a = (N * (pc[0] - pa[0]) / d + P_ax / t, N * (pc[1] - pa[1]) / d + P_ay / t)
    f_c = (-N * (pc[0] - pa[0]) / d - P_ax / t, -N * (pc[1] - pa[1]) / d + P_cy / t)
    if f_a[1] > 0 and f_c[1] < 0:
        return (abs(f_a[0]) / f_a[1]).max(abs(f_c[0]) / -f_c[1])
    if f_a[1] <= 0 or f_c[1] >= 0:
        return None
    raise Undecided(f"whether a landing at the edge orientation {h.label[k]} presses both contacts")


def upper(ch, landed, forward):
    """[(group, travel, (a, b, c))] of the upper-jaw landings among ``landed`` (Hull.roll): upper b to c, lower a."""
    K, LU = ch.h.K, ch.h.LU
    pairs = [(k, t) + ((LU[(k - 1) % K], LU[k]) if forward else (LU[k], LU[(k - 1) % K])) for k, t in landed]
    return [(k, t, (a[0], a[1], b[1])) for k, t, a, b in pairs if a[1] != b[1]]


def at_speed(ch, rolls):
    """The need at the trajectory's speeds (``mu_required_dynamic``) in balls from the plan, the speed recorded
    at each upper landing and both inertias: the larger of the two-force need and the landings'."""
    cert, h, dyn, said = ch.cert, ch.h, ch.cert["dynamic"], ch.cert["mu_required_dynamic"]
    if dyn is None and said is None:
        return []
    if dyn is None or said is None:
        raise Malformed(f"mu_required_dynamic {said} and dynamic {'null' if dyn is None else '{...}'}: one without the other")
    loads = cert["config"]["friction"]
    if loads["adhesion_N"] > 0 or any(loads["gravity"]):
        raise Refuted("dynamic: the landing model holds without gravity or adhesion; the config has them")
    records = {r["operation"]: r for r in dyn["rolls"]}
    if sorted(records) != sorted(rolls) or said != dyn["mu_dynamic"]:
        raise Refuted(f"the need at speed is recorded for operations {sorted(records)}, the plan rolls at {sorted(rolls)}")
    inertias = [dyn["inertia"][key] for key in ("physical", "simulated")]
    worst, tol, tops = arb(0), NEED_REL * max(1.0, abs(float(said))), [arb(0)] * 3
    for op, entries in sorted(rolls.items()):
        rec, per, met = records[op], [arb(0), arb(0)], set()
        if rec["x"] != ch.ops[op - 1]["x"]:
            raise Refuted(f"dynamic.rolls (operation {op}).x: the certificate says {rec['x']}, the plan {ch.ops[op - 1]['x']}")
        static_top = _top(static for _, static, _ in entries)
        if not abs(arb(rec["mu_static"]) - static_top) <= CLOSED_FORM_REL * static_top:
            raise Refuted(f"dynamic.rolls (operation {op}).mu_static: the certificate says {rec['mu_static']}, the "
                          f"checker derives {_num(static_top)}")
        for what, static, landings in entries:
            per = [p.max(static) for p in per]
            for k, travel, verts in landings:
                at = [i for i, (t, *_) in enumerate(rec["landing_speeds"])
                      if abs(arb(t) - travel) <= AGREE_REL * float(h.X_rev.mid())]
                speeds = {rec["landing_speeds"][i][1] for i in at}
                if len(speeds) != 1 or not 0 <= min(speeds) <= rec["peak_speed"]:
                    raise Refuted(f"{what}: no one jaw speed (at most the peak) is recorded for its landing "
                                  f"{_num(travel)} into the roll")
                needs = [landing_need(h, k, *verts, min(speeds), inertia) for inertia in inertias]
                if None in needs:
                    raise Refuted(f"{what}: a landing at speed {min(speeds)} lets a contact go")
                hit = [i for i in at if all(abs(arb(rec["landing_speeds"][i][2 + j]) - needs[j]) <= tol for j in (0, 1))]
                if not hit:  # (another start may land at the same travel with other vertices)
                    raise Refuted(f"{what}: its landing {_num(travel)} into the roll needs {[_num(n) for n in needs]}; the certificate "
                                  f"records {[rec['landing_speeds'][i][2:] for i in at]}")
                per, met = [per[j].max(needs[j]) for j in (0, 1)], met | set(hit)
        if met != set(range(len(rec["landing_speeds"]))):
            raise Refuted(f"operation {op}: the certificate records landings the rolls do not have")
        for j, key in enumerate(("mu_physical", "mu_simulated")):
            if not abs(arb(rec[key]) - per[j]) <= tol:
                raise Refuted(f"operation {op} at speed ({key}): the certificate says {rec[key]}, the checker derives {_num(per[j])}")
        worst = worst.max(per[0]).max(per[1])
        tops = [tops[0].max(per[0]), tops[1].max(per[1]), tops[2].max(static_top)]
    for j, key in enumerate(("mu_physical", "mu_simulated", "mu_static")):
        if not abs(arb(dyn[key]) - tops[j]) <= (tol if j < 2 else CLOSED_FORM_REL * tops[j]):
            raise Refuted(f"dynamic.{key}: the certificate says {dyn[key]}, the checker derives {_num(tops[j])}")
    if not abs(arb(said) - worst) <= tol:
        raise Refuted(f"the need at speed: the certificate says {said}, the checker derives {_num(worst)}")
    mu = cert["mu_available"]
    if mu is not None and not worst <= arb(mu):
        raise (Refuted if worst > arb(mu) else Undecided)(f"at the trajectory's speeds the plan needs mu = {_num(worst)}, "
                                                           f"{'>' if worst > arb(mu) else 'against'} {mu}")
    return [f"at the trajectory's speeds the rolls need mu = {_num(worst.upper())} (the landing model, from the "
            f"recorded speeds and inertias){'' if mu is None else f', at most {mu}'}"]


def two_force(ch, needs, arcs):
    mu, loads = ch.cert["mu_available"], ch.cert["config"]["friction"]
    ch.loaded = None
    if loads["adhesion_N"] > 0 or any(loads["gravity"]):
        return loaded(ch, mu, arcs)
    worst = max((n for _, n in needs), key=lambda a: a.upper(), default=arb(0))
    if mu is None:
        return [f"the rolls need mu <= {_num(worst.upper())} (two-force model; friction was not judged)"]
    for what, need in needs:
        if not need <= arb(mu):
            if need > arb(mu):
                raise Refuted(f"{what}: the roll needs mu = {_num(need)} > {mu}")
            raise Undecided(f"whether the roll at {what} needs at most mu = {mu} (it needs {ball(need)})")
    return [f"no roll needs more than mu = {mu} (it needs at most {_num(worst.upper())}, two-force model)"]

def loaded(ch, mu, arcs):
    """With gravity or adhesion: the need over every whole phase of every roll (the contact forces are
    unique: force and moment balance with the preload), bounded in balls by subdivision."""
    loads, ev, h = ch.cert["config"]["friction"], ch.ev["loads"], ch.h
    u, V = arb(Q(METRES_PER_UNIT[ch.cert["part"]["units"]])), h.V
    area, com = ch.outline  # a uniform prism of the part's outline, exact
    mass = arb(Q(ev["density_kg_m3"])) * arb(Q(ev["thickness"])) * arb(area) * u ** 3
    N, a = arb(Q(loads["preload_N"])), arb(Q(loads["adhesion_N"]))
    G = [mass * arb(Q(g)) * u for g in loads["gravity"]]  # m g, N, jaw frame
    worst, top, stack = arb(0), arb(0), [(what, p, lo, hi, 0) for what, arc in arcs for p, lo, hi in arc]
    ch.loaded = {what: arb(0) for what, _ in arcs}  # the need found inside each roll's phases

    def need(p, T):  # lower and upper contact: |f_t| / (f_n + adhesion); None if a contact may let go
        c, s_ = T.cos(), T.sin()
        (Lx, Ly), (Ux, Uy) = ((c * (V[i][0] - com[0]) - s_ * (V[i][1] - com[1]), s_ * (V[i][0] - com[0]) + c * (V[i][1] - com[1]))
                              for i in h.LU[p])
        fx = (Ux * (N + G[1]) - Lx * N - Uy * G[0]) / (Uy - Ly)
        return (abs(fx) / (N + a)).max(abs(fx + G[0]) / (N + G[1] + a)) if N + G[1] + a > 0 else None
    while stack:
        what, p, lo, hi, depth = stack.pop()
        enc, at = need(p, lo.union(hi)), need(p, (lo + hi) / 2)
        if at is None and mu is None or ch.loaded[what] is None:
            ch.loaded[what] = None
            continue
        if at is None or at > arb(mu if mu is not None else "inf"):
            raise Refuted(f"{what}: under gravity or adhesion " + ("a contact lets go" if at is None else
                                                                   f"the roll needs mu = {_num(at)} > {mu}"))
        worst, ch.loaded[what] = worst.max(at), ch.loaded[what].max(at)
        if enc is not None and (enc.upper() <= (arb(mu) if mu is not None else worst * (1 + LOAD_REL))):
            top = top.max(enc)
        elif depth < LOAD_DEPTH:
            stack += [(what, p, lo, (lo + hi) / 2, depth + 1), (what, p, (lo + hi) / 2, hi, depth + 1)]
        else:
            raise Undecided(f"{what}: whether the need under gravity or adhesion stays at most mu = {mu} ({ball(enc)})")
    let_go = [what for what, n in ch.loaded.items() if n is None]
    if let_go:
        return [f"under gravity or adhesion a contact lets go at {let_go[0]}: no mu holds the part (not judged)"]
    return [f"under gravity or adhesion no roll needs more than mu = {mu} over any whole phase (subdivision in balls)"
            if mu is not None else f"under gravity or adhesion the rolls need mu <= {_num(top.upper())} over every whole "
            f"phase, and {_num(worst.lower())} somewhere (subdivision in balls; friction was not judged)"]
