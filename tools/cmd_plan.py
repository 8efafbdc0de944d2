"""Commands of the planning stage: ``info``, ``plan``, ``replay``."""
import json

import numpy as np

from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.numbers import fmt
from squeezeroll.tools.common import (EXIT_NEGATIVE, EXIT_OK, check_against_part, length_at_least_zero,
                                      part_arguments, positive_float, positive_int, read_part, seed_argument,
                                      start_argument, tolerance_class, tolerance_class_arguments)

#: The most orientation steps (starts x operations) a replay takes on.
MAX_REPLAY_STEPS = 10 ** 9


def _list_parts(args):
    from squeezeroll.models.formats.part_files import list_parts

    entries = list_parts(args.part, units=args.units)
    if args.json:
        print(json.dumps({"file": args.part, "parts": [e.to_dict() for e in entries]}, indent=2))
        return EXIT_OK
    print(f"{args.part}: {len(entries)} part(s)")
    print(f"  {'selector':<34s} {'where':<36s} {'size':>11s} {'vertices':>8s}  centre")
    for e in entries:
        print(f"  {e.selector.words() or '(the file)':<34s} {e.where:<36s} {fmt(e.size, 5):>11} {e.vertices:8d}  "
              f"({fmt(e.centre[0], 5)}, {fmt(e.centre[1], 5)}) {e.units}")
    return EXIT_OK


def _list_bundled(args):
    from squeezeroll.models.formats.part_files import bundled_part, bundled_part_names, bundled_part_path

    if args.part is not None:
        raise SqueezeRollError(f"info --bundled lists the bundled parts; give it without a part file (given "
                               f"{args.part}).")
    parts = [(name, bundled_part(name)) for name in bundled_part_names()]
    if args.json:
        print(json.dumps({"bundled": [{"name": name, "path": bundled_part_path(name), "units": p.units,
                                       "hull_vertices": p.n} for name, p in parts]}, indent=2))
        return EXIT_OK
    print(f"{len(parts)} bundled parts (give the name where a part file is expected: squeezeroll plan "
          f"{parts[0][0]}):")
    for name, p in parts:
        print(f"  {name:<16s} {p.n:3d} hull vertices, {p.units}")
    return EXIT_OK


