"""Configuration of the Drake simulation of a jaw trajectory, and its resolution into numbers.

Each field's comment says why its default was chosen (measured; reports/simulation_agreement.md has
the tables).  The config is dimensionless except ``time_step`` (s).
"""
import math
from dataclasses import asdict, dataclass, replace

from squeezeroll.models.config import ConfigDict, check_one_of, check_positive
from squeezeroll.models.drake.scene import SCENE_JAW_TILT_MAX_RAD, PART_CONTACTS, ContactConfig, GripperConfig, scene_scale
from squeezeroll.models.part import part_diagonal
from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.units import metres_per
from squeezeroll.trajectories.config import DEFAULT_VMAX_PER_DIAG
from squeezeroll.trajectories.profiles import make_profile

SIM_CONTACT_MODELS = ("point", "hydroelastic_with_fallback")


@dataclass(frozen=True)
class SimulationConfig(ConfigDict):
    """The simulation of a trajectory.  Dimensionless unless said.

    Slip is judged twice per operation: its largest *burst*, the slip within the time the roll takes
    to travel ``slip_window`` x diag at its peak speed (so that a slower roll is judged over the same
    travel, not the same time), against ``slip_threshold`` x diag; and its *total*, against
    ``op_slip_threshold`` x diag.
    """
    mu: float = 1.0                        # Coulomb friction of jaw-part contact (static = dynamic)
    # Point contact, SAP (TAMSI is deprecated).  A rolling part touches each jaw at a vertex, which
    # point contact models exactly.  Compliant hydroelastic contact (offered; the part compliant, its
    # modulus from hydroelastic_stiffness) spreads an edge's support while the edge is about to lift:
    # its rolls hold 0-6 % *below* the bound (mean -3.2 %), and a part sliding into a stiff patch is
    # thrown out (SAP may diverge; 3e6 and stiffer diverged on a thin rectangle).
    contact_model: str = "point"           # one of SIM_CONTACT_MODELS
    # "vertices": a sphere of radius 1e-5 diag at each hull vertex.  The hull as one Convex has a single
    # deepest point, which hops between the corners of an edge lying flat, so that the edge rocks
    # (0.04 deg; the grip force chatters by 20 %) and locks tangential forces in, up to the friction
    # cone; with a sphere per vertex both corners carry their share, and the friction a roll uses
    # (simulation.py, from the contact forces) is its closed-form need within 0.5 %
    # (tools/bench/sim_unseen.py).
    part_contact: str = "vertices"         # models.drake.scene.PART_CONTACTS; "vertices" needs point contact
    hydroelastic_stiffness: float = 1e6    # E x diag x thickness / preload (the modulus, hydroelastic only)
    # A step of step_fraction x diag at vmax: 1 ms at the default 0.25 diag / s.  SAP regularises
    # friction, so a sticking contact creeps at a speed that grows with the grip impulse per step over
    # the mass (the quasi-static number preload x dt^2 / (mass x diag), 7e-4 here): a roll's creep
    # bursts stay under 1e-3 of the diagonal per window while sliding for want of friction exceeds it,
    # and a roll's total creep is 1e-4 to 3e-3 of the diagonal, under the 5e-3 that counts as creep.
    # The total grows with dt x the roll's duration, so a roll slower than the default speed (a low
    # vmax, TrajectoryConfig.roll_vmax, or stops at landings that make it last longer) gets a step as
    # much shorter than the default speed's (roll_effective_speeds).  A 12-gon plan from its 24 edge
    # starts takes about 11 s wall on 2 cores.
    time_step: float | None = None         # s; None: step_fraction x diag / vmax, shorter for slow rolls
    step_fraction: float = 2.5e-4          # diag travelled per step at vmax (1 ms at the default vmax)
    # Mass scaling.  The quasi-static mechanics do not depend on inertia, which at the micro-scale is
    # negligible: a 5 um silicon part's inertia at a millisecond step is 1e-9 of its grip force, and
    # its true dynamic time scale (microseconds) would need 1e3 x more steps.  So the masses are scaled
    # (the densities multiplied, 1.2e10 x for the bundled trapezoid) until the part's peak inertial
    # force, mass x the trajectory's peak commanded acceleration, is inertia_ratio x the preload.
    # Lighter masses creep more (time_step); heavier ones land harder (the need at speed grows with
    # the mass) and let a squeezed part roll on past a shallow state.  With the compliant damping of
    # TrajectoryConfig, compliant motion is then overdamped.
    inertia_ratio: float = 3e-3            # the part's (scaled) mass x peak acceleration / preload
    jaw_mass_ratio: float = 1.0            # each jaw's (scaled) mass / the part's
    # A well shallower than about 1e-3 of the diagonal is below what the model resolves: each contact
    # sinks 2-3e-4 of it under the grip, and the position loop errs by this much
    # (trajectories/agreement.resolution_notes names it).
    position_error: float = 1e-4           # a position-controlled jaw's error at mu x preload, fraction of diag
    # Set in the context (sim_rig).  Drake's default 0.1 s (100 steps) makes near-rigid contact
    # sluggish, so that an edge lying flat on a jaw, which point contact holds at one point, sinks and
    # rocks between its corners, and vertex landings throw grip-losing force spikes; 1 step chatters
    # when an edge lands on the position-held jaw; 3 steps does neither.
    relaxation_steps: float = 3.0          # SAP relaxation time, in steps at max(vmax, 0.25 diag/s) (Drake: 0.1 s)
    slip_window: float = 0.0125            # fraction of diag the roll travels in the judged window (50 ms at 0.25 diag/s)
    slip_threshold: float = 1e-3           # fraction of diag: a burst above this (in the window) is slip
    # A plan margin below the total creep is below what the model resolves: it passes as no slip
    # (trajectories/agreement.resolution_notes names it).
    op_slip_threshold: float = 5e-3        # fraction of diag: an operation's total slip above this is creep
    angle_tolerance_deg: float = 0.5       # deg: a final orientation this close to the state is in it
    jaw_tilt_rad: float = 0.0              # rad: the upper jaw's face turned by this (docs/conventions.md "Jaw tilt")
    def __post_init__(self):
        check_positive("SimulationConfig", "mu", self.mu)
        check_one_of("SimulationConfig", "contact_model", self.contact_model, SIM_CONTACT_MODELS)
        check_one_of("SimulationConfig", "part_contact", self.part_contact, PART_CONTACTS)
        check_positive("SimulationConfig", "time_step", self.time_step, allow_none=True)
        for name in ("hydroelastic_stiffness", "step_fraction", "inertia_ratio", "jaw_mass_ratio", "position_error",
                     "relaxation_steps", "slip_window", "slip_threshold", "op_slip_threshold", "angle_tolerance_deg"):
            check_positive("SimulationConfig", name, getattr(self, name))
        if not (isinstance(self.jaw_tilt_rad, (int, float)) and abs(self.jaw_tilt_rad) < SCENE_JAW_TILT_MAX_RAD):
            raise SqueezeRollError(f"SimulationConfig: 'jaw_tilt_rad' must be a number of rad below {SCENE_JAW_TILT_MAX_RAD:g} "
                                   f"in size; given {self.jaw_tilt_rad!r}.")

    def with_mu(self, mu):
        return replace(self, mu=float(mu))


