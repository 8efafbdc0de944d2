"""Helpers shared by the command modules: exit codes, argument types, number formatting."""
import argparse

import numpy as np

EXIT_OK, EXIT_NEGATIVE, EXIT_BAD_INPUT = 0, 1, 2


class Parser(argparse.ArgumentParser):
    """argparse with our one-line errors and exit status 2."""

    def error(self, message):
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: error: {message}\n")


def fmt(x, digits=6):
    """A number for people: ``-`` for None, else ``digits`` significant figures."""
    return "-" if x is None else f"{x:.{digits}g}"


def positive_float(name):
    """argparse type: a finite number > 0, with a message naming the option."""
    def parse(text):
        try:
            x = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be a positive number; given {text!r}") from None
        if not np.isfinite(x) or x <= 0:
            raise argparse.ArgumentTypeError(f"{name} must be a positive number; given {text!r}")
        return x
    return parse


def positive_int(name):
    """argparse type: an integer >= 1, with a message naming the option."""
    def parse(text):
        try:
            n = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be a positive integer; given {text!r}") from None
        if n < 1:
            raise argparse.ArgumentTypeError(f"{name} must be a positive integer; given {text!r}")
        return n
    return parse


def part_arguments(q):
    """The arguments every command that reads a part takes."""
    q.add_argument("part", help="part file (.json, .csv, .dxf, .svg, .stl)")
    q.add_argument("--units", help="length unit for files that carry none (csv, stl, unitless dxf/svg)")
    q.add_argument("--stroke", type=positive_float("--stroke"), help="largest |roll| (part units; default X_rev)")
    q.add_argument("--json", action="store_true", help="machine-readable output")
