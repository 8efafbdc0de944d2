"""verify/certify.py and the certify / friction / model commands: a certificate must catch a
wrong plan, and agree with the closed form where it applies."""
import copy
import dataclasses
import json
import math

import numpy as np
import pytest

from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.part import make_part
from squeezeroll.models.formats.part_files import load_part
from squeezeroll.planner.plan import make_plan
from squeezeroll.planner.plan_file import plan_to_dict, read_plan, write_plan
from squeezeroll.tools.cli import main
from squeezeroll.verify.certify import CertifyConfig, certify
from shapes import RECT

from plan_records import rewrite_records

TOL_MU = 1e-6
PARTS = __import__("pathlib").Path(__file__).resolve().parents[1] / "models" / "parts"


@pytest.fixture(scope="module")
def pentagon(tmp_path_factory):
    part = load_part(PARTS / "pentagon_fig6.json")
    mech = Mechanics(part.hull)
    plan = make_plan(part, mech=mech)
    path = tmp_path_factory.mktemp("cert") / "plan.json"
    write_plan(plan, path, mech)
    return part, mech, plan, path


@pytest.fixture(scope="module")
def pentagon_cert(pentagon):
    part, mech, plan, path = pentagon
    return certify(plan, mech, CertifyConfig(mu_available=0.6), plan_path=path)


def _edited(path, tmp_path, edit):
    data = json.loads(path.read_text())
    edit(data)
    out = tmp_path / "edited.json"
    out.write_text(json.dumps(data))
    return out


def _rejected(path, **config):
    """True when the edited plan is refused on reading or not certified."""
    try:
        plan, mech = read_plan(path)
    except SqueezeRollError:
        return True
    return not certify(plan, mech, CertifyConfig(**config)).certified


def test_rectangle_roll_needs_cot_of_diagonal_and_is_judged_against_mu(tmp_path):
    # 3 x 1 rectangle: the shortest plan rolls from the long edge, needing cot(atan(1/3)) = 3.
    part = make_part(RECT, units="um", thickness=0.5)
    mech = Mechanics(part.hull)
    plan = make_plan(part, mech=mech)
    ok = certify(plan, mech, CertifyConfig(mu_available=3.0 * (1 + 1e-3)))
    low = certify(plan, mech, CertifyConfig(mu_available=3.0 * (1 - 1e-3)))
    assert ok.mu_required == pytest.approx(3.0, rel=TOL_MU)
    assert ok.certified and not low.certified
    assert not low.friction.holds and low.orients.holds and low.records.holds
    assert any("needs mu = 3" in r for r in low.friction.reasons)


def test_every_state_before_every_roll_is_in_the_table(pentagon, pentagon_cert):
    part, mech, plan, _ = pentagon
    rolls = [i for i, op in enumerate(plan.operations) if op.kind == "roll"]
    assert [r.operation - 1 for r in pentagon_cert.rolls] == rolls
    for r, i in zip(pentagon_cert.rolls, rolls):
        assert [e.state for e in r.per_state] == plan.sets[i - 1]


def test_drake_bound_equals_closed_form_without_loads(pentagon_cert):
    for r in pentagon_cert.rolls:
        for e in r.per_state:
            assert e.mu_required == pytest.approx(e.mu_closed_form, rel=TOL_MU)
        assert r.mu_required == pytest.approx(max(e.mu_required for e in r.per_state), rel=1e-12)
    assert pentagon_cert.mu_required == max(r.mu_required for r in pentagon_cert.rolls)


def test_certificate_json_keeps_its_verdicts_apart(pentagon_cert):
    data = pentagon_cert.to_dict()
    assert data["schema"] == "squeezeroll.certificate/2"
    assert set(data["verdicts"]) == {"orients", "records", "friction", "margin", "vertex_tolerance"}
    assert data["verdicts"]["friction"] == {"judged": True, "holds": True, "reasons": []}  # --mu 0.6 given
    assert data["verdicts"]["margin"]["judged"] is False and data["verdicts"]["margin"]["holds"] is None
    assert data["certified"] and data["certified_for"] == ["orients", "records", "friction"]
    assert data["not_judged"] == ["margin", "vertex_tolerance"]
    assert data["goal_states"] == data["final_states"] and len(data["final_states"]) == 2
    json.dumps(data, allow_nan=False)


