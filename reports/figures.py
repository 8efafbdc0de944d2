"""The paper's figures (Moll, Goldberg, Erdmann, Fearing, ICRA 2002), drawn from our own code.

Every number drawn comes from the mechanics and the planner; nothing is copied from the paper.
The parts and plans come from planner/paper_examples.py, the Fig. 7 sweep from
planner/sweep.py; this module only draws them (the README's prose is figures_readme.py).

- Fig. 1: a plan orienting a random quadrilateral with six states, as columns of possible
  orientations between the jaws with the transitions as arrows.
- Fig. 2: jaw distance d(theta), squeeze s(theta) and roll r_x(theta) of the bundled rectangle.
- Fig. 5: (a) the transition graph of the bundled trapezoid on its edge orientations [e, j];
  (b) one roll from [0, 0], drawn before, after the roll and after its squeeze.
- Fig. 6: the first random pentagon of the seed with ten states that needs four operations
  (start edges), with its plan.
- Fig. 7: CDFs of the shortest plan length of random n-gons, n = 3..12, and the linear plan's
  length against the optimum.

Figures are drawn on ``matplotlib.figure.Figure`` objects (no pyplot state) and written
atomically.
"""
import functools
import io
import math
import textwrap
from pathlib import Path

import matplotlib
import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Circle, FancyArrowPatch, Polygon, Rectangle

from squeezeroll.models.files import write_atomic
from squeezeroll.models.mechanics import rotation
from squeezeroll.planner.paper_examples import RANDOM_PART_SCALE
from squeezeroll.planner.replay import plan_columns
from squeezeroll.planner.sweep import summary_curves

DPI = 200
PAPER_RC = {
    "font.family": "serif", "font.size": 9, "axes.titlesize": 9, "axes.labelsize": 9, "legend.fontsize": 7.5,
    "xtick.labelsize": 8, "ytick.labelsize": 8, "axes.grid": True, "grid.alpha": 0.3, "grid.linewidth": 0.5,
    "axes.spines.top": False, "axes.spines.right": False, "lines.linewidth": 1.2, "mathtext.fontset": "dejavuserif",
}
PART_FACE, PART_EDGE, JAW_COLOR = "#c9d6e8", "#1f3b63", "#6b6b6b"


def new_figure(w, h):
    """A figure w x h inches (no pyplot: nothing global, any backend)."""
    return Figure(figsize=(w, h), dpi=DPI)


