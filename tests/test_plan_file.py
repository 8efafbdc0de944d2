"""planner/plan_file.py: plan files round-trip, and corrupt or hand-edited ones are refused."""
import json
import math

import jsonschema
import numpy as np
import pytest

from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.part import make_part
from squeezeroll.models.random_part import random_polygon
from squeezeroll.planner.plan import SCHEMA_ID, make_plan
from squeezeroll.planner.plan_file import plan_schema, plan_to_dict, read_plan, write_plan
from shapes import TRAPEZOID

TOL = 1e-12


def trapezoid_plan(**kw):
    return make_plan(make_part(TRAPEZOID, units="um", name="trapezoid", thickness=1.0), **kw)


@pytest.fixture
def plan_dict():
    return plan_to_dict(trapezoid_plan(start="any"))


def write_dict(path, data):
    path.write_text(json.dumps(data))
    return path


def assert_same_plan(a, b):
    assert b.operations == a.operations
    assert b.sets == a.sets
    assert b.final_states == a.final_states
    assert b.length == a.length
    assert (b.start, b.roll_set) == (a.start, a.roll_set)
    assert b.stroke == pytest.approx(a.stroke, abs=TOL)
    assert (b.jaw_error_margin is None) == (a.jaw_error_margin is None)
    if a.jaw_error_margin is not None:
        assert b.jaw_error_margin == pytest.approx(a.jaw_error_margin, abs=TOL)
    assert (b.symmetry_order, b.mechanical_symmetry_order) == (a.symmetry_order, a.mechanical_symmetry_order)
    assert (b.part.name, b.part.units) == (a.part.name, a.part.units)
    np.testing.assert_array_equal(b.part.hull, a.part.hull)
    assert b.linear == a.linear and b.reaches_one_class == a.reaches_one_class


# ------------------------------------------------------------------ round trip
@pytest.mark.parametrize("kw", [dict(start="any"), dict(start="edges"), dict(start="any", roll_set="paper"),
                                dict(start="any", linear=True), dict(start="any", stroke=0.5)],
                         ids=["any", "edges", "paper", "linear", "short-stroke"])
def test_round_trip_keeps_the_plan(tmp_path, kw):
    plan = trapezoid_plan(**kw)
    path = tmp_path / "plan.json"
    write_plan(plan, path)
    back, mech = read_plan(path)
    assert_same_plan(plan, back)
    assert mech.X_rev == pytest.approx(2 * (5 + math.sqrt(5) + math.sqrt(12.5) + math.sqrt(6.5)), abs=1e-9)


def test_round_trip_of_random_parts(tmp_path):
    for index in range(10):
        part = make_part(random_polygon(3 + index, 0, index), units="mm", name=f"r{index}")
        plan = make_plan(part, start=("any", "edges")[index % 2])
        path = tmp_path / f"r{index}.json"
        write_plan(plan, path)
        assert_same_plan(plan, read_plan(path)[0])


def test_plan_without_rolls_round_trips_with_null_margin(tmp_path):
    # A triangle with two states: the grasp squeeze alone orients it; no roll, no margin.
    part = make_part([[0, 0], [1, 0], [0, 1]], units="um")
    plan = make_plan(part, start="any")
    assert plan.length == 1 and plan.jaw_error_margin is None
    write_plan(plan, tmp_path / "p.json")
    assert json.loads((tmp_path / "p.json").read_text())["jaw_error_margin"] is None
    assert_same_plan(plan, read_plan(tmp_path / "p.json")[0])


def test_written_file_validates_against_the_schema(tmp_path):
    write_plan(trapezoid_plan(start="edges"), tmp_path / "p.json")
    data = json.loads((tmp_path / "p.json").read_text())
    jsonschema.Draft202012Validator(plan_schema()).validate(data)
    assert data["schema"] == SCHEMA_ID
    assert data["paper_notation"] == "r_-2.74"


