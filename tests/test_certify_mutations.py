"""Mutation suite for verify/certify.py: the certificate fails exactly when its claim fails.

Plans are made for the bundled parts (models/parts/*.json) and for random parts (n = 3..12),
under both start conventions and both roll sets, and then mutated: a roll moved into another
cell, onto a threshold, within its cell, its sign flipped; an operation dropped, duplicated,
two swapped; the grasp squeeze of an 'any' plan replaced by a roll; a part vertex moved; the
part's sha256 changed; one record edited alone.  Each mutant is left with its stale records or
has them rewritten as a careful tamperer would (tests/plan_records.rewrite_records, with or
without its cells; after a vertex edit also with the new shape's symmetry order, which
rewrite_records keeps from the file).

The ground truth is decided here, without certify: the mutant *orients* when a replay with
the mechanics of its part (planner/replay.py) ends in one class of the part's mechanical
symmetry, no roll lies within the mechanics' resolution of a threshold of the orientations
before it, and a start-"any" plan begins with the grasp squeeze.  Its *records agree* when
every field the file says of itself (part hull, states, X_rev, sha256, sets, final set,
counts, travel, notation, words, reaches_one_class, symmetry orders, each roll's cell, a
jaw-error margin no larger than the replay's) is what the part and the replay give; the
cells are found from the lifted maxima of d directly.  A mutant must be accepted exactly
when it orients and its records agree; "refused" is read_plan raising SqueezeRollError
(exit 2) or a certificate that is not certified (exit 1).

The default run checks a small subset; ``-m slow`` (CI runs it) the full suite of 500+.
``python tests/test_certify_mutations.py`` runs the full suite and prints its table in
Markdown.  Nothing is written to the repository (plan files go to a temporary directory).
"""
import contextlib
import copy
import io
import json
import math
import sys
import tempfile
import time
from collections import OrderedDict
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pytest

from squeezeroll.models.drake.scene import build_scene
from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.part import make_part
from squeezeroll.models.formats.part_files import load_part
from squeezeroll.models.random_part import random_polygon
from squeezeroll.models.rollsets import exact_cells
from squeezeroll.models.symmetry import (hull_symmetry_order, is_one_class, margin_resolution,
                                         mechanical_symmetry_order)
from squeezeroll.planner.operations import operation_from_dict
from squeezeroll.planner.plan import make_plan
from squeezeroll.planner.plan_file import read_plan, write_plan
from squeezeroll.planner.replay import replay, start_orientations
from squeezeroll.tools.cli import main as cli_main
from squeezeroll.verify.certify import CertifyConfig, certify

from plan_records import rewrite_records

PARTS = Path(__file__).resolve().parents[1] / "models" / "parts"
STARTS = ("any", "edges")
ROLL_SETS = ("exact", "paper")
RANDOM_N = range(3, 13)
#: A random part is the first of its size with at least this many states (plans with rolls).
RANDOM_MIN_STATES = 6
SEED = 20020511

#: Tolerances of the independent records check: stored geometry (relative to the part size /
#: rad, as plan_file reads it), a claimed margin above the replayed one (relative to X_rev),
#: a recorded cell end (in units of the mechanics' resolution).  No mutant comes near them.
REL_GEOMETRY = 1e-7
REL_MARGIN = 1e-9
CELL_TOL_RESOLUTIONS = 1.0

STALE, REWRITTEN, KEPT, PART_ONLY = "stale", "rewritten", "rewritten, cells kept", "part fields only"
VARIANTS = (STALE, PART_ONLY, REWRITTEN, KEPT)
#: Table order of the kinds of mutation.
KINDS = ("unchanged (control)", "roll moved to another cell", "roll moved onto a threshold",
         "roll moved within its cell", "roll sign flipped", "operation dropped", "operation duplicated",
         "operations swapped", "grasp squeeze replaced by a roll", "part vertex moved", "part sha256 changed",
         "record: a set", "record: final_states", "record: length", "record: rolls", "record: reaches_one_class",
         "record: jaw_error_margin larger", "record: symmetry orders", "record: paper_notation")


# --------------------------------------------------------------------------- base plans
@dataclass
class Base:
    name: str
    part: object
    mech: object
    data: dict  # the plan file as written by write_plan, read back as JSON

    @property
    def ops(self):
        return self.data["operations"]

    def roll_indices(self):
        return [i for i, op in enumerate(self.ops) if op["op"] == "roll"]


