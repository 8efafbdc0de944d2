"""A part report: one self-contained folder with an HTML page, its PNG figures and a JSON of
every number on the page (``squeezeroll report PART -o DIR``).

The page opens with the verdict (reports/verdicts.py: CERTIFIED only with the jaws' friction
judged) and a headline of what it rests on, then shows the part and its hull (vertex and edge numbers, units), the jaw-distance and
squeeze functions, the states and the roll thresholds of every state, the plan drawn like the
paper's Fig. 1, the friction each roll needs from each orientation (table and chart), the
plan's required friction, the part's minimum friction coefficient with the plan that attains
it, the certificate's verdict with the jaw-error margin and the vertex tolerance (with
``fabricated``, the yield of that many parts of the class in simulation beside it), and, with
``simulate``, the per-start simulation results beside the meshcat replay; when the certificate
fails a goal it was given (friction, vertex tolerance), "what to change": the smallest change to
the drawing that meets them (reports/report_design.py, the design stage).

Folder layout (every link on the page is relative and stays inside it):

    index.html            the page
    report.json           every number on the page (schema squeezeroll.report/1)
    plan.json             the plan (squeezeroll.plan/1), certificate.json its certificate
    least_friction_plan.json   the plan that attains the part's minimum friction coefficient
    figures/*.png         part, functions, thresholds, plan, friction (, least_friction_plan)
    part/<file>           a copy of the part file
    simulation/           the simulation's files (with simulate: replay.html; with fabricated:
                          fabricated_worst.html, the worst fabricated part's replay)

Every file is written atomically; index.html and report.json last, so a folder with a
report.json holds a finished report.
"""
import time
from dataclasses import dataclass
from pathlib import Path

from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.files import sha256_file, write_atomic, write_json
from squeezeroll.models.formats.selection import WHOLE_FILE
from squeezeroll.models.numbers import fmt
from squeezeroll.models.summary import mechanics_summary, part_summary
from squeezeroll.planner.plan_file import plan_to_dict, tool_version, write_plan
from squeezeroll.reports import report_figures as figs
from squeezeroll.reports.report_design import what_to_change, what_to_change_html
from squeezeroll.reports.report_html import render_report
from squeezeroll.reports.report_simulation import simulation_data
from squeezeroll.reports.verdicts import headline, margin_words, verdict_status
from squeezeroll.trajectories.pipeline import STEPS, PipelineConfig, run_pipeline
from squeezeroll.trajectories.run_plan import simulate_plan_all_starts
from squeezeroll.verify.tolerance import breaking_part_file

SCHEMA_ID = "squeezeroll.report/1"
#: Outputs of a report folder (an input file must not be one of them).
OUTPUT_NAMES = ("index.html", "report.json", "plan.json", "certificate.json", "least_friction_plan.json",
                "friction_curve.csv", "breaking_part.json")
OUTPUT_DIRS = ("figures", "part", "simulation")
#: The report's figures (figures/<name>.png), in page order; make_report(figures=...) draws a subset.
FIGURES = ("part", "functions", "thresholds", "plan", "friction", "least_friction_plan", "least_friction",
           "friction_curve", "vertex_tolerance")
#: The margin (fraction of X_rev) at which a batch compares parts' least friction: 1 %.
BATCH_MARGIN_FRACTION = 0.01


@dataclass
class ReportResult:
    out_dir: Path
    html: Path
    json: Path
    data: dict

    @property
    def certified(self):
        return bool(self.data["verdict"]["certified"])

    @property
    def ok(self):
        """Certified, and no simulation that was run says otherwise."""
        v = self.data["verdict"]
        return self.certified and v["simulation_ok"] is not False and v.get("fabricated_ok") is not False


def check_output_dir(out_dir, inputs=(), *, own=OUTPUT_NAMES + OUTPUT_DIRS):
    """The report folder as a Path.  Refuses a file, a folder holding anything but a report's
    own files (``own``; so that no one's other files are overwritten), and a folder whose outputs
    would overwrite an input."""
    out = Path(out_dir)
    if out.exists() and not out.is_dir():
        raise SqueezeRollError(f"{out_dir}: exists and is not a folder; a report is written into a folder.")
    if out.is_dir():
        other = sorted(p.name for p in out.iterdir() if not p.name.startswith(".") and p.name not in own)
        if other:
            raise SqueezeRollError(f"{out_dir}: holds files that are not a report's ({', '.join(other[:3])}"
                                   f"{', ...' if len(other) > 3 else ''}); choose a new or empty folder, or a "
                                   "previous report's.")
    root = out.resolve()
    for p in inputs:
        rp = Path(p).resolve()
        if rp.parent == root and rp.name in OUTPUT_NAMES or any(
                rp.is_relative_to(root / d) for d in OUTPUT_DIRS):
            raise SqueezeRollError(f"{p}: is inside the report folder {out_dir} where the report would overwrite "
                                   "it; choose another output folder.")
    return out