def cmd_info(args):
    from squeezeroll.models.mechanics import Mechanics
    from squeezeroll.models.rollsets import distinct_roll_maps, exact_cells, paper_roll_set
    from squeezeroll.models.summary import mechanics_summary

    if args.bundled:
        return _list_bundled(args)
    if args.part is None:
        raise SqueezeRollError("info: give a part file (or --bundled to list the bundled parts).")
    if args.list:
        return _list_parts(args)
    part = read_part(args)
    mech = Mechanics(part.hull)
    check_against_part(args, mech, part.units)
    stroke = args.stroke or mech.X_rev
    window = min(stroke, mech.X_rev)  # outcomes repeat with period X_rev: list one period at most
    u = part.units
    summary = mechanics_summary(part, mech, window)  # thresholds within the window
    info = {
        "part": part.name, "units": u, "hull": part.hull.tolist(), "notes": part.notes,
        "X_rev": mech.X_rev, "perimeter": mech.perimeter, "stroke": stroke, "area": part.area,
        "hull_area": part.hull_area, "centre_of_mass": part.moments.centroid.tolist(),
        **{k: summary[k] for k in ("symmetry_order", "mechanical_symmetry_order", "edge_orientations", "states")},
        "roll_sets": {"paper": int(len(paper_roll_set(mech))),
                      "exact_cells": int(len(exact_cells(mech, mech.state_F, window).x)),
                      "distinct_roll_maps": len(distinct_roll_maps(mech, window))},
        "thresholds_window": window,
    }
    if args.json:
        print(json.dumps(info, indent=2))
        return EXIT_OK
    print(f"part {part.name!r} ({u}): {part.n} hull vertices, perimeter {fmt(mech.perimeter)} {u}, "
          f"X_rev = {fmt(mech.X_rev)} {u}")
    com = info["centre_of_mass"]
    print(f"area {fmt(part.area)} {u}^2 (the hull's: {fmt(part.hull_area)} {u}^2), centre of mass "
          f"({fmt(com[0])}, {fmt(com[1])}) {u}: mass from the part's outline, contacts from its hull")
    for note in part.notes:
        print(f"  note: {note}")
    print(f"symmetry: {info['symmetry_order']}-fold (shape), {info['mechanical_symmetry_order']}-fold "
          f"(jaw-distance function)")
    print("hull vertices:")
    for i, (x, y) in enumerate(part.hull):
        print(f"  v{i}: ({fmt(x)}, {fmt(y)})")
    print(f"edge orientations ({len(mech.edge_theta)}):")
    for eo in info["edge_orientations"]:
        print(f"  [{eo['edge']}, {eo['jaw']}] theta = {eo['theta']:.6f} rad ({np.degrees(eo['theta']):8.3f} deg)"
              f"{'  state' if eo['stable'] else ''}")
    print(f"states ({mech.num_states}), thresholds within {fmt(window)} {u}"
          + (" (one period X_rev; outcomes repeat beyond it):" if window < stroke else " (the stroke):"))
    for st in info["states"]:
        pos = ", ".join(fmt(t) for t in st["thresholds_positive"][:4])
        neg = ", ".join(fmt(t) for t in st["thresholds_negative"][:4])
        print(f"  state {st['id']} [{st['edge']}, {st['jaw']}] theta = {st['theta']:.6f} rad: "
              f"+ {pos}{' ...' if len(st['thresholds_positive']) > 4 else ''} | - {neg}"
              f"{' ...' if len(st['thresholds_negative']) > 4 else ''}")
    rs = info["roll_sets"]
    print(f"roll sets: paper {rs['paper']} translations; exact {rs['exact_cells']} cells, "
          f"{rs['distinct_roll_maps']} distinct roll functions")
    return EXIT_OK


def cmd_plan(args):
    from squeezeroll.models.mechanics import Mechanics
    from squeezeroll.planner.plan import make_plan
    from squeezeroll.planner.plan_file import plan_to_dict, write_plan

    part = read_part(args)
    mech = Mechanics(part.hull)
    check_against_part(args, mech, part.units)
    tol = tolerance_class(args)
    if tol is not None or args.objective == "tolerance":
        result = _class_plan(args, part, mech, tol)
        if result.plan is None:
            print(f"{part.name}: {result.refusal}")
            return EXIT_NEGATIVE
        plan = result.plan
    else:
        kw = {"min_margin": args.margin or 0.0, "min_well_depth": args.min_well_depth}
        if args.objective == "friction":
            from squeezeroll.verify.part_friction import friction_plan_options
            kw = {**friction_plan_options(mech, args.margin), "min_well_depth": args.min_well_depth}
        plan = make_plan(part, start=args.start, roll_set=args.rolls, stroke=args.stroke, linear=args.linear, mech=mech,
                         **kw)
    if args.output:
        write_plan(plan, args.output, mech)
    if args.json:
        print(json.dumps(plan_to_dict(plan, mech), indent=2))
        return EXIT_OK
    u = part.units
    print(f"part {part.name!r} ({u}): {part.n} hull vertices, {mech.num_states} states, X_rev = {fmt(mech.X_rev)} {u}")
    for note in part.notes:
        print(f"  note: {note}")
    kind = "linear plan (paper Sec. IV)" if plan.linear else "shortest plan"
    if plan.tolerance_class is not None:
        from squeezeroll.planner.class_plan import describe_class
        kind = (("most tolerant plan" if args.objective == "tolerance" else "shortest plan") +
                f" proven for the class ({describe_class(plan.tolerance_class, u)})")
    print(f"{kind}, start {plan.start}, {plan.roll_set} rolls, stroke {fmt(plan.stroke)} {u}: "
          f"length {plan.length}" + (f" (the drawing's shortest: {result.shortest})" if tol is not None or
                                     args.objective == "tolerance" else ""))
    print(f"  {plan.paper_notation()}")
    print(f"final set: states {plan.final_states}: {plan.oriented_up_to()}")
    if plan.min_well_depth:
        print(f"wells shallower than {fmt(plan.min_well_depth)} {u} planned as unreliable")
    for row in plan.tolerance_by_length:
        D = row["vertex_tolerance"]
        print(f"  at most {row['length']} operations: vertex error up to "
              + (f"{fmt(D, 4)} {u} proven" if D is not None else "- (no plan is proven even for the drawing)"))
    print(f"jaw-error margin {fmt(plan.jaw_error_margin)} {u}, total travel {fmt(plan.total_travel)} {u}"
          + ("" if plan.tie_break_exact else " (tie-breaks from a bounded search; length is exact)"
             if plan.tolerance_class is None else " (from a bounded search: a shorter plan may exist)"))
    for line in plan_warnings(plan, mech):
        print(line)
    if args.output:
        print(f"wrote {args.output}")
    return EXIT_OK


