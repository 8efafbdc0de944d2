"""HTML of a part report (reports/report.py) and of a batch index (reports/batch.py).

Pages are self-contained: inline CSS, no script, no font or file from outside the report
folder; every link is relative.  Text is escaped; numbers are shown with PAGE_DIGITS significant
figures (report.json keeps them all).
"""
import html
import math

from squeezeroll.models.numbers import fmt
from squeezeroll.reports.verdicts import simulation_words, verdict_status
from squeezeroll.verify.checker import NOT_CHECKED, TRUSTED

#: Significant figures of the numbers on a page (report.json keeps them all).
PAGE_DIGITS = 4

CSS = """
body{font-family:Georgia,'DejaVu Serif',serif;max-width:1100px;margin:2em auto;padding:0 1em;color:#1b1b1b;
line-height:1.4}
h1{font-size:1.6em;margin-bottom:.2em}h2{border-bottom:1px solid #ccc;padding-bottom:.2em;margin-top:1.8em}
table{border-collapse:collapse;margin:.6em 0;font-size:.9em}th,td{border:1px solid #ccc;padding:.2em .5em;
text-align:right;vertical-align:top}th{background:#f0f0f0}td.l,th.l{text-align:left}
figure{margin:1em 0}figure img{max-width:100%;border:1px solid #e4e4e4}
figcaption{font-size:.85em;color:#444;margin-top:.3em}
.verdict{display:inline-block;padding:.3em .8em;border-radius:4px;font-weight:bold;color:#fff}
.ok{background:#2d7d32}.bad{background:#b3261e}.na{background:#777}
.headline p{font-size:1.1em;margin:.4em 0}.headline ul{margin:.2em 0}
.small{font-size:.85em;color:#555}code{font-size:.95em}td{overflow-wrap:break-word}nav a{margin-right:.8em}
.side{display:flex;gap:1.5em;flex-wrap:wrap}.side>*{flex:1 1 420px}
"""


def esc(x):
    return html.escape(str(x), quote=True)


def num(x, digits=PAGE_DIGITS):
    """A number (or any cell value) for the page: models.numbers.fmt, escaped."""
    return esc(fmt(x, digits))


def table(header, rows, left=()):
    """An HTML table; columns whose index is in ``left`` are left-aligned; cells are escaped
    unless they are ``Raw``."""
    out = ["<table><tr>" + "".join(f"<th class='l'>{esc(h)}</th>" if i in left else f"<th>{esc(h)}</th>"
                                   for i, h in enumerate(header)) + "</tr>"]
    for row in rows:
        cells = []
        for i, c in enumerate(row):
            text = c.html if isinstance(c, Raw) else num(c)
            cells.append(f"<td class='l'>{text}</td>" if i in left else f"<td>{text}</td>")
        out.append("<tr>" + "".join(cells) + "</tr>")
    return "\n".join(out + ["</table>"])


class Raw:
    """Cell content that is already HTML."""
    def __init__(self, html_text):
        self.html = html_text


def figure(src, alt, caption):
    """A figure with its caption; src None: a line saying that it was not drawn (report --figures)."""
    if src is None:
        return f"<p class='small skipped'>Figure not drawn in this report ({esc(alt)}; report --figures).</p>"
    return (f"<figure><img src='{esc(src)}' alt='{esc(alt)}'>"
            f"<figcaption>{esc(caption)}</figcaption></figure>")


def link(href, text):
    return f"<a href='{esc(href)}'>{esc(text)}</a>"


def page(title, body):
    return ("<!DOCTYPE html>\n<html lang='en'><head><meta charset='utf-8'>"
            f"<meta name='viewport' content='width=device-width, initial-scale=1'><title>{esc(title)}</title>"
            f"<style>{CSS}</style></head><body>\n{body}\n</body></html>\n")


#: The badge of each report verdict (reports.report.verdict_status): its CSS class.
BADGE_CLASS = {"certified": "ok", "not certified": "bad", "friction not judged": "na"}


def verdict_badge(status):
    """The badge of a report verdict: ``certified``, ``not certified`` or ``friction not judged``."""
    return f"<span class='verdict {BADGE_CLASS[status]}'>{esc(status.upper())}</span>"


def margin_cell(margin, u):
    """The jaw-error margin with its unit, or why there is none."""
    return "none: the plan has no roll" if margin is None else f"{num(margin)} {esc(u)}"


