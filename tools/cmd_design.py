"""The command of the design stage: ``design`` (what to change in a drawing so that it meets the goals).

Exit status: 0 the goals are met (by the drawing, ``changed: false``, or by the change written to
DIR); 1 no change within the limits meets them (one line: the failing goal and the nearest miss;
nothing written); 2 bad input.
"""
import argparse
import json

from squeezeroll.models.numbers import fmt
from squeezeroll.tools.common import (EXIT_NEGATIVE, EXIT_OK, check_against_part, length_at_least_zero,
                                      mu_argument, part_file_arguments, positive_float, positive_int, read_part, tolerance_class,
                                      tolerance_class_arguments)


def area_percent(text):
    """argparse type of --max-area-change: a percentage in (0, 100), with or without '%'."""
    try:
        x = float(text.strip().rstrip("%"))
    except ValueError:
        x = None
    if x is None or not 0 < x < 100:
        raise argparse.ArgumentTypeError(f"--max-area-change must be a percentage of the part's area in (0, 100); "
                                         f"given {text!r}")
    return x / 100


def edge_list(text):
    """argparse type of --keep: hull edge indices, comma-separated (0,2,3)."""
    try:
        edges = tuple(int(t) for t in text.split(",") if t.strip())
    except ValueError:
        edges = ()
    if not edges or min(edges) < 0:
        raise argparse.ArgumentTypeError(f"--keep must be hull edge indices >= 0, comma-separated (as 'info' "
                                         f"numbers them); given {text!r}")
    return edges


def cmd_design(args):
    from squeezeroll.design.goals import Goals
    from squeezeroll.models.mechanics import Mechanics
    from squeezeroll.design.search import Limits, default_min_feature, design
    from squeezeroll.reports.report import check_output_dir
    from squeezeroll.reports.report_design import DESIGN_FILES, write_design
    from squeezeroll.verify.checker import check

    part = read_part(args)
    check_against_part(args, Mechanics(part.hull), part.units)
    out = check_output_dir(args.output, [args.part], own=DESIGN_FILES)
    tol = tolerance_class(args)
    goals = Goals(mu=args.mu, max_length=args.max_length, orient=args.orient, tolerance=tol,
                  jaw_error=args.jaw_error, min_well_depth=args.min_well_depth)
    limits = Limits(min_feature=args.min_feature or default_min_feature(part), max_area_change=args.max_area_change,
                    keep=args.keep)
    result = design(part, goals, limits)
    if result.best is None:
        print(json.dumps(result.to_dict(), indent=2) if args.json else f"{part.name}: {result.refusal}")
        return EXIT_NEGATIVE
    summary, html = write_design(result, out, check)
    if args.json:
        print(json.dumps(summary, indent=2))
        return EXIT_OK
    u = part.units
    if not result.changed:
        print(f"{part.name}: the drawing already meets every goal (changed: false); plan of "
              f"{summary['plan_length']} operations, mu needed {fmt(summary['mu_required'], 4)}")
    else:
        c = summary["changes"][0]
        print(f"{part.name}: {c['kind']} of {c['where']}, size {fmt(c['size'], 4)} {u}: area change "
              f"{fmt(100 * summary['area_change'], 3)} % (limit {fmt(100 * limits.max_area_change)} %)")
        print(f"  plan of {summary['plan_length']} operations ending in states {summary['final_states']}, mu needed "
              f"{fmt(summary['mu_required'], 4)}, guaranteed vertex tolerance "
              f"{fmt(summary['vertex_tolerance_guaranteed'], 4)} {u}")
        print(f"  {len(summary['alternatives'])} alternatives ranked in {html} ({summary['evaluations']} drawings "
              f"judged in {summary['time_s']:.1f} s)")
    print(f"  check cert.json: {summary['check']['lines'][0]}")
    print(f"wrote {out}/ ({', '.join(DESIGN_FILES)})")
    return EXIT_OK


def register(sub):
    q = sub.add_parser("design", help="the smallest change to a drawing's hull that meets the goals (friction, "
                                      "length, one pose, a process's tolerances)",
                       epilog="Example: squeezeroll design die.json --orient full --vertex-tolerance 0.1 -o out/die")
    part_file_arguments(q)
    mu_argument(q, default_words="no friction goal; given, the plan is certified at it, quasi-static and at the "
                                 "default trajectory's speed")
    q.add_argument("--max-length", type=positive_int("--max-length"), metavar="K", help="goal: at most K operations")
    q.add_argument("--orient", choices=("hull", "full"), default="hull",
                   help="hull: up to the hull's symmetry (default); full: one state and its pi twin even where the "
                        "hull is symmetric")
    tolerance_class_arguments(q, "goal: the plan proven")
    q.add_argument("--min-well-depth", type=length_at_least_zero("--min-well-depth"), default=0.0, metavar="H",
                   help="goal: no well shallower than H (part units)")
    q.add_argument("--min-feature", type=positive_float("--min-feature"), metavar="F",
                   help="every change at least F wide and no edge it makes shorter (part units; default 2 um)")
    q.add_argument("--max-area-change", type=area_percent, default=0.02, metavar="A",
                   help="the change's area at most A percent of the part's (default 2)")
    q.add_argument("--keep", type=edge_list, default=(), metavar="EDGES",
                   help="hull edges (as 'info' numbers them, comma-separated) no change touches")
    q.add_argument("--json", action="store_true", help="machine-readable output")
    q.add_argument("-o", "--output", required=True, metavar="DIR", help="folder for the changed part, its plan, "
                                                                       "certificate and page")
    q.set_defaults(func=cmd_design)
