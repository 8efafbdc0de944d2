"""Part reports (reports/report.py, report_figures.py, report_html.py, report_simulation.py) and the
``report`` / ``demo`` commands.

Truth (docs/conventions.md, worked examples): the trapezoid [[0,0],[5,0],[4,2],[0.5,2.5]] has four
states, X_rev = 26.642223, and with start any a minimum friction coefficient of 13/9; its
shortest plan (grasp squeeze and one roll) therefore needs at least 13/9 > 1.
"""
import json
import re
import shutil
from html.parser import HTMLParser
from importlib import resources
from pathlib import Path

import pytest

from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.reports import report_figures
from squeezeroll.reports.report import make_report
from squeezeroll.trajectories.pipeline import PipelineConfig
from squeezeroll.reports.report_simulation import simulation_data
from squeezeroll.tools.cli import main

TOL_MU = 1e-6
TOL_LEN = 1e-6
PARTS = resources.files("squeezeroll.models").joinpath("parts")
TRAPEZOID = str(PARTS.joinpath("trapezoid.json"))
RECTANGLE = str(PARTS.joinpath("rectangle.json"))


def fake_simulator(plan, mech, *, meshcat_html, mu=None):
    """Stands in for the Drake simulation (the real one runs in test_report_simulates_for_real):
    one row per start and a replay page."""
    Path(meshcat_html).write_text("<!DOCTYPE html><html><body><p>replay</p></body></html>")
    return {"ok": True, "mu": mu, "mu_source": "given" if mu is not None else "1.25 x the need",
            "per_start": [{"start": i, "final_state": 0, "ok": True} for i in range(3)]}


@pytest.fixture(scope="module")
def trapezoid(tmp_path_factory):
    out = tmp_path_factory.mktemp("report") / "trapezoid"
    rep = make_report(TRAPEZOID, out, PipelineConfig(mu_available=1.5, simulate=True),
                      simulate=fake_simulator)
    return rep


class Links(HTMLParser):
    def __init__(self):
        super().__init__()
        self.urls = []

    def handle_starttag(self, tag, attrs):
        for k, v in attrs:
            if k in ("src", "href") and v:
                self.urls.append(v)


def test_report_writes_every_file(trapezoid):
    out = trapezoid.out_dir
    for name in ("index.html", "report.json", "plan.json", "certificate.json", "least_friction_plan.json",
                 "part/trapezoid.json", "simulation/replay.html"):
        assert (out / name).is_file(), name
    for fig in trapezoid.data["figures"].values():
        assert (out / fig).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert not list(out.rglob(".*.tmp"))  # atomic writes leave no temporary files


def test_report_numbers_match_the_worked_example(trapezoid):
    d = json.loads((trapezoid.out_dir / "report.json").read_text())
    assert d["schema"] == "squeezeroll.report/1"
    assert len(d["mechanics"]["states"]) == 4
    assert d["mechanics"]["X_rev"] == pytest.approx(26.642223, abs=TOL_LEN)
    assert d["friction"]["mu_min"] == pytest.approx(13 / 9, abs=TOL_MU)
    # The plan's need is the largest per-state need in the certificate, at least the part's minimum.
    need = max(e["mu_required"] for r in d["certificate"]["rolls"] for e in r["per_state"])
    assert d["friction"]["mu_required"] == pytest.approx(need, abs=TOL_MU)
    assert d["friction"]["mu_required"] >= 13 / 9 - TOL_MU
    assert d["verdict"]["certified"] is True  # 1.5 > 13/9 and the replay holds
    assert d["plan"]["length"] == 2 and d["plan"]["start"] == "any"
    assert d["part"]["units"] == "um" and len(d["part"]["edges"]) == 4
    s0 = d["mechanics"]["states"][0]  # thresholds from the state at 0: 6.271602, 8.821112, ... and -4.5, ...
    assert s0["thresholds_positive"][:2] == pytest.approx([6.271602, 8.821112], abs=TOL_LEN)
    assert s0["thresholds_negative"][0] == pytest.approx(-4.5, abs=TOL_LEN)


def test_report_page_is_self_contained(trapezoid):
    out = trapezoid.out_dir
    text = (out / "index.html").read_text()
    parser = Links()
    parser.feed(text)
    assert parser.urls
    for url in parser.urls:
        assert not re.match(r"^[a-z][a-z0-9+.-]*:", url, re.I) and not url.startswith("//"), url  # relative only
        if url.startswith("#"):
            continue
        target = (out / url).resolve()
        assert target.is_relative_to(out.resolve()) and target.exists(), url
    assert "<script" not in text.lower() and "@import" not in text


