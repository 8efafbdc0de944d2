"""examples/pipeline.py (the notebook, in percent format) runs from start to end and writes what it says:
as a script (``python examples/pipeline.py``, as the README says) and as a notebook (jupytext makes
the .ipynb, nbclient runs it on a Jupyter kernel, as nbmake would)."""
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


@pytest.mark.slow  # the same on a Jupyter kernel: CI runs it
def test_the_example_runs_as_a_notebook(tmp_path, monkeypatch):
    import jupytext
    from nbclient import NotebookClient

    monkeypatch.setenv("SQUEEZEROLL_EXAMPLE_OUT", str(tmp_path))
    monkeypatch.setenv("MPLBACKEND", "Agg")
    nb = jupytext.read(EXAMPLE)
    assert sum(c.cell_type == "markdown" for c in nb.cells) >= 5 and sum(c.cell_type == "code" for c in nb.cells) >= 6
    NotebookClient(nb, timeout=600, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}}).execute()
    text = "".join(o.get("text", "") for c in nb.cells if c.cell_type == "code" for o in c.outputs)
    assert "certified for mu = 0.6: True" in text and "OK; replay" in text, text
    inline = [o["data"]["text/html"] for c in nb.cells if c.cell_type == "code" for o in c.outputs
              if o.get("output_type") == "execute_result" and "text/html" in o.get("data", {})]
    assert inline and "<iframe" in inline[-1] and "replay.html" in inline[-1]
    assert (tmp_path / "replay.html").stat().st_size > 10000
