"""Closed-form friction of rolls, vectorised (docs/conventions.md, "Friction").

With only the two contact forces acting, a roll from F value F_start (F units) by x needs
``max |cot(beta)|`` over the motion, and |cot(beta)| is largest at phase ends.  So the need
is the largest of: the start (contacts valid just past F_start in the roll direction), the end,
and both sides of every edge orientation strictly inside the motion.  The last term is a
range maximum, answered in O(1) per roll by a sparse table over the lifted edge
orientations.  The Drake contact-wrench program (contact_wrench.py) is the reference; this
is what the planner's friction objective evaluates thousands of times.
"""
import numpy as np

from squeezeroll.models.mechanics import wrap_angle

#: A start or end closer than this fraction of X_rev to an edge orientation is at it.
TOUCH_REL = 1e-12


def _abs_cot(beta):
    return np.abs(np.cos(beta) / np.sin(beta))


class FrictionTable:
    """Closed-form friction needs of rolls for one Mechanics."""

    def __init__(self, mech):
        self.mech = mech
        K = len(mech.edge_theta)
        self.K = K
        end_beta = mech.beta_start + mech.dtheta
        # Both sides of edge orientation k: the end of phase k-1 and the start of phase k.
        self.side_before = _abs_cot(np.roll(end_beta, 1))
        self.side_after = _abs_cot(mech.beta_start)
        both = np.maximum(self.side_before, self.side_after)
        levels = [np.concatenate([both, both, both])]
        while 2 ** len(levels) <= 3 * K:
            prev, h = levels[-1], 2 ** (len(levels) - 1)
            levels.append(np.maximum(prev[:-h], prev[h:]))
        self.levels = levels
        self.global_max = float(both.max())

    def _range_max(self, i0, i1):
        """max of both-sides values over lifted edge-orientation indices i0..i1 (inclusive);
        0 where the range is empty."""
        n = i1 - i0 + 1
        out = np.zeros(np.shape(i0))
        full = n >= self.K
        part = (n > 0) & ~full
        out[full] = self.global_max
        if part.any():
            a = np.mod(i0[part], self.K)
            b = a + n[part] - 1
            lev = np.floor(np.log2(n[part])).astype(int)
            for L in np.unique(lev):
                sel = lev == L
                t = self.levels[L]
                out_part = np.maximum(t[a[sel]], t[b[sel] - 2 ** L + 1])
                idx = np.flatnonzero(part)[sel]
                out[idx] = out_part
        return out

    def need(self, F_start, x):
        """Friction coefficient each roll needs: F_start (P,) start F values (F units), x (C,)
        translations (part units).  Returns (C, P); a zero translation needs 0."""
        mech = self.mech
        F_start = np.asarray(F_start, dtype=float)[None, :]
        x = np.asarray(x, dtype=float)[:, None]
        X1 = F_start + x
        theta0 = mech.F_inverse(np.broadcast_to(F_start, X1.shape))
        theta1 = mech.F_inverse(X1)
        fwd = x > 0
        # Edge orientations strictly inside the motion (by more than the round-off of a
        # F value recomputed from its angle), as a range of lifted indices.
        tol = TOUCH_REL * mech.X_rev
        a, b = np.minimum(F_start, X1) + tol, np.maximum(F_start, X1) - tol
        lo = _lifted_index(mech, a, "right")
        hi = _lifted_index(mech, b, "left") - 1
        inner = self._range_max(lo.ravel(), hi.ravel()).reshape(X1.shape)
        step = np.where(fwd, tol, -tol)  # into the motion from each end
        start = self._beta_in_phase_of(F_start + step, theta0)
        end = self._beta_in_phase_of(X1 - step, theta1)
        out = np.maximum(np.maximum(_abs_cot(start), _abs_cot(end)), inner)
        return np.where(x == 0, 0.0, out)

    def _beta_in_phase_of(self, X, theta):
        """beta (rad) at orientation theta, in the contact phase that holds the F value X (F
        units) -- the side of an edge orientation is decided in F, free of angle round-off."""
        mech = self.mech
        q = np.floor((X - mech.edge_F[0]) / mech.X_rev)
        k = np.clip(np.searchsorted(mech.edge_F, X - q * mech.X_rev, side="right") - 1, 0, self.K - 1)
        offset = wrap_angle(theta - mech.edge_theta[k])
        return mech.beta_start[k] + offset


def _lifted_index(mech, X, side):
    """Number of lifted edge orientations (index j at edge_F[j mod K] + (j div K) X_rev, counted
    from the origin's period) below X (side='left') or at or below X (side='right')."""
    K = len(mech.edge_F)
    q = np.floor((X - mech.edge_F[0]) / mech.X_rev)
    r = X - q * mech.X_rev
    return (q * K).astype(np.int64) + np.searchsorted(mech.edge_F, r, side=side)
