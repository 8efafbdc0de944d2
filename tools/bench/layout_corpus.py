"""Layout corpus benchmark: list every GDSII/OASIS file of a folder as
``squeezeroll info FILE --list --json`` does, each in its own process (a crash is counted, not
fatal), and compare with klayout.db read directly in this process.

    python tools/bench/layout_corpus.py CORPUS_DIR [--seconds S]

KLayout's view of a file: every cell but its meta cells, every layer/datatype holding polygons, boxes or paths,
flattened (klayout.db.RecursiveShapeIterator: each shape made a polygon through its
transformation): the (cell, layer) parts, their shape counts, the centres of their bounding boxes
(um; compared in the listing's part units to BBOX_REL of the part's size).  Prints the files,
how many were listed, refused cleanly (exit 2, one line) or crashed, and how many agree with
KLayout, naming each disagreement with its reason as it is found.  With ``--seconds`` the files
not begun within S seconds are left out (and counted as such).
"""
import argparse
import json
import math
import os
import platform
import re
import subprocess
import sys
import time
from pathlib import Path

from squeezeroll.models.formats.layout_read import META_CELLS
from squeezeroll.models.formats.part_files import FORMATS, LAYOUT_EXTENSIONS, format_extension
from squeezeroll.models.units import metres_per

#: Centres agree within this x max(part size, |centre|).
BBOX_REL = 1e-9
#: One listing is stopped after this long (s).
LIST_TIMEOUT_S = 900.0
LAYOUT_KEYS = {key for key in FORMATS if key.removesuffix(".gz") in LAYOUT_EXTENSIONS}


def squeezeroll_listing(path):
    """("listed", [entry dict]) | ("refused", message) | ("crashed", why): ``info --list --json``
    in a child process."""
    try:
        run = subprocess.run([sys.executable, "-m", "squeezeroll.tools.cli", "info", str(path), "--list", "--json"],
                             capture_output=True, text=True, timeout=LIST_TIMEOUT_S)
    except subprocess.TimeoutExpired:
        return "crashed", f"no answer within {LIST_TIMEOUT_S:g} s"
    err = run.stderr.strip().splitlines()
    if run.returncode == 0:
        return "listed", json.loads(run.stdout)["parts"]
    if run.returncode == 2 and len(err) == 1:
        return "refused", err[0]
    return "crashed", f"exit status {run.returncode}: {err[-1] if err else 'no message'}"


def klayout_parts(path):
    """{(cell, "L/D"): (shape count, (cx, cy) um, bbox diagonal um)} as klayout.db reads the
    file, or the error text if it refuses it."""
    import klayout.db as kdb

    layout = kdb.Layout()
    try:
        layout.read(str(path))
    except RuntimeError as exc:
        return str(exc).splitlines()[0]
    out = {}
    for cell in layout.each_cell():
        if cell.name in META_CELLS:   # KLayout keeps an OASIS file's $$$CONTEXT_INFO$$$ as a cell: not a part
            continue
        for li in layout.layer_indexes():
            it = kdb.RecursiveShapeIterator(layout, cell, li)
            count, box = 0, kdb.Box()
            while not it.at_end():
                shape = it.shape()
                if shape.is_polygon() or shape.is_simple_polygon() or shape.is_box() or shape.is_path():
                    count += 1
                    box += shape.polygon.transformed(it.trans()).bbox()
                it.next()
            if count:
                info = layout.get_info(li)
                centre = (0.5 * (box.left + box.right) * layout.dbu, 0.5 * (box.bottom + box.top) * layout.dbu)
                out[(cell.name, f"{info.layer}/{info.datatype}")] = (
                    count, centre, math.hypot(box.width(), box.height()) * layout.dbu)
    return out


def compare(entries, reference):
    """The reasons the listing and KLayout's parts differ ([] when they agree)."""
    ours = {}
    for e in entries:
        sel = e["selector"]
        cell, layer = re.search(r"--cell (.*?) --layer (\S+)", sel).groups()
        count = int(re.search(r", (\d+) polygons?$", e["where"]).group(1))
        scale = metres_per(e["units"]) / 1e-6   # um per part unit
        ours[(cell, layer)] = (count, (e["centre"][0] * scale, e["centre"][1] * scale))
    reasons = []
    only_ours, only_kl = sorted(set(ours) - set(reference)), sorted(set(reference) - set(ours))
    if only_ours:
        reasons.append(f"listed, not KLayout's: {', '.join(f'{c} {l}' for c, l in only_ours[:3])}")
    if only_kl:
        reasons.append(f"KLayout's, not listed: {', '.join(f'{c} {l}' for c, l in only_kl[:3])}")
    for key in sorted(set(ours) & set(reference)):
        (n, c), (n_kl, c_kl, size_um) = ours[key], reference[key]
        if n != n_kl:
            reasons.append(f"{key[0]} {key[1]}: {n} shapes, KLayout {n_kl}")
        tol = BBOX_REL * max(size_um, abs(c_kl[0]), abs(c_kl[1]))
        if abs(c[0] - c_kl[0]) > tol or abs(c[1] - c_kl[1]) > tol:
            reasons.append(f"{key[0]} {key[1]}: centre ({c[0]:.9g}, {c[1]:.9g}) um, KLayout ({c_kl[0]:.9g}, "
                           f"{c_kl[1]:.9g}) um")
    return reasons


def main():
    import klayout

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("corpus", help="folder searched recursively for .gds, .oas, .gds.gz, ... files")
    ap.add_argument("--seconds", type=float, default=None, help="begin no file after this long (s)")
    args = ap.parse_args()
    files = sorted(p for p in Path(args.corpus).rglob("*") if p.is_file() and format_extension(p) in LAYOUT_KEYS)
    print(f"machine: {platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}, "
          f"klayout {klayout.__version__}")
    tally = {"listed": 0, "refused": 0, "crashed": 0}
    agree, both_refuse, disagree, done, shown = 0, 0, [], 0, 0
    t0 = time.perf_counter()
    for path in files:
        if args.seconds is not None and time.perf_counter() - t0 > args.seconds:
            break
        done += 1
        name = str(path.relative_to(args.corpus))
        fate, what = squeezeroll_listing(path)
        tally[fate] += 1
        reference = klayout_parts(path)
        if fate == "crashed":
            disagree.append((name, f"crashed: {what}"))
        elif isinstance(reference, str):
            if fate == "refused":
                both_refuse += 1
            else:
                disagree.append((name, f"listed, KLayout refuses it: {reference}"))
        elif fate == "refused":
            disagree.append((name, f"refused, KLayout reads it: {what}"))
        else:
            reasons = compare(what, reference)
            if reasons:
                disagree.append((name, "; ".join(reasons)))
            else:
                agree += 1
        if len(disagree) > shown:
            print(f"  disagreeing: {disagree[-1][0]}: {disagree[-1][1]}", flush=True)
            shown = len(disagree)
    elapsed = time.perf_counter() - t0
    left = f" ({len(files) - done} not begun within {args.seconds:g} s)" if done < len(files) else ""
    print(f"{done} of {len(files)} files{left}: {tally['listed']} listed, {tally['refused']} refused cleanly, "
          f"{tally['crashed']} crashed; agreeing with KLayout: {agree} listed the same + {both_refuse} refused by "
          f"both; disagreeing: {len(disagree)} ({elapsed:.0f} s)")


if __name__ == "__main__":
    main()
