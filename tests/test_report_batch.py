"""Batch reports (reports/batch.py, ``squeezeroll report --batch``): every bundled part, a DXF, a bad
file; the index page and CSV; a re-run skips what is unchanged."""
import csv
import io
import json
import shutil
from importlib import resources
from pathlib import Path

import pytest

from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.reports.batch import report_names, run_batch
from squeezeroll.trajectories.pipeline import PipelineConfig
from squeezeroll.tools.cli import main

PARTS = Path(str(resources.files("squeezeroll.models").joinpath("parts")))
BUNDLED = sorted(p.name for p in PARTS.glob("*.json"))


@pytest.fixture(scope="module")
def batch(tmp_path_factory):
    """A folder with every bundled part, the trapezoid as DXF, a broken file and a non-part file,
    reported once through the command line."""
    import ezdxf
    root = tmp_path_factory.mktemp("batch")
    src = root / "parts"
    src.mkdir()
    for name in BUNDLED:
        shutil.copy(PARTS / name, src / name)
    doc = ezdxf.new("R2010", units=13)  # micrometres
    doc.modelspace().add_lwpolyline([(0, 0), (5, 0), (4, 2), (0.5, 2.5)], close=True)
    doc.saveas(src / "trapezoid.dxf")
    (src / "broken.json").write_text('{"units": "um", "vertices": [[0, 0], [1, 1]')
    (src / "README.txt").write_text("not a part")
    out = root / "reports"
    import contextlib
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        status = main(["report", "--batch", str(src), "-o", str(out), "--json", "-q"])
    return src, out, status, json.loads(buf.getvalue())


@pytest.mark.slow  # over a second of Drake or a whole pipeline: CI runs it (README)
def test_batch_reports_every_part_and_the_bad_one_in_its_row(batch):
    src, out, status, d = batch
    rows = {r["file"]: r for r in d["rows"]}
    assert set(rows) == set(BUNDLED) | {"trapezoid.dxf", "broken.json"}  # README.txt is not a part file
    assert status == 2 and d["exit_status"] == 2  # a bad part file is bad input; the others are reported
    assert rows["broken.json"]["status"] == "error" and "broken.json: not valid JSON" in rows["broken.json"]["error"]
    for name, r in rows.items():
        if name != "broken.json":
            assert r["status"] == "ok" and (out / r["report"]).is_file(), name
    # The DXF and the JSON trapezoid are the same part: same states, plan and friction.
    a, b = rows["trapezoid.json"], rows["trapezoid.dxf"]
    assert (a["states"], a["plan"]) == (b["states"], b["plan"])
    assert a["mu_min"] == pytest.approx(13 / 9, abs=1e-6) and b["mu_min"] == pytest.approx(a["mu_min"], abs=1e-9)
    assert rows["pentagon_fig6.json"]["states"] == 10


@pytest.mark.slow  # over a second of Drake or a whole pipeline: CI runs it (README)
def test_batch_index_and_csv(batch):
    src, out, status, d = batch
    table = list(csv.DictReader(io.StringIO((out / "index.csv").read_text())))
    assert [r["file"] for r in table] == [r["file"] for r in d["rows"]]
    rect = next(r for r in table if r["file"] == "rectangle.json")
    assert rect["states"] == "4" and float(rect["mu_min"]) == pytest.approx(3.0, abs=1e-6)
    # The 3 x 1 rectangle's one roll starts with cot(atan(1/3)) = 3 from its long edge, at any margin.
    assert float(rect["mu_at_1pct_margin"]) == pytest.approx(3.0, abs=1e-6)
    html = (out / "index.html").read_text()
    assert "friction at 1 % X_rev margin" in html
    for r in d["rows"]:
        assert r["file"] in html
        if r["report"]:
            assert f"href='{r['report']}'" in html
    assert "not valid JSON" in html


@pytest.mark.slow  # over a second of Drake or a whole pipeline: CI runs it (README)
def test_batch_rerun_skips_unchanged_and_redoes_changed(batch, tmp_path):
    src, out, status, d = batch
    work = tmp_path / "reports"
    shutil.copytree(out, work)
    config = PipelineConfig()
    again = run_batch(src, work, config, progress=False)
    assert again.computed == 0 and again.reused == len(d["rows"])
    before = (work / "pentagon_fig6" / "report.json").stat().st_mtime_ns
    rect = json.loads((src / "rectangle.json").read_text())
    rect["thickness"] = 7
    changed = tmp_path / "parts"
    shutil.copytree(src, changed)
    (changed / "rectangle.json").write_text(json.dumps(rect))
    (changed / "triangle.json").unlink()
    third = run_batch(changed, work, config, progress=False)
    assert third.computed == 1 and third.reused == len(d["rows"]) - 2
    assert "triangle.json" not in {r["file"] for r in third.rows}
    assert (work / "pentagon_fig6" / "report.json").stat().st_mtime_ns == before
    report = json.loads((work / "rectangle" / "report.json").read_text())
    assert report["part"]["thickness"] == 7


