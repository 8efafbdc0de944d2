"""The ``squeezeroll simulate`` command (tools/cmd_trajectories.py): verdicts, exit status, output."""
import json
import re
from importlib import resources
from pathlib import Path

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
    assert "point contact, SAP, dt = 1 ms" in out and found, out
    assert float(found[1]) == pytest.approx(1.25 * float(found[2]), rel=1e-3)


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
    assert exc.value.code == 2 and "--starts must be a positive integer; given '-3'" in capsys.readouterr().err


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
