"""Trajectory files for a controller to play back: CSV samples and JSON (the same samples, the
phases with their relative commands, units, limits and the predicted outcome of every start).

Columns (lengths in the part's units, named in the header, e.g. ``upper_x_cmd_um``):
time_s, phase, op (plan operation, 1-based; empty for the approach), kind, active_axis,
upper_mode, lower_mode; per axis the command: position, velocity, acceleration (empty while
the axis is compliant), force_N and damping_N_s_per_<unit> (a compliant axis's force and viscous
damping; 0 while it is position controlled); then the planned positions of both jaws and the
planned part orientation theta_rad (from ``prediction.predict`` for the reference start).

Absolute commanded positions hold for the reference start; a controller uses the phases'
relative commands: each position move is relative to the axis's command at the phase start,
or, after a compliant phase, to its measured position then.
"""
import csv
import io
import math
from pathlib import Path

import numpy as np

from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.files import write_atomic
from squeezeroll.planner.plan_file import tool_version
from squeezeroll.trajectories.dynamic_need import dynamic_need
from squeezeroll.trajectories.jaw_trajectory import AXES
from squeezeroll.trajectories.prediction import predict

SCHEMA_ID = "squeezeroll.trajectory/2"
_AXIS_COORD = {"lower": "y", "upper": "x"}


def column_names(units):
    """CSV header for a part in ``units``."""
    u = units
    cols = ["time_s", "phase", "op", "kind", "active_axis", "upper_mode", "lower_mode"]
    for axis in ("upper", "lower"):
        c = _AXIS_COORD[axis]
        cols += [f"{axis}_{c}_cmd_{u}", f"{axis}_v_cmd_{u}_s", f"{axis}_a_cmd_{u}_s2", f"{axis}_force_N",
                 f"{axis}_damping_N_s_per_{u}"]
    cols += [f"upper_x_{u}", f"lower_y_{u}", "theta_rad"]
    return cols


def sample_times(traj, rate_hz):
    """Uniform times at ``rate_hz`` from 0 to the end (the end included), s."""
    if not (rate_hz > 0 and math.isfinite(rate_hz)):
        raise SqueezeRollError(f"sample_times: 'rate_hz' must be a positive number of samples per second; given {rate_hz!r}.")
    n = int(math.floor(traj.duration * rate_hz + 1e-9))
    t = np.arange(n + 1) / rate_hz
    return t if t[-1] == traj.duration else np.append(t, traj.duration)


def sample(traj, rate_hz, theta0):
    """Columns (dict name -> list) of ``traj`` sampled at ``rate_hz`` for the start ``theta0`` (rad)."""
    t = sample_times(traj, rate_hz)
    pred = predict(traj, theta0, t)
    bounds = predict(traj, theta0)  # positions at the phase ends
    k = traj.phase_at(t)
    cols = {name: [] for name in column_names(traj.part.units)}
    u = traj.part.units
    cols["time_s"] = t.tolist()
    cols["phase"] = k.tolist()
    cols["op"] = [None if traj.phases[i].op is None else traj.phases[i].op + 1 for i in k]
    cols["kind"] = [traj.phases[i].kind for i in k]
    cols["active_axis"] = [traj.phases[i].active_axis or "" for i in k]
    for axis in AXES:
        cols[f"{axis}_mode"] = [traj.phases[i].axis(axis).mode for i in k]
        base = _command_bases(traj, axis, bounds)
        c = _AXIS_COORD[axis]
        q, v, a = np.full(len(t), np.nan), np.full(len(t), np.nan), np.full(len(t), np.nan)
        force, damping = np.zeros(len(t)), np.zeros(len(t))
        for ph in traj.phases:
            sel = k == ph.index
            cmd = ph.axis(axis)
            force[sel] = cmd.force_N
            damping[sel] = cmd.damping_N_s if cmd.mode == "compliant" else 0.0
            if cmd.mode == "position":
                p, vv, aa = cmd.position(t[sel] - ph.t0)
                q[sel], v[sel], a[sel] = base[ph.index] + p, vv, aa
        cols[f"{axis}_{c}_cmd_{u}"] = _listed(q)
        cols[f"{axis}_v_cmd_{u}_s"] = _listed(v)
        cols[f"{axis}_a_cmd_{u}_s2"] = _listed(a)
        cols[f"{axis}_force_N"] = force.tolist()
        cols[f"{axis}_damping_N_s_per_{u}"] = damping.tolist()
    cols[f"upper_x_{u}"] = pred.upper_x.tolist()
    cols[f"lower_y_{u}"] = pred.lower_y.tolist()
    cols["theta_rad"] = pred.theta.tolist()
    return cols


