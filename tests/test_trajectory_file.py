"""trajectories/traj_file.py and the ``squeezeroll trajectory`` command: CSV + JSON for a controller."""
import csv
import json
import re

import numpy as np
import pytest

from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.part import make_part
from squeezeroll.planner.plan import make_plan
from squeezeroll.planner.plan_file import write_plan
from squeezeroll.tools.cli import main
from squeezeroll.trajectories.jaw_trajectory import build_trajectory
from squeezeroll.trajectories.traj_file import column_names, output_paths, write_trajectory
from shapes import TRAPEZOID

RATE = 200.0


@pytest.fixture(scope="module")
def written(tmp_path_factory):
    part = make_part(TRAPEZOID, units="um", thickness=1.0)
    mech = Mechanics(part.hull)
    plan = make_plan(part, start="any", mech=mech)
    traj = build_trajectory(plan, mech)
    out = tmp_path_factory.mktemp("traj")
    paths = write_trajectory(traj, out / "traj", rate_hz=RATE, theta0=0.3)
    rows = list(csv.DictReader(open(paths[0])))
    return plan, traj, paths, rows, json.loads(paths[1].read_text())


def column(rows, name):
    return np.array([float(r[name]) if r[name] != "" else np.nan for r in rows])


def test_csv_has_the_documented_columns_and_uniform_times(written):
    plan, traj, paths, rows, data = written
    assert list(rows[0]) == column_names("um")
    t = column(rows, "time_s")
    assert t[0] == 0.0 and t[-1] == pytest.approx(traj.duration)
    assert np.allclose(np.diff(t)[:-1], 1 / RATE)  # uniform, the end appended
    assert {r["active_axis"] for r in rows} == {"lower", "upper"}


def test_commanded_velocity_is_the_derivative_of_the_commanded_position(written):
    plan, traj, paths, rows, data = written
    t = column(rows, "time_s")
    for axis, c in (("upper", "x"), ("lower", "y")):
        q, v = column(rows, f"{axis}_{c}_cmd_um"), column(rows, f"{axis}_v_cmd_um_s")
        phase = column(rows, "phase")
        same = (phase[1:] == phase[:-1]) & np.isfinite(q[1:]) & np.isfinite(q[:-1])
        fd = np.diff(q) / np.diff(t)
        mid = 0.5 * (v[1:] + v[:-1])
        assert same.sum() > 100
        assert np.allclose(fd[same], mid[same], atol=0.02 * traj.resolved.vmax), axis


def test_compliant_axes_carry_a_force_not_a_position(written):
    plan, traj, paths, rows, data = written
    for r in rows:
        if r["lower_mode"] == "compliant":
            assert r["lower_y_cmd_um"] == "" and float(r["lower_force_N"]) == pytest.approx(traj.resolved.preload_N)
        if r["upper_mode"] == "compliant":
            assert r["upper_x_cmd_um"] == "" and float(r["upper_force_N"]) == 0.0
            assert float(r["upper_damping_N_s_per_um"]) == pytest.approx(traj.resolved.damping_N_s)
        else:
            assert float(r["upper_damping_N_s_per_um"]) == 0.0
    pushes = [r for r in rows if r["kind"] in ("grasp", "squeeze")]  # the preload through a damper: at most the squeeze speed
    r = traj.resolved
    assert pushes and all(float(p["lower_force_N"]) / float(p["lower_damping_N_s_per_um"]) == pytest.approx(r.guarded_vmax)
                          for p in pushes)


def test_planned_orientation_ends_in_the_planned_state(written):
    plan, traj, paths, rows, data = written
    theta = column(rows, "theta_rad")
    mech = traj.mech
    assert int(mech.squeeze(theta[-1])) in plan.final_states
    assert theta[-1] % (2 * np.pi) == pytest.approx(mech.state_theta[int(mech.squeeze(theta[-1]))], abs=1e-9)


