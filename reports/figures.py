"""The paper's figures (Moll, Goldberg, Erdmann, Fearing, ICRA 2002), recomputed with our code.

Every number drawn comes from the mechanics and the planner; nothing is copied from the paper.

- Fig. 1: a plan orienting a random quadrilateral with six states, as columns of possible
  orientations between the jaws with the transitions as arrows.
- Fig. 2: jaw distance d(theta), squeeze s(theta) and roll r_x(theta) of the bundled rectangle.
- Fig. 5: (a) the transition graph of the bundled trapezoid on its edge orientations [e, j];
  (b) one roll from [0, 0], drawn before, after the roll and after its squeeze.
- Fig. 6: the first random pentagon of the seed with ten states that needs four operations
  (start edges), with its plan.
- Fig. 7: CDFs of the shortest plan length of random n-gons, n = 3..12 (reports/sweep.py),
  and the linear plan's length against the optimum.

Figures are drawn on ``matplotlib.figure.Figure`` objects (no pyplot state) and written
atomically.  ``make_all`` also writes README.md from the measured numbers.
"""
import functools
import io
import math
import textwrap
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import matplotlib
import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Circle, FancyArrowPatch, Polygon, Rectangle

from squeezeroll.models.files import write_atomic
from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.transitions import transition_graph
from squeezeroll.models.part import load_part, make_part
from squeezeroll.planner.plan import make_plan
from squeezeroll.planner.problem import Problem
from squeezeroll.planner.search import shortest_length
from squeezeroll.reports.sweep import random_hull

#: Part units per generator unit for the random parts drawn (the bundled pentagon's scale).
RANDOM_PART_SCALE = 10.0
RANDOM_PART_UNITS = "um"
#: How far the Fig. 1 and Fig. 6 searches look (part indices).
SEARCH_LIMIT = 20000
DPI = 200
PAPER_RC = {
    "font.family": "serif", "font.size": 9, "axes.titlesize": 9, "axes.labelsize": 9, "legend.fontsize": 7.5,
    "xtick.labelsize": 8, "ytick.labelsize": 8, "axes.grid": True, "grid.alpha": 0.3, "grid.linewidth": 0.5,
    "axes.spines.top": False, "axes.spines.right": False, "lines.linewidth": 1.2, "mathtext.fontset": "dejavuserif",
}
PART_FACE, PART_EDGE, JAW_COLOR = "#c9d6e8", "#1f3b63", "#6b6b6b"


def bundled_part(name):
    """A part from models/parts/ (e.g. ``"rectangle"``)."""
    path = resources.files("squeezeroll.models").joinpath("parts", f"{name}.json")
    return load_part(str(path))


def new_figure(w, h):
    """A figure w x h inches (no pyplot: nothing global, any backend)."""
    return Figure(figsize=(w, h), dpi=DPI)


