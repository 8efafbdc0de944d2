"""The figures of a part report (reports/report.py), drawn like the paper's figures.

Each function draws one PNG from numbers computed elsewhere (mechanics, plan, certificate) and
returns what it drew as a dict (for report.json).  Lengths are in the part's units, angles in
radians, friction coefficients dimensionless.

The plan drawing (the paper's Fig. 1: the possible orientations before and after each
operation, with the transitions as arrows) is ``planner.replay.plan_columns`` drawn by
``reports.figures.draw_plan_columns``.
"""
import math

import numpy as np
from matplotlib.patches import Polygon, Rectangle
from matplotlib.ticker import FormatStrFormatter, NullFormatter

from squeezeroll.models.formats.outline import first_crossing
from squeezeroll.planner.replay import plan_columns
from squeezeroll.reports.figures import (PART_EDGE, PART_FACE, break_at_jumps, draw_plan_columns, new_figure,
                                         paper_style, pi_ticks, save_png)

def _state_colors(m):
    import matplotlib
    cmap = matplotlib.colormaps["tab10" if m <= 10 else "tab20"]
    return [cmap(i % cmap.N) for i in range(m)]


# --------------------------------------------------------------------------- the part
def plot_part(part, path):
    """The part's input vertices and its convex hull with vertex and edge numbers (part frame)."""
    with paper_style():
        V, P = part.hull, part.vertices
        fig = new_figure(4.6, 4.0)
        ax = fig.add_subplot(1, 1, 1)
        ax.add_patch(Polygon(V, closed=True, facecolor=PART_FACE, edgecolor=PART_EDGE, lw=1.2,
                             label=f"convex hull ({len(V)} vertices)"))
        inside = np.setdiff1d(np.arange(len(P)), part.hull_index) if part.hull_index is not None else []
        if len(inside) and first_crossing(P) is None:
            ax.add_patch(Polygon(P, closed=True, fill=False, edgecolor="0.35", lw=0.9, ls="--",
                                 label="part outline (vertices in file order)"))
        ax.plot(*P[part.hull_index].T, "o", ms=3, color=PART_EDGE, label="hull vertices v_i")
        if len(inside):
            ax.plot(*P[inside].T, "x", ms=4, color="C3", label=f"input points off the hull ({len(inside)})")
        span = float(np.ptp(V, axis=0).max())
        t = np.roll(V, -1, axis=0) - V  # edge i from v_i to v_i+1
        nrm = np.stack([t[:, 1], -t[:, 0]], axis=1)
        nrm /= np.linalg.norm(nrm, axis=1, keepdims=True)  # outward for a CCW hull
        for i, v in enumerate(V):  # labels outside the outline: a vertex's on its bisector, an edge's off its middle
            out = nrm[i] + nrm[i - 1]
            out /= np.linalg.norm(out) or 1.0
            ax.text(*(v + 0.08 * span * out), f"v{i}", ha="center", va="center", fontsize=7.5, color=PART_EDGE)
            ax.text(*(v + 0.5 * t[i] + 0.06 * span * nrm[i]), f"e{i}", ha="center", va="center", fontsize=7.5,
                    color="C3")
        ax.plot([], [], " ", label="e_i: edge from v_i to v_i+1")
        pad = 0.18 * span
        lo, hi = np.minimum(V.min(axis=0), P.min(axis=0)) - pad, np.maximum(V.max(axis=0), P.max(axis=0)) + pad
        ax.set_xlim(lo[0], hi[0])
        ax.set_ylim(lo[1], hi[1])
        ax.set_aspect("equal")
        ax.set_xlabel(f"x ({part.units})")
        ax.set_ylabel(f"y ({part.units})")
        ax.set_title(f"{part.name}: the part and its convex hull (part frame)")
        ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), frameon=False)
        save_png(fig, path)
    return {"hull_vertices": int(len(V)), "input_vertices": int(len(P)), "off_hull": int(len(inside))}


