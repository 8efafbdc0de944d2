"""The search for the smallest change that meets the goals (``squeezeroll design``).

Each family of changes (design/changes.py) has one size.  The goals' verdict is piecewise
constant in it (the states, the plan's length, its cells and friction, the symmetry change only
where the hull's combinatorics do), so the search scans each family from the minimum feature
up to the size at the area limit, and where the verdict turns from failing to met it bisects
the size on the planner's own outputs (design/goals.judge) down to the drawing's grid: the
breakpoint.  The family's smallest meeting change is the one just past it.  The families'
results are ranked by area change; the smallest is certified (verify/certify.py, with the
friction at the trajectory's speed, verified by verify/checker.py) and is the answer when its
certificate holds; when it does not, the same family's next size on the scan's grid that the
planner passes joins the ranking, and the next smallest is certified.
When nothing within the area limit meets the goals, the scan goes on to NEAREST_MISS_FACTOR x
the limit to name the nearest miss.
"""
import time
from dataclasses import dataclass

import numpy as np

from squeezeroll.design.changes import (Change, apply_change, area_change, drawing_area, drawing_grid, families,
                                        too_small)
from squeezeroll.design.goals import Goals, judge
from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.hull import bbox_diagonal

#: Sizes tried per family between the minimum feature and the area limit (then bisected).
SCAN_STEPS = 40
#: Bisection on a family's size stops when its bracket is this fraction of the part's size
#: (or the drawing's grid step, whichever is larger).
BISECT_REL = 1e-7
#: Without a change within the limit, the scan goes on to this x the area limit for the nearest miss.
NEAREST_MISS_FACTOR = 5.0
#: Families whose smallest meeting change is certified for the ranked table (the smallest first).
CERTIFIED_ALTERNATIVES = 6
#: Certificates tried beyond those when one fails its certificate (each time on the same family's
#: next size that the planner passes).
CERTIFY_RETRIES = 12
#: Default minimum feature, metres (2 um, a MEMS process's) and area limit (fraction of the part's area).
DEFAULT_MIN_FEATURE_M = 2e-6
DEFAULT_MAX_AREA_CHANGE = 0.02


def default_min_feature(part):
    """DEFAULT_MIN_FEATURE_M in the part's units."""
    from squeezeroll.models.units import metres_per

    return DEFAULT_MIN_FEATURE_M / metres_per(part.units)


@dataclass(frozen=True)
class Limits:
    """What a change may be: min_feature (part units): every change at least this wide and no edge
    it makes shorter; max_area_change: fraction of the drawing's area; keep: hull edges untouched."""
    min_feature: float
    max_area_change: float = DEFAULT_MAX_AREA_CHANGE
    keep: tuple = ()

    def __post_init__(self):
        if not (np.isfinite(self.min_feature) and self.min_feature > 0):
            raise SqueezeRollError(f"Limits: min_feature must be a positive length; given {self.min_feature!r}.")
        if not (np.isfinite(self.max_area_change) and 0 < self.max_area_change < 1):
            raise SqueezeRollError(f"Limits: max_area_change must be a fraction in (0, 1); given "
                                   f"{self.max_area_change!r}.")


@dataclass
class Candidate:
    """A change (None: the drawing itself), its area change (fraction of the drawing's area) and
    its design.goals.Judgement."""
    change: Change
    area_change: float
    judgement: object

    @property
    def met(self):
        return self.judgement.met


@dataclass
class DesignResult:
    """best: the Candidate that meets every goal with a certificate (the drawing itself when
    ``changed`` is False), or None; refusal: one line when best is None; alternatives: each
    family's result, smallest area first; evaluations: how many drawings were judged."""
    base: Candidate
    best: Candidate
    alternatives: list
    refusal: str
    goals: Goals
    limits: Limits
    evaluations: int = 0
    time_s: float = 0.0

    @property
    def changed(self):
        return self.best is not None and self.best.change is not None

    def to_dict(self):
        """The answer as ``design --json`` prints it (lengths part units, area changes fractions of
        the drawing's area)."""
        part = self.base.judgement.part
        out = {"part": part.name, "units": part.units, "goals": self.goals.words(part.units),
               "limits": {"min_feature": self.limits.min_feature, "max_area_change": self.limits.max_area_change,
                          "keep": list(self.limits.keep)},
               "changed": self.changed, "goals_met": self.best is not None, "refusal": self.refusal,
               **candidate_dict(self.best, part.n),
               "alternatives": [candidate_dict(c, part.n) for c in self.alternatives],
               "evaluations": self.evaluations, "time_s": self.time_s}
        if self.best is None:
            out["failing"] = [{"goal": g, "why": w} for g, w in self.base.judgement.failed]
        return out


