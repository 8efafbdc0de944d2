"""Robustness of a plan to manufacturing: does it still orient parts whose vertices are off?

Each sample moves every input vertex by a uniform random vector of the disc of radius D
(part units), re-derives the hull and the mechanics, and replays the plan's operations
from that part's own starts.  A sample passes when it ends in the same final set; when it
does not, the first operation whose set differs from the nominal part's is recorded.  States are compared by what they are physically, not by
number: the input vertex that starts the edge lying flat, and the jaw it lies on.
"""
from dataclasses import dataclass

import numpy as np

from squeezeroll.models.errors import DegenerateMechanics, SqueezeRollError
from squeezeroll.models.mechanics import Mechanics, wrap_angle
from squeezeroll.models.rollsets import gaps_to_maxima
from squeezeroll.planner.replay import replay, start_orientations


def state_identities(nominal, mech, tolerance):
    """Identity of each state of ``mech`` (a part with vertices off by up to ``tolerance``): the id
    of the nominal Mechanics' state nearest to it in orientation when the two are as close as
    the vertex error can turn an edge (4 x tolerance / the shortest edge, rad) and closer than
    half the gap to that state's neighbours; else ("new", theta)."""
    ref = nominal.state_theta
    gap = np.diff(np.concatenate([ref, ref[:1] + 2 * np.pi]))
    edges = np.roll(nominal.hull, -1, axis=0) - nominal.hull
    turn = 4.0 * tolerance / float(np.hypot(edges[:, 0], edges[:, 1]).min())
    reach = np.minimum(0.5 * np.minimum(gap, np.roll(gap, 1)), turn)
    out = []
    for theta in mech.state_theta:
        d = np.abs(wrap_angle(theta - ref))
        k = int(np.argmin(d))
        out.append(k if d[k] < reach[k] else ("new", round(float(theta), 9)))
    return out


def _named_sets(nominal, mech, sets, tolerance):
    ids = state_identities(nominal, mech, tolerance)
    # Two states of a perturbed part may be one nominal state (parallel edges split): a set.
    return [sorted({ids[s] for s in st}, key=str) for st in sets]


@dataclass
class ToleranceResult:
    """D (part units), samples, failures; first_failing_operation per failure (1-based);
    smallest_failing_displacement (part units, the largest vertex move of the mildest failure);
    smallest_margin among the passing samples (part units)."""
    tolerance: float
    samples: int
    failures: int
    first_failing_operation: dict
    smallest_failing_displacement: float
    smallest_margin: float

    def to_dict(self):
        return {"vertex_tolerance": self.tolerance, "samples": self.samples, "failures": self.failures,
                "first_failing_operation": {str(k): v for k, v in sorted(self.first_failing_operation.items())},
                "smallest_failing_displacement": self.smallest_failing_displacement,
                "smallest_margin": self.smallest_margin}


def check_vertex_tolerance(plan, mech, tolerance, *, samples=200, seed=0, any_samples=512):
    """Replay ``plan`` on ``samples`` perturbed copies of its part (vertices moved <= tolerance)."""
    if not (np.isfinite(tolerance) and tolerance > 0):
        raise SqueezeRollError(f"check_vertex_tolerance: 'tolerance' must be a positive length; given {tolerance!r}.")
    part = plan.part
    nominal = replay(mech, plan.operations, start_orientations(mech, plan.start, samples=any_samples, seed=seed))
    want = _named_sets(mech, mech, nominal.sets, tolerance)
    rng = np.random.default_rng(seed)
    failures, first, mildest, smallest_margin = 0, {}, np.inf, np.inf
    for _ in range(samples):
        r = tolerance * np.sqrt(rng.random(len(part.vertices)))
        a = rng.uniform(0, 2 * np.pi, len(part.vertices))
        move = np.column_stack([r * np.cos(a), r * np.sin(a)])
        try:
            bent = part.with_vertices(part.vertices + move)
            bent_mech = Mechanics(bent.hull)
            rep = replay(bent_mech, plan.operations,
                         start_orientations(bent_mech, plan.start, samples=any_samples, seed=seed))
            got = _named_sets(mech, bent_mech, rep.sets, tolerance)
        except SqueezeRollError:  # the hull itself broke apart (DegenerateMechanics among them)
            got = None
        if got is not None and got[-1:] == want[-1:]:
            if rep.jaw_error_margin is not None:
                smallest_margin = min(smallest_margin, rep.jaw_error_margin)
            continue
        failures += 1
        op = 1 if got is None else next(i + 1 for i, (g, w) in enumerate(zip(got, want)) if g != w)
        # (the first operation whose set differs from the nominal part's)
        first[op] = first.get(op, 0) + 1
        mildest = min(mildest, float(np.hypot(move[:, 0], move[:, 1]).max()))
    return ToleranceResult(tolerance=float(tolerance), samples=samples, failures=failures,
                           first_failing_operation=first,
                           smallest_failing_displacement=None if failures == 0 else mildest,
                           smallest_margin=None if not np.isfinite(smallest_margin) else float(smallest_margin))


