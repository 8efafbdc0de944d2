"""Replay a plan for a whole tolerance class at once, on pose bands (models/pose_bands.py).

The set after each operation is a set of zones: every member of the class, from every start of
the convention, rests after that operation at an orientation inside one of them.  A squeeze
from an interval of orientations may end in every zone it can reach downhill (and, with
``min_well_depth``, in the neighbours of a well the class can make shallower than that).  A roll
by x (off by up to the jaw error E) from a zone [lo, hi] ends, before its squeeze, inside

    [ the least turn: from lo by x - E with d + envelope,  the most: from hi by x + E with d - envelope ]

(the roll obeys dx = d dtheta for every member and |d_member - d| <= envelope; a tilt adds its
windows' height change), then squeezes.  Every member's state label may differ from the nominal one;
what is proven is the pose: every point of every final zone lies nearer a state of the nominal
final class than half the angle to the next state (models/pose_bands.pose_limits; ``reach``), so
every member ends within ``pose_within_rad`` of it, in its pose (docs/band-replay.md).  Members
are not followed one by one, so the replay is sound and may be cautious (a "not proven" is not a
refutation).
"""
import math
from dataclasses import dataclass

import numpy as np

from squeezeroll.models.mechanics import TWO_PI, wrap_angle
from squeezeroll.models.pose_bands import pose_limits
from squeezeroll.models.rollsets import ROUNDING_REL
from squeezeroll.models.wells import well_depths

#: Newton steps on each roll's end orientation (then one step makes it sound).
NEWTON_STEPS = 4


@dataclass(frozen=True)
class BandReplay:
    """sets: per operation, the zone indices (PoseBands.zones) the class may rest in.  proven:
    every point of every final zone lies in the pose of a state of the final class (nearer it than
    half the angle to the next state).  pose_within_rad: how
    far (rad) a member may end from that state (None unless proven).  reason: why not proven."""
    sets: tuple
    proven: bool
    pose_within_rad: float = None
    reason: str = None


def roll_ends(bands, lo, hi, x, jaw_error):
    """(a, b) arrays: where rolls by x (part units, jaw error <= jaw_error) from every orientation
    in [lo, hi] (arrays, rad, lifted) end before their squeeze, for every member of the class."""
    m = bands.mech
    e = jaw_error + 4.0 * ROUNDING_REL * m.X_rev  # the replay's round-off, so the tool agrees
    a = _solve(bands, np.asarray(lo, dtype=float), x - e, lowest=True)
    b = _solve(bands, np.asarray(hi, dtype=float), x + e, lowest=False)
    return a, b


def _solve(bands, theta0, x, lowest):
    """The lowest (or highest) orientation a roll by x from theta0 may end at over the class:
    forwards the least turn (d as large as the class allows), backwards the most, or the
    reverse for the highest.  Newton steps on the bound of the travel, then one step that makes
    the result sound: the bound's slope is at least d_min - envelope - tilt, so a residual r
    moves the end by at most r / that."""
    m = bands.mech
    direction = 1.0 if x >= 0 else -1.0
    least_turn = lowest == (x >= 0)
    sign = 1.0 if least_turn else -1.0  # more d turns less
    target = abs(x)
    slope_min = bands.d_min - bands.envelope - bands.tilt_height

    F0 = m.F(theta0)

    def residual(t):
        theta = theta0 + direction * t
        return direction * (m.F(theta) - F0) + sign * (bands.envelope * t + tilt_integral(bands, theta0, theta)) - target
    t = direction * (m.F_inverse(F0 + direction * target) - theta0)
    for _ in range(NEWTON_STEPS):
        slope = np.maximum(m.jaw_distance(theta0 + direction * t) + sign * bands.envelope, slope_min)
        t = np.maximum(t - residual(t) / slope, 0.0)
    r = residual(t)
    if least_turn:  # must not pass the true end: step back where the bound already exceeds x
        t = np.where(r > 0, t - r / slope_min, t)
    else:
        t = np.where(r < 0, t - r / slope_min, t)
    return theta0 + direction * np.maximum(t, 0.0)


