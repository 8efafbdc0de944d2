"""Rest-to-rest motion profiles of one jaw axis under velocity, acceleration and jerk limits.

Two kinds, both starting and ending at rest with zero acceleration:

- ``scurve``: the time-optimal jerk-limited profile (seven segments of constant jerk
  +j, 0, -j, 0, -j, 0, +j).  Each limit is reached where the move is long enough for it;
  the duration is the shortest any motion under the three limits can have.
- ``minjerk``: the minimum-jerk quintic ``D (10 s^3 - 15 s^4 + 6 s^5)``, s = t / T, with the
  shortest T for which its peak speed (1.875 D / T), acceleration (5.7735 D / T^2) and jerk
  (60 D / T^3, at the ends) stay within the limits.  Smooth inside (C-infinity) but slower:
  1.23 x (jerk-bound moves) to 1.9 x (speed-bound moves) the S-curve's duration.

The default is ``scurve`` (TrajectoryLimits.profile): measured on the shortest plan of a random
12-gon (tools/bench/simulate.py --compare-profiles), its trajectory takes 11.8 s against the
quintic's 16.9 s (its rolls 3.3 s against 5.3 s) under the same limits, and both simulate
equally cleanly (24 of 24 starts in their states, largest slip burst 2.3e-4 vs 1.8e-4 of the
diagonal): the limits, not the profile's smoothness, bound what the jaws do to the part, so the
time-optimal profile wastes no time.  Its jerk is bang-bang (piecewise constant, within the
limit); ``minjerk`` remains for a controller that wants C-infinity commands.

Units: distances in the part's units, time s; the limits in part units / s, / s^2, / s^3.
A profile moves by ``distance`` (signed) from 0; ``evaluate`` returns position, velocity,
acceleration and jerk at any times (held at the end values outside [0, duration]).
"""
import math
from dataclasses import dataclass

import numpy as np

from squeezeroll.models.config import check_one_of
from squeezeroll.models.errors import SqueezeRollError

PROFILE_KINDS = ("scurve", "minjerk")
#: Peak |velocity|, |acceleration| and |jerk| of the minimum-jerk quintic per D / T^k.
MINJERK_PEAK_V = 1.875
MINJERK_PEAK_A = 10.0 / math.sqrt(3.0)
MINJERK_PEAK_J = 60.0


@dataclass(frozen=True)
class Profile:
    """A rest-to-rest move.  kind: one of PROFILE_KINDS.  distance: signed, part units.
    duration: s.  For ``scurve`` the segment boundaries ``t_knots`` (8, s) and the jerk of
    each segment ``jerks`` (7, part units / s^3); for ``minjerk`` both are empty."""
    kind: str
    distance: float
    duration: float
    t_knots: tuple = ()
    jerks: tuple = ()

    def evaluate(self, t):
        """(p, v, a, j) at times ``t`` (s, any shape): part units and their time derivatives."""
        t = np.asarray(t, dtype=float)
        if self.duration == 0.0:
            z = np.zeros_like(t)
            return z + self.distance, z, z, z
        inside = (t > 0.0) & (t < self.duration)
        tc = np.clip(t, 0.0, self.duration)
        if self.kind == "minjerk":
            p, v, a, j = _minjerk(self.distance, self.duration, tc)
        else:
            p, v, a, j = _piecewise_jerk(np.asarray(self.t_knots), np.asarray(self.jerks), tc)
        p = np.where(t >= self.duration, self.distance, np.where(t <= 0.0, 0.0, p))
        return p, np.where(inside, v, 0.0), np.where(inside, a, 0.0), np.where(inside, j, 0.0)

    def peaks(self, samples=4001):
        """Largest |v|, |a|, |j| over the move: closed form for ``minjerk``; for ``scurve`` v and a
        on a dense grid with the knots (a is extreme on a knot) and the exact segment jerks."""
        if self.duration == 0.0:
            return 0.0, 0.0, 0.0
        D, T = abs(self.distance), self.duration
        if self.kind == "minjerk":
            return MINJERK_PEAK_V * D / T, MINJERK_PEAK_A * D / T ** 2, MINJERK_PEAK_J * D / T ** 3
        knots = np.asarray(self.t_knots, dtype=float)
        grid = np.union1d(np.linspace(0.0, T, samples), 0.5 * (knots[1:] + knots[:-1]))
        grid = np.union1d(grid, knots)
        _, v, a, _ = _piecewise_jerk(knots, np.asarray(self.jerks), grid)
        return float(np.abs(v).max()), float(np.abs(a).max()), float(np.abs(self.jerks).max())

    def to_dict(self):
        return {"kind": self.kind, "distance": self.distance, "duration_s": self.duration,
                "t_knots_s": list(self.t_knots), "jerks": list(self.jerks)}


