"""Plan certificates (verify/certificate.py): proof that a plan orients its part from every
start, that what it says of itself is true, that no roll slips with the friction the jaws
have, and by how much the jaws may err.

1. Replay (planner/replay.py) from every start of the plan's convention, independently of the
   plan's records.  ``edges``: every edge orientation.  ``any``: the grasp squeeze must come
   first; it takes every orientation into the basin of some state and every state's basin is
   met, so the set after it is all states whatever the samples (the samples only exercise it).
2. ``orients``: the final set is one class of the part's mechanical symmetry (the planner's
   goal, models/symmetry.py) and every roll keeps more than the mechanics' resolution from
   each threshold of the orientations before it (nearer, the outcome is not decided).
3. ``records``: each recorded set, the final set, ``reaches_one_class``, each roll's cell, the
   jaw-error margin and the symmetry orders agree with the replay and the mechanics; with
   ``expected_part``, the plan's part is that part.
4. ``friction``: for every roll and every orientation the replay puts before it, the Drake
   contact-wrench bound (contact_wrench.py) over the whole roll, with the closed form beside
   it when only the two contact forces act; judged against ``mu_available``.
5. ``margin`` against ``margin_required``.
6. ``vertex_tolerance_guaranteed`` (vertex_guarantee.py) whenever the plan orients: a proof that
   every part with hull vertices within that distance of the nominal ones is oriented the same
   way, with its trade-off against the jaw error; beside it, the adversarial search's smallest
   breaking part (tolerance.py).  ``vertex_tolerance`` judges a given (D, jaw error) pair: it
   holds only when the proof covers it (a refuting part, or the sampled check, names a failure).
"""
import time
from dataclasses import dataclass, field, replace

import numpy as np

from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.files import sha256_file
from squeezeroll.models.rollsets import ROUNDING_REL, threshold_gaps
from squeezeroll.models.wells import relied_well
from squeezeroll.models.symmetry import (class_states, hull_symmetry_order, is_one_class, margin_resolution,
                                         mechanical_symmetry_order)
from squeezeroll.planner.plan_file import tool_version
from squeezeroll.planner.replay import replay, start_orientations
from squeezeroll.verify.certificate import NOT_JUDGED, Certificate, RollFriction, StateFriction, Verdict
from squeezeroll.verify.contact_wrench import FrictionOptions
from squeezeroll.verify.evidence import orientations_before, plan_evidence
from squeezeroll.verify.roll_friction import roll_friction, roll_friction_closed_form
from squeezeroll.models.pose_bands import ToleranceClass, biased_hull
from squeezeroll.verify.tolerance import (breaks, plan_events, sample_class, smallest_breaking_part,
                                          smallest_breaking_scalar)
from squeezeroll.verify.vertex_guarantee import CLASS_JAW_TILT_MAX_RAD, largest_upper, prove_judged, vertex_guarantee

#: Hull vertices of two parts closer than this fraction of the part's size are the same part.
SAME_PART_REL = 1e-9


