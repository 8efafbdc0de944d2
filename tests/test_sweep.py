"""planner/sweep.py: the Fig. 7 sweep, its parallel, resumable and distributed execution, and the CLI."""
import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.part import make_part
from squeezeroll.models.random_part import random_polygon
from squeezeroll.planner.linear import linear_roll
from squeezeroll.planner.problem import Problem
from squeezeroll.planner.search import shortest_length
from squeezeroll.planner import sweep as sw
from squeezeroll.tools.cli import main as cli_main

#: A small sweep: every convention, three sizes, several chunks per size.
SMALL = sw.SweepConfig(samples=45, seed=7, sizes=(3, 5, 8), chunk_size=10)
CHUNKS = len(SMALL.chunks())  # 3 sizes x 5 chunks


def _fig7(out):
    return json.loads((out / "fig7.json").read_text())


def _records(out, seed):
    lines = sw.checkpoint_path(out, seed).read_text().splitlines()
    return [json.loads(s) for s in lines[1:]]


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """The small sweep run in this process (1 worker): (summary, output folder)."""
    out = tmp_path_factory.mktemp("reference")
    summary, run = sw.sweep(SMALL, out, workers=1, progress=False)
    assert run.computed_chunks == CHUNKS and run.complete
    return summary, out


def test_random_hull_is_the_part_models_hull():
    for n in (3, 4, 7, 12):
        for i in range(30):
            assert np.array_equal(sw.random_hull(n, 3, i), make_part(random_polygon(n, 3, i), units="um").hull)


def test_part_record_matches_the_planner_called_one_convention_at_a_time():
    # The lean record shares the Mechanics, the symmetry and the arc table between
    # conventions; each length must equal a fresh Problem's.
    for n, i in [(3, 0), (3, 1), (5, 64), (6, 2), (9, 4), (12, 5)]:
        hull = sw.random_hull(n, 2002, i)
        rec = sw.part_record(hull, SMALL.conventions)
        mech = Mechanics(hull)
        for start, roll_set in SMALL.conventions:
            assert rec[f"{start}/{roll_set}"] == shortest_length(Problem(mech, start=start, roll_set=roll_set))
        assert rec["linear"] == 1 + linear_roll(Problem(mech))[2]
        assert rec["states"] == mech.num_states


def test_bundled_pentagon_is_index_64_of_seed_2002():
    rec = sw.part_record(sw.random_hull(5, 2002, 64), SMALL.conventions)
    assert (rec["states"], rec["edges/exact"], rec["any/exact"]) == (10, 4, 5)


def test_one_and_two_workers_give_the_same_sweep(reference, tmp_path):
    summary, _ = reference
    two, run = sw.sweep(SMALL, tmp_path, workers=2, progress=False)
    assert run.computed_chunks == CHUNKS
    assert two == summary


def test_interrupted_sweep_resumes_without_double_counting(reference, tmp_path):
    summary, _ = reference
    first = sw.run_sweep(SMALL, tmp_path, workers=1, progress=False, limit=4)  # "interrupted" after 4 chunks
    assert first.computed_chunks == 4 and not first.complete
    resumed, run = sw.sweep(SMALL, tmp_path, workers=2, progress=False)
    assert (run.computed_chunks, run.reused_chunks) == (CHUNKS - 4, 4)
    assert resumed == summary
    ids = [r["chunk"] for r in _records(tmp_path, SMALL.seed)]
    assert len(ids) == len(set(ids)) == CHUNKS


def test_torn_last_line_is_dropped_and_recomputed(reference, tmp_path):
    summary, _ = reference
    sw.run_sweep(SMALL, tmp_path, workers=1, progress=False, limit=3)
    path = sw.checkpoint_path(tmp_path, SMALL.seed)
    with open(path, "a") as fh:  # a crash in the middle of writing a record
        fh.write('{"chunk": "n3:40", "n": 3, "lo": 40, "hi": 45, "values": {"any/ex')
    resumed, run = sw.sweep(SMALL, tmp_path, workers=1, progress=False)
    assert run.computed_chunks == CHUNKS - 3
    assert resumed == summary
    assert path.read_text().endswith("\n")
    assert len(_records(tmp_path, SMALL.seed)) == CHUNKS


