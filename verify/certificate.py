"""The certificate of a plan as typed values; JSON (``"schema": "squeezeroll.certificate/2"``)
only at the file boundary (``Certificate.to_dict``).

A certificate keeps its verdicts apart.  Each is *judged* (it was asked for and decided) or
not, and holds or fails with the reasons why:

- ``orients``: replayed from every start of the plan's convention, the plan ends in one class
  of the part's mechanical symmetry (the planner's goal), and no roll sits within the
  mechanics' resolution of a threshold.  Always judged.
- ``records``: what the plan says of itself (the set after each operation, the final set,
  ``reaches_one_class``, each roll's cell, the jaw-error margin, the symmetry orders) is true
  of the replay.  Always judged.
- ``friction``: every roll, from every orientation it may meet, needs at most the jaws'
  friction coefficient.  Judged only with ``mu_available``.
- ``margin``: the replayed jaw-error margin is at least the required one.  Judged only with
  ``margin_required``.
- ``vertex_tolerance``: every part with hull vertices off by up to D (and rolls off by up to
  the jaw error) ends in the same labelled set: proven by the guarantee
  (verify/vertex_guarantee.py), refuted by a breaking part or a failing sample.  Judged only
  with a tolerance.  The guarantee itself (``vertex_tolerance_guaranteed``) is always given when
  the plan orients.

``certified`` is true only when every judged verdict holds; ``not_judged`` names the rest.
"""
from dataclasses import dataclass, field, replace
from typing import Optional, Tuple, Union

from squeezeroll.models.files import sha256_file

SCHEMA_ID = "squeezeroll.certificate/2"
VERDICTS = ("orients", "records", "friction", "margin", "vertex_tolerance")


def verdict_status(certified, friction_judged):
    """The verdict a person reads, from a certificate's ``certified`` and whether the jaws' friction
    was judged: ``certified`` (friction judged and every judged claim holds), ``not certified`` (a
    judged claim fails) or ``friction not judged`` (every judged claim holds, no jaws' mu given)."""
    if not certified:
        return "not certified"
    return "certified" if friction_judged else "friction not judged"


@dataclass(frozen=True)
class Verdict:
    """One check: judged (asked for and decided), holds (None when not judged), why it fails."""
    judged: bool
    holds: Optional[bool] = None
    reasons: Tuple[str, ...] = ()

    @staticmethod
    def of(reasons):
        """A judged verdict that holds exactly when there is no reason against it."""
        return Verdict(judged=True, holds=not reasons, reasons=tuple(reasons))

    def to_dict(self):
        return {"judged": self.judged, "holds": self.holds, "reasons": list(self.reasons)}


NOT_JUDGED = Verdict(judged=False)


@dataclass(frozen=True)
class StateFriction:
    """The friction one roll needs from one orientation it may start in.

    state: a state id, or the label of an edge orientation (first roll of an ``edges`` plan).
    theta: that orientation (rad).  mu_required: the Drake contact-wrench bound over the whole
    roll (None: not achievable up to the program's cap).  theta_worst: where it is reached
    (rad).  mu_closed_form: |cot beta| maximised over the roll, when only the two contact
    forces act (else None)."""
    state: Union[int, str]
    theta: float
    mu_required: Optional[float]
    theta_worst: float
    achievable: bool
    mu_closed_form: Optional[float] = None
    #: With gravity, adhesion or preload and a judged mu: at each evaluated configuration, contact
    #: forces that hold the part at that mu (FrictionProgram.force_record), for a checker.
    forces: Tuple[dict, ...] = ()

    def to_dict(self):
        out = {"state": self.state, "theta": self.theta, "mu_required": self.mu_required,
               "theta_worst": self.theta_worst, "achievable": self.achievable}
        if self.mu_closed_form is not None:
            out["mu_closed_form"] = self.mu_closed_form
        if self.forces:
            out["forces"] = list(self.forces)
        return out


@dataclass(frozen=True)
class RollFriction:
    """One roll of the plan: operation (1-based), x (part units), the largest need over the
    orientations before it, and each of them."""
    operation: int
    x: float
    mu_required: Optional[float]
    per_state: Tuple[StateFriction, ...]

    def to_dict(self):
        return {"operation": self.operation, "x": self.x, "mu_required": self.mu_required,
                "per_state": [e.to_dict() for e in self.per_state]}