@dataclass(frozen=True)
class CertifyConfig:
    """What a certificate checks.  mu_available: the jaws' friction coefficient (None: friction
    not judged).  margin_required: jaw-error margin the gripper needs, part units (None: not
    judged).  friction: FrictionOptions (see contact_wrench.py).  The tolerance class to judge
    (None each: not part of it; none given: not judged): vertex_tolerance D and etch_bias B (part
    units), jaw_tilt_rad G, together with jaw errors up to ``jaw_error`` (part units);
    tolerance_samples members of it are also sampled.  breaking_search: run the adversarial
    searches for the smallest breaking vertex error, bias and tilt beside the guarantees (always
    when judging a class).  tolerance_curves: the trade-offs D(e) and D(G) (a second or so).
    tolerances: give the guaranteed tolerances at all (False: ``vertex_tolerance`` is None; a class
    cannot then be judged)."""
    mu_available: float = None
    margin_required: float = None
    friction: FrictionOptions = field(default_factory=FrictionOptions)
    vertex_tolerance: float = None
    etch_bias: float = None
    jaw_tilt_rad: float = None
    jaw_error: float = 0.0
    tolerance_samples: int = 200
    breaking_search: bool = False
    tolerance_curves: bool = False
    tolerances: bool = True
    any_samples: int = 4096
    seed: int = 0

    def __post_init__(self):
        for name in ("mu_available", "margin_required", "vertex_tolerance", "etch_bias", "jaw_tilt_rad"):
            v = getattr(self, name)
            if v is not None and not (isinstance(v, (int, float)) and np.isfinite(v) and v > 0):
                raise SqueezeRollError(f"CertifyConfig: {name} must be a positive number; given {v!r}.")
        if not (isinstance(self.jaw_error, (int, float)) and np.isfinite(self.jaw_error) and self.jaw_error >= 0):
            raise SqueezeRollError(f"CertifyConfig: jaw_error must be a length >= 0; given {self.jaw_error!r}.")
        if self.jaw_tilt_rad is not None and self.jaw_tilt_rad > CLASS_JAW_TILT_MAX_RAD:
            raise SqueezeRollError(f"CertifyConfig: jaw_tilt_rad must be at most {CLASS_JAW_TILT_MAX_RAD} rad (the model of a "
                                   f"small tilt); given {self.jaw_tilt_rad!r}.")
        if not self.tolerances and self.tolerance_class is not None:
            raise SqueezeRollError("CertifyConfig: a tolerance class is judged only with tolerances on; given "
                                   "tolerances=False.")
        if not (isinstance(self.tolerance_samples, int) and self.tolerance_samples >= 1):
            raise SqueezeRollError(f"CertifyConfig: tolerance_samples must be a positive integer; "
                                   f"given {self.tolerance_samples!r}.")

    def to_dict(self):
        return {"mu_available": self.mu_available, "margin_required": self.margin_required,
                "friction": self.friction.to_dict(), "vertex_tolerance": self.vertex_tolerance,
                "etch_bias": self.etch_bias, "jaw_tilt_rad": self.jaw_tilt_rad, "jaw_error": self.jaw_error, "tolerance_samples": self.tolerance_samples, "any_samples": self.any_samples, "seed": self.seed}

    @property
    def tolerance_class(self):
        """The ToleranceClass to judge, or None."""
        if self.vertex_tolerance is None and self.etch_bias is None and self.jaw_tilt_rad is None:
            return None
        return ToleranceClass(vertex_error=self.vertex_tolerance or 0.0, etch_bias=self.etch_bias or 0.0,
                              jaw_tilt_rad=self.jaw_tilt_rad or 0.0, jaw_error=self.jaw_error)


def _before(mech, plan, rep, i):
    """(labels, F values, thetas) of the orientations before operation i (evidence.py), edge
    orientations labelled in words, or None before a first roll of an ``any`` plan."""
    before = orientations_before(mech, plan, rep, i)
    if before is None:
        return None
    labels = [s if isinstance(s, int) else f"edge orientation [{s[0]}, {s[1]}]" for s in before[0]]
    return labels, before[1], before[2]


def _orients(mech, plan, rep, g, resolution):
    reasons = []
    ops = plan.operations
    if plan.start == "any" and (not ops or ops[0].kind != "squeeze"):
        reasons.append("a plan for start 'any' must begin with the grasp squeeze (the orientation is unknown "
                       "before it)")
    for i, (op, margin) in enumerate(zip(ops, rep.margins), start=1):
        if op.kind == "roll" and margin is not None and margin < resolution:
            reasons.append(f"operation {i} rolls by x = {op.x:.9g} {plan.part.units}, {margin:.3g} from a threshold: "
                           f"within the resolution {resolution:.3g}, its outcome is not decided")
    final = rep.final_states or []
    if not is_one_class(final, mech.num_states, g):
        reasons.append(f"the plan ends in states {list(final)}, not in one class of the part's {g}-fold "
                       f"mechanical symmetry ({mech.num_states // g} classes of {g} states, e.g. {class_states(mech.num_states, g, 0)}); "
                       f"it does not orient the part")
    return Verdict.of(reasons)


