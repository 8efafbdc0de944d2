"""The jaw motion of a plan, from an open gripper to the final grasp, phase by phase.

Every phase gives each jaw axis a mode (docs/conventions.md frames: the lower jaw moves along y,
the upper along x):

- ``position``: the axis follows ``displacement`` (part units, jaw frame, relative to where
  the axis is when the phase starts) along a smooth ``profile``.
- ``compliant``: the axis applies a constant ``force_N`` along +axis (the lower jaw's preload
  pushes up, into the part) with viscous ``damping_N_s`` (N s / part unit), and goes wherever
  the part lets it.  A *push* is a compliant lower jaw whose damping is the preload over the
  squeeze speed: it closes a free gap at that speed, never faster, and pushes with the whole
  preload where the part stops it (a guarded close that needs no distance).

Phases, in order (the paper's primitives, Fig. 3):
1. ``approach``: the lower jaw closes from the open gap (the part's widest width + clearance)
   to just above the widest width, fast; no contact is possible yet.
2. ``grasp``: a push.  When the plan starts with a squeeze (start ``any``, or ``edges`` plans
   that do) this *is* the grasp squeeze: the upper jaw is compliant and the part turns to the
   state of its basin.  When it starts with a roll (start ``edges``) the upper jaw holds its
   position, so the part is gripped in the edge orientation it starts in (that needs the
   friction the roll needs there).
3. per roll: ``roll`` (the upper jaw moves by -x: x > 0 moves it LEFT, at most at the roll's
   own speed limit ``TrajectoryConfig.roll_vmax`` when one is given; the lower jaw compliant
   with the preload), then ``squeeze`` (a push, the upper jaw compliant).
4. after every motion a ``settle`` phase holds the modes for ``settle_s``.

Why a squeeze is a push and not a position ramp with a force limit: where the force
cannot turn the part as fast as a ramp asks (near a maximum of d) the ramp's jaw falls behind
it, and where it can again the jaw catches up, pushing with the whole preload, and spins the
part faster than it rolls when the ramp takes hold again: the part leaves both jaws and may
land past a shallow rim.  A push has no position to catch up.

Lengths are part units, time s, force N.  Position commands are relative so that a controller
(or the simulation) can play them back after a compliant phase left the axis anywhere.
"""
from dataclasses import dataclass

import numpy as np

from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.planner.replay import orientations_before, start_orientations
from squeezeroll.trajectories.config import TrajectoryConfig, resolve
from squeezeroll.trajectories.dynamic_need import binding_landings
from squeezeroll.trajectories.profiles import make_profile, make_stopping_profile

AXES = ("lower", "upper")
MODES = ("position", "compliant")
PHASE_KINDS = ("approach", "grasp", "roll", "squeeze", "settle")
#: Relative tolerance of the limit check.
LIMIT_TOL = 1e-9
#: A squeeze phase lasts this many times the longest quasi-static squeeze (squeeze_time).
SQUEEZE_TIME_MARGIN = 1.5


@dataclass(frozen=True)
class AxisCommand:
    """One axis in one phase.  displacement: part units (position mode; relative to the axis's
    position at the phase start).  profile: profiles.Profile or None (a hold).  force_N: the
    compliant force along +axis.  damping_N_s: the compliant axis's viscous damping, N s / part
    unit."""
    mode: str
    displacement: float = 0.0
    profile: object = None
    force_N: float = 0.0
    damping_N_s: float = 0.0

    def position(self, tau):
        """Commanded displacement, velocity, acceleration at phase time ``tau`` (s), part units."""
        if self.profile is None:
            z = np.zeros_like(np.asarray(tau, dtype=float))
            return z, z, z
        p, v, a, _ = self.profile.evaluate(tau)
        return p, v, a

    def to_dict(self):
        return {"mode": self.mode, "displacement": self.displacement,
                "profile": None if self.profile is None else self.profile.to_dict(),
                "force_N": self.force_N, "damping_N_s": self.damping_N_s,
                "relative": True}


