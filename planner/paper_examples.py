"""The parts and plans the paper's figures show, found by our own search (reports/figures.py
draws them).

- Fig. 1: the first random quadrilateral of a seed with six states whose shortest plan from an
  unknown orientation has three operations (the grasp squeeze and two rolls).
- Fig. 2: the two rolls drawn for the bundled rectangle.
- Fig. 5: the transition graph of the bundled trapezoid and the roll drawn from its state 0.
- Fig. 6: the first random pentagon of a seed whose ten edge orientations are all states and
  whose shortest plan (start edges) has four operations.

Random parts are ``random_hull(n, seed, index)`` (planner/sweep.py, as the Fig. 7 sweep draws
them) scaled by RANDOM_PART_SCALE to RANDOM_PART_UNITS.
"""
import math
from dataclasses import dataclass

import numpy as np

from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.part import make_part
from squeezeroll.models.formats.part_files import bundled_part
from squeezeroll.models.roll_pose import roll_pose
from squeezeroll.models.transitions import transition_graph
from squeezeroll.planner.plan import make_plan
from squeezeroll.planner.problem import Problem
from squeezeroll.planner.search import shortest_length
from squeezeroll.planner.sweep import random_hull

#: Part units per generator unit for the random parts drawn (the bundled pentagon's scale).
RANDOM_PART_SCALE = 10.0
RANDOM_PART_UNITS = "um"
#: How far the Fig. 1 and Fig. 6 searches look (part indices).
SEARCH_LIMIT = 20000


def find_fig1_part(seed, *, n=4, states=6, length=3, limit=SEARCH_LIMIT):
    """First random n-gon of ``seed`` with ``states`` states whose shortest plan from an
    unknown orientation (start any) has ``length`` operations: the grasp squeeze and
    ``length - 1`` rolls, as in the paper's Fig. 1 (six orientations, two operations).
    Returns (index, hull in part units)."""
    for index in range(limit):
        hull = random_hull(n, seed, index)
        mech = Mechanics(hull)
        if mech.num_states == states and shortest_length(Problem(mech, start="any")) == length:
            return index, hull * RANDOM_PART_SCALE
    raise SqueezeRollError(f"no {n}-gon with {states} states and plan length {length} in {limit} parts of seed {seed}")


def find_fig6_part(seed, *, n=5, length=4, limit=SEARCH_LIMIT):
    """First random n-gon of ``seed`` whose every edge orientation is a state (2n states, the
    paper's "many stable grasps") and whose shortest plan (start edges, exact rolls) has
    ``length`` operations.  Returns (index, hull in part units, parts searched)."""
    for index in range(limit):
        hull = random_hull(n, seed, index)
        mech = Mechanics(hull)
        if mech.num_states == 2 * n and shortest_length(Problem(mech, start="edges")) == length:
            return index, hull * RANDOM_PART_SCALE, index + 1
    raise SqueezeRollError(f"no {n}-gon with {2 * n} states and plan length {length} in {limit} parts of seed {seed}")


@dataclass(frozen=True)
class Fig1Example:
    """The Fig. 1 part (random 4-gon ``index`` of ``seed``), its shortest plan from start any and
    the shortest plan length from start edges."""
    index: int
    seed: int
    part: object
    mech: Mechanics
    plan: object
    edges_length: int


def fig1_example(seed):
    index, hull = find_fig1_part(seed)
    part = make_part(hull, units=RANDOM_PART_UNITS, name=f"random 4-gon {index} of seed {seed}")
    mech = Mechanics(part.hull)
    return Fig1Example(index=index, seed=seed, part=part, mech=mech, plan=make_plan(part, start="any", mech=mech),
                       edges_length=shortest_length(Problem(mech, start="edges")))


@dataclass(frozen=True)
class Fig6Example:
    """The Fig. 6 part (random 5-gon ``index`` of ``seed``, ``searched`` parts looked at), its
    shortest plans from start edges and start any, the shortest length from start edges with the
    paper's roll set, and whether it is the bundled models/parts/pentagon_fig6.json (to 1e-3)."""
    index: int
    seed: int
    searched: int
    part: object
    mech: Mechanics
    plan: object
    plan_any: object
    paper_edges_length: int
    matches_bundled: bool


def fig6_example(seed):
    index, hull, searched = find_fig6_part(seed)
    part = make_part(hull, units=RANDOM_PART_UNITS, name=f"random 5-gon {index} of seed {seed}")
    mech = Mechanics(part.hull)
    bundled = bundled_part("pentagon_fig6")
    return Fig6Example(index=index, seed=seed, searched=searched, part=part, mech=mech,
                       plan=make_plan(part, start="edges", mech=mech), plan_any=make_plan(part, start="any", mech=mech),
                       paper_edges_length=shortest_length(Problem(mech, start="edges", roll_set="paper")),
                       matches_bundled=bool(bundled.n == part.n and np.allclose(bundled.hull, part.hull, atol=1e-3)))


@dataclass(frozen=True)
class Fig2Example:
    """The Fig. 2 part and the two rolls drawn (part units): x between the first and second, and
    between the second and third thresholds of state 0, so each lands in a different state."""
    part: object
    mech: Mechanics
    rolls: tuple


def fig2_example(part=None):
    """Fig. 2 of ``part`` (default: the bundled rectangle)."""
    part = part or bundled_part("rectangle")
    mech = Mechanics(part.hull)
    t0 = mech.thresholds(mech.state_theta[0], 0.0, mech.X_rev)
    return Fig2Example(part=part, mech=mech, rolls=(0.5 * (t0[0] + t0[1]), 0.5 * (t0[1] + t0[2])))


@dataclass(frozen=True)
class Fig5Example:
    """The Fig. 5 part, its transition graph (models.transitions.TransitionGraph) and the roll
    drawn in (b): (x, lo, hi, image) from state ``from_state`` to ``to_state``, with the part's
    pose after the roll (``theta1`` rad, placement ``t`` and the upper jaw's mark, part units:
    models/roll_pose.py)."""
    part: object
    mech: Mechanics
    graph: object
    roll: tuple
    from_state: int
    to_state: int
    theta1: float
    t: np.ndarray
    mark: np.ndarray


def fig5_example(part=None):
    """Fig. 5 of ``part`` (default: the bundled trapezoid, the paper's example)."""
    part = part or bundled_part("trapezoid")
    mech = Mechanics(part.hull)
    graph = transition_graph(mech)
    roll = fig5_roll(mech, graph.rolls)
    theta1, t, mark = roll_pose(mech, mech.state_theta[0], roll[0])
    return Fig5Example(part=part, mech=mech, graph=graph, roll=roll, from_state=0, to_state=int(roll[3][0]),
                       theta1=theta1, t=t, mark=mark)


def fig5_roll(mech, maps):
    """The roll drawn in Fig. 5(b), as (x, lo, hi, image) of the distinct roll functions ``maps``
    (models.transitions.TransitionGraph.rolls): the smallest |x| that takes state 0 to a state on
    the other jaw that is not its pi twin (like the paper's [0, 0] to [3, 1]); else the smallest
    |x| that moves state 0 at all."""
    twin = int(mech.squeeze(mech.state_theta[0] + math.pi))
    jaw = [j for _, j in mech.state_label]
    moving = sorted((m for m in maps if m[3][0] != 0), key=lambda m: abs(m[0]))
    best = [m for m in moving if jaw[int(m[3][0])] != jaw[0] and int(m[3][0]) != twin]
    return (best or moving)[0]
