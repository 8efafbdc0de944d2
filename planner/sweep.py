"""The Fig. 7 sweep (paper Sec. V): shortest plan lengths of random n-gons, in parallel, resumable.

Part ``(n, index)`` of a seed is ``random_polygon(n, seed, index)`` (its own random stream, so a
part is the same whatever worker draws it).  For each part the sweep records the shortest plan
length (docs/conventions.md: the grasp squeeze counts for start ``any``) under every requested start
convention and roll set, the length of the paper's linear plan (the squeeze and ``mq - 1``
rolls), the number of states and the mechanical symmetry order.

Work is cut into *chunks*: the part indices ``[lo, hi)`` of one n, ``lo`` a multiple of
CHUNK_SIZE.  Chunks run on a local process pool or on a Dask distributed cluster and come back
as records; only the parent process writes.  Each record is one line of the checkpoint
``DIR/fig7-seed<S>.checkpoint.jsonl`` (appended, flushed and fsynced before it counts), so an
interrupted sweep loses at most the chunks in flight.  A restart reads the checkpoint, drops a
torn last line, and runs only what is missing; results are assembled per chunk id and index,
so nothing is ever counted twice, and a finished sweep re-run computes nothing.  The header
and every record carry a fingerprint of the code that computes them (code_fingerprint): a
checkpoint made by other planner code is set aside and recomputed, never mixed in, and a
Dask worker running other code is refused.

The aggregate (``fig7.json``, ``fig7.csv``) depends only on the per-part values, sorted by
(n, index): the same for a seed whatever the number or kind of workers.
"""
import csv
import functools
import hashlib
import importlib
import inspect
import io
import json
import os
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.files import read_json, write_atomic, write_json
from squeezeroll.models.hull import REL_TOL, bbox_diagonal, convex_hull
from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.random_part import random_polygon
from squeezeroll.models.workers import run_tasks
from squeezeroll.planner.linear import linear_roll
from squeezeroll.planner.problem import ROLL_SETS, STARTS, Problem
from squeezeroll.planner.search import shortest_length

#: Part indices per chunk (a few tenths of a second of work each).
CHUNK_SIZE = 250
#: The paper's Sec. V: 5000 polygons for each n = 3..12.
DEFAULT_SAMPLES = 5000
DEFAULT_SIZES = tuple(range(3, 13))
#: Seed of the committed figures (the Fig. 6 pentagon is index 64 of it).
DEFAULT_SEED = 2002
CHECKPOINT_SCHEMA = "squeezeroll.fig7-checkpoint/1"
FIG7_SCHEMA = "squeezeroll.fig7/1"
#: Per-part values every record carries besides the plan lengths.
EXTRA_KEYS = ("linear", "states", "symmetry")
#: A lean hull is used only when every vertex is this far (relative to the part's size) from
#: the line through its neighbours and from them; convex_hull would then drop nothing.
LEAN_HULL_MARGIN = 1e3 * REL_TOL


def convention_key(start, roll_set):
    """The key of one convention in records and summaries: ``"edges/paper"``."""
    return f"{start}/{roll_set}"