def test_json_holds_the_same_samples_with_units_phases_and_predictions(written):
    plan, traj, paths, rows, data = written
    assert data["schema"] == "squeezeroll.trajectory/2" and data["units"]["length"] == "um"
    assert data["units"]["force"] == "N" and data["rate_hz"] == RATE
    assert data["samples"]["time_s"] == pytest.approx(column(rows, "time_s").tolist())
    assert data["samples"]["theta_rad"] == pytest.approx(column(rows, "theta_rad").tolist())
    assert len(data["phases"]) == len(traj.phases) and data["phases"][3]["upper"]["relative"] is True
    assert data["limit_check"]["ok"] is True
    finals = {p["final_state"] for p in data["predictions"]}
    assert finals <= set(plan.final_states) and len(data["predictions"]) == len(traj.mech.edge_theta)


def test_output_suffix_is_replaced(tmp_path):
    assert output_paths(tmp_path / "a.csv") == (tmp_path / "a.csv", tmp_path / "a.json")
    assert output_paths(tmp_path / "b") == (tmp_path / "b.csv", tmp_path / "b.json")


def test_trajectory_command_writes_both_files_and_reports_the_limits(tmp_path, capsys):
    part = make_part(TRAPEZOID, units="um", thickness=1.0)
    plan = make_plan(part, start="edges")
    write_plan(plan, tmp_path / "plan.json")
    status = main(["trajectory", str(tmp_path / "plan.json"), "--vmax", "3", "--rate", "50", "-o",
                   str(tmp_path / "out" / "traj")])
    out = capsys.readouterr().out
    assert status == 0
    assert "upper jaw peaks: v 3," in out and "within the limits" in out
    assert (tmp_path / "out" / "traj.csv").exists() and (tmp_path / "out" / "traj.json").exists()


def test_bad_rate_is_one_line_and_writes_nothing(tmp_path, capsys):
    part = make_part(TRAPEZOID, units="um", thickness=1.0)
    write_plan(make_plan(part, start="edges"), tmp_path / "plan.json")
    with pytest.raises(SystemExit) as exc:  # argparse rejects it before anything runs
        main(["trajectory", str(tmp_path / "plan.json"), "--rate", "-5", "-o", str(tmp_path / "t")])
    assert exc.value.code == 2 and "--rate must be a number in (0, 100000] Hz; given '-5'" in capsys.readouterr().err
    assert not list(tmp_path.glob("t.*"))


@pytest.mark.parametrize("edit, message", [
    (lambda d: d["phases"][1].update(t0_s="soon"), "'phases/1/t0_s' must be a finite number; given 'soon'"),
    (lambda d: d.update(part=[1]), "'part' must be an object; given [1]"),
    (lambda d: d["part"].update(units=None), "'part/units' must be a text; given None"),
    (lambda d: d.pop("config"), "'config' is required; not given"),
])
def test_a_field_of_the_wrong_type_in_a_trajectory_file_is_named(written, tmp_path, edit, message):
    from squeezeroll.models.errors import SqueezeRollError
    from squeezeroll.trajectories.traj_file import read_trajectory
    plan, traj, paths, rows, data = written
    edited = json.loads(json.dumps(data))
    edit(edited)
    (tmp_path / "t.json").write_text(json.dumps(edited))
    with pytest.raises(SqueezeRollError, match=re.escape(message)):
        read_trajectory(tmp_path / "t.json", plan, Mechanics(plan.part.hull))
    assert read_trajectory(paths[1], plan, Mechanics(plan.part.hull)).duration == pytest.approx(traj.duration)


@pytest.mark.parametrize("argv, message", [
    (["--rate", "100000"], "--rate x the trajectory's duration must be at most 500000 samples"),
    (["--vmax", "1e-6"], "--vmax must be from"),
    (["--profile", "minjerk", "--jmax", "1e-300"], "--jmax must be from"),
])
def test_work_that_grows_with_an_option_is_refused_before_it_is_done(tmp_path, capsys, argv, message):
    # The trapezoid's default trajectory lasts ~13 s: 1e5 Hz would be 1.3e6 samples; a speed limit
    # of 1e-6 um/s is 1e-6 times its default (0.25 x the diagonal 5.6 um per s).
    part = make_part(TRAPEZOID, units="um", thickness=1.0)
    write_plan(make_plan(part, start="edges"), tmp_path / "plan.json")
    status = main(["trajectory", str(tmp_path / "plan.json"), *argv, "-o", str(tmp_path / "t")])
    err = capsys.readouterr().err
    assert status == 2 and message in err and len(err.strip().splitlines()) == 1
    assert not list(tmp_path.glob("t.*"))