@dataclass(frozen=True)
class Phase:
    """A phase of the trajectory: [t0, t1] s; op: the plan operation (0-based) it belongs to, or
    None for the approach; label: what a person reads; lower, upper: AxisCommand."""
    index: int
    kind: str
    op: int | None
    label: str
    t0: float
    t1: float
    lower: AxisCommand
    upper: AxisCommand

    @property
    def duration(self):
        return self.t1 - self.t0

    @property
    def active_axis(self):
        """The axis that moves under position control (``lower`` / ``upper``), else the one that
        holds a position, else the one that pushes (compliant with a force), else None."""
        moving = [a for a in AXES if getattr(self, a).mode == "position" and getattr(self, a).displacement != 0.0]
        holding = [a for a in AXES if getattr(self, a).mode == "position"]
        pushing = [a for a in AXES if getattr(self, a).mode == "compliant" and getattr(self, a).force_N != 0.0]
        return (moving or holding or pushing or [None])[0]

    def axis(self, name):
        return getattr(self, name)

    def to_dict(self):
        return {"index": self.index, "kind": self.kind, "op": self.op, "label": self.label, "t0_s": self.t0,
                "t1_s": self.t1, "active_axis": self.active_axis, "lower": self.lower.to_dict(),
                "upper": self.upper.to_dict()}


@dataclass
class JawTrajectory:
    """The trajectory of a plan.  part, mech: the plan's Part and Mechanics.  start: the plan's
    start convention; starts: (P,) the start orientations (rad) it covers; operations: the
    plan's operations.  y_open: the lower jaw's face height at t = 0 (part units; the upper
    jaw's face is at y = 0 and the part touches it).  d_min, d_max: the narrowest and widest
    grasp widths (part units).  resolved: ResolvedTrajectoryConfig."""
    part: object
    mech: object
    start: str
    starts: np.ndarray
    operations: list
    final_states: list
    phases: list
    config: TrajectoryConfig
    resolved: object
    y_open: float
    d_min: float
    d_max: float

    @property
    def duration(self):
        return self.phases[-1].t1 if self.phases else 0.0

    def phase_at(self, t):
        """Index of the phase running at time(s) t (the last one from its end on)."""
        t1 = np.array([p.t1 for p in self.phases])
        return np.minimum(np.searchsorted(t1, np.asarray(t, dtype=float), side="right"), len(self.phases) - 1)

    def limit_check(self):
        """Peak |v|, |a|, |j| of each axis's commanded motion against the limits (part units)."""
        r = self.resolved
        limits = {"vmax": r.vmax, "amax": r.amax, "jmax": r.jmax}
        out = {"limits": limits, "axes": {}, "ok": True}
        for axis in AXES:
            peaks = np.zeros(3)
            for ph in self.phases:
                cmd = ph.axis(axis)
                if cmd.profile is not None:
                    peaks = np.maximum(peaks, cmd.profile.peaks())
            ok = bool(all(p <= lim * (1 + LIMIT_TOL) for p, lim in zip(peaks, limits.values())))
            out["axes"][axis] = {"peak_v": float(peaks[0]), "peak_a": float(peaks[1]), "peak_j": float(peaks[2]),
                                 "ok": ok}
            out["ok"] = out["ok"] and ok
        return out


def grasp_widths(mech):
    """(d_min, d_max): the jaw distance of the narrowest state and of the widest orientation
    (the largest maximum of d), part units."""
    return float(np.min(mech.jaw_distance(mech.state_theta))), float(np.max(mech.jaw_distance(mech.max_theta)))


def push_damping(resolved):
    """N s / part unit: a push's damping, the preload over the squeeze speed."""
    return resolved.preload_N / resolved.guarded_vmax


def squeeze_seconds_per_rad(mech, path, *, damping_N_s, force_N, speed):
    """dt / dtheta (s / rad, same shape as ``path``) of a push squeezing the part along the
    orientations ``path`` (rad, each row one monotone path; the last axis is along it).

    The lower jaw pushes with ``force_N`` through a damper that stops it at ``speed`` (part
    units / s; its damping force_N / speed); the compliant upper jaw resists with ``damping_N_s``
    (N s / part unit).  Rolling without slip, a turn at omega closes the gap at |d'| omega and
    moves the upper jaw at d omega, so the push's power balances both dampers:
    ``force |d'| omega = (force / speed) (|d'| omega)^2 + damping (d omega)^2``, and
    ``dt / dtheta = |d'| / speed + damping d^2 / (force |d'|)``.  The slope |d'| is floored at
    1e-3 x d: a part balanced on a maximum of d leaves it in its own time.
    """
    path = np.asarray(path, dtype=float)
    d = np.asarray(mech.jaw_distance(path.ravel()), dtype=float).reshape(path.shape)
    slope = np.maximum(np.abs(np.gradient(d, axis=-1) / np.gradient(path, axis=-1)), 1e-3 * d)
    return slope / speed + damping_N_s * d * d / (force_N * slope)


