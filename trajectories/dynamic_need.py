"""The friction a trajectory's rolls need at their planned speeds (verify/landing.py), and where
a roll must stop so that its landings need no more than the plan's quasi-static need.

Two inertias are evaluated, because they differ by many orders of magnitude:

- ``physical``: the part's own mass (its density and thickness) and the default gripper's
  jaw mass, with a landing time of PHYSICAL_LANDING_TIME_S.  This is what the fabricated
  gripper meets.  For a micro-part it adds little: the bundled 40 um triangle (6e-12 kg; the
  default silicon jaw 3e-10 kg) needs 7e-5 more at the default speed.
- ``simulated``: the masses the Drake simulation gives the part and jaws (scaled up until the
  part's peak inertial force is ``SimulationConfig.inertia_ratio`` x the preload, to keep the
  solver well conditioned: trajectories/sim_config.py) and the simulation's time step as the
  landing time.  A near-rigid SAP contact delivers a landing's impulse within a step or two:
  on the plans of tools/bench/sim_unseen.py the step an edge lands in carries 59 to 100 % of the
  modelled excess over the quasi-static need, the rest in the next steps, so the model is an upper bound.  (The
  relaxation time of 3 steps, as the landing time, under-estimates the need by up to 6 %.)
  This is what ``simulate`` meets.

By default a trajectory's rolls come to rest wherever a landing would need more than the plan's
quasi-static need (binding_landings; TrajectoryConfig.landing_allowance), so that its need at
speed is the quasi-static need, which the simulation meets to 0.5 % (tools/bench/sim_unseen.py).
Slowing a roll instead does not help the simulation: its step shrinks with the roll's speed
(sim_config.py), and with it the landing time.

A DynamicNeed's ``mu_dynamic`` is the larger of the two.  Speeds: part units / s; travel: part
units along the roll.
"""
from dataclasses import dataclass

import numpy as np

from squeezeroll.models.units import metres_per
from squeezeroll.planner.replay import orientations_before
from squeezeroll.trajectories.sim_config import SimulationConfig, resolve_simulation
from squeezeroll.verify.landing import LandingInertia, landing_needs
from squeezeroll.verify.roll_friction import roll_friction_closed_form

#: s, the time a real micro-contact takes to deliver a landing's impulse (short is conservative).
PHYSICAL_LANDING_TIME_S = 1e-6
#: Samples of a roll profile for its speed as a function of travel.
PROFILE_SAMPLES = 4001


@dataclass(frozen=True)
class RollNeed:
    """One roll of a trajectory: its operation (1-based), x (part units), peak speed (part units
    / s), the quasi-static need and the need at speed under each inertia (max over the
    orientations the plan puts before it), the orientation (rad) of its worst landing, and each
    upper-jaw landing from those orientations as (travel part units, jaw speed part units / s, need
    physical, need simulated), sorted: verify/checker.py re-evaluates every one from its speed."""
    operation: int
    x: float
    speed: float
    mu_static: float
    mu_physical: float
    mu_simulated: float
    theta_worst: float | None
    landing_speeds: tuple = ()

    def to_dict(self):
        return {"operation": self.operation, "x": self.x, "peak_speed": self.speed, "mu_static": self.mu_static,
                "mu_physical": self.mu_physical, "mu_simulated": self.mu_simulated, "theta_worst": self.theta_worst,
                "landing_speeds": [list(p) for p in self.landing_speeds]}


@dataclass(frozen=True)
class DynamicNeed:
    """The friction a trajectory needs at its speeds.  mu_static: the plan's closed-form need;
    mu_physical / mu_simulated: at speed with each inertia; mu_dynamic: the larger of them."""
    mu_static: float
    mu_physical: float
    mu_simulated: float
    rolls: tuple
    physical: LandingInertia
    simulated: LandingInertia

    @property
    def mu_dynamic(self):
        return max(self.mu_physical, self.mu_simulated)

    def to_dict(self):
        return {"mu_static": self.mu_static, "mu_dynamic": self.mu_dynamic, "mu_physical": self.mu_physical,
                "mu_simulated": self.mu_simulated, "rolls": [r.to_dict() for r in self.rolls],
                "inertia": {"physical": self.physical.to_dict(), "simulated": self.simulated.to_dict()}}


def speed_at_travel(profile):
    """speed(travel): the jaw speed (part units / s) of a rest-to-rest ``profile`` after ``travel``
    part units of it (the profile's position is monotone)."""
    tau = np.linspace(0.0, profile.duration, PROFILE_SAMPLES)
    p, v, _, _ = profile.evaluate(tau)
    p, v = np.abs(p), np.abs(v)
    return lambda travel: float(np.interp(travel, p, v))


