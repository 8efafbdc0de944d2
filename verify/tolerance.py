"""Refuting fabrication tolerances: members of a tolerance class that a plan does not orient.

A member (models/pose_bands.ToleranceClass: hull vertices moved, edges biased, the upper jaw
tilted, rolls off by the jaw error) is replayed with its own mechanics from its own starts.  Its
outcome is its final *poses*: it breaks the plan when some start ends out of the nominal final
pose, nearer another state than the final one (models/pose_bands.pose_limits), whatever the
states are labelled.  Three searches:

- ``sample_class``: random members (``draw_members``), half of them on the class's boundary
  (every vertex moved by exactly D, the bias at +-B, the tilt at +-G, every roll off by +-E);
- ``smallest_breaking_part``: vertex errors pushed along the linearised steepest direction of
  each critical event (models/sensitivity.py), bisected on the replay;
- ``smallest_breaking_scalar``: the bias or the tilt scanned outwards from 0 and bisected.

Each finding is an upper bound on the true tolerance (evidence, not proof).
"""
import dataclasses
from dataclasses import dataclass

import numpy as np

from squeezeroll.models.errors import DegenerateMechanics, SqueezeRollError
from squeezeroll.models.mechanics import Mechanics, wrap_angle
from squeezeroll.models.pose_bands import ToleranceClass, biased_hull, pose_limits
from squeezeroll.models.rollsets import gaps_to_maxima
from squeezeroll.models.sensitivity import Event, VertexSensitivity
from squeezeroll.planner.replay import replay, start_orientations
from squeezeroll.verify.evidence import orientations_before
from squeezeroll.verify.vertex_guarantee import final_class

#: Starts sampled for the ``any`` convention of a member.
MEMBER_SAMPLES = 512


def member_mechanics(hull, tilt_rad=0.0):
    """Mechanics of the member with hull vertices ``hull`` ((n, 2), nominal numbering, CCW, part
    units) between jaws tilted by ``tilt_rad``; None when the vertices are not a strictly convex
    polygon (outside the class) or too close to degenerate."""
    e0 = np.roll(hull, -1, axis=0) - hull
    if np.any(e0[:, 0] * np.roll(e0, -1, axis=0)[:, 1] - e0[:, 1] * np.roll(e0, -1, axis=0)[:, 0] <= 0):
        return None
    try:
        return Mechanics(hull, upper_tilt_rad=tilt_rad)
    except DegenerateMechanics:
        return None


def member_poses(plan, hull, tilt_rad=0.0, x_offset=0.0):
    """Final orientations (rad, [0, 2 pi)) the member with hull vertices ``hull`` (nominal
    numbering, CCW, part units) reaches from every start of the plan's convention, between jaws
    tilted by ``tilt_rad``, every roll off by ``x_offset``; None when the vertices are not a
    strictly convex polygon (outside the class)."""
    m = member_mechanics(hull, tilt_rad)
    if m is None:
        return None
    starts = start_orientations(m, plan.start, samples=MEMBER_SAMPLES)
    if not plan.operations:  # the part stays where it starts
        return np.mod(starts, 2 * np.pi)
    ops = plan.operations if not x_offset else tuple(
        dataclasses.replace(op, x=op.x + x_offset) if op.kind == "roll" else op for op in plan.operations)
    rep = replay(m, ops, starts)
    return np.mod(m.state_theta[list(rep.final_states)], 2 * np.pi)


def pose_errors(mech, rep, poses):
    """(errors, limits): for each of ``poses`` (rad), its distance to the nearest orientation of the
    nominal final class and that state's pose limit (models/pose_bands.pose_limits): a pose at or
    beyond its limit is nearer another state, another pose."""
    fin = np.asarray(final_class(mech, rep))
    d = np.abs(wrap_angle(np.asarray(poses)[:, None] - mech.state_theta[fin][None, :]))
    near = np.argmin(d, axis=1)
    return d[np.arange(len(near)), near], pose_limits(mech)[fin[near]]


def pose_error(mech, rep, poses):
    """The largest distance (rad) from ``poses`` to the nearest orientation of the nominal final class."""
    return float(pose_errors(mech, rep, poses)[0].max())


@dataclass(frozen=True)
class Member:
    """A member of a class that breaks the plan.  kind: "vertex_error", "etch_bias" or
    "jaw_tilt_rad"; value: its error (part units, or rad for a tilt; signed for bias and tilt);
    hull: its hull (part units, nominal numbering); tilt_rad; pose_error_rad: how far its final
    pose is from the nominal final class; limit_rad: the pose limit it reaches (pose_limits); found_by."""
    kind: str
    value: float
    hull: np.ndarray
    tilt_rad: float
    pose_error_rad: float
    limit_rad: float
    found_by: str

    @property
    def D(self):  # the vertex error of a vertex member
        return abs(self.value)

    def to_dict(self, units):
        return {"kind": self.kind, "value": self.value, "hull": self.hull.tolist(), "tilt_rad": self.tilt_rad,
                "pose_error_rad": self.pose_error_rad, "limit_rad": self.limit_rad, "found_by": self.found_by,
                "units": units, "method": "adversarial search (an upper bound on the true tolerance)"}


