"""Fuzzing the command line: every subcommand, driven with random and extreme option values and
with mutated input files (truncated, bit-flipped, a field of the wrong type, huge numbers, deep
nesting), exits 0, 1 or 2 with no traceback, within a time and a memory limit.  Exit 2 says one
line.  The commands run in a separate process (tests/fuzz_worker.py) with its address space
limited, so that a memory blow-up is a MemoryError there, not a dead test machine.

The quick suite runs the commands that finish in about a second (a few seconds in all); the slow
suite runs every subcommand, the report, the simulation, the sweeps and the demo included."""
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings, strategies as st

from squeezeroll.models.formats.part_files import bundled_part_path
from squeezeroll.tools.cli import build_parser, main

WORKER = Path(__file__).with_name("fuzz_worker.py")
#: Address space a command may map beyond what its imports mapped.
EXTRA_MEMORY_BYTES = 3 << 30
#: The commands that answer in about a second on the small plan below (quick suite).
QUICK = ("info", "plan", "replay", "certify", "check", "friction", "trajectory", "model", "random-part")

NUMBERS = st.one_of(
    st.sampled_from(["0", "-0", "-1", "1", "2", "0.5", "0.25", "1e-300", "5e-324", "1e-9", "1e9", "1e308", "-1e308",
                     "1e999", "inf", "-inf", "nan", "abc", "", "9" * 30, "0x10", "1_000", "3-12", "all"]),
    st.floats(allow_nan=True, allow_infinity=True).map(repr),
    st.integers(-10 ** 6, 10 ** 12).map(str))
#: Values of the options whose work grows with them: the small valid ones and invalid ones.
COUNTS = st.sampled_from(["-1", "0", "1", "2", "x", "1e9", "9" * 25, "2.5"])
#: Values of particular options (the rest take NUMBERS, or their choices).
SPECIAL = {
    "--units": st.sampled_from(["um", "mm", "m", "furlong", ""]),
    "--length-unit": st.sampled_from(["m", "um", "parsec", ""]),
    "--cell": st.sampled_from(["TOP", "", "x"]), "--layer": st.sampled_from(["1/0", "x", ""]),
    "--scheduler": st.sampled_from(["localhost", "tcp://", "x"]),
    "--figures": st.sampled_from(["none", "part,nope", ""]),
    "--sizes": st.sampled_from(["3", "3-4", "2-5", "x", "4,3", "300", ""]),
    "--start": st.sampled_from(["any", "edges", "sometimes", "any,edges"]),
    "--rolls": st.sampled_from(["exact", "paper", "guess"]),
    **{name: COUNTS for name in ("--members", "--random-starts", "--samples", "--workers", "--fabricated", "--gang",
                                  "--starts")},
}
#: Options the test gives itself (files to write), or never (a batch is a report of every part).
OWN = {"-h", "-o", "--output", "--meshcat-html", "--breaking-part", "--part", "--fabricated-part", "--trajectory",
       "--batch", "--version"}
#: Appended to a command line: what keeps a slow command's valid runs short (and its progress bar
#: off stderr, where only the one line of an error may be).
BOUNDED = {"report": ["--figures", "none", "-q"], "demo": ["--no-simulate", "-q"], "simulate": ["--starts", "1"],
           "figure7": ["--samples", "1", "--sizes", "3-4", "-q"], "figures": ["--samples", "1", "-q"]}
WRONG_TYPES = ["x", None, [], {}, True, -1, 0, 1e308, 10 ** 30, [[1, 2]] * 3, {"a": [1]}, [[[[]]]]]


def subcommands():
    parser = build_parser()
    (sub,) = [a for a in parser._actions if a.choices and a.dest == "command"]
    return dict(sub.choices)