def candidate_dict(c, n):
    """A Candidate's figures (None: every figure None); ``certified`` None when not certified."""
    j = None if c is None else c.judgement
    plan = None if j is None else j.plan
    return {"area_change": None if c is None else c.area_change,
            "changes": [] if c is None or c.change is None else [c.change.to_dict(n)],
            "plan_length": None if plan is None else plan.length,
            "mu_required": None if j is None else j.mu_required,
            "final_states": None if plan is None else list(plan.final_states),
            "vertex_tolerance_guaranteed": None if j is None else j.vertex_tolerance_guaranteed,
            "certified": None if j is None or j.cert is None else bool(j.cert.certified),
            "failing": None if j is None or j.met else {"goal": j.failed[0][0], "why": j.failed[0][1]}}


class _Family:
    """One family's sizes and the drawings they give (memoised: a size is judged once)."""

    def __init__(self, part, family, limits, grid, counter):
        self.part, self.family, self.limits, self.grid, self.counter = part, family, limits, grid, counter
        self.area0 = drawing_area(part.vertices)
        self.memo = {}

    def drawing(self, s):
        """(vertices, area fraction) of size s, or None when it does not fit the limits' features."""
        new = apply_change(self.part, Change(self.family, s), self.grid, self.limits.min_feature)
        if new is None or s < self.limits.min_feature or too_small(self.part.vertices, new, self.limits.min_feature):
            return None
        return new, area_change(self.part.vertices, new) / self.area0

    def candidate(self, s, goals):
        if s not in self.memo:
            got = self.drawing(s)
            if got is None:
                self.memo[s] = None
            else:
                self.counter[0] += 1
                new, frac = got
                part = self.part.with_vertices(new, name=f"{self.part.name}_design")
                self.memo[s] = Candidate(Change(self.family, s), frac, judge(part, goals))
        return self.memo[s]

    def size_at_area(self, fraction):
        """The largest size whose area change is at most ``fraction`` (bisection: area grows with size)."""
        lo, hi = 0.0, bbox_diagonal(self.part.hull)
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            got = apply_change(self.part, Change(self.family, mid), None, self.limits.min_feature)
            fits = got is not None and area_change(self.part.vertices, got) / self.area0 <= fraction
            lo, hi = (mid, hi) if fits else (lo, mid)
        return lo


def _scan(fam, goals, s_from, s_to, steps, tol):
    """(smallest meeting Candidate or None, nearest failing Candidate or None) over sizes
    s_from..s_to; a size that does not fit the limits counts as failing, so the bisection also
    finds the smallest that fits."""
    near, lo = None, s_from  # s_from fails: the drawing itself, or the last size within the limit
    sizes = np.linspace(s_from, s_to, steps + 1)[1:] if s_to > s_from else np.array([])
    F = fam.limits.min_feature
    if s_from < F <= s_to:  # the smallest size allowed, exactly (a bisection would end just above it)
        sizes = np.concatenate([[F], sizes[sizes > F]])
    for s in sizes:
        c = fam.candidate(float(s), goals)
        if c is None:
            lo = float(s)
            continue
        if c.met:
            hi = c
            if s > F:  # nothing smaller than F is allowed
                a, b = lo, float(s)
                while b - a > tol:
                    mid = 0.5 * (a + b)
                    m = fam.candidate(mid, goals)
                    if m is not None and m.met:
                        b, hi = mid, m
                    else:
                        a = mid
            return hi, near
        if near is None or c.judgement.nearness < near.judgement.nearness:
            near = c
        lo = float(s)
    return None, near


def _next_met(fam, goals, size, s_max, steps, limits):
    """The family's next size on the scan's grid above ``size`` that the planner's test passes
    (within the area limit), or None."""
    for s in np.linspace(0.0, s_max, steps + 1)[1:]:
        if s > size:
            c = fam.candidate(float(s), goals)
            if c is not None and c.met and c.area_change <= limits.max_area_change:
                return c
    return None


