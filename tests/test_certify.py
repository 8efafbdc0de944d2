"""verify/certify.py and the certify / friction / model commands: a certificate must catch a
wrong plan, and agree with the closed form where it applies."""
import copy
import json
import math

import numpy as np
import pytest

from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.part import load_part, make_part
from squeezeroll.planner.plan import make_plan
from squeezeroll.planner.plan_file import plan_to_dict, read_plan, write_plan
from squeezeroll.tools.cli import main
from squeezeroll.verify.certify import CertifyConfig, certify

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
    return not certify(plan, mech, CertifyConfig(**config))["certified"]


def test_rectangle_roll_needs_cot_of_diagonal_and_is_judged_against_mu(tmp_path):
    # 3 x 1 rectangle: the shortest plan rolls from the long edge, needing cot(atan(1/3)) = 3.
    part = make_part([[0, 0], [3, 0], [3, 1], [0, 1]], units="um", thickness=0.5)
    mech = Mechanics(part.hull)
    plan = make_plan(part, mech=mech)
    ok = certify(plan, mech, CertifyConfig(mu_available=3.0 * (1 + 1e-3)))
    low = certify(plan, mech, CertifyConfig(mu_available=3.0 * (1 - 1e-3)))
    assert ok["mu_required"] == pytest.approx(3.0, rel=TOL_MU)
    assert ok["certified"] and not low["certified"]
    assert any("needs mu = 3" in r for r in low["reasons"])


def test_every_state_before_every_roll_is_in_the_table(pentagon, pentagon_cert):
    part, mech, plan, _ = pentagon
    rolls = [i for i, op in enumerate(plan.operations) if op.kind == "roll"]
    assert [r["operation"] - 1 for r in pentagon_cert["rolls"]] == rolls
    for r, i in zip(pentagon_cert["rolls"], rolls):
        assert [e["state"] for e in r["per_state"]] == plan.sets[i - 1]


def test_drake_bound_equals_closed_form_without_loads(pentagon_cert):
    for r in pentagon_cert["rolls"]:
        for e in r["per_state"]:
            assert e["mu_required"] == pytest.approx(e["mu_closed_form"], rel=TOL_MU)
        assert r["mu_required"] == pytest.approx(max(e["mu_required"] for e in r["per_state"]), rel=1e-12)
    assert pentagon_cert["mu_required"] == max(r["mu_required"] for r in pentagon_cert["rolls"])


def test_certificate_has_the_documented_fields(pentagon_cert):
    for key in ("schema", "certified", "mu_available", "mu_required", "jaw_error_margin", "final_states",
                "rolls", "reasons", "config"):
        assert key in pentagon_cert
    assert pentagon_cert["schema"] == "squeezeroll.certificate/1"
    assert pentagon_cert["certified"] and pentagon_cert["reasons"] == []
    json.dumps(pentagon_cert, allow_nan=False)


def test_adhesion_lowers_the_need(pentagon):
    part, mech, plan, _ = pentagon
    from squeezeroll.verify.contact_wrench import FrictionOptions
    bare = certify(plan, mech, CertifyConfig())["mu_required"]
    sticky = certify(plan, mech, CertifyConfig(friction=FrictionOptions(adhesion=0.5)))["mu_required"]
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
def test_vertex_tolerance_passes_small_and_fails_large(pentagon):
    part, mech, plan, _ = pentagon
    small = certify(plan, mech, CertifyConfig(vertex_tolerance=1e-3, tolerance_samples=30))
    large = certify(plan, mech, CertifyConfig(vertex_tolerance=1.5, tolerance_samples=30))
    assert small["vertex_tolerance"]["failures"] == 0 and small["certified"]
    assert large["vertex_tolerance"]["failures"] > 0 and not large["certified"]
    assert large["vertex_tolerance"]["smallest_failing_displacement"] <= 1.5
    assert any("first operation to fail" in r for r in large["reasons"])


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
    (["certify", "{plan}", "--mu", "-0.2"], "--mu must be a positive number"),
    (["certify", "{plan}", "--adhesion", "-1"], "--adhesion must be >= 0"),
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
    assert out["mu_min"] == pytest.approx(13 / 9, rel=1e-9)  # CONVENTIONS.md worked example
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
