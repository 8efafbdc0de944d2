"""Commands of the paper's figures: ``random-part``, ``figure7`` (the sweep) and ``figures`` (every figure and its README)."""
import argparse
import json
import re
import time
from pathlib import Path

from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.tools.common import (EXIT_OK, int_at_least, positive_float, scheduler_address, seed_argument,
                                      workers_argument)

#: The largest n the sweep accepts (a hull this size is already slow to plan).
MAX_VERTICES = 200
#: The largest n random-part generates (its hyperplane basis is N x N: 8 MB at 1000).
MAX_GENERATED_VERTICES = 1000


def parse_sizes(text):
    """``3-12``, ``5`` or ``3,5,8`` -> sorted tuple of vertex counts (each 3..MAX_VERTICES)."""
    want = f"--sizes must be a range a-b or a comma-separated list of integers from 3 to {MAX_VERTICES}"
    m = re.fullmatch(r"\s*(\d+)\s*-\s*(\d+)\s*", text)
    if m:
        a, b = int(m.group(1)), int(m.group(2))
        if not 3 <= a <= b <= MAX_VERTICES:
            raise argparse.ArgumentTypeError(f"{want} (a <= b); given {text!r}")
        return tuple(range(a, b + 1))
    try:
        sizes = tuple(sorted({int(t) for t in text.split(",")}))
    except ValueError:
        raise argparse.ArgumentTypeError(f"{want}; given {text!r}") from None
    if not sizes or not all(3 <= n <= MAX_VERTICES for n in sizes):
        raise argparse.ArgumentTypeError(f"{want}; given {text!r}")
    return sizes


def choice_list(name, allowed):
    """argparse type: a comma-separated subset of ``allowed``."""
    def parse(text):
        items = [t.strip() for t in text.split(",") if t.strip()]
        bad = [t for t in items if t not in allowed]
        if bad or not items:
            raise argparse.ArgumentTypeError(f"{name} must be a comma-separated list of {', '.join(allowed)}; "
                                             f"given {text!r}")
        return tuple(dict.fromkeys(items))
    return parse


def cmd_random_part(args):
    from squeezeroll.models.files import write_atomic
    from squeezeroll.models.part import make_part
    from squeezeroll.models.random_part import random_polygon
    from squeezeroll.planner.sweep import ensure_output_dir

    v = random_polygon(args.n, seed=args.seed, index=args.index) * args.scale
    if args.digits is not None:
        v = v.round(args.digits)
    name = f"random-{args.n}gon-seed{args.seed}-index{args.index}"
    part = make_part(v, units=args.units, name=name, where=name)
    data = {"name": part.name, "units": part.units, "vertices": part.vertices.tolist(),
            "generator": {"function": "squeezeroll.models.random_part.random_polygon", "n": args.n,
                          "seed": args.seed, "index": args.index, "scale": args.scale, "digits": args.digits}}
    text = part_json_text(data)
    if args.output:
        out = Path(args.output)
        ensure_output_dir(out.parent)
        if out.is_dir():
            raise SqueezeRollError(f"{args.output}: is a folder; -o takes a part file name (.json).")
        write_atomic(out, text)
        if not args.json:
            print(f"wrote {args.output}: {part.n}-gon, index {args.index} of seed {args.seed}, {part.units}")
    if args.json or not args.output:
        print(text, end="")  # the part file itself is the machine-readable answer
    return EXIT_OK


def part_json_text(data):
    """A part file's JSON with one vertex per line (as the bundled parts are written)."""
    items = list(data.items())
    lines = ["{"]
    for i, (key, value) in enumerate(items):
        if key == "vertices":
            text = "[\n    " + ",\n    ".join(json.dumps(v) for v in value) + "\n  ]"
        else:
            text = json.dumps(value, indent=2).replace("\n", "\n  ")
        lines.append(f"  {json.dumps(key)}: {text}{',' if i < len(items) - 1 else ''}")
    return "\n".join(lines + ["}"]) + "\n"