def test_report_page_shows_the_verdict_and_numbers(trapezoid):
    text = (trapezoid.out_dir / "index.html").read_text()
    assert "CERTIFIED" in text and "NOT CERTIFIED" not in text
    assert "1.444" in text             # the part's minimum friction coefficient, 13/9, to the page's precision
    assert "x (um)" in text            # units on the tables
    # the jaws' mu reaches the simulator, and the page says so in words, not the simulator's module path
    assert "Simulated in Drake from 3 starts at the jaws&#x27; mu = 1.5" in text and "fake_simulator" not in text
    assert "simulation/replay.html" in text
    assert "None" not in re.sub(r"<[^>]+>", "", text)


def beam_report(tmp_path, **config):
    """A 200 x 10 um beam: rolled from a long edge it needs cot(atan(10 / 200)) = 20."""
    part = tmp_path / "beam.json"
    part.write_text(json.dumps({"name": "beam", "units": "um", "vertices": [[0, 0], [200, 0], [200, 10], [0, 10]]}))
    return make_report(part, tmp_path / "out", PipelineConfig(**config), figures=())


def test_without_mu_the_report_is_not_certified_and_says_what_the_plan_needs(tmp_path):
    rep = beam_report(tmp_path)
    v = rep.data["verdict"]
    assert rep.data["friction"]["mu_required"] == pytest.approx(20.0, rel=1e-6)
    assert v["status"] == "friction not judged" and v["certified"] is False and not rep.ok
    assert v["headline"][0] == ("FRICTION NOT JUDGED: orients, records proven; needs mu >= 20 (implausible above "
                                "about 1 for silicon on silicon); friction not judged (give --mu)")
    assert any(line.startswith("not simulated (give --simulate)") for line in v["headline"])
    html = rep.html.read_text()
    assert "verdict ok" not in html and ">CERTIFIED<" not in html and ">FRICTION NOT JUDGED<" in html


def test_with_too_little_mu_the_headline_names_the_failed_verdict(tmp_path):
    rep = beam_report(tmp_path, mu_available=1.0)
    assert rep.data["verdict"]["status"] == "not certified"
    assert rep.data["verdict"]["headline"][0].startswith("NOT CERTIFIED: orients, records proven; FAILS: friction; "
                                                         "needs mu >= 20")


@pytest.mark.slow  # over a second of Drake or a whole pipeline: CI runs it (README)
def test_the_headline_points_to_the_least_friction_plan_and_a_shallow_well(tmp_path):
    # The Fig. 6 pentagon's shortest plan needs 0.5617, its least-friction plan 0.4767 (reports/benchmarks.md),
    # and it relies on state 7's well, 0.0011 um deep: 0.013 % of the diameter, below 0.1 %.
    rep = make_report(PARTS.joinpath("pentagon_fig6.json"), tmp_path / "out", PipelineConfig(mu_available=0.6),
                      figures=())
    head = rep.data["verdict"]["headline"]
    f = rep.data["friction"]
    assert f["mu_min"] < f["mu_required"] <= 0.6 and head[0].startswith("CERTIFIED: orients, records, friction")
    assert head[1].startswith(f"the least-friction plan {f['least_friction_plan']['paper_notation']} (length 5")
    well = rep.data["certificate"]["wells"]
    assert well["relative_to_diameter"] < 1e-3 and any(line.startswith("relies on a shallow well: state 7")
                                                       for line in head)


def test_report_simulation_rows(trapezoid):
    sim = trapezoid.data["simulation"]
    assert sim["ok"] is True and len(sim["per_start"]) == 3
    assert sim["html"] == "simulation/replay.html"


@pytest.mark.slow
def test_report_simulates_for_real(tmp_path):
    # The real path: report --simulate runs trajectories.run_plan.simulate_plan_all_starts (Drake)
    # and links its meshcat page; the trapezoid's plan is the grasp squeeze and one roll.
    rep = make_report(TRAPEZOID, tmp_path / "real", PipelineConfig(mu_available=1.5, simulate=True))
    sim = rep.data["simulation"]
    assert sim["function"] == "squeezeroll.trajectories.run_plan.simulate_plan_all_starts"
    assert "error" not in sim and sim["ok"] is True and len(sim["per_start"]) == 4  # a start in each state's basin
    assert all(row["final_state"] in rep.data["plan"]["final_states"] for row in sim["per_start"])
    assert sim["html"] == "simulation/replay.html" and (tmp_path / "real" / sim["html"]).stat().st_size > 10000