# --------------------------------------------------------------------------- d(theta) and s(theta)
def plot_functions(part, mech, path, *, samples=3000):
    """(a) the jaw distance d(theta) with states and maxima, (b) the squeeze function s(theta)."""
    with paper_style():
        u = part.units
        theta = np.linspace(0.0, 2 * math.pi, samples, endpoint=False)
        theta = np.unique(np.concatenate([theta, mech.edge_theta, np.mod(mech.max_theta, 2 * math.pi)]))
        fig = new_figure(7.6, 5.0)
        ax, bx = fig.subplots(2, 1, sharex=True)
        d = mech.jaw_distance(theta)
        ax.plot(theta, d, color="k", label="jaw distance d(θ)")
        ax.plot(mech.edge_theta, mech.jaw_distance(mech.edge_theta), "|", ms=8, color="0.45",
                label="edge orientations [e, j]")
        ax.plot(mech.state_theta, mech.jaw_distance(mech.state_theta), "o", ms=4, color="C0", label="states (minima of d)")
        ax.plot(np.mod(mech.max_theta, 2 * math.pi), mech.jaw_distance(mech.max_theta), "v", ms=4, color="C3",
                label="maxima of d")
        for s, (t, (e, j)) in enumerate(zip(mech.state_theta, mech.state_label)):
            ax.annotate(f"{s}", (t, float(mech.jaw_distance(t))), textcoords="offset points", xytext=(0, -10),
                        ha="center", fontsize=6.5, color="C0")
        ax.set_ylabel(f"jaw distance d ({u})")
        ax.set_ylim(0.0, 1.25 * float(d.max()))
        ax.set_title(f"(a) jaw-distance (diameter) function: {mech.num_states} states, X_rev = {mech.X_rev:.4g} {u}")
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False)  # beside the axes: it covers no data
        sq = mech.state_theta[mech.squeeze(theta)]
        bx.plot(*break_at_jumps(theta, sq), color="k", label="squeeze s(θ)")
        bx.plot(theta, theta, ":", color="0.5", lw=0.8, label="identity")
        bx.plot(mech.state_theta, mech.state_theta, "o", ms=3.5, color="C0", label="states (fixed points)")
        bx.set_ylabel("orientation after the squeeze (rad)")
        bx.set_xlabel("part orientation θ (rad)")
        bx.set_title("(b) squeeze function s(θ) (monotone; each basin goes to its state)")
        bx.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False)
        pi_ticks(bx, "x", 0.0, 2 * math.pi)
        pi_ticks(bx, "y", 0.0, 2 * math.pi)
        bx.set_xlim(0.0, 2 * math.pi)
        fig.align_ylabels([ax, bx])
        save_png(fig, path)
    return {"samples": int(len(theta))}