@dataclass(frozen=True)
class SimulationSetup:
    """A SimulationConfig in numbers for one part and trajectory.

    time_step, relaxation_time: s.  mass_scale: factor on the part's and jaws' densities.  part: the Part with
    the scaled density.  gripper, contact: the scene builder's configs.  Scene units
    (``scale``): position_gain (force / length), position_damping (force s / length),
    preload; quasi_static_number: preload x dt^2 / (mass x diag).
    """
    config: SimulationConfig
    time_step: float
    relaxation_time: float
    mass_scale: float
    part: object
    gripper: GripperConfig
    contact: ContactConfig
    scale: object
    hydroelastic_modulus_Pa: float
    part_mass_kg: float
    jaw_mass_kg: float
    preload: float
    position_gain: float
    position_damping: float
    quasi_static_number: float

    def force_to_scene(self, f_N):
        return float(self.scale.force_from_N(f_N))

    def damping_to_scene(self, c_N_s):
        """A viscous damping in N s / part unit, in scene units (force s / length)."""
        return float(self.scale.force_from_N(c_N_s)) / self.scale.scene_per_part

    def to_dict(self):
        return {"config": self.config.to_dict(), "time_step_s": self.time_step,
                "relaxation_time_s": self.relaxation_time, "mass_scale": self.mass_scale,
                "hydroelastic_modulus_Pa": self.hydroelastic_modulus_Pa, "part_mass_kg": self.part_mass_kg,
                "jaw_mass_kg": self.jaw_mass_kg, "scene_length_unit_m": self.scale.length_unit_m,
                "preload_scene": self.preload, "position_gain_scene": self.position_gain,
                "position_damping_scene": self.position_damping,
                "quasi_static_number": self.quasi_static_number, "contact": asdict(self.contact)}