@dataclass(frozen=True)
class ProfileSequence:
    """Rest-to-rest moves one after the other, the axis at rest between them (a move that stops
    on the way).  kind: the pieces' kind; distance: signed, part units (their sum); duration: s;
    pieces: (Profile, ...); t_starts: (s, ...) when each starts; p_starts: where (part units)."""
    kind: str
    distance: float
    duration: float
    pieces: tuple
    t_starts: tuple
    p_starts: tuple

    def evaluate(self, t):
        """(p, v, a, j) at times ``t`` (s, any shape), as Profile.evaluate."""
        t = np.asarray(t, dtype=float)
        p = np.full(t.shape, self.distance if len(self.pieces) == 0 else 0.0)
        v, a, j = np.zeros_like(t), np.zeros_like(t), np.zeros_like(t)
        for piece, t0, p0 in zip(self.pieces, self.t_starts, self.p_starts):
            at = t >= t0  # each later piece overwrites: at rest between pieces, so the ends agree
            pp, vv, aa, jj = piece.evaluate(t[at] - t0)
            p[at], v[at], a[at], j[at] = p0 + pp, vv, aa, jj
        return p, v, a, j

    def peaks(self):
        """Largest |v|, |a|, |j| over the pieces."""
        if not self.pieces:
            return 0.0, 0.0, 0.0
        return tuple(float(x) for x in np.max([piece.peaks() for piece in self.pieces], axis=0))

    def to_dict(self):
        return {"kind": "sequence", "distance": self.distance, "duration_s": self.duration,
                "pieces": [{"t_start_s": t0, "p_start": p0, **piece.to_dict()}
                           for piece, t0, p0 in zip(self.pieces, self.t_starts, self.p_starts)]}


def make_stopping_profile(kind, distance, stops, vmax, amax, jmax):
    """A ProfileSequence of ``kind`` moves by ``distance`` (part units) that comes to rest at each
    of ``stops`` (unsigned distances from the start, part units, strictly inside the move)."""
    D = abs(float(distance))
    sign = 1.0 if distance >= 0 else -1.0
    at = sorted({float(x) for x in stops if 0.0 < x < D})
    pieces, t_starts, p_starts = [], [], []
    t = p = 0.0
    for a, b in zip([0.0] + at, at + [D]):
        piece = make_profile(kind, sign * (b - a), vmax, amax, jmax)
        pieces.append(piece)
        t_starts.append(t)
        p_starts.append(p)
        t += piece.duration
        p += piece.distance
    return ProfileSequence(kind, float(distance), float(t), tuple(pieces), tuple(t_starts), tuple(p_starts))


def make_profile(kind, distance, vmax, amax, jmax):
    """The ``kind`` profile moving by ``distance`` (part units) under the limits (> 0)."""
    check_one_of("make_profile", "kind", kind, PROFILE_KINDS)
    for name, value in (("vmax", vmax), ("amax", amax), ("jmax", jmax)):
        if not (value > 0 and math.isfinite(value)):
            raise SqueezeRollError(f"'{name}' must be a positive number; given {value!r}.")
    distance = float(distance)
    if distance == 0.0:
        return Profile(kind, 0.0, 0.0)
    return (scurve if kind == "scurve" else minimum_jerk)(distance, vmax, amax, jmax)