def plan_warnings(plan, mech):
    """What a plan's numbers do not show, one line each: a shallow well it relies on, the drawn
    part's marginal states, and that it was not simulated."""
    from squeezeroll.models.wells import relied_well, shallow_well_warning
    from squeezeroll.verify.vertex_guarantee import marginal_states

    u = plan.part.units
    shallow = shallow_well_warning(relied_well(mech, plan.sets, plan.min_well_depth), u)
    lines = [f"WARNING: {shallow}"] if shallow else []
    lines += [f"WARNING: marginal state [{m['edge']}, {m['jaw']}]: {m['why']}" for m in marginal_states(mech)]
    if plan.operations:
        lines.append("not simulated: squeezeroll simulate PLAN.json runs the plan in Drake from every start")
    return lines


def _class_plan(args, part, mech, tol):
    """A plan proven for the class ``tol`` (or, with --objective tolerance, the most tolerant one)."""
    from squeezeroll.models.pose_bands import ToleranceClass
    from squeezeroll.planner.class_plan import check_class_options, most_tolerant_plan, plan_for_class

    check_class_options(tol, args.linear, args.objective)
    if args.margin:
        raise SqueezeRollError("--margin places rolls for the drawing; a plan for a tolerance class places each roll "
                               "in the middle of the class's own cell (give the jaw error with --jaw-error).")
    kw = {"start": args.start, "roll_set": args.rolls, "stroke": args.stroke, "min_well_depth": args.min_well_depth,
          "mech": mech}
    if args.objective == "tolerance":
        if tol is not None and tol.vertex_error:
            raise SqueezeRollError("--objective tolerance finds the largest vertex error itself; give the other "
                                   "errors (--etch-bias, --jaw-tilt, --jaw-error) without --vertex-tolerance.")
        base = tol if tol is not None else ToleranceClass(jaw_error=args.jaw_error)
        return most_tolerant_plan(part, base, **kw)
    return plan_for_class(part, tol, **kw)