@dataclass(frozen=True)
class Certificate:
    """What ``verify.certify.certify`` proved of one plan.  Lengths in ``units`` (the part's)."""
    plan_path: Optional[str]
    plan_sha256: Optional[str]
    paper_notation: str
    start: str
    length: int
    part_name: str
    part_sha256: str
    units: str
    hull: Tuple[Tuple[float, float], ...]
    orients: Verdict
    records: Verdict
    friction: Verdict
    margin: Verdict
    vertex_tolerance: Verdict
    #: The goal: state ids of the class the final set must be (the final set's class), and
    #: the mechanical symmetry order g it is a class of.
    final_states: Tuple[int, ...]
    goal_states: Tuple[int, ...]
    mechanical_symmetry_order: int
    starts: int
    replay_sets: Tuple[Tuple[int, ...], ...]
    jaw_error_margin: Optional[float]
    margin_resolution: float
    margin_required: Optional[float]
    mu_available: Optional[float]
    mu_required: Optional[float]
    rolls: Tuple[RollFriction, ...]
    #: The guaranteed vertex tolerance, its trade-off with the jaw error, the adversarial search's
    #: breaking part and (when judged) the sampled check (verify/certify.py).
    tolerance: Optional[dict]
    #: The shallowest well the plan's sets rely on (part units), its state, and every state's depth.
    wells: Optional[dict]
    config: dict
    scene: dict
    generator: dict = field(default_factory=dict)
    #: The plan's operations (planner.operations Squeeze / Roll; x exact, part units) and the
    #: part's input vertices.
    operations: Tuple[object, ...] = ()
    vertices: Tuple[Tuple[float, float], ...] = ()
    #: The number of vertices in each ring of the part's outline ((N,): one polygon).
    ring_sizes: Tuple[int, ...] = ()
    #: What verify/checker.py needs to re-derive every claim from the hull (verify/evidence.py).
    evidence: dict = field(default_factory=dict)
    #: The friction the rolls need at a trajectory's speeds (verify/landing.py; None: no trajectory
    #: given) and what it was computed from (trajectories/dynamic_need.py).
    mu_required_dynamic: Optional[float] = None
    dynamic: Optional[dict] = None
    time_s: float = field(default=0.0, compare=False)

    @property
    def verdicts(self):
        return {name: getattr(self, name) for name in VERDICTS}

    @property
    def certified(self):
        return all(v.holds for v in self.verdicts.values() if v.judged)

    @property
    def certified_for(self):
        return [name for name, v in self.verdicts.items() if v.judged and v.holds]

    @property
    def not_judged(self):
        return [name for name, v in self.verdicts.items() if not v.judged]

    @property
    def mu_required_closed_form(self):
        """The largest closed-form (two-force, |cot beta|) need over every roll of the plan from every
        orientation before it (0 without rolls)."""
        return max((e.mu_closed_form or 0.0 for r in self.rolls for e in r.per_state), default=0.0)

    @property
    def reasons(self):
        return [r for v in self.verdicts.values() for r in v.reasons]

    def for_plan_file(self, path, *, recorded_as=None):
        """This certificate bound to the plan file at ``path`` (its sha256), the path recorded as
        ``recorded_as`` (default: ``path``; a report folder records its relative name)."""
        return replace(self, plan_path=str(recorded_as or path), plan_sha256=sha256_file(path))

    def to_dict(self):
        return {
            "schema": SCHEMA_ID,
            "generator": self.generator,
            "plan": {"path": self.plan_path, "sha256": self.plan_sha256, "paper_notation": self.paper_notation,
                     "start": self.start, "length": self.length, "operations": [op.to_dict() for op in self.operations]},
            "part": {"name": self.part_name, "sha256": self.part_sha256, "units": self.units,
                     "vertices": [list(v) for v in self.vertices], "hull": [list(v) for v in self.hull],
                     **({"rings": list(self.ring_sizes)} if len(self.ring_sizes) > 1 else {})},
            "certified": self.certified,
            "certified_for": self.certified_for,
            "not_judged": self.not_judged,
            "verdicts": {name: v.to_dict() for name, v in self.verdicts.items()},
            "final_states": list(self.final_states),
            "goal_states": list(self.goal_states),
            "mechanical_symmetry_order": self.mechanical_symmetry_order,
            "replay": {"starts": self.starts, "sets": [list(s) for s in self.replay_sets]},
            "jaw_error_margin": self.jaw_error_margin,
            "margin_resolution": self.margin_resolution,
            "margin_required": self.margin_required,
            "mu_available": self.mu_available,
            "mu_required": self.mu_required,
            "mu_required_dynamic": self.mu_required_dynamic,
            "dynamic": self.dynamic,
            "rolls": [r.to_dict() for r in self.rolls],
            "vertex_tolerance": self.tolerance,
            "vertex_tolerance_guaranteed": (self.tolerance or {}).get("vertex_tolerance_guaranteed"),
            "wells": self.wells,
            "reasons": self.reasons,
            "config": self.config,
            "scene": self.scene,
            "evidence": self.evidence,
            "time_s": self.time_s,
        }
