"""Physical agreement: the least friction at which a simulated roll does not slip, against the
contact-wrench bound of verify/contact_wrench.py and the need at speed of verify/landing.py.

One roll = the trajectory of a squeeze and a roll from a state theta0 (the grasp squeeze, the
upper jaw compliant, leaves the part in its state; then it is rolled by x), simulated up to the
end of the roll's settling (the squeezes need no friction).  The simulated threshold is found by
bisection on mu (static = dynamic) inside [lo x the bound, hi x the need at speed]: at each mu
the roll either slips (StartResult.slipped: slip above the threshold or a lost grip) or not.
Rolls run in parallel over worker processes, each bisection in sequence.
"""
import math
from dataclasses import dataclass

import numpy as np

from squeezeroll.planner.operations import Roll, Squeeze
from squeezeroll.planner.plan import Plan
from squeezeroll.trajectories.config import TrajectoryConfig
from squeezeroll.trajectories.jaw_trajectory import build_trajectory
from squeezeroll.trajectories.sim_config import SimulationConfig


@dataclass
class AgreementRow:
    """One roll: part name, theta0 (rad), x (part units), the bound (contact_wrench.roll_friction),
    the need at the roll's speed as simulated (landing.py), the simulated threshold mu_sim (the
    bisection's upper end, which did not slip) and its bracket, the slip at the bracket's ends,
    and the number of simulations."""
    part: str
    theta0: float
    x: float
    bound: float
    closed_form: float
    dynamic: float
    mu_sim: float
    mu_sim_lo: float
    slips_below: bool
    holds_above: bool
    slip_at_lo: float
    slip_at_hi: float
    n_sims: int

    @property
    def relative_error(self):
        """Simulated threshold / the quasi-static bound - 1."""
        return self.mu_sim / self.bound - 1.0

    @property
    def dynamic_error(self):
        """Simulated threshold / the need at speed - 1."""
        return self.mu_sim / self.dynamic - 1.0

    def to_dict(self):
        return {"part": self.part, "theta0": self.theta0, "x": self.x, "bound": self.bound,
                "closed_form": self.closed_form, "dynamic": self.dynamic, "mu_sim": self.mu_sim,
                "mu_sim_lo": self.mu_sim_lo, "relative_error": self.relative_error,
                "dynamic_error": self.dynamic_error, "slips_below": self.slips_below,
                "holds_above": self.holds_above, "slip_at_lo": self.slip_at_lo, "slip_at_hi": self.slip_at_hi,
                "n_sims": self.n_sims}


def state_rolls(part, mech=None):
    """Three rolls of ``part`` to compare: from state 0 forward and backward and from state 1
    forward, each by the middle of the cell just past the state's first threshold (so that the
    part changes state).  Returns [(part, theta0 rad, x part units)]."""
    from squeezeroll.models.mechanics import Mechanics
    mech = mech or Mechanics(part.hull)
    out = []
    for s, sign in ((0, +1), (0, -1), (1, +1)):
        th = float(mech.state_theta[s % mech.num_states])
        t = mech.thresholds(th, 0, 2 * mech.X_rev) if sign > 0 else -mech.thresholds(th, -2 * mech.X_rev, 0)[::-1]
        out.append((part, th, float(sign * 0.5 * (t[0] + t[1]))))
    return out


#: The seed of the random parts the agreement is measured on, and the largest plan need kept.
AGREEMENT_SEED = 2002
AGREEMENT_MAX_NEED = 2.0
#: Wells shallower than this fraction of the diagonal are below what the simulated contact resolves
#: (its compliance and the position loop's error: reports/simulation_agreement.md).
WELL_RESOLUTION = 1e-3


