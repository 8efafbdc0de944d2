"""Plan files (JSON, ``"schema": "squeezeroll.plan/1"``): write, read and validate.

Reading validates against plan.schema.json and then checks what the schema cannot: the
stored hull and states are those of the stored vertices, the length counts the
operations, the final set is the last recorded set.  The operations themselves are not
judged here: ``replay`` and ``certify`` do that.
"""
import json
import math
from functools import lru_cache
from importlib import metadata, resources

import numpy as np

from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.files import read_json, write_json
from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.part import make_part
from squeezeroll.models.pose_bands import ToleranceClass
from squeezeroll.planner.operations import operation_from_dict
from squeezeroll.planner.plan import SCHEMA_ID, Plan

#: Tolerance for stored numbers recomputed on reading (relative to the part size / rad).
REL_CHECK = 1e-7
#: What a plan file says of itself beyond its operations and sets; certify judges it (Plan.recorded).
#: Top-level arrays whose schema judges each item alone (no length or uniqueness bound).
LONG_ARRAYS = ("operations", "sets")
RECORDED = ("length", "rolls", "final_states", "total_travel", "paper_notation", "oriented_up_to")


def tool_version():
    """The installed squeezeroll version."""
    try:
        return metadata.version("squeezeroll")
    except metadata.PackageNotFoundError:
        return "unknown"


@lru_cache(maxsize=1)
def plan_schema():
    return json.loads(resources.files("squeezeroll.planner").joinpath("plan.schema.json").read_text())


def _finite(v):
    return None if v is None or not math.isfinite(v) else float(v)


def plan_to_dict(plan, mech=None):
    """The JSON form of a Plan (see plan.schema.json)."""
    mech = mech or Mechanics(plan.part.hull)
    states = [{"id": i, "theta": float(t), "theta_deg": float(np.degrees(t)), "edge": e, "jaw": j}
              for i, (t, (e, j)) in enumerate(zip(mech.state_theta, mech.state_label))]
    return {
        "schema": SCHEMA_ID,
        "generator": {"tool": "squeezeroll", "version": tool_version()},
        "part": {"name": plan.part.name, "units": plan.part.units, "sha256": plan.part.sha256,
                 "vertices": plan.part.vertices.tolist(),
                 **({"rings": list(plan.part.ring_sizes)} if len(plan.part.ring_sizes) > 1 else {}),
                 "hull": plan.part.hull.tolist(), "thickness": plan.part.thickness,
                 "density": plan.part.density_kg_m3},
        "start": plan.start, "roll_set": plan.roll_set, "stroke": plan.stroke, "X_rev": mech.X_rev,
        "states": states,
        "operations": [op.to_dict() for op in plan.operations],
        "sets": plan.sets,
        "final_states": plan.final_states,
        "length": plan.length,
        "rolls": len(plan.rolls),
        "jaw_error_margin": _finite(plan.jaw_error_margin),
        "total_travel": plan.total_travel,
        "symmetry_order": plan.symmetry_order,
        "mechanical_symmetry_order": plan.mechanical_symmetry_order,
        "oriented_up_to": plan.oriented_up_to(),
        "reaches_one_class": plan.reaches_one_class,
        "objective": list(plan.objective),
        "objective_values": [v if math.isfinite(v) else ("inf" if v > 0 else "-inf") for v in plan.objective_values],
        "tie_break_exact": plan.tie_break_exact,
        "linear": plan.linear,
        "min_well_depth": plan.min_well_depth,
        "paper_notation": plan.paper_notation(),
        **({"tolerance_class": plan.tolerance_class.to_dict()} if plan.tolerance_class is not None else {}),
        **({"tolerance_by_length": list(plan.tolerance_by_length)} if plan.tolerance_by_length else {}),
    }


def write_plan(plan, path, mech=None):
    """Write ``plan`` to ``path`` atomically."""
    write_json(path, plan_to_dict(plan, mech))