def _parts():
    out = []
    for path in sorted(PARTS.glob("*.json")):
        out.append((path.stem, load_part(path)))
    for n in RANDOM_N:
        for index in range(64):
            part = make_part(random_polygon(n, SEED, index), units="um", name=f"random_n{n}_i{index}")
            if Mechanics(part.hull).num_states >= RANDOM_MIN_STATES:
                out.append((part.name, part))
                break
    return out


def make_bases(tmpdir, only=None):
    """Every (part, start, roll set) plan, written and read back; ``only``: names to keep."""
    bases = []
    for pname, part in _parts():
        mech = Mechanics(part.hull)
        for start in STARTS:
            for roll_set in ROLL_SETS:
                name = f"{pname}/{start}/{roll_set}"
                if only is not None and name not in only:
                    continue
                try:
                    plan = make_plan(part, start=start, roll_set=roll_set, mech=mech)
                except SqueezeRollError:
                    if hull_symmetry_order(part.hull) > 1:  # a symmetric part with no plan: skip
                        continue
                    raise
                path = Path(tmpdir) / f"base_{len(bases)}.json"
                write_plan(plan, path, mech)
                bases.append(Base(name=name, part=part, mech=mech, data=json.loads(path.read_text())))
    return bases


# --------------------------------------------------------------------------- ground truth
@dataclass
class Truth:
    """orients: bool.  records_agree: True, False, or None when nothing disagrees but a roll's
    recorded cell cannot be judged (the roll sits on a threshold, so its cell is undefined;
    such a plan does not orient)."""
    orients: bool
    records_agree: object
    why_not_orients: list = field(default_factory=list)
    disagreements: list = field(default_factory=list)

    @property
    def accept(self):
        return self.orients and self.records_agree is True


def _true_cell(mech, X, x):
    """(lo, hi): the thresholds of the positions X (F units) around the translation x, from the
    lifted maxima of d (a threshold of X_p is a lifted maximum minus X_p)."""
    X = np.asarray(X, dtype=float)
    k0 = math.floor((float(X.min()) + x - mech.max_F[-1]) / mech.X_rev) - 1
    k1 = math.floor((float(X.max()) + x - mech.max_F[0]) / mech.X_rev) + 2
    lifted = (mech.max_F[None, :] + mech.X_rev * np.arange(k0, k1 + 1)[:, None]).ravel()
    t = (lifted[None, :] - X[:, None]).ravel()
    return float(t[t <= x].max()), float(t[t > x].min())


