"""The friction objective for the planner: each roll costs the closed-form friction its set
of orientations needs (docs/conventions.md).  ``FRICTION`` (min-max) is passed to the planner as an
object in the objective (FRICTION_OBJECTIVE); the planner itself never imports verification."""
import numpy as np

from squeezeroll.planner.objectives import Criterion
from squeezeroll.verify.closed_form import FrictionTable


def friction_table(problem):
    """The FrictionTable of a planning problem, built once (kept in its declared ``caches``)."""
    if "friction_table" not in problem.caches:
        problem.caches["friction_table"] = FrictionTable(problem.mech)
    return problem.caches["friction_table"]


def set_need(problem, F_values, x):
    """(C,) friction each roll by x (part units) needs from the set at ``F_values`` (F units)."""
    return friction_table(problem).need(F_values, x).max(axis=1)


def step_friction(steps):
    """Criterion cost: the friction each candidate step needs (0 for a squeeze)."""
    out = np.zeros(len(steps.src))
    rolls = steps.is_roll
    for src in np.unique(steps.src[rolls]):
        sel = rolls & (steps.src == src)
        out[sel] = set_need(steps.problem, steps.F_values(int(src)), steps.x[sel])
    return out


FRICTION = Criterion("friction", "min_max", step_friction, "least required friction (closed form)")
#: Tie-breaks of a friction-aware plan: friction first, then the defaults.
FRICTION_OBJECTIVE = (FRICTION, "rolls", "margin", "travel")
