"""Lexicographic best path through a layered DAG (every edge goes from layer t to t + 1).

For each criterion in turn, compute the best value from the start to every node (forward)
and from every node to a goal (backward) over the edges still active, and keep only the
edges that lie on an optimal path.  What remains after the last criterion is optimal for
all of them in order; any path through it is returned.
"""
import numpy as np

#: Relative tolerance for ties between float costs.
REL_TIE = 1e-9

_AGG = {"min_sum": np.add, "max_min": np.minimum, "min_max": np.maximum}
_IDENTITY = {"min_sum": 0.0, "max_min": np.inf, "min_max": -np.inf}
_WORST = {"min_sum": np.inf, "max_min": -np.inf, "min_max": np.inf}
_BETTER_AT = {"min_sum": np.minimum.at, "max_min": np.maximum.at, "min_max": np.minimum.at}


def best_path(n_nodes, start, goals, src, dst, layer_of_edge, criteria_costs):
    """Edge indices of a lexicographically best start-to-goal path.

    src, dst, layer_of_edge: (E,) int arrays.  criteria_costs: list of (kind, (E,) costs).
    Returns (edge index list, list of optimal values per criterion); None if no path.
    """
    active = np.ones(len(src), dtype=bool)
    layers = np.unique(layer_of_edge)
    values = []
    for kind, cost in criteria_costs:
        agg, worst = _AGG[kind], _WORST[kind]
        fwd = np.full(n_nodes, worst)
        fwd[start] = _IDENTITY[kind]
        bwd = np.full(n_nodes, worst)
        bwd[goals] = _IDENTITY[kind]
        for t in layers:
            e = np.flatnonzero(active & (layer_of_edge == t))
            _BETTER_AT[kind](fwd, dst[e], agg(fwd[src[e]], cost[e]))
        for t in layers[::-1]:
            e = np.flatnonzero(active & (layer_of_edge == t))
            _BETTER_AT[kind](bwd, src[e], agg(cost[e], bwd[dst[e]]))
        opt = bwd[start]
        if not np.isfinite(opt) and kind == "min_sum":
            return None
        through = agg(agg(fwd[src], cost), bwd[dst])
        tol = REL_TIE * max(1.0, abs(opt)) if np.isfinite(opt) else 0.0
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
