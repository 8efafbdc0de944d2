"""The etch-bias guarantee, proven cell by cell along the one-dimensional family of biased parts.

A bias b keeps every edge direction: the member at b has the hull vertices ``V + b w``
(models/pose_bands.bias_moves; part units), so the members with b in a cell [lo, hi] are exactly
the class of etch bias (hi - lo) / 2 around the member at the cell's centre.  Each cell is proven
by the band replay (planner/band_replay.py) on the pose bands of its centre's own mechanics, and
judged against the nominal part's final poses.  A narrow cell has narrow bands, so the cells are
cut finer only where the plan needs it: near the biases where a threshold of some orientation
crosses a roll's commanded x, or the plan's outcome changes.

``bias_cover``: from b = 0 outwards on each side, a cell of width h is tried; proven, it is kept
and the next one is CELL_GROWTH times wider; not proven, h shrinks by that factor until it is
below CELL_REL of the reach so far, which ends that side.  The guarantee B is the smaller reach;
the cells that cover [-B, B] are its proof (the checker re-proves each: verify/checker_bias.py).
"""
from dataclasses import dataclass

import numpy as np

from squeezeroll.models.errors import DegenerateMechanics
from squeezeroll.models.mechanics import Mechanics
from squeezeroll.models.pose_bands import PoseBands, ToleranceClass, biased_hull, pose_limits
from squeezeroll.planner.band_replay import BandReplay, band_replay

#: A side of [-B, B] ends when the cell that is not proven is narrower than this fraction of
#: the reach so far (the guarantee is then within this fraction of what cells can prove).
CELL_REL = 0.01
#: Factor by which the next cell widens after a proof, and narrows after a failure.
CELL_GROWTH = 2.0
#: The first cell's width, as a fraction of the search's upper end.
FIRST_CELL = 1.0 / 16.0


@dataclass(frozen=True)
class BiasCover:
    """bias: the guaranteed B (part units); cells: ((lo, hi), ...) part units, sorted, adjacent,
    covering [-B, B]; pose_within_rad: how far (rad) a member with a bias in [-B, B] may end from
    the nominal final class (None when B = 0); holds_open: why the side that limits B stops."""
    bias: float
    cells: tuple
    pose_within_rad: float
    holds_open: str


def prove_bias_cell(mech, plan, rep, final, lo, hi, jaw_error=0.0):
    """BandReplay: every member with a bias in [lo, hi] (part units), every roll off by up to
    ``jaw_error``, ends within the nominal pose of a state of ``final`` (nominal state ids)."""
    centre, half = 0.5 * (lo + hi), 0.5 * (hi - lo)
    hull = biased_hull(mech.hull, centre)
    e, e0 = np.roll(hull, -1, axis=0) - hull, np.roll(mech.hull, -1, axis=0) - mech.hull
    if np.any(np.sum(e * e0, axis=1) <= 0):
        return BandReplay(sets=(), proven=False, reason=f"an edge collapses at bias {centre:.6g}")
    try:
        member = Mechanics(hull)
    except DegenerateMechanics as exc:
        return BandReplay(sets=(), proven=False, reason=f"the member at bias {centre:.6g}: {exc}")
    bands = PoseBands(member, ToleranceClass(etch_bias=half, jaw_error=jaw_error))
    if not np.all(np.isfinite(bands.line_turn(member.lower_vertex, member.upper_vertex))):
        # (the bands would let such a phase turn anywhere; the checker, stricter, proves nothing there)
        return BandReplay(sets=(), proven=False, reason=f"a contact line may collapse around bias {centre:.6g}")
    final = list(final)
    return band_replay(bands, plan.operations, plan.start, final, rep.sets, plan.min_well_depth,
                       final_poses=(mech.state_theta[final], pose_limits(mech)[final]))


def _side(prove, sign, upper):
    """(reach, [(lo, hi, pose band)], why): the cells proven from 0 outwards on the side ``sign``."""
    reach, width, cells = 0.0, FIRST_CELL * upper, []
    while reach < upper:
        out = min(reach + width, upper)  # (the last cell ends at ``upper`` exactly)
        lo, hi = (reach, out) if sign > 0 else (-out, -reach)
        got = prove(lo, hi)
        if got.proven:
            cells.append((lo, hi, got.pose_within_rad))
            reach, width = out, width * CELL_GROWTH
            continue
        why, width = got.reason, (out - reach) / CELL_GROWTH
        if width < CELL_REL * reach or width <= np.finfo(float).eps * upper:
            return reach, cells, why
    return reach, cells, "the search's upper end"


def bias_cover(mech, plan, rep, final, upper, jaw_error=0.0):
    """BiasCover of ``plan`` (replayed as ``rep``, nominal final class ``final``) with biases
    searched up to ``upper`` (part units) on each side, every roll off by up to ``jaw_error``."""
    def prove(lo, hi):
        return prove_bias_cell(mech, plan, rep, final, lo, hi, jaw_error)
    (up, above, why_up), (down, below, why_down) = _side(prove, 1.0, upper), _side(prove, -1.0, upper)
    bias = min(up, down)
    if bias == 0.0:
        return BiasCover(0.0, (), None, why_up if up == 0.0 else why_down)
    kept = [c for c in below[::-1] if c[1] > -bias] + [c for c in above if c[0] < bias]
    return BiasCover(bias=float(bias), cells=tuple((float(lo), float(hi)) for lo, hi, _ in kept),
                     pose_within_rad=float(max(w for _, _, w in kept)), holds_open=why_up if up <= down else why_down)