def design(part, goals, limits, *, steps=SCAN_STEPS):
    """The DesignResult of ``part`` (models.part.Part): the smallest change meeting ``goals``
    (design.goals.Goals) within ``limits`` (Limits), its alternatives, or a refusal."""
    t0 = time.perf_counter()
    bad = [e for e in limits.keep if not 0 <= e < part.n]
    if bad:
        raise SqueezeRollError(f"--keep names hull edges 0 to {part.n - 1} (as 'info' numbers them); given {bad[0]}.")
    base = Candidate(None, 0.0, judge(part, goals, certified=True))
    counter = [1]
    if base.met:
        return DesignResult(base, base, [], None, goals, limits, counter[0], time.perf_counter() - t0)
    grid = drawing_grid(part.vertices)
    tol = max(grid or 0.0, BISECT_REL * bbox_diagonal(part.hull))
    fams = [_Family(part, f, limits, grid, counter) for f in families(part, limits.keep)]
    if not fams:
        goal, words = base.judgement.first_failure
        return DesignResult(base, None, [], f"{goal_label(goal, goals, part.units)} fails ({words}) and no change is "
                                            f"allowed: every hull edge is kept", goals, limits, counter[0],
                            time.perf_counter() - t0)
    found, last, s_max = {}, {}, {}
    for fam in fams:
        s_max[fam] = fam.size_at_area(limits.max_area_change)
        found[fam], last[fam] = _scan(fam, goals, 0.0, s_max[fam], steps, tol)
    ranked = [(c, fam) for fam, c in found.items() if c is not None and c.area_change <= limits.max_area_change]
    within, best, certified = [], None, 0  # (rounding to the grid may carry a change just past the limit)
    while ranked and (best is None or certified < CERTIFIED_ALTERNATIVES):
        ranked.sort(key=lambda cf: cf[0].area_change)
        c, fam = ranked.pop(0)
        c.judgement = judge(c.judgement.part, goals, certified=True)
        certified += 1
        if c.met:
            best = best or c
        elif c.judgement.cert is not None:  # the certificate, not the planner, failed: larger sizes may pass
            nxt = _next_met(fam, goals, c.change.size, s_max[fam], steps, limits)
            if nxt is not None and certified < CERTIFIED_ALTERNATIVES + CERTIFY_RETRIES:
                ranked.append((nxt, fam))
        within.append(c)
    within += [c for c, _ in ranked]
    alternatives = list(within)
    refusal = None
    if best is None:
        refusal = _nearest_miss(part, base.judgement, goals, limits, fams, last, steps, tol)
    alternatives.sort(key=lambda c: (not c.met, c.area_change))
    return DesignResult(base, best, alternatives, refusal, goals, limits, counter[0], time.perf_counter() - t0)


def goal_label(goal, goals, units):
    """A failing goal's name for a person."""
    from squeezeroll.planner.class_plan import describe_class

    return {"mu": f"mu {goals.mu:g}" if goals.mu is not None else "friction",
            "length": f"at most {goals.max_length} operations",
            "orient": "one pose and its pi twin (--orient full)" if goals.orient == "full" else "orienting the part",
            "tolerance": f"the class ({describe_class(goals.tolerance, units)})" if goals.tolerance else "the class",
            "marginal": "no marginal state", "wells": f"wells at least {goals.min_well_depth:g} {units} deep",
            "mechanics": "exact mechanics", "certificate": "the certificate"}[goal]


def _nearest_miss(part, base, goals, limits, fams, last, steps, tol):
    """The refusal: the goal the drawing fails (``base``: its Judgement) and the smallest change
    beyond the limit that meets every goal (certified), or the nearest miss within the limit."""
    u, pct = part.units, 100 * limits.max_area_change
    beyond = []
    for fam in fams:
        lo = fam.size_at_area(limits.max_area_change)
        hi = fam.size_at_area(NEAREST_MISS_FACTOR * limits.max_area_change)
        c, _ = _scan(fam, goals, lo, hi, steps, tol)
        if c is not None:
            beyond.append(c)
    beyond.sort(key=lambda c: c.area_change)
    near = next((c for c in beyond if judge(c.judgement.part, goals, certified=True).met), None)
    goal, words = base.first_failure
    tried = [c for c in last.values() if c is not None]
    only = [c for c in tried if [g for g, _ in c.judgement.failed] == [goal]]  # near on the goal named
    nearest = min(only or tried, key=lambda c: c.judgement.nearness) if tried else None
    if nearest is not None:
        words = dict(nearest.judgement.failed).get(goal, nearest.judgement.first_failure[1])
    label = goal_label(goal, goals, u)
    if near is not None:
        return (f"{label} needs an area change of {100 * near.area_change:.3g} % ({_words(near, part)}); the limit "
                f"is {pct:g} %")
    return (f"{label} is not met by any change up to {NEAREST_MISS_FACTOR * pct:g} % of the area (the limit is "
            f"{pct:g} %); the nearest within the limit, " + (f"{_words(nearest, part)}: " if nearest else "")
            + words)


def _words(c, part):
    return f"{c.change.family.kind} of {c.change.family.where(part.n)}, size {c.change.size:.4g} {part.units}"