def truth(data):
    """Whether the plan-file dict ``data`` orients its part and whether its records agree,
    decided from its part's vertices and operations alone (never from certify)."""
    p = data["part"]
    part = make_part(p["vertices"], units=p["units"], name=p["name"], thickness=p.get("thickness"),
                     density=p.get("density"))
    mech = Mechanics(part.hull)
    ops = [operation_from_dict(op) for op in data["operations"]]
    rep = replay(mech, ops, start_orientations(mech, data["start"]))
    g = mechanical_symmetry_order(mech)
    k = hull_symmetry_order(mech.hull)
    res = margin_resolution(mech, g)
    final = list(rep.final_states or [])

    why = []
    if data["start"] == "any" and (not ops or ops[0].kind != "squeeze"):
        why.append("start 'any' without the grasp squeeze first")
    for i, (op, margin) in enumerate(zip(ops, rep.margins), start=1):
        if op.kind == "roll" and margin < res:
            why.append(f"roll {i} is {margin:.3g} from a threshold (resolution {res:.3g}): undecided")
    if not is_one_class(final, mech.num_states, g):
        why.append(f"ends in {final}, not one class of the {g}-fold symmetry")

    bad = []
    size = float(np.ptp(part.hull, axis=0).max())
    if not (np.shape(p["hull"]) == part.hull.shape and
            np.allclose(p["hull"], part.hull, atol=REL_GEOMETRY * size, rtol=0)):
        bad.append("hull")
    st = data["states"]
    if not (len(st) == mech.num_states and [s["id"] for s in st] == list(range(mech.num_states)) and
            np.allclose([s["theta"] for s in st], mech.state_theta, atol=REL_GEOMETRY) and
            [(s["edge"], s["jaw"]) for s in st] == [tuple(lab) for lab in mech.state_label]):
        bad.append("states")
    if abs(data["X_rev"] - mech.X_rev) > REL_GEOMETRY * mech.X_rev:
        bad.append("X_rev")
    if p.get("sha256", part.sha256) != part.sha256:
        bad.append("sha256")
    if len(data["sets"]) != len(ops) or any(sorted(a) != list(b) for a, b in zip(data["sets"], rep.sets)):
        bad.append("sets")
    # The words and figures, from a plan rebuilt on the replay with the part's true orders.
    fresh = rewrite_records({**data, "symmetry_order": k}, keep_cells=True)
    for key in ("final_states", "length", "rolls", "paper_notation", "oriented_up_to",
                "reaches_one_class", "mechanical_symmetry_order", "symmetry_order"):
        said = data.get(key, True if key == "reaches_one_class" else fresh[key])
        if key == "final_states":
            said = sorted(said)
        if said != fresh[key]:
            bad.append(key)
    if "total_travel" in data and abs(data["total_travel"] - fresh["total_travel"]) > \
            1e-9 * max(1.0, fresh["total_travel"]):
        bad.append("total_travel")
    measured, claimed = rep.jaw_error_margin, data["jaw_error_margin"]
    if (measured is None) != (claimed is None) or \
            (claimed is not None and claimed > measured + REL_MARGIN * mech.X_rev):
        bad.append("jaw_error_margin")
    undefined = False
    for i, op in enumerate(data["operations"]):
        if op["op"] != "roll" or "cell" not in op:
            continue
        if rep.margins[i] < res:  # on a threshold (within the resolution): no cell holds x
            undefined = True
            continue
        if i == 0:
            if data["start"] != "edges":
                continue  # a roll from an unknown orientation: no cell to speak of
            X = mech.edge_F
        else:
            X = mech.state_F[rep.sets[i - 1]]
        lo, hi = _true_cell(mech, X, float(op["x"]))
        if max(abs(op["cell"][0] - lo), abs(op["cell"][1] - hi)) > CELL_TOL_RESOLUTIONS * res:
            bad.append(f"cell of operation {i + 1}")
    agree = False if bad else (None if undefined else True)
    return Truth(orients=not why, records_agree=agree, why_not_orients=why, disagreements=bad)


# --------------------------------------------------------------------------- mutations
@dataclass
class Mutant:
    kind: str
    variant: str
    base: str
    data: dict
    note: str = ""


def _roll_positions(base, i):
    """Positions (F units) of the orientations before operation i of the (unmutated) base plan."""
    if i == 0:
        return base.mech.edge_F if base.data["start"] == "edges" else None
    return base.mech.state_F[base.data["sets"][i - 1]]


def _with_ops(base, ops):
    d = copy.deepcopy(base.data)
    d["operations"] = ops
    return d


def _variants(base, kind, data, note, variants=(STALE, REWRITTEN, KEPT)):
    out = []
    for v in variants:
        d = data if v == STALE else rewrite_records(data, keep_cells=(v == KEPT))
        out.append(Mutant(kind, v, base.name, copy.deepcopy(d), note))
    return out


def mut_unchanged(base, rng):
    return _variants(base, "unchanged (control)", copy.deepcopy(base.data), "")


def mut_roll_other_cell(base, rng):
    rolls = [i for i in base.roll_indices() if _roll_positions(base, i) is not None]
    if not rolls:
        return []
    i = int(rng.choice(rolls))
    x = base.ops[i]["x"]
    cells = exact_cells(base.mech, _roll_positions(base, i), base.mech.X_rev)
    mid = 0.5 * (cells.lo + cells.hi)
    other = np.flatnonzero(~((cells.lo <= x) & (x <= cells.hi)))
    if not len(other):
        return []
    c = int(rng.choice(other))
    ops = copy.deepcopy(base.ops)
    ops[i]["x"] = float(mid[c])
    return _variants(base, "roll moved to another cell", _with_ops(base, ops),
                     f"op {i + 1}: x {x:.6g} -> {mid[c]:.6g} (cell {cells.lo[c]:.6g}..{cells.hi[c]:.6g})")