def breaks(plan, mech, rep, hull, tilt_rad=0.0, x_offset=0.0):
    """(pose error, its limit) rad when the member ends, from some start, out of the nominal final
    pose (nearer another state), else None."""
    poses = member_poses(plan, hull, tilt_rad, x_offset)
    if poses is None:
        return None
    err, limit = pose_errors(mech, rep, poses)
    k = int(np.argmax(err - limit))
    return (float(err[k]), float(limit[k])) if err[k] >= limit[k] else None


@dataclass
class SampledCheck:
    """tol: the class; samples; failures: members ending out of the nominal final pose; worst: the
    largest distance (rad) from it seen."""
    tol: ToleranceClass
    samples: int
    failures: int
    worst_pose_error_rad: float

    def to_dict(self):
        return {"class": self.tol.to_dict(), "samples": self.samples, "failures": self.failures,
                "worst_pose_error_rad": self.worst_pose_error_rad, "method": "sampled (evidence, not proof)"}


@dataclass(frozen=True)
class DrawnMember:
    """A random member of a class (draw_members).  hull: (n, 2) part units, part frame, nominal
    numbering; tilt_rad: the upper jaw's tilt; x_offset: every roll's error (part units);
    on_boundary: every vertex moved by exactly D, the bias, tilt and roll error at their bounds."""
    hull: np.ndarray
    tilt_rad: float
    x_offset: float
    on_boundary: bool


def draw_members(hull, tol, count, *, seed=0):
    """``count`` random members (DrawnMember) of the class ``tol`` around ``hull`` ((n, 2), part
    units), seeded: every other one (the first included) on the class's boundary, the others
    uniform inside it (vertices uniform in their discs)."""
    if not (isinstance(count, (int, np.integer)) and count >= 1):
        raise SqueezeRollError(f"the number of members must be a positive integer; given {count!r}.")
    rng = np.random.default_rng(seed)
    n = len(hull)
    for k in range(count):
        edge = k % 2 == 0  # every other member on the class's boundary
        r = tol.vertex_error * (np.ones(n) if edge else np.sqrt(rng.random(n)))
        a = rng.uniform(0, 2 * np.pi, n)
        b = tol.etch_bias * (rng.choice([-1.0, 1.0]) if edge else rng.uniform(-1, 1))
        g = tol.jaw_tilt_rad * (rng.choice([-1.0, 1.0]) if edge else rng.uniform(-1, 1))
        x = tol.jaw_error * (rng.choice([-1.0, 1.0]) if edge else rng.uniform(-1, 1))
        yield DrawnMember(hull=biased_hull(hull, b) + np.column_stack([r * np.cos(a), r * np.sin(a)]),
                          tilt_rad=float(g), x_offset=float(x), on_boundary=edge)


def sample_class(plan, mech, rep, tol, *, samples=200, seed=0):
    """Replay ``samples`` random members of ``tol`` (half on its boundary) and count the broken."""
    if samples < 1:
        raise SqueezeRollError(f"sample_class: 'samples' must be a positive integer; given {samples!r}.")
    failures, worst = 0, 0.0
    for m in draw_members(mech.hull, tol, samples, seed=seed):
        poses = member_poses(plan, m.hull, m.tilt_rad, m.x_offset)
        if poses is None:
            continue
        err, limit = pose_errors(mech, rep, poses)
        worst = max(worst, float(err.max()))
        failures += bool(np.any(err >= limit))
    return SampledCheck(tol=tol, samples=samples, failures=failures, worst_pose_error_rad=worst)


# ---------------------------------------------------------------------- the adversarial search
#: Events (nearest to first order) the adversary pushes against with a line search.
ADVERSARY_EVENTS = 16
#: Bisection steps along each pushed direction, and of a scalar error.
ADVERSARY_STEPS = 30
#: Grid points of the scan outwards from 0 of a bias or a tilt.
SCAN_POINTS = 48


