"""The friction-jaw-accuracy curve of a part: the least friction mu*(m) over the plans that keep a
jaw-error margin m, from the mechanics' resolution to the largest margin any plan has.

A more accurate gripper (smaller m) may use narrower cells and place each roll nearer the
inner end of its cell, so mu*(m) can only fall as m falls (docs/conventions.md).  Among the
shortest plans it falls too while the shortest length stays the same, and may jump up where a
smaller m admits a shorter plan.  The curve is computed from exact evaluations
(part_friction.minimum_needs) by bisection on m, which is exact for a monotone function down
to adjacent floating-point margins:

- a *flat* step, where mu* is constant, ends where mu* first drops below its value;
- a *sloped* step is where mu* rises continuously with m (a roll ends while the part still
  turns towards a flat edge, and |cot beta| there grows with the margin).  A flat value is
  always one of the finitely many phase-end values of |cot beta| (the FrictionTable levels),
  so a sloped stretch is followed down to the next such level below it.

Every step states its margin range, its values at both ends and the plans that attain them.
For a required margin r the step that applies is the one with the smallest ``margin`` >= r.
"""
import csv
import io
import math
from dataclasses import dataclass
from typing import Tuple

import numpy as np

from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.rollsets import ROUNDING_REL
from squeezeroll.models.symmetry import margin_resolution, mechanical_symmetry_order
from squeezeroll.planner.plan import plan_from_search
from squeezeroll.verify.closed_form import FrictionTable
from squeezeroll.verify.part_friction import any_length_need, friction_problem, shortest_need, shortest_plan

#: Exact evaluations drawn inside each step whose value varies.
PROFILE_POINTS = 8
#: Two friction values closer than this (relative) are one: round-off between the same phase end
#: of twin states, or a sloped stretch crossing a level without a jump.
REL_CONTINUOUS = 1e-12


def _same(a, b):
    return abs(a - b) <= REL_CONTINUOUS * max(abs(a), abs(b))


@dataclass(frozen=True)
class CurveStep:
    """One step of the curve, covering required margins in (margin_lo, margin] (part units; the
    last step reaches down to the resolution itself).  mu_min / mu_min_shortest: the exact
    minima at ``margin``; *_lo: their limits just above margin_lo (equal on a flat step).
    length: the shortest plan length on the step.  plan / shortest_plan: planner Plans that
    attain the values at ``margin`` (and keep it everywhere in the step)."""
    margin: float
    margin_lo: float
    mu_min: float
    mu_min_lo: float
    mu_min_shortest: float
    mu_min_shortest_lo: float
    length: int
    plan: object
    shortest_plan: object
    #: Exact (margin, mu_min, mu_min_shortest) inside a step that is not flat, for drawing it.
    profile: Tuple[Tuple[float, float, float], ...] = ()

    @property
    def flat(self):
        """True when the any-length minimum is constant on the step."""
        return _same(self.mu_min, self.mu_min_lo)

    @property
    def flat_shortest(self):
        """True when the minimum among the shortest plans is constant on the step."""
        return _same(self.mu_min_shortest, self.mu_min_shortest_lo)

    def to_dict(self):
        def plan(p):
            return {"paper_notation": p.paper_notation(6), "length": p.length,
                    "operations": [op.to_dict() for op in p.operations]}
        return {"margin": self.margin, "margin_lo": self.margin_lo, "mu_min": self.mu_min,
                "mu_min_lo": self.mu_min_lo, "mu_min_shortest": self.mu_min_shortest,
                "mu_min_shortest_lo": self.mu_min_shortest_lo, "flat": self.flat,
                "flat_shortest": self.flat_shortest, "length": self.length,
                "plan": plan(self.plan), "shortest_plan": plan(self.shortest_plan),
                "profile": [list(p) for p in self.profile]}