#: Squeeze paths evaluated together by squeeze_time (bounds its memory: block x samples floats).
SQUEEZE_TIME_BLOCK = 512
#: Samples of a squeeze path (squeeze_time, prediction).
SQUEEZE_PATH_SAMPLES = 400


def squeeze_time(mech, theta, *, damping_N_s, force_N, speed, samples=SQUEEZE_PATH_SAMPLES):
    """Longest time (s) a push takes to squeeze the orientations ``theta`` (rad) to their states
    (squeeze_seconds_per_rad: force_N, speed, the upper jaw's damping_N_s)."""
    th = np.unique(np.round(np.asarray(theta, dtype=float), 12))
    target = np.asarray(mech.squeeze_theta(th), dtype=float)
    moving = np.abs(target - th) >= 1e-12
    worst = 0.0
    for lo in range(0, int(moving.sum()), SQUEEZE_TIME_BLOCK):  # every path of a block at once
        a, b = th[moving][lo:lo + SQUEEZE_TIME_BLOCK], target[moving][lo:lo + SQUEEZE_TIME_BLOCK]
        path = np.linspace(a, b, samples, axis=1)  # (K, samples) rad
        rate = squeeze_seconds_per_rad(mech, path, damping_N_s=damping_N_s, force_N=force_N, speed=speed)
        seconds = np.sum(0.5 * (rate[:, 1:] + rate[:, :-1]) * np.abs(np.diff(path, axis=1)), axis=1)
        worst = max(worst, float(seconds.max()))
    return worst


def build_trajectory(plan, mech, config=None, *, starts=None):
    """JawTrajectory of ``plan`` (planner.plan.Plan) with Mechanics ``mech``.

    starts: the start orientations (rad) its squeezes must cover (default: the plan's start
    convention, planner.replay.start_orientations).  Raises SqueezeRollError for a plan whose
    start is ``any`` but does not begin with the grasp squeeze.
    """
    config = config or TrajectoryConfig()
    if not isinstance(config, TrajectoryConfig):
        raise SqueezeRollError(f"build_trajectory: 'config' must be a TrajectoryConfig; given {type(config).__name__}.")
    ops = list(plan.operations)
    if not ops:
        raise SqueezeRollError("build_trajectory: the plan has no operation to execute.")
    if plan.start == "any" and ops[0].kind != "squeeze":
        raise SqueezeRollError("build_trajectory: a plan for start 'any' must begin with the grasp squeeze; "
                               f"given {ops[0].kind!r} first.")
    stops = {}
    traj = _build(plan, mech, config, starts, stops)
    if config.landing_allowance is None:
        return traj
    # Stops where the trajectory without them lands too hard; a stopped roll is simulated with a
    # shorter step (sim_config.py), which raises the other landings' simulated need, so stop
    # those too until none is left (the stops only grow: a fixed point within the landings).
    while True:
        more = binding_landings(traj, config.landing_allowance)
        grown = {i: sorted(set(stops.get(i, [])) | set(t)) for i, t in more.items()}
        if all(len(grown[i]) == len(stops.get(i, [])) for i in grown):
            return traj
        stops = grown
        traj = _build(plan, mech, config, starts, stops)