def test_simulation_failure_is_reported_not_raised(trapezoid, tmp_path):
    from squeezeroll.reports.report_html import render_report

    from squeezeroll.trajectories.pipeline import simulate_run

    def broken(plan, mech, *, meshcat_html, mu=None):
        raise RuntimeError("solver diverged")
    run = simulate_run(None, None, tmp_path / "sim" / "replay.html", simulate=broken)
    assert run.ok is False and run.error == "RuntimeError: solver diverged" and run.html is None
    sim = simulation_data(run, tmp_path)
    assert sim["ok"] is False and sim["error"] == "RuntimeError: solver diverged"
    data = dict(trapezoid.data, simulation=sim)
    html = render_report(data)
    assert "Simulation failed</b>: RuntimeError: solver diverged</p>" in html


def test_report_gives_the_guaranteed_tolerance_and_the_breaking_part(trapezoid):
    # The trapezoid's edge orientation [1, 0] has its upper contact exactly above the end of the
    # flat edge (a vertical contact line, docs/conventions.md): any vertex error can make it a state, so
    # nothing is guaranteed; the report names the marginal state and what holds the bound open.
    t = trapezoid.data["tolerance"]
    assert t["vertex_tolerance_guaranteed"] == 0.0
    assert {(m["edge"], m["jaw"]) for m in t["marginal_states"]} == {(1, 0), (1, 1)}
    assert "0-2" in t["weakest_event"]["text"]
    html = (trapezoid.out_dir / "index.html").read_text()
    assert "guaranteed vertex tolerance (proof" in html and "what holds it open" in html
    assert "marginal state [1, 0]" in html and "guaranteed etch bias" in html and "guaranteed jaw tilt" in html
    b = t["breaking_part"]
    if b is not None:  # the breaking part file is a part the plan does not orient as claimed
        from squeezeroll.models.formats.part_files import load_part
        assert load_part(trapezoid.out_dir / "breaking_part.json").n == 4


