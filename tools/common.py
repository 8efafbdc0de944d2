"""Helpers shared by the command modules: exit codes, argument types."""
import argparse
import math
import re


from squeezeroll.models.errors import SqueezeRollError

EXIT_OK, EXIT_NEGATIVE, EXIT_BAD_INPUT = 0, 1, 2

#: The largest magnitude a length, speed or other unbounded number option takes (part units):
#: beyond it products of two overflow.
MAX_NUMBER = 1e100
#: The largest count (members, starts, parts) an option takes unless it states its own.
MAX_COUNT = 10 ** 6


class Parser(argparse.ArgumentParser):
    """argparse with our one-line errors and exit status 2."""

    def error(self, message):
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: error: {message}\n")


def number_in(name, low, high, unit="", *, low_open=True):
    """argparse type: a finite number in (low, high] (``low_open=False``: [low, high]) in ``unit``,
    else a message naming the option, the range and the value given."""
    unit = f" {unit}" if unit else ""
    want = f"a number in {'(' if low_open else '['}{low:g}, {high:g}]{unit}"

    def parse(text):
        try:
            x = float(text)
        except ValueError:
            x = math.nan
        if not (math.isfinite(x) and (low < x if low_open else low <= x) and x <= high):
            raise argparse.ArgumentTypeError(f"{name} must be {want}; given {text!r}")
        return x
    return parse


def positive_float(name, unit=""):
    """argparse type: a finite number > 0 (at most MAX_NUMBER), with a message naming the option."""
    return number_in(name, 0.0, MAX_NUMBER, unit)


def length_at_least_zero(name):
    """argparse type: a finite length >= 0 (part units, at most MAX_NUMBER), with a message naming the option."""
    return number_in(name, 0.0, MAX_NUMBER, "part units", low_open=False)


def int_at_least(name, low, high=None):
    """argparse type: an integer from low to high (default MAX_COUNT), with a message naming the option."""
    high = MAX_COUNT if high is None else high
    want = f"an integer from {low} to {high}"

    def parse(text):
        try:
            n = int(text) if len(text) <= 20 else None
        except ValueError:
            n = None
        if n is None or not low <= n <= high:
            raise argparse.ArgumentTypeError(f"{name} must be {want}; given {text!r}")
        return n
    return parse


def scheduler_address(text):
    """argparse type of --scheduler: a Dask scheduler address (tcp://host:8786)."""
    if not re.fullmatch(r"(tcp|tls|inproc|ucx|ws|wss)://\S+", text):
        raise argparse.ArgumentTypeError(f"--scheduler must be a Dask scheduler address such as "
                                         f"tcp://host:8786; given {text!r}")
    return text


def positive_int(name, high=None):
    """argparse type: an integer from 1 to high (default MAX_COUNT)."""
    return int_at_least(name, 1, high)


PART_FILE_HELP = ("part file (.json, .csv, .dxf, .svg, .stl, .gds, .oas, and .gds.gz, .oas.gz), or the name of a "
                  "bundled part ('info --bundled' lists them)")


def part_file(text):
    """argparse type of a part file: the path as given, or for a name with no suffix that is no
    file, the bundled part of that name (a file in models/parts/)."""
    from pathlib import Path

    from squeezeroll.models.formats.part_files import bundled_part_names, bundled_part_path
    if not Path(text).suffix and not Path(text).exists() and text in bundled_part_names():
        return bundled_part_path(text)
    return text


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
        q.add_argument(flag, type=part_file, help=help)
    else:
        q.add_argument(flag, type=part_file, nargs="?" if optional else None, help=help)
    q.add_argument("--units", help="length unit for part files that carry none (csv, stl, unitless dxf/svg)")
    q.add_argument("--cell", help="layout cell of the part (GDSII, OASIS; default: the single top cell)")
    q.add_argument("--layer", help="layer of the part: L/D in a layout, a layer name in a DXF drawing "
                                   "(default: the only one)")
    q.add_argument("--outline", type=int_at_least("--outline", 0), metavar="N",
                   help="outline N of a drawing with several (.dxf, .svg; numbered as 'info FILE --list' prints)")
    q.add_argument("--merge", action="store_true",
                   help="the part is the hull of every polygon or outline the other selectors leave")


def part_arguments(q, *, optional=False):
    """The arguments of the commands that analyse a part (info, plan, friction)."""
    part_file_arguments(q, optional=optional)
    q.add_argument("--stroke", type=positive_float("--stroke", "part units"), help="largest |roll| (part units; default X_rev)")
    q.add_argument("--json", action="store_true", help="machine-readable output")


def tolerance_class_arguments(q, verb, *, jaw_error=True, vertex_default=None):
    """--vertex-tolerance (default ``vertex_default``), --etch-bias, --jaw-tilt and (with ``jaw_error``)
    --jaw-error: a process's ToleranceClass (models/pose_bands.py); ``verb`` says what the command
    does with it ("prove the plan for")."""
    from squeezeroll.models.pose_bands import CLASS_JAW_TILT_MAX_RAD

    q.add_argument("--vertex-tolerance", type=positive_float("--vertex-tolerance", "part units"), metavar="D",
                   default=vertex_default,
                   help=f"{verb} every part whose hull vertices are off by up to D (part units"
                        + (f"; default {vertex_default:g})" if vertex_default else ")"))
    q.add_argument("--etch-bias", type=positive_float("--etch-bias", "part units"), metavar="B",
                   help="... and every edge moved along its normal by one b in [-B, B] (part units; over- or "
                        "under-etch)")
    q.add_argument("--jaw-tilt", type=number_in("--jaw-tilt", 0.0, CLASS_JAW_TILT_MAX_RAD, "rad (the model of a small tilt)"),
                   metavar="G", help=f"... between jaws out of parallel by up to G (rad, at most {CLASS_JAW_TILT_MAX_RAD}; the "
                                     f"upper face turned)")
    if jaw_error:
        q.add_argument("--jaw-error", type=length_at_least_zero("--jaw-error"), default=0.0, metavar="E",
                       help="together with rolls off by up to E (part units, less than X_rev / 2; default 0)")