def _command_bases(traj, axis, bounds):
    """Absolute command base of ``axis`` in each phase (part units): the previous command's end
    if the axis was position-controlled, else its planned position at the phase start."""
    start = {"lower": traj.y_open, "upper": 0.0}[axis]
    planned_end = bounds.lower_y_end if axis == "lower" else bounds.upper_x_end
    bases, command, previous_mode = [], start, "position"
    for ph in traj.phases:
        cmd = ph.axis(axis)
        if previous_mode != "position":
            command = planned_end[ph.index - 1] if ph.index else start
        bases.append(command)
        if cmd.mode == "position":
            command = command + cmd.displacement
        previous_mode = cmd.mode
    return bases


def _listed(a):
    return [None if not np.isfinite(x) else float(x) for x in a]


def trajectory_to_dict(traj, *, rate_hz, theta0, plan_path=None):
    """The JSON form: schema, units, frames, config, limit check, phases, predictions, samples."""
    u = traj.part.units
    mech = traj.mech
    per_start = []
    for th in mech.edge_theta:  # every edge orientation (all the starts of ``edges``; samples of ``any``)
        p = predict(traj, th)
        per_start.append({"theta0": float(th), "phase_end_theta": p.theta_end.tolist(),
                          "final_state": p.final_state,
                          "final_theta": float(np.mod(p.theta_end[-1], 2 * np.pi))})
    r = traj.resolved
    return {
        "schema": SCHEMA_ID,
        "generator": {"tool": "squeezeroll", "version": tool_version()},
        "plan": str(plan_path) if plan_path is not None else None,
        "part": {"name": traj.part.name, "units": u, "hull": traj.part.hull.tolist()},
        "units": {"time": "s", "length": u, "velocity": f"{u}/s", "acceleration": f"{u}/s^2", "jerk": f"{u}/s^3",
                  "force": "N", "damping": f"N s/{u}", "angle": "rad"},
        "frames": ("jaw frame: x right, y up; the upper jaw's face is at y = 0 and it moves along x; the lower "
                   "jaw moves along y and lower_y is the height of its face; x > 0 rolls move the upper jaw left"),
        "start": traj.start, "operations": [op.to_dict() for op in traj.operations], "final_states": traj.final_states,
        "states_theta": mech.state_theta.tolist(),
        "config": traj.config.to_dict(),
        "resolved": {"vmax": r.vmax, "amax": r.amax, "jmax": r.jmax, "profile": r.profile,
                     "preload_N": r.preload_N, "clearance": r.clearance, "approach_margin": r.approach_margin,
                     "settle_s": r.settle_s, "guarded_vmax": r.guarded_vmax,
                     "damping_N_s": r.damping_N_s},
        "limit_check": traj.limit_check(),
        "dynamic_need": dynamic_need(traj).to_dict(),
        "duration_s": traj.duration, "y_open": traj.y_open, "d_min": traj.d_min, "d_max": traj.d_max,
        "commands": "relative: a position move is relative to the axis's command at the phase start, or to its "
                    "measured position after a compliant phase; a compliant axis applies its force through its damping",
        "phases": [ph.to_dict() for ph in traj.phases],
        "reference_start": {"theta0": float(theta0)},
        "predictions": per_start,
        "predictions_from": "each edge orientation",
        "rate_hz": rate_hz,
        "samples": sample(traj, rate_hz, theta0),
    }


