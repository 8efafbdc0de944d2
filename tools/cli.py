"""The ``squeezeroll`` command line: wires the pipeline stages together, nothing more.

Each ``tools/cmd_*.py`` module registers its commands (COMMAND_MODULES, in help order).  Exit status: 0 success, 1 a
negative verdict (a plan that does not do what it claims), 2 bad input (one line on
stderr, never a traceback).
"""
import argparse
import sys

from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.tools import cmd_design, cmd_figures, cmd_plan, cmd_report, cmd_trajectories, cmd_verify
from squeezeroll.tools.common import EXIT_BAD_INPUT, Parser

#: The modules whose ``register(sub)`` adds their commands (each imports its stage lazily).
COMMAND_MODULES = (cmd_figures, cmd_plan, cmd_report, cmd_trajectories, cmd_verify, cmd_design)


class _Version(argparse.Action):
    """--version: the installed version (read only when asked for)."""

    def __init__(self, option_strings, dest, **kw):
        super().__init__(option_strings, dest, nargs=0, default=argparse.SUPPRESS, **kw)

    def __call__(self, parser, namespace, values, option_string=None):
        from squeezeroll.planner.plan_file import tool_version
        print(f"squeezeroll {tool_version()}")
        parser.exit()


def build_parser():
    p = Parser(prog="squeezeroll", description="Plan, certify and simulate squeeze-roll orienting of prism parts.",
               epilog="Example: squeezeroll plan models/parts/trapezoid.json -o plan.json")
    p.add_argument("--version", action=_Version, help="print the installed version and exit")
    sub = p.add_subparsers(dest="command", required=True, parser_class=Parser)
    for module in COMMAND_MODULES:
        module.register(sub)
    return p


def main(argv=None):
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except SqueezeRollError as exc:
        print(f"squeezeroll: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print("squeezeroll: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:  # output piped into a reader that stopped (head, less)
        sys.stderr.close()
        return 0


if __name__ == "__main__":
    sys.exit(main())