def tolerance_class(args):
    """The ToleranceClass of tolerance_class_arguments, or None when no error bound is given."""
    from squeezeroll.models.pose_bands import ToleranceClass

    if args.vertex_tolerance is None and args.etch_bias is None and args.jaw_tilt is None:
        return None
    return ToleranceClass(vertex_error=args.vertex_tolerance or 0.0, etch_bias=args.etch_bias or 0.0,
                          jaw_tilt_rad=args.jaw_tilt or 0.0, jaw_error=getattr(args, "jaw_error", 0.0))


def check_against_part(args, mech, units):
    """Refuse --stroke and --jaw-error beyond what is meaningful for the part (models/config.py),
    once it is read and before any work."""
    from squeezeroll.models.config import check_against_part as check
    check(mech, units, stroke=getattr(args, "stroke", None), jaw_error=getattr(args, "jaw_error", None) or 0.0,
          names=("--stroke", "--jaw-error"))


#: The largest load (adhesion, preload) an option takes, uN: 1 N, far beyond any micro-part's.
MAX_LOAD_UN = 1e6
#: The most worker processes an option starts.
MAX_WORKERS = 256


def start_argument(q, *, default="any"):
    """--start, the start convention (None default: the plan's own)."""
    from squeezeroll.planner.problem import STARTS
    q.add_argument("--start", choices=STARTS, default=default,
                   help="any: orientation unknown, the grasp squeeze comes first; edges: the part starts in any edge "
                        "orientation" + (f" (default {default})" if default else " (default: the plan's)"))


def seed_argument(q, default, what, *, default_words=None):
    """--seed, an integer >= 0 seeding ``what``."""
    q.add_argument("--seed", type=int_at_least("--seed", 0, 2 ** 32 - 1), default=default,
                   help=f"seed of {what} (default {default if default_words is None else default_words})")


def workers_argument(q, what):
    """--workers, local processes for ``what`` (default: every core this process may use)."""
    q.add_argument("--workers", type=positive_int("--workers", MAX_WORKERS),
                   help=f"local processes {what} (default: every core)")


def simulate_argument(q, *, default):
    """--simulate / --no-simulate: whether the report simulates the plan from every start (Drake)."""
    q.add_argument("--simulate", action=argparse.BooleanOptionalAction, default=default,
                   help="simulate the plan from every start (Drake) and link the meshcat replay "
                        f"(default {'--simulate' if default else '--no-simulate'})")


def members_argument(q, default=200):
    """--members, members of a tolerance class sampled beside the proof."""
    q.add_argument("--members", type=positive_int("--members", 2000), default=default, metavar="N",
                   help=f"members of the tolerance class also sampled (evidence beside the proof; default {default})")


#: The most fabricated parts an option simulates.
MAX_FABRICATED = 10_000


def fabricated_argument(q, what):
    """--fabricated N, parts drawn from the tolerance class and simulated (Drake); ``what`` says what
    the command shows of them."""
    q.add_argument("--fabricated", type=positive_int("--fabricated", MAX_FABRICATED), metavar="N",
                   help="simulate N parts drawn from the tolerance class (seeded; every other one on its boundary) "
                        f"with the plan's motion, each from every start, {what} (default none)")


def preload_argument(q):
    """--preload, the grip force: the compliant jaw's preload (and a squeeze's push), uN."""
    q.add_argument("--preload", type=number_in("--preload", 0.0, MAX_LOAD_UN, "uN"), default=1.0,
                   metavar="F_uN", help="grip force: the compliant jaw's preload and the squeeze's push, uN (default 1)")


def load_arguments(q):
    """--gravity, --adhesion, --preload: the loads on the part besides the two contact forces."""
    q.add_argument("--gravity", type=number_in("--gravity", -360.0, 360.0, "deg", low_open=False), nargs="?",
                   const=-90.0, metavar="ANGLE_DEG",
                   help="gravity in the jaw plane, pointing ANGLE_DEG from +x (bare --gravity: -90, along -y; "
                        "default none)")
    q.add_argument("--adhesion", type=number_in("--adhesion", 0.0, MAX_LOAD_UN, "uN", low_open=False), default=0.0,
                   metavar="A_uN", help="pull-in force each jaw can exert, uN (GelPak-like; default 0)")
    preload_argument(q)


def friction_options(args, units):
    """FrictionOptions of load_arguments for a part in ``units``."""
    from squeezeroll.verify.contact_wrench import FrictionOptions
    return FrictionOptions.from_loads(units, gravity_deg=args.gravity, adhesion_uN=args.adhesion,
                                      preload_uN=args.preload)


#: The largest friction coefficient an option takes (a plan needing more is implausible by far).
MAX_MU = 100.0


def mu_argument(q, *, default=None, default_words="friction not judged"):
    """--mu, the jaws' friction coefficient."""
    q.add_argument("--mu", type=number_in("--mu", 0.0, MAX_MU), default=default,
                   help=f"friction coefficient the jaws have (at most {MAX_MU:g}; default {default_words})")
