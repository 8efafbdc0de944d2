"""Random parts with their default plans, shared by the tolerance tests: part ``index`` is
``random_polygon(3 + index % 10, seed=7, index=index)`` in um, planned from ``start``."""
import functools
from typing import NamedTuple

from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.part import make_part
from squeezeroll.models.random_part import random_polygon
from squeezeroll.planner.plan import make_plan
from squeezeroll.planner.replay import replay, start_orientations

SEED = 7
STARTS = ("any", "edges")


class Case(NamedTuple):
    index: int
    start: str
    part: object
    mech: Mechanics
    plan: object
    rep: object


def quick_start(index):
    """The start the default run gives part ``index``: both starts, for parts with odd and even n."""
    return STARTS[(index + index // 10) % 2]


@functools.lru_cache(maxsize=None)
def case(index, start):
    """Random part ``index``, its default plan and its replay."""
    part = make_part(random_polygon(3 + index % 10, seed=SEED, index=index), units="um")
    mech = Mechanics(part.hull)
    plan = make_plan(part, start=start, mech=mech)
    rep = replay(mech, plan.operations, start_orientations(mech, plan.start))
    return Case(index, start, part, mech, plan, rep)
