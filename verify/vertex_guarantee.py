"""The guaranteed vertex tolerance of a plan: a proof, not samples (models/sensitivity.py).

``vertex_tolerance_guaranteed`` D: every convex part whose hull vertex i lies within D (part
units) of nominal hull vertex i, for all i at once, is taken by the plan from every start of its
convention into the same labelled final set, also when every roll's translation is off by up to
the jaw error e; a final state on one of two nearly parallel edges (or on the two edges of a nearly
flat vertex) may rest on either, which ``equivalent`` lists with the angle between them.  Assumes the paper's quasi-static model (rigid convex hull, no slip) and vertex
errors in the plane.  D is the smallest safe D over the part's order and stability events and the
threshold events of every roll from every orientation the replay puts before it; the weakest one
is named.  ``tradeoff`` gives D(e) from e = 0 up to the plan's jaw-error margin (where D = 0).
"""
from dataclasses import dataclass, field

import numpy as np

from squeezeroll.models.sensitivity import Event, VertexSensitivity
from squeezeroll.verify.evidence import orientations_before

#: Jaw errors at which the trade-off curve D(e) is evaluated, as fractions of the margin.
TRADEOFF_FRACTIONS = tuple(np.linspace(0.0, 1.0, 41))


@dataclass(frozen=True)
class VertexGuarantee:
    """vertex_tolerance: guaranteed D (part units) at jaw error ``jaw_error`` (part units).
    weakest: the Event that bounds it.  tradeoff: ((e, D(e)), ...), part units.  equivalent:
    ((label, label, angle rad), ...) final states that may rest on either of two edges within
    that angle of each other (the same pose to within it) for some part of the family.  events:
    every critical event at ``jaw_error`` (what the adversarial search pushes against)."""
    jaw_error: float
    vertex_tolerance: float
    weakest: Event
    tradeoff: tuple
    equivalent: tuple = ()
    events: tuple = field(default=(), repr=False, compare=False)

    def to_dict(self):
        w = self.weakest
        return {"vertex_tolerance_guaranteed": self.vertex_tolerance, "jaw_error": self.jaw_error,
                "method": "proof (closed-form bounds per critical event, models/sensitivity.py)",
                "weakest_event": {"kind": w.kind, "text": w.text, "vertices": list(w.vertices),
                                  "operation": w.operation, "safe_D": w.safe_D, "gap": w.gap},
                "tradeoff": [{"jaw_error": e, "vertex_tolerance": d} for e, d in self.tradeoff],
                "equivalent_final_states": [{"labels": [list(a), list(b)], "angle_rad": g}
                                            for a, b, g in self.equivalent]}


def plan_events(mech, plan, rep, jaw_error=0.0, sens=None):
    """Every critical event of ``plan`` replayed as ``rep``, at jaw error ``jaw_error``."""
    sens = sens or VertexSensitivity(mech)
    final = [mech.state_label[s] for s in (rep.final_states or [])]
    events = list(sens.structure_events(unstable_starts=plan.start == "edges", final_labels=final))
    for i, op in enumerate(plan.operations):
        if op.kind != "roll":
            continue
        before = orientations_before(mech, plan, rep, i)
        if before is None:  # a first roll of an `any` plan: the orientation is unknown
            events.append(Event("threshold", 0.0, 0.0, (), f"operation {i + 1} rolls an orientation that is "
                                "not known (no grasp squeeze first)", operation=i + 1))
            continue
        labels, X, _ = before
        safe, below, above, k_o = sens.threshold_safe(np.asarray(X), op.x, jaw_error)
        for p, label in enumerate(labels):
            side = below if below["safe"][p] <= above["safe"][p] else above
            L, U = sens.maximum_contacts(int(side["maximum"][p]))
            e = int(sens.flat_edge[k_o[p]])
            where = f"[{label[0]}, {label[1]}]" if isinstance(label, list) else f"state {label}"
            events.append(Event(
                "threshold", float(safe[p]), float(side["gap"][p]),
                tuple(sorted({e, (e + 1) % sens.n, L, U})),
                f"roll at operation {i + 1} (x = {op.x:.6g}) from {where}: the threshold where contact line "
                f"{L}-{U} stands vertical is {side['gap'][p]:.4g} away", operation=i + 1,
                key=("threshold", mech.edge_orientation_label[k_o[p]], op.x,
                     "below" if side is below else "above")))
    return events


def vertex_guarantee(mech, plan, rep, jaw_error=0.0):
    """The VertexGuarantee of ``plan`` (it must orient: see certify.py) at ``jaw_error``."""
    sens = VertexSensitivity(mech)
    events = plan_events(mech, plan, rep, jaw_error, sens)
    weakest = min(events, key=lambda ev: ev.safe_D)
    margin = rep.jaw_error_margin
    tradeoff = []
    if margin is not None:
        e = np.array(TRADEOFF_FRACTIONS) * margin
        D_e = np.full(len(e), min(ev.safe_D for ev in events if ev.kind != "threshold"))
        for i, op in enumerate(plan.operations):
            before = orientations_before(mech, plan, rep, i) if op.kind == "roll" else None
            if before is not None:  # every jaw error at once: (E, P)
                safe = sens.threshold_safe(np.asarray(before[1])[None, :], op.x, e[:, None])[0]
                D_e = np.minimum(D_e, safe.min(axis=1))
        tradeoff = [(float(a), float(b)) for a, b in zip(e, D_e)]
    D = float(weakest.safe_D)
    claimed = max([D] + [d for _, d in tradeoff])
    equivalent = tuple((ev.equivalent[0], ev.equivalent[1], ev.gap) for ev in events
                       if ev.equivalent and ev.equivalent_from < claimed)
    return VertexGuarantee(jaw_error=float(jaw_error), vertex_tolerance=D, weakest=weakest,
                           tradeoff=tuple(tradeoff), equivalent=equivalent, events=tuple(events))
