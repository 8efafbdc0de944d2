"""Physical agreement: the least friction at which a simulated roll does not slip, against the
contact-wrench bound of verify/contact_wrench.py.

One roll = the trajectory of a one-roll plan from orientation theta0 (start ``edges``: the part
is gripped in theta0 with the upper jaw holding, then rolled by x), simulated up to the end of
the roll's settling (its squeeze needs no friction).  The simulated threshold is found by
bisection on mu (static = dynamic) inside [lo, hi] x the bound: at each mu the roll either
slips (StartResult.slipped: slip above the threshold or a lost grip) or not.  Rolls run in
parallel over worker processes, each bisection in sequence.
"""
import math
from dataclasses import dataclass

from squeezeroll.planner.operations import Roll
from squeezeroll.planner.plan import Plan
from squeezeroll.trajectories.config import TrajectoryConfig
from squeezeroll.trajectories.jaw_trajectory import build_trajectory
from squeezeroll.trajectories.sim_config import SimulationConfig


@dataclass
class AgreementRow:
    """One roll: part name, theta0 (rad), x (part units), the bound (contact_wrench.roll_friction),
    the simulated threshold mu_sim (the bisection's upper end, which did not slip) and its
    bracket, the slip at the bound's lo and hi factors, and the number of simulations."""
    part: str
    theta0: float
    x: float
    bound: float
    closed_form: float
    mu_sim: float
    mu_sim_lo: float
    slips_below: bool
    holds_above: bool
    slip_at_lo: float
    slip_at_hi: float
    n_sims: int

    @property
    def relative_error(self):
        return self.mu_sim / self.bound - 1.0

    def to_dict(self):
        return {"part": self.part, "theta0": self.theta0, "x": self.x, "bound": self.bound,
                "closed_form": self.closed_form, "mu_sim": self.mu_sim, "mu_sim_lo": self.mu_sim_lo,
                "relative_error": self.relative_error, "slips_below": self.slips_below,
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
        th = float(mech.theta_S[s % mech.m])
        t = mech.thresholds(th, 0, 2 * mech.X_rev) if sign > 0 else -mech.thresholds(th, -2 * mech.X_rev, 0)[::-1]
        out.append((part, th, float(sign * 0.5 * (t[0] + t[1]))))
    return out


def single_roll_trajectory(part, mech, theta0, x, config=None):
    """The JawTrajectory of gripping ``part`` at theta0 (rad) and rolling it by x (part units),
    cut after the roll's settling."""
    plan = Plan(part=part, start="edges", roll_set="exact", stroke=mech.X_rev, operations=(Roll(x=x),),
                sets=[[int(mech.roll_state(theta0, x))]], jaw_error_margin=None, symmetry_order=1,
                mechanical_symmetry_order=2)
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


def simulated_threshold(traj, bound, config=None, *, lo=0.8, hi=1.25, iterations=7):
    """Bisection for the least mu (static = dynamic) at which the roll ``traj`` does not slip,
    inside [lo, hi] x ``bound``.  Returns a dict with mu_sim (no slip), mu_sim_lo (slip), the
    slips at the two ends (fractions of the diagonal) and the number of simulations."""
    config = config or SimulationConfig()
    a, b = lo * bound, hi * bound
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
    from squeezeroll.models.drake_scene import build_scene
    from squeezeroll.models.mechanics import Mechanics
    from squeezeroll.verify.roll_friction import roll_friction, roll_friction_closed_form
    mech = Mechanics(part.hull)
    bound = roll_friction(mech, build_scene(part=part, time_step=0.0), theta0, x).mu
    closed = roll_friction_closed_form(mech, theta0, x)[0]
    traj = single_roll_trajectory(part, mech, theta0, x, traj_config)
    r = simulated_threshold(traj, bound, config, **kw)
    return AgreementRow(part=part.name, theta0=float(theta0), x=float(x), bound=float(bound),
                        closed_form=float(closed), **r)


def agreement_table(rolls, config=None, traj_config=None, *, workers=None, **kw):
    """AgreementRow for each (part, theta0, x) of ``rolls``, in worker processes."""
    from squeezeroll.trajectories.simulation import default_workers, parallel_map
    config = config or SimulationConfig()
    jobs = [(part, th, x, config, traj_config, kw) for part, th, x in rolls]
    return parallel_map(_agreement_job, jobs, max(1, min(len(jobs), workers or default_workers())))