def plan_events(mech, plan, rep, jaw_error=0.0, sens=None):
    """Every critical event of ``plan`` replayed as ``rep``, at jaw error ``jaw_error``: the part's
    order and stability events and the threshold events of every roll from every orientation
    before it (models/sensitivity.py): what the adversary pushes against."""
    sens = sens or VertexSensitivity(mech)
    final = [mech.state_label[s] for s in (rep.final_states or [])]
    events = list(sens.structure_events(unstable_starts=plan.start == "edges", final_labels=final))
    for i, op in enumerate(plan.operations):
        if op.kind != "roll":
            continue
        before = orientations_before(mech, plan, rep, i)
        if before is None:
            continue
        labels, X, _ = before
        safe, below, above, k_o = sens.threshold_safe(np.asarray(X), op.x, jaw_error)
        for p, label in enumerate(labels):
            side = below if below["safe"][p] <= above["safe"][p] else above
            L, U = sens.maximum_contacts(int(side["maximum"][p]))
            e = int(sens.flat_edge[k_o[p]])
            where = f"[{label[0]}, {label[1]}]" if isinstance(label, list) else f"state {label}"
            events.append(Event(
                "threshold", float(safe[p]), float(side["gap"][p]), tuple(sorted({e, (e + 1) % sens.n, L, U})),
                f"roll at operation {i + 1} (x = {op.x:.6g}) from {where}: the threshold where contact line "
                f"{L}-{U} stands vertical is {side['gap'][p]:.4g} away", operation=i + 1,
                key=("threshold", mech.edge_orientation_label[k_o[p]], op.x, "below" if side is below else "above")))
    return events


def breaking_part_file(part, breaking):
    """The part file (JSON data, part units) of a breaking vertex member (a certificate's
    ``vertex_tolerance.breaking_part``) of ``part``."""
    return {"name": f"{part.name}_breaking", "units": part.units, "vertices": breaking["hull"],
            "thickness": part.thickness, "density": part.density_kg_m3,
            "note": f"hull vertices within {breaking['value']:.6g} {part.units} of {part.name}'s; from some start "
                    f"the plan ends {breaking['pose_error_rad']:.4g} rad from the nominal final pose, nearer "
                    f"another state (its pose ends {breaking['limit_rad']:.3g} rad away)"}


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


def smallest_breaking_part(plan, mech, rep, events, *, samples=32, seed=0):
    """The smallest vertex error found that breaks ``plan`` (poses, see the module): linearise
    every one of ``events``, push the ADVERSARY_EVENTS nearest (to first order) along their
    steepest directions (each vertex by the same distance), bisect on the replay, and sample
    ``samples`` random directions beside.  Returns a Member or None."""
    hull = mech.hull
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
        directions.append((u, g0 / norm.sum(), ev.text))
    directions = sorted(directions, key=lambda d: d[1])[:ADVERSARY_EVENTS]
    rng = np.random.default_rng(seed)
    reach = max([d[1] for d in directions] + [1e-3 * size])
    for _ in range(samples):
        a = rng.uniform(0, 2 * np.pi, len(hull))
        directions.append((np.column_stack([np.cos(a), np.sin(a)]), reach, "random direction"))
    best = None

    def broken(s, u):
        return breaks(plan, mech, rep, hull + s * u)
    for u, s0, why in directions:
        found = _break_along(lambda s: broken(s, u), s0, best.value if best else np.inf)
        if found is not None:
            s, (err, limit) = found
            best = Member(kind="vertex_error", value=float(s), hull=hull + s * u, tilt_rad=0.0,
                          pose_error_rad=err, limit_rad=limit, found_by=why)
    return best


def _break_along(broken, s0, below):
    """(s, (pose error, band)): the smallest breaking scale found by ``broken(s)`` from s0 outwards
    (0.25 s0 ... 8 s0), bisected, if below ``below``; else None."""
    passed, fail = 0.0, None
    for f in (0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 2.0, 3.0, 5.0, 8.0):
        s = f * s0
        if s >= below:
            break
        got = broken(s)
        if got is not None:
            fail = (s, got)
            break
        passed = s
    if fail is None:
        return None
    return _bisect(broken, passed, fail)


def _bisect(broken, passed, fail):
    lo, (hi, got) = passed, fail
    for _ in range(ADVERSARY_STEPS):
        mid = 0.5 * (lo + hi)
        r = broken(mid)
        if r is not None:
            hi, got = mid, r
        else:
            lo = mid
    return hi, got


def smallest_breaking_scalar(plan, mech, rep, axis, upper):
    """The smallest |bias| (axis "etch_bias", part units) or |tilt| (axis "jaw_tilt_rad", rad) found
    that breaks ``plan``: a scan of SCAN_POINTS steps outwards from 0 to ``upper`` on both signs,
    bisected at the first break.  Returns a Member or None."""
    def member(v):
        if axis == "etch_bias":
            return biased_hull(mech.hull, v), 0.0
        return mech.hull, v

    def broken(v):
        hull, tilt = member(v)
        return breaks(plan, mech, rep, hull, tilt)
    passed = 0.0
    for k in range(1, SCAN_POINTS + 1):
        v = upper * k / SCAN_POINTS
        for sign in (1.0, -1.0):
            got = broken(sign * v)
            if got is not None:
                s, (err, limit) = _bisect(lambda a: broken(sign * a), passed, (v, got))
                hull, tilt = member(sign * s)
                return Member(kind=axis, value=float(sign * s), hull=hull, tilt_rad=float(tilt),
                              pose_error_rad=err, limit_rad=limit, found_by=f"scan of the {axis.replace('_', ' ')}")
        passed = v
    return None