def _records(mech, plan, rep, g, resolution, expected_part):
    reasons = []
    ops = plan.operations
    if len(plan.sets) != len(ops):
        reasons.append(f"the plan records {len(plan.sets)} sets for {len(ops)} operations")
    for i, (got, want) in enumerate(zip(rep.sets, plan.sets), start=1):
        if list(got) != sorted(int(s) for s in want):
            reasons.append(f"operation {i} ({ops[i - 1].kind}) reaches states {list(got)}; the plan records "
                           f"{sorted(int(s) for s in want)}")
    final = list(rep.final_states or [])
    if sorted(plan.final_states) != final:
        reasons.append(f"the plan claims the final states {sorted(plan.final_states)}; the replay ends in {final}")
    reasons += _recorded_figures(plan)
    truly = is_one_class(final, mech.num_states, g)
    if plan.reaches_one_class != truly:
        reasons.append(f"the plan claims reaches_one_class = {plan.reaches_one_class}; the replay "
                       f"{'does' if truly else 'does not'} end in one class")
    for i, op in enumerate(ops):
        if op.kind != "roll" or op.cell is None:
            continue
        before = _before(mech, plan, rep, i)
        if before is None:
            continue
        below, above = threshold_gaps(mech, before[1], [op.x])
        true_cell = (op.x - float(below[0]), op.x + float(above[0]))
        if max(abs(op.cell[0] - true_cell[0]), abs(op.cell[1] - true_cell[1])) > resolution:
            reasons.append(f"operation {i + 1} records the cell ({op.cell[0]:.9g}, {op.cell[1]:.9g}); the cell of "
                           f"x = {op.x:.9g} is ({true_cell[0]:.9g}, {true_cell[1]:.9g})")
    measured, claimed = rep.jaw_error_margin, plan.jaw_error_margin
    if (measured is None) != (claimed is None) or \
            (claimed is not None and claimed > measured + ROUNDING_REL * mech.X_rev):
        reasons.append(f"the plan claims a jaw-error margin of {claimed!r}; the replay measures {measured!r}")
    k = hull_symmetry_order(mech.hull)
    if plan.symmetry_order != k or plan.mechanical_symmetry_order != g:
        reasons.append(f"the plan claims symmetry orders {plan.symmetry_order} (shape) and "
                       f"{plan.mechanical_symmetry_order} (jaw distance); the part has {k} and {g}")
    if expected_part is not None:
        size = float(np.ptp(expected_part.hull, axis=0).max())
        same = expected_part.units == plan.part.units and expected_part.hull.shape == plan.part.hull.shape and \
            np.allclose(expected_part.hull, plan.part.hull, atol=SAME_PART_REL * size, rtol=0)
        if not same:
            reasons.append(f"the plan is for the part {plan.part.name!r} (sha256 {plan.part.sha256[:12]}), not the "
                           f"given part {expected_part.name!r} (sha256 {expected_part.sha256[:12]})")
    return Verdict.of(reasons)


def _recorded_figures(plan):
    """Reasons against the figures a plan file repeats (Plan.recorded) that its operations, final
    set and symmetry contradict."""
    if not plan.recorded:
        return []
    true = {"length": plan.length, "rolls": len(plan.rolls), "final_states": sorted(plan.final_states),
            "total_travel": plan.total_travel, "paper_notation": plan.paper_notation(),
            "oriented_up_to": plan.oriented_up_to()}
    reasons = []
    for key, said in plan.recorded.items():
        want = true[key]
        if key == "total_travel":
            same = isinstance(said, (int, float)) and abs(said - want) <= 1e-9 * max(1.0, want)
        else:
            same = said == want
        if not same:
            reasons.append(f"the plan file says {key} = {said!r}; its operations give {want!r}")
    return reasons