@pytest.mark.slow
def test_adhesion_lowers_the_need(pentagon):
    part, mech, plan, _ = pentagon
    from squeezeroll.verify.contact_wrench import FrictionOptions
    bare = certify(plan, mech, CertifyConfig()).mu_required
    sticky = certify(plan, mech, CertifyConfig(friction=FrictionOptions(adhesion_N=0.5e-6))).mu_required
    assert sticky < bare


# --------------------------------------------------------------------------- mutations
def test_roll_moved_across_a_threshold_is_rejected(pentagon, tmp_path):
    part, mech, plan, path = pentagon
    first_roll = next(i for i, op in enumerate(plan.operations) if op.kind == "roll")
    lo, hi = plan.operations[first_roll].cell

    def edit(d):
        d["operations"][first_roll]["x"] = hi + 0.5 * (hi - lo)  # beyond the upper threshold
        d["operations"][first_roll].pop("cell")
    assert _rejected(_edited(path, tmp_path, edit))


def test_roll_moved_within_its_cell_is_still_certified(pentagon, tmp_path):
    part, mech, plan, path = pentagon
    i = next(i for i, op in enumerate(plan.operations) if op.kind == "roll")
    lo, hi = plan.operations[i].cell

    def edit(d):
        d["operations"][i]["x"] = lo + 0.3 * (hi - lo)
        d.update(rewrite_records(d, keep_cells=True))
    assert not _rejected(_edited(path, tmp_path, edit))


@pytest.mark.parametrize("mutation", ["drop", "swap", "add", "drop_keep_sets"])
def test_operation_edits_are_rejected(pentagon, tmp_path, mutation):
    part, mech, plan, path = pentagon

    def edit(d):
        ops = d["operations"]
        if mutation == "drop":
            del ops[2], d["sets"][2]
            d["length"] -= 1
        elif mutation == "swap":
            ops[1], ops[2] = ops[2], ops[1]
        elif mutation == "add":
            ops.insert(2, copy.deepcopy(ops[1]))
            d["sets"].insert(2, d["sets"][1])
            d["length"] += 1
        else:
            del ops[2]
    assert _rejected(_edited(path, tmp_path, edit))


def test_tampered_recorded_set_is_rejected(pentagon, tmp_path):
    part, mech, plan, path = pentagon

    def edit(d):
        d["sets"][1] = d["sets"][1][:-1]
    assert _rejected(_edited(path, tmp_path, edit))


def test_part_changed_after_planning_is_rejected(pentagon, tmp_path):
    part, mech, plan, path = pentagon

    def edit(d):
        d["part"]["vertices"][2][0] += 0.3
    assert _rejected(_edited(path, tmp_path, edit))


def test_part_and_hull_changed_together_is_rejected(pentagon, tmp_path):
    # A consistent edit of vertices and hull still changes the states or their thresholds.
    part, mech, plan, path = pentagon
    moved = part.vertices.copy()
    moved[2] += [0.4, -0.3]
    other = make_part(moved, units=part.units, thickness=part.thickness)
    other_mech = Mechanics(other.hull)

    def edit(d):
        d["part"]["vertices"] = moved.tolist()
        d["part"]["hull"] = other.hull.tolist()
        d["states"] = plan_to_dict(make_plan(other, mech=other_mech), other_mech)["states"]
        d["X_rev"] = other_mech.X_rev
    assert _rejected(_edited(path, tmp_path, edit))


