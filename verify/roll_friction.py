"""Friction a roll needs (docs/conventions.md "Friction"): the supremum over its motion.

``roll_friction`` follows the roll motion of ``Mechanics`` phase by phase, poses the Drake
scene at every phase end (contacts valid just inside the phase), plus interior samples when
gravity or adhesion act, and takes the largest contact-wrench bound (contact_wrench.py).
``roll_friction_closed_form`` is max |cot beta| over the same phase ends: the need when only
the two contact forces act, and the reference for the vectorised closed_form.FrictionTable.
"""
import math
import time
from dataclasses import dataclass, field

import numpy as np

from squeezeroll.models.errors import SqueezeRollError
from squeezeroll.verify.contact_wrench import FrictionOptions, FrictionProgram, find_contacts

TWO_PI = 2.0 * math.pi
#: A roll ending within this angle (rad) of a phase end stops there (no zero-length phase).
PHASE_END_TOL = 1e-9


@dataclass(frozen=True)
class RollPiece:
    """The part of a roll inside one contact phase: phase k of period q (lifted), from
    theta_a to theta_b (rad, theta_a <= theta_b whatever the roll's direction)."""
    k: int
    q: int
    theta_a: float
    theta_b: float


def roll_pieces(mech, theta0, x):
    """The contact phases a roll from theta0 (rad) by x (part units) traverses, in roll order.

    The first phase is the one valid just past theta0 in the roll's direction; a roll that
    ends within PHASE_END_TOL of a phase end stops in that phase.  x = 0 gives no pieces.
    """
    if x == 0:
        return []
    theta1 = float(mech.roll_theta(theta0, x))
    K = len(mech.edge_theta)
    forward = x > 0
    q, _, k = mech.phase_of(theta0, side="right" if forward else "left")
    q, k = int(q), int(k)
    pieces = []
    a = float(theta0)
    for _ in range(4 * K * (2 + int(abs(x) / mech.X_rev))):
        start = mech.edge_theta[k] + q * TWO_PI
        end = start + mech.dtheta[k]
        if forward:
            last = theta1 <= end + PHASE_END_TOL
            # A start within PHASE_END_TOL of this phase's end (round-off of a lifted angle)
            # belongs to the next phase: skip the empty piece.
            if last or pieces or end - a > PHASE_END_TOL:
                pieces.append(RollPiece(k, q, a, max(a, theta1 if last else end)))
            if last:
                return pieces
            a = end
            k, q = (k + 1, q) if k + 1 < K else (0, q + 1)
        else:
            last = theta1 >= start - PHASE_END_TOL
            if last or pieces or a - start > PHASE_END_TOL:
                pieces.append(RollPiece(k, q, min(a, theta1 if last else start), a))
            if last:
                return pieces
            a = start
            k, q = (k - 1, q) if k > 0 else (K - 1, q - 1)
    raise AssertionError("roll_pieces did not reach the end of the roll")


def _cot_beta(mech, piece, theta):
    beta = mech.beta_start[piece.k] + (theta - mech.edge_theta[piece.k] - piece.q * TWO_PI)
    return abs(math.cos(beta) / math.sin(beta))


def roll_friction_closed_form(mech, theta0, x):
    """Friction a roll from theta0 (rad) by x (part units) needs with only the two contact forces:
    max |cot beta| over the phase ends it traverses (docs/conventions.md).  Returns (mu, theta_worst);
    x = 0 commands no roll and needs none: (0.0, theta0)."""
    best, where = 0.0, float(theta0)
    for piece in roll_pieces(mech, theta0, x):
        for theta in (piece.theta_a, piece.theta_b):
            c = _cot_beta(mech, piece, theta)
            if c > best:
                best, where = c, theta
    return best, where


@dataclass(frozen=True)
class Evaluation:
    """One configuration of a roll: orientation (rad), the contacts' side (dtheta_sign), the
    phase, and its FrictionBound, or None when it was only shown to need at most ``at_most``.
    forces: the program's checked contact forces at the ``forces_at`` coefficient
    (FrictionProgram.force_record), when asked for and feasible there."""
    theta: float
    dtheta_sign: int
    phase: int
    bound: object
    at_most: float
    forces: dict = None


