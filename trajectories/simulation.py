"""Simulate a jaw trajectory in Drake from many start orientations, and judge the outcome.

``simulate_starts`` runs each start on its own one-gripper diagram, spread over worker
processes (both cores); ``simulate_gang`` runs N grippers in one diagram, all driven by the
same command, each holding a part in its own start orientation.  Each run returns the logged
motion (part units, rad, N) and a StartResult: the simulated final orientation against the
state the plan predicts (planner.replay), and the slip at both jaws in every operation
(slip.py).  A start is ``ok`` when it ends in the predicted state (within the angle
tolerance) and nothing slipped where friction has to hold: wherever the upper jaw is position
controlled (rolls, their settling, a held grasp).  Slip is judged twice: by how far a contact
moved (a burst in a short window, or an operation's total, above SAP's creep), and, in the
rolls and their settling, by the contact forces: a jaw's contact *slides* in a step whose
tangential force reaches mu x its normal force (slip.friction_used).  A landing's impulse can
make a contact slide for a step or two by far less than a burst; the forces see it, the distance
does not.  A squeeze, with the upper jaw compliant, may slide (it is the paper's
frictionless grasp); its slip is reported, not judged.
"""
import math
import time
from dataclasses import dataclass, field

import numpy as np

from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.mechanics import wrap_angle
from squeezeroll.models.part import part_diagonal
from squeezeroll.models.workers import default_workers, parallel_map, run_tasks
from squeezeroll.planner.replay import replay
from squeezeroll.trajectories.sim_config import SimulationConfig, resolve_simulation
from squeezeroll.trajectories.slip import contact_slip, friction_used

#: A vertex this close to a jaw's face (fraction of the diagonal) touches it.
TOUCH_TOL = 1e-3
#: A jaw's contact slides in a step whose friction used is at least (1 - SLIDE_TOL) x mu.  SAP
#: puts a sliding contact's force on its friction cone (to round-off) and a sticking one inside
#: it: the largest sticking ratio measured on the landings of tools/bench/sim_unseen.py is
#: 0.95 mu.
SLIDE_TOL = 1e-4
#: A jaw pressing with less than this fraction of the preload does not grip: the friction used is
#: judged in the rolls and their settling (where the certificate states each roll's need) in steps
#: where both jaws grip.  A held grasp is judged by distance only: the jaw meeting a part that
#: rests against the upper jaw is an impact, outside the quasi-static model.
MIN_NORMAL_FRACTION = 1e-3


@dataclass
class RunLog:
    """Logged motion of one gripper, part units: times (T,) s; part_x, part_y, theta (rad);
    lower_y, upper_x (jaw positions); lower_force_N, upper_force_N: the generalized contact
    force on each jaw's joint (N); part_force_N: (T, 2) the contact force on the part, jaw frame
    (N); phase: (T,) the phase of each sample."""
    times: np.ndarray
    part_x: np.ndarray
    part_y: np.ndarray
    theta: np.ndarray
    lower_y: np.ndarray
    upper_x: np.ndarray
    lower_force_N: np.ndarray
    upper_force_N: np.ndarray
    part_force_N: np.ndarray
    phase: np.ndarray


