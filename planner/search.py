"""Shortest sensorless squeeze-roll plans over sets of states (paper Sec. IV).

1. The arc table (planner/arcs.py) gives the exact number of rolls that collapse any set
   of classes (states modulo the part's mechanical symmetry).
2. A layered search over the *real* sets, expanding only sets on a shortest plan (the arc
   distance is exact, so nothing else is ever expanded), enumerates every distinct
   operation: each cell of the union of the set's thresholds (``exact``) or each
   translation of the paper's set (``paper``).
3. The objectives (planner/objectives.py) pick one plan among the shortest ones,
   lexicographically.

Start conventions (CONVENTIONS.md): ``any`` begins with the grasp squeeze, then rolls;
``edges`` begins at every edge orientation and its first operation is a squeeze or a roll.
"""
import math
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.rollsets import (cells_of_thresholds, exact_cells, paper_roll_set, threshold_gaps,
                                         threshold_matrix)
from squeezeroll.models.symmetry import hull_symmetry_order, mechanical_symmetry_order
from squeezeroll.planner.arcs import UNREACHABLE, ArcTable
from squeezeroll.planner.lexicographic import best_path
from squeezeroll.planner.objectives import DEFAULT_OBJECTIVE, resolve

STARTS = ("any", "edges")
ROLL_SETS = ("exact", "paper")
PLACEMENTS = ("middle", "inner")
#: Sets the fallback search (no plan reaches one class) may visit before it gives up.
FALLBACK_MAX_SETS = 20000
#: Work (roll cells x (set size + classes)) the tie-break search may spend per layer.  The plan length
#: is exact regardless (the arc table); past this budget only the best-ranked sets of a
#: layer are expanded and the plan says its tie-breaks are not proven optimal.
WORK_PER_LAYER = 300_000
#: Most sets of one layer the tie-break search expands (the best-ranked ones).
SETS_PER_LAYER = 64
#: Lengths beyond the arc table's bound tried when a required margin makes it a lower bound.
MAX_EXTRA_LENGTH = 8


