"""Commands of the report stage: ``report`` (one part or a folder) and ``demo`` (the README's main job).

Exit status: 0 the report is written and CERTIFIED (the jaws' friction judged); 1 written, but
not certified, friction not judged (no --mu) or a simulation that was run failed (for a batch:
some part's); 2 bad input (for a batch: some part file could not be reported; its row says why,
the others are reported).
"""
import argparse
import json
import sys
import time
from pathlib import Path

from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.numbers import fmt
from squeezeroll.tools.common import (EXIT_BAD_INPUT, EXIT_NEGATIVE, EXIT_OK, fabricated_argument, load_arguments,
                                      members_argument, mu_argument, part_file_arguments, positive_float,
                                      scheduler_address, selector, simulate_argument, start_argument,
                                      tolerance_class_arguments, workers_argument)

DEMO_PART = "pentagon_fig6"
#: The jaws' friction coefficient the demo certifies for (a dry silicon-on-silicon order of magnitude).
DEMO_MU = 0.6
DEMO_OUTPUT = "squeezeroll-demo"
#: Vertex errors the demo certifies the plan against (part units: um for the bundled pentagon).
DEMO_VERTEX_TOLERANCE = 0.02


def _config(args, *, simulate):
    from squeezeroll.trajectories.pipeline import PipelineConfig
    return PipelineConfig(mu_available=args.mu, start=args.start, objective=args.objective, stroke=args.stroke,
                          margin=args.margin, vertex_tolerance=args.vertex_tolerance, etch_bias=args.etch_bias,
                          jaw_tilt_rad=args.jaw_tilt, jaw_error=args.jaw_error, tolerance_samples=args.members,
                          gravity_deg=args.gravity, adhesion_uN=args.adhesion, preload_uN=args.preload,
                          units=args.units, simulate=simulate, fabricated=args.fabricated or 0)


def figure_names(text):
    """argparse type of --figures: ``all``, ``none`` or a comma-separated list of the report's figures."""
    from squeezeroll.reports.report import FIGURES
    if text.strip() in ("all", "none"):
        return FIGURES if text.strip() == "all" else ()
    names = tuple(dict.fromkeys(t.strip() for t in text.split(",") if t.strip()))
    if not names or any(n not in FIGURES for n in names):
        raise argparse.ArgumentTypeError(f"--figures must be all, none or a comma-separated list of "
                                         f"{', '.join(FIGURES)}; given {text!r}")
    return names


def _figures(args):
    from squeezeroll.reports.report import FIGURES
    return FIGURES if args.figures is None else args.figures


def _single(args, config):
    from squeezeroll.reports.report import make_report, summary_lines

    rep = make_report(args.part, args.output, config, progress=not args.quiet and not args.json,
                      select=selector(args), figures=_figures(args))
    status = EXIT_OK if rep.ok else EXIT_NEGATIVE
    if args.json:
        print(json.dumps(_json_summary(rep, status), indent=2))
    else:
        for line in summary_lines(rep.data):
            print(line)
        print(f"wrote {rep.html} (with report.json, plan.json, certificate.json and figures/)")
    return status


def _json_summary(rep, status):
    d = rep.data
    return {"html": str(rep.html), "json": str(rep.json), "certified": rep.certified,
            "verdict": d["verdict"]["status"], "headline": d["verdict"]["headline"], "exit_status": status,
            "part": d["part"]["name"], "units": d["part"]["units"], "states": len(d["mechanics"]["states"]),
            "plan": d["plan"]["paper_notation"], "plan_length": d["plan"]["length"],
            "mu_required": d["friction"]["mu_required"], "mu_min": d["friction"]["mu_min"],
            "mu_min_plan": d["friction"]["least_friction_plan"]["paper_notation"],
            "jaw_error_margin": d["certificate"]["jaw_error_margin"], "reasons": d["verdict"]["reasons"],
            "simulation": None if d["simulation"] is None else
            {k: d["simulation"].get(k) for k in ("function", "ok", "html", "error")},
            "fabricated": None if d["fabricated"] is None else
            {k: d["fabricated"].get(k) for k in ("parts", "oriented", "yield", "html", "error")}}


