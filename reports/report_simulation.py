"""``report --simulate``: the pipeline's simulation run (trajectories/pipeline.py SimulationRun)
as plain data for the report's page and report.json.  A run that failed is shown, not raised,
so the report still shows everything else.
"""
import dataclasses
import math
from pathlib import Path

import numpy as np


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


def simulation_data(run, out_dir):
    """A dict of the SimulationRun ``run``: function, time_s, per_start (list of dicts), ok, html
    (the replay's path relative to the report folder ``out_dir``, or None), result (all of it),
    and error when the simulation failed (then ok is False)."""
    if run.error is not None:
        return {"function": run.function, "time_s": run.time_s, "per_start": [], "ok": False, "html": None,
                "error": run.error}
    result = jsonable(run.result)
    html = None if run.html is None else Path(run.html).relative_to(Path(out_dir)).as_posix()
    return {"function": run.function, "time_s": run.time_s, "per_start": result["per_start"],
            "ok": bool(result["ok"]), "html": html, "result": result}
