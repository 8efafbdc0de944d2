"""Reports of every part file in a folder, or of every part in a layout or drawing that holds
several (``squeezeroll report --batch FOLDER|FILE -o DIR``).

Each part file (every extension the loaders read; the folder only, not its subfolders), or
each part of the file with the selector that names it (models/formats/selection.py), gets its own
report in ``DIR/<name>/``; ``DIR/index.html`` has one row per part (states, plan
length, required and minimum friction, certified or not, links) and ``DIR/index.csv`` the
same.  A part file that cannot be read, or whose report fails, is reported in its row and
does not stop the others.

Each part is a task (report_task), run in this process, on local processes or on a Dask
cluster (models/workers.py run_tasks); the rows are the same whichever runs them.

Resumable: ``DIR/batch.json`` records, per part file, its sha256, the options (the figures
drawn among them) and its row, rewritten atomically as each part finishes.  Each part's report is
written into a hidden temporary folder ``DIR/.<name>.tmp`` and renamed into place whole, with
``.batch_key`` in it: the sha256 of the part file, the options and the folder's name it was
written for.  A re-run skips a part whose file and options are unchanged and whose folder's key
is theirs (an unchanged bad file keeps its error row), so a part's folder never mixes files of
two runs.  One run at a time: ``DIR/batch.lock`` holds the running batch's pid, host and options;
a second run is refused while that process lives, and a lock left by a dead one is taken over
(with a note).  Temporary files and folders a killed run left (``DIR/.*.tmp``) are removed.
"""
import csv
import hashlib
import io
import json
import os
import re
import socket
import time
import traceback
from dataclasses import dataclass, field
from pathlib import Path

from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.files import remove_folder, remove_path, replace_folder, write_atomic, write_json
from squeezeroll.trajectories.run_plan import simulate_plan_all_starts

SCHEMA_ID = "squeezeroll.batch/1"
#: The lock file of a batch folder (JSON: pid, host, options of the running batch).
LOCK_NAME = "batch.lock"
#: The file in a part's report folder that names the part file, options and folder it was written for.
KEY_NAME = ".batch_key"
#: Files of a batch folder besides the parts' report folders.
BATCH_NAMES = ("batch.json", "index.html", "index.csv", LOCK_NAME)
CSV_COLUMNS = ("file", "status", "error", "units", "hull_vertices", "states", "plan", "plan_length", "mu_required",
               "mu_min", "mu_min_plan", "mu_at_1pct_margin", "certified", "verdict", "simulation_ok",
               "jaw_error_margin",
               "figures_skipped", "report", "time_s", "cpu_s")


@dataclass
class BatchResult:
    out_dir: Path
    rows: list
    computed: int = 0
    reused: int = 0
    time_s: float = 0.0
    files: dict = field(default_factory=dict)
    notes: list = field(default_factory=list)

    @property
    def errors(self):
        return [r for r in self.rows if r["status"] == "error"]

    @property
    def negative(self):
        """Rows reported whose certificate is negative or whose simulation failed."""
        return [r for r in self.rows if r["status"] == "ok" and (not r["certified"] or r.get("simulation_ok") is False)]


def part_files(folder):
    """Part files directly in ``folder`` (sorted by name), by extension."""
    from squeezeroll.models.formats.part_files import FORMATS, format_extension
    return sorted((p for p in Path(folder).iterdir()
                   if p.is_file() and not p.name.startswith(".") and format_extension(p) in FORMATS),
                  key=lambda p: p.name)


def report_names(files):
    """Folder name of each part's report: the file's stem, with the extension added when two
    files share a stem."""
    stems = {}
    for p in files:
        stems.setdefault(p.stem, []).append(p)
    return {p.name: (p.stem if len(stems[p.stem]) == 1 else f"{p.stem}-{p.suffix.lstrip('.').lower()}")
            for p in files}


