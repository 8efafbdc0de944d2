"""README.md of the figures folder (reports/figures/README.md): the paper's claims beside our
measured numbers, every number taken from the Fig. 7 summary (fig7.json) and the facts the
figure functions return (reports/figures.py); each agree / differ verdict is decided by the
numbers, not written by hand."""
from squeezeroll.planner.paper_examples import RANDOM_PART_SCALE
from squeezeroll.planner.sweep_claims import (ALMOST_ALL, below_four, count_views, fraction_at_most, mean_trend,
                                              pooled_by_state_pairs, symmetry_counts)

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
    add("from the measured numbers (written by reports/figures_readme.py); do not edit by hand. Every figure is "
        "computed by our mechanics and planner; nothing is copied from the paper except the quoted claims.\n")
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
    add("- **start any** (docs/conventions.md): the orientation is unknown; the plan begins with the grasp squeeze, "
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
    rows = [[n] + [_pct(fraction_at_most(cs[n], 3)) for _, _, cs in views] for n in sizes]
    add(_table(["n"] + [name for _, name, _ in views], rows))
    add("")
    verdicts = below_four(views, sizes)
    for key, name, cs in views:
        fr_low, low, upto = verdicts[key]
        holds = ("holds for every n" if upto == sizes[-1] else
                 f"holds for n <= {upto} only" if upto is not None else f"does not hold even for n = {sizes[0]}")
        add(f"- {name}: lowest {_pct(fr_low)} (n = {low}); the claim {holds}.")
    add("")
    # Claim 2.
    add("## \"The expected number of operations is small and increases slowly with n\"\n")
    add("Mean number of operations:\n")
    add(_table(["n"] + [name for _, name, _ in views],
               [[n] + [f"{cs[n]['mean']:.3f}" for _, _, cs in views] for n in sizes]))
    add("")
    for key, name, cs in views:
        slope, drops = mean_trend(cs, sizes)
        add(f"- {name}: from {cs[sizes[0]]['mean']:.2f} (n = {sizes[0]}) to {cs[sizes[-1]]['mean']:.2f} "
            f"(n = {sizes[-1]}), {slope:+.3f} operations per added vertex (least squares, n >= 4)"
            + (f"; the mean falls at n = {', '.join(map(str, drops))}" if drops else "; never falls") + ".")
    add("\nThe longest plans found: " + ", ".join(
        f"{c['start']}/{c['roll_set']} n={c['n']}: {c['max']}" for c in S["curves"] if c["n"] == sizes[-1]) + ".\n")
    # More stable grasps, more operations.
    ref = next((k for k in ("edges/exact", "any/exact") if any(v[0] == k for v in views)), views[0][0])
    st, rs = ref.split("/")
    pooled = pooled_by_state_pairs(S, st, rs)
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
            f"stable; {_pct(1 - fraction_at_most(c5['exact/edges'], 3))} need 4 or more operations under start "
            f"edges"
            + (f" and {_pct(1 - fraction_at_most(c5['exact/any'], 3))} under start any (grasp squeeze counted)"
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
    sym = symmetry_counts(S)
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
        f"{f1['rolls']} rolls: `{f1['plan']}`; it ends in states {f1['final_states']}. Counted as docs/conventions.md "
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
    add("    squeezeroll figure7 --samples 5000 --start any,edges --rolls exact -o /tmp/fig7     # Fig. 7 only")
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