@pytest.mark.slow  # over a second of Drake or a whole pipeline: CI runs it (README)
def test_killed_sweep_process_resumes(tmp_path):
    # A real interruption: SIGKILL a CLI sweep once it has written some chunks, then resume.
    args = [sys.executable, "-m", "squeezeroll.tools.cli", "figure7", "--samples", "1200", "--sizes", "12",
            "--start", "edges", "--rolls", "exact", "--workers", "1", "--seed", "5", "-q", "-o", str(tmp_path)]
    proc = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    path = sw.checkpoint_path(tmp_path, 5)
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and proc.poll() is None:
        if path.exists() and len(path.read_text().splitlines()) >= 3:  # header + 2 chunks
            break
        time.sleep(0.02)
    killed = proc.poll() is None
    if killed:
        os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    done_before = len(_records(tmp_path, 5))
    config = sw.SweepConfig(samples=1200, seed=5, sizes=(12,), starts=("edges",), roll_sets=("exact",))
    resumed, run = sw.sweep(config, tmp_path, workers=1, progress=False)
    assert run.reused_chunks == done_before and run.reused_chunks + run.computed_chunks == len(config.chunks())
    assert not killed or run.computed_chunks > 0
    fresh, _ = sw.sweep(config, tmp_path / "fresh", workers=1, progress=False)
    assert resumed == fresh


def test_finished_sweep_rerun_computes_nothing(reference, monkeypatch):
    summary, out = reference
    before = sw.checkpoint_path(out, SMALL.seed).read_bytes()
    sw.code_fingerprint()  # cached before run_chunk is replaced (it hashes run_chunk's source)

    def boom(task):
        raise AssertionError("a finished chunk was recomputed")
    monkeypatch.setattr(sw, "run_chunk", boom)
    t0 = time.perf_counter()
    again, run = sw.sweep(SMALL, out, workers=2, progress=False)
    assert time.perf_counter() - t0 < 2.0
    assert (run.computed_chunks, run.reused_chunks) == (0, CHUNKS)
    assert again == summary
    assert sw.checkpoint_path(out, SMALL.seed).read_bytes() == before


def test_fewer_conventions_reuse_and_more_conventions_extend_the_checkpoint(reference, tmp_path):
    summary, _ = reference
    edges_only = sw.SweepConfig(samples=45, seed=7, sizes=(3, 5, 8), chunk_size=10, starts=("edges",),
                                roll_sets=("exact",))
    sw.sweep(edges_only, tmp_path, workers=1, progress=False)
    full, run = sw.sweep(SMALL, tmp_path, workers=1, progress=False)  # adds the missing conventions
    assert run.computed_chunks == CHUNKS
    assert full == summary
    again, run = sw.sweep(edges_only, tmp_path, workers=1, progress=False)
    assert run.computed_chunks == 0


def test_checkpoint_of_other_planner_code_is_set_aside_and_recomputed(reference, tmp_path):
    summary, _ = reference
    sw.run_sweep(SMALL, tmp_path, workers=1, progress=False, limit=2)
    path = sw.checkpoint_path(tmp_path, SMALL.seed)
    lines = path.read_text().splitlines()
    header = json.loads(lines[0])
    header["code"] = "0" * 16  # as if the planner had changed since
    path.write_text("\n".join([json.dumps(header)] + lines[1:]) + "\n")
    again, run = sw.sweep(SMALL, tmp_path, workers=1, progress=False)
    assert run.computed_chunks == CHUNKS and run.notes and "other planner code" in run.notes[0]
    assert again == summary
    assert path.with_name(path.name + ".stale").exists()


def test_record_from_other_code_is_refused(tmp_path):
    ckpt = sw.Checkpoint(tmp_path / "c.jsonl", seed=1, chunk_size=10)
    rec = sw.run_chunk((1, 3, 0, 2, ("edges/exact",)))
    rec["code"] = "f" * 16  # a Dask worker with another version installed
    with pytest.raises(SqueezeRollError, match="other squeezeroll code"):
        ckpt.append(rec)
    assert len((tmp_path / "c.jsonl").read_text().splitlines()) == 1  # nothing appended


def test_checkpoint_of_another_chunk_size_is_refused(reference, tmp_path):
    sw.run_sweep(SMALL, tmp_path, workers=1, progress=False, limit=1)
    other = sw.SweepConfig(samples=45, seed=7, sizes=(3, 5, 8), chunk_size=20)
    with pytest.raises(SqueezeRollError, match="chunk size 10"):
        sw.run_sweep(other, tmp_path, workers=1, progress=False)


@pytest.mark.slow  # starts a Dask cluster: CI runs it
def test_local_dask_cluster_gives_the_same_sweep(reference, tmp_path):
    distributed = pytest.importorskip("dask.distributed")
    summary, _ = reference
    # Workers are threads of this process, talking TCP on localhost only.
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False, protocol="tcp",
                                  host="127.0.0.1", dashboard_address=None) as cluster:
        assert cluster.scheduler_address.startswith("tcp://127.0.0.1:")
        dask_summary, run = sw.sweep(SMALL, tmp_path, scheduler=cluster.scheduler_address, progress=False)
    assert run.computed_chunks == CHUNKS
    assert dask_summary == summary