def _row_of(name, sub, data):
    p, f, plan = data["part"], data["friction"], data["plan"]
    return {"file": name, "status": "ok", "error": "", "units": p["units"], "hull_vertices": len(p["hull"]),
            "states": len(data["mechanics"]["states"]), "plan": plan["paper_notation"], "plan_length": plan["length"],
            "mu_required": f["mu_required"], "mu_min": f["mu_min"],
            "mu_min_plan": f["least_friction_plan"]["paper_notation"], "mu_at_1pct_margin": f["mu_at_1pct_margin"],
            "certified": data["verdict"]["certified"], "verdict": data["verdict"]["status"],
            "mu_judged": data["verdict"]["mu_judged"], "simulation_ok": data["verdict"]["simulation_ok"],
            "jaw_error_margin": data["certificate"]["jaw_error_margin"],
            "figures_skipped": ",".join(data["figures_skipped"]), "report": f"{sub}/index.html"}


def _error_row(name, message):
    return {"file": name, "status": "error", "error": message, "units": "", "hull_vertices": None, "states": None,
            "plan": "", "plan_length": None, "mu_required": None, "mu_min": None, "mu_min_plan": "",
            "mu_at_1pct_margin": None,
            "certified": False, "verdict": "not certified", "mu_judged": True, "jaw_error_margin": None,
            "figures_skipped": "", "report": ""}


def _load_state(path):
    data = _read_json_quietly(path)
    return data["parts"] if data.get("schema") == SCHEMA_ID and isinstance(data.get("parts"), dict) else {}


def work_items(src, units):
    """[(row name, path, Selector, report folder)]: every part file of a folder, or every part of
    a layout or drawing that holds several (models/formats/part_files.py list_parts)."""
    from squeezeroll.models.formats.part_files import list_parts
    from squeezeroll.models.formats.selection import WHOLE_FILE

    if src.is_dir():
        files = part_files(src)
        names = report_names(files)
        return [(p.name, p, WHOLE_FILE, names[p.name]) for p in files]
    items = []
    for e in list_parts(src, units=units):
        words = e.selector.words()
        slug = re.sub(r"[^A-Za-z0-9._-]+", "_", words.replace("--", "").strip()) or "part"
        items.append((f"{src.name} {words}".strip(), src, e.selector, f"{src.stem}-{slug}"))
    return items


