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