@dataclass
class Problem:
    """What to plan: a part's mechanics, a start convention, a roll set and a stroke (part units)."""
    mech: Mechanics
    start: str = "any"
    roll_set: str = "exact"
    stroke: float = None
    name: str = "part"
    #: Where a roll sits in its cell: "middle" (largest margin) or "inner" (the end nearer
    #: x = 0 less ``min_margin``: the least travel and the least friction at that margin).
    placement: str = "middle"
    #: Smallest jaw-error margin a roll may have (part units); narrower cells are not used.
    min_margin: float = 0.0

    def __post_init__(self):
        if self.start not in STARTS:
            raise SqueezeRollError(f"--start must be one of {', '.join(STARTS)}; given {self.start!r}.")
        if self.roll_set not in ROLL_SETS:
            raise SqueezeRollError(f"--rolls must be one of {', '.join(ROLL_SETS)}; given {self.roll_set!r}.")
        if self.stroke is None:
            self.stroke = self.mech.X_rev
        if not (isinstance(self.stroke, (int, float)) and math.isfinite(self.stroke) and self.stroke > 0):
            raise SqueezeRollError(f"--stroke must be a positive length; given {self.stroke!r}.")
        self.stroke = float(self.stroke)
        if self.placement not in PLACEMENTS:
            raise SqueezeRollError(f"placement must be one of {', '.join(PLACEMENTS)}; given {self.placement!r}.")
        if not (math.isfinite(self.min_margin) and self.min_margin >= 0):
            raise SqueezeRollError(f"--margin must be a length >= 0; given {self.min_margin!r}.")
        if self.placement == "inner" and self.min_margin <= 0:
            raise SqueezeRollError("placing rolls at the inner end of their cells needs --margin > 0 "
                                   "(a roll on a threshold has no defined outcome).")

    @property
    def window(self):
        """Largest |x| the search considers: the stroke, or X_rev if less.  Roll outcomes repeat
        with period X_rev (a full turn), so a cell beyond it repeats one within it at a larger
        |x|: never a better margin, travel or friction."""
        return min(self.stroke, self.mech.X_rev)

    @cached_property
    def symmetry_order(self):
        """Geometric k-fold rotational symmetry of the hull."""
        return hull_symmetry_order(self.mech.hull)

    @cached_property
    def g(self):
        """Mechanical symmetry order: d(theta + 2 pi / g) = d(theta)."""
        return mechanical_symmetry_order(self.mech)

    @property
    def mq(self):
        """Number of classes (states modulo the mechanical symmetry)."""
        return self.mech.m // self.g

    @cached_property
    def probes(self):
        """The paper's roll translations within the stroke, or None for the exact set."""
        if self.roll_set == "exact":
            return None
        p = paper_roll_set(self.mech)
        return p[np.abs(p) <= self.window]

    @cached_property
    def arcs(self):
        return ArcTable(self.mech, self.mq, self.window, self.probes, self.min_margin)

    def states_of(self, classes):
        """Sorted state ids of a set of classes."""
        c = np.asarray(classes, dtype=int)
        return np.sort((c[None, :] + self.mq * np.arange(self.g)[:, None]).ravel())

    @cached_property
    def class_thresholds(self):
        """(mq, Q) thresholds of each class's representative state, covering the stroke."""
        return threshold_matrix(self.mech, self.mech.F_S[: self.mq], -self.window, self.window)

    def steps_from(self, positions, classes=None):
        """Every distinct roll from a set of positions (F values): (x, lo, hi, margin, images).

        classes: the class ids when the positions are those of class representatives (their
        thresholds are cached).  images: (C, P) class of each position after each roll.
        """
        mech = self.mech
        if self.probes is None:
            if classes is None:
                cells = exact_cells(mech, positions, self.window)
            else:
                cells = cells_of_thresholds(mech, self.class_thresholds[classes], self.window)
            x, lo, hi, margin = cells.x, cells.lo, cells.hi, cells.margin
            if self.placement == "inner":
                x = np.clip(np.where(lo >= 0, lo + self.min_margin, hi - self.min_margin), -self.window, self.window)
                margin = np.minimum(x - lo, hi - x)
        else:
            x = self.probes
            below, above = threshold_gaps(mech, positions, x)
            lo, hi, margin = x - below, x + above, np.minimum(below, above)
        if self.min_margin > 0:
            keep = margin >= self.min_margin * (1 - 1e-12)
            x, lo, hi, margin = x[keep], lo[keep], hi[keep], margin[keep]
        images = np.mod(mech.basin(positions[None, :] + x[:, None]), self.mq)
        return x, lo, hi, margin, images

    @property
    def edge_positions(self):
        return self.mech.F_E

    @property
    def all_classes(self):
        return np.arange(self.mq)

    def edges_start_is_goal(self):
        """True when every edge orientation is already a state of one class (empty plan)."""
        return self.mq == 1 and len(self.mech.theta_E) == self.mech.m


@dataclass
class Steps:
    """Candidate operations of the search DAG (columns over E candidates).

    src, dst: node ids; layer: layer of src; is_roll: bool; x, lo, hi, margin: part units
    (x = 0 and margin = inf for a squeeze).  ``positions(src)`` gives the set before (F
    values, or None for the unknown orientation before a grasp squeeze).
    """
    problem: "Problem"
    src: np.ndarray
    dst: np.ndarray
    layer: np.ndarray
    is_roll: np.ndarray
    x: np.ndarray
    lo: np.ndarray
    hi: np.ndarray
    margin: np.ndarray
    positions: object = None


@dataclass
class SearchResult:
    """The chosen plan in search terms; planner/plan.py turns it into a Plan."""
    problem: Problem
    ops: list            # [("squeeze", None) | ("roll", x, lo, hi, margin)]
    sets: list           # state ids after each operation
    reaches_one_class: bool
    objective: tuple
    objective_values: list
    tie_break_exact: bool = True
    length_exact: bool = True