def run_key(digest, cfg, sub):
    """The key of one part's report: sha256 of the part file's sha256, the options and the folder name."""
    text = json.dumps({"sha256": digest, "config": cfg, "report": sub}, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()


def folder_key(folder):
    """The key a part's report folder was written with (None: none there)."""
    try:
        return (Path(folder) / KEY_NAME).read_text().strip()
    except (OSError, UnicodeDecodeError):
        return None


def report_task(task):
    """One part's report and its row: ``task`` = (row name, part path, Selector, report folder,
    PipelineConfig, figures, simulator, run key).  The report is written into ``.<folder>.tmp``
    beside the folder, stamped with the key and renamed into place whole (models/files.py
    replace_folder); a part that fails leaves no folder.  A top-level function of plain data, for
    process pools and Dask workers; a part that fails is an error row, never an exception."""
    from squeezeroll.reports import report

    name, path, select, out, config, figures, simulate, key = task
    out = Path(out)
    tmp = out.parent / f".{out.name}.tmp"
    t0, cpu0 = time.perf_counter(), time.process_time()
    try:
        remove_path(tmp)
        rep = report.make_report(path, tmp, config, progress=False, simulate=simulate, select=select,
                                 figures=figures)
        write_atomic(tmp / KEY_NAME, key + "\n")
        replace_folder(tmp, out)
        row = _row_of(name, out.name, rep.data)
    except SqueezeRollError as exc:
        row = _error_row(name, str(exc))
    except Exception as exc:  # one part's failure must not stop the batch; keep its story
        row = _error_row(name, f"{path}: internal error ({exc.__class__.__name__}: {exc}); "
                               "please report it with the part file.")
        row["traceback"] = traceback.format_exc(limit=8)
    if row["status"] == "error":  # no report of this part now: nor one an earlier run left
        try:
            remove_path(tmp)
            if folder_key(out) is not None:
                remove_folder(out)
        except (OSError, SqueezeRollError) as exc:
            row["error"] += f" (its earlier report folder stays: {exc})"
    row["time_s"], row["cpu_s"] = time.perf_counter() - t0, time.process_time() - cpu0  # wall, this process's CPU
    return row


def run_batch(folder, out_dir, config, *, progress=True, simulate=simulate_plan_all_starts, figures=None,
              workers=1, scheduler=None):
    """Report every part in ``folder`` (a folder of part files, or one layout or drawing with
    several parts) into ``out_dir``, each through make_report (the pipeline, then its page);
    config: trajectories.pipeline.PipelineConfig; simulate: the simulator (run_pipeline);
    figures: the names of reports.report.FIGURES to draw (default all).  Each part is a task
    (report_task) run here (workers 1), on ``workers`` local processes or on the Dask cluster at
    ``scheduler`` (models/workers.py run_tasks); its row is recorded in batch.json as it finishes.
    Returns BatchResult, rows in the order of the parts."""
    from squeezeroll.reports.report import FIGURES, check_figures, check_output_dir

    t0 = time.perf_counter()
    figures = FIGURES if figures is None else tuple(figures)
    check_figures(figures)
    src = Path(folder)
    if not src.exists():
        raise SqueezeRollError(f"{folder}: no such folder or file; a batch takes a folder of part files, or a "
                               "layout or drawing with several parts.")
    if Path(out_dir).exists() and Path(out_dir).resolve() == (src if src.is_dir() else src.parent).resolve():
        raise SqueezeRollError(f"{out_dir}: is the folder of the part files; write the reports into another folder.")
    items = work_items(src, config.units)
    previous = _load_state(Path(out_dir) / "batch.json")
    out = check_output_dir(out_dir, own=BATCH_NAMES + tuple(sub for *_, sub in items) +
                           tuple(v.get("report", "") for v in previous.values()))
    if not items:
        from squeezeroll.models.formats.part_files import FORMATS
        raise SqueezeRollError(f"{folder}: no part files ({', '.join(sorted(FORMATS))}) in the folder.")
    out.mkdir(parents=True, exist_ok=True)
    cfg = {**config.to_dict(), "figures": list(figures)}
    notes = acquire_lock(out, cfg)
    try:
        notes += remove_stale_temporaries(out)
        result = _run_locked(src, out, items, config, cfg, figures, progress, simulate, workers, scheduler)
    finally:
        release_lock(out)
    result.notes[:0] = notes
    result.time_s = time.perf_counter() - t0
    return result


def _run_locked(src, out, items, config, cfg, figures, progress, simulate, workers, scheduler):
    """run_batch's work once it holds the folder's lock: the BatchResult."""
    from tqdm import tqdm

    from squeezeroll.models.files import sha256_file
    from squeezeroll.models.workers import run_tasks
    from squeezeroll.reports.report_html import render_index

    state_path = out / "batch.json"
    state = _load_state(state_path)
    write_json(state_path, {"schema": SCHEMA_ID, "folder": str(src), "parts": state})  # marks the folder as ours
    result = BatchResult(out_dir=out, rows=[])
    rows, todo = {}, []
    # Workers elsewhere get paths they can open wherever they run (on a shared file system).
    where = Path if scheduler is None else (lambda p: Path(p).resolve())
    for name, path, select, sub in items:
        try:
            digest = sha256_file(path)
        except OSError as exc:
            digest = None
            rows[name] = _error_row(name, f"{path}: cannot read the file ({exc.__class__.__name__}).")
        old = state.get(name)
        key = run_key(digest, cfg, sub) if digest else None
        if digest and old and old.get("sha256") == digest and old.get("config") == cfg and old.get("report") == sub \
                and "verdict" in old["row"] \
                and (old["row"]["status"] == "error" or folder_key(out / sub) == key):
            rows[name] = old["row"]
            result.reused += 1
            continue
        if digest and (out / sub).resolve() == src.resolve():
            rows[name] = _error_row(name, f"{path}: its report folder {out / sub} is the folder of the part files; "
                                          "choose another output folder.")
            digest = None
        if digest:
            todo.append((name, digest, sub, (name, where(path), select, where(out / sub), config, figures, simulate,
                                             key)))
        else:
            result.computed += 1
            state[name] = {"sha256": None, "config": cfg, "report": sub, "row": rows[name]}
    bar = tqdm(total=len(todo), desc="reports", unit="part", disable=not progress)
    for i, row, error in run_tasks(report_task, [t for *_, t in todo], workers=workers, scheduler=scheduler,
                                   preload=["squeezeroll.reports.batch"]):
        name, digest, sub, (_, path, *_) = todo[i]
        if error is not None:  # the worker itself failed (died, or the task could not reach it)
            row = _error_row(name, f"{path}: the report's worker failed ({error.__class__.__name__}: {error}).")
        rows[name] = row
        result.computed += 1
        state[name] = {"sha256": digest, "config": cfg, "report": sub, "row": row}
        write_json(state_path, {"schema": SCHEMA_ID, "folder": str(src), "parts": state})
        bar.set_postfix_str(name)
        bar.update(1)
    bar.close()
    result.rows = [rows[name] for name, *_ in items]
    current = {name for name, *_ in items}
    state = {k: v for k, v in state.items() if k in current}  # files removed from the folder leave the index
    write_json(state_path, {"schema": SCHEMA_ID, "folder": str(src), "parts": state})
    write_atomic(out / "index.csv", rows_csv(result.rows))
    write_atomic(out / "index.html", render_index(result.rows, f"squeeze-roll reports of {src}", cfg))
    result.files = {"index": out / "index.html", "csv": out / "index.csv", "state": state_path}
    return result


def acquire_lock(out, cfg):
    """Take the lock of the batch folder ``out`` (``LOCK_NAME``, created exclusively, holding this
    process's pid, host and the options ``cfg``).  A lock of a live process (or of another host,
    which cannot be asked) is an error naming its holder; one left by a process no longer running
    is taken over.  Returns the notes (the takeover)."""
    path = out / LOCK_NAME
    notes = []
    for _ in range(2):
        try:
            fd = os.open(path, os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o644)
        except FileExistsError:
            holder = _read_json_quietly(path)
            pid, host = holder.get("pid"), holder.get("host")
            if isinstance(pid, int) and pid != os.getpid() and (host != socket.gethostname() or _alive(pid)):
                raise SqueezeRollError(f"{out}: in use by another batch run (pid {pid} on {host}, options "
                                       f"{json.dumps(holder.get('options'), sort_keys=True)}; lock {path}); wait for "
                                       f"it to finish, or remove the lock if that run is gone.") from None
            notes.append(f"{path}: took over the lock of batch run pid {pid} on {host}, which is no longer running")
            path.unlink(missing_ok=True)
            continue
        with os.fdopen(fd, "w") as fh:
            json.dump({"pid": os.getpid(), "host": socket.gethostname(), "options": cfg,
                       "started": time.strftime("%Y-%m-%dT%H:%M:%S%z")}, fh, indent=2)
        return notes
    raise SqueezeRollError(f"{path}: another batch run took the lock first; wait for it to finish.")


def release_lock(out):
    """Remove the batch folder's lock if this process holds it."""
    path = Path(out) / LOCK_NAME
    if _read_json_quietly(path).get("pid") == os.getpid():
        path.unlink(missing_ok=True)


def remove_stale_temporaries(out):
    """Remove what a killed run left in the batch folder ``out``: its ``.*.tmp`` files and folders
    (models/files.py's temporary names, and the parts' temporary report folders).  The notes."""
    stale = sorted(p for p in out.iterdir() if p.name.startswith(".") and p.name.endswith(".tmp"))
    for p in stale:
        remove_path(p)
    return [f"{out}: removed {len(stale)} temporary file(s) a stopped run left ({', '.join(p.name for p in stale[:3])}"
            f"{', ...' if len(stale) > 3 else ''})"] if stale else []


def _alive(pid):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True  # another user's process
    return True


def _read_json_quietly(path):
    """The JSON object in ``path``, or {} when it is missing, unreadable or not an object."""
    try:
        data = json.loads(Path(path).read_text())
    except (OSError, ValueError):
        return {}
    return data if isinstance(data, dict) else {}


def rows_csv(rows):
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=CSV_COLUMNS, extrasaction="ignore", lineterminator="\n")
    w.writeheader()
    for r in rows:
        w.writerow({k: ("" if r.get(k) is None else r.get(k)) for k in CSV_COLUMNS})
    return buf.getvalue()