def tilt_integral(bands, u, v):
    """The most a tilt changes the integral of d between u and v (arrays, lifted; part units x
    rad): the upper windows' overlap with [u, v] (at most G of each) times the flat edge's
    height change there."""
    if not bands.tol.jaw_tilt_rad:
        return np.zeros(np.shape(u))
    m, G = bands.mech, bands.tol.jaw_tilt_rad
    a, b = np.minimum(u, v)[..., None, None], np.maximum(u, v)[..., None, None]
    lifts = np.arange(math.floor(float(np.min(a)) / TWO_PI) - 1, math.floor(float(np.max(b)) / TWO_PI) + 2)
    centre = m.edge_theta[:, None] + TWO_PI * lifts[None, :]
    half = bands.window[:, None]
    overlap = np.clip(np.minimum(b, centre + half) - np.maximum(a, centre - half), 0.0, G)
    return np.sum(overlap * bands.tilt_rate[:, None], axis=(-2, -1))


def band_replay(bands, operations, start, final_states, nominal_sets, min_well_depth=0.0, final_poses=None):
    """Replay ``operations`` (Squeeze / Roll) for the class of ``bands`` (PoseBands) from every
    start of ``start`` ("any" or "edges").  final_states: the nominal final class (state ids);
    nominal_sets: the nominal replay's set after each operation (for the reason).  final_poses:
    (theta, limit), arrays (rad) of the final class's orientations and their pose limits, when
    they are not those of ``bands.mech``'s states ``final_states`` (bands around another part,
    judged against the nominal part's poses)."""
    m = bands.mech
    if not bands.zones:  # computed first: the zones may find the class outside the model
        return BandReplay(sets=(), proven=False, reason=f"outside the model: {bands.invalid_reason}")
    Z = len(bands.zones)
    unreliable = unreliable_zones(bands, min_well_depth)
    current = None  # intervals before the first operation: unknown (any) or the edge orientations
    if start == "edges":
        current = [(float(t - w), float(t + w)) for t, w in zip(m.edge_theta, bands.window)]
        origin = [None] * len(current)
    sets, links = [], []
    for i, op in enumerate(operations):
        if op.kind == "squeeze":
            entry = {j: None for j in range(Z)} if current is None else _entries(bands, current, origin)
        else:
            if current is None:
                return BandReplay(sets=tuple(sets), proven=False,
                                  reason=f"operation {i + 1} rolls an orientation that is not known")
            lo = np.array([a for a, _ in current])
            hi = np.array([b for _, b in current])
            a, b = roll_ends(bands, lo, hi, op.x, bands.tol.jaw_error)
            entry = _entries(bands, list(zip(a.tolist(), b.tolist())), origin)
        stops = settle(bands, entry, unreliable)
        links.append(stops)
        sets.append(tuple(sorted(stops)))
        order = sorted(stops)
        current = [(bands.zones[j].lo, bands.zones[j].hi) for j in order]
        origin = order
    if current is None:
        return BandReplay(sets=(), proven=False, reason="the plan has no operation and the orientation is not known")
    final = list(final_states)
    theta_f, limit_f = final_poses if final_poses is not None else (m.state_theta[final], pose_limits(m)[final])
    width = 0.0
    for k, (lo, hi) in enumerate(current):  # the final zones (or, with no operation, the starts' windows)
        # The final orientation nearest the whole interval; the interval must lie within its pose.
        s = min(range(len(theta_f)), key=lambda f: reach(lo, hi, theta_f[f]))
        far = reach(lo, hi, theta_f[s])
        if not far < limit_f[s]:
            reason = (_trace(bands, operations, links, nominal_sets, origin[k], final_states) if sets else
                      f"the start window {lo:.6g}..{hi:.6g} rad reaches out of every final state's pose")
            return BandReplay(sets=tuple(sets), proven=False, reason=reason)
        width = max(width, far)
    return BandReplay(sets=tuple(sets), proven=True, pose_within_rad=width)


