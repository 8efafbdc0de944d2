"""Plan objectives: lexicographic criteria over the operations of a plan.

Every criterion scores one operation (a step from one set of states to the next) and
aggregates over the plan in one of three ways:

- ``min_sum``: minimise the sum (fewest rolls, least travel);
- ``max_min``: maximise the smallest (largest jaw-error margin);
- ``min_max``: minimise the largest (least required friction).

Plans for a fabrication tolerance are not a criterion here: they are searched over sets of
pose-band zones (planner/class_plan.py).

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

CRITERIA = {
    "rolls": Criterion("rolls", "min_sum", lambda s: s.is_roll.astype(float), "fewest rolls"),
    "margin": Criterion("margin", "max_min", lambda s: s.margin, "largest jaw-error margin"),
    "travel": Criterion("travel", "min_sum", lambda s: np.abs(s.x), "least total translation"),
}

#: Tie-breaks among shortest plans, in order (docs/conventions.md).
DEFAULT_OBJECTIVE = ("rolls", "margin", "travel")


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
