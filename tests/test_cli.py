"""tools/cli.py and tools/cmd_plan.py: info, plan, replay; exit 0 ok, 1 negative verdict, 2 bad input.

Bad input must give exit status 2, exactly one line on stderr, and no traceback; those cases
run the real command (``python -m squeezeroll.tools.cli``) in a subprocess.
"""
import json
import subprocess
import sys
from pathlib import Path

import pytest

import squeezeroll.models
from squeezeroll.planner.plan_file import read_plan
from squeezeroll.tools.cli import main

PARTS = Path(squeezeroll.models.__file__).parent / "parts"
TRAPEZOID = PARTS / "trapezoid.json"
BUNDLED = sorted(p.name for p in PARTS.glob("*.json"))


def run(capsys, *argv):
    """main(argv) in process: (exit status, stdout, stderr)."""
    try:
        code = main([str(a) for a in argv])
    except SystemExit as exc:  # argparse errors
        code = exc.code
    out, err = capsys.readouterr()
    return code, out, err


def run_cli(*argv):
    """The real command in a subprocess: (exit status, stdout, stderr)."""
    p = subprocess.run([sys.executable, "-m", "squeezeroll.tools.cli", *map(str, argv)],
                       capture_output=True, text=True, timeout=120)
    return p.returncode, p.stdout, p.stderr


def part_file(tmp_path, name, vertices, **extra):
    path = tmp_path / name
    path.write_text(json.dumps({"vertices": vertices, **extra}))
    return path


# ------------------------------------------------------------------ what a plan's numbers do not show
def test_plan_says_it_relies_on_a_shallow_well_and_was_not_simulated(capsys, tmp_path):
    from shapes import CHAMFERED_SQUARE
    path = part_file(tmp_path, "chamfered.json", CHAMFERED_SQUARE, units="um")
    code, out, err = run(capsys, "plan", path)
    assert code == 0, err
    # the chamfer's well: |(100, 95)| - 195 / sqrt(2) = 0.0453 um, 0.032 % of the diagonal 141.4 um
    assert "WARNING: relies on a shallow well: state" in out and "0.045 um deep (0.032 % of the diameter)" in out
    assert "not simulated: squeezeroll simulate PLAN.json runs the plan in Drake" in out


def test_plan_names_the_marginal_states_of_the_trapezoid(capsys):
    code, out, err = run(capsys, "plan", TRAPEZOID)
    assert code == 0, err  # docs/conventions.md: where edge 1 lies flat the contact line is vertical
    assert "WARNING: marginal state [1, 0]: the contact line 2-0 is vertical" in out
    assert "shallow well" not in out


# ------------------------------------------------------------------ info
@pytest.mark.parametrize("name", BUNDLED)
def test_info_on_every_bundled_part(capsys, name):
    code, out, err = run(capsys, "info", PARTS / name)
    assert code == 0, err
    assert "X_rev = " in out and "states (" in out
    assert err == ""


def test_info_json_on_rectangle_gives_worked_example_values(capsys):
    code, out, _ = run(capsys, "info", PARTS / "rectangle.json", "--json")
    assert code == 0
    info = json.loads(out)
    # rectangle.json is 30 x 10 um: the 3 x 1 worked example scaled by 10.
    assert info["X_rev"] == pytest.approx(160.0, abs=1e-9)
    assert [round(s["theta"], 9) for s in info["states"]] == [0.0, 1.570796327, 3.141592654, 4.71238898]
    assert info["states"][0]["thresholds_positive"][:3] == pytest.approx([30, 50, 110], abs=1e-9)
    assert info["states"][0]["thresholds_negative"][:2] == pytest.approx([-30, -50], abs=1e-9)
    assert info["states"][1]["thresholds_positive"][:2] == pytest.approx([10, 70], abs=1e-9)
    assert info["units"] == "um"


# ------------------------------------------------------------------ plan
@pytest.mark.parametrize("name", BUNDLED)
@pytest.mark.parametrize("start", ["any", "edges"])
def test_plan_on_every_bundled_part(capsys, name, start):
    code, out, err = run(capsys, "plan", PARTS / name, "--start", start)
    assert code == 0, err
    assert "length " in out and "final set: states" in out


def test_plan_json_of_trapezoid(capsys):
    code, out, _ = run(capsys, "plan", TRAPEZOID, "--json")
    assert code == 0
    plan = json.loads(out)
    assert plan["length"] == 2 and plan["final_states"] == [0, 2]
    assert 1.568929 < plan["operations"][1]["x"] < 6.271602