def mut_roll_threshold(base, rng):
    rolls = [i for i in base.roll_indices() if "cell" in base.ops[i]]
    if not rolls:
        return []
    i = int(rng.choice(rolls))
    end = int(rng.integers(2))
    ops = copy.deepcopy(base.ops)
    x = ops[i]["x"]
    ops[i]["x"] = float(ops[i]["cell"][end])
    return _variants(base, "roll moved onto a threshold", _with_ops(base, ops),
                     f"op {i + 1}: x {x:.6g} -> cell end {ops[i]['x']:.9g}")


def mut_roll_within_cell(base, rng):
    rolls = [i for i in base.roll_indices() if "cell" in base.ops[i]]
    if not rolls:
        return []
    i = int(rng.choice(rolls))
    ops = copy.deepcopy(base.ops)
    lo, hi = ops[i]["cell"]
    x = ops[i]["x"]
    u = float(rng.uniform(0.25, 0.75))
    if abs(lo + u * (hi - lo) - x) < 0.05 * (hi - lo):  # move it visibly
        u = 0.25 if x > 0.5 * (lo + hi) else 0.75
    ops[i]["x"] = float(lo + u * (hi - lo))
    return _variants(base, "roll moved within its cell", _with_ops(base, ops),
                     f"op {i + 1}: x {x:.6g} -> {ops[i]['x']:.6g} in {lo:.6g}..{hi:.6g}")


def mut_roll_sign(base, rng):
    rolls = base.roll_indices()
    if not rolls:
        return []
    i = int(rng.choice(rolls))
    ops = copy.deepcopy(base.ops)
    ops[i]["x"] = -ops[i]["x"]
    return _variants(base, "roll sign flipped", _with_ops(base, ops), f"op {i + 1}: x -> {ops[i]['x']:.6g}")


def mut_drop(base, rng):
    if not base.ops:
        return []
    i = int(rng.integers(len(base.ops)))
    ops = copy.deepcopy(base.ops)
    gone = ops.pop(i)
    return _variants(base, "operation dropped", _with_ops(base, ops), f"op {i + 1} ({gone['op']}) dropped")


def mut_duplicate(base, rng):
    if not base.ops:
        return []
    i = int(rng.integers(len(base.ops)))
    ops = copy.deepcopy(base.ops)
    ops.insert(i + 1, copy.deepcopy(ops[i]))
    return _variants(base, "operation duplicated", _with_ops(base, ops), f"op {i + 1} ({ops[i]['op']}) doubled")


def mut_swap(base, rng):
    pairs = [(i, j) for i in range(len(base.ops)) for j in range(i + 1, len(base.ops))
             if base.ops[i].get("x") != base.ops[j].get("x")]
    if not pairs:
        return []
    i, j = pairs[int(rng.integers(len(pairs)))]
    ops = copy.deepcopy(base.ops)
    ops[i], ops[j] = ops[j], ops[i]
    return _variants(base, "operations swapped", _with_ops(base, ops), f"ops {i + 1} and {j + 1} swapped")


def mut_grasp(base, rng):
    """Start 'any': the grasp squeeze replaced by a roll.  From an unknown orientation a roll
    ends in every basin, as the squeeze does, so only the rule that an 'any' plan begins with
    the squeeze (a first roll's outcome is not decided) tells this plan from the original."""
    if base.data["start"] != "any" or not base.ops or base.ops[0]["op"] != "squeeze":
        return []
    x = float(rng.uniform(0.1, 0.4)) * base.mech.X_rev
    ops = [{"op": "roll", "x": x}] + copy.deepcopy(base.ops[1:])
    return _variants(base, "grasp squeeze replaced by a roll", _with_ops(base, ops), f"op 1: s -> r_{x:.6g}",
                     variants=(STALE, REWRITTEN))


#: Draws of a vertex move before a mutant of a non-convex outline is given up.
MOVE_TRIES = 20


