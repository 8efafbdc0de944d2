"""The ``squeezeroll simulate`` command (tools/cmd_trajectories.py): verdicts, exit status, output."""
import json
import re
from importlib import resources
from pathlib import Path

import numpy as np
import pytest

from squeezeroll.models.formats.part_files import load_part
from squeezeroll.planner.plan import make_plan
from squeezeroll.planner.plan_file import write_plan
from squeezeroll.tools.cli import main

PARTS = Path(str(resources.files("squeezeroll.models").joinpath("parts")))


@pytest.fixture(scope="module")
def edges_plan(tmp_path_factory):
    path = tmp_path_factory.mktemp("plan") / "plan.json"
    write_plan(make_plan(load_part(PARTS / "trapezoid.json"), start="edges"), path)
    return path


@pytest.mark.slow  # Drake simulation: CI runs it
def test_simulate_two_starts_ok(edges_plan, capsys):
    status = main(["simulate", str(edges_plan), "--starts", "2", "--workers", "2"])
    out = capsys.readouterr().out
    assert status == 0, out
    assert "2 of 2 starts end in the planned state without slipping" in out and out.rstrip().endswith("OK")
    found = re.search(r"mu = ([\d.]+) \(1.25 x the trajectory's need ([\d.]+) \(quasi-static 1.8\)\)", out)
    assert "point contact, SAP, dt = 0.907 ms" in out and found, out  # shorter than 1 ms: the roll stops
    assert float(found[1]) == pytest.approx(1.25 * float(found[2]), rel=1e-3)
    used = [float(m[1]) for m in re.finditer(r" ([\d.]+) OK$", out, flags=re.M)]  # the friction each start's roll used
    assert "mu used" in out and len(used) == 2 and all(0.0 < u <= 1.8 * 1.01 for u in used), out


@pytest.mark.slow  # Drake simulation: CI runs it
def test_simulate_with_too_little_friction_fails_with_status_1(edges_plan, capsys):
    status = main(["simulate", str(edges_plan), "--starts", "1", "--mu", "1.2", "--json"])
    data = json.loads(capsys.readouterr().out)
    assert status == 1 and data["ok"] is False and data["mu_source"] == "given"
    assert data["per_start"][0]["slipped"] is True


def test_simulate_rejects_gang_with_starts(edges_plan, capsys):
    status = main(["simulate", str(edges_plan), "--starts", "2", "--gang", "4"])
    assert status == 2 and "--gang and --starts exclude each other" in capsys.readouterr().err


def test_simulate_bad_starts_is_a_usage_error(edges_plan, capsys):
    with pytest.raises(SystemExit) as exc:
        main(["simulate", str(edges_plan), "--starts", "-3"])
    assert exc.value.code == 2 and "--starts must be an integer from 1 to 10000; given '-3'" in capsys.readouterr().err


@pytest.mark.slow  # Drake simulation on a Dask cluster: CI runs it
def test_simulate_on_a_local_dask_cluster_gives_the_sequential_results(edges_plan, capsys):
    distributed = pytest.importorskip("dask.distributed")

    def per_start(argv):
        assert main(["simulate", str(edges_plan), "--starts", "2", "--json", *argv]) == 0
        rows = json.loads(capsys.readouterr().out)["per_start"]
        return [{k: v for k, v in r.items() if "wall" not in k} for r in rows]
    sequential = per_start(["--workers", "1"])
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False, protocol="tcp",
                                  host="127.0.0.1", dashboard_address=None) as cluster:
        assert per_start(["--scheduler", cluster.scheduler_address]) == sequential
    assert len(sequential) == 2 and all(r["ok"] for r in sequential)


def test_simulate_refuses_a_gang_on_a_scheduler(edges_plan, capsys):
    assert main(["simulate", str(edges_plan), "--gang", "3", "--scheduler", "tcp://127.0.0.1:1"]) == 2
    err = capsys.readouterr().err
    assert "a gang is one simulation" in err and len(err.strip().splitlines()) == 1