# --------------------------------------------------------------------------- the numbers
def operations_data(plan, cert):
    """One row per operation: what it is, the set after it, its margin and friction."""
    rolls = {r["operation"]: r for r in cert["rolls"]}
    rows = []
    for i, (op, st) in enumerate(zip(plan.operations, plan.sets), start=1):
        roll = op.kind == "roll"
        row = {"operation": i, "op": op.kind, "x": op.x if roll else None,
               "cell": list(op.cell) if roll and op.cell else None, "set_after": list(st)}
        if i in rolls:
            row["mu_required"] = rolls[i]["mu_required"]
        rows.append(row)
    return rows


# --------------------------------------------------------------------------- the report
def make_report(part_path, out_dir, config=PipelineConfig(), *, progress=False, simulate=simulate_plan_all_starts,
                select=WHOLE_FILE, figures=FIGURES):
    """Run the pipeline (trajectories/pipeline.py) on the part file ``part_path`` (the part
    ``select`` names in a file that holds several: models/formats/selection.py) and write its report
    into ``out_dir``; returns ReportResult.  ``simulate``: the simulator (run_pipeline).
    ``figures``: the names (of FIGURES) to draw; the page and report.json name the others as skipped.

    Raises SqueezeRollError for a bad part file or option (nothing written then)."""
    from tqdm import tqdm

    t0 = time.perf_counter()
    check_figures(figures)
    out = check_output_dir(out_dir, [part_path])
    steps = [s for s in STEPS if (config.simulate or s != "simulation") and (config.fabricated or s != "fabricated")]
    steps += ["figures", "page"]
    bar = tqdm(total=len(steps), desc=f"report {Path(part_path).name}", unit="step", disable=not progress,
               leave=False)

    def step(name):
        if bar.n < steps.index(name):
            bar.update(steps.index(name) - bar.n)
        bar.set_postfix_str(name)

    try:
        res = run_pipeline(part_path, config, select=select, replay_html=out / "simulation" / "replay.html",
                           fabricated_html=out / "simulation" / "fabricated_worst.html", simulate=simulate,
                           on_step=step)
        step("figures")
        out.mkdir(parents=True, exist_ok=True)
        (out / "figures").mkdir(exist_ok=True)
        cert, lf_cert = write_files(res, part_path, out)
        fig, drawn = draw_figures(res, cert, lf_cert, out, figures)
        step("page")
        data = report_data(res, cert, lf_cert, part_path, out, fig, drawn)
        data["verdict"]["headline"] = headline(data)
        data["what_to_change"] = what_to_change(res, out)
        data["time_s"] = time.perf_counter() - t0
        html = render_report(data, sections=[what_to_change_html(data["what_to_change"])])
        write_json(out / "report.json", data)
        write_atomic(out / "index.html", html)
        bar.update(len(steps) - bar.n)
    finally:
        bar.close()
    return ReportResult(out_dir=out, html=out / "index.html", json=out / "report.json", data=data)


def write_files(res, part_path, out):
    """Write the plan, its certificate, the least-friction plan, the breaking part (when the
    adversarial search found one), the friction curve's CSV and a copy of the part file into
    ``out``; returns the two certificates as JSON data, each bound to its plan file (recorded by
    its relative name)."""
    part, mech = res.part, res.mech
    write_atomic(out / "part" / Path(part_path).name, Path(part_path).read_bytes())
    write_plan(res.plan, out / "plan.json", mech)
    cert = res.certificate.for_plan_file(out / "plan.json", recorded_as="plan.json").to_dict()
    write_json(out / "certificate.json", cert)
    write_plan(res.part_friction.plan, out / "least_friction_plan.json", mech)
    lf_cert = res.least_friction_certificate.for_plan_file(out / "least_friction_plan.json",
                                                           recorded_as="least_friction_plan.json").to_dict()
    tolerance = cert["vertex_tolerance"]
    if tolerance and tolerance["breaking_part"]:
        write_json(out / "breaking_part.json", breaking_part_file(part, tolerance["breaking_part"]))
    write_atomic(out / "friction_curve.csv", res.curve.to_csv())
    return cert, lf_cert