# --------------------------------------------------------------------------- tolerance
def test_vertex_tolerance_proven_small_and_refuted_large(pentagon):
    # The pentagon's guarantee is 0.0987 um and the smallest breaking vertex error found 0.118 um
    # (tests/test_tolerance_classes.py): 1e-3 is proven, 0.2 refuted by a member ending off its pose.
    part, mech, plan, _ = pentagon
    small = certify(plan, mech, CertifyConfig(vertex_tolerance=1e-3, tolerance_samples=30))
    large = certify(plan, mech, CertifyConfig(vertex_tolerance=0.2, tolerance_samples=30))
    assert 1e-3 <= small.tolerance["vertex_tolerance_guaranteed"]
    assert small.tolerance["checked"]["verdict"] == "proven" and small.certified
    assert "sampled" not in small.tolerance  # a proven class needs no evidence
    assert large.tolerance["sampled"]["samples"] == 30 and not large.certified
    assert large.vertex_tolerance.reasons[0].startswith("refuted")


# --------------------------------------------------------------------------- CLI
def test_certify_command_exit_codes(pentagon, tmp_path, capsys):
    _, _, _, path = pentagon
    out = tmp_path / "cert.json"
    assert main(["certify", str(path), "--mu", "0.6", "-o", str(out)]) == 0
    assert json.loads(out.read_text())["certified"]
    assert main(["certify", str(path), "--mu", "0.1"]) == 1
    assert "NOT CERTIFIED" in capsys.readouterr().out


@pytest.mark.parametrize("argv, message", [
    (["certify", "missing.json"], "no such file"),
    (["certify", "{plan}", "--mu", "-0.2"], "--mu must be a number in (0, 100]; given '-0.2'"),
    (["certify", "{plan}", "--adhesion", "-1"], "--adhesion must be a number in [0, 1e+06] uN; given '-1'"),
])
def test_certify_bad_input(pentagon, capsys, argv, message):
    _, _, _, path = pentagon
    assert _exit_code([a.format(plan=path) for a in argv]) == 2
    err = capsys.readouterr().err
    assert message in err and "Traceback" not in err and len(err.strip().splitlines()) == 1


def _exit_code(argv):
    """main's exit status, whether it returns it or argparse raises it."""
    try:
        return main(argv)
    except SystemExit as exc:
        return exc.code