def test_plan_output_writes_a_valid_plan_file(capsys, tmp_path):
    out_file = tmp_path / "plan.json"
    code, out, _ = run(capsys, "plan", TRAPEZOID, "--start", "edges", "-o", out_file)
    assert code == 0
    assert f"wrote {out_file}" in out
    plan, mech = read_plan(out_file)
    assert plan.length == 1 and plan.final_states == [0, 2]


def test_replay_of_a_written_plan_is_ok(capsys, tmp_path):
    out_file = tmp_path / "plan.json"
    assert run(capsys, "plan", TRAPEZOID, "-o", out_file)[0] == 0
    code, out, err = run(capsys, "replay", out_file)
    assert code == 0, err
    assert "OK: the plan reaches the set it claims" in out
    code, out, _ = run(capsys, "replay", out_file, "--json", "--random-starts", "300")
    rep = json.loads(out)
    assert rep["ok"] and rep["final_states"] == [0, 2] and rep["starts"] == 300 + 16  # + 8 edge and 8 mid
    assert rep["jaw_error_margin"] == pytest.approx((6.271602 - 1.568929) / 2, abs=5e-7)


def test_replay_of_a_linear_plan_is_ok(capsys, tmp_path):
    out_file = tmp_path / "linear.json"
    assert run(capsys, "plan", PARTS / "pentagon_fig6.json", "--linear", "-o", out_file)[0] == 0
    assert run(capsys, "replay", out_file)[0] == 0


def test_tampered_plan_fails_replay_with_exit_1(capsys, tmp_path):
    out_file = tmp_path / "plan.json"
    assert run(capsys, "plan", TRAPEZOID, "-o", out_file)[0] == 0
    data = json.loads(out_file.read_text())
    # Move the roll from (1.568929, 6.271602) across the state at 0's threshold 6.271602
    # (to 7.0, before its next threshold 8.821112): state 0 goes to state 1.
    data["operations"][1]["x"] = 7.0
    out_file.write_text(json.dumps(data))
    code, out, _ = run(capsys, "replay", out_file)
    assert code == 1
    assert "FAIL: the plan claims [0, 2] but reaches" in out
    assert "operation 2: reached" in out


def test_tampered_plan_fails_replay_end_to_end(tmp_path):
    # The same through the real command: exit 1 is a verdict, not an error (stderr stays empty).
    out_file = tmp_path / "plan.json"
    assert run_cli("plan", TRAPEZOID, "--start", "edges", "-o", out_file)[0] == 0
    data = json.loads(out_file.read_text())
    # The edges plan rolls by -2.74029 in (-4.5, -0.980581); -5.0 lies across -4.5 (state 0's threshold).
    data["operations"][0]["x"] = -5.0
    out_file.write_text(json.dumps(data))
    code, out, err = run_cli("replay", out_file)
    assert code == 1
    assert err == "" and "FAIL" in out


def test_non_convex_part_plans_with_a_note(capsys, tmp_path):
    f = part_file(tmp_path, "notch.json", [[0, 0], [4, 0], [4, 4], [2, 1], [0, 4]], units="um")
    code, out, err = run(capsys, "plan", f)
    assert code == 0, err
    assert "note: input is not convex or has collinear points: the contacts use its hull, dropping 1 input vertex " \
           "index [3]" in out


def test_clockwise_part_plans_with_a_note(capsys, tmp_path):
    f = part_file(tmp_path, "cw.json", [[0, 0], [0, 1], [3, 1], [3, 0]], units="um")
    code, out, err = run(capsys, "info", f)
    assert code == 0, err
    assert "note: input vertices were clockwise: reordered counter-clockwise" in out


def test_csv_with_units_plans(capsys, tmp_path):
    f = tmp_path / "rect.csv"
    f.write_text("x,y\n0,0\n3,0\n3,1\n0,1\n")
    code, out, err = run(capsys, "plan", f, "--units", "mm")
    assert code == 0, err
    assert "length 2" in out and "(mm)" in out


