"""models/files.py: read_json's limits (size, nesting, number length and range) are one-line errors;
atomic writes never replace a read-only file and keep a file's mode; folders are renamed into place whole."""
import json
import os
import re

import pytest

from squeezeroll.models import files
from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.files import (MAX_JSON_DEPTH, MAX_JSON_NUMBER_CHARS, read_json, replace_folder, write_atomic,
                                      write_json)
from squeezeroll.tools.cli import main


def _write(tmp_path, text, name="f.json"):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_nesting_at_the_limit_is_read_and_one_deeper_is_refused(tmp_path):
    ok = _write(tmp_path, "[" * MAX_JSON_DEPTH + "]" * MAX_JSON_DEPTH)
    data = read_json(ok)
    for _ in range(MAX_JSON_DEPTH - 1):
        data = data[0]
    assert data == []
    deep = _write(tmp_path, '{"a": ' * (MAX_JSON_DEPTH + 1) + "1" + "}" * (MAX_JSON_DEPTH + 1), "deep.json")
    with pytest.raises(SqueezeRollError, match=f"nested at most {MAX_JSON_DEPTH} levels"):
        read_json(deep)


def test_nesting_beyond_the_interpreter_s_recursion_is_the_same_error(tmp_path):
    path = _write(tmp_path, "[" * 100_000 + "]" * 100_000)
    with pytest.raises(SqueezeRollError, match=f"^{path}: values may be nested at most {MAX_JSON_DEPTH}"):
        read_json(path)


@pytest.mark.parametrize("number", ["1" * 5000, "-" + "9" * MAX_JSON_NUMBER_CHARS, "0." + "5" * 200])
def test_long_numbers_are_refused_naming_the_limit(tmp_path, number):
    path = _write(tmp_path, f'{{"x": {number}}}')
    with pytest.raises(SqueezeRollError, match=f"at most {MAX_JSON_NUMBER_CHARS} characters; given one of "
                                               f"{len(number)}"):
        read_json(path)


@pytest.mark.parametrize("text", ['{"x": 1e999}', '{"x": -1e400}', '{"x": NaN}', '{"x": Infinity}'])
def test_non_finite_numbers_are_refused(tmp_path, text):
    with pytest.raises(SqueezeRollError, match="finite"):
        read_json(_write(tmp_path, text))


def test_numbers_within_the_limits_keep_their_type_and_value(tmp_path):
    data = {"i": 10 ** 40, "f": -1.7976931348623157e308, "tiny": 5e-324, "list": [0, 1.5, True, None, "s"]}
    assert read_json(_write(tmp_path, json.dumps(data))) == data


def test_a_file_over_the_size_limit_is_refused_before_reading(tmp_path, monkeypatch):
    monkeypatch.setattr(files, "MAX_JSON_BYTES", 1 << 20)
    path = _write(tmp_path, json.dumps([0] * 400_000))  # 1.2 MB
    with pytest.raises(SqueezeRollError, match=r"at most 1 MiB; given 1\.1 MiB"):
        read_json(path, what="plan file")


DATA = {"part": {"units": "um", "hull": [[0, 0], [1, 0.5]]}, "phases": [{"t0_s": 0.0}], "flag": True}


@pytest.mark.parametrize("path, kind, want", [
    ("part/units", str, "um"), ("part/hull/1/1", float, 0.5), ("part/hull/0/0", int, 0), ("phases", list, [{"t0_s": 0.0}]),
])
def test_json_field_returns_a_value_of_its_kind(path, kind, want):
    assert files.json_field("f.json", DATA, path, kind) == want


@pytest.mark.parametrize("path, kind, message", [
    ("part/units", float, "'part/units' must be a finite number; given 'um'"),
    ("flag", float, "'flag' must be a finite number; given True"),  # a bool is no number
    ("part/hull/1/1", int, "'part/hull/1/1' must be an integer; given 0.5"),
    ("part/hull/2/0", float, "'part/hull/2' is required; not given"),
    ("part/units/0", str, "'part/units' must be a list; given 'um'"),
    ("flag/x", str, "'flag' must be an object; given True"),
    ("phases/0/t1_s", float, "'phases/0/t1_s' is required; not given"),
])
def test_json_field_names_the_field_of_the_wrong_type(path, kind, message):
    with pytest.raises(SqueezeRollError, match="^f.json: " + re.escape(message) + r"\.$"):
        files.json_field("f.json", DATA, path, kind)


def test_a_read_only_file_is_an_error_and_stays(tmp_path):
    target = tmp_path / "plan.json"
    target.write_text("mine")
    target.chmod(0o444)
    with pytest.raises(SqueezeRollError, match=r"plan\.json: is read-only; not replaced"):
        write_json(target, {"a": 1})
    assert target.read_text() == "mine" and (target.stat().st_mode & 0o777) == 0o444
    assert not list(tmp_path.glob(".*.tmp"))


def test_a_replaced_file_keeps_its_mode(tmp_path):
    target = tmp_path / "out.txt"
    target.write_text("old")
    target.chmod(0o600)
    write_atomic(target, "new")
    assert target.read_text() == "new" and (target.stat().st_mode & 0o777) == 0o600


def test_plan_onto_a_read_only_file_exits_2_with_one_line(tmp_path, capsys):
    target = tmp_path / "plan.json"
    target.write_text("{}")
    target.chmod(0o444)
    from importlib import resources
    part = str(resources.files("squeezeroll.models").joinpath("parts", "rectangle.json"))
    assert main(["plan", part, "-o", str(target)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "plan.json: is read-only; not replaced" in err[0]
    assert target.read_text() == "{}"


def test_a_folder_is_replaced_whole_and_never_over_a_read_only_file(tmp_path):
    dest, new = tmp_path / "part", tmp_path / ".part.tmp"
    dest.mkdir()
    (dest / "old.json").write_text("old")
    new.mkdir()
    (new / "new.json").write_text(json.dumps(1))
    replace_folder(new, dest)
    assert sorted(p.name for p in dest.iterdir()) == ["new.json"] and not new.exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["part"]  # nothing set aside is left
    new.mkdir()
    (dest / "new.json").chmod(0o444)
    with pytest.raises(SqueezeRollError, match=r"new\.json: is read-only; not replaced"):
        replace_folder(new, dest)
    assert (dest / "new.json").read_text() == "1" and new.is_dir()
    os.chmod(dest / "new.json", 0o644)
