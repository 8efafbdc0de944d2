"""Guaranteed fabrication tolerances of a plan: proofs on pose bands (planner/band_replay.py).

For each error a process has (docs/conventions.md "Fabrication and gripper errors") the certificate
gives the largest bound it proves, by bisection on the band replay (sound, and monotone in the
bound: a class inside a proven one is proven):

- ``vertex_tolerance_guaranteed`` D (part units): every part whose hull vertices lie within D of
  the nominal ones, with every roll off by up to the jaw error e, ends from every start within
  ``pose_within_rad`` of the nominal final state or its pi twin (of the final class, for a
  symmetric part).  Labels may differ: a split pair of parallel edges is the same pose.
- ``etch_bias_guaranteed`` B (part units): the same for every edge moved along its normal by one
  b in [-B, B] (edge directions kept, so it is a separate, larger figure), proven cell by cell
  along b (verify/bias_cells.py) rather than by bisection.
- ``jaw_tilt_guaranteed_rad`` G: the same with the upper jaw's face turned by gamma in [-G, G].

Each names what holds it open: the reason the band replay gives just above the bound (which
operation may take which band where the nominal part does not go).  ``marginal_states`` are the
drawn part's edge orientations on a bifurcation (a contact line exactly vertical there): any
error may make them stable or not, and a plan that meets one has no tolerance.  The trade-offs
D(e) (jaw error) and D(G) (jaw tilt) are evaluated on a grid.
"""
import math
from dataclasses import dataclass, field

import numpy as np

from squeezeroll.models.mechanics import COS_TOL
from squeezeroll.models.pose_bands import CLASS_JAW_TILT_MAX_RAD, PoseBands, ToleranceClass
from squeezeroll.models.symmetry import class_states, mechanical_symmetry_order
from squeezeroll.planner.band_replay import BandReplay, band_replay
from squeezeroll.verify.bias_cells import bias_cover

#: Bisection steps (on a log scale) for the largest proven bound: the bracket [1e-12 hi, hi]
#: narrows to a factor of exp(ln(1e12) / 2^16) = 1.0004.
BISECTION_STEPS = 16
#: The smallest bound tried, relative to the search's upper end; below it a bound counts as 0.
RELATIVE_FLOOR = 1e-12
#: Bisection steps of each point of the trade-off curves (a factor of 1.007 of the bracket).
CURVE_STEPS = 12
#: Points of the trade-off curves D(e) and D(G).
TRADEOFF_POINTS = 7
#: An edge orientation whose contact line on one side has |cos(beta)| at or below this is on a
#: bifurcation (the mechanics' own verticality test, models/mechanics.py).
MARGINAL_COS = COS_TOL


def final_class(mech, rep):
    """The nominal final class (state ids) of a plan replayed as ``rep``."""
    g = mechanical_symmetry_order(mech)
    return tuple(class_states(mech.num_states, g, rep.final_states[0]))


def prove_class(mech, plan, rep, tol):
    """The BandReplay of ``plan`` (it must orient: see certify.py) for the ToleranceClass ``tol``."""
    return band_replay(PoseBands(mech, tol), plan.operations, plan.start, final_class(mech, rep), rep.sets,
                       plan.min_well_depth)


def prove_judged(mech, plan, rep, tol):
    """(BandReplay, cells) of the class ``tol``: one proof around the drawing or, when that fails and
    the class is an etch bias with at most a jaw error, cell by cell along the bias (cells: the
    ((lo, hi), ...) that prove it; () for one proof)."""
    proof = prove_class(mech, plan, rep, tol)
    if proof.proven or tol.vertex_error or tol.jaw_tilt_rad or not tol.etch_bias:
        return proof, ()
    cover = bias_cover(mech, plan, rep, final_class(mech, rep), tol.etch_bias, tol.jaw_error)
    if cover.bias < tol.etch_bias:
        return BandReplay(sets=(), proven=False, reason=cover.holds_open), ()
    return BandReplay(sets=(), proven=True, pose_within_rad=cover.pose_within_rad), cover.cells