def test_write_leaves_no_temporary_file(tmp_path):
    write_plan(trapezoid_plan(), tmp_path / "sub" / "p.json")
    assert [p.name for p in (tmp_path / "sub").iterdir()] == ["p.json"]


# ------------------------------------------------------------------ corrupt files
def test_nonexistent_file_is_an_error(tmp_path):
    with pytest.raises(SqueezeRollError, match=r"missing\.json: no such file\."):
        read_plan(tmp_path / "missing.json")


def test_truncated_json_is_an_error(tmp_path, plan_dict):
    path = tmp_path / "p.json"
    path.write_text(json.dumps(plan_dict)[:300])
    with pytest.raises(SqueezeRollError, match=r"p\.json: not valid JSON \(.*\); is it a plan file\?"):
        read_plan(path)


def test_directory_is_an_error(tmp_path):
    (tmp_path / "d.json").mkdir()
    with pytest.raises(SqueezeRollError, match=r"d\.json: cannot read the file"):
        read_plan(tmp_path / "d.json")


def test_wrong_schema_id_is_an_error(tmp_path, plan_dict):
    plan_dict["schema"] = "squeezeroll.plan/2"
    with pytest.raises(SqueezeRollError, match=r"'schema' must be 'squeezeroll\.plan/1'; given 'squeezeroll\.plan/2'"):
        read_plan(write_dict(tmp_path / "p.json", plan_dict))


def test_json_that_is_not_an_object_is_an_error(tmp_path):
    with pytest.raises(SqueezeRollError, match=r"'schema' must be 'squeezeroll\.plan/1'; given 'list'"):
        read_plan(write_dict(tmp_path / "p.json", [1, 2]))


@pytest.mark.parametrize("field", ["sets", "operations", "part", "states", "final_states", "length"])
def test_missing_field_is_an_error(tmp_path, plan_dict, field):
    del plan_dict[field]
    with pytest.raises(SqueezeRollError, match=rf"\(top level\): '{field}' is a required property"):
        read_plan(write_dict(tmp_path / "p.json", plan_dict))


def test_roll_without_x_is_an_error(tmp_path, plan_dict):
    del plan_dict["operations"][1]["x"]
    # The project's message style: "plan.json: operation 3 is a roll without 'x'." (operations count from 1)
    with pytest.raises(SqueezeRollError, match=r"p\.json: operation 2 is a roll without 'x'\."):
        read_plan(write_dict(tmp_path / "p.json", plan_dict))


def test_roll_without_x_message_names_the_missing_x(tmp_path, plan_dict):
    del plan_dict["operations"][1]["x"]
    with pytest.raises(SqueezeRollError, match=r"'x'"):
        read_plan(write_dict(tmp_path / "p.json", plan_dict))


def test_unknown_operation_is_an_error(tmp_path, plan_dict):
    plan_dict["operations"].append({"op": "push"})
    with pytest.raises(SqueezeRollError, match=r"operation 3 must be a squeeze or a roll; given 'push'\."):
        read_plan(write_dict(tmp_path / "p.json", plan_dict))


def test_negative_length_is_an_error(tmp_path, plan_dict):
    plan_dict["length"] = -1
    with pytest.raises(SqueezeRollError, match=r"length: -1 is less than the minimum of 0"):
        read_plan(write_dict(tmp_path / "p.json", plan_dict))


def test_negative_margin_is_an_error(tmp_path, plan_dict):
    plan_dict["jaw_error_margin"] = -0.5
    with pytest.raises(SqueezeRollError, match=r"jaw_error_margin: -0\.5 is less than the minimum of 0"):
        read_plan(write_dict(tmp_path / "p.json", plan_dict))


def test_unknown_start_is_an_error(tmp_path, plan_dict):
    plan_dict["start"] = "random"
    with pytest.raises(SqueezeRollError, match=r"start: 'random' is not one of"):
        read_plan(write_dict(tmp_path / "p.json", plan_dict))


def test_part_without_units_is_an_error(tmp_path, plan_dict):
    del plan_dict["part"]["units"]
    with pytest.raises(SqueezeRollError, match=r"part: 'units' is a required property"):
        read_plan(write_dict(tmp_path / "p.json", plan_dict))