@dataclass
class StartResult:
    """The outcome of one start.  Angles rad unless _deg; lengths part units.

    slip: (phases, 2) slip per phase at the lower and upper jaw.  op_slip: per plan operation,
    the judged slip (lower, upper) in total, compared with op_slip_limit; op_burst: its largest
    burst (within the window), compared with slip_limit.  grip_lost: (phase, kind) of the rolls
    (and their settling) in which a jaw touched the part nowhere for a sample; flew: the squeezes
    in which neither jaw touched it.  op_states: (simulated, planned) state after each
    operation.  op_friction: per plan operation, the largest friction used (lower, upper) in its
    rolls and their settling where both jaws grip (slip.friction_used; 0 where nothing is
    judged); op_slides: how many of those steps slid at each jaw (the force on the friction
    cone).  diverged: the solver's message if the run stopped early.  phase_ops: the plan
    operation of each phase (phase_operations).
    """
    theta0: float
    predicted_state: int
    predicted_theta: float
    final_theta: float
    final_state: int
    angle_error_deg: float
    slip: np.ndarray
    op_slip: list
    op_burst: list
    slip_limit: float
    op_slip_limit: float
    grip_lost: list
    flew: list
    op_states: list
    in_state: bool
    slipped: bool
    diverged: str | None
    sim_time_s: float
    wall_time_s: float
    log: RunLog | None = None
    phase_ops: tuple = ()
    op_friction: list = field(default_factory=list)
    op_slides: list = field(default_factory=list)

    @property
    def ok(self):
        return self.in_state and not self.slipped and self.diverged is None

    @property
    def failure(self):
        """Why the start failed, in words (None when ok): the solver, a lost grip, slip (a burst),
        creep (an operation's total), a slide (the contact force on the friction cone), or the
        kinematics (the first operation whose simulated state differs from the plan's, with
        nothing slipping; a squeeze that threw the part off both jaws is named)."""
        if self.ok:
            return None
        if self.diverged:
            return f"solver: {self.diverged}"
        # The first operation that goes wrong names the failure: a squeeze that ends in the wrong
        # state makes the next roll start where the plan does not hold the part.
        for i, (burst, total) in enumerate(zip(self.op_burst, self.op_slip)):
            lost = [(k, kind) for k, kind in self.grip_lost if self.phase_ops[k] == i]
            if lost:
                return "lost grip in " + ", ".join(f"{kind} (phase {k + 1})" for k, kind in lost)
            if max(burst) > self.slip_limit:
                return f"slip in operation {i + 1}: a burst of {max(burst):.3g} > {self.slip_limit:.3g}"
            if max(total) > self.op_slip_limit:
                return f"creep in operation {i + 1}: {max(total):.3g} in total > {self.op_slip_limit:.3g}"
            slides = self.op_slides[i] if i < len(self.op_slides) else (0, 0)
            if max(slides) > 0:
                jaw = "lower" if slides[0] >= slides[1] else "upper"
                return (f"slide in operation {i + 1}: the {jaw} jaw's contact force on its friction cone in "
                        f"{max(slides)} step(s) (a burst of {max(burst):.3g})")
            s, p = self.op_states[i] if i < len(self.op_states) else (None, None)
            if s != p:
                thrown = "; ".join(f"{kind} (phase {k + 1})" for k, kind in self.flew)
                what = f"operation {i + 1} ends in state {s}, the plan in {p}"
                return f"kinematics: {what}" + (f"; thrown off both jaws in {thrown}" if thrown else "")
        return f"off the state by {self.angle_error_deg:.3g} deg"

    def to_dict(self):
        return {"theta0": self.theta0, "predicted_state": self.predicted_state,
                "predicted_theta": self.predicted_theta, "final_theta": self.final_theta,
                "final_state": self.final_state, "angle_error_deg": self.angle_error_deg,
                "op_slip": [{"lower": float(a), "upper": float(b)} for a, b in self.op_slip],
                "op_slip_burst": [{"lower": float(a), "upper": float(b)} for a, b in self.op_burst],
                "slip_per_phase": self.slip.tolist(), "slip_limit": self.slip_limit,
                "op_slip_limit": self.op_slip_limit,
                "op_friction_used": [{"lower": float(a), "upper": float(b)} for a, b in self.op_friction],
                "op_slides": [{"lower": int(a), "upper": int(b)} for a, b in self.op_slides],
                "grip_lost": [{"phase": i, "kind": k} for i, k in self.grip_lost],
                "flew": [{"phase": i, "kind": k} for i, k in self.flew],
                "op_states": [{"simulated": a, "planned": b} for a, b in self.op_states],
                "failure": self.failure, "in_state": self.in_state,
                "slipped": self.slipped, "diverged": self.diverged, "ok": self.ok, "sim_time_s": self.sim_time_s,
                "wall_time_s": self.wall_time_s}


@dataclass
class SimulationReport:
    """All starts of one simulation: results, the setup, wall time (s, whole run) and workers."""
    results: list
    setup: object
    wall_time_s: float
    workers: int
    gang: bool = False

    @property
    def ok(self):
        return all(r.ok for r in self.results)

    @property
    def sim_time_s(self):
        return float(sum(r.sim_time_s for r in self.results)) if not self.gang else \
            (self.results[0].sim_time_s if self.results else 0.0)

    @property
    def real_time_factor(self):
        """Simulated seconds per wall second (over all starts; a gang counts its time once)."""
        return self.sim_time_s / self.wall_time_s if self.wall_time_s > 0 else math.inf


