"""Reading a GDSII or OASIS layout with KLayout (``klayout.db``), in a child process.

KLayout is the reference reader of both formats: ``Layout.read`` takes GDSII and OASIS, plain
or gzip-compressed, OASIS with CBLOCKs, and turns KLayout's own ``$$$CONTEXT_INFO$$$`` meta cell
(PCell and library context) back into the cells it describes instead of a cell.  Each cell is
flattened per layer as ``klayout.db.Region(cell.begin_shapes_rec(layer))`` flattens it:
references and arrays (skewed ones too) applied and the result put on the database grid, boxes
and paths (every end type, round ones as KLayout approximates them, OASIS circles too) made
polygons, texts left out.  Coordinates stay integers: database units (``dbu_um`` micrometres).

The read runs in a child process (``python -m squeezeroll.models.formats.layout_read``) with a
timeout: a file that makes the C++ reader crash or hang ends as a one-line error naming it and
never takes the caller down (reports/benchmarks.md measures the cost, about 0.1 s a read).  The
child imports only the standard library and klayout.db, and prints one JSON line after any
warnings KLayout prints.
"""
import json
import signal
import subprocess
import sys
from dataclasses import dataclass, field

#: The child's read of one file is stopped after this long (seconds).
READ_TIMEOUT_S = 600.0
#: A cell that flattens to more shapes than this is refused (a bit flip in an array's size
#: asks for billions of copies; a part is a few polygons).
MAX_FLAT_SHAPES = 10_000_000
#: KLayout's meta cells: written by KLayout, never a part.
META_CELLS = ("$$$CONTEXT_INFO$$$",)


class LayoutReadError(Exception):
    """The file was not read; the message (one line) says why: KLayout's words, the child's fate
    or a cell too large to flatten."""


@dataclass
class LayoutCell:
    """One cell: its name (as KLayout names it: a duplicate OASIS name gets ``_id$N``), whether
    it is a top cell, how many cells it references (directly or not) and, when flattened,
    ``layers``: {(layer, datatype): [polygon hull as [x0, y0, x1, y1, ...] database units]}."""
    name: str
    top: bool
    called: int
    layers: dict = None


@dataclass
class LayoutData:
    """What the child read: dbu_um the database unit (um); cells in KLayout's order (the order
    the file first names them); skipped: [(cell name, why)]; warnings: KLayout's, one line each."""
    dbu_um: float
    cells: list
    skipped: list = field(default_factory=list)
    warnings: list = field(default_factory=list)


def read_layout(path, *, cell=None, top=False, timeout_s=READ_TIMEOUT_S):
    """LayoutData of the layout at ``path`` (str), read in a child process.  Cells flattened:
    ``cell`` (a name) only, or with ``top`` the single top cell (if there is one), else every
    cell.  Raises LayoutReadError (one line) if KLayout refuses the file or the child dies."""
    argv = [sys.executable, "-m", __name__, str(path), "" if cell is None else cell, "top" if top else "all"]
    try:
        run = subprocess.run(argv, capture_output=True, timeout=timeout_s, stdin=subprocess.DEVNULL)
    except subprocess.TimeoutExpired:
        raise LayoutReadError(f"the read took over {timeout_s:g} s and was stopped") from None
    out = run.stdout.decode(errors="replace").strip().splitlines()
    if run.returncode < 0:
        number = -run.returncode
        name = signal.Signals(number).name if number in signal.valid_signals() else f"signal {number}"
        raise LayoutReadError(f"KLayout's reader died with {name}")
    if run.returncode != 0 or not out:
        err = [line for line in run.stderr.decode(errors="replace").splitlines() if line.strip()]
        raise LayoutReadError(f"the reader failed ({err[-1].strip() if err else f'exit status {run.returncode}'})")
    reply = json.loads(out[-1])
    if "error" in reply:
        raise LayoutReadError(reply["error"])
    cells = [LayoutCell(name=c["name"], top=c["top"], called=c["called"],
                        layers=None if c["layers"] is None else {(a, b): polys for a, b, polys in c["layers"]})
             for c in reply["cells"]]
    return LayoutData(dbu_um=reply["dbu_um"], cells=cells, skipped=[tuple(s) for s in reply["skipped"]],
                      warnings=_warnings(out[:-1]))