def read_plan(path):
    """Read and validate a plan file; returns (Plan, Mechanics).  Errors are SqueezeRollError."""
    import jsonschema

    where = str(path)
    data = read_json(path, what="plan file")
    if not isinstance(data, dict) or data.get("schema") != SCHEMA_ID:
        got = data.get("schema") if isinstance(data, dict) else type(data).__name__
        raise SqueezeRollError(f"{where}: 'schema' must be {SCHEMA_ID!r}; given {got!r}.")
    _check_operations(where, data.get("operations"))
    distinct, first = _distinct_items(data, LONG_ARRAYS)
    error = jsonschema.exceptions.best_match(jsonschema.Draft202012Validator(plan_schema()).iter_errors(distinct))
    if error is not None:
        path = list(error.absolute_path)
        if len(path) > 1 and path[0] in first:
            path[1] = first[path[0]][path[1]]  # the index in the file, not in the distinct items
        at = "/".join(str(p) for p in path) or "(top level)"
        raise SqueezeRollError(f"{where}: {at}: {error.message.splitlines()[0]}")
    p = data["part"]
    part = make_part(p["vertices"], units=p["units"], name=p["name"], thickness=p.get("thickness"),
                     density=p.get("density"), where=f"{where}: part", rings=p.get("rings"))
    mech = Mechanics(part.hull)
    size = float(np.ptp(part.hull, axis=0).max())
    _check(where, np.shape(p["hull"]) == part.hull.shape and
           np.allclose(p["hull"], part.hull, atol=REL_CHECK * size, rtol=0),
           "part/hull is not the convex hull of part/vertices (was the plan edited?)")
    theta = np.array([s["theta"] for s in data["states"]])
    _check(where, len(theta) == mech.num_states and [s["id"] for s in data["states"]] == list(range(mech.num_states)) and
           np.allclose(theta, mech.state_theta, atol=REL_CHECK) and
           [(s["edge"], s["jaw"]) for s in data["states"]] == [tuple(lab) for lab in mech.state_label],
           f"states do not match the part (the part has {mech.num_states} states)")
    _check(where, abs(data["X_rev"] - mech.X_rev) <= REL_CHECK * mech.X_rev, "X_rev does not match the part")
    _check(where, p.get("sha256", part.sha256) == part.sha256,
           "part/sha256 is not the fingerprint of part/units, part/vertices and part/rings (was the part edited?)")
    ops = data["operations"]
    _check(where, len(data["sets"]) == len(ops), f"{len(data['sets'])} sets recorded for {len(ops)} operations")
    _check(where, all(0 <= s < mech.num_states for st in data["sets"] for s in st), f"a set names a state beyond {mech.num_states - 1}")
    plan = Plan(part=part, start=data["start"], roll_set=data["roll_set"], stroke=float(data["stroke"]),
                operations=tuple(operation_from_dict(op) for op in ops), sets=data["sets"], jaw_error_margin=data["jaw_error_margin"],
                symmetry_order=data["symmetry_order"],
                mechanical_symmetry_order=data.get("mechanical_symmetry_order", 2),
                objective=tuple(data.get("objective", ())), tie_break_exact=data.get("tie_break_exact", True),
                linear=data.get("linear", False), reaches_one_class=data.get("reaches_one_class", True),
                initial_states=None if ops else data["final_states"],
                min_well_depth=float(data.get("min_well_depth", 0.0)),
                tolerance_class=_tolerance_class(where, data.get("tolerance_class")),
                tolerance_by_length=tuple(data.get("tolerance_by_length", ())),
                recorded={k: data[k] for k in RECORDED if k in data})
    return plan, mech


def _tolerance_class(where, data):
    """The ToleranceClass a plan was planned for (validated by the schema), or None."""
    if data is None:
        return None
    try:
        return ToleranceClass(**data)
    except SqueezeRollError as exc:
        raise SqueezeRollError(f"{where}: tolerance_class: {exc}") from None


def _check_operations(where, ops):
    """Name the operation at fault, as a person would (1-based), before the schema speaks."""
    if not isinstance(ops, list):
        return
    for i, op in enumerate(ops, start=1):
        if not isinstance(op, dict) or op.get("op") not in ("squeeze", "roll"):
            got = op.get("op") if isinstance(op, dict) else op
            raise SqueezeRollError(f"{where}: operation {i} must be a squeeze or a roll; given {got!r}.")
        if op["op"] == "roll":
            if "x" not in op:
                raise SqueezeRollError(f"{where}: operation {i} is a roll without 'x'.")
            x = op["x"]
            if isinstance(x, bool) or not isinstance(x, (int, float)) or not math.isfinite(x):
                raise SqueezeRollError(f"{where}: operation {i} is a roll whose 'x' is not a number; given {x!r}.")


def _distinct_items(data, keys):
    """``data`` with each of its top-level arrays ``keys`` cut to its distinct items (first
    occurrences, in order), and {key: [index in the file of each distinct item]}.  The schema
    puts no bound on those arrays' lengths or uniqueness, only on each item, so judging each
    distinct item once is judging them all (a plan of 10^5 operations has a few distinct ones)."""
    out, first = dict(data), {}
    for key in keys:
        items = data.get(key)
        if not isinstance(items, list):
            continue
        seen = {}
        for i, item in enumerate(items):
            seen.setdefault(repr(item), i)  # repr tells 1, 1.0 and True apart, as the schema does
        first[key] = list(seen.values())
        out[key] = [items[i] for i in first[key]]
    return out, first


def _check(where, ok, message):
    if not ok:
        raise SqueezeRollError(f"{where}: {message}.")
