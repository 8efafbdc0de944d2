"""examples/pipeline.py (the notebook, in percent format) runs from start to end and writes what it says."""
import os
import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "pipeline.py"


@pytest.mark.slow  # a certificate and a Drake simulation: CI runs it
def test_the_example_notebook_runs(tmp_path):
    env = {**os.environ, "SQUEEZEROLL_EXAMPLE_OUT": str(tmp_path), "MPLBACKEND": "Agg"}
    p = subprocess.run([sys.executable, str(EXAMPLE)], capture_output=True, text=True, timeout=600, env=env,
                       cwd=tmp_path)
    assert p.returncode == 0, p.stdout + p.stderr
    assert "certified for mu = 0.6: True" in p.stdout and "OK; replay" in p.stdout, p.stdout
    for name in ("part.png", "functions.png", "plan.png", "friction.png", "replay.html"):
        assert (tmp_path / name).stat().st_size > 1000, name