# --------------------------------------------------------------------------- thresholds
def plot_thresholds(part, mech, stroke, rolls, path):
    """Roll outcome of every state over x in [-stroke, stroke]: one row per state, coloured by the
    state roll-then-squeeze ends in, cut at the state's thresholds; the plan's rolls dashed.

    rolls: list of (operation number, x) (x in part units)."""
    with paper_style():
        u = part.units
        m = mech.num_states
        colors = _state_colors(m)
        fig = new_figure(7.0, 1.2 + 0.32 * m)
        ax = fig.add_subplot(1, 1, 1)
        for s in range(m):
            th = float(mech.state_theta[s])
            t = mech.thresholds(th, -stroke, stroke)
            edges = np.concatenate([[-stroke], t, [stroke]])
            for a, b in zip(edges[:-1], edges[1:]):
                if b <= a:
                    continue
                out = int(mech.roll_state(th, 0.5 * (a + b)))
                ax.add_patch(Rectangle((a, s - 0.36), b - a, 0.72, facecolor=colors[out], edgecolor="none",
                                       alpha=0.85))
            ax.plot(t, np.full(len(t), s), "|", ms=11, color="k", mew=0.8)
        at = {}
        for op, x in rolls:  # one line per distinct x, labelled with its operation numbers
            at.setdefault(round(x, 12), []).append(op)
        for k, (x, ops) in enumerate(sorted(at.items())):
            ax.axvline(x, color="k", ls="--", lw=0.9)
            ax.text(x, m - 0.2 + 0.55 * (k % 2), ",".join(map(str, ops)), ha="center", va="bottom", fontsize=6.5,
                    bbox=dict(boxstyle="round,pad=0.15", fc="white", ec="none", alpha=0.9))
        handles = [Rectangle((0, 0), 1, 1, facecolor=colors[s], alpha=0.85,
                             label=f"{s} [{mech.state_label[s][0]},{mech.state_label[s][1]}]") for s in range(m)]
        handles.append(ax.plot([], [], "|", ms=9, color="k", label="threshold")[0])
        if rolls:
            handles.append(ax.plot([], [], "--", color="k", lw=0.9, label="the plan's rolls\n(operation numbers)")[0])
        ax.legend(handles=handles, loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False,
                  title="state after\nroll + squeeze", ncol=1 if m <= 14 else 2)
        ax.set_xlim(-stroke, stroke)
        ax.set_ylim(-0.6, m + (1.4 if rolls else 0.0))
        ax.set_yticks(range(m))
        ax.set_yticklabels([f"{s} [{e},{j}]" for s, (e, j) in enumerate(mech.state_label)])
        ax.grid(axis="y", visible=False)
        ax.set_xlabel(f"upper-jaw translation x ({u}); x > 0 moves the jaw left, the part turns counter-clockwise")
        ax.set_ylabel("state before the roll")
        ax.set_title(f"Roll thresholds of every state within the stroke |x| <= {stroke:.4g} {u}")
        save_png(fig, path)


# --------------------------------------------------------------------------- the plan (Fig. 1)
def plot_plan(part, mech, plan, path, *, title):
    """The paper's Fig. 1 for ``plan``: possible orientations before and after each operation."""
    with paper_style():
        if plan.start == "edges":
            labels = [f"[{e},{j}]" for e, j in mech.edge_orientation_label]
            cols, arrows = plan_columns(mech, mech.edge_theta, labels, plan.operations, "start: every\nedge orientation")
            shown = plan.operations
        else:
            # Start any: the grasp squeeze takes every orientation to one of the states (left column).
            labels = [f"[{e},{j}]" for e, j in mech.state_label]
            shown = plan.operations[1:] if plan.operations and plan.operations[0].kind == "squeeze" \
                else plan.operations
            first = "1: after the\ngrasp squeeze s" if len(shown) < len(plan.operations) else "start"
            cols, arrows = plan_columns(mech, mech.state_theta, labels, shown, first)
            if len(shown) < len(plan.operations):
                for k, col in enumerate(cols[1:], start=2):  # number the columns by operation
                    col.title = f"{k}:" + col.title.split(":", 1)[1]
        rows = max(len(c.thetas) for c in cols)
        fig = new_figure(max(3.0, 1.15 * len(cols) + 0.6), max(2.4, 0.62 * rows + 1.0))
        ax = fig.add_subplot(1, 1, 1)
        draw_plan_columns(ax, part.hull, cols, arrows)
        ax.set_title(title, fontsize=8.5)
        save_png(fig, path)
    return {"columns": len(cols), "rows": rows}


