"""The README's command table and the command line agree: every option of every subcommand
appears in the row of that subcommand, and no row names an option its subcommands lack."""
import re
from pathlib import Path

import pytest

from squeezeroll.tools.cli import build_parser

README = Path(__file__).resolve().parents[1] / "README.md"
#: An option as a row writes it: -o, --vertex-tolerance (not a hyphenated word, not a negative number).
OPTION = re.compile(r"(?<![\w-])(--?[a-z][a-z0-9]*(?:-[a-z0-9]+)*)")


def subcommands():
    """{name: argparse parser} of every subcommand."""
    parser = build_parser()
    (sub,) = [a for a in parser._actions if a.choices and a.dest == "command"]
    return dict(sub.choices)


def options(parser):
    """The option strings of ``parser``, but --help."""
    return {s for a in parser._actions for s in a.option_strings if s not in ("-h", "--help")}


def table():
    """[(first cell, whole row)] of the README's command table; SELECTORS and REPORT OPTIONS
    expanded as the lines under the table define them."""
    text = README.read_text()
    section = text[text.index("## Commands"):]
    section = section[:section.index("\n## ", 3)]
    rows = [line for line in section.splitlines() if line.startswith("| `")]
    (selectors,) = re.findall(r"^`SELECTORS` = `(.*?)`", section, flags=re.M)
    (report,) = re.findall(r"`REPORT OPTIONS` = `(.*?)`", section)
    return [(row.split(" | ")[0], row.replace("SELECTORS", selectors).replace("REPORT OPTIONS", report)) for row in rows]


def named_commands(cell, names):
    """The subcommands a row's first cell names (each as `squeezeroll CMD` or `CMD ...`)."""
    return [m for m in re.findall(r"`(?:squeezeroll )?([a-z0-9-]+)", cell) if m in names]


def test_every_option_of_every_subcommand_is_in_its_row():
    commands = subcommands()
    rows = table()
    for name, parser in commands.items():
        own = [row for cell, row in rows if name in named_commands(cell, commands)]
        assert own, f"no README row for '{name}'"
        written = {o for row in own for o in OPTION.findall(row)}
        missing = sorted("/".join(a.option_strings) for a in parser._actions
                         if a.option_strings and "--help" not in a.option_strings and not set(a.option_strings) & written)
        assert not missing, f"the README's row for '{name}' lacks {missing}"


def test_no_row_names_an_option_its_subcommands_lack():
    commands = subcommands()
    for cell, row in table():
        names = named_commands(cell, commands)
        assert names, f"a README row names no subcommand: {cell}"
        known = set().union(*(options(commands[n]) for n in names))
        unknown = sorted(set(OPTION.findall(row)) - known)
        assert not unknown, f"the README's row for {names} names {unknown}, which they do not take"


@pytest.mark.parametrize("name", sorted(subcommands()))
def test_every_option_has_a_description(name):
    parser = subcommands()[name]
    bare = [a.option_strings[-1] for a in parser._actions if a.option_strings and not a.help]
    assert not bare, f"'{name} --help' shows {bare} without a description"


#: Options whose default differs by design: the demo's certificate and simulation, replay's start
#: (the plan's own), simulate's mu (1.25 x the need), each command's seed of its own random draw,
#: and random-part's unit (a generated part must have one; a part file read may carry its own).
DEFAULTS_BY_COMMAND = {"--mu", "--vertex-tolerance", "--simulate", "--no-simulate", "--start", "--seed", "-o",
                       "--output", "--units"}


def shared_options():
    """{option string: [(subcommand, action)]} of the options that two or more subcommands take."""
    found = {}
    for name, parser in subcommands().items():
        for action in parser._actions:
            for flag in action.option_strings:
                found.setdefault(flag, []).append((name, action))
    return {flag: uses for flag, uses in found.items() if len(uses) > 1 and flag not in ("-h", "--help")}


def _verdict(action, text):
    """What the option's validation says of ``text``: the value, or the error message."""
    import argparse
    if action.choices is not None and action.type is None:
        return text in action.choices
    try:
        return action.type(text) if action.type else text
    except argparse.ArgumentTypeError as exc:
        return str(exc)


@pytest.mark.parametrize("flag", sorted(shared_options()))
def test_a_shared_option_has_one_validation_and_one_default(flag):
    # figure7 --start and --rolls take lists of conventions and roll sets where the others take one.
    uses = [(n, a) for n, a in shared_options()[flag] if not (flag in ("--start", "--rolls") and n == "figure7")]
    for text in ("-1", "0", "1", "0.3", "2.5", "1e9", "1e999", "nan", "abc", "any", "edges"):
        verdicts = {n: _verdict(a, text) for n, a in uses}
        assert len({repr(v) for v in verdicts.values()}) == 1, f"{flag} {text!r}: {verdicts}"
    if flag not in DEFAULTS_BY_COMMAND:
        defaults = {n: a.default for n, a in uses}
        assert len({repr(v) for v in defaults.values()}) == 1, f"{flag}: {defaults}"
