"""Lexicographic best path through a layered DAG (every edge goes from layer t to t + 1).

For each criterion in turn, compute the best value from the start to every node (forward)
and from every node to a goal (backward) over the edges still active, and keep only the
edges that lie on an optimal path.  What remains after the last criterion is optimal for
all of them in order; any path through it is returned.
"""
import numpy as np

from squeezeroll.planner.objectives import AGGREGATE, BETTER_AT, IDENTITY, WORST

#: Relative tolerance for ties between float costs (relative only, so that the choice does not
#: depend on the part's units: counts tie exactly, lengths and friction to 1e-9 of their value).
REL_TIE = 1e-9


def best_path(n_nodes, start, goals, src, dst, layer_of_edge, criteria_costs):
    """Edge indices of a lexicographically best start-to-goal path.

    src, dst, layer_of_edge: (E,) int arrays.  criteria_costs: list of (kind, (E,) costs).
    Returns (edge index list, list of optimal values per criterion); None if no path.
    """
    active = np.ones(len(src), dtype=bool)
    layers = np.unique(layer_of_edge)
    values = []
    for kind, cost in criteria_costs:
        agg, worst = AGGREGATE[kind], WORST[kind]
        fwd = np.full(n_nodes, worst)
        fwd[start] = IDENTITY[kind]
        bwd = np.full(n_nodes, worst)
        bwd[goals] = IDENTITY[kind]
        for t in layers:
            e = np.flatnonzero(active & (layer_of_edge == t))
            BETTER_AT[kind](fwd, dst[e], agg(fwd[src[e]], cost[e]))
        for t in layers[::-1]:
            e = np.flatnonzero(active & (layer_of_edge == t))
            BETTER_AT[kind](bwd, src[e], agg(cost[e], bwd[dst[e]]))
        opt = bwd[start]
        if not np.isfinite(opt) and kind == "min_sum":
            return None
        through = agg(agg(fwd[src], cost), bwd[dst])
        tol = REL_TIE * abs(opt) if np.isfinite(opt) else 0.0
        active &= np.abs(through - opt) <= tol if np.isfinite(opt) else through == opt
        values.append(float(opt))
    path, node = [], start
    goal_set = set(np.atleast_1d(goals).tolist())
    while node not in goal_set:
        out = np.flatnonzero(active & (src == node))
        if len(out) == 0:
            return None
        path.append(int(out[0]))
        node = int(dst[out[0]])
    return path, values