# ------------------------------------------------------------------ bad input: exit 2, one line, no traceback
def bad_inputs(tmp_path):
    corrupt = tmp_path / "corrupt_plan.json"
    corrupt.write_text('{"schema": "squeezeroll.plan/1", "part": {')
    csv = tmp_path / "rect.csv"
    csv.write_text("0,0\n3,0\n3,1\n0,1\n")
    return {
        "collinear": ["plan", part_file(tmp_path, "line.json", [[0, 0], [1, 1], [2, 2]], units="um")],
        "duplicates only": ["plan", part_file(tmp_path, "dup.json", [[1, 1], [1, 1], [1, 1]], units="um")],
        "NaN": ["info", _nan_file(tmp_path)],
        "missing units": ["plan", part_file(tmp_path, "nounits.json", [[0, 0], [3, 0], [3, 1]])],
        "unknown units": ["plan", part_file(tmp_path, "furlong.json", [[0, 0], [3, 0], [3, 1]], units="furlong")],
        "CSV without --units": ["plan", csv],
        "corrupt plan file": ["replay", corrupt],
        "missing plan file": ["replay", tmp_path / "missing.json"],
        "part file given to replay": ["replay", TRAPEZOID],
        "--stroke -1": ["plan", TRAPEZOID, "--stroke", "-1"],
        "--stroke 0": ["info", TRAPEZOID, "--stroke", "0"],
        "--start bad": ["plan", TRAPEZOID, "--start", "random"],
        "missing part file": ["info", tmp_path / "nothere.json"],
        "unknown format": ["plan", tmp_path / "part.step"],
        "linear beyond stroke": ["plan", TRAPEZOID, "--linear", "--stroke", "1"],
    }


def _nan_file(tmp_path):
    f = tmp_path / "nan.json"
    f.write_text('{"units": "um", "vertices": [[0, 0], [1, NaN], [0, 1]]}')
    return f


BAD = ["collinear", "duplicates only", "NaN", "missing units", "unknown units", "CSV without --units",
       "corrupt plan file", "missing plan file", "part file given to replay", "--stroke -1", "--stroke 0",
       "--start bad", "missing part file", "unknown format", "linear beyond stroke"]
MESSAGES = {
    "collinear": r"line\.json: 'vertices' are all collinear",
    "duplicates only": r"dup\.json: 'vertices' needs at least 3 distinct points; given 1\.",
    "NaN": r"nan\.json: NaN is not a JSON number",
    "missing units": r"nounits\.json: 'units' is required",
    "unknown units": r"furlong\.json: 'units' must be one of",
    "CSV without --units": r"rect\.csv: 'units' is required",
    "corrupt plan file": r"corrupt_plan\.json: not valid JSON",
    "missing plan file": r"missing\.json: no such file",
    "part file given to replay": r"'schema' must be 'squeezeroll\.plan/1'",
    "--stroke -1": r"--stroke must be a number in \(0, 1e\+100\] part units; given '-1'",
    "--stroke 0": r"--stroke must be a number in \(0, 1e\+100\] part units; given '0'",
    "--start bad": r"argument --start: invalid choice: 'random'",
    "missing part file": r"nothere\.json: no such file",
    "unknown format": r"part\.step: unknown part format '\.step'",
    "linear beyond stroke": r"the linear plan rolls by 3\.92027, beyond the stroke 1",
}


@pytest.mark.parametrize("case", BAD)
def test_bad_input_exits_2_with_one_stderr_line_and_no_traceback(tmp_path, case):
    import re
    argv = bad_inputs(tmp_path)[case]
    code, out, err = run_cli(*argv)
    assert code == 2
    assert "Traceback" not in err and "Traceback" not in out
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert re.search(MESSAGES[case], lines[0]), lines[0]
    assert lines[0].startswith("squeezeroll")


def test_failed_plan_writes_no_output_file(capsys, tmp_path):
    out_file = tmp_path / "plan.json"
    f = part_file(tmp_path, "line.json", [[0, 0], [1, 1], [2, 2]], units="um")
    code, _, err = run(capsys, "plan", f, "-o", out_file)
    assert code == 2 and "collinear" in err
    assert not out_file.exists()
    assert list(tmp_path.iterdir()) == [f]


def test_plan_output_to_a_directory_is_bad_input(tmp_path):
    (tmp_path / "out.json").mkdir()
    code, out, err = run_cli("plan", TRAPEZOID, "-o", tmp_path / "out.json")
    assert code == 2 and "Traceback" not in err and len(err.strip().splitlines()) == 1


def test_plan_output_to_an_unwritable_place_is_bad_input():
    code, out, err = run_cli("plan", TRAPEZOID, "-o", "/proc/no_such_dir/plan.json")
    assert code == 2 and "Traceback" not in err and len(err.strip().splitlines()) == 1


