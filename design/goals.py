"""The goals a drawing must meet, and whether a drawing meets them (with the project's planner,
friction, tolerance proofs and certificate; nothing here judges a plan by itself).

``judge(part, goals)`` is the search's cheap test: the mechanics (no marginal state, wells at
least H deep, the symmetry ``--orient full`` forbids), the plan (planner/plan.py, or the plan
proven for the tolerance class, planner/class_plan.py), its length and its closed-form friction
(verify/closed_form.py).  ``judge(..., certified=True)`` adds the certificate
(verify/certify.py) with the friction at the default trajectory's speed
(trajectories/dynamic_need.py), which the independent checker (verify/checker.py) must
verify: only such a drawing meets the goals.
"""
from dataclasses import dataclass

import numpy as np

from squeezeroll.models.errors import DegenerateMechanics, SqueezeRollError
from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.symmetry import mechanical_symmetry_order
from squeezeroll.models.wells import well_depths
from squeezeroll.planner.class_plan import plan_for_class
from squeezeroll.planner.plan import make_plan
from squeezeroll.verify.certify import CertifyConfig, certify
from squeezeroll.verify.checker import check
from squeezeroll.verify.closed_form import FrictionTable
from squeezeroll.verify.part_friction import friction_plan_options
from squeezeroll.verify.vertex_guarantee import marginal_states

#: The goals in the order a failure is named (the first that fails is the one reported).
GOAL_ORDER = ("mechanics", "marginal", "wells", "orient", "tolerance", "length", "mu", "certificate")
ORIENTS = ("hull", "full")


@dataclass(frozen=True)
class Goals:
    """What the designer asks.  mu: the jaws' friction coefficient the plan must be certified at
    (None: friction not a goal).  max_length: most operations (None: any).  orient: 'hull' (up to
    the hull's symmetry) or 'full' (one state and its pi twin).  tolerance: the
    models.pose_bands.ToleranceClass to prove (None: none).  jaw_error: part units; without a
    class, the jaw-error margin the plan must keep.  min_well_depth: part units, the shallowest
    well allowed (0: any).  start: the plans' start convention."""
    mu: float = None
    max_length: int = None
    orient: str = "hull"
    tolerance: object = None
    jaw_error: float = 0.0
    min_well_depth: float = 0.0
    start: str = "any"

    def __post_init__(self):
        if self.orient not in ORIENTS:
            raise SqueezeRollError(f"Goals: orient must be one of {', '.join(ORIENTS)}; given {self.orient!r}.")
        if self.mu is not None and not (np.isfinite(self.mu) and self.mu > 0):
            raise SqueezeRollError(f"Goals: mu must be a positive number; given {self.mu!r}.")
        if self.max_length is not None and not (isinstance(self.max_length, int) and self.max_length >= 1):
            raise SqueezeRollError(f"Goals: max_length must be a positive integer; given {self.max_length!r}.")
        for name in ("jaw_error", "min_well_depth"):
            v = getattr(self, name)
            if not (np.isfinite(v) and v >= 0):
                raise SqueezeRollError(f"Goals: {name} must be a length >= 0; given {v!r}.")

    def words(self, units):
        """The goals in words, for a report."""
        out = [f"certified at mu {self.mu:g} (quasi-static and at the default trajectory's speed)"
               if self.mu is not None else "",
               f"at most {self.max_length} operations" if self.max_length is not None else "",
               "one state and its pi twin" if self.orient == "full" else "oriented up to the hull's symmetry",
               "no marginal state"]
        if self.tolerance is not None:
            from squeezeroll.planner.class_plan import describe_class
            out.append(f"proven for the class ({describe_class(self.tolerance, units)})")
        elif self.jaw_error:
            out.append(f"jaw-error margin at least {self.jaw_error:g} {units}")
        if self.min_well_depth:
            out.append(f"no well shallower than {self.min_well_depth:g} {units}")
        return [w for w in out if w]

    def certify_config(self):
        tol = self.tolerance
        return CertifyConfig(mu_available=self.mu, margin_required=self.jaw_error if tol is None and self.jaw_error
                             else None, vertex_tolerance=tol.vertex_error or None if tol else None,
                             etch_bias=tol.etch_bias or None if tol else None,
                             jaw_tilt_rad=tol.jaw_tilt_rad or None if tol else None,
                             jaw_error=tol.jaw_error if tol else 0.0)


@dataclass
class Judgement:
    """A drawing judged against Goals: ``failed`` ((goal, words), ...) in GOAL_ORDER, empty when
    every goal is met; the plan and its figures (mu_required: the certificate's, else the closed
    form; vertex_tolerance_guaranteed: part units, from the certificate); cert: the
    verify.certificate.Certificate (certified=True only) and ``dynamic`` the need at speed."""
    part: object
    mech: object = None
    plan: object = None
    failed: tuple = ()
    mu_required: float = None
    cert: object = None
    dynamic: object = None

    @property
    def met(self):
        return not self.failed

    @property
    def nearness(self):
        """Sort key of a failing drawing: fewer failed goals, then less friction, is nearer."""
        return len(self.failed), self.mu_required if self.mu_required is not None else float("inf")

    @property
    def first_failure(self):
        return self.failed[0] if self.failed else None

    @property
    def vertex_tolerance_guaranteed(self):
        t = None if self.cert is None else self.cert.tolerance
        return None if not t else t["vertex_tolerance_guaranteed"]