def check_figures(figures):
    """Refuses names that are not of FIGURES (one line: what was wanted; what was given)."""
    bad = [name for name in figures if name not in FIGURES]
    if bad:
        raise SqueezeRollError(f"figures must be names from {', '.join(FIGURES)}; given {', '.join(map(str, bad))}.")


def draw_figures(res, cert, lf_cert, out, figures=FIGURES):
    """Draw the report's ``figures`` (names of FIGURES) into ``out/figures``, removing a skipped
    one a previous report left there; returns ({name: relative path, None when skipped}, {name:
    what each drawing reports about itself})."""
    part, mech, plan, pf, config = res.part, res.mech, res.plan, res.part_friction, res.config
    rolls = [(i, op.x) for i, op in enumerate(plan.operations, start=1) if op.kind == "roll"]
    tolerance = cert["vertex_tolerance"]
    draw = {
        "part": lambda path: figs.plot_part(part, path),
        "functions": lambda path: figs.plot_functions(part, mech, path),
        "thresholds": lambda path: figs.plot_thresholds(part, mech, res.stroke, rolls, path),
        "plan": lambda path: figs.plot_plan(part, mech, plan, path,
                                            title=f"Plan {plan.paper_notation()} ({part.units}), start {plan.start}"),
        "friction": lambda path: figs.plot_friction(part, mech, cert, path, mu_available=config.mu_available,
                                                    mu_min=pf.mu_min,
                                                    title=f"Friction each roll of {plan.paper_notation()} needs"),
        "least_friction_plan": lambda path: figs.plot_plan(
            part, mech, pf.plan, path,
            title=f"Least-friction plan {pf.plan.paper_notation()} ({part.units}): needs mu = {fmt(pf.mu_min, 3)}"),
        "least_friction": lambda path: figs.plot_friction(
            part, mech, lf_cert, path, mu_available=config.mu_available, mu_min=pf.mu_min,
            title="Friction each roll of the least-friction plan needs"),
        "friction_curve": lambda path: figs.plot_friction_curve(
            part, mech, res.curve.to_dict(), path, plan_point=(cert["jaw_error_margin"], cert["mu_required"]),
            title=f"Least friction against the jaw-error margin ({part.name}, start {config.start})"),
        "vertex_tolerance": lambda path: None if not tolerance else figs.plot_vertex_tolerance(
            part, tolerance, cert["jaw_error_margin"], path,
            title=f"Guaranteed vertex tolerance of {plan.paper_notation()} ({part.name})"),
    }
    fig, drawn = {}, {}
    for name in FIGURES:
        path = f"figures/{name}.png"
        if name in figures:
            fig[name], drawn[name] = path, draw[name](out / path)
        else:
            fig[name] = None
            (out / path).unlink(missing_ok=True)
    return fig, drawn


def report_data(res, cert, lf_cert, part_path, out, fig, drawn):
    """report.json: every number on the page (schema squeezeroll.report/1)."""
    part, mech, plan, pf, config = res.part, res.mech, res.plan, res.part_friction, res.config
    src = Path(part_path)
    copy = out / "part" / src.name
    simulation = None if res.simulation is None else simulation_data(res.simulation, out)
    at_1pct = res.curve.at(BATCH_MARGIN_FRACTION * mech.X_rev)
    tolerance = cert["vertex_tolerance"]
    return {
        "schema": SCHEMA_ID,
        "generator": {"tool": "squeezeroll", "version": tool_version()},
        "input": {"path": str(part_path), "name": src.name, "sha256": sha256_file(part_path),
                  "copy": copy.relative_to(out).as_posix()},
        "config": config.to_dict(),
        "part": part_summary(part, mech),
        "mechanics": mechanics_summary(part, mech, res.stroke),
        "plan": {**plan_to_dict(plan, mech), "file": "plan.json", "operations_table": operations_data(plan, cert),
                 "oriented_up_to": plan.oriented_up_to(), "class_refusal": res.class_refusal},
        "certificate": {**cert, "file": "certificate.json"},
        "checker": {"status": res.checked[0], "verified": res.checked[0] == 0, "lines": res.checked[1]},
        "friction": {
            "mu_required": cert["mu_required"],
            "mu_required_closed_form": res.certificate.mu_required_closed_form,
            "at_speed": None if res.at_speed is None else res.at_speed.to_dict(),
            "cycle_time_s": res.cycle_time_s,
            "mu_min": pf.mu_min, "mu_min_shortest": pf.mu_min_shortest, "margin": pf.margin,
            "least_friction_plan": {**plan_to_dict(pf.plan, mech), "file": "least_friction_plan.json",
                                    "certificate": lf_cert,
                                    "closed_form": [{"operation": r.operation, "x": r.x,
                                                     "mu_closed_form": r.mu_static}
                                                    for r in (res.least_friction_at_speed.rolls
                                                              if res.least_friction_at_speed else ())]},
            "curve": {**res.curve.to_dict(), "file": "friction_curve.csv"},
            "mu_at_1pct_margin": None if at_1pct is None else at_1pct.mu_min,
            "shortest_least_friction_plan": {"paper_notation": pf.shortest_plan.paper_notation(),
                                             "length": pf.shortest_plan.length,
                                             "operations": [op.to_dict() for op in pf.shortest_plan.operations]},
        },
        "tolerance": {**(tolerance or {}), "breaking_part_file": "breaking_part.json"
                      if tolerance and tolerance["breaking_part"] else None},
        "simulation": simulation,
        "fabricated": fabricated_data(res.fabricated, out),
        "figures": dict(fig),
        "figures_drawn": drawn,
        "figures_skipped": [name for name in FIGURES if fig[name] is None],
        "verdict": {"certified": bool(cert["certified"]) and config.mu_available is not None,
                    "status": verdict_status(cert), "reasons": list(cert["reasons"]),
                    "mu_judged": config.mu_available is not None,
                    "least_friction_plan_certified": bool(lf_cert["certified"]),
                    "simulation_ok": None if not simulation else simulation["ok"],
                    "fabricated_ok": None if res.fabricated is None else
                    res.fabricated["error"] is None and res.fabricated["oriented"] == res.fabricated["parts"]},
    }