@dataclass(frozen=True)
class SweepConfig:
    """What to sweep.  samples: parts per n.  sizes: vertex counts.  starts, roll_sets:
    conventions (docs/conventions.md), every combination is computed.  chunk_size: parts per chunk."""
    samples: int = DEFAULT_SAMPLES
    seed: int = DEFAULT_SEED
    sizes: tuple = DEFAULT_SIZES
    starts: tuple = STARTS
    roll_sets: tuple = ROLL_SETS
    chunk_size: int = CHUNK_SIZE

    def __post_init__(self):
        if isinstance(self.samples, bool) or not isinstance(self.samples, (int, np.integer)) or self.samples < 1:
            raise SqueezeRollError(f"SweepConfig: 'samples' must be an integer >= 1; given {self.samples!r}.")
        if isinstance(self.seed, bool) or not isinstance(self.seed, (int, np.integer)) or self.seed < 0:
            raise SqueezeRollError(f"SweepConfig: 'seed' must be an integer >= 0; given {self.seed!r}.")
        sizes = tuple(self.sizes)
        if not sizes or any(isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 3 for n in sizes):
            raise SqueezeRollError(f"SweepConfig: 'sizes' must be vertex counts >= 3; given {list(sizes)!r}.")
        for name, values, allowed in (("starts", self.starts, STARTS), ("roll_sets", self.roll_sets, ROLL_SETS)):
            bad = [v for v in values if v not in allowed]
            if bad or not values:
                raise SqueezeRollError(f"SweepConfig: '{name}' must be a non-empty list of {', '.join(allowed)}; "
                                       f"given {list(values)!r}.")
        if self.chunk_size < 1:
            raise SqueezeRollError(f"SweepConfig: 'chunk_size' must be >= 1; given {self.chunk_size!r}.")
        object.__setattr__(self, "sizes", tuple(sorted(set(int(n) for n in sizes))))
        object.__setattr__(self, "starts", tuple(dict.fromkeys(self.starts)))
        object.__setattr__(self, "roll_sets", tuple(dict.fromkeys(self.roll_sets)))
        object.__setattr__(self, "samples", int(self.samples))
        object.__setattr__(self, "seed", int(self.seed))

    @property
    def conventions(self):
        """(start, roll_set) pairs, starts outer."""
        return [(s, r) for s in self.starts for r in self.roll_sets]

    @property
    def keys(self):
        return [convention_key(s, r) for s, r in self.conventions]

    def chunks(self):
        """(n, lo, hi) of every chunk, in (n, lo) order."""
        return [(n, lo, min(lo + self.chunk_size, self.samples))
                for n in self.sizes for lo in range(0, self.samples, self.chunk_size)]


# --------------------------------------------------------------------------- one part
def random_hull(n, seed, index):
    """The cleaned hull ((n, 2), docs/conventions.md order) of random part (n, seed, index).

    Equal to ``make_part(random_polygon(n, seed, index)).hull``.  The generator's polygon is
    already convex and counter-clockwise, so when no vertex is near-collinear or near-duplicate
    (always, in practice) cleaning only renumbers from the lowest-x vertex; otherwise it falls
    back to models/hull.py.
    """
    v = random_polygon(n, seed, index)
    prev, nxt = np.roll(v, 1, axis=0), np.roll(v, -1, axis=0)
    size = bbox_diagonal(v)
    ac, ab = nxt - prev, v - prev
    chord = np.hypot(ac[:, 0], ac[:, 1])
    bulge = ac[:, 1] * ab[:, 0] - ac[:, 0] * ab[:, 1]  # > 0: v lies right of prev -> next (ccw, convex)
    edge = np.hypot(*(nxt - v).T)
    if (bulge / np.maximum(chord, 1e-300)).min() > LEAN_HULL_MARGIN * size and edge.min() > LEAN_HULL_MARGIN * size:
        start = int(np.lexsort((v[:, 1], v[:, 0]))[0])
        return np.roll(v, -start, axis=0)
    return convex_hull(v, where=f"random part n={n} seed={seed} index={index}").vertices


def part_record(hull, conventions):
    """Per-part values of the sweep for one hull.

    Builds the Mechanics once and one Problem per convention (``Problem.variant``), sharing what
    does not depend on the start convention: the mechanical symmetry order (one computation per
    part) and, per roll set, the paper's probes and the arc table.

    Returns {convention key: shortest length or None, "linear": linear plan length or None
    (a tie between classes), "states": num_states, "symmetry": mechanical symmetry order}.
    """
    mech = Mechanics(hull)
    base = Problem(mech, start="any", roll_set="exact")
    symmetry = base.mechanical_symmetry_order  # computed once; every variant shares it
    last = {}  # roll set -> the latest problem with it (its arc table is shared)
    out = {}
    for start, roll_set in conventions:
        problem = last.get(roll_set, base).variant(start=start, roll_set=roll_set)
        out[convention_key(start, roll_set)] = shortest_length(problem)
        last[roll_set] = problem
    try:
        _, _, n_rolls = linear_roll(base)
        out["linear"] = 1 + int(n_rolls)
    except SqueezeRollError:
        out["linear"] = None
    out["states"] = int(mech.num_states)
    out["symmetry"] = int(symmetry)
    return out


