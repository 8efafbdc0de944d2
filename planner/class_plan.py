"""Plans for a stated process: the shortest plan proven for a whole tolerance class, and the
``tolerance`` objective (the plan of at most the shortest length + EXTRA_OPERATIONS with the
largest proven vertex error).

The search runs on pose bands (planner/class_search.py); every plan it returns is proven by band
replay (planner/band_replay.py) on the plan itself and replayed with the drawing's kinematics
(planner/replay.py) for its sets, as certify does.  Lengths count every operation (docs/conventions.md).
"""
import math
from dataclasses import dataclass

import numpy as np

from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.pose_bands import PoseBands, ToleranceClass
from squeezeroll.models.rollsets import threshold_gaps
from squeezeroll.models.symmetry import class_states, is_one_class
from squeezeroll.planner.band_replay import band_replay
from squeezeroll.planner.class_search import ZoneMaps, class_search
from squeezeroll.planner.operations import Roll
from squeezeroll.planner.plan import Plan
from squeezeroll.planner.problem import Problem
from squeezeroll.planner.replay import replay, start_orientations
from squeezeroll.planner.search import shortest_length

#: Operations beyond the shortest (drawn) plan's length the class search tries (the margin search
#: has its own, search.MARGIN_MAX_EXTRA_LENGTH).
CLASS_MAX_EXTRA_LENGTH = 6
#: Operations beyond the shortest length the ``tolerance`` objective searches.
EXTRA_OPERATIONS = 2
#: The objective's bisection stops when its bracket of the largest proven vertex error is this
#: narrow (relative; on a log scale).
PRECISION = 1e-3
#: The smallest vertex error the objective tries, relative to its upper end.
RELATIVE_FLOOR = 1e-6


@dataclass(frozen=True)
class ClassPlanResult:
    """plan: the Plan (None when no plan is proven); search: the ClassSearch; shortest: the drawn
    part's shortest plan length (None if no plan orients it); refusal: one line, when plan is None."""
    plan: Plan
    search: object
    shortest: int
    refusal: str = None


def _problem(part, mech, start, roll_set, stroke, min_well_depth):
    return Problem(mech=mech if mech is not None else Mechanics(part.hull), start=start, roll_set=roll_set,
                   stroke=stroke, name=part.source or part.name, min_well_depth=min_well_depth)


def _prover(problem, bands):
    """verify(operations) -> bool: the drawn part is oriented and band replay proves the class."""
    mech, g = problem.mech, problem.mechanical_symmetry_order
    theta0 = start_orientations(mech, problem.start)

    def verify(ops):
        rep = replay(mech, ops, theta0, problem.min_well_depth)
        if not is_one_class(rep.final_states, mech.num_states, g):
            return False
        final = tuple(class_states(mech.num_states, g, rep.final_states[0]))
        return band_replay(bands, ops, problem.start, final, rep.sets, problem.min_well_depth).proven
    return verify


def _search(problem, tol, max_length):
    bands = PoseBands(problem.mech, tol)
    if not bands.zones:
        return None, f"the class is outside the model: {bands.invalid_reason}"
    maps = ZoneMaps(bands, problem.num_classes, problem.min_well_depth)
    return class_search(maps, problem.start, problem.window, problem.probes, max_length, _prover(problem, bands)), None


def _refusal(tol, search, why, units, hull=None):
    cls = describe_class(tol, units)
    found = symmetric_member(hull, tol) if hull is not None else None
    if found is not None:
        k, move = found
        return (f"no plan exists for the class ({cls}): it holds an exactly {k}-fold symmetric part (every vertex "
                f"moved by at most {move:.3g} {units}), which ends from some starts {360 / k:g} deg away from "
                f"others, out of any one pose; draw the part exactly symmetric to orient it up to that symmetry")
    return _refused(cls, search, why)


def symmetric_member(hull, tol):
    """(k, move): the class holds a part exactly k-fold symmetric (k > 2, more than the drawing),
    its vertices moved by ``move`` <= D (part units); or None.  Averaging the k turned copies of
    the hull moves each vertex by at most (k - 1) / 2 x the one-turn defect
    (models/symmetry.rotation_defect): each turn moves a vertex by one defect more."""
    from squeezeroll.models.symmetry import hull_symmetry_order, rotation_defect

    n, k0 = len(hull), hull_symmetry_order(hull)
    for k in range(n, 2, -1):
        if k % k0 == 0 and k != k0:
            move = 0.5 * (k - 1) * rotation_defect(hull, k)
            if move <= tol.vertex_error:
                return k, move
    return None


def _refused(cls, search, why):
    if why:
        return f"no plan is proven for the class ({cls}): {why}"
    if search.searched_up_to is None and search.reason:
        return f"no plan of any length is proven for the class ({cls}): {search.reason}"
    if search.searched_up_to is None:
        return f"no plan is proven for the class ({cls}) within the search's bounds"
    return (f"no plan of at most {search.searched_up_to} operations is proven for the class ({cls})"
            + ("" if search.length_exact else " (longer plans were searched in part)"))


def describe_class(tol, units):
    """A ToleranceClass in words."""
    words = [f"vertices within {tol.vertex_error:g} {units}" if tol.vertex_error else "",
             f"etch bias within {tol.etch_bias:g} {units}" if tol.etch_bias else "",
             f"jaw tilt within {tol.jaw_tilt_rad:g} rad" if tol.jaw_tilt_rad else "",
             f"rolls off by up to {tol.jaw_error:g} {units}" if tol.jaw_error else ""]
    return ", ".join(w for w in words if w) or "the drawing alone"