def _friction(mech, plan, rep, config, scene):
    """(rolls, mu_required, reasons): the friction every roll needs from every orientation before it."""
    context = scene.create_context()
    closed_applies = not config.friction.loads
    rolls, reasons, mu_required = [], [], 0.0
    for i, op in enumerate(plan.operations):
        if op.kind != "roll":
            continue
        before = _before(mech, plan, rep, i)
        if before is None:
            reasons.append(f"operation {i + 1} is a roll from an unknown orientation: its friction is not bounded")
            continue
        per_state, worst = [], 0.0
        for label, theta in zip(before[0], before[2]):
            at = config.mu_available if config.friction.loads and config.mu_available is not None else None
            rf = roll_friction(mech, scene, float(theta), op.x, config.friction, context=context, forces_at=at)
            cf = float(roll_friction_closed_form(mech, float(theta), op.x)[0]) if closed_applies else None
            per_state.append(StateFriction(state=label, theta=float(theta), mu_required=_finite_or_none(rf.mu),
                                           theta_worst=float(rf.theta_worst), achievable=bool(rf.achievable),
                                           mu_closed_form=cf,
                                           forces=tuple(e.forces for e in rf.evaluations if e.forces)))
            worst = max(worst, rf.mu)
            what = f"roll at operation {i + 1} (x = {op.x:.6g} {plan.part.units}) from {_label(label)}"
            if not rf.achievable:
                reasons.append(f"{what} cannot be done without slipping at any friction up to "
                               f"{config.friction.mu_cap:g}")
            elif config.mu_available is not None and rf.mu > config.mu_available:
                reasons.append(f"{what} needs mu = {rf.mu:.6g} > {config.mu_available:g}")
        rolls.append(RollFriction(operation=i + 1, x=op.x, mu_required=_finite_or_none(worst),
                                  per_state=tuple(per_state)))
        mu_required = max(mu_required, worst)
    return tuple(rolls), mu_required, reasons


def certify(plan, mech, config=CertifyConfig(), *, plan_path=None, scene=None, expected_part=None, dynamic=None):
    """The Certificate of ``plan`` (planner.plan.Plan) with Mechanics ``mech``.  expected_part: the
    Part the plan must be for (None: the plan's own part).  dynamic: the need of the plan's
    trajectory at its speeds (trajectories.dynamic_need.DynamicNeed, or anything with
    ``mu_dynamic`` and ``to_dict()``): friction is then judged against the larger of it and the
    quasi-static need."""
    from squeezeroll.models.drake.scene import build_scene

    t0 = time.perf_counter()
    g = mechanical_symmetry_order(mech)
    resolution = margin_resolution(mech, g)
    theta0 = start_orientations(mech, plan.start, samples=config.any_samples, seed=config.seed)
    rep = replay(mech, plan.operations, theta0, plan.min_well_depth)
    orients = _orients(mech, plan, rep, g, resolution)
    records = _records(mech, plan, rep, g, resolution, expected_part)

    scene = scene or build_scene(part=plan.part)
    rolls, mu_required, friction_reasons = _friction(mech, plan, rep, config, scene)
    mu_dynamic = None
    if dynamic is not None:
        if config.friction.loads:
            raise SqueezeRollError("certify: the landing model of a trajectory holds without gravity or adhesion; "
                                   "certify a trajectory without them.")
        mu_dynamic = float(dynamic.mu_dynamic)
        if config.mu_available is not None and mu_dynamic > config.mu_available:
            friction_reasons.append(f"at the trajectory's speeds the rolls need mu = {mu_dynamic:.6g} > "
                                    f"{config.mu_available:g} (edge landings, verify/landing.py)")
    friction = NOT_JUDGED if config.mu_available is None else Verdict.of(friction_reasons)

    margin = rep.jaw_error_margin
    margin_verdict = NOT_JUDGED
    if config.margin_required is not None:
        short = margin is not None and margin < config.margin_required - ROUNDING_REL * mech.X_rev
        margin_verdict = Verdict.of([f"the jaw-error margin is {margin:.6g} {plan.part.units}, less than the "
                                     f"required {config.margin_required:g}"] if short else [])

    tolerance, tol_verdict = _vertex_tolerance(mech, plan, rep, orients, config)

    wells = relied_well(mech, rep.sets, plan.min_well_depth)
    final = tuple(int(s) for s in (rep.final_states or []))
    goal = tuple(class_states(mech.num_states, g, final[0])) if final else ()
    return Certificate(
        plan_path=str(plan_path) if plan_path else None, plan_sha256=sha256_file(plan_path) if plan_path else None,
        paper_notation=plan.paper_notation(), start=plan.start, length=plan.length,
        part_name=plan.part.name, part_sha256=plan.part.sha256, units=plan.part.units,
        hull=tuple(tuple(float(c) for c in v) for v in plan.part.hull),
        orients=orients, records=records, friction=friction, margin=margin_verdict, vertex_tolerance=tol_verdict,
        final_states=final, goal_states=goal, evidence=plan_evidence(mech, plan, rep, goal),
        operations=tuple(plan.operations), vertices=tuple(map(tuple, plan.part.vertices.tolist())),
        ring_sizes=tuple(plan.part.ring_sizes),
        mechanical_symmetry_order=g, starts=int(len(theta0)), replay_sets=tuple(tuple(s) for s in rep.sets),
        jaw_error_margin=margin, margin_resolution=resolution, margin_required=config.margin_required,
        mu_available=config.mu_available, mu_required=_finite_or_none(mu_required), rolls=rolls, tolerance=tolerance,
        wells=wells, mu_required_dynamic=mu_dynamic, dynamic=None if dynamic is None else dynamic.to_dict(),
        config=config.to_dict(), generator={"tool": "squeezeroll", "version": tool_version()},
        scene={"length_unit_m": scene.scale.length_unit_m, "force_unit_N": scene.scale.force_unit_N},
        time_s=time.perf_counter() - t0)