def run_chunk(task):
    """Compute one chunk.  task: (seed, n, lo, hi, keys) with keys the convention keys wanted.

    Returns the checkpoint record {"chunk", "n", "lo", "hi", "values": {key: [per part]},
    "seconds"}.  A top-level function of plain data, for process pools and Dask workers.
    """
    seed, n, lo, hi, keys = task
    conventions = [tuple(k.split("/")) for k in keys]
    t0 = time.perf_counter()
    values = {k: [] for k in list(keys) + list(EXTRA_KEYS)}
    for index in range(lo, hi):
        rec = part_record(random_hull(n, seed, index), conventions)
        for k in values:
            values[k].append(rec[k])
    return {"chunk": chunk_id(n, lo), "n": int(n), "lo": int(lo), "hi": int(hi), "values": values,
            "code": code_fingerprint(), "seconds": round(time.perf_counter() - t0, 4)}


#: Modules whose code decides a record's values (besides this module's per-part functions).
FINGERPRINT_MODULES = ("squeezeroll.models.random_part", "squeezeroll.models.hull", "squeezeroll.models.mechanics",
                       "squeezeroll.models.rollsets", "squeezeroll.models.symmetry", "squeezeroll.planner.search",
                       "squeezeroll.planner.arcs", "squeezeroll.planner.linear", "squeezeroll.planner.problem",
                       "squeezeroll.planner.dag")


@functools.lru_cache(maxsize=1)
def code_fingerprint():
    """A short hash of the code that computes a record: a checkpoint made by other code is
    stale (its chunks are recomputed, never mixed with new ones)."""
    h = hashlib.sha256()
    for name in FINGERPRINT_MODULES:
        h.update(Path(importlib.import_module(name).__file__).read_bytes())
    for fn in (random_hull, part_record, run_chunk):
        h.update(inspect.getsource(fn).encode())
    return h.hexdigest()[:16]


def chunk_id(n, lo):
    return f"n{n}:{lo}"


# --------------------------------------------------------------------------- checkpoint
def checkpoint_path(out_dir, seed):
    return Path(out_dir) / f"fig7-seed{seed}.checkpoint.jsonl"