def judged_phases(traj):
    """(phases,) bool: the phases where friction must hold (the upper jaw position controlled)."""
    return np.array([ph.upper.mode == "position" for ph in traj.phases])


def gripped_phases(traj):
    """(phases,) bool: the rolls and their settling, where both jaws must touch the part throughout."""
    kinds = [ph.kind for ph in traj.phases]
    return np.array([k == "roll" or (k == "settle" and i > 0 and kinds[i - 1] == "roll") for i, k in enumerate(kinds)])


def run_rig(rig, traj, thetas):
    """Play ``traj`` on the rig's grippers from orientations ``thetas`` (one per gripper).
    Returns (logs, diverged message or None, simulated time s, wall time s)."""
    from pydrake.systems.analysis import Simulator
    setup = rig.setup
    s = setup.scale.scene_per_part
    simulator = Simulator(rig.diagram)
    context = simulator.get_mutable_context()
    context.SetTime(0.0)
    for k, th in enumerate(thetas):
        rig.set_initial_state(context, k, float(th), traj.y_open)
    bases = [{"lower": traj.y_open * s, "upper": 0.0} for _ in thetas]
    previous = None
    diverged = None
    t_wall = time.perf_counter()
    for ph in traj.phases:
        if previous is not None:
            for k in range(len(thetas)):
                measured = rig.axis_positions(context, k)
                for axis in ("lower", "upper"):
                    before = previous.axis(axis)
                    bases[k][axis] = (bases[k][axis] + before.displacement * s if before.mode == "position"
                                      else measured[axis])
        rig.apply_phase(context, ph, bases)
        if previous is None:
            simulator.Initialize()
        try:
            simulator.AdvanceTo(ph.t1)
        except RuntimeError as exc:
            diverged = f"{str(exc).splitlines()[0]} (phase {ph.index}: {ph.kind})"
            break
        previous = ph
    wall = time.perf_counter() - t_wall
    logs = [_read_log(rig, k, context, traj) for k in range(len(thetas))]
    return logs, diverged, float(context.get_time()), wall


def _read_log(rig, k, context, traj):
    g = rig.grippers[k]
    scene = g.scene
    s = rig.setup.scale.scene_per_part
    log = g.state_log.FindLog(context)
    t = np.asarray(log.sample_times())
    X = np.asarray(log.data())
    i_part = scene.part_joint.position_start()
    f = np.asarray(g.force_log.FindLog(context).data())
    # The gripper instance's generalized forces follow its joints' velocity order.
    starts = {"lower": scene.lower_jaw_joint.velocity_start(), "upper": scene.upper_jaw_joint.velocity_start()}
    order = {a: sorted(starts.values()).index(v) for a, v in starts.items()}
    f_part = np.asarray(g.part_force_log.FindLog(context).data())  # the planar joint's (x, y, theta)
    nf = min(f.shape[1], X.shape[1], f_part.shape[1])

    def force(axis):
        return np.asarray(rig.setup.scale.force_to_N(f[order[axis], :nf]))
    return RunLog(times=t[:nf], part_x=X[i_part, :nf] / s, part_y=X[i_part + 1, :nf] / s, theta=X[i_part + 2, :nf],
                  lower_y=X[scene.lower_jaw_joint.position_start(), :nf] / s,
                  upper_x=X[scene.upper_jaw_joint.position_start(), :nf] / s,
                  lower_force_N=force("lower"), upper_force_N=force("upper"),
                  part_force_N=np.asarray(rig.setup.scale.force_to_N(f_part[:2, :nf])).T,
                  phase=traj.phase_at(t[:nf] - 1e-12))


def roll_speeds(traj):
    """(ops,) the peak speed (part units / s) of each roll's jaw motion; vmax for a squeeze."""
    speeds = np.full(len(traj.operations), traj.resolved.vmax)
    for ph in traj.phases:
        if ph.kind == "roll":
            speeds[ph.op] = float(ph.upper.profile.peaks()[0])
    return speeds