@pytest.mark.slow  # over a second of Drake or a whole pipeline: CI runs it (README)
def test_batch_options_are_part_of_the_resume_key(batch, tmp_path, monkeypatch):
    # Count the reports made (a stub that fails at once keeps this fast): same options reuse
    # every row, other options redo every part.
    import squeezeroll.reports.report as report
    made = []

    def stub(path, out_dir, config, **kw):
        made.append(Path(path).name)
        raise SqueezeRollError(f"{path}: stub")
    monkeypatch.setattr(report, "make_report", stub)
    src = batch[0]
    n = len(batch[3]["rows"])
    first = run_batch(src, tmp_path / "r", PipelineConfig(mu_available=1.0), progress=False)
    assert first.computed == n and len(made) == n and len(first.errors) == n
    assert run_batch(src, tmp_path / "r", PipelineConfig(mu_available=1.0), progress=False).reused == n
    assert run_batch(src, tmp_path / "r", PipelineConfig(mu_available=2.0), progress=False).computed == n
    assert len(made) == 2 * n


def test_batch_refuses_its_own_folder_and_empty_folders(tmp_path):
    (tmp_path / "a.json").write_text("{}")
    with pytest.raises(SqueezeRollError, match=r"is the folder of the part files"):
        run_batch(tmp_path, tmp_path, PipelineConfig(), progress=False)
    empty = tmp_path / "empty"
    empty.mkdir()
    with pytest.raises(SqueezeRollError, match=r"empty: no part files"):
        run_batch(empty, tmp_path / "out", PipelineConfig(), progress=False)
    with pytest.raises(SqueezeRollError, match=r"nowhere: no such folder"):
        run_batch(tmp_path / "nowhere", tmp_path / "out", PipelineConfig(), progress=False)


def test_report_names_disambiguate_stems():
    files = [Path("a.json"), Path("a.dxf"), Path("b.svg")]
    assert report_names(files) == {"a.json": "a-json", "a.dxf": "a-dxf", "b.svg": "b"}


# --------------------------------------------------------------------------- in parallel
def _random_parts_folder(root):
    """Two random 80 um parts (the 6-gon 3 of seed 0 has two states: its plan is the grasp squeeze
    alone) and a broken part file."""
    from squeezeroll.models import random_polygon
    src = root / "parts"
    src.mkdir()
    for n, index in ((6, 3), (8, 0)):
        (src / f"r{n}-{index}.json").write_text(json.dumps(
            {"name": f"r{n}-{index}", "units": "um", "vertices": (80 * random_polygon(n, 0, index)).tolist()}))
    (src / "broken.json").write_text('{"units": "um", "vertices": [[0, 0], [1, 1]')
    return src


def _rows_without_timings(res):
    return [{k: v for k, v in r.items() if k not in ("time_s", "cpu_s")} for r in res.rows]


@pytest.mark.slow  # starts a Dask cluster: CI runs it
def test_batch_on_a_local_dask_cluster_gives_the_rows_of_the_sequential_batch(tmp_path):
    distributed = pytest.importorskip("dask.distributed")
    src = _random_parts_folder(tmp_path)
    config = PipelineConfig(mu_available=1.0)
    # No figures: the rows do not depend on them, and in-process workers are threads that would
    # share matplotlib's global style.
    seq = run_batch(src, tmp_path / "seq", config, progress=False, figures=())
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False, protocol="tcp",
                                  host="127.0.0.1", dashboard_address=None) as cluster:
        par = run_batch(src, tmp_path / "dask", config, progress=False, figures=(),
                        scheduler=cluster.scheduler_address)
    assert _rows_without_timings(par) == _rows_without_timings(seq)
    assert [r["status"] for r in par.rows] == ["error", "ok", "ok"]  # broken.json: a failed row, not a failed run
    assert par.rows[1]["plan"] == "s" and par.rows[1]["states"] == 2
    assert all(r["figures_skipped"] == ",".join(report_figures_names()) for r in par.rows[1:])
    state = json.loads((tmp_path / "dask" / "batch.json").read_text())["parts"]
    assert {k: v["row"]["status"] for k, v in state.items()} == {"broken.json": "error", "r6-3.json": "ok",
                                                                 "r8-0.json": "ok"}
    again = run_batch(src, tmp_path / "dask", config, progress=False, figures=(), workers=2)
    assert again.computed == 0 and again.reused == 3  # resumed: nothing to do


def report_figures_names():
    from squeezeroll.reports.report import FIGURES
    return FIGURES


