"""Least-bottleneck plans of any length: minimise the largest per-roll cost (friction).

A Dijkstra search over real sets of classes, with the largest step cost so far as the key
(then the length): the first set of one class taken off the queue ends the plan whose
worst roll is as cheap as any plan's, whatever its length.  The step cost comes from the
caller (verification supplies the friction need), so the planner stays free of it.
"""
import heapq
import itertools
from dataclasses import dataclass

import numpy as np

from squeezeroll.planner.dag import row_keys
from squeezeroll.planner.operations import Roll, Squeeze
from squeezeroll.planner.search import SearchResult

#: Sets the search may take off its queue before it stops and reports an upper bound.
MAX_SETS = 20000


@dataclass
class BottleneckPlan:
    """ops: [Squeeze | Roll] (planner/operations.py); sets: state ids
    after each op; value: the largest step cost; exact: False when MAX_SETS stopped the search
    first (then ops is empty and value a lower bound)."""
    problem: object
    ops: list
    sets: list
    value: float
    exact: bool

    def search_result(self, objective=("friction",)):
        """The plan as a planner.search.SearchResult (for planner.plan.plan_from_search)."""
        return SearchResult(problem=self.problem, ops=self.ops, sets=self.sets, reaches_one_class=True,
                            objective=tuple(objective), objective_values=[self.value])


def least_bottleneck(problem, step_cost, max_sets=MAX_SETS, max_length=None, below=None):
    """The plan minimising the largest ``step_cost(F_values, x) -> (C,)`` over its rolls, among
    plans of at most ``max_length`` operations (None: any length) whose every roll costs less
    than ``below`` (None: no bound; a bound only prunes, so the answer is the same or None).

    Returns a BottleneckPlan, or None when no plan reaches one class within the stroke (and
    the length).  When ``max_sets`` sets were taken off the queue first, the BottleneckPlan has
    no operations, ``exact`` False and ``value`` a lower bound of the optimum.
    """
    mq = problem.num_classes
    counter = itertools.count()
    full = np.ones(mq, dtype=bool)
    best, parent, rows, heap = {}, {}, {}, []

    def push(row, value, length, prev, op):
        if max_length is not None and length > max_length or below is not None and value >= below:
            return
        # With a length bound a set is a node once per length (a cheaper but longer way to it
        # must not hide a dearer, shorter one).
        key = row.tobytes() if max_length is None else row.tobytes() + length.to_bytes(4, "little")
        if key not in best or (value, length) < best[key]:
            best[key], parent[key], rows[key] = (value, length), (prev, op), row
            heapq.heappush(heap, (value, length, next(counter), key))

    push(full, 0.0, 1, None, Squeeze())
    if problem.start == "edges":
        _push_rolls(problem, step_cost, problem.edge_F_values, None, 0.0, 0, None, push, max_length)
    popped = 0
    while heap:
        value, length, _, key = heapq.heappop(heap)
        if (value, length) > best[key]:
            continue
        row = rows[key]
        if row.sum() == 1:
            return _unwind(problem, parent, rows, key, value)
        popped += 1
        if popped > max_sets:
            return BottleneckPlan(problem=problem, ops=[], sets=[], value=value, exact=False)
        classes = np.flatnonzero(row)
        _push_rolls(problem, step_cost, problem.mech.state_F[classes], classes, value, length, key, push, max_length)
    return None


def _push_rolls(problem, step_cost, F_values, classes, value, length, key, push, max_length=None):
    x, lo, hi, margin, images = problem.steps_from(F_values, classes)
    if not len(x):
        return
    cost = step_cost(F_values, x)
    member = problem.image_members(images)
    order = np.argsort(cost, kind="stable")
    _, first = np.unique(row_keys(member[order]), return_index=True)
    best = order[first]  # the cheapest cell to each image
    if max_length is not None:
        # The arc distance never exceeds the rolls a set still needs (planner/arcs.py): drop the
        # sets that cannot reach one class within the length.
        best = best[length + 1 + problem.arcs.set_distances(member[best]) <= max_length]
    for c in best:
        push(member[c], max(value, float(cost[c])), length + 1, key,
             Roll(x=x[c], cell=(lo[c], hi[c])))


def _unwind(problem, parent, rows, key, value):
    ops, sets = [], []
    while key is not None:
        prev, op = parent[key]
        ops.append(op)
        sets.append(problem.states_of(np.flatnonzero(rows[key])).tolist())
        key = prev
    return BottleneckPlan(problem=problem, ops=ops[::-1], sets=sets[::-1], value=value, exact=True)