def phase_operations(traj):
    """(phases,) the plan operation of each phase; the approach and a held grasp count for the first."""
    return np.array([0 if ph.op is None else ph.op for ph in traj.phases])


def judge(traj, config, theta0, log, diverged, sim_time, wall, predicted_state):
    """StartResult of one run."""
    mech = traj.mech
    diag = part_diagonal(traj.part)
    dt = max(float(np.median(np.diff(log.times))), 1e-12) if len(log.times) > 1 else 1.0
    op_of = phase_operations(traj)
    window_s = config.slip_window * diag / roll_speeds(traj)[op_of]  # the same travel at every roll speed
    contact = contact_slip(traj.part.hull, log.part_x, log.part_y, log.theta, log.lower_y, log.upper_x,
                           log.phase, len(traj.phases), TOUCH_TOL * diag, np.round(window_s / dt),
                           upper_tilt_rad=config.jaw_tilt_rad)
    slip, burst, lost = contact.total, contact.burst, contact.lost
    judged = judged_phases(traj)
    gripped = gripped_phases(traj)
    grip_lost = [(ph.index, ph.kind) for ph in traj.phases if gripped[ph.index] and lost[ph.index].any()]
    flew = [(ph.index, ph.kind) for ph in traj.phases if ph.kind == "squeeze" and contact.free[ph.index] > 0]
    used = friction_used(log.lower_force_N, log.upper_force_N, log.part_force_N,
                         MIN_NORMAL_FRACTION * traj.resolved.preload_N, upper_tilt_rad=config.jaw_tilt_rad)
    gripped_now = np.isfinite(used).all(axis=1)  # both jaws press: friction holds the part between them
    used = np.where((gripped[log.phase] & gripped_now)[:, None], used, np.nan)
    sliding = used >= (1.0 - SLIDE_TOL) * config.mu
    op_slip, op_burst, op_friction, op_slides = [], [], [], []
    for i in range(len(traj.operations)):
        sel = (op_of == i) & judged
        op_slip.append(tuple(slip[sel].sum(axis=0)))  # a held grasp's slip counts for the first roll
        op_burst.append(tuple(burst[sel].max(axis=0)) if sel.any() else (0.0, 0.0))
        at = op_of[log.phase] == i
        op_friction.append(tuple(float(np.nanmax(np.append(used[at, j], 0.0))) for j in range(2)))
        op_slides.append(tuple(int(sliding[at, j].sum()) for j in range(2)))
    limit = config.slip_threshold * diag
    op_limit = config.op_slip_threshold * diag
    slipped = (any(max(pair) > limit for pair in op_burst) or any(max(pair) > op_limit for pair in op_slip)
               or bool(grip_lost) or any(max(pair) > 0 for pair in op_slides))
    final = float(log.theta[-1]) if len(log.theta) else float(theta0)
    final_state = int(mech.squeeze(final))
    target = float(mech.state_theta[predicted_state])
    err = math.degrees(float(wrap_angle(final - target)))
    in_state = final_state == predicted_state and abs(err) <= config.angle_tolerance_deg and diverged is None
    return StartResult(theta0=float(theta0), predicted_state=int(predicted_state), predicted_theta=target,
                       final_theta=float(final % (2 * math.pi)), final_state=final_state, angle_error_deg=float(err),
                       slip=slip, op_slip=op_slip, op_burst=op_burst, slip_limit=float(limit),
                       op_slip_limit=float(op_limit), grip_lost=grip_lost, flew=flew,
                       op_states=_operation_states(traj, log, theta0), in_state=bool(in_state),
                       phase_ops=tuple(int(o) for o in op_of), op_friction=op_friction, op_slides=op_slides,
                       slipped=bool(slipped), diverged=diverged, sim_time_s=sim_time, wall_time_s=wall, log=log)