class Checkpoint:
    """The line-oriented JSON checkpoint of one seed: a header line, then one record per line.

    Records are merged per chunk id: for each key the record with the most parts wins (all
    records of a chunk agree on the parts they share; the computation is deterministic).
    """

    def __init__(self, path, seed, chunk_size, code=None):
        self.path = Path(path)
        self.seed, self.chunk_size = int(seed), int(chunk_size)
        self.code = code or code_fingerprint()
        self.values = {}  # chunk id -> {key: list}
        self.notes = []
        if self.path.exists() and not self._read():
            stale = self.path.with_name(self.path.name + ".stale")
            os.replace(self.path, stale)
            self.notes.append(f"{self.path}: computed by other planner code; moved to {stale.name}, recomputing.")
        if not self.path.exists():
            header = {"schema": CHECKPOINT_SCHEMA, "seed": self.seed, "chunk_size": self.chunk_size,
                      "code": self.code,
                      "generator": "squeezeroll.models.random_part.random_polygon(n, seed, index)"}
            write_atomic(self.path, json.dumps(header) + "\n")

    def _read(self):
        """Load the records; False (nothing loaded) when the planner code has changed since."""
        where = str(self.path)
        try:
            raw = self.path.read_bytes()
        except OSError as exc:
            raise SqueezeRollError(f"{where}: cannot read the checkpoint ({exc.strerror}).") from None
        lines = raw.split(b"\n")
        torn = lines[-1] != b""  # a last line without newline: a write cut short
        good_bytes = len(raw) - len(lines[-1])
        lines = lines[:-1]
        try:
            header = json.loads(lines[0]) if lines else None
        except json.JSONDecodeError:
            header = None
        if not isinstance(header, dict) or header.get("schema") != CHECKPOINT_SCHEMA:
            raise SqueezeRollError(f"{where}: not a squeezeroll Fig. 7 checkpoint (line 1 is no "
                                   f"{CHECKPOINT_SCHEMA} header); remove it or choose another output folder.")
        if header.get("seed") != self.seed or header.get("chunk_size") != self.chunk_size:
            raise SqueezeRollError(f"{where}: checkpoint of seed {header.get('seed')} with chunk size "
                                   f"{header.get('chunk_size')}; this sweep needs seed {self.seed}, chunk size "
                                   f"{self.chunk_size}.")
        if header.get("code") != self.code:
            return False
        for lineno, line in enumerate(lines[1:], start=2):
            if not line.strip():
                continue
            try:
                self._merge(json.loads(line))
            except (json.JSONDecodeError, KeyError, TypeError, ValueError):
                raise SqueezeRollError(f"{where}: line {lineno} is not a valid chunk record; the checkpoint is "
                                       "damaged (remove the line or the file).") from None
        if torn:  # drop the torn tail so that the next record starts on a line of its own
            with open(self.path, "r+b") as fh:
                fh.truncate(good_bytes)
                fh.flush()
                os.fsync(fh.fileno())
        return True

    def _merge(self, rec):
        cid = chunk_id(int(rec["n"]), int(rec["lo"]))
        if rec["chunk"] != cid or int(rec["hi"]) <= int(rec["lo"]):
            raise ValueError("bad chunk id")
        size = int(rec["hi"]) - int(rec["lo"])
        have = self.values.setdefault(cid, {})
        for key, vals in rec["values"].items():
            if len(vals) != size:
                raise ValueError("wrong number of values")
            if len(vals) > len(have.get(key, ())):
                have[key] = list(vals)

    def missing(self, n, lo, hi, keys):
        """Keys of chunk (n, lo) not yet known for all parts lo..hi-1."""
        have = self.values.get(chunk_id(n, lo), {})
        return [k for k in keys if len(have.get(k, ())) < hi - lo]

    def append(self, rec):
        """Add a finished record: one line, flushed and fsynced, then merged."""
        if rec.get("code") != self.code:
            raise SqueezeRollError(f"a worker computed chunk {rec.get('chunk')} with other squeezeroll code "
                                   f"(fingerprint {rec.get('code')}, here {self.code}); install the same version "
                                   "on every Dask worker.")
        line = json.dumps(rec, separators=(",", ":")) + "\n"
        with open(self.path, "a") as fh:
            fh.write(line)
            fh.flush()
            os.fsync(fh.fileno())
        self._merge(rec)

    def get(self, n, lo, hi, key):
        return self.values[chunk_id(n, lo)][key][: hi - lo]


# --------------------------------------------------------------------------- running
def ensure_output_dir(out_dir):
    """Create ``out_dir`` and check that files can be written there; SqueezeRollError if not."""
    path = Path(out_dir)
    try:
        if path.exists() and not path.is_dir():
            raise SqueezeRollError(f"{out_dir}: the output folder is a file; give a folder.")
        path.mkdir(parents=True, exist_ok=True)
        probe = path / f".write-test-{os.getpid()}"
        probe.write_bytes(b"")
        probe.unlink()
    except OSError as exc:
        raise SqueezeRollError(f"{out_dir}: cannot write to the output folder ({exc.strerror or exc}).") from None
    return path


