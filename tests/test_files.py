"""models/files.py: atomic writes that never replace a read-only file and keep a file's mode, and
folders renamed into place whole."""
import json
import os

import pytest

from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.files import replace_folder, write_atomic, write_json
from squeezeroll.tools.cli import main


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
