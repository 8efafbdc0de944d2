"""What to change in a drawing, on a page: the folder ``squeezeroll design -o DIR`` writes, and
the "what to change" section of a part report when a goal it was given fails.

A design folder holds the changed part (``part.json``, its name with the suffix ``_design``),
the same outline as a GDS cell (``part.gds``, vertices on the drawing's grid), its plan
(``plan.json``), the plan's certificate (``cert.json``, bound to ``plan.json``, which ``check``
verifies), ``design.json`` (every number of the answer), ``design.png`` (the drawing with the
change overlaid) and ``index.html``.  Every file is written atomically, index.html last.
"""
from pathlib import Path

import numpy as np
from matplotlib.patches import Polygon

from squeezeroll.models.files import write_atomic, write_json
from squeezeroll.models.formats.gds_write import write_gds
from squeezeroll.planner.plan_file import write_plan
from squeezeroll.reports.figures import PART_EDGE, PART_FACE, new_figure, paper_style, save_png
from squeezeroll.reports.report_html import esc, figure, link, num, page, table

#: The files of a design folder (an existing folder may hold only these).
DESIGN_FILES = ("index.html", "design.json", "design.png", "part.json", "part.gds", "plan.json", "cert.json")
#: The report's drawing of the change, relative to the report folder.
WHAT_TO_CHANGE_FIGURE = "figures/what_to_change.png"
#: How many ranked alternatives a page lists.
TABLE_ROWS = 12


def plot_design(before, after, path):
    """The drawing ``before`` (models.part.Part) filled, the changed drawing ``after`` and its
    convex hull overlaid (part frame, part units)."""
    with paper_style():
        fig = new_figure(5.2, 4.2)
        ax = fig.add_subplot(1, 1, 1)
        ax.add_patch(Polygon(before.vertices, closed=True, facecolor=PART_FACE, edgecolor=PART_EDGE, lw=1.0,
                             label="the drawing"))
        if after is not None:
            ax.add_patch(Polygon(after.vertices, closed=True, fill=False, edgecolor="C3", lw=1.4,
                                 label="the changed drawing"))
            ax.add_patch(Polygon(after.hull, closed=True, fill=False, edgecolor="C3", lw=0.8, ls="--",
                                 label="its convex hull (what the jaws touch)"))
        pts = np.vstack([before.vertices] + ([after.vertices] if after is not None else []))
        pad = 0.12 * float(np.ptp(pts, axis=0).max())
        ax.set_xlim(pts[:, 0].min() - pad, pts[:, 0].max() + pad)
        ax.set_ylim(pts[:, 1].min() - pad, pts[:, 1].max() + pad)
        ax.set_aspect("equal")
        ax.set_xlabel(f"x ({before.units})")
        ax.set_ylabel(f"y ({before.units})")
        ax.set_title(f"{before.name}: what to change (part frame)")
        ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), frameon=False)
        save_png(fig, path)


def _change_words(row, units):
    if not row["changes"]:
        return "none (the drawing)"
    return "; ".join(f"{c['kind']} of {c['where']}, size {c['size']:.4g} {units}" for c in row["changes"])


def alternatives_table(summary):
    """The ranked alternatives as an HTML table (summary: DesignResult.to_dict)."""
    u = summary["units"]
    rows = [[_change_words(r, u), 100 * r["area_change"], r["mu_required"], r["plan_length"],
             r["vertex_tolerance_guaranteed"],
             "-" if r["certified"] is None else r["certified"],
             "yes" if r["failing"] is None else f"no: {r['failing']['goal']}"]
            for r in summary["alternatives"][:TABLE_ROWS]]
    return table(["change", "area change (%)", "mu needed", "operations", f"vertex tolerance ({u})", "certified",
                  "meets the goals"], rows, left=(0, 6))


def _answer_html(summary):
    u = summary["units"]
    goals = "".join(f"<li>{esc(g)}</li>" for g in summary["goals"])
    out = [f"<p>Goals:</p><ul>{goals}</ul>"]
    if not summary["goals_met"]:
        out.append(f"<p><b>No change within the limits meets the goals.</b> {esc(summary['refusal'])}</p>")
    elif not summary["changed"]:
        out.append("<p><b>The drawing already meets every goal</b>: nothing to change.</p>")
    else:
        out.append(f"<p><b>Change:</b> {esc(_change_words(summary, u))} (area change "
                   f"{num(100 * summary['area_change'], 3)} % of the part's area). The changed part needs mu = "
                   f"{num(summary['mu_required'], 4)} with a plan of {summary['plan_length']} operations ending in "
                   f"states {esc(summary['final_states'])}; guaranteed vertex tolerance "
                   f"{num(summary['vertex_tolerance_guaranteed'], 4)} {esc(u)}.</p>")
    if summary["alternatives"]:
        out.append("<p>Alternatives, the smallest area change of each place first (rows not certified were "
                   "judged by the planner and the closed-form friction only):</p>")
        out.append(alternatives_table(summary))
    return "\n".join(out)