def test_friction_command_reports_minimum_and_implausible(capsys, tmp_path):
    assert main(["friction", str(PARTS / "trapezoid.json"), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["mu_min"] == pytest.approx(13 / 9, rel=1e-9)  # docs/conventions.md worked example
    assert out["mu_min_shortest"] >= out["mu_min"] - 1e-12
    # The 3 x 1 rectangle needs 3 > 2: reported as implausible, exit 1.
    assert main(["friction", str(PARTS / "rectangle.json")]) == 1
    assert "IMPLAUSIBLE" in capsys.readouterr().out


def test_model_command_writes_loadable_sdf(tmp_path):
    from pydrake.multibody.parsing import Parser
    from pydrake.multibody.plant import MultibodyPlant

    assert main(["model", str(PARTS / "triangle.json"), "-o", str(tmp_path)]) == 0
    plant = MultibodyPlant(0.0)
    Parser(plant).AddModels(str(tmp_path / "triangle.sdf"))
    plant.Finalize()
    assert plant.num_bodies() >= 2 and math.isfinite(plant.CalcTotalMass(plant.CreateDefaultContext()))
    assert np.isclose(plant.CalcTotalMass(plant.CreateDefaultContext()),
                      0.5 * 40 * 25 * 5 * 1e-18 * 2329, rtol=1e-9)  # area x thickness x density, um -> m


# --------------------------------------------------------------------------- the goal
def _plan_file(tmp_path, part_path, *extra):
    out = tmp_path / "p.json"
    assert main(["plan", str(part_path), "-o", str(out), *extra]) == 0
    return out


@pytest.mark.parametrize("start", ["any", "edges"])
def test_a_plan_that_does_not_orient_is_refused_even_with_consistent_records(tmp_path, capsys, start):
    # x = 0.001 lies in the identity cell of the trapezoid's states (their nearest
    # thresholds are 0.98 and 1.57 away), so the final set keeps all four states.
    path = _plan_file(tmp_path, PARTS / "trapezoid.json", "--start", start)
    data = json.loads(path.read_text())
    roll = next(i for i, op in enumerate(data["operations"]) if op["op"] == "roll")
    data["operations"][roll]["x"] = 0.001
    path.write_text(json.dumps(rewrite_records(data)))
    capsys.readouterr()
    assert main(["certify", str(path), "--mu", "5"]) == 1
    out = capsys.readouterr().out
    assert "NOT CERTIFIED" in out and "not in one class" in out
    cert = json.loads(json.dumps(certify(*read_plan(path), CertifyConfig(mu_available=5)).to_dict()))
    assert cert["verdicts"]["orients"]["holds"] is False and cert["verdicts"]["records"]["holds"] is True
    assert len(cert["final_states"]) == 4 if start == "any" else len(cert["final_states"]) > 2


def test_a_random_hexagon_whose_roll_was_moved_out_of_its_cell_is_refused(tmp_path, capsys):
    from squeezeroll.models.random_part import random_polygon
    part_path = tmp_path / "hexagon.json"
    part_path.write_text(json.dumps({"name": "hexagon", "units": "um",
                                     "vertices": random_polygon(6, seed=2002, index=5).tolist()}))
    path = _plan_file(tmp_path, part_path)
    data = json.loads(path.read_text())
    roll = next(i for i, op in enumerate(data["operations"]) if op["op"] == "roll")
    data["operations"][roll]["x"] = 1e-3 * data["X_rev"]  # into the identity cell
    path.write_text(json.dumps(rewrite_records(data)))
    assert main(["certify", str(path), "--mu", "5"]) == 1


def test_without_mu_friction_is_not_judged_and_the_output_says_so(pentagon, capsys):
    _, _, _, path = pentagon
    capsys.readouterr()
    assert main(["certify", str(path)]) == 0
    out = capsys.readouterr().out
    assert "friction not judged (give --mu)" in out
    assert "FRICTION NOT JUDGED: orients, records proven; not judged: friction, margin, vertex_tolerance" in out


def test_the_verdict_line_names_the_verdict_that_fails(tmp_path, capsys):
    part = tmp_path / "rect.json"
    part.write_text(json.dumps({"name": "rect", "units": "um", "vertices": RECT}))
    assert main(["plan", str(part), "-o", str(tmp_path / "plan.json")]) == 0
    capsys.readouterr()
    # docs/conventions.md: the 3 x 1 rectangle rolled from its long edge needs cot(atan(1/3)) = 3 > 1.
    assert main(["certify", str(tmp_path / "plan.json"), "--mu", "1"]) == 1
    lines = capsys.readouterr().out.splitlines()
    assert lines[-1] == "NOT CERTIFIED: orients, records proven; FAILS: friction; not judged: margin, vertex_tolerance"
    assert "not simulated: squeezeroll simulate PLAN.json runs the plan in Drake from every start" in lines


@pytest.mark.slow
def test_required_margin_is_judged_on_the_replay(pentagon):
    part, mech, plan, _ = pentagon
    margin = plan.jaw_error_margin
    assert certify(plan, mech, CertifyConfig(margin_required=0.99 * margin)).margin.holds
    short = certify(plan, mech, CertifyConfig(margin_required=1.01 * margin))
    assert short.margin.judged and not short.margin.holds and not short.certified
    assert short.orients.holds and short.records.holds


def test_a_roll_on_a_threshold_is_not_decided(pentagon):
    part, mech, plan, _ = pentagon
    i = next(i for i, op in enumerate(plan.operations) if op.kind == "roll")
    ops = list(plan.operations)
    ops[i] = type(ops[i])(x=ops[i].cell[1])  # exactly onto the cell's upper threshold
    cert = certify(dataclasses.replace(plan, operations=tuple(ops)), mech)
    assert not cert.orients.holds and any("its outcome is not decided" in r for r in cert.orients.reasons)


@pytest.mark.slow
def test_the_plan_must_be_for_the_given_part(pentagon, tmp_path, capsys):
    _, _, _, path = pentagon
    assert main(["certify", str(path), "--part", str(PARTS / "pentagon_fig6.json")]) == 0
    assert main(["certify", str(path), "--part", str(PARTS / "trapezoid.json")]) == 1
    assert "not the given part 'trapezoid'" in capsys.readouterr().out