@dataclass(frozen=True)
class FrictionCurve:
    """Steps sorted by decreasing margin; resolution and largest_margin bound them (part units)."""
    steps: Tuple[CurveStep, ...]
    resolution: float
    largest_margin: float
    evaluations: int

    def to_dict(self):
        return {"resolution": self.resolution, "largest_margin": self.largest_margin,
                "curve": [s.to_dict() for s in self.steps]}

    def to_csv(self):
        """The steps as CSV text (part units), one row a step, decreasing margin."""
        out = io.StringIO()
        w = csv.writer(out, lineterminator="\n")
        w.writerow(["margin", "margin_lo", "mu_min", "mu_min_lo", "mu_min_shortest", "mu_min_shortest_lo", "length",
                    "plan", "shortest_plan"])
        for s in self.steps:
            w.writerow([repr(s.margin), repr(s.margin_lo), repr(s.mu_min), repr(s.mu_min_lo), repr(s.mu_min_shortest),
                        repr(s.mu_min_shortest_lo), s.length, s.plan.paper_notation(6),
                        s.shortest_plan.paper_notation(6)])
        return out.getvalue()

    def at(self, margin):
        """The step that applies to a required margin (part units), or None outside the curve."""
        if not self.resolution <= margin <= self.largest_margin:
            return None
        return min((s for s in self.steps if s.margin >= margin), key=lambda s: s.margin)


class _Oracle:
    """Exact minima at a margin (part units), each computed once."""

    def __init__(self, part, mech, start, stroke):
        self.part, self.mech, self.start, self.stroke = part, mech, start, stroke
        self.cache, self.problems = {}, {}

    def _problem(self, m):
        """The friction problem at margin m, built once for every question asked there."""
        if m not in self.problems:
            self.problems[m] = friction_problem(self.part, self.mech, start=self.start, stroke=self.stroke, margin=m)
        return self.problems[m]

    def _get(self, what, m):
        key = (what, m)
        if key not in self.cache:
            problem = self._problem(m)
            self.cache[key] = {"any": lambda: any_length_need(problem, self.part.units),
                               "shortest": lambda: shortest_plan(problem, self.part.units),
                               "among_shortest": lambda: shortest_need(problem, self.length(m), self.part.units),
                               }[what]()
        return self.cache[key]

    def feasible(self, m):
        return self._get("shortest", m) is not None

    def length(self, m):
        return len(self._get("shortest", m).ops)

    def any_length(self, m):
        return self._get("any", m).value

    def shortest(self, m):
        return self._get("among_shortest", m).value

    def plans(self, m):
        return self._get("any", m), self._get("among_shortest", m)

    def any_below(self, m, v):
        """True when some plan keeping margin m needs less than v (a search pruned at v)."""
        return self._below("any", m, v, lambda p: any_length_need(p, self.part.units, below=v))

    def shortest_below(self, m, v):
        """True when some shortest plan keeping margin m needs less than v."""
        return self._below("among_shortest", m, v,
                           lambda p: shortest_need(p, self.length(m), self.part.units, below=v))

    def _below(self, what, m, v, search):
        if (what, m) in self.cache:
            return self.cache[(what, m)].value < v
        key = (what, m, v)
        if key not in self.cache:
            self.cache[key] = search(self._problem(m)) is not None
        return self.cache[key]


def _bisect(holds, lo, hi, tol):
    """(a, b): a with holds(a) and b > a within tol (part units) with not holds(b), for a predicate
    true at lo, false at hi and monotone in between (true below some margin).  Geometric steps
    first, down to adjacent floats when tol is 0."""
    while hi > 2.0 * lo:
        mid = math.sqrt(lo * hi)
        lo, hi = (mid, hi) if holds(mid) else (lo, mid)
    while hi - lo > tol:
        mid = 0.5 * (lo + hi)
        if mid <= lo or mid >= hi:
            break
        lo, hi = (mid, hi) if holds(mid) else (lo, mid)
    return lo, hi