def agreement_plans(count, *, start="edges", seed=AGREEMENT_SEED, max_need=AGREEMENT_MAX_NEED,
                    well_resolution=WELL_RESOLUTION):
    """``count`` (part, mech, plan, note) of random n-gons by the paper's generator, n = 3..12 in
    turn, indices 0, 1, ... of ``seed``, each with its shortest plan for ``start``, keeping those
    whose plan needs friction in (0, max_need].  A plan that relies on a well shallower than
    ``well_resolution`` x diag, or keeps less jaw-error margin than the creep the judge lets pass
    (SimulationConfig.op_slip_threshold x diag), is made again with that min_well_depth and
    min_margin (note says so): the simulation cannot decide it (resolution_notes).  A part
    without such a plan is passed over."""
    from squeezeroll.models.mechanics import Mechanics
    from squeezeroll.models.part import make_part
    from squeezeroll.models.random_part import random_polygon
    from squeezeroll.trajectories.dynamic_need import dynamic_need
    out, index = [], {n: 0 for n in range(3, 13)}
    while len(out) < count:
        for n in range(3, 13):
            while len(out) < count:
                i = index[n]
                index[n] += 1
                part = make_part(random_polygon(n, seed, i), units="um", name=f"{n}-gon #{i}")
                mech = Mechanics(part.hull)
                plan, note = resolvable_plan(part, mech, start, well_resolution)
                if plan is None:
                    continue
                if 0.0 < dynamic_need(build_trajectory(plan, mech)).mu_static <= max_need:
                    out.append((part, mech, plan, note))
                    break
    return out


def resolvable_plan(part, mech, start, well_resolution=WELL_RESOLUTION):
    """(plan, note): the shortest plan of ``part`` for ``start``, or, when the simulation cannot
    decide it (resolution_notes), the plan made again with wells under ``well_resolution`` x diag
    unreliable and the judge's creep (SimulationConfig.op_slip_threshold x diag) as its least
    margin (note "replanned: resolution"); (None, why) when there is no such plan."""
    from squeezeroll.models.errors import SqueezeRollError
    from squeezeroll.models.part import part_diagonal
    from squeezeroll.planner.plan import make_plan
    plan = make_plan(part, start=start, mech=mech)
    if not resolution_notes(plan, mech):
        return plan, ""
    diag = part_diagonal(part)
    try:
        plan = make_plan(part, start=start, mech=mech, min_well_depth=well_resolution * diag,
                         min_margin=SimulationConfig().op_slip_threshold * diag)
    except SqueezeRollError as exc:
        return None, f"no plan the simulation resolves ({exc})"
    if not plan.reaches_one_class or resolution_notes(plan, mech):
        return None, "no plan the simulation resolves"
    return plan, "replanned: resolution"


def resolution_notes(plan, mech, config=None, well_resolution=WELL_RESOLUTION):
    """What of ``plan`` the simulation cannot resolve, in words ([] when nothing): a jaw-error
    margin below the creep the judge passes as no slip (config.op_slip_threshold x diag: a roll
    that creeps that far may cross a threshold the plan keeps nearer), or a well it relies on
    shallower than ``well_resolution`` x diag (the contacts' compliance and the position loop's
    error are of that order)."""
    from squeezeroll.models.part import part_diagonal
    from squeezeroll.models.wells import shallowest_well
    config = config or SimulationConfig()
    diag = part_diagonal(plan.part)
    u = plan.part.units
    notes = []
    margin = plan.jaw_error_margin
    creep = config.op_slip_threshold * diag
    if margin is not None and plan.rolls and margin < creep:
        notes.append(f"the plan keeps {margin:.3g} {u} from a threshold, less than the creep the simulation "
                     f"passes as no slip ({creep:.3g} {u}): a roll may cross it")
    state, depth = shallowest_well(mech, plan.sets, plan.min_well_depth)
    if depth < well_resolution * diag:
        notes.append(f"state {state}'s well is {depth:.3g} {u} deep, below what the simulated contact resolves "
                     f"({well_resolution * diag:.3g} {u}): a squeeze may leave it")
    return notes


def plan_rolls(part, mech, plan):
    """[(part, theta0 rad, x part units)]: every roll of ``plan`` from every distinct orientation
    its replay puts before it (the states of its sets; for start ``edges`` the first roll's
    edge orientations)."""
    from squeezeroll.planner.replay import start_orientations
    from squeezeroll.planner.replay import orientations_before
    before, _ = orientations_before(mech, plan.operations, start_orientations(mech, plan.start))
    out = []
    for i, op in enumerate(plan.operations):
        if op.kind == "roll":
            out += [(part, float(th), float(op.x)) for th in np.unique(np.round(before[:, i], 12))]
    return out