# ---------------------------------------------------------------------- fabricated parts (simulate --fabricated)
@pytest.fixture(scope="module")
def rectangle_plan(tmp_path_factory):
    """The 30 x 10 um rectangle's start-edges plan (one roll, r_-20): certify proves vertex errors to
    1.06 um and finds a breaking member at 1.37 um."""
    path = tmp_path_factory.mktemp("rect") / "plan.json"
    write_plan(make_plan(load_part(PARTS / "rectangle.json"), start="edges"), path)
    return path


@pytest.mark.parametrize("argv, message", [
    (["--fabricated", "2"], "--fabricated N draws its parts from a tolerance class; give --vertex-tolerance"),
    (["--vertex-tolerance", "0.5"], "state the class the parts of --fabricated N are drawn from"),
    (["--seed", "3"], "state the class the parts of --fabricated N are drawn from"),
    (["--fabricated", "2", "--vertex-tolerance", "0.5", "--gang", "3"], "--gang and --starts do not apply"),
    (["--fabricated", "2", "--vertex-tolerance", "0.5", "--fabricated-part", "x.json"], "--fabricated N and its class options exclude it"),
])
def test_fabricated_options_that_do_not_fit_are_one_line_errors(rectangle_plan, capsys, argv, message):
    assert main(["simulate", str(rectangle_plan), *argv]) == 2
    err = capsys.readouterr().err
    assert message in err and len(err.strip().splitlines()) == 1


@pytest.mark.parametrize("argv, message", [
    (["--fabricated", "0"], "--fabricated must be an integer from 1 to 10000; given '0'"),
    (["--fabricated", "2", "--vertex-tolerance", "-0.1"], "--vertex-tolerance must be a number in (0, 1e+100] part units; given '-0.1'"),
    (["--fabricated", "2", "--jaw-tilt", "0"], "--jaw-tilt must be a number in (0, 0.25] rad (the model of a small tilt); given '0'"),
])
def test_bad_fabricated_numbers_are_usage_errors(rectangle_plan, capsys, argv, message):
    with pytest.raises(SystemExit) as exc:
        main(["simulate", str(rectangle_plan), *argv])
    assert exc.value.code == 2 and message in capsys.readouterr().err


@pytest.mark.parametrize("part, message", [
    ({"units": "mm", "vertices": [[0, 0], [30, 0], [30, 10], [0, 10]]}, "in its plan's units 'um'; given 'mm'"),
    ({"units": "um", "vertices": [[0, 0], [30, 0], [30, 10], [0, 10], [-1, 5]]}, "the 4 hull vertices"),
    ({"vertices": [[0, 0], [30, 0], [30, 10], [0, 10]]}, "units"),
])
def test_a_fabricated_part_that_is_not_a_member_is_refused(rectangle_plan, tmp_path, capsys, part, message):
    path = tmp_path / "made.json"
    path.write_text(json.dumps({"name": "made", **part}))
    assert main(["simulate", str(rectangle_plan), "--fabricated-part", str(path)]) == 2
    err = capsys.readouterr().err
    assert message in err and len(err.strip().splitlines()) == 1