# --------------------------------------------------------------------------- friction
def plot_friction(part, mech, cert, path, *, mu_available=None, mu_min=None, title=""):
    """Grouped bars: the friction each roll needs from each orientation before it (Drake
    contact-wrench bound), the closed form as markers, and the reference levels."""
    with paper_style():
        rolls = cert["rolls"]
        colors = _state_colors(max(mech.num_states, 1))
        fig = new_figure(max(4.5, 1.2 + 1.1 * len(rolls)), 3.4)
        ax = fig.add_subplot(1, 1, 1)
        seen = set()
        top = 0.0
        for k, r in enumerate(rolls):
            entries = r["per_state"]
            w = 0.8 / max(len(entries), 1)
            for i, e in enumerate(entries):
                x = k + (i - 0.5 * (len(entries) - 1)) * w
                mu = e["mu_required"]
                lab = e["state"]
                key = lab if isinstance(lab, int) else "edge"
                color = colors[lab % len(colors)] if isinstance(lab, int) else "0.6"
                ax.bar(x, mu if mu is not None else 0.0, width=0.92 * w, color=color, edgecolor="k", lw=0.3,
                       label=(f"from state {lab} [{mech.state_label[lab][0]},{mech.state_label[lab][1]}]"
                              if isinstance(lab, int) else "from an edge orientation") if key not in seen else None)
                seen.add(key)
                if e.get("mu_closed_form") is not None:
                    ax.plot(x, e["mu_closed_form"], "_", ms=max(4.0, 40 * w), mew=1.4, color="k",
                            label="closed form |cot beta|" if "cf" not in seen else None)
                    seen.add("cf")
                top = max(top, mu or 0.0, e.get("mu_closed_form") or 0.0)
        need = cert.get("mu_required")
        if need is not None:
            ax.axhline(need, color="k", ls=":", lw=1.0, label=f"plan needs mu = {need:.3g}")
        if mu_min is not None:
            ax.axhline(mu_min, color="C2", ls="-.", lw=1.0, label=f"part's minimum mu = {mu_min:.3g}")
        if mu_available is not None:
            ax.axhline(mu_available, color="C3", ls="--", lw=1.2, label=f"jaws' mu = {mu_available:.3g}")
        levels = [v for v in (need, mu_min, mu_available, top) if v is not None]
        ax.set_ylim(0.0, 1.18 * max(levels + [1e-3]))
        ax.set_xticks(range(len(rolls)))
        ax.set_xticklabels([f"op {r['operation']}\nr({r['x']:.2f})" for r in rolls])
        ax.set_xlim(-0.6, len(rolls) - 0.4)
        ax.set_xlabel(f"roll (operation number, translation x in {part.units})")
        ax.set_ylabel("friction coefficient needed (-)")
        ax.set_title(title or "Friction each roll needs from each orientation before it")
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False)
        save_png(fig, path)


def plot_friction_curve(part, mech, curve, path, *, plan_point=None, title=""):
    """The least friction against the required jaw-error margin (verify/friction_curve.py, its JSON
    form): both minima as exact steps on a log margin axis (% of X_rev), sloped steps through their
    exact interior points, and the plan's own point (margin, friction it needs)."""
    with paper_style():
        fig = new_figure(6.4, 3.6)
        ax = fig.add_subplot(1, 1, 1)
        pct = 100.0 / mech.X_rev
        for key, lo_key, color, ls, label in (("mu_min", "mu_min_lo", "C0", "-", "any length"),
                                              ("mu_min_shortest", "mu_min_shortest_lo", "C1", "--",
                                               "among the shortest plans")):
            pts = []  # one polyline, largest margin first; a jump is a vertical segment
            for s in curve["curve"]:
                inner = [(p[0], p[1 if key == "mu_min" else 2]) for p in s["profile"]]
                pts += [(s["margin"], s[key])] + inner[::-1] + [(s["margin_lo"], s[lo_key])]
            m, mu = np.array(pts).T
            ax.plot(m * pct, mu, color=color, ls=ls, lw=1.6, label=label)
        if plan_point is not None and plan_point[0] is not None:
            ax.plot(plan_point[0] * pct, plan_point[1], "o", ms=6, mfc="none", mec="k", mew=1.4,
                    label=f"the plan: margin {plan_point[0]:.3g} {part.units}, mu {plan_point[1]:.3g}")
        ax.set_xscale("log")
        ax.xaxis.set_major_formatter(FormatStrFormatter("%g"))  # plain numbers: no mathtext to parse per part
        ax.xaxis.set_minor_formatter(NullFormatter())
        ax.set_xlabel("required jaw-error margin (% of X_rev = " + f"{mech.X_rev:.4g} {part.units})")
        ax.set_ylabel("least friction coefficient (-)")
        ax.set_title(title or "Least friction against the required jaw-error margin")
        ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False)
        ax.grid(True, which="major", lw=0.3, alpha=0.5)
        save_png(fig, path)
    return {"steps": len(curve["curve"]), "plan_point": plan_point}