def _sweep_summary_lines(summary, run, out_dir):
    from squeezeroll.planner.sweep import summary_curves

    lines = [f"Fig. 7 sweep: {summary['samples']} parts x n = {summary['sizes'][0]}..{summary['sizes'][-1]}, seed "
             f"{summary['seed']}: computed {run.computed_parts} parts ({run.computed_chunks} chunks) in "
             f"{run.wall_s:.1f} s"
             + (f" ({run.computed_parts / run.wall_s:.0f} parts/s)" if run.computed_parts and run.wall_s > 0 else "")
             + f", reused {run.reused_chunks} finished chunks"]
    lines += [f"  note: {note}" for note in run.notes]
    for start in summary["starts"]:
        for roll_set in summary["roll_sets"]:
            cs = summary_curves(summary, start, roll_set)
            means = " ".join(f"{c['mean']:.2f}" for c in cs)
            low = min(c["fraction_below_4"] for c in cs)
            lines.append(f"  start {start:5s} {roll_set:5s}: mean length per n {means}; < 4 operations: "
                         f">= {100 * low:.1f} % for every n")
    lines.append(f"  no plan to one state pair: {summary['unreachable']['count']}; final set not two states: "
                 f"{summary['not_two_final_states']['count']}")
    lines.append(f"wrote {out_dir}/fig7.json, fig7.csv, fig7.png, fig7_linear.png")
    return lines


def cmd_figure7(args):
    from squeezeroll.reports.figures import plot_fig7
    from squeezeroll.planner.sweep import SweepConfig, ensure_output_dir, sweep

    config = SweepConfig(samples=args.samples, seed=args.seed, sizes=args.sizes, starts=args.start,
                         roll_sets=args.rolls)
    out = ensure_output_dir(args.output)
    summary, run = sweep(config, out, workers=args.workers, scheduler=args.scheduler, progress=not args.quiet)
    plot_fig7(summary, out)
    if args.json:
        print(json.dumps(summary, indent=2))
        return EXIT_OK
    for line in _sweep_summary_lines(summary, run, args.output):
        print(line)
    return EXIT_OK


def make_all(out_dir, *, samples, seed, workers=None, scheduler=None, progress=True):
    """Regenerate every figure and README.md in ``out_dir``: the sweep and the paper's examples
    (planner), drawn (reports/figures.py) and described (reports/figures_readme.py).  Returns
    (written paths, facts)."""
    from squeezeroll.models.files import write_atomic
    from squeezeroll.planner.paper_examples import fig1_example, fig2_example, fig5_example, fig6_example
    from squeezeroll.planner.sweep import SweepConfig, ensure_output_dir, sweep
    from squeezeroll.reports import figures
    from squeezeroll.reports.figures_readme import readme_text

    out = ensure_output_dir(out_dir)
    summary, run = sweep(SweepConfig(samples=samples, seed=seed), out, workers=workers, scheduler=scheduler,
                         progress=progress)
    written = [out / "fig7.json", out / "fig7.csv", *figures.plot_fig7(summary, out)]
    facts = {"summary": summary, "sweep": run, "fig1": figures.plot_fig1(out / "fig1.png", fig1_example(seed)),
             "fig2": figures.plot_fig2(out / "fig2.png", fig2_example()), "fig5": figures.plot_fig5(out / "fig5.png", fig5_example()),
             "fig6": figures.plot_fig6(out / "fig6.png", fig6_example(seed))}
    written += [out / f"fig{k}.png" for k in (1, 2, 5, 6)]
    write_atomic(out / "README.md", readme_text(summary, facts))
    written.append(out / "README.md")
    return written, facts