def mut_vertex(base, rng):
    d = copy.deepcopy(base.data)
    V = np.array(d["part"]["vertices"], dtype=float)
    size = float(np.ptp(base.part.hull, axis=0).max())
    hull_index = base.part.hull_index if base.part.hull_index is not None else np.arange(len(V))
    for _ in range(MOVE_TRIES):  # a move that makes a non-convex outline cross itself is no part: draw again
        v = int(rng.choice(hull_index))
        frac = float(rng.uniform(0.01, 0.20))
        phi = float(rng.uniform(0, 2 * np.pi))
        moved = V.copy()
        moved[v] += frac * size * np.array([np.cos(phi), np.sin(phi)])
        try:
            part = make_part(moved, units=d["part"]["units"])
        except SqueezeRollError:
            continue
        break
    else:
        return []
    d["part"]["vertices"] = moved.tolist()
    note = f"vertex {v} moved by {100 * frac:.1f} % of the size"
    out = _variants(base, "part vertex moved", d, note, variants=(STALE,))
    # rewrite_records keeps the file's symmetry_order: a careful tamperer states the new shape's.
    k = hull_symmetry_order(part.hull)
    out += _variants(base, "part vertex moved", {**d, "symmetry_order": k}, note, variants=(REWRITTEN, KEPT))
    fresh = rewrite_records(d)
    partial = copy.deepcopy(d)  # the part's own fields made consistent, the plan's records left stale
    partial["part"]["hull"], partial["part"]["sha256"] = fresh["part"]["hull"], fresh["part"]["sha256"]
    partial["states"], partial["X_rev"] = fresh["states"], fresh["X_rev"]
    out.append(Mutant("part vertex moved", PART_ONLY, base.name, partial, note))
    return out


def mut_sha(base, rng):
    d = copy.deepcopy(base.data)
    s = d["part"]["sha256"]
    i = int(rng.integers(len(s)))
    d["part"]["sha256"] = s[:i] + ("0" if s[i] != "0" else "1") + s[i + 1:]
    return [Mutant("part sha256 changed", STALE, base.name, d, f"digit {i}")]


def _record(kind, edit):
    def mutate(base, rng):
        d = copy.deepcopy(base.data)
        note = edit(d, base, rng)
        return [] if note is None else [Mutant(kind, STALE, base.name, d, note)]
    mutate.__name__ = f"rec_{kind}"
    return mutate


def _edit_set(d, base, rng):
    if not d["sets"]:
        return None
    i = int(rng.integers(len(d["sets"])))
    s = set(d["sets"][i])
    missing = sorted(set(range(base.mech.num_states)) - s)
    if missing and (len(s) == 1 or rng.random() < 0.5):
        s.add(int(rng.choice(missing)))
    else:
        s.discard(int(rng.choice(sorted(s))))
    d["sets"][i] = sorted(s)
    return f"set {i + 1} -> {d['sets'][i]}"


def _edit_final(d, base, rng):
    m = base.mech.num_states
    f = sorted(d["final_states"])
    other = sorted(set(range(m)) - set(f))
    if not other:
        return None
    d["final_states"] = sorted({(s + 1) % m for s in f}) if rng.random() < 0.5 else sorted(f + [int(rng.choice(other))])
    return f"final_states {f} -> {d['final_states']}"


def _edit_length(d, base, rng):
    d["length"] += 1 if (d["length"] == 0 or rng.random() < 0.5) else -1
    return f"length -> {d['length']}"


def _edit_rolls(d, base, rng):
    d["rolls"] += 1 if (d["rolls"] == 0 or rng.random() < 0.5) else -1
    return f"rolls -> {d['rolls']}"


def _edit_one_class(d, base, rng):
    d["reaches_one_class"] = not d.get("reaches_one_class", True)
    return f"reaches_one_class -> {d['reaches_one_class']}"


def _edit_margin(d, base, rng):
    m = d["jaw_error_margin"]
    if m is None:
        d["jaw_error_margin"] = 0.01 * base.mech.X_rev
    elif rng.random() < 0.5:
        d["jaw_error_margin"] = 1.5 * m
    else:  # just above what the replay measures, far above the rounding
        d["jaw_error_margin"] = m + 1e-6 * base.mech.X_rev
    return f"jaw_error_margin {m!r} -> {d['jaw_error_margin']:.9g}"


def _edit_symmetry(d, base, rng):
    if rng.random() < 0.5:
        d["symmetry_order"] += 1
        return f"symmetry_order -> {d['symmetry_order']}"
    d["mechanical_symmetry_order"] += 2
    return f"mechanical_symmetry_order -> {d['mechanical_symmetry_order']}"


