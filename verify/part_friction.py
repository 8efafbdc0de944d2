"""The minimum friction coefficient of a part (docs/conventions.md, "Friction").

``mu_min`` is the least, over plans of any length that reach the goal, of the friction the
plan needs; ``mu_min_shortest`` the same among the shortest plans.  At a required jaw-error
margin m every roll sits at the end of its cell nearer x = 0 plus m (the need grows with |x|,
so that is where it is least) and a cell narrower than 2 m is unusable.  Both minima come
from an exact least-bottleneck search over the sets of states (planner/bottleneck.py) with the
closed-form need (two contact forces only); certify the plan that attains one to include
gravity, adhesion and preload.  The result is exact or refused: a margin below the mechanics'
resolution, or a search that hit its limit, raises SqueezeRollError.
"""
from dataclasses import dataclass

import numpy as np

from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.planner.bottleneck import least_bottleneck
from squeezeroll.planner.plan import plan_from_search
from squeezeroll.planner.problem import Problem
from squeezeroll.planner.search import search, shortest_length
from squeezeroll.verify.friction_objective import FRICTION_OBJECTIVE, set_need

#: Friction coefficients above this are implausible for gripper jaws (reported, not planned).
MU_PLAUSIBLE = 2.0
#: Default required jaw-error margin, as a fraction of X_rev.
DEFAULT_MARGIN_FRACTION = 1e-3
#: Lengths beyond the arc table's lower bound tried with its pruning before an unbounded search.
EXTRA_LENGTHS = 3
#: Relative slack when the tie-broken shortest plan is compared with the exact minimum.
REL_SAME_MU = 1e-12


@dataclass
class PartFriction:
    """mu_min, mu_min_shortest: exact minima at the required margin (part units); plan attains
    mu_min, shortest_plan mu_min_shortest (length ``shortest_length``)."""
    mu_min: float
    mu_min_shortest: float
    plan: object
    shortest_plan: object
    shortest_length: int
    margin: float


def friction_plan_options(mech, margin=None):
    """``make_plan`` keywords of a least-friction plan (``plan --objective friction``): friction
    first in the tie-breaks (FRICTION_OBJECTIVE), each roll at the inner end of its cell keeping
    the jaw-error margin ``margin`` (part units; None: DEFAULT_MARGIN_FRACTION x X_rev)."""
    return {"objective": FRICTION_OBJECTIVE, "placement": "inner",
            "min_margin": margin or DEFAULT_MARGIN_FRACTION * mech.X_rev}


def friction_problem(part, mech, *, start="any", stroke=None, margin):
    """The planning problem of a part's minimum friction at a required margin (part units)."""
    return Problem(mech=mech, start=start, roll_set="exact", stroke=stroke, name=part.source or part.name,
                   placement="inner", min_margin=margin)


def _exact(problem, result, what, margin, units):
    if result is not None and not result.exact:
        raise SqueezeRollError(
            f"{problem.name}: the search for {what} at a jaw-error margin of {margin:g} {units} stopped after "
            f"its limit of sets; the minimum is at least {result.value:.6g}, but not proven.")
    return result


def shortest_plan(problem, units="part units"):
    """A shortest plan (planner.bottleneck.BottleneckPlan) of a friction problem, or None when no
    plan orients the part at its margin: breadth first within lengths from the arc table's lower
    bound up (planner/search.py), then without a bound."""
    zero = lambda pos, x: np.zeros(len(x))  # noqa: E731
    lower = shortest_length(problem)
    if lower is None:  # not even the lower bound reaches one class
        return None
    for length in range(lower, lower + EXTRA_LENGTHS + 1):
        found = least_bottleneck(problem, zero, max_length=length)
        if found is not None:
            return _exact(problem, found, "the shortest plan", problem.min_margin, units)
    return _exact(problem, least_bottleneck(problem, zero), "the shortest plan", problem.min_margin, units)


def any_length_need(problem, units="part units", below=None):
    """The least-friction plan of any length (BottleneckPlan; None: no plan, or none needing less
    than ``below``).  Exact or refused."""
    return _exact(problem, least_bottleneck(problem, _need(problem), below=below), "the minimum friction",
                  problem.min_margin, units)


def shortest_need(problem, length, units="part units", below=None):
    """The least-friction plan of at most ``length`` operations (BottleneckPlan; None as above).
    Exact or refused."""
    return _exact(problem, least_bottleneck(problem, _need(problem), max_length=length, below=below),
                  "the minimum friction among the shortest plans", problem.min_margin, units)


def _need(problem):
    return lambda F_values, x: set_need(problem, F_values, x)


def part_friction(part, mech, *, start="any", stroke=None, margin=None):
    """PartFriction of ``part``; margin in part units (default DEFAULT_MARGIN_FRACTION x X_rev)."""
    margin = DEFAULT_MARGIN_FRACTION * mech.X_rev if margin is None else float(margin)
    problem = friction_problem(part, mech, start=start, stroke=stroke, margin=margin)
    shortest = shortest_plan(problem, part.units)
    if shortest is None:
        raise SqueezeRollError(f"{problem.name}: no plan orients the part with a jaw-error margin of {margin:g} "
                               f"{part.units} within the stroke {problem.stroke:g} {part.units}; try a smaller margin.")
    length = len(shortest.ops)
    best, best_shortest = any_length_need(problem, part.units), shortest_need(problem, length, part.units)
    # The planner's tie-breaks (fewest rolls, margin, travel) among the least-friction shortest
    # plans, when its beam search found one; else the bottleneck's own plan.
    tie_broken = search(problem, FRICTION_OBJECTIVE)
    if tie_broken.reaches_one_class and len(tie_broken.ops) == length and \
            tie_broken.objective_values[0] <= best_shortest.value * (1 + REL_SAME_MU):
        short_plan = plan_from_search(part, tie_broken)
    else:
        short_plan = plan_from_search(part, best_shortest.search_result())
    if best.value < best_shortest.value:
        plan = plan_from_search(part, best.search_result())
    else:
        plan = short_plan
    return PartFriction(mu_min=float(best.value), mu_min_shortest=float(best_shortest.value),
                        plan=plan, shortest_plan=short_plan, shortest_length=length, margin=margin)

