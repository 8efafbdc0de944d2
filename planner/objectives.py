"""Plan objectives: lexicographic criteria over the operations of a plan.

Every criterion scores one operation (a step from one set of states to the next) and
aggregates over the plan in one of three ways:

- ``min_sum``: minimise the sum (fewest rolls, least travel);
- ``max_min``: maximise the smallest (largest jaw-error margin);
- ``min_max``: minimise the largest (least required friction).

The planner first finds the shortest plans, then applies the criteria in order, each
among the plans optimal for the ones before it.  New criteria register in CRITERIA.
"""
from dataclasses import dataclass
from typing import Callable

import numpy as np


@dataclass(frozen=True)
class Criterion:
    """One objective.  cost(steps) -> (E,) array over the candidate steps (planner.search.Steps)."""
    name: str
    kind: str
    cost: Callable
    description: str = ""

    def __post_init__(self):
        if self.kind not in ("min_sum", "max_min", "min_max"):
            raise ValueError(f"criterion kind must be min_sum, max_min or min_max; given {self.kind!r}")


CRITERIA = {
    "rolls": Criterion("rolls", "min_sum", lambda s: s.is_roll.astype(float), "fewest rolls"),
    "margin": Criterion("margin", "max_min", lambda s: s.margin, "largest jaw-error margin"),
    "travel": Criterion("travel", "min_sum", lambda s: np.abs(s.x), "least total translation"),
}

#: Tie-breaks among shortest plans, in order (CONVENTIONS.md, issue 2).
DEFAULT_OBJECTIVE = ("rolls", "margin", "travel")


def register(criterion):
    """Make a criterion available by name (used by verification for friction)."""
    CRITERIA[criterion.name] = criterion


def resolve(names):
    """Criterion objects for a sequence of names; a ValueError names an unknown one."""
    out = []
    for name in names:
        if name not in CRITERIA:
            raise ValueError(f"unknown objective {name!r}; known: {', '.join(sorted(CRITERIA))}")
        out.append(CRITERIA[name])
    return out
