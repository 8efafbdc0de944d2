"""Simulate a plan: its trajectory from the starts of its start convention, or a gang.

This is what ``squeezeroll simulate`` and ``report --simulate`` call.  The friction
coefficient defaults to ``DEFAULT_MU_MARGIN`` x the need of the trajectory at its speeds
(dynamic_need.py: the closed-form quasi-static need of every roll from the orientations the
replay puts before it, raised by the edge landings as simulated), so that a plan is simulated
with the friction ``certify --trajectory`` certifies it for, plus a margin; pass ``mu`` to
simulate a given gripper.
"""
import math
from dataclasses import dataclass

import numpy as np

from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.trajectories.config import TrajectoryConfig
from squeezeroll.trajectories.jaw_trajectory import build_trajectory
from squeezeroll.trajectories.sim_config import SimulationConfig

#: Default friction = this x the plan's closed-form need.
DEFAULT_MU_MARGIN = 1.25
#: Friction used when the plan has no roll (squeezes need none).
MU_NO_ROLL = 0.5
#: Seed of the random start orientations (start ``any``) and of a gang's.
START_SEED = 0


def choose_starts(plan, mech, starts="all", *, seed=START_SEED):
    """Start orientations (rad) to simulate.  ``starts``: ``all`` (start ``edges``: every edge
    orientation; start ``any``: one orientation in the basin of every state, halfway from the
    state to the next maximum of d, so that the grasp squeeze gives every state it can give) or
    a positive count (``edges``: that many of the edge orientations, spread over them; ``any``:
    seeded random orientations)."""
    edges = mech.edge_theta
    if starts == "all":
        if plan.start == "edges":
            return edges.copy()
        return basin_starts(mech)
    try:
        n = int(starts)
    except (TypeError, ValueError):
        n = 0
    if n <= 0 or str(starts).strip() != str(n):
        raise SqueezeRollError(f"starts must be 'all' or a positive integer; given {starts!r}.")
    if plan.start == "edges":
        if n >= len(edges):
            return edges.copy()
        return edges[np.unique(np.linspace(0, len(edges) - 1, n).round().astype(int))]
    return np.random.default_rng(seed).uniform(0.0, 2.0 * math.pi, n)


def basin_starts(mech):
    """(num_states,) rad in [0, 2 pi): for each state, the orientation halfway from it to the
    next maximum of d (counter-clockwise), which the squeeze takes to that state."""
    two_pi = 2.0 * math.pi
    state = np.mod(mech.state_theta, two_pi)
    maxima = np.sort(np.mod(mech.max_theta, two_pi))
    following = maxima[np.searchsorted(maxima, state, side="right") % len(maxima)]
    return np.mod(state + 0.5 * np.mod(following - state, two_pi), two_pi)


def gang_starts(plan, mech, n, *, seed=START_SEED):
    """Random start orientations of a gang of ``n`` grippers: uniform (start ``any``) or random
    edge orientations (start ``edges``, the plan's assumption)."""
    if not (isinstance(n, int) and n >= 1):
        raise SqueezeRollError(f"gang must be a positive integer; given {n!r}.")
    rng = np.random.default_rng(seed)
    if plan.start == "edges":
        return mech.edge_theta[rng.integers(0, len(mech.edge_theta), n)]
    return rng.uniform(0.0, 2.0 * math.pi, n)


def choose_mu(traj, mu=None, sim_config=None):
    """(mu, how it was chosen, dynamic_need.DynamicNeed of ``traj``): ``mu`` when given (a
    positive number), else DEFAULT_MU_MARGIN x the trajectory's need at its speeds (MU_NO_ROLL
    for a plan without a roll)."""
    from squeezeroll.trajectories.dynamic_need import dynamic_need
    need = dynamic_need(traj, sim_config)
    if mu is None:
        mu = DEFAULT_MU_MARGIN * need.mu_simulated if need.mu_simulated > 0 else MU_NO_ROLL
        source = (f"{DEFAULT_MU_MARGIN:g} x the trajectory's need {need.mu_simulated:.4g} (quasi-static "
                  f"{need.mu_static:.4g})" if need.mu_static > 0 else "the plan has no roll; squeezes need no friction")
    else:
        if not (isinstance(mu, (int, float)) and math.isfinite(mu) and mu > 0):
            raise SqueezeRollError(f"mu must be a positive number; given {mu!r}.")
        source = "given"
    return mu, source, need