def _plan(part, problem, ops, tol, objective, values, exact, by_length=()):
    """The Plan of class-proven ``ops``: sets and cells from the drawing's replay."""
    mech = problem.mech
    rep = replay(mech, ops, start_orientations(mech, problem.start), problem.min_well_depth)
    out, before = [], start_orientations(mech, problem.start)
    for k, op in enumerate(ops):
        if op.kind == "roll":
            X = mech.F(before) if k == 0 else mech.state_F[np.asarray(rep.sets[k - 1], dtype=int)]
            below, above = threshold_gaps(mech, X, op.x)
            op = Roll(x=op.x, cell=(op.x - float(below[0]), op.x + float(above[0])))
        out.append(op)
    return Plan(part=part, start=problem.start, roll_set=problem.roll_set, stroke=problem.stroke, operations=tuple(out),
                sets=rep.sets, jaw_error_margin=rep.jaw_error_margin, symmetry_order=problem.symmetry_order,
                mechanical_symmetry_order=problem.mechanical_symmetry_order, objective=objective,
                objective_values=list(values), tie_break_exact=exact,
                initial_states=rep.initial_states if not ops else None, min_well_depth=problem.min_well_depth,
                tolerance_class=tol, tolerance_by_length=tuple(by_length))


def plan_for_class(part, tol, *, start="any", roll_set="exact", stroke=None, min_well_depth=0.0, mech=None):
    """The shortest plan proven for every member of the ToleranceClass ``tol`` (ClassPlanResult):
    among plans of at most the drawn part's shortest length + CLASS_MAX_EXTRA_LENGTH, the largest slack
    (the distance from each roll to the nearest translation where the class's outcome changes),
    then the least travel."""
    problem = _problem(part, mech, start, roll_set, stroke, min_well_depth)
    shortest = shortest_length(problem)
    if shortest is None:
        return ClassPlanResult(None, None, None, refusal=f"no plan orients the drawn part within the stroke, so none "
                                                         f"is proven for the class ({describe_class(tol, part.units)})")
    search, why = _search(problem, tol, shortest + CLASS_MAX_EXTRA_LENGTH)
    if search is None or search.plan is None:
        return ClassPlanResult(None, search, shortest, refusal=_refusal(tol, search, why, part.units, part.hull))
    p = search.plan
    plan = _plan(part, problem, p.operations, tol, ("slack", "travel"), (p.slack, p.travel), search.length_exact)
    return ClassPlanResult(plan, search, shortest)


def most_tolerant_plan(part, base=ToleranceClass(), *, start="any", roll_set="exact", stroke=None, min_well_depth=0.0,
                       mech=None, extra=EXTRA_OPERATIONS):
    """The ``tolerance`` objective: for each length from the shortest to the shortest + ``extra``,
    the largest vertex error D (part units, by log-scale bisection) for which a plan of at most that
    length is proven for the class ``base`` with vertex_error D; returns the ClassPlanResult of the
    shortest length that reaches the largest D (its Plan records every length's D in
    ``tolerance_by_length``: what each extra operation buys)."""
    problem = _problem(part, mech, start, roll_set, stroke, min_well_depth)
    shortest = shortest_length(problem)
    if shortest is None:
        return ClassPlanResult(None, None, None, refusal="no plan orients the drawn part within the stroke")
    edges = np.diff(np.vstack([problem.mech.hull, problem.mech.hull[:1]]), axis=0)
    hi_D = 0.5 * float(np.hypot(edges[:, 0], edges[:, 1]).min())
    found = {}

    def at(D):
        if D not in found:
            found[D] = _search(problem, base.with_(vertex_error=D), shortest + extra)[0]
        return found[D]

    def length_at(D):
        s = at(D)
        return math.inf if s is None or s.plan is None else len(s.plan.operations)
    by_length, best, floor = [], None, RELATIVE_FLOOR * hi_D
    for L in range(shortest, shortest + extra + 1):
        lo, hi = floor, hi_D  # D grows with L: the last length's D is proven here too
        if length_at(hi) <= L:
            lo = hi
        elif length_at(lo) > L:
            lo = 0.0 if length_at(0.0) <= L else None
        else:
            while hi > lo * (1 + PRECISION):
                mid = math.sqrt(lo * hi)
                lo, hi = (mid, hi) if length_at(mid) <= L else (lo, mid)
            floor = lo
        by_length.append({"length": L, "vertex_tolerance": lo})
        if lo is not None and (best is None or lo > best[1] * (1 + 1e-9)):
            best = (L, lo)
    if best is None:
        return ClassPlanResult(None, at(0.0), shortest, refusal=_refusal(base, at(0.0), None, part.units))
    s = at(best[1])
    p = s.plan
    chosen = _plan(part, problem, p.operations, base.with_(vertex_error=best[1]), ("tolerance", "slack", "travel"),
                   (best[1], p.slack, p.travel), s.length_exact, by_length)
    return ClassPlanResult(chosen, s, shortest)


def check_class_options(tol, linear, objective):
    """Plans for a class are shortest plans under the class; the linear plan and the friction
    objective do not take one."""
    if linear:
        raise SqueezeRollError("the linear plan is the paper's, for the drawing; plan for a tolerance class without "
                               "--linear.")
    if objective == "friction":
        raise SqueezeRollError("the least-friction objective plans for the drawing; plan for a tolerance class with "
                               "the default objective, then certify the friction.")