def roll_effective_speeds(traj):
    """Per roll of ``traj``: its speed limit (part units / s) times its duration as one move over its
    duration, stops and all: the speed of the one move that would take as long."""
    r = traj.resolved
    rolls = [ph for ph in traj.phases if ph.kind == "roll"]
    limits = traj.config.roll_vmax or (r.vmax,) * len(rolls)
    out = []
    for ph, v in zip(rolls, limits):
        one = make_profile(r.profile, ph.upper.displacement, v, r.amax, r.jmax).duration
        out.append(v * one / ph.duration if ph.duration > 0 else v)
    return out


def resolve_simulation(config, traj):
    """SimulationSetup of ``config`` for JawTrajectory ``traj``."""
    if not isinstance(config, SimulationConfig):
        raise SqueezeRollError(f"simulate: 'config' must be a SimulationConfig; given {type(config).__name__}.")
    part = traj.part
    r = traj.resolved
    diag = part_diagonal(part)
    m_per = metres_per(part.units)
    if config.time_step is not None:
        dt = dt_ref = config.time_step
    else:
        # A step per step_fraction x diag travelled at vmax, and no longer than the default speed's step
        # scaled by the slowest roll's speed over the default: SAP creeps a sticking contact by about
        # preload dt^2 / mass per step, so a roll's creep grows with dt x its duration, and a slower
        # roll (a lower vmax, TrajectoryConfig.roll_vmax, or stops) gets a step as much shorter.
        v_ref = DEFAULT_VMAX_PER_DIAG * diag
        slowest = min(roll_effective_speeds(traj), default=r.vmax)
        dt = config.step_fraction * diag * min(1.0 / r.vmax, slowest / v_ref ** 2)
        dt_ref = config.step_fraction * diag / max(r.vmax, v_ref)  # sets the relaxation time
    peak_a = max(max(a["peak_a"] for a in traj.limit_check()["axes"].values()), 1e-3 * r.amax)
    from squeezeroll.models.drake.prism import prism_inertia
    m_real = prism_inertia(part, length_unit_m=m_per).mass_kg
    m_sim = r.preload_N * config.inertia_ratio / (peak_a * m_per)  # kg: m a_peak = ratio x preload
    lam = m_sim / m_real
    sim_part = replace(part, density_kg_m3=part.density_kg_m3 * lam)
    dims = GripperConfig().resolve(part)
    jaw_volume_m3 = dims.jaw_volume_m3(m_per)
    jaw_mass = config.jaw_mass_ratio * m_sim
    gripper = GripperConfig(jaw_density_kg_m3=jaw_mass / jaw_volume_m3, upper_jaw_tilt_rad=config.jaw_tilt_rad)
    modulus = config.hydroelastic_stiffness * r.preload_N / (diag * part.thickness * m_per ** 2)
    contact = ContactConfig(mu_static=config.mu, mu_dynamic=config.mu, contact_model=config.contact_model,
                            discrete_contact_approximation="sap", hydroelastic_modulus_Pa=modulus,
                            part_contact=config.part_contact if config.contact_model == "point" else "hull")
    scale = scene_scale(part)
    s = scale.scene_per_part
    N = float(scale.force_from_N(r.preload_N))
    kp = max(1.0, config.mu) * N / (config.position_error * diag * s)
    kd = 2.0 * math.sqrt(kp * jaw_mass)
    return SimulationSetup(
        config=config, time_step=float(dt), relaxation_time=float(config.relaxation_steps * dt_ref),
        mass_scale=float(lam), part=sim_part, gripper=gripper, contact=contact,
        scale=scale, hydroelastic_modulus_Pa=float(modulus), part_mass_kg=float(m_sim), jaw_mass_kg=float(jaw_mass),
        preload=N, position_gain=float(kp), position_damping=float(kd),
        quasi_static_number=float(r.preload_N * dt * dt / (m_sim * diag * m_per)))
