"""Potential wells of the states, and where a compliant squeeze may end near a shallow one.

The depth of state s's well is the jaw distance at the lower of the two maxima of d around it
less the jaw distance at s (part units): the height the part must climb to leave it.  A real,
compliant squeeze can overshoot a shallow well.  With a required depth H, a squeeze that ends
in a state whose well is shallower than H may end there or in a neighbour, and from a shallow
neighbour on to the next one: the outcome is the run of states from the first deep state on
the left to the first deep state on the right, the landing state included.  A squeeze ending in
a deep state stays there.
"""
import numpy as np

from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.numbers import fmt
from squeezeroll.models.rollsets import gaps_to_maxima


def well_depths(mech):
    """(num_states,) depth of each state's well, part units."""
    below, above = gaps_to_maxima(mech, mech.state_F)
    d_lo = mech.jaw_distance(mech.F_inverse(mech.state_F - below))
    d_hi = mech.jaw_distance(mech.F_inverse(mech.state_F + above))
    return np.minimum(d_lo, d_hi) - mech.jaw_distance(mech.state_theta)


def squeeze_spread(mech, min_well_depth, num_classes):
    """(left, right): (num_classes,) int arrays, how many states below / above class c (state c) a squeeze
    that ends there may end instead, when wells shallower than ``min_well_depth`` (part units) are
    unreliable; None when no well is that shallow."""
    depth = well_depths(mech)
    shallow = depth < min_well_depth
    if not shallow.any():
        return None
    if shallow.all():
        raise SqueezeRollError(f"min_well_depth: every state's well is shallower than {min_well_depth:g} "
                               f"(the deepest is {depth.max():.4g}, part units); nothing is reliable.")
    m = mech.num_states

    def run(c, step):  # states passed from c in one direction up to the first deep one
        k = 1
        while shallow[(c + step * k) % m]:
            k += 1
        return k
    left = np.array([run(c, -1) if shallow[c] else 0 for c in range(num_classes)], dtype=int)
    right = np.array([run(c, +1) if shallow[c] else 0 for c in range(num_classes)], dtype=int)
    return left, right


def shallowest_well(mech, sets, min_well_depth=0.0):
    """(state, depth part units) of the shallowest well a plan relies on: among the states its
    sets (lists of state ids) pass through, those not planned as unreliable (shallower than
    ``min_well_depth``); every state when the sets are empty."""
    depth = well_depths(mech)
    used = sorted({s for st in sets for s in st} or set(range(mech.num_states)))
    used = [s for s in used if depth[s] >= min_well_depth] or used
    s = min(used, key=lambda t: depth[t])
    return int(s), float(depth[s])


#: A well shallower than this fraction of the part's diameter (its largest jaw distance) is
#: shallow: about what a real contact's compliance and a position loop's error are, so a real
#: squeeze may leave it (reports/simulation_agreement.md measures the simulated contact's).
SHALLOW_WELL_FRACTION = 1e-3


def relied_well(mech, sets, min_well_depth=0.0):
    """The shallowest well a plan relies on (shallowest_well) as data: state, label [e, j],
    shallowest_depth (part units), relative_to_diameter, min_well_depth, depths (every state's,
    part units) and shallow (shallower than SHALLOW_WELL_FRACTION of the diameter)."""
    depth = well_depths(mech)
    s, _ = shallowest_well(mech, sets, min_well_depth)
    diameter = float(mech.jaw_distance(mech.max_theta).max())
    relative = float(depth[s]) / diameter
    return {"shallowest_depth": float(depth[s]), "state": int(s), "label": list(mech.state_label[s]),
            "relative_to_diameter": relative, "min_well_depth": min_well_depth,
            "depths": [float(d) for d in depth], "shallow": relative < SHALLOW_WELL_FRACTION}


def shallow_well_warning(well, units):
    """One line on a shallow well a plan relies on (``well``: relied_well's dict), or None when
    the well is not shallow."""
    if not well.get("shallow"):
        return None
    e, j = well["label"]
    return (f"relies on a shallow well: state {well['state']} [{e}, {j}] is {fmt(well['shallowest_depth'], 2)} "
            f"{units} deep ({fmt(100 * well['relative_to_diameter'], 2)} % of the diameter), so a real squeeze may "
            "leave it (plan --min-well-depth plans around it)")