def _finite_or_none(x):
    """``x`` as a float for the certificate's JSON, None where it is None or not finite (not a formatter:
    text for people comes from models.numbers.fmt)."""
    return None if x is None or not np.isfinite(x) else float(x)


def _label(state):
    return f"state {state}" if isinstance(state, int) else state


def _vertex_tolerance(mech, plan, rep, orients, config):
    """(tolerance dict or None, Verdict): the guarantees and the breaking members when the plan
    orients, and the judged class."""
    u, tol, jaw_error = plan.part.units, config.tolerance_class, config.jaw_error
    if not config.tolerances:
        return None, NOT_JUDGED
    planned_for = tol is None and plan.tolerance_class is not None
    if planned_for:  # the process the plan was planned for (planner/class_plan.py), unless told another
        tol = plan.tolerance_class if not jaw_error else plan.tolerance_class.with_(jaw_error=jaw_error)
        jaw_error = tol.jaw_error
    if not orients.holds:
        verdict = NOT_JUDGED if tol is None else Verdict.of(["no tolerance: the plan does not orient the "
                                                             "nominal part"])
        return None, verdict
    guarantee = vertex_guarantee(mech, plan, rep, jaw_error, curves=config.tolerance_curves)
    searched = config.breaking_search or tol is not None
    found = {}
    if searched:
        found["vertex_error"] = smallest_breaking_part(plan, mech, rep, plan_events(mech, plan, rep), seed=config.seed)
        upper = largest_upper(mech)
        found["etch_bias"] = smallest_breaking_scalar(plan, mech, rep, "etch_bias", upper["etch_bias"])
        found["jaw_tilt_rad"] = smallest_breaking_scalar(plan, mech, rep, "jaw_tilt_rad", CLASS_JAW_TILT_MAX_RAD)
        guarantee = _withdraw_contradicted(guarantee, found, u)
    out = guarantee.to_dict()
    e, j = mech.state_label[rep.final_states[0]]
    v = guarantee.vertex
    out["statement"] = (f"every part whose hull vertices lie within {v.value:.6g} {u} of these, with every roll off by "
                        f"up to {jaw_error:g} {u}, ends within {v.pose_within_rad:.3g} rad of state [{e}, {j}] "
                        f"or its pi twin" if v.pose_within_rad is not None else
                        "no vertex error is proven: " + v.holds_open)
    out["breaking_searched"] = searched
    b = found.get("vertex_error")
    out["breaking_part"] = None if b is None else {"vertex_error": b.D, **b.to_dict(u)}
    if b is not None:
        out["guaranteed_over_breaking"] = guarantee.vertex.value / b.D
    for axis, key in (("etch_bias", "etch_bias"), ("jaw_tilt_rad", "jaw_tilt")):
        m = found.get(axis)
        out[key]["breaking"] = None if m is None else m.to_dict(u)
        if m is not None:
            out[key]["guaranteed_over_breaking"] = out[key]["guaranteed"] / abs(m.value)
    if tol is None:
        return out, NOT_JUDGED
    out["checked"] = {**tol.to_dict(), "class_from": "the plan (planned for it)" if planned_for else "the configuration"}
    proof, cells = prove_judged(mech, plan, rep, tol)
    refuting = _refuting_member(plan, mech, rep, tol, found)  # a proof never stands against a member that breaks
    if proof.proven and refuting is None:
        out["checked"].update(verdict="proven", pose_within_rad=proof.pose_within_rad,
                              **({"cells": [list(c) for c in cells]} if cells else {}))
        return out, Verdict.of([])
    sampled = sample_class(plan, mech, rep, tol, samples=config.tolerance_samples, seed=config.seed)
    out["sampled"] = sampled.to_dict()
    if refuting is not None:
        why = f"refuted: {refuting}"
    elif sampled.failures:
        why = (f"refuted: {sampled.failures} of {sampled.samples} sampled members of the class end out of the "
               f"nominal final pose, nearer another state (worst {sampled.worst_pose_error_rad:.4g} rad off)")
    else:
        why = f"not proven: {proof.reason}; no breaking member was found"
    out["checked"].update(verdict=why.split(":")[0])
    return out, Verdict.of([why])