def single_roll_trajectory(part, mech, theta0, x, config=None):
    """The JawTrajectory of ``part`` squeezed in the state it starts in (theta0, rad; the upper
    jaw compliant, as every plan's rolls from a state follow a squeeze) and rolled by x (part
    units), cut after the roll's settling: only the roll needs friction."""
    plan = Plan(part=part, start="any", roll_set="exact", stroke=mech.X_rev, operations=(Squeeze(), Roll(x=x)),
                sets=[[int(mech.squeeze(theta0))], [int(mech.roll_state(theta0, x))]], jaw_error_margin=None,
                symmetry_order=1, mechanical_symmetry_order=2)
    traj = build_trajectory(plan, mech, config or TrajectoryConfig(), starts=[theta0])
    last = max(i for i, ph in enumerate(traj.phases) if ph.kind == "settle" and traj.phases[i - 1].kind == "roll")
    traj.phases = traj.phases[:last + 1]
    return traj


def roll_slip(traj, mu, config):
    """(slipped, largest slip burst / diag) of the roll ``traj`` at friction mu (a diagram per
    mu: friction is a property of the scene's geometry)."""
    from squeezeroll.models.part import part_diagonal
    from squeezeroll.trajectories.sim_config import resolve_simulation
    from squeezeroll.trajectories.sim_rig import Rig
    from squeezeroll.trajectories.simulation import predicted_states, run_start
    cfg = config.with_mu(mu)
    res = run_start(Rig(resolve_simulation(cfg, traj), 1), traj, cfg, traj.starts[0],
                    predicted_states(traj, traj.starts[:1])[0])
    worst = max(max(p) for p in res.op_burst) / part_diagonal(traj.part)
    return (res.slipped or res.diverged is not None), float(worst)


def simulated_threshold(traj, bound, config=None, *, lo=0.8, hi=1.25, iterations=7, dynamic=None):
    """Bisection for the least mu (static = dynamic) at which the roll ``traj`` does not slip,
    inside [lo x ``bound``, hi x ``dynamic``] (``dynamic``, the need at speed, defaults to the
    bound).  Returns a dict with mu_sim (no slip), mu_sim_lo (slip), the slips at the two ends
    (fractions of the diagonal) and the number of simulations."""
    config = config or SimulationConfig()
    a, b = lo * bound, hi * (bound if dynamic is None else max(bound, dynamic))
    slipped_a, slip_a = roll_slip(traj, a, config)
    slipped_b, slip_b = roll_slip(traj, b, config)
    n = 2
    ends = {"slips_below": slipped_a, "holds_above": not slipped_b, "slip_at_lo": slip_a, "slip_at_hi": slip_b}
    if not slipped_a:  # no bracket: it holds already at the lower end
        return {"mu_sim": a, "mu_sim_lo": 0.0, "n_sims": n, **ends}
    if slipped_b:  # no bracket: it slips still at the upper end
        return {"mu_sim": math.inf, "mu_sim_lo": b, "n_sims": n, **ends}
    for _ in range(iterations):
        mid = 0.5 * (a + b)
        s, _ = roll_slip(traj, mid, config)
        n += 1
        if s:
            a = mid
        else:
            b = mid
    return {"mu_sim": b, "mu_sim_lo": a, "n_sims": n, **ends}


def _agreement_job(args):
    part, theta0, x, config, traj_config, kw = args
    from squeezeroll.models.drake.scene import build_scene
    from squeezeroll.models.mechanics import Mechanics
    from squeezeroll.trajectories.dynamic_need import dynamic_need
    from squeezeroll.verify.roll_friction import roll_friction, roll_friction_closed_form
    mech = Mechanics(part.hull)
    bound = roll_friction(mech, build_scene(part=part, time_step=0.0), theta0, x).mu
    closed = roll_friction_closed_form(mech, theta0, x)[0]
    traj = single_roll_trajectory(part, mech, theta0, x, traj_config)
    dynamic = dynamic_need(traj, config).mu_simulated
    r = simulated_threshold(traj, bound, config, dynamic=dynamic, **kw)
    return AgreementRow(part=part.name, theta0=float(theta0), x=float(x), bound=float(bound),
                        closed_form=float(closed), dynamic=float(dynamic), **r)


def agreement_table(rolls, config=None, traj_config=None, *, workers=None, **kw):
    """AgreementRow for each (part, theta0, x) of ``rolls``, in worker processes."""
    from squeezeroll.models.workers import default_workers, parallel_map
    config = config or SimulationConfig()
    jobs = [(part, th, x, config, traj_config, kw) for part, th, x in rolls]
    return parallel_map(_agreement_job, jobs, max(1, min(len(jobs), workers or default_workers())))
