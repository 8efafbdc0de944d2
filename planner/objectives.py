"""Plan objectives: lexicographic criteria over the operations of a plan.

Every criterion scores one operation (a step from one set of states to the next) and
aggregates over the plan in one of three ways:

- ``min_sum``: minimise the sum (fewest rolls, least travel);
- ``max_min``: maximise the smallest (largest jaw-error margin);
- ``min_max``: minimise the largest (least required friction).

``tolerance`` scores a roll by the largest vertex error (part units) proven not to move any
threshold of its set across x (models/sensitivity.py); the plan's guaranteed vertex tolerance
is the smallest over its rolls and the part's structure events, which all plans share.

The planner first finds the shortest plans, then applies the criteria in order, each
among the plans optimal for the ones before it.  An objective is a sequence of criterion names
(CRITERIA) or Criterion objects (a later stage's own, passed in explicitly).
"""
from dataclasses import dataclass
from typing import Callable

import numpy as np

from squeezeroll.models.errors import SqueezeRollError


@dataclass(frozen=True)
class Criterion:
    """One objective.  cost(steps) -> (E,) array over the candidate steps (planner.dag.Steps)."""
    name: str
    kind: str
    cost: Callable
    description: str = ""

    def __post_init__(self):
        if self.kind not in ("min_sum", "max_min", "min_max"):
            raise SqueezeRollError(f"criterion kind must be min_sum, max_min or min_max; given {self.kind!r}")


#: How each kind of criterion combines step costs, what it starts from, and its worst value.
AGGREGATE = {"min_sum": np.add, "max_min": np.minimum, "min_max": np.maximum}
IDENTITY = {"min_sum": 0.0, "max_min": np.inf, "min_max": -np.inf}
WORST = {"min_sum": np.inf, "max_min": -np.inf, "min_max": np.inf}
#: In-place "keep the better value" for each kind (ufunc.at).
BETTER_AT = {"min_sum": np.minimum.at, "max_min": np.maximum.at, "min_max": np.minimum.at}

def step_vertex_tolerance(steps):
    """Criterion cost: the guaranteed vertex tolerance of each candidate roll (inf for a squeeze)."""
    out = np.full(len(steps.src), np.inf)
    sens = steps.problem.vertex_sensitivity
    rolls = steps.is_roll
    for src in np.unique(steps.src[rolls]):
        sel = rolls & (steps.src == src)
        X = steps.F_values(int(src))
        out[sel] = sens.threshold_safe(X[None, :], steps.x[sel][:, None])[0].min(axis=1)
    return out


CRITERIA = {
    "rolls": Criterion("rolls", "min_sum", lambda s: s.is_roll.astype(float), "fewest rolls"),
    "margin": Criterion("margin", "max_min", lambda s: s.margin, "largest jaw-error margin"),
    "travel": Criterion("travel", "min_sum", lambda s: np.abs(s.x), "least total translation"),
    "tolerance": Criterion("tolerance", "max_min", step_vertex_tolerance, "largest guaranteed vertex tolerance"),
}

#: Tie-breaks among shortest plans, in order (CONVENTIONS.md, issue 2).
DEFAULT_OBJECTIVE = ("rolls", "margin", "travel")
#: Tie-breaks of a plan chosen to be robust to fabrication (issue 11).
TOLERANCE_OBJECTIVE = ("tolerance", "margin", "travel")


def resolve(objective):
    """Criterion objects for a sequence of criteria: a Criterion passes as it is (a later stage's,
    such as verify.friction_objective.FRICTION), a name is looked up in CRITERIA."""
    out = []
    for item in objective:
        if isinstance(item, Criterion):
            out.append(item)
        elif item in CRITERIA:
            out.append(CRITERIA[item])
        else:
            raise SqueezeRollError(f"objective: unknown criterion {item!r}; known by name: {', '.join(sorted(CRITERIA))} "
                                   f"(friction is verify.friction_objective.FRICTION, passed as an object)")
    return out


def names(objective):
    """The criterion names of an objective (what a plan file records)."""
    return tuple(c.name for c in resolve(objective))