@pytest.mark.slow  # two forked worker processes import the pipeline: CI runs it
def test_batch_on_local_processes_gives_the_rows_of_the_sequential_batch(tmp_path):
    src = _random_parts_folder(tmp_path)
    seq = run_batch(src, tmp_path / "seq", PipelineConfig(), progress=False, figures=("part", "plan"))
    par = run_batch(src, tmp_path / "par", PipelineConfig(), progress=False, figures=("part", "plan"), workers=2)
    assert _rows_without_timings(par) == _rows_without_timings(seq)
    assert sorted(p.name for p in (tmp_path / "par" / "r8-0" / "figures").iterdir()) == ["part.png", "plan.png"]


def test_batch_passes_the_figures_to_each_report_and_keys_its_resume_on_them(tmp_path, monkeypatch):
    import squeezeroll.reports.report as report
    seen = []

    def stub(path, out_dir, config, *, figures, **kw):
        seen.append(figures)
        raise SqueezeRollError(f"{path}: stub")
    monkeypatch.setattr(report, "make_report", stub)
    src = _random_parts_folder(tmp_path)
    with pytest.raises(SqueezeRollError, match=r"figures must be names from part, .*; given nope"):
        run_batch(src, tmp_path / "out", PipelineConfig(), progress=False, figures=("nope",))
    res = run_batch(src, tmp_path / "out", PipelineConfig(), progress=False, figures=("plan",))
    assert seen == [("plan",)] * 3  # one call per part file, the broken one too
    assert json.loads((tmp_path / "out" / "batch.json").read_text())["parts"]["r6-3.json"]["config"]["figures"] \
        == ["plan"]
    assert len(res.errors) == 3 and "figures drawn: plan" in (tmp_path / "out" / "index.html").read_text()
    assert run_batch(src, tmp_path / "out", PipelineConfig(), progress=False, figures=("plan",)).reused == 3
    assert run_batch(src, tmp_path / "out", PipelineConfig(), progress=False).computed == 3  # other figures


@pytest.mark.parametrize("argv, match", [
    (["report", "p.json", "--workers", "2", "-o", "x"], "give them with --batch FOLDER"),
    (["report", "--batch", "d", "--scheduler", "localhost", "-o", "x"], "--scheduler must be a Dask scheduler"),
    (["report", "--batch", "d", "--workers", "0", "-o", "x"], "--workers must be an integer from 1 to 256"),
    (["report", "p.json", "--figures", "part,nope", "-o", "x"], "--figures must be all, none or a comma"),
])
def test_cli_parallel_and_figure_options_are_checked(argv, match, capsys):
    try:
        code = main(argv)
    except SystemExit as exc:
        code = exc.code
    err = capsys.readouterr().err
    assert code == 2 and match in err and len(err.strip().splitlines()) == 1, err


def test_a_folder_lists_gzip_compressed_layouts_by_their_whole_extension(tmp_path):
    # chip.gds.gz is a GDSII layout (models/formats/part_files.format_extension), not a '.gz' file.
    import gzip

    import gdstk

    from squeezeroll.reports.batch import part_files
    lib = gdstk.Library(unit=1e-6, precision=1e-9)
    lib.new_cell("PART").add(gdstk.Polygon([(0, 0), (4, 0), (3, 2), (0, 1)]))
    lib.write_gds(tmp_path / "plain.gds")
    (tmp_path / "chip.gds.gz").write_bytes(gzip.compress((tmp_path / "plain.gds").read_bytes()))
    (tmp_path / "notes.txt.gz").write_bytes(gzip.compress(b"not a part"))
    assert [p.name for p in part_files(tmp_path)] == ["chip.gds.gz", "plain.gds"]


def _failing_reports(monkeypatch):
    """make_report replaced by one that fails at once (the batch's own bookkeeping is under test)."""
    import squeezeroll.reports.report as report

    def stub(path, out_dir, config, **kw):
        raise SqueezeRollError(f"{path}: stub")
    monkeypatch.setattr(report, "make_report", stub)


def test_a_batch_folder_in_use_is_refused_and_a_dead_runs_lock_is_taken_over(tmp_path, monkeypatch):
    import subprocess
    import sys
    from squeezeroll.reports.batch import LOCK_NAME
    _failing_reports(monkeypatch)
    src, out = _random_parts_folder(tmp_path), tmp_path / "out"
    out.mkdir()
    live = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(60)"])
    try:
        (out / LOCK_NAME).write_text(json.dumps({"pid": live.pid, "host": __import__("socket").gethostname(),
                                                 "options": {"mu_available": 0.5}}))
        with pytest.raises(SqueezeRollError, match=rf"out: in use by another batch run \(pid {live.pid} on .*"
                                                   r"\"mu_available\": 0\.5.*lock .*batch\.lock\)"):
            run_batch(src, out, PipelineConfig(), progress=False)
        assert not (out / "batch.json").exists()  # refused before anything was written
    finally:
        live.kill()
        live.wait()
    res = run_batch(src, out, PipelineConfig(), progress=False)  # the holder is dead now
    assert any(f"took over the lock of batch run pid {live.pid}" in n for n in res.notes)
    assert not (out / LOCK_NAME).exists() and len(res.rows) == 3