@dataclass(frozen=True)
class RollFriction:
    """Friction a roll needs (scene evaluation).  mu: certified upper bound of the need at every
    evaluated orientation (inf: not achievable below mu_cap); mu_lo: a lower bound of the
    supremum; theta_worst (rad); evaluations; n_solves and time_s over the whole roll."""
    mu: float
    mu_lo: float
    theta_worst: float
    achievable: bool
    evaluations: list = field(default_factory=list)
    n_solves: int = 0
    time_s: float = 0.0

    @property
    def ms_per_configuration(self):
        return 1e3 * self.time_s / max(len(self.evaluations), 1)


def roll_friction(mech, scene, theta0, x, options=None, *, context=None, forces_at=None):
    """Friction a roll from theta0 (rad) by x (part units) needs, from the Drake scene.

    Poses the scene at both ends of every contact phase the roll traverses (contacts valid
    just inside the phase) and, when gravity or adhesion act, at ``interior_samples`` inside
    each, refining around a worst interior sample by bounded 1-D maximisation.  Each
    configuration after the first is first tested at the worst value so far (one solve); only
    those that need more are bisected.  With ``forces_at`` (a friction coefficient) each
    configuration also records contact forces that hold it at that coefficient.  Returns
    RollFriction.
    """
    from squeezeroll.models.drake.scene import pose_scene
    options = options or FrictionOptions()
    if mech.hull.shape != scene.part.hull.shape or not np.allclose(mech.hull, scene.part.hull):
        raise SqueezeRollError("roll_friction: the Mechanics and the scene must be of the same part hull.")
    context = context if context is not None else scene.create_context()
    t0 = time.perf_counter()
    pieces = roll_pieces(mech, theta0, x)
    points = []  # (theta, dtheta_sign, piece index, interior)
    for ip, piece in enumerate(pieces):
        points.append((piece.theta_a, +1, ip, False))
        if options.loads and options.interior_samples:
            for s in range(1, options.interior_samples + 1):
                frac = s / (options.interior_samples + 1)
                points.append((piece.theta_a + frac * (piece.theta_b - piece.theta_a), +1, ip, True))
        points.append((piece.theta_b, -1, ip, False))

    worst = {"mu": 0.0, "lo": 0.0, "theta": float(theta0), "index": None}
    evaluations = []
    n_solves = 0

    def evaluate(theta, sign, ip, *, shortcut=True):
        """Evaluate one configuration; with ``shortcut``, first test the worst value so far."""
        nonlocal n_solves
        pose_scene(scene, context, theta)
        prog = FrictionProgram(scene, context, find_contacts(scene, context, dtheta_sign=sign), options)
        M = worst["mu"]
        record = None if forces_at is None else prog.force_record(forces_at)
        if shortcut and M > 0 and prog.feasible(M):
            ev = Evaluation(theta, sign, pieces[ip].k, None, M, record)
        else:
            bound = prog.bound(infeasible_at=M if shortcut else 0.0)
            ev = Evaluation(theta, sign, pieces[ip].k, bound, bound.mu, record)
            if bound.mu > M or worst["index"] is None:
                worst.update(mu=bound.mu, lo=bound.mu_lo, theta=theta, index=len(evaluations))
        n_solves += prog.n_solves
        evaluations.append(ev)
        return ev

    worst_point = None
    for idx, (theta, sign, ip, interior) in enumerate(points):
        before = worst["index"]
        evaluate(theta, sign, ip)
        if worst["index"] != before:
            worst_point = idx
        if math.isinf(worst["mu"]):
            break
    if options.loads and options.refine and worst_point is not None and points[worst_point][3] \
            and math.isfinite(worst["mu"]):
        _refine(points, worst_point, evaluate)
    return RollFriction(mu=worst["mu"], mu_lo=worst["lo"], theta_worst=worst["theta"],
                        achievable=math.isfinite(worst["mu"]), evaluations=evaluations, n_solves=n_solves,
                        time_s=time.perf_counter() - t0)


def _refine(points, i, evaluate):
    """Bounded 1-D maximisation of the need between the worst interior sample's neighbours
    (every evaluation a full bisection, so the maximiser sees true values)."""
    from scipy.optimize import minimize_scalar
    _, sign, ip, _ = points[i]
    lo_theta, hi_theta = points[i - 1][0], points[i + 1][0]
    minimize_scalar(lambda theta: -evaluate(theta, sign, ip, shortcut=False).bound.mu,
                    bounds=(lo_theta, hi_theta), method="bounded", options={"xatol": 1e-6})