def _build(plan, mech, config, starts, stops):
    """build_trajectory with the rolls coming to rest at ``stops`` ({operation index: jaw travels})."""
    ops = list(plan.operations)
    r = resolve(config, plan.part)
    theta0 = np.asarray(start_orientations(mech, plan.start) if starts is None else starts, dtype=float)
    before, _ = orientations_before(mech, ops, theta0)
    d_min, d_max = grasp_widths(mech)
    roll_vmax = _roll_speed_limits(config, ops, r.vmax)
    N = r.preload_N
    phases = []

    def profile(distance, vmax):
        return make_profile(r.profile, distance, vmax, r.amax, r.jmax)

    def add(kind, op, label, lower, upper, duration):
        t0 = phases[-1].t1 if phases else 0.0
        phases.append(Phase(len(phases), kind, op, label, t0, t0 + duration, lower, upper))

    def settle(op, label):
        last = phases[-1]
        add("settle", op, f"settle after {label}", _hold(last.lower), _hold(last.upper), r.settle_s)

    compliant_upper = AxisCommand("compliant", force_N=0.0, damping_N_s=r.damping_N_s)
    held_upper = AxisCommand("position")
    compliant_lower = AxisCommand("compliant", force_N=N, damping_N_s=r.damping_N_s)
    push = AxisCommand("compliant", force_N=N, damping_N_s=push_damping(r))

    def squeeze_duration(theta, free_gap=0.0):
        """The push's time to close ``free_gap`` (part units; at least the approach margin) at the
        squeeze speed, and to squeeze ``theta`` to their states, that with the margin."""
        rolling = squeeze_time(mech, theta, damping_N_s=r.damping_N_s, force_N=N, speed=r.guarded_vmax)
        return max(free_gap, r.approach_margin) / r.guarded_vmax + SQUEEZE_TIME_MARGIN * rolling

    first_squeeze = ops[0].kind == "squeeze"
    upper0 = compliant_upper if first_squeeze else held_upper
    approach = r.clearance - r.approach_margin
    add("approach", None, "approach: the lower jaw closes to just below the part's widest width",
        AxisCommand("position", displacement=approach, profile=profile(approach, r.vmax)), upper0,
        profile(approach, r.vmax).duration)
    label = ("grasp squeeze (operation 1): the lower jaw pushes with the grasp force, the upper jaw compliant"
             if first_squeeze else "grasp in the start orientation: the lower jaw pushes, the upper jaw holds")
    free_gap = d_max + r.approach_margin - float(np.min(mech.jaw_distance(theta0)))
    add("grasp", 0 if first_squeeze else None, label, push, upper0,
        squeeze_duration(theta0 if first_squeeze else theta0[:0], free_gap))
    settle(0 if first_squeeze else None, "the grasp")
    for i, op in enumerate(ops):
        if op.kind == "squeeze":
            if i == 0:
                continue
            add("squeeze", i, f"squeeze (operation {i + 1})", push, compliant_upper, squeeze_duration(before[:, i]))
            settle(i, f"squeeze {i + 1}")
            continue
        x = op.x
        u = plan.part.units
        move = AxisCommand("position", displacement=-x, profile=make_stopping_profile(
            r.profile, -x, stops.get(i, ()), roll_vmax[i], r.amax, r.jmax))
        add("roll", i, f"roll by x = {x:+.4g} {u} (operation {i + 1}): the upper jaw moves "
            f"{'left' if x > 0 else 'right'}, the lower jaw compliant", compliant_lower, move, move.profile.duration)
        settle(i, f"roll {i + 1}")
        theta_end = mech.roll_theta(before[:, i], x)
        add("squeeze", i, f"squeeze ending roll {i + 1}: the lower jaw pushes, the upper jaw compliant", push,
            compliant_upper, squeeze_duration(theta_end))
        settle(i, f"the squeeze of roll {i + 1}")
    return JawTrajectory(part=plan.part, mech=mech, start=plan.start, starts=theta0, operations=ops,
                         final_states=list(plan.final_states), phases=phases, config=config, resolved=r,
                         y_open=-(d_max + r.clearance), d_min=d_min, d_max=d_max)


def _roll_speed_limits(config, ops, vmax):
    """{operation index: speed limit} of each roll (part units / s): config.roll_vmax in plan order, else vmax."""
    rolls = [i for i, op in enumerate(ops) if op.kind == "roll"]
    if config.roll_vmax is None:
        return {i: vmax for i in rolls}
    if len(config.roll_vmax) != len(rolls):
        raise SqueezeRollError(f"TrajectoryConfig: 'roll_vmax' gives {len(config.roll_vmax)} speed(s) for a plan with "
                               f"{len(rolls)} roll(s).")
    fast = [v for v in config.roll_vmax if v > vmax * (1 + LIMIT_TOL)]
    if fast:
        raise SqueezeRollError(f"TrajectoryConfig: 'roll_vmax' {fast[0]:g} exceeds the speed limit vmax {vmax:g}.")
    return dict(zip(rolls, config.roll_vmax))


def _hold(cmd):
    """The same mode holding still: a position axis keeps its end point."""
    if cmd.mode == "compliant":
        return cmd
    return AxisCommand("position", force_N=cmd.force_N)