def largest_upper(mech):
    """Upper ends of the bisections: a vertex error or bias at which an edge may collapse, and
    CLASS_JAW_TILT_MAX_RAD."""
    V = mech.hull
    e = np.roll(V, -1, axis=0) - V
    a_min = float(np.hypot(e[:, 0], e[:, 1]).min())
    return {"vertex_error": 0.5 * a_min, "etch_bias": a_min, "jaw_tilt_rad": CLASS_JAW_TILT_MAX_RAD}


@dataclass(frozen=True)
class Bound:
    """The largest proven value of one error (``axis``: a ToleranceClass field) with the others
    at ``base``: value, the pose band there (rad, None when value = 0 and even the drawn part is
    not proven), holds_open: why the next larger value is not proven, and cells: ((lo, hi), ...)
    the bias cells that prove an etch bias (verify/bias_cells.py; empty: one proof at the bound)."""
    axis: str
    value: float
    pose_within_rad: float
    holds_open: str
    base: ToleranceClass
    cells: tuple = ()

    def to_dict(self):
        out = {"guaranteed": self.value, "pose_within_rad": self.pose_within_rad, "holds_open": self.holds_open,
               "with": self.base.to_dict(), "method": "proof on pose bands (planner/band_replay.py)"}
        if self.cells:
            out.update(cells=[list(c) for c in self.cells],
                       method="proof on pose bands, cell by cell along the bias (verify/bias_cells.py)")
        return out


def largest_proven(mech, plan, rep, base, axis, hi=None, steps=BISECTION_STEPS):
    """Bound: the largest value of ``axis`` proven with the other errors at ``base``, by bisection
    on a log scale from RELATIVE_FLOOR x ``hi`` (so every scale gets the same relative
    precision); the value returned is one at which the band replay proved the class."""
    hi = largest_upper(mech)[axis] if hi is None else hi
    at_hi = prove_class(mech, plan, rep, base.with_(**{axis: hi}))
    if at_hi.proven:
        return Bound(axis, float(hi), at_hi.pose_within_rad, "the search's upper end", base)
    lo = RELATIVE_FLOOR * hi
    best, why = prove_class(mech, plan, rep, base.with_(**{axis: lo})), at_hi.reason
    if not best.proven:
        zero = prove_class(mech, plan, rep, base.with_(**{axis: 0.0}))
        return Bound(axis, 0.0, zero.pose_within_rad, best.reason, base)
    for _ in range(steps):
        mid = math.sqrt(lo * hi)
        r = prove_class(mech, plan, rep, base.with_(**{axis: mid}))
        if r.proven:
            lo, best = mid, r
        else:
            hi, why = mid, r.reason
    return Bound(axis, float(lo), best.pose_within_rad, why, base)


def largest_bias(mech, plan, rep, base):
    """Bound: the largest etch bias proven with the other errors at ``base`` (only its jaw error
    may be nonzero), cell by cell along the bias up to the search's upper end."""
    cover = bias_cover(mech, plan, rep, final_class(mech, rep), largest_upper(mech)["etch_bias"], base.jaw_error)
    pose = cover.pose_within_rad if cover.bias > 0 else prove_class(mech, plan, rep, base).pose_within_rad
    return Bound("etch_bias", cover.bias, pose, cover.holds_open, base, cells=cover.cells)


def marginal_states(mech):
    """The drawn part's edge orientations on a bifurcation: [{edge, jaw, theta, contact_line,
    side, why}], a contact line before or after them exactly vertical (to MARGINAL_COS)."""
    out = []
    K = len(mech.edge_theta)
    for k in range(K):
        for side, p, beta in (("after", k, mech.beta_start[k]),
                              ("before", (k - 1) % K, mech.beta_start[(k - 1) % K] + mech.dtheta[(k - 1) % K])):
            if abs(math.cos(beta)) <= MARGINAL_COS:
                e, j = mech.edge_orientation_label[k]
                L, U = int(mech.lower_vertex[p]), int(mech.upper_vertex[p])
                out.append({"edge": e, "jaw": j, "theta": float(mech.edge_theta[k]), "contact_line": [L, U],
                            "side": side,
                            "why": f"the contact line {L}-{U} is vertical {side} edge {e} lies flat on the "
                                   f"{'lower' if j == 0 else 'upper'} jaw: any fabrication error makes that "
                                   f"orientation stable or not"})
    return out