@dataclass
class SweepRun:
    """What one call of run_sweep did: chunks computed now, chunks found finished, wall time (s)."""
    computed_chunks: int = 0
    reused_chunks: int = 0
    computed_parts: int = 0
    wall_s: float = 0.0
    complete: bool = True
    values: dict = field(default_factory=dict)  # (n, key) -> (samples,) list
    notes: list = field(default_factory=list)  # what the checkpoint needed (e.g. stale, recomputed)


def run_sweep(config, out_dir, *, workers=None, scheduler=None, progress=True, limit=None):
    """Run (or resume) the sweep of ``config`` with its checkpoint in ``out_dir``.

    workers: local processes (default: every core; 1 runs in this process).  scheduler: a Dask
    scheduler address (``tcp://host:8786``); then the chunks run on that cluster.  limit: stop
    after this many new chunks (a deliberate interruption, for tests).  Returns a SweepRun with
    the per-part values when complete.
    """
    out = ensure_output_dir(out_dir)
    t0 = time.perf_counter()
    ckpt = Checkpoint(checkpoint_path(out, config.seed), config.seed, config.chunk_size)
    wanted = config.keys + list(EXTRA_KEYS)
    tasks = []
    run = SweepRun(notes=list(ckpt.notes))
    for n, lo, hi in config.chunks():
        miss = ckpt.missing(n, lo, hi, wanted)
        if miss:
            keys = [k for k in config.keys if k in miss] or config.keys[:1]
            tasks.append((config.seed, n, lo, hi, tuple(keys)))
        else:
            run.reused_chunks += 1
    # Largest parts first: the slowest chunks do not trail at the end.
    tasks.sort(key=lambda t: (-t[1], t[2]))
    if limit is not None:
        tasks = tasks[: max(0, int(limit))]
    if tasks:
        bar = _progress_bar(sum(t[3] - t[2] for t in tasks), progress)
        try:
            for rec in _execute(tasks, workers, scheduler):
                ckpt.append(rec)
                run.computed_chunks += 1
                run.computed_parts += rec["hi"] - rec["lo"]
                bar.update(rec["hi"] - rec["lo"])
        finally:
            bar.close()
    run.wall_s = time.perf_counter() - t0
    run.complete = all(not ckpt.missing(n, lo, hi, wanted) for n, lo, hi in config.chunks())
    if run.complete:
        for n in config.sizes:
            for key in wanted:
                run.values[(n, key)] = [v for nn, lo, hi in config.chunks() if nn == n
                                        for v in ckpt.get(n, lo, hi, key)]
    return run


def _progress_bar(total, enabled):
    from tqdm import tqdm
    import sys
    tty = sys.stderr.isatty()
    return tqdm(total=total, unit="part", desc="Fig. 7 sweep", disable=not enabled, smoothing=0.05,
                dynamic_ncols=True, mininterval=0.1 if tty else 5.0)


def _execute(tasks, workers, scheduler):
    """Yield the records of ``tasks`` as they finish (any order); a failed chunk ends the sweep."""
    for _, rec, error in run_tasks(run_chunk, tasks, workers=workers, scheduler=scheduler,
                                   preload=["squeezeroll.planner.sweep"]):
        if error is not None:
            raise error
        yield rec


