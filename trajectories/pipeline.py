"""The whole pipeline on one part file: load, plan, friction, certify, and (optionally) simulate.

``run_pipeline`` computes; it writes nothing but the simulation's meshcat replay (when asked
for one).  ``reports/report.py`` renders its PipelineResult, and ``squeezeroll report``,
``report --batch`` and ``demo`` all go through it.  It lives in the trajectories stage because
that is the last stage it needs (data flows part -> models -> planner -> verify -> trajectories).
Lengths are in part units throughout.
"""
from __future__ import annotations

import json
import time
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Callable, Optional

from squeezeroll.models.config import ConfigDict, check_against_part, check_one_of, check_positive
from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.formats.selection import WHOLE_FILE
from squeezeroll.trajectories.run_plan import simulate_plan_all_starts

if TYPE_CHECKING:
    from squeezeroll.models.mechanics import Mechanics
    from squeezeroll.models.part import Part
    from squeezeroll.planner.plan import Plan
    from squeezeroll.trajectories.dynamic_need import DynamicNeed
    from squeezeroll.verify.certificate import Certificate
    from squeezeroll.verify.friction_curve import FrictionCurve
    from squeezeroll.verify.part_friction import PartFriction

#: The steps of run_pipeline, in order (``on_step`` hears each name before it runs).
STEPS = ("part", "plan", "friction", "certificate", "simulation", "fabricated")


@dataclass(frozen=True)
class PipelineConfig(ConfigDict):
    """What the pipeline computes.  mu_available: the jaws' friction coefficient (None: friction
    not judged).  start: 'any' or 'edges'.  objective: 'margin' or 'friction' (as ``plan``).
    stroke, margin: part units (None: X_rev; 1e-3 x X_rev).  The tolerance class the plan is
    planned for and certified against (none of the first three: no class): vertex_tolerance and
    etch_bias (part units), jaw_tilt_rad (rad), with jaw_error (part units).
    tolerance_samples: members of the class also sampled.  gravity_deg (None: no gravity; else
    standard gravity pointing that many degrees from +x), adhesion_uN, preload_uN: the loads the
    friction is certified under.  units: for part formats that carry none.  simulate: simulate
    the plan from every start (Drake).  fabricated: parts drawn from the class simulated from
    every start (Drake; 0: none)."""
    mu_available: Optional[float] = None
    start: str = "any"
    objective: str = "margin"
    stroke: Optional[float] = None
    margin: Optional[float] = None
    vertex_tolerance: Optional[float] = None
    etch_bias: Optional[float] = None
    jaw_tilt_rad: Optional[float] = None
    jaw_error: float = 0.0
    tolerance_samples: int = 200
    gravity_deg: Optional[float] = None
    adhesion_uN: float = 0.0
    preload_uN: float = 1.0
    units: Optional[str] = None
    simulate: bool = False
    fabricated: int = 0

    def __post_init__(self):
        for name in ("mu_available", "stroke", "margin", "vertex_tolerance", "etch_bias", "jaw_tilt_rad"):
            check_positive("PipelineConfig", name, getattr(self, name), allow_none=True)
        check_positive("PipelineConfig", "jaw_error", self.jaw_error, allow_zero=True)
        if self.gravity_deg is not None and not (isinstance(self.gravity_deg, (int, float)) and
                                                 -360 <= self.gravity_deg <= 360):
            raise SqueezeRollError(f"PipelineConfig: 'gravity_deg' must be an angle in [-360, 360] deg or null; given "
                                   f"{self.gravity_deg!r}.")
        check_positive("PipelineConfig", "adhesion_uN", self.adhesion_uN, allow_zero=True)
        check_positive("PipelineConfig", "preload_uN", self.preload_uN)
        check_one_of("PipelineConfig", "start", self.start, ("any", "edges"))
        check_one_of("PipelineConfig", "objective", self.objective, ("margin", "friction"))
        if not (isinstance(self.tolerance_samples, int) and self.tolerance_samples >= 1):
            raise SqueezeRollError("PipelineConfig: 'tolerance_samples' must be a positive integer; given "
                                   f"{self.tolerance_samples!r}.")
        if not (isinstance(self.fabricated, int) and self.fabricated >= 0):
            raise SqueezeRollError(f"PipelineConfig: 'fabricated' must be an integer >= 0; given {self.fabricated!r}.")
        if self.fabricated and self.tolerance_class() is None:
            raise SqueezeRollError("PipelineConfig: the 'fabricated' parts are drawn from the tolerance class; "
                                   "give 'vertex_tolerance', 'etch_bias' or 'jaw_tilt_rad'.")

    def tolerance_class(self):
        """The models.pose_bands.ToleranceClass of the config, or None when it names none."""
        from squeezeroll.models.pose_bands import ToleranceClass
        if self.vertex_tolerance is None and self.etch_bias is None and self.jaw_tilt_rad is None:
            return None
        return ToleranceClass(vertex_error=self.vertex_tolerance or 0.0, etch_bias=self.etch_bias or 0.0,
                              jaw_tilt_rad=self.jaw_tilt_rad or 0.0, jaw_error=self.jaw_error)

    def friction_options(self, units):
        """verify.contact_wrench.FrictionOptions of the loads, for a part in ``units``."""
        from squeezeroll.verify.contact_wrench import FrictionOptions
        return FrictionOptions.from_loads(units, gravity_deg=self.gravity_deg, adhesion_uN=self.adhesion_uN,
                                          preload_uN=self.preload_uN)


