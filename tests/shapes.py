"""What the tests share: the worked examples of docs/conventions.md, regular polygons, plane rotations,
and a breadth-first search over sets."""
import math

import numpy as np

#: The 3 x 1 rectangle and the trapezoid of docs/conventions.md's worked examples (part units).
RECT = [[0, 0], [3, 0], [3, 1], [0, 1]]
TRAPEZOID = [[0, 0], [5, 0], [4, 2], [0.5, 2.5]]
#: A 100 x 100 square with one 5 x 5 chamfer at (100, 100): its chamfer's well is 0.045 deep.
CHAMFERED_SQUARE = [[0, 0], [100, 0], [100, 95], [95, 100], [0, 100]]


def regular(k, r=1.0):
    """(k, 2) vertices of the regular k-gon of circumradius r, vertex 0 on +x."""
    a = 2 * math.pi * np.arange(k) / k
    return np.column_stack([r * np.cos(a), r * np.sin(a)])


def rot(theta):
    """The 2 x 2 counter-clockwise rotation by theta (rad)."""
    c, s = math.cos(theta), math.sin(theta)
    return np.array([[c, -s], [s, c]])


def bfs_depth(image, starts, m):
    """Operations to first reach each of the 2^m sets of states (bitmasks; -1: never), from the
    sets ``starts`` (reached in 1), each step any row of ``image`` ((maps, 2^m) bitmask -> bitmask)."""
    depth = np.full(1 << m, -1)
    frontier = np.array(sorted(starts))
    depth[frontier] = 1
    d = 1
    while len(frontier):
        nxt = np.unique(image[:, frontier])
        nxt = nxt[depth[nxt] < 0]
        d += 1
        depth[nxt] = d
        frontier = nxt
    return depth