def _edit_notation(d, base, rng):
    s = d["paper_notation"]
    rolls = [op for op in d["operations"] if op["op"] == "roll"]
    if rolls and rng.random() < 0.5:
        x = rolls[0]["x"]
        d["paper_notation"] = s.replace(f"r_{x:.2f}", f"r_{x + 0.01 * (1 if x >= 0 else -1):.2f}", 1)
    else:
        d["paper_notation"] = s + ", s"
    return f"paper_notation {s!r} -> {d['paper_notation']!r}"


RECORD_EDITS = [
    _record("record: a set", _edit_set),
    _record("record: final_states", _edit_final),
    _record("record: length", _edit_length),
    _record("record: rolls", _edit_rolls),
    _record("record: reaches_one_class", _edit_one_class),
    _record("record: jaw_error_margin larger", _edit_margin),
    _record("record: symmetry orders", _edit_symmetry),
    _record("record: paper_notation", _edit_notation),
]
OPERATION_MUTATIONS = [mut_unchanged, mut_roll_other_cell, mut_roll_threshold, mut_roll_within_cell, mut_roll_sign,
                       mut_drop, mut_duplicate, mut_swap, mut_grasp, mut_vertex, mut_sha]


#: Kinds met by few plans (start 'any' only), kept whole.
UNSTRIDED = ("grasp squeeze replaced by a roll",)


def make_mutants(bases, stride=1, records_per_base=len(RECORD_EDITS)):
    """Mutants of the bases.  Each base meets ``records_per_base`` of the record edits, in turn
    (all kept, as are the UNSTRIDED kinds); of the candidates of every other (kind, records) row, every ``stride``-th is
    kept, from an offset that differs from row to row, so that the rows spread over all the
    plans (the unchanged plans themselves are all kept)."""
    rows, out = {}, []
    for b, base in enumerate(bases):
        candidates = []
        for k, mutate in enumerate(OPERATION_MUTATIONS):
            candidates += mutate(base, np.random.default_rng([SEED, b, k]))
        for r in range(records_per_base):
            k = (b * records_per_base + r) % len(RECORD_EDITS)
            candidates += RECORD_EDITS[k](base, np.random.default_rng([SEED, b, 100 + k]))
        for m in candidates:
            row = rows.setdefault((m.kind, m.variant), [len(rows), 0])
            if (m.kind == "unchanged (control)" and m.variant == STALE) or m.kind in UNSTRIDED or \
                    m.kind.startswith("record:") or (row[0] + row[1]) % stride == 0:
                out.append(m)
            row[1] += 1
    return out


# --------------------------------------------------------------------------- judging
@dataclass
class Outcome:
    mutant: Mutant
    truth: Truth
    refused: bool
    by: str  # "read" (SqueezeRollError), "orients", "records", "orients+records" or "" (accepted)
    reasons: list
    orients: bool = None  # the certificate's verdicts (None: the file was not read)
    records: bool = None

    @property
    def misjudged(self):
        return self.refused == self.truth.accept


class Judge:
    """Writes each mutant to a temporary file, reads and certifies it, one Drake scene per part."""

    def __init__(self, tmpdir):
        self.tmpdir = Path(tmpdir)
        self.scenes = {}
        self.count = 0

    def path_of(self, mutant):
        self.count += 1
        path = self.tmpdir / f"mutant_{self.count}.json"
        path.write_text(json.dumps(mutant.data))
        return path

    def __call__(self, mutant):
        t = truth(mutant.data)
        path = self.path_of(mutant)
        try:
            plan, mech = read_plan(path)
        except SqueezeRollError as exc:
            return Outcome(mutant, t, True, "read", [str(exc)])
        p = plan.part
        key = (p.sha256, p.thickness, p.density_kg_m3)
        if key not in self.scenes:
            self.scenes[key] = build_scene(part=p)
        cert = certify(plan, mech, CertifyConfig(tolerances=False), scene=self.scenes[key])  # judged on orients and records
        by = "+".join(n for n in ("orients", "records") if not cert.verdicts[n].holds)
        return Outcome(mutant, t, not cert.certified, by, list(cert.reasons), orients=cert.orients.holds,
                       records=cert.records.holds)


