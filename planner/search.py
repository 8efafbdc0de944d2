"""Shortest sensorless squeeze-roll plans over sets of states (paper Sec. IV).

1. The arc table (planner/arcs.py) gives the exact number of rolls that collapse any set
   of classes (states modulo the part's mechanical symmetry).
2. A layered search over the *real* sets, expanding only sets on a shortest plan (the arc
   distance is exact, so nothing else is ever expanded), enumerates every distinct
   operation: each cell of the union of the set's thresholds (``exact``) or each
   translation of the paper's set (``paper``).
3. The objectives (planner/objectives.py) pick one plan among the shortest ones,
   lexicographically.

Start conventions (docs/conventions.md): ``any`` begins with the grasp squeeze, then rolls;
``edges`` begins at every edge orientation and its first operation is a squeeze or a roll.
"""
import math
from dataclasses import dataclass

import numpy as np

from squeezeroll.planner.arcs import UNREACHABLE
from squeezeroll.planner.dag import SetDag, add_squeeze, row_keys, set_node, start_node
from squeezeroll.planner.lexicographic import best_path
from squeezeroll.planner.operations import Roll, Squeeze
from squeezeroll.planner.objectives import AGGREGATE, BETTER_AT, DEFAULT_OBJECTIVE, IDENTITY, WORST, names, resolve
from squeezeroll.planner.problem import Problem

#: Sets the fallback search (no plan reaches one class) may visit before it gives up.
FALLBACK_MAX_SETS = 20000
#: Work (roll cells x (set size + classes)) the tie-break search may spend per layer.  The plan length
#: is exact regardless (the arc table); past this budget only the best-ranked sets of a
#: layer are expanded and the plan says its tie-breaks are not proven optimal.
WORK_PER_LAYER = 300_000
#: Most sets of one layer the tie-break search expands (the best-ranked ones).
SETS_PER_LAYER = 64
#: Lengths beyond the arc table's bound tried when a required margin makes it a lower bound
#: (the class search has its own, class_plan.CLASS_MAX_EXTRA_LENGTH).
MARGIN_MAX_EXTRA_LENGTH = 8


@dataclass
class SearchResult:
    """The chosen plan in search terms; planner/plan.py turns it into a Plan."""
    problem: Problem
    ops: list            # [Squeeze | Roll] (planner/operations.py)
    sets: list           # state ids after each operation
    reaches_one_class: bool
    objective: tuple
    objective_values: list
    tie_break_exact: bool = True
    length_exact: bool = True


def _expand(problem, dag, nodes, layer, want, budget=math.inf):
    """Add every roll from the ``nodes`` of one layer whose image is a set at arc distance
    at most ``want`` (or, with want=None, a set not seen before).  Nodes are expanded in the order
    given until ``budget`` (cells x (set size + classes)) is spent, at least one; returns True when
    some node was left unexpanded."""
    found, work = [], 0
    for i, node in enumerate(nodes):
        if i and work > budget:
            break
        x, lo, hi, margin, images = problem.steps_from(dag.F_values(node), dag.classes(node))
        work += images.size + len(x) * problem.num_classes  # image lookups, then membership rows
        if len(x):
            found.append((np.full(len(x), node), x, lo, hi, margin, images))
    truncated = i + 1 < len(nodes) if nodes else False
    if not found:
        return truncated
    src, x, lo, hi, margin = (np.concatenate([f[i] for f in found]) for i in range(5))
    member = np.concatenate([problem.image_members(f[5]) for f in found])
    keys, first, inverse = np.unique(row_keys(member), return_index=True, return_inverse=True)
    inverse = inverse.ravel()
    uniq = member[first]
    keys = keys.tolist()
    if want is not None:
        ok = problem.arcs.set_distances(uniq) <= want
    else:
        ok = np.array([k not in dag.keys for k in keys], dtype=bool)
    dst_of = np.full(len(uniq), -1)
    for u in np.flatnonzero(ok):
        dst_of[u] = dag.node(keys[u], uniq[u], layer + 1)
    sel = ok[inverse]
    n = int(sel.sum())
    if n:
        dag.add(src[sel], dst_of[inverse[sel]], np.full(n, layer), np.ones(n, bool),
                x[sel], lo[sel], hi[sel], margin[sel])
    return truncated


def _ranked(problem, dag, criteria, nodes):
    """``nodes`` (all of the newest layer) sorted best first by their lexicographic partial
    objective from the start; forward values are extended by the newest batch of edges only."""
    steps = dag.steps(batch=-1)
    n = len(dag)
    keys = []
    for i, c in enumerate(criteria):
        old = dag.fwd[i] if i < len(dag.fwd) else np.array([IDENTITY[c.kind]])
        val = np.concatenate([old, np.full(n - len(old), WORST[c.kind])])
        BETTER_AT[c.kind](
            val, steps.dst, AGGREGATE[c.kind](val[steps.src], c.cost(steps)))
        if i < len(dag.fwd):
            dag.fwd[i] = val
        else:
            dag.fwd.append(val)
        keys.append(-val if c.kind == "max_min" else val)
    nodes = np.asarray(nodes)
    order = np.lexsort([k[nodes] for k in reversed(keys)]) if keys else np.arange(len(nodes))
    return nodes[order].tolist()