# --------------------------------------------------------------------------- summary
def summarize(config, run):
    """The fig7.json object from a complete run (deterministic for the config)."""
    if not run.complete:
        raise SqueezeRollError("summarize: the sweep is not complete (run_sweep has chunks left).")
    keys = config.keys
    lengths = {(n, k): run.values[(n, k)] for n in config.sizes for k in keys + ["linear"]}
    top = max([v for (n, k), vals in lengths.items() if k != "linear" for v in vals if v is not None] + [1])
    top_linear = max([v for (n, k), vals in lengths.items() if k == "linear" for v in vals if v is not None] + [1])
    curves, linear_rows, states_rows, unreachable, not_two, paired = [], [], [], [], [], []
    for n in config.sizes:
        states = np.array(run.values[(n, "states")])
        sym = np.array(run.values[(n, "symmetry")])
        for start, roll_set in config.conventions:
            key = convention_key(start, roll_set)
            curves.append(_curve(n, start, roll_set, lengths[(n, key)], top, states, config))
            for i, v in enumerate(lengths[(n, key)]):
                if v is None:
                    unreachable.append({"n": n, "index": i, "start": start, "roll_set": roll_set})
        linear = lengths[(n, "linear")]
        lin = np.array([np.nan if v is None else v for v in linear], dtype=float)
        row = {"n": n, "counts": _counts(linear, top_linear), "mean": _mean(lin), "max": _max(lin),
               "ties": int(np.isnan(lin).sum()), "always_n_minus_1_rolls": bool(np.all(lin - 1 == n - 1)),
               "fraction_n_minus_1_rolls": float(np.mean(lin - 1 == n - 1))}
        row["excess_over_optimum"] = {}
        for key in keys:
            opt = np.array([np.nan if v is None else v for v in lengths[(n, key)]], dtype=float)
            both = ~np.isnan(opt) & ~np.isnan(lin)
            row["excess_over_optimum"][key] = {
                "mean": _mean(lin[both] - opt[both]),
                "fraction_linear_longer": float(np.mean(lin[both] > opt[both])) if both.any() else None}
        linear_rows.append(row)
        m_counts = np.bincount(states, minlength=2 * n + 1)
        states_rows.append({"n": n, "mean": float(states.mean()),
                            "counts": {str(m): int(c) for m, c in enumerate(m_counts) if c},
                            "symmetry_counts": {str(g): int(c) for g, c in enumerate(np.bincount(sym)) if c}})
        paired.append(_paired(n, config, lengths))
        # Final set size of a plan that reaches one class: g states (2 for an asymmetric part).
        for key in keys:
            for i, (v, g) in enumerate(zip(lengths[(n, key)], sym)):
                if v is None or g != 2:
                    not_two.append({"n": n, "index": i, "convention": key,
                                    "reason": "no plan reaches one class" if v is None else
                                    f"mechanical symmetry {int(g)}: ends in {int(g)} states"})
    return {
        "schema": FIG7_SCHEMA,
        "figure": "Moll, Goldberg, Erdmann, Fearing, ICRA 2002, Fig. 7",
        "samples": config.samples, "seed": config.seed, "sizes": list(config.sizes),
        "starts": list(config.starts), "roll_sets": list(config.roll_sets),
        "generator": "squeezeroll.models.random_part.random_polygon(n, seed, index), index 0..samples-1",
        "length_convention": ("number of operations (docs/conventions.md): start 'any' counts the grasp squeeze; "
                              "start 'edges' starts in any edge orientation, first operation a squeeze or a "
                              "roll; the squeeze ending each roll is not counted"),
        "cdf_definition": "cdf[k-1] = P(length <= k) for k = 1..max_length, over all samples",
        "max_length": top,
        "max_linear_length": top_linear,
        "curves": curves,
        "linear": linear_rows,
        "states": states_rows,
        "paired": paired,
        "unreachable": {"count": len(unreachable), "parts": unreachable},
        "not_two_final_states": {"count": len(not_two), "parts": not_two[:200]},
    }


def _paired(n, config, lengths):
    """Part-by-part comparisons for one n: the paper's roll set against the exact one (per start)
    and start edges against start any (per roll set), as fractions of the parts."""
    def arr(key):
        return np.array([np.nan if v is None else v for v in lengths[(n, key)]], dtype=float)
    row = {"n": n, "paper_vs_exact": {}, "edges_vs_any": {}}
    if {"paper", "exact"} <= set(config.roll_sets):
        for start in config.starts:
            p, e = arr(convention_key(start, "paper")), arr(convention_key(start, "exact"))
            row["paper_vs_exact"][start] = {"longer": float(np.mean(p > e)), "shorter": float(np.mean(p < e)),
                                            "mean_difference": float(np.nanmean(p - e))}
    if {"any", "edges"} <= set(config.starts):
        for roll_set in config.roll_sets:
            a, e = arr(convention_key("any", roll_set)), arr(convention_key("edges", roll_set))
            row["edges_vs_any"][roll_set] = {"shorter": float(np.mean(e < a)), "longer": float(np.mean(e > a)),
                                             "mean_difference": float(np.nanmean(e - a))}
    return row