def physical_inertia(traj, landing_time_s=PHYSICAL_LANDING_TIME_S):
    """LandingInertia of the real part and default jaws (their densities) for ``traj``."""
    from squeezeroll.models.drake.prism import prism_inertia
    from squeezeroll.models.drake.scene import GripperConfig
    part = traj.part
    u = metres_per(part.units)
    inertia = prism_inertia(part, length_unit_m=u)
    gripper = GripperConfig()
    jaw_kg = gripper.jaw_density_kg_m3 * gripper.resolve(part).jaw_volume_m3(u)
    return LandingInertia(mass_kg=inertia.mass_kg, com_P=tuple(float(c) for c in inertia.p_PoPcm_P[:2]),
                          jaw_mass_kg=float(jaw_kg), preload_N=traj.resolved.preload_N, landing_time_s=landing_time_s,
                          length_unit_m=u)


def simulated_inertia(traj, sim_config=None):
    """LandingInertia of the simulation of ``traj`` (its scaled masses; its time step as the landing time)."""
    from squeezeroll.models.drake.prism import prism_inertia
    setup = resolve_simulation(sim_config or SimulationConfig(), traj)
    u = metres_per(traj.part.units)
    com = prism_inertia(setup.part, length_unit_m=u).p_PoPcm_P[:2]
    return LandingInertia(mass_kg=setup.part_mass_kg, com_P=tuple(float(c) for c in com),
                          jaw_mass_kg=setup.jaw_mass_kg, preload_N=traj.resolved.preload_N,
                          landing_time_s=setup.time_step, length_unit_m=u)


def dynamic_need(traj, sim_config=None):
    """DynamicNeed of JawTrajectory ``traj`` from every start it covers."""
    mech = traj.mech
    phys, sim = physical_inertia(traj), simulated_inertia(traj, sim_config)
    before, _ = orientations_before(mech, traj.operations, traj.starts)
    rolls = []
    for ph in traj.phases:
        if ph.kind != "roll":
            continue
        i, x = ph.op, traj.operations[ph.op].x
        speed = speed_at_travel(ph.upper.profile)
        static = mu_p = mu_s = 0.0
        worst = None
        speeds = set()
        for theta in np.unique(before[:, i]):
            need = roll_friction_closed_form(mech, float(theta), x)[0]
            static = max(static, need)
            physical = landing_needs(mech, float(theta), x, speed, phys)
            mu_p = max([mu_p, need] + [lg.mu for lg in physical])
            landings = landing_needs(mech, float(theta), x, speed, sim)
            speeds |= {(abs(float(lp.travel)), float(lp.speed), lp.mu, ls.mu)
                       for lp, ls in zip(physical, landings) if lp.jaw == 1}
            m = max([need] + [lg.mu for lg in landings])
            if m > mu_s:
                mu_s = m
                hard = [lg for lg in landings if lg.mu >= m]
                worst = hard[0].theta if hard else None
        rolls.append(RollNeed(operation=i + 1, x=float(x), speed=float(ph.upper.profile.peaks()[0]),
                              mu_static=float(static), mu_physical=float(mu_p), mu_simulated=float(mu_s),
                              theta_worst=worst, landing_speeds=tuple(sorted(speeds))))
    return DynamicNeed(mu_static=max((r.mu_static for r in rolls), default=0.0),
                       mu_physical=max((r.mu_physical for r in rolls), default=0.0),
                       mu_simulated=max((r.mu_simulated for r in rolls), default=0.0), rolls=tuple(rolls),
                       physical=phys, simulated=sim)


def binding_landings(traj, allowance=0.0, sim_config=None):
    """{operation index (0-based): sorted jaw travels (part units, unsigned)} of the upper-jaw
    landings of ``traj``'s rolls whose need at speed (either inertia) exceeds (1 + allowance) x
    the plan's quasi-static need: where a roll must come to rest (TrajectoryConfig.
    landing_allowance) so that the need at speed stays within that.  A stop only slows the rest
    of the roll, so the other landings need no more than they did."""
    need = dynamic_need(traj, sim_config)
    cap = (1.0 + allowance) * need.mu_static
    return {r.operation - 1: sorted({travel for travel, _, mu_p, mu_s in r.landing_speeds if max(mu_p, mu_s) > cap})
            for r in need.rolls}
