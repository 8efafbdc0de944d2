"""``certify --trajectory`` and ``trajectory --dynamic-allowance / --no-landing-stops`` (tools/,
verify/certify.py, trajectories/traj_file.read_trajectory): the need at the trajectory's speeds
certified, refused when the jaws have less, and trajectory files that are not the plan's refused
in one line."""
import json

import pytest

from squeezeroll.models.part import make_part
from squeezeroll.models.random_part import random_polygon
from squeezeroll.planner.plan import make_plan
from squeezeroll.planner.plan_file import write_plan
from squeezeroll.tools.cli import main


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    """The 5-gon #0 of seed 2002 (its roll lands an edge on the upper jaw: 1.177 quasi-static, 1.567 at
    the default speed as simulated when the roll does not stop there), its start-edges plan, the
    plan's default trajectory (the roll stops where the edge lands) and one without stops."""
    d = tmp_path_factory.mktemp("dyn")
    part = make_part(random_polygon(5, 2002, 0), units="um", name="5-gon #0")
    write_plan(make_plan(part, start="edges"), d / "plan.json")
    assert main(["trajectory", str(d / "plan.json"), "-o", str(d / "traj")]) == 0
    assert main(["trajectory", str(d / "plan.json"), "-o", str(d / "unstopped"), "--no-landing-stops"]) == 0
    other = make_part(random_polygon(5, 2002, 1), units="um", name="5-gon #1")
    write_plan(make_plan(other, start="edges"), d / "other.json")
    assert main(["trajectory", str(d / "other.json"), "-o", str(d / "other_traj")]) == 0
    return d


def certify_json(files, capsys, *args):
    capsys.readouterr()
    status = main(["certify", str(files / "plan.json"), "--json", *args])
    return status, json.loads(capsys.readouterr().out)


def test_the_need_at_speed_is_certified_against(files, capsys):
    status, cert = certify_json(files, capsys, "--mu", "1.3")
    assert status == 0 and cert["mu_required_dynamic"] is None  # without the trajectory: the bound only
    status, cert = certify_json(files, capsys, "--mu", "1.3", "--trajectory", str(files / "unstopped"))
    assert status == 1 and cert["verdicts"]["friction"]["holds"] is False
    assert cert["mu_required"] == pytest.approx(1.17743, rel=1e-5)
    assert cert["mu_required_dynamic"] == pytest.approx(1.5672, rel=1e-4)
    assert any("at the trajectory's speeds the rolls need mu = 1.567" in r for r in cert["reasons"])
    status, cert = certify_json(files, capsys, "--mu", "1.6", "--trajectory", str(files / "unstopped.json"))
    assert status == 0 and cert["certified"]
    roll = cert["dynamic"]["rolls"][0]
    assert roll["mu_physical"] < 1.0001 * roll["mu_static"] < roll["mu_simulated"]


def test_a_roll_that_stops_where_its_edge_lands_needs_the_bound(files, capsys):
    capsys.readouterr()
    assert main(["trajectory", str(files / "plan.json"), "-o", str(files / "allowed"), "--dynamic-allowance",
                 "0.02"]) == 0
    out = capsys.readouterr().out
    assert "landing stops (allowance 0.02): the rolls come to rest 3 time(s)" in out and "this costs" in out
    for name in ("traj", "allowed"):
        status, cert = certify_json(files, capsys, "--mu", "1.19", "--trajectory", str(files / name))
        assert status == 0 and cert["mu_required_dynamic"] == pytest.approx(cert["mu_required"], rel=1e-5)
    saved = json.loads((files / "allowed.json").read_text())
    assert saved["config"]["landing_allowance"] == 0.02
    assert saved["dynamic_need"]["mu_dynamic"] == pytest.approx(cert["mu_required_dynamic"])
    capsys.readouterr()
    with pytest.raises(SystemExit) as exc:  # argparse: one line, exit 2
        main(["trajectory", str(files / "plan.json"), "-o", str(files / "x"), "--dynamic-allowance", "0.02",
              "--no-landing-stops"])
    assert exc.value.code == 2 and "not allowed with argument" in capsys.readouterr().err


def test_another_plans_trajectory_is_refused(files, capsys):
    capsys.readouterr()
    status = main(["certify", str(files / "plan.json"), "--trajectory", str(files / "other_traj")])
    err = capsys.readouterr().err.strip()
    assert status == 2 and len(err.splitlines()) == 1 and "not the plan's" in err


def test_an_edited_trajectory_is_refused(files, capsys, tmp_path):
    data = json.loads((files / "traj.json").read_text())
    data["phases"][3]["t1_s"] += 0.5
    (tmp_path / "edited.json").write_text(json.dumps(data))
    capsys.readouterr()
    status = main(["certify", str(files / "plan.json"), "--trajectory", str(tmp_path / "edited.json")])
    err = capsys.readouterr().err.strip()
    assert status == 2 and "do not follow from its config" in err
    (tmp_path / "bad.json").write_text("{\"schema\": \"x\"}")
    status = main(["certify", str(files / "plan.json"), "--trajectory", str(tmp_path / "bad.json")])
    assert status == 2 and "not a squeezeroll.trajectory/2 file" in capsys.readouterr().err


def test_a_plan_without_hard_landings_says_so(tmp_path, capsys):
    # The rectangle's start-edges plan lands no edge on the upper jaw hard enough to stop for.
    from squeezeroll.models.formats.part_files import bundled_part
    write_plan(make_plan(bundled_part("rectangle"), start="edges"), tmp_path / "plan.json")
    capsys.readouterr()
    assert main(["trajectory", str(tmp_path / "plan.json"), "-o", str(tmp_path / "traj")]) == 0
    out = capsys.readouterr().out
    assert "landing stops (allowance 0): no edge lands too hard; at speed the rolls need mu = 3 against 3" in out
