"""Rotational symmetry: of the part's hull, and of its jaw-distance function.

A gripper sees a part only through its jaw-distance function d (the roll and squeeze
functions, thresholds and friction are all functions of d), so two orientations with equal
d-neighbourhoods can never be told apart.  ``hull_symmetry_order`` is the geometric
k-fold symmetry (k = 1 for an asymmetric part); ``mechanical_symmetry_order`` is the
largest g with d(theta + 2 pi / g) = d(theta), always even (d has period pi) and a multiple
of lcm(k, 2).  It exceeds lcm(k, 2) only for the rare part whose difference body K - K is
more symmetric than K itself.
"""
import math

import numpy as np

from squeezeroll.models.rollsets import MERGE_REL_TOL

#: Relative tolerance on lengths and absolute tolerance (rad) on angles for a symmetry.  A part
#: symmetric to within it is treated as symmetric: telling its orientations apart would need
#: rolls placed within ~1e-7 of the stroke of a threshold, which no gripper can do.
SYM_TOL = 1e-7


def _periodic(rows, shift, scale):
    """True when the (K, c) array ``rows`` is unchanged by a cyclic shift of ``shift`` rows."""
    tol = SYM_TOL * scale
    if np.abs(rows[0] - rows[shift]).max() > tol:  # cheap rejection, the usual case
        return False
    return bool(np.abs(rows[:-shift] - rows[shift:]).max() <= tol and np.abs(rows[-shift:] - rows[:shift]).max() <= tol)


def hull_symmetry_order(hull):
    """Largest k such that rotating the hull by 2 pi / k about its centroid maps it onto itself."""
    V = np.asarray(hull, dtype=float)
    n = len(V)
    edge = np.roll(V, -1, axis=0) - V
    length = np.hypot(edge[:, 0], edge[:, 1])
    turn = np.mod(np.diff(np.arctan2(edge[:, 1], edge[:, 0]), append=math.atan2(edge[0, 1], edge[0, 0])), 2 * math.pi)
    scale = float(length.max())
    rows = np.column_stack([length / scale, turn])
    for k in range(n, 1, -1):
        if n % k == 0 and _periodic(rows, n // k, 1.0):
            return k
    return 1


def symmetry_defect(mech, g):
    """How far (F units, part units) the states and maxima of ``mech`` are from being exactly
    g-fold symmetric: the largest |F(copy) - F(original) - k X_rev / g| over the copies of each
    state and maximum.  0 up to round-off for g = 2 (d has period pi); for a part treated as
    symmetric within SYM_TOL it measures what the tolerance hid."""
    k = np.arange(g)[:, None]
    out = 0.0
    for F in (mech.state_F, mech.max_F):  # both sorted over one period, len divisible by g
        q = len(F) // g
        copies = F[np.arange(q)[None, :] + q * k]
        out = max(out, float(np.abs(copies - F[None, :q] - k * mech.X_rev / g).max()))
    return out


def rotation_defect(hull, k):
    """How far (part units) the hull is from k-fold rotational symmetry: the least, over the
    cyclic renumberings that a turn by 2 pi / k about the centroid could map it onto itself with,
    of the largest distance between a turned vertex and its image's vertex (inf when k does not
    divide the number of vertices)."""
    V = np.asarray(hull, dtype=float)
    n = len(V)
    if n % k:
        return math.inf
    c = V.mean(axis=0)  # the vertex centroid: a symmetry maps it onto itself
    a = 2 * math.pi / k
    R = np.array([[math.cos(a), -math.sin(a)], [math.sin(a), math.cos(a)]])
    turned = (V - c) @ R.T + c
    return min(float(np.hypot(*(turned - np.roll(V, -s, axis=0)).T).max()) for s in range(n))


#: Smallest honest jaw-error margin, as a fraction of X_rev: twice the distance within which
#: thresholds are merged into one (models/rollsets.py), far above the round-off of F.
MARGIN_RESOLUTION_REL = 2 * MERGE_REL_TOL


def margin_resolution(mech, g):
    """Smallest jaw-error margin (part units) the mechanics resolve honestly for a part of
    mechanical symmetry order g: thresholds closer than MERGE_REL_TOL x X_rev are one, and the
    planner works on class representatives, whose symmetric copies may sit up to the
    symmetry defect away.  A roll nearer a threshold than this has no decidable outcome."""
    return max(MARGIN_RESOLUTION_REL * mech.X_rev, 2.0 * symmetry_defect(mech, g))


def class_states(num_states, g, c):
    """Sorted state ids of class c (0 <= c < num_states / g): the states a g-fold symmetry maps onto
    state c."""
    q = num_states // g
    return sorted((c % q) + q * k for k in range(g))


def is_one_class(states, num_states, g):
    """True when ``states`` (state ids) are exactly one class of the g-fold mechanical symmetry:
    the planner's goal (docs/conventions.md: a state and its pi twin for an asymmetric part)."""
    states = sorted(set(int(s) for s in states))
    return bool(states) and states == class_states(num_states, g, states[0])


def mechanical_symmetry_order(mech):
    """Largest g with d(theta + 2 pi / g) = d(theta), from the contact phases of ``mech``."""
    K = len(mech.dtheta)
    scale = float(mech.contact_length.max())
    rows = np.column_stack([mech.dtheta, mech.contact_length / scale, mech.beta_start])
    for g in range(K, 1, -1):
        if K % g == 0 and mech.num_states % g == 0 and _periodic(rows, K // g, 1.0):
            return g
    raise AssertionError("d always has period pi")
