"""The band replay's final test against members replayed one by one (tools/bench/differential.py),
and three classes whose pose bands merge into one zone round the circle, where a test of the zone's
two ends alone would prove them although members of them end in another pose.

The truth is each member's own replay: its own hull, its own tilted jaws (``Mechanics(hull,
upper_tilt_rad=...)``), its own roll errors, its final orientation measured from the nominal final
class.  A proven class (by certify or by the checker) must have every member within its band; a
class with a member nearer another state is never proven and never VERIFIED.
"""
import functools
import json
import sys
from pathlib import Path

import numpy as np
import pytest

from squeezeroll.models.part import make_part
from squeezeroll.models.pose_bands import ToleranceClass
from squeezeroll.models.random_part import random_polygon
from squeezeroll.tools.cli import main
from squeezeroll.verify import checker

BENCH = Path(__file__).resolve().parents[1] / "tools" / "bench"
sys.path.insert(0, str(BENCH))
from differential import certificate, guarantees, judge, member_error, plan_case, run_part, summary  # noqa: E402

#: (n, seed, index, scale, vertex error D, jaw tilt G rad): classes whose pose bands merge into one
#: zone round the circle holding every state; a tilted member ends 1.2-1.5 rad off.
FALSE_CLASSES = {"4-gon": (4, 3, 192, 1.0, 0.08569, 0.1), "4-gon at 40 um": (4, 3, 192, 40.0, 3.4276, 0.1),
                 "6-gon": (6, 3, 194, 1.0, 0.02058, 0.25)}
#: Members drawn per class in the quick run.
MEMBERS = 8


@functools.lru_cache(maxsize=None)
def _case(name):
    n, seed, index, scale, D, G = FALSE_CLASSES[name]
    part = make_part(random_polygon(n, seed, index) * scale, units="um")
    return plan_case(index, part), ToleranceClass(vertex_error=D, jaw_tilt_rad=G)


@pytest.mark.parametrize("name", FALSE_CLASSES)
def test_a_class_whose_zone_wraps_round_is_proven_by_neither_and_a_member_breaks(name):
    case, tol = _case(name)
    _, chk = certificate(case, None, tolerances=False)
    got = judge(case, tol, chk, MEMBERS, np.random.default_rng(0))
    assert got["certify"] == "not proven" and got["checker"] == "not proven", got
    assert got["refuted"] and got["worst_rad"] > 1.2 and not got["violations"], got


def test_the_tilted_drawing_ends_out_of_the_final_pose():
    # The drawn 4-gon between jaws tilted by -0.0092, -0.05 and -0.1 rad ends 1.37-1.47 rad from the
    # final class, whose pose ends 0.537 rad from it; tilted by +0.1 rad it ends 0.1 rad off.
    case, _ = _case("4-gon")
    rolls = sum(op.kind == "roll" for op in case.plan.operations)
    for tilt in (-0.0092, -0.05, -0.1):
        err, at, limit = member_error(case, case.mech.hull, tilt, np.zeros(rolls))
        assert 1.37 <= err <= 1.47 and at >= limit and limit == pytest.approx(0.537, abs=1e-3)
    assert member_error(case, case.mech.hull, 0.1, np.zeros(rolls))[0] == pytest.approx(0.1, abs=1e-6)


def _certify_and_check(capsys, tmp_path, name):
    n, seed, index, scale, D, G = FALSE_CLASSES[name]
    part, plan, cert = (str(tmp_path / f) for f in ("part.json", "plan.json", "cert.json"))
    assert main(["random-part", str(n), "--seed", str(seed), "--index", str(index), "--scale", str(scale),
                 "-o", part]) == 0
    assert main(["plan", part, "-o", plan]) == 0
    code = main(["certify", plan, "--mu", "10", "--vertex-tolerance", str(D), "--jaw-tilt", str(G), "-o", cert])
    out = capsys.readouterr().out
    checked = main(["check", cert])
    return code, out, checked, capsys.readouterr().out, json.loads(Path(cert).read_text())


def _assert_refuted(code, out, checked, verdict, cert):
    assert code == 1 and "[FAILS]" in out and "refuted: jaw tilt" in out, out
    assert cert["vertex_tolerance"]["checked"]["verdict"] == "refuted"
    assert checked == 1 and not verdict.startswith("VERIFIED"), verdict
    # The certificate edited to claim the class proven (within 0.306 rad, what its zone's two ends give):
    # the checker's band replay does not prove it.
    forged = json.loads(json.dumps(cert))
    forged["vertex_tolerance"]["checked"].update(verdict="proven", pose_within_rad=0.306)
    status, lines = checker.check(forged)
    assert status == 1 and "does not prove it" in lines[0], lines


def test_certify_refutes_the_4gon_class_with_its_tilted_member_and_check_never_verifies_it(capsys, tmp_path):
    _assert_refuted(*_certify_and_check(capsys, tmp_path, "4-gon"))


@pytest.mark.slow
@pytest.mark.parametrize("name", ["4-gon at 40 um", "6-gon"])
def test_certify_refutes_the_other_false_classes_and_check_never_verifies_them(capsys, tmp_path, name):
    _assert_refuted(*_certify_and_check(capsys, tmp_path, name))


def test_a_class_inside_the_guarantees_is_still_proven_and_verified_and_its_members_keep_its_band():
    # The same 4-gon at half its guaranteed vertex error and tilt: certify proves it, the checker
    # VERIFIES the certificate, and the members (boundary and corners) end within the band.
    case, _ = _case("4-gon")
    base = guarantees(case)
    tol = ToleranceClass(vertex_error=0.5 * base["D"], jaw_tilt_rad=0.5 * base["G"])
    cert, chk = certificate(case, tol)
    status, lines = checker.check(cert)
    assert cert["vertex_tolerance"]["checked"]["verdict"] == "proven" and status == 0, lines
    got = judge(case, tol, chk, MEMBERS, np.random.default_rng(1))
    assert isinstance(got["certify"], float) and isinstance(got["checker"], float), got
    assert got["checker"] == pytest.approx(got["certify"], abs=1e-9)
    assert got["members"] >= MEMBERS and not got["refuted"] and not got["violations"], got


@pytest.mark.slow
def test_no_proven_class_and_no_verified_figure_has_a_member_outside_its_band():
    # About a minute of CPU (3 on a busy box): 45 random parts (n = 4..12, both starts), 15 kinds of class each and the
    # classes whose bands merge into one zone round the circle (there a test of the zone's two ends
    # alone proves classes with members outside their bands, and this run finds them).
    parts = [run_part(2029, i, 8) for i in range(45)]
    lines = summary(parts)
    pairs = [p for r in parts for p in r["pairs"]]
    assert sum(p["kind"] != "DG merged" for p in pairs) == 675 and sum(p["kind"] == "DG merged" for p in pairs) >= 100
    assert sum(p["certify"] != "not proven" for p in pairs) >= 150, lines  # (the test has proven classes to test)
    assert sum(p["refuted"] for p in pairs) >= 150, lines
    assert lines[-1] == "violations 0", "\n".join(lines)
    for p in pairs:  # a refuted class is proven by neither
        assert not p["refuted"] or (p["certify"] == "not proven" and not isinstance(p["checker"], float)), p
