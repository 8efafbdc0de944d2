"""The jaw-distance function of a hull and its exact structure (paper Sec. III, CONVENTIONS.md).

Between two consecutive edge orientations the lower contact vertex L and the upper contact
vertex U are fixed: a *contact phase*.  With ``l = |U - L|`` and ``beta`` the angle from +x
to ``U - L`` in the jaw frame (``beta = beta_start + theta - theta_start`` in a phase), the
jaw distance is ``d = l sin(beta)`` and a roll obeys ``dx = d dtheta``, so the translation
``F(theta) = integral_0^theta d`` is closed form per phase:
``F = F_start + l (cos(beta_start) - cos(beta))``.  Everything else (roll, squeeze,
thresholds) is a lookup in F.  ``F`` is lifted to all real theta: ``F(theta + 2 pi) =
F(theta) + X_rev`` with ``X_rev = 2 x perimeter``.

Tolerances: edge orientations closer than ``ANGLE_TOL`` rad are one (parallel edges flat at
once); a contact line with ``|cos(beta)| <= COS_TOL`` counts as exactly vertical.
"""
import math
from functools import cached_property

import numpy as np

TWO_PI = 2.0 * math.pi
#: Edge orientations closer than this (rad) are one orientation.
ANGLE_TOL = 1e-9
#: |cos(beta)| at or below this counts as a vertical contact line.
COS_TOL = 1e-9


def wrap_angle(a):
    """Angle(s) a (rad) wrapped to [-pi, pi): the signed difference of two orientations."""
    return np.mod(np.asarray(a, dtype=float) + math.pi, TWO_PI) - math.pi