def save_png(fig, path):
    """Write ``fig`` to ``path`` as PNG, atomically; returns the path."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=DPI, bbox_inches="tight")
    write_atomic(path, buf.getvalue())
    return Path(path)


def paper_style():
    """A context in which matplotlib draws in the paper style (PAPER_RC)."""
    return matplotlib.rc_context(PAPER_RC)


def _rc(fn):
    """Run a drawing function under the paper style."""
    @functools.wraps(fn)
    def wrapped(*args, **kwargs):
        with paper_style():
            return fn(*args, **kwargs)
    return wrapped


def _caption(fig, text, width=125):
    """A caption under the figure, wrapped to ``width`` characters (mathtext-free)."""
    fig.draw_without_rendering()  # lay out (equal-aspect axes shrink at draw time)
    inv = fig.transFigure.inverted()
    bottom = min(inv.transform(ax.get_tightbbox().p0)[1] for ax in fig.axes)
    fig.text(0.5, bottom - 0.01, "\n".join(textwrap.fill(p, width) for p in text.split("\n")), ha="center",
             va="top", fontsize=7.5)


def pi_ticks(ax, axis, lo, hi):
    """Ticks at the multiples of pi/2 in [lo, hi] (rad) on ``axis`` ("x" or "y"), labelled in pi."""
    k0, k1 = math.ceil(2 * lo / math.pi - 1e-9), math.floor(2 * hi / math.pi + 1e-9)
    ks = list(range(k0, k1 + 1))
    names = {0: "0", 1: "π/2", 2: "π", -1: "−π/2", -2: "−π"}  # plain text: mathtext parsing is slow

    def name(k):
        if k in names:
            return names[k]
        return f"{k // 2}π" if k % 2 == 0 else f"{k}π/2"
    (ax.set_xticks if axis == "x" else ax.set_yticks)([k * math.pi / 2 for k in ks])
    (ax.set_xticklabels if axis == "x" else ax.set_yticklabels)([name(k) for k in ks])


# --------------------------------------------------------------------------- drawing parts
def draw_between_jaws(ax, hull, theta, center, size, label=None, jaw_shift=0.0, color=PART_FACE):
    """Draw ``hull`` ((n, 2), part units) turned by ``theta`` (rad) between two jaws.

    center: (2,) where the part's centroid goes (axes units); size: the part's diameter in
    axes units.  The jaws touch the part's lowest and highest points; jaw_shift moves the
    upper jaw's drawing sideways (axes units).  Returns the (n, 2) drawn vertices.
    """
    V = np.asarray(hull, dtype=float)
    c = V.mean(axis=0)
    diam = float(np.max(np.linalg.norm(V[:, None] - V[None, :], axis=-1)))
    P = (V - c) @ rotation(theta).T * (size / diam) + np.asarray(center)
    lo, hi = P[:, 1].min(), P[:, 1].max()
    half = 0.62 * size
    t = 0.06 * size
    ax.add_patch(Rectangle((center[0] - half, lo - t), 2 * half, t, color=JAW_COLOR, lw=0))
    ax.add_patch(Rectangle((center[0] - half + jaw_shift, hi), 2 * half, t, color=JAW_COLOR, lw=0))
    ax.add_patch(Polygon(P, closed=True, facecolor=color, edgecolor=PART_EDGE, lw=0.8))
    ax.plot(*P[0], "o", ms=1.6, color=PART_EDGE)  # vertex 0 marks the part's handedness
    if label:
        ax.text(center[0], lo - 2.2 * t, label, ha="center", va="top", fontsize=6.5)
    return P


def draw_plan_columns(ax, hull, cols, arrows, cell=1.0):
    """Draw columns of orientations (Column list) with arrows between them on ``ax``."""
    rows = max(len(c.thetas) for c in cols)
    dx, dy, size = 2.3 * cell, 1.25 * cell, 0.72 * cell
    centers = []
    for k, col in enumerate(cols):
        top = 0.5 * (rows - len(col.thetas)) * dy  # centre short columns vertically
        cs = [(k * dx, -(top + i * dy)) for i in range(len(col.thetas))]
        centers.append(cs)
        for (x, y), th, lab in zip(cs, col.thetas, col.labels):
            draw_between_jaws(ax, hull, th, (x, y), size, label=lab)
        ax.text(k * dx, 0.75 * dy, col.title, ha="center", va="bottom", fontsize=7.5)
    cmap = _cmap("tab10")
    for k, pairs in enumerate(arrows):
        for i, j in pairs:
            (x0, y0), (x1, y1) = centers[k][i], centers[k + 1][j]
            ax.add_patch(FancyArrowPatch((x0 + 0.55 * size, y0), (x1 - 0.62 * size, y1), arrowstyle="-|>",
                                         mutation_scale=6, lw=0.7, color=cmap(cols[k + 1].ids[j] % 10),
                                         alpha=0.85, shrinkA=0, shrinkB=0))
    ax.set_xlim(-0.8 * dx, (len(cols) - 1) * dx + 0.8 * dx)
    ax.set_ylim(-(rows - 1) * dy - 0.8 * dy, 1.2 * dy)
    ax.set_aspect("equal")
    ax.axis("off")


def _cmap(name):
    return matplotlib.colormaps[name]


# --------------------------------------------------------------------------- Fig. 1
@_rc
def plot_fig1(path, example):
    """Fig. 1: a plan orienting a polygon, orientations in columns (``example``:
    planner.paper_examples.Fig1Example).  Returns a dict of facts."""
    index, seed, part, mech, plan = example.index, example.seed, example.part, example.mech, example.plan
    labels = [f"[{e},{j}]" for e, j in mech.state_label]
    rolls = plan.operations[1:]
    cols, arrows = plan_columns(mech, mech.state_theta, labels, rolls, "after the\ngrasp squeeze s")
    fig = new_figure(6.2, 5.6)
    ax = fig.add_subplot(1, 1, 1)
    draw_plan_columns(ax, part.hull, cols, arrows)
    roll_text = ", ".join(op.notation() for op in rolls)
    _caption(fig, f"Fig. 1 (recomputed). Random quadrilateral no. {index} of seed {seed} ({part.n} edges, "
             f"{len(mech.edge_theta)} edge orientations, {mech.num_states} of them stable). After the grasp squeeze the part is "
             f"in one of {mech.num_states} orientations (left); the rolls {roll_text} ({part.units}) leave it in "
             f"{len(plan.final_states)} orientations half a turn apart (right), which parallel jaws cannot tell "
             f"apart. Plan {plan.paper_notation()}: {plan.length} operations counting the grasp squeeze (start "
             f"any), {len(rolls)} after it. Labels [e, j]: edge e flat on jaw j; the dot marks vertex 0.", width=100)
    save_png(fig, path)
    return {"index": index, "seed": seed, "states": int(mech.num_states), "plan": plan.paper_notation(),
            "length": plan.length, "rolls": len(rolls), "final_states": plan.final_states,
            "edges_length": example.edges_length}


# --------------------------------------------------------------------------- Fig. 2
def break_at_jumps(theta, y):
    """Break a step curve at its jumps (NaN between) so that no vertical lines are drawn."""
    jump = np.flatnonzero(np.abs(np.diff(y)) > 1e-9) + 1
    return np.insert(theta, jump, np.nan), np.insert(y, jump, np.nan)


@_rc
def plot_fig2(path, example, *, samples=4000):
    """Fig. 2: d(theta), s(theta) and r_x(theta) of a part (``example``:
    planner.paper_examples.Fig2Example).  Returns a dict of facts."""
    part, mech, xs = example.part, example.mech, example.rolls
    u = part.units
    theta = np.linspace(0.0, 2 * math.pi, samples, endpoint=False)
    theta = np.unique(np.concatenate([theta, mech.edge_theta, mech.max_theta % (2 * math.pi)]))
    fig = new_figure(5.0, 6.4)
    axes = fig.subplots(3, 1, sharex=True)
    ax = axes[0]
    ax.plot(theta, mech.jaw_distance(theta), color="k")
    ax.plot(mech.state_theta, mech.jaw_distance(mech.state_theta), "o", ms=3.5, color="C0", label="states (minima of d)")
    ax.plot(np.mod(mech.max_theta, 2 * math.pi), mech.jaw_distance(mech.max_theta), "v", ms=3.5, color="C3",
            label="maxima of d")
    ax.set_ylabel(f"jaw distance d ({u})")
    ax.set_ylim(0, 1.3 * float(mech.jaw_distance(mech.max_theta).max()))
    ax.set_title(f"(a) diameter function of the {part.name} "
                 f"({np.ptp(part.hull[:, 0]):g} x {np.ptp(part.hull[:, 1]):g} {u})")
    ax.legend(loc="upper center", ncol=2, framealpha=0.9)
    ax = axes[1]
    ax.plot(*break_at_jumps(theta, mech.squeeze_theta(theta)), color="k", label=r"$s(\theta)$")
    ax.plot(theta, theta, ":", color="0.5", lw=0.8, label=r"identity")
    ax.set_ylabel("orientation after (rad)")
    ax.set_title(r"(b) squeeze function $s(\theta)$ (monotone)")
    ax.legend(loc="upper left", framealpha=0.9)
    pi_ticks(ax, "y", 0.0, 2 * math.pi)
    ax = axes[2]
    for x, color in zip(xs, ("C0", "C1")):
        ax.plot(*break_at_jumps(theta, mech.roll_squeeze_theta(theta, x)), color=color,
                label=rf"$r_{{{x:g}}}(\theta)$, x = {x:g} {u}")
    ax.plot(theta, theta, ":", color="0.5", lw=0.8)
    ax.set_ylabel("orientation after (rad)")
    ax.set_xlabel(r"part orientation $\theta$ (rad)")
    ax.set_title(r"(c) roll functions $r_x(\theta)$: roll by x, then squeeze (monotone)")
    ax.legend(loc="upper left", framealpha=0.9)
    pi_ticks(ax, "y", 0.0, 4 * math.pi)
    pi_ticks(ax, "x", 0.0, 2 * math.pi)
    ax.set_xlim(0, 2 * math.pi)
    fig.align_ylabels(axes)
    save_png(fig, path)
    return {"part": part.name, "states": int(mech.num_states), "X_rev": mech.X_rev, "rolls": list(xs)}


# --------------------------------------------------------------------------- Fig. 5
@_rc
def plot_fig5(path, example):
    """Fig. 5: (a) transition graph on the edge orientations, (b) one roll transition
    (``example``: planner.paper_examples.Fig5Example).  Returns a dict of facts."""
    part, mech, graph = example.part, example.mech, example.graph
    u = part.units
    maps = graph.rolls
    labels = [f"[{e},{j}]" for e, j in mech.edge_orientation_label]
    K = len(graph.nodes)
    stable = {k for k, n in enumerate(graph.nodes) if n["state"] is not None}
    fig = new_figure(7.2, 6.0)
    gs = fig.add_gridspec(2, 3, height_ratios=[2.3, 1.0], hspace=0.12, wspace=0.05)
    ax = fig.add_subplot(gs[0, :])
    # Nodes evenly spaced on a circle in theta order, clockwise from the top.
    ang = math.pi / 2 - 2 * math.pi * np.arange(K) / K
    P = np.column_stack([np.cos(ang), np.sin(ang)])
    node = 0.11  # node radius, axes units
    # One arrow per squeeze, and one per ordered pair of nodes, labelled with the roll functions.
    pairs = {}
    for e in graph.edges:
        if e.op == "squeeze":
            ax.add_patch(FancyArrowPatch(P[e.src], P[e.dst], arrowstyle="-|>", mutation_scale=10, lw=1.1,
                                         color="0.3", ls="--", shrinkA=11, shrinkB=11,
                                         connectionstyle="arc3,rad=0.2"))
        else:
            pairs.setdefault((e.src, e.dst), []).append(e.roll + 1)
    rad = 0.18
    for (s, t), which in sorted(pairs.items()):
        a, b = P[s], P[t]
        ax.add_patch(FancyArrowPatch(a, b, arrowstyle="-|>", mutation_scale=10, lw=1.0, color="C0",
                                     shrinkA=11, shrinkB=11, connectionstyle=f"arc3,rad={rad}"))
        d = b - a
        mid = 0.5 * (a + b) + 0.5 * rad * np.array([d[1], -d[0]])
        ax.text(*mid, ",".join(str(c) for c in which), fontsize=6, ha="center", va="center", color="C0",
                bbox=dict(boxstyle="round,pad=0.12", fc="white", ec="none", alpha=0.9), zorder=5)
    handles = [ax.plot([], [], color="C0", label=rf"{c}: $r_{{{x:.2f}}}$, x in ({lo:.2f}, {hi:.2f}) {u}")[0]
               for c, (x, lo, hi, image) in enumerate(maps, start=1)]
    handles.append(ax.plot([], [], "--", color="0.3", label="s: squeeze from an unstable orientation")[0])
    for k in range(K):
        ax.add_patch(Circle(P[k], node, facecolor=PART_FACE if k in stable else "white", edgecolor=PART_EDGE,
                            lw=1.0, zorder=3))
        ax.text(*P[k], labels[k], ha="center", va="center", fontsize=7, zorder=4)
        ax.text(*(1.33 * P[k]), rf"$\theta$ = {mech.edge_theta[k]:.2f}", ha="center", va="center", fontsize=6,
                color="0.35")
    ax.legend(handles=handles, loc="center left", bbox_to_anchor=(1.0, 0.5), frameon=False,
              title="distinct roll functions\n(arrow labels)")
    ax.set_aspect("equal")
    ax.set_xlim(-1.5, 1.5)
    ax.set_ylim(-1.45, 1.45)
    ax.axis("off")
    ax.set_title(f"(a) transition graph of the {part.name}: nodes are its edge orientations [e, j] "
                 f"(filled: the {mech.num_states} states)", fontsize=8)
    # (b) the chosen roll.
    x = example.roll[0]
    s0, s1 = example.from_state, example.to_state
    th0 = mech.state_theta[s0]
    th1, t, mark = example.theta1, example.t, example.mark
    poses = [(th0, -rotation(th0) @ mech.hull[mech.contact_points(th0, np.sign(x))[0]], mark + np.array([x, 0.0]),
              f"state [{mech.state_label[s0][0]},{mech.state_label[s0][1]}]"),
             (th1, t, mark, f"after rolling by x = {x:.2f} {u}"),
             (mech.state_theta[s1], None, None,
              f"after the squeeze: [{mech.state_label[s1][0]},{mech.state_label[s1][1]}]")]
    size = float(np.max(np.linalg.norm(mech.hull[:, None] - mech.hull[None, :], axis=-1)))
    lim_x = (-1.3 * size - abs(x), 1.3 * size + abs(x))
    for i, (th, tt, mk, title) in enumerate(poses):
        axb = fig.add_subplot(gs[1, i])
        if tt is None:  # the squeeze turns the part in place: keep its centroid's x
            prev = (rotation(th1) @ mech.hull.T).T + t
            Q = (rotation(th) @ mech.hull.T).T
            Q = Q + np.array([prev[:, 0].mean() - Q[:, 0].mean(), -Q[:, 1].min()])
        else:
            Q = (rotation(th) @ mech.hull.T).T + tt
        top = Q[:, 1].max()
        axb.add_patch(Rectangle((lim_x[0], -0.08 * size), lim_x[1] - lim_x[0], 0.08 * size, color=JAW_COLOR, lw=0))
        shift = -x if i else 0.0
        axb.add_patch(Rectangle((lim_x[0] + 0.3 * size + shift, top), lim_x[1] - lim_x[0] - 0.6 * size,
                                0.08 * size, color=JAW_COLOR, lw=0))
        axb.add_patch(Polygon(Q, closed=True, facecolor=PART_FACE, edgecolor=PART_EDGE, lw=1.0))
        for vi, q in enumerate(Q):
            axb.text(*q, str(vi), fontsize=5.5, color=PART_EDGE, ha="center", va="center",
                     bbox=dict(boxstyle="circle,pad=0.1", fc="white", ec="none", alpha=0.7))
        if mk is not None:
            axb.plot(mk[0], top + 0.08 * size, "v", ms=4, color="C3")
        if i == 1:
            axb.annotate("", xy=(mark[0], top + 0.25 * size), xytext=(mark[0] + x, top + 0.25 * size),
                         arrowprops=dict(arrowstyle="-|>", color="C3", lw=1.0))
        axb.set_xlim(*lim_x)
        axb.set_ylim(-0.3 * size, 1.4 * size)
        axb.set_aspect("equal")
        axb.set_xlabel(f"x ({u})", fontsize=7)
        axb.tick_params(labelsize=6)
        axb.grid(False)
        axb.set_title(title, fontsize=7.5)
        if i:
            axb.set_yticklabels([])
        else:
            axb.set_ylabel(f"y ({u})", fontsize=7)
    _caption(fig, f"Fig. 5 (recomputed). (a) Squeeze arrows (dashed) go from each unstable edge orientation to "
             f"the state of its basin; roll arrows are labelled with the distinct roll functions 1..{len(maps)} "
             f"(on the states, |x| <= X_rev = {mech.X_rev:.2f} {u}) that take one state to another; a roll that "
             f"leaves a state in place draws no arrow. (b) Transition from state "
             f"[{mech.state_label[s0][0]}, {mech.state_label[s0][1]}] to "
             f"[{mech.state_label[s1][0]}, {mech.state_label[s1][1]}]: the upper jaw moves by x = {x:.2f} {u} "
             f"({'to the left' if x > 0 else 'to the right'}; red marker: the jaw point that first touched the "
             "part), the part rolls on both jaws without slip, then the squeeze that ends every roll settles it. "
             "Vertex numbers as in the part file's hull.", width=120)
    save_png(fig, path)
    return {"part": part.name, "edge_orientations": K, "states": int(mech.num_states), "roll_maps": len(maps),
            "roll": x, "from": list(mech.state_label[s0]), "to": list(mech.state_label[s1])}


# --------------------------------------------------------------------------- Fig. 6
@_rc
def plot_fig6(path, example):
    """Fig. 6: the pentagon found by search, with its plan (start edges; ``example``:
    planner.paper_examples.Fig6Example).  Returns a dict of facts."""
    index, seed, searched = example.index, example.seed, example.searched
    part, mech, plan, plan_any = example.part, example.mech, example.plan, example.plan_any
    labels = [f"[{e},{j}]" for e, j in mech.edge_orientation_label]
    cols, arrows = plan_columns(mech, mech.edge_theta, labels, plan.operations, "start: every\nedge orientation")
    fig = new_figure(8.2, 7.4)
    gs = fig.add_gridspec(1, 2, width_ratios=[1.0, 3.2], wspace=0.02)
    ax = fig.add_subplot(gs[0, 0])
    V = part.hull
    ax.add_patch(Polygon(V, closed=True, facecolor=PART_FACE, edgecolor=PART_EDGE, lw=1.2))
    c = V.mean(axis=0)
    for i, v in enumerate(V):
        ax.text(*(c + 1.13 * (v - c)), f"v{i}", ha="center", va="center", fontsize=7)
        mid = 0.5 * (v + V[(i + 1) % len(V)])
        ax.text(*(c + 0.82 * (mid - c)), f"e{i}", ha="center", va="center", fontsize=7, color="C3")
    ax.set_aspect("equal")
    pad = 0.25 * np.ptp(V, axis=0).max()
    ax.set_xlim(V[:, 0].min() - pad, V[:, 0].max() + pad)
    ax.set_ylim(V[:, 1].min() - pad, V[:, 1].max() + pad)
    ax.set_xlabel(f"x ({part.units})")
    ax.set_ylabel(f"y ({part.units})")
    ax.set_title("the part (part frame)")
    ax2 = fig.add_subplot(gs[0, 1])
    draw_plan_columns(ax2, V, cols, arrows)
    _caption(fig, f"Fig. 6 (recomputed). Random pentagon no. {index} of seed {seed}, scaled to "
             f"{RANDOM_PART_SCALE:g} {part.units} per generator unit: the first of the seed's pentagons "
             f"(searched {searched}) with {mech.num_states} states (every edge orientation stable, so a squeeze does "
             f"nothing) whose shortest plan has {plan.length} operations (start edges). Plan: "
             f"{plan.paper_notation()} ({part.units}), jaw-error margin {plan.jaw_error_margin:.2f} {part.units}. "
             f"From an unknown orientation (start any) the grasp squeeze comes first: "
             f"{plan_any.paper_notation()}, {plan_any.length} operations. Final states "
             f"{plan.final_states}, half a turn apart.", width=130)
    save_png(fig, path)
    return {"index": index, "seed": seed, "searched": searched, "states": int(mech.num_states),
            "plan": plan.paper_notation(), "length_edges": plan.length, "length_any": plan_any.length,
            "plan_any": plan_any.paper_notation(), "final_states": plan.final_states,
            "matches_bundled": example.matches_bundled, "margin": plan.jaw_error_margin,
            "paper_edges_length": example.paper_edges_length}


# --------------------------------------------------------------------------- Fig. 7
@_rc
def plot_fig7(summary, out_dir):
    """fig7.png (CDF per convention, one curve per n) and fig7_linear.png.  Returns the paths."""
    out = Path(out_dir)
    starts, roll_sets = summary["starts"], summary["roll_sets"]
    sizes = summary["sizes"]
    top = summary["max_length"]
    cmap = _cmap("viridis")
    fig = new_figure(3.4 * len(roll_sets) + 1.3, 2.9 * len(starts))
    axes = np.atleast_2d(fig.subplots(len(starts), len(roll_sets), sharex=True, sharey=True, squeeze=False))
    k = np.arange(0, top + 1)
    for r, start in enumerate(starts):
        for c, roll_set in enumerate(roll_sets):
            ax = axes[r, c]
            for cu in summary_curves(summary, start, roll_set):
                color = cmap((cu["n"] - sizes[0]) / max(1, sizes[-1] - sizes[0]))
                ax.plot(k, [0.0] + cu["cdf"], "-o", ms=2.6, color=color, label=f"n = {cu['n']}")
            ax.set_title(f"start {start}, {roll_set} roll set"
                         + (" (grasp squeeze counted)" if start == "any" else ""))
            ax.set_ylim(0, 1.02)
            ax.set_xlim(0, top + 0.3)
            ax.set_xticks(k)
            if r == len(starts) - 1:
                ax.set_xlabel("number of operations")
            if c == 0:
                ax.set_ylabel("fraction of parts oriented")
    axes[0, -1].legend(loc="center left", bbox_to_anchor=(1.02, 0.0 if len(starts) > 1 else 0.5), frameon=False,
                       title="vertices")
    fig.suptitle(f"Fig. 7 (recomputed): CDF of the shortest plan length, {summary['samples']} random "
                 f"polygons per n (seed {summary['seed']})", fontsize=9)
    p7 = save_png(fig, out / "fig7.png")
    fig = new_figure(5.2, 3.6)
    ax = fig.add_subplot(1, 1, 1)
    ns = np.array(sizes)
    lin = {row["n"]: row for row in summary["linear"]}
    ax.plot(ns, ns, ":", color="0.4", label="paper: n - 1 rolls + squeeze = n")
    ax.plot(ns, [lin[n]["mean"] for n in sizes], "-s", color="k", ms=3.5, label="linear plan (mean, ours)")
    ax.fill_between(ns, [min(i for i, c in enumerate(lin[n]["counts"]) if c) for n in sizes],
                    [lin[n]["max"] for n in sizes], color="0.6", alpha=0.2, lw=0, label="linear plan (min-max)")
    styles = {"any": "-", "edges": "--"}
    for i, (start, roll_set) in enumerate((s, r) for s in starts for r in roll_sets):
        cs = sorted(summary_curves(summary, start, roll_set), key=lambda cu: cu["n"])
        ax.plot([cu["n"] for cu in cs], [cu["mean"] for cu in cs], styles[start], marker="o", ms=3,
                color=f"C{i}", label=f"shortest, start {start}, {roll_set} (mean)")
    ax.set_xlabel("number of vertices n")
    ax.set_ylabel("number of operations")
    ax.set_xticks(ns)
    ax.set_title("The paper's linear plan vs the shortest plan")
    ax.legend(loc="upper left", frameon=False)
    pl = save_png(fig, out / "fig7_linear.png")
    return p7, pl
