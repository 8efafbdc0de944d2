"""Where a part is after a roll without slip, contact changes included (paper Sec. III): its
orientation and placement between the jaws, as the paper's Fig. 5(b) draws it.

Jaw frame: the lower jaw is the line y = 0 (it follows compliantly, so only its height
changes) and never moves sideways; the upper jaw moves by -x (x > 0 moves it left).  Lengths
in part units, angles in rad.
"""
import math

import numpy as np

from squeezeroll.models.mechanics import rotation


def roll_pose(mech, theta0, x):
    """Pose after rolling by x from theta0 without slip: (theta1, t, p_upper_mark).

    Within a contact phase the lower contact vertex keeps its place on the lower jaw; when an
    edge lies flat on the lower jaw the contact passes to the edge's other end.  ``t`` places
    the part: vertex v is at R(theta1) v + t.  p_upper_mark: (2,) the point of the upper jaw that
    touched the part at the start, moved by -x, at the upper jaw's height after the roll
    (d(theta1) above the lower jaw).
    """
    theta1 = float(mech.roll_theta(theta0, x))
    sign = 1 if x > 0 else -1
    V = mech.hull
    L, U = mech.contact_points(theta0, sign)
    p_L = np.zeros(2)
    t0 = p_L - rotation(theta0) @ V[L]
    mark = rotation(theta0) @ V[U] + t0
    lo, hi = sorted((theta0, theta1))
    q = np.arange(math.floor((lo - mech.edge_theta[0]) / (2 * math.pi)) - 1,
                  math.ceil((hi - mech.edge_theta[0]) / (2 * math.pi)) + 2)
    lifted = (mech.edge_theta[None, :] + 2 * math.pi * q[:, None]).ravel()
    crossings = np.sort(lifted[(lifted > lo + 1e-12) & (lifted < hi - 1e-12)])
    for th in (crossings if sign > 0 else crossings[::-1]):
        L_new, _ = mech.contact_points(th, sign)
        if L_new != L:
            p_L = p_L + rotation(th) @ (V[L_new] - V[L])
            p_L[1] = 0.0
            L = L_new
    t = p_L - rotation(theta1) @ V[L]
    top = float(((rotation(theta1) @ V.T).T + t)[:, 1].max())
    return theta1, t, np.array([mark[0] - x, top])