def _counts(vals, top):
    c = [0] * (top + 1)
    for v in vals:
        if v is not None:
            c[v] += 1
    return c


def _mean(a):
    a = np.asarray(a, dtype=float)
    a = a[~np.isnan(a)]
    return float(a.mean()) if len(a) else None


def _max(a):
    a = np.asarray(a, dtype=float)
    a = a[~np.isnan(a)]
    return int(a.max()) if len(a) else None


def _curve(n, start, roll_set, vals, top, states, config):
    counts = _counts(vals, top)
    total = len(vals)
    cdf = (np.cumsum(counts)[1:] / total).tolist()
    arr = np.array([np.nan if v is None else v for v in vals], dtype=float)
    classes = states // 2
    by_classes = {}
    for q in np.unique(classes):
        sel = (classes == q) & ~np.isnan(arr)
        if sel.any():
            by_classes[str(int(q))] = {"count": int(sel.sum()), "mean": float(arr[sel].mean())}
    return {"n": n, "start": start, "roll_set": roll_set, "cdf": [round(p, 12) for p in cdf],
            "counts": counts, "samples": total, "unreachable": int(np.isnan(arr).sum()),
            "mean": _mean(arr), "std": float(np.nanstd(arr)) if (~np.isnan(arr)).any() else None,
            "max": _max(arr), "fraction_below_4": float(np.mean(arr < 4)),
            "mean_rolls_after_grasp": (_mean(arr - 1) if start == "any" else None),
            "by_state_pairs": by_classes}


def write_outputs(summary, out_dir):
    """Write DIR/fig7.json and DIR/fig7.csv (long form: one row per curve and length)."""
    out = Path(out_dir)
    write_json(out / "fig7.json", summary)
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["n", "plan", "start", "roll_set", "operations", "count", "cdf"])
    for c in summary["curves"]:
        for k in range(1, summary["max_length"] + 1):
            w.writerow([c["n"], "shortest", c["start"], c["roll_set"], k, c["counts"][k], f"{c['cdf'][k - 1]:.6f}"])
    for row in summary["linear"]:
        acc = 0
        samples = summary["samples"]
        for k in range(1, summary["max_linear_length"] + 1):
            acc += row["counts"][k]
            w.writerow([row["n"], "linear", "any", "-", k, row["counts"][k], f"{acc / samples:.6f}"])
    write_atomic(out / "fig7.csv", buf.getvalue())
    return out / "fig7.json", out / "fig7.csv"


def sweep(config, out_dir, *, workers=None, scheduler=None, progress=True):
    """Run or resume the sweep and write fig7.json / fig7.csv.  Returns (summary, SweepRun)."""
    run = run_sweep(config, out_dir, workers=workers, scheduler=scheduler, progress=progress)
    summary = summarize(config, run)
    write_outputs(summary, out_dir)
    return summary, run


def summary_curves(summary, start, roll_set):
    """The curves (one per n) of the summary ``summary`` (fig7.json) for one convention."""
    return [c for c in summary["curves"] if c["start"] == start and c["roll_set"] == roll_set]


def load_summary(path):
    """Read a fig7.json written by write_outputs."""
    where = str(path)
    data = read_json(path, what=f"{FIG7_SCHEMA} file")
    if not isinstance(data, dict) or data.get("schema") != FIG7_SCHEMA:
        raise SqueezeRollError(f"{where}: not a {FIG7_SCHEMA} file.")
    return data
