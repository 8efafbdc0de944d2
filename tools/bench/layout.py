"""Layout benchmark: reading a 1000-cell GDSII layout, as a MEMS designer keeps
many parts to a file: listing every cell x layer, reading one cell, and the hull of all of them;
and what reading in a child process costs (models/formats/layout_read.py: the same KLayout read
and flattening of every cell, in this process and through the child).

    python tools/bench/layout.py [--cells 1000]

The layout is made here with gdstk: CELLS cells, each one trapezoid (um) on layer 1/0, all
referenced from a TOP cell on a grid; 1 um user unit, 1 nm grid.
"""
import argparse
import os
import platform
import tempfile
import time
from pathlib import Path

from squeezeroll.models.formats.layout_read import read_here, read_layout
from squeezeroll.models.formats.part_files import list_parts, load_part
from squeezeroll.models.formats.selection import Selector


def make_layout(path, cells):
    import gdstk

    lib = gdstk.Library(unit=1e-6, precision=1e-9)
    top = lib.new_cell("TOP")
    for i in range(cells):
        cell = lib.new_cell(f"C{i}")
        cell.add(gdstk.Polygon([(0, 0), (5, 0), (4, 2), (0.5, 2.5)], layer=1))
        top.add(gdstk.Reference(cell, origin=(10 * (i % 40), 10 * (i // 40))))
    lib.write_gds(str(path))


def timed(fn):
    t0 = time.perf_counter()
    out = fn()
    return out, time.perf_counter() - t0


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cells", type=int, default=1000)
    args = ap.parse_args()
    print(f"machine: {platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}")
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "layout.gds"
        make_layout(path, args.cells)
        entries, t_list = timed(lambda: list_parts(path))
        one, t_one = timed(lambda: load_part(path, select=Selector(cell=f"C{args.cells // 2}")))
        merged, t_all = timed(lambda: load_part(path, select=Selector(cell="TOP", merge=True)))
        _, t_child = timed(lambda: read_layout(str(path)))
        _, t_here = timed(lambda: read_here(str(path), "", "all"))
        size_kib = path.stat().st_size / 1024
    print(f"{args.cells}-cell layout ({size_kib:.0f} KiB): info --list {t_list:.3f} s ({len(entries)} parts); "
          f"one cell {t_one:.4f} s ({one.n} hull vertices); the hull of TOP's {args.cells} polygons "
          f"{t_all:.3f} s ({merged.n} hull vertices)")
    print(f"KLayout's read and flattening of every cell: {t_here:.3f} s in this process, {t_child:.3f} s through the "
          f"child process (isolation costs {t_child - t_here:.3f} s a read)")


if __name__ == "__main__":
    main()