@dataclass(frozen=True)
class SimulationRun:
    """The plan simulated from every start: ``function`` (module.name of the simulator),
    ``time_s``, ``result`` (trajectories.run_plan.PlanSimulation.to_dict, or None when it failed),
    ``error`` (the failure, or None) and ``html`` (the replay page written, or None)."""
    function: str
    time_s: float
    result: Optional[dict]
    error: Optional[str]
    html: Optional[Path]

    @property
    def ok(self):
        return self.error is None and bool(self.result["ok"])


def simulate_run(plan, mech, replay_html, *, simulate=simulate_plan_all_starts, mu=None):
    """Simulate ``plan`` from every start at the jaws' friction ``mu`` (None: the simulator's
    default, a margin over the plan's need) with its meshcat replay at ``replay_html`` (a path).
    ``simulate(plan, mech, meshcat_html=path, mu=mu)`` returns PlanSimulation.to_dict (a test may
    pass a stand-in).  A simulation that fails (Drake's solver errors are RuntimeErrors, a bad
    configuration a SqueezeRollError) is returned as the run's ``error``, not raised."""
    replay_html = Path(replay_html)
    replay_html.parent.mkdir(parents=True, exist_ok=True)
    where = f"{simulate.__module__}.{simulate.__qualname__}"
    t0 = time.perf_counter()
    try:
        result = simulate(plan, mech, meshcat_html=replay_html, mu=mu)
    except (RuntimeError, SqueezeRollError) as exc:
        return SimulationRun(where, time.perf_counter() - t0, None, f"{exc.__class__.__name__}: {exc}", None)
    return SimulationRun(where, time.perf_counter() - t0, result, None,
                         replay_html if replay_html.is_file() else None)


def fabricated_run(plan, mech, config, replay_html):
    """The yield of ``config.fabricated`` parts drawn from the tolerance class (its jaw error is not
    simulated), simulated (trajectories/fabricated.py), as plain data with ``time_s``, ``html`` (the
    worst part's replay written at ``replay_html``, or None) and ``error`` (a failed simulation, not
    raised)."""
    from squeezeroll.trajectories.fabricated import simulate_fabricated
    replay_html = Path(replay_html)
    replay_html.parent.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    try:
        fab = simulate_fabricated(plan, mech, tol=config.tolerance_class().with_(jaw_error=0.0),
                                  count=config.fabricated, meshcat_html=replay_html)
    except (RuntimeError, SqueezeRollError) as exc:
        return {"error": f"{exc.__class__.__name__}: {exc}", "time_s": time.perf_counter() - t0, "html": None}
    return {**fab.to_dict(), "error": None, "time_s": time.perf_counter() - t0}


@dataclass(frozen=True)
class PipelineResult:
    """Everything the pipeline computed for one part.  stroke: the largest |roll| (part units).
    certificate / least_friction_certificate: verify.certificate.Certificate of the plan and of
    the plan attaining the part's minimum friction coefficient (not yet bound to a plan file:
    Certificate.for_plan_file).  checked: (exit status, lines) of verify/checker.py on the
    certificate.  part_friction: verify.part_friction.PartFriction; curve: its trade-off with the
    jaw-error margin (verify.friction_curve.FrictionCurve).  at_speed, least_friction_at_speed:
    the trajectories' need at their speeds (dynamic_need.DynamicNeed; None for a plan with no
    operation).  simulation: SimulationRun or None (not asked for, or a plan with no operation).
    fabricated: fabricated_run's data, or None (not asked for, or a plan with no operation)."""
    config: PipelineConfig
    part: Part
    mech: Mechanics
    stroke: float
    plan: Plan
    certificate: Certificate
    checked: tuple[int, list]
    part_friction: PartFriction
    curve: FrictionCurve
    at_speed: Optional[DynamicNeed]
    least_friction_certificate: Certificate
    least_friction_at_speed: Optional[DynamicNeed]
    simulation: Optional[SimulationRun]
    time_s: float
    fabricated: Optional[dict] = None
    #: With a tolerance class in the config the plan is the shortest proven for that class
    #: (planner/class_plan.py); when none is, the default plan, and this says why (one line).
    class_refusal: Optional[str] = None
    #: The duration of the plan's default trajectory (s; None for a plan with no operation).
    cycle_time_s: Optional[float] = None

    @property
    def certified(self):
        return self.certificate.certified

    @property
    def ok(self):
        """Certified, and no simulation that was run says otherwise (fabricated parts: all oriented)."""
        fab = self.fabricated
        return (self.certified and (self.simulation is None or self.simulation.ok)
                and (fab is None or (fab["error"] is None and fab["oriented"] == fab["parts"])))


