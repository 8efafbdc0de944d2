"""models/files.py: read_json's limits (size, nesting, number length and range) are one-line errors."""
import json
import re

import pytest

from squeezeroll.models import files
from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.files import MAX_JSON_DEPTH, MAX_JSON_NUMBER_CHARS, read_json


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