def cmd_figures(args):
    t0 = time.perf_counter()
    written, facts = make_all(args.output, samples=args.samples, seed=args.seed, workers=args.workers,
                              scheduler=args.scheduler, progress=not args.quiet)
    if args.json:
        print(json.dumps({"written": [str(p) for p in written], "fig6": facts["fig6"],
                          "wall_s": time.perf_counter() - t0}, indent=2))
        return EXIT_OK
    for line in _sweep_summary_lines(facts["summary"], facts["sweep"], args.output)[:-1]:
        print(line)
    f6 = facts["fig6"]
    print(f"Fig. 6: pentagon {f6['index']} of seed {f6['seed']}, {f6['states']} states: {f6['plan']} "
          f"({f6['length_edges']} operations, start edges; {f6['length_any']} with start any)")
    print(f"wrote {len(written)} files to {args.output} in {time.perf_counter() - t0:.1f} s: "
          + ", ".join(p.name for p in written))
    return EXIT_OK


def _sweep_arguments(q, samples_default, output_default):
    from squeezeroll.planner.sweep import DEFAULT_SEED
    q.add_argument("--samples", type=int_at_least("--samples", 1), default=samples_default,
                   help=f"random parts per n (default {samples_default}; the paper used 5000)")
    seed_argument(q, DEFAULT_SEED, "the random parts")
    workers_argument(q, "planning the parts")
    q.add_argument("--scheduler", type=scheduler_address,
                   help="run the chunks on a Dask distributed cluster at this address (tcp://host:8786)")
    q.add_argument("-o", "--output", default=output_default, help=f"output folder (default {output_default})")
    q.add_argument("-q", "--quiet", action="store_true", help="no progress bar")
    q.add_argument("--json", action="store_true", help="machine-readable output")


def register(sub):
    q = sub.add_parser("random-part", help="a random convex n-gon by the paper's generator (Sec. V)",
                       epilog="Example: squeezeroll random-part 5 --seed 2002 --index 64 --scale 10 -o p.json")
    q.add_argument("n", type=int_at_least("N", 3, MAX_GENERATED_VERTICES), metavar="N",
                   help=f"number of vertices (3 to {MAX_GENERATED_VERTICES}; the generator's memory grows as N^2)")
    seed_argument(q, 0, "the generator")
    q.add_argument("--index", type=int_at_least("--index", 0), default=0, help="part number within the seed")
    q.add_argument("--units", default="um", help="length unit written to the part file (default um)")
    q.add_argument("--scale", type=positive_float("--scale", "part units per generator unit"), default=1.0,
                   help="part units per generator unit (the generator's parts are about 1 across; default 1)")
    q.add_argument("--digits", type=int_at_least("--digits", 0, 15), help="round the vertices to this many decimals")
    q.add_argument("-o", "--output", help="write the part file here (default: print it)")
    q.add_argument("--json", action="store_true", help="print the part file's JSON (also with -o)")
    q.set_defaults(func=cmd_random_part)

    from squeezeroll.planner.problem import ROLL_SETS, STARTS
    from squeezeroll.planner.sweep import DEFAULT_SIZES

    q = sub.add_parser("figure7", help="the Fig. 7 sweep: shortest plan lengths of random n-gons",
                       epilog="Example: squeezeroll figure7 --samples 500 --sizes 3-8 --start edges -o fig7")
    _sweep_arguments(q, 5000, "fig7")
    q.add_argument("--sizes", type=parse_sizes, default=DEFAULT_SIZES, help="vertex counts: a-b or a list (3-12)")
    q.add_argument("--start", type=choice_list("--start", STARTS), default=STARTS,
                   help="start conventions, comma-separated (default any,edges)")
    q.add_argument("--rolls", type=choice_list("--rolls", ROLL_SETS), default=ROLL_SETS,
                   help="roll sets (exact,paper)")
    q.set_defaults(func=cmd_figure7)

    q = sub.add_parser("figures", help="regenerate every figure (1, 2, 5, 6, 7) and its README",
                       epilog="Example: squeezeroll figures --samples 5000 -o reports/figures")
    _sweep_arguments(q, 5000, "reports/figures")
    q.set_defaults(func=cmd_figures)