def test_bad_part_writes_nothing(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{"units": "um", "vertices": [[0, 0], [1, 0]]}')
    out = tmp_path / "out"
    with pytest.raises(SqueezeRollError, match=r"bad.json: 'vertices' needs at least 3 distinct points; given 2"):
        make_report(str(bad), out)
    assert not out.exists()


def test_report_never_overwrites_its_input(tmp_path):
    src = tmp_path / "report.json"
    shutil.copy(TRAPEZOID, src)
    with pytest.raises(SqueezeRollError, match=r"report.json: is inside the report folder"):
        make_report(str(src), tmp_path)
    assert src.read_text() == Path(TRAPEZOID).read_text()


def test_report_refuses_a_folder_of_other_files(tmp_path):
    (tmp_path / "notes.txt").write_text("mine")
    with pytest.raises(SqueezeRollError, match=r"holds files that are not a report's \(notes.txt\)"):
        make_report(TRAPEZOID, tmp_path)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["notes.txt"]


@pytest.mark.slow  # Drake: one fabricated part from 8 starts, and the whole pipeline (about 50 s)
def test_report_shows_the_yield_beside_the_guarantee_and_replays_the_worst_part(tmp_path):
    # The rectangle's start-edges plan is proven for vertex errors up to 1.06 um (the certificate), so
    # the part drawn from the class of 0.5 um (on its boundary) ends in the nominal final pose from
    # every start in Drake; the page shows the yield in the guarantee's table and the worst replay.
    rep = make_report(RECTANGLE, tmp_path / "fab", PipelineConfig(start="edges", vertex_tolerance=0.5, fabricated=1))
    fab, t = rep.data["fabricated"], rep.data["tolerance"]
    # every judged claim holds; no jaws' mu was given, so the report is not CERTIFIED
    assert t["vertex_tolerance_guaranteed"] > 0.5 and rep.data["verdict"]["status"] == "friction not judged"
    assert (fab["parts"], fab["oriented"], fab["yield"], fab["error"]) == (1, 1, 1.0, None)
    assert fab["class"]["vertex_error"] == 0.5 and fab["per_part"][0]["on_boundary"]
    assert rep.data["verdict"]["fabricated_ok"] is True
    page = rep.html.read_text()
    guarantee = page.index("guaranteed vertex tolerance (proof")
    yield_row = page.index("yield in simulation")
    assert guarantee < yield_row < page.index("<h2 id='simulation'>")  # in the guarantee's table
    assert "1 of 1 parts (100 %) end in the" in page and "href='simulation/fabricated_worst.html'" in page
    replay = (tmp_path / "fab" / fab["html"]).read_text()
    assert fab["html"] == "simulation/fabricated_worst.html" and "fabricated part 1" in replay
    assert "<script" in replay and "src=\"http" not in replay  # a self-contained Meshcat.StaticHtml page


def test_fabricated_parts_need_a_class():
    with pytest.raises(SqueezeRollError, match=r"'fabricated' parts are drawn from the tolerance class"):
        PipelineConfig(fabricated=3)
    with pytest.raises(SqueezeRollError, match=r"'fabricated' must be an integer >= 0; given -1"):
        PipelineConfig(fabricated=-1, vertex_tolerance=0.1)


def test_config_is_validated():
    # The library names the field; the command line refuses a bad --mu before (tools/common.py).
    with pytest.raises(SqueezeRollError, match=r"PipelineConfig: 'mu_available' must be a positive number or null; "
                                               r"given -0.2"):
        PipelineConfig(mu_available=-0.2)
    with pytest.raises(SqueezeRollError, match=r"PipelineConfig: 'start' must be one of any, edges; given 'all'"):
        PipelineConfig(start="all")


def test_plan_drawing_has_a_column_per_operation(tmp_path):
    from squeezeroll.models.mechanics import Mechanics
    from squeezeroll.models.formats.part_files import load_part
    from squeezeroll.planner.plan import make_plan
    part = load_part(TRAPEZOID)
    mech = Mechanics(part.hull)
    for start in ("any", "edges"):
        plan = make_plan(part, start=start, mech=mech)
        drawn = report_figures.plot_plan(part, mech, plan, tmp_path / f"{start}.png", title="t")
        assert (tmp_path / f"{start}.png").stat().st_size > 1000
        # start any: the states after the grasp squeeze, then one column per roll
        assert drawn["columns"] == (1 + plan.length if start == "edges" else plan.length)
        # start edges: a column for every edge orientation (8) then one per operation.
        assert drawn["rows"] == (8 if start == "edges" else 4)


# ------------------------------------------------------------------------------ command line
@pytest.mark.slow
def test_cli_report_negative_verdict_and_json(tmp_path, capsys):
    out = tmp_path / "rect"
    status = main(["report", RECTANGLE, "--mu", "1.0", "-o", str(out), "--json"])
    d = json.loads(capsys.readouterr().out)
    # The 30 x 10 rectangle rolled from its long edge needs cot(atan(10/30)) = 3 > 1: not certified.
    assert status == 1 and d["exit_status"] == 1 and d["certified"] is False
    assert d["mu_required"] == pytest.approx(3.0, abs=TOL_MU)
    assert any("needs mu = 3 > 1" in r for r in d["reasons"])
    assert Path(d["html"]).is_file()


def test_cli_bad_input_is_one_line_and_status_2(tmp_path, capsys):
    assert main(["report", str(tmp_path / "missing.json"), "-o", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err[-1].endswith("missing.json: no such file.") and "Traceback" not in "".join(err)
    assert main(["report", "-o", str(tmp_path / "o")]) == 2
    assert "give either a part file or --batch" in capsys.readouterr().err
    with pytest.raises(SystemExit) as exc:
        main(["report", TRAPEZOID, "--mu", "-1", "-o", str(tmp_path / "o")])
    assert exc.value.code == 2


def test_cli_help_has_examples(capsys):
    for cmd in ("report", "demo"):
        with pytest.raises(SystemExit) as exc:
            main([cmd, "--help"])
        assert exc.value.code == 0
        assert "Example" in capsys.readouterr().out


@pytest.mark.slow  # over a second of Drake or a whole pipeline: CI runs it (README)
def test_demo(tmp_path, capsys):
    out = tmp_path / "demo"
    status = main(["demo", "-o", str(out), "-q", "--no-simulate"])
    lines = capsys.readouterr().out.strip().splitlines()
    assert status == 0
    assert Path(lines[-1]) == (out / "index.html").resolve() and Path(lines[-1]).is_file()
    d = json.loads((out / "report.json").read_text())
    assert d["part"]["name"] == "pentagon_fig6" and len(d["mechanics"]["states"]) == 10
    assert d["verdict"]["certified"] and d["tolerance"]["checked"]["verdict"] == "proven"
    assert d["tolerance"]["checked"]["vertex_error"] <= d["tolerance"]["vertex_tolerance_guaranteed"]
    # The demo's class is planned for (planner/class_plan.py), and the report says so.
    assert d["plan"]["tolerance_class"]["vertex_error"] == d["tolerance"]["checked"]["vertex_error"]
    assert "the shortest proven for the class asked" in (out / "index.html").read_text()


def test_report_has_the_friction_curve_chart_table_and_csv(trapezoid):
    out, data = trapezoid.out_dir, trapezoid.data
    curve = data["friction"]["curve"]
    rows = (out / "friction_curve.csv").read_text().splitlines()
    assert len(rows) == len(curve["curve"]) + 1
    assert (out / data["figures"]["friction_curve"]).is_file()
    # The trapezoid's least friction falls to 13/9 (docs/conventions.md) as the margin falls to the resolution.
    assert curve["curve"][-1]["mu_min_lo"] == pytest.approx(13 / 9, rel=TOL_MU)
    html = (out / "index.html").read_text()
    assert "Friction against jaw accuracy" in html and "friction_curve.csv" in html
    # The batch column: the least friction at a 1 % X_rev margin is the curve's value there.
    x_rev = data["mechanics"]["X_rev"]
    step = min((s for s in curve["curve"] if s["margin"] >= 0.01 * x_rev), key=lambda s: s["margin"])
    assert data["friction"]["mu_at_1pct_margin"] == step["mu_min"]


def test_report_says_the_independent_checker_verified_the_certificate(trapezoid):
    # mu 1.5 >= 13/9, the trapezoid's need: certified, and re-verified from the hull alone.
    assert trapezoid.data["verdict"]["certified"] and trapezoid.data["checker"]["verified"]
    text = (trapezoid.out_dir / "index.html").read_text()
    assert "VERIFIED by the independent checker" in text
    # One row per claim the checker decided (VERIFIED) and per claim it names as not checked.
    claims = [line.strip(" -") for line in trapezoid.data["checker"]["lines"][1:]]
    unchecked = [c for c in claims if c.startswith("not checked: ")]
    trusted = [c for c in claims if c.startswith("trusted: ")]
    assert len(claims) >= 5 and unchecked and trusted  # (the tolerances' maximality is certify's own)
    assert text.count(">VERIFIED</td>") == len(claims) - len(unchecked) - len(trusted)
    assert text.count(">not checked</td>") == len(unchecked)
    assert text.count(">trusted</td>") == len(trusted)


# --------------------------------------------------------------------------- every plan length
def _part_file(tmp_path, name, vertices):
    path = tmp_path / f"{name}.json"
    path.write_text(json.dumps({"name": name, "units": "um", "vertices": [list(map(float, v)) for v in vertices]}))
    return path


def _random_part_file(tmp_path, n, index, states):
    """The random n-gon ``index`` of seed 0 at 80 um, checked to have ``states`` states."""
    from squeezeroll.models import Mechanics, load_part, random_polygon
    path = _part_file(tmp_path, f"random{n}-{index}", 80 * random_polygon(n, 0, index))
    assert Mechanics(load_part(path).hull).num_states == states
    return path


def _assert_complete_report(rep, length, *, simulated):
    """Every section of the page is there, every figure a PNG, the plan of ``length``."""
    d, out = rep.data, rep.out_dir
    assert d["plan"]["length"] == len(d["plan"]["operations_table"]) == length
    for key, fig in d["figures"].items():
        assert (out / fig).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", key
    html = (out / "index.html").read_text()
    for anchor in ("part", "functions", "states", "plan", "friction", "minimum", "certificate", "simulation", "files"):
        assert f"id='{anchor}'" in html, anchor
    assert (d["simulation"] is not None) == simulated
    assert json.loads((out / "report.json").read_text())["plan"]["length"] == length


# Plans of length 0, 1 and 2.  A state and its pi twin are two states, so every part has an even
# number of them: 2 and 4 here, 3 does not exist.  A square (4 states, all edge orientations
# stable and one class) needs no operation from the edges start (docs/conventions.md: it ends in
# lcm(4, 2) = 4 states); with start any, the grasp squeeze alone.  A two-state part is oriented
# by the grasp squeeze alone (after it the part is in a state or its twin), from either start.
@pytest.mark.parametrize("case, start, length", [
    ("square", "edges", 0),
    *(pytest.param(*c, marks=pytest.mark.slow) for c in (("square", "any", 1), ("two", "any", 1), ("two", "edges", 1),
                                                         ("four", "any", 2)))])
def test_report_handles_every_plan_length(case, start, length, tmp_path):
    path = {"square": lambda: _part_file(tmp_path, "square", [[0, 0], [10, 0], [10, 10], [0, 10]]),
            "two": lambda: _random_part_file(tmp_path, 6, 3, 2),
            "four": lambda: _random_part_file(tmp_path, 6, 7, 4)}[case]()
    rep = make_report(path, tmp_path / "out", PipelineConfig(start=start, simulate=True), simulate=fake_simulator)
    _assert_complete_report(rep, length, simulated=length > 0)  # an empty plan moves nothing: no simulation
    if length == 0:
        assert rep.data["friction"]["at_speed"] is None and rep.data["plan"]["paper_notation"] == "(no operation)"
        assert "Not run: the plan has no operation" in (rep.out_dir / "index.html").read_text()
    if not any(op["op"] == "roll" for op in rep.data["plan"]["operations_table"]):
        assert rep.data["figures_drawn"]["vertex_tolerance"]["points"] == 0  # no roll: no trade-off curve


@pytest.mark.slow  # ten whole reports: CI runs it
@pytest.mark.parametrize("start", ["any", "edges"])
@pytest.mark.parametrize("name", sorted(p.name for p in PARTS.iterdir() if p.name.endswith(".json")))
def test_report_of_every_bundled_part(name, start, tmp_path):
    from squeezeroll.planner.plan import make_plan
    from squeezeroll.models import bundled_part
    rep = make_report(PARTS.joinpath(name), tmp_path / "out", PipelineConfig(start=start, simulate=True),
                      simulate=fake_simulator)
    length = make_plan(bundled_part(name[:-5]), start=start).length  # the planner's shortest plan
    _assert_complete_report(rep, length, simulated=length > 0)


def test_report_without_some_figures_says_which_and_leaves_no_stale_file(trapezoid, tmp_path):
    from squeezeroll.reports.report import FIGURES
    out = tmp_path / "r"
    shutil.copytree(trapezoid.out_dir, out)  # a full report first: its PNGs must not outlive a re-run
    rep = make_report(TRAPEZOID, out, PipelineConfig(mu_available=1.5), figures=("plan",))
    skipped = [k for k in FIGURES if k != "plan"]
    assert rep.data["figures_skipped"] == skipped and rep.data["figures"]["plan"] == "figures/plan.png"
    assert sorted(p.name for p in (out / "figures").iterdir()) == ["plan.png"]
    html = (out / "index.html").read_text()
    assert html.count("Figure not drawn in this report") == len(skipped)
    assert all(f"figures/{k}.png" not in html for k in skipped)
    with pytest.raises(SqueezeRollError, match=r"figures must be names from part, functions, .*; given nope\."):
        make_report(TRAPEZOID, tmp_path / "bad", PipelineConfig(), figures=("nope",))
    assert not (tmp_path / "bad").exists()


def test_the_tolerance_class_and_the_loads_reach_the_certificate(tmp_path):
    # report --etch-bias --jaw-error --gravity --adhesion: the certificate judges that class under
    # those loads (gravity: standard gravity along -y in um/s^2 for a part in um).
    from squeezeroll.models.formats.part_files import bundled_part_path
    from squeezeroll.tools.cli import main
    out = tmp_path / "r"
    main(["report", bundled_part_path("rectangle"), "--etch-bias", "0.01", "--jaw-error", "0.001", "--gravity",
          "--adhesion", "0.5", "--figures", "none", "-q", "-o", str(out)])
    cert = json.loads((out / "certificate.json").read_text())
    assert cert["verdicts"]["vertex_tolerance"]["judged"]
    assert cert["vertex_tolerance"]["checked"]["etch_bias"] == 0.01
    assert cert["vertex_tolerance"]["checked"]["jaw_error"] == 0.001
    loads = cert["config"]["friction"]
    assert loads["adhesion_N"] == pytest.approx(0.5e-6) and loads["gravity"][1] == pytest.approx(-9.80665e6)