class _Dag:
    """Nodes (sets of classes, stored as membership rows; classes and positions made on
    demand) and candidate steps, layer by layer."""

    def __init__(self, problem):
        self.problem = problem
        self.keys, self.rows, self.layer_of, self.layers = {}, [], [], []
        self._classes = {}
        self.start_positions = None
        self.cols = {k: [] for k in ("src", "dst", "layer", "is_roll", "x", "lo", "hi", "margin")}
        self.fwd = []  # forward partial objective per criterion, over nodes (beam ranking)

    def __len__(self):
        return len(self.rows)

    def node(self, key, row, layer):
        """Id of the node with ``key`` (a set as a membership row, or None for the start)."""
        if key not in self.keys:
            self.keys[key] = len(self.rows)
            self.rows.append(row)
            self.layer_of.append(layer)
            while len(self.layers) <= layer:
                self.layers.append([])
            self.layers[layer].append(self.keys[key])
        return self.keys[key]

    def layer(self, t):
        """Node ids of layer t."""
        return self.layers[t] if t < len(self.layers) else []

    def classes(self, i):
        """Sorted class ids of node i (None for the start node)."""
        if i not in self._classes:
            self._classes[i] = None if self.rows[i] is None else np.flatnonzero(self.rows[i])
        return self._classes[i]

    def positions(self, i):
        """F values of node i's orientations: class representatives, or the start's."""
        c = self.classes(i)
        return self.start_positions if c is None else self.problem.mech.F_S[c]

    def merge_batches(self):
        """Join all batches added so far into one (so that batch -1 is the whole first layer)."""
        for k, v in self.cols.items():
            self.cols[k] = [np.concatenate(v)] if v else []

    def add(self, src, dst, layer, is_roll, x, lo, hi, margin):
        for k, v in zip(self.cols, (src, dst, layer, is_roll, x, lo, hi, margin)):
            self.cols[k].append(np.atleast_1d(v))

    def steps(self, batch=None):
        """All candidate steps, or only those added by one ``add`` call (``batch`` index)."""
        if batch is None:
            c = {k: np.concatenate(v) if v else np.empty(0) for k, v in self.cols.items()}
        else:
            c = {k: v[batch] if v else np.empty(0) for k, v in self.cols.items()}
        return Steps(problem=self.problem, src=c["src"].astype(int), dst=c["dst"].astype(int),
                     layer=c["layer"].astype(int), is_roll=c["is_roll"].astype(bool), x=c["x"].astype(float),
                     lo=c["lo"].astype(float), hi=c["hi"].astype(float), margin=c["margin"].astype(float),
                     positions=self.positions)


def row_keys(member):
    """One key per row of a (U, mq) bool matrix, equal rows equal keys (int64 or void bytes)."""
    if member.shape[1] <= 62:
        return member.astype(np.int64) @ (np.int64(1) << np.arange(member.shape[1], dtype=np.int64))
    packed = np.ascontiguousarray(np.packbits(member, axis=1))
    return packed.view(np.dtype((np.void, packed.shape[1]))).ravel()


def _set_node(dag, row, layer):
    """Node id of the set with membership ``row`` (created in ``layer`` if new)."""
    return dag.node(row_keys(row[None, :])[0].item(), row, layer)


def _expand(problem, dag, nodes, layer, want, budget=math.inf):
    """Add every roll from the ``nodes`` of one layer whose image is a set at arc distance
    at most ``want`` (or, with want=None, a set not seen before).  Nodes are expanded in the order
    given until ``budget`` (cells x (set size + classes)) is spent, at least one; returns True when
    some node was left unexpanded."""
    found, work = [], 0
    for i, node in enumerate(nodes):
        if i and work > budget:
            break
        x, lo, hi, margin, images = problem.steps_from(dag.positions(node), dag.classes(node))
        work += images.size + len(x) * problem.mq  # image lookups, then membership rows
        if len(x):
            found.append((np.full(len(x), node), x, lo, hi, margin, images))
    truncated = i + 1 < len(nodes) if nodes else False
    if not found:
        return truncated
    src, x, lo, hi, margin = (np.concatenate([f[i] for f in found]) for i in range(5))
    member = np.zeros((len(x), problem.mq), dtype=bool)
    row = 0
    for f in found:
        images = f[5]
        member[row + np.repeat(np.arange(len(images)), images.shape[1]), images.ravel()] = True
        row += len(images)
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


_AGG = {"min_sum": np.add, "max_min": np.minimum, "min_max": np.maximum}
_WORST = {"min_sum": np.inf, "max_min": -np.inf, "min_max": np.inf}
_IDENTITY = {"min_sum": 0.0, "max_min": np.inf, "min_max": -np.inf}