def run_cli(path):
    """Exit status of ``squeezeroll certify path`` (its output swallowed)."""
    with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
        return cli_main(["certify", str(path)])


def judge_all(mutants, tmpdir, cli_sample=0, cli_kinds=None):
    """(outcomes, cli): every mutant judged; the CLI's exit status, as (outcome, status), for the
    first ``cli_sample`` mutants of each (kind, records) row (of each of ``cli_kinds`` if given)."""
    judge = Judge(tmpdir)
    outcomes, cli, seen = [], [], {}
    for m in mutants:
        o = judge(m)
        outcomes.append(o)
        if cli_kinds is not None and m.kind not in cli_kinds:
            continue
        key = m.kind if cli_kinds is not None else (m.kind, m.variant)
        seen[key] = seen.get(key, 0) + 1
        if seen[key] <= cli_sample:
            cli.append((o, run_cli(judge.path_of(m))))
    return outcomes, cli


def table(outcomes):
    """Per (kind, variant): [mutants, refused, accepted, expected refused, expected accepted, misjudged,
    refused on reading, orients fails, records fail]."""
    rows = OrderedDict()
    for o in outcomes:
        r = rows.setdefault((o.mutant.kind, o.mutant.variant), [0] * 9)
        r[0] += 1
        r[1] += o.refused
        r[2] += not o.refused
        r[3] += not o.truth.accept
        r[4] += o.truth.accept
        r[5] += o.misjudged
        r[6] += o.by == "read"
        r[7] += o.orients is False
        r[8] += o.records is False
    return OrderedDict(sorted(rows.items(), key=lambda kv: (KINDS.index(kv[0][0]), VARIANTS.index(kv[0][1]))))


def markdown(outcomes):
    rows = table(outcomes)
    lines = ["| kind | records | mutants | refused | accepted | expected (refuse / accept) | misjudged "
             "| refused by: read / orients / records |",
             "|---|---|---:|---:|---:|---:|---:|---:|"]
    total = [0] * 9
    for (kind, variant), r in rows.items():
        lines.append(f"| {kind} | {variant} | {r[0]} | {r[1]} | {r[2]} | {r[3]} / {r[4]} | {r[5]} "
                     f"| {r[6]} / {r[7]} / {r[8]} |")
        total = [a + b for a, b in zip(total, r)]
    lines.append(f"| **all** | | **{total[0]}** | **{total[1]}** | **{total[2]}** | "
                 f"**{total[3]} / {total[4]}** | **{total[5]}** | {total[6]} / {total[7]} / {total[8]} |")
    return "\n".join(lines)


def describe(o):
    m = o.mutant
    return (f"{m.base} | {m.kind} [{m.variant}] {m.note}: truth orients={o.truth.orients} "
            f"({'; '.join(o.truth.why_not_orients) or 'yes'}), records agree={o.truth.records_agree} "
            f"({', '.join(o.truth.disagreements) or 'all'}); certify refused={o.refused} by {o.by or '-'}: "
            f"{'; '.join(o.reasons)[:400]}")


def verdict_errors(o):
    """How the certificate's verdicts differ from the truth (empty when they agree): a file
    refused on reading must have records that disagree; otherwise ``orients`` and ``records``
    must each be what the truth says (records: unless a cell is undefined)."""
    if o.by == "read":
        return [] if o.truth.records_agree is not True else ["refused on reading, but its records agree"]
    errors = []
    if o.orients != o.truth.orients:
        errors.append(f"orients verdict {o.orients}, truth {o.truth.orients}")
    if o.truth.records_agree is not None and o.records != o.truth.records_agree:
        errors.append(f"records verdict {o.records}, truth {o.truth.records_agree}")
    return errors


