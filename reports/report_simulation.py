"""``report --simulate``: run the trajectories stage's plan simulation when it exists.

The simulation (Drake, from every start, with a meshcat replay) belongs to
``squeezeroll.trajectories``; this module only finds it, calls it and turns what it returns
into plain data for the report.  It looks, in the package and then in its submodules, for the
first of ``SIMULATOR_NAMES`` and calls it with the keyword arguments among
``plan, mech, part, out_dir, output_dir, html_path, meshcat_html, progress`` that it takes
(a first positional parameter of another name gets the plan).  From the result (a dict, a
dataclass or an object with attributes) it reads the per-start results (``per_start``,
``starts``, ``results`` or ``runs``), the meshcat HTML (``html``, ``html_path``,
``meshcat_html`` or ``replay_html``, else any .html file written into ``out_dir``) and a verdict
(``ok``, ``success``, ``all_ok`` or ``passed``).  Without such a function the report says that
simulation is unavailable and why.
"""
import dataclasses
import importlib
import inspect
import math
import pkgutil
import time
from pathlib import Path

import numpy as np

#: Names of the plan-simulating function looked for in squeezeroll.trajectories, in order.
SIMULATOR_NAMES = ("simulate_plan_all_starts", "simulate_plan_from_all_starts", "simulate_all_starts",
                   "simulate_plan")
PER_START_KEYS = ("per_start", "starts", "results", "runs")
HTML_KEYS = ("html", "html_path", "meshcat_html", "replay_html")
VERDICT_KEYS = ("ok", "success", "all_ok", "passed")


def find_simulator():
    """(function, 'module.name') of the trajectories stage's plan simulator, or (None, reason)."""
    try:
        pkg = importlib.import_module("squeezeroll.trajectories")
    except Exception as exc:  # absent or broken: say so, do not fail the report
        return None, f"squeezeroll.trajectories cannot be imported ({exc.__class__.__name__}: {exc})"
    modules = [pkg]
    errors = []
    for info in pkgutil.iter_modules(getattr(pkg, "__path__", [])):
        try:
            modules.append(importlib.import_module(f"{pkg.__name__}.{info.name}"))
        except Exception as exc:
            errors.append(f"{info.name} ({exc.__class__.__name__})")
    for name in SIMULATOR_NAMES:
        for mod in modules:
            fn = getattr(mod, name, None)
            if callable(fn):
                return fn, f"{mod.__name__}.{name}"
    why = (f"squeezeroll.trajectories has no plan simulator yet (looked for {', '.join(SIMULATOR_NAMES)} in "
           f"{len(modules)} module(s))")
    if errors:
        why += "; could not import " + ", ".join(errors)
    return None, why


def jsonable(obj, depth=0):
    """Plain JSON data from what a simulator returns (numbers, strings, lists, dicts)."""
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
    public = {k: v for k, v in vars(obj).items() if not k.startswith("_")} if hasattr(obj, "__dict__") else None
    return jsonable(public, depth + 1) if public else repr(obj)


def _first(data, keys):
    for k in keys:
        if isinstance(data, dict) and data.get(k) is not None:
            return data[k]
    return None


def run_simulation(plan, mech, out_dir, *, progress=False, simulator=None):
    """Simulate ``plan`` from every start into ``out_dir`` (inside the report folder).

    Returns a dict: available, reason (when not), function, time_s, per_start (list of dicts),
    ok (or None), html (path relative to ``out_dir``'s parent, or None), result (all of it), and
    error when the simulator raised (then ok is False)."""
    fn, where = simulator if simulator is not None else find_simulator()
    if fn is None:
        return {"available": False, "reason": where, "per_start": [], "ok": None, "html": None}
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    offered = {"plan": plan, "mech": mech, "part": getattr(plan, "part", None), "out_dir": out_dir,
               "output_dir": out_dir, "html_path": out_dir / "replay.html", "meshcat_html": out_dir / "replay.html",
               "progress": progress}
    params = inspect.signature(fn).parameters
    args, kwargs = [], {}
    for i, (name, p) in enumerate(params.items()):
        if name in offered and p.kind in (p.POSITIONAL_OR_KEYWORD, p.KEYWORD_ONLY):
            kwargs[name] = offered[name]
        elif i == 0 and p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD) and p.default is p.empty:
            args.append(plan)
    t0 = time.perf_counter()
    try:
        result = fn(*args, **kwargs)
    except Exception as exc:  # the report still shows everything else, and says the simulation failed
        return {"available": True, "function": where, "time_s": time.perf_counter() - t0, "per_start": [],
                "ok": False, "html": None, "error": f"{exc.__class__.__name__}: {exc}"}
    elapsed = time.perf_counter() - t0
    data = jsonable(result)
    per_start = _first(data, PER_START_KEYS) or []
    per_start = [row if isinstance(row, dict) else {"value": row} for row in per_start]
    html = _first(data, HTML_KEYS)
    if html is None:
        found = sorted(out_dir.glob("*.html"))
        html = str(found[0]) if found else None
    if html is not None:
        html = Path(html)
        html = html if html.is_absolute() else (Path.cwd() / html)
        try:
            html = html.resolve().relative_to(out_dir.parent.resolve()).as_posix()
        except ValueError:  # written outside the report folder: not linked (the report stays self-contained)
            html = None
    ok = _first(data, VERDICT_KEYS)
    if ok is None and per_start and all(isinstance(r.get("ok"), bool) for r in per_start):
        ok = all(r["ok"] for r in per_start)
    return {"available": True, "function": where, "time_s": elapsed, "per_start": per_start,
            "ok": None if ok is None else bool(ok), "html": html, "result": data}