def _withdraw_contradicted(guarantee, found, units):
    """``guarantee`` with every guaranteed tolerance that a breaking member the searches ``found``
    lies within withdrawn (value 0, no pose band, the member named): a proof never stands
    against a member that breaks."""
    bounds = {"vertex": ("vertex_error", guarantee.vertex, lambda m: m.D),
              "etch_bias": ("etch_bias", guarantee.etch_bias, lambda m: abs(m.value)),
              "jaw_tilt": ("jaw_tilt_rad", guarantee.jaw_tilt, lambda m: abs(m.value))}
    changed = {}
    for name, (axis, bound, size) in bounds.items():
        m = found.get(axis)
        if m is not None and bound.value > 0 and size(m) <= bound.value:
            changed[name] = replace(bound, value=0.0, pose_within_rad=None, cells=(),
                                    holds_open=f"withdrawn: a member with {axis} {size(m):.6g} {units} breaks the plan "
                                               f"within the proof's {bound.value:.6g}")
    if "vertex" in changed:  # the vertex error's trade-off curves start from the withdrawn value
        changed.update(tradeoff=(), tilt_tradeoff=())
    return replace(guarantee, **changed) if changed else guarantee


def _refuting_member(plan, mech, rep, tol, found):
    """A description of a member of ``tol`` that breaks the plan, from the searches' findings and
    the class's corners (bias +-B with tilt +-G, on the nominal hull and on the breaking vertex
    direction scaled to D), or None."""
    hull = mech.hull
    b = found.get("vertex_error")
    shapes = [("the nominal hull", np.zeros_like(hull))]
    if b is not None and tol.vertex_error > 0:
        step = np.minimum(1.0, tol.vertex_error / b.D) * (b.hull - hull)
        shapes.append((f"the breaking vertex direction at {min(b.D, tol.vertex_error):.4g}", step))
    for axis in ("etch_bias", "jaw_tilt_rad"):
        m = found.get(axis)
        if m is not None and abs(m.value) <= getattr(tol, axis):
            bias, tilt = (m.value, 0.0) if axis == "etch_bias" else (0.0, m.value)
            got = breaks(plan, mech, rep, biased_hull(hull, bias), tilt)
            if got is not None:
                return f"{axis.replace('_', ' ')} {m.value:.4g} ends {got[0]:.4g} rad from the nominal final pose"
    for what, move in shapes:
        for bias in sorted({-tol.etch_bias, 0.0, tol.etch_bias}):
            for tilt in sorted({-tol.jaw_tilt_rad, 0.0, tol.jaw_tilt_rad}):
                if not move.any() and bias == 0 and tilt == 0:
                    continue
                got = breaks(plan, mech, rep, biased_hull(hull, bias) + move, tilt)
                if got is not None:
                    return (f"{what} with bias {bias:.4g} and tilt {tilt:.4g} rad ends {got[0]:.4g} rad from the "
                            f"nominal final pose, nearer another state (its pose ends {got[1]:.3g} rad away)")
    return None
