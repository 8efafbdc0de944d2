"""The library page's example (docs/library.md, "As a library") runs exactly as printed, and
every stage's ``__all__`` names load; the checker alone imports no numerical library."""
import re
import subprocess
import sys
from pathlib import Path

import pytest

LIBRARY_PAGE = Path(__file__).resolve().parents[1] / "docs" / "library.md"
STAGES = ("models", "planner", "verify", "trajectories", "design", "reports")


def library_example():
    text = LIBRARY_PAGE.read_text()
    section = text.split("## As a library", 1)[1].split("\n## ", 1)[0]
    return re.search(r"```python\n(.*?)```", section, re.S).group(1)


@pytest.mark.slow
def test_readme_library_example_runs_as_printed(tmp_path):
    p = subprocess.run([sys.executable, "-c", library_example()], cwd=tmp_path, capture_output=True, text=True,
                       timeout=600)
    assert p.returncode == 0, p.stderr[-2000:]
    lines = p.stdout.splitlines()
    assert lines[0].endswith("certified: True")
    assert float(lines[1].split(":")[1].split()[0]) > 0
    assert lines[2].startswith("simulated start ends where planned: True")
    assert lines[3].startswith("proven for the process: s, r_")
    assert (tmp_path / "pentagon_replay.html").stat().st_size > 10000


@pytest.mark.parametrize("stage", STAGES)
def test_every_public_name_of_a_stage_loads(stage):
    import importlib
    mod = importlib.import_module(f"squeezeroll.{stage}")
    assert mod.__all__ and all(getattr(mod, name) is not None for name in mod.__all__)


def test_the_checker_alone_imports_no_numerical_library():
    code = ("import sys, squeezeroll.verify.checker; print(sorted(m for m in sys.modules if m.split('.')[0] in "
            "('numpy', 'scipy', 'pydrake', 'cvxpy') or m.startswith('squeezeroll.planner') or "
            "m.startswith('squeezeroll.models.') and m != 'squeezeroll.models.lazy'))")
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert p.returncode == 0 and p.stdout.strip() == "[]", p.stdout + p.stderr