@pytest.fixture(scope="module")
def valid_files(tmp_path_factory):
    """A part file, a plan of it, its certificate and its trajectory (all valid)."""
    d = tmp_path_factory.mktemp("valid")
    part = d / "part.json"
    part.write_text(Path(bundled_part_path("trapezoid")).read_text())
    for argv in (["plan", str(part), "--start", "edges", "-o", str(d / "plan.json")],
                 ["certify", str(d / "plan.json"), "-o", str(d / "cert.json")],
                 ["trajectory", str(d / "plan.json"), "-o", str(d / "traj")]):
        assert main(argv) in (0, 1)
    return {"part": part, "plan": d / "plan.json", "cert": d / "cert.json", "traj": d / "traj.json"}


def _paths(data, at=()):
    """Every path (tuple of keys) to a value in JSON ``data``."""
    items = data.items() if isinstance(data, dict) else enumerate(data) if isinstance(data, list) else ()
    for key, value in items:
        yield at + (key,)
        yield from _paths(value, at + (key,))


@st.composite
def mutated(draw, text):
    """``text`` (a JSON file) unchanged or mutated as a damaged or hostile file would be."""
    how = draw(st.sampled_from(["none", "truncate", "flip", "retype", "retype", "huge_int", "huge_float", "deep"]))
    if how == "truncate":
        return text[:draw(st.integers(0, len(text) - 1))]
    if how == "flip":
        raw = bytearray(text.encode())
        i = draw(st.integers(0, len(raw) - 1))
        raw[i] ^= 1 << draw(st.integers(0, 7))
        return raw.decode("utf-8", errors="replace")
    if how == "none":
        return text
    data = json.loads(text)
    paths = list(_paths(data))
    path = paths[draw(st.integers(0, len(paths) - 1))]
    parent = data
    for key in path[:-1]:
        parent = parent[key]
    value = draw(st.sampled_from(WRONG_TYPES)) if how == "retype" else None
    parent[path[-1]] = value
    out = json.dumps(data)
    marker = json.dumps(value)
    if how != "retype":  # put the hostile text where the null went
        hostile = {"huge_int": "7" * 5000, "huge_float": "1e999", "deep": "[" * 5000 + "]" * 5000}[how]
        out = out.replace("null", hostile, 1) if marker == "null" else out
    return out


@st.composite
def command_lines(draw, names, files, folder, index):
    """One random command line of one of the subcommands ``names``; files it reads written to ``folder``."""
    commands = subcommands()
    name = draw(st.sampled_from(names))
    parser = commands[name]

    def damaged(kind):
        choice = draw(st.sampled_from(["valid", "valid", "mutated", "missing", "bundled"]))
        if choice == "valid":
            return str(files[kind])
        if choice == "missing":
            return str(folder / f"missing-{kind}.json")
        if choice == "bundled":
            return "trapezoid"
        path = folder / f"{kind}-{index}.json"
        path.write_text(draw(mutated(files[kind].read_text())))
        return str(path)

    argv = [name]
    positional = {"PART": "part", "PLAN": "plan", "CERTIFICATE": "cert"}
    for action in parser._actions:
        if not action.option_strings and action.dest != "help":
            meta = (action.metavar or action.dest).upper()
            argv.append(damaged(positional[meta]) if meta in positional else draw(NUMBERS))
    options = [a for a in parser._actions if a.option_strings and not set(a.option_strings) & OWN]
    for action in draw(st.lists(st.sampled_from(options), max_size=4, unique_by=id)) if options else ():
        flag = action.option_strings[-1]
        argv.append(flag)
        if action.nargs == 0:
            continue
        if action.nargs == "?" and draw(st.booleans()):
            continue
        if flag in SPECIAL:
            argv.append(draw(SPECIAL[flag]))
        elif action.choices:
            argv.append(draw(st.sampled_from([*map(str, action.choices), "bogus"])))
        else:
            argv.append(draw(NUMBERS))
    takes = {s for a in parser._actions for s in a.option_strings}
    if "--part" in takes and draw(st.booleans()):
        argv += ["--part", damaged("part")]
    if "--trajectory" in takes and draw(st.booleans()):
        argv += ["--trajectory", damaged("traj")]
    if "-o" in takes:
        argv += ["-o", str(folder / f"out-{index}")]
    return argv + BOUNDED.get(name, [])