@pytest.mark.slow  # Drake: two fabricated parts from 8 starts each (about 30 s on 2 cores)
def test_a_proven_class_yields_every_part_in_simulation(rectangle_plan, tmp_path, capsys):
    # certify proves the class (vertices within 0.5 um, the upper jaw tilted up to 0.02 rad) ...
    assert main(["certify", str(rectangle_plan), "--vertex-tolerance", "0.5", "--jaw-tilt", "0.02", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["verdicts"]["vertex_tolerance"]["holds"] is True
    # ... so every part drawn from it ends in the nominal final pose from each of its starts, in Drake,
    # between jaws tilted as drawn (the first part on the class's boundary: tilt +-0.02 rad).
    html = tmp_path / "worst.html"
    status = main(["simulate", str(rectangle_plan), "--fabricated", "2", "--vertex-tolerance", "0.5", "--jaw-tilt",
                   "0.02", "--workers", "2", "--meshcat-html", str(html), "--json"])
    fab = json.loads(capsys.readouterr().out)["fabricated"]
    assert status == 0 and (fab["parts"], fab["oriented"], fab["yield"]) == (2, 2, 1.0)
    first, second = fab["per_part"]
    assert first["on_boundary"] and abs(first["tilt_rad"]) == pytest.approx(0.02) and abs(second["tilt_rad"]) < 0.02
    nominal = np.array(load_part(PARTS / "rectangle.json").hull)
    assert np.allclose(np.hypot(*(np.array(first["hull"]) - nominal).T), 0.5)  # every vertex moved by D
    for p in fab["per_part"]:
        # Each start ends where the part's own tilted kinematics (Mechanics(hull, upper_tilt_rad)) put it,
        # within the simulation's 0.5 deg, far inside the pose band (0.785 rad, half the gap to the next state).
        assert p["starts_in_own_kinematic_state"] == p["starts"] == 8 and p["predicted_oriented"]
        assert p["worst_start"]["pose_error_rad"] < 0.1 * p["worst_start"]["limit_rad"]
    page = html.read_text()
    assert page.startswith("<!DOCTYPE html>") and "fabricated part" in page and fab["html"] == str(html)


def pushed_breaking_part(certificate, D):
    """The certificate's breaking vertex member pushed along its own direction to the class bound
    D: smallest_breaking_part moves every vertex the same distance along a unit direction, bisected
    to the tipping point; at the bound it is still a member and past the tipping point by a margin
    the simulation resolves."""
    b = certificate["vertex_tolerance"]["breaking_part"]
    nominal = np.array(certificate["part"]["vertices"], dtype=float)
    u = (np.array(b["hull"]) - nominal) / b["value"]
    assert np.allclose(np.hypot(*u.T), 1.0)
    return nominal + D * u


@pytest.mark.slow  # Drake on a local Dask cluster: one part from 8 starts (about 20 s on 2 cores)
def test_a_refuted_class_shows_its_breaking_part_failing_in_simulation(rectangle_plan, tmp_path, capsys):
    distributed = pytest.importorskip("dask.distributed")
    from squeezeroll.planner.plan_file import read_plan
    from squeezeroll.planner.replay import replay, start_orientations
    from squeezeroll.verify.tolerance import breaks
    # certify refutes vertex errors of 2 um with a breaking member (found at 1.37 um) ...
    assert main(["certify", str(rectangle_plan), "--vertex-tolerance", "2", "--json"]) == 1
    cert = json.loads(capsys.readouterr().out)
    assert cert["verdicts"]["vertex_tolerance"]["holds"] is False
    hull = pushed_breaking_part(cert, 2.0)
    plan, mech = read_plan(rectangle_plan)
    rep = replay(mech, plan.operations, start_orientations(mech, plan.start))
    assert breaks(plan, mech, rep, hull) is not None  # the kinematics say it breaks at the bound too
    made = tmp_path / "made.json"
    made.write_text(json.dumps({"name": "breaking", "units": "um", "vertices": hull.tolist(), "thickness": 5}))
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False, protocol="tcp",
                                  host="127.0.0.1", dashboard_address=None) as cluster:
        status = main(["simulate", str(rectangle_plan), "--fabricated-part", str(made), "--scheduler",
                       cluster.scheduler_address, "--json"])
    fab = json.loads(capsys.readouterr().out)["fabricated"]
    # ... and Drake shows it: from some start it ends out of the nominal final pose (nearer another
    # state), in the state its own kinematics predict, as the kinematic replay said.
    assert status == 1 and (fab["parts"], fab["oriented"], fab["yield"]) == (1, 0, 0.0)
    worst = fab["worst"]
    assert worst["worst_start"]["pose_error_rad"] >= worst["worst_start"]["limit_rad"]
    assert worst["worst_start"]["in_own_kinematic_state"] and not worst["predicted_oriented"]
    assert fab["agree_with_kinematics"] == 1 and fab["workers"] == "dask"