def _operation_states(traj, log, theta0):
    """[(simulated, planned)] state after each operation: the simulated orientation at the end of
    the operation's last phase, squeezed (Mechanics.squeeze), against the plan's replay."""
    mech = traj.mech
    planned = replay(mech, traj.operations, np.array([float(theta0)])).state_after[0]
    out = []
    for i in range(len(traj.operations)):
        last = max(ph.index for ph in traj.phases if ph.op == i)
        at = np.flatnonzero(log.phase == last)
        sim = int(mech.squeeze(float(log.theta[at[-1]]))) if len(at) else -1
        out.append((sim, int(planned[i])))
    return out


def predicted_states(traj, thetas):
    """(P,) the state the plan's kinematics (planner.replay) end each start orientation in."""
    return replay(traj.mech, traj.operations, np.asarray(thetas, dtype=float)).final_state


def run_start(rig, traj, config, theta0, predicted_state):
    """StartResult of ``traj`` played on the one-gripper ``rig`` from ``theta0`` (rad)."""
    logs, diverged, sim_time, wall = run_rig(rig, traj, [theta0])
    return judge(traj, config, theta0, logs[0], diverged, sim_time, wall, predicted_state)


def run_chunk(args):
    """Worker: simulate some starts one by one on one one-gripper rig.  args: (JawTrajectory,
    SimulationConfig, start orientations (rad), keep_logs); returns their StartResults."""
    traj, config, thetas, keep_logs = args
    from squeezeroll.trajectories.sim_rig import Rig
    rig = Rig(resolve_simulation(config, traj), 1)
    out = []
    for th, ps in zip(thetas, predicted_states(traj, thetas)):
        res = run_start(rig, traj, config, th, ps)
        if not keep_logs:
            res.log = None
        out.append(res)
    return out


def simulate_starts(traj, config=None, thetas=None, *, workers=None, keep_logs=False, scheduler=None):
    """SimulationReport of ``traj`` from each start (default: the trajectory's starts), one
    diagram per start, in ``workers`` processes (default: the cores available), or each start a
    task on the Dask cluster at ``scheduler`` (``tcp://host:8786``; models/workers.py run_tasks)."""
    config = config or SimulationConfig()
    thetas = np.asarray(traj.starts if thetas is None else thetas, dtype=float)
    t0 = time.perf_counter()
    if scheduler is not None:
        results = [None] * len(thetas)
        for i, part, error in run_tasks(run_chunk, [(traj, config, thetas[i:i + 1], keep_logs)
                                                     for i in range(len(thetas))], scheduler=scheduler):
            if error is not None:
                raise SqueezeRollError(f"scheduler {scheduler}: the simulation of start {i} failed "
                                       f"({error.__class__.__name__}: {error}).")
            results[i] = part[0]
        return SimulationReport(results=results, setup=resolve_simulation(config, traj),
                                wall_time_s=time.perf_counter() - t0, workers=len(thetas))
    workers = max(1, min(len(thetas), workers or default_workers()))
    chunks = [thetas[i::workers] for i in range(workers)]  # striped: neighbouring starts cost alike
    parts = parallel_map(run_chunk, [(traj, config, c, keep_logs) for c in chunks], workers)
    # Undo the striping so results follow ``thetas``.
    results = [None] * len(thetas)
    for i, part in enumerate(parts):
        for j, res in enumerate(part):
            results[i + j * workers] = res
    return SimulationReport(results=results, setup=resolve_simulation(config, traj),
                            wall_time_s=time.perf_counter() - t0, workers=workers)


def simulate_gang(traj, config=None, thetas=None, *, keep_logs=True):
    """SimulationReport of N grippers in one diagram driven by the same command, gripper k
    holding a part that starts at ``thetas[k]``."""
    from squeezeroll.trajectories.sim_rig import Rig
    config = config or SimulationConfig()
    thetas = np.asarray(traj.starts if thetas is None else thetas, dtype=float)
    t0 = time.perf_counter()
    setup = resolve_simulation(config, traj)
    rig = Rig(setup, len(thetas))
    logs, diverged, sim_time, wall = run_rig(rig, traj, thetas)
    predicted = predicted_states(traj, thetas)
    results = [judge(traj, config, th, log, diverged, sim_time, wall, ps)
               for th, log, ps in zip(thetas, logs, predicted)]
    if not keep_logs:
        for r in results:
            r.log = None
    return SimulationReport(results=results, setup=setup, wall_time_s=time.perf_counter() - t0, workers=1, gang=True)