def _tops(f, below, lo, hi, levels, tol, upper):
    """Margins in [lo, hi] (descending, hi first) where a step of the non-decreasing function f
    begins, going down: the top of each flat stretch and of each sloped one.  below(m, v) is
    f(m) < v, answered more cheaply.  tol (part units) is the margin below which f cannot tell
    two margins apart (round-off of the placed x); each top t found below hi is bracketed to
    tol, and upper[t] gets a margin of the step above it."""
    tops, b = [hi], hi
    while True:
        v = f(b)
        lower = v * (1 - REL_CONTINUOUS)  # values within round-off of v are v
        if f(lo) >= lower:
            return tops
        a, a_up = _bisect(lambda m: below(m, lower), lo, b, tol)
        if b - a_up > tol:  # flat on [a_up, b]: the next step starts just below
            tops.append(a)
            upper[a] = a_up
            b = a
            continue
        under = levels[levels < lower]
        lam = under[-1] * (1 + REL_CONTINUOUS) if len(under) else -np.inf
        if f(lo) > lam:
            return tops  # sloped all the way down to lo
        c, c_up = _bisect(lambda m: below(m, lam), lo, b, tol)  # f <= the level (lam is just above it)
        jump = not _same(f(c_up), f(c))
        if jump or (c - tol >= lo and _same(f(c - tol), f(c))):
            tops.append(c)  # a jump, or a flat stretch begins at c
            upper[c] = c_up
        b = c


def friction_curve(part, mech, *, start="any", stroke=None):
    """The FrictionCurve of ``part`` (Mechanics ``mech``) for a start convention and stroke."""
    oracle = _Oracle(part, mech, start, stroke)
    resolution = margin_resolution(mech, mechanical_symmetry_order(mech))
    tol = ROUNDING_REL * mech.X_rev
    if not oracle.feasible(resolution):
        raise SqueezeRollError(f"{part.source or part.name}: no plan orients the part within the stroke, at any "
                               f"jaw-error margin.")
    # No cell is wider than X_rev, so a plan feasible at X_rev has no roll (its margin is unlimited).
    top = mech.X_rev if oracle.feasible(mech.X_rev) else _bisect(oracle.feasible, resolution, mech.X_rev, 0.0)[0]
    table = FrictionTable(mech)
    levels = np.unique(np.concatenate([table.side_before, table.side_after, [0.0]]))

    upper = {}  # cut -> a margin just above it (within tol), in the step above
    cuts = set(_tops(oracle.any_length, oracle.any_below, resolution, top, levels, tol, upper))
    # The shortest length falls with the margin in steps; within each the minimum is monotone.
    hi = top
    while True:
        ell = oracle.length(hi)
        if oracle.length(resolution) == ell:
            lo = resolution
        else:
            hi_next, lo = _bisect(lambda m: oracle.length(m) < ell, resolution, hi, tol)
        cuts.update(_tops(oracle.shortest, oracle.shortest_below, lo, hi, levels, tol, upper))
        if lo == resolution:
            break
        hi = hi_next
        cuts.add(hi)
        upper[hi] = lo
    # Margins closer than tol are one: f cannot tell them apart (equal cells of twin states come
    # out a few round-offs apart); the smaller survives.
    margins = []
    for m in sorted(cuts):
        if not margins or m - margins[-1] > tol:
            margins.append(m)
        elif m in upper or margins[-1] in upper:
            upper[margins[-1]] = max(upper.get(margins[-1], m), upper.get(m, m))
    margins = margins[::-1]
    top = margins[0]
    steps = []
    for k, m in enumerate(margins):
        m_lo = margins[k + 1] if k + 1 < len(margins) else resolution
        above = upper.get(m_lo, float(np.nextafter(m_lo, np.inf))) if k + 1 < len(margins) else resolution
        best, shortest = oracle.plans(m)
        sloped = not (_same(best.value, oracle.any_length(above)) and _same(shortest.value, oracle.shortest(above)))
        inside = np.geomspace(above, m, PROFILE_POINTS + 2)[1:-1] if sloped else ()
        steps.append(CurveStep(
            profile=tuple((float(r), oracle.any_length(r), oracle.shortest(r)) for r in inside),
            margin=m, margin_lo=m_lo, mu_min=best.value, mu_min_lo=oracle.any_length(above),
            mu_min_shortest=shortest.value, mu_min_shortest_lo=oracle.shortest(above),
            length=len(shortest.ops), plan=plan_from_search(part, best.search_result()),
            shortest_plan=plan_from_search(part, shortest.search_result())))
    return FrictionCurve(steps=tuple(steps), resolution=resolution, largest_margin=top,
                         evaluations=len(oracle.cache))
