"""Rewrite a plan file's records so that they agree with its (possibly edited) operations, as a
careful tamperer would: the sets, final set, counts, margin and words come from an
independent replay, so that only the mechanics can tell a good plan from a bad one."""
from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.part import make_part
from squeezeroll.models.symmetry import hull_symmetry_order, is_one_class, mechanical_symmetry_order
from squeezeroll.planner.operations import operation_from_dict
from squeezeroll.planner.plan import Plan
from squeezeroll.planner.plan_file import plan_to_dict
from squeezeroll.planner.replay import replay, start_orientations


def rewrite_records(data, *, keep_cells=False):
    """``data`` (a plan-file dict) with every record recomputed from its part and operations;
    cells are dropped unless keep_cells (then they are left as they are)."""
    p = data["part"]
    part = make_part(p["vertices"], units=p["units"], name=p["name"], thickness=p.get("thickness"),
                     density=p.get("density"))
    mech = Mechanics(part.hull)
    ops = []
    for op in data["operations"]:
        op = dict(op)
        if not keep_cells:
            op.pop("cell", None)
        ops.append(operation_from_dict(op))
    rep = replay(mech, ops, start_orientations(mech, data["start"]))
    g = mechanical_symmetry_order(mech)
    final = rep.final_states or []
    plan = Plan(part=part, start=data["start"], roll_set=data["roll_set"], stroke=data["stroke"],
                operations=tuple(ops), sets=rep.sets, jaw_error_margin=rep.jaw_error_margin,
                symmetry_order=hull_symmetry_order(mech.hull), mechanical_symmetry_order=g,
                objective=tuple(data.get("objective", ())), linear=data.get("linear", False),
                reaches_one_class=is_one_class(final, mech.num_states, g),
                initial_states=None if ops else list(final))
    out = plan_to_dict(plan, mech)
    out["objective_values"] = data.get("objective_values", [])
    out["tie_break_exact"] = data.get("tie_break_exact", True)
    return out