def test_replay_negative_random_starts_is_bad_input(tmp_path):
    plan_file = tmp_path / "plan.json"
    assert run_cli("plan", TRAPEZOID, "-o", plan_file)[0] == 0
    code, out, err = run_cli("replay", plan_file, "--random-starts", "-1")
    assert code == 2 and "Traceback" not in err and len(err.strip().splitlines()) == 1


def test_huge_stroke_is_planned_or_refused_cleanly():
    # Roll outcomes have period X_rev, so any stroke beyond it plans like X_rev (or is refused).
    code, out, err = run_cli("plan", TRAPEZOID, "--stroke", "1e300")
    assert "Traceback" not in err
    assert code in (0, 2)
    if code == 0:
        assert "s, r_3.92" in out


def test_the_command_line_starts_without_scipy_drake_or_cvxpy():
    # Building every command's parser (what `squeezeroll --help` does) loads no heavy library: each
    # command imports what it needs when it runs.
    code = ("import sys; from squeezeroll.tools.cli import build_parser; build_parser(); "
            "print(sorted({m.split('.')[0] for m in sys.modules} & {'scipy', 'pydrake', 'cvxpy', 'matplotlib'}))")
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert p.returncode == 0 and p.stdout.strip() == "[]", p.stdout + p.stderr


# ------------------------------------------------------------------ ranges, bundled parts, --version
RECTANGLE = PARTS / "rectangle.json"


def test_bundled_parts_are_listed_and_taken_by_name(capsys):
    code, out, _ = run(capsys, "info", "--bundled", "--json")
    names = [p["name"] for p in json.loads(out)["bundled"]]
    assert code == 0 and names == sorted(p[:-len(".json")] for p in BUNDLED)
    code, by_name, _ = run(capsys, "plan", "rectangle", "--json")
    code_path, by_path, _ = run(capsys, "plan", RECTANGLE, "--json")
    assert code == code_path == 0 and json.loads(by_name)["operations"] == json.loads(by_path)["operations"]


def test_version_is_the_installed_one(capsys):
    from importlib.metadata import version
    code, out, _ = run(capsys, "--version")
    assert code == 0 and out.strip() == f"squeezeroll {version('squeezeroll')}"


@pytest.mark.parametrize("argv, message", [
    # the bundled rectangle is 30 x 10 um: X_rev = 2 x perimeter 80 = 160 um
    (["plan", RECTANGLE, "--stroke", "2560.001"], "--stroke must be at most 16 x X_rev = 2560 um for this part"),
    (["plan", RECTANGLE, "--vertex-tolerance", "0.01", "--jaw-error", "80"],
     "--jaw-error must be less than X_rev / 2 = 80 um for this part"),
    (["plan", RECTANGLE, "--jaw-tilt", "0.2501"], "--jaw-tilt must be a number in (0, 0.25] rad"),
    (["certify", "{plan}", "--gravity", "inf"], "--gravity must be a number in [-360, 360] deg; given 'inf'"),
    (["certify", "{plan}", "--adhesion", "1e308"], "--adhesion must be a number in [0, 1e+06] uN; given '1e308'"),
    (["certify", "{plan}", "--jaw-error", "1e9"], "--jaw-error must be less than X_rev / 2 = 80 um for this part"),
    (["certify", "{plan}", "--members", "2001"], "--members must be an integer from 1 to 2000; given '2001'"),
    (["replay", "{plan}", "--random-starts", "1e6"], "--random-starts must be an integer from 1 to 1000000"),
    (["trajectory", "{plan}", "--theta0", "1e308", "-o", "t"], "--theta0 must be a number in [-6.28319, 6.28319]"),
    (["report", RECTANGLE, "--stroke", "1e9", "-q", "-o", "r"],
     "'stroke' (--stroke) must be at most 16 x X_rev = 2560 um"),
])
def test_an_option_out_of_its_range_is_one_line_naming_the_range_and_the_value(tmp_path, capsys, argv, message):
    plan = tmp_path / "plan.json"
    assert run(capsys, "plan", RECTANGLE, "-o", plan)[0] == 0
    code, out, err = run(capsys, *[str(a).replace("{plan}", str(plan)) for a in argv])
    assert code == 2 and message in err and len(err.strip().splitlines()) == 1, err
    assert not (tmp_path / "r").exists()


def test_the_largest_stroke_and_jaw_error_in_range_are_accepted(tmp_path, capsys):
    assert run(capsys, "plan", RECTANGLE, "--stroke", "2560")[0] == 0
    assert run(capsys, "plan", RECTANGLE, "--vertex-tolerance", "0.01", "--jaw-error", "79.9")[0] in (0, 1)