def _state(label, mech_states):
    if isinstance(label, int):
        s = mech_states[label]
        return f"state {label} [{s['edge']},{s['jaw']}]"
    return str(label)


def _thresholds(ts, most=6):
    shown = ", ".join(num(t) for t in ts[:most])
    return shown + (f", ... ({len(ts)} in all)" if len(ts) > most else "")


def _largest(ops):
    """The largest value over a simulation's per-operation {lower, upper} records."""
    return max(max(o.values()) for o in ops)


def simulation_table(rows, u):
    """(header, cells) of the per-start simulation rows: the columns every row has, in words
    with units (lengths in part units ``u``)."""
    columns = (("start orientation (rad)", lambda r: r["theta0"]), ("start", lambda r: r["start"]),
               ("planned final state", lambda r: r["predicted_state"]),
               ("simulated final state", lambda r: r["final_state"]),
               ("pose error (deg)", lambda r: r["angle_error_deg"]),
               (f"largest slip burst ({u})", lambda r: _largest(r["op_slip_burst"])),
               (f"burst allowed ({u})", lambda r: r["slip_limit"]),
               (f"largest slip in one operation ({u})", lambda r: _largest(r["op_slip"])),
               (f"slip allowed per operation ({u})", lambda r: r["op_slip_limit"]),
               ("most friction used", lambda r: _largest(r["op_friction_used"])),
               ("result", lambda r: "ok" if r["ok"] else r.get("failure") or "failed"))
    kept = []
    for name, cell in columns:
        try:
            kept.append((name, [cell(r) for r in rows]))
        except (KeyError, TypeError, ValueError):
            continue
    return [name for name, _ in kept], [list(row) for row in zip(*(col for _, col in kept))]


#: How the options of a report read (None: the default, in words).
OPTION_WORDS = {"mu_available": ("jaws' mu {v}", "jaws' mu not given"), "start": ("start {v}", None),
                "objective": ("objective {v}", None), "stroke": ("stroke {v} {u}", "stroke X_rev"),
                "margin": ("least-friction margin {v} {u}", "least-friction margin 1e-3 X_rev"),
                "vertex_tolerance": ("vertex tolerance {v} {u}", "no vertex tolerance asked"),
                "tolerance_samples": ("{v} sampled members per tolerance check", None),
                "units": ("units {v} (--units)", "units from the part file"),
                "simulate": ("simulated", "not simulated"), "fabricated": ("{v} fabricated parts simulated", None),
                "figures": ("figures drawn: {v}", None)}


def options_words(cfg, u="part units"):
    """A report's options in words (``cfg``: PipelineConfig.to_dict)."""
    words = []
    for key, v in cfg.items():
        given, default = OPTION_WORDS.get(key, (f"{key} {{v}}", f"{key} default"))
        if v is None or v is False or (key == "fabricated" and not v):
            if default:
                words.append(default)
        else:
            shown = ", ".join(map(str, v)) or "none" if isinstance(v, (list, tuple)) else num(v)
            words.append(given.format(v=shown, u=u))
    return ", ".join(words)


