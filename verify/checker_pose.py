"""The checker's final test of a tolerance class (verify/checker.py ``Bands.replay``): that every
point of every final zone lies in the pose of a state of the final class, decided point by point
on the unwrapped angle, in balls.  Like the checker, it imports only the standard library and
python-flint.

State s's pose is the open arc of half-width L_s around theta_s (L_s: half the angle on the circle
to the nearest other state); a member resting inside it is nearer s than any other state.  A zone
[lo, hi] (rad, lifted, lo <= hi) is in s's pose when, for one whole number of turns k,

    theta_s + 2 pi k - L_s < lo   and   hi < theta_s + 2 pi k + L_s,

both proven: then every point p of the zone has |p - theta_s - 2 pi k| < L_s.  Nothing about the
zone's shape is assumed: a zone 2 L_s wide or wider, one that wraps round the circle, or one that
holds another state (at least 2 L_s from s) is in no pose.  A member ends at most
max(hi - theta_s - 2 pi k, theta_s + 2 pi k - lo) from s.
"""
import functools
import math

from flint import arb


def _two_pi():
    return 2 * arb.pi()  # (at the precision the checker sets, not the one at import)


def circle_gap(a, b):
    """The angle (rad, a ball) on the circle between orientations a and b (balls in [0, 2 pi))."""
    d = abs(a - b)
    return d.min(_two_pi() - d)


def pose_limits(theta):
    """Per state, L_s (rad, a ball): half the least angle on the circle from theta[s] to another
    state (``theta``: the states' orientations, balls in [0, 2 pi))."""
    return [functools.reduce(arb.min, [circle_gap(t, u) for j, u in enumerate(theta) if j != s]) / 2
            for s, t in enumerate(theta)]


def in_pose(lo, hi, centre, limit):
    """The largest distance (rad, a ball) from ``centre`` (lifted by the turn that holds the zone) to
    a point of [lo, hi], when every point of it is proven within ``limit`` of ``centre`` on the
    circle; else None."""
    turn = _two_pi()
    k0 = math.floor(float(((lo - centre + limit) / turn).mid()))
    for k in (k0 - 1, k0, k0 + 1):  # (the turn is chosen on midpoints; each is proven or not)
        c = centre + k * turn
        if c - limit < lo and hi < c + limit:
            return (hi - c).max(c - lo)
    return None


def final_pose(zones, theta, final):
    """The largest distance (rad, a ball) from a point of the final ``zones`` [(lo, hi), ...] (balls,
    rad, lifted) to the final class ``final`` (state indices into ``theta``, the states'
    orientations in [0, 2 pi)), each zone proven inside the pose of one state of it; None when
    some zone is not."""
    limits = pose_limits(theta)
    width = arb(0)
    for lo, hi in zones:
        far = [d for d in (in_pose(lo, hi, theta[s], limits[s]) for s in final) if d is not None]
        if not far:
            return None
        width = width.max(far[0])  # (the poses of two states do not meet: at most one holds the zone)
    return width