def _ranked(problem, dag, criteria, nodes):
    """``nodes`` (all of the newest layer) sorted best first by their lexicographic partial
    objective from the start; forward values are extended by the newest batch of edges only."""
    steps = dag.steps(batch=-1)
    n = len(dag)
    keys = []
    for i, c in enumerate(criteria):
        old = dag.fwd[i] if i < len(dag.fwd) else np.array([_IDENTITY[c.kind]])
        val = np.concatenate([old, np.full(n - len(old), _WORST[c.kind])])
        (np.maximum.at if c.kind == "max_min" else np.minimum.at)(
            val, steps.dst, _AGG[c.kind](val[steps.src], c.cost(steps)))
        if i < len(dag.fwd):
            dag.fwd[i] = val
        else:
            dag.fwd.append(val)
        keys.append(-val if c.kind == "max_min" else val)
    nodes = np.asarray(nodes)
    order = np.lexsort([k[nodes] for k in reversed(keys)]) if keys else np.arange(len(nodes))
    return nodes[order].tolist()


def _start_node(dag):
    """The start: the unknown orientation (``any``) or every edge orientation (``edges``)."""
    if dag.problem.start == "edges":
        dag.start_positions = dag.problem.edge_positions
    return dag.node("start", None, 0)


def _squeeze(dag, src, dst, layer):
    dag.add(src, dst, layer, False, 0.0, 0.0, 0.0, np.inf)


def shortest_length(problem):
    """Length of the shortest plan (CONVENTIONS.md), or None when no plan reaches one class."""
    h_all = problem.arcs.set_distance(problem.all_classes)
    best = UNREACHABLE if h_all == UNREACHABLE else 1 + h_all
    if problem.start == "edges":
        if problem.edges_start_is_goal():
            return 0
        _, _, _, _, images = problem.steps_from(problem.edge_positions)
        if len(images):
            member = np.zeros((len(images), problem.mq), dtype=bool)
            member[np.repeat(np.arange(len(images)), images.shape[1]), images.ravel()] = True
            h = int(problem.arcs.set_distances(member).min())
            if h != UNREACHABLE:
                best = min(best, 1 + h)
    return None if best == UNREACHABLE else int(best)


def search(problem, objective=DEFAULT_OBJECTIVE):
    """The best shortest plan for ``problem`` under the lexicographic ``objective`` (criterion names).

    Layer t keeps the sets whose arc distance is at most the rolls left; with the exact arc
    table (no required margin) the first length tried, the true shortest, always succeeds.
    With a required margin the table is a lower bound and longer lengths are tried in turn.
    """
    criteria = resolve(objective)
    ell = shortest_length(problem)
    if ell is None:
        return _fallback(problem, objective)
    proven = True  # every shorter length was ruled out without truncating the search
    for length in range(ell, ell + MAX_EXTRA_LENGTH + 1):
        result, truncated = _layered(problem, criteria, objective, length)
        if result is not None:
            result.length_exact = proven
            return result
        proven &= not truncated
    return _fallback(problem, objective)


def _layered(problem, criteria, objective, ell):
    """(best plan of exactly ``ell`` operations or None, whether the search was truncated)."""
    dag = _Dag(problem)
    arcs = problem.arcs
    start = _start_node(dag)
    if ell == 0:
        goal = problem.start == "edges" and problem.edges_start_is_goal()
        return (_result(problem, dag, start, [start], objective, criteria, True) if goal else None), False
    if problem.start == "any" or 1 + arcs.set_distance(problem.all_classes) <= ell:
        _squeeze(dag, start, _set_node(dag, np.ones(problem.mq, dtype=bool), 1), 0)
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
    dag = _Dag(problem)
    start = _start_node(dag)
    _squeeze(dag, start, _set_node(dag, np.ones(problem.mq, dtype=bool), 1), 0)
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
            ops.append(("roll", float(steps.x[e]), float(steps.lo[e]), float(steps.hi[e]), float(steps.margin[e])))
        else:
            ops.append(("squeeze", None))
        sets.append(problem.states_of(dag.classes(int(steps.dst[e]))).tolist())
    return SearchResult(problem=problem, ops=ops, sets=sets, reaches_one_class=one_class,
                        objective=tuple(objective), objective_values=values)