def minimum_jerk(distance, vmax, amax, jmax):
    """Minimum-jerk quintic of the shortest duration within the limits."""
    D = abs(distance)
    T = max(MINJERK_PEAK_V * D / vmax, math.sqrt(MINJERK_PEAK_A * D / amax), (MINJERK_PEAK_J * D / jmax) ** (1 / 3))
    return Profile("minjerk", float(distance), float(T))


def scurve(distance, vmax, amax, jmax):
    """Time-optimal jerk-limited rest-to-rest profile (seven constant-jerk segments).

    With Tj the jerk time, Ta the acceleration time (Ta >= 2 Tj) and Tv the cruise time:
    the peak speed v satisfies D = v (Ta + Tv); Ta = 2 sqrt(v / j) when v j < a^2 (the
    acceleration limit is not reached), else Ta = a / j + v / a.
    """
    D = abs(distance)
    v = vmax
    if D < v * _accel_time(v, amax, jmax):  # the speed limit is not reached: solve for the peak v
        v = (D * D * jmax / 4.0) ** (1 / 3)  # jerk-limited: D = 2 v sqrt(v / j)
        if v * jmax > amax * amax:  # the acceleration limit is reached: D = v (a / j + v / a)
            r = amax / jmax
            v = 0.5 * amax * (-r + math.sqrt(r * r + 4.0 * D / amax))
    Ta = _accel_time(v, amax, jmax)
    Tj = min(amax / jmax, 0.5 * Ta)
    Tv = max(D / v - Ta, 0.0)
    Tc = Ta - 2.0 * Tj  # constant-acceleration time
    durations = [Tj, Tc, Tj, Tv, Tj, Tc, Tj]
    sign = 1.0 if distance > 0 else -1.0
    jerks = [sign * jmax, 0.0, -sign * jmax, 0.0, -sign * jmax, 0.0, sign * jmax]
    knots = np.concatenate([[0.0], np.cumsum(durations)])
    # Round-off: make the profile end exactly at the distance by scaling the jerks (relative 1e-15).
    p_end = _piecewise_jerk(knots, np.asarray(jerks), np.array([knots[-1]]))[0][0]
    scale = distance / p_end if p_end != 0 else 1.0
    return Profile("scurve", float(distance), float(knots[-1]), tuple(float(k) for k in knots),
                   tuple(float(j * scale) for j in jerks))


def _accel_time(v, amax, jmax):
    """Time to reach speed v from rest under the acceleration and jerk limits."""
    if v * jmax < amax * amax:
        return 2.0 * math.sqrt(v / jmax)
    return amax / jmax + v / amax


def _piecewise_jerk(knots, jerks, t):
    """Exact integration of piecewise-constant jerk from rest: (p, v, a, j) at times t."""
    n = len(jerks)
    p0, v0, a0 = np.zeros(n + 1), np.zeros(n + 1), np.zeros(n + 1)
    for k in range(n):
        h = knots[k + 1] - knots[k]
        j = jerks[k]
        a0[k + 1] = a0[k] + j * h
        v0[k + 1] = v0[k] + a0[k] * h + j * h * h / 2.0
        p0[k + 1] = p0[k] + v0[k] * h + a0[k] * h * h / 2.0 + j * h ** 3 / 6.0
    k = np.clip(np.searchsorted(knots, t, side="right") - 1, 0, n - 1)
    h = t - knots[k]
    j = jerks[k]
    a = a0[k] + j * h
    v = v0[k] + a0[k] * h + j * h * h / 2.0
    p = p0[k] + v0[k] * h + a0[k] * h * h / 2.0 + j * h ** 3 / 6.0
    return p, v, a, j


def _minjerk(D, T, t):
    s = t / T
    p = D * (10 * s ** 3 - 15 * s ** 4 + 6 * s ** 5)
    v = D / T * (30 * s ** 2 - 60 * s ** 3 + 30 * s ** 4)
    a = D / T ** 2 * (60 * s - 180 * s ** 2 + 120 * s ** 3)
    j = D / T ** 3 * (60 - 360 * s + 360 * s ** 2)
    return p, v, a, j