def plan_need(mech, plan):
    """The closed-form friction ``plan`` needs (the largest over its rolls and the orientations
    before each), 0 for a plan without rolls; None before a first roll of an ``any`` plan."""
    table, need, before = None, 0.0, None
    for i, op in enumerate(plan.operations):
        if op.kind == "roll":
            if i == 0:
                if plan.start != "edges":
                    return None
                F = mech.edge_F
            else:
                F = mech.state_F[np.asarray(before, dtype=int)]
            table = table or FrictionTable(mech)
            need = max(need, float(table.need(F, [op.x]).max()))
        before = plan.sets[i]
    return need


def _plans(part, mech, goals):
    """(candidate plans, refusal): the plan proven for the class, or the shortest plan and (with a
    friction goal) the least-friction one."""
    H = goals.min_well_depth
    if goals.tolerance is not None:
        r = plan_for_class(part, goals.tolerance, start=goals.start, min_well_depth=H, mech=mech)
        return ([r.plan] if r.plan is not None else []), r.refusal
    plans = [make_plan(part, start=goals.start, mech=mech, min_margin=goals.jaw_error, min_well_depth=H)]
    if goals.mu is not None:
        plans.append(make_plan(part, start=goals.start, mech=mech, min_well_depth=H,
                               **friction_plan_options(mech, goals.jaw_error or None)))
    return plans, None


def _plan_failures(mech, plan, goals):
    out = []
    if not plan.reaches_one_class:
        out.append(("orient", f"no plan orients the part ({plan.oriented_up_to()})"))
    if goals.max_length is not None and plan.length > goals.max_length:
        out.append(("length", f"the plan needs {plan.length} operations, more than {goals.max_length}"))
    need = plan_need(mech, plan)
    if goals.mu is not None and need is None:
        out.append(("mu", "the plan's first roll is from an unknown orientation: its friction is not bounded"))
    elif goals.mu is not None and need > goals.mu:
        out.append(("mu", f"the plan needs mu {need:.4g}, more than {goals.mu:g}"))
    return out, need


def judge(part, goals, *, certified=False):
    """The Judgement of ``part`` (models.part.Part) against ``goals``."""
    try:
        mech = Mechanics(part.hull)
    except DegenerateMechanics as exc:
        return Judgement(part, failed=(("mechanics", str(exc)),))
    failed = []
    marginal = marginal_states(mech)
    if marginal:
        failed.append(("marginal", f"marginal state [{marginal[0]['edge']}, {marginal[0]['jaw']}]: "
                                   f"{marginal[0]['why']}"))
    if goals.min_well_depth:
        depth = float(well_depths(mech).min())
        if depth < goals.min_well_depth:
            failed.append(("wells", f"the shallowest well is {depth:.4g} {part.units} deep, under "
                                    f"{goals.min_well_depth:g}"))
    g = mechanical_symmetry_order(mech)
    if goals.orient == "full" and g > 2:
        failed.append(("orient", f"the jaw-distance function has {g}-fold symmetry: every plan ends in {g} states, "
                                 f"not one and its pi twin"))
    try:
        plans, refusal = _plans(part, mech, goals)
    except SqueezeRollError as exc:  # a hull the exact planner refuses (too near a degenerate one)
        return Judgement(part, mech, failed=_ordered(failed + [("mechanics", str(exc))]))
    if not plans:
        failed.append(("tolerance", refusal))
        return Judgement(part, mech, failed=_ordered(failed))
    best = None
    for plan in plans:
        plan_failed, need = _plan_failures(mech, plan, goals)
        if best is None or len(plan_failed) < len(best[1]):
            best = (plan, plan_failed, need)
    plan, plan_failed, need = best
    failed += plan_failed
    out = Judgement(part, mech, plan, failed=_ordered(failed), mu_required=need)
    if certified and out.met:
        _certify(out, goals)
    return out


def _certify(out, goals):
    """Certify the Judgement's plan (with the friction at the default trajectory's speed when
    friction is a goal); a failed certificate is the goal 'certificate'."""
    from squeezeroll.trajectories.dynamic_need import dynamic_need
    from squeezeroll.trajectories.jaw_trajectory import build_trajectory

    plan, mech = out.plan, out.mech
    dynamic = dynamic_need(build_trajectory(plan, mech)) if goals.mu is not None and plan.operations else None
    cert = certify(plan, mech, goals.certify_config(), dynamic=dynamic)
    out.cert, out.dynamic = cert, dynamic
    out.mu_required = max(cert.mu_required or 0.0, cert.mu_required_dynamic or 0.0)
    if not cert.certified:
        out.failed = (("certificate", "; ".join(cert.reasons)),)
        return
    status, lines = check(cert.to_dict())
    if status != 0:
        out.failed = (("certificate", f"the independent checker does not verify the certificate: {lines[0]}"),)


def _ordered(failed):
    return tuple(sorted(failed, key=lambda f: GOAL_ORDER.index(f[0])))