def _batch(args, config):
    from squeezeroll.reports.batch import run_batch

    res = run_batch(args.batch, args.output, config, progress=not args.quiet and not args.json,
                    figures=_figures(args), workers=args.workers, scheduler=args.scheduler)
    status = EXIT_BAD_INPUT if res.errors else EXIT_NEGATIVE if res.negative else EXIT_OK
    if args.json:
        print(json.dumps({"index": str(res.files["index"]), "csv": str(res.files["csv"]), "exit_status": status,
                          "computed": res.computed, "reused": res.reused, "notes": res.notes,
                          "rows": [{k: v for k, v in r.items() if k != "traceback"} for r in res.rows]}, indent=2))
        return status
    for note in res.notes:
        print(f"note: {note}", file=sys.stderr)
    for r in res.rows:
        if r["status"] == "error":
            print(f"  {r['file']}: ERROR {r['error']}")
        else:
            print(f"  {r['file']}: {r['states']} states, {r['plan']} (length {r['plan_length']}), mu needed "
                  f"{fmt(r['mu_required'], 4)}, minimum {fmt(r['mu_min'], 4)}, {r['verdict'].upper()}")
    print(f"{len(res.rows)} parts: {res.computed} reported, {res.reused} unchanged (skipped), {len(res.errors)} "
          f"with errors, {len(res.negative)} not certified (or failed in simulation); {fmt(res.time_s, 3)} s")
    print(f"wrote {res.files['index']} and {res.files['csv']}")
    return status


def cmd_report(args):
    if (args.part is None) == (args.batch is None):
        raise SqueezeRollError("report: give either a part file or --batch FOLDER (not both).")
    if not args.batch and (args.workers is not None or args.scheduler):
        raise SqueezeRollError("--workers and --scheduler run the parts of a batch in parallel; give them with "
                               f"--batch FOLDER; given the one part {args.part}.")
    if args.batch and selector(args).given:
        raise SqueezeRollError(f"report --batch reports every part of {args.batch}; {selector(args).words()} select "
                               "one part: give it as 'report FILE' instead.")
    config = _config(args, simulate=args.simulate)
    return _single(args, config) if args.part else _batch(args, config)


def demo_part_path():
    """Path of the bundled demo part (models/parts/pentagon_fig6.json)."""
    from squeezeroll.models.formats.part_files import bundled_part_path
    return bundled_part_path(DEMO_PART)


def cmd_demo(args):
    from squeezeroll.reports.report import make_report, summary_lines

    t0 = time.perf_counter()
    args.part, args.units = demo_part_path(), None
    config = _config(args, simulate=args.simulate)
    quiet = args.quiet or args.json
    if not quiet:
        print(f"demo: the whole pipeline on the bundled part {DEMO_PART} ({args.part}): plan (start {args.start}), "
              f"replay, certificate for mu = {fmt(args.mu)}"
              + (f" and vertex errors up to {fmt(args.vertex_tolerance)} um" if args.vertex_tolerance else "")
              + ", minimum friction, figures"
              + (", simulation" if args.simulate else "") + f" -> {args.output}/")
    rep = make_report(args.part, args.output, config, progress=not quiet)
    status = EXIT_OK if rep.ok else EXIT_NEGATIVE
    if args.json:
        out = _json_summary(rep, status)
        out["time_s"] = time.perf_counter() - t0
        print(json.dumps(out, indent=2))
    else:
        for line in summary_lines(rep.data):
            print(line)
        print(f"demo finished in {fmt(time.perf_counter() - t0, 3)} s; open the report:")
        print(Path(rep.html).resolve())
    return status