def shortest_length(problem):
    """Length of the shortest plan (docs/conventions.md), or None when no plan reaches one class."""
    h_all = problem.arcs.set_distance(problem.all_classes)
    best = UNREACHABLE if h_all == UNREACHABLE else 1 + h_all
    if problem.start == "edges":
        if problem.edges_start_is_goal():
            return 0
        _, _, _, _, images = problem.steps_from(problem.edge_F_values)
        if len(images):
            member = problem.image_members(images)
            h = int(problem.arcs.set_distances(member).min())
            if h != UNREACHABLE:
                best = min(best, 1 + h)
    return None if best == UNREACHABLE else int(best)


def search(problem, objective=DEFAULT_OBJECTIVE):
    """The best shortest plan for ``problem`` under the lexicographic ``objective`` (criterion names
    or planner.objectives.Criterion objects).

    Layer t keeps the sets whose arc distance is at most the rolls left; with the exact arc
    table (no required margin) the first length tried, the true shortest, always succeeds.
    With a required margin the table is a lower bound and longer lengths are tried in turn.
    """
    criteria = resolve(objective)
    ell = shortest_length(problem)
    if ell is None:
        return _fallback(problem, objective)
    proven = True  # every shorter length was ruled out without truncating the search
    for length in range(ell, ell + MARGIN_MAX_EXTRA_LENGTH + 1):
        result, truncated = _layered(problem, criteria, objective, length)
        if result is not None:
            result.length_exact = proven
            return result
        proven &= not truncated
    return _fallback(problem, objective)


def _layered(problem, criteria, objective, ell):
    """(best plan of exactly ``ell`` operations or None, whether the search was truncated)."""
    dag = SetDag(problem)
    arcs = problem.arcs
    start = start_node(dag)
    if ell == 0:
        goal = problem.start == "edges" and problem.edges_start_is_goal()
        return (_result(problem, dag, start, [start], objective, criteria, True) if goal else None), False
    if problem.start == "any" or 1 + arcs.set_distance(problem.all_classes) <= ell:
        add_squeeze(dag, start, set_node(dag, np.ones(problem.num_classes, dtype=bool), 1), 0)
    if problem.start == "edges":
        _expand(problem, dag, [start], 0, ell - 1)
    frontier = dag.layer(1)
    dag.merge_batches()
    truncated = False
    for t in range(1, ell):
        if not frontier:
            return None, truncated
        frontier = _ranked(problem, dag, criteria, frontier)
        truncated |= len(frontier) > SETS_PER_LAYER
        truncated |= _expand(problem, dag, frontier[:SETS_PER_LAYER], t, ell - t - 1, WORK_PER_LAYER)
        frontier = dag.layer(t + 1)
    goals = [i for i in dag.layer(ell) if dag.rows[i] is not None and dag.rows[i].sum() == 1]
    if not goals:
        return None, truncated
    result = _result(problem, dag, start, goals, objective, criteria, True)
    result.tie_break_exact = not truncated
    return result, truncated


def _fallback(problem, objective):
    """Breadth-first search over real sets when no plan reaches one class: the smallest set."""
    dag = SetDag(problem)
    start = start_node(dag)
    add_squeeze(dag, start, set_node(dag, np.ones(problem.num_classes, dtype=bool), 1), 0)
    if problem.start == "edges":
        _expand(problem, dag, [start], 0, None)
    layer = 1
    while len(dag) < FALLBACK_MAX_SETS:
        frontier = dag.layer(layer)
        if not frontier:
            break
        _expand(problem, dag, frontier, layer, None)
        layer += 1
    size = [int(r.sum()) if r is not None else math.inf for r in dag.rows]
    smallest = min(size)
    first_layer = min(dag.layer_of[i] for i, s in enumerate(size) if s == smallest)
    goals = [i for i, s in enumerate(size) if s == smallest and dag.layer_of[i] == first_layer]
    return _result(problem, dag, start, goals, objective, resolve(objective), False)


def _result(problem, dag, start, goals, objective, criteria, one_class):
    steps = dag.steps()
    costs = [(c.kind, c.cost(steps)) for c in criteria]
    found = best_path(len(dag), start, np.array(goals, dtype=int), steps.src, steps.dst, steps.layer, costs)
    if found is None:
        raise AssertionError("the search DAG has no path to its goal")
    path, values = found
    ops, sets = [], []
    for e in path:
        if steps.is_roll[e]:
            ops.append(Roll(x=steps.x[e], cell=(steps.lo[e], steps.hi[e])))
        else:
            ops.append(Squeeze())
        sets.append(problem.states_of(dag.classes(int(steps.dst[e]))).tolist())
    return SearchResult(problem=problem, ops=ops, sets=sets, reaches_one_class=one_class,
                        objective=names(objective), objective_values=values)