def write_design(result, out_dir, judge_check):
    """Write the design folder of ``result`` (design.search.DesignResult with an answer) into
    ``out_dir``; ``judge_check(cert_dict, folder=...)`` is verify.checker.check.  Returns (summary dict with
    the files and the checker's verdict, Path of index.html)."""
    out = Path(out_dir)
    j = result.best.judgement
    part = j.part
    write_json(out / "part.json", part.to_dict())
    write_gds(part, out / "part.gds")
    write_plan(j.plan, out / "plan.json", j.mech)
    cert = j.cert.for_plan_file(out / "plan.json", recorded_as="plan.json").to_dict()
    write_json(out / "cert.json", cert)
    status, lines = judge_check(cert, folder=out)
    plot_design(result.base.judgement.part, part if result.changed else None, out / "design.png")
    summary = {**result.to_dict(), "files": {name: name for name in DESIGN_FILES},
               "check": {"status": status, "verified": status == 0, "lines": lines}}
    write_json(out / "design.json", summary)
    body = [f"<h1>{esc(summary['part'])}: what to change</h1>", _answer_html(summary),
            figure("design.png", "the drawing and the change", "The drawing (filled), the changed drawing (red) "
                                                                "and its convex hull (dashed)."),
            f"<p>The certificate {link('cert.json', 'cert.json')} of {link('plan.json', 'plan.json')}: "
            f"<code>squeezeroll check cert.json</code> says {esc(lines[0])}.</p>",
            "<ul>" + "".join(f"<li>{link(n, n)}</li>" for n in DESIGN_FILES if n != "index.html") + "</ul>",
            f"<p class='small'>{summary['evaluations']} drawings judged in {summary['time_s']:.1f} s.</p>"]
    write_atomic(out / "index.html", page(f"{summary['part']}: what to change", "\n".join(body)))
    return summary, out / "index.html"


def what_to_change(res, out_dir):
    """The report's "what to change" data for a PipelineResult whose certificate fails a goal it
    was given (friction, vertex tolerance): the design search's answer (DesignResult.to_dict) for
    those goals, with the drawing and the change in ``out_dir``/WHAT_TO_CHANGE_FIGURE when there
    is a change; None when every given goal holds."""
    from squeezeroll.design.goals import Goals
    from squeezeroll.design.search import Limits, default_min_feature, design
    from squeezeroll.models.pose_bands import ToleranceClass

    config, cert = res.config, res.certificate
    failing = [name for name in ("friction", "vertex_tolerance") if cert.verdicts[name].judged
               and not cert.verdicts[name].holds]
    if not failing:
        return None
    D = config.vertex_tolerance
    goals = Goals(mu=config.mu_available, start=config.start,
                  tolerance=ToleranceClass(vertex_error=D) if D is not None else None)
    result = design(res.part, goals, Limits(min_feature=default_min_feature(res.part)))
    figure_path = Path(out_dir) / WHAT_TO_CHANGE_FIGURE
    if result.changed:
        plot_design(res.part, result.best.judgement.part, figure_path)
    else:
        figure_path.unlink(missing_ok=True)
    return {**result.to_dict(), "certificate_fails": failing,
            "figure": WHAT_TO_CHANGE_FIGURE if result.changed else None}


def what_to_change_html(section):
    """The report's "what to change" section (``what_to_change``'s data), or '' when it is None."""
    if section is None:
        return ""
    drawing = "" if section["figure"] is None else figure(section["figure"], "the drawing and the change",
                                                          "The drawing (filled), the changed drawing (red) and "
                                                          "its convex hull (dashed).")
    return ("<h2 id='what-to-change'>What to change</h2>"
            f"<p>The certificate fails: {esc(', '.join(section['certificate_fails']))}. The smallest change to the "
            "drawing's hull that meets the goals (squeezeroll design):</p>" + _answer_html(section) + drawing)