def fabricated_data(fab, out):
    """The pipeline's fabricated-part yield (trajectories/pipeline.fabricated_run) for report.json,
    its replay's path relative to the report folder ``out``; None when none were simulated."""
    if fab is None:
        return None
    html = None if not fab.get("html") else Path(fab["html"]).relative_to(Path(out)).as_posix()
    return {**fab, "html": html}


def summary_lines(data):
    """A short human summary of a report (for the command line)."""
    p, m, f, c = data["part"], data["mechanics"], data["friction"], data["certificate"]
    u = p["units"]
    lines = [f"part {p['name']!r} ({u}): {len(p['hull'])} hull vertices, {len(m['states'])} states, "
             f"X_rev = {fmt(m['X_rev'], 6)} {u}",
             f"plan ({data['plan']['start']}): {data['plan']['paper_notation']} (length {data['plan']['length']}); "
             f"{data['plan']['oriented_up_to']}",
             f"plan needs mu = {fmt(f['mu_required'])}; " + margin_words(c["jaw_error_margin"], u)
             + ("" if f["cycle_time_s"] is None else
                f"; cycle time {fmt(f['cycle_time_s'], 3)} s (default trajectory)"),
             f"part's minimum friction coefficient {fmt(f['mu_min'], 6)} with "
             f"{f['least_friction_plan']['paper_notation']} (length {f['least_friction_plan']['length']})"]
    t = data["tolerance"]
    if t.get("vertex_tolerance_guaranteed") is not None:
        b = t["breaking_part"]
        pose = t["pose_within_rad"]
        lines.append(f"guaranteed vertex tolerance {fmt(t['vertex_tolerance_guaranteed'], 4)} {u} (proof"
                     + ("" if pose is None else f": every such part ends within {fmt(pose, 3)} rad of the nominal pose")
                     + f"); smallest breaking vertex error found "
                     f"{'none' if b is None else fmt(b['vertex_error'], 4) + ' ' + u}; "
                     f"held open by: {t['weakest_event']['text']}")
        lines.append(f"guaranteed etch bias {fmt(t['etch_bias_guaranteed'], 4)} {u}, jaw tilt "
                     f"{fmt(t['jaw_tilt_guaranteed_rad'], 4)} rad (proofs)")
    fab = data.get("fabricated")
    if fab is not None:
        lines.append(f"fabricated parts (simulation) FAILED: {fab['error']}" if fab["error"] else
                     f"yield in simulation: {fab['oriented']} of {fab['parts']} parts drawn from the class "
                     f"({fmt(100 * fab['yield'], 3)} %) end in the nominal final pose from every start; worst part "
                     "ends "
                     f"{fmt(fab['worst']['worst_start']['pose_error_rad'], 3)} rad off (limit "
                     f"{fmt(fab['worst']['worst_start']['limit_rad'], 3)}); replay {fab['html']}")
    sim = data.get("simulation")
    if sim is not None and sim.get("html"):
        lines.append(f"simulation replay {sim['html']}")
    lines += data["verdict"]["headline"]
    lines += [f"  - {r}" for r in data["verdict"]["reasons"]]
    return lines