def cmd_replay(args):
    from squeezeroll.planner.plan_file import read_plan
    from squeezeroll.planner.replay import replay, start_orientations

    plan, mech = read_plan(args.plan)
    if args.random_starts * max(plan.length, 1) > MAX_REPLAY_STEPS:
        raise SqueezeRollError(f"--random-starts x operations must be at most {MAX_REPLAY_STEPS:.0e}; given "
                               f"{args.random_starts} x {plan.length} (lower --random-starts).")
    start = args.start or plan.start
    theta0 = start_orientations(mech, start, samples=args.random_starts, seed=args.seed)
    rep = replay(mech, plan.operations, theta0)
    bad = [i for i, (got, want) in enumerate(zip(rep.sets, plan.sets)) if got != list(want)]
    ok = rep.final_states == plan.final_states and not bad
    out = {"plan": args.plan, "start": start, "starts": int(len(theta0)), "sets": rep.sets,
           "final_states": rep.final_states, "claimed_final_states": plan.final_states,
           "jaw_error_margin": rep.jaw_error_margin, "mismatched_operations": bad, "ok": ok}
    if args.json:
        print(json.dumps(out, indent=2))
    else:
        print(f"replayed {plan.length} operations from {len(theta0)} {start} starts: final set {rep.final_states}")
        print(f"jaw-error margin on the replayed sets: {fmt(rep.jaw_error_margin)} {plan.part.units}")
        for i in bad:
            print(f"  operation {i + 1}: reached {rep.sets[i]}, the plan records {plan.sets[i]}")
        print("OK: the plan reaches the set it claims" if ok else
              f"FAIL: the plan claims {plan.final_states} but reaches {rep.final_states}")
    return EXIT_OK if ok else EXIT_NEGATIVE



def register(sub):
    q = sub.add_parser("info", help="hull, states, X_rev, thresholds, roll-set sizes; --list: the parts of a file",
                       epilog="Example: squeezeroll info models/parts/rectangle.json; squeezeroll info sheet.dxf --list")
    part_arguments(q, optional=True)
    q.add_argument("--bundled", action="store_true", help="list the parts bundled with squeezeroll, by name")
    q.add_argument("--list", action="store_true",
                   help="every part the file holds (layout cells x layers, drawing outlines) with the selector "
                        "that names it")
    q.set_defaults(func=cmd_info)

    q = sub.add_parser("plan", help="shortest sensorless plan for a part",
                       epilog="Example: squeezeroll plan models/parts/trapezoid.json --start edges -o plan.json")
    part_arguments(q)
    start_argument(q)
    q.add_argument("--rolls", choices=("exact", "paper"), default="exact", help="roll set (docs/conventions.md): exact (one roll in every cell the thresholds cut; default) or paper (the paper's "
                        "finite set: midpoints between the edge orientations' first two thresholds)")
    q.add_argument("--linear", action="store_true", help="the paper's linear plan: one roll distance repeated")
    q.add_argument("--objective", choices=("margin", "friction", "tolerance"), default="margin",
                   help="margin: fewest rolls, largest jaw-error margin, least travel; friction: least "
                        "required friction first, each roll nearest x = 0 within --margin; tolerance: the largest "
                        "vertex error proven by a plan of at most the shortest length + 2 (with the other errors "
                        "given), and what each extra operation buys")
    q.add_argument("--margin", type=positive_float("--margin", "part units"),
                   help="smallest jaw-error margin a roll may have, part units")
    q.add_argument("--min-well-depth", type=length_at_least_zero("--min-well-depth"), default=0.0, metavar="H",
                   help="treat states whose well is shallower than H (part units) as unreliable: a squeeze "
                        "ending there may end in a neighbour instead")
    tolerance_class_arguments(q, "plan for the process: the shortest plan proven for")
    q.add_argument("-o", "--output", help="write the plan file here")
    q.set_defaults(func=cmd_plan)

    q = sub.add_parser("replay", help="replay a plan with the kinematics from every start",
                       epilog="Example: squeezeroll replay plan.json --start any")
    q.add_argument("plan", help="plan file")
    start_argument(q, default=None)
    q.add_argument("--random-starts", type=positive_int("--random-starts"), default=4096, metavar="N",
                   help="random orientations replayed for start any (default 4096; start edges replays every edge "
                        "orientation)")
    seed_argument(q, 0, "the random orientations")
    q.add_argument("--json", action="store_true", help="machine-readable output")
    q.set_defaults(func=cmd_replay)