@dataclass
class PlanSimulation:
    """What ``simulate_plan`` returns: the trajectory, the report (simulation.SimulationReport),
    mu and how it was chosen, the need (dynamic_need.DynamicNeed), and the HTML page written (or None)."""
    trajectory: object
    report: object
    mu: float
    mu_source: str
    need: object
    html: str | None = None
    unresolved: tuple = ()

    @property
    def ok(self):
        return self.report.ok

    def per_start(self):
        rows = []
        for r in self.report.results:
            d = r.to_dict()
            d.pop("slip_per_phase", None)
            rows.append(d)
        return rows

    def to_dict(self):
        rep = self.report
        return {"ok": self.ok, "mu": self.mu, "mu_source": self.mu_source, "need": self.need.to_dict(),
                "unresolved": list(self.unresolved), "gang": rep.gang, "starts": len(rep.results), "workers": rep.workers,
                "wall_time_s": rep.wall_time_s, "sim_time_s": rep.sim_time_s,
                "real_time_factor": rep.real_time_factor, "duration_s": self.trajectory.duration,
                "setup": rep.setup.to_dict(), "html": self.html, "per_start": self.per_start(),
                "phases": [ph.to_dict() for ph in self.trajectory.phases]}


def simulate_plan(plan, mech, *, mu=None, starts="all", gang=None, trajectory_config=None, sim_config=None,
                  meshcat_html=None, workers=None, scheduler=None, title=None):
    """Simulate ``plan`` (planner.plan.Plan) and judge every start.  Returns PlanSimulation.

    mu: friction coefficient (None: DEFAULT_MU_MARGIN x the closed-form need).  starts:
    ``all`` or a count (choose_starts).  gang: simulate that many grippers together instead.
    meshcat_html: write the recorded page there.  workers: local processes for the starts;
    scheduler: a Dask scheduler address instead (each start a task; not for a gang, which is one
    simulation).
    """
    from squeezeroll.trajectories.simulation import simulate_gang, simulate_starts
    if gang is not None and scheduler is not None:
        raise SqueezeRollError("a gang is one simulation of every gripper together; it runs in this process, "
                               f"not on a Dask scheduler; given gang {gang} and scheduler {scheduler}.")
    traj = build_trajectory(plan, mech, trajectory_config or TrajectoryConfig())
    thetas = gang_starts(plan, mech, gang) if gang is not None else choose_starts(plan, mech, starts)
    mu, source, need = choose_mu(traj, mu, sim_config)
    config = (sim_config or SimulationConfig()).with_mu(mu)
    keep = meshcat_html is not None
    if gang is not None:
        report = simulate_gang(traj, config, thetas, keep_logs=keep)
    else:
        report = simulate_starts(traj, config, thetas, workers=workers, keep_logs=keep, scheduler=scheduler)
    from squeezeroll.trajectories.agreement import resolution_notes
    out = PlanSimulation(trajectory=traj, report=report, mu=float(mu), mu_source=source, need=need,
                         unresolved=tuple(resolution_notes(plan, mech, config)))
    if keep:
        from squeezeroll.trajectories.recording import record_html
        runs = [(f"{'gripper' if gang else 'start'} {k + 1}: theta0 = {math.degrees(r.theta0):.1f} deg",
                 r.log, f"ends in state {r.final_state} (plan: {r.predicted_state}), "
                 f"{'OK' if r.ok else 'FAIL'}") for k, r in enumerate(report.results)]
        what = f"gang of {len(thetas)}" if gang else f"{len(thetas)} starts"
        record_html(meshcat_html, traj, report.setup, runs,
                    title=title or f"{plan.part.name}: {plan.paper_notation()} ({what}, mu = {mu:.3g})")
        out.html = str(meshcat_html)
        for r in report.results:
            r.log = None
    return out


def simulate_plan_all_starts(plan, mech, *, meshcat_html=None, mu=None):
    """The plan simulated from all its starts at friction ``mu`` (None: choose_mu's default), as
    plain data (for ``report --simulate``)."""
    return simulate_plan(plan, mech, mu=mu, starts="all", meshcat_html=meshcat_html).to_dict()
