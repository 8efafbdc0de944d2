"""The minimum friction coefficient of a part (CONVENTIONS.md, "Friction").

``mu_min`` is the least, over plans of any length that reach the goal, of the friction the
plan needs; ``mu_min_shortest`` the same among the shortest plans.  Both place each roll at
the end of its cell nearer x = 0 less the required jaw-error margin (the need grows with
|x|, so that is where it is least) and use the closed form (two contact forces only);
certify the plan that attains it to include gravity, adhesion and preload.
"""
from dataclasses import dataclass

from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.planner.bottleneck import least_bottleneck
from squeezeroll.planner.plan import plan_from_search
from squeezeroll.planner.problem import Problem
from squeezeroll.planner.search import search
from squeezeroll.verify.friction_objective import FRICTION_OBJECTIVE, set_need

#: Friction coefficients above this are implausible for gripper jaws (reported, not planned).
MU_PLAUSIBLE = 2.0
#: Default required jaw-error margin, as a fraction of X_rev.
DEFAULT_MARGIN_FRACTION = 1e-3


@dataclass
class PartFriction:
    mu_min: float
    mu_min_shortest: float
    exact: bool
    plan: object            # the Plan attaining mu_min
    shortest_plan: object   # the shortest Plan with the least friction
    margin: float


def part_friction(part, mech, *, start="any", stroke=None, margin=None):
    """PartFriction of ``part``; margin in part units (default DEFAULT_MARGIN_FRACTION x X_rev)."""
    margin = DEFAULT_MARGIN_FRACTION * mech.X_rev if margin is None else float(margin)
    problem = Problem(mech=mech, start=start, roll_set="exact", stroke=stroke, name=part.source or part.name,
                      placement="inner", min_margin=margin)
    shortest = search(problem, FRICTION_OBJECTIVE)
    if not shortest.reaches_one_class:
        raise SqueezeRollError(f"{problem.name}: no plan orients the part with a jaw-error margin of {margin:g} "
                               f"{part.units} within the stroke {problem.stroke:g} {part.units}; try a smaller --margin.")
    shortest_plan = plan_from_search(part, shortest)
    best = least_bottleneck(problem, lambda pos, x: set_need(problem, pos, x))
    mu_shortest = shortest.objective_values[0]
    if best is None or best.value >= mu_shortest:
        plan, mu, exact = shortest_plan, mu_shortest, best is not None and best.exact
    else:
        plan = plan_from_search(part, best.search_result())
        mu, exact = best.value, best.exact
    return PartFriction(mu_min=float(mu), mu_min_shortest=float(mu_shortest), exact=exact, plan=plan,
                        shortest_plan=shortest_plan, margin=margin)

