"""``report --simulate``: the trajectories stage's plan simulation (trajectories/run_plan.py,
``simulate_plan_all_starts``: Drake, from every start, with a meshcat replay) as plain data for
the report.  A simulation that fails (a solver error, a bad configuration) is reported, not
raised, so the report still shows everything else.
"""
import dataclasses
import math
import time
from pathlib import Path

import numpy as np

from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.trajectories.run_plan import simulate_plan_all_starts


def jsonable(obj, depth=0):
    """Plain JSON data (numbers, strings, lists, dicts) from the simulation's result."""
    if depth > 6:
        return repr(obj)
    if obj is None or isinstance(obj, (bool, str)):
        return obj
    if isinstance(obj, (int, np.integer)):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        return float(obj) if math.isfinite(obj) else None
    if isinstance(obj, Path):
        return str(obj)
    if isinstance(obj, np.ndarray):
        return jsonable(obj.tolist(), depth + 1) if obj.size <= 10000 else f"array of shape {obj.shape}"
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        return {f.name: jsonable(getattr(obj, f.name), depth + 1) for f in dataclasses.fields(obj)}
    if isinstance(obj, dict):
        return {str(k): jsonable(v, depth + 1) for k, v in obj.items()}
    if isinstance(obj, (list, tuple, set)):
        return [jsonable(v, depth + 1) for v in obj]
    return repr(obj)


def run_simulation(plan, mech, out_dir, *, simulate=simulate_plan_all_starts):
    """Simulate ``plan`` from every start into ``out_dir`` (inside the report folder), the meshcat
    replay as ``out_dir/replay.html``.  ``simulate(plan, mech, meshcat_html=path)`` returns the
    dict of trajectories.run_plan.PlanSimulation.to_dict (a test may pass a stand-in).

    Returns a dict: function, time_s, per_start (list of dicts), ok, html (path relative to
    ``out_dir``'s parent, or None), result (all of it), and error when the simulation failed
    (then ok is False)."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    html_path = out_dir / "replay.html"
    where = f"{simulate.__module__}.{simulate.__qualname__}"
    t0 = time.perf_counter()
    try:
        result = jsonable(simulate(plan, mech, meshcat_html=html_path))
    except (RuntimeError, SqueezeRollError) as exc:  # Drake's solver errors are RuntimeErrors
        return {"function": where, "time_s": time.perf_counter() - t0, "per_start": [], "ok": False,
                "html": None, "error": f"{exc.__class__.__name__}: {exc}"}
    html = html_path.relative_to(out_dir.parent).as_posix() if html_path.is_file() else None
    return {"function": where, "time_s": time.perf_counter() - t0, "per_start": result["per_start"],
            "ok": bool(result["ok"]), "html": html, "result": result}