class Mechanics:
    """Exact squeeze/roll mechanics of one convex hull.

    hull: (n, 2) array, part units, part frame, counter-clockwise (CONVENTIONS.md order).

    Arrays over edge orientations (index k, sorted by theta in [0, 2 pi)):
      theta_E (rad), lower_edge / upper_edge (edge index flat on jaw 0 / 1, or -1),
      F_E (translation from theta = 0, part units).
    Arrays over contact phases (phase k runs from edge orientation k to k+1):
      L, U (vertex indices), l (part units), beta_start, dtheta (rad).
    States (stable edge orientations, index s sorted by theta): state_E (edge-orientation
    index), theta_S, F_S.  Maxima of d: theta_M, F_M (sorted, one period).
    """

    def __init__(self, hull):
        self.hull = np.asarray(hull, dtype=float)
        self._build_edge_orientations()
        self._build_phases()
        self._build_extrema()

    # ----------------------------------------------------------------- construction
    def _build_edge_orientations(self):
        V = self.hull
        n = len(V)
        edge = np.roll(V, -1, axis=0) - V
        phi = np.arctan2(edge[:, 1], edge[:, 0])
        self.perimeter = float(np.hypot(edge[:, 0], edge[:, 1]).sum())
        theta = np.concatenate([np.mod(-phi, TWO_PI), np.mod(math.pi - phi, TWO_PI)])
        theta[theta >= TWO_PI - ANGLE_TOL] = 0.0
        jaw = np.repeat([0, 1], n)
        edges = np.tile(np.arange(n), 2)
        order = np.argsort(theta, kind="stable")
        theta, jaw, edges = theta[order], jaw[order], edges[order]
        group = np.concatenate([[0], np.cumsum(np.diff(theta) > ANGLE_TOL)])
        K = int(group[-1]) + 1
        first = np.concatenate([[0], np.flatnonzero(np.diff(group)) + 1])
        self.theta_E = theta[first]
        self.lower_edge = np.full(K, -1, dtype=int)
        self.upper_edge = np.full(K, -1, dtype=int)
        self.lower_edge[group[jaw == 0]] = edges[jaw == 0]
        self.upper_edge[group[jaw == 1]] = edges[jaw == 1]

    def _build_phases(self):
        V = self.hull
        L = _carry_forward(self.lower_edge)  # after [e, j] the contact on jaw j is vertex e
        U = _carry_forward(self.upper_edge)
        w = V[U] - V[L]
        self.L, self.U = L, U
        self.l = np.hypot(w[:, 0], w[:, 1])
        beta = wrap_angle(np.arctan2(w[:, 1], w[:, 0]) + self.theta_E)
        self.beta_start = np.clip(beta, 0.0, math.pi)
        self.dtheta = np.diff(np.append(self.theta_E, self.theta_E[0] + TWO_PI))
        dF = _chord(self.l, self.beta_start, self.dtheta)
        self.X_rev = float(dF.sum())
        G = np.concatenate([[0.0], np.cumsum(dF)[:-1]])
        # F(0): theta = 0 (= 2 pi) lies in the last phase, one period after the origin.
        G_2pi = G[-1] + _chord(self.l[-1], self.beta_start[-1], TWO_PI - self.theta_E[-1])
        self.F_E = G - (G_2pi - self.X_rev)

    def _build_extrema(self):
        cos_a = np.cos(self.beta_start)
        cos_b = np.cos(self.beta_start + self.dtheta)
        has_max = (cos_a > COS_TOL) & (cos_b < -COS_TOL)
        self.theta_M = (self.theta_E + math.pi / 2 - self.beta_start)[has_max]
        self.F_M = (self.F_E + self.l * cos_a)[has_max]
        stable = (cos_a > COS_TOL) & (np.roll(cos_b, 1) < -COS_TOL)
        self.state_E = np.flatnonzero(stable)
        self.theta_S = self.theta_E[self.state_E]
        self.F_S = self.F_E[self.state_E]
        self.m = len(self.state_E)
        if self.m == 0 or self.m != len(self.F_M) or self.m % 2:
            raise AssertionError(f"states and maxima must alternate: {self.m} states, {len(self.F_M)} maxima")
        # Sort maxima by F over one period starting at the first one; B(F_S[0]) = 0.
        order = np.argsort(self.F_M)
        self.F_M, self.theta_M = self.F_M[order], self.theta_M[order]
        self._c0 = int(self._count_maxima(self.F_S[:1])[0])
        if not np.array_equal(self.basin(self.F_S), np.arange(self.m)):
            raise AssertionError("each basin of d must hold exactly one state")

    # ----------------------------------------------------------------- the function F
    def _phase_of(self, theta, side="right"):
        theta = np.asarray(theta, dtype=float)
        q = np.floor((theta - self.theta_E[0]) / TWO_PI)
        r = theta - q * TWO_PI
        k = np.searchsorted(self.theta_E, r, side=side) - 1
        if side == "left":  # at a breakpoint, the phase that ends there
            q = np.where(k < 0, q - 1, q)
            r = np.where(k < 0, r + TWO_PI, r)
            k = np.where(k < 0, len(self.theta_E) - 1, k)
        return q, r, np.clip(k, 0, len(self.theta_E) - 1)

    def F(self, theta):
        """Translation F(theta) = integral of d from 0 to theta (part units), lifted to all reals."""
        q, r, k = self._phase_of(theta)
        return q * self.X_rev + self.F_E[k] + _chord(self.l[k], self.beta_start[k], r - self.theta_E[k])

    def F_inverse(self, X):
        """The orientation (rad, lifted) at which F equals X (part units)."""
        X = np.asarray(X, dtype=float)
        q = np.floor((X - self.F_E[0]) / self.X_rev)
        r = X - q * self.X_rev
        k = np.clip(np.searchsorted(self.F_E, r, side="right") - 1, 0, len(self.F_E) - 1)
        s = (r - self.F_E[k]) / self.l[k]
        ba = self.beta_start[k]
        # cos(beta) = cos(ba) - s, with 1 -/+ cos(beta) formed without cancellation.
        one_minus = np.maximum(2.0 * np.sin(ba / 2) ** 2 + s, 0.0)
        one_plus = np.maximum(2.0 * np.cos(ba / 2) ** 2 - s, 0.0)
        beta = np.arctan2(np.sqrt(one_minus * one_plus), 0.5 * (one_plus - one_minus))
        delta = np.clip(beta - ba, 0.0, self.dtheta[k])
        return self.theta_E[k] + delta + q * TWO_PI

    def jaw_distance(self, theta):
        """Jaw distance d(theta) (part units): max y - min y of the rotated hull."""
        q, r, k = self._phase_of(theta)
        return self.l[k] * np.sin(self.beta_start[k] + r - self.theta_E[k])

    # ----------------------------------------------------------------- basins and states
    def _count_maxima(self, X):
        X = np.asarray(X, dtype=float)
        q = np.floor((X - self.F_M[0]) / self.X_rev)
        return q.astype(np.int64) * self.m + np.searchsorted(self.F_M, X - q * self.X_rev, side="right")

    def basin(self, X):
        """Lifted state index of the basin that holds translation-coordinate X (F units).

        State s (0 <= s < m) has basin(F_S[s]) = s; the index grows by one at each maximum
        of d, so ``basin(F(theta) + x) - basin(F(theta))`` counts the maxima a roll by x
        crosses.  Take it modulo m for a state id.
        """
        return self._count_maxima(X) - self._c0

    def squeeze(self, theta):
        """State id (0..m-1) a squeeze takes orientation theta (rad) to."""
        return np.mod(self.basin(self.F(theta)), self.m)

    def roll_theta(self, theta, x):
        """Orientation (rad, lifted) after rolling from theta by translation x, before the squeeze."""
        return self.F_inverse(self.F(theta) + np.asarray(x, dtype=float))

    def roll_state(self, theta, x):
        """State id after a roll by x from theta, squeeze included."""
        return np.mod(self.basin(self.F(theta) + np.asarray(x, dtype=float)), self.m)

    def translation(self, theta0, theta1):
        """Translation x (part units) that rolls the part from theta0 to theta1 (lifted, rad)."""
        return self.F(theta1) - self.F(theta0)

    def thresholds(self, theta, lo, hi):
        """Thresholds of orientation theta with translation in [lo, hi] (sorted, part units).

        The k-th positive threshold is the translation that brings the part to the k-th
        maximum of d ahead of it; negative ones likewise behind it.
        """
        f = float(self.F(theta))
        q0 = math.floor((f + lo - self.F_M[0]) / self.X_rev)
        q1 = math.floor((f + hi - self.F_M[0]) / self.X_rev)
        t = (self.F_M[None, :] + self.X_rev * np.arange(q0, q1 + 1)[:, None]).ravel() - f
        return t[(t >= lo) & (t <= hi)]

    # ----------------------------------------------------------------- labels
    @cached_property
    def edge_orientation_label(self):
        """[e, j] of each edge orientation: the lower-jaw edge when one lies flat there."""
        return [(int(lo), 0) if lo >= 0 else (int(up), 1) for lo, up in zip(self.lower_edge, self.upper_edge)]

    @cached_property
    def state_label(self):
        """[e, j] of each state."""
        return [self.edge_orientation_label[k] for k in self.state_E]

    @cached_property
    def edge_orientation_base(self):
        """State id that a squeeze takes each edge orientation to."""
        return np.mod(self.basin(self.F_E), self.m)

    def contact_points(self, theta, direction=1):
        """Vertex indices (L, U) in contact at theta; at an edge orientation, those valid just past
        it in the roll direction (``direction`` > 0: theta increasing)."""
        _, _, k = self._phase_of(theta, side="right" if direction > 0 else "left")
        return self.L[k], self.U[k]


def _carry_forward(edge):
    """Edge index of the latest event at or before each position (cyclic); -1 marks no event."""
    idx = np.where(edge >= 0, np.arange(len(edge)), -1)
    last = np.maximum.accumulate(idx)
    last[last < 0] = np.flatnonzero(edge >= 0)[-1]  # before the first event: the last one, wrapped
    return edge[last]


def _chord(l, beta_a, delta):
    """l (cos(beta_a) - cos(beta_a + delta)), formed as 2 l sin(beta_a + delta/2) sin(delta/2)."""
    return 2.0 * l * np.sin(beta_a + 0.5 * delta) * np.sin(0.5 * delta)
