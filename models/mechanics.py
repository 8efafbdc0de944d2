"""The jaw-distance function of a hull and its exact structure (paper Sec. III, docs/conventions.md).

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

from squeezeroll.models.errors import DegenerateMechanics

TWO_PI = 2.0 * math.pi
#: Edge orientations closer than this (rad) are one orientation.
ANGLE_TOL = 1e-9
#: |cos(beta)| at or below this counts as a vertical contact line.
COS_TOL = 1e-9


def wrap_angle(a):
    """Angle(s) a (rad) wrapped to [-pi, pi): the signed difference of two orientations."""
    return np.mod(np.asarray(a, dtype=float) + math.pi, TWO_PI) - math.pi


def rotation(theta):
    """R(theta): the (2, 2) rotation by theta (rad); a vertex p_PV of a part turned by theta
    is at R(theta) @ p_PV in the jaw frame (before its translation)."""
    c, s = math.cos(theta), math.sin(theta)
    return np.array([[c, -s], [s, c]])


class Mechanics:
    """Exact squeeze/roll mechanics of one convex hull.

    hull: (n, 2) array, part units, part frame, counter-clockwise (docs/conventions.md order).
    upper_tilt_rad: the upper jaw's face turned by this angle (counter-clockwise positive,
    docs/conventions.md "Jaw tilt"); 0 for parallel jaws.  The upper contact is then the vertex
    furthest along the face's normal, an edge lies flat on it at ``pi + tilt - phi_e``, and ``d``
    is the vertical extent of the contact line: a roll still obeys ``dx = d dtheta`` (no slip at
    both contacts) and a squeeze ends at a local minimum of that ``d`` (the frictionless-grasp model
    for a small tilt).  A tilted part has no pi twins, so its number of states may be odd.

    Arrays over edge orientations (index k, sorted by theta in [0, 2 pi)):
      edge_theta (rad), lower_edge / upper_edge (edge index flat on jaw 0 / 1, or -1),
      edge_F (translation from theta = 0, part units).
    Arrays over contact phases (phase k runs from edge orientation k to k+1):
      lower_vertex, upper_vertex (vertex indices), contact_length (part units), beta_start,
      dtheta (rad).
    States (stable edge orientations, index s sorted by theta): state_edge (edge-orientation
    index), state_theta, state_F; num_states of them.  Maxima of d: max_theta, max_F (sorted, one period).
    """

    def __init__(self, hull, upper_tilt_rad=0.0):
        self.hull = np.asarray(hull, dtype=float)
        self.upper_tilt_rad = float(upper_tilt_rad)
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
        theta = np.concatenate([np.mod(-phi, TWO_PI), np.mod(math.pi + self.upper_tilt_rad - phi, TWO_PI)])
        theta[theta >= TWO_PI - ANGLE_TOL] = 0.0
        jaw = np.repeat([0, 1], n)
        edges = np.tile(np.arange(n), 2)
        order = np.argsort(theta, kind="stable")
        theta, jaw, edges = theta[order], jaw[order], edges[order]
        group = np.concatenate([[0], np.cumsum(np.diff(theta) > ANGLE_TOL)])
        K = int(group[-1]) + 1
        first = np.concatenate([[0], np.flatnonzero(np.diff(group)) + 1])
        self.edge_theta = theta[first]
        self.lower_edge = np.full(K, -1, dtype=int)
        self.upper_edge = np.full(K, -1, dtype=int)
        self.lower_edge[group[jaw == 0]] = edges[jaw == 0]
        self.upper_edge[group[jaw == 1]] = edges[jaw == 1]

    def _build_phases(self):
        V = self.hull
        L = _carry_forward(self.lower_edge)  # after [e, j] the contact on jaw j is vertex e
        U = _carry_forward(self.upper_edge)
        w = V[U] - V[L]
        self.lower_vertex, self.upper_vertex = L, U
        self.contact_length = np.hypot(w[:, 0], w[:, 1])
        beta = wrap_angle(np.arctan2(w[:, 1], w[:, 0]) + self.edge_theta)
        self.beta_start = np.clip(beta, 0.0, math.pi)
        self.dtheta = np.diff(np.append(self.edge_theta, self.edge_theta[0] + TWO_PI))
        dF = _chord(self.contact_length, self.beta_start, self.dtheta)
        self.X_rev = float(dF.sum())
        G = np.concatenate([[0.0], np.cumsum(dF)[:-1]])
        # F(0): theta = 0 (= 2 pi) lies in the last phase, one period after the origin.
        G_2pi = G[-1] + _chord(self.contact_length[-1], self.beta_start[-1], TWO_PI - self.edge_theta[-1])
        self.edge_F = G - (G_2pi - self.X_rev)

    def _build_extrema(self):
        cos_a = np.cos(self.beta_start)
        cos_b = np.cos(self.beta_start + self.dtheta)
        has_max = (cos_a > COS_TOL) & (cos_b < -COS_TOL)
        self.max_theta = (self.edge_theta + math.pi / 2 - self.beta_start)[has_max]
        self.max_F = (self.edge_F + self.contact_length * cos_a)[has_max]
        stable = (cos_a > COS_TOL) & (np.roll(cos_b, 1) < -COS_TOL)
        self.state_edge = np.flatnonzero(stable)
        self.state_theta = self.edge_theta[self.state_edge]
        self.state_F = self.edge_F[self.state_edge]
        self.num_states = len(self.state_edge)
        if self.num_states == 0 or self.num_states != len(self.max_F) or (self.num_states % 2 and not self.upper_tilt_rad):
            raise DegenerateMechanics(f"the hull is too close to degenerate: its states and the maxima of d must "
                                      f"alternate; {self.num_states} states, {len(self.max_F)} maxima")
        # Sort maxima by F over one period starting at the first one; B(state_F[0]) = 0.
        order = np.argsort(self.max_F)
        self.max_F, self.max_theta = self.max_F[order], self.max_theta[order]
        self._c0 = int(self._count_maxima(self.state_F[:1])[0])
        if not np.array_equal(self.basin(self.state_F), np.arange(self.num_states)):
            raise DegenerateMechanics("the hull is too close to degenerate: each basin of d must hold exactly one state")

    # ----------------------------------------------------------------- the function F
    def phase_of(self, theta, side="right"):
        """(turns q, theta - 2 pi q, contact phase k) of orientation(s) theta (rad): phase k runs from
        edge_theta[k] to the next; at a phase boundary ``side`` "right" gives the phase that starts
        there, "left" the one that ends there."""
        theta = np.asarray(theta, dtype=float)
        q = np.floor((theta - self.edge_theta[0]) / TWO_PI)
        r = theta - q * TWO_PI
        k = np.searchsorted(self.edge_theta, r, side=side) - 1
        if side == "left":  # at a breakpoint, the phase that ends there
            q = np.where(k < 0, q - 1, q)
            r = np.where(k < 0, r + TWO_PI, r)
            k = np.where(k < 0, len(self.edge_theta) - 1, k)
        return q, r, np.clip(k, 0, len(self.edge_theta) - 1)

    def F(self, theta):
        """Translation F(theta) = integral of d from 0 to theta (part units), lifted to all reals."""
        q, r, k = self.phase_of(theta)
        return q * self.X_rev + self.edge_F[k] + _chord(self.contact_length[k], self.beta_start[k], r - self.edge_theta[k])

    def F_inverse(self, X):
        """The orientation (rad, lifted) at which F equals X (part units)."""
        X = np.asarray(X, dtype=float)
        q = np.floor((X - self.edge_F[0]) / self.X_rev)
        r = X - q * self.X_rev
        k = np.clip(np.searchsorted(self.edge_F, r, side="right") - 1, 0, len(self.edge_F) - 1)
        s = (r - self.edge_F[k]) / self.contact_length[k]
        ba = self.beta_start[k]
        # cos(beta) = cos(ba) - s, with 1 -/+ cos(beta) formed without cancellation.
        one_minus = np.maximum(2.0 * np.sin(ba / 2) ** 2 + s, 0.0)
        one_plus = np.maximum(2.0 * np.cos(ba / 2) ** 2 - s, 0.0)
        beta = np.arctan2(np.sqrt(one_minus * one_plus), 0.5 * (one_plus - one_minus))
        delta = np.clip(beta - ba, 0.0, self.dtheta[k])
        return self.edge_theta[k] + delta + q * TWO_PI

    def jaw_distance(self, theta):
        """Jaw distance d(theta) (part units): max y - min y of the rotated hull."""
        q, r, k = self.phase_of(theta)
        return self.contact_length[k] * np.sin(self.beta_start[k] + r - self.edge_theta[k])

    # ----------------------------------------------------------------- basins and states
    def _count_maxima(self, X):
        X = np.asarray(X, dtype=float)
        q = np.floor((X - self.max_F[0]) / self.X_rev)
        return q.astype(np.int64) * self.num_states + np.searchsorted(self.max_F, X - q * self.X_rev, side="right")

    def basin(self, X):
        """Lifted state index of the basin that holds translation-coordinate X (F units).

        State s (0 <= s < num_states) has basin(state_F[s]) = s; the index grows by one at each maximum
        of d, so ``basin(F(theta) + x) - basin(F(theta))`` counts the maxima a roll by x
        crosses.  Take it modulo num_states for a state id.
        """
        return self._count_maxima(X) - self._c0

    def basin_theta(self, b):
        """Orientation (rad, lifted) of the state of lifted basin index ``b`` (basin)."""
        b = np.asarray(b)
        return self.state_theta[np.mod(b, self.num_states)] + TWO_PI * np.floor_divide(b, self.num_states)

    def squeeze_theta(self, theta):
        """Orientation (rad) of the state a squeeze takes ``theta`` to, lifted to the same turn
        (basin(F(theta + 2 pi)) = basin(F(theta)) + num_states)."""
        return self.basin_theta(self.basin(self.F(theta)))

    def roll_squeeze_theta(self, theta, x):
        """Orientation (rad, lifted to theta's turn) of the state a roll by x from ``theta`` ends in,
        its squeeze included: the paper's roll function r_x(theta), lifted."""
        return self.basin_theta(self.basin(self.F(theta) + np.asarray(x, dtype=float)))

    def squeeze(self, theta):
        """State id (0..num_states-1) a squeeze takes orientation theta (rad) to."""
        return np.mod(self.basin(self.F(theta)), self.num_states)

    def roll_theta(self, theta, x):
        """Orientation (rad, lifted) after rolling from theta by translation x, before the squeeze."""
        return self.F_inverse(self.F(theta) + np.asarray(x, dtype=float))

    def roll_state(self, theta, x):
        """State id after a roll by x from theta, squeeze included."""
        return np.mod(self.basin(self.F(theta) + np.asarray(x, dtype=float)), self.num_states)

    def translation(self, theta0, theta1):
        """Translation x (part units) that rolls the part from theta0 to theta1 (lifted, rad)."""
        return self.F(theta1) - self.F(theta0)

    def thresholds(self, theta, lo, hi):
        """Thresholds of orientation theta with translation in [lo, hi] (sorted, part units).

        The k-th positive threshold is the translation that brings the part to the k-th
        maximum of d ahead of it; negative ones likewise behind it.
        """
        f = float(self.F(theta))
        q0 = math.floor((f + lo - self.max_F[0]) / self.X_rev)
        q1 = math.floor((f + hi - self.max_F[0]) / self.X_rev)
        t = (self.max_F[None, :] + self.X_rev * np.arange(q0, q1 + 1)[:, None]).ravel() - f
        return t[(t >= lo) & (t <= hi)]

    # ----------------------------------------------------------------- labels
    @cached_property
    def edge_orientation_label(self):
        """[e, j] of each edge orientation: the lower-jaw edge when one lies flat there."""
        return [(int(lo), 0) if lo >= 0 else (int(up), 1) for lo, up in zip(self.lower_edge, self.upper_edge)]

    @cached_property
    def state_label(self):
        """[e, j] of each state."""
        return [self.edge_orientation_label[k] for k in self.state_edge]

    @cached_property
    def edge_orientation_base(self):
        """State id that a squeeze takes each edge orientation to."""
        return np.mod(self.basin(self.edge_F), self.num_states)

    def contact_points(self, theta, direction=1):
        """Vertex indices (L, U) in contact at theta; at an edge orientation, those valid just past
        it in the roll direction (``direction`` > 0: theta increasing)."""
        _, _, k = self.phase_of(theta, side="right" if direction > 0 else "left")
        return self.lower_vertex[k], self.upper_vertex[k]


def _carry_forward(edge):
    """Edge index of the latest event at or before each position (cyclic); -1 marks no event."""
    idx = np.where(edge >= 0, np.arange(len(edge)), -1)
    last = np.maximum.accumulate(idx)
    last[last < 0] = np.flatnonzero(edge >= 0)[-1]  # before the first event: the last one, wrapped
    return edge[last]


def _chord(l, beta_a, delta):
    """l (cos(beta_a) - cos(beta_a + delta)), formed as 2 l sin(beta_a + delta/2) sin(delta/2)."""
    return 2.0 * l * np.sin(beta_a + 0.5 * delta) * np.sin(0.5 * delta)