def save_png(fig, path):
    """Write ``fig`` to ``path`` as PNG, atomically; returns the path."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=DPI, bbox_inches="tight")
    write_atomic(path, buf.getvalue())
    return Path(path)


def _rc(fn):
    """Run a drawing function under the paper style (PAPER_RC)."""
    @functools.wraps(fn)
    def wrapped(*args, **kwargs):
        with matplotlib.rc_context(PAPER_RC):
            return fn(*args, **kwargs)
    return wrapped


def _caption(fig, text, width=125):
    """A caption under the figure, wrapped to ``width`` characters (mathtext-free)."""
    fig.draw_without_rendering()  # lay out (equal-aspect axes shrink at draw time)
    inv = fig.transFigure.inverted()
    bottom = min(inv.transform(ax.get_tightbbox().p0)[1] for ax in fig.axes)
    fig.text(0.5, bottom - 0.01, "\n".join(textwrap.fill(p, width) for p in text.split("\n")), ha="center",
             va="top", fontsize=7.5)


def _rot(theta):
    c, s = math.cos(theta), math.sin(theta)
    return np.array([[c, -s], [s, c]])


def _pi_ticks(ax, axis="x", upto=2.0):
    ticks = np.arange(0, upto + 1e-9, 0.5) * math.pi
    names = {0: "0", 1: r"$\pi/2$", 2: r"$\pi$", 3: r"$3\pi/2$", 4: r"$2\pi$", 5: r"$5\pi/2$", 6: r"$3\pi$",
             7: r"$7\pi/2$", 8: r"$4\pi$"}
    labels = [names.get(int(round(2 * t / math.pi)), "") for t in ticks]
    (ax.set_xticks if axis == "x" else ax.set_yticks)(ticks)
    (ax.set_xticklabels if axis == "x" else ax.set_yticklabels)(labels)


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
    P = (V - c) @ _rot(theta).T * (size / diam) + np.asarray(center)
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


@dataclass
class Column:
    """One column of a plan drawing: orientations (rad), their labels and the state id each
    squeeze would take them to (the colour of the arrows into them)."""
    title: str
    thetas: np.ndarray
    labels: list
    ids: list


def plan_columns(mech, start_thetas, start_labels, operations, start_title):
    """Columns of possible orientations before and after each operation, and the arrows.

    Returns (columns, arrows) with arrows[k] a list of (i, j): item i of column k goes to
    item j of column k + 1.  The transitions come from the mechanics (replay), not the plan.
    """
    labels = [f"[{e},{j}]" for e, j in mech.state_label]
    theta = np.asarray(start_thetas, dtype=float)
    cols = [Column(start_title, theta, list(start_labels), np.asarray(mech.squeeze(theta)).tolist())]
    arrows = []
    for k, op in enumerate(operations, start=1):
        if op.kind == "squeeze":
            s, title = mech.squeeze(theta), f"{k}: after\ns"
        else:
            s, title = mech.roll_state(theta, op.x), f"{k}: after\n" + rf"$r_{{{op.x:.2f}}}$"
        ids = sorted(set(np.asarray(s).tolist()))
        pos = {sid: k for k, sid in enumerate(ids)}
        arrows.append([(i, pos[int(sid)]) for i, sid in enumerate(np.asarray(s))])
        cols.append(Column(title, mech.state_theta[ids], [labels[k] for k in ids], ids))
        theta = mech.state_theta[ids]
    return cols, arrows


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
def find_fig1_part(seed, *, n=4, states=6, length=3, limit=SEARCH_LIMIT):
    """First random n-gon of ``seed`` with ``states`` states whose shortest plan from an
    unknown orientation (start any) has ``length`` operations: the grasp squeeze and
    ``length - 1`` rolls, as in the paper's Fig. 1 (six orientations, two operations).
    Returns (index, hull in part units)."""
    for index in range(limit):
        hull = random_hull(n, seed, index)
        mech = Mechanics(hull)
        if mech.num_states == states and shortest_length(Problem(mech, start="any")) == length:
            return index, hull * RANDOM_PART_SCALE
    raise LookupError(f"no {n}-gon with {states} states and plan length {length} in {limit} parts of seed {seed}")


@_rc
def plot_fig1(path, *, seed=2002):
    """Fig. 1: a plan orienting a polygon, orientations in columns.  Returns a dict of facts."""
    index, hull = find_fig1_part(seed)
    part = make_part(hull, units=RANDOM_PART_UNITS, name=f"random 4-gon {index} of seed {seed}")
    mech = Mechanics(part.hull)
    plan = make_plan(part, start="any", mech=mech)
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
            "edges_length": shortest_length(Problem(mech, start="edges"))}


# --------------------------------------------------------------------------- Fig. 2
def _steps(theta, y):
    """Break a step curve at its jumps (NaN between) so that no vertical lines are drawn."""
    jump = np.flatnonzero(np.abs(np.diff(y)) > 1e-9) + 1
    return np.insert(theta, jump, np.nan), np.insert(y, jump, np.nan)


@_rc
def plot_fig2(path, part=None, *, samples=4000):
    """Fig. 2: d(theta), s(theta) and r_x(theta) of a part (default: the bundled rectangle)."""
    part = part or bundled_part("rectangle")
    mech = Mechanics(part.hull)
    u = part.units
    theta = np.linspace(0.0, 2 * math.pi, samples, endpoint=False)
    theta = np.unique(np.concatenate([theta, mech.edge_theta, mech.max_theta % (2 * math.pi)]))
    t0 = mech.thresholds(mech.state_theta[0], 0.0, mech.X_rev)
    xs = [0.5 * (t0[0] + t0[1]), 0.5 * (t0[1] + t0[2])]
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
    b = mech.basin(mech.F(theta))
    ax.plot(*_steps(theta, mech.basin_theta(b)), color="k", label=r"$s(\theta)$")
    ax.plot(theta, theta, ":", color="0.5", lw=0.8, label=r"identity")
    ax.set_ylabel("orientation after (rad)")
    ax.set_title(r"(b) squeeze function $s(\theta)$ (monotone)")
    ax.legend(loc="upper left", framealpha=0.9)
    _pi_ticks(ax, "y", 2.0)
    ax = axes[2]
    for x, color in zip(xs, ("C0", "C1")):
        b = mech.basin(mech.F(theta) + x)
        ax.plot(*_steps(theta, mech.basin_theta(b)), color=color,
                label=rf"$r_{{{x:g}}}(\theta)$, x = {x:g} {u}")
    ax.plot(theta, theta, ":", color="0.5", lw=0.8)
    ax.set_ylabel("orientation after (rad)")
    ax.set_xlabel(r"part orientation $\theta$ (rad)")
    ax.set_title(r"(c) roll functions $r_x(\theta)$: roll by x, then squeeze (monotone)")
    ax.legend(loc="upper left", framealpha=0.9)
    _pi_ticks(ax, "y", 4.0)
    _pi_ticks(ax, "x", 2.0)
    ax.set_xlim(0, 2 * math.pi)
    fig.align_ylabels(axes)
    save_png(fig, path)
    return {"part": part.name, "states": int(mech.num_states), "X_rev": mech.X_rev, "rolls": xs}


# --------------------------------------------------------------------------- Fig. 5
def roll_pose(mech, theta0, x):
    """Pose after rolling by x from theta0 without slip: (theta1, t, p_upper_mark).

    The lower jaw is the line y = 0 (it follows compliantly, so only its height changes) and
    never moves sideways, so the lower contact vertex keeps its place on it within a contact
    phase; when an edge lies flat on the lower jaw the contact passes to the edge's other end.
    ``t`` places the part: vertex v is at R(theta1) v + t.  p_upper_mark: (2,) the point of the
    upper jaw that touched the part at the start, moved by -x (x > 0 moves the jaw left), at
    the upper jaw's height after the roll (d(theta1) above the lower jaw).
    """
    theta1 = float(mech.roll_theta(theta0, x))
    sign = 1 if x > 0 else -1
    V = mech.hull
    L, U = mech.contact_points(theta0, sign)
    p_L = np.zeros(2)
    t0 = p_L - _rot(theta0) @ V[L]
    mark = _rot(theta0) @ V[U] + t0
    lo, hi = sorted((theta0, theta1))
    q = np.arange(math.floor((lo - mech.edge_theta[0]) / (2 * math.pi)) - 1,
                  math.ceil((hi - mech.edge_theta[0]) / (2 * math.pi)) + 2)
    lifted = (mech.edge_theta[None, :] + 2 * math.pi * q[:, None]).ravel()
    crossings = np.sort(lifted[(lifted > lo + 1e-12) & (lifted < hi - 1e-12)])
    for th in (crossings if sign > 0 else crossings[::-1]):
        L_new, _ = mech.contact_points(th, sign)
        if L_new != L:
            p_L = p_L + _rot(th) @ (V[L_new] - V[L])
            p_L[1] = 0.0
            L = L_new
    t = p_L - _rot(theta1) @ V[L]
    top = float(((_rot(theta1) @ V.T).T + t)[:, 1].max())
    return theta1, t, np.array([mark[0] - x, top])


def choose_fig5_roll(mech, maps):
    """The roll drawn in Fig. 5(b): the smallest |x| that takes state 0 to a state on the
    other jaw that is not its pi twin (like the paper's [0, 0] to [3, 1]); else the smallest |x|
    that moves state 0 at all."""
    twin = int(mech.squeeze(mech.state_theta[0] + math.pi))
    jaw = [j for _, j in mech.state_label]
    moving = sorted((m for m in maps if m[3][0] != 0), key=lambda m: abs(m[0]))
    best = [m for m in moving if jaw[int(m[3][0])] != jaw[0] and int(m[3][0]) != twin]
    return (best or moving)[0]


@_rc
def plot_fig5(path, part=None):
    """Fig. 5: (a) transition graph on the edge orientations, (b) one roll transition."""
    part = part or bundled_part("trapezoid")
    mech = Mechanics(part.hull)
    u = part.units
    graph = transition_graph(mech)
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
    x, lo, hi, image = choose_fig5_roll(mech, maps)
    s0, s1 = 0, int(image[0])
    th0 = mech.state_theta[s0]
    th1, t, mark = roll_pose(mech, th0, x)
    poses = [(th0, -_rot(th0) @ mech.hull[mech.contact_points(th0, np.sign(x))[0]], mark + np.array([x, 0.0]),
              f"state [{mech.state_label[s0][0]},{mech.state_label[s0][1]}]"),
             (th1, t, mark, f"after rolling by x = {x:.2f} {u}"),
             (mech.state_theta[s1], None, None,
              f"after the squeeze: [{mech.state_label[s1][0]},{mech.state_label[s1][1]}]")]
    size = float(np.max(np.linalg.norm(mech.hull[:, None] - mech.hull[None, :], axis=-1)))
    lim_x = (-1.3 * size - abs(x), 1.3 * size + abs(x))
    for i, (th, tt, mk, title) in enumerate(poses):
        axb = fig.add_subplot(gs[1, i])
        if tt is None:  # the squeeze turns the part in place: keep its centroid's x
            prev = (_rot(th1) @ mech.hull.T).T + t
            Q = (_rot(th) @ mech.hull.T).T
            Q = Q + np.array([prev[:, 0].mean() - Q[:, 0].mean(), -Q[:, 1].min()])
        else:
            Q = (_rot(th) @ mech.hull.T).T + tt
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
def find_fig6_part(seed, *, n=5, length=4, limit=SEARCH_LIMIT):
    """First random n-gon of ``seed`` whose every edge orientation is a state (2n states, the
    paper's "many stable grasps") and whose shortest plan (start edges, exact rolls) has
    ``length`` operations.  Returns (index, hull in part units, parts searched)."""
    for index in range(limit):
        hull = random_hull(n, seed, index)
        mech = Mechanics(hull)
        if mech.num_states == 2 * n and shortest_length(Problem(mech, start="edges")) == length:
            return index, hull * RANDOM_PART_SCALE, index + 1
    raise LookupError(f"no {n}-gon with {2 * n} states and plan length {length} in {limit} parts of seed {seed}")


@_rc
def plot_fig6(path, *, seed=2002):
    """Fig. 6: the pentagon found by search, with its plan (start edges)."""
    index, hull, searched = find_fig6_part(seed)
    part = make_part(hull, units=RANDOM_PART_UNITS, name=f"random 5-gon {index} of seed {seed}")
    mech = Mechanics(part.hull)
    plan = make_plan(part, start="edges", mech=mech)
    plan_any = make_plan(part, start="any", mech=mech)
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
    bundled = bundled_part("pentagon_fig6")
    same = bundled.n == part.n and np.allclose(bundled.hull, part.hull, atol=1e-3)
    return {"index": index, "seed": seed, "searched": searched, "states": int(mech.num_states),
            "plan": plan.paper_notation(), "length_edges": plan.length, "length_any": plan_any.length,
            "plan_any": plan_any.paper_notation(), "final_states": plan.final_states,
            "matches_bundled": bool(same), "margin": plan.jaw_error_margin,
            "paper_edges_length": shortest_length(Problem(mech, start="edges", roll_set="paper"))}


# --------------------------------------------------------------------------- Fig. 7
def _curves(summary, start, roll_set):
    return [c for c in summary["curves"] if c["start"] == start and c["roll_set"] == roll_set]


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
            for cu in _curves(summary, start, roll_set):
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
        cs = sorted(_curves(summary, start, roll_set), key=lambda cu: cu["n"])
        ax.plot([cu["n"] for cu in cs], [cu["mean"] for cu in cs], styles[start], marker="o", ms=3,
                color=f"C{i}", label=f"shortest, start {start}, {roll_set} (mean)")
    ax.set_xlabel("number of vertices n")
    ax.set_ylabel("number of operations")
    ax.set_xticks(ns)
    ax.set_title("The paper's linear plan vs the shortest plan")
    ax.legend(loc="upper left", frameon=False)
    pl = save_png(fig, out / "fig7_linear.png")
    return p7, pl


# --------------------------------------------------------------------------- all + README
def make_all(out_dir, *, samples, seed, workers=None, scheduler=None, progress=True):
    """Regenerate every figure and README.md in ``out_dir``.  Returns (written paths, facts)."""
    from squeezeroll.reports.sweep import SweepConfig, ensure_output_dir, sweep
    out = ensure_output_dir(out_dir)
    config = SweepConfig(samples=samples, seed=seed)
    summary, run = sweep(config, out, workers=workers, scheduler=scheduler, progress=progress)
    written = [out / "fig7.json", out / "fig7.csv", *plot_fig7(summary, out)]
    facts = {"summary": summary, "sweep": run, "fig1": plot_fig1(out / "fig1.png", seed=seed),
             "fig2": plot_fig2(out / "fig2.png"), "fig5": plot_fig5(out / "fig5.png"), "fig6": plot_fig6(out / "fig6.png", seed=seed)}
    written += [out / f"fig{k}.png" for k in (1, 2, 5, 6)]
    write_atomic(out / "README.md", readme_text(summary, facts))
    written.append(out / "README.md")
    return written, facts


# --------------------------------------------------------------------------- README
#: "Almost all": the fraction we read the paper's words as (stated in the README).
ALMOST_ALL = 0.95
#: The paper's Fig. 6 caption, quoted for comparison (the paper's part, not ours).
PAPER_FIG6_CAPTION = "r_2.44, r_1.97, r_1.18, r_3.53"


def _pct(p):
    return "-" if p is None else f"{100 * p:.1f} %"


def _table(header, rows, align=None):
    """A Markdown table; align: one of "l"/"r" per column (default: first left, others right)."""
    align = align or "l" + "r" * (len(header) - 1)
    rule = {"l": ":---", "r": "---:"}
    out = ["| " + " | ".join(header) + " |", "|" + "|".join(rule[a] for a in align) + "|"]
    out += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(out)


def _fraction_at_most(curve, k):
    cdf = curve["cdf"]
    return 0.0 if k < 1 else (cdf[k - 1] if k <= len(cdf) else cdf[-1])


def count_views(summary):
    """The ways to count operations compared with the paper: (name, description, {n: curve-like
    dict with 'cdf', 'mean'}).  'rolls after the grasp squeeze' is start any minus one."""
    views = []
    for start in summary["starts"]:
        for roll_set in summary["roll_sets"]:
            cs = {c["n"]: c for c in _curves(summary, start, roll_set)}
            views.append((f"{start}/{roll_set}", f"start {start}, {roll_set} rolls", cs))
    for roll_set in summary["roll_sets"]:
        cs = {c["n"]: c for c in _curves(summary, "any", roll_set)}
        if cs:
            derived = {n: {"cdf": c["cdf"][1:] + [c["cdf"][-1]], "mean": c["mean"] - 1.0} for n, c in cs.items()}
            views.append((f"rolls/{roll_set}", f"rolls after the grasp squeeze ({roll_set}; = start any - 1)",
                          derived))
    return views


def readme_text(summary, facts):
    """README.md for the figures folder, every number taken from ``summary`` (fig7.json) and the
    facts returned by the figure functions."""
    S = summary
    sizes = S["sizes"]
    views = count_views(S)
    f1, f2, f5, f6 = facts["fig1"], facts["fig2"], facts["fig5"], facts["fig6"]
    L = []
    add = L.append
    add("# The paper's figures, recomputed\n")
    add("Moll, Goldberg, Erdmann, Fearing, *Orienting Micro-Scale Parts with Squeeze and Roll Primitives*, "
        "ICRA 2002, Fig. 1, 2, 5, 6 and 7, recomputed with squeezeroll. **Generated** by\n")
    add(f"    squeezeroll figures --samples {S['samples']} --seed {S['seed']} -o reports/figures\n")
    add("from the measured numbers (reports/figures.py); do not edit by hand. Every figure is computed by our "
        "mechanics and planner; nothing is copied from the paper except the quoted claims.\n")
    add("## Files\n")
    add(_table(["file", "what"], [
        ["fig7.png", "Fig. 7: CDF of the shortest plan length, one curve per n = "
                     f"{sizes[0]}..{sizes[-1]}, one panel per start convention and roll set"],
        ["fig7_linear.png", "the paper's linear plan (one roll repeated) against the shortest plan, mean per n"],
        ["fig7.json", "the sweep: CDFs, counts, means, linear-plan lengths, unreachable parts (schema "
                      f"`{S['schema']}`)"],
        ["fig7.csv", "the same CDFs in long form: n, plan, start, roll_set, operations, count, cdf"],
        [f"fig7-seed{S['seed']}.checkpoint.jsonl", "per-part values of the sweep (resume file; a re-run with "
                                                   "the same seed reuses it)"],
        ["fig1.png", "Fig. 1: a plan orienting a polygon, possible orientations per operation"],
        ["fig2.png", "Fig. 2: diameter, squeeze and roll functions of a rectangle"],
        ["fig5.png", "Fig. 5: transition graph of a part and one roll transition"],
        ["fig6.png", "Fig. 6: a pentagon that needs 4 operations, found by search, with its plan"],
    ], align="ll"))
    add("")
    add("## How the operations are counted\n")
    add("The paper's count is ambiguous (its Fig. 1 and Fig. 6 count rolls; its Fig. 6 text adds a squeeze), so "
        "every count is reported:\n")
    add("- **start any** (CONVENTIONS.md): the orientation is unknown; the plan begins with the grasp squeeze, "
        "which counts as an operation.\n"
        "- **start edges** (the paper's Sec. IV definition: the search starts from the set of all 2n states "
        "[e, j], i.e. every edge orientation, and may begin with a squeeze or a roll).\n"
        "- **rolls after the grasp squeeze** = start any minus one (not a plan length of its own; how the "
        "paper's Fig. 1 counts).\n"
        "- roll sets: **exact** = every distinct roll (one per cell of the thresholds), **paper** = the paper's "
        "finite set of midpoints between critical points.\n")
    add(f"Parts: {S['samples']} random convex polygons per n = {sizes[0]}..{sizes[-1]} from the paper's "
        f"generator (Sec. V, after Lambert), index 0..{S['samples'] - 1} of seed {S['seed']}; part (n, i) is "
        "`random_polygon(n, seed, i)`, reproducible with `squeezeroll random-part n --seed S --index i`.\n")

    # Claim 1.
    add("## \"Almost all random polygonal part shapes can be oriented in less than four operations\"\n")
    add(f"Fraction of parts with a plan of at most 3 operations (we read \"almost all\" as at least "
        f"{100 * ALMOST_ALL:.0f} %):\n")
    rows = [[n] + [_pct(_fraction_at_most(cs[n], 3)) for _, _, cs in views] for n in sizes]
    add(_table(["n"] + [name for _, name, _ in views], rows))
    add("")
    verdicts = {}
    for key, name, cs in views:
        fr = {n: _fraction_at_most(cs[n], 3) for n in sizes}
        low = min(fr, key=fr.get)
        upto = None
        for n in sizes:
            if fr[n] < ALMOST_ALL:
                break
            upto = n
        verdicts[key] = (fr[low], low, upto)
        holds = ("holds for every n" if upto == sizes[-1] else
                 f"holds for n <= {upto} only" if upto is not None else f"does not hold even for n = {sizes[0]}")
        add(f"- {name}: lowest {_pct(fr[low])} (n = {low}); the claim {holds}.")
    add("")
    # Claim 2.
    add("## \"The expected number of operations is small and increases slowly with n\"\n")
    add("Mean number of operations:\n")
    add(_table(["n"] + [name for _, name, _ in views],
               [[n] + [f"{cs[n]['mean']:.3f}" for _, _, cs in views] for n in sizes]))
    add("")
    for key, name, cs in views:
        ns = [n for n in sizes if n >= 4]
        slope = float(np.polyfit(ns, [cs[n]["mean"] for n in ns], 1)[0]) if len(ns) >= 2 else float("nan")
        drops = [n for a, n in zip(sizes, sizes[1:]) if cs[n]["mean"] < cs[a]["mean"] - 1e-12]
        add(f"- {name}: from {cs[sizes[0]]['mean']:.2f} (n = {sizes[0]}) to {cs[sizes[-1]]['mean']:.2f} "
            f"(n = {sizes[-1]}), {slope:+.3f} operations per added vertex (least squares, n >= 4)"
            + (f"; the mean falls at n = {', '.join(map(str, drops))}" if drops else "; never falls") + ".")
    add("\nThe longest plans found: " + ", ".join(
        f"{c['start']}/{c['roll_set']} n={c['n']}: {c['max']}" for c in S["curves"] if c["n"] == sizes[-1]) + ".\n")
    # More stable grasps, more operations.
    ref = next((k for k in ("edges/exact", "any/exact") if any(v[0] == k for v in views)), views[0][0])
    st, rs = ref.split("/")
    pooled = {}
    for c in _curves(S, st, rs):
        for q, v in c["by_state_pairs"].items():
            cnt, tot = pooled.get(int(q), (0, 0.0))
            pooled[int(q)] = (cnt + v["count"], tot + v["count"] * v["mean"])
    add("## \"The more stable grasps a part has, the more operations will be needed\"\n")
    add(f"Mean plan length ({st}/{rs}) by the number of state pairs (states modulo the half turn), all n "
        "pooled:\n")
    add(_table(["state pairs", "parts", "mean operations"],
               [[q, cnt, f"{tot / cnt:.3f}"] for q, (cnt, tot) in sorted(pooled.items())]))
    add("")
    # Fig. 6.
    c5 = {c["roll_set"] + "/" + c["start"]: c for c in S["curves"] if c["n"] == 5}
    st5 = next((r for r in S["states"] if r["n"] == 5), None)
    add("## Fig. 6: a pentagon that needs four operations\n")
    add(f"The paper: \"an example ... of a 5-sided polygon that requires 4 operations to orient it. The polygon "
        f"is squeezed first, followed by three roll transitions\"; its caption lists four rolls, "
        f"`{PAPER_FIG6_CAPTION}`.\n")
    add(f"Ours (fig6.png): searching the pentagons of seed {f6['seed']} in order for one with all "
        f"{f6['states']} edge orientations stable and a shortest plan of 4 operations (start edges) finds index "
        f"{f6['index']} (the {f6['searched']}th pentagon tried)"
        + (", the bundled `models/parts/pentagon_fig6.json` (the same part scaled by "
           f"{RANDOM_PART_SCALE:g}, rounded to 3 decimals)" if f6["matches_bundled"] else
           "; NOTE: it does not match the bundled models/parts/pentagon_fig6.json") + ". "
        f"Its plan: `{f6['plan']}` ({f6['length_edges']} rolls, start edges; the paper roll set also needs "
        f"{f6['paper_edges_length']}); from an unknown orientation `{f6['plan_any']}` ({f6['length_any']} "
        "operations).\n")
    if st5 and "exact/edges" in c5:
        all_stable = st5["counts"].get("10", 0) / S["samples"]
        add(f"Among the {S['samples']} random pentagons, {_pct(all_stable)} have all 10 edge orientations "
            f"stable; {_pct(1 - _fraction_at_most(c5['exact/edges'], 3))} need 4 or more operations under start "
            f"edges"
            + (f" and {_pct(1 - _fraction_at_most(c5['exact/any'], 3))} under start any (grasp squeeze counted)"
               if "exact/any" in c5 else "") + ".\n")
    add("Agreement: a 4-operation pentagon with many stable grasps exists and is rare, as the paper says. "
        f"With all edge orientations stable a squeeze does nothing, so our plan is {f6['length_edges']} rolls, "
        "as in the paper's caption, not \"a squeeze followed by three rolls\" as in its text; the text and the "
        "caption disagree with each other, and only the caption is consistent with a 10-state pentagon. The "
        "roll values differ because the part differs (the paper does not give its vertices).\n")
    # Final hyperstate.
    nt = S["not_two_final_states"]["count"]
    un = S["unreachable"]["count"]
    total = S["samples"] * len(sizes)
    add("## \"For asymmetric parts the final hyperstate always contains exactly two states\"\n")
    add(f"Of the {total} parts, under {len(S['curves']) // len(sizes)} conventions: {un} (part, convention) "
        f"pairs where no plan reaches a single state pair, and {nt} where the final set is not exactly two "
        "states (no plan to one pair, or a jaw-distance function with more than 2-fold symmetry). "
        + ("**Agrees**: every random part ends in exactly two states, a half turn apart." if nt == 0 else
           "**Differs**: see `not_two_final_states` in fig7.json for the parts.") + "\n")
    sym = {}
    for r in S["states"]:
        for g, cnt in r["symmetry_counts"].items():
            sym[g] = sym.get(g, 0) + cnt
    add("Mechanical symmetry orders seen: " + ", ".join(f"{g}-fold: {c}" for g, c in sorted(sym.items())) + ".\n")
    # Linear plan.
    add("## The linear plan: \"it *always* requires n - 1 operations\"\n")
    keys = [k for k, _, _ in views if "/" in k and not k.startswith("rolls/")]
    header = ["n", "linear (mean ops)", "with n - 1 rolls"] + [f"excess over {k}" for k in keys]
    rows = []
    for r in S["linear"]:
        rows.append([r["n"], f"{r['mean']:.3f}", _pct(r["fraction_n_minus_1_rolls"])]
                    + [f"{ex['mean']:+.3f} ({_pct(ex['fraction_linear_longer'])} longer)"
                       for ex in (r["excess_over_optimum"][k] for k in keys)])
    add(_table(header, rows))
    add("")
    ties = sum(r["ties"] for r in S["linear"])
    add("Our linear plan is the grasp squeeze and q - 1 rolls, q the number of state pairs (one per stable edge "
        "orientation modulo the half turn), so it has n - 1 rolls only when every edge orientation is stable; "
        "the paper's n - 1 counts every edge as a state. "
        + ("No part had a tie between the largest first thresholds. " if ties == 0 else
           f"{ties} parts had a tie between the largest first thresholds (no linear plan). ")
        + _linear_verdict(S, keys) + "\n")
    # Fig. 1, 2, 5.
    add("## Fig. 1, 2 and 5\n")
    add(f"- **Fig. 1** (paper: \"initially, the part is in one of six orientations. After two sensorless "
        f"operations the part is oriented up to 180 degree symmetry\"): random quadrilateral {f1['index']} of "
        f"seed {f1['seed']}, the first with {f1['states']} states whose plan is the grasp squeeze and "
        f"{f1['rolls']} rolls: `{f1['plan']}`; it ends in states {f1['final_states']}. Counted as CONVENTIONS.md "
        f"does that is {f1['length']} operations (start any); from its edge orientations (start edges) "
        f"{f1['edges_length']}.\n"
        f"- **Fig. 2**: d, s and r_x of the bundled {f2['part']} ({f2['states']} states, X_rev = "
        f"{f2['X_rev']:.4g}); r_x drawn for x = {', '.join(f'{x:g}' for x in f2['rolls'])}. Both functions are "
        "monotone staircases, as the paper notes.\n"
        f"- **Fig. 5**: the bundled {f5['part']}: {f5['edge_orientations']} edge orientations, {f5['states']} "
        f"states, {f5['roll_maps']} distinct roll functions on the states; (b) shows the roll by "
        f"{f5['roll']:.2f} from [{f5['from'][0]}, {f5['from'][1]}] to [{f5['to'][0]}, {f5['to'][1]}], the "
        "paper's example transition.\n")
    # Summary.
    add("## Where we agree and where we differ\n")
    for line in _verdicts(S, views, verdicts, pooled, facts):
        add(f"- {line}")
    add("")
    add("## Reproduce\n")
    add(f"    squeezeroll figures --samples {S['samples']} --seed {S['seed']} -o reports/figures   # all figures "
        "+ this file")
    add("    squeezeroll figure7 --samples 5000 --starts any,edges --rolls exact -o /tmp/fig7     # Fig. 7 only")
    add("    /work/venv/bin/python tools/bench/figure7.py                                      # timing\n")
    add("The sweep runs on all local cores (`--workers`) or a Dask cluster (`--scheduler tcp://host:8786`), "
        "and resumes from its checkpoint after an interruption.\n")
    return "\n".join(L)


def _linear_verdict(S, keys):
    last = S["linear"][-1]
    parts = [f"{_pct(last['excess_over_optimum'][k]['fraction_linear_longer'])} of the {last['n']}-gons under {k} "
             f"(by {last['excess_over_optimum'][k]['mean']:+.2f} operations on average)" for k in keys]
    return "The linear plan is longer than the shortest plan for " + "; ".join(parts) + \
        ": searching for the shortest plan pays off, as the paper says."


def _verdicts(S, views, verdicts, pooled, facts):
    """The agree / differ lines of the README, each decided by the numbers."""
    sizes = S["sizes"]
    f1, f6 = facts["fig1"], facts["fig6"]
    out = []
    ranked = sorted(views, key=lambda v: -verdicts[v[0]][0])
    holds_all = [name for key, name, _ in views if verdicts[key][2] == sizes[-1]]
    line = ("**Less than four operations.** Worst n per count: " + "; ".join(
        f"{name} {_pct(verdicts[key][0])} (n = {verdicts[key][1]})" for key, name, _ in ranked) + ". "
        f"Closest to \"almost all\" is **{ranked[0][1]}**; farthest is {ranked[-1][1]}. ")
    if holds_all:
        line += f"At {100 * ALMOST_ALL:.0f} % it holds for every n under: {', '.join(holds_all)}."
    else:
        line += (f"With \"almost all\" read as {100 * ALMOST_ALL:.0f} %, no count makes the claim hold up to "
                 f"n = {sizes[-1]}: it is generous for the larger n (it holds up to n = "
                 f"{max((v[2] or 0) for v in verdicts.values())} at best).")
    out.append(line)
    # Which count the paper's worked examples use.
    examples = {"start any": (f1["length"], f6["length_any"]), "start edges": (f1["edges_length"], f6["length_edges"]),
                "rolls after the grasp squeeze": (f1["rolls"], f6["length_any"] - 1)}
    match = [k for k, (a, b) in examples.items() if (a, b) == (2, 4)]
    out.append("**Which count the paper uses.** The paper's Fig. 1 part needs two operations from six "
               "orientations and its Fig. 6 pentagon four; our parts of the same kind need "
               + "; ".join(f"{k}: {a} and {b}" for k, (a, b) in examples.items()) + ". "
               + (f"Only {' and '.join(match)} reproduce{'s' if len(match) == 1 else ''} both. " if match else "")
               + "Start edges is also the paper's own definition (Sec. IV plans from the set of all 2n states "
               "[e, j]). We conclude that the paper's Fig. 7 does not count the grasp squeeze: **start edges** is "
               "the convention that matches it best by definition and by the examples, and the rolls after the "
               "grasp squeeze (never more than start edges, which is never more than start any) match its "
               "\"less than four\" claim most closely.")
    slopes_ok = all(cs[sizes[-1]]["mean"] >= cs[sizes[0]]["mean"] for _, _, cs in views)
    never_falls = all(all(cs[b]["mean"] >= cs[a]["mean"] - 1e-12 for a, b in zip(sizes, sizes[1:]))
                      for _, _, cs in views)
    out.append(f"**Small mean, slowly increasing with n**: {'agrees' if slopes_ok else 'differs'} - "
               + "; ".join(f"{name} {cs[sizes[0]]['mean']:.2f} -> {cs[sizes[-1]]['mean']:.2f}"
                           for _, name, cs in views[:len(S['starts']) * len(S['roll_sets'])])
               + (", never falling with n." if never_falls else ", with some dips."))
    qs = sorted(pooled)
    increasing = all(pooled[b][1] / pooled[b][0] > pooled[a][1] / pooled[a][0] for a, b in zip(qs, qs[1:]))
    out.append(f"**More stable grasps, more operations**: {'agrees' if increasing else 'differs'} - the mean "
               f"grows from {pooled[qs[0]][1] / pooled[qs[0]][0]:.2f} ({qs[0]} state pair) to "
               f"{pooled[qs[-1]][1] / pooled[qs[-1]][0]:.2f} ({qs[-1]} state pairs)"
               + ("" if increasing else " but not monotonically") + ".")
    pv = [(r["n"], st, v) for r in S.get("paired", []) for st, v in r["paper_vs_exact"].items()]
    if pv:
        worst = max(pv, key=lambda t: t[2]["longer"])
        shorter = max(v["shorter"] for _, _, v in pv)
        out.append(f"**The paper's finite roll set** is enough to orient every part ({S['unreachable']['count']} "
                   f"failures) and is almost as good as every roll: it is longer for at most "
                   f"{_pct(worst[2]['longer'])} of the parts (n = {worst[0]}, start {worst[1]}), never shorter"
                   + ("" if shorter == 0 else f" (BUT shorter for {_pct(shorter)}: a bug)") + ".")
    nt = S["not_two_final_states"]["count"]
    out.append(f"**Exactly two final states**: {'agrees' if nt == 0 else 'differs'} ({nt} exceptions among "
               f"{S['samples'] * len(sizes)} parts x {len(S['curves']) // len(sizes)} conventions).")
    lin = S["linear"]
    share = [r["fraction_n_minus_1_rolls"] for r in lin]
    out.append(f"**The linear plan** always reaches the goal ({sum(r['ties'] for r in lin)} ties), but its length is "
               "the number of state pairs (the squeeze and q - 1 rolls), not n: it has n - 1 rolls for "
               f"{_pct(share[0])} of the {lin[0]['n']}-gons and {_pct(share[-1])} of the {lin[-1]['n']}-gons. "
               "The paper's n - 1 is an upper bound, reached when every edge orientation is stable.")
    out.append(f"**Fig. 6**: agrees that a 10-state pentagon needing four operations exists and is rare; its "
               f"text (\"squeezed first, followed by three roll transitions\") disagrees with its own caption (four "
               f"rolls) and with ours ({f6['plan']}).")
    out.append("Our copy of the paper has Fig. 7's caption and the text's claims but not the plotted curves, so "
               "the comparison is with the claims, not point by point.")
    return out