def render_report(d, sections=()):
    """The report page of report.json data ``d``; ``sections``: further HTML sections, placed
    before the list of files."""
    p, m, plan, cert, f = d["part"], d["mechanics"], d["plan"], d["certificate"], d["friction"]
    u = p["units"]
    states = m["states"]
    lf = f["least_friction_plan"]
    cfg = d["config"]
    fig = d["figures"]
    B = []
    add = B.append
    add(f"<h1>{esc(p['name'])}: squeeze-roll report</h1>")
    add(f"<p class='small'>Part file <code>{esc(d['input']['path'])}</code> (copy: "
        f"{link(d['input']['copy'], d['input']['name'])}, sha256 <code>{esc(d['input']['sha256'][:16])}...</code>); "
        f"squeezeroll {esc(d['generator']['version'])}; lengths in {esc(u)}, angles in rad, friction coefficients "
        "dimensionless.</p>")
    add("<nav>" + " ".join(link(f"#{a}", t) for a, t in (
        ("part", "part"), ("functions", "functions"), ("states", "states"), ("plan", "plan"),
        ("friction", "friction"), ("minimum", "minimum friction"), ("certificate", "certificate"),
        ("simulation", "simulation"), ("files", "files"))) + "</nav>")
    head = d["verdict"]["headline"]
    add(f"<div class='headline'><p>{verdict_badge(d['verdict']['status'])} {esc(head[0].split(': ', 1)[1])}</p>"
        + "<ul>" + "".join(f"<li>{esc(line)}</li>" for line in head[1:]) + "</ul></div>")
    add(table(["quantity", "value"], [
        ["hull vertices / states", f"{len(p['hull'])} / {len(states)}"],
        ["X_rev (full-revolution translation)", Raw(f"{num(m['X_rev'])} {esc(u)}")],
        ["plan (start " + plan["start"] + ")", Raw(f"<code>{esc(plan['paper_notation'])}</code>, length "
                                                   f"{plan['length']}")],
        ["final states", Raw(f"{esc(plan['final_states'])}: {esc(plan['oriented_up_to'])}")],
        ["friction the plan needs", f["mu_required"]],
        ["... at the default trajectory's speeds (edge landings)",
         "none: the plan has no operation" if f["at_speed"] is None else
         Raw(f"{num(f['at_speed']['mu_physical'])} with the part's own inertia, "
             f"{num(f['at_speed']['mu_simulated'])} as simulated (<code>certify --trajectory</code>)")],
        ["part's minimum friction coefficient", Raw(f"{num(f['mu_min'])} with <code>{esc(lf['paper_notation'])}"
                                                    f"</code> (length {lf['length']})")],
        ["jaws' friction coefficient (--mu)", "not given: friction not judged" if cfg["mu_available"] is None
         else cfg["mu_available"]],
        ["jaw-error margin", Raw(margin_cell(cert["jaw_error_margin"], u))],
        ["cycle time of the default trajectory", "none: the plan has no operation" if f["cycle_time_s"] is None
         else Raw(f"{num(f['cycle_time_s'])} s")],
        ["guaranteed vertex tolerance (proof)",
         Raw("-" if d["tolerance"].get("vertex_tolerance_guaranteed") is None else
             f"{num(d['tolerance']['vertex_tolerance_guaranteed'])} {esc(u)}")],
    ], left=(0, 1)))

    # ---------------------------------------------------------------- the part
    add("<h2 id='part'>The part and its convex hull</h2>")
    add("<div class='side'>")
    add(figure(fig["part"], "the part and its hull",
               f"The part {p['name']} in its own frame ({u}): the convex hull (filled) with its vertices v_i "
               "(counter-clockwise from the one with the smallest x, then y) and edges e_i from v_i to v_i+1. "
               "The hull is what the jaws touch; the mass, centre of mass and inertia are the part's own "
               "(its outline, holes out)."))
    add("<div>" + table(["vertex", f"x ({u})", f"y ({u})", "input index"],
                        [[f"v{i}", x, y, p["hull_index"][i]] for i, (x, y) in enumerate(p["hull"])], left=(0,)))
    add(table(["edge", "from", "to", f"length ({u})", "direction (deg)"],
              [[f"e{e['edge']}", f"v{e['from_vertex']}", f"v{e['to_vertex']}", e["length"], e["direction_deg"]]
               for e in p["edges"]], left=(0,)) + "</div></div>")
    add(f"<p>Perimeter {num(p['perimeter'])} {esc(u)} (the hull's), area {num(p['area'])} {esc(u)}<sup>2</sup> "
        f"(the hull's {num(p['hull_area'])} {esc(u)}<sup>2</sup>), centre of mass "
        f"({num(p['centre_of_mass'][0])}, {num(p['centre_of_mass'][1])}) {esc(u)}, thickness "
        f"{num(p['thickness'])} {esc(u)}, density {num(p['density_kg_m3'])} kg/m<sup>3</sup>; symmetry "
        f"{m['symmetry_order']}-fold (shape), {m['mechanical_symmetry_order']}-fold (jaw-distance function).</p>")
    if p["notes"]:
        add("<p>Loading notes:</p><ul>" + "".join(f"<li>{esc(n)}</li>" for n in p["notes"]) + "</ul>")

    # ---------------------------------------------------------------- functions
    add("<h2 id='functions'>Jaw-distance and squeeze functions</h2>")
    add(figure(fig["functions"], "jaw distance and squeeze functions",
               f"(a) The jaw distance d(theta) ({u}) of the hull turned by theta, with its edge orientations "
               "(ticks), its states (strict local minima, numbered) and maxima. (b) The squeeze function: every "
               "orientation in the basin of a state (between two maxima of d) goes to that state."))
    eo = m["edge_orientations"]
    add(f"<p>{len(eo)} edge orientations [e, j] (edge e flat on jaw j: 0 lower, 1 upper), {len(states)} of them "
        "stable:</p>")
    add(table(["[e, j]", "theta (rad)", "theta (deg)", f"d ({u})", "stable", "squeezes to"],
              [[f"[{o['edge']},{o['jaw']}]", o["theta"], o["theta_deg"], o["jaw_distance"], o["stable"],
                _state(o["squeezes_to"], states)] for o in eo], left=(0, 5)))

    # ---------------------------------------------------------------- states and thresholds
    add("<h2 id='states'>States and roll thresholds</h2>")
    add(figure(fig["thresholds"], "roll thresholds of every state",
               f"For each state (row) the state that a roll by x followed by its squeeze ends in (colour), over "
               f"the stroke |x| <= {num(m['stroke'])} {u}; the ticks are the state's thresholds, where the outcome "
               "steps (the part just reaches a maximum of d); the dashed lines are the plan's rolls."))
    add(table(["state", "[e, j]", "theta (rad)", "theta (deg)", f"d ({u})", f"thresholds x > 0 ({u})",
               f"thresholds x < 0 ({u})"],
              [[s["id"], f"[{s['edge']},{s['jaw']}]", s["theta"], s["theta_deg"], s["jaw_distance"],
                _thresholds(s["thresholds_positive"]), _thresholds(s["thresholds_negative"])] for s in states],
              left=(1, 5, 6)))

    # ---------------------------------------------------------------- plan
    add("<h2 id='plan'>The plan</h2>")
    start_words = ("the orientation is unknown: the grasp squeeze comes first" if plan["start"] == "any" else
                   "the part starts in one of its edge orientations")
    add(f"<p>Start <b>{esc(plan['start'])}</b> ({start_words}), "
        f"{esc(plan['roll_set'])} roll set, objective {esc(cfg['objective'])}: <code>{esc(plan['paper_notation'])}"
        f"</code> ({plan['length']} operations, {plan['rolls']} rolls, total travel {num(plan['total_travel'])} "
        f"{esc(u)}). It ends in states {esc(plan['final_states'])}: {esc(plan['oriented_up_to'])}. "
        f"Plan file: {link(plan['file'], plan['file'])}.</p>")
    add(figure(fig["plan"], "the plan drawn like the paper's Fig. 1",
               "Like the paper's Fig. 1: the possible orientations between the jaws before (left) and after each "
               "operation, arrows from each orientation to where the operation takes it, coloured by the state "
               "they end in. Labels [e, j]: edge e flat on jaw j; the dot marks vertex 0."))
    add(table(["operation", "kind", f"x ({u})", f"cell ({u})", "states after", "friction needed"],
              [[r["operation"], r["op"], r["x"],
                "-" if not r["cell"] else f"({num(r['cell'][0])}, {num(r['cell'][1])})",
                esc(r["set_after"]), r.get("mu_required")] for r in plan["operations_table"]], left=(1, 4)))

    # ---------------------------------------------------------------- friction
    add("<h2 id='friction'>Friction each roll needs</h2>")
    add(figure(fig["friction"], "friction each roll needs from each state",
               "Bars: the smallest friction coefficient with which contact forces in the friction cones hold the "
               "part in quasi-static equilibrium over the whole roll from that orientation (Drake contact-wrench "
               "program, certified bisection); black marks: the closed form |cot beta| (two contact forces only). "
               "Lines: what the plan needs (the largest bar), the part's minimum, and the jaws' coefficient."))
    rows = []
    for r in cert["rolls"]:
        for e in r["per_state"]:
            rows.append([r["operation"], r["x"], _state(e["state"], states), e["theta"], e["mu_required"],
                         e.get("mu_closed_form"), e["theta_worst"] % (2 * math.pi), e["achievable"]])
    add(table(["operation", f"x ({u})", "from", "theta (rad)", "mu needed (Drake)", "closed form",
               "worst at theta (rad, mod 2 pi)", "achievable"], rows, left=(2,)))
    add(f"<p>The plan needs mu = <b>{num(f['mu_required'])}</b> (closed form {num(f['mu_required_closed_form'])}); "
        "squeezes need none.</p>")

    # ---------------------------------------------------------------- minimum friction
    add("<h2 id='minimum'>The part's minimum friction coefficient</h2>")
    add(f"<p>Over plans of any length that reach the goal (start {esc(plan['start'])}, jaw-error margin at least "
        f"{num(f['margin'])} {esc(u)}), the least friction any plan needs is <b>{num(f['mu_min'])}</b>, attained by "
        f"<code>{esc(lf['paper_notation'])}</code> ({lf['length']} operations; "
        f"{link(lf['file'], lf['file'])}). Among the shortest plans the least is {num(f['mu_min_shortest'])} with "
        f"<code>{esc(f['shortest_least_friction_plan']['paper_notation'])}</code>. Its certificate: "
        f"{verdict_badge(verdict_status(lf['certificate']))} (Drake bound "
        f"{num(lf['certificate']['mu_required'])}).</p>")
    add(figure(fig["least_friction_plan"], "the least-friction plan",
               "The least-friction plan, drawn like the paper's Fig. 1.")
        + figure(fig["least_friction"], "friction of the least-friction plan",
                 "Friction each roll of the least-friction plan needs from each state before it."))
    add(table(["operation", f"x ({u})", "mu needed (Drake)", "closed form (max over the set)"],
              [[r["operation"], r["x"], r["mu_required"], cf["mu_closed_form"]]
               for r, cf in zip(lf["certificate"]["rolls"], lf["closed_form"])]))

    # ---------------------------------------------------------------- the curve
    cv = f["curve"]
    xrev = d["mechanics"]["X_rev"]
    add("<h2 id='curve'>Friction against jaw accuracy</h2>")
    add(f"<p>A more accurate gripper may use narrower cells and place each roll nearer the inner end of its cell, "
        f"so it needs less friction. The least friction at every required jaw-error margin, from the resolution "
        f"{num(cv['resolution'])} {esc(u)} to the largest margin any plan has ({num(cv['largest_margin'])} {esc(u)}); "
        f"exact at every step's margin, and a range a..b rises from a to b over a sloped step. Also as "
        f"{link(cv['file'], cv['file'])}.</p>")
    add("<div class='side'>" + figure(fig["friction_curve"], "least friction against the required margin",
                                      "Least friction coefficient against the required jaw-error margin; the circle "
                                      "is this report's plan.") + "</div>")

    def span(lo, hi):
        return num(hi) if abs(hi - lo) <= 1e-12 * abs(hi) else f"{num(lo)}..{num(hi)}"
    add(table([f"margin up to ({u})", "% of X_rev", "least mu (any length)", "least mu (shortest)", "shortest length",
               "least-friction plan"],
              [[s["margin"], 100 * s["margin"] / xrev, span(s["mu_min_lo"], s["mu_min"]),
                span(s["mu_min_shortest_lo"], s["mu_min_shortest"]), s["length"],
                Raw(f"<code>{esc(s['plan']['paper_notation'])}</code>")] for s in cv["curve"]], left=(5,)))

    # ---------------------------------------------------------------- certificate
    add("<h2 id='certificate'>Certificate</h2>")
    add(f"<p>{verdict_badge(d['verdict']['status'])} "
        f"{link(cert['file'], cert['file'])}: replayed from {cert['replay']['starts']} {esc(plan['start'])} starts "
        f"to the final set {esc(cert['final_states'])}; the plan needs mu = {num(cert['mu_required'])}"
        + (f", the jaws have {num(cfg['mu_available'])}" if cfg["mu_available"] is not None else
           " (no --mu given: friction not judged)") + ".</p>")
    chk = d["checker"]
    add(f"<p><b>{'VERIFIED by the independent checker' if chk['verified'] else 'Not verified by the independent checker'}"
        f"</b> (<code>squeezeroll check certificate.json</code>: exact rationals and interval arithmetic, sharing no "
        f"code with the planner)" + ("." if chk["verified"] else ": " + esc(chk["lines"][0])) + "</p>")
    if chk["verified"]:  # each claim the checker decided, those it names as not checked and what it trusts
        claims = [line.strip(" -") for line in chk["lines"][1:]]
        add(table(["claim", "independent checker"],
                  [[line[len(NOT_CHECKED):], "not checked"] if line.startswith(NOT_CHECKED) else
                   [line[len(TRUSTED):], "trusted"] if line.startswith(TRUSTED) else [line, "VERIFIED"]
                   for line in claims], left=(0, 1)))
    words = {"orients": "orients the part (one class of its mechanical symmetry, from every start)",
             "records": "the plan's own records are true", "friction": "no roll slips with the jaws' mu",
             "margin": "the jaw-error margin is at least the required one",
             "vertex_tolerance": "the errors of the tolerance class given (--vertex-tolerance, --etch-bias, "
                                 "--jaw-tilt, --jaw-error) change nothing (proof)"}
    add(table(["check", "verdict"],
              [[words[k], "not judged" if not v["judged"] else ("holds" if v["holds"] else "FAILS")]
               for k, v in cert["verdicts"].items()], left=(0, 1)))
    if cert["reasons"]:
        add("<p>Why not:</p><ul>" + "".join(f"<li>{esc(r)}</li>" for r in cert["reasons"]) + "</ul>")
        if not cert["certified"] and lf["certificate"]["certified"]:
            add(f"<p>The least-friction plan <code>{esc(lf['paper_notation'])}</code> is certified: use it "
                "(<code>squeezeroll plan --objective friction</code> gives the shortest with least friction).</p>")
    t = d["tolerance"]
    planned = d["plan"].get("tolerance_class")
    if planned:
        add(f"<p>The plan is the shortest proven for the class asked (vertices within "
            f"{num(planned['vertex_error'])} {esc(u)}; <code>plan --vertex-tolerance</code>).</p>")
    elif d["plan"].get("class_refusal"):
        add(f"<p>No plan is proven for the class asked, so this is the drawing's default plan: "
            f"{esc(d['plan']['class_refusal'])}.</p>")
    rows = [["jaw-error margin (commanded x may err by less)", Raw(margin_cell(cert["jaw_error_margin"], u))]]
    if t.get("vertex_tolerance_guaranteed") is not None:
        b = t["breaking_part"]
        pose = t["pose_within_rad"]
        rows += [["guaranteed vertex tolerance (proof: every part whose hull vertices lie within D of these ends "
                  "within the pose band of the nominal final pose)",
                  Raw(f"{num(t['vertex_tolerance_guaranteed'])} {esc(u)}"
                      + (f", within {num(pose)} rad" if pose is not None else ""))],
                 ["what holds it open", esc(t["weakest_event"]["text"])],
                 ["smallest breaking vertex error found (adversarial search, an upper bound)",
                  Raw("none found" if b is None else
                      f"{num(b['vertex_error'])} {esc(u)}: ends {num(b['pose_error_rad'])} rad off; "
                      f"{link(t['breaking_part_file'], t['breaking_part_file'])}")]]
        for key, name, unit in (("etch_bias", "etch bias (every edge moved along its normal by one b in [-B, B])",
                                 u), ("jaw_tilt", "jaw tilt (the upper face turned by up to G)", "rad")):
            s = t[key]
            found = s.get("breaking")
            rows.append([f"guaranteed {name}",
                         Raw(f"{num(s['guaranteed'])} {esc(unit)}"
                             + (f", within {num(s['pose_within_rad'])} rad" if s["pose_within_rad"] is not None else "")
                             + ("" if not found else f"; smallest breaking found {num(abs(found['value']))} "
                                                     f"{esc(unit)}"))])
        rows += [[f"marginal state [{m['edge']}, {m['jaw']}]", esc(m["why"])] for m in t["marginal_states"]]
        if t.get("sampled"):
            sm = t["sampled"]
            rows.append(["sampled members of the class (evidence)",
                         f"{sm['samples'] - sm['failures']} of {sm['samples']} end in the nominal final pose"])
        fab = d.get("fabricated")
        if fab is not None:
            rows.append(["yield in simulation (fabricated parts drawn from the class, half on its boundary, "
                         "simulated in Drake from every start with the plan's motion)",
                         Raw(f"failed: {esc(fab['error'])}" if fab["error"] else
                             f"{fab['oriented']} of {fab['parts']} parts ({num(100 * fab['yield'], 3)} %) end in the "
                             f"nominal final pose; the worst ends {num(fab['worst']['worst_start']['pose_error_rad'], 3)}"
                             f" rad off (limit {num(fab['worst']['worst_start']['limit_rad'], 3)}); "
                             + (f"meshcat replay of the worst part: {link(fab['html'], fab['html'])}"
                                if fab["html"] else "no replay written"))])
    else:
        rows.append(["guaranteed vertex tolerance", "none: the plan does not orient the part"])
    wl = cert["wells"]
    rows.append(["shallowest well the plan relies on",
                 Raw(f"state {wl['state']} {esc(wl['label'])}: {num(wl['shallowest_depth'])} {esc(u)} "
                     f"({num(100 * wl['relative_to_diameter'], 3)} % of the diameter)")])
    add(table(["check", "result"], rows, left=(0, 1)))
    if d["figures_drawn"].get("vertex_tolerance") or "vertex_tolerance" in d["figures_skipped"]:
        add(figure(d["figures"]["vertex_tolerance"], "guaranteed vertex tolerance against the jaw error",
                   "The guaranteed vertex tolerance against the jaw error (a proof at every point; the dashed "
                   "line is the smallest breaking vertex error found)."))

    # ---------------------------------------------------------------- simulation
    add("<h2 id='simulation'>Simulation</h2>")
    sim = d.get("simulation")
    if sim is None:
        add("<p>Not run: the plan has no operation, nothing moves.</p>" if cfg["simulate"] and not plan["length"]
            else "<p>Not run (give <code>--simulate</code>).</p>")
    elif sim.get("error"):
        add(f"<p><b>Simulation failed</b>: {esc(sim['error'])}</p>")
    else:
        words = simulation_words(d)
        add(f"<p>{esc(words[0].upper() + words[1:])} ({num(sim['time_s'], 3)} s)."
            + (f" Meshcat replay: {link(sim['html'], sim['html'])}." if sim["html"] else " No meshcat replay written.")
            + "</p>")
        rows = sim["per_start"]
        header, cells = simulation_table(rows, u)
        inner = table(header, cells) if rows and header else "<p>(no per-start rows)</p>"
        if sim["html"]:
            add(f"<div class='side'><div>{inner}</div><div><iframe src='{esc(sim['html'])}' title='meshcat replay' "
                "style='width:100%;height:420px;border:1px solid #ccc'></iframe></div></div>")
        else:
            add(inner)

    B.extend(sections)
    # ---------------------------------------------------------------- files
    add("<h2 id='files'>Files</h2><ul>")
    for href, what in (("report.json", "every number on this page"), (plan["file"], "the plan"),
                       (cert["file"], "its certificate"), (lf["file"], "the least-friction plan"),
                       (d["input"]["copy"], "the part file (copy)")):
        add(f"<li>{link(href, href)}: {esc(what)}</li>")
    add("</ul>")
    add(f"<p class='small'>Options: {esc(options_words(cfg, u))}. Made in "
        f"{num(d['time_s'], 3)} s.</p>")
    return page(f"{p['name']}: squeeze-roll report", "\n".join(B))