def reach(lo, hi, theta):
    """Largest distance (rad) from ``theta``, lifted by whole turns to the turn nearest the middle
    of [lo, hi] (lifted, lo <= hi), to a point of [lo, hi]: half the width plus the middle's
    distance.  Every point of the interval lies on the circle at most this far from ``theta``,
    whatever the interval: one that wraps round (width 2 pi or more) reaches pi or farther."""
    return float(0.5 * (hi - lo) + abs(wrap_angle(0.5 * (lo + hi) - theta)))


def _entries(bands, intervals, origin):
    """{zone: the index in ``origin`` it came from} for squeezes from ``intervals``."""
    out = {}
    for (a, b), src in zip(intervals, origin):
        for j in bands.zones_meeting(a, b):
            out.setdefault(j, src)
    return out


def settle(bands, entry, unreliable):
    """{zone: (zone it was entered from or came through, source)}: the zones a squeeze comes to
    rest in, from the zones it first arrives in."""
    Z = len(bands.zones)
    stack = [(j, src) for j, src in entry.items()]
    seen, stops = set(), {}
    while stack:
        j, src = stack.pop()
        if j in seen:
            continue
        seen.add(j)
        z = bands.zones[j]
        if z.can_stop:
            stops[j] = src
        nxt = []
        if z.exits_after:
            nxt.append((j + 1) % Z)
        if z.exits_before:
            nxt.append((j - 1) % Z)
        if z.can_stop and unreliable[j]:
            nxt += [_next_stop(bands, j, +1), _next_stop(bands, j, -1)]
        stack += [(k, src) for k in nxt if k not in seen]
    return stops


def _next_stop(bands, j, step):
    Z = len(bands.zones)
    k = (j + step) % Z
    while not bands.zones[k].can_stop and k != j:
        k = (k + step) % Z
    return k


def unreliable_zones(bands, min_well_depth):
    """(Z,) bool: with ``min_well_depth`` H > 0, the zones where a compliant squeeze may overshoot:
    no nominal state, or a well the class can make shallower than H (depth - 2 envelope)."""
    Z = len(bands.zones)
    if not min_well_depth > 0:
        return np.zeros(Z, dtype=bool)
    depth = well_depths(bands.mech)
    return np.array([len(z.states) != 1 or depth[z.states[0]] - 2 * bands.envelope < min_well_depth
                     for z in bands.zones])


def _trace(bands, operations, links, nominal_sets, j, final_states):
    """Why the final zone j spoils the proof: the first operation on its way that reaches a zone
    holding no state of the nominal part's set there, in words."""
    chain = [j]
    for i in range(len(links) - 1, 0, -1):
        src = links[i][chain[-1]]
        if src is None:
            break
        chain.append(src)
    chain.reverse()  # chain[k] is the zone after operation (len(links) - len(chain) + k)
    first_op = len(links) - len(chain)
    for k, zj in enumerate(chain):
        i = first_op + k
        z = bands.zones[zj]
        expected = set(nominal_sets[i]) if i < len(nominal_sets) else set()
        if len(z.states) != 1 or not set(z.states) <= expected:
            op = operations[i]
            what = "the squeeze" if op.kind == "squeeze" else f"the roll by x = {op.x:.6g}"
            came = (f" from the band {_band(bands, chain[k - 1])}" if k > 0 else "")
            return (f"operation {i + 1} ({what}){came} may end in the band {_band(bands, zj)}; "
                    f"the nominal part ends in states {sorted(expected)} there")
    return (f"the final band {_band(bands, j)} reaches farther from the final states {sorted(final_states)} than "
            f"half the angle to the next state")


def _band(bands, j):
    z = bands.zones[j]
    held = (f"state{'s' if len(z.states) > 1 else ''} {list(z.states)}" if z.states else "no nominal state")
    return f"{z.lo:.6g}..{z.hi:.6g} rad ({held}; {z.why})"