# ---------------------------------------------------------------------- the adversarial search
#: Events (nearest to first order) the adversary pushes against with a line search.
ADVERSARY_EVENTS = 16
#: Bisection steps along each pushed direction.
ADVERSARY_STEPS = 30


@dataclass(frozen=True)
class BreakingPart:
    """A part of the family that the plan does not orient as claimed.  D: its largest vertex error
    (part units); hull: its hull vertices (part units, nominal numbering); event: the critical
    event the search pushed against (models/sensitivity.Event.text); final_labels: the [e, j] it
    ends in, or None when its replay fails to collapse."""
    D: float
    hull: np.ndarray
    event: str
    final_labels: tuple


def breaking_part_file(part, breaking):
    """The part file (JSON data, part units) of the adversarial search's breaking part
    (a certificate's ``vertex_tolerance.breaking_part``: vertex_error, hull, final_labels) of
    ``part``."""
    return {"name": f"{part.name}_breaking", "units": part.units, "vertices": breaking["hull"],
            "thickness": part.thickness, "density": part.density_kg_m3,
            "note": f"hull vertices within {breaking['vertex_error']:.6g} {part.units} of {part.name}'s; "
                    f"the plan ends in {breaking['final_labels']} instead"}


def labelled_outcome(plan, hull, equivalent=(), prefer=()):
    """[e, j] labels of the final set a part with hull vertices ``hull`` (nominal numbering, CCW)
    reaches under ``plan``, or None when the vertices are not a strictly convex polygon.
    equivalent: (label, label, ...) pairs counted as one state (the first names both).  A state
    with parallel edges flat on both jaws has two labels: the one in ``prefer`` when it is there
    (else the lower jaw's, CONVENTIONS.md)."""
    e0 = np.roll(hull, -1, axis=0) - hull
    if np.any(e0[:, 0] * np.roll(e0, -1, axis=0)[:, 1] - e0[:, 1] * np.roll(e0, -1, axis=0)[:, 0] <= 0):
        return None
    try:
        m = Mechanics(hull)
    except DegenerateMechanics:
        return None
    rep = replay(m, plan.operations, start_orientations(m, plan.start, samples=512))
    same = {tuple(b): tuple(a) for a, b, *_ in equivalent}
    prefer = set(prefer)

    def label(s):
        k = m.state_edge[s]
        both = [(int(m.lower_edge[k]), 0), (int(m.upper_edge[k]), 1)]
        lab = next((b for b in both if b[0] >= 0 and b in prefer), m.state_label[s])
        return same.get(lab, lab)
    return tuple(sorted({label(s) for s in rep.final_states}))


def _orientation(hull, label):
    e, j = label
    d = hull[(e + 1) % len(hull)] - hull[e]
    return np.mod(-np.arctan2(d[1], d[0]) + j * np.pi, 2 * np.pi)


