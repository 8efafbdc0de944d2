"""Plan certificates: proof that a plan orients its part from every start, that no roll slips
with the friction the jaws have, and by how much the jaws may err.

1. Replay (planner/replay.py) from every start, independent of the recorded sets; each
   recorded set and the final set must match.
2. For every roll and every orientation the replay puts before it, the Drake contact-wrench
   bound (contact_wrench.py) over the whole roll motion, with the closed form beside it when
   only the two contact forces act.  The plan needs the largest of them.
3. The jaw-error margin measured on the replayed sets, and, on request, the vertex tolerance.

A certificate is JSON ``"schema": "squeezeroll.certificate/1"``; ``certified`` is true only
when every check passed, and ``reasons`` says what failed.
"""
import time
from dataclasses import dataclass, field

import numpy as np

from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.models.files import sha256_file
from squeezeroll.planner.plan_file import tool_version
from squeezeroll.planner.replay import replay, start_orientations
from squeezeroll.verify.contact_wrench import FrictionOptions
from squeezeroll.verify.roll_friction import roll_friction, roll_friction_closed_form
from squeezeroll.verify.tolerance import check_vertex_tolerance

SCHEMA_ID = "squeezeroll.certificate/1"


@dataclass(frozen=True)
class CertifyConfig:
    """What a certificate checks.  mu_available: the jaws' friction coefficient (None: report
    only).  friction: FrictionOptions (scene force units; see contact_wrench.py).
    vertex_tolerance: part units (None: not checked)."""
    mu_available: float = None
    friction: FrictionOptions = field(default_factory=FrictionOptions)
    vertex_tolerance: float = None
    tolerance_samples: int = 200
    any_samples: int = 4096
    seed: int = 0

    def __post_init__(self):
        if self.mu_available is not None and not (np.isfinite(self.mu_available) and self.mu_available > 0):
            raise SqueezeRollError(f"--mu must be a positive number; given {self.mu_available!r}.")
        if not (isinstance(self.tolerance_samples, int) and self.tolerance_samples >= 1):
            raise SqueezeRollError(f"--samples must be a positive integer; given {self.tolerance_samples!r}.")

    def to_dict(self):
        return {"mu_available": self.mu_available, "friction": self.friction.to_dict(),
                "vertex_tolerance": self.vertex_tolerance, "tolerance_samples": self.tolerance_samples,
                "any_samples": self.any_samples, "seed": self.seed}


def _orientations_before(mech, plan, rep, i, theta0):
    """(labels, thetas) of the distinct orientations the replay has before operation i."""
    if i == 0:
        if plan.start == "edges":
            return [f"edge orientation [{e}, {j}]" for e, j in mech.edge_orientation_label], mech.theta_E
        return None, None  # an unknown orientation: only a squeeze may come first
    states = rep.sets[i - 1]
    return [int(s) for s in states], mech.theta_S[states]


def certify(plan, mech, config=CertifyConfig(), *, plan_path=None, scene=None):
    """Certificate (a dict) for ``plan`` (planner.plan.Plan) with Mechanics ``mech``."""
    from squeezeroll.models.drake_scene import build_scene

    t0 = time.perf_counter()
    reasons = []
    theta0 = start_orientations(mech, plan.start, samples=config.any_samples, seed=config.seed)
    rep = replay(mech, plan.operations, theta0)
    for i, (got, want) in enumerate(zip(rep.sets, plan.sets)):
        if got != list(want):
            reasons.append(f"operation {i + 1} reaches states {got}, the plan records {list(want)}")
    if rep.final_states != plan.final_states:
        reasons.append(f"the plan ends in states {rep.final_states}, not the {plan.final_states} it claims")
    margin = rep.jaw_error_margin
    if margin is not None and margin <= 0:
        reasons.append("a roll is commanded on a threshold (its outcome is undefined)")

    scene = scene or build_scene(part=plan.part)
    context = scene.create_context()
    closed_applies = not config.friction.loads
    rolls, mu_required = [], 0.0
    for i, op in enumerate(plan.operations):
        if op.kind != "roll":
            continue
        labels, thetas = _orientations_before(mech, plan, rep, i, theta0)
        if labels is None:
            reasons.append(f"operation {i + 1} is a roll from an unknown orientation (start 'any' needs "
                           f"the grasp squeeze first)")
            continue
        x = op.x
        per_state, worst = [], 0.0
        for label, theta in zip(labels, thetas):
            rf = roll_friction(mech, scene, float(theta), x, config.friction, context=context)
            entry = {"state": label, "theta": float(theta), "mu_required": _num(rf.mu),
                     "theta_worst": float(rf.theta_worst), "achievable": bool(rf.achievable)}
            if closed_applies:
                entry["mu_closed_form"] = float(roll_friction_closed_form(mech, float(theta), x)[0])
            per_state.append(entry)
            worst = max(worst, rf.mu)
            if not rf.achievable:
                reasons.append(f"roll {len(rolls) + 1} (operation {i + 1}) from {label} cannot be done without "
                               f"slipping at any friction up to {config.friction.mu_cap:g}")
        rolls.append({"operation": i + 1, "x": x, "mu_required": _num(worst), "per_state": per_state})
        mu_required = max(mu_required, worst)
    if config.mu_available is not None:
        for r in rolls:
            for e in r["per_state"]:
                if e["mu_required"] is None or e["mu_required"] > config.mu_available:
                    need = "inf" if e["mu_required"] is None else f"{e['mu_required']:.6g}"
                    reasons.append(f"roll at operation {r['operation']} (x = {r['x']:.6g} {plan.part.units}) from "
                                   f"{_label(e['state'])} needs mu = {need} > {config.mu_available:g}")
    tolerance = None
    if config.vertex_tolerance is not None:
        tol = check_vertex_tolerance(plan, mech, config.vertex_tolerance, samples=config.tolerance_samples,
                                     seed=config.seed)
        tolerance = tol.to_dict()
        if tol.failures:
            op = min(tol.first_failing_operation)
            reasons.append(f"{tol.failures} of {tol.samples} parts with vertices off by up to "
                           f"{tol.tolerance:g} {plan.part.units} end elsewhere; the first operation to fail is "
                           f"{op} ({plan.operations[op - 1].kind})")
    cert = {
        "schema": SCHEMA_ID,
        "generator": {"tool": "squeezeroll", "version": tool_version()},
        "plan": {"path": str(plan_path) if plan_path else None, "sha256": sha256_file(plan_path) if plan_path else None,
                 "paper_notation": plan.paper_notation(), "start": plan.start, "length": plan.length},
        "part": {"name": plan.part.name, "units": plan.part.units, "hull": plan.part.hull.tolist()},
        "certified": not reasons,
        "mu_available": config.mu_available,
        "mu_required": _num(mu_required),
        "jaw_error_margin": margin,
        "final_states": rep.final_states,
        "replay": {"starts": int(len(theta0)), "sets": rep.sets},
        "rolls": rolls,
        "vertex_tolerance": tolerance,
        "reasons": reasons,
        "config": config.to_dict(),
        "scene": {"length_unit_m": scene.scale.length_unit_m, "force_unit_N": scene.scale.force_unit_N},
        "time_s": time.perf_counter() - t0,
    }
    return cert


def _num(x):
    return None if x is None or not np.isfinite(x) else float(x)


def _label(state):
    return f"state {state}" if isinstance(state, int) else state


