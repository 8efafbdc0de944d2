"""The evidence a certificate carries so that a separate checker (verify/checker.py) can re-derive
every claim from the hull's vertices alone (``Certificate.evidence``, README "The checker").

All lengths are translations along the roll in part units and are differences of F values
(``F`` values), so they do not depend on where F is measured from:

- ``states``: the [edge, jaw] of each state, by id; ``basins``: for each state, the translation
  from it back to the maximum of d below its basin and on to the one above (negative, positive);
  together the basins cover the circle, which is what the grasp squeeze relies on.
- per operation: a squeeze, or a roll by ``x`` with, for each orientation it may start from
  (the edge orientations' labels for a first roll of an ``edges`` plan, else state ids), the
  contact phases it passes as (lower, upper) hull vertex pairs in order, the thresholds of that
  orientation on both sides of x (``cell``), and the state it ends in after the squeeze.
- ``goal_states``: the class the final set must be.
- ``min_well_depth``: wells shallower than this were planned as unreliable (models/wells.py);
  the sets then hold the neighbours a squeeze may end in instead.
- ``loads``: the part's thickness (part units), density (kg/m^3), metres per part unit and
  outline (per ring, the indices of its vertices with the material to the left: holes run
  clockwise): the mass gravity pulls and where, for the need under gravity and adhesion over
  each whole roll phase.
"""
from squeezeroll.models.rollsets import gaps_to_maxima, threshold_gaps
from squeezeroll.models.units import metres_per
from squeezeroll.verify.roll_friction import roll_pieces


def orientations_before(mech, plan, rep, i):
    """(labels, F values, thetas) of the distinct orientations the replay has before operation
    i: every edge orientation ([e, j] labels) before a first roll of an ``edges`` plan, else the
    states (ids) of the set before; None before a first roll of an ``any`` plan (unknown)."""
    if i == 0:
        if plan.start != "edges":
            return None
        return [list(lab) for lab in mech.edge_orientation_label], mech.edge_F, mech.edge_theta
    states = rep.sets[i - 1]
    return [int(s) for s in states], mech.state_F[states], mech.state_theta[states]

SCHEMA_ID = "squeezeroll.evidence/1"


def plan_evidence(mech, plan, rep, goal_states):
    """The evidence dict of ``plan`` (planner.plan.Plan) replayed as ``rep`` (planner.replay.Replay)."""
    below, above = gaps_to_maxima(mech, mech.state_F)  # from each state to the maxima around it
    ops = []
    for i, op in enumerate(plan.operations):
        if op.kind == "squeeze":
            ops.append({"op": "squeeze"})
            continue
        entry = {"op": "roll", "x": op.x, "from": []}
        before = orientations_before(mech, plan, rep, i)
        for label, F_value, theta in zip(*before) if before else ():
            lo, hi = threshold_gaps(mech, [F_value], [op.x])
            pieces = roll_pieces(mech, float(theta), op.x)
            entry["from"].append({
                "from": label, "phases": [[int(mech.lower_vertex[p.k]), int(mech.upper_vertex[p.k])] for p in pieces],
                "cell": [op.x - float(lo[0]), op.x + float(hi[0])],
                "end_state": int(mech.roll_state(float(theta), op.x))})
        ops.append(entry)
    return {
        "schema": SCHEMA_ID,
        "states": [list(lab) for lab in mech.state_label],
        "basins": [[-float(b), float(a)] for b, a in zip(below, above)],
        "operations": ops,
        "goal_states": list(goal_states),
        "min_well_depth": plan.min_well_depth,
        # what gravity acts on: a uniform prism of the part's outline (models/drake/prism.py), for the checker
        "loads": {"thickness": float(plan.part.thickness), "density_kg_m3": float(plan.part.density_kg_m3),
                  "length_unit_m": metres_per(plan.part.units),
                  "outline": [[int(i) for i in ring] for ring in plan.part.rings]},
    }