def test_a_killed_runs_temporary_files_are_removed(tmp_path, monkeypatch):
    _failing_reports(monkeypatch)
    src, out = _random_parts_folder(tmp_path), tmp_path / "out"
    run_batch(src, out, PipelineConfig(), progress=False)
    (out / ".batch.json.x1y2.tmp").write_text("{")
    (out / ".r8-0.tmp" / "figures").mkdir(parents=True)
    res = run_batch(src, out, PipelineConfig(), progress=False)
    assert not list(out.glob(".*.tmp")) and any("removed 2 temporary file(s)" in n for n in res.notes)


def test_the_report_folder_is_said_to_be_created_in_the_help(capsys):
    with pytest.raises(SystemExit):
        main(["report", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert "report folder, created (with its parents) if missing" in text and "locked while a batch runs" in text


# ------------------------------------------------------------------ killed at every write, then resumed
KILL = Path(__file__).with_name("kill_at_rename.py")
#: Two runs' options: the folder holds a complete run of A when B is killed in it.
OPTIONS_A, OPTIONS_B = ["--mu", "0.5"], ["--mu", "1"]


def _batch_argv(src, out, options):
    return ["report", "--batch", str(src), "--figures", "none", "-q", *options, "-o", str(out)]


def _normalised(path):
    """A report file's content without its timings (bytes for the deterministic files)."""
    import re
    data = path.read_bytes()
    if path.suffix == ".json":
        def drop(v):
            if isinstance(v, dict):
                return {k: drop(x) for k, x in v.items() if k not in ("time_s", "cpu_s")}
            return [drop(x) for x in v] if isinstance(v, list) else v
        return drop(json.loads(data))
    if path.suffix == ".csv" and path.name == "index.csv":
        rows = list(csv.DictReader(io.StringIO(data.decode())))
        return [{k: v for k, v in r.items() if k not in ("time_s", "cpu_s")} for r in rows]
    if path.suffix == ".html":
        return re.sub(rb"Made in [0-9.]+ s", b"Made in T s", data)
    return data


def _folder_contents(root):
    return {p.relative_to(root).as_posix(): _normalised(p) for p in sorted(root.rglob("*")) if p.is_file()}


@pytest.mark.slow  # a report per kill point and two resumes: about two minutes
def test_a_batch_killed_at_every_write_resumes_to_the_uninterrupted_run(tmp_path):
    import subprocess
    import sys
    src = tmp_path / "wafer"
    src.mkdir()
    shutil.copy(PARTS / "rectangle.json", src / "rectangle.json")
    full = {}
    for tag, options in (("A", OPTIONS_A), ("B", OPTIONS_B)):
        assert main(_batch_argv(src, tmp_path / tag, options)) in (0, 1)
        full[tag] = _folder_contents(tmp_path / tag)
    assert full["A"]["rectangle/certificate.json"] != full["B"]["rectangle/certificate.json"]
    # B over a complete A: how many renames an uninterrupted run makes.
    shutil.copytree(tmp_path / "A", tmp_path / "count")
    run = subprocess.run([sys.executable, str(KILL), "0", *_batch_argv(src, tmp_path / "count", OPTIONS_B)],
                         capture_output=True, text=True)
    renames = int(run.stderr.strip().splitlines()[-1].split(": ")[1])
    assert renames >= 10 and _folder_contents(tmp_path / "count") == full["B"]
    for n in range(1, renames + 1):
        killed = tmp_path / f"killed{n}"
        shutil.copytree(tmp_path / "A", killed)
        run = subprocess.run([sys.executable, str(KILL), str(n), *_batch_argv(src, killed, OPTIONS_B)],
                             capture_output=True, text=True)
        assert run.returncode == -9, (n, run.stderr[-500:])
        shutil.copytree(killed, tmp_path / f"other{n}")
        for folder, tag, options in ((killed, "A", OPTIONS_A), (tmp_path / f"other{n}", "B", OPTIONS_B)):
            assert main(_batch_argv(src, folder, options)) in (0, 1)  # resumes: the lock was a dead run's
            assert _folder_contents(folder) == full[tag], (n, tag)
        shutil.rmtree(killed)
        shutil.rmtree(tmp_path / f"other{n}")
