"""The paper's linear plan (Sec. IV): one roll distance, repeated.

Let t1(s) be the smallest translation that takes state s to its neighbour (its first
positive threshold).  With x strictly between the second largest and the largest t1 (over
the classes), every class but the one with the largest t1 moves at least one class forward
per roll and none passes it, so after the squeeze and ``mq - 1`` rolls everything is there.
Computing it is O(m log m) for m = num_states; it needs the largest t1 to be unique among the classes.
"""
import numpy as np

from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.rollsets import margin_to_thresholds


def first_thresholds_of_states(mech):
    """(num_states,) smallest positive threshold of each state (part units)."""
    j = np.searchsorted(mech.max_F, mech.state_F, side="right")
    nxt = np.where(j < mech.num_states, mech.max_F[np.minimum(j, mech.num_states - 1)], mech.max_F[0] + mech.X_rev)
    return nxt - mech.state_F


def linear_roll(problem):
    """(x, margin, rolls): the repeated translation, its jaw-error margin and the roll count."""
    mech, mq = problem.mech, problem.num_classes
    if mq == 1:
        return None, None, 0
    t1 = first_thresholds_of_states(mech)[:mq]
    order = np.argsort(t1)
    t_max, t_second = t1[order[-1]], t1[order[-2]]
    if not t_max - t_second > 1e-12 * mech.X_rev:
        raise SqueezeRollError(
            f"{problem.name}: the paper's linear plan needs one class with the largest first threshold; "
            f"{int(np.sum(t1 >= t_max - 1e-12 * mech.X_rev))} classes tie at {t_max:.6g}.")
    x = 0.5 * (t_max + t_second)
    if x > problem.stroke:
        raise SqueezeRollError(f"{problem.name}: the linear plan rolls by {x:.6g}, beyond the stroke "
                               f"{problem.stroke:.6g}.")
    # Every set the plan meets is a subset of all states, whose thresholds bound the margin.
    margin = float(margin_to_thresholds(mech, mech.state_F, [x])[0])
    return float(x), margin, mq - 1