def _report_options(q, *, mu_default=None, output_default=None, tolerance_default=None, simulate_default=False):
    mu_argument(q, default=mu_default, default_words=fmt(mu_default) if mu_default else "friction not judged")
    start_argument(q)
    q.add_argument("--objective", choices=("margin", "friction"), default="margin",
                   help="which shortest plan to report (as for 'plan'): largest jaw-error margin, or least friction")
    q.add_argument("--stroke", type=positive_float("--stroke", "part units"),
                   help="largest |roll|, part units (default X_rev)")
    q.add_argument("--margin", type=positive_float("--margin", "part units"),
                   help="jaw-error margin the least-friction search keeps, part units (default 1e-3 x X_rev)")
    tolerance_class_arguments(q, "plan for and certify the shortest plan proven for the class (the drawing's "
                                 "default plan, with the reason, when none is):", vertex_default=tolerance_default)
    members_argument(q)
    load_arguments(q)
    simulate_argument(q, default=simulate_default)
    fabricated_argument(q, "beside the guarantee, with a meshcat replay of the worst part")
    q.add_argument("-o", "--output", required=output_default is None, default=output_default,
                   help="report folder, created (with its parents) if missing"
                        + (f" (default {output_default})" if output_default else ""))
    q.add_argument("--json", action="store_true", help="machine-readable summary on stdout")
    q.add_argument("-q", "--quiet", action="store_true", help="no progress bar")


def register(sub):
    q = sub.add_parser(
        "report", help="HTML report of a part (or of every part in a folder): plan, friction, certificate",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Write a self-contained HTML report (PNG figures, report.json with every number) of a part:\n"
                    "its hull, jaw-distance and squeeze functions, states and roll thresholds, the plan drawn like\n"
                    "the paper's Fig. 1, the friction each roll needs, the part's minimum friction coefficient and\n"
                    "the certificate.  With --batch, one report per part file in FOLDER, an index page and a CSV;\n"
                    "a re-run skips the parts whose file and options are unchanged.  The report folder (and a\n"
                    "batch's, with one folder per part, each written whole under a temporary name and renamed\n"
                    "into place) is created if missing; a batch folder is locked while a batch runs in it.\n"
                    "Exit status: 0 certified, 1 not certified or friction not judged (any part; no --mu),\n"
                    "2 bad input (any part file).",
        epilog="Examples:\n"
               "  squeezeroll report models/parts/trapezoid.json --mu 1.5 -o out/trapezoid\n"
               "  squeezeroll report part.dxf --mu 0.6 --vertex-tolerance 0.05 --simulate -o out/part\n"
               "  squeezeroll report --batch models/parts --mu 1.0 -o out/parts\n"
               "  squeezeroll report --batch wafer.gds --workers 2 --figures none -o out/wafer\n"
               "  squeezeroll report --batch wafer.gds --scheduler tcp://head:8786 -o /shared/wafer")
    part_file_arguments(q, optional=True)
    q.add_argument("--batch", metavar="FOLDER", help="report every part file in FOLDER instead, or every part of a "
                                                     "layout or drawing that holds several (.gds, .oas, .dxf, .svg)")
    workers_argument(q, "reporting the parts of a --batch at once")
    q.add_argument("--scheduler", type=scheduler_address,
                   help="with --batch: report the parts on a Dask distributed cluster at this address "
                        "(tcp://host:8786; the workers must see the part and report folders)")
    q.add_argument("--figures", type=figure_names, metavar="all|none|NAME,...",
                   help="the figures to draw (default all: part, functions, thresholds, plan, friction, "
                        "least_friction_plan, least_friction, friction_curve, vertex_tolerance); the page, "
                        "report.json and a batch's rows name the ones skipped")
    _report_options(q)
    q.set_defaults(func=cmd_report)

    q = sub.add_parser(
        "demo", help="the main job: the whole pipeline on the bundled Fig. 6 pentagon, ending in a report",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description=f"Plan, replay, certify (mu = {fmt(DEMO_MU)} and vertex errors up to {fmt(DEMO_VERTEX_TOLERANCE)} um\n"
                    "unless --mu / --vertex-tolerance say otherwise), find the minimum friction coefficient,\n"
                    f"simulate (when the trajectories stage provides it) and report the bundled part\n"
                    f"{DEMO_PART}; prints the report's path.  Exit status: 0 certified, 1 not certified.",
        epilog=f"Example:\n  squeezeroll demo -o {DEMO_OUTPUT}\n  squeezeroll demo --mu 0.5 --json")
    _report_options(q, mu_default=DEMO_MU, output_default=DEMO_OUTPUT, tolerance_default=DEMO_VERTEX_TOLERANCE,
                    simulate_default=True)
    q.set_defaults(func=cmd_demo)