def run_worker(argvs, seconds_each):
    """The worker's results, one per command line (a command that killed it: {"died": code})."""
    proc = subprocess.run([sys.executable, str(WORKER), str(EXTRA_MEMORY_BYTES), str(seconds_each)],
                          input=json.dumps(argvs), capture_output=True, text=True,
                          timeout=60 + seconds_each * len(argvs), env={**os.environ, "OMP_NUM_THREADS": "1"})
    results = [json.loads(line) for line in proc.stdout.splitlines() if line.startswith("{")]
    if len(results) < len(argvs):
        results.append({"argv": argvs[len(results)], "died": proc.returncode, "stderr": proc.stderr[-2000:]})
    return results


def check_results(results):
    for r in results:
        where = " ".join(map(str, r["argv"]))
        assert "died" not in r, f"{where}: the process died ({r['died']}): {r['stderr']}"
        assert "out_of_time" not in r, f"{where}: still running after {r['out_of_time']} s"
        assert "escaped" not in r, f"{where}: {r['escaped']}\n{r['traceback']}"
        assert r["status"] in (0, 1, 2), f"{where}: exit {r['status']}"
        assert "Traceback" not in r["stderr"], f"{where}: {r['stderr']}"
        if r["status"] == 2:
            assert len(r["stderr"].strip().splitlines()) == 1, f"{where}: {r['stderr']}"


def _fuzz(data, names, valid_files, tmp_path_factory, count, seconds_each):
    folder = tmp_path_factory.mktemp("fuzz")
    argvs = [data.draw(command_lines(names, valid_files, folder, i)) for i in range(count)]
    check_results(run_worker(argvs, seconds_each))


@settings(max_examples=1, deadline=None, suppress_health_check=list(HealthCheck))
@given(data=st.data())
def test_quick_commands_survive_random_options_and_damaged_files(data, valid_files, tmp_path_factory):
    _fuzz(data, QUICK, valid_files, tmp_path_factory, count=10, seconds_each=30)


@pytest.mark.slow
@settings(max_examples=4, deadline=None, suppress_health_check=list(HealthCheck))
@given(data=st.data())
def test_every_command_survives_random_options_and_damaged_files(data, valid_files, tmp_path_factory):
    _fuzz(data, tuple(subcommands()), valid_files, tmp_path_factory, count=12, seconds_each=240)


def test_the_worker_reports_a_traceback_a_timeout_and_a_memory_blow_up(tmp_path):
    # The harness can fail: a command that raises, one that never ends and one that allocates
    # beyond the limit are each reported, and the commands after them still run.
    script = tmp_path / "bad.py"
    script.write_text("import sys\nsys.path.insert(0, %r)\nimport fuzz_worker\n" % str(WORKER.parent) +
                      "import squeezeroll.tools.cli as cli\n"
                      "def main(argv):\n"
                      "    if argv == ['raise']: raise KeyError('x')\n"
                      "    if argv == ['hang']:\n"
                      "        while True: pass\n"
                      "    if argv == ['eat']: return len(bytearray(8 << 30))\n"
                      "    return 0\n"
                      "cli.main = main\n"
                      "fuzz_worker.main()\n")
    proc = subprocess.run([sys.executable, str(script), str(1 << 30), "1"], capture_output=True, text=True,
                          input=json.dumps([["raise"], ["hang"], ["eat"], ["ok"]]), timeout=120)
    raised, hung, ate, ok = [json.loads(line) for line in proc.stdout.splitlines()]
    assert "KeyError" in raised["escaped"] and hung["out_of_time"] == 1.0 and "MemoryError" in ate["escaped"]
    assert ok["status"] == 0
