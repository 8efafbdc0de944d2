"""The layered DAG the search builds: sets of classes as nodes, candidate operations as edges.

Nodes are stored as membership rows over the classes (their class ids and F_values are
made on demand, since most nodes are never expanded); edges are columns (``Steps``) that
the objectives score.
"""
from dataclasses import dataclass

import numpy as np


@dataclass
class Steps:
    """Candidate operations of the search DAG (columns over E candidates).

    src, dst: node ids; layer: layer of src; is_roll: bool; x, lo, hi, margin: part units
    (x = 0 and margin = inf for a squeeze).  ``F_values(src)`` gives the set before (F
    values, or None for the unknown orientation before a grasp squeeze).
    """
    problem: object  # planner.problem.Problem
    src: np.ndarray
    dst: np.ndarray
    layer: np.ndarray
    is_roll: np.ndarray
    x: np.ndarray
    lo: np.ndarray
    hi: np.ndarray
    margin: np.ndarray
    F_values: object = None


class SetDag:
    """Nodes (sets of classes, stored as membership rows; classes and F_values made on
    demand) and candidate steps, layer by layer."""

    def __init__(self, problem):
        self.problem = problem
        self.keys, self.rows, self.layer_of, self.layers = {}, [], [], []
        self._classes = {}
        self.start_F_values = None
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

    def F_values(self, i):
        """F values of node i's orientations: class representatives, or the start's."""
        c = self.classes(i)
        return self.start_F_values if c is None else self.problem.mech.state_F[c]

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
                     F_values=self.F_values)


def row_keys(member):
    """One key per row of a (U, mq) bool matrix, equal rows equal keys (int64 or void bytes)."""
    if member.shape[1] <= 62:
        return member.astype(np.int64) @ (np.int64(1) << np.arange(member.shape[1], dtype=np.int64))
    packed = np.ascontiguousarray(np.packbits(member, axis=1))
    return packed.view(np.dtype((np.void, packed.shape[1]))).ravel()


def set_node(dag, row, layer):
    """Node id of the set with membership ``row`` (created in ``layer`` if new)."""
    return dag.node(row_keys(row[None, :])[0].item(), row, layer)


def start_node(dag):
    """The start: the unknown orientation (``any``) or every edge orientation (``edges``)."""
    if dag.problem.start == "edges":
        dag.start_F_values = dag.problem.edge_F_values
    return dag.node("start", None, 0)


def add_squeeze(dag, src, dst, layer):
    dag.add(src, dst, layer, False, 0.0, 0.0, 0.0, np.inf)