def _warnings(lines):
    """KLayout's warnings (it prints them to stdout, each after a 'Warning: In file PATH:' line),
    without their 'Warning: ' lead."""
    out = []
    for line in lines:
        line = line.strip().removeprefix("Warning: ")
        if line and not (line.startswith("In file ") and line.endswith(":")):
            out.append(line)
    return out


# ------------------------------------------------------------------------- the child's side
def _klayout_message(exc):
    """'KLayout: ' and its exception text as one line, without its ', in file: ...' and API tail."""
    text = (str(exc).strip().splitlines() or [exc.__class__.__name__])[0]
    return "KLayout: " + text.split(", in file:")[0].removesuffix(" in Layout.read").strip().rstrip(".")


def _flat_shapes(layout):
    """{cell index: number of shapes the cell flattens to, every layer}."""
    flat = {}
    layers = list(layout.layer_indexes())
    for ci in layout.each_cell_bottom_up():
        cell = layout.cell(ci)
        n = sum(cell.shapes(li).size() for li in layers)
        n += sum(inst.size() * flat.get(inst.cell_index, 0) for inst in cell.each_inst())
        flat[ci] = n
    return flat


def _flatten(layout, cell):
    """[[layer, datatype, [hull as a flat list of database units, ...]], ...] of ``cell``."""
    import klayout.db as kdb

    out = []
    for li in layout.layer_indexes():
        info = layout.get_info(li)
        polys = [[c for pt in poly.each_point_hull() for c in (pt.x, pt.y)]
                 for poly in kdb.Region(cell.begin_shapes_rec(li)).each()]
        if polys:
            out.append([info.layer, info.datatype, polys])
    return sorted(out, key=lambda item: (item[0], item[1]))


def read_here(path, cell_name, mode):
    """The child's reply (a dict): the layout at ``path`` read and flattened in this process
    (what the child runs; read_layout's arguments)."""
    import klayout.db as kdb

    layout = kdb.Layout()
    try:
        layout.read(path)
    except RuntimeError as exc:
        return {"error": _klayout_message(exc)}
    skipped, kept = [], []
    for cell in layout.each_cell():
        if cell.name in META_CELLS:
            skipped.append([cell.name, "a KLayout meta cell"])
        elif cell.is_ghost_cell():
            skipped.append([cell.name, "referenced but not defined in the file"])
        else:
            kept.append(cell)
    tops = [c for c in kept if c.is_top()]
    if cell_name:
        wanted = {cell_name}
    elif mode == "top":
        wanted = {c.name for c in tops} if len(tops) == 1 else set()
    else:
        wanted = {c.name for c in kept}
    flat = _flat_shapes(layout) if wanted else {}
    cells = []
    for cell in kept:
        layers = None
        if cell.name in wanted:
            n = flat[cell.cell_index()]
            if n > MAX_FLAT_SHAPES:
                return {"error": f"cell {cell.name} flattens to {n} shapes; at most {MAX_FLAT_SHAPES} are read, "
                                 f"and a part is a few polygons"}
            layers = _flatten(layout, cell)
        called = sum(1 for ci in cell.called_cells() if not layout.cell(ci).is_ghost_cell())
        cells.append({"name": cell.name, "top": cell.is_top(), "called": called,
                      "layers": layers})
    return {"dbu_um": layout.dbu, "cells": cells, "skipped": skipped}


def main():
    """The child: ``python -m squeezeroll.models.formats.layout_read PATH CELL MODE``."""
    path, cell_name, mode = sys.argv[1:4]
    reply = read_here(path, cell_name, mode)
    sys.stdout.write("\n" + json.dumps(reply, separators=(",", ":")) + "\n")


if __name__ == "__main__":
    main()
