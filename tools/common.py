"""Helpers shared by the command modules: exit codes, argument types."""
import argparse
import re

import numpy as np

from squeezeroll.models.errors import SqueezeRollError

EXIT_OK, EXIT_NEGATIVE, EXIT_BAD_INPUT = 0, 1, 2


class Parser(argparse.ArgumentParser):
    """argparse with our one-line errors and exit status 2."""

    def error(self, message):
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: error: {message}\n")


def _finite_float(name, ok, want):
    """argparse type: a finite number with ok(x), else a message naming the option and ``want``."""
    def parse(text):
        try:
            x = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be {want}; given {text!r}") from None
        if not np.isfinite(x) or not ok(x):
            raise argparse.ArgumentTypeError(f"{name} must be {want}; given {text!r}")
        return x
    return parse


def positive_float(name):
    """argparse type: a finite number > 0, with a message naming the option."""
    return _finite_float(name, lambda x: x > 0, "a positive number")


def length_at_least_zero(name):
    """argparse type: a finite length >= 0, with a message naming the option."""
    return _finite_float(name, lambda x: x >= 0, "a length >= 0")


def int_at_least(name, low):
    """argparse type: an integer >= low, with a message naming the option."""
    want = "a positive integer" if low == 1 else f"an integer >= {low}"

    def parse(text):
        try:
            n = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be {want}; given {text!r}") from None
        if n < low:
            raise argparse.ArgumentTypeError(f"{name} must be {want}; given {text!r}")
        return n
    return parse


def scheduler_address(text):
    """argparse type of --scheduler: a Dask scheduler address (tcp://host:8786)."""
    if not re.fullmatch(r"(tcp|tls|inproc|ucx|ws|wss)://\S+", text):
        raise argparse.ArgumentTypeError(f"--scheduler must be a Dask scheduler address such as "
                                         f"tcp://host:8786; given {text!r}")
    return text


def positive_int(name):
    """argparse type: an integer >= 1."""
    return int_at_least(name, 1)


PART_FILE_HELP = "part file (.json, .csv, .dxf, .svg, .stl, .gds, .oas, and .gds.gz, .oas.gz)"


def selector(args):
    """The models.selection.Selector of --cell / --layer / --outline / --merge."""
    from squeezeroll.models.formats.selection import Selector
    return Selector(cell=args.cell, layer=args.layer, outline=args.outline, merge=args.merge)


def read_part(args):
    """The part the command line names (``args.part`` read with --units and the selectors), or None
    when no part file is given (then no selector may be)."""
    from squeezeroll.models.formats.part_files import load_part
    select = selector(args)
    if args.part is None:
        if select.given:
            raise SqueezeRollError(f"{select.words()} select a part of a part file; given no part file.")
        return None
    return load_part(args.part, units=args.units, select=select)


def part_file_arguments(q, *, flag="part", optional=False, help=PART_FILE_HELP):
    """The part file (the positional ``part``, or an option such as ``--part``), --units and the
    selectors: every command that reads a part takes these (read them with read_part)."""
    if flag.startswith("-"):
        q.add_argument(flag, help=help)
    else:
        q.add_argument(flag, nargs="?" if optional else None, help=help)
    q.add_argument("--units", help="length unit for part files that carry none (csv, stl, unitless dxf/svg)")
    q.add_argument("--cell", help="layout cell of the part (GDSII, OASIS; default: the single top cell)")
    q.add_argument("--layer", help="layer of the part: L/D in a layout, a layer name in a DXF drawing "
                                   "(default: the only one)")
    q.add_argument("--outline", type=int_at_least("--outline", 0), metavar="N",
                   help="outline N of a drawing with several (.dxf, .svg; numbered as 'info FILE --list' prints)")
    q.add_argument("--merge", action="store_true",
                   help="the part is the hull of every polygon or outline the other selectors leave")


def part_arguments(q):
    """The arguments of the commands that analyse a part (info, plan, friction)."""
    part_file_arguments(q)
    q.add_argument("--stroke", type=positive_float("--stroke"), help="largest |roll| (part units; default X_rev)")
    q.add_argument("--json", action="store_true", help="machine-readable output")


def tolerance_class_arguments(q, verb):
    """--vertex-tolerance, --etch-bias, --jaw-tilt, --jaw-error: a process's ToleranceClass
    (models/pose_bands.py); ``verb`` says what the command does with it ("prove the plan")."""
    q.add_argument("--vertex-tolerance", type=positive_float("--vertex-tolerance"), metavar="D",
                   help=f"{verb} for every part whose hull vertices are off by up to D (part units)")
    q.add_argument("--etch-bias", type=positive_float("--etch-bias"), metavar="B",
                   help="... and every edge moved along its normal by one b in [-B, B] (part units; over- or "
                        "under-etch)")
    from squeezeroll.models.pose_bands import TILT_MAX_RAD

    q.add_argument("--jaw-tilt", type=_finite_float("--jaw-tilt", lambda x: 0 < x <= TILT_MAX_RAD,
                                                    f"an angle in (0, {TILT_MAX_RAD}] rad (the model of a small tilt)"),
                   metavar="G", help=f"... between jaws out of parallel by up to G (rad, at most {TILT_MAX_RAD}; the "
                                     f"upper face turned)")
    q.add_argument("--jaw-error", type=length_at_least_zero("--jaw-error"), default=0.0, metavar="E",
                   help="together with rolls off by up to E (part units; default 0)")


def tolerance_class(args):
    """The ToleranceClass of tolerance_class_arguments, or None when no error bound is given."""
    from squeezeroll.models.pose_bands import ToleranceClass

    if args.vertex_tolerance is None and args.etch_bias is None and args.jaw_tilt is None:
        return None
    return ToleranceClass(vertex_error=args.vertex_tolerance or 0.0, etch_bias=args.etch_bias or 0.0,
                          jaw_tilt_rad=args.jaw_tilt or 0.0, jaw_error=args.jaw_error)