def event_slack(event, hull, nominal):
    """Signed distance to ``event`` (models/sensitivity.Event) of the part with ``hull``: positive
    on the nominal side, rad (order, stability) or part units (threshold)."""
    kind = event.key[0]
    if kind == "order":
        return float(wrap_angle(_orientation(hull, event.key[2]) - _orientation(hull, event.key[1])))
    if kind == "stability":
        _, label, L, U = event.key
        w = hull[U] - hull[L]
        beta = np.arctan2(w[1], w[0]) + _orientation(hull, label)
        w0 = nominal.hull[U] - nominal.hull[L]
        side = np.sign(wrap_angle(np.arctan2(w0[1], w0[0]) + _orientation(nominal.hull, label) - np.pi / 2))
        return float(side * wrap_angle(beta - np.pi / 2))
    _, label, x, side = event.key
    m = Mechanics(hull)
    t0 = _orientation(nominal.hull, label)
    t = t0 + wrap_angle(_orientation(hull, label) - t0)
    below, above = gaps_to_maxima(m, m.F(np.array([t])) + x)
    return float((below if side == "below" else above)[0])


def smallest_breaking_part(plan, mech, events, *, samples=32, seed=0, equivalent=()):
    """The smallest vertex error found that breaks ``plan``: linearise every one of ``events``, push
    the ADVERSARY_EVENTS nearest (to first order) along their steepest directions (each vertex by
    the same distance), bisect on the replay, and sample ``samples`` random directions beside.
    equivalent: final states counted as one (VertexGuarantee.equivalent).  Returns a BreakingPart
    or None."""
    hull = mech.hull
    want = labelled_outcome(plan, hull, equivalent)
    size = float(np.ptp(hull, axis=0).max())
    h = 1e-7 * size
    directions, seen = [], set()
    for ev in events:
        twin = (ev.kind, ev.vertices, round(ev.gap / max(abs(ev.gap), 1e-300), 6), round(ev.gap, 12))
        if not ev.key or twin in seen:  # pi twins repeat the same geometry
            continue
        seen.add(twin)
        try:
            g0 = event_slack(ev, hull, mech)
            grad = np.zeros_like(hull)
            for i in range(len(hull)):
                for c in range(2):
                    dp = np.zeros_like(hull)
                    dp[i, c] = h
                    grad[i, c] = (event_slack(ev, hull + dp, mech) - g0) / h  # a direction only
        except (DegenerateMechanics, IndexError):
            continue
        norm = np.hypot(grad[:, 0], grad[:, 1])
        if g0 <= 0 or norm.sum() == 0:
            continue
        u = -grad / np.where(norm > 0, norm, 1.0)[:, None]
        directions.append((u, g0 / norm.sum(), ev.text, ev.safe_D))
    # Line searches for the events nearest to first order (not the loosest bounds).
    directions = sorted(directions, key=lambda d: d[1])[:ADVERSARY_EVENTS]
    rng = np.random.default_rng(seed)
    reach = max([d[1] for d in directions] + [1e-3 * size])
    for _ in range(samples):
        a = rng.uniform(0, 2 * np.pi, len(hull))
        directions.append((np.column_stack([np.cos(a), np.sin(a)]), reach, "random direction", 0.0))
    best = None
    for u, s0, why, safe_D in directions:
        if best is not None and safe_D >= best.D:  # that event provably cannot happen below best.D
            continue
        found = _break_along(plan, hull, want, u, s0, best.D if best else np.inf, equivalent)
        if found is not None:
            best = BreakingPart(D=found[0], hull=hull + found[0] * u, event=why, final_labels=found[1])
    return best


def _break_along(plan, hull, want, u, s0, below, equivalent):
    """(s, labels): the smallest breaking scale found along the direction u (unit per vertex),
    searched from s0, if it is below ``below``; else None."""
    passed, fail = 0.0, None
    for f in (0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 2.0, 3.0, 5.0, 8.0):
        s = f * s0
        if s >= below:
            break
        got = labelled_outcome(plan, hull + s * u, equivalent, want)
        if got is None:
            break
        if got != want:
            fail = (s, got)
            break
        passed = s
    if fail is None:
        return None
    lo, hi, labels = passed, fail[0], fail[1]
    for _ in range(ADVERSARY_STEPS):
        mid = 0.5 * (lo + hi)
        got = labelled_outcome(plan, hull + mid * u, equivalent, want)
        if got is not None and got != want:
            hi, labels = mid, got
        else:
            lo = mid
    return hi, labels