@dataclass(frozen=True)
class Guarantee:
    """The guaranteed tolerances of a plan at jaw error ``jaw_error`` (part units): vertex,
    etch_bias, jaw_tilt (Bound), tradeoff ((e, D(e)), ...) from e = 0 to the jaw-error margin,
    tilt_tradeoff ((G, D(G)), ...) from 0 to the guaranteed tilt, marginal (marginal_states)."""
    jaw_error: float
    vertex: Bound
    etch_bias: Bound
    jaw_tilt: Bound
    tradeoff: tuple
    tilt_tradeoff: tuple
    marginal: tuple = field(default=())

    @property
    def vertex_tolerance(self):
        return self.vertex.value

    def to_dict(self):
        v = self.vertex
        return {"vertex_tolerance_guaranteed": v.value, "jaw_error": self.jaw_error,
                "method": "proof on pose bands (models/pose_bands.py, planner/band_replay.py)",
                "pose_within_rad": v.pose_within_rad, "marginal_states": list(self.marginal),
                "weakest_event": {"kind": "band", "text": v.holds_open},
                "tradeoff": [{"jaw_error": e, "vertex_tolerance": d} for e, d in self.tradeoff],
                "tilt_tradeoff": [{"jaw_tilt_rad": g, "vertex_tolerance": d} for g, d in self.tilt_tradeoff],
                "etch_bias_guaranteed": self.etch_bias.value, "etch_bias": self.etch_bias.to_dict(),
                "jaw_tilt_guaranteed_rad": self.jaw_tilt.value, "jaw_tilt": self.jaw_tilt.to_dict()}


def _curve(mech, plan, rep, at, values, first=None):
    """((value, D), ...): the largest proven vertex error at each of ``values`` of another error
    (``at(value)``: its ToleranceClass), each bracketed by the one before (D falls as the other
    error grows); ``first``: the Bound already known at values[0]."""
    out, hi = [], None
    for k, v in enumerate(values):
        b = first if k == 0 and first is not None else largest_proven(mech, plan, rep, at(float(v)), "vertex_error",
                                                                     hi, CURVE_STEPS)
        out.append((float(v), b.value))
        if b.value == 0:  # and so beyond
            return tuple(out + [(float(x), 0.0) for x in values[k + 1:]])
        hi = b.value
    return tuple(out)


def vertex_guarantee(mech, plan, rep, jaw_error=0.0, curves=False):
    """The Guarantee of ``plan`` (it must orient: see certify.py) at ``jaw_error``; with
    ``curves``, the trade-offs D(e) and D(G) too (TRADEOFF_POINTS bisections each)."""
    base = ToleranceClass(jaw_error=float(jaw_error))
    vertex = largest_proven(mech, plan, rep, base, "vertex_error")
    bias = largest_bias(mech, plan, rep, base)
    tilt = largest_proven(mech, plan, rep, base, "jaw_tilt_rad")
    tradeoff, tilt_tradeoff = (), ()
    margin = rep.jaw_error_margin
    if curves and margin is not None:
        tradeoff = _curve(mech, plan, rep, lambda e: ToleranceClass(jaw_error=e), np.linspace(0.0, margin, TRADEOFF_POINTS),
                          vertex if jaw_error == 0 else None)
    if curves and tilt.value > 0:
        tilt_tradeoff = _curve(mech, plan, rep, lambda g: base.with_(jaw_tilt_rad=g),
                               np.linspace(0.0, tilt.value, TRADEOFF_POINTS), vertex)
    return Guarantee(jaw_error=float(jaw_error), vertex=vertex, etch_bias=bias, jaw_tilt=tilt,
                     tradeoff=tradeoff, tilt_tradeoff=tilt_tradeoff,
                     marginal=tuple(marginal_states(mech)))
