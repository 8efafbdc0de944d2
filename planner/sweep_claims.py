"""The Fig. 7 sweep's numbers read against the paper's claims (Sec. V): which share of parts needs
fewer than four operations under each way of counting, how the mean length grows with n and
with the number of stable grasps.  reports/figures_readme.py writes them into the README.

A curve is one entry of a summary's ``curves`` (planner/sweep.py): its CDF over the number of
operations and its mean, for one n, start convention and roll set.
"""
import numpy as np

from squeezeroll.planner.sweep import summary_curves

#: "Almost all": the fraction we read the paper's words as (stated in the README).
ALMOST_ALL = 0.95


def fraction_at_most(curve, k):
    """Fraction of parts a plan of at most k operations orients (from the curve's CDF)."""
    cdf = curve["cdf"]
    return 0.0 if k < 1 else (cdf[k - 1] if k <= len(cdf) else cdf[-1])


def count_views(summary):
    """The ways to count operations compared with the paper: (name, description, {n: curve-like
    dict with 'cdf', 'mean'}).  'rolls after the grasp squeeze' is start any minus one."""
    views = []
    for start in summary["starts"]:
        for roll_set in summary["roll_sets"]:
            cs = {c["n"]: c for c in summary_curves(summary, start, roll_set)}
            views.append((f"{start}/{roll_set}", f"start {start}, {roll_set} rolls", cs))
    for roll_set in summary["roll_sets"]:
        cs = {c["n"]: c for c in summary_curves(summary, "any", roll_set)}
        if cs:
            derived = {n: {"cdf": c["cdf"][1:] + [c["cdf"][-1]], "mean": c["mean"] - 1.0} for n, c in cs.items()}
            views.append((f"rolls/{roll_set}", f"rolls after the grasp squeeze ({roll_set}; = start any - 1)",
                          derived))
    return views


def below_four(views, sizes):
    """For each count view: (the lowest fraction of parts with fewer than four operations, the n
    where it is lowest, the largest n up to which every n has at least ALMOST_ALL, or None)."""
    out = {}
    for key, _, cs in views:
        fr = {n: fraction_at_most(cs[n], 3) for n in sizes}
        low = min(fr, key=fr.get)
        upto = None
        for n in sizes:
            if fr[n] < ALMOST_ALL:
                break
            upto = n
        out[key] = (fr[low], low, upto)
    return out


def mean_trend(cs, sizes):
    """(slope, drops) of one count view's mean length: the least-squares operations per added
    vertex over n >= 4 (NaN with fewer than two such n), and the n at which the mean falls."""
    ns = [n for n in sizes if n >= 4]
    slope = float(np.polyfit(ns, [cs[n]["mean"] for n in ns], 1)[0]) if len(ns) >= 2 else float("nan")
    drops = [n for a, n in zip(sizes, sizes[1:]) if cs[n]["mean"] < cs[a]["mean"] - 1e-12]
    return slope, drops


def pooled_by_state_pairs(summary, start, roll_set):
    """{state pairs q: (parts, total operations)} over every n of one convention."""
    pooled = {}
    for c in summary_curves(summary, start, roll_set):
        for q, v in c["by_state_pairs"].items():
            cnt, tot = pooled.get(int(q), (0, 0.0))
            pooled[int(q)] = (cnt + v["count"], tot + v["count"] * v["mean"])
    return pooled


def symmetry_counts(summary):
    """{mechanical symmetry order: parts} over every n."""
    sym = {}
    for r in summary["states"]:
        for g, cnt in r["symmetry_counts"].items():
            sym[g] = sym.get(g, 0) + cnt
    return sym
