"""Fabricated parts in simulation: the yield of a plan over a tolerance class.

The gripper knows only the drawing, so every fabricated part is driven by the nominal plan's
jaw motion (jaw_trajectory.build_trajectory of the plan's part: the same rolls, squeezes and
their durations).  What changes is what lies between the jaws: a member of the class
(verify/tolerance.draw_members: hull vertices moved, edges biased, the upper jaw tilted; half of
them on the class's boundary), in a scene whose upper jaw face is turned by that member's tilt
(models/drake/scene.py).  Each part is simulated from every start of the plan's convention for
*its* geometry (choose_starts on its own Mechanics: start ``edges`` is each of its own edge
orientations between those jaws).

A part is *oriented* when every start ends in the nominal final pose: nearer the nominal final
class than any other state (verify/tolerance.pose_errors, the certificate's own test), whatever
its states are labelled.  A start whose solver stopped is not oriented.  yield = oriented /
parts; the *worst* part is the one whose start ends furthest out, relative to its pose limit
(pose error / limit; 1 or more is out).  Each part is also replayed kinematically
(verify/tolerance.breaks on the member's own Mechanics), so that the simulation can be held
against the certificate part by part.

Each start of each part is one task (models/workers.run_tasks): local processes, or a Dask
cluster.
Angles rad, lengths part units, times s.
"""
import math
import time
from dataclasses import dataclass, replace

import numpy as np

from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.part import make_part
from squeezeroll.models.workers import run_tasks
from squeezeroll.planner.replay import replay, start_orientations
from squeezeroll.trajectories.agreement import resolution_notes
from squeezeroll.trajectories.config import TrajectoryConfig
from squeezeroll.trajectories.jaw_trajectory import build_trajectory
from squeezeroll.trajectories.run_plan import choose_mu, choose_starts
from squeezeroll.trajectories.sim_config import SimulationConfig
from squeezeroll.trajectories.simulation import run_chunk
from squeezeroll.verify.tolerance import DrawnMember, breaks, draw_members, member_mechanics, pose_errors

#: Seed of the fabricated parts drawn from a class.
FABRICATION_SEED = 0
#: Members drawn per requested part before giving up on finding convex ones.
DRAWS_PER_PART = 10


@dataclass
class FabricatedPart:
    """One fabricated part simulated from every start.  member: verify/tolerance.DrawnMember
    (hull part units, nominal numbering; tilt_rad).  results: its StartResults (simulation.py;
    ``in_state`` against the member's own kinematics).  pose_error_rad, limit_rad: (starts,) each
    start's simulated final distance to the nominal final class and that state's pose limit.
    predicted_oriented: the kinematic replay of the member orients it (verify/tolerance.breaks).
    wall_time_s: the simulations of its starts, summed (s, one core each)."""
    index: int
    member: DrawnMember
    results: list
    pose_error_rad: np.ndarray
    limit_rad: np.ndarray
    predicted_oriented: bool
    wall_time_s: float

    @property
    def oriented(self):
        return bool(np.all(self.pose_error_rad < self.limit_rad)) and all(r.diverged is None for r in self.results)

    @property
    def worst_start(self):
        """Index of the start that ends furthest out (a stopped solver first)."""
        return int(np.argmax(self.badness))

    @property
    def badness(self):
        """(starts,) pose error / limit; inf where the solver stopped."""
        return np.where([r.diverged is not None for r in self.results], np.inf, self.pose_error_rad / self.limit_rad)

    def to_dict(self, units):
        k = self.worst_start
        r = self.results[k]
        return {"index": self.index, "hull": self.member.hull.tolist(), "units": units,
                "tilt_rad": self.member.tilt_rad, "on_boundary": self.member.on_boundary, "oriented": self.oriented,
                "predicted_oriented": self.predicted_oriented, "starts": len(self.results),
                "starts_oriented": int(np.sum(self.pose_error_rad < self.limit_rad)),
                "starts_in_own_kinematic_state": int(sum(r.in_state for r in self.results)),
                "worst_start": {"theta0": r.theta0, "final_theta": r.final_theta,
                                "pose_error_rad": float(self.pose_error_rad[k]), "limit_rad": float(self.limit_rad[k]),
                                "in_own_kinematic_state": r.in_state, "failure": r.failure},
                "slipped_starts": int(sum(r.slipped for r in self.results)), "wall_time_s": self.wall_time_s}


def _rank(part):
    """How far out ``part`` ends (its worst pose error / limit), the lower index first on a tie."""
    return float(np.max(part.badness)), -part.index