def test_summary_counts_and_cdfs(reference):
    summary, out = reference
    assert _fig7(out) == summary
    assert summary["samples"] == 45 and summary["seed"] == 7
    for c in summary["curves"]:
        assert sum(c["counts"]) + c["unreachable"] == 45
        assert np.all(np.diff(c["cdf"]) >= 0) and c["cdf"][-1] == pytest.approx(1.0)
    by = {(c["n"], c["start"], c["roll_set"]): c for c in summary["curves"]}
    for n in SMALL.sizes:
        for roll_set in SMALL.roll_sets:
            # Start edges may begin with the grasp squeeze too, so it is never longer; and any plan
            # from the edges start gives one from an unknown start with the squeeze in front.
            e, a = by[(n, "edges", roll_set)], by[(n, "any", roll_set)]
            assert e["mean"] <= a["mean"] <= e["mean"] + 1
    csv_rows = (out / "fig7.csv").read_text().splitlines()
    assert csv_rows[0] == "n,plan,start,roll_set,operations,count,cdf"
    assert len(csv_rows) > len(summary["curves"])


# --------------------------------------------------------------------------- CLI
def _cli(argv, capsys):
    try:
        code = cli_main(argv)
    except SystemExit as exc:  # argparse errors
        code = exc.code
    captured = capsys.readouterr()
    return code, captured.out, captured.err


@pytest.mark.parametrize("argv, match", [
    (["random-part", "2"], "N must be an integer from 3 to 1000; given '2'"),
    (["figure7", "--samples", "0"], "--samples must be an integer from 1 to 1000000; given '0'"),
    (["figure7", "--sizes", "9-4"], "--sizes must be a range"),
    (["figure7", "--sizes", "2-5"], "--sizes must be a range"),
    (["figure7", "--sizes", "3,x"], "--sizes must be a range"),
    (["figure7", "--start", "sometimes"], "--start must be a comma-separated list"),
    (["figure7", "--rolls", "exact,guess"], "--rolls must be a comma-separated list"),
    (["figure7", "--workers", "0"], "--workers must be an integer from 1 to 256; given '0'"),
    (["figure7", "--scheduler", "localhost"], "--scheduler must be a Dask scheduler address"),
    (["figures", "--samples", "-5"], "--samples must be an integer from 1 to 1000000; given '-5'"),
])
def test_bad_arguments_exit_2_with_one_line(argv, match, capsys):
    code, out, err = _cli(argv, capsys)
    assert code == 2
    assert len(err.strip().splitlines()) == 1 and match in err


def test_unwritable_output_folder_exits_2_and_writes_nothing(tmp_path, capsys):
    blocker = tmp_path / "a-file"
    blocker.write_text("not a folder")
    code, out, err = _cli(["figure7", "--samples", "2", "--sizes", "3", "-q", "-o", str(blocker / "sub")], capsys)
    assert code == 2 and len(err.strip().splitlines()) == 1 and "cannot write to the output folder" in err
    code, out, err = _cli(["figure7", "--samples", "2", "--sizes", "3", "-q", "-o", str(blocker)], capsys)
    assert code == 2 and "is a file" in err
    code, out, err = _cli(["random-part", "5", "-o", str(blocker / "p.json")], capsys)
    assert code == 2 and len(err.strip().splitlines()) == 1
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a-file"]


def test_random_part_command_writes_a_loadable_part(tmp_path, capsys):
    from squeezeroll.models.formats.part_files import load_part
    path = tmp_path / "p.json"
    code, out, _ = _cli(["random-part", "5", "--seed", "2002", "--index", "64", "--scale", "10", "-o", str(path)],
                        capsys)
    assert code == 0
    part = load_part(path)
    assert part.units == "um"
    assert np.allclose(part.hull, 10 * sw.random_hull(5, 2002, 64))
    code, out, _ = _cli(["random-part", "4", "--seed", "1"], capsys)  # no -o: printed
    assert code == 0 and json.loads(out)["vertices"] == random_polygon(4, 1, 0).tolist()


def test_figure7_command_writes_its_outputs(tmp_path, capsys):
    code, out, err = _cli(["figure7", "--samples", "12", "--sizes", "3-4", "--start", "edges", "--workers", "1",
                           "-q", "-o", str(tmp_path)], capsys)
    assert code == 0, err
    for name in ("fig7.json", "fig7.csv", "fig7.png", "fig7_linear.png"):
        assert (tmp_path / name).stat().st_size > 0
    data = _fig7(tmp_path)
    assert [(c["n"], c["start"]) for c in data["curves"]] == [(3, "edges"), (3, "edges"), (4, "edges"), (4, "edges")]
    assert "parts/s" in out or "computed" in out