def plot_vertex_tolerance(part, tolerance, margin, path, *, title=""):
    """The guaranteed vertex tolerance D against the jaw error e (the certificate's ``tradeoff``,
    part units on both axes) and against the jaw tilt G (``tilt_tradeoff``, rad), with the
    smallest breaking vertex error the adversarial search found (an upper bound on the true
    tolerance at e = G = 0)."""
    with paper_style():
        fig = new_figure(9.6, 3.6)
        ax, ax_g = fig.add_subplot(1, 2, 1), fig.add_subplot(1, 2, 2)
        e = np.array([p["jaw_error"] for p in tolerance["tradeoff"]])
        D = np.array([p["vertex_tolerance"] for p in tolerance["tradeoff"]])
        if len(e):
            ax.plot(e, D, "-", color="C0", lw=1.8, label="guaranteed (proof): every part within D, every "
                                                            "jaw error up to e")
        else:  # a plan without a roll: no jaw error matters, the tolerance is one number
            D = np.array([tolerance["vertex_tolerance_guaranteed"]])
            ax.axhline(D[0], color="C0", lw=1.8, label="guaranteed (proof): every part within D; the plan has "
                                                       "no roll, so no jaw error matters")
        G = np.array([p["jaw_tilt_rad"] for p in tolerance.get("tilt_tradeoff", [])])
        D_G = np.array([p["vertex_tolerance"] for p in tolerance.get("tilt_tradeoff", [])])
        if len(G):
            ax_g.plot(G, D_G, "-", color="C2", lw=1.8, label="guaranteed (proof): every part within D, jaws "
                                                             "tilted by up to G")
        else:
            ax_g.text(0.5, 0.5, "no jaw tilt is proven", ha="center", va="center", transform=ax_g.transAxes)
        b = tolerance.get("breaking_part")
        for a in (ax, ax_g):
            if b is not None:
                a.axhline(b["vertex_error"], color="C3", ls="--", lw=1.2,
                          label=f"smallest breaking vertex error found: {b['vertex_error']:.3g} {part.units}")
        if margin is not None:
            ax.axvline(margin, color="0.4", ls=":", lw=1.0, label=f"jaw-error margin {margin:.3g} {part.units}")
        ax.set_xlabel(f"jaw error e ({part.units})")
        ax_g.set_xlabel("jaw tilt G (rad)")
        top = max([D.max()] + list(D_G) + ([b["vertex_error"]] if b is not None else []))
        for a in (ax, ax_g):
            a.set_ylabel(f"vertex tolerance D ({part.units})")
            a.set_ylim(0, 1.45 * top if top > 0 else 1.0)  # room for the legend above the lines
            a.set_xlim(left=0)
            a.legend(loc="upper right", frameon=True, framealpha=0.9, edgecolor="none", fontsize=7)
            a.grid(True, which="major", lw=0.3, alpha=0.5)
        ax.set_title("against the jaw error")
        ax_g.set_title("against the jaw tilt")
        fig.suptitle(title or "Guaranteed vertex tolerance")
        save_png(fig, path)
    return {"points": len(e), "tilt_points": len(G), "breaking": None if b is None else b["vertex_error"]}