def render_index(rows, title, config):
    """The batch index page: one row per part (rows: dicts from reports.batch)."""
    options = options_words(config)
    body = [f"<h1>{esc(title)}</h1>",
            f"<p class='small'>{len(rows)} part files; options: {esc(options)}. Also as "
            f"{link('index.csv', 'index.csv')}.</p>"]
    skipped = sorted({r["figures_skipped"] for r in rows if r.get("figures_skipped")})
    if skipped:  # a batch that skips figures says so
        body.append(f"<p class='small'>Figures not drawn in these reports (report --figures): "
                    f"{esc('; '.join(skipped))}.</p>")
    trs = []
    for r in rows:
        name = Raw(link(r["report"], r["file"]) if r.get("report") else esc(r["file"]))
        if r["status"] == "error":
            trs.append([name, Raw(f"<span class='verdict bad'>error</span> {esc(r['error'])}"), "-", "-", "-", "-",
                        "-", "-", "-"])
            continue
        verdict = verdict_badge(r["verdict"])
        trs.append([name, Raw(verdict), r["units"], r["states"], Raw(f"<code>{esc(r['plan'])}</code>"),
                    r["plan_length"], r["mu_required"],
                    Raw(f"{num(r['mu_min'])} (<code>{esc(r['mu_min_plan'])}</code>)"),
                    "-" if r.get("mu_at_1pct_margin") is None else r["mu_at_1pct_margin"]])
    body.append(table(["part", "certified", "units", "states", "plan", "length", "mu needed", "minimum mu (plan)",
                       "friction at 1 % X_rev margin"], trs, left=(0, 1, 4, 7)))
    return page(title, "\n".join(body))