@dataclass
class FabricatedYield:
    """The fabricated parts of a class simulated with the nominal plan's motion.  tol: the
    ToleranceClass (None for one given part); parts: FabricatedPart list; skipped: members drawn
    that are not strictly convex (outside the class); mu and how it was chosen; wall_time_s: the
    whole run; workers: local processes (or 'dask'); html: the worst part's replay page, or None;
    unresolved: what of the plan the simulation cannot resolve (agreement.resolution_notes of the
    drawing: a part that ends elsewhere there is beyond what the simulation decides)."""
    tol: object
    parts: list
    skipped: int
    seed: int
    mu: float
    mu_source: str
    wall_time_s: float
    workers: object
    units: str
    html: str | None = None
    unresolved: tuple = ()

    @property
    def oriented(self):
        return sum(p.oriented for p in self.parts)

    @property
    def yield_fraction(self):
        return self.oriented / len(self.parts)

    @property
    def worst(self):
        """The part whose start ends furthest out (the first such part on a tie)."""
        return max(self.parts, key=_rank)

    def to_dict(self):
        return {"parts": len(self.parts), "oriented": self.oriented, "yield": self.yield_fraction,
                "worst": self.worst.to_dict(self.units),
                "predicted_oriented": sum(p.predicted_oriented for p in self.parts),
                "agree_with_kinematics": sum(p.predicted_oriented == p.oriented for p in self.parts),
                "class": None if self.tol is None else self.tol.to_dict(), "seed": self.seed,
                "skipped_not_convex": self.skipped, "mu": self.mu, "mu_source": self.mu_source,
                "wall_time_s": self.wall_time_s, "time_per_part_s": self.wall_time_s / len(self.parts),
                "workers": self.workers, "html": self.html, "unresolved": list(self.unresolved),
                "per_part": [p.to_dict(self.units) for p in self.parts]}


def class_members(mech, tol, count, *, seed=FABRICATION_SEED):
    """(members, skipped): the first ``count`` strictly convex, non-degenerate members drawn from
    ``tol`` (verify/tolerance.draw_members) and how many were passed over."""
    members, skipped = [], 0
    for m in draw_members(mech.hull, tol, DRAWS_PER_PART * count, seed=seed):
        if member_mechanics(m.hull, m.tilt_rad) is None:
            skipped += 1
            continue
        members.append(m)
        if len(members) == count:
            return members, skipped
    raise SqueezeRollError(f"only {len(members)} of {DRAWS_PER_PART * count} parts drawn from the class are convex; "
                           f"the class is too wide for this part.")


#: Orientations (over one turn) at which the jaw distances of the parts are compared.
JAW_DISTANCE_SAMPLES = 3600


def reaching_config(plan, mech, members, config):
    """``config`` with the approach and its clearance widened by the largest change of the jaw
    distance (part units) of ``members`` from the nominal ``mech``'s, so that the open gripper
    clears every part and its approach meets none (a squeeze's push closes until the part stops
    it, however wide)."""
    from squeezeroll.trajectories.config import resolve
    theta = np.linspace(0.0, 2 * math.pi, JAW_DISTANCE_SAMPLES, endpoint=False)
    d = mech.jaw_distance(theta)
    extra = max(float(np.max(np.abs(member_mechanics(m.hull, m.tilt_rad).jaw_distance(theta) - d))) for m in members)
    r = resolve(config, plan.part)
    return replace(config, clearance=r.clearance + extra, approach_margin=r.approach_margin + extra)


def given_member(plan, part):
    """The DrawnMember of a fabricated ``part`` (models/part.Part, e.g. the breaking part that
    ``certify --breaking-part`` writes) of ``plan``'s part, between parallel jaws."""
    nominal = plan.part
    where = part.source or part.name
    if part.units != nominal.units:
        raise SqueezeRollError(f"{where}: a fabricated part must be in its plan's units {nominal.units!r}; "
                               f"given {part.units!r}.")
    if len(part.hull) != len(nominal.hull):
        raise SqueezeRollError(f"{where}: a fabricated part must have the {len(nominal.hull)} hull vertices of "
                               f"{nominal.name}; given {len(part.hull)}.")
    hull = np.asarray(part.hull, dtype=float)
    if member_mechanics(hull) is None:
        raise SqueezeRollError(f"{where}: a fabricated part must be a strictly convex polygon whose states and "
                               f"maxima of the jaw distance alternate; given one too close to degenerate.")
    return DrawnMember(hull=hull, tilt_rad=0.0, x_offset=0.0, on_boundary=False)


def member_trajectory(traj, plan, member):
    """(JawTrajectory, starts): the nominal trajectory ``traj`` with ``member`` between the jaws
    (its part, its own Mechanics for the per-start kinematic judgement) and its starts (rad)."""
    mech = member_mechanics(member.hull, member.tilt_rad)
    if mech is None:
        raise SqueezeRollError("a fabricated part must be a strictly convex polygon with the nominal vertex count.")
    p = traj.part
    part = make_part(member.hull, units=p.units, name=f"{p.name}_fabricated", thickness=p.thickness,
                     density=p.density_kg_m3, where=p.source or p.name)
    return replace(traj, part=part, mech=mech), choose_starts(plan, mech, "all")