def read_trajectory(path, plan, mech):
    """The JawTrajectory a trajectory file (its JSON) describes for ``plan``: rebuilt from the
    file's TrajectoryConfig and checked against the file (the same part, operations and phase
    times), so that nothing in the file is taken on trust.  Errors are SqueezeRollError."""
    from squeezeroll.models.files import json_field, read_json
    from squeezeroll.trajectories.config import TrajectoryConfig
    from squeezeroll.trajectories.jaw_trajectory import build_trajectory
    _, json_path = output_paths(path)
    data = read_json(json_path, what="trajectory file")
    where = f"trajectory file {json_path}"
    if not isinstance(data, dict) or data.get("schema") != SCHEMA_ID:
        raise SqueezeRollError(f"{where}: not a {SCHEMA_ID} file.")
    hull_rows = json_field(where, data, "part/hull", list)
    hull = np.array([[json_field(where, data, f"part/hull/{i}/{k}", float) for k in (0, 1)]
                     for i in range(len(hull_rows))]).reshape(-1, 2)
    units = json_field(where, data, "part/units", str)
    ops = json_field(where, data, "operations", list)
    phases = [(json_field(where, data, f"phases/{i}/t0_s", float), json_field(where, data, f"phases/{i}/t1_s", float))
              for i in range(len(json_field(where, data, "phases", list)))]
    try:
        config = TrajectoryConfig.from_dict(json_field(where, data, "config", dict), where=f"{where}: config")
    except SqueezeRollError as exc:
        raise SqueezeRollError(str(exc) if str(exc).startswith(where) else f"{where}: config: {exc}") from None
    if units != plan.part.units:
        raise SqueezeRollError(f"{where}: it is for a part in {units!r}, not the plan's {plan.part.units!r}.")
    if hull.shape != plan.part.hull.shape or \
            not np.allclose(hull, plan.part.hull, rtol=0.0, atol=1e-12 * max(1.0, float(np.abs(hull).max()))):
        raise SqueezeRollError(f"{where}: it is for part {data['part'].get('name')!r}, not the plan's "
                               f"{plan.part.name!r}.")
    if ops != [op.to_dict() for op in plan.operations]:
        raise SqueezeRollError(f"{where}: its operations are not the plan's ({plan.paper_notation()}).")
    traj = build_trajectory(plan, mech, config)
    rebuilt = [(ph.t0, ph.t1) for ph in traj.phases]
    if len(rebuilt) != len(phases) or not np.allclose(rebuilt, phases, rtol=1e-9, atol=1e-12):
        raise SqueezeRollError(f"{where}: its phases do not follow from its config (edited, or written by another "
                               f"version); write it again with 'squeezeroll trajectory'.")
    return traj


def csv_text(samples, units):
    """CSV text of ``samples`` (the dict ``sample`` returns)."""
    names = column_names(units)
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(names)
    for row in zip(*(samples[n] for n in names)):
        w.writerow(["" if v is None else (repr(v) if isinstance(v, float) else v) for v in row])
    return buf.getvalue()


def output_paths(path):
    """(csv, json) paths for the ``-o`` argument: its suffix replaced (or added)."""
    p = Path(path)
    stem = p.with_suffix("") if p.suffix.lower() in (".csv", ".json") else p
    return stem.with_name(stem.name + ".csv"), stem.with_name(stem.name + ".json")


def write_trajectory(traj, path, *, rate_hz, theta0, plan_path=None):
    """Write the CSV and JSON files of ``traj``; returns their paths.  Everything is computed
    before anything is written."""
    import json
    data = trajectory_to_dict(traj, rate_hz=rate_hz, theta0=theta0, plan_path=plan_path)
    text_csv = csv_text(data["samples"], traj.part.units)
    text_json = json.dumps(data, allow_nan=False) + "\n"
    csv_path, json_path = output_paths(path)
    write_atomic(csv_path, text_csv)
    write_atomic(json_path, text_json)
    return csv_path, json_path