def run_pipeline(part_path, config=PipelineConfig(), *, select=WHOLE_FILE, replay_html=None, fabricated_html=None,
                 simulate=simulate_plan_all_starts, on_step: Callable[[str], None] = None):
    """The pipeline on the part file ``part_path`` (the part ``select`` names in a file that holds
    several: models/formats/selection.py).  With ``config.simulate`` the plan is simulated from every
    start and its meshcat replay written to ``replay_html`` (required then); with
    ``config.fabricated`` the worst fabricated part's replay goes to ``fabricated_html`` (required
    then).  ``on_step(name)`` is
    called before each of STEPS.  Returns PipelineResult; raises SqueezeRollError for a bad part
    file or option."""
    from squeezeroll.models.mechanics import Mechanics
    from squeezeroll.models.formats.part_files import load_part
    from squeezeroll.planner.class_plan import plan_for_class
    from squeezeroll.planner.plan import make_plan
    from squeezeroll.trajectories.dynamic_need import dynamic_need
    from squeezeroll.trajectories.jaw_trajectory import build_trajectory
    from squeezeroll.verify.certify import CertifyConfig, certify
    from squeezeroll.verify.checker import check as check_certificate
    from squeezeroll.verify.friction_curve import friction_curve
    from squeezeroll.verify.part_friction import friction_plan_options, part_friction

    if config.simulate and replay_html is None:
        raise SqueezeRollError("run_pipeline: simulate needs replay_html, the path of the meshcat replay.")
    if config.fabricated and fabricated_html is None:
        raise SqueezeRollError("run_pipeline: fabricated needs fabricated_html, the path of the worst part's replay.")
    step = on_step or (lambda name: None)
    t0 = time.perf_counter()

    step("part")
    part = load_part(part_path, units=config.units, select=select)
    mech = Mechanics(part.hull)
    check_against_part(mech, part.units, stroke=config.stroke, jaw_error=config.jaw_error,
                       names=("'stroke' (--stroke)", "'jaw_error' (--jaw-error)"))

    step("plan")
    kw = friction_plan_options(mech, config.margin) if config.objective == "friction" else {}
    plan, class_refusal = None, None
    tol = config.tolerance_class()
    if tol is not None and config.objective == "margin":  # plan for the process
        planned = plan_for_class(part, tol, start=config.start, stroke=config.stroke, mech=mech)
        plan, class_refusal = planned.plan, planned.refusal
    if plan is None:
        plan = make_plan(part, start=config.start, stroke=config.stroke, mech=mech, **kw)

    step("friction")
    pf = part_friction(part, mech, start=config.start, stroke=config.stroke, margin=config.margin)
    curve = friction_curve(part, mech, start=config.start, stroke=config.stroke)
    # An empty plan (every edge orientation already a goal state) has no trajectory and needs no friction.
    trajectory = build_trajectory(plan, mech) if plan.operations else None
    at_speed = dynamic_need(trajectory) if trajectory else None
    least_at_speed = dynamic_need(build_trajectory(pf.plan, mech)) if pf.plan.operations else None

    step("certificate")
    loads = config.friction_options(part.units)
    cert = certify(plan, mech, CertifyConfig(mu_available=config.mu_available, friction=loads,
                                             vertex_tolerance=config.vertex_tolerance, etch_bias=config.etch_bias,
                                             jaw_tilt_rad=config.jaw_tilt_rad, jaw_error=config.jaw_error,
                                             tolerance_samples=config.tolerance_samples, breaking_search=True,
                                             tolerance_curves=True))
    checked = check_certificate(json.loads(json.dumps(cert.to_dict())), check_plan_file=False)  # (as a file reads)
    # (the report shows the least-friction plan's friction, not its tolerances)
    least_cert = certify(pf.plan, mech, CertifyConfig(mu_available=config.mu_available, friction=loads,
                                                      tolerances=False))

    simulation = None
    if config.simulate and plan.operations:  # an empty plan moves nothing: nothing to simulate
        step("simulation")
        simulation = simulate_run(plan, mech, replay_html, simulate=simulate, mu=config.mu_available)
    fabricated = None
    if config.fabricated and plan.operations:
        step("fabricated")
        fabricated = fabricated_run(plan, mech, config, fabricated_html)
    return PipelineResult(config=config, part=part, mech=mech, stroke=config.stroke or mech.X_rev, plan=plan,
                          certificate=cert, checked=checked, part_friction=pf, curve=curve, at_speed=at_speed,
                          least_friction_certificate=least_cert, least_friction_at_speed=least_at_speed,
                          simulation=simulation, time_s=time.perf_counter() - t0, fabricated=fabricated,
                          class_refusal=class_refusal, cycle_time_s=trajectory.duration if trajectory else None)