def check(outcomes, cli, *, min_total=0, min_accept=0, min_refuse=0):
    """The suite's assertions (see the module docstring)."""
    misjudged = [o for o in outcomes if o.misjudged]
    assert not misjudged, f"{len(misjudged)} mutants misjudged by certify:\n" + \
        "\n".join(describe(o) for o in misjudged[:20])
    wrong = [(o, e) for o in outcomes for e in [verdict_errors(o)] if e]
    assert not wrong, f"{len(wrong)} mutants refused for the wrong reason:\n" + \
        "\n".join(f"{'; '.join(e)}: {describe(o)}" for o, e in wrong[:20])
    for o, status in cli:
        want = 0 if o.truth.accept else (2 if o.by == "read" else 1)
        assert status == want, f"CLI exit {status}, expected {want}: {describe(o)}"
    assert {status for _, status in cli} >= ({0, 1, 2} if len(cli) >= 6 else set())
    for o in outcomes:  # the truth itself: a rewrite without cells is consistent
        if o.mutant.variant == REWRITTEN:
            assert o.truth.records_agree is True, describe(o)
    rows = table(outcomes)
    for (kind, variant), r in rows.items():  # the controls and the moves within a cell orient, records true
        if kind == "unchanged (control)" or (kind == "roll moved within its cell" and variant != STALE):
            assert r[4] == r[0], (kind, variant, r)
    accept = sum(o.truth.accept for o in outcomes)
    assert len(outcomes) >= min_total, len(outcomes)
    assert accept >= min_accept and len(outcomes) - accept >= min_refuse, (accept, len(outcomes) - accept)


# --------------------------------------------------------------------------- tests
#: The default subset: two small plans (one per start), every (kind, records) row once.
QUICK_BASES = ("trapezoid/any/exact", "triangle/edges/exact")
#: Kinds whose first mutant the default subset also certifies through the CLI (exits 0, 1 and 2).
QUICK_CLI = ("unchanged (control)", "roll moved onto a threshold", "roll moved within its cell", "operation dropped",
             "part sha256 changed", "record: length")
#: The full suite keeps every FULL_STRIDE-th candidate of each row (about 20 per row).
FULL_STRIDE = 3


def run_suite(tmpdir, quick=False):
    t0 = time.perf_counter()
    bases = make_bases(tmpdir, only=QUICK_BASES if quick else None)
    mutants = make_mutants(bases, stride=2 if quick else FULL_STRIDE, records_per_base=4 if quick else 2)
    outcomes, cli = judge_all(mutants, tmpdir, cli_sample=1 if quick else 2, cli_kinds=QUICK_CLI if quick else None)
    return bases, outcomes, cli, time.perf_counter() - t0


def test_certify_mutations_quick(tmp_path):
    bases, outcomes, cli, dt = run_suite(tmp_path, quick=True)
    print(f"\n{len(bases)} plans, {len(outcomes)} mutants, {len(cli)} through the CLI, {dt:.1f} s")
    print(markdown(outcomes))
    check(outcomes, cli, min_total=35, min_accept=8, min_refuse=20)


@pytest.mark.slow
def test_certify_mutations_full(tmp_path):
    bases, outcomes, cli, dt = run_suite(tmp_path)
    print(f"\n{len(bases)} plans, {len(outcomes)} mutants, {len(cli)} through the CLI, {dt:.1f} s")
    print(markdown(outcomes))
    check(outcomes, cli, min_total=500, min_accept=100, min_refuse=300)


if __name__ == "__main__":
    with tempfile.TemporaryDirectory() as tmp:
        bases, outcomes, cli, dt = run_suite(tmp)
    print(f"Certificate mutation suite (`python tests/test_certify_mutations.py`): {len(bases)} plans "
          f"({len(outcomes)} mutants, {len(cli)} also through `squeezeroll certify`), {dt:.0f} s.\n")
    print(markdown(outcomes))
    wrong = [o for o in outcomes if verdict_errors(o)]
    print(f"\nMisjudged (refused though it orients with true records, or accepted though it does not): "
          f"{sum(o.misjudged for o in outcomes)}; refused for a wrong reason (orients / records verdict "
          f"against the truth): {len(wrong)}; CLI exit status as expected: "
          f"{sum(st == (0 if o.truth.accept else 2 if o.by == 'read' else 1) for o, st in cli)} of {len(cli)}.")
    for o in outcomes:
        if o.misjudged or verdict_errors(o):
            print("MISJUDGED:", "; ".join(verdict_errors(o)), describe(o), file=sys.stderr)
    try:
        check(outcomes, cli, min_total=500, min_accept=100, min_refuse=300)
    except AssertionError as exc:
        print(f"FAILED: {exc}", file=sys.stderr)
        sys.exit(1)