def simulate_fabricated(plan, mech, *, tol=None, count=None, members=None, seed=FABRICATION_SEED, mu=None,
                        trajectory_config=None, sim_config=None, workers=None, scheduler=None, meshcat_html=None):
    """FabricatedYield of ``plan`` (nominal Mechanics ``mech``) over ``count`` parts drawn from the
    ToleranceClass ``tol`` (seeded), or over the given ``members`` (DrawnMember list).  mu: the
    jaws' friction (None: run_plan.choose_mu of the nominal trajectory).  workers / scheduler:
    local processes / a Dask scheduler address, one start a task.  meshcat_html: write the
    replay of the worst part's worst start there."""
    if tol is not None and tol.jaw_error:
        raise SqueezeRollError("simulate: a jaw error is not simulated (the rolls play as planned); "
                               f"given jaw error {tol.jaw_error!r}.")
    if members is None:
        if not (isinstance(count, int) and count >= 1):
            raise SqueezeRollError(f"--fabricated must be a positive integer; given {count!r}.")
        members, skipped = class_members(mech, tol, count, seed=seed)
    else:
        skipped = 0
    traj = build_trajectory(plan, mech, reaching_config(plan, mech, members, trajectory_config or TrajectoryConfig()))
    mu, source, _ = choose_mu(traj, mu, sim_config)
    base = (sim_config or SimulationConfig()).with_mu(mu)
    rep = replay(mech, plan.operations, start_orientations(mech, plan.start))
    keep = meshcat_html is not None
    tasks, owner, setups = [], [], []
    for i, m in enumerate(members):  # one task per start of each part
        t, thetas = member_trajectory(traj, plan, m)
        config = replace(base, jaw_tilt_rad=m.tilt_rad)
        tasks += [(t, config, thetas[j:j + 1], keep) for j in range(len(thetas))]
        owner += [(i, j) for j in range(len(thetas))]
        setups.append((t, config, len(thetas)))
    t0 = time.perf_counter()
    done = [dict() for _ in members]
    parts, worst_log = [None] * len(members), None
    for k, result, error in run_tasks(run_chunk, tasks, workers=workers, scheduler=scheduler,
                                      preload=("squeezeroll.trajectories.simulation",)):
        i, j = owner[k]
        if error is not None:
            raise SqueezeRollError(f"the simulation of fabricated part {i + 1} from start {j + 1} failed "
                                   f"({error.__class__.__name__}: {error}).")
        done[i][j] = result[0]
        if len(done[i]) < setups[i][2]:
            continue
        results = [done[i][j] for j in range(setups[i][2])]
        poses = np.array([r.final_theta for r in results])
        err, limit = pose_errors(mech, rep, poses)
        parts[i] = FabricatedPart(index=i, member=members[i], results=results, pose_error_rad=err, limit_rad=limit,
                                  predicted_oriented=breaks(plan, mech, rep, members[i].hull, members[i].tilt_rad)
                                  is None, wall_time_s=float(sum(r.wall_time_s for r in results)))
        if keep:  # keep only the worst start of the worst part so far (parts finish in any order)
            if worst_log is None or _rank(parts[i]) > worst_log[0]:
                worst_log = (_rank(parts[i]), i, results[parts[i].worst_start].log)
            for r in results:
                r.log = None
    out = FabricatedYield(tol=tol, parts=parts, skipped=skipped, seed=seed, mu=float(mu), mu_source=source,
                          wall_time_s=time.perf_counter() - t0, units=plan.part.units,
                          workers="dask" if scheduler is not None else workers or "all cores",
                          unresolved=tuple(resolution_notes(plan, mech, base)))
    if keep:
        _record_worst(meshcat_html, plan, out, setups, worst_log)
        out.html = str(meshcat_html)
    return out


def _record_worst(path, plan, out, setups, worst_log):
    """The meshcat page of the worst part's worst start (recording.record_html)."""
    from squeezeroll.trajectories.recording import record_html
    from squeezeroll.trajectories.sim_config import resolve_simulation
    _, i, log = worst_log
    part = out.parts[i]
    traj, config, _ = setups[i]
    k = part.worst_start
    r = part.results[k]
    verdict = "in the nominal final pose" if part.pose_error_rad[k] < part.limit_rad[k] else "OUT of the nominal final pose"
    runs = [(f"fabricated part {i + 1} (tilt {part.member.tilt_rad:.3g} rad): theta0 = {math.degrees(r.theta0):.1f} deg",
             log, f"ends {part.pose_error_rad[k]:.3g} rad from the nominal final class (limit "
                  f"{part.limit_rad[k]:.3g}): {verdict}")]
    what = "class " + ", ".join(f"{name} {v:g}" for name, v in out.tol.to_dict().items() if v) if out.tol else \
        "given part"
    record_html(path, traj, resolve_simulation(config, traj), runs,
                title=f"{plan.part.name}: {plan.paper_notation()}, the worst of {len(out.parts)} fabricated parts "
                      f"({what}), mu = {out.mu:.3g}")