# ------------------------------------------------------------------ hand-edited files
def test_changed_hull_is_an_error(tmp_path, plan_dict):
    plan_dict["part"]["hull"][1] = [5.5, 0.0]
    with pytest.raises(SqueezeRollError, match=r"part/hull is not the convex hull of part/vertices"):
        read_plan(write_dict(tmp_path / "p.json", plan_dict))


def test_changed_vertices_are_an_error(tmp_path, plan_dict):
    plan_dict["part"]["vertices"][1] = [6.0, 0.0]
    with pytest.raises(SqueezeRollError, match=r"part/hull is not the convex hull of part/vertices"):
        read_plan(write_dict(tmp_path / "p.json", plan_dict))


@pytest.mark.parametrize("field, value, words", [
    ("length", 3, "length = 3; its operations give 2"),
    ("final_states", [1, 3], "final_states = [1, 3]; its operations give [0, 2]"),
    ("rolls", 2, "rolls = 2; its operations give 1"),
    ("total_travel", 1.0, "total_travel = 1.0"),
    ("paper_notation", "s, r_9.99", "paper_notation = 's, r_9.99'"),
])
def test_figures_the_file_repeats_are_read_and_judged_by_the_certificate(tmp_path, plan_dict, field, value, words):
    from squeezeroll.verify.certify import certify

    plan_dict[field] = value
    plan, mech = read_plan(write_dict(tmp_path / "p.json", plan_dict))
    assert plan.recorded[field] == value
    cert = certify(plan, mech)
    assert not cert.certified and not cert.records.holds and cert.orients.holds
    assert any(words in r for r in cert.records.reasons)


def test_extra_set_is_an_error(tmp_path, plan_dict):
    plan_dict["sets"].append([0, 2])
    with pytest.raises(SqueezeRollError, match=r"3 sets recorded for 2 operations"):
        read_plan(write_dict(tmp_path / "p.json", plan_dict))


def test_state_beyond_the_part_is_an_error(tmp_path, plan_dict):
    plan_dict["sets"][1] = plan_dict["final_states"] = [0, 7]
    with pytest.raises(SqueezeRollError, match=r"a set names a state beyond 3"):
        read_plan(write_dict(tmp_path / "p.json", plan_dict))


def test_changed_state_angle_is_an_error(tmp_path, plan_dict):
    plan_dict["states"][1]["theta"] = 1.5
    with pytest.raises(SqueezeRollError, match=r"states do not match the part \(the part has 4 states\)"):
        read_plan(write_dict(tmp_path / "p.json", plan_dict))


def test_changed_x_rev_is_an_error(tmp_path, plan_dict):
    plan_dict["X_rev"] = 20.0
    with pytest.raises(SqueezeRollError, match=r"X_rev does not match the part"):
        read_plan(write_dict(tmp_path / "p.json", plan_dict))


def test_error_message_is_one_line_starting_with_the_file(tmp_path, plan_dict):
    plan_dict["X_rev"] = 1.0
    path = write_dict(tmp_path / "p.json", plan_dict)
    with pytest.raises(SqueezeRollError) as info:
        read_plan(path)
    assert str(info.value).startswith(str(path))
    assert "\n" not in str(info.value)


def test_schema_error_in_a_repeated_operation_names_its_place_in_the_file(tmp_path, plan_dict):
    # The schema judges each distinct operation once; the message must still name the file's index.
    roll = next(op for op in plan_dict["operations"] if op["op"] == "roll")
    plan_dict["operations"] += [dict(roll), dict(roll), {**roll, "note": 1}]
    plan_dict["sets"] += [plan_dict["sets"][-1]] * 3
    n = len(plan_dict["operations"])
    with pytest.raises(SqueezeRollError, match=rf"p\.json: operations/{n - 1}/"):
        read_plan(write_dict(tmp_path / "p.json", plan_dict))
